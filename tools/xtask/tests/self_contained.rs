//! The repository is self-contained: no text file cites a document outside it (the team's former
//! internal brief lived beside the repository; its content is docs/model.md now).

use std::path::{Path, PathBuf};

/// Directories not walked: build output, git data, run output, Python caches and venvs.
const SKIP_DIRS: &[&str] = &["target", ".git", "out", "__pycache__", "venv", ".venv", "node_modules"];

/// File name endings of the text files that are checked.
const EXTENSIONS: &[&str] = &["md", "rs", "ssd", "ssv", "py", "xml", "toml", "html", "txt", "c", "h", "sh"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).expect("tools/xtask is two levels below the root").to_path_buf()
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display())).filter_map(|e| e.ok()).collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let path = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        let Ok(ft) = e.file_type() else { continue };
        if ft.is_dir() {
            if !SKIP_DIRS.contains(&name.as_str()) {
                walk(&path, files);
            }
        } else if ft.is_file() {
            let checked = match path.extension().and_then(|x| x.to_str()) {
                Some(ext) => EXTENSIONS.contains(&ext),
                None => path.parent().and_then(|p| p.file_name()).is_some_and(|p| p == ".ci"),
            };
            if checked {
                files.push(path);
            }
        }
    }
}

/// Whole-word occurrence of `word` (ASCII identifier boundaries on both sides).
fn has_word(line: &str, word: &str) -> bool {
    let b = line.as_bytes();
    let is_ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    line.match_indices(word).any(|(i, _)| {
        let before = i == 0 || !is_ident(b[i - 1]);
        let j = i + word.len();
        let after = j >= b.len() || !is_ident(b[j]);
        before && after
    })
}

#[test]
fn repository_cites_no_file_outside_it() {
    let root = root();
    // Built from pieces so that this file does not match itself (it is also skipped below).
    let spec = ["SPEC", ".md"].concat();
    let design = ["DESIGN", ".md"].concat();
    let shared = ["..", "/shared"].concat();
    let own = Path::new(file!()).file_name().unwrap().to_owned();
    let mut files = Vec::new();
    walk(&root, &mut files);
    assert!(files.len() > 20, "found only {} files under {}", files.len(), root.display());
    let mut hits = Vec::new();
    for f in &files {
        if f.file_name() == Some(own.as_os_str()) && f.parent().is_some_and(|p| p.ends_with("tools/xtask/tests")) {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(f) else { continue };
        for (n, line) in text.lines().enumerate() {
            let cites = line.contains(&spec)
                || line.contains(&design)
                || line.contains(&shared)
                || has_word(line, "SPEC")
                || has_word(line, "DESIGN");
            if cites {
                let rel = f.strip_prefix(&root).unwrap_or(f);
                hits.push(format!("{}:{}: {}", rel.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        hits.is_empty(),
        "these lines cite a document outside the repository (cite docs/model.md §N instead):\n  {}",
        hits.join("\n  ")
    );
}
