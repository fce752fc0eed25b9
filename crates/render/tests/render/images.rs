//! Small reference images under `tests/images/`, compared numerically: regression guards
//! that catch any change. A failing comparison writes `<name>.fail.png` (expected | diff ×10 |
//! actual); `REPLACE=1` regenerates them, and a missing reference is a failure otherwise. A
//! reference was written by the code under test, so each one is also backed by an
//! independent check: every pixel of the image against the brute-force ray marcher in
//! `support.rs` (its own camera, point location and quadrature), to the marcher test's 2e-3.

use std::path::PathBuf;

use tetcloud_geom::DVec3;
use tetcloud_render::{
    render, Background, Band, ColorMode, Image, RenderOptions, TransferFunction,
};

use crate::support::{kuhn_mesh, march, tet_order, RefCamera, TetLocator, Viewpoint};

fn images_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/images")
}

fn read_exr(path: &PathBuf) -> (usize, usize, Vec<[f32; 4]>) {
    use exr::prelude::*;
    let img = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| {
                (
                    res.width(),
                    res.height(),
                    vec![[0f32; 4]; res.width() * res.height()],
                )
            },
            |px: &mut (usize, usize, Vec<[f32; 4]>), pos, (r, g, b, a): (f32, f32, f32, f32)| {
                let w = px.0;
                px.2[pos.y() * w + pos.x()] = [r, g, b, a];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .unwrap();
    img.layer_data.channel_data.pixels
}

fn srgb(x: f32) -> u8 {
    (tetcloud_render::output::srgb_encode(f64::from(x)) * 255.0).round() as u8
}

fn check_reference(name: &str, img: &Image) {
    let dir = images_dir();
    let exr_path = dir.join(format!("{name}.exr"));
    if std::env::var_os("REPLACE").is_some() {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(&exr_path, img.to_exr_bytes().unwrap()).unwrap();
        std::fs::write(
            dir.join(format!("{name}.png")),
            img.to_png_bytes(&Background::Checker { size: 8 }).unwrap(),
        )
        .unwrap();
        return;
    }
    assert!(
        exr_path.exists(),
        "{name}: the reference {} is missing; run with REPLACE=1 to write it (and commit it)",
        exr_path.display()
    );
    let (w, h, want) = read_exr(&exr_path);
    assert_eq!((w as u32, h as u32), (img.width(), img.height()));
    let mut worst = 0.0f32;
    let mut strip = image::RgbImage::new(3 * img.width(), img.height());
    for j in 0..img.height() {
        for i in 0..img.width() {
            let e = want[j as usize * w + i as usize];
            let a = img.rgba(i, j);
            let d: Vec<f32> = (0..4).map(|k| (e[k] - a[k]).abs()).collect();
            worst = d.iter().fold(worst, |m, &x| m.max(x));
            strip.put_pixel(i, j, image::Rgb([srgb(e[0]), srgb(e[1]), srgb(e[2])]));
            strip.put_pixel(
                i + img.width(),
                j,
                image::Rgb([srgb(10.0 * d[0]), srgb(10.0 * d[1]), srgb(10.0 * d[2])]),
            );
            strip.put_pixel(
                i + 2 * img.width(),
                j,
                image::Rgb([srgb(a[0]), srgb(a[1]), srgb(a[2])]),
            );
        }
    }
    if worst > 1e-4 {
        let fail = dir.join(format!("{name}.fail.png"));
        strip.save(&fail).unwrap();
        panic!(
            "{name}: max abs difference {worst:e} > 1e-4; wrote {}",
            fail.display()
        );
    }
}

/// The paper's torus field (§8) on a small Kuhn lattice.
#[test]
fn torus_reference_image() {
    let mesh = kuhn_mesh(8, -1.0, 1.0, 0.0, 0);
    let values: Vec<f64> = mesh
        .points
        .iter()
        .map(|p| {
            let d2 = ((p.x * p.x + p.y * p.y).sqrt() - 0.5).powi(2) + p.z * p.z;
            (-d2 / 0.1).exp()
        })
        .collect();
    let tf = TransferFunction::new(
        vec![Band::new([0.1, 1.01], [1.0, 0.6, 0.25], [0.0, 1.0])],
        6.0,
        ColorMode::Constant,
    )
    .unwrap();
    let cam = RefCamera {
        eye: DVec3::new(0.73, -4.14, 2.6),
        target: DVec3::ZERO,
        up: DVec3::Z,
        fov_y: Some(30.0),
        ortho_height: 0.0,
        width: 64,
        height: 64,
    };
    let order = tet_order(&mesh, Viewpoint::Eye(cam.eye));
    let img = render(
        &mesh,
        &values,
        &order,
        &cam.camera(),
        &tf,
        &RenderOptions::default(),
    )
    .unwrap()
    .image;
    check_against_marcher(&img, &cam, &mesh, &values, &tf);
    check_reference("torus_small", &img);
}

/// Every pixel against the independent ray marcher (as in `reference.rs`: step 2e-4,
/// tolerance 2e-3 per channel and in alpha), and the image not empty.
fn check_against_marcher(
    img: &Image,
    cam: &RefCamera,
    mesh: &tetcloud_geom::TetMesh,
    values: &[f64],
    tf: &TransferFunction,
) {
    let mut field = TetLocator::new(mesh, values);
    let (mut worst, mut lit) = (0.0f64, 0);
    for j in 0..cam.height {
        for i in 0..cam.width {
            let (o, d) = cam.ray(i, j);
            let (c, t) = march(&mut field, tf, o, d, 2e-4);
            let a_ref = 1.0 - (t[0] + t[1] + t[2]) / 3.0;
            worst = worst.max((img.alpha(i, j) - a_ref).abs());
            let got = img.color(i, j);
            for k in 0..3 {
                worst = worst.max((got[k] - c[k]).abs());
            }
            lit += usize::from(a_ref > 0.1);
        }
    }
    eprintln!("reference image vs marcher: max abs error {worst:e}, {lit} pixels with alpha > 0.1");
    assert!(worst <= 2e-3, "max abs error against the marcher {worst:e}");
    assert!(lit > 200, "only {lit} pixels with alpha > 0.1");
}
