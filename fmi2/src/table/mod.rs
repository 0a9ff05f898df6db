//! Producer-side variable tables: an FMU is its model plus one [`Table`].
//!
//! An FMU lists its variables once, as `&'static [Real<M>]` etc. built with the row macros
//! ([`param!`](crate::param), [`input!`](crate::input), [`output!`](crate::output),
//! [`calculated!`](crate::calculated), [`int_param!`](crate::int_param), …); the value reference
//! of a row is its index in its list (per base type). The same rows produce the modelDescription
//! variables (start values read from a default instance) and serve fmi2Get/Set, so the two can
//! never disagree. [`TableFmu`] is the FMU instance of every table model: it implements
//! [`crate::Model`] once, so that `fmi2::export_fmu!(TableFmu<MyModel>)` is all the export glue.
//!
//! The export layer looks every value reference up once, in the registry it builds from the
//! description ([`crate::export`]), and checks there whether the variable may be set; the table
//! only maps the reference to its accessor.

pub mod units;

use crate::description::{self, Causality, DefaultExperiment, ModelDescription, ScalarVariable, Variability};
use crate::export::{Model, ModelError, ModelResult};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// A parameter set that cannot be simulated, in the same shape for every model of the project:
/// the model field at fault (its name in the model's parameter struct), its value where one
/// number says it, and what is wrong. [`Table::param_message`] names the FMI variable instead.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize, Deserialize)]
#[error("parameter `{field}`{}: {reason}", value.map(|v| format!(" = {v}")).unwrap_or_default())]
pub struct ParamError {
    pub field: String,
    pub value: Option<f64>,
    pub reason: String,
}

impl ParamError {
    /// A field and what is wrong with it (the reason may quote the value itself).
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ParamError { field: field.into(), value: None, reason: reason.into() }
    }
    /// A field, its value and what is wrong with it.
    pub fn with_value(field: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        ParamError { field: field.into(), value: Some(value), reason: reason.into() }
    }
}

/// The model behind a table FMU: its parameter, input and output types and its table.
pub trait Physics: Clone + std::fmt::Debug + Serialize + DeserializeOwned + 'static {
    type Params: Clone + Default + std::fmt::Debug + Serialize + DeserializeOwned + 'static;
    type Inputs: Copy + std::fmt::Debug + Serialize + DeserializeOwned + 'static;
    type Outputs: Copy + Default + std::fmt::Debug + Serialize + DeserializeOwned + 'static;
    fn table() -> &'static Table<Self>;
}

/// An integer-coded parameter type: a count, a seed or a choice. The code the host sets is kept
/// as given and converted, checked, when the model is built, so that a wrong value is reported as
/// the host gave it (never clamped or cast first).
pub trait IntParam: Sized {
    fn to_code(&self) -> i32;
    /// The value for `code`, or what the valid codes are.
    fn from_code(code: i32) -> Result<Self, String>;
}

impl IntParam for usize {
    fn to_code(&self) -> i32 {
        i32::try_from(*self).unwrap_or(i32::MAX)
    }
    fn from_code(code: i32) -> Result<Self, String> {
        usize::try_from(code).map_err(|_| "a count cannot be negative".to_string())
    }
}

impl IntParam for u64 {
    fn to_code(&self) -> i32 {
        i32::try_from(*self).unwrap_or(i32::MAX)
    }
    fn from_code(code: i32) -> Result<Self, String> {
        u64::try_from(code).map_err(|_| "it cannot be negative".to_string())
    }
}

/// The valid codes of a choice as the messages list them: "use 0 (a), 1 (b) or 2 (c)".
pub fn codes_hint(codes: &[(i32, &str)]) -> String {
    let each: Vec<String> = codes.iter().map(|(k, what)| format!("{k} ({what})")).collect();
    match each.split_last() {
        Some((last, [])) => format!("use {last}"),
        Some((last, rest)) => format!("use {} or {last}", rest.join(", ")),
        None => "no value is valid".into(),
    }
}

