//! One stage's page: its write-up with the values filled in and its figures
//! and table previews placed where the text names them, the stage's facts and
//! recording under the title, then its claims (with their readings), the
//! figures and tables the text did not name, and its other files.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use crate::claims::ClaimResult;
use crate::manifest::Manifest;

use super::claim;
use super::html::{badge, esc, slug};
use super::ledger::Ledger;
use super::markdown::{self, Embed, Env};
use super::preview;

/// What a stage's page is made from.
pub struct StageInput<'a> {
    pub name: &'a str,
    pub title: &'a str,
    /// `paper/<stage>.md` and its text, when the stage has a write-up.
    pub writeup: Option<(&'a Path, String)>,
    /// The stage's manifest and results dir, when it has results.
    pub results: Option<(&'a Manifest, &'a Path)>,
}

/// Where the table of contents goes once the sections are known.
const TOC: &str = "<!--site:toc-->";

/// The page's body, and what it names that the run did not write.
pub fn render(
    s: &StageInput,
    out: &Path,
    ledger: &Ledger,
    claims: &BTreeMap<&str, &ClaimResult>,
) -> anyhow::Result<(String, Vec<String>)> {
    let Some((manifest, dir)) = s.results else {
        let body = format!(
            "<h1>{}</h1>\n<p>{}</p>\n<p class=\"missing\">Stage <code>{}</code> has no results in \
             this run: <code>turret reproduce --only {}</code> computes them.</p>\n",
            esc(s.name),
            esc(s.title),
            esc(s.name),
            esc(s.name)
        );
        return Ok((body, Vec::new()));
    };
    let outputs = Outputs::of(manifest, dir);
    let mut problems = outputs.missing(s.name, dir);
    let mut embed = |e: &Embed| -> anyhow::Result<String> {
        Ok(match e {
            Embed::Intro => intro(s, manifest, ledger),
            Embed::Figure { stem, caption } => figure(s.name, stem, caption),
            Embed::Table(name) => table(s.name, dir, name)?,
        })
    };
    let mut body = match &s.writeup {
        Some((path, text)) => {
            let env = Env {
                stage: s.name,
                writeup: path,
                results: out,
                figures: &outputs.figures,
                tables: &outputs.tables,
                claims,
            };
            let r = markdown::render(text, &env, &mut embed)?;
            problems.extend(r.problems);
            let mut html = r.html.replacen(TOC, &contents(&r.sections), 1);
            html.push_str(&rest(s, ledger, claims, &outputs, &r.placed, &mut embed)?);
            html
        }
        None => {
            let mut html = format!("<h1>{}</h1>\n", esc(s.name));
            html.push_str(&embed(&Embed::Intro)?.replacen(TOC, "", 1));
            html.push_str(&format!(
                "<p class=\"missing\">No write-up: <code>paper/{}.md</code> is missing.</p>\n",
                esc(s.name)
            ));
            html.push_str(&rest(s, ledger, claims, &outputs, &[], &mut embed)?);
            html
        }
    };
    body.push('\n');
    Ok((body, problems))
}

/// A stage's outputs by kind, from its manifest.
struct Outputs {
    figures: BTreeSet<String>,
    tables: BTreeSet<String>,
    recording: String,
    others: Vec<String>,
}

impl Outputs {
    fn of(m: &Manifest, _dir: &Path) -> Self {
        let mut o = Outputs {
            figures: BTreeSet::new(),
            tables: BTreeSet::new(),
            recording: format!("{}.rrd", m.stage),
            others: Vec::new(),
        };
        for f in &m.files {
            if let Some(stem) = f.strip_suffix(".svg").filter(|s| s.starts_with("fig-")) {
                o.figures.insert(stem.to_string());
            } else if let Some(t) = f.strip_suffix(".parquet") {
                o.tables.insert(t.to_string());
            } else if !f.ends_with(".csv") && !f.ends_with(".png") && *f != o.recording {
                o.others.push(f.clone());
            }
        }
        o
    }

    /// The files the page shows or links that are not on disk.
    fn missing(&self, stage: &str, dir: &Path) -> Vec<String> {
        let mut need: Vec<String> = vec![self.recording.clone()];
        need.extend(self.figures.iter().map(|f| format!("{f}.svg")));
        need.extend(self.tables.iter().map(|t| format!("{t}.parquet")));
        need.into_iter()
            .filter(|f| !dir.join(f).is_file())
            .map(|f| {
                let what = if f == self.recording {
                    "its recording"
                } else {
                    "a file its manifest lists"
                };
                format!(
                    "stage `{stage}`: {what} {} is missing",
                    dir.join(&f).display()
                )
            })
            .collect()
    }
}

