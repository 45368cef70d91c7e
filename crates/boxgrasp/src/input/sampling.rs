//! Area-weighted surface sampling of a mesh, seeded so it is reproducible.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::input::TriMesh;
use crate::math::Vec3;

/// `count` points uniformly distributed over the mesh surface (each triangle chosen with
/// probability proportional to its area, then a uniform point inside it), from `seed`.
/// Empty when the mesh has no area.
///
/// ```
/// use boxgrasp::input::{TriMesh, sample_surface};
/// use boxgrasp::Vec3;
/// let square = TriMesh {
///     vertices: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
///     triangles: vec![[0, 1, 2], [0, 2, 3]],
/// };
/// let points = sample_surface(&square, 100, 7);
/// assert_eq!(points.len(), 100);
/// assert!(points.iter().all(|p| p.z == 0.0 && p.x >= 0.0 && p.x <= 1.0));
/// assert_eq!(points, sample_surface(&square, 100, 7));
/// ```
pub fn sample_surface(mesh: &TriMesh, count: usize, seed: u64) -> Vec<Vec3> {
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0;
    for &t in &mesh.triangles {
        let [a, b, c] = mesh.corners(t);
        total += (b - a).cross(c - a).length() * 0.5;
        cumulative.push(total);
    }
    if total.is_nan() || total <= 0.0 {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let pick = rng.random::<f64>() * total;
            let index = cumulative.partition_point(|&c| c <= pick).min(cumulative.len() - 1);
            let [a, b, c] = mesh.corners(mesh.triangles[index]);
            // Uniform in the triangle (Osada et al. 2002, "Shape distributions", eq. 1).
            let r1 = rng.random::<f64>().sqrt();
            let r2 = rng.random::<f64>();
            a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2)
        })
        .collect()
}