/// The integer codes of an enum parameter, both ways, from one list:
/// `fmi2::int_codes!(Mode { 0 => ForceIn: "force in", 1 => VelocityIn: "velocity in" });`
#[macro_export]
macro_rules! int_codes {
    ($ty:ty { $($code:literal => $variant:ident : $what:literal),+ $(,)? }) => {
        impl $crate::table::IntParam for $ty {
            fn to_code(&self) -> i32 {
                match self {
                    $(<$ty>::$variant => $code,)+
                }
            }
            fn from_code(code: i32) -> Result<Self, String> {
                match code {
                    $($code => Ok(<$ty>::$variant),)+
                    _ => Err($crate::table::codes_hint(&[$(($code, $what)),+])),
                }
            }
        }
    };
}

/// The setter of an input's derivative: (inputs, order, value).
pub type DerivativeSetter<I> = fn(&mut I, usize, f64);

/// The extra check of a restored model: (model, decoded parameters, start time, cached outputs).
pub type RestoreCheck<M> = fn(&M, &<M as Physics>::Params, f64, &<M as Physics>::Outputs) -> Result<(), String>;

/// How a Real row reaches its value.
pub enum RealKind<M: Physics> {
    /// A fixed parameter (a field of the parameters).
    Param { get: fn(&M::Params) -> f64, set: fn(&mut M::Params, f64) },
    /// A continuous input; `der` sets its derivative of the given order (1..=`max_order`) for
    /// fmi2SetRealInputDerivatives. Setting the value starts a new polynomial (derivatives 0).
    Input { get: fn(&M::Inputs) -> f64, set: fn(&mut M::Inputs, f64), der: Option<(u8, DerivativeSetter<M::Inputs>)> },
    /// A continuous output.
    Output { get: fn(&M::Outputs) -> f64 },
    /// A calculated parameter, read from the built model (NaN before).
    Calculated { get: fn(&M) -> f64 },
}

/// A Real variable row.
pub struct Real<M: Physics> {
    pub name: &'static str,
    /// The model field behind a parameter (as the model names it in its errors), or "".
    pub field: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub kind: RealKind<M>,
}

/// How an Integer row reaches its value.
pub enum IntegerKind<M: Physics> {
    /// A fixed parameter: the code of the default parameters, and the checked conversion into
    /// the parameters when the model is built.
    Param { code: fn(&M::Params) -> i32, apply: fn(&mut M::Params, i32) -> Result<(), String> },
    /// A discrete output.
    Output { get: fn(&M::Outputs) -> i32 },
}

/// An Integer variable row.
pub struct Integer<M: Physics> {
    pub name: &'static str,
    pub field: &'static str,
    pub description: &'static str,
    pub kind: IntegerKind<M>,
}

/// How a Boolean row reaches its value.
pub enum BooleanKind<M: Physics> {
    Param { get: fn(&M::Params) -> bool, set: fn(&mut M::Params, bool) },
    /// A discrete input.
    Input { get: fn(&M::Inputs) -> bool, set: fn(&mut M::Inputs, bool) },
    /// A discrete output.
    Output { get: fn(&M::Outputs) -> bool },
}

/// A Boolean variable row.
pub struct Boolean<M: Physics> {
    pub name: &'static str,
    pub field: &'static str,
    pub description: &'static str,
    pub kind: BooleanKind<M>,
}

