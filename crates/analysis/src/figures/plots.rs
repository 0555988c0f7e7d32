//! Charts: stress maps with a colour bar, P(f), L(f), θ(f) and the coordination histogram.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colormap, FONT};
use crate::forces::{mueth, power_exp, radjai};
use crate::{Analysis, Frame};

/// Width of the colour-bar panel of stress maps (px).
pub const COLORBAR_PX: u32 = 250;
/// Extra height of stress maps for the title and x axis (px).
pub const MAP_EXTRA_H: u32 = 170;
/// The smallest text of a stress map (tick labels), in image pixels: large enough to be
/// read when the 1200-px-wide map is shown at half its width, as the paper's report does.
pub const MAP_TEXT_PX: u32 = 28;

macro_rules! t {
    ($e:expr) => {
        $e.map_err(|e| e.to_string())?
    };
}

/// A finite, non-empty axis range: (lo, hi) if both are finite and hi > lo, else (lo, lo + 1)
/// or (0, 1).
pub fn safe_range(lo: f64, hi: f64) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo, lo + 1.0)
    } else {
        (0.0, 1.0)
    }
}

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font())
}

/// A stress map: 0 grid pressure, 1 coarse-grained pressure, 2 coarse-grained σ_yy,
/// 3 coarse-grained deviatoric stress; a colour bar on the right (N/m).
pub fn draw_stress<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: &Analysis,
    frame: &Frame,
    which: u8,
) -> Result<(), String> {
    t!(root.fill(&WHITE));
    let (w, _) = root.dim_in_pixel();
    let (left, right) = root.split_horizontally(w.saturating_sub(COLORBAR_PX));
    // Rectangles (x0, y0, x1, y1, value).
    let mut rects: Vec<(f64, f64, f64, f64, f64)> = Vec::new();
    let title;
    if which == 0 {
        let g = &a.stress.grid;
        title = format!(
            "pressure per {:.3e} m cell (eq. 8), N/m",
            a.stress.cell_size_m
        );
        for c in &g.cells {
            if c.n_contacts > 0 {
                let (x0, y0) = (
                    g.spec.x0 + c.ix as f64 * g.spec.dx,
                    g.spec.y0 + c.iy as f64 * g.spec.dy,
                );
                rects.push((x0, y0, x0 + g.spec.dx, y0 + g.spec.dy, c.pressure));
            }
        }
    } else {
        let cg = &a.cg;
        let sp = &cg.spec;
        title = match which {
            1 => "coarse-grained pressure (sxx+syy)/2, N/m",
            2 => "coarse-grained sigma_yy, N/m",
            _ => "coarse-grained deviatoric stress, N/m",
        }
        .to_string();
        let (ylo, yhi) = (frame.y_floor(), frame.y_top());
        for (k, v) in cg.values.iter().enumerate() {
            let (ix, iy) = (k % sp.nx, k / sp.nx);
            let [cx, cy] = sp.center(ix, iy);
            if cy < ylo || cy > yhi {
                continue;
            }
            let val = match which {
                1 => v.pressure(),
                2 => v.yy,
                _ => v.deviatoric(),
            };
            rects.push((
                cx - sp.dx / 2.0,
                cy - sp.dy / 2.0,
                cx + sp.dx / 2.0,
                cy + sp.dy / 2.0,
                val,
            ));
        }
    }
    let vmin = rects.iter().map(|r| r.4).fold(f64::INFINITY, f64::min);
    let vmax = rects.iter().map(|r| r.4).fold(f64::NEG_INFINITY, f64::max);
    let (vmin, vmax) = if vmin.is_finite() && vmax > vmin {
        (vmin, vmax)
    } else {
        (0.0, 1.0)
    };
    let (ylo, yhi) = safe_range(frame.y_floor(), frame.y_top());
    let (xlo, xhi) = safe_range(0.0, frame.width);
    let text = MAP_TEXT_PX as f64;
    let mut chart = t!(ChartBuilder::on(&left)
        .caption(&title, font(1.3 * text))
        .margin(10)
        .x_label_area_size((2.7 * text) as u32)
        .y_label_area_size((4.6 * text) as u32)
        .build_cartesian_2d(xlo..xhi, ylo..yhi));
    t!(chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(font(text))
        .axis_desc_style(font(1.1 * text))
        .draw());
    t!(chart.draw_series(rects.iter().map(|&(x0, y0, x1, y1, v)| {
        Rectangle::new(
            [(x0, y0), (x1, y1)],
            colormap((v - vmin) / (vmax - vmin)).filled(),
        )
    })));
    let mut bar = t!(ChartBuilder::on(&right)
        .margin_top((3.0 * text) as u32)
        .margin_bottom((3.0 * text) as u32)
        .margin_right(10)
        .y_label_area_size((COLORBAR_PX as f64 - 60.0) as u32)
        .build_cartesian_2d(0.0..1.0, vmin..vmax));
    t!(bar
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .y_label_formatter(&|v| format!("{v:.3e}"))
        .label_style(font(text))
        .draw());
    let n = 100;
    t!(bar.draw_series((0..n).map(|k| {
        let (t0, t1) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        let (v0, v1) = (vmin + t0 * (vmax - vmin), vmin + t1 * (vmax - vmin));
        Rectangle::new([(0.0, v0), (1.0, v1)], colormap(0.5 * (t0 + t1)).filled())
    })));
    Ok(())
}

