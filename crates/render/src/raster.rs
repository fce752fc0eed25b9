//! Scan conversion of convex cells (paper §4).
//!
//! The paper scan converts the front-facing and the back-facing networks of a polyhedron's
//! faces in screen space, where (after the perspective transform) planes stay planes, so depth
//! is interpolated linearly across each face. For a convex cell the front network's depth at a
//! pixel is the *farthest* of the front-face planes along that pixel's ray and the back
//! network's depth is the *nearest* back-face plane, so the rasterizer evaluates every face
//! plane at every pixel of the cell's screen bounds instead of walking edge lists. Each plane
//! is one affine function of the pixel indices:
//!
//! * **perspective**: rays share the eye as origin; a face plane `n·x = c` meets the ray of
//!   pixel `(i, j)` at `t = k_ij·τ` with `k_ij = |forward + u·right + v·true_up|` and
//!   `1/τ = w = −D(i, j)/s`, where `s = n·eye − c` is constant per face and
//!   `D = n·(forward + u·right + v·true_up)` is affine in `(i, j)`. `w` is the screen-space
//!   `1/z` of the paper's perspective option. Front faces (eye outside, `s > 0`) give the entry
//!   `w_in = min w`, back faces (`s < 0`) the exit `w_out = max(0, max w)`; the pixel is
//!   covered iff `w_in > w_out`. A cell containing the eye has no front face and is entered
//!   at `τ = 0`: it is clipped, not dropped.
//! * **orthographic**: the ray origin moves with the pixel and `t = −s(i, j)/δ` is affine,
//!   with `δ = n·forward` constant per face; `t_in = max(0, front t)`, `t_out = min(back t)`.
//!
//! World lengths come back as `L = k_ij·(τ_out − τ_in)` (or `t_out − t_in`), and `f` is
//! interpolated in world space (the accurate option of §4): for a linear field along the ray
//! `f = f(eye) + τ·G(i, j)` with `G = ∇f·(forward + u·right + v·true_up)` affine.
//!
//! **Kernel.** Each row of a cell is narrowed to the span of its projected vertex hull
//! (pair slopes precomputed per cell; exact coverage is still decided per pixel). A
//! tetrahedron seen from outside has at most three entry and three exit planes: its pixels go
//! through one fixed-size pass (planes padded with the identities of min / max, which leave
//! every result bitwise unchanged), since rows on fine meshes are only a few pixels wide and
//! per-face loops would cost more than the pixels. Other cells take per-face passes over the
//! row. `k_ij` is tabulated once per tile. Covered pixels are compacted branch-free into
//! `Fragments` for the tile loop to integrate in a batch.
//!
//! **Fill rule.** The plane of a shared face is computed once, canonically, so its two cells
//! get bitwise-opposite planes ([`crate::cells::face_plane`]) and therefore bit-identical `w`
//! (or `t`) at every pixel: one cell's exit is exactly the next cell's entry, lengths
//! telescope, and no ray is lost or counted twice along shared faces and edges. Coverage is a
//! strict inequality, so a ray that merely touches a cell contributes nothing. A face seen
//! exactly edge-on from the eye (`s = 0`, or `δ = 0` in orthographic views) becomes a
//! half-plane test on the screen. A ray lying exactly in such a plane (e.g. along a lattice
//! edge, or in a lattice plane through the eye) is decided as if its pixel were nudged by
//! `(+ε, +ε²)` — the top-left rule's symbolic perturbation — so that, around a shared face or
//! a fan of cells around an edge, exactly one cell owns it.

use tetcloud_geom::DVec3;

use crate::camera::Camera;
use crate::cells::{face_plane, CellField, ConvexCells};

/// The most faces a cell may have.
pub const MAX_FACES: usize = 16;

/// `c + di·i + dj·j`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Affine {
    pub c: f64,
    pub di: f64,
    pub dj: f64,
}

impl Affine {
    #[inline]
    fn scaled(self, k: f64) -> Affine {
        Affine {
            c: self.c * k,
            di: self.di * k,
            dj: self.dj * k,
        }
    }
    /// The row-constant part, evaluated in a fixed order so shared faces agree bitwise.
    #[inline]
    pub fn row(&self, j: f64) -> f64 {
        self.c + self.dj * j
    }
}

/// Per-frame camera constants in the form the rasterizer uses.
#[derive(Clone, Copy, Debug)]
pub(crate) struct View {
    pub camera: Camera,
    pub perspective: bool,
    pub eye: DVec3,
    pub forward: DVec3,
    pub right: DVec3,
    pub up: DVec3,
    pub du: f64,
    pub u0: f64,
    pub dv: f64,
    pub v0: f64,
}

impl View {
    pub fn new(camera: &Camera) -> Self {
        let (du, u0) = camera.u_affine();
        let (dv, v0) = camera.v_affine();
        Self {
            camera: *camera,
            perspective: camera.is_perspective(),
            eye: camera.eye(),
            forward: camera.forward(),
            right: camera.right(),
            up: camera.true_up(),
            du,
            u0,
            dv,
            v0,
        }
    }

