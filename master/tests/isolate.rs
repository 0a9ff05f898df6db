//! FMUs hosted out of process (`--isolate`): a crash or hang in an FMU becomes an error that
//! names the instance, the signal and the function, with the results so far kept; results are
//! bit-identical to in-process runs; the host dies with the master.
//!
//! The misbehaving FMUs are the oscillator test FMU behind a small C shim (compiled here with
//! `cc`): it forwards every FMI call to the real oscillator library (dlopen) and, for the
//! instance named `osc2`, crashes or hangs in fmi2DoStep from t = 0.5 s on, or crashes in
//! fmi2Instantiate.

mod common;
use common::*;
use fmi2::Model;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const SHIM: &str = r#"
#define _GNU_SOURCE
#include <dlfcn.h>
#include <sys/socket.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

static void *real;
static void *victim; /* the component of the instance named osc2 */

#ifdef REAL_LIB_BESIDE
/* the real library travels in the archive beside this one (binaries/linux64/real_oscillator.so),
   so that a sandboxed host, which reads only the unpack folder, can load it */
static const char *real_path(void) {
    static char p[4096];
    Dl_info i;
    if (!dladdr((void *)&real_path, &i) || !i.dli_fname) abort();
    snprintf(p, sizeof p, "%s", i.dli_fname);
    char *s = strrchr(p, '/');
    if (!s) abort();
    snprintf(s + 1, sizeof p - (size_t)(s + 1 - p), "real_oscillator.so");
    return p;
}
#define REAL_LIB real_path()
#endif

static void *sym(const char *name) {
    if (!real) real = dlopen(REAL_LIB, RTLD_NOW | RTLD_LOCAL);
    if (!real) abort();
    void *f = dlsym(real, name);
    if (!f) abort();
    return f;
}

/* A null pointer the compiler cannot see through (a literal null store is undefined
   behaviour, and the optimizer deletes the branch). */
static volatile int *volatile nowhere;

static void misbehave(void) {
#if MODE == 1
    *nowhere = 1;                     /* SIGSEGV */
#elif MODE == 2
    abort();                          /* SIGABRT */
#elif MODE == 3
    /* SIGBUS: touch a page mapped beyond the end of an (empty) file */
    FILE *f = tmpfile();
    volatile char *p = f ? mmap(NULL, 4096, PROT_READ, MAP_SHARED, fileno(f), 0) : MAP_FAILED;
    if (p != MAP_FAILED) (void)p[0];
    abort();
#elif MODE == 4
    for (;;) pause();                 /* hangs */
#endif
}

