//! The `tetcloud` command line: argument parsing and error reporting only. Every subcommand
//! lives in its own module and calls into the library crates.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod annotations;
mod contour_cmd;
pub mod coverage;
pub mod defaults;
pub mod dtfe;
mod info_cmd;
pub mod input;
pub mod mapping;
pub mod memory;
mod mesh_cmd;
mod orbit;
pub mod prepare;
pub mod progress;
mod render_cmd;
pub mod scene;
pub mod shape;

/// Renders scattered 3D scalar data as a glowing density cloud with contour surfaces.
#[derive(Parser, Debug)]
#[command(name = "tetcloud", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Tetrahedralize a point cloud (3D Delaunay) and write the mesh (.vtu or .vtk).
    Mesh(mesh_cmd::MeshArgs),
    /// Render a point cloud (CSV) to PNG and/or EXR.
    Render(render_cmd::RenderArgs),
    /// Extract isosurfaces (marching tetrahedra) and write them (.ply, .vtp or .obj).
    Contour(contour_cmd::ContourArgs),
    /// Describe a point file: counts, bounds, values, mesh quality, and a command line for a
    /// good first picture.
    Info(info_cmd::InfoArgs),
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
