//! The cut search of Algorithm 2 (method.md section 3): over the three faces of a box and both
//! axes of each face, every distinct coordinate value is a candidate cut, and its cost is the
//! sum of the areas of the two sides' bounding rectangles in face coordinates. Sorting once per
//! axis and sweeping prefix and suffix extremes makes every candidate O(1): O(n log n) per node
//! instead of the authors' O(n^2).

use super::CutCost;
use crate::math::{Real, Vec3};

/// The cheapest cut of a node's points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    /// The box axis (0, 1, 2) the cut is perpendicular to: points with coordinate `<= value`
    /// go to the first side.
    pub axis: usize,
    /// The other axis of the face the cost was measured on.
    pub face_axis: usize,
    pub value: Real,
    /// Points on the first side.
    pub first_count: usize,
    /// Sum of the two sides' bounding-rectangle areas on the face, m^2.
    pub cost: Real,
    /// Area of the whole face's bounding rectangle, m^2 (for the `area` criterion).
    pub face_area: Real,
}

/// The cut of least cost (by `cut_cost`) over all faces and axes of `local` (points in the box's
/// frame), among the cuts leaving at least `min_points` points on each side; `None` when there
/// is none. Ties keep the first in the order axis 0, 1, 2, face axis ascending, value ascending.
pub fn best_cut(local: &[Vec3], min_points: usize, cut_cost: CutCost) -> Option<Cut> {
    let n = local.len();
    let min_points = min_points.max(1);
    if n < 2 * min_points {
        return None;
    }
    let best = if n >= PARALLEL_AXES_ROWS {
        // Axis 0 beside axes 1 and 2 (two buffers instead of one); the first of equal cuts still
        // wins, so the cut is the same whatever the threads.
        let (first, rest) = rayon::join(
            || best_cut_on_axes(local, &[0], min_points, cut_cost),
            || best_cut_on_axes(local, &[1, 2], min_points, cut_cost),
        );
        match (first, rest) {
            (Some(a), Some(b)) => Some(if b.0 < a.0 { b } else { a }),
            (a, b) => a.or(b),
        }
    } else {
        best_cut_on_axes(local, &[0, 1, 2], min_points, cut_cost)
    };
    best.map(|(_, cut)| cut)
}

/// [`best_cut`] over the cut axes `axes` (ascending) only, with its score.
fn best_cut_on_axes(
    local: &[Vec3],
    axes: &[usize],
    min_points: usize,
    cut_cost: CutCost,
) -> Option<(Real, Cut)> {
    let n = local.len();
    // Rows sorted along the cut axis: (sort key, other coordinate b, other coordinate c), so the
    // sweeps below read memory in order.
    let mut rows: Vec<(u64, Real, Real)> = Vec::with_capacity(n);
    let mut bucket_ends: Vec<usize> = Vec::new();
    // Suffix extremes of the two other coordinates: [min b, max b, min c, max c].
    let mut suffix = vec![[0.0; 4]; n];
    let mut best: Option<(Real, Cut)> = None;
    for &axis in axes {
        let others = match axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        };
        // Rows with equal keys may end in any order: only cuts between distinct values count,
        // and their sides do not depend on it.
        sort_rows(local, axis, others, &mut rows, &mut bucket_ends);
        let value = |k: usize| from_sortable_bits(rows[k].0);
        let mut acc = [Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY];
        for (slot, row) in suffix.iter_mut().zip(&rows).rev() {
            acc = extend(acc, row.1, row.2);
            *slot = acc;
        }
        let whole = suffix[0];
        let (lowest, highest) = (value(0), value(n - 1));
        let span = highest - lowest;
        let face_areas = [span * (whole[1] - whole[0]), span * (whole[3] - whole[2])];
        let mut prefix = [Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY];
        for k in 0..n - 1 {
            prefix = extend(prefix, rows[k].1, rows[k].2);
            let first_count = k + 1;
            if first_count < min_points || n - first_count < min_points {
                continue;
            }
            if rows[k].0 == rows[k + 1].0 {
                continue; // not between two distinct values
            }
            let (here, next) = (value(k), value(k + 1));
            let first_span = here - lowest;
            let second_span = highest - next;
            let rest = suffix[k + 1];
            for (f, &face_axis) in others.iter().enumerate() {
                let cost = first_span * (prefix[2 * f + 1] - prefix[2 * f])
                    + second_span * (rest[2 * f + 1] - rest[2 * f]);
                let score = cut_score(cost, face_areas[f], cut_cost);
                if best.is_none_or(|(b, _)| score < b) {
                    best = Some((
                        score,
                        Cut {
                            axis,
                            face_axis,
                            value: here,
                            first_count,
                            cost,
                            face_area: face_areas[f],
                        },
                    ));
                }
            }
        }
    }
    best
}

