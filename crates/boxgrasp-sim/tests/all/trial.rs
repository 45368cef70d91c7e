//! Trials on a closed cylinder that the hand obviously grasps and obviously misses, and the
//! checks that mark a trial invalid or failed for the protocol's reasons.

use boxgrasp::hand::HandModel;
use boxgrasp::math::{Mat3, Pose, Vec3};
use boxgrasp::simulation::{Outcome, PhysicsEngine, SuccessCriterion, TrialSettings};
use boxgrasp_sim::fixtures::{closed_cylinder, object_from_mesh};
use boxgrasp_sim::{RapierEngine, SimulationConfig};

const RADIUS: f64 = 0.02;
const HEIGHT: f64 = 0.10;

/// The `softhand-paper` preset (its `[simulation]` table included), or with `simulation`
/// replacing that table.
fn hand(simulation: Option<toml::Table>) -> HandModel {
    let mut hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
    if let Some(table) = simulation {
        let text = toml::to_string(&table).unwrap();
        hand.simulation = Some(boxgrasp::hand::SimulationTable::from_toml(&text).unwrap());
    }
    hand
}

#[test]
fn the_softhand_presets_carry_the_simulation_table() {
    let shipped = SimulationConfig::softhand().unwrap();
    for name in ["softhand-paper", "softhand-urdf"] {
        let preset = boxgrasp::hand::load_hand(name).unwrap();
        assert!(preset.simulation.is_some(), "{name}");
        assert_eq!(SimulationConfig::of_hand(&preset).unwrap(), shipped, "{name}");
    }
}

/// The cylinder lying across the fingers (its axis along the hand's y), `gap_m` in front of the
/// palm, its middle at `y_m` along the fingers.
fn pose_along_fingers(y_m: f64, gap_m: f64) -> Pose {
    // Object axes in the hand frame: x_o = -z_h, y_o = -x_h, z_o = y_h.
    let rotation = Mat3::from_cols(-Vec3::Z, -Vec3::X, Vec3::Y);
    Pose::from_axes(rotation, Vec3::new(0.0, y_m - HEIGHT / 2.0, RADIUS + gap_m)).inverse()
}

fn cylinder() -> boxgrasp::input::Object {
    object_from_mesh("cylinder", closed_cylinder(RADIUS, HEIGHT, 24))
}

fn lying_cylinder() -> boxgrasp::input::Object {
    boxgrasp_sim::fixtures::lying_cylinder(RADIUS, HEIGHT, 24)
}

fn pose_from_above(y_m: f64, gap_m: f64) -> Pose {
    boxgrasp_sim::fixtures::pose_above_lying_cylinder(RADIUS, y_m, gap_m)
}

#[test]
fn the_hand_holds_a_cylinder_it_wraps_and_not_one_it_misses() {
    let engine = RapierEngine;
    let prepared =
        engine.prepare(&lying_cylinder(), &hand(None), &TrialSettings::default()).unwrap();
    assert!(prepared.warnings.is_empty(), "{:?}", prepared.warnings);
    let held = engine.run(&prepared.scene, &pose_from_above(0.025, 0.005));
    assert!(!held.early_contact);
    assert_eq!(held.time_step_s, 0.005, "a valid trial is not run again");
    assert_eq!(held.solver_iterations, 4);
    let closing = held.after_closing.as_ref().unwrap();
    assert!(closing.links_touching.len() >= 3, "{held:#?}");
    assert!(!closing.ejected, "{held:#?}");
    let lift = held.get(SuccessCriterion::Lift).unwrap();
    assert_eq!(lift.outcome, Outcome::Success, "{held:#?}");
    assert!(lift.displacement_m < 0.02 && lift.links_in_contact >= 2, "{held:#?}");
    assert_eq!(held.get(SuccessCriterion::Release).unwrap().outcome, Outcome::Success, "{held:#?}");
    assert_eq!(held.get(SuccessCriterion::Authors).unwrap().outcome, Outcome::Success, "{held:#?}");
    // The hand is recorded as closing left it: a fixed palm (no palm pose), fingers flexed,
    // and the links redrawn from it are the hand's, the fingertips closed in towards the palm
    // normal (+z) around the cylinder.
    let closed = held.closed_hand.as_ref().unwrap();
    assert!(closed.palm_pose.is_none() && closed.finger_roots.is_empty(), "{closed:?}");
    assert_eq!(closed.joint_angles_rad.len(), 5);
    let links = boxgrasp_sim::closed_hand_links(&hand(None), closed).unwrap();
    let open = boxgrasp_sim::open_hand_links(&hand(None)).unwrap();
    assert_eq!(links.len(), open.len());
    let tip_z = |links: &[boxgrasp::hand::HandBox]| {
        links.iter().find(|l| l.name == "index_distal").unwrap().hand_from_box.translation.z
    };
    assert!(tip_z(&links) > tip_z(&open) + 0.02, "{} {}", tip_z(&links), tip_z(&open));

    let missed = engine.run(&prepared.scene, &pose_from_above(0.03, 0.30));
    let closing = missed.after_closing.as_ref().unwrap();
    assert!(closing.links_touching.is_empty(), "{missed:#?}");
    // Never touched: exactly still, which the authors' rule does not count.
    assert_eq!(closing.origin_speed_m_s, 0.0);
    assert!(!closing.ejected);
    for criterion in SuccessCriterion::ALL {
        assert_eq!(missed.get(criterion).unwrap().outcome, Outcome::Failure, "{missed:#?}");
    }
    // Dropped under gravity: far below its place after the lift.
    assert!(missed.get(SuccessCriterion::Lift).unwrap().displacement_m > 0.02);
}

