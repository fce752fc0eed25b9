//! The shape of the data as it is shown: longitude/latitude to kilometres (`--geo`), explicit
//! axis factors (`--scale`, `--z-scale`), depth pointing down, and the automatic rescaling of
//! extreme boxes.
//!
//! # Design
//!
//! Everything here is one per-axis affine map `world = data' × factors`, applied to the points
//! **before** the tetrahedralization: the mesh, the camera, the density scale and every length
//! along a ray live in the shown (world) space, and the annotations undo the factors for their
//! labels (`tetcloud_annotate::Axes::from_data`), so ticks are in data units. `data'` is the
//! data itself, except that `--geo` brings longitudes into one 360° range: `[−180, 180)`,
//! unless the data leaves a gap of at least [`LON_GAP_DEGREES`] elsewhere, then the range
//! starts past the largest gap (so data crossing the antimeridian stays in one piece; its
//! labels then read past 180).
//!
//! * **`--geo`** reads x as longitude and y as latitude in degrees and maps them to local
//!   kilometres by the equirectangular projection at the mean latitude `φ0` on a sphere of the
//!   mean Earth radius `R = 6371.0088 km` (IUGG): `x = R·cos φ0·λ`, `y = R·φ`. North–south
//!   distances are exact on the sphere; east–west distances at latitude `φ` are off by the factor
//!   `cos φ0 / cos φ`, i.e. by about `tan φ0 · Δφ` (Δφ in radians): 1.7% per degree of latitude
//!   away from `φ0` at 45°, 0.5% at 15°. The sphere itself differs from the WGS 84 ellipsoid by
//!   up to ±0.5% in the north–south scale. For a region a few degrees across (CTD stations) the
//!   shape is true to about a percent; for the whole globe (a week of earthquakes) it is a plate
//!   carrée map, stretched east–west towards the poles. z keeps its unit unless `--z-scale`
//!   converts it (say `--z-scale 0.001` for metres to kilometres).
//! * **Depth down.** A z column whose name starts with `depth`, `pressure` or `press` grows
//!   downwards: its factor is negated (and reported). `--scale` gives every factor explicitly
//!   and turns this off.
//! * **Extreme boxes.** Without `--scale` or `--z-scale`, a box whose longest side is more than
//!   [`ASPECT_LIMIT`] times its shortest is rescaled for the view: x and y keep one common
//!   factor (they usually share a unit, and a map should not be skewed) unless they are
//!   themselves more than [`ASPECT_LIMIT`] apart; z is brought between `1/`[`ASPECT_TARGET`]
//!   of the horizontal extent and the horizontal extent itself. The factors are printed;
//!   `--scale 1,1,1` (or the printed factors) restores or pins them.

use anyhow::{bail, Context};
use clap::Args;
use tetcloud_geom::DVec3;

use crate::mapping::short;

/// A box longer than this many times its shortest side is rescaled for the default view.
pub const ASPECT_LIMIT: f64 = 10.0;
/// A rescaled box is at most this many times longer than wide.
pub const ASPECT_TARGET: f64 = 3.0;
/// A gap in longitude at least this wide (and wider than the one across ±180°) is where a
/// regional data set's longitudes are cut.
pub const LON_GAP_DEGREES: f64 = 60.0;
/// The mean Earth radius, km (IUGG).
pub const EARTH_RADIUS_KM: f64 = 6371.0088;

/// The shape options of `render` and `info`.
#[derive(Args, Debug, Clone, Default)]
pub struct ShapeArgs {
    /// Axis factors `SX,SY,SZ` for the view (`world = data × factor`; negative flips an axis:
    /// `1,1,-1` for depth growing downwards). Turns off the automatic rescaling and the
    /// depth flip. With `--geo` they multiply the kilometres.
    #[arg(long, value_name = "SX,SY,SZ", value_parser = parse_scale, allow_hyphen_values = true)]
    pub scale: Option<[f64; 3]>,
    /// Read x as longitude and y as latitude in degrees, shown in local kilometres
    /// (equirectangular at the mean latitude).
    #[arg(long)]
    pub geo: bool,
    /// Factor for z alone (say 0.001 for metres to kilometres beside `--geo`); turns off the
    /// automatic rescaling.
    #[arg(long, value_name = "FACTOR", allow_hyphen_values = true)]
    pub z_scale: Option<f64>,
}

