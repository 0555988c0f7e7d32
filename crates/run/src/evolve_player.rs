//! OUT/player.html of `forcechain evolve`: the contact network of each frame on a slider
//! (play, step, or drag), with a force curve and a cursor at the frame's time: each
//! driver's |F| from drivers.csv, or, for a run without drivers, the number of contacts.
//!
//! One self-contained page (no network access, no library): the frames' contacts with
//! f ≥ 0.5 as segments between the centres (the minimum image across a periodic side, and in
//! a bi-periodic cell across the seams with the frame's Lees–Edwards shift, in the box of
//! the largest cell of any frame), or
//! from a grain's centre to its contact point with the floor, a wall or a body, quantised
//! to 1/10000 of the box, line width and colour by f; the walls and bodies where each frame
//! has them; at most 150 frames (evenly chosen when the store has more).

use forcechain_analysis::evolve::FrameData;
use forcechain_analysis::frame::min_image_in;
use std::fmt::Write as _;

/// Frames drawn at most.
const MAX_FRAMES: usize = 150;
/// Weakest contact drawn (f).
const MIN_F: f64 = 0.5;

/// A driver as the player draws it (in driver order: the walls, then the bodies).
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    /// A wall: a line through its point, normal to `normal`.
    Wall {
        /// The wall's normal (unit).
        normal: [f64; 2],
    },
    /// A segment from its point along `vector` (m), with rounded ends.
    Segment {
        /// The segment's end minus its point (m).
        vector: [f64; 2],
    },
    /// A disc of this radius (m) about its centre.
    Disc {
        /// R_b (m).
        radius: f64,
    },
}

/// A curve under the network: its name and points (t, value).
pub struct Curve {
    /// Legend.
    pub name: String,
    /// (t, value).
    pub points: Vec<(f64, f64)>,
}

