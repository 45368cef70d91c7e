//! Collision-check rates and whole-plan time (issue 4's numbers, recorded in BENCHMARKS.md):
//! poses checked per second against the PaCMan kettle (8041 points) and a 100,000-point surface
//! sample of it, and `plan` on the 100,000 points (decomposition included, 200 poses).
//!
//! `cargo bench -p boxgrasp --bench planning`. Needs `../shared/data` beside the workspace
//! (or `BOXGRASP_DATA=/path/to/shared/data`; see tests/support/shared_data.rs).

use std::hint::black_box;

use boxgrasp::decomposition::{Decomposition, decompose, order_boxes};
use boxgrasp::hand::{HandModel, load_hand};
use boxgrasp::input::{self, LoadOptions, Object, Units, UpAxis};
use boxgrasp::math::Pose;
use boxgrasp::planning::{self, CollisionChecker, PlanParams, align_hand, varied_pose};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[path = "../tests/support/shared_data.rs"]
mod shared_data;

fn kettle(sample_points: Option<usize>) -> Option<Object> {
    let path = shared_data::shared_data("formats/kettle_binary_le.ply")?;
    let options = LoadOptions {
        units: Some(Units::Millimetres),
        up: UpAxis::Auto,
        sample_points,
        ..LoadOptions::default()
    };
    Some(input::load(path.to_str()?, &options).expect("the kettle loads").object)
}

/// Candidate poses as the planner makes them: aligned to the first boxes of `decomposition`,
/// x_t across the whole box, alpha_t in +-40 degrees. A mix of colliding and free poses.
fn candidate_poses(object: &Object, decomposition: &Decomposition, count: usize) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let leaves = &decomposition.leaves[..decomposition.leaves.len().min(5)];
    (0..count)
        .map(|i| {
            let leaf = &leaves[i % leaves.len()];
            let a = align_hand(&leaf.oriented_box, object.up, object.center(), 0.005);
            let x = rng.random_range(-a.half_length_m..=a.half_length_m);
            let alpha = rng.random_range(-40f64.to_radians()..=40f64.to_radians());
            varied_pose(&a.object_from_hand, x, alpha)
        })
        .collect()
}

fn bench_checks(c: &mut Criterion, name: &str, object: &Object, hand: &HandModel, poses: &[Pose]) {
    let checker = CollisionChecker::for_object(object, hand);
    // Right before fast: every 10th pose against the brute-force check, once, before timing.
    for pose in poses.iter().step_by(10) {
        let slow = planning::brute_force_check(
            &object.points,
            object.up,
            object.support_height_m,
            hand,
            pose,
        );
        assert_eq!(checker.check(pose), slow, "{name}: the checker disagrees with brute force");
    }
    let free: Vec<Pose> = poses.iter().copied().filter(|p| checker.check(p).is_none()).collect();
    assert!(!free.is_empty() && free.len() < poses.len(), "{name}: free and colliding poses");
    eprintln!(
        "{name}: {} points, {} of {} candidate poses free",
        object.points.len(),
        free.len(),
        poses.len()
    );
    let mut group = c.benchmark_group(format!("collision/{name}"));
    group.throughput(Throughput::Elements(poses.len() as u64));
    group.bench_function("candidate poses", |b| {
        b.iter(|| poses.iter().filter(|p| checker.check(black_box(p)).is_none()).count())
    });
    if !free.is_empty() {
        group.throughput(Throughput::Elements(free.len() as u64));
        group.bench_function("free poses only", |b| {
            b.iter(|| free.iter().filter(|p| checker.check(black_box(p)).is_none()).count())
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams::default();
    let Some(small) = kettle(None) else { return };
    let Some(large) = kettle(Some(100_000)) else { return };
    // The same kettle surface: poses from the 8041-point decomposition suit both clouds.
    let mut boxes = decompose(&small.points, &params.decompose).unwrap();
    order_boxes(&mut boxes, params.order, small.center(), small.up);
    let poses = candidate_poses(&small, &boxes, 2000);
    bench_checks(c, "kettle-8041", &small, &hand, &poses);
    bench_checks(c, "kettle-100k", &large, &hand, &poses);

    let large_boxes = decompose(&large.points, &params.decompose).unwrap();
    let plan =
        planning::plan_on_decomposition(&large, &hand, &params, large_boxes.clone()).unwrap();
    let checks: usize = plan.box_reports.iter().map(|r| r.sweep_checks + r.tries).sum();
    // Kept poses are collision-free by the slow check too.
    for g in &plan.grasps {
        let verdict = planning::brute_force_check(
            &large.points,
            large.up,
            large.support_height_m,
            &hand,
            &g.object_from_hand,
        );
        assert_eq!(verdict, None, "a kept pose collides");
    }
    assert!(!plan.grasps.is_empty(), "the plan keeps poses");
    eprintln!(
        "plan on 100k points: {} boxes, {} poses from {checks} checks, rejections {:?}",
        plan.decomposition.leaves.len(),
        plan.grasps.len(),
        plan.rejections
    );
    let mut group = c.benchmark_group("plan/kettle-100k");
    group.sample_size(10);
    group.bench_function("index", |b| {
        b.iter(|| CollisionChecker::for_object(black_box(&large), &hand))
    });
    group.bench_function("after decomposition", |b| {
        b.iter(|| {
            planning::plan_on_decomposition(black_box(&large), &hand, &params, large_boxes.clone())
                .unwrap()
        })
    });
    group.bench_function("whole plan", |b| {
        b.iter(|| planning::plan(black_box(&large), &hand, &params).unwrap())
    });
    group.finish();
}

criterion_group!(planning_benches, benches);
criterion_main!(planning_benches);
