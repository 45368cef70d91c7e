//! One grasp trial (method.md section 8): open hand at the pose, early-contact check, 3 s of
//! closing on the supported object (the authors' rule is judged there), support removed, then
//! each of the other criteria on its own copy of the world for 2 s. Runs in the hand frame (palm fixed at the identity), with a fixed time step
//! and one thread, so the same pose always gives the same result.

use std::collections::VecDeque;

use rapier3d::prelude::*;

use boxgrasp::math::{Pose as PoseF64, Quat as QuatF64, Vec3 as Vec3F64};
use boxgrasp::simulation::{
    ClosedHand, ClosingState, CriterionResult, Outcome, SuccessCriterion, TrialResult,
};

use crate::config::SimulationConfig;
use crate::hand_body::{
    HAND_GROUP, HandBodies, HandHandFriction, OBJECT_GROUP, TABLE_GROUP, actuate, build_hand,
    joint_angles_rad,
};
use crate::limit_guard::guard_limits;
use crate::moving_frame::to_sim_pose;
use crate::scene::Scene;
use crate::wrist::{PalmMount, mount_palm};

/// Half extents of the table, m (its top face is the object's support plane).
const TABLE_HALF_EXTENTS: [f64; 3] = [0.5, 0.5, 0.02];

/// Over how long a moving palm's object speed is measured, s: from the object's poses in the
/// palm frame, not from the palm body's velocity, which for the compliant palm is not its
/// motion (its unconverged welds leave the palm 0.16-0.41 rad/s of angular velocity at 3 s on
/// the kettle while its pose turns a few hundredths of that).
const IN_PALM_WINDOW_S: f64 = 0.1;

/// An empty world without gravity set up for a hand-sized scene, at step `dt` (s): what every
/// trial and the free closing run in.
pub(crate) fn hand_world(config: &SimulationConfig, dt: f64, iterations: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = dt;
    world.integration_parameters.num_solver_iterations = iterations;
    // Hand-sized scene: rapier's tolerances are tuned for metre-sized bodies (5 mm slop, 2 cm
    // prediction, 5 cm contact recycling); scale them to a decimetre, and never recycle
    // contacts (a finger moves millimetres per step: recycled contacts go stale and sink in).
    world.integration_parameters.length_unit = 0.1;
    world.integration_parameters.contact_recycling = false;
    // Clustering merges the manifolds of the object's convex parts; unclustered, fewer
    // trials meet the false deep contacts described at `deepest_overlap`.
    world.integration_parameters.contact_clustering = false;
    world.integration_parameters.contact_softness.natural_frequency =
        config.contact_natural_frequency_hz;
    world.integration_parameters.static_contact_softness.natural_frequency =
        config.fixed_contact_natural_frequency_hz;
    world
}

/// A world being simulated, with the handles a trial needs.
struct TrialWorld {
    world: PhysicsWorld,
    hand: HandBodies,
    object: RigidBodyHandle,
    object_collider: ColliderHandle,
    table_collider: ColliderHandle,
    /// The object frame's origin (the centre of its support face), in the object body's frame.
    origin: Vector,
    hooks: HandHandFriction,
    /// How the palm moves, when it does (a compliant wrist, an approach).
    mount: Option<PalmMount>,
    /// The object's pose in the palm frame after each of the last steps, oldest first, over
    /// [`IN_PALM_WINDOW_S`] (kept only when the palm moves).
    recent_in_palm: VecDeque<Pose>,
    /// How many poses `recent_in_palm` keeps (one more than the window's steps; 0: none).
    in_palm_poses: usize,
    /// Whether a hand link has pushed on the object yet (a contact impulse), to tell an object
    /// the hand never touched.
    touched: bool,
    /// Simulated time, s.
    t_s: f64,
}

