#![deny(unsafe_op_in_unsafe_fn)]
//! `dat_tensioner`: the hydro-pneumatic Direct Acting Tensioner (DAT) of docs/model.md §2.
//!
//! [`model`] is the pure physics (no FFI, no I/O, deterministic).
pub mod model;
pub mod fmu;
