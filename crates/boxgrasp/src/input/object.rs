//! The object every later stage works on: finite points in metres, and the mesh when there is one.

use crate::math::Vec3;

/// The length unit a file was read in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Units {
    /// The file's numbers are millimetres: divided by 1000 on reading.
    Millimetres,
    /// The file's numbers are metres: taken as they are.
    Metres,
}

/// An indexed triangle mesh, metres.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, metres.
    pub vertices: Vec<Vec3>,
    /// Indices into `vertices`, three per triangle, in the source's winding order.
    pub triangles: Vec<[u32; 3]>,
}

/// A clean object in metres, in the object frame chosen at the boundary (see `--up`). How it was
/// read (units, dropped points) is on the [`Loaded`](crate::input::Loaded) record, not here: an
/// object made in memory has no file. Made by [`crate::input::load`], [`Object::from_points`]
/// or [`Object::from_mesh`], which check what every later stage assumes (`non_exhaustive`).
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Object {
    /// Where it came from: a file path, `-` (stdin), `builtin:NAME`, or
    /// [`POINTS_SOURCE`](crate::input::POINTS_SOURCE) / [`MESH_SOURCE`](crate::input::MESH_SOURCE)
    /// for an object made in memory.
    pub source: String,
    /// Finite points, metres. For a mesh: its vertices (or a surface sample).
    pub points: Vec<Vec3>,
    /// The mesh, when the source has one (needed by the physics trial).
    pub mesh: Option<TriMesh>,
    /// Unit vector pointing up (away from the support), in the object frame.
    pub up: Vec3,
    /// Height of the support plane along `up`: points satisfy `p.dot(up) >= support_height_m`.
    pub support_height_m: f64,
}

impl Object {
    /// Axis-aligned bounds `(min, max)` of the points, metres.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.points
            .iter()
            .fold((Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            })
    }

    /// The centre of the axis-aligned bounds.
    pub fn center(&self) -> Vec3 {
        let (lo, hi) = self.bounds();
        (lo + hi) * 0.5
    }
}

impl Object {
    /// A fingerprint of the points (FNV-1a over their bit patterns, hex), written in every output
    /// file so that a grasps file is never applied to another object.
    pub fn fingerprint(&self) -> String {
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for p in &self.points {
            for v in [p.x, p.y, p.z] {
                for byte in v.to_bits().to_le_bytes() {
                    hash ^= u64::from(byte);
                    hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
        format!("{hash:016x}")
    }
}
