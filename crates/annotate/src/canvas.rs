//! Drawing on an sRGB 8-bit RGBA image: coverage layers composited in linear light.
//!
//! Every primitive (stroke, triangle, glyph) first writes its anti-aliased *coverage* — the
//! fraction of each pixel's area it covers — into a [`Layer`], combining overlapping shapes of
//! one layer by their maximum, so the corners of a polyline or two touching glyphs are not
//! blended twice. A layer is then composited once, with one colour and opacity, by the
//! Porter–Duff "over" operator in **linear light**: the stored sRGB bytes are decoded, mixed
//! as `c·α + d·(1 − α)`, and encoded again. Coverage is an area fraction, and the light a pixel
//! sends is the area-weighted sum of the light of its parts, which is linear in intensity, not
//! in sRGB code values; mixing code values instead makes the anti-aliased rims of light text
//! on a dark ground too dark (a half-covered pixel of white on black would get sRGB 0.5, that
//! is 21% of the light instead of 50%), so thin strokes look thinner and jagged. The renderer
//! composites in linear light too (DESIGN.md), so a label over the cloud mixes with it the way
//! the cloud mixes with its background.
//!
//! Everything is clipped to the image: layers never extend beyond it and strokes are clipped
//! (Liang–Barsky) before they are scanned, so coordinates far outside (a box edge passing near
//! the eye) cost nothing and cannot overflow.

use image::RgbaImage;
use std::sync::OnceLock;

/// A linear-light RGB colour, each channel in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lin(pub [f32; 3]);

impl Lin {
    /// The linear colour of an sRGB grey or colour given as code values.
    pub(crate) fn srgb8(r: u8, g: u8, b: u8) -> Self {
        let lut = decode_lut();
        Self([lut[r as usize], lut[g as usize], lut[b as usize]])
    }

    /// From linear `f64` channels, clamped to `[0, 1]` (NaN becomes 0).
    pub(crate) fn from_f64(c: [f64; 3]) -> Self {
        Self(c.map(|x| {
            if x.is_nan() {
                0.0
            } else {
                x.clamp(0.0, 1.0) as f32
            }
        }))
    }

    pub(crate) const BLACK: Lin = Lin([0.0; 3]);

    /// `self·(1 − t) + other·t`.
    pub(crate) fn mix(self, other: Lin, t: f32) -> Lin {
        Lin(std::array::from_fn(|k| {
            self.0[k] + (other.0[k] - self.0[k]) * t
        }))
    }
}

fn decode_lut() -> &'static [f32; 256] {
    static LUT: OnceLock<[f32; 256]> = OnceLock::new();
    LUT.get_or_init(|| {
        std::array::from_fn(|i| {
            let x = i as f32 / 255.0;
            if x <= 0.040_45 {
                x / 12.92
            } else {
                ((x + 0.055) / 1.055).powf(2.4)
            }
        })
    })
}

/// Linear `[0, 1]` → sRGB code value (the renderer's own encoding: the frame and its
/// annotations round the same way).
pub(crate) fn encode(x: f32) -> u8 {
    tetcloud_render::output::srgb8(f64::from(x))
}

/// The sRGB code value → linear.
pub(crate) fn decode(v: u8) -> f32 {
    decode_lut()[v as usize]
}

/// An axis-aligned rectangle in continuous pixel coordinates (`x` right, `y` down; pixel
/// `(i, j)` covers `[i, i+1) × [j, j+1)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl Rect {
    /// The rectangle of width `w` and height `h` centred at `(cx, cy)`.
    #[must_use]
    pub fn centred(cx: f64, cy: f64, w: f64, h: f64) -> Self {
        Self {
            x0: cx - w / 2.0,
            y0: cy - h / 2.0,
            x1: cx + w / 2.0,
            y1: cy + h / 2.0,
        }
    }

    /// Width.
    #[must_use]
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    /// Height.
    #[must_use]
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    /// Grown by `d` on every side.
    #[must_use]
    pub fn grown(&self, d: f64) -> Self {
        Self {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// Whether the interiors overlap.
    #[must_use]
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `self` lies inside `o` (edges may touch).
    #[must_use]
    pub fn is_inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.y0 >= o.y0 && self.x1 <= o.x1 && self.y1 <= o.y1
    }

    /// The smallest rectangle holding both.
    #[must_use]
    pub fn union(&self, o: &Rect) -> Rect {
        Rect {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }

    fn is_finite(&self) -> bool {
        self.x0.is_finite() && self.y0.is_finite() && self.x1.is_finite() && self.y1.is_finite()
    }
}

/// The image being annotated.
pub(crate) struct Canvas<'a> {
    img: &'a mut RgbaImage,
}

