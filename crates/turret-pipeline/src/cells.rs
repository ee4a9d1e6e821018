//! Stages whose work is many independent cells ([`Cells`]), and the
//! type-erased handle ([`Sharding`]) the runner uses to compute some of them
//! (a shard) or to reduce all of them (a merge).
//!
//! The one rule that makes a split harmless: a shardable stage's `compute` is
//! [`compute_all`], i.e. `reduce` over every cell in global order. An
//! unsharded run and a merge of N shards therefore share every line after the
//! cells, and a cell depends on its index alone (never on K or N).
//!
//! Cells cross process boundaries as JSON ([`encode`], [`decode`]); the
//! workspace builds serde_json with `float_roundtrip`, so an f64 comes back
//! bit for bit (a test below fails if it does not).

use std::sync::Arc;

use rayon::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::compute::ComputeContext;
use crate::outputs::Outputs;
use crate::stage::{Claims, Stage};

/// A stage split into independent cells.
pub trait Cells: Stage {
    type Cell: Serialize + DeserializeOwned + Send;
    /// How many cells the stage has under `p`, in one fixed order.
    fn n_cells(&self, p: &Self::Params) -> usize;
    /// Cell `index` (global). Anything random in it derives from the stage
    /// seed and `index`, never from the shard.
    fn compute_cell(
        &self,
        p: &Self::Params,
        index: usize,
        ctx: &ComputeContext,
    ) -> anyhow::Result<Self::Cell>;
    /// A rough cost of cell `index`; cells run heaviest first, so the last
    /// big cell does not start when the others are done (results stay in
    /// index order, so the weights never change a number).
    fn weight(&self, _p: &Self::Params, _index: usize) -> usize {
        0
    }
    /// Every cell, in global order, into the stage's results.
    fn reduce(
        &self,
        p: &Self::Params,
        cells: Vec<Self::Cell>,
        ctx: &ComputeContext,
    ) -> anyhow::Result<Self::Results>;
}

/// What a shardable stage's `compute` is: its cells in parallel (collected
/// in global order), then `reduce`.
pub fn compute_all<S: Cells>(
    stage: &S,
    p: &S::Params,
    ctx: &ComputeContext,
) -> anyhow::Result<S::Results> {
    let all: Vec<usize> = (0..stage.n_cells(p)).collect();
    let cells = compute_some(stage, p, &all, ctx)?;
    stage.reduce(p, cells, ctx)
}

/// What a `reduce` pairs its cells with (the stage's own list of settings,
/// instances or samples), zipped in order; an error naming `what` if the
/// two counts differ, i.e. the list and `n_cells` disagree.
pub fn paired<T, C>(items: Vec<T>, cells: Vec<C>, what: &str) -> anyhow::Result<Vec<(T, C)>> {
    anyhow::ensure!(
        items.len() == cells.len(),
        "{} cells for {} {what}",
        cells.len(),
        items.len()
    );
    Ok(items.into_iter().zip(cells).collect())
}

/// The cells `indices`, in that order, with a progress bar over cells.
fn compute_some<S: Cells>(
    stage: &S,
    p: &S::Params,
    indices: &[usize],
    ctx: &ComputeContext,
) -> anyhow::Result<Vec<S::Cell>> {
    let mut order: Vec<usize> = (0..indices.len()).collect();
    order.sort_by_key(|&k| std::cmp::Reverse(stage.weight(p, indices[k])));
    let mut done: Vec<(usize, S::Cell)> = ctx.with_progress(indices.len(), "cells", |tick| {
        order
            .par_iter()
            .map(|&k| {
                let c = stage.compute_cell(p, indices[k], ctx);
                tick();
                c.map(|c| (k, c))
            })
            .collect::<anyhow::Result<_>>()
    })?;
    done.sort_by_key(|(k, _)| *k);
    Ok(done.into_iter().map(|(_, c)| c).collect())
}