impl TrialWorld {
    fn new(scene: &Scene, object_from_hand: &PoseF64, solver: Solver) -> Self {
        let config = &scene.config;
        let mut world = hand_world(config, solver.dt, solver.iterations);
        let hand = build_hand(&mut world, config);
        let mut mount = mount_palm(&mut world, &hand, config);
        let hand_from_object = object_from_hand.inverse();
        // The admittance wrist simulates in the palm's frame: the object and the table start
        // where the wrist's start puts them relative to the palm (`moving_frame.rs`).
        let palm_from_hand = mount
            .as_ref()
            .and_then(PalmMount::moving_frame)
            .map(|frame| frame.world_from_palm().inverse());
        let in_sim = |p: PoseF64| palm_from_hand.map_or(p, |s| s * p);
        let object = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(to_sim_pose(&in_sim(hand_from_object)))
                .additional_mass_properties(scene.object.mass_properties)
                .can_sleep(false),
        );
        // The object's weight on the table while the hand closes, when asked (not in ADAMS).
        let down = hand_from_object.transform_vector(-scene.up);
        if palm_from_hand.is_none() {
            let weight = down * scene.object.mass_properties.mass() * config.closing_gravity_m_s2;
            world.bodies[object].add_force(weight, true);
        }
        let object_collider = world.insert_collider(
            ColliderBuilder::new(scene.object.shape.clone())
                .density(0.0)
                .friction(config.hand_object_friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    OBJECT_GROUP,
                    HAND_GROUP | TABLE_GROUP,
                    InteractionTestMode::And,
                )),
            Some(object),
        );
        // Its mass now, not at the first step: the admittance wrist's moving frame weighs the
        // first step's fictitious force by it (an approach starts the frame moving there).
        let colliders = &world.colliders;
        world.bodies[object].recompute_mass_properties_from_colliders(colliders);
        // The table: top face `table_gap_m` below the support plane, under the object's origin.
        let up = scene.up;
        let half = TABLE_HALF_EXTENTS;
        let object_from_table = PoseF64::new(
            QuatF64::from_rotation_arc(Vec3F64::Z, up),
            scene.origin - up * (config.table_gap_m + half[2]),
        );
        let hand_from_table = hand_from_object * object_from_table;
        let table = match palm_from_hand {
            None => RigidBodyBuilder::fixed().pose(to_sim_pose(&hand_from_table)),
            // Moved through the palm's frame: kinematic, so the contacts see its velocity.
            Some(_) => RigidBodyBuilder::kinematic_position_based()
                .pose(to_sim_pose(&in_sim(hand_from_table))),
        };
        let table = world.insert_body(table);
        if let Some(frame) = mount.as_mut().and_then(PalmMount::moving_frame_mut) {
            frame.carry(object, Some((table, hand_from_table)), down * config.closing_gravity_m_s2);
        }
        let table_collider = world.insert_collider(
            ColliderBuilder::cuboid(half[0], half[1], half[2])
                .friction(config.object_table_friction)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    TABLE_GROUP,
                    OBJECT_GROUP,
                    InteractionTestMode::And,
                )),
            Some(table),
        );
        let hooks = HandHandFriction { friction: config.hand_hand_friction };
        let origin = scene.origin;
        let in_palm_poses =
            if mount.is_some() { (IN_PALM_WINDOW_S / solver.dt).round() as usize + 1 } else { 0 };
        Self {
            world,
            hand,
            object,
            object_collider,
            table_collider,
            origin,
            hooks,
            mount,
            recent_in_palm: VecDeque::with_capacity(in_palm_poses),
            in_palm_poses,
            touched: false,
            t_s: 0.0,
        }
    }

    /// A copy to run one criterion on.
    fn fork(&self) -> Self {
        let w = &self.world;
        let world = PhysicsWorld {
            gravity: w.gravity,
            integration_parameters: w.integration_parameters,
            physics_pipeline: PhysicsPipeline::new(),
            collision_pipeline: CollisionPipeline::new(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: CCDSolver::new(),
        };
        Self {
            world,
            hand: self.hand.clone(),
            object: self.object,
            object_collider: self.object_collider,
            table_collider: self.table_collider,
            origin: self.origin,
            hooks: HandHandFriction { friction: self.hooks.friction },
            mount: self.mount.clone(),
            recent_in_palm: self.recent_in_palm.clone(),
            in_palm_poses: self.in_palm_poses,
            touched: self.touched,
            t_s: self.t_s,
        }
    }

    fn step(&mut self) {
        let dt = self.world.integration_parameters.dt;
        actuate(&mut self.world, &self.hand, self.t_s);
        guard_limits(&mut self.world, &self.hand, dt);
        if let Some(mount) = &mut self.mount {
            mount.before_step(&mut self.world, &self.hand, self.t_s, dt);
        }
        self.world.step_with_events(&self.hooks, &());
        if let Some(mount) = &mut self.mount {
            mount.after_step(&mut self.world, &self.hand, Some(self.object_collider));
        }
        self.t_s += dt;
        self.record_in_palm();
        self.touched = self.touched || self.hand_pushes();
    }

    /// Whether a hand link pushes on the object in the last step.
    fn hand_pushes(&self) -> bool {
        self.hand.link_colliders.iter().any(|(collider, _)| {
            self.world
                .narrow_phase
                .contact_pair(*collider, self.object_collider)
                .is_some_and(|pair| pair.total_impulse_magnitude() > 0.0)
        })
    }

    /// Keep the object's pose in the palm frame for its speed in the palm (moving palm only).
    fn record_in_palm(&mut self) {
        if self.mount.is_none() {
            return;
        }
        if self.recent_in_palm.len() == self.in_palm_poses {
            self.recent_in_palm.pop_front();
        }
        let pose = self.object_in_palm();
        self.recent_in_palm.push_back(pose);
    }

    /// The object's pose in the palm frame (the hand frame, where the palm is fixed).
    fn object_in_palm(&self) -> Pose {
        let object = self.object_pose();
        match &self.mount {
            None => object,
            Some(_) => self.world.bodies[self.hand.palm].position().inverse() * object,
        }
    }

    /// The hand as it is now, to redraw it: the palm's pose when it can move, the object's pose
    /// (both rounded to 1e-7 m and 1e-7 of a quaternion) and every finger joint's angle
    /// (rounded to 1e-7 rad, a tenth of a micrometre at a fingertip: what a figure needs, in a
    /// short JSON number).
    fn closed_hand(&self) -> ClosedHand {
        let round = |v: f64| (v * 1e7).round() / 1e7;
        let pose = |body: RigidBodyHandle| {
            let p = self.world.bodies[body].position();
            let (t, q) = (p.translation, p.rotation);
            [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(&round)
        };
        let frame = self.moving_frame();
        // The admittance wrist's palm is where the frame is in the world (the hand frame).
        let in_world = |p: [f64; 7]| match frame {
            None => p,
            Some(frame) => {
                let sim = PoseF64::new(
                    QuatF64::from_xyzw(p[3], p[4], p[5], p[6]),
                    Vec3F64::new(p[0], p[1], p[2]),
                );
                let p = frame.world_from_palm() * sim;
                let (t, q) = (p.translation, p.rotation);
                [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(round)
            }
        };
        let palm_pose = self.mount.as_ref().map(|_| in_world(pose(self.hand.palm)));
        // A kinematic palm carries the roots exactly, and so does the admittance wrist's fixed
        // palm; a coupled one through welds that give.
        let finger_roots = match &self.mount {
            Some(m) if m.roots_off_palm() => self.hand.roots.iter().map(|&r| pose(r)).collect(),
            _ => Vec::new(),
        };
        let mut joint_angles_rad = joint_angles_rad(&self.world, &self.hand);
        for angle in joint_angles_rad.iter_mut().flatten() {
            *angle = round(*angle);
        }
        let object_pose = Some(in_world(pose(self.object)));
        ClosedHand { palm_pose, finger_roots, object_pose, joint_angles_rad }
    }

    /// How far the palm has moved, when it can.
    fn palm_motion(&self) -> Option<boxgrasp::simulation::PalmMotion> {
        self.mount.as_ref().map(|m| m.motion)
    }

    /// Hand links touching the object, and the deepest contact (m, positive = penetration).
    fn contacts(&self, contact_distance_m: f64) -> (usize, f64) {
        let mut touching = 0;
        let deepest = self.each_touching_link(contact_distance_m, |_| touching += 1);
        (touching, deepest)
    }

    /// The names of the hand links touching the object.
    fn touching_links(&self, contact_distance_m: f64) -> Vec<String> {
        let mut links = Vec::new();
        self.each_touching_link(contact_distance_m, |name| links.push(name.to_string()));
        links
    }

    /// Call `touching` with the name of every hand link closer to the object than
    /// `contact_distance_m`; returns the deepest contact. Checked every step: no allocation.
    fn each_touching_link(&self, contact_distance_m: f64, mut touching: impl FnMut(&str)) -> f64 {
        let mut deepest = 0.0;
        for (collider, name) in &self.hand.link_colliders {
            let Some(pair) = self.world.narrow_phase.contact_pair(*collider, self.object_collider)
            else {
                continue;
            };
            let mut touches = false;
            for manifold in pair.manifolds() {
                for point in &manifold.points {
                    touches |= point.dist <= contact_distance_m;
                    deepest = deepest.max(-point.dist);
                }
            }
            if touches {
                touching(name);
            }
        }
        deepest
    }

    /// Why the state is not a trustworthy simulation, if it is not.
    fn invalid_reason(&self, max_speed_m_s: f64, max_penetration_m: f64) -> Option<String> {
        for (_, body) in self.world.bodies.iter() {
            let pose = body.position();
            let (v, w) = (body.linvel(), body.angvel());
            let finite = pose.translation.is_finite()
                && pose.rotation.is_finite()
                && v.is_finite()
                && w.is_finite();
            if !finite {
                return Some("not a number in a body's state".into());
            }
            // In the world: the admittance wrist's frame moves (its speed at the body added).
            let speed = match self.moving_frame() {
                None => v.length(),
                Some(frame) => frame.world_velocity(body.center_of_mass(), v, self.dt()).length(),
            };
            if speed > max_speed_m_s {
                return Some(format!("a body moved at {speed:.2} m/s (limit {max_speed_m_s} m/s)"));
            }
        }
        let (_, reported) = self.contacts(f64::NEG_INFINITY);
        // A deep contact point is confirmed by an exact query before the trial is invalid.
        if reported > max_penetration_m {
            let (deepest, link) = self.deepest_overlap();
            if deepest > max_penetration_m {
                return Some(format!(
                    "{link} and the object overlap by {:.1} mm (limit {:.1} mm)",
                    deepest * 1e3,
                    max_penetration_m * 1e3
                ));
            }
        }
        None
    }

    /// The deepest overlap of a hand link and the object (m), by an exact query on the shapes.
    /// Not the contact points: when a phalanx face meets a convex part's face at an angle,
    /// parry's face clipping (0.31) can report points tens of millimetres deep while the two
    /// shapes are millimetres apart (62 of 160 trials on the PaCMan pot were called invalid
    /// that way).
    fn deepest_overlap(&self) -> (f64, &str) {
        let object = &self.world.colliders[self.object_collider];
        let mut deepest = (0.0, "");
        for (handle, name) in &self.hand.link_colliders {
            let link = &self.world.colliders[*handle];
            if let Ok(Some(contact)) = rapier3d::parry::query::contact(
                link.position(),
                link.shape(),
                object.position(),
                object.shape(),
                0.0,
            ) && -contact.dist > deepest.0
            {
                deepest = (-contact.dist, name);
            }
        }
        deepest
    }

    fn object_pose(&self) -> Pose {
        *self.world.bodies[self.object].position()
    }

    /// The admittance wrist's moving frame, when the simulation runs in the palm's frame.
    fn moving_frame(&self) -> Option<&crate::moving_frame::MovingFrame> {
        self.mount.as_ref().and_then(PalmMount::moving_frame)
    }

    fn dt(&self) -> f64 {
        self.world.integration_parameters.dt
    }

    /// The speed of the object's centre of mass in the world (what an ejection is judged by:
    /// knocked away from where it was, whatever the palm does).
    fn object_speed(&self) -> f64 {
        let body = &self.world.bodies[self.object];
        match self.moving_frame() {
            None => body.linvel().length(),
            Some(frame) => {
                frame.world_velocity(body.center_of_mass(), body.linvel(), self.dt()).length()
            }
        }
    }

    /// The speed of the object frame's origin in the world.
    fn origin_speed(&self) -> f64 {
        let body = &self.world.bodies[self.object];
        let origin = body.position() * self.origin;
        let v = body.velocity_at_point(origin);
        match self.moving_frame() {
            None => v.length(),
            Some(frame) => frame.world_velocity(origin, v, self.dt()).length(),
        }
    }

    /// The speed of the object's centre of mass relative to the palm: what "at rest" means
    /// for an object in the hand. The world speed while the palm is fixed.
    fn object_speed_in_palm(&self) -> f64 {
        match &self.mount {
            None => self.object_speed(),
            Some(_) => self.speed_in_palm(self.world.bodies[self.object].local_center_of_mass()),
        }
    }

    /// The speed of the object frame's origin relative to the palm (the world speed while the
    /// palm is fixed): what the authors' rule reads.
    fn origin_speed_in_palm(&self) -> f64 {
        match &self.mount {
            None => self.origin_speed(),
            Some(_) => self.speed_in_palm(self.origin),
        }
    }

    /// The mean speed in the palm frame of the object's point `local` (object body frame)
    /// over the recorded window: a held object carried along by a moving palm is at rest in
    /// it. 0 before two steps are recorded.
    fn speed_in_palm(&self, local: Vector) -> f64 {
        let (Some(first), Some(last)) = (self.recent_in_palm.front(), self.recent_in_palm.back())
        else {
            return 0.0;
        };
        let steps = self.recent_in_palm.len().saturating_sub(1).max(1) as f64;
        let dt = self.world.integration_parameters.dt;
        (*last * local - *first * local).length() / (steps * dt)
    }
}

/// Run one trial of `scene` with the hand at `object_from_hand`. An invalid trial is a numerical
/// failure (a fingertip pushed through a thin wall, a body flung), so it runs again with twice
/// the solver iterations, then also at half the time step and so on, up to `invalid_reruns`
/// times; the last run is the result.
pub fn run(scene: &Scene, object_from_hand: &PoseF64) -> TrialResult {
    let base = Solver { dt: scene.config.time_step_s, iterations: scene.config.solver_iterations };
    let mut result = run_with(scene, object_from_hand, base);
    let mut solver = Solver { dt: base.dt * 2.0, iterations: base.iterations * 2 };
    for _ in 0..scene.config.invalid_reruns {
        if !result.criteria.iter().any(|c| c.outcome == Outcome::Invalid) {
            break;
        }
        solver.dt *= 0.5;
        result = run_with(scene, object_from_hand, solver);
    }
    result
}

/// The time step (s) and solver iterations of one run.
#[derive(Clone, Copy)]
struct Solver {
    dt: f64,
    iterations: usize,
}

/// The same result for every criterion of `scene`: the trial ended before they could differ.
fn for_every_criterion(
    scene: &Scene,
    outcome: Outcome,
    motion: (f64, f64, f64),
    links_in_contact: usize,
    reason: &str,
) -> Vec<CriterionResult> {
    let (displacement_m, rotation_rad, speed_m_s) = motion;
    scene
        .criteria
        .iter()
        .map(|&criterion| CriterionResult {
            criterion,
            outcome,
            displacement_m,
            rotation_rad,
            speed_m_s,
            links_in_contact,
            reason: Some(reason.to_string()),
        })
        .collect()
}

/// One trial with `solver`'s step and iterations.
fn run_with(scene: &Scene, object_from_hand: &PoseF64, solver: Solver) -> TrialResult {
    let dt = solver.dt;
    let config = &scene.config;
    let max_speed = config.max_speed_m_s;
    let max_depth = config.max_penetration_m;
    let touch = config.contact_distance_m;
    let mut w = TrialWorld::new(scene, object_from_hand, solver);
    let mut result = TrialResult {
        early_contact: false,
        after_closing: None,
        invalid_reason: None,
        criteria: Vec::new(),
        simulated_s: 0.0,
        time_step_s: dt,
        solver_iterations: solver.iterations,
        palm_motion: None,
        closed_hand: None,
    };
    let all_invalid = |result: &mut TrialResult, reason: String, t_s: f64| {
        let nan = (f64::NAN, f64::NAN, f64::NAN);
        result.criteria = for_every_criterion(scene, Outcome::Invalid, nan, 0, &reason);
        result.invalid_reason = Some(reason);
        result.simulated_s = t_s;
    };
    let closing_steps = (config.closing_s / dt).round() as usize;
    let early_touch = config.early_contact_distance_m;
    for _ in 0..closing_steps {
        w.step();
        if w.t_s <= config.early_contact_s + 1e-9 && w.contacts(early_touch).0 > 0 {
            result.early_contact = true;
            result.simulated_s = w.t_s;
            let reason = format!(
                "the open hand touches the object within the first {:.0} ms",
                config.early_contact_s * 1e3
            );
            let motion = (0.0, 0.0, w.object_speed_in_palm());
            let links = w.contacts(touch).0;
            result.criteria = for_every_criterion(scene, Outcome::Failure, motion, links, &reason);
            result.palm_motion = w.palm_motion();
            return result;
        }
        if let Some(reason) = w.invalid_reason(max_speed, max_depth) {
            let t = w.t_s;
            all_invalid(&mut result, format!("{reason} at t = {t:.3} s"), t);
            result.palm_motion = w.palm_motion();
            return result;
        }
    }
    let links = w.touching_links(touch);
    let com_speed = w.object_speed();
    // The hand never pushed on the object (which a moving palm's relative speed cannot tell;
    // without its weight the object is then exactly still).
    let never_touched = !w.touched;
    let closing = ClosingState {
        origin_speed_m_s: w.origin_speed_in_palm(),
        com_speed_m_s: com_speed,
        ejected: is_ejected(config, links.len(), com_speed),
        links_touching: links,
    };
    let closed_pose = w.object_in_palm();
    result.palm_motion = w.palm_motion();
    result.closed_hand = Some(w.closed_hand());
    if let Some(c) = w.world.colliders.get_mut(w.table_collider) {
        c.set_enabled(false);
    }
    // The criteria after closing weigh the object themselves (`lift`) or not at all.
    w.world.bodies[w.object].reset_forces(true);
    if let Some(frame) = w.mount.as_mut().and_then(PalmMount::moving_frame_mut) {
        frame.drop_table();
        frame.set_gravity(Vec3F64::ZERO);
    }
    let hold_steps = (config.hold_s / dt).round() as usize;
    let mut simulated = w.t_s;
    for &criterion in &scene.criteria {
        if criterion == SuccessCriterion::Authors {
            let (outcome, reason) = judge_authors(config, never_touched, closing.origin_speed_m_s);
            result.criteria.push(CriterionResult {
                criterion,
                outcome,
                displacement_m: 0.0,
                rotation_rad: 0.0,
                speed_m_s: closing.origin_speed_m_s,
                links_in_contact: closing.links_touching.len(),
                reason,
            });
            continue;
        }
        let mut run = w.fork();
        if criterion == SuccessCriterion::Lift {
            let gravity =
                object_from_hand.inverse().transform_vector(-scene.up * config.lift_gravity_m_s2);
            // In the palm's frame, the object's gravity turns with the palm (`moving_frame.rs`).
            match run.mount.as_mut().and_then(PalmMount::moving_frame_mut) {
                None => run.world.gravity = gravity,
                Some(frame) => frame.set_gravity(gravity),
            }
        }
        let mut invalid = None;
        let max_rotation = config.lift_max_rotation_deg.to_radians();
        for _ in 0..hold_steps {
            run.step();
            if let Some(reason) = run.invalid_reason(max_speed, max_depth) {
                invalid = Some(format!("{reason} at t = {:.3} s", run.t_s));
                break;
            }
            // The object must stay in place throughout: once it has left, the trial has failed
            // (and a dropped object would only fall on towards the speed limit).
            let pose = run.object_in_palm();
            if criterion == SuccessCriterion::Lift
                && ((pose.translation - closed_pose.translation).length()
                    > config.lift_max_displacement_m
                    || closed_pose.rotation.angle_between(pose.rotation) > max_rotation)
            {
                break;
            }
        }
        simulated += run.t_s - w.t_s;
        let pose = run.object_in_palm();
        let displacement = (pose.translation - closed_pose.translation).length();
        let rotation = closed_pose.rotation.angle_between(pose.rotation);
        let speed = run.object_speed_in_palm();
        let links = run.contacts(touch).0;
        let (outcome, reason) = match invalid {
            Some(reason) => (Outcome::Invalid, Some(reason)),
            None => judge(criterion, config, displacement, rotation, speed, links),
        };
        result.criteria.push(CriterionResult {
            criterion,
            outcome,
            displacement_m: displacement,
            rotation_rad: rotation,
            speed_m_s: speed,
            links_in_contact: links,
            reason,
        });
    }
    result.after_closing = Some(closing);
    result.simulated_s = simulated;
    result
}

/// No link touches the object and it still moves: the hand knocked it away.
fn is_ejected(config: &SimulationConfig, links: usize, com_speed_m_s: f64) -> bool {
    links == 0 && com_speed_m_s > config.ejected_min_speed_m_s
}

/// The authors' rule: the origin's speed in the palm below the limit, and the object touched
/// (one the hand never touched stays at exactly 0 in the world without gravity, and fails; their
/// rule reads 0 as a failure). Their palm was fixed, where the speed in the palm is the speed in
/// the world; a moving palm carries a held object with it, still at rest in the hand.
fn judge_authors(
    config: &SimulationConfig,
    never_touched: bool,
    origin_speed_m_s: f64,
) -> (Outcome, Option<String>) {
    if never_touched {
        (Outcome::Failure, Some("the hand never touched the object".into()))
    } else if origin_speed_m_s >= config.authors_max_speed_m_s {
        let limit = config.authors_max_speed_m_s;
        let message = format!(
            "the object's origin moves at {origin_speed_m_s:.3} m/s at the end of closing \
             (limit {limit} m/s)"
        );
        (Outcome::Failure, Some(message))
    } else {
        (Outcome::Success, None)
    }
}

fn judge(
    criterion: SuccessCriterion,
    config: &SimulationConfig,
    displacement_m: f64,
    rotation_rad: f64,
    speed_m_s: f64,
    links: usize,
) -> (Outcome, Option<String>) {
    let fail = |m: String| (Outcome::Failure, Some(m));
    match criterion {
        SuccessCriterion::Authors => judge_authors(config, speed_m_s == 0.0, speed_m_s),
        SuccessCriterion::Release => {
            if links == 0 {
                fail("no hand link touches the object".into())
            } else if speed_m_s >= config.release_max_speed_m_s {
                fail(format!(
                    "the object still moves at {speed_m_s:.3} m/s (limit {} m/s)",
                    config.release_max_speed_m_s
                ))
            } else {
                (Outcome::Success, None)
            }
        }
        SuccessCriterion::Lift => {
            if displacement_m > config.lift_max_displacement_m {
                fail(format!(
                    "the object slipped {:.1} mm in the hand (limit {:.0} mm)",
                    displacement_m * 1e3,
                    config.lift_max_displacement_m * 1e3
                ))
            } else if rotation_rad.to_degrees() > config.lift_max_rotation_deg {
                fail(format!(
                    "the object turned {:.1} degrees in the hand (limit {} degrees)",
                    rotation_rad.to_degrees(),
                    config.lift_max_rotation_deg
                ))
            } else if links < config.lift_min_links {
                fail(format!(
                    "{links} hand links touch the object (at least {} needed)",
                    config.lift_min_links
                ))
            } else {
                (Outcome::Success, None)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_criterion_fails_for_its_own_reason() {
        let c = SimulationConfig::softhand().unwrap();
        let outcome = |criterion, displacement, rotation_deg: f64, speed, links| {
            judge(criterion, &c, displacement, rotation_deg.to_radians(), speed, links).0
        };
        use Outcome::{Failure, Success};
        use SuccessCriterion::{Authors, Lift, Release};
        // The authors' rule: strictly between 0 and 0.05 m/s, whatever touches.
        assert_eq!(outcome(Authors, 0.0, 0.0, 0.0, 3), Failure, "never touched");
        assert_eq!(outcome(Authors, 0.0, 0.0, 0.01, 0), Success, "no contact check");
        assert_eq!(outcome(Authors, 0.0, 0.0, 0.05, 3), Failure);
        // Release: slow and still touched.
        assert_eq!(outcome(Release, 0.3, 90.0, 0.01, 1), Success);
        assert_eq!(outcome(Release, 0.0, 0.0, 0.01, 0), Failure);
        assert_eq!(outcome(Release, 0.0, 0.0, 0.06, 3), Failure);
        // Lift: in place, not turned, two links.
        assert_eq!(outcome(Lift, 0.019, 14.9, 1.0, 2), Success);
        assert_eq!(outcome(Lift, 0.021, 0.0, 0.0, 5), Failure);
        assert_eq!(outcome(Lift, 0.0, 15.1, 0.0, 5), Failure);
        assert_eq!(outcome(Lift, 0.0, 0.0, 0.0, 1), Failure);
        let reason = judge(Lift, &c, 0.0, 0.0, 0.0, 1).1.unwrap();
        assert!(reason.contains("1 hand links") && reason.contains("at least 2"), "{reason}");
    }

    /// Issue 18: a not-a-number anywhere in a body's state makes the trial invalid, whatever
    /// the speed limit (a NaN compares false with every limit, so only the finiteness check can
    /// catch it).
    #[test]
    fn a_nan_in_a_body_state_is_invalid() {
        use crate::fixtures::{lying_cylinder, pose_above_lying_cylinder};
        use boxgrasp::simulation::PhysicsEngine as _;
        let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
        let object = lying_cylinder(0.02, 0.10, 24);
        let prepared = crate::RapierEngine
            .prepare(&object, &hand, &boxgrasp::simulation::TrialSettings::default())
            .unwrap();
        let pose = pose_above_lying_cylinder(0.02, 0.03, 0.005);
        let solver = Solver { dt: 0.005, iterations: 4 };
        let mut w = TrialWorld::new(&prepared.scene, &pose, solver);
        w.step();
        assert_eq!(w.invalid_reason(f64::INFINITY, f64::INFINITY), None);
        let nan = Vector::new(f64::NAN, 0.0, 0.0);
        w.world.bodies[w.object].set_angvel(nan, false);
        let reason = w.invalid_reason(f64::INFINITY, f64::INFINITY).unwrap();
        assert!(reason.contains("not a number"), "{reason}");
    }

    /// The recorded closed hand, redrawn by forward kinematics, is where rapier left every
    /// link after a real closing on a cylinder: with the palm fixed, with the coupled compliant
    /// wrist (palm moved, fingers on roots welded to it) and with the admittance one (the hand
    /// still in the palm's frame, which the record maps to the hand frame).
    #[test]
    fn the_closed_hand_redraws_every_link_where_the_trial_left_it() {
        use crate::fixtures::{lying_cylinder, pose_above_lying_cylinder};
        use boxgrasp::simulation::{PhysicsEngine as _, TrialSettings, WristMode};
        let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
        let object = lying_cylinder(0.03, 0.12, 24);
        let pose = pose_above_lying_cylinder(0.03, 0.04, 0.005);
        for (wrist, admittance) in
            [(WristMode::Fixed, false), (WristMode::Compliant, false), (WristMode::Compliant, true)]
        {
            let settings = TrialSettings { wrist: Some(wrist), ..TrialSettings::default() };
            let mut scene = crate::RapierEngine.prepare(&object, &hand, &settings).unwrap().scene;
            if admittance {
                scene.config.wrist.model = crate::config::WristModel::Admittance;
            }
            let config = &scene.config;
            let solver = Solver { dt: config.time_step_s, iterations: config.solver_iterations };
            let mut w = TrialWorld::new(&scene, &pose, solver);
            let steps = (config.closing_s / solver.dt).round() as usize;
            for _ in 0..steps {
                w.step();
            }
            let closed = w.closed_hand();
            assert_eq!(closed.palm_pose.is_some(), wrist == WristMode::Compliant, "{wrist:?}");
            let links = crate::closed_links(config, &closed).unwrap();
            assert_eq!(links.len(), w.hand.link_colliders.len());
            for ((handle, name), link) in w.hand.link_colliders.iter().zip(&links) {
                assert_eq!(name, &link.name);
                let p = *w.world.colliders[*handle].position();
                let p = match w.moving_frame() {
                    Some(frame) => to_sim_pose(&frame.world_from_palm()) * p,
                    None => p,
                };
                let at = p.translation;
                let error = (at - link.hand_from_box.translation).length();
                assert!(error < 1e-5, "{wrist:?} {name}: {error} m off");
                // The box axes from both (as a reader of the file would compare them).
                let turn = (0..3)
                    .map(|axis| {
                        let theirs = p.rotation * Vector::AXES[axis];
                        let ours = link.hand_from_box.transform_vector(Vec3F64::AXES[axis]);
                        (theirs - ours).length()
                    })
                    .fold(0.0, f64::max);
                assert!(turn < 1e-4, "{wrist:?} {name}: axes {turn} off");
            }
            // A real closing: the fingers bent well away from the open hand.
            let bent =
                closed.joint_angles_rad.iter().flatten().fold(0.0_f64, |m, a| m.max(a.abs()));
            assert!(bent > 0.3, "{wrist:?}: largest joint angle {bent} rad");
            let open = crate::open_links(config);
            let moved = links
                .iter()
                .zip(&open)
                .map(|(c, o)| (c.hand_from_box.translation - o.hand_from_box.translation).length())
                .fold(0.0, f64::max);
            assert!(moved > 0.02, "{wrist:?}: a link moved {moved} m at most");
        }
    }

    /// Issue 17: an object carried along by a moving palm (here sliding and turning, as a
    /// compliant wrist lets it) is at rest in the hand, and the authors' rule holds it; one
    /// that slips out of the palm at 1.2 times the limit fails, as it would with a fixed palm.
    #[test]
    fn a_held_object_moving_with_a_moving_palm_is_at_rest_in_it() {
        use crate::fixtures::{lying_cylinder, pose_above_lying_cylinder};
        use boxgrasp::simulation::{PhysicsEngine as _, TrialSettings, WristMode};
        let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
        let object = lying_cylinder(0.03, 0.12, 24);
        let settings =
            TrialSettings { wrist: Some(WristMode::Compliant), ..TrialSettings::default() };
        let scene = crate::RapierEngine.prepare(&object, &hand, &settings).unwrap().scene;
        let config = &scene.config;
        let solver = Solver { dt: config.time_step_s, iterations: config.solver_iterations };
        let mut w = TrialWorld::new(&scene, &pose_above_lying_cylinder(0.03, 0.04, 0.005), solver);
        w.step();
        let limit = config.authors_max_speed_m_s;
        let dt = solver.dt;
        let palm0 = *w.world.bodies[w.hand.palm].position();
        let in_palm0 = palm0.inverse() * w.object_pose();
        let origin_in_world = |w: &TrialWorld| w.object_pose() * w.origin;
        // The palm slides at 0.3 m/s and turns at 0.9 rad/s; the object slips along the palm
        // normal at `slip` m/s.
        let run = |w: &mut TrialWorld, slip: f64| {
            w.recent_in_palm.clear();
            let mut world_path = Vec::new();
            for i in 0..w.in_palm_poses {
                let t = i as f64 * dt;
                let palm = Pose::from_parts(
                    palm0.translation + Vector::new(0.3 * t, 0.0, 0.0),
                    Rotation::from_axis_angle(Vector::new(0.0, 0.6, 0.8), 0.9 * t) * palm0.rotation,
                );
                let in_palm = Pose::from_translation(Vector::new(0.0, 0.0, slip * t)) * in_palm0;
                w.world.bodies[w.hand.palm].set_position(palm, false);
                w.world.bodies[w.object].set_position(palm * in_palm, false);
                w.record_in_palm();
                world_path.push(origin_in_world(w));
            }
            let time = (w.in_palm_poses - 1) as f64 * dt;
            (world_path[world_path.len() - 1] - world_path[0]).length() / time
        };
        let world = run(&mut w, 0.0);
        assert!(world > 4.0 * limit, "{world} m/s in the world");
        let (origin, com) = (w.origin_speed_in_palm(), w.object_speed_in_palm());
        assert!(origin < 1e-4 && com < 1e-4, "{origin} {com} m/s in the palm");
        let held = judge_authors(config, false, origin);
        assert_eq!(held.0, Outcome::Success, "{held:?}");
        run(&mut w, 1.2 * limit);
        let slip = w.origin_speed_in_palm();
        assert!((slip - 1.2 * limit).abs() < 1e-4, "{slip}");
        assert_eq!(judge_authors(config, false, slip).0, Outcome::Failure);
        let com = w.object_speed_in_palm();
        let release = judge(SuccessCriterion::Release, config, 0.0, 0.0, com, 3).0;
        assert_eq!(release, Outcome::Failure, "{com}");
        // A fixed palm: the speed in the palm is the world speed, exactly.
        w.mount = None;
        assert_eq!(w.object_speed_in_palm().to_bits(), w.object_speed().to_bits());
        assert_eq!(w.origin_speed_in_palm().to_bits(), w.origin_speed().to_bits());
    }

    /// A trial world with the admittance wrist, the hand 30 cm above the built-in box (120 x 80
    /// x 50 mm; nothing to touch), under `closing_gravity_m_s2`.
    fn admittance_far_from_the_object(closing_gravity_m_s2: f64) -> TrialWorld {
        use crate::fixtures::{object_from_mesh, pose_above_lying_cylinder};
        use boxgrasp::simulation::{PhysicsEngine as _, TrialSettings, WristMode};
        let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
        let settings =
            TrialSettings { wrist: Some(WristMode::Compliant), ..TrialSettings::default() };
        let object = object_from_mesh("box", boxgrasp::input::builtin("box").unwrap());
        let mut scene = crate::RapierEngine.prepare(&object, &hand, &settings).unwrap().scene;
        scene.config.wrist.model = crate::config::WristModel::Admittance;
        scene.config.closing_gravity_m_s2 = closing_gravity_m_s2;
        let config = &scene.config;
        let solver = Solver { dt: config.time_step_s, iterations: config.solver_iterations };
        TrialWorld::new(&scene, &pose_above_lying_cylinder(0.025, 0.0, 0.31), solver)
    }

    /// The object's pose in the world (the hand frame), through the moving frame.
    fn object_in_world(w: &TrialWorld) -> PoseF64 {
        let frame = w.moving_frame().unwrap();
        frame.world_from_palm() * crate::moving_frame::to_core_pose(&w.object_pose())
    }

    /// Issue 17, the admittance wrist in the palm's frame: a free closing (the object out of
    /// reach, no weight) leaves the hand, the object and the table exactly where they were,
    /// and the palm exactly at the wrist.
    #[test]
    fn an_admittance_free_closing_leaves_the_object_and_table_exactly_in_place() {
        let mut w = admittance_far_from_the_object(0.0);
        let table = w.world.colliders[w.table_collider].parent().unwrap();
        let start = (w.object_pose(), *w.world.bodies[table].position());
        let palm = *w.world.bodies[w.hand.palm].position();
        for _ in 0..(3.0 / w.dt()).round() as usize {
            w.step();
        }
        assert_eq!((w.object_pose(), *w.world.bodies[table].position()), start);
        assert_eq!(*w.world.bodies[w.hand.palm].position(), palm);
        assert_eq!(w.palm_motion().unwrap(), boxgrasp::simulation::PalmMotion::default());
        assert_eq!(w.object_speed(), 0.0);
    }

    /// The palm's offset imposed: up to 41 mm and 0.04 rad at 3 Hz, from 0.3 s, starting at
    /// rest (a sway of up to 7 m/s^2 at the palm, 9 m/s^2 at the object, more than the table's
    /// friction, 0.7 g, could hold without the frame's fictitious force).
    fn swaying(t_s: f64) -> PoseF64 {
        let s = 0.5 - 0.5 * (std::f64::consts::TAU * 3.0 * (t_s - 0.3).max(0.0)).cos();
        PoseF64::new(
            QuatF64::from_scaled_axis(Vec3F64::new(0.03, -0.02, 0.02) * s),
            Vec3F64::new(0.03, -0.02, 0.02) * s,
        )
    }

    /// Issue 17, the frame check: with the palm forced through a known sway, an object resting
    /// on the table (under its weight) stays at rest in the world: table and object move
    /// together in the palm's frame, the fictitious force and the turned weight matching the
    /// frame's motion (it creeps 1.2 mm while the frame moves it 41 mm in S; without the
    /// fictitious force friction would carry it with the table or let it slide). The same run
    /// twice gives the same states.
    #[test]
    fn an_object_at_rest_in_the_world_stays_at_rest_when_the_palm_sways() {
        let run = || {
            let mut w = admittance_far_from_the_object(9.81);
            w.mount.as_mut().unwrap().moving_frame_mut().unwrap().imposed = Some(swaying);
            let mut settled = None;
            let (mut drift, mut turn, mut moved_in_palm) = (0.0_f64, 0.0_f64, 0.0_f64);
            for _ in 0..(1.5 / w.dt()).round() as usize {
                w.step();
                let now = object_in_world(&w);
                if w.t_s < 0.3 - 1e-9 {
                    continue;
                }
                let (start, start_in_palm) = *settled.get_or_insert((now, w.object_pose()));
                drift = drift.max((now.translation - start.translation).length());
                turn = turn.max(now.rotation.angle_between(start.rotation));
                let in_palm = w.object_pose().translation - start_in_palm.translation;
                moved_in_palm = moved_in_palm.max(in_palm.length());
            }
            (drift, turn, moved_in_palm, w.object_pose(), w.object_speed())
        };
        let (drift, turn, moved_in_palm, pose, speed) = run();
        assert!(moved_in_palm > 0.03, "the palm's frame moved {moved_in_palm} m");
        assert!(drift < 3e-3 && turn < 5e-3, "the object moved {drift} m, {turn} rad");
        assert!(speed < 0.01, "{speed} m/s in the world");
        assert_eq!(run().3, pose, "deterministic");
    }

    #[test]
    fn an_object_is_ejected_when_untouched_and_moving() {
        let c = SimulationConfig::softhand().unwrap();
        assert!(is_ejected(&c, 0, 0.02));
        assert!(!is_ejected(&c, 1, 0.5), "touched");
        assert!(!is_ejected(&c, 0, 0.005), "at rest");
    }
}
