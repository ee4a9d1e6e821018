//! Claims and the ledger: what the paper says, what we got, and the verdict.
//!
//! A claim's published value and tolerance come from the stage's TOML; the
//! stage reports a [`Reproduced`] value under the same id; [`judge`] compares
//! the two. The stage never sees the published value, so it cannot steer
//! toward it.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::profile::Profile;
pub use crate::verdict::{Class, Kind, PublishedSource};
use crate::verdict::{Group, Summary};

/// A claim as declared in `pipelines/<stage>.toml` (parsed and validated by
/// [`crate::config`], which names the file and field of a bad entry).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimSpec {
    /// Short id, unique within the stage (the ledger shows `<stage>/<id>`).
    pub id: String,
    pub statement: String,
    /// A number for a quantitative claim, a sentence for a qualitative one.
    pub published: Published,
    pub unit: String,
    /// Absolute tolerance of a quantitative claim: the paper's printed precision.
    pub tolerance: Option<f64>,
    pub paper_ref: String,
    pub kind: Kind,
    pub published_source: PublishedSource,
    /// Why the claim does not pass, when it honestly does not: its class, a
    /// cause whose numbers are placeholders the run fills, and the evidence.
    pub deviation: Option<Deviation>,
    /// Declared when the quick profile cannot resolve the claim: quick's
    /// status is then `unresolved`, whatever its coarse run found.
    pub quick_unresolved: Option<Explanation>,
    /// Readings of this claim that other claims compute (see [`ReadingFrom`]).
    pub readings_from: Vec<ReadingFrom>,
}

/// A reading of a claim computed by another claim, typically of another
/// stage (`readings_from = [{ claim = "stage/id", reading = "name" }]` in
/// the host's TOML). Each stage judges its own claim as before; when the
/// ledger is assembled ([`fold_readings_from`]) the other claim's row
/// becomes one more, non-chosen, reading of the host (named `name (stage/id)`)
/// and leaves the ledger, so the paper's sentence has one row whose
/// `reading` says which reading its verdict rests on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReadingFrom {
    /// The other claim, `stage/id`.
    pub claim: String,
    /// The reading's name.
    pub reading: String,
}

impl ClaimSpec {
    /// A claim with no deviation declared (tests and examples).
    pub fn new(id: &str, published: Published, tolerance: Option<f64>, kind: Kind) -> ClaimSpec {
        ClaimSpec {
            id: id.into(),
            statement: "s".into(),
            published,
            unit: String::new(),
            tolerance,
            paper_ref: "none".into(),
            kind,
            published_source: PublishedSource::Paper,
            deviation: None,
            quick_unresolved: None,
            readings_from: Vec::new(),
        }
    }

    /// Every cause this claim declares, with the TOML field it sits in.
    pub fn causes(&self) -> Vec<(&'static str, &str)> {
        let mut v = Vec::new();
        if let Some(d) = &self.deviation {
            v.push(("cause", d.why.cause.as_str()));
        }
        if let Some(q) = &self.quick_unresolved {
            v.push(("quick_unresolved.cause", q.cause.as_str()));
        }
        v
    }
}

/// A declared deviation: the class and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Deviation {
    pub class: Class,
    pub why: Explanation,
}

