//! The orientation triad: three arrows in a corner of the image along the directions in which
//! the data's x, y and z grow (a negative display factor turns its arrow round), seen with the
//! camera's orientation (no perspective: the triad shows directions, not positions). Arrows
//! pointing away from the viewer are drawn first, so the nearer ones lie on top; an arrow seen
//! almost end-on is only a dot with its letter.

use tetcloud_geom::DVec3;

use crate::axes::{Axes, Corner, Projector};
use crate::canvas::{Layer, Lin, Rect};
use crate::text::Text;
use crate::{Axis, Ctx, LabelKind};

/// The arrows' colours: x red, y green, z blue, light enough to read on black.
fn axis_color(a: Axis) -> Lin {
    match a {
        Axis::X => Lin::srgb8(240, 100, 88),
        Axis::Y => Lin::srgb8(118, 210, 96),
        Axis::Z => Lin::srgb8(100, 160, 255),
    }
}

/// A short label for the triad: the axis name when it has at most 3 characters, else the
/// letter.
fn triad_label(axes: &Axes, a: Axis) -> String {
    let name = axes.names[a.index()].trim();
    if !name.is_empty() && name.chars().count() <= 3 {
        name.to_string()
    } else {
        ["x", "y", "z"][a.index()].to_string()
    }
}

/// The triad's arrow length and the room for its letters, in pixels.
fn sizes(cx: &Ctx<'_>) -> (f64, f64) {
    (cx.m.u(24.0), f64::from(cx.m.px) * 1.3)
}

/// The square the triad takes in `corner`; `None` when the image is too small for it.
pub(crate) fn square(cx: &Ctx<'_>, corner: Corner) -> Option<Rect> {
    let (w, h) = (f64::from(cx.canvas.width()), f64::from(cx.canvas.height()));
    let (radius, room) = sizes(cx);
    let margin = cx.m.u(10.0);
    let half = radius + room;
    if 2.0 * half > 0.3 * w.min(h) {
        return None;
    }
    let c = match corner {
        Corner::BottomLeft => [margin + half, h - margin - half],
        Corner::BottomRight => [w - margin - half, h - margin - half],
        Corner::TopLeft => [margin + half, margin + half],
        Corner::TopRight => [w - margin - half, margin + half],
    };
    Some(Rect::centred(c[0], c[1], 2.0 * half, 2.0 * half))
}

/// Draws the triad in `square` (from [`square`]) unless something was placed there.
pub(crate) fn draw(cx: &mut Ctx<'_>, proj: &Projector, axes: &Axes, square: Rect) {
    let m = cx.m;
    if !cx.occupied.is_free(&square, 0.0) {
        return;
    }
    let (radius, _) = sizes(cx);
    let cxy = [(square.x0 + square.x1) / 2.0, (square.y0 + square.y1) / 2.0];
    let cam = proj.camera();
    let mut arrows: Vec<(Axis, [f64; 2], f64)> = Axis::ALL
        .iter()
        .map(|&a| {
            let mut e = DVec3::ZERO;
            e[a.index()] = axes.factor(a.index()).signum();
            let v = [e.dot(cam.right()), -e.dot(cam.true_up())];
            (a, v, e.dot(cam.forward()))
        })
        .collect();
    // Farthest first.
    arrows.sort_by(|p, q| q.2.total_cmp(&p.2));
    let (iw, ih) = (cx.canvas.width(), cx.canvas.height());
    let shaft = m.stroke(1.8, 1.2);
    let head_len = m.u(7.0);
    let head_half = m.u(3.6);
    let style = |c: Lin| m.text_style(c, m.px);
    for (a, v, _) in &arrows {
        let len = v[0].hypot(v[1]);
        let color = axis_color(*a);
        let mut layer = Layer::new(square.grown(2.0), iw, ih);
        let tip = [cxy[0] + v[0] * radius, cxy[1] + v[1] * radius];
        let dir = if len > 1e-9 {
            [v[0] / len, v[1] / len]
        } else {
            [0.0, 0.0]
        };
        if len * radius > head_len * 1.2 {
            let base = [tip[0] - dir[0] * head_len, tip[1] - dir[1] * head_len];
            layer.stroke(cxy, base, shaft, None);
            let nrm = [-dir[1], dir[0]];
            layer.fill_triangle([
                tip,
                [base[0] + nrm[0] * head_half, base[1] + nrm[1] * head_half],
                [base[0] - nrm[0] * head_half, base[1] - nrm[1] * head_half],
            ]);
        } else {
            // Seen end-on: a dot.
            layer.stroke(cxy, cxy, shaft * 2.5, None);
        }
        cx.canvas.composite(&layer.dilated(1.3), Lin::BLACK, 0.75);
        cx.canvas.composite(&layer, color, 1.0);
        // The letter beyond the tip (or beside the dot).
        let text = Text::new(&triad_label(axes, *a), m.px);
        let (tw, th) = (text.width(), text.height());
        let away = if len * radius > head_len * 1.2 {
            dir
        } else {
            [
                std::f64::consts::FRAC_1_SQRT_2,
                -std::f64::consts::FRAC_1_SQRT_2,
            ]
        };
        let reach = m.u(3.0) + (tw / 2.0 * away[0].abs() + th / 2.0 * away[1].abs());
        let at = if len * radius > head_len * 1.2 {
            tip
        } else {
            cxy
        };
        let c = [at[0] + away[0] * reach, at[1] + away[1] * reach];
        cx.label(
            &text,
            c[0] - tw / 2.0,
            c[1] - th / 2.0,
            LabelKind::TriadAxis(*a),
            &style(color),
            0.0,
        );
    }
    cx.occupied.take(square);
    cx.drawn.triad = Some(square);
}