impl<'a> Canvas<'a> {
    pub(crate) fn new(img: &'a mut RgbaImage) -> Self {
        Self { img }
    }

    pub(crate) fn width(&self) -> u32 {
        self.img.width()
    }

    pub(crate) fn height(&self) -> u32 {
        self.img.height()
    }

    /// The whole image as a rectangle.
    pub(crate) fn bounds(&self) -> Rect {
        Rect {
            x0: 0.0,
            y0: 0.0,
            x1: f64::from(self.width()),
            y1: f64::from(self.height()),
        }
    }

    /// `color` with opacity `alpha` over pixel `(x, y)`, in linear light; outside the image
    /// nothing happens.
    pub(crate) fn blend(&mut self, x: i64, y: i64, color: Lin, alpha: f32) {
        if alpha.is_nan() || alpha <= 0.0 {
            return;
        }
        let alpha = alpha.min(1.0);
        let (Ok(xu), Ok(yu)) = (u32::try_from(x), u32::try_from(y)) else {
            return;
        };
        if xu >= self.width() || yu >= self.height() {
            return;
        }
        let p = self.img.get_pixel_mut(xu, yu);
        let da = f32::from(p[3]) / 255.0;
        let out_a = alpha + da * (1.0 - alpha);
        if out_a <= 0.0 {
            return;
        }
        for k in 0..3 {
            let d = decode(p[k]);
            let c = (color.0[k] * alpha + d * da * (1.0 - alpha)) / out_a;
            p[k] = encode(c);
        }
        p[3] = (out_a * 255.0).round().clamp(0.0, 255.0) as u8;
    }

    /// Composites a layer: each pixel gets `color` at opacity `alpha × coverage`.
    pub(crate) fn composite(&mut self, layer: &Layer, color: Lin, alpha: f32) {
        layer.for_each_covered(|x, y, c| self.blend(x, y, color, alpha * c));
    }
}

/// A dash pattern along a stroke, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dash {
    pub on: f64,
    pub off: f64,
}

/// Anti-aliased coverage over a part of the image (already clipped to it).
#[derive(Clone, Debug)]
pub(crate) struct Layer {
    x0: i64,
    y0: i64,
    w: usize,
    h: usize,
    /// The image size, which dilation must not leave.
    limit: (i64, i64),
    cov: Vec<f32>,
    /// Per [`BLOCK`]² block (row-major, `blocks_w` a row): whether any pixel was set, so
    /// that compositing and dilating skip the untouched rest (a box's edges cover a few
    /// percent of a layer as large as the box's projection).
    touched: Vec<bool>,
    blocks_w: usize,
}

/// The side of a layer's blocks.
const BLOCK: usize = 16;

impl Layer {
    /// An empty layer over `region` (pixels touched by it), clipped to a `width × height`
    /// image.
    pub(crate) fn new(region: Rect, width: u32, height: u32) -> Self {
        let limit = (i64::from(width), i64::from(height));
        let empty = Self {
            x0: 0,
            y0: 0,
            w: 0,
            h: 0,
            limit,
            cov: Vec::new(),
            touched: Vec::new(),
            blocks_w: 0,
        };
        if !region.is_finite() {
            return empty;
        }
        let clampx = |v: f64| v.clamp(0.0, limit.0 as f64) as i64;
        let clampy = |v: f64| v.clamp(0.0, limit.1 as f64) as i64;
        let (x0, x1) = (clampx(region.x0.floor()), clampx(region.x1.ceil()));
        let (y0, y1) = (clampy(region.y0.floor()), clampy(region.y1.ceil()));
        if x1 <= x0 || y1 <= y0 {
            return empty;
        }
        let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
        let blocks_w = w.div_ceil(BLOCK);
        Self {
            x0,
            y0,
            w,
            h,
            limit,
            cov: vec![0.0; w * h],
            touched: vec![false; blocks_w * h.div_ceil(BLOCK)],
            blocks_w,
        }
    }

