//! `results/REPORT.md`: the literate text of `paper/*.md` with every
//! `{{stage/claim}}` placeholder filled from the ledger, then per-stage links
//! to figures, recordings and tables, then the whole ledger.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::claims::ClaimResult;
use crate::manifest::Manifest;
use crate::paths::Paths;
use crate::prepared::DynStage;
use crate::verdict::{Group, Kind, Summary};
use crate::writeup::Writeup;

/// The report over `manifests`, one section per stage of `registry`, in its
/// order; `claims` are the ledger's rows with their causes filled, `cited`
/// every stage's rows, which the write-ups' claim placeholders name (a claim
/// folded into another as a reading is still cited by its own id), and
/// `writeups` the stages' write-ups, filled from the run.
pub fn render(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
    manifests: &[(Manifest, PathBuf)],
    claims: &[ClaimResult],
    cited: &[ClaimResult],
    writeups: &BTreeMap<&str, Writeup>,
) -> anyhow::Result<String> {
    let mut by_id: BTreeMap<&str, &ClaimResult> =
        cited.iter().map(|c| (c.claim_id.as_str(), c)).collect();
    by_id.extend(claims.iter().map(|c| (c.claim_id.as_str(), c)));
    let mut sections = Vec::new();
    let mut anchored = BTreeSet::new();
    for stage in registry {
        let name = stage.name();
        let mut sec = format!("<a id=\"{}\"></a>\n\n", stage_anchor(name));
        if let Some(w) = writeups.get(name) {
            writeln!(
                sec,
                "{}\n",
                fill_placeholders_anchored(&w.text, &by_id, &mut anchored)
            )?;
        } else {
            writeln!(sec, "## {name}\n\n{}\n", stage.title())?;
        }
        match manifests.iter().find(|(m, _)| m.stage == name) {
            Some((m, dir)) => write_outputs(&mut sec, m, dir, &paths.out)?,
            None => writeln!(sec, "*Stage `{name}` has no results in this run.*\n")?,
        }
        sections.push(sec);
    }
    let mut out = String::new();
    writeln!(out, "# turret-repro: reproduction report\n")?;
    writeln!(
        out,
        "Each section below is the project's own account of one group of claims of *The Pursuit and \
         Evasion of Drones Attacking an Automated Turret* (Biediger, Popov, Becker), with the values \
         this run computed filled in. The full ledger is at the end.\n"
    )?;
    let link = |c: &ClaimResult| {
        let target = if anchored.contains(&c.claim_id) {
            claim_anchor(&c.claim_id)
        } else {
            stage_anchor(&c.stage)
        };
        format!("[`{}`](#{target})", c.claim_id)
    };
    write_verdicts(&mut out, claims, &link)?;
    write_stage_table(&mut out, manifests)?;
    for sec in sections {
        out.push_str(&sec);
    }
    writeln!(out, "## Claim ledger\n")?;
    write_ledger(&mut out, claims)?;
    Ok(out)
}

fn stage_anchor(stage: &str) -> String {
    format!("stage-{stage}")
}

fn claim_anchor(id: &str) -> String {
    format!("claim-{}", id.replace('/', "-"))
}

