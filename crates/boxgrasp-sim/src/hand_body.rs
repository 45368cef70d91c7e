//! The SoftHand as rapier multibodies rooted at a fixed palm: phalanges joined by rolling joints
//! (twin parallel axes coupled 1:1), abduction joints, the synergy actuation, and the hand's
//! self-contacts of the ADAMS model (method.md section 8).
//!
//! The trial runs in the hand frame, so the palm is fixed at the identity and never has to
//! follow a commanded pose (method.md: a kinematic multibody root did not follow its pose).
//! Each rolling joint is actuated once, on one of its two revolutes (the 1:1 coupling shares
//! it): one implicit position motor with stiffness `k` and target `tau(t) / k` applies
//! `tau(t) - k q`, the torque law plus the return spring, stable (unlike rapier's joint springs,
//! method.md); the damper `c q'` is the multibody's own per-DoF damping, implicit in its mass
//! matrix (rapier gives every free angular DoF 0.1 N m s/rad by default: replaced here, on every
//! joint, by the hand file's values and 0 on the free twin axis). The damper sets the closing
//! speed.

use rapier3d::prelude::*;

use crate::config::{Finger, SimulationConfig};
use crate::open_hand::mm;

/// Collision groups: the hand touches the object and, through the self-contact groups below,
/// itself; the table touches only the object.
pub const HAND_GROUP: Group = Group::GROUP_1;
pub const OBJECT_GROUP: Group = Group::GROUP_2;
pub const TABLE_GROUP: Group = Group::GROUP_3;
/// The ADAMS self-contacts: every distal against the palm and its own first middle phalanx,
/// the thumb's distal against the index, middle and ring distals.
const PALM_GROUP: Group = Group::GROUP_4;
const DISTAL_GROUP: Group = Group::GROUP_5;
const OPPOSED_DISTAL_GROUP: Group = Group::GROUP_6;
const THUMB_DISTAL_GROUP: Group = Group::GROUP_7;
/// Bit of finger `f`'s distal (own-contact pairs), then of its first middle phalanx.
const FINGER_DISTAL_BIT: u32 = 7;
const FINGER_MID1_BIT: u32 = 15;

fn bit(index: u32) -> Group {
    Group::from_bits_truncate(1 << index)
}

/// The collision groups of a hand link: `finger` is its finger's index, `role` what it is.
fn link_groups(config: &SimulationConfig, finger: usize, role: LinkRole) -> InteractionGroups {
    let mut member = HAND_GROUP;
    let mut filter = OBJECT_GROUP;
    if config.hand_self_contacts {
        let name = config.fingers[finger].name.as_str();
        let f = finger as u32;
        match role {
            LinkRole::Palm => {
                member |= PALM_GROUP;
                filter |= DISTAL_GROUP;
            }
            LinkRole::Distal => {
                member |= DISTAL_GROUP | bit(FINGER_DISTAL_BIT + f);
                filter |= PALM_GROUP;
                if name == "thumb" {
                    member |= THUMB_DISTAL_GROUP;
                    filter |= OPPOSED_DISTAL_GROUP;
                } else {
                    filter |= bit(FINGER_MID1_BIT + f);
                    if matches!(name, "index" | "middle" | "ring") {
                        member |= OPPOSED_DISTAL_GROUP;
                        filter |= THUMB_DISTAL_GROUP;
                    }
                }
            }
            // The thumb's middle phalanx is next to its distal (no own-contact pair there).
            LinkRole::FirstMiddle if name != "thumb" => {
                member |= bit(FINGER_MID1_BIT + f);
                filter |= bit(FINGER_DISTAL_BIT + f);
            }
            LinkRole::FirstMiddle | LinkRole::Other => {}
        }
    }
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

/// The friction hook runs on the links that have self-contacts (every one of their contacts
/// passes through it, so the others skip it).
fn self_contact_hooks(config: &SimulationConfig, role: LinkRole) -> ActiveHooks {
    if config.hand_self_contacts && role != LinkRole::Other {
        ActiveHooks::MODIFY_SOLVER_CONTACTS
    } else {
        ActiveHooks::empty()
    }
}

#[derive(Clone, Copy, PartialEq)]
enum LinkRole {
    Palm,
    Distal,
    FirstMiddle,
    Other,
}

/// Sets the friction of the hand's self-contacts (rapier combines one coefficient per
/// collider, which cannot give 0.9 hand-object, 0.4 hand-hand and 0.7 object-table at once).
pub struct HandHandFriction {
    pub friction: f64,
}

impl PhysicsHooks for HandHandFriction {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let is_hand = |h: ColliderHandle| {
            context.colliders[h].collision_groups().memberships.contains(HAND_GROUP)
        };
        if is_hand(context.collider1)
            && is_hand(context.collider2)
            && let ModifiableContacts::Rigid(manifold) = &mut context.contacts
        {
            *manifold.friction = self.friction;
        }
    }
}

