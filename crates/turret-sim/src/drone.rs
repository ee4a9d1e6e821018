//! Quadrotor point-mass model and its force-direction controller.
//!
//! The paper's force balance (Sec. III-B): thrust `T` plus weight `F_w` gives
//! the net force `F_n`; at top speed the drag `F_d` cancels it. The strategy
//! only decides the *direction* of the desired net force; [`DroneModel`] turns
//! it into the largest feasible net force along that direction (thrust bounded
//! by thrust-to-weight, thrust axis tilted at most `max_tilt`), and then into a
//! thrust magnitude and attitude. The attitude follows its command at a
//! bounded tilt rate, which is the model's inertia.

use nalgebra::{Vector2, Vector3};

pub use crate::angles::wrap_angle;
use crate::config::{DroneConfig, GRAVITY};
use crate::prefilter;
pub use crate::separation::{separation_among, separation_force};

/// The kinematic state of one drone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DroneState {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    /// Unit thrust axis (body z).
    pub thrust_axis: Vector3<f64>,
    /// Current thrust magnitude, N.
    pub thrust: f64,
    /// Unit horizontal direction of the nose, `(cos yaw, sin yaw)`. Kept as a
    /// vector so that turning it needs no `atan2` per step; [`DroneState::yaw`]
    /// gives the angle when a pose is shown.
    pub heading: Vector2<f64>,
}

impl DroneState {
    /// Hovering at rest at `position`, facing `yaw`.
    pub fn hover(position: Vector3<f64>, yaw: f64, weight: f64) -> Self {
        let (sin, cos) = yaw.sin_cos();
        Self {
            position,
            velocity: Vector3::zeros(),
            thrust_axis: Vector3::z(),
            thrust: weight,
            heading: Vector2::new(cos, sin),
        }
    }

    /// Heading, rad, in [-pi, pi] (the angle of [`DroneState::heading`]).
    pub fn yaw(&self) -> f64 {
        self.heading.y.atan2(self.heading.x)
    }

    /// Angle of the thrust axis from vertical, rad.
    pub fn tilt(&self) -> f64 {
        self.thrust_axis.z.clamp(-1.0, 1.0).acos()
    }
}

/// What the controller asks of the motors for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Desired thrust vector, N (its direction is the attitude command).
    pub thrust: Vector3<f64>,
}

/// Drone parameters with the derived constants (weight, drag coefficients,
/// and the trigonometry of the tilt limit, computed once instead of per step).
#[derive(Debug, Clone, PartialEq)]
pub struct DroneModel {
    pub config: DroneConfig,
    pub weight: f64,
    pub max_thrust: f64,
    /// Linear drag coefficient, N s/m.
    pub drag_linear: f64,
    /// Quadratic drag coefficient, N s^2/m^2.
    pub drag_quadratic: f64,
    tilt: TiltLimit,
    weight_sq: f64,
    max_thrust_sq: f64,
}

/// `tan`, `cos` and `sin` of the maximum tilt.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TiltLimit {
    tan: f64,
    cos: f64,
    sin: f64,
}

/// The per-step constants of a fixed time step `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStep {
    dt: f64,
    /// Largest turn of the thrust axis in one step, rad.
    max_turn: f64,
    /// Cosine above which the axis reaches its command in one step.
    cos_reachable: f64,
    dt_over_mass: f64,
    yaw_turn: YawTurn,
    /// Whether to turn the nose (see [`TimeStep::without_yaw`]).
    yaw: bool,
}

/// The largest turn of the nose in one step, as the rotation that makes it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct YawTurn {
    cos: f64,
    sin: f64,
    /// The turn is half a revolution or more: any heading is reached at once.
    whole: bool,
}

impl YawTurn {
    fn new(max_step: f64) -> Self {
        let (sin, cos) = max_step.sin_cos();
        Self {
            cos,
            sin,
            whole: max_step >= std::f64::consts::PI,
        }
    }
}

impl TimeStep {
    /// The same step without the yaw update. The dynamics are yaw-symmetric,
    /// so the yaw only orients the recorded pose; a run that records no pose
    /// skips its `atan2`, and every position and velocity stays the same.
    pub fn without_yaw(self) -> Self {
        Self { yaw: false, ..self }
    }
}

