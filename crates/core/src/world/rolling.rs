//! The rolling moments ([`crate::contact::rolling`]). The grain pairs' laws are advanced
//! inside the parallel force pass, chunk by chunk, from the pair kernel's touching pairs
//! (their F_n and overlap still in cache); after the contact forces and the drivers'
//! forces of a step, the floor's contacts are advanced and each grain's torque takes its
//! pairs' moments in pair order, then its floor contact's (parallel over grains, each
//! grain's sum in a fixed order: the same bits on any thread count); then the drivers'
//! contacts (walls, then discs) are advanced and added in key order. Without a rolling
//! law nothing here runs and no column exists.

use super::World;
use crate::contact::rolling::{inverse_rolling_inertia, Rolling, RollingHistory, RollingInput};
use crate::contact::table::ContactTable;
use crate::contact::tangential::TangentialLaw;
use crate::material::Mixed;
use crate::particles::Particles;
use crate::walls::split_key;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The rolling histories of a world's three contact tables, as a checkpoint saves them
/// (each column in its table's key order; empty without a rolling law).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RollingColumns {
    /// Grain–grain contacts.
    pub pairs: Vec<RollingHistory>,
    /// Floor contacts.
    pub floor: Vec<RollingHistory>,
    /// Contacts with the drivers (walls, then discs).
    pub drivers: Vec<RollingHistory>,
}

/// A table's rolling column, made (fresh) on first use: empty or one per key.
pub(super) fn column<H, K>(t: &mut ContactTable<H, K>) {
    if t.rolling.len() != t.keys.len() {
        t.rolling.clear();
        t.rolling.resize(t.keys.len(), RollingHistory::default());
    }
}

/// 1/(I + m R²) of grain `i`.
#[inline]
fn inv_rolling(p: &Particles, i: usize) -> f64 {
    inverse_rolling_inertia(p.inv_inertia[i], p.mass[i], p.radius[i])
}

/// Advances one contact's rolling law from its normal force `fn_` and overlap `overlap`
/// (not touching, α ≤ 0 or NaN: no moment, no memory): R_r `radius`, the pair's E* and μ_r
/// from `mixed`, κ of the cohesion, 1/I_r `inv_inertia`, ω_i − ω_j `spin`. Returns M_r on i.
/// The one place every contact's rolling input is made (pairs in the force pass, the
/// floor and the drivers after it).
#[inline]
#[allow(clippy::too_many_arguments)]
pub(super) fn moment(
    law: &Rolling,
    h: &mut RollingHistory,
    (fn_, overlap): (f64, f64),
    (mixed, kappa): (&Mixed, f64),
    radius: f64,
    inv_inertia: f64,
    spin: f64,
    dt: f64,
) -> f64 {
    // `PairForce::active`, NaN included
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(overlap > 0.0) {
        *h = RollingHistory::default();
        return 0.0;
    }
    let a = (radius * overlap).sqrt();
    law.update(
        h,
        &RollingInput {
            friction: mixed.rolling_friction,
            radius,
            // with cohesion the load F_n + 2 F_c (F_c = κ R_r)
            normal_force: fn_ + 2.0 * kappa * radius,
            normal_stiffness: 2.0 * mixed.e_star * a,
            inv_inertia,
            relative_spin: spin,
            dt,
        },
    )
}

