//! SVG figures drawn with plotters (SVG backend): the phase portraits of
//! Figs. 5.5, 5.9 and 5.13 ([`phase`]), the plot of a reduced-model run
//! ([`reduced`]), the plots of a multibody run ([`multibody`]) and the push
//! map ([`push_map`]). Each function returns the SVG text.
//!
//! A [`Panel`] is one chart: axes with labels, and lines, dashed lines,
//! filled polygons, markers, arrows and text in data coordinates, each
//! clipped to the axes' ranges (plotters does not clip), and a legend of
//! the labelled items.

pub mod multibody;
pub mod phase;
pub mod push_map;
pub mod reduced;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::SimError;

/// Colors used throughout.
pub mod color {
    use plotters::style::RGBColor;

    /// gCoM.
    pub const COM: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
    /// xCoM.
    pub const XCOM: RGBColor = RGBColor(0xd6, 0x27, 0x28);
    /// Actual CoP.
    pub const COP: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);
    /// Commanded CoP.
    pub const COP_CMD: RGBColor = RGBColor(0x98, 0xdf, 0x8a);
    /// Dynamic stability region (light blue, as in the chapter).
    pub const REGION: RGBColor = RGBColor(0x9e, 0xca, 0xe1);
    /// Enlarged (LRWP) region.
    pub const REGION_LRWP: RGBColor = RGBColor(0xde, 0xeb, 0xf7);
    /// BoS.
    pub const BOS: RGBColor = RGBColor(0xfd, 0xd0, 0xa2);
    /// Vector field.
    pub const FIELD: RGBColor = RGBColor(0x9a, 0x9a, 0x9a);
    /// Region boundaries.
    pub const BOUNDARY: RGBColor = RGBColor(0x08, 0x51, 0x9c);
    /// Lighter region boundaries.
    pub const BOUNDARY_LIGHT: RGBColor = RGBColor(0x6b, 0xae, 0xd6);
    /// BoS edges.
    pub const EDGE: RGBColor = RGBColor(0xe6, 0x55, 0x0d);
    /// Gray.
    pub const GRAY: RGBColor = RGBColor(0x55, 0x55, 0x55);
    /// Light gray (support polygons).
    pub const LIGHT_GRAY: RGBColor = RGBColor(0xcc, 0xcc, 0xcc);
    /// Series colors (the first eight of matplotlib's default cycle, whose
    /// first three are the gCoM's, the xCoM's and the CoP's).
    pub const SERIES: [RGBColor; 8] = [
        COM,
        XCOM,
        COP,
        RGBColor(0xff, 0x7f, 0x0e),
        RGBColor(0x94, 0x67, 0xbd),
        RGBColor(0x8c, 0x56, 0x4b),
        RGBColor(0xe3, 0x77, 0xc2),
        RGBColor(0x17, 0xbe, 0xcf),
    ];
}

/// A drawing area of an SVG being drawn.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A line style: color, width in pixels, solid or dashed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Color.
    pub color: RGBColor,
    /// Width, in pixels.
    pub width: u32,
    /// Dashed (6 px dashes, 4 px gaps) instead of solid.
    pub dashed: bool,
}

impl Stroke {
    /// A solid line.
    pub fn solid(color: RGBColor, width: u32) -> Self {
        Self {
            color,
            width,
            dashed: false,
        }
    }

    /// A dashed line.
    pub fn dashed(color: RGBColor, width: u32) -> Self {
        Self {
            color,
            width,
            dashed: true,
        }
    }

    fn style(self) -> ShapeStyle {
        self.color.stroke_width(self.width)
    }
}

/// The SVG text of a figure of `size` pixels titled `title`, drawn by
/// `draw` on the area below the title.
///
/// # Errors
/// A drawing error (of `draw` or of plotters).
pub fn svg(
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area<'_>) -> Result<(), SimError>,
) -> Result<String, SimError> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE)?;
        let area = root.titled(title, ("sans-serif", 16))?;
        draw(&area)?;
        root.present()?;
    }
    Ok(text)
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One chart: axes over `x` and `y` ranges and what is drawn on them.
pub struct Panel<'a, 'b> {
    chart: Chart<'a, 'b>,
    x: (f64, f64),
    y: (f64, f64),
    labelled: bool,
}

