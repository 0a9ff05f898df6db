//! riser_platform through its C interface, in process: parameter errors name the FMI variable,
//! NaN inputs are refused with the state kept, FMU state round trips are bit-identical.

use fmi2::abi::*;
use fmi2::Model;
use riser_platform::fmu::fmi2_exports::*;
use riser_platform::fmu::{RiserFmu, TABLE};
use std::ffi::CString;

struct Fmu(fmi2Component);

impl Fmu {
    fn new() -> Fmu {
        let guid = CString::new(RiserFmu::model_description().guid).unwrap();
        let cb = fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() };
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        let c = unsafe { fmi2Instantiate(c"riser".as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"".as_ptr(), &cb, 0, 0) };
        assert!(!c.is_null());
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2SetupExperiment(c, 0, 0.0, -8.0, 0, 0.0) }, fmi2OK);
        Fmu(c)
    }
    fn msg(&self) -> String {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2::export::last_message::<RiserFmu>(self.0) }
    }
    fn set(&self, name: &str, v: f64) -> fmi2Status {
        let r = TABLE.real_vr(name).unwrap();
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2SetReal(self.0, &r, 1, &v) }
    }
    fn get(&self, name: &str) -> f64 {
        let r = TABLE.real_vr(name).unwrap();
        let mut v = f64::NAN;
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2GetReal(self.0, &r, 1, &mut v) }, fmi2OK, "{}", self.msg());
        v
    }
    fn init(&self) -> fmi2Status {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2EnterInitializationMode(self.0) }, fmi2OK);
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2ExitInitializationMode(self.0) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2FreeInstance(self.0) }
    }
}

#[test]
fn bad_parameters_name_the_fmi_variable() {
    for (name, value) in [("riser.wall", -0.01), ("cylinder.y0", 4.0), ("riser.z_top", -200.0)] {
        let f = Fmu::new();
        assert_eq!(f.set(name, value), fmi2OK);
        assert_eq!(f.init(), fmi2Error, "{} = {} accepted", name, value);
        assert!(f.msg().contains(&format!("'{}'", name)), "message for {} does not name it: {}", name, f.msg());
    }
    let f = Fmu::new();
    let r = TABLE.integer_vr("riser.n_segments").unwrap();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetInteger(f.0, &r, 1, &0) }, fmi2OK);
    assert_eq!(f.init(), fmi2Error);
    assert!(f.msg().contains("'riser.n_segments'"), "{}", f.msg());
}

/// Regression (issue 13): integer parameters were clamped before they were checked, so
/// `riser.n_segments = -5` was reported as "= 0 must lie in [2, 2000]". A negative count is now
/// reported as given, for each count.
#[test]
fn negative_count_is_reported_as_given_not_clamped() {
    for name in ["riser.n_segments", "spar.strips", "mooring.n_lines", "waves.n_components"] {
        let f = Fmu::new();
        let r = TABLE.integer_vr(name).unwrap();
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2SetInteger(f.0, &r, 1, &-5) }, fmi2OK);
        assert_eq!(f.init(), fmi2Error, "{name}");
        assert!(f.msg().contains(&format!("'{name}' = -5")), "{name}: {}", f.msg());
    }
}

/// Regression (issue 13): `waves.seed` was cast before it was checked (`v as u32 as u64`), so a
/// negative seed was silently taken as 2^32 - 5. It is now refused, as given.
#[test]
fn a_negative_wave_seed_is_refused_not_wrapped() {
    let f = Fmu::new();
    let r = TABLE.integer_vr("waves.seed").unwrap();
    // SAFETY: the FMU's own function, on a handle it made, with pointers to locals.
    assert_eq!(unsafe { fmi2SetInteger(f.0, &r, 1, &-5) }, fmi2OK);
    assert_eq!(f.init(), fmi2Error);
    assert!(f.msg().contains("'waves.seed' = -5 is not valid"), "{}", f.msg());
}

