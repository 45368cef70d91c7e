//! The reference the minimum-volume fit is measured against: an exhaustive search over the
//! direction of one box axis. For each direction the best box with an axis along it is found
//! exactly (project the points, 2D hull, the best rectangle over the hull's edge directions), so
//! searching the direction sphere searches all boxes. `samples` directions on a Fibonacci
//! hemisphere, then a pattern search (steps 0.02 rad down to 1e-6 rad) from the best 12 of them.
//!
//! Independent of the code under test: its own 2D hull (monotone chain) and rectangles (every
//! hull edge tried, no calipers); clouds over 2000 points are reduced to parry's 3D hull
//! (not ours), smaller ones projected whole.
#![allow(dead_code)]

use boxgrasp::math::{Quat, Real, Vec2, Vec3};

/// Andrew's monotone chain: the hull of `points`, counter-clockwise, collinear points dropped.
fn hull_2d(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let ordered: Box<dyn Iterator<Item = &Vec2>> =
            if pass == 0 { Box::new(points.iter()) } else { Box::new(points.iter().rev()) };
        for &p in ordered {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The smallest area of a rectangle holding the convex polygon `hull`: one side lies along a hull
/// edge (Freeman and Shapira 1975), so every edge direction is tried.
fn min_rectangle_area(hull: &[Vec2]) -> Real {
    if hull.len() < 3 {
        return 0.0;
    }
    let mut best = Real::INFINITY;
    for i in 0..hull.len() {
        let edge = hull[(i + 1) % hull.len()] - hull[i];
        let Some(e) = edge.try_normalize() else { continue };
        let n = e.perp();
        let (mut a0, mut a1, mut b0, mut b1) =
            (Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY);
        for p in hull {
            let (a, b) = (p.dot(e), p.dot(n));
            (a0, a1, b0, b1) = (a0.min(a), a1.max(a), b0.min(b), b1.max(b));
        }
        best = best.min((a1 - a0) * (b1 - b0));
    }
    best
}

/// Clouds over this many points are searched on their convex hull's vertices (the same boxes:
/// the shadow of the hull is the hull of the shadow), smaller ones whole.
const HULL_ABOVE: usize = 2000;

/// The vertices of the convex hull of `points` by parry (not the code under test): hulls of
/// chunks of 50 000 points, then the hull of their vertices (parry's hull costs a pass over the
/// cloud per hull vertex, too slow on 1M points whole). The points themselves if parry fails.
fn hull_vertices(points: &[Vec3]) -> Vec<Vec3> {
    let hull = |p: &[Vec3]| parry3d_f64::transformation::try_convex_hull(p).ok().map(|h| h.0);
    let mut kept = Vec::new();
    for chunk in points.chunks(50_000) {
        match hull(chunk) {
            Some(vertices) => kept.extend(vertices),
            None => kept.extend_from_slice(chunk),
        }
    }
    hull(&kept).unwrap_or(kept)
}

/// The smallest box volume the exhaustive search finds for `points`, m^3.
pub fn exhaustive_min_volume(points: &[Vec3], samples: usize) -> Real {
    exhaustive_min_box(points, samples).0
}

/// [`exhaustive_min_volume`] and the direction of one axis of that box.
pub fn exhaustive_min_box(points: &[Vec3], samples: usize) -> (Real, Vec3) {
    let (lo, hi) =
        points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let center = (lo + hi) * 0.5;
    let local: Vec<Vec3> = points.iter().map(|p| *p - center).collect();
    let vertices = if local.len() > HULL_ABOVE { hull_vertices(&local) } else { local };
    let volume_along = |d: Vec3| -> Real {
        let (u, w) = d.any_orthonormal_pair();
        let projected: Vec<Vec2> = vertices.iter().map(|v| Vec2::new(v.dot(u), v.dot(w))).collect();
        let area = min_rectangle_area(&hull_2d(projected));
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
    let mut best = (Real::INFINITY, Vec3::Z);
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
        if volume < best.0 {
            best = (volume, d);
        }
    }
    best
}