impl<'a, 'b: 'a> Panel<'a, 'b> {
    /// A chart on `area` titled `title` with axis labels and ranges.
    ///
    /// # Errors
    /// A drawing error.
    pub fn new(
        area: &'a Area<'b>,
        title: &str,
        (x_label, y_label): (&str, &str),
        x: (f64, f64),
        y: (f64, f64),
    ) -> Result<Self, SimError> {
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 14))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 11))
            .light_line_style(WHITE)
            .draw()?;
        Ok(Self {
            chart,
            x,
            y,
            labelled: false,
        })
    }

    /// The x and y ranges.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        (self.x, self.y)
    }

    /// The pixel position of a data point.
    pub fn pixel(&self, p: (f64, f64)) -> (i32, i32) {
        self.chart.backend_coord(&p)
    }

    /// A polyline (clipped to the ranges; non-finite points break it).
    ///
    /// # Errors
    /// A drawing error.
    pub fn line(
        &mut self,
        pts: &[(f64, f64)],
        stroke: Stroke,
        label: Option<&str>,
    ) -> Result<(), SimError> {
        let parts = clip_polyline(pts, self.x, self.y);
        let style = stroke.style();
        let anno = if stroke.dashed {
            self.chart.draw_series(
                parts
                    .into_iter()
                    .map(|p| DashedPathElement::new(p, 6, 4, style)),
            )?
        } else {
            self.chart
                .draw_series(parts.into_iter().map(|p| PathElement::new(p, style)))?
        };
        if let Some(l) = label {
            self.labelled = true;
            anno.label(l).legend(move |(x, y)| {
                let ends = vec![(x, y), (x + 20, y)];
                if stroke.dashed {
                    DashedPathElement::new(ends, 6, 4, stroke.style()).into_dyn()
                } else {
                    PathElement::new(ends, stroke.style()).into_dyn()
                }
            });
        }
        Ok(())
    }

    /// A segment from `a` to `b` (clipped).
    ///
    /// # Errors
    /// A drawing error.
    pub fn segment(
        &mut self,
        a: (f64, f64),
        b: (f64, f64),
        stroke: Stroke,
    ) -> Result<(), SimError> {
        self.line(&[a, b], stroke, None)
    }

    /// A filled polygon (clipped), with an optional outline.
    ///
    /// # Errors
    /// A drawing error.
    pub fn fill(
        &mut self,
        poly: &[(f64, f64)],
        color: RGBColor,
        opacity: f64,
        outline: Option<Stroke>,
        label: Option<&str>,
    ) -> Result<(), SimError> {
        let clipped = clip_polygon(poly, self.x, self.y);
        let fill = color.mix(opacity).filled();
        let anno = self
            .chart
            .draw_series((clipped.len() >= 3).then(|| Polygon::new(clipped.clone(), fill)))?;
        if let Some(l) = label {
            self.labelled = true;
            anno.label(l)
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], fill));
        }
        if let Some(s) = outline
            && clipped.len() >= 3
        {
            let mut ring = clipped;
            ring.push(ring[0]);
            self.line(&ring, s, None)?;
        }
        Ok(())
    }

    /// The horizontal band `lo <= y <= hi` across the x range.
    ///
    /// # Errors
    /// A drawing error.
    pub fn hband(
        &mut self,
        lo: f64,
        hi: f64,
        color: RGBColor,
        opacity: f64,
        label: Option<&str>,
    ) -> Result<(), SimError> {
        let (x0, x1) = self.x;
        self.fill(
            &[(x0, lo), (x1, lo), (x1, hi), (x0, hi)],
            color,
            opacity,
            None,
            label,
        )
    }

    /// A filled circle of radius `r` pixels at `p` (if inside the ranges).
    ///
    /// # Errors
    /// A drawing error.
    pub fn marker(&mut self, p: (f64, f64), r: u32, color: RGBColor) -> Result<(), SimError> {
        if self.inside(p) {
            self.chart
                .draw_series(std::iter::once(Circle::new(p, r, color.filled())))?;
        }
        Ok(())
    }

    /// A segment from `a` to `b` with an arrowhead at `b` (if `b` is inside).
    ///
    /// # Errors
    /// A drawing error.
    pub fn arrow(&mut self, a: (f64, f64), b: (f64, f64), stroke: Stroke) -> Result<(), SimError> {
        self.segment(
            a,
            b,
            Stroke {
                dashed: false,
                ..stroke
            },
        )?;
        if !self.inside(b) {
            return Ok(());
        }
        let (pa, pb) = (self.pixel(a), self.pixel(b));
        let (dx, dy) = (f64::from(pb.0 - pa.0), f64::from(pb.1 - pa.1));
        let len = dx.hypot(dy);
        if len < 1e-9 {
            return Ok(());
        }
        let (ux, uy) = (dx / len, dy / len);
        // Head of 5 px by 5 px for a 1 px line, growing with the width.
        let (l, w) = (4.0 + f64::from(stroke.width), 1.5 + f64::from(stroke.width));
        let corner = |s: f64| {
            (
                (-l * ux + s * w * uy).round() as i32,
                (-l * uy - s * w * ux).round() as i32,
            )
        };
        let head = EmptyElement::at(b)
            + Polygon::new(
                vec![(0, 0), corner(1.0), corner(-1.0)],
                stroke.color.filled(),
            );
        self.chart.draw_series(std::iter::once(head))?;
        Ok(())
    }

    /// Text of `size` pixels at `p` shifted by `offset` pixels.
    ///
    /// # Errors
    /// A drawing error.
    pub fn text(
        &mut self,
        p: (f64, f64),
        offset: (i32, i32),
        size: u32,
        s: &str,
    ) -> Result<(), SimError> {
        if self.inside(p) {
            let t = EmptyElement::at(p) + Text::new(s.to_owned(), offset, ("sans-serif", size));
            self.chart.draw_series(std::iter::once(t))?;
        }
        Ok(())
    }

    /// Draws the legend of the labelled items (upper right).
    ///
    /// # Errors
    /// A drawing error.
    pub fn finish(mut self) -> Result<(), SimError> {
        if self.labelled {
            self.chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .label_font(("sans-serif", 11))
                .draw()?;
        }
        Ok(())
    }

    fn inside(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x.0 && x <= self.x.1 && y >= self.y.0 && y <= self.y.1
    }
}

