//! Cells with surface layers: contour crossings and clip planes (paper §5–§6).
//!
//! A cell whose vertex values straddle a contour value, or that a clip plane cuts, leaves the
//! fused kernels and is drawn here one pixel at a time:
//!
//! 1. **Coverage** exactly as [`crate::raster::scan_cell`] decides it (the same plane
//!    arithmetic, so shared faces stay seamless), remembering which plane the ray enters and
//!    leaves by.
//! 2. **`f` at the entry and exit.** In a cell holding a contour, `f` on a face is evaluated
//!    from the *face's own* linear function, built from its three corners in ascending
//!    vertex-id order ([`geom::simplex::triangle_gradient`](tetcloud_geom::simplex)). The
//!    ray's parameter at a shared face is already bitwise equal in both cells (the fill
//!    rule), so both cells see the very same `f` there; with the crossing rule of
//!    [`crate::slicing`] (a value equal to `c` counts as above it) a ray that passes from
//!    `f < c` to `f ≥ c` through any chain of cells crosses the surface exactly once per
//!    change of side — the surface is watertight, with no pinholes along cell faces or
//!    edges and no double layers, even where whole faces lie exactly on the isovalue (integer
//!    lattice data).
//!    A cell is sliced only at its own levels, those in `(lo, hi]` of its vertex values: a cell
//!    whose corners are all at or above a level lies above it everywhere, even where `f`
//!    from its own field rounds to just below the level on a face that lies on it.
//! 3. **Slicing** at band breaks and contour values together ([`for_each_slice`]): cloud
//!    pieces are integrated as everywhere else, each crossing adds a shaded layer
//!    ([`Shader::layer`]) at the exact point where `f = c` on the ray.
//! 4. **Normals**: the vertex gradients interpolated barycentrically at the crossing point
//!    (one affine map per cell), normalized and turned towards the eye. The interpolant is
//!    continuous across faces, so the surface shades smoothly, without facets. Glass
//!    transmittance is computed at the contour polygon's vertices (on the cell's edges, from
//!    the gradients interpolated along them) and interpolated across the polygon, as §6
//!    prescribes; along a shared face the two polygons share their edge's end values, so the
//!    glass has no seams either.
//! 5. **Boxes** holding a contour are split into five tetrahedra by the paper's odd/even rule
//!    ([`ConvexCells::split_tets`]), so neighbouring boxes split their shared face along the
//!    same diagonal and their surfaces meet without holes; the five are drawn in their own
//!    front-to-back order (the corners whose face with the central one faces the eye, then
//!    the central one, then the rest). Boxes without a contour stay whole.
//! 6. **Clip planes** are extra faces of the cells they cut; with `cap` a ray that enters or
//!    leaves a cell through the plane meets an opaque layer coloured by `f` there.
//!
//! Each pixel's cell contribution (pieces and layers, front to back) becomes one
//! [`Segment`], composited in either direction: front-to-back and back-to-front give the same
//! image, and an opaque layer ends the pixel (early termination).

use tetcloud_geom::{
    mesh::FACE_VERTICES,
    orient3d, orient3d_direction,
    simplex::{tet_gradient, triangle_gradient, vector_interpolant},
    DMat3, DVec3, Orientation,
};

use crate::cells::{CellField, ConvexCells, TET_FACES};
use crate::composite::{Compositing, TileBuffer};
use crate::integrate::{expm1_nonpositive, integrate_band, BandKernel, Segment};
use crate::raster::{linear_field_affine, Affine, CellSetup, PixelRect, TileScan, View, CLIP_ID};
use crate::slicing::{for_each_slice, Slice};
use crate::surfaces::{cap_color, cap_surface, Shader, Surfaces, Transparency};

use crate::transfer::TransferFunction;

/// A plane id meaning "no plane": the ray starts in the cell (eye inside, or `t = 0`).
const NO_PLANE: u8 = u8::MAX;

/// Relative difference under which a clip plane and a face of the cell lying in it count as
/// one plane (they are computed from different numbers, so they differ by rounding).
const TIE: f64 = 64.0 * f64::EPSILON;

/// What every special cell of a frame shares.
pub(crate) struct LayerContext<'a> {
    pub tf: &'a TransferFunction,
    pub kernels: &'a [Option<BandKernel>],
    pub surfaces: &'a Surfaces,
    pub shader: &'a Shader,
    /// Per-vertex gradients for the normals (`None`: each tetrahedron's own gradient).
    pub gradients: Option<&'a [DVec3]>,
    pub view: &'a View,
    pub mode: Compositing,
    pub thr: f64,
    /// Front to back with constant band colours: grey-band pieces join the depth runs.
    pub accumulate: bool,
}

