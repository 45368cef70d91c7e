//! The SoftHand as a rapier multibody rooted at a fixed palm: phalanges joined by rolling joints
//! (twin parallel axes coupled 1:1), abduction joints, limits, and the synergy actuation.
//!
//! The trial runs in the hand frame, so the palm is fixed at the identity and never has to
//! follow a commanded pose (method.md: a kinematic multibody root did not follow its pose).
//! Every joint's actuation and return spring is one implicit position motor: with stiffness `k`
//! and target `tau(t) / k` it applies `tau(t) - k q - c q'`, which is the torque law plus the
//! spring plus damping, and is stable with reachable limits (unlike rapier's joint springs).

use rapier3d::prelude::*;

use crate::config::{Finger, SimulationConfig};

/// Collision groups: the hand touches only the object, the table only the object.
pub const HAND_GROUP: Group = Group::GROUP_1;
pub const OBJECT_GROUP: Group = Group::GROUP_2;
pub const TABLE_GROUP: Group = Group::GROUP_3;

/// One actuated joint axis: a motor whose target follows the torque law.
#[derive(Clone, Debug)]
pub struct Actuator {
    pub joint: MultibodyJointHandle,
    pub torque_max_n_m: f64,
    pub time_constant_s: f64,
    pub spring_n_m_rad: f64,
}

impl Actuator {
    /// The motor target at time `t_s`: where the spring balances the torque.
    pub fn target_rad(&self, t_s: f64) -> f64 {
        let torque = self.torque_max_n_m * (1.0 - (-t_s / self.time_constant_s).exp());
        torque / self.spring_n_m_rad
    }
}

/// Handles of the hand's parts in a world.
#[derive(Clone, Debug)]
pub struct HandBodies {
    pub palm: RigidBodyHandle,
    /// Colliders of the hand links (palm and phalanges) with their names, e.g. `index_distal`.
    pub link_colliders: Vec<(ColliderHandle, String)>,
    pub bodies: Vec<RigidBodyHandle>,
    pub actuators: Vec<Actuator>,
    pub damping_n_m_s_rad: f64,
}

