//! `tetcloud render`: load, make cells ([`crate::dataset`]: Delaunay tetrahedra, lattice
//! boxes or a mesh file's cells), order, render, write PNG and/or EXR.
//!
//! The frame (`render:` in `--timings`) is the visibility order for this view plus the
//! renderer's projection, culling, scan conversion, integration and compositing; loading,
//! tetrahedralization (or splitting) and the view-independent order setup (circumspheres,
//! boundary check) are timed separately.
//!
//! Before any slow step the command checks what it can: output names and directories
//! (writable), the scene file's data-independent values, and the image's memory against what
//! the machine has ([`crate::memory`]). After rendering it encodes every output and then
//! writes them all or none (`tetcloud_io::atomic_write_all`).
//!
//! Contour surfaces are shaded with the vertex gradients of `--gradient` (computed only when
//! the scene has contours; `gradients:` in `--timings`). Without `[[light]]` they are lit by a
//! white head light shining along the view direction.
//!
//! Planar point clouds (no z column, or coplanar) take the planar path
//! ([`crate::planar_cmd`]).
//!
//! The steps around the frame live in their own modules: [`crate::prepare`] (load, shape,
//! make cells, DTFE), [`crate::mapping`] (the value mapping), [`crate::annotations`]
//! (legend and axes on the PNG), [`crate::coverage`] (the warning for an empty frame) and
//! [`crate::orbit`] (turntables).

use crate::annotations::{self, Describe};
use crate::dataset::Orderer;
use crate::mapping::{self, MapName, ValueMap};
use crate::prepare::Prepared;
use crate::shape::ShapeArgs;
use crate::{coverage, memory, scene};

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tetcloud_annotate::Annotations;
use tetcloud_render::{
    render_appearance, Appearance, Camera, Image, RenderOptions, Rendered, Surfaces,
};

use crate::input::{check_output_extension, GradientArg, InputArgs};

/// Arguments of `tetcloud render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub shape: ShapeArgs,
    /// How values map to the transfer function: `linear`, `log` (positive values spanning
    /// decades) or `symlog` (signed ones). Default: the scene's `[cloud] map`, else chosen
    /// from the data (log when positive values span more than 3 decades).
    #[arg(long, value_enum, value_name = "MAPPING")]
    pub scale_values: Option<MapName>,
    /// Leave the legend, the labelled box and the triad off the PNG (the EXR never has them).
    #[arg(long)]
    pub no_annotations: bool,
    /// Render N frames around the data's vertical axis: numbered PNGs (`OUT_000.png`, ...)
    /// and an animated `OUT.gif`, tetrahedralizing and preparing the order once.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=3600))]
    pub orbit: Option<u32>,
    /// Scene file (TOML): camera, cloud bands, contours, lights, clip planes, background.
    /// Without it the camera frames the data and the transfer function is built from the
    /// value distribution.
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// PNG output (composited over the background, sRGB).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: Option<PathBuf>,
    /// EXR output (linear premultiplied RGBA, 32-bit float).
    #[arg(long, value_name = "OUT.exr")]
    pub exr: Option<PathBuf>,
    /// Worker threads, at least 1 (default: one per core).
    #[arg(long, value_name = "N", value_parser = parse_threads)]
    pub threads: Option<usize>,
    /// Sub-pixel samples per axis, 1 to 16 (N×N rays per pixel); overrides the scene's
    /// `[camera] samples`.
    #[arg(long, value_name = "N", value_parser = parse_samples)]
    pub samples: Option<u32>,
    /// Vertex gradient estimator for the contour surfaces' normals.
    #[arg(long, value_enum, default_value_t = GradientArg::default())]
    pub gradient: GradientArg,
    /// Print the time of each phase; the `render:` line is the frame itself.
    #[arg(long)]
    pub timings: bool,
    /// The most memory to use, e.g. `8G` or `512M` (default: the machine's available
    /// memory). Points and images whose estimate exceeds it are refused before the work.
    #[arg(long, value_name = "SIZE", value_parser = memory::parse_size)]
    pub max_memory: Option<u64>,
    /// Prove what the picture rests on, with exact predicates, and say what was proven and
    /// what it cost: a Delaunay tetrahedralization's validity (empty spheres, orientation,
    /// topology, hull), and the visibility order for this view face by face (any cells).
    #[arg(long)]
    pub check: bool,
    /// The paper's approximate mode: a tetrahedron inside one band is integrated exactly only
    /// through its thickest point and interpolated across its projection (Shirley–Tuchman);
    /// others are exact. On the paper's scene: RMSE 0.8/255, at most 10/255 (README).
    #[arg(long)]
    pub fast: bool,
}

