//! Line charts in panels: a grid of x–y charts, each with one or more labelled series
//! (lines or markers), linear or logarithmic axes. Used for the time series of `evolve`
//! (per frame, per interval, the drivers' force against displacement, the lifetimes).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plots::safe_range;
use super::FONT;

macro_rules! t {
    ($e:expr) => {
        $e.map_err(|e| e.to_string())?
    };
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A polyline through the points in order.
    Line,
    /// A small circle at each point.
    Dots,
    /// A cross at each point (to mark events on a line drawn by another series).
    Crosses,
}

/// One labelled series of (x, y) points.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label (a legend is drawn when a panel has more than one series).
    pub label: String,
    /// Points; non-finite ones (and, on a log axis, non-positive ones) are skipped.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub mark: Mark,
}

impl Series {
    /// A polyline.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            mark: Mark::Line,
        }
    }
    /// Markers (circles).
    pub fn dots(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            mark: Mark::Dots,
        }
    }
    /// Markers (crosses).
    pub fn crosses(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            mark: Mark::Crosses,
        }
    }
}

/// One chart of a panel figure.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The series, drawn in order with the colours of [`color`].
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

/// The k-th series colour (a qualitative palette that stays distinct in grey print).
pub fn color(k: usize) -> RGBColor {
    const P: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(80, 80, 80),
    ];
    P[k % P.len()]
}

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font())
}

fn keep(p: &(f64, f64), log_x: bool, log_y: bool) -> bool {
    p.0.is_finite() && p.1.is_finite() && (!log_x || p.0 > 0.0) && (!log_y || p.1 > 0.0)
}

/// The axis range of the values `v` (padded by 5 %; on a log axis by a factor 1.2).
fn range(v: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if log {
        // no positive value: a decade to draw the empty axes on
        if !(lo.is_finite() && lo > 0.0) {
            return (1.0, 10.0);
        }
        let hi = if hi > lo { hi } else { lo * 10.0 };
        (lo / 1.2, hi * 1.2)
    } else {
        let (lo, hi) = if lo == hi && lo.is_finite() {
            (
                lo - 0.5 * lo.abs().max(1e-12),
                hi + 0.5 * hi.abs().max(1e-12),
            )
        } else {
            safe_range(lo, hi)
        };
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

/// Draws `panels` in a grid of `cols` columns onto `root`.
pub fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
    cols: usize,
) -> Result<(), String> {
    t!(root.fill(&WHITE));
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((rows, cols));
    for (p, area) in panels.iter().zip(areas.iter()) {
        draw_panel(area, p)?;
    }
    Ok(())
}

macro_rules! chart_body {
    ($chart:expr, $p:expr) => {{
        let chart = &mut $chart;
        t!(chart
            .configure_mesh()
            .x_desc($p.x_label.as_str())
            .y_desc($p.y_label.as_str())
            .label_style(font(12.0))
            .axis_desc_style(font(14.0))
            .draw());
        let mut labelled = false;
        for (k, s) in $p.series.iter().enumerate() {
            let c = color(k);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|q| keep(q, $p.log_x, $p.log_y))
                .collect();
            let anno = match s.mark {
                Mark::Line => t!(chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))),
                Mark::Dots => {
                    t!(chart.draw_series(pts.into_iter().map(|q| Circle::new(q, 3, c.filled()))))
                }
                Mark::Crosses => t!(chart.draw_series(pts.into_iter().map(|q| Cross::new(
                    q,
                    4,
                    c.stroke_width(2)
                )))),
            };
            if !s.label.is_empty() && $p.series.len() > 1 {
                labelled = true;
                anno.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(3))
                });
            }
        }
        if labelled {
            t!(chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(font(12.0))
                .draw());
        }
    }};
}

/// Draws one chart.
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), String> {
    let pts = || {
        p.series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|q| keep(q, p.log_x, p.log_y))
    };
    let xr = range(pts().map(|q| q.0), p.log_x);
    let yr = range(pts().map(|q| q.1), p.log_y);
    let title = if pts().next().is_none() {
        format!("{} (no values)", p.title)
    } else {
        p.title.clone()
    };
    let mut b = ChartBuilder::on(area);
    b.caption(title.as_str(), font(16.0))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64);
    match (p.log_x, p.log_y) {
        (false, false) => {
            let mut c = t!(b.build_cartesian_2d(xr.0..xr.1, yr.0..yr.1));
            chart_body!(c, p);
        }
        (true, false) => {
            let mut c = t!(b.build_cartesian_2d((xr.0..xr.1).log_scale(), yr.0..yr.1));
            chart_body!(c, p);
        }
        (false, true) => {
            let mut c = t!(b.build_cartesian_2d(xr.0..xr.1, (yr.0..yr.1).log_scale()));
            chart_body!(c, p);
        }
        (true, true) => {
            let mut c =
                t!(b.build_cartesian_2d((xr.0..xr.1).log_scale(), (yr.0..yr.1).log_scale()));
            chart_body!(c, p);
        }
    }
    Ok(())
}

/// The complementary cumulative distribution of `v`: (v_k, share of values ≥ v_k),
/// sorted, one point per distinct value.
pub fn ccdf(v: &[f64]) -> Vec<(f64, f64)> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    let n = s.len() as f64;
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (k, &x) in s.iter().enumerate() {
        if out.last().is_some_and(|l| l.0 == x) {
            continue;
        }
        out.push((x, (n - k as f64) / n));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ccdf_of_known_values() {
        let c = ccdf(&[3.0, 1.0, 2.0, 2.0, f64::NAN]);
        assert_eq!(c, vec![(1.0, 1.0), (2.0, 0.75), (3.0, 0.25)]);
        assert!(ccdf(&[]).is_empty());
    }

    #[test]
    fn ranges_are_finite_and_padded() {
        let (lo, hi) = range([1.0, 3.0].into_iter(), false);
        assert!((lo - 0.9).abs() < 1e-12 && (hi - 3.1).abs() < 1e-12);
        let (lo, hi) = range([2.0, 2.0].into_iter(), false);
        assert!(lo < 2.0 && hi > 2.0);
        let (lo, hi) = range(std::iter::empty(), true);
        assert!(lo > 0.0 && hi > lo);
    }
}
