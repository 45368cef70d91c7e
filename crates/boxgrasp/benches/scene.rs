//! Issue 12's numbers: a depth frame to grasps of the nearest object (crop, voxel downsampling,
//! support plane, outlier removal, clusters, seen space, decomposition, 200 poses with the
//! unseen-space check), on rendered frames of the built-in pot standing on a table with sensor
//! noise, at 640 x 480 and 320 x 240: alone (the frame, `one_object`), and beside a
//! clutter box before a wall (`cluttered`: the wall alone is most of the points).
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

fn frame(width: usize, height: usize, clutter: bool) -> RenderedScene {
    render_scene(&SceneSpec {
        object: builtin("pot").expect("a built-in"),
        eye: eye_around_table(3, 8, 0.75, 0.45),
        camera: Camera::kinect(width, height),
        sensor_faults: true,
        clutter,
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
    for ((width, height), clutter) in [(640, 480), (320, 240)]
        .into_iter()
        .flat_map(|size| [false, true].map(|clutter| (size, clutter)))
    {
        let rendered = frame(width, height, clutter);
        // What is timed must be right: the pot's poses, in seen space, near the pot. Alone, the
        // camera sees nothing behind the pot (no return), so fewer poses stay in seen space.
        let plan = grasps(&rendered, &hand);
        let least = if clutter { 100 } else { 40 };
        assert!(plan.grasps.len() >= least, "{width}x{height}: {} poses", plan.grasps.len());
        for g in &plan.grasps {
            assert!(
                g.object_from_hand.translation.truncate().length() < 0.25,
                "a pose far from the pot"
            );
        }
        let name = if clutter { "cluttered" } else { "one_object" };
        group.bench_function(format!("frame_to_grasps_{width}x{height}_{name}"), |b| {
            b.iter(|| grasps(black_box(&rendered), &hand))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
