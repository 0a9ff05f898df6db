//! Both FMUs driven by the `fmi` crate (rust-fmi, crates.io `fmi` 0.8), a second importer in Rust
//! (issue 8, deliverable 6).
//!
//! `rust-fmi-check <fmu dir> <out dir>` runs each FMU alone from 0 to 10 s at a 1 ms communication
//! step, through the same calls in the same order as FMPy's `simulate_fmu` (so that the numbers can
//! be compared bit for bit: tests/python/test_rust_fmi.py), and writes `<out>/<fmu>.csv`:
//!
//! - fmi2Instantiate (visible and loggingOn false), fmi2SetupExperiment(no tolerance, start 0,
//!   stop 10), the start values one variable per call, Enter/ExitInitializationMode;
//! - communication points `start + n * step` and steps `t[n+1] - t[n]`, as FMPy computes them;
//! - a row at the start and after every step (the Reals in one fmi2GetReal, then the Integers).
//!
//! At the save time it takes fmi2GetFMUstate and goes on. After 10 s it replays the rest three times,
//! each compared bit for bit with the first pass (and written as `<out>/<fmu>-<replay>.csv`):
//! `restored` (fmi2SetFMUstate of that state), `deserialized` (fmi2SerializeFMUstate, then
//! fmi2DeSerializeFMUstate into the same instance) and `other-instance` (the serialized bytes into a
//! second instance, instantiated and initialized like the first). A difference, or any FMI call
//! that does not return fmi2OK, exits 1.
//!
//! It also probes the crate's faults listed in issue 8 and writes what it saw to
//! `<out>/summary.json` (with the experiment itself, which the pytest gives to FMPy).
//!
//! Not cosim's importer: it drops unit, min, max and nominal, rejects a model description over one
//! unknown standard attribute, and some of its safe calls do not check slice lengths.

use std::{
    error::Error,
    fmt::Write as _,
    fs,
    panic::{self, AssertUnwindSafe},
    path::{Path, PathBuf},
    str::FromStr,
    time::Instant,
};

use fmi::{
    fmi2::{
        import::Fmi2Import,
        instance::{CoSimulation, Common, InstanceCS},
        Fmi2Res,
    },
    schema::fmi2::{Fmi2ModelDescription, ScalarVariableElement},
    traits::{FmiImport, FmiStatus},
};
use serde_json::{json, Value};

type Res<T> = Result<T, Box<dyn Error>>;

const START: f64 = 0.0;
const STOP: f64 = 10.0;
const STEP: f64 = 1e-3;
const N_STEPS: usize = 10_000;

#[derive(Clone, Copy)]
enum Start {
    Real(f64),
    Integer(i32),
}

struct Experiment {
    fmu: &'static str,
    /// Start values, set in this order after fmi2SetupExperiment (FMPy's order: the model
    /// description's, which is this one).
    start: &'static [(&'static str, Start)],
    outputs: &'static [&'static str],
    /// Number of steps after which fmi2GetFMUstate is taken.
    save_after: usize,
    why: &'static str,
}

const EXPERIMENTS: [Experiment; 2] = [
    Experiment {
        fmu: "dat_tensioner",
        start: &[("rod.force", Start::Real(288e3))],
        outputs: &[
            "piston.stroke",
            "piston.velocity",
            "piston.accel",
            "cylinder.force",
            "hpv.p",
            "hpv.T",
            "lpv.p",
            "annulus.p",
            "endstop.force",
            "endstop.contacts",
        ],
        save_after: 400,
        why: "the README's recoil: the rod held at 288 kN, below the 374 kN set point; the piston reaches \
              the cap-end stop at 0.512 s, so the state saved at 0.4 s is replayed through the impact",
    },
    Experiment {
        fmu: "riser_platform",
        start: &[("winch.payout_rate", Start::Real(0.0)), ("waves.kind", Start::Integer(1)), ("waves.ramp_start", Start::Real(-8.0))],
        outputs: &[
            "winch.tension",
            "platform.heave",
            "platform.surge",
            "platform.pitch",
            "riser.top_tension",
            "lmrp.z",
            "wave.elevation",
            "endstop.contacts",
        ],
        save_after: 5000,
        why: "the payout held at 0 in 2 m regular waves (waves.kind 1, full height from t = 0: waves.ramp_start \
              -8 s), the LMRP latched (disconnect.time 28 s); the state saved at 5 s is replayed through half a wave",
    },
];

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Real,
    Integer,
    Boolean,
}