    /// `a·forward + b·right + c·up` as an affine function of the pixel, for a vector `n`:
    /// `n·forward·a0 + n·right·u(i) + n·up·v(j)` with `a0` the forward weight.
    #[inline]
    fn dir_affine(&self, n: DVec3, forward_weight: f64) -> Affine {
        let (nf, nr, nu) = (n.dot(self.forward), n.dot(self.right), n.dot(self.up));
        Affine {
            c: nf * forward_weight + self.u0 * nr + self.v0 * nu,
            di: self.du * nr,
            dj: self.dv * nu,
        }
    }
}

/// An inclusive-exclusive pixel rectangle `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelRect {
    /// The intersection, if not empty.
    #[must_use]
    pub fn intersect(&self, o: &PixelRect) -> Option<PixelRect> {
        let r = PixelRect {
            x0: self.x0.max(o.x0),
            y0: self.y0.max(o.y0),
            x1: self.x1.min(o.x1),
            y1: self.y1.min(o.y1),
        };
        (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
    }
}

/// Screen bounds of a cell from its vertices' camera coordinates, clipped to the part at
/// `z_c ≥ 0` (rays count `t ≥ 0`) and to the image; `None` if nothing can be covered.
pub(crate) fn screen_bounds(camera: &Camera, cam: &[DVec3]) -> Option<PixelRect> {
    let (w, h) = (f64::from(camera.width()), f64::from(camera.height()));
    let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let mut add = |p: [f64; 2]| {
        x_lo = x_lo.min(p[0]);
        x_hi = x_hi.max(p[0]);
        y_lo = y_lo.min(p[1]);
        y_hi = y_hi.max(p[1]);
    };
    let persp = camera.is_perspective();
    let mut dirs: Vec<[f64; 2]> = Vec::new();
    let mut any_front = false;
    for (a, &pa) in cam.iter().enumerate() {
        if pa.z > 0.0 {
            any_front = true;
            add(camera.camera_to_screen(pa));
            continue;
        }
        // pa is behind (or on) the eye plane: clip every segment to a vertex in front.
        // (All vertex pairs, a superset of the edges, so the bounds stay conservative.)
        for (b, &pb) in cam.iter().enumerate() {
            if b == a || pb.z <= 0.0 {
                continue;
            }
            let x = pa + (pb - pa) * (pa.z / (pa.z - pb.z));
            if !persp {
                add(camera.camera_to_screen(DVec3::new(x.x, x.y, 0.0)));
                continue;
            }
            // On z_c = 0 the point projects to infinity in the direction (x, y).
            if x.x == 0.0 && x.y == 0.0 {
                return Some(PixelRect {
                    x0: 0,
                    y0: 0,
                    x1: camera.width(),
                    y1: camera.height(),
                });
            }
            // Points just in front of it project to infinity along (x, y), from the finite
            // part of the projection; a zero component leaves that axis alone.
            dirs.push([x.x, x.y]);
        }
    }
    if !any_front {
        return None;
    }
    for [dx, dy] in dirs {
        if dx > 0.0 {
            x_hi = f64::INFINITY;
        } else if dx < 0.0 {
            x_lo = f64::NEG_INFINITY;
        }
        if dy > 0.0 {
            y_lo = f64::NEG_INFINITY;
        } else if dy < 0.0 {
            y_hi = f64::INFINITY;
        }
    }
    // Pixel centres i + 0.5 inside [x_lo, x_hi], widened by one pixel for rounding.
    let lo = |v: f64, max: f64| ((v - 0.5).floor() - 1.0).clamp(0.0, max);
    let hi = |v: f64, max: f64| ((v - 0.5).ceil() + 2.0).clamp(0.0, max);
    let r = PixelRect {
        x0: lo(x_lo, w) as u32,
        y0: lo(y_lo, h) as u32,
        x1: hi(x_hi, w) as u32,
        y1: hi(y_hi, h) as u32,
    };
    (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
}

/// `⌈v⌉` with `v` clamped to `±2^40` (far outside any image), without a libm call
/// (baseline x86-64 has no rounding instruction); NaN gives 0.
#[inline(always)]
pub(crate) fn ceil_i64(v: f64) -> i64 {
    let v = v.clamp(-LIMIT, LIMIT);
    let t = v as i64;
    t + i64::from((t as f64) < v)
}

/// `⌊v⌋` with `v` clamped to `±2^40`, without a libm call; NaN gives 0.
#[inline(always)]
pub(crate) fn floor_i64(v: f64) -> i64 {
    let v = v.clamp(-LIMIT, LIMIT);
    let t = v as i64;
    t - i64::from((t as f64) > v)
}

/// The clamp of [`ceil_i64`] and [`floor_i64`].
const LIMIT: f64 = 1_099_511_627_776.0;

/// How `f` is found at the entry and exit points.
#[derive(Clone, Copy, Debug)]
enum FieldSetup {
    /// `f = fe + τ·G(i, j)` (perspective) or `f = fe(i, j) + t·gf` (orthographic).
    Linear { fe: Affine, g: Affine },
    /// Evaluated at the world points.
    General(CellField),
}

/// A linear field `f(x) = value + gradient·(x − origin)` along the pixels' rays, as
/// `(fe, g)`: perspective `f = fe + τ·g(i, j)` (`fe` constant: `f` at the eye), orthographic
/// `f = fe(i, j) + t·g` (`g` constant: the rate along `forward`).
#[inline]
pub(crate) fn linear_field_affine(
    view: &View,
    origin: DVec3,
    value: f64,
    gradient: DVec3,
) -> (Affine, Affine) {
    let at_eye = value + gradient.dot(view.eye - origin);
    if view.perspective {
        (
            Affine {
                c: at_eye,
                di: 0.0,
                dj: 0.0,
            },
            view.dir_affine(gradient, 1.0),
        )
    } else {
        let mut fe = view.dir_affine(gradient, 0.0);
        fe.c += at_eye;
        (
            fe,
            Affine {
                c: gradient.dot(view.forward),
                di: 0.0,
                dj: 0.0,
            },
        )
    }
}

/// A cell prepared for one view: its face planes as affine functions of the pixel.
#[derive(Clone, Debug)]
pub(crate) struct CellSetup {
    /// Entry planes (`w` in perspective, `t` in orthographic).
    front: [Affine; MAX_PLANES],
    n_front: usize,
    /// Exit planes.
    back: [Affine; MAX_PLANES],
    n_back: usize,
    /// Edge-on faces: the pixel must have value `< 0` (ties broken by a symbolic nudge).
    edge: [Affine; MAX_PLANES],
    n_edge: usize,
    /// Which face (index into the cell's faces) or clip plane ([`CLIP_ID`] + k) each entry
    /// and exit plane is.
    front_id: [u8; MAX_PLANES],
    back_id: [u8; MAX_PLANES],
    field: FieldSetup,
    /// Projected vertices `(px, py)` for per-row spans; `n_proj = 0` when some vertex is not
    /// in front of the eye (then the whole rectangle is scanned).
    proj: [[f64; 2]; MAX_VERTS],
    n_proj: usize,
    /// Vertex pairs with distinct `py`, as `(py_a, py_b, px_a, dx/dy)`, for the row spans.
    pairs: [[f64; 4]; MAX_PAIRS],
    n_pairs: usize,
}

/// The most planes of a cell: its faces and the clip planes that cut it.
pub(crate) const MAX_PLANES: usize = MAX_FACES + crate::surfaces::MAX_CLIPS;

/// Plane ids from this one on are clip planes (`CLIP_ID + k` for clip plane `k`).
pub(crate) const CLIP_ID: u8 = 128;

/// Vertex pairs of a cell with [`MAX_VERTS`] vertices.
const MAX_PAIRS: usize = MAX_VERTS * (MAX_VERTS - 1) / 2;

/// The most vertices for which rows are narrowed to the projected hull.
const MAX_VERTS: usize = 8;

/// Why a cell cannot be prepared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SetupError {
    TooManyFaces(usize),
}

