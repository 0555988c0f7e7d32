//! The world: grain state, domain, contact table, and one velocity-Verlet step.
//!
//! One step of length Δt (mobile grains only):
//!
//! 1. v ← v + ½Δt (F/m − g ŷ), ω ← ω + ½Δt τ/I;  x ← x + Δt v (x wrapped into [0, W))
//! 2. if some grain moved more than skin/2 since the last rebuild: new neighbour
//!    list, histories merged;
//! 3. forces: each pair and each floor contact, Δδ = v_t Δt with the half-step
//!    velocities, summed per grain in the fixed order of the sorted pair list,
//!    the floor last (same bits on any thread count; see `BlockPlan`); then the
//!    walls' and the discs', and with a rolling law each contact's rolling moment
//!    (`rolling`);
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
//! instead, the oblique-impact spin of docs/model.md §7 came out 6 % low.
//!
//! `World` owns the state and the order of the stages (this file: construction,
//! the kick–drift pass, `advance`, local damping, insertion); each stage lives in
//! its own module: `rebuild` (neighbour lists, incidence), `block_plan` (how the
//! force pass is cut into ranges), `forces` (the force pass and its reduction),
//! `diagnostics` (energies, stop-rule quantities, stability), `state` (what a
//! checkpoint saves).

mod block_plan;
mod cell;
mod diagnostics;
mod exits;
mod forces;
mod rebuild;
mod rendezvous;
mod rolling;
mod state;

pub use crate::settings::Settings;
pub use diagnostics::{Diagnostics, Instability};
pub use rolling::RollingColumns;
pub use state::WorldState;

use crate::contact::table::ContactTable;
use crate::contact::tangential::TangentialLaw;
use crate::discs::Disc;
use crate::domain::{Domain, Floor};
use crate::integrate::{kick_drift, GrainRun, KickDrift, LocalDamping};
use crate::material::Mixed;
use crate::neighbor::CellGrid;
use crate::pair_kernel::Uniform;
use crate::particles::Particles;
use crate::walls::{Wall, Walls};
use block_plan::BlockPlan;
use forces::RangeScratch;
use rayon::prelude::*;

/// Smallest number of items a parallel task gets (below it the work stays on one thread).
const MIN_CHUNK: usize = 512;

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
    /// Walls beside the floor, with their contacts and the force on each
    /// ([`Walls`]; none by default).
    pub boundaries: Walls<L::History>,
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
    /// Per grain (x, y, v_x, v_y), for the AVX-512 pair kernel, which loads a
    /// grain's four with one access: written by the kick–drift pass of a step,
    /// else copied from the columns by the force pass that needs it.
    packed: Vec<[f64; 4]>,
    /// Whether `packed` holds the columns' values (set by the kick–drift pass,
    /// cleared by each force pass: `particles` is public and may change between
    /// advances).
    /// A shear rate ramped up from rest ([`set_shear_ramp`](Self::set_shear_ramp)).
    shear_ramp: Option<crate::cell::ShearRamp>,
    packed_fresh: bool,
    /// The deformation of a bi-periodic cell, if it is driven.
    cell: Option<crate::cell::Cell>,
    /// The largest grain radius at the last rebuild (the cell's skin limit).
    r_max: f64,
}

impl<L: TangentialLaw> World<L> {
    /// Builds a world and evaluates the initial forces (no tangential displacement).
    pub fn new(law: L, domain: Domain, settings: Settings, particles: Particles) -> Self {
        Self::with_walls(law, domain, settings, particles, Vec::new())
    }

    /// [`World::new`] with `walls` beside the floor (their contacts are evaluated
    /// after the pairs' and the floor's, in wall order).
    pub fn with_walls(
        law: L,
        domain: Domain,
        settings: Settings,
        particles: Particles,
        walls: Vec<Wall>,
    ) -> Self {
        Self::with_drivers(law, domain, settings, particles, walls, Vec::new())
    }