struct Column {
    name: &'static str,
    vr: u32,
    kind: Kind,
}

/// One recorded value; compared by its bits.
#[derive(Clone, Copy)]
enum Cell {
    R(f64),
    I(i32),
}

impl Cell {
    fn bits(self) -> u64 {
        match self {
            Cell::R(x) => x.to_bits(),
            Cell::I(i) => i as u32 as u64,
        }
    }
    fn text(self) -> String {
        match self {
            // `{:?}` is the shortest text that reads back to the same f64 (as Python's repr).
            Cell::R(x) => format!("{x:?}"),
            Cell::I(i) => i.to_string(),
        }
    }
}

/// The communication point after `n` steps, computed as FMPy does (`start_time + n * output_interval`).
fn point(n: usize) -> f64 {
    START + n as f64 * STEP
}

fn ok(what: &str, r: Result<Fmi2Res, fmi::fmi2::Fmi2Error>) -> Res<()> {
    match r {
        Ok(Fmi2Res::OK) => Ok(()),
        Ok(other) => Err(format!("{what} returned {other:?}, not fmi2OK").into()),
        Err(e) => Err(format!("{what} failed: {e:?}").into()),
    }
}

fn variable(md: &Fmi2ModelDescription, name: &str) -> Res<(u32, Kind)> {
    let v = md
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| format!("{}: no variable {name}", md.model_name))?;
    let kind = match v.elem {
        ScalarVariableElement::Real(_) => Kind::Real,
        ScalarVariableElement::Integer(_) => Kind::Integer,
        ScalarVariableElement::Boolean(_) => Kind::Boolean,
        _ => return Err(format!("{name}: not a Real, Integer or Boolean").into()),
    };
    Ok((v.value_reference, kind))
}

/// fmi2Instantiate, SetupExperiment, the start values, Enter/ExitInitializationMode: FMPy's sequence.
fn instantiate(import: &Fmi2Import, name: &str, ex: &Experiment) -> Res<InstanceCS> {
    let md = import.model_description();
    let mut inst = import.instantiate_cs(name, false, false)?;
    ok("fmi2SetupExperiment", inst.setup_experiment(None, START, Some(STOP)))?;
    for (var, value) in ex.start {
        let (vr, kind) = variable(md, var)?;
        match (value, kind) {
            (Start::Real(x), Kind::Real) => ok(&format!("fmi2SetReal({var})"), inst.set_real(&[vr], &[*x]))?,
            (Start::Integer(i), Kind::Integer) => ok(&format!("fmi2SetInteger({var})"), inst.set_integer(&[vr], &[*i]))?,
            _ => return Err(format!("{var}: start value of the wrong type").into()),
        }
    }
    ok("fmi2EnterInitializationMode", Common::enter_initialization_mode(&mut inst))?;
    ok("fmi2ExitInitializationMode", Common::exit_initialization_mode(&mut inst))?;
    Ok(inst)
}

fn sample(inst: &mut InstanceCS, cols: &[Column]) -> Res<Vec<Cell>> {
    let reals: Vec<u32> = cols.iter().filter(|c| c.kind == Kind::Real).map(|c| c.vr).collect();
    let ints: Vec<u32> = cols.iter().filter(|c| c.kind == Kind::Integer).map(|c| c.vr).collect();
    let mut r = vec![0.0; reals.len()];
    let mut i = vec![0; ints.len()];
    ok("fmi2GetReal", inst.get_real(&reals, &mut r))?;
    if !ints.is_empty() {
        ok("fmi2GetInteger", inst.get_integer(&ints, &mut i))?;
    }
    let (mut r, mut i) = (r.into_iter(), i.into_iter());
    Ok(cols
        .iter()
        .map(|c| match c.kind {
            Kind::Real => Cell::R(r.next().unwrap()),
            _ => Cell::I(i.next().unwrap()),
        })
        .collect())
}

/// Steps from `from` steps to N_STEPS, a row before and after each step. `no_prior` is the flag
/// fmi2DoStep's noSetFMUStatePriorToCurrentPoint: true (as FMPy passes it) until a state is saved.
fn steps(inst: &mut InstanceCS, cols: &[Column], from: usize, no_prior: bool) -> Res<Vec<Vec<Cell>>> {
    let mut rows = vec![sample(inst, cols)?];
    for n in from..N_STEPS {
        let (t, next) = (point(n), point(n + 1));
        ok(&format!("fmi2DoStep at t = {t}"), inst.do_step(t, next - t, no_prior))?;
        rows.push(sample(inst, cols)?);
    }
    Ok(rows)
}

