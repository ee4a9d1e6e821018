//! The ledger as a table: building `claims.parquet`, reading it back, filling
//! its causes from the run, and the verdict and the display of `turret check`.

use std::path::Path;

use anyhow::{Context, anyhow};
use polars::prelude::*;

use std::collections::BTreeSet;

use crate::cause::{self, Sources};
use crate::claims::{ClaimResult, ClaimSpec, Class, Kind, PublishedSource, ReadingResult, Status};
use crate::config::StageConfig;
use crate::error::InputError;
use crate::paths::Paths;
use crate::prepared::DynStage;
use crate::verdict::{Group, Summary};

/// Column order of `claims.parquet` / `claims.csv` (DESIGN.md, with the
/// claim's kind and a non-passing row's class, cause and evidence).
/// `published` and `reproduced` are the display strings; `published_value`
/// and `reproduced_value` the same numbers at full precision (null for a
/// sentence). `cause` is filled from the run; `cause_template` is the cause
/// as declared, which `check` fills again.
pub const COLUMNS: [&str; 18] = [
    "claim_id",
    "stage",
    "statement",
    "published",
    "reproduced",
    "published_value",
    "reproduced_value",
    "unit",
    "tolerance",
    "status",
    "reading",
    "paper_ref",
    "kind",
    "published_source",
    "class",
    "cause",
    "evidence",
    "cause_template",
];

/// Evidence items joined in one ledger cell.
const EVIDENCE_SEPARATOR: &str = "; ";

pub fn ledger_frame(claims: &[ClaimResult]) -> anyhow::Result<DataFrame> {
    let s = |f: fn(&ClaimResult) -> String| claims.iter().map(f).collect::<Vec<_>>();
    let x = |f: fn(&ClaimResult) -> Option<f64>| claims.iter().map(f).collect::<Vec<_>>();
    let o = |f: fn(&ClaimResult) -> Option<String>| claims.iter().map(f).collect::<Vec<_>>();
    let df = df!(
        "claim_id" => s(|c| c.claim_id.clone()),
        "stage" => s(|c| c.stage.clone()),
        "statement" => s(|c| c.statement.clone()),
        "published" => s(|c| c.published.clone()),
        "reproduced" => s(|c| c.reproduced.clone()),
        "published_value" => x(|c| c.published_value),
        "reproduced_value" => x(|c| c.reproduced_value),
        "unit" => s(|c| c.unit.clone()),
        "tolerance" => x(|c| c.tolerance),
        "status" => s(|c| c.status.as_str().to_string()),
        "reading" => s(|c| c.reading.clone()),
        "paper_ref" => s(|c| c.paper_ref.clone()),
        "kind" => s(|c| c.kind.as_str().to_string()),
        "published_source" => s(|c| c.published_source.as_str().to_string()),
        "class" => o(|c| c.class.map(|k| k.as_str().to_string())),
        "cause" => o(|c| (!c.cause.is_empty()).then(|| c.cause.clone())),
        "evidence" => o(|c| (!c.evidence.is_empty()).then(|| evidence_cell(c))),
        "cause_template" => o(|c| (!c.cause_template.is_empty()).then(|| c.cause_template.clone())),
    )?;
    Ok(df)
}

/// A row's evidence, each item qualified by its stage, in one cell.
fn evidence_cell(c: &ClaimResult) -> String {
    c.evidence
        .iter()
        .map(|e| cause::parse_evidence(e).map_or(e.clone(), |p| p.qualified(&c.stage)))
        .collect::<Vec<_>>()
        .join(EVIDENCE_SEPARATOR)
}

/// `results/readings.parquet`: one row per reading of every claim whose
/// verdict rests on an interpretation (the chosen reading flagged).
pub fn readings_frame(claims: &[ClaimResult]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&ClaimResult, &ReadingResult)> = claims
        .iter()
        .flat_map(|c| c.readings.iter().map(move |r| (c, r)))
        .collect();
    let df = df!(
        "claim_id" => rows.iter().map(|(c, _)| c.claim_id.clone()).collect::<Vec<_>>(),
        "reading" => rows.iter().map(|(_, r)| r.reading.clone()).collect::<Vec<_>>(),
        "chosen" => rows.iter().map(|(_, r)| r.chosen).collect::<Vec<_>>(),
        "reproduced" => rows.iter().map(|(_, r)| r.reproduced.clone()).collect::<Vec<_>>(),
        "reproduced_value" => rows.iter().map(|(_, r)| r.reproduced_value).collect::<Vec<_>>(),
        "status" => rows.iter().map(|(_, r)| r.status.as_str().to_string()).collect::<Vec<_>>(),
    )?;
    Ok(df)
}

