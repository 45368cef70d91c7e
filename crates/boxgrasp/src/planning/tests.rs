//! Planning on clouds made in code: a box lying flat, a box standing upright.

use std::collections::BTreeMap;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::decomposition::DecomposeParams;
use crate::error::Error;
use crate::hand::{HandModel, load_hand};
use crate::input::Object;
use crate::math::{Pose, Vec3};

/// Points on the six faces of an axis-aligned box of full `size` resting on z = 0, centred on
/// the z axis, `spacing` apart.
fn box_cloud(size: Vec3, spacing: f64) -> Vec<Vec3> {
    let n = (size / spacing).ceil().max(Vec3::ONE);
    let [nx, ny, nz] = n.to_array().map(|v| v as u32);
    let lo = Vec3::new(-size.x / 2.0, -size.y / 2.0, 0.0);
    let mut points = Vec::new();
    for i in 0..=nx {
        for j in 0..=ny {
            for k in 0..=nz {
                let on_face = i == 0 || j == 0 || k == 0 || i == nx || j == ny || k == nz;
                if on_face {
                    let f = Vec3::new(i as f64, j as f64, k as f64) / n;
                    points.push(lo + f * size);
                }
            }
        }
    }
    points
}

fn object_of(points: Vec<Vec3>) -> Object {
    Object { source: "test-box".into(), points, mesh: None, up: Vec3::Z, support_height_m: 0.0 }
}

fn lying_box() -> Object {
    object_of(box_cloud(Vec3::new(0.24, 0.07, 0.05), 0.004))
}

fn upright_box() -> Object {
    object_of(box_cloud(Vec3::new(0.06, 0.08, 0.22), 0.004))
}

fn one_box() -> PlanParams {
    PlanParams { boxes: 1, ..PlanParams::default() }
}

fn assert_collision_free(object: &Object, hand: &HandModel, plan: &Plan) {
    for g in &plan.grasps {
        let verdict = brute_force_check(
            &object.points,
            object.up,
            object.support_height_m,
            hand,
            &g.object_from_hand,
        );
        assert_eq!(verdict, None, "grasp {} collides", g.id);
    }
}

fn assert_accounted(plan: &Plan) {
    let missing = plan.rejected(Rejection::NoCollisionFreeRange)
        + plan.rejected(Rejection::TriesExhausted)
        + plan.rejected(Rejection::TooFewBoxes);
    assert_eq!(plan.grasps.len() as u64 + missing, plan.poses_wanted as u64);
}

#[test]
fn a_flat_box_is_grasped_from_above_along_its_longest_side() {
    let object = lying_box();
    for hand_name in crate::hand::PRESET_NAMES {
        let hand = load_hand(hand_name).unwrap();
        let plan = plan(&object, &hand, &one_box()).unwrap();
        assert_eq!(plan.grasps.len(), 40, "{hand_name}: {:?}", plan.rejections);
        assert_collision_free(&object, &hand, &plan);
        assert_accounted(&plan);
        let first = plan.grasps[0].object_from_hand.rotation_matrix();
        // Palm width along the box's longest side (world x), approach downwards within alpha.
        assert!(first.x_axis.dot(Vec3::X).abs() > 1.0 - 1e-9, "{hand_name}");
        assert!(-first.z_axis.dot(Vec3::Z) >= 40f64.to_radians().cos() - 1e-9, "{hand_name}");
        let report = &plan.box_reports[0];
        assert!(!report.alignment.upright);
        assert!((report.alignment.face_normal - Vec3::Z).length() < 1e-9);
        let aligned = report.alignment.object_from_hand.translation;
        assert!((aligned.z - (0.05 + hand.standoff_m)).abs() < 1e-9);
    }
}

#[test]
fn the_standoff_can_be_overridden() {
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams { standoff_m: Some(0.02), ..one_box() };
    let plan = plan(&lying_box(), &hand, &params).unwrap();
    let aligned = plan.box_reports[0].alignment.object_from_hand.translation;
    assert!((aligned.z - 0.07).abs() < 1e-9, "{aligned:?}");
}

