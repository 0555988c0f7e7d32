//! Small inline-SVG line plots for the report (the browser renders the text,
//! so no font is embedded), with linear or logarithmic y axes.

use std::fmt::Write as _;

/// One curve: label, colour, points, and optional symmetric error bars.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// CSS colour.
    pub color: String,
    /// (x, y) points; non-finite points are skipped (and y ≤ 0 on a log axis).
    pub points: Vec<(f64, f64)>,
    /// ± error per point (same length as `points`), or empty.
    pub errors: Vec<f64>,
    /// Draw markers (trends) rather than only a line.
    pub markers: bool,
}

/// A plot.
pub struct Plot<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// x-axis label.
    pub xlabel: &'a str,
    /// y-axis label.
    pub ylabel: &'a str,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Curves.
    pub series: Vec<Series>,
}

/// A palette of distinguishable colours, one per μ.
pub fn color(k: usize) -> String {
    const C: [&str; 8] = [
        "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    ];
    C[k % C.len()].to_string()
}

fn nice_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = (hi - lo).max(1e-300);
    let raw = span / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    // integer multiples of the step, so that a tick near zero is exactly zero
    let (k0, k1) = (
        (lo / step).ceil() as i64,
        ((hi + 1e-9 * span) / step).floor() as i64,
    );
    (k0..=k1.max(k0)).map(|k| k as f64 * step).collect()
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// `s` with `&`, `<` and `>` escaped for HTML and SVG text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Plot<'_> {
    /// The plot as an `<svg>` element, `w` × `h` pixels.
    pub fn svg(&self, w: f64, h: f64) -> String {
        let (ml, mr, mt, mb) = (62.0, 12.0, 28.0, 44.0);
        let (pw, ph) = (w - ml - mr, h - mt - mb);
        let ty = |y: f64| if self.log_y { y.log10() } else { y };
        let pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| {
                // the ends of the error bars belong in the range too
                let ends = s.points.iter().zip(&s.errors).flat_map(|(&(x, y), &e)| {
                    let e = if e.is_finite() { e } else { 0.0 };
                    [(x, y - e), (x, y + e)]
                });
                s.points.iter().copied().chain(ends)
            })
            .filter(|&(x, y)| x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0))
            .collect();
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="11">"#
        );
        let _ = write!(
            s,
            r#"<text x="{}" y="16" text-anchor="middle" font-size="13">{}</text>"#,
            w / 2.0,
            esc(self.title)
        );
        if pts.is_empty() {
            s.push_str(r#"<text x="50%" y="50%" text-anchor="middle">no data</text></svg>"#);
            return s;
        }
        let (mut x0, mut x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.0), a.1.max(p.0))
        });
        let (mut y0, mut y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(ty(p.1)), a.1.max(ty(p.1)))
        });
        if x1 <= x0 {
            x0 -= 0.5;
            x1 += 0.5;
        }
        if y1 <= y0 {
            y0 -= 0.5;
            y1 += 0.5;
        }
        if !self.log_y && y0 > 0.0 && y0 < 0.5 * y1 {
            y0 = 0.0;
        }
        let pad = 0.05 * (y1 - y0);
        let (y0, y1) = (y0 - if y0 == 0.0 { 0.0 } else { pad }, y1 + pad);
        let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| mt + ph - (ty(y) - y0) / (y1 - y0) * ph;
        let syt = |t: f64| mt + ph - (t - y0) / (y1 - y0) * ph;
        let _ = write!(
            s,
            r##"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
        );
        for t in nice_ticks(x0, x1, 6) {
            let x = sx(t);
            let _ = write!(
                s,
                r##"<line x1="{x}" y1="{mt}" x2="{x}" y2="{}" stroke="#ddd"/><text x="{x}" y="{}" text-anchor="middle">{}</text>"##,
                mt + ph,
                mt + ph + 14.0,
                fmt_tick(t)
            );
        }
        let yt = if self.log_y {
            (y0.ceil() as i32..=y1.floor() as i32)
                .map(f64::from)
                .collect()
        } else {
            nice_ticks(y0, y1, 5)
        };
        for t in yt {
            let y = syt(t);
            let label = if self.log_y {
                fmt_tick(10f64.powf(t))
            } else {
                fmt_tick(t)
            };
            let _ = write!(
                s,
                r##"<line x1="{ml}" y1="{y}" x2="{}" y2="{y}" stroke="#ddd"/><text x="{}" y="{}" text-anchor="end">{}</text>"##,
                ml + pw,
                ml - 4.0,
                y + 4.0,
                label
            );
        }
        let _ = write!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text><text transform="translate(14 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            h - 8.0,
            esc(self.xlabel),
            mt + ph / 2.0,
            esc(self.ylabel)
        );
        for se in &self.series {
            let ok: Vec<(usize, (f64, f64))> = se
                .points
                .iter()
                .copied()
                .enumerate()
                .filter(|&(_, (x, y))| x.is_finite() && y.is_finite() && (!self.log_y || y > 0.0))
                .collect();
            let path: Vec<String> = ok
                .iter()
                .map(|(_, (x, y))| format!("{:.1},{:.1}", sx(*x), sy(*y)))
                .collect();
            if path.len() > 1 {
                let _ = write!(
                    s,
                    r#"<polyline fill="none" stroke="{}" stroke-width="1.8" points="{}"/>"#,
                    se.color,
                    path.join(" ")
                );
            }
            for (idx, (x, y)) in &ok {
                if se.markers || path.len() == 1 {
                    let _ = write!(
                        s,
                        r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{}"/>"#,
                        sx(*x),
                        sy(*y),
                        se.color
                    );
                }
                if let Some(e) = se.errors.get(*idx).filter(|e| e.is_finite() && **e > 0.0) {
                    let (a, b) = (y - e, y + e);
                    if !self.log_y || a > 0.0 {
                        let (cx, c) = (sx(*x), &se.color);
                        let _ = write!(
                            s,
                            r#"<path class="errbar" fill="none" stroke="{c}" d="M{0:.1},{1:.1}V{2:.1}M{3:.1},{1:.1}H{4:.1}M{3:.1},{2:.1}H{4:.1}"/>"#,
                            cx,
                            sy(a),
                            sy(b),
                            cx - 3.0,
                            cx + 3.0,
                        );
                    }
                }
            }
        }
        // the legend: top right inside the frame, on a white box sized for its longest
        // label (about 0.62 em per character of the 11-px font)
        let chars = self
            .series
            .iter()
            .map(|se| se.label.chars().count())
            .max()
            .unwrap_or(0);
        let lw = (26.0 + 6.8 * chars as f64).min(pw - 8.0);
        let (lx, ly0) = (ml + pw - lw - 4.0, mt + 4.0);
        let _ = write!(
            s,
            r##"<g class="legend"><rect x="{lx:.1}" y="{ly0:.1}" width="{lw:.1}" height="{:.1}" fill="#fff" fill-opacity="0.85" stroke="#ccc"/>"##,
            6.0 + 14.0 * self.series.len() as f64
        );
        for (k, se) in self.series.iter().enumerate() {
            let ly = ly0 + 10.0 + 14.0 * k as f64;
            let _ = write!(
                s,
                r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                lx + 4.0,
                lx + 20.0,
                se.color,
                lx + 24.0,
                ly + 4.0,
                esc(&se.label)
            );
        }
        s.push_str("</g>");
        s.push_str("</svg>");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot(errors: Vec<f64>) -> String {
        Plot {
            title: "t",
            xlabel: "x",
            ylabel: "y",
            log_y: false,
            series: vec![Series {
                label: "s".into(),
                color: color(0),
                points: vec![(0.0, 1.0), (0.75, 2.0)],
                errors,
                markers: true,
            }],
        }
        .svg(330.0, 230.0)
    }

    #[test]
    fn error_bars_are_drawn_inside_the_frame_only_when_given() {
        assert_eq!(plot(vec![]).matches("class=\"errbar\"").count(), 0);
        assert_eq!(plot(vec![0.0, 0.0]).matches("class=\"errbar\"").count(), 0);
        let s = plot(vec![0.5, 1.5]);
        assert_eq!(s.matches("class=\"errbar\"").count(), 2);
        // the frame spans y ∈ [28, 186] (230 − 44); every bar end lies within it
        for bar in s.split("class=\"errbar\"").skip(1) {
            let d = &bar[bar.find(" d=\"M").unwrap() + 5..];
            let d = &d[..d.find('"').unwrap()];
            let (top, bottom) = (d.split(',').nth(1).unwrap(), d.split('V').nth(1).unwrap());
            let top: f64 = top.split('V').next().unwrap().parse().unwrap();
            let bottom: f64 = bottom.split('M').next().unwrap().parse().unwrap();
            assert!(
                (28.0..=186.0).contains(&top) && (28.0..=186.0).contains(&bottom),
                "{d}"
            );
        }
    }
}