/// A cause (with `{{...}}` placeholders, see [`crate::cause`]) and the
/// evidence it rests on (`<table>:<column>` or `readings:<stage>/<claim>`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explanation {
    pub cause: String,
    pub evidence: Vec<String>,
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
    /// Not computed: an external tool or input is missing. `reason` says
    /// which and how to get it (it becomes the row's cause).
    NotRun { reason: String },
    /// Computed, but this run's resolution cannot decide it (a margin within
    /// one search step); `detail` says what would, and becomes the cause.
    Unresolved { value: Option<f64>, detail: String },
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

    /// Not run, with the missing tool and how to get it.
    pub fn not_run(reason: impl Into<String>) -> Self {
        Reproduced::NotRun {
            reason: reason.into(),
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
    /// This profile cannot decide the claim (the stage says so, or the TOML
    /// declares that quick cannot resolve it).
    Unresolved,
    /// An external tool or input was missing, so nothing was judged.
    NotRun,
}

impl Status {
    pub const ALL: [Status; 8] = [
        Status::Reproduced,
        Status::ReproducedUnderReading,
        Status::Deviates,
        Status::Holds,
        Status::HoldsUnderReading,
        Status::Fails,
        Status::Unresolved,
        Status::NotRun,
    ];
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reproduced => "reproduced",
            Status::ReproducedUnderReading => "reproduced-under-reading",
            Status::Deviates => "deviates",
            Status::Holds => "holds",
            Status::HoldsUnderReading => "holds-under-reading",
            Status::Fails => "fails",
            Status::Unresolved => "unresolved",
            Status::NotRun => "not-run",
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
    pub kind: Kind,
    pub published_source: PublishedSource,
    /// Why the row does not pass (None for a passing row, and for a failing
    /// one that declares no reason: a check problem).
    pub class: Option<Class>,
    /// The cause as declared (placeholders intact) or as the run reported it
    /// (a missing tool, a resolution the stage could not reach).
    pub cause_template: String,
    /// The cause with its placeholders filled from this run (filled when the
    /// ledger is written; see [`crate::cause`]).
    #[serde(default)]
    pub cause: String,
    /// What the cause rests on: `<stage>/<table>:<column>` or
    /// `readings:<stage>/<claim>`.
    pub evidence: Vec<String>,
    /// Readings computed by other claims, folded in by [`fold_readings_from`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub readings_from: Vec<ReadingFrom>,
}

/// The ledger's rows with every [`ReadingFrom`] folded in: each host gains
/// the other claim's result as a non-chosen reading, and that claim's own
/// other readings after it (named `name (stage/id); theirs`; a host without readings
/// first gets its own result as the chosen one, named by its `reading` or
/// "as stated"), and the other claim's row is dropped. A host whose other
/// claim has no row (its stage did not run into this results dir) keeps its
/// own readings. Verdicts rest on the chosen reading, so they do not change;
/// a passing host whose new reading does not pass is marked as passing
/// under its reading only, as [`judge`] marks its own readings.
pub fn fold_readings_from(rows: Vec<ClaimResult>) -> Vec<ClaimResult> {
    let folded: BTreeSet<String> = rows
        .iter()
        .flat_map(|host| host.readings_from.iter())
        .filter(|rf| rows.iter().any(|r| r.claim_id == rf.claim))
        .map(|rf| rf.claim.clone())
        .collect();
    let donors: Vec<ClaimResult> = rows
        .iter()
        .filter(|r| folded.contains(&r.claim_id))
        .cloned()
        .collect();
    rows.into_iter()
        .filter(|r| !folded.contains(&r.claim_id))
        .map(|mut host| {
            for rf in host.readings_from.clone() {
                let Some(d) = donors.iter().find(|d| d.claim_id == rf.claim) else {
                    continue;
                };
                if host.readings.is_empty() {
                    if host.reading.is_empty() {
                        host.reading = "as stated".into();
                    }
                    host.readings.push(ReadingResult {
                        reading: host.reading.clone(),
                        reproduced: host.reproduced.clone(),
                        reproduced_value: host.reproduced_value,
                        status: host.status,
                        chosen: true,
                    });
                }
                let name = format!("{} ({})", rf.reading, d.claim_id);
                // The other claim's verdict, then its own other readings.
                let theirs = d
                    .readings
                    .iter()
                    .filter(|r| !r.chosen)
                    .map(|r| ReadingResult {
                        reading: format!("{name}; {}", r.reading),
                        chosen: false,
                        ..r.clone()
                    });
                let verdict = ReadingResult {
                    reading: name.clone(),
                    reproduced: d.reproduced.clone(),
                    reproduced_value: d.reproduced_value,
                    status: d.status,
                    chosen: false,
                };
                let added: Vec<ReadingResult> = std::iter::once(verdict).chain(theirs).collect();
                if added.iter().any(|r| !r.status.is_success()) {
                    host.status = host.status.under_reading();
                }
                host.readings.extend(added);
            }
            host
        })
        .collect()
}

impl ClaimResult {
    /// `check`'s verdict on this row's status and class: a failure without a
    /// class fails, and so does a class on a row that now passes (the text
    /// must be updated). Causes and evidence are checked in [`crate::check`].
    pub fn check_problem(&self) -> Option<String> {
        let stage = &self.stage;
        match (self.status.is_success(), self.class) {
            (false, None) => Some(format!(
                "{} {} with no class: declare class, cause and evidence in pipelines/{stage}.toml",
                self.claim_id,
                self.status.as_str()
            )),
            (true, Some(class)) => Some(format!(
                "{} now {} but still declares class `{}`: update pipelines/{stage}.toml and the write-up",
                self.claim_id,
                self.status.as_str(),
                class.as_str()
            )),
            _ => None,
        }
    }

    /// The readings other than the chosen one.
    pub fn other_readings(&self) -> impl Iterator<Item = &ReadingResult> {
        self.readings.iter().filter(|r| !r.chosen)
    }
}

/// A row's place in the ledger's groups (the vocabulary is [`crate::verdict`]).
impl Group {
    /// The group a ledger row is shown in. A failing row without a class is
    /// unexplained (and a check problem); a passing row is shown as passing
    /// even when it still declares a class (check flags that too).
    pub fn of(c: &ClaimResult) -> Group {
        if c.status.is_success() {
            return if c.status.is_under_reading() {
                Group::UnderReading
            } else {
                Group::Reproduced
            };
        }
        match (c.status, c.class) {
            (Status::NotRun, _) | (_, Some(Class::NotRun)) => Group::NotRun,
            (Status::Unresolved, _) | (_, Some(Class::Unresolved)) => Group::Unresolved,
            (_, Some(Class::PaperDiffers)) => Group::PaperDiffers,
            (_, Some(Class::ModelDependent)) => Group::ModelDependent,
            (_, Some(Class::Unexplained) | None) => Group::Unexplained,
        }
    }
}

impl Summary {
    pub fn of<'a>(claims: impl IntoIterator<Item = &'a ClaimResult>) -> Summary {
        let nk = Kind::ALL.len();
        let ng = Group::SUMMARY_ORDER.len();
        let mut s = Summary {
            total: 0,
            by_kind: vec![0; nk],
            by_group: vec![0; ng],
            cells: vec![vec![0; ng]; nk],
        };
        for c in claims {
            let k = Kind::ALL.iter().position(|&k| k == c.kind).unwrap_or(0);
            let g = Group::SUMMARY_ORDER
                .iter()
                .position(|&g| g == Group::of(c))
                .unwrap_or(0);
            s.total += 1;
            s.by_kind[k] += 1;
            s.by_group[g] += 1;
            s.cells[k][g] += 1;
        }
        s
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
        (_, Reproduced::NotRun { reason }) => Ok((reason.clone(), None, Status::NotRun)),
        (_, Reproduced::Unresolved { value, detail }) => {
            Ok((detail.clone(), *value, Status::Unresolved))
        }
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
/// `profile` decides whether the claim's quick declaration applies.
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
    let (status, class, cause_template, evidence) = classify(spec, profile, status, &reproduced);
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
        kind: spec.kind,
        published_source: spec.published_source,
        class,
        cause_template,
        cause: String::new(),
        evidence,
        readings_from: spec.readings_from.clone(),
    })
}

