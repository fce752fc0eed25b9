//! Scene files (TOML, DESIGN.md "Scene file and CLI") and the defaults used without one.
//!
//! Parsing is two steps: `serde` + `toml` read the file into plain structs that refuse unknown
//! keys (so a typo is an error naming the key, with line and column), then [`SceneFile::resolve`]
//! checks every value and turns it into the renderer's types or into the plain specs below
//! ([`ContourSpec`], [`LightSpec`], [`ClipSpec`]), with errors naming the key (`contour[0].ka`,
//! counting from 0) and what was expected. Every key either takes effect or is an error.
//! Missing sections fall back to defaults computed from the data: a camera framing the
//! bounding box and a transfer function built from the value distribution.
//!
//! Rules beyond DESIGN.md's format:
//!
//! * `[cloud] mode` is `"constant"` or `"mixture"`. A band's `color_hi` (the colour at `f_hi`)
//!   only exists in mixture mode, so a band with `color_hi` implies `mode = "mixture"` when
//!   `mode` is not given, and is an error with `mode = "constant"`. Without bands, `mode`
//!   picks the default transfer function's colouring (constant: each band the mean of its
//!   ends' colours; without `mode`: [`DEFAULT_COLOR_MODE`]).
//! * Band ranges must be finite and narrower than the largest `f64` (`hi − lo` finite).
//! * `[[contour]]`: `value` and `color` are required; `opacity` (in `[0, 1]`) and `glass`
//!   (`κ ≥ 0`) exclude each other, and a contour with neither is opaque (`opacity = 1`);
//!   `ka`, `kd`, `ks` (≥ 0) and `shininess` (> 0) default to [`ContourSpec::DEFAULT_KA`] and
//!   its siblings (DESIGN.md's example). A value outside the data's range is a warning
//!   ([`Scene::warnings`]): that surface would not appear. Two contours at one value are an
//!   error (the renderer has no order for them along a ray).
//! * `[[light]]`: `direction` (finite, non-zero; where the light travels) is required, `color`
//!   defaults to white. `[[clip]]`: `point` and `normal` (finite, non-zero) are required, `cap`
//!   defaults to `false`. Directions and normals are stored normalized. At most
//!   [`MAX_CLIPS`] clip planes (the renderer's limit).
//! * `[camera] samples = N`: N×N sub-pixel samples, an integer from 1 to [`MAX_SAMPLES`];
//!   default 1.
//! * `[cloud] map` is `"linear"`, `"log"` or `"symlog"` ([`crate::mapping`]): how values are
//!   mapped before rendering; without it the mapping is chosen from the data. Band ranges and
//!   contour values stay in data units and are mapped with the values, so a log-mapped band's
//!   colour and density are linear in `log10` of the value.
//! * Without bands, the transfer function is [`crate::defaults::default_transfer`] of the
//!   mapped values.
//! * `[cloud] label` is the legend's title (default: the value column's name, or `DTFE
//!   density`): one line, not blank, at most [`MAX_LABEL_CHARS`] characters. The Python
//!   package, which draws no annotations, checks it and draws nothing with it.

use std::path::Path;

use anyhow::{bail, Context};
use serde::Deserialize;
use tetcloud_geom::DVec3;
use tetcloud_render::surfaces::MAX_CLIPS;
use tetcloud_render::{Background, Band, Camera, ColorMode, Projection, TransferFunction};

use crate::defaults::{band_message, default_transfer};
use crate::mapping::{MapName, ValueMap};

/// The largest `samples` (per axis): 16² = 256 rays per pixel.
pub const MAX_SAMPLES: u32 = 16;

/// The longest `[cloud] label` (characters); the legend cuts a long title to its width.
pub const MAX_LABEL_CHARS: usize = 200;

/// Image width when the scene gives none.
pub const DEFAULT_WIDTH: u32 = 512;

