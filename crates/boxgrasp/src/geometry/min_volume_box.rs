//! The minimum-volume box (method.md section 2): for each facet normal of the convex hull, the
//! minimum-area rectangle of the hull's shadow on the facet's plane (rotating calipers), keeping
//! the best; the principal axes and the world axes are tried too, so the result is never larger
//! than the PCA box or the axis-aligned box. O'Rourke (1985) gives the exact but O(n^3)
//! algorithm; the facet-normal search came within 0.4% of a heavy global search on every
//! kitchenware scan measured (method.md).

use std::collections::HashMap;

use super::{
    OrientedBox, convex_hull, convex_hull_2d, min_area_rectangle, pca_box, principal_axes,
};
use crate::math::{Mat3, Real, Vec2, Vec3};

/// The tightest box of `points` found by the facet-normal search; contains every point. Flat,
/// thin or duplicated clouds give a flat, thin or zero box. `None` for no points.
///
/// ```
/// use boxgrasp::geometry::{min_volume_box, pca_box};
/// use boxgrasp::math::{Quat, Vec3};
/// // A tilted 4 x 2 x 1 grid of points plus a heavy cluster that skews the principal axes.
/// let tilt = Quat::from_rotation_z(0.5);
/// let mut points = Vec::new();
/// for i in 0..=8 { for j in 0..=4 { for k in 0..=2 {
///     points.push(tilt * Vec3::new(i as f64 * 0.5, j as f64 * 0.5, k as f64 * 0.5));
/// } } }
/// points.extend(std::iter::repeat(tilt * Vec3::new(4.0, 2.0, 0.0)).take(200));
/// let tight = min_volume_box(&points).unwrap();
/// assert!((tight.volume() - 8.0).abs() < 1e-9);
/// assert!(tight.volume() <= pca_box(&points).unwrap().volume());
/// ```
pub fn min_volume_box(points: &[Vec3]) -> Option<OrientedBox> {
    let pca = pca_box(points)?;
    let aabb = OrientedBox::axis_aligned(points)?;
    let mut best = if pca.volume() <= aabb.volume() { pca } else { aabb };
    if let Some(found) =
        search_axes(points).and_then(|axes| OrientedBox::enclosing_with_axes(points, axes))
        && found.volume() < best.volume()
    {
        best = found;
    }
    Some(best)
}

/// The axes (columns) of the best box the facet-normal search finds, measured on normalised
/// coordinates; `None` when the points are all equal.
fn search_axes(points: &[Vec3]) -> Option<Mat3> {
    let first = *points.first()?;
    let (lo, hi) = points.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let scale = (hi - lo).max_element();
    if scale <= 0.0 || !scale.is_finite() {
        return None;
    }
    let reference = (lo + hi) * 0.5;
    let sample: Vec<Vec3> = points.iter().map(|p| (*p - reference) / scale).collect();
    let pca_axes = principal_axes(&sample)?;
    match convex_hull(&sample) {
        Some(hull) => {
            let shadow = HullShadow::new(&hull.vertices, &hull.triangles);
            let mut directions: Vec<Vec3> = shadow.normals.clone();
            directions.extend([
                pca_axes.x_axis,
                pca_axes.y_axis,
                pca_axes.z_axis,
                Vec3::X,
                Vec3::Y,
                Vec3::Z,
            ]);
            let directions = unique_directions(directions);
            let mut best: Option<(Real, Mat3)> = None;
            let mut scratch = Scratch::default();
            for d in directions {
                if let Some((volume, axes)) = shadow.box_along(d, &mut scratch)
                    && best.as_ref().is_none_or(|(v, _)| volume < *v)
                {
                    best = Some((volume, axes));
                }
            }
            best.map(|(_, axes)| axes)
        }
        // No 3D hull: the points are (nearly) coplanar or collinear. The thinnest direction is
        // the plane's normal; the best box is the minimum-area rectangle in that plane.
        None => {
            let normal = pca_axes.z_axis;
            let (u, w) = (pca_axes.x_axis, pca_axes.y_axis);
            let projected: Vec<Vec2> =
                sample.iter().map(|p| Vec2::new(p.dot(u), p.dot(w))).collect();
            let rect = min_area_rectangle(&convex_hull_2d(&projected))?;
            let a = (u * rect.axis.x + w * rect.axis.y).normalize();
            Some(Mat3::from_cols(a, normal.cross(a), normal))
        }
    }
}

