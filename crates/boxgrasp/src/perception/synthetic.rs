//! Synthetic depth frames for tests and benchmarks: a mesh standing on a table, a clutter box
//! beside it and a wall behind it, seen by a pinhole depth camera through a z-buffer, with the
//! faults of a real structured-light sensor: depth noise growing with depth (Nguyen, Izadi,
//! Lovell 2012, "Modeling Kinect sensor noise": sigma_z = 1.2 mm + 1.9 mm (z - 0.4 m)^2),
//! flying pixels at depth edges, no return at grazing angles or off the table.
//!
//! World frame: the table top is z = 0, the object centred on the origin, standing on it.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::input::{TriMesh, Units};
use crate::math::{Mat3, Pose, Vec3};
use crate::perception::SensorCloud;

/// A pinhole depth camera: image size and intrinsics, pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Image columns.
    pub width: usize,
    /// Image rows.
    pub height: usize,
    /// Focal length along u, pixels.
    pub fx: f64,
    /// Focal length along v, pixels.
    pub fy: f64,
    /// Principal point's u, pixels.
    pub cx: f64,
    /// Principal point's v, pixels.
    pub cy: f64,
}

impl Camera {
    /// A 640 x 480 Kinect-like camera (focal length 525 px, 62 x 49 degree view), or the same
    /// view at another resolution.
    pub fn kinect(width: usize, height: usize) -> Camera {
        let scale = width as f64 / 640.0;
        Camera {
            width,
            height,
            fx: 525.0 * scale,
            fy: 525.0 * scale,
            cx: (width as f64 - 1.0) / 2.0,
            cy: (height as f64 - 1.0) / 2.0,
        }
    }
}

/// What to render.
#[derive(Clone, Debug)]
pub struct SceneSpec {
    /// The object, metres, its up along +z (it is moved to stand centred on the origin).
    pub object: TriMesh,
    /// The camera's position in the world, metres; it looks at the object's centre.
    pub eye: Vec3,
    /// Image size and intrinsics of the rendering camera.
    pub camera: Camera,
    /// Depth noise, flying pixels and dropouts.
    pub sensor_faults: bool,
    /// A 6 x 6 x 10 cm box 30 cm to the object's side, and a wall 45 cm behind it.
    pub clutter: bool,
    /// Seed of the sensor faults' noise: the same seed, the same cloud.
    pub seed: u64,
}

/// A rendered frame and its ground truth.
#[derive(Clone, Debug)]
pub struct RenderedScene {
    /// The organised cloud in the world frame, its VIEWPOINT the camera.
    pub cloud: SensorCloud,
    /// The object as placed in the world frame.
    pub object: TriMesh,
    /// The table, clutter box and wall, world frame.
    pub surroundings: Vec<[Vec3; 3]>,
    /// The camera's optical frame (z forward, x right, y down) in the world, the true pose.
    pub world_from_camera: Pose,
}

/// Camera `index` of `count` on a circle of `radius_m` around the object, `height_m` above the
/// table.
pub fn eye_around_table(index: usize, count: usize, radius_m: f64, height_m: f64) -> Vec3 {
    let angle = std::f64::consts::TAU * index as f64 / count.max(1) as f64;
    Vec3::new(radius_m * angle.cos(), radius_m * angle.sin(), height_m)
}

