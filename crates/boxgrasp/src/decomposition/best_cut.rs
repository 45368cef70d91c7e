//! The cut search of Algorithm 2 (method.md section 3): over the three faces of a box and both
//! axes of each face, every distinct coordinate value is a candidate cut, and its cost is the
//! sum of the areas of the two sides' bounding rectangles in face coordinates. Sorted rows and
//! prefix and suffix extremes make every candidate O(1): O(n log n) per node instead of the
//! authors' O(n^2). Only the rows of buckets whose cost bound can beat the best cut are sorted,
//! so a node usually costs two passes per axis.

use super::CutCost;
use crate::math::{Real, Vec3, greater, lesser};

/// The cheapest cut of a node's points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cut {
    /// The box axis (0, 1, 2) the cut is perpendicular to: points with coordinate `<= value`
    /// go to the first side.
    pub axis: usize,
    /// The other axis of the face the cost was measured on.
    pub face_axis: usize,
    /// The cut's coordinate along `axis`, in the box's frame, m.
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
pub(crate) fn best_cut(local: &[Vec3], min_points: usize, cut_cost: CutCost) -> Option<Cut> {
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
///
/// Along each axis the points go to buckets of increasing coordinate (O(n)); a bucket's
/// extremes bound from below the cost of every cut inside it, so only the buckets whose bound
/// is not above the best cut found are sorted and swept. The bound is exact in floating point
/// (every term only grows from it), so the cut is the one a sweep over every point finds.
fn best_cut_on_axes(
    local: &[Vec3],
    axes: &[usize],
    min_points: usize,
    cut_cost: CutCost,
) -> Option<(Real, Cut)> {
    let n = local.len();
    let mut best: Option<(Real, Cut)> = None;
    let mut buckets = Buckets::default();
    let mut rows: Vec<(u64, Real, Real)> = Vec::new();
    let mut suffix: Vec<[Real; 4]> = Vec::new();
    for &axis in axes {
        let others = match axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        };
        buckets.fill(local, axis, others);
        let whole = buckets.whole;
        let (lowest, highest) = (whole.axis_lo, whole.axis_hi);
        let span = highest - lowest;
        let face_areas = [span * whole.range(0), span * whole.range(1)];
        let sweep = Sweep { n, axis, others, lowest, highest, face_areas, min_points, cut_cost };
        // A cut at a bucket's end is scored from the buckets alone: the best of those bounds
        // the best cut from above, and only buckets whose bound from below does not exceed it
        // are swept.
        let buckets_count = buckets.count.len();
        let at_ends = (0..buckets_count).filter_map(|j| buckets.end_score(j, &sweep));
        let best_known = best.map(|(b, _)| b).into_iter();
        let threshold = at_ends.chain(best_known).fold(Real::INFINITY, Real::min);
        let searched: Vec<usize> = (0..buckets_count)
            .filter(|&j| buckets.count[j] > 0 && buckets.score_bound(j, &sweep) <= threshold)
            .collect();
        // The searched buckets' rows are gathered in batches of at most `budget` rows (a bucket
        // larger than that alone), one pass over the points each: the rows of a symmetric
        // cloud's many near-tied buckets (60% of a 1M-point mug's root) would otherwise all be
        // held at once. Each bucket is swept on its own rows in the same order, so the cut is
        // the same.
        let budget = (n / GATHER_SHARE).max(MIN_GATHER_ROWS);
        let mut batch_start = 0;
        while batch_start < searched.len() {
            let mut batch_end = batch_start;
            let mut batch_rows = 0;
            while batch_end < searched.len()
                && (batch_end == batch_start
                    || batch_rows + buckets.count[searched[batch_end]] <= budget)
            {
                batch_rows += buckets.count[searched[batch_end]];
                batch_end += 1;
            }
            let batch = &searched[batch_start..batch_end];
            let (first, last) = (batch[0], batch[batch.len() - 1]);
            let in_batch = |j: usize| j >= first && j <= last && batch.binary_search(&j).is_ok();
            let ranges = buckets.gather(local, axis, others, in_batch, &mut rows);
            for (j, range) in ranges {
                sweep.bucket(&buckets, j, &rows[range], &mut suffix, &mut best);
            }
            batch_start = batch_end;
        }
    }
    best
}

