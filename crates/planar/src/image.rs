//! The map: the colour-mapped field at every pixel centre, its isolines and the sample
//! positions, drawn into an sRGB image.
//!
//! # Geometry
//!
//! A [`MapView`] maps a data rectangle onto the image with square pixels, `s` to the right
//! and `t` up: pixel `(i, j)` (`j` from the top) has its centre at
//! `(s₀ + (i + ½)·h, t₀ − (j + ½)·h)`, `(s₀, t₀)` being the image's top-left corner and `h`
//! the pixel size. This is exactly the orthographic camera of DESIGN.md looking down `−z`
//! with `up = +t`, eye above the image centre and `ortho_height = height·h`, so the 3D
//! annotation code (legend, axes in data units) can label the map.
//!
//! # Drawing
//!
//! Colours are computed and mixed in linear light and encoded to sRGB once. The field is
//! evaluated once per pixel centre (one evaluator per row band, in parallel); pixels outside
//! the convex hull or outside every band show the background. Isolines are anti-aliased
//! strokes (coverage from the distance of the pixel centre to the segment, the maximum over a
//! line's segments so joints are not blended twice) over a dark halo, so they read on both
//! ends of the colour map; sample positions are small light dots with a dark rim, so the
//! reader sees where the data are and where the map only interpolates.

use image::{Rgba, RgbaImage};
use rayon::prelude::*;

use crate::colormap::ColorMap;
use crate::isolines::{isolines_linear, isolines_on_grid, Grid, Isoline};
use crate::mesh::{Interpolation, PlanarMesh};

/// The data rectangle an image shows (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapView {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// `(s, t)` of the image's top-left corner.
    pub top_left: [f64; 2],
    /// Side of a pixel in data units.
    pub pixel_size: f64,
}

/// Free space around the data in a [`MapView::fit`], in pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Margins {
    /// Left.
    pub left: f64,
    /// Right.
    pub right: f64,
    /// Top.
    pub top: f64,
    /// Bottom.
    pub bottom: f64,
}

impl MapView {
    /// The view of a `width × height` image that shows the box `lo..hi` as large as fits
    /// inside the margins, centred there. A box of zero extent gets a unit size.
    ///
    /// ```
    /// use tetcloud_planar::{image::Margins, MapView};
    /// let v = MapView::fit([0.0, 0.0], [4.0, 2.0], 400, 200, Margins::default());
    /// assert_eq!(v.pixel_size, 0.01);
    /// assert_eq!(v.pixel_center(0, 0), [0.005, 1.995]);
    /// ```
    #[must_use]
    pub fn fit(lo: [f64; 2], hi: [f64; 2], width: u32, height: u32, margins: Margins) -> Self {
        let inner_w = (f64::from(width) - margins.left - margins.right).max(1.0);
        let inner_h = (f64::from(height) - margins.top - margins.bottom).max(1.0);
        let extent = [hi[0] - lo[0], hi[1] - lo[1]];
        let mut pixel_size = (extent[0] / inner_w).max(extent[1] / inner_h);
        if !(pixel_size > 0.0 && pixel_size.is_finite()) {
            pixel_size = 1.0 / inner_w.min(inner_h);
        }
        let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        // The inner rectangle's centre in pixels, measured from the top-left corner.
        let cx = margins.left + inner_w / 2.0;
        let cy = margins.top + inner_h / 2.0;
        Self {
            width,
            height,
            top_left: [centre[0] - cx * pixel_size, centre[1] + cy * pixel_size],
            pixel_size,
        }
    }

    /// The data position of pixel `(i, j)`'s centre.
    #[must_use]
    #[inline]
    pub fn pixel_center(&self, i: u32, j: u32) -> [f64; 2] {
        [
            self.top_left[0] + (f64::from(i) + 0.5) * self.pixel_size,
            self.top_left[1] - (f64::from(j) + 0.5) * self.pixel_size,
        ]
    }

    /// The continuous pixel position of a data point (pixel centres at `i + ½`).
    #[must_use]
    #[inline]
    pub fn to_pixel(&self, p: [f64; 2]) -> [f64; 2] {
        [
            (p[0] - self.top_left[0]) / self.pixel_size,
            (self.top_left[1] - p[1]) / self.pixel_size,
        ]
    }

    /// The data position of the image centre.
    #[must_use]
    pub fn center(&self) -> [f64; 2] {
        [
            self.top_left[0] + f64::from(self.width) * self.pixel_size / 2.0,
            self.top_left[1] - f64::from(self.height) * self.pixel_size / 2.0,
        ]
    }

