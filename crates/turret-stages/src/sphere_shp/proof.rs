//! How each row's SHP is known (the exact dynamic programme, branch and cut
//! closed within its tolerance, or the heuristic with its Held-Karp bound
//! when the node limit came first or the size was not tried), and the
//! paper's phantom-point reading of the proven optima (claim
//! `phantom-point-rule`).

use turret_pipeline::prelude::*;
use turret_shp::bound::LowerBound;
use turret_shp::branch_cut::{BranchCutOptions, branch_and_cut};
use turret_shp::phantom::{phantom_tour, shortest_first_move};
use turret_shp::{Instance, Metric, ShpPath};

use super::compute::{Row, START};
use super::params::{Params, PointSet};

/// What proves (or does not prove) a row's SHP optimal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Proof {
    /// The exact dynamic programme (n <= `exact_max_n`).
    Dp,
    /// The Held-Karp bound already meets the heuristic within
    /// `branch_cut_tolerance` (branch and cut has nothing to search).
    HeldKarp,
    /// Branch and cut closed every node within `branch_cut_tolerance`.
    BranchCut {
        nodes: usize,
        cuts: usize,
        columns: usize,
    },
    /// Branch and cut reached `branch_cut_node_limit` first.
    NodeLimit {
        nodes: usize,
        cuts: usize,
        columns: usize,
    },
    /// The LP solver failed; the heuristic and its bound stand.
    LpFailed,
    /// Not tried (above `branch_cut_max_n` or `lloyd_branch_cut_max_n`, or
    /// not a sweep instance).
    Untried,
}

impl Proof {
    pub fn is_exact(self) -> bool {
        matches!(self, Proof::Dp | Proof::HeldKarp | Proof::BranchCut { .. })
    }

    /// The table's label.
    pub fn as_str(self) -> &'static str {
        match self {
            Proof::Dp => "dp",
            Proof::HeldKarp => "held-karp",
            Proof::BranchCut { .. } => "branch-and-cut",
            Proof::NodeLimit { .. } => "node-limit",
            Proof::LpFailed => "lp-failed",
            Proof::Untried => "none",
        }
    }

    /// LP relaxations branch and cut solved (0 where it did not run).
    pub fn nodes(self) -> usize {
        match self {
            Proof::BranchCut { nodes, .. } | Proof::NodeLimit { nodes, .. } => nodes,
            _ => 0,
        }
    }

    /// Subtour constraints and LP columns (edges and ends left after
    /// elimination) of a search that ran (0 otherwise).
    pub fn size(self) -> (usize, usize) {
        match self {
            Proof::BranchCut { cuts, columns, .. } | Proof::NodeLimit { cuts, columns, .. } => {
                (cuts, columns)
            }
            _ => (0, 0),
        }
    }
}

/// The best path, the best proven lower bound on the optimum, and the proof.
pub struct Proved {
    pub shp: ShpPath,
    pub proven_bound: f64,
    pub proof: Proof,
}

/// Branch and cut from the heuristic path when n is at most `up_to`;
/// otherwise (and when it does not finish) the heuristic with the Held-Karp
/// bound.
pub fn branch_cut(
    p: &Params,
    inst: &Instance,
    heuristic: &ShpPath,
    held_karp: &LowerBound,
    up_to: usize,
) -> Proved {
    let fallback = |proof| Proved {
        shp: heuristic.clone(),
        proven_bound: held_karp.value.min(heuristic.length),
        proof,
    };
    if inst.len() > up_to {
        return fallback(Proof::Untried);
    }
    let opts = BranchCutOptions {
        node_limit: p.branch_cut_node_limit,
        tolerance: p.branch_cut_tolerance,
        ..Default::default()
    };
    match branch_and_cut(inst, START, heuristic, held_karp, &opts) {
        Ok(bc) => Proved {
            proven_bound: bc.lower_bound.max(held_karp.value).min(bc.path.length),
            proof: if bc.proven && bc.nodes == 0 {
                Proof::HeldKarp
            } else if bc.proven {
                Proof::BranchCut {
                    nodes: bc.nodes,
                    cuts: bc.cuts,
                    columns: bc.columns,
                }
            } else {
                Proof::NodeLimit {
                    nodes: bc.nodes,
                    cuts: bc.cuts,
                    columns: bc.columns,
                }
            },
            shp: bc.path,
        },
        Err(_) => fallback(Proof::LpFailed),
    }
}

/// The largest n up to which every Fibonacci sweep row is proven optimal (0 if none).
pub fn proven_up_to(rows: &[Row]) -> usize {
    rows.iter()
        .filter(|r| r.point_set == PointSet::Fibonacci)
        .take_while(|r| r.exact())
        .last()
        .map_or(0, |r| r.n)
}

/// The phantom-point rule on one proven optimum.
pub struct PhantomRow {
    pub n: usize,
    /// The rule's first move (towards the tour neighbour it chose) and the other one.
    pub first_move: f64,
    pub other_first_move: f64,
    /// Largest |rule's path - optimum| over the tour's two orientations (rad).
    pub difference: f64,
}

/// The rule applied to the optimal phantom tour of every proven Fibonacci
/// row (n >= 3: with fewer points there is no second direction).
pub fn phantom_rule(rows: &[Row], metric: Metric) -> Vec<PhantomRow> {
    rows.iter()
        .filter(|r| r.point_set == PointSet::Fibonacci && r.exact() && r.n >= 3)
        .map(|r| {
            let inst = Instance::new(r.points.clone(), metric);
            let tour = phantom_tour(&r.shp, r.n);
            let reversed: Vec<usize> = tour.iter().rev().copied().collect();
            let readings = [tour, reversed].map(|t| shortest_first_move(&inst, START, &t));
            PhantomRow {
                n: r.n,
                first_move: readings[0].first_move,
                other_first_move: readings[0].other_first_move,
                difference: readings
                    .iter()
                    .map(|x| (x.path.length - r.shp.length).abs())
                    .fold(0.0, f64::max),
            }
        })
        .collect()
}
