//! Figures (PNG and SVG): the force-chain network in the paper's three classes, stress maps with a
//! colour bar, P(f) with fits (linear and log axes), L(f), θ(f) and the coordination histogram.
//!
//! Text uses DejaVu Sans from the `dejavu` crate: registered with plotters' ab_glyph renderer for
//! PNG and written as glyph outlines in SVG ([`svg_text`]), so nothing depends on system fonts.

pub mod lines;
pub mod network;
pub mod plots;
pub mod svg_text;

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{Analysis, AnalysisError, AnalyzeOptions, FigureInfo, Frame};

/// The font family name under which the bundled font is registered.
pub const FONT: &str = "sans-serif";

/// Light grey of the weak class f ≤ 1.3.
pub const LIGHT_GREY: RGBColor = RGBColor(200, 200, 200);
/// Dark grey of the middle class 1.3 < f ≤ 3.
pub const DARK_GREY: RGBColor = RGBColor(110, 110, 110);
/// Black of the strong class f > 3.
pub const STRONG_BLACK: RGBColor = RGBColor(0, 0, 0);
/// Text colour of the network figure (not black, so that black pixels mean strong contacts only).
pub const NETWORK_TEXT: RGBColor = RGBColor(30, 50, 140);

static FONT_ONCE: Once = Once::new();

/// Registers DejaVu Sans for plotters (idempotent).
pub fn ensure_font() {
    FONT_ONCE.call_once(|| {
        for style in [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ] {
            let _ = plotters::style::register_font(FONT, style, dejavu::sans::regular());
        }
    });
}

fn font_ref() -> ab_glyph::FontRef<'static> {
    ab_glyph::FontRef::try_from_slice(dejavu::sans::regular())
        .expect("the bundled DejaVu Sans parses")
}

/// Pixel size of the pile figures for a frame: `width_px` wide, the pile's aspect ratio below a
/// title band, height clamped to [200, 4000]. Returns (width, height, px per m, margin).
pub fn pile_geometry(
    frame: &Frame,
    width_px: u32,
    extra_w: u32,
    extra_h: u32,
) -> (u32, u32, f64, f64) {
    let margin = 20.0;
    let w = width_px.max(200) as f64;
    let height_m = (frame.y_top() - frame.y_floor()).max(0.0);
    let mut s = (w - 2.0 * margin) / frame.width;
    let mut h = height_m * s + 2.0 * margin + extra_h as f64;
    if h > 4000.0 {
        s = (4000.0 - 2.0 * margin - extra_h as f64) / height_m;
        h = 4000.0;
    }
    if !h.is_finite() || h < 200.0 {
        h = 200.0;
    }
    ((w as u32) + extra_w, h.round() as u32, s, margin)
}

/// The figures that [`crate::write_outputs`] will draw, with their pixel sizes.
pub fn plan(frame: &Frame, opts: &AnalyzeOptions) -> Vec<FigureInfo> {
    if !opts.figures {
        return Vec::new();
    }
    let (nw, nh, _, _) = pile_geometry(frame, opts.figure_width_px, 0, network::TITLE_PX);
    let (sw, sh, _, _) = pile_geometry(
        frame,
        opts.figure_width_px,
        plots::COLORBAR_PX,
        plots::MAP_EXTRA_H,
    );
    let f = |name: &str, d: &str, w: u32, h: u32| FigureInfo {
        name: name.into(),
        description: d.into(),
        width_px: w,
        height_px: h,
    };
    vec![
        f(
            "force_network",
            "contact network, segments between centres: light grey f<=1.3, dark grey 1.3<f<=3, black f>3, width ~ force",
            nw,
            nh,
        ),
        f("stress_grid_pressure", "pressure (sxx+syy)/2 per cell, eq. 8 (N/m)", sw, sh),
        f("stress_cg_pressure", "coarse-grained pressure (N/m)", sw, sh),
        f("stress_cg_sigma_yy", "coarse-grained sigma_yy (N/m)", sw, sh),
        f("stress_cg_deviatoric", "coarse-grained deviatoric stress (N/m)", sw, sh),
        f("pf", "P(f) with fits, linear and log axes", 1400, 600),
        f(
            "pf_layer",
            "P(f) with f normalised by the mean force of its depth layer, with fits",
            1400,
            600,
        ),
        f(
            "pf_weighted",
            "force-weighted p_w(f) = f P(f) with fits, and the paper's fitted curve where mu is 0 or 0.75",
            1400,
            600,
        ),
        f("chain_length", "L(f) = sum |r_ij| per f-bin with fit A exp(-lambda f)", 900, 600),
        f(
            "angle",
            "mean angle to gravity per f-bin, branch vector and force, fits pi/4 + k f; branch count-weighted and free-intercept lines; the paper's 45 -> 26 deg at mu = 0.75",
            900,
            600,
        ),
        f("coordination", "coordination number histogram with and without rattlers", 900, 600),
        f(
            "topology",
            "Betti numbers beta0 (clusters) and beta1 (loops) of the force network's flag complex against the threshold f, and its 0-dimensional persistence diagram",
            1400,
            600,
        ),
    ]
}

