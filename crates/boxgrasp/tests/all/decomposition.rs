//! Fit-and-split: leaves partition the input and hold their points, behaviour on shapes made in
//! code and on the PaCMan scans, orders, determinism, and bad input.

use crate::support;

use boxgrasp::Error;
use boxgrasp::decomposition::{
    BoxOrder, CutCost, DecomposeParams, Decomposition, Fit, SplitCriterion, check_decomposition,
    decompose, order_boxes, order_boxes_by_node_ids,
};
use boxgrasp::geometry::OrientedBox;
use boxgrasp::math::{Quat, Real, Vec3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use support::{pacman, shapes};

/// Every combination of fit and criterion.
fn all_settings() -> Vec<DecomposeParams> {
    let mut all = Vec::new();
    for fit in [Fit::Pca, Fit::MinVolume] {
        for criterion in [SplitCriterion::Volume, SplitCriterion::Area] {
            all.push(DecomposeParams { fit, criterion, ..DecomposeParams::default() });
        }
    }
    all
}

fn tolerance(points: &[Vec3]) -> Real {
    let b = OrientedBox::axis_aligned(points).unwrap();
    1e-9 * (1.0 + b.half_extents.length()) + 1e-15 * b.center().abs().max_element()
}

fn checked(points: &[Vec3], params: &DecomposeParams) -> Decomposition {
    let d = decompose(points, params).unwrap();
    if let Err(e) = check_decomposition(points, &d, tolerance(points)) {
        panic!("{params:?}: {e}");
    }
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn leaves_partition_random_clouds(
        raw in prop::collection::vec((-60i32..60, -60i32..60, -30i32..30), 1..300),
        blobs in 1usize..4,
        setting in 0usize..4,
        threshold in 0.3f64..1.0,
        min_points in 0usize..6,
        min_volume_exponent in -12i32..-4,
        offset in prop_oneof![Just(0.0), Just(1e6)],
        cut_cost in prop_oneof![Just(CutCost::Relative), Just(CutCost::Absolute)],
    ) {
        // A few separated blobs so that splits happen.
        let points: Vec<Vec3> = raw
            .iter()
            .enumerate()
            .map(|(i, &(x, y, z))| {
                let blob = Vec3::new(0.2 * (i % blobs) as f64, 0.0, 0.05 * (i % blobs) as f64);
                Vec3::new(x as f64, y as f64, z as f64) * 1e-3 + blob + Vec3::splat(offset)
            })
            .collect();
        let params = DecomposeParams {
            threshold,
            min_points,
            min_volume_m3: 10f64.powi(min_volume_exponent),
            cut_cost,
            ..all_settings()[setting].clone()
        };
        let d = decompose(&points, &params).unwrap();
        prop_assert!(check_decomposition(&points, &d, tolerance(&points)).is_ok());
        prop_assert!(d.root.half_extents.is_finite());
        for leaf in &d.leaves {
            prop_assert!(leaf.point_indices.windows(2).all(|w| w[0] < w[1]));
            prop_assert_eq!(leaf.parent.is_none(), leaf.node_id == 0);
        }
    }
}

#[test]
fn a_pot_with_a_long_handle_splits_into_handle_and_body() {
    let points = shapes::pot_with_handle(6000, 7);
    let handle: Vec<usize> = (0..points.len()).filter(|&i| points[i].x > 0.1 + 1e-9).collect();
    for params in all_settings().into_iter().chain([DecomposeParams::paper()]) {
        let d = checked(&points, &params);
        assert_eq!(d.leaves.len(), 2, "{params:?}");
        let small = d
            .leaves
            .iter()
            .min_by(|a, b| a.oriented_box.volume().total_cmp(&b.oriented_box.volume()))
            .unwrap();
        assert!(
            small.oriented_box.center().x > 0.12,
            "{params:?}: handle box at {}",
            small.oriented_box.center()
        );
        let held = handle.iter().filter(|&&i| small.point_indices.contains(&(i as u32))).count();
        assert!(
            held as f64 > 0.9 * handle.len() as f64,
            "{params:?}: {held} of {} handle points",
            handle.len()
        );
        assert!(small.point_indices.iter().all(|&i| points[i as usize].x > 0.09));
    }
}

#[test]
fn a_box_shaped_cloud_does_not_split_at_t_0_9() {
    let rotation = Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.2, 0.9);
    let points: Vec<Vec3> = shapes::box_surface(Vec3::new(0.3, 0.2, 0.1), 6000, 3)
        .into_iter()
        .map(|p| rotation * p + Vec3::new(0.5, 0.1, -0.2))
        .collect();
    for params in all_settings().into_iter().chain([DecomposeParams::paper()]) {
        let d = checked(&points, &DecomposeParams { threshold: 0.9, ..params.clone() });
        assert_eq!(d.leaves.len(), 1, "{params:?}");
    }
}