/// One actuated joint axis: a motor whose target follows the torque law.
#[derive(Clone, Debug)]
pub struct Actuator {
    pub joint: MultibodyJointHandle,
    pub torque_max_n_m: f64,
    pub time_constant_s: f64,
    pub preload_n_m: f64,
    pub spring_n_m_rad: f64,
}

impl Actuator {
    /// The motor target at time `t_s`: where the spring balances the torque.
    pub fn target_rad(&self, t_s: f64) -> f64 {
        let torque = self.torque_max_n_m * (1.0 - (-t_s / self.time_constant_s).exp());
        (torque + self.preload_n_m) / self.spring_n_m_rad
    }
}

/// Handles of the hand's parts in a world.
#[derive(Clone, Debug)]
pub struct HandBodies {
    pub palm: RigidBodyHandle,
    /// The fixed body each finger's multibody is rooted at (where the palm is).
    pub roots: Vec<RigidBodyHandle>,
    /// Colliders of the hand links (palm and phalanges) with their names, e.g. `index_distal`.
    pub link_colliders: Vec<(ColliderHandle, String)>,
    pub bodies: Vec<RigidBodyHandle>,
    pub actuators: Vec<Actuator>,
    /// The first revolute of every rolling joint of each finger (by finger, proximal first):
    /// its angle is the rolling joint's angle per axis.
    pub rolling_joints: Vec<Vec<MultibodyJointHandle>>,
    /// Every joint of the hand with its damping, N m s/rad.
    pub dampers: Vec<(MultibodyJointHandle, f64)>,
    /// Every joint of each finger in chain order (the abduction joint, then both revolutes of
    /// each rolling joint): what [`joint_angles_rad`] reads and `closed_hand` redraws.
    pub finger_joints: Vec<Vec<MultibodyJointHandle>>,
    /// Every limited joint with its limits, rad (about its axis, `AngX` of the joint frame):
    /// what [`crate::limit_guard::guard_limits`] gives the solver when a joint nears them.
    pub limits: Vec<(MultibodyJointHandle, [f64; 2])>,
}

/// Add the hand to `world` (palm fixed at the identity of the world frame = the hand frame).
pub fn build_hand(world: &mut PhysicsWorld, config: &SimulationConfig) -> HandBodies {
    let friction = config.hand_object_friction;
    let palm = world.insert_body(RigidBodyBuilder::fixed());
    let palm_half = mm(config.palm.size_mm) * 0.5;
    let palm_collider = ColliderBuilder::cuboid(palm_half.x, palm_half.y, palm_half.z)
        .translation(mm(config.palm.center_mm))
        .collision_groups(link_groups(config, 0, LinkRole::Palm))
        .active_hooks(self_contact_hooks(config, LinkRole::Palm))
        .friction(friction)
        .friction_combine_rule(CoefficientCombineRule::Min);
    let palm_collider = world.insert_collider(palm_collider, Some(palm));
    let mut hand = HandBodies {
        palm,
        roots: Vec::new(),
        link_colliders: vec![(palm_collider, "palm".to_string())],
        bodies: vec![palm],
        actuators: Vec::new(),
        rolling_joints: Vec::new(),
        dampers: Vec::new(),
        finger_joints: Vec::new(),
        limits: Vec::new(),
    };
    let mut couplings = Vec::new();
    for index in 0..config.fingers.len() {
        add_finger(world, config, index, &mut hand, &mut couplings);
    }
    if config.couple_twin_axes {
        for (first, second) in couplings {
            couple(&mut world.multibody_joints, first, second);
        }
    }
    for &(joint, damping) in &hand.dampers {
        if let Some((mb, link)) = world.multibody_joints.get_mut(joint) {
            let dof = mb.link(link).map(|l| l.assembly_id());
            if let Some(dof) = dof {
                mb.damping_mut()[dof] = damping;
            }
        }
    }
    hand
}

