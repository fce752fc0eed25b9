//! Volume rendering of scalar fields on meshes of convex cells, after Max, Hanrahan &
//! Crawfis, *Area and Volume Coherence for Efficient Visualization of 3D Scalar Functions*
//! (1990), with the conventions of DESIGN.md.
//!
//! The pipeline, one module per stage:
//!
//! 1. [`camera`]: the DESIGN.md camera and its screen space (paper §4, perspective).
//! 2. [`transfer`]: bands of `f` → colour, density, extinction (§2–§3).
//! 3. [`slicing`]: cells split where `f` crosses band boundaries and contour values, per ray
//!    (§5); [`surfaces`]: contours, lights, clip planes and the Blinn–Phong layer (§6).
//! 4. [`raster`]: scan conversion of convex cells given as planar faces, in visibility order,
//!    with a fill rule that makes shared faces seamless (§4).
//! 5. [`integrate`]: the analytic density-emitter integral on each ray piece (eqs. 2–3).
//! 6. [`composite`]: front-to-back with early termination, or back-to-front (§2).
//! 7. [`output`]: EXR (linear, premultiplied) and PNG (sRGB over a background).
//!
//! [`gaps`] casts a camera's pixel rays against a non-convex mesh's boundary, for the extra
//! constraints that order such a mesh correctly (the order crate does not cast rays).
//!
//! [`frame`] ties them together: [`render`] takes cells ([`ConvexCells`]: geom's `TetMesh`, or
//! its `CellMesh` of tetrahedra or lattice boxes), vertex values, a front-to-back visibility order (however it was computed), a
//! [`Camera`] and a [`TransferFunction`], and renders screen tiles in parallel;
//! [`render_appearance`] adds contour surfaces, lights and clip planes ([`Appearance`]) and
//! `N×N` samples per pixel.
//!
//! # Surfaces
//!
//! Cells that hold a contour value or that a clip plane cuts are drawn with *layers*
//! (private module `layers`): the crossing point of each contour on each ray is exact (`f` is
//! linear in a tetrahedron), decided from values that both cells sharing a face compute
//! identically, so surfaces are watertight; normals interpolate the vertex gradients and
//! are continuous across faces; glass transmittance is interpolated over the contour polygon
//! from its corners (§6). Boxes holding a contour are split by the odd/even 5-tetrahedron
//! rule. A tetrahedron seen from outside inside one grey band still takes the fused kernel:
//! only the lanes that cross a contour (or come within a rigorous rounding bound of one)
//! leave it, and for one opaque or translucent contour even those are shaded lane-parallel
//! (private module `crossings`). Front-to-back and back-to-front give the same image; an
//! opaque layer ends the pixel.
//!
//! # Modes
//!
//! * **Exact** (default): every covered pixel's ray is clipped to every cell by the cell's face
//!   planes and integrated analytically, piece by piece across band boundaries.
//! * **Fast** ([`RenderOptions::fast`], `--fast`): the paper's approximate mode after Shirley &
//!   Tuchman ([`fast`] module docs): a tetrahedron whose values stay inside one band is
//!   integrated exactly only through its thickest point, and the optical depth (grey bands,
//!   constant colour) or `I` and `T` (otherwise) are interpolated across its projection.
//!   Cells across a band break, cells larger than 16 pixels on screen, cells holding a
//!   surface, cells with a vertex behind the eye, hexahedra and degenerate projections are
//!   rendered exactly.
//! # Performance
//!
//! The common case — a tetrahedron seen from outside whose values meet one grey band — runs
//! through one fused pass ([`runs`]): scan conversion, integration and compositing in 4-lane
//! `f64` vectors (`wide`, AVX2 in the default x86-64-v3 build) over runs of adjacent pixels,
//! with no compaction or scatter. With constant colours front to back it only adds optical
//! depth to the pixels' pending runs (one `expm1` per pixel at the end, itself lane-parallel);
//! with the mixture option each pixel's piece gets its own lane-parallel `expm1` and colour
//! and is composited at once. Both give bitwise the image of the general path (a property test
//! renders random meshes, views, band layouts and colour modes both ways). Tile buffers are
//! reused per worker and written straight into the image.
//!
//! Measured on the shared 2-core machine (wall times move by ±20% with the host's load, so
//! instruction counts — `valgrind --tool=cachegrind` on `examples/frame_timing.rs`, one frame
//! = `Ir(runs=1) − Ir(runs=0)` — are the stable measure):
//!
//! | paper scene: 17³ torus lattice, 24,568 tets (15,624 culled), 500², 3.23M fragments | before | now |
//! |---|---|---|
//! | instructions per frame, exact | 881M | 322M |
//! | instructions per frame, mixture option (direct fused kernel) | not measured | 627M |
//! | mixture option: criterion mean before (general path) / min of 20 runs now | 52 ms | 41 ms |
//! | min frame time of 20–30 runs, exact (`frame_timing paper`) | 43–59 ms | 16–22 ms |
//! | `tetcloud render … --timings` `render:` line (order included, one cold frame), exact | 61–73 ms | 26–30 ms |
//!
//! | 1M-tet random Delaunay mesh (1,076,775 tets, 743k culled), 1024², 42M fragments | before | now |
//! |---|---|---|
//! | min frame time of 3 runs (`frame_timing big`), exact | 0.58–0.94 s | 0.37–0.40 s |
//! | `render:` line of `tetcloud render` (order included) | — | 0.39–0.46 s |
//!
//! That is 150–200 M fragments/s on the paper scene and 110–125 M/s at 1M tets (2 threads).
//! Where the paper scene's frame goes (perf, 40 frames with their orders): the fused kernel
//! 54%, the visibility order ~12%, per-cell setup (face planes, field, hull) 12%, page faults
//! and the copy of tiles into the freshly allocated image 10%, the final `expm1` per pixel 6%.
//!
//! The fast mode's error is measured by the test `fast_mode_error_against_the_marcher`
//! (`tests/render/fast.rs`) against the independent ray marcher, on three 40×32 scenes whose
//! cells are large on screen: one grey band, max 0.074 / 0.101 / 0.034 and mean 0.0024 /
//! 0.0032 / 0.0035 in linear RGBA (perspective, orthographic, eye inside); three bands, max
//! 0.018 / 0.048 / 0.014, mean ≤ 0.00024. Tents are used only for cells up to
//! [`RenderOptions::fast_max_cell_pixels`] (16) pixels on screen: without that cap the eye
//! inside the mesh gave max 0.136, mean 0.0126. `FAST=1 cargo run --release -p
//! tetcloud-render --example frame_timing -- big` prints the error against the exact mode on
//! the 1M-tet scene (cells ~3 px, so all interpolated where homogeneous): max 0.71/255, RMSE
//! 0.026/255. On the paper scene (cells ~20 px) the cap leaves no tent: `--fast` is the exact
//! mode there. The exact path being one fused pass already, the fast mode saves little; it is
//! kept as the paper's option, with its error bounded.
//!
//! Still open: the pixel pass is `f64` with two divisions per lane (`f32` lanes would break the
//! seam tests' 1e-9: τ differences telescope only in `f64`); per-cell setups are recomputed in
//! every tile a cell overlaps (about twice per cell here); the image is a fresh 48 B/pixel
//! allocation per frame.

pub mod camera;
pub mod cells;
pub mod composite;
mod crossings;
pub mod fast;
pub mod frame;
pub mod gaps;
pub mod integrate;
mod layers;
pub mod output;
pub mod raster;
mod rays;
pub mod runs;
#[cfg(test)]
mod runs_tests;
pub mod slicing;
pub mod surfaces;
mod tile;
pub mod transfer;
mod twoband;

pub use camera::{Camera, CameraError, Projection, Ray};
pub use cells::{CellField, ConvexCells};
pub use composite::Compositing;
pub use frame::{
    render, render_appearance, render_with_progress, Appearance, Progress, RenderError,
    RenderOptions, RenderStats, Rendered,
};
pub use gaps::{gap_constraints, GapConstraints};
pub use integrate::{integrate_band, integrate_segment, Segment};
pub use output::{Background, Image, OutputError};
pub use surfaces::{ClipPlane, Contour, Light, SurfaceError, Surfaces, Transparency};
pub use transfer::{Band, ColorMode, TransferError, TransferFunction};
