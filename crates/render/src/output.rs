//! The rendered image and its encodings (DESIGN.md "Outputs").
//!
//! [`Image`] keeps, per pixel, the linear premultiplied colour of the volume alone and the
//! accumulated transmittance `T_acc` per channel. EXR gets linear `R, G, B` and
//! `A = 1 − mean(T_acc)` as 32-bit floats; PNG gets the colour composited over a
//! [`Background`] (`color + T_acc ⊙ background`, per channel), sRGB-encoded to 8 bits.
//! The encoders return bytes; the caller writes them through a temporary file and a rename
//! (`tetcloud_io::atomic_write`), so no half-written file is ever left.

use std::io::Cursor;

use thiserror::Error;

/// An image could not be encoded.
#[derive(Debug, Error)]
pub enum OutputError {
    /// The EXR encoder failed.
    #[error("EXR encoding failed: {0}")]
    Exr(#[from] exr::error::Error),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Png(#[from] image::ImageError),
}

/// What the PNG shows behind the cloud.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Background {
    /// A uniform linear-RGB colour.
    Color([f64; 3]),
    /// A grey checkerboard of `size`-pixel squares.
    Checker {
        /// Square edge in pixels (≥ 1).
        size: u32,
    },
}

impl Default for Background {
    fn default() -> Self {
        Background::Color([0.0; 3])
    }
}

impl Background {
    /// Linear colour behind pixel `(i, j)`.
    #[must_use]
    pub fn at(&self, i: u32, j: u32) -> [f64; 3] {
        match *self {
            Background::Color(c) => c,
            Background::Checker { size } => {
                let s = size.max(1);
                let light = (i / s + j / s).is_multiple_of(2);
                // sRGB 0.8 and 0.55.
                [if light { 0.604 } else { 0.263 }; 3]
            }
        }
    }
}

/// Linear → sRGB transfer, `x` in `[0, 1]`.
#[must_use]
pub fn srgb_encode(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// The 8-bit sRGB code of linear `x`: `(srgb_encode(x) · 255).round()`, bit for bit, from the
/// table of the 255 inputs where the code steps up (bisected once from that very formula)
/// instead of a `powf` per channel. NaN gives 0, as the formula does.
#[must_use]
#[inline]
pub fn srgb8(x: f64) -> u8 {
    if x.is_nan() || x <= 0.0 {
        return 0;
    }
    if x >= 1.0 {
        return 255;
    }
    let tables = srgb8_tables();
    // The code at the start of `x`'s bucket (`x · BUCKETS` is exact: a power of two), then up
    // the steps inside it: at most one, as no bucket holds two.
    let mut code = tables.bucket_start[(x * SRGB8_BUCKETS as f64) as usize];
    while code < 255 && tables.steps[usize::from(code)] <= x {
        code += 1;
    }
    code
}

/// Buckets of `[0, 1)` in [`srgb8`]'s second table: fine enough that none holds two steps
/// (the steepest part, near 0, climbs 12.92 · 255 codes per unit).
const SRGB8_BUCKETS: usize = 4096;

/// [`srgb8`]'s tables.
struct Srgb8Tables {
    /// `steps[k − 1]`: the least `x ∈ [0, 1]` whose code is at least `k`.
    steps: [f64; 255],
    /// The code at `b / SRGB8_BUCKETS`.
    bucket_start: Vec<u8>,
}

/// The formula [`srgb8`] tabulates.
fn srgb8_formula(x: f64) -> u8 {
    (srgb_encode(x) * 255.0).round() as u8
}

/// The steps are bisected over the bit patterns of positive `f64`s, which increase with the
/// value; the formula only rises with `x`, so the tables give its answer everywhere (tested
/// on both sides of every step).
fn srgb8_tables() -> &'static Srgb8Tables {
    static TABLES: std::sync::OnceLock<Srgb8Tables> = std::sync::OnceLock::new();
    TABLES.get_or_init(|| {
        let steps = std::array::from_fn(|k| {
            let code = k as u8 + 1;
            let (mut lo, mut hi) = (0f64.to_bits(), 1f64.to_bits());
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if srgb8_formula(f64::from_bits(mid)) >= code {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            f64::from_bits(hi)
        });
        let bucket_start = (0..SRGB8_BUCKETS)
            .map(|b| srgb8_formula(b as f64 / SRGB8_BUCKETS as f64))
            .collect();
        Srgb8Tables {
            steps,
            bucket_start,
        }
    })
}

/// One row of a tile of an [`Image`]: colour and transmittance.
pub(crate) type TileRow<'a> = (&'a mut [[f64; 3]], &'a mut [[f64; 3]]);

/// A rendered frame: premultiplied linear colour and accumulated transmittance per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    width: u32,
    height: u32,
    color: Vec<[f64; 3]>,
    trans: Vec<[f64; 3]>,
}

