//! The FMUs this repository produces. Their descriptions come from each crate's
//! `<id>_md` example: xtask cannot link the FMU crates (each exports the same fmi2* symbols).

pub struct Fmu {
    pub id: &'static str,
    pub package: &'static str,
}

pub fn all() -> Vec<Fmu> {
    vec![Fmu { id: "dat_tensioner", package: "fmu-tensioner" }, Fmu { id: "riser_platform", package: "fmu-riser" }]
}
