//! Straight walls beside the floor: side walls of a silo, a piston, a plate moved by a
//! prescribed motion. Each wall is a line through a point with a unit normal pointing
//! into the grains; a grain touches it when its centre is closer than its radius.
//!
//! Grain–wall contacts use the grain–grain laws with the wall as body j (R* = R_i, the
//! pair's E*, G* and μ from the two materials, m* = m_i), as the floor does
//! (docs/model.md §2): overlap α = R_i − (r_i − p(t))·n, contact normal from the grain
//! to the wall n_ij = −n, tangent t = (−n_ij,y, n_ij,x), lever arm R_i − α, and the
//! relative velocity (v_w − v_i)·n_ij normal and (v_w − v_i)·t − ω_i (R_i − α)
//! tangential, where v_w is the wall's velocity at the middle of the step (the
//! grains' velocities in the force pass are the half-step ones, so that the
//! tangential displacement (v_w − v_i)·t Δt is the step's relative motion).
//!
//! A wall's motion is prescribed (it has no mass and is not pushed back by the
//! grains); its displacement from `point` at time t is
//!
//! * `Fixed`: 0;
//! * `Velocity { v }`: v t;
//! * `Oscillate { amplitude A, frequency f, direction d }`: A sin(2π f t) d,
//!   velocity 2π f A cos(2π f t) d;
//! * `Servo { target, gain G, max_speed }`: driven by the force it feels, not by the
//!   time: after each evaluation it moves along n at v = clamp(G (F_target − P), ±v_max)
//!   for the next step, P the grains' push on it (its state is in [`Walls::servo`]).
//!
//! The contacts are found every step by a scan of the mobile grains (no skin and no
//! neighbour list: a wall may move any distance between rebuilds), and their forces
//! are added to the grains after the pairs and the floor, wall by wall and grain by
//! grain in increasing order: the same sums on any thread count. The force on each
//! wall is the sum of its contacts' forces on it, in the same order.

use crate::contact::table::{ContactTable, PairForce};
use crate::contact::tangential::TangentialLaw;
use crate::discs::{Disc, DiscState};
use crate::domain::Domain;
use crate::material::{Material, Mixed};
use crate::particles::Particles;
use crate::Settings;
use serde::{Deserialize, Serialize};

/// How a wall moves: its displacement from its `point` as a function of time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum WallMotion {
    /// At rest.
    Fixed,
    /// Constant velocity (m/s), from t = 0.
    Velocity {
        /// Velocity (v_x, v_y).
        v: [f64; 2],
    },
    /// Harmonic oscillation A sin(2π f t) d about `point`.
    Oscillate {
        /// Amplitude A (m).
        amplitude: f64,
        /// Frequency f (Hz).
        frequency: f64,
        /// Unit direction d.
        direction: [f64; 2],
    },
    /// Force-controlled along its normal (a servo, as PFC's): after each evaluation the
    /// wall takes the speed v = clamp(G (F_target − P), ±v_max) along n for the next
    /// step, P = −F·n the grains' push on it. Stable when G k Δt < 1 for the stiffness
    /// k of what it presses (PFC writes G = α/(k Δt), α ≈ 0.8) and G η < 1 for the
    /// viscous damping η of its contacts (P includes η times the wall's own speed);
    /// beyond either it bangs between ±v_max.
    Servo {
        /// F_target (N), the normal force the wall should feel.
        target: f64,
        /// G (m/(s·N)).
        gain: f64,
        /// v_max (m/s).
        max_speed: f64,
    },
    /// A disc only ([`crate::discs::Disc`]): moves under gravity and the grains'
    /// force as a body of mass m, without turning. A wall given it stays at rest.
    Free {
        /// m (kg).
        mass: f64,
    },
    /// Pulled through a spring (a compliant drive, as Albert et al.'s): an anchor starts
    /// at the driver's position and moves at `speed` v along the unit `direction` d; the
    /// driver, of `mass` m, moves along d only (held across it) under the spring, its
    /// dashpot, the grains' force F and gravity:
    ///
    /// m s̈ = k (v t − s) + c (v − ṡ) + F·d − m g d_y,
    ///
    /// s its displacement along d, leapfrog in step with the grains (after each
    /// evaluation at t, ṡ ← ṡ + s̈ Δt with the half-step ṡ in the dashpot, then
    /// s ← s + ṡ Δt). Touching nothing without gravity or dashpot it follows
    /// s = v t − (v/ω) sin ω t, ω = √(k/m). Its state (s, ṡ) is in [`Walls::servo`] for
    /// a wall and in the disc's state for a body.
    Spring {
        /// k (N/m).
        stiffness: f64,
        /// c (N s/m), of the spring's extension rate.
        damping: f64,
        /// m (kg).
        mass: f64,
        /// v (m/s), the anchor's speed.
        speed: f64,
        /// d, the unit direction of the drive.
        direction: [f64; 2],
    },
}