/// The extremes of some rows: of the cut axis' coordinate and of the two other coordinates.
#[derive(Clone, Copy, Debug)]
struct Extremes {
    axis_lo: Real,
    axis_hi: Real,
    /// [min b, max b, min c, max c].
    other: [Real; 4],
}

impl Default for Extremes {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Extremes {
    const EMPTY: Self = Self {
        axis_lo: Real::INFINITY,
        axis_hi: Real::NEG_INFINITY,
        other: [Real::INFINITY, Real::NEG_INFINITY, Real::INFINITY, Real::NEG_INFINITY],
    };

    fn with(self, a: Real, b: Real, c: Real) -> Self {
        Self {
            axis_lo: lesser(self.axis_lo, a),
            axis_hi: greater(self.axis_hi, a),
            other: extend(self.other, b, c),
        }
    }

    fn union(self, o: Self) -> Self {
        Self {
            axis_lo: lesser(self.axis_lo, o.axis_lo),
            axis_hi: greater(self.axis_hi, o.axis_hi),
            other: [
                lesser(self.other[0], o.other[0]),
                greater(self.other[1], o.other[1]),
                lesser(self.other[2], o.other[2]),
                greater(self.other[3], o.other[3]),
            ],
        }
    }

    /// The span of the other coordinate `f` (0 or 1); 0 for no rows.
    fn range(&self, f: usize) -> Real {
        (self.other[2 * f + 1] - self.other[2 * f]).max(0.0)
    }
}

/// The points of a node in buckets of increasing coordinate along one axis: the bucket
/// `(x - lo) * buckets / (hi - lo)` never decreases as `x` grows (every step rounds
/// monotonically), so equal values share a bucket and a bucket's values all come before the
/// next one's.
#[derive(Default)]
struct Buckets {
    /// The bucket of every point (one byte: there are at most [`MAX_BUCKETS`] = 256).
    of_point: Vec<u8>,
    count: Vec<usize>,
    /// Points in the buckets before each bucket.
    count_before: Vec<usize>,
    extremes: Vec<Extremes>,
    /// The extremes of the buckets before, and after, each bucket.
    before: Vec<Extremes>,
    after: Vec<Extremes>,
    /// The lowest coordinate of the next bucket that holds points (the bucket's own highest
    /// for the last one).
    next_lo: Vec<Real>,
    whole: Extremes,
}

impl Buckets {
    fn fill(&mut self, local: &[Vec3], axis: usize, others: [usize; 2]) {
        let (lo, hi) = local.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| {
            (lesser(lo, p[axis]), greater(hi, p[axis]))
        });
        let buckets = (local.len() / ROWS_PER_BUCKET).clamp(1, MAX_BUCKETS);
        let scale = if hi > lo { buckets as Real / (hi - lo) } else { 0.0 };
        self.of_point.clear();
        self.of_point.reserve(local.len());
        self.count.clear();
        self.count.resize(buckets, 0);
        self.extremes.clear();
        self.extremes.resize(buckets, Extremes::EMPTY);
        for p in local {
            let j = (((p[axis] - lo) * scale) as usize).min(buckets - 1);
            self.of_point.push(j as u8);
            self.count[j] += 1;
            self.extremes[j] = self.extremes[j].with(p[axis], p[others[0]], p[others[1]]);
        }
        self.count_before.clear();
        self.before.clear();
        let (mut points, mut seen) = (0, Extremes::EMPTY);
        for (count, extremes) in self.count.iter().zip(&self.extremes) {
            self.count_before.push(points);
            self.before.push(seen);
            points += count;
            seen = seen.union(*extremes);
        }
        self.whole = seen;
        self.after.clear();
        self.after.resize(buckets, Extremes::EMPTY);
        self.next_lo.clear();
        self.next_lo.resize(buckets, hi);
        let (mut seen, mut next_lo) = (Extremes::EMPTY, None);
        for j in (0..buckets).rev() {
            self.after[j] = seen;
            self.next_lo[j] = next_lo.unwrap_or(self.extremes[j].axis_hi);
            if self.count[j] > 0 {
                seen = seen.union(self.extremes[j]);
                next_lo = Some(self.extremes[j].axis_lo);
            }
        }
    }

