//! Cleaning a sensor cloud: crop, voxel downsample, statistical outlier removal. Each step is
//! linear or n log n in the points, and deterministic (no hash-map order leaks into the output).

use rayon::prelude::*;

use crate::math::Vec3;
use crate::perception::cell_grid::CellGrid;

/// The finite points inside the closed axis-aligned box `[lo, hi]` (when given) whose depth
/// `depth_of(p)` lies in `depth_range_m` (when given).
pub fn crop(
    points: &[Vec3],
    aabb: Option<(Vec3, Vec3)>,
    depth_range_m: Option<(f64, f64)>,
    depth_of: impl Fn(Vec3) -> f64 + Sync,
) -> Vec<Vec3> {
    points
        .iter()
        .copied()
        .filter(|p| p.is_finite())
        .filter(|p| aabb.is_none_or(|(lo, hi)| p.cmpge(lo).all() && p.cmple(hi).all()))
        .filter(|p| depth_range_m.is_none_or(|(near, far)| (near..=far).contains(&depth_of(*p))))
        .collect()
}

/// One point per occupied cubic voxel of side `voxel_m`: the mean of its points. The voxels come
/// out in the order of their integer coordinates, so the result does not depend on the input's
/// order. `voxel_m <= 0` returns the points unchanged.
pub fn voxel_downsample(points: &[Vec3], voxel_m: f64) -> Vec<Vec3> {
    if voxel_m <= 0.0 || points.is_empty() {
        return points.to_vec();
    }
    let lo = points.iter().fold(Vec3::splat(f64::INFINITY), |lo, p| lo.min(*p));
    // 21 bits per axis: 2 million voxels along each, 10 km at 5 mm. Larger clouds share voxels
    // at the far end, which only merges points there.
    const MAX: u64 = (1 << 21) - 1;
    let key = |p: &Vec3| {
        // p >= lo, so truncation is the floor (and much cheaper than libm's).
        let c = (*p - lo) / voxel_m;
        let clamp = |v: f64| (v as u64).min(MAX);
        clamp(c.x) << 42 | clamp(c.y) << 21 | clamp(c.z)
    };
    let mut keyed: Vec<(u64, u32)> =
        points.par_iter().enumerate().map(|(i, p)| (key(p), i as u32)).collect();
    keyed.par_sort_unstable();
    let mut out = Vec::new();
    let mut start = 0;
    while start < keyed.len() {
        let end = start + keyed[start..].partition_point(|(k, _)| *k == keyed[start].0);
        let sum = keyed[start..end].iter().fold(Vec3::ZERO, |s, (_, i)| s + points[*i as usize]);
        out.push(sum / (end - start) as f64);
        start = end;
    }
    out
}

/// The points whose mean distance to their `neighbours` nearest others is at most the mean of
/// that distance over all points plus `std_ratio` standard deviations (PCL's
/// StatisticalOutlierRemoval): isolated points, such as flying pixels, go. Neighbours are
/// searched within `radius_m` (a grid, linear in the points); a point with fewer there counts
/// them at `radius_m`, so it is at least as far out as it really is.
pub fn remove_statistical_outliers(
    points: &[Vec3],
    neighbours: usize,
    std_ratio: f64,
    radius_m: f64,
) -> Vec<Vec3> {
    if points.len() <= neighbours || neighbours == 0 || radius_m.is_nan() || radius_m <= 0.0 {
        return points.to_vec();
    }
    let grid = CellGrid::new(points, radius_m, 1);
    let radius_sq = radius_m * radius_m;
    let per_cell: Vec<Vec<(u32, f64)>> = (0..grid.cell_count())
        .into_par_iter()
        .map(|c| {
            let own = grid.points_in(c);
            let around: Vec<&[u32]> = grid.neighbours(c).map(|d| grid.points_in(d)).collect();
            let mut near = Vec::new();
            own.iter()
                .map(|&i| {
                    let p = points[i as usize];
                    near.clear();
                    // Squared distances: the root only of the nearest.
                    for &j in around.iter().flat_map(|cell| cell.iter()) {
                        let d_sq = (points[j as usize] - p).length_squared();
                        if j != i && d_sq <= radius_sq {
                            near.push(d_sq);
                        }
                    }
                    let k = neighbours.min(near.len());
                    if k > 0 && k < near.len() {
                        near.select_nth_unstable_by(k - 1, f64::total_cmp);
                    }
                    let found: f64 = near[..k].iter().map(|d_sq| d_sq.sqrt()).sum();
                    (i, (found + (neighbours - k) as f64 * radius_m) / neighbours as f64)
                })
                .collect()
        })
        .collect();
    let mut mean_distance = vec![0.0; points.len()];
    for (i, d) in per_cell.into_iter().flatten() {
        mean_distance[i as usize] = d;
    }
    let n = mean_distance.len() as f64;
    let mean = mean_distance.iter().sum::<f64>() / n;
    let std = (mean_distance.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    let limit = mean + std_ratio * std;
    points.iter().zip(&mean_distance).filter(|(_, d)| **d <= limit).map(|(p, _)| *p).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voxels_average_their_points_whatever_the_order() {
        let mut points = vec![
            Vec3::new(0.001, 0.001, 0.001),
            Vec3::new(0.003, 0.003, 0.003),
            Vec3::new(0.025, 0.0, 0.0),
        ];
        let a = voxel_downsample(&points, 0.01);
        points.reverse();
        assert_eq!(a, voxel_downsample(&points, 0.01));
        assert_eq!(a.len(), 2);
        assert!((a[0] - Vec3::splat(0.002)).length() < 1e-12);
    }

    #[test]
    fn a_far_point_is_an_outlier_and_a_grid_is_not() {
        let mut points: Vec<Vec3> = (0..400)
            .map(|i| Vec3::new((i % 20) as f64 * 0.01, (i / 20) as f64 * 0.01, 0.0))
            .collect();
        points.push(Vec3::new(0.1, 0.1, 0.3));
        let kept = remove_statistical_outliers(&points, 8, 2.0, 0.05);
        // The far point goes; of the grid at most its four corners (fewest neighbours).
        assert!(kept.len() >= 396, "{}", kept.len());
        assert!(kept.iter().all(|p| p.z == 0.0));
    }

    #[test]
    fn crop_keeps_the_box_and_the_depths() {
        let points = [Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, 3.0), Vec3::NAN];
        assert_eq!(crop(&points, None, Some((0.5, 2.0)), |p| p.z).len(), 1);
        let aabb = Some((Vec3::splat(-1.0), Vec3::splat(5.0)));
        assert_eq!(crop(&points, aabb, None, |p| p.z).len(), 2);
    }
}