/// The page for `frames` in a box `width` wide (periodic when `periodic`), with the
/// drivers `shapes` drawn where each frame has them, and `curves` (their value axis named
/// `unit`).
pub fn page(
    frames: &[FrameData],
    width: f64,
    periodic: bool,
    shapes: &[Shape],
    curves: &[Curve],
    unit: &str,
) -> String {
    let pick: Vec<usize> = if frames.len() <= MAX_FRAMES {
        (0..frames.len()).collect()
    } else {
        (0..MAX_FRAMES)
            .map(|k| k * (frames.len() - 1) / (MAX_FRAMES - 1))
            .collect()
    };
    // the box's height: the highest grain, disc or (not vertical) wall of any frame
    let driver_tops = frames.iter().flat_map(|f| {
        f.driver_y.iter().zip(shapes).map(|(y, s)| match s {
            Shape::Disc { radius } => y + radius,
            Shape::Wall { normal } if normal[1].abs() > 1e-9 => *y,
            Shape::Wall { .. } => 0.0,
            Shape::Segment { vector } => y + vector[1].max(0.0),
        })
    });
    let top = frames
        .iter()
        .flat_map(|f| f.y.iter().zip(&f.radius).map(|(y, r)| y + r))
        .chain(driver_tops)
        .fold(0.0_f64, f64::max)
        .max(1e-9)
        * 1.02;
    // a bi-periodic cell: the box of the largest cell of any frame
    let cells = frames.iter().filter_map(|f| f.cell);
    let (width, top) = match cells.clone().next() {
        Some(_) => (
            cells.clone().map(|c| c[0]).fold(0.0_f64, f64::max),
            cells.map(|c| c[1]).fold(0.0_f64, f64::max),
        ),
        None => (width, top),
    };
    let (sx, sy) = (10000.0 / width, 10000.0 / top);
    let mut data = String::from("[");
    for (n, &k) in pick.iter().enumerate() {
        let f = &frames[k];
        let fs = f.f();
        let mut d = String::new();
        for (n, (x, y)) in f.driver_x.iter().zip(&f.driver_y).enumerate() {
            let _ = write!(
                d,
                "{}{},{}",
                if n > 0 { "," } else { "" },
                (x * sx).round(),
                (y * sy).round()
            );
        }
        let _ = write!(
            data,
            "{}{{\"t\":{},\"step\":{},\"d\":[{d}],\"c\":[",
            if n > 0 { "," } else { "" },
            f.t,
            f.step
        );
        let mut first = true;
        for (c, &fc) in fs.iter().enumerate() {
            if fc < MIN_F {
                continue;
            }
            let i = f.i[c] as usize;
            let (xi, yi, ri) = (f.x[i], f.y[i], f.radius[i]);
            // the other end: the other grain's centre (by the minimum image), or, for a
            // boundary, the contact point: under the grain for the floor, along the
            // normal for a wall, towards the centre for a disc
            let end = match f.j[c] {
                j if j >= 0 => {
                    let j = j as usize;
                    let (dx, dy) = (f.x[j] - xi, f.y[j] - yi);
                    let [dx, dy] = match f.cell {
                        // the other grain's image across a seam, with the shift
                        Some([w, h, s]) => min_image_in(w, Some(h), s, dx, dy),
                        None if periodic => min_image_in(width, None, 0.0, dx, dy),
                        None => [dx, dy],
                    };
                    let ye = if f.cell.is_some() { yi + dy } else { f.y[j] };
                    Some((xi + dx, ye))
                }
                -1 => Some((xi, yi - ri)),
                j => {
                    let k = (-2 - j) as usize;
                    let at = f.driver_x.get(k).zip(f.driver_y.get(k));
                    match (shapes.get(k), at) {
                        (Some(Shape::Wall { normal }), _) => {
                            Some((xi - ri * normal[0], yi - ri * normal[1]))
                        }
                        (Some(Shape::Segment { vector: v }), Some((&bx, &by))) => {
                            // the segment's nearest point to the grain's centre
                            let mut dx = xi - bx;
                            if periodic {
                                dx -= width * ((dx - 0.5 * v[0]) / width).round();
                            }
                            let l2 = (v[0] * v[0] + v[1] * v[1]).max(1e-300);
                            let u = ((dx * v[0] + (yi - by) * v[1]) / l2).clamp(0.0, 1.0);
                            Some((xi - dx + u * v[0], by + u * v[1]))
                        }
                        (Some(Shape::Disc { .. }), Some((&bx, &by))) => {
                            let mut dx = bx - xi;
                            if periodic {
                                dx -= width * (dx / width).round();
                            }
                            let l = dx.hypot(by - yi).max(1e-300);
                            Some((xi + ri * dx / l, yi + ri * (by - yi) / l))
                        }
                        _ => None,
                    }
                }
            };
            let Some((xe, ye)) = end else { continue };
            let q = |v: f64| v.round() as i64;
            let _ = write!(
                data,
                "{}{},{},{},{},{}",
                if first { "" } else { "," },
                q(xi * sx),
                q(yi * sy),
                q(xe * sx),
                q(ye * sy),
                q(fc * 100.0)
            );
            first = false;
        }
        data.push_str("]}");
    }
    data.push(']');
    let mut curves_js = String::from("[");
    for (n, c) in curves.iter().enumerate() {
        let step = (c.points.len() / 2000).max(1);
        let pts: Vec<String> = c
            .points
            .iter()
            .step_by(step)
            .map(|(t, v)| format!("[{t},{v}]"))
            .collect();
        let _ = write!(
            curves_js,
            "{}{{\"name\":{:?},\"p\":[{}]}}",
            if n > 0 { "," } else { "" },
            c.name,
            pts.join(",")
        );
    }
    curves_js.push(']');
    // each shape in the quantised units: a wall's direction along it, long enough to
    // cross the box; a disc's radius in units of x (the canvas keeps the box's aspect)
    let shapes_js: Vec<String> = shapes
        .iter()
        .map(|s| match s {
            Shape::Wall { normal } => format!(
                "{{\"w\":[{},{}]}}",
                (-normal[1] * 1e6).round(),
                (normal[0] * 1e6 * sy / sx).round()
            ),
            Shape::Segment { vector } => format!(
                "{{\"s\":[{},{}]}}",
                (vector[0] * sx).round(),
                (vector[1] * sy).round()
            ),
            Shape::Disc { radius } => format!("{{\"r\":{}}}", (radius * sx).round()),
        })
        .collect();
    let aspect = top / width;
    TEMPLATE
        .replace("@SHAPES@", &format!("[{}]", shapes_js.join(",")))
        .replace("@DATA@", &data)
        .replace("@CURVES@", &curves_js)
        .replace("@UNIT@", unit)
        .replace("@ASPECT@", &format!("{aspect}"))
}

