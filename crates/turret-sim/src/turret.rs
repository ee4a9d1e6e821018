//! The pan-tilt turret: rate-limited pointing, target selection and the kill
//! test (paper Sec. III: 115 deg/s rate of traverse, instant kill on the aim
//! line, nearest-neighbour target choice).

use nalgebra::Vector3;

use crate::angles::wrap_angle;
pub use crate::angles::{aim_vector, pan_tilt_of};
use crate::config::TurretConfig;
pub use crate::config::{KillRule, TargetRule};
use crate::prefilter;

/// Pan and elevation of the gun, rad. Pan is unbounded (continuous rotation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurretState {
    pub pan: f64,
    pub tilt: f64,
}

impl TurretState {
    /// Unit vector along the barrel.
    pub fn aim(&self) -> Vector3<f64> {
        aim_vector(self.pan, self.tilt)
    }
}

/// The turret with its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Turret {
    pub config: TurretConfig,
    /// Cosine of the angular kill tolerance (computed once, used per drone).
    cos_tolerance: f64,
}

impl Turret {
    pub fn new(config: &TurretConfig) -> Self {
        let cos_tolerance = match config.kill_rule {
            KillRule::Angular { tolerance } => tolerance.cos(),
            KillRule::MissDistance { .. } => f64::NAN,
        };
        Self {
            config: config.clone(),
            cos_tolerance,
        }
    }

    pub fn initial_state(&self) -> TurretState {
        TurretState {
            pan: self.config.initial_pan,
            tilt: self.clamp_tilt(self.config.initial_tilt),
        }
    }

    fn clamp_tilt(&self, tilt: f64) -> f64 {
        let (lo, hi) = self
            .config
            .tilt_limits
            .unwrap_or((-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2));
        tilt.clamp(lo, hi)
    }

    /// Signed pan and tilt the gun must turn through to point at `p`.
    pub fn offsets_to(&self, s: &TurretState, p: &Vector3<f64>) -> (f64, f64) {
        let (pan, tilt) = pan_tilt_of(p);
        (wrap_angle(pan - s.pan), self.clamp_tilt(tilt) - s.tilt)
    }

    /// Time to point at `p`, both axes slewing at their rate limits at once.
    pub fn pan_tilt_time(&self, s: &TurretState, p: &Vector3<f64>) -> f64 {
        let (dp, dt) = self.offsets_to(s, p);
        (dp.abs() / self.config.pan_rate).max(dt.abs() / self.config.tilt_rate)
    }

    /// The live drone the rule prefers; ties go to the lowest index.
    pub fn select_target(
        &self,
        s: &TurretState,
        positions: &[Vector3<f64>],
        alive: &[bool],
    ) -> Option<usize> {
        let aim = s.aim();
        let cost = |p: &Vector3<f64>| match self.config.target_rule {
            TargetRule::PanTiltTime => self.pan_tilt_time(s, p),
            TargetRule::Geodesic => aim.dot(&p.normalize()).clamp(-1.0, 1.0).acos(),
            TargetRule::Range => p.norm(),
        };
        let mut best: Option<(usize, f64)> = None;
        for (i, p) in positions.iter().enumerate().filter(|(i, _)| alive[*i]) {
            let c = cost(p);
            if best.is_none_or(|(_, b)| c < b) {
                best = Some((i, c));
            }
        }
        best.map(|(i, _)| i)
    }

    /// Slews each axis toward `p` by at most its rate times `dt`, stopping on it.
    pub fn slew_towards(&self, s: &TurretState, p: &Vector3<f64>, dt: f64) -> TurretState {
        let (dp, dtilt) = self.offsets_to(s, p);
        let max_pan = self.config.pan_rate * dt;
        let max_tilt = self.config.tilt_rate * dt;
        TurretState {
            pan: s.pan + dp.clamp(-max_pan, max_pan),
            tilt: self.clamp_tilt(s.tilt + dtilt.clamp(-max_tilt, max_tilt)),
        }
    }

