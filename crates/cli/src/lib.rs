//! The `tetcloud` command line: argument parsing and error reporting only. Every subcommand
//! lives in its own module and calls into the library crates.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod annotations;
mod contour_cmd;
pub mod coverage;
pub mod dataset;
pub mod defaults;
pub mod dtfe;
mod info_cmd;
pub mod input;
pub mod mapping;
pub mod memory;
mod mesh_cmd;
mod orbit;
pub mod planar_cmd;
pub mod prepare;
mod probe_cmd;
pub mod progress;
mod render_cmd;
pub mod scene;
pub mod shape;
pub mod surfaces;

/// Renders scattered 3D scalar data as a glowing density cloud with contour surfaces.
#[derive(Parser, Debug)]
#[command(name = "tetcloud", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Turn any input into cells (Delaunay tetrahedra of a point cloud, a lattice's boxes, a
    /// grid's or mesh's tetrahedra) and write them (.vtu with value and gradient, or .vtk).
    Mesh(mesh_cmd::MeshArgs),
    /// Render a point cloud (CSV), lattice (NRRD, legacy VTK) or mesh (legacy VTK, .vtu) to PNG
    /// and/or EXR.
    Render(render_cmd::RenderArgs),
    /// Extract isosurfaces (marching tetrahedra) and write them (.ply, .vtp or .obj).
    Contour(contour_cmd::ContourArgs),
    /// Describe a point file: counts, bounds, values, mesh quality, and a command line for a
    /// good first picture.
    Info(info_cmd::InfoArgs),
    /// Draw planar data (no z column, or coplanar points) as a 2D map with isolines (PNG).
    Planar(planar_cmd::PlanarArgs),
    /// Interpolated value and gradient at query points (CSV; NaN outside the hull).
    Probe(probe_cmd::ProbeArgs),
}

/// Runs the command line and maps errors to an exit code: 0 on success, 1 on any error
/// (printed with its full chain of context), 2 for usage errors (clap's convention).
#[must_use]
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Mesh(args) => mesh_cmd::run(&args),
        Command::Render(args) => render_cmd::run(&args),
        Command::Contour(args) => contour_cmd::run(&args),
        Command::Info(args) => info_cmd::run(&args),
        Command::Planar(args) => planar_cmd::run(&args),
        Command::Probe(args) => probe_cmd::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err}");
            for cause in err.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::FAILURE
        }
    }
}