/// Unit directions with `d` and `-d` merged (largest component made positive), sorted and with
/// near-duplicates (coplanar facets) removed.
fn unique_directions(directions: Vec<Vec3>) -> Vec<Vec3> {
    let mut canonical: Vec<Vec3> = directions
        .into_iter()
        .filter(|d| d.length_squared() > 0.5)
        .map(|d| {
            let a = d.abs();
            let lead = if a.x >= a.y && a.x >= a.z {
                d.x
            } else if a.y >= a.z {
                d.y
            } else {
                d.z
            };
            if lead < 0.0 { -d } else { d }
        })
        .collect();
    canonical.sort_unstable_by(|a, b| {
        a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)).then(a.z.total_cmp(&b.z))
    });
    canonical.dedup_by(|a, b| (*a - *b).abs().max_element() < 1e-9);
    canonical
}

/// A convex hull prepared for shadow queries: its unit facet normals and the edges with the
/// two facets they join, so the shadow outline in a direction is found in O(facets).
struct HullShadow<'a> {
    vertices: &'a [Vec3],
    normals: Vec<Vec3>,
    /// `(a, b, facet, other facet)`; `u32::MAX` when an edge has only one facet (never for a
    /// closed hull, but then the edge is always kept).
    edges: Vec<(u32, u32, u32, u32)>,
}

#[derive(Default)]
struct Scratch {
    stamp: Vec<u32>,
    generation: u32,
    facet_dots: Vec<Real>,
    projected: Vec<Vec2>,
}

impl<'a> HullShadow<'a> {
    fn new(vertices: &'a [Vec3], triangles: &[[u32; 3]]) -> Self {
        let normals = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(triangles.len() * 3);
        for (f, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                directed.insert((t[k], t[(k + 1) % 3]), f as u32);
            }
        }
        let mut edges = Vec::with_capacity(triangles.len() * 3 / 2 + 1);
        for (f, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                match directed.get(&(b, a)) {
                    Some(&g) if (f as u32) < g => edges.push((a, b, f as u32, g)),
                    Some(_) => {}
                    None => edges.push((a, b, f as u32, u32::MAX)),
                }
            }
        }
        edges.sort_unstable();
        Self { vertices, normals, edges }
    }

    /// The best box with one axis along the unit direction `d`: its volume and axes
    /// `(d, rectangle side, rectangle other side)`.
    fn box_along(&self, d: Vec3, scratch: &mut Scratch) -> Option<(Real, Mat3)> {
        const FACING_TOLERANCE: Real = 1e-12;
        scratch.facet_dots.clear();
        scratch.facet_dots.extend(self.normals.iter().map(|n| n.dot(d)));
        if scratch.stamp.len() != self.vertices.len() {
            scratch.stamp = vec![0; self.vertices.len()];
            scratch.generation = 0;
        }
        scratch.generation = scratch.generation.wrapping_add(1);
        if scratch.generation == 0 {
            scratch.stamp.fill(0);
            scratch.generation = 1;
        }
        let (u, w) = d.any_orthonormal_pair();
        scratch.projected.clear();
        // Outline vertices lie on edges between a facet facing d and one facing away (or on a
        // facet parallel to d): a superset of the shadow's hull, never missing one of its vertices.
        for &(a, b, f, g) in &self.edges {
            let s1 = scratch.facet_dots[f as usize];
            let s2 = if g == u32::MAX { -s1 } else { scratch.facet_dots[g as usize] };
            if s1.min(s2) <= FACING_TOLERANCE && s1.max(s2) >= -FACING_TOLERANCE {
                for v in [a, b] {
                    if scratch.stamp[v as usize] != scratch.generation {
                        scratch.stamp[v as usize] = scratch.generation;
                        let p = self.vertices[v as usize];
                        scratch.projected.push(Vec2::new(p.dot(u), p.dot(w)));
                    }
                }
            }
        }
        let (lo, hi) =
            self.vertices.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
                let s = p.dot(d);
                (lo.min(s), hi.max(s))
            });
        let rect = min_area_rectangle(&convex_hull_2d(&scratch.projected))?;
        let a = (u * rect.axis.x + w * rect.axis.y).normalize();
        Some((rect.area() * (hi - lo), Mat3::from_cols(d, a, d.cross(a))))
    }
}
