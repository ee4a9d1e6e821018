//! The pan-tilt turret: rate-limited pointing, target selection and the kill
//! test (paper Sec. III: 115 deg/s rate of traverse, instant kill on the aim
//! line, nearest-neighbour target choice).
//!
//! Two choices the paper leaves open are options of [`TurretConfig`]: a slew
//! acceleration limit (the paper's model has rate limits only), and whether
//! the barrel may swing over the top (an elevation limit above 90 deg), which
//! gives every direction a second pointing, turned round by pi in pan.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Vector3;

use crate::angles::wrap_angle;
pub use crate::angles::{aim_vector, pan_tilt_of};
use crate::config::TurretConfig;
pub use crate::config::{HIGH_LATITUDE_TIE, KillRule, TargetRule};
use crate::prefilter;

/// Pan and elevation of the gun, rad, and their rates, rad/s. Pan is
/// unbounded (continuous rotation); elevation above pi/2 means the barrel has
/// swung over the top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurretState {
    pub pan: f64,
    pub tilt: f64,
    pub pan_speed: f64,
    pub tilt_speed: f64,
}

impl TurretState {
    /// At rest, pointing at pan `pan` and elevation `tilt`.
    pub fn at(pan: f64, tilt: f64) -> Self {
        Self {
            pan,
            tilt,
            pan_speed: 0.0,
            tilt_speed: 0.0,
        }
    }

    /// Unit vector along the barrel.
    pub fn aim(&self) -> Vector3<f64> {
        aim_vector(self.pan, self.tilt)
    }
}

/// The barrel direction of a turret state with the sines and cosines it is
/// made of, which the slew's prefilter ([`SlewLimits`]) reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aim {
    /// [`TurretState::aim`], bit for bit.
    pub dir: Vector3<f64>,
    cos_pan: f64,
    sin_pan: f64,
    cos_tilt: f64,
    sin_tilt: f64,
}

impl Aim {
    pub fn of(s: &TurretState) -> Self {
        let (cos_pan, sin_pan) = (s.pan.cos(), s.pan.sin());
        let (cos_tilt, sin_tilt) = (s.tilt.cos(), s.tilt.sin());
        // The products of `aim_vector`, in its order.
        let dir = Vector3::new(cos_tilt * cos_pan, cos_tilt * sin_pan, sin_tilt);
        Self {
            dir,
            cos_pan,
            sin_pan,
            cos_tilt,
            sin_tilt,
        }
    }
}

/// Which way an axis offset certainly lies beyond the offset at which the
/// slew saturates (the axis then turns at its full rate, or heads for it
/// under an acceleration limit, whatever the exact offset): the sign of the
/// offset, or `None` when that is not certain.
type Sign = Option<f64>;

/// The offsets beyond which each axis's slew saturates, for one time step,
/// with the cosines and sines the prefilter compares against. The slew then
/// needs no `atan2` for that axis: only the sign of its offset matters, and
/// a dot and a cross product decide it when the margin is wide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlewLimits {
    pan: Option<Threshold>,
    tilt: Option<Threshold>,
}

/// An angle `t` (padded) with `cos^2 t` and `sin^2 t` (padded the safe way).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Threshold {
    /// The padded angle itself.
    angle: f64,
    /// `cos^2(angle)`, shrunk: `dot^2` below it (dot >= 0) means certainly beyond.
    cos_sq: f64,
    /// `sin^2(angle)`, grown: `cross^2` above it means certainly beyond.
    sin_sq: f64,
}

impl Threshold {
    /// Offsets larger than `t` in magnitude saturate; `None` if the test
    /// cannot be made (a threshold of a quarter turn or more).
    fn new(t: f64) -> Option<Self> {
        // The computed offset differs from the true angle by far less than
        // this padding (rounding of atan2, the subtraction and the wrap at
        // pan angles below 1e4 rad).
        let angle = t * (1.0 + 1e-6) + 1e-9;
        (angle.is_finite() && angle < 1.5).then(|| Self {
            angle,
            cos_sq: angle.cos().powi(2) * (1.0 - 1e-9),
            sin_sq: angle.sin().powi(2) * (1.0 + 1e-9),
        })
    }
}

/// The turret with its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Turret {
    pub config: TurretConfig,
    /// Cosine of the angular kill tolerance (computed once, used per drone).
    cos_tolerance: f64,
    /// Its sine, for the miss bound of [`Sweep`].
    sin_tolerance: f64,
}

impl Turret {
    pub fn new(config: &TurretConfig) -> Self {
        // The kill test sees only the cosine, so the tolerance acts as its
        // absolute value; the sine of the bound is taken of that too.
        let (sin_tolerance, cos_tolerance) = match config.kill_rule {
            KillRule::Angular { tolerance } => (tolerance.sin().abs(), tolerance.cos()),
            KillRule::MissDistance { .. } => (f64::NAN, f64::NAN),
        };
        Self {
            config: config.clone(),
            cos_tolerance,
            sin_tolerance,
        }
    }

    pub fn initial_state(&self) -> TurretState {
        TurretState::at(
            self.config.initial_pan,
            self.clamp_tilt(self.config.initial_tilt),
        )
    }

    /// The elevation range, rad.
    fn tilt_range(&self) -> (f64, f64) {
        self.config.tilt_limits.unwrap_or((-FRAC_PI_2, FRAC_PI_2))
    }

    fn clamp_tilt(&self, tilt: f64) -> f64 {
        let (lo, hi) = self.tilt_range();
        tilt.clamp(lo, hi)
    }

