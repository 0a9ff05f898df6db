//! Print this FMU's modelDescription.xml (used by `cargo xtask fmu`, which must not link the FMU
//! crates itself: each exports the same fmi2* symbols).

use fmi2::Model;

fn main() {
    print!("{}", riser_platform::fmu::RiserFmu::model_description().to_xml());
}