/// The row's final status, class, cause and evidence. A run that could not
/// judge (not run, or unresolved by the stage) explains itself; in quick, a
/// claim declared `quick_unresolved` is unresolved whatever its coarse run
/// found; otherwise the TOML's deviation applies (to a passing row too, so
/// that check can flag it as stale).
fn classify(
    spec: &ClaimSpec,
    profile: Profile,
    status: Status,
    shown: &str,
) -> (Status, Option<Class>, String, Vec<String>) {
    match status {
        Status::NotRun => (status, Some(Class::NotRun), shown.to_string(), Vec::new()),
        Status::Unresolved => (
            status,
            Some(Class::Unresolved),
            shown.to_string(),
            Vec::new(),
        ),
        _ => match (&spec.quick_unresolved, &spec.deviation) {
            (Some(q), _) if profile == Profile::Quick => (
                Status::Unresolved,
                Some(Class::Unresolved),
                q.cause.clone(),
                q.evidence.clone(),
            ),
            (_, Some(d)) => (
                status,
                Some(d.class),
                d.why.cause.clone(),
                d.why.evidence.clone(),
            ),
            _ => (status, None, String::new(), Vec::new()),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(published: Published, tolerance: Option<f64>) -> ClaimSpec {
        ClaimSpec {
            unit: "rad".into(),
            ..ClaimSpec::new("x", published, tolerance, Kind::PaperValue)
        }
    }

    fn why(cause: &str) -> Explanation {
        Explanation {
            cause: cause.into(),
            evidence: vec!["t:c".into()],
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
    fn check_flags_unclassified_and_stale_deviations() {
        let mut s = spec(Published::Number(1.0), Some(0.1));
        let r = judge("st", &s, Profile::Full, &Reproduced::Value(2.0)).unwrap();
        assert_eq!((r.status, r.class), (Status::Deviates, None));
        assert!(r.check_problem().unwrap().contains("with no class"));
        s.deviation = Some(Deviation {
            class: Class::PaperDiffers,
            why: why("model differs"),
        });
        let r = judge("st", &s, Profile::Full, &Reproduced::Value(2.0)).unwrap();
        assert_eq!(r.class, Some(Class::PaperDiffers));
        assert_eq!(
            (r.cause_template.as_str(), r.evidence.len()),
            ("model differs", 1)
        );
        assert!(r.check_problem().is_none());
        let ok = judge("st", &s, Profile::Full, &Reproduced::Value(1.0)).unwrap();
        assert_eq!(ok.status, Status::Reproduced);
        assert!(
            ok.check_problem()
                .unwrap()
                .contains("still declares class `paper-differs`")
        );
    }

    #[test]
    fn every_status_is_reached() {
        let num = spec(Published::Number(1.0), Some(0.1));
        let txt = spec(Published::Text("holds".into()), None);
        let st =
            |s: &ClaimSpec, got: Reproduced| judge("st", s, Profile::Full, &got).unwrap().status;
        let reached = [
            st(&num, Reproduced::Value(1.0)),
            st(
                &num,
                Reproduced::Value(1.0).under_reading("a", [("b", Reproduced::Value(3.0))]),
            ),
            st(&num, Reproduced::Value(3.0)),
            st(&txt, Reproduced::holds(true, "y")),
            st(
                &txt,
                Reproduced::holds(true, "y")
                    .under_reading("a", [("b", Reproduced::holds(false, "n"))]),
            ),
            st(&txt, Reproduced::holds(false, "n")),
            st(
                &txt,
                Reproduced::Unresolved {
                    value: Some(0.5),
                    detail: "one step".into(),
                },
            ),
            st(
                &num,
                Reproduced::not_run("tool x missing; install it with y"),
            ),
        ];
        assert_eq!(reached, Status::ALL);
        for s in Status::ALL {
            assert_eq!(Status::parse(s.as_str()), Some(s));
        }
    }

    #[test]
    fn a_run_that_cannot_judge_explains_itself() {
        let mut s = spec(Published::Text("agrees with tool x".into()), None);
        s.deviation = Some(Deviation {
            class: Class::PaperDiffers,
            why: why("differs when it runs"),
        });
        let r = judge(
            "st",
            &s,
            Profile::Full,
            &Reproduced::not_run("x is not on PATH"),
        )
        .unwrap();
        assert_eq!((r.status, r.class), (Status::NotRun, Some(Class::NotRun)));
        assert_eq!(r.cause_template, "x is not on PATH");
        assert!(r.check_problem().is_none() && !r.status.is_success());
        let u = Reproduced::Unresolved {
            value: Some(0.5),
            detail: "gain of one step".into(),
        };
        let r = judge("st", &s, Profile::Full, &u).unwrap();
        assert_eq!(
            (r.status, r.class),
            (Status::Unresolved, Some(Class::Unresolved))
        );
        assert_eq!(
            (r.cause_template.as_str(), r.reproduced_value),
            ("gain of one step", Some(0.5))
        );
        assert!(r.check_problem().is_none());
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
    fn quick_unresolved_makes_quick_unresolved_whatever_it_found_and_leaves_full_alone() {
        let mut s = spec(Published::Number(1.0), Some(0.1));
        s.quick_unresolved = Some(why("only seven sizes"));
        for got in [2.0, 1.0] {
            let q = judge("st", &s, Profile::Quick, &Reproduced::Value(got)).unwrap();
            assert_eq!(
                (q.status, q.class),
                (Status::Unresolved, Some(Class::Unresolved))
            );
            assert_eq!(q.cause_template, "only seven sizes");
            assert!(q.check_problem().is_none());
        }
        let f = judge("st", &s, Profile::Full, &Reproduced::Value(1.0)).unwrap();
        assert_eq!((f.status, f.class), (Status::Reproduced, None));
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

    #[test]
    fn a_claim_computed_elsewhere_folds_into_its_host_as_a_reading() {
        let spec = |id: &str, from: Vec<ReadingFrom>| ClaimSpec {
            readings_from: from,
            ..ClaimSpec::new(id, Published::Text("t".into()), None, Kind::PaperFinding)
        };
        let host_spec = spec(
            "host",
            vec![ReadingFrom {
                claim: "b/donor".into(),
                reading: "the other way".into(),
            }],
        );
        let host = judge(
            "a",
            &host_spec,
            Profile::Full,
            &Reproduced::holds(false, "no"),
        )
        .unwrap();
        let donor = judge(
            "b",
            &spec("donor", vec![]),
            Profile::Full,
            &Reproduced::holds(true, "yes"),
        )
        .unwrap();
        let other = judge(
            "b",
            &spec("other", vec![]),
            Profile::Full,
            &Reproduced::holds(true, "x"),
        )
        .unwrap();
        let rows = fold_readings_from(vec![host.clone(), donor.clone(), other.clone()]);
        let ids: Vec<&str> = rows.iter().map(|r| r.claim_id.as_str()).collect();
        assert_eq!(ids, ["a/host", "b/other"]);
        let h = &rows[0];
        // the verdict is the host's own, now named as its chosen reading
        assert_eq!((h.status, h.reading.as_str()), (host.status, "as stated"));
        let names: Vec<(&str, bool, Status)> = h
            .readings
            .iter()
            .map(|r| (r.reading.as_str(), r.chosen, r.status))
            .collect();
        assert_eq!(
            names,
            [
                ("as stated", true, host.status),
                ("the other way (b/donor)", false, donor.status)
            ]
        );
        // without the donor's stage in the run, nothing is folded
        let alone = fold_readings_from(vec![host.clone(), other]);
        assert_eq!(alone[0], host);
        // a host with readings of its own keeps them, chosen first
        let read = judge(
            "a",
            &host_spec,
            Profile::Full,
            &Reproduced::holds(false, "p")
                .under_reading("policy", [("q", Reproduced::holds(true, "q"))]),
        )
        .unwrap();
        let rows = fold_readings_from(vec![read.clone(), donor]);
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].readings.len(), 3);
        assert_eq!(rows[0].readings[..2], read.readings[..]);
        assert_eq!(rows[0].reading, read.reading);
        // a passing host whose folded reading fails passes under its reading only
        let passing = judge(
            "a",
            &host_spec,
            Profile::Full,
            &Reproduced::holds(true, "ok"),
        )
        .unwrap();
        let failing = judge(
            "b",
            &spec("donor", vec![]),
            Profile::Full,
            &Reproduced::holds(false, "no"),
        )
        .unwrap();
        let rows = fold_readings_from(vec![passing.clone(), failing]);
        assert_eq!(rows[0].status, Status::HoldsUnderReading);
        // the other claim's own readings come along, after its verdict
        let read_donor = judge(
            "b",
            &spec("donor", vec![]),
            Profile::Full,
            &Reproduced::holds(true, "m")
                .under_reading("metric", [("lit", Reproduced::holds(true, "l"))]),
        )
        .unwrap();
        let rows = fold_readings_from(vec![passing, read_donor]);
        let names: Vec<&str> = rows[0]
            .readings
            .iter()
            .map(|r| r.reading.as_str())
            .collect();
        assert_eq!(
            names,
            [
                "as stated",
                "the other way (b/donor)",
                "the other way (b/donor); lit"
            ]
        );
        assert_eq!(rows[0].status, Status::Holds);
    }
}
