//! Input options shared by the subcommands: which file, which columns, how to treat bad rows
//! and near-duplicates; and the load step with a one-line report.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, ValueEnum};
use tetcloud_gradient::Estimator;
use tetcloud_io::{load_csv, CsvOptions, PointCloud, ZColumn};

/// Where the samples come from.
#[derive(Args, Debug, Clone)]
pub struct InputArgs {
    /// Input file, format detected from its content: CSV points (a header row; comma,
    /// semicolon, tab or whitespace), NRRD (.nrrd, .nhdr), legacy VTK (.vtk: structured
    /// points, structured or unstructured grid) or VTK XML unstructured grid (.vtu).
    #[arg(value_name = "INPUT")]
    pub path: PathBuf,
    /// Value column (default: the first column that is not a coordinate).
    #[arg(long, value_name = "COLUMN")]
    pub value: Option<String>,
    /// x column (default: `x`, any case, or a name starting `x_`).
    #[arg(long, value_name = "COLUMN")]
    pub x: Option<String>,
    /// y column.
    #[arg(long, value_name = "COLUMN")]
    pub y: Option<String>,
    /// z column.
    #[arg(long, value_name = "COLUMN")]
    pub z: Option<String>,
    /// Skip invalid rows (reported with a count) instead of stopping at the first one.
    #[arg(long)]
    pub skip_invalid: bool,
    /// Also merge points closer than this distance (exact duplicates are always merged).
    #[arg(long, value_name = "DISTANCE")]
    pub merge_tolerance: Option<f64>,
    /// Tetrahedralize a CSV whose points form a complete lattice (Delaunay) instead of
    /// drawing the lattice's boxes.
    #[arg(long)]
    pub delaunay: bool,
}

/// Loads the samples and reports skipped and merged rows on stderr.
///
/// # Errors
/// The loader's error, which names the file, line, column and text.
pub fn load_points(args: &InputArgs) -> anyhow::Result<PointCloud> {
    let opts = CsvOptions {
        x: args.x.clone(),
        y: args.y.clone(),
        z: args.z.clone(),
        value: args.value.clone(),
        skip_invalid: args.skip_invalid,
        merge_tolerance: args.merge_tolerance,
        // A file without a z column is planar data (`planar_cmd`); the 3D steps refuse it
        // as coplanar.
        z_column: ZColumn::Optional,
        ..CsvOptions::default()
    };
    let cloud = load_csv(&args.path, &opts)
        .with_context(|| format!("cannot load {}", args.path.display()))?;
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
        "loaded {} points from {} (value column \"{}\"{}); merged {} duplicate rows",
        cloud.points.len(),
        args.path.display(),
        cloud.value_name,
        if cloud.coordinate_names[2].is_none() {
            ", no z column: planar data"
        } else {
            ""
        },
        cloud.merged_duplicates
    );
    Ok(cloud)
}

/// Fails early, before any work, when an output path has an unsupported extension.
///
/// # Errors
/// When the extension is not one of `allowed`.
pub fn check_output_extension(path: &Path, allowed: &[&str]) -> anyhow::Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext {
        Some(e) if allowed.contains(&e.as_str()) => Ok(()),
        _ => anyhow::bail!(
            "cannot write {}: the file name must end in {}",
            path.display(),
            allowed
                .iter()
                .map(|a| format!(".{a}"))
                .collect::<Vec<_>>()
                .join(" or ")
        ),
    }
}

/// Vertex gradient estimator for contour normals (names as on the command line).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum GradientArg {
    /// Mean of the incident tetrahedra's gradients (the paper's).
    Average,
    /// Volume-weighted mean of the incident tetrahedra's gradients.
    VolumeWeighted,
    /// Least-squares fit over the vertex's edges (robust on slivers; the best worst case of
    /// the three on contour normals, see the gradient crate).
    LeastSquares,
}

impl From<GradientArg> for Estimator {
    fn from(g: GradientArg) -> Self {
        match g {
            GradientArg::Average => Estimator::Average,
            GradientArg::VolumeWeighted => Estimator::VolumeWeighted,
            GradientArg::LeastSquares => Estimator::LeastSquares,
        }
    }
}

impl Default for GradientArg {
    fn default() -> Self {
        match Estimator::default() {
            Estimator::Average => GradientArg::Average,
            Estimator::VolumeWeighted => GradientArg::VolumeWeighted,
            Estimator::LeastSquares => GradientArg::LeastSquares,
        }
    }
}
