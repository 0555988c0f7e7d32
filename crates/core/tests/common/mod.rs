//! Shared drivers for the contact-law tests: a head-on two-sphere collision
//! integrated by velocity Verlet, and a driver of one contact along a
//! prescribed path of overlap α and tangential displacement δ.
#![allow(dead_code)]

use forcechain_core::contact::damping::{damped_normal, NormalDamping};
use forcechain_core::{hertz, PairParams, TangentialInput, TangentialLaw};

pub mod mdr;

/// Outcome of a head-on collision.
#[derive(Debug)]
pub struct Impact {
    /// Largest overlap reached (m).
    pub alpha_max: f64,
    /// Largest normal force reached (N).
    pub force_max: f64,
    /// Contact duration (s), ends interpolated linearly in α.
    pub contact_time: f64,
    /// Relative speed after separation divided by that before.
    pub restitution: f64,
}

/// Two spheres of mass `m` each approach at relative speed `v`; velocity Verlet with
/// `steps_per_tc` steps per estimated contact time. The damping force uses the
/// half-step velocity.
pub fn head_on(
    p: &PairParams,
    m: f64,
    v: f64,
    damping: NormalDamping,
    steps_per_tc: f64,
) -> Impact {
    let tc_est =
        2.94328 * (15.0 * p.m_star * v * v / (16.0 * p.e_star * p.r_star.sqrt())).powf(0.4) / v;
    let dt = tc_est / steps_per_tc;
    // 1D: x1 < x2, gap = x2 − x1 − 2R; start touching (α = 0) approaching.
    let (mut x1, mut x2) = (0.0_f64, 0.0_f64);
    let (mut v1, mut v2) = (0.5 * v, -0.5 * v);
    let force = |x1: f64, x2: f64, v1: f64, v2: f64| -> (f64, f64) {
        let alpha = x1 - x2; // overlap grows as x1 passes x2 (touching at 0)
        let nf = hertz(p, alpha);
        if nf.elastic == 0.0 {
            return (0.0, alpha);
        }
        let eta = damping.coefficient(p, nf.contact_radius);
        (damped_normal(nf.elastic, eta, v2 - v1), alpha)
    };
    let (mut f, mut alpha) = force(x1, x2, v1, v2);
    let mut out = Impact {
        alpha_max: 0.0,
        force_max: 0.0,
        contact_time: 0.0,
        restitution: 0.0,
    };
    let mut t = 0.0;
    let mut started = false;
    loop {
        // half kick (f pushes 1 to −x, 2 to +x), drift, force, half kick
        v1 -= 0.5 * dt * f / m;
        v2 += 0.5 * dt * f / m;
        x1 += dt * v1;
        x2 += dt * v2;
        let alpha_prev = alpha;
        let (fh, a) = force(x1, x2, v1, v2);
        alpha = a;
        v1 -= 0.5 * dt * fh / m;
        v2 += 0.5 * dt * fh / m;
        f = fh;
        t += dt;
        if alpha > 0.0 {
            started = true;
        }
        out.alpha_max = out.alpha_max.max(alpha);
        out.force_max = out.force_max.max(f);
        if started && alpha <= 0.0 {
            // interpolate the crossing of α = 0 within the last step
            out.contact_time = t - dt * (-alpha) / (alpha_prev - alpha);
            out.restitution = (v2 - v1) / v;
            return out;
        }
        assert!(t < 100.0 * tc_est, "collision did not end");
    }
}

/// State of the contact after each step of a driven path.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Cumulative tangential displacement δ (m).
    pub delta: f64,
    /// Tangential force T (N).
    pub force: f64,
    /// Normal force N (N).
    pub normal: f64,
    /// Sliding flag.
    pub sliding: bool,
}

/// Drives `law` from history `h` along `path` = [(α_k, Δδ_k)], returning one sample per step.
pub fn drive<L: TangentialLaw>(
    law: &L,
    p: &PairParams,
    h: &mut L::History,
    delta0: f64,
    path: &[(f64, f64)],
) -> Vec<Sample> {
    let mut delta = delta0;
    path.iter()
        .map(|&(alpha, dd)| {
            let nf = hertz(p, alpha);
            let out = law.update(h, &TangentialInput::new(p, &nf, dd));
            delta += dd;
            Sample {
                delta,
                force: out.force,
                normal: nf.elastic,
                sliding: out.sliding,
            }
        })
        .collect()
}

/// `n` equal steps of δ from `from` to `to` at constant overlap `alpha`.
pub fn ramp(alpha: f64, from: f64, to: f64, n: usize) -> Vec<(f64, f64)> {
    vec![(alpha, (to - from) / n as f64); n]
}

/// Work Σ ½(T_{k−1} + T_k) Δδ_k along samples, starting from force `t0` at δ = `d0`.
pub fn work(t0: f64, d0: f64, s: &[Sample]) -> f64 {
    let (mut w, mut tp, mut dp) = (0.0, t0, d0);
    for x in s {
        w += 0.5 * (tp + x.force) * (x.delta - dp);
        tp = x.force;
        dp = x.delta;
    }
    w
}
