//! Are the N shards of a stage complete and current? The verdict, from the
//! manifests found on disk and what the current run expects. Pure: reading the
//! manifests is [`crate::shard_dir`]'s job.
//!
//! A set is complete when every shard K of N is present exactly once and each
//! agrees with the expectation: same stage, same params hash, same N, same
//! cell count, the cells round-robin assigns it, a folder named after its
//! spec, and (when given) the same tool version, since shards computed by
//! different code could add up to a result no single run gives. Anything else
//! in the shards folder blocks the merge, so a merge never mixes runs.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use crate::shard::{ShardManifest, ShardSpec, ShardSpecError};

/// What the current run of a stage expects of its shards.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Expected {
    pub stage: String,
    pub params_hash: String,
    /// N, the number of shards in the split.
    pub count: u32,
    pub n_cells: usize,
    /// `None` accepts shards built from any source.
    pub tool_version: Option<String>,
}

/// One entry of a shards folder: where it is and what its manifest says (or
/// why it could not be read).
#[derive(Debug, Clone, PartialEq)]
pub struct FoundShard {
    pub location: PathBuf,
    /// The folder's own name, checked against the manifest's spec.
    pub dir_name: String,
    pub manifest: Result<ShardManifest, String>,
}

/// How a shard differs from what the current run expects.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StaleReason {
    Stage { found: String },
    ParamsHash { found: String },
    ShardCount { found: u32 },
    CellCount { found: usize },
    Cells,
    ToolVersion { found: String },
    Misnamed { expected_name: String },
}

/// One thing wrong with a shard set.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ShardProblem {
    /// No shard K of N at all.
    Missing { shard: ShardSpec },
    /// A shard that belongs to another run (or another split) of the stage.
    Stale {
        shard: ShardSpec,
        location: PathBuf,
        reasons: Vec<StaleReason>,
    },
    /// Shard K of N present, current, more than once.
    Duplicate {
        shard: ShardSpec,
        locations: Vec<PathBuf>,
    },
    /// A shard folder whose manifest is missing or unparsable.
    Unreadable { location: PathBuf, error: String },
    /// The expected N itself is impossible.
    InvalidSplit { error: ShardSpecError },
}

/// A complete, current set: shard K's folder at position K - 1.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CompleteSet {
    pub shards: Vec<(ShardSpec, PathBuf)>,
}

/// Why a set cannot be merged: every problem, and the shards to run again.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct IncompleteSet {
    pub stage: String,
    pub params_hash: String,
    pub count: u32,
    pub problems: Vec<ShardProblem>,
    /// Shards with no current copy (missing, stale under the same N, or
    /// unreadable), ascending: what a resubmission must run.
    pub rerun: Vec<ShardSpec>,
}

/// The verdict on the shards `found` for the run `expected`.
pub fn verdict(expected: &Expected, found: &[FoundShard]) -> Result<CompleteSet, IncompleteSet> {
    let shards = ShardSpec::all(expected.count).map_err(|error| IncompleteSet {
        stage: expected.stage.clone(),
        params_hash: expected.params_hash.clone(),
        count: expected.count,
        problems: vec![ShardProblem::InvalidSplit { error }],
        rerun: Vec::new(),
    })?;
    let mut current: BTreeMap<ShardSpec, Vec<PathBuf>> = BTreeMap::new();
    let mut problems = Vec::new();
    for entry in found {
        match &entry.manifest {
            Err(error) => problems.push(ShardProblem::Unreadable {
                location: entry.location.clone(),
                error: error.clone(),
            }),
            Ok(manifest) => {
                let reasons = stale_reasons(expected, &entry.dir_name, manifest);
                if reasons.is_empty() {
                    current
                        .entry(manifest.shard)
                        .or_default()
                        .push(entry.location.clone());
                } else {
                    problems.push(ShardProblem::Stale {
                        shard: manifest.shard,
                        location: entry.location.clone(),
                        reasons,
                    });
                }
            }
        }
    }
    let mut rerun = Vec::new();
    for shard in &shards {
        match current.get(shard).map(Vec::as_slice) {
            None | Some([]) => {
                rerun.push(*shard);
                if !found_under_same_split(&problems, *shard) {
                    problems.push(ShardProblem::Missing { shard: *shard });
                }
            }
            Some([_]) => {}
            Some(locations) => problems.push(ShardProblem::Duplicate {
                shard: *shard,
                locations: locations.to_vec(),
            }),
        }
    }
    if problems.is_empty() {
        let shards = current
            .into_iter()
            .map(|(shard, mut locations)| (shard, locations.remove(0)))
            .collect();
        return Ok(CompleteSet { shards });
    }
    problems.sort_by_key(problem_order);
    Err(IncompleteSet {
        stage: expected.stage.clone(),
        params_hash: expected.params_hash.clone(),
        count: expected.count,
        problems,
        rerun,
    })
}

