//! Tangential updates for many contacts at once.
//!
//! The engine gathers the touching pairs of a chunk into a [`TangentialBatch`]
//! (structure of arrays) and hands it to [`TangentialLaw::update_batch`]. A law
//! may override the default (one [`TangentialLaw::update`] per contact) with a
//! lane-parallel version; it must give the same bits as the default.
//!
//! `mindlin-deresiewicz` does: its step is written without data-dependent
//! branches, in two halves around the cube root ([`theta_cubed`],
//! [`advance_with_theta`]), and blocks of [`LANES`] contacts run through them as
//! arrays, which the compiler turns into SIMD code; the cube roots of a group of
//! blocks are taken in between, only for the contacts that use them. The block loop is compiled
//! for AVX-512 and AVX2 and the best the CPU supports is chosen at run time
//! ([`Isa::detect`]); without either, the branchy law runs contact by contact.
//! IEEE arithmetic is exact per lane and Rust never fuses a
//! multiply–add on its own, so every variant gives the same bits.

use super::md_step::{
    advance_with_prelude, cbrt_unit, cube_root_free, needs_root_of, prelude, prelude_from_kept,
    theta_cubed_of, Kept, Lane,
};
use super::{MdHistory, TangentialInput, TangentialLaw};
use crate::simd::{by_lane, sel};

/// Contacts advanced together by the lane-parallel M-D update.
pub const LANES: usize = 8;

/// The tangential inputs of a set of contacts (structure of arrays), and room for
/// the results. All slices have the length of `index`.
#[derive(Debug)]
pub struct TangentialBatch<'a> {
    /// Entry of the history slice each contact advances.
    pub index: &'a [u32],
    /// Total normal force N (N).
    pub normal_force: &'a [f64],
    /// Contact radius a (m).
    pub contact_radius: &'a [f64],
    /// Effective radius R* (m).
    pub r_star: &'a [f64],
    /// Increment of the relative tangential displacement Δδ (m).
    pub displacement: &'a [f64],
    /// Effective shear modulus G* shared by the batch (Pa).
    pub g_star: f64,
    /// Friction coefficient μ shared by the batch.
    pub friction: f64,
    /// Out: T, signed like the displacement (N).
    pub force: &'a mut [f64],
    /// Out: whether the contact slides.
    pub sliding: &'a mut [bool],
    /// Working space of the lane-parallel updates, reused from batch to batch
    /// (what it holds on entry does not matter).
    pub scratch: &'a mut BatchScratch,
}

/// Working space of the lane-parallel M-D update for one group of contacts:
/// kept by the caller across batches, so that a batch does not zero it (about
/// 12 KB, which every group writes before it reads them).
#[derive(Clone)]
pub struct BatchScratch {
    direction: [[f64; LANES]; GROUP_BLOCKS],
    theta: [[f64; LANES]; GROUP_BLOCKS],
    needs: [u8; GROUP_BLOCKS],
    from: [usize; GROUP_BLOCKS],
    roots: [f64; LISTED],
    kept: [KeptBlock; GROUP_BLOCKS],
}

impl Default for BatchScratch {
    fn default() -> Self {
        BatchScratch {
            direction: [[0.0; LANES]; GROUP_BLOCKS],
            theta: [[0.0; LANES]; GROUP_BLOCKS],
            needs: [0; GROUP_BLOCKS],
            from: [0; GROUP_BLOCKS],
            roots: [0.0; LISTED],
            kept: [KeptBlock::default(); GROUP_BLOCKS],
        }
    }
}

impl std::fmt::Debug for BatchScratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("BatchScratch")
    }
}

impl TangentialBatch<'_> {
    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.index.len()
    }

    /// `true` for an empty batch.
    pub fn is_empty(&self) -> bool {
        self.index.is_empty()
    }

    /// The scalar input of contact `k`.
    #[inline]
    pub fn input(&self, k: usize) -> TangentialInput {
        TangentialInput {
            normal_force: self.normal_force[k],
            contact_radius: self.contact_radius[k],
            g_star: self.g_star,
            r_star: self.r_star[k],
            friction: self.friction,
            displacement: self.displacement[k],
        }
    }
}

/// The default batch update: one scalar update per contact, in order.
pub fn update_each<L: TangentialLaw>(law: &L, h: &mut [L::History], b: &mut TangentialBatch<'_>) {
    for k in 0..b.len() {
        let out = law.update(&mut h[b.index[k] as usize], &b.input(k));
        b.force[k] = out.force;
        b.sliding[k] = out.sliding;
    }
}

const _: () = assert!(LANES == 8, "by_lane builds blocks of 8 lanes");

/// M-D state of a block of contacts, one array per field.
#[derive(Clone, Copy, Default)]
struct Block {
    force: [f64; LANES],
    t_star: [f64; LANES],
    t_2star: [f64; LANES],
    normal_prev: [f64; LANES],
    branch: [f64; LANES],
    direction: [f64; LANES],
}

impl Block {
    /// Lane `l` as one contact's state.
    #[inline(always)]
    fn lane(&self, l: usize) -> Lane {
        Lane {
            force: self.force[l],
            t_star: self.t_star[l],
            t_2star: self.t_2star[l],
            normal_prev: self.normal_prev[l],
            branch: self.branch[l],
            direction: self.direction[l],
        }
    }

    /// Lane `l` set to one contact's state.
    #[inline(always)]
    fn set_lane(&mut self, l: usize, st: Lane) {
        self.force[l] = st.force;
        self.t_star[l] = st.t_star;
        self.t_2star[l] = st.t_2star;
        self.normal_prev[l] = st.normal_prev;
        self.branch[l] = st.branch;
        self.direction[l] = st.direction;
    }
}

