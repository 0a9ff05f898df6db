//! Importing FMI 2.0 Co-Simulation FMUs: unpack safely, read and check the model description,
//! load the shared library, resolve every function, and call it through a safe wrapper
//! ([`Instance`]) that turns every non-OK status into an error carrying the FMU's last log
//! message.

#![allow(non_upper_case_globals)]
pub mod cache;

pub mod conformance;
pub mod elf;
pub mod unpack;

use crate::slave::{Capabilities, Failure, Slave, SlaveError};
use fmi2::abi::*;
use fmi2::description::ModelDescription;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// What can go wrong when importing an FMU. Each message names the file and what to do.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("{}: {message}", path.display())]
    Io { path: PathBuf, message: String },
    #[error("{}: not a valid zip archive ({message}); the file is damaged or not an archive, rebuild or re-export it", path.display())]
    CorruptArchive { path: PathBuf, message: String },
    #[error("{}: unsafe archive entry '{entry}': {message}; the archive was rejected, re-export it without such entries", path.display())]
    UnsafeEntry { path: PathBuf, entry: String, message: String },
    #[error("{}: archive rejected: {message}", path.display())]
    AbsurdArchive { path: PathBuf, message: String },
    #[error("{}: no modelDescription.xml at the archive root; an FMU must contain one", path.display())]
    MissingDescription { path: PathBuf },
    #[error("{}: modelDescription.xml is invalid: {message}", path.display())]
    BadDescription { path: PathBuf, message: String },
    #[error("{}: fmiVersion is '{found}', but this master runs FMI 2.0 only; export the model as an FMI 2.0 FMU", path.display())]
    WrongVersion { path: PathBuf, found: String },
    #[error("{}: the FMU has no <CoSimulation> element (Model Exchange only); export it for Co-Simulation", path.display())]
    NoCoSimulation { path: PathBuf },
    #[error("{}: modelIdentifier '{identifier}' is not a C identifier ([A-Za-z_][A-Za-z0-9_]*), as FMI 2.0 requires; it names the binary, so the FMU was rejected before any code was loaded", path.display())]
    BadIdentifier { path: PathBuf, identifier: String },
    #[error("{}: the binary '{}' resolves outside the unpacked archive; the FMU was rejected before any code was loaded", path.display(), binary.display())]
    BinaryOutsideArchive { path: PathBuf, binary: PathBuf },
    #[error("{}: missing binary '{expected}' for this platform; the FMU must contain binaries/{platform}/<modelIdentifier>.so (modelIdentifier '{identifier}')", path.display())]
    MissingBinary { path: PathBuf, expected: String, platform: String, identifier: String },
    #[error("{}: cannot load the shared library: {message}", path.display())]
    Load { path: PathBuf, message: String },
    #[error("{}: the shared library does not export the required function '{function}'; it is not a complete FMI 2.0 Co-Simulation binary", path.display())]
    MissingFunction { path: PathBuf, function: String },
    #[error("{}: {message}", path.display())]
    Instantiate { path: PathBuf, message: String },
}

impl ImportError {
    /// The same error, naming `p` as the file.
    pub fn shown_as(mut self, p: &Path) -> ImportError {
        use ImportError::*;
        match &mut self {
            Io { path, .. } | CorruptArchive { path, .. } | UnsafeEntry { path, .. } | AbsurdArchive { path, .. } | MissingDescription { path }
            | BadDescription { path, .. } | WrongVersion { path, .. } | NoCoSimulation { path } | BadIdentifier { path, .. }
            | BinaryOutsideArchive { path, .. } | MissingBinary { path, .. } | Load { path, .. } | MissingFunction { path, .. }
            | Instantiate { path, .. } => *path = p.to_path_buf(),
        }
        self
    }
}

/// Per-instance logging context handed to the FMU as `componentEnvironment`.
#[derive(Debug)]
pub struct LogContext {
    pub instance: String,
    pub quiet: bool,
    /// The last message the FMU logged (any status).
    pub last: Mutex<Option<String>>,
    /// Set when `last` holds a message, so that clearing it before each call costs no lock.
    pub has_last: std::sync::atomic::AtomicBool,
    /// Every message, when capture is on (tests).
    pub captured: Mutex<Vec<(i32, String)>>,
    /// Calls that returned fmi2Warning, messages logged with status fmi2Warning, and the first
    /// warning's text (run.json "fmu_warnings": a warning is not an error, but it is not OK).
    pub warning_calls: std::sync::atomic::AtomicU64,
    pub warning_logs: std::sync::atomic::AtomicU64,
    pub first_warning: Mutex<Option<String>>,
}

impl LogContext {
    pub fn new(instance: &str, quiet: bool) -> LogContext {
        LogContext {
            instance: instance.to_string(),
            quiet,
            last: Mutex::new(None),
            has_last: Default::default(),
            captured: Mutex::new(Vec::new()),
            warning_calls: Default::default(),
            warning_logs: Default::default(),
            first_warning: Mutex::new(None),
        }
    }

    fn note_warning(&self, text: impl FnOnce() -> String) {
        if let Ok(mut f) = self.first_warning.lock() {
            if f.is_none() {
                *f = Some(text());
            }
        }
    }
}

extern "C" {
    fn cosim_fmi2_logger(env: *mut c_void, instance: *const c_char, status: c_int, category: *const c_char, message: *const c_char, ...);
    fn cosim_fmi2_calloc(nobj: usize, size: usize) -> *mut c_void;
    fn cosim_fmi2_free(obj: *mut c_void);
}

