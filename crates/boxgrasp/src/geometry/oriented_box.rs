//! An oriented box: a pose and half extents, never eight corners.

use crate::math::{Mat3, Pose, Real, Vec3, greater, lesser, lower_corner, upper_corner};

/// A box `{ world_from_box, half_extents }` with its axes ordered by decreasing extent
/// (`half_extents.x >= half_extents.y >= half_extents.z`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientedBox {
    /// Box frame: origin at the box centre, columns of the rotation are the box axes.
    pub world_from_box: Pose,
    /// Half the side lengths along the box's own x, y, z axes, metres.
    pub half_extents: Vec3,
}

impl OrientedBox {
    /// The box's volume, m^3.
    pub fn volume(&self) -> Real {
        8.0 * self.half_extents.x * self.half_extents.y * self.half_extents.z
    }

    /// The box's centre in world coordinates (the origin of its frame).
    pub fn center(&self) -> Vec3 {
        self.world_from_box.translation
    }

    /// Box axis `i` (0, 1, 2) in world coordinates.
    pub fn axis(&self, i: usize) -> Vec3 {
        self.world_from_box.rotation_matrix().col(i)
    }

    /// Whether `p` lies inside the box grown by `tolerance` on every side.
    pub fn contains(&self, p: Vec3, tolerance: Real) -> bool {
        let local = self.world_from_box.inverse().transform_point(p).abs();
        let h = self.half_extents + Vec3::splat(tolerance);
        local.x <= h.x && local.y <= h.y && local.z <= h.z
    }

    /// The tightest box of `points` whose axes are the directions of the columns of `axes` (an
    /// orthonormal frame), reordered by decreasing extent (ties keep the given order), with each
    /// of the first two axes pointing towards the side where the points reach farthest from
    /// their mean (ties: its largest component positive) and the third completing a
    /// right-handed frame. Extents are measured from the centre of the points' bounds, so clouds
    /// far from the origin keep their precision. `None` for no points.
    pub fn enclosing_with_axes(points: &[Vec3], axes: Mat3) -> Option<OrientedBox> {
        let (lo, hi) = bounds(points)?;
        Some(Self::enclosing_with_axes_about(points, axes, (lo + hi) * 0.5))
    }

    /// [`Self::enclosing_with_axes`] measuring from `reference` (a point near the cloud, for
    /// precision); `points` must not be empty.
    pub(crate) fn enclosing_with_axes_about(
        points: &[Vec3],
        axes: Mat3,
        reference: Vec3,
    ) -> OrientedBox {
        let columns = [axes.x_axis, axes.y_axis, axes.z_axis];
        let mut min = [Real::INFINITY; 3];
        let mut max = [Real::NEG_INFINITY; 3];
        let mut sum = [0.0; 3];
        for p in points {
            let d = *p - reference;
            for k in 0..3 {
                let s = d.dot(columns[k]);
                min[k] = lesser(min[k], s);
                max[k] = greater(max[k], s);
                sum[k] += s;
            }
        }
        let n = points.len() as Real;
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| (max[b] - min[b]).total_cmp(&(max[a] - min[a])).then(a.cmp(&b)));
        let mut axis = [Vec3::ZERO; 3];
        let mut range = [(0.0, 0.0); 3];
        for (slot, &k) in order.iter().enumerate().take(2) {
            let mean = sum[k] / n;
            let (below, above) = (mean - min[k], max[k] - mean);
            let flip = below > above || (below == above && largest_component(columns[k]) < 0.0);
            let sign = if flip { -1.0 } else { 1.0 };
            axis[slot] = columns[k] * sign;
            range[slot] = if flip { (-max[k], -min[k]) } else { (min[k], max[k]) };
        }
        axis[2] = axis[0].cross(axis[1]);
        let k = order[2];
        let sign = axis[2].dot(columns[k]).signum();
        range[2] = if sign < 0.0 { (-max[k], -min[k]) } else { (min[k], max[k]) };
        let mid = |r: (Real, Real)| (r.0 + r.1) * 0.5;
        let half = |r: (Real, Real)| ((r.1 - r.0) * 0.5).max(0.0);
        let center =
            reference + axis[0] * mid(range[0]) + axis[1] * mid(range[1]) + axis[2] * mid(range[2]);
        OrientedBox {
            world_from_box: Pose::from_axes(Mat3::from_cols(axis[0], axis[1], axis[2]), center),
            half_extents: Vec3::new(half(range[0]), half(range[1]), half(range[2])),
        }
    }

    /// The axis-aligned box of `points` (world axes, sorted by decreasing extent);
    /// `None` for no points.
    pub fn axis_aligned(points: &[Vec3]) -> Option<OrientedBox> {
        let (lo, hi) = bounds(points)?;
        Some(Self::from_bounds(lo, hi))
    }

    /// The axis-aligned box with corners `lo` and `hi` (world axes, sorted by decreasing extent).
    pub(crate) fn from_bounds(lo: Vec3, hi: Vec3) -> OrientedBox {
        let half = (hi - lo) * 0.5;
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| half[b].total_cmp(&half[a]));
        let axes = [Vec3::X, Vec3::Y, Vec3::Z];
        let (x, y) = (axes[order[0]], axes[order[1]]);
        let rotation = crate::math::Mat3::from_cols(x, y, x.cross(y));
        OrientedBox {
            world_from_box: Pose::from_axes(rotation, (lo + hi) * 0.5),
            half_extents: Vec3::new(half[order[0]], half[order[1]], half[order[2]]),
        }
    }
}

/// The component of `v` with the largest magnitude (the first of equal ones), with its sign.
fn largest_component(v: Vec3) -> Real {
    let a = v.abs();
    if a.x >= a.y && a.x >= a.z {
        v.x
    } else if a.y >= a.z {
        v.y
    } else {
        v.z
    }
}

/// The corners `(min, max)` of the axis-aligned bounds of `points`; `None` for no points.
pub(crate) fn bounds(points: &[Vec3]) -> Option<(Vec3, Vec3)> {
    let first = *points.first()?;
    Some(
        points
            .iter()
            .fold((first, first), |(lo, hi), p| (lower_corner(lo, *p), upper_corner(hi, *p))),
    )
}
