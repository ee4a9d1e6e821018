//! One call that gives the NN path, the best SHP found and its certificate.

use crate::bound::{BoundOptions, held_karp_bound};
use crate::exact::{MAX_EXACT, exact_shp};
use crate::heuristic::{HeuristicOptions, heuristic_shp};
use crate::metric::Instance;
use crate::nn::nearest_neighbour;
use crate::path::ShpPath;

/// NN path, SHP (exact when small enough, heuristic otherwise) and a lower bound.
#[derive(Debug, Clone)]
pub struct ShpSolution {
    pub nn: ShpPath,
    pub shp: ShpPath,
    /// Certified lower bound on the optimal SHP length.
    pub lower_bound: f64,
    /// True when `shp` came from the exact dynamic programme.
    pub exact: bool,
}

impl ShpSolution {
    /// Certified relative optimality gap `(shp - bound) / bound`.
    pub fn gap(&self) -> f64 {
        if self.lower_bound > 0.0 {
            (self.shp.length - self.lower_bound) / self.lower_bound
        } else {
            0.0
        }
    }

    /// NN excess over the SHP, in percent.
    pub fn nn_excess_percent(&self) -> f64 {
        if self.shp.length > 0.0 {
            100.0 * (self.nn.length / self.shp.length - 1.0)
        } else {
            0.0
        }
    }
}

/// Solves from `start`; exact (and the bound equal to it) for n <= `exact_up_to`.
pub fn solve(
    inst: &Instance,
    start: usize,
    exact_up_to: usize,
    h: &HeuristicOptions,
    b: &BoundOptions,
) -> ShpSolution {
    let nn = nearest_neighbour(inst, start);
    if inst.len() <= exact_up_to.min(MAX_EXACT) {
        let shp = exact_shp(inst, start);
        return ShpSolution {
            lower_bound: shp.length,
            nn,
            shp,
            exact: true,
        };
    }
    let shp = heuristic_shp(inst, start, h);
    let lower_bound = held_karp_bound(inst, start, shp.length, b)
        .value
        .min(shp.length);
    ShpSolution {
        nn,
        shp,
        lower_bound,
        exact: false,
    }
}
