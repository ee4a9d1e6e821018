//! The site over a hand-made results dir: what each page shows, that every
//! link of every page resolves (an HTML scan independent of the browser
//! test), and that a write-up naming what the run did not write fails.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use polars::prelude::*;

use super::*;
use crate::claims::{ClaimSpec, Kind, Published, Reproduced, judge};
use crate::config::Profile;

const STAGE: &str = "alpha";

/// A results dir with one stage `alpha`: two claims (one with readings), a
/// table `t`, a figure `fig-a`, a recording, and its write-up.
struct Fixture {
    dir: tempfile::TempDir,
    manifest: Manifest,
}

impl Fixture {
    fn new(writeup: &str) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let f = Fixture {
            manifest: manifest(),
            dir,
        };
        let stage_dir = f.stage_dir();
        std::fs::create_dir_all(&stage_dir).unwrap();
        std::fs::create_dir_all(f.paths().paper()).unwrap();
        let mut t = df!(
            "n" => (0..20).collect::<Vec<i64>>(),
            "x" => (0..20).map(|i| f64::from(i) * 0.5).collect::<Vec<_>>(),
        )
        .unwrap();
        crate::tables::write_table(&stage_dir, "t", &mut t).unwrap();
        std::fs::write(
            stage_dir.join("fig-a.svg"),
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20\" height=\"10\"></svg>",
        )
        .unwrap();
        std::fs::write(stage_dir.join("fig-a.png"), b"png").unwrap();
        std::fs::write(stage_dir.join(format!("{STAGE}.rrd")), b"rrd").unwrap();
        f.manifest.write(&stage_dir).unwrap();
        f.set_writeup(writeup);
        f
    }

    fn paths(&self) -> Paths {
        Paths {
            root: self.dir.path().to_path_buf(),
            out: self.dir.path().join("results"),
        }
    }

    fn stage_dir(&self) -> PathBuf {
        self.paths().stage_dir(STAGE)
    }

    fn set_writeup(&self, text: &str) {
        std::fs::write(self.paths().paper().join(format!("{STAGE}.md")), text).unwrap();
    }

    /// Renders the site with `ledger` (default: the manifest's claims).
    fn render_with(&self, ledger: Option<DataFrame>) -> anyhow::Result<PathBuf> {
        let dest = self.paths().out.join(DIR);
        let _ = std::fs::remove_dir_all(&dest);
        let manifests = vec![(self.manifest.clone(), self.stage_dir())];
        let mut ledger =
            ledger.unwrap_or_else(|| crate::check::ledger_frame(&self.manifest.claims).unwrap());
        // The files the runner installs beside the site, which it links.
        let out = self.paths().out;
        crate::tables::write_table(&out, "claims", &mut ledger).unwrap();
        let mut readings = crate::check::readings_frame(&self.manifest.claims).unwrap();
        crate::tables::write_table(&out, "readings", &mut readings).unwrap();
        std::fs::write(out.join("REPORT.md"), "# report\n").unwrap();
        let stages = [
            StageName {
                name: STAGE,
                title: "a test stage",
            },
            StageName {
                name: "beta",
                title: "a stage without results",
            },
        ];
        let src = crate::check::run_sources(&out).unwrap();
        let writeups = crate::writeup::read_all(&self.paths(), stages.iter().map(|s| s.name), &src);
        render(
            &self.paths(),
            &stages,
            &manifests,
            &ledger,
            &writeups,
            &dest,
        )?;
        Ok(dest)
    }

    fn render(&self) -> anyhow::Result<PathBuf> {
        self.render_with(None)
    }
}

