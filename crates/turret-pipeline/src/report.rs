//! `results/REPORT.md`: the literate text of `paper/*.md` with every
//! `{{stage/claim}}` placeholder filled from the ledger, then per-stage links
//! to figures, recordings and tables, then the whole ledger.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::claims::ClaimResult;
use crate::manifest::Manifest;
use crate::paths::Paths;
use crate::stage::DynStage;

/// The report over `manifests`, one section per stage of `registry`, in its order.
pub fn render(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
    manifests: &[(Manifest, PathBuf)],
) -> anyhow::Result<String> {
    let claims: BTreeMap<&str, &ClaimResult> = manifests
        .iter()
        .flat_map(|(m, _)| m.claims.iter())
        .map(|c| (c.claim_id.as_str(), c))
        .collect();
    let mut out = String::new();
    writeln!(out, "# turret-repro: reproduction report\n")?;
    writeln!(
        out,
        "Each section below is the project's own account of one group of claims of *The Pursuit and \
         Evasion of Drones Attacking an Automated Turret* (Biediger, Popov, Becker), with the values \
         this run computed filled in. The full ledger is at the end.\n"
    )?;
    write_summary(&mut out, manifests)?;
    for stage in registry {
        let name = stage.name();
        let md = paths.paper().join(format!("{name}.md"));
        let manifest = manifests.iter().find(|(m, _)| m.stage == name);
        if let Ok(text) = std::fs::read_to_string(&md) {
            writeln!(out, "{}\n", fill_placeholders(&text, &claims))?;
        } else {
            writeln!(out, "## {name}\n\n{}\n", stage.title())?;
        }
        match manifest {
            Some((m, dir)) => write_outputs(&mut out, m, dir, &paths.out)?,
            None => writeln!(out, "*Stage `{name}` has no results in this run.*\n")?,
        }
    }
    writeln!(out, "## Claim ledger\n")?;
    let all: Vec<&ClaimResult> = claims.values().copied().collect();
    write_ledger(&mut out, &all)?;
    Ok(out)
}

fn write_summary(out: &mut String, manifests: &[(Manifest, PathBuf)]) -> std::fmt::Result {
    writeln!(
        out,
        "| stage | profile | claims | reproduced / holds | known deviations | wall time (s) |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|")?;
    for (m, _) in manifests {
        let ok = m.claims.iter().filter(|c| c.status.is_success()).count();
        let known = m
            .claims
            .iter()
            .filter(|c| !c.status.is_success() && c.known_deviation.is_some())
            .count();
        writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {:.1} |",
            m.stage,
            m.profile,
            m.claims.len(),
            ok,
            known,
            m.wall_time_s
        )?;
    }
    writeln!(out)
}

/// Replaces `{{stage/id}}` with the reproduced value and its status.
pub fn fill_placeholders(text: &str, claims: &BTreeMap<&str, &ClaimResult>) -> String {
    scan_placeholders(text, |id| match claims.get(id) {
        Some(c) => describe(c),
        None => format!("*(claim `{id}` has no result in this run)*"),
    })
}

/// The ids of every `{{...}}` placeholder in `text`, in order.
pub fn placeholder_ids(text: &str) -> Vec<String> {
    let mut ids = Vec::new();
    scan_placeholders(text, |id| {
        ids.push(id.to_string());
        String::new()
    });
    ids
}

/// Copies `text`, replacing each `{{id}}` by `fill(id)`.
pub(crate) fn scan_placeholders(text: &str, mut fill: impl FnMut(&str) -> String) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        let Some(end) = after.find("}}") else {
            out.push_str(&rest[start..]);
            return out;
        };
        out.push_str(&fill(after[..end].trim()));
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    out
}

fn describe(c: &ClaimResult) -> String {
    let note = if c.known_deviation.is_some() && !c.status.is_success() {
        ", a documented deviation"
    } else {
        ""
    };
    let readings = readings_note(c);
    match c.tolerance {
        Some(t) => format!(
            "**{} {}** ({}: published {} ± {t}{note}{readings})",
            c.reproduced,
            c.unit,
            c.status.as_str(),
            c.published
        )
        .replace("  ", " "),
        None => format!(
            "**{}** ({}{note}{readings})",
            c.status.as_str(),
            c.reproduced
        ),
    }
}

/// "; reproduced under reading X; under the literal reading (Y): ..." for a
/// claim with readings. A reading named `literal: ...` is the paper-literal one.
fn readings_note(c: &ClaimResult) -> String {
    if c.readings.is_empty() {
        return String::new();
    }
    let verb = if c.tolerance.is_some() {
        "reproduced"
    } else {
        "judged"
    };
    let mut s = format!("; {verb} under reading *{}*", c.reading);
    for r in c.other_readings() {
        let label = match r.reading.strip_prefix("literal: ") {
            Some(what) => format!("under the literal reading ({what})"),
            None => format!("under reading *{}*", r.reading),
        };
        let shown = if c.tolerance.is_some() {
            format!("{} {}", r.reproduced, c.unit).trim().to_string()
        } else {
            r.reproduced.clone()
        };
        s.push_str(&format!("; {label}: {shown} ({})", r.status.as_str()));
    }
    s
}

