//! From an input file to cells, values and a visibility order: the part of `tetcloud render`
//! and `tetcloud mesh` that depends on what the file holds.
//!
//! [`read`] detects the format by content (`tetcloud_io::detect_format`) and reads it,
//! printing one line saying what it found. [`prepare`] turns the data into cells:
//!
//! | input | cells | order |
//! |---|---|---|
//! | scattered points (CSV) | Delaunay tetrahedra | power sort ([`PowerSort`]) |
//! | lattice (NRRD, VTK `STRUCTURED_POINTS`, or a CSV of complete lattice rows) | its boxes, drawn whole; split by the odd/even rule only where a contour crosses | the lattice sweep ([`lattice_order`]) |
//! | curvilinear grid (VTK `STRUCTURED_GRID`) | five tetrahedra per hexahedron, odd/even by index parity | MPVO |
//! | unstructured mesh (VTK `UNSTRUCTURED_GRID`, `.vtu`) | tetrahedra as given; hexahedra, wedges, pyramids by the smallest-id rule (`tetcloud_geom::split`) | MPVO |
//!
//! Inverted cells (negative tetrahedra after splitting) are reoriented and counted. A mesh
//! whose boundary is not convex (holes, a concave outline, several pieces) is ordered by MPVO
//! with the gap constraints of the camera's pixel rays ([`tetcloud_render::gap_constraints`]),
//! which makes the order exact along every drawn ray; a cycle is an error naming its cells.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Context;
use tetcloud_geom::cells::LatticeCells;
use tetcloud_geom::split::{
    hexahedron_tets, orient_tets, pyramid_tets, structured_tets, wedge_tets, SplitReport,
};
use tetcloud_geom::{CellMesh, DVec3, TetMesh};
use tetcloud_gradient::Estimator;
use tetcloud_io::{
    CellType, CsvOptions, CurvilinearGrid, Dataset, Format, Lattice, LoadOptions, PointCloud,
    UnstructuredMesh, ValueColumn, ValueLocation, ZColumn,
};
use tetcloud_order::{lattice_order, Mpvo, PowerSort, SortDirection, View};
use tetcloud_render::{Camera, ConvexCells, Projection};

use crate::input::InputArgs;
use crate::progress::Progress;

/// A file as read: its detected format and content.
#[derive(Debug)]
pub struct Input {
    /// The format detected from the content.
    pub format: Format,
    /// What the file holds.
    pub data: Dataset,
}

/// Reads `args.path` in whatever format its content says, prints what was found, and (unless
/// `--delaunay`) turns a CSV whose points form a complete lattice into that lattice.
///
/// # Errors
///
/// The reader's error, which names the file, where in it, and the detected format.
pub fn read(args: &InputArgs) -> anyhow::Result<Input> {
    read_with(args, ValueColumn::Required, &mut |_| Ok(()))
}

