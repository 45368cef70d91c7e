//! The default plan on the PaCMan laser scans of the paper's objects (pot, mug, plate, kettle):
//! 200 poses, or fewer with the reasons counted, and every pose collision-free by brute force.

use boxgrasp::hand::load_hand;
use boxgrasp::input::{self, LoadOptions, Units, UpAxis};
use boxgrasp::planning::{self, PlanParams, Rejection, brute_force_check};

use crate::support::shared_data;

const OBJECTS: [&str; 4] = [
    "11_Pot_with_lid/pot",
    "9_Mug/9_a_Ceramic_mugs/cyl_w_closed_handle",
    "14_Plates/plain_ceramic_plate",
    "15_Kettle/kettle",
];

#[test]
fn the_default_plan_gives_200_poses_or_says_why_fewer() {
    let hand = load_hand("softhand-paper").unwrap();
    let Some(laser) = shared_data::shared_data("pacman/laser") else { return };
    for name in OBJECTS {
        let path = laser.join(format!("{name}.ply"));
        let options =
            LoadOptions { units: Some(Units::Millimetres), up: UpAxis::Auto, ..Default::default() };
        let object = input::load(path.to_str().unwrap(), &options).unwrap().object;
        let params = PlanParams::default();
        let plan = planning::plan(&object, &hand, &params).unwrap();
        eprintln!(
            "{name}: {} points, {} boxes, {} poses, {:?}",
            object.points.len(),
            plan.decomposition.leaves.len(),
            plan.grasps.len(),
            plan.rejections
        );
        assert_eq!(plan.poses_wanted, 200);
        let missing: u64 =
            [Rejection::NoCollisionFreeRange, Rejection::TriesExhausted, Rejection::TooFewBoxes]
                .iter()
                .map(|r| plan.rejected(*r))
                .sum();
        assert_eq!(
            plan.grasps.len() as u64 + missing,
            200,
            "{name}: every missing pose has a reason"
        );
        assert!(!plan.grasps.is_empty(), "{name}: {:?}", plan.rejections);
        for g in &plan.grasps {
            let verdict = brute_force_check(
                &object.points,
                object.up,
                object.support_height_m,
                &hand,
                &g.object_from_hand,
            );
            assert_eq!(verdict, None, "{name}: grasp {} collides", g.id);
        }
    }
}
