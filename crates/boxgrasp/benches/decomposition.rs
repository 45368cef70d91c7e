//! Criterion benchmarks of issue 3: the whole decomposition of the PaCMan kettle (its 8041
//! vertices), of 100k and 1M surface samples of its mesh, and the min-volume root box of 100k
//! points, and the resting pose (`--up auto`) of 100k and 1M points. Run: `cargo bench -p boxgrasp --bench decomposition -- --warm-up-time 1
//! --measurement-time 3`.

#[path = "../tests/support/pacman.rs"]
mod pacman;

use std::hint::black_box;

use boxgrasp::decomposition::{DecomposeParams, decompose};
use boxgrasp::geometry::{min_volume_box, pca_box};
use boxgrasp::input::resting_pose::resting_pose;
use criterion::{Criterion, criterion_group, criterion_main};

fn kettle() -> Option<pacman::Mesh> {
    let (_, path) = pacman::laser_objects().into_iter().find(|(n, _)| n == "kettle")?;
    Some(pacman::read_scan(&path))
}

/// Checked once before timing, so that a fast wrong answer is not recorded: the leaves share
/// out every point once, each inside its leaf's box, and the root box holds them all.
fn check_decomposition(name: &str, points: &[boxgrasp::math::Vec3], params: &DecomposeParams) {
    let d = decompose(points, params).unwrap();
    let mut seen = vec![false; points.len()];
    for leaf in &d.leaves {
        for &i in &leaf.point_indices {
            assert!(!std::mem::replace(&mut seen[i as usize], true), "{name}: point {i} twice");
            assert!(leaf.oriented_box.contains(points[i as usize], 1e-9), "{name}: outside");
        }
    }
    assert!(seen.iter().all(|s| *s), "{name}: a point in no leaf");
    assert!(points.iter().all(|p| d.root.contains(*p, 1e-9)), "{name}: outside the root");
}

fn benches(c: &mut Criterion) {
    let Some(mesh) = kettle() else { return };
    let settings =
        [("min-volume", DecomposeParams::default()), ("paper", DecomposeParams::paper())];
    let mut group = c.benchmark_group("decompose");
    group.sample_size(10);
    let clouds = [
        ("kettle-8041", mesh.vertices.clone()),
        ("kettle-100k", pacman::surface_sample(&mesh, 100_000, 1)),
        ("kettle-1M", pacman::surface_sample(&mesh, 1_000_000, 1)),
    ];
    for (name, points) in &clouds {
        for (label, params) in &settings {
            check_decomposition(name, points, params);
            group.bench_function(format!("{name}/{label}"), |b| {
                b.iter(|| decompose(black_box(points), params).unwrap())
            });
        }
    }
    group.finish();
    let mut group = c.benchmark_group("root-box");
    group.sample_size(20);
    let points = &clouds[1].1;
    let (tight, pca) = (min_volume_box(points).unwrap(), pca_box(points).unwrap());
    assert!(points.iter().all(|p| tight.contains(*p, 1e-9) && pca.contains(*p, 1e-9)));
    assert!(tight.volume() <= pca.volume(), "the min-volume box is no larger than PCA's");
    group
        .bench_function("kettle-100k/min-volume", |b| b.iter(|| min_volume_box(black_box(points))));
    group.bench_function("kettle-100k/pca", |b| b.iter(|| pca_box(black_box(points))));
    group.finish();
    // `--up auto` on a point cloud (no mesh: the centre of mass is the points' mean).
    let mut group = c.benchmark_group("resting-pose");
    group.sample_size(10);
    for (name, points) in &clouds[1..] {
        group.bench_function(*name, |b| b.iter(|| resting_pose(black_box(points), None).unwrap()));
    }
    group.finish();
}

criterion_group!(decomposition, benches);
criterion_main!(decomposition);