/// The two charts of the `topology` figure: the Betti curves, and the clusters' (birth, death).
fn topology_panels(a: &Analysis) -> Vec<lines::Panel> {
    let t = &a.topology;
    let curve = |g: fn(&crate::topology::BettiPoint) -> f64| -> Vec<(f64, f64)> {
        t.betti_curve.iter().map(|p| (p.f, g(p))).collect()
    };
    let finite: Vec<(f64, f64)> = t
        .diagram0
        .iter()
        .filter_map(|p| p.death.map(|d| (p.birth, d)))
        .collect();
    let essential: Vec<(f64, f64)> = t
        .diagram0
        .iter()
        .filter(|p| p.death.is_none())
        .map(|p| (p.birth, 0.0))
        .collect();
    let diagonal = finite.iter().map(|p| p.0).fold(0.0, f64::max);
    vec![
        lines::Panel {
            title: "Betti curves of the flag complex at f_c >= f".into(),
            x_label: "threshold f = |F|/<|F|>".into(),
            y_label: "count".into(),
            series: vec![
                lines::Series::line("beta0 (clusters)", curve(|p| p.beta0 as f64)),
                lines::Series::line("beta1 (loops)", curve(|p| p.beta1 as f64)),
            ],
            ..lines::Panel::default()
        },
        lines::Panel {
            title: "0-dimensional persistence (elder rule)".into(),
            x_label: "birth f".into(),
            y_label: "death f".into(),
            series: vec![
                lines::Series::dots("clusters", finite),
                lines::Series::crosses("essential (drawn at death 0)", essential),
                lines::Series::line("birth = death", vec![(0.0, 0.0), (diagonal, diagonal)]),
            ],
            ..lines::Panel::default()
        },
    ]
}

