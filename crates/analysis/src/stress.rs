//! Stress: the paper's eq. 8 on a grid of cells, and a Goldhirsch (2010) coarse-grained field.
//!
//! Convention: σ_ab = (1/S) Σ_c F_a r_b with F the force on j from i and r = r_ij = r_j − r_i
//! (minimum image in x), so compression is positive. A floor-wall contact enters with the arm
//! c − r_i (see [`Frame::arm`]). Stresses are 2D: N/m.

use serde::Serialize;

use crate::frame::Frame;

/// A 2×2 tensor [xx, xy, yx, yy] with σ_xy = (1/S) Σ F_x r_y.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Tensor2 {
    /// σ_xx.
    pub xx: f64,
    /// σ_xy = Σ F_x r_y / S.
    pub xy: f64,
    /// σ_yx = Σ F_y r_x / S.
    pub yx: f64,
    /// σ_yy.
    pub yy: f64,
}

impl Tensor2 {
    /// The dyad F ⊗ r scaled by `w`.
    pub fn dyad(f: [f64; 2], r: [f64; 2], w: f64) -> Self {
        Tensor2 {
            xx: w * f[0] * r[0],
            xy: w * f[0] * r[1],
            yx: w * f[1] * r[0],
            yy: w * f[1] * r[1],
        }
    }

    /// self += o.
    pub fn add(&mut self, o: &Tensor2) {
        self.xx += o.xx;
        self.xy += o.xy;
        self.yx += o.yx;
        self.yy += o.yy;
    }

    /// self scaled by s.
    pub fn scaled(&self, s: f64) -> Tensor2 {
        Tensor2 {
            xx: self.xx * s,
            xy: self.xy * s,
            yx: self.yx * s,
            yy: self.yy * s,
        }
    }

    /// Pressure p = (σ_xx + σ_yy)/2.
    pub fn pressure(&self) -> f64 {
        0.5 * (self.xx + self.yy)
    }

    /// Deviatoric stress q = √(((σ_xx − σ_yy)/2)² + τ²), τ = (σ_xy + σ_yx)/2: the radius of Mohr's
    /// circle of the symmetric part.
    pub fn deviatoric(&self) -> f64 {
        let tau = 0.5 * (self.xy + self.yx);
        (0.25 * (self.xx - self.yy).powi(2) + tau * tau).sqrt()
    }

    /// Principal stresses (σ₁ ≥ σ₂) of the symmetric part and the direction angle φ (rad, from +x)
    /// of σ₁, the most compressive one.
    pub fn principal(&self) -> (f64, f64, f64) {
        let (p, q) = (self.pressure(), self.deviatoric());
        let tau = 0.5 * (self.xy + self.yx);
        let phi = 0.5 * (2.0 * tau).atan2(self.xx - self.yy);
        (p + q, p - q, phi)
    }
}

/// A regular grid: nx × ny cells (or points at cell centres) of size dx × dy from (x0, y0).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct GridSpec {
    /// Left edge (m).
    pub x0: f64,
    /// Bottom edge (m).
    pub y0: f64,
    /// Cells in x.
    pub nx: usize,
    /// Cells in y.
    pub ny: usize,
    /// Cell width (m).
    pub dx: f64,
    /// Cell height (m).
    pub dy: f64,
}

impl GridSpec {
    /// Centre of cell (ix, iy).
    pub fn center(&self, ix: usize, iy: usize) -> [f64; 2] {
        [
            self.x0 + (ix as f64 + 0.5) * self.dx,
            self.y0 + (iy as f64 + 0.5) * self.dy,
        ]
    }

