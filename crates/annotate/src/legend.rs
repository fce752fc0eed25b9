//! The colour legend: a vertical bar at the right edge, vertically centred, with the value
//! column's name above it, value ticks on its right and contour marks on its left. A long
//! name goes on two lines of at most a quarter of the image's width (broken evenly at a space,
//! the second cut if it must), so that the panel, which the default framing keeps free, does
//! not push the data aside.
//!
//! The bar shows each band twice, side by side: the left half in the band's colour at full
//! strength (so the hue is readable where the band is faint), the right half in that colour at
//! the band's opacity over a dark checkerboard (so the eye sees where the cloud is dense and
//! where it is see-through). Values outside every band show the bare checkerboard on both
//! halves: the cloud is transparent there. A contour value is a line across the bar in the
//! contour's colour, with a pointer and its value on the left.
//!
//! The description ([`Legend`]) is independent of the renderer: colours are linear RGB
//! (`0..1`, as the renderer's bands), opacities `0..1`, both linear across a band in the
//! legend's [`Scale`] coordinate (in `log10 v` on a log legend: a renderer that maps values on
//! a log scale builds its bands in that coordinate, and the bar shows them evenly). [`Legend::from_transfer`] derives one
//! from a [`TransferFunction`]: a band's colour is the colour a thick slab of it tends to,
//! `C/σ` (DESIGN.md: `I = (C/σ)(1 − T)`), and its opacity is its density relative to the
//! densest band value, `ρ/ρ_max`.

use tetcloud_render::{ColorMode, TransferFunction};

use crate::canvas::{Layer, Lin, Rect};
use crate::text::Text;
use crate::ticks::{format_value, Scale, ValueAxis};
use crate::{label_color, Ctx, LabelKind, LegendBar};

/// One band of the legend: values `[lo, hi)` with colour and opacity linear between the ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegendBand {
    /// Lower value.
    pub lo: f64,
    /// Upper value.
    pub hi: f64,
    /// Linear-RGB colour at `lo`.
    pub color_lo: [f64; 3],
    /// Linear-RGB colour at `hi`.
    pub color_hi: [f64; 3],
    /// Opacity `0..1` at `lo`.
    pub opacity_lo: f64,
    /// Opacity `0..1` at `hi`.
    pub opacity_hi: f64,
}

impl LegendBand {
    /// An opaque band of one colour.
    ///
    /// ```
    /// use tetcloud_annotate::LegendBand;
    /// let b = LegendBand::new(0.0, 1.0, [1.0, 0.5, 0.2]).with_opacity(0.0, 1.0);
    /// assert_eq!(b.color_hi, [1.0, 0.5, 0.2]);
    /// assert_eq!(b.opacity_lo, 0.0);
    /// ```
    #[must_use]
    pub fn new(lo: f64, hi: f64, color: [f64; 3]) -> Self {
        Self {
            lo,
            hi,
            color_lo: color,
            color_hi: color,
            opacity_lo: 1.0,
            opacity_hi: 1.0,
        }
    }

    /// With a different colour at `hi`.
    #[must_use]
    pub fn with_color_hi(mut self, color: [f64; 3]) -> Self {
        self.color_hi = color;
        self
    }

    /// With opacities at `lo` and `hi`.
    #[must_use]
    pub fn with_opacity(mut self, lo: f64, hi: f64) -> Self {
        self.opacity_lo = lo;
        self.opacity_hi = hi;
        self
    }

    /// Finite, ordered, clamped; `None` for NaN bounds or an empty range.
    fn sanitized(&self) -> Option<Self> {
        if !self.lo.is_finite() || !self.hi.is_finite() || self.lo == self.hi {
            return None;
        }
        let op = |x: f64| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
        let mut b = Self {
            opacity_lo: op(self.opacity_lo),
            opacity_hi: op(self.opacity_hi),
            ..*self
        };
        if b.lo > b.hi {
            std::mem::swap(&mut b.lo, &mut b.hi);
            std::mem::swap(&mut b.color_lo, &mut b.color_hi);
            std::mem::swap(&mut b.opacity_lo, &mut b.opacity_hi);
        }
        Some(b)
    }