fn write_csv(path: &Path, cols: &[Column], first: usize, rows: &[Vec<Cell>]) -> Res<()> {
    let mut s = String::from("time");
    for c in cols {
        write!(s, ",{}", c.name)?;
    }
    s.push('\n');
    for (k, row) in rows.iter().enumerate() {
        write!(s, "{:?}", point(first + k))?;
        for v in row {
            write!(s, ",{}", v.text())?;
        }
        s.push('\n');
    }
    fs::write(path, s).map_err(|e| format!("{}: {e}", path.display()).into())
}

/// "identical", or where the replay first differs from the first pass.
fn compare(cols: &[Column], first: usize, reference: &[Vec<Cell>], replay: &[Vec<Cell>]) -> Option<String> {
    if reference.len() != replay.len() {
        return Some(format!("{} rows against {}", replay.len(), reference.len()));
    }
    for (k, (a, b)) in reference.iter().zip(replay).enumerate() {
        for (c, (x, y)) in cols.iter().zip(a.iter().zip(b)) {
            if x.bits() != y.bits() {
                return Some(format!("{} at t = {:?}: {} against {}", c.name, point(first + k), y.text(), x.text()));
            }
        }
    }
    None
}

/// The attributes of the `<Real .../>` element of variable `name`, as the XML has them.
fn xml_real_attributes(xml: &str, name: &str) -> Vec<(String, String)> {
    let Some(at) = xml.find(&format!("<ScalarVariable name=\"{name}\"")) else { return vec![] };
    let rest = &xml[at..];
    let Some(r) = rest.find("<Real") else { return vec![] };
    let elem = &rest[r + 5..];
    let elem = &elem[..elem.find('>').unwrap_or(elem.len())];
    let mut out = vec![];
    for part in elem.split('"').collect::<Vec<_>>().chunks(2) {
        if let [k, v] = part {
            out.push((k.trim().trim_end_matches('=').to_string(), v.to_string()));
        }
    }
    out
}

