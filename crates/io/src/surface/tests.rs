//! Round trips of the three surface writers through independent readers (ply-rs-bw's parser,
//! the VTP reader, a hand-written OBJ parser, and Python's `meshio` when it is installed),
//! validation, and all-or-nothing writes.

use std::path::Path;
use std::process::Command;

use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{PropertyAccess, PropertyAccessResult};
use proptest::prelude::*;
use tetcloud_geom::DVec3;

use super::*;
use crate::vtk::read_vtp;

/// An octahedron with unit normals, value 0.25, and awkward coordinates.
fn octahedron() -> (Vec<DVec3>, Vec<DVec3>, Vec<f64>, Vec<[u32; 3]>) {
    let c = DVec3::new(0.1, -1e-7, 12345.678);
    let dirs = [
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let positions = dirs.iter().map(|&d| c + d * 0.3).collect();
    let triangles = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    (positions, dirs.to_vec(), vec![0.25; 6], triangles)
}

fn view<'a>(p: &'a [DVec3], n: &'a [DVec3], v: &'a [f64], t: &'a [[u32; 3]]) -> SurfaceView<'a> {
    SurfaceView {
        positions: p,
        normals: n,
        values: v,
        value_name: "f <&> \"x\"",
        triangles: t,
    }
}

#[derive(Default)]
struct PlyVertex([f32; 7]);

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self::default()
    }
    fn set_float(&mut self, name: &str, value: f32) -> PropertyAccessResult {
        match ["x", "y", "z", "nx", "ny", "nz", "value"]
            .iter()
            .position(|&p| p == name)
        {
            Some(k) => {
                self.0[k] = value;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::Ignored,
        }
    }
}

#[derive(Default)]
struct PlyFace(Vec<i32>);

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self::default()
    }
    fn set_list_int(&mut self, name: &str, value: Vec<i32>) -> PropertyAccessResult {
        if name != "vertex_indices" {
            return PropertyAccessResult::Ignored;
        }
        self.0 = value;
        PropertyAccessResult::Set
    }
}

/// Reads a PLY file back with ply-rs-bw's parser.
fn read_ply(path: &Path) -> (Vec<[f32; 7]>, Vec<Vec<i32>>, String) {
    let file = std::fs::File::open(path).expect("open");
    let mut reader = Reader::new(std::io::BufReader::new(file));
    let vertex_parser = Parser::<PlyVertex>::new();
    let header = vertex_parser.read_header(&mut reader).expect("header");
    let vertices = vertex_parser
        .read_payload_for_element(&mut reader, &header.elements["vertex"], &header)
        .expect("vertices");
    let faces = Parser::<PlyFace>::new()
        .read_payload_for_element(&mut reader, &header.elements["face"], &header)
        .expect("faces");
    (
        vertices.into_iter().map(|v| v.0).collect(),
        faces.into_iter().map(|f| f.0).collect(),
        format!("{:?}", header.encoding),
    )
}

/// Parses the OBJ subset the writer produces.
fn read_obj(path: &Path) -> (Vec<DVec3>, Vec<DVec3>, Vec<[u32; 3]>) {
    let text = std::fs::read_to_string(path).expect("read");
    let (mut v, mut vn, mut f) = (Vec::new(), Vec::new(), Vec::new());
    for line in text.lines() {
        let mut words = line.split_whitespace();
        let vec3 = |w: &mut std::str::SplitWhitespace<'_>| {
            let c: Vec<f64> = w.map(|x| x.parse().expect("number")).collect();
            assert_eq!(c.len(), 3, "{line}");
            DVec3::new(c[0], c[1], c[2])
        };
        match words.next() {
            Some("v") => v.push(vec3(&mut words)),
            Some("vn") => vn.push(vec3(&mut words)),
            Some("f") => {
                let ids: Vec<u32> = words
                    .map(|w| {
                        let (a, b) = w.split_once("//").expect("a//a");
                        assert_eq!(a, b);
                        a.parse::<u32>().expect("id") - 1
                    })
                    .collect();
                f.push([ids[0], ids[1], ids[2]]);
            }
            Some(w) if w.starts_with('#') => {}
            other => panic!("unexpected OBJ line {other:?}"),
        }
    }
    (v, vn, f)
}

