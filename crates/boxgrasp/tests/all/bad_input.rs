//! Bad input: every case is a one-line error naming the file and what is wrong, never a panic,
//! a hang or a giant allocation. The inputs are made here.

use crate::support::scratch::scratch_dir;
use std::path::PathBuf;

use boxgrasp::Vec3;
use boxgrasp::input::{self, LoadOptions, Units, UpAxis};

/// Write `bytes` to a fresh file named `name` in this test run's temporary folder.
fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = scratch_dir("bad-input");
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Load `path` with `options`, expect an error, check it is one line naming the file and
/// containing `expected`; return the message.
fn error_with(path: &std::path::Path, options: &LoadOptions, expected: &str) -> String {
    let source = path.to_str().unwrap();
    let message = match input::load(source, options) {
        Ok(loaded) => {
            panic!("{source}: read {} points, expected an error", loaded.object.points.len())
        }
        Err(e) => e.to_string(),
    };
    assert!(!message.contains('\n'), "more than one line: {message}");
    assert!(message.contains(source), "does not name the file: {message}");
    assert!(message.contains(expected), "expected `{expected}` in: {message}");
    message
}

fn error(path: &std::path::Path, expected: &str) -> String {
    error_with(path, &LoadOptions::default(), expected)
}

/// A tetrahedron's corners plus `extra` lines, as XYZ text.
fn points_text(points: &[[f64; 3]]) -> String {
    points.iter().map(|p| format!("{} {} {}\n", p[0], p[1], p[2])).collect()
}

