//! Issue 12: grasps from a depth camera's view of an object on a table, among clutter. Every
//! built-in object is rendered from 8 cameras around the table (noise, flying pixels, dropouts,
//! a clutter box and a wall); each scene must give the object's cluster, remove the table, and
//! keep only poses that are near the object, above the table and in space the camera saw. The
//! seen-space check is verified against an independent oracle: rays cast against the scene's
//! true triangles.

use boxgrasp::hand::{HandModel, load_hand};
use boxgrasp::input::{TriMesh, builtin};
use boxgrasp::math::{Pose, Vec3};
use boxgrasp::perception::synthetic::{
    Camera, RenderedScene, SceneSpec, eye_around_table, render_scene,
};
use boxgrasp::perception::{ClusterKind, ObjectChoice, OneSided, SceneParams, analyse_scene};
use boxgrasp::planning::{PlanParams, Rejection};

fn render(name: &str, view: usize, camera: Camera) -> RenderedScene {
    render_scene(&SceneSpec {
        object: builtin(name).unwrap(),
        eye: eye_around_table(view, 8, 0.75, 0.45),
        camera,
        sensor_faults: true,
        clutter: true,
        seed: view as u64,
    })
}

/// Where the ray from `eye` through `p` first hits `mesh`, as a distance from `eye`
/// (Moller-Trumbore against every triangle).
fn first_hit(eye: Vec3, p: Vec3, triangles: &[[Vec3; 3]]) -> f64 {
    let d = (p - eye).normalize();
    let mut nearest = f64::INFINITY;
    for [a, b, c] in triangles {
        let (e1, e2) = (*b - *a, *c - *a);
        let h = d.cross(e2);
        let det = e1.dot(h);
        if det.abs() < 1e-12 {
            continue;
        }
        let s = eye - *a;
        let u = s.dot(h) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t = e2.dot(q) / det;
        if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 {
            nearest = nearest.min(t);
        }
    }
    nearest
}

/// The corners and centre of every hand box at `world_from_hand`.
fn hand_samples(hand: &HandModel, world_from_hand: &Pose) -> Vec<Vec3> {
    let mut samples = Vec::new();
    for b in &hand.boxes {
        let world_from_box = *world_from_hand * b.hand_from_box;
        samples.push(world_from_box.translation);
        for k in 0..8 {
            let sign = |bit: i32| if k & bit == 0 { -1.0 } else { 1.0 };
            samples.push(
                world_from_box
                    .transform_point(b.half_extents * Vec3::new(sign(1), sign(2), sign(4))),
            );
        }
    }
    samples
}

/// The distance from `p` to the nearest hand box at `world_from_hand` (0 inside one).
fn distance_to_hand(hand: &HandModel, world_from_hand: &Pose, p: Vec3) -> f64 {
    hand.boxes
        .iter()
        .map(|b| {
            let local = (*world_from_hand * b.hand_from_box).inverse().transform_point(p);
            (local.abs() - b.half_extents).max(Vec3::ZERO).length()
        })
        .fold(f64::INFINITY, f64::min)
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points
        .iter()
        .fold((Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        })
}

fn triangles(mesh: &TriMesh) -> Vec<[Vec3; 3]> {
    mesh.triangles.iter().map(|t| t.map(|i| mesh.vertices[i as usize])).collect()
}

#[test]
fn every_builtin_from_eight_cameras_gives_its_cluster_and_seen_poses_above_the_table() {
    let hand = load_hand("softhand-paper").unwrap();
    let camera = Camera::kinect(320, 240);
    let params = PlanParams::default();
    let (mut scenes, mut poses, mut unseen) = (0, 0, 0);
    let mut worst_gap = 0.0f64;
    for (name, _) in boxgrasp::input::BUILTINS {
        for view in 0..8 {
            let rendered = render(name, view, camera);
            let scene = analyse_scene(&rendered.cloud, &SceneParams::default())
                .unwrap_or_else(|e| panic!("{name} view {view}: {e}"));
            // The table: z = 0 in the world, which is the cloud's frame here.
            let plane = scene.support.plane;
            assert!(plane.normal.dot(Vec3::Z) > 0.999, "{name} view {view}: {plane:?}");
            assert!(plane.offset_m.abs() < 0.005, "{name} view {view}: {plane:?}");
            // The object's cluster is found: an object cluster lying on the object.
            let (lo, hi) = bounds(&rendered.object.vertices);
            let on_object = |c: &boxgrasp::perception::Cluster| {
                c.points
                    .iter()
                    .filter(|p| {
                        p.cmpge(lo - Vec3::splat(0.01)).all()
                            && p.cmple(hi + Vec3::splat(0.01)).all()
                    })
                    .count()
            };
            let ids = scene.choose(ObjectChoice::All).unwrap();
            let cluster =
                ids.iter().map(|&id| &scene.clusters[id]).max_by_key(|c| on_object(c)).unwrap();
            assert!(
                on_object(cluster) as f64 >= 0.95 * cluster.points.len() as f64,
                "{name} view {view}: {} of the object cluster's {} points are on the object",
                on_object(cluster),
                cluster.points.len()
            );
            assert!(
                cluster.points.iter().all(|p| p.z > 0.005),
                "{name} view {view}: table points kept"
            );
            // The wall is found and is not an object.
            assert!(
                scene.clusters.iter().any(|c| c.kind == ClusterKind::TooLarge),
                "{name} view {view}"
            );

            let (_, plan) =
                scene.plan(cluster.id, &hand, &params, OneSided::Extend, false).unwrap();
            unseen += plan.rejected(Rejection::UnseenSpace) + plan.rejected(Rejection::NoSeenRange);
            let mut world = triangles(&rendered.object);
            world.extend_from_slice(&rendered.surroundings);
            let eye = rendered.world_from_camera.translation;
            let object_points = boxgrasp::input::sample_surface(&rendered.object, 20_000, 0);
            for grasp in plan.grasps.iter().step_by(7) {
                let samples = hand_samples(&hand, &grasp.object_from_hand);
                assert!(
                    samples.iter().all(|p| p.z > -0.005),
                    "{name} view {view}: grasp {} under the table",
                    grasp.id
                );
                for p in &samples {
                    let hit = first_hit(eye, *p, &world);
                    let depth = (*p - eye).length();
                    // 3 cm: the seen-space margin (1 cm) plus depth noise at a metre.
                    assert!(
                        depth <= hit + 0.03,
                        "{name} view {view}: grasp {} reaches {:.3} m behind a surface",
                        grasp.id,
                        depth - hit
                    );
                }
                let gap = object_points
                    .iter()
                    .map(|q| distance_to_hand(&hand, &grasp.object_from_hand, *q))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    gap < 0.02,
                    "{name} view {view}: grasp {} is {gap:.3} m from the object",
                    grasp.id
                );
                worst_gap = worst_gap.max(gap);
            }
            scenes += 1;
            poses += plan.grasps.len();
        }
    }
    eprintln!(
        "{scenes} scenes, {poses} poses kept, {unseen} rejected as unseen, the farthest checked \
         pose {worst_gap:.4} m from the object"
    );
    assert!(poses > 0 && unseen > 0);
}
