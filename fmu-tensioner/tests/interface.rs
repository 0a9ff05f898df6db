//! The committed modelDescription/dat_tensioner.xml is the public interface: it must equal what the
//! code generates (run `cargo xtask fmu` to refresh it) and pass the semantic checks.

use dat_tensioner::fmu::TensionerFmu;
use fmi2::Model;

#[test]
fn committed_model_description_is_current() {
    let generated = TensionerFmu::model_description().to_xml();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/dat_tensioner.xml");
    let committed = std::fs::read_to_string(path).expect("modelDescription/dat_tensioner.xml exists");
    assert!(committed == generated, "modelDescription/dat_tensioner.xml is stale: run `cargo xtask fmu` and commit it");
}

#[test]
fn model_description_passes_checks_and_lists_spec_variables() {
    let md = TensionerFmu::model_description();
    assert!(md.check().is_empty(), "{:?}", md.check());
    for name in [
        "rod.force", "rod.accel", "platform.accel_z", "arv.trigger", "rod.velocity", "piston.stroke", "piston.payout",
        "piston.velocity", "piston.accel", "cylinder.force", "lpv.p", "lpv.T", "hpv.p", "hpv.T", "annulus.p",
        "accumulator.position", "endstop.force", "endstop.contacts", "arv.area", "cylinder.force_start", "rod.force_out",
    ] {
        assert!(md.variable(name).is_some(), "variable {} missing", name);
    }
    let back = fmi2::ModelDescription::from_xml(&md.to_xml()).unwrap();
    assert_eq!(back, md);
}