impl Default for CellSetup {
    fn default() -> Self {
        CellSetup {
            front: [Affine::default(); MAX_PLANES],
            n_front: 0,
            back: [Affine::default(); MAX_PLANES],
            n_back: 0,
            edge: [Affine::default(); MAX_PLANES],
            n_edge: 0,
            front_id: [0; MAX_PLANES],
            back_id: [0; MAX_PLANES],
            field: FieldSetup::Linear {
                fe: Affine::default(),
                g: Affine::default(),
            },
            proj: [[0.0; 2]; MAX_VERTS],
            n_proj: 0,
            pairs: [[0.0; 4]; MAX_PAIRS],
            n_pairs: 0,
        }
    }
}

impl CellSetup {
    /// Prepares `cell` for `view` in place (the setup is reused across the cells of a tile,
    /// so its arrays are neither zeroed nor copied per cell).
    pub fn prepare<M: ConvexCells + ?Sized>(
        &mut self,
        mesh: &M,
        values: &[f64],
        cell: usize,
        view: &View,
    ) -> Result<(), SetupError> {
        let faces = mesh.cell_faces(cell);
        if faces.len() > MAX_FACES {
            return Err(SetupError::TooManyFaces(faces.len()));
        }
        self.prepare_cell(
            mesh.points(),
            mesh.cell_vertices(cell),
            faces,
            mesh.cell_field(cell, values),
            view,
        );
        Ok(())
    }