/// How a cell meets the clip planes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ClipFate {
    /// On the kept side of every plane.
    Whole,
    /// Wholly on the discarded side of some plane.
    Discarded,
    /// Cut by some planes (bit `k` set for plane `k`), kept by the others.
    Cut(u8),
}

/// Classifies vertex positions `pts` against the frame's clip planes. A cell with a face
/// lying exactly in a capping plane (three or more vertices on it, none on the discarded
/// side) counts as cut by it too, so that the cap is painted on that face (lattices cut
/// through a plane of vertices).
pub(crate) fn clip_fate(surfaces: &Surfaces, pts: impl Iterator<Item = DVec3> + Clone) -> ClipFate {
    let mut cut = 0u8;
    for (k, plane) in surfaces.clips().iter().enumerate() {
        let (mut kept, mut dropped, mut on) = (false, false, 0usize);
        for p in pts.clone() {
            let d = plane.signed_distance(p);
            kept |= d > 0.0;
            dropped |= d < 0.0;
            on += usize::from(d == 0.0);
        }
        match (kept, dropped) {
            (false, _) => return ClipFate::Discarded,
            (true, true) => cut |= 1 << k,
            (true, false) if plane.cap && on >= 3 => cut |= 1 << k,
            (true, false) => {}
        }
    }
    if cut == 0 {
        ClipFate::Whole
    } else {
        ClipFate::Cut(cut)
    }
}

/// A tile worker's scratch for special cells.
#[derive(Clone, Debug, Default)]
pub(crate) struct LayerScratch {
    pub polygons: Vec<Option<Polygon>>,
}

/// Draws a special cell (see the module docs) into `buf`; returns the fragments drawn.
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_cell<M: ConvexCells + ?Sized>(
    ctx: &LayerContext<'_>,
    mesh: &M,
    values: &[f64],
    cell: usize,
    rect: PixelRect,
    setup: &mut CellSetup,
    scan: &TileScan,
    buf: &mut TileBuffer,
    scratch: &mut LayerScratch,
) -> u64 {
    let verts = mesh.cell_vertices(cell);
    let points = mesh.points();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in verts {
        lo = lo.min(values[v as usize]);
        hi = hi.max(values[v as usize]);
    }
    let has_levels = ctx.surfaces.has_level_in(lo, hi);
    if verts.len() == 4 {
        let ids = [verts[0], verts[1], verts[2], verts[3]];
        return draw_tet(ctx, points, values, ids, rect, setup, scan, buf, scratch);
    }
    if has_levels {
        if let Some(tets) = mesh.split_tets(cell) {
            let mut total = 0;
            for t in split_order(points, &tets, ctx.view) {
                total += draw_tet(
                    ctx, points, values, tets[t], rect, setup, scan, buf, scratch,
                );
            }
            return total;
        }
    }
    // A clipped box without contours: its own field. (Drawable meshes hold tetrahedra or
    // lattice boxes, and boxes holding contours were split above; a cell that could not be
    // split would find its crossings from `f` at the ray's ends.)
    let cut = match clip_fate(ctx.surfaces, verts.iter().map(|&v| points[v as usize])) {
        ClipFate::Discarded => return 0,
        ClipFate::Whole => 0,
        ClipFate::Cut(c) => c,
    };
    if setup.prepare(mesh, values, cell, ctx.view).is_err() {
        return 0;
    }
    add_clips(ctx, setup, cut);
    let cell = LayerCell::own_field(ctx.surfaces, setup, lo, hi);
    scan_layers(ctx, &cell, setup, rect, scan, buf, &[])
}

/// Draws one tetrahedron (of the mesh, or of a split box) with its contour layers and clip
/// planes.
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_tet(
    ctx: &LayerContext<'_>,
    points: &[DVec3],
    values: &[f64],
    ids: [u32; 4],
    rect: PixelRect,
    setup: &mut CellSetup,
    scan: &TileScan,
    buf: &mut TileBuffer,
    scratch: &mut LayerScratch,
) -> u64 {
    let p = ids.map(|v| points[v as usize]);
    let cut = match clip_fate(ctx.surfaces, p.iter().copied()) {
        ClipFate::Discarded => return 0,
        ClipFate::Whole => 0,
        ClipFate::Cut(c) => c,
    };
    let f = ids.map(|v| values[v as usize]);
    let gradient = tet_gradient(p, f).unwrap_or(DVec3::ZERO);
    let field = CellField::Linear {
        origin: p[0],
        value: f[0],
        gradient,
    };
    setup.prepare_cell(points, &ids, TET_FACES, field, ctx.view);
    add_clips(ctx, setup, cut);
    let cell = LayerCell::tet(ctx, points, values, ids, gradient, &mut scratch.polygons);
    scan_layers(ctx, &cell, setup, rect, scan, buf, &scratch.polygons)
}

