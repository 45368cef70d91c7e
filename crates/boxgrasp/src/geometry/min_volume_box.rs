//! The minimum-volume box (method.md section 2): for each facet normal of the convex hull, the
//! minimum-area rectangle of the hull's shadow on the facet's plane (rotating calipers), keeping
//! the best; the principal axes and the world axes are tried too, so the result is never larger
//! than the PCA box or the axis-aligned box. O'Rourke (1985) gives the exact but O(n^3)
//! algorithm; the facet-normal search came within 0.4% of a heavy global search on every
//! kitchenware scan measured (method.md).

use rayon::prelude::*;

use super::convex_hull::convex_hull_fast;
use super::convex_hull_2d::convex_hull_2d_in_place;
use super::oriented_box::bounds;
use super::pca_box::principal_axes_about;
use super::{OrientedBox, convex_hull_2d, min_area_rectangle, principal_axes};
use crate::math::{Mat3, Real, Vec2, Vec3, greater, lesser, lower_corner, upper_corner};

/// The tightest box of `points` found by the facet-normal search; contains every point. Flat,
/// thin or duplicated clouds give a flat, thin or zero box. `None` for no points. The points
/// must be finite (the readers drop the others; `decompose` refuses them).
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
    /// Clouds over this size are polished on grids of `fine_grid_columns` instead: the hull
    /// of a coarse grid's extremes misses a large cloud's near the box's edges, so the polish
    /// optimised a slightly wrong volume (0.18% on 100k samples of a PaCMan mug).
    pub fine_grid_points: usize,
    /// Columns per side of the polish grids of clouds over `fine_grid_points`.
    pub fine_grid_columns: usize,
    /// Facet normals are binned on a cube map with this many bins per face side; the largest
    /// facet of each bin is tried first.
    pub direction_bins: usize,
    /// The best this-many bins are searched again with every facet normal near them.
    pub refined_bins: usize,
    /// The pattern search on the best direction starts with this step (radians) and stops
    /// below `final_step_rad`.
    pub initial_step_rad: Real,
    /// The pattern search stops when its step falls below this, radians.
    pub final_step_rad: Real,
    /// The pattern search starts from this many of the box's axes (1 to 3; the first is the
    /// direction the coarse search found).
    pub polish_starts: usize,
    /// Hulls with fewer vertices than this are also searched along
    /// `small_hull_directions` directions spread over the sphere and polished from the best
    /// `small_hull_starts` of them too: a small hull's few facets can all miss the basin of the
    /// best box. 0 turns this off.
    pub small_hull_vertices: usize,
    /// Directions spread over the sphere a small hull is searched along.
    pub small_hull_directions: usize,
    /// Of those, the best this-many are polished besides the coarse search's box. With 0 they
    /// join the coarse search's directions instead, and only its best box is polished (a
    /// quarter of the work on a small hull).
    pub small_hull_starts: usize,
}

impl Default for MinVolumeSearch {
    fn default() -> Self {
        Self {
            exact_hull_points: 4096,
            coarse_grid_columns: 16,
            grid_columns: 32,
            fine_grid_points: 50_000,
            fine_grid_columns: 64,
            direction_bins: 8,
            refined_bins: 0,
            initial_step_rad: 0.02,
            final_step_rad: 2e-4,
            polish_starts: 3,
            small_hull_vertices: 64,
            small_hull_directions: 128,
            small_hull_starts: 3,
        }
    }
}

/// [`min_volume_box`] with explicit search settings.
pub fn min_volume_box_with(points: &[Vec3], search: &MinVolumeSearch) -> Option<OrientedBox> {
    // The search forks many small parallel steps: from a thread outside rayon's pool each one
    // would wake a pool thread and wait for it, so the whole search moves onto the pool.
    if rayon::current_thread_index().is_none() {
        return rayon::scope(|_| search_min_volume_box(points, search));
    }
    search_min_volume_box(points, search)
}