fn write_outputs(out: &mut String, m: &Manifest, dir: &Path, results: &Path) -> std::fmt::Result {
    let rel = |f: &str| {
        let p = dir.join(f);
        p.strip_prefix(results)
            .unwrap_or(&p)
            .to_string_lossy()
            .replace('\\', "/")
    };
    writeln!(
        out,
        "### Outputs of `{}` ({} profile, {:.1} s)\n",
        m.stage, m.profile, m.wall_time_s
    )?;
    for f in m
        .files
        .iter()
        .filter(|f| f.starts_with("fig-") && f.ends_with(".png"))
    {
        writeln!(out, "![{f}]({})\n", rel(f))?;
    }
    let links = |ext: &str| {
        m.files
            .iter()
            .filter(|f| f.ends_with(ext))
            .map(|f| format!("[`{f}`]({})", rel(f)))
            .collect::<Vec<_>>()
    };
    for (label, ext) in [
        ("Recording", ".rrd"),
        ("MCAP logs", ".mcap"),
        ("Tables", ".parquet"),
        ("Figures (SVG)", ".svg"),
    ] {
        let l = links(ext);
        if !l.is_empty() {
            writeln!(out, "- {label}: {}", l.join(", "))?;
        }
    }
    writeln!(
        out,
        "- Manifest: [`manifest.json`]({}) (commit `{}`, tool `{}`)\n",
        rel("manifest.json"),
        m.git_commit,
        m.tool_version
    )
}

fn write_ledger(out: &mut String, claims: &[&ClaimResult]) -> std::fmt::Result {
    writeln!(
        out,
        "| claim | statement | published | reproduced | status | paper |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|")?;
    for c in claims {
        let tol = c.tolerance.map(|t| format!(" ± {t}")).unwrap_or_default();
        let status = match &c.known_deviation {
            Some(r) if !c.status.is_success() => format!("{} (known: {})", c.status.as_str(), r),
            _ => c.status.as_str().to_string(),
        } + readings_note(c).as_str();
        writeln!(
            out,
            "| `{}` | {} | {}{} {} | {} | {} | {} |",
            c.claim_id,
            cell(&c.statement),
            cell(&c.published),
            tol,
            c.unit,
            cell(&c.reproduced),
            cell(&status),
            cell(&c.paper_ref)
        )?;
    }
    Ok(())
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::Status;

    #[test]
    fn placeholders_are_filled_and_unknown_ones_flagged() {
        let c = ClaimResult {
            claim_id: "one-drone/gamma-max".into(),
            stage: "one-drone".into(),
            statement: "s".into(),
            published: "4.49".into(),
            reproduced: "4.4934".into(),
            published_value: Some(4.49),
            reproduced_value: Some(4.4934),
            unit: "rad".into(),
            tolerance: Some(0.005),
            status: Status::Reproduced,
            reading: String::new(),
            readings: Vec::new(),
            paper_ref: "II-A".into(),
            known_deviation: None,
        };
        let map = BTreeMap::from([(c.claim_id.as_str(), &c)]);
        let s = fill_placeholders("g = {{one-drone/gamma-max}}; x = {{nope/x}}.", &map);
        assert!(s.contains("**4.4934 rad** (reproduced"), "{s}");
        assert!(s.contains("`nope/x` has no result"), "{s}");
        assert_eq!(
            placeholder_ids("a {{ one-drone/gamma-max }} b {{nope/x}} {{open"),
            ["one-drone/gamma-max", "nope/x"]
        );
    }

    #[test]
    fn a_reading_dependent_claim_names_its_reading_and_the_literal_result() {
        use crate::claims::{ClaimSpec, Published, Reproduced, judge};
        use crate::config::Profile;
        let spec = ClaimSpec {
            id: "r-perp".into(),
            statement: "s".into(),
            published: Published::Number(6.202),
            unit: "v".into(),
            tolerance: Some(0.0005),
            paper_ref: "II-C".into(),
            known_deviation: None,
        };
        let got = Reproduced::Value(6.20236).under_reading(
            "free leg",
            [("literal: tangent from the start", Reproduced::Value(6.0810))],
        );
        let c = judge("two-drones", &spec, Profile::Quick, &got).unwrap();
        let map = BTreeMap::from([(c.claim_id.as_str(), &c)]);
        let s = fill_placeholders("{{two-drones/r-perp}}", &map);
        assert!(s.contains("reproduced-under-reading"), "{s}");
        assert!(s.contains("reproduced under reading *free leg*"), "{s}");
        assert!(
            s.contains("under the literal reading (tangent from the start): 6.08100 v (deviates)"),
            "{s}"
        );
    }
}