/// P(f) with its four fits on linear (left) and logarithmic (right) axes; `f_label` names the
/// normalisation on the f axis (the whole-pile mean, or the depth layer's for `pf_layer`).
pub fn draw_pf<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pf: &crate::forces::PfAnalysis,
    f_label: &str,
) -> Result<(), String> {
    let pts: Vec<(f64, f64)> = pf.histogram.iter().map(|b| (b.f_center, b.p)).collect();
    let fmax = pf.histogram.last().map_or(1.0, |b| b.f_hi);
    let mut curves: Vec<Curve> = Vec::new();
    if let Some(f) = &pf.fit_least_squares {
        let (k, al, be) = (f.get("k"), f.get("alpha"), f.get("beta"));
        curves.push((
            "k f^a e^(-bf), least squares".into(),
            RGBColor(200, 30, 30),
            Box::new(move |x| power_exp(x, k, al, be)),
        ));
    }
    if let Some(f) = &pf.fit_mle {
        let (k, al, be) = (f.get("k"), f.get("alpha"), f.get("beta"));
        curves.push((
            "Gamma law, max. likelihood".into(),
            RGBColor(30, 90, 200),
            Box::new(move |x| power_exp(x, k, al, be)),
        ));
    }
    if let Some(f) = &pf.fit_radjai {
        let (k, al, be) = (f.get("k"), f.get("alpha"), f.get("beta"));
        curves.push((
            "Radjai 1996".into(),
            RGBColor(30, 150, 60),
            Box::new(move |x| radjai(x, k, al, be)),
        ));
    }
    if let Some(f) = &pf.fit_mueth {
        let (aa, b, be) = (f.get("a"), f.get("b"), f.get("beta"));
        curves.push((
            "Mueth 1998".into(),
            RGBColor(200, 120, 0),
            Box::new(move |x| mueth(x, aa, b, be)),
        ));
    }
    draw_density(root, "P(f)", f_label, &pts, fmax, &curves)
}

/// A fitted curve on a density figure: legend, colour, the curve.
pub type Curve = (String, RGBColor, Box<dyn Fn(f64) -> f64>);