#[test]
fn trials_are_deterministic() {
    let engine = RapierEngine;
    let prepared = engine.prepare(&cylinder(), &hand(None), &TrialSettings::default()).unwrap();
    let pose = pose_along_fingers(-0.02, 0.01);
    let a = engine.run(&prepared.scene, &pose);
    let b = std::thread::spawn({
        let scene = prepared.scene.clone();
        move || RapierEngine.run(&scene, &pose)
    })
    .join()
    .unwrap();
    assert_eq!(a, b);
}

#[test]
fn a_hand_inside_the_object_fails_by_early_contact() {
    let engine = RapierEngine;
    let prepared = engine.prepare(&cylinder(), &hand(None), &TrialSettings::default()).unwrap();
    let r = engine.run(&prepared.scene, &pose_along_fingers(0.0, -0.01));
    assert!(r.early_contact, "{r:#?}");
    assert!(r.criteria.iter().all(|c| c.outcome == Outcome::Failure));
    assert!(r.closed_hand.is_none(), "no closing, no closed hand");
    assert!(r.simulated_s <= 0.011);
}

#[test]
fn an_exploding_trial_is_invalid_not_a_failure() {
    // A speed limit below the fingers' own closing speed: the checker must call it invalid.
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
    let mut table = doc["simulation"].as_table().unwrap().clone();
    table.insert("max_speed_m_s".into(), toml::Value::Float(0.01));
    SimulationConfig::from_table("t", table.clone()).unwrap();
    let engine = RapierEngine;
    let prepared =
        engine.prepare(&cylinder(), &hand(Some(table)), &TrialSettings::default()).unwrap();
    let r = engine.run(&prepared.scene, &pose_along_fingers(-0.02, 0.01));
    assert!(r.invalid_reason.as_deref().unwrap_or("").contains("m/s"), "{r:#?}");
    assert!(r.criteria.iter().all(|c| c.outcome == Outcome::Invalid));
    // Run again with 8 solver iterations, then also at half the step, before it was called
    // invalid.
    assert_eq!(r.time_step_s, 0.0025);
    assert_eq!(r.solver_iterations, 8);
}

/// Issue 18: a penetration the exact query confirms makes the trial invalid, by construction:
/// the hand that holds the lying cylinder (above) presses its fingers into it by more than a
/// penetration limit of 20 micrometres (soft contacts always sink that far), so every trial,
/// reruns included, is invalid and says which link overlapped by how much.
#[test]
fn a_deep_penetration_confirmed_by_the_exact_query_makes_the_trial_invalid() {
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
    let mut table = doc["simulation"].as_table().unwrap().clone();
    table.insert("max_penetration_m".into(), toml::Value::Float(2e-5));
    let engine = RapierEngine;
    let prepared =
        engine.prepare(&lying_cylinder(), &hand(Some(table)), &TrialSettings::default()).unwrap();
    let r = engine.run(&prepared.scene, &pose_from_above(0.03, 0.005));
    let reason = r.invalid_reason.as_deref().unwrap_or("");
    assert!(reason.contains("overlap by") && reason.contains("limit 0.0 mm"), "{r:#?}");
    assert!(r.criteria.iter().all(|c| c.outcome == Outcome::Invalid), "{r:#?}");
}

