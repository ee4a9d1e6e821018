//! Writing and reading polars tables: every table as parquet and csv.

use std::fs::File;
use std::path::Path;

use anyhow::Context;
use polars::prelude::{CsvWriter, DataFrame, ParquetReader, ParquetWriter, SerReader, SerWriter};

/// Writes `<dir>/<name>.parquet` and `<dir>/<name>.csv`.
pub fn write_table(dir: &Path, name: &str, df: &mut DataFrame) -> anyhow::Result<()> {
    let pq = dir.join(format!("{name}.parquet"));
    ParquetWriter::new(File::create(&pq).with_context(|| format!("creating {}", pq.display()))?)
        .finish(df)
        .with_context(|| format!("writing {}", pq.display()))?;
    let csv = dir.join(format!("{name}.csv"));
    CsvWriter::new(File::create(&csv).with_context(|| format!("creating {}", csv.display()))?)
        .finish(df)
        .with_context(|| format!("writing {}", csv.display()))?;
    Ok(())
}

pub fn read_parquet(path: &Path) -> anyhow::Result<DataFrame> {
    let f = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    ParquetReader::new(f)
        .finish()
        .with_context(|| format!("reading {}", path.display()))
}
