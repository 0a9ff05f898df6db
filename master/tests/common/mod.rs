//! Shared test helpers: an in-process slave over the oscillator model, the two-oscillator
//! test system and its exact solution, and building the oscillator FMU.
#![allow(dead_code)]

use cosim::algorithm::*;
use fmi2::Model;
use oscillator::fmu::{vr, OscillatorFmu};
use oscillator::model::expm;
use std::path::{Path, PathBuf};

/// The oscillator FMU's model driven in-process through the `Model` trait.
pub struct InProc {
    pub name: String,
    pub m: OscillatorFmu,
    pub saved: Option<OscillatorFmu>,
    pub caps: Capabilities,
}

fn err(name: &str, f: &str, e: impl std::fmt::Display) -> SlaveError {
    SlaveError::new(name, f, e.to_string())
}

impl InProc {
    pub fn new(name: &str, interpolate: bool) -> Self {
        InProc {
            name: name.into(),
            m: OscillatorFmu::instantiate(name, ""),
            saved: None,
            caps: Capabilities { can_get_and_set_state: true, can_interpolate_inputs: interpolate, max_output_derivative_order: if interpolate { 2 } else { 0 } },
        }
    }
}

impl Slave for InProc {
    fn name(&self) -> &str { &self.name }
    fn capabilities(&self) -> Capabilities { self.caps }
    fn setup_experiment(&mut self, _s: f64, _t: Option<f64>) -> Result<(), SlaveError> { Ok(()) }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> { Ok(()) }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.m.exit_initialization().map_err(|e| err(&self.name, "exit", e.message))
    }
    fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), SlaveError> {
        for (r, o) in vr.iter().zip(v.iter_mut()) { *o = self.m.get_real(*r).map_err(|e| err(&self.name, "get_real", e.message))?; }
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) { self.m.set_real(*r, *x).map_err(|e| err(&self.name, "set_real", e.message))?; }
        Ok(())
    }
    fn get_integer(&mut self, vr: &[u32], v: &mut [i32]) -> Result<(), SlaveError> {
        for (r, o) in vr.iter().zip(v.iter_mut()) { *o = self.m.get_integer(*r).map_err(|e| err(&self.name, "get_integer", e.message))?; }
        Ok(())
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) { self.m.set_integer(*r, *x).map_err(|e| err(&self.name, "set_integer", e.message))?; }
        Ok(())
    }
    fn get_boolean(&mut self, vr: &[u32], v: &mut [bool]) -> Result<(), SlaveError> {
        for (r, o) in vr.iter().zip(v.iter_mut()) { *o = self.m.get_boolean(*r).map_err(|e| err(&self.name, "get_boolean", e.message))?; }
        Ok(())
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) { self.m.set_boolean(*r, *x).map_err(|e| err(&self.name, "set_boolean", e.message))?; }
        Ok(())
    }
    fn get_string(&mut self, _vr: &[u32]) -> Result<Vec<String>, SlaveError> { Err(err(&self.name, "get_string", "no strings")) }
    fn set_string(&mut self, _vr: &[u32], _v: &[String]) -> Result<(), SlaveError> { Err(err(&self.name, "set_string", "no strings")) }
    fn set_real_input_derivatives(&mut self, vr: &[u32], order: &[i32], v: &[f64]) -> Result<(), SlaveError> {
        for ((r, o), x) in vr.iter().zip(order).zip(v) {
            self.m.set_real_input_derivative(*r, *o, *x).map_err(|e| err(&self.name, "set_real_input_derivatives", e.message))?;
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64, _nr: bool) -> Result<(), SlaveError> {
        self.m.do_step(t, h).map_err(|e| err(&self.name, "do_step", e.message))
    }
    fn save_state(&mut self) -> Result<(), SlaveError> { self.saved = Some(self.m.clone()); Ok(()) }
    fn restore_state(&mut self) -> Result<(), SlaveError> {
        self.m = self.saved.clone().ok_or_else(|| err(&self.name, "restore", "nothing saved"))?;
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), SlaveError> { Ok(()) }
}

/// The two-body test system (kinetic–kinematic exchange like riser/tensioner):
/// body 1 (mode 0): m1 ẍ1 = −k1 x1 + F, F = osc2.port.force;
/// body 2 (mode 1): m2 ẍ2 = −k2 x2 + kc e, ė = ẋ1 − ẋ2 (input port.velocity = osc1.v),
/// port.force = −kc e.
/// Start at rest with x1 = 1, x2 = 2, e = x1 − x2 = −1, so that body 1 starts in equilibrium
/// (−k1 x1 − kc e = −1 + 1 = 0): the exchanged signals v1 and F start with zero slope, the
/// situation of a co-simulation started from static equilibrium (see the derivation of the
/// start-up error in `schemes.rs`).
pub const M1: f64 = 1.0;
pub const K1: f64 = 1.0;
pub const M2: f64 = 1.0;
pub const K2: f64 = 2.0;
pub const KC: f64 = 1.0;
pub const X10: f64 = 1.0;
pub const X20: f64 = 2.0;