/// The variables the coupling contract (docs/model.md §3) names are all there.
#[test]
fn model_description_lists_the_contract_variables() {
    let md = RiserFmu::model_description();
    for name in [
        "winch.payout_rate", "winch.payout", "disconnect", "winch.tension", "winch.accel", "platform.surge", "platform.heave",
        "platform.pitch", "platform.accel_z", "riser.top_tension", "endstop.force", "lmrp.x", "lmrp.z", "lmrp.vz",
        "lmrp.clearance", "connector.force", "ufj.angle", "lfj.angle", "wave.elevation", "disconnected",
        "platform.hull_mass", "riser.stack_mass", "winch.tension_start",
    ] {
        assert!(md.variable(name).is_some(), "variable {} missing", name);
    }
}

#[test]
fn calculated_parameters_and_state_round_trip() {
    let f = Fmu::new();
    assert_eq!(f.init(), fmi2OK, "{}", f.msg());
    // the ballast balance of docs/reference-case.md: 966.0 t displaced less (wire + mooring)/g
    let hull = f.get("platform.hull_mass");
    assert!(hull > 8.0e5 && hull < 9.66e5, "{}", hull);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    let step = |t: f64| assert_eq!(unsafe { fmi2DoStep(f.0, t, 1e-3, 1) }, fmi2OK, "{}", f.msg());
    for k in 0..200 {
        step(-8.0 + k as f64 * 1e-3);
    }
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2GetFMUstate(f.0, &mut s) }, fmi2OK);
    assert_eq!(f.set("winch.payout_rate", f64::NAN), fmi2Error);
    assert!(f.msg().contains("winch.payout_rate"), "{}", f.msg());
    assert_eq!(f.set("winch.payout_rate", 0.05), fmi2OK);
    let t1 = -8.0 + 200.0 * 1e-3;
    for k in 0..300 {
        step(t1 + k as f64 * 1e-3);
    }
    let a = (f.get("winch.tension"), f.get("platform.heave"), f.get("riser.top_tension"));
    // The inputs are part of the saved state: restoring brings back payout rate 0, so set it again.
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetFMUstate(f.0, s) }, fmi2OK);
    assert_eq!(f.set("winch.payout_rate", 0.05), fmi2OK);
    for k in 0..300 {
        step(t1 + k as f64 * 1e-3);
    }
    assert_eq!((f.get("winch.tension"), f.get("platform.heave"), f.get("riser.top_tension")), a);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut s) }, fmi2OK);
}

// ---- Regression tests for fuzzing findings: fmi2DoStep never returned. Each test runs under a
// watchdog, so that a hang fails the test binary instead of stalling it.

/// Aborts the test process if the guard is still alive after `secs` seconds.
struct Watchdog(Option<std::sync::mpsc::Sender<()>>);

impl Watchdog {
    fn new(name: &'static str, secs: u64) -> Watchdog {
        let (tx, rx) = std::sync::mpsc::channel::<()>();
        std::thread::spawn(move || {
            if let Err(std::sync::mpsc::RecvTimeoutError::Timeout) = rx.recv_timeout(std::time::Duration::from_secs(secs)) {
                // straight to stderr: the test harness captures eprintln! and would lose it
                use std::io::Write;
                let _ = writeln!(std::io::stderr(), "{name}: still running after {secs} s: the FMU hangs");
                std::process::abort();
            }
        });
        Watchdog(Some(tx))
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        if let Some(tx) = self.0.take() {
            let _ = tx.send(());
        }
    }
}

impl Fmu {
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2DoStep(self.0, t, h, 1) }
    }
    fn get_state(&self, s: &mut fmi2FMUstate) {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2GetFMUstate(self.0, s) }, fmi2OK, "{}", self.msg());
    }
    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(self.0, s, &mut n) }, fmi2OK, "{}", self.msg());
        let mut b = vec![0u8; n];
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        assert_eq!(unsafe { fmi2SerializeFMUstate(self.0, s, b.as_mut_ptr() as *mut fmi2Byte, n) }, fmi2OK, "{}", self.msg());
        b
    }
    fn deserialize(&self, b: &[u8], s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2DeSerializeFMUstate(self.0, b.as_ptr() as *const fmi2Byte, b.len(), s) }
    }
    fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
        // with pointers to locals valid for the lengths passed.
        unsafe { fmi2SetFMUstate(self.0, s) }
    }
}

