//! An SVG backend that writes text as glyph outlines (`<path>`), so that SVG figures look the same
//! on a machine without any font installed. Glyphs come from the bundled DejaVu Sans (crate `dejavu`).

use std::cell::RefCell;
use std::fmt::Write as _;
use std::rc::Rc;

use ab_glyph::{Font, FontRef, OutlineCurve, ScaleFont};
use plotters::backend::SVGBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontTransform,
};

/// Wraps [`SVGBackend`]; text goes to `texts` as outlined paths, to be spliced before `</svg>`.
pub struct OutlineSvg<'a> {
    inner: SVGBackend<'a>,
    texts: Rc<RefCell<String>>,
    font: FontRef<'static>,
}

impl<'a> OutlineSvg<'a> {
    /// Wraps `inner`; outlined text accumulates in `texts`.
    pub fn new(inner: SVGBackend<'a>, texts: Rc<RefCell<String>>, font: FontRef<'static>) -> Self {
        OutlineSvg { inner, texts, font }
    }
}

/// Inserts the outlined text before the closing `</svg>` tag.
pub fn splice(svg: &str, texts: &str) -> String {
    match svg.rfind("</svg>") {
        Some(k) => format!("{}{}{}", &svg[..k], texts, &svg[k..]),
        None => format!("{svg}{texts}"),
    }
}

/// Path data of `text` laid out as plotters' ab_glyph font does (pen from x = 0, baseline at
/// y = size/2, advance plus kerning), and its advance width.
pub fn text_path(
    font: &FontRef<'static>,
    size: f64,
    text: &str,
    ox: f64,
    oy: f64,
) -> (String, f64) {
    let scaled = font.as_scaled(size as f32);
    let (sx, sy) = (
        scaled.h_scale_factor() as f64,
        scaled.v_scale_factor() as f64,
    );
    let mut d = String::new();
    let mut pen = 0.0f64;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id) as f64;
        }
        prev = Some(id);
        if let Some(outline) = font.outline(id) {
            let map = |p: ab_glyph::Point| {
                (
                    ox + pen + p.x as f64 * sx,
                    oy + size / 2.0 - p.y as f64 * sy,
                )
            };
            let mut last: Option<(f64, f64)> = None;
            let mut start: Option<(f64, f64)> = None;
            for curve in &outline.curves {
                let (p0, rest): (ab_glyph::Point, Vec<ab_glyph::Point>) = match curve {
                    OutlineCurve::Line(a, b) => (*a, vec![*b]),
                    OutlineCurve::Quad(a, b, c) => (*a, vec![*b, *c]),
                    OutlineCurve::Cubic(a, b, c, e) => (*a, vec![*b, *c, *e]),
                };
                let q0 = map(p0);
                let joined =
                    last.is_some_and(|l| (l.0 - q0.0).abs() < 1e-6 && (l.1 - q0.1).abs() < 1e-6);
                if !joined {
                    if start.is_some() {
                        d.push('Z');
                    }
                    let _ = write!(d, "M{:.2} {:.2}", q0.0, q0.1);
                    start = Some(q0);
                }
                let pts: Vec<(f64, f64)> = rest.into_iter().map(map).collect();
                match pts.len() {
                    1 => {
                        let _ = write!(d, "L{:.2} {:.2}", pts[0].0, pts[0].1);
                    }
                    2 => {
                        let _ = write!(
                            d,
                            "Q{:.2} {:.2} {:.2} {:.2}",
                            pts[0].0, pts[0].1, pts[1].0, pts[1].1
                        );
                    }
                    _ => {
                        let _ = write!(
                            d,
                            "C{:.2} {:.2} {:.2} {:.2} {:.2} {:.2}",
                            pts[0].0, pts[0].1, pts[1].0, pts[1].1, pts[2].0, pts[2].1
                        );
                    }
                }
                last = pts.last().copied();
            }
            if start.is_some() {
                d.push('Z');
            }
        }
        pen += scaled.h_advance(id) as f64;
    }
    (d, pen)
}

type Err<'a> = DrawingErrorKind<<SVGBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> DrawingBackend for OutlineSvg<'a> {
    type ErrorType = <SVGBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), Err<'a>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), Err<'a>> {
        self.inner.present()
    }
    fn draw_pixel(&mut self, p: BackendCoord, c: BackendColor) -> Result<(), Err<'a>> {
        self.inner.draw_pixel(p, c)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_line(a, b, s)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
        fill: bool,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_rect(a, b, s, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        s: &S,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_path(path, s)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        c: BackendCoord,
        r: u32,
        s: &S,
        fill: bool,
    ) -> Result<(), Err<'a>> {
        self.inner.draw_circle(c, r, s, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        v: I,
        s: &S,
    ) -> Result<(), Err<'a>> {
        self.inner.fill_polygon(v, s)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Err<'a>> {
        self.inner.blit_bitmap(pos, size, src)
    }
    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), Err<'a>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let size = style.size();
        let (_, width) = text_path(&self.font, size, text, 0.0, 0.0);
        let height = size / 1.24;
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Right => -width,
            HPos::Center => -width / 2.0,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0.0,
            VPos::Center => -height / 2.0,
            VPos::Bottom => -height,
        };
        let (d, _) = text_path(&self.font, size, text, dx, dy);
        let rot = match style.transform() {
            FontTransform::None => 0,
            FontTransform::Rotate90 => 90,
            FontTransform::Rotate180 => 180,
            FontTransform::Rotate270 => 270,
        };
        let (r, g, b) = color.rgb;
        let _ = writeln!(
            self.texts.borrow_mut(),
            "<path fill=\"#{r:02X}{g:02X}{b:02X}\" fill-opacity=\"{:.3}\" transform=\"translate({},{}) rotate({rot})\" d=\"{d}\"/>",
            color.alpha,
            pos.0,
            pos.1
        );
        Ok(())
    }
}
