//! The finger joints' limits, handed to the solver only in the steps where a joint can reach
//! one. rapier builds a constraint for every limited DoF in every substep, an `n x n` solve on
//! its finger's multibody each time (n = 13 with the compliant wrist's free roots), even while
//! the joint is far inside: the constraint's impulse bounds are then [0, 0] and it changes
//! nothing, and a motor's target velocity (0) is clamped to the limits' range only outside it.
//! So dropping a limit for a step in which the joint stays inside changes no result; the 32
//! limits of the SoftHand were 5-7% of a trial's instructions (BENCHMARKS.md, "Compliant wrist").

use rapier3d::prelude::*;

use crate::hand_body::HandBodies;

/// A limit goes to the solver when its joint is this close to it (rad), plus the distance
/// [`SPEED_FACTOR`] steps at its current speed. The limits are guards far past where the
/// fingers go (flexion 80 degrees per axis against 38-45 at 3 s; abduction 30), so the solver
/// sees them only in the rare trial that nears one.
const MARGIN_RAD: f64 = 0.2;
/// How many steps ahead a joint's current speed is projected: to miss its limit a joint would
/// have to average, over one 5 ms step, 40 rad/s more than four times its speed at the start.
const SPEED_FACTOR: f64 = 4.0;

/// Give the solver, for the step of `dt_s` seconds about to be taken, the limits of the joints
/// of `hand` that may reach theirs in it, and take the others' away.
pub fn guard_limits(world: &mut PhysicsWorld, hand: &HandBodies, dt_s: f64) {
    for &(joint, [lo, hi]) in &hand.limits {
        let Some((mb, link_id)) = world.multibody_joints.get_mut(joint) else {
            continue;
        };
        let Some(link) = mb.link(link_id) else {
            continue;
        };
        let dof = link.assembly_id();
        let angle = link.joint().coords()[3];
        let speed = mb.generalized_velocity()[dof];
        let reach = MARGIN_RAD + SPEED_FACTOR * speed.abs() * dt_s;
        // Written so that a NaN (an exploding trial) keeps the limit.
        let far = angle - lo >= reach && hi - angle >= reach;
        let Some(link) = mb.link_mut(link_id) else {
            continue;
        };
        let data = &mut link.joint.data;
        if far {
            data.limit_axes.remove(JointAxesMask::ANG_X);
        } else {
            data.set_limits(JointAxis::AngX, [lo, hi]);
        }
    }
}
