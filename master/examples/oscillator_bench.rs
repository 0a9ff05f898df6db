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
//! `chain` is the same reference for any two FMUs where the first feeds the second (the Reference
//! FMUs Dahlquist → Feedthrough of examples/study/bench-reference-fmus.ssd, docs/benchmarks.md):
//!
//! ```text
//! oscillator_bench chain A.fmu A_OUTPUT B.fmu B_INPUT B_OUTPUT STEPS H [a.NAME=VALUE | b.NAME=VALUE ...] [threaded] [read-all]
//! ```
//!
//! per step: doStep A, get A_OUTPUT, set B_INPUT, doStep B (the four calls `cosim`'s Gauss–Seidel
//! makes for this system when nothing else is recorded); it prints B_OUTPUT at the end.
//!
//! `direct` is the reference without a master: the same two instances, loaded and called through
//! the same wrapper (`cosim::import::Instance`), stepped by a hand-written Gauss–Seidel loop that
//! makes only the calls the exchange needs (per step: set osc1.force, doStep osc1, get osc1.v,
//! set osc2.port.velocity, doStep osc2, get osc2.port.force). `cosim`'s wall time per step minus
//! this loop's is the master's own overhead. It prints one JSON line with the loop's wall time,
//! the thread's CPU time over the loop (`cpu_seconds`) and the final positions, which must equal
//! `cosim`'s last row bit for bit (zero-order hold, same order, same calls). With `threaded` it
//! first starts (and ends) a second thread, so that the C library's allocator works as in
//! `cosim`'s process, which has threads of its own. With `read-all` (also for `chain`) it reads
//! every input and output of both instances after each step, one grouped get per type and
//! instance (the exchanged outputs aside), as `cosim` does to record every variable: the FMUs'
//! own cost of being read, without the recording.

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

