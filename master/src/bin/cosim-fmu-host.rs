//! `cosim-fmu-host`: serves one FMU instance to the `cosim` master in a child process
//! (`cosim run --isolate`); see `cosim::isolate`. Not meant to be started by hand.

fn main() {
    std::process::exit(cosim::isolate::host_main());
}