/// The direct feedthrough of one output: its name and the inputs whose values it depends on at the
/// same communication point (fmi2Set of the input, fmi2Get of the output, no fmi2DoStep between),
/// in any exchange mode the parameters select.
pub type Feedthrough = (&'static str, &'static [&'static str]);

/// Everything an FMU is besides its model: the description's header, the variables, the
/// feedthrough, and how the model is built, fed and stepped.
pub struct Table<M: Physics> {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    /// `env!("CARGO_PKG_VERSION")` of the FMU crate.
    pub version: &'static str,
    pub default_experiment: DefaultExperiment,
    pub reals: &'static [Real<M>],
    pub integers: &'static [Integer<M>],
    pub booleans: &'static [Boolean<M>],
    /// The value reference of the first Real, Integer and Boolean row; the others follow by
    /// index. `[0, 0, 0]` numbers each base type from 0; other bases make the references unique
    /// across types.
    pub vr_base: [u32; 3],
    /// The outputs with direct feedthrough; an output not listed depends on no input. Written as
    /// the ModelStructure's `dependencies` ([`ModelDescription::finish_with_feedthrough`]); each
    /// FMU's measured-feedthrough test compares it with the built FMU. `None`: not declared.
    pub feedthrough: Option<&'static [Feedthrough]>,
    /// The model from the (decoded) parameters at the start time.
    pub build: fn(&M::Params, f64) -> Result<M, ParamError>,
    /// The inputs of a new instance (before the host sets any).
    pub start_inputs: fn(&M::Params) -> M::Inputs,
    pub set_inputs: fn(&mut M, M::Inputs),
    pub outputs: fn(&M) -> M::Outputs,
    /// Advance from `t` by `h`; on error the model is unchanged.
    pub step: fn(&mut M, f64, f64) -> ModelResult<()>,
    /// Extra checks of a model restored by fmi2DeSerializeFMUstate against the decoded
    /// parameters, the start time and the cached outputs (the inputs and the start time are
    /// checked finite for every table FMU).
    pub check_restored: Option<RestoreCheck<M>>,
}

impl<M: Physics> Table<M> {
    /// ModelVariables for the description; start values of parameters and inputs come from `sample`
    /// (a freshly instantiated FMU). Order: Reals, Integers, Booleans, each by value reference.
    pub fn variables(&self, sample: &TableFmu<M>) -> Vec<ScalarVariable> {
        use Causality::*;
        use Variability::*;
        let mut v = Vec::new();
        for (k, r) in self.reals.iter().enumerate() {
            let (c, var, start) = match &r.kind {
                RealKind::Param { get, .. } => (Parameter, Fixed, Some(get(&sample.p))),
                RealKind::Input { get, .. } => (Input, Continuous, Some(get(&sample.inp))),
                RealKind::Output { .. } => (Output, Continuous, None),
                RealKind::Calculated { .. } => (CalculatedParameter, Fixed, None),
            };
            v.push(description::real(r.name, self.vr_base[0] + k as u32, c, var, r.unit, start, r.description));
        }
        for (k, r) in self.integers.iter().enumerate() {
            let (c, var, start) = match &r.kind {
                IntegerKind::Param { .. } => (Parameter, Fixed, Some(sample.codes[k])),
                IntegerKind::Output { .. } => (Output, Discrete, None),
            };
            v.push(description::integer(r.name, self.vr_base[1] + k as u32, c, var, start, r.description));
        }
        for (k, r) in self.booleans.iter().enumerate() {
            let (c, var, start) = match &r.kind {
                BooleanKind::Param { get, .. } => (Parameter, Fixed, Some(get(&sample.p))),
                BooleanKind::Input { get, .. } => (Input, Discrete, Some(get(&sample.inp))),
                BooleanKind::Output { .. } => (Output, Discrete, None),
            };
            v.push(description::boolean(r.name, self.vr_base[2] + k as u32, c, var, start, r.description));
        }
        v
    }

    /// The complete model description of the FMU.
    pub fn model_description(&'static self) -> ModelDescription {
        let mut md = ModelDescription::co_simulation_fmu(self.model_name, self.model_identifier, self.description, self.version);
        md.default_experiment = Some(self.default_experiment.clone());
        if self.reals.iter().any(|r| matches!(r.kind, RealKind::Input { der: Some(_), .. })) {
            if let Some(cs) = md.co_simulation.as_mut() {
                // Input derivatives are accepted; output derivatives are not provided, so
                // maxOutputDerivativeOrder stays 0.
                cs.can_interpolate_inputs = true;
            }
        }
        md.model_variables = self.variables(&TableFmu::<M>::instantiate("", ""));
        md.finish_with(self.feedthrough, &units::known_unit)
    }

    /// Value reference of a Real by name (for tests and in-process drivers).
    pub fn real_vr(&self, name: &str) -> Option<u32> {
        self.reals.iter().position(|r| r.name == name).map(|k| self.vr_base[0] + k as u32)
    }
    pub fn integer_vr(&self, name: &str) -> Option<u32> {
        self.integers.iter().position(|r| r.name == name).map(|k| self.vr_base[1] + k as u32)
    }
    pub fn boolean_vr(&self, name: &str) -> Option<u32> {
        self.booleans.iter().position(|r| r.name == name).map(|k| self.vr_base[2] + k as u32)
    }
    /// The FMI variable behind a model field, so that a model's parameter error names what the user set.
    pub fn variable_for_field(&self, field: &str) -> Option<&'static str> {
        let hit = |f: &'static str, n: &'static str| (!f.is_empty() && f == field).then_some(n);
        self.reals
            .iter()
            .find_map(|r| hit(r.field, r.name))
            .or_else(|| self.integers.iter().find_map(|r| hit(r.field, r.name)))
            .or_else(|| self.booleans.iter().find_map(|r| hit(r.field, r.name)))
    }
    /// A model field as the FMI variable that sets it (the field itself when no row names it).
    pub fn fmi_name<'a>(&self, field: &'a str) -> &'a str {
        self.variable_for_field(field).unwrap_or(field)
    }
    /// A parameter error as the user knows the parameter, by its FMI variable.
    pub fn param_message(&self, e: &ParamError) -> String {
        let name = self.fmi_name(&e.field);
        match e.value {
            Some(v) => format!("parameter '{}' = {} is not valid: {}", name, v, e.reason),
            None => format!("parameter '{}' is not valid: {}", name, e.reason),
        }
    }
}