/// [`read`] with a choice of whether a CSV needs a value column, and `shape` applied to a
/// point cloud's points before the lattice test (the view's rescaling, `--geo`). A cloud read
/// without values (`ValueColumn::Ignored`, or `Optional` on a file that has none) stays
/// scattered points: its values will be the DTFE density of its tetrahedra.
///
/// # Errors
///
/// As [`read`], and `shape`'s.
pub fn read_with(
    args: &InputArgs,
    value_column: ValueColumn,
    shape: &mut dyn FnMut(&mut PointCloud) -> anyhow::Result<()>,
) -> anyhow::Result<Input> {
    let path = &args.path;
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let format = tetcloud_io::detect_format(path, &bytes[..bytes.len().min(4096)]);
    let value = match value_column {
        ValueColumn::Ignored => None,
        _ => args.value.clone(),
    };
    let options = LoadOptions {
        value: value.clone(),
        csv: CsvOptions {
            x: args.x.clone(),
            y: args.y.clone(),
            z: args.z.clone(),
            value,
            skip_invalid: args.skip_invalid,
            merge_tolerance: args.merge_tolerance,
            z_column: ZColumn::Optional,
            value_column,
            ..CsvOptions::default()
        },
        detect_csv_lattice: false,
    };
    let data = tetcloud_io::parse_as(&bytes, path, format, &options)
        .with_context(|| format!("cannot load {} (read as {format})", path.display()))?;
    drop(bytes);
    let data = match data {
        Dataset::Points(mut cloud) => {
            report_points(&cloud);
            shape(&mut cloud)?;
            let valued = !cloud.value_name.is_empty();
            match (args.delaunay || !valued, cloud.to_lattice()) {
                (false, Some(lattice)) => {
                    eprintln!(
                        "the points form a complete {} lattice (spacing {}): drawing its boxes \
                         directly, no Delaunay (--delaunay triangulates them instead)",
                        dims_text(lattice.dims),
                        vec_text(lattice.spacing)
                    );
                    Dataset::Lattice(lattice)
                }
                _ => Dataset::Points(cloud),
            }
        }
        other => {
            eprintln!("read {}: {}", path.display(), describe(format, &other));
            other
        }
    };
    if args.delaunay && !matches!(data, Dataset::Points(_)) {
        anyhow::bail!(
            "--delaunay triangulates scattered points (CSV); {} is a {format} {}, whose cells are \
             used as they are",
            path.display(),
            kind_name(&data)
        );
    }
    Ok(Input { format, data })
}

/// The CSV load report: skipped and merged rows (the wording `tetcloud` has always used).
fn report_points(cloud: &PointCloud) {
    if cloud.skipped_rows > 0 {
        eprintln!(
            "warning: skipped {} invalid rows, for example:",
            cloud.skipped_rows
        );
        for m in &cloud.skipped_messages {
            eprintln!("  {m}");
        }
    }
    eprintln!(
        "loaded {} points from {} (value column \"{}\"); merged {} duplicate rows",
        cloud.points.len(),
        cloud.path.display(),
        cloud.value_name,
        cloud.merged_duplicates
    );
}

fn dims_text(d: [usize; 3]) -> String {
    format!("{}x{}x{}", d[0], d[1], d[2])
}

fn vec_text(v: DVec3) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

fn kind_name(d: &Dataset) -> &'static str {
    match d {
        Dataset::Points(_) => "point cloud",
        Dataset::Lattice(_) => "lattice",
        Dataset::Curvilinear(_) => "curvilinear grid",
        Dataset::Mesh(_) => "mesh",
    }
}

/// One line on what a lattice, grid or mesh file holds.
fn describe(format: Format, data: &Dataset) -> String {
    let value = |name: &str, ty: tetcloud_io::SampleType, loc: ValueLocation| {
        let cells = match loc {
            ValueLocation::Points => "",
            ValueLocation::CellsAveraged => " (cell data, averaged to the points)",
        };
        format!("{} \"{name}\"{cells}", ty.name())
    };
    match data {
        Dataset::Points(p) => format!("{format} of {} points", p.len()),
        Dataset::Lattice(l) => {
            let flipped: Vec<&str> = ["x", "y", "z"]
                .into_iter()
                .zip(l.flipped)
                .filter_map(|(a, f)| f.then_some(a))
                .collect();
            let flips = if flipped.is_empty() {
                String::new()
            } else {
                format!(
                    ", negative spacing along {} (read reversed)",
                    flipped.join(", ")
                )
            };
            format!(
                "{format} lattice {}, {}, spacing {}{flips}",
                dims_text(l.dims),
                value(&l.value_name, l.sample_type, l.value_location),
                vec_text(l.spacing)
            )
        }
        Dataset::Curvilinear(g) => format!(
            "{format} curvilinear grid {}, {}",
            dims_text(g.dims),
            value(&g.value_name, g.sample_type, g.value_location)
        ),
        Dataset::Mesh(m) => {
            let mut counts = [0usize; 5];
            for &t in &m.cell_types {
                counts[match t {
                    CellType::Tetra => 0,
                    CellType::Voxel => 1,
                    CellType::Hexahedron => 2,
                    CellType::Wedge => 3,
                    CellType::Pyramid => 4,
                }] += 1;
            }
            let kinds: Vec<String> = ["tetrahedra", "voxels", "hexahedra", "wedges", "pyramids"]
                .into_iter()
                .zip(counts)
                .filter(|&(_, n)| n > 0)
                .map(|(k, n)| format!("{n} {k}"))
                .collect();
            format!(
                "{format} mesh of {} points and {} cells ({}), {}",
                m.points.len(),
                m.num_cells(),
                kinds.join(", "),
                value(&m.value_name, m.sample_type, m.value_location)
            )
        }
    }
}