    /// Square cells of side ≈ `cell` spanning the periodic width exactly (nx = round(W/cell) ≥ 1)
    /// and the frame's height from the floor up to the top-most grain, extended by `pad` (m) both ways in y.
    ///
    /// In a bi-periodic cell the grid spans the cell's height exactly too
    /// (ny = round(H/cell) ≥ 1, dy = H/ny, no pad): the cells are then as square as W and H allow.
    pub fn covering(frame: &Frame, cell: f64, pad: f64) -> GridSpec {
        let nx = ((frame.width / cell).round() as usize).max(1);
        let dx = frame.width / nx as f64;
        if let Some(h) = frame.height {
            let ny = ((h / cell).round() as usize).max(1);
            return GridSpec {
                x0: 0.0,
                y0: 0.0,
                nx,
                ny,
                dx,
                dy: h / ny as f64,
            };
        }
        let (lo, hi) = (frame.y_floor() - pad, frame.y_top() + pad);
        let ny = (((hi - lo) / dx).ceil() as usize).max(1);
        GridSpec {
            x0: 0.0,
            y0: lo,
            nx,
            ny,
            dx,
            dy: dx,
        }
    }
}

/// The stress of one cell.
#[derive(Debug, Clone, Serialize)]
pub struct CellStress {
    /// Column index.
    pub ix: usize,
    /// Row index (0 at the bottom).
    pub iy: usize,
    /// Cell centre x (m).
    pub x_m: f64,
    /// Cell centre y (m).
    pub y_m: f64,
    /// Contacts whose contact point lies in the cell.
    pub n_contacts: usize,
    /// Area fraction of the discs whose centres lie in the cell (Σ πR² / S), a crude fill measure.
    pub solid_fraction: f64,
    /// σ = (1/S) Σ F ⊗ r over the cell's contacts (N/m).
    pub sigma: Tensor2,
    /// (σ_xx + σ_yy)/2 (N/m).
    pub pressure: f64,
    /// σ_yy (N/m).
    pub sigma_yy: f64,
    /// Deviatoric stress (N/m).
    pub deviatoric: f64,
    /// Whether the cell counts as interior for the range ratio.
    pub interior: bool,
}

/// Eq. 8 on a grid.
#[derive(Debug, Clone, Serialize)]
pub struct StressGrid {
    /// The grid.
    pub spec: GridSpec,
    /// Cells, row by row from the bottom (index iy·nx + ix).
    pub cells: Vec<CellStress>,
    /// Contacts whose contact point lies outside the grid in y.
    pub outside: usize,
}

/// Whether the grid spans a bi-periodic cell's height exactly (then y wraps onto it).
fn spans_height(frame: &Frame, spec: &GridSpec) -> bool {
    frame
        .height
        .is_some_and(|h| ((spec.ny as f64 * spec.dy) - h).abs() < 1e-9 * h)
}

/// σ = (1/S) Σ_{c in cell} F_c ⊗ r_c per cell, a contact belonging to the cell that holds its contact
/// point (x wrapped periodically onto the grid when the grid spans the width, and y when it spans a
/// bi-periodic cell's height). Interior flags are
/// left false (see [`mark_interior`]).
pub fn grid_stress(frame: &Frame, spec: &GridSpec) -> StressGrid {
    let n = spec.nx * spec.ny;
    let mut sums = vec![Tensor2::default(); n];
    let mut counts = vec![0usize; n];
    let mut solid = vec![0.0; n];
    let periodic = ((spec.nx as f64 * spec.dx) - frame.width).abs() < 1e-9 * frame.width;
    let periodic_y = spans_height(frame, spec);
    let locate = |x: f64, y: f64| -> Option<usize> {
        let x = if periodic {
            spec.x0 + frame.wrap_x(x - spec.x0)
        } else {
            x
        };
        let y = match (periodic_y, frame.height) {
            (true, Some(h)) => {
                let w = (y - spec.y0).rem_euclid(h);
                spec.y0 + if w >= h { 0.0 } else { w }
            }
            _ => y,
        };
        let fx = ((x - spec.x0) / spec.dx).floor();
        let fy = ((y - spec.y0) / spec.dy).floor();
        if fx < 0.0 || fy < 0.0 || fx >= spec.nx as f64 || fy >= spec.ny as f64 {
            return None;
        }
        Some(fy as usize * spec.nx + fx as usize)
    };
    let mut outside = 0;
    for c in &frame.contacts {
        match locate(c.cx, c.cy) {
            Some(k) => {
                sums[k].add(&Tensor2::dyad(c.force(), frame.arm(c), 1.0));
                counts[k] += 1;
            }
            None => outside += 1,
        }
    }
    for g in &frame.grains {
        if let Some(k) = locate(g.x, g.y) {
            solid[k] += g.area();
        }
    }
    let s = spec.dx * spec.dy;
    let cells = (0..n)
        .map(|k| {
            let (ix, iy) = (k % spec.nx, k / spec.nx);
            let sigma = sums[k].scaled(1.0 / s);
            let [x, y] = spec.center(ix, iy);
            CellStress {
                ix,
                iy,
                x_m: x,
                y_m: y,
                n_contacts: counts[k],
                solid_fraction: solid[k] / s,
                sigma,
                pressure: sigma.pressure(),
                sigma_yy: sigma.yy,
                deviatoric: sigma.deviatoric(),
                interior: false,
            }
        })
        .collect();
    StressGrid {
        spec: *spec,
        cells,
        outside,
    }
}

