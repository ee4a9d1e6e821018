//! One engagement: a formation of drones against the turret, stepped at a
//! fixed `dt` until a drone reaches the turret, all drones are shot, or the
//! horizon passes. Fully deterministic: drones are updated from a snapshot of
//! the previous step, so the update order does not matter.
//!
//! The step is the simulator's hot loop. It keeps its buffers between steps,
//! visits only live drones, works stage by stage over them, and skips work
//! that conservative tests show cannot change a result ([`crate::prefilter`],
//! the clearance certificate of [`crate::separation`], the kill-test bound of
//! [`crate::turret::Sweep`]). Every drone still sees the same floating-point
//! operations in the same order as the plain drone-by-drone loop, which
//! `tests/fingerprint.rs` checks bit for bit against that loop's output.

use nalgebra::Vector3;

use crate::config::SimConfig;
use crate::drone::{Command, DroneModel, DroneState, TimeStep};
use crate::formation::{Formation, start_positions};
use crate::prefilter::Radius;
use crate::repulsion::{GunRepulsion, desired_net_force};
use crate::separation::{CloseDrones, separation_among};
use crate::strategy::{
    Phase, Strategy, direct_goal_from_bearing, entry_radius, goal_direction_within, phase,
};
use crate::turret::{Aim, SlewLimits, Sweep, Turret, TurretState};

/// What is simulated: formation, strategy, repulsion weight and start distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    pub formation: Formation,
    pub strategy: Strategy,
    /// Repulsion weight xi in [0, 1].
    pub xi: f64,
    /// Start distance d, m.
    pub distance: f64,
}

/// How an engagement ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Drone `drone` came within the hit radius: the attack succeeds.
    TurretHit { drone: usize },
    /// Every drone was shot down.
    AllKilled,
    /// The horizon passed with drones still flying: the attack fails.
    Timeout,
}

impl Outcome {
    pub fn attack_succeeded(&self) -> bool {
        matches!(self, Outcome::TurretHit { .. })
    }

    pub fn name(&self) -> &'static str {
        match self {
            Outcome::TurretHit { .. } => "turret-hit",
            Outcome::AllKilled => "all-killed",
            Outcome::Timeout => "timeout",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// The gun shot the drone.
    Kill,
    /// The drone reached the turret.
    Hit,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    pub time: f64,
    pub drone: usize,
    pub kind: EventKind,
    pub position: Vector3<f64>,
}

/// A snapshot for recordings.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub time: f64,
    pub turret: TurretState,
    pub target: Option<usize>,
    pub drones: Vec<DroneState>,
    pub alive: Vec<bool>,
    pub phases: Vec<Phase>,
}

/// Summary (and optional trace) of an engagement.
#[derive(Debug, Clone, PartialEq)]
pub struct EngagementResult {
    pub setup: Setup,
    pub outcome: Outcome,
    /// Sim time at the end, s.
    pub time: f64,
    pub kills: usize,
    /// Angle swept by the barrel direction, rad.
    pub aim_path: f64,
    /// Total pan rotation, rad.
    pub pan_travel: f64,
    /// Sum over steps of live drones (the bench's unit of work).
    pub drone_steps: u64,
    /// Per drone: was it ever, at the end of a step, in the safety region
    /// above the turret (closer than `v / omega_pan` to the pan axis and
    /// higher than the dive height; Sec. III-D)?
    pub entered_safety_region: Vec<bool>,
    pub events: Vec<Event>,
    pub frames: Vec<Frame>,
}

/// A running engagement.
pub struct Engagement<'a> {
    cfg: &'a SimConfig,
    setup: Setup,
    model: DroneModel,
    time_step: TimeStep,
    turret: Turret,
    /// The turret's slew prefilter for this engagement's time step.
    slew: SlewLimits,
    repulsion: GunRepulsion,
    safety_radius: f64,
    /// The spiral's entry radius and the hit radius, as prefilter radii.
    entry: Radius,
    hit: Radius,
    horizon: f64,
    pub time: f64,
    pub turret_state: TurretState,
    pub target: Option<usize>,
    pub drones: Vec<DroneState>,
    pub alive: Vec<bool>,
    kills: usize,
    aim_path: f64,
    pan_travel: f64,
    drone_steps: u64,
    /// See [`EngagementResult::entered_safety_region`].
    entered: Vec<bool>,
    events: Vec<Event>,
    scratch: Scratch,
}

