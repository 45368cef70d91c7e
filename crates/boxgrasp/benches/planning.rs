//! Collision-check rates and whole-plan time (issue 4's numbers, recorded in BENCHMARKS.md):
//! poses checked per second against the PaCMan kettle (8041 points) and a 100,000-point surface
//! sample of it, and `plan` on the 100,000 points (decomposition included, 200 poses).
//!
//! `cargo bench -p boxgrasp --bench planning`. Needs `../shared/data` beside the workspace.

use std::hint::black_box;
use std::path::PathBuf;

use boxgrasp::hand::{HandModel, load_hand};
use boxgrasp::input::{self, LoadOptions, Object, UpAxis, Units};
use boxgrasp::math::Pose;
use boxgrasp::planning::{self, CollisionChecker, PlanParams, align_hand, varied_pose};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn data_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"))
}

fn kettle(sample_points: Option<usize>) -> Option<Object> {
    let path = data_dir().join("formats/kettle_binary_le.ply");
    if !path.exists() {
        eprintln!("skipped: {} not found", path.display());
        return None;
    }
    let options = LoadOptions {
        units: Some(Units::Millimetres),
        up: UpAxis::Auto,
        sample_points,
        seed: 0,
    };
    Some(input::load(path.to_str()?, &options).expect("the kettle loads").object)
}

/// Candidate poses as the planner makes them: aligned to the decomposition's first boxes, x_t
/// across the whole box, alpha_t in +-40 degrees. A mix of colliding and free poses.
fn candidate_poses(object: &Object, count: usize) -> Vec<Pose> {
    let mut d = boxgrasp::decomposition::decompose(&object.points, &Default::default()).unwrap();
    boxgrasp::decomposition::order_boxes(
        &mut d,
        Default::default(),
        object.center(),
        object.up,
    );
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let leaves = &d.leaves[..d.leaves.len().min(5)];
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

fn bench_checks(c: &mut Criterion, name: &str, object: &Object, hand: &HandModel) {
    let checker = CollisionChecker::for_object(object, hand);
    let mixed = candidate_poses(object, 1000);
    let free: Vec<Pose> = mixed.iter().copied().filter(|p| checker.check(p).is_none()).collect();
    eprintln!("{name}: {} points, {} of {} candidate poses free", object.points.len(), free.len(), mixed.len());
    let mut group = c.benchmark_group(format!("collision/{name}"));
    group.throughput(Throughput::Elements(mixed.len() as u64));
    group.bench_function("candidate poses", |b| {
        b.iter(|| mixed.iter().filter(|p| checker.check(black_box(p)).is_none()).count())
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
    let Some(small) = kettle(None) else { return };
    bench_checks(c, "kettle-8041", &small, &hand);
    let Some(large) = kettle(Some(100_000)) else { return };
    bench_checks(c, "kettle-100k", &large, &hand);

    let params = PlanParams::default();
    let plan = planning::plan(&large, &hand, &params).unwrap();
    eprintln!(
        "plan on 100k points: {} boxes, {} poses, rejections {:?}",
        plan.decomposition.leaves.len(),
        plan.grasps.len(),
        plan.rejections
    );
    let mut group = c.benchmark_group("plan");
    group.sample_size(20);
    group.bench_function("kettle-100k default", |b| {
        b.iter(|| planning::plan(black_box(&large), &hand, &params).unwrap())
    });
    group.bench_function("kettle-100k index only", |b| {
        b.iter(|| CollisionChecker::for_object(black_box(&large), &hand))
    });
    group.finish();
}

criterion_group!(planning_benches, benches);
criterion_main!(planning_benches);