/// Receives every formatted log message from the C shim.
///
/// # Safety
/// `env` is null or a `LogContext` pointer that outlives the instance; the strings are null or
/// NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn cosim_log_sink(env: *mut c_void, instance: *const c_char, status: c_int, category: *const c_char, message: *const c_char) {
    let s = |p: *const c_char| -> String {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the C shim passes NUL-terminated strings (or null, handled above).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let msg = s(message);
    let cat = s(category);
    let name_from_fmu = s(instance);
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: env is the LogContext we passed at instantiation (see Instance::new), alive
        // until after fmi2FreeInstance.
        let ctx: Option<&LogContext> = unsafe { (env as *const LogContext).as_ref() };
        let name = ctx.map(|c| c.instance.clone()).unwrap_or(name_from_fmu);
        let quiet = ctx.map(|c| c.quiet).unwrap_or(false);
        if let Some(c) = ctx {
            if let Ok(mut l) = c.last.lock() {
                *l = Some(msg.clone());
                c.has_last.store(true, std::sync::atomic::Ordering::Release);
            }
            if let Ok(mut v) = c.captured.lock() {
                if v.len() < 1000 {
                    v.push((status, msg.clone()));
                }
            }
            if status == fmi2Warning {
                c.warning_logs.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                c.note_warning(|| msg.clone());
            }
        }
        let level = match status {
            fmi2OK => "info",
            fmi2Warning => "warning",
            fmi2Discard => "discard",
            fmi2Error => "error",
            fmi2Fatal => "fatal",
            _ => "log",
        };
        if !(quiet && status == fmi2OK) {
            if cat.is_empty() {
                eprintln!("[{name}] {level}: {msg}");
            } else {
                eprintln!("[{name}] {level} ({cat}): {msg}");
            }
        }
    }));
    let _ = r;
}

/// All FMI 2.0 functions a Co-Simulation FMU must export.
pub struct Api {
    pub get_types_platform: fmi2GetTypesPlatformTYPE,
    pub get_version: fmi2GetVersionTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub terminate: fmi2TerminateTYPE,
    pub reset: fmi2ResetTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub get_fmu_state: fmi2GetFMUstateTYPE,
    pub set_fmu_state: fmi2SetFMUstateTYPE,
    pub free_fmu_state: fmi2FreeFMUstateTYPE,
    pub serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE,
    pub serialize_fmu_state: fmi2SerializeFMUstateTYPE,
    pub deserialize_fmu_state: fmi2DeSerializeFMUstateTYPE,
    pub get_directional_derivative: fmi2GetDirectionalDerivativeTYPE,
    pub set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE,
    pub get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE,
    pub do_step: fmi2DoStepTYPE,
    pub cancel_step: fmi2CancelStepTYPE,
    pub get_status: fmi2GetStatusTYPE,
    pub get_real_status: fmi2GetRealStatusTYPE,
    pub get_integer_status: fmi2GetIntegerStatusTYPE,
    pub get_boolean_status: fmi2GetBooleanStatusTYPE,
    pub get_string_status: fmi2GetStringStatusTYPE,
    /// Keeps the library loaded while any function pointer is alive.
    _lib: libloading::Library,
}

impl Api {
    fn load(lib_path: &Path, fmu_path: &Path) -> Result<Api, ImportError> {
        // SAFETY: loading a shared library runs its initialisers; an FMU binary is trusted code
        // by the nature of FMI (the user chose to run it).
        let lib = unsafe { libloading::Library::new(lib_path) }
            .map_err(|e| ImportError::Load { path: fmu_path.to_path_buf(), message: e.to_string() })?;
        macro_rules! sym {
            ($name:literal, $t:ty) => {{
                // SAFETY: the symbol's type is the FMI 2.0 header typedef for that name.
                let s: Result<libloading::Symbol<$t>, _> = unsafe { lib.get(concat!($name, "\0").as_bytes()) };
                match s {
                    Ok(f) => *f,
                    Err(_) => {
                        return Err(ImportError::MissingFunction { path: fmu_path.to_path_buf(), function: $name.to_string() })
                    }
                }
            }};
        }
        Ok(Api {
            get_types_platform: sym!("fmi2GetTypesPlatform", fmi2GetTypesPlatformTYPE),
            get_version: sym!("fmi2GetVersion", fmi2GetVersionTYPE),
            set_debug_logging: sym!("fmi2SetDebugLogging", fmi2SetDebugLoggingTYPE),
            instantiate: sym!("fmi2Instantiate", fmi2InstantiateTYPE),
            free_instance: sym!("fmi2FreeInstance", fmi2FreeInstanceTYPE),
            setup_experiment: sym!("fmi2SetupExperiment", fmi2SetupExperimentTYPE),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode", fmi2EnterInitializationModeTYPE),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode", fmi2ExitInitializationModeTYPE),
            terminate: sym!("fmi2Terminate", fmi2TerminateTYPE),
            reset: sym!("fmi2Reset", fmi2ResetTYPE),
            get_real: sym!("fmi2GetReal", fmi2GetRealTYPE),
            get_integer: sym!("fmi2GetInteger", fmi2GetIntegerTYPE),
            get_boolean: sym!("fmi2GetBoolean", fmi2GetBooleanTYPE),
            get_string: sym!("fmi2GetString", fmi2GetStringTYPE),
            set_real: sym!("fmi2SetReal", fmi2SetRealTYPE),
            set_integer: sym!("fmi2SetInteger", fmi2SetIntegerTYPE),
            set_boolean: sym!("fmi2SetBoolean", fmi2SetBooleanTYPE),
            set_string: sym!("fmi2SetString", fmi2SetStringTYPE),
            get_fmu_state: sym!("fmi2GetFMUstate", fmi2GetFMUstateTYPE),
            set_fmu_state: sym!("fmi2SetFMUstate", fmi2SetFMUstateTYPE),
            free_fmu_state: sym!("fmi2FreeFMUstate", fmi2FreeFMUstateTYPE),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize", fmi2SerializedFMUstateSizeTYPE),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate", fmi2SerializeFMUstateTYPE),
            deserialize_fmu_state: sym!("fmi2DeSerializeFMUstate", fmi2DeSerializeFMUstateTYPE),
            get_directional_derivative: sym!("fmi2GetDirectionalDerivative", fmi2GetDirectionalDerivativeTYPE),
            set_real_input_derivatives: sym!("fmi2SetRealInputDerivatives", fmi2SetRealInputDerivativesTYPE),
            get_real_output_derivatives: sym!("fmi2GetRealOutputDerivatives", fmi2GetRealOutputDerivativesTYPE),
            do_step: sym!("fmi2DoStep", fmi2DoStepTYPE),
            cancel_step: sym!("fmi2CancelStep", fmi2CancelStepTYPE),
            get_status: sym!("fmi2GetStatus", fmi2GetStatusTYPE),
            get_real_status: sym!("fmi2GetRealStatus", fmi2GetRealStatusTYPE),
            get_integer_status: sym!("fmi2GetIntegerStatus", fmi2GetIntegerStatusTYPE),
            get_boolean_status: sym!("fmi2GetBooleanStatus", fmi2GetBooleanStatusTYPE),
            get_string_status: sym!("fmi2GetStringStatus", fmi2GetStringStatusTYPE),
            _lib: lib,
        })
    }
}