/// Buffers reused from step to step, so that stepping allocates nothing.
struct Scratch {
    /// Indices of the live drones, ascending (the order every loop keeps).
    live: Vec<usize>,
    /// Drone positions at the start of the step.
    before: Vec<Vector3<f64>>,
    /// Drone positions after the move (for target selection).
    after: Vec<Vector3<f64>>,
    close: CloseDrones,
    /// Desired net force and motor command of each live drone (by live rank).
    desired: Vec<Vector3<f64>>,
    commands: Vec<Command>,
    /// The turret state whose aim is `gun`.
    gun_of: TurretState,
    gun: Aim,
    /// This step's barrel directions before and after the slew.
    step_aims: Option<(Vector3<f64>, Vector3<f64>)>,
    sweep: Sweep,
}

impl Scratch {
    fn new(n: usize, turret: &TurretState) -> Self {
        Self {
            live: (0..n).collect(),
            before: Vec::with_capacity(n),
            after: Vec::with_capacity(n),
            close: CloseDrones::default(),
            desired: Vec::with_capacity(n),
            commands: Vec::with_capacity(n),
            gun_of: *turret,
            gun: Aim::of(turret),
            step_aims: None,
            sweep: Sweep::default(),
        }
    }

    /// The aim of `s`, recomputed only when the state changed (compared
    /// bit for bit, so a sign of zero is never mixed up).
    fn aim(&mut self, s: &TurretState) -> Aim {
        let same = s.pan.to_bits() == self.gun_of.pan.to_bits()
            && s.tilt.to_bits() == self.gun_of.tilt.to_bits();
        if !same {
            self.gun_of = *s;
            self.gun = Aim::of(s);
        }
        self.gun
    }

    /// The barrel direction of `s` (see [`Scratch::aim`]).
    fn gun(&mut self, s: &TurretState) -> Vector3<f64> {
        self.aim(s).dir
    }
}

/// What the drones steer by in one step: the goal, the gun repulsion and the
/// blend weight, with the barrel direction at the start of the step.
struct Steering<'c> {
    cfg: &'c SimConfig,
    setup: Setup,
    repulsion: GunRepulsion,
    /// The spiral's entry radius (indirect attack).
    entry: Radius,
    gun: Vector3<f64>,
}

impl Steering<'_> {
    /// The desired net force of drone `i` (paper: `(1 - xi) F_g + xi F_r`)
    /// plus the push of its neighbours `near` (ascending indices).
    #[inline]
    fn desired(
        &self,
        i: usize,
        before: &[Vector3<f64>],
        near: impl ExactSizeIterator<Item = usize>,
    ) -> Vector3<f64> {
        let (cfg, strategy, p) = (self.cfg, self.setup.strategy, before[i]);
        let bearing = p.try_normalize(1e-12);
        let repel = self.repulsion.on_bearing(&self.gun, bearing.as_ref());
        // The direct goal direction is minus the bearing just computed.
        let direct = match (strategy, &bearing) {
            (Strategy::Direct, Some(b)) => direct_goal_from_bearing(b),
            _ => None,
        };
        let to_goal = direct.unwrap_or_else(|| {
            goal_direction_within(strategy, &p, &self.gun, &cfg.indirect, &self.entry)
        });
        let radius = cfg.drone.separation_radius;
        let neighbours = if near.len() == 0 {
            Vector3::zeros()
        } else {
            separation_among(i, before, near, radius)
        };
        desired_net_force(&to_goal, &repel, self.setup.xi)
            + neighbours * cfg.drone.separation_weight
    }
}

