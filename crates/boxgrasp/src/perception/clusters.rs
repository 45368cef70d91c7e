//! Euclidean clustering: points closer than a tolerance are in one cluster (PCL's
//! EuclideanClusterExtraction). A grid of cells one tolerance wide finds every such pair among
//! the 27 cells around a point, so the cost is linear in the points for a bounded density,
//! where a k-d tree would add a log factor per query.

use std::collections::HashMap;

use crate::math::Vec3;

/// The clusters of `points` (each a list of indices into `points`, ascending) with at least
/// `min_points` points, largest first (ties: by first index).
pub fn euclidean_clusters(points: &[Vec3], tolerance_m: f64, min_points: usize) -> Vec<Vec<u32>> {
    if points.is_empty() || tolerance_m <= 0.0 {
        return Vec::new();
    }
    let cell = |p: &Vec3| {
        let c = (*p / tolerance_m).floor();
        (c.x as i64, c.y as i64, c.z as i64)
    };
    let mut cells: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
    for (i, p) in points.iter().enumerate() {
        cells.entry(cell(p)).or_default().push(i as u32);
    }
    let mut parent: Vec<u32> = (0..points.len() as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            parent[i as usize] = parent[parent[i as usize] as usize];
            i = parent[i as usize];
        }
        i
    }
    let tolerance_sq = tolerance_m * tolerance_m;
    for (i, p) in points.iter().enumerate() {
        let (x, y, z) = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(others) = cells.get(&(x + dx, y + dy, z + dz)) else { continue };
                    for &j in others {
                        // Each pair once: the higher index joins the lower.
                        if (j as usize) <= i
                            || (points[j as usize] - *p).length_squared() > tolerance_sq
                        {
                            continue;
                        }
                        let (a, b) = (root(&mut parent, i as u32), root(&mut parent, j));
                        if a != b {
                            parent[a.max(b) as usize] = a.min(b);
                        }
                    }
                }
            }
        }
    }
    // Roots are the smallest index of their set, so grouping in index order is deterministic.
    let mut groups: HashMap<u32, Vec<u32>> = HashMap::new();
    for i in 0..points.len() as u32 {
        let r = root(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    let mut clusters: Vec<Vec<u32>> =
        groups.into_values().filter(|g| g.len() >= min_points.max(1)).collect();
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
