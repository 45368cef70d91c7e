//! The minimum-volume box (method.md section 2): for each facet normal of the convex hull, the
//! minimum-area rectangle of the hull's shadow on the facet's plane (rotating calipers), keeping
//! the best; the principal axes and the world axes are tried too, so the result is never larger
//! than the PCA box or the axis-aligned box. O'Rourke (1985) gives the exact but O(n^3)
//! algorithm; the facet-normal search came within 0.4% of a heavy global search on every
//! kitchenware scan measured (method.md).

use std::collections::HashMap;

use super::oriented_box::bounds;
use super::pca_box::principal_axes_about;
use super::{OrientedBox, convex_hull, convex_hull_2d, min_area_rectangle, principal_axes};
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
    min_volume_box_with(points, &MinVolumeSearch::default())
}

/// How the search trades time for tightness. The defaults keep the root box of 100k points
/// under 20 ms and within 1% of an exhaustive search on the PaCMan scans (BENCHMARKS.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinVolumeSearch {
    /// Clouds up to this size go to the convex hull whole; larger ones are reduced first to the
    /// extreme points of the columns of three grids (one per axis pair).
    pub exact_hull_points: usize,
    /// Columns per side of the grids of the coarse search (world axes).
    pub coarse_grid_columns: usize,
    /// Columns per side of the grids of the polish (axes of the coarse box).
    pub grid_columns: usize,
    /// Facet normals are binned on a cube map with this many bins per face side; the largest
    /// facet of each bin is tried first.
    pub direction_bins: usize,
    /// The best this-many bins are searched again with every facet normal near them.
    pub refined_bins: usize,
    /// The pattern search on the best direction starts with this step (radians) and stops
    /// below `final_step_rad`.
    pub initial_step_rad: Real,
    pub final_step_rad: Real,
    /// The pattern search starts from this many of the box's axes (1 to 3; the first is the
    /// direction the coarse search found).
    pub polish_starts: usize,
}

impl Default for MinVolumeSearch {
    fn default() -> Self {
        Self {
            exact_hull_points: 4096,
            coarse_grid_columns: 16,
            grid_columns: 32,
            direction_bins: 8,
            refined_bins: 0,
            initial_step_rad: 0.02,
            final_step_rad: 2e-4,
            polish_starts: 3,
        }
    }
}

/// [`min_volume_box`] with explicit search settings.
pub fn min_volume_box_with(points: &[Vec3], search: &MinVolumeSearch) -> Option<OrientedBox> {
    let (lo, hi) = bounds(points)?;
    let reference = (lo + hi) * 0.5;
    let scale = (hi - lo).max_element();
    let pca_axes = principal_axes_about(points, reference, scale);
    let pca = OrientedBox::enclosing_with_axes_about(points, pca_axes, reference);
    let aabb = OrientedBox::from_bounds(lo, hi);
    let mut best = if pca.volume() <= aabb.volume() { pca } else { aabb };
    if !(scale > 0.0 && scale.is_finite()) {
        return Some(best);
    }
    // Search on normalised coordinates, then measure the chosen axes on every point.
    let normalise = |indices: &[u32]| -> Vec<Vec3> {
        indices.iter().map(|&i| (points[i as usize] - reference) / scale).collect()
    };
    let chosen =
        hull_candidates(points, reference, Mat3::IDENTITY, search.coarse_grid_columns, search);
    let reduced = points.len() > search.exact_hull_points;
    let Some(mut axes) =
        search_axes(&normalise(&chosen), search, pca.world_from_box.rotation_matrix(), !reduced)
    else {
        return Some(best);
    };
    if reduced {
        // The grid keeps the extremes along its own axes best: reduce again in the frame found,
        // and polish the box on that reduction.
        let sample =
            normalise(&hull_candidates(points, reference, axes, search.grid_columns, search));
        if let Some(hull) = convex_hull(&sample) {
            axes = HullShadow::new(&hull.vertices, &hull.triangles).polish(axes, search);
        }
    }
    let found = OrientedBox::enclosing_with_axes_about(points, axes, reference);
    if found.volume() < best.volume() {
        best = found;
    }
    Some(best)
}

