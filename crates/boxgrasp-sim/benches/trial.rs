//! CPU time of one trial of the full hand: 3 s closing + 2 s of one criterion (5 s simulated),
//! on a closed cylinder the hand holds (every contact active to the end).

use boxgrasp::math::{Mat3, Pose, Vec3};
use boxgrasp::simulation::{Criterion, PhysicsEngine, TrialSettings};
use boxgrasp_sim::RapierEngine;
use boxgrasp_sim::fixtures::{closed_cylinder, object_from_mesh};
use criterion::{Criterion as Bench, criterion_group, criterion_main};

fn trial(c: &mut Bench) {
    let (radius, height) = (0.02, 0.10);
    let object = object_from_mesh("cylinder", closed_cylinder(radius, height, 24));
    let hand = boxgrasp::hand::load_hand("softhand-paper").expect("preset");
    let rotation = Mat3::from_cols(-Vec3::Z, -Vec3::X, Vec3::Y);
    let pose =
        Pose::from_axes(rotation, Vec3::new(0.0, -0.02 - height / 2.0, radius + 0.01)).inverse();
    let mut group = c.benchmark_group("trial");
    group.sample_size(10);
    for criterion in Criterion::ALL {
        let settings = TrialSettings { criteria: vec![criterion], object_mass_kg: None };
        let prepared = RapierEngine.prepare(&object, &hand, &settings).expect("scene");
        group.bench_function(format!("5s_{}", criterion.name()), |b| {
            b.iter(|| RapierEngine.run(&prepared.scene, &pose))
        });
    }
    group.finish();
}

criterion_group!(benches, trial);
criterion_main!(benches);
