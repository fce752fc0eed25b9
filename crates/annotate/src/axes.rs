//! The data's bounding box: its 12 edges, ticks in data units along three of them, and the
//! axis names.
//!
//! **Edges.** A face of the box faces the eye when the eye lies on the outer side of its plane
//! (perspective) or when the view direction points into it (orthographic). An edge is *hidden*
//! when both its faces turn away: it lies behind the box, and is drawn dashed and dimmer. The
//! box is thin, light and semi-transparent, over a faint dark rim, so it reads over the cloud
//! without hiding it. Edges are clipped to the half-space in front of the eye before they are
//! projected, so an eye inside or close to the box is fine.
//!
//! **Labelled edges.** Of the four edges along each axis, the candidates are the *silhouette*
//! edges (one face towards the eye, one away), which lie on the outline of the box, so labels
//! placed outwards from them stay outside it. Of those, an edge running mostly across the
//! screen takes the lowest, one running mostly up and down the leftmost: the familiar look of
//! axes along the bottom and the left side. The ticks are nice values of the data coordinate
//! `data = world / scale` (per axis: the display factors the view applied), as many as fit along
//! the edge's projected length with their labels' extent along the edge. Labels sit outwards, on
//! the side away from the box's projected centre, perpendicular to the edge; the axis name goes
//! beyond them, at the middle of the edge or nearby, or past one of its ends when there is no
//! room beside it. Any label that would overlap an earlier
//! one (legend, triad, another axis) or leave the image is dropped.

use tetcloud_geom::DVec3;
use tetcloud_render::Camera;

use crate::canvas::{Dash, Layer, Lin, Rect};
use crate::text::Text;
use crate::ticks::linear_ticks;
use crate::{label_color, Axis, Ctx, LabelKind};

/// A corner of the image, for the orientation triad.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Corner {
    /// Bottom left (the default).
    #[default]
    BottomLeft,
    /// Bottom right.
    BottomRight,
    /// Top left.
    TopLeft,
    /// Top right.
    TopRight,
}

/// The data's bounding box in world units, how world maps back to data units, and the axis
/// names.
#[derive(Clone, Debug, PartialEq)]
pub struct Axes {
    /// Lower corner, world units.
    pub world_min: DVec3,
    /// Upper corner, world units.
    pub world_max: DVec3,
    /// Display scale factors: `world = data × scale` per axis (negative flips an axis; zero or
    /// non-finite factors count as 1).
    pub scale: DVec3,
    /// Axis names (the x, y, z column names).
    pub names: [String; 3],
    /// Where the orientation triad goes; `None`: no triad.
    pub triad: Option<Corner>,
}

impl Axes {
    /// The box from `world_min` to `world_max`, data = world, axes named `x`, `y`, `z`, triad
    /// at the bottom left.
    ///
    /// ```
    /// use tetcloud_annotate::Axes;
    /// use tetcloud_geom::DVec3;
    /// let axes = Axes::new(DVec3::ZERO, DVec3::ONE).with_names("lon", "lat", "depth");
    /// assert_eq!(axes.names[2], "depth");
    /// ```
    #[must_use]
    pub fn new(world_min: DVec3, world_max: DVec3) -> Self {
        Self {
            world_min,
            world_max,
            scale: DVec3::ONE,
            names: ["x".into(), "y".into(), "z".into()],
            triad: Some(Corner::BottomLeft),
        }
    }

    /// The box of data bounds `data_min..data_max` shown with display factors `scale`
    /// (`world = data × scale`).
    ///
    /// ```
    /// use tetcloud_annotate::Axes;
    /// use tetcloud_geom::DVec3;
    /// // Pressure grows downwards: z flipped and shrunk.
    /// let axes = Axes::from_data(
    ///     DVec3::new(0.0, 0.0, 0.0), DVec3::new(10.0, 10.0, 1000.0), DVec3::new(1.0, 1.0, -0.01),
    /// );
    /// assert_eq!(axes.world_min.z, -10.0);
    /// assert_eq!(axes.world_max.z, 0.0);
    /// ```
    #[must_use]
    pub fn from_data(data_min: DVec3, data_max: DVec3, scale: DVec3) -> Self {
        let (a, b) = (data_min * scale, data_max * scale);
        Self {
            scale,
            ..Self::new(a.min(b), a.max(b))
        }
    }

