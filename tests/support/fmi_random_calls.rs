// The seeded random FMI call-sequence driver shared by fmu-riser/tests/random_calls.rs and
// fmu-tensioner/tests/random_calls.rs, included with include!: each includer brings `M` (its
// FMU's model type), the exported fmi2 functions, `spec()` and `fuzz_scale()` into scope.
// ------------------------------------------------------------------------------------------------

use fmi2::abi::*;
use fmi2::description::{BaseType, Causality, VarKind};
use fmi2::Model;
use std::collections::HashSet;
use std::ffi::CString;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// One call may take at most this long before the watchdog aborts the process.
const CALL_LIMIT: Duration = Duration::from_secs(60);
/// The whole sequence.
const TOTAL_LIMIT: Duration = Duration::from_secs(240);

struct Spec {
    name: &'static str,
    seed: u64,
    calls: usize,
    /// Hostile values (NaN, infinities, extremes, random bits) for parameters too, not only for
    /// inputs; otherwise parameters get finite values near their start values.
    hostile_parameters: bool,
    /// Steps of 1e3 s and more.
    huge_steps: bool,
    /// Restore (fmi2SetFMUstate) states deserialized from corrupted bytes, and step from them.
    restore_corrupted_states: bool,
    typical_steps: &'static [f64],
    start_time: f64,
}

include!("xorshift.rs");
include!("fuzz_scale.rs");

#[derive(Clone, Copy)]
struct Var {
    vr: u32,
    causality: Causality,
    start: f64,
}

struct Vars {
    real: Vec<Var>,
    integer: Vec<Var>,
    boolean: Vec<Var>,
    string: Vec<u32>,
}

fn vars() -> Vars {
    let md = M::model_description();
    let mut v = Vars { real: vec![], integer: vec![], boolean: vec![], string: vec![] };
    for sv in &md.model_variables {
        let start = match &sv.kind {
            VarKind::Real(a) => a.start.unwrap_or(0.0),
            VarKind::Integer(a) => a.start.unwrap_or(0) as f64,
            VarKind::Enumeration(a) => a.start.unwrap_or(0) as f64,
            VarKind::Boolean(a) => a.start.map(|b| b as i32 as f64).unwrap_or(0.0),
            VarKind::String(_) => 0.0,
        };
        let var = Var { vr: sv.value_reference, causality: sv.causality, start };
        match sv.kind.base_type() {
            BaseType::Real => v.real.push(var),
            BaseType::Integer => v.integer.push(var),
            BaseType::Boolean => v.boolean.push(var),
            BaseType::String => v.string.push(sv.value_reference),
        }
    }
    v
}

/// One live instance and what the driver holds of it.
struct Inst {
    c: fmi2Component,
    /// States created by this instance and not freed (the FMU's own registry, mirrored).
    states: Vec<fmi2FMUstate>,
    /// States deserialized from corrupted bytes.
    tainted: HashSet<usize>,
    serialized: Vec<Vec<u8>>,
    start: f64,
    /// What the statuses so far say about the instance's state (steers the sequence back to
    /// stepping now and then, so that deep states are reached).
    phase: Phase,
    /// The instance runs from a state restored from corrupted bytes.
    corrupted: bool,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Phase {
    Fresh,
    Stepping,
    Broken,
}

#[derive(Default)]
struct Tally {
    calls: u64,
    by_status: [u64; 6],
    fatal_messages: Vec<String>,
    steps_ok: u64,
    instantiated: u64,
    /// Deserializations of corrupted bytes that the FMU accepted.
    corrupted_accepted: u64,
    /// Successful steps from states restored from corrupted bytes.
    steps_ok_corrupted: u64,
    /// The largest step accepted from a sound state and from a corrupted one.
    largest_step: [f64; 2],
    /// The slowest call: seconds and what it was.
    slowest: (f64, String),
}

struct Driver {
    spec: Spec,
    rng: Rng,
    vars: Vars,
    guid: CString,
    insts: Vec<Inst>,
    /// Serialized states of any instance, for cross-instance deserialization.
    bytes_pool: Vec<Vec<u8>>,
    tally: Tally,
    progress: Arc<AtomicU64>,
    current: Arc<Mutex<String>>,
    call_start: Instant,
}

const NAMES: [&std::ffi::CStr; 4] = [c"a", c"instance with spaces", c"\xc3\xa9\xe6\xbc\xa2", c"x"];

impl Driver {
    fn note(&mut self, what: impl FnOnce() -> String) {
        if let Ok(mut c) = self.current.lock() {
            *c = what();
        }
        self.call_start = Instant::now();
    }

