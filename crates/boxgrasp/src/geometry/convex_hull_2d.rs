//! 2D convex hull by Andrew's monotone chain (A. M. Andrew, "Another efficient algorithm for
//! convex hulls in two dimensions", 1979) with exact orientation tests (Shewchuk's adaptive
//! `orient2d` from the `robust` crate), so nearly collinear points never make a wrong turn.

use crate::math::Vec2;

/// Sign of the turn a -> b -> c: positive counter-clockwise, zero collinear (exact).
pub fn orient2d(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    use robust::Coord;
    robust::orient2d(Coord { x: a.x, y: a.y }, Coord { x: b.x, y: b.y }, Coord { x: c.x, y: c.y })
}

/// The convex hull of `points`: its vertices counter-clockwise, starting at the lowest x (then
/// lowest y), without repeated or collinear vertices. Degenerate input gives a degenerate hull:
/// no point, one point (all equal) or the two end points (all collinear). Points must be finite.
///
/// ```
/// use boxgrasp::geometry::convex_hull_2d;
/// use boxgrasp::math::Vec2;
/// let square = [Vec2::new(1.0, 1.0), Vec2::ZERO, Vec2::new(0.5, 0.5), Vec2::X, Vec2::Y];
/// assert_eq!(convex_hull_2d(&square), vec![Vec2::ZERO, Vec2::X, Vec2::new(1.0, 1.0), Vec2::Y]);
/// ```
pub fn convex_hull_2d(points: &[Vec2]) -> Vec<Vec2> {
    let mut sorted: Vec<Vec2> = points.to_vec();
    let mut hull = Vec::with_capacity(sorted.len() + 1);
    convex_hull_2d_in_place(&mut sorted, &mut hull);
    hull
}

/// [`convex_hull_2d`] of `points` into `hull`, sorting `points` in place: no allocation once the
/// buffers have grown, for callers that build many hulls.
pub(crate) fn convex_hull_2d_in_place(points: &mut Vec<Vec2>, hull: &mut Vec<Vec2>) {
    points.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    hull.clear();
    if points.len() <= 2 {
        hull.extend_from_slice(points);
        return;
    }
    // Lower chain left to right, then upper chain right to left; pop every non-left turn.
    let chain = |hull: &mut Vec<Vec2>, p: Vec2, start: usize| {
        while hull.len() >= start + 2
            && orient2d(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
        {
            hull.pop();
        }
        hull.push(p);
    };
    for &p in points.iter() {
        chain(hull, p, 0);
    }
    // The chain's last point starts the other chain.
    hull.pop();
    let start = hull.len();
    for &p in points.iter().rev() {
        chain(hull, p, start);
    }
    hull.pop();
}

/// Whether `polygon` is a strictly convex counter-clockwise polygon (no collinear or repeated
/// vertices) and every point of `points` lies inside or on it: the invariant of
/// [`convex_hull_2d`], for tests.
pub fn check_convex_hull_2d(polygon: &[Vec2], points: &[Vec2]) -> bool {
    let n = polygon.len();
    if n < 3 {
        return points.iter().all(|p| match polygon {
            [] => false,
            [a] => p == a,
            [a, b] => orient2d(*a, *b, *p) == 0.0 && (*p - *a).dot(*p - *b) <= 0.0,
            _ => unreachable!(),
        });
    }
    let convex =
        (0..n).all(|i| orient2d(polygon[i], polygon[(i + 1) % n], polygon[(i + 2) % n]) > 0.0);
    convex
        && points
            .iter()
            .all(|p| (0..n).all(|i| orient2d(polygon[i], polygon[(i + 1) % n], *p) >= 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_duplicated_and_collinear_inputs() {
        assert!(convex_hull_2d(&[]).is_empty());
        assert_eq!(convex_hull_2d(&[Vec2::X]), vec![Vec2::X]);
        assert_eq!(convex_hull_2d(&[Vec2::X; 7]), vec![Vec2::X]);
        let line: Vec<Vec2> = (0..10).map(|i| Vec2::new(i as f64, 2.0 * i as f64)).rev().collect();
        assert_eq!(convex_hull_2d(&line), vec![Vec2::ZERO, Vec2::new(9.0, 18.0)]);
        assert!(check_convex_hull_2d(&convex_hull_2d(&line), &line));
    }

    #[test]
    fn nearly_collinear_points_far_away() {
        // Points one ulp off a line, 1e6 from the origin: inexact orientation tests get these wrong.
        let base = Vec2::splat(1e6);
        let mut points: Vec<Vec2> = (0..50).map(|i| base + Vec2::splat(i as f64 * 1e-3)).collect();
        points.push(base + Vec2::new(0.02, 0.02 + 1e-10));
        points.push(base + Vec2::new(0.5, -0.5));
        let hull = convex_hull_2d(&points);
        assert!(check_convex_hull_2d(&hull, &points));
    }

    #[test]
    fn square_with_points_on_its_edges() {
        let mut points = Vec::new();
        for i in 0..=10 {
            for j in 0..=10 {
                points.push(Vec2::new(i as f64, j as f64));
            }
        }
        let hull = convex_hull_2d(&points);
        assert_eq!(hull.len(), 4);
        assert!(check_convex_hull_2d(&hull, &points));
    }
}
