//! Turntables: `tetcloud render … --orbit N` renders N frames around the data's vertical axis
//! (world z through the box's centre), writes them as numbered PNGs (`OUT_000.png`, …) and an
//! animated GIF (`OUT.gif`, looping, through `image`'s GIF encoder).
//!
//! The mesh, the values, the vertex gradients and the visibility order's view-independent
//! setup (circumspheres, `PowerSort::new`) are made once; each frame pays only its own order
//! and render — the same work as the `render:` line of a single frame — plus its annotations
//! and PNG encoding. The camera of frame `k` is the scene's camera turned by `2πk/N` about the
//! axis (eye, target and up alike), so the legend's reserved strip and the framing carry over.
//! One progress bar counts frames.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbaImage};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tetcloud_annotate::Annotations;
use tetcloud_geom::{DMat3, DVec3};
use tetcloud_render::Camera;

use crate::coverage;
use crate::render_cmd::{encode_png, png_pixels, render_frame, FrameSetup};
use crate::scene::Scene;

/// What to orbit.
pub struct Orbit<'a> {
    /// Number of frames.
    pub frames: u32,
    /// The `-o` path: frames go beside it, numbered, and the GIF takes its stem.
    pub output: &'a Path,
    /// Print per-frame times.
    pub timings: bool,
}

/// The numbered PNG of frame `k` and the GIF, named after `output`.
#[must_use]
pub fn paths(output: &Path, frames: u32) -> (Vec<PathBuf>, PathBuf) {
    let stem = output
        .file_stem()
        .map_or_else(|| "frame".into(), |s| s.to_string_lossy().into_owned());
    let dir = output.parent().unwrap_or(Path::new(""));
    let digits = (frames.max(2) - 1).to_string().len().max(3);
    let pngs = (0..frames)
        .map(|k| dir.join(format!("{stem}_{k:0digits$}.png")))
        .collect();
    (pngs, dir.join(format!("{stem}.gif")))
}

/// The camera turned by `angle` radians about the vertical axis through `centre`.
///
/// # Errors
/// When the turned camera is invalid (it cannot be, for a valid one).
pub fn turned(camera: &Camera, centre: DVec3, angle: f64) -> anyhow::Result<Camera> {
    let r = DMat3::from_rotation_z(angle);
    let eye = camera.eye();
    let depth = (centre - eye).dot(camera.forward()).max(1e-12);
    let target = eye + camera.forward() * depth;
    Camera::new(
        centre + r * (eye - centre),
        centre + r * (target - centre),
        r * camera.true_up(),
        camera.projection(),
        camera.width(),
        camera.height(),
    )
    .context("cannot turn the camera")
}

