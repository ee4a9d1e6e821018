//! Claims and the ledger: what the paper says, what we got, and the verdict.
//!
//! A claim's published value and tolerance come from the stage's TOML; the
//! stage reports a [`Reproduced`] value under the same id; [`judge`] compares
//! the two. The stage never sees the published value, so it cannot steer
//! toward it.

use serde::{Deserialize, Serialize};

use crate::config::Profile;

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
    pub known_deviation: Option<KnownDeviation>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Published {
    Number(f64),
    Text(String),
}

impl Published {
    /// The published number, or `None` for a sentence.
    pub fn value(&self) -> Option<f64> {
        match self {
            Published::Number(x) => Some(*x),
            Published::Text(_) => None,
        }
    }
}

/// Why a claim deviates: one text for every profile, or a text per profile
/// (`known_deviation = { quick = "..." }`) when it deviates in one only.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum KnownDeviation {
    Always(String),
    ByProfile {
        #[serde(default)]
        quick: Option<String>,
        #[serde(default)]
        full: Option<String>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        study: Option<String>,
    },
}

impl KnownDeviation {
    /// The text that applies to `profile`, if any.
    pub fn for_profile(&self, profile: Profile) -> Option<&str> {
        match (self, profile) {
            (KnownDeviation::Always(s), _) => Some(s),
            (KnownDeviation::ByProfile { quick, .. }, Profile::Quick) => quick.as_deref(),
            (KnownDeviation::ByProfile { full, .. }, Profile::Full) => full.as_deref(),
            (KnownDeviation::ByProfile { study, .. }, Profile::Study) => study.as_deref(),
        }
    }

    /// Every text given (for the "must give a reason" rule).
    pub fn texts(&self) -> Vec<&str> {
        match self {
            KnownDeviation::Always(s) => vec![s],
            KnownDeviation::ByProfile { quick, full, study } => quick
                .iter()
                .chain(full)
                .chain(study)
                .map(String::as_str)
                .collect(),
        }
    }
}

/// What a stage reports for one claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Reproduced {
    /// A recomputed number, compared against the published one.
    Value(f64),
    /// A qualitative finding: does the statement hold, and the evidence.
    Holds { holds: bool, detail: String },
    /// A qualitative finding with the number it rests on (a coverage, a
    /// margin), kept typed in the ledger's `reproduced_value`.
    HoldsAt {
        holds: bool,
        value: f64,
        detail: String,
    },
    /// An estimate with a confidence interval (e.g. a bootstrap interval of
    /// a fitted slope), judged by the interval's ends, not the estimate: the
    /// [`Ends`] named must lie within the tolerance of the published number.
    /// The typed `reproduced_value` is the estimate.
    Interval {
        estimate: f64,
        lo: f64,
        hi: f64,
        ends: Ends,
        /// How the interval was obtained (level, method, sample sizes).
        detail: String,
    },
    /// A verdict that rests on an interpretation of the paper's words: the
    /// chosen reading's result, and the other readings computed too.
    Read(Box<Readings>),
}

/// Which ends of a [`Reproduced::Interval`] a claim constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Ends {
    /// Both ends within the tolerance: the value is pinned ("grows as sqrt n").
    Both,
    /// The upper end no more than the tolerance above: a bound ("O(sqrt n)").
    Upper,
}

impl Ends {
    /// Does the interval `[lo, hi]` meet this criterion around `published`?
    /// NaN ends compare false, so they fail.
    pub fn accept(self, lo: f64, hi: f64, published: f64, tol: f64) -> bool {
        let upper_ok = hi <= published + tol;
        match self {
            Ends::Both => upper_ok && lo >= published - tol && lo <= hi,
            Ends::Upper => upper_ok,
        }
    }
}

/// The readings of one claim (see [`Reproduced::under_reading`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Readings {
    /// Name of the reading the verdict rests on.
    pub chosen: String,
    pub result: Reproduced,
    /// The other readings, the paper-literal one first, each with its result.
    pub others: Vec<(String, Reproduced)>,
}

impl Reproduced {
    pub fn holds(holds: bool, detail: impl Into<String>) -> Self {
        Reproduced::Holds {
            holds,
            detail: detail.into(),
        }
    }

    /// A qualitative verdict that carries its number.
    pub fn holds_at(holds: bool, value: f64, detail: impl Into<String>) -> Self {
        Reproduced::HoldsAt {
            holds,
            value,
            detail: detail.into(),
        }
    }

