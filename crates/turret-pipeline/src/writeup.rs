//! The write-ups `paper/<stage>.md` as the report, the site and `turret
//! check` read them. Their data placeholders speak the language of causes
//! ([`crate::cause`]: `{{cell TABLE COLUMN FILTER...}}`, `{{param NAME}}`,
//! `{{value CLAIM}}`, `{{max TABLE COLUMN}}`, ...) and are filled from the run
//! in the write-up's stage, so the prose quotes this run's numbers rather
//! than copies typed from an earlier one. Claim references `{{stage/id}}`
//! are left for the renderers, which show the claim's value and verdict.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::cause::{self, Context, Sources};
use crate::paths::Paths;

/// A stage's write-up with its data placeholders filled.
#[derive(Debug, Clone)]
pub struct Writeup {
    pub path: PathBuf,
    pub text: String,
    /// Each data placeholder that does not resolve in this run, and why.
    pub problems: Vec<String>,
}

/// `paper/<stage>.md` filled from `src`; `None` when the stage has no write-up.
pub fn read(paths: &Paths, stage: &str, src: &dyn Sources) -> Option<Writeup> {
    let path = paths.paper().join(format!("{stage}.md"));
    let raw = std::fs::read_to_string(&path).ok()?;
    let (text, problems) = fill(&raw, stage, src);
    Some(Writeup {
        path,
        text,
        problems,
    })
}

/// Every stage's write-up of `stages`, each read and filled once per run, for
/// the report and the site alike; a stage without one has no entry.
pub fn read_all<'a>(
    paths: &Paths,
    stages: impl IntoIterator<Item = &'a str>,
    src: &dyn Sources,
) -> BTreeMap<&'a str, Writeup> {
    stages
        .into_iter()
        .filter_map(|stage| read(paths, stage, src).map(|w| (stage, w)))
        .collect()
}

/// `text` with every data placeholder filled in `stage`'s context. One that
/// does not resolve shows its reason in place (the report of a partial run
/// still renders) and is listed in the problems, which `turret check` fails on.
pub fn fill(text: &str, stage: &str, src: &dyn Sources) -> (String, Vec<String>) {
    let ctx = Context { stage, claim: None };
    let mut problems = Vec::new();
    let filled =
        crate::report::scan_placeholders(text, |inner| match cause::fill_one(inner, ctx, src) {
            None => format!("{{{{{inner}}}}}"),
            Some(Ok(s)) => s,
            Some(Err(e)) => {
                let shown = format!("*(does not resolve in this run: {e})*");
                problems.push(e);
                shown
            }
        });
    (filled, problems)
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    struct OneTable;

    impl Sources for OneTable {
        fn table(&self, name: &str) -> Result<DataFrame, String> {
            match name {
                "s/ranges" => {
                    Ok(df!("azimuth" => ["east", "north"], "km" => [15.04, 15.93]).unwrap())
                }
                _ => Err(format!("no table `{name}` in this run")),
            }
        }
        fn params(&self, stage: &str) -> Result<serde_json::Value, String> {
            match stage {
                "s" => Ok(serde_json::json!({"k": 1.3333})),
                _ => Err(format!("stage `{stage}` has no manifest in this run")),
            }
        }
    }

    #[test]
    fn data_placeholders_fill_and_claim_references_stay() {
        let (text, problems) = fill(
            "east {{cell ranges km azimuth=east .1}} km, at most {{max ranges km .1}} km, \
             k = {{param k}}; {{s/a-claim}} stays",
            "s",
            &OneTable,
        );
        assert!(problems.is_empty(), "{problems:?}");
        assert_eq!(
            text,
            "east 15.0 km, at most 15.9 km, k = 1.3333; {{s/a-claim}} stays"
        );
    }

    #[test]
    fn an_unresolved_placeholder_is_a_problem_and_says_why_in_place() {
        let (text, problems) = fill("{{cell gone km}} and {{value}}", "s", &OneTable);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].contains("no table `s/gone`"), "{problems:?}");
        assert!(problems[1].contains("no claim of its own"), "{problems:?}");
        assert!(
            text.starts_with("*(does not resolve in this run: "),
            "{text}"
        );
    }
}