/// The axes (columns) of the best box of the normalised `sample` the facet-normal search finds.
fn search_axes(
    sample: &[Vec3],
    search: &MinVolumeSearch,
    pca_axes: Mat3,
    polish: bool,
) -> Option<Mat3> {
    match convex_hull(sample) {
        Some(hull) => {
            let shadow = HullShadow::new(&hull.vertices, &hull.triangles);
            let coarse = shadow.search(search, pca_axes);
            // A reduced cloud is polished later, on a second reduction around the frame found.
            Some(if polish { shadow.polish(coarse, search) } else { coarse })
        }
        // No 3D hull: the points are (nearly) coplanar or collinear. The thinnest direction is
        // the plane's normal; the best box is the minimum-area rectangle in that plane.
        None => {
            let axes = principal_axes(sample)?;
            let (u, w, normal) = (axes.x_axis, axes.y_axis, axes.z_axis);
            let projected: Vec<Vec2> =
                sample.iter().map(|p| Vec2::new(p.dot(u), p.dot(w))).collect();
            let rect = min_area_rectangle(&convex_hull_2d(&projected))?;
            let a = (u * rect.axis.x + w * rect.axis.y).normalize();
            Some(Mat3::from_cols(a, normal.cross(a), normal))
        }
    }
}

/// Indices of the points the hull is built from: all of them for small clouds, else the lowest
/// and highest point of every column of three `grid_columns`^2 grids over the axis pairs of
/// `frame` (columns: axes). Every point extreme along a frame axis is kept, and on a smooth
/// surface the kept points miss the true hull by a second-order amount near those axes; the
/// final box is grown to every point anyway.
fn hull_candidates(
    points: &[Vec3],
    reference: Vec3,
    frame: Mat3,
    grid_columns: usize,
    search: &MinVolumeSearch,
) -> Vec<u32> {
    if points.len() <= search.exact_hull_points {
        return (0..points.len() as u32).collect();
    }
    let g = grid_columns.clamp(1, 1 << 12);
    let to_frame = frame.transpose();
    let local = |p: &Vec3| to_frame * (*p - reference);
    let (lo, hi) = points.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
        let q = local(p);
        (lo.min(q), hi.max(q))
    });
    let extent = hi - lo;
    let to_cell =
        Vec3::select(extent.cmpgt(Vec3::ZERO), Vec3::splat(g as Real) / extent, Vec3::ZERO);
    // Per grid (columns over an axis pair, height along the third axis): lowest and highest.
    let mut lowest = vec![(Real::INFINITY, u32::MAX); 3 * g * g];
    let mut highest = vec![(Real::NEG_INFINITY, u32::MAX); 3 * g * g];
    for (i, p) in points.iter().enumerate() {
        let q = local(p);
        let t = (q - lo) * to_cell;
        let c = [t.x, t.y, t.z].map(|t| (t as usize).min(g - 1));
        for (grid, (a, b, height)) in
            [(c[0], c[1], q.z), (c[0], c[2], q.y), (c[1], c[2], q.x)].into_iter().enumerate()
        {
            let slot = (grid * g + a) * g + b;
            if height < lowest[slot].0 {
                lowest[slot] = (height, i as u32);
            }
            if height > highest[slot].0 {
                highest[slot] = (height, i as u32);
            }
        }
    }
    let mut chosen: Vec<u32> =
        lowest.iter().chain(&highest).filter(|(_, i)| *i != u32::MAX).map(|(_, i)| *i).collect();
    chosen.sort_unstable();
    chosen.dedup();
    chosen
}

