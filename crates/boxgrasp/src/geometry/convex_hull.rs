//! 3D convex hull (quickhull, from parry), with the input normalised first so far-off clouds
//! (1e6 m offsets) keep their precision.

use crate::math::{Vec3, lower_corner, upper_corner};

/// A closed convex hull: vertices and outward (counter-clockwise) triangles.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexHull {
    /// The hull's corners, a subset of the input points.
    pub vertices: Vec<Vec3>,
    /// Indices into `vertices`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// The convex hull of `points`, or `None` when the points do not span 3D (fewer than 4 points,
/// collinear or coplanar) or quickhull fails on them.
pub fn convex_hull(points: &[Vec3]) -> Option<ConvexHull> {
    hull_with(points, false)
}

/// [`convex_hull`] by [`quickhull`](super::quickhull) first (several times faster on scans),
/// falling back to parry's hull where it doubts: for the min-volume fit, which builds many.
pub(crate) fn convex_hull_fast(points: &[Vec3]) -> Option<ConvexHull> {
    hull_with(points, true)
}

fn hull_with(points: &[Vec3], fast: bool) -> Option<ConvexHull> {
    if points.len() < 4 {
        return None;
    }
    let (lo, hi) = points
        .iter()
        .fold((points[0], points[0]), |(lo, hi), p| (lower_corner(lo, *p), upper_corner(hi, *p)));
    let center = (lo + hi) * 0.5;
    let scale = (hi - lo).max_element();
    if scale.is_nan() || scale <= 0.0 || !scale.is_finite() {
        return None;
    }
    let normalised: Vec<Vec3> = points.iter().map(|p| (*p - center) / scale).collect();
    let quick = if fast { super::quickhull::quickhull(&normalised) } else { None };
    let (vertices, triangles) = match quick {
        Some((indices, triangles)) => {
            (indices.iter().map(|&i| normalised[i as usize]).collect::<Vec<Vec3>>(), triangles)
        }
        None => parry3d_f64::transformation::try_convex_hull(&normalised).ok()?,
    };
    // Coplanar input gives a flat, zero-volume "hull": not a hull.
    let volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    if triangles.len() < 4 || volume.is_nan() || volume <= 1e-12 {
        return None;
    }
    Some(ConvexHull {
        vertices: vertices.into_iter().map(|v| v * scale + center).collect(),
        triangles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_far_away() {
        let offset = Vec3::splat(1e6);
        let mut points = Vec::new();
        for i in 0..8 {
            let c = Vec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
            points.push(c * 0.1 + offset);
        }
        points.push(Vec3::splat(0.05) + offset);
        let hull = convex_hull(&points).expect("a cube has a hull");
        assert_eq!(hull.vertices.len(), 8);
        assert_eq!(hull.triangles.len(), 12);
    }

    #[test]
    fn flat_and_tiny_inputs_have_no_hull() {
        assert!(convex_hull(&[]).is_none());
        assert!(convex_hull(&[Vec3::ZERO; 5]).is_none());
        let flat: Vec<Vec3> = (0..10).map(|i| Vec3::new(i as f64, (i * i) as f64, 0.0)).collect();
        assert!(convex_hull(&flat).is_none());
    }
}
