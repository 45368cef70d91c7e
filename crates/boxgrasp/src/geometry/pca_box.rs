//! The principal-axes box (the paper's FindBoundingBox, method.md section 2).

use super::oriented_box::bounds;
use super::{OrientedBox, symmetric_eigen};
use crate::math::{Mat3, Real, Vec3};

/// The box along the principal axes of `points`: eigenvectors of the covariance (divided by n)
/// sorted by decreasing eigenvalue, then the tight extents along them; the centre is the middle
/// of the extents (not the point mean). Axes are reordered by decreasing extent and signed as
/// [`OrientedBox::enclosing_with_axes`] says. Flat, thin or duplicated clouds give a flat, thin
/// or zero box. `None` for no points.
///
/// ```
/// use boxgrasp::geometry::pca_box;
/// use boxgrasp::math::Vec3;
/// let points: Vec<Vec3> = (0..100).map(|i| Vec3::new(i as f64 * 0.01, 0.0, 0.0)).collect();
/// let b = pca_box(&points).unwrap();
/// assert!((b.half_extents.x - 0.495).abs() < 1e-12 && b.half_extents.y == 0.0);
/// ```
pub fn pca_box(points: &[Vec3]) -> Option<OrientedBox> {
    let (lo, hi) = bounds(points)?;
    let reference = (lo + hi) * 0.5;
    let axes = principal_axes_about(points, reference, (hi - lo).max_element());
    Some(OrientedBox::enclosing_with_axes_about(points, axes, reference))
}

/// The principal axes of `points` (columns, decreasing variance, right-handed); identity for a
/// single repeated point. `None` for no points.
pub fn principal_axes(points: &[Vec3]) -> Option<Mat3> {
    let (lo, hi) = bounds(points)?;
    Some(principal_axes_about(points, (lo + hi) * 0.5, (hi - lo).max_element()))
}

/// [`principal_axes`] in one pass, with the points taken relative to `reference` and divided by
/// `scale` (the cloud's size) so that the solver sees numbers near 1 whatever the units and offset.
pub(crate) fn principal_axes_about(points: &[Vec3], reference: Vec3, scale: Real) -> Mat3 {
    if points.is_empty() || scale <= 0.0 || !scale.is_finite() {
        return Mat3::IDENTITY;
    }
    let inverse_scale = 1.0 / scale;
    let mut sum = Vec3::ZERO;
    let mut c = [0.0; 6];
    for p in points {
        let d = (*p - reference) * inverse_scale;
        sum += d;
        c[0] += d.x * d.x;
        c[1] += d.x * d.y;
        c[2] += d.x * d.z;
        c[3] += d.y * d.y;
        c[4] += d.y * d.z;
        c[5] += d.z * d.z;
    }
    let n = points.len() as Real;
    let m = sum / n;
    let covariance = Mat3::from_cols(
        Vec3::new(c[0] / n - m.x * m.x, c[1] / n - m.x * m.y, c[2] / n - m.x * m.z),
        Vec3::new(c[1] / n - m.x * m.y, c[3] / n - m.y * m.y, c[4] / n - m.y * m.z),
        Vec3::new(c[2] / n - m.x * m.z, c[4] / n - m.y * m.z, c[5] / n - m.z * m.z),
    );
    symmetric_eigen(covariance).vectors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Quat;

    fn assert_contains_all(b: &OrientedBox, points: &[Vec3], tolerance: Real) {
        for p in points {
            assert!(b.contains(*p, tolerance), "{p} outside {b:?}");
        }
    }

    #[test]
    fn rotated_box_cloud_is_recovered() {
        let rotation = Quat::from_euler(glam::EulerRot::ZYX, 0.4, 0.2, -0.3);
        let mut points = Vec::new();
        for i in 0..=20 {
            for j in 0..=10 {
                for k in 0..=4 {
                    let local = Vec3::new(i as f64 * 0.01, j as f64 * 0.01, k as f64 * 0.01);
                    points.push(rotation * local + Vec3::splat(1e6));
                }
            }
        }
        let b = pca_box(&points).unwrap();
        assert!((b.half_extents - Vec3::new(0.1, 0.05, 0.02)).abs().max_element() < 1e-6);
        assert!(
            (b.center() - (rotation * Vec3::new(0.1, 0.05, 0.02) + Vec3::splat(1e6))).length()
                < 1e-6
        );
        assert!((b.world_from_box.rotation_matrix().determinant() - 1.0).abs() < 1e-9);
        assert_contains_all(&b, &points, 1e-6);
    }

    #[test]
    fn centre_is_the_middle_of_the_extents_not_the_mean() {
        // Many points at one end: the mean is near x = 0, the box centre at x = 0.5.
        let mut points = vec![Vec3::ZERO; 50];
        points.push(Vec3::X);
        points.push(Vec3::new(0.5, 0.01, 0.0));
        let b = pca_box(&points).unwrap();
        assert!((b.center().x - 0.5).abs() < 0.01);
        // The farthest reach from the mean is on the +x side of the first axis.
        assert!(b.axis(0).dot(Vec3::X) > 0.0);
    }

    #[test]
    fn degenerate_clouds_give_valid_boxes() {
        assert!(pca_box(&[]).is_none());
        let same = pca_box(&[Vec3::splat(2.0); 4]).unwrap();
        assert_eq!(same.half_extents, Vec3::ZERO);
        assert_eq!(same.center(), Vec3::splat(2.0));
        let flat: Vec<Vec3> =
            (0..30).map(|i| Vec3::new((i % 6) as f64, (i / 6) as f64, 0.0)).collect();
        let b = pca_box(&flat).unwrap();
        assert!(b.half_extents.z.abs() < 1e-12 && b.half_extents.y > 1.0);
        assert!(b.half_extents.is_finite() && b.center().is_finite());
        assert_contains_all(&b, &flat, 1e-9);
    }
}
