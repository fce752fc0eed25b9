//! `tetcloud probe`: the interpolated value and gradient at query points, as CSV.
//!
//! The input is read and made into tetrahedra as for `contour` (any format: a point cloud's
//! Delaunay tetrahedralization, a mesh file's tetrahedra, a lattice's boxes split by the
//! odd/even rule, so the interpolant there is linear per tetrahedron, not trilinear; on a
//! non-convex mesh a point in a concavity reads as outside); each query point is located by
//! `tetcloud-probe` (nearest vertex, then an exact visibility walk) and gets the linear
//! interpolant of its tetrahedron and that tetrahedron's gradient; `--smooth-gradient` adds the
//! vertex gradients (least squares) interpolated across it. Points outside the data's convex
//! hull get NaN and `outside` in the `location` column, and one note on stderr counts them.
//!
//! Query points come from `--at X,Y,Z` (repeatable) or from `--points Q.csv`, a CSV with a
//! header naming `x`, `y`, `z` (the loader's naming rule: any case, or `x_…`); other columns
//! are ignored, and every row is kept (no duplicate merging: the output has one row per query,
//! in order). The output goes to `-o OUT.csv` (written atomically) or to stdout: columns
//! `x,y,z,<value>,grad_x,grad_y,grad_z[,smooth_grad_x,smooth_grad_y,smooth_grad_z],location`,
//! numbers in Rust's shortest round-trip form.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use tetcloud_geom::DVec3;
use tetcloud_probe::{Location, Probe, Sample};

use crate::input::{check_output_extension, InputArgs};

/// Arguments of `tetcloud probe`.
#[derive(Args, Debug)]
pub struct ProbeArgs {
    /// The input and its columns.
    #[command(flatten)]
    pub input: InputArgs,
    /// A query point `X,Y,Z` (repeatable).
    #[arg(long = "at", value_name = "X,Y,Z", value_parser = parse_point, conflicts_with = "points")]
    pub at: Vec<DVec3>,
    /// A CSV of query points (columns x, y, z by name).
    #[arg(long, value_name = "Q.csv")]
    pub points: Option<PathBuf>,
    /// Where to write the results (CSV); stdout without it.
    #[arg(short, long, value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Also interpolate vertex gradients (least-squares estimates) across the tetrahedron.
    #[arg(long)]
    pub smooth_gradient: bool,
}

fn parse_point(s: &str) -> Result<DVec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
    match nums.as_slice() {
        [x, y, z] if parts.len() == 3 && nums.iter().all(|v| v.is_finite()) => {
            Ok(DVec3::new(*x, *y, *z))
        }
        _ => Err(format!(
            "expected three finite numbers separated by commas, like 0.5,-1,2e-3; found {s:?}"
        )),
    }
}

