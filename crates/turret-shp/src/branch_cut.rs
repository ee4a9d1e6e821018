//! Proven-optimal shortest Hamiltonian paths (fixed start, free end) by
//! branch and cut on the subtour-elimination LP, what the paper used
//! Concorde for (Sec. III-A).
//!
//! The model is the paper's phantom tour written as a path: a variable
//! `x_e in [0, 1]` per real edge and `y_v in [0, 1]` per possible end `v`
//! (the phantom edge `h-v`; the edge `h-s` to the start is always in), with
//!
//! * degrees: `x(delta(s)) = 1`, `x(delta(v)) + y_v = 2` for `v != s`,
//!   `sum y = 1`;
//! * subtour elimination: `x(E(A)) <= |A| - 1` for every set `A` of at least
//!   two real vertices (written, when shorter, as the equivalent cut form
//!   `x(delta(A)) + y(A) >= 2 - [s in A]`).
//!
//! Only the edges that [`crate::elimination`] keeps are columns: a path
//! shorter than the cutoff uses no other edge, so the search is exact over
//! the complete graph. The LP relaxations are solved by `microlp`'s dual
//! simplex, warm-started after each added cut and each branching fix.
//! Violated subtour constraints are found exactly (connected components,
//! then every Stoer-Wagner phase cut of the support graph below 2,
//! [`crate::mincut`]) and kept in a pool that every node checks first. Nodes
//! are explored best bound first (ties by creation order), branching on the
//! most fractional variable; an integral LP solution that violates no subtour
//! constraint is a Hamiltonian path and may become the incumbent.
//!
//! The search stops when no open node's bound is below the cutoff
//! `incumbent * (1 - tolerance)` (proven: the incumbent is within the
//! relative `tolerance` of the optimum, up to the LP's feasibility tolerance
//! of 1e-7) or after `node_limit` LP solves (not proven). Every step is
//! deterministic, so a node limit, unlike a time limit, gives the same
//! answer on every machine.

use microlp::{
    ComparisonOp, Error, OptimizationDirection, Problem, Solution, SolveOptions, Variable,
};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::bound::LowerBound;
use crate::elimination::surviving_edges;
use crate::metric::Instance;
use crate::mincut::phase_cuts;
use crate::path::ShpPath;

/// Knobs of the search.
#[derive(Debug, Clone, Copy)]
pub struct BranchCutOptions {
    /// LP relaxations solved (root and every child) before giving up.
    pub node_limit: usize,
    /// Relative optimality tolerance: nodes whose bound is within it of the
    /// incumbent are closed.
    pub tolerance: f64,
    /// Separation rounds per node (each adds the violated cuts found).
    pub max_rounds: usize,
}

impl Default for BranchCutOptions {
    fn default() -> Self {
        BranchCutOptions {
            node_limit: 2000,
            tolerance: 1e-9,
            max_rounds: 200,
        }
    }
}

/// What the search proved.
#[derive(Debug, Clone)]
pub struct BranchCut {
    /// The best path (the incumbent given, or a shorter one found).
    pub path: ShpPath,
    /// A lower bound on the optimum: the smallest bound of an open or closed
    /// node, at most the cutoff the edges were eliminated with.
    pub lower_bound: f64,
    /// True when every node was closed within the tolerance.
    pub proven: bool,
    /// LP relaxations solved.
    pub nodes: usize,
    /// Subtour constraints added to the pool.
    pub cuts: usize,
    /// Real edges and ends left after elimination (the LP's columns).
    pub columns: usize,
    /// The root LP's bound (after its cuts).
    pub root_bound: f64,
}

