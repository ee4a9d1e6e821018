//! `results/site/`: the report as a static website a reviewer opens in a
//! browser, offline (no network, no CDN; one small script of its own).
//!
//! - `index.html`: the summary and the whole claim ledger, filterable by
//!   stage, kind, status and class (those the ledger has) and sortable;
//! - `<stage>.html`: the stage's write-up (`paper/<stage>.md`) rendered by
//!   [`markdown`], with the values of this run, its figures inline (SVG,
//!   copied into `fig/<stage>/`), a preview of each table, each claim with its
//!   readings, and its recording (opened in the browser by `turret serve`);
//! - `readings.html` and `provenance.html`.
//!
//! Data files (CSV, parquet, recordings, manifests) are linked where they
//! are, beside the site (`../<stage>/...`), not copied. The site is rendered
//! into a staging dir and installed by the runner with the ledger, so a
//! failure (a write-up naming a figure the run did not write, a missing
//! recording) leaves the previous site in place. Like the rest of the
//! framework, it knows no stage by name.

mod claim;
mod html;
mod ledger;
pub mod markdown;
mod pages;
mod preview;
mod stage_page;
#[cfg(test)]
mod tests;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use polars::prelude::DataFrame;

use crate::claims::ClaimResult;
use crate::manifest::Manifest;
use crate::paths::Paths;
use crate::prepared::DynStage;

use html::{NavItem, page, page_of};
use ledger::Ledger;
use stage_page::StageInput;

/// The site's folder under the results dir.
pub const DIR: &str = "site";

const CSS: &str = include_str!("assets/site.css");
const JS: &str = include_str!("assets/site.js");

/// A stage as the site lists it: its name and title, in the registry's order.
pub struct StageName<'a> {
    pub name: &'a str,
    pub title: &'a str,
}

/// The registry's stages, for [`render`].
pub fn stage_names<'a>(registry: &[&'a dyn DynStage]) -> Vec<StageName<'a>> {
    registry
        .iter()
        .map(|s| StageName {
            name: s.name(),
            title: s.title(),
        })
        .collect()
}

/// Writes the whole site into `dest` (a fresh dir, created here), one page
/// per stage of `stages`; `ledger` is the frame of `claims.parquet`. Fails,
/// naming each, when a write-up names a figure, table or file the run did
/// not write, or a stage's recording is missing.
pub fn render(
    paths: &Paths,
    stages: &[StageName],
    manifests: &[(Manifest, PathBuf)],
    ledger: &DataFrame,
    writeups: &BTreeMap<&str, crate::writeup::Writeup>,
    dest: &Path,
) -> anyhow::Result<()> {
    let ledger = Ledger::from_frame(ledger);
    let claims: BTreeMap<&str, &ClaimResult> = manifests
        .iter()
        .flat_map(|(m, _)| m.claims.iter())
        .map(|c| (c.claim_id.as_str(), c))
        .collect();
    let nav = nav(stages);
    let write = |name: &str, title: &str, body: &str| {
        let p = dest.join(name);
        std::fs::write(&p, page(title, &nav, name, body))
            .with_context(|| format!("writing {}", p.display()))
    };
    std::fs::create_dir_all(dest.join("assets"))
        .with_context(|| format!("creating {}", dest.display()))?;
    std::fs::write(dest.join("assets/site.css"), CSS).context("writing the site's stylesheet")?;
    std::fs::write(dest.join("assets/site.js"), JS).context("writing the site's script")?;

    let mut problems = Vec::new();
    for stage in stages {
        let name = stage.name;
        let results = manifests
            .iter()
            .find(|(m, _)| m.stage == name)
            .map(|(m, d)| (m, d.as_path()));
        let input = StageInput {
            name,
            title: stage.title,
            writeup: writeups
                .get(name)
                .map(|w| (w.path.as_path(), w.text.clone())),
            results,
        };
        let (body, found) = stage_page::render(&input, &paths.out, &ledger, &claims)?;
        problems.extend(found);
        if let Some((m, dir)) = results {
            copy_figures(m, dir, &dest.join("fig").join(name))?;
        }
        write(&page_of(name), &format!("{name}: {}", stage.title), &body)?;
    }
    if !problems.is_empty() {
        bail!("the report's site was not written: {}", problems.join("; "));
    }
    write(
        "index.html",
        "turret-repro: reproduction report",
        &pages::index(&ledger, manifests),
    )?;
    write(
        "readings.html",
        "turret-repro: readings",
        &pages::readings(&claims),
    )?;
    write(
        "provenance.html",
        "turret-repro: how the results were made",
        &pages::provenance(manifests),
    )?;
    Ok(())
}

/// Index, one entry per stage, readings, provenance.
fn nav(stages: &[StageName]) -> Vec<NavItem> {
    let mut nav = vec![NavItem {
        href: "index.html".into(),
        label: "Summary and ledger".into(),
    }];
    nav.extend(stages.iter().map(|s| NavItem {
        href: page_of(s.name),
        label: s.name.into(),
    }));
    for (href, label) in [
        ("readings.html", "Readings"),
        ("provenance.html", "Provenance"),
    ] {
        nav.push(NavItem {
            href: href.into(),
            label: label.into(),
        });
    }
    nav
}

/// Copies the stage's SVG figures into the site, which shows them inline.
fn copy_figures(m: &Manifest, dir: &Path, to: &Path) -> anyhow::Result<()> {
    let svgs: Vec<&String> = m
        .files
        .iter()
        .filter(|f| f.starts_with("fig-") && f.ends_with(".svg"))
        .collect();
    if svgs.is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    // A missing file is reported by its page, with the stage's other problems.
    for f in svgs.into_iter().filter(|f| dir.join(f).is_file()) {
        std::fs::copy(dir.join(f), to.join(f))
            .with_context(|| format!("copying {} into the site", dir.join(f).display()))?;
    }
    Ok(())
}
