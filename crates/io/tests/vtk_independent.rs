//! The VTK writers checked by something other than their own readers: a `.vtu` compared byte
//! for byte with a file derived by hand from the VTK XML format, and both formats read by
//! meshio (Python), an independent implementation. The meshio test needs `python3` (or
//! `$TETCLOUD_PYTHON`) with meshio importable — `.ci/run` installs it — and is skipped, with a
//! message on stderr, where it is not.

use std::path::Path;
use std::process::Command;

use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
use tetcloud_io::vtk::{write_legacy_vtk, write_vtu};

/// Two positive tets sharing the face (1, 2, 3), with coordinates that are not short
/// decimals (so a reader that loses bits would show it).
fn two_tets() -> (TetMesh, Vec<f64>) {
    let points = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(1.0 / 3.0 + 0.5, 2.0 / 3.0, 1e-300),
    ];
    let tets = vec![[0, 1, 2, 3], [1, 4, 2, 3]];
    let mesh = TetMesh {
        points,
        tets,
        neighbors: vec![[NO_NEIGHBOR; 4]; 2],
    };
    for t in 0..2 {
        assert!(mesh.tet_volume(t) > 0.0, "tet {t} must be positive");
    }
    (mesh, vec![-1.5, 0.0, std::f64::consts::PI, 1e20, 5e-324])
}

