//! Shard K of N: which of a stage's cells it computes, its manifest, and where
//! it lives on disk.
//!
//! **Assignment.** Cell `i` (0-based, in the stage's own cell order) belongs to
//! shard `K` of `N` when `i mod N = K - 1`: round-robin. A stage lists its
//! cells in nested-loop order (n values ascending, settings within settings),
//! so the cost of a cell tends to grow or cluster along that order; contiguous
//! blocks would hand the last shard all the large-n cells, while round-robin
//! deals every stretch of the order out across all shards. Shard sizes differ
//! by at most one cell, and the assignment depends on `(i, N)` alone.
//!
//! **Seeds.** A shard yields *global* cell indices; a stage derives each
//! cell's seed from that index (and the stage seed), never from K or N, so
//! a cell computes the same numbers in every split and in the unsharded run.
//! [`gather`] puts the cells of all shards back into the global order, the
//! order in which the unsharded run reduces them.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The largest shard count accepted. Far more than a sweep here needs (and
/// more than Slurm's default `MaxArraySize` of 1001 allows in one array), yet
/// small enough that a typo like `1/1000000` is caught.
pub const MAX_SHARDS: u32 = 10_000;

/// The folder of a stage's shards, under its results folder.
pub const SHARDS_DIR: &str = "shards";
/// The manifest file inside each shard's folder.
pub const MANIFEST_FILE: &str = "shard.json";

/// Shard `index` of `count` (1-based: `1 <= index <= count`), written `K/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct ShardSpec {
    index: u32,
    count: u32,
}

/// Why a `K/N` text is not a shard spec; each message quotes the input.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardSpecError {
    #[error(
        "`{input}` is not a shard spec: expected K/N, two whole numbers without spaces (shard K of N), e.g. 2/8"
    )]
    Malformed { input: String },
    #[error("`{input}`: shards are numbered from 1, so K must be at least 1")]
    IndexZero { input: String },
    #[error(
        "`{input}`: shard {index} does not exist in a split into {count} (K must be at most N)"
    )]
    IndexAboveCount {
        input: String,
        index: u64,
        count: u64,
    },
    #[error("`{input}`: a split needs at least one shard (N must be at least 1)")]
    CountZero { input: String },
    #[error("`{input}`: at most {MAX_SHARDS} shards (N = {count})")]
    CountTooLarge { input: String, count: u64 },
}

impl ShardSpec {
    /// Shard `index` of `count`, checked like the text form.
    pub fn new(index: u32, count: u32) -> Result<Self, ShardSpecError> {
        Self::checked(
            u64::from(index),
            u64::from(count),
            &format!("{index}/{count}"),
        )
    }

    fn checked(index: u64, count: u64, input: &str) -> Result<Self, ShardSpecError> {
        let input = input.to_string();
        if count == 0 {
            return Err(ShardSpecError::CountZero { input });
        }
        if count > u64::from(MAX_SHARDS) {
            return Err(ShardSpecError::CountTooLarge { input, count });
        }
        if index == 0 {
            return Err(ShardSpecError::IndexZero { input });
        }
        if index > count {
            return Err(ShardSpecError::IndexAboveCount {
                input,
                index,
                count,
            });
        }
        // Both fit in u32: count <= MAX_SHARDS and index <= count.
        Ok(Self {
            index: index as u32,
            count: count as u32,
        })
    }

    /// Every shard of a split into `count`, in order 1..=count.
    pub fn all(count: u32) -> Result<Vec<Self>, ShardSpecError> {
        Self::new(1, count)?;
        Ok((1..=count).map(|index| Self { index, count }).collect())
    }

    /// K, 1-based.
    pub fn index(&self) -> u32 {
        self.index
    }

    /// N.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// The Slurm array task id that runs this shard: K - 1.
    pub fn array_task_id(&self) -> u32 {
        self.index - 1
    }

    /// Whether global cell `cell` belongs to this shard.
    pub fn owns(&self, cell: usize) -> bool {
        cell % self.count as usize == self.array_task_id() as usize
    }

    /// The global indices of this shard's cells among `n_cells`, ascending.
    pub fn cells(&self, n_cells: usize) -> impl Iterator<Item = usize> + use<> {
        (self.array_task_id() as usize..n_cells).step_by(self.count as usize)
    }

