//! `tetcloud planar`: planar scattered data — a CSV without a z column, or 3D points that all
//! lie in one plane — as a colour-mapped map with isolines, a legend and axes in data units.
//!
//! The 3D path refuses such data (its points span no volume). Here the points are projected to
//! their plane's 2D frame ([`tetcloud_planar::PlaneFrame`]: a horizontal plane keeps `(x, y)`,
//! see that module for the rule), triangulated in 2D (spade) and interpolated linearly or by
//! natural neighbours. Colours come from the scene file's `[[cloud.band]]`s when it has any
//! (each band's colour as the cloud shows it, `C/σ`, linear across the band in mixture mode),
//! else viridis over the data range; isolines are drawn at the `[[contour]]` values in their
//! colours, else at `--levels`, else at nice values across the range. `[camera] width` and
//! `height` set the image size, `[background] color` the colour outside the data's hull.
//!
//! [`detect`] and [`render_detected`] are the hook for `tetcloud render`, which takes this path
//! when its input is planar.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::{Args, ValueEnum};
use tetcloud_annotate::{annotate, linear_ticks, Annotations, Axes, Legend, LegendBand, Scale};
use tetcloud_geom::DVec3;
use tetcloud_io::PointCloud;
use tetcloud_planar::{
    detect_plane, render_map, ColorBand, ColorMap, Interpolation, IsolineStyle, MapStyle, MapView,
    Margins, PlanarMesh, PlaneFrame,
};
use tetcloud_render::{Background, Camera, ColorMode, Projection, TransferFunction};

use crate::input::{check_output_extension, load_points, InputArgs};
use crate::scene;

/// Interpolation on the command line.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum InterpolationArg {
    /// Barycentric in the Delaunay triangles (C⁰; what the 3D renderer does in tets).
    Linear,
    /// Sibson's natural neighbours (C¹ away from the samples).
    #[default]
    Natural,
}

impl From<InterpolationArg> for Interpolation {
    fn from(a: InterpolationArg) -> Self {
        match a {
            InterpolationArg::Linear => Interpolation::Linear,
            InterpolationArg::Natural => Interpolation::NaturalNeighbor,
        }
    }
}

/// Arguments of `tetcloud planar`.
#[derive(Args, Debug)]
pub struct PlanarArgs {
    /// The input and its columns.
    #[command(flatten)]
    pub input: InputArgs,
    /// Scene file (TOML): `[[cloud.band]]` colours, `[[contour]]` isolines, `[camera] width`
    /// and `height`, `[background] color`; other sections are ignored here.
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// PNG output.
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// How values are interpolated between the samples.
    #[arg(long, value_enum, default_value_t = InterpolationArg::Natural)]
    pub interpolation: InterpolationArg,
    /// Isoline values, comma-separated (default: the scene's contours, else nice values
    /// across the data range).
    #[arg(long, value_name = "V1,V2,...", value_delimiter = ',')]
    pub levels: Option<Vec<f64>>,
    /// Do not mark the sample positions.
    #[arg(long)]
    pub no_points: bool,
}

/// The plane of a point cloud that the 3D path cannot take: the `(x, y)` plane for a file
/// without a z column, the points' plane when they are all exactly coplanar (and not all on
/// one line); `None` for data that spans a volume (or too few points for either path).
#[must_use]
pub fn detect(cloud: &PointCloud) -> Option<PlaneFrame> {
    if cloud.coordinate_names[2].is_none() {
        return Some(PlaneFrame::xy());
    }
    detect_plane(&cloud.points)
}

/// Runs `tetcloud planar`.
pub fn run(args: &PlanarArgs) -> anyhow::Result<()> {
    check_output_extension(&args.output, &["png"])?;
    tetcloud_io::check_writable(&args.output)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let scene_file = load_scene(args.scene.as_deref())?;
    let cloud = load_points(&args.input)?;
    let Some(frame) = detect(&cloud) else {
        bail!(
            "{}: the points are not planar (they span a volume, or are too few or collinear); use `tetcloud render`",
            args.input.path.display()
        );
    };
    let options = MapOptions {
        interpolation: args.interpolation.into(),
        levels: args.levels.clone(),
        show_points: !args.no_points,
    };
    draw(
        &cloud,
        &frame,
        &scene_file,
        args.scene.as_deref(),
        &args.output,
        &options,
    )
}