fn parse_threads(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "expected a number of worker threads of at least 1, found {s:?} (leave out --threads to use every core)"
        )),
    }
}

fn parse_samples(s: &str) -> Result<u32, String> {
    let n: i64 = s.parse().map_err(|_| {
        format!(
            "expected an integer from 1 to {}, found {s:?}",
            scene::MAX_SAMPLES
        )
    })?;
    scene::check_samples(n)
}

/// A tile progress bar, shown only for big frames on a terminal.
struct TileBar(ProgressBar);

impl tetcloud_render::Progress for TileBar {
    fn tiles_done(&self, done: usize, _total: usize) {
        self.0.set_position(done as u64);
    }
}

/// Runs `tetcloud render`.
pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    // Everything that can be checked before the slow steps is: outputs, scene, memory.
    if args.output.is_none() && args.exr.is_none() {
        anyhow::bail!("nothing to write: give -o OUT.png and/or --exr OUT.exr");
    }
    if args.orbit.is_some() && (args.output.is_none() || args.exr.is_some()) {
        anyhow::bail!(
            "--orbit writes numbered PNGs and a GIF named after -o OUT.png; give -o and no --exr"
        );
    }
    for (p, ext) in [(&args.output, "png"), (&args.exr, "exr")] {
        if let Some(p) = p {
            check_output_extension(p, &[ext])?;
            tetcloud_io::check_writable(p)
                .with_context(|| format!("cannot write {}", p.display()))?;
        }
    }
    let scene_file = match &args.scene {
        Some(p) => scene::load(p)?,
        None => scene::SceneFile::default(),
    };
    if let Some(p) = &args.scene {
        scene_file
            .check()
            .with_context(|| format!("in scene file {}", p.display()))?;
    }
    let samples = match args.samples {
        Some(n) => n,
        None => scene_file.samples()?,
    };
    let (width, height) = scene_file.image_size();
    let limit = match args.max_memory {
        Some(m) => Some((m, "--max-memory")),
        None => memory::available_bytes().map(|a| (a, "the machine's available memory")),
    };
    memory::check_image_memory(
        width,
        height,
        samples,
        (args.output.is_some(), args.exr.is_some()),
        limit.map(|(m, _)| m),
    )?;
    let budget = Budget {
        image: memory::image_bytes(
            width,
            height,
            samples,
            args.output.is_some(),
            args.exr.is_some(),
        ),
        limit,
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("cannot start worker threads")?;
    pool.install(|| run_in_pool(args, &scene_file, samples, &budget))
}

/// What the memory check before the triangulation needs.
struct Budget {
    /// The image's estimated bytes.
    image: u128,
    /// The limit and where it came from.
    limit: Option<(u64, &'static str)>,
}

/// Everything a frame needs besides the camera.
pub(crate) struct FrameSetup<'a> {
    pub prepared: &'a Prepared,
    /// The renderer's values (mapped).
    pub mapped: &'a [f64],
    pub orderer: &'a Orderer<'a>,
    pub look: Appearance<'a>,
    pub options: RenderOptions,
}

