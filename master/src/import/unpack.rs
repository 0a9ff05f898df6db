//! Safe unpacking of zip archives (.fmu, .ssp).

use super::ImportError;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// Limits that make an archive "absurd". One `Limits` is a budget: [`unpack`] takes what it
/// writes out of it, so a run that passes the same `Limits` to every archive it unpacks (the
/// .ssp and each FMU) is bounded as a whole, not per archive.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub max_entries: usize,
    pub max_total_bytes: u64,
}

/// The largest text file (system file, parameter values, model description) read whole.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// Reads a text file of at most `max_bytes`, and only if it is a regular file: a FIFO, a device
/// (`/dev/zero`) or a directory is refused instead of hanging or filling memory.
pub fn read_text_file(path: &Path, max_bytes: u64) -> std::io::Result<String> {
    let f = open_regular(path)?;
    let md = f.metadata()?;
    if md.len() > max_bytes {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, format!("{} bytes, larger than the limit of {max_bytes}", md.len())));
    }
    let mut buf = Vec::with_capacity(md.len() as usize);
    f.take(max_bytes + 1).read_to_end(&mut buf)?;
    if buf.len() as u64 > max_bytes {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, format!("larger than the limit of {max_bytes} bytes")));
    }
    String::from_utf8(buf).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, format!("not UTF-8 ({e})")))
}

/// Opens a file for reading only if it is a regular file. The open itself does not block: a
/// FIFO with no writer would otherwise hang the open (O_NONBLOCK; reads of a regular file are
/// not affected by it).
pub fn open_regular(path: &Path) -> std::io::Result<std::fs::File> {
    let mut opts = std::fs::OpenOptions::new();
    opts.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.custom_flags(0o4000);
    }
    let f = opts.open(path)?;
    if !f.metadata()?.is_file() {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file (a device, FIFO or directory is not read)"));
    }
    Ok(f)
}

/// Opens an archive for reading, refusing anything but a regular file.
fn open_archive(archive: &Path) -> Result<std::fs::File, ImportError> {
    open_regular(archive).map_err(|e| ImportError::Io { path: archive.to_path_buf(), message: format!("cannot open the archive: {e}") })
}

/// The names of the entries of an archive, from its central directory (nothing is unpacked).
pub fn entry_names(archive: &Path) -> Result<Vec<String>, ImportError> {
    let zip = zip::ZipArchive::new(open_archive(archive)?)
        .map_err(|e| ImportError::CorruptArchive { path: archive.to_path_buf(), message: e.to_string() })?;
    Ok(zip.file_names().map(str::to_string).collect())
}

impl Default for Limits {
    fn default() -> Self {
        // Real FMUs have tens to a few thousand files and rarely exceed a few hundred MB.
        Limits { max_entries: 20_000, max_total_bytes: 2 << 30 }
    }
}

/// Unpacks `archive` into `dest`, rejecting entries with absolute paths or `..` components,
/// symbolic links, and archives with more entries or more unpacked bytes than `limits` allow
/// (the byte limit is enforced on the bytes actually written, not on the sizes the archive
/// declares).
pub fn unpack(archive: &Path, dest: &Path, limits: &mut Limits) -> Result<(), ImportError> {
    let file = open_archive(archive)?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| ImportError::CorruptArchive {
        path: archive.to_path_buf(),
        message: e.to_string(),
    })?;
    if zip.len() > limits.max_entries {
        return Err(ImportError::AbsurdArchive {
            path: archive.to_path_buf(),
            message: format!("{} entries (limit {} for the whole run)", zip.len(), limits.max_entries),
        });
    }
    limits.max_entries -= zip.len();
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| ImportError::CorruptArchive {
            path: archive.to_path_buf(),
            message: e.to_string(),
        })?;
        let name = entry.name().to_string();
        let rel = safe_relative_path(&name).ok_or_else(|| ImportError::UnsafeEntry {
            path: archive.to_path_buf(),
            entry: name.clone(),
            message: "the entry's path is absolute or leaves the unpack directory".into(),
        })?;
        if entry.is_symlink() {
            return Err(ImportError::UnsafeEntry {
                path: archive.to_path_buf(),
                entry: name,
                message: "symbolic links are not allowed in an archive".into(),
            });
        }
        let out = dest.join(&rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(|e| ImportError::Io { path: out.clone(), message: e.to_string() })?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| ImportError::Io { path: parent.to_path_buf(), message: e.to_string() })?;
        }
        let mut f = std::fs::File::create(&out).map_err(|e| ImportError::Io { path: out.clone(), message: e.to_string() })?;
        let remaining = limits.max_total_bytes.saturating_sub(total);
        let mut limited = (&mut entry).take(remaining + 1);
        let n = std::io::copy(&mut limited, &mut f).map_err(|e| ImportError::CorruptArchive {
            path: archive.to_path_buf(),
            message: format!("entry '{name}': {e}"),
        })?;
        total += n;
        if total > limits.max_total_bytes {
            return Err(ImportError::AbsurdArchive {
                path: archive.to_path_buf(),
                message: format!("it unpacks to more than the {} bytes left of the run's unpack budget", limits.max_total_bytes),
            });
        }
    }
    limits.max_total_bytes -= total;
    Ok(())
}

/// The entry name as a relative path inside the target, or None when it is absolute, has a
/// drive/root prefix, or contains `..`.
fn safe_relative_path(name: &str) -> Option<PathBuf> {
    if name.starts_with('/') || name.starts_with('\\') || name.contains('\0') {
        return None;
    }
    let p = Path::new(name);
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::Normal(s) => out.push(s),
            Component::CurDir => {}
            Component::ParentDir | Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    if out.as_os_str().is_empty() {
        return None;
    }
    Some(out)
}

/// Reads one file of an archive without unpacking the rest (size-limited).
pub fn read_entry(archive: &Path, entry_name: &str, max_bytes: u64) -> Result<Option<Vec<u8>>, ImportError> {
    let file = open_archive(archive)?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| ImportError::CorruptArchive { path: archive.to_path_buf(), message: e.to_string() })?;
    let mut entry = match zip.by_name(entry_name) {
        Ok(e) => e,
        Err(zip::result::ZipError::FileNotFound) => return Ok(None),
        Err(e) => return Err(ImportError::CorruptArchive { path: archive.to_path_buf(), message: e.to_string() }),
    };
    let mut buf = Vec::new();
    (&mut entry)
        .take(max_bytes + 1)
        .read_to_end(&mut buf)
        .map_err(|e| ImportError::CorruptArchive { path: archive.to_path_buf(), message: e.to_string() })?;
    // more than the limit is an error, not a silently truncated file
    if buf.len() as u64 > max_bytes {
        return Err(ImportError::AbsurdArchive { path: archive.to_path_buf(), message: format!("'{entry_name}' is larger than {max_bytes} bytes") });
    }
    Ok(Some(buf))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_are_checked() {
        assert_eq!(safe_relative_path("a/b.txt"), Some(PathBuf::from("a/b.txt")));
        assert_eq!(safe_relative_path("./a"), Some(PathBuf::from("a")));
        assert_eq!(safe_relative_path("../x"), None);
        assert_eq!(safe_relative_path("a/../../x"), None);
        assert_eq!(safe_relative_path("/etc/passwd"), None);
        assert_eq!(safe_relative_path(""), None);
    }
}