/// The hook for `tetcloud render`: draws planar input (found by [`detect`]) as a map to the
/// PNG `output`, with natural-neighbour interpolation; an EXR output is refused (a map has no
/// cloud to integrate).
///
/// # Errors
/// No PNG output, an EXR output, a bad scene file, or what [`run`] reports.
pub fn render_detected(
    cloud: &PointCloud,
    frame: &PlaneFrame,
    scene_path: Option<&Path>,
    output: Option<&Path>,
    exr: Option<&Path>,
) -> anyhow::Result<()> {
    if exr.is_some() {
        bail!(
            "{}: planar data is drawn as a 2D map (PNG); an EXR output needs 3D data",
            cloud.path.display()
        );
    }
    let Some(output) = output else {
        bail!(
            "{}: planar data is drawn as a 2D map: give -o OUT.png",
            cloud.path.display()
        );
    };
    eprintln!("planar data: drawing a 2D map (see `tetcloud planar --help` for its options)");
    let scene_file = load_scene(scene_path)?;
    draw(
        cloud,
        frame,
        &scene_file,
        scene_path,
        output,
        &MapOptions::default(),
    )
}

/// What `render`'s hook and `planar` share.
#[derive(Clone, Debug, PartialEq)]
struct MapOptions {
    interpolation: Interpolation,
    levels: Option<Vec<f64>>,
    show_points: bool,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            interpolation: Interpolation::NaturalNeighbor,
            levels: None,
            show_points: true,
        }
    }
}

fn load_scene(path: Option<&Path>) -> anyhow::Result<scene::SceneFile> {
    let Some(p) = path else {
        return Ok(scene::SceneFile::default());
    };
    let file = scene::load(p)?;
    file.check()
        .with_context(|| format!("in scene file {}", p.display()))?;
    Ok(file)
}

/// The triangulation of the cloud's points in the plane's frame.
///
/// # Errors
/// When the 2D triangulation refuses the points.
pub fn triangulate(cloud: &PointCloud, frame: &PlaneFrame) -> anyhow::Result<PlanarMesh> {
    let st: Vec<[f64; 2]> = cloud.points.iter().map(|&p| frame.to_plane(p)).collect();
    PlanarMesh::new(&st, &cloud.values)
        .with_context(|| format!("cannot triangulate {} in its plane", cloud.path.display()))
}

/// `tetcloud mesh` for planar input: the 2D triangulation, written to `output` as `.vtp`
/// (triangles at the points' 3D positions, the plane's normal as `Normals`, the value as point
/// data), or only reported without an output.
///
/// # Errors
/// An output that is not `.vtp`, a triangulation or write failure.
pub fn write_triangles(
    cloud: &PointCloud,
    frame: &PlaneFrame,
    output: Option<&Path>,
) -> anyhow::Result<()> {
    if let Some(out) = output {
        if !out
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("vtp"))
        {
            bail!(
                "cannot write {}: {} is planar data, a triangle mesh: write it to .vtp (VTK XML poly data)",
                out.display(),
                cloud.path.display()
            );
        }
    }
    let mesh = triangulate(cloud, frame)?;
    let positions: Vec<DVec3> = mesh
        .input_index()
        .iter()
        .map(|&i| cloud.points[i as usize])
        .collect();
    // Projecting a tilted plane rounds the 2D coordinates, so three exactly collinear points
    // (along the hull, say) can become a sliver triangle in 2D; it has no area in 3D and is
    // left out (decided exactly).
    let all = mesh.triangles();
    let triangles: Vec<[u32; 3]> = all
        .iter()
        .copied()
        .filter(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            !tetcloud_geom::collinear(a, b, c)
        })
        .collect();
    eprintln!(
        "planar data: {} points -> {} triangles{} (2D Delaunay in the plane with normal ({:.4}, {:.4}, {:.4}))",
        mesh.num_vertices(),
        triangles.len(),
        match all.len() - triangles.len() {
            0 => String::new(),
            k => format!(", {k} without area in 3D left out"),
        },
        frame.normal.x + 0.0,
        frame.normal.y + 0.0,
        frame.normal.z + 0.0,
    );
    let Some(out) = output else {
        return Ok(());
    };
    let normals = vec![frame.normal; positions.len()];
    tetcloud_io::vtk::write_vtp(
        out,
        &tetcloud_io::surface::SurfaceView {
            positions: &positions,
            normals: &normals,
            values: &mesh.values(),
            value_name: &cloud.value_name,
            triangles: &triangles,
        },
    )
    .with_context(|| format!("cannot write {}", out.display()))?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// Colour map, isolines and legend bands from the scene (or the defaults).
struct Styling {
    colors: ColorMap,
    isolines: Vec<IsolineStyle>,
    background: [f64; 3],
    size: Option<(u32, u32)>,
    /// `[cloud] label`, if given.
    label: Option<String>,
}