#[test]
fn ply_reads_back_through_ply_rs_bw() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("oct.ply");
    let (p, n, v, t) = octahedron();
    write_ply(&path, &view(&p, &n, &v, &t)).expect("write");
    let (vertices, faces, encoding) = read_ply(&path);
    assert_eq!(encoding, "BinaryLittleEndian");
    assert_eq!(vertices.len(), 6);
    for (k, row) in vertices.iter().enumerate() {
        let expect = [p[k].x, p[k].y, p[k].z, n[k].x, n[k].y, n[k].z, v[k]].map(|x| x as f32);
        assert_eq!(*row, expect);
    }
    let back: Vec<[u32; 3]> = faces
        .iter()
        .map(|f| [f[0] as u32, f[1] as u32, f[2] as u32])
        .collect();
    assert_eq!(back, t);
    let bytes = std::fs::read(&path).expect("read");
    let header_end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .expect("header");
    let header = std::str::from_utf8(&bytes[..header_end]).expect("ascii");
    assert!(
        header.contains("element vertex 6\nproperty float x\n"),
        "{header}"
    );
    assert!(
        header.contains("property float value\nelement face 8\n"),
        "{header}"
    );
    assert!(
        header.contains("property list uchar int vertex_indices"),
        "{header}"
    );
    // 7 floats per vertex, 1 + 3 × 4 bytes per face.
    assert_eq!(bytes.len() - header_end - 11, 6 * 28 + 8 * 13);
}

#[test]
fn vtp_round_trips_bit_for_bit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("oct.vtp");
    let (p, n, v, t) = octahedron();
    write_vtp_checked(&path, &view(&p, &n, &v, &t));
    let back = read_vtp(&path).expect("read back");
    let bits = |x: &[DVec3]| -> Vec<[u64; 3]> {
        x.iter().map(|p| p.to_array().map(f64::to_bits)).collect()
    };
    assert_eq!(bits(&back.points), bits(&p));
    assert_eq!(bits(&back.normals), bits(&n));
    assert_eq!(back.values, v);
    assert_eq!(back.triangles, t);
    assert_eq!(back.value_name, "f <&> \"x\"");
    let text = String::from_utf8_lossy(&std::fs::read(&path).expect("read")).into_owned();
    assert!(text.contains("<VTKFile type=\"PolyData\""));
    assert!(text.contains("Normals=\"Normals\""));
    assert!(text.contains("NumberOfPolys=\"8\""));
}

fn write_vtp_checked(path: &Path, s: &SurfaceView<'_>) {
    write_surface(path, s).expect("write");
}

#[test]
fn obj_reads_back_exactly() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("oct.obj");
    let (p, n, v, t) = octahedron();
    write_surface(&path, &view(&p, &n, &v, &t)).expect("write");
    let (bp, bn, bt) = read_obj(&path);
    assert_eq!(bp, p);
    assert_eq!(bn, n);
    assert_eq!(bt, t);
    let text = std::fs::read_to_string(&path).expect("read");
    assert!(text.contains("# isovalues: 0.25\n"), "{text}");
}

#[test]
fn bad_input_leaves_no_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (p, n, v, t) = octahedron();
    for ext in ["ply", "vtp", "obj"] {
        let path = dir.path().join(format!("bad.{ext}"));
        let err = write_surface(&path, &view(&p, &n[1..], &v, &t)).unwrap_err();
        assert!(matches!(err, SurfaceError::LengthMismatch { .. }), "{err}");
        let mut nan = p.clone();
        nan[2].y = f64::NAN;
        let err = write_surface(&path, &view(&nan, &n, &v, &t)).unwrap_err();
        assert!(
            matches!(
                err,
                SurfaceError::NonFinite {
                    what: "position",
                    index: 2,
                    ..
                }
            ),
            "{err}"
        );
        let mut bad = t.clone();
        bad[3][1] = 6;
        let err = write_surface(&path, &view(&p, &n, &v, &bad)).unwrap_err();
        assert!(
            err.to_string().contains("triangle 3 refers to vertex 6"),
            "{err}"
        );
        assert!(!path.exists());
    }
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
    let err = write_surface(&dir.path().join("x.stl"), &view(&p, &n, &v, &t)).unwrap_err();
    assert!(err.to_string().contains(".ply"), "{err}");
    let err = write_surface(&dir.path().join("missing/x.ply"), &view(&p, &n, &v, &t)).unwrap_err();
    assert!(matches!(err, SurfaceError::Io { .. }), "{err}");
}

#[test]
fn empty_surfaces_are_valid_files() {
    let dir = tempfile::tempdir().expect("tempdir");
    for ext in ["ply", "vtp", "obj"] {
        let path = dir.path().join(format!("empty.{ext}"));
        write_surface(&path, &view(&[], &[], &[], &[])).expect("write");
    }
    let (v, f, _) = read_ply(&dir.path().join("empty.ply"));
    assert!(v.is_empty() && f.is_empty());
    assert_eq!(
        read_vtp(&dir.path().join("empty.vtp"))
            .expect("read")
            .points
            .len(),
        0
    );
}

