//! The recording: the claim x setting verdicts as a markdown table (the
//! stage has no 3D content of its own; the engagements are in attack-sim.rrd).

use rerun::blueprint::TextDocumentView;
use turret_pipeline::prelude::*;

use super::claims::robustness_verdicts;
use super::compute::Results;
use super::params::Params;

pub fn record(_p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let runs = &r.runs;
    let verdicts = robustness_verdicts(runs);
    let mut md = String::from("# attack-sim claims under each setting\n\n| setting |");
    for (id, _) in &verdicts {
        md.push_str(&format!(" {id} |"));
    }
    md.push_str(&format!("\n|---|{}\n", "---|".repeat(verdicts.len())));
    for run in runs {
        md.push_str(&format!("| {} |", run.setting.label()));
        for v in &run.verdicts {
            md.push_str(if v.1 { " holds |" } else { " fails |" });
        }
        md.push('\n');
    }
    md.push_str("\n## Robustness verdicts\n\n");
    for (id, v) in &verdicts {
        match v {
            Reproduced::Holds { detail, .. } => md.push_str(&format!("* **{id}**: {detail}\n")),
            Reproduced::Read(r) => {
                if let Reproduced::Holds { detail, .. } = &r.result {
                    md.push_str(&format!("* **{id}** (reading: {}): {detail}\n", r.chosen));
                }
                for (name, x) in &r.others {
                    if let Reproduced::Holds { detail, .. } = x {
                        md.push_str(&format!("  * under {name}: {detail}\n"));
                    }
                }
            }
            _ => {}
        }
    }
    let rec = out.recording()?;
    rec.log_static("robustness", &rerun::TextDocument::from_markdown(md))?;
    out.blueprint(rerun::blueprint::Horizontal::new([
        TextDocumentView::new("Claim robustness")
            .with_origin("robustness")
            .into(),
        TextDocumentView::new("About").with_origin("about").into(),
    ]))?;
    Ok(())
}