/// The faults of issue 8, as this FMU shows them (docs/interop.md marks them observed from this).
fn probe_faults(import: &Fmi2Import, inst: &mut InstanceCS, ex: &Experiment, out: &Path) -> Res<Value> {
    let md = import.model_description();
    let xml = fs::read_to_string(import.archive_path().join("modelDescription.xml"))?;

    // 1. unit, min, max and nominal: added to the first input's <Real> (the FMUs declare units
    //    but no bounds), parsed, and what the parsed variable holds. The pattern lists every field
    //    of the crate's `Real` (no `..`): it stops compiling if a later version adds one.
    let input = md
        .model_variables
        .variables
        .iter()
        .find(|v| v.causality == fmi::schema::fmi2::Causality::Input && matches!(v.elem, ScalarVariableElement::Real(_)))
        .ok_or("no Real input")?;
    let name = input.name.as_str();
    let tag = format!("<ScalarVariable name=\"{name}\"");
    let at = xml.find(&tag).ok_or("variable not in the XML")?;
    let real = at + xml[at..].find("<Real ").ok_or("no <Real> element")? + "<Real ".len();
    let bounded = format!("{}min=\"-1e7\" max=\"1e7\" nominal=\"3e5\" {}", &xml[..real], &xml[real..]);
    let bounded_md = Fmi2ModelDescription::from_str(&bounded).map_err(|e| format!("with min, max, nominal: {e}"))?;
    let v = bounded_md.model_variables.variables.iter().find(|v| v.name == name).ok_or("variable lost")?;
    let parsed = match &v.elem {
        ScalarVariableElement::Real(fmi::schema::fmi2::Real { declared_type, start, derivative, reinit }) => {
            json!({"declaredType": declared_type, "start": start, "derivative": derivative, "reinit": reinit})
        }
        _ => return Err(format!("{name} is not a Real").into()),
    };
    let in_xml: serde_json::Map<String, Value> =
        xml_real_attributes(&bounded, name).into_iter().map(|(k, v)| (k, Value::String(v))).collect();

    // 2. One standard attribute the crate does not know (FMI 2.0 ScalarVariable's
    //    canHandleMultipleSetPerTimeInstant, in the standard's XSD), added to the first input.
    let attr = "canHandleMultipleSetPerTimeInstant=\"false\"";
    let extended = xml.replacen("causality=\"input\"", &format!("causality=\"input\" {attr}"), 1);
    if extended == xml {
        return Err("no input to add the attribute to".into());
    }
    let extended_path = out.join(format!("{}-extra-attribute.xml", ex.fmu));
    fs::write(&extended_path, &extended)?;
    let unknown_attribute = match Fmi2ModelDescription::from_str(&extended) {
        Ok(_) => json!({"accepted": true}),
        Err(e) => json!({"accepted": false, "error": e.to_string()}),
    };

    // 3. Slice lengths. get_integer and get_boolean pass the value references' count to the FMU
    //    and the values' pointer, unchecked: two references and a one-element slice. The slice is
    //    the front of a two-element buffer, so the FMU's second write lands in memory we own and
    //    can look at (with a shorter buffer it would be a write past the allocation). get_real
    //    asserts the lengths (a panic), for comparison.
    let int_vrs: Vec<u32> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| matches!(v.elem, ScalarVariableElement::Integer(_)))
        .map(|v| v.value_reference)
        .take(2)
        .collect();
    let bool_vrs: Vec<u32> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| matches!(v.elem, ScalarVariableElement::Boolean(_)))
        .map(|v| v.value_reference)
        .take(2)
        .collect();
    const SENTINEL: i32 = -123_456_789;
    let mut ibuf = [SENTINEL; 2];
    let iret = inst.get_integer(&int_vrs, &mut ibuf[..1]);
    let mut ione = [0];
    ok("fmi2GetInteger", inst.get_integer(&int_vrs[1..], &mut ione))?;
    let mut bbuf = [SENTINEL; 2];
    let bret = inst.get_boolean(&bool_vrs, &mut bbuf[..1]);
    let mut bone = [0];
    ok("fmi2GetBoolean", inst.get_boolean(&bool_vrs[1..], &mut bone))?;
    let real_vrs: Vec<u32> = ex.outputs[..2].iter().map(|n| variable(md, n).map(|x| x.0)).collect::<Res<_>>()?;
    let mut rbuf = [0.0; 2];
    let hook = panic::take_hook();
    panic::set_hook(Box::new(|_| {}));
    let rret = panic::catch_unwind(AssertUnwindSafe(|| inst.get_real(&real_vrs, &mut rbuf[..1]).is_ok()));
    panic::set_hook(hook);

    Ok(json!({
        "dropped_attributes": {"variable": name, "xml": in_xml, "parsed": parsed, "accepted": true},
        "unknown_standard_attribute": {"attribute": attr, "file": extended_path.file_name().unwrap().to_string_lossy(),
                                        "result": unknown_attribute},
        "unchecked_slice_lengths": {
            "get_integer": {"value_references": int_vrs, "slice_len": 1, "returned_ok": iret.is_ok(),
                            "wrote_past_the_slice": ibuf[1] != SENTINEL, "value_past_the_slice": ibuf[1], "true_value": ione[0]},
            "get_boolean": {"value_references": bool_vrs, "slice_len": 1, "returned_ok": bret.is_ok(),
                            "wrote_past_the_slice": bbuf[1] != SENTINEL, "value_past_the_slice": bbuf[1], "true_value": bone[0]},
            "get_real": {"value_references": real_vrs, "slice_len": 1,
                         "result": if rret.is_err() { "panics (assert_eq on the lengths)" } else { "no panic" }},
        },
    }))
}

