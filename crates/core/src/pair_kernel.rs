//! The pair kernel: the forces of the candidate pairs, chunk by chunk.
//!
//! A chunk of [`FORCE_CHUNK`] pairs goes through three passes: geometry, Hertz
//! force and normal damping in blocks of [`LANES`] pairs computed without
//! branches ([`pair_block`], SIMD lanes); the tangential law over the chunk's
//! touching pairs at once ([`TangentialLaw::update_batch`]); then the tangential
//! damping and the Coulomb cap. The chunk function is compiled for AVX-512, AVX2
//! and the baseline and chosen at run time; every variant, and the pair-by-pair
//! [`contact_force`] used for the floor, give the same bits.

use crate::contact::cohesion;
use crate::contact::damping::damped_normal;
use crate::contact::table::PairForce;
use crate::contact::tangential::{
    BatchScratch, Isa, TangentialBatch, TangentialInput, TangentialLaw, LANES,
};
use crate::domain::Domain;
use crate::material::Mixed;
use crate::material::PairParams;
use crate::normal::{hertz, hertz_lane};
use crate::settings::Settings;
use crate::simd::{by_lane, sel};

/// The grain columns the pair kernel reads (borrowed from [`Particles`](crate::particles::Particles), so that
/// the force columns can be written while the kernel runs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kinematics<'a> {
    pub(crate) x: &'a [f64],
    pub(crate) y: &'a [f64],
    pub(crate) vx: &'a [f64],
    pub(crate) vy: &'a [f64],
    pub(crate) omega: &'a [f64],
    pub(crate) radius: &'a [f64],
    pub(crate) mass: &'a [f64],
    pub(crate) inv_mass: &'a [f64],
    /// The radius and 1/m every grain shares, when they all do (the paper's equal
    /// grains): the kernel then reads them as constants instead of gathering them.
    pub(crate) uniform: Option<Uniform>,
    /// Per grain (x, y, v_x, v_y), the columns' values, when the kernel reads them
    /// so ([`reads_packed`]).
    pub(crate) packed: Option<&'a [[f64; 4]]>,
}

/// Whether the pair kernel of this CPU reads the grains' packed (x, y, v_x, v_y)
/// records (the AVX-512 and AVX2 builds, whose shuffles turn eight records into
/// four columns) rather than the columns.
pub(crate) fn reads_packed() -> bool {
    matches!(Isa::detect(), Isa::Avx512 | Isa::Avx2)
}

/// The vector instructions a build of the pair kernel uses for its gathers and
/// its compaction (the const parameter `V` of [`pair_block`] and
/// [`pair_chunk_body`]): none (the baseline build, lane by lane) …
const PORTABLE: u8 = 0;
/// … AVX2 ([`packed4::transpose_avx2`], [`compress::block_avx2`]) …
const AVX2: u8 = 1;
/// … or AVX-512 ([`packed4::transpose`], [`compress::block`]).
const AVX512: u8 = 2;

/// Radius R (m) and inverse mass 1/m (1/kg) shared by every grain of a pile.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Uniform {
    pub(crate) radius: f64,
    pub(crate) inv_mass: f64,
}

impl Uniform {
    /// The shared radius and inverse mass, if every grain has the same bits of
    /// both (a comparison of bits, so the kernel's arithmetic on the constants is
    /// the arithmetic it would do on the gathered values: the same bits).
    pub(crate) fn of(radius: &[f64], inv_mass: &[f64]) -> Option<Uniform> {
        let (&r, &im) = (radius.first()?, inv_mass.first()?);
        let same = |v: &[f64], x: f64| v.iter().all(|y| y.to_bits() == x.to_bits());
        (same(radius, r) && same(inv_mass, im)).then_some(Uniform {
            radius: r,
            inv_mass: im,
        })
    }
}

/// Pairs per chunk of the pair loop (the unit of the batched tangential update).
pub(crate) const FORCE_CHUNK: usize = 256;

/// Length of the compacted arrays of a chunk: [`LANES`] past its pairs, room for
/// the full-width stores of the AVX-512 compaction ([`compress::block`]).
const SLACK: usize = FORCE_CHUNK + LANES;