/// Parameter values (instance index, value reference, value) of the test system.
pub fn system_values() -> Vec<(VarRef, Value)> {
    let r = |s: usize, vr: u32| VarRef { slave: s, vr };
    vec![
        (r(0, vr::MASS), Value::Real(M1)),
        (r(0, vr::STIFFNESS), Value::Real(K1)),
        (r(0, vr::X0), Value::Real(X10)),
        (r(1, vr::MODE), Value::Integer(1)),
        (r(1, vr::MASS), Value::Real(M2)),
        (r(1, vr::STIFFNESS), Value::Real(K2)),
        (r(1, vr::COUPLING_STIFFNESS), Value::Real(KC)),
        (r(1, vr::X0), Value::Real(X20)),
        (r(1, vr::E0), Value::Real(X10 - X20)),
    ]
}

/// Connections: osc1.v → osc2.port.velocity, osc2.port.force → osc1.force.
pub fn system_links() -> Vec<Link> {
    vec![
        Link { from: VarRef { slave: 0, vr: vr::V }, to: VarRef { slave: 1, vr: vr::PORT_VELOCITY }, ty: VarType::Real },
        Link { from: VarRef { slave: 1, vr: vr::PORT_FORCE }, to: VarRef { slave: 0, vr: vr::FORCE }, ty: VarType::Real },
    ]
}

/// Exact monolithic solution (x1, x2) at time t: z = [x1, v1, x2, v2, e], ż = A z,
/// z(t) = exp(A t) z(0) (matrix exponential to round-off).
pub fn exact(t: f64) -> (f64, f64) {
    let n = 5;
    let mut a = [0.0; 25];
    a[1] = 1.0; // ẋ1 = v1
    a[n] = -K1 / M1; // v̇1 = (−k1 x1 − kc e)/m1
    a[n + 4] = -KC / M1;
    a[2 * n + 3] = 1.0; // ẋ2 = v2
    a[3 * n + 2] = -K2 / M2; // v̇2 = (−k2 x2 + kc e)/m2
    a[3 * n + 4] = KC / M2;
    a[4 * n + 1] = 1.0; // ė = v1 − v2
    a[4 * n + 3] = -1.0;
    let at: Vec<f64> = a.iter().map(|x| x * t).collect();
    let phi = expm(&at, n);
    let z0 = [X10, 0.0, X20, 0.0, X10 - X20];
    let x1: f64 = (0..n).map(|j| phi[j] * z0[j]).sum();
    let x2: f64 = (0..n).map(|j| phi[2 * n + j] * z0[j]).sum();
    (x1, x2)
}

/// Runs the test system in-process; returns (max error in x1/x2 over the communication
/// points, stats).
pub fn run_inproc(scheme: Scheme, extrapolation: u32, h: f64, stop: f64, interpolate: bool) -> (f64, RunStats) {
    let slaves: Vec<Box<dyn Slave>> = vec![Box::new(InProc::new("osc1", interpolate)), Box::new(InProc::new("osc2", interpolate))];
    let mut c = Coupling { slaves, links: system_links(), parameter_links: vec![] };
    c.initialize(0.0, Some(stop), &system_values()).unwrap();
    let cfg = RunConfig { scheme, extrapolation, start: 0.0, stop, step: h };
    let mut max_err: f64 = 0.0;
    let (stats, r) = c.run(&cfg, &mut |info, slaves| {
        let mut x1 = [0.0];
        let mut x2 = [0.0];
        slaves[0].get_real(&[vr::X], &mut x1).map_err(|e| e.to_string())?;
        slaves[1].get_real(&[vr::X], &mut x2).map_err(|e| e.to_string())?;
        let (e1, e2) = exact(info.time);
        max_err = max_err.max((x1[0] - e1).abs()).max((x2[0] - e2).abs());
        Ok(())
    });
    r.unwrap();
    (max_err, stats)
}

/// Least-squares slope of log(err) against log(h).
pub fn loglog_slope(hs: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// Workspace root (master/..).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// Builds the oscillator cdylib (cargo build -p fmu-oscillator, same profile dir as the tests)
/// once per test process and packages it into `dir/oscillator.fmu`, with the description
/// optionally modified by `edit` (for bad-input tests).
pub fn oscillator_fmu(dir: &Path, file_name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let lib = oscillator_library();
    let md = OscillatorFmu::model_description().to_xml();
    let out = dir.join(file_name);
    fmi2::package::write_fmu(&out, &edit(md), &lib, "oscillator", "<html><body>oscillator test FMU</body></html>", &[]).unwrap();
    out
}

/// Path of the built oscillator shared library: `cargo test -p cosim` builds the cdylib as a
/// dev-dependency next to the test executable (target/<profile>/); if it is missing, build it.
pub fn oscillator_library() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let exe = std::env::current_exe().unwrap();
            let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
            for cand in [profile_dir.join("liboscillator.so"), profile_dir.join("deps").join("liboscillator.so")] {
                if cand.is_file() {
                    return cand;
                }
            }
            let root = workspace_root();
            let status = std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
                .args(["build", "-p", "fmu-oscillator", "--quiet"])
                .current_dir(&root)
                .status()
                .expect("cargo build -p fmu-oscillator");
            assert!(status.success(), "building the oscillator FMU failed");
            let lib = root.join("target").join("debug").join("liboscillator.so");
            assert!(lib.is_file(), "{} missing", lib.display());
            lib
        })
        .clone()
}