    /// Colour and opacity at `v` (inside the band), linear in the axis's coordinate.
    fn at(&self, v: f64, axis: &ValueAxis) -> (Lin, f32) {
        let (a, b) = (axis.forward(self.lo), axis.forward(self.hi));
        let t = if b > a {
            (axis.forward(v) - a) / (b - a)
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        let t = if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, 1.0) as f32
        };
        let c = Lin::from_f64(self.color_lo).mix(Lin::from_f64(self.color_hi), t);
        let o = self.opacity_lo as f32 + (self.opacity_hi - self.opacity_lo) as f32 * t;
        (c, o)
    }
}

/// A contour value marked on the legend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegendContour {
    /// The isovalue.
    pub value: f64,
    /// Its linear-RGB colour.
    pub color: [f64; 3],
}

/// A colour legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Legend {
    /// The title: the value column's name.
    pub title: String,
    /// How values map along the bar.
    pub scale: Scale,
    /// The value range the bar spans; `None`: from the lowest to the highest band bound or
    /// contour value.
    pub range: Option<[f64; 2]>,
    /// The bands, in any order.
    pub bands: Vec<LegendBand>,
    /// Contour values.
    pub contours: Vec<LegendContour>,
}

impl Legend {
    /// An empty legend titled `title`.
    #[must_use]
    pub fn new(title: impl Into<String>, scale: Scale) -> Self {
        Self {
            title: title.into(),
            scale,
            range: None,
            bands: Vec::new(),
            contours: Vec::new(),
        }
    }

    /// With one more band.
    #[must_use]
    pub fn with_band(mut self, band: LegendBand) -> Self {
        self.bands.push(band);
        self
    }

    /// With one more contour value.
    #[must_use]
    pub fn with_contour(mut self, value: f64, color: [f64; 3]) -> Self {
        self.contours.push(LegendContour { value, color });
        self
    }

    /// With the bar spanning `[lo, hi]` (say, the data's whole value range, so values below the
    /// first band show as transparent).
    #[must_use]
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some([lo, hi]);
        self
    }

    /// The legend of a transfer function's bands: colour `C/σ` (the colour a thick slab tends
    /// to; the band's `color_hi` at `f_hi` in mixture mode), opacity `ρ/ρ_max` (density
    /// relative to the densest band value).
    ///
    /// ```
    /// use tetcloud_annotate::{Legend, Scale};
    /// use tetcloud_render::{Band, ColorMode, TransferFunction};
    /// let tf = TransferFunction::new(
    ///     vec![Band::new([0.2, 0.6], [1.0, 0.5, 0.2], [0.0, 2.0])], 4.0, ColorMode::Constant,
    /// ).unwrap();
    /// let legend = Legend::from_transfer("density", &tf, Scale::Linear);
    /// assert_eq!(legend.bands[0].opacity_hi, 1.0);
    /// assert_eq!(legend.bands[0].color_hi, [1.0, 0.5, 0.2]);
    /// ```
    #[must_use]
    pub fn from_transfer(title: impl Into<String>, tf: &TransferFunction, scale: Scale) -> Self {
        let rho_max = tf
            .bands()
            .iter()
            .flat_map(|b| b.density)
            .fold(0.0f64, f64::max);
        let bands = tf
            .bands()
            .iter()
            .map(|b| {
                let sigma = b.sigma.unwrap_or([1.0; 3]);
                let limit = |c: [f64; 3]| -> [f64; 3] {
                    std::array::from_fn(|k| {
                        if sigma[k] > 0.0 {
                            c[k] / sigma[k]
                        } else {
                            c[k]
                        }
                    })
                };
                let hi = match tf.mode() {
                    ColorMode::Mixture => b.color_hi.unwrap_or(b.color),
                    ColorMode::Constant => b.color,
                };
                let op = |rho: f64| if rho_max > 0.0 { rho / rho_max } else { 0.0 };
                LegendBand {
                    lo: b.range[0],
                    hi: b.range[1],
                    color_lo: limit(b.color),
                    color_hi: limit(hi),
                    opacity_lo: op(b.density[0]),
                    opacity_hi: op(b.density[1]),
                }
            })
            .collect();
        Self {
            title: title.into(),
            scale,
            range: None,
            bands,
            contours: Vec::new(),
        }
    }

    /// The value range the bar spans: `range` if finite, else the bands' and contours'
    /// extent; `None` when there is nothing finite to show.
    #[must_use]
    pub fn value_range(&self) -> Option<[f64; 2]> {
        if let Some([a, b]) = self.range {
            if a.is_finite() && b.is_finite() {
                return Some([a.min(b), a.max(b)]);
            }
        }
        let values = self
            .bands
            .iter()
            .filter_map(LegendBand::sanitized)
            .flat_map(|b| [b.lo, b.hi])
            .chain(self.contours.iter().map(|c| c.value))
            .filter(|v| v.is_finite());
        values.fold(None, |acc, v| match acc {
            None => Some([v, v]),
            Some([a, b]) => Some([a.min(v), b.max(v)]),
        })
    }
}