    /// How many of `n_cells` cells this shard computes.
    pub fn cell_count(&self, n_cells: usize) -> usize {
        n_cells
            .saturating_sub(self.array_task_id() as usize)
            .div_ceil(self.count as usize)
    }

    /// The folder name of this shard, e.g. `shard-03-of-16`: K zero-padded to
    /// the width of N, so that a listing sorts in shard order.
    pub fn dir_name(&self) -> String {
        let width = self.count.to_string().len();
        format!("shard-{:0width$}-of-{}", self.index, self.count)
    }
}

impl FromStr for ShardSpec {
    type Err = ShardSpecError;

    fn from_str(input: &str) -> Result<Self, Self::Err> {
        let malformed = || ShardSpecError::Malformed {
            input: input.to_string(),
        };
        let (k, n) = input.split_once('/').ok_or_else(malformed)?;
        let number = |s: &str| -> Result<u64, ShardSpecError> {
            // Digits only: no sign, no spaces; 19 digits always fit in u64.
            if s.is_empty() || s.len() > 19 || !s.bytes().all(|b| b.is_ascii_digit()) {
                return Err(malformed());
            }
            s.parse().map_err(|_| malformed())
        };
        Self::checked(number(k)?, number(n)?, input)
    }
}

impl fmt::Display for ShardSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl TryFrom<String> for ShardSpec {
    type Error = ShardSpecError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<ShardSpec> for String {
    fn from(spec: ShardSpec) -> String {
        spec.to_string()
    }
}

/// Why the cells of a set of shards cannot be put back into one sequence.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GatherError {
    #[error("shard {shard} belongs to a split into {}, not {expected}", shard.count())]
    OtherSplit { shard: ShardSpec, expected: u32 },
    #[error("shard {shard} given twice")]
    Duplicate { shard: ShardSpec },
    #[error("shard {shard} holds {found} cells; of {n_cells} cells it owns {expected}")]
    CellCount {
        shard: ShardSpec,
        found: usize,
        expected: usize,
        n_cells: usize,
    },
    #[error("shard {shard} missing")]
    Missing { shard: ShardSpec },
    #[error(transparent)]
    Count(#[from] ShardSpecError),
}

/// The cells of all `count` shards, back in global cell order.
///
/// Each part is a shard with its cells in the order [`ShardSpec::cells`]
/// lists them. The result is what the unsharded run computes in one go, so
/// a stage reduces it with the very same code.
pub fn gather<C>(
    n_cells: usize,
    count: u32,
    parts: impl IntoIterator<Item = (ShardSpec, Vec<C>)>,
) -> Result<Vec<C>, GatherError> {
    let shards = ShardSpec::all(count)?;
    let mut seen = vec![false; count as usize];
    let mut slots: Vec<Option<C>> = std::iter::repeat_with(|| None).take(n_cells).collect();
    for (shard, cells) in parts {
        if shard.count() != count {
            return Err(GatherError::OtherSplit {
                shard,
                expected: count,
            });
        }
        let slot = &mut seen[shard.array_task_id() as usize];
        if std::mem::replace(slot, true) {
            return Err(GatherError::Duplicate { shard });
        }
        let expected = shard.cell_count(n_cells);
        if cells.len() != expected {
            return Err(GatherError::CellCount {
                shard,
                found: cells.len(),
                expected,
                n_cells,
            });
        }
        for (index, cell) in shard.cells(n_cells).zip(cells) {
            slots[index] = Some(cell);
        }
    }
    if let Some(shard) = shards.iter().find(|s| !seen[s.array_task_id() as usize]) {
        return Err(GatherError::Missing { shard: *shard });
    }
    // Every shard placed its full share, and the shares partition 0..n_cells.
    Ok(slots.into_iter().map(|c| c.expect("cell placed")).collect())
}

/// What a shard records next to its cells: enough to tell whether it belongs
/// to the current run of its stage, and which cells it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    pub stage: String,
    pub profile: String,
    /// Hash of the stage's resolved parameters (profile applied).
    pub params_hash: String,
    pub shard: ShardSpec,
    /// How many cells the whole stage has under these parameters.
    pub n_cells: usize,
    /// Global indices of the cells this shard computed, ascending.
    pub cells: Vec<usize>,
    pub tool_version: String,
    pub wall_time_s: f64,
}

impl ShardManifest {
    /// The cells this shard should hold: what [`ShardSpec::cells`] lists.
    pub fn expected_cells(&self) -> Vec<usize> {
        self.shard.cells(self.n_cells).collect()
    }
}