// System files of the tests

/// The head of the test system files.
pub const SSD_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="two-oscillators"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
"#;

pub fn param(name: &str, ty: &str, value: &str) -> String {
    format!(r#"<ssv:Parameter name="{name}"><ssv:{ty} value="{value}"/></ssv:Parameter>"#)
}

pub fn component(name: &str, source: &str, params: &[String]) -> String {
    format!(
        r#"<ssd:Component name="{name}" source="{source}" type="application/x-fmu-sharedlibrary">
  <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
    <ssv:ParameterSet version="1.0" name="{name}-parameters"><ssv:Parameters>{}</ssv:Parameters></ssv:ParameterSet>
  </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
</ssd:Component>
"#,
        params.join("")
    )
}

pub fn connection(a: &str, b: &str) -> String {
    let (ae, ac) = a.split_once('.').unwrap();
    let (be, bc) = b.split_once('.').unwrap();
    format!(r#"<ssd:Connection startElement="{ae}" startConnector="{ac}" endElement="{be}" endConnector="{bc}"/>"#)
}

/// `ssd` with `children` added to its master annotation (before `</cosim:Master>`).
pub fn with_master(ssd: &str, children: &str) -> String {
    assert!(ssd.contains("</cosim:Master>"), "no master annotation");
    ssd.replacen("</cosim:Master>", &format!("{children}\n  </cosim:Master>"), 1)
}

/// A `<cosim:ParameterLink>` from `from` to `to` (instance.variable each).
pub fn parameter_link(from: &str, to: &str) -> String {
    format!(r#"<cosim:ParameterLink from="{from}" to="{to}"/>"#)
}

/// The two-oscillator system of tests/common as an SSD (connections, parameters, master
/// annotation with a power bond), with `extra_connections` appended.
pub fn two_oscillator_ssd(fmu: &str, extra_connections: &[String], extra_params1: &[String]) -> String {
    let mut p1 = vec![param("mass", "Real", &M1.to_string()), param("stiffness", "Real", &K1.to_string()), param("x0", "Real", &X10.to_string())];
    p1.extend_from_slice(extra_params1);
    let p2 = vec![
        param("mode", "Integer", "1"),
        param("mass", "Real", &M2.to_string()),
        param("stiffness", "Real", &K2.to_string()),
        param("coupling_stiffness", "Real", &KC.to_string()),
        param("x0", "Real", &X20.to_string()),
        param("e0", "Real", &(X10 - X20).to_string()),
    ];
    let mut cons = vec![connection("osc1.v", "osc2.port.velocity"), connection("osc2.port.force", "osc1.force")];
    cons.extend_from_slice(extra_connections);
    format!(
        r#"{SSD_HEAD}<ssd:System name="sys">
<ssd:Elements>
{}{}</ssd:Elements>
<ssd:Connections>{}</ssd:Connections>
</ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="2"/>
<ssd:Annotations><ssc:Annotation type="org.riser-cosim.master">
  <cosim:Master xmlns:cosim="urn:org.riser-cosim:master" scheme="gauss-seidel" order="osc1 osc2" extrapolation="0" step="0.01">
    <cosim:PowerBond name="spring" forceOutput="osc2.port.force" forceInput="osc1.force" velocityOutput="osc1.v" velocityInput="osc2.port.velocity"/>
    <cosim:ConsistencyCheck a="osc1.x_start" b="osc1.x0" relativeTolerance="0.005" fix="set osc1.x0"/>
  </cosim:Master>
</ssc:Annotation></ssd:Annotations>
</ssd:SystemStructureDescription>
"#,
        component("osc1", fmu, &p1),
        component("osc2", fmu, &p2),
        cons.join("\n")
    )
}

/// One oscillator instance `osc1` of `fmu` over [0, `stop`], with the master annotation's `step` and
/// extra `master` children (open inputs, bounds, …): the system of the CLI-level tests.
pub fn one_oscillator_ssd(name: &str, fmu: &str, stop: f64, step: f64, master: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="{name}"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">
<ssd:System name="sys"><ssd:Elements>
<ssd:Component name="osc1" source="{fmu}" type="application/x-fmu-sharedlibrary"/>
</ssd:Elements></ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="{stop}"/>
<ssd:Annotations><ssc:Annotation type="org.riser-cosim.master"><cosim:Master xmlns:cosim="urn:org.riser-cosim:master" step="{step}">{master}</cosim:Master></ssc:Annotation></ssd:Annotations>
</ssd:SystemStructureDescription>
"#
    )
}