/// `d` or `-d`, whichever has its largest component positive (a box does not tell them apart).
fn canonical(d: Vec3) -> Vec3 {
    let a = d.abs();
    let lead = if a.x >= a.y && a.x >= a.z {
        d.x
    } else if a.y >= a.z {
        d.y
    } else {
        d.z
    };
    if lead < 0.0 { -d } else { d }
}

/// The cube-map bin of a canonical unit direction: 3 faces (the largest component is positive)
/// of `bins` x `bins`.
fn direction_bin(d: Vec3, bins: usize) -> usize {
    let a = d.abs();
    let (face, u, v, major) = if a.x >= a.y && a.x >= a.z {
        (0, d.y, d.z, a.x)
    } else if a.y >= a.z {
        (1, d.x, d.z, a.y)
    } else {
        (2, d.x, d.y, a.z)
    };
    let to_bin = |t: Real| ((((t / major) + 1.0) * 0.5 * bins as Real) as usize).min(bins - 1);
    (face * bins + to_bin(u)) * bins + to_bin(v)
}

/// A convex hull prepared for shadow queries: its unit facet normals and the edges with the
/// two facets they join, so the shadow outline in a direction is found in O(facets).
struct HullShadow<'a> {
    vertices: &'a [Vec3],
    normals: Vec<Vec3>,
    /// Twice the area of each facet.
    areas: Vec<Real>,
    /// The two end vertices of every edge.
    edge_vertices: Vec<[u32; 2]>,
    /// The two facets of every edge; an edge with only one facet (never on a closed hull) gets
    /// the extra facet index `normals.len()`, which always counts as parallel, so it is kept.
    edge_facets: Vec<[u32; 2]>,
}

#[derive(Default)]
struct Scratch {
    stamp: Vec<u32>,
    generation: u32,
    facet_class: Vec<u8>,
    projected: Vec<Vec2>,
}

