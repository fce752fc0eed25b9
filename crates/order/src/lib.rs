//! Visibility ordering of tetrahedral and convex-cell meshes (Max, Hanrahan & Crawfis 1990,
//! §7).
//!
//! Compositing semi-transparent cells needs them front to back (or back to front). Two methods:
//!
//! * [`PowerSort`], for Delaunay tetrahedralizations: sort tets by the power distance
//!   `g(V, A) = ‖V − C_A‖² − r_A²` of the eye `V` to their circumspheres (Edelsbrunner's
//!   acyclicity lemma, §7), or by `d·C_A` for an orthographic direction `d`. Keys are floats,
//!   so every face the keys cannot vouch for is *checked with exact predicates and the order
//!   repaired* (see [`power`]): faces certified locally Delaunay once, whose keys differ by
//!   more than their rigorous rounding bounds, are provably right already (Edelsbrunner's
//!   lemma); all others get the exact test. The result is exact whatever the rounding, ties
//!   or slivers did.
//! * [`Mpvo`], for any mesh of convex cells ([`CellMesh`], geom's type shared with the renderer:
//!   tets from a file, hexahedra of a grid): build the "in front of" graph across shared faces with exact plane tests and sort it
//!   topologically with Knuth's queue (see [`mpvo`]); cycles are reported as [`Cycle`]s and
//!   non-convex boundaries are detected ([`boundary`]); with the extra "left the mesh here,
//!   re-entered there" constraints of the rays to be drawn
//!   ([`Mpvo::order_with_constraints`]) non-convex meshes are ordered correctly too.
//! * [`lattice_order`], for the boxes of a rectilinear lattice: an exact sweep away from the
//!   eye, `O(cells)` with no sort (see [`lattice`]).
//!
//! # The contract
//!
//! For every interior face between cells `A` and `B`: if the eye is strictly on `A`'s side of
//! the face's plane, by exact `orient3d` (for orthographic views, by the exact sign of the
//! direction against the face normal, `tetcloud_geom::orient3d_direction`), then `A` precedes `B` front to back. Faces
//! whose plane contains the eye impose nothing. [`check_order`] and [`check_cell_order`] verify
//! exactly this, with the same predicates; every test uses them.
//!
//! # Design
//!
//! * [`View`] is a perspective eye or an orthographic direction and owns the one exact side
//!   test ([`View::side_of`]); [`SortDirection`] picks front-to-back or back-to-front.
//! * All geometry comes from `tetcloud-geom` (`orient3d`, `orient3d_direction` for
//!   orthographic views, `circumsphere`, `collinear`).
//! * Keys are quantized monotonically to 32 bits and packed with the tet index into a `u64`,
//!   sorted by a three-pass 11-bit LSD radix sort on two halves in parallel plus a parallel
//!   merge ([`SortAlgorithm::Radix`]) or by `rayon`'s comparison sort
//!   ([`SortAlgorithm::ParallelComparison`]); runs of equal quantized keys are re-sorted by the
//!   full comparison. Both give the same order, on any number of threads.
//! * Per-tet data of both methods is stored in Morton order of the centroids (module
//!   `spatial`), so neighbour accesses mostly hit the cache; results do not depend on it
//!   beyond MPVO's documented queue order.
//! * Everything view-independent (circumspheres, adjacency checks, the boundary check) is done
//!   once in [`PowerSort::new`] / [`Mpvo::new`].
//! * Tets that share a circumsphere exactly (a lattice cube's) are found once as *clusters*,
//!   sorted as one item and expanded per view in their own exact topological order, instead of
//!   tying in the sort and being repaired (module `power::clusters`).
//!
//! # Performance
//!
//! A 1.04M-tet Delaunay mesh of 155k random points, 2 rayon threads on the shared 2-core
//! machine with other engineers' builds running (load average 2.3–6). Two measurements:
//! `cargo run --release -p tetcloud-order --example order_timing` (minimum of 10–15 runs, the
//! robust statistic under this noise) and `cargo bench -p tetcloud-order` (criterion means).
//!
//! | what | min of runs | criterion mean |
//! |---|---|---|
//! | `PowerSort::new` (once per mesh: circumspheres with bounds, Morton order, exact local Delaunay certificate of every face) | 214–498 ms (was 177–285) | 644 ms |
//! | `order`, radix (key + bound, sort, check, repair) | 16–35 ms | 38–46 ms |
//! | `order`, `rayon` comparison sort | 29–67 ms | 52–59 ms |
//! | baseline: keys + sequential `sort_unstable_by`, no check | 43–64 ms | 55 ms |
//! | MPVO, 1M tets (`CellMesh::from_tet_mesh`) | 104–166 ms | 162–192 ms |
//! | MPVO, 1M hexahedra (100³ grid) | — | 103–107 ms |
//!
//! So the exact power sort now takes about 0.3–0.8× the time of the plain baseline sort, which
//! checks nothing. Of a random view's 2M interior faces, 100–120 need an exact test (the rest
//! are certified by the lemma and their separated key intervals); none needed repair. Single
//! threaded, the phases are about 9 ms (keys and bounds), 12 ms (sort) and 7 ms (check). The
//! version before this design (every face tested exactly, tet order) measured 54–126 ms for
//! `order` and 128–222 ms for MPVO (MPVO after: 104–166 ms) in the same harness, interleaved with these runs.
//! `PowerSort::new` got slower (the certificate costs an exact `insphere` and `orient3d` per
//! face, the Morton order a parallel sort): it is paid once per mesh.
//!
//! # Limitations
//!
//! * MPVO needs planar faces; a warped face (curvilinear grids) is tested against its first
//!   non-degenerate fan triangle and counted in [`MpvoOrder::warped_faces`] when its triangles
//!   disagree about the eye.
//! * Non-convex boundaries, cavities and disconnected meshes are *detected*
//!   ([`BoundaryReport`]) and refused by [`Mpvo::order`] by default ([`BoundaryPolicy`]).
//!   They are ordered correctly for a given set of rays with
//!   [`Mpvo::order_with_constraints`] and the rays' gap constraints (XMPVO-style); this crate
//!   does not cast rays itself.
//! * [`PowerSort`] accepts any tet mesh; on a non-Delaunay one its keys may need much repair,
//!   and a cyclic configuration is reported rather than ordered.