/// An unpacked, checked and loaded FMU. Instances share it.
pub struct Fmu {
    /// The archive it came from.
    pub path: PathBuf,
    pub description: ModelDescription,
    /// Unpack directory (removed on drop).
    pub dir: tempdir::TempDir,
    pub api: Option<Arc<Api>>,
    /// Problems found by the semantic checks of the model description (not fatal).
    pub warnings: Vec<String>,
}

/// A tiny owned temporary directory (removed on drop).
///
/// Every live directory is also listed in a process-wide registry, so that a second Ctrl-C,
/// which quits without unwinding, can still remove them ([`tempdir::remove_live`]). A run that
/// was killed outright (SIGKILL, power loss) cannot clean up after itself; the next run does
/// instead: the first directory a process creates sweeps away those that earlier `cosim`
/// processes on this machine left behind ([`tempdir::sweep_stale`]).
pub mod tempdir {
    use std::path::{Path, PathBuf};
    use std::sync::Mutex;

    /// The directories this process owns and has not yet removed.
    static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    static SWEPT: std::sync::Once = std::sync::Once::new();

    /// The prefixes of the directories `cosim` creates (an unpacked FMU, an unpacked .ssp).
    pub const PREFIXES: [&str; 2] = ["cosim-fmu", "cosim-ssp"];

    /// An unpacked FMU or system archive: a directory made by the `tempfile` crate (removed on
    /// drop) and listed in [`LIVE`] while it exists, or a directory someone else owns.
    #[derive(Debug)]
    pub struct TempDir(Inner);

    #[derive(Debug)]
    enum Inner {
        Owned(tempfile::TempDir),
        Borrowed(PathBuf),
    }

    /// A short tag of this machine's boot and PID namespace: a process ID in a directory name
    /// means something only to processes with the same tag, so a sweep never mistakes another
    /// container's (or another boot's) live run for a dead one.
    fn host_tag() -> String {
        let boot = std::fs::read_to_string("/proc/sys/kernel/random/boot_id").unwrap_or_default();
        let ns = std::fs::read_link("/proc/self/ns/pid").map(|p| p.to_string_lossy().into_owned()).unwrap_or_default();
        // FNV-1a, 32 bits: a name tag, not a security boundary.
        let mut h: u32 = 0x811c_9dc5;
        for b in boot.trim().bytes().chain(ns.bytes()) {
            h = (h ^ b as u32).wrapping_mul(0x0100_0193);
        }
        format!("{h:08x}")
    }

    /// Length of the random part of a directory name (ASCII letters and digits, by `tempfile`).
    const RANDOM_LEN: usize = 10;

    impl TempDir {
        /// Creates a fresh directory under the system temp dir, named
        /// `<prefix>-<host tag>-<pid>-<random>`.
        pub fn new(prefix: &str) -> std::io::Result<TempDir> {
            let base = std::env::temp_dir();
            let tag = host_tag();
            SWEPT.call_once(|| {
                sweep_stale(&base, &tag);
            });
            let dir = tempfile::Builder::new().prefix(&format!("{prefix}-{tag}-{}-", std::process::id())).rand_bytes(RANDOM_LEN).tempdir_in(&base)?;
            LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(dir.path().to_path_buf());
            Ok(TempDir(Inner::Owned(dir)))
        }
        /// A directory that someone else owns: used like a TempDir, but left in place on drop
        /// (the `--isolate` host opens the master's unpacked copy).
        pub fn borrowed(path: &Path) -> TempDir {
            TempDir(Inner::Borrowed(path.to_path_buf()))
        }
        pub fn path(&self) -> &Path {
            match &self.0 {
                Inner::Owned(d) => d.path(),
                Inner::Borrowed(p) => p,
            }
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            // the tempfile::TempDir field removes the directory after this
            if let Inner::Owned(d) = &self.0 {
                let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
                live.retain(|p| p != d.path());
            }
        }
    }

    /// Removes every directory this process still owns. For an exit that skips the destructors
    /// (the second Ctrl-C); not from a signal handler (it allocates and takes a lock).
    pub fn remove_live() {
        let live = match LIVE.try_lock() {
            Ok(l) => l.clone(),
            Err(std::sync::TryLockError::Poisoned(e)) => e.into_inner().clone(),
            // held by a thread creating or dropping one right now: wait for it briefly
            Err(std::sync::TryLockError::WouldBlock) => {
                std::thread::sleep(std::time::Duration::from_millis(20));
                match LIVE.try_lock() {
                    Ok(l) => l.clone(),
                    Err(_) => return,
                }
            }
        };
        for p in live {
            let _ = std::fs::remove_dir_all(p);
        }
    }