    /// [`CellSetup::prepare`] for a cell given by its vertex ids, faces (at most
    /// [`MAX_FACES`], local slots, outward) and field: e.g. one tetrahedron of a split box.
    pub fn prepare_cell(
        &mut self,
        points: &[DVec3],
        verts: &[u32],
        faces: &[&[usize]],
        field: CellField,
        view: &View,
    ) {
        let s = self;
        s.n_front = 0;
        s.n_back = 0;
        s.n_edge = 0;
        s.n_proj = 0;
        s.n_pairs = 0;
        s.field = FieldSetup::General(field);
        if verts.len() <= MAX_VERTS {
            let mut ok = true;
            for (k, &v) in verts.iter().enumerate() {
                let c = view.camera.world_to_camera(points[v as usize]);
                ok &= c.z > 0.0 || !view.perspective;
                s.proj[k] = view.camera.camera_to_screen(c);
            }
            if ok {
                s.n_proj = verts.len();
                let mut pair = |a: usize, b: usize| {
                    let (pa, pb) = (s.proj[a], s.proj[b]);
                    if pa[1] != pb[1] {
                        let slope = (pb[0] - pa[0]) / (pb[1] - pa[1]);
                        s.pairs[s.n_pairs] = [pa[1], pb[1], pa[0], slope];
                        s.n_pairs += 1;
                    }
                };
                if s.n_proj <= 4 {
                    for a in 0..s.n_proj {
                        for b in a + 1..s.n_proj {
                            pair(a, b);
                        }
                    }
                } else {
                    // The projected outline is made of the cell's edges, so they give the
                    // row spans the vertex pairs would (a box: 12 edges, not 28 pairs). Each
                    // edge runs a → b with a < b in exactly one of its two faces.
                    for face in faces {
                        for (k, &a) in face.iter().enumerate() {
                            let b = face[(k + 1) % face.len()];
                            if a < b && b < s.n_proj {
                                pair(a, b);
                            }
                        }
                    }
                }
            }
        }
        let mut ids = [0u32; 16];
        for (f, face) in faces.iter().enumerate().take(MAX_FACES) {
            let k = face.len().min(16);
            for (slot, id) in face.iter().zip(ids.iter_mut()) {
                *id = verts[*slot];
            }
            let plane = face_plane(points, &ids[..k]);
            s.push_plane(plane.normal, plane.offset, view, f as u8);
        }
        if let FieldSetup::General(CellField::Linear {
            origin,
            value,
            gradient,
        }) = s.field
        {
            let (fe, g) = linear_field_affine(view, origin, value, gradient);
            s.field = FieldSetup::Linear { fe, g };
        }
    }

    /// Adds a face plane `normal·x ≤ offset` (outward `normal`) with id `id` as an entry,
    /// exit or edge-on plane for `view`.
    #[inline]
    fn push_plane(&mut self, n: DVec3, offset: f64, view: &View, id: u8) {
        let s = self;
        if view.perspective {
            let sign = n.dot(view.eye) - offset;
            let d = view.dir_affine(n, 1.0);
            if sign == 0.0 {
                s.edge[s.n_edge] = d;
                s.n_edge += 1;
            } else {
                // −D/s as D·(−1/s): symmetric under (D, s) → (−D, −s), since both factors
                // flip sign exactly, so a shared face gives bitwise-equal w on both sides.
                let w = d.scaled(-1.0 / sign);
                if sign > 0.0 {
                    s.front[s.n_front] = w;
                    s.front_id[s.n_front] = id;
                    s.n_front += 1;
                } else {
                    s.back[s.n_back] = w;
                    s.back_id[s.n_back] = id;
                    s.n_back += 1;
                }
            }
        } else {
            let delta = n.dot(view.forward);
            let mut sd = view.dir_affine(n, 0.0);
            sd.c += n.dot(view.eye) - offset;
            if delta == 0.0 {
                s.edge[s.n_edge] = sd;
                s.n_edge += 1;
            } else {
                let t = sd.scaled(-1.0 / delta);
                if delta < 0.0 {
                    s.front[s.n_front] = t;
                    s.front_id[s.n_front] = id;
                    s.n_front += 1;
                } else {
                    s.back[s.n_back] = t;
                    s.back_id[s.n_back] = id;
                    s.n_back += 1;
                }
            }
        }
    }

    /// Cuts the prepared cell by clip plane `k`: keeps `(x − point)·normal ≥ 0`, i.e. adds
    /// the face plane `−normal·x ≤ −normal·point`.
    pub fn add_clip(&mut self, clip: &crate::surfaces::ClipPlane, k: usize, view: &View) {
        let n = -clip.normal;
        self.push_plane(n, n.dot(clip.point), view, CLIP_ID + k as u8);
    }
}

