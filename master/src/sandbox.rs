//! Confining the process that runs FMU code (Linux, where the kernel offers it).
//!
//! An FMU is native code: once loaded it can do whatever the process may do. [`confine`] takes
//! from the calling thread and everything it starts later:
//!
//! - **file writes** outside the given write directories (Landlock: every file-system access
//!   right is handled; writes are granted only beneath the write directories);
//! - **file reads** outside the given read paths and the system directories a shared library
//!   needs to load (`/usr`, `/lib*`, `/etc`, a few device nodes, the process's own `/proc`);
//! - **the network**: TCP bind and connect (Landlock ABI 4), abstract UNIX sockets and signals
//!   to processes outside the sandbox (ABI 6), and, by a seccomp filter, the creation of any
//!   socket and of io_uring instances (`socket(2)` and `io_uring_setup(2)` fail with EACCES);
//! - **privilege gain** (`no_new_privs`: no set-uid execution).
//!
//! It cannot be undone. What it does not protect against: reading the system directories
//! above; using CPU, memory and disk inside the write directories (use `--isolate`, limits and
//! quotas); attacks on the kernel itself; and, where the kernel lacks Landlock or a newer ABI,
//! whatever that ABI would have restricted ([`Confinement`] says what was enforced).

#[cfg_attr(not(target_os = "linux"), allow(unused_imports))] // Path: the Linux confinement only
use std::path::{Path, PathBuf};

/// What [`confine`] enforced.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Confinement {
    /// The kernel's Landlock ABI version (0: none).
    pub landlock_abi: i32,
    /// "full", "partial" or "none".
    pub landlock: String,
    /// The seccomp filter against sockets and io_uring is installed.
    pub seccomp_sockets: bool,
}

impl std::fmt::Display for Confinement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Landlock ABI {} ({} enforcement), socket filter {}",
            self.landlock_abi,
            self.landlock,
            if self.seccomp_sockets { "on" } else { "off" }
        )
    }
}

/// Directories any dynamically linked program needs to read to start and to load a library.
pub const SYSTEM_READ: &[&str] = &["/usr", "/lib", "/lib64", "/lib32", "/etc", "/dev/null", "/dev/zero", "/dev/urandom", "/proc/self", "/sys/devices/system/cpu"];

/// Confines the calling thread (and the threads and processes it starts afterwards): reads
/// beneath `read` and [`SYSTEM_READ`], reads and writes beneath `write`, no network.
#[cfg(target_os = "linux")]
pub fn confine(read: &[PathBuf], write: &[PathBuf]) -> Result<Confinement, String> {
    use landlock::{
        path_beneath_rules, Access, AccessFs, AccessNet, Ruleset, RulesetAttr, RulesetCreatedAttr, RulesetStatus, Scope, ABI,
    };
    let abi = ABI::V6;
    let ruleset = Ruleset::default()
        .handle_access(AccessFs::from_all(abi))
        .and_then(|r| r.handle_access(AccessNet::from_all(abi)))
        .and_then(|r| r.scope(Scope::AbstractUnixSocket | Scope::Signal))
        .and_then(|r| r.create())
        .map_err(|e| format!("cannot create the Landlock ruleset: {e}"))?;
    let reads: Vec<&Path> = SYSTEM_READ.iter().map(Path::new).chain(read.iter().map(PathBuf::as_path)).collect();
    let status = ruleset
        .add_rules(path_beneath_rules(&reads, AccessFs::from_read(abi)))
        .and_then(|r| r.add_rules(path_beneath_rules(write, AccessFs::from_all(abi))))
        .and_then(|r| r.restrict_self())
        .map_err(|e| format!("cannot enforce the Landlock ruleset: {e}"))?;
    let landlock = match status.ruleset {
        RulesetStatus::FullyEnforced => "full",
        RulesetStatus::PartiallyEnforced => "partial",
        RulesetStatus::NotEnforced => "none",
    };
    let seccomp_sockets = seccomp::deny_sockets().is_ok();
    Ok(Confinement { landlock_abi: landlock_abi(), landlock: landlock.into(), seccomp_sockets })
}

