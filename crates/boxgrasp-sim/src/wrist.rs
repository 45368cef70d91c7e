//! The palm held by a compliant wrist, or moved in by an approach (issue 17); the fixed palm of
//! the ADAMS model (method.md section 8) never comes here.
//!
//! Compliant, `coupled` model: the palm body becomes dynamic, with its share of the hand's mass
//! and inertia (the phalanges keep their own), joined to the wrist (fixed, or kinematic when the
//! hand approaches) by a 6-DoF impulse joint whose six force-based position motors are the
//! impedance's springs and dampers. The fingers stay five small multibodies (one 38-DoF
//! multibody costs ten times as much, BENCHMARKS.md), each rooted at a free body welded to the
//! palm by a fixed impulse joint, so that the contact forces on the phalanges reach the palm
//! through the solver; the arm carries the hand's weight: gravity does not act on the hand.
//! Compliant, `admittance` model: the hand stays exactly as the fixed palm builds it, and
//! [`crate::admittance`] moves the world around it instead ([`crate::moving_frame`]: the
//! simulation runs in the palm's frame). A fixed wrist that approaches makes the palm kinematic,
//! and the fingers' fixed roots follow it after each step.

use rapier3d::prelude::*;

use boxgrasp::math::{Quat as QuatF64, Vec3 as Vec3F64};
use boxgrasp::simulation::{PalmMotion, WristMode};

use crate::admittance::Admittance;
use crate::config::{SimulationConfig, WristModel};
use crate::contact_wrench::contact_wrench;
use crate::hand_body::HandBodies;
use crate::moving_frame::MovingFrame;
use crate::open_hand::mm;

/// How the palm is held.
#[derive(Clone, Debug)]
enum Hold {
    /// Kinematic, carried exactly by the wrist (an approach with a fixed wrist).
    Kinematic,
    /// Dynamic, on the coupled model's spring-damper joint, the fingers on welded roots.
    Coupled,
    /// Fixed as the fixed palm's; the admittance wrist moves the world around it.
    Admittance(Box<MovingFrame>),
}

/// The bodies that hold and move the palm, and what it did.
#[derive(Clone, Debug)]
pub struct PalmMount {
    /// The wrist body (none for the admittance wrist, which moves the world instead).
    wrist: Option<RigidBodyHandle>,
    /// The fixed bodies that must be moved with a kinematic palm: the fingers' roots.
    followers: Vec<RigidBodyHandle>,
    hold: Hold,
    /// The wrist's start along the hand's z (m, negative: behind the pose) and its speed in.
    start_z_m: f64,
    speed_m_s: f64,
    /// The palm's offset from the wrist, sampled after every step.
    pub motion: PalmMotion,
}