fn parse_scale(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || {
        format!("expected three non-zero finite factors SX,SY,SZ such as 1,1,-0.01, found {s:?}")
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p.parse::<f64>().map_err(|_| bad())?;
        if !o.is_finite() || *o == 0.0 {
            return Err(bad());
        }
    }
    Ok(out)
}

/// Longitude/latitude to local kilometres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geo {
    /// The lowest longitude of the unwrapped range `[lon0, lon0 + 360)`, degrees.
    pub lon0: f64,
    /// The latitude of the projection (mean), degrees.
    pub lat0: f64,
}

impl Geo {
    /// The projection for these longitude/latitude pairs (degrees).
    ///
    /// # Errors
    /// A latitude outside `[−90, 90]` or a longitude outside `[−360, 360]`.
    pub fn fit(lon_lat: impl Iterator<Item = (f64, f64)> + Clone) -> anyhow::Result<Self> {
        let (mut lat_sum, mut n) = (0.0, 0usize);
        let mut lons = Vec::new();
        for (lon, lat) in lon_lat {
            if !(-90.0..=90.0).contains(&lat) {
                bail!("--geo: the latitude (y) {lat} is outside -90..90 degrees");
            }
            if !(-360.0..=360.0).contains(&lon) {
                bail!("--geo: the longitude (x) {lon} is outside -360..360 degrees");
            }
            lons.push((lon + 180.0).rem_euclid(360.0) - 180.0);
            lat_sum += lat;
            n += 1;
        }
        if n == 0 {
            bail!("--geo: no points");
        }
        lons.sort_by(f64::total_cmp);
        let wrap_gap = lons[0] + 360.0 - lons[lons.len() - 1];
        let (gap, after) = lons
            .windows(2)
            .map(|w| (w[1] - w[0], w[1]))
            .fold((0.0, -180.0), |a, b| if b.0 > a.0 { b } else { a });
        let lon0 = if gap >= LON_GAP_DEGREES && gap > wrap_gap {
            after
        } else {
            -180.0
        };
        Ok(Self {
            lon0,
            lat0: lat_sum / n as f64,
        })
    }

    /// Kilometres per degree of longitude and latitude.
    #[must_use]
    pub fn km_per_degree(&self) -> [f64; 2] {
        let k = EARTH_RADIUS_KM * std::f64::consts::PI / 180.0;
        [k * self.lat0.to_radians().cos(), k]
    }

    /// `lon` in `[lon0, lon0 + 360)`.
    #[must_use]
    pub fn unwrap_lon(&self, lon: f64) -> f64 {
        self.lon0 + (lon - self.lon0).rem_euclid(360.0)
    }
}

/// How data coordinates become world coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// `world = data' × factors` (`data'`: longitudes unwrapped under `--geo`).
    pub factors: DVec3,
    /// The projection, under `--geo`.
    pub geo: Option<Geo>,
    /// What was decided, one line each, for the user.
    pub report: Vec<String>,
    /// Whether the factors were rescaled automatically (for the suggested command line).
    pub rescaled: bool,
}

impl Shape {
    /// The data coordinates as the axes label them (longitudes unwrapped).
    #[must_use]
    pub fn data_coords(&self, p: DVec3) -> DVec3 {
        match self.geo {
            Some(g) => DVec3::new(g.unwrap_lon(p.x), p.y, p.z),
            None => p,
        }
    }

    /// World coordinates of a data point.
    #[must_use]
    pub fn to_world(&self, p: DVec3) -> DVec3 {
        self.data_coords(p) * self.factors
    }

    /// The factors as `--scale` takes them, in data units (km per degree included).
    #[must_use]
    pub fn scale_arg(&self) -> String {
        let f = self.factors;
        let g = self.geo.map_or([1.0, 1.0], |g| g.km_per_degree());
        format!("{},{},{}", short(f.x / g[0]), short(f.y / g[1]), short(f.z))
    }
}

/// Whether a z column of this name grows downwards.
#[must_use]
pub fn grows_downwards(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    ["depth", "pressure", "press"]
        .iter()
        .any(|p| n.starts_with(p))
}