fn v3(p: [f64; 3]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

fn mm(p: [f64; 3]) -> Vector {
    v3(p) * 0.001
}

/// Add the hand to `world` (palm fixed at the identity of the world frame = the hand frame).
pub fn build_hand(world: &mut PhysicsWorld, config: &SimulationConfig) -> HandBodies {
    let groups = InteractionGroups::new(HAND_GROUP, OBJECT_GROUP, InteractionTestMode::And);
    let friction = config.hand_object_friction as f32;
    let palm = world.insert_body(RigidBodyBuilder::fixed());
    let palm_half = mm(config.palm.size_mm) * 0.5;
    let palm_collider = ColliderBuilder::cuboid(palm_half.x, palm_half.y, palm_half.z)
        .translation(mm(config.palm.center_mm))
        .collision_groups(groups)
        .friction(friction)
        .friction_combine_rule(CoefficientCombineRule::Min);
    let palm_collider = world.insert_collider(palm_collider, Some(palm));
    let mut hand = HandBodies {
        palm,
        link_colliders: vec![(palm_collider, "palm".to_string())],
        bodies: vec![palm],
        actuators: Vec::new(),
        damping_n_m_s_rad: config.joint_damping_n_m_s_rad,
    };
    let mut couplings = Vec::new();
    for finger in &config.fingers {
        add_finger(world, config, finger, &mut hand, &mut couplings, groups);
    }
    if config.couple_twin_axes {
        for (first, second) in couplings {
            couple(&mut world.multibody_joints, first, second);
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
struct Segment {
    start: Vector,
    end: Vector,
}

fn add_finger(
    world: &mut PhysicsWorld,
    config: &SimulationConfig,
    finger: &Finger,
    hand: &mut HandBodies,
    couplings: &mut Vec<(MultibodyJointHandle, MultibodyJointHandle)>,
    groups: InteractionGroups,
) {
    let axes: Vec<Vector> = finger.axes_mm.iter().map(|p| mm(*p)).collect();
    let base = mm(finger.palm_joint_mm);
    let joints = axes.len() / 2;
    let along =
        if axes.len() >= 2 { (axes[axes.len() - 1] - axes[0]).normalize() } else { Vector::Y };
    // Flexion closes the hand: the tip moves towards the palm normal (+z) for a positive angle.
    let mut flex_axis = v3(finger.flexion_axis).normalize();
    if flex_axis.cross(along).z < 0.0 {
        flex_axis = -flex_axis;
    }
    // Phalanx k runs from the distal axis of pair k-1 (or the palm joint) to the proximal axis
    // of pair k; the distal phalanx reaches past its axis by its own length.
    let mut segments = Vec::new();
    for k in 0..=joints {
        let start = if k == 0 { base } else { axes[2 * k - 1] };
        let end = if k < joints {
            axes[2 * k]
        } else {
            // The rolling surfaces overlap the axis as the middle phalanges do: (length - gap) / 2.
            let overhang = if k >= 2 {
                let prev = &segments[k - 1] as &Segment;
                let gap = (prev.end - prev.start).length();
                ((finger.phalanges[k - 1].length_mm as f32 * 0.001 - gap) * 0.5).max(0.0)
            } else {
                0.008
            };
            start + along * (finger.phalanges[k].length_mm as f32 * 0.001 - 2.0 * overhang)
        };
        segments.push(Segment { start, end });
    }
    let flex_limit = (config.flexion.limit_deg as f32).to_radians();
    let damping = config.joint_damping_n_m_s_rad as f32;
    // Each finger is its own multibody, rooted at a fixed body that coincides with the palm:
    // five small systems (6-7 DoF each) are much cheaper to solve than one of 32 DoF.
    let root = world.insert_body(RigidBodyBuilder::fixed());
    let mut parent = root;
    let mut parent_pos = Vector::ZERO;
    for (k, (segment, phalanx)) in segments.iter().zip(&finger.phalanges).enumerate() {
        let center = (segment.start + segment.end) * 0.5;
        let dir = (segment.end - segment.start).normalize_or(along);
        let x = (flex_axis - dir * flex_axis.dot(dir)).normalize_or(Vector::X);
        let rotation = Rotation::from_mat3(&Matrix::from_cols(x, dir, x.cross(dir)));
        // Rounded edges (3 mm): a sharp box corner digs into the object and gives poor normals.
        let border = 0.003_f32;
        let shape = ColliderBuilder::round_cuboid(
            phalanx.width_mm as f32 * 0.0005 - border,
            phalanx.length_mm as f32 * 0.0005 - border,
            phalanx.thickness_mm as f32 * 0.0005 - border,
            border,
        )
        .position(Pose::from_parts(Vector::ZERO, rotation))
        .mass(phalanx.mass_kg as f32)
        .collision_groups(groups)
        .friction(config.hand_object_friction as f32)
        .friction_combine_rule(CoefficientCombineRule::Min);
        let name = format!("{}_{}", finger.name, phalanx.name);
        if k == 0 && finger.abduction.is_none() {
            // Welded to the palm (the middle finger): one more palm collider.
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
            let mut axis = v3(a.axis).normalize();
            if axis.cross(center - base).dot(v3(a.closing_direction)) < 0.0 {
                axis = -axis;
            }
            let limits =
                [(a.limit_deg[0] as f32).to_radians(), (a.limit_deg[1] as f32).to_radians()];
            let joint =
                revolute(axis, base - parent_pos, base - center, limits, a.spring_n_m_rad, damping);
            let handle = world.insert_multibody_joint(parent, body, joint);
            if let Some(handle) = handle {
                hand.actuators.push(Actuator {
                    joint: handle,
                    torque_max_n_m: a.torque_max_n_m,
                    time_constant_s: a.time_constant_s,
                    spring_n_m_rad: a.spring_n_m_rad,
                });
            }
        } else {
            // Rolling joint k-1: parent phalanx -> tiny link -> this phalanx.
            let (a1, a2) = (axes[2 * (k - 1)], axes[2 * (k - 1) + 1]);
            let link_pos = (a1 + a2) * 0.5;
            let m = config.rolling_link_mass_kg as f32;
            let r = 0.005_f32;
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
            let spring = config.flexion.spring_n_m_rad;
            let j1 = revolute(
                flex_axis,
                a1 - parent_pos,
                a1 - link_pos,
                [0.0, flex_limit],
                spring,
                damping,
            );
            let j2 =
                revolute(flex_axis, a2 - link_pos, a2 - center, [0.0, flex_limit], spring, damping);
            let h1 = world.insert_multibody_joint(parent, link, j1);
            let h2 = world.insert_multibody_joint(link, body, j2);
            for h in [h1, h2].into_iter().flatten() {
                hand.actuators.push(Actuator {
                    joint: h,
                    torque_max_n_m: config.flexion.torque_max_n_m,
                    time_constant_s: config.flexion.time_constant_s,
                    spring_n_m_rad: spring,
                });
            }
            if let (Some(h1), Some(h2)) = (h1, h2) {
                couplings.push((h1, h2));
            }
        }
        parent = body;
        parent_pos = center;
    }
}

/// A revolute joint about `axis` (same in both body frames: every body starts unrotated) with
/// its actuation-and-spring motor at rest.
fn revolute(
    axis: Vector,
    anchor1: Vector,
    anchor2: Vector,
    limits: [f32; 2],
    spring_n_m_rad: f64,
    damping: f32,
) -> GenericJoint {
    RevoluteJointBuilder::new(axis)
        .local_anchor1(anchor1)
        .local_anchor2(anchor2)
        .limits(limits)
        .motor_model(MotorModel::ForceBased)
        .motor_position(0.0, spring_n_m_rad as f32, damping)
        .contacts_enabled(false)
        .build()
        .into()
}

/// Set every motor's target for time `t_s`.
pub fn actuate(world: &mut PhysicsWorld, hand: &HandBodies, t_s: f64) {
    let damping = hand.damping_n_m_s_rad as f32;
    for a in &hand.actuators {
        if let Some((mb, link)) = world.multibody_joints.get_mut(a.joint)
            && let Some(link) = mb.link_mut(link)
        {
            link.joint.data.set_motor_position(
                JointAxis::AngX,
                a.target_rad(t_s) as f32,
                a.spring_n_m_rad as f32,
                damping,
            );
        }
    }
}
