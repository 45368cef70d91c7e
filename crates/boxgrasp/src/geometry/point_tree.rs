//! A bounding-volume hierarchy over the object's points (median splits along the longest side,
//! axis-aligned node boxes), built once per plan. It answers "is any point inside this oriented
//! box?" by skipping whole nodes that a separating axis proves disjoint and accepting whole nodes
//! that lie inside, so a query costs about the number of nodes along the box's surface rather
//! than the number of points. It also answers k-nearest-neighbour queries for normal estimation.

use crate::math::Vec3;

/// Points per leaf: small enough that leaves near a hand box are cheap to test point by point.
const LEAF_SIZE: usize = 8;

#[derive(Clone, Copy, Debug)]
struct Node {
    /// Centre and half extents of the axis-aligned box of the node's points.
    center: Vec3,
    half: Vec3,
    /// The node's points are `points[start..end]`.
    start: u32,
    end: u32,
    /// Index of the first child (the second is `first_child + 1`); 0 for a leaf.
    first_child: u32,
}

/// An oriented box as the queries want it: centre, unit axes (object frame), half extents, and
/// the half extents of its axis-aligned bounding box.
#[derive(Clone, Copy, Debug)]
pub struct BoxQuery {
    /// The box's centre, object frame.
    pub center: Vec3,
    /// The box's unit, orthogonal axes, object frame.
    pub axes: [Vec3; 3],
    /// Half the side lengths along `axes`, metres.
    pub half_extents: Vec3,
    abs_axes: [Vec3; 3],
    aabb_half: Vec3,
}

impl BoxQuery {
    /// A box with centre `center`, unit orthogonal `axes` and `half_extents` along them.
    pub fn new(center: Vec3, axes: [Vec3; 3], half_extents: Vec3) -> Self {
        let abs_axes = axes.map(Vec3::abs);
        let aabb_half = abs_axes[0] * half_extents.x
            + abs_axes[1] * half_extents.y
            + abs_axes[2] * half_extents.z;
        Self { center, axes, half_extents, abs_axes, aabb_half }
    }

    /// Whether `p` lies inside the closed box.
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
        let d = p - self.center;
        d.dot(self.axes[0]).abs() <= self.half_extents.x
            && d.dot(self.axes[1]).abs() <= self.half_extents.y
            && d.dot(self.axes[2]).abs() <= self.half_extents.z
    }
}

/// How an axis-aligned node box relates to an oriented query box.
enum Overlap {
    Disjoint,
    Inside,
    Partial,
}

/// A bounding-volume hierarchy over points.
#[derive(Clone, Debug)]
pub struct PointTree {
    nodes: Vec<Node>,
    /// The points, reordered so that every node's points are contiguous.
    points: Vec<Vec3>,
    /// `original[i]` is the input index of `points[i]`.
    original: Vec<u32>,
}