/// The cells to draw.
#[derive(Debug)]
pub enum Cells {
    /// The Delaunay tetrahedralization of scattered points.
    Delaunay(TetMesh),
    /// Tetrahedra from a mesh file or split from a grid, with their convex-cell view for MPVO.
    Tets {
        /// The tetrahedra (positively oriented).
        mesh: TetMesh,
        /// The same cells with face adjacency.
        cells: CellMesh,
    },
    /// The boxes of a lattice.
    Lattice(CellMesh),
}

/// Cells, values and what it took to make them.
#[derive(Debug)]
pub struct Prepared {
    /// The cells.
    pub cells: Cells,
    /// One value per vertex.
    pub values: Vec<f64>,
    /// The value's name.
    pub value_name: String,
    /// Time spent tetrahedralizing or splitting (zero for a lattice).
    pub mesh_time: Duration,
    /// What the step was called, for `--timings` (`tetrahedralize`, `split`, `lattice`).
    pub mesh_step: &'static str,
    /// For a Delaunay tetrahedralization: the spatial sort's and the insertion's times.
    pub delaunay_times: Option<(Duration, Duration)>,
}

impl Prepared {
    /// The cells as the renderer reads them.
    #[must_use]
    pub fn drawable(&self) -> &dyn ConvexCells {
        match &self.cells {
            Cells::Delaunay(m) | Cells::Tets { mesh: m, .. } => m,
            Cells::Lattice(c) => c,
        }
    }

    /// Number of cells.
    #[must_use]
    pub fn num_cells(&self) -> usize {
        self.drawable().num_cells()
    }

    /// Vertex positions.
    #[must_use]
    pub fn points(&self) -> &[DVec3] {
        self.drawable().points()
    }

