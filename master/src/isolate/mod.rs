//! FMUs hosted out of process (`--isolate`).
//!
//! An isolated instance runs in a child process, `cosim-fmu-host`, which opens the master's
//! unpacked copy of the FMU with [`crate::import::Fmu::open_unpacked`], loads the binary there and
//! serves the master's calls with an [`crate::import::Instance`]. The master talks to it through
//! an [`IsolatedSlave`], which implements [`crate::algorithm::Slave`] by forwarding every call. A
//! segfault, abort or bus error in the FMU kills only the child; the master turns it into a
//! [`crate::algorithm::SlaveError`] ("riser crashed with
//! SIGSEGV in fmi2DoStep at t = 12.5 s") and the run's usual error path keeps the results. With
//! a call timeout (`--step-timeout`), a call that does not return in time is abandoned the same
//! way: the child is killed.
//!
//! # Protocol
//!
//! A shared memory region (a memfd, mapped by both processes) holds a request area and a reply
//! area; each is published by a sequence number. Values cross as raw bytes (an f64 as its bit
//! pattern), so a run is bit-identical to the in-process run.
//!
//! - A *batch* is a sequence of records `[op: u8][payload]`. Calls that return nothing but a
//!   status (setters, fmi2DoStep, state save/restore, setup and initialization mode) are not
//!   sent on their own: they are appended to the pending batch, which goes out with the next
//!   call that returns values (a getter, fmi2Terminate). The child executes the records in
//!   order and stops at the first failure, which it reports with the record's index, so the
//!   error names the function that failed (fmi2SetReal, not the getter that carried it).
//! - Read-ahead: after a fmi2DoStep the master tends to make the same getter calls as after
//!   the previous one (the coupling reads the outputs, the recorder the columns). The proxy
//!   remembers them and appends them, marked speculative, to the first getter after the next
//!   fmi2DoStep; their results are cached until the next call that can change the FMU's
//!   state. A getter that was not predicted is simply sent. When the prediction holds (every
//!   step of the coupling loop after the first), the FMU sees the calls of the in-process run
//!   in their order; a wrong one only adds getter calls, which do not change an FMU's state,
//!   and every value the master uses comes from a getter at its place in the sequence. In a
//!   Gauss–Seidel step this makes one round trip per FMU.
//! - Waiting: each side spins on the other's sequence number for a short while (the calls of
//!   a typical FMU take microseconds), then yields, then sleeps on a socket pair (the child's
//!   stdin), which carries one wake-up byte when the other side has said it sleeps. The socket
//!   also tells each side that the other one is gone (end of file; written with MSG_NOSIGNAL,
//!   so a dead child cannot raise SIGPIPE in the master); the child additionally has
//!   PR_SET_PDEATHSIG = SIGKILL, so it dies with the master even in the middle of a hung call.
//! - Attribution: before each FMU call the child stores (batch, record, function) in the
//!   region, so when it dies or hangs the master names the function it was in.

use std::time::Duration;

#[cfg(target_os = "linux")]
mod linux;
#[cfg(target_os = "linux")]
pub use linux::{host_executable, host_main, signal_name, IsolatedSlave};

/// Which instances run out of process, and the call timeout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    /// Every instance.
    pub all: bool,
    /// These instances (by component name).
    pub names: Vec<String>,
    /// Abandon (kill) an isolated instance whose call does not return within this time.
    pub call_timeout: Option<Duration>,
    /// Confine each host process ([`crate::sandbox`]) before it loads the FMU's binary.
    pub sandbox: bool,
}

impl Options {
    /// No isolation.
    pub fn none() -> Options {
        Options::default()
    }

    /// From the command line: `--isolate` (`Some(empty)`: all), `--isolate=a,b` (those), absent
    /// (`None`: none); `--step-timeout` in seconds.
    pub fn from_cli(isolate: Option<&[String]>, step_timeout: Option<f64>) -> Result<Options, String> {
        Self::from_cli_sandboxed(isolate, step_timeout, false)
    }