fn stale_reasons(expected: &Expected, dir_name: &str, m: &ShardManifest) -> Vec<StaleReason> {
    let mut reasons = Vec::new();
    if m.stage != expected.stage {
        reasons.push(StaleReason::Stage {
            found: m.stage.clone(),
        });
    }
    if m.params_hash != expected.params_hash {
        reasons.push(StaleReason::ParamsHash {
            found: m.params_hash.clone(),
        });
    }
    if m.shard.count() != expected.count {
        reasons.push(StaleReason::ShardCount {
            found: m.shard.count(),
        });
    }
    if m.n_cells != expected.n_cells {
        reasons.push(StaleReason::CellCount { found: m.n_cells });
    } else if m.cells != m.expected_cells() {
        reasons.push(StaleReason::Cells);
    }
    if let Some(version) = &expected.tool_version
        && &m.tool_version != version
    {
        reasons.push(StaleReason::ToolVersion {
            found: m.tool_version.clone(),
        });
    }
    if dir_name != m.shard.dir_name() {
        reasons.push(StaleReason::Misnamed {
            expected_name: m.shard.dir_name(),
        });
    }
    reasons
}

/// Whether a stale or unreadable entry already accounts for shard K of this
/// split (so it need not also be reported missing).
fn found_under_same_split(problems: &[ShardProblem], shard: ShardSpec) -> bool {
    problems.iter().any(|p| match p {
        ShardProblem::Stale { shard: s, .. } => *s == shard,
        ShardProblem::Unreadable { location, .. } => names_shard(location, shard),
        _ => false,
    })
}

/// Whether `location` is the folder of `shard` by name.
fn names_shard(location: &Path, shard: ShardSpec) -> bool {
    location
        .file_name()
        .is_some_and(|n| n.to_string_lossy() == shard.dir_name())
}

/// Problems listed by shard, then by where they are.
fn problem_order(p: &ShardProblem) -> (u32, u32, PathBuf) {
    match p {
        ShardProblem::Missing { shard } => (shard.count(), shard.index(), PathBuf::new()),
        ShardProblem::Stale {
            shard, location, ..
        } => (shard.count(), shard.index(), location.clone()),
        ShardProblem::Duplicate { shard, locations } => {
            (shard.count(), shard.index(), locations[0].clone())
        }
        ShardProblem::Unreadable { location, .. } => (u32::MAX, 0, location.clone()),
        ShardProblem::InvalidSplit { .. } => (0, 0, PathBuf::new()),
    }
}

impl IncompleteSet {
    /// Whether running the `rerun` shards again would complete the set; if
    /// not, some shard folder must be removed by hand (a duplicate, or a
    /// shard of another split or stage that a rerun does not overwrite).
    pub fn rerun_suffices(&self) -> bool {
        self.problems
            .iter()
            .all(|p| !matches!(p, ShardProblem::InvalidSplit { .. }) && !self.needs_removal(p))
    }

    /// Whether `problem` is a folder that only removing it clears.
    fn needs_removal(&self, problem: &ShardProblem) -> bool {
        match problem {
            ShardProblem::Missing { .. } | ShardProblem::InvalidSplit { .. } => false,
            ShardProblem::Stale { shard, reasons, .. } => {
                shard.count() != self.count
                    || reasons.iter().any(|r| {
                        matches!(r, StaleReason::Misnamed { .. } | StaleReason::Stage { .. })
                    })
            }
            ShardProblem::Duplicate { .. } => true,
            ShardProblem::Unreadable { location, .. } => {
                !self.rerun.iter().any(|s| names_shard(location, *s))
            }
        }
    }
}