fn add_clips(ctx: &LayerContext<'_>, setup: &mut CellSetup, cut: u8) {
    for (k, plane) in ctx.surfaces.clips().iter().enumerate() {
        if cut & (1 << k) != 0 {
            setup.add_clip(plane, k, ctx.view);
        }
    }
}

/// The front-to-back order of the five tetrahedra of a split box: `tets[0]` is the central
/// one, each other shares a face with it and is drawn first when the eye is on its side of
/// that face (exact `orient3d`; `orient3d_direction` for orthographic views).
pub(crate) fn split_order(points: &[DVec3], tets: &[[u32; 4]; 5], view: &View) -> [usize; 5] {
    let central = tets[0];
    let (mut front, mut back) = ([0usize; 4], [0usize; 4]);
    let (mut nf, mut nb) = (0, 0);
    for (k, t) in tets.iter().enumerate().skip(1) {
        let shared: Vec<u32> = t.iter().copied().filter(|v| central.contains(v)).collect();
        let apex = t.iter().copied().find(|v| !central.contains(v));
        let (Some(apex), [a, b, c]) = (apex, shared.as_slice()) else {
            back[nb] = k;
            nb += 1;
            continue;
        };
        let [a, b, c] = [*a, *b, *c].map(|v| points[v as usize]);
        let apex_side = orient3d(a, b, c, points[apex as usize]);
        let eye_side = if view.perspective {
            orient3d(a, b, c, view.eye)
        } else {
            match orient3d_direction(a, b, c, view.forward) {
                Orientation::Positive => Orientation::Negative,
                Orientation::Negative => Orientation::Positive,
                Orientation::Zero => Orientation::Zero,
            }
        };
        if eye_side == apex_side {
            front[nf] = k;
            nf += 1;
        } else {
            back[nb] = k;
            nb += 1;
        }
    }
    let mut order = [0usize; 5];
    order[..nf].copy_from_slice(&front[..nf]);
    order[nf] = 0;
    order[nf + 1..].copy_from_slice(&back[..nb]);
    order
}

/// A special cell prepared for its pixels.
pub(crate) struct LayerCell {
    /// `f` on each face of a tetrahedron holding a contour, from the face's own corners.
    face_fields: [Option<(Affine, Affine)>; 4],
    /// The contour levels the cell's values straddle: `levels[first_level..last_level]`.
    first_level: usize,
    last_level: usize,
    /// A bound on how far `f` from the cell's own field and from a face's field may differ
    /// at one point (rounding, and the fields' residuals at their corners): a crossing is
    /// decided from the cell's field only when both ends are farther than this from the
    /// level.
    near: f64,
    /// The gradient interpolant: `p0`, the gradient at `p0` and the matrix `M`.
    normals: Option<(DVec3, DVec3, DMat3)>,
    /// The cell's own gradient (normal fallback).
    gradient: DVec3,
}

/// A contour polygon (3 or 4 corners on the cell's edges) with the glass transmittance at
/// each corner, for interpolating it across the polygon.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Polygon {
    n: usize,
    /// Corners projected to the plane of the two axes other than `drop`.
    uv: [[f64; 2]; 4],
    t: [f64; 4],
    drop: usize,
}

impl LayerCell {
    /// A cell drawn with its own field (not split into tetrahedra) whose vertex values span
    /// `[lo, hi]`.
    fn own_field(surfaces: &Surfaces, setup: &CellSetup, lo: f64, hi: f64) -> Self {
        let gradient = match setup.general_field() {
            Some(CellField::Linear { gradient, .. }) => *gradient,
            _ => DVec3::ZERO,
        };
        let levels = surfaces.levels_in(lo, hi);
        let (first_level, last_level) = (levels.start, levels.end);
        Self {
            face_fields: [None; 4],
            first_level,
            last_level,
            near: f64::INFINITY,
            normals: None,
            gradient,
        }
    }