/// How a block of histories moves between the history slice (40-byte
/// [`MdHistory`] records, entries `rows`) and the lanes of a [`Block`].
trait Rows: Copy {
    /// The histories `h[rows[l]]` as lanes.
    fn load(self, h: &[MdHistory], rows: &[usize; LANES]) -> Block;
    /// Lanes `l < rows.len()` of `o` written back to `h[rows[l]]`, in lane order.
    fn store(self, h: &mut [MdHistory], rows: &[usize], o: &Block);

    /// [`cbrt_unit`] of each lane (the same bits).
    #[inline(always)]
    fn roots(self, x: &[f64; LANES]) -> [f64; LANES] {
        by_lane(|l| cbrt_unit(x[l]))
    }

    /// Writes θ³ of the lanes set in `need` (a [`need_mask`]) into the group's
    /// list `roots` from entry `listed` on, in lane order. Entries past them
    /// may be overwritten ([`LISTED`] leaves a block of room past a group).
    #[inline(always)]
    fn list(self, theta3: &[f64; LANES], need: u8, roots: &mut [f64; LISTED], mut listed: usize) {
        for (l, &x) in theta3.iter().enumerate() {
            // branch-free: every lane is written, the count moves on when listed
            roots[listed] = x;
            listed += usize::from(need >> l & 1);
        }
    }

    /// θ of the lanes of a block whose roots the list holds from entry `from` on:
    /// the next entries of `y`, in lane order, for the lanes set in `need` (the
    /// inverse of [`Rows::list`]); `free` for the others.
    #[inline(always)]
    fn take(self, y: &[f64; LISTED], from: usize, need: u8, free: &[f64; LANES]) -> [f64; LANES] {
        let mut theta = *free;
        let mut c = from;
        for (l, t) in theta.iter_mut().enumerate() {
            // branch-free, as in `list`
            let listed = need >> l & 1 == 1;
            *t = sel(listed, y[c], *t);
            c += usize::from(listed);
        }
        theta
    }
}

/// The lanes `l < m` of `need` as a mask (bit `l` for lane `l`), and their
/// number: one byte (0 or 1) per lane, those past `m` cleared, their bits
/// gathered into the top byte by one multiply (the partial products of
/// different lanes land on distinct bits, those of other pairs below bit 56 or
/// past bit 63), their sum likewise.
#[inline(always)]
fn need_mask(need: &[bool; LANES], m: usize) -> (u8, usize) {
    debug_assert!((1..=LANES).contains(&m), "a block has 1 to 8 contacts");
    let bytes = u64::from_le_bytes(need.map(u8::from)) & (u64::MAX >> (8 * (LANES - m)));
    let mask = (bytes.wrapping_mul(0x0102_0408_1020_4080) >> 56) as u8;
    let count = (bytes.wrapping_mul(0x0101_0101_0101_0101) >> 56) as usize;
    (mask, count)
}

/// Record by record in portable code (the compiler assembles the lanes): the
/// reference the tests hold the AVX2 and AVX-512 rows to, and the block loop's
/// rows in the tests' baseline build (a baseline CPU runs the branchy law).
#[cfg_attr(not(test), allow(dead_code))]
#[derive(Clone, Copy)]
struct PortableRows;

impl Rows for PortableRows {
    #[inline(always)]
    fn load(self, h: &[MdHistory], rows: &[usize; LANES]) -> Block {
        let lanes: [Lane; LANES] = by_lane(|l| Lane::from(h[rows[l]]));
        Block {
            force: by_lane(|l| lanes[l].force),
            t_star: by_lane(|l| lanes[l].t_star),
            t_2star: by_lane(|l| lanes[l].t_2star),
            normal_prev: by_lane(|l| lanes[l].normal_prev),
            branch: by_lane(|l| lanes[l].branch),
            direction: by_lane(|l| lanes[l].direction),
        }
    }

    #[inline(always)]
    fn store(self, h: &mut [MdHistory], rows: &[usize], o: &Block) {
        for (l, &r) in rows.iter().enumerate() {
            h[r] = o.lane(l).into();
        }
    }
}

/// The inputs N, a and Δδ of a block.
struct BlockInput {
    n: [f64; LANES],
    a: [f64; LANES],
    disp: [f64; LANES],
}

/// The part of the [`Prelude`](super::md_step::Prelude) of each lane
/// of a block that the first pass keeps for the third ([`Kept`]).
#[derive(Clone, Copy, Default)]
struct KeptBlock {
    s: [f64; LANES],
    t: [f64; LANES],
    dd: [f64; LANES],
    t_star: [f64; LANES],
    t_2star: [f64; LANES],
    branch: [f64; LANES],
    mu_dn: [f64; LANES],
    trial: [f64; LANES],
    reset_np: [f64; LANES],
}

impl KeptBlock {
    /// Lane `l` as one contact's kept prelude.
    #[inline(always)]
    fn lane(&self, l: usize) -> Kept {
        Kept {
            s: self.s[l],
            t: self.t[l],
            dd: self.dd[l],
            t_star: self.t_star[l],
            t_2star: self.t_2star[l],
            branch: self.branch[l],
            mu_dn: self.mu_dn[l],
            trial: self.trial[l],
            reset_np: self.reset_np[l],
        }
    }

    /// Lane `l` set to one contact's kept prelude.
    #[inline(always)]
    fn set_lane(&mut self, l: usize, kp: Kept) {
        self.s[l] = kp.s;
        self.t[l] = kp.t;
        self.dd[l] = kp.dd;
        self.t_star[l] = kp.t_star;
        self.t_2star[l] = kp.t_2star;
        self.branch[l] = kp.branch;
        self.mu_dn[l] = kp.mu_dn;
        self.trial[l] = kp.trial;
        self.reset_np[l] = kp.reset_np;
    }
}

