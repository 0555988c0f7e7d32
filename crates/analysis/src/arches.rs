//! Arches over an outlet (docs/flows.md, "Arches").
//!
//! The outlet is the narrowest gap between two segment walls: the closest pair of ends
//! of two different segments (run.json's `config.walls[k]` with `to`), the left edge
//! E_L and the right edge E_R. An arch is a path of grain–grain contacts in force from
//! a grain touching the left edge's segment within 2 d̄ of E_L to one touching the
//! right edge's segment within 2 d̄ of E_R. Of all such paths the one reported is the
//! lowest: it minimises Σ (max(y_i − y_E, 0) + d̄) over its grains (y_E the lower edge),
//! found by Dijkstra's algorithm (ties broken by grain index, so the answer is
//! deterministic). This is the force-network reading of an arch; Garcimartín et al.
//! (2010) define it by stability (the grains whose removal releases the flow), which a
//! single frame cannot test; in a clogged silo the lowest path of contacts is the arch
//! that holds the column, and the two coincide when that arch is the only support.
//!
//! For the arch: its grains in order from left to right; its span, d̄ more than
//! |x_last − x_first| (m, and in d̄); at each inner grain the angle from the line to the
//! previous grain to the line to the next, counter-clockwise, in [0, 360) degrees (180 for
//! a straight row, below 180 bent upward as an arch, above 180 bent downward: a defect);
//! the force f = |F|/⟨|F|⟩ of each link; and the load it passes to the edges: the
//! vertical push of its two end grains on their segments, beside the weight of the
//! grains whose centres lie above the outlet between E_L and E_R (their ratio can exceed
//! 1: the arch also carries what leans on it from the sides).

use crate::frame::Frame;
use serde::Serialize;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

/// A segment wall: its driver index k (j = −2 − k in contacts.csv) and its two ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Driver index k.
    pub wall: usize,
    /// One end (m).
    pub from: [f64; 2],
    /// The other end (m).
    pub to: [f64; 2],
}

/// The outlet: its two edges and the walls they end.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Outlet {
    /// E_L, the edge of smaller x (m).
    #[serde(rename = "left_m")]
    pub left: [f64; 2],
    /// E_R (m).
    #[serde(rename = "right_m")]
    pub right: [f64; 2],
    /// The wall E_L ends.
    pub left_wall: usize,
    /// The wall E_R ends.
    pub right_wall: usize,
    /// |E_R − E_L| / d̄.
    pub width_d: f64,
}

/// One arch.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Arch {
    /// Its grains, left to right, consecutive ones in contact.
    pub grains: Vec<usize>,
    /// |x_last − x_first| + d̄ (m).
    #[serde(rename = "span_m")]
    pub span: f64,
    /// The span in d̄.
    pub span_d: f64,
    /// At each inner grain, the angle counter-clockwise from the line to the previous grain
    /// to the line to the next, in [0, 360) (°): below 180 bent upward, above 180 a defect.
    pub angles_deg: Vec<f64>,
    /// f = |F|/⟨|F|⟩ of each link, left to right.
    pub forces: Vec<f64>,
    /// The vertical push of the two end grains on their segments (N).
    #[serde(rename = "end_load_N")]
    pub end_load: f64,
    /// The weight of the grains above the outlet, between E_L and E_R (N).
    #[serde(rename = "strip_weight_N")]
    pub strip_weight: f64,
    /// end_load / strip_weight.
    pub load_share: f64,
}

/// The arches of a frame over its outlet.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Arches {
    /// The outlet.
    pub outlet: Outlet,
    /// The lowest arch, if the contacts span the outlet (else empty).
    pub arches: Vec<Arch>,
}

/// The outlet of `segments`: the closest pair of ends of two different segments (a
/// pair at distance 0, two segments joined end to end, is no outlet); `None` with fewer
/// than two segments or no gap.
pub fn outlet(segments: &[Segment], mean_diameter: f64) -> Option<Outlet> {
    // (the gap, and each end with its wall)
    type End = ([f64; 2], usize);
    let mut best: Option<(f64, End, End)> = None;
    for (a, sa) in segments.iter().enumerate() {
        for sb in &segments[a + 1..] {
            for ea in [sa.from, sa.to] {
                for eb in [sb.from, sb.to] {
                    let d = (ea[0] - eb[0]).hypot(ea[1] - eb[1]);
                    if d > 0.0 && best.is_none_or(|b| d < b.0) {
                        best = Some((d, (ea, sa.wall), (eb, sb.wall)));
                    }
                }
            }
        }
    }
    let (d, a, b) = best?;
    let (l, r) = if a.0[0] <= b.0[0] { (a, b) } else { (b, a) };
    Some(Outlet {
        left: l.0,
        right: r.0,
        left_wall: l.1,
        right_wall: r.1,
        width_d: d / mean_diameter,
    })
}