    /// Records a returned status; panics (failing the test) on a value that is no fmi2Status.
    fn status(&mut self, f: &str, s: fmi2Status, c: fmi2Component) -> fmi2Status {
        self.tally.calls += 1;
        self.progress.fetch_add(1, Ordering::Relaxed);
        assert!((fmi2OK..=fmi2Pending).contains(&s), "{}: {f} returned {s}, not an fmi2Status (call {})", self.spec.name, self.tally.calls);
        self.tally.by_status[s as usize] += 1;
        let dt = self.call_start.elapsed().as_secs_f64();
        if dt > self.tally.slowest.0 {
            let what = self.current.lock().map(|c| c.clone()).unwrap_or_default();
            self.tally.slowest = (dt, format!("{what} -> {}", status_name(s)));
        }
        if s == fmi2Fatal && self.tally.fatal_messages.len() < 20 && !c.is_null() {
            // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
            let m = unsafe { fmi2::export::last_message::<M>(c) };
            self.tally.fatal_messages.push(format!("{f}: {m}"));
        }
        s
    }

    fn real_value(&mut self, var: Var) -> f64 {
        let hostile = self.spec.hostile_parameters || var.causality == Causality::Input;
        if hostile && self.rng.chance(0.35) {
            let r = self.rng.next();
            return match r % 14 {
                0 => f64::NAN,
                1 => f64::INFINITY,
                2 => f64::NEG_INFINITY,
                3 => 0.0,
                4 => -0.0,
                5 => 1e300,
                6 => -1e300,
                7 => 5e-324,
                8 => f64::MAX,
                9 => f64::MIN_POSITIVE,
                10 => -var.start,
                11 => var.start * 1e6,
                12 => f64::from_bits(self.rng.next()),
                _ => var.start * 1e-6,
            };
        }
        // plausible: the start value, scaled a little, or a small number for a zero start
        if var.start == 0.0 {
            (self.rng.unit() - 0.5) * 2.0
        } else {
            var.start * (0.5 + 1.5 * self.rng.unit())
        }
    }

    fn int_value(&mut self, var: Var) -> i32 {
        let hostile = self.spec.hostile_parameters || var.causality == Causality::Input;
        if hostile && self.rng.chance(0.35) {
            return match self.rng.below(7) {
                0 => i32::MIN,
                1 => i32::MAX,
                2 => -1,
                3 => 0,
                4 => 1 << 20,
                _ => self.rng.next() as i32,
            };
        }
        var.start as i32 + self.rng.below(5) as i32 - 2
    }

    fn bool_value(&mut self) -> fmi2Boolean {
        match self.rng.below(8) {
            0 => 2,
            1 => -1,
            2 => i32::MIN,
            k => (k % 2) as fmi2Boolean,
        }
    }

    /// 1 to 4 value references: mostly real ones, sometimes hostile ones.
    fn refs(&mut self, vars: &[Var]) -> Vec<u32> {
        let n = 1 + self.rng.below(4);
        (0..n)
            .map(|_| {
                if vars.is_empty() || self.rng.chance(0.1) {
                    let random = self.rng.next() as u32;
                    self.rng.pick(&[u32::MAX, 1 << 16, (1 << 16) + 1, 65535, 100_000, random])
                } else {
                    vars[self.rng.below(vars.len())].vr
                }
            })
            .collect()
    }

    fn var_of(vars: &[Var], vr: u32) -> Var {
        vars.iter().copied().find(|v| v.vr == vr).unwrap_or(Var { vr, causality: Causality::Input, start: 0.0 })
    }

    /// Where this instance is in time, asked through fmi2GetRealStatus (the host's view).
    fn time_of(&mut self, k: usize) -> f64 {
        let c = self.insts[k].c;
        let mut t = f64::NAN;
        self.note(|| "fmi2GetRealStatus(fmi2LastSuccessfulTime)".into());
        // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
        let s = unsafe { fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t) };
        self.status("fmi2GetRealStatus", s, c);
        if s == fmi2OK && t.is_finite() {
            t
        } else {
            self.insts[k].start
        }
    }