    /// A layer over the whole image.
    #[cfg(test)]
    pub(crate) fn full(width: u32, height: u32) -> Self {
        Self::new(
            Rect {
                x0: 0.0,
                y0: 0.0,
                x1: f64::from(width),
                y1: f64::from(height),
            },
            width,
            height,
        )
    }

    fn rect(&self) -> Rect {
        Rect {
            x0: self.x0 as f64,
            y0: self.y0 as f64,
            x1: (self.x0 + self.w as i64) as f64,
            y1: (self.y0 + self.h as i64) as f64,
        }
    }

    /// Coverage at image pixel `(x, y)` (0 outside the layer).
    #[cfg(test)]
    pub(crate) fn at(&self, x: i64, y: i64) -> f32 {
        let (c, r) = (x - self.x0, y - self.y0);
        if c < 0 || r < 0 || c >= self.w as i64 || r >= self.h as i64 {
            return 0.0;
        }
        self.cov[r as usize * self.w + c as usize]
    }

    /// Raises the coverage of pixel `(x, y)` to at least `c`.
    pub(crate) fn put(&mut self, x: i64, y: i64, c: f32) {
        let (col, row) = (x - self.x0, y - self.y0);
        if col < 0
            || row < 0
            || col >= self.w as i64
            || row >= self.h as i64
            || c.is_nan()
            || c <= 0.0
        {
            return;
        }
        let (row, col) = (row as usize, col as usize);
        let k = row * self.w + col;
        self.cov[k] = self.cov[k].max(c.min(1.0));
        self.touched[(row / BLOCK) * self.blocks_w + col / BLOCK] = true;
    }

    /// Calls `f(x, y, coverage)` for every covered image pixel, each once.
    fn for_each_covered(&self, mut f: impl FnMut(i64, i64, f32)) {
        for (b, _) in self.touched.iter().enumerate().filter(|(_, &t)| t) {
            let (r0, c0) = ((b / self.blocks_w) * BLOCK, (b % self.blocks_w) * BLOCK);
            for row in r0..(r0 + BLOCK).min(self.h) {
                for col in c0..(c0 + BLOCK).min(self.w) {
                    let c = self.cov[row * self.w + col];
                    if c > 0.0 {
                        f(self.x0 + col as i64, self.y0 + row as i64, c);
                    }
                }
            }
        }
    }

