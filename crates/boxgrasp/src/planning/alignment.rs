//! One hand pose per box (method.md section 5, with its corrections): the palm's width along the
//! box's longest side, approaching from above through the face whose normal is nearest to up,
//! or from outside the object when the box stands upright; a thin box standing on edge is taken
//! over an edge instead, palm down, fingers toward the object's inside.

use crate::geometry::OrientedBox;
use crate::math::{Mat3, Pose, Vec3};

/// The aligned hand pose of one box and how it was chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alignment {
    /// `object_from_hand` before any variation (x_t = 0, alpha_t = 0).
    pub object_from_hand: Pose,
    /// The outward normal `s` of the face the palm faces (hand z = -s), object frame.
    pub face_normal: Vec3,
    /// Whether the box's longest axis was nearest to up, so the hand came from the side.
    pub upright: bool,
    /// Whether the box is thin and on edge, so the hand came over one of its edges.
    pub over_edge: bool,
    /// Half the box's longest side: the x_t sweep covers `[-half_length_m, half_length_m]`.
    pub half_length_m: f64,
}

/// Align the hand to `oriented_box` (axes sorted longest first) of an object standing on `up`
/// with centre `object_center`, the palm `standoff_m` out from the face.
///
/// ```
/// use boxgrasp::geometry::OrientedBox;
/// use boxgrasp::math::{Pose, Vec3};
/// use boxgrasp::planning::align_hand;
/// // A 0.2 x 0.1 x 0.05 m box lying flat, its top face at z = 0.05.
/// let lying = OrientedBox {
///     world_from_box: Pose::from_translation(Vec3::new(0.0, 0.0, 0.025)),
///     half_extents: Vec3::new(0.1, 0.05, 0.025),
/// };
/// let a = align_hand(&lying, Vec3::Z, Vec3::ZERO, 0.005);
/// let hand = a.object_from_hand.rotation_matrix();
/// assert!((hand.z_axis - -Vec3::Z).length() < 1e-12); // palm faces down onto the box
/// assert!((hand.x_axis - Vec3::X).length() < 1e-12); // palm width along the longest side
/// assert!((a.object_from_hand.translation.z - 0.055).abs() < 1e-12);
/// ```
pub fn align_hand(
    oriented_box: &OrientedBox,
    up: Vec3,
    object_center: Vec3,
    standoff_m: f64,
) -> Alignment {
    let axes = [oriented_box.axis(0), oriented_box.axis(1), oriented_box.axis(2)];
    let half = oriented_box.half_extents;
    let center = oriented_box.center();
    // The signed axis nearest to `direction` among the box axes `candidates`, ties to the
    // earlier candidate and the positive sign.
    let nearest = |candidates: &[usize], direction: Vec3| -> (usize, f64) {
        let mut best = (candidates[0], 1.0, f64::NEG_INFINITY);
        for &i in candidates {
            for sign in [1.0, -1.0] {
                let score = (axes[i] * sign).dot(direction);
                if score > best.2 + 1e-12 {
                    best = (i, sign, score);
                }
            }
        }
        (best.0, best.1)
    };
    let (mut axis, mut sign) = nearest(&[0, 1, 2], up);
    let upright = axis == 0;
    if upright {
        // Approach from outside: the side axis nearest to the direction from the object's centre
        // to the box's. A lone upright box centred on the object has no outside: take +a2, so the
        // palm faces a narrow side and the fingers wrap the box's thinnest extent (a3).
        let outward = center - object_center;
        let size = half.max_element().max(f64::MIN_POSITIVE);
        let outward = if outward.length() > 1e-9 * size { outward } else { axes[1] };
        (axis, sign) = nearest(&[1, 2], outward);
    }
    let face_normal = axes[axis] * sign;
    let hand_x = axes[0];
    let hand_z = -face_normal;
    let hand_y = hand_z.cross(hand_x);
    let origin = center + face_normal * (half[axis] + standoff_m);
    Alignment {
        object_from_hand: Pose::from_axes(Mat3::from_cols(hand_x, hand_y, hand_z), origin),
        face_normal,
        upright,
        over_edge: false,
        half_length_m: half.x,
    }
}

