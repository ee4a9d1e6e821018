//! Bracketed scalar root finding with argmin's Brent method.
//!
//! Every root in this module family is bracketed by construction (the callers
//! prove a sign change), so a failure is a programming error and panics.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::brent::BrentRoot;

/// Brent's relative tolerance; argmin stops at 2 eps |x| + tol / 2.
const TOL: f64 = 1e-14;
const MAX_ITERS: u64 = 200;

/// A plain closure seen as an argmin cost function.
struct Scalar<F>(F);

impl<F: Fn(f64) -> f64> CostFunction for Scalar<F> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, Error> {
        Ok((self.0)(*x))
    }
}

/// Root of `f` in `[lo, hi]`; `f(lo)` and `f(hi)` must not have the same sign.
pub(crate) fn brent_root(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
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
    let res = Executor::new(Scalar(f), BrentRoot::new(lo, hi, TOL))
        .configure(|s| s.max_iters(MAX_ITERS))
        .run()
        .expect("BrentRoot on a valid bracket cannot fail");
    *res.state()
        .get_best_param()
        .expect("BrentRoot always records a parameter")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_drone_brent_finds_sqrt2() {
        let r = brent_root(|x| x * x - 2.0, 0.0, 3.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-13);
    }

    #[test]
    #[should_panic(expected = "no sign change")]
    fn one_drone_brent_rejects_bad_bracket() {
        brent_root(|x| x * x + 1.0, 0.0, 3.0);
    }
}
