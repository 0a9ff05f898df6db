//! A look at a shared library before `dlopen` runs it: the dynamic loader maps the file's
//! segments, so a truncated binary makes it touch pages past the end of the file and die of
//! SIGBUS, and a binary for another machine fails with a misleading "No such file or
//! directory". Both are recognised here, from the ELF headers alone, and named.

use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

const EM_386: u16 = 3;
const EM_ARM: u16 = 40;
const EM_X86_64: u16 = 62;
const EM_AARCH64: u16 = 183;
const EM_RISCV: u16 = 243;

fn machine_name(m: u16) -> String {
    match m {
        EM_386 => "x86 (32-bit)".into(),
        EM_ARM => "ARM (32-bit)".into(),
        EM_X86_64 => "x86_64".into(),
        EM_AARCH64 => "aarch64".into(),
        EM_RISCV => "RISC-V".into(),
        _ => format!("machine {m}"),
    }
}

/// The ELF machine this process runs on.
fn host_machine() -> Option<u16> {
    match std::env::consts::ARCH {
        "x86_64" => Some(EM_X86_64),
        "aarch64" => Some(EM_AARCH64),
        "x86" => Some(EM_386),
        "arm" => Some(EM_ARM),
        "riscv64" => Some(EM_RISCV),
        _ => None,
    }
}

/// Checks that `path` is a complete ELF shared object for this machine: magic, 64-bit
/// little-endian class, type ET_DYN, the host's machine, and every program header and the
/// section header table inside the file. Returns a sentence saying what is wrong.
pub fn check(path: &Path) -> Result<(), String> {
    let mut f = std::fs::File::open(path).map_err(|e| format!("cannot open the binary: {e}"))?;
    let len = f.metadata().map_err(|e| e.to_string())?.len();
    let mut h = [0u8; 64];
    let n = read_up_to(&mut f, &mut h).map_err(|e| e.to_string())?;
    if n < 4 || &h[..4] != b"\x7fELF" {
        return Err("the binary is not an ELF shared library (wrong magic number); the FMU's linux binary is damaged or for another platform".into());
    }
    if n < 64 {
        return Err(format!("the binary is truncated ({len} bytes, shorter than an ELF header); rebuild or re-export the FMU"));
    }
    let class = h[4];
    let data = h[5];
    if data != 1 {
        return Err("the binary is big-endian; it was built for another platform".into());
    }
    let machine = u16::from_le_bytes([h[18], h[19]]);
    if class != 2 {
        return Err(format!("the binary is a 32-bit ELF ({}); this master is 64-bit and needs a {} binary in binaries/linux64", machine_name(machine), std::env::consts::ARCH));
    }
    if let Some(host) = host_machine() {
        if machine != host {
            return Err(format!(
                "the binary is built for {}, but this machine is {}; the FMU needs a binary for {} in binaries/linux64",
                machine_name(machine),
                machine_name(host),
                machine_name(host)
            ));
        }
    }
    let e_type = u16::from_le_bytes([h[16], h[17]]);
    if e_type != 3 {
        return Err(format!("the binary is an ELF file of type {e_type}, not a shared library (ET_DYN)"));
    }
    let u64_at = |o: usize| u64::from_le_bytes(h[o..o + 8].try_into().unwrap());
    let u16_at = |o: usize| u16::from_le_bytes([h[o], h[o + 1]]) as u64;
    let (phoff, shoff) = (u64_at(32), u64_at(40));
    let (phentsize, phnum, shentsize, shnum) = (u16_at(54), u16_at(56), u16_at(58), u16_at(60));
    let truncated = |what: &str, end: u64| {
        format!("the binary is truncated: {what} ends at byte {end} but the file has {len} bytes; rebuild or re-export the FMU")
    };
    let ph_end = phoff.checked_add(phentsize * phnum).ok_or("the binary's program header table is out of range")?;
    if phnum == 0 || phentsize < 56 || ph_end > len {
        return Err(truncated("the program header table", ph_end));
    }
    if shnum > 0 {
        let sh_end = shoff.checked_add(shentsize * shnum).ok_or("the binary's section header table is out of range")?;
        if sh_end > len {
            return Err(truncated("the section header table", sh_end));
        }
    }
    let mut ph = vec![0u8; (phentsize * phnum) as usize];
    f.seek(SeekFrom::Start(phoff)).map_err(|e| e.to_string())?;
    f.read_exact(&mut ph).map_err(|e| e.to_string())?;
    for i in 0..phnum as usize {
        let e = &ph[i * phentsize as usize..];
        let p_type = u32::from_le_bytes(e[0..4].try_into().unwrap());
        let p_offset = u64::from_le_bytes(e[8..16].try_into().unwrap());
        let p_filesz = u64::from_le_bytes(e[32..40].try_into().unwrap());
        // PT_NULL segments describe nothing; every other segment's file image must be present.
        if p_type == 0 {
            continue;
        }
        let end = p_offset.checked_add(p_filesz).ok_or("a segment of the binary is out of range")?;
        if end > len {
            return Err(truncated(&format!("segment {i} (type {p_type:#x})"), end));
        }
    }
    Ok(())
}

fn read_up_to(f: &mut std::fs::File, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match f.read(&mut buf[n..])? {
            0 => break,
            k => n += k,
        }
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn this_library() -> std::path::PathBuf {
        // The test executable itself is an ELF file for this machine (a PIE: type ET_DYN).
        std::env::current_exe().unwrap()
    }

    #[test]
    fn complete_binary_for_this_machine_passes() {
        check(&this_library()).unwrap();
    }

    #[test]
    fn truncated_binary_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let bytes = std::fs::read(this_library()).unwrap();
        for cut in [10usize, 63, 64 + 56, bytes.len() / 2, bytes.len() - 1] {
            let p = dir.path().join("cut.so");
            std::fs::write(&p, &bytes[..cut]).unwrap();
            let e = check(&p).unwrap_err();
            assert!(e.contains("truncated") || e.contains("ELF"), "cut at {cut}: {e}");
        }
    }

    #[test]
    fn other_machine_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let mut bytes = std::fs::read(this_library()).unwrap();
        bytes[18..20].copy_from_slice(&(if std::env::consts::ARCH == "aarch64" { EM_X86_64 } else { EM_AARCH64 }).to_le_bytes());
        let p = dir.path().join("other.so");
        std::fs::write(&p, &bytes).unwrap();
        let e = check(&p).unwrap_err();
        assert!(e.contains("built for") && e.contains("this machine is"), "{e}");
    }
}