fn binary_ply(vertices: u64, faces: u64, vertex_rows: &[[f32; 3]]) -> Vec<u8> {
    let mut bytes = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {vertices}\nproperty float x\n\
         property float y\nproperty float z\nelement face {faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    for v in vertex_rows {
        for c in v {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    bytes
}

const TETRA: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];

fn pcd_header(points: u64, data: &str) -> String {
    format!(
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n\
         WIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n"
    )
}

#[test]
fn missing_empty_and_unknown_files() {
    let missing = std::env::temp_dir().join("boxgrasp-no-such-dir/none.ply");
    error(&missing, "no such file");
    for extension in ["ply", "pcd", "stl", "obj", "xyz", "shl"] {
        error(&file(&format!("empty.{extension}"), b""), "empty");
    }
    error(&file("mesh.foo", b"1 2 3\n"), "unknown extension `.foo`");
    error(&file("noextension", b"1 2 3\n"), "no file extension");
}

#[test]
fn unknown_builtin_lists_the_builtins() {
    let message = input::load("builtin:teapot", &LoadOptions::default()).unwrap_err().to_string();
    assert!(message.contains("builtin:teapot") && message.contains("builtin:mug"), "{message}");
    let list = input::load("builtin:list", &LoadOptions::default()).unwrap_err().to_string();
    assert!(list.contains("builtin:pot") && list.contains("builtin:bowl"), "{list}");
}

#[test]
fn ply_headers_that_lie_about_counts() {
    // More vertices claimed than bytes present, binary and ascii, and a count of 10^12.
    error(&file("short.ply", &binary_ply(5, 0, &TETRA)), "truncated");
    error(&file("huge.ply", &binary_ply(1_000_000_000_000, 0, &TETRA)), "1000000000000");
    let ascii = "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n\
                 property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
    error(&file("huge_ascii.ply", ascii.as_bytes()), "1000000000000");
    // Faces claimed but missing.
    error(&file("no_faces.ply", &binary_ply(4, 1000, &TETRA)), "face");
    // An element without properties cannot hold 10^12 rows.
    let empty_element = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n\
                         property float y\nproperty float z\nelement nothing 1000000000000\n\
                         end_header\n";
    let mut bytes = empty_element.as_bytes().to_vec();
    bytes.extend(TETRA.iter().flatten().flat_map(|c| c.to_le_bytes()));
    error(&file("empty_element.ply", &bytes), "no properties");
}

#[test]
fn ply_truncated_and_malformed() {
    let mut bytes = binary_ply(4, 0, &TETRA);
    bytes.truncate(bytes.len() - 6);
    error(&file("cut.ply", &bytes), "truncated");
    // A face list that runs past the end of the file.
    let mut bytes = binary_ply(4, 1, &TETRA);
    bytes.push(200);
    bytes.extend_from_slice(&0i32.to_le_bytes());
    error(&file("cut_face.ply", &bytes), "face");
    let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
                property float z\nend_header\n0 0 0\n1 zero 0\n0 1 0\n0 0 1\n";
    error(&file("text.ply", text.as_bytes()), "vertex");
    error(&file("garbage.ply", &[0xff, 0x00, 0x13, 0x37, 0x42]), "not a PLY file");
    error(&file("no_end.ply", b"ply\nformat ascii 1.0\nelement vertex 4\n"), "end_header");
    // A face pointing past the vertices.
    let mut bytes = binary_ply(4, 1, &TETRA);
    bytes.push(3);
    for i in [0i32, 1, 9] {
        bytes.extend_from_slice(&i.to_le_bytes());
    }
    error(&file("bad_index.ply", &bytes), "outside the 4 vertices");
    let no_xyz =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float a\nend_header\n1\n2\n3\n4\n";
    error(&file("no_xyz.ply", no_xyz.as_bytes()), "no `x` property");
}

#[test]
fn pcd_headers_that_lie_about_counts() {
    for encoding in ["ascii", "binary", "binary_compressed"] {
        let mut bytes = pcd_header(1_000_000_000_000, encoding).into_bytes();
        bytes.extend_from_slice(&[0u8; 64]);
        let path = file(&format!("huge_{encoding}.pcd"), &bytes);
        error(&path, "1000000000000");
    }
    let mut binary = pcd_header(10, "binary").into_bytes();
    binary.extend(TETRA.iter().flatten().flat_map(|c| c.to_le_bytes()));
    error(&file("short_binary.pcd", &binary), "truncated");
    let ascii = pcd_header(10, "ascii") + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
    error(&file("short_ascii.pcd", ascii.as_bytes()), "only 4 data lines");
    let mismatch =
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 4\nPOINTS 4\nDATA ascii\n";
    error(&file("fields.pcd", mismatch.as_bytes()), "3 FIELDS but 2 SIZE");
    let no_xyz =
        "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
    error(&file("no_xyz.pcd", no_xyz.as_bytes()), "no x y z fields");
    let text = pcd_header(4, "ascii") + "0 0 0\n1 0 0\n0 one 0\n0 0 1\n";
    error(&file("text.pcd", text.as_bytes()), "`one` is not a number");
    error(&file("no_data.pcd", b"VERSION 0.7\nFIELDS x y z\n"), "without a DATA line");
}

#[test]
fn pcd_compressed_blocks_whose_sizes_do_not_match() {
    let compressed = |compressed_len: u32, uncompressed_len: u32, payload: &[u8]| {
        let mut bytes = pcd_header(4, "binary_compressed").into_bytes();
        bytes.extend_from_slice(&compressed_len.to_le_bytes());
        bytes.extend_from_slice(&uncompressed_len.to_le_bytes());
        bytes.extend_from_slice(payload);
        bytes
    };
    // 4 points of 12 bytes = 48 bytes uncompressed, stored as one literal run of 32 bytes and a
    // second of 16: 50 compressed bytes.
    let mut good = vec![31u8];
    good.extend([0u8; 32]);
    good.push(15);
    good.extend([0u8; 16]);
    // Sanity: a consistent block reads (as four identical points, rejected later as too few).
    error(&file("good_compressed.pcd", &compressed(50, 48, &good)), "distinct");
    error(&file("wrong_uncompressed.pcd", &compressed(50, 4000, &good)), "declares 4000 bytes");
    error(&file("wrong_compressed.pcd", &compressed(5000, 48, &good)), "5000 compressed bytes");
    let mut corrupt = good.clone();
    corrupt[0] = 0b111_11111; // a back-reference before the start
    error(&file("corrupt_compressed.pcd", &compressed(50, 48, &corrupt)), "corrupt");
    let whole = compressed(50, 48, &good);
    error(&file("cut_compressed.pcd", &whole[..whole.len() - 10]), "only 40 follow");
    let header_only = compressed(50, 48, &good);
    let header_len = header_only.len() - 58;
    error(&file("no_sizes.pcd", &header_only[..header_len + 5]), "cut off");
}

#[test]
fn stl_truncated_and_lying() {
    let mut binary = vec![0u8; 80];
    binary.extend_from_slice(&1_000_000_000u32.to_le_bytes());
    binary.extend_from_slice(&[0u8; 50]);
    error(&file("huge.stl", &binary), "1000000000 triangles");
    error(&file("tiny.stl", b"\x00\x01\x02"), "too short");
    let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 x 0\nvertex 0 1 0\n\
                 endloop\nendfacet\nendsolid t\n";
    error(&file("text.stl", ascii.as_bytes()), "malformed STL");
    let cut = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
    error(&file("cut.stl", cut.as_bytes()), "malformed STL");
}

#[test]
fn text_formats_with_text_where_numbers_should_be() {
    error(&file("text.xyz", b"0 0 0\n1 0 zero\n"), "line 2: `zero` is not a number");
    error(&file("short_line.xyz", b"0 0 0\n1 0\n"), "line 2");
    error(&file("count.shl", b"four\n0 0 0\n"), "expected the point count");
    error(&file("wrong_count.shl", b"10\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n"), "says 10 points");
    error(&file("text.obj", b"v 0 0 0\nv 1 O 0\n"), "line 2");
    error(&file("face.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 7\n"), "outside the 4");
    error(&file("zero.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "index 0");
    error(&file("binary.xyz", &[0xff, 0xfe, 0x00, 0x01]), "not a text file");
}

#[test]
fn unusable_objects() {
    let nan = "nan nan nan\n".repeat(20);
    error(&file("nan.xyz", nan.as_bytes()), "all 20 points are NaN");
    let nan_pcd = pcd_header(3, "ascii") + "nan nan nan\nnan nan nan\nnan nan nan\n";
    error(&file("nan.pcd", nan_pcd.as_bytes()), "all 3 points are NaN");
    error(&file("one.xyz", b"0.1 0.2 0.3\n"), "only 1 distinct point");
    let duplicates =
        points_text(&[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.2, 0.0]]);
    error(&file("three.xyz", duplicates.as_bytes()), "only 3 distinct points");
    let line: Vec<[f64; 3]> = (0..50).map(|i| [i as f64 * 0.01, i as f64 * 0.02, 0.3]).collect();
    error(&file("line.xyz", points_text(&line).as_bytes()), "lie on one line");
}

#[test]
fn coplanar_is_not_an_error_and_auto_takes_its_normal() {
    let plate: Vec<[f64; 3]> =
        (0..100).map(|i| [(i % 10) as f64 * 0.01, (i / 10) as f64 * 0.01, 0.05]).collect();
    let path = file("plate.xyz", points_text(&plate).as_bytes());
    let source = path.to_str().unwrap();
    let loaded = input::load(source, &LoadOptions::default()).unwrap();
    assert_eq!(loaded.object.points.len(), 100);
    let auto = LoadOptions { up: UpAxis::Auto, ..LoadOptions::default() };
    let loaded = input::load(source, &auto).unwrap();
    assert_eq!(loaded.object.up, Vec3::Z);
    assert!((loaded.object.support_height_m - 0.05).abs() < 1e-12);
    assert!(loaded.warnings.iter().any(|w| w.contains("flat")), "{:?}", loaded.warnings);
}

#[test]
fn non_finite_points_are_dropped_and_counted() {
    let mut text =
        points_text(&[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]]);
    text += "nan 0 0\n0 inf 0\n";
    let path = file("some_nan.xyz", text.as_bytes());
    let loaded = input::load(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(loaded.object.points.len(), 4);
    assert_eq!(loaded.dropped_non_finite, 2);
    assert!(loaded.warnings.iter().any(|w| w.contains("dropped 2 of 6")));
}

#[test]
fn units_that_cannot_be_right() {
    let big: Vec<[f64; 3]> = TETRA.iter().map(|p| p.map(|c| f64::from(c) * 2500.0)).collect();
    let path = file("big.xyz", points_text(&big).as_bytes());
    let metres = LoadOptions { units: Some(Units::Metres), ..LoadOptions::default() };
    error_with(&path, &metres, "pass --units mm");
    let guessed = input::load(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
    assert_eq!(guessed.units_assumed, Units::Millimetres);
    assert!(guessed.units_guessed);
    assert!(guessed.warnings.iter().any(|w| w.contains("assumed millimetres")));
    let small: Vec<[f64; 3]> = TETRA.iter().map(|p| p.map(f64::from)).collect();
    let path = file("small.xyz", points_text(&small).as_bytes());
    let millimetres = LoadOptions { units: Some(Units::Millimetres), ..LoadOptions::default() };
    error_with(&path, &millimetres, "pass --units m");
}

#[test]
fn sampling_needs_a_mesh() {
    let path = file(
        "cloud.xyz",
        points_text(&[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]])
            .as_bytes(),
    );
    let options = LoadOptions { sample_points: Some(100), ..LoadOptions::default() };
    error_with(&path, &options, "--sample needs a mesh");
}