    /// With axis names.
    #[must_use]
    pub fn with_names(mut self, x: &str, y: &str, z: &str) -> Self {
        self.names = [x.into(), y.into(), z.into()];
        self
    }

    /// With the triad in `corner`, or none.
    #[must_use]
    pub fn with_triad(mut self, corner: Option<Corner>) -> Self {
        self.triad = corner;
        self
    }

    /// The display factor of axis `a` (1 where the given one is zero or not finite).
    pub(crate) fn factor(&self, a: usize) -> f64 {
        let s = self.scale[a];
        if s.is_finite() && s != 0.0 {
            s
        } else {
            1.0
        }
    }
}

/// World → image pixels through the camera, scaled when the image's size differs from the
/// camera's.
pub(crate) struct Projector {
    cam: Camera,
    sx: f64,
    sy: f64,
}

impl Projector {
    pub(crate) fn new(cam: &Camera, width: u32, height: u32) -> Self {
        Self {
            cam: *cam,
            sx: f64::from(width) / f64::from(cam.width()),
            sy: f64::from(height) / f64::from(cam.height()),
        }
    }

    pub(crate) fn camera(&self) -> &Camera {
        &self.cam
    }

    fn to_image(&self, c: DVec3) -> Option<[f64; 2]> {
        let s = self.cam.camera_to_screen(c);
        let p = [s[0] * self.sx, s[1] * self.sy];
        (p[0].is_finite() && p[1].is_finite()).then_some(p)
    }

    /// The pixel position of a world point in front of the eye (`z_c ≥ near`).
    pub(crate) fn point(&self, p: DVec3, near: f64) -> Option<[f64; 2]> {
        let c = self.cam.world_to_camera(p);
        if self.cam.is_perspective() && (c.z.is_nan() || c.z < near) {
            return None;
        }
        self.to_image(c)
    }

    /// A world segment clipped to `z_c ≥ near` (perspective) and projected.
    pub(crate) fn segment(&self, a: DVec3, b: DVec3, near: f64) -> Option<([f64; 2], [f64; 2])> {
        let (mut ca, mut cb) = (self.cam.world_to_camera(a), self.cam.world_to_camera(b));
        if self.cam.is_perspective() {
            let behind = |z: f64| z.is_nan() || z < near;
            if behind(ca.z) && behind(cb.z) {
                return None;
            }
            if ca.z < near {
                ca = ca + (cb - ca) * ((near - ca.z) / (cb.z - ca.z));
            } else if cb.z < near {
                cb = cb + (ca - cb) * ((near - cb.z) / (ca.z - cb.z));
            }
        }
        Some((self.to_image(ca)?, self.to_image(cb)?))
    }

    /// Whether the face through `p` with outward normal `n` faces the eye.
    pub(crate) fn faces_eye(&self, p: DVec3, n: DVec3) -> bool {
        if self.cam.is_perspective() {
            (self.cam.eye() - p).dot(n) > 0.0
        } else {
            self.cam.forward().dot(n) < 0.0
        }
    }
}

/// The sanitised box.
struct BoxGeom {
    lo: DVec3,
    hi: DVec3,
    /// `z_c` below which points count as behind the eye.
    near: f64,
}

