//! Time-stepped check of "a drone near the singularity evades indefinitely".
//!
//! Independent of the closed-form regions: a turret at the origin steps its
//! joints toward the drone's current direction under rate limits, while the
//! drone circles the pan axis on a horizontal circle (radius `rho`, height
//! `h`). The drone's policy is to keep its azimuth a quarter turn (`lead`)
//! ahead of the turret's pan angle. While it can (its azimuth rate `v / rho`
//! exceeds the pan rate: inside the cylinder) the aim error is at least the
//! drone's polar angle `atan(rho / h)`, whatever the tilt does: the barrel
//! direction `(pan, phi_t)` and the drone direction `(pan + pi/2, phi_d)` have
//! `cos(error) = cos(phi_t) cos(phi_d) <= cos(phi_d)`. Outside the cylinder the
//! turret's pan closes the lead and the drone is caught. A geodesic-rate
//! turret (Fig. 6A) catches the same inside-cylinder drone, because the drone
//! is outside the sphere.
//!
//! "Caught" is judged by the miss distance, the drone's distance from the
//! barrel's line of fire (`r sin(error)`), falling below a catch radius (the
//! drone's size): an angle alone would call a far drone near the axis caught
//! even though the bound above keeps the miss distance at least `rho`.

use crate::regions_3d::kinematics::{JointState, forward};
use nalgebra::{Rotation3, Unit, Vector3};
use std::f64::consts::PI;

pub use turret_numeric::angle::wrap_angle;

/// Per-axis rate-limited pan-tilt turret. Tilt is the polar angle of the
/// barrel and is not joint-limited (the paper's assumption), so every direction
/// has two joint solutions: `(theta, phi)` and `(theta + pi, -phi)`.
#[derive(Debug, Clone, Copy)]
pub struct PanTiltTurret {
    pub pan: f64,
    pub tilt: f64,
    pub pan_rate: f64,
    pub tilt_rate: f64,
}

impl PanTiltTurret {
    pub fn aim(&self) -> Vector3<f64> {
        forward(&JointState::new(self.pan, self.tilt, 1.0))
    }

    /// One step toward the joint solution for `target` that the decoupled
    /// (per-axis, simultaneous) motion reaches soonest.
    pub fn step_toward(&mut self, target: &Vector3<f64>, dt: f64) {
        let q = JointState::reaching(target);
        let options = [(q.pan, q.tilt), (q.pan + PI, -q.tilt)];
        let time = |(p, t): (f64, f64)| {
            (wrap_angle(p - self.pan).abs() / self.pan_rate)
                .max(wrap_angle(t - self.tilt).abs() / self.tilt_rate)
        };
        let best = if time(options[0]) <= time(options[1]) {
            options[0]
        } else {
            options[1]
        };
        let clamp = |e: f64, rate: f64| e.clamp(-rate * dt, rate * dt);
        self.pan = wrap_angle(self.pan + clamp(wrap_angle(best.0 - self.pan), self.pan_rate));
        self.tilt = wrap_angle(self.tilt + clamp(wrap_angle(best.1 - self.tilt), self.tilt_rate));
    }
}

/// Turret whose barrel direction turns along great circles at `rate` (Fig. 6A).
#[derive(Debug, Clone, Copy)]
pub struct GeodesicTurret {
    pub aim: Unit<Vector3<f64>>,
    pub rate: f64,
}

impl GeodesicTurret {
    pub fn step_toward(&mut self, target: &Vector3<f64>, dt: f64) {
        let goal = Unit::new_normalize(*target);
        let angle = self.aim.angle(&goal);
        let turn = angle.min(self.rate * dt);
        if angle <= 0.0 {
            return;
        }
        // turn about aim x goal; when exactly opposite any perpendicular will do
        let axis = Unit::try_new(self.aim.cross(&goal), 1e-12).unwrap_or_else(|| {
            // the basis axis least aligned with the aim is never parallel to it
            let i = self.aim.iamin();
            Unit::new_normalize(self.aim.cross(&Vector3::ith(i, 1.0)))
        });
        self.aim =
            Unit::new_normalize(Rotation3::from_axis_angle(&axis, turn) * self.aim.into_inner());
    }
    /// Azimuth of the barrel (what the drone keeps its lead against).
    pub fn pan(&self) -> f64 {
        self.aim.y.atan2(self.aim.x)
    }
}

/// How the drone moves along its circle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DronePolicy {
    /// Keep the azimuth `lead` ahead of the turret's pan (reacts to the turret).
    KeepLead,
    /// Circle at full speed regardless of the turret (the naive baseline).
    ConstantCircling,
}

/// Drone circling the pan axis and keeping a lead over the turret's pan.
#[derive(Debug, Clone, Copy)]
pub struct CirclingDrone {
    pub radius: f64,
    pub height: f64,
    pub speed: f64,
    pub azimuth: f64,
    /// Desired azimuth offset ahead of the turret's pan (rad).
    pub lead: f64,
    pub policy: DronePolicy,
}