/// `q(second) = q(first)`: the two axes of one rolling joint turn by the same angle.
fn couple(
    joints: &mut MultibodyJointSet,
    first: MultibodyJointHandle,
    second: MultibodyJointHandle,
) {
    let (Some((_, link1)), Some((_, link2))) = (joints.get(first), joints.get(second)) else {
        return;
    };
    if let Some((mb, _)) = joints.get_mut(first) {
        // Revolute joints keep one free DoF, the angular x axis of the joint frame (axis 3).
        mb.add_dof_coupling(MultibodyDofCoupling {
            link1,
            dof1: 0,
            axis1: 3,
            link2,
            dof2: 0,
            axis2: 3,
            coeff: 1.0,
            offset: 0.0,
        });
    }
}

/// One phalanx segment: where its rolling surfaces start and end.
pub(crate) struct Segment {
    pub(crate) start: Vector,
    pub(crate) end: Vector,
}

/// Where one finger's phalanges lie with every joint at zero, hand frame, metres: what the trial
/// builds (`add_finger`) and what a figure draws (`open_hand`).
pub(crate) struct FingerLayout {
    /// The palm joint.
    pub(crate) base: Vector,
    /// From the first rolling axis to the last: the open finger's direction.
    pub(crate) along: Vector,
    /// The flexion axis, signed so that a positive angle moves the tip towards the palm normal.
    pub(crate) flex_axis: Vector,
    /// One per phalanx, proximal first.
    pub(crate) segments: Vec<Segment>,
}

impl FingerLayout {
    pub(crate) fn of(finger: &Finger) -> Self {
        let axes: Vec<Vector> = finger.axes_mm.iter().map(|p| mm(*p)).collect();
        let base = mm(finger.palm_joint_mm);
        let joints = axes.len() / 2;
        let along =
            if axes.len() >= 2 { (axes[axes.len() - 1] - axes[0]).normalize() } else { Vector::Y };
        // Flexion closes the hand: the tip moves towards the palm normal (+z) for a positive angle.
        let mut flex_axis = Vector::from_array(finger.flexion_axis).normalize();
        if flex_axis.cross(along).z < 0.0 {
            flex_axis = -flex_axis;
        }
        // Phalanx k runs from the distal axis of pair k-1 (or the palm joint) to the proximal
        // axis of pair k; the distal phalanx reaches past its axis by its own length.
        let mut segments: Vec<Segment> = Vec::new();
        for k in 0..=joints {
            let start = if k == 0 { base } else { axes[2 * k - 1] };
            let end = if k < joints {
                axes[2 * k]
            } else {
                // The rolling surfaces overlap the axis as the middle phalanges do:
                // (length - gap) / 2.
                let overhang = if k >= 2 {
                    let prev = &segments[k - 1];
                    let gap = (prev.end - prev.start).length();
                    ((finger.phalanges[k - 1].length_mm * 0.001 - gap) * 0.5).max(0.0)
                } else {
                    0.008
                };
                start + along * (finger.phalanges[k].length_mm * 0.001 - 2.0 * overhang)
            };
            segments.push(Segment { start, end });
        }
        Self { base, along, flex_axis, segments }
    }

    /// A phalanx's axes as columns: y along it, x the flexion axis made square to it.
    pub(crate) fn axes(&self, segment: &Segment) -> Matrix {
        let dir = (segment.end - segment.start).normalize_or(self.along);
        let x = (self.flex_axis - dir * self.flex_axis.dot(dir)).normalize_or(Vector::X);
        Matrix::from_cols(x, dir, x.cross(dir))
    }
}

