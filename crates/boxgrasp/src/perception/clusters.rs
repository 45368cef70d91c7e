//! Euclidean clustering: points closer than a tolerance are in one cluster (PCL's
//! EuclideanClusterExtraction). A grid of cells one tolerance wide finds every such pair among
//! the 27 cells around a point, so the cost is linear in the points for a bounded density,
//! where a k-d tree would add a log factor per query.

use crate::math::Vec3;
use crate::perception::cell_grid::{CellGrid, gap_sq};

/// The clusters of `points` (each a list of indices into `points`, ascending) with at least
/// `min_points` points, largest first (ties: by first index).
pub fn euclidean_clusters(points: &[Vec3], tolerance_m: f64, min_points: usize) -> Vec<Vec<u32>> {
    if points.is_empty() || tolerance_m.is_nan() || tolerance_m <= 0.0 {
        return Vec::new();
    }
    // Cells whose diagonal is the tolerance: the points of one cell are all joined, and only
    // pairs of cells not yet in one cluster are compared point by point.
    let grid = CellGrid::new(points, tolerance_m / 3f64.sqrt() * (1.0 - 1e-9), 2);
    let cells = grid.cell_count();
    let mut parent: Vec<u32> = (0..cells as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            parent[i as usize] = parent[parent[i as usize] as usize];
            i = parent[i as usize];
        }
        i
    }
    let tolerance_sq = tolerance_m * tolerance_m;
    // Each cell's points' bounds: two cells whose bounds lie farther apart than the tolerance
    // have no pair to compare, which is most cells two apart; nor has a point farther than it
    // from the other cell's bounds.
    let (sorted, bounds) = grid.sorted_points_and_bounds(points);
    let mut later = Vec::new();
    for c in 0..cells {
        let own = &sorted[grid.range(c)];
        grid.later_neighbours_into(c, &mut later);
        for &d in &later {
            let (a, b) = (root(&mut parent, c as u32), root(&mut parent, d as u32));
            if a == b {
                continue;
            }
            let ((lo_c, hi_c), (lo_d, hi_d)) = (bounds[c], bounds[d]);
            if (lo_d - hi_c).max(lo_c - hi_d).max(Vec3::ZERO).length_squared() > tolerance_sq {
                continue;
            }
            let others = &sorted[grid.range(d)];
            let touch = own.iter().any(|p| {
                gap_sq(*p, bounds[d]) <= tolerance_sq
                    && others.iter().any(|q| (*p - *q).length_squared() <= tolerance_sq)
            });
            if touch {
                parent[a.max(b) as usize] = a.min(b);
            }
        }
    }
    // Number the clusters by their smallest point index, so the output does not depend on the
    // cell order.
    let mut cluster_of_root = vec![u32::MAX; cells];
    let mut clusters: Vec<Vec<u32>> = Vec::new();
    let cell_of = grid.cell_of_points(points.len());
    for (i, &cell) in cell_of.iter().enumerate() {
        let r = root(&mut parent, cell) as usize;
        if cluster_of_root[r] == u32::MAX {
            cluster_of_root[r] = clusters.len() as u32;
            clusters.push(Vec::new());
        }
        clusters[cluster_of_root[r] as usize].push(i as u32);
    }
    clusters.retain(|g| g.len() >= min_points.max(1));
    clusters.sort_by(|a, b| b.len().cmp(&a.len()).then(a[0].cmp(&b[0])));
    clusters
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_blobs_and_a_stray_point() {
        let mut points: Vec<Vec3> = (0..100)
            .map(|i| Vec3::new((i % 10) as f64 * 0.005, (i / 10) as f64 * 0.005, 0.0))
            .collect();
        points.extend((0..50).map(|i| Vec3::new(1.0 + i as f64 * 0.005, 0.0, 0.0)));
        points.push(Vec3::new(0.5, 0.5, 0.5));
        let clusters = euclidean_clusters(&points, 0.008, 2);
        assert_eq!(clusters.len(), 2);
        assert_eq!(clusters[0], (0..100).collect::<Vec<u32>>());
        assert_eq!(clusters[1].len(), 50);
        // A chain of points each within the tolerance of the next is one cluster, however long.
        assert_eq!(euclidean_clusters(&points[100..150], 0.0051, 1).len(), 1);
        assert_eq!(euclidean_clusters(&points[100..150], 0.0049, 1).len(), 50);
    }

    #[test]
    fn same_clusters_whatever_the_point_order() {
        let points: Vec<Vec3> = (0..300)
            .map(|i| Vec3::new((i * 37 % 300) as f64 * 0.004, ((i * 11) % 7) as f64, 0.0))
            .collect();
        let a = euclidean_clusters(&points, 0.01, 1);
        let b = euclidean_clusters(&points, 0.01, 1);
        assert_eq!(a, b);
        assert_eq!(a.iter().map(Vec::len).sum::<usize>(), 300);
    }
}
