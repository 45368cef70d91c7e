//! The admittance wrist simulated in the hand's frame (issue 17): the hand never moves in the
//! simulation, the world does.
//!
//! The simulation frame S is the palm's. The hand stays as the fixed palm builds it (fixed palm,
//! fingers on fixed roots, 7-DoF multibodies), so nothing of it is teleported. The admittance
//! ([`crate::admittance`]) gives the palm's offset from the wrist, `D = wrist_from_palm(t)`, and
//! the world (the wrist's frame, as for the fixed palm; with `--approach-m` the wrist moves in
//! along the hand's z) is moved instead: `world_from_S(t) = W(t) D(t)`. The table is kinematic
//! and is driven to `S_from_world(t + dt) * world_from_table` before each step, so rapier sees
//! its velocity in the contacts. The object is a free dynamic body in S, which is not inertial:
//! before each step it gets, as a force, its weight in S (`g_S = R^-1 g`, the closing weight or
//! `lift`'s gravity) and the moving frame's fictitious force
//! `-m (a + alpha x r + 2 w x v + w x (w x r))`, with `a` the acceleration of S's origin, `w` and
//! `alpha` S's angular velocity and acceleration (all in S, by finite differences of the poses the
//! table is driven through, so the object and the table see the same frame motion), `r` and `v`
//! the object's centre of mass and velocity in S.
//!
//! Of the rotational terms only the Euler torque `-I alpha` is kept: it is first order in the
//! frame's motion, and `alpha` is what the admittance's transients make large (tens to hundreds
//! of rad/s^2 in a step). The gyroscopic terms (`w x (I w)` and the cross terms with the
//! object's own spin in S) are second order in the frame's rate, which stays under 0.5 rad/s
//! while the hand holds: on a traced kettle trial they peak at 1-3% of the Euler torque's peak
//! (0.0074 against 0.85 N m; 0.29 against 11.5 N m where the kettle bounces off the palm at
//! up to 5 rad/s; BENCHMARKS.md, "Compliant wrist"). The fingers' links get no fictitious forces (their
//! inertial reaction is internal to the hand, as the admittance leaves it out), and the arm
//! carries the hand's weight, so nothing acts on the hand but the contacts.

use rapier3d::prelude::*;

use boxgrasp::math::{Pose as PoseF64, Vec3 as Vec3F64};

use crate::admittance::Admittance;

/// What the moving frame carries: the object and, while the hand closes, the table.
#[derive(Clone, Debug)]
struct Carried {
    object: RigidBodyHandle,
    /// The kinematic table and its pose in the world.
    table: Option<(RigidBodyHandle, PoseF64)>,
    /// The gravity on the object, world frame, m/s^2 (the closing weight, `lift`'s, or none).
    gravity_m_s2: Vec3F64,
}

/// The palm's frame moving through the world under the admittance wrist.
#[derive(Clone, Debug)]
pub struct MovingFrame {
    admittance: Admittance,
    /// The wrist's start along the hand's z (m, negative: behind the pose) and its speed in.
    start_z_m: f64,
    speed_m_s: f64,
    /// `world_from_S` a step ago, now, and at the end of the coming step (once it is planned).
    before: PoseF64,
    now: PoseF64,
    next: PoseF64,
    /// The palm's offset from the wrist at the end of the coming step (`D`).
    wrist_from_palm: PoseF64,
    carried: Option<Carried>,
    /// A test's imposed palm offset `D(t)`, in place of the admittance's.
    #[cfg(test)]
    pub imposed: Option<fn(f64) -> PoseF64>,
}

/// The frame's velocity from `a` to `b` over `dt_s`: its origin's and its angular velocity, world
/// frame.
fn twist(a: &PoseF64, b: &PoseF64, dt_s: f64) -> (Vec3F64, Vec3F64) {
    let mut turn = b.rotation * a.rotation.inverse();
    if turn.w < 0.0 {
        turn = -turn;
    }
    ((b.translation - a.translation) / dt_s, turn.to_scaled_axis() / dt_s)
}

/// A pose for rapier (the same f64 glam types; rapier keeps its own pose type).
pub fn to_sim_pose(p: &PoseF64) -> Pose {
    Pose::from_parts(p.translation, p.rotation.normalize())
}

/// A rapier pose as the core library's.
#[cfg(test)]
pub fn to_core_pose(p: &Pose) -> PoseF64 {
    PoseF64::new(p.rotation, p.translation)
}

