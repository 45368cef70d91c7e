//! `--up auto`: the pose an object rests in on a table, from its convex hull (method.md
//! section 1).
//!
//! The hull's triangles are grouped into near-planar facets (scanned bases are rarely exactly
//! flat). The object can rest on a facet when its centre of mass projects inside it; it rests
//! most stably on the facet with the largest tipping angle `atan(d / h)`, the tilt needed to
//! topple it over the nearest facet edge, for a centre of mass at height `h` whose projection
//! lies `d` from that edge. A facet spanning a cavity (a cup's opening: the surface under the
//! centre of mass lies deep below the facet) counts only when no other facet holds the object,
//! so open containers stand on their base rather than on their rim.
//!
//! Two departures from the plain rule "lowest centre of mass among the facets that hold it",
//! both found on the PaCMan scans and the built-in mug: the lowest centre of mass lays a mug
//! on its side (resting on the handle and one line of the wall, 4.0 cm up against 5.1 cm on
//! its base) and flips bowls and plates onto their rims; and the hull's centroid, dragged by
//! a handle's share of the hull, put the pot's centre of mass 8 mm from the edge of its base.
//! The centre of mass is therefore the volume centroid of a closed mesh, the area centroid of
//! an open one (a scan of a thin-walled object), the mean of a cloud's points.

use std::collections::HashMap;

use crate::geometry::{convex_hull, hull_candidate_points};
use crate::input::TriMesh;
use crate::math::{Vec2, Vec3};

/// Facets: hull triangles whose normals are within this angle of the facet's first triangle.
const FACET_ANGLE_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Facets: and whose corners lie within this fraction of the object's size of its plane.
const FACET_PLANE_TOLERANCE: f64 = 1e-2;
/// Radius, relative to the object's size, of the column under the centre of mass searched for
/// the surface (see [`surface_depth`]).
const CENTRE_RADIUS: f64 = 0.03;
/// A facet spans a cavity (a container's opening) when the surface under the centre of mass
/// lies deeper than this fraction of the object's extent across the facet.
const CAVITY_FRACTION: f64 = 0.25;

/// The object's up direction and support plane.
#[derive(Clone, Debug, PartialEq)]
pub struct RestingPose {
    /// Unit vector away from the support.
    pub up: Vec3,
    /// Height of the support plane along `up` (the lowest point's height).
    pub support_height_m: f64,
    /// How the pose was found, for the user (for example a flat object's normal).
    pub note: Option<String>,
}

/// One planar facet of the hull.
struct Facet {
    /// Outward unit normal.
    normal: Vec3,
    /// Plane offset along `normal` (the outermost corner).
    offset: f64,
    triangles: Vec<usize>,
}

/// The resting pose of `points` (metres); `mesh` gives the centre of mass when it is closed,
/// else the hull's volume centroid is used.
///
/// # Errors
/// A message asking for `--up` when the points are not 3D and no plane normal can be decided.
pub fn resting_pose(points: &[Vec3], mesh: Option<&TriMesh>) -> Result<RestingPose, String> {
    if let Some(pose) = flat_pose(points)? {
        return Ok(pose);
    }
    let hull = joggled_hull(points)
        .ok_or("could not find the resting facet (no convex hull): pass --up x|y|z|-x|-y|-z")?;
    let centre_of_mass = centre_of_mass(points, mesh);
    let (lo, hi) = bounds(&hull.vertices);
    let size = (hi - lo).length();
    let facets = group_facets(&hull, FACET_PLANE_TOLERANCE * size);
    let edges = edge_triangles(&hull);
    // The steadiest facet (largest tipping angle) that does not span a cavity, else the
    // steadiest of all. The cavity test reads every point, so facets are tried steadiest first
    // and it stops at the first that passes.
    let mut candidates: Vec<(f64, &Facet)> = facets
        .iter()
        .filter_map(|facet| {
            let height = facet.offset - facet.normal.dot(centre_of_mass);
            let margin = edge_distance(&hull, facet, &edges, centre_of_mass, size);
            (!height.is_nan() && height > 0.0 && margin > 0.0)
                .then(|| (margin.atan2(height), facet))
        })
        .collect();
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let over_cavity = |facet: &Facet| {
        // The hull's vertices hold the extremes of the points: no pass over every point.
        let extent = facet.offset - min_height(&hull.vertices, facet.normal);
        let depth = surface_depth(points, facet, centre_of_mass, CENTRE_RADIUS * size);
        depth > CAVITY_FRACTION * extent
    };
    let normal = candidates
        .iter()
        .find(|(_, facet)| !over_cavity(facet))
        .or(candidates.first())
        .map(|(_, facet)| facet.normal)
        .ok_or("no hull facet can hold the object: pass --up")?;
    let up = -normal;
    Ok(RestingPose { up, support_height_m: min_height(points, up), note: None })
}

