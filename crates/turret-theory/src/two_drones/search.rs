//! Thin wrappers over argmin for the three numerical tasks of this module:
//! a bracketed root (BrentRoot), a bracketed 1-D minimum (BrentOpt) and an
//! unconstrained N-D minimum (Nelder-Mead). The closures are evaluated as
//! argmin cost functions, so every iteration loop is argmin's, not ours.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::brent::{BrentOpt, BrentRoot};
use argmin::solver::neldermead::NelderMead;

/// A scalar closure seen as an argmin problem.
struct Scalar<'a>(&'a dyn Fn(f64) -> f64);

impl CostFunction for Scalar<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, Error> {
        Ok((self.0)(*x))
    }
}

/// A vector closure seen as an argmin problem.
struct Vector<'a>(&'a dyn Fn(&[f64]) -> f64);

impl CostFunction for Vector<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        Ok((self.0)(x))
    }
}

/// Root of `f` in `[lo, hi]`; `f(lo)` and `f(hi)` must differ in sign.
/// Brent's method also converges onto a jump of sign, which matters here:
/// the engagement margin is only piecewise continuous in r.
pub fn find_root(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Option<f64> {
    let res = Executor::new(Scalar(f), BrentRoot::new(lo, hi, tol))
        .configure(|s| s.max_iters(200))
        .run()
        .ok()?;
    res.state().get_best_param().copied()
}

/// Local minimum of `f` in `[lo, hi]` (Brent's parabolic/golden search).
pub fn minimise_1d(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let solver = BrentOpt::new(lo, hi).set_tolerance(f64::EPSILON.sqrt(), tol);
    match Executor::new(Scalar(f), solver)
        .configure(|s| s.max_iters(200))
        .run()
    {
        Ok(res) => {
            let x = res.state().get_best_param().copied().unwrap_or(lo);
            (x, res.state().get_best_cost())
        }
        Err(_) => (lo, f(lo)),
    }
}

/// Nelder-Mead from an axis-aligned simplex of size `step` around `x0`.
pub fn nelder_mead(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    max_iters: u64,
    sd_tol: f64,
) -> (Vec<f64>, f64) {
    let mut simplex = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut p = x0.to_vec();
        p[i] += step;
        simplex.push(p);
    }
    let solver = match NelderMead::new(simplex).with_sd_tolerance(sd_tol) {
        Ok(s) => s,
        Err(_) => return (x0.to_vec(), f(x0)),
    };
    match Executor::new(Vector(f), solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
    {
        Ok(res) => {
            let x = res
                .state()
                .get_best_param()
                .cloned()
                .unwrap_or_else(|| x0.to_vec());
            let fx = f(&x);
            (x, fx)
        }
        Err(_) => (x0.to_vec(), f(x0)),
    }
}

/// The largest start radius at which the drones still win, given a margin
/// that is positive for a win and negative for a loss, searched in
/// `(v, r_hi]` (a drone starting on the safety circle has already won; `r_hi`
/// must be a loss). The margin need not be monotone in r -- for some fixed
/// plans a win reappears below a losing band -- so the bracket is found by
/// stepping down from `r_hi` in steps of `v / 4` to the first win, and the
/// crossing inside it is then located by BrentRoot. Returns `None` when no win
/// is found.
pub fn largest_winning_radius(margin: &dyn Fn(f64) -> f64, v: f64, r_hi: f64) -> Option<f64> {
    let floor = v * (1.0 + 1e-9);
    let mut hi = r_hi;
    if margin(hi) >= 0.0 {
        return None;
    }
    while hi > floor {
        let lo = (hi - 0.25 * v).max(floor);
        if margin(lo) > 0.0 {
            return find_root(margin, lo, hi, 1e-11);
        }
        hi = lo;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_minimum_and_simplex_on_known_functions() {
        let r = find_root(&|x| x * x - 2.0, 0.0, 2.0, 1e-12).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-9);
        let (x, _) = minimise_1d(&|x| (x - 0.3).powi(2), -1.0, 1.0, 1e-9);
        assert!((x - 0.3).abs() < 1e-6);
        let (p, _) = nelder_mead(
            &|p| (p[0] - 1.0).powi(2) + (p[1] + 2.0).powi(2),
            &[0.0, 0.0],
            0.5,
            500,
            1e-12,
        );
        assert!((p[0] - 1.0).abs() < 1e-4 && (p[1] + 2.0).abs() < 1e-4);
    }

    #[test]
    fn largest_winning_radius_finds_sign_change() {
        let r = largest_winning_radius(&|r| 3.0 - r, 1.0, 10.0).unwrap();
        assert!((r - 3.0).abs() < 1e-9);
        assert!(largest_winning_radius(&|r| r - 3.0, 1.0, 10.0).is_none());
        // A win band above a loss band: the upper crossing is the answer.
        let m = |r: f64| {
            if r < 2.0 {
                1.0
            } else if r < 4.0 {
                -1.0
            } else {
                6.0 - r
            }
        };
        assert!((largest_winning_radius(&m, 1.0, 10.0).unwrap() - 6.0).abs() < 1e-9);
    }
}