/// One frame for `cam`: the visibility order (for the rays that are drawn: the supersampled
/// camera's) and the render; returns the output, the order (with its note: a non-convex
/// boundary, warped faces) and the order's and the whole frame's seconds.
pub(crate) fn render_frame(
    setup: &FrameSetup<'_>,
    cam: &Camera,
    progress: Option<&dyn tetcloud_render::Progress>,
) -> anyhow::Result<(Rendered, crate::dataset::Ordered, f64, f64)> {
    let frame_start = Instant::now();
    let n = setup.options.samples.max(1);
    let fine = cam
        .with_size(cam.width() * n, cam.height() * n)
        .context("the supersampled image is too large")?;
    let order = setup.orderer.order(&fine)?;
    let order_s = frame_start.elapsed().as_secs_f64();
    let out = render_appearance(
        setup.prepared.data.drawable(),
        setup.mapped,
        &order.cells,
        cam,
        &setup.look,
        &setup.options,
        progress,
    )
    .context("cannot render")?;
    Ok((out, order, order_s, frame_start.elapsed().as_secs_f64()))
}

/// A mapping that would show more of linearly mapped heavy-tailed values, for the coverage
/// warning.
fn mapping_fix(choice: &mapping::Choice, values: &[f64]) -> Option<String> {
    let spread = mapping::Spread::of(values);
    (choice.map == ValueMap::Linear && spread.decades > mapping::DECADES_FOR_LOG).then(|| {
        format!(
            "the values span {:.1} decades and are mapped linearly; --scale-values {} (or no --scale-values, to let tetcloud choose)",
            spread.decades,
            if spread.min < 0.0 { "symlog" } else { "log" }
        )
    })
}

