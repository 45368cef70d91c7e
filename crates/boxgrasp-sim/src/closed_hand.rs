//! The hand's links as a trial left them ([`ClosedHand`]: the palm's pose and every finger
//! joint's angle), by forward kinematics along the chains `hand_body::build_hand` builds: what
//! a figure draws to show a closed hand, with no physics world built.

use boxgrasp::error::{Error, Result};
use boxgrasp::hand::{HandBox, HandModel};
use boxgrasp::math::{Pose, Quat, Vec3};
use boxgrasp::simulation::ClosedHand;

use crate::config::{Finger, SimulationConfig};
use crate::hand_body::FingerLayout;
use crate::open_hand::{mm, palm_box, phalanx_box, phalanx_frame};

/// The palm and phalanges of `hand` where `closed` puts them (names as the trial's links),
/// each a pose in the frame of the pose tried and half extents, metres.
///
/// # Errors
/// The hand has no `[simulation]` table, or `closed` has another number of fingers or joints
/// than the hand (it was simulated with another hand).
pub fn closed_hand_links(hand: &HandModel, closed: &ClosedHand) -> Result<Vec<HandBox>> {
    closed_links(&SimulationConfig::of_hand(hand)?, closed)
}

/// [`closed_hand_links`] of a parsed table.
///
/// # Errors
/// As [`closed_hand_links`].
pub fn closed_links(config: &SimulationConfig, closed: &ClosedHand) -> Result<Vec<HandBox>> {
    let mismatch = |message: String| Error::Parameter { name: "closed_hand", message };
    if closed.joint_angles_rad.len() != config.fingers.len() {
        return Err(mismatch(format!(
            "{} fingers of joint angles for a hand of {} fingers: simulated with another hand?",
            closed.joint_angles_rad.len(),
            config.fingers.len()
        )));
    }
    if !closed.finger_roots.is_empty() && closed.finger_roots.len() != config.fingers.len() {
        return Err(mismatch(format!(
            "{} finger roots for a hand of {} fingers: simulated with another hand?",
            closed.finger_roots.len(),
            config.fingers.len()
        )));
    }
    let mut poses = closed.palm_pose.iter().chain(&closed.finger_roots).chain(&closed.object_pose);
    if let Some(bad) = poses.find(|p| !is_pose(p)) {
        return Err(mismatch(format!(
            "{bad:?} is no pose (x, y, z, then a unit quaternion): the results file is corrupt"
        )));
    }
    let palm = closed.hand_from_palm();
    let mut palm_link = palm_box(config);
    palm_link.hand_from_box = palm * palm_link.hand_from_box;
    let mut links = vec![palm_link];
    for (index, (finger, angles)) in config.fingers.iter().zip(&closed.joint_angles_rad).enumerate()
    {
        let needed = joint_count(finger);
        if angles.len() != needed {
            return Err(mismatch(format!(
                "{} joint angles for the {} finger, which has {needed}: simulated with another \
                 hand?",
                angles.len(),
                finger.name
            )));
        }
        if let Some(bad) = angles.iter().find(|a| !a.is_finite()) {
            return Err(mismatch(format!("the {} finger has a joint angle of {bad}", finger.name)));
        }
        let root = closed.hand_from_finger_root(index);
        links.extend(finger_links(finger, &palm, &root, angles));
    }
    Ok(links)
}

/// Finite, with a quaternion of unit length (as a grasps file's poses are checked).
fn is_pose(p: &[f64; 7]) -> bool {
    let q = Quat::from_xyzw(p[3], p[4], p[5], p[6]);
    p.iter().all(|v| v.is_finite()) && (q.length() - 1.0).abs() < 1e-3
}

/// The joints of `finger`'s chain: its abduction joint, two revolutes per rolling joint.
fn joint_count(finger: &Finger) -> usize {
    usize::from(finger.abduction.is_some()) + 2 * (finger.phalanges.len() - 1)
}

/// A body's pose from its parent's across a revolute joint, as a rapier multibody places it:
/// every body starts unrotated at its place with every joint at zero (`*_at`, hand frame), and
/// the joint turns by `angle_rad` about `axis` through `anchor`.
fn across_joint(
    parent: &Pose,
    parent_at: Vec3,
    anchor: Vec3,
    axis: Vec3,
    angle_rad: f64,
    at: Vec3,
) -> Pose {
    *parent
        * Pose::from_translation(anchor - parent_at)
        * Pose::from_rotation(Quat::from_axis_angle(axis, angle_rad))
        * Pose::from_translation(at - anchor)
}

