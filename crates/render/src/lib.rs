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
//! * Performance: see "Performance" below.
//!
//! # Performance
//!
//! Measured on 2 cores shared with other work (load average 3–5), so wall times are noisy
//! upper bounds; instruction counts (`valgrind --tool=cachegrind --cache-sim=no` on
//! `examples/frame_timing.rs`, one frame = `Ir(runs=1) − Ir(runs=0)`) are the stable measure.
//!
//! | paper scene: 17³ torus lattice, 24,568 tets (15,624 culled), 500², 3.23M fragments | before | now |
//! |---|---|---|
//! | instructions per frame (cachegrind) | 1,429M | 881M |
//! | min wall time of 10 runs, 3 interleaved A/B pairs | 132–169 ms | 75–83 ms |
//! | criterion mean (`benches/render.rs`, different load) | 185 ms | 65 ms |
//!
//! | 1M-tet random Delaunay mesh (1,076,775 tets, 743k culled), 1024², 42M fragments | before | now |
//! |---|---|---|
//! | min wall time of 2–3 runs (`frame_timing big`) | 3.2 s | 0.58–0.94 s |
//! | criterion mean (`TETCLOUD_BENCH_BIG=1`, 10 samples) | 3.6 s (earlier notes) | 1.37 s |
//!
//! `tetcloud render data/torus_lattice.csv --scene examples/fig1a_torus.toml --threads 2
//! --timings` (mixture colours, two bands, 3.9M fragments; order included): `render:`
//! 0.197–0.220 s before, 0.134–0.178 s now (3 interleaved pairs), identical PNG. Mixture mode
//! cannot use depth runs (each piece has its own average colour), and two bands split more
//! fragments, so this scene gains less; `integrate_band`/`integrate_segment` on the split and
//! second-band fragments are ~20% of its profile.
//!
//! Where the time went, and what changed:
//!
//! * `expm1` (libm, 17%) → [`integrate`]'s branch-free `expm1_nonpositive`; and front to back
//!   with constant colours, pieces of one grey band only add optical depth per pixel
//!   ("depth runs", [`composite`]), so the paper scene needs about one `expm1` per pixel
//!   rather than per fragment.
//! * Pixel loop: rows on these meshes are ~3.5 pixels wide (~1.07M rows per frame), so
//!   per-row and per-face overheads dominated; tetrahedra now take one fixed-size pass per
//!   pixel, hull-edge slopes are precomputed per cell, `k_ij` per tile, and spans use no libm
//!   `ceil`/`floor` ([`raster`]).
//! * Per-cell setup: one `CellSetup` per tile reused in place (it is ~2 KB; zeroing and copying
//!   it per cell showed up as `memset`/`memcpy`); tiles of 64 px halve the cell–tile pairs.
//!
//! Still scalar f64 in the pixel pass (~90 instructions per scanned pixel): f32 would break
//! the seam test's 1e-9 (τ differences telescope, but an f32 τ is off by ~1e-7 relative),
//! and vectorizing along rows of 3–4 pixels lost to loop overheads (tried: a fused
//! per-row integrate-and-composite pass measured 1,415M vs 1,286M Ir). Left to do: vectorize
//! across pixels of several rows (or of the cell's whole rectangle) with a mask, cache cell
//! setups across tiles compactly (setup is ~20% of the 1M-tet frame), parallel binning.

pub mod camera;
pub mod cells;
pub mod composite;
mod fast;
pub mod frame;
pub mod integrate;
pub mod output;
pub mod raster;
mod runs;
#[cfg(test)]
mod runs_tests;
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