/// The colour and opacity the legend shows at `v`, if a band holds it.
fn sample(bands: &[LegendBand], v: f64, axis: &ValueAxis) -> Option<(Lin, f32)> {
    bands
        .iter()
        .find(|b| b.lo <= v && v < b.hi)
        .or_else(|| bands.iter().find(|b| v == b.hi))
        .map(|b| b.at(v, axis))
}

/// A label placed by the layout: text and the top-left of its ink.
struct Placed {
    text: Text,
    x: f64,
    y: f64,
}

impl Placed {
    fn rect(&self) -> Rect {
        self.text.placed(self.x, self.y)
    }
}

/// Where everything of the legend goes, decided before anything is drawn (so the box edges
/// can keep out of its panel).
pub(crate) struct Layout {
    bar: LegendBar,
    /// Tick rows (pixel-centre `y`) with their labels.
    ticks: Vec<(f64, Placed)>,
    /// Contours with their rows and labels (`None`: no room for the label).
    contours: Vec<(LegendContour, f64, Option<Placed>)>,
    /// The title's lines, top first (none when there is no title).
    title: Vec<Placed>,
    tick: f64,
    /// The panel behind it all.
    panel: Rect,
}

impl Layout {
    /// The legend's backing panel: what it covers and reserves.
    pub(crate) fn panel(&self) -> Rect {
        self.panel
    }
}

/// Draws the legend laid out by [`layout`] and reserves its panel.
pub(crate) fn draw(cx: &mut Ctx<'_>, legend: &Legend, layout: &Layout) {
    let m = cx.m;
    let (w, h) = (cx.canvas.width(), cx.canvas.height());
    // A soft dark panel behind it all: the legend reads the same over cloud and background.
    let panel_rect = layout.panel;
    let mut panel = Layer::new(panel_rect, w, h);
    panel.fill_rounded_rect(panel_rect, m.u(5.0));
    cx.canvas.composite(&panel, Lin::BLACK, 0.45);
    let bands: Vec<LegendBand> = legend
        .bands
        .iter()
        .filter_map(LegendBand::sanitized)
        .collect();
    draw_bar(cx, &bands, &layout.bar);
    let style = m.text_style(label_color(), m.px);
    let bar = layout.bar.rect;
    let mut marks = Layer::new(bar.grown(layout.tick + 2.0), w, h);
    for (y, p) in &layout.ticks {
        marks.stroke(
            [bar.x1 + 0.5, *y],
            [bar.x1 + layout.tick, *y],
            m.stroke(1.3, 1.0),
            None,
        );
        cx.put_label(&p.text, p.x, p.y, LabelKind::LegendTick, &style);
    }
    cx.canvas.composite(&marks.dilated(1.2), Lin::BLACK, 0.7);
    cx.canvas.composite(&marks, label_color(), 1.0);
    for (c, y, label) in &layout.contours {
        draw_contour_mark(cx, &layout.bar, c, *y);
        if let Some(p) = label {
            cx.put_label(&p.text, p.x, p.y, LabelKind::ContourValue, &style);
        }
    }
    for p in &layout.title {
        let style = m.text_style(label_color(), p.text.px());
        cx.put_label(&p.text, p.x, p.y, LabelKind::LegendTitle, &style);
    }
    cx.occupied.take(panel_rect);
    cx.drawn.legend_bar = Some(layout.bar);
    cx.drawn.legend_panel = Some(panel_rect);
}

