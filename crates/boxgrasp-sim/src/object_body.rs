//! The object as a rigid body: convex parts from VHACD (so that thin walls, a mug's handle or a
//! colander's holes stay open) and mass properties from the closed mesh; or, for a point cloud or
//! an open scan, one convex hull per leaf box of the decomposition, weighed from their volume.

use rapier3d::parry::transformation::vhacd::VHACDParameters;
use rapier3d::prelude::{MassProperties, Pose, SharedShape};

use boxgrasp::decomposition::Decomposition;
use boxgrasp::error::{Error, Result};
use boxgrasp::input::Object;
use boxgrasp::simulation::BodyKind;

use crate::config::SimulationConfig;

/// What a trial needs of the object, in the object frame.
#[derive(Clone)]
pub struct ObjectBody {
    /// The convex parts, as one compound shape.
    pub shape: SharedShape,
    /// How many convex parts the compound holds.
    pub parts: usize,
    /// Mass, centre of mass and inertia in the object frame.
    pub mass_properties: MassProperties,
    /// The object's mass, kg (given, or from its volume and the density).
    pub mass_kg: f64,
    /// Whether the mesh is closed ([`boxgrasp::input::TriMesh::is_closed`]: every edge once in each direction);
    /// true for hulls.
    pub closed: bool,
    /// Whether the parts come from the mesh (VHACD) or the leaf boxes' hulls.
    pub kind: BodyKind,
}

/// The message for a mesh body asked of an object that has no mesh.
pub fn no_mesh_error(object: &Object) -> Error {
    Error::Object {
        object: object.source.clone(),
        message: "is a point cloud: a mesh body needs a triangle mesh; give the object as \
                  a PLY with faces, an STL or an OBJ file (or a builtin: object), or use the \
                  hulls body (--body hulls)"
            .into(),
    }
}

fn check_mass(object: &Object, mass_kg: Option<f64>) -> Result<()> {
    match mass_kg {
        Some(m) if !(m.is_finite() && m > 0.0) => Err(Error::Object {
            object: object.source.clone(),
            message: format!("the object mass must be positive, got {m} kg"),
        }),
        _ => Ok(()),
    }
}

impl ObjectBody {
    /// One convex hull per leaf of `decomposition` (of the leaf's points), weighed at the
    /// configured density unless `mass_kg` is given.
    ///
    /// # Errors
    /// No leaf whose points span a volume, or an invalid mass.
    pub fn from_leaf_hulls(
        object: &Object,
        decomposition: &Decomposition,
        config: &SimulationConfig,
        mass_kg: Option<f64>,
    ) -> Result<Self> {
        check_mass(object, mass_kg)?;
        let density = config.object_density_kg_m3;
        let mut parts = Vec::new();
        let mut props = Vec::new();
        for leaf in &decomposition.leaves {
            let points: Vec<_> =
                leaf.point_indices.iter().map(|&i| object.points[i as usize]).collect();
            let Some(hull) = boxgrasp::geometry::convex_hull(&points) else { continue };
            let vertices = &hull.vertices;
            let part_props = MassProperties::from_trimesh(density, vertices, &hull.triangles);
            let Some(shape) = SharedShape::convex_hull(vertices) else { continue };
            if !(part_props.mass() > 0.0 && part_props.mass().is_finite()) {
                continue;
            }
            parts.push((Pose::IDENTITY, shape));
            props.push(part_props);
        }
        if parts.is_empty() {
            return Err(Error::Object {
                object: object.source.clone(),
                message: format!(
                    "none of the {} boxes of its decomposition holds points that span a volume: \
                     there is no body to simulate (is the cloud flat, or too sparse?)",
                    decomposition.leaves.len()
                ),
            });
        }
        let unit_props: MassProperties = props.into_iter().sum();
        let mass_properties = match mass_kg {
            Some(m) => scale_mass(unit_props, m / unit_props.mass()),
            None => unit_props,
        };
        Ok(Self {
            parts: parts.len(),
            shape: SharedShape::compound(parts),
            mass_kg: mass_properties.mass(),
            mass_properties,
            closed: true,
            kind: BodyKind::Hulls,
        })
    }