impl WallMotion {
    /// Displacement from the wall's point at time `t` (m).
    pub fn displacement(&self, t: f64) -> [f64; 2] {
        match *self {
            WallMotion::Fixed => [0.0, 0.0],
            WallMotion::Velocity { v } => [v[0] * t, v[1] * t],
            WallMotion::Oscillate {
                amplitude,
                frequency,
                direction,
            } => {
                let s = amplitude * (std::f64::consts::TAU * frequency * t).sin();
                [s * direction[0], s * direction[1]]
            }
            // its state, not the time, moves a servo, a spring or a free disc (see
            // `Walls::servo`)
            WallMotion::Servo { .. } | WallMotion::Free { .. } | WallMotion::Spring { .. } => {
                [0.0, 0.0]
            }
        }
    }

    /// Velocity at time `t` (m/s).
    pub fn velocity(&self, t: f64) -> [f64; 2] {
        match *self {
            WallMotion::Fixed => [0.0, 0.0],
            WallMotion::Velocity { v } => v,
            WallMotion::Oscillate {
                amplitude,
                frequency,
                direction,
            } => {
                let w = std::f64::consts::TAU * frequency;
                let c = amplitude * w * (w * t).cos();
                [c * direction[0], c * direction[1]]
            }
            WallMotion::Servo { .. } | WallMotion::Free { .. } | WallMotion::Spring { .. } => {
                [0.0, 0.0]
            }
        }
    }

    /// A spring drive's acceleration along its direction at time `t`, for the
    /// displacement `s` and speed `ds` along it and the grains' force `f` on the driver
    /// (`None` for the other motions).
    pub fn spring_acceleration(
        &self,
        t: f64,
        s: f64,
        ds: f64,
        f: [f64; 2],
        gravity: f64,
    ) -> Option<f64> {
        let WallMotion::Spring {
            mass, direction: d, ..
        } = *self
        else {
            return None;
        };
        let spring = self.spring_force(t, s, ds)?;
        Some((spring + f[0] * d[0] + f[1] * d[1]) / mass - gravity * d[1])
    }

    /// A spring drive's spring force along its direction, k (v t − s) + c (v − ṡ) (N;
    /// `None` for the other motions).
    pub fn spring_force(&self, t: f64, s: f64, ds: f64) -> Option<f64> {
        match *self {
            WallMotion::Spring {
                stiffness,
                damping,
                speed,
                ..
            } => Some(stiffness * (speed * t - s) + damping * (speed - ds)),
            _ => None,
        }
    }
}

/// A straight wall: the line through `point` (at t = 0) with unit normal `normal`
/// pointing into the grains, of its own material, moving by `motion`; or, with an
/// `end`, the segment from `point` to `end` with rounded ends (its contacts:
/// [`segment_contact`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// A point of the wall at t = 0 (m); a segment's first end.
    pub point: [f64; 2],
    /// Unit normal pointing into the grains; a segment's: (to − from) turned by +90°,
    /// normalised (a segment is touched from both sides).
    pub normal: [f64; 2],
    /// A segment's second end at t = 0 (m); `None` for an infinite line.
    pub end: Option<[f64; 2]>,
    /// The wall's material (E = ∞ for a rigid wall); its friction is the contact's μ.
    pub material: Material,
    /// Its prescribed motion.
    pub motion: WallMotion,
}

