//! The `fmi`-crate check (issue 8, deliverable 6): tests/rust-fmi, its own Cargo workspace outside
//! the main build, is built into `<target>/rust-fmi/debug/` for tests/python/test_rust_fmi.py (the dev
//! profile: the numbers come from the FMU binaries, and it builds in 40 % less CPU time than release).
//!
//! The `fmi` crate generates its FMI bindings with bindgen, which loads libclang at build time.
//! Without libclang this says so in one line and the pytest skips, unless
//! RISER_COSIM_REQUIRE_RUST_FMI=1 (set by .ci/run, which installs Debian's libclang-dev): then it
//! is an error.

use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub const REQUIRE: &str = "RISER_COSIM_REQUIRE_RUST_FMI";

/// A libclang shared library where clang-sys (bindgen's loader) looks: only LIBCLANG_PATH (a file or
/// a folder) when it is set, else the usual library folders (Debian: /usr/lib/llvm-<n>/lib and
/// /usr/lib/<triple>).
fn libclang() -> Option<PathBuf> {
    let is_libclang = |p: &Path| {
        let n = p.file_name().unwrap_or_default().to_string_lossy().into_owned();
        // libclang.so, libclang.so.1, libclang-14.so.1; not libclang-cpp.so.14 or the static libclangAST.a
        (n.starts_with("libclang.so") || (n.starts_with("libclang-") && !n.starts_with("libclang-cpp"))) && n.contains(".so")
    };
    let in_dir = |d: &Path| std::fs::read_dir(d).ok()?.flatten().map(|e| e.path()).find(|p| is_libclang(p));
    if let Some(p) = std::env::var_os("LIBCLANG_PATH").map(PathBuf::from) {
        return if p.is_file() { is_libclang(&p).then_some(p) } else { in_dir(&p) };
    }
    let mut dirs: Vec<PathBuf> = std::fs::read_dir("/usr/lib")
        .map(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("llvm-")))
                .map(|p| p.join("lib"))
                .collect()
        })
        .unwrap_or_default();
    dirs.sort();
    dirs.extend(["/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib64", "/usr/lib", "/usr/local/lib"].map(PathBuf::from));
    dirs.iter().find_map(|d| in_dir(d))
}

/// Builds tests/rust-fmi (the check and the docs' example); the check's binary, or None (said why) where libclang is missing and not required.
pub fn build(root: &Path, target: &Path) -> Result<Option<PathBuf>> {
    let required = std::env::var(REQUIRE).is_ok_and(|v| v == "1");
    let Some(lib) = libclang() else {
        let why = "no libclang found (the fmi crate's bindgen needs it; Debian: apt-get install libclang-dev)";
        if required {
            bail!("{why}, but {REQUIRE}=1");
        }
        crate::say(&format!("{why}: tests/python/test_rust_fmi.py (the fmi-crate importer) will skip"));
        return Ok(None);
    };
    let dir = target.join("rust-fmi");
    let clock = Instant::now();
    crate::run(
        crate::cargo()
            .args(["build", "--locked", "--bins", "--examples", "--manifest-path"])
            .arg(root.join("tests").join("rust-fmi").join("Cargo.toml"))
            .arg("--target-dir")
            .arg(&dir),
    )?;
    crate::say(&format!("built tests/rust-fmi in {:.0} s (libclang: {})", clock.elapsed().as_secs_f64(), lib.display()));
    Ok(Some(dir.join("debug").join("rust-fmi-check")))
}
