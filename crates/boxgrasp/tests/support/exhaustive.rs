//! The reference the minimum-volume fit is measured against: an exhaustive search over the
//! direction of one box axis. For each direction the best box with an axis along it is found
//! exactly (project every convex-hull vertex, 2D hull, rotating calipers), so searching the
//! direction sphere searches all boxes. `samples` directions on a Fibonacci hemisphere, then a
//! pattern search (steps 0.02 rad down to 1e-6 rad) from the best 12 of them.
#![allow(dead_code)]

use boxgrasp::geometry::{convex_hull, convex_hull_2d, min_area_rectangle};
use boxgrasp::math::{Quat, Real, Vec2, Vec3};

/// The smallest box volume the exhaustive search finds for `points`, m^3.
pub fn exhaustive_min_volume(points: &[Vec3], samples: usize) -> Real {
    let (lo, hi) =
        points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let center = (lo + hi) * 0.5;
    let local: Vec<Vec3> = points.iter().map(|p| *p - center).collect();
    let vertices = convex_hull(&local).expect("a 3D cloud").vertices;
    let volume_along = |d: Vec3| -> Real {
        let (u, w) = d.any_orthonormal_pair();
        let projected: Vec<Vec2> = vertices.iter().map(|v| Vec2::new(v.dot(u), v.dot(w))).collect();
        let area = min_area_rectangle(&convex_hull_2d(&projected)).unwrap().area();
        let (a, b) = vertices.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| {
            (a.min(v.dot(d)), b.max(v.dot(d)))
        });
        area * (b - a)
    };
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut sampled: Vec<(Real, Vec3)> = (0..samples)
        .map(|i| {
            let z = 1.0 - (i as Real + 0.5) / samples as Real; // (0, 1]: the upper hemisphere
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as Real;
            let d = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            (volume_along(d), d)
        })
        .collect();
    sampled.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = Real::INFINITY;
    for &(start_volume, start) in sampled.iter().take(12) {
        let (mut volume, mut d) = (start_volume, start);
        let mut step = 0.02;
        while step > 1e-6 {
            let (u, w) = d.any_orthonormal_pair();
            let better = [(u, step), (u, -step), (w, step), (w, -step)]
                .into_iter()
                .map(|(axis, angle)| (Quat::from_axis_angle(axis, angle) * d).normalize())
                .map(|c| (volume_along(c), c))
                .filter(|(v, _)| *v < volume)
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match better {
                Some((v, c)) => (volume, d) = (v, c),
                None => step *= 0.5,
            }
        }
        best = best.min(volume);
    }
    best
}