    /// What the cells are called in messages.
    #[must_use]
    pub fn cell_name(&self) -> &'static str {
        match self.cells {
            Cells::Delaunay(_) | Cells::Tets { .. } => "tets",
            Cells::Lattice(_) => "boxes",
        }
    }

    /// Vertex gradients for contour normals: finite differences on a lattice, `estimator`
    /// on tetrahedra.
    ///
    /// # Errors
    ///
    /// The gradient crate's error (a non-finite value).
    pub fn gradients(&self, estimator: Estimator) -> anyhow::Result<Vec<DVec3>> {
        self.gradients_of(&self.values, estimator)
    }

    /// [`Prepared::gradients`] of other values on the same vertices (the mapped values the
    /// renderer draws).
    ///
    /// # Errors
    ///
    /// As [`Prepared::gradients`].
    pub fn gradients_of(&self, values: &[f64], estimator: Estimator) -> anyhow::Result<Vec<DVec3>> {
        match &self.cells {
            Cells::Delaunay(m) | Cells::Tets { mesh: m, .. } => {
                Ok(tetcloud_gradient::vertex_gradients(m, values, estimator)?)
            }
            Cells::Lattice(c) => {
                let l = lattice_of(c)?;
                Ok(tetcloud_gradient::lattice_gradients(l.axes(), values)?)
            }
        }
    }

    /// The cells as tetrahedra: a lattice's boxes split by the odd/even rule (five positive
    /// tetrahedra each, neighbouring boxes splitting their shared face alike), other cells as
    /// they are. For the stages that need tetrahedra (isosurfaces, probing).
    ///
    /// # Errors
    ///
    /// Only on an internal inconsistency (a lattice without its boxes).
    pub fn tet_mesh(&self) -> anyhow::Result<std::borrow::Cow<'_, TetMesh>> {
        use std::borrow::Cow;
        Ok(match &self.cells {
            Cells::Delaunay(m) | Cells::Tets { mesh: m, .. } => Cow::Borrowed(m),
            Cells::Lattice(c) => {
                let boxes = lattice_of(c)?;
                let tets = (0..boxes.all_corners().len())
                    .flat_map(|b| boxes.five_tets(b))
                    .collect();
                Cow::Owned(TetMesh::from_tets(self.points().to_vec(), tets))
            }
        })
    }

    /// The tetrahedra, unless the cells are a lattice's boxes.
    #[must_use]
    pub fn tets(&self) -> Option<&TetMesh> {
        match &self.cells {
            Cells::Delaunay(m) | Cells::Tets { mesh: m, .. } => Some(m),
            Cells::Lattice(_) => None,
        }
    }

    /// The volume each vertex stands for ([`vertex_volumes`]).
    #[must_use]
    pub fn vertex_volumes(&self) -> Vec<f64> {
        vertex_volumes(self.drawable())
    }

    /// `render --check`: proves, with exact predicates, what the picture rests on, and
    /// returns one line per proof with its time. A Delaunay tetrahedralization is validated
    /// (topology, positive orientation, Euler's relation, empty spheres, convex hull); for
    /// every kind of cells, `order` (front to back for `camera`) is verified face by face:
    /// every cell once, and across every interior face the cell on the eye's side first.
    ///
    /// # Errors
    ///
    /// The first check that fails, naming it (a bug: please report it).
    pub fn verify(&self, camera: &Camera, order: &[u32]) -> anyhow::Result<Vec<String>> {
        let view = view_of(camera)?;
        let front = SortDirection::FrontToBack;
        let mut proven = Vec::new();
        let secs = |t: Instant| t.elapsed().as_secs_f64();
        if let Cells::Delaunay(mesh) = &self.cells {
            let t = Instant::now();
            tetcloud_delaunay::check_topology(mesh)
                .context("the mesh failed its topology check (a bug: please report it)")?;
            tetcloud_delaunay::check_delaunay(mesh)
                .context("the mesh failed its Delaunay check (a bug: please report it)")?;
            proven.push(format!(
                "check: Delaunay tetrahedralization valid (topology, orientation, Euler, empty \
                 spheres, convex hull; {} tets) in {:.3} s",
                mesh.num_tets(),
                secs(t)
            ));
        }
        let t = Instant::now();
        match &self.cells {
            Cells::Delaunay(mesh) => tetcloud_order::check_order(mesh, &view, order, front)
                .context("the visibility order failed its check (a bug: please report it)")?,
            Cells::Tets { cells, .. } | Cells::Lattice(cells) => {
                tetcloud_order::check_cell_order(cells, &view, order, front)
                    .context("the visibility order failed its check (a bug: please report it)")?;
            }
        }
        proven.push(format!(
            "check: visibility order exact for this view (every {} once, every interior face \
             crossed from the eye's side first) in {:.3} s",
            match self.cells {
                Cells::Lattice(_) => "box",
                _ => "tetrahedron",
            },
            secs(t)
        ));
        Ok(proven)
    }

    /// The view-independent part of the visibility order (circumspheres, boundary check).
    ///
    /// # Errors
    ///
    /// When the mesh cannot be ordered (e.g. a flat tetrahedron for the power sort).
    pub fn orderer(&self) -> anyhow::Result<Orderer<'_>> {
        Ok(match &self.cells {
            Cells::Delaunay(m) => Orderer::Power(Box::new(
                PowerSort::new(m).context("cannot prepare the visibility order")?,
            )),
            Cells::Tets { cells, .. } => Orderer::Mpvo(Mpvo::new(cells), cells),
            Cells::Lattice(c) => Orderer::Lattice(lattice_of(c)?),
        })
    }
}