/// The colour mode of the default transfer function when `[cloud] mode` is not given:
/// constant colours, whose integral is exact (the mixture option, the paper's approximation,
/// is off by up to 0.017 in linear RGBA against an exact sampler on coarse data) and which
/// take the depth runs (on a 1M-tet mesh with four bands: 148 instructions per fragment
/// against 136 with one band; the mixture option takes 249). The picture is hardly
/// different (README).
pub const DEFAULT_COLOR_MODE: ColorMode = ColorMode::Constant;

/// The file as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `[camera]`.
    pub camera: Option<CameraSection>,
    /// `[cloud]`.
    pub cloud: Option<CloudSection>,
    /// `[[contour]]`.
    pub contour: Option<Vec<ContourSection>>,
    /// `[[light]]`.
    pub light: Option<Vec<LightSection>>,
    /// `[[clip]]`.
    pub clip: Option<Vec<ClipSection>>,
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
    /// Sub-pixel samples per axis (signed, so a negative number gets this module's message).
    pub samples: Option<i64>,
}

/// `[cloud]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CloudSection {
    /// Density scale per world unit.
    pub density_scale: Option<f64>,
    /// `"constant"` or `"mixture"`.
    pub mode: Option<ModeName>,
    /// `"linear"`, `"log"` or `"symlog"`.
    pub map: Option<MapName>,
    /// The value's name on the legend (default: the value column's name).
    pub label: Option<String>,
    /// `[[cloud.band]]`.
    pub band: Option<Vec<BandSection>>,
}

/// Colour mode names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeName {
    /// Constant colour per band.
    Constant,
    /// Colour interpolated across a band.
    Mixture,
}

impl From<ModeName> for ColorMode {
    fn from(m: ModeName) -> Self {
        match m {
            ModeName::Constant => ColorMode::Constant,
            ModeName::Mixture => ColorMode::Mixture,
        }
    }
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

/// `[[contour]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContourSection {
    /// The isovalue.
    pub value: f64,
    /// Linear RGB.
    pub color: [f64; 3],
    /// Constant opacity in `[0, 1]`.
    pub opacity: Option<f64>,
    /// Glass absorption `κ ≥ 0`.
    pub glass: Option<f64>,
    /// Ambient coefficient.
    pub ka: Option<f64>,
    /// Diffuse coefficient.
    pub kd: Option<f64>,
    /// Specular coefficient.
    pub ks: Option<f64>,
    /// Specular exponent.
    pub shininess: Option<f64>,
}

/// `[[light]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSection {
    /// The direction the light travels.
    pub direction: [f64; 3],
    /// Linear RGB.
    pub color: Option<[f64; 3]>,
}

/// `[[clip]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClipSection {
    /// A point on the plane.
    pub point: [f64; 3],
    /// The kept side: `(x − point)·normal ≥ 0`.
    pub normal: [f64; 3],
    /// Paint the cut face.
    pub cap: Option<bool>,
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

/// How the default camera frames the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// The box's corners stay inside the view shrunk by this factor (`1.06`: a 6% margin).
    pub margin: f64,
    /// The fraction of the image's width kept free on the right (for a legend), `0..0.5`.
    pub reserve_right: f64,
    /// The fraction kept free on the left (for axis labels), `0..0.5`.
    pub reserve_left: f64,
}

impl Default for Framing {
    fn default() -> Self {
        Self {
            margin: 1.06,
            reserve_right: 0.0,
            reserve_left: 0.0,
        }
    }
}

/// What the data-dependent defaults depend on besides the [`DataSummary`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Defaults<'a> {
    /// How values are mapped for the renderer.
    pub map: ValueMap,
    /// How the default camera frames the data.
    pub framing: Framing,
    /// Per-value weights for the default transfer function's quantiles (the volume each
    /// vertex stands for); `None`: equal weights.
    pub weights: Option<&'a [f64]>,
}

