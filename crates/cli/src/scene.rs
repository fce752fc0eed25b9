//! Scene files (TOML, DESIGN.md "Scene file and CLI") and the defaults used without one.
//!
//! Parsing is two steps: `serde` + `toml` read the file into plain structs that refuse unknown
//! keys (so a typo is an error naming the key, with line and column), then [`SceneFile::resolve`]
//! checks the values and turns strings into the renderer's enums, with errors naming the key
//! and what was expected. Missing sections fall back to defaults computed from the data:
//! a camera framing the bounding box and a transfer function built from the value
//! distribution.

use std::path::Path;

use anyhow::{bail, Context};
use serde::Deserialize;
use tetcloud_geom::DVec3;
use tetcloud_render::{
    Background, Band, Camera, ColorMode, Projection, TransferError, TransferFunction,
};

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[camera]`.
    pub camera: Option<CameraSection>,
    /// `[cloud]`.
    pub cloud: Option<CloudSection>,
    /// `[[contour]]` (parsed for forward compatibility; not rendered by this version).
    pub contour: Option<Vec<toml::Table>>,
    /// `[[light]]` (used by contour shading).
    pub light: Option<Vec<toml::Table>>,
    /// `[background]`.
    pub background: Option<BackgroundSection>,
}

/// `[camera]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSection {
    /// Eye position.
    pub eye: Option<[f64; 3]>,
    /// Look-at point.
    pub target: Option<[f64; 3]>,
    /// Up vector.
    pub up: Option<[f64; 3]>,
    /// Vertical field of view, degrees (perspective).
    pub fov_y: Option<f64>,
    /// View height in world units (orthographic).
    pub ortho_height: Option<f64>,
    /// Image width.
    pub width: Option<u32>,
    /// Image height.
    pub height: Option<u32>,
}

/// `[cloud]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CloudSection {
    /// Density scale per world unit.
    pub density_scale: Option<f64>,
    /// `"constant"` (default) or `"mixture"`.
    pub mode: Option<ModeName>,
    /// `[[cloud.band]]`.
    pub band: Option<Vec<BandSection>>,
}

/// Colour mode names.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeName {
    /// Constant colour per band.
    Constant,
    /// Colour interpolated across a band.
    Mixture,
}

/// `[[cloud.band]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandSection {
    /// `[f_lo, f_hi)`.
    pub range: [f64; 2],
    /// Linear RGB.
    pub color: [f64; 3],
    /// Colour at `f_hi` (mixture mode).
    pub color_hi: Option<[f64; 3]>,
    /// Density at `f_lo` and `f_hi`.
    pub density: [f64; 2],
    /// Per-channel extinction.
    pub sigma: Option<[f64; 3]>,
}

/// `[background]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BackgroundSection {
    /// Linear RGB.
    pub color: Option<[f64; 3]>,
    /// Checkerboard square size in pixels.
    pub checker: Option<u32>,
}

/// What the data looks like, for defaults.
#[derive(Clone, Copy, Debug)]
pub struct DataSummary<'a> {
    /// Bounding box minimum.
    pub lo: DVec3,
    /// Bounding box maximum.
    pub hi: DVec3,
    /// The values.
    pub values: &'a [f64],
}

/// A resolved scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The transfer function.
    pub transfer: TransferFunction,
    /// The PNG background.
    pub background: Background,
    /// Number of `[[contour]]` entries that were ignored.
    pub ignored_contours: usize,
    /// Number of `[[light]]` entries (they only light contours).
    pub ignored_lights: usize,
}

/// Reads and parses a scene file.
pub fn load(path: &Path) -> anyhow::Result<SceneFile> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read scene file {}", path.display()))?;
    parse(&text).with_context(|| format!("in scene file {}", path.display()))
}

/// Parses scene text.
pub fn parse(text: &str) -> anyhow::Result<SceneFile> {
    Ok(toml::from_str(text)?)
}

fn vec3(v: [f64; 3]) -> DVec3 {
    DVec3::from_array(v)
}