/// One figure to draw.
pub enum Figure<'a> {
    /// The force network.
    Network(&'a Analysis, &'a Frame),
    /// A stress map: grid pressure (0) or CG pressure (1), CG σ_yy (2), CG deviatoric (3).
    Stress(&'a Analysis, &'a Frame, u8),
    /// P(f) on linear and log axes.
    Pf(&'a Analysis),
    /// The depth-normalised P(f) on linear and log axes.
    PfLayer(&'a Analysis),
    /// The force-weighted p_w(f) on linear and log axes, with the paper's curve where μ is its.
    PfWeighted(&'a Analysis),
    /// L(f).
    ChainLength(&'a Analysis),
    /// θ(f).
    Angle(&'a Analysis),
    /// Coordination histogram.
    Coordination(&'a Analysis),
    /// Line charts in a grid of this many columns ([`lines`]).
    Panels(&'a [lines::Panel], usize),
}

impl Figure<'_> {
    /// Draws onto any plotters backend.
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        match self {
            Figure::Network(a, f) => network::draw_network(root, a, f),
            Figure::Stress(a, f, k) => plots::draw_stress(root, a, f, *k),
            Figure::Pf(a) => plots::draw_pf(root, &a.pf, "f = |F|/<|F|>"),
            Figure::PfLayer(a) => plots::draw_pf(
                root,
                &a.pf_layer.pf,
                &format!(
                    "f = |F|/<|F|> of its {:.0} d depth layer",
                    a.options.pf_layer_d
                ),
            ),
            Figure::PfWeighted(a) => plots::draw_pf_weighted(root, a),
            Figure::ChainLength(a) => plots::draw_chain_length(root, a),
            Figure::Angle(a) => plots::draw_angle(root, a),
            Figure::Coordination(a) => plots::draw_coordination(root, a),
            Figure::Panels(p, cols) => lines::draw_panels(root, p, *cols),
        }
    }
}

/// Draws `fig` as OUT/NAME.png and OUT/NAME.svg of `size` px.
pub fn render(
    fig: &Figure<'_>,
    out: &Path,
    name: &str,
    size: (u32, u32),
) -> Result<Vec<PathBuf>, AnalysisError> {
    ensure_font();
    let png = out.join(format!("{name}.png"));
    let ferr = |file: &Path| {
        let file = file.to_path_buf();
        move |message: String| AnalysisError::Figure {
            file: file.clone(),
            message,
        }
    };
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        fig.draw(&root).map_err(ferr(&png))?;
        root.present()
            .map_err(|e| e.to_string())
            .map_err(ferr(&png))?;
    }
    let svg = out.join(format!("{name}.svg"));
    let mut buf = String::new();
    let texts = Rc::new(RefCell::new(String::new()));
    {
        let backend = svg_text::OutlineSvg::new(
            SVGBackend::with_string(&mut buf, size),
            texts.clone(),
            font_ref(),
        );
        let root = backend.into_drawing_area();
        fig.draw(&root).map_err(ferr(&svg))?;
        root.present()
            .map_err(|e| e.to_string())
            .map_err(ferr(&svg))?;
    }
    let text = svg_text::splice(&buf, &texts.borrow());
    std::fs::write(&svg, text).map_err(|source| AnalysisError::Write {
        file: svg.clone(),
        source,
    })?;
    Ok(vec![png, svg])
}

/// Draws every planned figure of `analysis` into `out`.
pub fn render_all(
    analysis: &Analysis,
    frame: &Frame,
    out: &Path,
) -> Result<Vec<PathBuf>, AnalysisError> {
    let mut files = Vec::new();
    let topology = topology_panels(analysis);
    for info in &analysis.figures {
        let fig = match info.name.as_str() {
            "force_network" => Figure::Network(analysis, frame),
            "stress_grid_pressure" => Figure::Stress(analysis, frame, 0),
            "stress_cg_pressure" => Figure::Stress(analysis, frame, 1),
            "stress_cg_sigma_yy" => Figure::Stress(analysis, frame, 2),
            "stress_cg_deviatoric" => Figure::Stress(analysis, frame, 3),
            "pf" => Figure::Pf(analysis),
            "pf_layer" => Figure::PfLayer(analysis),
            "pf_weighted" => Figure::PfWeighted(analysis),
            "chain_length" => Figure::ChainLength(analysis),
            "angle" => Figure::Angle(analysis),
            "coordination" => Figure::Coordination(analysis),
            "topology" => Figure::Panels(&topology, 2),
            _ => continue,
        };
        files.extend(render(
            &fig,
            out,
            &info.name,
            (info.width_px, info.height_px),
        )?);
    }
    Ok(files)
}

/// Viridis-like colour map of t ∈ [0, 1].
pub fn colormap(t: f64) -> RGBColor {
    const A: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = ((t * 4.0).floor() as usize).min(3);
    let (t0, c0) = A[k];
    let (t1, c1) = A[k + 1];
    let u = (t - t0) / (t1 - t0);
    let c = |i: usize| (c0[i] + u * (c1[i] - c0[i])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}
