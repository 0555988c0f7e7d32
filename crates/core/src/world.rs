//! The world: grain state, domain, contact table, and one velocity-Verlet step.
//!
//! One step of length Δt (mobile grains only):
//!
//! 1. v ← v + ½Δt (F/m − g ŷ), ω ← ω + ½Δt τ/I;  x ← x + Δt v (x wrapped into [0, W))
//! 2. if some grain moved more than skin/2 since the last rebuild: new neighbour
//!    list, histories merged;
//! 3. forces: each pair and each floor contact, Δδ = v_t Δt with the half-step
//!    velocities, summed per grain in the fixed order of the sorted pair list,
//!    the floor last (same bits on any thread count; see `BlockPlan`);
//! 4. v ← v + ½Δt (F/m − g ŷ), ω ← ω + ½Δt τ/I.
//!
//! [`World::advance`] runs several steps with stage 4 of one step and stage 1 of
//! the next in the same pass over the grains; two parallel regions per step.
//!
//! Contact kinematics for the pair (i, j), n from i to j, t = (−n_y, n_x):
//! lever arms l = R − α/2, v_t = (v_j − v_i)·t − ω_i l_i − ω_j l_j.
//! The force on j is F_n n + F_t t with F_n = max(0, N − η_n v_n) and
//! F_t = −(T + η_t v_t), |T + η_t v_t| ≤ μF_n; the torques are −l_i F_t on i and
//! −l_j F_t on j. The floor is the body j = −1 with n = (0, −1).
//!
//! The tangential law is given the total normal force F_n (damping included)
//! as its N: at rest the two are equal, so the M-D closed forms are unchanged,
//! and in an impact Coulomb's limit is μ times the force that actually presses
//! the surfaces together (as LAMMPS caps with μ|F_n,total|); with the elastic N
//! instead, the oblique-impact spin of physics.md §7 came out 6 % low.

use crate::contact::damping::NormalDamping;
use crate::contact::table::{ContactTable, PairForce};
use crate::contact::tangential::TangentialLaw;
use crate::domain::{Domain, Floor};
use crate::integrate::{kick_drift, GrainRun, KickDrift, LocalDamping};
use crate::material::{Material, PairParams};
use crate::neighbor::CellGrid;
use crate::pair_kernel::{pair_chunk, wall_force, ChunkScratch, Kinematics, Uniform, FORCE_CHUNK};
use crate::particles::Particles;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Smallest number of items a parallel task gets (below it the work stays on one thread).
const MIN_CHUNK: usize = 512;

/// Numerical and dissipation settings of a world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Time step Δt (s).
    pub dt: f64,
    /// Verlet skin added to the contact distance in the neighbour list (m).
    pub skin: f64,
    /// Normal damping law.
    pub damping: NormalDamping,
    /// Tangential viscous damping as a ratio of the normal coefficient: η_t = γ_t η_n.
    pub tangential_damping: f64,
    /// The grains' material (all grains share it).
    pub material: Material,
}

/// Elastic constants of a kind of pair, mixed once.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Mixed {
    pub(crate) e_star: f64,
    pub(crate) g_star: f64,
    pub(crate) friction: f64,
}

impl Mixed {
    fn of(a: &Material, b: &Material, friction: f64) -> Self {
        let p = PairParams::mix(
            &crate::Body::sphere(1.0, *a),
            &crate::Body::sphere(1.0, *b),
            friction,
        );
        Mixed {
            e_star: p.e_star,
            g_star: p.g_star,
            friction,
        }
    }

    #[inline]
    pub(crate) fn pair(&self, r_star: f64, m_star: f64) -> PairParams {
        PairParams {
            r_star,
            e_star: self.e_star,
            g_star: self.g_star,
            m_star,
            friction: self.friction,
        }
    }
}

/// Diagnostics of the current state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Kinetic energy (translation + rotation) of the mobile grains (J).
    pub kinetic_energy: f64,
    /// Mean kinetic energy per mobile grain divided by m g d of the mean grain.
    pub kinetic_per_grain_mgd: f64,
    /// Unbalanced force ratio: mean over mobile grains of |ΣF + m g| divided by the
    /// mean contact force magnitude (∞ with no contact).
    pub unbalanced_force_ratio: f64,
    /// Largest |ΣF + m g| / (m g) over mobile grains with two or more contacts.
    pub max_imbalance_mg: f64,
    /// Contacts in force (grain–grain and grain–floor).
    pub contacts: usize,
}

/// What made a state unusable.
#[derive(Clone, Debug, PartialEq)]
pub enum Instability {
    /// A grain's position, velocity or angular velocity is NaN or infinite.
    NonFinite {
        /// The grain.
        grain: usize,
        /// Which quantity.
        quantity: &'static str,
    },
    /// Two bodies overlap by more than the safe fraction of the smaller radius.
    Overlap {
        /// The grain.
        grain: usize,
        /// The other grain, or −1 for the floor.
        other: i64,
        /// Overlap / smaller radius.
        fraction: f64,
    },
}

