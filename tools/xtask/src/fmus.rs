//! The FMUs this repository produces.

use fmi2::{Model, ModelDescription};

pub struct Fmu {
    pub id: &'static str,
    pub package: &'static str,
    pub description: fn() -> ModelDescription,
}

pub fn all() -> Vec<Fmu> {
    vec![
        Fmu { id: dat_tensioner::fmu::MODEL_IDENTIFIER, package: "fmu-tensioner", description: dat_tensioner::fmu::TensionerFmu::model_description },
        Fmu { id: riser_platform::fmu::MODEL_IDENTIFIER, package: "fmu-riser", description: riser_platform::fmu::RiserFmu::model_description },
    ]
}