/// Not available on this platform: an error, so that `--sandbox` never silently does nothing.
#[cfg(not(target_os = "linux"))]
pub fn confine(_read: &[PathBuf], _write: &[PathBuf]) -> Result<Confinement, String> {
    Err("the sandbox needs Linux (Landlock and seccomp)".into())
}

/// The kernel's Landlock ABI version, 0 when it has none.
#[cfg(target_os = "linux")]
pub fn landlock_abi() -> i32 {
    const LANDLOCK_CREATE_RULESET_VERSION: libc::c_uint = 1;
    // SAFETY: landlock_create_ruleset(NULL, 0, VERSION) only returns the ABI version (or -1);
    // it takes no pointer it would dereference.
    let v = unsafe { libc::syscall(libc::SYS_landlock_create_ruleset, std::ptr::null::<u8>(), 0usize, LANDLOCK_CREATE_RULESET_VERSION) };
    v.max(0) as i32
}

#[cfg(target_os = "linux")]
mod seccomp {
    //! A classic-BPF seccomp filter: `socket(2)` and `io_uring_setup(2)` fail with EACCES, every
    //! other system call is allowed. A foreign architecture or the x32 ABI is killed (the
    //! numbers would mean other calls there).

    #[cfg(target_arch = "x86_64")]
    const AUDIT_ARCH: u32 = 0xC000_003E;
    #[cfg(target_arch = "aarch64")]
    const AUDIT_ARCH: u32 = 0xC000_00B7;

    const BPF_LD_W_ABS: u16 = 0x20; // BPF_LD | BPF_W | BPF_ABS
    const BPF_JEQ_K: u16 = 0x15; // BPF_JMP | BPF_JEQ | BPF_K
    const BPF_JGE_K: u16 = 0x35; // BPF_JMP | BPF_JGE | BPF_K
    const BPF_RET_K: u16 = 0x06; // BPF_RET | BPF_K
    const RET_ALLOW: u32 = 0x7fff_0000;
    const RET_KILL: u32 = 0x8000_0000; // SECCOMP_RET_KILL_PROCESS
    const RET_ERRNO: u32 = 0x0005_0000;
    const OFF_NR: u32 = 0;
    const OFF_ARCH: u32 = 4;

    fn stmt(code: u16, k: u32) -> libc::sock_filter {
        libc::sock_filter { code, jt: 0, jf: 0, k }
    }
    fn jump(code: u16, k: u32, jt: u8, jf: u8) -> libc::sock_filter {
        libc::sock_filter { code, jt, jf, k }
    }

    #[cfg(any(target_arch = "x86_64", target_arch = "aarch64"))]
    pub fn deny_sockets() -> Result<(), String> {
        let eacces = RET_ERRNO | libc::EACCES as u32;
        let filter = [
            stmt(BPF_LD_W_ABS, OFF_ARCH),
            jump(BPF_JEQ_K, AUDIT_ARCH, 1, 0),
            stmt(BPF_RET_K, RET_KILL),
            stmt(BPF_LD_W_ABS, OFF_NR),
            // x32 system calls (x86_64 only; harmless elsewhere: no call has such a number)
            jump(BPF_JGE_K, 0x4000_0000, 0, 1),
            stmt(BPF_RET_K, RET_KILL),
            jump(BPF_JEQ_K, libc::SYS_socket as u32, 0, 1),
            stmt(BPF_RET_K, eacces),
            jump(BPF_JEQ_K, libc::SYS_io_uring_setup as u32, 0, 1),
            stmt(BPF_RET_K, eacces),
            stmt(BPF_RET_K, RET_ALLOW),
        ];
        let prog = libc::sock_fprog { len: filter.len() as u16, filter: filter.as_ptr() as *mut libc::sock_filter };
        // SAFETY: prctl with integer arguments only.
        if unsafe { libc::prctl(libc::PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) } != 0 {
            return Err(format!("PR_SET_NO_NEW_PRIVS: {}", std::io::Error::last_os_error()));
        }
        // SAFETY: `prog` points at `filter`, both alive for the call; the kernel copies them.
        if unsafe { libc::prctl(libc::PR_SET_SECCOMP, libc::SECCOMP_MODE_FILTER, &prog as *const libc::sock_fprog, 0, 0) } != 0 {
            return Err(format!("seccomp filter: {}", std::io::Error::last_os_error()));
        }
        Ok(())
    }