/// Decides the shape of `points` (data coordinates) with column names `names`.
///
/// # Errors
/// Bad `--geo` coordinates, or a zero factor.
pub fn decide(points: &[DVec3], names: [&str; 3], args: &ShapeArgs) -> anyhow::Result<Shape> {
    let mut report = Vec::new();
    let geo = if args.geo {
        let g = Geo::fit(points.iter().map(|p| (p.x, p.y)))?;
        let [kx, ky] = g.km_per_degree();
        report.push(format!(
            "--geo: x ({}) and y ({}) in degrees shown as km: equirectangular at latitude {:.3}°, {} km per degree of longitude, {} of latitude",
            names[0], names[1], g.lat0, short(kx), short(ky)
        ));
        Some(g)
    } else {
        None
    };
    let base = geo.map_or(DVec3::ONE, |g| {
        let [kx, ky] = g.km_per_degree();
        DVec3::new(kx, ky, 1.0)
    });
    if let Some(s) = args.scale {
        let factors = base * DVec3::from_array(s);
        return Ok(Shape {
            factors,
            geo,
            report,
            rescaled: false,
        });
    }
    let mut factors = base;
    if let Some(z) = args.z_scale {
        if !z.is_finite() || z == 0.0 {
            bail!("--z-scale: expected a non-zero finite factor, found {z}");
        }
        factors.z *= z;
    }
    if grows_downwards(names[2]) {
        factors.z = -factors.z;
        report.push(format!(
            "z ({}) grows downwards: shown flipped (--scale to set every factor)",
            names[2]
        ));
    }
    let mut shape = Shape {
        factors,
        geo,
        report,
        rescaled: false,
    };
    if args.z_scale.is_none() {
        rescale_extreme(points, names, &mut shape);
    }
    Ok(shape)
}

/// The world box's extents of `points` under `shape`.
fn extents(points: &[DVec3], shape: &Shape) -> DVec3 {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &p in points {
        let w = shape.to_world(p);
        lo = lo.min(w);
        hi = hi.max(w);
    }
    (hi - lo).max(DVec3::ZERO)
}

/// The automatic rescaling of the module doc.
fn rescale_extreme(points: &[DVec3], names: [&str; 3], shape: &mut Shape) {
    let e = extents(points, shape);
    let (longest, shortest) = (e.max_element(), e.min_element());
    if !(shortest > 0.0 && longest.is_finite()) || longest <= ASPECT_LIMIT * shortest {
        return;
    }
    let mut k = DVec3::ONE;
    // x and y: one factor unless they are themselves far apart.
    let h = e.x.max(e.y);
    if e.x < h / ASPECT_LIMIT {
        k.x = h / ASPECT_TARGET / e.x;
    }
    if e.y < h / ASPECT_LIMIT {
        k.y = h / ASPECT_TARGET / e.y;
    }
    let z_target = e.z.clamp(h / ASPECT_TARGET, h);
    k.z = z_target / e.z;
    if k == DVec3::ONE {
        return;
    }
    let f = |v: DVec3| format!("{} × {} × {}", short(v.x), short(v.y), short(v.z));
    shape.factors *= k;
    shape.rescaled = true;
    shape.report.push(format!(
        "shape: the box ({}, {}, {}) is {} ({:.0}:1); the view rescales x by {}, y by {}, z by {} to {} (--scale {} pins these, --scale {} keeps true proportions)",
        names[0],
        names[1],
        names[2],
        f(e),
        longest / shortest,
        short(k.x),
        short(k.y),
        short(k.z),
        f(e * k),
        shape.scale_arg(),
        if shape.factors.z < 0.0 { "1,1,-1" } else { "1,1,1" },
    ));
}

/// Applies `shape` to the points, in place.
pub fn apply(points: &mut [DVec3], shape: &Shape) {
    for p in points {
        *p = shape.to_world(*p);
    }
}

/// The x, y, z names: the loader's, else the asked-for names, else `x`, `y`, `z`.
#[must_use]
pub fn axis_names(found: &[Option<String>; 3], asked: [&Option<String>; 3]) -> [String; 3] {
    std::array::from_fn(|k| {
        found[k]
            .clone()
            .or_else(|| asked[k].clone())
            .unwrap_or_else(|| ["x", "y", "z"][k].to_string())
    })
}