impl BoxGeom {
    fn new(axes: &Axes) -> Option<Self> {
        let (a, b) = (axes.world_min, axes.world_max);
        if !a.is_finite() || !b.is_finite() {
            return None;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let size = (hi - lo).length();
        let near = (size.max(lo.abs().max(hi.abs()).max_element()) * 1e-9).max(1e-300);
        Some(Self { lo, hi, near })
    }

    /// Corner `k`: bit `a` of `k` picks the upper bound on axis `a`.
    fn corner(&self, k: usize) -> DVec3 {
        DVec3::new(
            if k & 1 == 0 { self.lo.x } else { self.hi.x },
            if k & 2 == 0 { self.lo.y } else { self.hi.y },
            if k & 4 == 0 { self.lo.z } else { self.hi.z },
        )
    }

    fn centre(&self) -> DVec3 {
        self.lo * 0.5 + self.hi * 0.5
    }
}

/// One box edge: its corners and how its two faces turn.
#[derive(Clone, Copy, Debug)]
struct Edge {
    axis: usize,
    from: usize,
    to: usize,
    /// Faces towards the eye: 0, 1 or 2.
    front_faces: u8,
}

fn edges(b: &BoxGeom, proj: &Projector) -> Vec<Edge> {
    let faces_eye = |axis: usize, upper: bool| {
        let mut n = DVec3::ZERO;
        n[axis] = if upper { 1.0 } else { -1.0 };
        let p = if upper { b.hi } else { b.lo };
        proj.faces_eye(p, n)
    };
    let mut out = Vec::with_capacity(12);
    for axis in 0..3 {
        let (o1, o2) = ((axis + 1) % 3, (axis + 2) % 3);
        for (u1, u2) in [(false, false), (true, false), (true, true), (false, true)] {
            let base = (usize::from(u1) << o1) | (usize::from(u2) << o2);
            out.push(Edge {
                axis,
                from: base,
                to: base | (1 << axis),
                front_faces: u8::from(faces_eye(o1, u1)) + u8::from(faces_eye(o2, u2)),
            });
        }
    }
    out
}

/// The box as drawn: its geometry, edges and projected centre, for the labels that follow.
pub(crate) struct Drawn {
    b: BoxGeom,
    edges: Vec<Edge>,
    centre: [f64; 2],
}

/// Draws the box's 12 edges, except inside the `keep_out` rectangles (the legend's panel); `None` when the box is not finite or entirely behind the eye.
pub(crate) fn draw_box(
    cx: &mut Ctx<'_>,
    proj: &Projector,
    axes: &Axes,
    keep_out: &[Rect],
) -> Option<Drawn> {
    let b = BoxGeom::new(axes)?;
    let edges = edges(&b, proj);
    draw_edges(cx, proj, &b, &edges, keep_out);
    let centre = proj.point(b.centre(), b.near).or_else(|| {
        let pts: Vec<[f64; 2]> = (0..8)
            .filter_map(|k| proj.point(b.corner(k), b.near))
            .collect();
        let n = pts.len() as f64;
        (n > 0.0).then(|| {
            let s = pts
                .iter()
                .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
            [s[0] / n, s[1] / n]
        })
    })?;
    Some(Drawn { b, edges, centre })
}

/// Ticks, tick labels and axis names along one chosen edge per axis.
pub(crate) fn draw_labels(cx: &mut Ctx<'_>, proj: &Projector, axes: &Axes, drawn: &Drawn) {
    // Tick marks reach out from the box's projection by a tick length.
    let corners = (0..8).filter_map(|k| proj.point(drawn.b.corner(k), drawn.b.near));
    let extent = corners.fold(None, |acc: Option<Rect>, p| {
        let r = Rect::centred(p[0], p[1], 0.0, 0.0);
        Some(acc.map_or(r, |a| a.union(&r)))
    });
    let Some(extent) = extent else {
        return;
    };
    let (w, h) = (cx.canvas.width(), cx.canvas.height());
    let mut marks = Layer::new(extent.grown(cx.m.u(5.0) + 4.0), w, h);
    let image = cx.canvas.bounds();
    for axis in Axis::ALL {
        if let Some(e) = choose_edge(proj, &drawn.b, &drawn.edges, axis.index(), image) {
            label_edge(cx, proj, &drawn.b, axes, e, axis, drawn.centre, &mut marks);
        }
    }
    cx.canvas.composite(&marks.dilated(1.2), Lin::BLACK, 0.6);
    cx.canvas.composite(&marks, label_color(), 0.95);
}

fn draw_edges(cx: &mut Ctx<'_>, proj: &Projector, b: &BoxGeom, edges: &[Edge], keep_out: &[Rect]) {
    let m = cx.m;
    let (w, h) = (cx.canvas.width(), cx.canvas.height());
    let segments: Vec<(&Edge, [f64; 2], [f64; 2])> = edges
        .iter()
        .filter_map(|e| {
            let (p, q) = proj.segment(b.corner(e.from), b.corner(e.to), b.near)?;
            Some((e, p, q))
        })
        .collect();
    // Layers only as large as the projected box (within the image).
    let Some(extent) = segments
        .iter()
        .map(|(_, p, q)| Rect {
            x0: p[0].min(q[0]),
            y0: p[1].min(q[1]),
            x1: p[0].max(q[0]),
            y1: p[1].max(q[1]),
        })
        .reduce(|a, b| a.union(&b))
    else {
        return;
    };
    let mut front = Layer::new(extent.grown(4.0), w, h);
    let mut back = Layer::new(extent.grown(4.0), w, h);
    let width = m.stroke(1.1, 1.0);
    let dash = Dash {
        on: m.u(4.0).max(2.0),
        off: m.u(3.5).max(2.0),
    };
    for (e, p, q) in segments {
        if e.front_faces > 0 {
            front.stroke(p, q, width, None);
        } else {
            back.stroke(p, q, width, Some(dash));
        }
    }
    let mut rim = front.dilated(1.0);
    for r in keep_out {
        front.clear(*r);
        back.clear(*r);
        rim.clear(*r);
    }
    let edge_color = Lin::srgb8(225, 225, 225);
    cx.canvas.composite(&back, edge_color, 0.35);
    cx.canvas.composite(&rim, Lin::BLACK, 0.3);
    cx.canvas.composite(&front, edge_color, 0.6);
}

/// The edge along `axis` to label: a silhouette edge, mostly inside the image, the lowest if
/// the axis runs across the screen, the leftmost if it runs up and down.
fn choose_edge(
    proj: &Projector,
    b: &BoxGeom,
    edges: &[Edge],
    axis: usize,
    image: Rect,
) -> Option<Edge> {
    let along: Vec<(Edge, [f64; 2], [f64; 2])> = edges
        .iter()
        .filter(|e| e.axis == axis)
        .filter_map(|e| {
            let p = proj.point(b.corner(e.from), b.near)?;
            let q = proj.point(b.corner(e.to), b.near)?;
            Some((*e, p, q))
        })
        .collect();
    // One orientation for the axis (its four edges are parallel in space).
    let (sx, sy) = along.iter().fold((0.0, 0.0), |(sx, sy), (_, p, q)| {
        (sx + (q[0] - p[0]).abs(), sy + (q[1] - p[1]).abs())
    });
    let upright = sy > sx;
    let tiers: [&dyn Fn(&Edge) -> bool; 3] = [
        &|e: &Edge| e.front_faces == 1,
        &|e: &Edge| e.front_faces > 0,
        &|_: &Edge| true,
    ];
    for tier in tiers {
        let best = along
            .iter()
            .filter(|(e, _, _)| tier(e))
            .map(|&(e, p, q)| {
                let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
                let position = if upright { -mid[0] } else { mid[1] };
                let inside = inside_fraction(p, q, image) >= 0.6;
                ((inside, position), e)
            })
            .max_by(|a, b| a.0 .0.cmp(&b.0 .0).then(a.0 .1.total_cmp(&b.0 .1)));
        if let Some((_, e)) = best {
            return Some(e);
        }
    }
    None
}

/// The fraction of the segment `p q` inside `r`.
fn inside_fraction(p: [f64; 2], q: [f64; 2], r: Rect) -> f64 {
    let mut lo = 0.0f64;
    let mut hi = 1.0f64;
    for k in 0..2 {
        let (a, d) = (p[k], q[k] - p[k]);
        let (min, max) = if k == 0 { (r.x0, r.x1) } else { (r.y0, r.y1) };
        if d.abs() < 1e-12 {
            if a < min || a > max {
                return 0.0;
            }
        } else {
            let (t0, t1) = ((min - a) / d, (max - a) / d);
            lo = lo.max(t0.min(t1));
            hi = hi.min(t0.max(t1));
        }
    }
    (hi - lo).max(0.0)
}

/// An edge as seen on screen: its ends, unit direction and the outward unit normal (away from
/// the box's projected centre).
struct EdgeView {
    s0: [f64; 2],
    s1: [f64; 2],
    dir: [f64; 2],
    n: [f64; 2],
}

impl EdgeView {
    /// `None` when an end is behind the eye or the edge is shorter than `min_len` on screen
    /// (seen end-on: its ticks would pile up).
    fn new(proj: &Projector, b: &BoxGeom, e: Edge, centre: [f64; 2], min_len: f64) -> Option<Self> {
        let s0 = proj.point(b.corner(e.from), b.near)?;
        let s1 = proj.point(b.corner(e.to), b.near)?;
        let d = [s1[0] - s0[0], s1[1] - s0[1]];
        let len = d[0].hypot(d[1]);
        if len.is_nan() || len < min_len {
            return None;
        }
        let dir = [d[0] / len, d[1] / len];
        let mid = [(s0[0] + s1[0]) / 2.0, (s0[1] + s1[1]) / 2.0];
        let mut n = [-dir[1], dir[0]];
        let out = n[0] * (mid[0] - centre[0]) + n[1] * (mid[1] - centre[1]);
        if out < 0.0 || (out == 0.0 && n[1] < 0.0) {
            n = [-n[0], -n[1]];
        }
        Some(Self { s0, s1, dir, n })
    }

