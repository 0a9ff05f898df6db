//! The iterated (strongly coupled) scheme: every step is repeated with FMU-state rollback until
//! the exchanged values agree with the guess they were computed from, to a relative tolerance
//! of their nominal magnitude. The first guess extrapolates the history to t_n+1; later guesses
//! come from plain fixed-point iteration, Aitken relaxation or IQN-ILS.

use super::{Acceleration, Aitken, Algorithm, InputPlan, IqnIls, RunError, SlaveError, StepContext, StepOutcome};

/// The iterated scheme.
pub struct Iterated {
    rel_tol: f64,
    max_iter: u32,
    acceleration: Acceleration,
    plan: InputPlan,
    nominal: Vec<f64>,
    guess: Vec<f64>,
    xs: Vec<f64>,
    hs: Vec<f64>,
}

impl Iterated {
    pub fn new(rel_tol: f64, max_iter: u32, acceleration: Acceleration) -> Self {
        Iterated { rel_tol, max_iter, acceleration, plan: InputPlan::default(), nominal: vec![], guess: vec![], xs: vec![], hs: vec![] }
    }
}

impl Algorithm for Iterated {
    fn label(&self) -> String {
        match self.acceleration {
            Acceleration::None => "iterated".into(),
            Acceleration::Aitken => "iterated-aitken".into(),
            Acceleration::IqnIls => "iterated-iqn-ils".into(),
        }
    }

    fn iterates(&self) -> bool {
        true
    }

    fn prepare(&mut self, cx: &mut StepContext<'_, '_>) -> Result<(), RunError> {
        for i in 0..cx.n_slaves() {
            if !cx.capabilities(i).can_get_and_set_state {
                return Err(RunError::Config(format!(
                    "the iterated scheme needs fmi2Get/SetFMUstate, which instance '{}' does not support (canGetAndSetFMUstate=false); use --scheme gauss-seidel or jacobi",
                    cx.slave_name(i)
                )));
            }
        }
        let all = 0..cx.links().len();
        self.plan = cx.input_plan(all, cx.extrapolation().max(1), |_| true);
        let ns = cx.n_outputs();
        (self.nominal, self.guess, self.xs, self.hs) = (vec![0.0; ns], vec![0.0; ns], vec![0.0; ns], vec![0.0; ns]);
        Ok(())
    }

    fn step(&mut self, cx: &mut StepContext<'_, '_>, t_n: f64, h: f64, t_next: f64) -> Result<StepOutcome, SlaveError> {
        let n_slaves = cx.n_slaves();
        for i in 0..n_slaves {
            cx.save_state(i)?;
        }
        let p = cx.extrapolation();
        let q = p.max(1);
        let ns = self.guess.len();
        // guess: extrapolation to t_n+1 (scaled by the nominal values)
        for k in 0..ns {
            self.nominal[k] = cx.nominal(k).max(1e-300);
            let c = cx.polynomial(k, p, t_n);
            self.guess[k] = c[0] + c[1] * h + c[2] * h * h;
        }
        let mut aitken = Aitken::new(1.0);
        let mut iqn = IqnIls::new();
        let mut converged = false;
        let mut k = 0u32;
        loop {
            k += 1;
            cx.apply_inputs_guess(&mut self.plan, q, t_n, h, t_next, &self.guess)?;
            for i in 0..n_slaves {
                cx.do_step(i, t_n, h, false)?;
            }
            cx.read_outputs(None)?;
            let y = cx.outputs();
            let ok = y.iter().zip(&self.guess).zip(&self.nominal).all(|((a, g), nom)| (a - g).abs() <= self.rel_tol * nom);
            if ok || ns == 0 {
                converged = true;
                break;
            }
            if k >= self.max_iter {
                break;
            }
            // next guess in scaled variables
            for j in 0..ns {
                self.xs[j] = self.guess[j] / self.nominal[j];
                self.hs[j] = y[j] / self.nominal[j];
            }
            match self.acceleration {
                Acceleration::None => {
                    for j in 0..ns {
                        self.guess[j] = self.hs[j] * self.nominal[j];
                    }
                }
                Acceleration::Aitken | Acceleration::IqnIls => {
                    let next = if self.acceleration == Acceleration::Aitken { aitken.next(&self.xs, &self.hs) } else { iqn.next(&self.xs, &self.hs) };
                    for j in 0..ns {
                        self.guess[j] = next[j] * self.nominal[j];
                    }
                }
            }
            for i in 0..n_slaves {
                cx.restore_state(i)?;
            }
        }
        Ok(StepOutcome { iterations: k, converged })
    }
}
