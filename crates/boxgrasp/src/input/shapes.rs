//! Closed, outward-oriented triangle meshes made in code: surfaces of revolution, tubes along a
//! path and subdivided boxes. The built-in objects are assembled from these.

use std::f64::consts::TAU;

use crate::input::TriMesh;
use crate::math::Vec3;

/// Split a polyline so no piece is longer than `spacing_m` (end points kept exactly).
fn subdivide(profile: &[(f64, f64)], spacing_m: f64) -> Vec<(f64, f64)> {
    let mut out = vec![profile[0]];
    for pair in profile.windows(2) {
        let ((r0, z0), (r1, z1)) = (pair[0], pair[1]);
        let length = (r1 - r0).hypot(z1 - z0);
        let pieces = ((length / spacing_m).ceil() as usize).max(1);
        for k in 1..=pieces {
            let t = k as f64 / pieces as f64;
            out.push((r0 + (r1 - r0) * t, z0 + (z1 - z0) * t));
        }
    }
    out
}

/// A closed mesh from a pole, rings of equal size, and a pole: fans at the ends, quad strips
/// between rings. Oriented outward (flipped when its signed volume comes out negative).
fn rings_between_poles(start: Vec3, rings: &[Vec<Vec3>], end: Vec3) -> TriMesh {
    let segments = rings[0].len();
    let mut vertices = vec![start];
    for ring in rings {
        vertices.extend_from_slice(ring);
    }
    vertices.push(end);
    let ring_index = |ring: usize, k: usize| (1 + ring * segments + k % segments) as u32;
    let end_index = (vertices.len() - 1) as u32;
    let mut triangles = Vec::new();
    for k in 0..segments {
        triangles.push([0, ring_index(0, k), ring_index(0, k + 1)]);
    }
    for ring in 0..rings.len() - 1 {
        for k in 0..segments {
            let (a, b) = (ring_index(ring, k), ring_index(ring + 1, k));
            let (c, d) = (ring_index(ring + 1, k + 1), ring_index(ring, k + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    let last = rings.len() - 1;
    for k in 0..segments {
        triangles.push([ring_index(last, k + 1), ring_index(last, k), end_index]);
    }
    let mut mesh = TriMesh { vertices, triangles };
    if mesh.signed_volume() < 0.0 {
        mesh.flip();
    }
    mesh
}

/// The solid of revolution about z of a closed profile `(r, z)` (metres) that starts and ends on
/// the axis (r = 0) and has r > 0 in between; `segments` around, pieces at most `spacing_m` long
/// along the profile.
pub fn lathe(profile: &[(f64, f64)], segments: usize, spacing_m: f64) -> TriMesh {
    let points = subdivide(profile, spacing_m);
    let rings: Vec<Vec<Vec3>> = points[1..points.len() - 1]
        .iter()
        .map(|&(r, z)| {
            (0..segments)
                .map(|k| {
                    let angle = TAU * k as f64 / segments as f64;
                    Vec3::new(r * angle.cos(), r * angle.sin(), z)
                })
                .collect()
        })
        .collect();
    let (first, last) = (points[0], points[points.len() - 1]);
    rings_between_poles(Vec3::new(0.0, 0.0, first.1), &rings, Vec3::new(0.0, 0.0, last.1))
}

/// A tube of `radius_m` along a path in the plane y = `path[0].y` (flat end caps), `segments`
/// around.
pub fn planar_tube(path: &[Vec3], radius_m: f64, segments: usize) -> TriMesh {
    let binormal = Vec3::Y;
    let rings: Vec<Vec<Vec3>> = (0..path.len())
        .map(|i| {
            let before = path[i.saturating_sub(1)];
            let after = path[(i + 1).min(path.len() - 1)];
            let tangent = (after - before).normalize();
            let normal = binormal.cross(tangent).normalize();
            (0..segments)
                .map(|k| {
                    let angle = TAU * k as f64 / segments as f64;
                    path[i] + (normal * angle.cos() + binormal * angle.sin()) * radius_m
                })
                .collect()
        })
        .collect();
    rings_between_poles(path[0], &rings, path[path.len() - 1])
}

/// The box `[lo, hi]` with each face a grid of squares at most `spacing_m` wide.
pub fn grid_box(lo: Vec3, hi: Vec3, spacing_m: f64) -> TriMesh {
    let steps = ((hi - lo) / spacing_m).ceil().max(Vec3::ONE);
    let n = [steps.x as usize, steps.y as usize, steps.z as usize];
    // The same formula per axis on every face, so shared edges get bit-identical coordinates.
    let coordinate =
        |axis: usize, i: usize| lo[axis] + (hi[axis] - lo[axis]) * (i as f64 / n[axis] as f64);
    let mut mesh = TriMesh::default();
    let mut index_of = std::collections::HashMap::new();
    let mut vertex = |mesh: &mut TriMesh, cell: [usize; 3]| -> u32 {
        *index_of.entry(cell).or_insert_with(|| {
            mesh.vertices.push(Vec3::new(
                coordinate(0, cell[0]),
                coordinate(1, cell[1]),
                coordinate(2, cell[2]),
            ));
            (mesh.vertices.len() - 1) as u32
        })
    };
    for axis in 0..3 {
        // (u, v) with u x v = +axis.
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [0, n[axis]] {
            for i in 0..n[u] {
                for j in 0..n[v] {
                    let cell = |di: usize, dj: usize| {
                        let mut c = [0; 3];
                        c[axis] = side;
                        c[u] = i + di;
                        c[v] = j + dj;
                        c
                    };
                    let [a, b, c, d] = [cell(0, 0), cell(1, 0), cell(1, 1), cell(0, 1)]
                        .map(|cell| vertex(&mut mesh, cell));
                    if side == 0 {
                        mesh.triangles.push([a, c, b]);
                        mesh.triangles.push([a, d, c]);
                    } else {
                        mesh.triangles.push([a, b, c]);
                        mesh.triangles.push([a, c, d]);
                    }
                }
            }
        }
    }
    mesh
}

/// Apply `f` to every vertex (a rigid motion keeps the mesh closed and outward).
pub fn transformed(mut mesh: TriMesh, f: impl Fn(Vec3) -> Vec3) -> TriMesh {
    for v in &mut mesh.vertices {
        *v = f(*v);
    }
    mesh
}

/// Several closed meshes as one (each component stays closed; they may touch or overlap).
pub fn combined(parts: Vec<TriMesh>) -> TriMesh {
    let mut out = TriMesh::default();
    for part in parts {
        let offset = out.vertices.len() as u32;
        out.vertices.extend(part.vertices);
        out.triangles.extend(part.triangles.into_iter().map(|t| t.map(|i| i + offset)));
    }
    out
}
