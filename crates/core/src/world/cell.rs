//! A deforming bi-periodic cell inside the step: the affine remap that opens a
//! step, the stress the servo reads after the forces, and the cell's stress
//! tensor (see [`crate::cell`] for the formulas).

use super::World;
use crate::cell::{Cell, CellResponse, CellStress};
use crate::contact::tangential::TangentialLaw;

impl<L: TangentialLaw> World<L> {
    /// Starts driving the cell (a bi-periodic domain) by `cell`, or stops (`None`).
    pub fn set_cell(&mut self, cell: Option<Cell>) {
        self.cell = cell;
    }

    /// The cell's drive and state, if it deforms.
    pub fn cell(&self) -> Option<&Cell> {
        self.cell.as_ref()
    }

    /// The affine remap by s = 1 + ε̇ Δt of the cell and of every grain (and of the
    /// positions at the last rebuild), at the opening of a step.
    pub(super) fn deform_cell(&mut self, dt: f64) {
        let Some(cell) = self.cell.as_mut() else {
            return;
        };
        let s = 1.0 + cell.strain_rate * dt;
        if s == 1.0 {
            return;
        }
        cell.scale *= s;
        let d = &mut self.domain;
        d.width = d.width.map(|w| w * s);
        d.height = d.height.map(|h| h * s);
        let d = self.domain;
        let p = &mut self.particles;
        for x in p.x.iter_mut().chain(self.ref_x.iter_mut()) {
            *x = d.wrap_x(s * *x);
        }
        for y in p.y.iter_mut().chain(self.ref_y.iter_mut()) {
            *y = d.wrap_y(s * *y);
        }
        self.packed_fresh = false;
    }

    /// After a step's forces: the servo measures the mean stress and sets the next
    /// step's strain rate.
    pub(super) fn drive_cell(&mut self) {
        let Some(cell) = self.cell else {
            return;
        };
        let r = self.cell_response();
        let c = self.cell.as_mut().expect("checked above");
        c.pressure = r.pressure;
        c.strain_rate = cell.drive.strain_rate(&r);
    }

    /// The mean stress, the isotropic stiffness (1/2A) Σ k_c l_c² with Hertz's
    /// k_c = 2 E* a, and the areal density of the cell at the last recorded evaluation.
    pub fn cell_response(&self) -> CellResponse {
        let (Some(w), Some(h)) = (self.domain.width, self.domain.height) else {
            return CellResponse::default();
        };
        let p = &self.particles;
        let e_star = self.grain_pair.e_star;
        let mut k = 0.0;
        for (&(i, j), f) in self.pairs.keys.iter().zip(&self.pairs.force) {
            if f.active() {
                let (ri, rj) = (p.radius[i as usize], p.radius[j as usize]);
                let l = ri + rj - f.overlap;
                let a = (ri * rj / (ri + rj) * f.overlap).sqrt();
                k += 2.0 * e_star * a * l * l;
            }
        }
        let area = w * h;
        CellResponse {
            pressure: self.cell_stress().pressure(),
            stiffness: 0.5 * k / area,
            density: p.mass.iter().sum::<f64>() / area,
            size: w.max(h),
        }
    }

    /// Whether the steps must record the pair forces (a servo reads them each step).
    pub(super) fn cell_reads_forces(&self) -> bool {
        matches!(
            self.cell,
            Some(Cell {
                drive: crate::cell::CellDrive::Pressure { .. },
                ..
            })
        )
    }

    /// The stress tensor of the cell (N/m, compression positive): the contact virial
    /// of the grain–grain contacts of the last recorded evaluation plus the kinetic
    /// part, over the area W H. Zero outside a bi-periodic cell.
    pub fn cell_stress(&self) -> CellStress {
        let (Some(w), Some(h)) = (self.domain.width, self.domain.height) else {
            return CellStress::default();
        };
        let p = &self.particles;
        let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
        for (&(i, j), f) in self.pairs.keys.iter().zip(&self.pairs.force) {
            if !f.active() {
                continue;
            }
            let l = p.radius[i as usize] + p.radius[j as usize] - f.overlap;
            let (lx, ly) = (l * f.nx, l * f.ny);
            // the force on j: F_n n + F_t t, t = (−n_y, n_x)
            let fx = f.fn_ * f.nx - f.ft * f.ny;
            let fy = f.fn_ * f.ny + f.ft * f.nx;
            xx += fx * lx;
            yy += fy * ly;
            xy += fx * ly;
        }
        for i in 0..p.len() {
            if p.is_mobile(i) {
                xx += p.mass[i] * p.vx[i] * p.vx[i];
                yy += p.mass[i] * p.vy[i] * p.vy[i];
                xy += p.mass[i] * p.vx[i] * p.vy[i];
            }
        }
        let a = w * h;
        CellStress {
            sxx: xx / a,
            syy: yy / a,
            sxy: xy / a,
        }
    }
}
