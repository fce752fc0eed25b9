//! Hostile input end to end (issue 12): `tetcloud render` and `tetcloud mesh` on files made to
//! break them. Each must fail with exit code 1 and a message that names the file and says
//! what was wrong (and where, when it is about a place in the file), and leave no output
//! file behind.

#![allow(clippy::unwrap_used)]

use std::path::Path;

mod common;
use common::{data, files_in, run_fails, tetcloud};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `render` (PNG and EXR) and `mesh` (VTU) on `input`, which must fail both times with
/// exit code 1; returns the two messages. The folder must hold only `keep` afterwards.
fn refused(dir: &Path, input: &Path, scene: Option<&Path>, keep: &[&str]) -> [String; 2] {
    let (png, exr, vtu) = (
        dir.join("out.png"),
        dir.join("out.exr"),
        dir.join("out.vtu"),
    );
    let mut render = tetcloud();
    render.args(["render", s(input), "-o", s(&png), "--exr", s(&exr)]);
    if let Some(scene) = scene {
        render.args(["--scene", s(scene)]);
    }
    let render = run_fails(&mut render, 1);
    let mesh = run_fails(tetcloud().args(["mesh", s(input), "-o", s(&vtu)]), 1);
    let mut expected: Vec<String> = keep.iter().map(|k| (*k).to_owned()).collect();
    expected.sort();
    assert_eq!(files_in(dir), expected, "{render}\n{mesh}");
    for m in [&render, &mesh] {
        // Reports of what was read may come first; then the error.
        let last = m.lines().rev().find(|l| l.starts_with("error: "));
        assert!(last.is_some(), "{m}");
        assert!(!m.contains("panicked"), "{m}");
    }
    [render, mesh]
}

fn write(dir: &Path, name: &str, content: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

#[test]
fn empty_file() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), "empty.csv", b"");
    for m in refused(dir.path(), &f, None, &["empty.csv"]) {
        assert!(m.contains("empty.csv: the file is empty"), "{m}");
    }
}

#[test]
fn binary_junk() {
    let dir = tempfile::tempdir().unwrap();
    // Every byte value, NULs and invalid UTF-8 included, in a scrambled order over 64 KiB.
    let junk: Vec<u8> = (0..65536u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let f = write(dir.path(), "junk.csv", &junk);
    for m in refused(dir.path(), &f, None, &["junk.csv"]) {
        // A place in the file: `junk.csv:LINE:` for text, `junk.csv: FORMAT, byte N` else.
        assert!(m.contains("junk.csv:"), "{m}");
    }
}

#[test]
fn truncated_vtk() {
    let dir = tempfile::tempdir().unwrap();
    let full = std::fs::read(data("ironprot-hipip/ironProt.vtk")).unwrap();
    let f = write(dir.path(), "truncated.vtk", &full[..10_000]);
    for m in refused(dir.path(), &f, None, &["truncated.vtk"]) {
        assert!(m.contains("truncated.vtk:"), "{m}");
    }
}

#[test]
fn nan_and_infinite_rows_name_the_row() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "nan.csv",
        b"x,y,z,f\n0,0,0,1\n1,0,0,2\n0,1,0,NaN\n0,0,1,3\n",
    );
    for m in refused(dir.path(), &f, None, &["nan.csv"]) {
        assert!(m.contains("nan.csv:4:4:") && m.contains("\"NaN\""), "{m}");
    }
    let f = write(dir.path(), "inf.csv", b"x,y,z,f\n0,0,0,1\n1,0,inf,2\n");
    for m in refused(dir.path(), &f, None, &["inf.csv", "nan.csv"]) {
        assert!(m.contains("inf.csv:3:3:") && m.contains("\"inf\""), "{m}");
    }
}

#[test]
fn one_point() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), "one.csv", b"x,y,z,f\n1,2,3,4\n");
    for m in refused(dir.path(), &f, None, &["one.csv"]) {
        assert!(m.contains("one.csv"), "{m}");
        assert!(
            m.contains("at least 4 distinct points, but the input has 1"),
            "{m}"
        );
    }
}

