//! `[outflow]`: grains that pass below a line leave the system (docs/flows.md).
//!
//! * `below` (m): a grain whose centre is below this y at a check of the stop rule
//!   leaves (it must lie below every segment's lower end, so that the line is under the
//!   outlet, not across the column);
//! * `reinsert` (false): put each leaving grain back at rest at `reinsert_height`, at an
//!   x drawn from the seed where it overlaps nothing (a refilled silo);
//! * `reinsert_height` (m): the y of a reinserted grain's centre, by default 1.05 d_max
//!   above the column's top at each check (the highest grain, leaving out the grains put
//!   back that are still falling);
//! * `clog_time` (s, 0.2): no grain leaving for this long is a clog (`time.stop =
//!   "clog"` stops the run at the first);
//! * `unclog` ("none"): `"jet"` blows each clog open, as the experiments' air jet: the
//!   grains whose centres lie over the outlet (between its edges, widened by d̄ on each
//!   side) and less than `jet_height` above its lower edge gain an upward velocity
//!   `jet_speed` over `jet_time`, in equal kicks at the checks (one kick when `jet_time`
//!   is shorter than a check's interval); a jet that opens nothing is blown again after
//!   `clog_time`.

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
    /// "none" or "jet".
    pub unclog: Option<String>,
    /// The jet's upward velocity (m/s).
    pub jet_speed: Option<f64>,
    /// The jet's duration (s).
    pub jet_time: Option<f64>,
    /// The jet's reach above the outlet (m).
    pub jet_height: Option<f64>,
}

/// A jet's velocity when `outflow.jet_speed` is not given (m/s).
pub const JET_SPEED: f64 = 1.0;
/// A jet's duration when `outflow.jet_time` is not given (s).
pub const JET_TIME: f64 = 0.01;

/// The air jet that blows a clog open (`[outflow] unclog = "jet"`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JetSpec {
    /// The upward velocity each grain in its reach gains (m/s).
    pub speed: f64,
    /// Over how long (s).
    pub time: f64,
    /// Its reach above the outlet's lower edge (m); `None`: 4 d̄.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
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
    /// The height of a reinserted grain's centre (m); `None`: 1.05 d_max above the
    /// column's top at each check.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reinsert_height: Option<f64>,
    /// No exit for this long is a clog (s).
    pub clog_time: f64,
    /// The jet that blows each clog open (`unclog = "jet"`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jet: Option<JetSpec>,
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
    let unclog = c.choice(
        "outflow.unclog",
        r.unclog.unwrap_or_else(|| "none".into()),
        &["none", "jet"],
    )?;
    let jet = if unclog == "jet" {
        Some(JetSpec {
            speed: c.positive("outflow.jet_speed", r.jet_speed.unwrap_or(JET_SPEED))?,
            time: c.positive("outflow.jet_time", r.jet_time.unwrap_or(JET_TIME))?,
            height: r
                .jet_height
                .map(|h| c.positive("outflow.jet_height", h))
                .transpose()?,
        })
    } else {
        for (key, given) in [
            ("jet_speed", r.jet_speed.is_some()),
            ("jet_time", r.jet_time.is_some()),
            ("jet_height", r.jet_height.is_some()),
        ] {
            if given {
                return Err(c.fail(
                    &format!("outflow.{key}"),
                    "only used with unclog = \"jet\": remove it or set unclog".into(),
                ));
            }
        }
        None
    };
    Ok(Some(OutflowSpec {
        below,
        reinsert,
        reinsert_height,
        clog_time,
        jet,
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
    if o.jet.is_some() && spec.time.stop == "clog" {
        return Err(c.fail(
            "outflow.unclog",
            "a jet blows every clog open, so time.stop = \"clog\" would stop at the first \
             anyway: use stop = \"max_time\" with the jet, or no jet"
                .into(),
        ));
    }
    if o.jet.is_some() && spec.walls.iter().filter(|w| w.to.is_some()).count() < 2 {
        return Err(c.fail(
            "outflow.unclog",
            "the jet blows over an outlet, the gap between two segment walls: give two \
             [[wall]] segments"
                .into(),
        ));
    }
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