    /// Build the object's body; `warnings` receives what the user should know.
    ///
    /// # Errors
    /// No mesh, a mesh without triangles or volume, or an invalid mass.
    pub fn new(
        object: &Object,
        config: &SimulationConfig,
        mass_kg: Option<f64>,
        warnings: &mut Vec<String>,
    ) -> Result<Self> {
        let mesh = object.mesh.as_ref().ok_or_else(|| no_mesh_error(object))?;
        check_mass(object, mass_kg)?;
        let bad = |message: String| Error::Object { object: object.source.clone(), message };
        if mesh.triangles.is_empty() || mesh.vertices.len() < 4 {
            return Err(bad("the mesh has no triangles: the physics trial needs a surface".into()));
        }
        if let Some(i) =
            mesh.triangles.iter().flatten().find(|&&i| i as usize >= mesh.vertices.len())
        {
            return Err(bad(format!("triangle index {i} is out of range of the mesh vertices")));
        }
        let vertices = &mesh.vertices;
        // The core's one closed-mesh test: every edge twice, in opposite directions.
        let closed = mesh.is_closed();
        let density = config.object_density_kg_m3;
        let unit_props = if closed {
            let volume = mesh.signed_volume();
            let triangles: Vec<[u32; 3]> = if volume < 0.0 {
                mesh.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect()
            } else {
                mesh.triangles.clone()
            };
            MassProperties::from_trimesh(density, vertices, &triangles)
        } else {
            warnings.push(format!(
                "{}: the mesh is not closed (some edges are not shared by exactly two \
                 triangles): its mass comes from its convex hull",
                object.source
            ));
            let hull = boxgrasp::geometry::convex_hull(&mesh.vertices)
                .ok_or_else(|| bad("the mesh is flat: it has no volume to simulate".into()))?;
            MassProperties::from_trimesh(density, &hull.vertices, &hull.triangles)
        };
        let natural_mass = unit_props.mass();
        if !(natural_mass.is_finite() && natural_mass > 0.0) {
            return Err(bad(
                "the mesh encloses no volume: the physics trial cannot weigh it".into()
            ));
        }
        let mass_properties = match mass_kg {
            Some(m) => scale_mass(unit_props, m / natural_mass),
            None => unit_props,
        };
        let params = VHACDParameters {
            resolution: config.vhacd_resolution,
            concavity: config.vhacd_concavity,
            max_convex_hulls: config.vhacd_max_parts as u32,
            ..VHACDParameters::default()
        };
        let shape =
            SharedShape::convex_decomposition_with_params(vertices, &mesh.triangles, &params);
        let parts = shape.as_compound().map_or(1, |c| c.shapes().len());
        if parts == 0 {
            return Err(bad("the convex decomposition of the mesh is empty".into()));
        }
        Ok(Self {
            shape,
            parts,
            mass_kg: mass_properties.mass() as f64,
            mass_properties,
            closed,
            kind: BodyKind::Mesh,
        })
    }
}

/// Scale mass and inertia by `factor` (same shape, another density).
fn scale_mass(props: MassProperties, factor: f64) -> MassProperties {
    MassProperties::with_principal_inertia_frame(
        props.local_com,
        props.mass() * factor,
        props.principal_inertia() * factor,
        props.principal_inertia_local_frame,
    )
}

#[cfg(test)]
mod closed_mesh_tests {
    use super::*;
    use crate::fixtures::object_from_mesh;
    use boxgrasp::input::TriMesh;
    use boxgrasp::math::Vec3;

    /// A tetrahedron with one face turned inwards: every edge is used twice (the sim's old
    /// test called it closed, and weighed its wrong signed volume), but not in opposite
    /// directions (the core's test: not closed). The body now takes the hull's mass, with a
    /// warning, as for any open mesh.
    #[test]
    fn regression_a_mesh_with_one_face_turned_inwards_is_not_closed_for_the_trial() {
        let mesh = TriMesh {
            vertices: vec![Vec3::ZERO, Vec3::X * 0.1, Vec3::Y * 0.1, Vec3::Z * 0.1],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 3, 2]],
        };
        assert!(!mesh.is_closed());
        let config = crate::SimulationConfig::softhand().unwrap();
        let mut warnings = Vec::new();
        let body = ObjectBody::new(&object_from_mesh("tetra", mesh), &config, None, &mut warnings)
            .unwrap();
        assert!(!body.closed);
        assert!(warnings.iter().any(|w| w.contains("not closed")), "{warnings:?}");
        // The hull of the tetrahedron is itself: 0.1^3 / 6 m^3 at the configured density.
        let expected_kg = config.object_density_kg_m3 * 1e-3 / 6.0;
        assert!((body.mass_kg - expected_kg).abs() < 1e-3 * expected_kg, "{}", body.mass_kg);
    }
}