impl Image {
    /// An empty (fully transparent) image.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        Self::filled(width, height, 1.0)
    }

    /// Black, with transmittance `t` in every channel.
    fn filled(width: u32, height: u32, t: f64) -> Self {
        let n = width as usize * height as usize;
        Self {
            width,
            height,
            color: vec![[0.0; 3]; n],
            trans: vec![[t; 3]; n],
        }
    }

    /// An image whose every pixel is about to be written (zeroed memory is mapped lazily, so
    /// the tile workers that write it also take its page faults, in parallel).
    pub(crate) fn zeroed(width: u32, height: u32) -> Self {
        Self::filled(width, height, 0.0)
    }

    /// The image `n` times smaller along each axis, each pixel the mean of its `n×n` block's
    /// linear premultiplied colour and transmittance (the samples of `RenderOptions::samples`).
    /// Partial blocks at the right and bottom edges are averaged over the pixels they have.
    #[must_use]
    pub fn downsample(&self, n: u32) -> Image {
        if n <= 1 {
            return self.clone();
        }
        let (w, h) = (self.width.div_ceil(n), self.height.div_ceil(n));
        let mut out = Image::filled(w, h, 0.0);
        for j in 0..h {
            for i in 0..w {
                let (mut c, mut t, mut count) = ([0.0f64; 3], [0.0f64; 3], 0.0f64);
                for y in j * n..((j + 1) * n).min(self.height) {
                    for x in i * n..((i + 1) * n).min(self.width) {
                        let k = self.idx(x, y);
                        for ch in 0..3 {
                            c[ch] += self.color[k][ch];
                            t[ch] += self.trans[k][ch];
                        }
                        count += 1.0;
                    }
                }
                let k = out.idx(i, j);
                out.color[k] = c.map(|x| x / count);
                out.trans[k] = t.map(|x| x / count);
            }
        }
        out
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    #[inline]
    fn idx(&self, i: u32, j: u32) -> usize {
        j as usize * self.width as usize + i as usize
    }

    /// Sets one pixel (tests).
    #[cfg(test)]
    pub(crate) fn set(&mut self, i: u32, j: u32, color: [f64; 3], trans: [f64; 3]) {
        let k = self.idx(i, j);
        self.color[k] = color;
        self.trans[k] = trans;
    }

    /// The image cut into square tiles of edge `ts` (row-major tile order), each as its rows
    /// of colour and transmittance, so that tiles can be written in parallel.
    pub(crate) fn tiles_mut(&mut self, ts: u32) -> Vec<Vec<TileRow<'_>>> {
        let (w, ts) = (self.width as usize, ts as usize);
        let tx = w.div_ceil(ts);
        let ty = (self.height as usize).div_ceil(ts);
        let mut tiles: Vec<Vec<TileRow<'_>>> = (0..tx * ty).map(|_| Vec::new()).collect();
        for (y, (c, t)) in self
            .color
            .chunks_mut(w)
            .zip(self.trans.chunks_mut(w))
            .enumerate()
        {
            for (k, pair) in c.chunks_mut(ts).zip(t.chunks_mut(ts)).enumerate() {
                tiles[(y / ts) * tx + k].push(pair);
            }
        }
        tiles
    }

    /// Premultiplied linear colour of pixel `(i, j)`.
    #[must_use]
    pub fn color(&self, i: u32, j: u32) -> [f64; 3] {
        self.color[self.idx(i, j)]
    }

    /// Accumulated transmittance `T_acc` of pixel `(i, j)`.
    #[must_use]
    pub fn transmittance(&self, i: u32, j: u32) -> [f64; 3] {
        self.trans[self.idx(i, j)]
    }

    /// `A = 1 − mean(T_acc)`.
    #[must_use]
    pub fn alpha(&self, i: u32, j: u32) -> f64 {
        let t = self.transmittance(i, j);
        1.0 - (t[0] + t[1] + t[2]) / 3.0
    }

    /// Premultiplied `[R, G, B, A]` as stored in the EXR.
    #[must_use]
    pub fn rgba(&self, i: u32, j: u32) -> [f32; 4] {
        let c = self.color(i, j);
        [
            c[0] as f32,
            c[1] as f32,
            c[2] as f32,
            self.alpha(i, j) as f32,
        ]
    }

    /// Linear colour composited over the background.
    #[must_use]
    pub fn over(&self, i: u32, j: u32, bg: &Background) -> [f64; 3] {
        let (c, t, b) = (self.color(i, j), self.transmittance(i, j), bg.at(i, j));
        std::array::from_fn(|k| c[k] + t[k] * b[k])
    }

    /// sRGB 8-bit pixels composited over the background, row-major RGB.
    #[must_use]
    pub fn to_srgb8(&self, bg: &Background) -> Vec<u8> {
        use rayon::prelude::*;
        let mut out = vec![0u8; self.color.len() * 3];
        let row = self.width as usize * 3;
        if row == 0 {
            return out;
        }
        out.par_chunks_mut(row).enumerate().for_each(|(j, line)| {
            for (i, px) in line.chunks_exact_mut(3).enumerate() {
                let c = self.over(i as u32, j as u32, bg);
                for (o, x) in px.iter_mut().zip(c) {
                    *o = srgb8(x);
                }
            }
        });
        out
    }

    /// The image as an EXR file (linear premultiplied RGBA, f32; RLE-compressed tiles in
    /// increasing order, so that equal images give equal bytes).
    pub fn to_exr_bytes(&self) -> Result<Vec<u8>, OutputError> {
        use exr::prelude::{
            Encoding, Image as ExrImage, LineOrder, SpecificChannels, Vec2, WritableImage,
        };
        let channels = SpecificChannels::rgba(|Vec2(x, y): Vec2<usize>| {
            let p = self.rgba(x as u32, y as u32);
            (p[0], p[1], p[2], p[3])
        });
        // The crate's fast lossless encoding, with the tiles written in increasing order: the
        // default order is whichever tile a worker finishes first, so the bytes (not the
        // pixels) would change from run to run.
        let encoding = Encoding {
            line_order: LineOrder::Increasing,
            ..Encoding::FAST_LOSSLESS
        };
        let img = ExrImage::from_encoded_channels(
            (self.width as usize, self.height as usize),
            encoding,
            channels,
        );
        let mut buf = Cursor::new(Vec::new());
        img.write().to_buffered(&mut buf)?;
        Ok(buf.into_inner())
    }

    /// The image composited over `bg` as an sRGB PNG file.
    pub fn to_png_bytes(&self, bg: &Background) -> Result<Vec<u8>, OutputError> {
        let mut buf = Cursor::new(Vec::new());
        image::write_buffer_with_format(
            &mut buf,
            &self.to_srgb8(bg),
            self.width,
            self.height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )?;
        Ok(buf.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb8_table_is_the_formula() {
        use rand::{Rng, SeedableRng};
        let steps = &srgb8_tables().steps;
        for w in steps.windows(2) {
            let next_bucket = ((w[0] * SRGB8_BUCKETS as f64).floor() + 1.0) / SRGB8_BUCKETS as f64;
            assert!(w[1] >= next_bucket, "two steps in one bucket at {}", w[0]);
        }
        for (k, &step) in steps.iter().enumerate() {
            let below = f64::from_bits(step.to_bits() - 1);
            assert_eq!(srgb8(step), srgb8_formula(step), "step {k}");
            assert_eq!(srgb8(below), srgb8_formula(below), "below step {k}");
            assert_eq!(srgb8_formula(step), k as u8 + 1);
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200_000 {
            let x: f64 = rng.gen_range(-0.1..1.1);
            assert_eq!(srgb8(x), srgb8_formula(x), "{x}");
        }
        for x in [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            0.0,
            1.0,
            1e-300,
        ] {
            assert_eq!(srgb8(x), srgb8_formula(x), "{x}");
        }
    }

    #[test]
    fn exr_round_trip() {
        use exr::prelude::*;
        let mut img = super::Image::new(3, 2);
        img.set(1, 1, [0.25, 0.5, 0.125], [0.5, 0.25, 1.0]);
        let bytes = img.to_exr_bytes().unwrap();
        let read = read()
            .no_deep_data()
            .largest_resolution_level()
            .rgba_channels(
                |res, _| vec![[0f32; 4]; res.width() * res.height()],
                |px: &mut Vec<[f32; 4]>, pos, (r, g, b, a): (f32, f32, f32, f32)| {
                    px[pos.y() * 3 + pos.x()] = [r, g, b, a];
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(std::io::Cursor::new(bytes))
            .unwrap();
        let px = &read.layer_data.channel_data.pixels;
        assert_eq!(px[4], img.rgba(1, 1));
        assert!((px[4][3] - 0.416_666_7).abs() < 1e-6);
        assert_eq!(px[0], [0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn png_composites_over_background() {
        let mut img = Image::new(2, 1);
        img.set(0, 0, [0.5, 0.0, 0.0], [0.5, 1.0, 1.0]);
        let bg = Background::Color([1.0, 0.0, 1.0]);
        let rgb = img.to_srgb8(&bg);
        assert_eq!(&rgb[..3], &[255, 0, 255]);
        assert_eq!(&rgb[3..], &[255, 0, 255]);
        assert!(img
            .to_png_bytes(&Background::Checker { size: 4 })
            .unwrap()
            .starts_with(b"\x89PNG"));
        assert!((srgb_encode(0.5) - 0.735_356_983).abs() < 1e-6);
    }
}