/// One finger's phalanges, proximal first, from the poses of the palm and of the finger's root
/// and its chain's angles.
fn finger_links(finger: &Finger, palm: &Pose, root: &Pose, angles: &[f64]) -> Vec<HandBox> {
    let layout = FingerLayout::of(finger);
    let (base, flex_axis) = (layout.base, layout.flex_axis);
    let axes: Vec<Vec3> = finger.axes_mm.iter().map(|p| mm(*p)).collect();
    let mut angles = angles.iter().copied();
    let mut links = Vec::with_capacity(layout.segments.len());
    // The body each joint hangs from: the finger's root, at the palm.
    let (mut parent, mut parent_at) = (*root, Vec3::ZERO);
    for (k, (segment, phalanx)) in layout.segments.iter().zip(&finger.phalanges).enumerate() {
        let (rotation, center) = phalanx_frame(&layout, segment);
        let body = if k == 0 {
            match &finger.abduction {
                // On the palm body itself: the root stays the parent.
                None => {
                    let body = *palm * Pose::from_translation(center);
                    links.push(phalanx_box(
                        finger,
                        phalanx,
                        body * Pose::from_axes(rotation, Vec3::ZERO),
                    ));
                    continue;
                }
                Some(a) => {
                    let mut axis = Vec3::from_array(a.axis).normalize();
                    if axis.cross(center - base).dot(Vec3::from_array(a.closing_direction)) < 0.0 {
                        axis = -axis;
                    }
                    let angle = angles.next().unwrap_or(0.0);
                    across_joint(&parent, parent_at, base, axis, angle, center)
                }
            }
        } else {
            // Rolling joint k-1: parent phalanx -> tiny link between the twin axes -> phalanx.
            let (a1, a2) = (axes[2 * (k - 1)], axes[2 * (k - 1) + 1]);
            let link_at = (a1 + a2) * 0.5;
            let (q1, q2) = (angles.next().unwrap_or(0.0), angles.next().unwrap_or(0.0));
            let link = across_joint(&parent, parent_at, a1, flex_axis, q1, link_at);
            across_joint(&link, link_at, a2, flex_axis, q2, center)
        };
        links.push(phalanx_box(finger, phalanx, body * Pose::from_axes(rotation, Vec3::ZERO)));
        parent = body;
        parent_at = center;
    }
    links
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open_hand(config: &SimulationConfig) -> ClosedHand {
        let joint_angles_rad = config.fingers.iter().map(|f| vec![0.0; joint_count(f)]).collect();
        ClosedHand {
            palm_pose: None,
            finger_roots: Vec::new(),
            object_pose: None,
            joint_angles_rad,
        }
    }

    #[test]
    fn every_joint_at_zero_is_the_open_hand_and_the_palm_pose_moves_every_link() {
        let config = SimulationConfig::softhand().unwrap();
        let mut closed = open_hand(&config);
        let open = crate::open_links(&config);
        let same = |a: &[HandBox], moved: &Pose| {
            for (a, b) in a.iter().zip(&open) {
                assert_eq!(a.name, b.name);
                let b = *moved * b.hand_from_box;
                assert!(
                    (a.hand_from_box.translation - b.translation).length() < 1e-9,
                    "{}",
                    a.name
                );
                assert!(a.hand_from_box.rotation.dot(b.rotation).abs() > 1.0 - 1e-12, "{}", a.name);
                assert_eq!(
                    a.half_extents,
                    open.iter().find(|o| o.name == a.name).unwrap().half_extents
                );
            }
        };
        let links = closed_links(&config, &closed).unwrap();
        assert_eq!(links.len(), open.len());
        same(&links, &Pose::IDENTITY);
        let q = Quat::from_rotation_z(0.3);
        closed.palm_pose = Some([0.01, -0.02, 0.03, q.x, q.y, q.z, q.w]);
        same(&closed_links(&config, &closed).unwrap(), &closed.hand_from_palm());
    }

    #[test]
    fn flexing_a_finger_moves_its_tip_towards_the_palm_normal_only() {
        let config = SimulationConfig::softhand().unwrap();
        let mut closed = open_hand(&config);
        let index = config.fingers.iter().position(|f| f.name == "index").unwrap();
        let first_rolling = usize::from(config.fingers[index].abduction.is_some());
        for angle in closed.joint_angles_rad[index].iter_mut().skip(first_rolling) {
            *angle = 0.25;
        }
        let open = crate::open_links(&config);
        let links = closed_links(&config, &closed).unwrap();
        for (c, o) in links.iter().zip(&open) {
            let moved = c.hand_from_box.translation - o.hand_from_box.translation;
            if c.name == "index_distal" {
                assert!(moved.z > 0.02, "the tip curls towards +z: {moved}");
            } else if !c.name.starts_with("index_") || c.name == "index_prox" {
                assert!(moved.length() < 1e-12, "{} moved {moved}", c.name);
            }
        }
    }

    #[test]
    fn a_closed_hand_of_another_hand_or_a_broken_pose_is_refused() {
        let config = SimulationConfig::softhand().unwrap();
        let mut fewer = open_hand(&config);
        fewer.joint_angles_rad.pop();
        let e = closed_links(&config, &fewer).unwrap_err().to_string();
        assert!(e.contains("fingers") && e.contains("another hand"), "{e}");
        let mut short = open_hand(&config);
        short.joint_angles_rad[0].pop();
        let e = closed_links(&config, &short).unwrap_err().to_string();
        assert!(e.contains(&config.fingers[0].name) && e.contains("another hand"), "{e}");
        let mut zero_quaternion = open_hand(&config);
        zero_quaternion.object_pose = Some([0.0; 7]);
        let e = closed_links(&config, &zero_quaternion).unwrap_err().to_string();
        assert!(e.contains("no pose"), "{e}");
        let mut roots = open_hand(&config);
        roots.finger_roots = vec![[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]];
        assert!(closed_links(&config, &roots).is_err());
    }
}