impl CellSetup {
    /// The columns `[x0, x1)` of row `j` of `rect` that the cell can cover: the row's span
    /// over the projected vertex hull (all vertex pairs, a superset of the edges), widened by
    /// a pixel; exact coverage is still decided per pixel. The whole row of `rect` when some
    /// vertex is not in front of the eye.
    #[inline(always)]
    pub fn row_span(&self, rect: PixelRect, j: u32) -> Option<(u32, u32)> {
        let (mut x0, mut x1) = (rect.x0, rect.x1);
        let proj = &self.proj[..self.n_proj];
        if !proj.is_empty() {
            let y = f64::from(j) + 0.5;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for pa in proj {
                if pa[1] == y {
                    lo = lo.min(pa[0]);
                    hi = hi.max(pa[0]);
                }
            }
            for &[ya, yb, xa, slope] in &self.pairs[..self.n_pairs] {
                if (ya - y) * (yb - y) < 0.0 {
                    let x = xa + (y - ya) * slope;
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
            }
            if lo > hi {
                return None;
            }
            x0 = x0.max((ceil_i64(lo - 0.5) - 1).max(0) as u32);
            x1 = x1.min((floor_i64(hi - 0.5) + 2).clamp(0, i64::from(u32::MAX)) as u32);
        }
        (x0 < x1).then_some((x0, x1))
    }

    /// The projected vertices and the vertex pairs `(py_a, py_b, px_a, dx/dy)` of
    /// [`CellSetup::row_span`] (no vertices when some vertex is not in front of the eye).
    #[inline]
    pub fn hull(&self) -> (&[[f64; 2]], &[[f64; 4]]) {
        (&self.proj[..self.n_proj], &self.pairs[..self.n_pairs])
    }

    /// The entry, exit and edge-on planes with the ids of the entry and exit planes.
    #[inline]
    pub fn planes(&self) -> Planes<'_> {
        Planes {
            front: &self.front[..self.n_front],
            front_id: &self.front_id[..self.n_front],
            back: &self.back[..self.n_back],
            back_id: &self.back_id[..self.n_back],
            edge: &self.edge[..self.n_edge],
        }
    }

    /// The field along the rays: `Some((fe, g))` when linear (see [`linear_field_affine`]),
    /// else `None` (evaluate [`CellSetup::general_field`] at world points).
    #[inline]
    pub fn linear_field(&self) -> Option<(Affine, Affine)> {
        match self.field {
            FieldSetup::Linear { fe, g } => Some((fe, g)),
            FieldSetup::General(_) => None,
        }
    }

    /// The field of a cell whose field is not linear.
    #[inline]
    pub fn general_field(&self) -> Option<&CellField> {
        match &self.field {
            FieldSetup::General(f) => Some(f),
            FieldSetup::Linear { .. } => None,
        }
    }

    /// The planes and field of a tetrahedron seen from outside with a linear field: at most
    /// three entry and three exit planes, no edge-on face (the case of [`row_small`] and of
    /// the fused kernel in [`crate::runs`]).
    #[inline]
    pub fn small_tet(&self) -> Option<SmallTet<'_>> {
        match self.field {
            FieldSetup::Linear { fe, g }
                if self.n_edge == 0 && self.n_front <= 3 && self.n_back <= 3 =>
            {
                Some(SmallTet {
                    front: &self.front[..self.n_front],
                    back: &self.back[..self.n_back],
                    fe,
                    g,
                })
            }
            _ => None,
        }
    }
    /// The planes and field of a lattice box seen from outside: at most three entry and
    /// three exit planes, no edge-on face, a trilinear field (the case of the lane kernels'
    /// [`crate::rays::SmallBox`]).
    #[inline]
    pub fn small_box(&self, view: &View) -> Option<crate::rays::SmallBox<'_>> {
        match self.field {
            FieldSetup::General(CellField::Trilinear { lo, hi, values })
                if self.n_edge == 0 && self.n_front <= 3 && self.n_back <= 3 =>
            {
                Some(crate::rays::SmallBox::new(
                    &self.front[..self.n_front],
                    &self.back[..self.n_back],
                    lo,
                    hi,
                    values,
                    view,
                ))
            }
            _ => None,
        }
    }
}

/// See [`CellSetup::planes`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Planes<'a> {
    pub front: &'a [Affine],
    pub front_id: &'a [u8],
    pub back: &'a [Affine],
    pub back_id: &'a [u8],
    pub edge: &'a [Affine],
}

/// See [`CellSetup::small_tet`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct SmallTet<'a> {
    /// Entry planes.
    pub front: &'a [Affine],
    /// Exit planes.
    pub back: &'a [Affine],
    /// `f` at the eye (perspective) or at the pixel's ray origin (orthographic).
    pub fe: Affine,
    /// `f`'s rate along the ray parameter.
    pub g: Affine,
}