/// `solver.dt_internal` = 5e-324 or 1e-12 made a 1 ms communication step need 1e9 … 2e320
/// internal steps (`cosim run --set riser.solver.dt_internal=1e-12` never finished). Such values
/// are now refused at fmi2ExitInitializationMode, naming the variable; and with the smallest
/// allowed internal step, a communication step that would need more internal steps than the
/// budget fails at once with fmi2Error, naming `solver.dt_internal` and the numbers, and the state
/// is kept.
#[test]
fn tiny_dt_internal_is_rejected_not_hang() {
    let _w = Watchdog::new("tiny_dt_internal_is_rejected_not_hang", 60);
    for dt in [5e-324, 1e-300, 1e-12, 1e-9] {
        let f = Fmu::new();
        assert_eq!(f.set("solver.dt_internal", dt), fmi2OK);
        let (st, msg) = (f.init(), f.msg());
        // whatever the initialisation said, a step must return (here the old code hung)
        let _ = f.step(-8.0, 1e-3);
        assert_eq!(st, fmi2Error, "solver.dt_internal = {dt:e} accepted");
        assert!(msg.contains("'solver.dt_internal'"), "{msg}");
        eprintln!("{msg}");
    }
    // The smallest allowed internal step: a 1 ms step is fine, a 100 s step (1e9 internal steps)
    // exceeds the budget and is refused before any work; the state is unchanged afterwards.
    let f = Fmu::new();
    assert_eq!(f.set("solver.dt_internal", 1e-7), fmi2OK);
    assert_eq!(f.init(), fmi2OK, "{}", f.msg());
    assert_eq!(f.step(-8.0, 1e-3), fmi2OK, "{}", f.msg());
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    f.get_state(&mut s);
    let before = f.get("riser.top_tension");
    let t0 = std::time::Instant::now();
    assert_eq!(f.step(-8.0 + 1e-3, 100.0), fmi2Error);
    assert!(t0.elapsed().as_secs_f64() < 1.0, "the refused step took {:?}", t0.elapsed());
    let m = f.msg();
    eprintln!("{m}");
    assert!(m.contains("solver.dt_internal") && m.contains("1000000000") && m.contains("1e-7"), "{m}");
    assert_eq!(f.set_state(s), fmi2OK, "{}", f.msg());
    assert_eq!(f.get("riser.top_tension"), before);
    assert_eq!(f.step(-8.0 + 1e-3, 1e-3), fmi2OK, "{}", f.msg());
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut s) }, fmi2OK);
}

/// `riser.E` or `winch.EA` = 1e300 made the automatic internal step ~1e-148 s. Stiffness
/// parameters now have physically plausible ranges, checked at initialisation and naming the
/// variable; so do the other parameters that set the internal step or the cost of a step.
#[test]
fn huge_stiffness_is_rejected_not_hang() {
    let _w = Watchdog::new("huge_stiffness_is_rejected_not_hang", 60);
    for (name, v) in [
        ("riser.E", 1e300),
        ("riser.E", 1e13),
        ("riser.E", 1e3),
        ("winch.EA", 1e300),
        ("winch.EA", 1e14),
        ("winch.EA", 1.0),
        ("guide.stiffness", 1e300),
        ("endstop.k", 1e300),
        ("guide.damping", 1e300),
        ("winch.damping", 1e300),
        ("riser.damping_ratio", 1e300),
        ("riser.density", 1e-300),
        ("lmrp.mass", 1e-300),
        ("mooring.EA", 1e300),
        ("solver.fluid_dt", 1e-300),
        ("solver.dt_internal", 1e300),
    ] {
        let f = Fmu::new();
        assert_eq!(f.set(name, v), fmi2OK);
        let (st, msg) = (f.init(), f.msg());
        let _ = f.step(-8.0, 1e-3); // must return whatever the initialisation said
        assert_eq!(st, fmi2Error, "{name} = {v:e} accepted");
        assert!(msg.contains(&format!("'{name}'")), "message for {name} = {v:e} does not name it: {msg}");
        eprintln!("{msg}");
    }
}

