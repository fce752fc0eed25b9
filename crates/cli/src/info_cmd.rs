//! `tetcloud info INPUT`: what is in a point file, and a command line for a good first
//! picture.
//!
//! It loads, shapes and tetrahedralizes the input exactly as `render` does
//! ([`crate::prepare`]), so the numbers describe the mesh `render` would draw and the
//! suggestion repeats the decisions `render` would take (shape factors, value mapping) as
//! explicit options. Quality figures are per tetrahedron, in world (shown) coordinates: the
//! smallest of its six dihedral angles and its radius ratio `3·r_in/R_circ` (1 for the regular
//! tetrahedron); percentiles are over tetrahedra.

use std::fmt::Write as _;

use clap::Args;
use tetcloud_geom::simplex::{dihedral_angles, radius_ratio};

use crate::defaults::quantile;
use crate::input::InputArgs;
use crate::mapping::{self, short, ValueMap};
use crate::prepare::{prepare, Prepared};
use crate::shape::ShapeArgs;

/// Arguments of `tetcloud info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub shape: ShapeArgs,
}

/// The summary `info` prints.
#[derive(Clone, Debug, PartialEq)]
pub struct Info {
    /// Points after merging.
    pub points: usize,
    /// Rows merged as duplicates.
    pub merged: usize,
    /// Data bounds per axis.
    pub bounds: [[f64; 2]; 3],
    /// Longest over shortest extent of the data box.
    pub aspect: f64,
    /// Value min and max.
    pub value_range: [f64; 2],
    /// Value quantiles at [`QUANTILES`].
    pub quantiles: Vec<f64>,
    /// The mapping `render` would choose, and why.
    pub mapping: mapping::Choice,
    /// Histogram counts over the mapped values, [`BINS`] bins from min to max.
    pub histogram: Vec<usize>,
    /// Bin edges in data units (`BINS + 1`).
    pub bin_edges: Vec<f64>,
    /// The convex hull's volume in world units.
    pub hull_volume: f64,
    /// Number of tetrahedra.
    pub tets: usize,
    /// The smallest dihedral angle of the mesh, degrees.
    pub min_dihedral: f64,
    /// Per-tetrahedron minimum dihedral angle at [`QUALITY_PERCENTILES`], degrees.
    pub dihedral_percentiles: Vec<f64>,
    /// Radius ratio at [`QUALITY_PERCENTILES`].
    pub radius_ratio_percentiles: Vec<f64>,
    /// Tetrahedra too flat to measure.
    pub flat: usize,
}

/// The value quantiles reported.
pub const QUANTILES: [f64; 7] = [0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99];
/// The quality percentiles reported.
pub const QUALITY_PERCENTILES: [f64; 4] = [0.01, 0.05, 0.5, 0.95];
/// Histogram bins.
pub const BINS: usize = 12;

/// Summarizes a prepared data set.
///
/// # Errors
/// When the mapping cannot be chosen (it always can for finite values).
pub fn summarize(p: &Prepared) -> anyhow::Result<Info> {
    let mut sorted = p.values().to_vec();
    sorted.sort_by(f64::total_cmp);
    let (vmin, vmax) = (sorted[0], sorted[sorted.len() - 1]);
    let choice = mapping::choose(p.values(), None, "")?;
    let t: Vec<f64> = choice.map.apply(&sorted);
    let (tmin, tmax) = (t[0], t[t.len() - 1]);
    let mut histogram = vec![0usize; BINS];
    for &x in &t {
        let k = if tmax > tmin {
            (((x - tmin) / (tmax - tmin)) * BINS as f64).floor() as usize
        } else {
            0
        };
        histogram[k.min(BINS - 1)] += 1;
    }
    let bin_edges = (0..=BINS)
        .map(|k| {
            let x = tmin + (tmax - tmin) * k as f64 / BINS as f64;
            if k == 0 {
                vmin
            } else if k == BINS {
                vmax
            } else {
                choice.map.inverse(x)
            }
        })
        .collect();
    let tets = p.data.tets();
    let num_tets = tets.map_or(0, tetcloud_geom::TetMesh::num_tets);
    let mut min_angles = Vec::with_capacity(num_tets);
    let mut ratios = Vec::with_capacity(num_tets);
    let mut flat = 0;
    let mut hull_volume = 0.0;
    match tets {
        Some(mesh) => {
            for t in 0..mesh.num_tets() {
                let pts = mesh.tet_points(t);
                hull_volume += mesh.tet_volume(t).abs();
                match (dihedral_angles(pts), radius_ratio(pts)) {
                    (Some(a), Some(r)) => {
                        min_angles
                            .push(a.iter().copied().fold(f64::INFINITY, f64::min).to_degrees());
                        ratios.push(r);
                    }
                    _ => flat += 1,
                }
            }
        }
        // A lattice's boxes: no tetrahedra to measure; the volume is the boxes'.
        None => hull_volume = p.data.vertex_volumes().iter().sum(),
    }
    min_angles.sort_by(f64::total_cmp);
    ratios.sort_by(f64::total_cmp);
    let pct = |v: &[f64]| -> Vec<f64> {
        if v.is_empty() {
            vec![f64::NAN; QUALITY_PERCENTILES.len()]
        } else {
            QUALITY_PERCENTILES
                .iter()
                .map(|&q| quantile(v, q))
                .collect()
        }
    };
    let ext = p.data_hi - p.data_lo;
    Ok(Info {
        points: p.num_points,
        merged: p.merged_duplicates,
        bounds: std::array::from_fn(|k| [p.data_lo[k], p.data_hi[k]]),
        aspect: ext.max_element() / ext.min_element().max(f64::MIN_POSITIVE),
        value_range: [vmin, vmax],
        quantiles: QUANTILES.iter().map(|&q| quantile(&sorted, q)).collect(),
        mapping: choice,
        histogram,
        bin_edges,
        hull_volume,
        tets: num_tets,
        min_dihedral: min_angles.first().copied().unwrap_or(f64::NAN),
        dihedral_percentiles: pct(&min_angles),
        radius_ratio_percentiles: pct(&ratios),
        flat,
    })
}

