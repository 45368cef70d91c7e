//! Box fits and their 2D building blocks: invariants on random clouds (proptest), degenerate
//! input, and the real PaCMan scans.

use crate::support;

use boxgrasp::geometry::{
    OrientedBox, check_convex_hull_2d, convex_hull_2d, min_area_rectangle,
    min_area_rectangle_brute_force, min_volume_box, min_volume_box_with, pca_box,
};
use boxgrasp::math::{Quat, Real, Vec2, Vec3};
use boxgrasp::perception::sensor_cluster_search;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use support::{exhaustive, pacman};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, rng_seed: RngSeed::Fixed(0x5eed), ..ProptestConfig::default() }
}

/// A tolerance relative to the size of the cloud.
fn tolerance(points: &[Vec3]) -> Real {
    let b = OrientedBox::axis_aligned(points).unwrap();
    1e-9 * (1.0 + b.half_extents.length()) + 1e-15 * b.center().abs().max_element()
}

fn assert_valid_box(b: &OrientedBox, points: &[Vec3]) {
    assert!(b.half_extents.is_finite() && b.center().is_finite(), "{b:?}");
    let h = b.half_extents;
    assert!(h.x >= h.y && h.y >= h.z && h.z >= 0.0, "axes not sorted: {h}");
    let r = b.world_from_box.rotation_matrix();
    assert!((r.determinant() - 1.0).abs() < 1e-9, "not right-handed");
    let tol = tolerance(points);
    for p in points {
        assert!(b.contains(*p, tol), "{p} outside {b:?}");
    }
}

/// Random clouds: a general blob, a flat one, a thin one, with duplicates and a far offset.
fn cloud() -> impl Strategy<Value = Vec<Vec3>> {
    let point = (-100i32..100, -100i32..100, -100i32..100);
    (
        prop::collection::vec(point, 1..80),
        0usize..4,
        prop_oneof![Just(0.0), Just(1e6)],
        -3.0f64..3.0,
    )
        .prop_map(|(raw, shape, offset, angle)| {
            let rotation = Quat::from_euler(glam::EulerRot::XYZ, angle, 0.5 * angle, -angle);
            raw.into_iter()
                .map(|(x, y, z)| {
                    let p = match shape {
                        0 => Vec3::new(x as f64, y as f64, z as f64),
                        1 => Vec3::new(x as f64, y as f64, 0.0),
                        2 => Vec3::new(x as f64, 0.5 * x as f64, 0.0),
                        _ => Vec3::new((x % 3) as f64, y as f64, z as f64) * 0.5,
                    };
                    rotation * (p * 1e-3) + Vec3::splat(offset)
                })
                .collect()
        })
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn hull_2d_is_convex_and_holds_every_point(raw in prop::collection::vec((-20i32..20, -20i32..20), 0..60)) {
        // Integer grids make duplicates and collinear triples common.
        let points: Vec<Vec2> = raw.iter().map(|&(x, y)| Vec2::new(x as f64 * 0.1 + 1e6, y as f64 * 0.1)).collect();
        let hull = convex_hull_2d(&points);
        prop_assert!(check_convex_hull_2d(&hull, &points));
    }

    #[test]
    fn calipers_match_the_brute_force_rectangle(raw in prop::collection::vec((-50i32..50, -50i32..50), 1..60), angle in 0.0f64..3.2) {
        let rotation = Vec2::from_angle(angle);
        let points: Vec<Vec2> = raw.iter().map(|&(x, y)| rotation.rotate(Vec2::new(x as f64, y as f64))).collect();
        let hull = convex_hull_2d(&points);
        let rect = min_area_rectangle(&hull).unwrap();
        let slow = min_area_rectangle_brute_force(&hull).unwrap();
        prop_assert!((rect.area() - slow).abs() <= 1e-9 * (1.0 + slow), "{} vs {}", rect.area(), slow);
        for p in &points {
            prop_assert!(rect.contains(*p, 1e-9 * 100.0));
        }
    }

    #[test]
    fn calipers_match_the_brute_force_rectangle_with_near_duplicate_vertices(raw in prop::collection::vec((-50i32..50, -50i32..50), 3..40), angle in 0.0f64..3.2, shift in 0usize..3) {
        // Every hull vertex twice, the copy one ulp away: what projecting a CAD model's hull
        // along one of its edges gives (issue 15). The exact 2D hull keeps many of the copies.
        let rotation = Vec2::from_angle(angle);
        let corners = convex_hull_2d(&raw.iter().map(|&(x, y)| rotation.rotate(Vec2::new(x as f64, y as f64) * 0.01)).collect::<Vec<_>>());
        let mut points = corners.clone();
        points.extend(corners.iter().map(|c| match shift {
            0 => Vec2::new(c.x.next_up(), c.y),
            1 => Vec2::new(c.x, c.y.next_down()),
            _ => Vec2::new(c.x.next_down(), c.y.next_up()),
        }));
        let hull = convex_hull_2d(&points);
        let rect = min_area_rectangle(&hull).unwrap();
        let slow = min_area_rectangle_brute_force(&hull).unwrap();
        prop_assert!((rect.area() - slow).abs() <= 1e-9 * (1.0 + slow), "{} vs {} on {} vertices", rect.area(), slow, hull.len());
        for p in &points {
            prop_assert!(rect.contains(*p, 1e-12));
        }
    }
}

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn min_volume_is_valid_and_never_larger_than_pca_or_aabb(points in cloud()) {
        let tight = min_volume_box(&points).unwrap();
        let pca = pca_box(&points).unwrap();
        let aabb = OrientedBox::axis_aligned(&points).unwrap();
        assert_valid_box(&tight, &points);
        assert_valid_box(&pca, &points);
        prop_assert!(tight.volume() <= pca.volume() && tight.volume() <= aabb.volume());
        // The scene clusters' search (spread directions joined to the coarse search) too.
        let sensor = min_volume_box_with(&points, &sensor_cluster_search()).unwrap();
        assert_valid_box(&sensor, &points);
        prop_assert!(sensor.volume() <= pca.volume() && sensor.volume() <= aabb.volume());
    }
}