/// The parts of a polyline inside the rectangle `x` by `y` (Liang-Barsky
/// per segment); non-finite points break the line.
pub fn clip_polyline(pts: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut parts: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let seg = if finite(&a) && finite(&b) {
            clip_segment(a, b, x, y)
        } else {
            None
        };
        match seg {
            Some((p, q)) => {
                if cur.last() != Some(&p) {
                    if cur.len() >= 2 {
                        parts.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(p);
                }
                cur.push(q);
            }
            None => {
                if cur.len() >= 2 {
                    parts.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() >= 2 {
        parts.push(cur);
    }
    parts
}

/// The part of the segment `a`-`b` inside the rectangle (Liang-Barsky).
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// A polygon clipped to the rectangle `x` by `y` (Sutherland-Hodgman).
pub fn clip_polygon(poly: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<(f64, f64)> {
    type Edge = (fn((f64, f64), f64) -> f64, f64);
    // Inside when f(p, c) >= 0.
    let edges: [Edge; 4] = [
        (|p, c| p.0 - c, x.0),
        (|p, c| c - p.0, x.1),
        (|p, c| p.1 - c, y.0),
        (|p, c| c - p.1, y.1),
    ];
    let mut out: Vec<(f64, f64)> = poly
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    for (f, c) in edges {
        let input = std::mem::take(&mut out);
        let n = input.len();
        for i in 0..n {
            let (p, q) = (input[i], input[(i + 1) % n]);
            let (fp, fq) = (f(p, c), f(q, c));
            if fp >= 0.0 {
                out.push(p);
            }
            if (fp >= 0.0) != (fq >= 0.0) {
                let t = fp / (fp - fq);
                out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
            }
        }
    }
    out
}

/// `(lo - pad, hi + pad)` around the finite values of `pts` (`pad` a
/// fraction of their spread); `(v - 1, v + 1)` for one value, `(0, 1)` for
/// none.
pub fn padded_range(pts: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = pts
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if lo.is_finite() && hi > lo {
        let p = pad * (hi - lo);
        (lo - p, hi + p)
    } else if lo.is_finite() {
        (lo - 1.0, lo + 1.0)
    } else {
        (0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polylines_are_clipped_and_broken_at_gaps() {
        let parts = clip_polyline(
            &[
                (-1.0, 0.5),
                (0.5, 0.5),
                (2.0, 0.5),
                (f64::NAN, 0.0),
                (0.2, 0.2),
                (0.4, 0.4),
            ],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        assert_eq!(
            parts,
            vec![
                vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
                vec![(0.2, 0.2), (0.4, 0.4)]
            ]
        );
        assert!(clip_polyline(&[(2.0, 2.0), (3.0, 3.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
    }

    #[test]
    fn polygons_are_clipped_to_the_rectangle() {
        let c = clip_polygon(
            &[(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)],
            (0.0, 1.0),
            (0.0, 1.0),
        );
        let area: f64 = (0..c.len())
            .map(|i| {
                let (p, q) = (c[i], c[(i + 1) % c.len()]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 1.0).abs() < 1e-12, "{c:?}");
    }
}
