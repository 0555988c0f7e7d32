//! A heap from a source (`[deposit] source_x`, a rain in a box whose x is not periodic):
//! the floor's load under it and the angle of its flanks.
//!
//! * `floor_profile`: the floor contacts' normal forces f_n summed in bins of width 4 d (d the
//!   mean diameter; a bin of one d holds one floor contact or none) by the contact's x − x_c
//!   (x_c the source's centre), over the bin width: the floor's normal load per unit length
//!   σ(x) (N/m). The dip is 1 − σ(centre)/σ_max with σ(centre) the mean of the two bins
//!   beside x_c.
//! * `repose_angle_deg`: the free surface h(x) is, in each bin of width d, the highest grain
//!   top y + R; on each flank the bins whose h lies between 20 % and 80 % of the heap's height
//!   are fitted by least squares with a line, and the angle is atan of its slope's magnitude
//!   (the top and the toe, where the surface curves, are left out). Reported per flank and
//!   as their mean; a flank with fewer than 3 such bins has none.

use crate::frame::Frame;
use serde::Serialize;

/// One bin of the floor's load.
#[derive(Clone, Debug, Serialize)]
pub struct LoadBin {
    /// The bin's centre, x − x_c (m).
    pub x_m: f64,
    /// σ: the floor's normal load per unit length in the bin (N/m).
    #[serde(rename = "load_N_per_m")]
    pub load_n_per_m: f64,
}

/// The heap's floor load and flank angles.
#[derive(Clone, Debug, Serialize)]
pub struct Heap {
    /// x_c, the source's centre (m).
    pub centre_x_m: f64,
    /// The surface bins' width (m): the mean diameter d.
    pub bin_m: f64,
    /// The floor profile's bins' width (m): 4 d.
    pub floor_bin_m: f64,
    /// The heap's height: the highest grain top (m).
    pub height_m: f64,
    /// σ(x − x_c) in bins from the leftmost to the rightmost floor contact.
    pub floor_profile: Vec<LoadBin>,
    /// 1 − σ(centre)/σ_max.
    pub dip: Option<f64>,
    /// The mean of the two flanks' angles (degrees).
    pub repose_angle_deg: Option<f64>,
    /// The left flank's angle (degrees).
    pub repose_angle_left_deg: Option<f64>,
    /// The right flank's angle (degrees).
    pub repose_angle_right_deg: Option<f64>,
    /// How the angle is measured.
    pub method: String,
}

/// Least-squares slope of y on x; `None` below 3 points.
fn slope(pts: &[(f64, f64)]) -> Option<f64> {
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The heap of `frame` with its source at `centre` (m); every contact without a grain j is
/// taken as the floor's (the caller passes a run without walls).
pub fn heap(frame: &Frame, centre: f64) -> Heap {
    let n = frame.grains.len().max(1) as f64;
    let d = 2.0 * frame.grains.iter().map(|g| g.radius).sum::<f64>() / n;
    let bin = |x: f64| ((x - centre) / d).floor() as i64;
    // the free surface
    let mut tops: std::collections::BTreeMap<i64, f64> = Default::default();
    for g in &frame.grains {
        let t = tops.entry(bin(g.x)).or_insert(f64::NEG_INFINITY);
        *t = t.max(g.y + g.radius);
    }
    let height = tops.values().copied().fold(0.0, f64::max);
    let flank = |right: bool| {
        let pts: Vec<(f64, f64)> = (tops.iter())
            .map(|(&k, &h)| ((k as f64 + 0.5) * d, h))
            .filter(|&(x, h)| (x > 0.0) == right && h >= 0.2 * height && h <= 0.8 * height)
            .collect();
        slope(&pts).map(|s| s.abs().atan().to_degrees())
    };
    let (left, right) = (flank(false), flank(true));
    let mean = match (left, right) {
        (Some(a), Some(b)) => Some(0.5 * (a + b)),
        (a, b) => a.or(b),
    };
    // the floor's load
    let fb = 4.0 * d;
    let mut load: std::collections::BTreeMap<i64, f64> = Default::default();
    for c in frame.contacts.iter().filter(|c| c.j.is_none()) {
        *load
            .entry(((c.cx - centre) / fb).floor() as i64)
            .or_insert(0.0) += c.fn_;
    }
    let floor_profile: Vec<LoadBin> = match (load.keys().next(), load.keys().last()) {
        (Some(&lo), Some(&hi)) => (lo..=hi)
            .map(|k| LoadBin {
                x_m: (k as f64 + 0.5) * fb,
                load_n_per_m: load.get(&k).copied().unwrap_or(0.0) / fb,
            })
            .collect(),
        _ => Vec::new(),
    };
    let max = floor_profile
        .iter()
        .map(|b| b.load_n_per_m)
        .fold(0.0, f64::max);
    let at = |k: i64| load.get(&k).copied().unwrap_or(0.0) / fb;
    let dip = (max > 0.0).then(|| 1.0 - 0.5 * (at(-1) + at(0)) / max);
    Heap {
        centre_x_m: centre,
        bin_m: d,
        floor_bin_m: fb,
        height_m: height,
        floor_profile,
        dip,
        repose_angle_deg: mean,
        repose_angle_left_deg: left,
        repose_angle_right_deg: right,
        method:
            "surface h(x) = highest grain top per bin of width d; on each flank a least-squares \
                 line through the bins with 0.2 H <= h <= 0.8 H; angle = atan |slope|"
                .into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{Contact, Grain};

    /// Grains stacked under the lines h = H − |x − c| tan θ: the fitted flanks give θ.
    #[test]
    fn a_triangle_of_grains_has_its_angle_and_its_floor_load() {
        let (d, c, theta) = (1e-3, 0.05, 30f64.to_radians());
        let h = 20.0 * d;
        let half = h / theta.tan();
        let mut grains = Vec::new();
        let mut x = c - half;
        while x <= c + half {
            let top = h - (x - c).abs() * theta.tan();
            let mut y = 0.5 * d;
            while y + 0.5 * d <= top {
                grains.push(Grain::at_rest(grains.len(), x, y, 0.5 * d));
                y += 0.5 * d;
            }
            x += 0.1 * d;
        }
        // the floor under it: a load of 1 N/m everywhere but the middle 8 d, 0.6 N/m there
        let mut contacts = Vec::new();
        let mut k = 0;
        let mut xf = c - half + 0.05 * d;
        while xf < c + half {
            let f = if (xf - c).abs() < 4.0 * d {
                0.6e-4
            } else {
                1e-4
            };
            let mut ct = Contact::new(0, None, f, 0.0, [0.0, -1.0], [xf, 0.0]);
            ct.i = k % grains.len();
            contacts.push(ct);
            xf += 0.1 * d;
            k += 1;
        }
        let frame = Frame::new(grains, contacts, 1.0).unwrap();
        let hp = heap(&frame, c);
        let got = hp.repose_angle_deg.unwrap();
        assert!((got - 30.0).abs() < 1.0, "{got}° for 30°");
        for a in [hp.repose_angle_left_deg, hp.repose_angle_right_deg] {
            assert!((a.unwrap() - 30.0).abs() < 1.5, "{a:?}");
        }
        // forty contacts of 1e-4 N per bin of 4 mm: 1 N/m, and the dip 1 − 0.6/1
        let mid = hp.floor_profile[hp.floor_profile.len() / 4].load_n_per_m;
        assert!((mid - 1.0).abs() < 1e-9, "{mid}");
        assert!((hp.dip.unwrap() - 0.4).abs() < 1e-9, "{:?}", hp.dip);
    }
}