/// The legend's geometry: bar at the right edge, vertically centred with its title; as many
/// ticks as fit at 2.6 label heights apart; `None` when the image is too small for it.
pub(crate) fn layout(cx: &Ctx<'_>, legend: &Legend) -> Option<Layout> {
    let [lo, hi] = legend.value_range()?;
    let axis = ValueAxis::new(legend.scale, lo, hi)?;
    let m = cx.m;
    let (w, h) = (f64::from(cx.canvas.width()), f64::from(cx.canvas.height()));
    let px = m.px;
    let line = f64::from(px);
    let margin = m.u(16.0).round();
    let bar_w = m.u(16.0).round();
    let tick = m.u(5.0).round();
    let gap = m.u(5.0).round();
    let title_px = px * 1.1;
    let title_gap = m.u(10.0).round();
    let bar_h = (0.46 * h)
        .round()
        .min(h - 2.0 * margin - 3.0 * line)
        .floor();
    if bar_h < 4.0 * line {
        return None;
    }
    let max_ticks = ((bar_h / (2.6 * line)).floor() as usize + 1).clamp(2, 11);
    let ticks = axis.ticks(max_ticks);
    let texts: Vec<Text> = ticks.labels.iter().map(|s| Text::new(s, px)).collect();
    let label_w = texts.iter().map(Text::width).fold(0.0, f64::max);
    if bar_w + tick + gap + label_w > 0.4 * w {
        return None;
    }
    let bar_x1 = (w - margin - label_w - gap - tick).round();
    let bar_x0 = bar_x1 - bar_w;
    // A long title (a file's `content` line) goes on two lines, cut if it must: the legend's
    // panel, which the default framing keeps free, would otherwise push the data aside.
    let lines = title_lines(&legend.title, title_px, TITLE_LINE * w, TITLE_CUT * w);
    let line_h = lines
        .iter()
        .map(|t| t.height().max(line * 0.75))
        .fold(0.0, f64::max);
    let line_step = (line_h + m.u(3.0)).round();
    let title_h = if lines.is_empty() {
        0.0
    } else {
        line_h + line_step * (lines.len() - 1) as f64 + title_gap
    };
    let bar_y0 = ((h - title_h - bar_h) / 2.0).round() + title_h;
    let rect = Rect {
        x0: bar_x0,
        y0: bar_y0,
        x1: bar_x1,
        y1: bar_y0 + bar_h,
    };
    let bar = LegendBar { rect, axis };
    let placed = place_ticks(&bar, &ticks.values, texts, tick + gap, m.u(3.0));
    let contours = place_contours(cx, legend, &bar);
    let mut area = rect;
    for (_, p) in &placed {
        area = area.union(&p.rect());
    }
    for (_, _, p) in &contours {
        area.x0 = area.x0.min(rect.x0 - m.u(10.0));
        if let Some(p) = p {
            area = area.union(&p.rect());
        }
    }
    // Left-aligned with the bar (all lines at one x), moved left as far as the widest line
    // needs.
    let widest = lines.iter().map(Text::width).fold(0.0, f64::max);
    let x = bar_x0.min(w - margin - widest).max(1.0);
    let top = bar_y0 - title_h;
    let title: Vec<Placed> = lines
        .into_iter()
        .enumerate()
        .map(|(k, text)| {
            let p = Placed {
                x,
                y: top + line_step * k as f64,
                text,
            };
            area = area.union(&p.rect());
            p
        })
        .collect();
    Some(Layout {
        bar,
        ticks: placed,
        contours,
        title,
        tick,
        panel: area.grown(m.u(7.0)),
    })
}