impl SceneFile {
    /// Checks the values and fills in defaults from the data.
    pub fn resolve(&self, data: &DataSummary<'_>) -> anyhow::Result<Scene> {
        let cam = self.camera.as_ref();
        let get = |f: fn(&CameraSection) -> Option<[f64; 3]>| cam.and_then(f).map(vec3);
        let (centre, radius) = (
            (data.lo + data.hi) * 0.5,
            ((data.hi - data.lo).length() * 0.5).max(1e-12),
        );
        let target = get(|c| c.target).unwrap_or(centre);
        let up = get(|c| c.up).unwrap_or(DVec3::Z);
        let (fov, ortho) = (cam.and_then(|c| c.fov_y), cam.and_then(|c| c.ortho_height));
        let projection = match (fov, ortho) {
            (Some(_), Some(_)) => bail!(
                "camera: give either fov_y (perspective) or ortho_height (orthographic), not both"
            ),
            (None, Some(h)) => Projection::Orthographic { height: h },
            (f, None) => Projection::Perspective {
                fov_y_degrees: f.unwrap_or(30.0),
            },
        };
        let width = cam.and_then(|c| c.width).unwrap_or(512);
        let height = cam.and_then(|c| c.height).unwrap_or(width);
        let eye = get(|c| c.eye).unwrap_or_else(|| {
            // A three-quarter view from the front, slightly above, just far enough that the
            // bounding box's corners fit the view with a 6% margin (the bounding sphere
            // framed flat data loosely).
            let dir = DVec3::new(0.35, -1.0, 0.55).normalize();
            let distance = match projection {
                Projection::Perspective { fov_y_degrees } => framing_distance(
                    data,
                    target,
                    dir,
                    up,
                    (fov_y_degrees.to_radians() / 2.0).tan(),
                    f64::from(width) / f64::from(height),
                ),
                Projection::Orthographic { .. } => 4.0 * radius,
            };
            target + dir * distance
        });
        let projection = match (projection, ortho) {
            (Projection::Orthographic { .. }, None) | (Projection::Perspective { .. }, _) => {
                projection
            }
            (Projection::Orthographic { height }, Some(_)) => Projection::Orthographic { height },
        };
        let camera = Camera::new(eye, target, up, projection, width, height)
            .context("camera: invalid settings")?;

        let transfer = match self.cloud.as_ref().and_then(|c| c.band.as_ref()) {
            Some(bands) => {
                let cloud = self.cloud.as_ref();
                let bands: Vec<Band> = bands
                    .iter()
                    .map(|b| Band {
                        range: b.range,
                        color: b.color,
                        color_hi: b.color_hi,
                        density: b.density,
                        sigma: b.sigma,
                    })
                    .collect();
                let scale = cloud.and_then(|c| c.density_scale).unwrap_or(1.0);
                let mode = match cloud.and_then(|c| c.mode) {
                    Some(ModeName::Mixture) => ColorMode::Mixture,
                    _ => ColorMode::Constant,
                };
                TransferFunction::new(bands, scale, mode)
                    .map_err(|e| anyhow::anyhow!(band_message(&e)))?
            }
            None => {
                let scale = self.cloud.as_ref().and_then(|c| c.density_scale);
                default_transfer(data, scale)?
            }
        };

        let background = match self.background.as_ref() {
            None => Background::Color([0.0; 3]),
            Some(BackgroundSection {
                color: Some(_),
                checker: Some(_),
            }) => {
                bail!("background: give either color or checker, not both")
            }
            Some(BackgroundSection {
                checker: Some(0), ..
            }) => {
                bail!("background.checker: expected a square size of at least 1 pixel, found 0")
            }
            Some(BackgroundSection {
                checker: Some(s), ..
            }) => Background::Checker { size: *s },
            Some(BackgroundSection { color, .. }) => {
                let c = color.unwrap_or([0.0; 3]);
                if c.iter().any(|x| !x.is_finite() || *x < 0.0) {
                    bail!(
                        "background.color: expected three finite non-negative numbers, found {c:?}"
                    );
                }
                Background::Color(c)
            }
        };
        Ok(Scene {
            camera,
            transfer,
            background,
            ignored_contours: self.contour.as_ref().map_or(0, Vec::len),
            ignored_lights: self.light.as_ref().map_or(0, Vec::len),
        })
    }
}