fn manifest() -> Manifest {
    let number = ClaimSpec {
        statement: "gamma_max is the root of tan g = g".into(),
        unit: "rad".into(),
        paper_ref: "II-A".into(),
        ..ClaimSpec::new("x", Published::Number(4.49), Some(0.005), Kind::PaperValue)
    };
    let finding = ClaimSpec {
        statement: "the <tangent> beats the dive".into(),
        paper_ref: "II-A".into(),
        ..ClaimSpec::new(
            "y",
            Published::Text("holds".into()),
            None,
            Kind::PaperFinding,
        )
    };
    let claims = vec![
        judge(STAGE, &number, Profile::Quick, &Reproduced::Value(4.4934)).unwrap(),
        judge(
            STAGE,
            &finding,
            Profile::Quick,
            &Reproduced::holds(true, "by 0.3 v").under_reading(
                "free leg",
                [(
                    "literal: fixed leg",
                    Reproduced::holds(false, "short by 0.1 v"),
                )],
            ),
        )
        .unwrap(),
    ];
    Manifest {
        stage: STAGE.into(),
        title: "a test stage".into(),
        profile: "quick".into(),
        params_hash: "0123abcd".into(),
        params: serde_json::json!({ "v": 1.0 }),
        git_commit: "c0ffee".into(),
        tool_version: "0.1.0+src.test".into(),
        seed: 7,
        wall_time_s: 1.25,
        files: ["t.parquet", "t.csv", "fig-a.png", "fig-a.svg", "alpha.rrd"]
            .map(String::from)
            .to_vec(),
        claims,
        merged_from_shards: None,
    }
}

const WRITEUP: &str = "# Alpha (Sec. II-A)\n\n## Model\n\nThe root is {{alpha/x}}; the finding \
{{alpha/y}}; an unknown one {{alpha/zz}}.\n\nThe table `t` holds it ([as CSV](alpha/t.csv)).\n\n\
## Outputs\n\nFigure `fig-a` shows it; `fig-a` again.\n\n## Outputs\n\n![The regions](alpha/fig-a.svg)\n";

fn read(dest: &Path, page: &str) -> String {
    std::fs::read_to_string(dest.join(page)).unwrap()
}

#[test]
fn a_stage_page_shows_values_figures_tables_claims_and_readings() {
    let f = Fixture::new(WRITEUP);
    let dest = f.render().unwrap();
    let page = read(&dest, "alpha.html");
    // values filled in and linked to the claim's block
    assert!(
        page.contains("href=\"alpha.html#claim-x\"")
            && page.contains("<strong>4.4934 rad</strong>"),
        "{page}"
    );
    assert!(
        page.contains("has no result in this run"),
        "unknown placeholder flagged"
    );
    // the figure once, after the block that first names it, with its caption from the image
    assert_eq!(page.matches("id=\"fig-fig-a\"").count(), 1);
    let fig_at = page.find("id=\"fig-fig-a\"").unwrap();
    assert!(fig_at > page.find("Figure <a class=\"ref\"").unwrap());
    assert!(dest.join("fig/alpha/fig-a.svg").is_file(), "figure copied");
    // the table previewed once, after the paragraph naming it, with its files
    assert_eq!(page.matches("id=\"table-t\"").count(), 1);
    assert!(page.contains("first 8 of 20 rows, 2 columns"), "{page}");
    assert!(
        page.contains("href=\"../alpha/t.csv\"") && page.contains("href=\"../alpha/t.parquet\"")
    );
    assert!(
        page.contains("href=\"alpha.html#table-t\""),
        "the CSV link goes to the preview"
    );
    // claims with their readings, escaped
    assert!(page.contains("id=\"claim-y\"") && page.contains("the &lt;tangent&gt; beats"));
    assert!(page.contains("literal: fixed leg") && page.contains("the verdict's reading"));
    // the recording, and how to open it
    assert!(page.contains("data-rrd=\"../alpha/alpha.rrd\"") && page.contains("rerun-sdk==0.36.3"));
    // headings have ids, repeated ones made unique, and the sections are listed
    assert!(page.contains("<h2 id=\"outputs\">") && page.contains("<h2 id=\"outputs-2\">"));
    assert!(
        page.contains("On this page: <a href=\"#model\">Model</a>"),
        "{page}"
    );
    // a stage without results still has a page that says so
    assert!(read(&dest, "beta.html").contains("has no results in this run"));
}

