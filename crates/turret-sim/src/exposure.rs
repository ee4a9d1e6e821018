//! How long repulsion can act on each drone: the measurement behind the
//! write-up's explanation that "under an instant kill the gun sweeps the sky
//! far faster than a drone can leave the repulsion cone, so repulsion only
//! acts at the end".
//!
//! The engagement is stepped as usual; at every step, for every live drone,
//! the angle between the barrel and the drone's bearing is compared with the
//! repulsion cone. Per drone this records when (and at what range) it first
//! came inside the cone, how long in total it was inside while alive, and
//! when and where it was shot. If repulsion could herd, drones would spend
//! long stretches inside the cone well before they die; if the explanation
//! holds, first entry comes a fraction of a second before the kill, at
//! about the kill range.

use nalgebra::Vector3;

use crate::config::SimConfig;
use crate::engagement::{Engagement, Outcome, Setup};

/// One drone's exposure to the gun-line repulsion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exposure {
    pub drone: usize,
    /// (time, range) of the first step it was inside the cone, if ever.
    pub first_in_cone: Option<(f64, f64)>,
    /// Total time inside the cone while alive (s).
    pub time_in_cone: f64,
    /// (time, range) at which it was shot, if it was.
    pub shot: Option<(f64, f64)>,
}

impl Exposure {
    /// Time between first entering the cone and being shot.
    pub fn warning_time(&self) -> Option<f64> {
        match (self.first_in_cone, self.shot) {
            (Some((t_in, _)), Some((t_shot, _))) => Some(t_shot - t_in),
            _ => None,
        }
    }
}

fn in_cone(gun: &Vector3<f64>, p: &Vector3<f64>, cone: f64) -> bool {
    p.try_normalize(1e-12)
        .is_some_and(|b| gun.dot(&b).clamp(-1.0, 1.0).acos() < cone)
}

/// Runs the engagement of `setup` and measures every drone's exposure to the
/// repulsion cone of `cfg` (its width matters even at `xi = 0`, where the
/// drones ignore it).
pub fn repulsion_exposure(cfg: &SimConfig, setup: Setup) -> (Outcome, Vec<Exposure>) {
    let (cone, dt) = (cfg.repulsion.cone, cfg.engagement.dt);
    let mut e = Engagement::new(cfg, setup);
    let mut out: Vec<Exposure> = (0..e.drones.len())
        .map(|drone| Exposure {
            drone,
            first_in_cone: None,
            time_in_cone: 0.0,
            shot: None,
        })
        .collect();
    let outcome = loop {
        let gun = e.turret_state.aim();
        for (x, (d, &alive)) in out.iter_mut().zip(e.drones.iter().zip(&e.alive)) {
            if alive && in_cone(&gun, &d.position, cone) {
                x.first_in_cone.get_or_insert((e.time, d.position.norm()));
                x.time_in_cone += dt;
            }
        }
        let was_alive = e.alive.clone();
        let done = e.step();
        for (x, (d, (&before, &now))) in out
            .iter_mut()
            .zip(e.drones.iter().zip(was_alive.iter().zip(&e.alive)))
        {
            if before && !now {
                x.shot = Some((e.time, d.position.norm()));
            }
        }
        if let Some(o) = done {
            break o;
        }
    };
    (outcome, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::FormationConfig;
    use crate::engagement::simulate;
    use crate::formation::Formation;
    use crate::strategy::Strategy;

    fn small() -> SimConfig {
        SimConfig {
            formation: FormationConfig {
                n: 8,
                rows: 2,
                ..FormationConfig::default()
            },
            ..SimConfig::default()
        }
    }

    fn direct(formation: Formation, xi: f64, distance: f64) -> Setup {
        Setup {
            formation,
            strategy: Strategy::Direct,
            xi,
            distance,
        }
    }

    #[test]
    fn every_shot_drone_was_in_the_cone_first() {
        // The kill tolerance (1 deg) is inside the cone (22.5 deg), so a shot
        // drone was inside the cone no later than the step it died in.
        let cfg = small();
        let setup = direct(Formation::HalfCylinder, 0.5, 60.0);
        let (outcome, ex) = repulsion_exposure(&cfg, setup);
        // Same engagement as the plain simulation.
        let plain = simulate(&cfg, setup);
        assert_eq!(outcome, plain.outcome);
        let shot: Vec<&Exposure> = ex.iter().filter(|x| x.shot.is_some()).collect();
        assert_eq!(shot.len(), plain.kills);
        assert!(!shot.is_empty());
        for x in shot {
            let w = x.warning_time().expect("in the cone before the kill");
            assert!(w >= 0.0 && x.time_in_cone > 0.0, "{x:?}");
            assert!(x.time_in_cone <= w + cfg.engagement.dt + 1e-9, "{x:?}");
        }
    }

    #[test]
    fn a_drone_ahead_of_the_barrel_starts_in_the_cone() {
        // The turret starts aimed along +x; the plane's middle drones are in
        // front of it within the cone from t = 0, at their start range.
        let cfg = small();
        let (_, ex) = repulsion_exposure(&cfg, direct(Formation::Plane, 0.0, 40.0));
        let at_start: Vec<&Exposure> = ex
            .iter()
            .filter(|x| x.first_in_cone.is_some_and(|(t, _)| t == 0.0))
            .collect();
        assert!(!at_start.is_empty());
        for x in at_start {
            let r = x.first_in_cone.unwrap().1;
            assert!(r >= 40.0 && r < 40.0 * 2f64.sqrt() + 1e-9, "{x:?}");
        }
    }
}