/// Runs `tetcloud probe`.
pub fn run(args: &ProbeArgs) -> anyhow::Result<()> {
    if let Some(out) = &args.output {
        check_output_extension(out, &["csv"])?;
        tetcloud_io::check_writable(out)
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    let queries = match &args.points {
        Some(path) => read_queries(path)?,
        None if !args.at.is_empty() => args.at.clone(),
        None => bail!("no query points: give --at X,Y,Z (repeatable) or --points Q.csv"),
    };
    let input = crate::dataset::read(&args.input)?;
    let prepared = crate::dataset::prepare(input, &args.input.path, true)?;
    let mesh = prepared.tet_mesh()?;
    let values = &prepared.values;
    let mut probe = Probe::new(&mesh, values).context("cannot probe the mesh")?;
    if args.smooth_gradient {
        probe = probe
            .with_vertex_gradients(tetcloud_gradient::Estimator::LeastSquares)
            .context("cannot estimate vertex gradients")?;
    }
    let samples: Vec<Sample> = queries.iter().map(|&q| probe.sample(q)).collect();
    let outside: Vec<usize> = (0..samples.len())
        .filter(|&k| samples[k].location == Location::Outside)
        .collect();
    if !outside.is_empty() {
        let shown: Vec<String> = outside
            .iter()
            .take(10)
            .map(|k| (k + 1).to_string())
            .collect();
        eprintln!(
            "note: {} of {} query points are outside the data's convex hull: their value and gradient are NaN (query {}{})",
            outside.len(),
            samples.len(),
            shown.join(", "),
            if outside.len() > 10 { ", …" } else { "" }
        );
    }
    let text = to_csv(
        &prepared.value_name,
        &queries,
        &samples,
        args.smooth_gradient,
    );
    match &args.output {
        Some(out) => {
            tetcloud_io::atomic_write(out, |w: &mut dyn Write| w.write_all(text.as_bytes()))
                .with_context(|| format!("cannot write {}", out.display()))?;
            eprintln!("wrote {} ({} points)", out.display(), samples.len());
        }
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .context("cannot write to stdout")?,
    }
    Ok(())
}

/// The results as CSV text.
fn to_csv(value_name: &str, queries: &[DVec3], samples: &[Sample], smooth: bool) -> String {
    let quote = |s: &str| {
        if s.contains([',', '"', '\n']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_owned()
        }
    };
    let mut out = format!("x,y,z,{},grad_x,grad_y,grad_z", quote(value_name));
    if smooth {
        out += ",smooth_grad_x,smooth_grad_y,smooth_grad_z";
    }
    out += ",location\n";
    for (q, s) in queries.iter().zip(samples) {
        let g = s.gradient;
        out += &format!(
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            q.x, q.y, q.z, s.value, g.x, g.y, g.z
        );
        if let Some(h) = s.smooth_gradient.filter(|_| smooth) {
            out += &format!(",{:?},{:?},{:?}", h.x, h.y, h.z);
        }
        out += match s.location {
            Location::Inside { .. } => ",inside\n",
            Location::Outside => ",outside\n",
        };
    }
    out
}

/// Query points from a CSV: columns x, y, z found by the loader's naming rule, every row kept.
fn read_queries(path: &Path) -> anyhow::Result<Vec<DVec3>> {
    let data = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let text = String::from_utf8_lossy(&data);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((_, header)) = lines.next() else {
        bail!(
            "{}: the file is empty (expected a header naming x, y, z)",
            path.display()
        );
    };
    let split = |l: &str| -> Vec<String> {
        let delim = [',', ';', '\t'].into_iter().find(|d| header.contains(*d));
        match delim {
            Some(d) => l
                .split(d)
                .map(|c| c.trim().trim_matches('"').to_owned())
                .collect(),
            None => l.split_whitespace().map(str::to_owned).collect(),
        }
    };
    let names = split(header);
    let column = |axis: char| -> anyhow::Result<usize> {
        let exact: Vec<usize> = (0..names.len())
            .filter(|&i| {
                names[i].len() == 1 && names[i].starts_with([axis, axis.to_ascii_uppercase()])
            })
            .collect();
        let found = if exact.is_empty() {
            (0..names.len())
                .filter(|&i| {
                    let b = names[i].as_bytes();
                    b.len() > 1
                        && b[0].eq_ignore_ascii_case(&(axis as u8))
                        && matches!(b[1], b'_' | b' ' | b'(' | b'[')
                })
                .collect()
        } else {
            exact
        };
        match found.as_slice() {
            [i] => Ok(*i),
            [] => bail!("{}:1: no {axis} column among {names:?}", path.display()),
            _ => bail!(
                "{}:1: several {axis} columns: {:?}",
                path.display(),
                found.iter().map(|&i| &names[i]).collect::<Vec<_>>()
            ),
        }
    };
    let cols = [column('x')?, column('y')?, column('z')?];
    let mut points = Vec::new();
    for (line, row) in lines {
        let cells = split(row);
        let mut p = [0.0; 3];
        for (k, &c) in cols.iter().enumerate() {
            let cell = cells.get(c).map_or("", String::as_str);
            p[k] = match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => bail!(
                    "{}:{}:{}: the cell {cell:?} in column {} ({:?}) is not a finite number",
                    path.display(),
                    line + 1,
                    c + 1,
                    c + 1,
                    names[c]
                ),
            };
        }
        points.push(DVec3::from_array(p));
    }
    if points.is_empty() {
        bail!("{}: no query rows after the header", path.display());
    }
    Ok(points)
}