    #[allow(clippy::too_many_arguments)]
    pub fn tet(
        ctx: &LayerContext<'_>,
        points: &[DVec3],
        values: &[f64],
        ids: [u32; 4],
        gradient: DVec3,
        polygons: &mut Vec<Option<Polygon>>,
    ) -> Self {
        let p = ids.map(|v| points[v as usize]);
        let f = ids.map(|v| values[v as usize]);
        let (lo, hi) = f
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let levels = ctx.surfaces.levels_in(lo, hi);
        let (first_level, last_level) = (levels.start, levels.end);
        polygons.clear();
        let mut face_fields = [None; 4];
        // Rounding of f = value + g·(x − origin) along rays from the eye, and each field's
        // misfit at its own corners (a poorly conditioned face gradient shows up there).
        let reach = p
            .iter()
            .map(|&x| (x - ctx.view.eye).abs().element_sum())
            .fold(0.0, f64::max);
        let error = |origin: DVec3, value: f64, g: DVec3, corners: &[usize]| -> f64 {
            let misfit = corners
                .iter()
                .map(|&k| (value + g.dot(p[k] - origin) - f[k]).abs())
                .fold(0.0, f64::max);
            misfit + 64.0 * f64::EPSILON * (value.abs() + 2.0 * g.abs().max_element() * reach)
        };
        let mut near = error(p[0], f[0], gradient, &[0, 1, 2, 3]);
        if first_level < last_level {
            for (k, slots) in FACE_VERTICES.iter().enumerate() {
                let mut order = *slots;
                order.sort_unstable_by_key(|&s| ids[s]);
                let fp = order.map(|s| p[s]);
                let fv = order.map(|s| f[s]);
                match triangle_gradient(fp, fv) {
                    Some(g) => {
                        face_fields[k] = Some(linear_field_affine(ctx.view, fp[0], fv[0], g));
                        near = near.max(error(fp[0], fv[0], g, &order));
                    }
                    None => near = f64::INFINITY,
                }
            }
        }
        // Both values are off by at most their own error: twice the larger one separates.
        let near = 2.0 * near;
        let vertex_gradients = ctx
            .gradients
            .map(|gs| ids.map(|v| gs[v as usize]))
            .filter(|g| g.iter().all(|x| x.is_finite()));
        let normals =
            vertex_gradients.and_then(|g| vector_interpolant(p, g).map(|m| (p[0], g[0], m)));
        for (k, contour) in ctx.surfaces.contours()[first_level..last_level]
            .iter()
            .enumerate()
        {
            let _ = k;
            polygons.push(match contour.transparency {
                Transparency::Glass(kappa) => Some(glass_polygon(
                    ctx,
                    &p,
                    &f,
                    &ids,
                    vertex_gradients.as_ref(),
                    gradient,
                    contour.value,
                    kappa,
                )),
                Transparency::Opacity(_) => None,
            });
        }
        Self {
            face_fields,
            first_level,
            last_level,
            near: if near.is_finite() {
                near
            } else {
                f64::INFINITY
            },
            normals,
            gradient,
        }
    }

    /// The levels the cell's values straddle.
    pub fn levels<'s>(&self, surfaces: &'s Surfaces) -> &'s [f64] {
        &surfaces.levels()[self.first_level..self.last_level]
    }

    /// The gradient interpolant `(p0, g(p0), M)`, if the vertex gradients give one.
    pub fn normals(&self) -> Option<(DVec3, DVec3, DMat3)> {
        self.normals
    }

    /// The cell's own gradient.
    pub fn gradient(&self) -> DVec3 {
        self.gradient
    }

    /// See [`LayerCell::near`]'s field doc.
    pub fn near(&self) -> f64 {
        self.near
    }

    /// Whether `f` is too close to one of the cell's levels to decide a crossing from the
    /// cell's own field.
    #[inline]
    fn is_near(&self, ctx: &LayerContext<'_>, f: f64) -> bool {
        self.levels(ctx.surfaces)
            .iter()
            .any(|&c| (f - c).abs() <= self.near)
    }

    /// The layer of contour `contour` at its crossing point `x`, seen along `to_eye`.
    #[inline]
    fn layer(
        &self,
        ctx: &LayerContext<'_>,
        polygons: &[Option<Polygon>],
        contour: usize,
        x: DVec3,
        to_eye: DVec3,
    ) -> Segment {
        let surface = &ctx.surfaces.contours()[contour];
        let n = self.normal_at(x, to_eye);
        let t = match surface.transparency {
            Transparency::Opacity(a) => 1.0 - a,
            Transparency::Glass(_) => contour
                .checked_sub(self.first_level)
                .and_then(|k| polygons.get(k).copied().flatten())
                .map_or(1.0, |poly| poly.transmittance_at(x)),
        };
        ctx.shader.layer(surface, n, to_eye, t)
    }

    /// The unit normal at `x` facing the viewer (`v` towards the eye).
    #[inline]
    fn normal_at(&self, x: DVec3, v: DVec3) -> DVec3 {
        let raw = match self.normals {
            Some((p0, g0, m)) => g0 + m * (x - p0),
            None => self.gradient,
        };
        let n = unit_or(raw, self.gradient, v);
        if n.dot(v) < 0.0 {
            -n
        } else {
            n
        }
    }
}