    /// This result is the one under reading `chosen`; `others` are the same
    /// claim under the other readings (the paper-literal one first). Each is
    /// judged against the same published value and tolerance.
    pub fn under_reading<S: Into<String>>(
        self,
        chosen: impl Into<String>,
        others: impl IntoIterator<Item = (S, Reproduced)>,
    ) -> Self {
        Reproduced::Read(Box::new(Readings {
            chosen: chosen.into(),
            result: self,
            others: others.into_iter().map(|(n, r)| (n.into(), r)).collect(),
        }))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Reproduced,
    /// Reproduced under the chosen reading, not under at least one other.
    ReproducedUnderReading,
    Deviates,
    Holds,
    /// Holds under the chosen reading, not under at least one other.
    HoldsUnderReading,
    Fails,
}

impl Status {
    const ALL: [Status; 6] = [
        Status::Reproduced,
        Status::ReproducedUnderReading,
        Status::Deviates,
        Status::Holds,
        Status::HoldsUnderReading,
        Status::Fails,
    ];
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::ReproducedUnderReading => "reproduced-under-reading",
            Status::Deviates => "deviates",
            Status::Holds => "holds",
            Status::HoldsUnderReading => "holds-under-reading",
            Status::Fails => "fails",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|st| st.as_str() == s)
    }
    /// Passing, under the chosen reading or all of them.
    pub fn is_success(self) -> bool {
        matches!(
            self,
            Status::Reproduced
                | Status::Holds
                | Status::ReproducedUnderReading
                | Status::HoldsUnderReading
        )
    }
    pub fn is_under_reading(self) -> bool {
        matches!(
            self,
            Status::ReproducedUnderReading | Status::HoldsUnderReading
        )
    }
    /// The status that says "passes only under the chosen reading".
    fn under_reading(self) -> Self {
        match self {
            Status::Reproduced => Status::ReproducedUnderReading,
            Status::Holds => Status::HoldsUnderReading,
            other => other,
        }
    }
}

/// One reading of a claim, judged (a row of `results/readings.parquet`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReadingResult {
    pub reading: String,
    /// The display string (a rounded number, or the qualitative detail).
    pub reproduced: String,
    pub reproduced_value: Option<f64>,
    pub status: Status,
    /// The reading the claim's verdict rests on.
    pub chosen: bool,
}

/// One row of the ledger (`results/claims.parquet`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimResult {
    pub claim_id: String,
    pub stage: String,
    pub statement: String,
    pub published: String,
    pub reproduced: String,
    /// The published number at full precision (None for a sentence).
    #[serde(default)]
    pub published_value: Option<f64>,
    /// The reproduced number at full precision: a quantitative claim's value,
    /// or the number a qualitative verdict carries (None if it carries none).
    pub reproduced_value: Option<f64>,
    pub unit: String,
    pub tolerance: Option<f64>,
    pub status: Status,
    /// The reading the verdict rests on; empty when the statement is unambiguous.
    #[serde(default)]
    pub reading: String,
    /// Every reading judged, the chosen one included (empty without readings).
    #[serde(default)]
    pub readings: Vec<ReadingResult>,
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

    /// The readings other than the chosen one.
    pub fn other_readings(&self) -> impl Iterator<Item = &ReadingResult> {
        self.readings.iter().filter(|r| !r.chosen)
    }
}

/// Decimal places that show a value at one digit finer than its tolerance.
pub fn decimals_for(tolerance: Option<f64>) -> usize {
    match tolerance {
        Some(t) if t > 0.0 && t.is_finite() => ((-t.log10()).ceil().max(0.0) as usize) + 1,
        _ => 6,
    }
}

/// A plain result (no readings) judged: display string, typed value, status.
fn judge_plain(
    spec: &ClaimSpec,
    got: &Reproduced,
) -> Result<(String, Option<f64>, Status), String> {
    match (&spec.published, got) {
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
            Ok((format!("{x:.d$}"), Some(*x), status))
        }
        (
            Published::Number(p),
            Reproduced::Interval {
                estimate,
                lo,
                hi,
                ends,
                detail,
            },
        ) => {
            let tol = spec
                .tolerance
                .ok_or_else(|| format!("claim `{}` has no tolerance", spec.id))?;
            let d = decimals_for(spec.tolerance);
            let status = if ends.accept(*lo, *hi, *p, tol) {
                Status::Reproduced
            } else {
                Status::Deviates
            };
            let shown = format!("{estimate:.d$} in [{lo:.d$}, {hi:.d$}] ({detail})");
            Ok((shown, Some(*estimate), status))
        }
        (Published::Text(_), Reproduced::Holds { holds, detail }) => {
            Ok((detail.clone(), None, holds_status(*holds)))
        }
        (
            Published::Text(_),
            Reproduced::HoldsAt {
                holds,
                value,
                detail,
            },
        ) => Ok((detail.clone(), Some(*value), holds_status(*holds))),
        (_, Reproduced::Read(_)) => Err(format!(
            "claim `{}`: a reading's result cannot itself have readings",
            spec.id
        )),
        (Published::Number(_), _) => Err(format!(
            "claim `{}` is quantitative but the stage reported holds/fails",
            spec.id
        )),
        (Published::Text(_), Reproduced::Value(_) | Reproduced::Interval { .. }) => Err(format!(
            "claim `{}` is qualitative but the stage reported a number",
            spec.id
        )),
    }
}