/// Per-tile constants and scratch rows of the span kernel ([`scan_cell`]).
#[derive(Clone, Debug)]
pub(crate) struct TileScan {
    /// The tile.
    pub rect: PixelRect,
    /// Tile width.
    pub tw: usize,
    /// Column index of each tile column, as `f64`.
    cols: Vec<f64>,
    /// Perspective: `k_ij = |forward + u·right + v·true_up|` per tile pixel (row-major),
    /// then [`crate::runs::LANES`] padding entries, so a group of lanes can always be loaded.
    pub k: Vec<f64>,
    /// Entry (`w_in` or `t_in`) per column of the current row, then `τ_in`.
    entry: Vec<f64>,
    /// Exit (`w_out` or `t_out`) per column of the current row, then `τ_out`.
    exit: Vec<f64>,
    /// Coverage per column of the current row.
    covered: Vec<bool>,
}

impl TileScan {
    pub fn new(view: &View, rect: PixelRect) -> Self {
        let mut scan = Self {
            rect,
            tw: 0,
            cols: Vec::new(),
            k: Vec::new(),
            entry: Vec::new(),
            exit: Vec::new(),
            covered: Vec::new(),
        };
        scan.reset(view, rect);
        scan
    }

    /// Prepares for tile `rect`, reusing the allocations (a fresh one per tile cost page
    /// faults: glibc maps buffers this large anew each time).
    pub fn reset(&mut self, view: &View, rect: PixelRect) {
        let tw = (rect.x1 - rect.x0) as usize;
        self.rect = rect;
        self.tw = tw;
        self.cols.clear();
        self.cols.extend((rect.x0..rect.x1).map(f64::from));
        self.k.clear();
        if view.perspective {
            for j in rect.y0..rect.y1 {
                let v = view.dv * f64::from(j) + view.v0;
                for &fi in &self.cols {
                    let u = view.du * fi + view.u0;
                    self.k.push((1.0 + u * u + v * v).sqrt());
                }
            }
            self.k.extend([1.0; crate::runs::LANES]);
        }
        for row in [&mut self.entry, &mut self.exit] {
            row.clear();
            row.resize(tw, 0.0);
        }
        self.covered.clear();
        self.covered.resize(tw, false);
    }

    /// Pixels in the tile.
    pub fn num_pixels(&self) -> usize {
        self.tw * (self.rect.y1 - self.rect.y0) as usize
    }
}

/// The fragments of one cell in one tile, as parallel arrays: tile-local pixel index, world
/// length inside the cell and `f` at the entry and the exit.
#[derive(Clone, Debug)]
pub(crate) struct Fragments {
    pub count: usize,
    pub pixel: Vec<u32>,
    pub length: Vec<f64>,
    pub f_in: Vec<f64>,
    pub f_out: Vec<f64>,
}

/// [`Fragments`]' arrays as plain slices (so that stores through one do not make the
/// compiler reload the others' pointers).
pub(crate) struct FragmentsMut<'a> {
    pub pixel: &'a mut [u32],
    pub length: &'a mut [f64],
    pub f_in: &'a mut [f64],
    pub f_out: &'a mut [f64],
}

impl Fragments {
    /// The arrays as slices.
    pub fn slices(&mut self) -> FragmentsMut<'_> {
        FragmentsMut {
            pixel: &mut self.pixel,
            length: &mut self.length,
            f_in: &mut self.f_in,
            f_out: &mut self.f_out,
        }
    }

    /// Room for one fragment per pixel of a tile of `n` pixels.
    pub fn new(n: usize) -> Self {
        Self {
            count: 0,
            pixel: vec![0; n],
            length: vec![0.0; n],
            f_in: vec![0.0; n],
            f_out: vec![0.0; n],
        }
    }

    /// Makes room for `n` fragments (keeping the allocations).
    pub fn reserve(&mut self, n: usize) {
        self.count = 0;
        if self.pixel.len() < n {
            self.pixel.resize(n, 0);
            self.length.resize(n, 0.0);
            self.f_in.resize(n, 0.0);
            self.f_out.resize(n, 0.0);
        }
    }
}

