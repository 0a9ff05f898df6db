#![deny(unsafe_op_in_unsafe_fn)]
// `!(x > 0.0)` is used on purpose throughout: it also rejects NaN. Index loops over nodes, strips
// and lines are kept where they index several arrays at once (clearer in the numerics than zips);
// the tests set the reference parameters field by field from `Params::default()`.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![cfg_attr(test, allow(clippy::field_reassign_with_default))]
//! `riser_platform`: waves, current, the spar platform with its catenary mooring, the lumped-mass
//! riser with the LMRP, the winch wire standing in for the tensioner cylinder and the end-stop
//! arrangement (docs/model.md §3). [`system`] couples the parts into the model; [`fmu`] is its
//! variable table, which makes it an FMU.
pub mod bop;
pub mod current;
pub mod fmu;
pub mod mooring;
pub mod mud;
pub mod params;
pub mod platform;
pub mod riser;
pub mod system;
pub mod waves;
pub mod winch;

/// The stand-in tensioner of the unit tests (not part of the library).
#[cfg(test)]
#[path = "../tests/support/standin.rs"]
mod standin;
