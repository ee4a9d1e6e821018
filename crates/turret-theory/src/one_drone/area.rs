//! Areas of the survivable regions by quadrature.
//!
//! A region `{r <= rho(alpha)}` has area `1/2 * integral of rho^2 over
//! [-pi, pi]`. The involute radius has an infinite slope at `alpha = 0`
//! (`gamma ~ (3 |alpha|)^(1/3)` there), so each half is integrated in
//! `u = (|alpha| / pi)^(1/3)`, which makes the integrand smooth, with the
//! composite Simpson rule.

use super::involute::tangent_boundary;
use super::regions::radial_boundary;
use std::f64::consts::PI;

/// Simpson panels used by the convenience area functions.
pub const DEFAULT_PANELS: usize = 400;

/// Composite Simpson rule on [a, b] with `panels` (rounded up to even).
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    let n = (panels.max(2) + 1) & !1;
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(a) + f(b) + inner) * h / 3.0
}

/// Area of the star-shaped region `{r <= rho(alpha), alpha in [-pi, pi]}`.
pub fn region_area(rho: impl Fn(f64) -> f64, panels: usize) -> f64 {
    // alpha = s pi u^3, d alpha = 3 pi u^2 du, for each side s.
    let half = |s: f64| {
        simpson(
            |u| {
                let r = rho(s * PI * u * u * u);
                0.5 * r * r * 3.0 * PI * u * u
            },
            0.0,
            1.0,
            panels,
        )
    };
    half(1.0) + half(-1.0)
}

/// Area of the radial survivable region (includes the safety circle).
pub fn radial_region_area(v: f64) -> f64 {
    region_area(|a| radial_boundary(v, a), DEFAULT_PANELS)
}

/// Area of the tangent (involute) survivable region (includes the safety circle).
pub fn tangent_region_area(v: f64) -> f64 {
    region_area(|a| tangent_boundary(v, a), DEFAULT_PANELS)
}

#[cfg(test)]
mod tests {
    use super::super::involute::gamma_max;
    use super::*;

    #[test]
    fn one_drone_simpson_is_exact_for_cubics() {
        let s = simpson(|x| x * x * x - 2.0 * x + 1.0, -1.0, 2.0, 4);
        assert!((s - (15.0 / 4.0 - 3.0 + 3.0)).abs() < 1e-13);
    }

    #[test]
    fn one_drone_circle_area() {
        let a = region_area(|_| 2.0, 50);
        assert!((a - 4.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn one_drone_radial_area_closed_form() {
        // 2 * 1/2 * integral_0^pi v^2 (1 + a)^2 da = v^2 ((1 + pi)^3 - 1) / 3.
        let v = 1.5;
        let exact = v * v * ((1.0 + PI).powi(3) - 1.0) / 3.0;
        assert!((radial_region_area(v) - exact).abs() < 1e-9 * exact);
    }

    #[test]
    fn one_drone_tangent_area_closed_form() {
        // In the involute parameter: r^2 = v^2 (1 + g^2), d alpha = g^2/(1+g^2) dg,
        // so the area is v^2 * integral_0^gmax g^2 dg = v^2 gmax^3 / 3.
        let v = 0.8;
        let g = gamma_max();
        let exact = v * v * g.powi(3) / 3.0;
        let a = tangent_region_area(v);
        assert!((a - exact).abs() < 1e-7 * exact, "{a} vs {exact}");
        assert!(a > radial_region_area(v));
    }
}