    /// Whether a drone at `p` is on the aim line `aim` (unit) under the kill rule.
    pub fn on_aim_line(&self, aim: &Vector3<f64>, p: &Vector3<f64>) -> bool {
        let along = aim.dot(p);
        if along <= 0.0 {
            return false;
        }
        match self.config.kill_rule {
            KillRule::Angular { .. } => self.within_tolerance(along, p),
            KillRule::MissDistance { radius } => {
                (p - aim * along).norm_squared() <= radius * radius
            }
        }
    }

    /// `along >= |p| cos(tolerance)` for `along > 0`, decided by squares
    /// when that is certain and by the original expression otherwise.
    fn within_tolerance(&self, along: f64, p: &Vector3<f64>) -> bool {
        let c = self.cos_tolerance;
        if c > 0.0 {
            let (lhs, rhs) = (along * along, p.norm_squared() * (c * c));
            if lhs < rhs * (1.0 - prefilter::MARGIN) {
                return false;
            }
            if lhs > rhs * (1.0 + prefilter::MARGIN) {
                return true;
            }
        }
        along >= p.norm() * c
    }

    /// Whether the gun, moving from `s0` to `s1` while the drone moves from
    /// `p0` to `p1`, passes over it. The gun fires continuously, so the step is
    /// sub-sampled finely enough that a slew cannot jump over the tolerance.
    pub fn sweeps_over(
        &self,
        s0: &TurretState,
        s1: &TurretState,
        p0: &Vector3<f64>,
        p1: &Vector3<f64>,
    ) -> bool {
        let mut sweep = Sweep::default();
        sweep.start(self, s0, s1);
        sweep.passes_over(self, p0, p1)
    }

    /// How many sub-steps the kill test takes for a barrel that turned
    /// `turned` (rad, the larger axis) toward a drone now at `p1`.
    fn samples(&self, turned: f64, p1: &Vector3<f64>) -> usize {
        let width = match self.config.kill_rule {
            KillRule::Angular { tolerance } => tolerance,
            KillRule::MissDistance { radius } => radius / p1.norm().max(radius),
        };
        ((turned / width).ceil() as usize).clamp(1, 64)
    }
}

/// The barrel's motion over one step for the kill test of every drone: the
/// sub-sampled aim lines depend only on the turret, so they are computed once
/// per step and sub-sample count and shared by all drones (the buffers are
/// kept between steps, so stepping allocates nothing).
#[derive(Debug, Clone, Default)]
pub struct Sweep {
    s0: Option<TurretState>,
    s1: Option<TurretState>,
    turned: f64,
    spans: Vec<Span>,
    /// Sub-step fractions 0, 1/samples, ..., 1 and the aim at each, per span.
    fractions: Vec<f64>,
    aims: Vec<Vector3<f64>>,
    /// The quick miss test of the angular rule, when it can be made.
    bound: Option<MissBound>,
}

/// The sub-samples of one sub-step count: `aims[start..=start + samples]`.
#[derive(Debug, Clone, Copy)]
struct Span {
    samples: usize,
    start: usize,
    /// Largest distance of a sampled aim from the first one (a chord, so an
    /// upper bound of how far the barrel's unit vector moved).
    chord: f64,
}

/// A test that rules out a kill under the angular rule without the
/// sub-samples. With `a0` the first aim, `D` the span's chord and `q` any
/// sampled drone position, `a . q <= max(a0 . p0, a0 . p1) + D |q|` and
/// `|q| >= |p1| - |p1 - p0|`; if the first term stays below
/// `(cos(tol) - D) (|p1| - |p1 - p0|)`, no sample can be within the
/// tolerance. Lengths are bounded without square roots (the 1-norm bounds the
/// step from above) and a relative slack of 1e-6 covers all rounding, so a
/// miss here is always a miss under the exact per-sample test.
#[derive(Debug, Clone, Copy)]
struct MissBound {
    a0: Vector3<f64>,
    /// `cos(tol) - D`, positive.
    slack: f64,
    /// `slack^2 (1 - 1e-6)`.
    slack_sq: f64,
}

