//! The Dormand–Prince 5(4) pair (Dormand & Prince 1980, the coefficients of Hairer, Nørsett &
//! Wanner, Solving ODE I, table 5.2) on fixed-size states, with its step-size controller and the
//! location of a discrete switch inside a step by bisection on the step length. The tensioner
//! ([`super::tensioner`]) drives it; nothing here knows the physics.

/// One Dormand–Prince step of `f` from (t, x) over h: the 5th-order solution, the embedded error
/// estimate (5th minus 4th order) and the last stage f(t + h, x_new), which is the first stage of
/// the next step (first-same-as-last). `k1_known` is that first stage when the caller has it;
/// `evals` counts the evaluations of `f`.
pub fn step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    x: &[f64; N],
    h: f64,
    k1_known: Option<&[f64; N]>,
    evals: &mut u64,
) -> ([f64; N], [f64; N], [f64; N]) {
    const C2: f64 = 1.0 / 5.0;
    const C3: f64 = 3.0 / 10.0;
    const C4: f64 = 4.0 / 5.0;
    const C5: f64 = 8.0 / 9.0;
    const A21: f64 = 1.0 / 5.0;
    const A31: f64 = 3.0 / 40.0;
    const A32: f64 = 9.0 / 40.0;
    const A41: f64 = 44.0 / 45.0;
    const A42: f64 = -56.0 / 15.0;
    const A43: f64 = 32.0 / 9.0;
    const A51: f64 = 19372.0 / 6561.0;
    const A52: f64 = -25360.0 / 2187.0;
    const A53: f64 = 64448.0 / 6561.0;
    const A54: f64 = -212.0 / 729.0;
    const A61: f64 = 9017.0 / 3168.0;
    const A62: f64 = -355.0 / 33.0;
    const A63: f64 = 46732.0 / 5247.0;
    const A64: f64 = 49.0 / 176.0;
    const A65: f64 = -5103.0 / 18656.0;
    const B1: f64 = 35.0 / 384.0;
    const B3: f64 = 500.0 / 1113.0;
    const B4: f64 = 125.0 / 192.0;
    const B5: f64 = -2187.0 / 6784.0;
    const B6: f64 = 11.0 / 84.0;
    const E1: f64 = 71.0 / 57600.0;
    const E3: f64 = -71.0 / 16695.0;
    const E4: f64 = 71.0 / 1920.0;
    const E5: f64 = -17253.0 / 339200.0;
    const E6: f64 = 22.0 / 525.0;
    const E7: f64 = -1.0 / 40.0;

    let comb = |ks: &[(&[f64; N], f64)]| -> [f64; N] {
        let mut out = *x;
        for i in 0..N {
            let mut s = 0.0;
            for (k, a) in ks {
                s += a * k[i];
            }
            out[i] += h * s;
        }
        out
    };
    let k1 = match k1_known {
        Some(k) => *k,
        None => {
            *evals += 1;
            f(t, x)
        }
    };
    let k2 = f(t + C2 * h, &comb(&[(&k1, A21)]));
    let k3 = f(t + C3 * h, &comb(&[(&k1, A31), (&k2, A32)]));
    let k4 = f(t + C4 * h, &comb(&[(&k1, A41), (&k2, A42), (&k3, A43)]));
    let k5 = f(t + C5 * h, &comb(&[(&k1, A51), (&k2, A52), (&k3, A53), (&k4, A54)]));
    let k6 = f(t + h, &comb(&[(&k1, A61), (&k2, A62), (&k3, A63), (&k4, A64), (&k5, A65)]));
    let xn = comb(&[(&k1, B1), (&k3, B3), (&k4, B4), (&k5, B5), (&k6, B6)]);
    let k7 = f(t + h, &xn);
    *evals += 6;
    let mut err = [0.0; N];
    for i in 0..N {
        err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
    }
    (xn, err, k7)
}

/// The factor on a rejected step for the scaled error norm `en` > 1 (0.1 for a non-finite one).
pub fn reject_factor(en: f64) -> f64 {
    if en.is_finite() {
        (0.9 * en.powf(-0.2)).max(0.1)
    } else {
        0.1
    }
}

