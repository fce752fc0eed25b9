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

use crate::{dataset, memory, scene};

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tetcloud_geom::DVec3;
use tetcloud_render::{render_appearance, Appearance, Image, RenderOptions};

use crate::input::{check_output_extension, GradientArg, InputArgs};

/// Arguments of `tetcloud render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub input: InputArgs,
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
    /// The paper's approximate mode: a tetrahedron inside one band and at most 16 pixels on
    /// screen is integrated exactly only through its thickest point and interpolated across
    /// its projection (Shirley–Tuchman); other cells are exact. Measured against an
    /// independent ray marcher on three small test scenes: at most 0.10, on average at most
    /// 0.0035 in linear RGBA (README, "Fast mode").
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
    memory::check_image_memory(
        width,
        height,
        samples,
        (args.output.is_some(), args.exr.is_some()),
        memory::available_bytes(),
    )?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("cannot start worker threads")?;
    pool.install(|| run_in_pool(args, &scene_file, samples))
}

fn run_in_pool(
    args: &RenderArgs,
    scene_file: &scene::SceneFile,
    samples: u32,
) -> anyhow::Result<()> {
    let t = Instant::now();
    let input = dataset::read(&args.input)?;
    // Points without z, or all in one plane: the planar path (a map with isolines).
    if let tetcloud_io::Dataset::Points(cloud) = &input.data {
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
    let load_s = t.elapsed().as_secs_f64();
    let prepared = dataset::prepare(input, &args.input.path, &mut |_, _| {})?;
    let tet_s = prepared.mesh_time.as_secs_f64();
    let values = &prepared.values;

    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &p in prepared.points() {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let mut scene = scene_file
        .resolve(&scene::DataSummary { lo, hi, values })
        .with_context(|| match &args.scene {
            Some(p) => format!("in scene file {}", p.display()),
            None => "in the default scene".to_string(),
        })?;
    scene.samples = samples;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let (vmin, vmax) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let surfaces = crate::surfaces::surfaces(&scene, [vmin, vmax])
        .context("invalid contours, lights or clip planes")?;

    // Vertex gradients give the contours their normals; only contours need them.
    let t = Instant::now();
    let gradients = if surfaces.contours().is_empty() {
        None
    } else {
        Some(
            prepared
                .gradients(args.gradient.into())
                .context("cannot estimate the vertex gradients for the contour normals")?,
        )
    };
    let gradients_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let orderer = prepared.orderer()?;
    let order_setup_s = t.elapsed().as_secs_f64();

    // ---- the frame
    let frame_start = Instant::now();
    let cam = &scene.camera;
    // The order follows the rays that are drawn (the supersampled camera's).
    let fine = cam
        .with_size(cam.width() * scene.samples, cam.height() * scene.samples)
        .context("the supersampled image is too large")?;
    let order = orderer.order(&fine)?;
    if let Some(note) = &order.note {
        eprintln!("{note}");
    }
    let order_s = frame_start.elapsed().as_secs_f64();
    let pixels = u64::from(cam.width()) * u64::from(cam.height()) * u64::from(scene.samples).pow(2);
    let big = prepared.num_cells() >= 200_000 || pixels >= 4_000_000;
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
    let look = Appearance {
        transfer: &scene.transfer,
        surfaces: &surfaces,
        gradients: gradients.as_deref(),
    };
    let out = render_appearance(
        prepared.drawable(),
        values,
        &order.cells,
        cam,
        &look,
        &RenderOptions {
            fast: args.fast,
            samples: scene.samples,
            ..RenderOptions::default()
        },
        Some(&progress),
    )
    .context("cannot render")?;
    progress.0.finish_and_clear();
    let frame_s = frame_start.elapsed().as_secs_f64();

    let t = Instant::now();
    write_outputs(args, &out.image, &scene.background)?;
    let write_s = t.elapsed().as_secs_f64();

    let st = out.stats;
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
        "{} {} ({} transparent, {} outside the view{clipped}{layered}), {} fragments, {}x{}{samples}",
        st.cells,
        prepared.cell_name(),
        st.culled_transparent,
        st.culled_outside,
        st.fragments,
        cam.width(),
        cam.height()
    );
    if args.timings {
        // The `render:` line comes first: it is the one benchmarks parse.
        println!("render: {frame_s:.6} s");
        println!("  order: {order_s:.6} s");
        println!("  project+cull+bin: {:.6} s", st.setup_seconds);
        println!("  rasterize+integrate+composite: {:.6} s", st.tiles_seconds);
        println!(
            "  fragments/s: {:.3e}",
            st.fragments as f64 / st.tiles_seconds.max(1e-12)
        );
        println!("load: {load_s:.6} s");
        println!("{}: {tet_s:.6} s", prepared.mesh_step);
        println!("order setup: {order_setup_s:.6} s");
        if gradients.is_some() {
            println!("gradients: {gradients_s:.6} s");
        }
        println!("write: {write_s:.6} s");
    }
    Ok(())
}

/// Encodes every requested output, then writes them all or none.
fn write_outputs(
    args: &RenderArgs,
    image: &Image,
    bg: &tetcloud_render::Background,
) -> anyhow::Result<()> {
    let mut files: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(p) = &args.output {
        files.push((p, image.to_png_bytes(bg).context("cannot encode the PNG")?));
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