/// The poses over the edges of a thin box standing on edge (its shortest side at most
/// `thin.max_thickness_m`, and that side's axis not the one nearest to up), nearest to up first;
/// empty for any other box. Over the edge face with outward normal `s` (one of the box's two
/// longer axes, in either sign, pointing up at least a little): palm down onto it (hand
/// z = -s), the palm's width along the edge, the fingers along the thin axis toward the object's
/// inside, the palm `standoff_m` above the edge and `thin.outward_offset_m` outward of it.
///
/// Which edge is free is left to the collision check: the caller takes the first whose x_t
/// sweep finds room.
pub fn align_over_edges(
    oriented_box: &OrientedBox,
    up: Vec3,
    object_center: Vec3,
    standoff_m: f64,
    thin: &crate::hand::ThinBoxGrasp,
) -> Vec<Alignment> {
    let axes = [oriented_box.axis(0), oriented_box.axis(1), oriented_box.axis(2)];
    let half = oriented_box.half_extents.to_array();
    let thin_axis = (0..3).min_by(|&a, &b| half[a].total_cmp(&half[b])).unwrap_or(2);
    let lies_flat = (0..3).all(|i| axes[thin_axis].dot(up).abs() >= axes[i].dot(up).abs());
    if 2.0 * half[thin_axis] > thin.max_thickness_m || lies_flat {
        return Vec::new();
    }
    let center = oriented_box.center();
    let inward = object_center - center;
    let fingers =
        if axes[thin_axis].dot(inward) < 0.0 { -axes[thin_axis] } else { axes[thin_axis] };
    let mut edges: Vec<(usize, f64)> = (0..3)
        .filter(|&i| i != thin_axis)
        .flat_map(|i| [(i, 1.0), (i, -1.0)])
        .filter(|&(i, sign)| (axes[i] * sign).dot(up) > 1e-9)
        .collect();
    edges.sort_by(|a, b| (axes[b.0] * b.1).dot(up).total_cmp(&(axes[a.0] * a.1).dot(up)));
    edges
        .into_iter()
        .map(|(i, sign)| {
            let face_normal = axes[i] * sign;
            let hand_z = -face_normal;
            let hand_x = fingers.cross(hand_z);
            let along = 3 - i - thin_axis;
            let origin =
                center + face_normal * (half[i] + standoff_m) - fingers * thin.outward_offset_m;
            Alignment {
                object_from_hand: Pose::from_axes(Mat3::from_cols(hand_x, fingers, hand_z), origin),
                face_normal,
                upright: false,
                over_edge: true,
                half_length_m: half[along],
            }
        })
        .collect()
}

impl Alignment {
    /// The same alignment with the hand turned half a turn about its palm normal: hand x = -a1.
    /// The box fit's axis signs are arbitrary (method.md section 2), so both are equally
    /// "aligned"; they differ in which side of the box the thumb is on.
    pub fn flipped(&self) -> Alignment {
        let turn = Pose::from_rotation(crate::math::Quat::from_rotation_z(std::f64::consts::PI));
        Alignment { object_from_hand: self.object_from_hand * turn, ..*self }
    }
}