/// `decide` with a context naming the input.
///
/// # Errors
/// As [`decide`].
pub fn decide_for(
    path: &std::path::Path,
    points: &[DVec3],
    names: &[String; 3],
    args: &ShapeArgs,
) -> anyhow::Result<Shape> {
    decide(points, [&names[0], &names[1], &names[2]], args)
        .with_context(|| format!("cannot shape {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: [&str; 3] = ["x", "y", "z"];

    #[test]
    fn geo_degrees_become_kilometres() {
        // Two points one degree of longitude apart on the equator: 2πR/360 km.
        let pts = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 5.0)];
        let args = ShapeArgs {
            geo: true,
            ..ShapeArgs::default()
        };
        let s = decide(&pts, NAMES, &args).unwrap();
        let d = s.to_world(pts[1]) - s.to_world(pts[0]);
        assert!((d.x - 111.195_08).abs() < 1e-4, "{d}");
        assert_eq!(d.z, 5.0);
        // At 60° north a degree of longitude is half as long; latitude is not.
        let pts = [DVec3::new(10.0, 60.0, 0.0), DVec3::new(11.0, 60.0, 1.0)];
        let s = decide(&pts, NAMES, &args).unwrap();
        let d = s.to_world(pts[1]) - s.to_world(pts[0]);
        assert!((d.x - 111.195_08 / 2.0).abs() < 1e-4, "{d}");
        assert!((s.factors.y - 111.195_08).abs() < 1e-4);
        // Across the antimeridian the points stay one degree apart.
        let pts = [DVec3::new(179.5, 0.0, 0.0), DVec3::new(-179.5, 0.0, 1.0)];
        let s = decide(&pts, NAMES, &args).unwrap();
        let d = s.to_world(pts[1]) - s.to_world(pts[0]);
        assert!((d.x.abs() - 111.195_08).abs() < 1e-3, "{d}");
        // Bad latitudes are named.
        let e = decide(&[DVec3::new(0.0, 95.0, 0.0)], NAMES, &args).unwrap_err();
        assert!(e.to_string().contains("latitude"), "{e}");
    }

    #[test]
    fn extreme_boxes_are_rescaled_and_depth_points_down() {
        // Casts: 2 × 1 degrees, 1000 dbar deep.
        let pts = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(2.0, 1.0, 1000.0)];
        let s = decide(&pts, ["lon", "lat", "pressure_dbar"], &ShapeArgs::default()).unwrap();
        assert!(s.rescaled);
        assert_eq!((s.factors.x, s.factors.y), (1.0, 1.0));
        assert!((s.factors.z + 2.0 / 1000.0).abs() < 1e-15, "{}", s.factors);
        assert!(s.report.iter().any(|l| l.contains("downwards")));
        // Explicit factors win, and are all that happens.
        let args = ShapeArgs {
            scale: Some([1.0, 1.0, 1.0]),
            ..ShapeArgs::default()
        };
        let s = decide(&pts, ["lon", "lat", "pressure_dbar"], &args).unwrap();
        assert_eq!(s.factors, DVec3::ONE);
        assert!(s.report.is_empty());
        // An ordinary box is left alone.
        let pts = [DVec3::ZERO, DVec3::new(3.0, 2.0, 1.0)];
        let s = decide(&pts, NAMES, &ShapeArgs::default()).unwrap();
        assert_eq!(s.factors, DVec3::ONE);
        // A thin horizontal pair: the short side is stretched on its own.
        let pts = [DVec3::ZERO, DVec3::new(100.0, 1.0, 50.0)];
        let s = decide(&pts, NAMES, &ShapeArgs::default()).unwrap();
        assert!((s.factors.y - 100.0 / 3.0).abs() < 1e-12 && s.factors.z == 1.0);
    }

    #[test]
    fn scale_arguments_are_checked() {
        assert_eq!(parse_scale("1, 2,-0.5"), Ok([1.0, 2.0, -0.5]));
        assert!(parse_scale("1,2").is_err());
        assert!(parse_scale("1,0,1").is_err());
        assert!(parse_scale("1,x,1").is_err());
    }
}