/// `a` normalized, else `b` normalized, else `c` (which is a unit vector).
#[inline]
fn unit_or(a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    a.try_normalize().or_else(|| b.try_normalize()).unwrap_or(c)
}

/// The glass polygon of level `c` in a tetrahedron: its corners on the edges whose ends lie
/// on both sides of `c` (a value equal to `c` counts as above), each corner interpolated from
/// the edge's lower-id end, so that the two cells sharing an edge agree bitwise.
#[allow(clippy::too_many_arguments)]
fn glass_polygon(
    ctx: &LayerContext<'_>,
    p: &[DVec3; 4],
    f: &[f64; 4],
    ids: &[u32; 4],
    vertex_gradients: Option<&[DVec3; 4]>,
    gradient: DVec3,
    c: f64,
    kappa: f64,
) -> Polygon {
    let below: Vec<usize> = (0..4).filter(|&i| f[i] < c).collect();
    let above: Vec<usize> = (0..4).filter(|&i| f[i] >= c).collect();
    let edges: Vec<(usize, usize)> = match (below.as_slice(), above.as_slice()) {
        ([a], rest) | (rest, [a]) if rest.len() == 3 => rest.iter().map(|&b| (*a, b)).collect(),
        ([a0, a1], [b0, b1]) => vec![(*a0, *b0), (*a0, *b1), (*a1, *b1), (*a1, *b0)],
        _ => Vec::new(),
    };
    let drop = {
        let g = gradient.abs();
        if g.x >= g.y && g.x >= g.z {
            0
        } else if g.y >= g.z {
            1
        } else {
            2
        }
    };
    let mut poly = Polygon {
        n: edges.len(),
        uv: [[0.0; 2]; 4],
        t: [1.0; 4],
        drop,
    };
    for (k, &(a, b)) in edges.iter().enumerate() {
        let (a, b) = if ids[a] < ids[b] { (a, b) } else { (b, a) };
        let s = (c - f[a]) / (f[b] - f[a]);
        let x = p[a] + s * (p[b] - p[a]);
        let g = match vertex_gradients {
            Some(g) => g[a] + s * (g[b] - g[a]),
            None => gradient,
        };
        let v = if ctx.view.perspective {
            (ctx.view.eye - x).normalize_or(-ctx.view.forward)
        } else {
            -ctx.view.forward
        };
        let n = unit_or(g, gradient, v);
        let vn = v.dot(n).abs();
        poly.t[k] = if vn > 0.0 { (-kappa / vn).exp() } else { 0.0 };
        poly.uv[k] = project(x, drop);
    }
    poly
}

#[inline]
fn project(x: DVec3, drop: usize) -> [f64; 2] {
    match drop {
        0 => [x.y, x.z],
        1 => [x.z, x.x],
        _ => [x.x, x.y],
    }
}

impl Polygon {
    /// The transmittance at `x` (on the polygon's plane): barycentric over the fan triangle
    /// that holds it, clamped for points that rounding puts just outside.
    fn transmittance_at(&self, x: DVec3) -> f64 {
        let q = project(x, self.drop);
        let tri = |a: usize, b: usize, c: usize| -> ([f64; 3], f64) {
            let (pa, pb, pc) = (self.uv[a], self.uv[b], self.uv[c]);
            let det = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pc[0] - pa[0]) * (pb[1] - pa[1]);
            if det == 0.0 || !det.is_finite() {
                return ([1.0 / 3.0; 3], f64::NEG_INFINITY);
            }
            let wb = ((q[0] - pa[0]) * (pc[1] - pa[1]) - (pc[0] - pa[0]) * (q[1] - pa[1])) / det;
            let wc = ((pb[0] - pa[0]) * (q[1] - pa[1]) - (q[0] - pa[0]) * (pb[1] - pa[1])) / det;
            let w = [1.0 - wb - wc, wb, wc];
            let worst = w[0].min(w[1]).min(w[2]);
            (w, worst)
        };
        let blend = |w: [f64; 3], k: [usize; 3]| {
            let w = w.map(|x| x.max(0.0));
            let sum = w[0] + w[1] + w[2];
            if sum > 0.0 {
                (w[0] * self.t[k[0]] + w[1] * self.t[k[1]] + w[2] * self.t[k[2]]) / sum
            } else {
                (self.t[k[0]] + self.t[k[1]] + self.t[k[2]]) / 3.0
            }
        };
        match self.n {
            3 => blend(tri(0, 1, 2).0, [0, 1, 2]),
            4 => {
                let (w1, m1) = tri(0, 1, 2);
                let (w2, m2) = tri(0, 2, 3);
                if m1 >= m2 {
                    blend(w1, [0, 1, 2])
                } else {
                    blend(w2, [0, 2, 3])
                }
            }
            _ => 1.0,
        }
    }
}