/// Render `spec` into an organised cloud in the world frame.
pub fn render_scene(spec: &SceneSpec) -> RenderedScene {
    let object = standing_on_origin(&spec.object);
    let (lo, hi) = bounds(&object.vertices);
    let target = Vec3::new(0.0, 0.0, 0.5 * (lo.z + hi.z));
    let forward = (target - spec.eye).normalize();
    let right = forward.cross(Vec3::Z).normalize();
    let down = forward.cross(right);
    let world_from_camera = Pose::from_axes(Mat3::from_cols(right, down, forward), spec.eye);

    let mut triangles: Vec<[Vec3; 3]> =
        object.triangles.iter().map(|t| t.map(|i| object.vertices[i as usize])).collect();
    let surroundings = surroundings(&object, forward, spec.clutter);
    triangles.extend_from_slice(&surroundings);

    let camera = spec.camera;
    let camera_from_world = world_from_camera.inverse();
    let mut depth = vec![f64::INFINITY; camera.width * camera.height];
    let mut facing = vec![1.0f64; camera.width * camera.height];
    for t in &triangles {
        rasterize(t, &camera, &camera_from_world, &mut depth, &mut facing);
    }

    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut points = vec![Vec3::NAN; depth.len()];
    for v in 0..camera.height {
        for u in 0..camera.width {
            let i = v * camera.width + u;
            let mut z = depth[i];
            if !z.is_finite() {
                continue;
            }
            if spec.sensor_faults {
                // No return at grazing angles (beyond 80 degrees) half the time, and 0.2% at random.
                let grazing = facing[i] < 0.17 && rng.random_bool(0.5);
                if grazing || rng.random_bool(0.002) {
                    continue;
                }
                // A flying pixel: half of the pixels at a depth edge take a depth between its
                // two sides.
                let farthest = neighbours(u, v, &camera)
                    .map(|j| depth[j])
                    .filter(|d| d.is_finite())
                    .fold(z, f64::max);
                if farthest - z > 0.03 && rng.random_bool(0.5) {
                    z += rng.random_range(0.0..1.0) * (farthest - z);
                }
                let sigma = 0.0012 + 0.0019 * (z - 0.4).powi(2);
                z += sigma * standard_normal(&mut rng);
            }
            let p_camera = Vec3::new(
                (u as f64 - camera.cx) / camera.fx * z,
                (v as f64 - camera.cy) / camera.fy * z,
                z,
            );
            points[i] = world_from_camera.transform_point(p_camera);
        }
    }
    RenderedScene {
        cloud: SensorCloud {
            source: "synthetic".to_string(),
            points,
            organised: Some((camera.width, camera.height)),
            cloud_from_camera: world_from_camera,
            cloud_from_world: Some(Pose::IDENTITY),
            units: Units::Metres,
            units_given: true,
        },
        object,
        surroundings,
        world_from_camera,
    }
}

/// The table (1.6 m square; beyond it the camera gets no return) and, with `clutter`, a box
/// beside the object and a wall behind it, as seen along `forward`.
fn surroundings(object: &TriMesh, forward: Vec3, clutter: bool) -> Vec<[Vec3; 3]> {
    let mut triangles = tiles(Vec3::new(-0.8, -0.8, 0.0), Vec3::X * 1.6, Vec3::Y * 1.6);
    if clutter {
        let (lo, hi) = bounds(&object.vertices);
        let side = Vec3::new(-forward.y, forward.x, 0.0).normalize();
        let away = Vec3::new(forward.x, forward.y, 0.0).normalize();
        let radius = 0.5 * (hi - lo).truncate().max_element();
        triangles.extend(cuboid(side * (radius + 0.12), Vec3::new(0.03, 0.03, 0.05), away));
        let wall_base = away * (radius + 0.45) - side * 0.8;
        triangles.extend(tiles(wall_base, side * 1.6, Vec3::Z * 0.8));
    }
    triangles
}

/// [`quad`] as 10 cm tiles: the rasterizer drops a triangle that reaches behind the camera, and
/// must drop only the tiles that do, not the whole table.
fn tiles(corner: Vec3, a: Vec3, b: Vec3) -> Vec<[Vec3; 3]> {
    let (na, nb) = ((a.length() / 0.1).ceil().max(1.0), (b.length() / 0.1).ceil().max(1.0));
    let (da, db) = (a / na, b / nb);
    let mut triangles = Vec::new();
    for i in 0..na as usize {
        for j in 0..nb as usize {
            triangles.extend(quad(corner + da * i as f64 + db * j as f64, da, db));
        }
    }
    triangles
}

/// A standard normal draw (Box-Muller).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The 4-neighbours of pixel `(u, v)` inside the image, as indices.
fn neighbours(u: usize, v: usize, camera: &Camera) -> impl Iterator<Item = usize> {
    let (w, h) = (camera.width, camera.height);
    [(u.wrapping_sub(1), v), (u + 1, v), (u, v.wrapping_sub(1)), (u, v + 1)]
        .into_iter()
        .filter(move |&(x, y)| x < w && y < h)
        .map(move |(x, y)| y * w + x)
}

