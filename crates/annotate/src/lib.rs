//! Annotations drawn on a rendered frame (DESIGN.md "Outputs": the PNG carries them unless
//! turned off, the EXR never does): a colour legend of the cloud's bands and contour values,
//! the data's bounding box with labelled ticks in data units, and an orientation triad.
//!
//! [`annotate`] draws on the final sRGB 8-bit RGBA image, after the volume has been composited
//! over its background. It takes a [`Camera`] (the renderer's, so box corners land exactly on
//! the rendered data) and an [`Annotations`] description that knows nothing of the renderer's
//! internals: a [`Legend`] is a title, a [`Scale`] and a list of [`LegendBand`]s and
//! [`LegendContour`]s ([`Legend::from_transfer`] builds one from a transfer function); an
//! [`Axes`] is a world-space box with per-axis display scale factors and column names.
//!
//! # Design
//!
//! * **Stages**, one module each: [`ticks`] (nice values and labels), `canvas` (coverage
//!   layers composited in linear light, see its docs for why), `text` (glyphs through
//!   `ab_glyph`, bundled DejaVu Sans, dark halo), [`legend`], [`axes`] (box edges, ticks,
//!   axis names) and the triad.
//! * **Sizes follow the image**: label line height 16 px at 512² (DejaVu's em 13.7 px, the digits'
//!   ink 10 px tall), proportional to the shorter side, never below 10 px; everything else (margins,
//!   bar width, tick length, stroke width) is a multiple of it.
//! * **No collisions**: the legend is placed first, at the right edge, vertically centred
//!   (the data's middle stays clear), then the triad in its corner; every later label is
//!   dropped if it would overlap a placed one or leave the image. Tick counts are chosen from
//!   the space available, so dropping is the exception.
//! * **Never panics**: NaN or infinite numbers, empty band lists, a zero-size image, a camera
//!   whose size differs from the image's (positions are scaled), an eye inside the box —
//!   whatever cannot be drawn is left out.
//!
//! ```
//! use image::{Rgba, RgbaImage};
//! use tetcloud_annotate::{annotate, Annotations, Axes, Legend, LegendBand, Scale};
//! use tetcloud_geom::DVec3;
//! use tetcloud_render::{Camera, Projection};
//!
//! let camera = Camera::new(
//!     DVec3::new(3.0, -4.0, 2.5), DVec3::ZERO, DVec3::Z,
//!     Projection::Perspective { fov_y_degrees: 30.0 }, 512, 512,
//! ).unwrap();
//! let legend = Legend::new("temperature", Scale::Linear).with_band(
//!     LegendBand::new(0.0, 1.0, [0.2, 0.0, 0.05]).with_color_hi([1.0, 0.9, 0.5]),
//! );
//! let axes = Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0));
//! let mut image = RgbaImage::from_pixel(512, 512, Rgba([0, 0, 0, 255]));
//! let drawn = annotate(&mut image, &camera, &Annotations::new().with_legend(legend).with_axes(axes));
//! assert!(drawn.labels.iter().any(|l| l.text == "0.5"));
//! assert!(drawn.labels.iter().any(|l| l.text == "temperature"));
//! ```

pub mod axes;
mod canvas;
pub mod legend;
mod text;
pub mod ticks;
mod triad;

use image::RgbaImage;
use tetcloud_render::Camera;

pub use axes::{Axes, Corner};
pub use canvas::Rect;
pub use legend::{Legend, LegendBand, LegendContour};
pub use ticks::{linear_ticks, Scale, Ticks, ValueAxis};

use canvas::{Canvas, Lin, Occupied};
use text::{Text, TextStyle};

/// How labels are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Outline {
    /// A soft dark halo around light text: legible over bright cloud and dark background.
    #[default]
    Halo,
    /// Plain light text.
    None,
}

/// Sizes and text treatment shared by all annotations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Style {
    /// Label line height in pixels; `None` scales with the image (16 px at 512², at least 10).
    pub label_px: Option<f32>,
    /// Halo or plain text.
    pub outline: Outline,
}

/// What to draw; `None` parts are left out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Annotations {
    /// The colour legend.
    pub legend: Option<Legend>,
    /// The bounding box, its ticks and the orientation triad.
    pub axes: Option<Axes>,
    /// Sizes and text treatment.
    pub style: Style,
}

impl Annotations {
    /// Nothing to draw yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// With a colour legend.
    #[must_use]
    pub fn with_legend(mut self, legend: Legend) -> Self {
        self.legend = Some(legend);
        self
    }

