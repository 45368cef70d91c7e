//! Issue 12: grasps from a depth camera's view of an object on a table, among clutter. Every
//! built-in object is rendered from 8 cameras around the table (noise, flying pixels, dropouts,
//! a clutter box and a wall); each scene must give the object's cluster, remove the table, and
//! keep only poses that are near the object, above the table and in space the camera saw. The
//! seen-space check is verified against an independent oracle: rays cast against the scene's
//! true triangles.

use boxgrasp::hand::{HandModel, load_hand};
use boxgrasp::input::{LoadOptions, TriMesh, Units, UpAxis, builtin};
use boxgrasp::math::{Pose, Quat, Vec3};
use boxgrasp::perception::synthetic::{Camera, SceneSpec, eye_around_table, render_scene};

use crate::support::pacman;
use boxgrasp::perception::{ClusterKind, ObjectChoice, OneSided, SceneParams, analyse_scene};
use boxgrasp::planning::{PlanParams, Rejection};

/// A scene's true triangles, sorted along a Morton curve and grouped in runs of 32 under a
/// bounding box each, so that a ray tests only the runs whose box it crosses.
struct SceneTriangles {
    triangles: Vec<[Vec3; 3]>,
    runs: Vec<(Vec3, Vec3)>,
}

const RUN: usize = 32;

impl SceneTriangles {
    fn new(mut triangles: Vec<[Vec3; 3]>) -> Self {
        let centre = |t: &[Vec3; 3]| (t[0] + t[1] + t[2]) / 3.0;
        let (lo, hi) = bounds(&triangles.iter().map(centre).collect::<Vec<_>>());
        let morton = |t: &[Vec3; 3]| {
            let q = (centre(t) - lo) / (hi - lo).max(Vec3::splat(1e-9)) * 1023.0;
            let q = q.to_array().map(|c| c as u32);
            (0..10).fold(0u32, |code, bit| {
                (0..3).fold(code, |code, axis| code | ((q[axis] >> bit & 1) << (3 * bit + axis)))
            })
        };
        triangles.sort_by_cached_key(morton);
        // Padded, so that a run lying in a plane (the table) still has a box a ray can enter.
        let pad = Vec3::splat(1e-6);
        let runs = triangles
            .chunks(RUN)
            .map(|run| bounds(run.as_flattened()))
            .map(|(lo, hi)| (lo - pad, hi + pad))
            .collect();
        SceneTriangles { triangles, runs }
    }

    /// Where the ray from `eye` through `p` first hits a triangle, as a distance from `eye`
    /// (Moller-Trumbore against every triangle of every run whose box the ray crosses).
    fn first_hit(&self, eye: Vec3, p: Vec3) -> f64 {
        let d = (p - eye).normalize();
        let inverse = d.recip();
        let mut nearest = f64::INFINITY;
        for (run, (lo, hi)) in self.runs.iter().enumerate() {
            // The slab test: where the ray enters and leaves the run's box.
            let (t0, t1) = ((*lo - eye) * inverse, (*hi - eye) * inverse);
            let (enter, leave) = (t0.min(t1).max_element(), t0.max(t1).min_element());
            if enter > leave + 1e-9 || leave < 0.0 || enter > nearest {
                continue;
            }
            let end = (run * RUN + RUN).min(self.triangles.len());
            for triangle in &self.triangles[run * RUN..end] {
                nearest = nearest.min(ray_hit(eye, d, triangle));
            }
        }
        nearest
    }

    /// The same against every triangle: the check of the runs.
    fn first_hit_of_all(&self, eye: Vec3, p: Vec3) -> f64 {
        let d = (p - eye).normalize();
        self.triangles.iter().map(|t| ray_hit(eye, d, t)).fold(f64::INFINITY, f64::min)
    }
}

