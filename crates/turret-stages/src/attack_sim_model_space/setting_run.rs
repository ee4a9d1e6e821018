//! One setting of the design, run and judged ([`SettingRun`]): what the
//! analysis, the tables and the recording read.

use super::design::Setting;
use crate::attack_sim::sweep::SearchSummary;

/// One setting, run and judged.
pub struct SettingRun {
    pub setting: Setting,
    pub results: Vec<SearchSummary>,
    /// (finding, holds, detail) for each of `findings`, in that order; empty
    /// for a degenerate setting.
    pub verdicts: Vec<(String, bool, String)>,
}

impl SettingRun {
    /// Counted in the shares: a design setting that is not degenerate.
    pub fn counted(&self) -> bool {
        !self.setting.is_default() && self.setting.degenerate.is_none()
    }

    pub fn holds(&self, finding: usize) -> bool {
        self.verdicts.get(finding).is_some_and(|v| v.1)
    }

    /// Every finding holds (false for a degenerate setting).
    pub fn all_hold(&self) -> bool {
        !self.verdicts.is_empty() && self.verdicts.iter().all(|v| v.1)
    }
}