const TEMPLATE: &str = r##"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>forcechain evolve: frame player</title>
<style>
body{font-family:sans-serif;margin:16px;max-width:1100px}
#network{border:1px solid #999;background:#fff;display:block}
#controls{display:flex;gap:12px;align-items:center;margin:8px 0}
#frame{flex:1}
#curve{width:100%;height:180px;border:1px solid #999;display:block}
</style></head><body>
<h1>Force network in time</h1>
<p>Contacts with f = |F|/⟨|F|⟩ ≥ 0.5 between grain centres (or from a grain's centre to a
boundary), width and colour by f (grey to red at f ≥ 3); walls grey, bodies blue. Drag the slider, or play. Below: @UNIT@ against time, the cursor at the frame shown.</p>
<canvas id="network" aria-label="contact network"></canvas>
<div id="controls"><button id="play" type="button">play</button>
<input id="frame" type="range" min="0" value="0" step="1" aria-label="frame">
<span id="label"></span></div>
<svg id="curve" aria-label="force curve" viewBox="0 0 1000 180" preserveAspectRatio="none"></svg>
<script>
const FRAMES = @DATA@;
const CURVES = @CURVES@;
const SHAPES = @SHAPES@;
const ASPECT = @ASPECT@;
const canvas = document.getElementById("network");
const slider = document.getElementById("frame");
const label = document.getElementById("label");
const svg = document.getElementById("curve");
slider.max = FRAMES.length - 1;
function colour(f) {
  const s = Math.min(f / 3, 1);
  return `rgb(${Math.round(120 + 135 * s)},${Math.round(120 - 100 * s)},${Math.round(120 - 100 * s)})`;
}
function size() {
  // the whole box, at most 60 % of the window's height, so that the controls stay in view
  const w = Math.min(document.body.clientWidth, 0.6 * innerHeight / ASPECT);
  const h = Math.max(50, w * ASPECT);
  canvas.style.width = w + "px";
  canvas.style.height = h + "px";
  canvas.width = w * devicePixelRatio;
  canvas.height = h * devicePixelRatio;
}
const ts = CURVES.flatMap((c) => c.p.map((p) => p[0])).concat(FRAMES.map((f) => f.t));
const t0 = Math.min(...ts), t1 = Math.max(...ts) || 1;
const vs = CURVES.flatMap((c) => c.p.map((p) => p[1]));
const v1 = Math.max(...vs, 1e-30);
const X = (t) => 40 + 950 * (t - t0) / ((t1 - t0) || 1);
const Y = (v) => 170 - 160 * v / v1;
const NS = "http://www.w3.org/2000/svg";
const hues = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
CURVES.forEach((c, k) => {
  const pl = document.createElementNS(NS, "polyline");
  pl.setAttribute("points", c.p.map((p) => `${X(p[0])},${Y(p[1])}`).join(" "));
  pl.setAttribute("fill", "none");
  pl.setAttribute("stroke", hues[k % hues.length]);
  pl.setAttribute("vector-effect", "non-scaling-stroke");
  svg.appendChild(pl);
  const tx = document.createElementNS(NS, "text");
  tx.setAttribute("x", 50 + 150 * k); tx.setAttribute("y", 16);
  tx.setAttribute("font-size", 12); tx.setAttribute("fill", hues[k % hues.length]);
  tx.textContent = c.name;
  svg.appendChild(tx);
});
const cursor = document.createElementNS(NS, "line");
cursor.setAttribute("id", "cursor");
cursor.setAttribute("y1", 0); cursor.setAttribute("y2", 180);
cursor.setAttribute("stroke", "#000"); cursor.setAttribute("vector-effect", "non-scaling-stroke");
svg.appendChild(cursor);
function draw(k) {
  const f = FRAMES[k], g = canvas.getContext("2d");
  g.setTransform(1, 0, 0, 1, 0, 0);
  g.fillStyle = "#fff"; g.fillRect(0, 0, canvas.width, canvas.height);
  const sx = canvas.width / 10000, sy = canvas.height / 10000;
  for (let n = 0; n < f.c.length; n += 5) {
    const fv = f.c[n + 4] / 100;
    g.strokeStyle = colour(fv);
    g.lineWidth = Math.max(0.5, Math.min(fv, 4) * canvas.width / 800);
    g.beginPath();
    g.moveTo(f.c[n] * sx, canvas.height - f.c[n + 1] * sy);
    g.lineTo(f.c[n + 2] * sx, canvas.height - f.c[n + 3] * sy);
    g.stroke();
  }
  // the walls (grey lines) and bodies (blue discs) where this frame has them
  (f.d || []).forEach((v, n) => {
    if (n % 2 || !SHAPES[n / 2]) return;
    const s = SHAPES[n / 2], px = v * sx, py = canvas.height - f.d[n + 1] * sy;
    g.lineWidth = Math.max(1.5, canvas.width / 400);
    if (s.s) {
      g.strokeStyle = "#555";
      g.beginPath();
      g.moveTo(px, py);
      g.lineTo(px + s.s[0] * sx, py - s.s[1] * sy);
      g.stroke();
    } else if (s.w) {
      g.strokeStyle = "#555";
      g.beginPath();
      g.moveTo(px - s.w[0] * sx, py + s.w[1] * sy);
      g.lineTo(px + s.w[0] * sx, py - s.w[1] * sy);
      g.stroke();
    } else {
      g.fillStyle = "rgba(31,119,180,0.35)"; g.strokeStyle = "#1f77b4";
      g.beginPath(); g.arc(px, py, s.r * sx, 0, 2 * Math.PI); g.fill(); g.stroke();
    }
  });
  label.textContent = `frame ${k + 1} of ${FRAMES.length}: t = ${f.t.toPrecision(6)} s, step ${f.step}, ${f.c.length / 5} contacts drawn`;
  cursor.setAttribute("x1", X(f.t)); cursor.setAttribute("x2", X(f.t));
}
let timer = null;
document.getElementById("play").addEventListener("click", (e) => {
  if (timer) { clearInterval(timer); timer = null; e.target.textContent = "play"; return; }
  e.target.textContent = "pause";
  timer = setInterval(() => {
    slider.value = (Number(slider.value) + 1) % FRAMES.length;
    draw(Number(slider.value));
  }, 120);
});
slider.addEventListener("input", () => draw(Number(slider.value)));
window.addEventListener("resize", () => { size(); draw(Number(slider.value)); });
size(); draw(0);
</script></body></html>
"##;