/// Fills every row's cause from the run. A cause that does not resolve is
/// kept as declared, prefixed with what failed (check reports it too).
pub fn fill_causes(claims: &mut [ClaimResult], src: &dyn Sources) {
    for c in claims.iter_mut() {
        c.cause = match cause::fill(&c.cause_template, c, src) {
            Ok(text) => text,
            Err(errs) => format!(
                "[does not resolve: {}] {}",
                errs.join("; "),
                c.cause_template
            ),
        };
    }
}

/// The sources of the results dir `out`: its stage tables and manifests,
/// and its ledger and readings tables.
pub fn run_sources(out: &Path) -> anyhow::Result<cause::RunSources> {
    let readings = out.join("readings.parquet");
    let readings = if readings.exists() {
        crate::tables::read_parquet(&readings)?
    } else {
        readings_frame(&[])?
    };
    Ok(cause::RunSources::new(
        out.to_path_buf(),
        crate::tables::read_parquet(&out.join("claims.parquet"))?,
        readings,
    ))
}

/// Reads `claims.parquet` back into ledger rows (without their readings,
/// which live in `readings.parquet` and the manifests).
pub fn read_ledger(out: &Path) -> anyhow::Result<Vec<ClaimResult>> {
    let df = crate::tables::read_parquet(&out.join("claims.parquet"))?;
    let text = |name: &str| -> anyhow::Result<Vec<Option<String>>> {
        let ca = df.column(name)?.str()?;
        Ok((0..ca.len())
            .map(|i| ca.get(i).map(str::to_string))
            .collect())
    };
    let number = |name: &str| -> anyhow::Result<Vec<Option<f64>>> {
        let ca = df.column(name)?.f64()?;
        Ok((0..ca.len()).map(|i| ca.get(i)).collect())
    };
    let get = |col: &[Option<String>], row: usize| col[row].clone().unwrap_or_default();
    let [
        id,
        stage,
        statement,
        published,
        reproduced,
        unit,
        status,
        reading,
        paper_ref,
        kind,
        source,
        class,
        cause_col,
        evidence,
        template,
    ] = [
        "claim_id",
        "stage",
        "statement",
        "published",
        "reproduced",
        "unit",
        "status",
        "reading",
        "paper_ref",
        "kind",
        "published_source",
        "class",
        "cause",
        "evidence",
        "cause_template",
    ]
    .map(text);
    let (id, stage, statement, published, reproduced) =
        (id?, stage?, statement?, published?, reproduced?);
    let (unit, status, reading, paper_ref) = (unit?, status?, reading?, paper_ref?);
    let (kind, source, class, cause_col, evidence, template) =
        (kind?, source?, class?, cause_col?, evidence?, template?);
    let (pv, rv, tol) = (
        number("published_value")?,
        number("reproduced_value")?,
        number("tolerance")?,
    );
    let parse = |what: &str, i: usize, v: String| anyhow!("row {i}: unknown {what} `{v}`");
    (0..df.height())
        .map(|i| {
            let st = get(&status, i);
            let k = get(&kind, i);
            let ps = get(&source, i);
            let class = match &class[i] {
                None => None,
                Some(c) => Some(Class::parse(c).ok_or_else(|| parse("class", i, c.clone()))?),
            };
            Ok(ClaimResult {
                claim_id: get(&id, i),
                stage: get(&stage, i),
                statement: get(&statement, i),
                published: get(&published, i),
                reproduced: get(&reproduced, i),
                published_value: pv[i],
                reproduced_value: rv[i],
                unit: get(&unit, i),
                tolerance: tol[i],
                status: Status::parse(&st).ok_or_else(|| parse("status", i, st.clone()))?,
                reading: get(&reading, i),
                readings: Vec::new(),
                paper_ref: get(&paper_ref, i),
                kind: Kind::parse(&k).ok_or_else(|| parse("kind", i, k.clone()))?,
                published_source: PublishedSource::parse(&ps)
                    .ok_or_else(|| parse("published source", i, ps.clone()))?,
                class,
                cause_template: get(&template, i),
                cause: get(&cause_col, i),
                evidence: evidence[i]
                    .as_deref()
                    .map(|e| e.split(EVIDENCE_SEPARATOR).map(str::to_string).collect())
                    .unwrap_or_default(),
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()
        .context("reading the claim ledger")
}

/// The default width of `turret check`'s output.
pub const WIDTH: usize = 100;

/// `turret check`'s listing: the one-line summary, then the rows by group
/// (unexplained first), each on one line of at most `width` columns with its
/// reproduced value, then its published value, a non-passing row followed by
/// its class, cause and evidence, wrapped.
pub fn format_grouped(claims: &[ClaimResult], width: usize) -> String {
    let mut out = wrap(&Summary::of(claims).line(), width, "");
    for g in Group::ALL {
        let rows: Vec<&ClaimResult> = claims.iter().filter(|c| Group::of(c) == *g).collect();
        if rows.is_empty() {
            continue;
        }
        out.push(format!("\n{} ({})", g.as_str(), rows.len()));
        let id_width = rows
            .iter()
            .map(|c| c.claim_id.chars().count())
            .max()
            .unwrap_or(0)
            .min(width / 2);
        for c in rows {
            out.push(row_line(c, id_width, width));
            let published = format!("      published: {}", published_cell(c));
            out.push(truncate(&published, width));
            if !c.status.is_success() {
                let class = c.class.map_or("no class", Class::as_str);
                let head = if class == c.status.as_str() {
                    format!("{class}: ")
                } else {
                    format!("{}, {class}: ", c.status.as_str())
                };
                out.extend(wrap(&format!("{head}{}", c.cause), width, "      "));
                if !c.evidence.is_empty() {
                    let ev = format!("evidence: {}", evidence_cell(c));
                    out.extend(wrap(&ev, width, "      "));
                }
            }
        }
    }
    out.join("\n")
}

/// `  <id>  <kind>  <reproduced>`, cut to `width`.
fn row_line(c: &ClaimResult, id_width: usize, width: usize) -> String {
    let kind = match c.kind {
        Kind::PaperValue => "value",
        Kind::PaperFinding => "finding",
        Kind::Consistency => "consistency",
    };
    let left = format!("  {:<id_width$}  {kind:<11}  ", c.claim_id);
    let room = width.saturating_sub(left.chars().count());
    let shown = if room >= 12 {
        truncate(&c.reproduced, room)
    } else {
        String::new()
    };
    format!("{left}{shown}").trim_end().to_string()
}

/// Greedy word wrap to `width`, every line but the first indented by
/// `indent` (the first too when it is not empty).
fn wrap(text: &str, width: usize, indent: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = indent.to_string();
    for word in text.split_whitespace() {
        let fresh = cur.trim().is_empty();
        if !fresh && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::replace(&mut cur, indent.to_string()));
        }
        if !cur.trim().is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.trim().is_empty() {
        lines.push(cur);
    }
    lines
}

/// The whole ledger as one plain-text table (`turret check --wide`).
pub fn format_table(claims: &[ClaimResult]) -> String {
    let header = [
        "claim",
        "kind",
        "published",
        "reproduced",
        "status",
        "class",
        "cause",
        "evidence",
        "paper",
    ]
    .map(String::from);
    let rows: Vec<[String; 9]> = claims
        .iter()
        .map(|c| {
            [
                c.claim_id.clone(),
                c.kind.as_str().to_string(),
                published_cell(c),
                c.reproduced.clone(),
                c.status.as_str().to_string(),
                c.class.map(|k| k.as_str().to_string()).unwrap_or_default(),
                c.cause.clone(),
                evidence_cell(c),
                c.paper_ref.clone(),
            ]
        })
        .collect();
    let mut widths = header.clone().map(|h| h.chars().count());
    for r in &rows {
        for (w, cell) in widths.iter_mut().zip(r) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |r: &[String; 9]| {
        r.iter()
            .zip(widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut out = vec![
        Summary::of(claims).line(),
        String::new(),
        line(&header),
        widths.map(|w| "-".repeat(w)).join("  "),
    ];
    out.extend(rows.iter().map(line));
    out.join("\n")
}

/// The published value with its tolerance and unit, marked when it is the
/// project's own derivation rather than the paper's.
fn published_cell(c: &ClaimResult) -> String {
    let tol = c.tolerance.map(|t| format!(" ±{t}")).unwrap_or_default();
    let source = match c.published_source {
        PublishedSource::Derived => " (derived)",
        PublishedSource::Paper => "",
    };
    format!("{}{} {}{source}", c.published, tol, c.unit)
        .trim()
        .to_string()
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(n - 1).collect::<String>())
    }
}

/// What `turret check` requires beyond the default.
#[derive(Debug, Clone, Copy, Default)]
pub struct Strictness {
    /// Fail on any `not-run` row (CI, which installs every tool).
    pub require_all: bool,
}

/// The problems that make `turret check` exit 1: a row's status and class
/// (see [`ClaimResult::check_problem`]), a cause that does not fill from this
/// run or evidence it does not hold, a result typed by hand into a declared
/// cause, a ledger that does not match the declarations (see
/// [`coverage_problems`]), a write-up's data placeholder that does not fill
/// from this run, and under `require_all` a row that did not run.
pub fn problems(
    claims: &[ClaimResult],
    declared: &Declared,
    src: &dyn Sources,
    strict: Strictness,
) -> Vec<String> {
    let mut out: Vec<String> = claims
        .iter()
        .filter_map(ClaimResult::check_problem)
        .collect();
    for c in claims {
        if let Err(errs) = cause::fill(&c.cause_template, c, src) {
            out.extend(
                errs.into_iter()
                    .map(|e| format!("{}: its cause does not resolve: {e}", c.claim_id)),
            );
        }
        for e in &c.evidence {
            let checked = cause::parse_evidence(e).and_then(|ev| ev.check(&c.stage, src));
            if let Err(why) = checked {
                out.push(format!("{}: evidence `{e}`: {why}", c.claim_id));
            }
        }
        if strict.require_all && c.status == Status::NotRun {
            out.push(format!(
                "{} was not run ({}); --require-all needs every row judged",
                c.claim_id, c.cause
            ));
        }
    }
    out.extend(declared.hand_typed_problems());
    out.extend(coverage_problems(claims, declared));
    out.extend(writeup_problems(claims, declared, src));
    out
}

/// A data placeholder of a write-up that does not fill from this run, for
/// each stage with rows in the ledger (a write-up of a stage that did not
/// run into this results dir is not judged).
fn writeup_problems(claims: &[ClaimResult], declared: &Declared, src: &dyn Sources) -> Vec<String> {
    let ran: BTreeSet<&str> = claims.iter().map(|c| c.stage.as_str()).collect();
    let mut out = Vec::new();
    for (stage, text) in declared
        .writeups
        .iter()
        .filter(|(s, _)| ran.contains(s.as_str()))
    {
        let (_, problems) = crate::writeup::fill(text, stage, src);
        out.extend(
            problems
                .into_iter()
                .map(|e| format!("paper/{stage}.md: {e}")),
        );
    }
    out
}

/// What the project declares: every stage's claim ids (`<stage>/<id>`, from
/// its TOML) and every `{{stage/claim}}` placeholder of `paper/*.md`.
#[derive(Debug, Default)]
pub struct Declared {
    /// `(stage, full claim ids)` in registry order.
    pub stages: Vec<(String, Vec<String>)>,
    /// `(file name, placeholder id)`.
    pub placeholders: Vec<(String, String)>,
    /// `(file stem, text)` of every write-up, for its data placeholders.
    pub writeups: Vec<(String, String)>,
    /// `(stage, its claims)` as declared, for the rules on their causes.
    pub specs: Vec<(String, Vec<ClaimSpec>)>,
    /// The stages whose claims must all be in the ledger (`None`: every
    /// stage); see [`Declared::require_only`].
    pub required: Option<Vec<String>>,
}

impl Declared {
    /// Requires only `stages`' claims in the ledger (`turret check --only`):
    /// the other stages did not run into this results dir. Placeholders are
    /// still checked against every stage's declarations.
    pub fn require_only(&mut self, stages: &[&str]) {
        self.required = Some(stages.iter().map(|s| s.to_string()).collect());
    }

    /// Reads every registered stage's TOML and every write-up.
    pub fn load(paths: &Paths, registry: &[&'static dyn DynStage]) -> Result<Self, InputError> {
        let mut d = Declared::default();
        for s in registry {
            let cfg = StageConfig::load(&paths.stage_file(s.name()))?;
            let ids = cfg
                .claims
                .iter()
                .map(|c| format!("{}/{}", s.name(), c.id))
                .collect();
            d.stages.push((s.name().to_string(), ids));
            d.specs.push((s.name().to_string(), cfg.claims));
        }
        let mut mds: Vec<_> = std::fs::read_dir(paths.paper())
            .map(|rd| rd.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        mds.retain(|p: &std::path::PathBuf| p.extension().is_some_and(|e| e == "md"));
        mds.sort();
        for md in mds {
            let text = std::fs::read_to_string(&md)
                .map_err(|e| InputError::in_file(&md, None, format!("cannot read: {e}")))?;
            let name = md
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .to_string();
            for id in crate::report::placeholder_ids(&text) {
                d.placeholders.push((name.clone(), id));
            }
            let stem = name.trim_end_matches(".md").to_string();
            d.writeups.push((stem, text));
        }
        Ok(d)
    }
}

impl Declared {
    /// A number typed by hand in any declared cause (see [`crate::cause`]):
    /// results and parameters come from placeholders.
    pub fn hand_typed_problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (stage, specs) in &self.specs {
            for spec in specs {
                for (field, text) in spec.causes() {
                    let typed = cause::hand_typed_numbers(text);
                    if !typed.is_empty() {
                        out.push(format!(
                            "{stage}/{}: pipelines/{stage}.toml `{field}` types {} by hand; \
                             take results from a placeholder and parameters from {{{{param NAME}}}}",
                            spec.id,
                            typed.iter().map(|t| format!("`{t}`")).collect::<Vec<_>>().join(", ")
                        ));
                    }
                }
            }
        }
        out
    }
}

/// A placeholder naming no declared claim, a declared claim missing from
/// the ledger (no stage reported it: the stage did not run, or ran before the
/// claim was declared), and a ledger row that no TOML declares any more.
pub fn coverage_problems(claims: &[ClaimResult], declared: &Declared) -> Vec<String> {
    let in_ledger: BTreeSet<&str> = claims.iter().map(|c| c.claim_id.as_str()).collect();
    let all: BTreeSet<&str> = declared
        .stages
        .iter()
        .flat_map(|(_, ids)| ids.iter().map(String::as_str))
        .collect();
    let mut out = Vec::new();
    for (file, id) in &declared.placeholders {
        if !all.contains(id.as_str()) {
            out.push(format!(
                "paper/{file}: placeholder {{{{{id}}}}} names no declared claim"
            ));
        }
    }
    let required = |stage: &String| declared.required.as_ref().is_none_or(|r| r.contains(stage));
    for (stage, ids) in declared.stages.iter().filter(|(s, _)| required(s)) {
        for id in ids.iter().filter(|id| !in_ledger.contains(id.as_str())) {
            out.push(format!(
                "{id} is declared in pipelines/{stage}.toml but no stage reported it (run `turret stage {stage}`)"
            ));
        }
    }
    for id in in_ledger.difference(&all) {
        out.push(format!(
            "{id} is in the ledger but no pipelines/*.toml declares it"
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{Deviation, Explanation, Published, Reproduced, judge};
    use crate::config::Profile;

    /// One row of each kind, and a non-passing row of each class.
    fn ledger() -> Vec<ClaimResult> {
        let why = |cause: &str| Explanation {
            cause: cause.into(),
            evidence: vec!["t:x".into()],
        };
        let spec = |id: &str, kind: Kind, class: Option<Class>| ClaimSpec {
            deviation: class.map(|class| Deviation {
                class,
                why: why(&format!("{id} because of {{{{value}}}}")),
            }),
            ..ClaimSpec::new(id, Published::Number(1.0), Some(0.1), kind)
        };
        let row = |id, kind, class, got: Reproduced| {
            judge("st", &spec(id, kind, class), Profile::Full, &got).unwrap()
        };
        vec![
            row("value-ok", Kind::PaperValue, None, Reproduced::Value(1.0)),
            row(
                "finding-by-reading",
                Kind::PaperFinding,
                None,
                Reproduced::Value(1.0).under_reading("a", [("b", Reproduced::Value(2.0))]),
            ),
            row(
                "differs",
                Kind::PaperValue,
                Some(Class::PaperDiffers),
                Reproduced::Value(2.0),
            ),
            row(
                "model",
                Kind::PaperFinding,
                Some(Class::ModelDependent),
                Reproduced::Value(2.5),
            ),
            row(
                "step",
                Kind::PaperFinding,
                Some(Class::Unresolved),
                Reproduced::Value(1.5),
            ),
            row(
                "tool",
                Kind::Consistency,
                Some(Class::PaperDiffers),
                Reproduced::not_run("not run: tool x is not on PATH (install it with y)"),
            ),
            row(
                "open",
                Kind::Consistency,
                Some(Class::Unexplained),
                Reproduced::Value(3.0),
            ),
        ]
    }

    #[test]
    fn every_kind_and_class_is_counted_and_grouped() {
        let claims = ledger();
        let s = Summary::of(&claims);
        assert_eq!(s.total, 7);
        assert_eq!(s.by_kind, [2, 3, 2]);
        assert_eq!(s.by_group, [1, 1, 1, 1, 1, 1, 1]);
        assert_eq!(
            s.line(),
            "7 claims (2 paper-value, 3 paper-finding, 2 consistency): 1 reproduced, \
             1 reproduced under a reading, 1 paper differs, 1 model-dependent, 1 unresolved, \
             1 not run, 1 unexplained"
        );
        let classes: BTreeSet<Class> = claims.iter().filter_map(|c| c.class).collect();
        assert_eq!(classes.len(), Class::ALL.len(), "{classes:?}");
        let groups: Vec<Group> = claims.iter().map(Group::of).collect();
        assert_eq!(
            groups,
            [
                Group::Reproduced,
                Group::UnderReading,
                Group::PaperDiffers,
                Group::ModelDependent,
                Group::Unresolved,
                Group::NotRun,
                Group::Unexplained
            ]
        );
    }

    #[test]
    fn check_output_fits_the_width_and_lists_the_open_questions_first() {
        let mut claims = ledger();
        for c in &mut claims {
            c.cause = c.cause_template.clone();
        }
        claims[2].cause = "a long cause ".repeat(30);
        let out = format_grouped(&claims, WIDTH);
        for line in out.lines() {
            assert!(
                line.chars().count() <= WIDTH,
                "{} > {WIDTH}: {line}",
                line.len()
            );
        }
        let first_group = out.lines().find(|l| l.contains(" (1)")).unwrap();
        assert_eq!(first_group, "unexplained (1)");
        let order: Vec<&str> = out.lines().filter(|l| l.ends_with(" (1)")).collect();
        assert_eq!(
            order,
            [
                "unexplained (1)",
                "reproduced (1)",
                "reproduced under a reading (1)",
                "paper differs (1)",
                "model-dependent (1)",
                "unresolved (1)",
                "not run (1)"
            ]
        );
        assert!(out.contains("      not-run: not run: tool x"), "{out}");
        assert!(out.contains("      deviates, paper-differs: "), "{out}");
        assert!(out.contains("evidence: st/t:x"), "{out}");
        assert_eq!(
            out.lines()
                .filter(|l| l.starts_with("      published: "))
                .count(),
            claims.len(),
            "{out}"
        );
        let wide = format_table(&claims);
        assert!(wide.lines().any(|l| l.chars().count() > WIDTH));
    }

    /// Sources with no tables: every placeholder that needs one fails.
    struct Empty;
    impl Sources for Empty {
        fn table(&self, name: &str) -> Result<DataFrame, String> {
            match name {
                "readings" => readings_frame(&[]).map_err(|e| e.to_string()),
                _ => Err(format!("no table `{name}` in this run")),
            }
        }
        fn params(&self, stage: &str) -> Result<serde_json::Value, String> {
            Err(format!("stage `{stage}` has no manifest in this run"))
        }
    }

    #[test]
    fn require_all_fails_on_a_row_that_did_not_run_and_missing_evidence_names_the_claim() {
        let claims = ledger();
        let declared = Declared::default();
        let lenient = problems(&claims, &declared, &Empty, Strictness::default());
        assert!(
            lenient.iter().all(|p| !p.contains("was not run")),
            "{lenient:?}"
        );
        // Every declared evidence item names a table this run lacks.
        assert!(
            lenient
                .iter()
                .any(|p| p.starts_with("st/differs: evidence `t:x`")),
            "{lenient:?}"
        );
        let strict = problems(&claims, &declared, &Empty, Strictness { require_all: true });
        let not_run: Vec<_> = strict
            .iter()
            .filter(|p| p.contains("was not run"))
            .collect();
        assert_eq!(not_run.len(), 1, "{strict:?}");
        assert!(not_run[0].starts_with("st/tool"), "{not_run:?}");
    }

    #[test]
    fn a_result_typed_into_a_cause_names_the_claim_and_field() {
        let mut spec = ClaimSpec::new("x", Published::Number(1.0), Some(0.1), Kind::PaperValue);
        spec.deviation = Some(Deviation {
            class: Class::PaperDiffers,
            why: Explanation {
                cause: "the run gives 1.25 in Fig. 3".into(),
                evidence: vec!["t:x".into()],
            },
        });
        let d = Declared {
            specs: vec![("st".into(), vec![spec])],
            ..Declared::default()
        };
        let found = d.hand_typed_problems();
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].starts_with("st/x: pipelines/st.toml `cause` types `1.25` by hand"),
            "{found:?}"
        );
    }
}