/// Everything that determines the future of a world, for checkpoints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldState<H> {
    /// Grain state, forces included.
    pub particles: Particles,
    /// Grain–grain contact table.
    pub pairs: ContactTable<H>,
    /// Floor contacts of the grains near the floor, keyed by grain id.
    pub walls: ContactTable<H, u32>,
    /// Positions at the last neighbour rebuild: with them the saved lists stay
    /// valid on load and the rebuild schedule is that of an uninterrupted run.
    pub ref_x: Vec<f64>,
    /// See `ref_x`.
    pub ref_y: Vec<f64>,
    /// Steps taken.
    pub step: u64,
}

/// A DEM world generic over the tangential law `L`.
#[derive(Clone, Debug)]
pub struct World<L: TangentialLaw> {
    /// The tangential law.
    pub law: L,
    /// The domain.
    pub domain: Domain,
    /// Settings.
    pub settings: Settings,
    /// Grains.
    pub particles: Particles,
    /// Grain–grain contact table.
    pub pairs: ContactTable<L::History>,
    /// Floor contacts of the mobile grains within a skin of the floor at the last
    /// rebuild (a grain moves less than skin/2 before the next), keyed by grain id.
    pub walls: ContactTable<L::History, u32>,
    /// Steps taken.
    pub step: u64,
    /// Neighbour-list rebuilds so far (in this process).
    pub rebuilds: u64,
    /// Cundall local damping applied after each step's force reduction, if any
    /// (set between advances, e.g. by a protocol's phase).
    pub local_damping: Option<LocalDamping>,
    /// With local damping, the undamped contact forces of the last recorded
    /// evaluation, for the diagnostics (the stored forces are the damped ones).
    undamped: Option<Box<[Vec<f64>; 2]>>,
    grain_pair: Mixed,
    wall_pair: Option<Mixed>,
    grid: CellGrid,
    ref_x: Vec<f64>,
    ref_y: Vec<f64>,
    pair_buf: Vec<(u32, u32)>,
    contact_count: Vec<u32>,
    wall_buf: Vec<u32>,
    /// Per grain, the pairs it belongs to (CSR over `incidence`), in pair order.
    incidence_start: Vec<u32>,
    /// Pair index × 2, + 1 when the grain is the pair's j.
    incidence: Vec<u32>,
    /// How the pairs and grains are cut into ranges for the parallel force loop.
    plan: BlockPlan,
    /// Per range, its outliers' sums and deferred contributions (scratch).
    scratch: Vec<RangeScratch>,
    /// Index of each grain's floor contact in `walls`, or `u32::MAX` (rebuilt with the incidence).
    floor_slot: Vec<u32>,
}

impl<L: TangentialLaw> World<L> {
    /// Builds a world and evaluates the initial forces (no tangential displacement).
    pub fn new(law: L, domain: Domain, settings: Settings, particles: Particles) -> Self {
        let mut w = Self::empty(law, domain, settings, particles);
        w.rebuild();
        w.compute_forces(0.0);
        w
    }

    /// Restores a world from a checkpointed state (forces included).
    pub fn from_state(
        law: L,
        domain: Domain,
        settings: Settings,
        s: WorldState<L::History>,
    ) -> Self {
        let mut w = Self::empty(law, domain, settings, s.particles);
        w.pairs = s.pairs;
        w.walls = s.walls;
        w.step = s.step;
        if s.ref_x.len() == w.particles.len() && s.ref_y.len() == w.particles.len() {
            // the saved candidate lists are still a valid Verlet list for these positions
            w.ref_x = s.ref_x;
            w.ref_y = s.ref_y;
            w.build_incidence();
        } else {
            w.rebuild();
        }
        w
    }

    fn empty(law: L, domain: Domain, settings: Settings, particles: Particles) -> Self {
        let m = settings.material;
        let wall_pair = match domain.floor {
            Floor::Flat(wm) => Some(Mixed::of(&m, &wm, wm.friction)),
            _ => None,
        };
        World {
            law,
            domain,
            settings,
            particles,
            pairs: ContactTable::default(),
            walls: ContactTable::default(),
            step: 0,
            rebuilds: 0,
            local_damping: None,
            undamped: None,
            grain_pair: Mixed::of(&m, &m, m.friction),
            wall_pair,
            grid: CellGrid::default(),
            ref_x: Vec::new(),
            ref_y: Vec::new(),
            pair_buf: Vec::new(),
            contact_count: Vec::new(),
            wall_buf: Vec::new(),
            incidence_start: Vec::new(),
            incidence: Vec::new(),
            floor_slot: Vec::new(),
            plan: BlockPlan::default(),
            scratch: Vec::new(),
        }
    }

    /// The state to checkpoint.
    pub fn state(&self) -> WorldState<L::History> {
        WorldState {
            particles: self.particles.clone(),
            pairs: self.pairs.clone(),
            walls: self.walls.clone(),
            ref_x: self.ref_x.clone(),
            ref_y: self.ref_y.clone(),
            step: self.step,
        }
    }

