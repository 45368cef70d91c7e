//! Boxes of one-sided views. A camera sees the near half of an object, so a box fitted to its
//! points is too thin along the view. The prior used here: an object is about as deep as it is
//! wide (true of the cups, pots, bottles and kettles on a kitchen table), and it stands on the
//! support. So each box keeps its seen face and grows away from the camera, along its axis
//! nearest the view ray, to its horizontal width; or, when that axis is near vertical (a camera
//! looking down), down to the support plane.

use crate::geometry::OrientedBox;
use crate::math::{Mat3, Vec3};
use crate::perception::Plane;

/// Axes within 45 degrees of up count as vertical.
const VERTICAL_COS: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// `b` grown away from the camera at `eye` as the module says; unchanged when it is already as
/// deep as that.
pub fn extend_away_from_camera(b: &OrientedBox, eye: Vec3, support: &Plane) -> OrientedBox {
    let view = (b.center() - eye).normalize_or_zero();
    let up = support.normal;
    let axes = b.world_from_box.rotation_matrix();
    let i = (0..3)
        .max_by(|&a, &c| axes.col(a).dot(view).abs().total_cmp(&axes.col(c).dot(view).abs()))
        .unwrap_or(0);
    let away = axes.col(i) * axes.col(i).dot(view).signum();
    let half = b.half_extents[i];
    let grown_half = if away.dot(up).abs() > VERTICAL_COS {
        if away.dot(up) >= 0.0 {
            return *b; // growing away would go up, away from the support
        }
        let far_face_height = support.height(b.center() + away * half);
        half + 0.5 * far_face_height.max(0.0) / away.dot(up).abs()
    } else {
        let width = (0..3)
            .filter(|&j| j != i && axes.col(j).dot(up).abs() <= VERTICAL_COS)
            .map(|j| b.half_extents[j])
            .fold(0.0, f64::max);
        half.max(width)
    };
    if grown_half <= half {
        return *b;
    }
    let center = b.center() + away * (grown_half - half);
    let mut half_extents = b.half_extents;
    half_extents[i] = grown_half;
    let corners: Vec<Vec3> = (0..8)
        .map(|k| {
            let sign = |bit: i32| if k & bit == 0 { -1.0 } else { 1.0 };
            center
                + axes.col(0) * (sign(1) * half_extents.x)
                + axes.col(1) * (sign(2) * half_extents.y)
                + axes.col(2) * (sign(4) * half_extents.z)
        })
        .collect();
    OrientedBox::enclosing_with_axes(
        &corners,
        Mat3::from_cols(axes.col(0), axes.col(1), axes.col(2)),
    )
    .unwrap_or(*b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Pose;

    fn table() -> Plane {
        Plane { normal: Vec3::Z, offset_m: 0.0 }
    }

    #[test]
    fn a_half_cylinder_box_seen_from_the_side_grows_to_its_width_keeping_its_near_face() {
        // Seen from -y: 8 cm wide (x), 4 cm deep (y), 15 cm tall (z), near face at y = -0.04.
        let b = OrientedBox {
            world_from_box: Pose::from_axes(
                Mat3::from_cols(Vec3::Z, Vec3::X, Vec3::Y),
                Vec3::new(0.0, -0.02, 0.075),
            ),
            half_extents: Vec3::new(0.075, 0.04, 0.02),
        };
        let grown = extend_away_from_camera(&b, Vec3::new(0.0, -1.0, 0.3), &table());
        assert!((grown.half_extents - Vec3::new(0.075, 0.04, 0.04)).length() < 1e-12, "{grown:?}");
        // The near face stays at y = -0.04; the box now reaches y = +0.04.
        assert!((grown.center() - Vec3::new(0.0, 0.0, 0.075)).length() < 1e-12);
    }

    #[test]
    fn seen_from_above_a_box_grows_down_to_the_table() {
        let b = OrientedBox {
            world_from_box: Pose::from_translation(Vec3::new(0.0, 0.0, 0.09)),
            half_extents: Vec3::new(0.05, 0.04, 0.01),
        };
        let grown = extend_away_from_camera(&b, Vec3::new(0.0, 0.0, 1.0), &table());
        assert!((grown.center().z - 0.05).abs() < 1e-12, "{grown:?}");
        assert!((grown.half_extents - Vec3::new(0.05, 0.05, 0.04)).length() < 1e-12);
        // Already down to the table: unchanged.
        assert_eq!(extend_away_from_camera(&grown, Vec3::new(0.0, 0.0, 1.0), &table()), grown);
    }
}
