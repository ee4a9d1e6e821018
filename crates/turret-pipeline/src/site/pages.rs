//! The site's three pages over all stages: the index (summary and the whole
//! ledger, filterable and sortable), the readings, and how the results were
//! made (from the manifests).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use crate::claims::ClaimResult;
use crate::manifest::Manifest;

use super::claim;
use super::html::{badge, claim_href, esc, page_of, slug};
use super::ledger::{Ledger, passes};

/// The ledger columns the index filters on, when the ledger has them.
const FILTERS: [&str; 4] = ["stage", "kind", "status", "class"];

/// Columns the index's table leaves out: the typed copies of the values, the
/// unit and tolerance (shown with the values), and the cause as declared
/// (the filled cause is shown).
const NOT_LISTED: [&str; 5] = [
    "published_value",
    "reproduced_value",
    "unit",
    "tolerance",
    "cause_template",
];

/// The index: what was reproduced, at a glance and claim by claim.
pub fn index(ledger: &Ledger, manifests: &[(Manifest, PathBuf)]) -> String {
    let mut s = String::from("<h1>turret-repro: reproduction report</h1>\n");
    s.push_str(
        "<p>Each page is the project's own account of one group of claims of <em>The Pursuit \
         and Evasion of Drones Attacking an Automated Turret</em> (Biediger, Popov, Becker), \
         with the values this run computed filled in, its figures, table previews and \
         recording. Below: the summary and the whole claim ledger.</p>\n",
    );
    let profiles: Vec<&str> = distinct(manifests.iter().map(|(m, _)| m.profile.as_str()));
    let _ = writeln!(
        s,
        "<p class=\"aside\">{} claims from {} stages, {} profile. Downloads: \
         <a href=\"../claims.csv\">claims.csv</a>, <a href=\"../claims.parquet\">claims.parquet</a>, \
         <a href=\"../readings.csv\">readings.csv</a>, <a href=\"../REPORT.md\">REPORT.md</a>. \
         <a href=\"provenance.html\">How these results were made</a>.</p>",
        ledger.rows.len(),
        manifests.len(),
        esc(&profiles.join(" and "))
    );
    s.push_str("<h2 id=\"summary\">Summary</h2>\n");
    if ledger.has("kind") {
        let outcome = if ledger.has("class") {
            "class"
        } else {
            "status"
        };
        let _ = writeln!(
            s,
            "<p>By kind of claim (a number the paper prints, a finding it states, or a \
             consistency check of this project's own model) and by {outcome}:</p>"
        );
        s.push_str(&crosstab(ledger, "kind", outcome));
    }
    s.push_str("<p>By stage and status:</p>\n");
    s.push_str(&crosstab(ledger, "stage", "status"));
    s.push_str(&open_questions(ledger));
    s.push_str(&ledger_table(ledger));
    s
}

/// Counts by `rows` × `cols`, each count a link to the ledger filtered so.
/// A passing row has no class: it counts under "passes".
fn crosstab(ledger: &Ledger, rows: &str, cols: &str) -> String {
    let counts = ledger.crosstab(rows, cols);
    let col_values = ledger.values(cols);
    let mut s = format!(
        "<table class=\"summary\"><thead><tr><th>{rows}</th>{}<th>all</th></tr></thead><tbody>\n",
        col_values
            .iter()
            .map(|v| format!("<th>{}</th>", header_value(cols, v)))
            .collect::<String>()
    );
    let link = |filter: &[(&str, &str)], n: usize| {
        let hash: Vec<String> = filter
            .iter()
            .map(|(k, v)| format!("{k}={}", filter_value(v)))
            .collect();
        format!("<a href=\"#{}\">{n}</a>", esc(&hash.join("&")))
    };
    for rv in ledger.values(rows) {
        let label = if rows == "stage" {
            format!("<a href=\"{}\">{}</a>", page_of(&rv), esc(&rv))
        } else {
            esc(&rv)
        };
        let _ = write!(s, "<tr><th>{label}</th>");
        let mut total = 0;
        for cv in &col_values {
            let n = counts.get(&(rv.clone(), cv.clone())).copied().unwrap_or(0);
            total += n;
            if n == 0 {
                s.push_str("<td></td>");
            } else {
                let _ = write!(s, "<td>{}</td>", link(&[(rows, &rv), (cols, cv)], n));
            }
        }
        let _ = writeln!(s, "<td>{}</td></tr>", link(&[(rows, &rv)], total));
    }
    s.push_str("</tbody></table>\n");
    s
}