/// The suggested `render` command line.
#[must_use]
pub fn suggestion(args: &InfoArgs, p: &Prepared, info: &Info) -> String {
    let mut cmd = format!("tetcloud render {}", args.input.path.display());
    for (flag, v) in [
        ("--x", &args.input.x),
        ("--y", &args.input.y),
        ("--z", &args.input.z),
    ] {
        if let Some(v) = v {
            let _ = write!(cmd, " {flag} {v}");
        }
    }
    if p.dtfe {
        cmd.push_str(" --value dtfe");
    } else if let Some(v) = &args.input.value {
        let _ = write!(cmd, " --value {v}");
    }
    if args.shape.geo {
        cmd.push_str(" --geo");
    }
    if let Some(s) = args.shape.scale {
        let _ = write!(cmd, " --scale {},{},{}", s[0], s[1], s[2]);
    } else if let Some(z) = args.shape.z_scale {
        let _ = write!(cmd, " --z-scale {z}");
    } else if p.shape.rescaled || p.shape.factors.z < 0.0 {
        let _ = write!(cmd, " --scale {}", p.shape.scale_arg());
    }
    if info.mapping.map != ValueMap::Linear {
        let _ = write!(cmd, " --scale-values {}", info.mapping.map.name().as_str());
    }
    cmd.push_str(" -o picture.png");
    cmd
}

