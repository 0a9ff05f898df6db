//! Gauss–Seidel: the slaves step one after another; a slave that steps later in the order sees
//! the new outputs (at t_n+1) of those before it, the others at t_n.

use super::{dependency_order, Algorithm, InputPlan, RunError, SlaveError, StepContext, StepOutcome};

/// The Gauss–Seidel scheme. `order` lists instance indices; an empty order means the
/// dependency order ([`dependency_order`]), and instances it leaves out follow in system order.
pub struct GaussSeidel {
    order: Vec<usize>,
    plans: Vec<(usize, InputPlan)>,
}

impl GaussSeidel {
    pub fn new(order: Vec<usize>) -> Self {
        GaussSeidel { order, plans: Vec::new() }
    }
}

impl Algorithm for GaussSeidel {
    fn label(&self) -> String {
        "gauss-seidel".into()
    }

    fn prepare(&mut self, cx: &mut StepContext<'_, '_>) -> Result<(), RunError> {
        let n = cx.n_slaves();
        let order = if self.order.is_empty() {
            dependency_order(n, cx.links())
        } else {
            let mut seen = vec![false; n];
            for &i in &self.order {
                if i >= n || seen[i] {
                    return Err(RunError::Config(format!("Gauss–Seidel order {:?} is not a permutation of the instances", self.order)));
                }
                seen[i] = true;
            }
            let mut o = self.order.clone();
            o.extend((0..n).filter(|i| !seen[*i]));
            o
        };
        let mut pos = vec![0usize; n];
        for (k, &i) in order.iter().enumerate() {
            pos[i] = k;
        }
        let p = cx.extrapolation();
        self.plans.clear();
        for &i in &order {
            let links = cx.links();
            let which: Vec<usize> = (0..links.len()).filter(|&li| links[li].to.slave == i).collect();
            let plan = cx.input_plan(which.into_iter(), p, |l| pos[l.from.slave] < pos[i]);
            self.plans.push((i, plan));
        }
        Ok(())
    }

    fn step(&mut self, cx: &mut StepContext<'_, '_>, t_n: f64, h: f64, t_next: f64) -> Result<StepOutcome, SlaveError> {
        let p = cx.extrapolation();
        for (i, plan) in self.plans.iter_mut() {
            let i = *i;
            cx.apply_inputs(plan, p, t_n, h, Some(t_next))?;
            cx.do_step(i, t_n, h, true)?;
            cx.read_outputs(Some(i))?;
        }
        Ok(StepOutcome::explicit())
    }
}
