//! Round trips through both VTK writers and readers, validation, and all-or-nothing writes.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;
use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};

use super::*;
use crate::Location;

fn unit_tet() -> TetMesh {
    TetMesh {
        points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        tets: vec![[0, 1, 2, 3]],
        neighbors: vec![[NO_NEIGHBOR; 4]],
    }
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn bits(points: &[DVec3]) -> Vec<[u64; 3]> {
    points
        .iter()
        .map(|p| p.to_array().map(f64::to_bits))
        .collect()
}

#[test]
fn legacy_file_has_the_documented_layout() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tet.vtk");
    let mesh = TetMesh {
        points: vec![
            DVec3::new(0.1, -0.0, 1e-300),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 0.0, 12345.678),
        ],
        ..unit_tet()
    };
    write_legacy_vtk(&path, &mesh, &[1.0, 2.5, -3.0, 1e20], "temperature (C)").expect("write");
    let text = std::fs::read_to_string(&path).expect("read");
    assert_eq!(
        text,
        "# vtk DataFile Version 3.0\n\
         tetcloud tetrahedral mesh\n\
         ASCII\n\
         DATASET UNSTRUCTURED_GRID\n\
         POINTS 4 double\n\
         0.1 -0.0 1e-300\n\
         1.0 0.0 0.0\n\
         0.0 1.0 0.0\n\
         0.0 0.0 12345.678\n\
         CELLS 1 5\n\
         4 0 1 2 3\n\
         CELL_TYPES 1\n\
         10\n\
         POINT_DATA 4\n\
         SCALARS temperature_(C) double 1\n\
         LOOKUP_TABLE default\n\
         1.0\n\
         2.5\n\
         -3.0\n\
         1e20\n"
    );
    let back = read_legacy_vtk(&path).expect("read back");
    assert_eq!(bits(&back.points), bits(&mesh.points));
    assert_eq!(back.value_name, "temperature_(C)");
}

#[test]
fn vtu_header_names_tetra_cells_and_the_scalar() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tet.vtu");
    write_vtu(&path, &unit_tet(), &[0.0; 4], "a<b & \"c\"").expect("write");
    let bytes = std::fs::read(&path).expect("read");
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(1500)]).into_owned();
    for needle in [
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">",
        "<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">",
        "<PointData Scalars=\"a&lt;b &amp; &quot;c&quot;\">",
        "Name=\"connectivity\"",
        "Name=\"offsets\"",
        "Name=\"types\"",
        "<AppendedData encoding=\"raw\">",
    ] {
        assert!(head.contains(needle), "missing {needle:?} in\n{head}");
    }
    assert!(bytes.ends_with(b"</AppendedData>\n</VTKFile>\n"));
    let back = read_vtu(&path).expect("read back");
    assert_eq!(back.value_name, "a<b & \"c\"");
    assert_eq!(back.tets, [[0, 1, 2, 3]]);
}

#[test]
fn write_mesh_picks_the_format_by_extension() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mesh = unit_tet();
    let values = [1.0, 2.0, 3.0, 4.0];
    for (name, format) in [("a.vtu", MeshFormat::Vtu), ("b.VTK", MeshFormat::LegacyVtk)] {
        let path = dir.path().join(name);
        write_mesh(&path, &mesh, &values, "f").expect("write");
        let head = std::fs::read(&path).expect("read");
        let back = match format {
            MeshFormat::Vtu => {
                assert!(head.starts_with(b"<?xml"));
                read_vtu(&path)
            }
            MeshFormat::LegacyVtk => {
                assert!(head.starts_with(b"# vtk DataFile Version 3.0\n"));
                read_legacy_vtk(&path)
            }
        }
        .expect("read back");
        assert_eq!(back.values, values);
    }
    let bad = dir.path().join("c.ply");
    let e = write_mesh(&bad, &mesh, &values, "f").expect_err("unknown extension");
    assert!(
        matches!(e, WriteError::UnsupportedExtension { .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains(".vtu"), "{e}");
    let e = write_mesh(&dir.path().join("noext"), &mesh, &values, "f").expect_err("no ext");
    assert!(
        matches!(e, WriteError::UnsupportedExtension { .. }),
        "{e:?}"
    );
    assert_eq!(files_in(dir.path()), ["a.vtu", "b.VTK"]);
}

#[test]
fn inconsistent_input_is_rejected_before_any_file_is_made() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut bad_vertex = unit_tet();
    bad_vertex.tets[0][2] = 4;
    let mut nan_point = unit_tet();
    nan_point.points[1].y = f64::NAN;
    let cases: [(TetMesh, Vec<f64>, &str); 4] = [
        (unit_tet(), vec![0.0; 3], "has 4 points but 3 values"),
        (bad_vertex, vec![0.0; 4], "tetrahedron 0 refers to vertex 4"),
        (nan_point, vec![0.0; 4], "point 1 is not finite"),
        (
            unit_tet(),
            vec![0.0, f64::INFINITY, 0.0, 0.0],
            "value 1 is not finite",
        ),
    ];
    for (mesh, values, message) in &cases {
        for name in ["m.vtu", "m.vtk"] {
            let path = dir.path().join(name);
            let e = write_mesh(&path, mesh, values, "f").expect_err("invalid");
            assert!(e.to_string().contains(message), "{e}");
        }
    }
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn a_failed_write_leaves_no_file_and_keeps_the_old_one() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("out.vtk");
    // Failing from the start: nothing appears.
    let e = crate::atomic_write(&path, |w| {
        w.write_all(b"half a file")?;
        Err(std::io::Error::other("disk full"))
    })
    .expect_err("fails");
    assert_eq!(e.to_string(), "disk full");
    assert!(files_in(dir.path()).is_empty());
    // Failing over an existing file: it is left as it was.
    std::fs::write(&path, "old").expect("write");
    let _ = crate::atomic_write(&path, |w| {
        w.write_all(b"new but broken")?;
        Err(std::io::Error::other("encoder error"))
    })
    .expect_err("fails");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "old");
    assert_eq!(files_in(dir.path()), ["out.vtk"]);
    // A success replaces it.
    crate::atomic_write(&path, |w| w.write_all(b"new")).expect("write");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "new");
    assert_eq!(files_in(dir.path()), ["out.vtk"]);
}

