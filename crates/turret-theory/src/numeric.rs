//! Thin wrappers over argmin shared by the 2D modules: a bracketed root
//! (BrentRoot), a bracketed 1-D minimum (BrentOpt) and an unconstrained N-D
//! minimum (Nelder-Mead). Closures are evaluated as argmin cost functions, so
//! every iteration loop is argmin's, not ours.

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

/// Root of a continuous `f` in `[lo, hi]`; `f(lo)` and `f(hi)` must differ
/// in sign. The answer is argmin's best iterate, the one with the smallest
/// `|f|`; for a function that jumps across zero use [`find_crossing`].
pub fn find_root(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Option<f64> {
    brent_run(f, lo, hi, tol).map(|(best, _)| best)
}

/// Where `f` changes sign in `[lo, hi]` when it may jump across zero (the
/// two-drone engagement margin is only piecewise continuous in r). Brent's
/// bracket still closes onto the jump, so the answer is its final iterate,
/// not the iterate with the smallest `|f|`: at a jump `|f|` stays large on
/// both sides, and the smallest one seen may lie anywhere in the first bracket.
pub fn find_crossing(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Option<f64> {
    brent_run(f, lo, hi, tol).map(|(_, last)| last)
}

/// BrentRoot on `[lo, hi]`: (best iterate, final iterate).
fn brent_run(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Option<(f64, f64)> {
    let res = Executor::new(Scalar(f), BrentRoot::new(lo, hi, tol))
        .configure(|s| s.max_iters(200))
        .run()
        .ok()?;
    let state = res.state();
    Some((*state.get_best_param()?, *state.get_param()?))
}

/// Local minimum of `f` in `[lo, hi]` (Brent's parabolic/golden search).
/// The closures here cannot fail, so argmin failing is a programming error
/// (a bad bracket or tolerance) and panics, naming the input, rather than
/// passing off `lo` as the minimum.
pub fn minimise_1d(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let solver = BrentOpt::new(lo, hi).set_tolerance(f64::EPSILON.sqrt(), tol);
    let res = Executor::new(Scalar(f), solver)
        .configure(|s| s.max_iters(200))
        .run()
        .unwrap_or_else(|e| panic!("BrentOpt on [{lo}, {hi}], tol {tol}: {e}"));
    let x = *res
        .state()
        .get_best_param()
        .expect("BrentOpt keeps a best iterate");
    (x, res.state().get_best_cost())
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
    // As in `minimise_1d`, a failure is a bad input (a negative tolerance, an
    // empty start), not a result: panic rather than return the start.
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(sd_tol)
        .unwrap_or_else(|e| panic!("Nelder-Mead sd tolerance {sd_tol}: {e}"));
    let res = Executor::new(Vector(f), solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
        .unwrap_or_else(|e| panic!("Nelder-Mead from {x0:?}, step {step}: {e}"));
    let x = res
        .state()
        .get_best_param()
        .cloned()
        .expect("Nelder-Mead keeps a best iterate");
    let fx = f(&x);
    (x, fx)
}

/// Brent's tolerance for [`brent_root`]; argmin stops at 2 eps |x| + tol / 2.
const BRENT_TOL: f64 = 1e-14;

/// Root of `f` in a bracket the caller has proved (`f(lo)`, `f(hi)` not of the
/// same sign): a failure is a programming error, so this panics.
pub fn brent_root(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    // Exact zeros at an end of the bracket are common (e.g. alpha = pi on the
    // involute); return them directly rather than asking Brent.
    let (flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return lo;
    }
    if fhi == 0.0 {
        return hi;
    }
    assert!(
        flo * fhi < 0.0,
        "brent_root: no sign change on [{lo}, {hi}] (f = {flo}, {fhi})"
    );
    find_root(&f, lo, hi, BRENT_TOL).expect("BrentRoot on a valid bracket cannot fail")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_root_finds_sqrt2_and_exact_endpoints() {
        let r = brent_root(|x| x * x - 2.0, 0.0, 3.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-13);
        assert_eq!(brent_root(|x| x - 3.0, 0.0, 3.0), 3.0);
    }

    /// A jump of sign where |f| is large on both sides and small far away:
    /// the crossing is the jump, not the end of the bracket with the smallest |f|.
    #[test]
    fn find_crossing_converges_onto_a_jump() {
        let f = |x: f64| {
            if x < 0.37 {
                1.0
            } else {
                -1.0 + 0.9 * (x - 0.37) / 0.63
            }
        };
        let r = find_crossing(&f, 0.0, 1.0, 1e-12).unwrap();
        assert!((r - 0.37).abs() < 1e-10, "{r}");
        // The iterate with the smallest |f| is the bracket's end, far off.
        assert!((find_root(&f, 0.0, 1.0, 1e-12).unwrap() - 0.37).abs() > 0.1);
    }

    #[test]
    #[should_panic(expected = "no sign change")]
    fn brent_root_rejects_bad_bracket() {
        brent_root(|x| x * x + 1.0, 0.0, 3.0);
    }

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
}
