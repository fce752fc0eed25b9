//! The cells the lane kernels take ([`crate::runs`], [`crate::twoband`]): at most three
//! entry and three exit planes, no edge-on face, and `f` at a ray's entry and exit computed
//! on four lanes with exactly the operations of the general path ([`crate::raster`]), in the
//! same order, so that every lane's value is bitwise the per-pixel one:
//!
//! * a tetrahedron with its linear field ([`SmallTet`]): `f` is affine in the ray parameter;
//! * a lattice box with its trilinear field ([`SmallBox`]): the world points of entry and exit
//!   are formed from the pixel's ray and [`crate::cells::CellField::eval`]'s clamp and seven
//!   lerps run on them.

use tetcloud_geom::DVec3;
use wide::f64x4 as V;

use crate::raster::{Affine, CellSetup, PixelRect, SmallTet, View};
use crate::runs::{BoxHull, LaneHull, TetHull};

/// [`CellSetup::row_span`] on lanes for one kind of cell.
pub(crate) trait RowSpans: Sized {
    /// `None` when the cell's projected vertices do not fit (or some vertex is behind the
    /// eye): then [`CellSetup::row_span`] is used.
    fn new(setup: &CellSetup) -> Option<Self>;
    /// The columns of row `j` of `rect` to scan.
    fn row_span(&self, rect: PixelRect, j: u32) -> Option<(u32, u32)>;
}

impl<const VG: usize, const PG: usize> RowSpans for LaneHull<VG, PG> {
    #[inline(always)]
    fn new(setup: &CellSetup) -> Option<Self> {
        LaneHull::new(setup)
    }
    #[inline(always)]
    fn row_span(&self, rect: PixelRect, j: u32) -> Option<(u32, u32)> {
        LaneHull::row_span(self, rect, j)
    }
}

/// A cell the lane kernels take (module docs).
pub(crate) trait LaneCell {
    /// What one row's lanes share.
    type Row: Copy;
    /// The cell's row spans on lanes.
    type Hull: RowSpans;
    /// Entry and exit planes (`w` in perspective, `t` in orthographic), at most three each.
    fn planes(&self) -> (&[Affine], &[Affine]);
    /// The constants of row `jf`.
    fn row<const PERSPECTIVE: bool>(&self, jf: f64) -> Self::Row;
    /// `f` at the entry and exit of the lanes' rays, pixel columns `x`, ray parameters
    /// `t_in`, `t_out` (perspective: `τ = 1/w`; orthographic: `t`).
    fn ends<const PERSPECTIVE: bool>(&self, row: &Self::Row, x: V, t_in: V, t_out: V) -> (V, V);
}

/// [`SmallTet`]'s row: `f = fe + τ·g(i, j)` (perspective) or `fe(i, j) + t·g` (orthographic).
#[derive(Clone, Copy)]
pub(crate) struct TetRow {
    /// Perspective: `g`'s row value; orthographic: `fe`'s.
    row: V,
    /// Its slope along the row.
    di: V,
    /// Perspective: `fe`'s constant; orthographic: `g`'s.
    c: V,
}

impl LaneCell for SmallTet<'_> {
    type Row = TetRow;
    type Hull = TetHull;

    #[inline(always)]
    fn planes(&self) -> (&[Affine], &[Affine]) {
        (self.front, self.back)
    }

    #[inline(always)]
    fn row<const PERSPECTIVE: bool>(&self, jf: f64) -> TetRow {
        let (varying, constant) = if PERSPECTIVE {
            (self.g, self.fe)
        } else {
            (self.fe, self.g)
        };
        TetRow {
            row: V::splat(varying.row(jf)),
            di: V::splat(varying.di),
            c: V::splat(constant.c),
        }
    }

    #[inline(always)]
    fn ends<const PERSPECTIVE: bool>(&self, r: &TetRow, x: V, t_in: V, t_out: V) -> (V, V) {
        if PERSPECTIVE {
            let gg = r.row + r.di * x;
            (r.c + t_in * gg, r.c + t_out * gg)
        } else {
            let f0 = r.row + r.di * x;
            (f0 + t_in * r.c, f0 + t_out * r.c)
        }
    }
}

