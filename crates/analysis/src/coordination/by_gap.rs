//! Coordination from the grain positions: pairs whose surface gap g_ij = |r_ij| − R_i − R_j
//! (minimum image in x) is below a threshold count as contacts, g < 0 being the touching pairs.
//!
//! Why (docs/analysis.md): the paper's z = 3.8 at μ = 0.75 may count near contacts; counting
//! pairs with g < 10⁻³ d or 10⁻² d raises z on a settled pile. Pairs are found with a cell list
//! (cells at least 2 R_max + the largest threshold wide, periodic in x), so the cost is O(N).
//!
//! The floor counts as in the listed coordination: when the frame lists floor contacts (j = −1,
//! a flat floor), its level y_w is the mean contact-point y of those contacts and a grain counts
//! a floor contact when y − R − y_w is below the threshold; with no listed floor contact (a rough
//! floor, made of fixed grains that are ordinary grains here, or no floor) nothing is added.

use serde::Serialize;

use super::remove_rattlers;
use crate::frame::Frame;

/// The thresholds of `coordination.by_gap`, in mean diameters d.
pub const GAP_LEVELS_D: [f64; 3] = [0.0, 1e-3, 1e-2];

/// The rule, stated in analysis.json.
pub const BY_GAP_RULE: &str = "a pair (i, j) counts when its surface gap |r_ij| - R_i - R_j \
(minimum image in x, from grains.csv) is below gap_below_d * d (d the mean diameter; strictly \
below, so 0 means overlapping); a grain counts the flat floor when y - R - y_floor is below the \
same threshold, y_floor the mean contact-point y of the listed floor contacts (no floor term \
without listed floor contacts); rattlers removed as in `rule`";

/// z at one gap threshold.
#[derive(Debug, Clone, Serialize)]
pub struct GapLevel {
    /// The threshold in mean diameters.
    pub gap_below_d: f64,
    /// The threshold (m).
    pub gap_below_m: f64,
    /// Grain pairs with a gap below the threshold.
    pub n_pairs: usize,
    /// Grains within the threshold of the floor.
    pub n_floor: usize,
    /// ⟨z⟩ over all grains.
    pub mean: f64,
    /// ⟨z⟩ over non-rattlers, counting only pairs among non-rattlers (and the floor).
    pub mean_without_rattlers: f64,
    /// Rattlers / all grains.
    pub rattler_fraction: f64,
    /// Number of rattlers.
    pub n_rattlers: usize,
}

/// `coordination.by_gap`.
#[derive(Debug, Clone, Serialize)]
pub struct ByGap {
    /// The rule ([`BY_GAP_RULE`]).
    pub rule: String,
    /// Floor level used (m), `None` when no floor contact is listed.
    pub floor_y_m: Option<f64>,
    /// Grain–grain contacts listed in contacts.csv (compare `n_pairs` at gap_below_d = 0).
    pub listed_grain_grain_contacts: usize,
    /// One entry per threshold, in increasing order.
    pub levels: Vec<GapLevel>,
}

