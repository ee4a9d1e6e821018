//! Cheap, conservative tests placed in front of the simulator's exact ones.
//!
//! The engagement loop compares many lengths and angles with thresholds
//! (`hypot(x, y) < r`, `acos(c) >= cone`, ...). Most comparisons are far from
//! their threshold, so a square or a dot product decides them without the
//! square root or the libm call. The prefilter only answers when the margin
//! dwarfs every rounding error involved; near the threshold it returns `None`
//! and the caller evaluates the original expression. The answer is therefore
//! always the one the original expression gives, bit for bit, which the
//! regression fingerprint (`tests/fingerprint.rs`) checks.

/// Relative margin: far larger than the few ulps of rounding in a sum of
/// squares, a square root, `hypot` or a correctly rounded libm call.
pub const MARGIN: f64 = 1e-9;

/// Whether a length whose square is `sq` (computed up to a few ulps) is
/// certainly longer (`Some(true)`) or certainly shorter (`Some(false)`) than
/// `r >= 0`; `None` when too close to call (or `r` is negative or not finite).
#[inline]
pub fn longer_than(sq: f64, r: f64) -> Option<bool> {
    Radius::new(r).longer(sq)
}

/// A radius with the two squares [`longer_than`] compares against, computed
/// once: the loop compares many lengths with the same few radii (hit,
/// separation, spiral entry), and the range check and products would
/// otherwise be redone for every drone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Radius {
    /// The radius itself, for the exact test the caller falls back to.
    pub r: f64,
    /// `r^2 (1 + MARGIN)`: a square above it is certainly longer.
    above: f64,
    /// `r^2 (1 - MARGIN)`: a square below it is certainly shorter.
    below: f64,
}

impl Radius {
    pub fn new(r: f64) -> Self {
        // A negative or non-finite radius is never certain: NaN thresholds
        // make both comparisons false.
        let (above, below) = if (0.0..f64::INFINITY).contains(&r) {
            let r2 = r * r;
            (r2 * (1.0 + MARGIN), r2 * (1.0 - MARGIN))
        } else {
            (f64::NAN, f64::NAN)
        };
        Self { r, above, below }
    }

    /// [`longer_than`]`(sq, self.r)`.
    #[inline]
    pub fn longer(&self, sq: f64) -> Option<bool> {
        if sq > self.above {
            Some(true)
        } else if sq < self.below {
            Some(false)
        } else {
            None
        }
    }
}

/// The cosine below which an angle is certainly at least `angle`: for unit
/// vectors with `dot <= threshold`, `acos(dot) >= angle` holds exactly as
/// computed. Minus infinity (never certain) when `angle` is too close to pi.
pub fn cos_certainly_at_least(angle: f64) -> f64 {
    let padded = angle + MARGIN;
    if padded < std::f64::consts::PI {
        padded.cos()
    } else {
        f64::NEG_INFINITY
    }
}

/// The cosine above which an angle is certainly at most `angle`: for unit
/// vectors with `dot >= threshold`, `acos(dot) <= angle` holds exactly as
/// computed. Infinity (never certain) when `angle` is too small.
pub fn cos_certainly_at_most(angle: f64) -> f64 {
    let padded = angle - MARGIN;
    if padded > 0.0 {
        padded.cos()
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn longer_than_agrees_with_the_exact_test_wherever_it_answers() {
        let r = 2.0;
        for k in 0..20_000 {
            // Lengths around r, denser near it.
            let t = (k as f64 - 10_000.0) / 10_000.0;
            let len = r * (1.0 + t * t * t);
            let (x, y) = (len * 0.6, len * 0.8);
            if let Some(longer) = longer_than(x * x + y * y, r) {
                assert_eq!(longer, x.hypot(y) > r, "len {len}");
                assert_eq!(!longer, x.hypot(y) < r, "len {len}");
            }
        }
        assert_eq!(longer_than(9.0, 2.0), Some(true));
        assert_eq!(longer_than(1.0, 2.0), Some(false));
        assert_eq!(longer_than(4.0, 2.0), None);
        assert_eq!(longer_than(1.0, -1.0), None);
    }

    #[test]
    fn cosine_thresholds_agree_with_acos() {
        for cone in [0.01, std::f64::consts::FRAC_PI_8, 0.785, 2.0] {
            let lo = cos_certainly_at_least(cone);
            let hi = cos_certainly_at_most(cone);
            for k in 0..=20_000 {
                let c = -1.0 + 2.0 * k as f64 / 20_000.0;
                if c <= lo {
                    assert!(c.acos() >= cone, "cone {cone} c {c}");
                }
                if c >= hi {
                    assert!(c.acos() <= cone, "cone {cone} c {c}");
                }
            }
        }
        assert_eq!(
            cos_certainly_at_least(std::f64::consts::PI),
            f64::NEG_INFINITY
        );
        assert_eq!(cos_certainly_at_most(0.0), f64::INFINITY);
    }
}