impl Wall {
    /// The segment from `from` to `to` (fixed, of `material`): its normal is
    /// (to − from) turned by +90°, normalised. `None` when the two ends coincide.
    pub fn segment(
        from: [f64; 2],
        to: [f64; 2],
        material: Material,
        motion: WallMotion,
    ) -> Option<Wall> {
        let (sx, sy) = (to[0] - from[0], to[1] - from[1]);
        let l = (sx * sx + sy * sy).sqrt();
        (l > 0.0 && l.is_finite()).then_some(Wall {
            point: from,
            normal: [-sy / l, sx / l],
            end: Some(to),
            material,
            motion,
        })
    }

    /// The wall's point at time `t`: `point` + the motion's displacement.
    pub fn position(&self, t: f64) -> [f64; 2] {
        let d = self.motion.displacement(t);
        [self.point[0] + d[0], self.point[1] + d[1]]
    }

    /// Signed distance of (x, y) from the wall at time `t` (positive on the grains' side).
    #[inline]
    pub fn distance(&self, x: f64, y: f64, t: f64) -> f64 {
        let p = self.position(t);
        (x - p[0]) * self.normal[0] + (y - p[1]) * self.normal[1]
    }

    /// A segment's vector end − point (m), `None` for a line.
    #[inline]
    pub fn segment_vector(&self) -> Option<[f64; 2]> {
        self.end
            .map(|e| [e[0] - self.point[0], e[1] - self.point[1]])
    }
}

/// The contact geometry of a grain centred at (x, y) with the segment from `a` along `s`
/// (unit normal `normal`): (n_x, n_y, |d|), where d = c − u s is the centre's offset from
/// the segment's nearest point, c = (x, y) − a, u = clamp(c·s / s·s, 0, 1), and n = d/|d|
/// points from the segment to the grain. On the straight part (0 < u < 1) n is ±`normal`
/// and |d| = |c·normal|, the line's own arithmetic (so a grain there has a line wall's
/// bits); at u = 0 or 1 it is the rounded end, a point contact. In a periodic box c_x is
/// the minimum image about the segment's midpoint (exact while the segment's x extent
/// is below W − 2R, which the configuration checks).
#[inline]
pub fn segment_contact(
    domain: &Domain,
    a: [f64; 2],
    s: [f64; 2],
    normal: [f64; 2],
    x: f64,
    y: f64,
) -> (f64, f64, f64) {
    let mut cx = x - a[0];
    if let Some(w) = domain.width {
        let raw = cx - 0.5 * s[0];
        if raw.abs() > 0.5 * w {
            cx = raw - w * (raw / w).round() + 0.5 * s[0];
        }
    }
    let cy = y - a[1];
    let u = (cx * s[0] + cy * s[1]) / (s[0] * s[0] + s[1] * s[1]);
    if u > 0.0 && u < 1.0 {
        let signed = cx * normal[0] + cy * normal[1];
        return if signed >= 0.0 {
            (normal[0], normal[1], signed)
        } else {
            (-normal[0], -normal[1], -signed)
        };
    }
    let u = u.clamp(0.0, 1.0);
    let (dx, dy) = (cx - u * s[0], cy - u * s[1]);
    let dist = (dx * dx + dy * dy).sqrt();
    if dist > 0.0 {
        (dx / dist, dy / dist, dist)
    } else {
        (normal[0], normal[1], 0.0)
    }
}

/// Contact key of grain `grain` with wall `wall`: wall-major, so that a table sorted by
/// key lists the contacts wall by wall, each in increasing grain order.
#[inline]
pub fn wall_key(wall: usize, grain: usize) -> u64 {
    ((wall as u64) << 32) | grain as u64
}

/// The wall and the grain of a contact key.
#[inline]
pub fn split_key(key: u64) -> (usize, usize) {
    ((key >> 32) as usize, (key & 0xFFFF_FFFF) as usize)
}

/// The `j` of driver `k` (wall k, or disc k − n_walls after the walls) in contact
/// lists (contacts.csv, instabilities): −2 − k, beside the grains' j ≥ 0 and the
/// floor's −1.
#[inline]
pub fn wall_j(k: usize) -> i64 {
    -2 - k as i64
}

