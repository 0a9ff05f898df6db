#![deny(unsafe_op_in_unsafe_fn)]
// `!(x > 0.0)` is used on purpose: it is true for NaN, which `x <= 0.0` is not.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
//! FMI 2.0 in one place for the riser-cosim project.
//!
//! - [`abi`]: the C types and function-pointer typedefs of the standard's headers;
//! - [`description`]: the modelDescription.xml data model, writer, reader and checks;
//! - [`export`]: the Co-Simulation export layer (model trait, state machine, panic barrier, FMU
//!   state) and the [`export_fmu!`] macro;
//! - [`table`]: an FMU as its model plus one variable table ([`table::TableFmu`]);
//! - [`package`]: the .fmu archive layout;
//! - [`xml`]: a small element tree used by the description and by SSP readers.

pub mod abi;
pub mod description;
pub mod export;
pub mod package;
pub mod table;
pub mod xml;

pub use description::ModelDescription;
pub use export::{Model, ModelError, ModelResult};
pub use table::ParamError;
