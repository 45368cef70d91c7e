//! Minimum-area enclosing rectangle of a convex polygon by rotating calipers (G. Toussaint,
//! "Solving geometric problems with the rotating calipers", 1983; H. Freeman and R. Shapira,
//! 1975: the best rectangle has a side on a polygon edge).

use crate::math::{Real, Vec2};

/// A rectangle: centre, unit direction of its first side, and half side lengths along that
/// direction and its left perpendicular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    pub center: Vec2,
    /// Unit vector of the first side; the second is its left perpendicular.
    pub axis: Vec2,
    pub half_extents: Vec2,
}

impl Rectangle {
    pub fn area(&self) -> Real {
        4.0 * self.half_extents.x * self.half_extents.y
    }

    /// Whether `p` is inside the rectangle grown by `tolerance`.
    pub fn contains(&self, p: Vec2, tolerance: Real) -> bool {
        let d = p - self.center;
        d.dot(self.axis).abs() <= self.half_extents.x + tolerance
            && d.dot(self.axis.perp()).abs() <= self.half_extents.y + tolerance
    }
}

/// The minimum-area rectangle enclosing the convex polygon `hull` (counter-clockwise, as
/// [`convex_hull_2d`](super::convex_hull_2d) returns it), in O(n). A point gives a zero
/// rectangle, a segment a zero-width one along it; `None` for no vertex.
///
/// ```
/// use boxgrasp::geometry::{convex_hull_2d, min_area_rectangle};
/// use boxgrasp::math::Vec2;
/// // A diamond: the best rectangle is the diamond itself, not its axis-aligned box.
/// let diamond = convex_hull_2d(&[Vec2::X, Vec2::Y, -Vec2::X, -Vec2::Y]);
/// let rect = min_area_rectangle(&diamond).unwrap();
/// assert!((rect.area() - 2.0).abs() < 1e-12);
/// ```
pub fn min_area_rectangle(hull: &[Vec2]) -> Option<Rectangle> {
    let n = hull.len();
    match n {
        0 => return None,
        1 => return Some(Rectangle { center: hull[0], axis: Vec2::X, half_extents: Vec2::ZERO }),
        2 => {
            let d = hull[1] - hull[0];
            let length = d.length();
            let axis = if length > 0.0 { d / length } else { Vec2::X };
            return Some(Rectangle {
                center: (hull[0] + hull[1]) * 0.5,
                axis,
                half_extents: Vec2::new(length * 0.5, 0.0),
            });
        }
        _ => {}
    }
    // Work relative to the first vertex so that far-off polygons keep their precision.
    let origin = hull[0];
    let p: Vec<Vec2> = hull.iter().map(|v| *v - origin).collect();
    let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
    let edge = |i: usize| (p[next(i)] - p[i]).normalize_or_zero();

    // Caliper indices for edge 0: farthest along the edge (right), farthest from it (top),
    // farthest against it (left); the first of equal ones.
    let e0 = edge(0);
    let (mut right, mut top, mut left) = (0, 0, 0);
    let (mut best_right, mut best_top, mut best_left) =
        (p[0].dot(e0), p[0].dot(e0.perp()), -p[0].dot(e0));
    for (i, v) in p.iter().enumerate().skip(1) {
        let (r, t, l) = (v.dot(e0), v.dot(e0.perp()), -v.dot(e0));
        if r > best_right {
            (right, best_right) = (i, r);
        }
        if t > best_top {
            (top, best_top) = (i, t);
        }
        if l > best_left {
            (left, best_left) = (i, l);
        }
    }

    // The best edge so far: (area, edge direction, [lo u, hi u, lo v, hi v]).
    let mut best: Option<(Real, Vec2, [Real; 4])> = None;
    for i in 0..n {
        let e = edge(i);
        if e == Vec2::ZERO {
            continue;
        }
        let normal = e.perp();
        // Advance each caliper while the next vertex is farther (unimodal on a convex polygon).
        let mut hi_u = p[right].dot(e);
        for _ in 0..n {
            let ahead = p[next(right)].dot(e);
            if ahead > hi_u {
                (right, hi_u) = (next(right), ahead);
            } else {
                break;
            }
        }
        let mut hi_v = p[top].dot(normal);
        for _ in 0..n {
            let ahead = p[next(top)].dot(normal);
            if ahead > hi_v {
                (top, hi_v) = (next(top), ahead);
            } else {
                break;
            }
        }
        let mut lo_u = p[left].dot(e);
        for _ in 0..n {
            let ahead = p[next(left)].dot(e);
            if ahead < lo_u {
                (left, lo_u) = (next(left), ahead);
            } else {
                break;
            }
        }
        let lo_v = p[i].dot(normal);
        let area = (hi_u - lo_u) * (hi_v - lo_v);
        if best.is_none_or(|(a, ..)| area < a) {
            best = Some((area, e, [lo_u, hi_u, lo_v, hi_v]));
        }
    }
    best.map(|(_, e, [lo_u, hi_u, lo_v, hi_v])| {
        let normal = e.perp();
        let center_local = e * (lo_u + hi_u) * 0.5 + normal * (lo_v + hi_v) * 0.5;
        Rectangle {
            center: origin + center_local,
            axis: e,
            half_extents: Vec2::new((hi_u - lo_u) * 0.5, (hi_v - lo_v) * 0.5),
        }
    })
}