    fn step_size(&mut self) -> f64 {
        let r = self.rng.unit();
        if r < 0.85 {
            self.rng.pick(self.spec.typical_steps)
        } else if r < 0.97 {
            self.rng.pick(&[0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-9, 1e-6, 5e-324, 0.05])
        } else if self.spec.huge_steps && r < 0.975 {
            self.rng.pick(&[1e3, 1e9, 1e300, f64::MAX])
        } else {
            0.1
        }
    }

    fn instantiate(&mut self) {
        let name = self.rng.pick(&NAMES);
        let bad = self.rng.below(20);
        let cb = fmi2CallbackFunctions { logger: None, allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() };
        let guid = if bad == 0 { c"{00000000-0000-0000-0000-000000000000}".as_ptr() } else if bad == 1 { std::ptr::null() } else { self.guid.as_ptr() };
        let ty = if bad == 2 { fmi2ModelExchange } else if bad == 3 { 7 } else { fmi2CoSimulation };
        let name_p = if bad == 4 { std::ptr::null() } else if bad == 5 { c"".as_ptr() } else { name.as_ptr() };
        let cb_p: *const fmi2CallbackFunctions = if bad == 6 { std::ptr::null() } else { &cb };
        let res = if bad == 7 { c"file:///nonexistent/%ZZ".as_ptr() } else { c"".as_ptr() };
        self.note(|| format!("fmi2Instantiate(bad = {bad})"));
        // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
        let c = unsafe { fmi2Instantiate(name_p, ty, guid, res, cb_p, self.rng.below(2) as i32, self.rng.below(2) as i32) };
        self.tally.calls += 1;
        self.progress.fetch_add(1, Ordering::Relaxed);
        let dt = self.call_start.elapsed().as_secs_f64();
        if dt > self.tally.slowest.0 {
            self.tally.slowest = (dt, format!("fmi2Instantiate(bad = {bad}) -> {}", if c.is_null() { "null" } else { "an instance" }));
        }
        if bad <= 6 {
            assert!(c.is_null(), "{}: fmi2Instantiate accepted a bad argument set ({bad})", self.spec.name);
        }
        if !c.is_null() {
            self.tally.instantiated += 1;
            self.insts.push(Inst { c, states: vec![], tainted: HashSet::new(), serialized: vec![], start: self.spec.start_time, phase: Phase::Fresh, corrupted: false });
        }
    }

    fn free(&mut self, k: usize) {
        let inst = self.insts.swap_remove(k);
        self.note(|| format!("fmi2FreeInstance ({} states held)", inst.states.len()));
        // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
        unsafe { fmi2FreeInstance(inst.c) };
        self.tally.calls += 1;
        self.progress.fetch_add(1, Ordering::Relaxed);
    }

    fn corrupt(&mut self, good: &[u8]) -> Vec<u8> {
        let mut b = good.to_vec();
        match self.rng.below(6) {
            0 => {
                let n = self.rng.below(b.len() + 1);
                b.truncate(n);
            }
            1 => {
                let extra = self.rng.below(64);
                for _ in 0..extra {
                    b.push(self.rng.next() as u8);
                }
            }
            2 => {
                // random bytes after the header (magic, GUID length, GUID)
                let from = 12 + self.guid.as_bytes().len();
                for x in b.iter_mut().skip(from) {
                    *x = self.rng.next() as u8;
                }
            }
            3 => {
                // a length or count field made huge
                if b.len() > 8 {
                    let at = self.rng.below(b.len() - 8);
                    b[at..at + 8].copy_from_slice(&u64::MAX.to_le_bytes());
                }
            }
            _ => {
                let flips = 1 + self.rng.below(4);
                for _ in 0..flips {
                    if !b.is_empty() {
                        let i = self.rng.below(b.len());
                        b[i] ^= 1 << self.rng.below(8);
                    }
                }
            }
        }
        b
    }