    /// A score no cut inside bucket `j` goes below (infinite for an empty bucket): its first
    /// side spans at least from the lowest value to the bucket's lowest and holds the buckets
    /// before; its second side spans at least from the next bucket's lowest to the highest and
    /// holds the buckets after.
    fn score_bound(&self, j: usize, sweep: &Sweep) -> Real {
        if self.count[j] == 0 {
            return Real::INFINITY;
        }
        let first_span = self.extremes[j].axis_lo - sweep.lowest;
        sweep.score(first_span, &self.before[j], sweep.highest - self.next_lo[j], &self.after[j])
    }

    /// The score of the cut after the last row of bucket `j`, when that is a cut.
    fn end_score(&self, j: usize, sweep: &Sweep) -> Option<Real> {
        let first_count = self.count_before[j] + self.count[j];
        if self.count[j] == 0
            || first_count == sweep.n
            || first_count < sweep.min_points
            || sweep.n - first_count < sweep.min_points
        {
            return None;
        }
        let first = self.before[j].union(self.extremes[j]);
        let first_span = self.extremes[j].axis_hi - sweep.lowest;
        let second_span = sweep.highest - self.next_lo[j];
        Some(sweep.score(first_span, &first, second_span, &self.after[j]))
    }

    /// Fill `rows` with the rows of the buckets `take` keeps, grouped by bucket in order and
    /// sorted in each: the buckets and their ranges in `rows`.
    fn gather(
        &self,
        local: &[Vec3],
        axis: usize,
        others: [usize; 2],
        take: impl Fn(usize) -> bool,
        rows: &mut Vec<(u64, Real, Real)>,
    ) -> Vec<(usize, std::ops::Range<usize>)> {
        let mut ranges = Vec::new();
        let mut slot = vec![usize::MAX; self.count.len()];
        let mut total = 0;
        for (j, &count) in self.count.iter().enumerate() {
            if count > 0 && take(j) {
                slot[j] = total;
                ranges.push((j, total..total + count));
                total += count;
            }
        }
        rows.clear();
        rows.resize(total, (0, 0.0, 0.0));
        for (p, &j) in local.iter().zip(&self.of_point) {
            let next = &mut slot[j as usize];
            if *next != usize::MAX {
                rows[*next] = (sortable_bits(p[axis]), p[others[0]], p[others[1]]);
                *next += 1;
            }
        }
        for (_, range) in &ranges {
            rows[range.clone()].sort_unstable_by_key(|r| r.0);
        }
        ranges
    }
}

/// What the sweep of one axis needs.
struct Sweep {
    n: usize,
    axis: usize,
    others: [usize; 2],
    lowest: Real,
    highest: Real,
    face_areas: [Real; 2],
    min_points: usize,
    cut_cost: CutCost,
}

impl Sweep {
    /// The better score over the two faces of a cut whose sides span `first_span` and
    /// `second_span` along the axis, with the other coordinates' extremes `first` and `second`.
    fn score(
        &self,
        first_span: Real,
        first: &Extremes,
        second_span: Real,
        second: &Extremes,
    ) -> Real {
        (0..2)
            .map(|f| {
                let cost = first_span * first.range(f) + second_span * second.range(f);
                cut_score(cost, self.face_areas[f], self.cut_cost)
            })
            .fold(Real::INFINITY, Real::min)
    }