#define FWD(ret, name, params, args) \
    ret name params { static ret (*f) params; if (!f) f = (ret (*) params) sym(#name); return f args; }

typedef void *C;
FWD(const char *, fmi2GetTypesPlatform, (void), ())
FWD(const char *, fmi2GetVersion, (void), ())
FWD(int, fmi2SetDebugLogging, (C c, int on, size_t n, const char *const cat[]), (c, on, n, cat))
FWD(void, fmi2FreeInstance, (C c), (c))
FWD(int, fmi2SetupExperiment, (C c, int td, double tol, double t0, int sd, double t1), (c, td, tol, t0, sd, t1))
FWD(int, fmi2EnterInitializationMode, (C c), (c))
FWD(int, fmi2ExitInitializationMode, (C c), (c))
FWD(int, fmi2Terminate, (C c), (c))
FWD(int, fmi2Reset, (C c), (c))
FWD(int, fmi2GetReal, (C c, const unsigned *vr, size_t n, double *v), (c, vr, n, v))
FWD(int, fmi2GetInteger, (C c, const unsigned *vr, size_t n, int *v), (c, vr, n, v))
FWD(int, fmi2GetBoolean, (C c, const unsigned *vr, size_t n, int *v), (c, vr, n, v))
FWD(int, fmi2GetString, (C c, const unsigned *vr, size_t n, const char **v), (c, vr, n, v))
FWD(int, fmi2SetReal, (C c, const unsigned *vr, size_t n, const double *v), (c, vr, n, v))
FWD(int, fmi2SetInteger, (C c, const unsigned *vr, size_t n, const int *v), (c, vr, n, v))
FWD(int, fmi2SetBoolean, (C c, const unsigned *vr, size_t n, const int *v), (c, vr, n, v))
FWD(int, fmi2SetString, (C c, const unsigned *vr, size_t n, const char *const *v), (c, vr, n, v))
FWD(int, fmi2GetFMUstate, (C c, void **s), (c, s))
FWD(int, fmi2SetFMUstate, (C c, void *s), (c, s))
FWD(int, fmi2FreeFMUstate, (C c, void **s), (c, s))
FWD(int, fmi2SerializedFMUstateSize, (C c, void *s, size_t *n), (c, s, n))
FWD(int, fmi2SerializeFMUstate, (C c, void *s, char *b, size_t n), (c, s, b, n))
FWD(int, fmi2DeSerializeFMUstate, (C c, const char *b, size_t n, void **s), (c, b, n, s))
FWD(int, fmi2GetDirectionalDerivative, (C c, const unsigned *u, size_t nu, const unsigned *z, size_t nz, const double *dv, double *df), (c, u, nu, z, nz, dv, df))
FWD(int, fmi2SetRealInputDerivatives, (C c, const unsigned *vr, size_t n, const int *o, const double *v), (c, vr, n, o, v))
FWD(int, fmi2GetRealOutputDerivatives, (C c, const unsigned *vr, size_t n, const int *o, double *v), (c, vr, n, o, v))
FWD(int, fmi2CancelStep, (C c), (c))
FWD(int, fmi2GetStatus, (C c, int k, int *v), (c, k, v))
#if MODE == 7 || MODE == 9
int fmi2GetRealStatus(C c, int k, double *v) {
    static int (*f)(C, int, double *);
    if (!f) f = (int (*)(C, int, double *)) sym("fmi2GetRealStatus");
    if (c == victim && k == 2) { *v = 0.5; return 0; }
    return f(c, k, v);
}
#else
FWD(int, fmi2GetRealStatus, (C c, int k, double *v), (c, k, v))
#endif
FWD(int, fmi2GetIntegerStatus, (C c, int k, int *v), (c, k, v))
#if MODE == 7 || MODE == 9
/* the instance osc2 ends the simulation at t = 0.5 s as the Reference FMU Stair does: fmi2DoStep
   returns fmi2Discard, fmi2GetBooleanStatus(fmi2Terminated) says true (MODE 9: any instance, and
   it makes the step that ends at 0.5 s first, as Stair does) */
static int ended;
int fmi2GetBooleanStatus(C c, int k, int *v) {
    static int (*f)(C, int, int *);
    if (!f) f = (int (*)(C, int, int *)) sym("fmi2GetBooleanStatus");
    if (c == victim && k == 3) { *v = ended; return 0; }
    return f(c, k, v);
}
#else
FWD(int, fmi2GetBooleanStatus, (C c, int k, int *v), (c, k, v))
#endif
FWD(int, fmi2GetStringStatus, (C c, int k, const char **v), (c, k, v))

C fmi2Instantiate(const char *name, int type, const char *guid, const char *uri, const void *cb, int vis, int log) {
    static C (*f)(const char *, int, const char *, const char *, const void *, int, int);
    if (!f) f = (C (*)(const char *, int, const char *, const char *, const void *, int, int)) sym("fmi2Instantiate");
    int target = name && (strcmp(name, "osc2") == 0 || MODE == 9);
#if MODE == 5
    if (target) *nowhere = 1;         /* SIGSEGV while instantiating */
#endif
#if MODE == 6
    /* tries to leave its folder: a file in the user's space, and a network socket */
    { FILE *e = fopen(ESCAPE_PATH, "w"); if (e) { fputs("escaped", e); fclose(e); } }
    { int so = socket(AF_INET, SOCK_DGRAM, 0); if (so >= 0) abort(); }
#endif
    C c = f(name, type, guid, uri, cb, vis, log);
    if (target) victim = c;
    return c;
}

int fmi2DoStep(C c, double t, double h, int no_rollback) {
    static int (*f)(C, double, double, int);
    if (!f) f = (int (*)(C, double, double, int)) sym("fmi2DoStep");
#if MODE == 7
    if (c == victim && t >= 0.5 - 1e-9) { ended = 1; return 2; /* fmi2Discard */ }
#endif
#if MODE == 9
    if (c == victim && t + h >= 0.5 - 1e-9) { int r = f(c, t, h, no_rollback); if (r != 0) return r; ended = 1; return 2; }
#endif
#if MODE == 8
    /* from t = 0.5 s on, osc2 steps correctly but says fmi2Warning, without a log message */
    if (c == victim && t >= 0.5 - 1e-9) { int r = f(c, t, h, no_rollback); return r == 0 ? 1 : r; }
#endif
    if (c == victim && t >= 0.5 - 1e-9) misbehave();
    return f(c, t, h, no_rollback);
}
"#;

const SEGV: u32 = 1;
const ABORT: u32 = 2;
const BUS: u32 = 3;
const HANG: u32 = 4;
const SEGV_IN_INSTANTIATE: u32 = 5;
const ESCAPE: u32 = 6;
const TERMINATES: u32 = 7;
const WARNS: u32 = 8;
const ENDS_AFTER_ITS_STEP: u32 = 9;

/// The oscillator FMU whose binary is the shim in `mode` (0: well-behaved forwarding). None
/// when no C compiler is available.
fn shim_fmu(dir: &Path, mode: u32) -> Option<PathBuf> {
    let real = oscillator_library();
    build_shim(dir, &format!("shim{mode}"), mode, &[format!("-DREAL_LIB=\"{}\"", real.display())], &[])
}

/// Compiles the shim in `mode` with the extra `defines` and packages it as `<name>.fmu` with
/// the oscillator's description and the `extra` archive entries. None without a C compiler.
fn build_shim(dir: &Path, name: &str, mode: u32, defines: &[String], extra: &[(String, Vec<u8>)]) -> Option<PathBuf> {
    let src = dir.join(format!("{name}.c"));
    std::fs::write(&src, SHIM).unwrap();
    let lib = dir.join(format!("{name}.so"));
    let ok = Command::new("cc")
        .args(["-shared", "-fPIC", "-O1", "-o"])
        .arg(&lib)
        .arg(&src)
        .arg(format!("-DMODE={mode}"))
        .args(defines)
        .arg("-ldl")
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    if !ok {
        return None;
    }
    let md = oscillator::fmu::OscillatorFmu::model_description().to_xml();
    let out = dir.join(format!("{name}.fmu"));
    fmi2::package::write_fmu(&out, &md, &lib, "oscillator", &format!("<html><body>{name}</body></html>"), extra).unwrap();
    Some(out)
}

/// The two-oscillator system of tests/common with the given scheme and extrapolation order.
fn two_oscillators(fmu: &str, scheme: &str, extrapolation: u32) -> String {
    let s = two_oscillator_ssd(fmu, &[], &[]);
    let from = r#"scheme="gauss-seidel" order="osc1 osc2" extrapolation="0""#;
    assert!(s.contains(from));
    s.replace(from, &format!(r#"scheme="{scheme}" extrapolation="{extrapolation}""#))
}

struct Run {
    code: Option<i32>,
    stderr: String,
    seconds: f64,
}

fn cosim(args: &[&str]) -> Run {
    let t0 = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).args(args).env("COSIM_FMU_HOST", env!("CARGO_BIN_EXE_cosim-fmu-host")).output().unwrap();
    Run { code: out.status.code(), stderr: String::from_utf8_lossy(&out.stderr).into_owned(), seconds: t0.elapsed().as_secs_f64() }
}

/// A system over the shim FMU in `mode`, in a fresh directory.
fn shim_system(mode: u32) -> Option<(tempfile::TempDir, PathBuf)> {
    let dir = tempfile::tempdir().unwrap();
    let fmu = shim_fmu(dir.path(), mode)?;
    let ssd = dir.path().join("system.ssd");
    std::fs::write(&ssd, two_oscillators(fmu.file_name().unwrap().to_str().unwrap(), "gauss-seidel", 0)).unwrap();
    Some((dir, ssd))
}

/// What a failed isolated run must leave: exit code 1 within `max_seconds`, the message, and
/// the rows up to t = 0.5 s (51 rows) in results.csv with run.json saying where it failed.
fn assert_failed_run_kept_results(r: &Run, out: &Path, needles: &[&str], max_seconds: f64) {
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.seconds < max_seconds, "took {} s: {}", r.seconds, r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "missing '{n}' in: {}", r.stderr);
    }
    let (_, cols) = cosim::output::read_csv(&out.join("results.csv")).unwrap();
    assert_eq!(cols[0].len(), 51, "rows 0, 0.01, …, 0.5 are kept");
    assert!((cols[0].last().unwrap() - 0.5).abs() < 1e-12);
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "failed");
    assert_eq!(json["failed_at_time"], 0.5);
    assert_eq!(json["isolated"], serde_json::json!(["osc1", "osc2"]));
}