/// A binned density `pts` (f, p) on [0, fmax] with `curves`, on linear (left) and logarithmic
/// (right) axes; `name` labels the density ("P(f)").
pub fn draw_density<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    name: &str,
    f_label: &str,
    pts: &[(f64, f64)],
    fmax: f64,
    curves: &[Curve],
) -> Result<(), String> {
    t!(root.fill(&WHITE));
    let (w, _) = root.dim_in_pixel();
    let (l, r) = root.split_horizontally(w / 2);
    let pmax = pts.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-6);
    let pmin = pts
        .iter()
        .map(|p| p.1)
        .filter(|p| *p > 0.0)
        .fold(f64::INFINITY, f64::min);
    let pmin = if pmin.is_finite() {
        pmin / 3.0
    } else {
        pmax / 1000.0
    };
    let fmax = safe_range(0.0, fmax).1;
    let xs: Vec<f64> = (1..=400).map(|k| k as f64 * fmax / 400.0).collect();
    {
        let mut chart = t!(ChartBuilder::on(&l)
            .caption(format!("{name}, linear axes"), font(18.0))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..fmax, 0.0..pmax * 1.15));
        t!(chart
            .configure_mesh()
            .x_desc(f_label)
            .y_desc(name)
            .label_style(font(12.0))
            .axis_desc_style(font(14.0))
            .draw());
        t!(chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, BLACK.filled())))
            .map(|s| s.label("histogram").legend(|(x, y)| Circle::new(
                (x + 10, y),
                3,
                BLACK.filled()
            ))));
        for (label, color, c) in curves {
            let color = *color;
            let line: Vec<(f64, f64)> = xs
                .iter()
                .map(|&x| (x, c(x)))
                .filter(|p| p.1.is_finite() && p.1 <= pmax * 1.15)
                .collect();
            t!(chart
                .draw_series(LineSeries::new(line, color.stroke_width(2)))
                .map(|s| s
                    .label(label.as_str())
                    .legend(move |(x, y)| PathElement::new(
                        vec![(x, y), (x + 20, y)],
                        color.stroke_width(2)
                    ))));
        }
        t!(chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(font(12.0))
            .draw());
    }
    {
        let mut chart = t!(ChartBuilder::on(&r)
            .caption(format!("{name}, logarithmic axis"), font(18.0))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..fmax, (pmin..pmax * 3.0).log_scale()));
        t!(chart
            .configure_mesh()
            .x_desc(f_label)
            .y_desc(name)
            .label_style(font(12.0))
            .axis_desc_style(font(14.0))
            .draw());
        t!(
            chart.draw_series(pts.iter().filter(|p| p.1 > 0.0).map(|&p| Circle::new(
                p,
                3,
                BLACK.filled()
            )))
        );
        for (_, color, c) in curves {
            let line: Vec<(f64, f64)> = xs
                .iter()
                .map(|&x| (x, c(x)))
                .filter(|p| p.1.is_finite() && p.1 >= pmin && p.1 <= pmax * 3.0)
                .collect();
            t!(chart.draw_series(LineSeries::new(line, color.stroke_width(2))));
        }
    }
    Ok(())
}

/// The force-weighted p_w(f) with its least-squares and maximum-likelihood curves, and the
/// paper's fitted curve when the pile's μ is one of the paper's (0 or 0.75).
pub fn draw_pf_weighted<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: &Analysis,
) -> Result<(), String> {
    let pw = &a.pf_weighted;
    let pts: Vec<(f64, f64)> = pw.histogram.iter().map(|b| (b.f_center, b.p)).collect();
    let fmax = pw.histogram.last().map_or(1.0, |b| b.f_hi);
    let mut curves: Vec<Curve> = Vec::new();
    for (fit, label, color) in [
        (
            &pw.fit_least_squares,
            "k f^a e^(-bf), least squares",
            RGBColor(200, 30, 30),
        ),
        (
            &pw.fit_mle,
            "size-biased Gamma law, max. likelihood",
            RGBColor(30, 90, 200),
        ),
    ] {
        if let Some(f) = fit {
            let (k, al, be) = (f.get("k"), f.get("alpha"), f.get("beta"));
            curves.push((
                label.into(),
                color,
                Box::new(move |x| power_exp(x, k, al, be)),
            ));
        }
    }
    if let Some(mu) = a.options.friction {
        if let Some((k, al, be)) = crate::pf_weighted::paper_fit(mu) {
            curves.push((
                format!("paper's fit (Sun & Wang 2008), mu = {mu}"),
                RGBColor(90, 90, 90),
                Box::new(move |x| power_exp(x, k, al, be)),
            ));
        }
    }
    draw_density(
        root,
        "p_w(f) = f P(f)",
        "f = |F|/<|F|>",
        &pts,
        fmax,
        &curves,
    )
}

