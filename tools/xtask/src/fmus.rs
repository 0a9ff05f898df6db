//! The FMUs this repository produces, found rather than listed: every workspace member outside
//! `tests/` whose library is a `cdylib` (`fmi2::package::is_published_fmu_crate`). Their
//! descriptions come from the built libraries themselves (the `riser_cosim_model_description_xml`
//! symbol that `fmi2::export_fmu!` emits): xtask cannot link the FMU crates (each exports the
//! same fmi2* symbols), so nothing per FMU lives here.

use anyhow::{bail, Context, Result};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::path::Path;

pub struct Fmu {
    /// The model identifier: the crate's library name.
    pub id: String,
    pub package: String,
    /// The crate's directory.
    pub dir: std::path::PathBuf,
}

/// The FMUs of the workspace, by `cargo metadata`, sorted by model identifier.
pub fn all() -> Vec<Fmu> {
    find().unwrap_or_else(|e| panic!("cannot list the FMU crates of the workspace: {e:#}"))
}

fn find() -> Result<Vec<Fmu>> {
    let out = crate::cargo().args(["metadata", "--no-deps", "--format-version", "1", "--offline"]).output().context("running cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).context("reading cargo metadata")?;
    let members: Vec<&str> = meta["workspace_members"].as_array().into_iter().flatten().filter_map(|m| m.as_str()).collect();
    let mut fmus = Vec::new();
    for p in meta["packages"].as_array().into_iter().flatten() {
        if !members.contains(&p["id"].as_str().unwrap_or_default()) {
            continue;
        }
        let manifest = Path::new(p["manifest_path"].as_str().unwrap_or_default());
        if !manifest.parent().is_some_and(fmi2::package::is_published_fmu_crate) {
            continue;
        }
        for t in p["targets"].as_array().into_iter().flatten() {
            if t["crate_types"].as_array().into_iter().flatten().any(|k| k == "cdylib") {
                let id = t["name"].as_str().unwrap_or_default().to_string();
                let dir = manifest.parent().unwrap_or(Path::new(".")).to_path_buf();
                fmus.push(Fmu { id, package: p["name"].as_str().unwrap_or_default().to_string(), dir });
            }
        }
    }
    fmus.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(fmus)
}

/// The modelDescription.xml a built FMU library hands out.
pub fn description_of(lib: &Path) -> Result<String> {
    // SAFETY: the library is one of this workspace's FMUs, just built; loading it runs no
    // initialisation code of ours besides Rust's std, and the symbol is the
    // `extern "C" fn() -> *const c_char` that `fmi2::export_fmu!` emits.
    let lib = unsafe { libloading::Library::new(lib) }.with_context(|| format!("loading {}", lib.display()))?;
    // SAFETY: as above: the symbol has exactly this signature.
    let f: libloading::Symbol<extern "C" fn() -> *const c_char> = unsafe { lib.get(b"riser_cosim_model_description_xml\0") }.context("the library exports no riser_cosim_model_description_xml")?;
    let p = f();
    if p.is_null() {
        bail!("riser_cosim_model_description_xml returned null");
    }
    // SAFETY: a NUL-terminated string that lives as long as the library, which is loaded until
    // the end of this function.
    Ok(unsafe { CStr::from_ptr(p) }.to_str()?.to_string())
}
