//! Recordings are reproducible in what they log: two quick runs of every stage
//! with the same params write `.rrd` files whose bytes differ (the rerun SDK
//! stamps unique chunk and row ids and the wall clock on every row) but whose
//! logged rows are identical once those are set aside
//! (`turret_pipeline::recording_content`). The recording id is derived from
//! the stage and its params hash, so it is the same in both runs too.

use std::path::{Path, PathBuf};

use turret_pipeline::config::Profile;
use turret_pipeline::paths::Paths;
use turret_pipeline::recording_content;
use turret_pipeline::reproduce::{self, Options};

fn run_all_quick(out: &Path) {
    let paths = Paths {
        root: Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf(),
        out: out.to_path_buf(),
    };
    let opts = Options {
        profile: Profile::Quick,
        only: vec![],
        force: true,
    };
    reproduce::reproduce(&paths, &turret_stages::registry(), &opts).expect("quick reproduce");
}

fn recordings(out: &Path) -> Vec<PathBuf> {
    let mut rrds: Vec<PathBuf> = std::fs::read_dir(out)
        .unwrap()
        .flatten()
        .map(|e| {
            e.path()
                .join(format!("{}.rrd", e.file_name().to_string_lossy()))
        })
        .filter(|p| p.exists())
        .collect();
    rrds.sort();
    rrds
}

#[test]
fn two_runs_log_the_same_data_in_every_recording() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run_all_quick(a.path());
    run_all_quick(b.path());
    let (ra, rb) = (recordings(a.path()), recordings(b.path()));
    assert_eq!(ra.len(), turret_stages::registry().len(), "{ra:?}");
    for (x, y) in ra.iter().zip(&rb) {
        let (cx, cy) = (
            recording_content::read(x).unwrap(),
            recording_content::read(y).unwrap(),
        );
        assert!(!cx.is_empty(), "{} logged nothing", x.display());
        let diff = recording_content::differences(&cx, &cy, 5);
        assert!(diff.is_empty(), "{}:\n{}", x.display(), diff.join("\n"));
    }
}
