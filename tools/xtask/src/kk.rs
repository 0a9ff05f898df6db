//! `cargo xtask kk`: write the kinematic-kinetic variants of the scenario system files into
//! examples/study/, as element trees (fmi2::xml), not by text substitution.
//!
//! The kinetic-kinematic files in examples/ (force into the tensioner, velocity out of it,
//! docs/model.md §4) are the source; the variant swaps the exchange direction (docs/model.md §1):
//!
//! - tensioner coupling.mode = 1: input rod.velocity, output rod.force_out;
//! - riser     coupling.mode = 1: input winch.force,  output winch.velocity;
//! - riser.winch.velocity → tensioner.rod.velocity, tensioner.rod.force_out → riser.winch.force.
//!
//! platform.accel_z and disconnected → arv.trigger stay; rod.accel, payout and payout_rate are not
//! used in this direction. The power bond is redefined on the new pair; the consistency check and
//! the parameter link (static tension) stay, the check comparing riser.winch.force (the exchanged
//! force) instead of riser.winch.tension, which reads 0 in coupling.mode 1. The files are written
//! by the element-tree writer (two-space indentation); the comments of the source are not kept.

use anyhow::{bail, Context, Result};
use fmi2::xml::Element;
use std::path::Path;

/// The scenarios that have a kinematic-kinetic variant.
pub const SCENARIOS: [&str; 2] = ["calm-disconnect", "waves-2m"];

const KK_ONLY: &str = "kinetic-kinematic exchange only (coupling.mode = 0)";

pub fn run() -> Result<()> {
    let root = crate::root();
    for name in SCENARIOS {
        let src = root.join("examples").join(format!("{name}.ssd"));
        let dst = root.join("examples").join("study").join(format!("{name}-kk.ssd"));
        let text = std::fs::read_to_string(&src).with_context(|| format!("reading {}", src.display()))?;
        let out = convert(&text, name).with_context(|| format!("converting {}", src.display()))?;
        std::fs::create_dir_all(dst.parent().unwrap_or(Path::new(".")))?;
        std::fs::write(&dst, out).with_context(|| format!("writing {}", dst.display()))?;
        crate::say(&format!("wrote {}", dst.display()));
    }
    Ok(())
}

fn connector(name: &str, kind: &str, unit: &str) -> Element {
    Element::new("ssd:Connector").attr("name", name).attr("kind", kind).child(Element::new("ssc:Real").attr("unit", unit))
}

fn open_input(variable: &str) -> Element {
    Element::new("cosim:OpenInput").attr("variable", variable).attr("reason", KK_ONLY)
}

fn connection(a: &str, ac: &str, b: &str, bc: &str) -> Element {
    Element::new("ssd:Connection").attr("startElement", a).attr("startConnector", ac).attr("endElement", b).attr("endConnector", bc)
}

fn set_attr(el: &mut Element, k: &str, v: &str) {
    match el.attrs.iter_mut().find(|(n, _)| n == k) {
        Some(a) => a.1 = v.to_string(),
        None => el.attrs.push((k.to_string(), v.to_string())),
    }
}

/// The kinematic-kinetic variant of the system file `text` of scenario `name`.
pub fn convert(text: &str, name: &str) -> Result<String> {
    let mut root = Element::parse(text)?;
    if root.get("name") != Some(name) {
        bail!("the system structure is named {:?}, not '{name}'", root.get("name"));
    }
    set_attr(&mut root, "name", &format!("{name}-kk"));
    let mut parameter_sets = 0;
    let mut connections = 0;
    let mut bonds = 0;
    rewrite(&mut root, &mut parameter_sets, &mut connections, &mut bonds);
    if parameter_sets != 2 || connections != 1 || bonds != 1 {
        bail!("expected two parameter sets, one Connections and one PowerBond; found {parameter_sets}, {connections} and {bonds}");
    }
    let doc = root.to_document();
    let decl_end = doc.find("?>").map(|i| i + 2).unwrap_or(0);
    Ok(format!(
        "{}\n<!-- Scenario '{name}' in the kinematic-kinetic exchange direction (coupling study, docs/coupling-study.md).\n     With the 1.5 t piston this direction is unstable at every step and scheme the study tries: `cosim run` of this\n     file is expected to fail within the first second (the tensioner refuses a non-physical state, exit 1; the study\n     gives the reason and the runs with a light piston, which finish).\n     Generated from examples/{name}.ssd by `cargo xtask kk`; do not edit by hand. -->{}",
        &doc[..decl_end],
        &doc[decl_end..]
    ))
}

