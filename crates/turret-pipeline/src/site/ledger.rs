//! The ledger as the site reads it: the rows of `claims.parquet` with
//! whatever columns the ledger has (so kind, class and cause show up as soon
//! as the ledger carries them), and the summary counts over them.

use std::collections::BTreeMap;

use polars::prelude::{AnyValue, DataFrame};

use crate::claims::Status;

/// Every row of the ledger, every cell as display text.
pub struct Ledger {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Ledger {
    pub fn from_frame(df: &DataFrame) -> Self {
        let columns: Vec<String> = df.columns().iter().map(|c| c.name().to_string()).collect();
        let rows = (0..df.height())
            .map(|i| {
                df.columns()
                    .iter()
                    .map(|c| c.get(i).map(|v| text(&v)).unwrap_or_default())
                    .collect()
            })
            .collect();
        Ledger { columns, rows }
    }

    pub fn has(&self, column: &str) -> bool {
        self.columns.iter().any(|c| c == column)
    }

    /// The cell of `row` in `column`, empty when the ledger has no such column.
    pub fn get<'a>(&self, row: &'a [String], column: &str) -> &'a str {
        self.columns
            .iter()
            .position(|c| c == column)
            .and_then(|i| row.get(i))
            .map_or("", String::as_str)
    }

    pub fn of_stage<'a>(&'a self, stage: &'a str) -> impl Iterator<Item = &'a [String]> + 'a {
        self.rows
            .iter()
            .map(Vec::as_slice)
            .filter(move |r| self.get(r, "stage") == stage)
    }

    /// The distinct values of `column`, statuses in the ledger's order of
    /// severity, anything else sorted.
    pub fn values(&self, column: &str) -> Vec<String> {
        let mut seen: Vec<String> = Vec::new();
        for r in &self.rows {
            let v = self.get(r, column);
            if !seen.iter().any(|s| s == v) {
                seen.push(v.to_string());
            }
        }
        if column == "status" {
            seen.sort_by_key(|s| status_rank(s));
        } else if column != "stage" {
            seen.sort();
        }
        seen
    }

    /// Counts of rows by (`row_key`, `col_key`) value.
    pub fn crosstab(&self, row_key: &str, col_key: &str) -> BTreeMap<(String, String), usize> {
        let mut counts = BTreeMap::new();
        for r in &self.rows {
            *counts
                .entry((
                    self.get(r, row_key).to_string(),
                    self.get(r, col_key).to_string(),
                ))
                .or_insert(0) += 1;
        }
        counts
    }
}

/// Whether a status passes (under the chosen reading or all). A status this
/// build does not know (a newer ledger's) does not.
pub fn passes(status: &str) -> bool {
    Status::parse(status).is_some_and(Status::is_success)
}

/// Reproduced and holding first, then passing under a reading, then the
/// others, then statuses this build does not know; within each, the
/// quantitative status (`reproduced...`, `deviates`) first.
fn status_rank(s: &str) -> (u8, bool, String) {
    let rank = match Status::parse(s) {
        Some(st) if st.is_success() && !st.is_under_reading() => 0,
        Some(st) if st.is_success() => 1,
        Some(_) => 2,
        None => 3,
    };
    let qualitative = !(s.starts_with("reproduced") || s == "deviates");
    (rank, qualitative, s.to_string())
}

fn text(v: &AnyValue) -> String {
    match v {
        AnyValue::Null => String::new(),
        AnyValue::String(s) => s.to_string(),
        AnyValue::StringOwned(s) => s.to_string(),
        AnyValue::Float64(x) => x.to_string(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    #[test]
    fn columns_are_read_whatever_they_are() {
        let df = df!(
            "claim_id" => ["a/x", "a/y", "b/z"],
            "stage" => ["a", "a", "b"],
            "status" => ["deviates", "reproduced", "holds-under-reading"],
            "tolerance" => [Some(0.005), None, None],
            "class" => [Some("paper-differs"), None, None],
        )
        .unwrap();
        let l = Ledger::from_frame(&df);
        assert!(l.has("class") && !l.has("kind"));
        assert_eq!(l.get(&l.rows[0], "tolerance"), "0.005");
        assert_eq!(l.get(&l.rows[1], "class"), "");
        assert_eq!(l.get(&l.rows[1], "kind"), "");
        assert_eq!(
            l.values("status"),
            ["reproduced", "holds-under-reading", "deviates"]
        );
        let all = [
            "fails",
            "holds",
            "deviates",
            "reproduced-under-reading",
            "reproduced",
            "holds-under-reading",
        ];
        let mut sorted = all.map(String::from).to_vec();
        sorted.sort_by_key(|s| status_rank(s));
        assert_eq!(
            sorted,
            [
                "reproduced",
                "holds",
                "reproduced-under-reading",
                "holds-under-reading",
                "deviates",
                "fails"
            ]
        );
        assert_eq!(l.of_stage("a").count(), 2);
        let t = l.crosstab("stage", "status");
        assert_eq!(t[&("a".to_string(), "deviates".to_string())], 1);
        assert!(passes("holds-under-reading") && !passes("deviates") && !passes("not-run"));
    }
}