/// The centre of mass: the volume centroid of a closed mesh, the area centroid of an open one
/// (a scanned container is a thin shell; its hull's centroid sits far off, dragged by a
/// handle's share of the hull), the mean of a point cloud's points (an even scan of the
/// surface, so again the shell's centroid).
fn centre_of_mass(points: &[Vec3], mesh: Option<&TriMesh>) -> Vec3 {
    if let Some(mesh) = mesh {
        if mesh.is_closed()
            && let Some(centroid) = mesh.volume_and_centroid().1
        {
            return centroid;
        }
        if let Some(centroid) = mesh.area_centroid() {
            return centroid;
        }
    }
    let origin = points[0];
    origin + points.iter().map(|p| *p - origin).sum::<Vec3>() / points.len() as f64
}

/// How far below `facet`, along its inward normal, the object's surface is under the centre of
/// mass (the nearest point within `radius_m` of the vertical through it); infinite when no point
/// is there.
fn surface_depth(points: &[Vec3], facet: &Facet, centre_of_mass: Vec3, radius_m: f64) -> f64 {
    let n = facet.normal;
    points
        .iter()
        .filter(|p| (**p - centre_of_mass).reject_from_normalized(n).length() <= radius_m)
        .map(|p| facet.offset - n.dot(*p))
        .fold(f64::INFINITY, f64::min)
}

/// Columns per side of the grids that reduce a large cloud before its hull (see
/// [`joggled_hull`]).
const HULL_GRID_COLUMNS: usize = 64;
const REDUCED_ABOVE_POINTS: usize = 50_000;

/// Relative size of the joggle applied before the hull (see [`joggled_hull`]).
const JOGGLE: f64 = 1e-7;

/// The convex hull of the points after moving each by at most `JOGGLE` times the object's size
/// (seeded, so deterministic). Quickhull in parry3d 0.31 returns wrong hulls, with points up to
/// 30% of the object's size outside, on exactly degenerate inputs such as the rings of
/// coplanar, cocircular vertices of a lathed mesh seen in a rotated frame; a joggle (qhull's
/// `QJ` option) makes the input general and the hull correct to within the joggle.
///
/// A cloud of more than `REDUCED_ABOVE_POINTS` is first reduced to the extremes of grid
/// columns (parry's hull costs the cloud's size per hull vertex: 1.6 s on a million points).
fn joggled_hull(points: &[Vec3]) -> Option<TriMesh> {
    use rand::{RngExt, SeedableRng};
    let reduced;
    let points = if points.len() > REDUCED_ABOVE_POINTS {
        reduced = hull_candidate_points(points, HULL_GRID_COLUMNS);
        &reduced[..]
    } else {
        points
    };
    let (lo, hi) = bounds(points);
    let amplitude = JOGGLE * (hi - lo).length();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x6a6f_6767_6c65);
    let mut unit = || rng.random::<f64>() - 0.5;
    let joggled: Vec<Vec3> =
        points.iter().map(|p| *p + Vec3::new(unit(), unit(), unit()) * amplitude).collect();
    let hull = convex_hull(&joggled)?;
    Some(TriMesh { vertices: hull.vertices, triangles: hull.triangles })
}