    /// Removes the directories under `base` that a `cosim` process with this host tag created
    /// and left behind when it died: named by [`TempDir::new`], owned by this user, and whose
    /// process no longer exists. Returns how many were removed. Anything else is left alone.
    pub fn sweep_stale(base: &Path, tag: &str) -> usize {
        let Ok(entries) = std::fs::read_dir(base) else { return 0 };
        let mut removed = 0;
        for e in entries.flatten() {
            let name = e.file_name();
            let Some(name) = name.to_str() else { continue };
            let Some(pid) = stale_pid(name, tag) else { continue };
            if process_exists(pid) {
                continue;
            }
            let Ok(meta) = std::fs::symlink_metadata(e.path()) else { continue };
            if !meta.is_dir() || !owned_by_me(&meta) {
                continue;
            }
            if std::fs::remove_dir_all(e.path()).is_ok() {
                removed += 1;
            }
        }
        removed
    }

    /// The process ID in a directory name of ours with this tag: `<pid>-<random>` as
    /// [`TempDir::new`] names them, or `<pid>-<8 hex digits>-<n>` as cosim named them before it
    /// used the `tempfile` crate.
    fn stale_pid(name: &str, tag: &str) -> Option<u32> {
        let rest = PREFIXES.iter().find_map(|p| name.strip_prefix(p)?.strip_prefix('-'))?;
        let rest = rest.strip_prefix(tag)?.strip_prefix('-')?;
        let parts: Vec<&str> = rest.split('-').collect();
        let pid: u32 = parts.first()?.parse().ok()?;
        let ok = match parts[1..] {
            [random] => random.len() == RANDOM_LEN && random.bytes().all(|b| b.is_ascii_alphanumeric()),
            [nanos, n] => nanos.len() == 8 && nanos.bytes().all(|b| b.is_ascii_hexdigit()) && n.parse::<u32>().is_ok(),
            _ => false,
        };
        ok.then_some(pid)
    }

    /// Whether process `pid` may still be running (this process; on Linux, a /proc entry;
    /// elsewhere there is no way to tell, so always).
    pub fn process_exists(pid: u32) -> bool {
        if pid == std::process::id() {
            return true;
        }
        #[cfg(target_os = "linux")]
        {
            Path::new(&format!("/proc/{pid}")).exists()
        }
        #[cfg(not(target_os = "linux"))]
        {
            true // no way to tell: never remove
        }
    }

    #[cfg(target_os = "linux")]
    fn owned_by_me(meta: &std::fs::Metadata) -> bool {
        use std::os::unix::fs::MetadataExt;
        // SAFETY: getuid has no preconditions and cannot fail.
        meta.uid() == unsafe { libc::getuid() }
    }
    #[cfg(not(target_os = "linux"))]
    fn owned_by_me(_: &std::fs::Metadata) -> bool {
        false
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn stale_names_are_recognised_only_with_our_tag_and_shape() {
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-4242-0000abcd-0", "0a1b2c3d"), Some(4242));
            assert_eq!(stale_pid("cosim-ssp-0a1b2c3d-7-ffffffff-12", "0a1b2c3d"), Some(7));
            assert_eq!(stale_pid("cosim-fmu-deadbeef-4242-0000abcd-0", "0a1b2c3d"), None, "another host or namespace");
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-4242-0000abcd", "0a1b2c3d"), None);
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-4242-0000abcd-0-x", "0a1b2c3d"), None);
            assert_eq!(stale_pid("cosim-fmux-0a1b2c3d-4242-0000abcd-0", "0a1b2c3d"), None);
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-x-0000abcd-0", "0a1b2c3d"), None);
            assert_eq!(stale_pid("important-0a1b2c3d-4242-0000abcd-0", "0a1b2c3d"), None);
            // the names TempDir::new gives
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-4242-Ab3dE9xZ0q", "0a1b2c3d"), Some(4242));
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-4242-Ab3dE9xZ", "0a1b2c3d"), None, "random part too short");
            assert_eq!(stale_pid("cosim-fmu-0a1b2c3d-4242-Ab3dE9x.0q", "0a1b2c3d"), None);
        }

        #[test]
        fn a_temp_dir_is_named_for_the_sweep_listed_while_it_lives_and_removed_on_drop() {
            let d = TempDir::new("cosim-fmu").unwrap();
            let path = d.path().to_path_buf();
            let name = path.file_name().unwrap().to_str().unwrap().to_string();
            assert_eq!(stale_pid(&name, &host_tag()), Some(std::process::id()), "{name}");
            assert!(path.is_dir() && LIVE.lock().unwrap().contains(&path));
            drop(d);
            assert!(!path.exists() && !LIVE.lock().unwrap().contains(&path));
            let b = TempDir::borrowed(Path::new("/"));
            drop(b);
            assert!(Path::new("/").exists());
        }

        #[test]
        fn sweep_removes_only_dead_processes_directories() {
            let base = tempfile::tempdir().unwrap();
            let tag = host_tag();
            // pid_max is at most 2^22 on Linux: this process cannot exist
            let dead = base.path().join(format!("cosim-fmu-{tag}-999999999-0000abcd-0"));
            let alive = base.path().join(format!("cosim-fmu-{tag}-{}-0000abcd-0", std::process::id()));
            let foreign = base.path().join("cosim-fmu-notours-999999999-0000abcd-0");
            let file = base.path().join(format!("cosim-ssp-{tag}-999999999-0000abcd-1"));
            for d in [&dead, &alive, &foreign] {
                std::fs::create_dir_all(d.join("binaries")).unwrap();
            }
            std::fs::write(&file, "a file, not ours to remove").unwrap();
            assert_eq!(sweep_stale(base.path(), &tag), 1);
            assert!(!dead.exists());
            assert!(alive.exists() && foreign.exists() && file.exists());
        }
    }
}

