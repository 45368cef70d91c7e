//! Format features the real files do not all show, on small inputs made here: PCD v0.6 headers,
//! fields in any order, organized clouds with NaN holes, compressed columns; PLY doubles,
//! colours, `vertex_index` lists and polygons; OBJ polygons and relative indices; unnamed
//! ascii STL.

use boxgrasp::input::{obj, pcd, ply, stl, xyz};

/// LZF of `data` using literal runs only (valid LZF, no compression).
fn lzf_literals(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    for chunk in data.chunks(32) {
        out.push((chunk.len() - 1) as u8);
        out.extend_from_slice(chunk);
    }
    out
}

#[test]
fn pcd_v06_header_without_points_or_viewpoint() {
    let text = "VERSION .6\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n\
                DATA ascii\n1 2 3\n4 5 6\n";
    let records = pcd::read_bytes(text.as_bytes()).unwrap();
    assert_eq!(records.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
}

#[test]
fn pcd_binary_organized_with_holes_and_fields_in_any_order() {
    // rgb (U4), a 2-float padding field, then z y x as doubles: 3 x 2 organized.
    let header = "VERSION 0.7\nFIELDS rgb _ z y x\nSIZE 4 4 8 8 8\nTYPE U F F F F\n\
                  COUNT 1 2 1 1 1\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\n\
                  DATA binary\n";
    let mut bytes = header.as_bytes().to_vec();
    let mut expected = Vec::new();
    for i in 0..6 {
        let hole = i == 1 || i == 4;
        let p = if hole { [f64::NAN; 3] } else { [i as f64, 10.0 + i as f64, 20.0 + i as f64] };
        bytes.extend_from_slice(&0x00ff_00ffu32.to_le_bytes());
        bytes.extend_from_slice(&[0u8; 8]);
        for c in [p[2], p[1], p[0]] {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
        expected.push(p);
    }
    let records = pcd::read_bytes(&bytes).unwrap();
    assert_eq!(records.positions.len(), 6);
    for (got, want) in records.positions.iter().zip(&expected) {
        for axis in 0..3 {
            assert!(got[axis] == want[axis] || (got[axis].is_nan() && want[axis].is_nan()));
        }
    }
}

#[test]
fn pcd_binary_compressed_stores_fields_column_by_column() {
    let header = "VERSION 0.7\nFIELDS normal_x x y z\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n\
                  WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary_compressed\n";
    let points = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
    let mut raw = Vec::new();
    for _ in &points {
        raw.extend_from_slice(&0.5f32.to_le_bytes()); // normal_x column
    }
    for axis in 0..3 {
        for p in &points {
            raw.extend_from_slice(&p[axis].to_le_bytes());
        }
    }
    let compressed = lzf_literals(&raw);
    let mut bytes = header.as_bytes().to_vec();
    bytes.extend_from_slice(&(compressed.len() as u32).to_le_bytes());
    bytes.extend_from_slice(&(raw.len() as u32).to_le_bytes());
    bytes.extend_from_slice(&compressed);
    let records = pcd::read_bytes(&bytes).unwrap();
    let expected: Vec<[f64; 3]> = points.iter().map(|p| p.map(f64::from)).collect();
    assert_eq!(records.positions, expected);
}

#[test]
fn ply_ascii_with_colours_polygons_and_other_elements() {
    let text = "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\n\
                property double x\nproperty double y\nproperty double z\nproperty uchar red\n\
                property uchar green\nproperty uchar blue\nelement face 1\n\
                property list uint8 int32 vertex_index\nelement camera 1\nproperty float view_px\n\
                end_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0.5 0 0 255\n0 1 0 9 9 9\n\
                4 0 1 2 3\n0.25\n";
    let records = ply::read_bytes(text.as_bytes()).unwrap();
    assert_eq!(records.positions[2], [1.0, 1.0, 0.5]);
    assert_eq!(records.triangles, vec![[0, 1, 2], [0, 2, 3]]);
}

#[test]
fn ply_binary_big_endian_doubles_and_uint_indices() {
    let mut bytes = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\n\
                      property double y\nproperty double z\nelement face 1\n\
                      property list uchar uint vertex_indices\nend_header\n"
        .to_vec();
    for p in [[0.0f64, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.123456789012]] {
        for c in p {
            bytes.extend_from_slice(&c.to_be_bytes());
        }
    }
    bytes.push(3);
    for i in [0u32, 1, 2] {
        bytes.extend_from_slice(&i.to_be_bytes());
    }
    let records = ply::read_bytes(&bytes).unwrap();
    assert_eq!(records.positions[2][2], 0.123456789012, "doubles keep their precision");
    assert_eq!(records.triangles, vec![[0, 1, 2]]);
}

#[test]
fn obj_polygons_relative_indices_and_points_only() {
    let text = "# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
                g quad\nf 1/1/1 2/1/1 3/1/1 4/1/1\nv 0 0 1\nf -1 -5 -4\n";
    let records = obj::read_str(text).unwrap();
    assert_eq!(records.positions.len(), 5);
    assert_eq!(records.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 0, 1]]);
    let cloud = obj::read_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n").unwrap();
    assert_eq!((cloud.positions.len(), cloud.triangles.len()), (4, 0));
}

#[test]
fn stl_ascii_without_a_name_and_with_shared_vertices() {
    let text = "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n\
                endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n\
                vertex 0 1 0\nendloop\nendfacet\nendsolid\n";
    let records = stl::read_bytes(text.as_bytes()).unwrap();
    assert_eq!(records.positions.len(), 4, "shared corners merged");
    assert_eq!(records.triangles.len(), 2);
}

#[test]
fn xyz_with_commas_comments_and_extra_columns() {
    let records = xyz::read_str("# x y z nx ny nz\n1,2,3\n\n4 5 6 0 0 1\n// note\n").unwrap();
    assert_eq!(records.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
}