    /// Signed pan and tilt the gun must turn through to point at `p`. When
    /// the barrel may swing over the top, the direction can also be reached
    /// turned round (pan + pi, elevation pi - tilt); the quicker of the two
    /// pointings (by the pan-tilt time) is taken, the ordinary one on a tie.
    pub fn offsets_to(&self, s: &TurretState, p: &Vector3<f64>) -> (f64, f64) {
        let (pan, tilt) = pan_tilt_of(p);
        let ordinary = (wrap_angle(pan - s.pan), self.clamp_tilt(tilt) - s.tilt);
        let (_, hi) = self.tilt_range();
        let over = PI - tilt;
        if hi <= FRAC_PI_2 || over > hi {
            return ordinary;
        }
        let turned_round = (wrap_angle(pan + PI - s.pan), over - s.tilt);
        if self.slew_time(turned_round) < self.slew_time(ordinary) {
            turned_round
        } else {
            ordinary
        }
    }

    /// Time to turn through the offsets `(pan, tilt)` at the rate limits.
    fn slew_time(&self, (dp, dt): (f64, f64)) -> f64 {
        (dp.abs() / self.config.pan_rate).max(dt.abs() / self.config.tilt_rate)
    }

    /// Time to point at `p`, both axes slewing at their rate limits at once
    /// (the pan-tilt-time target rule; an acceleration limit, if set, is not
    /// counted).
    pub fn pan_tilt_time(&self, s: &TurretState, p: &Vector3<f64>) -> f64 {
        self.slew_time(self.offsets_to(s, p))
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
            TargetRule::PanTiltTime | TargetRule::HighLatitude => self.pan_tilt_time(s, p),
            TargetRule::Geodesic => aim.dot(&p.normalize()).clamp(-1.0, 1.0).acos(),
            TargetRule::Range => p.norm(),
        };
        let top = match self.config.target_rule {
            TargetRule::HighLatitude => live(positions, alive)
                .map(|(_, p)| elevation_of(p))
                .fold(f64::NEG_INFINITY, f64::max),
            _ => f64::NEG_INFINITY,
        };
        // Under the high-latitude rule only the highest drones compete (on
        // their pan-tilt time); the others are left out, not skipped, since
        // a skipped first drone would still be costed.
        let candidates = live(positions, alive).filter(|(_, p)| {
            top == f64::NEG_INFINITY || elevation_of(p) >= top - HIGH_LATITUDE_TIE
        });
        first_least(candidates.map(|(i, p)| (i, false, p)), cost)
    }

    /// [`Turret::select_target`] from `s`, whose aim is `aim`: the same
    /// drone, with fewer exact costs. Under the pan-tilt-time rule a lower
    /// bound of each drone's slew time (from a dot and a cross product, no
    /// `atan2`) rules out the drones that cannot beat the drone with the
    /// least bound; under the geodesic rule the cosines rule out the drones
    /// whose `acos` cannot tie the smallest. A drone is skipped only when
    /// its exact cost is certainly larger than one already known, so the
    /// first least drone is the same.
    pub fn select_target_from(
        &self,
        s: &TurretState,
        aim: &Aim,
        positions: &[Vector3<f64>],
        alive: &[bool],
    ) -> Option<usize> {
        match self.config.target_rule {
            TargetRule::PanTiltTime if self.tilt_range().1 <= FRAC_PI_2 && s.pan.abs() <= 1e4 => {
                let bounds: Vec<(usize, f64)> = live(positions, alive)
                    .map(|(i, p)| (i, self.slew_time_bound(aim, p)))
                    .collect();
                let least = bounds.iter().min_by(|a, b| a.1.total_cmp(&b.1));
                let cap = least.map_or(f64::NAN, |&(i, _)| self.pan_tilt_time(s, &positions[i]));
                let candidates = bounds.iter().map(|&(i, b)| (i, b > cap, &positions[i]));
                first_least(candidates, |p| self.pan_tilt_time(s, p))
            }
            TargetRule::Geodesic => {
                let aim = aim.dir;
                let cosines: Vec<(usize, f64)> = live(positions, alive)
                    .map(|(i, p)| (i, aim.dot(&p.normalize()).clamp(-1.0, 1.0)))
                    .collect();
                let largest = cosines
                    .iter()
                    .map(|c| c.1)
                    .fold(f64::NEG_INFINITY, f64::max);
                // acos falls at least as fast as its argument: a cosine
                // 1e-9 below the largest gives an angle 1e-9 above its angle.
                let candidates = cosines.iter().map(|&(i, c)| (i, c < largest - 1e-9, c));
                first_least(candidates, f64::acos)
            }
            _ => self.select_target(s, positions, alive),
        }
    }

    /// A lower bound of [`Turret::pan_tilt_time`] from the state whose aim
    /// is `aim` to `p`, not over the top: a pan offset `d` is at least
    /// `|sin d|`, and at least `pi - (pi / 2) |sin d|` when `cos d < 0`; the
    /// elevation offset is at least the sine of it (without tilt limits,
    /// which could stop the axis short). Padded below for rounding.
    fn slew_time_bound(&self, aim: &Aim, p: &Vector3<f64>) -> f64 {
        let h_sq = p.x * p.x + p.y * p.y;
        let (h, r) = (h_sq.sqrt(), (h_sq + p.z * p.z).sqrt());
        let pan = if h > 0.0 {
            let dot = aim.cos_pan * p.x + aim.sin_pan * p.y;
            let sin = (aim.cos_pan * p.y - aim.sin_pan * p.x).abs() / h;
            if dot >= 0.0 {
                sin
            } else {
                PI - FRAC_PI_2 * sin
            }
        } else {
            0.0
        };
        let tilt = if r > 0.0 && self.config.tilt_limits.is_none() {
            (aim.cos_tilt * p.z - aim.sin_tilt * h).abs() / r
        } else {
            0.0
        };
        let padded = |angle: f64| (angle * (1.0 - 1e-9) - 1e-9).max(0.0);
        (padded(pan) / self.config.pan_rate).max(padded(tilt) / self.config.tilt_rate)
    }

    /// The time the gun needs to point at every drone of `drones` in turn,
    /// from `from`, picking each next one by the target rule and slewing at
    /// the rate limits (the pan-tilt time): the static tour that the
    /// engagement's kills follow when nothing moves. Under the angular rule
    /// a drone within the tolerance would die on the way; this counts the
    /// full slew to each, so it bounds the tour from above.
    pub fn tour_time(&self, from: &TurretState, drones: &[Vector3<f64>]) -> f64 {
        let mut alive = vec![true; drones.len()];
        let (mut s, mut time) = (*from, 0.0);
        while let Some(t) = self.select_target(&s, drones, &alive) {
            let (dp, dtilt) = self.offsets_to(&s, &drones[t]);
            time += self.slew_time((dp, dtilt));
            s = TurretState::at(s.pan + dp, s.tilt + dtilt);
            alive[t] = false;
        }
        time
    }

    /// Slews each axis toward `p` for `dt`, stopping on it: at most its rate
    /// times `dt` (the paper's model), or, with a slew acceleration limit,
    /// by a speed that changes at most by the acceleration times `dt` and
    /// brakes in time to stop on the target.
    pub fn slew_towards(&self, s: &TurretState, p: &Vector3<f64>, dt: f64) -> TurretState {
        let (dp, dtilt) = self.offsets_to(s, p);
        self.slew_by(s, (Offset::Exact(dp), Offset::Exact(dtilt)), dt)
    }

    /// The offsets from `s` at which each axis's slew saturates in a step of
    /// `dt`: its rate times `dt`, or, under an acceleration limit, the
    /// offset from which the braking law asks for the full rate. `None` for
    /// both axes when the barrel may swing over the top (the turned-round
    /// pointing is chosen by comparing exact slew times).
    pub fn slew_limits(&self, dt: f64) -> SlewLimits {
        let (_, hi) = self.tilt_range();
        let saturating = |rate: f64, accel: Option<f64>| {
            let at_rate = rate * dt;
            let t = accel.map_or(at_rate, |a| at_rate.max(rate * (rate + a * dt) / (2.0 * a)));
            Threshold::new(t).filter(|_| hi <= FRAC_PI_2 && dt > 0.0)
        };
        let accel = self.config.slew_acceleration;
        SlewLimits {
            pan: saturating(self.config.pan_rate, accel.map(|a| a.0)),
            tilt: saturating(self.config.tilt_rate, accel.map(|a| a.1)),
        }
    }

    /// [`Turret::slew_towards`] from `s`, whose aim is `aim`, with the
    /// saturation test of `limits` (from [`Turret::slew_limits`] for this
    /// `dt`) in front of each axis's `atan2`: the same state, bit for bit.
    pub fn slew_towards_from(
        &self,
        s: &TurretState,
        aim: &Aim,
        limits: &SlewLimits,
        p: &Vector3<f64>,
        dt: f64,
    ) -> TurretState {
        use Offset::{Beyond, Exact};
        let offsets = match limits.beyond(s, aim, p, self.tilt_range()) {
            (Some(pan), Some(tilt)) => (Beyond(pan), Beyond(tilt)),
            (Some(pan), None) => {
                let tilt = p.z.atan2(p.x.hypot(p.y));
                (Beyond(pan), Exact(self.clamp_tilt(tilt) - s.tilt))
            }
            (None, Some(tilt)) => (Exact(wrap_angle(p.y.atan2(p.x) - s.pan)), Beyond(tilt)),
            (None, None) => {
                let (dp, dtilt) = self.offsets_to(s, p);
                (Exact(dp), Exact(dtilt))
            }
        };
        self.slew_by(s, offsets, dt)
    }

    /// The slew for the axis offsets `(pan, tilt)`.
    fn slew_by(&self, s: &TurretState, (pan, tilt): (Offset, Offset), dt: f64) -> TurretState {
        let Some((pan_accel, tilt_accel)) = self.config.slew_acceleration else {
            let pan_step = pan.rate_step(self.config.pan_rate, dt);
            let tilt_step = tilt.rate_step(self.config.tilt_rate, dt);
            let tilt = self.clamp_tilt(s.tilt + tilt_step);
            return TurretState {
                pan: s.pan + pan_step,
                tilt,
                pan_speed: pan_step / dt,
                tilt_speed: (tilt - s.tilt) / dt,
            };
        };
        let pan_speed = pan.braked_speed(s.pan_speed, self.config.pan_rate, pan_accel, dt);
        let tilt_speed = tilt.braked_speed(s.tilt_speed, self.config.tilt_rate, tilt_accel, dt);
        let tilt = self.clamp_tilt(s.tilt + tilt_speed * dt);
        TurretState {
            pan: s.pan + pan_speed * dt,
            tilt,
            pan_speed,
            // An axis that runs into its limit stops there.
            tilt_speed: if tilt == s.tilt + tilt_speed * dt {
                tilt_speed
            } else {
                0.0
            },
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
        sweep.start(self, s0, s1, None);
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

/// The live drones of `positions`, with their indices.
/// Elevation of `p` seen from the turret, rad (atan2: exact near the poles).
fn elevation_of(p: &Vector3<f64>) -> f64 {
    p.z.atan2(p.x.hypot(p.y))
}

fn live<'a>(
    positions: &'a [Vector3<f64>],
    alive: &'a [bool],
) -> impl Iterator<Item = (usize, &'a Vector3<f64>)> {
    positions.iter().enumerate().filter(|(i, _)| alive[*i])
}

/// The first of `drones` (index, may be skipped, what `cost` reads) whose cost is least (a
/// later drone must be strictly cheaper to replace it; a NaN cost never
/// replaces one). A drone may be marked to skip only if its cost is
/// certainly larger than another drone's: that cannot change the answer
/// (the first drone is never skipped, so a NaN there still sticks).
fn first_least<T>(
    drones: impl Iterator<Item = (usize, bool, T)>,
    cost: impl Fn(T) -> f64,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, skip, x) in drones {
        if skip && best.is_some() {
            continue;
        }
        let c = cost(x);
        if best.is_none_or(|(_, b)| c < b) {
            best = Some((i, c));
        }
    }
    best.map(|(i, _)| i)
}

