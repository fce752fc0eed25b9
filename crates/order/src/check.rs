//! Input checks at the door, and the exact order checker the tests (and callers) use.

use rayon::prelude::*;
use tetcloud_geom::{DVec3, Orientation, TetMesh, NO_NEIGHBOR};

use crate::{OrderError, SortDirection, View};

/// Checks what the ordering methods rely on: one neighbour row per tet, vertex ids in range,
/// finite points, neighbour ids in range and symmetric adjacency.
pub(crate) fn check_tet_mesh(mesh: &TetMesh) -> Result<(), OrderError> {
    if mesh.neighbors.len() != mesh.tets.len() {
        return Err(OrderError::AdjacencyLength {
            tets: mesh.tets.len(),
            neighbors: mesh.neighbors.len(),
        });
    }
    if mesh.tets.len() >= NO_NEIGHBOR as usize {
        return Err(OrderError::TooManyCells {
            cells: mesh.tets.len(),
        });
    }
    if let Some(v) = mesh.points.iter().position(|p| !p.is_finite()) {
        return Err(OrderError::NonFinitePoint { vertex: v as u32 });
    }
    let nv = mesh.points.len();
    let nt = mesh.tets.len();
    (0..nt).into_par_iter().try_for_each(|t| {
        for &v in &mesh.tets[t] {
            if v as usize >= nv {
                return Err(OrderError::BadVertex {
                    tet: t as u32,
                    vertex: v,
                    num_vertices: nv,
                });
            }
        }
        for (face, &n) in mesh.neighbors[t].iter().enumerate() {
            if n == NO_NEIGHBOR {
                continue;
            }
            let bad = OrderError::BadAdjacency {
                tet: t as u32,
                face: face as u8,
                neighbor: n,
            };
            if n as usize >= nt || n as usize == t {
                return Err(bad);
            }
            if !mesh.neighbors[n as usize].contains(&(t as u32)) {
                return Err(bad);
            }
        }
        Ok(())
    })
}

/// A face constraint that an order breaks.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OrderCheckError {
    /// The order is not a permutation of the cells.
    #[error("the order lists {listed} cells but the mesh has {cells}, or repeats one")]
    NotAPermutation {
        /// Length of the order.
        listed: usize,
        /// Number of cells in the mesh.
        cells: usize,
    },
    /// The eye is strictly on `front`'s side of the face shared with `back`, but `back` comes
    /// first (in front-to-back terms).
    #[error(
        "tet {front} is in front of its neighbour {back} across face {face} but is listed after it"
    )]
    Violated {
        /// The cell that must come first front to back.
        front: u32,
        /// The cell listed too early.
        back: u32,
        /// The shared face: for a [`TetMesh`], `front`'s local face (0..4); for a
        /// [`crate::CellMesh`], the face id.
        face: u32,
    },
}

/// Checks with exact predicates that `cells` (in `direction`) lists every tet once and that,
/// for every interior face, the cell on the eye's side of the face's plane comes first front to
/// back. Faces whose plane contains the eye (or, orthographically, is parallel to the view
/// direction) impose nothing.
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_order::{check_order, SortDirection, View};
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(1.0)],
///     tets: vec![[0, 1, 2, 3], [4, 3, 2, 1]],
///     neighbors: vec![[1, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR], [0, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR]],
/// };
/// let view = View::perspective(DVec3::splat(-5.0)).unwrap();
/// assert!(check_order(&mesh, &view, &[0, 1], SortDirection::FrontToBack).is_ok());
/// assert!(check_order(&mesh, &view, &[1, 0], SortDirection::FrontToBack).is_err());
/// assert!(check_order(&mesh, &view, &[1, 0], SortDirection::BackToFront).is_ok());
/// ```
pub fn check_order(
    mesh: &TetMesh,
    view: &View,
    cells: &[u32],
    direction: SortDirection,
) -> Result<(), OrderCheckError> {
    let n = mesh.tets.len();
    if mesh.neighbors.len() != n {
        return Err(OrderCheckError::NotAPermutation {
            listed: cells.len(),
            cells: n,
        });
    }
    let position = front_to_back_positions(cells, n, direction)?;
    let point = |v: u32| -> DVec3 { mesh.points[v as usize] };
    (0..n).into_par_iter().try_for_each(|t| {
        for (i, &nb) in mesh.neighbors[t].iter().enumerate() {
            if nb == NO_NEIGHBOR || (nb as usize) >= n {
                continue;
            }
            let [a, b, c] = mesh.face_vertices(t, i);
            if view.side_of(point(a), point(b), point(c)) == Orientation::Negative
                && position[t] > position[nb as usize]
            {
                return Err(OrderCheckError::Violated {
                    front: t as u32,
                    back: nb,
                    face: i as u32,
                });
            }
        }
        Ok(())
    })
}

/// Each cell's position in front-to-back order, checking that `cells` lists each of the `n`
/// cells exactly once.
pub(crate) fn front_to_back_positions(
    cells: &[u32],
    n: usize,
    direction: SortDirection,
) -> Result<Vec<u32>, OrderCheckError> {
    let not_perm = OrderCheckError::NotAPermutation {
        listed: cells.len(),
        cells: n,
    };
    if cells.len() != n {
        return Err(not_perm);
    }
    let mut position = vec![u32::MAX; n];
    for (i, &c) in cells.iter().enumerate() {
        let i = match direction {
            SortDirection::FrontToBack => i,
            SortDirection::BackToFront => n - 1 - i,
        };
        match position.get_mut(c as usize) {
            Some(p) if *p == u32::MAX => *p = i as u32,
            _ => return Err(not_perm),
        }
    }
    Ok(position)
}
