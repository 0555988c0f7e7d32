//! The grain pass of velocity Verlet that opens a step: the half kick
//! v ← v + h (F/m − g ŷ), ω ← ω + h τ/I, optionally preceded by the previous
//! step's second half kick (the same formula, applied first), then the drift
//! x ← x + Δt v wrapped into [0, W), y ← y + Δt v_y, for mobile grains (1/m > 0);
//! and the skin check |x − x_ref|² > (skin/2)² that decides a neighbour rebuild.
//!
//! The pass is written without branches on the grain (selects), so that it runs
//! in SIMD lanes, and compiled for AVX-512, AVX2 and the baseline, chosen at run
//! time like the pair kernel; every variant gives the same bits (only +, −, ×, ÷
//! and floor, each exactly rounded).

use crate::contact::tangential::Isa;
use crate::domain::Domain;
use crate::simd::sel;

/// The columns one pass reads and writes, for a run of consecutive grains.
pub(crate) struct GrainRun<'a> {
    pub(crate) x: &'a mut [f64],
    pub(crate) y: &'a mut [f64],
    pub(crate) vx: &'a mut [f64],
    pub(crate) vy: &'a mut [f64],
    pub(crate) omega: &'a mut [f64],
    pub(crate) fx: &'a [f64],
    pub(crate) fy: &'a [f64],
    pub(crate) torque: &'a [f64],
    pub(crate) inv_mass: &'a [f64],
    pub(crate) inv_inertia: &'a [f64],
    pub(crate) ref_x: &'a [f64],
    pub(crate) ref_y: &'a [f64],
}

/// Constants of the pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KickDrift {
    /// Half step h = Δt/2 (s).
    pub(crate) h: f64,
    /// Step Δt (s).
    pub(crate) dt: f64,
    /// Gravity g (m/s²).
    pub(crate) gravity: f64,
    /// (skin/2)² (m²).
    pub(crate) limit: f64,
    /// Whether the previous step's second half kick is still to be applied.
    pub(crate) pending: bool,
}

// one index into many columns is the SIMD lane
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn body(c: GrainRun<'_>, k: &KickDrift, d: &Domain) -> bool {
    let (h, dt, g) = (k.h, k.dt, k.gravity);
    let n = c.x.len();
    let (fx, fy, t) = (&c.fx[..n], &c.fy[..n], &c.torque[..n]);
    let (im, ii) = (&c.inv_mass[..n], &c.inv_inertia[..n]);
    let (rx, ry) = (&c.ref_x[..n], &c.ref_y[..n]);
    let (vx, vy, w, y) = (
        &mut c.vx[..n],
        &mut c.vy[..n],
        &mut c.omega[..n],
        &mut c.y[..n],
    );
    let x = c.x;
    let mut moved = false;
    for q in 0..n {
        let mobile = im[q] > 0.0;
        let (mut u, mut v, mut o) = (vx[q], vy[q], w[q]);
        if k.pending {
            u += h * fx[q] * im[q];
            v += h * (fy[q] * im[q] - g);
            o += h * t[q] * ii[q];
        }
        u += h * fx[q] * im[q];
        v += h * (fy[q] * im[q] - g);
        o += h * t[q] * ii[q];
        let nx = d.wrap_x(x[q] + dt * u);
        let ny = y[q] + dt * v;
        vx[q] = sel(mobile, u, vx[q]);
        vy[q] = sel(mobile, v, vy[q]);
        w[q] = sel(mobile, o, w[q]);
        x[q] = sel(mobile, nx, x[q]);
        y[q] = sel(mobile, ny, y[q]);
        let ex = d.min_image_dx(x[q] - rx[q]);
        let ey = y[q] - ry[q];
        moved |= ex * ex + ey * ey > k.limit;
    }
    moved
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn body_avx512(c: GrainRun<'_>, k: &KickDrift, d: &Domain) -> bool {
    body(c, k, d)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn body_avx2(c: GrainRun<'_>, k: &KickDrift, d: &Domain) -> bool {
    body(c, k, d)
}

/// The pass over a run of grains, compiled for the best instruction set of this
/// CPU ([`Isa::detect`]); reports whether a grain moved more than skin/2 since
/// the last rebuild.
#[allow(unsafe_code)]
pub(crate) fn kick_drift(c: GrainRun<'_>, k: &KickDrift, d: &Domain) -> bool {
    #[cfg(target_arch = "x86_64")]
    match Isa::detect() {
        // SAFETY: Isa::detect reports only features detected on this CPU.
        Isa::Avx512 => return unsafe { body_avx512(c, k, d) },
        // SAFETY: as above.
        Isa::Avx2 => return unsafe { body_avx2(c, k, d) },
        Isa::Baseline => {}
    }
    body(c, k, d)
}