/// Why a search could not run to its end.
#[derive(Debug, thiserror::Error)]
pub enum BranchCutError {
    #[error("the LP solver failed: {0}")]
    Lp(#[from] Error),
    #[error("the LP solver stopped without an answer")]
    Interrupted,
}

/// Branch and cut from `start`, with `incumbent` (a Hamiltonian path from
/// `start`, e.g. the heuristic's) as the first upper bound and the penalties
/// of `bound` (the Held-Karp ascent) for edge elimination.
pub fn branch_and_cut(
    inst: &Instance,
    start: usize,
    incumbent: &ShpPath,
    bound: &LowerBound,
    opts: &BranchCutOptions,
) -> Result<BranchCut, BranchCutError> {
    let n = inst.len();
    assert!(
        incumbent.is_hamiltonian_from(start, n),
        "the incumbent must be a path from the start"
    );
    let cutoff = incumbent.length * (1.0 - opts.tolerance);
    if n <= 2 || bound.value >= cutoff {
        return Ok(BranchCut {
            path: incumbent.clone(),
            lower_bound: bound.value.min(incumbent.length),
            proven: true,
            nodes: 0,
            cuts: 0,
            columns: 0,
            root_bound: bound.value,
        });
    }
    let survivors = surviving_edges(inst, start, &bound.penalties, cutoff);
    let model = Model::new(inst, start, &survivors.edges, &survivors.ends);
    Search::new(model, incumbent.clone(), cutoff, opts).run()
}

/// A column of the LP: a real edge or a path end.
#[derive(Debug, Clone, Copy)]
enum Column {
    Edge(usize, usize),
    End(usize),
}

/// The LP columns and the degree constraints.
struct Model<'a> {
    inst: &'a Instance,
    start: usize,
    columns: Vec<Column>,
    vars: Vec<Variable>,
    /// Per vertex, (neighbour, column) of its surviving edges.
    incident: Vec<Vec<(usize, usize)>>,
    /// Per vertex, its end column if it may end the path.
    end_column: Vec<Option<usize>>,
    problem: Problem,
}

impl<'a> Model<'a> {
    fn new(inst: &'a Instance, start: usize, edges: &[(usize, usize)], ends: &[usize]) -> Self {
        let n = inst.len();
        let mut problem = Problem::new(OptimizationDirection::Minimize);
        let mut columns = vec![];
        let mut vars = vec![];
        let mut incident = vec![vec![]; n];
        let mut end_column = vec![None; n];
        for &(i, j) in edges {
            incident[i].push((j, columns.len()));
            incident[j].push((i, columns.len()));
            columns.push(Column::Edge(i, j));
            vars.push(problem.add_var(inst.dist(i, j), (0.0, 1.0)));
        }
        for &v in ends {
            end_column[v] = Some(columns.len());
            columns.push(Column::End(v));
            vars.push(problem.add_var(0.0, (0.0, 1.0)));
        }
        for v in 0..n {
            let mut row: Vec<(Variable, f64)> =
                incident[v].iter().map(|&(_, c)| (vars[c], 1.0)).collect();
            row.extend(end_column[v].map(|c| (vars[c], 1.0)));
            let degree = if v == start { 1.0 } else { 2.0 };
            problem.add_constraint(row.as_slice(), ComparisonOp::Eq, degree);
        }
        let ends_row: Vec<(Variable, f64)> = ends
            .iter()
            .map(|&v| (vars[end_column[v].unwrap()], 1.0))
            .collect();
        problem.add_constraint(ends_row.as_slice(), ComparisonOp::Eq, 1.0);
        Model {
            inst,
            start,
            columns,
            vars,
            incident,
            end_column,
            problem,
        }
    }

    fn values(&self, sol: &Solution) -> Vec<f64> {
        self.vars.iter().map(|&v| sol.var_value(v)).collect()
    }

    /// The subtour constraint of vertex set `set` (at least two vertices),
    /// in whichever form has fewer terms.
    fn subtour_row(&self, set: &[usize]) -> Cut {
        let mut inside = vec![false; self.inst.len()];
        set.iter().for_each(|&v| inside[v] = true);
        let mut packing = vec![];
        let mut crossing = vec![];
        for &v in set {
            for &(u, c) in &self.incident[v] {
                if !inside[u] {
                    crossing.push(c);
                } else if v < u {
                    packing.push(c);
                }
            }
            crossing.extend(self.end_column[v]);
        }
        if packing.len() <= crossing.len() {
            Cut {
                columns: packing,
                at_most: true,
                rhs: set.len() as f64 - 1.0,
            }
        } else {
            let rhs = if inside[self.start] { 1.0 } else { 2.0 };
            Cut {
                columns: crossing,
                at_most: false,
                rhs,
            }
        }
    }
}

