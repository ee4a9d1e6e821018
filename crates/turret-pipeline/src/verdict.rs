//! What a claim is and why a row does not pass: the claim's [`Kind`] and
//! [`PublishedSource`], a non-passing row's [`Class`], and the [`Group`]s in
//! which `turret check` and the report show the ledger, with their counts
//! (a row's group and the counts are computed in [`crate::claims`], beside
//! the row, so this vocabulary imports nothing of the framework).
//!
//! A reviewer reads the ledger to learn what the paper got right. That needs
//! three things kept apart: the paper's own numbers and findings against the
//! project's consistency checks (kind), a number the paper prints against one
//! the project derived (published source), and, for every row that does not
//! pass, whether the paper differs from an independent computation, the
//! verdict follows a choice the paper leaves open, this run cannot decide
//! it, a tool was missing, or nobody knows yet (class).

use serde::{Deserialize, Serialize};

/// Defines a kebab-case enum with `ALL`, `as_str` and `parse`.
macro_rules! named_enum {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $v:ident = $s:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "kebab-case")]
        pub enum $name { $($(#[$vm])* $v),+ }

        impl $name {
            pub const ALL: &'static [$name] = &[$($name::$v),+];
            pub fn as_str(self) -> &'static str {
                match self { $($name::$v => $s),+ }
            }
            pub fn parse(s: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|x| x.as_str() == s)
            }
            /// The accepted spellings, for error messages.
            pub fn expected() -> String {
                Self::ALL.iter().map(|x| format!("`{}`", x.as_str())).collect::<Vec<_>>().join(", ")
            }
        }
    };
}

named_enum! {
    /// What a claim is, so that the paper's results are counted apart from
    /// the project's own checks.
    Kind {
        /// A number or formula the paper prints (a formula is judged by a
        /// residual, whose published 0 is then `derived`).
        PaperValue = "paper-value",
        /// A qualitative statement of the paper.
        PaperFinding = "paper-finding",
        /// A check of the project's own derivation or model that cannot
        /// contradict the paper (a robustness sweep, a unit identity, a
        /// cross-check against another tool).
        Consistency = "consistency",
    }
}

named_enum! {
    /// Where a claim's published value comes from.
    PublishedSource {
        /// Printed in the paper.
        Paper = "paper",
        /// Derived by the project (a residual of a printed formula, an angle
        /// computed from a printed limit): the paper prints no such number.
        Derived = "derived",
    }
}

named_enum! {
    /// Why a row does not pass.
    Class {
        /// An independent computation here disagrees with what the paper
        /// prints; the cause names the method.
        PaperDiffers = "paper-differs",
        /// The verdict follows a choice the paper leaves open; the cause
        /// names the choice and the evidence holds the verdict under it.
        ModelDependent = "model-dependent",
        /// This profile's resolution cannot decide the claim (a margin within
        /// one search step, a sample too small); the cause says what would.
        Unresolved = "unresolved",
        /// An external tool or input is missing; set by the run, never
        /// declared, and the cause says which and how to get it.
        NotRun = "not-run",
        /// Nobody has shown why: allowed, but listed first as an open question.
        Unexplained = "unexplained",
    }
}

impl Class {
    /// The classes a TOML may declare (`not-run` is the run's to say).
    pub fn declarable(self) -> bool {
        self != Class::NotRun
    }
}

named_enum! {
    /// The groups of the ledger as `turret check` and the report show them,
    /// in that order: the open questions first, then the passing rows, then
    /// each class.
    Group {
        Unexplained = "unexplained",
        Reproduced = "reproduced",
        UnderReading = "reproduced under a reading",
        PaperDiffers = "paper differs",
        ModelDependent = "model-dependent",
        Unresolved = "unresolved",
        NotRun = "not run",
    }
}

impl Group {
    /// The groups of passing rows.
    pub fn is_success(self) -> bool {
        matches!(self, Group::Reproduced | Group::UnderReading)
    }

    /// The groups in the order of the summary line (the order: the
    /// passing rows first, the open questions last); the row listing puts
    /// [`Group::Unexplained`] first instead (see `Group::ALL`).
    pub const SUMMARY_ORDER: [Group; 7] = [
        Group::Reproduced,
        Group::UnderReading,
        Group::PaperDiffers,
        Group::ModelDependent,
        Group::Unresolved,
        Group::NotRun,
        Group::Unexplained,
    ];
}

/// Counts of the ledger by kind and by group, and by both.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Summary {
    pub total: usize,
    /// `by_kind[k]` for `Kind::ALL[k]`.
    pub by_kind: Vec<usize>,
    /// `by_group[g]` for `Group::SUMMARY_ORDER[g]`.
    pub by_group: Vec<usize>,
    /// `cells[k][g]`: rows of kind `k` in group `g`.
    pub cells: Vec<Vec<usize>>,
}

impl Summary {
    /// The one-line summary: the total, the count of each kind, then of each
    /// group (a group with no rows is still named, with 0).
    pub fn line(&self) -> String {
        let kinds = Kind::ALL
            .iter()
            .zip(&self.by_kind)
            .map(|(k, n)| format!("{n} {}", k.as_str()))
            .collect::<Vec<_>>()
            .join(", ");
        let groups = Group::SUMMARY_ORDER
            .iter()
            .zip(&self.by_group)
            .map(|(g, n)| format!("{n} {}", g.as_str()))
            .collect::<Vec<_>>()
            .join(", ");
        format!("{} claims ({kinds}): {groups}", self.total)
    }
}