impl<L: TangentialLaw> World<L> {
    /// Adds the rolling moments of every contact over a step of `dt` (module docs): the
    /// pairs' laws were advanced by the force pass, chunk by chunk; here the floor's
    /// contacts are advanced, each grain's torque takes its pairs' moments in pair order
    /// and then its floor contact's (in parallel over the grains: the same sums on any
    /// thread count), and then the drivers' contacts are advanced and added.
    pub(super) fn rolling_moments(&mut self, dt: f64) {
        let Some(law) = self.settings.rolling else {
            return;
        };
        let kappa = crate::contact::cohesion::per_radius(self.settings.cohesion);
        if let Some(wp) = self.wall_pair {
            let p = &self.particles;
            let t = &mut self.walls;
            column(t);
            for ((&i, f), h) in t.keys.iter().zip(&t.force).zip(t.rolling.iter_mut()) {
                let i = i as usize;
                let inv = inv_rolling(p, i);
                moment(
                    &law,
                    h,
                    (f.fn_, f.overlap),
                    (&wp, kappa),
                    p.radius[i],
                    inv,
                    p.omega[i],
                    dt,
                );
            }
        }
        let n = self.particles.len();
        if self.incidence_start.len() != n + 1 || self.floor_slot.len() != n {
            // not after a force pass (which makes both): nothing to add
            self.driver_rolling_moments(dt);
            return;
        }
        let (start, incidence, slot) = (&self.incidence_start, &self.incidence, &self.floor_slot);
        let (pairs, floor) = (&self.pairs.rolling, &self.walls.rolling);
        let c = n
            .div_ceil(rayon::current_num_threads())
            .max(super::MIN_CHUNK)
            .max(1);
        self.particles
            .torque
            .par_chunks_mut(c)
            .enumerate()
            .for_each(|(b, torque)| {
                for (o, tq) in torque.iter_mut().enumerate() {
                    let g = b * c + o;
                    let (lo, hi) = (start[g] as usize, start[g + 1] as usize);
                    for &e in &incidence[lo..hi] {
                        let m = pairs.get(e as usize / 2).map_or(0.0, |h| h.moment);
                        if m != 0.0 {
                            // + M_r on i, − M_r on j
                            if e & 1 == 0 {
                                *tq += m;
                            } else {
                                *tq -= m;
                            }
                        }
                    }
                    if let Some(h) = floor.get(slot[g] as usize) {
                        if h.moment != 0.0 {
                            *tq += h.moment;
                        }
                    }
                }
            });
        self.driver_rolling_moments(dt);
    }

    /// The drivers' part of [`rolling_moments`](Self::rolling_moments): each grain–wall
    /// and grain–disc contact (R_r = R_i on a wall, R* on a disc; neither turns). The
    /// moment on a disc, −M_r, is added to its torque.
    pub(super) fn driver_rolling_moments(&mut self, dt: f64) {
        let Some(law) = self.settings.rolling else {
            return;
        };
        let b = &mut self.boundaries;
        if b.is_empty() {
            return;
        }
        let grain = self.settings.material;
        let kappa = crate::contact::cohesion::per_radius(self.settings.cohesion);
        let nw = b.walls.len();
        let mixed: Vec<Mixed> = (b.walls.iter().map(|w| w.material))
            .chain(b.discs.iter().map(|d| d.material))
            .map(|m| Mixed::of(&grain, &m, m.friction))
            .collect();
        let p = &mut self.particles;
        let t = &mut b.contacts;
        column(t);
        for ((&key, f), h) in t.keys.iter().zip(&t.force).zip(t.rolling.iter_mut()) {
            let (k, i) = split_key(key);
            let radius = match k.checked_sub(nw) {
                None => p.radius[i],
                Some(d) => crate::discs::reduced(&b.discs[d], p.radius[i], p.mass[i]).0,
            };
            let m = moment(
                &law,
                h,
                (f.fn_, f.overlap),
                (&mixed[k], kappa),
                radius,
                inv_rolling(p, i),
                p.omega[i],
                dt,
            );
            p.torque[i] += m;
            if k >= nw {
                b.torque[k] -= m;
            }
        }
    }

    /// The rolling histories, for a checkpoint.
    pub fn rolling_columns(&self) -> RollingColumns {
        RollingColumns {
            pairs: self.pairs.rolling.clone(),
            floor: self.walls.rolling.clone(),
            drivers: self.boundaries.contacts.rolling.clone(),
        }
    }

    /// Restores the rolling histories of a checkpoint, after its tables (each column
    /// whose length is not its table's is dropped: those contacts start fresh).
    pub fn restore_rolling(&mut self, c: RollingColumns) {
        let fit =
            |col: Vec<RollingHistory>, n: usize| if col.len() == n { col } else { Vec::new() };
        self.pairs.rolling = fit(c.pairs, self.pairs.keys.len());
        self.walls.rolling = fit(c.floor, self.walls.keys.len());
        let n = self.boundaries.contacts.keys.len();
        self.boundaries.contacts.rolling = fit(c.drivers, n);
    }
}