/// L(f) with its fit A e^{−λf}.
pub fn draw_chain_length<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: &Analysis,
) -> Result<(), String> {
    t!(root.fill(&WHITE));
    let cl = &a.chain_length;
    let pts: Vec<(f64, f64)> = cl
        .bins
        .iter()
        .map(|b| (b.f_center, b.sum_length_m))
        .collect();
    let fmax = safe_range(0.0, cl.bins.last().map_or(1.0, |b| b.f_hi)).1;
    let ymax = pts.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-12);
    let mut chart = t!(ChartBuilder::on(root)
        .caption("chain length L(f) = sum |r_ij| per f-bin", font(18.0))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..fmax, 0.0..ymax * 1.15));
    t!(chart
        .configure_mesh()
        .x_desc("f = |F|/<|F|>")
        .y_desc("L (m)")
        .y_label_formatter(&|v| format!("{v:.2e}"))
        .label_style(font(12.0))
        .axis_desc_style(font(14.0))
        .draw());
    t!(chart
        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, BLACK.filled())))
        .map(|s| s.label("L per bin").legend(|(x, y)| Circle::new(
            (x + 10, y),
            4,
            BLACK.filled()
        ))));
    if let Some(fit) = &cl.fit {
        let (aa, lam) = (fit.get("A"), fit.get("lambda"));
        let line: Vec<(f64, f64)> = (0..=300)
            .map(|k| k as f64 * fmax / 300.0)
            .map(|x| (x, aa * (-lam * x).exp()))
            .filter(|p| p.1.is_finite() && p.1 <= ymax * 1.15)
            .collect();
        let label = format!("A exp(-lambda f), lambda = {lam:.3}");
        t!(chart
            .draw_series(LineSeries::new(line, RED.stroke_width(2)))
            .map(|s| s.label(label).legend(|(x, y)| PathElement::new(
                vec![(x, y), (x + 20, y)],
                RED.stroke_width(2)
            ))));
    }
    t!(chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(font(12.0))
        .draw());
    Ok(())
}

type AngleChart<'a, 'b, DB> = ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// Draws θ = θ₀ + k f (degrees) over [0, fmax] with a legend entry.
fn draw_theta_line<DB: DrawingBackend>(
    chart: &mut AngleChart<'_, '_, DB>,
    fmax: f64,
    (theta0, k): (f64, f64),
    (color, width): (RGBColor, u32),
    label: String,
) -> Result<(), String> {
    let line: Vec<(f64, f64)> = (0..=100)
        .map(|i| i as f64 * fmax / 100.0)
        .map(|x| (x, theta0 + k * x))
        .filter(|p| (0.0..=90.0).contains(&p.1))
        .collect();
    t!(chart
        .draw_series(LineSeries::new(line, color.stroke_width(width)))
        .map(|s| s.label(label).legend(move |(x, y)| PathElement::new(
            vec![(x, y), (x + 20, y)],
            color.stroke_width(width)
        ))));
    Ok(())
}

