//! A small SVG writer: documents made of [`Axes`] panels with ticks, labels,
//! legends, lines, polylines, filled polygons, markers and text.
//!
//! No fonts or system libraries are needed: text is emitted as SVG `<text>`
//! and rendered by the viewer. Data coordinates are mapped to pixels by each
//! panel; everything a panel draws is clipped to its plotting area.

use std::fmt::Write as _;

/// Stroke/fill style of a drawn element.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// Stroke color (any SVG color, e.g. `"#1f77b4"` or `"none"`).
    pub stroke: String,
    /// Stroke width in pixels.
    pub width: f64,
    /// Dash pattern in pixels (`None` = solid).
    pub dash: Option<(f64, f64)>,
    /// Fill color (`"none"` for no fill).
    pub fill: String,
    /// Fill opacity in `[0, 1]`.
    pub fill_opacity: f64,
}

impl Style {
    /// A solid line of the given color and width.
    #[must_use]
    pub fn line(color: &str, width: f64) -> Self {
        Self {
            stroke: color.to_owned(),
            width,
            dash: None,
            fill: "none".to_owned(),
            fill_opacity: 1.0,
        }
    }

    /// A dashed line of the given color and width.
    #[must_use]
    pub fn dashed(color: &str, width: f64) -> Self {
        Self {
            dash: Some((6.0, 4.0)),
            ..Self::line(color, width)
        }
    }

    /// A filled area without outline.
    #[must_use]
    pub fn filled(color: &str, opacity: f64) -> Self {
        Self {
            stroke: "none".to_owned(),
            width: 0.0,
            dash: None,
            fill: color.to_owned(),
            fill_opacity: opacity,
        }
    }

    fn attrs(&self) -> String {
        let mut s = format!(
            "stroke=\"{}\" stroke-width=\"{:.2}\" fill=\"{}\"",
            esc(&self.stroke),
            self.width,
            esc(&self.fill)
        );
        if self.fill != "none" && self.fill_opacity < 1.0 {
            let _ = write!(s, " fill-opacity=\"{:.3}\"", self.fill_opacity);
        }
        if let Some((a, b)) = self.dash {
            let _ = write!(s, " stroke-dasharray=\"{a:.1},{b:.1}\"");
        }
        s
    }
}

/// Escapes the XML special characters of `s`.
#[must_use]
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An SVG document of fixed pixel size holding panels and free text.
#[derive(Debug, Clone)]
pub struct Document {
    width: f64,
    height: f64,
    body: String,
    clip_id: usize,
}

impl Document {
    /// A white document of `width` x `height` pixels.
    #[must_use]
    pub fn new(width: f64, height: f64) -> Self {
        Self {
            width,
            height,
            body: String::new(),
            clip_id: 0,
        }
    }

    /// Free text at pixel position `(x, y)`; `anchor` is `"start"`, `"middle"`
    /// or `"end"`.
    pub fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, s: &str) {
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"{size:.1}\" text-anchor=\"{anchor}\">{}</text>",
            esc(s)
        );
    }

    /// Adds a finished panel.
    pub fn add(&mut self, axes: Axes) {
        self.clip_id += 1;
        let id = self.clip_id;
        let (px, py, pw, ph) = (axes.px, axes.py, axes.pw, axes.ph);
        let _ = writeln!(
            self.body,
            "<clipPath id=\"clip{id}\"><rect x=\"{px:.1}\" y=\"{py:.1}\" width=\"{pw:.1}\" height=\"{ph:.1}\"/></clipPath>"
        );
        let _ = writeln!(self.body, "<g clip-path=\"url(#clip{id})\">");
        self.body.push_str(&axes.data);
        self.body.push_str("</g>\n");
        self.body.push_str(&axes.frame());
    }

    /// The finished SVG text.
    #[must_use]
    pub fn render(&self) -> String {
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n<rect x=\"0\" y=\"0\" width=\"{w:.0}\" height=\"{h:.0}\" fill=\"white\"/>\n{body}</svg>\n",
            w = self.width,
            h = self.height,
            body = self.body
        )
    }
}

