//! The ledger as a table: building `claims.parquet`, reading it back, and the
//! verdict of `turret check`.

use std::path::Path;

use anyhow::{Context, anyhow};
use polars::prelude::*;

use crate::claims::{ClaimResult, Status};

/// Column order of `claims.parquet` / `claims.csv` (DESIGN.md, plus the
/// deviation note that `check` needs).
pub const COLUMNS: [&str; 10] = [
    "claim_id",
    "stage",
    "statement",
    "published",
    "reproduced",
    "unit",
    "tolerance",
    "status",
    "paper_ref",
    "known_deviation",
];

pub fn ledger_frame(claims: &[ClaimResult]) -> anyhow::Result<DataFrame> {
    let s = |f: fn(&ClaimResult) -> String| claims.iter().map(f).collect::<Vec<_>>();
    let df = df!(
        "claim_id" => s(|c| c.claim_id.clone()),
        "stage" => s(|c| c.stage.clone()),
        "statement" => s(|c| c.statement.clone()),
        "published" => s(|c| c.published.clone()),
        "reproduced" => s(|c| c.reproduced.clone()),
        "unit" => s(|c| c.unit.clone()),
        "tolerance" => claims.iter().map(|c| c.tolerance).collect::<Vec<_>>(),
        "status" => s(|c| c.status.as_str().to_string()),
        "paper_ref" => s(|c| c.paper_ref.clone()),
        "known_deviation" => claims.iter().map(|c| c.known_deviation.clone()).collect::<Vec<_>>(),
    )?;
    Ok(df)
}

/// Reads `claims.parquet` back into ledger rows.
pub fn read_ledger(out: &Path) -> anyhow::Result<Vec<ClaimResult>> {
    let df = crate::tables::read_parquet(&out.join("claims.parquet"))?;
    let text = |name: &str| -> anyhow::Result<Vec<Option<String>>> {
        let ca = df.column(name)?.str()?;
        Ok((0..ca.len())
            .map(|i| ca.get(i).map(str::to_string))
            .collect())
    };
    let tol_ca = df.column("tolerance")?.f64()?;
    let tol: Vec<Option<f64>> = (0..tol_ca.len()).map(|i| tol_ca.get(i)).collect();
    let cols: Vec<Vec<Option<String>>> = COLUMNS
        .iter()
        .filter(|c| **c != "tolerance")
        .map(|c| text(c))
        .collect::<anyhow::Result<_>>()?;
    let get = |col: usize, row: usize| cols[col][row].clone().unwrap_or_default();
    (0..df.height())
        .map(|i| {
            let status = get(6, i);
            Ok(ClaimResult {
                claim_id: get(0, i),
                stage: get(1, i),
                statement: get(2, i),
                published: get(3, i),
                reproduced: get(4, i),
                reproduced_value: None,
                unit: get(5, i),
                tolerance: tol[i],
                status: Status::parse(&status)
                    .ok_or_else(|| anyhow!("row {i}: unknown status `{status}`"))?,
                paper_ref: get(7, i),
                known_deviation: cols[8][i].clone(),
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

/// The problems that make `turret check` exit 1.
pub fn problems(claims: &[ClaimResult]) -> Vec<String> {
    claims
        .iter()
        .filter_map(ClaimResult::check_problem)
        .collect()
}