/// Working arrays of one chunk: its touching pairs, compacted, with the inputs and
/// outputs of the tangential law. One per range of the force loop, reused
/// across its chunks and steps (zeroing them on the stack for every chunk cost
/// about 2 % of a step).
#[derive(Clone, Debug)]
pub(crate) struct ChunkScratch {
    index: [u32; SLACK],
    idle: [u32; SLACK],
    normal: [f64; SLACK],
    radius: [f64; SLACK],
    r_star: [f64; SLACK],
    disp: [f64; SLACK],
    eta: [f64; SLACK],
    v_t: [f64; SLACK],
    force: [f64; FORCE_CHUNK],
    sliding: [bool; FORCE_CHUNK],
    nx: [f64; SLACK],
    ny: [f64; SLACK],
    overlap: [f64; SLACK],
    /// The tangential law's working space.
    batch: BatchScratch,
}

impl Default for ChunkScratch {
    fn default() -> Self {
        ChunkScratch {
            index: [0; SLACK],
            idle: [0; SLACK],
            normal: [0.0; SLACK],
            radius: [0.0; SLACK],
            r_star: [0.0; SLACK],
            disp: [0.0; SLACK],
            eta: [0.0; SLACK],
            v_t: [0.0; SLACK],
            force: [0.0; FORCE_CHUNK],
            sliding: [false; FORCE_CHUNK],
            nx: [0.0; SLACK],
            ny: [0.0; SLACK],
            overlap: [0.0; SLACK],
            batch: BatchScratch::default(),
        }
    }
}

/// The forces of the touching pairs of a chunk, compacted, in pair order (the
/// fields of their [`PairForce`] records, which are written only when recorded).
pub(crate) struct Touching<'a> {
    /// Position of the pair in its chunk.
    pub(crate) index: &'a [u32],
    /// F_n, F_t, n and α as in [`PairForce`].
    pub(crate) fn_: &'a [f64],
    pub(crate) ft: &'a [f64],
    pub(crate) nx: &'a [f64],
    pub(crate) ny: &'a [f64],
    pub(crate) overlap: &'a [f64],
}

impl ChunkScratch {
    /// The `m` touching pairs of the last [`pair_chunk`] (`m` its return value).
    pub(crate) fn touching(&self, m: usize) -> Touching<'_> {
        Touching {
            index: &self.index[..m],
            fn_: &self.normal[..m],
            ft: &self.force[..m],
            nx: &self.nx[..m],
            ny: &self.ny[..m],
            overlap: &self.overlap[..m],
        }
    }
}

/// Geometry, normal force and relative velocity of a block of up to [`LANES`]
/// pairs, one array per quantity, computed for every lane without branches (so
/// the block runs in SIMD lanes); lanes past the block's pairs are padding.
///
/// `repr(C)`: each array starts on a cache line (with the default layout the
/// compiler put `touching` first, so that every vector access to the other
/// arrays was off the line by 8 bytes, a line split for each 64-byte access).
#[repr(C, align(64))]
struct PairBlock {
    overlap: [f64; LANES],
    nx: [f64; LANES],
    ny: [f64; LANES],
    fn_: [f64; LANES],
    radius: [f64; LANES],
    r_star: [f64; LANES],
    eta: [f64; LANES],
    v_t: [f64; LANES],
    touching: [bool; LANES],
}

impl PairBlock {
    /// The touching lanes as a mask, bit `l` for lane `l`.
    #[inline(always)]
    fn touching_mask(&self) -> u8 {
        self.touching
            .iter()
            .enumerate()
            .fold(0u8, |acc, (l, &t)| acc | (u8::from(t) << l))
    }
}

const _: () = assert!(core::mem::offset_of!(PairBlock, overlap) == 0);
const _: () = assert!(core::mem::offset_of!(PairBlock, v_t) == 7 * 64);

