//! The project's unit table: the SI base-unit exponents (kg, m, s, A, K, rad) of the units the
//! FMUs of riser-cosim use, and the display units offered for each. It is this project's
//! choice, not part of FMI, so it lives here with the tables rather than in the description's
//! data model; [`super::Table::model_description`] hands it to
//! [`ModelDescription::finish_with`](crate::description::ModelDescription::finish_with).

use crate::description::{BaseUnit, DisplayUnit};

/// SI base-unit exponents (kg, m, s, A, K) of the units our FMUs use, and the display units offered.
pub fn known_unit(name: &str) -> Option<(BaseUnit, Vec<DisplayUnit>)> {
    let b = |kg, m, s, k, rad| BaseUnit { kg, m, s, a: 0, k, mol: 0, cd: 0, rad, factor: 1.0, offset: 0.0 };
    let du = |n: &str, f: f64, o: f64| DisplayUnit { name: n.into(), factor: f, offset: o };
    Some(match name {
        "m" => (b(0, 1, 0, 0, 0), vec![du("mm", 1000.0, 0.0)]),
        "s" => (b(0, 0, 1, 0, 0), vec![]),
        "kg" => (b(1, 0, 0, 0, 0), vec![du("t", 1e-3, 0.0)]),
        "K" => (b(0, 0, 0, 1, 0), vec![du("degC", 1.0, -273.15)]),
        "N" => (b(1, 1, -2, 0, 0), vec![du("kN", 1e-3, 0.0)]),
        "Pa" => (b(1, -1, -2, 0, 0), vec![du("bar", 1e-5, 0.0)]),
        "J" => (b(1, 2, -2, 0, 0), vec![du("kJ", 1e-3, 0.0)]),
        "W" => (b(1, 2, -3, 0, 0), vec![]),
        "m/s" => (b(0, 1, -1, 0, 0), vec![]),
        "m/s2" => (b(0, 1, -2, 0, 0), vec![]),
        "m2" => (b(0, 2, 0, 0, 0), vec![du("cm2", 1e4, 0.0)]),
        "m3" => (b(0, 3, 0, 0, 0), vec![du("l", 1e3, 0.0)]),
        "m3/s" => (b(0, 3, -1, 0, 0), vec![]),
        "kg/m3" => (b(1, -3, 0, 0, 0), vec![]),
        "kg/m" => (b(1, -1, 0, 0, 0), vec![]),
        "N/m" => (b(1, 0, -2, 0, 0), vec![du("kN/m", 1e-3, 0.0)]),
        "N/m2" => (b(1, -1, -2, 0, 0), vec![]),
        "N.s/m" => (b(1, 0, -1, 0, 0), vec![]),
        "N.s2/m2" => (b(1, -1, 0, 0, 0), vec![]),
        "W/K" => (b(1, 2, -3, -1, 0), vec![]),
        "J/(kg.K)" => (b(0, 2, -2, -1, 0), vec![]),
        "N.m" => (b(1, 2, -2, 0, 0), vec![]),
        "N.m/rad" => (b(1, 2, -2, 0, -1), vec![du("N.m/deg", std::f64::consts::PI / 180.0, 0.0)]),
        "rad" => (b(0, 0, 0, 0, 1), vec![du("deg", 180.0 / std::f64::consts::PI, 0.0)]),
        "rad/s" => (b(0, 0, -1, 0, 1), vec![]),
        "Hz" => (b(0, 0, -1, 0, 0), vec![]),
        "1" => (b(0, 0, 0, 0, 0), vec![]),
        _ => return None,
    })
}
