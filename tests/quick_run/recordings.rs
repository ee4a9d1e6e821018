//! Recordings are reproducible in what they log: two quick runs of a stage
//! with the same params write `.rrd` files whose bytes differ (the rerun SDK
//! stamps unique chunk and row ids and the wall clock on every row) but whose
//! logged rows are identical once those are set aside
//! (`turret_pipeline::recording_content`). The recording id is derived from
//! the stage and its params hash, so it is the same in both runs too.

use turret_pipeline::recording_content;

use crate::first_run;

/// `stage`'s recording logs the same rows in a second run as in its first.
fn same_rows_in_a_second_run(stage: &str) {
    // The second run first: the first may be under way in another test, and
    // the two then share the machine's cores.
    let second = first_run::scratch(stage, "second");
    first_run::run_quick(stage, &second);
    let first = &first_run::of(stage).out;
    let rrd = |out: &std::path::Path| out.join(stage).join(format!("{stage}.rrd"));
    let (a, b) = (rrd(first), rrd(&second));
    assert!(a.exists(), "{} is missing", a.display());
    let (ca, cb) = (
        recording_content::read(&a).unwrap(),
        recording_content::read(&b).unwrap(),
    );
    assert!(!ca.is_empty(), "{} logged nothing", a.display());
    let diff = recording_content::differences(&ca, &cb, 5);
    assert!(diff.is_empty(), "{}:\n{}", a.display(), diff.join("\n"));
}

crate::per_stage!(same_rows_in_a_second_run);
