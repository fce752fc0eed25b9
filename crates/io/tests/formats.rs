//! Format features the shipped files do not all use, on small inputs written here: every
//! sample type and byte order, gzip and ASCII NRRD, flips, skips, legacy VTK 5.1 cells, cell
//! data, skipped attribute kinds, rectilinear grids, multi-piece VTU.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::DVec3;
use tetcloud_io::{
    parse_any, CellType, Dataset, Lattice, LoadOptions, Problem, ReadError, SampleType,
    UnstructuredMesh, ValueLocation,
};

fn parse(name: &str, content: &[u8]) -> Result<Dataset, ReadError> {
    parse_any(content, Path::new(name), &LoadOptions::default())
}

fn lattice(name: &str, content: &[u8]) -> Lattice {
    match parse(name, content) {
        Ok(Dataset::Lattice(l)) => l,
        Ok(other) => panic!("{}", other.describe()),
        Err(e) => panic!("{e}"),
    }
}

fn mesh(name: &str, content: &[u8]) -> UnstructuredMesh {
    match parse(name, content) {
        Ok(Dataset::Mesh(m)) => m,
        Ok(other) => panic!("{}", other.describe()),
        Err(e) => panic!("{e}"),
    }
}

/// 24 test values that every type below can hold exactly.
fn samples() -> Vec<f64> {
    (0..24).map(|i| f64::from(i * 5 - 7 * (i % 2))).collect()
}

/// `v` in `ty`'s bytes, little- or big-endian.
fn encode(v: f64, ty: SampleType, big: bool) -> Vec<u8> {
    macro_rules! b {
        ($x:expr) => {
            if big {
                $x.to_be_bytes().to_vec()
            } else {
                $x.to_le_bytes().to_vec()
            }
        };
    }
    match ty {
        SampleType::U8 => vec![v as u8],
        SampleType::I8 => vec![v as i8 as u8],
        SampleType::I16 => b!(v as i16),
        SampleType::U16 => b!(v as u16),
        SampleType::I32 => b!(v as i32),
        SampleType::U32 => b!(v as u32),
        SampleType::I64 => b!(v as i64),
        SampleType::U64 => b!(v as u64),
        SampleType::F32 => b!(v as f32),
        SampleType::F64 => b!(v),
    }
}

const TYPES: [(SampleType, &str, &str); 8] = [
    (SampleType::U8, "uchar", "unsigned_char"),
    (SampleType::I8, "signed char", "char"),
    (SampleType::I16, "short", "short"),
    (SampleType::U16, "unsigned short", "unsigned_short"),
    (SampleType::I32, "int32", "int"),
    (SampleType::U32, "uint", "unsigned_int"),
    (SampleType::F32, "float", "float"),
    (SampleType::F64, "double", "double"),
];

#[test]
fn nrrd_every_type_and_byte_order_raw_and_gzip() {
    let values: Vec<f64> = samples().iter().map(|v| v.abs()).collect();
    for (ty, nrrd_name, _) in TYPES {
        for big in [false, true] {
            let body: Vec<u8> = values.iter().flat_map(|&v| encode(v, ty, big)).collect();
            let endian = if big { "big" } else { "little" };
            for gzip in [false, true] {
                let mut file = format!(
                    "NRRD0005\n# a comment\ntype: {nrrd_name}\ndimension: 3\nsizes: 2 3 4\n\
                     endian: {endian}\nencoding: {}\nkey:=value\n\n",
                    if gzip { "gzip" } else { "raw" }
                )
                .into_bytes();
                if gzip {
                    let mut enc =
                        flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
                    enc.write_all(&body).expect("gzip");
                    file.extend(enc.finish().expect("gzip"));
                } else {
                    file.extend(&body);
                }
                let l = lattice("v.nrrd", &file);
                assert_eq!(l.dims, [2, 3, 4]);
                assert_eq!(l.sample_type, ty);
                assert_eq!(l.values, values, "{nrrd_name} {endian} gzip={gzip}");
                assert_eq!((l.origin, l.spacing), (DVec3::ZERO, DVec3::ONE));
            }
        }
    }
}