/// The model of an FMU, built from its parameters when first needed (so that fmi2Get* works in
/// initialization mode) and discarded when a parameter changes, with its outputs for the current
/// inputs recomputed only after a step or an input change.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Lazy<M: Physics> {
    model: Option<M>,
    out: M::Outputs,
    fresh: bool,
}

impl<M: Physics> Lazy<M> {
    pub fn new() -> Self {
        Lazy { model: None, out: M::Outputs::default(), fresh: false }
    }
    /// The outputs as of the last [`update`](Self::update).
    pub fn out(&self) -> &M::Outputs {
        &self.out
    }
    pub fn model(&self) -> Option<&M> {
        self.model.as_ref()
    }
    /// Build with `build` unless there is a model, then bring the outputs up to date for `inputs`.
    pub fn update(&mut self, inputs: M::Inputs, build: impl FnOnce() -> ModelResult<M>) -> ModelResult<()> {
        if self.model.is_none() {
            self.model = Some(build()?);
            self.fresh = false;
        }
        if !self.fresh {
            let t = M::table();
            let m = self.model.as_mut().expect("built above");
            (t.set_inputs)(m, inputs);
            self.out = (t.outputs)(m);
            self.fresh = true;
        }
        Ok(())
    }
    /// Parameters changed: the model has to be built again.
    pub fn discard(&mut self) {
        self.model = None;
        self.fresh = false;
    }
    /// Inputs changed: the outputs are stale.
    pub fn stale(&mut self) {
        self.fresh = false;
    }
    /// The model, with `inputs` applied, to advance it (the outputs become stale).
    pub fn model_for_step(&mut self, inputs: M::Inputs) -> ModelResult<&mut M> {
        self.fresh = false;
        let m = self.model.as_mut().ok_or_else(|| ModelError::new("the model is not initialised"))?;
        (M::table().set_inputs)(m, inputs);
        Ok(m)
    }
}

impl<M: Physics> Default for Lazy<M> {
    fn default() -> Self {
        Self::new()
    }
}

/// The FMU instance of a table model: the parameters and inputs as the host set them (the
/// integer parameters as their codes), the start time, and the model once built.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct TableFmu<M: Physics> {
    pub p: M::Params,
    /// The Integer parameters as the host set them, by value reference (0 for outputs); decoded
    /// and checked when the model is built.
    pub codes: Vec<i32>,
    pub inp: M::Inputs,
    pub start_time: f64,
    pub lazy: Lazy<M>,
}

