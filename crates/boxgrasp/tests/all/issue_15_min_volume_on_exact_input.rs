//! Issue 15, part 1: the min-volume fit on exact, CAD-like input (coplanar, axis-aligned faces,
//! as CAD exports and every built-in object are). `builtin:mug` got the axis-aligned 1016 cm^3
//! box where a 952 cm^3 one exists: on such input the hull's shadow has vertices a few ulps
//! apart, and the rotating calipers stalled on them. The root box must not depend on how the
//! object is turned, and must match the exhaustive search.

use crate::support;

use boxgrasp::geometry::{convex_hull, min_volume_box};
use boxgrasp::input::{LoadOptions, load};
use boxgrasp::math::{Quat, Real, Vec3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::{RngExt, SeedableRng};
use support::exhaustive::exhaustive_min_volume;
use support::shapes::exact;

/// `n` rotations, uniform on the sphere of unit quaternions, from `seed`.
fn random_rotations(n: usize, seed: u64) -> Vec<Quat> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut rotations = Vec::with_capacity(n);
    while rotations.len() < n {
        let q = glam::DVec4::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if (0.01..1.0).contains(&q.length_squared()) {
            rotations.push(Quat::from_vec4(q.normalize()));
        }
    }
    rotations
}

fn builtin_points(name: &str) -> Vec<Vec3> {
    load(&format!("builtin:{name}"), &LoadOptions::default()).unwrap().object.points
}

/// The root box volume of `points`, the same within 1e-6 for 20 rotations of them, and within
/// 1% of the exhaustive search: returns (volume, exhaustive volume).
fn assert_rotation_invariant_and_tight(name: &str, points: &[Vec3]) -> (Real, Real) {
    let volume = min_volume_box(points).unwrap().volume();
    for (k, rotation) in random_rotations(20, 15).into_iter().enumerate() {
        let turned: Vec<Vec3> = points.iter().map(|p| rotation * *p).collect();
        let turned_volume = min_volume_box(&turned).unwrap().volume();
        assert!(
            (turned_volume - volume).abs() <= 1e-6 * volume,
            "{name}, rotation {k}: {turned_volume} vs {volume} unturned"
        );
    }
    let best = exhaustive_min_volume(points, 1000);
    assert!(volume <= 1.01 * best, "{name}: {volume} vs exhaustive {best}");
    (volume, best)
}

#[test]
fn builtin_root_boxes_do_not_depend_on_the_objects_turn() {
    for (name, _) in boxgrasp::input::BUILTINS {
        assert_rotation_invariant_and_tight(name, &builtin_points(name));
    }
}

#[test]
fn builtin_mug_gets_the_turned_box() {
    // The 952 cm^3 box: one axis along the mug's height, turned about 25 degrees about it
    // (the axis-aligned box is 1016 cm^3).
    let points = builtin_points("mug");
    let tight = min_volume_box(&points).unwrap();
    assert!((tight.volume() * 1e6 - 951.75).abs() < 0.01, "{} cm^3", tight.volume() * 1e6);
    let axes = tight.world_from_box.rotation_matrix();
    let (along_height, across): (Vec<Vec3>, Vec<Vec3>) =
        (0..3).map(|k| axes.col(k)).partition(|a| a.z.abs() > 1.0 - 1e-9);
    assert_eq!(along_height.len(), 1, "one axis along the height: {axes:?}");
    let turn_deg = across[0].y.atan2(across[0].x).to_degrees().rem_euclid(90.0);
    let turn_deg = turn_deg.min(90.0 - turn_deg);
    assert!((20.0..30.0).contains(&turn_deg), "turned {turn_deg} degrees");
}

#[test]
fn small_cloud_whose_facets_miss_the_best_box() {
    // Found by the property test below: the best box (1.3666e-4 m^3) has no axis along a facet
    // normal and lies in another basin than the best facet's; the facet search and its polish
    // gave 1.39e-4 (1.8% above).
    let points = [
        Vec3::new(0.01, -0.03, 0.03),
        Vec3::new(-0.03, 0.0, 0.02),
        Vec3::new(0.03, 0.01, 0.02),
        Vec3::new(0.04, -0.05, -0.01),
        Vec3::new(0.0, 0.0, -0.02),
    ];
    let volume = min_volume_box(&points).unwrap().volume();
    let best = exhaustive_min_volume(&points, 2000);
    assert!(volume <= 1.001 * best, "{volume} vs exhaustive {best}");
}

