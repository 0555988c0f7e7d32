//! The exact law as first written (point by point, one `Pt` struct per
//! breakpoint): kept for the tests, which hold the array form of the parent
//! module to its bits on random histories.

use super::{ExactHistory, MAX_POINTS};
use crate::contact::tangential::{positive, TangentialForce, TangentialInput};

const SHIFTED: usize = MAX_POINTS + 2;
const CLAMPED: usize = 3 * SHIFTED - 2;

/// Which limit line a working point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum On {
    Free,
    Upper,
    Lower,
    /// The edge, where both lines meet (u = 0).
    Edge,
}

impl On {
    /// `self` may sit in a run on line `line` (Upper or Lower).
    fn joins(self, line: On) -> bool {
        self == line || self == On::Edge
    }
}

#[derive(Clone, Copy, Debug)]
struct Pt {
    x: f64,
    u: f64,
    on: On,
}

const ZERO: Pt = Pt {
    x: 0.0,
    u: 0.0,
    on: On::Free,
};

/// A fixed-capacity list of working points.
struct Work<const N: usize> {
    p: [Pt; N],
    n: usize,
}

impl<const N: usize> Work<N> {
    fn new() -> Self {
        Work { p: [ZERO; N], n: 0 }
    }

    fn push(&mut self, x: f64, u: f64, on: On) {
        self.p[self.n] = Pt { x, u, on };
        self.n += 1;
    }

    fn pts(&self) -> &[Pt] {
        &self.p[..self.n]
    }
}

/// ∫ u q^{−1/2} dq over the segment from (x0, u0) to (x1, u1), u linear in q = x².
#[inline]
fn segment(x0: f64, u0: f64, x1: f64, u1: f64) -> f64 {
    if x1 <= x0 {
        return 0.0;
    }
    2.0 * (x1 - x0) * (u0 * (2.0 * x1 + x0) + u1 * (x1 + 2.0 * x0)) / (3.0 * (x1 + x0))
}

/// The stored field shifted by Δδ and carried to the new edge `a`: extended by
/// the springs entering during the step, or cut at `a` (linear in q).
fn shifted(h: &ExactHistory, a: f64, d: f64) -> Work<SHIFTED> {
    let mut w = Work::new();
    if h.len == 0 {
        w.push(0.0, d, On::Free);
    } else {
        for i in 0..h.len as usize {
            w.push(h.x[i], h.u[i] + d, On::Free);
        }
    }
    if h.edge > 0.0 {
        w.push(h.edge, d, On::Free);
    }
    if a > w.p[w.n - 1].x {
        // entering springs: u = Δδ (a² − q)/(a² − a₀²), the segment to (a, 0)
        w.push(a, 0.0, On::Edge);
        return w;
    }
    // shrinking: cut at the first point at or beyond a (point 0 has x = 0 < a)
    let k = (1..w.n).find(|&i| w.p[i].x >= a).unwrap_or(w.n - 1);
    let (p0, p1) = (w.p[k - 1], w.p[k]);
    let (q0, q1) = (p0.x * p0.x, p1.x * p1.x);
    let t = (a * a - q0) / (q1 - q0);
    w.n = k;
    w.push(a, p0.u + t * (p1.u - p0.u), On::Free);
    w
}

/// `p` clamped to the limit lines ±λ(a² − x²).
#[inline]
fn clamp_point(p: Pt, lambda: f64, a2: f64) -> Pt {
    let lim = lambda * (a2 - p.x * p.x);
    if lim <= 0.0 {
        Pt {
            x: p.x,
            u: 0.0,
            on: On::Edge,
        }
    } else if p.u >= lim {
        Pt {
            x: p.x,
            u: lim,
            on: On::Upper,
        }
    } else if p.u <= -lim {
        Pt {
            x: p.x,
            u: -lim,
            on: On::Lower,
        }
    } else {
        Pt { on: On::Free, ..p }
    }
}