/// Where the ray `eye + t d` crosses the triangle (Moller-Trumbore), or infinity.
fn ray_hit(eye: Vec3, d: Vec3, [a, b, c]: &[Vec3; 3]) -> f64 {
    let (e1, e2) = (*b - *a, *c - *a);
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() < 1e-12 {
        return f64::INFINITY;
    }
    let s = eye - *a;
    let u = s.dot(h) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let t = e2.dot(q) / det;
    if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 { t } else { f64::INFINITY }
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

/// The distance from the nearest of `points` to the nearest hand box at `world_from_hand` (0
/// inside one), stopping at the first point within 1 mm: the worst gap is far more.
fn gap_to_hand(hand: &HandModel, world_from_hand: &Pose, points: &[Vec3]) -> f64 {
    let box_from_world: Vec<_> =
        hand.boxes.iter().map(|b| (*world_from_hand * b.hand_from_box).inverse()).collect();
    let centres: Vec<_> = hand
        .boxes
        .iter()
        .map(|b| world_from_hand.transform_point(b.hand_from_box.translation))
        .collect();
    let mut gap = f64::INFINITY;
    for p in points {
        for ((b, box_from_world), centre) in hand.boxes.iter().zip(&box_from_world).zip(&centres) {
            // No nearer than the box's bounding sphere: skip it when that is no nearer.
            if (*p - *centre).length() - b.half_extents.length() >= gap {
                continue;
            }
            let local = box_from_world.transform_point(*p);
            gap = gap.min((local.abs() - b.half_extents).max(Vec3::ZERO).length());
        }
        if gap < 0.001 {
            break;
        }
    }
    gap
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

/// What the scenes of one run gave.
#[derive(Default)]
struct Counts {
    scenes: usize,
    found: usize,
    poses: usize,
    unseen: u64,
    checked: usize,
    worst_gap_m: f64,
    /// Scenes whose object was too flat to stand out of the table, by name.
    too_flat: Vec<String>,
}

/// Render `object` (metres, up +z) from 8 cameras and check every scene as the module says.
fn check_scenes(name: &str, object: &TriMesh, camera: Camera, counts: &mut Counts) {
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams::default();
    for view in 0..8 {
        let rendered = render_scene(&SceneSpec {
            object: object.clone(),
            eye: eye_around_table(view, 8, 0.75, 0.45),
            camera,
            sensor_faults: true,
            clutter: true,
            seed: view as u64,
        });
        counts.scenes += 1;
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
                    p.cmpge(lo - Vec3::splat(0.01)).all() && p.cmple(hi + Vec3::splat(0.01)).all()
                })
                .count()
        };
        let ids = scene.choose(ObjectChoice::All).unwrap();
        let cluster =
            ids.iter().map(|&id| &scene.clusters[id]).max_by_key(|c| on_object(c)).unwrap();
        // An object no taller than twice the plane threshold (2 cm) lies in the table's band.
        if hi.z - lo.z < 0.02 && on_object(cluster) == 0 {
            counts.too_flat.push(format!("{name} ({:.1} mm high)", (hi.z - lo.z) * 1e3));
            continue;
        }
        assert!(
            on_object(cluster) as f64 >= 0.95 * cluster.points.len() as f64,
            "{name} view {view}: {} of the object cluster's {} points are on the object; clusters \
             (kind, points, centroid, size) {:?}",
            on_object(cluster),
            cluster.points.len(),
            scene
                .clusters
                .iter()
                .map(|c| (c.kind, c.points.len(), c.centroid, c.size_m))
                .collect::<Vec<_>>()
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

        let (_, plan) = scene.plan(cluster.id, &hand, &params, OneSided::AsSeen, false).unwrap();
        counts.unseen +=
            plan.rejected(Rejection::UnseenSpace) + plan.rejected(Rejection::NoSeenRange);
        let mut world = triangles(&rendered.object);
        world.extend_from_slice(&rendered.surroundings);
        let world = SceneTriangles::new(world);
        let eye = rendered.world_from_camera.translation;
        let object_points = boxgrasp::input::sample_surface(&rendered.object, 20_000, 0);
        for (k, grasp) in plan.grasps.iter().step_by(7).enumerate() {
            let samples = hand_samples(&hand, &grasp.object_from_hand);
            if k == 0 {
                // The runs against every triangle, for the hand boxes' centres.
                for p in samples.iter().step_by(9) {
                    assert_eq!(world.first_hit(eye, *p), world.first_hit_of_all(eye, *p));
                }
            }
            assert!(
                samples.iter().all(|p| p.z > -0.005),
                "{name} view {view}: grasp {} under the table",
                grasp.id
            );
            for p in &samples {
                let hit = world.first_hit(eye, *p);
                let depth = (*p - eye).length();
                // 3 cm: the seen-space margin (1 cm) plus depth noise at a metre.
                assert!(
                    depth <= hit + 0.03,
                    "{name} view {view}: grasp {} reaches {:.3} m behind a surface",
                    grasp.id,
                    depth - hit
                );
            }
            let gap = gap_to_hand(&hand, &grasp.object_from_hand, &object_points);
            assert!(
                gap < 0.02,
                "{name} view {view}: grasp {} is {gap:.3} m from the object",
                grasp.id
            );
            counts.worst_gap_m = counts.worst_gap_m.max(gap);
            counts.checked += 1;
        }
        counts.found += 1;
        counts.poses += plan.grasps.len();
    }
}

#[test]
fn every_builtin_from_eight_cameras_gives_its_cluster_and_seen_poses_above_the_table() {
    let mut counts = Counts::default();
    for (name, _) in boxgrasp::input::BUILTINS {
        check_scenes(name, &builtin(name).unwrap(), Camera::kinect(320, 240), &mut counts);
    }
    report("built-in", &counts);
    assert!(counts.poses > 0 && counts.unseen > 0);
}

/// The same on every PaCMan scan, each standing in its resting pose (skipped without the data).
#[test]
fn every_pacman_scan_from_eight_cameras() {
    let scans = pacman::laser_objects();
    let mut counts = Counts::default();
    for (name, path) in &scans {
        let options = LoadOptions {
            units: Some(Units::Millimetres),
            up: UpAxis::Auto,
            ..LoadOptions::default()
        };
        let object = boxgrasp::input::load(path.to_str().unwrap(), &options).unwrap().object;
        let up_to_z = Quat::from_rotation_arc(object.up, Vec3::Z);
        let mesh = object.mesh.unwrap();
        let mesh = TriMesh {
            vertices: mesh.vertices.iter().map(|v| up_to_z * *v).collect(),
            triangles: mesh.triangles,
        };
        check_scenes(name, &mesh, Camera::kinect(320, 240), &mut counts);
    }
    if !scans.is_empty() {
        report("PaCMan", &counts);
    }
}

fn report(what: &str, c: &Counts) {
    eprintln!(
        "{what}: {} scenes, the object found in {}, {} poses kept, {} rejected for unseen space; \
         {} poses checked against the scene's triangles: none under the table, none behind a \
         surface, the farthest {:.1} mm from the object; too flat to find: {:?}",
        c.scenes,
        c.found,
        c.poses,
        c.unseen,
        c.checked,
        c.worst_gap_m * 1e3,
        c.too_flat
    );
}
