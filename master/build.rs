//! Builds the C shim for the variadic FMI 2.0 logger callback (see src/logger.c).
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new().file("src/logger.c").warnings(true).compile("cosim_logger");
}