/// A subtour constraint: the sum of `columns` (coefficient 1) at most
/// (packing form) or at least (cut form) `rhs`.
#[derive(Debug, Clone, PartialEq)]
struct Cut {
    columns: Vec<usize>,
    at_most: bool,
    rhs: f64,
}

/// Violation below which a constraint counts as met (above the LP's own
/// feasibility tolerance, 1e-7).
const VIOLATION: f64 = 1e-6;
/// Distance from 0 or 1 within which an LP value counts as integral.
const INTEGRAL: f64 = 1e-6;

impl Cut {
    fn violation(&self, x: &[f64]) -> f64 {
        let lhs: f64 = self.columns.iter().map(|&c| x[c]).sum();
        if self.at_most {
            lhs - self.rhs
        } else {
            self.rhs - lhs
        }
    }

    fn op(&self) -> ComparisonOp {
        if self.at_most {
            ComparisonOp::Le
        } else {
            ComparisonOp::Ge
        }
    }
}

/// An open node: its LP (with the cuts it has) and its bound.
struct Node {
    bound: f64,
    id: usize,
    lp: Solution,
}

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
/// The heap pops the lowest bound first, then the oldest node.
impl Ord for Node {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .bound
            .total_cmp(&self.bound)
            .then(other.id.cmp(&self.id))
    }
}

/// What solving one node's cut loop gave.
enum Outcome {
    /// Infeasible, or its bound reached the cutoff (with that bound).
    Closed(Option<f64>),
    /// An integral solution without subtours: a path.
    Path(ShpPath, f64),
    /// A fractional solution to branch on.
    Open(Solution, Vec<f64>),
}

struct Search<'a> {
    model: Model<'a>,
    opts: BranchCutOptions,
    best: ShpPath,
    cutoff: f64,
    /// The smallest bound of a node closed by its bound.
    closed_bound: f64,
    /// Cutoff the edges were eliminated with: no path off the columns is shorter.
    elimination_cutoff: f64,
    pool: Vec<Cut>,
    nodes: usize,
    next_id: usize,
}

impl<'a> Search<'a> {
    fn new(model: Model<'a>, incumbent: ShpPath, cutoff: f64, opts: &BranchCutOptions) -> Self {
        Search {
            model,
            opts: *opts,
            best: incumbent,
            cutoff,
            closed_bound: f64::INFINITY,
            elimination_cutoff: cutoff,
            pool: vec![],
            nodes: 0,
            next_id: 0,
        }
    }

    fn run(mut self) -> Result<BranchCut, BranchCutError> {
        let mut options = SolveOptions::default();
        options.presolve = false;
        self.nodes = 1;
        let mut open = BinaryHeap::new();
        let mut root_bound = f64::INFINITY;
        let root = match self.model.problem.solve_with(options) {
            Ok(o) => o.into_solution().map_err(|_| BranchCutError::Interrupted)?,
            // No path on the surviving columns: none is shorter than the cutoff.
            Err(Error::Infeasible) => return Ok(self.finish(open, root_bound)),
            Err(e) => return Err(e.into()),
        };
        match self.cut_loop(root)? {
            Outcome::Closed(b) => root_bound = b.unwrap_or(root_bound),
            Outcome::Path(p, b) => {
                root_bound = b;
                self.offer(p);
            }
            Outcome::Open(lp, x) => {
                root_bound = lp.objective();
                self.branch(lp, &x, &mut open)?;
            }
        }
        while let Some(node) = open.pop() {
            if node.bound >= self.cutoff {
                self.closed_bound = self.closed_bound.min(node.bound);
                continue;
            }
            if self.nodes >= self.opts.node_limit {
                open.push(node);
                break;
            }
            match self.cut_loop(node.lp)? {
                Outcome::Closed(_) => {}
                Outcome::Path(p, _) => self.offer(p),
                Outcome::Open(lp, x) => self.branch(lp, &x, &mut open)?,
            }
        }
        Ok(self.finish(open, root_bound))
    }

