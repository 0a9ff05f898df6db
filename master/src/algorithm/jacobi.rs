//! Jacobi: every slave steps from t_n with inputs from the values at t_n (extrapolated with the
//! chosen order); no slave sees another's new outputs within a step.

use super::{Algorithm, InputPlan, RunError, SlaveError, StepContext, StepOutcome};

/// The Jacobi scheme.
#[derive(Default)]
pub struct Jacobi {
    plan: InputPlan,
}

impl Algorithm for Jacobi {
    fn label(&self) -> String {
        "jacobi".into()
    }

    fn prepare(&mut self, cx: &mut StepContext<'_, '_>) -> Result<(), RunError> {
        let all = 0..cx.links().len();
        self.plan = cx.input_plan(all, cx.extrapolation(), |_| false);
        Ok(())
    }

    fn step(&mut self, cx: &mut StepContext<'_, '_>, t_n: f64, h: f64, _t_next: f64) -> Result<StepOutcome, SlaveError> {
        let p = cx.extrapolation();
        cx.apply_inputs(&mut self.plan, p, t_n, h, None)?;
        for i in 0..cx.n_slaves() {
            cx.do_step(i, t_n, h, true)?;
        }
        cx.read_outputs(None)?;
        Ok(StepOutcome::explicit())
    }
}
