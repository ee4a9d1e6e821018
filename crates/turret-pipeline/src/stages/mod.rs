//! The stage registry: every stage, in the paper's order.

use crate::stage::DynStage;

/// All stages, in paper order (the report follows this order).
pub fn registry() -> Vec<&'static dyn DynStage> {
    vec![]
}