    /// Simulated time t = steps × Δt (s).
    pub fn time(&self) -> f64 {
        self.step as f64 * self.settings.dt
    }

    /// Neighbour list from scratch, histories merged.
    pub fn rebuild(&mut self) {
        let mut buf = std::mem::take(&mut self.pair_buf);
        self.grid
            .pairs(&self.domain, &self.particles, self.settings.skin, &mut buf);
        self.pairs.merge(&buf);
        self.pair_buf = buf;
        // Floor candidates: a grain moves less than skin/2 before the next rebuild.
        let mut wb = std::mem::take(&mut self.wall_buf);
        wb.clear();
        if self.wall_pair.is_some() {
            let p = &self.particles;
            wb.extend(
                (0..p.len())
                    .filter(|&i| p.is_mobile(i) && p.y[i] - p.radius[i] < self.settings.skin)
                    .map(|i| i as u32),
            );
        }
        self.walls.merge(&wb);
        self.wall_buf = wb;
        self.build_incidence();
        self.ref_x.clone_from(&self.particles.x);
        self.ref_y.clone_from(&self.particles.y);
        self.rebuilds += 1;
    }

    /// Per-grain lists of pair indices in increasing pair order (the first one
    /// decides which range of the parallel scatter owns the grain), and each
    /// grain's floor slot.
    fn build_incidence(&mut self) {
        let n = self.particles.len();
        self.incidence_start.clear();
        self.incidence_start.resize(n + 1, 0);
        for &(i, j) in &self.pairs.keys {
            self.incidence_start[i as usize + 1] += 1;
            self.incidence_start[j as usize + 1] += 1;
        }
        for g in 0..n {
            self.incidence_start[g + 1] += self.incidence_start[g];
        }
        self.incidence.clear();
        self.incidence.resize(self.incidence_start[n] as usize, 0);
        let mut fill: Vec<u32> = self.incidence_start[..n].to_vec();
        for (k, &(i, j)) in self.pairs.keys.iter().enumerate() {
            let k = k as u32;
            self.incidence[fill[i as usize] as usize] = 2 * k;
            fill[i as usize] += 1;
            self.incidence[fill[j as usize] as usize] = 2 * k + 1;
            fill[j as usize] += 1;
        }
        self.fill_floor_slots();
        self.plan.ranges = 0;
    }

    /// `floor_slot` from the floor contacts' grain ids.
    fn fill_floor_slots(&mut self) {
        self.floor_slot.clear();
        self.floor_slot.resize(self.particles.len(), u32::MAX);
        for (k, &i) in self.walls.keys.iter().enumerate() {
            self.floor_slot[i as usize] = k as u32;
        }
    }

    /// Half of the velocity-Verlet kick: v ← v + h (F/m − g ŷ), ω ← ω + h τ/I (mobile grains).
    pub fn kick(&mut self, h: f64) {
        crate::integrate::kick(&mut self.particles, h, self.domain.gravity);
    }

    /// The drift: x ← x + Δt v, wrapped into [0, W) (mobile grains).
    pub fn drift(&mut self, dt: f64) {
        crate::integrate::drift(&mut self.particles, dt, &self.domain);
    }

    /// The first half kick and the drift in one pass over the grains (the same
    /// operations per grain as [`kick`](Self::kick) then [`drift`](Self::drift);
    /// with `pending`, the previous step's second half kick comes first, as a
    /// separate kick by h), reporting whether any grain moved more than skin/2
    /// since the last rebuild.
    fn kick_drift(&mut self, h: f64, dt: f64, pending: bool) -> bool {
        let g = self.domain.gravity;
        let d = self.domain;
        let half = 0.5 * self.settings.skin;
        let lim = half * half;
        let p = &mut self.particles;
        let n = p.len();
        if self.ref_x.len() != n || self.ref_y.len() != n {
            if pending {
                self.kick(h);
            }
            self.kick(h);
            self.drift(dt);
            return true;
        }
        let k = KickDrift {
            h,
            dt,
            gravity: g,
            limit: lim,
            pending,
        };
        // on one thread one run of all grains (no splitting), else runs of MIN_CHUNK
        let c = if rayon::current_num_threads() == 1 {
            n.max(1)
        } else {
            MIN_CHUNK
        };
        (
            p.x.par_chunks_mut(c),
            p.y.par_chunks_mut(c),
            p.vx.par_chunks_mut(c),
            p.vy.par_chunks_mut(c),
            p.omega.par_chunks_mut(c),
            p.fx.par_chunks(c),
            p.fy.par_chunks(c),
            p.torque.par_chunks(c),
            p.inv_mass.par_chunks(c),
            p.inv_inertia.par_chunks(c),
            self.ref_x.par_chunks(c),
            self.ref_y.par_chunks(c),
        )
            .into_par_iter()
            .map(
                |(x, y, vx, vy, omega, fx, fy, torque, inv_mass, inv_inertia, ref_x, ref_y)| {
                    kick_drift(
                        GrainRun {
                            x,
                            y,
                            vx,
                            vy,
                            omega,
                            fx,
                            fy,
                            torque,
                            inv_mass,
                            inv_inertia,
                            ref_x,
                            ref_y,
                        },
                        &k,
                        &d,
                    )
                },
            )
            .reduce(|| false, |a, b| a || b)
    }