    /// One random call on instance k (or on no instance).
    fn call(&mut self, k: usize) {
        let c = self.insts[k].c;
        let choice = self.rng.below(100);
        match choice {
            0..=2 => {
                let tol = self.rng.pick(&[0.0, 1e-6, f64::NAN, -1.0]);
                let start = if self.rng.chance(0.9) { self.spec.start_time } else { self.rng.pick(&[f64::NAN, f64::INFINITY, -1e300, 1e9]) };
                let stop_def = self.rng.below(2) as i32;
                let stop = self.rng.pick(&[start + 10.0, start + 1e-3, start - 1.0, f64::NAN, f64::INFINITY, 1e300]);
                self.note(|| format!("fmi2SetupExperiment(start {start}, stop {stop_def}:{stop})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetupExperiment(c, self.rng.below(2) as i32, tol, start, stop_def, stop) };
                if self.status("fmi2SetupExperiment", s, c) == fmi2OK && start.is_finite() {
                    self.insts[k].start = start;
                }
            }
            3..=6 => {
                self.note(|| "fmi2EnterInitializationMode".into());
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2EnterInitializationMode(c) };
                self.status("fmi2EnterInitializationMode", s, c);
            }
            7..=10 => {
                self.note(|| "fmi2ExitInitializationMode".into());
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2ExitInitializationMode(c) };
                match self.status("fmi2ExitInitializationMode", s, c) {
                    fmi2OK => self.insts[k].phase = Phase::Stepping,
                    fmi2Error | fmi2Fatal => self.insts[k].phase = Phase::Broken,
                    _ => {}
                }
            }
            11..=20 => {
                let reals = std::mem::take(&mut self.vars.real);
                let vrs = self.refs(&reals);
                let vals: Vec<f64> = vrs.iter().map(|&r| self.real_value(Self::var_of(&reals, r))).collect();
                self.vars.real = reals;
                self.note(|| format!("fmi2SetReal({vrs:?}, {vals:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
                self.status("fmi2SetReal", s, c);
            }
            21..=26 => {
                let reals = std::mem::take(&mut self.vars.real);
                let vrs = if self.rng.chance(0.5) { reals.iter().map(|v| v.vr).collect() } else { self.refs(&reals) };
                self.vars.real = reals;
                let mut out = vec![0.0; vrs.len()];
                self.note(|| format!("fmi2GetReal({} refs)", vrs.len()));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                self.status("fmi2GetReal", s, c);
            }
            27..=29 => {
                let ints = std::mem::take(&mut self.vars.integer);
                let vrs = self.refs(&ints);
                let vals: Vec<i32> = vrs.iter().map(|&r| self.int_value(Self::var_of(&ints, r))).collect();
                self.vars.integer = ints;
                self.note(|| format!("fmi2SetInteger({vrs:?}, {vals:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
                self.status("fmi2SetInteger", s, c);
            }
            30..=31 => {
                let ints = std::mem::take(&mut self.vars.integer);
                let vrs = self.refs(&ints);
                self.vars.integer = ints;
                let mut out = vec![0; vrs.len()];
                self.note(|| format!("fmi2GetInteger({vrs:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetInteger(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                self.status("fmi2GetInteger", s, c);
            }
            32..=33 => {
                let bools = std::mem::take(&mut self.vars.boolean);
                let vrs = self.refs(&bools);
                self.vars.boolean = bools;
                let vals: Vec<fmi2Boolean> = vrs.iter().map(|_| self.bool_value()).collect();
                self.note(|| format!("fmi2SetBoolean({vrs:?}, {vals:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetBoolean(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
                self.status("fmi2SetBoolean", s, c);
            }
            34 => {
                let bools = std::mem::take(&mut self.vars.boolean);
                let vrs = self.refs(&bools);
                self.vars.boolean = bools;
                let mut out = vec![0; vrs.len()];
                self.note(|| format!("fmi2GetBoolean({vrs:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetBoolean(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                self.status("fmi2GetBoolean", s, c);
            }
            35 => {
                // strings: whatever exists, plus hostile references
                let mut vrs: Vec<u32> = self.vars.string.clone();
                vrs.push(self.rng.next() as u32);
                let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
                self.note(|| format!("fmi2GetString({vrs:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetString(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                self.status("fmi2GetString", s, c);
                let vals: Vec<fmi2String> = vec![c"x".as_ptr(); vrs.len()];
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetString(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) };
                self.status("fmi2SetString", s, c);
            }
            36 => {
                // null arrays: with n = 0 allowed, with n > 0 an error
                let n = self.rng.below(2) * 3;
                self.note(|| format!("get/set with null arrays, n = {n}"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetReal(c, std::ptr::null(), n, std::ptr::null_mut()) };
                self.status("fmi2GetReal", s, c);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetReal(c, std::ptr::null(), n, std::ptr::null()) };
                self.status("fmi2SetReal", s, c);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetInteger(c, std::ptr::null(), n, std::ptr::null()) };
                self.status("fmi2SetInteger", s, c);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetBoolean(c, std::ptr::null(), n, std::ptr::null_mut()) };
                self.status("fmi2GetBoolean", s, c);
            }
            37..=64 => {
                let t = if self.rng.chance(0.9) { self.time_of(k) } else { self.rng.pick(&[f64::NAN, -1.0, 1e300, self.insts[k].start + 0.5]) };
                let h = self.step_size();
                let tainted = self.insts[k].tainted.len();
                self.note(|| format!("fmi2DoStep(t = {t}, h = {h:e}) ({tainted} tainted states held)"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2DoStep(c, t, h, self.rng.below(2) as i32) };
                match self.status("fmi2DoStep", s, c) {
                    fmi2OK => {
                        self.tally.steps_ok += 1;
                        let bad = self.insts[k].corrupted as usize;
                        self.tally.steps_ok_corrupted += bad as u64;
                        self.tally.largest_step[bad] = self.tally.largest_step[bad].max(h);
                    }
                    // a refused argument leaves the state as it was; a failed step does not
                    fmi2Error if !(h > 0.0 && h.is_finite() && t.is_finite()) => {}
                    _ => self.insts[k].phase = Phase::Broken,
                }
            }
            65 => {
                self.note(|| "fmi2CancelStep / fmi2GetStatus family".into());
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2CancelStep(c) };
                self.status("fmi2CancelStep", s, c);
                let kind = self.rng.pick(&[fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated, -1, 99]);
                let mut st = 0;
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetStatus(c, kind, if self.rng.chance(0.2) { std::ptr::null_mut() } else { &mut st }) };
                self.status("fmi2GetStatus", s, c);
                let mut b = 0;
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetBooleanStatus(c, kind, &mut b) };
                self.status("fmi2GetBooleanStatus", s, c);
                let mut i = 0;
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetIntegerStatus(c, kind, &mut i) };
                self.status("fmi2GetIntegerStatus", s, c);
                let mut r = 0.0;
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetRealStatus(c, kind, if self.rng.chance(0.2) { std::ptr::null_mut() } else { &mut r }) };
                self.status("fmi2GetRealStatus", s, c);
                let mut sp: fmi2String = std::ptr::null();
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetStringStatus(c, kind, &mut sp) };
                self.status("fmi2GetStringStatus", s, c);
            }
            66..=70 => {
                // get a new state, or overwrite one held
                let overwrite = !self.insts[k].states.is_empty() && self.rng.chance(0.3);
                let mut slot: fmi2FMUstate = if overwrite { self.insts[k].states[self.rng.below(self.insts[k].states.len())] } else { std::ptr::null_mut() };
                self.note(|| format!("fmi2GetFMUstate(overwrite = {overwrite})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetFMUstate(c, &mut slot) };
                if self.status("fmi2GetFMUstate", s, c) == fmi2OK {
                    let i = &mut self.insts[k];
                    i.tainted.remove(&(slot as usize));
                    if !i.states.contains(&slot) {
                        i.states.push(slot);
                    }
                }
                if self.rng.chance(0.05) {
                    // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                    let s = unsafe { fmi2GetFMUstate(c, std::ptr::null_mut()) };
                    self.status("fmi2GetFMUstate", s, c);
                }
            }
            71..=75 => {
                // restore a state held, one of another instance, or a made-up pointer (a freed one
                // is tried right after freeing it: later the allocator may have reused the address,
                // and the sequence would depend on it)
                let r = self.rng.below(10);
                let state: fmi2FMUstate = if r < 7 && !self.insts[k].states.is_empty() {
                    self.insts[k].states[self.rng.below(self.insts[k].states.len())]
                } else if r < 9 && self.insts.len() > 1 {
                    let other = (k + 1) % self.insts.len();
                    self.insts[other].states.first().copied().unwrap_or(0x1000 as fmi2FMUstate)
                } else {
                    // null, small, misaligned and top-of-memory values: never a state's address
                    self.rng.pick(&[std::ptr::null_mut(), 0x10 as fmi2FMUstate, 0x1001 as fmi2FMUstate, usize::MAX as fmi2FMUstate])
                };
                if self.insts[k].tainted.contains(&(state as usize)) && !self.spec.restore_corrupted_states {
                    return;
                }
                self.note(|| format!("fmi2SetFMUstate({state:p})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetFMUstate(c, state) };
                if self.status("fmi2SetFMUstate", s, c) == fmi2OK {
                    let corrupted = self.insts[k].tainted.contains(&(state as usize));
                    self.insts[k].phase = Phase::Stepping;
                    self.insts[k].corrupted = corrupted;
                }
            }
            76..=77 => {
                // free a held state (then use it once more), or a null slot
                let r = self.rng.below(4);
                let mut slot: fmi2FMUstate = if r < 3 && !self.insts[k].states.is_empty() {
                    let i = self.rng.below(self.insts[k].states.len());
                    self.insts[k].states.swap_remove(i)
                } else {
                    std::ptr::null_mut()
                };
                let held = slot;
                self.note(|| format!("fmi2FreeFMUstate({held:p})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2FreeFMUstate(c, &mut slot) };
                if self.status("fmi2FreeFMUstate", s, c) == fmi2OK && !held.is_null() {
                    self.insts[k].tainted.remove(&(held as usize));
                    assert!(slot.is_null(), "{}: fmi2FreeFMUstate did not clear the slot", self.spec.name);
                    if self.rng.chance(0.3) {
                        // use after free and double free: refused (nothing was allocated since)
                        self.note(|| format!("fmi2SetFMUstate / fmi2FreeFMUstate of the freed {held:p}"));
                        // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                        let s = unsafe { fmi2SetFMUstate(c, held) };
                        assert_ne!(self.status("fmi2SetFMUstate", s, c), fmi2OK, "{}: a freed state was restored", self.spec.name);
                        let mut again = held;
                        // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                        let s = unsafe { fmi2FreeFMUstate(c, &mut again) };
                        assert_ne!(self.status("fmi2FreeFMUstate", s, c), fmi2OK, "{}: a state was freed twice", self.spec.name);
                    }
                }
                if self.rng.chance(0.05) {
                    // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                    let s = unsafe { fmi2FreeFMUstate(c, std::ptr::null_mut()) };
                    self.status("fmi2FreeFMUstate", s, c);
                }
            }
            78..=81 => {
                // serialize a held state (right size, wrong size, null buffer)
                let Some(&state) = self.insts[k].states.first() else { return };
                let mut n = 0usize;
                self.note(|| "fmi2SerializedFMUstateSize".into());
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SerializedFMUstateSize(c, state, &mut n) };
                if self.status("fmi2SerializedFMUstateSize", s, c) != fmi2OK {
                    return;
                }
                assert!(n < 1 << 30, "{}: serialized state size {n}", self.spec.name);
                let r = self.rng.below(10);
                let size = if r == 0 { n + 1 } else if r == 1 { n.saturating_sub(1) } else { n };
                let mut buf = vec![0u8; size.max(1)];
                let p = if r == 2 { std::ptr::null_mut() } else { buf.as_mut_ptr() as *mut fmi2Byte };
                self.note(|| format!("fmi2SerializeFMUstate(size {size} of {n})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SerializeFMUstate(c, state, p, size) };
                if self.status("fmi2SerializeFMUstate", s, c) == fmi2OK {
                    buf.truncate(size);
                    if self.bytes_pool.len() < 16 {
                        self.bytes_pool.push(buf.clone());
                    } else {
                        let i = self.rng.below(16);
                        self.bytes_pool[i] = buf.clone();
                    }
                    self.insts[k].serialized.push(buf);
                    if self.insts[k].serialized.len() > 4 {
                        self.insts[k].serialized.remove(0);
                    }
                }
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SerializedFMUstateSize(c, state, std::ptr::null_mut()) };
                self.status("fmi2SerializedFMUstateSize", s, c);
            }
            82..=86 => {
                // deserialize good, corrupted, foreign or empty bytes into a new or a held slot
                let good = if !self.insts[k].serialized.is_empty() && self.rng.chance(0.7) {
                    Some(self.insts[k].serialized[self.rng.below(self.insts[k].serialized.len())].clone())
                } else if !self.bytes_pool.is_empty() {
                    Some(self.bytes_pool[self.rng.below(self.bytes_pool.len())].clone())
                } else {
                    None
                };
                let r = self.rng.below(10);
                let (bytes, corrupted) = match (good, r) {
                    (Some(g), 0..=3) => (g, false),
                    (Some(g), _) => (self.corrupt(&g), true),
                    (None, _) => (vec![self.rng.next() as u8; self.rng.below(64)], true),
                };
                let into_held = !self.insts[k].states.is_empty() && self.rng.chance(0.3);
                let mut slot: fmi2FMUstate = if into_held { self.insts[k].states[self.rng.below(self.insts[k].states.len())] } else { std::ptr::null_mut() };
                let null_buf = self.rng.chance(0.03);
                self.note(|| format!("fmi2DeSerializeFMUstate({} bytes, corrupted = {corrupted})", bytes.len()));
                let p = if null_buf { std::ptr::null() } else { bytes.as_ptr() as *const fmi2Byte };
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2DeSerializeFMUstate(c, p, bytes.len(), &mut slot) };
                if self.status("fmi2DeSerializeFMUstate", s, c) == fmi2OK {
                    let i = &mut self.insts[k];
                    if !i.states.contains(&slot) {
                        i.states.push(slot);
                    }
                    if corrupted {
                        self.tally.corrupted_accepted += 1;
                        i.tainted.insert(slot as usize);
                    } else {
                        i.tainted.remove(&(slot as usize));
                    }
                }
            }
            87..=88 => {
                self.note(|| "fmi2Reset".into());
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2Reset(c) };
                if self.status("fmi2Reset", s, c) == fmi2OK {
                    self.insts[k].phase = Phase::Fresh;
                    self.insts[k].corrupted = false;
                }
            }
            89..=90 => {
                self.note(|| "fmi2Terminate".into());
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2Terminate(c) };
                if self.status("fmi2Terminate", s, c) == fmi2OK {
                    self.insts[k].phase = Phase::Broken;
                }
            }
            91 => {
                let cats = [c"logAll".as_ptr(), c"logEvents".as_ptr(), c"nope".as_ptr(), std::ptr::null()];
                let n = self.rng.below(5);
                let p = if self.rng.chance(0.2) { std::ptr::null() } else { cats.as_ptr() };
                self.note(|| format!("fmi2SetDebugLogging(n = {n})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetDebugLogging(c, self.rng.below(2) as i32, n, p) };
                self.status("fmi2SetDebugLogging", s, c);
            }
            92..=93 => {
                let reals = std::mem::take(&mut self.vars.real);
                let vrs = self.refs(&reals);
                let vals: Vec<f64> = vrs.iter().map(|&r| self.real_value(Self::var_of(&reals, r))).collect();
                self.vars.real = reals;
                let orders: Vec<i32> = vrs.iter().map(|_| self.rng.pick(&[1, 2, 0, -1, 3, i32::MAX])).collect();
                self.note(|| format!("fmi2SetRealInputDerivatives({vrs:?}, {orders:?})"));
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetRealInputDerivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), vals.as_ptr()) };
                self.status("fmi2SetRealInputDerivatives", s, c);
                let mut out = vec![0.0; vrs.len()];
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), out.as_mut_ptr()) };
                self.status("fmi2GetRealOutputDerivatives", s, c);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetDirectionalDerivative(c, vrs.as_ptr(), vrs.len(), vrs.as_ptr(), vrs.len(), vals.as_ptr(), out.as_mut_ptr()) };
                self.status("fmi2GetDirectionalDerivative", s, c);
            }
            94 => {
                // a null component everywhere
                self.note(|| "calls on a null component".into());
                let n = std::ptr::null_mut();
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2DoStep(n, 0.0, 1e-3, 0) };
                self.status("fmi2DoStep", s, n);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2EnterInitializationMode(n) };
                self.status("fmi2EnterInitializationMode", s, n);
                let mut v = 0.0;
                let r = 0u32;
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2GetReal(n, &r, 1, &mut v) };
                self.status("fmi2GetReal", s, n);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2Reset(n) };
                self.status("fmi2Reset", s, n);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                unsafe { fmi2FreeInstance(n) };
            }
            95..=96 => self.life_cycle(k),
            _ => {
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let version = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
                assert_eq!(version.to_bytes(), b"2.0");
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let types = unsafe { std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()) };
                assert_eq!(types.to_bytes(), b"default");
                self.tally.calls += 2;
            }
        }
    }

    /// A short valid life cycle (reset first when the instance is broken), so that stepping is
    /// reached often.
    fn life_cycle(&mut self, k: usize) {
        let c = self.insts[k].c;
        if self.insts[k].phase == Phase::Broken {
            self.note(|| "fmi2Reset".into());
            // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
            let s = unsafe { fmi2Reset(c) };
            if self.status("fmi2Reset", s, c) == fmi2OK {
                self.insts[k].corrupted = false;
            }
        }
        {
            {
                self.note(|| "setup + enter + exit".into());
                let t0 = self.spec.start_time;
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2SetupExperiment(c, 0, 0.0, t0, 0, 0.0) };
                if self.status("fmi2SetupExperiment", s, c) == fmi2OK {
                    self.insts[k].start = t0;
                }
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2EnterInitializationMode(c) };
                self.status("fmi2EnterInitializationMode", s, c);
                // SAFETY: the FMU's own fmi2* functions on an instance it created (or a null one); each pointer is null or valid for the length passed, and the FMU must refuse the null ones.
                let s = unsafe { fmi2ExitInitializationMode(c) };
                self.insts[k].phase = if self.status("fmi2ExitInitializationMode", s, c) == fmi2OK { Phase::Stepping } else { Phase::Broken };
            }
        }
    }

    fn run(&mut self) {
        let t0 = Instant::now();
        while (self.tally.calls as usize) < self.spec.calls {
            assert!(t0.elapsed() < TOTAL_LIMIT * fuzz_scale(), "{}: {} calls not done after {:?}", self.spec.name, self.spec.calls, TOTAL_LIMIT);
            let r = self.rng.below(1000);
            if self.insts.is_empty() || (r < 15 && self.insts.len() < 3) {
                self.instantiate();
            } else if r < 22 {
                let k = self.rng.below(self.insts.len());
                self.free(k);
            } else {
                let k = self.rng.below(self.insts.len());
                if self.insts[k].phase != Phase::Stepping && self.rng.chance(0.2) {
                    self.life_cycle(k);
                } else {
                    self.call(k);
                }
            }
        }
        while !self.insts.is_empty() {
            self.free(0);
        }
    }
}