/// How a contour surface lets light through (DESIGN.md "Contour surfaces").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceKind {
    /// Constant opacity `α` in `[0, 1]`: `T = 1 − α`.
    Opacity(f64),
    /// Glass with absorption `κ ≥ 0`: `T = exp(−κ/|V·N|)`.
    Glass(f64),
}

/// A validated `[[contour]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContourSpec {
    /// The isovalue.
    pub value: f64,
    /// Linear RGB, finite and non-negative.
    pub color: [f64; 3],
    /// Opacity or glass.
    pub surface: SurfaceKind,
    /// Ambient coefficient, ≥ 0.
    pub ka: f64,
    /// Diffuse coefficient, ≥ 0.
    pub kd: f64,
    /// Specular coefficient, ≥ 0.
    pub ks: f64,
    /// Specular exponent, > 0.
    pub shininess: f64,
}

impl ContourSpec {
    /// `ka` when not given.
    pub const DEFAULT_KA: f64 = 0.1;
    /// `kd` when not given.
    pub const DEFAULT_KD: f64 = 0.7;
    /// `ks` when not given.
    pub const DEFAULT_KS: f64 = 0.4;
    /// `shininess` when not given.
    pub const DEFAULT_SHININESS: f64 = 40.0;
}

/// A validated `[[light]]`: a light at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSpec {
    /// The unit direction the light travels (`L = −direction` points to the light).
    pub direction: DVec3,
    /// Linear RGB, finite and non-negative.
    pub color: [f64; 3],
}

/// A validated `[[clip]]`: the half-space `(x − point)·normal ≥ 0` is kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipSpec {
    /// A point on the plane.
    pub point: DVec3,
    /// Unit normal towards the kept side.
    pub normal: DVec3,
    /// Whether the cut face is painted opaque with the colour of `f` there.
    pub cap: bool,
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
    /// Contour surfaces, in file order.
    pub contours: Vec<ContourSpec>,
    /// Lights at infinity, in file order.
    pub lights: Vec<LightSpec>,
    /// Clip planes, in file order.
    pub clips: Vec<ClipSpec>,
    /// Sub-pixel samples per axis (1 to [`MAX_SAMPLES`]).
    pub samples: u32,
    /// `[cloud] label`: the legend's title instead of the value column's name.
    pub label: Option<String>,
    /// Things that are valid but probably not what was meant (e.g. a contour value outside
    /// the data's range), one sentence each, for the caller to print.
    pub warnings: Vec<String>,
}

/// Reads and parses a scene file.
///
/// # Errors
/// When the file cannot be read or is not a valid scene (unknown key, wrong type).
pub fn load(path: &Path) -> anyhow::Result<SceneFile> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read scene file {}", path.display()))?;
    parse(&text).with_context(|| format!("in scene file {}", path.display()))
}

/// Parses scene text.
///
/// # Errors
/// The TOML error, naming the key, line and column.
pub fn parse(text: &str) -> anyhow::Result<SceneFile> {
    Ok(toml::from_str(text)?)
}

fn vec3(v: [f64; 3]) -> DVec3 {
    DVec3::from_array(v)
}

/// `c` if it is three finite non-negative numbers.
fn color3(key: &str, c: [f64; 3]) -> anyhow::Result<[f64; 3]> {
    if c.iter().any(|x| !x.is_finite() || *x < 0.0) {
        bail!("{key}: expected three finite non-negative numbers, found {c:?}");
    }
    Ok(c)
}

/// `x` if it is finite and at least 0.
fn non_negative(key: &str, x: f64) -> anyhow::Result<f64> {
    if !(x.is_finite() && x >= 0.0) {
        bail!("{key}: expected a finite number ≥ 0, found {x:?}");
    }
    Ok(x)
}

/// `v` normalized, if it is finite and not zero.
fn direction(key: &str, v: [f64; 3]) -> anyhow::Result<DVec3> {
    match vec3(v).try_normalize() {
        Some(d) if vec3(v).is_finite() => Ok(d),
        _ => bail!("{key}: expected a finite non-zero vector, found {v:?}"),
    }
}

