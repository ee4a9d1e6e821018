//! attack-sim's claims judged on another setting's sweep, as the family's
//! tables keep them: a verdict is (claim id, holds, detail), and a claim
//! judged under readings holds as its chosen reading does.

use turret_pipeline::prelude::*;

use super::claims::evaluate;
use super::params::Params;
use super::sweep::SearchSummary;

/// One attack-sim claim under one setting: (claim id, holds, detail).
pub type Verdict = (&'static str, bool, String);

/// One reading of a reading-dependent claim under one setting: (claim id,
/// reading, holds).
pub type ReadingVerdict = (&'static str, String, bool);

/// The Fig. 9 findings ([`super::claims::FINDINGS`]) judged on `searches`
/// with attack-sim's own code and thresholds, in that order.
pub fn findings(p: &Params, searches: &[SearchSummary]) -> Vec<Verdict> {
    let for_claims: Vec<_> = searches.iter().map(SearchSummary::for_claims).collect();
    evaluate(p, &for_claims)
        .into_iter()
        .map(|(id, v)| verdict(id, v))
        .collect()
}

/// A claim's result as a verdict; the detail of a claim judged under
/// readings names every reading.
pub fn verdict(id: &'static str, v: Reproduced) -> Verdict {
    match v {
        Reproduced::Holds { holds, detail } | Reproduced::HoldsAt { holds, detail, .. } => {
            (id, holds, detail)
        }
        Reproduced::Read(r) => {
            let (_, holds, detail) = verdict(id, r.result);
            let word = |h: bool| if h { "holds" } else { "fails" };
            let mut parts = vec![format!("{}: {} {detail}", r.chosen, word(holds))];
            for (name, x) in r.others {
                let (_, h, d) = verdict(id, x);
                parts.push(format!("{name}: {} {d}", word(h)));
            }
            (id, holds, parts.join("; "))
        }
        other => (id, false, format!("unexpected {other:?}")),
    }
}

/// Every reading of a claim judged under readings, chosen first (none for
/// a claim without readings).
pub fn reading_verdicts(id: &'static str, v: &Reproduced) -> Vec<ReadingVerdict> {
    let Reproduced::Read(r) = v else {
        return Vec::new();
    };
    std::iter::once((&r.chosen, &r.result))
        .chain(r.others.iter().map(|(n, x)| (n, x)))
        .map(|(name, x)| (id, name.clone(), verdict(id, x.clone()).1))
        .collect()
}