#[test]
fn an_upright_box_is_grasped_from_the_side() {
    let object = upright_box();
    let hand = load_hand("softhand-paper").unwrap();
    let plan = plan(&object, &hand, &one_box()).unwrap();
    assert!(!plan.grasps.is_empty(), "{:?}", plan.rejections);
    assert_collision_free(&object, &hand, &plan);
    assert_accounted(&plan);
    assert!(plan.box_reports[0].alignment.upright);
    for g in &plan.grasps {
        let r = g.object_from_hand.rotation_matrix();
        assert!(r.z_axis.dot(Vec3::Z).abs() < 1e-9, "approach is horizontal");
        assert!(r.x_axis.dot(Vec3::Z).abs() > 1.0 - 1e-9, "palm width along the height");
    }
}

#[test]
fn the_same_seed_gives_the_same_poses_and_another_seed_others() {
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let a = plan(&object, &hand, &one_box()).unwrap();
    let b = plan(&object, &hand, &one_box()).unwrap();
    assert_eq!(a.grasps, b.grasps);
    let c = plan(&object, &hand, &PlanParams { seed: 1, ..one_box() }).unwrap();
    assert_eq!(c.grasps.len(), a.grasps.len());
    assert_ne!(c.grasps, a.grasps);
}

#[test]
fn variations_stay_in_the_swept_range_and_alpha_bounds() {
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams { max_alpha_rad: 10f64.to_radians(), ..one_box() };
    let plan = plan(&object, &hand, &params).unwrap();
    let (lo, hi) = plan.box_reports[0].x_range_m.unwrap();
    assert!(lo <= hi && lo >= -0.12 - 1e-12 && hi <= 0.12 + 1e-12);
    for g in &plan.grasps {
        assert!(g.x_t_m >= lo && g.x_t_m <= hi);
        assert!(g.alpha_t_rad.abs() <= 10f64.to_radians());
    }
    // The ends of the range are collision-free, one step outside them is not.
    let checker = CollisionChecker::for_object(&object, &hand);
    let aligned = plan.box_reports[0].alignment.object_from_hand;
    assert!(checker.check(&varied_pose(&aligned, lo, 0.0)).is_none());
    assert!(checker.check(&varied_pose(&aligned, hi, 0.0)).is_none());
    if lo - SWEEP_STEP_M >= -0.12 {
        assert!(checker.check(&varied_pose(&aligned, lo - SWEEP_STEP_M, 0.0)).is_some());
    }
}

#[test]
fn the_checker_agrees_with_brute_force_on_random_poses() {
    use rand::RngExt;
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let checker = CollisionChecker::for_object(&object, &hand);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut seen = BTreeMap::new();
    for _ in 0..3000 {
        let rotation = crate::math::Quat::from_scaled_axis(Vec3::new(
            rng.random_range(-3.2..3.2),
            rng.random_range(-3.2..3.2),
            rng.random_range(-3.2..3.2),
        ));
        let t = Vec3::new(
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.15..0.15),
            rng.random_range(0.0..0.2),
        );
        let pose = Pose::new(rotation, t);
        let fast = checker.check(&pose);
        let slow = brute_force_check(&object.points, Vec3::Z, 0.0, &hand, &pose);
        assert_eq!(fast, slow, "{pose:?}");
        *seen.entry(format!("{fast:?}")).or_insert(0) += 1;
    }
    assert_eq!(seen.len(), 3, "contact, plane and free poses all occur: {seen:?}");
}

#[test]
fn too_few_boxes_and_no_range_are_counted_as_reasons() {
    let hand = load_hand("softhand-paper").unwrap();
    let plan = plan(&lying_box(), &hand, &PlanParams::default()).unwrap();
    assert_eq!(plan.poses_wanted, 200);
    assert_eq!(plan.rejected(Rejection::TooFewBoxes), 160);
    assert_accounted(&plan);
    // A support plane above the object: every sweep position goes below it.
    let mut buried = lying_box();
    buried.support_height_m = 1.0;
    let plan = super::plan(&buried, &hand, &one_box()).unwrap();
    assert!(plan.grasps.is_empty());
    assert_eq!(plan.rejected(Rejection::NoCollisionFreeRange), 40);
    assert_eq!(plan.box_reports[0].x_range_m, None);
}

