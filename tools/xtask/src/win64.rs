//! The win64 build of the FMU cdylibs (issue 15): `binaries/win64/<id>.dll` beside linux64.
//!
//! Two toolchains are recognised, tried in this order:
//!
//! 1. **rustup**: the `x86_64-pc-windows-gnu` standard library is installed for the active
//!    toolchain (`rustup target add x86_64-pc-windows-gnu`);
//! 2. **Debian**: `rustc-web` (`/usr/bin/rustc`) with `rust-web-src` (the standard library's
//!    sources under `/usr/src/rustc-<version>/library`), building std for the target itself
//!    (`-Zbuild-std`, allowed on a stable compiler by `RUSTC_BOOTSTRAP=1`).
//!
//! Both link with MinGW-w64's `x86_64-w64-mingw32-gcc` (Debian's `gcc-mingw-w64-x86-64`), and
//! the DLLs import only system DLLs. The build goes to its own target dir (`target/win64`), so
//! it neither rebuilds nor invalidates the linux64 build. Without a toolchain the FMUs are
//! built for linux64 only: one line says so and nothing fails. `XTASK_WIN64=0` skips the
//! win64 build even when a toolchain is there.

use super::{fmus, say};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

pub const TRIPLE: &str = "x86_64-pc-windows-gnu";
const LINKER: &str = "x86_64-w64-mingw32-gcc";
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";

/// How the win64 DLLs are built.
pub enum Toolchain {
    Rustup,
    Debian { rustc: PathBuf, library: PathBuf },
}

impl Toolchain {
    pub fn describe(&self) -> String {
        match self {
            Toolchain::Rustup => format!("rustup's {TRIPLE} target, linked by {LINKER}"),
            Toolchain::Debian { rustc, library } => format!(
                "Debian's rustc-web ({}) with std built from rust-web-src ({}), linked by {LINKER}",
                version(rustc).unwrap_or_else(|| rustc.display().to_string()),
                library.display()
            ),
        }
    }
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
}

fn version(rustc: &Path) -> Option<String> {
    let out = Command::new(rustc).arg("-V").output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The sysroot of the rustc that cargo uses by default (rustup's proxy honours the toolchain).
fn default_sysroot() -> Option<PathBuf> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc).args(["--print", "sysroot"]).output().ok()?;
    out.status.success().then(|| PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
}

/// The std sources of a Debian rustc: `rust-web-src` installs them where cargo's `-Zbuild-std`
/// looks, `<sysroot>/lib/rustlib/src/rust/library` (a link to `/usr/src/rustc-<version>`).
fn debian_library(rustc: &Path) -> Option<PathBuf> {
    let out = Command::new(rustc).args(["--print", "sysroot"]).output().ok()?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let lib = sysroot.join("lib/rustlib/src/rust/library");
    (out.status.success() && lib.join("std").join("Cargo.toml").is_file()).then_some(lib)
}

/// The toolchain to use, or why there is none (one line).
pub fn detect() -> std::result::Result<Toolchain, String> {
    if !on_path(LINKER) {
        return Err(format!("no {LINKER} on PATH (Debian: apt-get install gcc-mingw-w64-x86-64)"));
    }
    if let Some(sysroot) = default_sysroot() {
        if sysroot.join("lib").join("rustlib").join(TRIPLE).join("lib").is_dir() {
            return Ok(Toolchain::Rustup);
        }
    }
    let rustc = PathBuf::from(DEBIAN_RUSTC);
    if rustc.is_file() {
        if let Some(library) = debian_library(&rustc) {
            return Ok(Toolchain::Debian { rustc, library });
        }
        return Err(format!("{DEBIAN_RUSTC} has no standard-library sources (apt-get install rust-web-src) and rustup has no {TRIPLE} target"));
    }
    Err(format!("neither rustup's {TRIPLE} target nor Debian's rustc-web + rust-web-src is installed"))
}

/// `cargo build --release --target x86_64-pc-windows-gnu --target-dir <target>/win64` with the
/// toolchain's settings; the caller adds what to build.
fn cargo_build(toolchain: &Toolchain, dir: &Path) -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(super::root());
    c.args(["build", "--release", "--target", TRIPLE, "--target-dir"]).arg(dir);
    let linker_var = format!("CARGO_TARGET_{}_LINKER", TRIPLE.to_uppercase().replace('-', "_"));
    if std::env::var_os(&linker_var).is_none() {
        c.env(&linker_var, LINKER);
    }
    if let Toolchain::Debian { rustc, .. } = toolchain {
        c.env("RUSTC", rustc).env("RUSTC_BOOTSTRAP", "1").args(["-Zbuild-std=std,panic_unwind"]);
    }
    c
}

/// The master for Windows, `<target>/win64/x86_64-pc-windows-gnu/release/cosim.exe`.
pub fn cosim_exe(target: &Path) -> PathBuf {
    target.join("win64").join(TRIPLE).join("release").join("cosim.exe")
}