#[test]
fn bad_objects_are_clear_errors_or_warnings() {
    let engine = RapierEngine;
    let mut cloud = cylinder();
    cloud.mesh = None;
    let mesh_body = TrialSettings {
        body: Some(boxgrasp::simulation::BodyKind::Mesh),
        ..TrialSettings::default()
    };
    let e = engine.prepare(&cloud, &hand(None), &mesh_body).err().unwrap();
    let message = e.to_string();
    assert!(message.contains("mesh") && message.contains("STL") && message.contains("hulls"));

    // An open mesh (one triangle removed): a warning, and the mass of the convex hull.
    let mut open = cylinder();
    let mut mesh = open.mesh.take().unwrap();
    mesh.triangles.pop();
    assert!(!mesh.is_closed());
    open.mesh = Some(mesh);
    let prepared = engine.prepare(&open, &hand(None), &TrialSettings::default()).unwrap();
    assert!(prepared.warnings.iter().any(|w| w.contains("not closed")), "{:?}", prepared.warnings);

    let other_hand = boxgrasp::hand::load_hand("parallel-gripper").unwrap();
    let e = engine.prepare(&cylinder(), &other_hand, &TrialSettings::default()).err().unwrap();
    assert!(e.to_string().contains("[simulation]"), "{e}");
}

#[test]
fn mass_comes_from_the_closed_volume_at_548_kg_per_m3() {
    let engine = RapierEngine;
    let prepared = engine.prepare(&cylinder(), &hand(None), &TrialSettings::default()).unwrap();
    let n = 24.0_f64;
    // Volume of the 24-sided prism inscribed in the circle.
    let volume = 0.5 * n * RADIUS * RADIUS * (std::f64::consts::TAU / n).sin() * HEIGHT;
    let mass = prepared.scene.object.mass_kg;
    assert!((mass - 548.0 * volume).abs() < 1e-3 * mass, "{mass} vs {}", 548.0 * volume);
    let given = TrialSettings { object_mass_kg: Some(0.103), ..TrialSettings::default() };
    let prepared = engine.prepare(&cylinder(), &hand(None), &given).unwrap();
    assert!((prepared.scene.object.mass_kg - 0.103).abs() < 1e-6);
}

#[test]
fn a_free_finger_closes_at_the_speed_its_damper_allows_and_stops_on_the_palm() {
    // ADAMS: c q' = tau(t) - k q + preload, so while the spring is small q(t) is near
    // integral(tau) / c; the middle finger's rolling joints are at about 6 degrees at 0.5 s and
    // 25 at 1 s there.
    let config = SimulationConfig::softhand().unwrap();
    let middle = config.fingers.iter().position(|f| f.name == "middle").unwrap();
    let angles = boxgrasp_sim::free_closing(&config, &[0.5, 1.0, 3.0]);
    for (sample, t) in angles.iter().zip([0.5, 1.0]) {
        for (joint, &q) in sample[middle].iter().enumerate() {
            let c = config.fingers[middle].flexion_damping_n_m_s_rad[joint];
            let no_spring = config.flexion_torque_integral_n_m_s(t) / c;
            // The same law with its spring, integrated finely (inertia is negligible).
            let (k, preload) = (config.flexion.spring_n_m_rad, config.flexion.preload_n_m);
            let mut exact = 0.0;
            let dt = 1e-4;
            for i in 0..(t / dt).round() as usize {
                let tau = config.flexion_torque_n_m(i as f64 * dt) + preload;
                exact += dt * (tau - k * exact) / c;
            }
            let degrees = |a: f64| a.to_degrees();
            assert!(
                (q - exact).abs() < 0.05 * exact,
                "joint {joint} at {t} s: {:.2} degrees, the damper-spring law {:.2}",
                degrees(q),
                degrees(exact)
            );
            // The spring slows the 0.20-damped proximal joint by just over a fifth at 1 s.
            let tolerance = if c >= 0.25 { 0.2 } else { 0.25 };
            assert!(
                (q - no_spring).abs() < tolerance * no_spring,
                "joint {joint} at {t} s: {:.1} degrees, integral(tau)/c = {:.1}",
                degrees(q),
                degrees(no_spring)
            );
        }
    }
    // Unlimited, the torque would balance the spring at tau / k = 170 degrees per axis at 3 s;
    // the tip on the palm stops every finger near 45 degrees per axis, below the guard limit.
    for (finger, joints) in config.fingers.iter().zip(&angles[2]) {
        if finger.name == "thumb" {
            continue;
        }
        let mean = joints.iter().sum::<f64>() / joints.len() as f64;
        assert!(
            (25.0..55.0).contains(&mean.to_degrees()),
            "{}: {:.1} degrees per axis at 3 s",
            finger.name,
            mean.to_degrees()
        );
        assert!(joints.iter().all(|q| q.to_degrees() < config.flexion.limit_deg - 1.0));
    }
}

