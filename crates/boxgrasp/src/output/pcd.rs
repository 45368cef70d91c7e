//! Writing point clouds as PCD (PCL's format, version 0.7), as a depth camera driver does: an
//! organised cloud keeps its WIDTH x HEIGHT grid with NaN where a pixel had no return, and its
//! VIEWPOINT places the sensor.

use crate::math::{Pose, Vec3};

/// A binary PCD of `points` (row-major `width x height`, NaN kept) with the sensor at
/// `cloud_from_sensor`, as float32 x y z.
///
/// # Panics
/// Never for valid input; `points.len()` must be `width * height` (checked by a debug assert,
/// and a shorter or longer grid is written as an unorganised cloud).
pub fn organised_pcd_bytes(
    points: &[Vec3],
    width: usize,
    height: usize,
    cloud_from_sensor: &Pose,
) -> Vec<u8> {
    debug_assert_eq!(points.len(), width * height);
    let (width, height) =
        if points.len() == width * height { (width, height) } else { (points.len(), 1) };
    let t = cloud_from_sensor.translation;
    let q = cloud_from_sensor.rotation;
    let header = format!(
        "# .PCD v0.7 - Point Cloud Data file format (written by boxgrasp)\nVERSION 0.7\nFIELDS x y z\n\
         SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {width}\nHEIGHT {height}\nVIEWPOINT {} {} {} {} {} {} {}\n\
         POINTS {}\nDATA binary\n",
        t.x,
        t.y,
        t.z,
        q.w,
        q.x,
        q.y,
        q.z,
        points.len()
    );
    let mut bytes = header.into_bytes();
    bytes.reserve(points.len() * 12);
    for p in points {
        for v in [p.x, p.y, p.z] {
            bytes.extend_from_slice(&(v as f32).to_le_bytes());
        }
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{Limits, pcd};
    use crate::math::Quat;

    #[test]
    fn an_organised_cloud_reads_back_with_its_holes_grid_and_viewpoint() {
        let points = [Vec3::new(0.5, 0.25, 1.0), Vec3::NAN, Vec3::new(-1.0, 2.0, 3.0), Vec3::ZERO];
        let viewpoint = Pose::new(Quat::from_rotation_z(0.5), Vec3::new(0.1, 0.2, 0.3));
        let bytes = organised_pcd_bytes(&points, 2, 2, &viewpoint);
        let records = pcd::read_bytes(&bytes).unwrap();
        assert_eq!(records.positions[0], [0.5, 0.25, 1.0]);
        assert!(records.positions[1][0].is_nan());
        let info = pcd::sensor_info(&bytes, &Limits::default()).unwrap();
        assert_eq!(info.organised, Some((2, 2)));
        assert!((info.cloud_from_sensor.translation - viewpoint.translation).length() < 1e-12);
        assert!(info.cloud_from_sensor.rotation.abs_diff_eq(viewpoint.rotation, 1e-12));
    }
}