/// Nodes from this many points search axis 0 beside axes 1 and 2.
const PARALLEL_AXES_ROWS: usize = 20_000;

/// What the search minimises: the cost itself, or the cost as a share of its face's area
/// (a face of zero area offers nothing: share 1).
fn cut_score(cost: Real, face_area: Real, cut_cost: CutCost) -> Real {
    match cut_cost {
        CutCost::Absolute => cost,
        CutCost::Relative if face_area > 0.0 => cost / face_area,
        CutCost::Relative => 1.0,
    }
}

fn extend(acc: [Real; 4], b: Real, c: Real) -> [Real; 4] {
    [acc[0].min(b), acc[1].max(b), acc[2].min(c), acc[3].max(c)]
}

/// A key whose unsigned order is the order of the finite float `x` (-0 and +0 made equal).
fn sortable_bits(x: Real) -> u64 {
    let bits = (x + 0.0).to_bits();
    if bits >> 63 == 1 { !bits } else { bits | (1 << 63) }
}

/// The float back from [`sortable_bits`].
fn from_sortable_bits(key: u64) -> Real {
    Real::from_bits(if key >> 63 == 1 { key & !(1 << 63) } else { !key })
}

/// Fill `rows` with `(key of the axis coordinate, other coordinate, other coordinate)` of every
/// point of `local`, sorted by key. A bucket sort: the bucket `(x - lo) * buckets / (hi - lo)`
/// never decreases as `x` grows (every step rounds monotonically), so rows go straight to
/// their bucket and only the few rows of each bucket need sorting: O(n) for spread values, a
/// plain sort when they all fall in one bucket.
fn sort_rows(
    local: &[Vec3],
    axis: usize,
    others: [usize; 2],
    rows: &mut Vec<(u64, Real, Real)>,
    bucket_ends: &mut Vec<usize>,
) {
    let row = |p: &Vec3| (sortable_bits(p[axis]), p[others[0]], p[others[1]]);
    let n = local.len();
    if n < BUCKET_SORT_ROWS {
        rows.clear();
        rows.extend(local.iter().map(row));
        rows.sort_unstable_by_key(|r| r.0);
        return;
    }
    let (lo, hi) = local.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p[axis]), hi.max(p[axis]))
    });
    let buckets = n / ROWS_PER_BUCKET;
    let scale = if hi > lo { buckets as Real / (hi - lo) } else { 0.0 };
    let bucket = |x: Real| (((x - lo) * scale) as usize).min(buckets - 1);
    // Bucket starts, then (while filling) the next free slot of each bucket: its end at last.
    bucket_ends.clear();
    bucket_ends.resize(buckets, 0);
    for p in local {
        bucket_ends[bucket(p[axis])] += 1;
    }
    let mut start = 0;
    for slot in bucket_ends.iter_mut() {
        (*slot, start) = (start, start + *slot);
    }
    // Every slot is written below: fill the buffer once, not once per axis.
    if rows.len() != n {
        rows.clear();
        rows.resize(n, (0, 0.0, 0.0));
    }
    for p in local {
        let slot = &mut bucket_ends[bucket(p[axis])];
        rows[*slot] = row(p);
        *slot += 1;
    }
    let mut begin = 0;
    for &end in bucket_ends.iter() {
        if end - begin > 1 {
            rows[begin..end].sort_unstable_by_key(|r| r.0);
        }
        begin = end;
    }
}

/// Nodes of fewer points than this sort their rows directly (faster while they fit in cache).
const BUCKET_SORT_ROWS: usize = 50_000;