/// The report, as printed.
#[must_use]
pub fn report(args: &InfoArgs, p: &Prepared, info: &Info) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "file: {}", args.input.path.display());
    let _ = writeln!(
        s,
        "points: {} ({} duplicate rows merged)",
        info.points, info.merged
    );
    for k in 0..3 {
        let [a, b] = info.bounds[k];
        let _ = writeln!(
            s,
            "{}: {} .. {} (extent {})",
            p.names[k],
            short(a),
            short(b),
            short(b - a)
        );
    }
    let _ = writeln!(
        s,
        "aspect: {}:1 (longest / shortest extent)",
        short(info.aspect)
    );
    let [lo, hi] = info.value_range;
    let _ = writeln!(
        s,
        "value {}: {} .. {}",
        p.value_name(),
        short(lo),
        short(hi)
    );
    let qs: Vec<String> = QUANTILES
        .iter()
        .zip(&info.quantiles)
        .map(|(q, v)| format!("{}%: {}", q * 100.0, short(*v)))
        .collect();
    let _ = writeln!(s, "quantiles: {}", qs.join(", "));
    let _ = writeln!(
        s,
        "histogram ({} bins{}):",
        BINS,
        if info.mapping.map == ValueMap::Linear {
            ""
        } else {
            " of the mapped value"
        }
    );
    let top = info.histogram.iter().copied().max().unwrap_or(1).max(1);
    for (k, &c) in info.histogram.iter().enumerate() {
        let bar = "#".repeat((c * 40).div_ceil(top));
        let _ = writeln!(
            s,
            "  {:>10} .. {:<10} {:>8} {bar}",
            short(info.bin_edges[k]),
            short(info.bin_edges[k + 1]),
            c
        );
    }
    let _ = writeln!(s, "{}", info.mapping.reason);
    let volume = if info.tets == 0 {
        "volume"
    } else {
        "hull volume"
    };
    let _ = writeln!(s, "{volume}: {} (shown units)", short(info.hull_volume));
    let pct = |v: &[f64]| -> String {
        QUALITY_PERCENTILES
            .iter()
            .zip(v)
            .map(|(q, x)| format!("{}%: {}", q * 100.0, short(*x)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if info.tets == 0 {
        // A lattice's boxes: no tetrahedra to measure.
        let _ = writeln!(s, "{}: {}", p.data.cell_name(), p.data.num_cells());
    } else {
        let _ = writeln!(
            s,
            "tetrahedra: {} ({} too flat to measure); smallest dihedral angle {}°",
            info.tets,
            info.flat,
            short(info.min_dihedral)
        );
        let _ = writeln!(
            s,
            "  per-tetrahedron min dihedral angle (degrees) {}",
            pct(&info.dihedral_percentiles)
        );
        let _ = writeln!(
            s,
            "  radius ratio 3·r_in/R_circ (1 = regular) {}",
            pct(&info.radius_ratio_percentiles)
        );
    }
    let _ = writeln!(s, "suggested: {}", suggestion(args, p, info));
    s
}

/// Runs `tetcloud info`.
///
/// # Errors
/// Loading and tetrahedralization errors.
pub fn run(args: &InfoArgs) -> anyhow::Result<()> {
    let p = prepare(&args.input, &args.shape)?;
    let info = summarize(&p)?;
    print!("{}", report(args, &p, &info));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write as _;

    fn info_of(text: &str, geo: bool) -> (InfoArgs, Prepared, Info) {
        let mut f = tempfile::NamedTempFile::new().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        let args = InfoArgs {
            input: InputArgs {
                path: f.path().to_owned(),
                value: None,
                x: None,
                y: None,
                z: None,
                skip_invalid: false,
                merge_tolerance: None,
                delaunay: false,
            },
            shape: ShapeArgs {
                geo,
                ..ShapeArgs::default()
            },
        };
        let p = prepare(&args.input, &args.shape).unwrap();
        let info = summarize(&p).unwrap();
        (args, p, info)
    }

    #[test]
    fn a_known_box() {
        // The corners of a 4 × 2 × 1 box, its centre twice (merged), values 0..8.
        let mut text = String::from("x,y,z,v\n");
        let mut k = 0;
        for z in [0, 1] {
            for y in [0, 2] {
                for x in [0, 4] {
                    text.push_str(&format!("{x},{y},{z},{k}\n"));
                    k += 1;
                }
            }
        }
        text.push_str("2,1,0.5,8\n2,1,0.5,8\n");
        let (args, p, info) = info_of(&text, false);
        assert_eq!((info.points, info.merged), (9, 1));
        assert_eq!(info.bounds, [[0.0, 4.0], [0.0, 2.0], [0.0, 1.0]]);
        assert_eq!(info.aspect, 4.0);
        assert!(
            (info.hull_volume - 8.0).abs() < 1e-12,
            "{}",
            info.hull_volume
        );
        assert_eq!(info.value_range, [0.0, 8.0]);
        assert_eq!(info.quantiles[3], 4.0);
        assert_eq!(info.histogram.iter().sum::<usize>(), 9);
        assert_eq!(info.mapping.map, ValueMap::Linear);
        assert_eq!(info.flat, 0);
        let r = report(&args, &p, &info);
        assert!(r.contains("aspect: 4:1"), "{r}");
        assert!(r.contains("suggested: tetcloud render "), "{r}");
        assert!(!suggestion(&args, &p, &info).contains("--scale"), "{r}");
    }

    #[test]
    fn a_regular_tetrahedron_has_perfect_quality() {
        let s = 1.0 / 2f64.sqrt();
        let text = format!(
            "x,y,z,v\n1,0,{},1\n-1,0,{},2\n0,1,{s},3\n0,-1,{s},4\n",
            -s, -s
        );
        let (_, _, info) = info_of(&text, false);
        assert_eq!(info.tets, 1);
        assert!((info.min_dihedral - (1.0f64 / 3.0).acos().to_degrees()).abs() < 1e-9);
        assert!((info.radius_ratio_percentiles[2] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn heavy_tails_and_extreme_boxes_get_their_options_suggested() {
        // A thin slab of values spanning 8 decades with a heavy upper tail.
        let mut text = String::from("x,y,z,v\n");
        for i in 0..200u32 {
            let (x, y, z) = (
                f64::from(i % 7) * 10.0,
                f64::from(i % 5) * 13.0,
                f64::from(i % 3) * 0.1 + f64::from(i) * 1e-4,
            );
            let v = if i % 10 == 0 {
                1e8 * f64::from(i + 1)
            } else {
                f64::from(i % 9 + 1)
            };
            text.push_str(&format!("{x},{y},{z},{v}\n"));
        }
        let (args, p, info) = info_of(&text, false);
        let cmd = suggestion(&args, &p, &info);
        assert!(cmd.contains("--scale-values log"), "{cmd}");
        assert!(cmd.contains("--scale 1,1,"), "{cmd}");
    }
}
