//! The wrench an object's contacts applied to the hand over the last step, read from rapier's
//! contact impulses: what a wrist force-torque sensor measures (issue 17, the admittance wrist).
//!
//! What rapier 0.36.1 leaves on each solver contact after a step (read from its source,
//! `dynamics/solver/contact_constraint`): `impulse` is the normal impulse of the whole step,
//! summed over the solver's substeps, applied to the first collider's body along
//! `-manifold.normal` (the normal points out of the first collider; the second body gets the
//! opposite). For a pair involving a multibody link (every phalanx) the solver runs one Coulomb
//! friction constraint per point and `tangent_impulse` is its step total too, in the basis
//! `(t, -n x t)`, `t = (-n).orthonormal_vector()`. `warmstart_tangent_world` is the last
//! substep's friction only (what the next step warm-starts from), in world space. For a pair of
//! two rigid bodies (the palm and the object) the default `FrictionModel::Simplified` solves one
//! friction impulse per manifold, at the mean of its points, plus a twist about the normal, and
//! writes no `tangent_impulse` at all: only their last substep's values, copied to every point.
//! Those are scaled to the step by the manifold's normal impulse (step total over last substep),
//! exact while friction keeps its share of the normal load through the step (sliding, or a
//! steady hold), an estimate in between.

use rapier3d::math::MAX_MANIFOLD_POINTS;
use rapier3d::prelude::*;
use rapier3d::utils::OrthonormalBasis;

/// A force and a torque, world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// N.
    pub force: Vector,
    /// N m, about the point the wrench was taken at.
    pub torque: Vector,
}

impl Wrench {
    fn add(&mut self, force: Vector, at: Vector, about: Vector) {
        self.force += force;
        self.torque += (at - about).cross(force);
    }
}