#[test]
fn nrrd_space_directions_origin_flips_and_skips() {
    let values = samples();
    let body: Vec<u8> = values
        .iter()
        .flat_map(|&v| encode(v, SampleType::I16, false))
        .collect();
    let mut file = b"NRRD0004\ntype: int16\ndimension: 4\nsizes: 1 2 3 4\nkinds: vector domain domain domain\n\
        space: right-anterior-superior\nspace directions: none (0.5,0,0) (0,-2,0) (0,0,0.25)\n\
        space origin: (10,20,30)\nendian: little\nencoding: raw\nbyte skip: -1\n\n"
        .to_vec();
    file.extend(b"some padding the header's byte skip: -1 steps over");
    file.extend(&body);
    let l = lattice("v.nrrd", &file);
    assert_eq!(l.dims, [2, 3, 4]);
    assert_eq!(l.flipped, [false, true, false]);
    assert_eq!(l.spacing, DVec3::new(0.5, 2.0, 0.25));
    assert_eq!(l.origin, DVec3::new(10.0, 16.0, 30.0));
    // The sample at file index (i, j, k) sits at 20 − 2j in y: now at index 2 − j.
    for k in 0..4 {
        for j in 0..3 {
            for i in 0..2 {
                assert_eq!(l.values[l.index(i, 2 - j, k)], values[i + 2 * (j + 3 * k)]);
            }
        }
    }
    // Detached, with a line skip, ASCII data and a `spacings` field.
    let dir = tempfile::tempdir().expect("tempdir");
    let text: String = values.iter().map(|v| format!("{v}\n")).collect();
    std::fs::write(dir.path().join("d.txt"), format!("header line\n{text}")).expect("w");
    let header = dir.path().join("d.nhdr");
    std::fs::write(
        &header,
        "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nspacings: 1.5 2 -1\nencoding: ascii\n\
         line skip: 1\ndata file: d.txt\ncontent: density\n",
    )
    .expect("w");
    let Dataset::Lattice(d) =
        tetcloud_io::load_any(&header, &LoadOptions::default()).expect("read")
    else {
        panic!("lattice")
    };
    assert_eq!((d.dims, d.value_name.as_str()), ([4, 3, 2], "density"));
    assert_eq!(d.spacing, DVec3::new(1.5, 2.0, 1.0));
    assert_eq!(d.origin, DVec3::new(0.0, 0.0, -1.0));
    assert_eq!(d.values[d.index(0, 0, 1)], values[0]);
}

/// A binary legacy `STRUCTURED_POINTS` file of `values` as `ty`.
fn legacy_binary_points(values: &[f64], ty: &str, sample: SampleType) -> Vec<u8> {
    let mut file = format!(
        "# vtk DataFile Version 2.0\ntypes\nBINARY\nDATASET STRUCTURED_POINTS\n\
         DIMENSIONS 2 3 4\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 24\nSCALARS s {ty} 1\n\
         LOOKUP_TABLE default\n"
    )
    .into_bytes();
    file.extend(values.iter().flat_map(|&v| encode(v, sample, true)));
    file.extend(b"\n");
    file
}

#[test]
fn legacy_binary_every_sample_type() {
    let values = samples();
    for (ty, _, vtk_name) in TYPES {
        let unsigned = matches!(ty, SampleType::U8 | SampleType::U16 | SampleType::U32);
        let want: Vec<f64> = values
            .iter()
            .map(|v| if unsigned { v.abs() } else { *v })
            .collect();
        let l = lattice("t.vtk", &legacy_binary_points(&want, vtk_name, ty));
        assert_eq!(l.values, want, "{vtk_name}");
        assert_eq!(l.sample_type, ty);
    }
}