fn styling(
    scene_file: &scene::SceneFile,
    scene_path: Option<&Path>,
    cloud: &PointCloud,
    range: [f64; 2],
    levels: Option<&[f64]>,
) -> anyhow::Result<Styling> {
    let (lo, hi) = cloud.points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(a, b), &p| (a.min(p), b.max(p)),
    );
    let resolved = scene_file
        .resolve(&scene::DataSummary {
            lo,
            hi,
            values: &cloud.values,
        })
        .with_context(|| match scene_path {
            Some(p) => format!("in scene file {}", p.display()),
            None => "in the default scene".to_string(),
        })?;
    let has_bands = scene_file
        .cloud
        .as_ref()
        .is_some_and(|c| c.band.as_ref().is_some_and(|b| !b.is_empty()));
    let colors = if has_bands {
        bands_of(&resolved.transfer)
    } else {
        ColorMap::viridis(range[0], range[1])
    };
    let default_line = [0.92; 3];
    let isolines: Vec<IsolineStyle> = if let Some(levels) = levels {
        levels
            .iter()
            .map(|&level| IsolineStyle {
                level,
                color: default_line,
            })
            .collect()
    } else if !resolved.contours.is_empty() {
        resolved
            .contours
            .iter()
            .map(|c| IsolineStyle {
                level: c.value,
                color: c.color,
            })
            .collect()
    } else {
        linear_ticks(range[0], range[1], 9)
            .values
            .into_iter()
            .filter(|&v| v > range[0] && v < range[1])
            .map(|level| IsolineStyle {
                level,
                color: default_line,
            })
            .collect()
    };
    if let Some(bad) = isolines.iter().find(|l| !l.level.is_finite()) {
        bail!("isoline level {} is not a finite number", bad.level);
    }
    let background = match resolved.background {
        Background::Color(c) if scene_file.background.is_some() => c,
        _ => MapStyle::for_size(512, 512).background,
    };
    let size = scene_file
        .camera
        .as_ref()
        .and_then(|c| (c.width.is_some() || c.height.is_some()).then(|| scene_file.image_size()));
    Ok(Styling {
        label: resolved.label,
        colors,
        isolines,
        background,
        size,
    })
}

/// A transfer function's bands as map colours: `C/σ` (the colour a thick slab of the band
/// shows), linear to `color_hi/σ` in mixture mode.
fn bands_of(tf: &TransferFunction) -> ColorMap {
    ColorMap::new(
        tf.bands()
            .iter()
            .map(|b| {
                let sigma = b.sigma.unwrap_or([1.0; 3]);
                let limit = |c: [f64; 3]| -> [f64; 3] {
                    std::array::from_fn(|k| {
                        if sigma[k] > 0.0 {
                            c[k] / sigma[k]
                        } else {
                            c[k]
                        }
                    })
                };
                let hi = match tf.mode() {
                    ColorMode::Mixture => b.color_hi.unwrap_or(b.color),
                    ColorMode::Constant => b.color,
                };
                ColorBand {
                    lo: b.range[0],
                    hi: b.range[1],
                    color_lo: limit(b.color),
                    color_hi: limit(hi),
                }
            })
            .collect(),
    )
}

/// Label line height in pixels for an image (the annotation crate's rule).
fn label_px(width: u32, height: u32) -> f64 {
    (16.0 * f64::from(width.min(height)) / 512.0).clamp(10.0, 200.0)
}

/// Room for the legend (right), the tick labels and axis names (left, bottom).
fn margins(width: u32, height: u32) -> Margins {
    let px = label_px(width, height);
    Margins {
        left: 5.5 * px,
        right: 10.0 * px,
        top: 1.5 * px,
        bottom: 4.5 * px,
    }
}

/// The image size: given, or 900 px wide with the height that fits the data's aspect.
fn image_size(given: Option<(u32, u32)>, lo: [f64; 2], hi: [f64; 2]) -> (u32, u32) {
    if let Some(size) = given {
        return size;
    }
    let width = 900u32;
    let aspect = ((hi[1] - lo[1]) / (hi[0] - lo[0])).clamp(0.25, 2.0);
    let aspect = if aspect.is_finite() { aspect } else { 1.0 };
    let mut height = 600u32;
    for _ in 0..3 {
        let m = margins(width, height);
        let inner_w = f64::from(width) - m.left - m.right;
        height = (inner_w * aspect + m.top + m.bottom)
            .round()
            .clamp(300.0, 1800.0) as u32;
    }
    (width, height)
}