/// An axis-aligned box seen from outside with its trilinear field (see
/// [`crate::raster::CellSetup::small_box`]).
#[derive(Clone, Copy)]
pub(crate) struct SmallBox<'a> {
    front: &'a [Affine],
    back: &'a [Affine],
    /// Minimum corner and `hi − lo`, per axis.
    lo: [V; 3],
    size: [V; 3],
    /// Corner values in VTK hexahedron order, and the differences the lerps take.
    v: [V; 8],
    dv01: V,
    dv32: V,
    dv45: V,
    dv76: V,
    /// The view: eye, forward, right, and the pixel-to-`u`/`v` affines.
    eye: [V; 3],
    forward: [V; 3],
    right: [V; 3],
    up: [f64; 3],
    du: V,
    u0: V,
    dv: f64,
    v0: f64,
}

/// [`SmallBox`]'s row: `v·up`.
#[derive(Clone, Copy)]
pub(crate) struct BoxRow {
    v_up: [V; 3],
}

impl<'a> SmallBox<'a> {
    /// The box `[lo, hi]` with corner values `values` behind the planes `front`, `back`.
    pub fn new(
        front: &'a [Affine],
        back: &'a [Affine],
        lo: DVec3,
        hi: DVec3,
        values: [f64; 8],
        view: &View,
    ) -> Self {
        let axes = |d: DVec3| [V::splat(d.x), V::splat(d.y), V::splat(d.z)];
        let s = V::splat;
        Self {
            front,
            back,
            lo: axes(lo),
            size: axes(hi - lo),
            v: values.map(V::splat),
            dv01: s(values[1] - values[0]),
            dv32: s(values[2] - values[3]),
            dv45: s(values[5] - values[4]),
            dv76: s(values[6] - values[7]),
            eye: axes(view.eye),
            forward: axes(view.forward),
            right: axes(view.right),
            up: view.up.to_array(),
            du: s(view.du),
            u0: s(view.u0),
            dv: view.dv,
            v0: view.v0,
        }
    }

    /// `CellField::eval` at the points `p`.
    #[inline(always)]
    fn eval(&self, p: [V; 3]) -> V {
        let r: [V; 3] = std::array::from_fn(|a| {
            ((p[a] - self.lo[a]) / self.size[a])
                .fast_max(V::ZERO)
                .fast_min(V::ONE)
        });
        let v = &self.v;
        let lerp = |a: V, b: V, t: V| a + (b - a) * t;
        let z0 = lerp(v[0] + self.dv01 * r[0], v[3] + self.dv32 * r[0], r[1]);
        let z1 = lerp(v[4] + self.dv45 * r[0], v[7] + self.dv76 * r[0], r[1]);
        lerp(z0, z1, r[2])
    }
}

impl LaneCell for SmallBox<'_> {
    type Row = BoxRow;
    type Hull = BoxHull;

    #[inline(always)]
    fn planes(&self) -> (&[Affine], &[Affine]) {
        (self.front, self.back)
    }

    #[inline(always)]
    fn row<const PERSPECTIVE: bool>(&self, jf: f64) -> BoxRow {
        let v = self.dv * jf + self.v0;
        BoxRow {
            v_up: self.up.map(|c| V::splat(v * c)),
        }
    }

    #[inline(always)]
    fn ends<const PERSPECTIVE: bool>(&self, r: &BoxRow, x: V, t_in: V, t_out: V) -> (V, V) {
        let u = self.du * x + self.u0;
        let at = |t: V| -> [V; 3] {
            std::array::from_fn(|a| {
                if PERSPECTIVE {
                    // eye + t·(forward + u·right + v·up)
                    let d = self.forward[a] + u * self.right[a] + r.v_up[a];
                    self.eye[a] + t * d
                } else {
                    // (eye + u·right + v·up) + t·forward
                    let o = self.eye[a] + u * self.right[a] + r.v_up[a];
                    o + t * self.forward[a]
                }
            })
        };
        (self.eval(at(t_in)), self.eval(at(t_out)))
    }
}
