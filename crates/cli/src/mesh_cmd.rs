//! `tetcloud mesh`: read any input, turn it into cells as `tetcloud render` does
//! ([`crate::dataset`]: Delaunay tetrahedra of a point cloud, a lattice's boxes, a grid's or a
//! mesh file's tetrahedra), optionally validate a Delaunay result, and write it for ParaView.
//!
//! `.vtu` output holds the cells (tetrahedra, or a lattice's hexahedra), the value and its
//! estimated vertex gradient (`--gradient`; finite differences on a lattice) as point data.
//! Legacy `.vtk` output holds tetrahedra and the value.
//!
//! Planar input (no z column, or coplanar points: [`crate::planar_cmd::detect`]) is
//! triangulated in 2D instead and written as VTK XML poly data (`.vtp`): triangles in their
//! original 3D positions, counter-clockwise about the plane frame's normal (the `Normals`
//! array), the value as point data.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use tetcloud_delaunay::{check_delaunay, check_topology};
use tetcloud_io::vtk::{write_vtu_cells, MeshFormat, PointArray, VtuCells};
use tetcloud_io::Dataset;

use crate::dataset::{self, Cells};
use crate::input::{GradientArg, InputArgs};

/// Arguments of `tetcloud mesh`.
#[derive(Args, Debug)]
pub struct MeshArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Where to write the cells: `.vtu` (VTK XML, binary; the value and its gradient as point
    /// data) or `.vtk` (legacy ASCII, tetrahedra and the value); for planar input (triangles)
    /// `.vtp` (VTK XML poly data). Without it, the cells are built (and timed, and validated)
    /// but not written.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Check a Delaunay tetrahedralization: exact orientation, symmetric adjacency, Euler's
    /// relation, the empty-sphere property and convex hull coverage.
    #[arg(long)]
    pub validate: bool,
    /// Vertex gradient estimator on tetrahedra, for the `.vtu` gradient array.
    #[arg(long, value_enum, default_value_t = GradientArg::default())]
    pub gradient: GradientArg,
    /// Print the time of each phase (load, sort, insert, triangulate, validate, write).
    #[arg(long)]
    pub timings: bool,
}

fn is_vtp(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("vtp"))
}

/// Runs `tetcloud mesh`.
pub fn run(args: &MeshArgs) -> anyhow::Result<()> {
    let format = match &args.output {
        Some(out) => {
            crate::input::check_output_extension(out, &["vtu", "vtk", "vtp"])?;
            tetcloud_io::check_writable(out)
                .with_context(|| format!("cannot write {}", out.display()))?;
            if is_vtp(out) {
                None
            } else {
                Some(MeshFormat::from_path(out)?)
            }
        }
        None => None,
    };
    let t_load = Instant::now();
    let input = dataset::read(&args.input)?;
    let load_time = t_load.elapsed();
    if let Dataset::Points(cloud) = &input.data {
        if let Some(frame) = crate::planar_cmd::detect(cloud) {
            return crate::planar_cmd::write_triangles(cloud, &frame, args.output.as_deref());
        }
    }
    if let Some(out) = args.output.as_ref().filter(|o| is_vtp(o)) {
        anyhow::bail!(
            "cannot write {}: .vtp holds the triangles of planar data, but {} spans a volume; write its cells to .vtu or .vtk",
            out.display(),
            args.input.path.display()
        );
    }
    if let (Some(MeshFormat::LegacyVtk), Dataset::Lattice(_)) = (format, &input.data) {
        anyhow::bail!(
            "a lattice is written as hexahedra with its gradient: give an output ending in .vtu \
             (legacy .vtk output holds tetrahedra only)"
        );
    }
    // Without an output the values are not needed: do not hold them through the triangulation.
    let prepared = dataset::prepare(input, &args.input.path, args.output.is_some())?;
    let mut validate_time = None;
    match &prepared.cells {
        Cells::Delaunay(mesh) => {
            eprintln!(
                "{} points -> {} tetrahedra, {} hull faces",
                mesh.num_vertices(),
                mesh.num_tets(),
                mesh.neighbors
                    .iter()
                    .flatten()
                    .filter(|&&n| n == tetcloud_geom::NO_NEIGHBOR)
                    .count()
            );
            if args.validate {
                let t = Instant::now();
                check_topology(mesh)
                    .context("the mesh failed its topology check (a bug: please report it)")?;
                check_delaunay(mesh)
                    .context("the mesh failed its Delaunay check (a bug: please report it)")?;
                validate_time = Some(t.elapsed());
                eprintln!("validated: topology, orientation, Euler, empty spheres, convex hull");
            }
        }
        Cells::Tets { .. } | Cells::Lattice(_) => {
            eprintln!(
                "{} points, {} {}",
                prepared.points().len(),
                prepared.num_cells(),
                prepared.cell_name()
            );
            if args.validate {
                eprintln!(
                    "--validate checks Delaunay tetrahedralizations of point clouds; these cells \
                     come from the file and are used as they are"
                );
            }
        }
    }
    let mut write_time = None;
    if let (Some(out), Some(format)) = (&args.output, format) {
        let t = Instant::now();
        let name = &prepared.value_name;
        match (&prepared.cells, format) {
            (Cells::Delaunay(mesh) | Cells::Tets { mesh, .. }, MeshFormat::LegacyVtk) => {
                tetcloud_io::vtk::write_mesh(out, mesh, &prepared.values, name)
                    .with_context(|| format!("cannot write {}", out.display()))?;
            }
            (cells, _) => {
                let gradients = prepared
                    .gradients(args.gradient.into())
                    .context("cannot estimate the vertex gradients")?;
                let flat: Vec<f64> = gradients.iter().flat_map(|g| g.to_array()).collect();
                let gradient_name = format!("gradient of {name}");
                let arrays = [
                    PointArray {
                        name,
                        components: 1,
                        data: &prepared.values,
                    },
                    PointArray {
                        name: &gradient_name,
                        components: 3,
                        data: &flat,
                    },
                ];
                let cells = match cells {
                    Cells::Delaunay(m) | Cells::Tets { mesh: m, .. } => {
                        VtuCells::Tetrahedra(&m.tets)
                    }
                    Cells::Lattice(c) => VtuCells::Hexahedra(
                        c.lattice_cells()
                            .context("internal error: a lattice without its boxes")?
                            .all_corners(),
                    ),
                };
                write_vtu_cells(out, prepared.points(), cells, &arrays)
                    .with_context(|| format!("cannot write {}", out.display()))?;
            }
        }
        write_time = Some(t.elapsed());
        eprintln!("wrote {}", out.display());
    }
    if args.timings {
        let secs = |d: Duration| d.as_secs_f64();
        println!("load: {:.6} s", secs(load_time));
        match prepared.delaunay_times {
            Some((sort, insert)) => {
                println!("sort: {:.6} s", secs(sort));
                println!("insert: {:.6} s", secs(insert));
                println!("triangulate: {:.6} s", secs(sort + insert));
            }
            None => println!("{}: {:.6} s", prepared.mesh_step, secs(prepared.mesh_time)),
        }
        if let Some(d) = validate_time {
            println!("validate: {:.6} s", secs(d));
        }
        if let Some(d) = write_time {
            println!("write: {:.6} s", secs(d));
        }
    }
    Ok(())
}