/// The volume each vertex stands for: an equal share of the volume of each cell around
/// it (they add up to the volume of the cells). Weights for volume-weighted quantiles.
#[must_use]
pub fn vertex_volumes(cells: &dyn ConvexCells) -> Vec<f64> {
    let points = cells.points();
    let mut w = vec![0.0; points.len()];
    for c in 0..cells.num_cells() {
        let v = cells.cell_vertices(c);
        let p = |k: usize| points[v[k] as usize];
        let volume = match v.len() {
            4 => tetcloud_geom::simplex::signed_volume([p(0), p(1), p(2), p(3)]).abs(),
            // A lattice box: corners 0 and 6 are opposite.
            8 => {
                let d = p(6) - p(0);
                (d.x * d.y * d.z).abs()
            }
            _ => 0.0,
        };
        let share = volume / v.len() as f64;
        for &k in v {
            w[k as usize] += share;
        }
    }
    w
}

fn lattice_of(c: &CellMesh) -> anyhow::Result<&LatticeCells> {
    c.lattice_cells()
        .context("internal error: lattice cells without their lattice")
}

/// Builds the cells of `input` (see the module docs), with a progress bar over a point
/// cloud's Delaunay insertion (shown for large clouds on a terminal, see [`Progress`]). With
/// `keep_values` false a point cloud's values are dropped before the tetrahedralization
/// (`tetcloud mesh` without `-o`: the values are not needed, and the triangulation's peak
/// memory is what it measures); `values` is then empty.
///
/// # Errors
///
/// When the points cannot be tetrahedralized (too few, coplanar, …), a lattice or mesh is
/// empty, or its cells name points that do not exist.
pub fn prepare(input: Input, path: &Path, keep_values: bool) -> anyhow::Result<Prepared> {
    let n = match &input.data {
        Dataset::Points(cloud) => cloud.points.len(),
        _ => 0,
    };
    let bar = Progress::new(n as u64, "tetrahedralizing");
    let prepared = build(
        input,
        path,
        &mut |done, _| bar.set(done as u64),
        keep_values,
    );
    bar.finish();
    prepared
}

/// [`prepare`]'s work; `progress(done, total)` follows the Delaunay insertion.
fn build(
    input: Input,
    path: &Path,
    progress: &mut dyn FnMut(usize, usize),
    keep_values: bool,
) -> anyhow::Result<Prepared> {
    let t = Instant::now();
    let mut delaunay_times = None;
    let (cells, values, value_name, step) =
        match input.data {
            Dataset::Points(mut cloud) => {
                if !keep_values {
                    cloud.values = Vec::new();
                }
                let tri = tetcloud_delaunay::triangulate_with_progress(cloud.points, progress)
                    .with_context(|| format!("cannot tetrahedralize {}", path.display()))?;
                delaunay_times = Some((tri.sort_time, tri.insert_time));
                let values: Vec<f64> = if keep_values {
                    tri.input_index
                        .iter()
                        .map(|&i| cloud.values[i as usize])
                        .collect()
                } else {
                    Vec::new()
                };
                (
                    Cells::Delaunay(tri.mesh),
                    values,
                    cloud.value_name,
                    "tetrahedralize",
                )
            }
            Dataset::Lattice(l) => {
                let (cells, values, name) = lattice_cells(l)?;
                (Cells::Lattice(cells), values, name, "lattice")
            }
            Dataset::Curvilinear(g) => {
                let (mesh, report) = curvilinear_tets(&g);
                report_split(
                    &format!(
                    "split the {} hexahedra of the grid into {} tetrahedra (five each, odd/even \
                     by index parity)",
                    g.dims.iter().map(|&n| n.saturating_sub(1)).product::<usize>(),
                    mesh.num_tets()
                ),
                    report,
                );
                let cells = tet_cells(&mesh, path)?;
                (Cells::Tets { mesh, cells }, g.values, g.value_name, "split")
            }
            Dataset::Mesh(mut m) => {
                let (mesh, report, split) = mesh_tets(&mut m);
                let what = if split > 0 {
                    format!(
                    "split {split} hexahedra, wedges and pyramids into tetrahedra (smallest-id \
                     rule): {} tetrahedra",
                    mesh.num_tets()
                )
                } else {
                    format!("{} tetrahedra", mesh.num_tets())
                };
                report_split(&what, report);
                let cells = tet_cells(&mesh, path)?;
                (Cells::Tets { mesh, cells }, m.values, m.value_name, "split")
            }
        };
    Ok(Prepared {
        cells,
        values,
        value_name,
        mesh_time: t.elapsed(),
        mesh_step: step,
        delaunay_times,
    })
}

