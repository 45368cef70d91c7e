//! The one place that picks the linear algebra types: `Real` is `f64`, vectors and rotations
//! are glam's double-precision types (the same glam 0.33 that parry and rapier build on).

pub use glam::{DMat3 as Mat3, DQuat as Quat, DVec2 as Vec2, DVec3 as Vec3};

/// The scalar type of all geometry in the core library.
pub type Real = f64;

/// The smaller of two numbers, neither NaN: one instruction in hot loops, where `f64::min`
/// spends several on NaN (every point is finite once read).
#[inline(always)]
pub fn lesser(a: Real, b: Real) -> Real {
    if b < a { b } else { a }
}

/// The larger of two numbers, neither NaN (see [`lesser`]).
#[inline(always)]
pub fn greater(a: Real, b: Real) -> Real {
    if b > a { b } else { a }
}

/// The lower corner of two points' box, neither NaN (see [`lesser`]).
#[inline(always)]
pub fn lower_corner(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::select(b.cmplt(a), b, a)
}

/// The upper corner of two points' box, neither NaN (see [`lesser`]).
#[inline(always)]
pub fn upper_corner(a: Vec3, b: Vec3) -> Vec3 {
    Vec3::select(b.cmpgt(a), b, a)
}

/// A rigid transform `a_from_b`: `p_in_a = a_from_b * p_in_b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation taking b's axes into a (unit quaternion).
    pub rotation: Quat,
    /// Position of b's origin in a.
    pub translation: Vec3,
}

impl Default for Pose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Pose {
    /// No rotation, no translation: frames a and b coincide.
    pub const IDENTITY: Pose = Pose { rotation: Quat::IDENTITY, translation: Vec3::ZERO };

    /// `a_from_b` from b's rotation and origin in a; the quaternion is normalised.
    pub fn new(rotation: Quat, translation: Vec3) -> Self {
        Self { rotation: rotation.normalize(), translation }
    }

    /// From a rotation matrix whose columns are b's axes expressed in a.
    pub fn from_axes(rotation: Mat3, translation: Vec3) -> Self {
        Self::new(Quat::from_mat3(&rotation), translation)
    }

    /// A pure translation: b's origin at `translation` in a, axes parallel.
    pub fn from_translation(translation: Vec3) -> Self {
        Self { rotation: Quat::IDENTITY, translation }
    }

    /// A pure rotation about a's origin (normalised).
    pub fn from_rotation(rotation: Quat) -> Self {
        Self::new(rotation, Vec3::ZERO)
    }

    /// The rotation as a matrix whose columns are b's axes in a.
    pub fn rotation_matrix(&self) -> Mat3 {
        Mat3::from_quat(self.rotation)
    }

    /// A point given in b, expressed in a: `p_in_a = a_from_b * p_in_b`.
    pub fn transform_point(&self, p_in_b: Vec3) -> Vec3 {
        self.rotation * p_in_b + self.translation
    }

    /// A direction given in b, expressed in a (rotated only, not translated).
    pub fn transform_vector(&self, v_in_b: Vec3) -> Vec3 {
        self.rotation * v_in_b
    }

    /// `b_from_a`.
    pub fn inverse(&self) -> Pose {
        let rotation = self.rotation.inverse();
        Pose { rotation, translation: -(rotation * self.translation) }
    }

    /// The 4x4 homogeneous matrix, row-major (`m[row][col]`).
    pub fn to_rows4(&self) -> [[Real; 4]; 4] {
        let r = self.rotation_matrix();
        let t = self.translation;
        [
            [r.x_axis.x, r.y_axis.x, r.z_axis.x, t.x],
            [r.x_axis.y, r.y_axis.y, r.z_axis.y, t.y],
            [r.x_axis.z, r.y_axis.z, r.z_axis.z, t.z],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }

    /// The quaternion as ROS writes it: (x, y, z, w).
    pub fn quat_xyzw(&self) -> [Real; 4] {
        let q = self.rotation;
        [q.x, q.y, q.z, q.w]
    }
}

impl std::ops::Mul for Pose {
    type Output = Pose;
    /// `a_from_c = a_from_b * b_from_c`.
    fn mul(self, b_from_c: Pose) -> Pose {
        Pose {
            rotation: (self.rotation * b_from_c.rotation).normalize(),
            translation: self.transform_point(b_from_c.translation),
        }
    }
}

/// Rows of a rotation matrix (`m[row][col]`), as written in JSON output.
pub fn mat3_rows(m: &Mat3) -> [[Real; 3]; 3] {
    [
        [m.x_axis.x, m.y_axis.x, m.z_axis.x],
        [m.x_axis.y, m.y_axis.y, m.z_axis.y],
        [m.x_axis.z, m.y_axis.z, m.z_axis.z],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_and_invert() {
        let a_from_b = Pose::new(Quat::from_rotation_z(0.3), Vec3::new(1.0, 2.0, 3.0));
        let b_from_c = Pose::new(Quat::from_rotation_x(-1.1), Vec3::new(-0.5, 0.0, 0.25));
        let p = Vec3::new(0.1, -0.2, 0.7);
        let direct = a_from_b.transform_point(b_from_c.transform_point(p));
        assert!((direct - (a_from_b * b_from_c).transform_point(p)).length() < 1e-12);
        let back = a_from_b.inverse().transform_point(a_from_b.transform_point(p));
        assert!((back - p).length() < 1e-12);
        let m = a_from_b.to_rows4();
        let q = a_from_b.transform_point(p);
        let row0 = m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3];
        assert!((row0 - q.x).abs() < 1e-12);
    }
}
