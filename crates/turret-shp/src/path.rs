//! An open path through an SHP instance, starting at a fixed vertex.

/// Visiting order (the first entry is the fixed start) and its length.
#[derive(Debug, Clone, PartialEq)]
pub struct ShpPath {
    pub order: Vec<usize>,
    pub length: f64,
}

impl ShpPath {
    /// True when `order` starts at `start` and visits each of `0..n` once.
    pub fn is_hamiltonian_from(&self, start: usize, n: usize) -> bool {
        let mut seen = vec![false; n];
        self.order.len() == n
            && self.order.first() == Some(&start)
            && self
                .order
                .iter()
                .all(|&v| v < n && !std::mem::replace(&mut seen[v], true))
    }
}