/// The pixel-centre row of `v` on the bar.
fn row(bar: &LegendBar, v: f64) -> f64 {
    bar.y_of(v).clamp(bar.rect.y0, bar.rect.y1 - 1.0).floor() + 0.5
}

/// Tick labels right of the bar (`offset` from it), each centred on its row; a label closer
/// than `pad` to the previous one is left out, with its mark.
fn place_ticks(
    bar: &LegendBar,
    values: &[f64],
    texts: Vec<Text>,
    offset: f64,
    pad: f64,
) -> Vec<(f64, Placed)> {
    let mut placed: Vec<(f64, Placed)> = Vec::new();
    for (v, text) in values.iter().zip(texts) {
        let y = row(bar, *v);
        if !y.is_finite() {
            continue;
        }
        let p = Placed {
            x: bar.rect.x1 + offset,
            y: y - text.height() / 2.0,
            text,
        };
        let r = p.rect();
        if placed
            .iter()
            .all(|(_, q)| !q.rect().grown(pad).overlaps(&r))
        {
            placed.push((y, p));
        }
    }
    placed
}

/// Contour values inside the bar's range, in order, with their rows and the labels left of
/// their pointers (`None` where a label would touch the previous one or leave the image).
fn place_contours(
    cx: &Ctx<'_>,
    legend: &Legend,
    bar: &LegendBar,
) -> Vec<(LegendContour, f64, Option<Placed>)> {
    let m = cx.m;
    let mut contours: Vec<LegendContour> = legend
        .contours
        .iter()
        .copied()
        .filter(|c| c.value.is_finite() && (0.0..=1.0).contains(&bar.axis.fraction(c.value)))
        .collect();
    contours.sort_by(|a, b| a.value.total_cmp(&b.value));
    let mut out = Vec::new();
    let mut taken: Vec<Rect> = Vec::new();
    for c in contours {
        let y = row(bar, c.value);
        let base = bar.rect.x0 - m.u(10.0);
        let text = Text::new(&format_value(c.value), m.px);
        let p = Placed {
            x: base - m.u(6.0) - text.width(),
            y: y - text.height() / 2.0,
            text,
        };
        let r = p.rect();
        let label =
            (r.x0 >= 1.0 && taken.iter().all(|t| !t.grown(m.u(3.0)).overlaps(&r))).then(|| {
                taken.push(r);
                p
            });
        out.push((c, y, label));
    }
    out
}

/// The title, cut with an ellipsis to at most `max_w` pixels.
/// `title` cut to `max_w` with an ellipsis (empty when not even one character fits).
fn fit_title(title: &str, px: f32, max_w: f64) -> Text {
    let title = title.trim();
    let t = Text::new(title, px);
    if t.width() <= max_w {
        return t;
    }
    let chars: Vec<char> = title.chars().collect();
    for n in (1..chars.len()).rev() {
        let s: String = chars[..n].iter().collect::<String>() + "…";
        let t = Text::new(&s, px);
        if t.width() <= max_w {
            return t;
        }
    }
    Text::new("", px)
}

/// The widest line of a legend title that breaks onto two, as a share of the image's width.
const TITLE_LINE: f64 = 0.25;
/// The widest one-line title that cannot be broken (one long word), as a share of the width.
const TITLE_CUT: f64 = 0.32;