impl<'a> Engagement<'a> {
    /// The formation of `setup`, hovering at rest and facing the turret.
    pub fn new(cfg: &'a SimConfig, setup: Setup) -> Self {
        let weight = DroneModel::new(&cfg.drone).weight;
        let drones = start_positions(setup.formation, setup.distance, &cfg.formation)
            .into_iter()
            .map(|p| DroneState::hover(p, (-p.y).atan2(-p.x), weight))
            .collect();
        Self::with_drones(cfg, setup, drones)
    }

    /// An engagement from explicit drone states (`setup.formation` is then
    /// only a label; `setup.distance` still sets the horizon).
    pub fn with_drones(cfg: &'a SimConfig, setup: Setup, drones: Vec<DroneState>) -> Self {
        let model = DroneModel::new(&cfg.drone);
        let turret = Turret::new(&cfg.turret);
        let e = &cfg.engagement;
        let turret_state = turret.initial_state();
        Self {
            cfg,
            setup,
            time_step: model.time_step(e.dt),
            repulsion: GunRepulsion::new(cfg.repulsion.cone),
            safety_radius: cfg.safety_radius(),
            entry: entry_radius(&cfg.indirect, cfg.safety_radius()),
            hit: Radius::new(e.hit_radius),
            horizon: e.horizon_min + e.horizon_transits * setup.distance / cfg.drone.top_speed,
            time: 0.0,
            turret_state,
            target: None,
            alive: vec![true; drones.len()],
            entered: vec![false; drones.len()],
            scratch: Scratch::new(drones.len(), &turret_state),
            drones,
            model,
            slew: turret.slew_limits(e.dt),
            turret,
            kills: 0,
            aim_path: 0.0,
            pan_travel: 0.0,
            drone_steps: 0,
            events: Vec::new(),
        }
    }

    /// The strategy leg of each drone now.
    pub fn phases(&self) -> Vec<Phase> {
        self.drones
            .iter()
            .map(|d| {
                phase(
                    self.setup.strategy,
                    &d.position,
                    &self.cfg.indirect,
                    self.safety_radius,
                )
            })
            .collect()
    }

    pub fn frame(&self) -> Frame {
        Frame {
            time: self.time,
            turret: self.turret_state,
            target: self.target,
            drones: self.drones.clone(),
            alive: self.alive.clone(),
            phases: self.phases(),
        }
    }

    /// Advances one step; `Some` when the engagement is over.
    pub fn step(&mut self) -> Option<Outcome> {
        let dt = self.cfg.engagement.dt;
        self.time += dt;
        self.sync_live();
        let mut before = std::mem::take(&mut self.scratch.before);
        before.clear();
        before.extend(self.drones.iter().map(|d| d.position));
        self.move_drones(&before);
        self.mark_entries();
        let outcome = self.first_hit().or_else(|| {
            let turret_before = self.turret_state;
            self.aim_turret(dt);
            self.shoot(&turret_before, &before);
            if self.scratch.live.is_empty() {
                return Some(Outcome::AllKilled);
            }
            (self.time >= self.horizon - 1e-9).then_some(Outcome::Timeout)
        });
        self.scratch.before = before;
        outcome
    }

    /// Rebuilds the live list if `alive` was changed from outside.
    fn sync_live(&mut self) {
        let live = &self.scratch.live;
        let count = self.alive.iter().filter(|&&a| a).count();
        if count != live.len() || live.iter().any(|&i| !self.alive[i]) {
            let alive = &self.alive;
            self.scratch.live = (0..alive.len()).filter(|&i| alive[i]).collect();
            self.scratch.close.forget();
        }
    }

