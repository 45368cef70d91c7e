//! The paper's baseline (method.md section 9, the authors' earlier method): random surface
//! points, the palm a standoff out along the surface normal facing the object, a fixed number of
//! rotations about the palm normal, and no collision filtering.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::PointTree;
use crate::input::Object;
use crate::math::{Mat3, Pose, Vec3};

/// Neighbours used to estimate a point cloud's normal.
const NORMAL_NEIGHBOURS: usize = 16;

/// `object_from_hand` of every baseline pose: `points` seeded surface points, `rotations` turns
/// about the palm normal in equal steps (8 gives the paper's 45 degrees) at each. A mesh gives
/// its vertices and their normals; a point cloud gets normals from its nearest neighbours.
pub fn surface_poses(
    object: &Object,
    points: usize,
    rotations: usize,
    standoff_m: f64,
    seed: u64,
) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let center = object.center();
    let samples: Vec<(Vec3, Vec3)> = match object.mesh.as_ref().and_then(mesh_vertex_normals) {
        Some((vertices, normals)) => {
            let usable: Vec<usize> =
                (0..vertices.len()).filter(|&i| normals[i] != Vec3::ZERO).collect();
            rand::seq::index::sample(&mut rng, usable.len(), points.min(usable.len()))
                .into_iter()
                .map(|i| (vertices[usable[i]], normals[usable[i]]))
                .collect()
        }
        None => {
            let tree = PointTree::new(&object.points);
            let count = points.min(object.points.len());
            rand::seq::index::sample(&mut rng, object.points.len(), count)
                .into_iter()
                .map(|i| {
                    let p = object.points[i];
                    (p, estimated_normal(&object.points, &tree, p, center, object.up))
                })
                .collect()
        }
    };
    let mut poses = Vec::with_capacity(samples.len() * rotations);
    for (p, n) in samples {
        let z = -n;
        let across = object.up.cross(n);
        let x0 =
            if across.length() > 1e-6 { across.normalize() } else { n.any_orthonormal_vector() };
        let y0 = z.cross(x0);
        for k in 0..rotations {
            let theta = std::f64::consts::TAU * k as f64 / rotations as f64;
            let x = x0 * theta.cos() + y0 * theta.sin();
            let rotation = Mat3::from_cols(x, z.cross(x), z);
            poses.push(Pose::from_axes(rotation, p + n * standoff_m));
        }
    }
    poses
}

/// Unit vertex normals of a mesh (area-weighted face normals, all flipped when the mesh's signed
/// volume says it is wound inwards); `None` for a mesh without triangles. Vertices on no
/// triangle get a zero normal.
pub fn mesh_vertex_normals(mesh: &crate::input::TriMesh) -> Option<(Vec<Vec3>, Vec<Vec3>)> {
    if mesh.triangles.is_empty() {
        return None;
    }
    let v = &mesh.vertices;
    let mut normals = vec![Vec3::ZERO; v.len()];
    let mut volume = 0.0;
    let reference = v.first().copied().unwrap_or(Vec3::ZERO);
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| v[i as usize] - reference);
        let area_normal = (b - a).cross(c - a);
        volume += a.dot(b.cross(c));
        for &i in t {
            normals[i as usize] += area_normal;
        }
    }
    let sign = if volume < 0.0 { -1.0 } else { 1.0 };
    let normals = normals.into_iter().map(|n| n.normalize_or_zero() * sign).collect();
    Some((v.clone(), normals))
}

/// The normal at `p` of a point cloud: the least-variance direction of its nearest neighbours,
/// turned away from the object's centre.
fn estimated_normal(points: &[Vec3], tree: &PointTree, p: Vec3, center: Vec3, up: Vec3) -> Vec3 {
    let neighbours = tree.k_nearest(p, NORMAL_NEIGHBOURS);
    let outward = if (p - center).length() > 0.0 { p - center } else { up };
    let mean = neighbours.iter().map(|&i| points[i as usize]).sum::<Vec3>()
        / neighbours.len().max(1) as f64;
    let mut covariance = Mat3::ZERO;
    for &i in &neighbours {
        let d = points[i as usize] - mean;
        covariance += Mat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    // The solver's tolerances are absolute: scale the covariance to unit trace first (a
    // millimetre patch's covariance, ~1e-7 m^2, otherwise gets the wrong eigenvectors).
    let trace = covariance.x_axis.x + covariance.y_axis.y + covariance.z_axis.z;
    let normal = if neighbours.len() >= 3 && trace > 0.0 {
        let eigen = parry3d_f64::glamx::DSymmetricEigen3::new(covariance * (1.0 / trace));
        eigen.eigenvectors.x_axis.normalize_or_zero()
    } else {
        Vec3::ZERO
    };
    let normal = if normal == Vec3::ZERO { outward.normalize() } else { normal };
    if normal.dot(outward) < 0.0 { -normal } else { normal }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::TriMesh;

    fn object(points: Vec<Vec3>, mesh: Option<TriMesh>) -> Object {
        Object { source: "test".into(), points, mesh, up: Vec3::Z, support_height_m: 0.0 }
    }

    #[test]
    fn cloud_normals_point_out_of_a_sphere() {
        let mut points = Vec::new();
        for i in 0..40 {
            for j in 0..80 {
                let theta = std::f64::consts::PI * (i as f64 + 0.5) / 40.0;
                let phi = std::f64::consts::TAU * j as f64 / 80.0;
                points.push(
                    Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()) * 0.05
                        + Vec3::new(0.0, 0.0, 0.05),
                );
            }
        }
        let obj = object(points.clone(), None);
        let poses = surface_poses(&obj, 100, 8, 0.005, 7);
        assert_eq!(poses.len(), 800);
        for pose in &poses {
            let radial = (pose.translation - Vec3::new(0.0, 0.0, 0.05)).normalize();
            // The palm faces the object: its z points back to the centre.
            let d = pose.rotation_matrix().z_axis.dot(radial);
            assert!(d < -0.99, "{d} at {:?}", pose.translation);
            assert!((pose.translation.distance(Vec3::new(0.0, 0.0, 0.05)) - 0.055).abs() < 1e-3);
        }
        // Eight turns of 45 degrees about the same normal.
        let (a, b) = (poses[0].rotation_matrix(), poses[1].rotation_matrix());
        assert!((a.x_axis.dot(b.x_axis) - 45f64.to_radians().cos()).abs() < 1e-9);
        assert_eq!(surface_poses(&obj, 100, 8, 0.005, 7), poses);
        assert_ne!(surface_poses(&obj, 100, 8, 0.005, 8), poses);
    }

    #[test]
    fn mesh_normals_follow_the_winding_even_when_it_is_inward() {
        // A tetrahedron wound inwards.
        let vertices = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let inward =
            TriMesh { vertices, triangles: vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]] };
        let (_, normals) = mesh_vertex_normals(&inward).unwrap();
        let centroid = Vec3::splat(0.25);
        for (v, n) in inward.vertices.iter().zip(&normals) {
            assert!(n.dot(*v - centroid) > 0.0);
        }
    }
}