/// The title's lines: one if it fits in `line_w`; else two broken at a space, at the most even
/// break if both then fit, else with the first as full as fits and the second cut to `line_w`;
/// a title whose first word alone does not fit stays one line, cut to `cut_w`. Empty for a
/// blank title.
fn title_lines(title: &str, px: f32, line_w: f64, cut_w: f64) -> Vec<Text> {
    let title = title.trim();
    if title.is_empty() {
        return Vec::new();
    }
    let one = Text::new(title, px);
    if one.width() <= line_w {
        return vec![one];
    }
    let words: Vec<&str> = title.split_whitespace().collect();
    // Where the whole title fits on two lines, the most even break.
    let even = (1..words.len())
        .map(|n| {
            let (a, b) = (
                Text::new(&words[..n].join(" "), px),
                Text::new(&words[n..].join(" "), px),
            );
            (a.width().max(b.width()), a, b)
        })
        .filter(|(widest, _, _)| *widest <= line_w)
        .min_by(|x, y| x.0.total_cmp(&y.0));
    if let Some((_, a, b)) = even {
        return vec![a, b];
    }
    let first = (1..words.len())
        .rev()
        .map(|n| (n, Text::new(&words[..n].join(" "), px)))
        .find(|(_, t)| t.width() <= line_w);
    match first {
        Some((n, head)) => {
            let tail = fit_title(&words[n..].join(" "), px, line_w);
            if tail.width() > 0.0 {
                vec![head, tail]
            } else {
                vec![head]
            }
        }
        None => {
            let cut = fit_title(title, px, cut_w);
            if cut.width() > 0.0 {
                vec![cut]
            } else {
                Vec::new()
            }
        }
    }
}

/// The bar: colour at full strength on the left half, at its opacity over a checkerboard on
/// the right, with a light frame in a dark rim.
fn draw_bar(cx: &mut Ctx<'_>, bands: &[LegendBand], lb: &LegendBar) {
    let m = cx.m;
    let bar = lb.rect;
    let (w, h) = (cx.canvas.width(), cx.canvas.height());
    let mut frame = Layer::new(bar.grown(3.0), w, h);
    let (x0, y0, x1, y1) = (bar.x0 - 0.5, bar.y0 - 0.5, bar.x1 + 0.5, bar.y1 + 0.5);
    for (a, b) in [
        ([x0, y0], [x1, y0]),
        ([x1, y0], [x1, y1]),
        ([x1, y1], [x0, y1]),
        ([x0, y1], [x0, y0]),
    ] {
        frame.stroke(a, b, 1.0, None);
    }
    cx.canvas.composite(&frame.dilated(1.5), Lin::BLACK, 0.7);
    cx.canvas.composite(&frame, Lin::srgb8(200, 200, 200), 0.9);
    let cell = m.u(4.0).round().max(2.0) as i64;
    let (light, dark) = (Lin::srgb8(96, 96, 96), Lin::srgb8(52, 52, 52));
    let xm = (bar.x0 + bar.width() * 0.5).round() as i64;
    let (bx0, bx1) = (bar.x0 as i64, bar.x1 as i64);
    for y in bar.y0 as i64..bar.y1 as i64 {
        let frac = (bar.y1 - (y as f64 + 0.5)) / bar.height();
        let v = lb.axis.value_at(frac);
        let s = sample(bands, v, &lb.axis);
        for x in bx0..bx1 {
            let checker = if ((x - bx0) / cell + (y - bar.y0 as i64) / cell) % 2 == 0 {
                light
            } else {
                dark
            };
            let c = match s {
                Some((c, _)) if x < xm => c,
                Some((c, o)) => checker.mix(c, o),
                None => checker,
            };
            cx.canvas.blend(x, y, c, 1.0);
        }
    }
}