impl<M: Physics> TableFmu<M> {
    /// The parameters with the integer codes converted into them (checked, in table order).
    pub fn decoded(&self) -> ModelResult<M::Params> {
        let t = M::table();
        let mut p = self.p.clone();
        for (r, &code) in t.integers.iter().zip(&self.codes) {
            if let IntegerKind::Param { apply, .. } = r.kind {
                apply(&mut p, code).map_err(|why| ModelError::new(format!("parameter '{}' = {} is not valid: {}", r.name, code, why)))?;
            }
        }
        Ok(p)
    }

    /// A model built from the parameters as the host set them; a rejected parameter is named by
    /// its FMI variable.
    pub fn build(&self) -> ModelResult<M> {
        let t = M::table();
        (t.build)(&self.decoded()?, self.start_time).map_err(|e| ModelError::new(t.param_message(&e)))
    }

    /// Bring derived values (outputs, calculated parameters) up to date before a read.
    fn refresh(&mut self) -> ModelResult<()> {
        let inp = self.inp;
        let built = if self.lazy.model().is_none() { Some(self.build()) } else { None };
        self.lazy.update(inp, || built.expect("built when there is no model"))
    }
}

/// The row of value reference `vr` among `rows` numbered from `base`, with its index.
fn row<'a, T>(rows: &'a [T], base: u32, ty: &str, vr: u32) -> ModelResult<(usize, &'a T)> {
    vr.checked_sub(base)
        .and_then(|k| rows.get(k as usize).map(|r| (k as usize, r)))
        .ok_or_else(|| ModelError::new(format!("no {} variable {}", ty, vr)))
}

fn cannot_set(name: &str) -> ModelError {
    ModelError::new(format!("'{}' cannot be set", name))
}

impl<M: Physics> Model for TableFmu<M> {
    fn model_description() -> ModelDescription {
        M::table().model_description()
    }

