// The tensioner FMU from the `fmi` crate: the README's recoil (docs/interop.md, "Using the tensioner
// FMU in each tool"; tests/python/test_rust_fmi.py runs it against FMPy).
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let import: Fmi2Import = fmi::import::from_path("target/fmu/dat_tensioner.fmu")?;
    let vr = |name: &str| {
        let vars = &import.model_description().model_variables.variables;
        vars.iter().find(|v| v.name == name).map(|v| v.value_reference).ok_or(format!("no {name}"))
    };
    let (force, stroke, velocity) = (vr("rod.force")?, vr("piston.stroke")?, vr("piston.velocity")?);

    let mut fmu = import.instantiate_cs("tensioner", false, false)?;
    fmu.setup_experiment(None, 0.0, Some(3.0))?;
    fmu.set_real(&[force], &[288e3])?;
    Common::enter_initialization_mode(&mut fmu)?;
    Common::exit_initialization_mode(&mut fmu)?;
    let (mut min_stroke, mut min_velocity) = (f64::INFINITY, f64::INFINITY);
    for n in 0..3000 {
        let (t, next) = (n as f64 * 1e-3, (n + 1) as f64 * 1e-3);
        fmu.do_step(t, next - t, true)?;
        let mut y = [0.0; 2]; // as many values as references: the crate does not check it for every type
        fmu.get_real(&[stroke, velocity], &mut y)?;
        (min_stroke, min_velocity) = (min_stroke.min(y[0]), min_velocity.min(y[1]));
    }
    Common::terminate(&mut fmu)?;
    println!("min stroke {min_stroke:?} m, min velocity {min_velocity:?} m/s");
    Ok(())
}