#[test]
fn without_self_contacts_the_fingers_fold_through_the_palm_to_the_guard() {
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
    let mut table = doc["simulation"].as_table().unwrap().clone();
    table.insert("hand_self_contacts".into(), toml::Value::Boolean(false));
    let config = SimulationConfig::from_table("t", table).unwrap();
    let middle = config.fingers.iter().position(|f| f.name == "middle").unwrap();
    let angles = boxgrasp_sim::free_closing(&config, &[3.0]);
    let mean = angles[0][middle].iter().sum::<f64>() / 3.0;
    assert!(mean.to_degrees() > 60.0, "{:.1} degrees", mean.to_degrees());
}

/// The joint limits reach the solver only in the steps where a joint nears them
/// (`limit_guard.rs`): in a trial without self-contacts, far from the object, the fingers fold
/// to the 80-degree guard and stop there (unlimited, the torque would take them to 170).
#[test]
fn in_a_trial_the_fingers_folding_without_self_contacts_stop_at_the_guard() {
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
    let mut table = doc["simulation"].as_table().unwrap().clone();
    table.insert("hand_self_contacts".into(), toml::Value::Boolean(false));
    let config = SimulationConfig::from_table("t", table.clone()).unwrap();
    let settings =
        TrialSettings { criteria: vec![SuccessCriterion::Authors], ..TrialSettings::default() };
    let engine = RapierEngine;
    let prepared = engine.prepare(&cylinder(), &hand(Some(table)), &settings).unwrap();
    let r = engine.run(&prepared.scene, &pose_along_fingers(-0.02, 0.5));
    let closed = r.closed_hand.expect("a closing");
    let limit = config.flexion.limit_deg;
    let mut deepest = f64::NEG_INFINITY;
    for (finger, joints) in config.fingers.iter().zip(&closed.joint_angles_rad) {
        // The abduction joint first, when the finger has one.
        let flexion = &joints[usize::from(finger.abduction.is_some())..];
        for q in flexion {
            deepest = deepest.max(q.abs().to_degrees());
        }
    }
    assert!(deepest > limit - 5.0 && deepest < limit + 1.0, "{deepest:.2} degrees, limit {limit}");
}

#[test]
fn a_point_cloud_is_simulated_as_the_hulls_of_its_leaf_boxes() {
    use boxgrasp::simulation::BodyKind;
    let engine = RapierEngine;
    let mut cloud = lying_cylinder();
    cloud.mesh = None;
    let prepared = engine.prepare(&cloud, &hand(None), &TrialSettings::default()).unwrap();
    let body = &prepared.scene.object;
    assert_eq!(body.kind, BodyKind::Hulls);
    // The hulls of the prism's vertices: the prism itself, 548 kg/m^3.
    let n = 24.0_f64;
    let volume = 0.5 * n * RADIUS * RADIUS * (std::f64::consts::TAU / n).sin() * HEIGHT;
    assert!((body.mass_kg - 548.0 * volume).abs() < 0.02 * body.mass_kg, "{}", body.mass_kg);
    let held = engine.run(&prepared.scene, &pose_from_above(0.03, 0.005));
    assert_eq!(held.get(SuccessCriterion::Lift).unwrap().outcome, Outcome::Success, "{held:#?}");

    // A flat cloud has no volume to simulate.
    let mut flat = cloud.clone();
    for p in &mut flat.points {
        p.z = 0.0;
    }
    let e = engine.prepare(&flat, &hand(None), &TrialSettings::default()).err().unwrap();
    assert!(e.to_string().contains("volume"), "{e}");
}

