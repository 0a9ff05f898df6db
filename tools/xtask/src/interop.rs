//! `cargo xtask interop`: the shipped FMUs and scenario archives in the other co-simulation tools
//! that are installed, compared with `cosim run --scheme jacobi` (docs/interop.md). And the one
//! change `cargo xtask ssp` makes for them when it packs an archive: an identifier model name.
//!
//! The peers are libcosim (libcosimpy) and ecos (ecospy) and FMPy from the venv under target/, and
//! OMSimulator from a local build: its Python package folder (the one holding `OMSimulator/`) in
//! `OMSIMULATOR_PYTHON_PATH`, else `$OMSIMULATOR_HOME/lib/x86_64-linux-gnu` (docs/interop.md, "Building
//! OMSimulator"). It uses the FMUs in target/fmu as built (`cargo xtask fmu`) and packs target/ssp
//! again from examples/. tools/interop/interop.py does the runs (with the functions the pytests use,
//! tests/python/peers.py), prints the table and names each peer it skipped and why. Not part of
//! `cargo xtask test`: CI has no OMSimulator (the pytests skip it there).

use anyhow::{bail, Context, Result};
use std::process::Command;

/// An SSP/FMI identifier (`[A-Za-z][A-Za-z0-9_]*`, what OMSimulator accepts as a model name) made
/// from `name`: every other character becomes `_` (`waves-3.5m` → `waves_3_5m`), and a name that
/// does not start with a letter gets an `s_` in front.
pub fn identifier(name: &str) -> String {
    let mut s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert_str(0, "s_");
    }
    s
}

/// The SSD text with the model name (the `name` of `<ssd:SystemStructureDescription>`) made an
/// identifier, for the archives: OMSimulator refuses any other model name ("is not a valid ident").
/// The `.ssd` files in examples/ keep the scenario's name, after which `cosim run` names its default
/// output folder (out/waves-2m); the archive's model is `waves_2m`, its file `waves-2m.ssp`.
pub fn identifier_model_name(ssd: &str) -> Result<String> {
    let open = ssd.find("<ssd:SystemStructureDescription").context("no <ssd:SystemStructureDescription> element")?;
    let end = open + ssd[open..].find('>').context("the <ssd:SystemStructureDescription> tag is not closed")?;
    let tag = &ssd[open..end];
    let at = tag.find(" name=\"").map(|i| open + i + " name=\"".len());
    let Some(at) = at else { bail!("<ssd:SystemStructureDescription> has no name attribute") };
    let len = ssd[at..end].find('"').context("the name attribute is not closed")?;
    let name = &ssd[at..at + len];
    Ok(format!("{}{}{}", &ssd[..at], identifier(name), &ssd[at + len..]))
}

pub fn run() -> Result<()> {
    let extra: Vec<String> = std::env::args().skip(2).collect();
    let root = crate::root();
    let target = std::env::var("CARGO_TARGET_DIR").map(std::path::PathBuf::from).unwrap_or_else(|_| root.join("target"));
    // the FMUs as built (like the pytests); the archives packed again from examples/ so that they hold
    // the system files as they are now
    for f in crate::fmus::all() {
        let fmu = target.join("fmu").join(format!("{}.fmu", f.id));
        if !fmu.exists() {
            bail!("{} does not exist: run `cargo xtask fmu` first", fmu.display());
        }
    }
    crate::ssp_archives(&root, &target)?;
    crate::run(crate::cargo().args(["build", "--release", "-p", "cosim"]))?;
    let py = crate::venv()?;
    crate::say("comparing the peers with cosim (tools/interop/interop.py); all six scenarios take some minutes per peer");
    crate::run(
        Command::new(&py)
            .arg(root.join("tools").join("interop").join("interop.py"))
            .arg("--cosim")
            .arg(target.join("release").join("cosim"))
            .arg("--ssp-dir")
            .arg(target.join("ssp"))
            .arg("--fmu-dir")
            .arg(target.join("fmu"))
            .args(&extra)
            .current_dir(&root),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers() {
        assert_eq!(identifier("waves-2m"), "waves_2m");
        assert_eq!(identifier("waves-3.5m"), "waves_3_5m");
        assert_eq!(identifier("calm_disconnect"), "calm_disconnect");
        assert_eq!(identifier("2m"), "s_2m");
        assert_eq!(identifier(""), "s_");
    }

    #[test]
    fn only_the_model_name_changes() {
        let ssd = "<?xml version=\"1.0\"?>\n<!-- name=\"x-y\" -->\n<ssd:SystemStructureDescription version=\"1.0\" name=\"waves-3.5m\"\n    xmlns:ssd=\"u\">\n  <ssd:System name=\"riser_tensioner\"/>\n</ssd:SystemStructureDescription>\n";
        let out = identifier_model_name(ssd).unwrap();
        assert_eq!(out, ssd.replace("name=\"waves-3.5m\"", "name=\"waves_3_5m\""));
        assert!(identifier_model_name("<ssd:SystemStructureDescription version=\"1.0\">").is_err());
    }
}
