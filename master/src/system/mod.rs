//! SSP 1.0 system files: `.ssd` (SystemStructureDescription), `.ssv` parameter sets, and
//! `.ssp` archives (zip with `SystemStructure.ssd` and `resources/`).
//!
//! Only a flat system of FMU components is supported (no nested systems, no signal
//! dictionaries, no parameter mappings). Master settings are read from an
//! `ssc:Annotation type="org.riser-cosim.master"` so that other SSP tools ignore them:
//!
//! ```xml
//! <ssd:Annotations>
//!   <ssc:Annotation type="org.riser-cosim.master">
//!     <cosim:Master xmlns:cosim="urn:org.riser-cosim:master" scheme="gauss-seidel"
//!         order="riser tensioner" extrapolation="0" step="0.001">
//!       <cosim:ConsistencyCheck a="riser.winch.tension" b="tensioner.cylinder.force_start"
//!           relativeTolerance="0.005" fix="..."/>
//!       <cosim:PowerBond name="rod" forceOutput="riser.winch.tension"
//!           forceInput="tensioner.rod.force" velocityOutput="tensioner.piston.velocity"
//!           velocityInput="riser.winch.payout_rate"/>
//!       <cosim:ParameterLink from="tensioner.cylinder.force_start" to="riser.winch.tension_start"/>
//!       <cosim:Criterion name="LMRP clears the BOP" variable="riser.lmrp.clearance" statistic="min"
//!           sense="atLeast" limit="0" while="riser.disconnected" reference="..."/>
//!     </cosim:Master>
//!   </ssc:Annotation>
//! </ssd:Annotations>
//! ```

pub mod links;

use crate::algorithm::{Link, Value, VarRef, VarType};
use crate::import::{self, Fmu, ImportError, Instance};
use fmi2::description::{Causality, ScalarVariable, VarKind};
use fmi2::xml::Element;
use std::path::{Path, PathBuf};

/// The annotation type of this master's settings.
pub const ANNOTATION_TYPE: &str = "org.riser-cosim.master";
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// A user's mistake in a system file or on the command line.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    #[error("{}: {message}", file.display())]
    File { file: PathBuf, message: String },
    #[error(transparent)]
    Import(#[from] ImportError),
    #[error("{}: {message}", file.display())]
    Check { file: PathBuf, message: String },
}

fn file_err(file: &Path, message: impl Into<String>) -> SystemError {
    SystemError::File { file: file.to_path_buf(), message: message.into() }
}

/// A parameter value from a parameter set (or `--set`).
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterValue {
    /// Variable name inside the component.
    pub name: String,
    pub value: Value,
    pub unit: Option<String>,
    /// Where it came from (file or "--set").
    pub origin: String,
}

/// A connector declared in the system file.
#[derive(Clone, Debug, PartialEq)]
pub struct ConnectorDef {
    pub name: String,
    pub kind: String,
    pub ty: Option<VarType>,
    pub unit: Option<String>,
}

/// A component (FMU instance).
#[derive(Clone, Debug, PartialEq)]
pub struct ComponentDef {
    pub name: String,
    /// The FMU path as written.
    pub source: String,
    /// The FMU path resolved against the system file's directory.
    pub path: PathBuf,
    /// How messages name the FMU: `path`, or `archive.ssp!/entry` for an FMU inside an .ssp.
    pub shown: PathBuf,
    pub connectors: Vec<ConnectorDef>,
    pub parameters: Vec<ParameterValue>,
}

/// A connection as written.
#[derive(Clone, Debug, PartialEq)]
pub struct ConnectionDef {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

impl ConnectionDef {
    pub fn describe(&self) -> String {
        format!("{}.{} → {}.{}", self.start_element, self.start_connector, self.end_element, self.end_connector)
    }
}

/// A parameter link (`<cosim:ParameterLink from="instance.variable" to="instance.variable"/>`):
/// in initialization mode the target parameter takes the value of the source (a calculated
/// parameter or a parameter). It lives in the master annotation, not among the SSP connections,
/// because other SSP tools refuse a connection into a parameter (libcosim) or set the parameter
/// again at every step (OMSimulator, ecos). The system file gives the target its resolved value
/// in the parameter set as well, so that those tools start from the same static state
/// ([`links::resolve`] computes it, `cargo xtask fmu` writes it).
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterLinkDef {
    pub from: String,
    pub to: String,
}

/// Static consistency check between two values after initialization.
#[derive(Clone, Debug, PartialEq)]
pub struct ConsistencyCheck {
    pub a: String,
    pub b: String,
    pub relative_tolerance: f64,
    /// What to change when they differ (shown to the user).
    pub fix: String,
}

/// A force–velocity power bond for the energy residual.
#[derive(Clone, Debug, PartialEq)]
pub struct BondDef {
    pub name: String,
    pub force_output: String,
    pub force_input: String,
    pub velocity_output: String,
    pub velocity_input: String,
    /// The run is unstable when |residual| exceeds this fraction of the energy through the
    /// bond (`maxResidualRatio`, default [`DEFAULT_MAX_RESIDUAL_RATIO`]).
    pub max_residual_ratio: f64,
}

/// Default limit of a power bond's residual, as a fraction of the energy through it. On the
/// shipped scenarios a sound run stays below 0.11 (Gauss–Seidel at up to 10 ms) and a diverged
/// one exceeds 1.7 (20 ms and more), see docs/reliability.md.
pub const DEFAULT_MAX_RESIDUAL_RATIO: f64 = 0.5;

/// An input left unconnected on purpose: `cosim` does not warn about it and lists it in run.json.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenInputDef {
    pub variable: String,
    pub reason: String,
}

/// A bound on a variable, declared in the master annotation (`<cosim:Bound variable=… min=…
/// max=…/>`): leaving it marks the run unstable. It is meant for what no sound run can do (a
/// numerical divergence), not for acceptance criteria.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundDef {
    pub variable: String,
    pub min: f64,
    pub max: f64,
}