/// Per lane, exactly the operations of the pair-by-pair formulas (same bits):
/// α = R_i + R_j − |r_ij|, n = r_ij/|r_ij|, Hertz F = (4/3)E* a α with
/// a = √(R*α), F_n = max(0, F − η v_n), v_t = v_rel·t − ω_i(R_i − α/2) − ω_j(R_j − α/2);
/// Hertz, η and the clamp are the functions every other contact calls
/// ([`hertz_lane`], [`crate::contact::damping::DampingLanes::eta`], [`damped_normal`]).
// one index into many arrays is the SIMD lane; the negated comparison keeps NaN
#[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
#[inline(always)]
fn pair_block<const U: bool, const V: u8>(
    p: &Kinematics<'_>,
    u: Uniform,
    d: &Domain,
    s: &Settings,
    mixed: &Mixed,
    keys: &[(u32, u32)],
) -> PairBlock {
    // the grains' state gathered lane by lane first, so that the arithmetic
    // below runs on plain arrays (in SIMD lanes)
    let (ii, jj): ([usize; LANES], [usize; LANES]) = match keys.try_into() {
        // a whole block: the keys in place, no clamped lane index
        Ok(kb) => {
            let kb: &[(u32, u32); LANES] = kb;
            (by_lane(|l| kb[l].0 as usize), by_lane(|l| kb[l].1 as usize))
        }
        Err(_) => (
            by_lane(|l| keys[l.min(keys.len() - 1)].0 as usize),
            by_lane(|l| keys[l.min(keys.len() - 1)].1 as usize),
        ),
    };
    let at = |v: &[f64], idx: &[usize; LANES]| -> [f64; LANES] { by_lane(|l| v[idx[l]]) };
    let g = match p.packed {
        Some(pk) if V != PORTABLE && keys.len() == LANES => {
            // ω cut to the records' length: one bounds check per grain covers both
            let omega = &p.omega[..pk.len()];
            let ri: [&[f64; 4]; LANES] = by_lane(|l| &pk[ii[l]]);
            let rj: [&[f64; 4]; LANES] = by_lane(|l| &pk[jj[l]]);
            // SAFETY: V is AVX512 only in the AVX-512 build of the kernel, which
            // runs only where Isa::detect found AVX-512 F, and AVX2 only in the
            // AVX2 build, run where it found AVX2; `pk[i]` is bounds-checked.
            #[allow(unsafe_code)]
            let (qi, qj) = unsafe {
                if V == AVX512 {
                    (packed4::transpose(ri), packed4::transpose(rj))
                } else {
                    (packed4::transpose_avx2(ri), packed4::transpose_avx2(rj))
                }
            };
            [
                qi[0],
                qj[0],
                qi[1],
                qj[1],
                qi[2],
                qj[2],
                qi[3],
                qj[3],
                at(omega, &ii),
                at(omega, &jj),
            ]
        }
        _ => [
            at(p.x, &ii),
            at(p.x, &jj),
            at(p.y, &ii),
            at(p.y, &jj),
            at(p.vx, &ii),
            at(p.vx, &jj),
            at(p.vy, &ii),
            at(p.vy, &jj),
            at(p.omega, &ii),
            at(p.omega, &jj),
        ],
    };
    // with equal grains R and 1/m are constants (no gathers, and R*, m* and the
    // damping prefactor are the same for every pair)
    let [rad_i, rad_j, im_i, im_j] = if U {
        [
            [u.radius; LANES],
            [u.radius; LANES],
            [u.inv_mass; LANES],
            [u.inv_mass; LANES],
        ]
    } else {
        [
            at(p.radius, &ii),
            at(p.radius, &jj),
            at(p.inv_mass, &ii),
            at(p.inv_mass, &jj),
        ]
    };
    let (periodic, w) = match d.width {
        Some(w) => (true, w),
        None => (false, 0.0),
    };
    // a bi-periodic cell: the minimum image in y as well, with the Lees–Edwards
    // shift and velocity of the image, and the remap's affine velocity
    let (periodic_y, h) = match d.height {
        Some(h) => (true, h),
        None => (false, 0.0),
    };
    let cm = d.motion;
    let (shift, dv_shear, [ex, ey]) = (cm.shift, cm.shear_velocity, cm.strain_rate);
    // Tsuji η = α √(c m* (4/3) E* a) with c = 2 (particle-mass convention) or 1
    let damping = s.damping.lanes();
    let e_star = mixed.e_star;
    // cohesion: the tangential and rolling limits take F_Hertz + F_c (F_c = κ R*)
    let kappa = cohesion::per_radius(s.cohesion);
    // every field of every lane is written by the loop below: a zeroed block
    // (a 520-byte memset the AVX2 build did not remove, 3 % of its step) is not
    // needed
    let mut block = core::mem::MaybeUninit::<PairBlock>::uninit();
    let bp = block.as_mut_ptr();
    for l in 0..LANES {
        // k = +1: j's image above (x + δ, y + H, v_x + Δv), −1: below, 0: none
        let raw_y = g[3][l] - g[2][l];
        let k = sel(raw_y >= 0.5 * h, -1.0, sel(raw_y < -0.5 * h, 1.0, 0.0));
        let dy = sel(periodic_y, raw_y + k * h, raw_y);
        let raw = g[1][l] - g[0][l];
        let raw = sel(periodic_y, raw + k * shift, raw);
        let wrapped = sel(raw >= 0.5 * w, raw - w, sel(raw < -0.5 * w, raw + w, raw));
        // with a shift |raw| < 2W: a second wrap in a cell
        let again = sel(
            wrapped >= 0.5 * w,
            wrapped - w,
            sel(wrapped < -0.5 * w, wrapped + w, wrapped),
        );
        let dx = sel(periodic, sel(periodic_y, again, wrapped), raw);
        let (ri, rj) = (rad_i[l], rad_j[l]);
        let sum = ri + rj;
        let r2 = dx * dx + dy * dy;
        let r = r2.sqrt();
        let inv_r = 1.0 / r;
        let (nx, ny) = (dx * inv_r, dy * inv_r);
        let overlap = sum - r;
        let (r_star, m_star) = (ri * rj / sum, 1.0 / (im_i[l] + im_j[l]));
        let (a, elastic) = hertz_lane(e_star, r_star, overlap);
        let (dvx, dvy) = (g[5][l] - g[4][l], g[7][l] - g[6][l]);
        // a cell: the image's shear velocity and the affine velocity of the remap
        let dvx = sel(periodic_y, dvx + k * dv_shear + ex * dx, dvx);
        let dvy = sel(periodic_y, dvy + ey * dy, dvy);
        let v_n = dvx * nx + dvy * ny;
        let half = 0.5 * overlap;
        let v_t = -dvx * ny + dvy * nx - g[8][l] * (ri - half) - g[9][l] * (rj - half);
        let eta = damping.eta(m_star, e_star, a);
        // SAFETY: `bp` points to the block's storage; each place is an array
        // element of a field (no reference to uninitialised memory is made)
        #[allow(unsafe_code)]
        unsafe {
            // written as the negation so that NaN counts as touching, as before
            (*bp).touching[l] = !(r2 >= sum * sum);
            (*bp).overlap[l] = overlap;
            (*bp).nx[l] = nx;
            (*bp).ny[l] = ny;
            // with cohesion, the load of the Coulomb limit F_Hertz + F_c (the force
            // itself is that less 2 F_c)
            (*bp).fn_[l] = cohesion::load(kappa, damped_normal(elastic, eta, v_n), r_star);
            (*bp).radius[l] = a;
            (*bp).r_star[l] = r_star;
            (*bp).eta[l] = eta;
            (*bp).v_t[l] = v_t;
        }
    }
    // SAFETY: the loop wrote every element of every field (lanes 0..LANES);
    // only the padding is left, which need not be initialised
    #[allow(unsafe_code)]
    unsafe {
        block.assume_init()
    }
}