/// The interior rule, stated in the output.
pub const INTERIOR_RULE: &str = "a cell is interior when it holds contacts, its pressure is positive and \
its solid fraction (discs assigned by centre) is at least 0.9 x the reference packing fraction \
(the bulk window's, else the largest cell's): cells cut by the free surface or the floor's gap are out";

/// Marks interior cells ([`INTERIOR_RULE`]) and returns (max/min pressure, min, max) over them.
pub fn mark_interior(grid: &mut StressGrid, phi_ref: Option<f64>) -> Option<(f64, f64, f64)> {
    let phi = phi_ref.filter(|p| *p > 0.0).unwrap_or_else(|| {
        grid.cells
            .iter()
            .map(|c| c.solid_fraction)
            .fold(0.0, f64::max)
    });
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for c in &mut grid.cells {
        c.interior = c.n_contacts > 0 && c.pressure > 0.0 && c.solid_fraction >= 0.9 * phi;
        if c.interior {
            lo = lo.min(c.pressure);
            hi = hi.max(c.pressure);
        }
    }
    (lo.is_finite() && lo > 0.0).then(|| (hi / lo, lo, hi))
}

/// The coarse-graining kernel and quadrature.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CgSpec {
    /// Gaussian standard deviation w (m): kernel φ(r) = e^{−|r|²/(2w²)} / (2π w²).
    pub width: f64,
    /// The kernel is cut at `cutoff` × w and renormalised by 1/(1 − e^{−cutoff²/2}) so that it
    /// still integrates to 1.
    pub cutoff: f64,
    /// Gauss–Legendre points along each branch vector (1..=5).
    pub quad_points: usize,
}

/// A coarse-grained field on the centres of a grid.
#[derive(Debug, Clone, Serialize)]
pub struct CgField {
    /// The grid (values at cell centres).
    pub spec: GridSpec,
    /// The kernel.
    pub cg: CgSpec,
    /// σ at each point, row by row from the bottom (N/m).
    #[serde(skip)]
    pub values: Vec<Tensor2>,
}

impl CgField {
    /// ∫ σ dA ≈ Σ_points σ dx dy: on a grid that covers the pile with a margin ≳ cutoff, this equals
    /// Σ_c F_c ⊗ r_c (the kernel integrates to 1).
    pub fn integral(&self) -> Tensor2 {
        let mut t = Tensor2::default();
        for v in &self.values {
            t.add(v);
        }
        t.scaled(self.spec.dx * self.spec.dy)
    }
}

fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    // Nodes and weights on [−1, 1], mapped to [0, 1].
    let table: Vec<(f64, f64)> = match n {
        0 | 1 => vec![(0.0, 2.0)],
        2 => vec![
            (-0.577_350_269_189_625_8, 1.0),
            (0.577_350_269_189_625_8, 1.0),
        ],
        3 => vec![
            (-0.774_596_669_241_483_4, 5.0 / 9.0),
            (0.0, 8.0 / 9.0),
            (0.774_596_669_241_483_4, 5.0 / 9.0),
        ],
        4 => vec![
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        ],
        _ => vec![
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ],
    };
    table
        .into_iter()
        .map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w))
        .collect()
}

