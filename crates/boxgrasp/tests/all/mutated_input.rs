//! Readers never panic or hang on damaged files: every truncation and many single-byte changes
//! of small valid files of each format, and truncations of the real kettle files.

use boxgrasp::input::{FormatError, Records, obj, pcd, ply, shl, stl, xyz};

type Reader = fn(&[u8]) -> Result<Records, FormatError>;

fn small_files() -> Vec<(&'static str, Reader, Vec<u8>)> {
    let mut binary_ply =
        b"ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n\
                           property float y\nproperty float z\nelement face 1\n\
                           property list uchar int vertex_indices\nend_header\n"
            .to_vec();
    for c in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0] {
        binary_ply.extend_from_slice(&c.to_le_bytes());
    }
    binary_ply.push(3);
    for i in [0i32, 1, 2] {
        binary_ply.extend_from_slice(&i.to_le_bytes());
    }
    let mut binary_stl = vec![0u8; 80];
    binary_stl.extend_from_slice(&2u32.to_le_bytes());
    for t in 0..2 {
        for c in [0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, t as f32] {
            binary_stl.extend_from_slice(&c.to_le_bytes());
        }
        binary_stl.extend_from_slice(&[0, 0]);
    }
    let mut compressed_pcd = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n\
                               WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n"
        .to_vec();
    compressed_pcd.extend_from_slice(&25u32.to_le_bytes());
    compressed_pcd.extend_from_slice(&24u32.to_le_bytes());
    compressed_pcd.push(23);
    compressed_pcd.extend((0..6).flat_map(|i| (i as f32).to_le_bytes()));
    vec![
        ("ascii ply", ply::read_bytes as Reader, b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".to_vec()),
        ("binary ply", ply::read_bytes, binary_ply),
        ("binary stl", stl::read_bytes, binary_stl),
        ("ascii stl", stl::read_bytes, b"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n".to_vec()),
        ("ascii pcd", pcd::read_bytes, b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n".to_vec()),
        ("compressed pcd", pcd::read_bytes, compressed_pcd),
        ("obj", obj::read_bytes, b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -1 -2 -3\n".to_vec()),
        ("xyz", xyz::read_bytes, b"0 0 0\n1 0 0\n0 1 0\n".to_vec()),
        ("shl", shl::read_bytes, b"2\n0 0 0\n1 0 0\n".to_vec()),
    ]
}

#[test]
fn every_truncation_and_byte_change_of_small_files() {
    for (name, read, bytes) in small_files() {
        assert!(read(&bytes).is_ok(), "{name}: the undamaged file must read");
        for length in 0..bytes.len() {
            let _ = read(&bytes[..length]);
        }
        for position in 0..bytes.len() {
            for value in [0u8, b'9', b'\n', 0xff, b'-', b' '] {
                let mut damaged = bytes.clone();
                damaged[position] = value;
                let _ = read(&damaged);
            }
        }
    }
}

use crate::support::shared_data;

#[test]
fn truncated_real_files() {
    let Some(dir) = shared_data::shared_data("formats") else { return };
    let readers: [(&str, Reader); 4] = [
        ("ply", ply::read_bytes),
        ("pcd", pcd::read_bytes),
        ("stl", stl::read_bytes),
        ("obj", obj::read_bytes),
    ];
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let Some((_, read)) = readers.iter().find(|(e, _)| *e == extension) else { continue };
        let bytes = std::fs::read(&path).unwrap();
        // A format that states its counts (every PLY and PCD, binary STL) must refuse a cut file;
        // OBJ and ASCII STL state none, so a cut at a line end is a smaller valid file.
        let ascii_stl = extension == "stl" && bytes.starts_with(b"solid");
        let counted = extension != "obj" && !ascii_stl;
        for k in 1..12 {
            let length = bytes.len() * k / 12;
            let result = read(&bytes[..length]);
            if counted {
                assert!(result.is_err(), "{} cut to {length} bytes was read", path.display());
            }
        }
        for length in [10, 100, 300, 500] {
            let result = read(&bytes[..length.min(bytes.len())]);
            if counted && length < bytes.len() {
                assert!(result.is_err(), "{} cut to {length} bytes was read", path.display());
            }
        }
    }
}
