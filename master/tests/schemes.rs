//! Coupling schemes on the two-oscillator system (tests/common), whose exact solution is the
//! matrix exponential of the monolithic 5-state linear system.
//!
//! Expected global orders (communication step h, smooth solution, stable regime):
//! - explicit schemes hold or extrapolate the coupling signal u over each step; an error
//!   δu(s) = O(h^(p+1)) of the input polynomial of degree p gives a local state error
//!   ∫ e^{A(h−s)} B δu ds = O(h^(p+2)) and a global error O(h^(p+1)) when the FMU uses the
//!   polynomial (input derivatives): p = 0 → 1, p = 1 → 2, p = 2 → 3;
//! - a zero-order hold of the polynomial's mean (FMU without input derivatives) removes the
//!   O(h) term of ∫δu, but the first moment ∫(h−s)·δu keeps an O(h³) local error: order 2 at
//!   best for p ≥ 1;
//! - the iterated scheme converges to the fixed point in which the interface is the
//!   interpolating polynomial through the converged end values: order 2 with p = 1,
//!   order 3 with p = 2 (quadratic through t_n−1, t_n, t_n+1).
//!
//! The start-up steps lack history (p falls to 0, then 1); because the test system starts from
//! rest in equilibrium for body 1, the exchanged signals start with zero slope and the start-up
//! error is O(h³), which does not spoil order 3.
//!
//! The measured order is the least-squares log–log slope over h = 0.04 … 0.005 (asymptotic
//! regime: ω_max·h ≤ 0.08); ±0.25 allows for the pre-asymptotic curvature of the error
//! constant at the coarsest step.

mod common;
use common::*;
use cosim::algorithm::*;

const HS: [f64; 4] = [0.04, 0.02, 0.01, 0.005];
const T: f64 = 10.0;

fn order_of(scheme: Scheme, p: u32, interpolate: bool) -> (f64, Vec<f64>) {
    let errs: Vec<f64> = HS.iter().map(|&h| run_inproc(scheme.clone(), p, h, T, interpolate).0).collect();
    (loglog_slope(&HS, &errs), errs)
}

fn gs() -> Scheme {
    Scheme::GaussSeidel { order: vec![] }
}

fn iterated(acc: Acceleration) -> Scheme {
    Scheme::Iterated { rel_tol: 1e-12, max_iter: 50, acceleration: acc }
}

fn assert_order(name: &str, got: (f64, Vec<f64>), expected: f64) {
    let (slope, errs) = got;
    assert!((slope - expected).abs() < 0.25, "{name}: measured order {slope:.3} (errors {errs:?}), expected {expected}");
    // and it converges: the finest error is much smaller than the coarsest
    assert!(errs[3] < errs[0] / 4.0, "{name}: no convergence {errs:?}");
}

#[test]
fn jacobi_orders() {
    assert_order("jacobi p0", order_of(Scheme::Jacobi, 0, true), 1.0);
    assert_order("jacobi p1", order_of(Scheme::Jacobi, 1, true), 2.0);
    assert_order("jacobi p2", order_of(Scheme::Jacobi, 2, true), 3.0);
}

#[test]
fn gauss_seidel_orders() {
    assert_order("gs p0", order_of(gs(), 0, true), 1.0);
    assert_order("gs p1", order_of(gs(), 1, true), 2.0);
    assert_order("gs p2", order_of(gs(), 2, true), 3.0);
}

/// Without input derivatives the held mean of a degree-1 polynomial gives order 2.
#[test]
fn zero_order_hold_of_the_mean_is_second_order() {
    assert_order("gs p1 zoh", order_of(gs(), 1, false), 2.0);
    assert_order("jacobi p1 zoh", order_of(Scheme::Jacobi, 1, false), 2.0);
}

#[test]
fn iterated_orders_and_accelerators_agree() {
    assert_order("iterated p1", order_of(iterated(Acceleration::None), 1, true), 2.0);
    assert_order("iterated p2", order_of(iterated(Acceleration::IqnIls), 2, true), 3.0);
    // All accelerations converge to the same fixed point: their results differ by the
    // iteration tolerance (1e-12 relative to values of order 1) times the error growth over
    // the run, far below the discretisation error (≈1e-5 at h = 0.01).
    let h = 0.01;
    let (e0, s0) = run_inproc(iterated(Acceleration::None), 1, h, T, true);
    let (e1, s1) = run_inproc(iterated(Acceleration::Aitken), 1, h, T, true);
    let (e2, s2) = run_inproc(iterated(Acceleration::IqnIls), 1, h, T, true);
    assert!((e0 - e1).abs() < 1e-9 * e0.max(1e-300) + 1e-10 && (e0 - e2).abs() < 1e-10, "{e0} {e1} {e2}");
    for s in [&s0, &s1, &s2] {
        assert_eq!(s.steps_not_converged, 0);
        assert!(s.iterations_mean >= 2.0);
    }
    // IQN-ILS on a linear interface with n = 2 unknowns: after n + 1 evaluations the secant
    // model holds n independent differences and is exact, so evaluation n + 2 = 4 meets the
    // tolerance (one more allowed for round-off near 1e-12).
    assert!(s2.iterations_max <= 5, "iqn max iterations {}", s2.iterations_max);
    assert!(s2.iterations_mean <= s0.iterations_mean, "iqn {} picard {}", s2.iterations_mean, s0.iterations_mean);
}

/// The iterated scheme with p = 1 is much closer to the monolithic solution than the
/// explicit first-order scheme at the same step.
#[test]
fn iterated_beats_explicit_gauss_seidel() {
    let (e_gs, _) = run_inproc(gs(), 0, 0.01, T, true);
    let (e_it, _) = run_inproc(iterated(Acceleration::IqnIls), 1, 0.01, T, true);
    assert!(e_it < e_gs / 10.0, "iterated {e_it} vs gs {e_gs}");
}

/// Time is start + n·h: with h = 0.1 over [0, 1000] the last communication point is exactly
/// 1000 (an accumulated sum of 0.1 would be off by ≈1e-10).
#[test]
fn time_is_not_accumulated() {
    let slaves: Vec<Box<dyn Slave>> = vec![Box::new(InProc::new("a", true))];
    let mut c = Coupling { slaves, links: vec![], parameter_links: vec![] };
    c.initialize(0.0, Some(1000.0), &[]).unwrap();
    let cfg = RunConfig { scheme: Scheme::Jacobi, extrapolation: 0, start: 0.0, stop: 1000.0, step: 0.1 };
    let mut times = Vec::new();
    let (stats, r) = c.run(&cfg, &mut |i, _| { times.push(i.time); Ok(()) });
    r.unwrap();
    assert_eq!(stats.steps, 10_000);
    assert_eq!(*times.last().unwrap(), 1000.0);
    assert_eq!(times[5000], 500.0);
}