    /// The point at fraction `f` from `s0` to `s1`.
    fn at(&self, f: f64) -> [f64; 2] {
        [
            self.s0[0] + (self.s1[0] - self.s0[0]) * f,
            self.s0[1] + (self.s1[1] - self.s0[1]) * f,
        ]
    }

    /// How far a label reaches along the edge and out from it.
    fn along(&self, t: &Text) -> f64 {
        t.width() * self.dir[0].abs() + t.height() * self.dir[1].abs()
    }

    fn across(&self, t: &Text) -> f64 {
        t.width() * self.n[0].abs() + t.height() * self.n[1].abs()
    }
}

/// Ticks, labels and the axis name along one edge.
#[allow(clippy::too_many_arguments)]
fn label_edge(
    cx: &mut Ctx<'_>,
    proj: &Projector,
    b: &BoxGeom,
    axes: &Axes,
    e: Edge,
    axis: Axis,
    centre: [f64; 2],
    marks: &mut Layer,
) {
    let m = cx.m;
    let Some(view) = EdgeView::new(proj, b, e, centre, 2.5 * f64::from(m.px)) else {
        return;
    };
    let (texts, pos) = fit_ticks(cx, proj, b, axes, e, &view);
    let (tick_len, gap) = (m.u(5.0), m.u(4.0));
    let style = m.text_style(label_color(), m.px);
    let n = view.n;
    let mut reach = 0.0f64;
    for (t, p) in texts.iter().zip(&pos) {
        let Some(p) = *p else {
            continue;
        };
        let q = [
            p[0] + n[0] * (tick_len + gap),
            p[1] + n[1] * (tick_len + gap),
        ];
        let (x, y) = outward_corner(q, n, t.width(), t.height());
        let kind = LabelKind::AxisTick(axis);
        if cx.label(t, x, y, kind, &style, m.u(6.0)).is_some() {
            let end = [p[0] + n[0] * tick_len, p[1] + n[1] * tick_len];
            marks.stroke(p, end, m.stroke(1.2, 1.0), None);
            reach = reach.max(view.across(t));
        }
    }
    let name = axes.names[axis.index()].trim();
    if !name.is_empty() {
        place_name(
            cx,
            &view,
            &Text::new(name, m.px),
            tick_len + gap + reach,
            axis,
        );
    }
}

/// The tick labels along the edge (nice values of the data coordinate) and where their ticks
/// land: as many as fit with their labels' extent along the edge.
fn fit_ticks(
    cx: &Ctx<'_>,
    proj: &Projector,
    b: &BoxGeom,
    axes: &Axes,
    e: Edge,
    view: &EdgeView,
) -> (Vec<Text>, Vec<Option<[f64; 2]>>) {
    let m = cx.m;
    let a = e.axis;
    let (w0, w1) = (b.corner(e.from), b.corner(e.to));
    let factor = axes.factor(a);
    let (d0, d1) = (w0[a] / factor, w1[a] / factor);
    let world_at = |v: f64| {
        let mut p = w0;
        p[a] = v * factor;
        p
    };
    let mut chosen = (Vec::new(), Vec::new());
    for count in (2..=9).rev() {
        let ticks = linear_ticks(d0.min(d1), d0.max(d1), count);
        let texts: Vec<Text> = ticks.labels.iter().map(|s| Text::new(s, m.px)).collect();
        let pos: Vec<Option<[f64; 2]>> = ticks
            .values
            .iter()
            .map(|&v| proj.point(world_at(v), b.near))
            .collect();
        let need = texts.iter().map(|t| view.along(t)).fold(0.0, f64::max) + m.u(6.0);
        let spacing = pos
            .windows(2)
            .filter_map(|w| Some((w[1]?[0] - w[0]?[0]).hypot(w[1]?[1] - w[0]?[1])))
            .fold(f64::INFINITY, f64::min);
        chosen = (texts, pos);
        if spacing >= need {
            break;
        }
    }
    chosen
}

/// The axis name: beside the middle of the edge beyond the tick labels (`offset` out), a little
/// off the middle, or — with no room beside it, a long name by an edge near the image's border
/// — past an end of the edge, the upper end first.
fn place_name(cx: &mut Ctx<'_>, view: &EdgeView, text: &Text, offset: f64, axis: Axis) {
    let m = cx.m;
    let style = m.text_style(label_color(), m.px);
    let (tw, th) = (text.width(), text.height());
    let (n, dir) = (view.n, view.dir);
    let off = offset + m.u(6.0);
    let kind = LabelKind::AxisName(axis);
    for f in [0.5, 0.38, 0.62, 0.26, 0.74] {
        let p = view.at(f);
        let q = [p[0] + n[0] * off, p[1] + n[1] * off];
        let (x, y) = outward_corner(q, n, tw, th);
        if cx.label(text, x, y, kind, &style, m.u(4.0)).is_some() {
            return;
        }
    }
    let ends = if view.s0[1] <= view.s1[1] {
        [(view.s0, -1.0), (view.s1, 1.0)]
    } else {
        [(view.s1, 1.0), (view.s0, -1.0)]
    };
    for (end, sign) in ends {
        // Diagonally out: along the edge and away from the box, clear of the edges meeting
        // at that corner.
        let (ex, ey) = (dir[0] * sign + n[0], dir[1] * sign + n[1]);
        let el = ex.hypot(ey).max(1e-12);
        let e = [ex / el, ey / el];
        let q = [end[0] + e[0] * m.u(8.0), end[1] + e[1] * m.u(8.0)];
        let (x, y) = outward_corner(q, e, tw, th);
        if cx.label(text, x, y, kind, &style, m.u(4.0)).is_some() {
            return;
        }
    }
}

/// The top-left corner of a `w × h` box that touches the line through `q` perpendicular to
/// `n` and lies on its `n` side, centred on `q` along that line.
fn outward_corner(q: [f64; 2], n: [f64; 2], w: f64, h: f64) -> (f64, f64) {
    let s = w / 2.0 * n[0].abs() + h / 2.0 * n[1].abs();
    let c = [q[0] + n[0] * s, q[1] + n[1] * s];
    (c[0] - w / 2.0, c[1] - h / 2.0)
}

/// The rectangle a `w × h` label would take at `outward_corner` (for tests).
#[cfg(test)]
fn outward_rect(q: [f64; 2], n: [f64; 2], w: f64, h: f64) -> Rect {
    let (x, y) = outward_corner(q, n, w, h);
    Rect {
        x0: x,
        y0: y,
        x1: x + w,
        y1: y + h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tetcloud_render::Projection;

    fn cam(eye: DVec3) -> Camera {
        Camera::new(
            eye,
            DVec3::ZERO,
            DVec3::Z,
            Projection::Perspective {
                fov_y_degrees: 30.0,
            },
            200,
            200,
        )
        .unwrap()
    }

    #[test]
    fn faces_and_hidden_edges() {
        let proj = Projector::new(&cam(DVec3::new(3.0, -4.0, 2.5)), 200, 200);
        let b = BoxGeom::new(&Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0))).unwrap();
        let es = edges(&b, &proj);
        assert_eq!(es.len(), 12);
        // From a generic corner view three faces turn to the eye: 3 edges hidden, 6 on the
        // silhouette, 3 between two front faces.
        let count = |k| es.iter().filter(|e| e.front_faces == k).count();
        assert_eq!((count(0), count(1), count(2)), (3, 6, 3));
        // The hidden edges all meet at the corner farthest from the eye (-x, +y, -z).
        for e in es.iter().filter(|e| e.front_faces == 0) {
            assert!(e.from == 0b010 || e.to == 0b010, "{e:?}");
        }
        // Inside the box nothing faces the eye.
        let inside = Projector::new(&cam(DVec3::new(0.5, 0.2, 0.1)), 200, 200);
        assert!(edges(&b, &inside).iter().all(|e| e.front_faces == 0));
    }