#[test]
fn a_box_selection_picks_boxes_by_node_id_and_refuses_missing_ones() {
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let decomposition =
        crate::decomposition::decompose(&object.points, &DecomposeParams::default()).unwrap();
    let node = decomposition.leaves[0].node_id;
    let params = PlanParams { box_selection: Some(vec![node]), ..PlanParams::default() };
    let plan = plan(&object, &hand, &params).unwrap();
    assert_eq!(plan.poses_wanted, 40);
    assert_eq!(plan.box_reports[0].node_id, node);
    let missing = PlanParams { box_selection: Some(vec![node + 1000]), ..PlanParams::default() };
    let message = super::plan(&object, &hand, &missing).unwrap_err().to_string();
    assert!(message.contains(&format!("box {} is not a leaf", node + 1000)), "{message}");
}

#[test]
fn bad_inputs_are_clear_errors() {
    let hand = load_hand("softhand-paper").unwrap();
    // A 1 cm object (a file in metres read as millimetres would look like this).
    let tiny = object_of(box_cloud(Vec3::splat(0.01), 0.002));
    let message = plan(&tiny, &hand, &PlanParams::default()).unwrap_err().to_string();
    assert!(message.contains("finger width") && message.contains("--units"), "{message}");
    let object = lying_box();
    for params in [
        PlanParams { per_box: 0, ..PlanParams::default() },
        PlanParams { boxes: 0, ..PlanParams::default() },
        PlanParams { standoff_m: Some(-0.001), ..PlanParams::default() },
        PlanParams { standoff_m: Some(f64::NAN), ..PlanParams::default() },
    ] {
        assert!(matches!(plan(&object, &hand, &params), Err(Error::Parameter { .. })));
    }
    let empty = object_of(Vec::new());
    assert!(plan(&empty, &hand, &PlanParams::default()).is_err());
}

#[test]
fn the_surface_baseline_gives_unfiltered_poses_along_normals() {
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams { method: Method::Surface, ..PlanParams::default() };
    let plan = plan(&object, &hand, &params).unwrap();
    assert_eq!(plan.grasps.len(), 800);
    assert_eq!(plan.poses_wanted, 800);
    assert!(plan.grasps.iter().all(|g| g.box_id.is_none()));
    // Unfiltered: some of these poses collide.
    let colliding = plan
        .grasps
        .iter()
        .filter(|g| {
            brute_force_check(&object.points, Vec3::Z, 0.0, &hand, &g.object_from_hand).is_some()
        })
        .count();
    assert!(colliding > 0);
}

#[test]
fn the_plan_file_carries_moveit_grasps() {
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let params = one_box();
    let plan = plan(&object, &hand, &params).unwrap();
    let file = crate::output::PlanFile::of(&object, &hand, &params, &plan);
    assert_eq!(file.grasps.len(), plan.grasps.len());
    assert_eq!(file.method, "mvbb");
    let json = serde_json::to_value(&file).unwrap();
    let g = &json["grasps"][0];
    let m = &g["moveit_grasp"];
    assert_eq!(m["id"], "grasp_0");
    assert_eq!(m["grasp_pose"]["header"]["frame_id"], "object");
    // The pose of the hand's parent link, whose frame the hand file gives.
    let link = plan.grasps[0].object_from_hand * hand.moveit.link_from_palm.inverse();
    assert_eq!(m["grasp_pose"]["pose"]["position"]["x"], link.translation.x);
    assert_eq!(m["grasp_pose"]["pose"]["orientation"]["w"], link.quat_xyzw()[3]);
    assert_eq!(json["hand"]["moveit_link"], "soft_hand_palm_link");
    assert_eq!(m["grasp_quality"], 1.0);
    let approach = &m["pre_grasp_approach"]["direction"]["vector"];
    let z = plan.grasps[0].object_from_hand.rotation_matrix().z_axis;
    assert_eq!(approach["z"].as_f64().unwrap(), z.z);
    assert!(m["pre_grasp_approach"]["min_distance"].as_f64().unwrap() > 0.0);
    let back: crate::output::PlanFile = serde_json::from_value(json).unwrap();
    assert_eq!(back, file);
}

