//! Built-in objects made in code (`builtin:NAME`), so the tool runs with no data files: closed,
//! outward-oriented meshes in metres, z up, base at z = 0, axis of symmetry on z, with a few
//! thousand vertices each so the decomposition has points to work on.

use std::f64::consts::PI;

use crate::input::TriMesh;
use crate::input::shapes::{combined, grid_box, lathe, planar_tube, transformed};
use crate::math::Vec3;

/// The built-in objects: name and a one-line description.
pub const BUILTINS: &[(&str, &str)] = &[
    ("mug", "ceramic-style mug, 8 cm across, 10 cm high, with a D-shaped handle"),
    ("pot", "cooking pot, 18 cm across, 11 cm high, with a 17 cm long straight handle"),
    ("plate", "dinner plate, 26 cm across, 2.3 cm high, with a foot ring"),
    ("bowl", "bowl, 15 cm across, 6.5 cm high"),
    ("box", "closed box, 12 x 8 x 5 cm"),
];

/// The list of built-in names for messages: `builtin:mug, builtin:pot, ...`.
pub(crate) fn builtin_names() -> String {
    BUILTINS.iter().map(|(name, _)| format!("builtin:{name}")).collect::<Vec<_>>().join(", ")
}

/// The built-in object `name` (without the `builtin:` prefix), or `None` for an unknown name.
///
/// ```
/// let mug = boxgrasp::input::builtin("mug").unwrap();
/// assert!(mug.is_closed());
/// assert!(boxgrasp::input::builtin("teapot").is_none());
/// ```
pub fn builtin(name: &str) -> Option<TriMesh> {
    Some(match name {
        "mug" => mug(),
        "pot" => pot(),
        "plate" => plate(),
        "bowl" => bowl(),
        "box" => grid_box(Vec3::new(-0.06, -0.04, 0.0), Vec3::new(0.06, 0.04, 0.05), 0.005),
        _ => return None,
    })
}

/// A cup: outer radius, height, wall and bottom thickness (metres).
fn cup(
    radius_m: f64,
    height_m: f64,
    wall_m: f64,
    bottom_m: f64,
    segments: usize,
    spacing_m: f64,
) -> TriMesh {
    let inner = radius_m - wall_m;
    lathe(
        &[
            (0.0, 0.0),
            (radius_m, 0.0),
            (radius_m, height_m),
            (inner, height_m),
            (inner, bottom_m),
            (0.0, bottom_m),
        ],
        segments,
        spacing_m,
    )
}

fn mug() -> TriMesh {
    let (radius, height) = (0.04, 0.10);
    let body = cup(radius, height, 0.004, 0.006, 48, 0.004);
    // D-shaped handle in the xz plane: out from the wall at z = 0.085, a half circle of radius
    // 3 cm, back into the wall at z = 0.025. Its ends sit inside the 4 mm wall.
    let (root_x, reach_x, middle_z, half_span) = (radius - 0.002, radius + 0.012, 0.055, 0.03);
    let mut path = vec![Vec3::new(root_x, 0.0, middle_z + half_span)];
    for k in 0..=30 {
        let angle = PI / 2.0 - PI * k as f64 / 30.0;
        path.push(Vec3::new(
            reach_x + half_span * angle.cos(),
            0.0,
            middle_z + half_span * angle.sin(),
        ));
    }
    path.push(Vec3::new(root_x, 0.0, middle_z - half_span));
    combined(vec![body, planar_tube(&path, 0.005, 12)])
}

fn pot() -> TriMesh {
    let (radius, height) = (0.09, 0.11);
    let body = cup(radius, height, 0.003, 0.004, 64, 0.006);
    // A straight round handle 17 cm long at z = 8.5 cm, starting inside the wall.
    let (handle_radius, length, root_x, handle_z) = (0.011, 0.17, radius - 0.002, 0.085);
    let bar = lathe(
        &[(0.0, 0.0), (handle_radius, 0.0), (handle_radius, length), (0.0, length)],
        16,
        0.008,
    );
    // Rotate the bar's axis (z) onto x (a proper rotation about y), then move it into place.
    let handle = transformed(bar, |p| Vec3::new(p.z + root_x, p.y, -p.x + handle_z));
    combined(vec![body, handle])
}

fn plate() -> TriMesh {
    lathe(
        &[
            (0.0, 0.0),
            (0.055, 0.0),
            (0.075, 0.006),
            (0.13, 0.020),
            (0.13, 0.023),
            (0.073, 0.009),
            (0.055, 0.006),
            (0.0, 0.006),
        ],
        96,
        0.005,
    )
}

fn bowl() -> TriMesh {
    let steps = 16;
    let quarter = |k: usize| PI / 2.0 * k as f64 / steps as f64;
    let mut profile = vec![(0.0, 0.0)];
    for k in 0..=steps {
        let t = quarter(k);
        profile.push((0.035 + 0.04 * t.sin(), 0.065 * (1.0 - t.cos())));
    }
    for k in (0..=steps).rev() {
        let t = quarter(k);
        profile.push((0.031 + 0.04 * t.sin(), 0.004 + 0.061 * (1.0 - t.cos())));
    }
    profile.push((0.0, 0.004));
    lathe(&profile, 64, 0.005)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn size(mesh: &TriMesh) -> (Vec3, Vec3) {
        let first = mesh.vertices[0];
        mesh.vertices.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    }

    #[test]
    fn every_builtin_is_closed_outward_and_based_at_zero() {
        for (name, _) in BUILTINS {
            let mesh = builtin(name).unwrap();
            assert!(mesh.is_closed(), "{name} is not closed");
            let (volume, centroid) = mesh.volume_and_centroid();
            assert!(volume > 0.0, "{name} is not outward-oriented");
            let (lo, hi) = size(&mesh);
            assert!(lo.z.abs() < 1e-12, "{name} base at {}", lo.z);
            assert!(centroid.unwrap().z > 0.0 && centroid.unwrap().z < hi.z);
            assert!(
                (1000..20_000).contains(&mesh.vertices.len()),
                "{name}: {} vertices",
                mesh.vertices.len()
            );
        }
    }

    #[test]
    fn mug_has_the_stated_size_and_a_handle() {
        let mug = builtin("mug").unwrap();
        let (lo, hi) = size(&mug);
        assert!((hi.z - 0.10).abs() < 1e-9, "height {}", hi.z);
        assert!((hi.y - lo.y - 0.08).abs() < 1e-3, "across {}", hi.y - lo.y);
        // The handle reaches well past the 4 cm body radius on +x only.
        assert!(hi.x > 0.075 && (lo.x + 0.04).abs() < 1e-3, "x from {} to {}", lo.x, hi.x);
    }

    #[test]
    fn pot_has_a_long_handle() {
        let (lo, hi) = size(&builtin("pot").unwrap());
        assert!((lo.x + 0.09).abs() < 1e-3 && hi.x > 0.25, "x from {} to {}", lo.x, hi.x);
        assert!((hi.z - 0.11).abs() < 1e-9);
    }

    #[test]
    fn plate_and_bowl_sizes() {
        let (lo, hi) = size(&builtin("plate").unwrap());
        assert!((hi.x - lo.x - 0.26).abs() < 1e-3 && (hi.z - 0.023).abs() < 1e-9);
        let (lo, hi) = size(&builtin("bowl").unwrap());
        assert!((hi.x - lo.x - 0.15).abs() < 1e-3 && (hi.z - 0.065).abs() < 1e-9);
    }
}