    /// Advances the world by one step.
    pub fn step(&mut self) {
        self.advance(1);
    }

    /// Advances the world by `steps` steps, with the same bits as as many calls
    /// of [`step`](Self::step). Between two of these steps the second half kick of
    /// the one and the first half kick of the next are applied in the same pass
    /// over the grains (one after the other, the same operations), which saves a
    /// pass and a parallel region per step; only the state after the last step
    /// is observable.
    pub fn advance(&mut self, steps: u64) {
        let dt = self.settings.dt;
        // R and 1/m do not change within an advance (checked at each one, as
        // `particles` is public)
        let uniform = self.uniform_grains();
        // the steps run on a worker thread of the pool, so that each parallel
        // region below is a cheap join rather than a job injected from outside
        // and waited for on a lock
        rayon::scope(|_| {
            for s in 0..steps {
                // the previous step's second half kick, still pending
                let pending = s > 0;
                if self.kick_drift(0.5 * dt, dt, pending) {
                    self.rebuild();
                }
                // only the last step's pair forces can be observed
                let record = s + 1 == steps;
                self.forces(dt, record, uniform);
                self.damp(record);
                self.step += 1;
            }
            if steps > 0 {
                self.kick(0.5 * dt);
            }
        });
    }

    /// Local damping of the forces just reduced, if it is on; on the `record`
    /// step the undamped forces are kept for [`diagnostics`](Self::diagnostics).
    fn damp(&mut self, record: bool) {
        let Some(c) = self.local_damping else {
            if record {
                self.undamped = None;
            }
            return;
        };
        if record {
            let p = &self.particles;
            self.undamped = Some(Box::new([p.fx.clone(), p.fy.clone()]));
        }
        c.apply(&mut self.particles, self.domain.gravity);
    }

    /// Appends grains (at rest or moving, never overlapping another: the caller's
    /// duty) between advances, with their masses from the grains' density, and
    /// rebuilds the neighbour lists. New grains take the next ids, so every pair
    /// key (i, j) and every floor key stays valid and the histories carry over;
    /// their forces are zero until the next step evaluates them.
    pub fn insert(&mut self, grains: &[crate::GrainInit]) {
        if grains.is_empty() {
            return;
        }
        let add = Particles::from_grains(grains, self.settings.material.density);
        let p = &mut self.particles;
        for (col, new) in [
            (&mut p.x, add.x),
            (&mut p.y, add.y),
            (&mut p.vx, add.vx),
            (&mut p.vy, add.vy),
            (&mut p.omega, add.omega),
            (&mut p.radius, add.radius),
            (&mut p.mass, add.mass),
            (&mut p.inv_mass, add.inv_mass),
            (&mut p.inv_inertia, add.inv_inertia),
            (&mut p.fx, add.fx),
            (&mut p.fy, add.fy),
            (&mut p.torque, add.torque),
        ] {
            col.extend(new);
        }
        self.undamped = None;
        self.rebuild();
    }

    /// R and 1/m shared by every grain, if they are (the pair kernel then reads
    /// them as constants).
    fn uniform_grains(&self) -> Option<Uniform> {
        Uniform::of(&self.particles.radius, &self.particles.inv_mass)
    }

    /// Evaluates every contact force with tangential increments Δδ = v_t `dt`,
    /// then reduces them per grain in a fixed order.
    pub fn compute_forces(&mut self, dt: f64) {
        self.forces(dt, true, self.uniform_grains());
    }