/// θ(f) for the branch vector and the force with the fits θ = π/4 + k f; for the branch vector
/// also the count-weighted and free-intercept lines, and at μ = 0.75 the paper's 45° → 26° over
/// f ∈ [0, 8].
pub fn draw_angle<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: &Analysis,
) -> Result<(), String> {
    t!(root.fill(&WHITE));
    let fmax = safe_range(0.0, a.angle.branch.bins.last().map_or(1.0, |b| b.f_hi)).1;
    let mut chart = t!(ChartBuilder::on(root)
        .caption("mean angle to gravity per f-bin", font(18.0))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..fmax, 0.0..90.0));
    t!(chart
        .configure_mesh()
        .x_desc("f = |F|/<|F|>")
        .y_desc("theta (deg)")
        .label_style(font(12.0))
        .axis_desc_style(font(14.0))
        .draw());
    // Branch vector: large blue discs; force: small red discs on top (both visible when equal).
    for (curve, color, size) in [
        (&a.angle.branch, RGBColor(30, 90, 200), 6),
        (&a.angle.force, RGBColor(200, 30, 30), 3),
    ] {
        let pts: Vec<(f64, f64)> = curve
            .bins
            .iter()
            .filter_map(|b| b.mean_theta_deg.map(|t| (b.f_center, t)))
            .collect();
        let name = curve.direction.clone();
        t!(chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, size, color.filled())))
            .map(|s| s.label(name).legend(move |(x, y)| Circle::new(
                (x + 10, y),
                4,
                color.filled()
            ))));
        if let Some(k) = curve.fit_k_deg {
            let label = format!("45 deg + k f, k = {k:.2} deg");
            draw_theta_line(&mut chart, fmax, (45.0, k), (color, 2), label)?;
        }
    }
    let fits = &a.angle.branch.fits;
    for (fit, name, color) in [
        (
            &fits.count_weighted,
            "branch, count-weighted",
            RGBColor(120, 170, 240),
        ),
        (
            &fits.free_intercept,
            "branch, free intercept",
            RGBColor(20, 40, 110),
        ),
    ] {
        if let Some(f) = fit {
            let label = format!(
                "{name}: {:.1} -> {:.1} deg at f = 8",
                f.theta_at_0_deg, f.theta_at_8_deg
            );
            draw_theta_line(
                &mut chart,
                fmax,
                (f.theta0_deg, f.k_deg_per_f),
                (color, 1),
                label,
            )?;
        }
    }
    if a.options.friction.is_some_and(|m| (m - 0.75).abs() < 1e-9) {
        let k = (26.0 - 45.0) / crate::angle_fits::THETA_END_F;
        let label = "paper (Sun & Wang 2008), mu = 0.75: 45 -> 26 deg over f in [0, 8]".to_string();
        draw_theta_line(
            &mut chart,
            fmax.min(8.0),
            (45.0, k),
            (RGBColor(90, 90, 90), 2),
            label,
        )?;
    }
    t!(chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(font(12.0))
        .draw());
    Ok(())
}

/// Coordination histogram with and without rattlers.
pub fn draw_coordination<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: &Analysis,
) -> Result<(), String> {
    t!(root.fill(&WHITE));
    let c = &a.coordination;
    let zmax = c
        .histogram
        .len()
        .max(c.histogram_without_rattlers.len())
        .max(1) as f64;
    let fmax = c
        .histogram
        .iter()
        .chain(&c.histogram_without_rattlers)
        .map(|b| b.fraction)
        .fold(0.0, f64::max)
        .max(1e-6);
    let title = format!(
        "coordination: mean {:.2} (without rattlers {:.2}), rattlers {:.1} %",
        c.mean,
        c.mean_without_rattlers,
        100.0 * c.rattler_fraction
    );
    let mut chart = t!(ChartBuilder::on(root)
        .caption(&title, font(18.0))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..zmax - 0.5, 0.0..fmax * 1.15));
    t!(chart
        .configure_mesh()
        .x_desc("contacts per grain z")
        .y_desc("fraction of grains")
        .label_style(font(12.0))
        .axis_desc_style(font(14.0))
        .draw());
    let all = RGBColor(120, 120, 200);
    let kept = RGBColor(220, 120, 60);
    t!(chart
        .draw_series(c.histogram.iter().map(|b| {
            let z = b.z as f64;
            Rectangle::new([(z - 0.4, 0.0), (z, b.fraction)], all.filled())
        }))
        .map(|s| s
            .label("all grains")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], all.filled()))));
    t!(chart
        .draw_series(c.histogram_without_rattlers.iter().map(|b| {
            let z = b.z as f64;
            Rectangle::new([(z, 0.0), (z + 0.4, b.fraction)], kept.filled())
        }))
        .map(|s| s
            .label("without rattlers")
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], kept.filled()))));
    t!(chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(font(12.0))
        .draw());
    Ok(())
}