/// The `.vtu` of one unit tet, derived by hand from the VTK XML format: the header with the
/// appended-data offsets (each block is an 8-byte `UInt64` length and the data: 4 values →
/// 8 + 32 = 40, so points at 40; 12 coordinates → 8 + 96, so connectivity at 144; 4 `Int64`
/// → 8 + 32, so offsets at 184; one `Int64` → 8 + 8, so types at 200), then `_` and the raw
/// little-endian blocks.
#[test]
fn vtu_of_one_tet_matches_bytes_derived_by_hand() {
    let mesh = TetMesh {
        points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        tets: vec![[0, 1, 2, 3]],
        neighbors: vec![[NO_NEIGHBOR; 4]],
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tet.vtu");
    write_vtu(&path, &mesh, &[0.5, 1.0, 2.0, 4.0], "f").expect("write");
    let mut want = String::from(
        r#"<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <UnstructuredGrid>
    <Piece NumberOfPoints="4" NumberOfCells="1">
      <PointData Scalars="f">
        <DataArray type="Float64" Name="f" NumberOfComponents="1" format="appended" offset="0"/>
      </PointData>
      <Points>
        <DataArray type="Float64" Name="Points" NumberOfComponents="3" format="appended" offset="40"/>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="appended" offset="144"/>
        <DataArray type="Int64" Name="offsets" format="appended" offset="184"/>
        <DataArray type="UInt8" Name="types" format="appended" offset="200"/>
      </Cells>
    </Piece>
  </UnstructuredGrid>
  <AppendedData encoding="raw">
   _"#,
    )
    .into_bytes();
    let mut block = |len: u64, data: &[u8]| {
        want.extend_from_slice(&len.to_le_bytes());
        want.extend_from_slice(data);
    };
    // 0.5, 1, 2, 4 as little-endian IEEE 754 doubles: exponent bytes 0x3FE0, 0x3FF0, 0x4000,
    // 0x4010 in the two top bytes, zero mantissa.
    let double = |top: [u8; 2]| [0, 0, 0, 0, 0, 0, top[1], top[0]];
    let values: Vec<u8> = [[0x3F, 0xE0], [0x3F, 0xF0], [0x40, 0x00], [0x40, 0x10]]
        .into_iter()
        .flat_map(double)
        .collect();
    block(32, &values);
    let (zero, one) = ([0u8; 8], double([0x3F, 0xF0]));
    let points: Vec<u8> = [
        [zero, zero, zero],
        [one, zero, zero],
        [zero, one, zero],
        [zero, zero, one],
    ]
    .concat()
    .concat();
    block(96, &points);
    let int64 = |v: u8| [v, 0, 0, 0, 0, 0, 0, 0];
    block(32, &[int64(0), int64(1), int64(2), int64(3)].concat());
    block(8, &int64(4));
    block(1, &[10]); // VTK_TETRA
    want.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    let got = std::fs::read(&path).expect("read");
    if got != want {
        let at = got.iter().zip(&want).take_while(|(a, b)| a == b).count();
        panic!(
            "the .vtu differs from the hand-derived bytes at byte {at} (lengths {} and {}):\n{}",
            got.len(),
            want.len(),
            String::from_utf8_lossy(&got[at.saturating_sub(40)..(at + 40).min(got.len())])
        );
    }
}

/// Reads `path` with meshio and prints, one per line: the points (`repr` of each float, which
/// round-trips exactly), the cell blocks with their connectivity, the point data.
const MESHIO_SCRIPT: &str = r#"
import sys, meshio
m = meshio.read(sys.argv[1])
print("points", len(m.points))
for p in m.points:
    print(" ".join(repr(float(x)) for x in p))
for block in m.cells:
    print("cells", block.type, len(block.data))
    for c in block.data:
        print(" ".join(str(int(v)) for v in c))
for name in sorted(m.point_data):
    print("data", name)
    for v in m.point_data[name].reshape(-1):
        print(repr(float(v)))
"#;

/// The Python to use: `$TETCLOUD_PYTHON`, else `python3`; `None` (with the reason) where
/// meshio cannot be imported.
fn python_with_meshio() -> Result<String, String> {
    let python = std::env::var("TETCLOUD_PYTHON").unwrap_or_else(|_| "python3".to_string());
    match Command::new(&python).args(["-c", "import meshio"]).output() {
        Ok(out) if out.status.success() => Ok(python),
        Ok(out) => Err(format!(
            "{python} cannot import meshio: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        )),
        Err(e) => Err(format!("cannot run {python}: {e}")),
    }
}

/// What meshio's reading of `path` must print for `mesh` and `values` named `name`.
fn expected_listing(mesh: &TetMesh, values: &[f64], name: &str) -> String {
    // Python's repr of a float: shortest round-trip digits, like Rust's `{:?}`, but with an
    // exponent written `e-300` / `e+20` and no `.0` before it.
    let repr = |x: f64| {
        let s = format!("{x:?}");
        match s.split_once('e') {
            Some((m, e)) => {
                let m = m.strip_suffix(".0").unwrap_or(m);
                let (sign, digits) = e.strip_prefix('-').map_or(("+", e), |d| ("-", d));
                format!("{m}e{sign}{digits:0>2}")
            }
            None => s,
        }
    };
    let mut out = format!("points {}\n", mesh.points.len());
    for p in &mesh.points {
        out += &format!("{} {} {}\n", repr(p.x), repr(p.y), repr(p.z));
    }
    out += &format!("cells tetra {}\n", mesh.tets.len());
    for t in &mesh.tets {
        out += &format!("{} {} {} {}\n", t[0], t[1], t[2], t[3]);
    }
    out += &format!("data {name}\n");
    for &v in values {
        out += &format!("{}\n", repr(v));
    }
    out
}

fn read_with_meshio(python: &str, path: &Path) -> String {
    let out = Command::new(python)
        .args(["-c", MESHIO_SCRIPT])
        .arg(path)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "meshio failed on {}: {}",
        path.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn meshio_reads_both_formats_exactly() {
    let python = match python_with_meshio() {
        Ok(p) => p,
        Err(why) => {
            eprintln!("SKIPPED meshio_reads_both_formats_exactly: {why} (pip install meshio)");
            return;
        }
    };
    let (mesh, values) = two_tets();
    let dir = tempfile::tempdir().expect("tempdir");
    let want = expected_listing(&mesh, &values, "temperature");
    for name in ["mesh.vtu", "mesh.vtk"] {
        let path = dir.path().join(name);
        if name.ends_with(".vtu") {
            write_vtu(&path, &mesh, &values, "temperature").expect("write");
        } else {
            write_legacy_vtk(&path, &mesh, &values, "temperature").expect("write");
        }
        let got = read_with_meshio(&python, &path);
        assert_eq!(got, want, "{name} as meshio reads it");
    }
}

#[test]
fn python_float_repr_is_what_the_listing_expects() {
    // The expected listing's float formatting, on the cases the mesh uses.
    let (mesh, values) = two_tets();
    let listing = expected_listing(&mesh, &values, "v");
    for needle in [
        "0.8333333333333333 0.6666666666666666 1e-300\n",
        "\n1e+20\n",
        "\n5e-324\n",
        "\n3.141592653589793\n",
        "\n-1.5\n",
        "0.0 0.0 0.0\n",
    ] {
        assert!(listing.contains(needle), "{needle:?} not in\n{listing}");
    }
}
