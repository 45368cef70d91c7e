//! Issue 12's numbers: a depth frame to grasps of the nearest object (crop, voxel downsampling,
//! support plane, outlier removal, clusters, seen space, decomposition, 200 poses with the
//! unseen-space check), on a rendered frame of the built-in pot standing on a table beside a
//! clutter box before a wall, with sensor noise, at 640 x 480 and 320 x 240.
//!
//! `cargo bench -p boxgrasp --bench scene`.

use std::hint::black_box;

use boxgrasp::hand::load_hand;
use boxgrasp::input::builtin;
use boxgrasp::perception::synthetic::{
    Camera, RenderedScene, SceneSpec, eye_around_table, render_scene,
};
use boxgrasp::perception::{ObjectChoice, OneSided, SceneParams, analyse_scene};
use boxgrasp::planning::{Plan, PlanParams};
use criterion::{Criterion, criterion_group, criterion_main};

fn frame(width: usize, height: usize) -> RenderedScene {
    render_scene(&SceneSpec {
        object: builtin("pot").expect("a built-in"),
        eye: eye_around_table(3, 8, 0.75, 0.45),
        camera: Camera::kinect(width, height),
        sensor_faults: true,
        clutter: true,
        seed: 0,
    })
}

fn grasps(rendered: &RenderedScene, hand: &boxgrasp::hand::HandModel) -> Plan {
    let scene = analyse_scene(&rendered.cloud, &SceneParams::default()).expect("a scene");
    let id = scene.choose(ObjectChoice::Nearest).expect("an object")[0];
    scene.plan(id, hand, &PlanParams::default(), OneSided::AsSeen, false).expect("a plan").1
}

fn bench(c: &mut Criterion) {
    let hand = load_hand("softhand-paper").expect("a built-in hand");
    let mut group = c.benchmark_group("scene");
    group.sample_size(20);
    for (width, height) in [(640, 480), (320, 240)] {
        let rendered = frame(width, height);
        // What is timed must be right: the pot's poses, in seen space, near the pot.
        let plan = grasps(&rendered, &hand);
        assert!(plan.grasps.len() >= 100, "{width}x{height}: {} poses", plan.grasps.len());
        for g in &plan.grasps {
            assert!(
                g.object_from_hand.translation.truncate().length() < 0.25,
                "a pose far from the pot"
            );
        }
        group.bench_function(format!("frame_to_grasps_{width}x{height}"), |b| {
            b.iter(|| grasps(black_box(&rendered), &hand))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