impl<'a> HullShadow<'a> {
    fn new(vertices: &'a [Vec3], triangles: &[[u32; 3]]) -> Self {
        let (normals, areas) = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                let n = (b - a).cross(c - a);
                (n.normalize_or_zero(), n.length())
            })
            .unzip();
        let mut directed: HashMap<(u32, u32), u32> = HashMap::with_capacity(triangles.len() * 3);
        for (f, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                directed.insert((t[k], t[(k + 1) % 3]), f as u32);
            }
        }
        let open = triangles.len() as u32;
        let mut edges = Vec::with_capacity(triangles.len() * 3 / 2 + 1);
        for (f, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                match directed.get(&(b, a)) {
                    Some(&g) if (f as u32) < g => edges.push(([a, b], [f as u32, g])),
                    Some(_) => {}
                    None => edges.push(([a, b], [f as u32, open])),
                }
            }
        }
        edges.sort_unstable();
        let (edge_vertices, edge_facets) = edges.into_iter().unzip();
        Self { vertices, normals, areas, edge_vertices, edge_facets }
    }

    /// The coarse search: the largest facet of every direction bin (and the principal and world
    /// axes), then every facet normal in and around the best bins; each direction gets its exact
    /// best rectangle. [`Self::polish`] refines the result.
    fn search(&self, search: &MinVolumeSearch, pca_axes: Mat3) -> Mat3 {
        let bins = search.direction_bins.max(1);
        let mut scratch = Scratch::default();
        let mut representative: Vec<Option<(Real, usize)>> = vec![None; 3 * bins * bins];
        let canonical_normals: Vec<Vec3> = self.normals.iter().map(|n| canonical(*n)).collect();
        for (f, n) in canonical_normals.iter().enumerate() {
            if *n == Vec3::ZERO {
                continue;
            }
            let slot = &mut representative[direction_bin(*n, bins)];
            if slot.is_none_or(|(area, _)| self.areas[f] > area) {
                *slot = Some((self.areas[f], f));
            }
        }
        let mut tried: Vec<(Real, Vec3, Mat3)> = Vec::new();
        let try_direction =
            |d: Vec3, tried: &mut Vec<(Real, Vec3, Mat3)>, scratch: &mut Scratch| {
                if let Some((volume, axes)) = self.box_along(d, scratch) {
                    tried.push((volume, d, axes));
                }
            };
        for d in [pca_axes.x_axis, pca_axes.y_axis, pca_axes.z_axis, Vec3::X, Vec3::Y, Vec3::Z] {
            try_direction(canonical(d), &mut tried, &mut scratch);
        }
        for &(_, f) in representative.iter().flatten() {
            try_direction(canonical_normals[f], &mut tried, &mut scratch);
        }
        tried.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Refine: every facet normal within about a bin of the best few directions.
        let cos_radius = (1.0 / bins as Real).min(1.0).cos();
        let seeds: Vec<Vec3> = tried.iter().take(search.refined_bins).map(|t| t.1).collect();
        let mut near: Vec<Vec3> = canonical_normals
            .iter()
            .filter(|n| seeds.iter().any(|s| n.dot(*s).abs() >= cos_radius && **n != *s))
            .copied()
            .collect();
        near.sort_unstable_by(|a, b| {
            a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)).then(a.z.total_cmp(&b.z))
        });
        near.dedup_by(|a, b| (*a - *b).abs().max_element() < 1e-9);
        for n in near {
            try_direction(n, &mut tried, &mut scratch);
        }
        let (_, _, axes) = tried
            .iter()
            .copied()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("the world axes always give a box");
        axes
    }

    /// Pattern search from the box with `axes`: tilt each of its axes, as the direction of the
    /// exact best box, about two perpendicular axes while that helps, halving the step.
    fn polish(&self, axes: Mat3, search: &MinVolumeSearch) -> Mat3 {
        let mut scratch = Scratch::default();
        let mut best: Option<(Real, Mat3)> = None;
        for start in [axes.x_axis, axes.y_axis, axes.z_axis].into_iter().take(search.polish_starts)
        {
            let Some((mut volume, mut found)) = self.box_along(start, &mut scratch) else {
                continue;
            };
            let mut d = start;
            let mut step = search.initial_step_rad;
            let mut evaluations = 0;
            while step >= search.final_step_rad && evaluations < 200 {
                let mut improved = false;
                let (u, w) = d.any_orthonormal_pair();
                for (axis, sign) in [(u, 1.0), (u, -1.0), (w, 1.0), (w, -1.0)] {
                    let candidate =
                        (crate::math::Quat::from_axis_angle(axis, sign * step) * d).normalize();
                    evaluations += 1;
                    if let Some((v, a)) = self.box_along(candidate, &mut scratch)
                        && v < volume
                    {
                        (volume, d, found) = (v, candidate, a);
                        improved = true;
                        break;
                    }
                }
                if !improved {
                    step *= 0.5;
                }
            }
            if best.is_none_or(|(v, _)| volume < v) {
                best = Some((volume, found));
            }
        }
        best.map_or(axes, |(_, a)| a)
    }

    /// The best box with one axis along the unit direction `d`: its volume and axes
    /// `(d, rectangle side, rectangle other side)`.
    fn box_along(&self, d: Vec3, scratch: &mut Scratch) -> Option<(Real, Mat3)> {
        const FACING_TOLERANCE: Real = 1e-12;
        // Facet classes: 1 facing d, 2 facing away, 0 parallel (within the tolerance).
        scratch.facet_class.clear();
        scratch.facet_class.extend(self.normals.iter().map(|n| {
            let s = n.dot(d);
            u8::from(s > FACING_TOLERANCE) | (u8::from(s < -FACING_TOLERANCE) << 1)
        }));
        scratch.facet_class.push(0);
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
        for (e, &[f, g]) in self.edge_facets.iter().enumerate() {
            if scratch.facet_class[f as usize] & scratch.facet_class[g as usize] == 0 {
                for v in self.edge_vertices[e] {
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