#[test]
fn legacy_ascii_structured_points_with_skipped_attributes_and_negative_spacing() {
    let file = "# vtk DataFile Version 4.2\nattributes\nASCII\n\nDATASET STRUCTURED_POINTS\n\
        DIMENSIONS 2 2 2\nORIGIN 0 0 5\nSPACING 1 1 -2\n\nPOINT_DATA 8\n\
        NORMALS n float\n0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1 0 0 1\n\
        COLOR_SCALARS c 2\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n\
        LOOKUP_TABLE mine 2\n0 0 0 1 1 1 1 1\n\
        SCALARS a double\n1 2 3 4 5 6 7 8\nMETADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1\n\n\
        TEXTURE_COORDINATES t 2 float\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n\
        SCALARS b int 1\nLOOKUP_TABLE default\n10 20 30 40 50 60 70 80\n\
        FIELD more 1\nc 1 8 float\n-1 -2 -3 -4 -5 -6 -7 -8\n";
    let l = lattice("a.vtk", file.as_bytes());
    assert_eq!((l.value_name.as_str(), l.dims), ("a", [2, 2, 2]));
    assert_eq!(l.flipped, [false, false, true]);
    assert_eq!((l.origin.z, l.spacing.z), (3.0, 2.0));
    assert_eq!(l.values, [5.0, 6.0, 7.0, 8.0, 1.0, 2.0, 3.0, 4.0]);
    for (name, first) in [("b", 50.0), ("c", -5.0)] {
        let opts = LoadOptions::default().with_value(name);
        let Ok(Dataset::Lattice(l)) = parse_any(file.as_bytes(), Path::new("a.vtk"), &opts) else {
            panic!("{name}")
        };
        assert_eq!(l.values[0], first);
    }
}

#[test]
fn legacy_rectilinear_grid_and_cell_data() {
    let file = "# vtk DataFile Version 3.0\nr\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 3 2 2\n\
        X_COORDINATES 3 float\n0 1 3\nY_COORDINATES 2 double\n0 1\nZ_COORDINATES 2 int\n0 2\n\
        CELL_DATA 2\nSCALARS heat float\nLOOKUP_TABLE default\n1 3\n";
    let Ok(Dataset::Curvilinear(g)) = parse("r.vtk", file.as_bytes()) else {
        panic!("curvilinear")
    };
    assert_eq!(g.points[g.index(2, 1, 1)], DVec3::new(3.0, 1.0, 2.0));
    assert_eq!(g.value_location, ValueLocation::CellsAveraged);
    // Points of the middle plane x = 1 touch both cells.
    assert_eq!(g.values[g.index(0, 0, 0)], 1.0);
    assert_eq!(g.values[g.index(1, 1, 1)], 2.0);
    assert_eq!(g.values[g.index(2, 0, 1)], 3.0);
}

/// Two tetrahedra and a pyramid sharing points, with cell data, in VTK 5.1's layout.
const V51: &str = "# vtk DataFile Version 5.1\nv51\nASCII\nDATASET UNSTRUCTURED_GRID\n\
    POINTS 7 double\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 0 0.5 0.5 1 9 9 9\n\
    CELLS 4 13\nOFFSETS vtktypeint64\n0 4 8 13\nCONNECTIVITY vtktypeint64\n0 1 2 3 1 4 2 3 0 1 4 2 5\n\
    CELL_TYPES 3\n10\n10\n14\nCELL_DATA 3\nSCALARS k double 1\nLOOKUP_TABLE default\n1 2 6\n";

