//! An oriented box: a pose and half extents, never eight corners.

use crate::math::{Pose, Real, Vec3};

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
    pub fn volume(&self) -> Real {
        8.0 * self.half_extents.x * self.half_extents.y * self.half_extents.z
    }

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

    /// The axis-aligned box of `points` (world axes, sorted by decreasing extent);
    /// `None` for no points.
    pub fn axis_aligned(points: &[Vec3]) -> Option<OrientedBox> {
        let first = *points.first()?;
        let (lo, hi) = points.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let half = (hi - lo) * 0.5;
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| half[b].total_cmp(&half[a]));
        let axes = [Vec3::X, Vec3::Y, Vec3::Z];
        let (x, y) = (axes[order[0]], axes[order[1]]);
        let rotation = crate::math::Mat3::from_cols(x, y, x.cross(y));
        Some(OrientedBox {
            world_from_box: Pose::from_axes(rotation, (lo + hi) * 0.5),
            half_extents: Vec3::new(half[order[0]], half[order[1]], half[order[2]]),
        })
    }
}
