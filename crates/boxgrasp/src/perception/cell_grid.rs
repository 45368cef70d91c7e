//! Points binned into cubic cells: every point within `reach` cells' width of a point lies in
//! the (2 reach + 1)^3 cells around it. The cells come from a sort, so the order of everything
//! that comes out is fixed; neighbouring cells are found through a table (or, for points
//! spread far apart, a hash map) from a column `(x, y)` to its run of cells.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::math::Vec3;

/// The grid: cell keys sorted, each with the range of its points in `order`.
pub struct CellGrid {
    reach: i64,
    /// `(key, first)`: the points of cell `c` are `order[first of c..first of c + 1]`.
    cells: Vec<(u64, u32)>,
    /// Column `(x, y)` (the key without z) to its run of cells `start..end`, sorted by z.
    columns: Columns,
    /// Point indices sorted by cell.
    order: Vec<u32>,
}

/// The runs of cells of each column: a dense table over the columns' bounding rectangle when
/// that is not much larger than the cells (a scene: lookups are an index), else a hash map (a
/// few points spread far apart).
enum Columns {
    Dense { rows: i64, runs: Vec<(u32, u32)> },
    Sparse(HashMap<u64, (u32, u32), BuildHasherDefault<KeyHasher>>),
}

impl Columns {
    fn build(cells: &[(u64, u32)], reach: i64) -> Columns {
        let mut runs: Vec<(u64, u32, u32)> = Vec::new();
        for (c, (k, _)) in cells.iter().enumerate() {
            match runs.last_mut() {
                Some((column, _, end)) if *column == k >> 21 => *end = c as u32 + 1,
                _ => runs.push((k >> 21, c as u32, c as u32 + 1)),
            }
        }
        let (x_max, y_max) = runs.iter().fold((0, 0), |(x, y), (column, _, _)| {
            (x.max((column >> 21) as i64), y.max((column & MAX as u64) as i64))
        });
        // Neighbours reach `reach` beyond the largest coordinates (the smallest are `reach`,
        // the grid's origin being `reach` cells below the points).
        let (width, rows) = (x_max + reach + 1, y_max + reach + 1);
        if width.saturating_mul(rows) <= (16 * cells.len() as i64).max(1 << 16) {
            let mut table = vec![(0, 0); (width * rows) as usize];
            for (column, start, end) in runs {
                table[((column >> 21) as i64 * rows + (column & MAX as u64) as i64) as usize] =
                    (start, end);
            }
            Columns::Dense { rows, runs: table }
        } else {
            Columns::Sparse(runs.into_iter().map(|(column, s, e)| (column, (s, e))).collect())
        }
    }

    /// The run of column `(x, y)`, empty when it has no cell; `x, y >= 0`.
    fn get(&self, x: i64, y: i64) -> (u32, u32) {
        match self {
            Columns::Dense { rows, runs } => {
                if y < *rows {
                    runs.get((x * rows + y) as usize).copied().unwrap_or((0, 0))
                } else {
                    (0, 0)
                }
            }
            Columns::Sparse(map) => {
                map.get(&((x as u64) << 21 | y as u64)).copied().unwrap_or((0, 0))
            }
        }
    }
}

/// The squared distance from `p` to the box `[lo, hi]` (0 inside). It never exceeds the
/// squared distance `(q - p).length_squared()` to a point `q` of the box as computed in floating
/// point (each step is monotonic), so a box farther than a limit holds no point within it.
pub fn gap_sq(p: Vec3, (lo, hi): (Vec3, Vec3)) -> f64 {
    (lo - p).max(p - hi).max(Vec3::ZERO).length_squared()
}

/// 21 bits per axis.
const MAX: i64 = (1 << 21) - 1;

impl CellGrid {
    /// Cells of side `side_m`; neighbourhoods reach `reach` cells each way.
    pub fn new(points: &[Vec3], side_m: f64, reach: i64) -> CellGrid {
        let lo = points.iter().fold(Vec3::splat(f64::INFINITY), |lo, p| lo.min(*p))
            - Vec3::splat(side_m * reach as f64);
        let mut keyed: Vec<(u64, u32)> =
            points.iter().enumerate().map(|(i, p)| (cell_key(*p, lo, side_m), i as u32)).collect();
        sort_by_cell_key(&mut keyed);
        let order = keyed.iter().map(|(_, i)| *i).collect();
        let mut cells: Vec<(u64, u32)> = Vec::new();
        for (at, (k, _)) in keyed.iter().enumerate() {
            if cells.last().is_none_or(|(last, _)| last != k) {
                cells.push((*k, at as u32));
            }
        }
        let columns = Columns::build(&cells, reach);
        CellGrid { reach, cells, columns, order }
    }