    fn instantiate(_name: &str, _res: &str) -> Self {
        let t = M::table();
        let p = M::Params::default();
        let codes = t
            .integers
            .iter()
            .map(|r| match r.kind {
                IntegerKind::Param { code, .. } => code(&p),
                IntegerKind::Output { .. } => 0,
            })
            .collect();
        let inp = (t.start_inputs)(&p);
        TableFmu { p, codes, inp, start_time: 0.0, lazy: Lazy::new() }
    }

    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        self.refresh()?;
        Ok(match &row(M::table().reals, M::table().vr_base[0], "Real", vr)?.1.kind {
            RealKind::Param { get, .. } => get(&self.p),
            RealKind::Input { get, .. } => get(&self.inp),
            RealKind::Output { get } => get(self.lazy.out()),
            RealKind::Calculated { get } => self.lazy.model().map_or(f64::NAN, get),
        })
    }
    /// Set a Real; a NaN or infinite value is rejected here, before it can reach the model.
    fn set_real(&mut self, vr: u32, x: f64) -> ModelResult<()> {
        let (_, r) = row(M::table().reals, M::table().vr_base[0], "Real", vr)?;
        if !x.is_finite() {
            return Err(ModelError::new(format!("value {} for '{}' is not a finite number", x, r.name)));
        }
        match &r.kind {
            RealKind::Param { set, .. } => {
                set(&mut self.p, x);
                self.lazy.discard();
            }
            RealKind::Input { set, .. } => {
                set(&mut self.inp, x);
                self.lazy.stale();
            }
            _ => return Err(cannot_set(r.name)),
        }
        Ok(())
    }
    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        self.refresh()?;
        let (k, r) = row(M::table().integers, M::table().vr_base[1], "Integer", vr)?;
        Ok(match &r.kind {
            IntegerKind::Param { .. } => self.codes[k],
            IntegerKind::Output { get } => get(self.lazy.out()),
        })
    }
    fn set_integer(&mut self, vr: u32, x: i32) -> ModelResult<()> {
        let (k, r) = row(M::table().integers, M::table().vr_base[1], "Integer", vr)?;
        match &r.kind {
            IntegerKind::Param { .. } => {
                self.codes[k] = x;
                self.lazy.discard();
                Ok(())
            }
            IntegerKind::Output { .. } => Err(cannot_set(r.name)),
        }
    }
    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        self.refresh()?;
        Ok(match &row(M::table().booleans, M::table().vr_base[2], "Boolean", vr)?.1.kind {
            BooleanKind::Param { get, .. } => get(&self.p),
            BooleanKind::Input { get, .. } => get(&self.inp),
            BooleanKind::Output { get } => get(self.lazy.out()),
        })
    }
    fn set_boolean(&mut self, vr: u32, x: bool) -> ModelResult<()> {
        let (_, r) = row(M::table().booleans, M::table().vr_base[2], "Boolean", vr)?;
        match &r.kind {
            BooleanKind::Param { set, .. } => {
                set(&mut self.p, x);
                self.lazy.discard();
            }
            BooleanKind::Input { set, .. } => {
                set(&mut self.inp, x);
                self.lazy.stale();
            }
            BooleanKind::Output { .. } => return Err(cannot_set(r.name)),
        }
        Ok(())
    }

    fn enter_initialization(&mut self, start_time: f64, _stop: Option<f64>) -> ModelResult<()> {
        self.start_time = start_time;
        self.lazy.discard();
        Ok(())
    }

    fn exit_initialization(&mut self) -> ModelResult<()> {
        // Build from the final parameters (and report their errors here, as the standard wants).
        self.lazy.discard();
        self.refresh()
    }

    fn do_step(&mut self, t: f64, h: f64) -> ModelResult<()> {
        let inp = self.inp;
        (M::table().step)(self.lazy.model_for_step(inp)?, t, h)
    }

    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> ModelResult<()> {
        let (_, r) = row(M::table().reals, M::table().vr_base[0], "Real", vr)?;
        let RealKind::Input { der: Some((max, set)), .. } = r.kind else {
            return Err(ModelError::new(format!("input derivatives are not supported (value reference {})", vr)));
        };
        if order < 1 || order > i32::from(max) {
            return Err(ModelError::new(format!("input derivative order {order} of '{}' is not supported (1 to {max})", r.name)));
        }
        if !value.is_finite() {
            return Err(ModelError::new(format!("derivative {} for '{}' is not a finite number", value, r.name)));
        }
        set(&mut self.inp, order as usize, value);
        self.lazy.stale();
        Ok(())
    }

    fn check_restored(&self) -> ModelResult<()> {
        let t = M::table();
        let refused = |why: String| ModelError::new(format!("the {} state was refused: {why}", t.model_identifier));
        for r in t.reals {
            if let RealKind::Input { get, .. } = r.kind {
                let v = get(&self.inp);
                if !v.is_finite() {
                    return Err(refused(format!("'{}' = {v} is not finite", r.name)));
                }
            }
        }
        if !self.start_time.is_finite() {
            return Err(refused(format!("'start time' = {} is not finite", self.start_time)));
        }
        if self.codes.len() != t.integers.len() {
            return Err(refused("the integer parameters do not match the variable table".into()));
        }
        let (Some(m), Some(check)) = (self.lazy.model(), t.check_restored) else { return Ok(()) };
        let p = self.decoded().map_err(|e| refused(e.message))?;
        check(m, &p, self.start_time, self.lazy.out()).map_err(refused)
    }
}

/// A Real parameter row: `param!("name", "unit", "description", field.path)`.
#[macro_export]
macro_rules! param {
    ($name:literal, $unit:literal, $desc:literal, $($field:ident).+) => {
        $crate::table::Real { name: $name, field: stringify!($($field).+), unit: $unit, description: $desc,
            kind: $crate::table::RealKind::Param { get: |p| p.$($field).+, set: |p, v| p.$($field).+ = v } }
    };
}