#[test]
fn four_coplanar_points() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "flat.csv",
        b"x,y,z,f\n0,0,5,1\n1,0,5,2\n0,1,5,3\n1,1,5,4\n",
    );
    // Coplanar points are planar data: a 2D map, not a volume. The outputs that need a
    // volume (EXR, tetrahedra in .vtu) are refused, naming what to ask for instead.
    let [render, mesh] = refused(dir.path(), &f, None, &["flat.csv"]);
    assert!(render.contains("flat.csv: planar data"), "{render}");
    assert!(render.contains("an EXR output needs 3D data"), "{render}");
    assert!(mesh.contains("flat.csv is planar data"), "{mesh}");
    assert!(mesh.contains(".vtp"), "{mesh}");
}

#[test]
fn a_million_duplicate_rows() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = b"x,y,z,f\n".to_vec();
    for _ in 0..1_000_000 {
        text.extend_from_slice(b"0.5,0.25,0.125,7\n");
    }
    let f = write(dir.path(), "million.csv", &text);
    for m in refused(dir.path(), &f, None, &["million.csv"]) {
        assert!(m.contains("million.csv"), "{m}");
        assert!(
            m.contains("at least 4 distinct points, but the input has 1"),
            "{m}"
        );
    }
}

/// Scene values that cannot make a picture are refused by key before any output is written.
#[test]
fn absurd_scene_values() {
    let dir = tempfile::tempdir().unwrap();
    let input = data("torus.csv");
    let cases: &[(&str, &str)] = &[
        ("[camera]\nwidth = 100000\nheight = 100000\n", "camera.width"),
        ("[camera]\nfov_y = 0.0\n", "camera"),
        ("[camera]\nfov_y = 180.0\n", "camera"),
        ("[camera]\northo_height = -1.0\n", "camera"),
        ("[camera]\neye = [1.0, 1.0, 1.0]\ntarget = [1.0, 1.0, 1.0]\n", "camera"),
        ("[camera]\neye = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\n", "camera"),
        ("[camera]\nsamples = 1000\n", "camera.samples"),
        ("[cloud]\ndensity_scale = -1.0\n", "cloud.density_scale"),
        ("[cloud]\ndensity_scale = nan\n", "cloud.density_scale"),
        ("[cloud]\ndensity_scale = 1e400\n", "density_scale"),
        ("[[cloud.band]]\nrange = [-1e308, 1e308]\ncolor = [1.0, 1.0, 1.0]\ndensity = [0.0, 1.0]\n", "cloud.band[0].range"),
        ("[[contour]]\nvalue = inf\ncolor = [1.0, 1.0, 1.0]\n", "contour[0].value"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1.0, 1.0, 1.0]\nshininess = 0.0\n", "contour[0].shininess"),
        ("[[light]]\ndirection = [0.0, 0.0, 0.0]\n", "light[0].direction"),
        ("[[clip]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]\n", "clip[0].normal"),
        ("[background]\nchecker = 0\n", "background.checker"),
        ("[camera]\nwidht = 10\n", "widht"),
    ];
    for (k, (scene, key)) in cases.iter().enumerate() {
        let path = write(dir.path(), &format!("scene{k}.toml"), scene.as_bytes());
        let png = dir.path().join("out.png");
        let m = run_fails(
            tetcloud().args(["render", s(&input), "--scene", s(&path), "-o", s(&png)]),
            1,
        );
        assert!(m.contains(&format!("scene{k}.toml")), "{scene}: {m}");
        assert!(m.contains(key), "{scene}: {m}");
        assert!(!m.contains("panicked"), "{m}");
        assert!(!png.exists(), "{scene}: an output was written");
        std::fs::remove_file(path).unwrap();
    }
    assert!(files_in(dir.path()).is_empty());
}
