//! End-to-end tests of planar data: `tetcloud planar` maps and `tetcloud mesh` triangles, on
//! the shipped planar file (no z column) and on 3D points in a tilted plane.

#![allow(clippy::unwrap_used)]

mod common;
use common::{data, files_in, run_fails, run_ok, stderr, tetcloud};

use tetcloud_geom::DVec3;

/// Points in the tilted plane z = (x + 2y)/4 + 10 (integer multiples of 4: exactly coplanar),
/// value 3x − y, as a CSV.
fn tilted_csv(dir: &std::path::Path) -> std::path::PathBuf {
    let mut text = String::from("x,y,z,f\n");
    for k in 0..120i32 {
        let (x, y) = (4 * ((k * 37) % 41 - 20), 4 * ((k * 13) % 29 - 14));
        let (x, y) = (f64::from(x), f64::from(y));
        text += &format!("{x},{y},{},{}\n", (x + 2.0 * y) / 4.0 + 10.0, 3.0 * x - y);
    }
    let path = dir.join("tilted.csv");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn planar_maps_the_shipped_planar_file() {
    let dir = tempfile::tempdir().unwrap();
    for (method, out) in [("natural", "nn.png"), ("linear", "lin.png")] {
        let png = dir.path().join(out);
        let run = run_ok(
            tetcloud()
                .args(["planar"])
                .arg(data("thermal-probes/probes_shallowest_xy.csv"))
                .args(["--interpolation", method, "-o"])
                .arg(&png),
        );
        let err = stderr(&run);
        assert!(err.contains("no z column: planar data"), "{err}");
        assert!(err.contains(&format!("({method} interpolation)")), "{err}");
        let image = image::open(&png).unwrap().to_rgb8();
        assert_eq!(image.width(), 900);
        // The hottest samples (270 °C, the top of the range) show viridis' yellow end.
        assert!(image
            .pixels()
            .any(|p| p[0] > 230 && p[1] > 210 && p[2] < 80));
        // Its coolest values, dark violet.
        assert!(image.pixels().any(|p| p[0] > 55
            && p[0] < 80
            && p[1] < 30
            && p[2] > 70
            && p[2] < 100));
    }
}

/// `tetcloud planar` on the shipped planar probes with scene `scene`, writing `png`.
fn planar_probes_with(scene: &std::path::Path, png: &std::path::Path) -> std::process::Command {
    let mut cmd = tetcloud();
    cmd.arg("planar")
        .arg(data("thermal-probes/probes_shallowest_xy.csv"))
        .arg("--scene")
        .arg(scene)
        .arg("-o")
        .arg(png);
    cmd
}

#[test]
fn planar_takes_scene_bands_contours_and_size() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(
        &scene,
        "[camera]\nwidth = 400\nheight = 300\n[cloud]\n[[cloud.band]]\nrange = [100.0, 200.0]\ncolor = [1.0, 0.0, 0.0]\ndensity = [1.0, 1.0]\n[[contour]]\nvalue = 150.0\ncolor = [0.0, 0.0, 1.0]\n[background]\ncolor = [0.0, 1.0, 0.0]\n",
    )
    .unwrap();
    let png = dir.path().join("banded.png");
    run_ok(&mut planar_probes_with(&scene, &png));
    let image = image::open(&png).unwrap().to_rgb8();
    assert_eq!(image.dimensions(), (400, 300));
    // The band is pure red, the background pure green (outside the band and the hull).
    assert!(image.pixels().any(|p| p.0 == [255, 0, 0]));
    assert!(image.pixels().any(|p| p.0 == [0, 255, 0]));
    // The blue isoline at 150.
    assert!(image.pixels().any(|p| p[2] > 200 && p[0] < 60 && p[1] < 60));
}

#[test]
fn tilted_coplanar_points_are_mapped_and_triangulated() {
    let dir = tempfile::tempdir().unwrap();
    let csv = tilted_csv(dir.path());
    let png = dir.path().join("tilted.png");
    run_ok(tetcloud().arg("planar").arg(&csv).arg("-o").arg(&png));
    assert!(image::open(&png).is_ok());
    // The same points refuse a 3D mesh, but triangulate into a .vtp.
    let vtu = dir.path().join("tilted.vtu");
    let err = run_fails(tetcloud().arg("mesh").arg(&csv).arg("-o").arg(&vtu), 1);
    assert!(err.contains("write it to .vtp"), "{err}");
    let vtp = dir.path().join("tilted.vtp");
    let run = run_ok(tetcloud().arg("mesh").arg(&csv).arg("-o").arg(&vtp));
    assert!(stderr(&run).contains("planar data:"), "{}", stderr(&run));
    let back = tetcloud_io::vtk::read_vtp(&vtp).unwrap();
    assert_eq!(back.value_name, "f");
    assert!(back.triangles.len() > 100);
    let n = DVec3::new(1.0, 2.0, -4.0).normalize();
    for (p, v) in back.points.iter().zip(&back.values) {
        // Vertices are the input points themselves, with their values.
        assert_eq!(p.z, (p.x + 2.0 * p.y) / 4.0 + 10.0);
        assert_eq!(*v, 3.0 * p.x - p.y);
    }
    for t in &back.triangles {
        let [a, b, c] = t.map(|v| back.points[v as usize]);
        // Counter-clockwise about the written normal, which is the plane's.
        let normal = back.normals[t[0] as usize];
        assert!((normal.dot(n).abs() - 1.0).abs() < 1e-12);
        assert!((b - a).cross(c - a).dot(normal) > 0.0);
    }
}

#[test]
fn planar_refuses_volumes_and_bad_outputs_without_leaving_files() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("torus.png");
    let err = run_fails(
        tetcloud()
            .arg("planar")
            .arg(data("torus.csv"))
            .arg("-o")
            .arg(&png),
        1,
    );
    assert!(err.contains("not planar"), "{err}");
    let err = run_fails(
        tetcloud()
            .arg("planar")
            .arg(data("thermal-probes/probes_shallowest_xy.csv"))
            .arg("-o")
            .arg(dir.path().join("map.jpg")),
        1,
    );
    assert!(err.contains(".png"), "{err}");
    let err = run_fails(
        tetcloud()
            .arg("mesh")
            .arg(data("torus.csv"))
            .arg("-o")
            .arg(dir.path().join("torus.vtp")),
        1,
    );
    assert!(err.contains("spans a volume"), "{err}");
    // The map reads the scene's legend label too, and checks it.
    let scene = dir.path().join("blank.toml");
    std::fs::write(&scene, "[cloud]\nlabel = \"\"\n").unwrap();
    let err = run_fails(&mut planar_probes_with(&scene, &png), 1);
    assert!(err.contains("cloud.label must not be blank"), "{err}");
    std::fs::remove_file(&scene).unwrap();
    assert!(
        files_in(dir.path()).is_empty(),
        "{:?}",
        files_in(dir.path())
    );
}