/// `file://` URI of a local absolute path (RFC 3986: unreserved characters and '/' kept,
/// everything else percent-encoded).
pub fn file_uri(path: &Path) -> String {
    let s = path.to_string_lossy();
    let mut out = String::from("file://");
    for b in s.bytes() {
        let keep = b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~' | b'/');
        if keep {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

pub use fmi2::description::is_c_identifier;

/// Reads and checks the model description of an archive without loading any binary.
pub fn read_description(path: &Path) -> Result<ModelDescription, ImportError> {
    let bytes = unpack::read_entry(path, "modelDescription.xml", 64 << 20)?
        .ok_or_else(|| ImportError::MissingDescription { path: path.to_path_buf() })?;
    parse_description(path, &bytes)
}

fn parse_description(path: &Path, bytes: &[u8]) -> Result<ModelDescription, ImportError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ImportError::BadDescription { path: path.to_path_buf(), message: format!("not UTF-8: {e}") })?;
    // Check the version before the full parse so that an FMI 1.0/3.0 file gets the clear message.
    if let Ok(root) = fmi2::xml::Element::parse(text) {
        let v = root.get("fmiVersion").unwrap_or("").to_string();
        if v != "2.0" {
            return Err(ImportError::WrongVersion { path: path.to_path_buf(), found: v });
        }
    }
    let md = ModelDescription::from_xml(text)
        .map_err(|e| ImportError::BadDescription { path: path.to_path_buf(), message: e.to_string() })?;
    if md.fmi_version != "2.0" {
        return Err(ImportError::WrongVersion { path: path.to_path_buf(), found: md.fmi_version.clone() });
    }
    let Some(cs) = &md.co_simulation else {
        return Err(ImportError::NoCoSimulation { path: path.to_path_buf() });
    };
    // The identifier becomes a file name (binaries/<platform>/<modelIdentifier>.so): anything
    // but a C identifier could be an absolute path or climb out of the archive.
    if !is_c_identifier(&cs.model_identifier) {
        return Err(ImportError::BadIdentifier { path: path.to_path_buf(), identifier: cs.model_identifier.clone() });
    }
    Ok(md)
}

impl Fmu {
    /// Unpacks and checks the archive, then loads the binary and resolves every function.
    pub fn load(path: &Path) -> Result<Fmu, ImportError> {
        let mut fmu = Fmu::unpack(path)?;
        fmu.load_binary()?;
        Ok(fmu)
    }

    /// Unpacks and checks the archive (description, binary present) without loading code.
    pub fn unpack(path: &Path) -> Result<Fmu, ImportError> {
        Fmu::unpack_as(path, path, &mut unpack::Limits::default())
    }

    /// As [`Fmu::unpack`], taking what it unpacks out of a run's `budget`, and naming the FMU
    /// `shown_as` in every message (an FMU inside an .ssp is named by the archive and entry,
    /// not by a temporary path that is gone when the user reads the message).
    pub fn unpack_as(path: &Path, shown_as: &Path, budget: &mut unpack::Limits) -> Result<Fmu, ImportError> {
        // a sweep worker's thread reuses each FMU it has unpacked and loaded once
        if let Some(cached) = cache::lookup(path, shown_as, budget) {
            return cached;
        }
        Fmu::unpack_inner(path, shown_as, budget).map_err(|e| e.shown_as(shown_as))
    }

    fn unpack_inner(path: &Path, shown_as: &Path, budget: &mut unpack::Limits) -> Result<Fmu, ImportError> {
        if !path.exists() {
            return Err(ImportError::Io {
                path: path.to_path_buf(),
                message: "file not found; check the path (relative paths in a system file are relative to that file)".into(),
            });
        }
        // Refuse a FIFO, device or directory before anything is created for it.
        unpack::open_regular(path).map_err(|e| ImportError::Io { path: path.to_path_buf(), message: format!("cannot open the archive: {e}") })?;
        let dir = tempdir::TempDir::new("cosim-fmu")
            .map_err(|e| ImportError::Io { path: std::env::temp_dir(), message: format!("cannot create a temporary directory: {e}") })?;
        unpack::unpack(path, dir.path(), budget)?;
        Fmu::from_unpacked(dir, path, shown_as)
    }

    /// An archive that the master unpacked and checked already, opened by the `--isolate` host
    /// process: the description and binary checks are repeated, `dir` is left in place on drop.
    pub fn open_unpacked(dir: &Path, shown_as: &Path) -> Result<Fmu, ImportError> {
        Fmu::from_unpacked(tempdir::TempDir::borrowed(dir), shown_as, shown_as).map_err(|e| e.shown_as(shown_as))
    }

    fn from_unpacked(dir: tempdir::TempDir, path: &Path, shown_as: &Path) -> Result<Fmu, ImportError> {
        let md_path = dir.path().join("modelDescription.xml");
        if !md_path.is_file() {
            return Err(ImportError::MissingDescription { path: path.to_path_buf() });
        }
        let bytes = std::fs::read(&md_path).map_err(|_| ImportError::MissingDescription { path: path.to_path_buf() })?;
        let md = parse_description(path, &bytes)?;
        let warnings = md.check();
        let fmu = Fmu { path: shown_as.to_path_buf(), description: md, dir, api: None, warnings };
        let lib = fmu.binary_path();
        // Defence in depth behind the identifier check: the binary must resolve (symbolic links
        // and all) to a file inside the unpack directory.
        if let (Ok(real), Ok(root)) = (lib.canonicalize(), fmu.dir.path().canonicalize()) {
            if !real.starts_with(&root) {
                return Err(ImportError::BinaryOutsideArchive { path: path.to_path_buf(), binary: real });
            }
        }
        if !lib.is_file() {
            let cs = fmu.co_simulation();
            return Err(ImportError::MissingBinary {
                path: path.to_path_buf(),
                expected: format!("binaries/{}/{}.{}", fmi2::package::platform_folder(), cs.model_identifier, fmi2::package::library_extension()),
                platform: fmi2::package::platform_folder().to_string(),
                identifier: cs.model_identifier.clone(),
            });
        }
        Ok(fmu)
    }

    fn co_simulation(&self) -> &fmi2::description::CoSimulation {
        self.description.co_simulation.as_ref().expect("checked in unpack")
    }

    /// Where the binary for this platform is after unpacking.
    pub fn binary_path(&self) -> PathBuf {
        let cs = self.co_simulation();
        self.dir
            .path()
            .join("binaries")
            .join(fmi2::package::platform_folder())
            .join(format!("{}.{}", cs.model_identifier, fmi2::package::library_extension()))
    }

    /// Loads the shared library and resolves every function.
    pub fn load_binary(&mut self) -> Result<(), ImportError> {
        if self.api.is_none() {
            let lib = self.binary_path();
            #[cfg(target_os = "linux")]
            elf::check(&lib).map_err(|message| ImportError::Load { path: self.path.clone(), message })?;
            let api = Api::load(&lib, &self.path)?;
            // SAFETY: fmi2GetVersion takes no arguments and returns a static string.
            let v = unsafe { (api.get_version)() };
            let v = if v.is_null() { String::new() } else { unsafe { CStr::from_ptr(v) }.to_string_lossy().into_owned() };
            if v != "2.0" {
                return Err(ImportError::WrongVersion { path: self.path.clone(), found: format!("{v} (reported by fmi2GetVersion)") });
            }
            self.api = Some(Arc::new(api));
        }
        Ok(())
    }

    /// The resources directory as a `file://` URI.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.dir.path().join("resources"))
    }

    /// Capabilities relevant to the coupling schemes.
    pub fn capabilities(&self) -> Capabilities {
        let cs = self.co_simulation();
        Capabilities {
            can_get_and_set_state: cs.can_get_and_set_fmu_state,
            can_interpolate_inputs: cs.can_interpolate_inputs,
            max_output_derivative_order: cs.max_output_derivative_order,
        }
    }

    /// Creates an instance (fmi2Instantiate with the description's GUID, or `guid` if given).
    pub fn instantiate(&self, name: &str, quiet: bool, logging_on: bool) -> Result<Instance, ImportError> {
        self.instantiate_with_guid(name, quiet, logging_on, None)
    }

    /// As [`Fmu::instantiate`], with an explicit GUID (tests use a wrong one).
    pub fn instantiate_with_guid(&self, name: &str, quiet: bool, logging_on: bool, guid: Option<&str>) -> Result<Instance, ImportError> {
        let api = self.api.clone().ok_or_else(|| ImportError::Load { path: self.path.clone(), message: "binary not loaded".into() })?;
        let ctx = Box::new(LogContext::new(name, quiet));
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(cosim_fmi2_logger),
            allocateMemory: Some(cosim_fmi2_calloc),
            freeMemory: Some(cosim_fmi2_free),
            stepFinished: None,
            componentEnvironment: &*ctx as *const LogContext as *mut c_void,
        });
        let cname = CString::new(name).map_err(|_| ImportError::Instantiate { path: self.path.clone(), message: "instance name contains NUL".into() })?;
        let guid = guid.unwrap_or(&self.description.guid);
        let cguid = CString::new(guid).map_err(|_| ImportError::Instantiate { path: self.path.clone(), message: "GUID contains NUL".into() })?;
        let curi = CString::new(self.resource_uri()).map_err(|_| ImportError::Instantiate { path: self.path.clone(), message: "resource path contains NUL".into() })?;
        // SAFETY: all strings are NUL-terminated and outlive the call; `callbacks` and `ctx` are
        // boxed and stored in the Instance, so they outlive the component (freed in Drop after
        // fmi2FreeInstance).
        let comp = unsafe {
            (api.instantiate)(cname.as_ptr(), fmi2CoSimulation, cguid.as_ptr(), curi.as_ptr(), &*callbacks, fmi2False, if logging_on { fmi2True } else { fmi2False })
        };
        if comp.is_null() {
            let last = ctx.last.lock().ok().and_then(|l| l.clone()).unwrap_or_else(|| "no message".into());
            return Err(ImportError::Instantiate {
                path: self.path.clone(),
                message: format!("fmi2Instantiate of '{name}' failed: {last}"),
            });
        }
        Ok(Instance {
            api,
            comp,
            name: name.to_string(),
            ctx,
            _callbacks: callbacks,
            state: std::ptr::null_mut(),
            caps: self.capabilities(),
            string_buf: Vec::new(),
            once_per_process: self.description.co_simulation.as_ref().is_some_and(|c| c.can_be_instantiated_only_once_per_process),
        })
    }
}

