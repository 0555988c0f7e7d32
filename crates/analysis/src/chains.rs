//! Force chains identified by the algorithm of Peters, Muthuswamy, Wibowo & Tordesillas,
//! PRE 72, 041307 (2005).
//!
//! 1. Per-grain stress σ_p = (1/πR_p²) Σ_c F_c ⊗ r_c / 2 ([`crate::stress::grain_stress`]); its major
//!    (most compressive) principal stress σ₁ and direction v̂_p give the load vector σ₁ v̂_p.
//! 2. Candidates: grains with σ₁ above the mean σ₁ over all grains.
//! 3. From each candidate p, on each side of its load vector (r·v̂ > 0 and < 0), the candidate
//!    neighbour q (grain–grain contact) whose branch vector makes the smallest angle with v̂_p is
//!    chosen, if that angle is ≤ the threshold and the branch vector is also within the threshold
//!    of q's own load vector. p and q are linked when each chose the other.
//! 4. Chains are the connected sets of linked grains with ≥ `min_grains` grains (paths, as every
//!    grain has at most two links).

use serde::Serialize;

use crate::forces::angle_to_gravity;
use crate::frame::Frame;
use crate::stress::grain_stress;

/// One identified chain.
#[derive(Debug, Clone, Serialize)]
pub struct Chain {
    /// Grain ids, in order along the chain from one end.
    pub grains: Vec<usize>,
    /// Orientation: angle (deg) of the chain's major axis (gyration tensor of the unwrapped centres)
    /// to gravity, folded into [0, 90].
    pub angle_to_gravity_deg: f64,
}

/// Bin of the chain-length histogram.
#[derive(Debug, Clone, Serialize)]
pub struct LengthCount {
    /// Chain length (grains).
    pub length: usize,
    /// Number of chains of that length.
    pub count: usize,
}

/// Chains found by the Peters algorithm.
#[derive(Debug, Clone, Serialize)]
pub struct Chains {
    /// Number of chains.
    pub count: usize,
    /// Histogram of chain lengths in grains, from `min_grains` to the longest.
    pub length_histogram: Vec<LengthCount>,
    /// Mean length (grains).
    pub mean_length: Option<f64>,
    /// Mean orientation of the chains' major axes to gravity (deg, in [0, 90]).
    pub mean_orientation_deg: Option<f64>,
    /// Fraction of grains that belong to a chain.
    pub grain_fraction: f64,
    /// Mean σ₁ over all grains (N/m), the candidate threshold.
    pub mean_major_stress: f64,
    /// Candidate grains (σ₁ above the mean).
    pub n_candidates: usize,
    /// Alignment threshold (deg).
    pub angle_threshold_deg: f64,
    /// Minimum chain length (grains).
    pub min_grains: usize,
    /// The chains (not serialised in analysis.json; see chains.csv).
    #[serde(skip)]
    pub chains: Vec<Chain>,
    /// The rule.
    pub rule: String,
}

