//! The exact side test of a [`CellMesh`] face, the one question MPVO asks of the mesh
//! (the mesh type itself is `tetcloud_geom::cells`, shared with the renderer).

use tetcloud_geom::{CellMesh, Orientation};

use crate::View;

/// Exact side of the eye for face `f` (convention of [`View::side_of`] for the owner's
/// outward loop), and whether the fan triangles of a warped face disagreed.
pub(crate) fn face_side(mesh: &CellMesh, f: usize, view: &View) -> (Orientation, bool) {
    let vs = mesh.face_vertices(f);
    let points = mesh.points();
    let p = |k: usize| points[vs[k] as usize];
    let mut side = Orientation::Zero;
    let mut warped = false;
    for i in 1..vs.len() - 1 {
        let s = view.side_of(p(0), p(i), p(i + 1));
        if s == Orientation::Zero {
            continue;
        }
        if side == Orientation::Zero {
            side = s;
        } else if s != side {
            warped = true;
        }
    }
    (side, warped)
}
