//! Claim snapshots: each stage's ledger from its first quick run is
//! pinned by insta (in `snapshots/`), so CI fails when a reproduced value or a
//! status drifts. Each row shows the ledger's display strings (quantitative
//! ones rounded to one decimal place finer than the claim's tolerance) and the
//! typed values at 12 significant digits (below 1e-12, as that bound): far below any tolerance, so a drift
//! shows, yet above the last-ulp differences a libm or a thread count can make.
//! Each row shows the claim's kind, and a non-passing row its class (quick
//! rows the TOML declares quick cannot resolve are pinned as `unresolved`).
//! A claim with readings lists each reading under it.

use crate::first_run;

/// A typed value at 12 significant digits; below 1e-12 in magnitude a value
/// is floating-point noise around zero and is pinned as that bound.
fn typed(v: Option<f64>) -> String {
    match v {
        None => "null".to_string(),
        Some(0.0) => "0".to_string(),
        Some(x) if x.abs() < 1e-12 => "|x| < 1e-12".to_string(),
        Some(x) => format!("{x:.11e}"),
    }
}

fn row(c: &turret_pipeline::claims::ClaimResult) -> String {
    let class = c
        .class
        .map(|k| format!(", {}", k.as_str()))
        .unwrap_or_default();
    let mut s = format!(
        "{} | {} | published {} | reproduced {} | {}{class} | typed {} -> {}",
        c.claim_id,
        c.kind.as_str(),
        c.published,
        c.reproduced,
        c.status.as_str(),
        typed(c.published_value),
        typed(c.reproduced_value)
    );
    for r in &c.readings {
        s.push_str(&format!(
            "\n    reading{} {} | {} | {} | {}",
            if r.chosen { " (chosen)" } else { "" },
            r.reading,
            r.reproduced,
            typed(r.reproduced_value),
            r.status.as_str()
        ));
    }
    s
}

/// Pins `stage`'s quick ledger (from its first run) as `snapshots/<stage>.snap`.
fn snapshot(stage: &str) {
    if stage == "terrain-masking" && !first_run::splat_available() {
        // The agreement claim compares against SPLAT! itself: without it the
        // claim reads "not run" and the snapshot cannot hold. CI installs it.
        eprintln!("SKIPPED: splat is not installed (tools/splat-install.sh, as root)");
        return;
    }
    let run = first_run::of(stage);
    let ledger = run.claims.iter().map(row).collect::<Vec<_>>().join("\n");
    insta::with_settings!({ snapshot_path => "../../snapshots", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!(stage, ledger);
    });
}

crate::per_stage!(snapshot);
