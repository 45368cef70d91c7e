//! Properties of a triangle mesh that the loader and later stages check: closedness, volume,
//! centre of mass, area.

use std::collections::HashMap;

use crate::input::TriMesh;
use crate::math::Vec3;

impl TriMesh {
    /// The corners of triangle `t`.
    pub fn corners(&self, t: [u32; 3]) -> [Vec3; 3] {
        t.map(|i| self.vertices[i as usize])
    }

    /// Whether the mesh is closed and consistently oriented: every directed edge appears once
    /// and its reverse once, so every edge is shared by exactly two triangles (watertight).
    ///
    /// ```
    /// use boxgrasp::input::TriMesh;
    /// use boxgrasp::Vec3;
    /// let tetra = TriMesh {
    ///     vertices: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
    ///     triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    /// };
    /// assert!(tetra.is_closed());
    /// let open = TriMesh { triangles: tetra.triangles[..3].to_vec(), ..tetra };
    /// assert!(!open.is_closed());
    /// ```
    pub fn is_closed(&self) -> bool {
        if self.triangles.is_empty() {
            return false;
        }
        let mut directed: HashMap<(u32, u32), u32> =
            HashMap::with_capacity(self.triangles.len() * 3);
        for &[a, b, c] in &self.triangles {
            if a == b || b == c || a == c {
                return false;
            }
            for edge in [(a, b), (b, c), (c, a)] {
                *directed.entry(edge).or_insert(0) += 1;
            }
        }
        directed.iter().all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1))
    }

    /// Signed volume (positive for an outward-oriented closed mesh), m^3.
    pub fn signed_volume(&self) -> f64 {
        self.volume_and_centroid().0
    }

    /// Signed volume and volume centroid (centre of mass at uniform density) of a closed mesh;
    /// the centroid is `None` when the volume is not positive.
    pub fn volume_and_centroid(&self) -> (f64, Option<Vec3>) {
        // Tetrahedra from a reference point inside the bounds keep far-off meshes precise.
        let reference = match self.vertices.first() {
            Some(&first) => {
                let (lo, hi) = self
                    .vertices
                    .iter()
                    .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
                (lo + hi) * 0.5
            }
            None => return (0.0, None),
        };
        let mut volume = 0.0;
        let mut moment = Vec3::ZERO;
        for &t in &self.triangles {
            let [a, b, c] = self.corners(t).map(|p| p - reference);
            let v = a.dot(b.cross(c)) / 6.0;
            volume += v;
            moment += (a + b + c) * (v / 4.0);
        }
        let centroid = (volume > 0.0).then(|| moment / volume + reference);
        (volume, centroid)
    }

    /// Total surface area, m^2.
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|&t| {
                let [a, b, c] = self.corners(t);
                (b - a).cross(c - a).length() * 0.5
            })
            .sum()
    }

    /// Area-weighted centroid of the surface (the centre of mass of a thin shell); `None` for
    /// a mesh without area.
    pub fn area_centroid(&self) -> Option<Vec3> {
        let origin = *self.vertices.first()?;
        let mut area = 0.0;
        let mut moment = Vec3::ZERO;
        for &t in &self.triangles {
            let [a, b, c] = self.corners(t).map(|p| p - origin);
            let w = (b - a).cross(c - a).length() * 0.5;
            area += w;
            moment += (a + b + c) * (w / 3.0);
        }
        (area > 0.0).then(|| moment / area + origin)
    }

    /// Reverse every triangle's orientation.
    pub fn flip(&mut self) {
        for t in &mut self.triangles {
            t.swap(1, 2);
        }
    }
}
