//! Test clouds made in code (seeded): a pot with a long handle, a box, random blobs, and exact
//! CAD-like shapes.
#![allow(dead_code)]

use boxgrasp::math::Vec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A saucepan: the surface of an open cylinder (radius 0.1 m, height 0.12 m, with its bottom)
/// and a solid 0.16 x 0.025 x 0.02 m handle sticking out along +x at mid-height; `n` points.
pub fn pot_with_handle(n: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (radius, height) = (0.1, 0.12);
    let handle_points = n / 6;
    let mut points = Vec::with_capacity(n);
    for _ in 0..n - handle_points {
        let angle = rng.random_range(0.0..std::f64::consts::TAU);
        if rng.random_bool(0.7) {
            let z = rng.random_range(0.0..height);
            points.push(Vec3::new(radius * angle.cos(), radius * angle.sin(), z));
        } else {
            let r = radius * rng.random::<f64>().sqrt();
            points.push(Vec3::new(r * angle.cos(), r * angle.sin(), 0.0));
        }
    }
    for _ in 0..handle_points {
        points.push(Vec3::new(
            rng.random_range(radius..radius + 0.16),
            rng.random_range(-0.0125..0.0125),
            rng.random_range(0.05..0.07),
        ));
    }
    points
}

/// Points on the surface of a `size` box centred at the origin, `n` of them.
pub fn box_surface(size: Vec3, n: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let half = size * 0.5;
    (0..n)
        .map(|_| {
            let mut p = Vec3::new(
                rng.random_range(-half.x..=half.x),
                rng.random_range(-half.y..=half.y),
                rng.random_range(-half.z..=half.z),
            );
            let k = rng.random_range(0..3usize);
            p[k] = if rng.random_bool(0.5) { half[k] } else { -half[k] };
            p
        })
        .collect()
}

/// Exact, CAD-like clouds: every face a plane the points lie on exactly (equal coordinates),
/// axis-aligned, as a CAD export or a built-in object gives them (issue 15). Metres.
pub mod exact {
    use boxgrasp::math::Vec3;
    use std::f64::consts::{PI, TAU};

    /// `lo + (hi - lo) * k / steps` for `k = 0..=steps`, the last exactly `hi`.
    fn ticks(lo: f64, hi: f64, steps: usize) -> impl Iterator<Item = f64> {
        (0..=steps)
            .map(move |k| if k == steps { hi } else { lo + (hi - lo) * k as f64 / steps as f64 })
    }

    /// A grid on the six faces of the box from `lo` to `hi`, about `step` apart.
    pub fn box_faces(lo: Vec3, hi: Vec3, step: f64) -> Vec<Vec3> {
        let steps = ((hi - lo) / step).ceil().max(Vec3::ONE);
        let (nx, ny, nz) = (steps.x as usize, steps.y as usize, steps.z as usize);
        let mut points = Vec::new();
        for x in ticks(lo.x, hi.x, nx) {
            for y in ticks(lo.y, hi.y, ny) {
                for z in ticks(lo.z, hi.z, nz) {
                    let on_face =
                        [x == lo.x || x == hi.x, y == lo.y || y == hi.y, z == lo.z || z == hi.z];
                    if on_face.contains(&true) {
                        points.push(Vec3::new(x, y, z));
                    }
                }
            }
        }
        points
    }

    /// A 10 cm cube.
    pub fn cube() -> Vec<Vec3> {
        box_faces(Vec3::ZERO, Vec3::splat(0.1), 0.01)
    }

    /// A 20 x 10 cm plate, 2 mm thick.
    pub fn thin_plate() -> Vec<Vec3> {
        box_faces(Vec3::ZERO, Vec3::new(0.2, 0.1, 0.002), 0.005)
    }

    /// An L: a 12 x 3 cm foot and a 3 x 9 cm leg, both 2 cm thick.
    pub fn l_shape() -> Vec<Vec3> {
        let mut points = box_faces(Vec3::ZERO, Vec3::new(0.12, 0.03, 0.02), 0.005);
        points.extend(box_faces(Vec3::ZERO, Vec3::new(0.03, 0.09, 0.02), 0.005));
        points
    }

    /// A cylinder of `segments` sides (radius, height in metres) with flat caps: its rings at
    /// the caps and the wall share their z exactly.
    pub fn cylinder_about(radius: f64, height: f64, segments: usize) -> Vec<Vec3> {
        let mut points = Vec::new();
        for k in 0..segments {
            let (s, c) = (TAU * k as f64 / segments as f64).sin_cos();
            for z in ticks(0.0, height, 10) {
                points.push(Vec3::new(radius * c, radius * s, z));
            }
            for r in ticks(0.0, radius, 4).take(4) {
                points.push(Vec3::new(r * c, r * s, 0.0));
                points.push(Vec3::new(r * c, r * s, height));
            }
        }
        points
    }

    /// A cylinder 8 cm across and 10 cm high, 48 sides.
    pub fn cylinder() -> Vec<Vec3> {
        cylinder_about(0.04, 0.1, 48)
    }

    /// A mug: the cylinder and a D-shaped handle in the xz plane, 12 mm wide, out to x = 8.5 cm.
    pub fn mug() -> Vec<Vec3> {
        let mut points = cylinder();
        let (reach_x, middle_z) = (0.052, 0.055);
        for k in 0..=30 {
            let angle = PI / 2.0 - PI * k as f64 / 30.0;
            for radius in [0.024, 0.033] {
                for y in [-0.006, 0.0, 0.006] {
                    points.push(Vec3::new(
                        reach_x + radius * angle.cos(),
                        y,
                        middle_z + radius * angle.sin(),
                    ));
                }
            }
        }
        points
    }
}
