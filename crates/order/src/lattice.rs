//! The exact visibility order of a lattice's boxes: a sweep away from the eye, no sort.
//!
//! Two boxes of a rectilinear lattice share a face only across one axis, and that face lies
//! in the plane `x_a = c[m]` of a lattice coordinate. Its constraint depends on that one axis:
//! the box on the eye's side of the plane comes first. Along axis `a`, the faces on one side
//! of the eye all point one way and those on the other side the other way, so ranking the
//! boxes along each axis by their distance `|m − p_a|` (in boxes) from the eye's box `p_a`
//! respects every face across that axis; nesting the three rankings (`z` outermost, `x`
//! innermost) respects all three, because two boxes sharing a face differ in one index only.
//!
//! The side test is exact: a face's four corners share the coordinate `c[m]`, so
//! `orient3d` of the face against the eye has the sign of `eye_a − c[m]` (and for an
//! orthographic direction `d`, of `−d_a`), which is one float comparison. A face whose plane
//! contains the eye imposes nothing, and neither ranking of its two boxes is wrong.
//! Decreasing (flipped) axes reverse the comparison. `O(cells)` with no sorting; the result
//! passes [`crate::check_cell_order`] on the lattice's faces (tests).

use std::cmp::Ordering;

use tetcloud_geom::cells::LatticeCells;

use crate::{OrderError, SortDirection, View};

/// Along one axis with coordinates `coords`: the box indices in non-decreasing distance from
/// the eye's box, for an eye (or the limit point of an orthographic view) whose side of each
/// coordinate plane is `side(c)` (`Less`: the eye is at smaller coordinates than `c`).
fn axis_sweep(coords: &[f64], flipped: bool, side: impl Fn(f64) -> Ordering) -> Vec<usize> {
    let n = coords.len() - 1;
    // Interior face m (between boxes m − 1 and m) puts box m first when the eye is on box m's
    // side of the plane c[m]; those faces are m = 1..=p, so p is the eye's box.
    let m_first = |m: usize| {
        let s = side(coords[m]);
        if flipped {
            s == Ordering::Less
        } else {
            s == Ordering::Greater
        }
    };
    let p = (1..n).take_while(|&m| m_first(m)).count();
    let mut out = Vec::with_capacity(n);
    out.push(p);
    for d in 1..n {
        if p + d < n {
            out.push(p + d);
        }
        if d <= p {
            out.push(p - d);
        }
    }
    out
}

/// The boxes of `lattice` in an exact visibility order for `view` (see the module docs).
///
/// # Errors
///
/// A non-finite eye or a zero or non-finite direction ([`View::validate`]).
///
/// ```
/// use tetcloud_geom::{CellMesh, DVec3};
/// use tetcloud_order::{check_cell_order, lattice_order, SortDirection, View};
/// let axis = vec![0.0, 1.0, 2.0, 3.0];
/// let mesh = CellMesh::lattice([axis.clone(), axis.clone(), axis]).unwrap();
/// let view = View::perspective(DVec3::new(-1.0, 0.5, 2.5)).unwrap();
/// let order = lattice_order(mesh.lattice_cells().unwrap(), &view, SortDirection::FrontToBack)
///     .unwrap();
/// // Box (0, 0, 2) holds the eye's x, y and z ranks 0: it comes first.
/// assert_eq!(order[0], 18);
/// check_cell_order(&mesh, &view, &order, SortDirection::FrontToBack).unwrap();
/// ```
pub fn lattice_order(
    lattice: &LatticeCells,
    view: &View,
    direction: SortDirection,
) -> Result<Vec<u32>, OrderError> {
    view.validate()?;
    let axes = lattice.axes();
    let flipped = lattice.flipped();
    let sweep = |a: usize| match *view {
        View::Perspective { eye } => axis_sweep(axes[a], flipped[a], |c| {
            eye[a].partial_cmp(&c).unwrap_or(Ordering::Equal)
        }),
        // The eye at −t·d for t → ∞: on the low side of every plane when d_a > 0.
        View::Orthographic { direction: d } => {
            let s = 0.0f64.partial_cmp(&d[a]).unwrap_or(Ordering::Equal);
            axis_sweep(axes[a], flipped[a], |_| s)
        }
    };
    let (si, sj, sk) = (sweep(0), sweep(1), sweep(2));
    let [cx, cy, cz] = lattice.cell_dims();
    let mut order = Vec::with_capacity(cx * cy * cz);
    for &k in &sk {
        for &j in &sj {
            let row = cx * (j + cy * k);
            order.extend(si.iter().map(|&i| (row + i) as u32));
        }
    }
    if direction == SortDirection::BackToFront {
        order.reverse();
    }
    Ok(order)
}
