//! End-to-end tests of the inputs `tetcloud render` and `tetcloud mesh` read: every shipped
//! lattice, grid and mesh file renders and is reported as what it is; the same data through
//! different files and paths gives the same picture (bit for bit where the cells are the same,
//! within a measured interpolation difference where they are not); corrupt files fail with a
//! message naming the detected format, exit code 1 and no output.

#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};

use common::{data, files_in, root, run_fails, run_ok, stderr, tetcloud};
use tetcloud_io::{load_any, Dataset, LoadOptions};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Renders `input` with the small test scene (96×96) to an EXR in `dir`; returns the EXR's
/// pixels (linear premultiplied RGBA, f32) and the stderr.
fn render_exr(input: &Path, dir: &Path, name: &str, extra: &[&str]) -> (Vec<[f32; 4]>, String) {
    let exr = dir.join(format!("{name}.exr"));
    let out = run_ok(
        tetcloud()
            .args(["render", s(input), "--scene", s(&root("tests/small.toml"))])
            .args(extra)
            .arg("--exr")
            .arg(&exr),
    );
    (read_exr(&exr), stderr(&out))
}

fn read_exr(path: &Path) -> Vec<[f32; 4]> {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 4]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 4]>), pos, (r, g, b, a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b, a];
        },
    )
    .unwrap();
    image.layer_data.channel_data.pixels.1
}

/// Bits of every channel, after checking that the picture shows something.
fn bits(px: &[[f32; 4]]) -> Vec<u32> {
    let covered = px.iter().filter(|p| p[3] > 0.05).count();
    assert!(covered > 500, "only {covered} pixels with alpha > 0.05");
    px.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn every_shipped_file_renders_and_is_reported_as_what_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str); 11] = [
        (
            "ironprot-hipip/ironProt.vtk",
            "legacy VTK lattice 68x68x68, uint8 \"scalars\"",
        ),
        (
            "ironprot-hipip/ironProt_68x68x68_uint8.nhdr",
            "NRRD lattice 68x68x68, uint8",
        ),
        ("neghip/neghip_66x66x66_uint8.nhdr", "NRRD lattice 66x66x66"),
        ("bucky/Bucky.nhdr", "NRRD lattice 32x32x32"),
        (
            "post-tets/post.vtk",
            "legacy VTK mesh of 2288 points and 8750 cells (8750 tetrahedra), float32 \"Pressure\"",
        ),
        ("post-tets/post_ascii.vtk", "legacy VTK mesh of 2288 points"),
        ("post-tets/post_default.vtu", "VTU mesh of 2288 points"),
        ("post-tets/post100_base64.vtu", "VTU mesh of 66 points"),
        (
            "office-flow/office.binary.vtk",
            "legacy VTK curvilinear grid 21x20x20, float32 \"scalars\"",
        ),
        (
            "disk-out-ref/disk_out_ref_hex.vtk",
            "mesh of 8499 points and 7472 cells (7472 hexahedra), float64 \"Temp\"",
        ),
        (
            "disk-out-ref/disk_out_ref_temp_cells.vtu",
            "(cell data, averaged to the points)",
        ),
    ];
    for (k, (file, want)) in cases.iter().enumerate() {
        let png = dir.path().join(format!("{k}.png"));
        let out = run_ok(
            tetcloud()
                .args([
                    "render",
                    s(&data(file)),
                    "--scene",
                    s(&root("tests/small.toml")),
                ])
                .arg("-o")
                .arg(&png),
        );
        let err = stderr(&out);
        assert!(err.contains(want), "{file}: {want:?} not in\n{err}");
        let img = image::open(&png).unwrap().to_rgb8();
        let lit = img.pixels().filter(|p| p.0.iter().any(|&c| c > 30)).count();
        assert!(lit > 200, "{file}: only {lit} lit pixels");
    }
    // The split and the order are reported.
    let (_, err) = render_exr(
        &data("disk-out-ref/disk_out_ref_hex.vtk"),
        dir.path(),
        "d",
        &[],
    );
    assert!(
        err.contains("split 7472 hexahedra") && err.contains("44832 tetrahedra"),
        "{err}"
    );
    assert!(
        err.contains("not convex") && err.contains("gap constraints"),
        "{err}"
    );
    let (_, err) = render_exr(&data("office-flow/office.binary.vtk"), dir.path(), "o", &[]);
    assert!(
        err.contains("7220 hexahedra") && err.contains("36100 tetrahedra"),
        "{err}"
    );
}