fn run(fmu_dir: &Path, out: &Path, ex: &Experiment) -> Res<(Value, bool)> {
    let path = fmu_dir.join(format!("{}.fmu", ex.fmu));
    let clock = Instant::now();
    let import: Fmi2Import = fmi::import::from_path(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let md = import.model_description();
    let cols: Vec<Column> = ex
        .outputs
        .iter()
        .map(|&name| variable(md, name).map(|(vr, kind)| Column { name, vr, kind }))
        .collect::<Res<_>>()?;

    // First pass: 0 to 10 s, the state taken after `save_after` steps.
    let mut a = instantiate(&import, ex.fmu, ex)?;
    let mut rows = vec![sample(&mut a, &cols)?];
    for n in 0..ex.save_after {
        let (t, next) = (point(n), point(n + 1));
        ok(&format!("fmi2DoStep at t = {t}"), a.do_step(t, next - t, true))?;
        rows.push(sample(&mut a, &cols)?);
    }
    let saved = a.get_fmu_state().map_err(|e| format!("fmi2GetFMUstate: {e:?}"))?;
    let rest = steps(&mut a, &cols, ex.save_after, false)?;
    rows.extend_from_slice(&rest[1..]);
    write_csv(&out.join(format!("{}.csv", ex.fmu)), &cols, 0, &rows)?;
    let reference = &rows[ex.save_after..];

    // Replays of [save time, 10 s].
    let mut replays = serde_json::Map::new();
    let mut all_identical = true;
    let mut record = |label: &str, replay: Vec<Vec<Cell>>| -> Res<()> {
        write_csv(&out.join(format!("{}-{label}.csv", ex.fmu)), &cols, ex.save_after, &replay)?;
        let verdict = compare(&cols, ex.save_after, reference, &replay);
        all_identical &= verdict.is_none();
        replays.insert(label.into(), Value::String(verdict.unwrap_or_else(|| "identical".into())));
        Ok(())
    };
    a.set_fmu_state(&saved).ok().map_err(|e| format!("fmi2SetFMUstate: {e:?}"))?;
    record("restored", steps(&mut a, &cols, ex.save_after, false)?)?;

    let bytes = a.serialize_fmu_state(&saved).map_err(|e| format!("fmi2SerializeFMUstate: {e:?}"))?;
    let back = a.deserialize_fmu_state(&bytes).map_err(|e| format!("fmi2DeSerializeFMUstate: {e:?}"))?;
    a.set_fmu_state(&back).ok().map_err(|e| format!("fmi2SetFMUstate (deserialized): {e:?}"))?;
    record("deserialized", steps(&mut a, &cols, ex.save_after, false)?)?;

    let mut b = instantiate(&import, "other", ex)?;
    let into_b = b.deserialize_fmu_state(&bytes).map_err(|e| format!("fmi2DeSerializeFMUstate (other instance): {e:?}"))?;
    b.set_fmu_state(&into_b).ok().map_err(|e| format!("fmi2SetFMUstate (other instance): {e:?}"))?;
    record("other-instance", steps(&mut b, &cols, ex.save_after, false)?)?;
    let seconds = clock.elapsed().as_secs_f64();

    let faults = probe_faults(&import, &mut a, ex, out)?;
    ok("fmi2Terminate", Common::terminate(&mut b))?;
    ok("fmi2Terminate", Common::terminate(&mut a))?;

    let start: serde_json::Map<String, Value> = ex
        .start
        .iter()
        .map(|(n, v)| (n.to_string(), match v { Start::Real(x) => json!(x), Start::Integer(i) => json!(i) }))
        .collect();
    Ok((
        json!({
            "fmu": ex.fmu, "why": ex.why, "start_values": start, "outputs": ex.outputs,
            "start_time": START, "stop_time": STOP, "step_size": STEP, "steps": N_STEPS,
            "save_time": point(ex.save_after), "serialized_state_bytes": bytes.len(),
            "replays": replays, "seconds": seconds, "faults": faults,
        }),
        all_identical,
    ))
}

fn main() {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [fmu_dir, out] = args.as_slice() else {
        eprintln!("usage: rust-fmi-check <folder with dat_tensioner.fmu and riser_platform.fmu> <output folder>");
        std::process::exit(2);
    };
    if let Err(e) = fs::create_dir_all(out) {
        eprintln!("rust-fmi-check: {}: {e}", out.display());
        std::process::exit(1);
    }
    let mut failed = false;
    let mut results = vec![];
    for ex in &EXPERIMENTS {
        match run(fmu_dir, out, ex) {
            Ok((summary, identical)) => {
                eprintln!(
                    "rust-fmi-check: {}: {} steps, state saved at {} s ({} bytes serialized), replays: {}",
                    ex.fmu, N_STEPS, summary["save_time"], summary["serialized_state_bytes"], summary["replays"]
                );
                failed |= !identical;
                results.push(summary);
            }
            Err(e) => {
                eprintln!("rust-fmi-check: {}: {e}", ex.fmu);
                failed = true;
            }
        }
    }
    let summary = json!({"fmi_crate": fmi::built_info::PKG_VERSION, "experiments": results});
    let path = out.join("summary.json");
    if let Err(e) = fs::write(&path, serde_json::to_string_pretty(&summary).unwrap() + "\n") {
        eprintln!("rust-fmi-check: {}: {e}", path.display());
        failed = true;
    }
    std::process::exit(failed as i32);
}