impl MovingFrame {
    /// At rest at the wrist's start, `start_z_m` along the hand's z (moving in at `speed_m_s`).
    pub fn new(admittance: Admittance, start_z_m: f64, speed_m_s: f64) -> Self {
        let start = PoseF64::from_translation(Vec3F64::new(0.0, 0.0, start_z_m));
        Self {
            admittance,
            start_z_m,
            speed_m_s,
            before: start,
            now: start,
            next: start,
            wrist_from_palm: PoseF64::IDENTITY,
            carried: None,
            #[cfg(test)]
            imposed: None,
        }
    }

    /// `world_from_S` now: the palm's pose in the world.
    pub fn world_from_palm(&self) -> PoseF64 {
        self.now
    }

    /// The wrist's commanded pose at time `t_s`: on its way in, then at the pose.
    fn wrist_pose(&self, t_s: f64) -> PoseF64 {
        let z = (self.start_z_m + self.speed_m_s * t_s).min(0.0);
        PoseF64::from_translation(Vec3F64::new(0.0, 0.0, z))
    }

    /// Carry `object` (and the kinematic `table`, at `world_from_table`) from now on, the object
    /// under `gravity_m_s2` (world frame).
    pub fn carry(
        &mut self,
        object: RigidBodyHandle,
        table: Option<(RigidBodyHandle, PoseF64)>,
        gravity_m_s2: Vec3F64,
    ) {
        self.carried = Some(Carried { object, table, gravity_m_s2 });
    }

    /// Change the object's gravity (world frame, m/s^2).
    pub fn set_gravity(&mut self, gravity_m_s2: Vec3F64) {
        if let Some(c) = &mut self.carried {
            c.gravity_m_s2 = gravity_m_s2;
        }
    }

    /// The table no longer moves with the frame (it is taken away after closing).
    pub fn drop_table(&mut self) {
        if let Some(c) = &mut self.carried {
            c.table = None;
        }
    }

    /// The world velocity of a point now at `point` in S that moved at `velocity` in S over the
    /// last step (a body's velocity read back in the world), in S's axes (its length is the
    /// world speed): where the point is in the world now, less where it was a step ago.
    pub fn world_velocity(&self, point: Vector, velocity: Vector, dt_s: f64) -> Vector {
        self.now.rotation.inverse() * self.world_velocity_in_world(point, velocity, dt_s)
    }

    /// [`Self::world_velocity`] in the world's axes.
    fn world_velocity_in_world(&self, r: Vec3F64, v: Vec3F64, dt_s: f64) -> Vec3F64 {
        (self.now.transform_point(r) - self.before.transform_point(r - dt_s * v)) / dt_s
    }

    /// The fictitious acceleration (m/s^2) over the step from now to `next` of a point at `r`
    /// moving at `v` (S), and the frame's angular acceleration `alpha` (rad/s^2, S). The
    /// acceleration is the discrete form of `-(a + alpha x r + 2 w x v + w x (w x r))`: the
    /// change of S velocity that keeps the point's world velocity over the step, so a free point
    /// at rest in the world follows the table's kinematic path in S to rounding (the continuous
    /// form agrees to O(dt), the test below). An object resting on the table still creeps a
    /// little (1.2 mm in 1.2 s of a 9 m/s^2 sway, either form: rapier's friction holds
    /// velocities, not positions, and its substeps integrate a force differently from a
    /// kinematic body's path).
    fn fictitious(&self, r: Vec3F64, v: Vec3F64, dt_s: f64) -> (Vec3F64, Vec3F64) {
        let u = self.world_velocity_in_world(r, v, dt_s);
        let r_next = self.next.inverse().transform_point(self.now.transform_point(r) + dt_s * u);
        let accel = ((r_next - r) / dt_s - v) / dt_s;
        let (_, w0) = twist(&self.before, &self.now, dt_s);
        let (_, w1) = twist(&self.now, &self.next, dt_s);
        let alpha = self.now.rotation.inverse() * ((w1 - w0) / dt_s);
        (accel, alpha)
    }

