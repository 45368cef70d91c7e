//! Points binned into cubic cells: every point within `reach` cells' width of a point lies in
//! the (2 reach + 1)^3 cells around it. The cells come from a sort, so the order of everything
//! that comes out is fixed; neighbouring cells are found through a hash map from cell key to
//! its column of cells.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::math::Vec3;

/// The grid: cell keys sorted, each with the range of its points in `order`.
pub struct CellGrid {
    side_m: f64,
    reach: i64,
    lo: Vec3,
    /// `(key, first)`: the points of cell `c` are `order[first of c..first of c + 1]`.
    cells: Vec<(u64, u32)>,
    /// Column `(x, y)` (the key without z) to its run of cells `start..end`, sorted by z.
    columns: HashMap<u64, (u32, u32), BuildHasherDefault<KeyHasher>>,
    /// Point indices sorted by cell.
    order: Vec<u32>,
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
        let mut grid = CellGrid {
            side_m,
            reach,
            lo,
            cells: Vec::new(),
            columns: HashMap::default(),
            order: Vec::new(),
        };
        let mut keyed: Vec<(u64, u32)> =
            points.iter().enumerate().map(|(i, p)| (key(grid.cell(*p)), i as u32)).collect();
        keyed.sort_unstable();
        grid.order = keyed.iter().map(|(_, i)| *i).collect();
        for (at, (k, _)) in keyed.iter().enumerate() {
            if grid.cells.last().is_none_or(|(last, _)| last != k) {
                let c = grid.cells.len() as u32;
                grid.columns.entry(k >> 21).and_modify(|run| run.1 = c + 1).or_insert((c, c + 1));
                grid.cells.push((*k, at as u32));
            }
        }
        grid
    }

    fn cell(&self, p: Vec3) -> [i64; 3] {
        // p >= lo for the points the grid was built on, where truncation is the floor (and much
        // cheaper than libm's); a point below lo truncates towards 0 and is clamped there.
        let c = (p - self.lo) / self.side_m;
        [c.x as i64, c.y as i64, c.z as i64].map(|v| v.clamp(0, MAX))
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

    /// The occupied cells within reach of cell `c`, `c` itself included.
    pub fn neighbours(&self, c: usize) -> impl Iterator<Item = usize> + '_ {
        self.around(c, false)
    }

    /// The occupied cells within reach of cell `c` that come after it in key order: each pair
    /// of cells once.
    pub fn later_neighbours(&self, c: usize) -> impl Iterator<Item = usize> + '_ {
        self.around(c, true)
    }

    fn around(&self, c: usize, later_only: bool) -> impl Iterator<Item = usize> + '_ {
        let own = self.cells[c].0;
        let [x, y, z] = unkey(own);
        let r = self.reach;
        (-r..=r)
            .flat_map(move |dx| (-r..=r).map(move |dy| (x + dx, y + dy)))
            .filter(|&(cx, cy)| (0..=MAX).contains(&cx) && (0..=MAX).contains(&cy))
            .filter_map(|(cx, cy)| self.columns.get(&((cx as u64) << 21 | cy as u64)))
            .flat_map(move |&(start, end)| {
                let run = &self.cells[start as usize..end as usize];
                let first = run.partition_point(|(k, _)| ((k & MAX as u64) as i64) < z - r);
                (first..run.len())
                    .take_while(move |&i| ((run[i].0 & MAX as u64) as i64) <= z + r)
                    .filter(move |&i| !later_only || run[i].0 > own)
                    .map(move |i| start as usize + i)
            })
    }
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