#[test]
fn the_hand_file_refuses_zero_negative_or_nan_dynamics_with_the_field_named() {
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
    let base = doc["simulation"].as_table().unwrap().clone();
    for (field, value) in
        [("torque_max_n_m", 0.0), ("spring_n_m_rad", -0.1), ("spring_n_m_rad", f64::NAN)]
    {
        let mut table = base.clone();
        table["flexion"].as_table_mut().unwrap().insert(field.into(), toml::Value::Float(value));
        let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
        assert!(e.contains(&format!("flexion.{field}")), "{e}");
    }
    for value in [0.0, -0.25, f64::NAN] {
        let mut table = base.clone();
        let fingers = table["fingers"].as_array_mut().unwrap();
        fingers[0].as_table_mut().unwrap().insert(
            "flexion_damping_n_m_s_rad".into(),
            toml::Value::Array(vec![toml::Value::Float(value); 3]),
        );
        let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
        assert!(e.contains("flexion_damping_n_m_s_rad"), "{e}");
    }
    let mut table = base.clone();
    let finger = table["fingers"].as_array_mut().unwrap()[0].as_table_mut().unwrap();
    finger["abduction"]
        .as_table_mut()
        .unwrap()
        .insert("damping_n_m_s_rad".into(), toml::Value::Float(0.0));
    let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
    assert!(e.contains("abduction damping_n_m_s_rad"), "{e}");
    // A rolling joint without its coupled partner: an odd number of axes.
    let mut table = base.clone();
    let finger = table["fingers"].as_array_mut().unwrap()[1].as_table_mut().unwrap();
    finger["axes_mm"].as_array_mut().unwrap().pop();
    let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
    assert!(e.contains("axes_mm") && e.contains("pairs"), "{e}");
}

#[test]
fn a_small_object_flicked_by_the_fingertips_is_ejected_and_the_authors_rule_still_counts_it() {
    // A 12 mm cylinder 30 mm long lying under the fingertips' path: the closing tips knock it
    // off; at 3 s nothing touches it and it drifts, slowly enough for the authors' rule.
    let radius = 0.012;
    let object = boxgrasp_sim::fixtures::lying_cylinder(radius, 0.03, 16);
    let engine = RapierEngine;
    let prepared = engine.prepare(&object, &hand(None), &TrialSettings::default()).unwrap();
    let r = engine.run(
        &prepared.scene,
        &boxgrasp_sim::fixtures::pose_above_lying_cylinder(radius, 0.092, 0.009),
    );
    let closing = r.after_closing.as_ref().unwrap();
    assert!(closing.ejected && closing.links_touching.is_empty(), "{r:#?}");
    assert!(closing.com_speed_m_s > 0.01 && closing.origin_speed_m_s < 0.05, "{r:#?}");
    assert_eq!(r.get(SuccessCriterion::Authors).unwrap().outcome, Outcome::Success);
    assert!(r.ejected());
    assert_eq!(r.get(SuccessCriterion::Release).unwrap().outcome, Outcome::Failure);
    assert_eq!(r.get(SuccessCriterion::Lift).unwrap().outcome, Outcome::Failure);
}

/// Issue 17: the compliant wrist and the approach before closing.
mod wrist {
    use super::*;
    use boxgrasp::simulation::WristMode;

    fn settings(wrist: WristMode, approach_m: f64) -> TrialSettings {
        TrialSettings {
            criteria: vec![SuccessCriterion::Authors],
            wrist: Some(wrist),
            approach_m: Some(approach_m),
            ..TrialSettings::default()
        }
    }

