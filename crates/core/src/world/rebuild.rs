//! The neighbour-list rebuild: candidate pairs from the cell grid (histories
//! merged), the floor candidates, and each grain's incidence list and floor slot
//! that the force pass is planned from.

use super::World;
use crate::contact::tangential::TangentialLaw;

impl<L: TangentialLaw> World<L> {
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
        self.r_max = self.particles.max_radius();
        if let Some(c) = self.cell.as_mut() {
            c.scale = 1.0;
            c.sheared = 0.0;
        }
        self.domain.motion.shear_strain = 0.0;
    }

    /// Per-grain lists of pair indices in increasing pair order (the first one
    /// decides which range of the parallel scatter owns the grain), and each
    /// grain's floor slot.
    pub(super) fn build_incidence(&mut self) {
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
    pub(super) fn fill_floor_slots(&mut self) {
        self.floor_slot.clear();
        self.floor_slot.resize(self.particles.len(), u32::MAX);
        for (k, &i) in self.walls.keys.iter().enumerate() {
            self.floor_slot[i as usize] = k as u32;
        }
    }
}