/// Fills `out` with every pixel of `rect` (inside the tile of `scan`) whose ray crosses the
/// cell and for which `live(tile-local pixel)` holds: the world length inside and `f` at the
/// entry and the exit.
///
/// Each row is done in passes over its span: one pass per face plane (faces outer, pixels
/// inner, so the passes vectorize), one for the reciprocals, then a branch-free compaction.
/// Every pixel's arithmetic is exactly that of the per-pixel formulation in the module doc,
/// in the same order, so shared faces still agree bit for bit.
#[inline]
pub(crate) fn scan_cell(
    setup: &CellSetup,
    view: &View,
    rect: PixelRect,
    scan: &mut TileScan,
    live: impl Fn(usize) -> bool,
    out: &mut Fragments,
) {
    let front = &setup.front[..setup.n_front];
    let back = &setup.back[..setup.n_back];
    let tile = scan.rect;
    let tw = scan.tw;
    let mut count = 0usize;
    let small = setup.small_tet().map(|t| (t.fe, t.g));
    for j in rect.y0..rect.y1 {
        let jf = f64::from(j);
        let Some((x0, x1)) = setup.row_span(rect, j) else {
            continue;
        };
        let n = (x1 - x0) as usize;
        let off = (x0 - tile.x0) as usize;
        let row_base = (j - tile.y0) as usize * tw + off;
        let cols = &scan.cols[off..off + n];
        if let Some((fe, g)) = small {
            // At most three entry and three exit planes and no edge-on face (a tetrahedron
            // seen from outside): one pass per pixel over padded plane arrays, with no
            // per-face loops (rows are only a few pixels wide on fine meshes).
            let k = if view.perspective {
                &scan.k[row_base..row_base + n]
            } else {
                &[][..]
            };
            count = if view.perspective {
                row_small::<true>(
                    front,
                    back,
                    fe,
                    g,
                    jf,
                    cols,
                    k,
                    row_base,
                    count,
                    &live,
                    out.slices(),
                )
            } else {
                row_small::<false>(
                    front,
                    back,
                    fe,
                    g,
                    jf,
                    cols,
                    k,
                    row_base,
                    count,
                    &live,
                    out.slices(),
                )
            };
            continue;
        }
        count = row_general(
            setup,
            view,
            jf,
            cols,
            &scan.k,
            (&mut scan.entry, &mut scan.exit, &mut scan.covered),
            row_base,
            count,
            &live,
            out,
        );
    }
    out.count = count;
}

/// One row of [`scan_cell`] for any cell: one pass per face plane, then the reciprocals and
/// `f`, then a branch-free compaction; returns the new fragment count.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn row_general(
    setup: &CellSetup,
    view: &View,
    jf: f64,
    cols: &[f64],
    k_table: &[f64],
    (entry_row, exit_row, covered_row): (&mut [f64], &mut [f64], &mut [bool]),
    row_base: usize,
    mut count: usize,
    live: &impl Fn(usize) -> bool,
    out: &mut Fragments,
) -> usize {
    let front = &setup.front[..setup.n_front];
    let back = &setup.back[..setup.n_back];
    let edge = &setup.edge[..setup.n_edge];
    let n = cols.len();
    let entry = &mut entry_row[..n];
    let exit = &mut exit_row[..n];
    let covered = &mut covered_row[..n];
    covered.fill(true);
    for a in edge {
        let (row, di) = (a.row(jf), a.di);
        // Exactly on the plane: decide as for the pixel nudged by (+ε, +ε²).
        let tie = a.di < 0.0 || (a.di == 0.0 && a.dj < 0.0);
        for (c, &fi) in covered.iter_mut().zip(cols) {
            let x = row + di * fi;
            *c &= x < 0.0 || (x == 0.0 && tie);
        }
    }
    // Entry and exit by planes; the starting values are the identities of min / max
    // (perspective: `w_in = min w`, `w_out = max(0, max w)`; orthographic:
    // `t_in = max(0, max t)`, `t_out = min t`).
    let (entry_init, exit_init) = if view.perspective {
        (f64::INFINITY, 0.0)
    } else {
        (0.0, f64::INFINITY)
    };
    entry.fill(entry_init);
    exit.fill(exit_init);
    for a in front {
        let (row, di) = (a.row(jf), a.di);
        if view.perspective {
            for (e, &fi) in entry.iter_mut().zip(cols) {
                *e = e.min(row + di * fi);
            }
        } else {
            for (e, &fi) in entry.iter_mut().zip(cols) {
                *e = e.max(row + di * fi);
            }
        }
    }
    for a in back {
        let (row, di) = (a.row(jf), a.di);
        if view.perspective {
            for (e, &fi) in exit.iter_mut().zip(cols) {
                *e = e.max(row + di * fi);
            }
        } else {
            for (e, &fi) in exit.iter_mut().zip(cols) {
                *e = e.min(row + di * fi);
            }
        }
    }
    if view.perspective {
        for ((c, e), x) in covered
            .iter_mut()
            .zip(entry.iter_mut())
            .zip(exit.iter_mut())
        {
            *c &= *e > *x && *x > 0.0;
            // τ = 1/w; a cell containing the eye has no front face, w_in = ∞, τ_in = 0.
            *e = 1.0 / *e;
            *x = 1.0 / *x;
        }
    } else {
        for ((c, e), x) in covered.iter_mut().zip(entry.iter()).zip(exit.iter_mut()) {
            *c &= *e < *x && *x < f64::INFINITY;
            // Uncovered pixels are dropped below; keep their arithmetic finite.
            if !*c {
                *x = *e;
            }
        }
    }
    let v = view.dv * jf + view.v0;
    for (q, &fi) in cols.iter().enumerate() {
        let p = row_base + q;
        let (t_in, t_out) = (entry[q], exit[q]);
        let (len, f_in, f_out) = if view.perspective {
            let len = k_table[p] * (t_out - t_in);
            let (f_in, f_out) = match &setup.field {
                FieldSetup::Linear { fe, g } => {
                    let gg = g.row(jf) + g.di * fi;
                    (fe.c + t_in * gg, fe.c + t_out * gg)
                }
                FieldSetup::General(fld) => {
                    if !covered[q] {
                        continue;
                    }
                    let u = view.du * fi + view.u0;
                    let d = view.forward + u * view.right + v * view.up;
                    (
                        fld.eval(view.eye + t_in * d),
                        fld.eval(view.eye + t_out * d),
                    )
                }
            };
            (len, f_in, f_out)
        } else {
            let len = t_out - t_in;
            let (f_in, f_out) = match &setup.field {
                FieldSetup::Linear { fe, g } => {
                    let f0 = fe.row(jf) + fe.di * fi;
                    (f0 + t_in * g.c, f0 + t_out * g.c)
                }
                FieldSetup::General(fld) => {
                    if !covered[q] {
                        continue;
                    }
                    let u = view.du * fi + view.u0;
                    let o = view.eye + u * view.right + v * view.up;
                    (
                        fld.eval(o + t_in * view.forward),
                        fld.eval(o + t_out * view.forward),
                    )
                }
            };
            (len, f_in, f_out)
        };
        // Branch-free compaction: always write, advance only for kept fragments.
        out.pixel[count] = p as u32;
        out.length[count] = len;
        out.f_in[count] = f_in;
        out.f_out[count] = f_out;
        count += usize::from(covered[q] && live(p));
    }
    count
}

