//! The state a checkpoint saves: everything that determines a world's future.

use crate::contact::table::ContactTable;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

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

impl<H: Clone> WorldState<H> {
    /// Removes the grains `remove` (indices, any order) with their contacts; the others
    /// keep their order, state and contact histories and are renumbered 0, 1, …
    /// (grain i becomes i minus the number of removed grains below it). Keys keep their
    /// order under the renumbering, so the tables stay sorted. Returns the new id of each
    /// old grain (`u32::MAX` for a removed one).
    pub fn remove_grains(&mut self, remove: &[usize]) -> Vec<u32> {
        let n = self.particles.len();
        let mut gone = vec![false; n];
        for &i in remove {
            if i < n {
                gone[i] = true;
            }
        }
        let mut new_id = vec![u32::MAX; n];
        let mut next = 0u32;
        for i in 0..n {
            if !gone[i] {
                new_id[i] = next;
                next += 1;
            }
        }
        let keep = |v: &mut Vec<f64>| {
            let mut k = 0;
            v.retain(|_| {
                k += 1;
                !gone[k - 1]
            });
        };
        let p = &mut self.particles;
        for col in [
            &mut p.x,
            &mut p.y,
            &mut p.vx,
            &mut p.vy,
            &mut p.omega,
            &mut p.radius,
            &mut p.mass,
            &mut p.inv_mass,
            &mut p.inv_inertia,
            &mut p.fx,
            &mut p.fy,
            &mut p.torque,
        ] {
            keep(col);
        }
        keep(&mut self.ref_x);
        keep(&mut self.ref_y);
        let t = &mut self.pairs;
        let mut out = ContactTable::default();
        for k in 0..t.keys.len() {
            let (i, j) = t.keys[k];
            let (a, b) = (new_id[i as usize], new_id[j as usize]);
            if a != u32::MAX && b != u32::MAX {
                out.keys.push((a, b));
                out.history.push(t.history[k].clone());
                out.force.push(t.force[k]);
                if let Some(r) = t.rolling.get(k) {
                    out.rolling.push(*r);
                }
            }
        }
        self.pairs = out;
        let t = &mut self.walls;
        let mut out = ContactTable::default();
        for k in 0..t.keys.len() {
            let a = new_id[t.keys[k] as usize];
            if a != u32::MAX {
                out.keys.push(a);
                out.history.push(t.history[k].clone());
                out.force.push(t.force[k]);
                if let Some(r) = t.rolling.get(k) {
                    out.rolling.push(*r);
                }
            }
        }
        self.walls = out;
        new_id
    }
}