    /// [`World::with_walls`] with driven `discs` after the walls.
    pub fn with_drivers(
        law: L,
        domain: Domain,
        settings: Settings,
        particles: Particles,
        walls: Vec<Wall>,
        discs: Vec<Disc>,
    ) -> Self {
        let mut w = Self::empty(law, domain, settings, particles);
        w.boundaries = Walls::with_discs(walls, discs);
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
            w.r_max = w.particles.max_radius();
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
            boundaries: Walls::default(),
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
            packed: Vec::new(),
            packed_fresh: false,
            shear_ramp: None,
            cell: None,
            r_max: 0.0,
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
        // a deforming or sheared cell: the affine compression and the shear profile
        // since the rebuild take their shares of the skin (a limit below zero rebuilds
        // at once)
        let lim = match self.cell {
            None => half * half,
            Some(c) => crate::cell::skin_limit(self.settings.skin, c.scale, self.r_max, c.sheared)
                .unwrap_or(-1.0),
        };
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
        // one run of grains per thread (one run on one thread), each at least
        // MIN_CHUNK long; runs that end early wait for the others (see
        // `rendezvous`) so that no thread sleeps between the two regions of a step
        let c = n
            .div_ceil(rayon::current_num_threads())
            .max(MIN_CHUNK)
            .max(1);
        let meet = rendezvous::Rendezvous::new(n.div_ceil(c));
        // the packed copy only where the pair kernel reads it
        let packs = crate::pair_kernel::reads_packed();
        self.packed.resize(if packs { n } else { 0 }, [0.0; 4]);
        self.packed_fresh = packs;
        let mut packed: Vec<Option<&mut [[f64; 4]]>> = if packs {
            self.packed.chunks_mut(c).map(Some).collect()
        } else {
            (0..n.div_ceil(c)).map(|_| None).collect()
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
            self.ref_y.par_chunks(c).zip(packed.par_iter_mut()),
        )
            .into_par_iter()
            .map(
                |(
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
                    (ref_y, packed),
                )| {
                    meet.start();
                    let moved = kick_drift(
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
                            packed: packed.take(),
                        },
                        &k,
                        &d,
                    );
                    meet.end();
                    moved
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
            let servo = self.cell_reads_forces();
            for s in 0..steps {
                // the previous step's second half kick, still pending; a cell whose
                // remap changes velocities takes it before the remap, as at the end of
                // an advance, so that where the advances split the run changes no bit
                let mut pending = s > 0;
                if pending && self.cell_remaps_velocities() {
                    self.kick(0.5 * dt);
                    pending = false;
                }
                // a deforming cell's affine remap opens the step
                self.deform_cell(dt);
                if self.kick_drift(0.5 * dt, dt, pending) {
                    self.rebuild();
                }
                // only the last step's pair forces can be observed (a cell's servo
                // reads them every step)
                let record = s + 1 == steps;
                self.forces(dt, record || servo, uniform);
                self.wall_forces((self.step + 1) as f64 * dt, dt, record);
                self.rolling_moments(dt);
                self.damp(record);
                self.drive_cell();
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
        self.wall_forces(self.step as f64 * self.settings.dt, dt, true);
        self.rolling_moments(dt);
    }

    /// Replaces the walls beside the floor by `walls` (no contact history) and adds their
    /// forces at the current time to the grains' (no tangential displacement), as a
    /// world built with them would have: for a loading run started from a settled pile.
    pub fn add_walls(&mut self, walls: Vec<Wall>) {
        self.add_drivers(walls, Vec::new());
    }

    /// [`World::add_walls`] with driven `discs` after the walls.
    pub fn add_drivers(&mut self, walls: Vec<Wall>, discs: Vec<Disc>) {
        self.boundaries = Walls::with_discs(walls, discs);
        self.wall_forces(self.time(), 0.0, true);
        self.driver_rolling_moments(0.0);
    }

    /// [`World::add_drivers`], the new walls taking over the contacts and histories of
    /// the same walls of `from` (see [`Walls::take_over`]; `from` at time `t_from`, its
    /// grains renumbered by `new_id`). Returns the walls taken over.
    pub fn add_drivers_from(
        &mut self,
        walls: Vec<Wall>,
        discs: Vec<Disc>,
        from: &Walls<L::History>,
        t_from: f64,
        new_id: &[u32],
    ) -> Vec<usize> {
        self.boundaries = Walls::with_discs(walls, discs);
        let same = self.boundaries.take_over(from, t_from, new_id, 1e-9);
        self.wall_forces(self.time(), 0.0, true);
        self.driver_rolling_moments(0.0);
        same
    }

    /// Adds the forces of the walls beside the floor at time `t` (a no-op without
    /// walls); see [`Walls`].
    fn wall_forces(&mut self, t: f64, dt: f64, record: bool) {
        if self.boundaries.is_empty() {
            return;
        }
        let m = self.settings.material;
        // a world just restored from a state has no counts yet (the next pair pass sets them)
        self.contact_count.resize(self.particles.len(), 0);
        self.boundaries.add_forces(
            &self.law,
            &self.settings,
            &m,
            &self.domain,
            &mut self.particles,
            &mut self.contact_count,
            t,
            dt,
            record,
        );
    }
}

#[cfg(test)]
mod thread_tests;
