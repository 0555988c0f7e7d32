//! The 2D packing fraction in a horizontal window, with exact clipping of cut discs.

use serde::Serialize;

use crate::frame::Frame;

/// Area of a disc of radius r lying below the line at height h above its centre:
/// A(h) = r²(π − arccos(h/r)) + h√(r² − h²), 0 for h ≤ −r, πr² for h ≥ r.
pub fn disc_area_below(r: f64, h: f64) -> f64 {
    if h <= -r {
        0.0
    } else if h >= r {
        std::f64::consts::PI * r * r
    } else {
        r * r * (std::f64::consts::PI - (h / r).acos()) + h * (r * r - h * h).sqrt()
    }
}

/// Packing fraction in a window.
#[derive(Debug, Clone, Serialize)]
pub struct Packing {
    /// φ = Σ (disc area inside the window) / (W (y₁ − y₀)); `None` when the window is empty.
    pub packing_fraction: Option<f64>,
    /// The window [y₀, y₁] (m), across the full periodic width.
    pub window_y_m: [f64; 2],
    /// Window area W (y₁ − y₀) (m²).
    pub window_area_m2: f64,
    /// How the window was chosen.
    pub rule: String,
}

/// φ = Σ_i [A_i(y₁ − y_i) − A_i(y₀ − y_i)] / (W (y₁ − y₀)), A_i = [`disc_area_below`] (discs cut by
/// the window's horizontal edges count by their circular segments; x is periodic, so no x clipping).
pub fn packing_fraction_in(frame: &Frame, y0: f64, y1: f64) -> Option<f64> {
    if y1 <= y0 || !(y1 - y0).is_finite() {
        return None;
    }
    let inside: f64 = frame
        .grains
        .iter()
        .map(|g| disc_area_below(g.radius, y1 - g.y) - disc_area_below(g.radius, y0 - g.y))
        .sum();
    Some(inside / (frame.width * (y1 - y0)))
}

/// Packing fraction in the bulk window: from `margin_d` mean diameters above the floor (min y − R)
/// to `margin_d` below the top-most grain (max y + R), unless `window` gives [y₀, y₁] explicitly.
///
/// In a bi-periodic cell (without an explicit window) the window is the whole cell,
/// [0, H), and φ = Σ π R² / (W H) exactly.
pub fn packing(frame: &Frame, margin_d: f64, window: Option<[f64; 2]>) -> Packing {
    if let (Some(h), None) = (frame.height, window) {
        let area: f64 = frame
            .grains
            .iter()
            .map(|g| std::f64::consts::PI * g.radius * g.radius)
            .sum();
        return Packing {
            packing_fraction: Some(area / (frame.width * h)),
            window_y_m: [0.0, h],
            window_area_m2: frame.width * h,
            rule: "a bi-periodic cell: the whole cell, phi = sum of pi R^2 / (W H)".into(),
        };
    }
    let (w, rule) = match window {
        Some(w) => (w, "window given explicitly".to_string()),
        None => {
            let d = frame.mean_diameter();
            (
                [frame.y_floor() + margin_d * d, frame.y_top() - margin_d * d],
                format!(
                    "y from {margin_d} d above the floor (min y-R) to {margin_d} d below the top (max y+R), \
                     full periodic width; d = mean diameter; discs cut by the edges clipped exactly"
                ),
            )
        }
    };
    Packing {
        packing_fraction: packing_fraction_in(frame, w[0], w[1]),
        window_y_m: w,
        window_area_m2: (frame.width * (w[1] - w[0])).max(0.0),
        rule,
    }
}