    /// The grid of pixel centres (for [`isolines_on_grid`]).
    #[must_use]
    pub fn grid(&self) -> Grid {
        Grid {
            origin: self.pixel_center(0, 0),
            step: [self.pixel_size, -self.pixel_size],
            nx: self.width as usize,
            ny: self.height as usize,
        }
    }
}

/// One isoline to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsolineStyle {
    /// Its level.
    pub level: f64,
    /// Its linear-RGB colour.
    pub color: [f64; 3],
}

/// How the map is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapStyle {
    /// Linear-RGB colour where the field has no colour (outside the hull or every band).
    pub background: [f64; 3],
    /// Isoline width in pixels.
    pub line_px: f64,
    /// Radius of the sample dots in pixels; 0 draws none.
    pub point_px: f64,
}

impl MapStyle {
    /// Sizes that scale with the image (1.6 px lines and 2.2 px dots at 512², at least 1.2
    /// and 1.5 px), on a dark grey background.
    #[must_use]
    pub fn for_size(width: u32, height: u32) -> Self {
        let unit = f64::from(width.min(height)) / 512.0;
        Self {
            background: [0.012; 3],
            line_px: (1.6 * unit).max(1.2),
            point_px: (2.2 * unit).max(1.5),
        }
    }
}

/// What [`render_map`] made.
#[derive(Clone, Debug)]
pub struct RenderedMap {
    /// The picture (sRGB, opaque).
    pub image: RgbaImage,
    /// The isolines drawn, in the order given.
    pub isolines: Vec<Isoline>,
    /// The field at each pixel centre (`None` outside the hull), row by row from the top.
    pub field: Vec<Option<f64>>,
}

/// Draws the map of `mesh` interpolated by `method` (see the [module docs](self)).
#[must_use]
pub fn render_map(
    mesh: &PlanarMesh,
    method: Interpolation,
    colors: &ColorMap,
    isolines: &[IsolineStyle],
    view: &MapView,
    style: &MapStyle,
) -> RenderedMap {
    let (w, h) = (view.width as usize, view.height as usize);
    let field = sample_field(mesh, method, view);
    let mut rgb: Vec<[f32; 3]> = field
        .par_iter()
        .map(|f| {
            let c = f.and_then(|f| colors.color(f)).unwrap_or(style.background);
            c.map(|x| x.clamp(0.0, 1.0) as f32)
        })
        .collect();
    let levels: Vec<f64> = isolines.iter().map(|l| l.level).collect();
    let lines = match method {
        Interpolation::Linear => isolines_linear(mesh, &levels),
        Interpolation::NaturalNeighbor => {
            let eval = mesh.evaluator(method);
            isolines_on_grid(&view.grid(), &field, &levels, &|p| eval.value(p))
        }
    };
    let mut coverage = vec![0.0f32; w * h];
    for (line, spec) in lines.iter().zip(isolines) {
        let halo = style.line_px + 2.0;
        stroke_segments(&mut coverage, view, &line.segments, halo);
        composite(&mut rgb, &mut coverage, [0.0; 3], 0.55);
        stroke_segments(&mut coverage, view, &line.segments, style.line_px);
        composite(&mut rgb, &mut coverage, spec.color, 1.0);
    }
    if style.point_px > 0.0 {
        let points = mesh.points();
        discs(&mut coverage, view, &points, style.point_px + 1.0);
        composite(&mut rgb, &mut coverage, [0.0; 3], 0.8);
        discs(&mut coverage, view, &points, style.point_px);
        composite(&mut rgb, &mut coverage, [0.9; 3], 1.0);
    }
    let mut image = RgbaImage::new(view.width, view.height);
    for (px, c) in image.pixels_mut().zip(&rgb) {
        *px = Rgba([encode(c[0]), encode(c[1]), encode(c[2]), 255]);
    }
    RenderedMap {
        image,
        isolines: lines,
        field,
    }
}

/// The interpolated field at every pixel centre, rows in parallel (one evaluator per band of
/// rows: evaluators hold scratch buffers and are not `Sync`).
fn sample_field(mesh: &PlanarMesh, method: Interpolation, view: &MapView) -> Vec<Option<f64>> {
    let w = view.width as usize;
    let mut field = vec![None; w * view.height as usize];
    if w == 0 {
        return field;
    }
    const ROWS: usize = 16;
    field
        .par_chunks_mut(w * ROWS)
        .enumerate()
        .for_each(|(band, out)| {
            let eval = mesh.evaluator(method);
            for (k, v) in out.iter_mut().enumerate() {
                let (i, j) = (k % w, band * ROWS + k / w);
                *v = eval.value(view.pixel_center(i as u32, j as u32));
            }
        });
    field
}

