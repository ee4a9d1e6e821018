//! Claims and the ledger: what the paper says, what we got, and the verdict.
//!
//! A claim's published value and tolerance come from the stage's TOML; the
//! stage reports a [`Reproduced`] value under the same id; [`judge`] compares
//! the two. The stage never sees the published value, so it cannot steer
//! toward it.

use serde::{Deserialize, Serialize};

/// A claim as declared in `pipelines/<stage>.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimSpec {
    /// Short id, unique within the stage (the ledger shows `<stage>/<id>`).
    pub id: String,
    pub statement: String,
    /// A number for a quantitative claim, a sentence for a qualitative one.
    pub published: Published,
    #[serde(default)]
    pub unit: String,
    /// Absolute tolerance of a quantitative claim: the paper's printed precision.
    #[serde(default)]
    pub tolerance: Option<f64>,
    pub paper_ref: String,
    /// Why this claim does not reproduce, when it honestly does not.
    #[serde(default)]
    pub known_deviation: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Published {
    Number(f64),
    Text(String),
}

/// What a stage reports for one claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Reproduced {
    /// A recomputed number, compared against the published one.
    Value(f64),
    /// A qualitative finding: does the statement hold, and the evidence.
    Holds { holds: bool, detail: String },
}

impl Reproduced {
    pub fn holds(holds: bool, detail: impl Into<String>) -> Self {
        Reproduced::Holds {
            holds,
            detail: detail.into(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Reproduced,
    Deviates,
    Holds,
    Fails,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::Deviates => "deviates",
            Status::Holds => "holds",
            Status::Fails => "fails",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        [
            Status::Reproduced,
            Status::Deviates,
            Status::Holds,
            Status::Fails,
        ]
        .into_iter()
        .find(|st| st.as_str() == s)
    }
    pub fn is_success(self) -> bool {
        matches!(self, Status::Reproduced | Status::Holds)
    }
}

/// One row of the ledger (`results/claims.parquet`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimResult {
    pub claim_id: String,
    pub stage: String,
    pub statement: String,
    pub published: String,
    pub reproduced: String,
    /// The raw reproduced number, for quantitative claims.
    pub reproduced_value: Option<f64>,
    pub unit: String,
    pub tolerance: Option<f64>,
    pub status: Status,
    pub paper_ref: String,
    pub known_deviation: Option<String>,
}

impl ClaimResult {
    /// `check`'s verdict on this row: an unexplained deviation fails, and so
    /// does an explanation that no longer applies (the text must be updated).
    pub fn check_problem(&self) -> Option<String> {
        match (self.status.is_success(), &self.known_deviation) {
            (false, None) => Some(format!(
                "{} {} with no known_deviation",
                self.claim_id,
                self.status.as_str()
            )),
            (true, Some(_)) => Some(format!(
                "{} now {} but still carries a known_deviation: update the TOML and paper text",
                self.claim_id,
                self.status.as_str()
            )),
            _ => None,
        }
    }
}

/// Decimal places that show a value at one digit finer than its tolerance.
pub fn decimals_for(tolerance: Option<f64>) -> usize {
    match tolerance {
        Some(t) if t > 0.0 && t.is_finite() => ((-t.log10()).ceil().max(0.0) as usize) + 1,
        _ => 6,
    }
}

/// Compares a reported value with its claim; a kind mismatch is an error.
pub fn judge(stage: &str, spec: &ClaimSpec, got: &Reproduced) -> Result<ClaimResult, String> {
    let (published, reproduced, value, status) = match (&spec.published, got) {
        (Published::Number(p), Reproduced::Value(x)) => {
            let tol = spec
                .tolerance
                .ok_or_else(|| format!("claim `{}` has no tolerance", spec.id))?;
            let ok = (x - p).abs() <= tol; // NaN compares false: a NaN deviates
            let d = decimals_for(spec.tolerance);
            let status = if ok {
                Status::Reproduced
            } else {
                Status::Deviates
            };
            (format!("{p}"), format!("{x:.d$}"), Some(*x), status)
        }
        (Published::Text(p), Reproduced::Holds { holds, detail }) => {
            let status = if *holds { Status::Holds } else { Status::Fails };
            (p.clone(), detail.clone(), None, status)
        }
        (Published::Number(_), Reproduced::Holds { .. }) => {
            return Err(format!(
                "claim `{}` is quantitative but the stage reported holds/fails",
                spec.id
            ));
        }
        (Published::Text(_), Reproduced::Value(_)) => {
            return Err(format!(
                "claim `{}` is qualitative but the stage reported a number",
                spec.id
            ));
        }
    };
    Ok(ClaimResult {
        claim_id: format!("{stage}/{}", spec.id),
        stage: stage.to_string(),
        statement: spec.statement.clone(),
        published,
        reproduced,
        reproduced_value: value,
        unit: spec.unit.clone(),
        tolerance: spec.tolerance,
        status,
        paper_ref: spec.paper_ref.clone(),
        known_deviation: spec.known_deviation.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(published: Published, tolerance: Option<f64>) -> ClaimSpec {
        ClaimSpec {
            id: "x".into(),
            statement: "s".into(),
            published,
            unit: "rad".into(),
            tolerance,
            paper_ref: "II".into(),
            known_deviation: None,
        }
    }

    #[test]
    fn within_tolerance_reproduces_outside_deviates() {
        let s = spec(Published::Number(4.49), Some(0.005));
        assert_eq!(
            judge("st", &s, &Reproduced::Value(4.4934)).unwrap().status,
            Status::Reproduced
        );
        assert_eq!(
            judge("st", &s, &Reproduced::Value(4.496)).unwrap().status,
            Status::Deviates
        );
        assert_eq!(
            judge("st", &s, &Reproduced::Value(f64::NAN))
                .unwrap()
                .status,
            Status::Deviates
        );
    }

    #[test]
    fn qualitative_and_kind_mismatch() {
        let s = spec(Published::Text("it holds".into()), None);
        assert_eq!(
            judge("st", &s, &Reproduced::holds(false, "no"))
                .unwrap()
                .status,
            Status::Fails
        );
        assert!(judge("st", &s, &Reproduced::Value(1.0)).is_err());
    }

    #[test]
    fn check_flags_unexplained_and_stale_deviations() {
        let s = spec(Published::Number(1.0), Some(0.1));
        let mut r = judge("st", &s, &Reproduced::Value(2.0)).unwrap();
        assert!(r.check_problem().is_some());
        r.known_deviation = Some("model differs".into());
        assert!(r.check_problem().is_none());
        let mut ok = judge("st", &s, &Reproduced::Value(1.0)).unwrap();
        assert!(ok.check_problem().is_none());
        ok.known_deviation = Some("stale".into());
        assert!(ok.check_problem().is_some());
    }

    #[test]
    fn decimals_follow_tolerance() {
        assert_eq!(decimals_for(Some(0.005)), 4);
        assert_eq!(decimals_for(Some(0.0005)), 5);
        assert_eq!(decimals_for(Some(0.05)), 3);
    }
}