impl CirclingDrone {
    pub fn position(&self) -> Vector3<f64> {
        Vector3::new(
            self.radius * self.azimuth.cos(),
            self.radius * self.azimuth.sin(),
            self.height,
        )
    }
    /// Moves along the circle toward `turret_pan + lead`, at most `v / rho` rad/s.
    pub fn step(&mut self, turret_pan: f64, dt: f64) {
        let max_turn = self.speed / self.radius * dt;
        let want = match self.policy {
            DronePolicy::KeepLead => wrap_angle(turret_pan + self.lead - self.azimuth),
            DronePolicy::ConstantCircling => max_turn,
        };
        self.azimuth = wrap_angle(self.azimuth + want.clamp(-max_turn, max_turn));
    }
}

/// Which turret model chases the drone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurretKind {
    PanTilt,
    Geodesic,
}

/// Parameters of one evasion run.
#[derive(Debug, Clone, Copy)]
pub struct EvasionConfig {
    pub kind: TurretKind,
    pub policy: DronePolicy,
    pub drone_radius: f64,
    pub drone_height: f64,
    pub drone_speed: f64,
    pub lead: f64,
    /// Pan rate; also the geodesic rate for [`TurretKind::Geodesic`] (rad/s).
    pub pan_rate: f64,
    pub tilt_rate: f64,
    pub dt: f64,
    pub horizon: f64,
    /// The drone counts as caught once the miss distance drops below this (m).
    pub catch_distance: f64,
    /// Keep every `record_every`-th step in the trace.
    pub record_every: usize,
}

/// A recorded instant of a run.
#[derive(Debug, Clone, Copy)]
pub struct EvasionSample {
    pub t: f64,
    pub aim_error: f64,
    /// Distance of the drone from the barrel's line of fire (m).
    pub miss_distance: f64,
    pub drone: Vector3<f64>,
    pub aim: Vector3<f64>,
}

/// Outcome of a run.
#[derive(Debug, Clone)]
pub struct EvasionRun {
    pub trace: Vec<EvasionSample>,
    pub caught_at: Option<f64>,
    /// Minimum aim error over the whole run (every step, not just recorded).
    pub min_aim_error: f64,
    pub min_miss_distance: f64,
    /// Aim error bound the drone's policy guarantees inside the cylinder,
    /// its polar angle `atan(rho / h)`.
    pub polar_angle_bound: f64,
}

enum Turret {
    PanTilt(PanTiltTurret),
    Geodesic(GeodesicTurret),
}

impl Turret {
    fn aim(&self) -> Vector3<f64> {
        match self {
            Turret::PanTilt(t) => t.aim(),
            Turret::Geodesic(t) => t.aim.into_inner(),
        }
    }
    fn pan(&self) -> f64 {
        match self {
            Turret::PanTilt(t) => t.pan,
            Turret::Geodesic(t) => t.pan(),
        }
    }
    fn step_toward(&mut self, target: &Vector3<f64>, dt: f64) {
        match self {
            Turret::PanTilt(t) => t.step_toward(target, dt),
            Turret::Geodesic(t) => t.step_toward(target, dt),
        }
    }
}

/// Distance from `p` to the barrel's ray, given the aim error `err`.
pub fn miss_distance(p: &Vector3<f64>, err: f64) -> f64 {
    let r = p.norm();
    if err < std::f64::consts::FRAC_PI_2 {
        r * err.sin()
    } else {
        r
    }
}