/// Runs the Peters et al. 2005 algorithm (see the module documentation).
pub fn peters_chains(frame: &Frame, angle_threshold_deg: f64, min_grains: usize) -> Chains {
    let n = frame.grains.len();
    let sig = grain_stress(frame);
    let principal: Vec<(f64, [f64; 2])> = sig
        .iter()
        .map(|t| {
            let (s1, _, phi) = t.principal();
            (s1, [phi.cos(), phi.sin()])
        })
        .collect();
    let mean = if n > 0 {
        principal.iter().map(|p| p.0).sum::<f64>() / n as f64
    } else {
        0.0
    };
    let cand: Vec<bool> = principal.iter().map(|p| p.0 > mean && p.0 > 0.0).collect();
    let cos_thr = angle_threshold_deg.to_radians().cos();
    // choice[p] = [best on + side, best on − side] as (cos of angle, neighbour).
    let mut choice: Vec<[Option<(f64, usize)>; 2]> = vec![[None, None]; n];
    for c in &frame.contacts {
        let (Some(j), Some(r)) = (c.j, frame.branch(c)) else {
            continue;
        };
        if !(cand[c.i] && cand[j]) {
            continue;
        }
        let l = r[0].hypot(r[1]);
        if l == 0.0 {
            continue;
        }
        let rh = [r[0] / l, r[1] / l];
        let (vi, vj) = (principal[c.i].1, principal[j].1);
        let ci = rh[0] * vi[0] + rh[1] * vi[1];
        let cj = rh[0] * vj[0] + rh[1] * vj[1];
        if ci.abs() < cos_thr || cj.abs() < cos_thr {
            continue;
        }
        // From i the neighbour lies along +r, from j along −r.
        for (p, q, cp) in [(c.i, j, ci), (j, c.i, -cj)] {
            let side = usize::from(cp < 0.0);
            let a = cp.abs();
            let better = match choice[p][side] {
                None => true,
                Some((b, qq)) => a > b || (a == b && q < qq),
            };
            if better {
                choice[p][side] = Some((a, q));
            }
        }
    }
    let chose = |p: usize, q: usize| choice[p].iter().any(|s| s.is_some_and(|(_, x)| x == q));
    let mut links: Vec<Vec<usize>> = vec![Vec::new(); n];
    for p in 0..n {
        for (_, q) in choice[p].iter().flatten() {
            if p < *q && chose(*q, p) {
                links[p].push(*q);
                links[*q].push(p);
            }
        }
    }
    // Connected components in id order; walk each from an end.
    let mut seen = vec![false; n];
    let mut chains = Vec::new();
    for s in 0..n {
        if seen[s] || links[s].is_empty() {
            continue;
        }
        let mut comp = Vec::new();
        let mut stack = vec![s];
        seen[s] = true;
        while let Some(p) = stack.pop() {
            comp.push(p);
            for &q in &links[p] {
                if !seen[q] {
                    seen[q] = true;
                    stack.push(q);
                }
            }
        }
        if comp.len() < min_grains {
            continue;
        }
        comp.sort_unstable();
        let start = comp
            .iter()
            .copied()
            .find(|&p| links[p].len() == 1)
            .unwrap_or(comp[0]);
        let mut order = vec![start];
        let mut pos = vec![[frame.grains[start].x, frame.grains[start].y]];
        let (mut prev, mut cur) = (usize::MAX, start);
        while let Some(&next) = links[cur].iter().filter(|&&q| q != prev).min() {
            if next == start || order.len() >= comp.len() {
                break;
            }
            let last = pos[pos.len() - 1];
            let (gc, gn) = (&frame.grains[cur], &frame.grains[next]);
            let [dx, dy] = frame.min_image_xy(gn.x - gc.x, gn.y - gc.y);
            pos.push([last[0] + dx, last[1] + dy]);
            order.push(next);
            prev = cur;
            cur = next;
        }
        chains.push(Chain {
            grains: order,
            angle_to_gravity_deg: major_axis_angle(&pos),
        });
    }
    let count = chains.len();
    let max_len = chains.iter().map(|c| c.grains.len()).max().unwrap_or(0);
    let length_histogram = if count == 0 {
        Vec::new()
    } else {
        (min_grains..=max_len)
            .map(|l| LengthCount {
                length: l,
                count: chains.iter().filter(|c| c.grains.len() == l).count(),
            })
            .collect()
    };
    let in_chain: usize = chains.iter().map(|c| c.grains.len()).sum();
    Chains {
        count,
        length_histogram,
        mean_length: (count > 0).then(|| in_chain as f64 / count as f64),
        mean_orientation_deg: (count > 0)
            .then(|| chains.iter().map(|c| c.angle_to_gravity_deg).sum::<f64>() / count as f64),
        grain_fraction: if n > 0 { in_chain as f64 / n as f64 } else { 0.0 },
        mean_major_stress: mean,
        n_candidates: cand.iter().filter(|c| **c).count(),
        angle_threshold_deg,
        min_grains,
        chains,
        rule: "Peters et al. 2005: per-grain stress, candidates with major principal stress above the mean, \
               links to the best-aligned candidate neighbour on each side of the load vector, the branch \
               vector within the threshold of both grains' load vectors, mutual choice; chains >= min_grains"
            .into(),
    }
}

fn major_axis_angle(pos: &[[f64; 2]]) -> f64 {
    let n = pos.len() as f64;
    let (mx, my) = pos
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p[0] / n, b + p[1] / n));
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in pos {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let phi = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    angle_to_gravity([phi.cos(), phi.sin()]).to_degrees()
}
