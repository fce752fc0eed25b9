//! Reading binary lattice bodies: legacy VTK `STRUCTURED_POINTS` (big-endian) and NRRD (raw
//! little-endian, and gzip), parsed from memory by `parse_any`, so the rate is the reader's,
//! not the disk's. Issue 10's target: at least 200 MB/s of body. The shipped `post.vtk`
//! (binary unstructured grid) is timed too. Run with
//! `cargo bench -p tetcloud-io --bench read_binary`; criterion prints MiB/s per input.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_io::{parse_any, Dataset, LoadOptions};

const N: usize = 128;

fn samples_f32() -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    (0..N * N * N).map(|_| rng.gen_range(-1.0..1.0)).collect()
}

fn legacy(ty: &str, body: &[u8]) -> Vec<u8> {
    let mut file = format!(
        "# vtk DataFile Version 3.0\nbench\nBINARY\nDATASET STRUCTURED_POINTS\n\
         DIMENSIONS {N} {N} {N}\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA {}\n\
         SCALARS f {ty} 1\nLOOKUP_TABLE default\n",
        N * N * N
    )
    .into_bytes();
    file.extend_from_slice(body);
    file.push(b'\n');
    file
}

fn nrrd(ty: &str, encoding: &str, body: &[u8]) -> Vec<u8> {
    let mut file = format!(
        "NRRD0004\ntype: {ty}\ndimension: 3\nsizes: {N} {N} {N}\nendian: little\n\
         encoding: {encoding}\n\n"
    )
    .into_bytes();
    file.extend_from_slice(body);
    file
}

fn bench_read(c: &mut Criterion) {
    let values = samples_f32();
    let be: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    let le: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let bytes: Vec<u8> = values.iter().map(|v| ((v + 1.0) * 127.0) as u8).collect();
    let gz = {
        use std::io::Write;
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        enc.write_all(&le).expect("gzip");
        enc.finish().expect("gzip")
    };
    let post = std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/post-tets/post.vtk"),
    )
    .expect("data/post-tets/post.vtk");
    let inputs: [(&str, &str, Vec<u8>, usize); 5] = [
        ("vtk_float32_128^3", "b.vtk", legacy("float", &be), be.len()),
        (
            "vtk_uint8_128^3",
            "b.vtk",
            legacy("unsigned_char", &bytes),
            bytes.len(),
        ),
        (
            "nrrd_raw_float32_128^3",
            "b.nrrd",
            nrrd("float", "raw", &le),
            le.len(),
        ),
        (
            "nrrd_gzip_float32_128^3",
            "b.nrrd",
            nrrd("float", "gzip", &gz),
            le.len(),
        ),
        (
            "vtk_post_unstructured",
            "post.vtk",
            post.clone(),
            post.len(),
        ),
    ];
    let mut group = c.benchmark_group("read_binary");
    group.sample_size(10);
    for (name, file_name, file, body) in &inputs {
        group.throughput(Throughput::Bytes(*body as u64));
        group.bench_function(*name, |b| {
            b.iter(|| {
                let d = parse_any(
                    black_box(file),
                    Path::new(file_name),
                    &LoadOptions::default(),
                )
                .expect("parse");
                assert!(matches!(d, Dataset::Lattice(_) | Dataset::Mesh(_)));
                d
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench_read);
criterion_main!(benches);