    fn finish(self, open: BinaryHeap<Node>, root_bound: f64) -> BranchCut {
        let open_bound = open.iter().map(|n| n.bound).fold(f64::INFINITY, f64::min);
        let lower_bound = open_bound
            .min(self.closed_bound)
            .min(self.elimination_cutoff)
            .min(self.best.length);
        BranchCut {
            proven: open.is_empty(),
            lower_bound,
            nodes: self.nodes,
            cuts: self.pool.len(),
            columns: self.model.columns.len(),
            root_bound: root_bound.min(self.best.length),
            path: self.best,
        }
    }

    /// A path found in the search replaces the incumbent when shorter.
    fn offer(&mut self, p: ShpPath) {
        if p.length < self.best.length {
            self.cutoff = p.length * (1.0 - self.opts.tolerance);
            self.best = p;
        }
    }

    /// Adds violated subtour constraints until none is left (or the node
    /// closes, or the round limit is reached).
    fn cut_loop(&mut self, mut lp: Solution) -> Result<Outcome, BranchCutError> {
        for _ in 0..self.opts.max_rounds {
            let bound = lp.objective();
            if bound >= self.cutoff {
                self.closed_bound = self.closed_bound.min(bound);
                return Ok(Outcome::Closed(Some(bound)));
            }
            let x = self.model.values(&lp);
            let mut cuts: Vec<Cut> = self
                .pool
                .iter()
                .filter(|c| c.violation(&x) > VIOLATION)
                .cloned()
                .collect();
            if cuts.is_empty() {
                cuts = self.separate(&x);
                self.pool.extend(cuts.iter().cloned());
            }
            if cuts.is_empty() {
                return Ok(match self.as_path(&x) {
                    Some(p) => Outcome::Path(p, bound),
                    None => Outcome::Open(lp, x),
                });
            }
            for cut in cuts {
                let row: Vec<(Variable, f64)> = cut
                    .columns
                    .iter()
                    .map(|&c| (self.model.vars[c], 1.0))
                    .collect();
                match lp.add_constraint(row.as_slice(), cut.op(), cut.rhs) {
                    Ok(o) => lp = o.into_solution().map_err(|_| BranchCutError::Interrupted)?,
                    Err(Error::Infeasible) => return Ok(Outcome::Closed(None)),
                    Err(e) => return Err(e.into()),
                }
            }
        }
        let x = self.model.values(&lp);
        Ok(Outcome::Open(lp, x))
    }

    /// Violated subtour constraints of the LP point `x`: the phase cuts of its
    /// support graph (the phantom vertex `n` included) below 2.
    fn separate(&self, x: &[f64]) -> Vec<Cut> {
        let n = self.model.inst.len();
        let h = n;
        let mut edges = vec![(h, self.model.start, 1.0)];
        for (c, col) in self.model.columns.iter().enumerate() {
            if x[c] > 1e-9 {
                edges.push(match *col {
                    Column::Edge(i, j) => (i, j, x[c]),
                    Column::End(v) => (h, v, x[c]),
                });
            }
        }
        let (cuts, _) = phase_cuts(n + 1, &edges, 2.0 - VIOLATION);
        let mut rows: Vec<Cut> = vec![];
        for cut in cuts {
            // The side without the phantom vertex is the set A.
            let set: Vec<usize> = if cut.side.contains(&h) {
                let mut inside = vec![false; n + 1];
                cut.side.iter().for_each(|&v| inside[v] = true);
                (0..n).filter(|&v| !inside[v]).collect()
            } else {
                cut.side
            };
            if set.len() < 2 {
                continue;
            }
            let row = self.model.subtour_row(&set);
            if row.violation(x) > VIOLATION && !rows.contains(&row) {
                rows.push(row);
            }
        }
        rows
    }

    /// The path of an integral point without subtours.
    fn as_path(&self, x: &[f64]) -> Option<ShpPath> {
        if x.iter().any(|&v| v > INTEGRAL && v < 1.0 - INTEGRAL) {
            return None;
        }
        let n = self.model.inst.len();
        let mut order = vec![self.model.start];
        let mut prev = usize::MAX;
        let mut cur = self.model.start;
        while order.len() < n {
            let next = self.model.incident[cur]
                .iter()
                .find(|&&(u, c)| u != prev && x[c] > 0.5)
                .map(|&(u, _)| u)?;
            order.push(next);
            (prev, cur) = (cur, next);
        }
        let path = ShpPath {
            length: self.model.inst.path_length(&order),
            order,
        };
        path.is_hamiltonian_from(self.model.start, n)
            .then_some(path)
    }

