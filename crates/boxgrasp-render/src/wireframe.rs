//! Box wireframes: the eight corners of a box and its twelve edges, shared by the figures and
//! the 3D scene.

use boxgrasp::geometry::OrientedBox;
use boxgrasp::hand::HandBox;
use boxgrasp::math::{Pose, Vec3};

/// Corner `i` has sign `-` or `+` along box axis k according to bit k of `i`.
const CORNER_SIGNS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [-1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0],
];

/// The twelve edges as pairs of corner indices (corners differing in exactly one bit).
pub const BOX_EDGES: [[u32; 2]; 12] = [
    [0, 1],
    [2, 3],
    [4, 5],
    [6, 7],
    [0, 2],
    [1, 3],
    [4, 6],
    [5, 7],
    [0, 4],
    [1, 5],
    [2, 6],
    [3, 7],
];

/// The corners of the box with pose `frame_from_box` and `half_extents`, in `frame`.
pub fn box_corners(frame_from_box: &Pose, half_extents: Vec3) -> [Vec3; 8] {
    CORNER_SIGNS.map(|s| frame_from_box.transform_point(Vec3::from_array(s) * half_extents))
}

/// The corners of an oriented box in its world frame.
pub fn oriented_box_corners(b: &OrientedBox) -> [Vec3; 8] {
    box_corners(&b.world_from_box, b.half_extents)
}

/// The corners of one hand box for the hand at `object_from_hand`, in the object frame.
pub fn hand_box_corners(object_from_hand: &Pose, hand_box: &HandBox) -> [Vec3; 8] {
    box_corners(&(*object_from_hand * hand_box.hand_from_box), hand_box.half_extents)
}

/// The twelve edges of a box as segments between its corners.
pub fn edges(corners: &[Vec3; 8]) -> impl Iterator<Item = (Vec3, Vec3)> + '_ {
    BOX_EDGES.iter().map(|[a, b]| (corners[*a as usize], corners[*b as usize]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_edge_has_the_length_of_one_side() {
        let b = OrientedBox {
            world_from_box: Pose::new(
                boxgrasp::math::Quat::from_rotation_z(0.4),
                Vec3::new(1.0, 2.0, 3.0),
            ),
            half_extents: Vec3::new(0.3, 0.2, 0.1),
        };
        let corners = oriented_box_corners(&b);
        let mut lengths: Vec<f64> = edges(&corners).map(|(a, b)| (a - b).length()).collect();
        lengths.sort_by(f64::total_cmp);
        for (i, expected) in [0.2, 0.4, 0.6].into_iter().enumerate() {
            for l in &lengths[4 * i..4 * i + 4] {
                assert!((l - expected).abs() < 1e-12, "{lengths:?}");
            }
        }
        for c in corners {
            assert!(b.contains(c, 1e-9));
        }
    }
}