    /// Cuts the pairs into `r` contiguous ranges of whole chunks and the grains into
    /// `r` contiguous blocks, and finds each grain's owning range (see [`BlockPlan`]).
    fn plan_blocks(&mut self, r: usize) {
        let keys = &self.pairs.keys;
        let n = self.particles.len();
        let nchunks = keys.len().div_ceil(FORCE_CHUNK);
        let plan = &mut self.plan;
        plan.pair_bounds.clear();
        plan.pair_bounds
            .extend((0..=r).map(|t| ((t * nchunks / r) * FORCE_CHUNK).min(keys.len())));
        let pb = &plan.pair_bounds;
        let range_of = |k: u32| pb.partition_point(|&b| b <= k as usize) - 1;
        // block t starts at the first grain of range t's first pair
        plan.grain_bounds.clear();
        plan.grain_bounds.push(0);
        for &b in &pb[1..r] {
            let g = keys.get(b).map_or(n, |k| k.0 as usize);
            let prev = plan.grain_bounds[plan.grain_bounds.len() - 1];
            plan.grain_bounds.push(g.max(prev));
        }
        plan.grain_bounds.push(n);
        let gb = &plan.grain_bounds;
        let (start, inc) = (&self.incidence_start, &self.incidence);
        plan.owner.clear();
        plan.slot.clear();
        plan.slot.resize(n, u32::MAX);
        plan.outliers.clear();
        plan.outliers.resize_with(r, Vec::new);
        plan.late.clear();
        plan.is_late.clear();
        plan.is_late.resize(n, false);
        let mut block = 0;
        for g in 0..n {
            while g >= gb[block + 1] {
                block += 1;
            }
            let (a, b) = (start[g] as usize, start[g + 1] as usize);
            if a == b {
                plan.owner.push(u32::MAX);
                continue;
            }
            let owner = range_of(inc[a] >> 1);
            plan.owner.push(owner as u32);
            let outlier = owner != block;
            if outlier {
                plan.slot[g] = plan.outliers[owner].len() as u32;
                plan.outliers[owner].push(g as u32);
            }
            if outlier || range_of(inc[b - 1] >> 1) > owner {
                plan.late.push(g as u32);
                plan.is_late[g] = true;
            }
        }
        let walls = &self.walls.keys;
        plan.wall_bounds.clear();
        plan.wall_bounds.extend(
            gb.iter()
                .map(|&g| walls.partition_point(|&w| (w as usize) < g)),
        );
        plan.ranges = r;
        plan.pairs = keys.len();
        plan.walls = walls.len();
        plan.grains = n;
    }

    /// The forces of every pair and floor contact and their sums per grain, in one
    /// parallel region: range t computes its chunks of pairs and scatters each
    /// while in cache into the grains it owns — straight into the force columns
    /// for those of its block, into its side sums for its outliers — and defers
    /// its contributions to grains owned by earlier ranges; then it computes the
    /// floor contacts of its block. After the loop the side sums are copied out
    /// and the deferred contributions added range by range, then the late grains
    /// take their floor contacts. Per grain this is the serial order of additions
    /// (pairs in order, the floor last), so the bits do not depend on the thread
    /// count.
    ///
    /// With `record` false the pairs' force records are kept only while their
    /// chunk is scattered, not written to the contact table (whose `force` then
    /// holds those of an earlier evaluation), and the contact counts are not
    /// kept: in a run of steps only the last step's are observable. `uniform` is
    /// [`uniform_grains`](Self::uniform_grains), found once per advance.
    fn forces(&mut self, dt: f64, record: bool, uniform: Option<Uniform>) {
        let nchunks = self.pairs.keys.len().div_ceil(FORCE_CHUNK);
        let r = rayon::current_num_threads().min(nchunks).max(1);
        let n = self.particles.len();
        let plan = &self.plan;
        if plan.ranges != r
            || plan.pairs != self.pairs.keys.len()
            || plan.walls != self.walls.keys.len()
            || plan.grains != n
            || self.incidence_start.len() != n + 1
        {
            if self.incidence_start.len() != n + 1 {
                self.build_incidence();
            }
            self.plan_blocks(r);
        }
        if self.floor_slot.len() != n {
            self.fill_floor_slots();
        }
        self.contact_count.resize(n, 0);
        self.scratch.resize_with(r, RangeScratch::default);
        let law = self.law;
        let d = &self.domain;
        let s = &self.settings;
        let gp = self.grain_pair;
        let wp = self.wall_pair;
        let plan = &self.plan;
        let Particles {
            x,
            y,
            vx,
            vy,
            omega,
            radius,
            mass,
            inv_mass,
            fx,
            fy,
            torque,
            ..
        } = &mut self.particles;
        let kin = Kinematics {
            x,
            y,
            vx,
            vy,
            omega,
            radius,
            mass,
            inv_mass,
            uniform,
        };
        let ContactTable {
            keys,
            history,
            force,
        } = &mut self.pairs;
        let walls = &mut self.walls;
        let pb = &plan.pair_bounds;
        let gb = &plan.grain_bounds;
        let wb = &plan.wall_bounds;
        let jobs = (
            split_by(&mut history[..], pb),
            split_by(&mut force[..], pb),
            split_by(&mut fx[..], gb),
            split_by(&mut fy[..], gb),
            split_by(&mut torque[..], gb),
            split_by(&mut self.contact_count[..], gb),
            split_by(&mut walls.history[..], wb),
            split_by(&mut walls.force[..], wb),
        );
        let wall_keys = &walls.keys;
        let ur = kin.uniform.map(|u| u.radius);
        jobs.into_par_iter()
            .zip(self.scratch.par_iter_mut())
            .enumerate()
            .for_each(|(t, ((h, f, bfx, bfy, btq, bc, wh, wf), sc))| {
                bfx.fill(0.0);
                bfy.fill(0.0);
                btq.fill(0.0);
                if record {
                    bc.fill(0);
                }
                sc.reset(plan.outliers[t].len());
                let RangeScratch {
                    side,
                    deferred,
                    forces: local,
                } = sc;
                let mut sums = Sums {
                    me: t as u32,
                    lo: gb[t],
                    owner: &plan.owner,
                    slot: &plan.slot,
                    block: (bfx, bfy, btq, bc),
                    side,
                    deferred,
                };
                let k = &keys[pb[t]..pb[t + 1]];
                let mut chunk = Box::<ChunkScratch>::default();
                for ((kc, hc), fc) in k
                    .chunks(FORCE_CHUNK)
                    .zip(h.chunks_mut(FORCE_CHUNK))
                    .zip(f.chunks_mut(FORCE_CHUNK))
                {
                    let fc = if record { fc } else { &mut local[..kc.len()] };
                    pair_chunk(&law, &kin, d, s, &gp, kc, hc, fc, &mut chunk, dt);
                    if record {
                        sums.scatter::<true>(kin.radius, ur, kc, fc);
                    } else {
                        sums.scatter::<false>(kin.radius, ur, kc, fc);
                    }
                }
                if let Some(wp) = wp {
                    let wk = &wall_keys[wb[t]..wb[t + 1]];
                    let (bfx, bfy, btq, bc) = sums.block;
                    for ((&i, h), f) in wk.iter().zip(wh.iter_mut()).zip(wf.iter_mut()) {
                        let i = i as usize;
                        *f = wall_force(&law, &kin, s, &wp, i, h, dt);
                        if !plan.is_late[i] {
                            let k = i - gb[t];
                            add_floor(
                                (&mut bfx[k], &mut bfy[k], &mut btq[k], &mut bc[k]),
                                kin.radius[i],
                                f,
                                record,
                            );
                        }
                    }
                }
            });
        // the outliers' sums from their owners, the deferred contributions in range
        // order, then the late grains' floor contacts
        let p = &mut self.particles;
        let counts = &mut self.contact_count;
        for (sc, grains) in self.scratch.iter().zip(&self.plan.outliers) {
            for (k, &g) in grains.iter().enumerate() {
                let g = g as usize;
                p.fx[g] = sc.side.fx[k];
                p.fy[g] = sc.side.fy[k];
                p.torque[g] = sc.side.torque[k];
                counts[g] = sc.side.count[k];
            }
        }
        for sc in &self.scratch[1..] {
            for e in &sc.deferred {
                let g = e.grain as usize;
                if e.plus {
                    p.fx[g] += e.ax;
                    p.fy[g] += e.ay;
                } else {
                    p.fx[g] -= e.ax;
                    p.fy[g] -= e.ay;
                }
                p.torque[g] -= e.torque;
                if record {
                    counts[g] += 1;
                }
            }
        }
        if self.wall_pair.is_some() {
            for &g in &self.plan.late {
                let g = g as usize;
                if let Some(f) = self.walls.force.get(self.floor_slot[g] as usize) {
                    add_floor(
                        (&mut p.fx[g], &mut p.fy[g], &mut p.torque[g], &mut counts[g]),
                        p.radius[g],
                        f,
                        record,
                    );
                }
            }
        }
    }

