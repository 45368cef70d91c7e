//! The support: the largest plane whose normal is near the expected up, found by RANSAC with a
//! seed and refined by least squares (the plane through the inliers' centroid normal to their
//! least principal axis).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::geometry::symmetric_eigen;
use crate::math::{Mat3, Vec3};

/// The plane `p.dot(normal) = offset_m`, `normal` a unit vector pointing up (towards the camera's
/// side, where the objects are).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal, pointing to the objects' side.
    pub normal: Vec3,
    /// Signed distance of the plane from the frame's origin along `normal`, metres.
    pub offset_m: f64,
}

impl Plane {
    /// Signed height of `p` above the plane, metres.
    pub fn height(&self, p: Vec3) -> f64 {
        p.dot(self.normal) - self.offset_m
    }
}

/// How the support plane is searched for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneSearch {
    /// Points within this distance of a plane are its inliers, metres.
    pub threshold_m: f64,
    /// RANSAC hypotheses drawn.
    pub iterations: usize,
    /// The expected up direction; planes tilted more than `max_tilt_rad` from it are skipped
    /// (so a wall, larger in view than the table, is not taken for the support).
    pub up_hint: Vec3,
    /// The most a plane may tilt from `up_hint`, radians.
    pub max_tilt_rad: f64,
    /// Seed of the RANSAC draws.
    pub seed: u64,
}

/// The support plane found and its inliers.
#[derive(Clone, Debug, PartialEq)]
pub struct SupportPlane {
    /// The plane, refined by least squares on its inliers.
    pub plane: Plane,
    /// How many of the searched points lie within the threshold of it.
    pub inliers: usize,
}

/// The most points scored per hypothesis: a fixed, evenly spaced subset keeps each hypothesis's
/// cost bounded on a full frame, while the final inliers are counted on every point.
const SCORED_POINTS: usize = 4000;

/// Find the support plane among `points`; its normal is oriented towards `viewpoint`. `None` when
/// no hypothesis within the tilt limit has at least 3 inliers.
pub fn find_support_plane(
    points: &[Vec3],
    viewpoint: Vec3,
    search: &PlaneSearch,
) -> Option<SupportPlane> {
    if points.len() < 3 {
        return None;
    }
    let up_hint = search.up_hint.normalize_or_zero();
    let min_cos = search.max_tilt_rad.cos();
    let stride = points.len().div_ceil(SCORED_POINTS).max(1);
    let scored: Vec<Vec3> = points.iter().step_by(stride).copied().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(search.seed);
    let mut best: Option<(usize, Plane)> = None;
    for _ in 0..search.iterations {
        let pick = |rng: &mut ChaCha8Rng| points[rng.random_range(0..points.len())];
        let (a, b, c) = (pick(&mut rng), pick(&mut rng), pick(&mut rng));
        let normal = (b - a).cross(c - a).normalize_or_zero();
        if normal == Vec3::ZERO || normal.dot(up_hint).abs() < min_cos {
            continue;
        }
        let plane = Plane { normal, offset_m: normal.dot(a) };
        // Counted a block at a time, and given up once even every point left could not beat
        // the best (which it must exceed): the same planes are kept, with fewer point tests.
        let beat = best.map_or(0, |(n, _)| n + 1);
        let mut count = 0;
        for (b, block) in scored.chunks(256).enumerate() {
            count += block.iter().filter(|p| plane.height(**p).abs() <= search.threshold_m).count();
            if count + scored.len().saturating_sub((b + 1) * 256) < beat {
                break;
            }
        }
        if count >= beat {
            best = Some((count, plane));
        }
    }
    let (_, mut plane) = best?;
    // Least squares on the inliers, twice: the second pass takes the inliers of the refined plane.
    for _ in 0..2 {
        let inliers: Vec<Vec3> = points
            .iter()
            .copied()
            .filter(|p| plane.height(*p).abs() <= search.threshold_m)
            .collect();
        if inliers.len() < 3 {
            return None;
        }
        let centroid = inliers.iter().copied().sum::<Vec3>() / inliers.len() as f64;
        let mut covariance = Mat3::ZERO;
        for p in &inliers {
            let d = *p - centroid;
            covariance += Mat3::from_cols(d * d.x, d * d.y, d * d.z);
        }
        let normal = symmetric_eigen(covariance).vectors.col(2).normalize();
        if normal.dot(up_hint).abs() < min_cos {
            break;
        }
        plane = Plane { normal, offset_m: normal.dot(centroid) };
    }
    if plane.height(viewpoint) < 0.0 {
        plane = Plane { normal: -plane.normal, offset_m: -plane.offset_m };
    }
    let inliers = points.iter().filter(|p| plane.height(**p).abs() <= search.threshold_m).count();
    Some(SupportPlane { plane, inliers })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn search(seed: u64) -> PlaneSearch {
        PlaneSearch {
            threshold_m: 0.005,
            iterations: 200,
            up_hint: Vec3::Z,
            max_tilt_rad: 45f64.to_radians(),
            seed,
        }
    }

    /// A tilted table of 2 500 points, a larger wall of 3 600 and a box of points on the table.
    fn scene() -> (Vec<Vec3>, Plane) {
        let normal = Vec3::new(0.1, 0.0, 1.0).normalize();
        let plane = Plane { normal, offset_m: 0.3 };
        let (u, v) = (normal.any_orthonormal_pair().0, normal.any_orthonormal_pair().1);
        let mut points = Vec::new();
        for i in 0..50 {
            for j in 0..50 {
                let p = normal * 0.3 + u * (i as f64 * 0.02 - 0.5) + v * (j as f64 * 0.02 - 0.5);
                points.push(p);
            }
        }
        for i in 0..60 {
            for j in 0..60 {
                points.push(Vec3::new(0.8, i as f64 * 0.02 - 0.6, j as f64 * 0.02 + 0.3));
            }
        }
        for i in 0..300 {
            points.push(normal * 0.4 + u * ((i % 10) as f64 * 0.01) + v * ((i / 30) as f64 * 0.01));
        }
        (points, plane)
    }

    #[test]
    fn the_table_is_found_not_the_larger_wall() {
        let (points, truth) = scene();
        let found = find_support_plane(&points, Vec3::new(0.0, 0.0, 2.0), &search(1)).unwrap();
        assert!(found.plane.normal.dot(truth.normal) > 0.9999, "{:?}", found.plane);
        assert!((found.plane.offset_m - truth.offset_m).abs() < 1e-6);
        assert_eq!(found.inliers, 2500);
    }

    #[test]
    fn the_normal_points_at_the_camera_and_the_same_seed_gives_the_same_plane() {
        let (points, _) = scene();
        let below = find_support_plane(&points, Vec3::new(0.0, 0.0, -2.0), &search(3)).unwrap();
        assert!(below.plane.normal.z < 0.0);
        let again = find_support_plane(&points, Vec3::new(0.0, 0.0, -2.0), &search(3)).unwrap();
        assert_eq!(below, again);
    }

    #[test]
    fn no_plane_near_the_hint_is_none() {
        let wall: Vec<Vec3> = (0..400)
            .map(|i| Vec3::new(1.0, (i % 20) as f64 * 0.01, (i / 20) as f64 * 0.01))
            .collect();
        assert!(find_support_plane(&wall, Vec3::ZERO, &search(0)).is_none());
    }
}
