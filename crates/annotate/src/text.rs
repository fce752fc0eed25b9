//! Text: the bundled DejaVu Sans through `ab_glyph`, laid out on one line with kerning, drawn
//! as a coverage layer with an optional dark halo.
//!
//! A [`Text`] knows its *ink* box — the union of its glyphs' pixel bounds — so labels are
//! placed by what is visible (digits centred on their tick, not their line box). Drawing puts
//! the pen on whole pixels, so baselines and stems land on the pixel grid the same way for every
//! label. The halo is the text's coverage dilated by a soft disc (about a tenth of the text
//! height, at least one pixel), composited dark under the light text, so labels read over a
//! bright cloud as well as over a black background.

use ab_glyph::{point, Font, FontRef, Glyph, PxScale, ScaleFont};
use std::sync::OnceLock;

use crate::canvas::{Canvas, Layer, Lin, Rect};

/// DejaVu Sans 2.37 (Debian `fonts-dejavu-core`); licence in `fonts/LICENSE-DejaVu.txt`.
static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
}

/// How a piece of text is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TextStyle {
    /// Line height in pixels (ascent + descent; DejaVu's em is 0.86 of it).
    pub px: f32,
    pub color: Lin,
    /// Dark halo behind the text: colour, opacity, radius in pixels.
    pub halo: Option<(Lin, f32, f64)>,
}

/// One line of text, laid out with its pen at `(0, 0)` on the baseline.
#[derive(Clone, Debug)]
pub(crate) struct Text {
    text: String,
    px: f32,
    glyphs: Vec<Glyph>,
    /// Ink box relative to the pen.
    ink: Rect,
}

impl Text {
    /// Lays out `text` at line height `px`.
    pub(crate) fn new(text: &str, px: f32) -> Self {
        let mut glyphs = Vec::new();
        let mut ink: Option<Rect> = None;
        if let Some(font) = font() {
            let scale = PxScale::from(px.clamp(1.0, 1000.0));
            let sf = font.as_scaled(scale);
            let mut x = 0.0f32;
            let mut prev = None;
            for ch in text.chars() {
                let id = sf.glyph_id(ch);
                if let Some(p) = prev {
                    x += sf.kern(p, id);
                }
                let g = id.with_scale_and_position(scale, point(x, 0.0));
                x += sf.h_advance(id);
                prev = Some(id);
                if let Some(og) = font.outline_glyph(g.clone()) {
                    let b = og.px_bounds();
                    let r = Rect {
                        x0: f64::from(b.min.x),
                        y0: f64::from(b.min.y),
                        x1: f64::from(b.max.x),
                        y1: f64::from(b.max.y),
                    };
                    ink = Some(ink.map_or(r, |i| i.union(&r)));
                }
                glyphs.push(g);
            }
        }
        Self {
            text: text.to_string(),
            px,
            glyphs,
            ink: ink.unwrap_or(Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 0.0,
                y1: 0.0,
            }),
        }
    }

    /// The text itself.
    pub(crate) fn as_str(&self) -> &str {
        &self.text
    }

    /// The line height it was laid out at.
    pub(crate) fn px(&self) -> f32 {
        self.px
    }

    /// Ink width.
    pub(crate) fn width(&self) -> f64 {
        self.ink.width()
    }

    /// Ink height.
    pub(crate) fn height(&self) -> f64 {
        self.ink.height()
    }

    /// The ink box when its top-left corner is placed at `(x, y)` (snapped as drawing does).
    pub(crate) fn placed(&self, x: f64, y: f64) -> Rect {
        let (ox, oy) = self.pen(x, y);
        Rect {
            x0: ox + self.ink.x0,
            y0: oy + self.ink.y0,
            x1: ox + self.ink.x1,
            y1: oy + self.ink.y1,
        }
    }

    /// The whole-pixel pen position that puts the ink's top-left corner at about `(x, y)`.
    fn pen(&self, x: f64, y: f64) -> (f64, f64) {
        ((x - self.ink.x0).round(), (y - self.ink.y0).round())
    }

    /// Draws the text with its ink's top-left corner at about `(x, y)`; returns the ink box.
    pub(crate) fn draw(&self, canvas: &mut Canvas<'_>, x: f64, y: f64, style: &TextStyle) -> Rect {
        let placed = self.placed(x, y);
        let Some(font) = font() else {
            return placed;
        };
        // Off the image (or NaN): nothing to rasterize, and f32 glyph positions far away
        // would lose their precision.
        if !placed.grown(2.0).overlaps(&canvas.bounds()) {
            return placed;
        }
        let (ox, oy) = self.pen(x, y);
        let (w, h) = (canvas.width(), canvas.height());
        let mut layer = Layer::new(placed.grown(1.0), w, h);
        for g in &self.glyphs {
            let mut g = g.clone();
            g.position = point(g.position.x + ox as f32, g.position.y + oy as f32);
            if let Some(og) = font.outline_glyph(g) {
                let b = og.px_bounds();
                let (bx, by) = (b.min.x as i64, b.min.y as i64);
                og.draw(|gx, gy, c| layer.put(bx + i64::from(gx), by + i64::from(gy), c));
            }
        }
        if let Some((color, alpha, radius)) = style.halo {
            canvas.composite(&layer.dilated(radius), color, alpha);
        }
        canvas.composite(&layer, style.color, 1.0);
        placed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::RgbaImage;

    #[test]
    fn the_bundled_font_loads_and_measures() {
        assert!(font().is_some());
        let t = Text::new("0.5", 14.0);
        assert!(t.width() > 10.0 && t.width() < 30.0, "{}", t.width());
        // Digits: about 0.73 em tall, the em being 0.86 of the line height.
        assert!(t.height() > 8.0 && t.height() < 12.0, "{}", t.height());
        let wide = Text::new("0.5000", 14.0);
        assert!(wide.width() > t.width());
        let empty = Text::new("", 14.0);
        assert_eq!(empty.width(), 0.0);
    }

    #[test]
    fn drawing_lands_in_the_ink_box_and_clips() {
        let mut img = RgbaImage::from_pixel(60, 30, image::Rgba([0, 0, 0, 255]));
        let t = Text::new("42", 14.0);
        let style = TextStyle {
            px: 14.0,
            color: Lin([1.0; 3]),
            halo: None,
        };
        let r = t.draw(&mut Canvas::new(&mut img), 10.0, 8.0, &style);
        for (x, y, p) in img.enumerate_pixels() {
            let inside = f64::from(x) >= r.x0 - 1.0
                && f64::from(x) < r.x1 + 1.0
                && f64::from(y) >= r.y0 - 1.0
                && f64::from(y) < r.y1 + 1.0;
            if !inside {
                assert_eq!(p.0, [0, 0, 0, 255], "({x}, {y})");
            }
        }
        assert!(img.pixels().any(|p| p.0[0] > 250));
        // Half outside: no panic, the visible part drawn.
        let mut small = RgbaImage::new(8, 8);
        t.draw(&mut Canvas::new(&mut small), -5.0, -3.0, &style);
        t.draw(&mut Canvas::new(&mut small), 1e12, f64::NAN, &style);
    }
}