/// Aborts the process when no call completes within `CALL_LIMIT`, printing the call that hangs.
fn watchdog(name: &'static str, progress: Arc<AtomicU64>, current: Arc<Mutex<String>>, done: Arc<AtomicU64>) {
    std::thread::spawn(move || {
        let mut last = u64::MAX;
        let mut since = Instant::now();
        while done.load(Ordering::Relaxed) == 0 {
            std::thread::sleep(Duration::from_millis(200));
            let p = progress.load(Ordering::Relaxed);
            if p != last {
                last = p;
                since = Instant::now();
            } else if since.elapsed() > CALL_LIMIT {
                let what = current.lock().map(|c| c.clone()).unwrap_or_default();
                eprintln!("{name}: hang: call {p} has not returned after {CALL_LIMIT:?}: {what}");
                std::process::abort();
            }
        }
    });
}

#[test]
fn random_call_sequence() {
    let spec = spec();
    let name = spec.name;
    let progress = Arc::new(AtomicU64::new(0));
    let current = Arc::new(Mutex::new(String::new()));
    let done = Arc::new(AtomicU64::new(0));
    watchdog(name, progress.clone(), current.clone(), done.clone());
    let t0 = Instant::now();
    let mut d = Driver {
        rng: Rng(spec.seed),
        guid: CString::new(M::model_description().guid).unwrap(),
        spec,
        vars: vars(),
        insts: vec![],
        bytes_pool: vec![],
        tally: Tally::default(),
        progress,
        current,
        call_start: Instant::now(),
    };
    d.run();
    done.store(1, Ordering::Relaxed);
    let t = &d.tally;
    let b = t.by_status;
    eprintln!(
        "random calls: {name}: {} calls, 0 crashes, 0 hangs ({} instances, {} steps OK, {} corrupted states accepted; OK {}, Warning {}, Discard {}, Error {}, Fatal {}, Pending {}) in {:.1} s",
        t.calls,
        t.instantiated,
        t.steps_ok,
        t.corrupted_accepted,
        b[0],
        b[1],
        b[2],
        b[3],
        b[4],
        b[5],
        t0.elapsed().as_secs_f64()
    );
    eprintln!("random calls: {name}: slowest call {:.3} s: {}", t.slowest.0, t.slowest.1);
    eprintln!(
        "random calls: {name}: {} steps OK from states restored from corrupted bytes; largest step accepted {:e} s from a sound state, {:e} s from a corrupted one",
        t.steps_ok_corrupted, t.largest_step[0], t.largest_step[1]
    );
    for m in &t.fatal_messages {
        eprintln!("random calls: {name}: fmi2Fatal: {m}");
    }
    assert!(t.steps_ok > 100, "{name}: only {} successful steps: the sequence does not reach stepping", t.steps_ok);
    assert_eq!(b[4], 0, "{name}: fmi2Fatal (a panic inside the FMU) {} times: {:?}", b[4], t.fatal_messages);
}