/// The same voxels from legacy VTK and NRRD, the same curvilinear grid in binary and ASCII,
/// the same tetrahedra in five encodings: the same bits.
#[test]
fn the_same_cells_from_different_files_render_bit_identically() {
    let dir = tempfile::tempdir().unwrap();
    for group in [
        &[
            "ironprot-hipip/ironProt.vtk",
            "ironprot-hipip/ironProt_68x68x68_uint8.nhdr",
        ][..],
        &[
            "office-flow/office.binary.vtk",
            "office-flow/office_ascii.vtk",
        ][..],
        &[
            "post-tets/post.vtk",
            "post-tets/post_ascii.vtk",
            "post-tets/post_default.vtu",
            "post-tets/post_raw_zlib64.vtu",
        ][..],
    ] {
        let (first, _) = render_exr(&data(group[0]), dir.path(), "a", &[]);
        for file in &group[1..] {
            let (other, _) = render_exr(&data(file), dir.path(), "b", &[]);
            assert!(
                bits(&first) == bits(&other),
                "{} and {file} differ",
                group[0]
            );
        }
    }
}

/// `tetcloud mesh` then `tetcloud render`: a point cloud's Delaunay mesh written as `.vtu` and
/// `.vtk` and read back (MPVO) renders as the point cloud itself (power sort), bit for bit;
/// so does a mesh file written back as `.vtu`.
#[test]
fn mesh_files_written_by_tetcloud_render_bit_identically() {
    let dir = tempfile::tempdir().unwrap();
    let csv = data("torus.csv");
    let (direct, _) = render_exr(&csv, dir.path(), "direct", &[]);
    for ext in ["vtu", "vtk"] {
        let mesh = dir.path().join(format!("torus.{ext}"));
        run_ok(tetcloud().args(["mesh", s(&csv), "-o", s(&mesh)]));
        let (back, err) = render_exr(&mesh, dir.path(), ext, &[]);
        assert!(err.contains("mesh of 3000 points"), "{err}");
        assert!(
            bits(&direct) == bits(&back),
            "torus.{ext} renders differently"
        );
    }
    let post = data("post-tets/post.vtk");
    let (want, _) = render_exr(&post, dir.path(), "post", &[]);
    let vtu = dir.path().join("post.vtu");
    run_ok(tetcloud().args(["mesh", s(&post), "-o", s(&vtu)]));
    let (got, _) = render_exr(&vtu, dir.path(), "post-back", &[]);
    assert!(bits(&want) == bits(&got), "post.vtu renders differently");
}

/// `tetcloud mesh` writes a lattice as its hexahedra with the value and the finite-difference
/// gradient, and a mesh's tetrahedra with theirs; both read back.
#[test]
fn mesh_writes_lattices_and_meshes_as_vtu_with_gradients() {
    let dir = tempfile::tempdir().unwrap();
    let vtu = dir.path().join("bucky.vtu");
    let out = run_ok(tetcloud().args(["mesh", s(&data("bucky/Bucky.nhdr")), "-o", s(&vtu)]));
    assert!(
        stderr(&out).contains("32768 points, 29791 boxes"),
        "{}",
        stderr(&out)
    );
    let Dataset::Lattice(lattice) =
        load_any(&data("bucky/Bucky.nhdr"), &LoadOptions::default()).unwrap()
    else {
        panic!("a lattice")
    };
    let Dataset::Mesh(mesh) = load_any(&vtu, &LoadOptions::default()).unwrap() else {
        panic!("a mesh")
    };
    assert_eq!(mesh.num_cells(), 31 * 31 * 31);
    assert!(mesh
        .cell_types
        .iter()
        .all(|&t| t == tetcloud_io::CellType::Hexahedron));
    assert_eq!(mesh.values, lattice.values);
    assert_eq!(mesh.points, lattice.points());
    let text = std::fs::read(&vtu).unwrap();
    let head = String::from_utf8_lossy(&text[..2000]);
    assert!(
        head.contains("Name=\"gradient of C60 buckyball (32^3 uint8)\" NumberOfComponents=\"3\""),
        "{head}"
    );
    // The hexahedra render like the lattice they came from? They are split into tetrahedra
    // (the smallest-id rule), so only close: here it is enough that they render.
    let (_, err) = render_exr(&vtu, dir.path(), "bucky-hex", &[]);
    assert!(err.contains("29791 hexahedra"), "{err}");
    // A legacy .vtk of a lattice is refused before writing anything.
    let vtk = dir.path().join("bucky.vtk");
    let err = run_fails(
        tetcloud().args(["mesh", s(&data("bucky/Bucky.nhdr")), "-o", s(&vtk)]),
        1,
    );
    assert!(err.contains(".vtu"), "{err}");
    assert!(!vtk.exists());
}