#[test]
fn thin_walls_standing_on_edge_are_taken_over_their_top_edge_fingers_inward() {
    // Two 8 mm walls, 60 mm wide and 100 mm tall, 70 mm apart: the slices of a cup's wall.
    let wall = box_cloud(Vec3::new(0.008, 0.06, 0.10), 0.003);
    let mut points: Vec<Vec3> = wall.iter().map(|p| *p + Vec3::new(0.035, 0.0, 0.0)).collect();
    points.extend(wall.iter().map(|p| *p - Vec3::new(0.035, 0.0, 0.0)));
    let object = object_of(points);
    let hand = load_hand("softhand-paper").unwrap();
    let plan = plan(&object, &hand, &PlanParams { boxes: 2, ..PlanParams::default() }).unwrap();
    assert_eq!(plan.box_reports.len(), 2);
    assert_eq!(plan.grasps.len(), 80, "{:?}", plan.rejections);
    assert_collision_free(&object, &hand, &plan);
    for report in &plan.box_reports {
        let a = &report.alignment;
        assert!(a.over_edge && !a.upright, "box {}", report.box_id);
        assert!((a.face_normal - Vec3::Z).length() < 1e-9);
        let r = a.object_from_hand.rotation_matrix();
        let wall_x = plan.decomposition.leaves[report.box_id].oriented_box.center().x;
        assert!(r.y_axis.x * -wall_x > 0.99 * wall_x.abs(), "fingers toward the other wall");
        let t = a.object_from_hand.translation;
        assert!((t.z - (0.10 + hand.standoff_m)).abs() < 1e-6, "{t:?}");
        assert!((t.x.abs() - (0.035 + 0.025)).abs() < 1e-6, "25 mm outward of the wall: {t:?}");
    }
    // A hand without the thin-box table aligns them from the side, as before.
    let mut plain = hand.clone();
    plain.thin_boxes = None;
    let side = super::plan(&object, &plain, &PlanParams { boxes: 2, ..PlanParams::default() });
    assert!(side.unwrap().box_reports.iter().all(|r| r.alignment.upright));
}

#[test]
fn counts_past_any_real_use_and_objects_kilometres_across_are_refused() {
    let hand = load_hand("softhand-paper").unwrap();
    let object = lying_box();
    for params in [
        PlanParams { boxes: usize::MAX, ..PlanParams::default() },
        PlanParams { boxes: 1 << 63, ..PlanParams::default() },
        PlanParams { per_box: 1_000_000_000, ..PlanParams::default() },
        PlanParams { method: Method::Surface, surface_points: usize::MAX, ..PlanParams::default() },
    ] {
        let e = plan(&object, &hand, &params).unwrap_err().to_string();
        assert!(e.contains("must be within"), "{e}");
    }
    let huge = object_of(lying_box().points.iter().map(|p| *p * 1e4).collect());
    let e = plan(&huge, &hand, &PlanParams::default()).unwrap_err().to_string();
    assert!(e.contains("larger than any object") && e.contains("--units"), "{e}");
}

#[test]
fn a_refined_round_draws_new_collision_free_poses_around_the_successes() {
    let object = lying_box();
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams { per_box: 60, ..one_box() };
    let first = plan(&object, &hand, &params).unwrap();
    // As if only the poses at the top quarter of the x_t range held.
    let mut x: Vec<f64> = first.grasps.iter().map(|g| g.x_t_m).collect();
    x.sort_by(f64::total_cmp);
    let cut = x[x.len() * 3 / 4];
    let held: Vec<bool> = first.grasps.iter().map(|g| g.x_t_m >= cut).collect();
    let mut proposal = Proposal::default();
    proposal.add_round(&first, &held);
    assert_eq!(proposal.rounds, 1);
    let refined = PlanParams { proposal: Some(std::sync::Arc::new(proposal)), ..params };
    let second = plan(&object, &hand, &refined).unwrap();
    assert_eq!(second, plan(&object, &hand, &refined).unwrap(), "seeded");
    assert_eq!(second.grasps.len(), 60);
    assert_collision_free(&object, &hand, &second);
    assert!(second.grasps.iter().all(|g| first.grasps.iter().all(|f| f.x_t_m != g.x_t_m)));
    // A uniform round puts a quarter there; the kernels (80% of draws) most of theirs.
    let near = second.grasps.iter().filter(|g| g.x_t_m >= cut - 0.01).count();
    assert!(near as f64 > 0.6 * 60.0, "{near} of 60 near the successes");
}