/// The pose varied from the aligned one: `T = T_hand * Trans(x_t along hand x) * Rot_x(alpha_t)`
/// (method.md section 6).
pub fn varied_pose(aligned: &Pose, x_t_m: f64, alpha_t_rad: f64) -> Pose {
    *aligned
        * Pose::from_translation(Vec3::new(x_t_m, 0.0, 0.0))
        * Pose::from_rotation(crate::math::Quat::from_rotation_x(alpha_t_rad))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Quat;

    fn box_at(rotation: Quat, center: Vec3, half: Vec3) -> OrientedBox {
        OrientedBox { world_from_box: Pose::new(rotation, center), half_extents: half }
    }

    #[test]
    fn upside_down_box_axes_still_approach_from_above() {
        // The box frame's z points down: the corrected rule considers both signs.
        let flipped = box_at(
            Quat::from_rotation_x(std::f64::consts::PI),
            Vec3::new(0.0, 0.0, 0.03),
            Vec3::new(0.1, 0.05, 0.03),
        );
        let a = align_hand(&flipped, Vec3::Z, Vec3::ZERO, 0.005);
        assert!((a.face_normal - Vec3::Z).length() < 1e-12);
        assert!((a.object_from_hand.translation - Vec3::new(0.0, 0.0, 0.065)).length() < 1e-12);
        let r = a.object_from_hand.rotation_matrix();
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        assert!(!a.upright);
    }

    #[test]
    fn upright_box_is_approached_from_outside() {
        // A tall box standing at +x of the object's centre (a handle, say).
        let standing = box_at(
            Quat::from_rotation_y(-std::f64::consts::FRAC_PI_2), // box x -> world z
            Vec3::new(0.08, 0.0, 0.1),
            Vec3::new(0.1, 0.02, 0.01),
        );
        let a = align_hand(&standing, Vec3::Z, Vec3::new(0.0, 0.0, 0.1), 0.005);
        assert!(a.upright);
        let r = a.object_from_hand.rotation_matrix();
        assert!(r.z_axis.dot(Vec3::Z).abs() < 1e-12, "from the side");
        assert!((a.face_normal - Vec3::X).length() < 1e-12, "from outside: +x");
        assert!((a.object_from_hand.translation.x - (0.08 + 0.01 + 0.005)).abs() < 1e-12);
        assert!(r.x_axis.dot(Vec3::Z).abs() > 1.0 - 1e-12, "palm width along the height");
    }

    #[test]
    fn a_thin_wall_standing_on_edge_is_taken_over_its_top_edge_fingers_inward() {
        // A 100 x 60 x 8 mm slice of a cup's wall at +x of the cup's axis: a1 up, a3 radial.
        let wall = box_at(
            Quat::from_rotation_y(-std::f64::consts::FRAC_PI_2),
            Vec3::new(0.04, 0.0, 0.05),
            Vec3::new(0.05, 0.03, 0.004),
        );
        let thin = crate::hand::ThinBoxGrasp { max_thickness_m: 0.02, outward_offset_m: 0.025 };
        let center = Vec3::new(0.0, 0.0, 0.05);
        let edges = align_over_edges(&wall, Vec3::Z, center, 0.005, &thin);
        assert_eq!(edges.len(), 1, "only the top edge faces up");
        let a = edges[0];
        let r = a.object_from_hand.rotation_matrix();
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        assert!((r.z_axis + Vec3::Z).length() < 1e-12, "palm down");
        assert!((r.y_axis + Vec3::X).length() < 1e-12, "fingers toward the cup's axis");
        assert!(r.x_axis.dot(Vec3::Y).abs() > 1.0 - 1e-12, "palm width along the wall");
        let expected = Vec3::new(0.04 + 0.025, 0.0, 0.1 + 0.005);
        assert!((a.object_from_hand.translation - expected).length() < 1e-12);
        assert!((a.half_length_m - 0.03).abs() < 1e-12);
        assert!(a.over_edge);
        // Thicker than the hand's limit, or lying flat: not a thin box on edge.
        let thick =
            box_at(wall.world_from_box.rotation, wall.center(), Vec3::new(0.05, 0.03, 0.015));
        assert!(align_over_edges(&thick, Vec3::Z, center, 0.005, &thin).is_empty());
        let flat = box_at(Quat::IDENTITY, Vec3::ZERO, Vec3::new(0.05, 0.03, 0.004));
        assert!(align_over_edges(&flat, Vec3::Z, center, 0.005, &thin).is_empty());
    }

    #[test]
    fn flipping_turns_the_hand_about_its_palm_normal() {
        let lying = box_at(Quat::IDENTITY, Vec3::new(0.0, 0.0, 0.025), Vec3::new(0.1, 0.05, 0.025));
        let a = align_hand(&lying, Vec3::Z, Vec3::ZERO, 0.005);
        let f = a.flipped();
        let (r, q) = (a.object_from_hand.rotation_matrix(), f.object_from_hand.rotation_matrix());
        assert!((q.x_axis + r.x_axis).length() < 1e-12);
        assert!((q.y_axis + r.y_axis).length() < 1e-12);
        assert!((q.z_axis - r.z_axis).length() < 1e-12);
        assert_eq!(f.object_from_hand.translation, a.object_from_hand.translation);
    }

    #[test]
    fn variation_slides_along_and_turns_about_hand_x() {
        let aligned = Pose::new(Quat::from_rotation_z(0.4), Vec3::new(0.1, 0.2, 0.3));
        let varied = varied_pose(&aligned, 0.02, 0.3);
        let x = aligned.rotation_matrix().x_axis;
        assert!((varied.translation - (aligned.translation + 0.02 * x)).length() < 1e-12);
        assert!((varied.rotation_matrix().x_axis - x).length() < 1e-12);
        let tilt = varied.rotation_matrix().z_axis.dot(aligned.rotation_matrix().z_axis);
        assert!((tilt - 0.3f64.cos()).abs() < 1e-12);
    }
}