/// The facts under the title: what ran, the claims' statuses, the recording.
fn intro(s: &StageInput, m: &Manifest, ledger: &Ledger) -> String {
    let counts: Vec<String> = ledger
        .values("status")
        .iter()
        .map(|st| {
            let n = ledger
                .of_stage(s.name)
                .filter(|r| ledger.get(r, "status") == st)
                .count();
            (st, n)
        })
        .filter(|(_, n)| *n > 0)
        .map(|(st, n)| format!("{n} {}", badge(st)))
        .collect();
    let commit = m.git_commit.get(..12).unwrap_or(&m.git_commit);
    let rrd = format!("{}/{}.rrd", s.name, s.name);
    format!(
        "<div class=\"stage-facts\">\n<p><strong>{title}</strong><br><span class=\"aside\">{profile} \
         profile · {wall:.1} s · seed {seed} · commit <code>{commit}</code> · \
         <a href=\"../{name}/manifest.json\">manifest</a> · \
         <a href=\"provenance.html#stage-{anchor}\">provenance</a></span></p>\n\
         <p><a href=\"#claims\">{n} claims</a>: {counts}</p>\n\
         <div class=\"recording\" id=\"recording\"><strong>Recording</strong> \
         <a class=\"button open-recording\" data-rrd=\"../{rrd}\" target=\"_blank\" rel=\"noopener\" \
         hidden>Open the recording in the viewer</a>\n<span class=\"viewer-status\">To view it in \
         the browser, serve the site with <code>turret serve</code> (or <code>just serve</code>) \
         and open this page at the address it prints. On the desktop: <code>rerun \
         results/{rrd}</code>. Both need rerun 0.36.3: <code>tools/viewer-setup.sh</code> (or \
         <code>pip install rerun-sdk==0.36.3</code>).</span>\n<br><span class=\"aside\">File: \
         <a href=\"../{rrd}\">{name}.rrd</a> ({size}); it opens on one view per paper figure \
         (its blueprint).</span></div>\n{TOC}\n</div>\n",
        title = esc(s.title),
        profile = esc(&m.profile),
        wall = m.wall_time_s,
        seed = m.seed,
        commit = esc(commit),
        name = esc(s.name),
        anchor = slug(s.name),
        n = ledger.of_stage(s.name).count(),
        counts = counts.join(", "),
        size = size_of(&s.results.map(|(_, d)| d.join(format!("{}.rrd", s.name)))),
    )
}

/// The list of the write-up's sections.
fn contents(sections: &[(String, String)]) -> String {
    if sections.is_empty() {
        return String::new();
    }
    let mut s = String::from("<p class=\"contents\">On this page: ");
    let links: Vec<String> = sections
        .iter()
        .map(|(id, text)| format!("<a href=\"#{id}\">{}</a>", esc(text)))
        .chain([
            "<a href=\"#claims\">Claims</a>".to_string(),
            "<a href=\"#files\">Files</a>".to_string(),
        ])
        .collect();
    s.push_str(&links.join(" · "));
    s.push_str("</p>");
    s
}

/// A figure inline: the SVG (copied into the site), its PNG and SVG files.
fn figure(stage: &str, stem: &str, caption: &str) -> String {
    let src = format!("fig/{stage}/{stem}.svg");
    let alt = if caption.is_empty() { stem } else { caption };
    let caption = if caption.is_empty() {
        String::new()
    } else {
        format!(" {}", esc(caption))
    };
    format!(
        "<figure class=\"fig\" id=\"fig-{id}\"><a href=\"{src}\"><img src=\"{src}\" alt=\"{alt}\"></a>\
         <figcaption><code>{stem}</code>{caption} · <a href=\"../{stage}/{stem}.png\">PNG</a> · \
         <a href=\"../{stage}/{stem}.svg\">SVG</a></figcaption></figure>",
        id = slug(stem),
        src = esc(&src),
        alt = esc(alt),
        stem = esc(stem),
        stage = esc(stage),
    )
}