/// The speed of one axis after a step of `dt` toward an offset `error`, from
/// speed `speed`, under rate limit `rate` and acceleration limit `accel`: the
/// axis heads for the largest speed `v` from which it can still stop on the
/// target, changing its speed by at most `accel dt`. Braking in steps of
/// `accel dt` from `v` covers `v^2 / (2 accel) + v dt / 2` beyond this step,
/// which gives `v = sqrt((accel dt / 2)^2 + 2 accel |error|) - accel dt / 2`
/// (the continuous `sqrt(2 accel |error|)` would brake a step late and
/// overshoot); nor more than reaches the target within the step.
fn braked_speed(error: f64, speed: f64, rate: f64, accel: f64, dt: f64) -> f64 {
    let half_step = 0.5 * accel * dt;
    let stoppable = (half_step * half_step + 2.0 * accel * error.abs()).sqrt() - half_step;
    let wanted = error.signum() * rate.min(stoppable).min(error.abs() / dt);
    speed + (wanted - speed).clamp(-accel * dt, accel * dt)
}

/// An axis offset as the slew uses it.
#[derive(Debug, Clone, Copy)]
enum Offset {
    /// The offset, rad.
    Exact(f64),
    /// An offset of this sign (1 or -1) certainly beyond saturation.
    Beyond(f64),
}

