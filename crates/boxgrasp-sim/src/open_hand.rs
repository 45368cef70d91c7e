//! The open hand's links (palm and phalanges) as boxes in the hand frame, from the hand file's
//! `[simulation]` kinematics alone: what a figure draws to show the hand as a hand, with no
//! physics world built. The poses are those `hand_body::build_hand` gives the bodies at the
//! start of a trial (every joint at zero; a test checks the two agree).

use boxgrasp::error::Result;
use boxgrasp::hand::{HandBox, HandModel};
use boxgrasp::math::{Mat3, Pose, Vec3};

use crate::config::{Finger, Phalanx, SimulationConfig};
use crate::hand_body::{FingerLayout, Segment};

/// The open hand's palm and phalanges of `hand` (names as the trial's links, e.g.
/// `index_distal`), each a pose in the hand frame and half extents, metres.
///
/// # Errors
/// The hand has no `[simulation]` table (and is no softhand preset), or a malformed one.
pub fn open_hand_links(hand: &HandModel) -> Result<Vec<HandBox>> {
    Ok(open_links(&SimulationConfig::of_hand(hand)?))
}

/// [`open_hand_links`] of a parsed table.
pub fn open_links(config: &SimulationConfig) -> Vec<HandBox> {
    let mut links = vec![palm_box(config)];
    for finger in &config.fingers {
        let layout = FingerLayout::of(finger);
        links.extend(layout.segments.iter().zip(&finger.phalanges).map(|(segment, phalanx)| {
            let (rotation, center) = phalanx_frame(&layout, segment);
            phalanx_box(finger, phalanx, Pose::from_axes(rotation, center))
        }));
    }
    links
}

/// A hand file's millimetres as metres.
pub(crate) fn mm(p: [f64; 3]) -> Vec3 {
    Vec3::from_array(p) * 0.001
}

/// The palm's box in the palm body's frame (the hand frame while the palm is at its pose).
pub(crate) fn palm_box(config: &SimulationConfig) -> HandBox {
    HandBox {
        name: "palm".into(),
        hand_from_box: Pose::from_translation(mm(config.palm.center_mm)),
        half_extents: mm(config.palm.size_mm) * 0.5,
    }
}

/// A phalanx's axes and centre in the open hand, placed by [`FingerLayout`] as the trial places
/// it.
pub(crate) fn phalanx_frame(layout: &FingerLayout, segment: &Segment) -> (Mat3, Vec3) {
    let axes = layout.axes(segment);
    let rotation = Mat3::from_cols(axes.x_axis, axes.y_axis, axes.z_axis);
    (rotation, (segment.start + segment.end) * 0.5)
}

/// A phalanx's box (named as the trial's link, e.g. `index_distal`) at `hand_from_box`.
pub(crate) fn phalanx_box(finger: &Finger, phalanx: &Phalanx, hand_from_box: Pose) -> HandBox {
    HandBox {
        name: format!("{}_{}", finger.name, phalanx.name),
        hand_from_box,
        half_extents: Vec3::new(phalanx.width_mm, phalanx.length_mm, phalanx.thickness_mm) * 0.0005,
    }
}

#[cfg(test)]
mod tests {
    use rapier3d::prelude::PhysicsWorld;

    use super::*;

    #[test]
    fn each_finger_stays_within_its_reach_and_points_along_the_fingers() {
        let config = SimulationConfig::softhand().unwrap();
        let links = open_links(&config);
        let corners = |b: &HandBox| -> Vec<Vec3> {
            (0..8)
                .map(|k| {
                    let sign = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
                    let local = Vec3::new(sign(0), sign(1), sign(2)) * b.half_extents;
                    b.hand_from_box.transform_point(local)
                })
                .collect()
        };
        for finger in &config.fingers {
            let base = mm(finger.palm_joint_mm);
            let length: f64 = finger.phalanges.iter().map(|p| p.length_mm * 0.001).sum();
            let widest =
                finger.phalanges.iter().map(|p| p.width_mm.max(p.thickness_mm)).fold(0.0, f64::max);
            let reach = length + widest * 0.001;
            let own: Vec<&HandBox> =
                links.iter().filter(|l| l.name.starts_with(&format!("{}_", finger.name))).collect();
            assert_eq!(own.len(), finger.phalanges.len(), "{}", finger.name);
            for link in &own {
                for c in corners(link) {
                    assert!((c - base).length() <= reach, "{}: {c} beyond {reach} m", link.name);
                }
            }
            // Open: the tip is the farthest link from the palm joint, away along the finger.
            let distal = own.last().unwrap().hand_from_box.translation;
            let proximal = own[0].hand_from_box.translation;
            assert!(
                (distal - base).length() > (proximal - base).length() + 0.04,
                "{}",
                finger.name
            );
        }
        // The long fingers point along +y of the hand frame, past the palm.
        let palm_top = links[0].hand_from_box.translation.y + links[0].half_extents.y;
        let tip = links.iter().find(|l| l.name == "middle_distal").unwrap();
        assert!(tip.hand_from_box.translation.y > palm_top, "{tip:?}");
    }

    #[test]
    fn the_links_are_where_the_trial_builds_them() {
        let config = SimulationConfig::softhand().unwrap();
        let links = open_links(&config);
        assert_eq!(links.len(), 1 + 19, "palm and 19 phalanges");
        let mut world = PhysicsWorld::new();
        let bodies = crate::hand_body::build_hand(&mut world, &config);
        assert_eq!(bodies.link_colliders.len(), links.len());
        for ((handle, name), link) in bodies.link_colliders.iter().zip(&links) {
            assert_eq!(name, &link.name);
            let collider = &world.colliders[*handle];
            let position = collider.position();
            let at = position.translation;
            assert!((at - link.hand_from_box.translation).length() < 1e-5, "{name}: {at}");
            let shape = collider.shape();
            let half = match (shape.as_cuboid(), shape.as_round_cuboid()) {
                (Some(c), _) => c.half_extents,
                (_, Some(r)) => r.inner_shape.half_extents + Vec3::splat(r.border_radius),
                _ => panic!("{name}: not a box"),
            };
            for axis in 0..3 {
                // The link's box axis `axis`, in the hand frame, from both.
                let ours = link.hand_from_box.transform_vector(Vec3::AXES[axis]);
                let theirs = position.rotation * Vec3::AXES[axis];
                assert!((ours - theirs).length() < 1e-5, "{name} axis {axis}: {ours} {theirs}");
                let h = half[axis];
                assert!((h - link.half_extents[axis]).abs() < 1e-6, "{name}: {h}");
            }
        }
    }
}
