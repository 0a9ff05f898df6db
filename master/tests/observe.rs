//! Read-only observation: every watched variable is read once per communication step, in one
//! grouped call per slave and type, and a real output the exchange has just read is not read
//! again. The calls are counted on the two-oscillator system by a slave wrapper that logs them.

mod common;
use common::*;
use cosim::algorithm::*;
use oscillator::fmu::vr;
use std::sync::{Arc, Mutex};

#[derive(Clone, Debug, PartialEq)]
enum Call {
    Get { slave: usize, vrs: Vec<u32> },
    DoStep { slave: usize },
    Observer,
    Other,
}

/// Forwards to the in-process oscillator and logs each call.
struct Logged {
    inner: InProc,
    index: usize,
    log: Arc<Mutex<Vec<Call>>>,
}

impl Logged {
    fn push(&self, c: Call) {
        self.log.lock().unwrap().push(c);
    }
    fn get(&self, vrs: &[u32]) {
        self.push(Call::Get { slave: self.index, vrs: vrs.to_vec() });
    }
}

impl Slave for Logged {
    fn name(&self) -> &str { self.inner.name() }
    fn capabilities(&self) -> Capabilities { self.inner.capabilities() }
    fn setup_experiment(&mut self, s: f64, t: Option<f64>) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.setup_experiment(s, t) }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.enter_initialization_mode() }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.exit_initialization_mode() }
    fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), SlaveError> { self.get(vr); self.inner.get_real(vr, v) }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.set_real(vr, v) }
    fn get_integer(&mut self, vr: &[u32], v: &mut [i32]) -> Result<(), SlaveError> { self.get(vr); self.inner.get_integer(vr, v) }
    fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.set_integer(vr, v) }
    fn get_boolean(&mut self, vr: &[u32], v: &mut [bool]) -> Result<(), SlaveError> { self.get(vr); self.inner.get_boolean(vr, v) }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.set_boolean(vr, v) }
    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>, SlaveError> { self.get(vr); self.inner.get_string(vr) }
    fn set_string(&mut self, vr: &[u32], v: &[String]) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.set_string(vr, v) }
    fn set_real_input_derivatives(&mut self, vr: &[u32], o: &[i32], v: &[f64]) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.set_real_input_derivatives(vr, o, v) }
    fn do_step(&mut self, t: f64, h: f64, nr: bool) -> Result<(), SlaveError> { self.push(Call::DoStep { slave: self.index }); self.inner.do_step(t, h, nr) }
    fn save_state(&mut self) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.save_state() }
    fn restore_state(&mut self) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.restore_state() }
    fn terminate(&mut self) -> Result<(), SlaveError> { self.push(Call::Other); self.inner.terminate() }
}

/// Real variables of the oscillator a recorder of "every variable" watches (outputs, inputs,
/// parameters), and its integer.
const REALS: [u32; 12] = [vr::MASS, vr::STIFFNESS, vr::X0, vr::FORCE, vr::PORT_VELOCITY, vr::X, vr::V, vr::A, vr::PORT_FORCE, vr::ENERGY, vr::X_START, vr::E0];

/// The two-oscillator system over [0, 0.05] s, initialized, with every call logged.
fn logged_coupling() -> (Coupling, Arc<Mutex<Vec<Call>>>) {
    let log = Arc::new(Mutex::new(Vec::new()));
    let slaves: Vec<Box<dyn Slave>> = (0..2)
        .map(|i| Box::new(Logged { inner: InProc::new(&format!("osc{}", i + 1), false), index: i, log: log.clone() }) as Box<dyn Slave>)
        .collect();
    let mut c = Coupling { slaves, links: system_links(), parameter_links: vec![] };
    c.initialize(0.0, Some(0.05), &system_values()).unwrap();
    (c, log)
}

fn run_logged(scheme: Scheme) -> (Vec<Call>, usize) {
    let (mut c, log) = logged_coupling();
    let mut watch = Watch::new();
    let mut handles = Vec::new();
    for s in 0..2 {
        for &v in &REALS {
            handles.push(watch.add(VarRef { slave: s, vr: v }, VarType::Real));
        }
        handles.push(watch.add(VarRef { slave: s, vr: vr::MODE }, VarType::Integer));
    }
    // a power bond watches four variables that the recorder watches too
    let bond = [(1, vr::PORT_FORCE), (0, vr::FORCE), (0, vr::V), (1, vr::PORT_VELOCITY)];
    for (s, v) in bond {
        let h = watch.add(VarRef { slave: s, vr: v }, VarType::Real);
        assert!(handles.contains(&h), "the same variable must get the same handle");
    }
    let watched = watch.len();
    log.lock().unwrap().clear();
    let cfg = RunConfig { scheme, extrapolation: 0, start: 0.0, stop: 0.05, step: 0.01 };
    let l2 = log.clone();
    let (_, r) = c.run_observed(&cfg, &watch, &mut |_, obs| {
        // the values are there: x of osc1 starts at X10
        let _ = obs.real(handles[5]);
        l2.lock().unwrap().push(Call::Observer);
        Ok(())
    });
    r.unwrap();
    let calls = log.lock().unwrap().clone();
    (calls, watched)
}

