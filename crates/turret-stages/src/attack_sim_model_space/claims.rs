//! The claims of `attack-sim-model-space`: for each Fig. 9 finding, does it
//! hold in more than a thin sliver of the plausible model space (the lower
//! end of its share's 95 % interval at least `analysis.min_share`), and does
//! Fig. 9 hold as a whole somewhere, and in more than a sliver? Each claim
//! reports the share itself as its value.

use turret_pipeline::prelude::*;

use super::analysis::{JOINT, Share, decided_by};
use super::compute::Results;
use super::params::Params;

pub fn claims(p: &Params, r: &Results) -> Claims {
    let mut out = Claims::new();
    for s in &r.shares {
        let id = if s.finding == JOINT {
            "fig9-joint-share".to_string()
        } else {
            format!("{}-share", s.finding)
        };
        out.insert(id, share_claim(p, r, s));
    }
    let joint = r.shares.iter().find(|s| s.finding == JOINT);
    let somewhere = joint.map_or(0, |s| s.holds);
    let nearest = r.nearest.first().map_or("none".to_string(), |(i, d)| {
        format!("setting {i} at distance {d:.3}")
    });
    out.insert(
        "fig9-somewhere".to_string(),
        Reproduced::holds_at(
            somewhere > 0,
            somewhere as f64,
            format!(
                "all {} findings hold together in {somewhere} of {} counted settings; nearest the default: {nearest}",
                p.findings.len(),
                joint.map_or(0, |s| s.counted)
            ),
        ),
    );
    out
}

fn share_claim(p: &Params, r: &Results, s: &Share) -> Reproduced {
    let Some(iv) = s.interval else {
        return Reproduced::holds_at(false, f64::NAN, "no counted settings");
    };
    let at_default = match s.finding.as_str() {
        JOINT => r.runs[0].all_hold(),
        f => r.runs[0].verdicts.iter().any(|v| v.0 == f && v.1),
    };
    let by = decided_by(&r.effects, &s.finding);
    Reproduced::holds_at(
        iv.lo >= p.analysis.min_share,
        s.fraction(),
        format!(
            "holds in {} of {} settings ({:.1} %, 95 % interval {:.1}..{:.1} %; sliver limit {:.0} %); at the default it {}; {by}",
            s.holds,
            s.counted,
            100.0 * s.fraction(),
            100.0 * iv.lo,
            100.0 * iv.hi,
            100.0 * p.analysis.min_share,
            if at_default { "holds" } else { "fails" },
        ),
    )
}