/// Every change of [`convert`] below the root, element by element.
fn rewrite(el: &mut Element, parameter_sets: &mut usize, connections: &mut usize, bonds: &mut usize) {
    for (k, v) in el.attrs.iter_mut() {
        if k == "source" {
            if let Some(rest) = v.strip_prefix("../target/") {
                *v = format!("../../target/{rest}");
            } else if let Some(rest) = v.strip_prefix("plots/") {
                *v = format!("../plots/{rest}");
            }
        }
    }
    match el.local_name() {
        "Connectors" => {
            let old = std::mem::take(&mut el.children);
            for c in old {
                match c.get("name") {
                    Some("winch.payout_rate") => {
                        el.children.push(connector("winch.force", "input", "N"));
                        el.children.push(connector("winch.velocity", "output", "m/s"));
                    }
                    Some("rod.force") => {
                        el.children.push(connector("rod.velocity", "input", "m/s"));
                        el.children.push(connector("rod.force_out", "output", "N"));
                    }
                    Some("winch.payout" | "winch.tension" | "winch.accel" | "rod.accel" | "piston.velocity" | "piston.payout") => {}
                    _ => el.children.push(c),
                }
            }
            return;
        }
        "Parameters" => {
            *parameter_sets += 1;
            let mode = Element::new("ssv:Parameter").attr("name", "coupling.mode").child(Element::new("ssv:Integer").attr("value", "1"));
            el.children.insert(0, mode);
        }
        "Connections" => {
            *connections += 1;
            let keep: Vec<Element> = std::mem::take(&mut el.children)
                .into_iter()
                .filter(|c| c.attrs.iter().any(|(_, v)| v.contains("platform.accel_z") || v.contains("arv.trigger")))
                .collect();
            el.children = vec![
                connection("riser", "winch.velocity", "tensioner", "rod.velocity"),
                connection("tensioner", "rod.force_out", "riser", "winch.force"),
            ];
            el.children.extend(keep);
            return;
        }
        "PowerBond" => {
            *bonds += 1;
            el.attrs = [
                ("name", "rod"),
                ("forceOutput", "tensioner.rod.force_out"),
                ("forceInput", "riser.winch.force"),
                ("velocityOutput", "riser.winch.velocity"),
                ("velocityInput", "tensioner.rod.velocity"),
            ]
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        }
        "ConsistencyCheck" if el.get("a") == Some("riser.winch.tension") => set_attr(el, "a", "riser.winch.force"),
        _ => {}
    }
    // the inputs left open are those of the other (kinetic-kinematic) direction
    if el.children.iter().any(|c| c.local_name() == "OpenInput") {
        let old = std::mem::take(&mut el.children);
        for c in old {
            let var = if c.local_name() == "OpenInput" { c.get("variable").map(str::to_string) } else { None };
            match var.as_deref() {
                Some("riser.winch.force" | "tensioner.rod.velocity") => {}
                Some("riser.disconnect") => {
                    for v in ["riser.winch.payout_rate", "tensioner.rod.force", "riser.winch.payout", "tensioner.rod.accel"] {
                        el.children.push(open_input(v));
                    }
                    el.children.push(c);
                }
                _ => el.children.push(c),
            }
        }
    }
    for c in &mut el.children {
        rewrite(c, parameter_sets, connections, bonds);
    }
}