/// The factor on the next step after an accepted one with scaled error norm `en` ≤ 1, in [0.2, 5].
pub fn accept_factor(en: f64) -> f64 {
    if en > 0.0 {
        (0.9 * en.powf(-0.2)).clamp(0.2, 5.0)
    } else {
        5.0
    }
}

/// The first instant in (0, hh] at which `changed` becomes true along the step, by bisection on the
/// step length down to `tol`: `step(len)` is the state after a step of length `len` from the
/// start, `changed` holds at `x_end = step(hh)`. Returns the state at the upper end of the final
/// bracket and its length (the switch has happened there).
pub fn locate_switch<const N: usize>(hh: f64, x_end: [f64; N], tol: f64, mut step: impl FnMut(f64) -> [f64; N], mut changed: impl FnMut(&[f64; N]) -> bool) -> ([f64; N], f64) {
    let (mut lo, mut hi) = (0.0, hh);
    let mut x_hi = x_end;
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        let xm = step(mid);
        if changed(&xm) {
            hi = mid;
            x_hi = xm;
        } else {
            lo = mid;
        }
    }
    (x_hi, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = λ·y and the harmonic oscillator: one step's error falls as h⁵ (local order 5) and the
    /// error estimate as h⁵ too, within a factor of the exact local error.
    #[test]
    fn a_step_is_fifth_order_and_its_error_estimate_fits() {
        let mut evals = 0;
        let mut f = |_t: f64, x: &[f64; 2]| [x[1], -x[0]];
        let local = |h: f64, evals: &mut u64, f: &mut dyn FnMut(f64, &[f64; 2]) -> [f64; 2]| {
            let mut g = |t: f64, x: &[f64; 2]| f(t, x);
            let (xn, err, _) = step(&mut g, 0.0, &[1.0, 0.0], h, None, evals);
            ((xn[0] - h.cos()).abs().max((xn[1] + h.sin()).abs()), err[0].abs().max(err[1].abs()))
        };
        let (e1, est1) = local(0.2, &mut evals, &mut f);
        let (e2, est2) = local(0.1, &mut evals, &mut f);
        let order = (e1 / e2).log2();
        assert!((5.5..6.5).contains(&order), "local error order {order} (e = {e1:e}, {e2:e})");
        assert!(est1 > e1 && est1 < 1e3 * e1, "estimate {est1:e} for error {e1:e}");
        assert!(est2 > 0.0);
        assert_eq!(evals, 14, "7 evaluations per step without a known first stage");
    }

    /// First-same-as-last: the returned last stage is f at the new state, and handing it back
    /// saves one evaluation with the very same result.
    #[test]
    fn the_last_stage_is_the_next_first_stage() {
        let mut f = |t: f64, x: &[f64; 1]| [-2.0 * x[0] + t];
        let mut evals = 0;
        let (x1, _, k7) = step(&mut f, 0.0, &[1.0], 0.05, None, &mut evals);
        assert_eq!(k7, f(0.05, &x1));
        let (a, _, _) = step(&mut f, 0.05, &x1, 0.05, None, &mut evals);
        let before = evals;
        let (b, _, _) = step(&mut f, 0.05, &x1, 0.05, Some(&k7), &mut evals);
        assert_eq!(a, b);
        assert_eq!(evals - before, 6);
    }

    #[test]
    fn controller_factors_stay_in_their_bounds() {
        assert_eq!(accept_factor(0.0), 5.0);
        assert_eq!(accept_factor(1.0), 0.9);
        assert_eq!(accept_factor(1e-12), 5.0);
        assert_eq!(reject_factor(f64::INFINITY), 0.1);
        assert_eq!(reject_factor(1e9), 0.1);
        assert!(reject_factor(2.0) < 0.9);
    }

    /// x' = 1 from 0: the switch "x > 0.3" over a step of 1 is located at 0.3 to the tolerance.
    #[test]
    fn a_switch_is_located_to_the_tolerance() {
        let mut evals = 0;
        let mut f = |_t: f64, _x: &[f64; 1]| [1.0];
        let mut advance = |len: f64| step(&mut f, 0.0, &[0.0], len, None, &mut evals).0;
        let x_end = advance(1.0);
        let (x, at) = locate_switch(1.0, x_end, 1e-12, &mut advance, |x| x[0] > 0.3);
        assert!((at - 0.3).abs() < 2e-12, "{at}");
        assert!(x[0] > 0.3);
    }
}