#[test]
fn segfault_in_do_step_is_an_error_that_keeps_the_results() {
    let Some((dir, ssd)) = shim_system(SEGV) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let out = dir.path().join("out");
    let r = cosim(&["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet", "--isolate"]);
    assert_failed_run_kept_results(&r, &out, &["osc2 crashed with SIGSEGV in fmi2DoStep at t = 0.5 s"], 30.0);
}

#[test]
fn abort_and_sigbus_are_named() {
    for (mode, sig) in [(ABORT, "SIGABRT"), (BUS, "SIGBUS")] {
        let Some((dir, ssd)) = shim_system(mode) else {
            eprintln!("no C compiler: skipped");
            return;
        };
        let out = dir.path().join("out");
        // only the crashing instance isolated: the other one runs in process
        let r = cosim(&["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet", "--isolate=osc2"]);
        assert_eq!(r.code, Some(1), "{}", r.stderr);
        assert!(r.stderr.contains(&format!("osc2 crashed with {sig} in fmi2DoStep at t = 0.5 s")), "{}", r.stderr);
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        assert_eq!(json["isolated"], serde_json::json!(["osc2"]));
        assert_eq!(json["rows"], 51);
    }
}

#[test]
fn hang_is_abandoned_after_the_step_timeout() {
    let Some((dir, ssd)) = shim_system(HANG) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let out = dir.path().join("out");
    let r = cosim(&["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet", "--isolate", "--step-timeout", "2"]);
    assert_failed_run_kept_results(&r, &out, &["osc2 did not return from fmi2DoStep within 2 s at t = 0.5 s", "killed"], 30.0);
    assert!(r.seconds >= 2.0, "gave up after {} s, before the timeout", r.seconds);
}