/// The drivers of a world — the walls beside the floor, then the discs — their
/// contacts with the grains and the force on each. Driver k is wall k for
/// k < `walls.len()` and disc k − `walls.len()` after them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Walls<H> {
    /// The walls, in the order of their contact keys.
    pub walls: Vec<Wall>,
    /// The touching contacts at the last evaluation, keyed by [`wall_key`].
    pub contacts: ContactTable<H, u64>,
    /// Force on each driver from the grains at the last evaluation (N), (F_x, F_y).
    pub force: Vec<[f64; 2]>,
    /// Per wall, a servo's displacement along its normal (m) and its speed for the
    /// current step (m/s); (0, 0) for the other motions.
    pub servo: Vec<[f64; 2]>,
    /// The discs, after the walls in the order of the contact keys.
    pub discs: Vec<Disc>,
    /// Per disc, its moving state ([`DiscState`]).
    pub disc_state: Vec<DiscState>,
    /// Torque on each driver about its point (a disc: its centre) from the grains at
    /// the last evaluation (N m, counter-clockwise positive); 0 for the walls.
    pub torque: Vec<f64>,
}

impl<H> Default for Walls<H> {
    fn default() -> Self {
        Walls {
            walls: Vec::new(),
            contacts: ContactTable::default(),
            force: Vec::new(),
            servo: Vec::new(),
            discs: Vec::new(),
            disc_state: Vec::new(),
            torque: Vec::new(),
        }
    }
}

impl<H: Copy + Default + PartialEq> Walls<H> {
    /// Walls without contacts yet.
    pub fn new(walls: Vec<Wall>) -> Self {
        Self::with_discs(walls, Vec::new())
    }

    /// Walls and discs without contacts yet.
    pub fn with_discs(walls: Vec<Wall>, discs: Vec<Disc>) -> Self {
        let n = walls.len() + discs.len();
        Walls {
            servo: vec![[0.0, 0.0]; walls.len()],
            disc_state: vec![[0.0; 4]; discs.len()],
            walls,
            discs,
            contacts: ContactTable::default(),
            force: vec![[0.0, 0.0]; n],
            torque: vec![0.0; n],
        }
    }