#[test]
fn the_index_lists_every_claim_linked_to_its_block() {
    let f = Fixture::new(WRITEUP);
    let dest = f.render().unwrap();
    let index = read(&dest, "index.html");
    for id in ["x", "y"] {
        assert!(
            index.contains(&format!("href=\"alpha.html#claim-{id}\"")),
            "{id}"
        );
    }
    assert_eq!(index.matches("<tr class=\"pass\"").count(), 2);
    assert!(index.contains("data-filter=\"stage\"") && index.contains("data-filter=\"status\""));
    assert!(index.contains("data-filter=\"kind\"") && index.contains("data-filter=\"class\""));
    // the summary by kind and class: both claims pass
    assert!(
        index.contains("href=\"#kind=paper-value&amp;class=-\">1</a>"),
        "{index}"
    );
    // summary by stage and status, each count a filter link
    assert!(
        index.contains("href=\"#stage=alpha&amp;status=reproduced\">1</a>"),
        "{index}"
    );
    let readings = read(&dest, "readings.html");
    assert!(
        readings.contains("literal: fixed leg") && readings.contains("href=\"alpha.html#claim-y\"")
    );
    let provenance = read(&dest, "provenance.html");
    for fact in [
        "c0ffee",
        "0.1.0+src.test",
        "0123abcd",
        "1.25",
        "&quot;v&quot;: 1.0",
    ] {
        assert!(provenance.contains(fact), "{fact} missing from provenance");
    }
}

#[test]
fn kind_class_cause_and_evidence_are_shown_summarised_and_filtered() {
    let f = Fixture::new(WRITEUP);
    let mut ledger = crate::check::ledger_frame(&f.manifest.claims).unwrap();
    ledger
        .with_column(Column::new("kind".into(), ["paper-value", "paper-finding"]))
        .unwrap();
    ledger
        .with_column(Column::new("class".into(), [None, Some("model-dependent")]))
        .unwrap();
    ledger
        .with_column(Column::new(
            "cause".into(),
            [None, Some("the literal reading falls short by 0.1 v")],
        ))
        .unwrap();
    ledger
        .with_column(Column::new(
            "evidence".into(),
            [None, Some("alpha/t:x; readings:alpha/y")],
        ))
        .unwrap();
    let dest = f.render_with(Some(ledger)).unwrap();
    let index = read(&dest, "index.html");
    assert!(index.contains("data-filter=\"kind\"") && index.contains("data-filter=\"class\""));
    assert!(
        index.contains("<th>kind</th>") && index.contains("<th>passes</th>"),
        "{index}"
    );
    assert!(index.contains("href=\"#kind=paper-finding&amp;class=model-dependent\">1</a>"));
    assert!(
        index.contains("href=\"#kind=paper-value&amp;class=-\">1</a>"),
        "a pass filters as class -"
    );
    assert!(index.contains("falls short by 0.1 v"));
    let page = read(&dest, "alpha.html");
    assert!(
        page.contains("<dt>class</dt><dd>model-dependent</dd>"),
        "{page}"
    );
    assert!(
        page.contains("href=\"alpha.html#table-t\"><code>alpha/t:x</code>"),
        "{page}"
    );
    assert!(page.contains("href=\"alpha.html#claim-y\"><code>readings:alpha/y</code>"));
    assert_links_resolve(&dest);
}

#[test]
fn every_link_of_every_page_resolves() {
    let f = Fixture::new(WRITEUP);
    let dest = f.render().unwrap();
    assert_links_resolve(&dest);
}

