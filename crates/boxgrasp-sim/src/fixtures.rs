//! Closed test objects made in code, for tests and benchmarks (the built-in objects of the
//! readers are richer; these only need to be closed and known exactly).

use boxgrasp::input::{Object, TriMesh, Units};
use boxgrasp::math::Vec3;

/// A closed cylinder standing on z = 0 with its axis along z: `segments` sides, outward faces.
pub fn closed_cylinder(radius_m: f64, height_m: f64, segments: u32) -> TriMesh {
    let n = segments.max(3);
    let mut vertices = Vec::with_capacity(2 * n as usize + 2);
    for z in [0.0, height_m] {
        for i in 0..n {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            vertices.push(Vec3::new(radius_m * a.cos(), radius_m * a.sin(), z));
        }
    }
    let bottom = vertices.len() as u32;
    vertices.push(Vec3::ZERO);
    vertices.push(Vec3::new(0.0, 0.0, height_m));
    let top = bottom + 1;
    let mut triangles = Vec::new();
    for i in 0..n {
        let j = (i + 1) % n;
        triangles.push([i, j, n + j]);
        triangles.push([i, n + j, n + i]);
        triangles.push([bottom, j, i]);
        triangles.push([top, n + i, n + j]);
    }
    TriMesh { vertices, triangles }
}

/// An object made of `mesh`, standing on z = 0 with z up.
pub fn object_from_mesh(name: &str, mesh: TriMesh) -> Object {
    Object {
        source: format!("test:{name}"),
        points: mesh.vertices.clone(),
        mesh: Some(mesh),
        units_assumed: Units::Metres,
        units_guessed: false,
        up: Vec3::Z,
        support_height_m: 0.0,
        dropped_non_finite: 0,
    }
}