fn add_finger(
    world: &mut PhysicsWorld,
    config: &SimulationConfig,
    finger_index: usize,
    hand: &mut HandBodies,
    couplings: &mut Vec<(MultibodyJointHandle, MultibodyJointHandle)>,
) {
    let finger: &Finger = &config.fingers[finger_index];
    let layout = FingerLayout::of(finger);
    let (base, flex_axis, segments) = (layout.base, layout.flex_axis, &layout.segments);
    let joints = segments.len() - 1;
    let axes: Vec<Vector> = finger.axes_mm.iter().map(|p| mm(*p)).collect();
    let flex_limit = config.flexion.limit_deg.to_radians();
    let mut rolling_joints = Vec::new();
    let mut chain = Vec::new();
    // Each finger is its own multibody, rooted at a fixed body that coincides with the palm:
    // five small systems (6-7 DoF each) are much cheaper to solve than one of 32 DoF.
    let root = world.insert_body(RigidBodyBuilder::fixed());
    hand.roots.push(root);
    let mut parent = root;
    let mut parent_pos = Vector::ZERO;
    for (k, (segment, phalanx)) in segments.iter().zip(&finger.phalanges).enumerate() {
        let center = (segment.start + segment.end) * 0.5;
        let role = match k {
            _ if k == joints => LinkRole::Distal,
            1 => LinkRole::FirstMiddle,
            _ => LinkRole::Other,
        };
        let rotation = Rotation::from_mat3(&layout.axes(segment));
        // Rounded edges (3 mm): a sharp box corner digs into the object and gives poor normals.
        let border = 0.003;
        let shape = ColliderBuilder::round_cuboid(
            phalanx.width_mm * 0.0005 - border,
            phalanx.length_mm * 0.0005 - border,
            phalanx.thickness_mm * 0.0005 - border,
            border,
        )
        .position(Pose::from_parts(Vector::ZERO, rotation))
        .mass(phalanx.mass_kg)
        .collision_groups(link_groups(config, finger_index, role))
        .active_hooks(self_contact_hooks(config, role))
        .friction(config.hand_object_friction)
        .friction_combine_rule(CoefficientCombineRule::Min);
        let name = format!("{}_{}", finger.name, phalanx.name);
        if k == 0 && finger.abduction.is_none() {
            // Welded to the palm (the middle finger): one more palm collider, with no
            // self-contact (it is not part of the ADAMS palm shell).
            let shape = shape.collision_groups(link_groups(config, finger_index, LinkRole::Other));
            let c = world.insert_collider(shape.translation(center), Some(hand.palm));
            hand.link_colliders.push((c, name));
            continue;
        }
        let body =
            world.insert_body(RigidBodyBuilder::dynamic().translation(center).can_sleep(false));
        let c = world.insert_collider(shape, Some(body));
        hand.link_colliders.push((c, name));
        hand.bodies.push(body);
        if k == 0 {
            let a = finger.abduction.as_ref().expect("checked above");
            let mut axis = Vector::from_array(a.axis).normalize();
            if axis.cross(center - base).dot(Vector::from_array(a.closing_direction)) < 0.0 {
                axis = -axis;
            }
            let limits = [a.limit_deg[0].to_radians(), a.limit_deg[1].to_radians()];
            let actuator =
                Motor { spring_n_m_rad: a.spring_n_m_rad, damping_n_m_s_rad: a.damping_n_m_s_rad };
            let joint =
                revolute(axis, base - parent_pos, base - center, Some(limits), Some(actuator));
            let handle = world.insert_multibody_joint(parent, body, joint);
            chain.extend(handle);
            if let Some(handle) = handle {
                hand.limits.push((handle, limits));
                hand.dampers.push((handle, a.damping_n_m_s_rad));
                hand.actuators.push(Actuator {
                    joint: handle,
                    torque_max_n_m: a.torque_max_n_m,
                    time_constant_s: a.time_constant_s,
                    preload_n_m: 0.0,
                    spring_n_m_rad: a.spring_n_m_rad,
                });
            }
        } else {
            // Rolling joint k-1: parent phalanx -> tiny link -> this phalanx.
            let (a1, a2) = (axes[2 * (k - 1)], axes[2 * (k - 1) + 1]);
            let link_pos = (a1 + a2) * 0.5;
            let m = config.rolling_link_mass_kg;
            let r = 0.005;
            let link = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .translation(link_pos)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        m,
                        Vector::splat(0.4 * m * r * r),
                    ))
                    .can_sleep(false),
            );
            hand.bodies.push(link);
            // One torque, spring and damper per rolling joint, on its second revolute; with the
            // twin axes uncoupled, each axis gets its own.
            let motor = Motor {
                spring_n_m_rad: config.flexion.spring_n_m_rad,
                damping_n_m_s_rad: finger.flexion_damping_n_m_s_rad[k - 1],
            };
            let first_motor = (!config.couple_twin_axes).then_some(motor);
            let limits = [-flex_limit, flex_limit];
            let j1 = revolute(flex_axis, a1 - parent_pos, a1 - link_pos, Some(limits), first_motor);
            let j2 = revolute(flex_axis, a2 - link_pos, a2 - center, Some(limits), Some(motor));
            let h1 = world.insert_multibody_joint(parent, link, j1);
            let h2 = world.insert_multibody_joint(link, body, j2);
            chain.extend(h1.into_iter().chain(h2));
            hand.limits.extend(h1.into_iter().chain(h2).map(|h| (h, limits)));
            let actuated = if config.couple_twin_axes { vec![h2] } else { vec![h1, h2] };
            let free = if config.couple_twin_axes { h1 } else { None };
            hand.dampers.extend(free.map(|h| (h, 0.0)));
            for h in actuated.into_iter().flatten() {
                hand.dampers.push((h, motor.damping_n_m_s_rad));
                hand.actuators.push(Actuator {
                    joint: h,
                    torque_max_n_m: config.flexion.torque_max_n_m,
                    time_constant_s: config.flexion.time_constant_s,
                    preload_n_m: config.flexion.preload_n_m,
                    spring_n_m_rad: motor.spring_n_m_rad,
                });
            }
            if let (Some(h1), Some(h2)) = (h1, h2) {
                couplings.push((h1, h2));
            }
            rolling_joints.extend(h1);
        }
        parent = body;
        parent_pos = center;
    }
    hand.rolling_joints.push(rolling_joints);
    hand.finger_joints.push(chain);
}