/// One FMU instance. All calls check the status; Drop frees the FMU state and the instance.
pub struct Instance {
    api: Arc<Api>,
    comp: fmi2Component,
    name: String,
    ctx: Box<LogContext>,
    _callbacks: Box<fmi2CallbackFunctions>,
    state: fmi2FMUstate,
    caps: Capabilities,
    string_buf: Vec<CString>,
    /// canBeInstantiatedOnlyOncePerProcess: the FMU keeps global state
    once_per_process: bool,
}

impl Instance {
    fn check(&self, function: &str, status: fmi2Status) -> Result<(), SlaveError> {
        if status == fmi2OK {
            return Ok(());
        }
        if status == fmi2Warning {
            self.ctx.warning_calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            self.ctx.note_warning(|| match self.ctx.last.lock().ok().and_then(|l| l.clone()) {
                Some(m) => format!("{function}: {m}"),
                None => format!("{function} returned fmi2Warning without a log message"),
            });
            return Ok(());
        }
        let last = self.ctx.last.lock().ok().and_then(|l| l.clone());
        let message = match last {
            Some(m) => format!("{} ({})", m, status_name(status)),
            None => format!("returned {} without a log message", status_name(status)),
        };
        let kind = match status {
            fmi2Discard => Failure::Discard,
            fmi2Error => Failure::Error,
            fmi2Fatal => Failure::Fatal,
            fmi2Pending => Failure::Pending,
            _ => Failure::Master,
        };
        Err(SlaveError::new(self.name.clone(), function, message).with_kind(kind))
    }

