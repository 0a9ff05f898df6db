//! The committed modelDescription/riser_platform.xml is the public interface: it must equal what the
//! code generates (run `cargo xtask fmu` to refresh it) and pass the semantic checks.

use fmi2::Model;
use riser_platform::fmu::RiserFmu;

#[test]
fn committed_model_description_is_current() {
    let generated = RiserFmu::model_description().to_xml();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/riser_platform.xml");
    let committed = std::fs::read_to_string(path).expect("modelDescription/riser_platform.xml exists");
    assert!(committed == generated, "modelDescription/riser_platform.xml is stale: run `cargo xtask fmu` and commit it");
}

#[test]
fn model_description_passes_checks_and_lists_spec_variables() {
    let md = RiserFmu::model_description();
    assert!(md.check().is_empty(), "{:?}", md.check());
    for name in [
        "winch.payout_rate", "winch.payout", "disconnect", "winch.tension", "winch.accel", "platform.surge", "platform.heave",
        "platform.pitch", "platform.accel_z", "riser.top_tension", "endstop.force", "lmrp.x", "lmrp.z", "lmrp.vz",
        "lmrp.clearance", "connector.force", "ufj.angle", "lfj.angle", "wave.elevation", "disconnected",
        "platform.hull_mass", "riser.stack_mass", "winch.tension_start",
    ] {
        assert!(md.variable(name).is_some(), "variable {} missing", name);
    }
}
