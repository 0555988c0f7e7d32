//! Must show 1: the stress of a uniformly compressed hexagonal lattice equals its closed form
//! σ = (√3 F / a) I (grid and coarse-grained, away from edges), and the coarse-grained field
//! integrates back to Σ F ⊗ r.

use crate::common;

use forcechain_analysis::stress::{
    coarse_grained_stress, grid_stress, total_dyad, CgSpec, GridSpec,
};

const R: f64 = 1.25e-3;
const A: f64 = 2.0 * R - 1e-5; // compressed spacing
const F: f64 = 0.7; // N per contact

fn closed_form() -> f64 {
    3f64.sqrt() * F / A
}

#[test]
fn grid_stress_equals_closed_form() {
    // 12 columns × 16 rows; cells of 4 columns × 4 rows, edges between rows and mid-rows.
    let frame = common::hex_lattice(12, 16, R, A, 0.01, F);
    let h = 3f64.sqrt() / 2.0 * A;
    let spec = GridSpec {
        x0: 0.0,
        y0: 0.01 - h / 4.0,
        nx: 3,
        ny: 4,
        dx: 4.0 * A,
        dy: 4.0 * h,
    };
    let grid = grid_stress(&frame, &spec);
    let s = closed_form();
    // Tolerance 1e-9 relative: each lower cell holds exactly 48 contacts of the lattice.
    for c in grid.cells.iter().filter(|c| c.iy < 3) {
        assert_eq!(c.n_contacts, 48, "cell {:?}", (c.ix, c.iy));
        assert!(
            (c.sigma.xx - s).abs() < 1e-9 * s,
            "sxx {} vs {s}",
            c.sigma.xx
        );
        assert!(
            (c.sigma.yy - s).abs() < 1e-9 * s,
            "syy {} vs {s}",
            c.sigma.yy
        );
        assert!(c.sigma.xy.abs() < 1e-9 * s && c.sigma.yx.abs() < 1e-9 * s);
        assert!((c.pressure - s).abs() < 1e-9 * s);
        assert!(c.deviatoric < 1e-9 * s);
    }
    // The top cell misses the upward contacts of the top row: it must differ (the test can fail).
    let top = grid.cells.iter().find(|c| c.iy == 3).unwrap();
    assert!(top.pressure < 0.95 * s);
}

#[test]
fn coarse_grained_stress_equals_closed_form_and_integrates_back() {
    let (ncol, nrow) = (16, 48);
    let frame = common::hex_lattice(ncol, nrow, R, A, 0.0, F);
    let h = 3f64.sqrt() / 2.0 * A;
    let w = 1.5 * A;
    let cg = CgSpec {
        width: w,
        cutoff: 6.0,
        quad_points: 5,
    };
    let pad = 7.0 * w;
    let top = (nrow - 1) as f64 * h;
    let dx = A / 2.0;
    let ny = ((top + 2.0 * pad) / dx).ceil() as usize;
    let spec = GridSpec {
        x0: 0.0,
        y0: -pad,
        nx: 2 * ncol,
        ny,
        dx,
        dy: dx,
    };
    let field = coarse_grained_stress(&frame, &spec, &cg);
    let s = closed_form();
    let mut checked = 0;
    for (k, v) in field.values.iter().enumerate() {
        let y = spec.center(k % spec.nx, k / spec.nx)[1];
        // Away from edges: more than cutoff + a from the bottom and top rows. Tolerance 1e-6 relative.
        if y > 6.0 * w + A && y < top - 6.0 * w - A {
            checked += 1;
            assert!((v.xx - s).abs() < 1e-6 * s, "sxx {} vs {s} at y {y}", v.xx);
            assert!((v.yy - s).abs() < 1e-6 * s, "syy {} vs {s} at y {y}", v.yy);
            assert!(v.xy.abs() < 1e-6 * s);
        }
    }
    assert!(checked > 100, "only {checked} interior points");
    // ∫ σ dA = Σ F ⊗ r, tolerance 1e-6 relative.
    let total = total_dyad(&frame);
    let int = field.integral();
    let scale = total.xx.abs().max(total.yy.abs());
    for (a, b) in [
        (int.xx, total.xx),
        (int.xy, total.xy),
        (int.yx, total.yx),
        (int.yy, total.yy),
    ] {
        assert!((a - b).abs() < 1e-6 * scale, "integral {a} vs total {b}");
    }
    // With a tangential force and a floor contact the integral still holds.
    let mut f2 = frame.clone();
    for (k, c) in f2.contacts.iter_mut().enumerate() {
        c.ft = 0.1 * ((k % 7) as f64 - 3.0);
    }
    let g0 = f2.grains[0].clone();
    f2.contacts.push(forcechain_analysis::Contact::new(
        0,
        None,
        2.0,
        0.3,
        [0.0, -1.0],
        [g0.x, g0.y - R],
    ));
    let field2 = coarse_grained_stress(&f2, &spec, &cg);
    let (t2, i2) = (total_dyad(&f2), field2.integral());
    for (a, b) in [
        (i2.xx, t2.xx),
        (i2.xy, t2.xy),
        (i2.yx, t2.yx),
        (i2.yy, t2.yy),
    ] {
        assert!((a - b).abs() < 1e-6 * scale, "integral {a} vs total {b}");
    }
}

#[test]
fn analyze_reports_lattice_pressure_and_cg_integral() {
    let frame = common::hex_lattice(40, 60, R, A, R, F);
    let opts = forcechain_analysis::AnalyzeOptions {
        figures: false,
        ..Default::default()
    };
    let a = forcechain_analysis::analyze(&frame, &opts);
    // Interior cells of the default 10 d grid are within a few % of the closed form (cells are not
    // commensurate with the lattice): tolerance 10 %.
    let s = closed_form();
    let interior: Vec<_> = a.stress.grid.cells.iter().filter(|c| c.interior).collect();
    assert!(!interior.is_empty());
    for c in interior {
        assert!(
            (c.pressure - s).abs() < 0.10 * s,
            "cell pressure {} vs {s}",
            c.pressure
        );
    }
    let e = a.stress.coarse_grained.integral_relative_error.unwrap();
    assert!(e < 1e-4, "cg integral error {e}");
}
