//! Coordination numbers and rattlers.

use serde::Serialize;

use crate::frame::Frame;

pub mod by_gap;

pub use by_gap::{ByGap, GAP_LEVELS_D};

/// The rattler rule, stated in the output.
pub const RATTLER_RULE: &str =
    "a grain with fewer than 2 contacts is a rattler; rattlers are removed \
iteratively (their contacts no longer count for their neighbours) until none is left; every listed \
contact counts, floor-wall contacts included";

/// One bin of the coordination histogram.
#[derive(Debug, Clone, Serialize)]
pub struct ZBin {
    /// Number of contacts z.
    pub z: usize,
    /// Grains with z contacts.
    pub count: usize,
    /// count / number of grains in the histogram.
    pub fraction: f64,
}

/// Coordination statistics with and without rattlers.
#[derive(Debug, Clone, Serialize)]
pub struct Coordination {
    /// ⟨z⟩ over all grains, z_i = number of contacts of grain i (wall contacts count).
    pub mean: f64,
    /// The most frequent z (smallest on a tie).
    pub peak: usize,
    /// ⟨z⟩ over non-rattlers, counting only contacts among non-rattlers (and walls).
    pub mean_without_rattlers: f64,
    /// The most frequent z among non-rattlers.
    pub peak_without_rattlers: usize,
    /// Rattlers / all grains.
    pub rattler_fraction: f64,
    /// Number of rattlers.
    pub n_rattlers: usize,
    /// Histogram of z over all grains.
    pub histogram: Vec<ZBin>,
    /// Histogram of z over non-rattlers.
    pub histogram_without_rattlers: Vec<ZBin>,
    /// The rattler rule.
    pub rule: String,
    /// z counting the pairs whose surface gap is below 0, 10⁻³ d and 10⁻² d (from positions).
    pub by_gap: ByGap,
    /// Per grain, whether it is a rattler (not serialised).
    #[serde(skip)]
    pub rattler: Vec<bool>,
    /// Per grain z with rattlers (not serialised).
    #[serde(skip)]
    pub z: Vec<usize>,
}

fn histogram(zs: &[usize]) -> (Vec<ZBin>, usize, f64) {
    let zmax = zs.iter().copied().max().unwrap_or(0);
    let mut counts = vec![0usize; zmax + 1];
    for &z in zs {
        counts[z] += 1;
    }
    let n = zs.len().max(1) as f64;
    let peak = (0..counts.len()).fold(0, |b, k| if counts[k] > counts[b] { k } else { b });
    let mean = zs.iter().sum::<usize>() as f64 / n;
    let bins = counts
        .iter()
        .enumerate()
        .map(|(z, &count)| ZBin {
            z,
            count,
            fraction: count as f64 / n,
        })
        .collect();
    (bins, peak, mean)
}

/// The iterative rattler removal of [`RATTLER_RULE`]: from the contact counts `z` (floor
/// contacts included) and the grain neighbours `nbrs`, returns each grain's count among
/// non-rattlers and whether it is a rattler.
pub fn remove_rattlers(z: &[usize], nbrs: &[Vec<usize>]) -> (Vec<usize>, Vec<bool>) {
    let n = z.len();
    let mut zr = z.to_vec();
    let mut rattler = vec![false; n];
    let mut queue: Vec<usize> = (0..n).filter(|&k| zr[k] < 2).collect();
    while let Some(k) = queue.pop() {
        if rattler[k] {
            continue;
        }
        rattler[k] = true;
        for &q in &nbrs[k] {
            if !rattler[q] {
                zr[q] -= 1;
                if zr[q] < 2 {
                    queue.push(q);
                }
            }
        }
    }
    (zr, rattler)
}

/// Counts contacts per grain and removes rattlers iteratively ([`RATTLER_RULE`]).
pub fn coordination(frame: &Frame) -> Coordination {
    let n = frame.grains.len();
    let mut z = vec![0usize; n];
    for c in &frame.contacts {
        z[c.i] += 1;
        if let Some(j) = c.j {
            z[j] += 1;
        }
    }
    // Neighbour lists for the iterative removal.
    let mut nbrs: Vec<Vec<usize>> = vec![Vec::new(); n];
    for c in &frame.contacts {
        if let Some(j) = c.j {
            nbrs[c.i].push(j);
            nbrs[j].push(c.i);
        }
    }
    let (zr, rattler) = remove_rattlers(&z, &nbrs);
    let kept: Vec<usize> = (0..n).filter(|&k| !rattler[k]).map(|k| zr[k]).collect();
    let n_rattlers = n - kept.len();
    let (h, peak, mean) = histogram(&z);
    let (h2, peak2, mean2) = histogram(&kept);
    Coordination {
        mean,
        peak,
        mean_without_rattlers: if kept.is_empty() { 0.0 } else { mean2 },
        peak_without_rattlers: peak2,
        rattler_fraction: if n > 0 {
            n_rattlers as f64 / n as f64
        } else {
            0.0
        },
        n_rattlers,
        histogram: h,
        histogram_without_rattlers: h2,
        rule: RATTLER_RULE.into(),
        by_gap: by_gap::by_gap(frame, &GAP_LEVELS_D),
        rattler,
        z,
    }
}