/// One plotting panel: a pixel rectangle, the data ranges it shows, a title,
/// axis labels and a legend.
#[derive(Debug, Clone)]
pub struct Axes {
    px: f64,
    py: f64,
    pw: f64,
    ph: f64,
    x_range: (f64, f64),
    y_range: (f64, f64),
    title: String,
    x_label: String,
    y_label: String,
    data: String,
    legend: Vec<(String, Style)>,
}

impl Axes {
    /// A panel whose plotting area is the pixel rectangle `(x, y, w, h)`
    /// (top-left corner, size), showing `x_range` x `y_range` in data units.
    #[must_use]
    pub fn new(rect: (f64, f64, f64, f64), x_range: (f64, f64), y_range: (f64, f64)) -> Self {
        Self {
            px: rect.0,
            py: rect.1,
            pw: rect.2,
            ph: rect.3,
            x_range,
            y_range,
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            data: String::new(),
            legend: Vec::new(),
        }
    }

    /// Sets the title and the axis labels.
    #[must_use]
    pub fn labels(mut self, title: &str, x_label: &str, y_label: &str) -> Self {
        title.clone_into(&mut self.title);
        x_label.clone_into(&mut self.x_label);
        y_label.clone_into(&mut self.y_label);
        self
    }

    /// Pixel x of data x.
    #[must_use]
    pub fn sx(&self, x: f64) -> f64 {
        self.px + (x - self.x_range.0) / (self.x_range.1 - self.x_range.0) * self.pw
    }

    /// Pixel y of data y (upwards in data is upwards on screen).
    #[must_use]
    pub fn sy(&self, y: f64) -> f64 {
        self.py + self.ph - (y - self.y_range.0) / (self.y_range.1 - self.y_range.0) * self.ph
    }