impl Offset {
    /// The step of a rate-limited axis: the offset clamped to the rate
    /// times `dt` (a saturated offset gives the bound itself, as the clamp does).
    fn rate_step(self, rate: f64, dt: f64) -> f64 {
        match self {
            Offset::Exact(d) => d.clamp(-rate * dt, rate * dt),
            Offset::Beyond(sign) if sign > 0.0 => rate * dt,
            Offset::Beyond(_) => -rate * dt,
        }
    }

    /// [`braked_speed`]; beyond saturation the wanted speed is the full rate
    /// (both other terms of its `min` exceed it).
    fn braked_speed(self, speed: f64, rate: f64, accel: f64, dt: f64) -> f64 {
        match self {
            Offset::Exact(d) => braked_speed(d, speed, rate, accel, dt),
            Offset::Beyond(sign) => speed + (sign * rate - speed).clamp(-accel * dt, accel * dt),
        }
    }
}

impl SlewLimits {
    /// Whether each axis offset from `s` (aim `aim`) toward `p` certainly
    /// saturates, and its sign. `range` is the elevation range (at most a
    /// quarter turn up, or the limits are `None`).
    #[inline]
    fn beyond(
        &self,
        s: &TurretState,
        aim: &Aim,
        p: &Vector3<f64>,
        range: (f64, f64),
    ) -> (Sign, Sign) {
        // Pan far beyond 1e4 rad would need a wider padding; never reached.
        if s.pan.abs() > 1e4 {
            return (None, None);
        }
        let h_sq = p.x * p.x + p.y * p.y;
        let pan = self.pan.and_then(|t| {
            // dot = h cos(d), cross = h sin(d) for the pan offset d.
            let dot = aim.cos_pan * p.x + aim.sin_pan * p.y;
            let cross = aim.cos_pan * p.y - aim.sin_pan * p.x;
            let far = dot < 0.0 || dot * dot < h_sq * t.cos_sq;
            // Away from the wrap at half a turn (|sin d| > 1e-6), the sign
            // of the cross product is the sign of the wrapped offset.
            let signed = cross * cross > h_sq * 1e-12;
            (far && signed).then_some(cross.signum())
        });
        let tilt = self.tilt.and_then(|t| {
            // In the vertical plane through p: (h, z) against the gun's
            // (cos tilt, sin tilt); c = |p| sin(elevation - tilt).
            let h = h_sq.sqrt();
            let c = aim.cos_tilt * p.z - aim.sin_tilt * h;
            let far = c * c > (h_sq + p.z * p.z) * t.sin_sq;
            // The elevation limit must not stop the axis short of the threshold.
            let (lo, hi) = range;
            let room = if c > 0.0 {
                hi - s.tilt > t.angle
            } else {
                s.tilt - lo > t.angle
            };
            (far && room).then_some(c.signum())
        });
        (pan, tilt)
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
    /// `s0.aim()` and `s1.aim()`, when the caller passed them.
    end_aims: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// The sub-samples of one sub-step count: `aims[start..=start + samples]`.
#[derive(Debug, Clone, Copy)]
struct Span {
    samples: usize,
    start: usize,
}

/// A test that rules out a kill under the angular rule without the
/// sub-samples. Every sampled aim is within angle `b` of the first aim `a0`
/// (`b` bounds the barrel's path), so a kill at a sampled drone position `q`
/// needs `angle(a0, q) <= tol + b`, i.e. `a0 . q >= cos(tol + b) |q|`. Since
/// `a . q <= max(a0 . p0, a0 . p1)` on the step and
/// `|q| >= |p1| - |p1 - p0|`, no sample can be within the tolerance if the
/// first term stays below `c (|p1| - |p1 - p0|)`, with
/// `c = cos(tol) (1 - b^2 / 2) - sin(tol) b <= cos(tol + b)` (no libm call).
/// Lengths are bounded without square roots (the 1-norm bounds the step from
/// above) and a relative slack of 1e-6 covers all rounding, so a miss here is
/// always a miss under the exact per-sample test.
#[derive(Debug, Clone, Copy)]
struct MissBound {
    a0: Vector3<f64>,
    /// `c`, positive (so `tol + b < pi / 2`).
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
    /// `aims`, if the caller has them, are `s0.aim()` and `s1.aim()`: the
    /// sub-samples that fall exactly on either end reuse them.
    pub fn start(
        &mut self,
        turret: &Turret,
        s0: &TurretState,
        s1: &TurretState,
        aims: Option<(Vector3<f64>, Vector3<f64>)>,
    ) {
        self.s0 = Some(*s0);
        self.s1 = Some(*s1);
        self.end_aims = aims;
        self.turned = (s1.pan - s0.pan).abs().max((s1.tilt - s0.tilt).abs());
        self.spans.clear();
        self.fractions.clear();
        self.aims.clear();
        self.bound = None;
        if let KillRule::Angular { .. } = turret.config.kill_rule {
            // Every sampled aim lies on the path of the barrel, whose length
            // is at most |d pan| + |d tilt| (a pan step moves the unit vector
            // by cos(tilt) times it, a tilt step by exactly it); rounding is
            // covered by the padding.
            let path = (s1.pan - s0.pan).abs() + (s1.tilt - s0.tilt).abs();
            let b = path * (1.0 + prefilter::MARGIN) + 1e-12;
            let slack = turret.cos_tolerance * (1.0 - 0.5 * b * b) - turret.sin_tolerance * b;
            self.bound = (slack > 0.0).then(|| MissBound {
                a0: aims.map_or_else(|| s0.aim(), |(a0, _)| a0),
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

    /// The exact test: the kill rule at every sub-sample of the step (the
    /// sampled aims are computed on first need and shared).
    fn sampled_pass(&mut self, turret: &Turret, p0: &Vector3<f64>, p1: &Vector3<f64>) -> bool {
        let span = self.span(turret.samples(self.turned, p1));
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
        let same = |pan: f64, tilt: f64, s: &TurretState| {
            pan.to_bits() == s.pan.to_bits() && tilt.to_bits() == s.tilt.to_bits()
        };
        for k in 0..=samples {
            let f = k as f64 / samples as f64;
            let pan = s0.pan + (s1.pan - s0.pan) * f;
            let tilt = s0.tilt + (s1.tilt - s0.tilt) * f;
            let aim = match self.end_aims {
                Some((a0, _)) if same(pan, tilt, &s0) => a0,
                Some((_, a1)) if same(pan, tilt, &s1) => a1,
                _ => aim_vector(pan, tilt),
            };
            self.fractions.push(f);
            self.aims.push(aim);
        }
        let span = Span { samples, start };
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
        let s = TurretState::at(0.0, 0.0);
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
        let s0 = TurretState::at(0.0, 0.0);
        let s1 = TurretState::at(0.06, 0.0);
        // Neither end of the step is on the drone; the middle is.
        assert!(!t.on_aim_line(&s0.aim(), &p) && !t.on_aim_line(&s1.aim(), &p));
        assert!(t.sweeps_over(&s0, &s1, &p, &p));
        assert!(!t.sweeps_over(&s0, &s0, &p, &p));
    }

    #[test]
    fn the_miss_bound_never_rules_out_a_kill_and_decides_the_clear_misses() {
        // Random barrel steps (up to a 4 deg path, over the top included) and
        // drone steps near the aim line: whenever the bound says "missed",
        // the sub-sampled test must agree. A hovering drone more than
        // tol + path + 0.1 deg off the first aim must be decided by the bound.
        use rand::{RngExt, SeedableRng};
        let t = Turret::new(&TurretConfig {
            tilt_limits: Some((-FRAC_PI_2, PI)),
            ..TurretConfig::default()
        });
        let tol = 1f64.to_radians();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (mut ruled_out, mut clear, mut kills) = (0, 0, 0);
        for _ in 0..200_000 {
            let s0 = TurretState::at(rng.random_range(-PI..PI), rng.random_range(-1.4..2.9));
            let (dp, dt) = (rng.random_range(-0.05..0.05), rng.random_range(-0.02..0.02));
            let s1 = TurretState::at(s0.pan + dp, s0.tilt + dt);
            let off = rng.random_range(0.0..0.12);
            let at = |f: f64| aim_vector(s0.pan + dp * f + off, s0.tilt + dt * f - off);
            // A drone step of up to 0.2 m (20 m/s for 0.01 s) per axis.
            let p0 = at(rng.random_range(0.0..1.0)) * rng.random_range(2.0..60.0);
            let mut step = || rng.random_range(-0.2..0.2);
            let p1 = p0 + Vector3::new(step(), step(), step());
            let mut sweep = Sweep::default();
            sweep.start(&t, &s0, &s1, None);
            let bound = sweep.bound.expect("a short step has a bound");
            let hit = sweep.sampled_pass(&t, &p0, &p1);
            kills += usize::from(hit);
            if bound.certainly_missed(&p0, &p1) {
                assert!(!hit, "bound ruled out a kill: {s0:?} {s1:?} {p0:?} {p1:?}");
                ruled_out += 1;
            }
            let a0 = s0.aim();
            let angle = |p: &Vector3<f64>| (a0.dot(p) / p.norm()).clamp(-1.0, 1.0).acos();
            let margin = tol + dp.abs() + dt.abs() + 0.1f64.to_radians();
            if angle(&p1) > margin {
                clear += 1;
                assert!(
                    bound.certainly_missed(&p1, &p1),
                    "clear miss left to the samples"
                );
            }
        }
        assert!(
            kills > 1000 && ruled_out > 10_000 && clear > 0,
            "{kills} {ruled_out} {clear}"
        );
        // The worst case: a pan step along the horizon (its path is exactly
        // the angle turned) and a hovering drone just inside the tolerance
        // beyond its end, tol + path - 1e-4 rad from the first aim.
        for k in 0..1000 {
            let dp = 0.001 + 0.04 * f64::from(k) / 1000.0;
            let (s0, s1) = (TurretState::at(0.3, 0.0), TurretState::at(0.3 + dp, 0.0));
            let p = aim_vector(0.3 + dp + tol - 1e-4, 0.0) * 30.0;
            let mut sweep = Sweep::default();
            sweep.start(&t, &s0, &s1, None);
            assert!(
                sweep.sampled_pass(&t, &p, &p),
                "dp {dp}: the drone is on the aim line"
            );
            assert!(
                !sweep.bound.unwrap().certainly_missed(&p, &p),
                "dp {dp}: ruled out"
            );
        }
    }

    #[test]
    fn the_tour_visits_every_drone_in_rule_order_at_the_rate_limits() {
        // On the horizon at pans 1.5, 0.5, 1.0 rad and a second drone at 0.5:
        // from pan 0 the nearest-first tour sweeps 0 -> 1.5 rad once,
        // 1.5 / pan_rate; a drone at 40 deg up then adds its tilt.
        let t = turret();
        let level = [1.5, 0.5, 1.0, 0.5].map(|pan| aim_vector(pan, 0.0) * 30.0);
        let s = TurretState::at(0.0, 0.0);
        let w = t.config.pan_rate;
        assert!((t.tour_time(&s, &level) - 1.5 / w).abs() < 1e-12);
        let mut more = level.to_vec();
        more.push(aim_vector(1.5, 40f64.to_radians()) * 30.0);
        let expected = 1.5 / w + 40f64.to_radians() / t.config.tilt_rate;
        assert!((t.tour_time(&s, &more) - expected).abs() < 1e-12);
        assert_eq!(t.tour_time(&s, &[]), 0.0);
    }

    #[test]
    fn the_prefiltered_slew_is_the_exact_slew_bit_for_bit() {
        // Random gun states and targets, dense near the saturation offsets
        // (the rate step, and under an acceleration limit the braking
        // offset) and near half a turn, for each slew model: the slew with
        // the saturation prefilter must give the exact slew's state, and
        // the prefilter must decide most far targets.
        use rand::{RngExt, SeedableRng};
        let dt = 0.01;
        let models = [
            TurretConfig::default(),
            TurretConfig {
                slew_acceleration: Some((200f64.to_radians(), 600f64.to_radians())),
                ..TurretConfig::default()
            },
            TurretConfig {
                tilt_limits: Some((-25f64.to_radians(), 85f64.to_radians())),
                ..TurretConfig::default()
            },
            TurretConfig {
                tilt_limits: Some((-FRAC_PI_2, PI)),
                ..TurretConfig::default()
            },
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for cfg in models {
            let t = Turret::new(&cfg);
            let limits = t.slew_limits(dt);
            let (lo, hi) = t.tilt_range();
            let sat = [t.config.pan_rate * dt, 0.58, 0.19, PI];
            let mut decided = 0;
            for k in 0..100_000 {
                let tilt = rng.random_range(lo..hi.min(FRAC_PI_2));
                let s = TurretState {
                    pan: rng.random_range(-40.0..40.0),
                    tilt,
                    pan_speed: rng.random_range(-2.0..2.0),
                    tilt_speed: rng.random_range(-2.0..2.0),
                };
                // Offsets spread widely, or within 1e-7 of a threshold.
                let mut offset = |range: f64| {
                    if k % 2 == 0 {
                        rng.random_range(-range..range)
                    } else {
                        let edge = sat[rng.random_range(0..sat.len())];
                        let sign = if rng.random_range(0.0..1.0) < 0.5 {
                            -1.0
                        } else {
                            1.0
                        };
                        sign * (edge + rng.random_range(-1e-7..1e-7))
                    }
                };
                let pan = s.pan + offset(PI);
                let elevation = (s.tilt + offset(1.2)).clamp(-1.5, 1.5);
                let p = aim_vector(pan, elevation) * rng.random_range(0.5..200.0);
                let exact = t.slew_towards(&s, &p, dt);
                let fast = t.slew_towards_from(&s, &Aim::of(&s), &limits, &p, dt);
                let bits =
                    |x: &TurretState| [x.pan, x.tilt, x.pan_speed, x.tilt_speed].map(f64::to_bits);
                assert_eq!(bits(&exact), bits(&fast), "{cfg:?} {s:?} {p:?}");
                decided += usize::from(limits.beyond(&s, &Aim::of(&s), &p, (lo, hi)).0.is_some());
            }
            let over = hi > FRAC_PI_2;
            assert!(
                over == (decided == 0) && (over || decided > 30_000),
                "{decided} pan offsets decided"
            );
        }
        assert_eq!(
            Aim::of(&TurretState::at(0.7, -0.2)).dir,
            aim_vector(0.7, -0.2)
        );
    }

    #[test]
    fn the_pruned_target_choice_is_the_exact_one() {
        // Random gun states and drone sets, with exact ties (repeated
        // drones, a drone on the barrel's far side) and drones dead: the
        // pruned choice must be the reference rule's, for every rule and
        // with or without tilt limits and over the top.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut too_high = 0;
        for rule in [
            TargetRule::PanTiltTime,
            TargetRule::Geodesic,
            TargetRule::Range,
            TargetRule::HighLatitude,
        ] {
            for limits in [None, Some((-0.4, 1.4)), Some((-FRAC_PI_2, PI))] {
                let t = Turret::new(&TurretConfig {
                    target_rule: rule,
                    tilt_limits: limits,
                    ..TurretConfig::default()
                });
                for _ in 0..3000 {
                    let s =
                        TurretState::at(rng.random_range(-9.0..9.0), rng.random_range(-0.4..1.4));
                    let n = rng.random_range(1..30);
                    let mut drones: Vec<Vector3<f64>> = (0..n)
                        .map(|_| {
                            let (pan, tilt) =
                                (rng.random_range(-PI..PI), rng.random_range(-1.5..1.5));
                            aim_vector(pan, tilt) * rng.random_range(1.0..100.0)
                        })
                        .collect();
                    let copy = drones[rng.random_range(0..n)];
                    drones.push(copy);
                    drones.push(aim_vector(s.pan + PI, -s.tilt) * 10.0);
                    drones.push(s.aim() * 20.0);
                    let alive: Vec<bool> = drones
                        .iter()
                        .map(|_| rng.random_range(0.0..1.0) < 0.8)
                        .collect();
                    let exact = t.select_target(&s, &drones, &alive);
                    let fast = t.select_target_from(&s, &Aim::of(&s), &drones, &alive);
                    assert_eq!(exact, fast, "{rule:?} {limits:?} {s:?}");
                    // The bound serves only where the barrel cannot go over the top.
                    if t.tilt_range().1 <= FRAC_PI_2 {
                        let aim = Aim::of(&s);
                        too_high += drones
                            .iter()
                            .filter(|p| t.slew_time_bound(&aim, p) > t.pan_tilt_time(&s, p))
                            .count();
                    }
                }
            }
        }
        assert_eq!(too_high, 0, "a bound above the exact slew time");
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

    /// Steps of `dt` until the gun rests on the fixed `target`.
    fn time_to_settle(t: &Turret, s: TurretState, target: &Vector3<f64>, dt: f64) -> f64 {
        let mut s = s;
        let mut steps = 0;
        while (t.offsets_to(&s, target) != (0.0, 0.0) || s.pan_speed != 0.0) && steps < 100_000 {
            s = t.slew_towards(&s, target, dt);
            steps += 1;
        }
        steps as f64 * dt
    }

    #[test]
    fn slew_acceleration_follows_the_trapezoid_and_vanishes_in_the_limit() {
        // Pan only, from rest at 0 to a fixed target at pan `angle`. With rate
        // w and acceleration a the quickest rest-to-rest slew takes
        // angle / w + w / a if angle >= w^2 / a (trapezoid), else 2 sqrt(angle / a)
        // (triangle). The discrete braking law stays within a few steps of it.
        let dt = 0.01;
        let w = 115f64.to_radians();
        for (angle, accel) in [(2.5f64, 4.0f64), (0.5, 4.0), (1.2, 2.0), (3.0, 20.0)] {
            let t = Turret::new(&TurretConfig {
                slew_acceleration: Some((accel, accel)),
                ..TurretConfig::default()
            });
            let target = aim_vector(angle, 0.0) * 30.0;
            let expected = if angle >= w * w / accel {
                angle / w + w / accel
            } else {
                2.0 * (angle / accel).sqrt()
            };
            let took = time_to_settle(&t, t.initial_state(), &target, dt);
            assert!(
                (took - expected).abs() <= 3.0 * dt,
                "angle {angle}, accel {accel}: {took} s vs {expected} s"
            );
            let rate_only = turret().pan_tilt_time(&t.initial_state(), &target);
            assert!(took > rate_only, "slower than the rate-only model");
        }
        // A huge acceleration limit is the rate-only model again.
        let fast = Turret::new(&TurretConfig {
            slew_acceleration: Some((1e9, 1e9)),
            ..TurretConfig::default()
        });
        let (rate_only, target) = (turret(), Vector3::new(-3.0, 2.0, 4.0));
        let (mut a, mut b) = (fast.initial_state(), rate_only.initial_state());
        for _ in 0..300 {
            a = fast.slew_towards(&a, &target, dt);
            b = rate_only.slew_towards(&b, &target, dt);
            assert!((a.pan - b.pan).abs() < 1e-9 && (a.tilt - b.tilt).abs() < 1e-9);
        }
    }

    #[test]
    fn over_the_top_reaches_a_drone_behind_and_above_by_tilting() {
        // Gun at pan 0, 80 deg up; drone at pan 180 deg, 80 deg up (20 deg
        // past the zenith from the gun). Without swinging over the top the
        // gun must pan 180 deg (pi / w = 1.565 s); with it, tilting 20 deg to
        // an elevation of 100 deg does (20 deg / w = 0.174 s).
        let w = 115f64.to_radians();
        let drone = aim_vector(PI, 80f64.to_radians()) * 25.0;
        let gun = TurretState::at(0.0, 80f64.to_radians());
        let plain = turret();
        let over = Turret::new(&TurretConfig {
            tilt_limits: Some((-FRAC_PI_2, PI)),
            ..TurretConfig::default()
        });
        let expect_plain = PI / w;
        let expect_over = 20f64.to_radians() / w;
        assert!((plain.pan_tilt_time(&gun, &drone) - expect_plain).abs() < 1e-9);
        assert!((over.pan_tilt_time(&gun, &drone) - expect_over).abs() < 1e-9);
        // Slewing there, the barrel passes the zenith and ends on the drone.
        let dt = 0.01;
        let mut s = gun;
        let mut steps = 0;
        while over.offsets_to(&s, &drone) != (0.0, 0.0) {
            s = over.slew_towards(&s, &drone, dt);
            steps += 1;
        }
        assert!((steps as f64 * dt - expect_over).abs() <= dt);
        assert!(s.tilt > FRAC_PI_2 && over.on_aim_line(&s.aim(), &drone));
        // A limit below the turned-round elevation keeps the ordinary pointing.
        let short = Turret::new(&TurretConfig {
            tilt_limits: Some((-FRAC_PI_2, 95f64.to_radians())),
            ..TurretConfig::default()
        });
        assert!((short.pan_tilt_time(&gun, &drone) - expect_plain).abs() < 1e-9);
    }

    #[test]
    fn kill_tolerance_decides_a_near_miss() {
        // A still gun, a drone 0.75 deg off the aim line at 40 m.
        let gun = TurretState::at(0.0, 0.0);
        let drone = aim_vector(0.75f64.to_radians(), 0.0) * 40.0;
        let with = |deg: f64| {
            Turret::new(&TurretConfig {
                kill_rule: KillRule::Angular {
                    tolerance: deg.to_radians(),
                },
                ..TurretConfig::default()
            })
        };
        assert!(with(1.0).sweeps_over(&gun, &gun, &drone, &drone));
        assert!(!with(0.5).sweeps_over(&gun, &gun, &drone, &drone));
    }

    #[test]
    fn range_rule_picks_the_closest_drone() {
        // a: on the aim line but 50 m out; b: 10 m out, 90 deg round.
        let a = Vector3::new(50.0, 0.0, 0.0);
        let b = Vector3::new(0.0, 10.0, 0.0);
        let s = TurretState::at(0.0, 0.0);
        let pick = |rule| {
            Turret::new(&TurretConfig {
                target_rule: rule,
                ..TurretConfig::default()
            })
            .select_target(&s, &[a, b], &[true, true])
        };
        assert_eq!(pick(TargetRule::PanTiltTime), Some(0));
        assert_eq!(pick(TargetRule::Geodesic), Some(0));
        assert_eq!(pick(TargetRule::Range), Some(1));
        assert_eq!(pick(TargetRule::HighLatitude), Some(0));
    }

    #[test]
    fn high_latitude_rule_picks_the_highest_drone_and_breaks_ties_by_slew_time() {
        // Brute force over random sets: the pick has the highest elevation,
        // and no drone as high is quicker to slew to.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let t = Turret::new(&TurretConfig {
            target_rule: TargetRule::HighLatitude,
            ..TurretConfig::default()
        });
        let elev = |p: &Vector3<f64>| (p.z / p.norm()).asin();
        for _ in 0..2000 {
            let s = TurretState::at(rng.random_range(-3.0..3.0), rng.random_range(-0.4..1.4));
            let n = rng.random_range(1..20);
            // a few rows of equal elevation, as in a formation
            let rows = [0.0, 0.3, 0.7];
            let drones: Vec<Vector3<f64>> = (0..n)
                .map(|_| {
                    let tilt = rows[rng.random_range(0..3)];
                    aim_vector(rng.random_range(-PI..PI), tilt) * rng.random_range(5.0..80.0)
                })
                .collect();
            let alive: Vec<bool> = drones
                .iter()
                .map(|_| rng.random_range(0.0..1.0) < 0.8)
                .collect();
            let pick = t.select_target(&s, &drones, &alive);
            let live: Vec<usize> = (0..n).filter(|&i| alive[i]).collect();
            let Some(k) = pick else {
                assert!(live.is_empty());
                continue;
            };
            let top = live
                .iter()
                .map(|&i| elev(&drones[i]))
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(elev(&drones[k]) > top - 1e-6, "not the highest");
            for &i in &live {
                if elev(&drones[i]) > top - 1e-6 {
                    assert!(t.pan_tilt_time(&s, &drones[k]) <= t.pan_tilt_time(&s, &drones[i]));
                }
            }
        }
    }
}