/// Master settings from the annotation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MasterSettings {
    pub scheme: Option<String>,
    pub order: Vec<String>,
    pub extrapolation: Option<u32>,
    pub step: Option<f64>,
    pub tolerance: Option<f64>,
    pub max_iterations: Option<u32>,
    pub acceleration: Option<String>,
    pub checks: Vec<ConsistencyCheck>,
    pub bonds: Vec<BondDef>,
    pub bounds: Vec<BoundDef>,
    /// Inputs left unconnected on purpose (`<cosim:OpenInput variable=… reason=…/>`).
    pub open_inputs: Vec<OpenInputDef>,
    /// Parameter links (`<cosim:ParameterLink from=… to=…/>`), resolved in initialization mode.
    pub parameter_links: Vec<ParameterLinkDef>,
    /// Acceptance criteria (`<cosim:Criterion …/>`, see [`crate::criteria`]).
    pub criteria: Vec<crate::criteria::CriterionDef>,
    /// The figures `cosim plot` draws (`<cosim:Plots>`, inline or from a file).
    pub plots: Option<crate::output::plotspec::PlotSpec>,
    /// The plot description files (an .ssp archive must carry them).
    pub plots_source: Vec<String>,
}

/// A parsed system file.
#[derive(Debug)]
pub struct SystemFile {
    pub path: PathBuf,
    pub name: String,
    pub components: Vec<ComponentDef>,
    pub connections: Vec<ConnectionDef>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub settings: MasterSettings,
    /// The files besides the FMUs that the system file reads (parameter-binding sources, plot
    /// descriptions), in document order; inside the unpacked archive for an `.ssp`.
    pub referenced: Vec<PathBuf>,
    /// Unpack directory of an .ssp (kept alive while the system is used).
    pub _unpacked: Option<import::tempdir::TempDir>,
    /// What is left of the run's unpack budget after the .ssp itself was unpacked; the FMUs
    /// take theirs from it, so the run as a whole unpacks at most `Limits::default()`.
    pub budget: import::unpack::Limits,
}

fn parse_f64(file: &Path, what: &str, s: &str) -> Result<f64, SystemError> {
    s.trim().parse::<f64>().map_err(|_| file_err(file, format!("{what} = '{s}' is not a number")))
}

fn parse_value(file: &Path, param: &str, el: &Element) -> Result<(Value, Option<String>), SystemError> {
    let val = el.get("value").ok_or_else(|| file_err(file, format!("parameter '{param}': <{}> has no value attribute", el.name)))?;
    let unit = el.get("unit").map(str::to_string);
    let v = match el.local_name() {
        "Real" => Value::Real(parse_f64(file, &format!("parameter '{param}'"), val)?),
        "Integer" | "Enumeration" => Value::Integer(
            val.trim().parse::<i32>().map_err(|_| file_err(file, format!("parameter '{param}' = '{val}' is not an integer")))?,
        ),
        "Boolean" => Value::Boolean(match val.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(file_err(file, format!("parameter '{param}' = '{val}' is not a boolean (true/false)"))),
        }),
        "String" => Value::String(val.to_string()),
        other => return Err(file_err(file, format!("parameter '{param}': unsupported value type <{other}>"))),
    };
    Ok((v, unit))
}

