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
    let file = std::fs::File::create(out).map_err(|e| PackageError::Write { path: p.clone(), source: e })?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
    let lib_path = format!("binaries/{}/{}.{}", platform_folder(), model_identifier, library_extension());
    let mut files: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), model_description_xml.as_bytes()),
        (lib_path, &lib),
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