    #[test]
    fn chosen_edges_are_bottom_and_left() {
        let proj = Projector::new(&cam(DVec3::new(3.0, -4.0, 2.5)), 200, 200);
        let b = BoxGeom::new(&Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0))).unwrap();
        let es = edges(&b, &proj);
        let image = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 200.0,
            y1: 200.0,
        };
        let x = choose_edge(&proj, &b, &es, 0, image).unwrap();
        // The bottom front x edge: y = -1, z = -1.
        assert_eq!((b.corner(x.from).y, b.corner(x.from).z), (-1.0, -1.0));
        let z = choose_edge(&proj, &b, &es, 2, image).unwrap();
        // The left vertical silhouette edge: x = -1, y = -1.
        assert_eq!((b.corner(z.from).x, b.corner(z.from).y), (-1.0, -1.0));
    }

    #[test]
    fn outward_boxes_touch_their_line() {
        for n in [[0.0, 1.0], [-1.0, 0.0], [0.6, 0.8], [-0.8, -0.6]] {
            let r = outward_rect([10.0, 20.0], n, 30.0, 12.0);
            let corners = [[r.x0, r.y0], [r.x1, r.y0], [r.x0, r.y1], [r.x1, r.y1]];
            let min = corners
                .iter()
                .map(|c| (c[0] - 10.0) * n[0] + (c[1] - 20.0) * n[1])
                .fold(f64::INFINITY, f64::min);
            assert!(min.abs() < 1e-12, "{n:?}: {min}");
        }
    }

    #[test]
    fn segments_behind_the_eye_are_clipped() {
        let proj = Projector::new(&cam(DVec3::new(0.0, -2.0, 0.0)), 200, 200);
        // From behind the eye to in front: clipped at the near distance, finite.
        let s = proj.segment(DVec3::new(0.1, -5.0, 0.0), DVec3::new(0.1, 5.0, 0.0), 1e-9);
        let (p, q) = s.unwrap();
        assert!(p.iter().chain(q.iter()).all(|v| v.is_finite()));
        assert!(proj
            .segment(DVec3::new(0.0, -5.0, 0.0), DVec3::new(1.0, -3.0, 0.0), 1e-9)
            .is_none());
    }
}