/// Scans the prepared cell's pixels in `rect` and composites each covered live pixel's
/// contribution.
fn scan_layers(
    ctx: &LayerContext<'_>,
    cell: &LayerCell,
    setup: &CellSetup,
    rect: PixelRect,
    scan: &TileScan,
    buf: &mut TileBuffer,
    polygons: &[Option<Polygon>],
) -> u64 {
    let mut count = 0u64;
    for j in rect.y0..rect.y1 {
        let Some((x0, x1)) = setup.row_span(rect, j) else {
            continue;
        };
        for i in x0..x1 {
            count += u64::from(pixel_exact(ctx, cell, setup, scan, buf, polygons, i, j));
        }
    }
    count
}

/// One pixel of a prepared cell, with coverage, entry and exit exactly as
/// [`crate::raster::scan_cell`] decides them and `f` from the face values; `false` when the
/// cell does not cover the pixel or the pixel is no longer live.
#[allow(clippy::too_many_arguments)]
fn pixel_exact(
    ctx: &LayerContext<'_>,
    cell: &LayerCell,
    setup: &CellSetup,
    scan: &TileScan,
    buf: &mut TileBuffer,
    polygons: &[Option<Polygon>],
    i: u32,
    j: u32,
) -> bool {
    let planes = setup.planes();
    let view = ctx.view;
    let (fi, jf) = (f64::from(i), f64::from(j));
    let edge_ok = planes.edge.iter().all(|a| {
        let x = a.row(jf) + a.di * fi;
        let tie = a.di < 0.0 || (a.di == 0.0 && a.dj < 0.0);
        x < 0.0 || (x == 0.0 && tie)
    });
    if !edge_ok {
        return false;
    }
    let (t_in, id_in, t_out, id_out) = if view.perspective {
        let (mut w_in, mut id_in) = (f64::INFINITY, NO_PLANE);
        for (a, &id) in planes.front.iter().zip(planes.front_id) {
            let w = a.row(jf) + a.di * fi;
            if w < w_in {
                (w_in, id_in) = (w, id);
            } else if id >= CLIP_ID && w <= w_in * (1.0 + TIE) {
                // A clip plane through a face of the cell: the ray enters by the cut.
                id_in = id;
            }
        }
        let (mut w_out, mut id_out) = (0.0f64, NO_PLANE);
        for (a, &id) in planes.back.iter().zip(planes.back_id) {
            let w = a.row(jf) + a.di * fi;
            if w > w_out {
                (w_out, id_out) = (w, id);
            }
        }
        if !(w_in > w_out && w_out > 0.0) {
            return false;
        }
        (1.0 / w_in, id_in, 1.0 / w_out, id_out)
    } else {
        let (mut t_in, mut id_in) = (0.0f64, NO_PLANE);
        for (a, &id) in planes.front.iter().zip(planes.front_id) {
            let t = a.row(jf) + a.di * fi;
            if t > t_in {
                (t_in, id_in) = (t, id);
            } else if id >= CLIP_ID && t >= t_in - TIE * t_in.abs() && t_in > 0.0 {
                id_in = id;
            }
        }
        let (mut t_out, mut id_out) = (f64::INFINITY, NO_PLANE);
        for (a, &id) in planes.back.iter().zip(planes.back_id) {
            let t = a.row(jf) + a.di * fi;
            if t < t_out {
                (t_out, id_out) = (t, id);
            }
        }
        if !(t_in < t_out && t_out < f64::INFINITY) {
            return false;
        }
        (t_in, id_in, t_out, id_out)
    };
    let tile = scan.rect;
    let p = (j - tile.y0) as usize * scan.tw + (i - tile.x0) as usize;
    if ctx.thr > 0.0 && !buf.is_live_with_run(p, ctx.thr) {
        return false;
    }
    let k = if view.perspective { scan.k[p] } else { 1.0 };
    let ray = RayAt::new(view, fi, jf, k);
    let f_in = f_at(cell, setup, &ray, view, id_in, t_in, (fi, jf));
    let f_out = f_at(cell, setup, &ray, view, id_out, t_out, (fi, jf));
    if let Some(layer) = cap_layer(ctx, &ray, id_in, f_in) {
        // Opaque: nothing behind it shows.
        buf.flush(p, ctx.kernels);
        buf.add(p, &layer, ctx.mode);
        buf.end_fragment(p, ctx.thr);
        return true;
    }
    let (x_in, x_out) = (ray.at(t_in), ray.at(t_out));
    composite_slices(
        ctx,
        cell,
        polygons,
        buf,
        p,
        ray.scale * (t_out - t_in),
        (f_in, f_out),
        |at, _| x_in + at * (x_out - x_in),
        ray.to_eye,
        cap_layer(ctx, &ray, id_out, f_out),
    );
    true
}