fn holds_status(holds: bool) -> Status {
    if holds { Status::Holds } else { Status::Fails }
}

/// Judges every reading; the claim passes "under reading" when the chosen
/// one passes and some other does not.
fn judge_readings(
    spec: &ClaimSpec,
    r: &Readings,
) -> Result<(String, Option<f64>, Status, Vec<ReadingResult>), String> {
    let (shown, value, status) = judge_plain(spec, &r.result)?;
    let mut rows = vec![ReadingResult {
        reading: r.chosen.clone(),
        reproduced: shown.clone(),
        reproduced_value: value,
        status,
        chosen: true,
    }];
    for (name, got) in &r.others {
        let (reproduced, reproduced_value, status) = judge_plain(spec, got)?;
        rows.push(ReadingResult {
            reading: name.clone(),
            reproduced,
            reproduced_value,
            status,
            chosen: false,
        });
    }
    let others_pass = rows[1..].iter().all(|o| o.status.is_success());
    let status = if others_pass {
        status
    } else {
        status.under_reading()
    };
    Ok((shown, value, status, rows))
}

/// Compares a reported value with its claim; a kind mismatch is an error.
/// `profile` picks the known deviation that applies.
pub fn judge(
    stage: &str,
    spec: &ClaimSpec,
    profile: Profile,
    got: &Reproduced,
) -> Result<ClaimResult, String> {
    let (reproduced, value, status, reading, readings) = match got {
        Reproduced::Read(r) => {
            let (shown, value, status, rows) = judge_readings(spec, r)?;
            (shown, value, status, r.chosen.clone(), rows)
        }
        plain => {
            let (shown, value, status) = judge_plain(spec, plain)?;
            (shown, value, status, String::new(), Vec::new())
        }
    };
    let published = match &spec.published {
        Published::Number(p) => format!("{p}"),
        Published::Text(t) => t.clone(),
    };
    Ok(ClaimResult {
        claim_id: format!("{stage}/{}", spec.id),
        stage: stage.to_string(),
        statement: spec.statement.clone(),
        published,
        reproduced,
        published_value: spec.published.value(),
        reproduced_value: value,
        unit: spec.unit.clone(),
        tolerance: spec.tolerance,
        status,
        reading,
        readings,
        paper_ref: spec.paper_ref.clone(),
        known_deviation: spec
            .known_deviation
            .as_ref()
            .and_then(|k| k.for_profile(profile))
            .map(str::to_string),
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
            judge("st", &s, Profile::Full, &Reproduced::Value(4.4934))
                .unwrap()
                .status,
            Status::Reproduced
        );
        assert_eq!(
            judge("st", &s, Profile::Full, &Reproduced::Value(4.496))
                .unwrap()
                .status,
            Status::Deviates
        );
        assert_eq!(
            judge("st", &s, Profile::Full, &Reproduced::Value(f64::NAN))
                .unwrap()
                .status,
            Status::Deviates
        );
    }

    #[test]
    fn qualitative_and_kind_mismatch() {
        let s = spec(Published::Text("it holds".into()), None);
        assert_eq!(
            judge("st", &s, Profile::Full, &Reproduced::holds(false, "no"))
                .unwrap()
                .status,
            Status::Fails
        );
        assert!(judge("st", &s, Profile::Full, &Reproduced::Value(1.0)).is_err());
    }

    #[test]
    fn check_flags_unexplained_and_stale_deviations() {
        let s = spec(Published::Number(1.0), Some(0.1));
        let mut r = judge("st", &s, Profile::Full, &Reproduced::Value(2.0)).unwrap();
        assert!(r.check_problem().is_some());
        r.known_deviation = Some("model differs".into());
        assert!(r.check_problem().is_none());
        let mut ok = judge("st", &s, Profile::Full, &Reproduced::Value(1.0)).unwrap();
        assert!(ok.check_problem().is_none());
        ok.known_deviation = Some("stale".into());
        assert!(ok.check_problem().is_some());
    }

    #[test]
    fn chosen_reading_passing_alone_is_marked_and_every_reading_is_kept() {
        let s = spec(Published::Number(6.2), Some(0.01));
        let got = Reproduced::Value(6.2024)
            .under_reading("free leg", [("literal tangent", Reproduced::Value(6.081))]);
        let r = judge("st", &s, Profile::Full, &got).unwrap();
        assert_eq!(r.status, Status::ReproducedUnderReading);
        assert!(r.status.is_success());
        assert_eq!(r.reading, "free leg");
        assert_eq!(r.reproduced_value, Some(6.2024));
        assert_eq!(r.published_value, Some(6.2));
        let lit = r.other_readings().next().unwrap();
        assert_eq!(
            (lit.reading.as_str(), lit.status),
            ("literal tangent", Status::Deviates)
        );
        assert_eq!(lit.reproduced_value, Some(6.081));

        // Every reading passes: the plain status, the reading still named.
        let both = Reproduced::Value(6.2).under_reading("a", [("b", Reproduced::Value(6.205))]);
        let r = judge("st", &s, Profile::Full, &both).unwrap();
        assert_eq!((r.status, r.reading.as_str()), (Status::Reproduced, "a"));

        // The chosen reading fails: a plain deviation.
        let bad = Reproduced::Value(7.0).under_reading("a", [("b", Reproduced::Value(6.2))]);
        assert_eq!(
            judge("st", &s, Profile::Full, &bad).unwrap().status,
            Status::Deviates
        );

        let q = spec(Published::Text("never cw".into()), None);
        let got = Reproduced::holds_at(true, 0.0, "0 cw legs").under_reading(
            "keep-direction",
            [(
                "strictly closer",
                Reproduced::holds_at(false, 0.0, "margin 0"),
            )],
        );
        let r = judge("st", &q, Profile::Full, &got).unwrap();
        assert_eq!(r.status, Status::HoldsUnderReading);
        assert_eq!(Status::parse(r.status.as_str()), Some(r.status));
        assert_eq!(r.readings.len(), 2);
    }

    #[test]
    fn an_interval_is_judged_by_its_ends_not_its_estimate() {
        let s = spec(Published::Number(0.5), Some(0.025));
        let iv = |estimate, lo, hi, ends| Reproduced::Interval {
            estimate,
            lo,
            hi,
            ends,
            detail: "95 %".into(),
        };
        let status = |r: &Reproduced| judge("st", &s, Profile::Full, r).unwrap().status;
        let ok = judge("st", &s, Profile::Full, &iv(0.51, 0.49, 0.52, Ends::Both)).unwrap();
        assert_eq!(ok.status, Status::Reproduced);
        assert_eq!(ok.reproduced_value, Some(0.51));
        assert_eq!(ok.reproduced, "0.510 in [0.490, 0.520] (95 %)");
        // The estimate inside the band, an end outside it: deviates.
        assert_eq!(status(&iv(0.51, 0.49, 0.53, Ends::Both)), Status::Deviates);
        assert_eq!(status(&iv(0.49, 0.47, 0.51, Ends::Both)), Status::Deviates);
        // An upper bound ignores the lower end, not the upper one.
        assert_eq!(
            status(&iv(0.49, 0.30, 0.51, Ends::Upper)),
            Status::Reproduced
        );
        assert_eq!(status(&iv(0.52, 0.51, 0.53, Ends::Upper)), Status::Deviates);
        assert_eq!(
            status(&iv(0.5, f64::NAN, 0.5, Ends::Both)),
            Status::Deviates
        );
        let q = spec(Published::Text("grows".into()), None);
        assert!(judge("st", &q, Profile::Full, &iv(0.5, 0.5, 0.5, Ends::Both)).is_err());
    }

    #[test]
    fn nested_readings_are_an_error() {
        let s = spec(Published::Number(1.0), Some(0.1));
        let inner = Reproduced::Value(1.0).under_reading("x", [("y", Reproduced::Value(1.0))]);
        let got = Reproduced::Value(1.0).under_reading("a", [("b", inner)]);
        assert!(judge("st", &s, Profile::Full, &got).is_err());
    }

    #[test]
    fn known_deviation_may_apply_to_one_profile() {
        let mut s = spec(Published::Number(1.0), Some(0.1));
        s.known_deviation = Some(KnownDeviation::ByProfile {
            quick: Some("short sample".into()),
            full: None,
            study: None,
        });
        let q = judge("st", &s, Profile::Quick, &Reproduced::Value(2.0)).unwrap();
        assert_eq!(q.known_deviation.as_deref(), Some("short sample"));
        assert!(q.check_problem().is_none());
        let f = judge("st", &s, Profile::Full, &Reproduced::Value(1.0)).unwrap();
        assert_eq!(f.known_deviation, None);
        assert!(f.check_problem().is_none());
        let f_bad = judge("st", &s, Profile::Full, &Reproduced::Value(2.0)).unwrap();
        assert!(f_bad.check_problem().is_some());
    }

    #[test]
    fn decimals_follow_tolerance() {
        assert_eq!(decimals_for(Some(0.005)), 4);
        assert_eq!(decimals_for(Some(0.0005)), 5);
        assert_eq!(decimals_for(Some(0.05)), 3);
    }
}