pub mod boundary;
mod cells;
mod check;
mod cycle;
mod key;
pub mod lattice;
pub mod mpvo;
pub mod power;
mod radix;
mod spatial;
mod view;

use tetcloud_geom::DVec3;

pub use boundary::{boundary_report, BoundaryReport};
pub use check::{check_order, OrderCheckError};
pub use cycle::Cycle;
pub use lattice::lattice_order;
pub use mpvo::{check_cell_order, BoundaryPolicy, Mpvo, MpvoOrder};
pub use power::{OrderStats, PowerSort, VisibilityOrder};
pub use radix::SortAlgorithm;
pub use tetcloud_geom::cells::{CellMesh, CellMeshBuilder, CellMeshError, NO_CELL};
pub use view::{SortDirection, View};

/// Why a visibility order could not be produced.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OrderError {
    /// A perspective eye with a NaN or infinite coordinate.
    #[error("the eye position {eye} is not finite")]
    NonFiniteEye {
        /// The eye given.
        eye: DVec3,
    },
    /// An orthographic direction that is zero or not finite.
    #[error("the view direction {direction} is zero or not finite")]
    BadDirection {
        /// The direction given.
        direction: DVec3,
    },
    /// A mesh vertex with a NaN or infinite coordinate.
    #[error("mesh vertex {vertex} is not finite")]
    NonFinitePoint {
        /// The vertex.
        vertex: u32,
    },
    /// A tetrahedron names a vertex that does not exist.
    #[error("tetrahedron {tet} names vertex {vertex}, but the mesh has {num_vertices} vertices")]
    BadVertex {
        /// The tetrahedron.
        tet: u32,
        /// The vertex id.
        vertex: u32,
        /// Number of vertices.
        num_vertices: usize,
    },
    /// The neighbour table does not have one row per tetrahedron.
    #[error("the mesh has {tets} tetrahedra but {neighbors} neighbour rows")]
    AdjacencyLength {
        /// Number of tetrahedra.
        tets: usize,
        /// Number of neighbour rows.
        neighbors: usize,
    },
    /// A neighbour id out of range, pointing to itself, or not pointing back.
    #[error("tetrahedron {tet}, face {face}: neighbour {neighbor} is out of range or does not name it back")]
    BadAdjacency {
        /// The tetrahedron.
        tet: u32,
        /// Its face.
        face: u8,
        /// The neighbour named there.
        neighbor: u32,
    },
    /// More cells than 32-bit ids can name.
    #[error("{cells} cells are too many for 32-bit ids")]
    TooManyCells {
        /// Number of cells.
        cells: usize,
    },
    /// A tetrahedron with exactly zero volume (or one so far out that even its centroid
    /// overflows): it has no power key. A nearly flat one whose float circumsphere fails gets
    /// a stand-in key whose faces are all tested exactly.
    #[error("tetrahedron {tet} is flat, so it has no circumsphere")]
    FlatTet {
        /// The tetrahedron.
        tet: u32,
    },
    /// The face constraints for this view contain a cycle: no visibility order exists.
    #[error("no visibility order exists for this view: {0}")]
    Cycle(Cycle),
    /// An extra constraint names a cell that does not exist.
    #[error(
        "the constraint {front} before {back} names a cell the mesh does not have ({cells} cells)"
    )]
    BadConstraint {
        /// The cell to come first.
        front: u32,
        /// The cell to come second.
        back: u32,
        /// Number of cells.
        cells: usize,
    },
    /// MPVO was asked to order a mesh whose boundary is not convex.
    #[error("the mesh boundary is not convex ({0}), so adjacency alone cannot order it")]
    NonConvexBoundary(BoundaryReport),
}