/// Z-buffer one triangle: per covered pixel centre, the depth interpolated perspective-correctly
/// (1/z is linear in the image) and the cosine between the face and the view ray.
fn rasterize(
    t: &[Vec3; 3],
    camera: &Camera,
    camera_from_world: &Pose,
    depth: &mut [f64],
    facing: &mut [f64],
) {
    let c = t.map(|p| camera_from_world.transform_point(p));
    if c.iter().any(|p| p.z < 0.05) {
        return; // behind or at the camera: no scene here crosses the near plane
    }
    let normal = (c[1] - c[0]).cross(c[2] - c[0]).normalize_or_zero();
    let s = c.map(|p| (camera.fx * p.x / p.z + camera.cx, camera.fy * p.y / p.z + camera.cy));
    let area = (s[1].0 - s[0].0) * (s[2].1 - s[0].1) - (s[2].0 - s[0].0) * (s[1].1 - s[0].1);
    if area.abs() < 1e-12 {
        return;
    }
    let (min_u, max_u) = (
        s.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        s.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
    );
    let (min_v, max_v) = (
        s.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
        s.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
    );
    let u0 = min_u.ceil().max(0.0) as usize;
    let v0 = min_v.ceil().max(0.0) as usize;
    let u1 = (max_u.floor().min(camera.width as f64 - 1.0)).max(-1.0);
    let v1 = (max_v.floor().min(camera.height as f64 - 1.0)).max(-1.0);
    if u1 < 0.0 || v1 < 0.0 {
        return;
    }
    for v in v0..=v1 as usize {
        for u in u0..=u1 as usize {
            let (x, y) = (u as f64, v as f64);
            let edge =
                |a: (f64, f64), b: (f64, f64)| (b.0 - a.0) * (y - a.1) - (x - a.0) * (b.1 - a.1);
            let w = [edge(s[1], s[2]) / area, edge(s[2], s[0]) / area, edge(s[0], s[1]) / area];
            if w.iter().any(|w| *w < 0.0) {
                continue;
            }
            let z = 1.0 / (w[0] / c[0].z + w[1] / c[1].z + w[2] / c[2].z);
            let i = v * camera.width + u;
            if z < depth[i] {
                depth[i] = z;
                let ray = Vec3::new((x - camera.cx) / camera.fx, (y - camera.cy) / camera.fy, 1.0)
                    .normalize();
                facing[i] = normal.dot(ray).abs();
            }
        }
    }
}

/// Two triangles spanning `corner + a s + b t`, s, t in [0, 1].
fn quad(corner: Vec3, a: Vec3, b: Vec3) -> [[Vec3; 3]; 2] {
    [[corner, corner + a, corner + a + b], [corner, corner + a + b, corner + b]]
}

/// The 12 triangles of a box standing on the table at `base` (its bottom centre), half extents
/// `half`, its x along `x_axis` (horizontal).
fn cuboid(base: Vec3, half: Vec3, x_axis: Vec3) -> Vec<[Vec3; 3]> {
    let y_axis = Vec3::Z.cross(x_axis);
    let (x, y, z) = (x_axis * half.x, y_axis * half.y, Vec3::Z * half.z);
    let c = base + z;
    let faces = [(x, y, z), (-x, y, z), (y, z, x), (-y, z, x), (z, x, y), (-z, x, y)];
    faces.iter().flat_map(|&(n, a, b)| quad(c + n - a - b, a * 2.0, b * 2.0)).collect()
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points
        .iter()
        .fold((Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        })
}

/// `mesh` moved so that its lowest point is on z = 0 and its bounds are centred on the z axis.
fn standing_on_origin(mesh: &TriMesh) -> TriMesh {
    let (lo, hi) = bounds(&mesh.vertices);
    let shift = Vec3::new(-0.5 * (lo.x + hi.x), -0.5 * (lo.y + hi.y), -lo.z);
    TriMesh {
        vertices: mesh.vertices.iter().map(|v| *v + shift).collect(),
        triangles: mesh.triangles.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clean_frame_sees_the_table_at_the_right_depth() {
        let object = crate::input::builtin("mug").unwrap();
        let scene = render_scene(&SceneSpec {
            object,
            eye: Vec3::new(-0.7, 0.0, 0.4),
            camera: Camera::kinect(160, 120),
            sensor_faults: false,
            clutter: false,
            seed: 0,
        });
        let cloud = &scene.cloud;
        assert_eq!(cloud.points.len(), 160 * 120);
        let finite: Vec<&Vec3> = cloud.points.iter().filter(|p| p.is_finite()).collect();
        // The table fills the lower part of the view; the upper part looks past its far edge.
        assert!(finite.len() > 160 * 120 / 3 && finite.len() < 160 * 120, "{}", finite.len());
        assert!(finite.iter().all(|p| p.z > -1e-9), "nothing below the table top");
        let on_object = finite.iter().filter(|p| p.z > 0.005).count();
        assert!(on_object > 100, "{on_object}");
        // The mug is 10 cm tall.
        let top = finite.iter().map(|p| p.z).fold(0.0, f64::max);
        assert!((top - 0.10).abs() < 0.003, "{top}");
    }
}
