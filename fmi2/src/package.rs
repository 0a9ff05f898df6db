//! The .fmu archive layout (FMI 2.0 section 2.3), in one place: producers (xtask) and tests (the
//! master's fixtures) both write archives through [`write_fmu`].

use std::io::Write;
use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum PackageError {
    #[error("cannot read {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("cannot write {path}: {source}")]
    Write { path: String, source: std::io::Error },
    #[error("zip error writing {path}: {source}")]
    Zip { path: String, source: zip::result::ZipError },
}

/// The platform folder name under `binaries/` for the machine this was compiled for.
pub fn platform_folder() -> &'static str {
    if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
        "linux64"
    } else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
        "win64"
    } else if cfg!(target_os = "macos") {
        "darwin64"
    } else {
        "unknown"
    }
}

/// The shared-library extension for this platform.
pub fn library_extension() -> &'static str {
    if cfg!(target_os = "windows") {
        "dll"
    } else if cfg!(target_os = "macos") {
        "dylib"
    } else {
        "so"
    }
}

/// Write `out` as an FMU archive: `modelDescription.xml` at the root, the shared library as
/// `binaries/<platform>/<model_identifier>.<ext>`, `documentation/index.html`, and any extra
/// `(archive path, bytes)` files (e.g. sources or resources).
pub fn write_fmu(
    out: &Path,
    model_description_xml: &str,
    shared_library: &Path,
    model_identifier: &str,
    documentation_html: &str,
    extra: &[(String, Vec<u8>)],
) -> Result<(), PackageError> {
    let lib = std::fs::read(shared_library).map_err(|e| PackageError::Read { path: shared_library.display().to_string(), source: e })?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| PackageError::Write { path: dir.display().to_string(), source: e })?;
    }
    let p = out.display().to_string();
    // Written next to `out` and renamed over it when complete, so that a reader (a test, a
    // master, a second `cargo xtask fmu`) never opens a half-written archive.
    let tmp = temporary_sibling(out);
    let written = write_zip(&tmp, &p, model_description_xml, &lib, model_identifier, documentation_html, extra)
        .and_then(|()| std::fs::rename(&tmp, out).map_err(|e| PackageError::Write { path: p.clone(), source: e }));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// A file name in the folder of `out` that no other writer uses (process id and a counter).
pub fn temporary_sibling(out: &Path) -> std::path::PathBuf {
    static N: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = out.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    out.with_file_name(format!(".{name}.{}-{n}.tmp", std::process::id()))
}

fn write_zip(
    tmp: &Path,
    p: &str,
    model_description_xml: &str,
    lib: &[u8],
    model_identifier: &str,
    documentation_html: &str,
    extra: &[(String, Vec<u8>)],
) -> Result<(), PackageError> {
    let p = p.to_string();
    let file = std::fs::File::create(tmp).map_err(|e| PackageError::Write { path: p.clone(), source: e })?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
    let lib_path = format!("binaries/{}/{}.{}", platform_folder(), model_identifier, library_extension());
    let mut files: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), model_description_xml.as_bytes()),
        (lib_path, lib),
        ("documentation/index.html".into(), documentation_html.as_bytes()),
    ];
    for (n, b) in extra {
        files.push((n.clone(), b));
    }
    for (name, bytes) in files {
        zip.start_file(name, opts).map_err(|e| PackageError::Zip { path: p.clone(), source: e })?;
        zip.write_all(bytes).map_err(|e| PackageError::Write { path: p.clone(), source: e })?;
    }
    zip.finish().map_err(|e| PackageError::Zip { path: p, source: e })?;
    Ok(())
}

/// Whether the crate in `manifest_dir` is one of the FMUs the project ships: a workspace crate
/// outside `tests/` (test FMUs such as tests/fmu-oscillator are built by the tests only). The
/// same rule picks the FMUs `cargo xtask fmu` packages (with a `cdylib` library) and the ones
/// whose modelDescription.xml is committed.
pub fn is_published_fmu_crate(manifest_dir: &std::path::Path) -> bool {
    manifest_dir.parent().and_then(|p| p.file_name()) != Some(std::ffi::OsStr::new("tests"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `cargo xtask fmu` run by one engineer while another's test reads target/fmu: the archive
    /// was rewritten in place, so a reader could open it half written ("Could not find EOCD").
    /// Now every open sees a complete archive, and no temporary file is left behind.
    #[test]
    fn fmu_rewritten_while_read_is_never_half_written() {
        let dir = tempfile::tempdir().unwrap();
        let lib = dir.path().join("lib.so");
        // 4 MB of poorly compressible bytes, so that one write takes a while
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let bytes: Vec<u8> = (0..4 << 20)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            })
            .collect();
        std::fs::write(&lib, bytes).unwrap();
        let out = dir.path().join("m.fmu");
        write_fmu(&out, "<fmiModelDescription/>", &lib, "m", "", &[]).unwrap();
        let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let writer = {
            let (out, lib, done) = (out.clone(), lib.clone(), done.clone());
            std::thread::spawn(move || {
                for _ in 0..15 {
                    write_fmu(&out, "<fmiModelDescription/>", &lib, "m", "", &[]).unwrap();
                }
                done.store(true, std::sync::atomic::Ordering::Release);
            })
        };
        let mut opened = 0;
        while !done.load(std::sync::atomic::Ordering::Acquire) {
            let f = std::fs::File::open(&out).unwrap();
            let z = zip::ZipArchive::new(f);
            assert!(z.is_ok(), "a reader saw a half-written archive: {:?}", z.err());
            assert_eq!(z.unwrap().len(), 3);
            opened += 1;
        }
        writer.join().unwrap();
        assert!(opened > 0);
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(left.len(), 2, "{left:?}");
    }
}