    /// The data ranges `(x_range, y_range)`.
    #[must_use]
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        (self.x_range, self.y_range)
    }

    fn points(&self, pts: &[(f64, f64)]) -> String {
        let mut s = String::with_capacity(pts.len() * 16);
        for &(x, y) in pts.iter().filter(|(x, y)| x.is_finite() && y.is_finite()) {
            // Keep far-out points finite but bounded so viewers do not choke.
            let (u, v) = (self.sx(x).clamp(-1e5, 1e5), self.sy(y).clamp(-1e5, 1e5));
            let _ = write!(s, "{u:.2},{v:.2} ");
        }
        s
    }

    /// Adds a legend entry drawn with `style`.
    pub fn legend(&mut self, label: &str, style: &Style) {
        self.legend.push((label.to_owned(), style.clone()));
    }

    /// A straight segment between two data points.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), style: &Style) {
        self.polyline(&[a, b], style);
    }

    /// A polyline through data points (non-finite points are skipped).
    pub fn polyline(&mut self, pts: &[(f64, f64)], style: &Style) {
        if pts.len() < 2 {
            return;
        }
        let _ = writeln!(
            self.data,
            "<polyline points=\"{}\" {} stroke-linejoin=\"round\"/>",
            self.points(pts),
            Style {
                fill: "none".to_owned(),
                ..style.clone()
            }
            .attrs()
        );
    }

    /// A closed polygon through data points.
    pub fn polygon(&mut self, pts: &[(f64, f64)], style: &Style) {
        if pts.len() < 3 {
            return;
        }
        let _ = writeln!(
            self.data,
            "<polygon points=\"{}\" {}/>",
            self.points(pts),
            style.attrs()
        );
    }

    /// A filled circle marker of radius `r` pixels at a data point.
    pub fn marker(&mut self, p: (f64, f64), r: f64, color: &str) {
        let _ = writeln!(
            self.data,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{r:.1}\" fill=\"{}\" stroke=\"black\" stroke-width=\"0.8\"/>",
            self.sx(p.0),
            self.sy(p.1),
            esc(color)
        );
    }

    /// An arrow from `a` to `b` (data points) with a small head.
    pub fn arrow(&mut self, a: (f64, f64), b: (f64, f64), style: &Style) {
        let (x0, y0, x1, y1) = (self.sx(a.0), self.sy(a.1), self.sx(b.0), self.sy(b.1));
        let (dx, dy) = (x1 - x0, y1 - y0);
        let len = dx.hypot(dy);
        if !(len.is_finite() && len > 1e-9) {
            return;
        }
        let (ux, uy) = (dx / len, dy / len);
        let head = (0.35 * len).min(5.0);
        let (hx, hy) = (x1 - head * ux, y1 - head * uy);
        let (nx, ny) = (-uy * head * 0.5, ux * head * 0.5);
        let _ = writeln!(
            self.data,
            "<path d=\"M{x0:.2},{y0:.2} L{x1:.2},{y1:.2} M{:.2},{:.2} L{x1:.2},{y1:.2} L{:.2},{:.2}\" {}/>",
            hx + nx,
            hy + ny,
            hx - nx,
            hy - ny,
            style.attrs()
        );
    }

    /// Text at a data point (`anchor` `"start"`, `"middle"`, `"end"`),
    /// offset by `(dx, dy)` pixels.
    pub fn text(&mut self, p: (f64, f64), offset: (f64, f64), size: f64, anchor: &str, s: &str) {
        let _ = writeln!(
            self.data,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{size:.1}\" text-anchor=\"{anchor}\">{}</text>",
            self.sx(p.0) + offset.0,
            self.sy(p.1) + offset.1,
            esc(s)
        );
    }

    /// A horizontal band `y0 <= y <= y1` across the whole x range.
    pub fn hband(&mut self, y0: f64, y1: f64, style: &Style) {
        let (a, b) = self.x_range;
        self.polygon(&[(a, y0), (b, y0), (b, y1), (a, y1)], style);
    }

    /// The frame, ticks, tick labels, grid, axis labels, title and legend.
    fn frame(&self) -> String {
        let mut s = String::new();
        let (px, py, pw, ph) = (self.px, self.py, self.pw, self.ph);
        for t in nice_ticks(self.x_range.0, self.x_range.1, 6) {
            let x = self.sx(t);
            let _ = writeln!(
                s,
                "<line x1=\"{x:.1}\" y1=\"{py:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#dddddd\" stroke-width=\"0.6\"/>\n<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"black\" stroke-width=\"1\"/>\n<text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
                py + ph,
                py + ph,
                py + ph + 5.0,
                py + ph + 17.0,
                fmt_tick(t)
            );
        }
        for t in nice_ticks(self.y_range.0, self.y_range.1, 6) {
            let y = self.sy(t);
            let _ = writeln!(
                s,
                "<line x1=\"{px:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#dddddd\" stroke-width=\"0.6\"/>\n<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{px:.1}\" y2=\"{y:.1}\" stroke=\"black\" stroke-width=\"1\"/>\n<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{}</text>",
                px + pw,
                px - 5.0,
                px - 7.0,
                y + 4.0,
                fmt_tick(t)
            );
        }
        let _ = writeln!(
            s,
            "<rect x=\"{px:.1}\" y=\"{py:.1}\" width=\"{pw:.1}\" height=\"{ph:.1}\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"/>"
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" text-anchor=\"middle\">{}</text>",
            px + pw / 2.0,
            py + ph + 36.0,
            esc(&self.x_label)
        );
        let (lx, ly) = (px - 52.0, py + ph / 2.0);
        let _ = writeln!(
            s,
            "<text x=\"{lx:.1}\" y=\"{ly:.1}\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 {lx:.1} {ly:.1})\">{}</text>",
            esc(&self.y_label)
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"14\" font-weight=\"bold\" text-anchor=\"middle\">{}</text>",
            px + pw / 2.0,
            py - 10.0,
            esc(&self.title)
        );
        if !self.legend.is_empty() {
            let row = 16.0;
            let w = 10.0
                + 34.0
                + self
                    .legend
                    .iter()
                    .map(|(l, _)| l.chars().count())
                    .max()
                    .unwrap_or(0) as f64
                    * 6.3;
            let h = row * self.legend.len() as f64 + 6.0;
            let (x0, y0) = (px + pw - w - 6.0, py + 6.0);
            let _ = writeln!(
                s,
                "<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{w:.1}\" height=\"{h:.1}\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#888888\" stroke-width=\"0.8\"/>"
            );
            for (i, (label, st)) in self.legend.iter().enumerate() {
                let y = y0 + 3.0 + row * (i as f64 + 0.5);
                if st.stroke == "none" {
                    let _ = writeln!(
                        s,
                        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"24\" height=\"10\" {}/>",
                        x0 + 6.0,
                        y - 5.0,
                        st.attrs()
                    );
                } else {
                    let _ = writeln!(
                        s,
                        "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" {}/>",
                        x0 + 6.0,
                        x0 + 30.0,
                        Style {
                            fill: "none".to_owned(),
                            ..st.clone()
                        }
                        .attrs()
                    );
                }
                let _ = writeln!(
                    s,
                    "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>",
                    x0 + 36.0,
                    y + 4.0,
                    esc(label)
                );
            }
        }
        s
    }
}