impl MissBound {
    #[inline]
    fn certainly_missed(&self, p0: &Vector3<f64>, p1: &Vector3<f64>) -> bool {
        let along = self.a0.dot(p0).max(self.a0.dot(p1)).max(0.0);
        let step = (p1 - p0).abs().sum();
        let lhs = along + self.slack * step;
        lhs * lhs < self.slack_sq * p1.norm_squared()
    }
}

impl Sweep {
    /// Begins the step in which `turret`'s gun moves from `s0` to `s1`.
    pub fn start(&mut self, turret: &Turret, s0: &TurretState, s1: &TurretState) {
        self.s0 = Some(*s0);
        self.s1 = Some(*s1);
        self.turned = (s1.pan - s0.pan).abs().max((s1.tilt - s0.tilt).abs());
        self.spans.clear();
        self.fractions.clear();
        self.aims.clear();
        self.bound = None;
        // Under the angular rule every drone gets the same sub-step count
        // (the position does not enter it), so one span serves them all.
        if let KillRule::Angular { .. } = turret.config.kill_rule {
            let span = self.span(turret.samples(self.turned, &Vector3::zeros()));
            let slack = turret.cos_tolerance - span.chord;
            self.bound = (slack > 0.0).then(|| MissBound {
                a0: self.aims[span.start],
                slack,
                slack_sq: slack * slack * (1.0 - 1e-6),
            });
        }
    }

    /// [`Turret::sweeps_over`] for this step's barrel motion.
    #[inline]
    pub fn passes_over(&mut self, turret: &Turret, p0: &Vector3<f64>, p1: &Vector3<f64>) -> bool {
        if let Some(bound) = &self.bound
            && bound.certainly_missed(p0, p1)
        {
            return false;
        }
        self.sampled_pass(turret, p0, p1)
    }

    /// The exact test: the kill rule at every sub-sample of the step.
    fn sampled_pass(&mut self, turret: &Turret, p0: &Vector3<f64>, p1: &Vector3<f64>) -> bool {
        let span = match (turret.config.kill_rule, self.spans.first()) {
            (KillRule::Angular { .. }, Some(&span)) => span,
            _ => self.span(turret.samples(self.turned, p1)),
        };
        let range = span.start..=span.start + span.samples;
        let (fractions, aims) = (&self.fractions[range.clone()], &self.aims[range]);
        fractions
            .iter()
            .zip(aims)
            .rev()
            .any(|(&f, aim)| turret.on_aim_line(aim, &(p0 + (p1 - p0) * f)))
    }

