//! Table previews: the first rows of a stage's table, read from its parquet
//! file (only the footer and the first rows are decoded), as an HTML table.

use std::fs::File;
use std::path::Path;

use anyhow::Context;
use polars::prelude::{AnyValue, DataFrame, ParquetReader, SerReader};

use super::html::esc;

/// Rows shown in a preview.
pub const ROWS: usize = 8;

/// The head of a table and how many rows it has in all.
pub struct Preview {
    pub head: DataFrame,
    pub total_rows: usize,
}

/// Reads the first [`ROWS`] rows of `<dir>/<name>.parquet`.
pub fn read(dir: &Path, name: &str) -> anyhow::Result<Preview> {
    let path = dir.join(format!("{name}.parquet"));
    let file = File::open(&path).with_context(|| format!("opening table {}", path.display()))?;
    let mut reader = ParquetReader::new(file);
    let total_rows = reader
        .num_rows()
        .with_context(|| format!("reading {}", path.display()))?;
    let head = reader
        .with_slice(Some((0, ROWS)))
        .finish()
        .with_context(|| format!("reading {}", path.display()))?;
    Ok(Preview { head, total_rows })
}

/// The preview as a scrollable HTML table.
pub fn to_html(p: &Preview) -> String {
    let mut out = String::from("<div class=\"table-wrap\"><table class=\"preview\"><thead><tr>");
    for c in p.head.columns() {
        out.push_str(&format!("<th>{}</th>", esc(c.name())));
    }
    out.push_str("</tr></thead><tbody>");
    for i in 0..p.head.height() {
        out.push_str("<tr>");
        for c in p.head.columns() {
            let v = c.get(i).map(|v| cell(&v)).unwrap_or_default();
            out.push_str(&format!("<td>{}</td>", esc(&v)));
        }
        out.push_str("</tr>");
    }
    out.push_str("</tbody></table></div>");
    out
}

/// A cell as a reader wants it in a preview: numbers to 6 significant digits
/// (the CSV and parquet links hold every digit), long texts shortened.
fn cell(v: &AnyValue) -> String {
    match v {
        AnyValue::Null => String::new(),
        AnyValue::Float64(x) => number(*x),
        AnyValue::Float32(x) => number(f64::from(*x)),
        AnyValue::String(s) => shorten(s),
        AnyValue::StringOwned(s) => shorten(s.as_str()),
        other => other.to_string(),
    }
}

fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs().log10().floor();
    if (-4.0..6.0).contains(&magnitude) {
        let decimals = (5.0 - magnitude).max(0.0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.5e}")
    }
}

fn shorten(s: &str) -> String {
    const MAX: usize = 120;
    match s.char_indices().nth(MAX) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    #[test]
    fn numbers_keep_six_significant_digits() {
        assert_eq!(number(4.493_409_457_909_064), "4.49341");
        assert_eq!(number(1234.5678), "1234.57");
        assert_eq!(number(2.0), "2");
        assert_eq!(number(0.000_123_456_78), "0.000123457");
        assert_eq!(number(1.5e-7), "1.50000e-7");
        assert_eq!(number(f64::NAN), "NaN");
    }

    #[test]
    fn a_preview_holds_the_first_rows_and_counts_all() {
        let dir = tempfile::tempdir().unwrap();
        let n = 20;
        let mut df = df!(
            "i" => (0..n).collect::<Vec<i64>>(),
            "x" => (0..n).map(|i| i as f64 / 3.0).collect::<Vec<_>>(),
            "s" => (0..n).map(|i| format!("<row {i}>")).collect::<Vec<_>>(),
        )
        .unwrap();
        crate::tables::write_table(dir.path(), "t", &mut df).unwrap();
        let p = read(dir.path(), "t").unwrap();
        assert_eq!(p.total_rows, n as usize);
        assert_eq!(p.head.height(), ROWS);
        let html = to_html(&p);
        assert!(html.contains("<th>x</th>"), "{html}");
        assert!(html.contains("<td>0.333333</td>"), "{html}");
        assert!(
            html.contains("&lt;row 7&gt;") && !html.contains("row 8"),
            "{html}"
        );
    }
}
