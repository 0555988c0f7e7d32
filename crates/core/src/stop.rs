//! When a run stops: the `static` rule and its tracker.
//!
//! The pile is static when, at every check over a window of simulated time,
//! the mean kinetic energy per grain is below `kinetic` (in units of m g d of
//! the mean grain), the unbalanced force ratio is below `unbalanced`, and, if
//! set, the worst per-grain imbalance |ΣF + m g|/(m g) of grains with two or
//! more contacts is below `max_imbalance`. In a bi-periodic cell the energy
//! scale is p d² instead of m g d, and a pressure-servoed cell must also hold
//! its mean stress within [`PRESSURE_TOLERANCE`] of the target. A single quiet sample is not enough:
//! a settled pile rings, and its kinetic energy passes near zero at turning
//! points (see the LAMMPS peer's notes).

use crate::world::Diagnostics;
use serde::{Deserialize, Serialize};

/// A servoed cell is static only with |p − p_t| ≤ this × p_t.
pub const PRESSURE_TOLERANCE: f64 = 0.01;

/// Thresholds of the `static` rule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StaticRule {
    /// Mean kinetic energy per grain / (m g d) must stay below this.
    pub kinetic: f64,
    /// Unbalanced force ratio must stay below this.
    pub unbalanced: f64,
    /// Optional bound on max |ΣF + m g|/(m g) over grains with ≥ 2 contacts.
    pub max_imbalance: Option<f64>,
    /// Simulated time over which every check must pass (s).
    pub window: f64,
}

impl StaticRule {
    /// Whether one sample passes.
    pub fn passes(&self, d: &Diagnostics) -> bool {
        d.kinetic_per_grain_mgd < self.kinetic
            && d.unbalanced_force_ratio < self.unbalanced
            && self.max_imbalance.is_none_or(|m| d.max_imbalance_mg < m)
            && d.pressure_error <= PRESSURE_TOLERANCE
    }
}

/// Tracks since when the rule has held without a break.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StaticTracker {
    /// Simulated time of the first passing check of the current quiet stretch.
    pub since: Option<f64>,
}

impl StaticTracker {
    /// Records a check at simulated time `t`; returns `true` once the rule has held for the window.
    pub fn record(&mut self, rule: &StaticRule, d: &Diagnostics, t: f64) -> bool {
        if rule.passes(d) {
            let since = *self.since.get_or_insert(t);
            t - since >= rule.window
        } else {
            self.since = None;
            false
        }
    }
}