/// Build `cosim.exe` (issue 15, item 2) into `<target>/win64`.
pub fn build_cosim(toolchain: &Toolchain, target: &Path) -> Result<PathBuf> {
    let mut c = cargo_build(toolchain, &target.join("win64"));
    c.args(["-p", "cosim", "--bin", "cosim"]);
    say(&format!("building cosim.exe with {}", toolchain.describe()));
    let st = c.status().with_context(|| format!("cannot start {:?}", c))?;
    if !st.success() {
        bail!("the win64 build of cosim failed ({st})");
    }
    let exe = cosim_exe(target);
    let bytes = std::fs::read(&exe).with_context(|| format!("reading {}", exe.display()))?;
    let foreign: Vec<String> = imported_dlls(&bytes)?.into_iter().filter(|d| !is_system_dll(d)).collect();
    if !foreign.is_empty() {
        bail!("{} imports non-system DLLs ({})", exe.display(), foreign.join(", "));
    }
    Ok(exe)
}

/// Build the FMU cdylibs for win64 into `<target>/win64`; returns the DLL of each model identifier.
pub fn build(toolchain: &Toolchain, target: &Path) -> Result<Vec<(String, PathBuf)>> {
    let dir = target.join("win64");
    let mut c = cargo_build(toolchain, &dir);
    c.arg("--lib");
    for f in fmus::all() {
        c.args(["-p", &f.package]);
    }
    say(&format!("building the win64 DLLs with {}", toolchain.describe()));
    let st = c.status().with_context(|| format!("cannot start {:?}", c))?;
    if !st.success() {
        bail!("the win64 build failed ({st})");
    }
    let release = dir.join(TRIPLE).join("release");
    fmus::all()
        .into_iter()
        .map(|f| {
            let dll = release.join(format!("{}.dll", f.id));
            if dll.is_file() {
                Ok((f.id, dll))
            } else {
                bail!("the win64 build wrote no {}", dll.display())
            }
        })
        .collect()
}

/// The DLLs a PE image imports (from its import directory), lower-case.
pub fn imported_dlls(pe: &[u8]) -> Result<Vec<String>> {
    let u16_at = |o: usize| pe.get(o..o + 2).map(|b| u16::from_le_bytes([b[0], b[1]]) as usize);
    let u32_at = |o: usize| pe.get(o..o + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    let bad = || anyhow::anyhow!("not a PE32+ image");
    let pe_off = u32_at(0x3c).ok_or_else(bad)?;
    if pe.get(pe_off..pe_off + 4) != Some(b"PE\0\0") {
        bail!(bad());
    }
    let coff = pe_off + 4;
    let sections = u16_at(coff + 2).ok_or_else(bad)?;
    let opt = coff + 20;
    let opt_size = u16_at(coff + 16).ok_or_else(bad)?;
    if u16_at(opt) != Some(0x20b) {
        bail!(bad());
    }
    let import_rva = u32_at(opt + 112 + 8).ok_or_else(bad)?; // data directory 1: the import table
    let section_table = opt + opt_size;
    let to_offset = |rva: usize| -> Option<usize> {
        (0..sections).find_map(|i| {
            let s = section_table + 40 * i;
            let (vsize, va, raw_size, raw) = (u32_at(s + 8)?, u32_at(s + 12)?, u32_at(s + 16)?, u32_at(s + 20)?);
            (rva >= va && rva < va + vsize.max(raw_size)).then(|| rva - va + raw)
        })
    };
    let mut names = Vec::new();
    let mut d = to_offset(import_rva).ok_or_else(bad)?;
    loop {
        let name_rva = u32_at(d + 12).ok_or_else(bad)?;
        if name_rva == 0 {
            break;
        }
        let o = to_offset(name_rva).ok_or_else(bad)?;
        let end = pe[o..].iter().position(|&b| b == 0).ok_or_else(bad)?;
        names.push(String::from_utf8_lossy(&pe[o..o + end]).to_lowercase());
        d += 20;
    }
    Ok(names)
}

/// System DLLs of every Windows 10+ installation; a DLL importing anything else (libgcc,
/// winpthread, a Rust dylib) would need that shipped beside it in the FMU.
pub fn is_system_dll(name: &str) -> bool {
    const SYSTEM: &[&str] =
        &["kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll", "advapi32.dll", "bcrypt.dll", "user32.dll"];
    SYSTEM.contains(&name) || name.starts_with("api-ms-win-")
}

/// A fingerprint of the sources both builds compile (the FMU crates, fmi2, the lock file): taken
/// before the linux64 build and after the win64 build, equal when both binaries come from the
/// same source (in a shared working tree an edit may land between the two builds).
pub fn source_fingerprint(root: &Path) -> Result<u64> {
    use std::hash::{Hash, Hasher};
    fn walk(dir: &Path, files: &mut Vec<PathBuf>) -> std::io::Result<()> {
        for e in std::fs::read_dir(dir)? {
            let p = e?.path();
            if p.is_dir() {
                walk(&p, files)?;
            } else {
                files.push(p);
            }
        }
        Ok(())
    }
    let mut files = vec![root.join("Cargo.lock"), root.join("Cargo.toml")];
    for f in fmus::all() {
        let krate = f.dir;
        files.push(krate.join("Cargo.toml"));
        walk(&krate.join("src"), &mut files).with_context(|| format!("listing {}", krate.display()))?;
    }
    files.push(root.join("fmi2").join("Cargo.toml"));
    walk(&root.join("fmi2").join("src"), &mut files).context("listing fmi2/src")?;
    files.sort();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for f in files {
        f.hash(&mut h);
        std::fs::read(&f).with_context(|| format!("reading {}", f.display()))?.hash(&mut h);
    }
    Ok(h.finish())
}