    /// Two children, the most fractional variable fixed to 1 and to 0.
    fn branch(
        &mut self,
        lp: Solution,
        x: &[f64],
        open: &mut BinaryHeap<Node>,
    ) -> Result<(), BranchCutError> {
        let (col, _) = x
            .iter()
            .enumerate()
            .map(|(c, &v)| (c, (v - 0.5).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
            .expect("the LP has columns");
        let var = self.model.vars[col];
        for value in [1.0, 0.0] {
            if self.nodes >= self.opts.node_limit {
                // Not solved: the child keeps its parent's bound.
                open.push(Node {
                    bound: lp.objective(),
                    id: self.next_id,
                    lp: lp.clone(),
                });
                self.next_id += 1;
                continue;
            }
            self.nodes += 1;
            match lp.clone().fix_var(var, value) {
                Ok(o) => {
                    let child = o.into_solution().map_err(|_| BranchCutError::Interrupted)?;
                    let bound = child.objective();
                    if bound < self.cutoff {
                        open.push(Node {
                            bound,
                            id: self.next_id,
                            lp: child,
                        });
                        self.next_id += 1;
                    } else {
                        self.closed_bound = self.closed_bound.min(bound);
                    }
                }
                Err(Error::Infeasible) => {}
                Err(e) => return Err(e.into()),
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bound::{BoundOptions, held_karp_bound};
    use crate::exact::exact_shp;
    use crate::heuristic::{HeuristicOptions, heuristic_shp};
    use crate::metric::Metric;
    use crate::nn::nearest_neighbour;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use nalgebra::Vector3;
    use rand::SeedableRng;
    use rand::seq::SliceRandom;

    /// Branch and cut from `incumbent`, with the Held-Karp penalties.
    fn prove(inst: &Instance, start: usize, incumbent: &ShpPath) -> BranchCut {
        let lb = held_karp_bound(inst, start, incumbent.length, &BoundOptions::default());
        branch_and_cut(inst, start, incumbent, &lb, &BranchCutOptions::default()).expect("LP")
    }

    /// Against the dynamic programme, from the NN path (a poor incumbent, so
    /// the search itself has to find the optimum), both metrics.
    #[test]
    fn matches_the_exact_dp_up_to_15_points() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for n in (2..=12).chain([13, 15]) {
                for trial in 0..3 {
                    let inst = Instance::new(uniform_sphere(n, &mut rng), metric);
                    let start = trial % n;
                    let dp = exact_shp(&inst, start);
                    let bc = prove(&inst, start, &nearest_neighbour(&inst, start));
                    assert!(bc.proven, "{metric:?} n={n}");
                    assert!(bc.path.is_hamiltonian_from(start, n));
                    assert!((bc.path.length - inst.path_length(&bc.path.order)).abs() < 1e-12);
                    assert!(
                        (bc.path.length - dp.length).abs() <= 1e-9 * dp.length,
                        "{metric:?} n={n}: {} vs DP {}",
                        bc.path.length,
                        dp.length
                    );
                    assert!(bc.lower_bound <= dp.length + 1e-9);
                }
            }
        }
    }

    fn on_equator(degrees: &[f64]) -> Vec<Vector3<f64>> {
        degrees
            .iter()
            .map(|d| Vector3::new(d.to_radians().cos(), d.to_radians().sin(), 0.0))
            .collect()
    }

    /// n points on one great-circle arc shorter than pi: from an end the
    /// optimum is the arc; from an inner point, first to the nearer end and
    /// back (`span + min(a, b)`). The incumbent is a random order.
    #[test]
    fn finds_the_known_optimum_on_an_arc() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut degrees: Vec<f64> = (0..60)
            .map(|k| 150.0 * k as f64 / 59.0 + 0.6 * ((k * 37 % 11) as f64 / 11.0))
            .collect();
        degrees.sort_by(f64::total_cmp);
        let mut idx: Vec<usize> = (0..60).collect();
        idx.shuffle(&mut rng);
        let pts: Vec<Vector3<f64>> = idx.iter().map(|&k| on_equator(&[degrees[k]])[0]).collect();
        let inst = Instance::new(pts, Metric::Geodesic);
        let span = (degrees[59] - degrees[0]).to_radians();
        for (start_rank, expected) in [
            (0, span),
            (20, span + (degrees[20] - degrees[0]).to_radians()),
        ] {
            let start = idx.iter().position(|&k| k == start_rank).unwrap();
            let mut order: Vec<usize> = (0..60).filter(|&v| v != start).collect();
            order.shuffle(&mut rng);
            order.insert(0, start);
            let poor = ShpPath {
                length: inst.path_length(&order),
                order,
            };
            let bc = prove(&inst, start, &poor);
            assert!(bc.proven);
            assert!(
                (bc.path.length - expected).abs() < 1e-9,
                "{} vs {expected}",
                bc.path.length
            );
        }
    }

    /// The 12 icosahedron vertices: every step is at least an edge, and a
    /// Hamiltonian path along edges exists, so the optimum is 11 edges.
    #[test]
    fn finds_the_known_optimum_on_the_icosahedron() {
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        let mut pts = vec![];
        for a in [-1.0, 1.0] {
            for b in [-phi, phi] {
                pts.extend([
                    Vector3::new(0.0, a, b),
                    Vector3::new(a, b, 0.0),
                    Vector3::new(b, 0.0, a),
                ]);
            }
        }
        let inst = Instance::new(
            pts.iter().map(|p| p.normalize()).collect(),
            Metric::Geodesic,
        );
        let edge = (1.0 / 5f64.sqrt()).acos();
        let bc = prove(&inst, 0, &nearest_neighbour(&inst, 0));
        assert!(bc.proven);
        assert!((bc.path.length - 11.0 * edge).abs() < 1e-9);
    }

    /// A moderate Fibonacci set: proven, never longer than the heuristic,
    /// its bound between the Held-Karp bound and the optimum, and the same
    /// answer on a second run.
    #[test]
    fn proves_a_fibonacci_set_and_is_deterministic() {
        let inst = Instance::new(fibonacci_sphere(100), Metric::Geodesic);
        let h = heuristic_shp(
            &inst,
            0,
            &HeuristicOptions {
                kicks: 200,
                ..Default::default()
            },
        );
        let lb = held_karp_bound(&inst, 0, h.length, &BoundOptions::default());
        let run = || branch_and_cut(&inst, 0, &h, &lb, &BranchCutOptions::default()).unwrap();
        let (a, b) = (run(), run());
        assert!(a.proven);
        assert!(a.path.length <= h.length);
        assert!(lb.value <= a.lower_bound + 1e-12 && a.lower_bound <= a.path.length);
        assert!(a.path.length - a.lower_bound <= 1e-9 * a.path.length);
        assert_eq!((a.path.clone(), a.nodes, a.cuts), (b.path, b.nodes, b.cuts));
    }

    /// A node limit too small to finish leaves the incumbent and a valid bound.
    #[test]
    fn a_node_limit_stops_without_a_proof() {
        let inst = Instance::new(fibonacci_sphere(100), Metric::Geodesic);
        let nn = nearest_neighbour(&inst, 0);
        let lb = held_karp_bound(&inst, 0, nn.length, &BoundOptions::default());
        let opts = BranchCutOptions {
            node_limit: 3,
            ..Default::default()
        };
        let bc = branch_and_cut(&inst, 0, &nn, &lb, &opts).unwrap();
        assert!(!bc.proven);
        assert!(bc.nodes <= 3);
        let full = branch_and_cut(&inst, 0, &nn, &lb, &BranchCutOptions::default()).unwrap();
        assert!(full.proven);
        assert!(
            bc.lower_bound <= full.path.length + 1e-12
                && bc.path.length >= full.path.length - 1e-12
        );
    }
}