#[test]
fn lowering_t_never_gives_more_boxes() {
    let mut inputs = vec![("pot", shapes::pot_with_handle(4000, 1))];
    if let Some((_, path)) = pacman::laser_objects().into_iter().find(|(n, _)| n == "kettle") {
        inputs.push(("kettle", pacman::read_scan(&path).vertices));
    }
    for (name, points) in &inputs {
        for params in all_settings() {
            let mut previous = usize::MAX;
            for t in [1.0, 0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.3] {
                let n = decompose(points, &DecomposeParams { threshold: t, ..params.clone() })
                    .unwrap()
                    .leaves
                    .len();
                assert!(
                    n <= previous,
                    "{name} {params:?}: {n} boxes at t = {t}, {previous} above it"
                );
                previous = n;
            }
            assert_eq!(previous, 1, "{name}: t = 0.3 should keep one box");
        }
    }
}

#[test]
fn leaves_partition_the_pacman_scans() {
    for (name, path) in pacman::laser_objects() {
        let points = pacman::read_scan(&path).vertices;
        for params in [DecomposeParams::default(), DecomposeParams::paper()] {
            let d = checked(&points, &params);
            assert!(!d.leaves.is_empty(), "{name}");
        }
    }
}

#[test]
fn same_output_every_run_and_whatever_the_threads() {
    let points = shapes::pot_with_handle(3000, 11);
    for params in all_settings() {
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| decompose(&points, &params).unwrap())
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert_eq!(one, run(4));
        assert_eq!(one, decompose(&points, &params).unwrap());
    }
}

/// 100k points: past the parallel paths of the cut search and the min-volume fit, which 3000
/// points never reach.
#[test]
fn decompose_and_plan_of_100k_points_do_not_depend_on_the_threads() {
    let points = shapes::pot_with_handle(100_000, 5);
    let metres = boxgrasp::input::LoadOptions {
        units: Some(boxgrasp::input::Units::Metres),
        ..Default::default()
    };
    let object = boxgrasp::input::Object::from_points(points.clone(), &metres).unwrap().object;
    let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let d = decompose(&points, &DecomposeParams::default()).unwrap();
            let plan = boxgrasp::planning::plan(&object, &hand, &Default::default()).unwrap();
            (d, plan.grasps)
        })
    };
    let one = run(1);
    assert!(one.0.leaves.len() > 1 && !one.1.is_empty());
    assert_eq!(one, run(2));
    assert_eq!(one, run(4));
}

#[test]
fn tree_fields_are_breadth_first() {
    let points = shapes::pot_with_handle(4000, 2);
    let d = checked(
        &points,
        &DecomposeParams { threshold: 0.99, min_volume_m3: 1e-7, ..DecomposeParams::default() },
    );
    assert!(d.leaves.len() > 2);
    let ids: Vec<usize> = d.leaves.iter().map(|l| l.node_id).collect();
    assert!(ids.windows(2).all(|w| w[0] < w[1]), "leaves come in breadth-first order: {ids:?}");
    assert!(d.leaves.windows(2).all(|w| w[0].depth <= w[1].depth));
    for leaf in &d.leaves {
        let parent = leaf.parent.unwrap();
        assert!(parent < leaf.node_id && leaf.depth >= 1);
    }
    let limited = checked(
        &points,
        &DecomposeParams {
            threshold: 0.99,
            min_volume_m3: 1e-7,
            max_depth: Some(1),
            ..DecomposeParams::default()
        },
    );
    assert!(limited.leaves.len() <= 2 && limited.leaves.iter().all(|l| l.depth <= 1));
}

#[test]
fn box_orders() {
    let points = shapes::pot_with_handle(4000, 5);
    let mut d = checked(
        &points,
        &DecomposeParams { threshold: 0.99, min_volume_m3: 1e-7, ..DecomposeParams::default() },
    );
    assert!(d.leaves.len() >= 3);
    let center = d.root.center();
    order_boxes(&mut d, BoxOrder::Outermost, center, Vec3::Z);
    let distance: Vec<f64> =
        d.leaves.iter().map(|l| (l.oriented_box.center() - center).length()).collect();
    assert!(distance.windows(2).all(|w| w[0] >= w[1]), "{distance:?}");
    order_boxes(&mut d, BoxOrder::Largest, center, Vec3::Z);
    assert!(d.leaves.windows(2).all(|w| w[0].oriented_box.volume() >= w[1].oriented_box.volume()));
    order_boxes(&mut d, BoxOrder::Topmost, center, Vec3::Z);
    assert!(
        d.leaves.windows(2).all(|w| w[0].oriented_box.center().z >= w[1].oriented_box.center().z)
    );
    let camera = Vec3::new(1.0, 0.0, 0.06);
    order_boxes(&mut d, BoxOrder::ClosestTo(camera), center, Vec3::Z);
    assert!(d.leaves.windows(2).all(|w| (w[0].oriented_box.center() - camera).length()
        <= (w[1].oriented_box.center() - camera).length()));
    assert!(d.leaves[0].oriented_box.center().x > 0.1, "the handle is closest to a camera on +x");
    let wanted = [d.leaves[2].node_id, d.leaves[0].node_id];
    order_boxes_by_node_ids(&mut d, &wanted).unwrap();
    assert_eq!([d.leaves[0].node_id, d.leaves[1].node_id], wanted);
    assert!(matches!(order_boxes_by_node_ids(&mut d, &[9999]), Err(Error::Parameter { .. })));
    assert!(matches!(
        order_boxes_by_node_ids(&mut d, &[wanted[0], wanted[0]]),
        Err(Error::Parameter { .. })
    ));
    // Ties (equal keys) keep breadth-first order.
    let mut twin = d.clone();
    for leaf in &mut twin.leaves {
        leaf.oriented_box.world_from_box.translation = Vec3::ZERO;
    }
    order_boxes(&mut twin, BoxOrder::Outermost, Vec3::ZERO, Vec3::Z);
    assert!(twin.leaves.windows(2).all(|w| w[0].node_id < w[1].node_id));
}