    /// Try every cut after a row of bucket `j` (its `rows`, sorted) and keep the best in `best`:
    /// the least score, then the first in the order axis, value, face axis.
    fn bucket(
        &self,
        buckets: &Buckets,
        j: usize,
        rows: &[(u64, Real, Real)],
        suffix: &mut Vec<[Real; 4]>,
        best: &mut Option<(Real, Cut)>,
    ) {
        let m = rows.len();
        // suffix[t]: the other coordinates' extremes after row t (this bucket's and the next).
        suffix.clear();
        suffix.resize(m, [0.0; 4]);
        let mut acc = buckets.after[j].other;
        for t in (0..m).rev() {
            suffix[t] = acc;
            acc = extend(acc, rows[t].1, rows[t].2);
        }
        let value = |key: u64| from_sortable_bits(key);
        let mut prefix = buckets.before[j].other;
        for t in 0..m {
            prefix = extend(prefix, rows[t].1, rows[t].2);
            let first_count = buckets.count_before[j] + t + 1;
            if first_count == self.n {
                break;
            }
            if first_count < self.min_points || self.n - first_count < self.min_points {
                continue;
            }
            let next = match rows.get(t + 1) {
                Some(next) if next.0 == rows[t].0 => continue, // not between two distinct values
                Some(next) => value(next.0),
                None => buckets.next_lo[j],
            };
            let here = value(rows[t].0);
            let (first_span, second_span) = (here - self.lowest, self.highest - next);
            let rest = suffix[t];
            for (f, &face_axis) in self.others.iter().enumerate() {
                let cost = first_span * (prefix[2 * f + 1] - prefix[2 * f])
                    + second_span * (rest[2 * f + 1] - rest[2 * f]);
                let score = cut_score(cost, self.face_areas[f], self.cut_cost);
                let better = best.as_ref().is_none_or(|(b, cut)| {
                    score < *b
                        || (score == *b
                            && (self.axis, here, face_axis) < (cut.axis, cut.value, cut.face_axis))
                });
                if better {
                    *best = Some((
                        score,
                        Cut {
                            axis: self.axis,
                            face_axis,
                            value: here,
                            first_count,
                            cost,
                            face_area: self.face_areas[f],
                        },
                    ));
                }
            }
        }
    }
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
    [lesser(acc[0], b), greater(acc[1], b), lesser(acc[2], c), greater(acc[3], c)]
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

/// About this many rows a bucket: fewer make the bounds tighter but cost more buckets.
const ROWS_PER_BUCKET: usize = 8;

/// The searched buckets' rows are gathered at most `1 / GATHER_SHARE` of a node's points (and
/// at least [`MIN_GATHER_ROWS`]) at a time: a bound on the cut search's memory.
const GATHER_SHARE: usize = 8;
const MIN_GATHER_ROWS: usize = 1 << 15;

/// At most this many buckets: their extremes stay in the first-level cache while the points
/// are dropped in at random (4x faster on 100k points than a bucket per 8 rows), and the few
/// buckets swept stay small enough to sort.
const MAX_BUCKETS: usize = 256;
const _: () = assert!(MAX_BUCKETS <= 1 << u8::BITS, "a bucket number fits in a byte");

/// The score (cost or share, by `cut_cost`) of the best cut by trying every axis, face and value against every point, O(n^2):
/// the reference the fast cut search of [`decompose`](super::decompose) is tested against.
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

