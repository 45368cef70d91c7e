//! Test and benchmark support: the PaCMan laser scans, read with a minimal reader of their one
//! PLY layout (binary little endian; vertex x y z nx ny nz as f32; faces as uchar count + i32
//! indices; millimetres), so these tests do not depend on the input module. Shared by
//! `tests/` and `benches/` through `#[path]`.
#![allow(dead_code)]

use std::path::PathBuf;

use boxgrasp::math::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[path = "shared_data.rs"]
pub mod shared_data;

/// `shared/data/pacman/laser` (see [`shared_data::shared_data`]), if present.
pub fn laser_dir() -> Option<PathBuf> {
    shared_data::shared_data("pacman/laser")
}

/// Every `.ply` scan under the laser folder at any depth (the mugs are a folder deeper than the
/// rest), sorted by path, as (name, path).
pub fn laser_objects() -> Vec<(String, PathBuf)> {
    let Some(dir) = laser_dir() else { return Vec::new() };
    shared_data::ply_files_under(&dir)
        .into_iter()
        .map(|path| (path.file_stem().unwrap().to_string_lossy().into_owned(), path))
        .collect()
}

/// A mesh in metres.
pub struct Mesh {
    pub vertices: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// Read one PaCMan PLY scan (see the module doc for the layout), converting mm to m.
pub fn read_scan(path: &std::path::Path) -> Mesh {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let end = bytes.windows(11).position(|w| w == b"end_header\n").expect("PLY header") + 11;
    let header = std::str::from_utf8(&bytes[..end]).expect("ascii header");
    let count = |element: &str| -> usize {
        header
            .lines()
            .find_map(|l| l.strip_prefix(&format!("element {element} ")))
            .and_then(|n| n.trim().parse().ok())
            .unwrap_or(0)
    };
    let (n_vertices, n_faces) = (count("vertex"), count("face"));
    assert!(header.contains("binary_little_endian") && header.contains("property float nz"));
    let f32_at = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as f64;
    let vertices: Vec<Vec3> = (0..n_vertices)
        .map(|i| {
            let o = end + i * 24;
            Vec3::new(f32_at(o), f32_at(o + 4), f32_at(o + 8)) * 1e-3
        })
        .collect();
    let mut triangles = Vec::with_capacity(n_faces);
    let mut o = end + n_vertices * 24;
    for _ in 0..n_faces {
        let k = bytes[o] as usize;
        let index =
            |j: usize| u32::from_le_bytes(bytes[o + 1 + 4 * j..o + 5 + 4 * j].try_into().unwrap());
        if k == 3 {
            triangles.push([index(0), index(1), index(2)]);
        }
        o += 1 + 4 * k;
    }
    Mesh { vertices, triangles }
}

/// `n` points drawn uniformly over the mesh surface (area-weighted triangle choice, uniform
/// barycentric point), seeded.
pub fn surface_sample(mesh: &Mesh, n: usize, seed: u64) -> Vec<Vec3> {
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
        total += 0.5 * (b - a).cross(c - a).length();
        cumulative.push(total);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let r = rng.random_range(0.0..total);
            let k = cumulative.partition_point(|&c| c < r).min(mesh.triangles.len() - 1);
            let [a, b, c] = mesh.triangles[k].map(|i| mesh.vertices[i as usize]);
            let (mut u, mut v): (f64, f64) = (rng.random(), rng.random());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            a + (b - a) * u + (c - a) * v
        })
        .collect()
}