    /// `true` when there is no wall and no disc.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty() && self.discs.is_empty()
    }

    /// The number of drivers: walls, then discs.
    pub fn len(&self) -> usize {
        self.walls.len() + self.discs.len()
    }

    /// Driver k's disc, if it is one.
    pub fn disc(&self, k: usize) -> Option<&Disc> {
        k.checked_sub(self.walls.len())
            .and_then(|b| self.discs.get(b))
    }

    /// The lever arm of grain `i`'s contact with driver `k`, from the grain's centre
    /// to the contact point: R_i − α on a wall, R_i − α/2 on a disc.
    pub fn lever(&self, k: usize, radius: f64, overlap: f64) -> f64 {
        if k < self.walls.len() {
            radius - overlap
        } else {
            radius - 0.5 * overlap
        }
    }

    /// Driver k's point at time `t` (a disc: its centre): its motion's, or a servo's
    /// or a free disc's by its state.
    pub fn position(&self, k: usize, t: f64) -> [f64; 2] {
        if let Some(b) = k.checked_sub(self.walls.len()) {
            return self.discs[b].position(&self.disc_state[b], t);
        }
        let w = &self.walls[k];
        match (w.motion, self.servo.get(k)) {
            (WallMotion::Servo { .. }, Some(&[s, _])) => {
                [w.point[0] + s * w.normal[0], w.point[1] + s * w.normal[1]]
            }
            (WallMotion::Spring { direction: d, .. }, Some(&[s, _])) => {
                [w.point[0] + s * d[0], w.point[1] + s * d[1]]
            }
            _ => w.position(t),
        }
    }

    /// Driver k's velocity at time `t`: its motion's, or a servo's (or a free disc's)
    /// of this step.
    pub fn velocity(&self, k: usize, t: f64) -> [f64; 2] {
        if let Some(b) = k.checked_sub(self.walls.len()) {
            return self.discs[b].velocity(&self.disc_state[b], t);
        }
        let w = &self.walls[k];
        match (w.motion, self.servo.get(k)) {
            (WallMotion::Servo { .. }, Some(&[_, v])) => [v * w.normal[0], v * w.normal[1]],
            (WallMotion::Spring { direction: d, .. }, Some(&[_, v])) => [v * d[0], v * d[1]],
            _ => w.motion.velocity(t),
        }
    }

    /// A servo's target force (N), if driver k is one.
    pub fn target(&self, k: usize) -> Option<f64> {
        match (self.disc(k), self.walls.get(k)) {
            (Some(d), _) => d.target(),
            (None, Some(w)) => match w.motion {
                WallMotion::Servo { target, .. } => Some(target),
                _ => None,
            },
            _ => None,
        }
    }

    /// A spring drive's anchor at time `t`, its start plus v t d (m), if driver k is one.
    pub fn anchor(&self, k: usize, t: f64) -> Option<[f64; 2]> {
        let (start, motion) = match self.disc(k) {
            Some(d) => (d.centre, d.motion),
            None => (self.walls.get(k)?.point, self.walls[k].motion),
        };
        match motion {
            WallMotion::Spring {
                speed, direction, ..
            } => Some([
                start[0] + speed * t * direction[0],
                start[1] + speed * t * direction[1],
            ]),
            _ => None,
        }
    }

    /// Whether any driver is a spring drive.
    pub fn has_spring(&self) -> bool {
        self.walls
            .iter()
            .map(|w| w.motion)
            .chain(self.discs.iter().map(|d| d.motion))
            .any(|m| matches!(m, WallMotion::Spring { .. }))
    }

    /// A spring drive's spring force along its direction at time `t` (N), if driver k is
    /// one (from its state after the last evaluation).
    pub fn spring_force(&self, k: usize, t: f64) -> Option<f64> {
        if let Some(b) = k.checked_sub(self.walls.len()) {
            let d = self.discs.get(b)?;
            let s = self.disc_state.get(b)?;
            let WallMotion::Spring { direction: u, .. } = d.motion else {
                return None;
            };
            return d
                .motion
                .spring_force(t, s[0] * u[0] + s[1] * u[1], s[2] * u[0] + s[3] * u[1]);
        }
        let s = self.servo.get(k)?;
        self.walls.get(k)?.motion.spring_force(t, s[0], s[1])
    }

    /// After an evaluation at time `t`, each servo takes its speed for the next step from
    /// the force it felt, and moves by it over Δt = `dt` (nothing when `dt` = 0); so do a
    /// free disc and a spring drive.
    fn drive_servos(&mut self, t: f64, dt: f64, gravity: f64) {
        if dt == 0.0 {
            return;
        }
        let nw = self.walls.len();
        for (b, d) in self.discs.iter().enumerate() {
            d.drive(&mut self.disc_state[b], self.force[nw + b], gravity, t, dt);
        }
        self.servo.resize(self.walls.len(), [0.0, 0.0]);
        for (k, w) in self.walls.iter().enumerate() {
            let s = &mut self.servo[k];
            if let Some(a) = w
                .motion
                .spring_acceleration(t, s[0], s[1], self.force[k], gravity)
            {
                s[1] += a * dt;
                s[0] += s[1] * dt;
                continue;
            }
            if let WallMotion::Servo {
                target,
                gain,
                max_speed,
            } = w.motion
            {
                let f = self.force[k];
                let push = -(f[0] * w.normal[0] + f[1] * w.normal[1]);
                let v = (gain * (target - push)).clamp(-max_speed, max_speed);
                let s = &mut self.servo[k];
                s[1] = v;
                s[0] += v * dt;
            }
        }
    }

    /// Evaluates every grain–wall contact at time `t` (positions at t, velocities at
    /// t − Δt/2 with Δt = `dt`; `dt` = 0 for an evaluation without tangential
    /// displacement) and adds the forces and torques to the grains' sums (and, with
    /// `counting`, 1 to the contact count of each touching grain). Contacts that open
    /// lose their history; new ones start fresh.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn add_forces<L: TangentialLaw<History = H>>(
        &mut self,
        law: &L,
        settings: &Settings,
        grain: &Material,
        domain: &Domain,
        p: &mut Particles,
        counts: &mut [u32],
        t: f64,
        dt: f64,
        counting: bool,
    ) {
        // the touching set, wall by wall, disc by disc, grain by grain
        let mut keys = Vec::new();
        let nw = self.walls.len();
        for (k, w) in self.walls.iter().enumerate() {
            let pos = self.position(k, t);
            if let Some(seg) = w.segment_vector() {
                for i in 0..p.len() {
                    if !p.is_mobile(i) {
                        continue;
                    }
                    let (_, _, dist) = segment_contact(domain, pos, seg, w.normal, p.x[i], p.y[i]);
                    if dist < p.radius[i] {
                        keys.push(wall_key(k, i));
                    }
                }
                continue;
            }
            for i in 0..p.len() {
                if !p.is_mobile(i) {
                    continue;
                }
                let d = (p.x[i] - pos[0]) * w.normal[0] + (p.y[i] - pos[1]) * w.normal[1];
                if d < p.radius[i] {
                    keys.push(wall_key(k, i));
                }
            }
        }
        for (b, d) in self.discs.iter().enumerate() {
            let c = d.position(&self.disc_state[b], t);
            let cx = domain.wrap_x(c[0]);
            for i in 0..p.len() {
                if !p.is_mobile(i) {
                    continue;
                }
                let (dx, dy) = (domain.min_image_dx(cx - p.x[i]), c[1] - p.y[i]);
                let sum = p.radius[i] + d.radius;
                if dx * dx + dy * dy < sum * sum {
                    keys.push(wall_key(nw + b, i));
                }
            }
        }
        self.contacts.merge(&keys);
        let n = self.len();
        self.force.clear();
        self.force.resize(n, [0.0, 0.0]);
        self.torque.clear();
        self.torque.resize(n, 0.0);
        let mixed: Vec<Mixed> = (self.walls.iter().map(|w| w.material))
            .chain(self.discs.iter().map(|d| d.material))
            .map(|m| Mixed::of(grain, &m, m.friction))
            .collect();
        let th = t - 0.5 * dt;
        let positions: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let c = self.position(k, t);
                if k < nw {
                    c
                } else {
                    [domain.wrap_x(c[0]), c[1]]
                }
            })
            .collect();
        let velocities: Vec<[f64; 2]> = (0..n).map(|k| self.velocity(k, th)).collect();
        let (walls, discs) = (&self.walls, &self.discs);
        let table = &mut self.contacts;
        for ((&key, h), f) in table
            .keys
            .iter()
            .zip(table.history.iter_mut())
            .zip(table.force.iter_mut())
        {
            let (k, i) = split_key(key);
            let (pos, vw) = (positions[k], velocities[k]);
            let r = p.radius[i];
            // the normal n_ij from the grain to the driver, the overlap, the grain's
            // lever arm, R* and m*, and the driver's (a disc's radius; 0 for a wall)
            let (nx, ny, overlap, lever, r_star, m_star, r_b) = match k.checked_sub(nw) {
                None if walls[k].end.is_some() => {
                    let w = &walls[k];
                    let seg = w.segment_vector().unwrap_or([0.0, 0.0]);
                    let (ox, oy, dist) =
                        segment_contact(domain, pos, seg, w.normal, p.x[i], p.y[i]);
                    // n_ij from the grain to the segment; the lever arm R − α = |d|
                    let overlap = r - dist;
                    (-ox, -oy, overlap, r - overlap, r, p.mass[i], 0.0)
                }
                None => {
                    let n = walls[k].normal;
                    let overlap = r - ((p.x[i] - pos[0]) * n[0] + (p.y[i] - pos[1]) * n[1]);
                    (-n[0], -n[1], overlap, r - overlap, r, p.mass[i], 0.0)
                }
                Some(b) => {
                    let d = &discs[b];
                    let (dx, dy) = (domain.min_image_dx(pos[0] - p.x[i]), pos[1] - p.y[i]);
                    let dist = (dx * dx + dy * dy).sqrt();
                    let overlap = r + d.radius - dist;
                    let (r_star, m_star) = crate::discs::reduced(d, r, p.mass[i]);
                    let lever = r - 0.5 * overlap;
                    (
                        dx / dist,
                        dy / dist,
                        overlap,
                        lever,
                        r_star,
                        m_star,
                        d.radius,
                    )
                }
            };
            // t = (−n_ij,y, n_ij,x)
            let (tx, ty) = (-ny, nx);
            let (dvx, dvy) = (vw[0] - p.vx[i], vw[1] - p.vy[i]);
            let v_n = dvx * nx + dvy * ny;
            let v_t = dvx * tx + dvy * ty - p.omega[i] * lever;
            let pp = mixed[k].pair(r_star, m_star);
            let nf = crate::contact::normal::hertz(&pp, overlap);
            *f = crate::pair_kernel::contact_force(
                law, settings, &pp, &nf, v_n, v_t, h, dt, nx, ny, overlap,
            );
            // force on the driver fn n_ij + ft t; on the grain its opposite
            let (fx, fy) = (f.fn_ * nx + f.ft * tx, f.fn_ * ny + f.ft * ty);
            p.fx[i] -= fx;
            p.fy[i] -= fy;
            p.torque[i] -= lever * f.ft;
            if counting && f.active() {
                counts[i] += 1;
            }
            self.force[k][0] += fx;
            self.force[k][1] += fy;
            if k >= nw {
                self.torque[k] -= (r_b - 0.5 * overlap) * f.ft;
            }
        }
        self.drive_servos(t, dt, domain.gravity);
    }

    /// The contacts of `from` (the drivers of a finished pile) that these drivers take
    /// over with their histories: those of each wall k of `from` whose normal and
    /// material are this wall k's and whose line at time `t` passes through this wall
    /// k's point (within `tol` m), with the grains renumbered by `new_id` (a removed
    /// grain, `u32::MAX`, loses its contacts). Returns the walls taken over.
    pub fn take_over(&mut self, from: &Walls<H>, t: f64, new_id: &[u32], tol: f64) -> Vec<usize> {
        let same = Self::matching(&self.walls, from, t, tol);
        let mut kept = ContactTable::default();
        for (c, ((&key, h), f)) in from
            .contacts
            .keys
            .iter()
            .zip(&from.contacts.history)
            .zip(&from.contacts.force)
            .enumerate()
        {
            let (k, i) = split_key(key);
            let id = new_id.get(i).copied().unwrap_or(u32::MAX);
            if same.contains(&k) && id != u32::MAX {
                kept.keys.push(wall_key(k, id as usize));
                kept.history.push(*h);
                kept.force.push(*f);
                if let Some(r) = from.contacts.rolling.get(c) {
                    kept.rolling.push(*r);
                }
            }
        }
        self.contacts = kept;
        same
    }

    /// The walls k of `walls` that continue wall k of `from` at time `t`: the same normal
    /// and material, and `walls[k]`'s point on `from`'s wall k's line (within `tol` m).
    pub fn matching(walls: &[Wall], from: &Walls<H>, t: f64, tol: f64) -> Vec<usize> {
        (0..walls.len().min(from.walls.len()))
            .filter(|&k| {
                let (a, b) = (&walls[k], &from.walls[k]);
                let p = from.position(k, t);
                let off = (a.point[0] - p[0]) * b.normal[0] + (a.point[1] - p[1]) * b.normal[1];
                a.normal == b.normal
                    && a.material == b.material
                    && a.segment_vector() == b.segment_vector()
                    && off.abs() <= tol
                    // a segment also where it ends, not only on its line
                    && (b.end.is_none()
                        || ((a.point[0] - p[0]).abs() <= tol && (a.point[1] - p[1]).abs() <= tol))
            })
            .collect()
    }

    /// The segments k of `walls` that lie on a wall of `from` at time `t` (both ends on
    /// its line, or on its segment, within `tol` m) of the same material: the pieces of a
    /// pile's floor that stay when an outlet is cut into it. Grains resting on them at the
    /// start of a loading run are in contact, not overlapping.
    pub fn lying_on(walls: &[Wall], from: &Walls<H>, t: f64, tol: f64) -> Vec<usize> {
        let on = |b: &Wall, at: [f64; 2], q: [f64; 2]| {
            let (cx, cy) = (q[0] - at[0], q[1] - at[1]);
            let across = (cx * b.normal[0] + cy * b.normal[1]).abs() <= tol;
            across
                && match b.segment_vector() {
                    None => true,
                    Some(s) => {
                        let l2 = s[0] * s[0] + s[1] * s[1];
                        let u = (cx * s[0] + cy * s[1]) / l2;
                        let slack = tol / l2.sqrt();
                        (-slack..=1.0 + slack).contains(&u)
                    }
                }
        };
        (0..walls.len())
            .filter(|&k| {
                let a = &walls[k];
                let Some(end) = a.end else { return false };
                (0..from.walls.len()).any(|j| {
                    let b = &from.walls[j];
                    let at = from.position(j, t);
                    a.material == b.material && on(b, at, a.point) && on(b, at, end)
                })
            })
            .collect()
    }

    /// [`touching`](Self::touching) with each contact's index in the table.
    pub fn touching_indexed(&self) -> impl Iterator<Item = (usize, (usize, usize, &PairForce))> {
        (self.contacts.keys.iter().zip(&self.contacts.force))
            .enumerate()
            .filter(|(_, (_, f))| f.active())
            .map(|(c, (&k, f))| {
                let (w, i) = split_key(k);
                (c, (w, i, f))
            })
    }

    /// The wall contacts' forces as `PairForce`s with their wall and grain.
    pub fn touching(&self) -> impl Iterator<Item = (usize, usize, &PairForce)> {
        self.contacts
            .keys
            .iter()
            .zip(&self.contacts.force)
            .filter(|(_, f)| f.active())
            .map(|(&k, f)| {
                let (w, i) = split_key(k);
                (w, i, f)
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motions_give_their_displacement_and_velocity() {
        let v = WallMotion::Velocity { v: [0.0, -2e-3] };
        assert_eq!(v.displacement(0.5), [0.0, -1e-3]);
        assert_eq!(v.velocity(7.0), [0.0, -2e-3]);
        let o = WallMotion::Oscillate {
            amplitude: 1e-3,
            frequency: 10.0,
            direction: [1.0, 0.0],
        };
        // a quarter period: at the amplitude, at rest
        let d = o.displacement(0.025);
        assert!((d[0] - 1e-3).abs() < 1e-15 && d[1] == 0.0, "{d:?}");
        assert!(o.velocity(0.025)[0].abs() < 1e-15);
        // the velocity is the derivative of the displacement (central difference)
        let (t, h) = (0.013, 1e-7);
        let fd = (o.displacement(t + h)[0] - o.displacement(t - h)[0]) / (2.0 * h);
        assert!((fd - o.velocity(t)[0]).abs() < 1e-9 * o.velocity(t)[0].abs().max(1e-3));
        assert_eq!(WallMotion::Fixed.displacement(3.0), [0.0, 0.0]);
    }

    /// A spring-driven wall touching nothing follows s = v t − (v/ω) sin ω t along its
    /// direction within 1e-3 of its travel, and its spring force is k (v t − s).
    #[test]
    fn a_spring_driven_wall_follows_the_closed_form() {
        let (k, m, v) = (200.0, 0.05, 0.02);
        let motion = WallMotion::Spring {
            stiffness: k,
            damping: 0.0,
            mass: m,
            speed: v,
            direction: [0.0, -1.0],
        };
        let wall = Wall {
            point: [0.0, 0.1],
            normal: [0.0, -1.0],
            end: None,
            material: Material::PAPER_SAND,
            motion,
        };
        let mut w: Walls<()> = Walls::new(vec![wall]);
        let om = (k / m).sqrt();
        let dt = 1e-3 / om;
        let steps = (3.0 * std::f64::consts::TAU / om / dt) as usize;
        let mut worst = 0.0_f64;
        for n in 0..steps {
            // no gravity along a vertical drive here: the closed form has none
            w.drive_servos(n as f64 * dt, dt, 0.0);
            let t = (n + 1) as f64 * dt;
            let exact = v * t - v / om * (om * t).sin();
            let p = w.position(0, t);
            worst = worst.max((0.1 - p[1] - exact).abs());
            assert_eq!(p[0], 0.0);
        }
        let t = steps as f64 * dt;
        assert!(worst < 1e-3 * v * t, "{worst} m off");
        let s = w.servo[0];
        assert_eq!(w.spring_force(0, t), Some(k * (v * t - s[0])));
        assert_eq!(w.velocity(0, t), [0.0, -s[1]]);
    }

    #[test]
    fn keys_sort_wall_major() {
        let mut k = [
            wall_key(1, 0),
            wall_key(0, 5),
            wall_key(0, 2),
            wall_key(1, 3),
        ];
        k.sort();
        let split: Vec<_> = k.iter().map(|&k| split_key(k)).collect();
        assert_eq!(split, [(0, 2), (0, 5), (1, 0), (1, 3)]);
    }
}
