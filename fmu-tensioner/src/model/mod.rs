//! Pure physics of the hydro-pneumatic Direct Acting Tensioner (SPEC.md §2): no FFI, no I/O,
//! deterministic. See [`tensioner`] for the equations, signs and numerics, [`params`] for the
//! reference case and its sizing arithmetic.

pub mod params;
pub mod tensioner;

pub use params::{Mode, ParamError, Params};
pub use tensioner::{Inputs, Outputs, Stats, StepError, Tensioner};

#[cfg(test)]
mod tests;
