//! The ledger as a table: building `claims.parquet`, reading it back, and the
//! verdict of `turret check`.

use std::path::Path;

use anyhow::{Context, anyhow};
use polars::prelude::*;

use std::collections::BTreeSet;

use crate::claims::{ClaimResult, ReadingResult, Status};
use crate::config::StageConfig;
use crate::error::InputError;
use crate::paths::Paths;
use crate::stage::DynStage;

/// Column order of `claims.parquet` / `claims.csv` (DESIGN.md, plus the
/// deviation note that `check` needs). `published` and `reproduced` are the
/// display strings; `published_value` and `reproduced_value` the same numbers
/// at full precision (null for a sentence).
pub const COLUMNS: [&str; 13] = [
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
    "known_deviation",
];

pub fn ledger_frame(claims: &[ClaimResult]) -> anyhow::Result<DataFrame> {
    let s = |f: fn(&ClaimResult) -> String| claims.iter().map(f).collect::<Vec<_>>();
    let x = |f: fn(&ClaimResult) -> Option<f64>| claims.iter().map(f).collect::<Vec<_>>();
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
        "known_deviation" => claims.iter().map(|c| c.known_deviation.clone()).collect::<Vec<_>>(),
    )?;
    Ok(df)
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
        known,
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
        "known_deviation",
    ]
    .map(text);
    let (id, stage, statement, published, reproduced) =
        (id?, stage?, statement?, published?, reproduced?);
    let (unit, status, reading, paper_ref, known) = (unit?, status?, reading?, paper_ref?, known?);
    let (pv, rv, tol) = (
        number("published_value")?,
        number("reproduced_value")?,
        number("tolerance")?,
    );
    (0..df.height())
        .map(|i| {
            let st = get(&status, i);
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
                status: Status::parse(&st)
                    .ok_or_else(|| anyhow!("row {i}: unknown status `{st}`"))?,
                reading: get(&reading, i),
                readings: Vec::new(),
                paper_ref: get(&paper_ref, i),
                known_deviation: known[i].clone(),
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()
        .context("reading the claim ledger")
}

/// A plain-text table of the ledger, for the terminal.
pub fn format_table(claims: &[ClaimResult]) -> String {
    let rows: Vec<[String; 5]> = claims
        .iter()
        .map(|c| {
            let status = if c.known_deviation.is_some() && !c.status.is_success() {
                format!("{} (known)", c.status.as_str())
            } else {
                c.status.as_str().to_string()
            };
            let tol = c.tolerance.map(|t| format!(" ±{t}")).unwrap_or_default();
            [
                c.claim_id.clone(),
                truncate(format!("{}{} {}", c.published, tol, c.unit).trim(), 44),
                truncate(&c.reproduced, 56),
                status,
                c.paper_ref.clone(),
            ]
        })
        .collect();
    let header = ["claim", "published", "reproduced", "status", "paper"].map(String::from);
    let mut widths = header.clone().map(|h| h.chars().count());
    for r in &rows {
        for (w, cell) in widths.iter_mut().zip(r) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |r: &[String; 5]| {
        r.iter()
            .zip(widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut out = vec![line(&header), widths.map(|w| "-".repeat(w)).join("  ")];
    out.extend(rows.iter().map(line));
    out.join("\n")
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(n - 1).collect::<String>())
    }
}

/// The problems that make `turret check` exit 1: a row's verdict (see
/// [`ClaimResult::check_problem`]), and a ledger that does not match the
/// declarations (see [`coverage_problems`]).
pub fn problems(claims: &[ClaimResult], declared: &Declared) -> Vec<String> {
    claims
        .iter()
        .filter_map(ClaimResult::check_problem)
        .chain(coverage_problems(claims, declared))
        .collect()
}

/// What the project declares: every stage's claim ids (`<stage>/<id>`, from
/// its TOML) and every `{{stage/claim}}` placeholder of `paper/*.md`.
#[derive(Debug, Default)]
pub struct Declared {
    /// `(stage, full claim ids)` in registry order.
    pub stages: Vec<(String, Vec<String>)>,
    /// `(file name, placeholder id)`.
    pub placeholders: Vec<(String, String)>,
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
        }
        Ok(d)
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

/// The lines `turret check` prints about claims that pass only under a chosen reading.
pub fn under_reading_notes(claims: &[ClaimResult]) -> Vec<String> {
    claims
        .iter()
        .filter(|c| c.status.is_under_reading())
        .map(|c| {
            format!(
                "{} passes only under the chosen reading `{}` (see readings.csv for the others)",
                c.claim_id, c.reading
            )
        })
        .collect()
}
