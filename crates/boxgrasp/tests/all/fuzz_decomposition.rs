//! Seeded fuzzing of the decomposition on arbitrary finite clouds (issue 15 part 4), on stable
//! Rust: every case makes a cloud from its seed (empty, one point, duplicates, collinear,
//! coplanar, exact grids with ties, axis-aligned or turned, clusters, outliers, scales from 1e-9
//! to 1e9 and offsets up to 1e9, up to 30 000 points so the parallel paths run) and random
//! parameters, and the decomposition must not panic, must give finite boxes, and must put every
//! point in exactly one leaf whose box holds it (`check_decomposition`); the min-volume and PCA
//! fits of the same cloud must hold every point too.
//!
//! The default run takes a few seconds; the long run is
//! `FUZZ_SECONDS=600 cargo test -p boxgrasp --release --test all -- fuzz_decomposition:: --ignored --nocapture`
//! (BENCHMARKS.md records it). `FUZZ_SEED=i` runs case `i` alone.

use crate::support::fuzz_budget;

use boxgrasp::decomposition::{
    CutCost, DecomposeParams, Fit, SplitCriterion, check_decomposition, decompose,
};
use boxgrasp::geometry::{OrientedBox, min_volume_box, pca_box};
use boxgrasp::math::{Quat, Real, Vec3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn u(rng: &mut ChaCha8Rng) -> Real {
    rng.random_range(-1.0..1.0)
}

/// A cloud of `n` points of one of several hostile kinds, in a unit-ish frame.
fn raw_cloud(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vec3> {
    let kind = rng.random_range(0..9);
    let mut points: Vec<Vec3> = match kind {
        // Uniform in a box of random proportions (thin and flat ones included).
        0 => {
            let size =
                Vec3::new(1.0, rng.random_range(0.0..1.0), 10f64.powf(rng.random_range(-9.0..0.0)));
            (0..n).map(|_| Vec3::new(u(rng), u(rng), u(rng)) * size).collect()
        }
        // An exact integer grid: many exact ties in every coordinate.
        1 => {
            let side = rng.random_range(1..12);
            (0..n)
                .map(|_| {
                    let c = |rng: &mut ChaCha8Rng| rng.random_range(0..side) as Real;
                    Vec3::new(c(rng), c(rng), c(rng))
                })
                .collect()
        }
        // All the same point.
        2 => vec![Vec3::new(u(rng), u(rng), u(rng)); n],
        // Collinear.
        3 => {
            let d = Vec3::new(u(rng), u(rng), u(rng));
            (0..n).map(|_| d * rng.random_range(-1.0..1.0)).collect()
        }
        // Coplanar (z = 0 exactly, or a tilted plane).
        4 => (0..n).map(|_| Vec3::new(u(rng), u(rng), 0.0)).collect(),
        // A box surface (exact faces).
        5 => (0..n)
            .map(|_| {
                let mut p = Vec3::new(u(rng), u(rng), u(rng));
                let axis = rng.random_range(0..3);
                p[axis] = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                p
            })
            .collect(),
        // Clusters far apart, some of one point.
        6 => {
            let centers: Vec<Vec3> = (0..rng.random_range(1..6))
                .map(|_| Vec3::new(u(rng), u(rng), u(rng)) * 10.0)
                .collect();
            (0..n)
                .map(|i| {
                    let spread = if i % 3 == 0 { 0.0 } else { 0.1 };
                    centers[i % centers.len()] + Vec3::new(u(rng), u(rng), u(rng)) * spread
                })
                .collect()
        }
        // A dense blob with a few far outliers.
        7 => (0..n)
            .map(|i| {
                let far = if i % 97 == 0 { 1e4 } else { 1.0 };
                Vec3::new(u(rng), u(rng), u(rng)) * far
            })
            .collect(),
        // A few distinct points repeated many times (a point cloud with duplicates).
        _ => {
            let distinct: Vec<Vec3> =
                (0..rng.random_range(1..8)).map(|_| Vec3::new(u(rng), u(rng), u(rng))).collect();
            (0..n).map(|i| distinct[i % distinct.len()]).collect()
        }
    };
    if !points.is_empty() && rng.random_bool(0.3) {
        // Some exact duplicates of other points.
        for _ in 0..rng.random_range(0..points.len().min(50) + 1) {
            let (a, b) = (rng.random_range(0..points.len()), rng.random_range(0..points.len()));
            points[a] = points[b];
        }
    }
    points
}

/// A cloud for case `seed`: a hostile kind, scaled, maybe turned, maybe far from the origin.
fn cloud(rng: &mut ChaCha8Rng) -> Vec<Vec3> {
    let n = match rng.random_range(0..10) {
        0 => rng.random_range(0..5),
        1..=6 => rng.random_range(5..400),
        7 | 8 => rng.random_range(400..5000),
        _ => rng.random_range(20_000..30_000),
    };
    let raw = raw_cloud(rng, n);
    let scale = 10f64.powf(rng.random_range(-9.0..9.0));
    let turn = if rng.random_bool(0.5) {
        Quat::IDENTITY
    } else {
        let q = Quat::from_xyzw(u(rng), u(rng), u(rng), u(rng));
        if q.length() > 1e-3 { q.normalize() } else { Quat::IDENTITY }
    };
    let offset = match rng.random_range(0..4) {
        0 => Vec3::ZERO,
        1 => Vec3::splat(1e6 * scale),
        _ => {
            Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0)
                * 10f64.powf(rng.random_range(-9.0..9.0))
        }
    };
    raw.iter().map(|p| turn * (*p * scale) + offset).collect()
}

fn params(rng: &mut ChaCha8Rng) -> DecomposeParams {
    DecomposeParams {
        fit: if rng.random_bool(0.5) { Fit::MinVolume } else { Fit::Pca },
        criterion: if rng.random_bool(0.5) { SplitCriterion::Volume } else { SplitCriterion::Area },
        threshold: match rng.random_range(0..4) {
            0 => 1.0,
            1 => f64::MIN_POSITIVE,
            _ => rng.random_range(0.05..1.0),
        },
        min_points: rng.random_range(0..8),
        min_volume_m3: match rng.random_range(0..3) {
            0 => 0.0,
            _ => 10f64.powf(rng.random_range(-30.0..0.0)),
        },
        max_depth: if rng.random_bool(0.3) { Some(rng.random_range(0..6)) } else { None },
        cut_cost: if rng.random_bool(0.5) { CutCost::Relative } else { CutCost::Absolute },
    }
}

/// The containment tolerance: relative to the cloud's size and its distance from the origin.
fn tolerance(points: &[Vec3]) -> Real {
    let b = OrientedBox::axis_aligned(points).unwrap();
    1e-9 * b.half_extents.length() + 1e-14 * b.center().abs().max_element() + Real::MIN_POSITIVE
}

fn assert_fit_holds(name: &str, fitted: Option<OrientedBox>, points: &[Vec3], tol: Real) {
    let b = fitted.unwrap_or_else(|| panic!("{name}: no box for {} points", points.len()));
    assert!(b.half_extents.is_finite() && b.center().is_finite(), "{name}: {b:?}");
    assert!(b.volume().is_finite() && b.volume() >= 0.0, "{name}: volume {}", b.volume());
    if let Some(i) = points.iter().position(|p| !b.contains(*p, tol)) {
        panic!("{name}: point {i} {:?} outside {b:?}", points[i]);
    }
}

fn one_case(seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points = cloud(&mut rng);
    let params = params(&mut rng);
    assert!(points.iter().all(|p| p.is_finite()), "case {seed}: the generator made a NaN");
    let result = decompose(&points, &params);
    if points.is_empty() {
        assert!(result.is_err(), "no points must be an error");
        return;
    }
    let d = result.unwrap_or_else(|e| panic!("case {seed}: {params:?}: {e}"));
    let tol = tolerance(&points);
    if let Err(e) = check_decomposition(&points, &d, tol) {
        panic!("case {seed} ({} points, {params:?}): {e}", points.len());
    }
    assert!(!d.leaves.is_empty());
    assert_fit_holds("root", Some(d.root), &points, tol);
    for leaf in &d.leaves {
        assert!(leaf.oriented_box.volume().is_finite(), "case {seed}: leaf {}", leaf.node_id);
    }
    // The fits on their own, on the whole cloud (the decomposition fits only one of them).
    assert_fit_holds("min-volume", min_volume_box(&points), &points, tol);
    assert_fit_holds("pca", pca_box(&points), &points, tol);
}

#[test]
fn decomposition_of_seeded_hostile_clouds_holds_every_point() {
    fuzz_budget::run_cases("decomposition", 80, false, one_case);
}

/// The 10-minute run (`FUZZ_SECONDS` to change it).
#[test]
#[ignore]
fn decomposition_of_seeded_hostile_clouds_long_run() {
    fuzz_budget::run_cases("decomposition", 0, true, one_case);
}