    /// Contacts (grain–grain and floor) of each grain at the last evaluation.
    pub fn contact_counts(&self) -> &[u32] {
        &self.contact_count
    }

    /// Elastic energy stored in the normal contacts, Σ (2/5) K α^{5/2} with
    /// K = (4/3)E*√R* (J). Tangential springs are not included.
    pub fn normal_elastic_energy(&self) -> f64 {
        let p = &self.particles;
        let mut u = 0.0;
        for (&(i, j), f) in self.pairs.keys.iter().zip(&self.pairs.force) {
            if f.active() {
                let (ri, rj) = (p.radius[i as usize], p.radius[j as usize]);
                let k = 4.0 / 3.0 * self.grain_pair.e_star * (ri * rj / (ri + rj)).sqrt();
                u += 0.4 * k * f.overlap.powf(2.5);
            }
        }
        if let Some(wp) = self.wall_pair {
            for (&i, f) in self.walls.keys.iter().zip(&self.walls.force) {
                let i = i as usize;
                if f.active() {
                    u += 0.4 * 4.0 / 3.0 * wp.e_star * p.radius[i].sqrt() * f.overlap.powf(2.5);
                }
            }
        }
        u
    }

    /// Gravitational potential energy Σ m g y of the mobile grains (J).
    pub fn gravity_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter(|&i| p.is_mobile(i))
            .map(|i| p.mass[i] * self.domain.gravity * p.y[i])
            .sum()
    }

    /// The first sign of a numerical blow-up, if any: a non-finite grain state, or
    /// an overlap beyond `max_overlap` × the smaller radius (a sound Hertz contact
    /// stays below a few per cent).
    pub fn check_stability(&self, max_overlap: f64) -> Result<(), Instability> {
        let p = &self.particles;
        for i in 0..p.len() {
            for (quantity, v) in [
                ("x", p.x[i]),
                ("y", p.y[i]),
                ("vx", p.vx[i]),
                ("vy", p.vy[i]),
                ("omega", p.omega[i]),
            ] {
                if !v.is_finite() {
                    return Err(Instability::NonFinite { grain: i, quantity });
                }
            }
        }
        for (&(i, j), f) in self.pairs.keys.iter().zip(&self.pairs.force) {
            let r = p.radius[i as usize].min(p.radius[j as usize]);
            if f.overlap > max_overlap * r {
                return Err(Instability::Overlap {
                    grain: i as usize,
                    other: j as i64,
                    fraction: f.overlap / r,
                });
            }
        }
        for (&i, f) in self.walls.keys.iter().zip(&self.walls.force) {
            let i = i as usize;
            if f.overlap > max_overlap * p.radius[i] {
                return Err(Instability::Overlap {
                    grain: i,
                    other: -1,
                    fraction: f.overlap / p.radius[i],
                });
            }
        }
        Ok(())
    }

    /// Kinetic energy, unbalanced force ratio and contact count of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        let p = &self.particles;
        let g = self.domain.gravity;
        let mobile = p.mobile_count().max(1) as f64;
        let ke = p.kinetic_energy();
        let (mut m_sum, mut d_sum) = (0.0, 0.0);
        let (mut net_sum, mut worst) = (0.0_f64, 0.0_f64);
        for i in 0..p.len() {
            if !p.is_mobile(i) {
                continue;
            }
            m_sum += p.mass[i];
            d_sum += 2.0 * p.radius[i];
            let (fx, fy) = match &self.undamped {
                Some(u) => (u[0][i], u[1][i]),
                None => (p.fx[i], p.fy[i]),
            };
            let fy = fy - p.mass[i] * g;
            let net = (fx * fx + fy * fy).sqrt();
            net_sum += net;
            if self.contact_count.get(i).copied().unwrap_or(0) >= 2 && g > 0.0 {
                worst = worst.max(net / (p.mass[i] * g));
            }
        }
        let (mut fsum, mut nc) = (0.0, 0usize);
        for f in self.pairs.force.iter().chain(&self.walls.force) {
            if f.active() {
                fsum += (f.fn_ * f.fn_ + f.ft * f.ft).sqrt();
                nc += 1;
            }
        }
        let mgd = (m_sum / mobile) * g.max(f64::MIN_POSITIVE) * (d_sum / mobile);
        Diagnostics {
            kinetic_energy: ke,
            kinetic_per_grain_mgd: ke / mobile / mgd,
            unbalanced_force_ratio: if nc > 0 && fsum > 0.0 {
                (net_sum / mobile) / (fsum / nc as f64)
            } else {
                f64::INFINITY
            },
            max_imbalance_mg: worst,
            contacts: nc,
        }
    }
}