/// Free the palm of `hand` (built fixed by [`crate::hand_body::build_hand`]) as the hand file's
/// `[simulation.wrist]` says, or `None` when it stays fixed at the pose.
pub fn mount_palm(
    world: &mut PhysicsWorld,
    hand: &HandBodies,
    config: &SimulationConfig,
) -> Option<PalmMount> {
    let w = &config.wrist;
    if !w.palm_moves() {
        return None;
    }
    let compliant = w.mode == WristMode::Compliant;
    if compliant && w.model == WristModel::Admittance {
        // Nothing of the hand changes: the trial moves the world (`moving_frame.rs`).
        let c = Vec3F64::from_array(config.palm.center_mm.map(|v| v * 0.001));
        let frame = MovingFrame::new(Admittance::new(w, c), -w.approach_m, w.approach_speed_m_s);
        return Some(PalmMount {
            wrist: None,
            followers: Vec::new(),
            hold: Hold::Admittance(Box::new(frame)),
            start_z_m: -w.approach_m,
            speed_m_s: w.approach_speed_m_s,
            motion: PalmMotion::default(),
        });
    }
    let coupled = compliant && w.model == WristModel::Coupled;
    let start = Pose::from_translation(Vector::new(0.0, 0.0, -w.approach_m));
    let com = mm(config.palm.center_mm);
    let palm = hand.palm;
    // Every hand body to the start (the phalanges too: their colliders must be there for the
    // first step's contacts, before the multibodies place them from their roots).
    // (`hand.bodies` holds the palm and the phalanges; the roots are apart.)
    for &b in hand.bodies.iter().chain(&hand.roots) {
        let pose = start * *world.bodies[b].position();
        world.bodies[b].set_position(pose, false);
    }
    let mut followers = Vec::new();
    if coupled {
        // The palm's share of the hand's mass: the rest is the phalanges' own.
        let fingers: f64 = config
            .fingers
            .iter()
            .map(|f| {
                let phalanges: f64 = f.phalanges.iter().map(|p| p.mass_kg).sum();
                phalanges + config.rolling_link_mass_kg * (f.axes_mm.len() / 2) as f64
            })
            .sum();
        let palm_mass = (w.hand_mass_kg - fingers).max(0.1 * w.hand_mass_kg);
        let i = w.hand_inertia_kg_m2;
        let share = palm_mass / w.hand_mass_kg;
        let inertia = Vector::from_array(i) * share;
        let colliders: Vec<ColliderHandle> = world.bodies[palm].colliders().to_vec();
        for c in colliders {
            world.colliders[c].set_density(0.0);
        }
        let body = &mut world.bodies[palm];
        body.set_body_type(RigidBodyType::Dynamic, true);
        body.set_additional_mass_properties(MassProperties::new(com, palm_mass, inertia), true);
        // The arm carries the hand's weight (gravity compensation).
        for &b in &hand.bodies {
            world.bodies[b].set_gravity_scale(0.0, false);
        }
        // Each finger's root becomes a free body welded to the palm: contact forces on the
        // phalanges reach the palm through the welds.
        let tiny = MassProperties::new(Vector::ZERO, 1e-3, Vector::splat(1e-7));
        for &root in &hand.roots {
            let body = &mut world.bodies[root];
            body.set_body_type(RigidBodyType::Dynamic, true);
            body.set_additional_mass_properties(tiny, true);
            body.set_gravity_scale(0.0, false);
            world.insert_impulse_joint(palm, root, FixedJointBuilder::new().build());
            free_root_undamped(world, root);
        }
    } else {
        world.bodies[palm].set_body_type(RigidBodyType::KinematicPositionBased, true);
        followers = hand.roots.clone();
    }
    let wrist = if w.approach_m > 0.0 {
        RigidBodyBuilder::kinematic_position_based()
    } else {
        RigidBodyBuilder::fixed()
    };
    let wrist = world.insert_body(wrist.pose(start));
    if coupled {
        let (k, k_rot) = (w.stiffness_n_m, w.rotational_stiffness_n_m_rad);
        let (c, c_rot) = (w.damping_n_s_m(), w.rotational_damping_n_m_s_rad());
        let axes = [
            (JointAxis::LinX, k, c),
            (JointAxis::LinY, k, c),
            (JointAxis::LinZ, k, c),
            (JointAxis::AngX, k_rot, c_rot[0]),
            (JointAxis::AngY, k_rot, c_rot[1]),
            (JointAxis::AngZ, k_rot, c_rot[2]),
        ];
        // About the hand's centre of mass: translation and rotation do not couple there.
        let mut joint = GenericJointBuilder::new(JointAxesMask::empty())
            .local_anchor1(com)
            .local_anchor2(com)
            .contacts_enabled(false);
        for (axis, stiffness, damping) in axes {
            joint = joint
                .motor_model(axis, MotorModel::ForceBased)
                .motor_position(axis, 0.0, stiffness, damping);
        }
        world.insert_impulse_joint(wrist, palm, joint.build());
    }
    let hold = if coupled { Hold::Coupled } else { Hold::Kinematic };
    Some(PalmMount {
        wrist: Some(wrist),
        followers,
        hold,
        start_z_m: -w.approach_m,
        speed_m_s: w.approach_speed_m_s,
        motion: PalmMotion::default(),
    })
}