fn draw(
    cloud: &PointCloud,
    frame: &PlaneFrame,
    scene_file: &scene::SceneFile,
    scene_path: Option<&Path>,
    output: &Path,
    options: &MapOptions,
) -> anyhow::Result<()> {
    let mesh = triangulate(cloud, frame)?;
    let range = mesh.value_range();
    let styling = styling(
        scene_file,
        scene_path,
        cloud,
        range,
        options.levels.as_deref(),
    )?;
    let (lo, hi) = mesh.bounds();
    let (width, height) = image_size(styling.size, lo, hi);
    let view = MapView::fit(lo, hi, width, height, margins(width, height));
    let mut style = MapStyle::for_size(width, height);
    style.background = styling.background;
    // Dots would hide the map where samples are denser than a few per dot area.
    let dot_area = std::f64::consts::PI * (style.point_px + 1.0).powi(2);
    let covered = mesh.num_vertices() as f64 * dot_area / (f64::from(width) * f64::from(height));
    if !options.show_points || covered > 0.08 {
        style.point_px = 0.0;
    }
    let map = render_map(
        &mesh,
        options.interpolation,
        &styling.colors,
        &styling.isolines,
        &view,
        &style,
    );
    let mut image = map.image;
    let names = cloud
        .coordinate_names
        .clone()
        .map(|n| n.unwrap_or_else(|| "z".to_owned()));
    let [s_name, t_name] = frame.axis_names([&names[0], &names[1], &names[2]]);
    let ([s_name, t_name], factor) = display_units([s_name, t_name], lo, hi);
    let scale = DVec3::new(factor, factor, 1.0);
    annotate(
        &mut image,
        &map_camera(&view)?,
        &Annotations::new()
            .with_legend(legend(
                styling.label.as_deref().unwrap_or(&cloud.value_name),
                &styling,
                range,
            ))
            .with_axes(
                Axes::from_data(
                    DVec3::new(lo[0], lo[1], 0.0) / scale,
                    DVec3::new(hi[0], hi[1], 0.0) / scale,
                    scale,
                )
                .with_names(&s_name, &t_name, "")
                .with_triad(None),
            ),
    );
    let mut png = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut png, image::ImageFormat::Png)
        .context("cannot encode the PNG")?;
    tetcloud_io::atomic_write(output, |w: &mut dyn Write| w.write_all(png.get_ref()))
        .with_context(|| format!("cannot write {}", output.display()))?;
    let drawn: usize = map.isolines.iter().map(|l| l.segments.len()).sum();
    eprintln!(
        "{} points -> {} triangles ({} interpolation), {} isolines ({drawn} segments), {width}x{height}",
        mesh.num_vertices(),
        mesh.triangles().len(),
        options.interpolation.name(),
        styling.isolines.len(),
    );
    eprintln!("wrote {}", output.display());
    Ok(())
}

/// Axis names and the factor `world = shown × factor` for the tick labels: metre columns
/// (names ending in `_m`, ` (m)` or `[m]`) with coordinates of 10⁵ m or more (projected map
/// coordinates such as UTM) are labelled in km, `x_m` becoming `x (km)`, so the ticks read
/// `335 340` rather than `3.35e5 3.4e5`; anything else is shown as it is.
fn display_units(names: [String; 2], lo: [f64; 2], hi: [f64; 2]) -> ([String; 2], f64) {
    let base = |n: &str| {
        ["_m", " (m)", "(m)", "[m]", " [m]"]
            .iter()
            .find_map(|suffix| n.strip_suffix(suffix).map(str::to_owned))
    };
    let large = (0..2).all(|k| lo[k].abs().max(hi[k].abs()) >= 1e5);
    match (base(&names[0]), base(&names[1])) {
        (Some(s), Some(t)) if large => ([format!("{s} (km)"), format!("{t} (km)")], 1000.0),
        _ => (names, 1.0),
    }
}

/// The orthographic camera that sees the map as [`MapView`] lays it out: looking down `−z` at
/// the image centre, `up = +t`, the image's height in data units.
fn map_camera(view: &MapView) -> anyhow::Result<Camera> {
    let [cx, cy] = view.center();
    let height = f64::from(view.height) * view.pixel_size;
    Camera::new(
        DVec3::new(cx, cy, height),
        DVec3::new(cx, cy, 0.0),
        DVec3::Y,
        Projection::Orthographic { height },
        view.width,
        view.height,
    )
    .context("cannot set up the map's annotation camera")
}

/// The legend: the map's colours at full strength (a map is opaque), the data's range, the
/// isoline values.
fn legend(title: &str, styling: &Styling, range: [f64; 2]) -> Legend {
    let mut legend = Legend::new(title, Scale::Linear);
    let (mut lo, mut hi) = (range[0], range[1]);
    for b in styling.colors.bands() {
        legend =
            legend.with_band(LegendBand::new(b.lo, b.hi, b.color_lo).with_color_hi(b.color_hi));
        lo = lo.min(b.lo);
        hi = hi.max(b.hi);
    }
    for l in &styling.isolines {
        legend = legend.with_contour(l.level, l.color);
    }
    if lo < hi {
        legend = legend.with_range(lo, hi);
    }
    legend
}
