//! Minimum-area enclosing rectangle of a convex polygon by rotating calipers (G. Toussaint,
//! "Solving geometric problems with the rotating calipers", 1983; H. Freeman and R. Shapira,
//! 1975: the best rectangle has a side on a polygon edge).

use crate::math::{Real, Vec2};

/// A rectangle: centre, unit direction of its first side, and half side lengths along that
/// direction and its left perpendicular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    /// The rectangle's centre, in the polygon's coordinates.
    pub center: Vec2,
    /// Unit vector of the first side; the second is its left perpendicular.
    pub axis: Vec2,
    /// Half the side lengths: `x` along `axis`, `y` along its left perpendicular.
    pub half_extents: Vec2,
}

impl Rectangle {
    /// Width times height, in the polygon's units squared.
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
    // Edge vectors from the vertices as given: distinct vertices give a nonzero edge, with the
    // direction it has on the polygon (`p` may round two close vertices onto one).
    let edge_vector = |i: usize| hull[next(i)] - hull[i];
    let edge = |i: usize| edge_vector(i).normalize_or_zero();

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
    // Move a caliper on while the edge leaving it still heads `toward` (on a convex polygon the
    // edges turn one way, so the first edge that does not marks the extreme vertex). The test is
    // the sign of the edge's own component, exact up to rounding relative to the edge's length;
    // comparing the two vertices' rounded projections instead ties on vertices a few ulps apart
    // (an edge along the direction of projection, on CAD-like input) and stalls the caliper
    // short of the extreme, giving a rectangle too small to hold the polygon (issue 15).
    let advance = |caliper: &mut usize, toward: Vec2| {
        for _ in 0..n {
            if edge_vector(*caliper).dot(toward) > 0.0 {
                *caliper = next(*caliper);
            } else {
                break;
            }
        }
    };

    // The best edge so far: (area, edge direction, [lo u, hi u, lo v, hi v]).
    let mut best: Option<(Real, Vec2, [Real; 4])> = None;
    for i in 0..n {
        let e = edge(i);
        if e == Vec2::ZERO {
            continue;
        }
        let normal = e.perp();
        advance(&mut right, e);
        advance(&mut top, normal);
        advance(&mut left, -e);
        let (hi_u, hi_v, lo_u) = (p[right].dot(e), p[top].dot(normal), p[left].dot(e));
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

    #[test]
    fn issue_15_calipers_stall_on_a_near_duplicate_vertex() {
        // The shadow outline of builtin:mug's hull along a wall normal, d = (-0.0654, 0.9979, 0)
        // (normalised coordinates): vertices 1 and 2 are 5.6e-17 apart (two hull vertices on a
        // line along d, projected). Comparing rounded projections, the left caliper tied on
        // them and stalled for six edges, and the rectangle (0.710) left out 27 vertices.
        let polygon: Vec<Vec2> = [
            (-0.5236104788198866, 0.3602262957397133),
            (-0.4721119518670187, -0.42548939184973833),
            (-0.47211195186701865, -0.42548939184973833),
            (-0.4667459402589979, -0.4251376848674419),
            (-0.4198180751271546, -0.4220618700841745),
            (-0.3947915203873292, -0.42042154302419127),
            (-0.25952260007076644, -0.41155554957536533),
            (0.10282089938486869, -0.38780630189245185),
            (0.14974876451671199, -0.3847304871091844),
            (0.15511477612473268, -0.3843787801268879),
            (0.35410392510874944, -0.26855005645122537),
            (0.37883995635243184, -0.2538045936003815),
            (0.4019017089100372, -0.2365483569191157),
            (0.42303651339456244, -0.21697040934760803),
            (0.44201281246533275, -0.19528525097640073),
            (0.4586226978186833, -0.17173046893851962),
            (0.4726841880748404, -0.14656413435512694),
            (0.48404322260400195, -0.12006197485431239),
            (0.4925753494468354, -0.09251435364150032),
            (0.49818708883618856, -0.06422308821940867),
            (0.5008169573809793, -0.03549814361232986),
            (0.5004361416910961, -0.006654236324460085),
            (0.4970488140629275, 0.02199261375997929),
            (0.49069208676681214, 0.0501285457567241),
            (0.4814356054372367, 0.0774452965069958),
            (0.4693807860206913, 0.103643577973177),
            (0.45465970364133673, 0.12843635630118108),
            (0.4374336455583057, 0.15155199662342428),
            (0.41789134406874046, 0.17273723914727718),
            (0.39624690871725005, 0.19175997392235156),
            (0.1036162491718647, 0.40133690746256373),
            (0.09825023756384392, 0.4009852004802673),
            (-0.0027737746357799284, 0.3943637368932152),
            (-0.271311325425991, 0.37676285591850206),
            (-0.34900237976339527, 0.3716707151874618),
            (-0.49187190794144814, 0.36230655157989305),
        ]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
        assert_eq!(convex_hull_2d(&polygon), polygon, "the input is its own exact hull");
        let rect = min_area_rectangle(&polygon).unwrap();
        let slow = min_area_rectangle_brute_force(&polygon).unwrap();
        assert!((rect.area() - slow).abs() <= 1e-12 * slow, "{} vs {slow}", rect.area());
        assert!(polygon.iter().all(|p| rect.contains(*p, 1e-12)));
    }
}