/// The field of `w` clamped to the limit lines, with a breakpoint wherever a
/// segment crosses one (u and the lines are linear in q between points).
fn clamped(w: &Work<SHIFTED>, lambda: f64, a2: f64) -> Work<CLAMPED> {
    let mut c = Work::new();
    let pts = w.pts();
    for (i, &p) in pts.iter().enumerate() {
        let cp = clamp_point(p, lambda, a2);
        c.push(cp.x, cp.u, cp.on);
        let Some(&p1) = pts.get(i + 1) else { break };
        let (q0, q1) = (p.x * p.x, p1.x * p1.x);
        let (l0, l1) = (lambda * (a2 - q0), lambda * (a2 - q1));
        let (up0, up1) = (p.u - l0, p1.u - l1);
        let (lo0, lo1) = (p.u + l0, p1.u + l1);
        let cross = |f0: f64, f1: f64| {
            ((f0 > 0.0) != (f1 > 0.0) && f0 != 0.0 && f1 != 0.0).then(|| f0 / (f0 - f1))
        };
        let mut ts = [(cross(up0, up1), 1.0), (cross(lo0, lo1), -1.0)];
        if ts[1].0 < ts[0].0 || ts[0].0.is_none() {
            ts.swap(0, 1);
        }
        for (t, side) in ts {
            let Some(t) = t else { continue };
            let q = q0 + t * (q1 - q0);
            if q > q0 && q < q1 {
                let u = side * lambda * (a2 - q);
                let on = if side > 0.0 { On::Upper } else { On::Lower };
                c.push(q.sqrt(), u, on);
            }
        }
    }
    c
}

/// Drops the interior points of runs lying on one limit line (exact).
fn merge_runs(c: &mut Work<CLAMPED>) {
    let n = c.n;
    let mut k = 1;
    for i in 1..n {
        let (prev, here) = (c.p[i - 1].on, c.p[i].on);
        let line = matches!(here, On::Upper | On::Lower);
        let inside = i + 1 < n && line && prev.joins(here) && c.p[i + 1].on.joins(here);
        if !inside {
            c.p[k] = c.p[i];
            k += 1;
        }
    }
    c.n = k;
}

/// Removes interior points, least change of ∫u q^{−1/2}dq first, until at most
/// `MAX_POINTS` remain besides the edge. Returns the number removed.
fn fit(c: &mut Work<CLAMPED>) -> u16 {
    if c.n <= MAX_POINTS + 1 {
        return 0;
    }
    // integrals of the segments (seg[i] from point i to i + 1), kept up to date
    let mut seg = [0.0; CLAMPED];
    for (s, w) in seg.iter_mut().zip(c.pts().windows(2)) {
        *s = segment(w[0].x, w[0].u, w[1].x, w[1].u);
    }
    let mut removed = 0;
    while c.n > MAX_POINTS + 1 {
        let p = &c.p;
        let mut best = (f64::INFINITY, 1, 0.0);
        for i in 1..c.n - 1 {
            let (l, r) = (p[i - 1], p[i + 1]);
            let chord = segment(l.x, l.u, r.x, r.u);
            let change = (seg[i - 1] + seg[i] - chord).abs();
            if change < best.0 {
                best = (change, i, chord);
            }
        }
        let (_, i, chord) = best;
        c.p.copy_within(i + 1..c.n, i);
        seg.copy_within(i + 1..c.n - 1, i);
        seg[i - 1] = chord;
        c.n -= 1;
        removed += 1;
    }
    removed
}

/// One step of the law, as first written.
pub(super) fn update(h: &mut ExactHistory, input: &TangentialInput) -> TangentialForce {
    let a = input.contact_radius;
    let mu_n = input.friction * input.normal_force;
    let lambda = 3.0 * mu_n / (16.0 * input.g_star * a * a * a);
    let d = input.displacement;
    if !positive(mu_n) || !positive(a) || !lambda.is_finite() || !d.is_finite() {
        // μ = 0, an open contact or non-finite input: no force, fresh memory
        *h = ExactHistory::default();
        return TangentialForce::default();
    }
    let a2 = a * a;
    let mut c = clamped(&shifted(h, a, d), lambda, a2);
    merge_runs(&mut c);
    let lossy = fit(&mut c);

    let pts = c.pts();
    let slides = pts.len() == 2 && matches!(pts[0].on, On::Upper | On::Lower);
    let t = if slides {
        if pts[0].on == On::Upper {
            mu_n
        } else {
            -mu_n
        }
    } else {
        let s: f64 = pts
            .windows(2)
            .map(|s| segment(s[0].x, s[0].u, s[1].x, s[1].u))
            .sum();
        (4.0 * input.g_star * s).clamp(-mu_n, mu_n)
    };
    let len = pts.len() - 1;
    for (i, p) in pts[..len].iter().enumerate() {
        h.x[i] = p.x;
        h.u[i] = p.u;
    }
    h.x[len..].fill(0.0);
    h.u[len..].fill(0.0);
    h.len = len as u8;
    h.edge = a;
    h.force = t;
    h.lossy = h.lossy.saturating_add(lossy);
    TangentialForce {
        force: t,
        sliding: slides,
    }
}