/// The calls of each communication step: from after one observer call to the next one.
fn steps(calls: &[Call]) -> Vec<&[Call]> {
    let marks: Vec<usize> = calls.iter().enumerate().filter(|(_, c)| **c == Call::Observer).map(|(i, _)| i).collect();
    marks.windows(2).map(|w| &calls[w[0] + 1..w[1]]).collect()
}

#[test]
fn observers_read_each_variable_once_per_step_and_no_exchanged_output_twice() {
    for scheme in [Scheme::Jacobi, Scheme::GaussSeidel { order: vec![] }] {
        let (calls, watched) = run_logged(scheme.clone());
        let steps = steps(&calls);
        assert_eq!(steps.len(), 5, "{scheme:?}");
        for (n, step) in steps.iter().enumerate() {
            let mut seen: Vec<(usize, u32)> = Vec::new();
            let mut get_calls = 0;
            for c in step.iter() {
                if let Call::Get { slave, vrs } = c {
                    get_calls += 1;
                    for v in vrs {
                        assert!(!seen.contains(&(*slave, *v)), "{scheme:?} step {n}: osc{} vr {v} read twice: {step:?}", slave + 1);
                        seen.push((*slave, *v));
                    }
                }
            }
            // every watched variable is read in the step, exactly once
            assert_eq!(seen.len(), watched, "{scheme:?} step {n}");
            // exchange: one grouped get_real per slave (osc1.v, osc2.port.force); observation:
            // per slave one get_real of the other reals and one get_integer
            assert_eq!(get_calls, 2 + 2 * 2, "{scheme:?} step {n}: {step:?}");
        }
    }
}

#[test]
fn iterated_observation_adds_no_read_of_an_exchanged_output() {
    let (calls, _) = run_logged(Scheme::Iterated { rel_tol: 1e-9, max_iter: 20, acceleration: Acceleration::Aitken });
    for (n, step) in steps(&calls).iter().enumerate() {
        // after the last doStep of the step: the exchange read and the observation
        let last = step.iter().rposition(|c| matches!(c, Call::DoStep { .. })).unwrap();
        let mut seen: Vec<(usize, u32)> = Vec::new();
        for c in &step[last + 1..] {
            if let Call::Get { slave, vrs } = c {
                for v in vrs {
                    assert!(!seen.contains(&(*slave, *v)), "step {n}: osc{} vr {v} read twice", slave + 1);
                    seen.push((*slave, *v));
                }
            }
        }
    }
}

/// A decimated recorder's variables (Watch::add_sampled) are read on the recorded points only:
/// with sampling every 2nd of 5 steps, the reads of osc1.x happen after steps 0, 2, 4 and 5.
#[test]
fn sampled_variables_are_read_on_recorded_points_only() {
    let (mut c, log) = logged_coupling();
    let mut watch = Watch::new();
    watch.sample_every(2);
    let x = watch.add_sampled(VarRef { slave: 0, vr: vr::X }, VarType::Real);
    log.lock().unwrap().clear();
    let cfg = RunConfig { scheme: Scheme::Jacobi, extrapolation: 0, start: 0.0, stop: 0.05, step: 0.01 };
    let l2 = log.clone();
    let mut seen = Vec::new();
    let (_, r) = c.run_observed(&cfg, &watch, &mut |info, obs| {
        seen.push((info.step_index, obs.real(x)));
        l2.lock().unwrap().push(Call::Observer);
        Ok(())
    });
    r.unwrap();
    let calls = log.lock().unwrap().clone();
    let marks: Vec<usize> = calls.iter().enumerate().filter(|(_, c)| **c == Call::Observer).map(|(i, _)| i).collect();
    let mut read_at = Vec::new();
    let mut from = 0;
    for (n, &m) in marks.iter().enumerate() {
        if calls[from..m].iter().any(|c| matches!(c, Call::Get { slave: 0, vrs } if vrs.contains(&vr::X))) {
            read_at.push(n as u64);
        }
        from = m + 1;
    }
    assert_eq!(read_at, vec![0, 2, 4, 5]);
    assert_eq!(seen.len(), 6);
}