impl DroneModel {
    pub fn new(config: &DroneConfig) -> Self {
        let weight = config.mass * GRAVITY;
        let max_thrust = config.thrust_to_weight * weight;
        let mut model = Self {
            config: config.clone(),
            weight,
            max_thrust,
            drag_linear: 0.0,
            drag_quadratic: 0.0,
            tilt: TiltLimit {
                tan: config.max_tilt.tan(),
                cos: config.max_tilt.cos(),
                sin: config.max_tilt.sin(),
            },
            weight_sq: weight * weight,
            max_thrust_sq: max_thrust.powi(2),
        };
        // Drag is chosen so that the largest level net force balances it
        // exactly at the stated top speed.
        let level = model.max_net_force(&Vector3::x());
        let v = config.top_speed;
        model.drag_linear = config.drag_linear_share * level / v;
        model.drag_quadratic = (1.0 - config.drag_linear_share) * level / (v * v);
        model
    }

    /// The constants of stepping this drone at a fixed `dt`.
    pub fn time_step(&self, dt: f64) -> TimeStep {
        let max_turn = self.config.max_tilt_rate * dt;
        TimeStep {
            dt,
            max_turn,
            cos_reachable: prefilter::cos_certainly_at_most(max_turn),
            dt_over_mass: dt / self.config.mass,
            yaw_turn: YawTurn::new(self.config.max_yaw_rate * dt),
            yaw: true,
        }
    }

    /// Largest `s >= 0` such that `s * dir` is a feasible net force: the thrust
    /// `s * dir + W z` stays within `max_thrust` and within `max_tilt` of vertical.
    #[inline]
    pub fn max_net_force(&self, dir: &Vector3<f64>) -> f64 {
        let w = self.weight;
        let nz = dir.z;
        let nh = (dir.x * dir.x + dir.y * dir.y).sqrt();
        // |s n + W z|^2 <= T_max^2, a quadratic in s with roots of opposite sign.
        let disc = (w * nz).powi(2) - self.weight_sq + self.max_thrust_sq;
        let by_thrust = -w * nz + disc.max(0.0).sqrt();
        // s nh <= tan(max_tilt) (s nz + W): binding only when the left side grows faster.
        let tan_tilt = self.tilt.tan;
        let slope = nh - tan_tilt * nz;
        let by_tilt = if slope > 1e-12 {
            tan_tilt * w / slope
        } else {
            f64::INFINITY
        };
        by_thrust.min(by_tilt).max(0.0)
    }

    /// Thrust and attitude that realise the largest net force along `desired`
    /// (scaled by `effort` in [0, 1]); a zero direction means hover.
    #[inline]
    pub fn command(&self, desired: &Vector3<f64>, effort: f64) -> Command {
        let net = match desired.try_normalize(1e-12) {
            Some(dir) => dir * (effort.clamp(0.0, 1.0) * self.max_net_force(&dir)),
            None => Vector3::zeros(),
        };
        Command {
            thrust: net + Vector3::z() * self.weight,
        }
    }

    /// Drag force at `velocity` (linear plus quadratic, opposing motion).
    pub fn drag(&self, velocity: &Vector3<f64>) -> Vector3<f64> {
        -velocity * (self.drag_linear + self.drag_quadratic * velocity.norm())
    }

    /// Advances one drone by `dt` under `cmd` (semi-implicit Euler).
    pub fn step(&self, s: &mut DroneState, cmd: &Command, dt: f64) {
        self.advance(s, cmd, &self.time_step(dt));
    }

    /// [`DroneModel::step`] with the per-step constants computed once.
    pub fn advance(&self, s: &mut DroneState, cmd: &Command, k: &TimeStep) {
        self.fly(s, cmd, k);
        if k.yaw {
            s.heading = next_heading(s, &k.yaw_turn);
        }
    }

    /// [`DroneModel::advance`] for `drones[live[r]]` under `commands[r]`. The
    /// yaw is updated in a second pass: each drone gets the same operations,
    /// but the passes are short and independent across drones, so their
    /// latencies overlap.
    pub fn advance_all(
        &self,
        drones: &mut [DroneState],
        live: &[usize],
        commands: &[Command],
        k: &TimeStep,
    ) {
        for (&i, cmd) in live.iter().zip(commands) {
            self.fly(&mut drones[i], cmd, k);
        }
        if k.yaw {
            for &i in live {
                drones[i].heading = next_heading(&drones[i], &k.yaw_turn);
            }
        }
    }

