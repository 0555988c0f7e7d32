//! Grains that leave the system and grains put back: the two operations an outflow
//! needs between advances (docs/flows.md). Both keep every other grain's state and
//! contact histories, and rebuild the neighbour lists, so that a run split anywhere
//! between two of them gives the same bits.

use super::World;
use crate::contact::table::ContactTable;
use crate::contact::tangential::TangentialLaw;
use crate::walls::{split_key, wall_key};

impl<L: TangentialLaw> World<L> {
    /// Removes the grains `remove` (indices, any order) with their contacts (pairs, the
    /// floor, the drivers'); the others keep their order, state and histories and are
    /// renumbered 0, 1, … in order. Returns each old grain's new index (`u32::MAX` for a
    /// removed one). The forces of the last evaluation stay on the other grains until
    /// the next step evaluates them, as after [`World::insert`].
    pub fn remove_grains(&mut self, remove: &[usize]) -> Vec<u32> {
        let n = self.particles.len();
        if remove.is_empty() {
            return (0..n as u32).collect();
        }
        let mut state = self.state();
        let new_id = state.remove_grains(remove);
        self.particles = state.particles;
        self.pairs = state.pairs;
        self.walls = state.walls;
        let t = &self.boundaries.contacts;
        let mut kept = ContactTable::default();
        for (c, &key) in t.keys.iter().enumerate() {
            let (k, i) = split_key(key);
            let id = new_id[i];
            if id != u32::MAX {
                kept.keys.push(wall_key(k, id as usize));
                kept.history.push(t.history[c]);
                kept.force.push(t.force[c]);
                if let Some(r) = t.rolling.get(c) {
                    kept.rolling.push(*r);
                }
            }
        }
        self.boundaries.contacts = kept;
        self.contact_count.clear();
        self.undamped = None;
        self.packed_fresh = false;
        self.rebuild();
        new_id
    }

    /// Puts each grain `i` of `places` back at its (`x`, `y`), at rest (no overlap with
    /// another grain or a wall there: the caller's duty), then rebuilds the neighbour lists
    /// once. Its contacts open at the next evaluation and lose their histories there, as
    /// any contact that opens; its own forces are zeroed.
    pub fn place_at_rest(&mut self, places: &[(usize, f64, f64)]) {
        if places.is_empty() {
            return;
        }
        for &(i, x, y) in places {
            let x = self.domain.wrap_x(x);
            let p = &mut self.particles;
            p.x[i] = x;
            p.y[i] = y;
            for col in [
                &mut p.vx,
                &mut p.vy,
                &mut p.omega,
                &mut p.fx,
                &mut p.fy,
                &mut p.torque,
            ] {
                col[i] = 0.0;
            }
        }
        self.undamped = None;
        self.packed_fresh = false;
        self.rebuild();
    }
}