#[test]
fn a_writeup_naming_a_figure_the_stage_did_not_write_fails_naming_both() {
    let f = Fixture::new("# A\n\nSee `fig-nope` and `fig-a`.\n");
    let err = format!("{:#}", f.render().unwrap_err());
    assert!(
        err.contains("paper/alpha.md")
            && err.contains("`fig-nope`")
            && err.contains("its figures: fig-a"),
        "{err}"
    );
}

#[test]
fn a_writeup_linking_a_file_the_run_did_not_write_fails() {
    let f = Fixture::new("# A\n\nThe [missing table](alpha/nope.csv) and ![x](alpha/fig-b.svg).\n");
    let err = format!("{:#}", f.render().unwrap_err());
    assert!(
        err.contains("`alpha/nope.csv`") && err.contains("`alpha/fig-b.svg`"),
        "{err}"
    );
    assert!(err.contains("paper/alpha.md"), "{err}");
}

#[test]
fn a_missing_recording_fails_naming_it() {
    let f = Fixture::new(WRITEUP);
    std::fs::remove_file(f.stage_dir().join("alpha.rrd")).unwrap();
    let err = format!("{:#}", f.render().unwrap_err());
    assert!(
        err.contains("its recording") && err.contains("alpha.rrd"),
        "{err}"
    );
}

/// Every `href` and `src` of every page that is not external names a file
/// that exists, and its `#fragment` an id of that page (or, on the index, a
/// ledger filter `key=value`).
fn assert_links_resolve(site: &Path) {
    let pages: Vec<PathBuf> = std::fs::read_dir(site)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "html"))
        .collect();
    assert!(pages.len() >= 5, "{pages:?}");
    let mut checked = 0;
    for page in &pages {
        let html = std::fs::read_to_string(page).unwrap();
        for target in attributes(&html, "href")
            .into_iter()
            .chain(attributes(&html, "src"))
        {
            if target.contains("://") || target.starts_with("data:") {
                continue;
            }
            let (file, frag) = target.split_once('#').unwrap_or((&target, ""));
            let file = if file.is_empty() {
                page.clone()
            } else {
                page.parent().unwrap().join(file)
            };
            assert!(file.exists(), "{}: {target} does not exist", page.display());
            if !frag.is_empty() && !frag.contains('=') {
                let text = std::fs::read_to_string(&file).unwrap();
                assert!(
                    ids(&text).contains(frag),
                    "{}: {target}: no id `{frag}`",
                    page.display()
                );
            }
            checked += 1;
        }
        let all: Vec<String> = attributes(&html, "id");
        let unique: BTreeSet<&String> = all.iter().collect();
        assert_eq!(all.len(), unique.len(), "{}: repeated ids", page.display());
    }
    assert!(checked > 20, "only {checked} links checked");
}

fn ids(html: &str) -> BTreeSet<String> {
    attributes(html, "id").into_iter().collect()
}

/// The values of `name="..."` in `html`, unescaped.
fn attributes(html: &str, name: &str) -> Vec<String> {
    let key = format!(" {name}=\"");
    html.match_indices(&key)
        .filter_map(|(i, _)| {
            let rest = &html[i + key.len()..];
            rest.find('"').map(|end| rest[..end].replace("&amp;", "&"))
        })
        .collect()
}

/// A claim of the stage folded into another as a reading (`readings_from`)
/// has no ledger row; its page still carries its anchor, which write-ups
/// and the readings page link to.
#[test]
fn a_claim_folded_into_another_keeps_its_anchor() {
    let f = Fixture::new(WRITEUP);
    let mut kept = f.manifest.claims.clone();
    let folded = kept.pop().unwrap();
    let ledger = crate::check::ledger_frame(&kept).unwrap();
    let dest = f.render_with(Some(ledger)).unwrap();
    let page = read(&dest, &super::html::page_of(STAGE));
    let anchor = format!("id=\"{}\"", super::html::claim_anchor(&folded.claim_id));
    assert_eq!(page.matches(&anchor).count(), 1, "{page}");
    assert!(page.contains("readings_from"), "{page}");
}
