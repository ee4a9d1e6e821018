//! What a recording logged, without the ids and clocks the SDK stamps on it.
//!
//! Two runs with the same params cannot write the same `.rrd` bytes: the
//! rerun SDK gives every chunk and row a time-based unique id (a TUID),
//! stamps each row with the wall-clock `log_time` and a `log_tick` counter,
//! and cuts chunks when its batcher's timer fires. The data itself is
//! deterministic, so this module decodes a recording into one line per logged
//! row (entity, the stage's own timelines, every component's values) and
//! compares those multisets. The recording's properties (name, start time) and
//! the blueprint store (whose containers and views get random ids) are left
//! out: they say how to show the data, not what it is.

use std::collections::BTreeMap;
use std::io::BufReader;
use std::path::Path;

use anyhow::{Context, anyhow};
use rerun::external::arrow::array::Array as _;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::external::re_log_types::StoreKind;
use rerun::log::{Chunk, LogMsg};

/// Timelines the SDK adds by itself (wall clock and a call counter).
const SDK_TIMELINES: [&str; 2] = ["log_time", "log_tick"];

/// Each logged row of the recording store as a line, with its multiplicity.
pub type Content = BTreeMap<String, usize>;

/// Decodes `path` into its [`Content`].
pub fn read(path: &Path) -> anyhow::Result<Content> {
    let file = std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut content = Content::new();
    for msg in DecoderApp::decode_lazy(BufReader::new(file)) {
        let msg = msg.with_context(|| format!("decoding {}", path.display()))?;
        let LogMsg::ArrowMsg(store, arrow) = msg else {
            continue; // store info and blueprint activation carry ids and clocks only
        };
        if store.kind() != StoreKind::Recording {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow)
            .map_err(|e| anyhow!("decoding a chunk of {}: {e}", path.display()))?;
        if chunk.entity_path().to_string().starts_with("/__properties") {
            continue; // recording name and start time
        }
        for line in rows(&chunk) {
            *content.entry(line).or_default() += 1;
        }
    }
    Ok(content)
}

/// One canonical line per row: entity, sorted stage timelines, sorted components.
fn rows(chunk: &Chunk) -> Vec<String> {
    let mut timelines: Vec<_> = chunk
        .timelines()
        .values()
        .filter(|t| !SDK_TIMELINES.contains(&t.name()))
        .collect();
    timelines.sort_by_key(|t| t.name().to_string());
    let mut components: Vec<_> = chunk.components().0.values().collect();
    components.sort_by_key(|c| c.descriptor.to_string());
    (0..chunk.num_rows())
        .map(|i| {
            let mut line = chunk.entity_path().to_string();
            for t in &timelines {
                line.push_str(&format!(" {}={}", t.name(), t.times_raw()[i]));
            }
            for c in &components {
                let values = if c.list_array.is_null(i) {
                    "null".to_string()
                } else {
                    format!("{:?}", c.list_array.value(i))
                };
                line.push_str(&format!(" | {} {values}", c.descriptor));
            }
            line
        })
        .collect()
}

/// The first few lines in which `a` and `b` differ (empty when they agree).
pub fn differences(a: &Content, b: &Content, at_most: usize) -> Vec<String> {
    let side = |x: &Content, y: &Content, tag: &str| -> Vec<String> {
        x.iter()
            .filter(|(line, n)| y.get(*line) != Some(n))
            .map(|(line, n)| format!("{tag} x{n}: {line}"))
            .collect()
    };
    let mut out = side(a, b, "only in first");
    out.extend(side(b, a, "only in second"));
    out.truncate(at_most);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(path: &Path, points: &[[f32; 2]], steps: i64) {
        let rec = rerun::RecordingStreamBuilder::new("turret-repro-test")
            .save(path)
            .unwrap();
        for s in 0..steps {
            rec.set_time_sequence("step", s);
            rec.log("fig/points", &rerun::Points2D::new(points.to_vec()))
                .unwrap();
        }
        rec.flush_blocking().unwrap();
    }

    #[test]
    fn same_data_agrees_though_the_bytes_differ_and_other_data_does_not() {
        let dir = tempfile::tempdir().unwrap();
        let [a, b, c] = ["a.rrd", "b.rrd", "c.rrd"].map(|f| dir.path().join(f));
        record(&a, &[[0.0, 1.0], [2.0, 3.0]], 3);
        record(&b, &[[0.0, 1.0], [2.0, 3.0]], 3);
        record(&c, &[[0.0, 1.0], [2.0, 3.5]], 3);
        assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let (ca, cb, cc) = (read(&a).unwrap(), read(&b).unwrap(), read(&c).unwrap());
        assert_eq!(ca.values().sum::<usize>(), 3, "{ca:?}");
        assert!(differences(&ca, &cb, 10).is_empty());
        let diff = differences(&ca, &cc, 10);
        assert_eq!(diff.len(), 6, "three rows on each side: {diff:?}");
    }

    #[test]
    fn a_truncated_recording_does_not_compare_equal() {
        let dir = tempfile::tempdir().unwrap();
        let [a, b] = ["a.rrd", "b.rrd"].map(|f| dir.path().join(f));
        record(&a, &[[0.0, 1.0]], 50);
        let bytes = std::fs::read(&a).unwrap();
        let whole = read(&a).unwrap();
        // Cut anywhere inside the data (the file ends in a footer that
        // indexes it): the decoder either fails or stops at the cut message,
        // and what was lost shows as a difference.
        // (Here the second half of the file is the footer: cutting it loses
        // no data, and the content rightly still compares equal.)
        for cut in [bytes.len() / 8, bytes.len() / 4] {
            std::fs::write(&b, &bytes[..cut]).unwrap();
            if let Ok(content) = read(&b) {
                assert!(
                    !differences(&whole, &content, 1).is_empty(),
                    "cut at {cut} of {} bytes compares equal",
                    bytes.len()
                );
            }
        }
    }
}