    /// Each live drone steers by its goal, the gun repulsion and its neighbours.
    ///
    /// The work is done stage by stage over all live drones (desired force,
    /// then motor command, then integration) rather than drone by drone: the
    /// drones are independent within a stage, so the processor overlaps the
    /// latencies of their square roots and divisions. Each drone still sees
    /// exactly the same operations in the same order.
    fn move_drones(&mut self, before: &[Vector3<f64>]) {
        let steering = Steering {
            cfg: self.cfg,
            setup: self.setup,
            repulsion: self.repulsion,
            entry: self.entry,
            gun: self.scratch.gun(&self.turret_state),
        };
        let Scratch {
            live,
            close,
            desired,
            commands,
            ..
        } = &mut self.scratch;
        close.find(before, live, self.cfg.drone.separation_radius);
        desired.clear();
        desired.extend(live.iter().enumerate().map(|(a, &i)| {
            let near = close.of(a).iter().map(|&b| live[b]);
            steering.desired(i, before, near)
        }));
        commands.clear();
        commands.extend(desired.iter().map(|d| {
            let effort = if self.cfg.repulsion.full_effort {
                1.0
            } else {
                d.norm().min(1.0)
            };
            self.model.command(d, effort)
        }));
        self.model
            .advance_all(&mut self.drones, live, commands, &self.time_step);
        self.drone_steps += live.len() as u64;
    }

    /// Marks the live drones now in the safety region above the turret
    /// (read only by the results: nothing in the motion depends on it).
    fn mark_entries(&mut self) {
        let (r_sq, above) = (
            self.safety_radius * self.safety_radius,
            self.cfg.indirect.dive_height,
        );
        for &i in &self.scratch.live {
            let p = &self.drones[i].position;
            if p.z > above && p.x * p.x + p.y * p.y < r_sq {
                self.entered[i] = true;
            }
        }
    }

    fn first_hit(&mut self) -> Option<Outcome> {
        let hit = &self.hit;
        let drones = &self.drones;
        let drone = self.scratch.live.iter().copied().find(|&i| {
            let p = &drones[i].position;
            hit.longer(p.norm_squared())
                .map_or_else(|| p.norm() <= hit.r, |l| !l)
        })?;
        self.events.push(Event {
            time: self.time,
            drone,
            kind: EventKind::Hit,
            position: self.drones[drone].position,
        });
        Some(Outcome::TurretHit { drone })
    }

    /// Keeps (or re-picks) a target and slews toward where it is now.
    fn aim_turret(&mut self, dt: f64) {
        let keep =
            self.target.is_some_and(|t| self.alive[t]) && !self.cfg.turret.retarget_every_step;
        if !keep {
            let after = &mut self.scratch.after;
            after.clear();
            after.extend(self.drones.iter().map(|d| d.position));
            let aim = self.scratch.aim(&self.turret_state);
            let after = &self.scratch.after;
            self.target =
                self.turret
                    .select_target_from(&self.turret_state, &aim, after, &self.alive);
        }
        if let Some(t) = self.target {
            let aim = self.scratch.aim(&self.turret_state);
            let next = self.turret.slew_towards_from(
                &self.turret_state,
                &aim,
                &self.slew,
                &self.drones[t].position,
                dt,
            );
            let gun = self.scratch.gun(&self.turret_state);
            let next_gun = self.scratch.gun(&next);
            self.scratch.step_aims = Some((gun, next_gun));
            self.aim_path += gun.dot(&next_gun).clamp(-1.0, 1.0).acos();
            self.pan_travel += (next.pan - self.turret_state.pan).abs();
            self.turret_state = next;
        }
    }

    /// Every live drone the barrel passed over this step is destroyed.
    ///
    /// The drones' positions are read in place, not copied: a copy to the
    /// stack read back at another width cannot be forwarded from the store
    /// buffer, and that stall cost more than the test itself.
    fn shoot(&mut self, turret_before: &TurretState, before: &[Vector3<f64>]) {
        let Scratch {
            live,
            sweep,
            step_aims,
            ..
        } = &mut self.scratch;
        sweep.start(
            &self.turret,
            turret_before,
            &self.turret_state,
            step_aims.take(),
        );
        let mut k = 0;
        while k < live.len() {
            let i = live[k];
            if !sweep.passes_over(&self.turret, &before[i], &self.drones[i].position) {
                k += 1;
                continue;
            }
            live.remove(k);
            self.alive[i] = false;
            self.kills += 1;
            self.events.push(Event {
                time: self.time,
                drone: i,
                kind: EventKind::Kill,
                position: self.drones[i].position,
            });
        }
    }

