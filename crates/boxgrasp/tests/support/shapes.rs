//! Test clouds made in code (seeded): a pot with a long handle, a box, random blobs.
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
