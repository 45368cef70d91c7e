//! CPU time of one trial of the full hand: 3 s closing, + 2 s of one criterion but `authors`,
//! on a closed cylinder the hand wraps and holds (every contact active to the end); and the 3 s
//! closing with the compliant wrist (`--wrist compliant`, issue 17), simulated by rapier's
//! solver (`coupled`) and by the trial (`admittance`).

use boxgrasp::simulation::{PhysicsEngine, SuccessCriterion, TrialSettings, WristMode};
use boxgrasp_sim::RapierEngine;
use boxgrasp_sim::fixtures::{lying_cylinder, pose_above_lying_cylinder};
use criterion::{Criterion as Bench, criterion_group, criterion_main};

fn trial(c: &mut Bench) {
    let radius = 0.02;
    let object = lying_cylinder(radius, 0.10, 24);
    let hand = boxgrasp::hand::load_hand("softhand-paper").expect("preset");
    let pose = pose_above_lying_cylinder(radius, 0.025, 0.005);
    let mut group = c.benchmark_group("trial");
    group.sample_size(10);
    for criterion in SuccessCriterion::ALL {
        let settings = TrialSettings { criteria: vec![criterion], ..TrialSettings::default() };
        let prepared = RapierEngine.prepare(&object, &hand, &settings).expect("scene");
        // Checked once before timing: the hand holds the cylinder (the trial the time is of).
        let result = RapierEngine.run(&prepared.scene, &pose);
        assert!(
            result.criteria[0].success(),
            "{}: the hand must hold: {result:?}",
            criterion.name()
        );
        group.bench_function(format!("5s_{}", criterion.name()), |b| {
            b.iter(|| RapierEngine.run(&prepared.scene, &pose))
        });
    }
    // The compliant wrist (`--wrist compliant`): the palm on its spring-damper, the authors'
    // rule, which judges the 3 s closing (the same case as `5s_authors`); each wrist model
    // (`5s_authors_compliant` is the coupled model's: it was the default when the case was named,
    // and BENCHMARKS.md's figures go by that name).
    let settings = TrialSettings {
        criteria: vec![SuccessCriterion::Authors],
        wrist: Some(WristMode::Compliant),
        ..TrialSettings::default()
    };
    for (model, name) in
        [("coupled", "5s_authors_compliant"), ("admittance", "5s_authors_admittance")]
    {
        let hand = with_wrist_model(&hand, model);
        let prepared = RapierEngine.prepare(&object, &hand, &settings).expect("scene");
        let result = RapierEngine.run(&prepared.scene, &pose);
        assert!(result.criteria[0].success(), "{model}: the hand must hold: {result:?}");
        assert!(result.palm_motion.is_some(), "{model}: the palm must be free: {result:?}");
        group.bench_function(name, |b| b.iter(|| RapierEngine.run(&prepared.scene, &pose)));
    }
    group.finish();
}

/// `hand` with its compliant wrist simulated by `model` (the hand file's `[simulation.wrist]
/// model`).
fn with_wrist_model(hand: &boxgrasp::hand::HandModel, model: &str) -> boxgrasp::hand::HandModel {
    let doc: toml::Table = toml::from_str(boxgrasp_sim::SOFTHAND_TOML).expect("shipped table");
    let mut table = doc["simulation"].as_table().expect("a table").clone();
    let wrist = table.get_mut("wrist").and_then(|w| w.as_table_mut()).expect("wrist table");
    wrist.insert("model".into(), toml::Value::String(model.into()));
    let text = toml::to_string(&table).expect("toml");
    let mut hand = hand.clone();
    hand.simulation = Some(boxgrasp::hand::SimulationTable::from_toml(&text).expect("table"));
    hand
}

criterion_group!(benches, trial);
criterion_main!(benches);