    /// A round-capped line of `width` pixels from `a` to `b` (continuous pixel coordinates),
    /// optionally dashed (the pattern starts at `a`).
    pub(crate) fn stroke(&mut self, a: [f64; 2], b: [f64; 2], width: f64, dash: Option<Dash>) {
        if self.w == 0 || width.is_nan() || width <= 0.0 {
            return;
        }
        let reach = width / 2.0 + 1.0;
        let Some((ta, tb)) = clip_segment(a, b, self.rect().grown(reach)) else {
            return;
        };
        let full = [b[0] - a[0], b[1] - a[1]];
        let full_len = full[0].hypot(full[1]);
        let pa = [a[0] + full[0] * ta, a[1] + full[1] * ta];
        let pb = [a[0] + full[0] * tb, a[1] + full[1] * tb];
        let phase = ta * full_len;
        let d = [pb[0] - pa[0], pb[1] - pa[1]];
        let len = d[0].hypot(d[1]);
        let coverage = |dist: f64| -> f64 {
            if width >= 1.0 {
                (width / 2.0 + 0.5 - dist).clamp(0.0, 1.0)
            } else {
                width * (1.0 - dist).clamp(0.0, 1.0)
            }
        };
        // Distance from pixel centre p to the segment, and the arc length of its foot.
        let dist_along = |p: [f64; 2]| -> (f64, f64) {
            if len < 1e-12 {
                return ((p[0] - pa[0]).hypot(p[1] - pa[1]), 0.0);
            }
            let t = (((p[0] - pa[0]) * d[0] + (p[1] - pa[1]) * d[1]) / (len * len)).clamp(0.0, 1.0);
            let q = [pa[0] + d[0] * t, pa[1] + d[1] * t];
            ((p[0] - q[0]).hypot(p[1] - q[1]), t * len)
        };
        let dash_factor = |s: f64| -> f64 {
            match dash {
                None => 1.0,
                Some(Dash { on, off }) => {
                    let period = on + off;
                    if period.is_nan() || period <= 0.0 {
                        return 1.0;
                    }
                    let m = (s + phase).rem_euclid(period);
                    if m < on {
                        (0.5 + m.min(on - m)).clamp(0.0, 1.0)
                    } else {
                        (0.5 - (m - on).min(period - m)).clamp(0.0, 1.0)
                    }
                }
            }
        };
        let mut plot = |x: i64, y: i64| {
            let p = [x as f64 + 0.5, y as f64 + 0.5];
            let (dist, s) = dist_along(p);
            let c = coverage(dist) * dash_factor(s);
            self.put(x, y, c as f32);
        };
        // Scan along the major axis; across it, the pixels within reach of the line.
        let x_major = d[0].abs() >= d[1].abs();
        let (major, minor) = if x_major { (0, 1) } else { (1, 0) };
        let cos = if len < 1e-12 {
            1.0
        } else {
            d[major].abs() / len
        };
        let across = reach / cos.max(1e-6) + 1.0;
        let m0 = (pa[major].min(pb[major]) - reach).floor() as i64;
        let m1 = (pa[major].max(pb[major]) + reach).ceil() as i64;
        for m in m0..=m1 {
            let c = m as f64 + 0.5;
            let t = if d[major].abs() < 1e-12 {
                0.0
            } else {
                ((c - pa[major]) / d[major]).clamp(0.0, 1.0)
            };
            let centre = pa[minor] + d[minor] * t;
            let lo = (centre - across.min(reach + len)).floor() as i64;
            let hi = (centre + across.min(reach + len)).ceil() as i64;
            for n in lo..=hi {
                if x_major {
                    plot(m, n);
                } else {
                    plot(n, m);
                }
            }
        }
    }