#[cfg(test)]
mod tests {
    use super::*;

    /// Two grains side by side on the floor, the right one touching a disc of radius 1 to
    /// its right: the page carries the disc's shape and centre, and draws the grain–grain,
    /// floor and disc contacts, the disc's from the grain's centre to its contact point.
    #[test]
    fn a_frame_draws_its_drivers_and_their_contacts() {
        let f = FrameData {
            t: 0.0,
            x: vec![1.0, 2.0],
            y: vec![0.5, 0.5],
            radius: vec![0.5, 0.5],
            i: vec![0, 0, 1],
            j: vec![1, -1, -2],
            fn_: vec![1.0, 1.0, 1.0],
            ft: vec![0.0; 3],
            driver_x: vec![3.5],
            driver_y: vec![0.5],
            ..Default::default()
        };
        let html = page(&[f], 10.0, false, &[Shape::Disc { radius: 1.0 }], &[], "x");
        // the box is 2 m high (the disc's top at 1.5 m, times 1.02): 10000/10 per m in x
        assert!(html.contains("const SHAPES = [{\"r\":1000}];"), "shape");
        assert!(html.contains("\"d\":[3500,"), "the disc's centre");
        // the disc contact: from (2, 0.5) to (2.5, 0.5), f = 1 (the one grain–grain contact's)
        let c = html.split("\"c\":[").nth(1).unwrap();
        let c: Vec<&str> = c.split(']').next().unwrap().split(',').collect();
        assert_eq!(c.len(), 15, "three contacts of five numbers");
        assert_eq!((c[10], c[12], c[14]), ("2000", "2500", "100"));
        assert_eq!(c[11], c[13], "the disc contact is horizontal");
    }
}
