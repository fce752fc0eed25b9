//! Geometry shared by every tetcloud crate.
//!
//! * [`predicates`]: exact `orient3d` / `insphere` with typed signs and Simulation of Simplicity.
//!   This module is the only caller of the `robust` crate.
//! * [`direction`]: exact `orient3d_direction`, the sign of a plane normal against a
//!   direction (orthographic views), with its own small expansion arithmetic.
//! * [`mesh`]: [`TetMesh`], the one tetrahedral mesh type used from triangulation to rendering.
//! * [`cells`]: [`CellMesh`], the one mesh of convex cells (tetrahedra, lattice boxes) with face
//!   adjacency, taken by the visibility orders and the renderer.
//! * [`split`]: hexahedra, wedges, pyramids and structured grids split into tetrahedra that
//!   neighbouring cells agree on.
//! * [`lattice`]: structured grids as Kuhn (6) or 5-tetrahedra-per-cube meshes.
//! * [`simplex`]: circumsphere, plane and barycentric helpers (the one owner of each).
//!
//! Orientation convention: a tetrahedron `(a, b, c, d)` is *positive* when
//! `(b − a) × (c − a) · (d − a) > 0`, i.e. `d` lies on the side the right-hand normal of
//! triangle `abc` points to. This is VTK's convention for `VTK_TETRA`.

mod bigint;
pub mod cells;
pub mod direction;
pub mod lattice;
pub mod mesh;
pub mod predicates;
pub mod simplex;
pub mod split;

pub use cells::{CellMesh, NO_CELL};
pub use direction::orient3d_direction;
pub use glam::{DMat3, DVec3, Vec3};
pub use mesh::{TetMesh, FACE_VERTICES, NO_NEIGHBOR};
pub use predicates::{
    collinear, insphere, insphere_sos, orient3d, resolve_cospherical, InsphereFilter, Orientation,
    SphereSide,
};
