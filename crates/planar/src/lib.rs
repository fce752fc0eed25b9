//! Planar scattered data: samples `(s, t, value)` in a plane, triangulated in 2D (Delaunay, by
//! `spade`), interpolated linearly or by natural neighbours, drawn as a colour-mapped image
//! with isolines.
//!
//! tetcloud's 3D path refuses points that are all coplanar (they span no volume): a CSV
//! without a z column, or measurements on one surface. This crate is their path:
//!
//! * [`frame`]: exact coplanarity detection of 3D points and the documented 2D frame of their
//!   plane ([`detect_plane`], [`PlaneFrame`]).
//! * [`mesh`]: [`PlanarMesh`], the 2D Delaunay triangulation with duplicates merged, and the
//!   [`Interpolation`]s over it.
//! * [`isolines`]: level lines, exact per triangle for the linear interpolant, traced on a
//!   sample grid and refined onto the level for natural neighbours.
//! * [`colormap`]: values to linear-RGB colours: a transfer function's bands, or a default
//!   perceptually uniform map (viridis) over the data range.
//! * [`image`](mod@image): the map itself, [`render_map`], an sRGB image of the colour-mapped field, the
//!   isolines and the sample positions, in a [`MapView`] that the annotation crate's camera can
//!   reproduce (square pixels, `s` to the right, `t` up).
//!
//! Everything is 2D and knows nothing of cameras or files; the command line adds the legend
//! and axes (`tetcloud-annotate`) and the I/O.

pub mod colormap;
pub mod frame;
pub mod image;
pub mod isolines;
pub mod mesh;

pub use colormap::{ColorBand, ColorMap};
pub use frame::{detect_plane, PlaneFrame};
pub use image::{render_map, IsolineStyle, MapStyle, MapView, Margins, RenderedMap};
pub use isolines::{isolines_linear, isolines_on_grid, Grid, Isoline};
pub use mesh::{Evaluator, Interpolation, PlanarError, PlanarMesh};