/// Small noisy one-sided patches, as the nodes of a scene cluster's decomposition are: the
/// sensor search polishes once, from the best of the facet normals and the spread directions,
/// where the default polishes from that box and the best three spread ones. On these 40 it came out 0.17% above
/// the exhaustive search on average and 3.0% at worst (the default: within 0.02% on every one).
#[test]
fn sensor_search_on_small_noisy_patches_is_near_the_exhaustive_box() {
    use rand::{RngExt, SeedableRng};
    let (mut worst, mut sum, mut small_hulls) = (0.0f64, 0.0, 0);
    for seed in 0..40u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        // A quarter of a cylinder's wall (5-8 cm radius) seen from one side, 1.5 mm noise.
        let (radius, height) = (rng.random_range(0.05..0.08), rng.random_range(0.03..0.12));
        let turn = Quat::from_euler(
            glam::EulerRot::XYZ,
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
        );
        let n = rng.random_range(40..300);
        let points: Vec<Vec3> = (0..n)
            .map(|_| {
                let a: f64 = rng.random_range(0.0..std::f64::consts::FRAC_PI_2);
                let r = radius + rng.random_range(-0.0015..0.0015);
                turn * Vec3::new(r * a.cos(), r * a.sin(), rng.random_range(0.0..height))
            })
            .collect();
        if boxgrasp::geometry::convex_hull(&points).is_some_and(|h| h.vertices.len() < 64) {
            small_hulls += 1;
        }
        let sensor = min_volume_box_with(&points, &sensor_cluster_search()).unwrap();
        assert_valid_box(&sensor, &points);
        let best = exhaustive::exhaustive_min_volume(&points, 400);
        worst = worst.max(sensor.volume() / best - 1.0);
        sum += sensor.volume() / best - 1.0;
    }
    assert!(worst < 0.035, "at worst {:.2}% above the exhaustive search", worst * 100.0);
    assert!(sum / 40.0 < 0.003, "on average {:.3}% above the exhaustive search", sum / 0.4);
    // Most patches take the small-hull path the test is about.
    assert!(small_hulls >= 20, "{small_hulls} of 40 small hulls");
}

#[test]
fn degenerate_clouds_give_flat_thin_or_zero_boxes() {
    let far = Vec3::new(1e6, -2e6, 3e6);
    let cases: Vec<(&str, Vec<Vec3>)> = vec![
        ("one point", vec![far]),
        ("two points", vec![far, far + Vec3::X]),
        ("three points", vec![far, far + Vec3::X, far + Vec3::Y]),
        ("duplicates", vec![far; 10]),
        ("collinear", (0..20).map(|i| far + Vec3::new(1.0, 2.0, 3.0) * i as f64 * 0.01).collect()),
        (
            "coplanar",
            (0..50)
                .map(|i| far + Vec3::new((i % 7) as f64, (i / 7) as f64, (i % 7) as f64) * 0.01)
                .collect(),
        ),
        (
            "four distinct, many copies",
            (0..40).map(|i| far + [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z][i % 4] * 0.1).collect(),
        ),
    ];
    for (name, points) in cases {
        for b in [min_volume_box(&points).unwrap(), pca_box(&points).unwrap()] {
            assert_valid_box(&b, &points);
            assert!(b.volume() >= 0.0, "{name}");
        }
    }
    assert!(min_volume_box(&[]).is_none() && pca_box(&[]).is_none());
    // A coplanar cloud's tight box is flat and its rectangle is the tight one.
    let square: Vec<Vec3> = (0..100)
        .map(|i| {
            Quat::from_rotation_x(0.3) * Vec3::new((i % 10) as f64, (i / 10) as f64, 0.0) * 0.01
        })
        .collect();
    let flat = min_volume_box(&square).unwrap();
    assert!(flat.half_extents.z < 1e-12);
    assert!(
        (flat.half_extents.x - 0.045).abs() < 1e-9 && (flat.half_extents.y - 0.045).abs() < 1e-9
    );
}

#[test]
fn min_volume_on_the_pacman_scans() {
    let objects = pacman::laser_objects();
    for (name, path) in &objects {
        let points = pacman::read_scan(path).vertices;
        let tight = min_volume_box(&points).unwrap();
        assert_valid_box(&tight, &points);
        assert!(tight.volume() <= pca_box(&points).unwrap().volume(), "{name}");
        assert!(tight.volume() <= OrientedBox::axis_aligned(&points).unwrap().volume(), "{name}");
    }
    // Within 1% of the exhaustive search on the objects with handles and spouts.
    for (name, path) in objects
        .iter()
        .filter(|(n, _)| ["kettle", "jug", "container_with_handle"].contains(&n.as_str()))
    {
        let points = pacman::read_scan(path).vertices;
        let fast = min_volume_box(&points).unwrap().volume();
        let best = exhaustive::exhaustive_min_volume(&points, 400);
        assert!(fast <= 1.01 * best, "{name}: {fast} vs exhaustive {best}");
    }
}