/// Forces of a chunk of pairs, in three passes: geometry and normal force in
/// blocks of lanes ([`pair_block`]; a pair that does not touch gets its history
/// reset), the tangential law over the touching pairs at once
/// ([`TangentialLaw::update_batch`]), then the tangential damping and the
/// Coulomb cap. Each pair's result is the same bits as [`contact_force`] would
/// give it, whatever the chunking or the instruction set.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn pair_chunk_body<L: TangentialLaw, const V: u8>(
    law: &L,
    p: &Kinematics<'_>,
    d: &Domain,
    s: &Settings,
    mixed: &Mixed,
    keys: &[(u32, u32)],
    h: &mut [L::History],
    mut out: Option<&mut [PairForce]>,
    scratch: &mut ChunkScratch,
    dt: f64,
) -> usize {
    let ChunkScratch {
        index,
        idle,
        normal,
        radius,
        r_star: r_stars,
        disp,
        eta,
        v_t,
        force: tforce,
        sliding: tslide,
        nx: nxs,
        ny: nys,
        overlap: overlaps,
        batch,
    } = scratch;
    // with cohesion the block's fn_ is the load F_Hertz + F_c; the force is it − 2 F_c
    let kappa = cohesion::per_radius(s.cohesion);
    // the touching pairs compacted without a branch on touching (a quarter of the
    // candidates do not touch, at random: the branch was mispredicted often):
    // every lane is written, the counts move on by the flag
    let (mut m, mut z) = (0, 0);
    for (block, kb) in keys.chunks(LANES).enumerate() {
        // the block's contact histories, which the law reads after this pass
        // (the hardware prefetchers missed them: without this the 40-byte M-D
        // histories cost 0.8–2 ns per contact more, no-slip's no change)
        crate::simd::prefetch(&h[block * LANES..block * LANES + kb.len()]);
        // equal grains: R and 1/m as constants (a loop-invariant branch)
        let b = match p.uniform {
            Some(u) => pair_block::<true, V>(p, u, d, s, mixed, kb),
            None => pair_block::<false, V>(p, Uniform::default(), d, s, mixed, kb),
        };
        if let Some(out) = out.as_deref_mut() {
            for l in 0..kb.len() {
                let touch = b.touching[l];
                let f = cohesion::force(kappa, b.fn_[l], b.r_star[l]);
                out[block * LANES + l] = PairForce {
                    fn_: sel(touch, f, 0.0),
                    ft: 0.0,
                    nx: sel(touch, b.nx[l], 0.0),
                    ny: sel(touch, b.ny[l], 0.0),
                    overlap: b.overlap[l],
                    sliding: false,
                };
            }
        }
        if V != PORTABLE && kb.len() == LANES {
            let dst = Compacted {
                index: &mut index[..],
                idle: &mut idle[..],
                normal: &mut normal[..],
                radius: &mut radius[..],
                r_star: &mut r_stars[..],
                disp: &mut disp[..],
                eta: &mut eta[..],
                v_t: &mut v_t[..],
                nx: &mut nxs[..],
                ny: &mut nys[..],
                overlap: &mut overlaps[..],
            };
            let k0 = (block * LANES) as u32;
            // SAFETY: V is AVX512 only in the AVX-512 build of the kernel, which
            // runs only where Isa::detect found AVX-512 F, DQ and VL, and AVX2
            // only in the AVX2 build, run where it found AVX2.
            #[allow(unsafe_code)]
            unsafe {
                (m, z) = if V == AVX512 {
                    compress::block(&b, k0, dt, dst, m, z)
                } else {
                    compress::block_avx2(&b, k0, dt, dst, m, z)
                };
            }
            continue;
        }
        for l in 0..kb.len() {
            let k = block * LANES + l;
            let touch = b.touching[l];
            index[m] = k as u32;
            normal[m] = b.fn_[l];
            radius[m] = b.radius[l];
            r_stars[m] = b.r_star[l];
            disp[m] = b.v_t[l] * dt;
            eta[m] = b.eta[l];
            v_t[m] = b.v_t[l];
            nxs[m] = b.nx[l];
            nys[m] = b.ny[l];
            overlaps[m] = b.overlap[l];
            idle[z] = k as u32;
            m += usize::from(touch);
            z += usize::from(!touch);
        }
    }
    // a pair that does not touch starts afresh
    for &k in &idle[..z] {
        h[k as usize] = L::History::default();
    }
    law.update_batch(
        h,
        &mut TangentialBatch {
            index: &index[..m],
            normal_force: &normal[..m],
            contact_radius: &radius[..m],
            r_star: &r_stars[..m],
            displacement: &disp[..m],
            g_star: mixed.g_star,
            friction: mixed.friction,
            force: &mut tforce[..m],
            sliding: &mut tslide[..m],
            scratch: batch,
        },
    );
    for q in 0..m {
        let (tt, sliding) = damp_and_cap(
            s,
            mixed.friction * normal[q],
            tforce[q],
            tslide[q],
            (eta[q], v_t[q]),
        );
        tforce[q] = -tt;
        if let Some(out) = out.as_deref_mut() {
            let f = &mut out[index[q] as usize];
            f.ft = -tt;
            f.sliding = sliding;
        }
    }
    // the normal force of the touching pairs, as their records have it
    if kappa != 0.0 {
        for q in 0..m {
            normal[q] = cohesion::force(kappa, normal[q], r_stars[q]);
        }
    }
    m
}