/// Take rapier's default damping off the free joint of the multibody rooted at `root`. rapier
/// gives every free angular DoF 0.1 N m s/rad, and a multibody's root starts as a free joint
/// (a fixed root drops it at the first step, so the fixed palm never has it); on the dynamic
/// roots welded to the palm it was a damper from the palm to the world, 5 x 0.1 N m s/rad
/// about every axis, more than the wrist's own damping, which soaked up the fingers' reaction
/// torques (the hand's angular momentum was not conserved) and slowed the palm's yield. A body
/// in free space has none: the palm's only damping is the wrist's.
fn free_root_undamped(world: &mut PhysicsWorld, root: RigidBodyHandle) {
    let joints = &mut world.multibody_joints;
    let Some(id) = joints.rigid_body_link(root).copied() else {
        return;
    };
    let Some(mb) = joints.get_multibody_mut(id.multibody) else {
        return;
    };
    // The root's DoFs as the body is now (dynamic: the free joint's six).
    mb.forward_kinematics(&world.bodies, true);
    let Some(link) = mb.link(0) else {
        return;
    };
    let (first, n) = (link.assembly_id(), link.joint().ndofs());
    for dof in first..first + n {
        mb.damping_mut()[dof] = 0.0;
    }
}

impl PalmMount {
    /// Whether the fingers' chains may be rooted off the palm: on the coupled model's welds,
    /// which give.
    pub fn roots_off_palm(&self) -> bool {
        matches!(self.hold, Hold::Coupled)
    }

    /// The admittance wrist's moving frame (the simulation runs in the palm's frame), if it is
    /// that wrist.
    pub fn moving_frame(&self) -> Option<&MovingFrame> {
        match &self.hold {
            Hold::Admittance(frame) => Some(frame),
            _ => None,
        }
    }

    /// [`Self::moving_frame`], to change.
    pub fn moving_frame_mut(&mut self) -> Option<&mut MovingFrame> {
        match &mut self.hold {
            Hold::Admittance(frame) => Some(frame),
            _ => None,
        }
    }

    /// The wrist's commanded pose at time `t_s`: on its way in, then at the pose.
    fn wrist_pose(&self, t_s: f64) -> Pose {
        let z = (self.start_z_m + self.speed_m_s * t_s).min(0.0);
        Pose::from_translation(Vector::new(0.0, 0.0, z))
    }

    /// Before the step from `t_s` to `t_s + dt_s`: move the wrist (and a kinematic palm) on, or
    /// (admittance) the world around the hand.
    pub fn before_step(
        &mut self,
        world: &mut PhysicsWorld,
        hand: &HandBodies,
        t_s: f64,
        dt_s: f64,
    ) {
        if let Hold::Admittance(frame) = &mut self.hold {
            frame.before_step(world, t_s, dt_s);
            return;
        }
        if self.start_z_m == 0.0 {
            return;
        }
        let (Some(wrist), next) = (self.wrist, self.wrist_pose(t_s + dt_s)) else {
            return;
        };
        world.bodies[wrist].set_next_kinematic_position(next);
        if matches!(self.hold, Hold::Kinematic) {
            world.bodies[hand.palm].set_next_kinematic_position(next);
        }
    }