impl fmt::Display for StaleReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StaleReason::Stage { found } => write!(f, "its manifest names stage `{found}`"),
            StaleReason::ParamsHash { found } => write!(f, "computed with params hash {found}"),
            StaleReason::ShardCount { found } => write!(f, "from a split into {found} shards"),
            StaleReason::CellCount { found } => write!(f, "the stage had {found} cells then"),
            StaleReason::Cells => write!(f, "it holds other cells than its shard owns"),
            StaleReason::ToolVersion { found } => write!(f, "built from other source ({found})"),
            StaleReason::Misnamed { expected_name } => {
                write!(f, "its folder should be named {expected_name}")
            }
        }
    }
}

impl fmt::Display for ShardProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShardProblem::Missing { shard } => write!(f, "shard {shard}: missing"),
            ShardProblem::Stale {
                shard,
                location,
                reasons,
            } => {
                write!(f, "shard {shard} at {}: stale: ", location.display())?;
                let reasons: Vec<String> = reasons.iter().map(ToString::to_string).collect();
                write!(f, "{}", reasons.join("; "))
            }
            ShardProblem::Duplicate { shard, locations } => {
                let places: Vec<String> =
                    locations.iter().map(|l| l.display().to_string()).collect();
                write!(
                    f,
                    "shard {shard}: duplicate, current at {}; keep one",
                    places.join(" and ")
                )
            }
            ShardProblem::Unreadable { location, error } => {
                write!(f, "{}: unreadable: {error}", location.display())
            }
            ShardProblem::InvalidSplit { error } => write!(f, "{error}"),
        }
    }
}