/// One cell as it is stored in a shard.
pub type EncodedCell = serde_json::Value;

/// A cell in its stored form.
pub fn encode<C: Serialize>(cell: &C) -> anyhow::Result<EncodedCell> {
    Ok(serde_json::to_value(cell)?)
}

/// A stored cell back in its typed form.
pub fn decode<C: DeserializeOwned>(cell: EncodedCell) -> anyhow::Result<C> {
    Ok(serde_json::from_value(cell)?)
}

type ComputeCells =
    Box<dyn Fn(&[usize], &ComputeContext) -> anyhow::Result<Vec<EncodedCell>> + Send + Sync>;
type ReduceCells = Box<
    dyn Fn(Vec<EncodedCell>, &ComputeContext, &mut Outputs) -> anyhow::Result<Claims> + Send + Sync,
>;

/// A prepared stage's cells, type-erased: how many, computing some, and
/// reducing all of them through claims and outputs.
pub struct Sharding {
    pub n_cells: usize,
    compute: ComputeCells,
    reduce: ReduceCells,
}

impl Sharding {
    /// The handle for stage `S` under the validated `params`.
    pub fn of<S: Cells>(params: Arc<S::Params>) -> Self {
        let n_cells = S::default().n_cells(&params);
        let p = params.clone();
        let compute: ComputeCells = Box::new(move |indices, ctx| {
            compute_some(&S::default(), &p, indices, ctx)?
                .iter()
                .map(encode)
                .collect()
        });
        let reduce: ReduceCells = Box::new(move |cells, ctx, out| {
            let stage = S::default();
            let typed = cells
                .into_iter()
                .enumerate()
                .map(|(i, c)| {
                    decode(c).map_err(|e| anyhow::anyhow!("cell {i} of `{}`: {e}", S::NAME))
                })
                .collect::<anyhow::Result<Vec<S::Cell>>>()?;
            let results = stage.reduce(&params, typed, ctx)?;
            let claims = S::claims(&params, &results);
            stage.outputs(&params, &results, out)?;
            Ok(claims)
        });
        Self {
            n_cells,
            compute,
            reduce,
        }
    }

    /// The cells `indices`, in that order, encoded.
    pub fn compute(
        &self,
        indices: &[usize],
        ctx: &ComputeContext,
    ) -> anyhow::Result<Vec<EncodedCell>> {
        (self.compute)(indices, ctx)
    }

    /// Reduces every cell (global order), reads off the claims, writes the outputs.
    pub fn reduce(
        &self,
        cells: Vec<EncodedCell>,
        ctx: &ComputeContext,
        out: &mut Outputs,
    ) -> anyhow::Result<Claims> {
        (self.reduce)(cells, ctx, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lossy float format would break "merged = unsharded byte for byte"
    /// on roughly one value in ten; these must come back bit for bit.
    #[test]
    fn stored_cells_keep_every_f64_bit() {
        let mut values = vec![
            0.1,
            1.0 / 3.0,
            std::f64::consts::PI,
            f64::MIN_POSITIVE,
            f64::MAX,
            -0.0,
            5e-324,
            123_456.789_012_345_68,
        ];
        // A deterministic spread of bit patterns (finite ones only: JSON has no NaN).
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                values.push(v);
            }
            values.push((x >> 11) as f64 / (1u64 << 53) as f64 * 100.0);
        }
        let back: Vec<f64> = decode(encode(&values).unwrap()).unwrap();
        let text: Vec<f64> =
            serde_json::from_str(&serde_json::to_string(&encode(&values).unwrap()).unwrap())
                .unwrap();
        for ((a, b), c) in values.iter().zip(&back).zip(&text) {
            assert_eq!(a.to_bits(), b.to_bits(), "{a:e} came back as {b:e}");
            assert_eq!(
                a.to_bits(),
                c.to_bits(),
                "{a:e} came back from text as {c:e}"
            );
        }
    }
}