    /// After a step: move the fingers' roots with a kinematic palm (the admittance wrist also
    /// takes in the wrench `object`'s contacts applied to the hand), and sample how far the palm
    /// is from the wrist.
    pub fn after_step(
        &mut self,
        world: &mut PhysicsWorld,
        hand: &HandBodies,
        object: Option<ColliderHandle>,
    ) {
        let palm_pose = *world.bodies[hand.palm].position();
        if let Hold::Admittance(frame) = &mut self.hold {
            // The wrench in S, the palm's frame, about the hand's centre of mass.
            let dt = world.integration_parameters.dt;
            let wrench = match object {
                Some(object) => {
                    let c = frame.center_of_mass_m();
                    let com = palm_pose * c;
                    let colliders = hand.link_colliders.iter().map(|(c, _)| *c);
                    contact_wrench(world, colliders, object, com)
                }
                None => Default::default(),
            };
            let offset = frame.after_step(wrench.force, wrench.torque, dt);
            self.motion.record(
                offset.translation.length(),
                offset.rotation.angle_between(QuatF64::IDENTITY),
            );
            return;
        }
        for &f in &self.followers {
            world.bodies[f].set_position(palm_pose, false);
        }
        let Some(wrist) = self.wrist else {
            return;
        };
        let wrist = *world.bodies[wrist].position();
        let offset = wrist.inverse() * palm_pose;
        self.motion
            .record(offset.translation.length(), Rotation::IDENTITY.angle_between(offset.rotation));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand_body::{HandHandFriction, OBJECT_GROUP, build_hand};

    /// The admittance wrist under a known steady force: a 0.2 kg box resting on the open hand
    /// with gravity along the palm's normal, about 20 mm off the hand's centre of mass. The
    /// palm settles at F / k along the force and turns by the box weight's torque over k_rot.
    /// The simulation runs in the palm's frame: the box's weight turns with the palm there, and
    /// the palm's pose in the world is the moving frame's.
    #[test]
    fn an_admittance_palm_pushed_by_a_steady_force_settles_at_its_spring_deflection() {
        let mut config = SimulationConfig::softhand().unwrap();
        config.wrist.mode = WristMode::Compliant;
        config.wrist.model = WristModel::Admittance;
        let dt = config.time_step_s;
        let mut world = crate::trial::hand_world(&config, dt, config.solver_iterations);
        let g = 9.81_f64;
        let hand = build_hand(&mut world, &config);
        let mut mount = mount_palm(&mut world, &hand, &config).unwrap();
        let (mass, half) = (0.2_f64, 0.02_f64);
        let com = mm(config.palm.center_mm);
        let top = com.z + 0.0005 * config.palm.size_mm[2];
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(com.x + 0.02, com.y, top + half + 0.001))
                .can_sleep(false),
        );
        let object = world.insert_collider(
            ColliderBuilder::cuboid(half, half, half).density(0.0).mass(mass).collision_groups(
                InteractionGroups::new(
                    OBJECT_GROUP,
                    crate::hand_body::HAND_GROUP,
                    InteractionTestMode::And,
                ),
            ),
            Some(body),
        );
        let frame = mount.moving_frame_mut().unwrap();
        frame.carry(body, None, Vec3F64::new(0.0, 0.0, -g));
        let hooks = HandHandFriction { friction: config.hand_hand_friction };
        let steps = (3.0 / dt).round() as usize;
        for i in 0..steps {
            mount.before_step(&mut world, &hand, i as f64 * dt, dt);
            world.step_with_events(&hooks, &());
            mount.after_step(&mut world, &hand, Some(object));
        }
        // The hand never moved in the simulation.
        assert_eq!(*world.bodies[hand.palm].position(), Pose::IDENTITY);
        let world_from_palm = mount.moving_frame().unwrap().world_from_palm();
        let palm = crate::moving_frame::to_sim_pose(&world_from_palm);
        let weight = mass * g;
        let sink = weight / config.wrist.stiffness_n_m;
        // The centre of mass moved by F / k straight down.
        let moved = palm * com - com;
        let expected = Vector::new(0.0, 0.0, -sink);
        assert!((moved - expected).length() < 0.02 * sink, "{moved:?} vs {expected:?}");
        // Turned by the weight's torque about the hand's centre of mass, where the box came to
        // rest (it slides 3 mm towards the thumb it partly rests on).
        let lever = palm * world.bodies[body].center_of_mass() - palm * com;
        let torque = lever.cross(Vector::new(0.0, 0.0, -weight));
        assert!(torque.y > 0.03, "{torque:?}");
        let expected = torque / config.wrist.rotational_stiffness_n_m_rad;
        let angle = palm.rotation.to_scaled_axis();
        assert!(
            (angle - expected).length() < 0.02 * expected.length(),
            "{angle:?} vs {expected:?}"
        );
        assert!(mount.motion.final_translation_m > 0.5 * sink, "{:?}", mount.motion);
    }
}