/// A grain's contribution from a pair, kept to be added after the forces of the
/// ranges before (the grain's block and any between).
#[derive(Clone, Copy, Debug)]
struct Deferred {
    grain: u32,
    /// `true` for j (F added), `false` for i (F subtracted).
    plus: bool,
    ax: f64,
    ay: f64,
    /// (R − α/2) F_t, subtracted from the torque.
    torque: f64,
}

/// How the parallel force loop cuts its work, fixed between neighbour rebuilds.
///
/// The pairs, sorted, are cut into `ranges` contiguous ranges of whole chunks of
/// equal length, and the grains into as many contiguous blocks, block t starting
/// at the first grain of range t's first pair. A grain is owned by the range of
/// its first pair: that range starts its sum from zero, in the force columns if
/// the grain is in its block, else in its side sums (the grain is then an
/// outlier: a periodic or tiled neighbour, or any grain of an unsorted pile).
/// Later ranges defer their contributions to it; they are added after the loop
/// in range order. Each grain's sum therefore adds its pairs in pair order, then
/// its floor contact, as the serial loop does. A grain is late when it is an
/// outlier or a range after its owner has one of its pairs: its floor contact
/// waits until its sum is complete.
#[derive(Clone, Debug, Default)]
struct BlockPlan {
    /// Ranges planned for; 0 when the plan must be made again.
    ranges: usize,
    /// Pairs, floor contacts and grains planned for.
    pairs: usize,
    walls: usize,
    grains: usize,
    /// Range t is the pairs pair_bounds[t]..pair_bounds[t + 1].
    pair_bounds: Vec<usize>,
    /// Block t is the grains grain_bounds[t]..grain_bounds[t + 1].
    grain_bounds: Vec<usize>,
    /// The floor contacts of block t are wall_bounds[t]..wall_bounds[t + 1].
    wall_bounds: Vec<usize>,
    /// Each grain's owning range (`u32::MAX` for a grain without pairs).
    owner: Vec<u32>,
    /// Per range, the outliers it owns; per grain, its index there (or `u32::MAX`).
    outliers: Vec<Vec<u32>>,
    slot: Vec<u32>,
    /// The late grains, in increasing order, and a flag per grain.
    late: Vec<u32>,
    is_late: Vec<bool>,
}

