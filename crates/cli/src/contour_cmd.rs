//! `tetcloud contour`: read any input and make its tetrahedra as `tetcloud mesh` does (a point
//! cloud's Delaunay tetrahedralization, a grid's or mesh file's tetrahedra, a lattice's boxes
//! split by the odd/even rule so that neighbouring boxes agree), extract isosurfaces by
//! marching tetrahedra and write them as PLY, VTP or OBJ. The tetrahedralization shows a
//! progress bar for big inputs on a terminal (as in `tetcloud mesh`).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Args, ValueEnum};
use tetcloud_geom::TetMesh;
use tetcloud_io::surface::{write_surface, SurfaceFormat, SurfaceView};
use tetcloud_isosurface::{ExtractOptions, Isosurface, Ties, Topology};

pub use crate::input::GradientArg;

use crate::dataset;
use crate::input::InputArgs;

/// What to do with vertices whose value equals an isovalue exactly.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum TiesArg {
    /// Merge the coincident crossings at such a vertex and drop zero-area triangles, where
    /// that keeps the surface a manifold.
    #[default]
    Collapse,
    /// Keep the tie rule's surface (value == isovalue counts as above): one vertex per
    /// crossed edge, some coincident.
    Keep,
}

/// Arguments of `tetcloud contour`.
#[derive(Args, Debug)]
pub struct ContourArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Isovalue to extract; repeat for several surfaces (`--level 0.3 --level 0.6`). Called
    /// `--level`, not `--value`, because `--value COLUMN` picks the value column as in the
    /// other subcommands.
    #[arg(
        long = "level",
        value_name = "C",
        required = true,
        allow_negative_numbers = true
    )]
    pub levels: Vec<f64>,
    /// Where to write the surface: `.ply` (binary PLY, single precision), `.vtp` (VTK XML poly
    /// data, double precision) or `.obj` (Wavefront OBJ text).
    #[arg(short, long, value_name = "SURFACE.ply|.vtp|.obj")]
    pub output: PathBuf,
    /// Vertex gradient estimator for the normals.
    #[arg(long, value_enum, default_value_t = GradientArg::default())]
    pub gradient: GradientArg,
    /// Vertices whose value equals an isovalue exactly.
    #[arg(long, value_enum, default_value_t = TiesArg::default())]
    pub ties: TiesArg,
    /// Print the time of each phase (load, triangulate, extract, write).
    #[arg(long)]
    pub timings: bool,
}

/// One summary line: counts, closedness, Euler characteristic, components, area.
fn summary(t: &Topology, area: f64) -> String {
    let shape = if t.triangles == 0 {
        "empty".to_owned()
    } else if t.is_closed_manifold() {
        format!(
            "closed 2-manifold (Euler characteristic {})",
            t.euler_characteristic()
        )
    } else if t.is_manifold() {
        format!("open: {} boundary edges", t.boundary_edges)
    } else {
        format!(
            "not a manifold: {} edges in more than two triangles, {} misoriented, {} \
             duplicate triangles, {} pinched vertices",
            t.non_manifold_edges, t.misoriented_edges, t.duplicate_triangles, t.pinched_vertices
        )
    };
    format!(
        "{} triangles, {} vertices, {shape}, {} component{}, area {area:.6}",
        t.triangles,
        t.vertices,
        t.components,
        if t.components == 1 { "" } else { "s" }
    )
}

/// Runs `tetcloud contour`.
pub fn run(args: &ContourArgs) -> anyhow::Result<()> {
    // Fail fast, before any work.
    SurfaceFormat::from_path(&args.output)?;
    if let Some(c) = args.levels.iter().find(|c| !c.is_finite()) {
        anyhow::bail!("the isovalue {c} is not a finite number");
    }
    let t_load = Instant::now();
    let input = dataset::read(&args.input)?;
    let load_time = t_load.elapsed();
    let prepared = dataset::prepare(input, &args.input.path, true)?;
    let mesh = prepared.tet_mesh()?;
    let mesh: &TetMesh = &mesh;
    let values = &prepared.values;
    let value_name = &prepared.value_name;
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    for &c in &args.levels {
        if !(lo..=hi).contains(&c) {
            eprintln!(
                "warning: level {c} is outside the data range [{lo}, {hi}] of \"{}\": its \
                 surface is empty",
                value_name
            );
        }
    }

    let t_extract = Instant::now();
    let options = ExtractOptions {
        estimator: args.gradient.into(),
        ties: match args.ties {
            TiesArg::Collapse => Ties::Collapse,
            TiesArg::Keep => Ties::Keep,
        },
    };
    // No bar here: extraction takes a fraction of a second even on a million tetrahedra.
    let surface = Isosurface::extract_with(mesh, values, &args.levels, &options)
        .context("cannot extract the isosurface")?;
    let extract_time = t_extract.elapsed();

    let t_write = Instant::now();
    write_surface(
        &args.output,
        &SurfaceView {
            positions: &surface.positions,
            normals: &surface.normals,
            values: &surface.values,
            value_name,
            triangles: &surface.triangles,
        },
    )?;
    let write_time = t_write.elapsed();

    eprintln!(
        "{} points -> {} tetrahedra -> {} level{}",
        mesh.num_vertices(),
        mesh.num_tets(),
        args.levels.len(),
        if args.levels.len() == 1 { "" } else { "s" }
    );
    if args.levels.len() > 1 {
        for (k, c) in args.levels.iter().enumerate() {
            let range = surface.level_triangles(k);
            let area = range
                .clone()
                .map(|t| surface.triangle_area(t))
                .fold(0.0, |a, b| a + b);
            eprintln!("  level {c}: {}", summary(&surface.level_topology(k), area));
        }
    }
    eprintln!(
        "wrote {}: {}",
        args.output.display(),
        summary(&surface.topology(), surface.area())
    );
    if args.timings {
        let secs = |d: Duration| d.as_secs_f64();
        println!("load: {:.6} s", secs(load_time));
        match prepared.delaunay_times {
            Some((sort, insert)) => println!("triangulate: {:.6} s", secs(sort + insert)),
            None => println!("{}: {:.6} s", prepared.mesh_step, secs(prepared.mesh_time)),
        }
        println!("extract: {:.6} s", secs(extract_time));
        println!("write: {:.6} s", secs(write_time));
    }
    Ok(())
}