/// θ³ of every lane of a block (`theta_cubed_of` its prelude), whether the lane
/// needs its cube root (`needs_root_of`), and the prelude's kept part.
#[inline(always)]
fn theta_cubed_block(
    b: &Block,
    x: &BlockInput,
    g_star: f64,
    mu: f64,
) -> ([f64; LANES], [bool; LANES], KeptBlock) {
    let mut theta3 = [0.0; LANES];
    let mut need = [false; LANES];
    let mut k = KeptBlock::default();
    for l in 0..LANES {
        let st = b.lane(l);
        let p = prelude(&st, x.n[l], x.a[l], g_star, mu, x.disp[l]);
        theta3[l] = theta_cubed_of(&p);
        need[l] = needs_root_of(&p, theta3[l]);
        k.set_lane(l, p.kept());
    }
    (theta3, need, k)
}

/// Finishes every lane of a block given its θ, the kept part of its prelude and
/// the direction of its state, all the third pass needs of the state
/// (`advance_with_prelude` of `prelude_from_kept`, the bits of
/// [`advance_with_theta`]); returns the new state, T and the sliding flags.
#[inline(always)]
fn finish_block(
    direction: &[f64; LANES],
    x: &BlockInput,
    theta: &[f64; LANES],
    k: &KeptBlock,
    g_star: f64,
    mu: f64,
) -> (Block, [f64; LANES], [f64; LANES]) {
    let mut o = Block::default();
    let mut force = [0.0; LANES];
    let mut sliding = [0.0; LANES];
    for l in 0..LANES {
        let kp = k.lane(l);
        let p = prelude_from_kept(direction[l], x.n[l], x.a[l], g_star, mu, x.disp[l], &kp);
        let (st, f, s) = advance_with_prelude(x.n[l], &p, theta[l]);
        o.set_lane(l, st);
        force[l] = f;
        sliding[l] = s;
    }
    (o, force, sliding)
}

/// Blocks of one group of the M-D batch (the unit of its three passes): half
/// the touching pairs of a chunk of the pair loop at most. With the roots
/// interleaved in the third pass, groups of 16 blocks took 1.5–2 % less time
/// than whole-chunk groups of 32 (whose ~35 KB of block states and kept
/// preludes overflow the L1 cache with the chunk's own columns), groups of 8
/// about as long as 16 and groups of 4 3 % longer (in-process A/B, Intel
/// Xeon); before the interleaving, groups of 32 had been the fastest.
const GROUP_BLOCKS: usize = crate::pair_kernel::FORCE_CHUNK / LANES / 2;
/// Contacts of one group.
const GROUP: usize = GROUP_BLOCKS * LANES;
/// Entries of a group's list of roots: a group and one block of room.
const LISTED: usize = GROUP + LANES;

/// The M-D batch, a group of [`GROUP`] contacts at a time.
#[inline(always)]
fn md_batch_body<R: Rows>(rows: R, h: &mut [MdHistory], tb: &mut TangentialBatch<'_>) {
    let TangentialBatch {
        index,
        normal_force,
        contact_radius,
        displacement,
        g_star,
        friction,
        force,
        sliding,
        scratch,
        ..
    } = tb;
    let mut io = Io {
        index,
        n: normal_force,
        a: contact_radius,
        disp: displacement,
        g_star: *g_star,
        mu: *friction,
        force,
        sliding,
    };
    let len = io.index.len();
    let mut start = 0;
    while start < len {
        let end = (start + GROUP).min(len);
        md_group(rows, h, &mut io, scratch, start, end);
        start = end;
    }
}

/// The inputs and outputs of a batch (its fields but the scratch).
struct Io<'b> {
    index: &'b [u32],
    n: &'b [f64],
    a: &'b [f64],
    disp: &'b [f64],
    g_star: f64,
    mu: f64,
    force: &'b mut [f64],
    sliding: &'b mut [bool],
}

/// The inputs of the block starting at contact `k` of `tb` (`m` contacts; lanes
/// past them repeat the last one).
#[inline(always)]
fn block_input(tb: &Io<'_>, k: usize, m: usize) -> BlockInput {
    if m == LANES {
        // a whole block: one slice each, which the compiler loads as one vector
        let whole = |s: &[f64]| -> [f64; LANES] {
            let s = &s[k..k + LANES];
            by_lane(|l| s[l])
        };
        return BlockInput {
            n: whole(tb.n),
            a: whole(tb.a),
            disp: whole(tb.disp),
        };
    }
    let at = |l: usize| k + l.min(m - 1);
    BlockInput {
        n: by_lane(|l| tb.n[at(l)]),
        a: by_lane(|l| tb.a[at(l)]),
        disp: by_lane(|l| tb.disp[at(l)]),
    }
}

/// The history rows of the block starting at contact `k` of `index` (`m`
/// contacts; lanes past them repeat the last one); a whole block as one slice.
#[inline(always)]
fn block_rows(index: &[u32], k: usize, m: usize) -> [usize; LANES] {
    if m == LANES {
        let s: &[u32; LANES] = index[k..k + LANES].try_into().expect("a whole block");
        return by_lane(|l| s[l] as usize);
    }
    by_lane(|l| index[k + l.min(m - 1)] as usize)
}

