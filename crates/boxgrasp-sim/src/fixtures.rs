//! Closed test objects made in code, for tests and benchmarks (the built-in objects of the
//! readers are richer; these only need to be closed and known exactly).

use boxgrasp::input::{LoadOptions, Object, TriMesh, Units};
use boxgrasp::math::{Mat3, Pose, Vec3};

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

/// The hand above a closed cylinder lying on z = 0 (its axis along x, made by
/// [`lying_cylinder`]), palm down, `gap_m` over its top, the axis across the palm at `y_m` along
/// the fingers: the fingers close around it and gravity pulls it into them. `object_from_hand`.
pub fn pose_above_lying_cylinder(radius_m: f64, y_m: f64, gap_m: f64) -> Pose {
    let rotation = Mat3::from_cols(Vec3::X, -Vec3::Y, -Vec3::Z);
    Pose::from_axes(rotation, Vec3::new(0.0, y_m, 2.0 * radius_m + gap_m))
}

/// A closed cylinder lying on z = 0 with its axis along x, centred on x = 0.
pub fn lying_cylinder(radius_m: f64, length_m: f64, segments: u32) -> Object {
    let mut mesh = closed_cylinder(radius_m, length_m, segments);
    for v in &mut mesh.vertices {
        *v = Vec3::new(v.z - length_m / 2.0, v.y, v.x + radius_m);
    }
    object_from_mesh("lying cylinder", mesh)
}

/// An object made of `mesh`, standing on z = 0 with z up.
pub fn object_from_mesh(name: &str, mesh: TriMesh) -> Object {
    let options = LoadOptions { units: Some(Units::Metres), ..LoadOptions::default() };
    let mut object = Object::from_mesh(mesh.vertices, mesh.triangles, &options)
        .expect("a test mesh is a valid object")
        .object;
    object.source = format!("test:{name}");
    object
}