/// A transfer-function error in the scene file's terms.
fn band_message(e: &TransferError) -> String {
    match e {
        TransferError::NotFinite { band, what } if *what == "density_scale" => {
            let _ = band;
            "cloud.density_scale: expected a finite number".to_string()
        }
        TransferError::NotFinite { band, what } => {
            format!("cloud.band[{band}].{what}: expected finite numbers")
        }
        TransferError::EmptyRange { band, lo, hi } => {
            format!("cloud.band[{band}].range: expected [lo, hi] with lo < hi, found [{lo}, {hi}]")
        }
        TransferError::Overlap { band, lo, prev, prev_hi } => format!(
            "cloud.band[{band}].range: expected bands sorted and not overlapping, but it starts at {lo}, before cloud.band[{prev}] ends at {prev_hi}"
        ),
        TransferError::Negative { what } => format!("{what}: expected non-negative values (cloud.{what})"),
    }
}

/// Quantile of sorted data.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// The distance from `target` along `dir` at which every corner of the data's bounding box
/// is inside a perspective view with half-height `tan_half` (and aspect `aspect`), with a 6%
/// margin; at least far enough that the eye is outside the box's bounding sphere.
fn framing_distance(
    data: &DataSummary<'_>,
    target: DVec3,
    dir: DVec3,
    up: DVec3,
    tan_half: f64,
    aspect: f64,
) -> f64 {
    let forward = -dir;
    let right = forward.cross(up).normalize_or(DVec3::X);
    let true_up = right.cross(forward);
    let (tan_y, tan_x) = (tan_half / 1.06, tan_half * aspect / 1.06);
    let radius = ((data.hi - data.lo).length() * 0.5).max(1e-12);
    let mut distance = radius * 1.05;
    for k in 0..8 {
        let corner = DVec3::new(
            if k & 1 == 0 { data.lo.x } else { data.hi.x },
            if k & 2 == 0 { data.lo.y } else { data.hi.y },
            if k & 4 == 0 { data.lo.z } else { data.hi.z },
        ) - target;
        // The corner's depth in front of the eye is `distance + corner·forward`.
        let depth_offset = corner.dot(forward);
        distance = distance
            .max(corner.dot(right).abs() / tan_x - depth_offset)
            .max(corner.dot(true_up).abs() / tan_y - depth_offset);
    }
    distance
}

