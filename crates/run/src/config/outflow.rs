//! `[outflow]`: grains that pass below a line leave the system (docs/flows.md).
//!
//! * `below` (m): a grain whose centre is below this y at a check of the stop rule
//!   leaves (it must lie below every segment's lower end, so that the line is under the
//!   outlet, not across the column);
//! * `reinsert` (false): put each leaving grain back at rest at `reinsert_height`, at an
//!   x drawn from the seed where it overlaps nothing (a refilled silo);
//! * `reinsert_height` (m): the y of a reinserted grain's centre, by default one
//!   diameter above the highest grain at the start;
//! * `clog_time` (s, 0.2): no grain leaving for this long is a clog (`time.stop =
//!   "clog"` stops the run at the first).

use super::Check;
use crate::error::RunError;
use serde::{Deserialize, Serialize};

/// `[outflow]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutflow {
    /// The line below which grains leave (m).
    pub below: Option<f64>,
    /// Put leaving grains back at the top.
    pub reinsert: Option<bool>,
    /// The height of a reinserted grain's centre (m).
    pub reinsert_height: Option<f64>,
    /// No exit for this long is a clog (s).
    pub clog_time: Option<f64>,
}

/// The clog time when `outflow.clog_time` is not given (s).
pub const CLOG_TIME: f64 = 0.2;

/// `[outflow]`, resolved (run.json's `config.outflow`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutflowSpec {
    /// The line below which grains leave (m).
    pub below: f64,
    /// Put leaving grains back at the top.
    pub reinsert: bool,
    /// The height of a reinserted grain's centre (m); `None`: one diameter above the
    /// highest grain at the start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reinsert_height: Option<f64>,
    /// No exit for this long is a clog (s).
    pub clog_time: f64,
}

/// Checks `[outflow]`.
pub(super) fn outflow(c: &Check, raw: Option<RawOutflow>) -> Result<Option<OutflowSpec>, RunError> {
    let Some(r) = raw else {
        return Ok(None);
    };
    let below = r.below.ok_or_else(|| {
        c.fail(
            "outflow.below",
            "missing: give the y (m) below which grains leave".into(),
        )
    })?;
    let below = c.num("outflow.below", below, true, "a finite y (m)")?;
    let reinsert = r.reinsert.unwrap_or(false);
    if !reinsert && r.reinsert_height.is_some() {
        return Err(c.fail(
            "outflow.reinsert_height",
            "only used with reinsert = true: remove it or set reinsert".into(),
        ));
    }
    let reinsert_height = r
        .reinsert_height
        .map(|h| {
            c.num(
                "outflow.reinsert_height",
                h,
                h > below,
                &format!("a y above outflow.below = {below}"),
            )
        })
        .transpose()?;
    let clog_time = c.positive("outflow.clog_time", r.clog_time.unwrap_or(CLOG_TIME))?;
    Ok(Some(OutflowSpec {
        below,
        reinsert,
        reinsert_height,
        clog_time,
    }))
}

/// Checks the outflow against the walls: its line below every segment's lower end.
pub(super) fn across(c: &Check, spec: &super::RunSpec) -> Result<(), RunError> {
    let Some(o) = &spec.outflow else {
        if spec.time.stop == "clog" {
            return Err(c.fail(
                "time.stop",
                "\"clog\" needs an [outflow] (the grains' exits define a clog)".into(),
            ));
        }
        return Ok(());
    };
    if !o.reinsert && spec.output.frames_every.is_some() {
        return Err(c.fail(
            "output.frames_every",
            "frames of an outflow that removes grains are not built (the grains present are \
             renumbered as others leave, so a contact's (i, j) would name other grains from \
             frame to frame): set outflow.reinsert = true, or remove frames_every"
                .into(),
        ));
    }
    if spec.domain.periodic_y {
        return Err(c.fail(
            "outflow",
            "a bi-periodic cell has nowhere to leave: remove [outflow]".into(),
        ));
    }
    for (k, w) in spec.walls.iter().enumerate() {
        let Some(to) = w.to else { continue };
        let low = w.point[1].min(to[1]);
        if o.below >= low {
            return Err(c.fail(
                "outflow.below",
                format!(
                    "{} is not below the outlet: wall {k} (a segment) reaches down to y = {low}; \
                     the line must be below every segment",
                    o.below
                ),
            ));
        }
    }
    Ok(())
}