fn report_split(what: &str, r: SplitCounts) {
    let mut notes = Vec::new();
    if r.inverted_cells > 0 {
        notes.push(format!(
            "{} inverted cells reoriented ({} tetrahedra)",
            r.inverted_cells, r.inverted
        ));
    }
    if r.flat > 0 {
        notes.push(format!("{} flat tetrahedra (they cover nothing)", r.flat));
    }
    if notes.is_empty() {
        eprintln!("{what}");
    } else {
        eprintln!("{what}; {}", notes.join(", "));
    }
}

/// What splitting found, per cell and per tetrahedron.
#[derive(Clone, Copy, Debug, Default)]
struct SplitCounts {
    inverted_cells: usize,
    inverted: usize,
    flat: usize,
}

impl SplitCounts {
    fn add_cell(&mut self, r: SplitReport) {
        self.inverted_cells += usize::from(r.inverted > 0);
        self.inverted += r.inverted;
        self.flat += r.flat;
    }
}

/// A tet mesh's convex-cell view, for MPVO.
fn tet_cells(mesh: &TetMesh, path: &Path) -> anyhow::Result<CellMesh> {
    CellMesh::from_tet_mesh(mesh).with_context(|| format!("invalid cells in {}", path.display()))
}

/// The boxes of a lattice (the io crate has made every spacing positive).
fn lattice_cells(l: Lattice) -> anyhow::Result<(CellMesh, Vec<f64>, String)> {
    if l.dims.iter().any(|&n| n < 2) {
        anyhow::bail!(
            "the lattice in {} is {}: it needs at least 2 points along every axis to have cells \
             (a flat lattice is planar data)",
            l.path.display(),
            dims_text(l.dims)
        );
    }
    let axes = [0, 1, 2].map(|a| {
        (0..l.dims[a])
            .map(|i| l.origin[a] + i as f64 * l.spacing[a])
            .collect::<Vec<f64>>()
    });
    let cells = CellMesh::lattice(axes)
        .with_context(|| format!("invalid lattice in {}", l.path.display()))?;
    Ok((cells, l.values, l.value_name))
}

/// Five tetrahedra per hexahedron of a curvilinear grid, oriented.
fn curvilinear_tets(g: &CurvilinearGrid) -> (TetMesh, SplitCounts) {
    let mut tets = structured_tets(g.dims);
    let mut counts = SplitCounts::default();
    for cell in tets.chunks_mut(5) {
        counts.add_cell(orient_tets(&g.points, cell));
    }
    (TetMesh::from_tets(g.points.clone(), tets), counts)
}