/// The summary by kind and group (the table `turret check` prints as one
/// line), then each group's claims, linked to where the write-up discusses
/// them; the unexplained ones are the open questions.
fn write_verdicts(
    out: &mut String,
    claims: &[ClaimResult],
    link: &dyn Fn(&ClaimResult) -> String,
) -> std::fmt::Result {
    let s = Summary::of(claims);
    writeln!(out, "## Verdicts\n")?;
    writeln!(out, "{}.\n", s.line())?;
    let groups = Group::SUMMARY_ORDER;
    writeln!(
        out,
        "| kind | {} | total |",
        groups.map(|g| g.as_str()).join(" | ")
    )?;
    writeln!(out, "|---|{}---|", "---|".repeat(groups.len()))?;
    for (k, kind) in Kind::ALL.iter().enumerate() {
        let cells: Vec<String> = s.cells[k].iter().map(usize::to_string).collect();
        writeln!(
            out,
            "| {} | {} | {} |",
            kind.as_str(),
            cells.join(" | "),
            s.by_kind[k]
        )?;
    }
    let totals: Vec<String> = s.by_group.iter().map(usize::to_string).collect();
    writeln!(out, "| **all** | {} | {} |\n", totals.join(" | "), s.total)?;
    for g in Group::ALL {
        let rows: Vec<&ClaimResult> = claims.iter().filter(|c| Group::of(c) == *g).collect();
        if rows.is_empty() {
            continue;
        }
        let title = match g {
            Group::Unexplained => "Open questions (unexplained)".to_string(),
            other => capitalise(other.as_str()),
        };
        writeln!(out, "**{title}** ({}):", rows.len())?;
        if g.is_success() {
            let links: Vec<String> = rows.iter().map(|c| link(c)).collect();
            writeln!(out, "{}.\n", links.join(", "))?;
        } else {
            writeln!(out)?;
            for c in rows {
                writeln!(
                    out,
                    "- {} ({}): {}",
                    link(c),
                    c.status.as_str(),
                    cell(&c.cause)
                )?;
            }
            writeln!(out)?;
        }
    }
    Ok(())
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

fn write_stage_table(out: &mut String, manifests: &[(Manifest, PathBuf)]) -> std::fmt::Result {
    writeln!(
        out,
        "| stage | profile | claims | reproduced / holds | not passing | wall time (s) |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|")?;
    for (m, _) in manifests {
        let ok = m.claims.iter().filter(|c| c.status.is_success()).count();
        writeln!(
            out,
            "| [`{}`](#{}) | {} | {} | {} | {} | {:.1} |",
            m.stage,
            stage_anchor(&m.stage),
            m.profile,
            m.claims.len(),
            ok,
            m.claims.len() - ok,
            m.wall_time_s
        )?;
    }
    writeln!(out)
}

/// [`fill_placeholders`], with an anchor for each claim at its first
/// placeholder (recorded in `anchored`).
fn fill_placeholders_anchored(
    text: &str,
    claims: &BTreeMap<&str, &ClaimResult>,
    anchored: &mut BTreeSet<String>,
) -> String {
    scan_placeholders(text, |id| match claims.get(id) {
        Some(c) => {
            let anchor = if anchored.insert(id.to_string()) {
                format!("<a id=\"{}\"></a>", claim_anchor(id))
            } else {
                String::new()
            };
            format!("{anchor}{}", describe(c))
        }
        None => format!("*(claim `{id}` has no result in this run)*"),
    })
}

/// Replaces `{{stage/id}}` with the reproduced value and its status.
pub fn fill_placeholders(text: &str, claims: &BTreeMap<&str, &ClaimResult>) -> String {
    scan_placeholders(text, |id| match claims.get(id) {
        Some(c) => describe(c),
        None => format!("*(claim `{id}` has no result in this run)*"),
    })
}

/// The ids of every claim reference `{{stage/id}}` in `text`, in order (the
/// data placeholders of [`crate::writeup`] aside).
pub fn placeholder_ids(text: &str) -> Vec<String> {
    let mut ids = Vec::new();
    scan_placeholders(text, |id| {
        if !crate::cause::is_data(id) {
            ids.push(id.to_string());
        }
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
    let note = match c.class {
        Some(class) if !c.status.is_success() => format!(", {}", class.as_str()),
        _ => String::new(),
    };
    let readings = readings_note(c);
    match c.tolerance {
        Some(t) => format!(
            "**{} {}** ({}{note}: published {} ± {t}{readings})",
            c.reproduced,
            c.unit,
            c.status.as_str(),
            c.published
        )
        .replace("  ", " "),
        None => format!(
            "**{}**{} ({}{readings})",
            c.status.as_str(),
            note,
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

fn write_ledger(out: &mut String, claims: &[ClaimResult]) -> std::fmt::Result {
    writeln!(
        out,
        "| claim | kind | statement | published | reproduced | status | class and cause | evidence | paper |"
    )?;
    writeln!(out, "|---|---|---|---|---|---|---|---|---|")?;
    for c in claims {
        let tol = c.tolerance.map(|t| format!(" ± {t}")).unwrap_or_default();
        let source = match c.published_source {
            crate::claims::PublishedSource::Derived => " (derived)",
            crate::claims::PublishedSource::Paper => "",
        };
        let why = match c.class {
            Some(class) if !c.status.is_success() => format!("{}: {}", class.as_str(), c.cause),
            _ => String::new(),
        };
        writeln!(
            out,
            "| `{}` | {} | {} | {}{} {}{source} | {} | {} | {} | {} | {} |",
            c.claim_id,
            c.kind.as_str(),
            cell(&c.statement),
            cell(&c.published),
            tol,
            c.unit,
            cell(&c.reproduced),
            cell(&(c.status.as_str().to_string() + readings_note(c).as_str())),
            cell(&why),
            cell(&c.evidence.join("; ")),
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
            kind: Kind::PaperValue,
            published_source: crate::claims::PublishedSource::Paper,
            class: None,
            cause_template: String::new(),
            cause: String::new(),
            evidence: Vec::new(),
            readings_from: Vec::new(),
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
            unit: "v".into(),
            ..ClaimSpec::new(
                "r-perp",
                Published::Number(6.202),
                Some(0.0005),
                Kind::PaperValue,
            )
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