/// `<out>/<stage>/shards`: where the shards of `stage` live.
pub fn shards_dir(out_dir: &Path, stage: &str) -> PathBuf {
    out_dir.join(stage).join(SHARDS_DIR)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(s: &str) -> ShardSpec {
        s.parse().unwrap()
    }

    #[test]
    fn parses_and_prints_k_of_n() {
        let s = spec("3/8");
        assert_eq!((s.index(), s.count()), (3, 8));
        assert_eq!(s.to_string(), "3/8");
        assert_eq!(spec("1/1"), ShardSpec::new(1, 1).unwrap());
        assert_eq!(spec("10000/10000").count(), MAX_SHARDS);
        // Leading zeros name the same shard.
        assert_eq!(spec("03/08"), s);
    }

    #[test]
    fn rejects_every_bad_spec_with_the_rule_it_breaks() {
        let err = |s: &str| s.parse::<ShardSpec>().unwrap_err();
        assert!(matches!(err("0/4"), ShardSpecError::IndexZero { .. }));
        assert!(matches!(
            err("5/4"),
            ShardSpecError::IndexAboveCount {
                index: 5,
                count: 4,
                ..
            }
        ));
        assert!(matches!(err("1/0"), ShardSpecError::CountZero { .. }));
        assert!(matches!(err("0/0"), ShardSpecError::CountZero { .. }));
        assert!(matches!(
            err("1/10001"),
            ShardSpecError::CountTooLarge { count: 10001, .. }
        ));
        assert!(matches!(
            err("1/99999999999999999999999"),
            ShardSpecError::Malformed { .. }
        ));
        for bad in [
            "", "3", "/4", "3/", "3/4/5", "a/4", "3/b", "three/4", " 3/4", "3/4 ", "3 /4", "3/ 4",
            "+3/4", "-1/4", "3/-4", "3.0/4", "3,4", "3:4", "٣/4",
        ] {
            assert!(
                matches!(err(bad), ShardSpecError::Malformed { .. }),
                "{bad:?} should be malformed"
            );
        }
    }

    #[test]
    fn error_messages_quote_the_input_and_state_the_rule() {
        let msg = |s: &str| s.parse::<ShardSpec>().unwrap_err().to_string();
        assert_eq!(
            msg("0/4"),
            "`0/4`: shards are numbered from 1, so K must be at least 1"
        );
        assert_eq!(
            msg("5/4"),
            "`5/4`: shard 5 does not exist in a split into 4 (K must be at most N)"
        );
        assert_eq!(
            msg("1/0"),
            "`1/0`: a split needs at least one shard (N must be at least 1)"
        );
        assert!(msg("x/4").starts_with("`x/4` is not a shard spec: expected K/N"));
        assert!(msg("1/20000").contains("at most 10000 shards"));
    }

    #[test]
    fn new_checks_like_the_text_form() {
        assert!(ShardSpec::new(0, 4).is_err());
        assert!(ShardSpec::new(5, 4).is_err());
        assert!(ShardSpec::new(1, 0).is_err());
        assert!(ShardSpec::new(1, MAX_SHARDS + 1).is_err());
        assert!(ShardSpec::all(0).is_err());
        assert_eq!(ShardSpec::all(3).unwrap().len(), 3);
    }

    /// The shards of a split partition the cells, each cell exactly once,
    /// with sizes within one of each other; checked by brute force against
    /// `owns` and `cell_count` for every small split.
    #[test]
    fn shards_partition_the_cells_evenly() {
        for n_cells in 0..40 {
            for count in 1..12 {
                let mut owner = vec![0u32; n_cells];
                let mut sizes = Vec::new();
                for shard in ShardSpec::all(count).unwrap() {
                    let cells: Vec<usize> = shard.cells(n_cells).collect();
                    assert_eq!(cells.len(), shard.cell_count(n_cells));
                    assert!(cells.windows(2).all(|w| w[0] < w[1]));
                    for &c in &cells {
                        assert!(shard.owns(c));
                        owner[c] += 1;
                    }
                    let owned = (0..n_cells).filter(|&c| shard.owns(c)).count();
                    assert_eq!(owned, cells.len());
                    sizes.push(cells.len());
                }
                assert!(owner.iter().all(|&o| o == 1), "{n_cells} cells / {count}");
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1);
            }
        }
    }

    #[test]
    fn cells_are_global_indices_dealt_round_robin() {
        assert_eq!(spec("2/3").cells(10).collect::<Vec<_>>(), vec![1, 4, 7]);
        assert_eq!(spec("3/3").cells(10).collect::<Vec<_>>(), vec![2, 5, 8]);
        assert_eq!(spec("1/1").cells(3).collect::<Vec<_>>(), vec![0, 1, 2]);
        // More shards than cells: the last ones are empty, not an error.
        assert_eq!(spec("5/8").cells(3).count(), 0);
        assert_eq!(spec("5/8").cell_count(3), 0);
    }

    /// The split never changes a number: a cell's value depends on its global
    /// index only, and gathering the shards gives back the unsharded sequence
    /// for every split.
    #[test]
    fn gather_inverts_every_split() {
        let value = |cell: usize| (cell as f64).sqrt().sin() * 1e3;
        for n_cells in 0..30 {
            let unsharded: Vec<f64> = (0..n_cells).map(value).collect();
            for count in 1..10 {
                // Shards given in reverse order, to show order does not matter.
                let parts = ShardSpec::all(count)
                    .unwrap()
                    .into_iter()
                    .rev()
                    .map(|s| (s, s.cells(n_cells).map(value).collect()));
                let merged = gather(n_cells, count, parts).unwrap();
                assert_eq!(
                    merged.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    unsharded.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                );
            }
        }
    }

    #[test]
    fn gather_names_the_shard_at_fault() {
        let part = |s: &str, n| {
            let s = spec(s);
            (s, s.cells(n).collect::<Vec<usize>>())
        };
        assert_eq!(
            gather(10, 3, [part("1/3", 10), part("3/3", 10)]).unwrap_err(),
            GatherError::Missing { shard: spec("2/3") }
        );
        assert_eq!(
            gather(10, 3, [part("1/3", 10), part("1/3", 10)]).unwrap_err(),
            GatherError::Duplicate { shard: spec("1/3") }
        );
        assert_eq!(
            gather(10, 3, [part("1/4", 10)]).unwrap_err(),
            GatherError::OtherSplit {
                shard: spec("1/4"),
                expected: 3
            }
        );
        assert!(matches!(
            gather::<usize>(0, 0, []).unwrap_err(),
            GatherError::Count(ShardSpecError::CountZero { .. })
        ));
        assert_eq!(
            gather(10, 3, [part("1/3", 9)]).unwrap_err(),
            GatherError::CellCount {
                shard: spec("1/3"),
                found: 3,
                expected: 4,
                n_cells: 10
            }
        );
    }

    #[test]
    fn dir_names_sort_in_shard_order() {
        assert_eq!(spec("3/8").dir_name(), "shard-3-of-8");
        assert_eq!(spec("3/16").dir_name(), "shard-03-of-16");
        assert_eq!(spec("16/16").dir_name(), "shard-16-of-16");
        assert_eq!(spec("7/1000").dir_name(), "shard-0007-of-1000");
        let mut names: Vec<String> = ShardSpec::all(12)
            .unwrap()
            .iter()
            .map(ShardSpec::dir_name)
            .collect();
        let in_order = names.clone();
        names.sort();
        assert_eq!(names, in_order);
        assert_eq!(
            shards_dir(Path::new("results"), "sphere-shp"),
            Path::new("results/sphere-shp/shards")
        );
    }

    #[test]
    fn manifest_round_trips_with_the_spec_as_text() {
        let m = ShardManifest {
            stage: "sphere-shp".into(),
            profile: "quick".into(),
            params_hash: "abc123".into(),
            shard: spec("2/3"),
            n_cells: 7,
            cells: vec![1, 4],
            tool_version: "0.1.0+src.1".into(),
            wall_time_s: 1.5,
        };
        let json = serde_json::to_string(&m).unwrap();
        assert!(json.contains(r#""shard":"2/3""#), "{json}");
        assert_eq!(serde_json::from_str::<ShardManifest>(&json).unwrap(), m);
        assert_eq!(m.expected_cells(), vec![1, 4]);
        let bad = json.replace(r#""2/3""#, r#""4/3""#);
        let e = serde_json::from_str::<ShardManifest>(&bad).unwrap_err();
        assert!(e.to_string().contains("shard 4 does not exist"), "{e}");
    }
}
