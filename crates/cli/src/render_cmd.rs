//! `tetcloud render`: load, tetrahedralize, order, render, write PNG and/or EXR.
//!
//! The frame (`render:` in `--timings`) is the visibility order for this view plus the
//! renderer's projection, culling, scan conversion, integration and compositing; loading,
//! tetrahedralization and the view-independent order setup (circumspheres) are timed
//! separately.

use crate::scene;

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tetcloud_geom::DVec3;
use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::{render_with_progress, Image, Projection, RenderOptions};

use crate::input::{check_output_extension, load_points, InputArgs};

/// Arguments of `tetcloud render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Scene file (TOML): camera, cloud bands, background. Without it the camera frames the
    /// data and the transfer function is built from the value distribution.
    #[arg(long, value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    /// PNG output (composited over the background, sRGB).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: Option<PathBuf>,
    /// EXR output (linear premultiplied RGBA, 32-bit float).
    #[arg(long, value_name = "OUT.exr")]
    pub exr: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Print the time of each phase; the `render:` line is the frame itself.
    #[arg(long)]
    pub timings: bool,
    /// The paper's approximate mode: a tetrahedron inside one band is integrated exactly only
    /// through its thickest point and interpolated across its projection (Shirley–Tuchman);
    /// others are exact. On the paper's scene: RMSE 0.8/255, at most 10/255 (README).
    #[arg(long)]
    pub fast: bool,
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
    if let Some(p) = &args.output {
        check_output_extension(p, &["png"])?;
    }
    if let Some(p) = &args.exr {
        check_output_extension(p, &["exr"])?;
    }
    if args.output.is_none() && args.exr.is_none() {
        anyhow::bail!("nothing to write: give -o OUT.png and/or --exr OUT.exr");
    }
    // Parse the scene before the slow steps, so a typo fails fast.
    let scene_file = match &args.scene {
        Some(p) => scene::load(p)?,
        None => scene::SceneFile::default(),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .context("cannot start worker threads")?;
    pool.install(|| run_in_pool(args, &scene_file))
}

fn run_in_pool(args: &RenderArgs, scene_file: &scene::SceneFile) -> anyhow::Result<()> {
    let t = Instant::now();
    let cloud = load_points(&args.input)?;
    let load_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let tri = tetcloud_delaunay::triangulate(cloud.points.clone())
        .with_context(|| format!("cannot tetrahedralize {}", args.input.path.display()))?;
    let values: Vec<f64> = tri
        .input_index
        .iter()
        .map(|&i| cloud.values[i as usize])
        .collect();
    let mesh = tri.mesh;
    let tet_s = t.elapsed().as_secs_f64();

    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &p in &mesh.points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let scene = scene_file.resolve(&scene::DataSummary {
        lo,
        hi,
        values: &values,
    })?;
    if scene.ignored_contours + scene.ignored_lights > 0 {
        eprintln!(
            "warning: {} [[contour]] and {} [[light]] entries ignored: contour surfaces are not rendered yet",
            scene.ignored_contours, scene.ignored_lights
        );
    }

    let t = Instant::now();
    let sorter = PowerSort::new(&mesh).context("cannot prepare the visibility order")?;
    let order_setup_s = t.elapsed().as_secs_f64();

    // ---- the frame
    let frame_start = Instant::now();
    let cam = &scene.camera;
    let view = match cam.projection() {
        Projection::Perspective { .. } => View::perspective(cam.eye()),
        Projection::Orthographic { .. } => View::orthographic(cam.forward()),
    }
    .context("invalid view for the visibility order")?;
    let order = sorter
        .order(&view, SortDirection::FrontToBack)
        .context("cannot order the cells for this view")?;
    let order_s = frame_start.elapsed().as_secs_f64();
    let big =
        mesh.num_tets() >= 200_000 || u64::from(cam.width()) * u64::from(cam.height()) >= 4_000_000;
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
    bar.set_length(u64::from(
        cam.width().div_ceil(ts) * cam.height().div_ceil(ts),
    ));
    let progress = TileBar(bar);
    let out = render_with_progress(
        &mesh,
        &values,
        &order.cells,
        cam,
        &scene.transfer,
        &RenderOptions {
            fast: args.fast,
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
    eprintln!(
        "{} tets ({} transparent, {} outside the view), {} fragments, {}x{}",
        st.cells,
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
        println!("tetrahedralize: {tet_s:.6} s");
        println!("order setup: {order_setup_s:.6} s");
        println!("write: {write_s:.6} s");
    }
    Ok(())
}

fn write_outputs(
    args: &RenderArgs,
    image: &Image,
    bg: &tetcloud_render::Background,
) -> anyhow::Result<()> {
    if let Some(p) = &args.output {
        let bytes = image.to_png_bytes(bg).context("cannot encode the PNG")?;
        tetcloud_io::atomic_write(p, |w: &mut dyn Write| w.write_all(&bytes))
            .with_context(|| format!("cannot write {}", p.display()))?;
        eprintln!("wrote {}", p.display());
    }
    if let Some(p) = &args.exr {
        let bytes = image.to_exr_bytes().context("cannot encode the EXR")?;
        tetcloud_io::atomic_write(p, |w: &mut dyn Write| w.write_all(&bytes))
            .with_context(|| format!("cannot write {}", p.display()))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