/// A contour's line across the bar and its pointer on the left, in its colour.
fn draw_contour_mark(cx: &mut Ctx<'_>, lb: &LegendBar, c: &LegendContour, y: f64) {
    let m = cx.m;
    let bar = lb.rect;
    let (w, h) = (cx.canvas.width(), cx.canvas.height());
    // The pointer spans 2..10 units left of the bar (`place_contours` leaves that room).
    let tip = bar.x0 - m.u(2.0);
    let base = tip - m.u(8.0);
    let half = m.u(5.0);
    let region = Rect {
        x0: base - 2.0,
        y0: y - half - 2.0,
        x1: bar.x1 + 2.0,
        y1: y + half + 2.0,
    };
    let mut shape = Layer::new(region, w, h);
    shape.stroke(
        [bar.x0 - 1.0, y],
        [bar.x1 + 1.0, y],
        m.stroke(2.0, 1.5),
        None,
    );
    shape.fill_triangle([[base, y - half], [tip, y], [base, y + half]]);
    cx.canvas.composite(&shape.dilated(1.2), Lin::BLACK, 0.8);
    cx.canvas.composite(&shape, Lin::from_f64(c.color), 1.0);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines as strings, with the width each may take.
    fn lines(title: &str, line_w: f64, cut_w: f64) -> Vec<String> {
        let out = title_lines(title, 13.0, line_w, cut_w);
        for t in &out {
            assert!(t.width() <= line_w.max(cut_w), "{title}: {}", t.as_str());
        }
        out.iter().map(|t| t.as_str().to_owned()).collect()
    }

    #[test]
    fn long_titles_break_onto_two_lines() {
        let w = |s: &str| Text::new(s, 13.0).width();
        // Fits: one line, untouched (trimmed).
        assert_eq!(lines("  scalars ", 100.0, 150.0), ["scalars"]);
        assert!(lines("   ", 100.0, 150.0).is_empty());
        // Two lines at the most even break when both fit.
        let line = w("ironProt (hipip)").max(w("electron density")) + 1.0;
        assert_eq!(
            lines("ironProt (hipip) electron density", line, 2.0 * line),
            ["ironProt (hipip)", "electron density"]
        );
        let line = w("C60 buckyball (32^3") + 1.0;
        assert_eq!(
            lines("C60 buckyball (32^3 uint8)", line, 2.0 * line),
            ["C60 buckyball", "(32^3 uint8)"]
        );
        // The second line cut with an ellipsis when the rest does not fit.
        let line = w("neghip: negative potential") + 1.0;
        let two = lines(
            "neghip: negative potential of high-potential iron protein",
            line,
            2.0 * line,
        );
        assert_eq!(two[0], "neghip: negative potential");
        assert!(
            two[1].starts_with("of high") && two[1].ends_with('…'),
            "{two:?}"
        );
        // One word too long for a line: one line, cut to the wider limit.
        let word = "temperature_ITS90_C";
        let cut = lines(word, w("temperature") + 1.0, w("temperature_IT") + 1.0);
        assert_eq!(cut.len(), 1);
        assert!(word.starts_with(cut[0].trim_end_matches('…')), "{cut:?}");
        assert!(cut[0].ends_with('…'), "{cut:?}");
    }

    #[test]
    fn ranges_and_sanitising() {
        let l = Legend::new("v", Scale::Linear)
            .with_band(LegendBand::new(2.0, 1.0, [1.0, 0.0, 0.0]).with_color_hi([0.0, 0.0, 1.0]))
            .with_band(LegendBand::new(f64::NAN, 3.0, [1.0; 3]))
            .with_contour(5.0, [1.0; 3])
            .with_contour(f64::NAN, [1.0; 3]);
        assert_eq!(l.value_range(), Some([1.0, 5.0]));
        let b = l.bands[0].sanitized().unwrap();
        assert_eq!((b.lo, b.hi, b.color_lo), (1.0, 2.0, [0.0, 0.0, 1.0]));
        assert!(Legend::new("x", Scale::Log).value_range().is_none());
        assert_eq!(
            Legend::new("x", Scale::Log)
                .with_range(3.0, -1.0)
                .value_range(),
            Some([-1.0, 3.0])
        );
        let nan = LegendBand {
            opacity_lo: f64::NAN,
            color_lo: [f64::NAN; 3],
            ..LegendBand::new(0.0, 1.0, [0.5; 3])
        };
        let axis = ValueAxis::new(Scale::Linear, 0.0, 1.0).unwrap();
        let (c, o) = nan.sanitized().unwrap().at(0.0, &axis);
        assert_eq!((c, o), (Lin([0.0; 3]), 0.0));
    }
}