    #[test]
    fn a_coupled_compliant_wrist_yields_to_contact_far_more_than_to_the_fingers_own_closing() {
        let mut config = SimulationConfig::softhand().unwrap();
        assert_eq!(boxgrasp_sim::free_closing_palm_motion(&config, 3.0), None, "fixed palm");
        config.wrist.mode = WristMode::Compliant;
        config.wrist.model = boxgrasp_sim::WristModel::Coupled;
        // Nothing to touch: only the fingers' own swing moves the hand (their reaction).
        let free = boxgrasp_sim::free_closing_palm_motion(&config, 3.0).unwrap();
        let engine = RapierEngine;
        let coupled = hand_with_model("coupled");
        let prepared = engine
            .prepare(&lying_cylinder(), &coupled, &settings(WristMode::Compliant, 0.0))
            .unwrap();
        let held = engine.run(&prepared.scene, &pose_from_above(0.03, 0.005));
        let motion = held.palm_motion.unwrap();
        assert!(
            motion.max_translation_m > 2.0 * free.max_translation_m
                && motion.max_translation_m > 0.003,
            "under contact {motion:?}, free {free:?}"
        );
        // It yields and comes back: the spring holds the grasp at the pose.
        assert!(motion.final_translation_m < 0.5 * motion.max_translation_m, "{motion:?}");
        assert_eq!(held.criteria[0].outcome, Outcome::Success, "{held:#?}");
        // The palm where the wrist let it go, the fingers on their welded roots.
        let closed = held.closed_hand.unwrap();
        let palm = closed.hand_from_palm();
        assert!(palm.translation.length() > 0.0 && palm.translation.length() < 0.02, "{palm:?}");
        assert_eq!(closed.finger_roots.len(), 5);
    }

    /// The fingers' reaction torques reach the coupled model's palm: held by an all but free
    /// wrist, the palm turns against the closing fingers (the hand's angular momentum stays
    /// zero). It stayed within 0.004 rad while rapier's default damping of the fingers' free
    /// roots held it to the world.
    #[test]
    fn a_free_coupled_palm_turns_against_the_closing_fingers() {
        let mut config = SimulationConfig::softhand().unwrap();
        config.wrist.mode = WristMode::Compliant;
        config.wrist.model = boxgrasp_sim::WristModel::Coupled;
        config.wrist.stiffness_n_m = 1e-4;
        config.wrist.rotational_stiffness_n_m_rad = 1e-6;
        // Only the fingers' swing: no stop on the palm.
        config.hand_self_contacts = false;
        let free = boxgrasp_sim::free_closing_palm_motion(&config, 1.0).unwrap();
        assert!(free.max_rotation_rad > 0.1, "{free:?}");
    }

    #[test]
    fn the_fixed_wrist_is_the_default_and_reports_no_palm_motion() {
        let engine = RapierEngine;
        let default =
            TrialSettings { criteria: vec![SuccessCriterion::Authors], ..Default::default() };
        let a = engine.prepare(&lying_cylinder(), &hand(None), &default).unwrap();
        let b = engine
            .prepare(&lying_cylinder(), &hand(None), &settings(WristMode::Fixed, 0.0))
            .unwrap();
        let pose = pose_from_above(0.03, 0.005);
        let (ra, rb) = (engine.run(&a.scene, &pose), engine.run(&b.scene, &pose));
        assert_eq!(ra, rb);
        assert!(ra.palm_motion.is_none());
        let json = serde_json::to_string(&ra).unwrap();
        assert!(!json.contains("palm_motion"), "{json}");
    }

    #[test]
    fn an_approach_starts_the_hand_behind_its_pose() {
        // The pose 1 cm inside the cylinder fails at once from a standing start; started 3 cm
        // behind it, the hand is clear at first and moves in while it closes.
        let engine = RapierEngine;
        let pose = pose_along_fingers(0.0, -0.01);
        let still = engine.prepare(&cylinder(), &hand(None), &settings(WristMode::Fixed, 0.0));
        assert!(engine.run(&still.unwrap().scene, &pose).early_contact);
        let approach = engine.prepare(&cylinder(), &hand(None), &settings(WristMode::Fixed, 0.03));
        let r = engine.run(&approach.unwrap().scene, &pose);
        assert!(!r.early_contact, "{r:#?}");
        // A fixed wrist carries the palm exactly.
        assert_eq!(r.palm_motion.unwrap().max_translation_m, 0.0, "{r:#?}");
        let closed = r.closed_hand.unwrap();
        assert!(closed.palm_pose.is_some() && closed.finger_roots.is_empty(), "{closed:?}");
        let e = engine.prepare(&cylinder(), &hand(None), &settings(WristMode::Fixed, -0.1));
        assert!(e.err().unwrap().to_string().contains("approach"));
    }