/// Runs the chase until caught or the horizon. The turret starts at pan 0,
/// already at the drone's tilt; the drone starts `lead` ahead.
pub fn run_evasion(cfg: &EvasionConfig) -> EvasionRun {
    let mut drone = CirclingDrone {
        radius: cfg.drone_radius,
        height: cfg.drone_height,
        speed: cfg.drone_speed,
        azimuth: cfg.lead,
        lead: cfg.lead,
        policy: cfg.policy,
    };
    let polar = cfg.drone_radius.atan2(cfg.drone_height);
    let mut turret = match cfg.kind {
        TurretKind::PanTilt => Turret::PanTilt(PanTiltTurret {
            pan: 0.0,
            tilt: polar,
            pan_rate: cfg.pan_rate,
            tilt_rate: cfg.tilt_rate,
        }),
        TurretKind::Geodesic => Turret::Geodesic(GeodesicTurret {
            aim: Unit::new_normalize(forward(&JointState::new(0.0, polar, 1.0))),
            rate: cfg.pan_rate,
        }),
    };
    let steps = (cfg.horizon / cfg.dt).ceil() as usize;
    let mut run = EvasionRun {
        trace: Vec::new(),
        caught_at: None,
        min_aim_error: f64::INFINITY,
        min_miss_distance: f64::INFINITY,
        polar_angle_bound: polar,
    };
    for n in 0..=steps {
        let t = n as f64 * cfg.dt;
        let err = turret.aim().angle(&drone.position());
        let miss = miss_distance(&drone.position(), err);
        run.min_aim_error = run.min_aim_error.min(err);
        run.min_miss_distance = run.min_miss_distance.min(miss);
        let caught = miss < cfg.catch_distance;
        if n % cfg.record_every.max(1) == 0 || caught {
            run.trace.push(EvasionSample {
                t,
                aim_error: err,
                miss_distance: miss,
                drone: drone.position(),
                aim: turret.aim(),
            });
        }
        if caught {
            run.caught_at = Some(t);
            break;
        }
        // both act on what they saw at the start of the step
        let target = drone.position();
        drone.step(turret.pan(), cfg.dt);
        turret.step_toward(&target, cfg.dt);
    }
    run
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regions_3d::regions::PanTiltCylinder;

    fn cfg(kind: TurretKind, radius: f64) -> EvasionConfig {
        let w = 115f64.to_radians();
        EvasionConfig {
            kind,
            policy: DronePolicy::KeepLead,
            drone_radius: radius,
            drone_height: 10.0,
            drone_speed: 5.0,
            lead: PI / 2.0,
            pan_rate: w,
            tilt_rate: w,
            dt: 2e-3,
            horizon: 60.0,
            catch_distance: 0.2,
            record_every: 100,
        }
    }

    #[test]
    fn regions_3d_drone_inside_cylinder_evades_pan_tilt_turret() {
        let c = cfg(TurretKind::PanTilt, 1.5);
        let cyl = PanTiltCylinder::from_rates(c.drone_speed, c.pan_rate, c.tilt_rate);
        assert!(
            PanTiltCylinder::axial_distance(&Vector3::new(c.drone_radius, 0.0, c.drone_height))
                < cyl.pan_radius
        );
        let run = run_evasion(&c);
        assert!(run.caught_at.is_none());
        // bounded away from zero, by the polar-angle bound up to one step's slip
        let slip = (c.drone_speed / c.drone_radius + c.pan_rate) * c.dt;
        assert!(
            run.min_aim_error > run.polar_angle_bound - slip,
            "{} vs {}",
            run.min_aim_error,
            run.polar_angle_bound
        );
        // in distance: at least rho from the line of fire (r sin(polar) = rho)
        let r = c.drone_radius.hypot(c.drone_height);
        assert!(
            run.min_miss_distance > c.drone_radius - r * slip,
            "{}",
            run.min_miss_distance
        );
        // and the drone really circled: its azimuth went round many times
        assert!(run.trace.last().unwrap().t >= c.horizon - c.dt);
    }

    #[test]
    fn regions_3d_drone_outside_cylinder_is_caught() {
        let c = cfg(TurretKind::PanTilt, 4.0);
        let run = run_evasion(&c);
        let t = run.caught_at.expect("caught");
        // the pan closes the lead at (omega - v/rho): predicts the catch time
        let predicted = c.lead / (c.pan_rate - c.drone_speed / c.drone_radius);
        assert!(
            (t - predicted).abs() < 0.1 * predicted,
            "{t} vs {predicted}"
        );
    }

    #[test]
    fn regions_3d_geodesic_turret_catches_inside_cylinder_drone() {
        let run = run_evasion(&cfg(TurretKind::Geodesic, 1.5));
        assert!(
            run.caught_at.is_some_and(|t| t < 2.0),
            "{:?}",
            run.caught_at
        );
    }

    /// Outcome follows cylinder membership, not sphere membership, across
    /// radii on both sides of v / omega and heights well above the sphere.
    #[test]
    fn regions_3d_evasion_outcome_follows_cylinder_membership() {
        let base = cfg(TurretKind::PanTilt, 1.0);
        let r_safe = base.drone_speed / base.pan_rate;
        for factor in [0.4, 0.8, 1.25, 2.0] {
            for height in [0.0, 25.0] {
                let c = EvasionConfig {
                    drone_radius: factor * r_safe,
                    drone_height: height,
                    horizon: 30.0,
                    ..base
                };
                let run = run_evasion(&c);
                assert_eq!(
                    run.caught_at.is_none(),
                    factor < 1.0,
                    "factor {factor} height {height}"
                );
            }
        }
    }

    /// The lead-keeping matters: the same drone circling blindly at full speed
    /// is caught quickly (the turret swings over the pole).
    #[test]
    fn regions_3d_blind_circling_drone_is_caught() {
        let c = EvasionConfig {
            policy: DronePolicy::ConstantCircling,
            ..cfg(TurretKind::PanTilt, 1.5)
        };
        let run = run_evasion(&c);
        assert!(
            run.caught_at.is_some_and(|t| t < 2.0),
            "{:?}",
            run.caught_at
        );
    }

    #[test]
    fn regions_3d_geodesic_turret_turns_at_its_rate_even_from_opposite() {
        for start in [
            Vector3::x(),
            -Vector3::z(),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
        ] {
            let mut t = GeodesicTurret {
                aim: Unit::new_normalize(start),
                rate: 2.0,
            };
            let goal = -start;
            t.step_toward(&goal, 0.1);
            assert!((t.aim.angle(&start) - 0.2).abs() < 1e-12);
            for _ in 0..20 {
                t.step_toward(&goal, 0.1);
            }
            assert!(t.aim.angle(&goal) < 1e-9);
        }
    }
}
