//! The drones' best spacing against the optimal turret, as a linear programme.
//!
//! Label the drones by their sorted offsets `0 <= phi_1 <= ... <= phi_n <= 2 pi`
//! (drones are interchangeable, so fixing this order loses nothing: every
//! placement is one point of this region). By [`super::exact`] the optimal
//! turret's length is the minimum over a finite family of `2n` turn-at-most-
//! once plans, each linear in `phi`:
//!
//! * go CW only to `phi_1`: `2 pi - phi_1`; go CCW only to `phi_n`: `phi_n`;
//! * for each inner gap `k = 1..n-1` (`b = phi_k`, `a = 2 pi - phi_{k+1}`):
//!   CCW first `2b + a`, CW first `b + 2a`.
//!
//! So `max_phi min_plans` is the LP `max t` s.t. `t <= plan(phi)` for all
//! plans and the ordering constraints, solved with clarabel. Whether its
//! optimum is a single point is measured by maximising and minimising every
//! angle over the near-optimal set (`t >= t* - face_slack`).

use super::exact::optimal_plan_sorted;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use std::f64::consts::TAU;

/// A turret plan as an affine function of the sorted offsets:
/// `length = constant + sum coef * phi[index]`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPlan {
    pub constant: f64,
    pub terms: Vec<(usize, f64)>,
}

impl LinearPlan {
    pub fn eval(&self, phi: &[f64]) -> f64 {
        self.constant + self.terms.iter().map(|&(i, c)| c * phi[i]).sum::<f64>()
    }
}

/// The 2n plans whose minimum is the optimal turret length (n >= 1).
pub fn turret_plans(n: usize) -> Vec<LinearPlan> {
    let mut plans = Vec::with_capacity(2 * n);
    if n == 0 {
        return plans;
    }
    plans.push(LinearPlan {
        constant: TAU,
        terms: vec![(0, -1.0)],
    });
    plans.push(LinearPlan {
        constant: 0.0,
        terms: vec![(n - 1, 1.0)],
    });
    for k in 1..n {
        // b = phi[k-1], a = 2pi - phi[k] (0-based indices).
        plans.push(LinearPlan {
            constant: TAU,
            terms: vec![(k - 1, 2.0), (k, -1.0)],
        });
        plans.push(LinearPlan {
            constant: 2.0 * TAU,
            terms: vec![(k - 1, 1.0), (k, -2.0)],
        });
    }
    plans
}

/// Result of the best-spacing LP for one n.
#[derive(Debug, Clone, PartialEq)]
pub struct LpSpacing {
    pub n: usize,
    /// LP optimum `t*` (primal objective).
    pub value: f64,
    /// Dual objective: an upper bound on the max-min up to solver accuracy.
    pub dual_value: f64,
    /// Sorted offsets in `[0, 2 pi]` at the LP optimum (interior-point
    /// solutions sit at the centre of the optimal face).
    pub angles: Vec<f64>,
    /// The exact solver's length at `angles` (re-checks the plan family).
    pub exact_value: f64,
    /// Largest range of any single angle over `t >= t* - face_slack`.
    pub face_width: f64,
}

/// Errors from the LP.
#[derive(Debug, thiserror::Error)]
pub enum LpError {
    #[error("clarabel setup failed: {0}")]
    Setup(String),
    #[error("clarabel did not solve the LP (status {0:?})")]
    NotSolved(SolverStatus),
}

struct Lp {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    rhs: Vec<f64>,
}

impl Lp {
    fn row(&mut self, terms: &[(usize, f64)], rhs: f64) {
        let r = self.rhs.len();
        for &(c, v) in terms {
            self.rows.push(r);
            self.cols.push(c);
            self.vals.push(v);
        }
        self.rhs.push(rhs);
    }

    /// Rows `A x <= b` over x = (phi_0..phi_{n-1}, t).
    fn feasible_set(n: usize) -> Lp {
        let mut lp = Lp {
            rows: vec![],
            cols: vec![],
            vals: vec![],
            rhs: vec![],
        };
        for plan in turret_plans(n) {
            let mut terms: Vec<(usize, f64)> = plan.terms.iter().map(|&(i, c)| (i, -c)).collect();
            terms.push((n, 1.0));
            lp.row(&terms, plan.constant);
        }
        lp.row(&[(0, -1.0)], 0.0);
        for i in 0..n - 1 {
            lp.row(&[(i, 1.0), (i + 1, -1.0)], 0.0);
        }
        lp.row(&[(n - 1, 1.0)], TAU);
        lp
    }