fn header_value(column: &str, v: &str) -> String {
    match (column, v) {
        ("class", "") => "passes".to_string(),
        ("status", st) => badge(st),
        (_, "") => "(none)".to_string(),
        (_, other) => esc(other),
    }
}

/// An empty cell filters as `-` (the select's "none" option).
fn filter_value(v: &str) -> &str {
    if v.is_empty() { "-" } else { v }
}

/// The whole ledger: filters, a count, and one row per claim, each linked to
/// its block on its stage's page.
fn ledger_table(ledger: &Ledger) -> String {
    let mut s = String::from(
        "<h2 id=\"ledger\">Claim ledger</h2>\n<div class=\"filters\" id=\"ledger-filters\">\n",
    );
    for f in FILTERS.iter().filter(|f| ledger.has(f)) {
        let _ = write!(
            s,
            "<label>{f} <select data-filter=\"{f}\"><option value=\"\">all</option>"
        );
        for v in ledger.values(f) {
            let shown = match (*f, v.as_str()) {
                ("class", "") => "none (passes)".to_string(),
                (_, "") => "none".to_string(),
                (_, other) => other.to_string(),
            };
            let _ = write!(
                s,
                "<option value=\"{}\">{}</option>",
                esc(filter_value(&v)),
                esc(&shown)
            );
        }
        s.push_str("</select></label>\n");
    }
    s.push_str(
        "<label>text <input type=\"search\" data-filter=\"text\" placeholder=\"any word\"></label>\n\
         <button type=\"button\" id=\"ledger-reset\">show all</button>\n\
         <span id=\"ledger-count\" class=\"count\"></span>\n</div>\n",
    );
    let columns = listed_columns(ledger);
    s.push_str("<div class=\"table-wrap\"><table id=\"ledger-table\" class=\"ledger\"><thead><tr>");
    for c in &columns {
        let _ = write!(
            s,
            "<th><button type=\"button\" class=\"sort\">{}</button></th>",
            esc(&claim::label(c))
        );
    }
    s.push_str("</tr></thead><tbody>\n");
    for row in &ledger.rows {
        let status = ledger.get(row, "status");
        let mut attrs = String::new();
        for f in FILTERS.iter().filter(|f| ledger.has(f)) {
            let _ = write!(
                attrs,
                " data-{f}=\"{}\"",
                esc(filter_value(ledger.get(row, f)))
            );
        }
        let pass = if passes(status) { "pass" } else { "nopass" };
        let _ = write!(s, "<tr class=\"{pass}\"{attrs}>");
        for c in &columns {
            let _ = write!(s, "{}", ledger_cell(ledger, row, c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table></div>\n");
    s
}

/// Texts the index shows under the statement, not in columns of their own.
const NOTES: [&str; 4] = ["reading", "cause", "evidence", "known_deviation"];

/// Columns the index shows inside another's cell: the class under the
/// status, where the published value comes from under the published value.
const FOLDED: [&str; 2] = ["class", "published_source"];

/// The index table's columns: the claim, whatever the ledger adds (kind,
/// class, ...) in its order, with the long notes folded into the statement.
fn listed_columns(ledger: &Ledger) -> Vec<&str> {
    let listed = |c: &&str| {
        !NOT_LISTED.contains(c) && !NOTES.contains(c) && !FOLDED.contains(c) && *c != "stage"
    };
    let mut columns: Vec<&str> = FIRST
        .into_iter()
        .filter(|c| ledger.has(c))
        .filter(listed)
        .collect();
    columns.extend(
        ledger
            .columns
            .iter()
            .map(String::as_str)
            .filter(|c| !FIRST.contains(c))
            .filter(listed),
    );
    columns
}

/// The index table's leading columns, in reading order; the rest follow in
/// the ledger's order.
const FIRST: [&str; 6] = [
    "claim_id",
    "kind",
    "statement",
    "published",
    "reproduced",
    "status",
];

/// The claims the run could not explain (class `unexplained`), listed first:
/// they are the report's open questions.
fn open_questions(ledger: &Ledger) -> String {
    let open: Vec<&Vec<String>> = ledger
        .rows
        .iter()
        .filter(|r| ledger.get(r, "class") == "unexplained")
        .collect();
    if open.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "<h3 id=\"open-questions\">Open questions: {} claim(s) that do not pass for a reason \
         not yet shown</h3>\n<ul class=\"open\">\n",
        open.len()
    );
    for r in open {
        let id = ledger.get(r, "claim_id");
        let _ = writeln!(
            s,
            "<li><a href=\"{}\"><code>{}</code></a> {}: {}</li>",
            esc(&claim_href(ledger.get(r, "stage"), id)),
            esc(id),
            badge(ledger.get(r, "status")),
            esc(ledger.get(r, "statement"))
        );
    }
    s.push_str("</ul>\n");
    s
}

/// One cell of the index table; the claim cell sorts by the whole id.
fn ledger_cell(ledger: &Ledger, row: &[String], column: &str) -> String {
    let v = ledger.get(row, column);
    let stage = ledger.get(row, "stage");
    let cell = match column {
        "claim_id" => {
            let local = v.strip_prefix(&format!("{stage}/")).unwrap_or(v);
            return format!(
                "<td class=\"c-claim-id\" data-sort=\"{id}\"><a href=\"{}\" title=\"{id}\"><code>{}</code></a>\
                 <br><a class=\"aside\" href=\"{}\">{}</a></td>",
                esc(&claim_href(stage, v)),
                esc(local),
                page_of(stage),
                esc(stage),
                id = esc(v),
            );
        }
        "statement" => {
            let mut cell = esc(v);
            for note in NOTES {
                let text = ledger.get(row, note);
                if !text.is_empty() {
                    let text = if note == "evidence" {
                        claim::evidence_links(text)
                    } else {
                        esc(text)
                    };
                    let _ = write!(
                        cell,
                        "<span class=\"note\"><span class=\"label\">{}:</span> {text}</span>",
                        esc(&claim::label(note)),
                    );
                }
            }
            cell
        }
        "status" => match ledger.get(row, "class") {
            "" => badge(v),
            class => format!(
                "{}<br><span class=\"class\">{}</span>",
                badge(v),
                esc(class)
            ),
        },
        "published" => {
            let shown = match ledger.get(row, "tolerance") {
                "" => esc(v),
                tol => esc(&format!("{v} ± {tol} {}", ledger.get(row, "unit"))),
            };
            match ledger.get(row, "published_source") {
                "" | "paper" => shown,
                source => format!(
                    "{shown}<br><span class=\"aside\">({} here)</span>",
                    esc(source)
                ),
            }
        }
        "reproduced" if !ledger.get(row, "tolerance").is_empty() => {
            esc(format!("{v} {}", ledger.get(row, "unit")).trim())
        }
        _ => esc(v),
    };
    format!("<td class=\"c-{}\">{cell}</td>", slug(column))
}

/// Every reading-dependent claim under each reading tried.
pub fn readings(claims: &BTreeMap<&str, &ClaimResult>) -> String {
    let mut s = String::from(
        "<h1>Readings</h1>\n<p>Where the paper's words admit more than one reading, the claim is \
         judged under each, and its verdict rests on the one the project chose (marked). \
         A claim that passes only under the chosen reading has status \
         <code>reproduced-under-reading</code> or <code>holds-under-reading</code>. \
         Download: <a href=\"../readings.csv\">readings.csv</a>, \
         <a href=\"../readings.parquet\">readings.parquet</a>.</p>\n",
    );
    let with: Vec<&&ClaimResult> = claims.values().filter(|c| !c.readings.is_empty()).collect();
    if with.is_empty() {
        s.push_str("<p>No claim of this run depends on a reading.</p>\n");
        return s;
    }
    let mut by_stage: BTreeMap<&str, Vec<&ClaimResult>> = BTreeMap::new();
    for c in with {
        by_stage.entry(c.stage.as_str()).or_default().push(c);
    }
    for (stage, list) in by_stage {
        let _ = writeln!(
            s,
            "<h2 id=\"stage-{}\"><a href=\"{}\">{}</a></h2>",
            slug(stage),
            page_of(stage),
            esc(stage)
        );
        for c in list {
            let _ = writeln!(
                s,
                "<p class=\"statement\"><a href=\"{}\"><code>{}</code></a> {}: {}</p>",
                esc(&claim_href(&c.stage, &c.claim_id)),
                esc(&c.claim_id),
                badge(c.status.as_str()),
                esc(&c.statement)
            );
            s.push_str(&claim::readings_table(c, false));
        }
    }
    s
}

/// How the results were made: per stage, from its manifest.
pub fn provenance(manifests: &[(Manifest, PathBuf)]) -> String {
    let mut s = String::from(
        "<h1>How these results were made</h1>\n<p>From each stage's <code>manifest.json</code>: \
         the profile, the commit and tool version that computed it, the hash of its parameters \
         (a stage whose parameters and source are unchanged is skipped on the next run), its \
         seed and its wall time.</p>\n",
    );
    let commits = distinct(manifests.iter().map(|(m, _)| m.git_commit.as_str()));
    let tools = distinct(manifests.iter().map(|(m, _)| m.tool_version.as_str()));
    let wall: f64 = manifests.iter().map(|(m, _)| m.wall_time_s).sum();
    let _ = writeln!(
        s,
        "<p>{} stages; {} commit(s): {}; {} tool version(s): {}; wall time of the stages \
         {wall:.1} s in all.</p>",
        manifests.len(),
        commits.len(),
        code_list(&commits),
        tools.len(),
        code_list(&tools)
    );
    s.push_str(
        "<div class=\"table-wrap\"><table class=\"provenance\"><thead><tr><th>stage</th>\
         <th>profile</th><th>commit</th><th>tool version</th><th>params hash</th><th>seed</th>\
         <th>wall time (s)</th><th>shards</th><th>files</th></tr></thead><tbody>\n",
    );
    for (m, _) in manifests {
        let _ = writeln!(
            s,
            "<tr id=\"stage-{anchor}\"><td><a href=\"{page}\">{stage}</a></td><td>{profile}</td>\
             <td><code>{commit}</code></td><td><code>{tool}</code></td><td><code>{hash}</code></td>\
             <td>{seed}</td><td>{wall:.2}</td><td>{shards}</td><td>{files} \
             (<a href=\"../{stage}/manifest.json\">manifest</a>)</td></tr>",
            anchor = slug(&m.stage),
            page = page_of(&m.stage),
            stage = esc(&m.stage),
            profile = esc(&m.profile),
            commit = esc(&m.git_commit),
            tool = esc(&m.tool_version),
            hash = esc(&m.params_hash),
            seed = m.seed,
            wall = m.wall_time_s,
            shards = m
                .merged_from_shards
                .map_or("-".to_string(), |n| format!("merged from {n}")),
            files = m.files.len(),
        );
    }
    s.push_str("</tbody></table></div>\n<h2 id=\"params\">Parameters</h2>\n");
    for (m, _) in manifests {
        let json = serde_json::to_string_pretty(&m.params).unwrap_or_default();
        let _ = writeln!(
            s,
            "<details><summary><code>{}</code> ({} profile)</summary><pre>{}</pre></details>",
            esc(&m.stage),
            esc(&m.profile),
            esc(&json)
        );
    }
    s
}

fn distinct<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = Vec::new();
    for i in items {
        if !v.contains(&i) {
            v.push(i);
        }
    }
    v
}

fn code_list(items: &[&str]) -> String {
    items
        .iter()
        .map(|i| format!("<code>{}</code>", esc(i)))
        .collect::<Vec<_>>()
        .join(", ")
}