    fn clear_last(&self) {
        // A plain load first: the flag is almost always clear, and a locked swap on every call
        // costs more than the load (the swap then decides, so a message logged meanwhile is kept
        // or cleared consistently with `last`).
        if self.ctx.has_last.load(std::sync::atomic::Ordering::Acquire)
            && self.ctx.has_last.swap(false, std::sync::atomic::Ordering::AcqRel)
        {
            if let Ok(mut l) = self.ctx.last.lock() {
                *l = None;
            }
        }
    }

    /// Messages the FMU logged so far (status, text), at most 1000.
    pub fn captured_messages(&self) -> Vec<(i32, String)> {
        self.ctx.captured.lock().map(|v| v.clone()).unwrap_or_default()
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate of the saved snapshot.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, SlaveError> {
        if self.state.is_null() {
            self.save_state()?;
        }
        let mut size = 0usize;
        self.clear_last();
        // SAFETY: comp is live; state was produced by this instance; size is a valid out-pointer.
        let s = unsafe { (self.api.serialized_fmu_state_size)(self.comp, self.state, &mut size) };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut buf = vec![0u8; size];
        // SAFETY: buf has `size` bytes.
        let s = unsafe { (self.api.serialize_fmu_state)(self.comp, self.state, buf.as_mut_ptr() as *mut fmi2Byte, size) };
        self.check("fmi2SerializeFMUstate", s)?;
        Ok(buf)
    }

    /// fmi2DeSerializeFMUstate into the snapshot slot, then fmi2SetFMUstate.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), SlaveError> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        self.clear_last();
        // SAFETY: bytes is valid for its length; st is an out-pointer.
        let s = unsafe { (self.api.deserialize_fmu_state)(self.comp, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st) };
        self.check("fmi2DeSerializeFMUstate", s)?;
        if !self.state.is_null() {
            // SAFETY: the old state belongs to this instance.
            unsafe { (self.api.free_fmu_state)(self.comp, &mut self.state) };
        }
        self.state = st;
        self.restore_state()
    }

    /// fmi2Reset.
    pub fn reset(&mut self) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: comp is live.
        let s = unsafe { (self.api.reset)(self.comp) };
        self.check("fmi2Reset", s)
    }
}

impl Slave for Instance {
    fn may_step_on_another_thread(&self) -> bool {
        // FMI 2.0 lets different instances be called from different threads (one call at a
        // time per instance); an FMU that can be instantiated only once per process keeps
        // global state, so it is stepped on the run's thread
        !self.once_per_process
    }