/// Writes the outputs T and sliding of the block starting at contact `k` (`m`
/// contacts) into `tb`; a whole block as one slice each (vector stores).
#[inline(always)]
fn store_outputs(
    tb: &mut Io<'_>,
    k: usize,
    m: usize,
    force: &[f64; LANES],
    sliding: &[f64; LANES],
) {
    let f = &mut tb.force[k..k + m];
    let s = &mut tb.sliding[k..k + m];
    if m == LANES {
        f.copy_from_slice(force);
        for (d, &x) in s.iter_mut().zip(sliding) {
            *d = x != 0.0;
        }
        return;
    }
    for l in 0..m {
        f[l] = force[l];
        s[l] = sliding[l] != 0.0;
    }
}

/// One group in three passes, each the same operations per contact as
/// [`advance`](super::md_step::advance), so the same bits:
///
/// 1. each block's histories gathered into lanes, θ³ computed, and the contacts
///    that need a cube root listed (compacted, as the touching pairs are):
///    [`first_pass`];
/// 2. the cube roots of the listed contacts, [`LANES`] at a time and in place
///    ([`root_block`]): independent iterations, so that the divisions of the
///    Halley steps of several blocks are in flight at once;
/// 3. each block's θ taken back from the list ([`Rows::take`], the inverse of
///    the listing: on AVX-512 one expanding load, on AVX2 two table-driven
///    permutes and blends), the others' θ without a root, and the block
///    finished and scattered back: [`third_pass`].
///
/// Passes 2 and 3 run interleaved: the roots of list block `b + ROOTS_AHEAD`
/// are taken while block `b` is finished (a block's listed contacts lie in
/// list blocks up to its own index), so that the divider works beside the
/// finishing arithmetic instead of in a loop of its own (1.5–3 % of M-D's
/// time, in-process A/B). The whole blocks of a group and its last, partial
/// one run through separate calls of the same code, so that the whole blocks
/// carry none of the bookkeeping of a short block (clamped lane indices,
/// checks): with it in every block the step took 4–6 % longer.
///
/// The arrays are built element by element from the loads ([`by_lane`]) rather
/// than stored into a zeroed block, which would stall the vector loads that
/// follow; lanes past the end repeat the last contact and are not written back.
#[inline(always)]
fn md_group<R: Rows>(
    rows: R,
    h: &mut [MdHistory],
    tb: &mut Io<'_>,
    scratch: &mut BatchScratch,
    start: usize,
    end: usize,
) {
    let whole = (end - start) / LANES;
    let rest = (end - start) % LANES;
    let mut listed = 0;
    for b in 0..whole {
        listed = first_pass(rows, h, tb, scratch, b, start + b * LANES, LANES, listed);
    }
    if rest > 0 {
        listed = first_pass(
            rows,
            h,
            tb,
            scratch,
            whole,
            start + whole * LANES,
            rest,
            listed,
        );
    }
    // the lanes of the last block of roots past the list get 1: a stale θ³ = 0 there
    // would take its Halley steps through subnormal y³, which Intel cores run in
    // microcode assists (a variant with zeros there took 2× as long per step)
    for r in scratch
        .roots
        .iter_mut()
        .take(listed.next_multiple_of(LANES))
        .skip(listed)
    {
        *r = 1.0;
    }
    let root_blocks = listed.div_ceil(LANES);
    for c in 0..ROOTS_AHEAD.min(root_blocks) {
        root_block(rows, &mut scratch.roots, c);
    }
    for b in 0..whole {
        if b + ROOTS_AHEAD < root_blocks {
            root_block(rows, &mut scratch.roots, b + ROOTS_AHEAD);
        }
        third_pass(rows, h, tb, scratch, b, start + b * LANES, LANES);
    }
    if rest > 0 {
        // never true with ROOTS_AHEAD ≥ 1 (a group has at most whole + 1 list
        // blocks), kept so that the loop stays right for any ROOTS_AHEAD
        if whole + ROOTS_AHEAD < root_blocks {
            root_block(rows, &mut scratch.roots, whole + ROOTS_AHEAD);
        }
        third_pass(rows, h, tb, scratch, whole, start + whole * LANES, rest);
    }
}

/// How many list blocks of roots the interleaved passes 2 and 3 take ahead of
/// the block they finish (1 and 4 were measured no better than 2).
const ROOTS_AHEAD: usize = 2;

/// Pass 1 for block `b` of the group, contacts `k..k + m` of the batch: its
/// states' directions, θ where it takes no root, which lanes take one and
/// where they start in the list, and the prelude's kept part into `scratch`; θ³ of the lanes
/// that need their root appended to the list; returns the list's new length.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn first_pass<R: Rows>(
    rows: R,
    h: &[MdHistory],
    tb: &Io<'_>,
    scratch: &mut BatchScratch,
    b: usize,
    k: usize,
    m: usize,
    listed: usize,
) -> usize {
    let state = rows.load(h, &block_rows(tb.index, k, m));
    // θ³ from the block in registers, before it is stored (a vector load of
    // what was just stored lane by lane would wait for the stores)
    let (theta3, need, kept) = theta_cubed_block(&state, &block_input(tb, k, m), tb.g_star, tb.mu);
    scratch.direction[b] = state.direction;
    scratch.kept[b] = kept;
    scratch.theta[b] = by_lane(|l| cube_root_free(theta3[l]));
    let (need, count) = need_mask(&need, m);
    scratch.needs[b] = need;
    scratch.from[b] = listed;
    rows.list(&theta3, need, &mut scratch.roots, listed);
    listed + count
}

/// Pass 2 for list block `c`: the cube roots of its entries, in place.
#[inline(always)]
fn root_block<R: Rows>(rows: R, roots: &mut [f64; LISTED], c: usize) {
    let x: &mut [f64; LANES] = (&mut roots[c * LANES..(c + 1) * LANES])
        .try_into()
        .expect("a block");
    *x = rows.roots(x);
}