macro_rules! pair_chunk_variant {
    ($name:ident, $features:literal, $vector:ident) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        #[allow(clippy::too_many_arguments)]
        fn $name<L: TangentialLaw>(
            law: &L,
            p: &Kinematics<'_>,
            d: &Domain,
            s: &Settings,
            mixed: &Mixed,
            keys: &[(u32, u32)],
            h: &mut [L::History],
            out: Option<&mut [PairForce]>,
            scratch: &mut ChunkScratch,
            dt: f64,
        ) -> usize {
            pair_chunk_body::<L, $vector>(law, p, d, s, mixed, keys, h, out, scratch, dt)
        }
    };
}
pair_chunk_variant!(pair_chunk_avx512, "avx512f,avx512dq,avx512vl", AVX512);
pair_chunk_variant!(pair_chunk_avx2, "avx2", AVX2);

/// [`pair_chunk_body`] compiled for the best instruction set of this CPU (see
/// [`Isa::detect`]); every variant gives the same bits. Returns the number of
/// touching pairs, which [`ChunkScratch::touching`] lists with their forces;
/// every pair's [`PairForce`] record is written into `out` when it is given.
#[allow(clippy::too_many_arguments, unsafe_code)]
pub(crate) fn pair_chunk<L: TangentialLaw>(
    law: &L,
    p: &Kinematics<'_>,
    d: &Domain,
    s: &Settings,
    mixed: &Mixed,
    keys: &[(u32, u32)],
    h: &mut [L::History],
    out: Option<&mut [PairForce]>,
    scratch: &mut ChunkScratch,
    dt: f64,
) -> usize {
    #[cfg(target_arch = "x86_64")]
    match Isa::detect() {
        // SAFETY: Isa::detect reports only features detected on this CPU.
        Isa::Avx512 => {
            return unsafe { pair_chunk_avx512(law, p, d, s, mixed, keys, h, out, scratch, dt) }
        }
        // SAFETY: as above.
        Isa::Avx2 => {
            return unsafe { pair_chunk_avx2(law, p, d, s, mixed, keys, h, out, scratch, dt) }
        }
        Isa::Baseline => {}
    }
    pair_chunk_body::<L, PORTABLE>(law, p, d, s, mixed, keys, h, out, scratch, dt)
}