#[test]
fn legacy_v51_cells_and_cell_data_with_an_isolated_point() {
    let e = parse("v.vtk", V51.as_bytes()).expect_err("point 6 is in no cell");
    assert!(
        matches!(e.problem(), Some(Problem::IsolatedPoint { point: 6, .. })),
        "{e}"
    );
    let fixed = V51
        .replace("POINTS 7 double", "POINTS 6 double")
        .replace(" 9 9 9", "");
    let m = mesh("v.vtk", fixed.as_bytes());
    assert_eq!(
        m.cell_types,
        [CellType::Tetra, CellType::Tetra, CellType::Pyramid]
    );
    assert_eq!(m.offsets, [0, 4, 8, 13]);
    assert_eq!(m.cell(2), [0, 1, 4, 2, 5]);
    assert_eq!(m.value_location, ValueLocation::CellsAveraged);
    // Point 0: cells 0 and 2; point 4: cells 1 and 2; point 3: cells 0 and 1.
    assert_eq!(m.values[0], 3.5);
    assert_eq!(m.values[4], 4.0);
    assert_eq!(m.values[3], 1.5);
    assert_eq!(m.values[5], 6.0);
    // The classic layout of the same cells reads the same.
    let classic = fixed.replace(
        "CELLS 4 13\nOFFSETS vtktypeint64\n0 4 8 13\nCONNECTIVITY vtktypeint64\n0 1 2 3 1 4 2 3 0 1 4 2 5\n",
        "CELLS 3 16\n4 0 1 2 3\n4 1 4 2 3\n5 0 1 4 2 5\n",
    );
    assert_eq!(
        mesh("c.vtk", classic.as_bytes()),
        UnstructuredMesh {
            path: "c.vtk".into(),
            ..m
        }
    );
}

#[test]
fn legacy_binary_v51_unstructured_grid() {
    let mut file =
        b"# vtk DataFile Version 5.1\nb\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
            .to_vec();
    for c in [0f32, 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 1.] {
        file.extend(c.to_be_bytes());
    }
    file.extend(b"\nCELLS 2 4\nOFFSETS vtktypeint64\n");
    for o in [0i64, 4] {
        file.extend(o.to_be_bytes());
    }
    file.extend(b"\nCONNECTIVITY vtktypeint64\n");
    for i in [0i64, 1, 2, 3] {
        file.extend(i.to_be_bytes());
    }
    file.extend(b"\nCELL_TYPES 1\n");
    file.extend(10i32.to_be_bytes());
    file.extend(b"\nPOINT_DATA 4\nSCALARS f double 1\nLOOKUP_TABLE default\n");
    for v in [0.5f64, 1.5, 2.5, 3.5] {
        file.extend(v.to_be_bytes());
    }
    let m = mesh("b.vtk", &file);
    assert_eq!(m.connectivity, [0, 1, 2, 3]);
    assert_eq!(m.points[3], DVec3::Z);
    assert_eq!(m.values, [0.5, 1.5, 2.5, 3.5]);
}

#[test]
fn vtu_ascii_with_two_pieces_and_voxels() {
    let piece = |z: f64, v: f64| {
        let pts: String = (0..8)
            .map(|i| {
                format!(
                    "{} {} {} ",
                    i & 1,
                    (i >> 1) & 1,
                    z + f64::from((i >> 2) & 1)
                )
            })
            .collect();
        format!(
            "<Piece NumberOfPoints=\"8\" NumberOfCells=\"1\">\n<PointData Scalars=\"s\">\n\
             <DataArray type=\"Float64\" Name=\"s\" format=\"ascii\">{}</DataArray>\n</PointData>\n\
             <Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">{pts}</DataArray></Points>\n\
             <Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4 5 6 7</DataArray>\n\
             <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">8</DataArray>\n\
             <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">11</DataArray></Cells>\n</Piece>\n",
            (0..8).map(|i| format!("{} ", v + f64::from(i))).collect::<String>()
        )
    };
    let file = format!(
        "<?xml version=\"1.0\"?>\n<!-- two voxels -->\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n\
         <UnstructuredGrid>\n{}{}</UnstructuredGrid>\n</VTKFile>\n",
        piece(0.0, 0.0),
        piece(1.0, 10.0)
    );
    let mut m = mesh("two.vtu", file.as_bytes());
    assert_eq!((m.points.len(), m.num_cells()), (16, 2));
    assert_eq!(m.cell(1), [8, 9, 10, 11, 12, 13, 14, 15]);
    assert_eq!(m.values[8], 10.0);
    assert_eq!(m.cell_types, [CellType::Voxel; 2]);
    m.voxels_to_hexahedra();
    assert_eq!(m.cell(0), [0, 1, 3, 2, 4, 5, 7, 6]);
    assert_eq!(m.cell_types, [CellType::Hexahedron; 2]);
}