fn run_in_pool(
    args: &RenderArgs,
    scene_file: &scene::SceneFile,
    samples: u32,
    budget: &Budget,
) -> anyhow::Result<()> {
    let read = crate::prepare::read(&args.input, &args.shape)?;
    // Per point of the input: a mesh file's or grid's tetrahedra cost about what a Delaunay
    // tetrahedralization does; a lattice's boxes far less.
    let (points, per_point) = match &read.input.data {
        tetcloud_io::Dataset::Points(cloud) => (cloud.points.len(), memory::RENDER_BYTES_PER_POINT),
        tetcloud_io::Dataset::Lattice(l) => {
            (l.dims.iter().product(), memory::LATTICE_BYTES_PER_POINT)
        }
        tetcloud_io::Dataset::Curvilinear(g) => (g.points.len(), memory::RENDER_BYTES_PER_POINT),
        tetcloud_io::Dataset::Mesh(m) => (m.points.len(), memory::RENDER_BYTES_PER_POINT),
    };
    memory::check_points_memory(points, per_point, budget.image, budget.limit)?;
    // Points without z, or all in one plane: the planar path (a map with isolines).
    if let tetcloud_io::Dataset::Points(cloud) = &read.input.data {
        if let Some(frame) = crate::planar_cmd::detect(cloud) {
            return crate::planar_cmd::render_detected(
                cloud,
                &frame,
                args.scene.as_deref(),
                args.output.as_deref(),
                args.exr.as_deref(),
            );
        }
    }
    let prepared = crate::prepare::finish(read, &args.input.path)?;
    let values = prepared.values();
    let choice = mapping::choose_for_scene(values, args.scale_values, scene_file)?;
    eprintln!("{}", choice.reason);
    let map = choice.map;
    let mapped = map.apply(values);

    let data = scene::DataSummary {
        lo: prepared.world_lo,
        hi: prepared.world_hi,
        values,
    };
    let annotate = !args.no_annotations && args.output.is_some();
    let mut framing = scene::Framing::default();
    if annotate {
        framing.margin = annotations::ANNOTATED_MARGIN;
        framing.reserve_left = annotations::LEFT_RESERVE;
    }
    let context = || match &args.scene {
        Some(p) => format!("in scene file {}", p.display()),
        None => "in the default scene".to_string(),
    };
    let weights = prepared.data.vertex_volumes();
    let mut scene = scene_file
        .resolve_with(
            &data,
            &scene::Defaults {
                map,
                framing,
                weights: Some(&weights),
            },
        )
        .with_context(context)?;
    scene.samples = samples;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let describe = Describe {
        title: scene.label.as_deref().unwrap_or(prepared.value_name()),
        transfer: &scene.transfer,
        map: &map,
        values: [lo, hi],
        contours: &scene.contours,
        data_lo: prepared.data_lo,
        data_hi: prepared.data_hi,
        factors: prepared.shape.factors,
        names: &prepared.names,
    };
    let spec = annotate.then(|| annotations::describe(&describe));
    if let Some(legend) = spec.as_ref().and_then(|s| s.legend.as_ref()) {
        // Keep the legend's strip free (when the scene leaves the camera to the defaults).
        framing.reserve_right = annotations::legend_reserve(&scene.camera, legend);
        scene.camera = scene_file
            .resolve_camera(&data, &framing)
            .with_context(context)?;
    }
    let surfaces = crate::surfaces::surfaces_mapped(&scene, &map, &mapped)
        .context("invalid contours, lights or clip planes")?;

    // Vertex gradients give the contours their normals; only contours need them.
    let t = Instant::now();
    let gradients = if surfaces.contours().is_empty() {
        None
    } else {
        Some(
            prepared
                .data
                .gradients_of(&mapped, args.gradient.into())
                .context("cannot estimate the vertex gradients for the contour normals")?,
        )
    };
    let gradients_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let orderer = prepared.data.orderer()?;
    let order_setup_s = t.elapsed().as_secs_f64();

    let setup = FrameSetup {
        prepared: &prepared,
        mapped: &mapped,
        orderer: &orderer,
        look: Appearance {
            transfer: &scene.transfer,
            surfaces: &surfaces,
            gradients: gradients.as_deref(),
        },
        options: RenderOptions {
            fast: args.fast,
            samples: scene.samples,
            ..RenderOptions::default()
        },
    };
    let fix = mapping_fix(&choice, values);
    let hints = coverage::Hints {
        world_lo: prepared.world_lo,
        world_hi: prepared.world_hi,
        transfer_fix: "give [[cloud.band]] ranges over the values that matter in a scene file",
        mapping_fix: fix.as_deref(),
        density_scale: scene.transfer.density_scale(),
    };
    if let Some(n) = args.orbit {
        let out = args.output.as_deref().context("--orbit needs -o")?;
        return crate::orbit::run(
            &crate::orbit::Orbit {
                frames: n,
                output: out,
                timings: args.timings,
            },
            &setup,
            &scene,
            spec.as_ref(),
            &hints,
        );
    }

    // ---- the frame
    let cam = &scene.camera;
    let pixels = u64::from(cam.width()) * u64::from(cam.height()) * u64::from(scene.samples).pow(2);
    let big = prepared.data.num_cells() >= 200_000 || pixels >= 4_000_000;
    let bar = if big {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template("{msg:>16} [{bar:40}] {pos}/{len} tiles") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message("rendering");
    let ts = RenderOptions::default().tile_size;
    let (fine_w, fine_h) = (cam.width() * scene.samples, cam.height() * scene.samples);
    bar.set_length(u64::from(fine_w.div_ceil(ts) * fine_h.div_ceil(ts)));
    let progress = TileBar(bar);
    let (out, order, order_s, frame_s) = render_frame(&setup, cam, Some(&progress))?;
    progress.0.finish_and_clear();
    if let Some(note) = &order.note {
        eprintln!("{note}");
    }
    if args.check {
        for line in prepared.data.verify(cam, &order.cells)? {
            eprintln!("{line}");
        }
    }
    if let Some(w) = coverage::check(&out.image, &out.stats, cam, &hints) {
        eprintln!("warning: {w}");
    }

    let t = Instant::now();
    write_outputs(args, &out.image, &scene, spec.as_ref())?;
    let write_s = t.elapsed().as_secs_f64();

    report_frame(&out, &scene, &surfaces, prepared.data.cell_name());
    if args.timings {
        // The `render:` line comes first: it is the one benchmarks parse.
        let st = &out.stats;
        println!("render: {frame_s:.6} s");
        println!("  order: {order_s:.6} s");
        println!("  project+cull+bin: {:.6} s", st.setup_seconds);
        println!("  rasterize+integrate+composite: {:.6} s", st.tiles_seconds);
        println!(
            "  fragments/s: {:.3e}",
            st.fragments as f64 / st.tiles_seconds.max(1e-12)
        );
        println!(
            "  ns/fragment: {:.2}",
            st.tiles_seconds * 1e9 / (st.fragments.max(1) as f64)
        );
        println!("load: {:.6} s", prepared.load_s);
        println!("{}: {:.6} s", prepared.data.mesh_step, prepared.tet_s);
        println!("order setup: {order_setup_s:.6} s");
        if gradients.is_some() {
            println!("gradients: {gradients_s:.6} s");
        }
        println!("write: {write_s:.6} s");
    }
    Ok(())
}

/// The one-line summary of a frame's counters.
pub(crate) fn report_frame(
    out: &Rendered,
    scene: &scene::Scene,
    surfaces: &Surfaces,
    cell_name: &str,
) {
    let st = &out.stats;
    let clipped = if surfaces.clips().is_empty() {
        String::new()
    } else {
        format!(", {} clipped away", st.culled_clipped)
    };
    let layered = if surfaces.is_empty() {
        String::new()
    } else {
        format!(", {} with surface layers", st.layered_cells)
    };
    let samples = if scene.samples > 1 {
        format!(" with {0}x{0} samples", scene.samples)
    } else {
        String::new()
    };
    eprintln!(
        "{} {cell_name} ({} transparent, {} outside the view{clipped}{layered}), {} fragments, {}x{}{samples}",
        st.cells,
        st.culled_transparent,
        st.culled_outside,
        st.fragments,
        scene.camera.width(),
        scene.camera.height()
    );
}

/// The frame over the background as sRGB pixels, annotated unless `spec` is `None`.
pub(crate) fn png_pixels(
    image: &Image,
    scene: &scene::Scene,
    camera: &Camera,
    spec: Option<&Annotations>,
) -> image::RgbImage {
    let rgb = image.to_srgb8(&scene.background);
    match spec {
        Some(spec) => annotations::draw(rgb, camera, spec),
        None => image::RgbImage::from_raw(image.width(), image.height(), rgb)
            .unwrap_or_else(|| image::RgbImage::new(image.width(), image.height())),
    }
}

/// PNG bytes of sRGB pixels.
///
/// # Errors
/// When the encoder fails.
pub(crate) fn encode_png(rgb: &image::RgbImage) -> anyhow::Result<Vec<u8>> {
    let mut buf = std::io::Cursor::new(Vec::new());
    rgb.write_to(&mut buf, image::ImageFormat::Png)
        .context("cannot encode the PNG")?;
    Ok(buf.into_inner())
}

/// Encodes every requested output, then writes them all or none.
fn write_outputs(
    args: &RenderArgs,
    image: &Image,
    scene: &scene::Scene,
    spec: Option<&Annotations>,
) -> anyhow::Result<()> {
    let mut files: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(p) = &args.output {
        let rgb = png_pixels(image, scene, &scene.camera, spec);
        files.push((p, encode_png(&rgb)?));
    }
    if let Some(p) = &args.exr {
        files.push((p, image.to_exr_bytes().context("cannot encode the EXR")?));
    }
    let refs: Vec<(&Path, &[u8])> = files.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    tetcloud_io::atomic_write_all(&refs)?;
    for (p, _) in &files {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
