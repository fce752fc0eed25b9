//! The PNG's annotations (DESIGN.md "Outputs"; never in the EXR): a colour legend of the
//! cloud's bands and the contour values, titled with the value column's name, and the data's
//! bounding box with ticks in data units and an orientation triad, through
//! `tetcloud-annotate`.
//!
//! The renderer's bands live in the mapped coordinate `t` ([`crate::mapping`]); the legend is
//! built in data units (band edges mapped back with the inverse) on the matching axis (log,
//! symmetric log), so ticks read as data values and colours fall where the renderer puts
//! them. The box is given in data coordinates with the view's factors
//! (`Axes::from_data`), which undoes `--scale`, `--geo` and the automatic rescaling for the
//! labels.
//!
//! The default camera leaves room for them: a wider margin (tick labels and axis names sit
//! outside the box's outline), a strip on the left for the labels of a vertical edge, and the
//! legend's panel width kept free on the right ([`legend_reserve`]).

use image::{Rgb, RgbImage, RgbaImage};
use tetcloud_annotate::{annotate, legend_panel, Annotations, Axes, Legend};
use tetcloud_geom::DVec3;
use tetcloud_render::{Camera, TransferFunction};

use crate::mapping::ValueMap;
use crate::scene::ContourSpec;

/// The framing margin with annotations (the box's corners stay inside the view shrunk by
/// this factor).
pub const ANNOTATED_MARGIN: f64 = 1.2;

/// The fraction of the width kept free on the left with annotations (for the labels of a
/// vertical edge and its axis name).
pub const LEFT_RESERVE: f64 = 0.08;

/// What the annotations describe.
pub struct Describe<'a> {
    /// The legend's title (the value column's name).
    pub title: &'a str,
    /// The renderer's transfer function (bands in mapped units).
    pub transfer: &'a TransferFunction,
    /// How values were mapped.
    pub map: &'a ValueMap,
    /// The data's value range (data units).
    pub values: [f64; 2],
    /// Contours (data units).
    pub contours: &'a [ContourSpec],
    /// The data's bounding box in data coordinates.
    pub data_lo: DVec3,
    /// Upper corner.
    pub data_hi: DVec3,
    /// `world = data × factors`.
    pub factors: DVec3,
    /// The x, y, z column names.
    pub names: &'a [String; 3],
}

/// The legend in data units (module doc).
#[must_use]
pub fn legend(d: &Describe<'_>) -> Legend {
    let mut legend = Legend::from_transfer(d.title, d.transfer, d.map.legend_scale());
    for b in &mut legend.bands {
        b.lo = d.map.inverse(b.lo);
        b.hi = d.map.inverse(b.hi);
    }
    let [mut lo, hi] = d.values;
    if let ValueMap::Log { floor } = d.map {
        // Non-positive values show at the floor's decade above it: the smallest positive one.
        lo = lo.max(floor * 10.0);
    }
    if lo < hi {
        legend = legend.with_range(lo, hi);
    }
    for c in d.contours {
        legend = legend.with_contour(c.value, c.color);
    }
    legend
}

/// Legend, box and triad.
#[must_use]
pub fn describe(d: &Describe<'_>) -> Annotations {
    let axes = Axes::from_data(d.data_lo, d.data_hi, d.factors).with_names(
        &d.names[0],
        &d.names[1],
        &d.names[2],
    );
    Annotations::new().with_legend(legend(d)).with_axes(axes)
}

/// The fraction of the image's width the legend's panel takes at the right edge (with a gap
/// of one label height), measured by drawing it on a blank image of the camera's size.
#[must_use]
pub fn legend_reserve(camera: &Camera, legend: &Legend) -> f64 {
    let (w, h) = (camera.width(), camera.height());
    let panel = legend_panel(w, h, &Annotations::new().with_legend(legend.clone()));
    match panel {
        Some(panel) => {
            let gap = 16.0 * f64::from(w.min(h)) / 512.0;
            ((f64::from(w) - panel.x0 + gap) / f64::from(w)).clamp(0.0, 0.45)
        }
        None => 0.0,
    }
}

/// Draws `spec` over the sRGB pixels `rgb` (row-major RGB of the camera's size) and returns
/// the annotated RGB image.
#[must_use]
pub fn draw(rgb: Vec<u8>, camera: &Camera, spec: &Annotations) -> RgbImage {
    let (w, h) = (camera.width(), camera.height());
    let mut rgba = RgbaImage::new(w, h);
    for (px, c) in rgba.pixels_mut().zip(rgb.chunks_exact(3)) {
        *px = image::Rgba([c[0], c[1], c[2], 255]);
    }
    annotate(&mut rgba, camera, spec);
    let mut out = RgbImage::new(w, h);
    for (o, p) in out.pixels_mut().zip(rgba.pixels()) {
        *o = Rgb([p[0], p[1], p[2]]);
    }
    out
}