/// Eight grains' (x, y, v_x, v_y) records turned into four columns of eight.
#[cfg(target_arch = "x86_64")]
mod packed4 {
    use super::LANES;
    use std::arch::x86_64::*;

    /// `[x; 8], [y; 8], [v_x; 8], [v_y; 8]` of the eight records: one 256-bit load
    /// each, then a transposition by 12 shuffles (building the four columns lane
    /// by lane takes 28 loads and inserts).
    ///
    /// # Safety
    /// The CPU must support AVX-512 F.
    #[allow(unsafe_code)]
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn transpose(r: [&[f64; 4]; LANES]) -> [[f64; LANES]; 4] {
        let ld = |k: usize| _mm256_loadu_pd(r[k].as_ptr());
        // records k and k + 4 side by side: [x_k y_k vx_k vy_k x_k+4 y_k+4 vx_k+4 vy_k+4]
        let t = |k: usize| _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(ld(k)), ld(k + 4));
        let (t0, t1, t2, t3) = (t(0), t(1), t(2), t(3));
        // [x0 x1 vx0 vx1 x4 x5 vx4 vx5], [y0 y1 vy0 vy1 y4 y5 vy4 vy5], and 2, 3, 6, 7
        let (a0, b0) = (_mm512_unpacklo_pd(t0, t1), _mm512_unpackhi_pd(t0, t1));
        let (a1, b1) = (_mm512_unpacklo_pd(t2, t3), _mm512_unpackhi_pd(t2, t3));
        let lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
        let hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
        let col = |v: __m512d| {
            let mut o = [0.0; LANES];
            _mm512_storeu_pd(o.as_mut_ptr(), v);
            o
        };
        [
            col(_mm512_permutex2var_pd(a0, lo, a1)),
            col(_mm512_permutex2var_pd(b0, lo, b1)),
            col(_mm512_permutex2var_pd(a0, hi, a1)),
            col(_mm512_permutex2var_pd(b0, hi, b1)),
        ]
    }

    /// As [`transpose`] with AVX2: each half of four records transposed by
    /// four unpacks and four 128-bit permutes (eight loads and 16 shuffles).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[allow(unsafe_code)]
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn transpose_avx2(r: [&[f64; 4]; LANES]) -> [[f64; LANES]; 4] {
        let ld = |k: usize| _mm256_loadu_pd(r[k].as_ptr());
        // records k0..k0 + 4 as [x…], [y…], [vx…], [vy…] of four lanes
        let quarter = |k0: usize| {
            let (r0, r1, r2, r3) = (ld(k0), ld(k0 + 1), ld(k0 + 2), ld(k0 + 3));
            // [x0 x1 vx0 vx1], [y0 y1 vy0 vy1], and of records 2, 3
            let (a0, b0) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
            let (a1, b1) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
            [
                _mm256_permute2f128_pd::<0x20>(a0, a1),
                _mm256_permute2f128_pd::<0x20>(b0, b1),
                _mm256_permute2f128_pd::<0x31>(a0, a1),
                _mm256_permute2f128_pd::<0x31>(b0, b1),
            ]
        };
        let (lo, hi) = (quarter(0), quarter(4));
        let col = |a: __m256d, b: __m256d| {
            let mut o = [0.0; LANES];
            _mm256_storeu_pd(o.as_mut_ptr(), a);
            _mm256_storeu_pd(o.as_mut_ptr().add(4), b);
            o
        };
        [
            col(lo[0], hi[0]),
            col(lo[1], hi[1]),
            col(lo[2], hi[2]),
            col(lo[3], hi[3]),
        ]
    }
}