/// Force sums of some grains, one column per quantity.
#[derive(Clone, Debug, Default)]
struct SideSums {
    fx: Vec<f64>,
    fy: Vec<f64>,
    torque: Vec<f64>,
    count: Vec<u32>,
}

/// Working memory of one range of the force loop.
#[derive(Clone, Debug, Default)]
struct RangeScratch {
    /// The sums of the outliers the range owns.
    side: SideSums,
    /// Its contributions to grains owned by earlier ranges.
    deferred: Vec<Deferred>,
    /// The force records of the chunk in hand when they are not recorded.
    forces: Vec<PairForce>,
}

impl RangeScratch {
    fn reset(&mut self, outliers: usize) {
        for v in [&mut self.side.fx, &mut self.side.fy, &mut self.side.torque] {
            v.clear();
            v.resize(outliers, 0.0);
        }
        self.side.count.clear();
        self.side.count.resize(outliers, 0);
        self.deferred.clear();
        self.forces.resize(FORCE_CHUNK, PairForce::default());
    }
}

/// Where range `me` adds the forces of its pairs.
struct Sums<'a> {
    me: u32,
    /// First grain of the block.
    lo: usize,
    owner: &'a [u32],
    slot: &'a [u32],
    /// fx, fy, torque and contact count of the block's grains.
    block: (&'a mut [f64], &'a mut [f64], &'a mut [f64], &'a mut [u32]),
    side: &'a mut SideSums,
    deferred: &'a mut Vec<Deferred>,
}

impl Sums<'_> {
    /// Adds the forces of consecutive pairs to the grains the range owns (on j
    /// F_n n + F_t t with t = (−n_y, n_x), on i its opposite, torques
    /// −(R − α/2) F_t), in pair order; contributions to other grains are deferred.
    /// Contact counts are kept only with `COUNT` (they are observable only after
    /// the last step of an advance).
    fn scatter<const COUNT: bool>(
        &mut self,
        radius: &[f64],
        uniform_radius: Option<f64>,
        keys: &[(u32, u32)],
        force: &[PairForce],
    ) {
        let (fx, fy, torque, count) = &mut self.block;
        for (&(i, j), f) in keys.iter().zip(force) {
            if !f.active() {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let ax = f.fn_ * f.nx - f.ft * f.ny;
            let ay = f.fn_ * f.ny + f.ft * f.nx;
            let half = 0.5 * f.overlap;
            // equal grains: R without the two loads
            let (ri, rj) = match uniform_radius {
                Some(r) => (r, r),
                None => (radius[i], radius[j]),
            };
            let ti = (ri - half) * f.ft;
            let tj = (rj - half) * f.ft;
            for (g, plus, tq) in [(j, true, tj), (i, false, ti)] {
                if self.owner[g] != self.me {
                    self.deferred.push(Deferred {
                        grain: g as u32,
                        plus,
                        ax,
                        ay,
                        torque: tq,
                    });
                    continue;
                }
                let (sx, sy, st, sc) = match fx.get_mut(g.wrapping_sub(self.lo)) {
                    // in the block and owned here: not an outlier
                    Some(sx) => {
                        let k = g - self.lo;
                        (sx, &mut fy[k], &mut torque[k], &mut count[k])
                    }
                    _ => {
                        let k = self.slot[g] as usize;
                        let side = &mut *self.side;
                        (
                            &mut side.fx[k],
                            &mut side.fy[k],
                            &mut side.torque[k],
                            &mut side.count[k],
                        )
                    }
                };
                if plus {
                    *sx += ax;
                    *sy += ay;
                } else {
                    *sx -= ax;
                    *sy -= ay;
                }
                *st -= tq;
                if COUNT {
                    *sc += 1;
                }
            }
        }
    }
}

/// `v` cut at `bounds` (bounds[0] = 0, increasing, the last at most `v.len()`).
fn split_by<'a, T>(mut v: &'a mut [T], bounds: &[usize]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (a, b) = std::mem::take(&mut v).split_at_mut(w[1] - w[0]);
        out.push(a);
        v = b;
    }
    out
}

/// Adds a grain's floor contact to its sums: the floor is j with n = (0, −1), so
/// the force on the grain is −(F_n n + F_t t) and its torque −(R − α) F_t.
#[inline]
fn add_floor(
    (fx, fy, torque, count): (&mut f64, &mut f64, &mut f64, &mut u32),
    radius: f64,
    f: &PairForce,
    counting: bool,
) {
    if f.active() {
        *fx += f.ft * f.ny;
        *fy -= f.fn_ * f.ny;
        *torque -= (radius - f.overlap) * f.ft;
        if counting {
            *count += 1;
        }
    }
}

#[cfg(test)]
mod thread_tests;
