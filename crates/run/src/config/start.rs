//! How a run starts among its drivers: `[start] remove_overlapping`, and the check
//! that the grains are clear of every wall and body (those that overlap one are
//! refused, naming them, or removed when `remove_overlapping = true`).

use super::RunSpec;
use crate::error::RunError;
use forcechain_core::Particles;
use serde::{Deserialize, Serialize};

/// `[start]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStart {
    /// Remove the grains that overlap a wall or a body at the start.
    pub remove_overlapping: Option<bool>,
}

/// `[start]`, resolved (run.json's `config.start`, written only when on).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StartSpec {
    /// Remove the grains that overlap a wall or a body at the start, instead of
    /// refusing the run.
    pub remove_overlapping: bool,
}

impl StartSpec {
    /// `true` when nothing is asked (not written to run.json then).
    pub fn is_default(&self) -> bool {
        !self.remove_overlapping
    }

    pub(super) fn from_raw(raw: Option<RawStart>) -> Self {
        StartSpec {
            remove_overlapping: raw.and_then(|r| r.remove_overlapping).unwrap_or(false),
        }
    }
}

/// Per wall and body of `spec` that a grain of `p` overlaps: its key in the
/// configuration file and the grains (increasing).
fn overlaps(spec: &RunSpec, p: &Particles, kept: &[usize]) -> Vec<(String, Vec<usize>)> {
    let mut out = Vec::new();
    let sides = if spec.domain.sides.is_some() { 2 } else { 0 };
    for (k, w) in spec.walls.iter().enumerate() {
        if kept.contains(&k) {
            continue;
        }
        let domain = forcechain_core::Domain {
            width: spec.domain.periodic.then_some(spec.domain.width),
            floor: forcechain_core::Floor::None,
            gravity: 0.0,
            height: None,
            motion: Default::default(),
        };
        let hit: Vec<usize> = (0..p.len())
            .filter(|&i| {
                let d = match w.to {
                    // a segment: the distance from its nearest point
                    Some(to) => {
                        let s = [to[0] - w.point[0], to[1] - w.point[1]];
                        forcechain_core::walls::segment_contact(
                            &domain, w.point, s, w.normal, p.x[i], p.y[i],
                        )
                        .2
                    }
                    None => {
                        (p.x[i] - w.point[0]) * w.normal[0] + (p.y[i] - w.point[1]) * w.normal[1]
                    }
                };
                p.is_mobile(i) && d < p.radius[i]
            })
            .collect();
        if !hit.is_empty() {
            let key = match k.checked_sub(sides) {
                Some(t) => format!("wall[{t}]"),
                None => "domain.sides".into(),
            };
            out.push((key, hit));
        }
    }
    let width = spec.domain.periodic.then_some(spec.domain.width);
    for (b, body) in spec.bodies.iter().enumerate() {
        let hit = super::bodies::overlapping(body, p, width);
        if !hit.is_empty() {
            out.push((format!("body[{b}]"), hit));
        }
    }
    out
}

/// The grains to remove at the start: none when every grain is clear of every wall
/// and body; those that overlap one with `[start] remove_overlapping = true`;
/// otherwise a refusal (exit code 2) naming the grains, the wall's or body's key in
/// `spec`'s file and where the grains come from (`source`). The walls of `kept` (walls
/// of a pile that the run continues, with their contacts) are not checked.
pub fn grains_to_remove(
    spec: &RunSpec,
    p: &Particles,
    source: &str,
    kept: &[usize],
) -> Result<Vec<usize>, RunError> {
    let hits = overlaps(spec, p, kept);
    if spec.start.remove_overlapping {
        let mut all: Vec<usize> = hits.into_iter().flat_map(|(_, h)| h).collect();
        all.sort_unstable();
        all.dedup();
        return Ok(all);
    }
    let Some((key, hit)) = hits.into_iter().next() else {
        return Ok(Vec::new());
    };
    let first = hit[0];
    let list: Vec<String> = hit.iter().take(5).map(|i| i.to_string()).collect();
    let more = if hit.len() > 5 {
        format!(" and {} more", hit.len() - 5)
    } else {
        String::new()
    };
    let what = if key.starts_with("body") {
        "body"
    } else {
        "wall"
    };
    let (x, y) = (p.x[first], p.y[first]);
    Err(RunError::Invalid {
        path: spec.path.clone(),
        key,
        message: format!(
            "grains {}{more} of {source} overlap this {what} at the start (grain {first} at \
             ({x}, {y})): move the {what} or the grains, or set [start] remove_overlapping = true",
            list.join(", ")
        ),
    })
}