/// Lowest `p . up` over the points.
pub(crate) fn min_height(points: &[Vec3], up: Vec3) -> f64 {
    points.iter().map(|p| p.dot(up)).fold(f64::INFINITY, f64::min)
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    let first = points[0];
    points.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Unit normal and area of a triangle.
fn normal_and_area(mesh: &TriMesh, t: [u32; 3]) -> (Vec3, f64) {
    let [a, b, c] = mesh.corners(t);
    let cross = (b - a).cross(c - a);
    let length = cross.length();
    if length > 0.0 { (cross / length, length * 0.5) } else { (Vec3::ZERO, 0.0) }
}

/// Triangles sharing each undirected edge.
fn edge_triangles(mesh: &TriMesh) -> HashMap<(u32, u32), Vec<usize>> {
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (index, &[a, b, c]) in mesh.triangles.iter().enumerate() {
        for (p, q) in [(a, b), (b, c), (c, a)] {
            edges.entry((p.min(q), p.max(q))).or_default().push(index);
        }
    }
    edges
}

/// Group hull triangles into planar facets by region growing from the largest triangle.
fn group_facets(hull: &TriMesh, plane_tolerance_m: f64) -> Vec<Facet> {
    let info: Vec<(Vec3, f64)> = hull.triangles.iter().map(|&t| normal_and_area(hull, t)).collect();
    let edges = edge_triangles(hull);
    let mut order: Vec<usize> = (0..hull.triangles.len()).collect();
    order.sort_by(|&a, &b| info[b].1.total_cmp(&info[a].1).then(a.cmp(&b)));
    let mut assigned = vec![false; hull.triangles.len()];
    let cos_tolerance = FACET_ANGLE_RAD.cos();
    let mut facets = Vec::new();
    for seed in order {
        if assigned[seed] || info[seed].1 == 0.0 {
            continue;
        }
        let seed_normal = info[seed].0;
        let seed_offset = seed_normal.dot(hull.vertices[hull.triangles[seed][0] as usize]);
        assigned[seed] = true;
        let mut members = vec![seed];
        let mut frontier = vec![seed];
        while let Some(t) = frontier.pop() {
            let [a, b, c] = hull.triangles[t];
            for (p, q) in [(a, b), (b, c), (c, a)] {
                for &n in &edges[&(p.min(q), p.max(q))] {
                    if assigned[n] || info[n].0.dot(seed_normal) < cos_tolerance {
                        continue;
                    }
                    let on_plane = hull
                        .corners(hull.triangles[n])
                        .iter()
                        .all(|v| (seed_normal.dot(*v) - seed_offset).abs() <= plane_tolerance_m);
                    if on_plane {
                        assigned[n] = true;
                        members.push(n);
                        frontier.push(n);
                    }
                }
            }
        }
        let weighted: Vec3 = members.iter().map(|&t| info[t].0 * info[t].1).sum();
        let normal = weighted.normalize_or(seed_normal);
        let offset = members
            .iter()
            .flat_map(|&t| hull.corners(hull.triangles[t]))
            .map(|v| normal.dot(v))
            .fold(f64::NEG_INFINITY, f64::max);
        facets.push(Facet { normal, offset, triangles: members });
    }
    facets
}

/// Distance from the centre of mass's projection to the nearest edge of `facet` (metres):
/// positive inside the facet, negative outside.
fn edge_distance(
    hull: &TriMesh,
    facet: &Facet,
    edges: &HashMap<(u32, u32), Vec<usize>>,
    centre_of_mass: Vec3,
    size: f64,
) -> f64 {
    let n = facet.normal;
    let e1 = n.any_orthonormal_vector();
    let e2 = n.cross(e1);
    let flat = |p: Vec3| Vec2::new((p - centre_of_mass).dot(e1), (p - centre_of_mass).dot(e2));
    // The centre of mass projects to the origin of these plane coordinates.
    let tolerance = 1e-9 * size;
    let mut inside = false;
    let mut distance = f64::INFINITY;
    let in_facet: std::collections::HashSet<usize> = facet.triangles.iter().copied().collect();
    for &t in &facet.triangles {
        let [a, b, c] = hull.triangles[t];
        let [pa, pb, pc] = [a, b, c].map(|i| flat(hull.vertices[i as usize]));
        inside |= contains_origin(pa, pb, pc, tolerance);
        for ((p, q), (fp, fq)) in [((a, b), (pa, pb)), ((b, c), (pb, pc)), ((c, a), (pc, pa))] {
            let boundary = edges[&(p.min(q), p.max(q))].iter().any(|o| !in_facet.contains(o));
            if boundary {
                distance = distance.min(distance_to_segment(fp, fq));
            }
        }
    }
    if inside { distance } else { -distance }
}

/// Whether the origin lies in triangle (a, b, c) of either orientation, up to `tolerance`.
fn contains_origin(a: Vec2, b: Vec2, c: Vec2, tolerance: f64) -> bool {
    let side = |p: Vec2, q: Vec2| {
        let edge = q - p;
        let length = edge.length();
        if length == 0.0 { 0.0 } else { edge.perp_dot(-p) / length }
    };
    let s = [side(a, b), side(b, c), side(c, a)];
    s.iter().all(|&v| v >= -tolerance) || s.iter().all(|&v| v <= tolerance)
}

/// Distance from the origin to the segment p-q.
fn distance_to_segment(p: Vec2, q: Vec2) -> f64 {
    let d = q - p;
    let t = if d.length_squared() > 0.0 { (-p).dot(d) / d.length_squared() } else { 0.0 };
    (p + d * t.clamp(0.0, 1.0)).length()
}

/// A flat object's up: its plane normal, the sign chosen so the largest component is positive;
/// `None` when the object is not flat.
fn flat_pose(points: &[Vec3]) -> Result<Option<RestingPose>, String> {
    let ask = "pass --up x|y|z|-x|-y|-z";
    let origin = points[0];
    let farthest = |score: &dyn Fn(Vec3) -> f64| {
        points.iter().copied().max_by(|a, b| score(*a).total_cmp(&score(*b))).unwrap_or(origin)
    };
    let a = farthest(&|p| (p - origin).length_squared());
    let axis = (a - origin).normalize_or_zero();
    let b = farthest(&|p| (p - origin).reject_from_normalized(axis).length_squared());
    let normal = (a - origin).cross(b - origin).normalize_or_zero();
    let (lo, hi) = bounds(points);
    let size = (hi - lo).length();
    let thickness = points.iter().map(|p| (p - origin).dot(normal).abs()).fold(0.0, f64::max);
    if normal == Vec3::ZERO {
        return Err(format!("the points lie on a line, no up direction can be found: {ask}"));
    }
    if thickness > 1e-9 * size {
        return Ok(None);
    }
    let largest = normal.abs().max_element();
    let up =
        if [normal.x, normal.y, normal.z].into_iter().find(|c| c.abs() == largest).unwrap_or(1.0)
            < 0.0
        {
            -normal
        } else {
            normal
        };
    Ok(Some(RestingPose {
        up,
        support_height_m: min_height(points, up),
        note: Some(format!(
            "the object is flat: up taken as its plane normal ({:.4}, {:.4}, {:.4}); {ask} to \
             choose the other side",
            up.x, up.y, up.z
        )),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::builtin;
    use crate::math::Quat;

    #[test]
    fn a_tilted_mug_stands_on_its_base() {
        let mug = builtin("mug").unwrap();
        let rotation = Quat::from_euler(glam::EulerRot::XYZ, 0.7, -1.9, 0.3);
        let moved = TriMesh {
            vertices: mug
                .vertices
                .iter()
                .map(|v| rotation * *v + Vec3::new(5.0, -3.0, 1.0))
                .collect(),
            triangles: mug.triangles.clone(),
        };
        let pose = resting_pose(&moved.vertices, Some(&moved)).unwrap();
        let expected = rotation * Vec3::Z;
        assert!(pose.up.dot(expected) > 0.9999, "up {:?}, expected {expected:?}", pose.up);
        let base = rotation * Vec3::ZERO + Vec3::new(5.0, -3.0, 1.0);
        assert!((pose.support_height_m - base.dot(pose.up)).abs() < 1e-6);
    }

    #[test]
    fn builtins_with_a_clear_base_rest_on_it() {
        for name in ["mug", "pot", "plate", "bowl"] {
            let mesh = builtin(name).unwrap();
            let pose = resting_pose(&mesh.vertices, Some(&mesh)).unwrap();
            assert!(pose.up.dot(Vec3::Z) > 0.9999, "{name}: up {:?}", pose.up);
            assert!(pose.support_height_m.abs() < 1e-6, "{name}: {}", pose.support_height_m);
        }
    }

    #[test]
    fn a_large_cloud_reduced_before_its_hull_rests_as_the_whole_one() {
        // 200k points of the built-in mug's surface, turned: past REDUCED_ABOVE_POINTS.
        let turn =
            crate::math::Quat::from_rotation_x(1.1) * crate::math::Quat::from_rotation_z(0.4);
        let options = crate::input::LoadOptions {
            sample_points: Some(200_000),
            up: crate::input::UpAxis::Given(Vec3::Z),
            ..Default::default()
        };
        let sampled = crate::input::load("builtin:mug", &options).unwrap().object.points;
        assert!(sampled.len() > REDUCED_ABOVE_POINTS);
        let turned: Vec<Vec3> = sampled.iter().map(|p| turn * *p).collect();
        let pose = resting_pose(&turned, None).unwrap();
        assert!(pose.up.dot(turn * Vec3::Z) > 0.999, "up {:?}", pose.up);
    }

    /// Regression: parry's quickhull left 3532 of the mug's vertices outside its "hull" in this
    /// frame; the joggled hull must hold every point.
    #[test]
    fn joggled_hull_of_a_rotated_mug_holds_every_point() {
        let mug = builtin("mug").unwrap();
        let rotation = Quat::from_euler(glam::EulerRot::XYZ, 0.7, -1.9, 0.0);
        let moved: Vec<Vec3> = mug.vertices.iter().map(|v| rotation * *v).collect();
        let hull = joggled_hull(&moved).unwrap();
        assert!(hull.is_closed());
        let outside = moved
            .iter()
            .filter(|p| {
                hull.triangles.iter().any(|&t| {
                    let [a, b, c] = hull.corners(t);
                    (b - a).cross(c - a).normalize().dot(**p - a) > 1e-6
                })
            })
            .count();
        assert_eq!(outside, 0);
    }

    #[test]
    fn flat_clouds_take_the_plane_normal() {
        let flat: Vec<Vec3> = (0..50)
            .map(|i| Vec3::new(i as f64 * 0.01, ((i * 7) % 13) as f64 * 0.01, -0.2))
            .collect();
        let pose = resting_pose(&flat, None).unwrap();
        assert_eq!(pose.up, Vec3::Z);
        assert!((pose.support_height_m + 0.2).abs() < 1e-12);
        assert!(pose.note.is_some());
    }
}