    /// Every candidate of every axis, swept in order after one sort: what the bucket bounds
    /// must reproduce exactly.
    fn best_cut_by_full_sweep(local: &[Vec3], min_points: usize, cut_cost: CutCost) -> Option<Cut> {
        let n = local.len();
        let mut best: Option<(Real, Cut)> = None;
        for axis in 0..3 {
            let others = [[1, 2], [0, 2], [0, 1]][axis];
            let mut rows: Vec<(u64, Real, Real)> = local
                .iter()
                .map(|p| (sortable_bits(p[axis]), p[others[0]], p[others[1]]))
                .collect();
            rows.sort_by_key(|r| r.0);
            let value = |k: usize| from_sortable_bits(rows[k].0);
            let (lowest, highest) = (value(0), value(n - 1));
            // Extremes of rows[..=k] and of rows[k..], for every k, in one pass each.
            let mut prefixes = Vec::with_capacity(n);
            let mut acc = Extremes::EMPTY.other;
            for r in &rows {
                acc = extend(acc, r.1, r.2);
                prefixes.push(acc);
            }
            let mut suffixes = vec![Extremes::EMPTY.other; n];
            let mut acc = Extremes::EMPTY.other;
            for (k, r) in rows.iter().enumerate().rev() {
                acc = extend(acc, r.1, r.2);
                suffixes[k] = acc;
            }
            let whole = prefixes[n - 1];
            let face_areas = [0, 1].map(|f| (highest - lowest) * (whole[2 * f + 1] - whole[2 * f]));
            for k in 0..n - 1 {
                let first_count = k + 1;
                if first_count < min_points.max(1)
                    || n - first_count < min_points.max(1)
                    || rows[k].0 == rows[k + 1].0
                {
                    continue;
                }
                let (prefix, rest) = (prefixes[k], suffixes[k + 1]);
                for (f, &face_axis) in others.iter().enumerate() {
                    let cost = (value(k) - lowest) * (prefix[2 * f + 1] - prefix[2 * f])
                        + (highest - value(k + 1)) * (rest[2 * f + 1] - rest[2 * f]);
                    let score = cut_score(cost, face_areas[f], cut_cost);
                    if best.is_none_or(|(b, _)| score < b) {
                        let face_area = face_areas[f];
                        let value = value(k);
                        best = Some((
                            score,
                            Cut { axis, face_axis, value, first_count, cost, face_area },
                        ));
                    }
                }
            }
        }
        best.map(|(_, cut)| cut)
    }

    #[test]
    fn bucket_bounds_find_the_cut_of_the_full_sweep() {
        use rand::{RngExt, SeedableRng};
        for seed in 0..400u64 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let n = rng.random_range(2..300);
            // Clouds of every kind: spread, clustered, on a coarse grid (many equal values),
            // with a far outlier (one bucket holds nearly every point).
            let kind = seed % 4;
            let mut points: Vec<Vec3> = (0..n)
                .map(|_| {
                    let p = Vec3::new(
                        rng.random(),
                        rng.random::<f64>() * 0.3,
                        rng.random::<f64>() * 0.1,
                    );
                    match kind {
                        1 => (p * 4.0).round() * 0.25,
                        2 if rng.random_bool(0.5) => p * 0.05 + Vec3::new(0.8, 0.0, 0.0),
                        _ => p,
                    }
                })
                .collect();
            if kind == 3 {
                points.push(Vec3::new(50.0, 0.0, 0.0));
            }
            for min_points in [1, 3, 20] {
                for cut_cost in [CutCost::Relative, CutCost::Absolute] {
                    assert_eq!(
                        best_cut(&points, min_points, cut_cost),
                        best_cut_by_full_sweep(&points, min_points, cut_cost),
                        "seed {seed}, min_points {min_points}, {cut_cost:?}"
                    );
                }
            }
        }
    }

    /// At 3k points the 256-bucket cap is reached; past 20k the search runs in parallel, as on
    /// every real scan.
    #[test]
    fn bucket_bounds_find_the_cut_of_the_full_sweep_on_large_clouds() {
        use rand::{RngExt, SeedableRng};
        for (seed, n) in [(1u64, 3_000), (2, 3_000), (3, 25_000), (4, 25_000), (5, 25_000)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let kind = seed % 3;
            let mut points: Vec<Vec3> = (0..n)
                .map(|_| {
                    let p = Vec3::new(rng.random(), rng.random::<f64>() * 0.3, rng.random());
                    match kind {
                        1 => (p * 16.0).round() / 16.0,
                        2 if rng.random_bool(0.3) => p * 0.1 + Vec3::new(0.7, 0.1, 0.0),
                        _ => p,
                    }
                })
                .collect();
            if seed == 5 {
                points.push(Vec3::new(40.0, 0.0, 0.0));
            }
            for cut_cost in [CutCost::Relative, CutCost::Absolute] {
                assert_eq!(
                    best_cut(&points, 3, cut_cost),
                    best_cut_by_full_sweep(&points, 3, cut_cost),
                    "seed {seed}, {n} points, {cut_cost:?}"
                );
            }
        }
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