/// The angle at `b` counter-clockwise from the line to `a` (the previous grain) to the
/// line to `c` (the next), in [0, 360) degrees: below 180 bent upward, above 180 downward.
pub fn inner_angle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let (ux, uy) = (a[0] - b[0], a[1] - b[1]);
    let (vx, vy) = (c[0] - b[0], c[1] - b[1]);
    let t = (ux * vy - uy * vx).atan2(ux * vx + uy * vy).to_degrees();
    if t < 0.0 {
        t + 360.0
    } else {
        t
    }
}

/// A node of the search: its cost so far and its grain (a min-heap on cost, then index).
#[derive(PartialEq)]
struct Node(f64, usize);
impl Eq for Node {}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then_with(|| o.1.cmp(&self.1))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The arches of `frame` over `outlet` (module docs). `walls[c]` is the driver index of
/// contact c (`None` for a grain–grain or floor contact), `mean_force` ⟨|F|⟩ and
/// `gravity` g (m/s²).
pub fn arches(
    frame: &Frame,
    walls: &[Option<usize>],
    outlet: &Outlet,
    mean_force: f64,
    gravity: f64,
) -> Arches {
    let g = &frame.grains;
    let n = g.len();
    let d = if n > 0 {
        g.iter().map(|p| 2.0 * p.radius).sum::<f64>() / n as f64
    } else {
        0.0
    };
    let y_edge = outlet.left[1].min(outlet.right[1]);
    let mut adj: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    let (mut source, mut sink) = (vec![false; n], vec![false; n]);
    let mut end_contact: HashMap<(usize, usize), usize> = HashMap::new();
    let near = |i: usize, e: [f64; 2]| (g[i].x - e[0]).hypot(g[i].y - e[1]) <= 2.0 * d;
    for (c, k) in frame.contacts.iter().enumerate() {
        if k.fn_ == 0.0 && k.ft == 0.0 {
            continue;
        }
        match (k.j, walls.get(c).copied().flatten()) {
            (Some(j), _) => {
                adj[k.i].push((j, c));
                adj[j].push((k.i, c));
            }
            (None, Some(w)) => {
                if w == outlet.left_wall && near(k.i, outlet.left) {
                    source[k.i] = true;
                    end_contact.insert((k.i, w), c);
                }
                if w == outlet.right_wall && near(k.i, outlet.right) {
                    sink[k.i] = true;
                    end_contact.insert((k.i, w), c);
                }
            }
            _ => {}
        }
    }
    let cost = |i: usize| (g[i].y - y_edge).max(0.0) + d;
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut heap = BinaryHeap::new();
    for i in (0..n).filter(|&i| source[i]) {
        dist[i] = cost(i);
        heap.push(Node(dist[i], i));
    }
    let mut end = None;
    while let Some(Node(c, i)) = heap.pop() {
        if c > dist[i] {
            continue;
        }
        if sink[i] {
            end = Some(i);
            break;
        }
        for &(j, _) in &adj[i] {
            let nc = c + cost(j);
            if nc < dist[j] {
                dist[j] = nc;
                prev[j] = i;
                heap.push(Node(nc, j));
            }
        }
    }
    let mut arches = Vec::new();
    if let Some(last) = end {
        let mut path = vec![last];
        while prev[*path.last().unwrap_or(&last)] != usize::MAX {
            path.push(prev[*path.last().unwrap_or(&last)]);
        }
        path.reverse();
        let force_of = |c: usize| {
            let k = &frame.contacts[c];
            k.fn_.hypot(k.ft) / mean_force
        };
        let forces = path
            .windows(2)
            .map(|w| {
                adj[w[0]]
                    .iter()
                    .find(|&&(j, _)| j == w[1])
                    .map_or(f64::NAN, |&(_, c)| force_of(c))
            })
            .collect();
        let angles_deg = path
            .windows(3)
            .map(|w| {
                let (a, b, c) = (&g[w[0]], &g[w[1]], &g[w[2]]);
                inner_angle([a.x, a.y], [b.x, b.y], [c.x, c.y])
            })
            .collect();
        // the push of an end grain on its segment: −F_y of the force on the wall
        let push = |i: usize, w: usize| {
            end_contact.get(&(i, w)).map_or(0.0, |&c| {
                let k = &frame.contacts[c];
                -(k.fn_ * k.ny + k.ft * k.nx)
            })
        };
        let (first, last) = (path[0], *path.last().unwrap_or(&path[0]));
        let end_load = push(first, outlet.left_wall) + push(last, outlet.right_wall);
        let strip_weight: f64 = g
            .iter()
            .filter(|p| p.x >= outlet.left[0] && p.x <= outlet.right[0] && p.y > y_edge)
            .map(|p| p.mass * gravity)
            .sum();
        let span = (g[last].x - g[first].x).abs() + d;
        arches.push(Arch {
            grains: path,
            span,
            span_d: span / d,
            angles_deg,
            forces,
            end_load,
            strip_weight,
            load_share: end_load / strip_weight,
        });
    }
    Arches {
        outlet: *outlet,
        arches,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{Contact, Grain};

    /// Bent upward below 180°, straight 180°, bent downward above 180°.
    #[test]
    fn inner_angles_tell_arches_from_defects() {
        let up = inner_angle([-1.0, -1.0], [0.0, 0.0], [1.0, -1.0]);
        assert!((up - 90.0).abs() < 1e-12, "{up}");
        let flat = inner_angle([-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]);
        assert!((flat - 180.0).abs() < 1e-12, "{flat}");
        let down = inner_angle([-1.0, 1.0], [0.0, 0.0], [1.0, 1.0]);
        assert!((down - 270.0).abs() < 1e-12, "{down}");
    }

    /// Three grains bridging a gap of 2 d between two floor segments: the arch is the
    /// three, left to right, with the middle grain's angle from the geometry.
    #[test]
    fn a_bridge_of_three_grains_is_the_arch() {
        let r = 1.0e-3;
        let d = 2.0 * r;
        let segs = [
            Segment {
                wall: 0,
                from: [0.0, 0.0],
                to: [0.01, 0.0],
            },
            Segment {
                wall: 1,
                from: [0.014, 0.0],
                to: [0.024, 0.0],
            },
        ];
        let o = outlet(&segs, d).unwrap();
        assert_eq!((o.left, o.right), ([0.01, 0.0], [0.014, 0.0]));
        assert!((o.width_d - 2.0).abs() < 1e-12);
        let mut grains = vec![
            Grain::at_rest(0, 0.0095, r, r),
            Grain::at_rest(1, 0.012, 0.0022, r),
            Grain::at_rest(2, 0.0145, r, r),
            // a grain above, touching the middle one: not on the lowest path
            Grain::at_rest(3, 0.012, 0.0042, r),
        ];
        for p in grains.iter_mut() {
            p.mass = 1e-5;
        }
        let link = |i: usize, j: usize, f: f64| {
            let (a, b) = (&grains[i], &grains[j]);
            let l = (b.x - a.x).hypot(b.y - a.y);
            Contact::new(
                i,
                Some(j),
                f,
                0.0,
                [(b.x - a.x) / l, (b.y - a.y) / l],
                [a.x, a.y],
            )
        };
        let contacts = vec![
            link(0, 1, 2.0),
            link(1, 2, 2.0),
            link(1, 3, 1.0),
            Contact::new(0, None, 3.0, 0.0, [0.0, -1.0], [0.0095, 0.0]),
            Contact::new(2, None, 3.0, 0.0, [0.0, -1.0], [0.0145, 0.0]),
        ];
        let walls = [None, None, None, Some(0), Some(1)];
        let frame = Frame::new(grains.clone(), contacts, 0.024).unwrap();
        let a = arches(&frame, &walls, &o, 2.0, 9.8);
        assert_eq!(a.arches.len(), 1);
        let arch = &a.arches[0];
        assert_eq!(arch.grains, vec![0, 1, 2]);
        assert_eq!(arch.forces, vec![1.0, 1.0]);
        // the middle grain's angle: between (−2.5, −1.2) and (2.5, −1.2) (mm)
        let want = 2.0 * (2.5_f64).atan2(1.2).to_degrees();
        assert!(
            (arch.angles_deg[0] - want).abs() < 1e-9,
            "{:?}",
            arch.angles_deg
        );
        assert!((arch.span_d - (0.005 / d + 1.0)).abs() < 1e-9);
        // each end grain pushes 3 N down on its segment; grains 1 and 3 lie in the strip
        assert!((arch.end_load - 6.0).abs() < 1e-12);
        assert!((arch.strip_weight - 2.0 * 1e-5 * 9.8).abs() < 1e-15);
        // without the right end's contact there is no arch
        let walls = [None, None, None, Some(0), None];
        assert!(arches(&frame, &walls, &o, 2.0, 9.8).arches.is_empty());
    }
}
