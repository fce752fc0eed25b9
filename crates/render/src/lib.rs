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