/// "Nice" tick values (1, 2, 5 times a power of ten) covering `[a, b]`,
/// about `n` of them.
#[must_use]
pub fn nice_ticks(a: f64, b: f64, n: usize) -> Vec<f64> {
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) || n == 0 {
        return Vec::new();
    }
    let raw = span / n as f64;
    let e = raw.log10().floor() as i32;
    let mag = 10f64.powi(e);
    let m = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|m| m * mag >= raw)
        .unwrap_or(10.0);
    let step = m * mag;
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    // k m 10^e computed as (k m) / 10^-e for e < 0 so that ticks are the
    // nearest doubles of their decimal values.
    (first..=last)
        .map(|k| {
            let km = k as f64 * m;
            if e < 0 { km / 10f64.powi(-e) } else { km * mag }
        })
        .collect()
}

fn fmt_tick(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// A minimal well-formedness check of XML text (used by tests and after
/// writing): balanced start/end tags, properly closed comments and
/// declarations, and a single `svg` root. Returns the number of elements.
///
/// # Errors
/// A description of the first structural error found.
pub fn check_well_formed(text: &str) -> Result<usize, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = text;
    let mut count = 0usize;
    let mut roots = 0usize;
    while let Some(i) = rest.find('<') {
        let (between, tail) = rest.split_at(i);
        if between.contains('>') {
            return Err("stray '>' in text".to_owned());
        }
        let end = tail.find('>').ok_or("unterminated tag")?;
        let (tag, after) = tail.split_at(end + 1);
        rest = after;
        let inner = tag.get(1..tag.len() - 1).ok_or("empty tag")?;
        if inner.starts_with('?') || inner.starts_with('!') {
            continue;
        }
        if let Some(name) = inner.strip_prefix('/') {
            let open = stack.pop().ok_or_else(|| format!("unmatched </{name}>"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
            continue;
        }
        let name: String = inner
            .chars()
            .take_while(|c| !c.is_whitespace() && *c != '/')
            .collect();
        if name.is_empty() {
            return Err("tag without name".to_owned());
        }
        if inner.matches('"').count() % 2 != 0 {
            return Err(format!("unbalanced quotes in <{name}>"));
        }
        count += 1;
        if stack.is_empty() {
            roots += 1;
        }
        if !inner.ends_with('/') {
            stack.push(name);
        }
    }
    if let Some(open) = stack.pop() {
        return Err(format!("<{open}> never closed"));
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        let t = nice_ticks(-0.15, 0.15, 6);
        assert_eq!(t, vec![-0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.15]);
    }

    #[test]
    fn rendered_document_is_well_formed_and_escaped() {
        let mut d = Document::new(300.0, 200.0);
        let mut a = Axes::new((60.0, 30.0, 200.0, 120.0), (0.0, 1.0), (-1.0, 1.0)).labels(
            "a < b & c",
            "x",
            "y",
        );
        a.polyline(
            &[(0.0, 0.0), (0.5, 0.5), (1.0, f64::NAN)],
            &Style::dashed("red", 1.0),
        );
        a.polygon(
            &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)],
            &Style::filled("blue", 0.3),
        );
        a.legend("x_g \"quoted\"", &Style::line("red", 1.0));
        d.add(a);
        let s = d.render();
        assert!(s.contains("a &lt; b &amp; c"));
        assert!(check_well_formed(&s).is_ok_and(|n| n > 10));
    }

    #[test]
    fn checker_rejects_broken_xml() {
        assert!(check_well_formed("<svg><g></svg>").is_err());
        assert!(check_well_formed("<svg></svg><svg></svg>").is_err());
        assert!(check_well_formed("<svg><text x=\"1>a</text></svg>").is_err());
    }
}