    /// Minimises `q . x`; returns (x, primal objective, dual objective).
    fn minimise(&self, n: usize, q: &[f64]) -> Result<(Vec<f64>, f64, f64), LpError> {
        let dim = n + 1;
        let a = CscMatrix::new_from_triplets(
            self.rhs.len(),
            dim,
            self.rows.clone(),
            self.cols.clone(),
            self.vals.clone(),
        );
        let p = CscMatrix::<f64>::zeros((dim, dim));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .tol_feas(1e-11)
            .max_iter(200)
            .build()
            .map_err(|e| LpError::Setup(format!("{e:?}")))?;
        let cones = [NonnegativeConeT(self.rhs.len())];
        let mut solver = DefaultSolver::new(&p, q, &a, &self.rhs, &cones, settings)
            .map_err(|e| LpError::Setup(format!("{e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                Ok((sol.x.clone(), sol.obj_val, sol.obj_val_dual))
            }
            s => Err(LpError::NotSolved(s)),
        }
    }
}

/// Solves the best-spacing LP for `n >= 1` drones. `face_slack` (e.g. 1e-7)
/// sets how near optimal a point must be to count toward `face_width`.
pub fn best_spacing_lp(n: usize, face_slack: f64) -> Result<LpSpacing, LpError> {
    assert!(n >= 1, "best_spacing_lp needs at least one drone");
    let mut lp = Lp::feasible_set(n);
    let mut q = vec![0.0; n + 1];
    q[n] = -1.0;
    let (x, primal, dual) = lp.minimise(n, &q)?;
    let value = -primal;
    let angles: Vec<f64> = x[..n].to_vec();
    let exact_value = optimal_plan_sorted(&angles).length;
    // Near-optimal set: add -t <= -(t* - slack), then push each angle both ways.
    lp.row(&[(n, -1.0)], -(value - face_slack));
    let mut face_width: f64 = 0.0;
    for i in 0..n {
        let mut qi = vec![0.0; n + 1];
        qi[i] = 1.0;
        let (lo, _, _) = lp.minimise(n, &qi)?;
        qi[i] = -1.0;
        let (hi, _, _) = lp.minimise(n, &qi)?;
        face_width = face_width.max(hi[i] - lo[i]);
    }
    Ok(LpSpacing {
        n,
        value,
        dual_value: -dual,
        angles,
        exact_value,
        face_width,
    })
}

#[cfg(test)]
mod tests {
    use super::super::exact::sorted_offsets;
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn n_drones_plan_family_min_is_exact_solver() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for n in 1..=12 {
            let plans = turret_plans(n);
            assert_eq!(plans.len(), 2 * n);
            for _ in 0..50 {
                let phi = sorted_offsets(
                    &(0..n)
                        .map(|_| rng.random_range(0.0..TAU))
                        .collect::<Vec<_>>(),
                );
                let min = plans
                    .iter()
                    .map(|p| p.eval(&phi))
                    .fold(f64::INFINITY, f64::min);
                assert!((min - optimal_plan_sorted(&phi).length).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn n_drones_lp_optimum_is_attained_and_not_beaten() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for n in 1..=6 {
            let lp = best_spacing_lp(n, 1e-7).unwrap();
            // The LP's angles really force its value on the exact solver,
            // and the dual certifies nothing does better.
            assert!((lp.exact_value - lp.value).abs() < 1e-7, "n={n}");
            assert!((lp.dual_value - lp.value).abs() < 1e-7, "n={n}");
            assert!(lp.value < TAU);
            // No random placement (or perturbation of the optimum) beats it.
            for _ in 0..2000 {
                let angles: Vec<f64> = if rng.random_range(0.0..1.0) < 0.5 {
                    (0..n).map(|_| rng.random_range(0.0..TAU)).collect()
                } else {
                    lp.angles
                        .iter()
                        .map(|a| a + rng.random_range(-0.05..0.05))
                        .collect()
                };
                assert!(optimal_plan_sorted(&sorted_offsets(&angles)).length <= lp.value + 1e-7);
            }
        }
        let one = best_spacing_lp(1, 1e-7).unwrap();
        assert!((one.value - std::f64::consts::PI).abs() < 1e-7);
        assert!((one.angles[0] - std::f64::consts::PI).abs() < 1e-5);
    }
}