fn search_min_volume_box(points: &[Vec3], search: &MinVolumeSearch) -> Option<OrientedBox> {
    let Start { mut best, pca, reference, scale } = Start::of(points)?;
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
        let columns = if points.len() > search.fine_grid_points {
            search.fine_grid_columns
        } else {
            search.grid_columns
        };
        let sample = normalise(&hull_candidates(points, reference, axes, columns, search));
        if let Some(hull) = convex_hull_fast(&sample) {
            axes = HullShadow::new(&hull.vertices, &hull.triangles).polish(axes, search);
        }
    }
    let found = OrientedBox::enclosing_with_axes_about(points, axes, reference);
    if found.volume() < best.volume() {
        best = found;
    }
    Some(best)
}

/// A volume [`min_volume_box`] (with any search settings) never exceeds: that of the smaller of
/// the PCA box and the axis-aligned box, where the search starts. It tells, without the search,
/// that a fit would come out smaller than some size. `None` for no points.
///
/// ```
/// use boxgrasp::geometry::{min_volume_box, min_volume_box_bound};
/// use boxgrasp::math::Vec3;
/// let points: Vec<Vec3> = (0..50).map(|i| Vec3::new(i as f64, (i % 7) as f64, (i % 3) as f64)).collect();
/// assert!(min_volume_box(&points).unwrap().volume() <= min_volume_box_bound(&points).unwrap());
/// ```
pub fn min_volume_box_bound(points: &[Vec3]) -> Option<Real> {
    Some(Start::of(points)?.best.volume())
}

/// Where the search starts: the smaller of the PCA and the axis-aligned box, and the frame the
/// search measures in.
struct Start {
    best: OrientedBox,
    pca: OrientedBox,
    /// The centre of the points' bounds and their largest extent.
    reference: Vec3,
    scale: Real,
}

impl Start {
    fn of(points: &[Vec3]) -> Option<Self> {
        let (lo, hi) = bounds(points)?;
        let reference = (lo + hi) * 0.5;
        let scale = (hi - lo).max_element();
        let pca_axes = principal_axes_about(points, reference, scale);
        let pca = OrientedBox::enclosing_with_axes_about(points, pca_axes, reference);
        let aabb = OrientedBox::from_bounds(lo, hi);
        let best = if pca.volume() <= aabb.volume() { pca } else { aabb };
        Some(Self { best, pca, reference, scale })
    }
}