#[test]
fn a_panicking_writer_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("p.png");
    let result = std::panic::catch_unwind(|| {
        let _ = crate::atomic_write(&path, |w| {
            w.write_all(b"x")?;
            panic!("writer panicked");
        });
    });
    assert!(result.is_err());
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn writing_into_a_missing_directory_is_an_io_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("no/such/dir/m.vtu");
    let e = write_vtu(&path, &unit_tet(), &[0.0; 4], "f").expect_err("missing dir");
    assert!(matches!(e, WriteError::Io { .. }), "{e:?}");
    assert!(e.to_string().starts_with("could not write "), "{e}");
}

#[test]
fn a_bare_file_name_gets_its_temporary_file_in_the_current_directory() {
    use crate::atomic::directory_of;
    assert_eq!(directory_of(Path::new("m.vtk")), Path::new("."));
    assert_eq!(directory_of(Path::new("out/m.vtk")), Path::new("out"));
    assert_eq!(directory_of(Path::new("/m.vtk")), Path::new("/"));
}

#[test]
fn readers_reject_other_files_with_a_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.vtk");
    std::fs::write(
        &path,
        "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n",
    )
    .expect("w");
    let e = read_legacy_vtk(&path).expect_err("polydata");
    assert!(
        matches!(
            e,
            ReadError::Format {
                at: Location::Line(4),
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("UNSTRUCTURED_GRID"), "{e}");

    // A hexahedron is read by the general reader, but is not a tetrahedron.
    write_legacy_vtk(&path, &unit_tet(), &[0.0; 4], "f").expect("write");
    let text = std::fs::read_to_string(&path).expect("read");
    std::fs::write(&path, text.replace("\n10\n", "\n12\n")).expect("w");
    let e = read_legacy_vtk(&path).expect_err("hexahedron");
    assert!(
        e.to_string()
            .contains("cell 0 is a VTK_HEXAHEDRON and needs 8 points, but it has 4"),
        "{e}"
    );
    assert!(
        matches!(
            e,
            ReadError::Format {
                at: Location::Line(10),
                ..
            }
        ),
        "{e:?}"
    );

    let vtu = dir.path().join("bad.vtu");
    std::fs::write(&vtu, "<VTKFile/>").expect("w");
    assert!(matches!(read_vtu(&vtu), Err(ReadError::Format { .. })));
    let e = read_vtu(&dir.path().join("none.vtu")).expect_err("missing");
    assert!(matches!(e, ReadError::Io { .. }), "{e:?}");
}

fn config(cases: u32, seed: u64) -> ProptestConfig {
    tetcloud_testkit::proptest_config(cases, seed)
}

/// Finite doubles of every magnitude, including subnormals and signed zeros.
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
        -1.0..1.0,
    ]
}

fn arb_mesh() -> impl Strategy<Value = (TetMesh, Vec<f64>)> {
    (4usize..40).prop_flat_map(|n| {
        let ids = 0..n as u32;
        (
            prop::collection::vec((any_finite(), any_finite(), any_finite()), n),
            prop::collection::vec(any_finite(), n),
            prop::collection::vec([ids.clone(), ids.clone(), ids.clone(), ids], 0..60),
        )
            .prop_map(|(coords, values, tets)| {
                let mesh = TetMesh {
                    points: coords
                        .into_iter()
                        .map(|(x, y, z)| DVec3::new(x, y, z))
                        .collect(),
                    neighbors: vec![[NO_NEIGHBOR; 4]; tets.len()],
                    tets,
                };
                (mesh, values)
            })
    })
}

proptest! {
    #![proptest_config(config(150, 0x0076_7475))]

    #[test]
    fn both_formats_round_trip_bit_exactly((mesh, values) in arb_mesh(), name in "[a-zA-Z_][a-zA-Z0-9_]{0,12}") {
        let dir = tempfile::tempdir().expect("tempdir");
        for file in ["m.vtu", "m.vtk"] {
            let path = dir.path().join(file);
            write_mesh(&path, &mesh, &values, &name).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let back = if file.ends_with("vtu") { read_vtu(&path) } else { read_legacy_vtk(&path) }
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(bits(&back.points), bits(&mesh.points));
            prop_assert_eq!(&back.tets, &mesh.tets);
            prop_assert_eq!(
                back.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                values.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            prop_assert_eq!(&back.value_name, &name);
        }
    }
}
