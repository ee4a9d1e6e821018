//! Shortest Hamiltonian paths on the sphere of directions (paper Sec. III-A).
//!
//! Drones flying radially at the turret keep their directions, so defeating
//! them all is a shortest Hamiltonian path (SHP) through fixed points on the
//! unit sphere, from a fixed start (the first target) with a free end.
//!
//! * [`points`]: Fibonacci spiral and uniform random point sets.
//! * [`hull`], [`voronoi`], [`lloyd`]: the 3D convex hull (= spherical
//!   Delaunay triangulation), exact spherical Voronoi cells, and Lloyd's
//!   relaxation with its energy history.
//! * [`metric`]: geodesic and pan-tilt turret metrics, and [`metric::Instance`]
//!   (a point set with its metric and cached distances).
//! * [`nn`], [`heuristic`], [`exact`], [`bound`]: nearest neighbour, iterated
//!   2-opt/Or-opt local search, Held-Karp dynamic programme (n <= 15), and the
//!   Held-Karp 1-tree lower bound with subgradient ascent.
//! * [`branch_cut`]: proven-optimal paths by branch and cut on the
//!   subtour-elimination LP (`microlp`), with [`elimination`] (edges the
//!   1-tree bound rules out) and [`mincut`] (exact subtour separation).
//! * [`phantom`]: the paper's reading of a phantom tour as a path (the
//!   direction with the shortest first move).
//! * [`solve`]: all of them at once, giving a path with a certified gap.
//! * [`state_space`]: the turret's turn between positions at any distance,
//!   and evenly spread points on a cap (the "sphere is an upper limit" check).
//!
//! No I/O.

pub mod bound;
pub mod branch_cut;
pub mod elimination;
pub mod exact;
pub mod heuristic;
pub mod hull;
pub mod lloyd;
pub mod metric;
pub mod mincut;
pub mod nn;
pub mod path;
pub mod phantom;
pub mod points;
pub mod solve;
pub mod state_space;
pub mod voronoi;

pub use metric::{Instance, Metric};
pub use path::ShpPath;