impl fmt::Display for IncompleteSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "the {} shards of stage `{}` (params hash {}) are not complete and current:",
            self.count, self.stage, self.params_hash
        )?;
        for problem in &self.problems {
            writeln!(f, "  {problem}")?;
        }
        if !self.rerun.is_empty() {
            let rerun: Vec<String> = self.rerun.iter().map(ToString::to_string).collect();
            write!(f, "shards to run again: {}", rerun.join(", "))?;
        }
        if self.problems.iter().any(|p| self.needs_removal(p)) {
            write!(
                f,
                "{}remove the duplicate, misnamed or other-split folders named above by hand; a rerun does not replace them",
                if self.rerun.is_empty() { "" } else { "\n" }
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STAGE: &str = "sphere-shp";
    const HASH: &str = "h1";
    const CELLS: usize = 10;

    fn expected(count: u32) -> Expected {
        Expected {
            stage: STAGE.into(),
            params_hash: HASH.into(),
            count,
            n_cells: CELLS,
            tool_version: Some("v1".into()),
        }
    }

    fn manifest(spec: &str) -> ShardManifest {
        let shard: ShardSpec = spec.parse().unwrap();
        ShardManifest {
            stage: STAGE.into(),
            profile: "quick".into(),
            params_hash: HASH.into(),
            shard,
            n_cells: CELLS,
            cells: shard.cells(CELLS).collect(),
            tool_version: "v1".into(),
            wall_time_s: 0.25,
        }
    }

    fn found(m: ShardManifest) -> FoundShard {
        let name = m.shard.dir_name();
        FoundShard {
            location: PathBuf::from("shards").join(&name),
            dir_name: name,
            manifest: Ok(m),
        }
    }

    fn all(count: u32) -> Vec<FoundShard> {
        ShardSpec::all(count)
            .unwrap()
            .into_iter()
            .map(|s| found(manifest(&s.to_string())))
            .collect()
    }

    fn spec(s: &str) -> ShardSpec {
        s.parse().unwrap()
    }

    /// The one problem of a set whose shard `shard` alone is stale.
    fn stale(shard: &str, reason: StaleReason) -> Vec<ShardProblem> {
        let shard = spec(shard);
        vec![ShardProblem::Stale {
            shard,
            location: PathBuf::from("shards").join(shard.dir_name()),
            reasons: vec![reason],
        }]
    }

    fn problems(e: &Expected, f: &[FoundShard]) -> IncompleteSet {
        verdict(e, f).unwrap_err()
    }

    #[test]
    fn a_full_current_set_is_complete_in_shard_order() {
        let mut shards = all(4);
        shards.reverse();
        let set = verdict(&expected(4), &shards).unwrap();
        let order: Vec<u32> = set.shards.iter().map(|(s, _)| s.index()).collect();
        assert_eq!(order, vec![1, 2, 3, 4]);
        assert_eq!(set.shards[2].1, PathBuf::from("shards/shard-3-of-4"));
    }

    #[test]
    fn tool_version_is_checked_only_when_expected() {
        let mut shards = all(2);
        shards[1].manifest.as_mut().unwrap().tool_version = "v2".into();
        let e = problems(&expected(2), &shards);
        assert_eq!(
            e.problems,
            stale("2/2", StaleReason::ToolVersion { found: "v2".into() })
        );
        let any_version = Expected {
            tool_version: None,
            ..expected(2)
        };
        assert!(verdict(&any_version, &shards).is_ok());
    }

    #[test]
    fn missing_shards_are_named_and_rerun() {
        let mut shards = all(4);
        shards.remove(2);
        shards.remove(0);
        let e = problems(&expected(4), &shards);
        assert_eq!(
            e.problems,
            vec![
                ShardProblem::Missing { shard: spec("1/4") },
                ShardProblem::Missing { shard: spec("3/4") }
            ]
        );
        assert_eq!(e.rerun, vec![spec("1/4"), spec("3/4")]);
        assert!(e.rerun_suffices());
        let text = e.to_string();
        assert!(text.contains("shard 1/4: missing"), "{text}");
        assert!(text.contains("shards to run again: 1/4, 3/4"), "{text}");
        assert!(!text.contains("by hand"), "{text}");
    }

    #[test]
    fn an_empty_folder_misses_every_shard() {
        let e = problems(&expected(3), &[]);
        assert_eq!(e.rerun, ShardSpec::all(3).unwrap());
        assert_eq!(e.problems.len(), 3);
    }

    #[test]
    fn other_params_make_a_shard_stale_and_due_for_rerun() {
        let mut shards = all(3);
        shards[1].manifest.as_mut().unwrap().params_hash = "h0".into();
        let e = problems(&expected(3), &shards);
        assert_eq!(
            e.problems,
            stale("2/3", StaleReason::ParamsHash { found: "h0".into() })
        );
        assert_eq!(e.rerun, vec![spec("2/3")]);
        assert!(e.rerun_suffices());
        assert!(
            e.to_string()
                .contains("shard 2/3 at shards/shard-2-of-3: stale: computed with params hash h0")
        );
    }

    #[test]
    fn shards_of_another_split_block_the_merge_until_removed() {
        let mut shards = all(2);
        shards.push(found(manifest("3/8")));
        let e = problems(&expected(2), &shards);
        assert_eq!(e.rerun, vec![]);
        assert!(!e.rerun_suffices());
        let text = e.to_string();
        assert!(
            text.contains("shard 3/8 at shards/shard-3-of-8: stale: from a split into 8 shards"),
            "{text}"
        );
        assert!(text.contains("by hand"), "{text}");
    }

    #[test]
    fn a_complete_old_split_is_no_substitute_for_the_expected_one() {
        let e = problems(&expected(4), &all(2));
        assert_eq!(e.rerun, ShardSpec::all(4).unwrap());
        // Two stale shards of the old split, four missing of the new.
        assert_eq!(e.problems.len(), 6);
    }

    #[test]
    fn a_copy_under_another_name_is_a_duplicate_or_misnamed() {
        // Current shard 2/3 twice, once in a wrongly named folder.
        let mut shards = all(3);
        let mut copy = found(manifest("2/3"));
        copy.location = "shards/shard-2-of-3.bak".into();
        copy.dir_name = "shard-2-of-3.bak".into();
        shards.push(copy);
        let e = problems(&expected(3), &shards);
        assert_eq!(
            e.problems,
            vec![ShardProblem::Stale {
                shard: spec("2/3"),
                location: "shards/shard-2-of-3.bak".into(),
                reasons: vec![StaleReason::Misnamed {
                    expected_name: "shard-2-of-3".into()
                }],
            }]
        );
        assert!(!e.rerun_suffices());

        // The same folder name under two shard folders (as after copying
        // results from two machines into one list).
        let mut shards = all(3);
        let mut twin = found(manifest("2/3"));
        twin.location = "other/shards/shard-2-of-3".into();
        shards.push(twin);
        let e = problems(&expected(3), &shards);
        assert_eq!(
            e.problems,
            vec![ShardProblem::Duplicate {
                shard: spec("2/3"),
                locations: vec![
                    "shards/shard-2-of-3".into(),
                    "other/shards/shard-2-of-3".into()
                ],
            }]
        );
        assert_eq!(e.rerun, vec![]);
        assert!(!e.rerun_suffices());
        assert!(e.to_string().contains("shard 2/3: duplicate"));
    }

    #[test]
    fn cells_other_than_round_robin_assigns_are_stale() {
        let mut shards = all(2);
        shards[0].manifest.as_mut().unwrap().cells = vec![0, 1, 2, 3, 4];
        shards[1].manifest.as_mut().unwrap().n_cells = 12;
        let e = problems(&expected(2), &shards);
        let reasons: Vec<&Vec<StaleReason>> = e
            .problems
            .iter()
            .map(|p| match p {
                ShardProblem::Stale { reasons, .. } => reasons,
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(reasons[0], &vec![StaleReason::Cells]);
        assert_eq!(reasons[1], &vec![StaleReason::CellCount { found: 12 }]);
        assert_eq!(e.rerun, vec![spec("1/2"), spec("2/2")]);
    }

    #[test]
    fn a_shard_of_another_stage_is_named() {
        let mut shards = all(2);
        shards[0].manifest.as_mut().unwrap().stage = "two-drones".into();
        let e = problems(&expected(2), &shards);
        assert!(
            e.to_string()
                .contains("stale: its manifest names stage `two-drones`"),
            "{e}"
        );
        assert!(!e.rerun_suffices());
    }

    #[test]
    fn unreadable_shards_are_reported_and_rerun_when_they_are_ours() {
        let mut shards = all(3);
        shards[0].manifest = Err("shard.json: expected value at line 1 column 1".into());
        shards.push(FoundShard {
            location: "shards/shard-junk".into(),
            dir_name: "shard-junk".into(),
            manifest: Err("no shard.json".into()),
        });
        let e = problems(&expected(3), &shards);
        assert_eq!(e.rerun, vec![spec("1/3")]);
        assert_eq!(e.problems.len(), 2, "{e}");
        assert!(!e.to_string().contains("1/3: missing"), "{e}");
        assert!(
            e.to_string()
                .contains("shards/shard-junk: unreadable: no shard.json")
        );
        assert!(!e.rerun_suffices());
        shards.pop();
        assert!(problems(&expected(3), &shards).rerun_suffices());
    }

    #[test]
    fn an_impossible_split_is_an_error_not_a_panic() {
        let e = problems(&expected(0), &[]);
        assert!(e.to_string().contains("at least one shard"), "{e}");
    }

    #[test]
    fn the_message_lists_every_problem_in_shard_order() {
        let mut shards = all(4);
        shards.remove(3);
        shards[0].manifest.as_mut().unwrap().params_hash = "h0".into();
        let text = problems(&expected(4), &shards).to_string();
        assert_eq!(
            text,
            "the 4 shards of stage `sphere-shp` (params hash h1) are not complete and current:\n  \
             shard 1/4 at shards/shard-1-of-4: stale: computed with params hash h0\n  \
             shard 4/4: missing\n\
             shards to run again: 1/4, 4/4"
        );
    }
}