    /// Before the step from `t_s` to `t_s + dt_s`: plan the palm's pose at its end, drive the
    /// table there in S and load the object with its weight and the frame's fictitious forces.
    pub fn before_step(&mut self, world: &mut PhysicsWorld, t_s: f64, dt_s: f64) {
        let (t, q) = self.admittance.wrist_from_palm();
        #[allow(unused_mut)]
        let mut wrist_from_palm = PoseF64::new(q, t);
        #[cfg(test)]
        if let Some(imposed) = self.imposed {
            wrist_from_palm = imposed(t_s + dt_s);
        }
        self.wrist_from_palm = wrist_from_palm;
        self.next = self.wrist_pose(t_s + dt_s) * wrist_from_palm;
        let Some(carried) = &self.carried else {
            return;
        };
        if let Some((table, world_from_table)) = &carried.table {
            let pose = to_sim_pose(&(self.next.inverse() * *world_from_table));
            world.bodies[*table].set_next_kinematic_position(pose);
        }
        let body = &world.bodies[carried.object];
        let mass = body.mass();
        let (r, v) = (body.center_of_mass(), body.linvel());
        let (accel, alpha) = self.fictitious(r, v, dt_s);
        let carried_object = carried.object;
        let weight = self.now.rotation.inverse() * carried.gravity_m_s2;
        let force = mass * (weight + accel);
        // The Euler torque -I alpha, with the object's inertia in S.
        let rotation = *body.rotation();
        let inertia = body.mass_properties().local_mprops.reconstruct_inertia_matrix();
        let torque = -(rotation * (inertia * (rotation.inverse() * alpha)));
        let body = &mut world.bodies[carried_object];
        body.reset_forces(false);
        body.add_force(force, true);
        body.add_torque(torque, true);
    }

    /// After a step: the palm is where it was planned; the admittance takes in the wrench the
    /// object applied to the hand (S frame: `force_n`, and `torque_n_m` about the hand's centre
    /// of mass). Returns the palm's offset from the wrist over the step.
    pub fn after_step(&mut self, force_n: Vector, torque_n_m: Vector, dt_s: f64) -> PoseF64 {
        self.before = self.now;
        self.now = self.next;
        // The wrench in the wrist's axes: S's turned by the palm's rotation from the wrist.
        let q = self.wrist_from_palm.rotation;
        self.admittance.step(q * force_n, q * torque_n_m, dt_s);
        self.wrist_from_palm
    }

    /// The hand's centre of mass in the palm frame, m.
    pub fn center_of_mass_m(&self) -> Vec3F64 {
        self.admittance.center_of_mass_m()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use boxgrasp::math::Quat as QuatF64;

    /// A point at rest in the world, seen from a frame moving through a known path: its
    /// acceleration in S (second differences of its S positions) is the fictitious acceleration.
    #[test]
    fn a_point_at_rest_in_the_world_accelerates_in_s_as_the_fictitious_force_says() {
        let wrist = crate::config::Wrist::default();
        let mut frame = MovingFrame::new(Admittance::new(&wrist, Vec3F64::ZERO), 0.0, 0.0);
        let path = |t: f64| {
            let s = (12.0 * t).sin();
            PoseF64::new(
                QuatF64::from_scaled_axis(Vec3F64::new(0.1, -0.05, 0.08) * s),
                Vec3F64::new(0.02, 0.01, -0.015) * s,
            )
        };
        let dt = 0.001;
        let x = Vec3F64::new(0.05, -0.12, 0.2);
        let t = 0.3;
        frame.before = path(t - dt);
        frame.now = path(t);
        frame.next = path(t + dt);
        let in_s = |k: f64| path(t + k * dt).inverse().transform_point(x);
        // Its S velocity over the last step, as the integrator leaves it.
        let (r, v) = (in_s(0.0), (in_s(0.0) - in_s(-1.0)) / dt);
        let accel = (in_s(1.0) - 2.0 * in_s(0.0) + in_s(-1.0)) / (dt * dt);
        let (fict, alpha) = frame.fictitious(r, v, dt);
        assert!((fict - accel).length() < 1e-6 * accel.length(), "{fict:?} vs {accel:?}");
        assert!(accel.length() > 1.0 && v.length() > 0.1, "a real test: {accel:?} {v:?}");
        // The continuous form, from the frame's finite-difference motion, agrees to O(dt).
        let (v0, _) = twist(&frame.before, &frame.now, dt);
        let (v1, w1) = twist(&frame.now, &frame.next, dt);
        let to_s = frame.now.rotation.inverse();
        let (a, w) = (to_s * ((v1 - v0) / dt), to_s * w1);
        let v_mid = (in_s(1.0) - in_s(-1.0)) / (2.0 * dt);
        let continuous = -(a + alpha.cross(r) + 2.0 * w.cross(v_mid) + w.cross(w.cross(r)));
        assert!((continuous - accel).length() < 0.02 * accel.length(), "{continuous:?}");
        // And its world velocity, read back from S, is zero.
        let u = frame.world_velocity(r, v, dt);
        assert!(u.length() < 1e-6, "{u:?} against {v:?}");
    }
}