impl PointTree {
    /// Build the tree over `points`: sort them along a Morton (z-order) curve, split ranges at
    /// the highest differing code bit (an octree-like hierarchy, Karras 2012 "Maximizing
    /// parallelism in the construction of BVHs"), then fit node boxes bottom-up. O(n log n)
    /// for the sort, O(n) for the rest.
    pub fn new(points: &[Vec3]) -> Self {
        let Some(&first) = points.first() else {
            return Self { nodes: Vec::new(), points: Vec::new(), original: Vec::new() };
        };
        let (lo, hi) = points.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let extent = (hi - lo).max_element();
        let scale = if extent > 0.0 { MORTON_CELLS / extent } else { 0.0 };
        let keys: Vec<u32> = points.iter().map(|p| morton_code((*p - lo) * scale)).collect();
        let (codes, original) = radix_sort(&keys);
        let points: Vec<Vec3> = original.iter().map(|&i| points[i as usize]).collect();

        // Ranges breadth-first, so that the two children of a node are adjacent.
        let mut nodes = Vec::with_capacity(points.len() / 2 + 1);
        let empty = Node { center: Vec3::ZERO, half: Vec3::ZERO, start: 0, end: 0, first_child: 0 };
        nodes.push(Node { end: points.len() as u32, ..empty });
        let mut next = 0;
        while next < nodes.len() {
            let (start, end) = (nodes[next].start as usize, nodes[next].end as usize);
            if end - start > LEAF_SIZE {
                let (a, b) = (codes[start], codes[end - 1]);
                let mid = if a == b {
                    (start + end) / 2
                } else {
                    let bit = 31 - (a ^ b).leading_zeros();
                    start + codes[start..end].partition_point(|c| (c >> bit) & 1 == 0)
                };
                nodes[next].first_child = nodes.len() as u32;
                nodes.push(Node { start: start as u32, end: mid as u32, ..empty });
                nodes.push(Node { start: mid as u32, end: end as u32, ..empty });
            }
            next += 1;
        }
        // Boxes bottom-up: children come after their parent.
        let mut bounds = vec![(Vec3::ZERO, Vec3::ZERO); nodes.len()];
        for id in (0..nodes.len()).rev() {
            let node = nodes[id];
            bounds[id] = if node.first_child == 0 {
                let leaf = &points[node.start as usize..node.end as usize];
                leaf.iter().fold((leaf[0], leaf[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
            } else {
                let (a, b) =
                    (bounds[node.first_child as usize], bounds[node.first_child as usize + 1]);
                (a.0.min(b.0), a.1.max(b.1))
            };
            let (lo, hi) = bounds[id];
            nodes[id].center = (lo + hi) * 0.5;
            nodes[id].half = (hi - lo) * 0.5;
        }
        Self { nodes, points, original }
    }

    /// How many points the tree holds.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the tree holds no points (every query is then false).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Whether any point lies inside the closed oriented box.
    pub fn any_inside(&self, query: &BoxQuery) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack = [0u32; 64];
        let mut depth = 1;
        while depth > 0 {
            depth -= 1;
            let node = &self.nodes[stack[depth] as usize];
            match overlap(node, query) {
                Overlap::Disjoint => {}
                Overlap::Inside => return true,
                Overlap::Partial if node.first_child == 0 => {
                    let points = &self.points[node.start as usize..node.end as usize];
                    if points.iter().any(|p| query.contains(*p)) {
                        return true;
                    }
                }
                Overlap::Partial => {
                    stack[depth] = node.first_child;
                    stack[depth + 1] = node.first_child + 1;
                    depth += 2;
                }
            }
        }
        false
    }

    /// Whether any point lies within `distance_m` (Euclidean) of the closed oriented box: the
    /// box grown by the distance along its axes holds every such point, and more at its edges
    /// and corners, so the points it holds are measured.
    pub fn any_within(&self, query: &BoxQuery, distance_m: f64) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let grown = BoxQuery::new(
            query.center,
            query.axes,
            query.half_extents + Vec3::splat(distance_m.max(0.0)),
        );
        let limit = distance_m * distance_m;
        let near = |p: &Vec3| {
            let d = *p - query.center;
            let outside =
                Vec3::new(d.dot(query.axes[0]), d.dot(query.axes[1]), d.dot(query.axes[2])).abs()
                    - query.half_extents;
            outside.max(Vec3::ZERO).length_squared() <= limit
        };
        let mut stack = [0u32; 64];
        let mut depth = 1;
        while depth > 0 {
            depth -= 1;
            let node = &self.nodes[stack[depth] as usize];
            match overlap(node, &grown) {
                Overlap::Disjoint => {}
                Overlap::Partial if node.first_child != 0 => {
                    stack[depth] = node.first_child;
                    stack[depth + 1] = node.first_child + 1;
                    depth += 2;
                }
                _ => {
                    let points = &self.points[node.start as usize..node.end as usize];
                    if points.iter().any(near) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The input indices of the `k` points nearest to `target` (fewer when the tree holds fewer),
    /// nearest first.
    pub fn k_nearest(&self, target: Vec3, k: usize) -> Vec<u32> {
        // (squared distance, index into self.points), kept sorted, at most k long.
        let mut best: Vec<(f64, u32)> = Vec::with_capacity(k + 1);
        if k == 0 || self.nodes.is_empty() {
            return Vec::new();
        }
        let mut stack = vec![0u32];
        while let Some(id) = stack.pop() {
            let node = &self.nodes[id as usize];
            let gap = ((target - node.center).abs() - node.half).max(Vec3::ZERO);
            if best.len() == k && gap.length_squared() > best[k - 1].0 {
                continue;
            }
            if node.first_child == 0 {
                for i in node.start..node.end {
                    let d = (self.points[i as usize] - target).length_squared();
                    if best.len() < k || d < best[k - 1].0 {
                        let at = best.partition_point(|(bd, _)| *bd <= d);
                        best.insert(at, (d, i));
                        best.truncate(k);
                    }
                }
            } else {
                // Visit the nearer child first (pushed last).
                let (a, b) = (node.first_child, node.first_child + 1);
                let da = (target - self.nodes[a as usize].center).length_squared();
                let db = (target - self.nodes[b as usize].center).length_squared();
                if da < db {
                    stack.extend([b, a]);
                } else {
                    stack.extend([a, b]);
                }
            }
        }
        best.into_iter().map(|(_, i)| self.original[i as usize]).collect()
    }
}

/// Cells per axis of the Morton grid (10 bits per coordinate: a 0.25 mm grid on a 25 cm
/// object; points sharing a cell are split by count).
const MORTON_CELLS: f64 = ((1u32 << 10) - 1) as f64;

/// The 30-bit Morton code of a point already scaled into `[0, MORTON_CELLS]^3`.
fn morton_code(scaled: Vec3) -> u32 {
    let spread = |v: f64| -> u32 {
        let mut x = (v.clamp(0.0, MORTON_CELLS) as u32) & 0x3ff;
        x = (x | x << 16) & 0x030000ff;
        x = (x | x << 8) & 0x0300f00f;
        x = (x | x << 4) & 0x030c30c3;
        x = (x | x << 2) & 0x09249249;
        x
    };
    spread(scaled.x) << 2 | spread(scaled.y) << 1 | spread(scaled.z)
}

/// The keys sorted (least-significant-digit radix sort, three 10-bit digits: O(n)) and, for
/// each, its index in `keys`. Stable, so equal codes keep input order.
fn radix_sort(keys: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let mut order: Vec<u32> = (0..keys.len() as u32).collect();
    let mut scratch = vec![0u32; keys.len()];
    for shift in [0, 10, 20] {
        let mut counts = [0usize; 1025];
        for &i in &order {
            counts[((keys[i as usize] >> shift) & 0x3ff) as usize + 1] += 1;
        }
        for d in 1..1025 {
            counts[d] += counts[d - 1];
        }
        for &i in &order {
            let digit = ((keys[i as usize] >> shift) & 0x3ff) as usize;
            scratch[counts[digit]] = i;
            counts[digit] += 1;
        }
        std::mem::swap(&mut order, &mut scratch);
    }
    (order.iter().map(|&i| keys[i as usize]).collect(), order)
}

/// Separating-axis test of an axis-aligned node box against an oriented box, on the three world
/// axes and the three box axes (the nine edge-pair axes are skipped: a node they would separate
/// is merely opened, never wrongly accepted).
#[inline]
fn overlap(node: &Node, q: &BoxQuery) -> Overlap {
    let t = node.center - q.center;
    let world_gap = t.abs() - node.half - q.aabb_half;
    if world_gap.max_element() > 0.0 {
        return Overlap::Disjoint;
    }
    let mut inside = true;
    for i in 0..3 {
        let d = t.dot(q.axes[i]).abs();
        let r = node.half.dot(q.abs_axes[i]);
        let h = q.half_extents[i];
        if d > h + r {
            return Overlap::Disjoint;
        }
        inside &= d + r <= h;
    }
    if inside { Overlap::Inside } else { Overlap::Partial }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_points(n: usize, seed: u64) -> Vec<Vec3> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                Vec3::new(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(0.0..0.02),
                )
            })
            .collect()
    }

    #[test]
    fn box_queries_agree_with_a_loop_over_all_points() {
        let points = random_points(3000, 1);
        let tree = PointTree::new(&points);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut hits = 0;
        for _ in 0..2000 {
            let rotation = crate::math::Quat::from_scaled_axis(Vec3::new(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            ));
            let m = crate::math::Mat3::from_quat(rotation);
            let q = BoxQuery::new(
                Vec3::new(
                    rng.random_range(-0.12..0.12),
                    rng.random_range(-0.07..0.07),
                    rng.random_range(-0.02..0.04),
                ),
                [m.x_axis, m.y_axis, m.z_axis],
                Vec3::new(
                    rng.random_range(0.0001..0.03),
                    rng.random_range(0.0001..0.01),
                    rng.random_range(0.0001..0.005),
                ),
            );
            let expected = points.iter().any(|p| q.contains(*p));
            assert_eq!(tree.any_inside(&q), expected);
            hits += usize::from(expected);
        }
        assert!(hits > 200 && hits < 1800, "{hits}");
    }

    #[test]
    fn distance_queries_agree_with_a_loop_over_all_points() {
        // Few points, so that many queries find their nearest point off an edge or a corner.
        let points = random_points(60, 3);
        let tree = PointTree::new(&points);
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let (mut hits, mut corner_misses) = (0, 0);
        for _ in 0..3000 {
            let m = crate::math::Mat3::from_quat(crate::math::Quat::from_scaled_axis(Vec3::new(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            )));
            let q = BoxQuery::new(
                Vec3::new(
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.05..0.07),
                ),
                [m.x_axis, m.y_axis, m.z_axis],
                Vec3::new(
                    rng.random_range(0.0001..0.02),
                    rng.random_range(0.0001..0.01),
                    rng.random_range(0.0001..0.005),
                ),
            );
            let reach = rng.random_range(0.0..0.03);
            let distance = |p: &Vec3| {
                let d = *p - q.center;
                let local = Vec3::new(d.dot(q.axes[0]), d.dot(q.axes[1]), d.dot(q.axes[2]));
                (local.abs() - q.half_extents).max(Vec3::ZERO).length()
            };
            let expected = points.iter().any(|p| distance(p) <= reach);
            assert_eq!(tree.any_within(&q, reach), expected);
            let grown = BoxQuery::new(q.center, q.axes, q.half_extents + Vec3::splat(reach));
            corner_misses += usize::from(!expected && tree.any_inside(&grown));
            hits += usize::from(expected);
        }
        assert!(hits > 300 && hits < 2700, "{hits}");
        // Points the grown box holds but the distance does not: what the query is for.
        assert!(corner_misses > 20, "{corner_misses}");
    }

    #[test]
    fn nearest_neighbours_agree_with_sorting() {
        let mut points = random_points(500, 3);
        points.extend_from_slice(&points.clone()[..20]); // duplicates
        let tree = PointTree::new(&points);
        for target in [Vec3::ZERO, Vec3::new(0.3, 0.0, 0.0), points[7]] {
            let got = tree.k_nearest(target, 10);
            let mut all: Vec<f64> = points.iter().map(|p| (*p - target).length_squared()).collect();
            all.sort_by(f64::total_cmp);
            let dist: Vec<f64> =
                got.iter().map(|&i| (points[i as usize] - target).length_squared()).collect();
            assert_eq!(dist, all[..10]);
        }
        assert_eq!(tree.k_nearest(Vec3::ZERO, 2000).len(), 520);
    }

    #[test]
    fn morton_codes_interleave_bits() {
        assert_eq!(morton_code(Vec3::new(1.0, 0.0, 0.0)), 0b100);
        assert_eq!(morton_code(Vec3::new(0.0, 1.0, 1.0)), 0b011);
        assert_eq!(morton_code(Vec3::new(2.0, 0.0, 0.0)), 0b100_000);
        assert_eq!(morton_code(Vec3::splat(MORTON_CELLS)), (1u32 << 30) - 1);
        let keys = [5u32, 1 << 25, 3, 5, 0, 1 << 12];
        let (sorted, order) = radix_sort(&keys);
        assert_eq!(sorted, [0, 3, 5, 5, 1 << 12, 1 << 25]);
        assert_eq!(order, [4, 2, 0, 3, 5, 1]);
    }

    #[test]
    fn empty_and_tiny_trees() {
        let q = BoxQuery::new(Vec3::ZERO, [Vec3::X, Vec3::Y, Vec3::Z], Vec3::splat(1.0));
        assert!(!PointTree::new(&[]).any_inside(&q));
        assert!(PointTree::new(&[]).k_nearest(Vec3::ZERO, 3).is_empty());
        let one = PointTree::new(&[Vec3::splat(0.5)]);
        assert!(one.any_inside(&q));
        // Many identical points must not break the median splits.
        let same = PointTree::new(&vec![Vec3::splat(2.0); 100]);
        assert!(!same.any_inside(&q));
        assert_eq!(same.k_nearest(Vec3::ZERO, 5).len(), 5);
    }
}
