//! Cleaning a sensor cloud: crop, voxel downsample, statistical outlier removal. Each step is
//! linear or n log n in the points, and deterministic (no hash-map order leaks into the output).

use rayon::prelude::*;

use crate::math::Vec3;
use crate::perception::cell_grid::{CellGrid, cell_key, gap_sq, sort_by_cell_key};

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
    // Keyed as the cell grid is: 2 million voxels along each axis, 10 km at 5 mm (larger clouds
    // share voxels at the far end, which only merges points there). Runs of consecutive points
    // in one voxel (an organised cloud's neighbouring pixels mostly are) are sorted as one
    // `(key, (first, length))`. Sorted by key then first index, each voxel's points are summed
    // in ascending index order, as if every point were sorted alone.
    let mut runs: Vec<(u64, (u32, u32))> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let k = cell_key(*p, lo, voxel_m);
        match runs.last_mut() {
            Some((last, (_, length))) if *last == k => *length += 1,
            _ => runs.push((k, (i as u32, 1))),
        }
    }
    sort_by_cell_key(&mut runs);
    // Each voxel's first run; the sums read the points out of order (cache misses), so the
    // voxels are summed in parallel.
    let firsts: Vec<usize> =
        (0..runs.len()).filter(|&r| r == 0 || runs[r].0 != runs[r - 1].0).collect();
    (0..firsts.len())
        .into_par_iter()
        .map(|v| {
            let end = firsts.get(v + 1).copied().unwrap_or(runs.len());
            let (mut sum, mut count) = (Vec3::ZERO, 0usize);
            for &(_, (first, length)) in &runs[firsts[v]..end] {
                let (first, length) = (first as usize, length as usize);
                sum = points[first..first + length].iter().fold(sum, |s, p| s + *p);
                count += length;
            }
            sum / count as f64
        })
        .collect()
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
    let (sorted, bounds) = grid.sorted_points_and_bounds(points);
    let order = grid.order();
    let radius_sq = radius_m * radius_m;
    // Blocks of cells, each with its own buffers; their values come out in cell order.
    const CELLS_PER_TASK: usize = 256;
    let cells = grid.cell_count();
    let blocks: Vec<Vec<f64>> = (0..cells.div_ceil(CELLS_PER_TASK))
        .into_par_iter()
        .map(|block| {
            let mut around = Vec::new();
            let mut nearest = vec![radius_sq; neighbours];
            let mut out = Vec::new();
            for c in block * CELLS_PER_TASK..((block + 1) * CELLS_PER_TASK).min(cells) {
                // Its own cell first: the k-th distance found falls fast, and every cell beyond
                // it is skipped whole (sorting the others nearest first costs more than it
                // saves).
                grid.neighbours_into(c, &mut around);
                let own = around.iter().position(|&d| d == c).unwrap_or(0);
                around.swap(0, own);
                for (&i, &p) in order[grid.range(c)].iter().zip(&sorted[grid.range(c)]) {
                    // The k smallest squared distances within the radius, ascending; the
                    // radius stands in for those not found.
                    nearest.fill(radius_sq);
                    let mut worst = radius_sq;
                    for &d in &around {
                        // Exact: no point of a cell is nearer than its bounds (see `gap_sq`).
                        if gap_sq(p, bounds[d]) >= worst {
                            continue;
                        }
                        let range = grid.range(d);
                        for (&j, q) in order[range.clone()].iter().zip(&sorted[range]) {
                            let d_sq = (*q - p).length_squared();
                            if d_sq < worst && j != i {
                                worst = insert_sorted(&mut nearest, d_sq);
                            }
                        }
                    }
                    // Summed in ascending order: the same sum whatever order the cells came in.
                    let sum: f64 = nearest.iter().map(|d_sq| d_sq.sqrt()).sum();
                    out.push(sum / neighbours as f64);
                }
            }
            out
        })
        .collect();
    let mut mean_distance = vec![0.0; points.len()];
    for (&i, d) in order.iter().zip(blocks.into_iter().flatten()) {
        mean_distance[i as usize] = d;
    }
    let n = mean_distance.len() as f64;
    let mean = mean_distance.iter().sum::<f64>() / n;
    let std = (mean_distance.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    let limit = mean + std_ratio * std;
    points.iter().zip(&mean_distance).filter(|(_, d)| **d <= limit).map(|(p, _)| *p).collect()
}

/// Put `value` into the ascending `sorted`, dropping its largest element (which `value` is
/// below); the new largest.
fn insert_sorted(sorted: &mut [f64], value: f64) -> f64 {
    let mut at = sorted.len() - 1;
    while at > 0 && sorted[at - 1] > value {
        sorted[at] = sorted[at - 1];
        at -= 1;
    }
    sorted[at] = value;
    sorted[sorted.len() - 1]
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

    /// A noisy scan line by line, as an organised cloud comes: runs of pixels share voxels.
    fn scan_lines(seed: u64) -> Vec<Vec3> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut points = Vec::new();
        for v in 0..60 {
            for u in 0..80 {
                let (x, y) = (u as f64 * 0.0017, v as f64 * 0.0017);
                let z = 0.3 * x + 0.1 * (y * 40.0).sin() + rng.random_range(-0.002..0.002);
                points.push(Vec3::new(x, y, z));
            }
            points.push(Vec3::new(rng.random_range(0.0..0.2), 0.05, rng.random_range(0.0..0.2)));
        }
        points
    }

    #[test]
    fn voxels_match_a_map_summed_in_index_order() {
        for seed in 0..4 {
            let points = scan_lines(seed);
            let voxel_m = 0.005;
            let lo = points.iter().fold(Vec3::splat(f64::INFINITY), |lo, p| lo.min(*p));
            let mut map = std::collections::BTreeMap::<[u64; 3], (Vec3, usize)>::new();
            for p in &points {
                let c = (*p - lo) / voxel_m;
                let slot = map.entry([c.x as u64, c.y as u64, c.z as u64]).or_default();
                *slot = (slot.0 + *p, slot.1 + 1);
            }
            let expected: Vec<Vec3> = map.values().map(|(s, n)| *s / *n as f64).collect();
            // Bit for bit: each voxel's points summed in the order they came.
            assert_eq!(voxel_downsample(&points, voxel_m), expected, "seed {seed}");
        }
    }

    #[test]
    fn outliers_match_a_brute_force_search() {
        for seed in 0..3 {
            let points = scan_lines(seed);
            let (k, ratio, radius) = (8, 2.0, 0.006);
            let mean_distance: Vec<f64> = points
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let mut near: Vec<f64> = (0..points.len())
                        .filter(|&j| j != i)
                        .map(|j| (points[j] - *p).length())
                        .filter(|d| *d <= radius)
                        .collect();
                    near.sort_by(f64::total_cmp);
                    let found = near.len().min(k);
                    (near[..found].iter().sum::<f64>() + (k - found) as f64 * radius) / k as f64
                })
                .collect();
            let n = points.len() as f64;
            let mean = mean_distance.iter().sum::<f64>() / n;
            let std = (mean_distance.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
            // Rounding may differ from the grid's sums: compare away from the limit.
            let limit = mean + ratio * std;
            let kept = remove_statistical_outliers(&points, k, ratio, radius);
            for (p, d) in points.iter().zip(&mean_distance) {
                if (d - limit).abs() > 1e-9 {
                    assert_eq!(kept.contains(p), *d <= limit, "seed {seed}: {p:?}");
                }
            }
            assert!(kept.len() < points.len() && kept.len() > points.len() / 2);
        }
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