    /// How many occupied cells there are.
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// The indices of the points in cell `c`.
    pub fn points_in(&self, c: usize) -> &[u32] {
        &self.order[self.range(c)]
    }

    /// Point indices sorted by cell: cell `c`'s are `order()[range(c)]`.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Where cell `c`'s points lie in [`Self::order`].
    pub fn range(&self, c: usize) -> std::ops::Range<usize> {
        let start = self.cells[c].1 as usize;
        start..self.cells.get(c + 1).map_or(self.order.len(), |(_, s)| *s as usize)
    }

    /// The points in cell order (`order()` applied to `points`, the grid's own points), and
    /// each cell's bounds: neighbour scans then read memory in order and skip whole cells
    /// farther than their reach.
    pub fn sorted_points_and_bounds(&self, points: &[Vec3]) -> (Vec<Vec3>, Vec<(Vec3, Vec3)>) {
        let sorted: Vec<Vec3> = self.order.iter().map(|&i| points[i as usize]).collect();
        let bounds = (0..self.cells.len())
            .map(|c| {
                let own = &sorted[self.range(c)];
                own[1..].iter().fold((own[0], own[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
            })
            .collect();
        (sorted, bounds)
    }

    /// For every point index below `n`, its cell.
    pub fn cell_of_points(&self, n: usize) -> Vec<u32> {
        let mut cell_of = vec![0; n];
        for c in 0..self.cells.len() {
            for &i in self.points_in(c) {
                cell_of[i as usize] = c as u32;
            }
        }
        cell_of
    }

    /// The occupied cells within reach of cell `c`, `c` itself included, into `out` (cleared
    /// first).
    pub fn neighbours_into(&self, c: usize, out: &mut Vec<usize>) {
        self.around(c, false, out);
    }

    /// The occupied cells within reach of cell `c` that come after it in key order (each pair
    /// of cells once), into `out` (cleared first).
    pub fn later_neighbours_into(&self, c: usize, out: &mut Vec<usize>) {
        self.around(c, true, out);
    }

    fn around(&self, c: usize, later_only: bool, out: &mut Vec<usize>) {
        out.clear();
        let own = self.cells[c].0;
        let [x, y, z] = unkey(own);
        let r = self.reach;
        let z_of = |k: u64| (k & MAX as u64) as i64;
        for cx in (x - r).max(0)..=(x + r).min(MAX) {
            for cy in (y - r).max(0)..=(y + r).min(MAX) {
                // Keys order by x, then y, then z: a column before the cell's own holds no
                // later cell.
                if later_only && (cx, cy) < (x, y) {
                    continue;
                }
                let (start, end) = self.columns.get(cx, cy);
                let run = &self.cells[start as usize..end as usize];
                let first = run.partition_point(|(k, _)| z_of(*k) < z - r);
                for (i, (k, _)) in run.iter().enumerate().skip(first) {
                    if z_of(*k) > z + r {
                        break;
                    }
                    if !later_only || *k > own {
                        out.push(start as usize + i);
                    }
                }
            }
        }
    }
}

/// Sort `(key, payload)` pairs by key, keeping the order of equal keys: least significant digit
/// first, on the key with the bits no key uses squeezed out (an order-preserving concatenation
/// of the three 21-bit coordinates), 11 bits a pass: three passes for a scene of a few hundred
/// cells a side, several times cheaper than a comparison sort of a frame's 100 000 points.
pub fn sort_by_cell_key<T: Copy + Default>(items: &mut Vec<(u64, T)>) {
    const AXIS: u64 = MAX as u64;
    let used = items.iter().fold(0, |used, r| used | r.0);
    let bits = |v: u64| 64 - v.leading_zeros();
    let (by, bz) = (bits((used >> 21) & AXIS), bits(used & AXIS));
    let compact = |k: u64| (k >> 42) << (by + bz) | ((k >> 21) & AXIS) << bz | (k & AXIS);
    let expand = |k: u64| {
        (k >> (by + bz)) << 42 | ((k >> bz) & ((1 << by) - 1)) << 21 | (k & ((1 << bz) - 1))
    };
    let width = bits(compact(used));
    const DIGIT: u32 = 11;
    for item in items.iter_mut() {
        item.0 = compact(item.0);
    }
    let mut buffer = vec![(0, T::default()); items.len()];
    for shift in (0..width).step_by(DIGIT as usize) {
        let digit = |k: u64| ((k >> shift) & ((1 << DIGIT) - 1)) as usize;
        let mut start = vec![0usize; (1 << DIGIT) + 1];
        for r in items.iter() {
            start[digit(r.0) + 1] += 1;
        }
        for d in 1..start.len() {
            start[d] += start[d - 1];
        }
        for r in items.iter() {
            let at = &mut start[digit(r.0)];
            buffer[*at] = *r;
            *at += 1;
        }
        std::mem::swap(items, &mut buffer);
    }
    for item in items.iter_mut() {
        item.0 = expand(item.0);
    }
}

/// The key of the cell of side `side_m` holding `p`, counted from `lo`: x, y and z in 21 bits
/// each, so that keys order by x, then y, then z. For `p >= lo` truncation is the floor (and
/// much cheaper than libm's); a coordinate below `lo` is clamped to 0, one beyond 2^21 cells to
/// the last.
pub fn cell_key(p: Vec3, lo: Vec3, side_m: f64) -> u64 {
    let c = (p - lo) / side_m;
    key([c.x as i64, c.y as i64, c.z as i64].map(|v| v.clamp(0, MAX)))
}

fn key([x, y, z]: [i64; 3]) -> u64 {
    (x as u64) << 42 | (y as u64) << 21 | z as u64
}

fn unkey(key: u64) -> [i64; 3] {
    [(key >> 42) as i64, ((key >> 21) & MAX as u64) as i64, (key & MAX as u64) as i64]
}

/// A multiply-xorshift hash of a cell key: the keys are already well spread integers, and a
/// cryptographic hash would cost more than the lookups it serves.
#[derive(Default)]
pub struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0 ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3);
        }
    }

    fn write_u64(&mut self, key: u64) {
        // The multiply mixes low bits into high ones only; the map picks buckets by the low
        // bits, so the high half is folded back down.
        let h = (key ^ (key >> 29)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        self.0 = h ^ (h >> 32);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every occupied cell within `reach` of each cell, by comparing all pairs of keys.
    fn brute_neighbours(grid: &CellGrid, c: usize, later_only: bool) -> Vec<usize> {
        let [x, y, z] = unkey(grid.cells[c].0);
        (0..grid.cell_count())
            .filter(|&d| {
                let [a, b, e] = unkey(grid.cells[d].0);
                let near = (a - x).abs().max((b - y).abs()).max((e - z).abs()) <= grid.reach;
                near && (!later_only || grid.cells[d].0 > grid.cells[c].0)
            })
            .collect()
    }

    #[test]
    fn neighbours_match_all_pairs_on_dense_and_sparse_columns() {
        let lattice: Vec<Vec3> = (0..400)
            .map(|i| {
                Vec3::new((i % 7) as f64 * 0.013, (i / 7 % 9) as f64 * 0.011, (i % 5) as f64 * 0.02)
            })
            .collect();
        // A few points kilometres apart: far more columns than cells, so a hash map.
        let scattered: Vec<Vec3> = (0..60)
            .map(|i| {
                Vec3::new((i * 37 % 60) as f64 * 50.0, (i % 3) as f64 * 0.01, i as f64 * 0.001)
            })
            .collect();
        for (points, dense) in [(&lattice, true), (&scattered, false)] {
            let grid = CellGrid::new(points, 0.01, 1);
            assert_eq!(matches!(grid.columns, Columns::Dense { .. }), dense);
            let mut out = Vec::new();
            for c in 0..grid.cell_count() {
                grid.neighbours_into(c, &mut out);
                assert_eq!(out, brute_neighbours(&grid, c, false));
                grid.later_neighbours_into(c, &mut out);
                assert_eq!(out, brute_neighbours(&grid, c, true));
            }
        }
    }

    #[test]
    fn the_radix_sort_is_a_stable_sort_by_key() {
        let mut items: Vec<(u64, u32)> = (0..5000u32)
            .map(|i| (key([(i * 7919 % 300) as i64, (i % 3) as i64, (i * 31 % 2000) as i64]), i))
            .collect();
        let mut expected = items.clone();
        expected.sort_by_key(|(k, _)| *k);
        sort_by_cell_key(&mut items);
        assert_eq!(items, expected);
    }
}