    /// The `softhand-paper` hand with its compliant wrist simulated by `model`.
    fn hand_with_model(model: &str) -> HandModel {
        let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
        let mut table = doc["simulation"].as_table().unwrap().clone();
        let wrist = table.get_mut("wrist").and_then(|w| w.as_table_mut()).unwrap();
        wrist.insert("model".into(), toml::Value::String(model.into()));
        hand(Some(table))
    }

    /// The admittance wrist: with nothing to touch the palm stays exactly at the wrist (the
    /// fingers' stops on the palm are the hand's own forces, which it does not measure); on the
    /// cylinder it yields to the contacts and comes back, holds, and does so the same way every
    /// time.
    #[test]
    fn an_admittance_wrist_yields_only_to_contact_and_is_deterministic() {
        let mut config = SimulationConfig::softhand().unwrap();
        config.wrist.mode = WristMode::Compliant;
        config.wrist.model = boxgrasp_sim::WristModel::Admittance;
        let free = boxgrasp_sim::free_closing_palm_motion(&config, 3.0).unwrap();
        assert_eq!(free, boxgrasp::simulation::PalmMotion::default(), "free closing");
        let engine = RapierEngine;
        let hand = hand_with_model("admittance");
        let settings = settings(WristMode::Compliant, 0.0);
        let prepared = engine.prepare(&lying_cylinder(), &hand, &settings).unwrap();
        let pose = pose_from_above(0.03, 0.005);
        let held = engine.run(&prepared.scene, &pose);
        assert_eq!(held, engine.run(&prepared.scene, &pose), "deterministic");
        assert_eq!(held.criteria[0].outcome, Outcome::Success, "{held:#?}");
        let motion = held.palm_motion.unwrap();
        assert!(motion.max_translation_m > 0.001, "{motion:?}");
        assert!(motion.final_translation_m < motion.max_translation_m, "{motion:?}");
        // The palm where the wrist let it go, the roots on it (the hand never moves in the
        // palm's frame the trial runs in).
        let closed = held.closed_hand.unwrap();
        let palm = closed.hand_from_palm();
        assert!(palm.translation.length() > 0.0 && palm.translation.length() < 0.02, "{palm:?}");
        assert!(closed.finger_roots.is_empty(), "{closed:?}");
        // Not the coupled model's run.
        let coupled = hand_with_model("coupled");
        let prepared = engine.prepare(&lying_cylinder(), &coupled, &settings).unwrap();
        assert_ne!(engine.run(&prepared.scene, &pose).palm_motion, Some(motion));
    }

    /// The admittance wrist composes with the approach: the hand starts behind the pose 1 cm
    /// inside the cylinder, moves in while it closes, and the palm yields from the moving wrist.
    #[test]
    fn an_admittance_wrist_approaches() {
        let engine = RapierEngine;
        let pose = pose_along_fingers(0.0, -0.01);
        let hand = hand_with_model("admittance");
        let prepared = engine.prepare(&cylinder(), &hand, &settings(WristMode::Compliant, 0.03));
        let r = engine.run(&prepared.unwrap().scene, &pose);
        assert!(!r.early_contact, "{r:#?}");
        let motion = r.palm_motion.unwrap();
        assert!(motion.max_translation_m > 0.0 && motion.max_translation_m < 0.03, "{motion:?}");
        let bad = toml::Value::String("solver".into());
        let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
        let mut table = doc["simulation"].as_table().unwrap().clone();
        table.get_mut("wrist").and_then(|w| w.as_table_mut()).unwrap().insert("model".into(), bad);
        let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
        assert!(e.contains("model") || e.contains("solver"), "{e}");
    }

    /// A weightless object the approaching hand never reaches stays where it is in the world,
    /// though the admittance wrist simulates it in the moving palm's frame (the frame starts
    /// moving in the first step; the object's mass was 0 there once, so it rode along with the
    /// hand at the approach's speed and was knocked off the table by it).
    #[test]
    fn an_object_the_admittance_hand_approaches_but_never_reaches_stays_put() {
        let engine = RapierEngine;
        let hand = hand_with_model("admittance");
        let mut settings = settings(WristMode::Compliant, 0.03);
        settings.criteria = vec![SuccessCriterion::Release];
        let prepared = engine.prepare(&lying_cylinder(), &hand, &settings).unwrap();
        let pose = pose_from_above(0.03, 0.3);
        let r = engine.run(&prepared.scene, &pose);
        let closing = r.after_closing.as_ref().unwrap();
        assert!(closing.links_touching.is_empty() && closing.com_speed_m_s < 1e-6, "{r:#?}");
        let moved = pose * r.closed_hand.unwrap().hand_from_object().unwrap();
        assert!(moved.translation.length() < 1e-6, "{moved:?}");
    }