/// Goldhirsch (2010) coarse-grained stress at the grid's cell centres:
/// σ(r) = Σ_c F_c ⊗ r_c ∫₀¹ φ(r − r_i − s r_c) ds, the s-integral by Gauss–Legendre quadrature,
/// φ a Gaussian of standard deviation w, periodic in x (all images within the cutoff) when the grid
/// spans the width, and in y when it spans a bi-periodic cell's height.
pub fn coarse_grained_stress(frame: &Frame, spec: &GridSpec, cg: &CgSpec) -> CgField {
    let mut values = vec![Tensor2::default(); spec.nx * spec.ny];
    let w = cg.width.max(1e-300);
    let rc = cg.cutoff * w;
    // The truncated Gaussian is renormalised so that it integrates to exactly 1.
    let kept = 1.0 - (-0.5 * cg.cutoff * cg.cutoff).exp();
    let norm = 1.0 / (2.0 * std::f64::consts::PI * w * w * kept);
    let quad = gauss_legendre(cg.quad_points);
    let periodic = ((spec.nx as f64 * spec.dx) - frame.width).abs() < 1e-9 * frame.width;
    let periodic_y = spans_height(frame, spec);
    for c in &frame.contacts {
        let r = frame.arm(c);
        let g = &frame.grains[c.i];
        let t = Tensor2::dyad(c.force(), r, 1.0);
        for &(s, ws) in &quad {
            let px = g.x + s * r[0];
            let py = g.y + s * r[1];
            let (mut iy0, mut iy1) = (
                ((py - rc - spec.y0) / spec.dy - 0.5).ceil() as i64,
                ((py + rc - spec.y0) / spec.dy - 0.5).floor() as i64,
            );
            if !periodic_y {
                iy0 = iy0.max(0);
                iy1 = iy1.min(spec.ny as i64 - 1);
            }
            let ix0 = ((px - rc - spec.x0) / spec.dx - 0.5).ceil() as i64;
            let ix1 = ((px + rc - spec.x0) / spec.dx - 0.5).floor() as i64;
            for iyu in iy0..=iy1 {
                let ddy = spec.y0 + (iyu as f64 + 0.5) * spec.dy - py;
                let iy = iyu.rem_euclid(spec.ny as i64);
                for ixu in ix0..=ix1 {
                    let ix = if periodic {
                        ixu.rem_euclid(spec.nx as i64)
                    } else if ixu < 0 || ixu >= spec.nx as i64 {
                        continue;
                    } else {
                        ixu
                    };
                    let ddx = spec.x0 + (ixu as f64 + 0.5) * spec.dx - px;
                    let d2 = ddx * ddx + ddy * ddy;
                    if d2 > rc * rc {
                        continue;
                    }
                    let k = norm * (-0.5 * d2 / (w * w)).exp() * ws;
                    let v = &mut values[iy as usize * spec.nx + ix as usize];
                    v.add(&t.scaled(k));
                }
            }
        }
    }
    CgField {
        spec: *spec,
        cg: *cg,
        values,
    }
}

/// Σ_c F_c ⊗ r_c over all contacts (N·m): the total that the coarse-grained field integrates to.
pub fn total_dyad(frame: &Frame) -> Tensor2 {
    let mut t = Tensor2::default();
    for c in &frame.contacts {
        t.add(&Tensor2::dyad(c.force(), frame.arm(c), 1.0));
    }
    t
}

/// Per-grain stress σ_p = (1/(π R_p²)) Σ_{c ∋ p} F_c ⊗ r_c / 2 (a wall contact: F ⊗ (c − r_p)).
pub fn grain_stress(frame: &Frame) -> Vec<Tensor2> {
    let mut out = vec![Tensor2::default(); frame.grains.len()];
    for c in &frame.contacts {
        let f = c.force();
        let r = frame.arm(c);
        match c.j {
            Some(j) => {
                let t = Tensor2::dyad(f, r, 0.5);
                out[c.i].add(&t);
                out[j].add(&t);
            }
            None => out[c.i].add(&Tensor2::dyad(f, r, 1.0)),
        }
    }
    for (t, g) in out.iter_mut().zip(&frame.grains) {
        *t = t.scaled(1.0 / g.area());
    }
    out
}
