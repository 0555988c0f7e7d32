//! The force-chain network (Sun & Wang 2008 Fig. 4a,b).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{pile_geometry, DARK_GREY, FONT, LIGHT_GREY, NETWORK_TEXT, STRONG_BLACK};
use crate::{Analysis, Frame};

/// Height of the title band (px).
pub const TITLE_PX: u32 = 40;

/// Force class of f: 0 light grey (f ≤ 1.3), 1 dark grey (1.3 < f ≤ 3), 2 black (f > 3).
pub fn force_class(f: f64) -> usize {
    if f > 3.0 {
        2
    } else if f > 1.3 {
        1
    } else {
        0
    }
}

/// Draws a segment between the centres of every grain–grain contact (minimum image; a segment
/// that crosses a periodic seam (x; and y in a bi-periodic cell) is drawn on both sides, each clipped by the pile's frame), in the
/// three classes, the weak ones first, line width ∝ f (at least 1 px; at least 2 px for black so
/// that black pixels are exact). Only strong contacts produce pure black pixels: text is blue,
/// and so are the circles round the grains of an outlet's arch, when the analysis has one.
pub fn draw_network<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: &Analysis,
    frame: &Frame,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (w, _, s, margin) = pile_geometry(frame, a.options.figure_width_px, 0, TITLE_PX);
    let arch: &[usize] = a
        .arches
        .as_ref()
        .and_then(|x| x.arches.first())
        .map_or(&[], |x| &x.grains[..]);
    let title = format!(
        "contact forces: light grey f <= 1.3, dark grey 1.3 < f <= 3, black f > 3 (f = |F|/<|F|>, <|F|> = {:.3e} N){}",
        a.mean_force_n,
        if arch.is_empty() { "" } else { "; blue circles: the arch over the outlet" }
    );
    let size = ((w as f64) / 60.0).clamp(10.0, 18.0);
    root.draw_text(
        &title,
        &TextStyle::from((FONT, size).into_font()).color(&NETWORK_TEXT),
        (10, 12),
    )
    .map_err(|e| e.to_string())?;
    let (_, h) = root.dim_in_pixel();
    let area = root.margin(
        TITLE_PX as i32 + margin as i32,
        margin as i32,
        margin as i32,
        margin as i32,
    );
    let _ = h;
    let y_floor = frame.y_floor();
    let height_px = area.dim_in_pixel().1 as f64;
    let to_px = |x: f64, y: f64| -> (i32, i32) {
        (
            (x * s).round() as i32,
            (height_px - (y - y_floor) * s).round() as i32,
        )
    };
    let px_per_d = frame.mean_diameter() * s;
    let base = (0.08 * px_per_d).max(0.5);
    for class in 0..3 {
        let color = [LIGHT_GREY, DARK_GREY, STRONG_BLACK][class];
        for &k in &a.forces.grain_grain {
            let f = a.forces.f[k];
            if force_class(f) != class {
                continue;
            }
            let c = &frame.contacts[k];
            let Some(r) = frame.branch(c) else { continue };
            let g = &frame.grains[c.i];
            let min_w = if class == 2 { 2.0 } else { 1.0 };
            let width = (f * base).clamp(min_w, (0.5 * px_per_d).max(min_w)).round() as u32;
            let style = ShapeStyle {
                color: color.to_rgba(),
                filled: true,
                stroke_width: width.max(min_w as u32),
            };
            let (x0, y0) = (frame.wrap_x(g.x), g.y);
            let (x1, y1) = (x0 + r[0], y0 + r[1]);
            let mut shifts = vec![0.0];
            if x1 < 0.0 {
                shifts.push(frame.width);
            } else if x1 >= frame.width {
                shifts.push(-frame.width);
            }
            // in a bi-periodic cell a contact across the y seam is drawn at both ends too
            // (its copy at the other end displaced by the Lees–Edwards shift)
            let mut shifts_y = vec![(0.0, 0.0)];
            if let Some(h) = frame.height {
                if y1 < 0.0 {
                    shifts_y.push((frame.shift, h));
                } else if y1 >= h {
                    shifts_y.push((-frame.shift, -h));
                }
            }
            for sh in shifts {
                for &(sx, sy) in &shifts_y {
                    let (p0, p1) = if sx == 0.0 {
                        (to_px(x0 + sh, y0 + sy), to_px(x1 + sh, y1 + sy))
                    } else {
                        let xs = frame.wrap_x(x0 + sx);
                        (to_px(xs, y0 + sy), to_px(xs + r[0], y1 + sy))
                    };
                    area.draw(&PathElement::new(vec![p0, p1], style))
                        .map_err(|e| e.to_string())?;
                }
            }
        }
    }
    // the arch over an outlet: its grains outlined in blue (no black pixel)
    let blue = RGBColor(31, 119, 180);
    for &i in arch {
        let Some(g) = frame.grains.get(i) else {
            continue;
        };
        let style = ShapeStyle {
            color: blue.to_rgba(),
            filled: false,
            stroke_width: (0.08 * px_per_d).round().max(2.0) as u32,
        };
        let r = (g.radius * s).round().max(2.0) as i32;
        area.draw(&Circle::new(to_px(frame.wrap_x(g.x), g.y), r, style))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