    /// A filled triangle, coverage by 4×4 supersampling.
    pub(crate) fn fill_triangle(&mut self, p: [[f64; 2]; 3]) {
        if p.iter().flatten().any(|v| !v.is_finite()) {
            return;
        }
        let area =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        if area.abs() < 1e-12 {
            return;
        }
        let sign = area.signum();
        let bb = Rect {
            x0: p[0][0].min(p[1][0]).min(p[2][0]),
            y0: p[0][1].min(p[1][1]).min(p[2][1]),
            x1: p[0][0].max(p[1][0]).max(p[2][0]),
            y1: p[0][1].max(p[1][1]).max(p[2][1]),
        };
        let clip = self.rect();
        if !bb.overlaps(&clip) {
            return;
        }
        let inside = |x: f64, y: f64| {
            (0..3).all(|k| {
                let (a, b) = (p[k], p[(k + 1) % 3]);
                sign * ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])) >= 0.0
            })
        };
        let (x0, x1) = (
            bb.x0.max(clip.x0).floor() as i64,
            bb.x1.min(clip.x1).ceil() as i64,
        );
        let (y0, y1) = (
            bb.y0.max(clip.y0).floor() as i64,
            bb.y1.min(clip.y1).ceil() as i64,
        );
        for y in y0..y1 {
            for x in x0..x1 {
                let mut n = 0u32;
                for sy in 0..4 {
                    for sx in 0..4 {
                        let fx = x as f64 + (f64::from(sx) + 0.5) / 4.0;
                        let fy = y as f64 + (f64::from(sy) + 0.5) / 4.0;
                        n += u32::from(inside(fx, fy));
                    }
                }
                self.put(x, y, n as f32 / 16.0);
            }
        }
    }

    /// Removes all coverage inside `r` (whole pixels whose centres lie in it).
    pub(crate) fn clear(&mut self, r: Rect) {
        if !r.is_finite() {
            return;
        }
        // Only the rows and columns near `r`; the exact test below decides.
        let near = |lo: f64, hi: f64, origin: i64, n: usize| {
            let a = ((lo - origin as f64).floor() - 1.0).clamp(0.0, n as f64) as usize;
            let b = ((hi - origin as f64).ceil() + 1.0).clamp(0.0, n as f64) as usize;
            a..b
        };
        let cols = near(r.x0, r.x1, self.x0, self.w);
        for row in near(r.y0, r.y1, self.y0, self.h) {
            let y = (self.y0 + row as i64) as f64 + 0.5;
            if y < r.y0 || y > r.y1 {
                continue;
            }
            for col in cols.clone() {
                let x = (self.x0 + col as i64) as f64 + 0.5;
                if x >= r.x0 && x <= r.x1 {
                    self.cov[row * self.w + col] = 0.0;
                }
            }
        }
    }

    /// A filled rectangle with corners rounded to `radius`, anti-aliased.
    pub(crate) fn fill_rounded_rect(&mut self, r: Rect, radius: f64) {
        if !r.is_finite() || r.width() <= 0.0 || r.height() <= 0.0 {
            return;
        }
        let radius = radius.clamp(0.0, r.width().min(r.height()) / 2.0);
        let (cx, cy) = ((r.x0 + r.x1) / 2.0, (r.y0 + r.y1) / 2.0);
        let (hx, hy) = (r.width() / 2.0 - radius, r.height() / 2.0 - radius);
        let clip = self.rect();
        let (x0, x1) = (
            r.x0.max(clip.x0).floor() as i64,
            r.x1.min(clip.x1).ceil() as i64,
        );
        let (y0, y1) = (
            r.y0.max(clip.y0).floor() as i64,
            r.y1.min(clip.y1).ceil() as i64,
        );
        for y in y0..y1 {
            for x in x0..x1 {
                // Signed distance to the rounded rectangle at the pixel centre.
                let qx = ((x as f64 + 0.5 - cx).abs() - hx).max(0.0);
                let qy = ((y as f64 + 0.5 - cy).abs() - hy).max(0.0);
                let sd = qx.hypot(qy) - radius;
                self.put(x, y, (0.5 - sd).clamp(0.0, 1.0) as f32);
            }
        }
    }

    /// The layer grown by a soft disc of radius `r` (for halos): each pixel gets the largest
    /// coverage within reach, faded over the disc's last pixel.
    pub(crate) fn dilated(&self, r: f64) -> Layer {
        let r = if r.is_finite() {
            r.clamp(0.0, 16.0)
        } else {
            0.0
        };
        let pad = r.ceil() + 1.0;
        let mut out = Layer::new(
            self.rect().grown(pad),
            self.limit.0 as u32,
            self.limit.1 as u32,
        );
        let reach = pad as i64;
        let mut offsets = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let w = (r + 0.5 - (dx as f64).hypot(dy as f64)).clamp(0.0, 1.0) as f32;
                if w > 0.0 {
                    offsets.push((dx, dy, w));
                }
            }
        }
        // Splat each covered pixel over the disc (cost ∝ covered pixels: thin strokes are
        // cheap however large their layer).
        self.for_each_covered(|x, y, c| {
            for &(dx, dy, w) in &offsets {
                out.put(x + dx, y + dy, c * w);
            }
        });
        out
    }

    /// Whether nothing is covered.
    #[cfg(test)]
    pub(crate) fn is_empty(&self) -> bool {
        self.cov.iter().all(|&c| c <= 0.0)
    }
}