/// One flipped bit in a serialized FMU state (fmi2DeSerializeFMUstate re-checked nothing) could
/// make the restored internal step tiny or a stiffness huge, and the next fmi2DoStep never
/// returned. The restored state is now re-validated; whatever the flip, fmi2DeSerializeFMUstate
/// either refuses the bytes (fmi2Error, the slot and the instance keep their previous state) or
/// the next fmi2DoStep returns promptly with OK or an error.
#[test]
fn flipped_bit_in_serialized_state_is_rejected_not_hang() {
    let _w = Watchdog::new("flipped_bit_in_serialized_state_is_rejected_not_hang", 300);
    let f = Fmu::new();
    // regular waves, so that the fluid samples are part of the state
    let r = TABLE.integer_vr("waves.kind").unwrap();
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2SetInteger(f.0, &r, 1, &1) }, fmi2OK);
    assert_eq!(f.init(), fmi2OK, "{}", f.msg());
    let h = 1e-3;
    let mut t = -8.0;
    for _ in 0..5 {
        assert_eq!(f.step(t, h), fmi2OK, "{}", f.msg());
        t += h;
    }
    let dt_used = f.get("solver.dt_used");
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    f.get_state(&mut s);
    let good = f.serialize(s);
    // The unmodified bytes restore exactly.
    let mut r: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.deserialize(&good, &mut r), fmi2OK, "{}", f.msg());
    assert_eq!(f.serialize(r), good);

    // The flips that hung before: exponent bits of the stored internal step (tiny), of
    // riser.E and winch.EA (huge or tiny) and of solver.dt_internal = 0 (a denormal or huge step).
    let mut flips: Vec<(usize, u8)> = Vec::new();
    for v in [dt_used, 207e9, 1e8] {
        let pat = v.to_le_bytes();
        let hits: Vec<usize> = good.windows(8).enumerate().filter(|(_, w)| *w == pat).map(|(k, _)| k).collect();
        assert!(!hits.is_empty(), "{v:e} not found in the serialized state");
        for k in hits {
            for bit in 52..63usize {
                flips.push((k + bit / 8, 1 << (bit % 8)));
            }
        }
    }
    // then every byte of the state, one bit each (rotating through the bit positions)
    for k in 0..good.len() {
        flips.push((k, 1 << (k % 8)));
    }
    let (mut refused, mut stepped_ok, mut step_err) = (0, 0, 0);
    for (k, mask) in flips {
        let mut b = good.clone();
        b[k] ^= mask;
        let st = f.deserialize(&b, &mut r);
        if st != fmi2OK {
            refused += 1;
            // the slot still holds the previous (good) state
            assert_eq!(f.serialize(r), good, "a refused deserialisation changed the slot (byte {k})");
            continue;
        }
        // restore the flipped state in the instance and step: must return promptly
        if f.set_state(r) != fmi2OK {
            refused += 1;
        } else {
            let t0 = std::time::Instant::now();
            if f.step(t, h) == fmi2OK {
                stepped_ok += 1;
            } else {
                step_err += 1;
            }
            assert!(t0.elapsed().as_secs_f64() < 5.0, "byte {k} mask {mask:#x}: the step took {:?}", t0.elapsed());
        }
        // back to the good state in the slot
        assert_eq!(f.deserialize(&good, &mut r), fmi2OK, "{}", f.msg());
    }
    eprintln!("flipped bits: {refused} refused, {stepped_ok} stepped OK, {step_err} step errors (state {} bytes)", good.len());
    // the instance still works from the good state
    assert_eq!(f.set_state(s), fmi2OK, "{}", f.msg());
    assert_eq!(f.step(t, h), fmi2OK, "{}", f.msg());
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut s) }, fmi2OK);
    // SAFETY: the FMU's own function, on a handle it made (or a null or unknown one it must refuse),
    // with pointers to locals valid for the lengths passed.
    assert_eq!(unsafe { fmi2FreeFMUstate(f.0, &mut r) }, fmi2OK);
}