    /// The span for `samples` sub-steps, computing its aims if new.
    fn span(&mut self, samples: usize) -> Span {
        if let Some(span) = self.spans.iter().find(|s| s.samples == samples) {
            return *span;
        }
        let (s0, s1) = (
            self.s0.expect("Sweep::start before use"),
            self.s1.expect("Sweep::start before use"),
        );
        let start = self.aims.len();
        for k in 0..=samples {
            let f = k as f64 / samples as f64;
            self.fractions.push(f);
            self.aims.push(aim_vector(
                s0.pan + (s1.pan - s0.pan) * f,
                s0.tilt + (s1.tilt - s0.tilt) * f,
            ));
        }
        let first = self.aims[start];
        let chord = self.aims[start..]
            .iter()
            .map(|a| (a - first).norm())
            .fold(0.0, f64::max);
        let span = Span {
            samples,
            start,
            chord,
        };
        self.spans.push(span);
        span
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn turret() -> Turret {
        Turret::new(&TurretConfig::default())
    }

    #[test]
    fn slew_respects_rate_limits_and_takes_the_pan_tilt_time() {
        let t = turret();
        let dt = 0.01;
        let target = Vector3::new(-3.0, 2.0, 4.0);
        let mut s = t.initial_state();
        let expected = t.pan_tilt_time(&s, &target);
        let mut steps = 0;
        while t.offsets_to(&s, &target) != (0.0, 0.0) && steps < 10_000 {
            let next = t.slew_towards(&s, &target, dt);
            assert!((next.pan - s.pan).abs() <= t.config.pan_rate * dt + 1e-12);
            assert!((next.tilt - s.tilt).abs() <= t.config.tilt_rate * dt + 1e-12);
            s = next;
            steps += 1;
        }
        assert!(
            (steps as f64 * dt - expected).abs() <= dt,
            "{} steps vs {expected} s",
            steps
        );
        assert!(t.on_aim_line(&s.aim(), &target));
    }

    #[test]
    fn tilt_limits_hold() {
        let t = Turret::new(&TurretConfig {
            tilt_limits: Some((-25f64.to_radians(), 85f64.to_radians())),
            ..TurretConfig::default()
        });
        let mut s = t.initial_state();
        for _ in 0..300 {
            s = t.slew_towards(&s, &Vector3::new(0.01, 0.0, 10.0), 0.01);
        }
        assert!((s.tilt - 85f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn pan_tilt_rule_prefers_the_quick_slew_over_the_small_angle() {
        // Gun level at pan 0. Drone a: 30 deg up, 150 deg round in pan (geodesic
        // about 137 deg, pan-tilt time 1.30 s). Drone b: level, 140 deg round
        // (geodesic 140 deg, pan-tilt time 1.22 s).
        let a = aim_vector(150f64.to_radians(), 30f64.to_radians()) * 10.0;
        let b = aim_vector(140f64.to_radians(), 0.0) * 10.0;
        let mut cfg = TurretConfig::default();
        let s = TurretState {
            pan: 0.0,
            tilt: 0.0,
        };
        assert_eq!(
            Turret::new(&cfg).select_target(&s, &[a, b], &[true, true]),
            Some(1)
        );
        cfg.target_rule = TargetRule::Geodesic;
        assert_eq!(
            Turret::new(&cfg).select_target(&s, &[a, b], &[true, true]),
            Some(0)
        );
        assert_eq!(
            Turret::new(&cfg).select_target(&s, &[a, b], &[true, false]),
            Some(0)
        );
        assert_eq!(
            Turret::new(&cfg).select_target(&s, &[a, b], &[false, false]),
            None
        );
    }

    #[test]
    fn a_fast_slew_past_a_drone_kills_it() {
        let t = turret();
        // 0.03 rad from either end (tolerance 1 deg = 0.0175 rad).
        let p = aim_vector(0.03, 0.0) * 20.0;
        let s0 = TurretState {
            pan: 0.0,
            tilt: 0.0,
        };
        let s1 = TurretState {
            pan: 0.06,
            tilt: 0.0,
        };
        // Neither end of the step is on the drone; the middle is.
        assert!(!t.on_aim_line(&s0.aim(), &p) && !t.on_aim_line(&s1.aim(), &p));
        assert!(t.sweeps_over(&s0, &s1, &p, &p));
        assert!(!t.sweeps_over(&s0, &s0, &p, &p));
    }

    #[test]
    fn nothing_behind_the_gun_is_hit() {
        let t = turret();
        assert!(!t.on_aim_line(&Vector3::x(), &Vector3::new(-5.0, 0.0, 0.0)));
        let miss = Turret::new(&TurretConfig {
            kill_rule: KillRule::MissDistance { radius: 0.5 },
            ..TurretConfig::default()
        });
        assert!(miss.on_aim_line(&Vector3::x(), &Vector3::new(50.0, 0.4, 0.0)));
        assert!(!miss.on_aim_line(&Vector3::x(), &Vector3::new(-50.0, 0.4, 0.0)));
    }
}