/// Reads an `ssv:ParameterSet` element into values (names as written).
fn read_parameter_set(file: &Path, set: &Element) -> Result<Vec<ParameterValue>, SystemError> {
    if set.local_name() != "ParameterSet" {
        return Err(file_err(file, format!("expected <ssv:ParameterSet>, found <{}>", set.name)));
    }
    let mut out = Vec::new();
    if let Some(params) = set.first("Parameters") {
        for p in params.children_named("Parameter") {
            let name = p.get("name").ok_or_else(|| file_err(file, "<ssv:Parameter> without a name"))?.to_string();
            let typed = p
                .children
                .iter()
                .find(|c| matches!(c.local_name(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration"))
                .ok_or_else(|| file_err(file, format!("parameter '{name}' has no value element (<ssv:Real value=…/> etc.)")))?;
            let (value, unit) = parse_value(file, &name, typed)?;
            out.push(ParameterValue { name, value, unit, origin: file.display().to_string() });
        }
    }
    Ok(out)
}

/// The `source` files of the parameter bindings and plot descriptions under `el`.
fn referenced_files(el: &Element, base: &Path, out: &mut Vec<PathBuf>) {
    for c in &el.children {
        if matches!(c.local_name(), "ParameterBinding" | "Plots") {
            if let Some(src) = c.get("source") {
                let p = base.join(src);
                if !out.contains(&p) {
                    out.push(p);
                }
            }
        }
        referenced_files(c, base, out);
    }
}

/// Reads the parameter bindings under `el` (component or system level).
fn read_bindings(file: &Path, base: &Path, el: &Element) -> Result<Vec<ParameterValue>, SystemError> {
    let mut out = Vec::new();
    if let Some(bs) = el.first("ParameterBindings") {
        for b in bs.children_named("ParameterBinding") {
            let prefix = b.get("prefix").unwrap_or("").to_string();
            let mut vals = if let Some(src) = b.get("source") {
                let p = base.join(src);
                let text = import::unpack::read_text_file(&p, import::unpack::MAX_TEXT_BYTES).map_err(|e| {
                    file_err(file, format!("parameter binding source '{src}' cannot be read ({e}); the path is relative to the system file"))
                })?;
                let root = Element::parse(&text).map_err(|e| file_err(&p, format!("not valid XML: {e}")))?;
                check_namespaces(&root).map_err(|m| file_err(&p, m))?;
                read_parameter_set(&p, &root)?
            } else if let Some(pv) = b.first("ParameterValues") {
                match pv.first("ParameterSet") {
                    Some(set) => read_parameter_set(file, set)?,
                    None => Vec::new(),
                }
            } else {
                Vec::new()
            };
            if !prefix.is_empty() {
                for v in vals.iter_mut() {
                    if let Some(stripped) = v.name.strip_prefix(&prefix) {
                        v.name = stripped.to_string();
                    }
                }
            }
            out.extend(vals);
        }
    }
    Ok(out)
}

pub const NS_SSM: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping";
pub const NS_SSB: &str = "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary";

/// Checks that every element of the SSD structure is in the namespace SSP 1.0 gives it, with
/// prefixes resolved through the `xmlns` declarations in scope: the SSD elements in ssd, the
/// common ones (`Annotation`, the connector types) in ssc, inline parameter values in ssv.
/// The content of an `ssc:Annotation` belongs to whoever wrote it and is not checked.
/// A file with no namespaces, a wrong namespace URI or an undeclared prefix is refused, so
/// that what `cosim` accepts is what an SSP tool reads the same way.
fn check_namespaces(root: &Element) -> Result<(), String> {
    let resolve = |scope: &[(String, String)], name: &str| -> Result<Option<String>, String> {
        let prefix = name.rsplit_once(':').map(|(p, _)| p).unwrap_or("");
        match scope.iter().rev().find(|(p, _)| p == prefix) {
            Some((_, uri)) if !uri.is_empty() => Ok(Some(uri.clone())),
            _ if prefix.is_empty() => Ok(None),
            _ => Err(format!("element <{name}> uses the prefix '{prefix}', which no xmlns:{prefix} declares")),
        }
    };
    let expected = |parent_local: &str, local: &str| -> &'static [&'static str] {
        match local {
            "Annotation" => &[NS_SSC],
            "Real" | "Integer" | "Boolean" | "String" | "Enumeration" | "Binary" => {
                if parent_local == "Parameter" { &[NS_SSV] } else { &[NS_SSC] }
            }
            "ParameterSet" | "Parameters" | "Parameter" => &[NS_SSV],
            "ParameterMapping" => &[NS_SSM, NS_SSD],
            "SignalDictionary" | "DictionaryEntry" => &[NS_SSB, NS_SSD],
            "Unit" | "BaseUnit" | "Units" | "Enumerations" | "Item" => &[NS_SSC, NS_SSD],
            _ => &[NS_SSD],
        }
    };
    // (element, namespace declarations in scope, parent's local name)
    type Frame<'e> = (&'e Element, Vec<(String, String)>, &'e str);
    let mut stack: Vec<Frame> = vec![(root, Vec::new(), "")];
    while let Some((el, mut scope, parent)) = stack.pop() {
        for (k, v) in &el.attrs {
            if k == "xmlns" {
                scope.push((String::new(), v.clone()));
            } else if let Some(p) = k.strip_prefix("xmlns:") {
                scope.push((p.to_string(), v.clone()));
            }
        }
        let local = el.local_name();
        let ns = resolve(&scope, &el.name)?;
        let want = expected(parent, local);
        match ns {
            Some(uri) if want.contains(&uri.as_str()) => {}
            Some(uri) => {
                return Err(format!(
                    "element <{}> is in the namespace '{uri}', but SSP 1.0 puts <{local}> in '{}'; fix the xmlns declaration",
                    el.name, want[0]
                ))
            }
            None => {
                return Err(format!(
                    "element <{}> has no namespace; SSP 1.0 puts <{local}> in '{}' (declare it, e.g. xmlns:ssd=\"{NS_SSD}\", and prefix the element)",
                    el.name, want[0]
                ))
            }
        }
        if local == "Annotation" {
            continue;
        }
        for c in el.children.iter().rev() {
            stack.push((c, scope.clone(), local));
        }
    }
    Ok(())
}

fn parse_type(el: &Element) -> (Option<VarType>, Option<String>) {
    for c in &el.children {
        let t = match c.local_name() {
            "Real" => VarType::Real,
            "Integer" | "Enumeration" => VarType::Integer,
            "Boolean" => VarType::Boolean,
            "String" => VarType::String,
            _ => continue,
        };
        return (Some(t), c.get("unit").map(str::to_string));
    }
    (None, None)
}

impl SystemFile {
    /// Reads an `.ssd` file, or an `.ssp` archive (unpacked safely to a temporary directory).
    pub fn load(path: &Path) -> Result<SystemFile, SystemError> {
        let is_ssp = path.extension().map(|e| e.eq_ignore_ascii_case("ssp")).unwrap_or(false);
        if is_ssp {
            import::unpack::open_regular(path).map_err(|e| file_err(path, format!("cannot open the archive: {e}")))?;
            let dir = import::tempdir::TempDir::new("cosim-ssp")
                .map_err(|e| file_err(path, format!("cannot create a temporary directory: {e}")))?;
            let mut budget = import::unpack::Limits::default();
            import::unpack::unpack(path, dir.path(), &mut budget)?;
            let ssd = dir.path().join("SystemStructure.ssd");
            if !ssd.is_file() {
                return Err(file_err(path, "the .ssp archive has no SystemStructure.ssd at its root"));
            }
            let text = import::unpack::read_text_file(&ssd, import::unpack::MAX_TEXT_BYTES)
                .map_err(|e| file_err(path, format!("SystemStructure.ssd cannot be read: {e}")))?;
            let mut sys = Self::parse(path, dir.path(), &text)?;
            // Name FMUs inside the archive by the archive and entry, not by the temporary path.
            if let Ok(root) = dir.path().canonicalize() {
                for c in sys.components.iter_mut() {
                    if let Ok(rel) = c.path.canonicalize().as_deref().unwrap_or(&c.path).strip_prefix(&root) {
                        c.shown = PathBuf::from(format!("{}!/{}", path.display(), rel.display()));
                    }
                }
            }
            sys._unpacked = Some(dir);
            sys.budget = budget;
            Ok(sys)
        } else {
            let text = import::unpack::read_text_file(path, import::unpack::MAX_TEXT_BYTES)
                .map_err(|e| file_err(path, format!("cannot read the system file: {e}")))?;
            let base = path.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."));
            Self::parse(path, &base, &text)
        }
    }

    /// Parses SSD text; `base` is the directory relative sources resolve against.
    pub fn parse(file: &Path, base: &Path, text: &str) -> Result<SystemFile, SystemError> {
        let root = Element::parse(text).map_err(|e| file_err(file, format!("not valid XML: {e}")))?;
        if root.local_name() != "SystemStructureDescription" {
            return Err(file_err(file, format!("the root element is <{}>, expected <ssd:SystemStructureDescription>", root.name)));
        }
        check_namespaces(&root).map_err(|m| file_err(file, m))?;
        let version = root.get("version").unwrap_or("");
        if !version.starts_with("1.") {
            return Err(file_err(file, format!("SSD version '{version}' is not supported; write version=\"1.0\" (SSP 1.0)")));
        }
        let system = root.first("System").ok_or_else(|| file_err(file, "no <ssd:System> element"))?;
        let system_params = read_bindings(file, base, system)?;
        let mut components = Vec::new();
        if let Some(els) = system.first("Elements") {
            for c in &els.children {
                match c.local_name() {
                    "Component" => {}
                    "System" => return Err(file_err(file, "nested <ssd:System> elements are not supported; flatten the system")),
                    _ => continue,
                }
                let name = c.get("name").ok_or_else(|| file_err(file, "a <ssd:Component> has no name"))?.to_string();
                let ty = c.get("type").unwrap_or("application/x-fmu-sharedlibrary");
                if ty != "application/x-fmu-sharedlibrary" {
                    return Err(file_err(file, format!("component '{name}' has type '{ty}'; only FMUs (application/x-fmu-sharedlibrary) are supported")));
                }
                let source = c.get("source").ok_or_else(|| file_err(file, format!("component '{name}' has no source attribute (the FMU path)")))?.to_string();
                let rel = source.strip_prefix("file:").unwrap_or(&source);
                let path = if Path::new(rel).is_absolute() { PathBuf::from(rel) } else { base.join(rel) };
                let mut connectors = Vec::new();
                if let Some(cs) = c.first("Connectors") {
                    for k in cs.children_named("Connector") {
                        let (t, unit) = parse_type(k);
                        connectors.push(ConnectorDef {
                            name: k.get("name").unwrap_or("").to_string(),
                            kind: k.get("kind").unwrap_or("unspecified").to_string(),
                            ty: t,
                            unit,
                        });
                    }
                }
                let parameters = read_bindings(file, base, c)?;
                if components.iter().any(|x: &ComponentDef| x.name == name) {
                    return Err(file_err(file, format!("two components are named '{name}'; names must be unique")));
                }
                components.push(ComponentDef { name, source, shown: path.clone(), path, connectors, parameters });
            }
        }
        if components.is_empty() {
            return Err(file_err(file, "the system has no components"));
        }
        // system-level parameters: "instance.variable"
        for p in system_params {
            let (inst, var) = p
                .name
                .split_once('.')
                .ok_or_else(|| file_err(file, format!("system-level parameter '{}' must be named instance.variable", p.name)))?;
            let comp = components
                .iter_mut()
                .find(|c| c.name == inst)
                .ok_or_else(|| file_err(file, format!("parameter '{}' names instance '{inst}', which is not a component of the system", p.name)))?;
            comp.parameters.push(ParameterValue { name: var.to_string(), ..p });
        }
        let mut connections = Vec::new();
        if let Some(cs) = system.first("Connections") {
            for c in cs.children_named("Connection") {
                let g = |k: &str| -> Result<String, SystemError> {
                    c.get(k).map(str::to_string).ok_or_else(|| file_err(file, format!("a <ssd:Connection> has no {k}")))
                };
                let con = ConnectionDef {
                    start_element: g("startElement")?,
                    start_connector: g("startConnector")?,
                    end_element: g("endElement")?,
                    end_connector: g("endConnector")?,
                };
                connections.push(con);
            }
        }
        let (start_time, stop_time) = match root.first("DefaultExperiment") {
            Some(d) => (
                d.get("startTime").map(|s| parse_f64(file, "DefaultExperiment startTime", s)).transpose()?,
                d.get("stopTime").map(|s| parse_f64(file, "DefaultExperiment stopTime", s)).transpose()?,
            ),
            None => (None, None),
        };
        let mut settings = MasterSettings::default();
        let annotation_holders = [root.first("Annotations"), system.first("Annotations")];
        for holder in annotation_holders.into_iter().flatten() {
            for a in holder.children_named("Annotation") {
                if a.get("type") != Some(ANNOTATION_TYPE) {
                    continue;
                }
                if let Some(m) = a.first("Master") {
                    settings = parse_settings(file, base, m)?;
                }
            }
        }
        let name = root.get("name").unwrap_or("system").to_string();
        let mut referenced = Vec::new();
        referenced_files(&root, base, &mut referenced);
        Ok(SystemFile { path: file.to_path_buf(), name, components, connections, start_time, stop_time, settings, referenced, _unpacked: None, budget: import::unpack::Limits::default() })
    }
}

fn parse_settings(file: &Path, base: &Path, m: &Element) -> Result<MasterSettings, SystemError> {
    let mut s = MasterSettings {
        scheme: m.get("scheme").map(str::to_string),
        order: m.get("order").map(|o| o.split_whitespace().map(str::to_string).collect()).unwrap_or_default(),
        acceleration: m.get("acceleration").map(str::to_string),
        ..Default::default()
    };
    if let Some(v) = m.get("extrapolation") {
        s.extrapolation = Some(v.trim().parse().map_err(|_| file_err(file, format!("master setting extrapolation = '{v}' must be 0, 1 or 2")))?);
    }
    if let Some(v) = m.get("step") {
        s.step = Some(parse_f64(file, "master setting step", v)?);
    }
    if let Some(v) = m.get("tolerance") {
        s.tolerance = Some(parse_f64(file, "master setting tolerance", v)?);
    }
    if let Some(v) = m.get("maxIterations") {
        s.max_iterations = Some(v.trim().parse().map_err(|_| file_err(file, format!("master setting maxIterations = '{v}' must be a positive integer")))?);
    }
    for c in m.children_named("ConsistencyCheck") {
        let g = |k: &str| c.get(k).map(str::to_string).ok_or_else(|| file_err(file, format!("<ConsistencyCheck> needs attribute {k}")));
        s.checks.push(ConsistencyCheck {
            a: g("a")?,
            b: g("b")?,
            relative_tolerance: c.get("relativeTolerance").map(|v| parse_f64(file, "relativeTolerance", v)).transpose()?.unwrap_or(0.005),
            fix: c.get("fix").unwrap_or("").to_string(),
        });
    }
    // several <cosim:Plots> add up: their markers and figures in document order
    for pl in m.children_named("Plots") {
        let spec = match pl.get("source") {
            Some(src) => {
                let p = base.join(src);
                let text = import::unpack::read_text_file(&p, import::unpack::MAX_TEXT_BYTES)
                    .map_err(|e| file_err(file, format!("plot description '{src}' cannot be read ({e}); the path is relative to the system file")))?;
                let root = Element::parse(&text).map_err(|e| file_err(&p, format!("not valid XML: {e}")))?;
                s.plots_source.push(src.to_string());
                crate::output::plotspec::PlotSpec::from_element(&root).map_err(|e| file_err(&p, e))?
            }
            None => crate::output::plotspec::PlotSpec::from_element(pl).map_err(|e| file_err(file, e))?,
        };
        let all = s.plots.get_or_insert_with(Default::default);
        for mk in spec.markers {
            if !all.markers.contains(&mk) {
                all.markers.push(mk);
            }
        }
        for fig in spec.figures {
            if all.figures.iter().any(|f| f.file == fig.file) {
                return Err(file_err(file, format!("two <cosim:Plots> define the figure '{}'", fig.file)));
            }
            all.figures.push(fig);
        }
    }
    for b in m.children_named("PowerBond") {
        let g = |k: &str| b.get(k).map(str::to_string).ok_or_else(|| file_err(file, format!("<PowerBond> needs attribute {k}")));
        s.bonds.push(BondDef {
            name: b.get("name").unwrap_or("bond").to_string(),
            force_output: g("forceOutput")?,
            force_input: g("forceInput")?,
            velocity_output: g("velocityOutput")?,
            velocity_input: g("velocityInput")?,
            max_residual_ratio: match b.get("maxResidualRatio") {
                Some(v) => parse_f64(file, "<PowerBond> maxResidualRatio", v)?,
                None => DEFAULT_MAX_RESIDUAL_RATIO,
            },
        });
    }
    for l in m.children_named("ParameterLink") {
        let g = |k: &str| l.get(k).map(str::to_string).ok_or_else(|| file_err(file, format!("<ParameterLink> needs attribute {k} (instance.variable)")));
        s.parameter_links.push(ParameterLinkDef { from: g("from")?, to: g("to")? });
    }
    for o in m.children_named("OpenInput") {
        let variable = o.get("variable").ok_or_else(|| file_err(file, "<OpenInput> needs attribute variable"))?.to_string();
        s.open_inputs.push(OpenInputDef { variable, reason: o.get("reason").unwrap_or("").to_string() });
    }
    for b in m.children_named("Bound") {
        let variable = b.get("variable").ok_or_else(|| file_err(file, "<Bound> needs attribute variable"))?.to_string();
        let min = b.get("min").map(|v| parse_f64(file, "<Bound> min", v)).transpose()?.unwrap_or(f64::NEG_INFINITY);
        let max = b.get("max").map(|v| parse_f64(file, "<Bound> max", v)).transpose()?.unwrap_or(f64::INFINITY);
        if min.is_nan() || max.is_nan() || !(min < max) {
            return Err(file_err(file, format!("<Bound variable=\"{variable}\">: min {min} must be below max {max}")));
        }
        s.bounds.push(BoundDef { variable, min, max });
    }
    for c in m.children_named("Criterion") {
        let def = crate::criteria::CriterionDef::from_element(c).map_err(|e| file_err(file, e))?;
        if s.criteria.iter().any(|d| d.name == def.name) {
            return Err(file_err(file, format!("two <Criterion> elements are named \"{}\"; give each its own name", def.name)));
        }
        s.criteria.push(def);
    }
    Ok(s)
}

/// The value type of a model variable.
pub fn var_type(v: &ScalarVariable) -> VarType {
    match &v.kind {
        VarKind::Real(_) => VarType::Real,
        VarKind::Integer(_) | VarKind::Enumeration(_) => VarType::Integer,
        VarKind::Boolean(_) => VarType::Boolean,
        VarKind::String(_) => VarType::String,
    }
}

/// Parses a `--set` value for a variable of the given type.
pub fn parse_cli_value(ty: VarType, s: &str) -> Option<Value> {
    let s = s.trim();
    Some(match ty {
        VarType::Real => Value::Real(s.parse().ok()?),
        VarType::Integer => Value::Integer(s.parse().ok()?),
        VarType::Boolean => Value::Boolean(match s {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return None,
        }),
        VarType::String => Value::String(s.to_string()),
    })
}

/// A system with its FMUs loaded and instantiated, all names resolved and checked.
pub struct LoadedSystem {
    pub file: SystemFile,
    /// One per component; components with the same FMU file share one unpacked copy.
    pub fmus: Vec<std::sync::Arc<Fmu>>,
    /// The instances in this process, in system order (without the isolated ones).
    pub instances: Vec<Instance>,
    /// The instances in child processes (`--isolate`), with their component index.
    pub isolated: Vec<(usize, crate::isolate::IsolatedSlave)>,
    pub links: Vec<Link>,
    pub parameter_links: Vec<Link>,
    /// Values to set before initialization (after `--set` overrides).
    pub values: Vec<(VarRef, Value)>,
    /// Human-readable (instance.variable = value, origin) of `values`.
    pub value_log: Vec<(String, String, String)>,
    pub warnings: Vec<String>,
    /// Inputs left open on purpose (declared in the annotation): name, start value, reason.
    pub open_inputs: Vec<(String, String, String)>,
}

/// A resolved variable reference.
#[derive(Clone, Debug)]
pub struct ResolvedVar {
    pub slave: usize,
    pub var: ScalarVariable,
}

impl LoadedSystem {
    /// Loads every FMU, instantiates it under its component name, applies parameters and
    /// `overrides` ("instance.variable=value"), resolves and checks every connection.
    /// Instantiation is skipped when `instantiate` is false (`cosim check`).
    pub fn load(file: SystemFile, overrides: &[String], quiet: bool, instantiate: bool) -> Result<LoadedSystem, SystemError> {
        Self::load_with(file, overrides, quiet, instantiate, &crate::isolate::Options::none())
    }

    /// As [`LoadedSystem::load`]; the instances `isolate` covers run in child processes (their
    /// FMU's binary is then not loaded into this process at all).
    pub fn load_with(file: SystemFile, overrides: &[String], quiet: bool, instantiate: bool, isolate: &crate::isolate::Options) -> Result<LoadedSystem, SystemError> {
        let names: Vec<String> = file.components.iter().map(|c| c.name.clone()).collect();
        isolate.check_names(&names).map_err(|m| SystemError::Check { file: file.path.clone(), message: m })?;
        let mut fmus: Vec<std::sync::Arc<Fmu>> = Vec::new();
        let mut budget = file.budget;
        let mut seen: Vec<(&PathBuf, std::sync::Arc<Fmu>)> = Vec::new();
        // one canonical path per component, computed once: components with the same file share
        // one unpacked copy
        let keys: Vec<PathBuf> = file.components.iter().map(|c| c.path.canonicalize().unwrap_or_else(|_| c.path.clone())).collect();
        for (c, key) in file.components.iter().zip(&keys) {
            if let Some((_, f)) = seen.iter().find(|(k, _)| *k == key) {
                fmus.push(f.clone());
                continue;
            }
            let mut fmu = Fmu::unpack_as(&c.path, &c.shown, &mut budget)?;
            // the binary is loaded here only if some component of this file runs in process
            let in_process = file.components.iter().zip(&keys).any(|(d, k)| k == key && !isolate.covers(&d.name));
            if instantiate && in_process {
                fmu.load_binary()?;
            }
            let fmu = std::sync::Arc::new(fmu);
            seen.push((key, fmu.clone()));
            fmus.push(fmu);
        }
        let mut warnings = Vec::new();
        for (c, f) in file.components.iter().zip(&fmus) {
            for w in &f.warnings {
                warnings.push(format!("{} ({}): {w}", c.name, c.shown.display()));
            }
        }
        let sys_path = file.path.clone();
        let check = |m: String| SystemError::Check { file: sys_path.clone(), message: m };
        let lookup = |inst: &str, var: &str, role: &str| -> Result<ResolvedVar, SystemError> {
            let i = file.components.iter().position(|c| c.name == inst).ok_or_else(|| {
                let names: Vec<&str> = file.components.iter().map(|c| c.name.as_str()).collect();
                check(format!("{role} names instance '{inst}', which is not in the system (instances: {})", names.join(", ")))
            })?;
            let v = fmus[i].description.variable(var).ok_or_else(|| {
                check(format!(
                    "{role}: the FMU of '{inst}' ({}) has no variable '{var}'; run `cosim info {}` for its variables",
                    file.components[i].shown.display(),
                    file.components[i].shown.display()
                ))
            })?;
            Ok(ResolvedVar { slave: i, var: v.clone() })
        };

        // connectors declared with a type must match the FMU
        for (i, c) in file.components.iter().enumerate() {
            for k in &c.connectors {
                let v = fmus[i].description.variable(&k.name).ok_or_else(|| {
                    check(format!("connector '{}.{}' does not exist in the FMU {}; fix the connector name", c.name, k.name, c.shown.display()))
                })?;
                let fits = match k.kind.as_str() {
                    "input" => v.causality == Causality::Input,
                    "output" => v.causality == Causality::Output,
                    "parameter" => v.causality == Causality::Parameter,
                    "calculatedParameter" => v.causality == Causality::CalculatedParameter,
                    "inout" | "unspecified" => true,
                    other => {
                        return Err(check(format!(
                            "connector '{}.{}' has kind '{other}', which SSP 1.0 does not define; use input, output, inout, parameter, calculatedParameter or unspecified",
                            c.name, k.name
                        )))
                    }
                };
                if !fits {
                    return Err(check(format!(
                        "connector '{}.{}' is declared kind=\"{}\" but the FMU variable has causality {}; fix the connector's kind",
                        c.name, k.name, k.kind, v.causality
                    )));
                }
                if let Some(t) = k.ty {
                    if t != var_type(v) {
                        return Err(check(format!(
                            "connector '{}.{}' is declared {:?} but the FMU variable is {:?}; fix the connector type",
                            c.name, k.name, t, var_type(v)
                        )));
                    }
                }
                if let (Some(u1), Some(u2)) = (&k.unit, v.unit()) {
                    if u1 != u2 {
                        return Err(check(format!(
                            "connector '{}.{}' has unit '{u1}' but the FMU variable has unit '{u2}'; fix the connector's unit",
                            c.name, k.name
                        )));
                    }
                }
            }
        }

        let mut links = Vec::new();
        let mut parameter_links = Vec::new();
        // (slave, value reference, type): value references are unique per type only
        let mut fed: Vec<(usize, u32, VarType, String)> = Vec::new();
        for con in &file.connections {
            let what = format!("connection {}", con.describe());
            let a = lookup(&con.start_element, &con.start_connector, &what)?;
            let b = lookup(&con.end_element, &con.end_connector, &what)?;
            let (ta, tb) = (var_type(&a.var), var_type(&b.var));
            if ta != tb {
                return Err(check(format!(
                    "{what}: type mismatch, {}.{} is {:?} but {}.{} is {:?}; connect variables of the same type",
                    con.start_element, con.start_connector, ta, con.end_element, con.end_connector, tb
                )));
            }
            if let (Some(ua), Some(ub)) = (a.var.unit(), b.var.unit()) {
                if ua != ub {
                    return Err(check(format!(
                        "{what}: unit mismatch, {}.{} is in '{ua}' but {}.{} is in '{ub}'; connect variables with the same unit",
                        con.start_element, con.start_connector, con.end_element, con.end_connector
                    )));
                }
            }
            let from = VarRef { slave: a.slave, vr: a.var.value_reference };
            let to = VarRef { slave: b.slave, vr: b.var.value_reference };
            let link = Link { from, to, ty: ta };
            match (a.var.causality, b.var.causality) {
                (Causality::Output, Causality::Input) => links.push(link),
                (Causality::CalculatedParameter | Causality::Parameter, Causality::Parameter) => {
                    warnings.push(format!(
                        "{what} goes into a parameter: cosim resolves it in initialization mode, but libcosim refuses such a connection and OMSimulator and ecos set the parameter again at every step; declare it as <cosim:ParameterLink from=\"{}.{}\" to=\"{}.{}\"/> in the master annotation and give {}.{} its value in the parameter set",
                        con.start_element, con.start_connector, con.end_element, con.end_connector, con.end_element, con.end_connector
                    ));
                    parameter_links.push(link)
                }
                (ca, cb) => {
                    return Err(check(format!(
                        "{what}: a connection must go from an output to an input, or from a (calculated) parameter to a parameter; here it goes from {ca} to {cb}"
                    )))
                }
            }
            if let Some((_, _, _, prev)) = fed.iter().find(|(s, r, t, _)| *s == b.slave && *r == b.var.value_reference && *t == tb) {
                return Err(check(format!(
                    "{}.{} is fed twice (by {prev} and by {}.{}); an input takes exactly one connection, remove one",
                    con.end_element, con.end_connector, con.start_element, con.start_connector
                )));
            }
            fed.push((b.slave, b.var.value_reference, tb, format!("{}.{}", con.start_element, con.start_connector)));
        }
        // parameter links of the master annotation
        for d in &file.settings.parameter_links {
            let what = format!("<ParameterLink from=\"{}\" to=\"{}\">", d.from, d.to);
            fn split(full: &str) -> Option<(&str, &str)> {
                full.split_once('.')
            }
            let name_err = |full: &str| check(format!("{what}: '{full}' must be named instance.variable"));
            let (fi, fv) = split(&d.from).ok_or_else(|| name_err(&d.from))?;
            let (ti, tv) = split(&d.to).ok_or_else(|| name_err(&d.to))?;
            let a = lookup(fi, fv, &what)?;
            let b = lookup(ti, tv, &what)?;
            if !matches!(a.var.causality, Causality::CalculatedParameter | Causality::Parameter) {
                return Err(check(format!("{what}: the source {} has causality {}; a parameter link starts at a calculated parameter or a parameter", d.from, a.var.causality)));
            }
            if b.var.causality != Causality::Parameter {
                return Err(check(format!("{what}: the target {} has causality {}; a parameter link ends at a parameter (use a connection for an input)", d.to, b.var.causality)));
            }
            let (ta, tb) = (var_type(&a.var), var_type(&b.var));
            if ta != tb {
                return Err(check(format!("{what}: type mismatch, {} is {ta:?} but {} is {tb:?}", d.from, d.to)));
            }
            if let (Some(ua), Some(ub)) = (a.var.unit(), b.var.unit()) {
                if ua != ub {
                    return Err(check(format!("{what}: unit mismatch, {} is in '{ua}' but {} is in '{ub}'", d.from, d.to)));
                }
            }
            if let Some((_, _, _, prev)) = fed.iter().find(|(s, r, t, _)| *s == b.slave && *r == b.var.value_reference && *t == tb) {
                return Err(check(format!("{what}: {} is already set by {prev}; a parameter takes at most one link, remove one", d.to)));
            }
            fed.push((b.slave, b.var.value_reference, tb, d.from.clone()));
            parameter_links.push(Link { from: VarRef { slave: a.slave, vr: a.var.value_reference }, to: VarRef { slave: b.slave, vr: b.var.value_reference }, ty: ta });
        }
        // unconnected inputs
        let mut open_inputs: Vec<(String, String, String)> = Vec::new();
        for o in &file.settings.open_inputs {
            let (inst, var) = o.variable.split_once('.').ok_or_else(|| check(format!("<OpenInput variable=\"{}\">: the name must be instance.variable", o.variable)))?;
            let rv = lookup(inst, var, "<OpenInput>")?;
            if rv.var.causality != Causality::Input {
                return Err(check(format!("<OpenInput variable=\"{}\">: it is not an input (causality {})", o.variable, rv.var.causality)));
            }
            if fed.iter().any(|(s, r, t, _)| *s == rv.slave && *r == rv.var.value_reference && *t == var_type(&rv.var)) {
                return Err(check(format!("<OpenInput variable=\"{}\">: the input is connected; remove the declaration or the connection", o.variable)));
            }
        }
        for (i, f) in fmus.iter().enumerate() {
            for v in &f.description.model_variables {
                if v.causality == Causality::Input && !fed.iter().any(|(s, r, t, _)| *s == i && *r == v.value_reference && *t == var_type(v)) {
                    let full = format!("{}.{}", file.components[i].name, v.name);
                    let start = match &v.kind {
                        VarKind::Real(r) => r.start.map(|s| s.to_string()),
                        VarKind::Integer(a) => a.start.map(|s| s.to_string()),
                        VarKind::Enumeration(a) => a.start.map(|s| s.to_string()),
                        VarKind::Boolean(a) => a.start.map(|s| s.to_string()),
                        VarKind::String(a) => a.start.as_ref().map(|s| format!("\"{s}\"")),
                    };
                    let start_text = start.clone().unwrap_or_else(|| "(none declared)".to_string());
                    match file.settings.open_inputs.iter().find(|o| o.variable == full) {
                        // left open on purpose: reported once, in run.json
                        Some(o) => open_inputs.push((full, start_text, o.reason.clone())),
                        None => warnings.push(format!(
                            "input '{full}' is not connected; it keeps its start value {start_text} (declare <cosim:OpenInput variable=\"{full}\"/> in the master annotation if that is intended)"
                        )),
                    }
                }
            }
        }

        // parameter values, then overrides
        let mut values: Vec<(VarRef, Value)> = Vec::new();
        let mut value_log = Vec::new();
        let mut put = |r: VarRef, v: Value, label: String, origin: String, values: &mut Vec<(VarRef, Value)>| {
            values.retain(|(x, old)| !(*x == r && old.var_type() == v.var_type()));
            value_log.retain(|(l, _, _): &(String, String, String)| *l != label);
            value_log.push((label, v.to_string(), origin));
            values.push((r, v));
        };
        for (i, c) in file.components.iter().enumerate() {
            for p in &c.parameters {
                let rv = lookup(&c.name, &p.name, &format!("parameter value from {}", p.origin))?;
                let t = var_type(&rv.var);
                if t != p.value.var_type() {
                    return Err(check(format!(
                        "parameter '{}.{}' (from {}) is given as {:?} but the variable is {:?}; use <ssv:{:?} value=…/>",
                        c.name,
                        p.name,
                        p.origin,
                        p.value.var_type(),
                        t,
                        t
                    )));
                }
                if let (Some(u), Some(vu)) = (&p.unit, rv.var.unit()) {
                    if u != vu {
                        return Err(check(format!(
                            "parameter '{}.{}' (from {}) is given in '{u}' but the variable is in '{vu}'; give the value in '{vu}'",
                            c.name, p.name, p.origin
                        )));
                    }
                }
                if !matches!(rv.var.causality, Causality::Parameter | Causality::Input) {
                    return Err(check(format!(
                        "'{}.{}' has causality {} and cannot be set; only parameters and inputs take values",
                        c.name, p.name, rv.var.causality
                    )));
                }
                put(VarRef { slave: i, vr: rv.var.value_reference }, p.value.clone(), format!("{}.{}", c.name, p.name), p.origin.clone(), &mut values);
            }
        }
        for o in overrides {
            let (lhs, rhs) = o.split_once('=').ok_or_else(|| {
                check(format!("--set '{o}' must have the form instance.variable=value"))
            })?;
            let (inst, var) = lhs.trim().split_once('.').ok_or_else(|| check(format!("--set '{o}': the name must be instance.variable")))?;
            let rv = lookup(inst, var, &format!("--set {o}"))?;
            let t = var_type(&rv.var);
            let v = parse_cli_value(t, rhs).ok_or_else(|| check(format!("--set '{o}': '{rhs}' is not a valid {t:?} value for {lhs}")))?;
            if !matches!(rv.var.causality, Causality::Parameter | Causality::Input) {
                return Err(check(format!("--set '{o}': {lhs} has causality {} and cannot be set", rv.var.causality)));
            }
            // A value the system sets itself would be overwritten: a parameter link at
            // initialization, a connection at every step. Refuse instead of ignoring it.
            let target = VarRef { slave: rv.slave, vr: rv.var.value_reference };
            let source_name = |l: &Link| -> String {
                let var = fmus[l.from.slave]
                    .description
                    .model_variables
                    .iter()
                    .find(|v| v.value_reference == l.from.vr && var_type(v) == l.ty)
                    .map(|v| v.name.clone())
                    .unwrap_or_else(|| format!("vr {}", l.from.vr));
                format!("{}.{var}", file.components[l.from.slave].name)
            };
            if let Some(l) = parameter_links.iter().find(|l| l.to == target && l.ty == t) {
                return Err(check(format!(
                    "--set '{o}': {} is set by the parameter link from {} at initialization, so the value would be ignored; change the parameters that determine {} instead, or remove the link from the system file",
                    lhs.trim(),
                    source_name(l),
                    source_name(l)
                )));
            }
            if let Some(l) = links.iter().find(|l| l.to == target && l.ty == t) {
                return Err(check(format!(
                    "--set '{o}': {} is the input of the connection from {}, which sets it at every step, so the value would be ignored; remove the connection to drive it by hand",
                    lhs.trim(),
                    source_name(l)
                )));
            }
            put(target, v, lhs.trim().to_string(), "--set".into(), &mut values);
        }

        let mut instances = Vec::new();
        let mut isolated = Vec::new();
        if instantiate {
            for (i, (c, f)) in file.components.iter().zip(&fmus).enumerate() {
                if isolate.covers(&c.name) {
                    isolated.push((i, crate::isolate::IsolatedSlave::spawn_with(f, &c.name, quiet, !quiet, isolate.call_timeout, isolate.sandbox)?));
                } else {
                    instances.push(f.instantiate(&c.name, quiet, !quiet)?);
                }
            }
        }
        Ok(LoadedSystem { file, fmus, instances, isolated, links, parameter_links, values, value_log, warnings, open_inputs })
    }

    /// Takes the instances out, in process and isolated, as slaves in system order.
    pub fn take_slaves(&mut self) -> Vec<Box<dyn crate::algorithm::Slave>> {
        let mut local = std::mem::take(&mut self.instances).into_iter();
        let mut isolated = std::mem::take(&mut self.isolated).into_iter().peekable();
        let mut out: Vec<Box<dyn crate::algorithm::Slave>> = Vec::new();
        for i in 0..self.file.components.len() {
            if isolated.peek().is_some_and(|(j, _)| *j == i) {
                out.extend(isolated.next().map(|(_, s)| Box::new(s) as Box<dyn crate::algorithm::Slave>));
            } else {
                out.extend(local.next().map(|s| Box::new(s) as Box<dyn crate::algorithm::Slave>));
            }
        }
        out
    }

    /// Resolves "instance.variable".
    pub fn resolve(&self, full: &str) -> Option<ResolvedVar> {
        let (inst, var) = full.split_once('.')?;
        let i = self.file.components.iter().position(|c| c.name == inst)?;
        let v = self.fmus[i].description.variable(var)?;
        Some(ResolvedVar { slave: i, var: v.clone() })
    }

    /// Instance names in system order.
    pub fn names(&self) -> Vec<String> {
        self.file.components.iter().map(|c| c.name.clone()).collect()
    }
}