fn point3(key: &str, v: [f64; 3]) -> anyhow::Result<DVec3> {
    if !vec3(v).is_finite() {
        bail!("{key}: expected three finite numbers, found {v:?}");
    }
    Ok(vec3(v))
}

impl SceneFile {
    /// The image size in pixels: `[camera] width` (default [`DEFAULT_WIDTH`]) and `height`
    /// (default: the width). Known before the data is loaded.
    #[must_use]
    pub fn image_size(&self) -> (u32, u32) {
        let cam = self.camera.as_ref();
        let width = cam.and_then(|c| c.width).unwrap_or(DEFAULT_WIDTH);
        (width, cam.and_then(|c| c.height).unwrap_or(width))
    }

    /// [`SceneFile::image_size`], checked: 1 to 65536 pixels each way (the camera's limit).
    ///
    /// # Errors
    /// A sentence naming `camera.width` / `camera.height` and the size found.
    pub fn checked_image_size(&self) -> anyhow::Result<(u32, u32)> {
        let (w, h) = self.image_size();
        if !(1..=65536).contains(&w) || !(1..=65536).contains(&h) {
            bail!("camera.width, camera.height: expected 1 to 65536 pixels each, found {w}x{h}");
        }
        Ok((w, h))
    }

    /// `[camera] samples`, checked: 1 when not given.
    ///
    /// # Errors
    /// When it is not an integer from 1 to [`MAX_SAMPLES`].
    pub fn samples(&self) -> anyhow::Result<u32> {
        match self.camera.as_ref().and_then(|c| c.samples) {
            None => Ok(1),
            Some(n) => check_samples(n).map_err(|e| anyhow::anyhow!("camera.samples: {e}")),
        }
    }

    /// Checks every value that does not depend on the data (all but the camera's framing
    /// and the default transfer function), so that a mistake is reported before the slow
    /// steps; [`SceneFile::resolve`] checks them again along with the rest.
    ///
    /// # Errors
    /// The first invalid value, naming its key and what was expected.
    pub fn check(&self) -> anyhow::Result<()> {
        if self.cloud.as_ref().is_some_and(|c| c.band.is_some()) {
            self.resolve_transfer(
                &DataSummary {
                    lo: DVec3::ZERO,
                    hi: DVec3::ONE,
                    values: &[],
                },
                &Defaults::default(),
            )?;
        }
        self.resolve_background()?;
        self.resolve_surfaces()?;
        self.samples()?;
        self.label()?;
        self.checked_image_size()?;
        Ok(())
    }

    /// `[cloud] map`, if given.
    #[must_use]
    pub fn map_name(&self) -> Option<MapName> {
        self.cloud.as_ref().and_then(|c| c.map)
    }

    /// Checks the values and fills in defaults from the data, with linear values and the
    /// default framing.
    ///
    /// # Errors
    /// The first invalid value, naming its key and what was expected.
    pub fn resolve(&self, data: &DataSummary<'_>) -> anyhow::Result<Scene> {
        self.resolve_with(data, &Defaults::default())
    }

    /// [`SceneFile::resolve`] with values mapped by `defaults.map` (band ranges are mapped
    /// too; the data's values stay in data units), the default camera framed by
    /// `defaults.framing` and the default bands' quantiles weighted by `defaults.weights`.
    ///
    /// # Errors
    /// The first invalid value, naming its key and what was expected.
    pub fn resolve_with(
        &self,
        data: &DataSummary<'_>,
        defaults: &Defaults<'_>,
    ) -> anyhow::Result<Scene> {
        let camera = self.resolve_camera(data, &defaults.framing)?;
        let transfer = self.resolve_transfer(data, defaults)?;
        let background = self.resolve_background()?;
        let (contours, lights, clips) = self.resolve_surfaces()?;
        let samples = self.samples()?;
        let label = self.label()?.map(str::to_owned);
        let mut warnings = Vec::new();
        let (min, max) = data
            .values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        for (k, c) in contours.iter().enumerate() {
            if min <= max && !(min..=max).contains(&c.value) {
                warnings.push(format!(
                    "contour[{k}].value = {:?} is outside the data's values [{min:?}, {max:?}]: that surface will not appear",
                    c.value
                ));
            }
        }
        Ok(Scene {
            camera,
            transfer,
            background,
            contours,
            lights,
            clips,
            samples,
            label,
            warnings,
        })
    }

