//! `tetcloud mesh`: load a point cloud, tetrahedralize it (3D Delaunay), optionally validate
//! the result, and write it for ParaView.
//!
//! Planar input (no z column, or coplanar points: [`crate::planar_cmd::detect`]) is
//! triangulated in 2D instead and written as VTK XML poly data (`.vtp`): triangles in their
//! original 3D positions, counter-clockwise about the plane frame's normal (the `Normals`
//! array), the value as point data.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use tetcloud_delaunay::{check_delaunay, check_topology, triangulate_with_progress};

use crate::input::{load_points, InputArgs};
use crate::progress::Progress;

/// Arguments of `tetcloud mesh`.
#[derive(Args, Debug)]
pub struct MeshArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Where to write the mesh: `.vtu` (VTK XML, binary) or `.vtk` (legacy ASCII); for planar
    /// input (triangles) `.vtp` (VTK XML poly data). Without it, the mesh is built (and timed,
    /// and validated) but not written.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Check the result: exact orientation, symmetric adjacency, Euler's relation, the
    /// empty-sphere property and convex hull coverage.
    #[arg(long)]
    pub validate: bool,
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
    if let Some(out) = &args.output {
        crate::input::check_output_extension(out, &["vtu", "vtk", "vtp"])?;
        tetcloud_io::check_writable(out)
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    let t_load = Instant::now();
    let mut cloud = load_points(&args.input)?;
    let load_time = t_load.elapsed();
    if let Some(frame) = crate::planar_cmd::detect(&cloud) {
        return crate::planar_cmd::write_triangles(&cloud, &frame, args.output.as_deref());
    }
    if let Some(out) = args.output.as_ref().filter(|o| is_vtp(o)) {
        anyhow::bail!(
            "cannot write {}: .vtp holds the triangles of planar data, but {} spans a volume; write its tetrahedra to .vtu or .vtk",
            out.display(),
            args.input.path.display()
        );
    }
    if args.output.is_none() {
        // Nothing will be written: do not hold the values through the triangulation.
        cloud.values = Vec::new();
    }
    let n = cloud.points.len();
    let bar = Progress::new(n as u64, "tetrahedralizing");
    let points = std::mem::take(&mut cloud.points);
    let tri = triangulate_with_progress(points, &mut |done, _| bar.set(done as u64))
        .with_context(|| format!("cannot tetrahedralize {}", args.input.path.display()))?;
    bar.finish();
    eprintln!(
        "{} points -> {} tetrahedra, {} hull faces",
        tri.mesh.num_vertices(),
        tri.mesh.num_tets(),
        tri.mesh
            .neighbors
            .iter()
            .flatten()
            .filter(|&&n| n == tetcloud_geom::NO_NEIGHBOR)
            .count()
    );
    let mut validate_time = None;
    if args.validate {
        let t = Instant::now();
        check_topology(&tri.mesh)
            .context("the mesh failed its topology check (a bug: please report it)")?;
        check_delaunay(&tri.mesh)
            .context("the mesh failed its Delaunay check (a bug: please report it)")?;
        validate_time = Some(t.elapsed());
        eprintln!("validated: topology, orientation, Euler, empty spheres, convex hull");
    }
    let mut write_time = None;
    if let Some(out) = &args.output {
        let t = Instant::now();
        let values: Vec<f64> = tri
            .input_index
            .iter()
            .map(|&i| cloud.values[i as usize])
            .collect();
        tetcloud_io::vtk::write_mesh(out, &tri.mesh, &values, &cloud.value_name)
            .with_context(|| format!("cannot write {}", out.display()))?;
        write_time = Some(t.elapsed());
        eprintln!("wrote {}", out.display());
    }
    if args.timings {
        let secs = |d: Duration| d.as_secs_f64();
        println!("load: {:.6} s", secs(load_time));
        println!("sort: {:.6} s", secs(tri.sort_time));
        println!("insert: {:.6} s", secs(tri.insert_time));
        println!(
            "triangulate: {:.6} s",
            secs(tri.sort_time + tri.insert_time)
        );
        if let Some(d) = validate_time {
            println!("validate: {:.6} s", secs(d));
        }
        if let Some(d) = write_time {
            println!("write: {:.6} s", secs(d));
        }
    }
    Ok(())
}
