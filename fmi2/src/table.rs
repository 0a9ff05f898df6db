//! Producer-side variable tables: one static row per variable with its metadata and accessors.
//!
//! An FMU lists its variables once as `&'static [Real<F>]` etc.; the value reference of a row is its
//! index in its list (per base type). The same rows produce the modelDescription variables (start
//! values read from a default instance) and serve fmi2Get/Set, so the two can never disagree.

use crate::description::{self, Causality, ScalarVariable, Variability};
use crate::export::{ModelError, ModelResult};

/// A Real variable row.
pub struct Real<F> {
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: &'static str,
    pub description: &'static str,
    pub get: fn(&F) -> f64,
    /// For parameters and inputs.
    pub set: Option<fn(&mut F, f64)>,
}

/// An Integer variable row.
pub struct Integer<F> {
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub description: &'static str,
    pub get: fn(&F) -> i32,
    pub set: Option<fn(&mut F, i32)>,
}

/// A Boolean variable row.
pub struct Boolean<F> {
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub description: &'static str,
    pub get: fn(&F) -> bool,
    pub set: Option<fn(&mut F, bool)>,
}

/// The three lists of an FMU.
pub struct Table<F: 'static> {
    pub reals: &'static [Real<F>],
    pub integers: &'static [Integer<F>],
    pub booleans: &'static [Boolean<F>],
}

fn has_start(c: Causality) -> bool {
    matches!(c, Causality::Parameter | Causality::Input)
}

impl<F> Table<F> {
    /// ModelVariables for the description; start values of parameters and inputs come from `sample`
    /// (a freshly instantiated model). Order: Reals, Integers, Booleans, each by value reference.
    pub fn variables(&self, sample: &F) -> Vec<ScalarVariable> {
        let mut v = Vec::new();
        for (k, r) in self.reals.iter().enumerate() {
            let start = has_start(r.causality).then(|| (r.get)(sample));
            v.push(description::real(r.name, k as u32, r.causality, r.variability, r.unit, start, r.description));
        }
        for (k, r) in self.integers.iter().enumerate() {
            let start = has_start(r.causality).then(|| (r.get)(sample));
            v.push(description::integer(r.name, k as u32, r.causality, r.variability, start, r.description));
        }
        for (k, r) in self.booleans.iter().enumerate() {
            let start = has_start(r.causality).then(|| (r.get)(sample));
            v.push(description::boolean(r.name, k as u32, r.causality, r.variability, start, r.description));
        }
        v
    }

    pub fn get_real(&self, f: &F, vr: u32) -> ModelResult<f64> {
        self.reals.get(vr as usize).map(|r| (r.get)(f)).ok_or_else(|| ModelError::new(format!("no Real variable {}", vr)))
    }
    /// Set a Real; a NaN or infinite value is rejected here, before it can reach the model.
    pub fn set_real(&self, f: &mut F, vr: u32, x: f64) -> ModelResult<()> {
        let r = self.reals.get(vr as usize).ok_or_else(|| ModelError::new(format!("no Real variable {}", vr)))?;
        let set = r.set.ok_or_else(|| ModelError::new(format!("'{}' cannot be set", r.name)))?;
        if !x.is_finite() {
            return Err(ModelError::new(format!("value {} for '{}' is not a finite number", x, r.name)));
        }
        set(f, x);
        Ok(())
    }
    pub fn get_integer(&self, f: &F, vr: u32) -> ModelResult<i32> {
        self.integers.get(vr as usize).map(|r| (r.get)(f)).ok_or_else(|| ModelError::new(format!("no Integer variable {}", vr)))
    }
    pub fn set_integer(&self, f: &mut F, vr: u32, x: i32) -> ModelResult<()> {
        let r = self.integers.get(vr as usize).ok_or_else(|| ModelError::new(format!("no Integer variable {}", vr)))?;
        let set = r.set.ok_or_else(|| ModelError::new(format!("'{}' cannot be set", r.name)))?;
        set(f, x);
        Ok(())
    }
    pub fn get_boolean(&self, f: &F, vr: u32) -> ModelResult<bool> {
        self.booleans.get(vr as usize).map(|r| (r.get)(f)).ok_or_else(|| ModelError::new(format!("no Boolean variable {}", vr)))
    }
    pub fn set_boolean(&self, f: &mut F, vr: u32, x: bool) -> ModelResult<()> {
        let r = self.booleans.get(vr as usize).ok_or_else(|| ModelError::new(format!("no Boolean variable {}", vr)))?;
        let set = r.set.ok_or_else(|| ModelError::new(format!("'{}' cannot be set", r.name)))?;
        set(f, x);
        Ok(())
    }
    /// Value reference of a Real by name (for tests and in-process drivers).
    pub fn real_vr(&self, name: &str) -> Option<u32> {
        self.reals.iter().position(|r| r.name == name).map(|k| k as u32)
    }
    pub fn integer_vr(&self, name: &str) -> Option<u32> {
        self.integers.iter().position(|r| r.name == name).map(|k| k as u32)
    }
    pub fn boolean_vr(&self, name: &str) -> Option<u32> {
        self.booleans.iter().position(|r| r.name == name).map(|k| k as u32)
    }
}

/// Shorthand constructors for table rows, usable in `const`/`static` context.
#[macro_export]
macro_rules! real_param {
    ($name:literal, $unit:literal, $desc:literal, $($field:ident).+) => {
        $crate::table::Real { name: $name, causality: $crate::description::Causality::Parameter,
            variability: $crate::description::Variability::Fixed, unit: $unit, description: $desc,
            get: |f| f.$($field).+, set: Some(|f, v| f.$($field).+ = v) }
    };
}