fn direct(fmu: PathBuf, steps: u64, h: f64, read_all: bool) -> Result<(), cosim::algorithm::SlaveError> {
    let f = Fmu::load(&fmu).unwrap_or_else(|e| fail(e.to_string()));
    // the exchanged outputs are read by the exchange already (cosim copies them from there)
    let (mut all_a, mut all_b) = if read_all { (ReadAll::new(&f, &[vr::V]), ReadAll::new(&f, &[vr::PORT_FORCE])) } else { Default::default() };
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
    let (t0, cpu0) = (Instant::now(), cosim::algorithm::thread_cpu_seconds());
    for n in 0..steps {
        let t = n as f64 * h;
        a.set_real(&[vr::FORCE], &f2)?;
        a.do_step(t, h, true)?;
        a.get_real(&[vr::V], &mut v1)?;
        b.set_real(&[vr::PORT_VELOCITY], &v1)?;
        b.do_step(t, h, true)?;
        b.get_real(&[vr::PORT_FORCE], &mut f2)?;
        if read_all {
            all_a.read(&mut a)?;
            all_b.read(&mut b)?;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu0.zip(cosim::algorithm::thread_cpu_seconds()).map(|(a, b)| b - a);
    let (mut x1, mut x2) = ([0.0], [0.0]);
    a.get_real(&[vr::X], &mut x1)?;
    b.get_real(&[vr::X], &mut x2)?;
    println!(
        "{{\"steps\": {steps}, \"wall_seconds\": {wall}, \"cpu_seconds\": {}, \"per_step_us\": {}, \"osc1.x\": {:?}, \"osc2.x\": {:?}}}",
        cpu.map_or("null".to_string(), |c| c.to_string()),
        wall / steps as f64 * 1e6,
        x1[0],
        x2[0]
    );
    Ok(())
}

/// Every input and output of an FMU (what `cosim run` records by default) but those in `skip`, by
/// type: one grouped get per type and step, as `cosim`'s observation makes them (`read-all`: the
/// FMU's own cost of being read in full, so that the difference to `cosim` is the master's).
#[derive(Default)]
struct ReadAll {
    reals: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
    strings: Vec<u32>,
    f: Vec<f64>,
    i: Vec<i32>,
    b: Vec<bool>,
    s: Vec<String>,
}

impl ReadAll {
    fn new(f: &Fmu, skip: &[u32]) -> ReadAll {
        use fmi2::description::{Causality, VarKind};
        let mut r = ReadAll::default();
        for v in &f.description.model_variables {
            let real = matches!(v.kind, VarKind::Real(_));
            if !matches!(v.causality, Causality::Input | Causality::Output) || (real && skip.contains(&v.value_reference)) {
                continue;
            }
            match v.kind {
                VarKind::Real(_) => r.reals.push(v.value_reference),
                VarKind::Integer(_) | VarKind::Enumeration(_) => r.integers.push(v.value_reference),
                VarKind::Boolean(_) => r.booleans.push(v.value_reference),
                VarKind::String(_) => r.strings.push(v.value_reference),
            }
        }
        (r.f, r.i, r.b) = (vec![0.0; r.reals.len()], vec![0; r.integers.len()], vec![false; r.booleans.len()]);
        r
    }

    fn read(&mut self, x: &mut cosim::import::Instance) -> Result<(), cosim::algorithm::SlaveError> {
        if !self.reals.is_empty() {
            x.get_real(&self.reals, &mut self.f)?;
        }
        if !self.integers.is_empty() {
            x.get_integer(&self.integers, &mut self.i)?;
        }
        if !self.booleans.is_empty() {
            x.get_boolean(&self.booleans, &mut self.b)?;
        }
        if !self.strings.is_empty() {
            self.s = x.get_string(&self.strings)?;
        }
        Ok(())
    }
}

/// The variable `name` of an FMU's model description: its value reference.
fn vr_of(f: &Fmu, name: &str) -> u32 {
    f.description
        .model_variables
        .iter()
        .find(|v| v.name == name)
        .map(|v| v.value_reference)
        .unwrap_or_else(|| fail(format!("{} has no variable '{name}'", f.path.display())))
}

#[allow(clippy::too_many_arguments)]
fn chain(a_fmu: PathBuf, a_out: &str, b_fmu: PathBuf, b_in: &str, b_out: &str, steps: u64, h: f64, sets: &[String], read_all: bool) -> Result<(), cosim::algorithm::SlaveError> {
    let fa = Fmu::load(&a_fmu).unwrap_or_else(|e| fail(e.to_string()));
    let fb = Fmu::load(&b_fmu).unwrap_or_else(|e| fail(e.to_string()));
    let (a_out, b_in, b_out) = (vr_of(&fa, a_out), vr_of(&fb, b_in), vr_of(&fb, b_out));
    let (mut all_a, mut all_b) = if read_all { (ReadAll::new(&fa, &[a_out]), ReadAll::new(&fb, &[])) } else { Default::default() };
    let mut a = fa.instantiate("a", true, false).unwrap_or_else(|e| fail(e.to_string()));
    let mut b = fb.instantiate("b", true, false).unwrap_or_else(|e| fail(e.to_string()));
    a.setup_experiment(0.0, Some(steps as f64 * h))?;
    b.setup_experiment(0.0, Some(steps as f64 * h))?;
    for s in sets {
        let (target, value) = s.split_once('=').unwrap_or_else(|| fail(format!("bad setting '{s}' (a.NAME=VALUE or b.NAME=VALUE)")));
        let value: f64 = value.parse().unwrap_or_else(|_| fail(format!("bad value in '{s}'")));
        match target.split_once('.') {
            Some(("a", name)) => a.set_real(&[vr_of(&fa, name)], &[value])?,
            Some(("b", name)) => b.set_real(&[vr_of(&fb, name)], &[value])?,
            _ => fail(format!("bad setting '{s}' (a.NAME=VALUE or b.NAME=VALUE)")),
        }
    }
    a.enter_initialization_mode()?;
    b.enter_initialization_mode()?;
    let mut y = [0.0];
    a.get_real(&[a_out], &mut y)?;
    b.set_real(&[b_in], &y)?;
    a.exit_initialization_mode()?;
    b.exit_initialization_mode()?;
    let (t0, cpu0) = (Instant::now(), cosim::algorithm::thread_cpu_seconds());
    for n in 0..steps {
        let t = n as f64 * h;
        a.do_step(t, h, true)?;
        a.get_real(&[a_out], &mut y)?;
        b.set_real(&[b_in], &y)?;
        b.do_step(t, h, true)?;
        if read_all {
            all_a.read(&mut a)?;
            all_b.read(&mut b)?;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu0.zip(cosim::algorithm::thread_cpu_seconds()).map(|(a, b)| b - a);
    let mut out = [0.0];
    b.get_real(&[b_out], &mut out)?;
    println!(
        "{{\"steps\": {steps}, \"wall_seconds\": {wall}, \"cpu_seconds\": {}, \"per_step_us\": {}, \"output\": {:?}}}",
        cpu.map_or("null".to_string(), |c| c.to_string()),
        wall / steps as f64 * 1e6,
        out[0]
    );
    Ok(())
}

/// Starts and ends a second thread. A process that has ever had one stays multi-threaded for glibc's
/// malloc, which then locks its arena on every call that its per-thread cache does not serve
/// (calloc always, in glibc 2.36); `cosim` has such threads (the results writer, the signal
/// watcher), and the oscillator FMU allocates about 20 times per step.
fn threaded() {
    std::thread::spawn(|| ()).join().unwrap_or_else(|_| fail("the second thread failed".into()));
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["pack", lib, out] => pack(PathBuf::from(lib), PathBuf::from(out)),
        ["direct", fmu, steps, h, rest @ ..] if rest.iter().all(|o| ["threaded", "read-all"].contains(o)) => {
            let steps: u64 = steps.parse().unwrap_or_else(|_| fail(format!("bad step count '{steps}'")));
            let h: f64 = h.parse().unwrap_or_else(|_| fail(format!("bad step size '{h}'")));
            if rest.contains(&"threaded") {
                threaded();
            }
            if let Err(e) = direct(PathBuf::from(fmu), steps, h, rest.contains(&"read-all")) {
                fail(e.to_string());
            }
        }
        ["chain", a, a_out, b, b_in, b_out, steps, h, sets @ ..] => {
            let steps: u64 = steps.parse().unwrap_or_else(|_| fail(format!("bad step count '{steps}'")));
            let h: f64 = h.parse().unwrap_or_else(|_| fail(format!("bad step size '{h}'")));
            let read_all = sets.contains(&"read-all");
            if sets.contains(&"threaded") {
                threaded();
            }
            let sets: Vec<String> = sets.iter().filter(|s| !["read-all", "threaded"].contains(*s)).map(|s| s.to_string()).collect();
            if let Err(e) = chain(PathBuf::from(a), a_out, PathBuf::from(b), b_in, b_out, steps, h, &sets, read_all) {
                fail(e.to_string());
            }
        }
        _ => {
            eprintln!("usage: oscillator_bench pack <liboscillator.so> <out.fmu> | direct <oscillator.fmu> <steps> <h> [threaded] [read-all] | chain <a.fmu> <a-output> <b.fmu> <b-input> <b-output> <steps> <h> [a.NAME=VALUE|b.NAME=VALUE ...] [threaded] [read-all]");
            std::process::exit(2);
        }
    }
}
