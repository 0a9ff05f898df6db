// Shared by the seeded campaigns: tests/support/fmi_random_calls.rs and master/tests/readers_proptest.rs.

/// `COSIM_FUZZ_SCALE=N` multiplies the fixed budget (calls or cases) for a longer campaign
/// run by hand; CI runs the default of 1.
fn fuzz_scale() -> u32 {
    std::env::var("COSIM_FUZZ_SCALE").ok().and_then(|s| s.parse().ok()).filter(|&n| n >= 1).unwrap_or(1)
}