/// A fragment a fused kernel left to the caller ([`crate::runs::LaneExclusion`]): `f` at its
/// ends comes from the cell's own field. Unless it is close enough to a contour value that
/// only the face values can decide the crossing (then the pixel is redone exactly), it is
/// sliced here, each crossing point found on the cell's plane `f = c`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish_fragment(
    ctx: &LayerContext<'_>,
    cell: &LayerCell,
    setup: &CellSetup,
    scan: &TileScan,
    buf: &mut TileBuffer,
    polygons: &[Option<Polygon>],
    p: usize,
    (length, f_in, f_out): (f64, f64, f64),
    alone: Option<(usize, &BandKernel)>,
) {
    let tile = scan.rect;
    let (i, j) = (
        tile.x0 + (p % scan.tw) as u32,
        tile.y0 + (p / scan.tw) as u32,
    );
    let Some((fe, g)) = setup.linear_field() else {
        return;
    };
    if cell.is_near(ctx, f_in) || cell.is_near(ctx, f_out) {
        pixel_exact(ctx, cell, setup, scan, buf, polygons, i, j);
        return;
    }
    let view = ctx.view;
    let (fi, jf) = (f64::from(i), f64::from(j));
    let k = if view.perspective { scan.k[p] } else { 1.0 };
    let ray = RayAt::new(view, fi, jf, k);
    let crossing_point = |c: f64| {
        let t = if view.perspective {
            (c - fe.c) / (g.row(jf) + g.di * fi)
        } else {
            (c - (fe.row(jf) + fe.di * fi)) / g.c
        };
        ray.at(t)
    };
    // The common case: one crossing inside the cell's one grey band, with depth runs. The
    // same pieces and layer as the general slicing below, without its searches.
    let levels = cell.levels(ctx.surfaces);
    if let (true, Some((band, kern)), [c]) = (ctx.accumulate, alone, levels) {
        let c = *c;
        if kern.contains(f_in, f_out) && (f_in < c) != (f_out < c) {
            let at = ((c - f_in) / (f_out - f_in)).clamp(0.0, 1.0);
            let band = band as u32;
            buf.add_depth(
                p,
                band,
                kern.depth(length * at, f_in, c),
                ctx.kernels,
                ctx.thr,
            );
            let layer = cell.layer(
                ctx,
                polygons,
                cell.first_level,
                crossing_point(c),
                ray.to_eye,
            );
            buf.flush(p, ctx.kernels);
            buf.add(p, &layer, Compositing::FrontToBack);
            let behind = kern.depth(length * (1.0 - at), c, f_out);
            buf.add_depth(p, band, behind, ctx.kernels, ctx.thr);
            buf.end_fragment(p, ctx.thr);
            return;
        }
    }
    composite_slices(
        ctx,
        cell,
        polygons,
        buf,
        p,
        length,
        (f_in, f_out),
        |_, c| crossing_point(c),
        ray.to_eye,
        None,
    );
}

/// The cap layer where the ray meets capping clip plane `id` (else `None`).
#[inline]
fn cap_layer(ctx: &LayerContext<'_>, ray: &RayAt, id: u8, f: f64) -> Option<Segment> {
    let k = id.checked_sub(CLIP_ID)? as usize;
    let plane = ctx.surfaces.clips().get(k).filter(|c| c.cap)?;
    let v = ray.to_eye;
    let n = unit_or(plane.normal, DVec3::Z, v);
    let n = if n.dot(v) < 0.0 { -n } else { n };
    let color = cap_color(f, ctx.surfaces.cap_range());
    Some(ctx.shader.layer(&cap_surface(color), n, v, 0.0))
}