    /// Attitude, thrust, velocity and position for one step (not the yaw).
    #[inline(always)]
    fn fly(&self, s: &mut DroneState, cmd: &Command, k: &TimeStep) {
        let axis_cmd = cmd.thrust.try_normalize(1e-12).unwrap_or_else(Vector3::z);
        s.thrust_axis = rotate_towards(&s.thrust_axis, &axis_cmd, k);
        s.thrust_axis = self.clamp_tilt(&s.thrust_axis);
        // While the attitude lags its command, thrust only the desired thrust's
        // component along the actual axis (standard quadrotor practice), so a
        // turn does not make the drone climb.
        s.thrust = cmd.thrust.dot(&s.thrust_axis).clamp(0.0, self.max_thrust);
        let force = s.thrust_axis * s.thrust - Vector3::z() * self.weight + self.drag(&s.velocity);
        s.velocity += force * k.dt_over_mass;
        s.position += s.velocity * k.dt;
    }

    /// Pulls a unit axis back onto the cone of half-angle `max_tilt` around +z.
    fn clamp_tilt(&self, axis: &Vector3<f64>) -> Vector3<f64> {
        if axis.z >= self.tilt.cos {
            return *axis;
        }
        let horizontal = Vector3::new(axis.x, axis.y, 0.0)
            .try_normalize(1e-12)
            .unwrap_or_else(Vector3::x);
        horizontal * self.tilt.sin + Vector3::z() * self.tilt.cos
    }
}

/// The nose turns toward the horizontal velocity at the bounded yaw rate
/// (the dynamics are yaw-symmetric, so this only matters for the pose).
///
/// The same rule as stepping the angle (`yaw += clamp(wrap(atan2(v) - yaw),
/// -max, max)`), done on the unit heading: within reach, the nose takes the
/// velocity's direction; otherwise it turns by the largest step toward it,
/// counter-clockwise when the velocity is exactly behind (as `wrap` maps
/// -pi to pi). No `atan2` per step.
fn next_heading(s: &DroneState, turn: &YawTurn) -> Vector2<f64> {
    let (vx, vy) = (s.velocity.x, s.velocity.y);
    let speed_sq = vx * vx + vy * vy;
    let slow = match prefilter::longer_than(speed_sq, 0.5) {
        Some(longer) => !longer,
        None => vx.hypot(vy) < 0.5,
    };
    if slow {
        return s.heading;
    }
    let to = Vector2::new(vx, vy) / speed_sq.sqrt();
    let h = s.heading;
    if turn.whole || h.dot(&to) >= turn.cos {
        return to;
    }
    let sin = if h.perp(&to) >= 0.0 {
        turn.sin
    } else {
        -turn.sin
    };
    Vector2::new(h.x * turn.cos - h.y * sin, h.x * sin + h.y * turn.cos)
}