    #[test]
    fn the_wrist_table_has_defaults_and_refuses_bad_values() {
        let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
        let base = doc["simulation"].as_table().unwrap().clone();
        let config = SimulationConfig::from_table("h", base.clone()).unwrap();
        assert_eq!(config.wrist.mode, WristMode::Fixed);
        // Critical damping of 500 N/m on 0.5 kg: 2 sqrt(k m) = 31.6 N s/m.
        assert!((config.wrist.damping_n_s_m() - 31.62).abs() < 0.01);
        for (field, value) in [
            ("stiffness_n_m", toml::Value::Float(0.0)),
            ("damping_ratio", toml::Value::Float(-1.0)),
            ("approach_m", toml::Value::Float(2.0)),
            ("stiffnes_n_m", toml::Value::Float(500.0)),
        ] {
            let mut table = base.clone();
            let mut wrist = toml::Table::new();
            wrist.insert(field.into(), value);
            table.insert("wrist".into(), toml::Value::Table(wrist));
            let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}

/// Issue 17: the object's weight on the table while the hand closes (`--closing-gravity`).
mod closing_weight {
    use super::*;

    fn settings(closing_gravity_m_s2: f64) -> TrialSettings {
        TrialSettings {
            criteria: vec![SuccessCriterion::Authors],
            closing_gravity_m_s2: Some(closing_gravity_m_s2),
            ..TrialSettings::default()
        }
    }

    #[test]
    fn an_object_the_hand_never_reaches_fails_and_with_its_weight_settles_on_the_table() {
        let engine = RapierEngine;
        // The hand 30 cm above the cylinder: no finger reaches it.
        let pose = pose_from_above(0.03, 0.3);
        for g in [0.0, 9.81] {
            let prepared = engine.prepare(&lying_cylinder(), &hand(None), &settings(g)).unwrap();
            // Under weight the authors' rule says little, and the user is told so.
            let warned = prepared.warnings.iter().any(|w| w.contains("`release` or `lift`"));
            assert_eq!(warned, g > 0.0, "{:?}", prepared.warnings);
            let r = engine.run(&prepared.scene, &pose);
            let authors = &r.criteria[0];
            assert_eq!(authors.outcome, Outcome::Failure, "{r:#?}");
            assert_eq!(authors.reason.as_deref(), Some("the hand never touched the object"));
            let closing = r.after_closing.as_ref().unwrap();
            assert!(!closing.ejected && closing.links_touching.is_empty(), "{r:#?}");
            // Where the object ended, in its own starting frame (z up).
            let moved = pose * r.closed_hand.unwrap().hand_from_object().unwrap();
            if g == 0.0 {
                assert!(moved.translation.length() < 1e-6, "weightless, it stays: {moved:?}");
            } else {
                // It falls through the 2 mm gap onto the table and rests there.
                let drop_m = -moved.translation.z;
                assert!((drop_m - 0.002).abs() < 3e-4, "dropped {drop_m} m");
                assert!(moved.translation.truncate().length() < 1e-4, "{moved:?}");
            }
        }
    }

    #[test]
    fn a_weighted_cylinder_the_fingers_wrap_is_still_held() {
        let engine = RapierEngine;
        let prepared = engine.prepare(&lying_cylinder(), &hand(None), &settings(9.81)).unwrap();
        let r = engine.run(&prepared.scene, &pose_from_above(0.03, 0.005));
        assert_eq!(r.criteria[0].outcome, Outcome::Success, "{r:#?}");
        assert!(r.after_closing.unwrap().links_touching.len() >= 2);
    }

    #[test]
    fn a_closing_gravity_out_of_range_is_refused() {
        for g in [-9.81, f64::NAN, 1e3] {
            let e = RapierEngine.prepare(&lying_cylinder(), &hand(None), &settings(g));
            let message = e.err().unwrap().to_string();
            assert!(message.contains("closing gravity"), "{message}");
        }
    }
}
