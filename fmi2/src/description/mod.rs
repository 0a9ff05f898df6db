//! The FMI 2.0 modelDescription.xml data model (FMI 2.0.x, chapter 2.2), and by job:
//! [`writer`] (to XML), [`reader`] (from XML), [`checks`] (the semantic checks of the standard that
//! a master relies on, [`ModelDescription::check`]) and [`producer`] (a description from a
//! variable table). The project's own unit table is not part of the standard: it lives with the
//! FMUs' tables (`crate::table::units`).

pub mod checks;
pub mod producer;
pub mod reader;
pub mod writer;

pub use checks::structured_name;
pub use producer::{boolean, integer, real};

use crate::xml::XmlError;
use std::fmt;
use std::str::FromStr;

/// A problem with a modelDescription.xml.
#[derive(Debug, thiserror::Error)]
pub enum DescriptionError {
    #[error(transparent)]
    Xml(#[from] XmlError),
    #[error("modelDescription.xml: {0}")]
    Invalid(String),
}

fn invalid<T>(m: impl Into<String>) -> Result<T, DescriptionError> {
    Err(DescriptionError::Invalid(m.into()))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    #[default]
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    #[default]
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

macro_rules! string_enum {
    ($t:ty { $($v:ident = $s:literal),* $(,)? }) => {
        impl $t {
            pub fn as_str(&self) -> &'static str { match self { $(Self::$v => $s),* } }
        }
        impl FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                match s { $($s => Ok(Self::$v),)* _ => Err(format!("unknown {} '{}'", stringify!($t), s)) }
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result { f.write_str(self.as_str()) }
        }
    };
}
string_enum!(Causality { Parameter = "parameter", CalculatedParameter = "calculatedParameter", Input = "input", Output = "output", Local = "local", Independent = "independent" });
string_enum!(Variability { Constant = "constant", Fixed = "fixed", Tunable = "tunable", Discrete = "discrete", Continuous = "continuous" });
string_enum!(Initial { Exact = "exact", Approx = "approx", Calculated = "calculated" });

/// Attributes of a `<Real>` variable element.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RealAttrs {
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub unbounded: Option<bool>,
    pub start: Option<f64>,
    pub derivative: Option<u32>,
    pub reinit: Option<bool>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct IntegerAttrs {
    pub declared_type: Option<String>,
    pub quantity: Option<String>,
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct BooleanAttrs {
    pub declared_type: Option<String>,
    pub start: Option<bool>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct StringAttrs {
    pub declared_type: Option<String>,
    pub start: Option<String>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnumerationAttrs {
    pub declared_type: String,
    pub quantity: Option<String>,
    pub min: Option<i32>,
    pub max: Option<i32>,
    pub start: Option<i32>,
}

/// The type element of a ScalarVariable.
#[derive(Clone, Debug, PartialEq)]
pub enum VarKind {
    Real(RealAttrs),
    Integer(IntegerAttrs),
    Boolean(BooleanAttrs),
    String(StringAttrs),
    Enumeration(EnumerationAttrs),
}

/// The base type of a variable, for type checks and for choosing fmi2Get/Set functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        })
    }
}

impl VarKind {
    /// Enumerations are accessed through fmi2Get/SetInteger.
    pub fn base_type(&self) -> BaseType {
        match self {
            VarKind::Real(_) => BaseType::Real,
            VarKind::Integer(_) | VarKind::Enumeration(_) => BaseType::Integer,
            VarKind::Boolean(_) => BaseType::Boolean,
            VarKind::String(_) => BaseType::String,
        }
    }
    fn element_name(&self) -> &'static str {
        match self {
            VarKind::Real(_) => "Real",
            VarKind::Integer(_) => "Integer",
            VarKind::Boolean(_) => "Boolean",
            VarKind::String(_) => "String",
            VarKind::Enumeration(_) => "Enumeration",
        }
    }
    pub fn has_start(&self) -> bool {
        match self {
            VarKind::Real(a) => a.start.is_some(),
            VarKind::Integer(a) => a.start.is_some(),
            VarKind::Boolean(a) => a.start.is_some(),
            VarKind::String(a) => a.start.is_some(),
            VarKind::Enumeration(a) => a.start.is_some(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    pub kind: VarKind,
}

impl ScalarVariable {
    /// The unit of a Real variable (its own, not resolved through its declared type).
    pub fn unit(&self) -> Option<&str> {
        match &self.kind {
            VarKind::Real(a) => a.unit.as_deref(),
            _ => None,
        }
    }
    /// The effective `initial` attribute: the stated one or the standard's default for the
    /// causality/variability combination (FMI 2.0 section 2.2.7, table of defaults).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        use Causality::*;
        use Variability::*;
        match (self.causality, self.variability) {
            (Parameter, Fixed | Tunable) => Some(Initial::Exact),
            (CalculatedParameter, Fixed | Tunable) => Some(Initial::Calculated),
            (Output | Local, Constant) => Some(Initial::Exact),
            (Output | Local, _) => Some(Initial::Calculated),
            _ => None,
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelExchange {
    pub model_identifier: String,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: String,
    pub base_unit: Option<BaseUnit>,
    pub display_units: Vec<DisplayUnit>,
}

/// A `<SimpleType>` of the TypeDefinitions; for enumerations the items (name, value, description).
#[derive(Clone, Debug, PartialEq)]
pub struct SimpleType {
    pub name: String,
    pub description: Option<String>,
    pub kind: VarKind,
    pub items: Vec<(String, i32, Option<String>)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LogCategory {
    pub name: String,
    pub description: Option<String>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// An `<Unknown>` of the ModelStructure; `index` is the 1-based index into ModelVariables.
#[derive(Clone, Debug, PartialEq)]
pub struct Unknown {
    pub index: u32,
    pub dependencies: Option<Vec<u32>>,
    pub dependencies_kind: Option<Vec<String>>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub copyright: Option<String>,
    pub license: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    pub variable_naming_convention: Option<String>,
    pub number_of_event_indicators: Option<u32>,
    pub co_simulation: Option<CoSimulation>,
    pub model_exchange: Option<ModelExchange>,
    pub unit_definitions: Vec<Unit>,
    pub type_definitions: Vec<SimpleType>,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: Option<DefaultExperiment>,
    pub model_variables: Vec<ScalarVariable>,
    pub model_structure: ModelStructure,
}


impl ModelDescription {
    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables.iter().find(|v| v.name == name)
    }
}

/// True for a C identifier, `[A-Za-z_][A-Za-z0-9_]*` (FMI 2.0, section 2.2.1: the
/// modelIdentifier "must be a valid C function identifier"). ASCII only, so it can name no
/// path; an importer must refuse any other identifier before it builds a binary path from it.
pub fn is_c_identifier(s: &str) -> bool {
    let mut b = s.bytes();
    matches!(b.next(), Some(c) if c.is_ascii_alphabetic() || c == b'_') && b.all(|c| c.is_ascii_alphanumeric() || c == b'_')
}

#[cfg(test)]
mod tests {
    /// Issue "portable everywhere": the reader accepted only `true`/`false`, but XML Schema
    /// booleans also allow `1`/`0` (and whitespace around them).
    #[test]
    fn xsd_booleans_one_and_zero_are_read() {
        let xml = ModelDescription::co_simulation_fmu("m", "m", "", "1").to_xml();
        let key = "canHandleVariableCommunicationStepSize=\"";
        let i = xml.find(key).unwrap() + key.len();
        let j = i + xml[i..].find('"').unwrap();
        let with = |v: &str| format!("{}{v}{}", &xml[..i], &xml[j..]);
        for (v, want) in [(" 1 ", true), ("0", false), ("true", true), ("false", false)] {
            let back = ModelDescription::from_xml(&with(v)).unwrap();
            assert_eq!(back.co_simulation.as_ref().unwrap().can_handle_variable_communication_step_size, want, "{v:?}");
        }
        let e = ModelDescription::from_xml(&with("yes")).unwrap_err().to_string();
        assert!(e.contains("xs:boolean"), "{e}");
    }


    use super::*;

    fn sample() -> ModelDescription {
        let mut md = ModelDescription::co_simulation_fmu("sample", "sample", "a test model", "1.0");
        md.default_experiment = Some(DefaultExperiment { start_time: Some(-8.0), stop_time: Some(80.0), tolerance: None, step_size: Some(1e-3) });
        md.model_variables = vec![
            real("mass", 0, Causality::Parameter, Variability::Fixed, "kg", Some(1500.0), "piston mass"),
            real("force", 1, Causality::Input, Variability::Continuous, "N", Some(0.0), "force in"),
            real("angle", 2, Causality::Output, Variability::Continuous, "rad", None, "an angle"),
            integer("count", 0, Causality::Output, Variability::Discrete, None, "a count"),
            boolean("flag", 0, Causality::Input, Variability::Discrete, Some(false), "a flag"),
            real("f0", 3, Causality::CalculatedParameter, Variability::Fixed, "N", None, "calculated"),
        ];
        md.finish_with(None, &crate::table::units::known_unit)
    }

    #[test]
    fn writer_reader_round_trip_is_lossless() {
        let md = sample();
        let xml = md.to_xml();
        let back = ModelDescription::from_xml(&xml).unwrap();
        assert_eq!(back, md);
        assert_eq!(back.to_xml(), xml);
        assert!(md.check().is_empty(), "{:?}", md.check());
    }

    #[test]
    fn guid_follows_the_interface() {
        let a = sample();
        let mut b = sample();
        assert_eq!(a.guid, b.guid);
        b.model_variables[1].name = "force2".into();
        let b = b.finish();
        assert_ne!(a.guid, b.guid);
    }

    #[test]
    fn structure_lists_outputs_and_initial_unknowns() {
        let md = sample();
        assert_eq!(md.model_structure.outputs.iter().map(|u| u.index).collect::<Vec<_>>(), vec![3, 4]);
        assert_eq!(md.model_structure.initial_unknowns.iter().map(|u| u.index).collect::<Vec<_>>(), vec![3, 4, 6]);
        let angle = md.variable("angle").unwrap();
        assert!(matches!(&angle.kind, VarKind::Real(a) if a.display_unit.as_deref() == Some("deg")));
    }

    #[test]
    fn feedthrough_becomes_dependencies() {
        let mut md = sample();
        md = md.finish_with_feedthrough(&[("angle", &["force", "flag"])]);
        let ms = &md.model_structure;
        // angle (3) follows force (2) and flag (5); count (4) follows no input: an empty list
        assert_eq!(ms.outputs[0].dependencies, Some(vec![2, 5]));
        assert_eq!(ms.outputs[0].dependencies_kind, Some(vec!["dependent".to_string(); 2]));
        assert_eq!(ms.outputs[1].dependencies, Some(vec![]));
        // initial unknowns: every parameter (mass, 1) and the output's inputs
        assert_eq!(ms.initial_unknowns.iter().map(|u| u.dependencies.clone().unwrap()).collect::<Vec<_>>(), vec![vec![1, 2, 5], vec![1], vec![1]]);
        let xml = md.to_xml();
        assert!(xml.contains(r#"<Unknown index="4" dependencies="" dependenciesKind=""/>"#), "{xml}");
        assert_eq!(ModelDescription::from_xml(&xml).unwrap(), md);
        assert!(md.check().is_empty(), "{:?}", md.check());
        // without a declaration the attribute is absent ("depends on all")
        assert!(sample().model_structure.outputs.iter().all(|u| u.dependencies.is_none()));
    }

    #[test]
    #[should_panic(expected = "'force', which is not an output")]
    fn feedthrough_of_a_non_output_is_refused() {
        sample().finish_with_feedthrough(&[("force", &[])]);
    }

    #[test]
    #[should_panic(expected = "names 'f0', which is not an input")]
    fn feedthrough_from_a_non_input_is_refused() {
        sample().finish_with_feedthrough(&[("angle", &["f0"])]);
    }

    #[test]
    fn structured_names_follow_the_grammar() {
        for ok in ["x", "a.b_2.c", "_x", "a[1]", "a[1,2].b[3]", "der(x)", "der(a.b,2)", "'a b'", "'it\\'s'.x", "'[1]'"] {
            assert_eq!(structured_name(ok), Ok(()), "{ok}");
        }
        for (bad, at) in [("2x", 0), ("a..b", 2), ("a.", 2), ("a[]", 2), ("a[1, 2]", 4), ("der(x", 5), ("der(x,)", 6), ("''", 1), ("'a", 2), ("a b", 1), ("a-b", 1), ("", 0)] {
            assert_eq!(structured_name(bad), Err(at), "{bad}");
        }
    }

    #[test]
    fn fmpy_rules_are_checked() {
        let mut md = sample();
        md.model_variables.push(boolean("b", 1, Causality::Local, Variability::Continuous, None, "continuous Boolean"));
        md.model_variables.push(real("bad name", 9, Causality::Local, Variability::Continuous, "", None, "a name with a space"));
        md.model_variables.push(real("c", 10, Causality::CalculatedParameter, Variability::Fixed, "", None, "calculated, initial exact"));
        md.model_variables.last_mut().unwrap().initial = Some(Initial::Exact);
        md.model_structure.initial_unknowns.clear();
        md.model_structure.outputs[0].dependencies_kind = Some(vec!["dependent".into()]);
        let p = md.check().join("\n");
        assert!(p.contains("'b' is of type Boolean and declared variability=\"continuous\""), "{p}");
        assert!(p.contains("'bad name' is not a legal name"), "{p}");
        assert!(p.contains("'c': the combination causality=\"calculatedParameter\" and variability=\"fixed\" and initial=\"exact\" is not allowed"), "{p}");
        assert!(p.contains("ModelStructure has no <InitialUnknowns>, but FMI 2.0 (section 2.2.8) requires one listing 'angle', 'count', 'f0', 'c'"), "{p}");
        assert!(p.contains("'angle' has dependenciesKind but no dependencies"), "{p}");
        // the producer's own descriptions have none of these problems
        assert!(sample().check().is_empty(), "{:?}", sample().check());
    }

    #[test]
    fn reader_tolerates_vendor_content() {
        let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{x}" vendorAttr="1" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true"><SourceFiles><File name="a.c"/></SourceFiles></CoSimulation>
  <VendorAnnotations><Tool name="X"><Anything deep="yes"/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="1" causality="output" foo="bar"><Real unit="m"/><Annotations/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>"#;
        let md = ModelDescription::from_xml(xml).unwrap();
        assert_eq!(md.model_variables[0].unit(), Some("m"));
        assert!(md.co_simulation.unwrap().can_handle_variable_communication_step_size);
    }

    #[test]
    fn semantic_problems_are_reported() {
        let mut md = sample();
        md.fmi_version = "3.0".into();
        md.model_variables.push(real("mass", 9, Causality::Parameter, Variability::Fixed, "kg", None, "dup"));
        let p = md.check();
        assert!(p.iter().any(|s| s.contains("fmiVersion")));
        assert!(p.iter().any(|s| s.contains("used twice")));
        assert!(p.iter().any(|s| s.contains("needs a start value")));
        assert!(ModelDescription::from_xml("<notAnFmu/>").is_err());
        assert!(ModelDescription::from_xml(r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g"><ModelVariables><ScalarVariable name="x" valueReference="abc"><Real/></ScalarVariable></ModelVariables></fmiModelDescription>"#).is_err());
    }
}