    /// Runs to the end; with `record_stride = Some(k)` keeps every k-th frame
    /// (plus the first and last).
    ///
    /// Without frames nothing shows the drones' poses, so their yaw is not
    /// updated (it does not act on the motion).
    pub fn run(mut self, record_stride: Option<usize>) -> EngagementResult {
        if record_stride.is_none() {
            self.time_step = self.time_step.without_yaw();
        }
        let mut frames = Vec::new();
        if record_stride.is_some() {
            frames.push(self.frame());
        }
        let mut step = 0usize;
        let outcome = loop {
            step += 1;
            let done = self.step();
            if let Some(k) = record_stride
                && (done.is_some() || step.is_multiple_of(k.max(1)))
            {
                frames.push(self.frame());
            }
            if let Some(o) = done {
                break o;
            }
        };
        EngagementResult {
            setup: self.setup,
            outcome,
            time: self.time,
            kills: self.kills,
            aim_path: self.aim_path,
            pan_travel: self.pan_travel,
            drone_steps: self.drone_steps,
            entered_safety_region: self.entered,
            events: self.events,
            frames,
        }
    }
}

/// Runs one engagement without a trace.
pub fn simulate(cfg: &SimConfig, setup: Setup) -> EngagementResult {
    Engagement::new(cfg, setup).run(None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::turret::aim_vector;

    fn lone(cfg: &SimConfig, strategy: Strategy, p: Vector3<f64>, xi: f64) -> EngagementResult {
        let weight = DroneModel::new(&cfg.drone).weight;
        let setup = Setup {
            formation: Formation::Plane,
            strategy,
            xi,
            distance: p.norm(),
        };
        Engagement::with_drones(cfg, setup, vec![DroneState::hover(p, 0.0, weight)]).run(None)
    }

    #[test]
    fn a_lone_drone_flying_straight_at_an_aimed_turret_dies() {
        let cfg = SimConfig::default();
        let r = lone(&cfg, Strategy::Direct, Vector3::new(40.0, 0.0, 0.0), 0.0);
        assert_eq!(r.outcome, Outcome::AllKilled);
        assert!(r.time <= cfg.engagement.dt + 1e-12);
    }

    #[test]
    fn a_lone_off_axis_drone_dies_after_the_slew_time() {
        // Flying radially, the drone keeps its bearing, so the kill comes when
        // the gun has slewed onto it: the pan-tilt time, to within the
        // angular tolerance and a step.
        let cfg = SimConfig::default();
        let p = aim_vector(1.2, 0.3) * 40.0;
        let r = lone(&cfg, Strategy::Direct, p, 0.0);
        assert_eq!(r.outcome, Outcome::AllKilled);
        let slew = (1.2 / cfg.turret.pan_rate).max(0.3 / cfg.turret.tilt_rate);
        assert!(
            (r.time - slew).abs() < 0.03,
            "killed at {} vs slew {slew}",
            r.time
        );
    }

    #[test]
    fn a_drone_with_a_turret_far_behind_reaches_it() {
        // Sanity of the win path: the gun cannot slew 180 deg in the 0.3 s the
        // drone needs from 3 m.
        let mut cfg = SimConfig::default();
        cfg.turret.initial_pan = std::f64::consts::PI;
        let r = lone(&cfg, Strategy::Direct, Vector3::new(3.0, 0.0, 0.5), 0.0);
        assert_eq!(r.outcome, Outcome::TurretHit { drone: 0 });
    }

    /// Indirect strategy held at constant height (k2 = 0, no dive): the drone
    /// chases the point behind the gun round the pan axis.
    fn circling(radius: f64) -> EngagementResult {
        let mut cfg = SimConfig::default();
        cfg.indirect.k2 = 0.0;
        cfg.indirect.dive_height = -1.0;
        cfg.indirect.horizontal_unit_offset = true;
        cfg.indirect.k1 = radius;
        cfg.indirect.entry_fraction = 10.0;
        cfg.engagement.horizon_min = 30.0;
        cfg.engagement.horizon_transits = 0.0;
        lone(
            &cfg,
            Strategy::Indirect,
            Vector3::new(0.0, radius, 3.0),
            0.0,
        )
    }

    #[test]
    fn a_drone_circling_inside_the_safety_cylinder_survives() {
        let r = circling(3.0);
        assert_eq!(r.outcome, Outcome::Timeout, "{:?}", r.events);
        assert!(
            r.pan_travel > 30.0,
            "the turret kept chasing: {}",
            r.pan_travel
        );
    }

    #[test]
    fn entry_into_the_safety_region_is_marked_where_a_frame_shows_it() {
        // Independent of the marking: the frames of a recorded indirect
        // engagement (every step) say where each drone was; a drone is marked
        // iff some frame has it in the cylinder above the dive height.
        let cfg = SimConfig {
            formation: crate::config::FormationConfig {
                n: 8,
                rows: 2,
                ..Default::default()
            },
            ..SimConfig::default()
        };
        let setup = Setup {
            formation: Formation::Cylinder,
            strategy: Strategy::Indirect,
            xi: 0.0,
            distance: 20.0,
        };
        let r = Engagement::new(&cfg, setup).run(Some(1));
        let (radius, above) = (cfg.safety_radius(), cfg.indirect.dive_height);
        let seen: Vec<bool> = (0..8)
            .map(|i| {
                r.frames.iter().any(|f| {
                    let p = f.drones[i].position;
                    p.z > above && p.x.hypot(p.y) < radius
                })
            })
            .collect();
        assert_eq!(r.entered_safety_region, seen);
        assert!(seen.iter().any(|&e| e), "no drone entered: {:?}", r.outcome);
        // Unrecorded, the same engagement marks the same drones.
        assert_eq!(simulate(&cfg, setup).entered_safety_region, seen);
    }

    #[test]
    fn the_same_circling_outside_the_cylinder_dies() {
        // At 20 m the point behind the gun moves at 40 m/s, beyond top speed.
        assert_eq!(circling(20.0).outcome, Outcome::AllKilled);
    }

    #[test]
    fn engagements_are_repeatable_and_recorded() {
        let cfg = SimConfig {
            formation: crate::config::FormationConfig {
                n: 6,
                rows: 2,
                ..Default::default()
            },
            ..SimConfig::default()
        };
        let setup = Setup {
            formation: Formation::HalfCylinder,
            strategy: Strategy::Indirect,
            xi: 0.3,
            distance: 25.0,
        };
        let a = Engagement::new(&cfg, setup).run(Some(10));
        let b = Engagement::new(&cfg, setup).run(Some(10));
        assert_eq!(a, b);
        assert_eq!(a.frames.last().map(|f| f.time), Some(a.time));
        assert_eq!(
            a.kills,
            a.events
                .iter()
                .filter(|e| e.kind == EventKind::Kill)
                .count()
        );
    }

    /// A turret that cannot turn and points away from +x: nothing is shot.
    fn inert_turret(cfg: &mut SimConfig) {
        cfg.turret.pan_rate = 1e-9;
        cfg.turret.tilt_rate = 1e-9;
        cfg.turret.initial_pan = std::f64::consts::PI;
        cfg.engagement.horizon_min = 100.0;
    }

    /// Speed of a lone direct attacker after 15 s of level flight from 400 m.
    fn cruise_speed(full_effort: bool, xi: f64) -> f64 {
        let mut cfg = SimConfig::default();
        inert_turret(&mut cfg);
        cfg.repulsion.full_effort = full_effort;
        let weight = DroneModel::new(&cfg.drone).weight;
        let setup = Setup {
            formation: Formation::Plane,
            strategy: Strategy::Direct,
            xi,
            distance: 400.0,
        };
        let start = DroneState::hover(Vector3::new(400.0, 0.0, 0.0), 0.0, weight);
        let mut e = Engagement::with_drones(&cfg, setup, vec![start]);
        for _ in 0..1500 {
            assert_eq!(e.step(), None);
        }
        e.drones[0].velocity.norm()
    }

    #[test]
    fn force_balance_slows_the_drone_by_the_blend_and_full_thrust_does_not() {
        // Outside the repulsion cone the blend is (1 - xi) F_g. Full thrust
        // flies at top speed V whatever xi; under the paper's force balance
        // the net force is (1 - xi) F_level, and drag
        // F_level (0.2 v / V + 0.8 v^2 / V^2) balances it at
        // v / V = (-0.2 + sqrt(0.04 + 3.2 (1 - xi))) / 1.6.
        let top = SimConfig::default().drone.top_speed;
        for xi in [0.0, 0.5, 0.8] {
            let balance = top * (-0.2 + (0.04f64 + 3.2 * (1.0 - xi)).sqrt()) / 1.6;
            let (full, fb) = (cruise_speed(true, xi), cruise_speed(false, xi));
            assert!(
                (full - top).abs() < 0.01 * top,
                "xi {xi}: full thrust {full}"
            );
            assert!(
                (fb - balance).abs() < 0.01 * top,
                "xi {xi}: {fb} vs {balance}"
            );
        }
    }

    #[test]
    fn over_the_top_shoots_a_drone_behind_and_above_sooner() {
        // Gun 80 deg up at pan 0; drone 30 m out at pan 180 deg, 80 deg up,
        // diving radially (constant bearing). The kill comes when the aim is
        // within the 1 deg tolerance: panning, a pan offset d is an angle of
        // d cos(80 deg), so after (pi - tol / cos(80 deg)) / w = 1.52 s; over the
        // top, tilting, after (20 deg - tol) / w = 0.17 s.
        let (w, tol) = (115f64.to_radians(), 1f64.to_radians());
        let mut cfg = SimConfig::default();
        cfg.turret.initial_tilt = 80f64.to_radians();
        let p = aim_vector(std::f64::consts::PI, 80f64.to_radians()) * 30.0;
        let plain = lone(&cfg, Strategy::Direct, p, 0.0);
        cfg.turret.tilt_limits = Some((-std::f64::consts::FRAC_PI_2, std::f64::consts::PI));
        let over = lone(&cfg, Strategy::Direct, p, 0.0);
        assert_eq!(plain.outcome, Outcome::AllKilled);
        assert_eq!(over.outcome, Outcome::AllKilled);
        let expect_plain = (std::f64::consts::PI - tol / 80f64.to_radians().cos()) / w;
        let expect_over = (20f64.to_radians() - tol) / w;
        assert!(
            (plain.time - expect_plain).abs() < 0.02,
            "{} vs {expect_plain}",
            plain.time
        );
        assert!(
            (over.time - expect_over).abs() < 0.02,
            "{} vs {expect_over}",
            over.time
        );
    }

    #[test]
    fn a_slew_acceleration_limit_delays_the_kill_by_the_triangle_profile() {
        // The lone off-axis drone of the test above: pan offset 1.2 rad at
        // 0.3 rad up. With a = 2 rad/s^2 the pan slew never reaches the rate
        // limit (w^2 / a = 2.0 rad > 1.2 rad): rest to rest takes
        // 2 sqrt(1.2 / a) = 1.55 s (0.60 s at the rate limit alone). The kill
        // comes when the remaining pan offset is tol / cos(0.3), which the
        // braking axis covers in sqrt(2 tol / (a cos 0.3)) before the end.
        let (a, tol) = (2.0f64, 1f64.to_radians());
        let mut cfg = SimConfig::default();
        cfg.turret.slew_acceleration = Some((a, a));
        let p = aim_vector(1.2, 0.3) * 40.0;
        let r = lone(&cfg, Strategy::Direct, p, 0.0);
        assert_eq!(r.outcome, Outcome::AllKilled);
        let expected = 2.0 * (1.2 / a).sqrt() - (2.0 * tol / (a * 0.3f64.cos())).sqrt();
        assert!(
            (r.time - expected).abs() < 0.02,
            "killed at {} vs {expected}",
            r.time
        );
    }
}