#[test]
fn bad_input_gives_valid_output_or_a_clear_error() {
    let far = Vec3::new(1e6, 1e6, -1e6);
    let cases: Vec<Vec<Vec3>> = vec![
        vec![far],
        vec![far, far + Vec3::X * 0.1],
        vec![far, far + Vec3::X * 0.1, far + Vec3::Y * 0.1],
        vec![far; 50],
        (0..60).map(|i| far + Vec3::new(1.0, -1.0, 0.5) * (i as f64 * 0.005)).collect(),
        (0..400).map(|i| far + Vec3::new((i % 20) as f64, (i / 20) as f64, 0.0) * 0.01).collect(),
        (0..400)
            .map(|i| {
                Vec3::new(
                    (i % 20) as f64 * 0.01 + if i % 20 > 15 { 0.5 } else { 0.0 },
                    (i / 20) as f64 * 0.01,
                    0.0,
                )
            })
            .collect(),
    ];
    for points in &cases {
        for params in all_settings() {
            for min_volume_m3 in [0.0, 1e-5] {
                let d = checked(points, &DecomposeParams { min_volume_m3, ..params.clone() });
                assert!(d.leaves.iter().all(|l| l.oriented_box.volume().is_finite()));
            }
        }
    }
    let message = |r: boxgrasp::Result<Decomposition>| match r {
        Err(e @ Error::Parameter { .. }) => e.to_string(),
        other => panic!("expected a parameter error, got {other:?}"),
    };
    let points = shapes::pot_with_handle(100, 1);
    assert!(message(decompose(&[], &DecomposeParams::default())).contains("no points"));
    for bad in [f64::NAN, f64::INFINITY] {
        let mut with_bad = points.clone();
        with_bad[7].y = bad;
        assert!(message(decompose(&with_bad, &DecomposeParams::default())).contains("point 7"));
    }
    for t in [0.0, -0.5, 1.5, f64::NAN] {
        assert!(
            message(decompose(&points, &DecomposeParams { threshold: t, ..Default::default() }))
                .contains("(0, 1]")
        );
    }
    for v in [-1e-5, f64::NAN, f64::INFINITY] {
        assert!(
            message(decompose(
                &points,
                &DecomposeParams { min_volume_m3: v, ..Default::default() }
            ))
            .contains("m^3")
        );
    }
}

#[test]
fn every_pacman_scan_is_found_the_mugs_a_folder_deeper_included() {
    if pacman::laser_dir().is_none() {
        return;
    }
    let objects = pacman::laser_objects();
    let mugs = objects.iter().filter(|(_, p)| p.to_string_lossy().contains("9_Mug")).count();
    assert_eq!((objects.len(), mugs), (29, 7), "{objects:?}");
}

/// The boxes of every PaCMan scan under both settings, pinned: `tests/golden/pacman_boxes.txt`
/// holds, per scan and setting, the leaf count and the root and leaf volumes (cm^3). A change
/// of the decomposition shows here and is reviewed; `BOXGRASP_BLESS=1` rewrites the file.
#[test]
fn the_boxes_of_every_pacman_scan_match_the_golden_file() {
    if pacman::laser_dir().is_none() {
        return;
    }
    let mut text = String::from("# scan setting leaves root_cm3 leaf_volumes_cm3...\n");
    for (name, path) in pacman::laser_objects() {
        let points = pacman::read_scan(&path).vertices;
        for (label, params) in
            [("min-volume", DecomposeParams::default()), ("paper", DecomposeParams::paper())]
        {
            let d = decompose(&points, &params).unwrap();
            let volumes: Vec<String> =
                d.leaves.iter().map(|l| format!("{:.3}", l.oriented_box.volume() * 1e6)).collect();
            text += &format!(
                "{name} {label} {} {:.3} {}\n",
                d.leaves.len(),
                d.root.volume() * 1e6,
                volumes.join(" ")
            );
        }
    }
    let golden = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/pacman_boxes.txt");
    if std::env::var("BOXGRASP_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(golden, &text).unwrap();
        return;
    }
    let expected =
        std::fs::read_to_string(golden).expect("the golden file (BOXGRASP_BLESS=1 writes it)");
    for (line, (want, got)) in expected.lines().zip(text.lines()).enumerate() {
        assert_eq!(
            want,
            got,
            "line {}: the decomposition changed (BOXGRASP_BLESS=1 to accept)",
            line + 1
        );
    }
    assert_eq!(expected.lines().count(), text.lines().count());
}
