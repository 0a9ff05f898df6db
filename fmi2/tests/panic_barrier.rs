//! Regression test for "a panic's backtrace from inside an FMU is printed to the host's
//! stderr": a panic inside the export layer's barrier reaches the host once, through the
//! logger, as one line with its location; nothing is printed to stderr. Panics outside a barrier
//! still reach the previous hook.
//!
//! The stderr of a process is what is checked, so the test re-runs this test binary with one
//! ignored helper test selected and reads the child's stderr.

use std::process::Command;

#[test]
#[ignore = "run by panic_inside_fmu_prints_no_backtrace_to_host_stderr in a child process"]
fn child_panics_inside_barrier() {
    let r = fmi2::export::barrier(|| -> u32 { panic!("boom in the model") });
    let msg = r.expect_err("the panic must be caught");
    assert!(msg.contains("boom in the model") && msg.contains("panic_barrier.rs:"), "{msg}");
    // a second, nested barrier and a panic with a String payload
    let r = fmi2::export::barrier(|| fmi2::export::barrier(|| -> () { panic!("{}", String::from("inner")) }));
    assert!(r.unwrap().unwrap_err().contains("inner"));
    println!("CHILD-OK {msg}");
}

#[test]
#[ignore = "run by panic_outside_barrier_still_reaches_the_previous_hook in a child process"]
fn child_panics_outside_barrier() {
    let _ = fmi2::export::barrier(|| 1);
    panic!("outside any barrier");
}

fn run_child(name: &str) -> (bool, String, String) {
    let out = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", name, "--ignored", "--nocapture", "--test-threads", "1"])
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn panic_inside_fmu_prints_no_backtrace_to_host_stderr() {
    let (ok, stdout, stderr) = run_child("child_panics_inside_barrier");
    assert!(ok && stdout.contains("CHILD-OK"), "{stdout}\n{stderr}");
    assert!(!stderr.contains("panicked") && !stderr.contains("stack backtrace") && !stderr.contains("boom"), "stderr: {stderr}");
}

#[test]
fn panic_outside_barrier_still_reaches_the_previous_hook() {
    let (ok, stdout, stderr) = run_child("child_panics_outside_barrier");
    assert!(!ok);
    assert!(stderr.contains("outside any barrier") || stdout.contains("outside any barrier"), "{stdout}\n{stderr}");
}