/// Renders the turntable (module doc).
///
/// # Errors
/// Rendering, encoding and writing errors.
pub fn run(
    o: &Orbit<'_>,
    setup: &FrameSetup<'_>,
    scene: &Scene,
    spec: Option<&Annotations>,
    hints: &coverage::Hints<'_>,
) -> anyhow::Result<()> {
    let (pngs, gif_path) = paths(o.output, o.frames);
    for p in pngs.iter().chain([&gif_path]) {
        tetcloud_io::check_writable(p).with_context(|| format!("cannot write {}", p.display()))?;
    }
    let centre = (setup.prepared.world_lo + setup.prepared.world_hi) * 0.5;
    let bar =
        ProgressBar::with_draw_target(Some(u64::from(o.frames)), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{msg:>16} [{bar:40}] {pos}/{len} frames ({eta})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message("orbit");
    let (mut render_s, mut order_s, mut encode_s) = (Vec::new(), Vec::new(), 0.0);
    let mut gif_frames: Vec<Frame> = Vec::with_capacity(o.frames as usize);
    let mut empty = Vec::new();
    let delay = Delay::from_numer_denom_ms(4000u32.div_ceil(o.frames).max(20), 1);
    for (k, path) in pngs.iter().enumerate() {
        let angle = std::f64::consts::TAU * k as f64 / f64::from(o.frames);
        // Frame 0 is the single render's camera exactly.
        let cam = if k == 0 {
            scene.camera
        } else {
            turned(&scene.camera, centre, angle)?
        };
        let (out, _order, order, frame) = render_frame(setup, &cam, None)?;
        render_s.push(frame);
        order_s.push(order);
        if let Some(w) = coverage::check(&out.image, &out.stats, &cam, hints) {
            if empty.is_empty() {
                eprintln!("warning: frame {k}: {w}");
            }
            empty.push(k);
        }
        let t = Instant::now();
        let rgb = png_pixels(&out.image, scene, &cam, spec);
        tetcloud_io::atomic_write_all(&[(path.as_path(), encode_png(&rgb)?.as_slice())])
            .with_context(|| format!("cannot write {}", path.display()))?;
        let rgba = RgbaImage::from_fn(rgb.width(), rgb.height(), |x, y| {
            let p = rgb.get_pixel(x, y);
            image::Rgba([p[0], p[1], p[2], 255])
        });
        gif_frames.push(Frame::from_parts(rgba, 0, 0, delay));
        encode_s += t.elapsed().as_secs_f64();
        bar.set_position(k as u64 + 1);
    }
    bar.finish_and_clear();
    if empty.len() > 1 {
        eprintln!(
            "warning: {} of {} frames drew almost nothing",
            empty.len(),
            o.frames
        );
    }
    let t = Instant::now();
    let mut gif = Vec::new();
    {
        let mut enc = GifEncoder::new_with_speed(&mut gif, 10);
        enc.set_repeat(Repeat::Infinite)
            .context("cannot encode the GIF")?;
        enc.encode_frames(gif_frames)
            .context("cannot encode the GIF")?;
    }
    tetcloud_io::atomic_write_all(&[(gif_path.as_path(), gif.as_slice())])
        .with_context(|| format!("cannot write {}", gif_path.display()))?;
    let gif_s = t.elapsed().as_secs_f64();
    eprintln!(
        "wrote {} frames {} .. {} and {} ({:.1} MB)",
        o.frames,
        pngs[0].display(),
        pngs[pngs.len() - 1].display(),
        gif_path.display(),
        gif.len() as f64 / 1e6
    );
    if o.timings {
        let n = render_s.len() as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
        let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "orbit frame render: mean {:.6} s, min {:.6} s (order mean {:.6} s)",
            mean(&render_s),
            min(&render_s),
            mean(&order_s)
        );
        println!("orbit frame annotate+png: mean {:.6} s", encode_s / n);
        println!("orbit gif: {gif_s:.6} s");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use tetcloud_render::Projection;

    #[test]
    fn frames_are_numbered_beside_the_output() {
        let (pngs, gif) = paths(Path::new("out/spin.png"), 12);
        assert_eq!(pngs[0], Path::new("out/spin_000.png"));
        assert_eq!(pngs[11], Path::new("out/spin_011.png"));
        assert_eq!(gif, Path::new("out/spin.gif"));
        assert_eq!(
            paths(Path::new("a.png"), 1200).0[5],
            Path::new("a_0005.png")
        );
    }

    #[test]
    fn a_full_turn_comes_back() {
        let cam = Camera::new(
            DVec3::new(3.0, -4.0, 2.0),
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::Z,
            Projection::Perspective {
                fov_y_degrees: 30.0,
            },
            64,
            64,
        )
        .unwrap();
        let c = DVec3::new(0.0, 0.0, 1.0);
        let half = turned(&cam, c, std::f64::consts::PI).unwrap();
        assert!((half.eye() - DVec3::new(-3.0, 4.0, 2.0)).length() < 1e-12);
        let full = turned(&cam, c, std::f64::consts::TAU).unwrap();
        assert!((full.eye() - cam.eye()).length() < 1e-12);
        assert!((full.forward() - cam.forward()).length() < 1e-12);
        // The image-space offset of the target is kept: the centre projects to the same pixel.
        let p0 = cam.camera_to_screen(cam.world_to_camera(c));
        let p1 = half.camera_to_screen(half.world_to_camera(c));
        assert!((p0[0] - p1[0]).abs() < 1e-9 && (p0[1] - p1[1]).abs() < 1e-9);
    }
}
