//! End-to-end tests of `tetcloud contour` on the shipped data: what a user types.

#![allow(clippy::unwrap_used)]

use std::collections::HashSet;

use tetcloud_isosurface::Topology;

mod common;
use common::{data, run_ok, tetcloud};

/// `V − E + F` counted directly from the triangles.
fn euler(triangles: &[[u32; 3]]) -> i64 {
    let v: HashSet<u32> = triangles.iter().flatten().copied().collect();
    let e: HashSet<(u32, u32)> = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    v.len() as i64 - e.len() as i64 + triangles.len() as i64
}

/// The torus field at 0.5 is a closed surface of genus 1 (χ = 0), in every format, with the
/// value on every vertex and normals of unit length; `--timings` prints `extract: <s> s`.
#[test]
fn torus_level_is_a_closed_genus_one_surface() {
    let dir = tempfile::tempdir().unwrap();
    let vtp = dir.path().join("torus.vtp");
    let out = run_ok(
        tetcloud()
            .args([
                "contour",
                data("torus.csv").to_str().unwrap(),
                "--level",
                "0.5",
            ])
            .args(["--timings", "-o"])
            .arg(&vtp),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("extract: ") && l.ends_with(" s")),
        "{stdout}"
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("closed 2-manifold (Euler characteristic 0), 1 component"),
        "{stderr}"
    );
    let s = tetcloud_io::vtk::read_vtp(&vtp).unwrap();
    assert!(s.triangles.len() > 1000);
    assert_eq!(euler(&s.triangles), 0);
    let t = Topology::of(&s.triangles);
    assert!(t.is_closed_manifold() && t.components == 1, "{t:?}");
    assert_eq!(s.value_name, "f");
    assert!(s.values.iter().all(|&v| v == 0.5));
    assert!(s.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-12));
    // The tube of radius 0.35·√ln 2 = 0.291 about the unit circle: area 4π²·0.291 = 11.5.
    let area: f64 = s
        .triangles
        .iter()
        .map(|t| {
            let p = t.map(|v| s.points[v as usize]);
            0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
        })
        .sum();
    assert!((area - 11.5).abs() < 0.5, "{area}");
    // Points lie near the tube (3000 samples: spacing ~0.18).
    for p in &s.points {
        let d = (((p.x * p.x + p.y * p.y).sqrt() - 1.0).powi(2) + p.z * p.z).sqrt();
        assert!((d - 0.291).abs() < 0.06, "{d}");
    }

    // PLY and OBJ carry the same surface.
    let ply = dir.path().join("torus.ply");
    let obj = dir.path().join("torus.obj");
    for path in [&ply, &obj] {
        run_ok(
            tetcloud()
                .args([
                    "contour",
                    data("torus.csv").to_str().unwrap(),
                    "--level",
                    "0.5",
                    "-o",
                ])
                .arg(path),
        );
    }
    let bytes = std::fs::read(&ply).unwrap();
    let end = bytes.windows(10).position(|w| w == b"end_header").unwrap();
    let header = String::from_utf8_lossy(&bytes[..end]);
    assert!(
        header.starts_with("ply\nformat binary_little_endian 1.0\n")
            && header.contains(&format!("element vertex {}\n", s.points.len()))
            && header.contains(&format!("element face {}\n", s.triangles.len())),
        "{header}"
    );
    let text = std::fs::read_to_string(&obj).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("v ")).count(),
        s.points.len()
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("f ")).count(),
        s.triangles.len()
    );
}

/// Several levels, one of them outside the data: a warning, and each level reported.
#[test]
fn several_levels_and_a_level_outside_the_data() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("levels.obj");
    let out = run_ok(
        tetcloud()
            .args(["contour", data("torus_lattice.csv").to_str().unwrap()])
            .args(["--level", "0.2", "--level", "0.7", "--level", "-3"])
            .args(["--gradient", "average", "-o"])
            .arg(&out_path),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning: level -3 is outside the data range"),
        "{stderr}"
    );
    assert!(
        stderr.contains("level 0.2: ") && stderr.contains("level 0.7: "),
        "{stderr}"
    );
    assert_eq!(
        stderr
            .matches("closed 2-manifold (Euler characteristic 0)")
            .count(),
        3,
        "{stderr}"
    );
    assert!(out_path.exists());
}

/// Bad output names are refused before any work; failures leave no file.
#[test]
fn errors_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let stl = dir.path().join("x.stl");
    let out = tetcloud()
        .args(["contour", "does-not-exist.csv", "--level", "0.5", "-o"])
        .arg(&stl)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    // The extension is checked first: the missing input is not even opened.
    assert!(
        err.contains(".ply") && !err.contains("does-not-exist"),
        "{err}"
    );
    assert!(!stl.exists());

    let csv = dir.path().join("flat.csv");
    std::fs::write(&csv, "x,y,z,v\n0,0,0,1\n1,0,0,2\n0,1,0,3\n1,1,0,4\n").unwrap();
    let ply = dir.path().join("flat.ply");
    let out = tetcloud()
        .args(["contour", csv.to_str().unwrap(), "--level", "2", "-o"])
        .arg(&ply)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("plane"));
    assert!(!ply.exists());

    // No --level: a usage error.
    let out = tetcloud()
        .args(["contour", data("torus.csv").to_str().unwrap(), "-o"])
        .arg(&ply)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(!ply.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "only flat.csv"
    );
}

/// Lattices are contoured on their boxes split by the odd/even rule (neighbouring boxes split
/// their shared face alike): the torus lattice's level set is one closed 2-manifold of genus
/// 1, and an NRRD file is read as the other commands read it.
#[test]
fn lattices_are_contoured_on_their_split_boxes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("torus.ply");
    let o = run_ok(
        tetcloud()
            .arg("contour")
            .arg(data("torus_lattice.csv"))
            .args(["--level", "0.5", "-o"])
            .arg(&out),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    // 16³ boxes, five tetrahedra each.
    assert!(err.contains("4913 points -> 20480 tetrahedra"), "{err}");
    assert!(
        err.contains("closed 2-manifold (Euler characteristic 0), 1 component"),
        "{err}"
    );
    let nrrd = dir.path().join("bucky.obj");
    let o = run_ok(
        tetcloud()
            .arg("contour")
            .arg(data("bucky/Bucky.nhdr"))
            .args(["--level", "150", "-o"])
            .arg(&nrrd),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("32768 points -> 148955 tetrahedra"), "{err}");
    assert!(nrrd.exists());
}
