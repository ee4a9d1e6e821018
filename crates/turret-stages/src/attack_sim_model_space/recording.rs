//! The recording: on a `setting` timeline, each setting's Fig. 9 curves (max
//! start distance against xi, direct in one view, indirect in the other, one
//! strip per formation) beside a text panel with its factor values and
//! verdicts; the shares and the effects as a static summary.
//!
//! The 2D views are image-like (y points down), so distances are logged
//! negated: higher on screen is a longer max start distance. x is xi in
//! percent.

use rerun::blueprint::{Horizontal, Spatial2DView, Tabs, TextDocumentView, Vertical};
use rerun::{Color, LineStrips2D};
use turret_pipeline::prelude::*;
use turret_sim::{Formation, Strategy};

use super::compute::Results;
use super::params::Params;
use super::setting_run::SettingRun;
use crate::attack_sim::claims::curve;
use crate::attack_sim::sweep::SearchSummary;

const COLORS: [(u8, u8, u8); 3] = [(31, 119, 180), (255, 127, 14), (44, 160, 44)];

pub fn record(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let rec = out.recording()?;
    rec.log_static("summary", &rerun::TextDocument::from_markdown(summary(r)))?;
    for run in &r.runs {
        rec.set_time_sequence("setting", run.setting.index as i64);
        rec.log(
            "setting",
            &rerun::TextDocument::from_markdown(describe(r, run)),
        )?;
        for (strategy, root) in [
            (Strategy::Direct, "fig9a_direct"),
            (Strategy::Indirect, "fig9b_indirect"),
        ] {
            log_curves(rec, root, &run.results, strategy)?;
        }
    }
    rec.reset_time();
    let curves = Vertical::new([
        Spatial2DView::new("Fig. 9a direct: max d (up, m) vs xi (%)")
            .with_origin("fig9a_direct")
            .into(),
        Spatial2DView::new("Fig. 9b indirect: max d (up, m) vs xi (%)")
            .with_origin("fig9b_indirect")
            .into(),
    ]);
    let step = Horizontal::new([
        curves.into(),
        TextDocumentView::new("Setting")
            .with_origin("setting")
            .into(),
    ])
    .with_name("Step through settings");
    out.blueprint(Tabs::new([
        step.into(),
        TextDocumentView::new("Shares and effects")
            .with_origin("summary")
            .into(),
        TextDocumentView::new("About").with_origin("about").into(),
    ]))
}

fn log_curves(
    rec: &rerun::RecordingStream,
    root: &str,
    results: &[SearchSummary],
    strategy: Strategy,
) -> anyhow::Result<()> {
    let for_claims: Vec<_> = results.iter().map(SearchSummary::for_claims).collect();
    let strips: Vec<Vec<[f32; 2]>> = Formation::ALL
        .iter()
        .map(|&f| {
            curve(&for_claims, f, strategy)
                .into_iter()
                .map(|(xi, d)| [(100.0 * xi) as f32, -d as f32])
                .collect()
        })
        .collect();
    rec.log(
        root,
        &LineStrips2D::new(strips)
            .with_colors(COLORS.map(|c| Color::from_rgb(c.0, c.1, c.2)))
            .with_labels(Formation::ALL.map(|f| f.name())),
    )?;
    Ok(())
}

fn describe(r: &Results, run: &SettingRun) -> String {
    let s = &run.setting;
    let mut md = format!(
        "# Setting {}{}\n\n| factor | value |\n|---|---|\n",
        s.index,
        if s.is_default() {
            " (the attack-sim default)"
        } else {
            ""
        }
    );
    for (f, v) in r.factors.iter().zip(&s.values) {
        let text = v.map_or("(no level: the base value)".to_string(), |v| f.text(v));
        md.push_str(&format!("| {} | {text} |\n", f.name()));
    }
    if let Some(why) = &s.degenerate {
        md.push_str(&format!("\n**Degenerate, not counted:** {why}\n"));
    }
    md.push_str("\n## Findings\n\n");
    for (id, holds, detail) in &run.verdicts {
        md.push_str(&format!(
            "* **{id}**: {} ({detail})\n",
            if *holds { "holds" } else { "fails" }
        ));
    }
    md
}

fn summary(r: &Results) -> String {
    let mut md = String::from(
        "# Share of the model space where each finding holds\n\n| finding | holds | counted | share | 95 % interval |\n|---|---|---|---|---|\n",
    );
    for s in &r.shares {
        let iv = s
            .interval
            .map_or("-".to_string(), |i| format!("{:.3}..{:.3}", i.lo, i.hi));
        md.push_str(&format!(
            "| {} | {} | {} | {:.3} | {iv} |\n",
            s.finding,
            s.holds,
            s.counted,
            s.fraction()
        ));
    }
    md.push_str(
        "\n# Strongest effects\n\n| finding | factor(s) | strength | detail |\n|---|---|---|---|\n",
    );
    for e in r.effects.iter().filter(|e| e.rank <= 3) {
        let names = match &e.factor2 {
            Some(g) => format!("{} x {g}", e.factor),
            None => e.factor.clone(),
        };
        md.push_str(&format!(
            "| {} | {names} | {:.3} | {} |\n",
            e.finding, e.strength, e.detail
        ));
    }
    md.push_str("\n# All findings hold, nearest the default\n\n");
    if r.nearest.is_empty() {
        md.push_str("No counted setting has all findings holding.\n");
    }
    for (i, d) in &r.nearest {
        md.push_str(&format!("* setting {i}: distance {d:.3}\n"));
    }
    md
}