/// A table's preview with its CSV and parquet links.
fn table(stage: &str, dir: &Path, name: &str) -> anyhow::Result<String> {
    let p = preview::read(dir, name)?;
    let shown = if p.total_rows > p.head.height() {
        format!("first {} of {} rows", p.head.height(), p.total_rows)
    } else {
        format!("all {} rows", p.total_rows)
    };
    Ok(format!(
        "<div class=\"table-preview\" id=\"table-{id}\"><p class=\"table-title\">Table \
         <code>{name}</code> <span class=\"aside\">{shown}, {cols} columns · \
         <a href=\"../{stage}/{name}.csv\">CSV</a> · <a href=\"../{stage}/{name}.parquet\">parquet</a>\
         </span></p>\n{}</div>",
        preview::to_html(&p),
        id = slug(name),
        name = esc(name),
        stage = esc(stage),
        cols = p.head.width(),
    ))
}

/// The sections after the write-up.
fn rest(
    s: &StageInput,
    ledger: &Ledger,
    claims: &BTreeMap<&str, &ClaimResult>,
    outputs: &Outputs,
    placed: &[Embed],
    embed: &mut dyn FnMut(&Embed) -> anyhow::Result<String>,
) -> anyhow::Result<String> {
    let mut html = String::from("<h2 id=\"claims\">Claims of this stage</h2>\n");
    let mut in_ledger = std::collections::BTreeSet::new();
    for row in ledger.of_stage(s.name) {
        let id = ledger.get(row, "claim_id");
        in_ledger.insert(id);
        html.push_str(&claim::block(ledger, row, claims.get(id).copied()));
    }
    // A claim folded into another as one of its readings (`readings_from`)
    // has no ledger row, but links (write-up, readings) still point here.
    for c in claims
        .values()
        .filter(|c| c.stage == s.name && !in_ledger.contains(c.claim_id.as_str()))
    {
        html.push_str(&claim::folded(c));
    }
    let figure_placed = |stem: &str| {
        placed
            .iter()
            .any(|e| matches!(e, Embed::Figure { stem: s, .. } if s == stem))
    };
    let unplaced: Vec<&String> = outputs
        .figures
        .iter()
        .filter(|f| !figure_placed(f))
        .collect();
    if !unplaced.is_empty() {
        html.push_str("<h2 id=\"figures\">Figures</h2>\n");
        for stem in unplaced {
            html.push_str(&embed(&Embed::Figure {
                stem: stem.clone(),
                caption: String::new(),
            })?);
        }
    }
    let unplaced: Vec<&String> = outputs
        .tables
        .iter()
        .filter(|t| !placed.contains(&Embed::Table((*t).clone())))
        .collect();
    if !unplaced.is_empty() {
        html.push_str("<h2 id=\"tables\">Tables</h2>\n");
        for name in unplaced {
            html.push_str(&embed(&Embed::Table(name.clone()))?);
        }
    }
    html.push_str(&files(s, outputs));
    Ok(html)
}

/// Every file of the stage that is not shown above: recording, logs, manifest.
fn files(s: &StageInput, outputs: &Outputs) -> String {
    let dir = s.results.map(|(_, d)| d);
    let mut html = String::from("<h2 id=\"files\">Files</h2>\n<ul class=\"files\">\n");
    let mut names = vec![outputs.recording.clone()];
    names.extend(outputs.others.iter().cloned());
    names.push(crate::manifest::FILE_NAME.to_string());
    for f in names {
        let _ = writeln!(
            html,
            "<li><a href=\"../{stage}/{f}\">{f}</a> <span class=\"aside\">{}</span></li>",
            size_of(&dir.map(|d| d.join(&f))),
            stage = esc(s.name),
            f = esc(&f),
        );
    }
    html.push_str(
        "</ul>\n<p class=\"aside\">Tables and figures also as files: every table as \
                   <code>.csv</code> and <code>.parquet</code>, every figure as <code>.png</code> \
                   and <code>.svg</code>, beside the manifest.</p>\n",
    );
    html
}

fn size_of(path: &Option<std::path::PathBuf>) -> String {
    let Some(bytes) = path
        .as_ref()
        .and_then(|p| std::fs::metadata(p).ok())
        .map(|m| m.len())
    else {
        return String::new();
    };
    match bytes {
        b if b >= 1 << 20 => format!("{:.1} MB", b as f64 / f64::from(1 << 20)),
        b if b >= 1 << 10 => format!("{:.0} kB", b as f64 / f64::from(1 << 10)),
        b => format!("{b} B"),
    }
}