    #[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
    pub fn deny_sockets() -> Result<(), String> {
        Err("no seccomp filter for this architecture".into())
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    //! The sandbox cannot be undone, so each check confines a child process: this test binary,
    //! re-run with one ignored test selected.
    use super::*;
    use std::process::Command;

    fn run_child(name: &str, env: &[(&str, &str)]) -> (bool, String) {
        let out = Command::new(std::env::current_exe().unwrap())
            .args(["--exact", name, "--ignored", "--nocapture", "--test-threads", "1"])
            .envs(env.iter().copied())
            .output()
            .unwrap();
        (out.status.success(), format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)))
    }

    #[test]
    #[ignore = "run in a child process by confined_process_cannot_write_elsewhere_or_open_sockets"]
    fn child_confined() {
        let allowed = PathBuf::from(std::env::var("SANDBOX_ALLOWED").unwrap());
        let readable = PathBuf::from(std::env::var("SANDBOX_READABLE").unwrap());
        let forbidden = PathBuf::from(std::env::var("SANDBOX_FORBIDDEN").unwrap());
        let c = confine(std::slice::from_ref(&readable), std::slice::from_ref(&allowed)).unwrap();
        println!("CONFINED {c}");
        // writes: inside the write directory only
        std::fs::write(allowed.join("ok.txt"), b"x").expect("a write inside the write directory must work");
        let home = std::env::var("HOME").unwrap_or_else(|_| "/root".into());
        for target in [forbidden.join("escape.txt"), PathBuf::from(&home).join("cosim-sandbox-escape.txt"), PathBuf::from("/tmp/cosim-sandbox-escape.txt")] {
            let r = std::fs::write(&target, b"x");
            assert!(r.is_err(), "wrote {}", target.display());
            println!("DENIED write {}: {}", target.display(), r.unwrap_err());
        }
        // reads: the given path yes, another no
        std::fs::read(readable.join("data.txt")).expect("reading a given path must work");
        assert!(std::fs::read(forbidden.join("secret.txt")).is_err(), "read outside the given paths");
        // network: no TCP socket, no UDP socket, no connect
        let tcp = std::net::TcpStream::connect("127.0.0.1:9");
        assert!(tcp.is_err());
        println!("DENIED tcp: {}", tcp.unwrap_err());
        let udp = std::net::UdpSocket::bind("127.0.0.1:0");
        assert!(udp.is_err(), "a UDP socket was created");
        println!("DENIED udp: {}", udp.unwrap_err());
        // a thread started afterwards is confined too
        let f = forbidden.clone();
        assert!(std::thread::spawn(move || std::fs::write(f.join("thread.txt"), b"x").is_err()).join().unwrap());
        println!("CHILD-OK");
    }

    #[test]
    fn confined_process_cannot_write_elsewhere_or_open_sockets() {
        if landlock_abi() < 4 {
            eprintln!("kernel Landlock ABI {} < 4: skipped (the sandbox reports what it enforces)", landlock_abi());
            return;
        }
        let base = tempfile::tempdir().unwrap();
        let (allowed, readable, forbidden) = (base.path().join("w"), base.path().join("r"), base.path().join("f"));
        for d in [&allowed, &readable, &forbidden] {
            std::fs::create_dir(d).unwrap();
        }
        std::fs::write(readable.join("data.txt"), b"d").unwrap();
        std::fs::write(forbidden.join("secret.txt"), b"s").unwrap();
        let (ok, out) = run_child(
            "sandbox::tests::child_confined",
            &[
                ("SANDBOX_ALLOWED", allowed.to_str().unwrap()),
                ("SANDBOX_READABLE", readable.to_str().unwrap()),
                ("SANDBOX_FORBIDDEN", forbidden.to_str().unwrap()),
            ],
        );
        assert!(ok && out.contains("CHILD-OK"), "{out}");
        assert!(out.contains("full enforcement") && out.contains("socket filter on"), "{out}");
        assert!(allowed.join("ok.txt").exists());
        assert!(!forbidden.join("escape.txt").exists() && !forbidden.join("thread.txt").exists());
    }
}