/// The compacted arrays of a chunk ([`ChunkScratch`]), each [`SLACK`] long.
struct Compacted<'a> {
    index: &'a mut [u32],
    idle: &'a mut [u32],
    normal: &'a mut [f64],
    radius: &'a mut [f64],
    r_star: &'a mut [f64],
    disp: &'a mut [f64],
    eta: &'a mut [f64],
    v_t: &'a mut [f64],
    nx: &'a mut [f64],
    ny: &'a mut [f64],
    overlap: &'a mut [f64],
}

/// The compaction of a full block by AVX-512 compress instructions, or by
/// their table-driven stand-ins with AVX2.
#[cfg(target_arch = "x86_64")]
mod compress {
    use super::{Compacted, PairBlock, LANES};
    use std::arch::x86_64::*;

    /// The pair positions `k0..k0 + LANES` of a block, one per u32 lane.
    ///
    /// # Safety
    /// The CPU must support AVX2, and the caller be compiled for it (both
    /// compactions inline it).
    #[allow(unsafe_code)]
    #[inline(always)]
    unsafe fn positions(k0: u32) -> __m256i {
        _mm256_add_epi32(
            _mm256_set1_epi32(k0 as i32),
            _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
        )
    }

    /// Appends the touching lanes of `b` (pair positions `k0..k0 + LANES`) to the
    /// compacted arrays at `m`, and the others' positions to `idle` at `z`; the
    /// same values as the scalar loop (Δδ = v_t Δt is the same product), in one
    /// compress and one full-width store per array instead of a store per lane.
    /// Returns the new (m, z).
    ///
    /// # Safety
    /// The CPU must support AVX-512 F, DQ and VL, and the caller be compiled for
    /// them: the function is always inlined into the AVX-512 build of the kernel
    /// and takes its target features from there (out of line, as LLVM left it,
    /// it took 8 % of a step: see docs/performance.md).
    #[allow(unsafe_code)]
    #[inline(always)]
    pub(super) unsafe fn block(
        b: &PairBlock,
        k0: u32,
        dt: f64,
        d: Compacted<'_>,
        m: usize,
        z: usize,
    ) -> (usize, usize) {
        let mask = b.touching_mask();
        let put = |dst: &mut [f64], v: __m512d| {
            // bounds-checked: the compacted lanes and the slack the full store overwrites
            let dst = &mut dst[m..m + LANES];
            _mm512_storeu_pd(dst.as_mut_ptr(), _mm512_maskz_compress_pd(mask, v));
        };
        let ld = |a: &[f64; LANES]| _mm512_loadu_pd(a.as_ptr());
        put(d.normal, ld(&b.fn_));
        put(d.radius, ld(&b.radius));
        put(d.r_star, ld(&b.r_star));
        put(d.disp, _mm512_mul_pd(ld(&b.v_t), _mm512_set1_pd(dt)));
        put(d.eta, ld(&b.eta));
        put(d.v_t, ld(&b.v_t));
        put(d.nx, ld(&b.nx));
        put(d.ny, ld(&b.ny));
        put(d.overlap, ld(&b.overlap));
        let ks = positions(k0);
        let index = &mut d.index[m..m + LANES];
        _mm256_storeu_si256(
            index.as_mut_ptr().cast(),
            _mm256_maskz_compress_epi32(mask, ks),
        );
        let idle = &mut d.idle[z..z + LANES];
        _mm256_storeu_si256(
            idle.as_mut_ptr().cast(),
            _mm256_maskz_compress_epi32(!mask, ks),
        );
        let t = mask.count_ones() as usize;
        (m + t, z + LANES - t)
    }

