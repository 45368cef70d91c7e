//! Issue 18: the `lift` criterion's three limits, each failing a real trial for its own reason.
//! The held cylinder of `trial.rs` is run once with the shipped limits to measure how far it
//! slipped and turned and how many links touched it; then each limit is set on either side of
//! its measured value. The limits only judge the motion (they do not change the physics), so the
//! outcome is known by construction: past the measurement it fails naming that limit, at it
//! it succeeds, and the other criteria keep their outcomes.

use boxgrasp::simulation::{
    CriterionResult, Outcome, PhysicsEngine, SuccessCriterion, TrialSettings,
};
use boxgrasp_sim::RapierEngine;
use boxgrasp_sim::fixtures::{lying_cylinder, pose_above_lying_cylinder};

/// The lift result of the held cylinder, with the `[simulation]` keys of `changes` set.
fn lift_with(changes: &[(&str, toml::Value)]) -> (CriterionResult, Vec<Outcome>) {
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).unwrap();
    let mut table = doc["simulation"].as_table().unwrap().clone();
    for (key, value) in changes {
        table.insert((*key).into(), value.clone());
    }
    let mut hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
    let text = toml::to_string(&table).unwrap();
    hand.simulation = Some(boxgrasp::hand::SimulationTable::from_toml(&text).unwrap());
    let engine = RapierEngine;
    let object = lying_cylinder(0.02, 0.10, 24);
    let prepared = engine.prepare(&object, &hand, &TrialSettings::default()).unwrap();
    let result = engine.run(&prepared.scene, &pose_above_lying_cylinder(0.02, 0.025, 0.005));
    let others = result
        .criteria
        .iter()
        .filter(|c| c.criterion != SuccessCriterion::Lift)
        .map(|c| c.outcome)
        .collect();
    (result.get(SuccessCriterion::Lift).unwrap().clone(), others)
}

#[test]
fn each_lift_limit_fails_a_real_trial_just_past_what_it_measured() {
    let (held, others) = lift_with(&[]);
    assert_eq!(held.outcome, Outcome::Success, "{held:#?}");
    let (slip_m, turn_deg, links) =
        (held.displacement_m, held.rotation_rad.to_degrees(), held.links_in_contact);
    assert!(slip_m > 0.0 && turn_deg > 0.0 && links >= 2, "{held:#?}");

    let float = toml::Value::Float;
    let cases = [
        ("lift_max_displacement_m", float(slip_m * 0.5), "slipped"),
        ("lift_max_rotation_deg", float(turn_deg * 0.5), "turned"),
        ("lift_min_links", toml::Value::Integer(links as i64 + 1), "hand links touch"),
    ];
    for (key, value, reason) in cases {
        let (lift, still) = lift_with(&[(key, value)]);
        assert_eq!(lift.outcome, Outcome::Failure, "{key}: {lift:#?}");
        let said = lift.reason.as_deref().unwrap_or("");
        assert!(said.contains(reason), "{key}: the reason names its limit: {said}");
        assert_eq!(still, others, "{key} judges lift alone");
    }
    // At the measurement itself (and so at the shipped limits) the trial holds.
    let (lift, _) = lift_with(&[("lift_min_links", toml::Value::Integer(links as i64))]);
    assert_eq!(lift.outcome, Outcome::Success, "{lift:#?}");
    assert_eq!(lift.links_in_contact, links, "the same physics whatever the limits");
}
