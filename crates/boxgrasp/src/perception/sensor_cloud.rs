//! A depth sensor's cloud as read: every point in the cloud's frame (NaN holes kept, so that an
//! organised cloud keeps its pixel grid), and where the camera was.

use crate::error::{Error, Result};
use crate::input::{self, Limits, Units};
use crate::math::{Pose, Quat, Vec3};

/// A sensor cloud in metres.
#[derive(Clone, Debug)]
pub struct SensorCloud {
    /// The file it came from (for messages).
    pub source: String,
    /// Every point, in the cloud's frame, metres; non-finite where a pixel had no return.
    pub points: Vec<Vec3>,
    /// `(width, height)` of an organised cloud: point `v * width + u` is pixel `(u, v)`.
    pub organised: Option<(usize, usize)>,
    /// The camera (an optical frame: z forward, x right, y down) in the cloud's frame.
    pub cloud_from_camera: Pose,
    /// The world in the cloud's frame, when known: the cloud's own frame when its VIEWPOINT
    /// places the camera, or from the camera pose given by the user.
    pub cloud_from_world: Option<Pose>,
    /// The unit the file was read in, and whether the user gave it.
    pub units: Units,
    /// Whether the user gave `units` (else metres, the unit of ROS and PCL clouds, assumed).
    pub units_given: bool,
}

/// A camera pose parsed from `x,y,z,qx,qy,qz,qw` (metres; the quaternion as ROS writes it).
///
/// # Errors
/// Not seven finite numbers, or a quaternion that is not of unit length (within 1e-3): it would
/// not be a rotation.
///
/// ```
/// use boxgrasp::perception::parse_pose_xyz_qxyzw;
/// let pose = parse_pose_xyz_qxyzw("0,0,1, 0,0,0,1").unwrap();
/// assert_eq!(pose.translation.z, 1.0);
/// assert!(parse_pose_xyz_qxyzw("0,0,1, 0,0,0,2").is_err());
/// ```
pub fn parse_pose_xyz_qxyzw(text: &str) -> std::result::Result<Pose, String> {
    let numbers: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("`{text}` is not seven numbers x,y,z,qx,qy,qz,qw"))?;
    let [x, y, z, qx, qy, qz, qw] = numbers[..] else {
        return Err(format!("`{text}` is not seven numbers x,y,z,qx,qy,qz,qw"));
    };
    if !numbers.iter().all(|n| n.is_finite()) {
        return Err(format!("`{text}`: every number must be finite"));
    }
    let q = Quat::from_xyzw(qx, qy, qz, qw);
    if (q.length() - 1.0).abs() > 1e-3 {
        return Err(format!(
            "`{text}`: the quaternion (qx,qy,qz,qw) has length {:.4}, not 1, so it is not a \
             rotation",
            q.length()
        ));
    }
    Ok(Pose::new(q, Vec3::new(x, y, z)))
}

/// The largest plausible scene read as metres; more means the file was in millimetres.
pub const MAX_SCENE_EXTENT_M: f64 = 50.0;

impl SensorCloud {
    /// Read a PCD, PLY or XYZ cloud. Units: `units` when given (always obeyed), else metres,
    /// refused when that makes the finite points span more than [`MAX_SCENE_EXTENT_M`]. The
    /// camera: `camera_from_world` when given (the cloud is then in the camera's frame), else the
    /// PCD's VIEWPOINT, else the cloud's own frame.
    ///
    /// # Errors
    /// As the readers; a cloud with no finite point; a VIEWPOINT and a camera pose both given
    /// and different; millimetres read as metres.
    pub fn read(
        path: &str,
        units: Option<Units>,
        camera_from_world: Option<Pose>,
        limits: &Limits,
    ) -> Result<SensorCloud> {
        let file = std::path::Path::new(path);
        // One read: the records and, of a PCD, its sensor header (size, VIEWPOINT).
        let (bytes, format) = input::read_source(file, None, limits)?;
        let records = input::parse_records(file, &bytes, format, limits)?;
        let sensor = match format {
            input::Format::Pcd => Some(
                input::pcd::sensor_info(&bytes, limits)
                    .map_err(|e| Error::Format { path: file.to_path_buf(), message: e.message })?,
            ),
            _ => None,
        };
        drop(bytes);
        let organised = sensor.and_then(|s| s.organised);
        let viewpoint = sensor.map(|s| s.cloud_from_sensor).filter(|p| !is_identity(p));
        let fail = |message: String| Error::Scene { scene: path.to_string(), message };
        let (cloud_from_camera, cloud_from_world) = match (viewpoint, camera_from_world) {
            (Some(_), Some(_)) => {
                return Err(fail(
                    "the PCD's VIEWPOINT already places the camera; drop --camera-from-world \
                     (or rewrite the file with VIEWPOINT 0 0 0 1 0 0 0)"
                        .into(),
                ));
            }
            (Some(viewpoint), None) => (viewpoint, Some(Pose::IDENTITY)),
            (None, Some(camera_from_world)) => (Pose::IDENTITY, Some(camera_from_world)),
            (None, None) => (Pose::IDENTITY, None),
        };
        let scale = units.unwrap_or(Units::Metres).metres_per_unit();
        let points: Vec<Vec3> = records
            .positions
            .iter()
            .map(|p| Vec3::from_array(*p) * scale)
            .map(|p| if p.is_finite() { p } else { Vec3::NAN })
            .collect();
        let cloud = SensorCloud {
            source: path.to_string(),
            points,
            organised,
            cloud_from_camera,
            cloud_from_world,
            units: units.unwrap_or(Units::Metres),
            units_given: units.is_some(),
        };
        let Some((lo, hi)) = cloud.finite_bounds() else {
            return Err(fail(format!(
                "no finite points: all {} points are NaN or infinite",
                cloud.points.len()
            )));
        };
        let extent = (hi - lo).max_element();
        if units.is_none() && extent > MAX_SCENE_EXTENT_M {
            return Err(fail(format!(
                "read as metres the scene is {extent:.1} m across (more than \
                 {MAX_SCENE_EXTENT_M} m): pass --units mm (or --units m to keep metres)"
            )));
        }
        Ok(cloud)
    }

    /// The camera's centre in the cloud's frame.
    pub fn camera_center(&self) -> Vec3 {
        self.cloud_from_camera.translation
    }

    /// How many points are finite.
    pub fn finite_count(&self) -> usize {
        self.points.iter().filter(|p| p.is_finite()).count()
    }

    /// Bounds of the finite points, `None` when there is none.
    pub fn finite_bounds(&self) -> Option<(Vec3, Vec3)> {
        self.points.iter().filter(|p| p.is_finite()).fold(None, |b, p| match b {
            None => Some((*p, *p)),
            Some((lo, hi)) => Some((lo.min(*p), hi.max(*p))),
        })
    }
}

fn is_identity(pose: &Pose) -> bool {
    pose.translation == Vec3::ZERO && pose.rotation.abs_diff_eq(Quat::IDENTITY, 1e-12)
}