#[test]
fn exact_shapes_root_boxes_do_not_depend_on_the_turn() {
    let shapes: [(&str, Vec<Vec3>, Real); 5] = [
        ("cube", exact::cube(), 1e-3),
        ("cylinder", exact::cylinder(), 0.0),
        ("l-shape", exact::l_shape(), 0.12 * 0.09 * 0.02),
        ("thin plate", exact::thin_plate(), 0.2 * 0.1 * 0.002),
        ("mug", exact::mug(), 0.0),
    ];
    for (name, points, known) in shapes {
        let (volume, _) = assert_rotation_invariant_and_tight(name, &points);
        // The boxes with faces on the shape's own faces, where there is no better one.
        if known > 0.0 {
            assert!((volume - known).abs() <= 1e-9 * known, "{name}: {volume} vs {known}");
        }
    }
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, rng_seed: RngSeed::Fixed(0x15), ..ProptestConfig::default() }
}

/// Small clouds on an integer grid (many coplanar, collinear and repeated points; faces on the
/// grid planes, axis-aligned), optionally turned: the exact input of issue 15 and its generic
/// counterpart.
fn small_cloud() -> impl Strategy<Value = Vec<Vec3>> {
    (prop::collection::vec((-6i32..6, -6i32..6, -6i32..6), 4..60), 0usize..3, any::<u64>())
        .prop_map(|(raw, shape, seed)| {
            let turn = if shape == 2 { random_rotations(1, seed)[0] } else { Quat::IDENTITY };
            raw.into_iter()
                .map(|(x, y, z)| {
                    // Shape 1: every point pushed onto the faces of the grid's cube.
                    let mut p = Vec3::new(x as Real, y as Real, z as Real);
                    if shape == 1 {
                        let k = (x.unsigned_abs() as usize) % 3;
                        p[k] = if y >= 0 { 6.0 } else { -6.0 };
                    }
                    turn * (p * 0.01)
                })
                .collect()
        })
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn min_volume_matches_the_exhaustive_search_on_small_clouds(points in small_cloud()) {
        prop_assume!(convex_hull(&points).is_some());
        let volume = min_volume_box(&points).unwrap().volume();
        let best = exhaustive_min_volume(&points, 400);
        prop_assert!(volume <= 1.01 * best, "{} vs exhaustive {}", volume, best);
    }
}

/// `n` random points on the surface of a cylinder (radius `r`, height `h`, axis z), by area.
fn cylinder_surface(r: f64, h: f64, n: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = std::f64::consts::TAU * r * h;
    let caps = 2.0 * std::f64::consts::PI * r * r;
    (0..n)
        .map(|_| {
            let angle = rng.random_range(0.0..std::f64::consts::TAU);
            if rng.random_range(0.0..side + caps) < side {
                Vec3::new(r * angle.cos(), r * angle.sin(), rng.random_range(-h / 2.0..=h / 2.0))
            } else {
                let rho = r * rng.random_range(0.0f64..1.0).sqrt();
                let z = if rng.random_bool(0.5) { h / 2.0 } else { -h / 2.0 };
                Vec3::new(rho * angle.cos(), rho * angle.sin(), z)
            }
        })
        .collect()
}

/// Against the exact minimum, known in closed form: 100k and 1M surface samples of a box (the
/// box itself: every sample lies on a face, so the faces are reached exactly) and of a cylinder
/// (the square prism about it, 4 r^2 h, which the samples' box can only undercut), each turned
/// at random. Within 0.1% above.
#[test]
fn min_volume_is_within_a_thousandth_of_the_exact_box_on_100k_and_1m_samples() {
    let size = Vec3::new(0.12, 0.07, 0.031);
    let (r, h) = (0.04, 0.11);
    for (n, seed) in [(100_000, 1), (1_000_000, 2)] {
        let turn = random_rotations(1, seed)[0];
        let shapes = [
            ("box", support::shapes::box_surface(size, n, seed), size.x * size.y * size.z),
            ("cylinder", cylinder_surface(r, h, n, seed), 4.0 * r * r * h),
        ];
        for (name, points, exact) in shapes {
            let turned: Vec<Vec3> = points.iter().map(|p| turn * *p + Vec3::splat(0.3)).collect();
            let v = min_volume_box(&turned).unwrap().volume();
            assert!(v <= exact * 1.001, "{name}, {n} points: {v:e} m^3, exact {exact:e}");
            assert!(v >= exact * 0.99, "{name}, {n} points: {v:e} is below the exact {exact:e}");
        }
    }
}