#[test]
fn crash_while_instantiating_is_named_by_check() {
    let Some((_dir, ssd)) = shim_system(SEGV_IN_INSTANTIATE) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let r = cosim(&["check", ssd.to_str().unwrap(), "--isolate"]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.stderr.contains("osc2 crashed with SIGSEGV in fmi2Instantiate"), "{}", r.stderr);
    assert!(r.stderr.contains("shim5.fmu"), "the FMU file is named: {}", r.stderr);
}

#[test]
fn step_timeout_needs_isolate_and_names_must_exist() {
    let Some((_dir, ssd)) = shim_system(0) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let r = cosim(&["run", ssd.to_str().unwrap(), "--step-timeout", "1"]);
    assert_eq!(r.code, Some(1));
    assert!(r.stderr.contains("--step-timeout needs --isolate"), "{}", r.stderr);
    let r = cosim(&["check", ssd.to_str().unwrap(), "--isolate=osc3"]);
    assert_eq!(r.code, Some(1));
    assert!(r.stderr.contains("--isolate names 'osc3', which is not an instance (instances: osc1, osc2)"), "{}", r.stderr);
    let r = cosim(&["check", ssd.to_str().unwrap(), "--isolate=osc1,osc2"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
}

/// Every scheme (Gauss–Seidel, Jacobi, iterated with state rollback; extrapolation 0–2, so
/// fmi2SetRealInputDerivatives too): the isolated run writes byte for byte the results of the
/// in-process run.
#[test]
fn isolated_results_are_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    oscillator_fmu(dir.path(), "oscillator.fmu", |s| s);
    for (scheme, p) in [("gauss-seidel", 0), ("gauss-seidel", 2), ("jacobi", 1), ("iterated", 1)] {
        let ssd = dir.path().join(format!("{scheme}-{p}.ssd"));
        std::fs::write(&ssd, two_oscillators("oscillator.fmu", scheme, p)).unwrap();
        let mut csv = Vec::new();
        for iso in [None, Some("--isolate"), Some("--isolate=osc2")] {
            let out = dir.path().join(format!("{scheme}-{p}-{}", iso.unwrap_or("in-process")));
            let mut args = vec!["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet", "--vars", "*"];
            args.extend(iso);
            let r = cosim(&args);
            assert_eq!(r.code, Some(0), "{scheme} {iso:?}: {}", r.stderr);
            csv.push(std::fs::read(out.join("results.csv")).unwrap());
        }
        assert!(csv[0].len() > 1000);
        assert!(csv[1] == csv[0], "{scheme}, extrapolation {p}: --isolate changed the results");
        assert!(csv[2] == csv[0], "{scheme}, extrapolation {p}: --isolate=osc2 changed the results");
    }
}

/// The children of process `pid` (from /proc).
fn children(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(p) = e.file_name().to_string_lossy().parse::<u32>() else { continue };
        if let Ok(stat) = std::fs::read_to_string(format!("/proc/{p}/stat")) {
            // pid (comm) state ppid …: comm may contain spaces, so split after the last ')'
            if let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) {
                if rest.split_whitespace().nth(1).and_then(|x| x.parse::<u32>().ok()) == Some(pid) {
                    out.push(p);
                }
            }
        }
    }
    out
}