/// The minimum-area rectangle by trying every edge direction against every vertex, O(n^2): the
/// reference [`min_area_rectangle`] is tested against.
pub fn min_area_rectangle_brute_force(hull: &[Vec2]) -> Option<Real> {
    if hull.len() < 3 {
        return min_area_rectangle(hull).map(|r| r.area());
    }
    let n = hull.len();
    (0..n)
        .filter_map(|i| {
            let e = (hull[(i + 1) % n] - hull[i]).normalize_or_zero();
            if e == Vec2::ZERO {
                return None;
            }
            let (mut lo, mut hi) = (Vec2::splat(Real::INFINITY), Vec2::splat(Real::NEG_INFINITY));
            for v in hull {
                let d = *v - hull[0];
                let q = Vec2::new(d.dot(e), d.dot(e.perp()));
                lo = lo.min(q);
                hi = hi.max(q);
            }
            Some((hi - lo).x * (hi - lo).y)
        })
        .min_by(|a, b| a.total_cmp(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::convex_hull_2d;

    #[test]
    fn rotated_rectangle_is_found_exactly() {
        let angle: Real = 0.37;
        let (u, v) = (Vec2::from_angle(angle), Vec2::from_angle(angle).perp());
        let corners: Vec<Vec2> = [(-2.0, -0.5), (2.0, -0.5), (2.0, 0.5), (-2.0, 0.5), (0.3, 0.1)]
            .iter()
            .map(|&(a, b)| Vec2::splat(1e6) + u * a + v * b)
            .collect();
        let rect = min_area_rectangle(&convex_hull_2d(&corners)).unwrap();
        assert!((rect.area() - 4.0).abs() < 1e-6);
        assert!(corners.iter().all(|c| rect.contains(*c, 1e-6)));
        assert!(rect.axis.dot(u).abs() > 1.0 - 1e-9 || rect.axis.dot(v).abs() > 1.0 - 1e-9);
    }

    #[test]
    fn degenerate_polygons() {
        assert!(min_area_rectangle(&[]).is_none());
        let point = min_area_rectangle(&[Vec2::new(3.0, 4.0)]).unwrap();
        assert_eq!((point.center, point.area()), (Vec2::new(3.0, 4.0), 0.0));
        let segment = min_area_rectangle(&[Vec2::ZERO, Vec2::new(3.0, 4.0)]).unwrap();
        assert_eq!(segment.half_extents, Vec2::new(2.5, 0.0));
        assert!(segment.contains(Vec2::new(1.5, 2.0), 0.0));
    }

    #[test]
    fn matches_brute_force_on_a_regular_polygon() {
        let polygon: Vec<Vec2> =
            (0..17).map(|i| Vec2::from_angle(i as Real * std::f64::consts::TAU / 17.0)).collect();
        let fast = min_area_rectangle(&polygon).unwrap().area();
        let slow = min_area_rectangle_brute_force(&polygon).unwrap();
        assert!((fast - slow).abs() <= 1e-12 * slow, "{fast} vs {slow}");
    }
}
