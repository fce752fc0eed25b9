//! `load_any` on the real files shipped in `data/`: dimensions, value ranges and counts as their
//! `PROVENANCE.md` (or header) states them, and the same data read through different formats
//! or encodings giving identical arrays.

use std::path::PathBuf;

use tetcloud_geom::{lattice::kuhn_lattice, DVec3};
use tetcloud_io::vtk::{write_legacy_vtk, write_vtu};
use tetcloud_io::{
    load_any, load_csv, CellType, CsvOptions, CurvilinearGrid, Dataset, Lattice, LoadOptions,
    Problem, ReadError, SampleType, UnstructuredMesh, ValueLocation,
};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

fn load(name: &str) -> Dataset {
    load_any(&data(name), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn load_value(name: &str, value: &str) -> Result<Dataset, ReadError> {
    load_any(&data(name), &LoadOptions::default().with_value(value))
}

fn lattice(name: &str) -> Lattice {
    match load(name) {
        Dataset::Lattice(l) => l,
        other => panic!("{name}: {}", other.describe()),
    }
}

fn mesh(name: &str) -> UnstructuredMesh {
    match load(name) {
        Dataset::Mesh(m) => m,
        other => panic!("{name}: {}", other.describe()),
    }
}

fn curvilinear(name: &str) -> CurvilinearGrid {
    match load(name) {
        Dataset::Curvilinear(g) => g,
        other => panic!("{name}: {}", other.describe()),
    }
}

fn range(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// The smallest and largest index of a non-zero value along each axis.
fn nonzero_extent(l: &Lattice) -> [(usize, usize); 3] {
    let mut ext = [(usize::MAX, 0); 3];
    for k in 0..l.dims[2] {
        for j in 0..l.dims[1] {
            for i in 0..l.dims[0] {
                if l.values[l.index(i, j, k)] != 0.0 {
                    for (axis, c) in [i, j, k].into_iter().enumerate() {
                        ext[axis] = (ext[axis].0.min(c), ext[axis].1.max(c));
                    }
                }
            }
        }
    }
    ext
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn iron_protein_vtk_v1_binary_structured_points() {
    // PROVENANCE.md: 68³ uint8 with unit spacing (ASPECT_RATIO 1 1 1, ORIGIN 0 0 0), values
    // 0–255, 106,699 of 314,432 voxels non-zero, mean 13.14, every voxel within 2 of the
    // boundary 0 (the non-zero core is indices 2..65 on every axis).
    let l = lattice("ironprot-hipip/ironProt.vtk");
    assert_eq!(l.dims, [68, 68, 68]);
    assert_eq!((l.origin, l.spacing), (DVec3::ZERO, DVec3::ONE));
    assert_eq!(l.value_name, "scalars");
    assert_eq!(l.sample_type, SampleType::U8);
    assert_eq!(l.value_location, ValueLocation::Points);
    assert_eq!(l.flipped, [false; 3]);
    assert_eq!(range(&l.values), (0.0, 255.0));
    assert_eq!(l.values.iter().filter(|&&v| v != 0.0).count(), 106_699);
    assert!(
        (mean(&l.values) - 13.14).abs() < 0.005,
        "{}",
        mean(&l.values)
    );
    assert_eq!(nonzero_extent(&l), [(2, 65); 3]);
}

#[test]
fn iron_protein_nrrd_headers_describe_the_same_voxels() {
    // PROVENANCE.md: the .raw files are the VTK payload and its 64³ core [2:66] per axis.
    let vtk = lattice("ironprot-hipip/ironProt.vtk");
    let full = lattice("ironprot-hipip/ironProt_68x68x68_uint8.nhdr");
    assert_eq!(full.dims, [68, 68, 68]);
    assert_eq!(full.value_name, "ironProt (hipip) electron density");
    assert_eq!(full.values, vtk.values);
    assert!(full
        .path
        .ends_with("ironprot-hipip/ironProt_68x68x68_uint8.nhdr"));
    let core = lattice("ironprot-hipip/ironProt_core_64x64x64_uint8.nhdr");
    assert_eq!(core.dims, [64, 64, 64]);
    for k in 0..64 {
        for j in 0..64 {
            for i in 0..64 {
                assert_eq!(
                    core.values[core.index(i, j, k)],
                    vtk.values[vtk.index(i + 2, j + 2, k + 2)]
                );
            }
        }
    }
}

#[test]
fn neghip_nrrd() {
    // PROVENANCE.md: 66³ uint8, values 0–255, unit spacing, a 1-voxel zero border with
    // non-zero extent 1..64 / 1..63 / 1..64.
    let l = lattice("neghip/neghip_66x66x66_uint8.nhdr");
    assert_eq!(l.dims, [66, 66, 66]);
    assert_eq!((l.origin, l.spacing), (DVec3::ZERO, DVec3::ONE));
    assert_eq!(range(&l.values), (0.0, 255.0));
    assert_eq!(nonzero_extent(&l), [(1, 64), (1, 63), (1, 64)]);
}

#[test]
fn bucky_nrrd() {
    // PROVENANCE.md: 32³ uint8, values 0–255, mean 35.8.
    let l = lattice("bucky/Bucky.nhdr");
    assert_eq!(l.dims, [32, 32, 32]);
    assert_eq!(l.sample_type, SampleType::U8);
    assert_eq!(range(&l.values), (0.0, 255.0));
    assert!((mean(&l.values) - 35.8).abs() < 0.05, "{}", mean(&l.values));
}

#[test]
fn post_binary_with_field_blocks() {
    // PROVENANCE.md: 2,288 points, 8,750 linear tetrahedra (type 10), point scalar Pressure
    // 0.355–1.641 stored as a FIELD array, all tets positively oriented, smallest volume
    // 6.3e-7; a top-level FIELD block before POINTS.
    let m = mesh("post-tets/post.vtk");
    assert_eq!((m.points.len(), m.num_cells()), (2288, 8750));
    assert!(m.cell_types.iter().all(|&t| t == CellType::Tetra));
    assert_eq!(m.offsets.len(), 8751);
    assert_eq!(m.value_name, "Pressure");
    assert_eq!(m.sample_type, SampleType::F32);
    let (lo, hi) = range(&m.values);
    assert!(
        (0.3553..0.3554).contains(&lo) && (1.6412..1.6413).contains(&hi),
        "{lo} {hi}"
    );
    let tets = m.to_tet_mesh().expect("all tetrahedra");
    let volumes: Vec<f64> = (0..tets.num_tets()).map(|t| tets.tet_volume(t)).collect();
    let (vmin, _) = range(&volumes);
    assert!((6.25e-7..6.35e-7).contains(&vmin), "{vmin}");
}

#[test]
fn post_ascii_and_binary_are_identical() {
    // PROVENANCE.md: post_ascii.vtk is an exact ASCII rewrite (shortest float32 text).
    let binary = mesh("post-tets/post.vtk");
    let ascii = mesh("post-tets/post_ascii.vtk");
    assert_eq!(ascii.points, binary.points);
    assert_eq!(ascii.connectivity, binary.connectivity);
    assert_eq!(ascii.offsets, binary.offsets);
    assert_eq!(ascii.cell_types, binary.cell_types);
    assert_eq!(bits(&ascii.values), bits(&binary.values));
    assert_eq!(ascii.value_name, "Pressure");
}

#[test]
fn post_vtu_files_written_by_vtk_match_the_legacy_file() {
    // data/_derive/make_vtu.py: VTK's XML writer with its defaults (appended base64, zlib,
    // UInt32 headers) and with raw appended zlib data and UInt64 headers.
    let legacy = mesh("post-tets/post.vtk");
    for name in [
        "post-tets/post_default.vtu",
        "post-tets/post_raw_zlib64.vtu",
    ] {
        let m = mesh(name);
        assert_eq!(m.points, legacy.points, "{name}");
        assert_eq!(m.connectivity, legacy.connectivity, "{name}");
        assert_eq!(m.offsets, legacy.offsets, "{name}");
        assert_eq!(m.cell_types, legacy.cell_types, "{name}");
        assert_eq!(bits(&m.values), bits(&legacy.values), "{name}");
        assert_eq!(m.value_name, "Pressure");
    }
}

#[test]
fn post_first_hundred_cells_in_three_vtu_layouts() {
    // data/_derive/make_vtu.py: the first 100 cells of post.vtk, points renumbered, as inline
    // base64 binary, inline ASCII and appended base64 (uncompressed). Each cell must have the
    // same corner positions and values as in post.vtk.
    let legacy = mesh("post-tets/post.vtk");
    let mut first: Option<UnstructuredMesh> = None;
    for name in [
        "post-tets/post100_binary.vtu",
        "post-tets/post100_ascii.vtu",
        "post-tets/post100_base64.vtu",
    ] {
        let m = mesh(name);
        assert_eq!((m.points.len(), m.num_cells()), (66, 100), "{name}");
        for c in 0..100 {
            for (&a, &b) in m.cell(c).iter().zip(legacy.cell(c)) {
                assert_eq!(
                    m.points[a as usize], legacy.points[b as usize],
                    "{name} {c}"
                );
                assert_eq!(
                    m.values[a as usize], legacy.values[b as usize],
                    "{name} {c}"
                );
            }
        }
        if let Some(f) = &first {
            assert_eq!(&m.points, &f.points);
            assert_eq!(bits(&m.values), bits(&f.values));
        }
        first = Some(m);
    }
}

#[test]
fn office_structured_grid_binary_and_ascii() {
    // PROVENANCE.md: 21×20×20 curvilinear grid (8,400 points), point scalars −3.87..0.72 and
    // velocity VECTORS (skipped); office_ascii.vtk is an exact ASCII rewrite.
    let binary = curvilinear("office-flow/office.binary.vtk");
    let ascii = curvilinear("office-flow/office_ascii.vtk");
    for g in [&binary, &ascii] {
        assert_eq!(g.dims, [21, 20, 20]);
        assert_eq!(g.points.len(), 8400);
        assert_eq!(g.value_name, "scalars");
        let (lo, hi) = range(&g.values);
        assert!(
            (-3.8696..-3.8695).contains(&lo) && (0.7185..0.7186).contains(&hi),
            "{lo} {hi}"
        );
    }
    assert_eq!(ascii.points, binary.points);
    assert_eq!(bits(&ascii.values), bits(&binary.values));
    let e = load_value("office-flow/office.binary.vtk", "vectors").expect_err("3 components");
    assert!(
        matches!(e.problem(), Some(Problem::NotScalar { components: 3, .. })),
        "{e}"
    );
}

#[test]
fn disk_out_ref_hexahedra_and_field_arrays() {
    // PROVENANCE.md: 8,499 points, 7,472 hexahedra (type 12), SCALARS Temp 293–913 K, VECTORS
    // V, then FIELD arrays Pres, AsH3, GaMe3, CH4, H2.
    let m = mesh("disk-out-ref/disk_out_ref_hex.vtk");
    assert_eq!((m.points.len(), m.num_cells()), (8499, 7472));
    assert!(m.cell_types.iter().all(|&t| t == CellType::Hexahedron));
    assert_eq!(m.connectivity.len(), 8 * 7472);
    assert_eq!(m.value_name, "Temp");
    let (lo, hi) = range(&m.values);
    assert!(
        (293.0..293.2).contains(&lo) && (913.1..913.2).contains(&hi),
        "{lo} {hi}"
    );
    assert!(m.to_tet_mesh().is_none());
    for name in ["Pres", "AsH3", "GaMe3", "CH4", "H2"] {
        let Ok(Dataset::Mesh(f)) = load_value("disk-out-ref/disk_out_ref_hex.vtk", name) else {
            panic!("{name}");
        };
        assert_eq!((f.value_name.as_str(), f.values.len()), (name, 8499));
        assert_eq!(f.connectivity, m.connectivity);
    }
    let e = load_value("disk-out-ref/disk_out_ref_hex.vtk", "Temperature").expect_err("missing");
    let text = e.to_string();
    assert!(
        text.contains("legacy VTK: there is no data array named \"Temperature\""),
        "{text}"
    );
    for name in ["Temp", "V", "Pres", "AsH3", "GaMe3", "CH4", "H2"] {
        assert!(text.contains(&format!("\"{name}\"")), "{text}");
    }
}

#[test]
fn cell_data_becomes_the_mean_over_each_points_cells() {
    // data/_derive/make_vtu.py: VTK's vtkPointDataToCellData turned Temp into cell data (the
    // mean of each hexahedron's 8 point values) and dropped the point data. Reading it back
    // must give, at each point, the mean over its cells of those cell means.
    let points = mesh("disk-out-ref/disk_out_ref_hex.vtk");
    let cells = mesh("disk-out-ref/disk_out_ref_temp_cells.vtu");
    assert_eq!(cells.value_location, ValueLocation::CellsAveraged);
    assert_eq!(cells.connectivity, points.connectivity);
    let cell_means: Vec<f64> = (0..points.num_cells())
        .map(|c| {
            points
                .cell(c)
                .iter()
                .map(|&p| points.values[p as usize])
                .sum::<f64>()
                / 8.0
        })
        .collect();
    let mut sum = vec![0.0; points.points.len()];
    let mut count = vec![0.0; points.points.len()];
    for (c, &v) in cell_means.iter().enumerate() {
        for &p in points.cell(c) {
            sum[p as usize] += v;
            count[p as usize] += 1.0;
        }
    }
    for (p, (&s, &n)) in sum.iter().zip(&count).enumerate() {
        let want = s / n;
        assert!(
            (cells.values[p] - want).abs() <= 1e-12 * want,
            "point {p}: {} vs {want}",
            cells.values[p]
        );
    }
}

#[test]
fn torus_lattice_csv_is_detected_as_a_lattice() {
    let l = lattice("torus_lattice.csv");
    assert_eq!(l.dims, [17, 17, 17]);
    assert_eq!(l.origin, DVec3::new(-1.6, -1.6, -0.8));
    assert!((l.spacing - DVec3::new(0.2, 0.2, 0.1)).abs().max_element() < 1e-15);
    // The file is in x-fastest order already, so the values keep their order.
    let cloud = load_csv(&data("torus_lattice.csv"), &CsvOptions::default()).expect("csv");
    assert_eq!(bits(&l.values), bits(&cloud.values));
    assert_eq!(l.value_name, "f");
    // Each lattice point lies within rounding of the file's coordinates.
    for (n, p) in cloud.points.iter().enumerate() {
        let q = l.point(n % 17, (n / 17) % 17, n / 289);
        assert!((q - *p).abs().max_element() <= 4e-16, "{p} {q}");
    }
    assert!(matches!(load("torus.csv"), Dataset::Points(_)));
    let off = LoadOptions {
        detect_csv_lattice: false,
        ..LoadOptions::default()
    };
    assert!(matches!(
        load_any(&data("torus_lattice.csv"), &off),
        Ok(Dataset::Points(_))
    ));
}

#[test]
fn tetcloud_mesh_output_reads_back_through_load_any() {
    let tets = kuhn_lattice(
        [3, 2, 2],
        DVec3::new(0.1, 0.25, 1.0 / 3.0),
        DVec3::splat(-1.0),
    );
    let values: Vec<f64> = tets.points.iter().map(|p| p.x * p.y - p.z / 7.0).collect();
    let dir = tempfile::tempdir().expect("tempdir");
    for name in ["m.vtu", "m.vtk"] {
        let path = dir.path().join(name);
        if name.ends_with("vtu") {
            write_vtu(&path, &tets, &values, "f (x)").expect("write");
        } else {
            write_legacy_vtk(&path, &tets, &values, "f").expect("write");
        }
        let Dataset::Mesh(m) = load_any(&path, &LoadOptions::default()).expect("read") else {
            panic!("a mesh")
        };
        assert_eq!(m.points, tets.points);
        assert_eq!(m.to_tet_mesh().expect("tets"), tets);
        assert_eq!(bits(&m.values), bits(&values));
        assert_eq!(m.sample_type, SampleType::F64);
    }
}

#[test]
fn every_provenance_licence_link_resolves() {
    for folder in [
        "ironprot-hipip",
        "neghip",
        "bucky",
        "post-tets",
        "office-flow",
        "disk-out-ref",
    ] {
        let text = std::fs::read_to_string(data(&format!("{folder}/PROVENANCE.md")))
            .unwrap_or_else(|e| panic!("{folder}: {e}"));
        let links: Vec<&str> = text
            .split('`')
            .filter(|s| s.starts_with("../_licenses/"))
            .collect();
        assert!(
            !links.is_empty() || text.contains("../_licenses/"),
            "{folder}"
        );
        for link in links {
            let file = data(folder).join(link.trim_end_matches('/'));
            if link.ends_with('/') {
                assert!(file.is_dir(), "{folder}: {link}");
            } else {
                assert!(file.is_file(), "{folder}: {link}");
            }
        }
    }
    for licence in [
        "NVIDIA-cuda-samples.LICENSE.txt",
        "pyvista-vtk-data.LICENSE.txt",
        "pyvista-vtk-data.VTK-Copyright.txt",
    ] {
        assert!(data(&format!("_licenses/{licence}")).is_file(), "{licence}");
    }
}