    fn warnings(&self) -> crate::slave::WarningCount {
        crate::slave::WarningCount {
            calls_returning_warning: self.ctx.warning_calls.load(std::sync::atomic::Ordering::Relaxed),
            logged_warnings: self.ctx.warning_logs.load(std::sync::atomic::Ordering::Relaxed),
            first: self.ctx.first_warning.lock().ok().and_then(|f| f.clone()),
        }
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn capabilities(&self) -> Capabilities {
        self.caps
    }

    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: comp is a live component of this library.
        let s = unsafe {
            (self.api.setup_experiment)(self.comp, fmi2False, 0.0, start, if stop.is_some() { fmi2True } else { fmi2False }, stop.unwrap_or(0.0))
        };
        self.check("fmi2SetupExperiment", s)
    }

    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: comp is live.
        let s = unsafe { (self.api.enter_initialization_mode)(self.comp) };
        self.check("fmi2EnterInitializationMode", s)
    }

    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: comp is live.
        let s = unsafe { (self.api.exit_initialization_mode)(self.comp) };
        self.check("fmi2ExitInitializationMode", s)
    }

    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        self.clear_last();
        // SAFETY: both arrays have vr.len() elements.
        let s = unsafe { (self.api.get_real)(self.comp, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }

    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        self.clear_last();
        // SAFETY: both arrays have vr.len() elements.
        let s = unsafe { (self.api.set_real)(self.comp, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }

    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        self.clear_last();
        // SAFETY: both arrays have vr.len() elements; fmi2Integer is c_int = i32.
        let s = unsafe { (self.api.get_integer)(self.comp, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        self.check("fmi2GetInteger", s)
    }

    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        self.clear_last();
        // SAFETY: both arrays have vr.len() elements.
        let s = unsafe { (self.api.set_integer)(self.comp, vr.as_ptr(), vr.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }

    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        // fmi2Boolean is an int: convert through a buffer, on the stack for the usual few values
        // (the exchange loop reads one Boolean per step and link; no allocation there).
        let mut small = [0 as fmi2Boolean; 16];
        let mut large = Vec::new();
        let raw: &mut [fmi2Boolean] = if vr.len() <= small.len() {
            &mut small[..vr.len()]
        } else {
            large.resize(vr.len(), 0 as fmi2Boolean);
            &mut large
        };
        self.clear_last();
        // SAFETY: both arrays have vr.len() elements.
        let s = unsafe { (self.api.get_boolean)(self.comp, vr.as_ptr(), vr.len(), raw.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s)?;
        for (v, r) in values.iter_mut().zip(raw.iter()) {
            *v = *r != fmi2False;
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        let mut small = [0 as fmi2Boolean; 16];
        let mut large = Vec::new();
        let raw: &mut [fmi2Boolean] = if vr.len() <= small.len() {
            &mut small[..vr.len()]
        } else {
            large.resize(vr.len(), 0 as fmi2Boolean);
            &mut large
        };
        for (r, &b) in raw.iter_mut().zip(values) {
            *r = if b { fmi2True } else { fmi2False };
        }
        self.clear_last();
        // SAFETY: both arrays have vr.len() elements.
        let s = unsafe { (self.api.set_boolean)(self.comp, vr.as_ptr(), vr.len(), raw.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }

    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>, SlaveError> {
        let mut raw: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
        self.clear_last();
        // SAFETY: raw has vr.len() elements; the FMU owns the returned strings until its next call.
        let s = unsafe { (self.api.get_string)(self.comp, vr.as_ptr(), vr.len(), raw.as_mut_ptr()) };
        self.check("fmi2GetString", s)?;
        Ok(raw
            .into_iter()
            // SAFETY: fmi2GetString returned NUL-terminated strings, valid until the next call on the instance.
            .map(|p| if p.is_null() { String::new() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() })
            .collect())
    }

    fn set_string(&mut self, vr: &[u32], values: &[String]) -> Result<(), SlaveError> {
        assert_eq!(vr.len(), values.len());
        self.string_buf = values
            .iter()
            .map(|v| CString::new(v.as_str()))
            .collect::<Result<_, _>>()
            .map_err(|_| SlaveError::new(self.name.clone(), "fmi2SetString", "a string value contains NUL").with_kind(Failure::Master))?;
        let ptrs: Vec<fmi2String> = self.string_buf.iter().map(|c| c.as_ptr()).collect();
        self.clear_last();
        // SAFETY: ptrs has vr.len() NUL-terminated strings kept alive in string_buf.
        let s = unsafe { (self.api.set_string)(self.comp, vr.as_ptr(), vr.len(), ptrs.as_ptr()) };
        self.check("fmi2SetString", s)
    }

    fn set_real_input_derivatives(&mut self, vr: &[u32], order: &[i32], values: &[f64]) -> Result<(), SlaveError> {
        assert!(vr.len() == order.len() && vr.len() == values.len());
        self.clear_last();
        // SAFETY: the three arrays have vr.len() elements.
        let s = unsafe { (self.api.set_real_input_derivatives)(self.comp, vr.as_ptr(), vr.len(), order.as_ptr(), values.as_ptr()) };
        self.check("fmi2SetRealInputDerivatives", s)
    }

    fn do_step(&mut self, t: f64, h: f64, no_rollback: bool) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: comp is live.
        let s = unsafe { (self.api.do_step)(self.comp, t, h, if no_rollback { fmi2True } else { fmi2False }) };
        if s == fmi2Pending {
            return Err(SlaveError::new(self.name.clone(), "fmi2DoStep", "returned fmi2Pending (asynchronous stepping is not supported by this master)").with_kind(Failure::Pending));
        }
        if s == fmi2Discard {
            // FMI 2.0 section 4.2.3: after fmi2Discard the master may ask whether the slave has
            // ended the simulation (fmi2Terminated) and up to when it computed.
            let mut terminated: fmi2Boolean = fmi2False;
            // SAFETY: comp is live; the out-pointer is a local.
            let st = unsafe { (self.api.get_boolean_status)(self.comp, fmi2Terminated, &mut terminated) };
            if st == fmi2OK && terminated != fmi2False {
                let mut last: fmi2Real = f64::NAN;
                // SAFETY: as above.
                let sr = unsafe { (self.api.get_real_status)(self.comp, fmi2LastSuccessfulTime, &mut last) };
                let at = (sr == fmi2OK && last.is_finite()).then_some(last);
                let message = match at {
                    Some(t) => format!("the FMU ended the simulation (fmi2Terminated) at t = {} s", crate::algorithm::time_text(t)),
                    None => "the FMU ended the simulation (fmi2Terminated)".to_string(),
                };
                return Err(SlaveError::new(self.name.clone(), "fmi2DoStep", message).with_kind(Failure::Terminated { last_successful_time: at }));
            }
        }
        self.check("fmi2DoStep", s)
    }

    fn save_state(&mut self) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: passing the existing state (or null) lets the FMU reuse or allocate it.
        let s = unsafe { (self.api.get_fmu_state)(self.comp, &mut self.state) };
        self.check("fmi2GetFMUstate", s)
    }

    fn restore_state(&mut self) -> Result<(), SlaveError> {
        if self.state.is_null() {
            return Err(SlaveError::new(self.name.clone(), "fmi2SetFMUstate", "no state was saved").with_kind(Failure::Master));
        }
        self.clear_last();
        // SAFETY: state came from this instance.
        let s = unsafe { (self.api.set_fmu_state)(self.comp, self.state) };
        self.check("fmi2SetFMUstate", s)
    }

    fn terminate(&mut self) -> Result<(), SlaveError> {
        self.clear_last();
        // SAFETY: comp is live.
        let s = unsafe { (self.api.terminate)(self.comp) };
        self.check("fmi2Terminate", s)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: comp is live until here; state belongs to it. The log context and callbacks
        // are dropped after this body, i.e. after fmi2FreeInstance.
        unsafe {
            if !self.state.is_null() {
                (self.api.free_fmu_state)(self.comp, &mut self.state);
            }
            (self.api.free_instance)(self.comp);
        }
    }
}
