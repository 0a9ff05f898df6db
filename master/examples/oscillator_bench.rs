//! The oscillator test FMU (tests/fmu-oscillator) for the benchmark of the master's own overhead
//! (tools/study/bench.py with examples/study/bench-oscillators.ssd):
//!
//! ```text
//! cargo build --release -p fmu-oscillator
//! cargo run --release -p cosim --example oscillator_bench -- pack target/release/liboscillator.so target/bench/oscillator.fmu
//! cargo run --release -p cosim --example oscillator_bench -- direct target/bench/oscillator.fmu 1000000 1e-5
//! ```
//!
//! `pack` writes the FMU archive; the model description comes from the FMU crate itself
//! (`Model::model_description`), as in the integration tests (master/tests/common).
//!
//! `direct` is the reference without a master: the same two instances, loaded and called through
//! the same wrapper (`cosim::import::Instance`), stepped by a hand-written Gauss–Seidel loop that
//! makes only the calls the exchange needs (per step: set osc1.force, doStep osc1, get osc1.v,
//! set osc2.port.velocity, doStep osc2, get osc2.port.force). `cosim`'s wall time per step minus
//! this loop's is the master's own overhead. It prints one JSON line with the loop's wall time
//! and the final positions, which must equal `cosim`'s last row bit for bit (zero-order hold,
//! same order, same calls).

use cosim::algorithm::Slave;
use cosim::import::Fmu;
use fmi2::Model;
use oscillator::fmu::{vr, OscillatorFmu};
use std::path::PathBuf;
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("oscillator_bench: {msg}");
    std::process::exit(1);
}

fn pack(lib: PathBuf, out: PathBuf) {
    if !lib.is_file() {
        fail(format!("{} not found; build it with `cargo build --release -p fmu-oscillator`", lib.display()));
    }
    let md = OscillatorFmu::model_description().to_xml();
    if let Err(e) = fmi2::package::write_fmu(&out, &md, &lib, "oscillator", "<html><body>oscillator test FMU</body></html>", &[]) {
        fail(format!("writing {} failed: {e}", out.display()));
    }
    println!("{}", out.display());
}

fn direct(fmu: PathBuf, steps: u64, h: f64) -> Result<(), cosim::algorithm::SlaveError> {
    let f = Fmu::load(&fmu).unwrap_or_else(|e| fail(e.to_string()));
    let mut a = f.instantiate("osc1", true, false).unwrap_or_else(|e| fail(e.to_string()));
    let mut b = f.instantiate("osc2", true, false).unwrap_or_else(|e| fail(e.to_string()));
    // the parameters of examples/study/bench-oscillators.ssd
    a.setup_experiment(0.0, Some(steps as f64 * h))?;
    b.setup_experiment(0.0, Some(steps as f64 * h))?;
    a.set_real(&[vr::MASS, vr::STIFFNESS, vr::X0], &[1.0, 1.0, 1.0])?;
    b.set_integer(&[vr::MODE], &[1])?;
    b.set_real(&[vr::MASS, vr::STIFFNESS, vr::COUPLING_STIFFNESS, vr::X0, vr::E0], &[1.0, 2.0, 1.0, 2.0, -1.0])?;
    a.enter_initialization_mode()?;
    b.enter_initialization_mode()?;
    let (mut v1, mut f2) = ([0.0], [0.0]);
    for _ in 0..2 {
        a.get_real(&[vr::V], &mut v1)?;
        b.set_real(&[vr::PORT_VELOCITY], &v1)?;
        b.get_real(&[vr::PORT_FORCE], &mut f2)?;
        a.set_real(&[vr::FORCE], &f2)?;
    }
    a.exit_initialization_mode()?;
    b.exit_initialization_mode()?;
    a.get_real(&[vr::V], &mut v1)?;
    b.get_real(&[vr::PORT_FORCE], &mut f2)?;
    let t0 = Instant::now();
    for n in 0..steps {
        let t = n as f64 * h;
        a.set_real(&[vr::FORCE], &f2)?;
        a.do_step(t, h, true)?;
        a.get_real(&[vr::V], &mut v1)?;
        b.set_real(&[vr::PORT_VELOCITY], &v1)?;
        b.do_step(t, h, true)?;
        b.get_real(&[vr::PORT_FORCE], &mut f2)?;
    }
    let wall = t0.elapsed().as_secs_f64();
    let (mut x1, mut x2) = ([0.0], [0.0]);
    a.get_real(&[vr::X], &mut x1)?;
    b.get_real(&[vr::X], &mut x2)?;
    println!(
        "{{\"steps\": {steps}, \"wall_seconds\": {wall}, \"per_step_us\": {}, \"osc1.x\": {:?}, \"osc2.x\": {:?}}}",
        wall / steps as f64 * 1e6,
        x1[0],
        x2[0]
    );
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["pack", lib, out] => pack(PathBuf::from(lib), PathBuf::from(out)),
        ["direct", fmu, steps, h] => {
            let steps: u64 = steps.parse().unwrap_or_else(|_| fail(format!("bad step count '{steps}'")));
            let h: f64 = h.parse().unwrap_or_else(|_| fail(format!("bad step size '{h}'")));
            if let Err(e) = direct(PathBuf::from(fmu), steps, h) {
                fail(e.to_string());
            }
        }
        _ => {
            eprintln!("usage: oscillator_bench pack <liboscillator.so> <out.fmu> | direct <oscillator.fmu> <steps> <h>");
            std::process::exit(2);
        }
    }
}