    /// With axes.
    #[must_use]
    pub fn with_axes(mut self, axes: Axes) -> Self {
        self.axes = Some(axes);
        self
    }

    /// With a style.
    #[must_use]
    pub fn with_style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
}

/// One of the data's three axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The first coordinate.
    X,
    /// The second coordinate.
    Y,
    /// The third coordinate.
    Z,
}

impl Axis {
    /// All three, in order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// `0`, `1` or `2`.
    #[must_use]
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// What a drawn label is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LabelKind {
    /// The legend's title (the value column's name).
    LegendTitle,
    /// A value tick of the legend.
    LegendTick,
    /// A contour value beside the legend.
    ContourValue,
    /// A tick along a box edge, in data units.
    AxisTick(Axis),
    /// An axis name beside its edge.
    AxisName(Axis),
    /// An axis letter at the triad.
    TriadAxis(Axis),
}

/// A label that was drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawnLabel {
    /// Its text.
    pub text: String,
    /// What it labels.
    pub kind: LabelKind,
    /// Its ink box in pixels.
    pub rect: Rect,
}

/// Where the legend's colour bar went: the rectangle and the value axis along it (bottom to
/// top).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegendBar {
    /// The bar (pixel-aligned).
    pub rect: Rect,
    /// Values along it.
    pub axis: ValueAxis,
}

impl LegendBar {
    /// The continuous `y` of `value` on the bar (outside it for values outside the range).
    #[must_use]
    pub fn y_of(&self, value: f64) -> f64 {
        self.rect.y1 - self.axis.fraction(value) * self.rect.height()
    }
}

/// What [`annotate`] drew: every label, the legend bar and the triad's square.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drawn {
    /// Labels, in drawing order.
    pub labels: Vec<DrawnLabel>,
    /// The legend's bar, if the legend was drawn.
    pub legend_bar: Option<LegendBar>,
    /// The legend's backing panel: everything of the legend lies inside it.
    pub legend_panel: Option<Rect>,
    /// The square the triad was drawn in.
    pub triad: Option<Rect>,
}

impl Drawn {
    /// The texts of the labels of one kind.
    #[must_use]
    pub fn texts(&self, kind: LabelKind) -> Vec<&str> {
        self.labels
            .iter()
            .filter(|l| l.kind == kind)
            .map(|l| l.text.as_str())
            .collect()
    }
}

/// Draws the annotations of `spec` on `image` (sRGB 8-bit RGBA, after the volume was
/// composited), for the view of `camera`; returns what was drawn.
///
/// When the image's size differs from the camera's, projected positions are scaled to the
/// image. Parts that do not fit (a legend on a thumbnail) are left out; nothing panics.
pub fn annotate(image: &mut RgbaImage, camera: &Camera, spec: &Annotations) -> Drawn {
    let (w, h) = image.dimensions();
    if w == 0 || h == 0 {
        return Drawn::default();
    }
    let mut cx = Ctx {
        canvas: Canvas::new(image),
        m: Metrics::new(w, h, &spec.style),
        occupied: Occupied::default(),
        drawn: Drawn::default(),
    };
    // The legend's and the triad's places are decided first, so the box edges keep out of
    // the legend's panel; then the edges, the legend, the triad and the axis labels on top.
    let layout = spec
        .legend
        .as_ref()
        .and_then(|l| legend::layout(&cx, l).map(|lay| (l, lay)));
    let triad_square = spec
        .axes
        .as_ref()
        .and_then(|a| a.triad)
        .and_then(|corner| triad::square(&cx, corner))
        .filter(|sq| {
            layout
                .as_ref()
                .is_none_or(|(_, lay)| !lay.panel().overlaps(sq))
        });
    let keep_out: Vec<Rect> = layout
        .as_ref()
        .map(|(_, lay)| lay.panel())
        .into_iter()
        .collect();
    let proj = axes::Projector::new(camera, w, h);
    let boxed = spec
        .axes
        .as_ref()
        .and_then(|a| axes::draw_box(&mut cx, &proj, a, &keep_out).map(|b| (a, b)));
    if let Some((legend, lay)) = &layout {
        legend::draw(&mut cx, legend, lay);
    }
    if let (Some(axes), Some(square)) = (&spec.axes, triad_square) {
        triad::draw(&mut cx, &proj, axes, square);
    }
    if let Some((axes, geometry)) = boxed {
        axes::draw_labels(&mut cx, &proj, axes, &geometry);
    }
    cx.drawn
}

