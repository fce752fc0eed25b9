//! Volume rendering of scalar fields on meshes of convex cells, after Max, Hanrahan &
//! Crawfis, *Area and Volume Coherence for Efficient Visualization of 3D Scalar Functions*
//! (1990), with the conventions of DESIGN.md.
//!
//! The pipeline, one module per stage:
//!
//! 1. [`camera`]: the DESIGN.md camera and its screen space (paper §4, perspective).
//! 2. [`transfer`]: bands of `f` → colour, density, extinction (§2–§3).
//! 3. [`slicing`]: cells split where `f` crosses band boundaries, per ray (§5).
//! 4. [`raster`]: scan conversion of convex cells given as planar faces, in visibility order,
//!    with a fill rule that makes shared faces seamless (§4).
//! 5. [`integrate`]: the analytic density-emitter integral on each ray piece (eqs. 2–3).
//! 6. [`composite`]: front-to-back with early termination, or back-to-front (§2).
//! 7. [`output`]: EXR (linear, premultiplied) and PNG (sRGB over a background).
//!
//! [`frame`] ties them together: [`render`] takes cells ([`ConvexCells`]: tetrahedra or
//! boxes), vertex values, a front-to-back visibility order (however it was computed), a
//! [`Camera`] and a [`TransferFunction`], and renders screen tiles in parallel.
//!
//! # Status
//!
//! * Exact mode only: the paper's faster approximate mode (interpolating `I` and `T` over
//!   regions with the same front and back faces, §4) is not implemented.
//! * Contour surfaces (§5–§6) are not rendered yet.
//! * Performance (2 shared cores, heavily loaded, so upper bounds): the paper scene (torus on
//!   a 17³ lattice, 24,576 Delaunay tets, 500×500, 2.6M fragments) takes about 0.14 s per frame
//!   in `benches/render.rs`; a 1M-tet random Delaunay mesh at 1024² about 3.6 s. The inner
//!   loop is scalar f64; the targets (10–25 ms, < 1 s) need the f32 SIMD span kernel and
//!   cheaper per-tile cell setup that are still to do.

pub mod camera;
pub mod cells;
pub mod composite;
pub mod frame;
pub mod geom_ext;
pub mod integrate;
pub mod output;
pub mod raster;
pub mod slicing;
pub mod transfer;

pub use camera::{Camera, CameraError, Projection, Ray};
pub use cells::{BoxLattice, CellField, ConvexCells};
pub use composite::Compositing;
pub use frame::{
    render, render_with_progress, Progress, RenderError, RenderOptions, RenderStats, Rendered,
};
pub use integrate::{integrate_band, integrate_segment, Segment};
pub use output::{Background, Image, OutputError};
pub use transfer::{Band, ColorMode, TransferError, TransferFunction};
