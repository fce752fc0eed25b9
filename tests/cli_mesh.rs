//! End-to-end tests of the `tetcloud` binary on the shipped data: what a user types.

use tetcloud_delaunay::{check_delaunay, check_topology};
use tetcloud_geom::TetMesh;

mod common;
use common::{data, tetcloud};

#[test]
fn mesh_writes_a_valid_delaunay_vtu_and_vtk() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["vtu", "vtk"] {
        let out = dir.path().join(format!("torus.{ext}"));
        let status = tetcloud()
            .args([
                "mesh",
                data("torus.csv").to_str().unwrap(),
                "--validate",
                "--timings",
                "-o",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let stdout = String::from_utf8_lossy(&status.stdout);
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with("triangulate: ") && l.ends_with(" s")),
            "{stdout}"
        );
        let grid = if ext == "vtu" {
            tetcloud_io::vtk::read_vtu(&out).unwrap()
        } else {
            tetcloud_io::vtk::read_legacy_vtk(&out).unwrap()
        };
        assert_eq!(grid.points.len(), 3000);
        assert_eq!(grid.values.len(), 3000);
        let mesh = TetMesh::from_tets(grid.points, grid.tets);
        check_topology(&mesh).unwrap();
        check_delaunay(&mesh).unwrap();
        // The report counts the tetrahedra and the faces on the convex hull.
        let hull_faces = mesh
            .neighbors
            .iter()
            .flatten()
            .filter(|&&n| n == tetcloud_geom::NO_NEIGHBOR)
            .count();
        let err = String::from_utf8_lossy(&status.stderr);
        let want = format!(
            "3000 points -> {} tetrahedra, {hull_faces} hull faces",
            mesh.num_tets()
        );
        assert!(err.contains(&want), "{want:?} not in {err}");
    }
}

#[test]
fn mesh_of_the_lattice_is_valid() {
    let out = tetcloud()
        .args([
            "mesh",
            data("torus_lattice.csv").to_str().unwrap(),
            "--validate",
            "--delaunay",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("4913 points"));
}

#[test]
fn bad_input_names_file_line_and_column_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("bad.csv");
    std::fs::write(&csv, "x,y,z,v\n0,0,0,1\n1,0,0,2\n0,1,zero,3\n0,0,1,4\n").unwrap();
    let out_path = dir.path().join("out.vtu");
    let out = tetcloud()
        .args(["mesh", csv.to_str().unwrap(), "-o"])
        .arg(&out_path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.csv:4:3:") && err.contains("\"zero\""),
        "{err}"
    );
    assert!(!out_path.exists());
    // Coplanar input is planar data: triangulated in 2D, written only as .vtp triangles; a
    // .vtu (tetrahedra) is refused with a typed error, not a panic, and no file.
    std::fs::write(&csv, "x,y,z,v\n0,0,0,1\n1,0,0,2\n0,1,0,3\n1,1,0,4\n").unwrap();
    let out = tetcloud()
        .args(["mesh", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("planar data: 4 points -> 2 triangles"));
    let out = tetcloud()
        .args(["mesh", csv.to_str().unwrap(), "-o"])
        .arg(&out_path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("write it to .vtp"));
    assert!(!out_path.exists());
    // Unsupported output extension is refused before any work.
    let out = tetcloud()
        .args(["mesh", data("torus.csv").to_str().unwrap(), "-o", "x.stl"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains(".vtu or .vtk"));
    // An output directory that does not exist is refused before loading anything.
    let missing = dir.path().join("missing/out.vtu");
    let out = tetcloud()
        .args(["mesh", data("torus.csv").to_str().unwrap(), "-o"])
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("does not exist") && !err.contains("loaded"),
        "{err}"
    );
}
