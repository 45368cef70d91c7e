//! The contact geometry every trial rests on. A fingertip-sized rounded box is put at random
//! near each convex part of a thin-walled object, and parry's distance between the two must
//! stay within what any right answer meets: no more than the distance from the box to the
//! part's nearest vertex, and 0 exactly when the intersection test says the shapes overlap.
//! In f32, parry's GJK broke both on the PaCMan cup's 6 mm wall parts (a fingertip 1.5 mm from
//! a part was put 10 mm away, another inside it was put outside; BENCHMARKS.md, "Simulation in
//! f64"), and fingertips sank through the wall: the simulation runs in f64 for this.

use boxgrasp::input::{LoadOptions, Object, Units};
use boxgrasp_sim::{ObjectBody, SimulationConfig};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::parry::query;
use rapier3d::parry::shape::{Cuboid, RoundCuboid, Shape};
use rapier3d::prelude::{Pose, Real, Rotation, Vector};

#[path = "../../../boxgrasp/tests/support/shared_data.rs"]
mod shared_data;

/// How far off a distance may be, m: parry's f64 GJK is within 20 micrometres on these parts,
/// its f32 GJK was millimetres off.
const TOLERANCE_M: Real = 1e-4;

/// A distal phalanx of the SoftHand: 14 x 32.4 x 19.2 mm with 3 mm rounded edges.
fn fingertip() -> RoundCuboid {
    RoundCuboid {
        inner_shape: Cuboid::new(Vector::new(0.004, 0.0132, 0.0066)),
        border_radius: 0.003,
    }
}

/// Distance from `point` (in the box's frame) to the rounded box, 0 inside it.
fn point_to_round_box(point: Vector, round: &RoundCuboid) -> Real {
    let half = round.inner_shape.half_extents;
    let outside = (point.abs() - half).max(Vector::ZERO);
    (outside.length() - round.border_radius).max(0.0)
}

/// Checks `poses_per_part` fingertip poses around every convex part of `object`'s trial body;
/// returns how many poses were checked and how many of them overlapped the part.
fn check_parts(object: &Object, poses_per_part: usize) -> (usize, usize) {
    let config = SimulationConfig::softhand().unwrap();
    let body = ObjectBody::new(object, &config, None, &mut Vec::new()).unwrap();
    let compound = body.shape.as_compound().expect("a mesh body is a compound of convex parts");
    let tip = fingertip();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut next = || rng.random::<Real>();
    let (mut checked, mut overlapping) = (0, 0);
    for (part_index, (part_pose, part)) in compound.shapes().iter().enumerate() {
        let vertices = part.as_convex_polyhedron().expect("a convex part").points();
        let aabb = part.compute_local_aabb();
        for _ in 0..poses_per_part {
            // Anywhere over the part's box grown by a fingertip, turned at random.
            let u = Vector::new(next(), next(), next());
            let at =
                aabb.mins - Vector::splat(0.01) + u * (aabb.maxs - aabb.mins + Vector::splat(0.02));
            let axis = Vector::new(next() - 0.5, next() - 0.5, next() - 0.5);
            let turn = Rotation::from_scaled_axis(axis.normalize_or_zero() * next() * 6.3);
            let tip_pose = *part_pose * Pose::from_parts(at, turn);
            let distance = query::distance(&tip_pose, &tip as &dyn Shape, part_pose, part.as_ref())
                .unwrap()
                .distance;
            let hit =
                query::intersection_test(&tip_pose, &tip as &dyn Shape, part_pose, part.as_ref())
                    .unwrap()
                    .intersecting;
            let nearest_vertex = vertices
                .iter()
                .map(|&v| point_to_round_box(tip_pose.inverse() * (*part_pose * v), &tip))
                .fold(Real::INFINITY, Real::min);
            let context =
                format!("{}, part {part_index}, fingertip at {tip_pose:?}", object.source);
            assert!(
                distance <= nearest_vertex + TOLERANCE_M,
                "{context}: distance {distance} m, but a vertex of the part is {nearest_vertex} m away"
            );
            if hit {
                assert!(distance <= TOLERANCE_M, "{context}: overlapping, yet {distance} m apart");
                overlapping += 1;
            } else {
                assert!(
                    nearest_vertex > 0.0,
                    "{context}: a vertex inside the fingertip, yet no overlap"
                );
            }
            checked += 1;
        }
    }
    (checked, overlapping)
}

#[test]
fn the_fingertip_distance_to_a_thin_walled_object_is_never_beyond_a_vertex_of_it() {
    let mug = boxgrasp::input::load("builtin:mug", &LoadOptions::default()).unwrap().object;
    let (checked, overlapping) = check_parts(&mug, 400);
    assert!(overlapping > checked / 20 && overlapping < checked, "{overlapping} of {checked}");
    let Some(laser) = shared_data::shared_data("pacman/laser") else { return };
    let cup = laser.join("9_Mug/9_a_Ceramic_mugs/cyl_w_closed_handle.stl");
    let options = LoadOptions { units: Some(Units::Millimetres), ..LoadOptions::default() };
    let cup = boxgrasp::input::load(cup.to_str().unwrap(), &options).unwrap().object;
    check_parts(&cup, 400);
}
