//! One solved sweep instance (a [`Row`]: its points, NN and SHP paths,
//! bounds and timings) and how its SHP is known ([`Proof`]): the record that
//! compute produces and the growth fits, proofs, state-space studies, tables
//! and figures read.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use turret_shp::ShpPath;

use super::params::PointSet;

/// Every path starts at point 0 of its set (the turret is already on it).
pub const START: usize = 0;

/// Convergence history of one Lloyd relaxation.
#[derive(Debug, Clone, Default)]
pub struct LloydTrace {
    pub energy: Vec<f64>,
    pub max_move: Vec<f64>,
    pub converged: bool,
}

/// One solved instance.
#[derive(Debug, Clone)]
pub struct Row {
    pub point_set: PointSet,
    pub n: usize,
    pub points: Vec<Vector3<f64>>,
    pub nn: ShpPath,
    pub shp: ShpPath,
    pub heuristic_length: f64,
    /// The Held-Karp 1-tree bound.
    pub lower_bound: f64,
    /// The best proven lower bound: the optimum (within the proof's
    /// tolerance) where exact, else the better of branch and cut's and
    /// Held-Karp's.
    pub proven_bound: f64,
    pub proof: Proof,
    pub lloyd: Option<LloydTrace>,
    /// NN, heuristic, Held-Karp bound (or DP), branch and cut.
    pub seconds: [f64; 4],
}

impl Row {
    /// True when `shp` is proven optimal.
    pub fn exact(&self) -> bool {
        self.proof.is_exact()
    }
    /// Certified relative gap of the SHP over the best proven bound (0
    /// within the proof's tolerance where exact).
    pub fn gap(&self) -> f64 {
        (self.shp.length - self.proven_bound) / self.proven_bound
    }
    /// The optimum, where proven.
    pub fn optimum(&self) -> Option<f64> {
        self.exact().then_some(self.shp.length)
    }
    /// How far the heuristic is above the optimum (relative), where proven.
    pub fn heuristic_excess(&self) -> Option<f64> {
        self.optimum().map(|o| (self.heuristic_length - o) / o)
    }
    /// How far the optimum is above the Held-Karp bound (relative), where proven.
    pub fn bound_gap(&self) -> Option<f64> {
        self.optimum()
            .map(|o| (o - self.lower_bound) / self.lower_bound)
    }
    /// NN excess over the SHP: over the optimum where proven.
    pub fn nn_excess_percent(&self) -> f64 {
        100.0 * (self.nn.length / self.shp.length - 1.0)
    }
}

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