    /// `[cloud] label`, checked: not blank, no control characters, at most
    /// [`MAX_LABEL_CHARS`] characters.
    ///
    /// # Errors
    /// A blank label, a control character (named by its position) or a label too long.
    pub fn label(&self) -> anyhow::Result<Option<&str>> {
        let Some(label) = self.cloud.as_ref().and_then(|c| c.label.as_deref()) else {
            return Ok(None);
        };
        if label.trim().is_empty() {
            bail!("cloud.label must not be blank");
        }
        if let Some((k, c)) = label.chars().enumerate().find(|(_, c)| c.is_control()) {
            bail!("cloud.label has a control character {c:?} at character {k}: the legend draws one line");
        }
        let n = label.chars().count();
        if n > MAX_LABEL_CHARS {
            bail!("cloud.label has {n} characters, at most {MAX_LABEL_CHARS}");
        }
        Ok(Some(label))
    }

    /// Contours, lights and clip planes, checked.
    fn resolve_surfaces(
        &self,
    ) -> anyhow::Result<(Vec<ContourSpec>, Vec<LightSpec>, Vec<ClipSpec>)> {
        let contours = self
            .contour
            .iter()
            .flatten()
            .enumerate()
            .map(|(k, c)| resolve_contour(k, c))
            .collect::<anyhow::Result<Vec<_>>>()?;
        check_distinct_values(&contours)?;
        let lights = self
            .light
            .iter()
            .flatten()
            .enumerate()
            .map(|(k, l)| {
                Ok(LightSpec {
                    direction: direction(&format!("light[{k}].direction"), l.direction)?,
                    color: color3(&format!("light[{k}].color"), l.color.unwrap_or([1.0; 3]))?,
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        let clips = self
            .clip
            .iter()
            .flatten()
            .enumerate()
            .map(|(k, c)| {
                Ok(ClipSpec {
                    point: point3(&format!("clip[{k}].point"), c.point)?,
                    normal: direction(&format!("clip[{k}].normal"), c.normal)?,
                    cap: c.cap.unwrap_or(false),
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        if clips.len() > MAX_CLIPS {
            bail!(
                "clip: {} planes given; at most {MAX_CLIPS} are supported",
                clips.len()
            );
        }
        Ok((contours, lights, clips))
    }

    /// The camera alone, framed by `framing` when the scene gives no eye.
    ///
    /// # Errors
    /// The first invalid camera value, naming its key.
    pub fn resolve_camera(
        &self,
        data: &DataSummary<'_>,
        framing: &Framing,
    ) -> anyhow::Result<Camera> {
        let cam = self.camera.as_ref();
        let get = |f: fn(&CameraSection) -> Option<[f64; 3]>| cam.and_then(f).map(vec3);
        let (centre, radius) = (
            (data.lo + data.hi) * 0.5,
            ((data.hi - data.lo).length() * 0.5).max(1e-12),
        );
        let given_target = get(|c| c.target);
        let target = given_target.unwrap_or(centre);
        let up = get(|c| c.up).unwrap_or(DVec3::Z);
        let projection = match (cam.and_then(|c| c.fov_y), cam.and_then(|c| c.ortho_height)) {
            (Some(_), Some(_)) => bail!(
                "camera: give either fov_y (perspective) or ortho_height (orthographic), not both"
            ),
            (None, Some(h)) => Projection::Orthographic { height: h },
            (f, None) => Projection::Perspective {
                fov_y_degrees: f.unwrap_or(30.0),
            },
        };
        let (width, height) = self.checked_image_size()?;
        let (eye, target) = match get(|c| c.eye) {
            Some(eye) => (eye, target),
            None => {
                // A three-quarter view from the front, slightly above, just far enough that
                // the bounding box's corners fit the view with the margin (the bounding sphere
                // framed flat data loosely); shifted sideways to keep `reserve_right` free
                // when the target is not given.
                let dir = DVec3::new(0.35, -1.0, 0.55).normalize();
                let reserve = if given_target.is_some() {
                    [0.0, 0.0]
                } else {
                    [
                        framing.reserve_left.clamp(0.0, 0.45),
                        framing.reserve_right.clamp(0.0, 0.45),
                    ]
                };
                match projection {
                    Projection::Perspective { fov_y_degrees } => {
                        let view = View {
                            dir,
                            up,
                            tan_half: (fov_y_degrees.to_radians() / 2.0).tan(),
                            aspect: f64::from(width) / f64::from(height),
                            margin: framing.margin.max(1.0),
                            reserve,
                        };
                        let (distance, shift) = framing_distance(data, target, &view);
                        let t = target + shift;
                        (t + dir * distance, t)
                    }
                    Projection::Orthographic { .. } => (target + dir * 4.0 * radius, target),
                }
            }
        };
        Camera::new(eye, target, up, projection, width, height).context("camera: invalid settings")
    }

    fn resolve_transfer(
        &self,
        data: &DataSummary<'_>,
        defaults: &Defaults<'_>,
    ) -> anyhow::Result<TransferFunction> {
        let map = &defaults.map;
        let cloud = self.cloud.as_ref();
        let scale = match cloud.and_then(|c| c.density_scale) {
            Some(s) => Some(non_negative("cloud.density_scale", s)?),
            None => None,
        };
        let mode = cloud.and_then(|c| c.mode);
        let Some(bands) = cloud.and_then(|c| c.band.as_ref()) else {
            return default_transfer(
                &map.apply(data.values),
                defaults.weights,
                matches!(map, ValueMap::SymLog { .. }),
                (data.hi - data.lo).length(),
                scale,
                mode.map_or(DEFAULT_COLOR_MODE, Into::into),
            );
        };
        let mut with_hi = None;
        let mut out = Vec::with_capacity(bands.len());
        for (k, b) in bands.iter().enumerate() {
            out.push(map_band(k, resolve_band(k, b)?, map)?);
            if b.color_hi.is_some() && with_hi.is_none() {
                with_hi = Some(k);
            }
        }
        let mode = match (mode, with_hi) {
            (Some(ModeName::Constant), Some(k)) => bail!(
                "cloud.band[{k}].color_hi: a colour at f_hi needs mode = \"mixture\", but cloud.mode is \"constant\" (remove color_hi or the mode)"
            ),
            (Some(m), _) => m.into(),
            // color_hi asks for colour varying across the band: the mixture option.
            (None, Some(_)) => ColorMode::Mixture,
            (None, None) => ColorMode::Constant,
        };
        TransferFunction::new(out, scale.unwrap_or(1.0), mode)
            .map_err(|e| anyhow::anyhow!(band_message(&e)))
    }

    fn resolve_background(&self) -> anyhow::Result<Background> {
        Ok(match self.background.as_ref() {
            None => Background::Color([0.0; 3]),
            Some(BackgroundSection {
                color: Some(_),
                checker: Some(_),
            }) => bail!("background: give either color or checker, not both"),
            Some(BackgroundSection {
                checker: Some(0), ..
            }) => bail!("background.checker: expected a square size of at least 1 pixel, found 0"),
            Some(BackgroundSection {
                checker: Some(s), ..
            }) => Background::Checker { size: *s },
            Some(BackgroundSection { color, .. }) => {
                Background::Color(color3("background.color", color.unwrap_or([0.0; 3]))?)
            }
        })
    }
}

/// `n` as a sample count, if it is from 1 to [`MAX_SAMPLES`].
///
/// # Errors
/// A sentence saying what was expected.
pub fn check_samples(n: i64) -> Result<u32, String> {
    match u32::try_from(n) {
        Ok(s) if (1..=MAX_SAMPLES).contains(&s) => Ok(s),
        _ => Err(format!(
            "expected an integer from 1 to {MAX_SAMPLES} (samples per pixel axis), found {n}"
        )),
    }
}

fn resolve_band(k: usize, b: &BandSection) -> anyhow::Result<Band> {
    let key = |what: &str| format!("cloud.band[{k}].{what}");
    let [lo, hi] = b.range;
    if !(lo.is_finite() && hi.is_finite()) {
        bail!(
            "{}: expected two finite numbers, found {:?}",
            key("range"),
            b.range
        );
    }
    if lo >= hi {
        bail!(
            "{}: expected [lo, hi] with lo < hi, found [{lo:?}, {hi:?}]",
            key("range")
        );
    }
    if !(hi - lo).is_finite() {
        bail!(
            "{}: [{lo:?}, {hi:?}) is wider than the largest finite number (hi − lo overflows), so the density cannot be interpolated across it; split it into narrower bands",
            key("range")
        );
    }
    let color = color3(&key("color"), b.color)?;
    let color_hi = match b.color_hi {
        Some(c) => Some(color3(&key("color_hi"), c)?),
        None => None,
    };
    for d in b.density {
        non_negative(&key("density"), d)?;
    }
    let sigma = match b.sigma {
        Some(s) => Some(color3(&key("sigma"), s)?),
        None => None,
    };
    Ok(Band {
        range: b.range,
        color,
        color_hi,
        density: b.density,
        sigma,
    })
}

/// Refuses two contours at one value, as the renderer does (their order along a ray would
/// be undefined), but naming the scene's keys. `0.0` and `-0.0` are one value.
fn check_distinct_values(contours: &[ContourSpec]) -> anyhow::Result<()> {
    let mut idx: Vec<usize> = (0..contours.len()).collect();
    idx.sort_by(|&a, &b| {
        contours[a]
            .value
            .total_cmp(&contours[b].value)
            .then(a.cmp(&b))
    });
    for w in idx.windows(2) {
        let (a, b) = (w[0].min(w[1]), w[0].max(w[1]));
        if contours[a].value == contours[b].value {
            bail!(
                "contour[{b}].value: {:?} is also contour[{a}].value; give each contour its own value (two surfaces at one value have no order along a ray)",
                contours[b].value
            );
        }
    }
    Ok(())
}

fn resolve_contour(k: usize, c: &ContourSection) -> anyhow::Result<ContourSpec> {
    let key = |what: &str| format!("contour[{k}].{what}");
    if !c.value.is_finite() {
        bail!(
            "{}: expected a finite number, found {:?}",
            key("value"),
            c.value
        );
    }
    let surface = match (c.opacity, c.glass) {
        (Some(_), Some(_)) => {
            bail!("contour[{k}]: give either opacity (constant) or glass (κ), not both")
        }
        (Some(a), None) => {
            if !(0.0..=1.0).contains(&a) {
                bail!(
                    "{}: expected a number in [0, 1], found {a:?}",
                    key("opacity")
                );
            }
            SurfaceKind::Opacity(a)
        }
        (None, Some(kappa)) => SurfaceKind::Glass(non_negative(&key("glass"), kappa)?),
        (None, None) => SurfaceKind::Opacity(1.0),
    };
    let term =
        |what: &str, x: Option<f64>, default: f64| non_negative(&key(what), x.unwrap_or(default));
    let shininess = c.shininess.unwrap_or(ContourSpec::DEFAULT_SHININESS);
    if !(shininess.is_finite() && shininess > 0.0) {
        bail!(
            "{}: expected a finite number > 0, found {shininess:?}",
            key("shininess")
        );
    }
    Ok(ContourSpec {
        value: c.value,
        color: color3(&key("color"), c.color)?,
        surface,
        ka: term("ka", c.ka, ContourSpec::DEFAULT_KA)?,
        kd: term("kd", c.kd, ContourSpec::DEFAULT_KD)?,
        ks: term("ks", c.ks, ContourSpec::DEFAULT_KS)?,
        shininess,
    })
}

/// A default view direction and the part of the image the data must fit in.
struct View {
    /// From the target towards the eye (unit).
    dir: DVec3,
    up: DVec3,
    /// `tan(fov_y / 2)`.
    tan_half: f64,
    /// Width / height.
    aspect: f64,
    /// The view shrunk by this factor (≥ 1) is what the corners must stay in.
    margin: f64,
    /// The fractions of the width kept free on the left and on the right.
    reserve: [f64; 2],
}

/// The distance from `target` along `dir`, and the sideways shift of eye and target, at
/// which every corner of the data's bounding box is inside the perspective view's part left
/// of the reserved strip, shrunk by the margin; at least far enough that the eye is outside
/// the box's bounding sphere.
///
/// With the eye at `target + shift + dir·d` looking along `f = −dir`, a corner `p` (relative
/// to `target`) sits at the horizontal tangent `u = (p·r − s)/(d + p·f)`; the shift
/// `s = −u_c·d` puts the box centre at the free region's centre `u_c`, and each bound
/// `|u − u_c| ≤ w` is linear in `d`.
fn framing_distance(data: &DataSummary<'_>, target: DVec3, v: &View) -> (f64, DVec3) {
    let forward = -v.dir;
    let right = forward.cross(v.up).normalize_or(DVec3::X);
    let true_up = right.cross(forward);
    let a = v.tan_half * v.aspect;
    // The free region [−a(1 − 2·left), a(1 − 2·right)]: centre and half-width, shrunk by the
    // margin.
    let [free_left, free_right] = v.reserve;
    let u_c = a * (free_left - free_right);
    let w = a * (1.0 - free_left - free_right) / v.margin;
    let tan_y = v.tan_half / v.margin;
    let radius = ((data.hi - data.lo).length() * 0.5).max(1e-12);
    let mut distance = radius * 1.05;
    for k in 0..8 {
        let corner = DVec3::new(
            if k & 1 == 0 { data.lo.x } else { data.hi.x },
            if k & 2 == 0 { data.lo.y } else { data.hi.y },
            if k & 4 == 0 { data.lo.z } else { data.hi.z },
        ) - target;
        // The corner's depth in front of the eye is `distance + corner·forward`.
        let (x, y, depth_offset) = (corner.dot(right), corner.dot(true_up), corner.dot(forward));
        distance = distance
            .max((x - (u_c + w) * depth_offset) / w)
            .max(-(x - (u_c - w) * depth_offset) / w)
            .max(y.abs() / tan_y - depth_offset);
    }
    (distance, right * (-u_c * distance))
}

/// A checked band with its range mapped to the renderer's coordinate.
fn map_band(k: usize, b: Band, map: &ValueMap) -> anyhow::Result<Band> {
    let range = [map.forward(b.range[0]), map.forward(b.range[1])];
    if range[0] >= range[1] {
        bail!(
            "cloud.band[{k}].range: [{:?}, {:?}] is empty on the {} value mapping (a log mapping needs ranges above 0)",
            b.range[0],
            b.range[1],
            map.name().as_str()
        );
    }
    Ok(Band { range, ..b })
}

#[cfg(test)]
#[path = "scene_tests.rs"]
mod tests;
