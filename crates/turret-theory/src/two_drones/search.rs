//! The r_max search of the two-drone strategies on top of the shared argmin
//! wrappers in [`crate::numeric`].

pub use crate::numeric::{find_crossing, find_root, minimise_1d, nelder_mead};

/// The largest start radius at which the drones still win, given a margin
/// that is positive for a win and negative for a loss, searched in
/// `(v, r_hi]` (a drone starting on the safety circle has already won; `r_hi`
/// must be a loss). The margin need not be monotone in r -- for some fixed
/// plans a win reappears below a losing band -- so the bracket is found by
/// stepping down from `r_hi` in steps of `v / 4` to the first win, and the
/// crossing inside it is then located by BrentRoot ([`find_crossing`]: the
/// margin jumps where the drone killed first changes). Returns `None` when
/// no win is found.
pub fn largest_winning_radius(margin: &dyn Fn(f64) -> f64, v: f64, r_hi: f64) -> Option<f64> {
    let floor = v * (1.0 + 1e-9);
    let mut hi = r_hi;
    if margin(hi) >= 0.0 {
        return None;
    }
    while hi > floor {
        let lo = (hi - 0.25 * v).max(floor);
        if margin(lo) > 0.0 {
            return find_crossing(margin, lo, hi, 1e-11);
        }
        hi = lo;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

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