    /// As [`block`] with AVX2, the compress instructions replaced by the
    /// table-driven permutes of [`crate::simd::avx2`]: two permutes and two
    /// stores per f64 array, one of each per u32 array.
    ///
    /// # Safety
    /// The CPU must support AVX2, and the caller be compiled for it: the
    /// function is always inlined into the AVX2 build of the kernel (out of
    /// line, as LLVM left it, the call reloaded the 22 words of `d` and the
    /// block each time) and takes its target features from there.
    #[allow(unsafe_code)]
    #[inline(always)]
    pub(super) unsafe fn block_avx2(
        b: &PairBlock,
        k0: u32,
        dt: f64,
        d: Compacted<'_>,
        m: usize,
        z: usize,
    ) -> (usize, usize) {
        use crate::simd::avx2;
        let mask = b.touching_mask();
        let put = |dst: &mut [f64], v: [__m256d; 2]| {
            // bounds-checked: the compacted lanes and the slack the stores overwrite
            let dst: &mut [f64; LANES] = (&mut dst[m..m + LANES]).try_into().expect("8");
            avx2::compress_f64(v, mask, dst);
        };
        let ld = |a: &[f64; LANES]| {
            [
                _mm256_loadu_pd(a.as_ptr()),
                _mm256_loadu_pd(a.as_ptr().add(4)),
            ]
        };
        put(d.normal, ld(&b.fn_));
        put(d.radius, ld(&b.radius));
        put(d.r_star, ld(&b.r_star));
        let [v0, v1] = ld(&b.v_t);
        let dt4 = _mm256_set1_pd(dt);
        put(d.disp, [_mm256_mul_pd(v0, dt4), _mm256_mul_pd(v1, dt4)]);
        put(d.eta, ld(&b.eta));
        put(d.v_t, [v0, v1]);
        put(d.nx, ld(&b.nx));
        put(d.ny, ld(&b.ny));
        put(d.overlap, ld(&b.overlap));
        let ks = positions(k0);
        let index: &mut [u32; LANES] = (&mut d.index[m..m + LANES]).try_into().expect("8");
        avx2::compress_u32(ks, mask, index);
        let idle: &mut [u32; LANES] = (&mut d.idle[z..z + LANES]).try_into().expect("8");
        avx2::compress_u32(ks, !mask, idle);
        let t = avx2::count8(mask);
        (m + t, z + LANES - t)
    }
}

/// Adds the tangential damping γ_t η v_t to the law's T and caps the sum at the
/// Coulomb limit μN (docs/model.md §3).
#[inline]
fn damp_and_cap(
    s: &Settings,
    limit: f64,
    t: f64,
    sliding: bool,
    (eta, v_t): (f64, f64),
) -> (f64, bool) {
    let (mut tt, mut sliding) = (t, sliding);
    if s.tangential_damping > 0.0 {
        tt += s.tangential_damping * eta * v_t;
        if tt.abs() > limit {
            tt = limit.copysign(tt);
            sliding = true;
        }
    }
    (tt, sliding)
}

/// Force of grain i on the flat floor (body j = −1, n = (0, −1)).
#[inline]
pub(crate) fn wall_force<L: TangentialLaw>(
    law: &L,
    p: &Kinematics<'_>,
    s: &Settings,
    mixed: &Mixed,
    i: usize,
    h: &mut L::History,
    dt: f64,
) -> PairForce {
    let overlap = p.radius[i] - p.y[i];
    if overlap.is_nan() || overlap <= 0.0 || p.inv_mass[i] == 0.0 {
        *h = L::History::default();
        return PairForce {
            overlap: overlap.min(0.0),
            ..PairForce::default()
        };
    }
    let pp = mixed.pair(p.radius[i], p.mass[i]);
    let nf = hertz(&pp, overlap);
    // j is the wall at rest: v_rel = −v_i; n = (0, −1), t = (1, 0); lever arm R − α
    let v_n = p.vy[i];
    let v_t = -p.vx[i] - p.omega[i] * (p.radius[i] - overlap);
    contact_force(law, s, &pp, &nf, v_n, v_t, h, dt, 0.0, -1.0, overlap)
}

#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn contact_force<L: TangentialLaw>(
    law: &L,
    s: &Settings,
    pp: &PairParams,
    nf: &crate::NormalForce,
    v_n: f64,
    v_t: f64,
    h: &mut L::History,
    dt: f64,
    nx: f64,
    ny: f64,
    overlap: f64,
) -> PairForce {
    let eta = s.damping.coefficient(pp, nf.contact_radius);
    let damped = damped_normal(nf.elastic, eta, v_n);
    // with cohesion (F_c = κ R*) the load F_Hertz + F_c, as in the pair kernel
    let kappa = cohesion::per_radius(s.cohesion);
    let load = cohesion::load(kappa, damped, pp.r_star);
    // The tangential law sees the total normal force (damping included), so that
    // Coulomb's limit is μ times the force actually pressing the surfaces together.
    let total = crate::NormalForce {
        elastic: load,
        contact_radius: nf.contact_radius,
    };
    let t = law.update(h, &TangentialInput::new(pp, &total, v_t * dt));
    let (tt, sliding) = damp_and_cap(s, pp.friction * load, t.force, t.sliding, (eta, v_t));
    let fn_ = cohesion::force(kappa, load, pp.r_star);
    PairForce {
        fn_,
        ft: -tt,
        nx,
        ny,
        overlap,
        sliding,
    }
}