/// The mean force and torque (about `about`, world frame) that `object`'s contacts applied to
/// the bodies of `colliders` during the last step of `world`.
pub fn contact_wrench(
    world: &PhysicsWorld,
    colliders: impl IntoIterator<Item = ColliderHandle>,
    object: ColliderHandle,
    about: Vector,
) -> Wrench {
    let mut impulse = Wrench::default();
    for collider in colliders {
        let Some(pair) = world.narrow_phase.contact_pair(collider, object) else {
            continue;
        };
        let (Some(c1), Some(c2)) =
            (world.colliders.get(pair.collider1), world.colliders.get(pair.collider2))
        else {
            continue;
        };
        // What the first collider's body got; the hand is the second one here or there.
        let sign = if pair.collider1 == collider { 1.0 } else { -1.0 };
        let in_multibody = |c: &Collider| {
            c.parent().is_some_and(|b| world.multibody_joints.rigid_body_link(b).is_some())
        };
        let per_point_friction = in_multibody(c1) || in_multibody(c2);
        let pose1 = c1.position();
        for manifold in pair.solver_manifolds() {
            let dir1 = -manifold.data.normal;
            let tangent1 = dir1.orthonormal_vector();
            let tangent2 = dir1.cross(tangent1);
            let contacts = &manifold.data.solver_contacts;
            let contacts = &contacts[..contacts.len().min(MAX_MANIFOLD_POINTS)];
            let (mut normal_total, mut normal_last) = (0.0, 0.0);
            let mut center = Vector::ZERO;
            for solver_contact in contacts {
                let Some(point) = manifold.points.get(solver_contact.contact_indices()[0] as usize)
                else {
                    continue;
                };
                let at = pose1 * point.local_p1;
                let data = &point.data;
                let mut force = dir1 * data.impulse;
                if per_point_friction {
                    force += tangent1 * data.tangent_impulse.x + tangent2 * data.tangent_impulse.y;
                }
                impulse.add(sign * force, at, about);
                normal_total += data.impulse;
                normal_last += data.warmstart_impulse;
                center += at;
            }
            if per_point_friction || contacts.is_empty() || normal_last <= 0.0 {
                continue;
            }
            let Some(first) = manifold.points.get(contacts[0].contact_indices()[0] as usize) else {
                continue;
            };
            let scale = normal_total / normal_last;
            let center = center / contacts.len() as f64;
            let friction = first.data.warmstart_tangent_world * scale;
            impulse.add(sign * friction, center, about);
            impulse.torque += sign * dir1 * (first.data.warmstart_twist_impulse * scale);
        }
    }
    let inv_dt = 1.0 / world.integration_parameters.dt;
    Wrench { force: impulse.force * inv_dt, torque: impulse.torque * inv_dt }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SimulationConfig;

    const MASS_KG: f64 = 0.3;
    const G: f64 = 9.81;

    /// A 0.3 kg box resting under gravity for 1 s on a plate tilted by `tilt_rad` (friction
    /// holds it), the plate a kinematic rigid body or (`on_link`) a link of a multibody welded
    /// to a fixed root, in the trials' world settings: the wrench the box applied to the plate,
    /// about the plate's centre, and the box's centre of mass.
    fn resting_box(on_link: bool, tilt_rad: f64) -> (Wrench, Vector) {
        let config = SimulationConfig::softhand().unwrap();
        let mut world = crate::trial::hand_world(&config, 0.005, 4);
        world.gravity = Vector::new(0.0, 0.0, -G);
        let plate_pose =
            Pose::from_parts(Vector::new(0.0, 0.0, 0.1), Rotation::from_rotation_x(tilt_rad));
        let plate = if on_link {
            let root = world.insert_body(RigidBodyBuilder::fixed().pose(plate_pose));
            let link = world.insert_body(
                RigidBodyBuilder::dynamic().pose(plate_pose).gravity_scale(0.0).can_sleep(false),
            );
            world.insert_multibody_joint(root, link, FixedJointBuilder::new().build());
            link
        } else {
            world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(plate_pose))
        };
        let plate_collider = world
            .insert_collider(ColliderBuilder::cuboid(0.05, 0.05, 0.005).mass(0.1), Some(plate));
        // Off the plate's centre, so that its weight has a torque about it.
        let box_pose = plate_pose * Pose::from_translation(Vector::new(0.02, 0.01, 0.025));
        let body = world.insert_body(RigidBodyBuilder::dynamic().pose(box_pose).can_sleep(false));
        let box_collider = world.insert_collider(
            ColliderBuilder::cuboid(0.02, 0.02, 0.02).density(0.0).mass(MASS_KG),
            Some(body),
        );
        for _ in 0..200 {
            world.step();
        }
        let about = plate_pose.translation;
        let com = world.bodies[body].center_of_mass();
        let speed = world.bodies[body].linvel().length();
        assert!(speed < 1e-3, "the box slides at {speed} m/s");
        let _ = box_collider;
        (contact_wrench(&world, [plate_collider], box_collider, about), com - about)
    }

    #[test]
    fn a_resting_object_weighs_on_the_hand_with_the_torque_of_its_weight() {
        let weight = Vector::new(0.0, 0.0, -MASS_KG * G);
        // Flat: normal impulses only. Tilted by 20 degrees: a third of the weight is carried by
        // friction, per point on a multibody link, per manifold (scaled to the step) on a
        // rigid body.
        for on_link in [false, true] {
            for tilt in [0.0_f64, 20.0] {
                let (wrench, lever) = resting_box(on_link, tilt.to_radians());
                let what = format!("on_link {on_link}, tilt {tilt}: {wrench:?}");
                assert!((wrench.force - weight).length() < 0.01 * MASS_KG * G, "{what}");
                let torque = lever.cross(weight);
                assert!(torque.length() > 0.05, "{torque:?}");
                assert!(
                    (wrench.torque - torque).length() < 0.01 * torque.length(),
                    "{what} vs {torque:?}"
                );
            }
        }
    }
}