/// Regression (issue 8): a master that adds its steps up (`time += h`, as FMPy, ecos and
/// OMSimulator do) passes communication points some 1e-11 s off the grid that a master counting
/// steps (cosim, libcosim) passes. The waves were evaluated at that time, so the two masters got
/// answers that differed in the last bits, and waves-3.5m's end-stop hits made 1e-3 of the wire
/// tension of it. The FMU now evaluates its forcing on a 1 ns grid: both clocks must give
/// bit-identical outputs.
#[test]
fn a_master_that_adds_up_its_steps_gets_the_answer_of_one_that_counts_them() {
    let mut t_sum = T0;
    let summed: Vec<(f64, f64)> = (0..4000)
        .map(|_| {
            let t = t_sum;
            t_sum += H;
            (t, H)
        })
        .collect();
    let off_grid = same_outputs_as_a_counting_master(&summed);
    // the test means something only if the two clocks really parted
    assert!(off_grid > summed.len() / 2, "the summed clock left the grid at only {off_grid} of {} steps", summed.len());
}

/// Regression (issue 8): libcosim and OMSimulator pass a communication step that differs from
/// 1 ms in its last bits (a difference of two times, or a conversion from integer nanoseconds),
/// and the FMUs integrated over exactly that: libcosim's waves-3.5m differed from cosim's by
/// 2.8e-7, its calm-disconnect by 5.7e-10. The FMU now takes a step within 1e-9 of a whole number
/// of nanoseconds as that number: a master that passes `t_next - t` gets the outputs of one that
/// passes h.
#[test]
fn a_master_that_passes_the_step_as_a_difference_of_times_gets_the_same_answer() {
    let differenced: Vec<(f64, f64)> = (0..3000).map(|k| (T0 + k as f64 * H, (T0 + (k + 1) as f64 * H) - (T0 + k as f64 * H))).collect();
    let inexact = same_outputs_as_a_counting_master(&differenced);
    // the test means something only if the differences really are not 1 ms
    assert!(inexact > differenced.len() / 2, "t_next - t was inexact at only {inexact} of {} steps", differenced.len());
}

const T0: f64 = -8.0; // Fmu::new's start time
const H: f64 = 1e-3;

/// Two riser FMUs in 3.5 m regular waves from T0: one stepped as cosim does (t = T0 + k·H, step H),
/// the other with the communication points and steps of `other`. Every output the tensioner sees
/// must be bit-identical after each step. Returns at how many steps `other` differed from the
/// counted (t, H), and checks that the waves move the platform (else the comparison proves nothing).
fn same_outputs_as_a_counting_master(other: &[(f64, f64)]) -> usize {
    let counted = Fmu::new();
    let b = Fmu::new();
    for f in [&counted, &b] {
        assert_eq!(f.set("waves.height", 3.5), fmi2OK);
        assert_eq!(f.set("waves.ramp_start", T0), fmi2OK); // the waves from the start
        let r = TABLE.integer_vr("waves.kind").unwrap();
        // SAFETY: the FMU's own function, on a handle it made, with pointers to locals.
        assert_eq!(unsafe { fmi2SetInteger(f.0, &r, 1, &1) }, fmi2OK);
        assert_eq!(f.init(), fmi2OK, "{}", f.msg());
    }
    let mut differed = 0;
    for (k, &(t, h)) in other.iter().enumerate() {
        let t_count = T0 + k as f64 * H;
        differed += usize::from(t != t_count || h != H);
        for (f, t, h) in [(&counted, t_count, H), (&b, t, h)] {
            // SAFETY: the FMU's own function, on a handle it made.
            assert_eq!(unsafe { fmi2DoStep(f.0, t, h, 1) }, fmi2OK, "{}", f.msg());
        }
        for name in ["winch.tension", "winch.accel", "platform.accel_z", "riser.top_tension"] {
            let (x, y) = (counted.get(name), b.get(name));
            assert_eq!(x.to_bits(), y.to_bits(), "{name} at step {k} (t = {t}, h = {h}): counted {x}, other {y}");
        }
    }
    assert!(counted.get("platform.accel_z").abs() > 1e-3, "no waves: the comparison proves nothing");
    differed
}