/// Runs `python3 -c script args…` if `python3` can import `module`; `None` (with a loud
/// message) where it cannot.
fn python_with(module: &str, test: &str, script: &str, args: &[String]) -> Option<String> {
    let probe = Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!("SKIPPED {test}: python3 cannot import {module}");
        return None;
    }
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(args)
        .output()
        .expect("python3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Python's `meshio` (where installed) reads the PLY and OBJ files back to the same arrays
/// (it has no VTP reader).
#[test]
fn meshio_reads_ply_and_obj() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (p, n, v, t) = octahedron();
    let script = r#"
import sys, meshio
for path in sys.argv[1:]:
    m = meshio.read(path)
    tri = [c.data for c in m.cells if c.type == "triangle"][0]
    print(path.rsplit(".", 1)[1], len(m.points), len(tri),
          " ".join(str(int(x)) for x in tri.flatten()), repr(float(m.points[0][2])))
"#;
    let mut args = Vec::new();
    for ext in ["ply", "obj"] {
        let path = dir.path().join(format!("oct.{ext}"));
        write_surface(&path, &view(&p, &n, &v, &t)).expect("write");
        args.push(path.to_string_lossy().into_owned());
    }
    let Some(stdout) = python_with("meshio", "meshio_reads_ply_and_obj", script, &args) else {
        return;
    };
    let ids: Vec<String> = t.iter().flatten().map(u32::to_string).collect();
    let ids = ids.join(" ");
    assert!(
        stdout.contains(&format!("ply 6 8 {ids} {:?}\n", f64::from(p[0].z as f32))),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!("obj 6 8 {ids} {:?}\n", p[0].z)),
        "{stdout}"
    );
}

/// VTK's own `vtkXMLPolyDataReader` (Python `vtk`, where installed) reads the VTP file with
/// its normals and active scalar.
#[test]
fn vtk_reads_vtp() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (p, n, v, t) = octahedron();
    let path = dir.path().join("oct.vtp");
    write_surface(&path, &view(&p, &n, &v, &t)).expect("write");
    let script = r#"
import sys, vtk
r = vtk.vtkXMLPolyDataReader()
r.SetFileName(sys.argv[1])
r.Update()
d = r.GetOutput()
pd = d.GetPointData()
ids = vtk.vtkIdList()
tris = []
for c in range(d.GetNumberOfCells()):
    d.GetCellPoints(c, ids)
    tris += [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
print(d.GetNumberOfPoints(), d.GetNumberOfPolys(), " ".join(map(str, tris)),
      repr(d.GetPoint(0)[2]), pd.GetScalars().GetName(), pd.GetScalars().GetValue(0),
      pd.GetNormals().GetTuple3(1))
"#;
    let args = [path.to_string_lossy().into_owned()];
    let Some(stdout) = python_with("vtk", "vtk_reads_vtp", script, &args) else {
        return;
    };
    let ids: Vec<String> = t.iter().flatten().map(u32::to_string).collect();
    let expect = format!(
        "6 8 {} {:?} f <&> \"x\" 0.25 (-1.0, 0.0, 0.0)\n",
        ids.join(" "),
        p[0].z
    );
    assert_eq!(stdout, expect);
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(32, 0x5u64 << 40 | 0xface))]

    /// Random surfaces of any size round-trip through VTP bit for bit, through PLY as `f32`.
    #[test]
    fn random_surfaces_round_trip(
        coords in proptest::collection::vec(-1e6..1e6f64, 3..300),
        picks in proptest::collection::vec(any::<u32>(), 0..200),
    ) {
        let p: Vec<DVec3> = coords.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        let nv = p.len() as u32;
        let n: Vec<DVec3> = p.iter().map(|q| q.normalize_or(DVec3::Z)).collect();
        let v: Vec<f64> = p.iter().map(|q| q.x - q.y).collect();
        let t: Vec<[u32; 3]> = picks.chunks_exact(3).map(|c| [c[0] % nv, c[1] % nv, c[2] % nv]).collect();
        let dir = tempfile::tempdir().expect("tempdir");
        let s = view(&p, &n, &v, &t);
        let vtp = dir.path().join("s.vtp");
        write_surface(&vtp, &s).expect("write");
        let back = read_vtp(&vtp).expect("read");
        prop_assert_eq!(&back.points, &p);
        prop_assert_eq!(&back.values, &v);
        prop_assert_eq!(&back.triangles, &t);
        let ply = dir.path().join("s.ply");
        write_surface(&ply, &s).expect("write");
        let (rows, faces, _) = read_ply(&ply);
        prop_assert_eq!(rows.len(), p.len());
        for (row, q) in rows.iter().zip(&p) {
            prop_assert_eq!(row[..3].to_vec(), vec![q.x as f32, q.y as f32, q.z as f32]);
        }
        let faces: Vec<[u32; 3]> = faces.iter().map(|f| [f[0] as u32, f[1] as u32, f[2] as u32]).collect();
        prop_assert_eq!(faces, t.clone());
        let obj = dir.path().join("s.obj");
        write_surface(&obj, &s).expect("write");
        let (op, on, ot) = read_obj(&obj);
        prop_assert_eq!(op, p.clone());
        prop_assert_eq!(on, n.clone());
        prop_assert_eq!(ot, t);
    }
}