/// About this many rows a bucket.
const ROWS_PER_BUCKET: usize = 4;

/// The score (cost or share, by `cut_cost`) of the best cut by trying every axis, face and value against every point, O(n^2):
/// the reference [`best_cut`] is tested against.
pub fn best_cut_cost_brute_force(
    local: &[Vec3],
    min_points: usize,
    cut_cost: CutCost,
) -> Option<Real> {
    let min_points = min_points.max(1);
    let mut best: Option<Real> = None;
    let span = |side: &[Vec3], k: usize| {
        let (lo, hi) = side
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| (lo.min(p[k]), hi.max(p[k])));
        hi - lo
    };
    for axis in 0..3 {
        for face_axis in (0..3).filter(|&a| a != axis) {
            for v in local.iter().map(|p| p[axis]) {
                let (first, second): (Vec<Vec3>, Vec<Vec3>) =
                    local.iter().partition(|p| p[axis] <= v);
                if first.len() < min_points || second.len() < min_points {
                    continue;
                }
                let area = |side: &[Vec3]| {
                    let span = |k: usize| {
                        let (lo, hi) = side
                            .iter()
                            .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
                                (lo.min(p[k]), hi.max(p[k]))
                            });
                        hi - lo
                    };
                    span(axis) * span(face_axis)
                };
                let face_area = span(local, axis) * span(local, face_axis);
                let score = cut_score(area(&first) + area(&second), face_area, cut_cost);
                if best.is_none_or(|b| score < b) {
                    best = Some(score);
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_cubes_are_cut_apart() {
        // Two 0.1 x 0.3 x 0.3 m slabs of points 0.2 m apart along x.
        let mut points = Vec::new();
        for i in 0..=5 {
            for j in 0..=5 {
                for k in 0..=5 {
                    let p = Vec3::new(i as f64 * 0.02, j as f64 * 0.06, k as f64 * 0.06);
                    points.push(p);
                    points.push(p + Vec3::new(0.3, 0.0, 0.0));
                }
            }
        }
        let cut = best_cut(&points, 3, CutCost::Absolute).unwrap();
        let slow = best_cut_cost_brute_force(&points, 3, CutCost::Absolute).unwrap();
        assert!((cut.cost - slow).abs() < 1e-12);
        let relative = best_cut(&points, 3, CutCost::Relative).unwrap();
        assert_eq!(relative, cut);
        let slow = best_cut_cost_brute_force(&points, 3, CutCost::Relative).unwrap();
        assert!((relative.cost / relative.face_area - slow).abs() < 1e-12);
        // x <= 0.1 leaves two 0.1 x 0.3 rectangles on the xy face (the first face tried).
        assert!((cut.cost - 0.06).abs() < 1e-12, "{cut:?}");
        assert_eq!((cut.axis, cut.face_axis, cut.first_count), (0, 1, 216));
        assert!((cut.value - 0.1).abs() < 1e-12);
        assert!((cut.face_area - 0.12).abs() < 1e-12);
    }

    #[test]
    fn sortable_bits_keep_the_order_of_floats() {
        let mut values: Vec<Real> = vec![-1e300, -2.5, -1e-300, -0.0, 0.0, 1e-300, 3.0, 1e300];
        values.sort_by(|a, b| a.total_cmp(b));
        let keys: Vec<u64> = values.iter().map(|v| sortable_bits(*v)).collect();
        assert!(keys.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(sortable_bits(-0.0), sortable_bits(0.0));
        assert!(values.iter().all(|&v| from_sortable_bits(sortable_bits(v)) == v + 0.0));
    }

    #[test]
    fn no_cut_between_equal_values_or_below_min_points() {
        let points = vec![Vec3::ZERO; 10];
        assert!(best_cut(&points, 1, CutCost::Relative).is_none());
        let two: Vec<Vec3> = (0..4).map(|i| Vec3::new(i as f64, 0.0, 0.0)).collect();
        assert!(best_cut(&two, 3, CutCost::Relative).is_none());
        assert_eq!(best_cut(&two, 2, CutCost::Relative).unwrap().first_count, 2);
    }
}
