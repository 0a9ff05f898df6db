#![deny(unsafe_op_in_unsafe_fn)]
//! `oscillator`: a test FMU for the cosim master (see [`model`]).
//!
//! The physics is in [`model`] (pure Rust, exact integration); `fmu` is the FMI 2.0 wrapper.

pub mod model;
pub mod fmu;
