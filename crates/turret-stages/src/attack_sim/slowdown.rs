//! What the force balance's slowdown alone does to the max start distance.
//! Under the force balance (Sec. III-B read literally) the blend
//! (1 - xi) F_g + xi F_r is the commanded force, so repulsion also shrinks
//! the goal force by 1 - xi and every drone flies slower, repelled or not.
//! This experiment separates the two: the force-balance sweep is run again
//! with the repulsion force removed (a cone of zero half-angle) and the same
//! blend weights, so the goal force still shrinks by 1 - xi. What remains
//! between the two sweeps is the repulsion's own effect (herding, spreading).
//! Under full effort the drones fly flat out whatever the blend's length,
//! so there is no slowdown to separate (xi then only weighs the drones'
//! mutual separation against the goal); the experiment runs under the force
//! balance only.

use turret_pipeline::prelude::*;
use turret_sim::SearchResult;

use super::herding::{Harm, harms};
use super::params::Params;

/// The force-balance sweep with and without the repulsion force.
pub struct Slowdown {
    /// The params of the force-balance run (`full_effort = false`).
    pub params: Params,
    /// The force-balance sweep with the repulsion force, in sweep order.
    pub with_repulsion: Vec<SearchResult>,
    /// The same cells with the repulsion force removed.
    pub without_repulsion: Vec<SearchResult>,
}

impl Slowdown {
    /// Each formation's direct harm from high xi (`herding::Harm`) with
    /// and without the repulsion force, in `Formation::ALL` order.
    pub fn harms(&self) -> Vec<(Harm, Harm)> {
        harms(&self.params, &self.with_repulsion)
            .into_iter()
            .zip(harms(&self.params, &self.without_repulsion))
            .collect()
    }
}

/// Table `slowdown`: every cell's max distance under the force balance with
/// and without the repulsion force, and the repulsion's own part.
pub fn table(s: &Slowdown) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&SearchResult, &SearchResult)> =
        s.with_repulsion.iter().zip(&s.without_repulsion).collect();
    Ok(df!(
        "formation" => rows.iter().map(|r| r.0.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|r| r.0.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.0.case.xi).collect::<Vec<_>>(),
        "with_repulsion_m" => rows.iter().map(|r| r.0.max_distance).collect::<Vec<_>>(),
        "without_repulsion_m" => rows.iter().map(|r| r.1.max_distance).collect::<Vec<_>>(),
        "repulsion_part_m" => rows.iter().map(|r| r.0.max_distance - r.1.max_distance).collect::<Vec<_>>(),
    )?)
}

/// Table `slowdown_harm`: each formation's direct harm from high xi under
/// the force balance with the repulsion force (as table `herding` has it)
/// and without it (the slowdown alone).
pub fn harm_table(s: &Slowdown) -> anyhow::Result<DataFrame> {
    let hs = s.harms();
    Ok(df!(
        "formation" => hs.iter().map(|h| h.0.formation.name()).collect::<Vec<_>>(),
        "harm_with_repulsion" => hs.iter().map(|h| h.0.harm()).collect::<Vec<_>>(),
        "harm_without_repulsion" => hs.iter().map(|h| h.1.harm()).collect::<Vec<_>>(),
        "low_xi_mean_without_m" => hs.iter().map(|h| h.1.low).collect::<Vec<_>>(),
        "high_xi_mean_without_m" => hs.iter().map(|h| h.1.high).collect::<Vec<_>>(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::super::tests::params;
    use super::*;
    use turret_sim::{Formation, Setup, Strategy};

    #[test]
    fn without_the_repulsion_force_only_the_goal_force_shrinks() {
        // Independent checks of what the experiment removes. At xi = 0 the
        // repulsion has no weight, so removing it changes nothing; at
        // xi = 0.5 the goal force is halved, so the drones arrive later or
        // not at all.
        let p = Params {
            full_effort: false,
            ..params()
        };
        let with = p.sim_config(1);
        let mut without = p.sim_config(1);
        without.repulsion.cone = 0.0;
        let setup = |xi| Setup {
            formation: Formation::Plane,
            strategy: Strategy::Direct,
            xi,
            distance: 10.0,
        };
        let a = turret_sim::simulate(&with, setup(0.0));
        let b = turret_sim::simulate(&without, setup(0.0));
        assert_eq!((a.outcome, a.kills, a.time), (b.outcome, b.kills, b.time));
        assert!(a.outcome.attack_succeeded(), "{:?}", a.outcome);
        let c = turret_sim::simulate(&without, setup(0.5));
        assert!(
            !c.outcome.attack_succeeded() || c.time > a.time,
            "{:?} at {} s against {} s",
            c.outcome,
            c.time,
            a.time
        );
    }
}
