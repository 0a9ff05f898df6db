//! Pure physics of the hydro-pneumatic Direct Acting Tensioner (docs/model.md §2): no FFI, no I/O,
//! deterministic. See [`tensioner`] for the equations, signs and numerics, [`dopri`] for the
//! Dormand–Prince integrator and its event location, [`params`] for the reference case and its
//! sizing arithmetic.

// `!(x > 0.0)` is used on purpose throughout: it is true for NaN, which `x <= 0.0` is not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod dopri;
pub mod params;
pub mod tensioner;

pub use params::{Mode, ParamError, Params};
pub use tensioner::{Inputs, Outputs, Stats, StepError, Tensioner};

#[cfg(test)]
mod tests;