    /// As [`Options::from_cli`]; `sandbox` (`--sandbox`) confines the hosts, and without
    /// `--isolate` it isolates every instance (the sandbox applies to host processes only).
    pub fn from_cli_sandboxed(isolate: Option<&[String]>, step_timeout: Option<f64>, sandbox: bool) -> Result<Options, String> {
        let all_by_sandbox: [String; 0] = [];
        let isolate = if sandbox && isolate.is_none() { Some(&all_by_sandbox[..]) } else { isolate };
        let names: Vec<String> = isolate.unwrap_or(&[]).iter().map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
        let call_timeout = match step_timeout {
            None => None,
            Some(s) if s.is_finite() && s > 0.0 && s <= 1e6 => Some(Duration::from_secs_f64(s)),
            Some(s) => return Err(format!("--step-timeout {s}: give a positive number of seconds (at most 1e6)")),
        };
        if call_timeout.is_some() && isolate.is_none() {
            return Err("--step-timeout needs --isolate: only a call in a child process can be abandoned (use --isolate for all instances, or --isolate=NAME,… for some)".into());
        }
        Ok(Options { all: isolate.is_some() && names.is_empty(), names, call_timeout, sandbox })
    }

    /// Whether any instance is isolated.
    pub fn any(&self) -> bool {
        self.all || !self.names.is_empty()
    }

    /// Whether `instance` runs out of process.
    pub fn covers(&self, instance: &str) -> bool {
        self.all || self.names.iter().any(|n| n == instance)
    }

    /// The names that are not instances of the system, as an error message.
    pub fn check_names(&self, instances: &[String]) -> Result<(), String> {
        for n in &self.names {
            if !instances.contains(n) {
                return Err(format!("--isolate names '{n}', which is not an instance (instances: {})", instances.join(", ")));
            }
        }
        Ok(())
    }
}

#[cfg(not(target_os = "linux"))]
mod unsupported {
    use crate::algorithm::{Capabilities, Slave, SlaveError};
    use crate::import::{Fmu, ImportError};
    use std::time::Duration;

    /// Isolation needs Linux (memfd, PR_SET_PDEATHSIG); elsewhere no instance can be made.
    pub enum IsolatedSlave {}

    impl IsolatedSlave {
        pub fn spawn(fmu: &Fmu, _instance: &str, _quiet: bool, _logging_on: bool, _timeout: Option<Duration>) -> Result<IsolatedSlave, ImportError> {
            Err(ImportError::Instantiate { path: fmu.path.clone(), message: "--isolate needs Linux".into() })
        }
        pub fn spawn_with(fmu: &Fmu, instance: &str, quiet: bool, logging_on: bool, timeout: Option<Duration>, _sandbox: bool) -> Result<IsolatedSlave, ImportError> {
            Self::spawn(fmu, instance, quiet, logging_on, timeout)
        }
        pub fn pid(&self) -> u32 {
            match *self {}
        }
    }

    impl Slave for IsolatedSlave {
        fn name(&self) -> &str { match *self {} }
        fn capabilities(&self) -> Capabilities { match *self {} }
        fn setup_experiment(&mut self, _: f64, _: Option<f64>) -> Result<(), SlaveError> { match *self {} }
        fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> { match *self {} }
        fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> { match *self {} }
        fn get_real(&mut self, _: &[u32], _: &mut [f64]) -> Result<(), SlaveError> { match *self {} }
        fn set_real(&mut self, _: &[u32], _: &[f64]) -> Result<(), SlaveError> { match *self {} }
        fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<(), SlaveError> { match *self {} }
        fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<(), SlaveError> { match *self {} }
        fn get_boolean(&mut self, _: &[u32], _: &mut [bool]) -> Result<(), SlaveError> { match *self {} }
        fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<(), SlaveError> { match *self {} }
        fn get_string(&mut self, _: &[u32]) -> Result<Vec<String>, SlaveError> { match *self {} }
        fn set_string(&mut self, _: &[u32], _: &[String]) -> Result<(), SlaveError> { match *self {} }
        fn set_real_input_derivatives(&mut self, _: &[u32], _: &[i32], _: &[f64]) -> Result<(), SlaveError> { match *self {} }
        fn do_step(&mut self, _: f64, _: f64, _: bool) -> Result<(), SlaveError> { match *self {} }
        fn save_state(&mut self) -> Result<(), SlaveError> { match *self {} }
        fn restore_state(&mut self) -> Result<(), SlaveError> { match *self {} }
        fn terminate(&mut self) -> Result<(), SlaveError> { match *self {} }
    }

    pub fn host_main() -> i32 {
        eprintln!("cosim-fmu-host: --isolate needs Linux");
        2
    }
}
#[cfg(not(target_os = "linux"))]
pub use unsupported::{host_main, IsolatedSlave};