/// Pass 3 for block `b` of the group, contacts `k..k + m` of the batch: θ, the
/// finished step, the histories written back and T and sliding stored.
#[inline(always)]
fn third_pass<R: Rows>(
    rows: R,
    h: &mut [MdHistory],
    tb: &mut Io<'_>,
    scratch: &BatchScratch,
    b: usize,
    k: usize,
    m: usize,
) {
    let theta = rows.take(
        &scratch.roots,
        scratch.from[b],
        scratch.needs[b],
        &scratch.theta[b],
    );
    let (o, force, sliding) = finish_block(
        &scratch.direction[b],
        &block_input(tb, k, m),
        &theta,
        &scratch.kept[b],
        tb.g_star,
        tb.mu,
    );
    rows.store(h, &block_rows(tb.index, k, m)[..m], &o);
    store_outputs(tb, k, m, &force, &sliding);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn md_batch_avx512(h: &mut [MdHistory], tb: &mut TangentialBatch<'_>) {
    md_batch_body(rows_avx512::Avx512Rows::new(), h, tb)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn md_batch_avx2(h: &mut [MdHistory], tb: &mut TangentialBatch<'_>) {
    md_batch_body(rows_avx2::Avx2Rows::new(), h, tb)
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod rows_avx512;

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod rows_avx2;

/// Instruction sets the lane-parallel kernels are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512 F, DQ and VL (8 f64 lanes per register).
    Avx512,
    /// AVX2 (4 f64 lanes).
    Avx2,
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
}

impl Isa {
    /// The instruction set the kernels run on (decided once per process): the
    /// best this CPU supports, or a lower one named by the environment variable
    /// `FORCECHAIN_ISA` (`avx512`, `avx2`, `baseline`) — to compare their speed,
    /// or to check that they give the same bits. A name the CPU cannot run, or an
    /// unknown one, falls back to the best supported.
    pub fn detect() -> Isa {
        static ISA: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *ISA.get_or_init(|| {
            let best = Isa::best_supported();
            let rank = |i: Isa| match i {
                Isa::Baseline => 0,
                Isa::Avx2 => 1,
                Isa::Avx512 => 2,
            };
            match std::env::var("FORCECHAIN_ISA")
                .ok()
                .as_deref()
                .and_then(Isa::parse)
            {
                Some(wanted) if rank(wanted) <= rank(best) => wanted,
                _ => best,
            }
        })
    }

    /// The best instruction set this CPU supports.
    pub fn best_supported() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512dq")
                && std::is_x86_feature_detected!("avx512vl")
            {
                return Isa::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// The instruction set of a lower-case name (`avx512`, `avx2`, `baseline`).
    pub fn parse(name: &str) -> Option<Isa> {
        match name.trim().to_ascii_lowercase().as_str() {
            "avx512" => Some(Isa::Avx512),
            "avx2" => Some(Isa::Avx2),
            "baseline" => Some(Isa::Baseline),
            _ => None,
        }
    }

    /// Lower-case name (`avx512`, `avx2`, `baseline`).
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Baseline => "baseline",
        }
    }
}

/// The lane-parallel M-D batch update, on the best instruction set of this CPU.
#[allow(unsafe_code)]
pub(crate) fn md_update_batch(h: &mut [MdHistory], tb: &mut TangentialBatch<'_>) {
    #[cfg(target_arch = "x86_64")]
    match Isa::detect() {
        // SAFETY: Isa::detect reports only features detected on this CPU.
        Isa::Avx512 => return unsafe { md_batch_avx512(h, tb) },
        // SAFETY: as above.
        Isa::Avx2 => return unsafe { md_batch_avx2(h, tb) },
        Isa::Baseline => {}
    }
    // two lanes or none: the branchy law contact by contact is faster (the block
    // loop in SSE2 gave 5.8e6 grain-steps/s on the 12000-grain bench pile, this
    // 8.6-9.0e6), with the same bits
    update_each(&super::MindlinDeresiewicz, h, tb)
}

#[cfg(test)]
mod tests {
    use super::*;

    type Variant = fn(&mut [MdHistory], &mut TangentialBatch<'_>);

    /// Every compiled variant the CPU can run (baseline always).
    #[allow(unsafe_code)]
    fn variants() -> Vec<(&'static str, Variant)> {
        let mut v: Vec<(&'static str, Variant)> = vec![
            ("scalar", |h, b| {
                update_each(&super::super::MindlinDeresiewicz, h, b)
            }),
            ("baseline", |h, b| md_batch_body(PortableRows, h, b)),
        ];
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: feature detected just above.
                v.push(("avx2", |h, b| unsafe { md_batch_avx2(h, b) }));
            }
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512dq")
                && std::is_x86_feature_detected!("avx512vl")
            {
                // SAFETY: as above.
                v.push(("avx512", |h, b| unsafe { md_batch_avx512(h, b) }));
            }
        }
        v
    }

    /// `fast` moves the same bits as the portable rows, both ways: every
    /// branch, directions −1, 0, +1 and the i8 extremes, signed zeros, NaN and
    /// subnormal forces; the store writes only its `m` rows.
    fn same_bits_as_portable<R: Rows>(fast: R) {
        use super::super::md_step::Branch;
        let branches = [Branch::Loading, Branch::Unloading, Branch::Reloading];
        let directions = [-1i8, 0, 1, i8::MIN, i8::MAX];
        let odd = [0.0, -0.0, f64::NAN, 5e-324, -1.5e300, 0.03];
        let h: Vec<MdHistory> = (0..45)
            .map(|c| MdHistory {
                force: odd[c % odd.len()],
                t_star: c as f64 * 1e-3 - 0.02,
                t_2star: -(c as f64) * 7e-4,
                normal_prev: odd[(c + 2) % odd.len()].abs() + c as f64,
                branch: branches[c % 3],
                direction: directions[c % directions.len()],
            })
            .collect();
        let key = |x: &MdHistory| {
            (
                [x.force, x.t_star, x.t_2star, x.normal_prev].map(f64::to_bits),
                x.branch,
                x.direction,
            )
        };
        let block_bits = |b: &Block| {
            [
                b.force,
                b.t_star,
                b.t_2star,
                b.normal_prev,
                b.branch,
                b.direction,
            ]
            .map(|a| a.map(f64::to_bits))
        };
        for start in 0..h.len() - LANES {
            let rows: [usize; LANES] = by_lane(|l| (start * 7 + l * 5) % h.len());
            let (a, b) = (PortableRows.load(&h, &rows), fast.load(&h, &rows));
            assert_eq!(block_bits(&a), block_bits(&b), "load at {start}");
            for m in [LANES, 3] {
                let (mut ha, mut hb) = (vec![MdHistory::default(); h.len()], h.clone());
                hb.iter_mut().for_each(|x| *x = MdHistory::default());
                PortableRows.store(&mut ha, &rows[..m], &a);
                fast.store(&mut hb, &rows[..m], &a);
                let ka: Vec<_> = ha.iter().map(key).collect();
                let kb: Vec<_> = hb.iter().map(key).collect();
                assert_eq!(ka, kb, "store at {start}, {m} rows");
            }
        }
    }

    /// The AVX-512 transposition moves the same bits as the portable one.
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[allow(unsafe_code)]
    fn avx512_rows_move_the_same_bits() {
        let Some(rows) = avx512_rows() else { return };
        same_bits_as_portable(rows);
    }

    /// The AVX-512 cube roots have the bits of `cbrt_unit` lane by lane: at 0, 1,
    /// NaN, −0, negatives, values above 1, subnormals, the smallest and largest
    /// normals and 400 000 pseudo-random numbers of (0, 1) and random bit
    /// patterns (the first guess's exact ⌊t/3⌋ over every kind of t).
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[allow(unsafe_code)]
    fn avx512_roots_have_the_bits_of_cbrt_unit() {
        let Some(rows) = avx512_rows() else { return };
        roots_have_the_bits_of_cbrt_unit(rows);
    }

    /// The AVX2 cube roots (the u64 ↔ f64 conversions by the 2⁵² bias) have
    /// the bits of `cbrt_unit` on the inputs of the AVX-512 test.
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[allow(unsafe_code)]
    fn avx2_roots_have_the_bits_of_cbrt_unit() {
        let Some(rows) = avx2_rows_if_any() else {
            return;
        };
        roots_have_the_bits_of_cbrt_unit(rows);
    }

    /// `fast.roots` has the bits of `cbrt_unit` lane by lane (the inputs of
    /// `avx512_roots_have_the_bits_of_cbrt_unit`).
    fn roots_have_the_bits_of_cbrt_unit<R: Rows>(rows: R) {
        let edges = [
            0.0,
            1.0,
            f64::NAN,
            -0.0,
            -0.5,
            2.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e-310,
            0.999_999_999_999_999_9,
            1e-300,
            f64::INFINITY,
            0.125,
            0.3,
            0.7,
        ];
        let mut inputs: Vec<f64> = edges.to_vec();
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        for k in 0..400_000u64 {
            // splitmix64
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut v = z;
            v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            v ^= v >> 31;
            inputs.push(if k % 4 == 0 {
                f64::from_bits(v)
            } else {
                (v >> 11) as f64 / (1u64 << 53) as f64
            });
        }
        for x in inputs.chunks_exact(LANES) {
            let x: &[f64; LANES] = x.try_into().expect("8 lanes");
            let y = rows.roots(x);
            for l in 0..LANES {
                assert_eq!(
                    y[l].to_bits(),
                    cbrt_unit(x[l]).to_bits(),
                    "x = {:e} ({:#x})",
                    x[l],
                    x[l].to_bits()
                );
            }
        }
    }

    /// The AVX2 transposition moves the same bits as the portable one.
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[allow(unsafe_code)]
    fn avx2_rows_move_the_same_bits() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: test skipped");
            return;
        }
        // SAFETY: the feature was detected above.
        same_bits_as_portable(unsafe { avx2_rows() });
    }

    /// The AVX2 token, made inside code compiled with the feature.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn avx2_rows() -> rows_avx2::Avx2Rows {
        rows_avx2::Avx2Rows::new()
    }

    /// The AVX-512 listing of the lanes that need their root, and the taking
    /// back of their θ, equal the portable ones for every mask of 8 lanes, every
    /// block length and a list already partly filled; taking back what was
    /// listed gives each listed lane its own value and the others `free`.
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[allow(unsafe_code)]
    fn avx512_list_and_take_match_portable() {
        let Some(fast) = avx512_rows() else { return };
        list_and_take_match_portable(fast);
    }

    /// The AVX2 listing and taking (table-driven permutes per 4-lane half)
    /// equal the portable ones, as in `avx512_list_and_take_match_portable`.
    #[cfg(target_arch = "x86_64")]
    #[test]
    #[allow(unsafe_code)]
    fn avx2_list_and_take_match_portable() {
        let Some(fast) = avx2_rows_if_any() else {
            return;
        };
        list_and_take_match_portable(fast);
    }

    /// The AVX2 token where this CPU has the feature, else `None` (the test
    /// that asks is then skipped, saying so).
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn avx2_rows_if_any() -> Option<rows_avx2::Avx2Rows> {
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the feature was detected just above.
            Some(unsafe { avx2_rows() })
        } else {
            eprintln!("no AVX2 on this CPU: test skipped");
            None
        }
    }

    /// `fast`'s listing and taking back equal the portable ones for every
    /// mask of 8 lanes, every block length and a list already partly filled
    /// (at every offset of a block, and at the last block of a group); taking
    /// back what was listed gives each listed lane its own value and the
    /// others `free`.
    fn list_and_take_match_portable<R: Rows>(fast: R) {
        let theta3: [f64; LANES] = by_lane(|l| 0.1 * (l + 1) as f64);
        let free: [f64; LANES] = by_lane(|l| -(l as f64) - 0.5);
        for bits in 0u32..256 {
            let need: [bool; LANES] = by_lane(|l| bits >> l & 1 == 1);
            for m in 1..=LANES {
                let (mask, count) = need_mask(&need, m);
                assert_eq!(u32::from(mask), bits & ((1 << m) - 1), "need_mask");
                assert_eq!(count, mask.count_ones() as usize, "need_mask's count");
                for listed in (0..LANES).chain([GROUP - LANES]) {
                    let mut a = [f64::NAN; LISTED];
                    let mut b = a;
                    PortableRows.list(&theta3, mask, &mut a, listed);
                    fast.list(&theta3, mask, &mut b, listed);
                    let want = listed + (0..m).filter(|&l| need[l]).count();
                    assert_eq!(listed + count, want, "mask {bits:08b}, {m} lanes");
                    let bits_of = |x: &[f64]| x.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits_of(&a[..want]), bits_of(&b[..want]), "mask {bits:08b}");
                    let ta = PortableRows.take(&a, listed, mask, &free);
                    let tb = fast.take(&b, listed, mask, &free);
                    for l in 0..LANES {
                        let own = if l < m && need[l] { theta3[l] } else { free[l] };
                        assert_eq!(ta[l].to_bits(), own.to_bits(), "portable, lane {l}");
                        assert_eq!(tb[l].to_bits(), own.to_bits(), "mask {bits:08b}, lane {l}");
                    }
                }
            }
        }
    }

    /// The AVX-512 token where this CPU has the features, else `None` (the
    /// test that asks is then skipped, saying so).
    #[cfg(target_arch = "x86_64")]
    #[allow(unsafe_code)]
    fn avx512_rows() -> Option<rows_avx512::Avx512Rows> {
        if std::is_x86_feature_detected!("avx512f")
            && std::is_x86_feature_detected!("avx512dq")
            && std::is_x86_feature_detected!("avx512vl")
        {
            // SAFETY: the features were detected just above.
            Some(unsafe { fast_rows() })
        } else {
            eprintln!("no AVX-512 on this CPU: test skipped");
            None
        }
    }

    /// The AVX-512 token, made inside code compiled with the features.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512dq,avx512vl")]
    fn fast_rows() -> rows_avx512::Avx512Rows {
        rows_avx512::Avx512Rows::new()
    }

    /// Scratch holding what no batch may read before writing it: NaN directions, θ,
    /// roots and kept preludes, every lane needing its root, list offsets past
    /// the list (a stale read gives NaN forces or a slice panic).
    fn poisoned() -> BatchScratch {
        let nan = [f64::NAN; LANES];
        BatchScratch {
            direction: [nan; GROUP_BLOCKS],
            theta: [nan; GROUP_BLOCKS],
            needs: [u8::MAX; GROUP_BLOCKS],
            from: [usize::MAX / 2; GROUP_BLOCKS],
            roots: [f64::NAN; LISTED],
            kept: [KeptBlock {
                s: nan,
                t: nan,
                dd: nan,
                t_star: nan,
                t_2star: nan,
                branch: nan,
                mu_dn: nan,
                trial: nan,
                reset_np: nan,
            }; GROUP_BLOCKS],
        }
    }

    /// The bits of a history, signed zeros and NaN included.
    type HistoryBits = ([u64; 4], u8, i8);

    fn history_bits(x: &MdHistory) -> HistoryBits {
        (
            [x.force, x.t_star, x.t_2star, x.normal_prev].map(f64::to_bits),
            x.branch as u8,
            x.direction,
        )
    }

    /// Each variant (`variants`) driven from the histories `h0` for `steps` steps,
    /// `at(step)` giving N, a and Δδ of every contact (μ = 0.4, a poisoned
    /// scratch and NaN / `true` in the outputs before each step): its name, the
    /// bits of its final histories and of every step's forces and sliding flags.
    fn drive_every_variant(
        h0: &[MdHistory],
        index: &[u32],
        steps: usize,
        at: impl Fn(usize) -> (Vec<f64>, Vec<f64>, Vec<f64>),
    ) -> Vec<(&'static str, Vec<HistoryBits>, Vec<u64>)> {
        let count = index.len();
        let r = vec![5e-4; count];
        variants()
            .into_iter()
            .map(|(name, f)| {
                let mut h = h0.to_vec();
                let mut trace = Vec::new();
                for step in 0..steps {
                    let (n, a, disp) = at(step);
                    let (mut fo, mut so) = (vec![f64::NAN; count], vec![true; count]);
                    f(
                        &mut h,
                        &mut TangentialBatch {
                            index,
                            normal_force: &n,
                            contact_radius: &a,
                            r_star: &r,
                            displacement: &disp,
                            g_star: 1.2e10,
                            friction: 0.4,
                            force: &mut fo,
                            sliding: &mut so,
                            scratch: &mut poisoned(),
                        },
                    );
                    trace.extend(fo.iter().map(|x| x.to_bits()));
                    trace.extend(so.iter().map(|&s| s as u64));
                }
                (name, h.iter().map(history_bits).collect(), trace)
            })
            .collect()
    }

    /// A virgin contact (no loading direction) that does not move carries no
    /// force and keeps no memory, contact by contact and in every batch (whose
    /// finishing pass reads nothing of the state but its direction): fields left
    /// by an outside source are cleared, only N is remembered.
    #[test]
    fn virgin_contacts_hold_no_memory() {
        use super::super::md_step::Branch;
        let stale = MdHistory {
            force: 0.3,
            t_star: -0.2,
            t_2star: 0.1,
            normal_prev: 0.04,
            branch: Branch::Unloading,
            direction: 0,
        };
        let fresh = MdHistory {
            normal_prev: 0.05,
            ..MdHistory::default()
        };
        let count = 11;
        let index: Vec<u32> = (0..count as u32).collect();
        let runs = drive_every_variant(&vec![stale; count], &index, 1, |_| {
            (vec![0.05; count], vec![1e-5; count], vec![0.0; count])
        });
        for (name, h, trace) in &runs {
            assert_eq!(h, &vec![history_bits(&fresh); count], "{name}: histories");
            assert!(trace.iter().all(|&x| x == 0), "{name}: a force or sliding");
        }
    }

    /// The interleaved roots and the split into whole blocks and a last partial
    /// one, at every length up to a few blocks and around a group: lists that
    /// are empty, shorter than [`ROOTS_AHEAD`] blocks, or as long as the group
    /// (every lane taking its root).
    #[test]
    fn every_length_and_share_of_roots_gives_the_bits_of_the_scalar_law() {
        use super::super::md_step::{needs_cube_root, theta_cubed};
        let lengths = (1..=4 * LANES + 1).chain([GROUP - 1, GROUP, GROUP + 1, 2 * GROUP + 9]);
        for count in lengths {
            // share of roots: none (Δδ = 0), every lane (contacts loaded to T
            // below μN, loading further by a small Δδ: micro-slip), or mixed
            // (with reversals and gross sliding)
            for share in [0usize, 1, 3] {
                let index: Vec<u32> = (0..count as u32).rev().collect();
                let at = |step: usize| {
                    let n: Vec<f64> = (0..count)
                        .map(|c| 0.05 + 1e-4 * ((c * 7 + step) % 5) as f64)
                        .collect();
                    let disp: Vec<f64> = (0..count)
                        .map(|c| match share {
                            0 => 0.0,
                            1 => 1e-9,
                            _ => [0.0, 3e-8, -2e-8][(c + step) % 3],
                        })
                        .collect();
                    (n, vec![1e-5; count], disp)
                };
                let h0 = vec![
                    MdHistory {
                        force: 0.004,
                        normal_prev: 0.05,
                        direction: 1,
                        ..MdHistory::default()
                    };
                    count
                ];
                let steps = 6;
                if share == 1 {
                    // the scalar law's own steps: every contact takes its root
                    let mut h = h0.clone();
                    for step in 0..steps {
                        let (n, a, disp) = at(step);
                        for c in 0..count {
                            let st = Lane::from(h[c]);
                            let x = theta_cubed(&st, n[c], a[c], 1.2e10, 0.4, disp[c]);
                            assert!(
                                needs_cube_root(&st, n[c], a[c], 1.2e10, 0.4, disp[c], x),
                                "{count} contacts, step {step}: contact {c} takes no root"
                            );
                            let input = TangentialInput {
                                normal_force: n[c],
                                contact_radius: a[c],
                                g_star: 1.2e10,
                                r_star: 5e-4,
                                friction: 0.4,
                                displacement: disp[c],
                            };
                            super::super::MindlinDeresiewicz.update(&mut h[c], &input);
                        }
                    }
                }
                let runs = drive_every_variant(&h0, &index, steps, at);
                for (name, h, trace) in &runs[1..] {
                    assert_eq!(
                        h, &runs[0].1,
                        "{name}, {count} contacts, share {share}: histories"
                    );
                    assert!(
                        trace == &runs[0].2,
                        "{name}, {count} contacts, share {share}: forces"
                    );
                }
            }
        }
    }

    /// The branchy scalar law and the baseline, AVX2 and AVX-512 builds of the
    /// block loop give the same bits on contacts in every branch (driven through
    /// reversals, micro-slip, sliding, opening and virgin Δδ = 0).
    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        // two groups, the second ending in a ragged block
        let count = GROUP + 37;
        let index: Vec<u32> = (0..count as u32).collect();
        let runs = drive_every_variant(&vec![MdHistory::default(); count], &index, 300, |step| {
            let ph = step as f64 * 0.11;
            let n: Vec<f64> = (0..count)
                .map(|c| {
                    let open = (c + step) % 13 == 0;
                    if open {
                        0.0
                    } else {
                        0.05 * (1.0 + 0.6 * (ph + c as f64).sin())
                    }
                })
                .collect();
            let a: Vec<f64> = n.iter().map(|&n| 1e-5 * (n / 0.05).cbrt()).collect();
            let disp: Vec<f64> = (0..count)
                .map(|c| {
                    if c % 5 == 0 {
                        0.0
                    } else {
                        (1.0 + c as f64 * 0.1) * 2e-8 * (2.0 * ph + c as f64).cos()
                    }
                })
                .collect();
            (n, a, disp)
        });
        let sliding = runs[0].2.iter().filter(|&&x| x == 1).count();
        assert!(sliding > 0, "the drive never reached gross sliding");
        for (name, h, trace) in &runs[1..] {
            assert_eq!(h, &runs[0].1, "{name} histories differ from the scalar law");
            assert!(
                trace == &runs[0].2,
                "{name} forces differ from the scalar law"
            );
        }
    }
}