/// Rotates unit vector `from` toward unit vector `to` by at most `k.max_turn`.
fn rotate_towards(from: &Vector3<f64>, to: &Vector3<f64>, k: &TimeStep) -> Vector3<f64> {
    let cos = from.dot(to);
    // Within reach (the common case in steady flight): no acos needed.
    if cos >= k.cos_reachable {
        return *to;
    }
    let angle = cos.clamp(-1.0, 1.0).acos();
    let max_angle = k.max_turn;
    if angle <= max_angle || angle < 1e-12 {
        return *to;
    }
    // Spherical interpolation by the fraction of the arc allowed this step.
    let t = max_angle / angle;
    let sin = angle.sin();
    ((from * ((1.0 - t) * angle).sin() + to * (t * angle).sin()) / sin).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> DroneModel {
        DroneModel::new(&DroneConfig::default())
    }

    /// Feasibility of a thrust vector, checked directly (not via the closed form).
    fn feasible(m: &DroneModel, thrust: &Vector3<f64>) -> bool {
        let tilt = (thrust.z / thrust.norm()).clamp(-1.0, 1.0).acos();
        thrust.norm() <= m.max_thrust * (1.0 + 1e-9)
            && thrust.z >= 0.0
            && tilt <= m.config.max_tilt + 1e-9
    }

    #[test]
    fn max_net_force_matches_a_brute_force_scan() {
        let m = model();
        for k in 0..40 {
            // Directions over a spiral on the sphere, including straight up and down.
            let z = -1.0 + 2.0 * k as f64 / 39.0;
            let a = 2.4 * k as f64;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let dir = Vector3::new(r * a.cos(), r * a.sin(), z);
            let step = m.weight * 1e-4;
            let mut s = 0.0;
            while feasible(&m, &(dir * (s + step) + Vector3::z() * m.weight)) {
                s += step;
            }
            let closed = m.max_net_force(&dir);
            assert!(
                (closed - s).abs() <= 2.0 * step,
                "dir {dir:?}: closed {closed} vs scan {s}"
            );
        }
    }

    #[test]
    fn reaches_top_speed_and_respects_limits() {
        let m = model();
        let dt = 0.01;
        let mut s = DroneState::hover(Vector3::new(0.0, 0.0, 50.0), 2.0, m.weight);
        let goal_dir = Vector3::new(1.0, 1.0, 0.0).normalize();
        let mut max_speed: f64 = 0.0;
        for _ in 0..3000 {
            let before = s;
            let cmd = m.command(&goal_dir, 1.0);
            m.step(&mut s, &cmd, dt);
            let turned = before
                .thrust_axis
                .dot(&s.thrust_axis)
                .clamp(-1.0, 1.0)
                .acos();
            assert!(
                turned <= m.config.max_tilt_rate * dt + 1e-9,
                "tilt rate {}",
                turned / dt
            );
            assert!(s.tilt() <= m.config.max_tilt + 1e-9, "tilt {}", s.tilt());
            assert!(s.thrust <= m.max_thrust + 1e-9 && s.thrust >= 0.0);
            assert!(wrap_angle(s.yaw() - before.yaw()).abs() <= m.config.max_yaw_rate * dt + 1e-9);
            max_speed = max_speed.max(s.velocity.norm());
        }
        let v = m.config.top_speed;
        assert!(
            (s.velocity.norm() - v).abs() < 0.01 * v,
            "final speed {}",
            s.velocity.norm()
        );
        assert!(max_speed < 1.01 * v, "overshoot {max_speed}");
        assert!(
            s.velocity.normalize().dot(&goal_dir) > 0.999,
            "flies along the net force"
        );
        assert!(
            (s.position.z - 50.0).abs() < 1.0,
            "level flight holds height: {}",
            s.position.z
        );
        assert!(
            wrap_angle(s.yaw() - std::f64::consts::FRAC_PI_4).abs() < 0.01,
            "nose follows velocity"
        );
    }

    /// The rule the heading implements, on the angle: the nose turns toward
    /// the horizontal velocity by at most `max_step` (the simulator's yaw
    /// update before it kept the heading as a vector).
    fn angle_rule(yaw: f64, v: &Vector3<f64>, max_step: f64) -> f64 {
        if v.x.hypot(v.y) < 0.5 {
            return yaw;
        }
        let error = wrap_angle(v.y.atan2(v.x) - yaw);
        wrap_angle(yaw + error.clamp(-max_step, max_step))
    }

    #[test]
    fn the_heading_follows_the_angle_rule() {
        // Velocities that swing, reverse, stop and turn faster than the yaw
        // rate, stepped side by side with the rule on the angle.
        let dt = 0.01;
        let m = model();
        let k = m.time_step(dt);
        let max_step = m.config.max_yaw_rate * dt;
        let mut s = DroneState::hover(Vector3::zeros(), 2.5, m.weight);
        let mut yaw = 2.5;
        let mut turned = 0;
        for step in 0..20_000 {
            let t = step as f64 * dt;
            let speed = 6.0 * (0.3 * t).sin() + 0.2;
            let course = 4.0 * (0.11 * t).sin() + 9.0 * (0.05 * t).cos();
            s.velocity = Vector3::new(speed * course.cos(), speed * course.sin(), 1.0);
            s.heading = next_heading(&s, &k.yaw_turn);
            let before = yaw;
            yaw = angle_rule(yaw, &s.velocity, max_step);
            turned += usize::from((wrap_angle(yaw - before).abs() - max_step).abs() < 1e-12);
            assert!(
                wrap_angle(s.yaw() - yaw).abs() < 1e-9,
                "step {step}: heading {} vs angle rule {yaw}",
                s.yaw()
            );
            assert!((s.heading.norm() - 1.0).abs() < 1e-12);
        }
        assert!(
            turned > 1000,
            "the rate limit was exercised: {turned} steps"
        );
    }

    #[test]
    fn zero_direction_hovers() {
        let m = model();
        let mut s = DroneState::hover(Vector3::new(1.0, 2.0, 3.0), 0.0, m.weight);
        for _ in 0..500 {
            m.step(&mut s, &m.command(&Vector3::zeros(), 1.0), 0.01);
        }
        assert!((s.position - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-9);
    }

    /// Level flight from hover at full effort until the speed settles.
    fn terminal_speed(config: &DroneConfig) -> f64 {
        let m = DroneModel::new(config);
        let mut s = DroneState::hover(Vector3::new(0.0, 0.0, 50.0), 0.0, m.weight);
        for _ in 0..6000 {
            let cmd = m.command(&Vector3::x(), 1.0);
            m.step(&mut s, &cmd, 0.01);
        }
        s.velocity.norm()
    }

    #[test]
    fn top_speed_option_sets_the_level_terminal_speed() {
        // The paper's 5 m/s (Sec. III), the default 12 m/s and a fast 18 m/s:
        // integrating to steady state must land on the configured speed,
        // which only the drag derivation links to the dynamics.
        for v in [5.0, 12.0, 18.0] {
            let cfg = DroneConfig {
                top_speed: v,
                ..DroneConfig::default()
            };
            let reached = terminal_speed(&cfg);
            assert!(
                (reached - v).abs() < 0.005 * v,
                "{v} m/s: reached {reached}"
            );
        }
    }

    #[test]
    fn thrust_to_weight_sets_the_climb_acceleration_of_one_step() {
        // From hover, full effort straight up: thrust T = TWR m g, so the
        // first step gains (TWR - 1) g dt of vertical speed (no drag at rest).
        let dt = 0.01;
        for twr in [1.5, 3.0, 5.0] {
            let m = DroneModel::new(&DroneConfig {
                thrust_to_weight: twr,
                ..DroneConfig::default()
            });
            let mut s = DroneState::hover(Vector3::zeros(), 0.0, m.weight);
            m.step(&mut s, &m.command(&Vector3::z(), 1.0), dt);
            let expected = (twr - 1.0) * GRAVITY * dt;
            assert!(
                (s.velocity.z - expected).abs() < 1e-12 * expected.max(1.0),
                "TWR {twr}: {} vs {expected}",
                s.velocity.z
            );
            assert!(s.velocity.x.abs() < 1e-15 && s.velocity.y.abs() < 1e-15);
        }
    }

    #[test]
    fn max_tilt_sets_the_level_acceleration_of_one_step() {
        // Already banked at the tilt limit and at rest, a level command keeps
        // the height (vertical thrust = weight) and accelerates by g tan(tilt).
        let dt = 0.01;
        for tilt_deg in [30.0f64, 45.0, 65.0] {
            let tilt = tilt_deg.to_radians();
            let m = DroneModel::new(&DroneConfig {
                max_tilt: tilt,
                ..DroneConfig::default()
            });
            let mut s = DroneState::hover(Vector3::zeros(), 0.0, m.weight);
            s.thrust_axis = Vector3::new(tilt.sin(), 0.0, tilt.cos());
            m.step(&mut s, &m.command(&Vector3::x(), 1.0), dt);
            let expected = GRAVITY * tilt.tan() * dt;
            assert!(
                (s.velocity.x - expected).abs() < 1e-9 * expected,
                "{tilt_deg} deg: {} vs {expected}",
                s.velocity.x
            );
            assert!(s.velocity.z.abs() < 1e-12, "holds height: {}", s.velocity.z);
        }
    }
}
