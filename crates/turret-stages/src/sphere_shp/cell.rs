//! One solved instance in the form a shard stores it: plain numbers only
//! (points as [x, y, z], paths as visiting order and length). The job (point
//! set, metric, n) is the cell's index, so it is not stored.

use nalgebra::Vector3;
use turret_pipeline::prelude::*;
use turret_shp::ShpPath;

use super::compute::{LloydTrace, Row};
use super::params::PointSet;
use super::proof::Proof;

#[derive(Debug, Serialize, Deserialize)]
pub struct RowCell {
    points: Vec<[f64; 3]>,
    nn: (Vec<usize>, f64),
    shp: (Vec<usize>, f64),
    heuristic_length: f64,
    lower_bound: f64,
    proven_bound: f64,
    proof: Proof,
    /// Lloyd's (energy, max move, converged), for relaxed sets.
    lloyd: Option<(Vec<f64>, Vec<f64>, bool)>,
    seconds: [f64; 4],
}

fn path(p: ShpPath) -> (Vec<usize>, f64) {
    (p.order, p.length)
}

fn unpath((order, length): (Vec<usize>, f64)) -> ShpPath {
    ShpPath { order, length }
}

impl From<Row> for RowCell {
    fn from(r: Row) -> Self {
        RowCell {
            points: r.points.iter().map(|v| [v.x, v.y, v.z]).collect(),
            nn: path(r.nn),
            shp: path(r.shp),
            heuristic_length: r.heuristic_length,
            lower_bound: r.lower_bound,
            proven_bound: r.proven_bound,
            proof: r.proof,
            lloyd: r.lloyd.map(|l| (l.energy, l.max_move, l.converged)),
            seconds: r.seconds,
        }
    }
}

impl RowCell {
    /// The row of an instance of `n` points labelled `point_set`.
    pub fn into_row(self, point_set: PointSet, n: usize) -> Row {
        Row {
            point_set,
            n,
            points: self
                .points
                .iter()
                .map(|&[x, y, z]| Vector3::new(x, y, z))
                .collect(),
            nn: unpath(self.nn),
            shp: unpath(self.shp),
            heuristic_length: self.heuristic_length,
            lower_bound: self.lower_bound,
            proven_bound: self.proven_bound,
            proof: self.proof,
            lloyd: self.lloyd.map(|(energy, max_move, converged)| LloydTrace {
                energy,
                max_move,
                converged,
            }),
            seconds: self.seconds,
        }
    }
}