/// The axes (columns) of the best box of the normalised `sample` the facet-normal search finds.
fn search_axes(
    sample: &[Vec3],
    search: &MinVolumeSearch,
    pca_axes: Mat3,
    polish: bool,
) -> Option<Mat3> {
    match convex_hull_fast(sample) {
        Some(hull) => {
            let shadow = HullShadow::new(&hull.vertices, &hull.triangles);
            let small = hull.vertices.len() < search.small_hull_vertices;
            // With no extra polish starts, a small hull's spread directions join the coarse
            // search instead: one polish, from the best of them and the facet normals.
            let joined: Vec<Vec3> = if polish && small && search.small_hull_starts == 0 {
                fibonacci_hemisphere(search.small_hull_directions).collect()
            } else {
                Vec::new()
            };
            let coarse = shadow.search(search, pca_axes, &joined);
            // A reduced cloud is polished later, on a second reduction around the frame found.
            if !polish {
                return Some(coarse);
            }
            if !small || search.small_hull_starts == 0 || search.small_hull_directions == 0 {
                return Some(shadow.polish(coarse, search));
            }
            // A small hull's facets are few and can all miss the basin of the best box (a
            // 5-point cloud came out 1.8% above the exhaustive search): polish also from the
            // best boxes along directions spread over the sphere, cheap on so few vertices.
            let mut scratch = Scratch::default();
            let mut spread: Vec<(Real, Mat3)> = fibonacci_hemisphere(search.small_hull_directions)
                .filter_map(|d| shadow.box_along(d, &mut scratch))
                .collect();
            spread.sort_by(|a, b| a.0.total_cmp(&b.0));
            let starts = std::iter::once(coarse)
                .chain(spread.iter().take(search.small_hull_starts).map(|s| s.1));
            let mut best: Option<(Real, Mat3)> = None;
            for start in starts {
                let axes = shadow.polish(start, search);
                let volume =
                    shadow.box_along(axes.x_axis, &mut scratch).map_or(Real::INFINITY, |b| b.0);
                if best.is_none_or(|(v, _)| volume < v) {
                    best = Some((volume, axes));
                }
            }
            best.map(|(_, axes)| axes)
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

/// The pattern search stops after this many boxes tried.
const POLISH_EVALUATIONS: usize = 200;

/// `n` unit directions spread evenly over the upper hemisphere (a Fibonacci lattice; a box
/// axis and its opposite give the same box).
fn fibonacci_hemisphere(n: usize) -> impl Iterator<Item = Vec3> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n).map(move |i| {
        let z = 1.0 - (i as Real + 0.5) / n as Real;
        let r = (1.0 - z * z).sqrt();
        let phi = golden * i as Real;
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// The points a hull of a large cloud is built from: the lowest and highest point of every
/// column of three `grid_columns`^2 grids over the world axis pairs (all points when there are
/// at most `grid_columns`^2 of them). The hull of these misses the cloud's by a second-order
/// amount on smooth surfaces, which is all a facet search (the resting pose) needs.
pub(crate) fn hull_candidate_points(points: &[Vec3], grid_columns: usize) -> Vec<Vec3> {
    let search = MinVolumeSearch {
        exact_hull_points: grid_columns * grid_columns,
        ..MinVolumeSearch::default()
    };
    let reference = points.first().copied().unwrap_or(Vec3::ZERO);
    hull_candidates(points, reference, Mat3::IDENTITY, grid_columns, &search)
        .into_iter()
        .map(|i| points[i as usize])
        .collect()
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
    let chunk = points.len().div_ceil(rayon::current_num_threads().max(1)).max(PARALLEL_POINTS);
    let (lo, hi) = points
        .par_chunks(chunk)
        .map(|part| {
            part.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
                let q = local(p);
                (lower_corner(lo, q), upper_corner(hi, q))
            })
        })
        .reduce(
            || (Vec3::INFINITY, Vec3::NEG_INFINITY),
            |a, b| (lower_corner(a.0, b.0), upper_corner(a.1, b.1)),
        );
    let extent = hi - lo;
    let to_cell =
        Vec3::select(extent.cmpgt(Vec3::ZERO), Vec3::splat(g as Real) / extent, Vec3::ZERO);
    // Per grid (columns over an axis pair, height along the third axis): lowest and highest,
    // the first point of equal heights. Chunks of points side by side, merged in order.
    let column_extremes = |(part, part_points): (usize, &[Vec3])| {
        let mut lowest = vec![(Real::INFINITY, u32::MAX); 3 * g * g];
        let mut highest = vec![(Real::NEG_INFINITY, u32::MAX); 3 * g * g];
        for (k, p) in part_points.iter().enumerate() {
            let i = (part * chunk + k) as u32;
            let q = local(p);
            let t = (q - lo) * to_cell;
            let c = [t.x, t.y, t.z].map(|t| (t as usize).min(g - 1));
            for (grid, (a, b, height)) in
                [(c[0], c[1], q.z), (c[0], c[2], q.y), (c[1], c[2], q.x)].into_iter().enumerate()
            {
                let slot = (grid * g + a) * g + b;
                if height < lowest[slot].0 {
                    lowest[slot] = (height, i);
                }
                if height > highest[slot].0 {
                    highest[slot] = (height, i);
                }
            }
        }
        (lowest, highest)
    };
    let merge = |(mut lowest, mut highest): ColumnExtremes,
                 (later_lowest, later_highest): ColumnExtremes| {
        for (slot, later) in lowest.iter_mut().zip(later_lowest) {
            if later.0 < slot.0 {
                *slot = later;
            }
        }
        for (slot, later) in highest.iter_mut().zip(later_highest) {
            if later.0 > slot.0 {
                *slot = later;
            }
        }
        (lowest, highest)
    };
    let (lowest, highest) = points
        .par_chunks(chunk)
        .enumerate()
        .map(column_extremes)
        .reduce_with(merge)
        .expect("a large cloud has points");
    let mut kept = vec![false; points.len()];
    for &(_, i) in lowest.iter().chain(&highest) {
        if i != u32::MAX {
            kept[i as usize] = true;
        }
    }
    (0..points.len() as u32).filter(|&i| kept[i as usize]).collect()
}

/// The lowest and the highest point (height, index) of every column of the three grids.
type ColumnExtremes = (Vec<(Real, u32)>, Vec<(Real, u32)>);

/// Clouds are reduced in chunks of at least this many points, side by side.
const PARALLEL_POINTS: usize = 4096;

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
    /// Each facet's normal times twice its area.
    area_normals: Vec<Vec3>,
    /// The two end vertices of every edge.
    edge_vertices: Vec<[u32; 2]>,
    /// The two facets of every edge; an edge with only one facet (never on a closed hull) gets
    /// the extra facet index `normals.len()`, which always counts as parallel, so it is kept.
    edge_facets: Vec<[u32; 2]>,
    /// The largest distance of a vertex from the origin (bounds how fast a vertex's height
    /// changes as the direction turns).
    vertex_radius: Real,
}

/// The edges, facets and vertices of a hull that can matter for the directions within a chord
/// `radius` of `anchor`: the polish turns its direction in small steps, and testing only these
/// gives exactly the box that testing the whole hull gives.
struct Neighbourhood {
    anchor: Vec3,
    radius: Real,
    /// Edges (ascending) whose two facets do not both face, or both face away from, every
    /// direction within the radius: the only edges that can lie on the shadow's outline.
    edges: Vec<u32>,
    /// The facets of those edges.
    facets: Vec<u32>,
    /// Vertices that can be the lowest or the highest along a direction within the radius.
    extreme_vertices: Vec<u32>,
}

#[derive(Default)]
struct Scratch {
    stamp: Vec<u32>,
    generation: u32,
    facet_class: Vec<u8>,
    projected: Vec<Vec2>,
    outline: Vec<Vec2>,
}

impl<'a> HullShadow<'a> {
    fn new(vertices: &'a [Vec3], triangles: &[[u32; 3]]) -> Self {
        let area_normals: Vec<Vec3> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                (b - a).cross(c - a)
            })
            .collect();
        let normals = area_normals.iter().map(|n| n.normalize_or_zero()).collect();
        let open = triangles.len() as u32;
        let edges = pair_edges(triangles, open);
        let (edge_vertices, edge_facets) = edges.into_iter().unzip();
        let vertex_radius = vertices.iter().fold(0.0, |r: Real, v| r.max(v.length()));
        Self { vertices, normals, area_normals, edge_vertices, edge_facets, vertex_radius }
    }

    /// The coarse search: the largest facet of every direction bin (and the principal and world
    /// axes), then every facet normal in and around the best bins; each direction gets its exact
    /// best rectangle. [`Self::polish`] refines the result.
    fn search(&self, search: &MinVolumeSearch, pca_axes: Mat3, extra: &[Vec3]) -> Mat3 {
        let bins = search.direction_bins.max(1);
        let mut representative: Vec<Option<(Real, usize)>> = vec![None; 3 * bins * bins];
        let canonical_normals: Vec<Vec3> = self.normals.iter().map(|n| canonical(*n)).collect();
        for (f, n) in canonical_normals.iter().enumerate() {
            if *n == Vec3::ZERO {
                continue;
            }
            let slot = &mut representative[direction_bin(*n, bins)];
            let area = self.area_normals[f].length();
            if slot.is_none_or(|(largest, _)| area > largest) {
                *slot = Some((area, f));
            }
        }
        let mut directions: Vec<Vec3> =
            [pca_axes.x_axis, pca_axes.y_axis, pca_axes.z_axis, Vec3::X, Vec3::Y, Vec3::Z]
                .into_iter()
                .map(canonical)
                .collect();
        directions.extend(representative.iter().flatten().map(|&(_, f)| canonical_normals[f]));
        directions.extend(extra.iter().copied().map(canonical));
        // Only the best direction is kept unless some are refined: skip the hopeless ones then.
        let mut tried = if search.refined_bins == 0 {
            self.smallest_boxes_along(&directions)
        } else {
            self.boxes_along(&directions)
        };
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
        tried.extend(self.boxes_along(&near));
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
        let starts: Vec<Vec3> = [axes.x_axis, axes.y_axis, axes.z_axis]
            .into_iter()
            .take(search.polish_starts)
            .collect();
        // The starts are independent: run them side by side, keep the first of the best.
        let polished: Vec<Option<(Real, Mat3)>> = starts
            .par_iter()
            .with_min_len(if self.vertices.len() < PARALLEL_VERTICES { starts.len() } else { 1 })
            .map(|&start| self.polish_from(start, search))
            .collect();
        let mut best: Option<(Real, Mat3)> = None;
        for (volume, found) in polished.into_iter().flatten() {
            if best.is_none_or(|(v, _)| volume < v) {
                best = Some((volume, found));
            }
        }
        best.map_or(axes, |(_, a)| a)
    }

    /// The pattern search from the direction `start`: the volume and axes it ends on.
    ///
    /// It goes from `initial_step_rad` down to `final_step_rad`, moving the direction about the
    /// two axes across it and about their diagonals. The volume as a function of the direction
    /// has creases (where the extreme hull vertex or the rectangle's flush edge changes), and a
    /// crease oblique to both axes stops an axes-only search at a corner no axis move improves
    /// (on the PaCMan soup spoon 0.22 degrees from the best box and 0.19% above it); the
    /// diagonal moves walk along it. Measured on the 29 PaCMan scans (BENCHMARKS.md), this one
    /// search is as tight at the worst scan as an axes-only search continued with diagonals
    /// and a diagonal search run side by side, for 40% fewer instructions.
    fn polish_from(&self, start: Vec3, search: &MinVolumeSearch) -> Option<(Real, Mat3)> {
        let mut scratch = Scratch::default();
        // Every direction tried lies within a few steps of the last improvement: test only the
        // part of the hull that can matter there, rebuilt when the search walks out of it.
        let radius = (4.0 * search.initial_step_rad).clamp(1e-6, 2.5);
        let mut near = self.neighbourhood(start, radius);
        let (mut volume, mut found) = self.box_along_near(start, &near, &mut scratch)?;
        let mut d = start;
        let mut step = search.initial_step_rad;
        let mut evaluations = 0;
        while step >= search.final_step_rad && evaluations < POLISH_EVALUATIONS {
            let mut improved = false;
            let (u, w) = d.any_orthonormal_pair();
            let (p, q) = (
                (u + w) * std::f64::consts::FRAC_1_SQRT_2,
                (u - w) * std::f64::consts::FRAC_1_SQRT_2,
            );
            let moves = [
                (u, 1.0),
                (u, -1.0),
                (w, 1.0),
                (w, -1.0),
                (p, 1.0),
                (p, -1.0),
                (q, 1.0),
                (q, -1.0),
            ];
            for &(axis, sign) in &moves {
                let candidate =
                    (crate::math::Quat::from_axis_angle(axis, sign * step) * d).normalize();
                evaluations += 1;
                if (candidate - near.anchor).length() > near.radius {
                    near = self.neighbourhood(d, radius.max(2.0 * step));
                }
                if let Some((v, a)) = self.box_along_near(candidate, &near, &mut scratch)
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
        Some((volume, found))
    }

    /// [`Self::box_along`] for every direction of `directions`, side by side on large hulls,
    /// in the order given (directions that give no box are left out).
    fn boxes_along(&self, directions: &[Vec3]) -> Vec<(Real, Vec3, Mat3)> {
        let min_len =
            if self.vertices.len() < PARALLEL_VERTICES { directions.len().max(1) } else { 8 };
        let found: Vec<Option<(Real, Vec3, Mat3)>> = directions
            .par_iter()
            .with_min_len(min_len)
            .map_init(Scratch::default, |scratch, &d| {
                self.box_along(d, scratch).map(|(volume, axes)| (volume, d, axes))
            })
            .collect();
        found.into_iter().flatten().collect()
    }

    /// The boxes of [`Self::boxes_along`] that can be the smallest, in the order given: the
    /// directions go by increasing [`Self::volume_bound`], and those whose bound is above the
    /// best box found are skipped, so the smallest box is the one the full search finds.
    fn smallest_boxes_along(&self, directions: &[Vec3]) -> Vec<(Real, Vec3, Mat3)> {
        let mut order: Vec<(Real, usize)> = directions
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let bound = self.volume_bound(d) * (1.0 - BOUND_ROUNDING);
                (if bound.is_nan() { 0.0 } else { bound }, i)
            })
            .collect();
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let width = if self.vertices.len() < PARALLEL_VERTICES {
            1
        } else {
            rayon::current_num_threads().max(1)
        };
        // One scratch per direction of a batch, kept from batch to batch.
        let mut scratches: Vec<Scratch> = (0..width).map(|_| Scratch::default()).collect();
        let mut best = Real::INFINITY;
        let mut found: Vec<(usize, Real, Mat3)> = Vec::new();
        let (mut live, mut boxes) = (Vec::with_capacity(width), Vec::with_capacity(width));
        for batch in order.chunks(width) {
            live.clear();
            live.extend(batch.iter().filter(|(bound, _)| *bound <= best).map(|&(_, i)| i));
            if live.is_empty() {
                break; // the bounds only grow from here
            }
            if width == 1 {
                boxes.clear();
                boxes.push(self.box_along(directions[live[0]], &mut scratches[0]));
            } else {
                live.par_iter()
                    .zip(scratches.par_iter_mut())
                    .map(|(&i, scratch)| self.box_along(directions[i], scratch))
                    .collect_into_vec(&mut boxes);
            }
            for (&i, found_box) in live.iter().zip(&boxes) {
                if let Some((volume, axes)) = *found_box {
                    best = best.min(volume);
                    found.push((i, volume, axes));
                }
            }
        }
        found.sort_unstable_by_key(|f| f.0);
        found.into_iter().map(|(i, volume, axes)| (volume, directions[i], axes)).collect()
    }

    /// A volume no box with an axis along the unit direction `d` goes below: the hull's extent
    /// along `d` times the area of its shadow (half the facets' projected areas), which the
    /// box's rectangle encloses. It costs a dot product per facet and per vertex, a fraction of
    /// [`Self::box_along`].
    fn volume_bound(&self, d: Vec3) -> Real {
        // Four running sums and extremes side by side: one chain would wait on every add.
        let mut sums = [0.0; 4];
        let mut normals = self.area_normals.chunks_exact(4);
        for four in &mut normals {
            for k in 0..4 {
                sums[k] += four[k].dot(d).abs();
            }
        }
        let rest: Real = normals.remainder().iter().map(|w| w.dot(d).abs()).sum();
        let shadow = 0.25 * (sums.iter().sum::<Real>() + rest);
        let (mut lo, mut hi) = ([Real::INFINITY; 4], [Real::NEG_INFINITY; 4]);
        let mut vertices = self.vertices.chunks_exact(4);
        for four in &mut vertices {
            for k in 0..4 {
                let s = four[k].dot(d);
                (lo[k], hi[k]) = (lesser(lo[k], s), greater(hi[k], s));
            }
        }
        for v in vertices.remainder() {
            let s = v.dot(d);
            (lo[0], hi[0]) = (lesser(lo[0], s), greater(hi[0], s));
        }
        let lowest = lo.into_iter().fold(Real::INFINITY, lesser);
        let highest = hi.into_iter().fold(Real::NEG_INFINITY, greater);
        shadow * (highest - lowest)
    }

    /// The edges, facets and vertices that matter for directions within the chord `radius` of
    /// the unit direction `anchor` (see [`Neighbourhood`]).
    fn neighbourhood(&self, anchor: Vec3, radius: Real) -> Neighbourhood {
        // A unit normal's height changes by at most the chord; the margins cover rounding.
        let facet_margin = radius * (1.0 + 1e-6) + 1e-9;
        let side = |f: u32| -> u8 {
            let Some(n) = self.normals.get(f as usize) else { return 0 };
            let s = n.dot(anchor);
            u8::from(s > facet_margin) | (u8::from(s < -facet_margin) << 1)
        };
        let sides: Vec<u8> = (0..=self.normals.len() as u32).map(side).collect();
        let mut edges = Vec::new();
        let mut facet_used = vec![false; self.normals.len() + 1];
        for (e, &[f, g]) in self.edge_facets.iter().enumerate() {
            let (a, b) = (sides[f as usize], sides[g as usize]);
            // Both surely facing, or both surely facing away: never on the outline.
            if a != 0 && a == b {
                continue;
            }
            edges.push(e as u32);
            facet_used[f as usize] = true;
            facet_used[g as usize] = true;
        }
        let facets = (0..self.normals.len() as u32).filter(|&f| facet_used[f as usize]).collect();
        let heights: Vec<Real> = self.vertices.iter().map(|p| p.dot(anchor)).collect();
        let (lo, hi) = heights.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), &h| {
            (lesser(lo, h), greater(hi, h))
        });
        // A vertex's height changes by at most its distance from the origin times the chord.
        let slack = 2.0 * self.vertex_radius * radius * (1.0 + 1e-6) + 1e-9;
        let extreme_vertices = (0..self.vertices.len() as u32)
            .filter(|&v| {
                let h = heights[v as usize];
                h >= hi - slack || h <= lo + slack
            })
            .collect();
        Neighbourhood { anchor, radius, edges, facets, extreme_vertices }
    }

    /// The best box with one axis along the unit direction `d`: its volume and axes
    /// `(d, rectangle side, rectangle other side)`.
    fn box_along(&self, d: Vec3, scratch: &mut Scratch) -> Option<(Real, Mat3)> {
        scratch.facet_class.clear();
        scratch.facet_class.extend(self.normals.iter().map(|n| facet_class(n.dot(d))));
        scratch.facet_class.push(0);
        self.box_along_edges(d, 0..self.edge_facets.len(), self.vertices.iter(), scratch)
    }

    /// [`Self::box_along`] testing only the part of the hull in `near`, which must hold `d`:
    /// the same result.
    fn box_along_near(
        &self,
        d: Vec3,
        near: &Neighbourhood,
        scratch: &mut Scratch,
    ) -> Option<(Real, Mat3)> {
        debug_assert!((d - near.anchor).length() <= near.radius);
        // Only the facets of the edges tested are read; the extra open facet is parallel.
        scratch.facet_class.resize(self.normals.len() + 1, 0);
        for &f in &near.facets {
            scratch.facet_class[f as usize] = facet_class(self.normals[f as usize].dot(d));
        }
        scratch.facet_class[self.normals.len()] = 0;
        let edges = near.edges.iter().map(|&e| e as usize);
        let vertices = near.extreme_vertices.iter().map(|&v| &self.vertices[v as usize]);
        self.box_along_edges(d, edges, vertices, scratch)
    }

    /// The best box along `d` from the outline on `edges` (ascending; `scratch.facet_class`
    /// filled for their facets) and the extent over `vertices`.
    fn box_along_edges<'v>(
        &self,
        d: Vec3,
        edges: impl Iterator<Item = usize>,
        vertices: impl Iterator<Item = &'v Vec3>,
        scratch: &mut Scratch,
    ) -> Option<(Real, Mat3)> {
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
        for e in edges {
            let [f, g] = self.edge_facets[e];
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
        let (lo, hi) = vertices.fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            let s = p.dot(d);
            (lesser(lo, s), greater(hi, s))
        });
        convex_hull_2d_in_place(&mut scratch.projected, &mut scratch.outline);
        let rect = min_area_rectangle(&scratch.outline)?;
        let a = (u * rect.axis.x + w * rect.axis.y).normalize();
        Some((rect.area() * (hi - lo), Mat3::from_cols(d, a, d.cross(a))))
    }
}

