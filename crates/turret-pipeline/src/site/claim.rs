//! How a claim looks on the site: the value a write-up's `{{stage/claim}}`
//! placeholder becomes, and the claim's own block on its stage's page (its
//! ledger row, with the readings of a reading-dependent claim under it).

use crate::claims::ClaimResult;

use super::html::{badge, claim_anchor, claim_href, esc};
use super::ledger::Ledger;

/// The inline value of a placeholder: the reproduced value (or verdict),
/// linked to the claim's block, with its status and what it is compared with.
pub fn inline_value(id: &str, claim: Option<&ClaimResult>) -> String {
    let Some(c) = claim else {
        return format!(
            "<span class=\"missing\">(claim <code>{}</code> has no result in this run)</span>",
            esc(id)
        );
    };
    let href = claim_href(&c.stage, &c.claim_id);
    let status = c.status.as_str();
    let mut s = match c.tolerance {
        Some(t) => format!(
            "<a class=\"claim-ref\" href=\"{href}\" title=\"{}\"><strong>{}</strong></a> {} \
             <span class=\"aside\">(published {} ± {t} {})</span>",
            esc(&c.statement),
            esc(format!("{} {}", c.reproduced, c.unit).trim()),
            badge(status),
            esc(&c.published),
            esc(&c.unit),
        ),
        None => format!(
            "<a class=\"claim-ref st-text st-{}\" href=\"{href}\" title=\"{}\"><strong>{}</strong></a> \
             <span class=\"aside\">({})</span>",
            super::html::slug(status),
            esc(&c.statement),
            esc(status),
            esc(&c.reproduced),
        ),
    };
    if !c.reading.is_empty() {
        s.push_str(&format!(
            " <span class=\"aside\">under reading <em>{}</em></span>",
            esc(&c.reading)
        ));
    }
    s
}

/// Ledger columns the block shows in its own way, or not at all (the cause
/// as declared, before the run filled it).
const SHOWN_APART: [&str; 12] = [
    "evidence",
    "cause_template",
    "claim_id",
    "stage",
    "statement",
    "status",
    "published",
    "reproduced",
    "unit",
    "tolerance",
    "published_value",
    "reproduced_value",
];

/// A claim's block on its stage's page: statement, status, published and
/// reproduced values, every other non-empty ledger column, then the readings.
pub fn block(ledger: &Ledger, row: &[String], claim: Option<&ClaimResult>) -> String {
    let id = ledger.get(row, "claim_id");
    let status = ledger.get(row, "status");
    let unit = ledger.get(row, "unit");
    let tolerance = ledger.get(row, "tolerance");
    let with_unit = |v: &str| esc(format!("{v} {unit}").trim());
    let published = if tolerance.is_empty() {
        esc(ledger.get(row, "published"))
    } else {
        with_unit(&format!("{} ± {tolerance}", ledger.get(row, "published")))
    };
    let reproduced = if tolerance.is_empty() {
        esc(ledger.get(row, "reproduced"))
    } else {
        with_unit(ledger.get(row, "reproduced"))
    };
    let mut s = format!(
        "<section class=\"claim st-edge-{}\" id=\"{}\">\n<h3><code>{}</code> {}</h3>\n\
         <p class=\"statement\">{}</p>\n<dl>\n<dt>published</dt><dd>{published}</dd>\n\
         <dt>reproduced</dt><dd>{reproduced}</dd>\n",
        super::html::slug(status),
        claim_anchor(id),
        esc(id),
        badge(status),
        esc(ledger.get(row, "statement")),
    );
    for (col, value) in ledger.columns.iter().zip(row) {
        // Where the published value comes from is news only when it is ours.
        let obvious = col == "published_source" && value == "paper";
        if SHOWN_APART.contains(&col.as_str()) || value.is_empty() || obvious {
            continue;
        }
        s.push_str(&format!(
            "<dt>{}</dt><dd>{}</dd>\n",
            esc(&label(col)),
            esc(value)
        ));
    }
    let evidence = ledger.get(row, "evidence");
    if !evidence.is_empty() {
        s.push_str(&format!(
            "<dt>evidence</dt><dd>{}</dd>\n",
            evidence_links(evidence)
        ));
    }
    s.push_str("</dl>\n");
    if let Some(c) = claim.filter(|c| !c.readings.is_empty()) {
        s.push_str(&readings_table(c, false));
    }
    s.push_str("</section>\n");
    s
}

/// The readings of one claim as a table; `with_claim` adds the claim's id
/// (linked to its block) as the first column, for the readings page.
pub fn readings_table(c: &ClaimResult, with_claim: bool) -> String {
    let mut s = String::from("<table class=\"readings\"><thead><tr>");
    if with_claim {
        s.push_str("<th>claim</th>");
    }
    s.push_str("<th>reading</th><th>reproduced</th><th>status</th></tr></thead><tbody>\n");
    for (i, r) in c.readings.iter().enumerate() {
        s.push_str("<tr>");
        if with_claim {
            s.push_str(&if i == 0 {
                format!(
                    "<td rowspan=\"{}\"><a href=\"{}\"><code>{}</code></a></td>",
                    c.readings.len(),
                    claim_href(&c.stage, &c.claim_id),
                    esc(&c.claim_id)
                )
            } else {
                String::new()
            });
        }
        let chosen = if r.chosen {
            " <span class=\"chosen\">the verdict's reading</span>"
        } else {
            ""
        };
        let shown = if c.tolerance.is_some() {
            format!("{} {}", r.reproduced, c.unit).trim().to_string()
        } else {
            r.reproduced.clone()
        };
        s.push_str(&format!(
            "<td>{}{chosen}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&r.reading),
            esc(&shown),
            badge(r.status.as_str())
        ));
    }
    s.push_str("</tbody></table>\n");
    s
}

/// The ledger's `evidence` (items joined by `; `, each `stage/table:column`
/// or `readings:stage/claim`), each item linked to the table's preview or to
/// the claim whose readings it names; anything else is shown as it is.
pub fn evidence_links(evidence: &str) -> String {
    evidence
        .split("; ")
        .map(|item| {
            let href = match item.strip_prefix("readings:") {
                Some(claim) => claim
                    .split_once('/')
                    .map(|(stage, _)| claim_href(stage, claim)),
                None => item
                    .split_once('/')
                    .and_then(|(stage, rest)| Some((stage, rest.split_once(':')?.0)))
                    .map(|(stage, table)| {
                        format!(
                            "{}#table-{}",
                            super::html::page_of(stage),
                            super::html::slug(table)
                        )
                    }),
            };
            match href {
                Some(h) => format!("<a href=\"{}\"><code>{}</code></a>", esc(&h), esc(item)),
                None => esc(item),
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A column name as a label (`known_deviation` -> `known deviation`).
pub fn label(column: &str) -> String {
    match column {
        "paper_ref" => "paper".to_string(),
        other => other.replace('_', " "),
    }
}

/// The anchor and statement of a claim the ledger judges as a reading of
/// another claim (`readings_from`), pointing to the readings page.
pub fn folded(c: &ClaimResult) -> String {
    format!(
        "<section class=\"claim\" id=\"{}\">\n<h3><code>{}</code> {}</h3>\n\
         <p class=\"statement\">{}</p>\n<p>Judged in the ledger as a reading of another \
         claim (its <code>readings_from</code>): see <a href=\"readings.html\">readings</a>.</p>\n\
         </section>\n",
        claim_anchor(&c.claim_id),
        esc(&c.claim_id),
        badge(c.status.as_str()),
        esc(&c.statement),
    )
}
