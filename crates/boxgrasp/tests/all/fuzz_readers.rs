//! Fuzz-style tests on stable Rust (issue 15 part 4; `cargo fuzz` is not installed here): every
//! reader (PLY ascii and binary, PCD ascii, binary and compressed, STL ascii and binary, OBJ,
//! XYZ, SHL) on files mutated by a seeded RNG (byte changes, inserts, deletions, repeated and
//! swapped chunks, numbers changed in text), from small files made here and from the real
//! kettle files. Each run must give an error or valid records, never a panic.

use crate::support::shared_data;

use std::panic::{AssertUnwindSafe, catch_unwind};

use boxgrasp::input::{FormatError, Records, obj, pcd, ply, shl, stl, xyz};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

type Reader = fn(&[u8]) -> Result<Records, FormatError>;

fn reader_of(extension: &str) -> Option<Reader> {
    Some(match extension {
        "ply" => ply::read_bytes as Reader,
        "pcd" => pcd::read_bytes,
        "stl" => stl::read_bytes,
        "obj" => obj::read_bytes,
        "xyz" => xyz::read_bytes,
        "shl" => shl::read_bytes,
        _ => return None,
    })
}

/// One random mutation of `bytes`.
fn mutate(rng: &mut ChaCha8Rng, bytes: &mut Vec<u8>) {
    let n = bytes.len().max(1);
    let at = rng.random_range(0..n).min(bytes.len());
    match rng.random_range(0..7) {
        0 if !bytes.is_empty() => {
            let last = bytes.len() - 1;
            bytes[at.min(last)] = rng.random();
        }
        1 => {
            let chunk: Vec<u8> = (0..rng.random_range(1..9)).map(|_| rng.random()).collect();
            bytes.splice(at..at, chunk);
        }
        2 => {
            let end = (at + rng.random_range(1..64)).min(bytes.len());
            bytes.drain(at..end);
        }
        3 => {
            // A chunk repeated in place (counts and data fall out of step).
            let end = (at + rng.random_range(1..256)).min(bytes.len());
            let chunk = bytes[at..end].to_vec();
            bytes.splice(at..at, chunk);
        }
        4 => {
            // Text numbers made large, negative, or not numbers at all.
            let token: &[u8] = [&b"4294967296"[..], b"-1", b"1e308", b"nan", b"-0", b"99999999999"]
                [rng.random_range(0..6)];
            let end = (at + rng.random_range(0..4)).min(bytes.len());
            bytes.splice(at..end, token.iter().copied());
        }
        5 if bytes.len() > 2 => {
            let other = rng.random_range(0..bytes.len());
            let (a, b) = (at.min(bytes.len() - 1), other);
            bytes.swap(a, b);
        }
        _ => bytes.truncate(at),
    }
}

/// An error, or records whose triangles index their points.
fn check(name: &str, read: Reader, bytes: &[u8]) {
    let result = catch_unwind(AssertUnwindSafe(|| read(bytes)));
    let Ok(result) = result else {
        let path = std::env::temp_dir().join(format!("boxgrasp-fuzz-crash-{name}"));
        std::fs::write(&path, bytes).unwrap();
        panic!("{name}: the reader panicked; the input is in {}", path.display());
    };
    if let Ok(records) = result {
        let n = records.positions.len();
        for t in &records.triangles {
            assert!(t.iter().all(|&i| (i as usize) < n), "{name}: triangle {t:?} of {n} points");
        }
    }
}

fn fuzz(name: &str, read: Reader, seed_file: &[u8], runs: usize, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..runs {
        let mut bytes = seed_file.to_vec();
        for _ in 0..rng.random_range(1..5) {
            mutate(&mut rng, &mut bytes);
        }
        check(name, read, &bytes);
    }
}

fn small_files() -> Vec<(&'static str, Vec<u8>)> {
    let mut binary_ply =
        b"ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty double x\n\
                           property double y\nproperty double z\nelement face 2\n\
                           property list uchar uint vertex_indices\nend_header\n"
            .to_vec();
    for c in [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0] {
        binary_ply.extend_from_slice(&c.to_be_bytes());
    }
    for face in [[0u32, 1, 2], [0, 2, 3]] {
        binary_ply.push(3);
        binary_ply.extend(face.iter().flat_map(|i| i.to_be_bytes()));
    }
    let mut binary_pcd = b"VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n\
                           COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n"
        .to_vec();
    binary_pcd.extend((0..12).flat_map(|i| (i as f32).to_le_bytes()));
    vec![
        ("ply", b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n4 0 1 2 3\n".to_vec()),
        ("ply", binary_ply),
        ("pcd", binary_pcd),
        ("stl", b"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n".to_vec()),
        ("obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 2//1 3//1\nf -1 -2 -3 -4\n".to_vec()),
        ("xyz", b"# points\n0 0 0\n1,0,0\n0 1 0 0.5 0.5 0.5\n".to_vec()),
        ("shl", b"3\n0 0 0\n1 0 0\n0 1 0\n".to_vec()),
    ]
}

#[test]
fn mutated_small_files_give_an_error_or_valid_records() {
    for (i, (extension, bytes)) in small_files().into_iter().enumerate() {
        let read = reader_of(extension).unwrap();
        assert!(read(&bytes).is_ok(), "{extension} {i}: the undamaged file must read");
        fuzz(&format!("small-{i}.{extension}"), read, &bytes, 3000, i as u64);
    }
}

#[test]
fn mutated_real_files_give_an_error_or_valid_records() {
    let Some(dir) = shared_data::shared_data("formats") else { return };
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let mut fuzzed = 0;
    for (i, path) in files.iter().enumerate() {
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let Some(read) = reader_of(extension) else { continue };
        let bytes = std::fs::read(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        fuzz(&name, read, &bytes, 60, 1000 + i as u64);
        fuzzed += 1;
    }
    assert_eq!(fuzzed, 12, "every kettle file of shared/data/formats");
}
