//! Objects from points or a mesh already in memory (an embedding program, a numpy array): the
//! same cleaning and checks as a file, through the one conversion in `convert`.

use crate::error::Result;
use crate::input::{LoadOptions, Loaded, Object, ReadFrom, Records, convert};

/// The name an object made from points carries in messages and output files.
pub const POINTS_SOURCE: &str = "<points>";
/// The name an object made from a mesh carries in messages and output files.
pub const MESH_SOURCE: &str = "<mesh>";

impl Object {
    /// An object from points in memory, cleaned and checked as a file's points are: non-finite
    /// points dropped (and counted in a warning), fewer than 4 distinct points or points on one
    /// line refused, units as `options.units` says (`None`: guessed from the size, with a
    /// warning), `options.up` given or found (`UpAxis::Auto`: the resting pose).
    ///
    /// ```
    /// use boxgrasp::{LoadOptions, Object, Units, UpAxis, Vec3};
    /// // The corners of a 12 x 8 x 5 cm block, lying on its largest face: `Auto` finds it.
    /// let size = Vec3::new(0.12, 0.08, 0.05);
    /// let corners = (0..8).map(|i| Vec3::new((i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64) * size);
    /// let options = LoadOptions { units: Some(Units::Metres), up: UpAxis::Auto, ..LoadOptions::default() };
    /// let block = Object::from_points(corners, &options)?.object;
    /// assert_eq!(block.points.len(), 8);
    /// assert!((block.up.z.abs() - 1.0).abs() < 1e-12);
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`crate::input::load`] for an unusable object: no finite points, fewer than 4 distinct
    /// points, all on one line, units that cannot be right, an up direction that cannot be found.
    pub fn from_points<P: Into<[f64; 3]>>(
        points: impl IntoIterator<Item = P>,
        options: &LoadOptions,
    ) -> Result<Loaded> {
        let records = Records {
            positions: points.into_iter().map(Into::into).collect(),
            triangles: Vec::new(),
            units: None,
        };
        convert::to_object(POINTS_SOURCE, records, ReadFrom::Points, options)
    }

    /// An object from an indexed triangle mesh in memory, cleaned and checked as a mesh file is
    /// (see [`Object::from_points`]; triangles with a repeated or non-finite corner are dropped,
    /// `options.sample_points` samples the surface).
    ///
    /// ```
    /// use boxgrasp::{LoadOptions, Object, Units};
    /// let vertices = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
    /// let triangles = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    /// let options = LoadOptions { units: Some(Units::Metres), ..LoadOptions::default() };
    /// let tetrahedron = Object::from_mesh(vertices, triangles, &options)?.object;
    /// assert!(tetrahedron.mesh.as_ref().is_some_and(|m| m.is_closed()));
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Object::from_points`], and a triangle naming a vertex that does not exist.
    pub fn from_mesh<P: Into<[f64; 3]>>(
        vertices: impl IntoIterator<Item = P>,
        triangles: impl IntoIterator<Item = [u32; 3]>,
        options: &LoadOptions,
    ) -> Result<Loaded> {
        let records = Records {
            positions: vertices.into_iter().map(Into::into).collect(),
            triangles: triangles.into_iter().collect(),
            units: None,
        };
        convert::to_object(MESH_SOURCE, records, ReadFrom::Mesh, options)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::{Units, UpAxis, builtin, load};
    use crate::math::Vec3;

    fn metres() -> LoadOptions {
        LoadOptions { units: Some(Units::Metres), ..LoadOptions::default() }
    }

    #[test]
    fn a_builtin_from_memory_is_the_builtin_loaded() {
        let mug = builtin("mug").unwrap();
        let options = LoadOptions { up: UpAxis::Given(Vec3::Z), ..metres() };
        let memory =
            Object::from_mesh(mug.vertices.clone(), mug.triangles.clone(), &options).unwrap();
        let file = load("builtin:mug", &options).unwrap();
        assert_eq!(memory.object.points, file.object.points);
        assert_eq!(memory.object.fingerprint(), file.object.fingerprint());
        assert_eq!(memory.object.support_height_m, file.object.support_height_m);
        assert_eq!(memory.object.source, MESH_SOURCE);
        assert_eq!((memory.read_from, file.read_from), (ReadFrom::Mesh, ReadFrom::Builtin));
    }

    #[test]
    fn non_finite_points_are_dropped_and_counted() {
        let mut points = vec![[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
        points.push([f64::NAN, 0.0, 0.0]);
        points.push([0.0, f64::INFINITY, 0.0]);
        let loaded = Object::from_points(points, &metres()).unwrap();
        assert_eq!(loaded.object.points.len(), 4);
        assert_eq!(loaded.dropped_non_finite, 2);
        assert_eq!(loaded.read_from, ReadFrom::Points);
        assert!(loaded.warnings.iter().any(|w| w.contains("dropped 2 of 6")), "{:?}", loaded);
    }

    #[test]
    fn unusable_points_are_refused_with_the_readers_messages() {
        let message =
            |points: Vec<[f64; 3]>| Object::from_points(points, &metres()).unwrap_err().to_string();
        let empty = message(Vec::new());
        assert!(empty.contains("<points>") && empty.contains("no finite points"), "{empty}");
        let nan = message(vec![[f64::NAN; 3]; 10]);
        assert!(nan.contains("all 10 points are NaN"), "{nan}");
        let three = message(vec![[0.0; 3], [1e-2, 0.0, 0.0], [0.0, 1e-2, 0.0], [0.0; 3]]);
        assert!(three.contains("only 3 distinct points"), "{three}");
        let line = message((0..10).map(|i| [f64::from(i) * 0.01, 0.0, 0.0]).collect());
        assert!(line.contains("lie on one line"), "{line}");
        let huge = message(vec![[0.0; 3], [9.0, 0.0, 0.0], [0.0, 9.0, 0.0], [0.0, 0.0, 9.0]]);
        assert!(huge.contains("pass --units mm"), "{huge}");
    }

    #[test]
    fn millimetres_become_metres_and_a_guess_is_said() {
        let points = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 50.0, 0.0], [0.0, 0.0, 20.0]];
        let loaded = Object::from_points(points, &LoadOptions::default()).unwrap();
        assert_eq!(loaded.units_assumed, Units::Millimetres);
        assert!(loaded.units_guessed);
        assert_eq!(loaded.object.bounds().1, Vec3::new(0.1, 0.05, 0.02));
        assert!(loaded.warnings.iter().any(|w| w.contains("assumed millimetres")));
    }

    #[test]
    fn a_triangle_past_the_vertices_is_an_error_not_a_panic() {
        let vertices = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
        let e = Object::from_mesh(vertices, [[0, 1, 4]], &metres()).unwrap_err().to_string();
        assert!(e.contains("<mesh>") && e.contains("vertex 4") && e.contains("4 vertices"), "{e}");
    }
}