/// The torus field on its 17³ lattice through the lattice path (boxes, trilinear on faces,
/// linear along each ray inside a box) and through the Delaunay path (tetrahedra, linear):
/// the same picture up to the interpolation difference, measured here on the default scene
/// (linear premultiplied RGBA, 96²).
#[test]
fn lattice_and_delaunay_paths_agree_within_the_interpolation_difference() {
    let dir = tempfile::tempdir().unwrap();
    let csv = data("torus_lattice.csv");
    let (boxes, err) = render_exr(&csv, dir.path(), "boxes", &[]);
    assert!(err.contains("complete 17x17x17 lattice"), "{err}");
    let (tets, err) = render_exr(&csv, dir.path(), "tets", &["--delaunay"]);
    assert!(err.contains("4913 points") && err.contains("tets"), "{err}");
    let (mut worst, mut sum, mut n, mut peak) = (0.0f64, 0.0f64, 0usize, 0.0f64);
    for (a, b) in boxes.iter().zip(&tets) {
        for k in 0..4 {
            let d = f64::from(a[k] - b[k]).abs();
            worst = worst.max(d);
            sum += d * d;
            n += 1;
            peak = peak.max(f64::from(a[k]));
        }
    }
    let rmse = (sum / n as f64).sqrt();
    eprintln!("lattice vs Delaunay: max {worst:.4}, RMSE {rmse:.5} (peak {peak:.3})");
    // Measured: max 0.028, RMSE 0.0021, of a peak of 0.84.
    assert!(worst > 0.0, "different interpolants must differ somewhere");
    assert!(worst < 0.05 && rmse < 0.005, "max {worst}, RMSE {rmse}");
}

/// Corrupt or unreadable inputs: exit code 1, a message naming the file and the detected
/// format, no output file.
#[test]
fn corrupt_inputs_fail_with_the_detected_format_and_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, bytes: &[u8]| -> PathBuf {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    let hipip = std::fs::read(data("ironprot-hipip/ironProt.vtk")).unwrap();
    let post = std::fs::read_to_string(data("post-tets/post_ascii.vtk")).unwrap();
    let vtu = std::fs::read(data("post-tets/post100_ascii.vtu")).unwrap();
    let grid = "# vtk DataFile Version 3.0\nempty\nASCII\nDATASET STRUCTURED_POINTS\n\
                DIMENSIONS 0 4 4\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA 0\n\
                SCALARS f float\nLOOKUP_TABLE default\n";
    // A cell naming point 9999 of 2288.
    let bad_index = {
        let at = post.find("CELLS").unwrap();
        let line_end = post[at..].find('\n').unwrap() + at + 1;
        let next_end = post[line_end..].find('\n').unwrap() + line_end;
        let mut fields: Vec<&str> = post[line_end..next_end].split_whitespace().collect();
        fields[1] = "9999";
        format!(
            "{}{}{}",
            &post[..line_end],
            fields.join(" "),
            &post[next_end..]
        )
    };
    let cases: Vec<(PathBuf, &str)> = vec![
        (write("truncated.vtk", &hipip[..hipip.len() / 2]), "legacy VTK"),
        (write("bad_keyword.vtk", post.replacen("POINTS", "PIONTS", 1).as_bytes()), "legacy VTK"),
        (write("bad_count.vtk", post.replacen("CELLS 8750", "CELLS 8751", 1).as_bytes()), "legacy VTK"),
        (write("zero.vtk", grid.as_bytes()), "legacy VTK"),
        (write("index.vtk", bad_index.as_bytes()), "legacy VTK"),
        (write("cut.vtu", &vtu[..vtu.len() * 2 / 3]), "VTU"),
        (write("lost.nhdr", b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: nowhere.raw\n"), "nowhere.raw"),
        (write("short.nrrd", b"NRRD0004\ntype: uint16\ndimension: 3\nsizes: 4 4 4\nendian: big\nencoding: raw\n\n\x00\x01"), "NRRD"),
    ];
    for (input, want) in &cases {
        for cmd in ["render", "mesh"] {
            let out = dir.path().join(if cmd == "render" {
                "out.png"
            } else {
                "out.vtu"
            });
            let err = run_fails(tetcloud().args([cmd, s(input), "-o", s(&out)]), 1);
            let name = input.file_name().unwrap().to_str().unwrap();
            assert!(
                err.contains(name) && err.contains(want),
                "{cmd} {name}: {want:?} not in {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
            assert!(!out.exists(), "{cmd} {name} left {}", out.display());
        }
    }
    // --delaunay is for point clouds only.
    let err = run_fails(
        tetcloud().args([
            "render",
            s(&data("bucky/Bucky.nhdr")),
            "--delaunay",
            "-o",
            s(&dir.path().join("b.png")),
        ]),
        1,
    );
    assert!(
        err.contains("--delaunay triangulates scattered points"),
        "{err}"
    );
    let mut left = files_in(dir.path());
    left.retain(|f| f.starts_with("out") || f == "b.png");
    assert!(left.is_empty(), "{left:?}");
}