/// All pairs i < j with gap below `max_gap` (m), as (i, j, gap), by a cell list.
pub fn near_pairs(frame: &Frame, max_gap: f64) -> Vec<(usize, usize, f64)> {
    let g = &frame.grains;
    if g.len() < 2 {
        return Vec::new();
    }
    let r_max = g.iter().map(|g| g.radius).fold(0.0, f64::max);
    let cell = 2.0 * r_max + max_gap.max(0.0);
    let nx = ((frame.width / cell).floor() as usize).max(1);
    let cw = frame.width / nx as f64;
    // in a bi-periodic cell the rows span [0, H) exactly and wrap, as the columns do
    let (y0, ny, ch) = match frame.height {
        Some(h) => (0.0, ((h / cell).floor() as usize).max(1), None),
        None => {
            let y0 = g.iter().map(|g| g.y).fold(f64::INFINITY, f64::min);
            let ny = g
                .iter()
                .map(|g| ((g.y - y0) / cell) as usize)
                .max()
                .unwrap_or(0)
                + 1;
            (y0, ny, Some(cell))
        }
    };
    let row_h = ch.unwrap_or_else(|| frame.height.unwrap_or(1.0) / ny as f64);
    let cx_of = |x: f64| ((frame.wrap_x(x) / cw) as usize).min(nx - 1);
    let cy_of = |y: f64| (((y - y0) / row_h).max(0.0) as usize).min(ny - 1);
    let periodic_y = frame.height.is_some();
    if periodic_y && (nx < 3 || ny < 3) {
        // a cell too small for the wrapped 3 × 3 search: every pair
        let mut out = Vec::new();
        for i in 0..g.len() {
            for j in i + 1..g.len() {
                let [dx, dy] = frame.min_image_xy(g[j].x - g[i].x, g[j].y - g[i].y);
                let gap = dx.hypot(dy) - g[i].radius - g[j].radius;
                if gap < max_gap {
                    out.push((i, j, gap));
                }
            }
        }
        return out;
    }
    // each row searched with its column centre (across a sheared seam, x_i ∓ δ)
    let mut rows: Vec<(usize, usize)> = Vec::with_capacity(3);
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); nx * ny];
    for (k, gr) in g.iter().enumerate() {
        cells[cy_of(gr.y) * nx + cx_of(gr.x)].push(k);
    }
    let mut cols: Vec<usize> = Vec::with_capacity(3);
    let mut out = Vec::new();
    for (i, gi) in g.iter().enumerate() {
        let (cx, cy) = (cx_of(gi.x), cy_of(gi.y));
        rows.clear();
        if periodic_y {
            for d in [ny - 1, 0, 1] {
                let r = (cy + d) % ny;
                // beyond the top the images above (at x + δ), below the bottom those below
                let centre = if cy + d >= ny && d == 1 {
                    cx_of(gi.x - frame.shift)
                } else if cy + d < ny && d == ny - 1 && cy == 0 {
                    cx_of(gi.x + frame.shift)
                } else {
                    cx
                };
                if !rows.iter().any(|&(q, _)| q == r) {
                    rows.push((r, centre));
                }
            }
        } else {
            rows.extend((cy.saturating_sub(1)..=(cy + 1).min(ny - 1)).map(|r| (r, cx)));
        }
        for &(yy, centre) in &rows {
            cols.clear();
            for d in [nx - 1, 0, 1] {
                let c = (centre + d) % nx;
                if !cols.contains(&c) {
                    cols.push(c);
                }
            }
            for &c in &cols {
                for &j in &cells[yy * nx + c] {
                    if j <= i {
                        continue;
                    }
                    let gj = &g[j];
                    let [dx, dy] = frame.min_image_xy(gj.x - gi.x, gj.y - gi.y);
                    let dist = dx.hypot(dy);
                    let gap = dist - gi.radius - gj.radius;
                    if gap < max_gap {
                        out.push((i, j, gap));
                    }
                }
            }
        }
    }
    out.sort_by_key(|p| (p.0, p.1));
    out
}

/// z with and without rattlers at each threshold of `levels_d` (in mean diameters).
pub fn by_gap(frame: &Frame, levels_d: &[f64]) -> ByGap {
    let n = frame.grains.len();
    let d = frame.mean_diameter();
    let top = levels_d.iter().copied().fold(0.0, f64::max) * d;
    // The pairs below the largest threshold, filtered per level by the same strict "<".
    let pairs = near_pairs(frame, top);
    let floor: Vec<f64> = frame
        .contacts
        .iter()
        .filter(|c| c.j.is_none())
        .map(|c| c.cy)
        .collect();
    let floor_y = (!floor.is_empty()).then(|| floor.iter().sum::<f64>() / floor.len() as f64);
    let levels = levels_d
        .iter()
        .map(|&ld| {
            let thr = ld * d;
            let mut z = vec![0usize; n];
            let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); n];
            let mut n_pairs = 0;
            for &(i, j, gap) in &pairs {
                if gap < thr {
                    n_pairs += 1;
                    z[i] += 1;
                    z[j] += 1;
                    nbrs[i].push(j);
                    nbrs[j].push(i);
                }
            }
            let mut n_floor = 0;
            if let Some(yf) = floor_y {
                for (k, g) in frame.grains.iter().enumerate() {
                    if g.y - g.radius - yf < thr {
                        z[k] += 1;
                        n_floor += 1;
                    }
                }
            }
            let (zr, rattler) = remove_rattlers(&z, &nbrs);
            let kept: Vec<usize> = (0..n).filter(|&k| !rattler[k]).map(|k| zr[k]).collect();
            let mean_of = |v: &[usize]| {
                if v.is_empty() {
                    0.0
                } else {
                    v.iter().sum::<usize>() as f64 / v.len() as f64
                }
            };
            GapLevel {
                gap_below_d: ld,
                gap_below_m: thr,
                n_pairs,
                n_floor,
                mean: mean_of(&z),
                mean_without_rattlers: mean_of(&kept),
                rattler_fraction: if n > 0 {
                    (n - kept.len()) as f64 / n as f64
                } else {
                    0.0
                },
                n_rattlers: n - kept.len(),
            }
        })
        .collect();
    ByGap {
        rule: BY_GAP_RULE.into(),
        floor_y_m: floor_y,
        listed_grain_grain_contacts: frame.contacts.iter().filter(|c| c.j.is_some()).count(),
        levels,
    }
}