/// Composites a segment of world length `length` with `f` from `f_in` to `f_out` into pixel
/// `p`: its cloud pieces and contour layers in ray order (`point(at, c)` gives the crossing
/// point of level `c` at fraction `at`), then `exit_cap`. Front to back each step goes into
/// the pixel as it comes (grey-band pieces join the depth runs); back to front the steps are
/// combined first and composited once.
#[allow(clippy::too_many_arguments)]
#[inline]
fn composite_slices(
    ctx: &LayerContext<'_>,
    cell: &LayerCell,
    polygons: &[Option<Polygon>],
    buf: &mut TileBuffer,
    p: usize,
    length: f64,
    (f_in, f_out): (f64, f64),
    point: impl Fn(f64, f64) -> DVec3,
    to_eye: DVec3,
    exit_cap: Option<Segment>,
) {
    let tf = ctx.tf;
    let contours = ctx.surfaces.contours();
    let front_to_back = ctx.mode == Compositing::FrontToBack;
    let mut acc = Segment::EMPTY;
    let mut put = |buf: &mut TileBuffer, seg: Segment| {
        if front_to_back {
            buf.flush(p, ctx.kernels);
            buf.add(p, &seg, Compositing::FrontToBack);
        } else {
            acc = acc.then(seg);
        }
    };
    // Only the cell's own levels: `f` rounded along the ray may dip below a level that every
    // vertex is at or above (a face lying on the isovalue), which is no crossing.
    for_each_slice(
        tf,
        cell.levels(ctx.surfaces),
        length,
        f_in,
        f_out,
        |s| match s {
            Slice::Piece {
                band,
                length,
                f_a,
                f_b,
            } => match &ctx.kernels[band] {
                Some(k) if ctx.accumulate => {
                    buf.add_depth(
                        p,
                        band as u32,
                        k.depth(length, f_a, f_b),
                        ctx.kernels,
                        ctx.thr,
                    );
                }
                Some(k) => put(
                    buf,
                    k.segment(
                        expm1_nonpositive(-k.depth(length, f_a, f_b)),
                        tf.mode(),
                        f_a,
                        f_b,
                    ),
                ),
                None => put(
                    buf,
                    integrate_band(
                        &tf.bands()[band],
                        tf.density_scale(),
                        tf.mode(),
                        length,
                        f_a,
                        f_b,
                    ),
                ),
            },
            Slice::Crossing { contour, at } => {
                let contour = cell.first_level + contour;
                let x = point(at, contours[contour].value);
                put(buf, cell.layer(ctx, polygons, contour, x, to_eye));
            }
        },
    );
    if let Some(cap) = exit_cap {
        put(buf, cap);
    }
    if !front_to_back {
        buf.add(p, &acc, ctx.mode);
    }
    buf.end_fragment(p, ctx.thr);
}

/// A pixel's ray: `x(t) = origin + t·dir` (perspective: `dir` unnormalized, `t = τ`), the
/// world length per unit of `t`, and the unit vector towards the eye.
struct RayAt {
    origin: DVec3,
    dir: DVec3,
    scale: f64,
    to_eye: DVec3,
}

impl RayAt {
    #[inline]
    fn new(view: &View, fi: f64, jf: f64, k: f64) -> Self {
        let u = view.du * fi + view.u0;
        let v = view.dv * jf + view.v0;
        if view.perspective {
            let dir = view.forward + u * view.right + v * view.up;
            Self {
                origin: view.eye,
                dir,
                scale: k,
                to_eye: dir * (-1.0 / k),
            }
        } else {
            Self {
                origin: view.eye + u * view.right + v * view.up,
                dir: view.forward,
                scale: 1.0,
                to_eye: -view.forward,
            }
        }
    }

    #[inline]
    fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.dir
    }
}

/// `f` where the ray meets plane `id` at `t` (or starts, for [`NO_PLANE`]).
#[inline]
fn f_at(
    cell: &LayerCell,
    setup: &CellSetup,
    ray: &RayAt,
    view: &View,
    id: u8,
    t: f64,
    (fi, jf): (f64, f64),
) -> f64 {
    let eval = |(fe, g): (Affine, Affine)| {
        if view.perspective {
            fe.c + t * (g.row(jf) + g.di * fi)
        } else {
            (fe.row(jf) + fe.di * fi) + t * g.c
        }
    };
    if let Some(ff) = cell.face_fields.get(id as usize).copied().flatten() {
        return eval(ff);
    }
    match setup.linear_field() {
        Some(lin) => eval(lin),
        None => setup.general_field().map_or(0.0, |fld| fld.eval(ray.at(t))),
    }
}