/// Adds the coverage of strokes of width `width_px` along `segments` (maximum over them).
fn stroke_segments(cov: &mut [f32], view: &MapView, segments: &[[[f64; 2]; 2]], width_px: f64) {
    let (w, h) = (view.width as i64, view.height as i64);
    let r = width_px / 2.0;
    for seg in segments {
        let [a, b] = seg.map(|p| view.to_pixel(p));
        let (x0, x1) = (a[0].min(b[0]) - r - 1.0, a[0].max(b[0]) + r + 1.0);
        let (y0, y1) = (a[1].min(b[1]) - r - 1.0, a[1].max(b[1]) + r + 1.0);
        let (i0, i1) = ((x0.floor() as i64).max(0), (x1.ceil() as i64).min(w - 1));
        let (j0, j1) = ((y0.floor() as i64).max(0), (y1.ceil() as i64).min(h - 1));
        let d = [b[0] - a[0], b[1] - a[1]];
        let len2 = d[0] * d[0] + d[1] * d[1];
        for j in j0..=j1 {
            for i in i0..=i1 {
                let p = [i as f64 + 0.5 - a[0], j as f64 + 0.5 - a[1]];
                let t = if len2 > 0.0 {
                    ((p[0] * d[0] + p[1] * d[1]) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let q = [p[0] - t * d[0], p[1] - t * d[1]];
                let dist = (q[0] * q[0] + q[1] * q[1]).sqrt();
                let c = (r + 0.5 - dist).clamp(0.0, 1.0) as f32;
                let slot = &mut cov[(j * w + i) as usize];
                *slot = slot.max(c);
            }
        }
    }
}

/// Adds the coverage of discs of radius `r_px` at `points`.
fn discs(cov: &mut [f32], view: &MapView, points: &[[f64; 2]], r_px: f64) {
    let (w, h) = (view.width as i64, view.height as i64);
    for p in points {
        let c = view.to_pixel(*p);
        let (i0, i1) = (
            ((c[0] - r_px - 1.0).floor() as i64).max(0),
            ((c[0] + r_px + 1.0).ceil() as i64).min(w - 1),
        );
        let (j0, j1) = (
            ((c[1] - r_px - 1.0).floor() as i64).max(0),
            ((c[1] + r_px + 1.0).ceil() as i64).min(h - 1),
        );
        for j in j0..=j1 {
            for i in i0..=i1 {
                let (dx, dy) = (i as f64 + 0.5 - c[0], j as f64 + 0.5 - c[1]);
                let cover = (r_px + 0.5 - (dx * dx + dy * dy).sqrt()).clamp(0.0, 1.0) as f32;
                let slot = &mut cov[(j * w + i) as usize];
                *slot = slot.max(cover);
            }
        }
    }
}

/// Composites `color` at `opacity × coverage` over `rgb` (linear light) and clears the
/// coverage.
fn composite(rgb: &mut [[f32; 3]], cov: &mut [f32], color: [f64; 3], opacity: f32) {
    let color = color.map(|x| x.clamp(0.0, 1.0) as f32);
    for (px, c) in rgb.iter_mut().zip(cov.iter_mut()) {
        if *c > 0.0 {
            let a = *c * opacity;
            for k in 0..3 {
                px[k] += (color[k] - px[k]) * a;
            }
            *c = 0.0;
        }
    }
}

/// Linear light to an sRGB code value.
fn encode(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_keep_pixels_square_and_centred() {
        let m = Margins {
            left: 50.0,
            right: 150.0,
            top: 20.0,
            bottom: 30.0,
        };
        let v = MapView::fit([10.0, -5.0], [20.0, 5.0], 500, 300, m);
        // Inner area 300 × 250: the 10 × 10 box is limited by the height.
        assert!((v.pixel_size - 0.04).abs() < 1e-15);
        let c = v.to_pixel([15.0, 0.0]);
        assert!(
            (c[0] - 200.0).abs() < 1e-9 && (c[1] - 145.0).abs() < 1e-9,
            "{c:?}"
        );
        let p = v.pixel_center(7, 9);
        let back = v.to_pixel(p);
        assert!((back[0] - 7.5).abs() < 1e-9 && (back[1] - 9.5).abs() < 1e-9);
        let flat = MapView::fit([1.0, 1.0], [1.0, 1.0], 10, 10, Margins::default());
        assert_eq!(flat.pixel_size, 0.1);
    }

    #[test]
    fn encode_matches_the_srgb_curve() {
        assert_eq!(encode(0.0), 0);
        assert_eq!(encode(1.0), 255);
        assert_eq!(encode(0.2158), 128);
        for c in 0..=255u8 {
            assert_eq!(encode(crate::colormap::srgb_to_linear(c) as f32), c);
        }
    }
}