/// Where the legend of `spec` would put its panel on a `width × height` image (what
/// [`annotate`] reports as [`Drawn::legend_panel`]), laid out without drawing anything; `None`
/// without a legend or when it does not fit.
#[must_use]
pub fn legend_panel(width: u32, height: u32, spec: &Annotations) -> Option<Rect> {
    let legend = spec.legend.as_ref()?;
    if width == 0 || height == 0 {
        return None;
    }
    // Never written: the layout reads only the canvas's size.
    let mut image = RgbaImage::new(width, height);
    let cx = Ctx {
        canvas: Canvas::new(&mut image),
        m: Metrics::new(width, height, &spec.style),
        occupied: Occupied::default(),
        drawn: Drawn::default(),
    };
    legend::layout(&cx, legend).map(|lay| lay.panel())
}

/// Sizes in pixels derived from the label height.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Metrics {
    /// Label line height.
    pub px: f32,
    /// One "unit": the label line height / 16 (1 at 512²).
    pub unit: f64,
    pub outline: Outline,
}

impl Metrics {
    fn new(w: u32, h: u32, style: &Style) -> Self {
        let auto = 16.0 * f64::from(w.min(h)) / 512.0;
        let px = match style.label_px {
            Some(p) if p.is_finite() && p > 0.0 => f64::from(p).clamp(4.0, 400.0),
            _ => auto.clamp(10.0, 200.0),
        };
        Self {
            px: px as f32,
            unit: px / 16.0,
            outline: style.outline,
        }
    }

    /// `n` units in pixels.
    pub(crate) fn u(&self, n: f64) -> f64 {
        n * self.unit
    }

    /// A stroke width of `n` units, at least `min` pixel.
    pub(crate) fn stroke(&self, n: f64, min: f64) -> f64 {
        (n * self.unit).max(min)
    }

    /// Light label text, with the halo of the style.
    pub(crate) fn text_style(&self, color: Lin, px: f32) -> TextStyle {
        TextStyle {
            px,
            color,
            halo: match self.outline {
                Outline::Halo => Some((Lin::BLACK, HALO_OPACITY, (f64::from(px) / 9.0).max(1.2))),
                Outline::None => None,
            },
        }
    }
}

/// The halo's opacity: light labels over white keep a WCAG "AA" contrast (4.5:1) against the
/// halo's darkest pixels (`(0.89 + 0.05)/(0.12·1 + 0.05) ≈ 5.5`).
const HALO_OPACITY: f32 = 0.88;

/// The text colour of labels.
pub(crate) fn label_color() -> Lin {
    Lin::srgb8(242, 242, 242)
}

/// The drawing state shared by the stages.
pub(crate) struct Ctx<'c> {
    pub canvas: Canvas<'c>,
    pub m: Metrics,
    pub occupied: Occupied,
    pub drawn: Drawn,
}

impl Ctx<'_> {
    /// Draws `text` with its ink's top-left at `(x, y)` if it lies inside the image and clear
    /// of everything placed (by `pad`); records and reserves it. Returns its ink box.
    pub(crate) fn label(
        &mut self,
        text: &Text,
        x: f64,
        y: f64,
        kind: LabelKind,
        style: &TextStyle,
        pad: f64,
    ) -> Option<Rect> {
        let r = text.placed(x, y);
        if !self.fits(&r, pad) {
            return None;
        }
        let drawn = self.put_label(text, x, y, kind, style);
        self.occupied.take(drawn);
        Some(drawn)
    }

    /// Draws and records `text` with its ink's top-left at `(x, y)`, unchecked.
    pub(crate) fn put_label(
        &mut self,
        text: &Text,
        x: f64,
        y: f64,
        kind: LabelKind,
        style: &TextStyle,
    ) -> Rect {
        let drawn = text.draw(&mut self.canvas, x, y, style);
        self.drawn.labels.push(DrawnLabel {
            text: text.as_str().to_string(),
            kind,
            rect: drawn,
        });
        drawn
    }

    /// Whether a box lies inside the image (with a 1 px border) and clear of placed ones.
    pub(crate) fn fits(&self, r: &Rect, pad: f64) -> bool {
        r.width() > 0.0
            && r.is_inside(&self.canvas.bounds().grown(-1.0))
            && self.occupied.is_free(r, pad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_scale_with_the_image() {
        let s = Style::default();
        assert_eq!(Metrics::new(512, 512, &s).px, 16.0);
        assert_eq!(Metrics::new(1024, 2048, &s).px, 32.0);
        assert_eq!(Metrics::new(100, 100, &s).px, 10.0);
        let fixed = Style {
            label_px: Some(f32::NAN),
            ..Style::default()
        };
        assert_eq!(Metrics::new(512, 512, &fixed).px, 16.0);
    }
}