fn alive(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat")).map(|s| !s.rsplit_once(')').map(|(_, r)| r.trim_start().starts_with('Z')).unwrap_or(true)).unwrap_or(false)
}

/// A host hung in fmi2DoStep dies when the master is killed (SIGKILL: no cleanup in the master).
#[test]
fn host_dies_with_the_master() {
    let Some((dir, ssd)) = shim_system(HANG) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let out = dir.path().join("out");
    let mut master = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet", "--isolate"])
        .env("COSIM_FMU_HOST", env!("CARGO_BIN_EXE_cosim-fmu-host"))
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // wait until the run hangs at t = 0.5 (its rows up to there are flushed only at the end,
    // so wait for the two hosts, then a moment)
    let t0 = Instant::now();
    let hosts = loop {
        let c = children(master.id());
        if c.len() == 2 || t0.elapsed() > Duration::from_secs(20) {
            break c;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(hosts.len(), 2, "the two hosts are running");
    std::thread::sleep(Duration::from_millis(500));
    assert!(master.try_wait().unwrap().is_none(), "the master hangs without --step-timeout");
    master.kill().unwrap();
    master.wait().unwrap();
    let t1 = Instant::now();
    while hosts.iter().any(|&h| alive(h)) && t1.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(hosts.iter().all(|&h| !alive(h)), "a host outlived the master");
}

/// Ctrl-C during a step that never returns: the first signal cannot stop the run (the step
/// does not end), the second quits at once, and the unpacked FMU is removed even so (issue:
/// unattended runs, "temp dirs are removed on every exit path, signals included").
#[test]
fn second_ctrl_c_during_a_hung_step_quits_and_removes_temp_dirs() {
    let Some((dir, ssd)) = shim_system(HANG) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut master = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet"])
        .env("TMPDIR", tmp.path())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while std::fs::read_dir(tmp.path()).unwrap().count() == 0 && t0.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(std::fs::read_dir(tmp.path()).unwrap().count() > 0, "the FMU is unpacked");
    // 50 steps of 10 ms to the hang at t = 0.5 s take far less than this
    std::thread::sleep(Duration::from_millis(700));
    let pid = master.id().to_string();
    let int = || assert!(Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    int();
    std::thread::sleep(Duration::from_millis(300));
    assert!(master.try_wait().unwrap().is_none(), "a hung step does not end at the first Ctrl-C");
    int();
    let t1 = Instant::now();
    let status = loop {
        if let Some(s) = master.try_wait().unwrap() {
            break s;
        }
        assert!(t1.elapsed() < Duration::from_secs(5), "the second Ctrl-C did not quit");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(status.code(), Some(130));
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().flatten().map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "temp dirs left: {left:?}");
}

/// The shim in ESCAPE mode, carrying the real oscillator library inside the archive (a sandboxed
/// host reads nothing outside the unpack folder); at fmi2Instantiate it writes `escape` and
/// opens a UDP socket, and aborts if the socket opened.
fn escaping_fmu(dir: &Path, escape: &Path) -> Option<PathBuf> {
    let real = std::fs::read(oscillator_library()).unwrap();
    let extra = vec![(format!("binaries/{}/real_oscillator.so", fmi2::package::platform_folder()), real)];
    build_shim(dir, "escape", ESCAPE, &["-DREAL_LIB_BESIDE".to_string(), format!("-DESCAPE_PATH=\"{}\"", escape.display())], &extra)
}

/// The sandbox (issue: hostile input, deliverable 4): an FMU that tries to write into the
/// user's space and to open a socket is stopped by `--sandbox`, and the run still succeeds;
/// without the sandbox the same FMU escapes (so the test can tell the two apart).
#[test]
fn sandboxed_fmu_cannot_write_outside_its_folder_or_open_a_socket() {
    if cosim::sandbox::landlock_abi() < 1 {
        eprintln!("no Landlock in this kernel: skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let home_like = tempfile::tempdir().unwrap();
    let escape = home_like.path().join("escaped.txt");
    let Some(fmu) = escaping_fmu(dir.path(), &escape) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let ssd = dir.path().join("sys.ssd");
    std::fs::write(&ssd, two_oscillators(fmu.file_name().unwrap().to_str().unwrap(), "gauss-seidel", 0)).unwrap();
    let run = |extra: &[&str], out: &str| {
        let mut a = vec!["run", ssd.to_str().unwrap(), "--quiet", "--stop", "0.2", "--output"];
        let o = dir.path().join(out);
        a.push(o.to_str().unwrap());
        a.extend_from_slice(extra);
        let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(&a).output().unwrap();
        (r.status.code(), String::from_utf8_lossy(&r.stderr).into_owned(), o)
    };
    let (code, err, out) = run(&["--sandbox"], "sandboxed");
    assert_eq!(code, Some(0), "{err}");
    assert!(!escape.exists(), "the sandboxed FMU wrote {}", escape.display());
    assert!(out.join("results.csv").is_file());
    // the same FMU isolated but not sandboxed: it writes the file, opens the socket and aborts
    let (code, err, _) = run(&["--isolate"], "free");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("SIGABRT") && err.contains("fmi2Instantiate"), "{err}");
    assert!(escape.exists(), "without the sandbox the FMU should have escaped: the test would prove nothing");
}

/// Issue "portable everywhere": an FMU that ends the simulation itself (fmi2DoStep returns
/// fmi2Discard and fmi2GetBooleanStatus(fmi2Terminated) is true, as the Reference FMU Stair does)
/// used to make `cosim` exit 1; the run now ends there cleanly: exit 0, rows kept up to the last
/// successful time, run.json "terminated by FMU".
#[test]
fn fmu_that_terminates_ends_the_run_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let Some(fmu) = shim_fmu(dir.path(), TERMINATES) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let ssd = dir.path().join("sys.ssd");
    std::fs::write(&ssd, two_oscillators(fmu.file_name().unwrap().to_str().unwrap(), "gauss-seidel", 0)).unwrap();
    let out = dir.path().join("o");
    let r = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["run", ssd.to_str().unwrap(), "--quiet", "--output", out.to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(0), "{err}");
    assert!(err.contains("ended the simulation at t = 0.5 s"), "{err}");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj["status"], "terminated by FMU 'osc2' at t = 0.5 s");
    assert_eq!(rj["terminated"]["time"], 0.5);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let last_t: f64 = csv.lines().last().unwrap().split(',').next().unwrap().parse().unwrap();
    assert!((last_t - 0.5).abs() < 1e-12, "last row at {last_t}");
}

/// Regression (issue 8, "Stair ends like it does in FMPy"): an FMU run alone that makes its last
/// step and then ends the simulation (fmi2Discard, fmi2Terminated, last successful time = the end
/// of that step), as the Reference FMU Stair does at 9 s, ended the run with its last row one step
/// early (Stair: 8.8 s, counter 9, where FMPy records 9 s, counter 10). The row at the end of the
/// step is now recorded, and it is the state a plain run has there.
#[test]
fn an_fmu_alone_that_ends_after_its_step_keeps_the_row_of_that_step() {
    let dir = tempfile::tempdir().unwrap();
    let Some(fmu) = shim_fmu(dir.path(), ENDS_AFTER_ITS_STEP) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let run = |fmu: &Path, out: &Path, stop: &str| {
        let r = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(["run", fmu.to_str().unwrap(), "--set", "oscillator.x0=1", "--step", "0.01", "--stop", stop, "--quiet", "--output", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
        let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
        csv.lines().last().unwrap().to_string()
    };
    let ended = run(&fmu, &dir.path().join("ended"), "1");
    let plain = run(&oscillator_fmu(dir.path(), "oscillator.fmu", |s| s), &dir.path().join("plain"), "0.5");
    let t: f64 = ended.split(',').next().unwrap().parse().unwrap();
    assert!((t - 0.5).abs() < 1e-12, "last row at {t}: {ended}");
    assert_eq!(ended, plain, "the last row is not the state at 0.5 s");
    let x: f64 = ended.split(',').nth(3).unwrap().parse().unwrap();
    assert!((x - 0.5f64.cos()).abs() < 1e-12, "x(0.5 s) = {x}, not cos(0.5): the oscillator did not make the step");
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("ended").join("run.json")).unwrap()).unwrap();
    assert!(rj["status"].as_str().unwrap().starts_with("terminated by FMU"), "{}", rj["status"]);
    assert_eq!(rj["terminated"]["time"], 0.5);
}

/// fmi2Warning is passed on, not swallowed (issues "portable everywhere" and "the master as a
/// library": "Warning becomes Ok"): an FMU whose fmi2DoStep returns fmi2Warning from t = 0.5 s
/// on (without a log message) runs to the end with exit 0 and the same results as without the
/// warnings, and run.json counts one warning per step from 0.5 s to the stop time, (2 − 0.5)/0.01
/// = 150, with the first one named; stderr says so once.
#[test]
fn fmu_warnings_are_counted_in_run_json_and_reported() {
    let Some((dir, ssd)) = shim_system(WARNS) else {
        eprintln!("no C compiler: skipped");
        return;
    };
    let out = dir.path().join("out");
    let r = cosim(&["run", ssd.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let rj: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let w = rj["fmu_warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0]["instance"], "osc2");
    assert_eq!(w[0]["calls_returning_warning"].as_u64(), Some(((2.0 - 0.5) / 0.01f64).round() as u64));
    assert!(w[0]["first"].as_str().unwrap().contains("fmi2DoStep"), "{w:?}");
    assert_eq!(r.stderr.lines().filter(|l| l.contains("call(s) returned fmi2Warning")).count(), 1, "{}", r.stderr);
    // the same system without the warnings gives the same numbers
    let (dir0, ssd0) = shim_system(0).unwrap();
    let out0 = dir0.path().join("out");
    assert_eq!(cosim(&["run", ssd0.to_str().unwrap(), "-o", out0.to_str().unwrap(), "--quiet"]).code, Some(0));
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), std::fs::read(out0.join("results.csv")).unwrap());
    let rj0: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out0.join("run.json")).unwrap()).unwrap();
    assert_eq!(rj0["fmu_warnings"].as_array().unwrap().len(), 0);
}
