//! Trials on a closed cylinder that the hand obviously grasps and obviously misses, and the
//! checks that mark a trial invalid or failed for the protocol's reasons.

use boxgrasp::hand::HandModel;
use boxgrasp::math::{Mat3, Pose, Vec3};
use boxgrasp::simulation::{Criterion, Outcome, PhysicsEngine, TrialSettings};
use boxgrasp_sim::fixtures::{closed_cylinder, object_from_mesh};
use boxgrasp_sim::{RapierEngine, SimulationConfig};

const RADIUS: f64 = 0.02;
const HEIGHT: f64 = 0.10;

/// The `softhand-paper` preset (its `[simulation]` table included), or with `simulation`
/// replacing that table.
fn hand(simulation: Option<toml::Table>) -> HandModel {
    let mut hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
    if simulation.is_some() {
        hand.simulation = simulation;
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
    let held = engine.run(&prepared.scene, &pose_from_above(0.045, 0.005));
    assert!(!held.early_contact);
    assert_eq!(held.time_step_s, 0.005, "a valid trial is not run again");
    assert!(held.links_in_contact_after_closing >= 3, "{held:#?}");
    let lift = held.get(Criterion::Lift).unwrap();
    assert_eq!(lift.outcome, Outcome::Success, "{held:#?}");
    assert!(lift.displacement_m < 0.02 && lift.links_in_contact >= 2, "{held:#?}");
    assert_eq!(held.get(Criterion::Paper).unwrap().outcome, Outcome::Success, "{held:#?}");

    let missed = engine.run(&prepared.scene, &pose_from_above(0.045, 0.30));
    assert_eq!(missed.links_in_contact_after_closing, 0, "{missed:#?}");
    for criterion in Criterion::ALL {
        assert_eq!(missed.get(criterion).unwrap().outcome, Outcome::Failure, "{missed:#?}");
    }
    // Dropped under gravity: far below its place after the lift.
    assert!(missed.get(Criterion::Lift).unwrap().displacement_m > 0.02);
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
    // Run again at half and a quarter of the step before it was called invalid.
    assert_eq!(r.time_step_s, 0.00125);
}

#[test]
fn bad_objects_are_clear_errors_or_warnings() {
    let engine = RapierEngine;
    let mut cloud = cylinder();
    cloud.mesh = None;
    let e = engine.prepare(&cloud, &hand(None), &TrialSettings::default()).err().unwrap();
    let message = e.to_string();
    assert!(message.contains("mesh") && message.contains("STL") && message.contains("OBJ"));

    // An open mesh (one triangle removed): a warning, and the mass of the convex hull.
    let mut open = cylinder();
    let mut mesh = open.mesh.take().unwrap();
    mesh.triangles.pop();
    assert!(!boxgrasp_sim::is_closed(&mesh));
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