/// The cells of an unstructured mesh as oriented tetrahedra; the number of cells split.
fn mesh_tets(m: &mut UnstructuredMesh) -> (TetMesh, SplitCounts, usize) {
    m.voxels_to_hexahedra();
    let mut tets: Vec<[u32; 4]> = Vec::with_capacity(m.num_cells() * 2);
    let mut counts = SplitCounts::default();
    let mut split = 0;
    for c in 0..m.num_cells() {
        let ids = m.cell(c);
        let start = tets.len();
        match m.cell_types[c] {
            CellType::Tetra => tets.push([ids[0], ids[1], ids[2], ids[3]]),
            CellType::Hexahedron | CellType::Voxel => {
                let mut h = [0u32; 8];
                h.copy_from_slice(ids);
                tets.extend(hexahedron_tets(h));
                split += 1;
            }
            CellType::Wedge => {
                let mut w = [0u32; 6];
                w.copy_from_slice(ids);
                tets.extend(wedge_tets(w));
                split += 1;
            }
            CellType::Pyramid => {
                let mut p = [0u32; 5];
                p.copy_from_slice(ids);
                tets.extend(pyramid_tets(p));
                split += 1;
            }
        }
        counts.add_cell(orient_tets(&m.points, &mut tets[start..]));
    }
    (
        TetMesh::from_tets(std::mem::take(&mut m.points), tets),
        counts,
        split,
    )
}

/// The order crate's view of `camera`'s eye (or direction, orthographically).
fn view_of(camera: &Camera) -> anyhow::Result<View> {
    match camera.projection() {
        Projection::Perspective { .. } => View::perspective(camera.eye()),
        Projection::Orthographic { .. } => View::orthographic(camera.forward()),
    }
    .context("invalid view for the visibility order")
}

/// The view-independent part of ordering, per kind of cells.
pub enum Orderer<'a> {
    /// Delaunay meshes.
    Power(Box<PowerSort<'a>>),
    /// Tetrahedra from files and grids.
    Mpvo(Mpvo<'a>, &'a CellMesh),
    /// Lattice boxes.
    Lattice(&'a LatticeCells),
}

/// A visibility order and how it was made.
#[derive(Debug)]
pub struct Ordered {
    /// Cell ids, front to back.
    pub cells: Vec<u32>,
    /// A note for the log (non-convex boundary, warped faces), if any.
    pub note: Option<String>,
}

impl Orderer<'_> {
    /// The front-to-back order for `camera`, which must be the camera whose pixel rays are
    /// drawn (for `samples > 1`, the supersampled one: its rays give a non-convex mesh's gap
    /// constraints).
    ///
    /// # Errors
    ///
    /// An invalid view, or a visibility cycle (naming its cells).
    pub fn order(&self, camera: &Camera) -> anyhow::Result<Ordered> {
        let view = view_of(camera)?;
        let front = SortDirection::FrontToBack;
        let cannot = "cannot order the cells for this view";
        match self {
            Orderer::Power(p) => Ok(Ordered {
                cells: p.order(&view, front).context(cannot)?.cells,
                note: None,
            }),
            Orderer::Lattice(l) => Ok(Ordered {
                cells: lattice_order(l, &view, front).context(cannot)?,
                note: None,
            }),
            Orderer::Mpvo(mpvo, cells) => {
                if mpvo.boundary().is_convex() {
                    let o = mpvo.order(&view, front).context(cannot)?;
                    return Ok(Ordered {
                        cells: o.cells,
                        note: None,
                    });
                }
                let gaps = tetcloud_render::gap_constraints(cells, camera);
                let o = mpvo
                    .order_with_constraints(&view, front, &gaps.pairs)
                    .context(cannot)?;
                Ok(Ordered {
                    cells: o.cells,
                    note: Some(format!(
                        "the mesh boundary is not convex ({}): ordered by MPVO with {} gap \
                         constraints from {} boundary faces along the pixel rays",
                        mpvo.boundary(),
                        gaps.pairs.len(),
                        gaps.boundary_faces
                    )),
                })
            }
        }
    }
}