/// [`HullShadow::volume_bound`] is shrunk by this share before it is compared, so its rounding
/// never skips a direction whose box is as small as the best.
const BOUND_ROUNDING: Real = 1e-9;

/// Hulls with fewer vertices than this are searched on one thread (too little work to share).
const PARALLEL_VERTICES: usize = 128;

/// How a facet with height `s = normal . d` sees the direction `d`: 1 facing it, 2 facing
/// away, 0 parallel (within a tolerance).
fn facet_class(s: Real) -> u8 {
    const FACING_TOLERANCE: Real = 1e-12;
    u8::from(s > FACING_TOLERANCE) | (u8::from(s < -FACING_TOLERANCE) << 1)
}

/// The edges of a triangle mesh with their two facets, sorted: each edge once, its vertices in
/// the order of the lower-numbered facet, which comes first; an edge with no facet on its other
/// side (never on a closed hull) gets the facet `open`. The directed edges `a -> b` are listed
/// by their start vertex (a counting sort), so the neighbour across one (the last facet with
/// `b -> a`) is found among the few edges leaving `b`: O(facets).
fn pair_edges(triangles: &[[u32; 3]], open: u32) -> Vec<([u32; 2], [u32; 2])> {
    let vertex_count = triangles.iter().flatten().max().map_or(0, |&v| v as usize + 1);
    // Directed edges grouped by start vertex: (end, facet), sorted.
    let mut starts = vec![0usize; vertex_count + 1];
    for t in triangles {
        for &a in t {
            starts[a as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        starts[v + 1] += starts[v];
    }
    let mut fill = starts.clone();
    let mut leaving = vec![(0u32, 0u32); triangles.len() * 3];
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            leaving[fill[a as usize]] = (b, f as u32);
            fill[a as usize] += 1;
        }
    }
    for a in 0..vertex_count {
        leaving[starts[a]..starts[a + 1]].sort_unstable();
    }
    let mut edges = Vec::with_capacity(triangles.len() * 3 / 2 + 1);
    for a in 0..vertex_count {
        for &(b, f) in &leaving[starts[a]..starts[a + 1]] {
            let back = &leaving[starts[b as usize]..starts[b as usize + 1]];
            match back.iter().rev().find(|&&(c, _)| c as usize == a) {
                Some(&(_, g)) if f < g => edges.push(([a as u32, b], [f, g])),
                Some(_) => {}
                None => edges.push(([a as u32, b], [f, open])),
            }
        }
    }
    if !edges.is_sorted() {
        edges.sort_unstable();
    }
    edges
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};

    use super::*;
    use crate::geometry::convex_hull;

    /// The first smallest box of a list, as the coarse search picks it.
    fn smallest(boxes: &[(Real, Vec3, Mat3)]) -> (Real, Vec3, Mat3) {
        *boxes.iter().min_by(|a, b| a.0.total_cmp(&b.0)).expect("some box")
    }

    #[test]
    fn skipping_by_the_volume_bound_keeps_the_smallest_box() {
        let (mut kept_boxes, mut all_boxes) = (0, 0);
        for seed in 0..60u64 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let stretch = Vec3::new(1.0, rng.random_range(0.1..1.0), rng.random_range(0.01..0.5));
            let turn = crate::math::Quat::from_euler(
                glam::EulerRot::XYZ,
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            );
            let n = rng.random_range(10..400);
            let points: Vec<Vec3> = (0..n)
                .map(|_| {
                    let p = Vec3::new(rng.random(), rng.random(), rng.random()) * 2.0 - 1.0;
                    turn * (p.normalize_or_zero() * stretch)
                })
                .collect();
            let hull = convex_hull(&points).expect("a 3D cloud");
            let shadow = HullShadow::new(&hull.vertices, &hull.triangles);
            let directions: Vec<Vec3> = shadow.normals.iter().map(|n| canonical(*n)).collect();
            let all = shadow.boxes_along(&directions);
            let kept = shadow.smallest_boxes_along(&directions);
            (kept_boxes, all_boxes) = (kept_boxes + kept.len(), all_boxes + all.len());
            assert_eq!(smallest(&kept), smallest(&all), "seed {seed}");
            for (volume, d, _) in &all {
                assert!(shadow.volume_bound(*d) <= volume * (1.0 + 1e-12), "seed {seed}");
            }
        }
        // The bound skips most directions (else the test would not test the skipping).
        assert!(kept_boxes * 2 < all_boxes, "{kept_boxes} of {all_boxes}");
    }
}