/// One row of [`scan_cell`] for a cell with at most three entry and three exit planes, no
/// edge-on face and a linear field; returns the new fragment count. The planes are padded
/// with the identities of the min / max (`∞` or `0` with a zero slope, which evaluate to
/// exactly that at every pixel), so each pixel's entry and exit are bitwise those of the
/// general path.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn row_small<const PERSPECTIVE: bool>(
    front: &[Affine],
    back: &[Affine],
    fe: Affine,
    g: Affine,
    jf: f64,
    cols: &[f64],
    k: &[f64],
    row_base: usize,
    mut count: usize,
    live: &impl Fn(usize) -> bool,
    out: FragmentsMut<'_>,
) -> usize {
    let FragmentsMut {
        pixel,
        length,
        f_in: out_in,
        f_out: out_out,
    } = out;
    let (front_pad, back_pad) = if PERSPECTIVE {
        (f64::INFINITY, 0.0)
    } else {
        (0.0, f64::INFINITY)
    };
    let mut fr = [front_pad; 3];
    let mut fd = [0.0f64; 3];
    for (q, a) in front.iter().enumerate() {
        fr[q] = a.row(jf);
        fd[q] = a.di;
    }
    let mut br = [back_pad; 3];
    let mut bd = [0.0f64; 3];
    for (q, a) in back.iter().enumerate() {
        br[q] = a.row(jf);
        bd[q] = a.di;
    }
    let (g_row, g_di) = (g.row(jf), g.di);
    let (fe_row, fe_di) = (fe.row(jf), fe.di);
    for (q, &fi) in cols.iter().enumerate() {
        let p = row_base + q;
        let (len, f_in, f_out, covered) = if PERSPECTIVE {
            let w_in = f64::INFINITY
                .min(fr[0] + fd[0] * fi)
                .min(fr[1] + fd[1] * fi)
                .min(fr[2] + fd[2] * fi);
            let w_out = 0.0f64
                .max(br[0] + bd[0] * fi)
                .max(br[1] + bd[1] * fi)
                .max(br[2] + bd[2] * fi);
            let covered = w_in > w_out && w_out > 0.0;
            // A cell containing the eye has no entry plane: w_in = ∞, τ_in = 0.
            let (t_in, t_out) = (1.0 / w_in, 1.0 / w_out);
            let gg = g_row + g_di * fi;
            (
                k[q] * (t_out - t_in),
                fe.c + t_in * gg,
                fe.c + t_out * gg,
                covered,
            )
        } else {
            let t_in = 0.0f64
                .max(fr[0] + fd[0] * fi)
                .max(fr[1] + fd[1] * fi)
                .max(fr[2] + fd[2] * fi);
            let t_out = f64::INFINITY
                .min(br[0] + bd[0] * fi)
                .min(br[1] + bd[1] * fi)
                .min(br[2] + bd[2] * fi);
            let covered = t_in < t_out && t_out < f64::INFINITY;
            let f0 = fe_row + fe_di * fi;
            (t_out - t_in, f0 + t_in * g.c, f0 + t_out * g.c, covered)
        };
        pixel[count] = p as u32;
        length[count] = len;
        out_in[count] = f_in;
        out_out[count] = f_out;
        count += usize::from(covered && live(p));
    }
    count
}