/// A Real input row: `input!("name", "unit", "description", field)`; with `, derivatives = N`
/// the field is `[f64; N + 1]`, the value and its derivatives up to order N
/// (fmi2SetRealInputDerivatives; the FMU then declares canInterpolateInputs).
#[macro_export]
macro_rules! input {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        $crate::table::Real { name: $name, field: "", unit: $unit, description: $desc,
            kind: $crate::table::RealKind::Input { get: |i| i.$field, set: |i, v| i.$field = v, der: None } }
    };
    ($name:literal, $unit:literal, $desc:literal, $field:ident, derivatives = $n:literal) => {
        $crate::table::Real { name: $name, field: "", unit: $unit, description: $desc,
            kind: $crate::table::RealKind::Input {
                get: |i| i.$field[0],
                set: |i, v| { i.$field = [0.0; $n + 1]; i.$field[0] = v; },
                der: Some(($n, |i, order, v| i.$field[order] = v)),
            } }
    };
}

/// A Real output row: `output!("name", "unit", "description", field)` (a field of the outputs).
#[macro_export]
macro_rules! output {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        $crate::table::Real { name: $name, field: "", unit: $unit, description: $desc, kind: $crate::table::RealKind::Output { get: |o| o.$field } }
    };
}

/// A calculated parameter row: `calculated!("name", "unit", "description", method)`, read as
/// `model.method()` once the model is built.
#[macro_export]
macro_rules! calculated {
    ($name:literal, $unit:literal, $desc:literal, $method:ident) => {
        $crate::table::Real { name: $name, field: "", unit: $unit, description: $desc, kind: $crate::table::RealKind::Calculated { get: |m| m.$method() } }
    };
}

/// An Integer parameter row: `int_param!("name", "description", field.path)`; the field's type
/// implements [`IntParam`] (a count, a seed, or an enum with [`int_codes!`](crate::int_codes)).
#[macro_export]
macro_rules! int_param {
    ($name:literal, $desc:literal, $($field:ident).+) => {
        $crate::table::Integer { name: $name, field: stringify!($($field).+), description: $desc,
            kind: $crate::table::IntegerKind::Param {
                code: |p| $crate::table::IntParam::to_code(&p.$($field).+),
                apply: |p, code| { p.$($field).+ = $crate::table::IntParam::from_code(code)?; Ok(()) },
            } }
    };
}

/// An Integer output row: `int_output!("name", "description", field)`.
#[macro_export]
macro_rules! int_output {
    ($name:literal, $desc:literal, $field:ident) => {
        $crate::table::Integer { name: $name, field: "", description: $desc, kind: $crate::table::IntegerKind::Output { get: |o| o.$field } }
    };
}

/// A Boolean parameter row: `bool_param!("name", "description", field.path)`.
#[macro_export]
macro_rules! bool_param {
    ($name:literal, $desc:literal, $($field:ident).+) => {
        $crate::table::Boolean { name: $name, field: stringify!($($field).+), description: $desc,
            kind: $crate::table::BooleanKind::Param { get: |p| p.$($field).+, set: |p, v| p.$($field).+ = v } }
    };
}

/// A Boolean input row: `bool_input!("name", "description", field)`.
#[macro_export]
macro_rules! bool_input {
    ($name:literal, $desc:literal, $field:ident) => {
        $crate::table::Boolean { name: $name, field: "", description: $desc, kind: $crate::table::BooleanKind::Input { get: |i| i.$field, set: |i, v| i.$field = v } }
    };
}

/// A Boolean output row: `bool_output!("name", "description", field)`.
#[macro_export]
macro_rules! bool_output {
    ($name:literal, $desc:literal, $field:ident) => {
        $crate::table::Boolean { name: $name, field: "", description: $desc, kind: $crate::table::BooleanKind::Output { get: |o| o.$field } }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_hint_lists_every_code_with_or_before_the_last() {
        assert_eq!(codes_hint(&[(0, "a"), (1, "b")]), "use 0 (a) or 1 (b)");
        assert_eq!(codes_hint(&[(0, "a"), (1, "b"), (2, "c")]), "use 0 (a), 1 (b) or 2 (c)");
    }

    #[test]
    fn a_negative_count_or_seed_is_refused_not_cast() {
        assert_eq!(usize::from_code(-5), Err("a count cannot be negative".to_string()));
        assert!(u64::from_code(-1).is_err());
        assert_eq!(u64::from_code(7), Ok(7));
    }
}