/// Liang–Barsky: the parameter range `[t0, t1] ⊆ [0, 1]` of `a + t(b − a)` inside `r`.
fn clip_segment(a: [f64; 2], b: [f64; 2], r: Rect) -> Option<(f64, f64)> {
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], a[0] - r.x0),
        (d[0], r.x1 - a[0]),
        (-d[1], a[1] - r.y0),
        (d[1], r.y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// Rectangles already taken by annotations, so later labels can keep out of them.
#[derive(Clone, Debug, Default)]
pub(crate) struct Occupied {
    rects: Vec<Rect>,
}

impl Occupied {
    /// Whether `r` is clear of every taken rectangle (by `pad` pixels).
    pub(crate) fn is_free(&self, r: &Rect, pad: f64) -> bool {
        let g = r.grown(pad);
        self.rects.iter().all(|o| !o.overlaps(&g))
    }

    pub(crate) fn take(&mut self, r: Rect) {
        self.rects.push(r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trip_and_linear_blend() {
        for v in 0..=255u8 {
            assert_eq!(encode(decode(v)), v);
        }
        let mut img = RgbaImage::from_pixel(1, 1, image::Rgba([0, 0, 0, 255]));
        let mut c = Canvas::new(&mut img);
        c.blend(0, 0, Lin([1.0; 3]), 0.5);
        // Half the light of white: linear 0.5 is sRGB 188.
        assert_eq!(img.get_pixel(0, 0).0, [188, 188, 188, 255]);
    }

    #[test]
    fn blending_over_transparent_keeps_colour() {
        let mut img = RgbaImage::new(1, 1);
        Canvas::new(&mut img).blend(0, 0, Lin::srgb8(200, 100, 50), 0.5);
        assert_eq!(img.get_pixel(0, 0).0, [200, 100, 50, 128]);
    }

    #[test]
    fn stroke_coverage_sums_to_width() {
        let mut l = Layer::full(40, 40);
        l.stroke([2.0, 20.3], [38.0, 20.3], 2.0, None);
        // Across the line, coverage adds up to its width.
        let col: f32 = (0..40).map(|y| l.at(20, y)).sum();
        assert!((col - 2.0).abs() < 0.05, "{col}");
        // A diagonal line too, measured along a row (÷ √2 per unit of width).
        let mut d = Layer::full(40, 40);
        d.stroke([0.0, 0.0], [40.0, 40.0], 1.5, None);
        let row: f32 = (0..40).map(|x| d.at(x, 20)).sum();
        assert!((row - 1.5 * 2f32.sqrt()).abs() < 0.15, "{row}");
    }

    #[test]
    fn far_and_degenerate_strokes_are_clipped() {
        let mut l = Layer::full(10, 10);
        l.stroke([-1e15, 5.5], [1e15, 5.5], 1.0, None);
        assert!(l.at(0, 5) > 0.9 && l.at(9, 5) > 0.9);
        let mut e = Layer::full(10, 10);
        e.stroke([f64::NAN, 0.0], [1.0, 1.0], 1.0, None);
        e.stroke([50.0, 50.0], [60.0, 60.0], 1.0, None);
        e.fill_triangle([[0.0, 0.0], [f64::INFINITY, 1.0], [2.0, 2.0]]);
        assert!(e.is_empty());
        let mut dot = Layer::full(10, 10);
        dot.stroke([5.5, 5.5], [5.5, 5.5], 2.0, None);
        assert!(dot.at(5, 5) > 0.99);
        let mut none = Layer::full(0, 0);
        none.stroke([0.0, 0.0], [1.0, 1.0], 1.0, None);
        assert!(none.dilated(2.0).is_empty());
    }

    #[test]
    fn dashes_leave_gaps() {
        let mut l = Layer::full(40, 5);
        l.stroke(
            [0.0, 2.5],
            [40.0, 2.5],
            1.0,
            Some(Dash { on: 4.0, off: 4.0 }),
        );
        assert!(l.at(1, 2) > 0.9);
        assert!(l.at(5, 2) < 0.1);
        assert!(l.at(9, 2) > 0.9);
    }

    #[test]
    fn triangle_area() {
        let mut l = Layer::full(20, 20);
        l.fill_triangle([[2.0, 2.0], [18.0, 2.0], [2.0, 18.0]]);
        let sum: f32 = (0..20)
            .flat_map(|y| (0..20).map(move |x| (x, y)))
            .map(|(x, y)| l.at(x, y))
            .sum();
        // 128 px², the samples on the diagonal counted inside.
        assert!((sum - 128.0).abs() <= 2.0, "{sum}");
    }
}