/// The default transfer function: a glowing ramp over the upper part of the value
/// distribution (from the median to the maximum), density rising linearly to the maximum,
/// colours from deep red through orange to pale yellow, in mixture mode so colours blend
/// smoothly; the density scale makes a ray through the whole box about 4 optical depths at
/// the densest value.
pub fn default_transfer(
    data: &DataSummary<'_>,
    scale: Option<f64>,
) -> anyhow::Result<TransferFunction> {
    if data.values.is_empty() {
        bail!("no values to build a transfer function from");
    }
    let mut sorted = data.values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let mut lo = quantile(&sorted, 0.5).max(min + 0.05 * (max - min));
    let mut hi = max;
    if hi <= lo {
        // Constant (or nearly constant) data: one band around the value.
        let pad = max.abs().max(1.0) * 1e-6;
        lo = min - pad;
        hi = max + pad;
    }
    let palette = [
        [0.25, 0.02, 0.10],
        [0.75, 0.12, 0.10],
        [1.0, 0.45, 0.08],
        [1.0, 0.78, 0.30],
        [1.0, 0.97, 0.80],
    ];
    let n = palette.len() - 1;
    let hi_edge = hi + (hi - lo) * 1e-9;
    let bands: Vec<Band> = (0..n)
        .map(|k| {
            let a = lo + (hi - lo) * k as f64 / n as f64;
            let b = if k + 1 == n {
                hi_edge
            } else {
                lo + (hi - lo) * (k + 1) as f64 / n as f64
            };
            Band {
                range: [a, b],
                color: palette[k],
                color_hi: Some(palette[k + 1]),
                density: [k as f64 / n as f64, (k + 1) as f64 / n as f64],
                sigma: None,
            }
        })
        .collect();
    let diag = (data.hi - data.lo).length().max(1e-12);
    let scale = scale.unwrap_or(8.0 / diag);
    TransferFunction::new(bands, scale, ColorMode::Mixture)
        .map_err(|e| anyhow::anyhow!(band_message(&e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(values: &[f64]) -> DataSummary<'_> {
        DataSummary {
            lo: DVec3::splat(-1.0),
            hi: DVec3::ONE,
            values,
        }
    }

    #[test]
    fn design_example_parses() {
        let text = r#"
[camera]
eye = [3.0, 2.0, 2.5]
target = [0.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 30.0
width = 500
height = 500

[cloud]
density_scale = 4.0
[[cloud.band]]
range = [0.2, 0.6]
color = [1.0, 0.5, 0.2]
density = [0.0, 1.0]
sigma = [1.0, 1.0, 1.0]

[[contour]]
value = 0.6
color = [0.9, 0.9, 1.0]
opacity = 0.5
ka = 0.1
kd = 0.7
ks = 0.4
shininess = 40.0

[[light]]
direction = [-1.0, -1.0, -2.0]
color = [1.0, 1.0, 1.0]

[background]
color = [0.0, 0.0, 0.0]
"#;
        let s = parse(text).unwrap().resolve(&data(&[0.0, 1.0])).unwrap();
        assert_eq!(s.camera.width(), 500);
        assert_eq!(s.transfer.bands().len(), 1);
        assert_eq!(s.transfer.density_scale(), 4.0);
        assert_eq!(s.ignored_contours, 1);
    }

    #[test]
    fn errors_name_the_key() {
        let e = parse("[camera]\nfov = 30.0\n").unwrap_err();
        assert!(format!("{e:#}").contains("fov"), "{e:#}");
        let e = parse("[camera]\nwidth = \"big\"\n").unwrap_err();
        assert!(format!("{e:#}").contains("width"), "{e:#}");
        let e = parse(
            "[[cloud.band]]\nrange = [0.5, 0.2]\ncolor = [1.0, 1.0, 1.0]\ndensity = [1.0, 1.0]\n",
        )
        .unwrap()
        .resolve(&data(&[0.0]))
        .unwrap_err();
        assert!(format!("{e:#}").contains("cloud.band[0].range"), "{e:#}");
        let e = parse("[camera]\nfov_y = 30.0\northo_height = 2.0\n")
            .unwrap()
            .resolve(&data(&[0.0]))
            .unwrap_err();
        assert!(format!("{e:#}").contains("fov_y"), "{e:#}");
        let e = parse("[cloud]\nmode = \"blend\"\n").unwrap_err();
        assert!(format!("{e:#}").contains("mode"), "{e:#}");
        let e = parse("[background]\nchecker = 0\n")
            .unwrap()
            .resolve(&data(&[0.0]))
            .unwrap_err();
        assert!(format!("{e:#}").contains("background.checker"), "{e:#}");
    }

    #[test]
    fn defaults_frame_the_data() {
        let values: Vec<f64> = (0..100).map(f64::from).collect();
        let s = SceneFile::default().resolve(&data(&values)).unwrap();
        // Every corner of the box projects inside the image, and one of them touches the
        // 6% margin (the framing is tight).
        let cam = &s.camera;
        let (mut inside, mut widest) = (true, 0.0f64);
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { -1.0 } else { 1.0 },
                if k & 2 == 0 { -1.0 } else { 1.0 },
                if k & 4 == 0 { -1.0 } else { 1.0 },
            );
            let [x, y] = cam.camera_to_screen(cam.world_to_camera(c));
            let (nx, ny) = (
                (2.0 * x / f64::from(cam.width()) - 1.0).abs(),
                (2.0 * y / f64::from(cam.height()) - 1.0).abs(),
            );
            inside &= nx < 1.0 && ny < 1.0;
            widest = widest.max(nx).max(ny);
        }
        assert!(inside && (widest - 1.0 / 1.06).abs() < 1e-9, "{widest}");
        assert!(s.transfer.band_index(99.0).is_some());
        assert!(s.transfer.band_index(10.0).is_none());
        let constant = SceneFile::default().resolve(&data(&[2.0; 5])).unwrap();
        assert!(constant.transfer.band_index(2.0).is_some());
    }
}