/// The spring and damper of a joint's motor.
#[derive(Clone, Copy)]
struct Motor {
    spring_n_m_rad: f64,
    damping_n_m_s_rad: f64,
}

/// A revolute joint about `axis` (same in both body frames: every body starts unrotated), with
/// its actuation-spring-damper motor at rest when it has one.
fn revolute(
    axis: Vector,
    anchor1: Vector,
    anchor2: Vector,
    limits: Option<[f64; 2]>,
    motor: Option<Motor>,
) -> GenericJoint {
    let mut joint = RevoluteJointBuilder::new(axis)
        .local_anchor1(anchor1)
        .local_anchor2(anchor2)
        .contacts_enabled(false);
    if let Some(limits) = limits {
        joint = joint.limits(limits);
    }
    if let Some(m) = motor {
        joint =
            joint.motor_model(MotorModel::ForceBased).motor_position(0.0, m.spring_n_m_rad, 0.0);
    }
    joint.build().into()
}

/// Set every motor's target for time `t_s`.
pub fn actuate(world: &mut PhysicsWorld, hand: &HandBodies, t_s: f64) {
    for a in &hand.actuators {
        if let Some((mb, link)) = world.multibody_joints.get_mut(a.joint)
            && let Some(link) = mb.link_mut(link)
        {
            link.joint.data.set_motor_position(
                JointAxis::AngX,
                a.target_rad(t_s),
                a.spring_n_m_rad,
                0.0,
            );
        }
    }
}

/// The angle per axis of each rolling joint (by finger, proximal first), radians.
pub fn rolling_angles_rad(world: &PhysicsWorld, hand: &HandBodies) -> Vec<Vec<f64>> {
    angles_rad(world, &hand.rolling_joints)
}

/// Every finger joint's angle (by finger, in [`HandBodies::finger_joints`] order), radians.
pub fn joint_angles_rad(world: &PhysicsWorld, hand: &HandBodies) -> Vec<Vec<f64>> {
    angles_rad(world, &hand.finger_joints)
}

/// The angle of each joint of each finger's list, radians.
fn angles_rad(world: &PhysicsWorld, fingers: &[Vec<MultibodyJointHandle>]) -> Vec<Vec<f64>> {
    fingers
        .iter()
        .map(|joints| {
            joints
                .iter()
                .filter_map(|&h| world.multibody_joints.get(h))
                .filter_map(|(mb, link)| mb.link(link))
                .map(|link| link.joint.coords()[3])
                .collect()
        })
        .collect()
}
