//! Must show 4: packing fraction of a square and of a hexagonal lattice within 1e-6 of π/4 and
//! π/(2√3) in the window, with exact clipping of the discs cut by the window's edges.

use crate::common;

use std::f64::consts::PI;

use forcechain_analysis::packing::{disc_area_below, packing, packing_fraction_in};

#[test]
fn segment_area_is_exact() {
    let r = 2.0;
    // Tolerance 1e-12: half disc, full, empty, and the segment of height r/2 (area r²(π/3 − √3/4)).
    assert!((disc_area_below(r, 0.0) - PI * r * r / 2.0).abs() < 1e-12);
    assert!((disc_area_below(r, r) - PI * r * r).abs() < 1e-12);
    assert_eq!(disc_area_below(r, -r), 0.0);
    let seg = r * r * (PI / 3.0 - 3f64.sqrt() / 4.0);
    assert!((disc_area_below(r, -r / 2.0) - seg).abs() < 1e-12);
    assert!((disc_area_below(r, r / 2.0) - (PI * r * r - seg)).abs() < 1e-12);
}

#[test]
fn square_lattice_in_default_window() {
    // Floor at y = 0, rows at y = R + 2R k, 40 rows: the default window [10 d, top − 10 d] spans
    // 20 lattice periods.
    let r = 1.25e-3;
    let frame = common::square_lattice(10, 40, r, 2.0 * r, r);
    let p = packing(&frame, 10.0, None);
    assert!((p.window_y_m[0] - 20.0 * r).abs() < 1e-15);
    let phi = p.packing_fraction.unwrap();
    assert!((phi - PI / 4.0).abs() < 1e-6, "phi {phi}");
    // A window cutting the discs through their centres and off-centre, spanning whole periods.
    let phi2 = packing_fraction_in(&frame, 10.3 * r, 10.3 * r + 14.0 * r).unwrap();
    assert!((phi2 - PI / 4.0).abs() < 1e-6, "phi {phi2}");
    // A quarter period: not π/4 (the test can fail).
    let phi3 = packing_fraction_in(&frame, 10.0 * r, 10.5 * r).unwrap();
    assert!((phi3 - PI / 4.0).abs() > 1e-3);
}

#[test]
fn hexagonal_lattice_in_window() {
    let r = 1.25e-3;
    let a = 2.0 * r;
    let frame = common::hex_lattice(12, 60, r, a, r, 1.0);
    let h = 3f64.sqrt() * r; // row spacing
    let y0 = 7.37 * r;
    let phi = packing_fraction_in(&frame, y0, y0 + 30.0 * h).unwrap();
    assert!((phi - PI / (2.0 * 3f64.sqrt())).abs() < 1e-6, "phi {phi}");
}
