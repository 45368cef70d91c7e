//! Issue 12: what growing one-sided boxes does to the grasps. Every built-in object is rendered
//! from 8 cameras (as `boxgrasp make-scene` does); the nearest cluster is planned on with its
//! boxes as seen and grown away from the camera; the first poses of each plan are tried in the
//! physics trial on the object's true, whole mesh (authors' rule). Slow (about 800 trials):
//! `cargo test -p boxgrasp-sim --release --test all -- scene_trials:: --ignored --nocapture`.

use boxgrasp::hand::load_hand;
use boxgrasp::input::{LoadOptions, Object, Units, UpAxis, builtin};
use boxgrasp::math::Vec3;
use boxgrasp::perception::synthetic::{Camera, SceneSpec, eye_around_table, render_scene};
use boxgrasp::perception::{ObjectChoice, OneSided, SceneParams, analyse_scene};
use boxgrasp::planning::PlanParams;
use boxgrasp::simulation::{Outcome, SuccessCriterion, TrialSettings};
use boxgrasp_sim::{TrialBatch, simulate};

const POSES_PER_PLAN: usize = 10;

#[test]
#[ignore = "about 800 physics trials; run with --ignored"]
fn grown_boxes_against_boxes_as_seen_in_the_physics_trial() {
    let hand = load_hand("softhand-paper").unwrap();
    let settings =
        TrialSettings { criteria: vec![SuccessCriterion::Authors], ..TrialSettings::default() };
    let mut totals = [(0usize, 0usize, 0usize); 2]; // (kept poses, tried, successes)
    for (name, _) in boxgrasp::input::BUILTINS {
        for view in 0..8 {
            let rendered = render_scene(&SceneSpec {
                object: builtin(name).unwrap(),
                eye: eye_around_table(view, 8, 0.75, 0.45),
                camera: Camera::kinect(320, 240),
                sensor_faults: true,
                clutter: true,
                seed: view as u64,
            });
            let mesh = &rendered.object;
            let options = LoadOptions {
                units: Some(Units::Metres),
                up: UpAxis::Given(Vec3::Z),
                ..LoadOptions::default()
            };
            let truth: Object = Object::from_mesh(
                mesh.vertices.iter().map(|v| v.to_array()),
                mesh.triangles.clone(),
                &options,
            )
            .unwrap()
            .object;
            let scene = analyse_scene(&rendered.cloud, &SceneParams::default()).unwrap();
            let id = scene.choose(ObjectChoice::Nearest).unwrap()[0];
            for (k, one_sided) in [OneSided::AsSeen, OneSided::Extend].into_iter().enumerate() {
                let (_, plan) =
                    scene.plan(id, &hand, &PlanParams::default(), one_sided, false).unwrap();
                // The world is the cloud's frame here, and the true object stands in it.
                let poses: Vec<_> =
                    plan.grasps.iter().take(POSES_PER_PLAN).map(|g| g.object_from_hand).collect();
                let results = simulate(&truth, &hand, &poses, &settings, &TrialBatch::default())
                    .unwrap()
                    .results;
                let successes =
                    results.iter().filter(|r| r.criteria[0].outcome == Outcome::Success).count();
                totals[k].0 += plan.grasps.len();
                totals[k].1 += poses.len();
                totals[k].2 += successes;
            }
        }
    }
    for (label, (kept, tried, successes)) in ["as seen", "grown"].iter().zip(totals) {
        eprintln!(
            "{label}: {kept} poses kept in 40 scenes; {successes} of the {tried} tried hold ({:.1}%)",
            100.0 * successes as f64 / tried.max(1) as f64
        );
    }
    assert!(totals.iter().all(|t| t.1 > 0));
}
