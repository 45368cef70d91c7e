//! 3D quickhull (C. B. Barber, D. P. Dobkin and H. Huhdanpaa, "The quickhull algorithm for
//! convex hulls", 1996; the horizon walk of J. E. Lloyd's QuickHull3D) for the min-volume fit,
//! which builds thousands of hulls: conflict lists are linked through one array, each point
//! goes to the first new facet that sees it, and nothing is allocated per added vertex. Any
//! sign of trouble (a flat input, a horizon that is not one loop, a sliver facet, an edge that
//! is not convex at the end) gives `None`, and the caller falls back to parry's hull.

use crate::math::{Real, Vec3};

/// A point is outside a facet when it is farther than this above its plane (the points are
/// normalised to a unit box first).
const OUTSIDE: Real = 1e-9;
/// The finished hull may be concave by this much at an edge (unit box) and still count as
/// convex. A point within [`OUTSIDE`] of a large facet, taken as not seeing it, leaves an edge
/// concave by that distance times how much farther the facet reaches than the point: beside
/// exactly flat faces of many points (CAD exports, the built-ins) 1e-8 to 2e-5. A broken
/// construction (a flipped facet) is off by the facet's own size; this is 10 um on a 10 cm object,
/// and the min-volume fit grows its box to every input point anyway.
const CONCAVE: Real = 1e-4;
/// A new facet whose doubled area is below this is a sliver: give up.
const SLIVER: Real = 1e-14;
const NONE: u32 = u32::MAX;

struct Facet {
    vertices: [u32; 3],
    /// The facet across edge `k` (from `vertices[k]` to `vertices[k + 1]`).
    neighbours: [u32; 3],
    normal: Vec3,
    offset: Real,
    /// First point of its conflict list (points outside it), and the farthest of them.
    first_outside: u32,
    farthest: u32,
    farthest_distance: Real,
    alive: bool,
    /// The last added vertex that saw this facet (marks the visible set).
    seen_by: u32,
}

impl Facet {
    fn distance(&self, p: Vec3) -> Real {
        self.normal.dot(p) - self.offset
    }
}

/// The convex hull of `points` (normalised to about a unit box, at least 4 of them): vertex
/// indices into `points` and outward (counter-clockwise) triangles over those indices, or `None`
/// when the input is flat or the construction met a numerical doubt.
pub(crate) fn quickhull(points: &[Vec3]) -> Option<(Vec<u32>, Vec<[u32; 3]>)> {
    let simplex = initial_simplex(points)?;
    let mut facets: Vec<Facet> = Vec::with_capacity(64);
    let [a, b, c, d] = simplex;
    for (vertices, neighbours) in [
        ([a, b, c], [3, 2, 1]),
        ([a, c, d], [0, 2, 3]),
        ([a, d, b], [1, 2, 0]),
        ([b, d, c], [2, 1, 0]),
    ] {
        facets.push(new_facet(points, vertices, neighbours)?);
    }
    // Fix the neighbours of the tetrahedron: facet f's edge k borders the facet holding the
    // reversed edge.
    for f in 0..4 {
        for k in 0..3 {
            let (u, v) = (facets[f].vertices[k], facets[f].vertices[(k + 1) % 3]);
            facets[f].neighbours[k] = (0..4)
                .find(|&g| g != f && (0..3).any(|j| edge(&facets[g], j) == (v, u)))
                .map(|g| g as u32)?;
        }
    }
    let mut next_outside = vec![NONE; points.len()];
    for (i, &p) in points.iter().enumerate() {
        if simplex.contains(&(i as u32)) {
            continue;
        }
        let seen = (0..4).map(|f| (f, facets[f].distance(p))).find(|&(_, h)| h > OUTSIDE);
        if let Some((f, height)) = seen {
            add_outside(&mut facets[f], &mut next_outside, i as u32, height);
        }
    }
    let mut visible: Vec<u32> = Vec::new();
    let mut horizon: Vec<(u32, u32, u32)> = Vec::new();
    let mut loop_starts: Vec<u32> = Vec::new();
    let mut created: Vec<u32> = Vec::new();
    let mut f = 0;
    while f < facets.len() {
        if !facets[f].alive || facets[f].first_outside == NONE {
            f += 1;
            continue;
        }
        let eye = facets[f].farthest;
        let eye_point = points[eye as usize];
        // The horizon must be one simple loop. Where the eye is within `OUTSIDE` of a facet
        // among those it sees (exactly flat faces), that facet can make a hole or a pinch in
        // the seen region: then the facets it is nearly level with are taken as seen too, the
        // dent that leaves bounded by `CONCAVE` at the end.
        let mut simple = false;
        for (attempt, sees) in [OUTSIDE, -OUTSIDE, -1e-7, -1e-6].into_iter().enumerate() {
            // A retry walks again from the same eye: forget what the last walk marked.
            if attempt > 0 {
                for &g in &visible {
                    facets[g as usize].seen_by = NONE;
                }
            }
            find_horizon(&mut facets, f as u32, eye, eye_point, sees, &mut visible, &mut horizon)?;
            if is_simple_loop(&horizon, &mut loop_starts) {
                simple = true;
                break;
            }
        }
        if !simple {
            return None;
        }
        // The cone of new facets over the horizon, each joined to its outer facet and to its
        // neighbours in the loop.
        created.clear();
        let first_new = facets.len() as u32;
        let count = horizon.len() as u32;
        for (i, &(u, v, outer)) in horizon.iter().enumerate() {
            let i = i as u32;
            let previous = first_new + (i + count - 1) % count;
            let next = first_new + (i + 1) % count;
            let facet = new_facet(points, [u, v, eye], [outer, next, previous])?;
            let back = (0..3).find(|&j| edge(&facets[outer as usize], j) == (v, u))?;
            facets[outer as usize].neighbours[back] = first_new + i;
            facets.push(facet);
            created.push(first_new + i);
        }
        // Hand the conflict points of the removed facets to the first new facet that sees them.
        for &g in &visible {
            let g = g as usize;
            facets[g].alive = false;
            let mut p = facets[g].first_outside;
            facets[g].first_outside = NONE;
            while p != NONE {
                let following = next_outside[p as usize];
                if p != eye {
                    let point = points[p as usize];
                    let seen = created
                        .iter()
                        .map(|&h| (h as usize, facets[h as usize].distance(point)))
                        .find(|&(_, height)| height > OUTSIDE);
                    if let Some((h, height)) = seen {
                        add_outside(&mut facets[h], &mut next_outside, p, height);
                    }
                }
                p = following;
            }
        }
        f += 1;
    }
    let triangles: Vec<[u32; 3]> = facets.iter().filter(|f| f.alive).map(|f| f.vertices).collect();
    // Every edge convex: the far vertex of each neighbour lies on or below the facet's plane.
    for facet in facets.iter().filter(|f| f.alive) {
        for &g in &facet.neighbours {
            let other = &facets[g as usize];
            if !other.alive {
                return None;
            }
            let far = other.vertices.iter().find(|v| !facet.vertices.contains(v))?;
            if facet.distance(points[*far as usize]) > CONCAVE {
                return None;
            }
        }
    }
    let mut used: Vec<u32> = triangles.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    let mut new_index = vec![NONE; points.len()];
    for (k, &v) in used.iter().enumerate() {
        new_index[v as usize] = k as u32;
    }
    let triangles = triangles.into_iter().map(|t| t.map(|v| new_index[v as usize])).collect();
    Some((used, triangles))
}

/// Whether the horizon is one simple loop: each edge starts where the previous one ended, and
/// no vertex is passed twice.
fn is_simple_loop(horizon: &[(u32, u32, u32)], starts: &mut Vec<u32>) -> bool {
    let closes = horizon.len() >= 3
        && (0..horizon.len()).all(|i| horizon[i].1 == horizon[(i + 1) % horizon.len()].0);
    starts.clear();
    starts.extend(horizon.iter().map(|h| h.0));
    starts.sort_unstable();
    starts.dedup();
    closes && starts.len() == horizon.len()
}

/// The edge `k` of a facet, as (from, to).
fn edge(facet: &Facet, k: usize) -> (u32, u32) {
    (facet.vertices[k], facet.vertices[(k + 1) % 3])
}

fn new_facet(points: &[Vec3], vertices: [u32; 3], neighbours: [u32; 3]) -> Option<Facet> {
    let [a, b, c] = vertices.map(|v| points[v as usize]);
    let cross = (b - a).cross(c - a);
    let length = cross.length();
    if length.is_nan() || length <= SLIVER {
        return None;
    }
    let normal = cross / length;
    Some(Facet {
        vertices,
        neighbours,
        normal,
        offset: normal.dot(a),
        first_outside: NONE,
        farthest: NONE,
        farthest_distance: 0.0,
        alive: true,
        seen_by: NONE,
    })
}

/// Put point `p`, `distance` above `facet`, on the facet's conflict list.
fn add_outside(facet: &mut Facet, next_outside: &mut [u32], p: u32, distance: Real) {
    next_outside[p as usize] = facet.first_outside;
    facet.first_outside = p;
    if facet.farthest == NONE || distance > facet.farthest_distance {
        facet.farthest = p;
        facet.farthest_distance = distance;
    }
}

/// The facets `eye` sees (it is more than `sees` above them), starting from `start` (which it
/// sees), and the horizon: the edges between a seen and an unseen facet, in order around the
/// seen region, each with its unseen facet. A depth-first walk that turns the same way at every
/// facet (Lloyd's).
fn find_horizon(
    facets: &mut [Facet],
    start: u32,
    eye: u32,
    eye_point: Vec3,
    sees: Real,
    visible: &mut Vec<u32>,
    horizon: &mut Vec<(u32, u32, u32)>,
) -> Option<()> {
    visible.clear();
    horizon.clear();
    facets[start as usize].seen_by = eye;
    visible.push(start);
    // (facet, next edge to look across, edges left to look across).
    let mut walk: Vec<(u32, usize, usize)> = vec![(start, 0, 3)];
    while let Some(&mut (f, ref mut k, ref mut left)) = walk.last_mut() {
        if *left == 0 {
            walk.pop();
            continue;
        }
        let edge_index = *k;
        *k = (*k + 1) % 3;
        *left -= 1;
        let g = facets[f as usize].neighbours[edge_index];
        let neighbour = &facets[g as usize];
        if !neighbour.alive {
            return None;
        }
        if neighbour.seen_by == eye {
            continue;
        }
        if neighbour.distance(eye_point) > sees {
            facets[g as usize].seen_by = eye;
            visible.push(g);
            // Enter g across the edge it shares with f, then look across its other two edges.
            let entry = (0..3).find(|&j| facets[g as usize].neighbours[j] == f)?;
            walk.push((g, (entry + 1) % 3, 2));
        } else {
            let (u, v) = edge(&facets[f as usize], edge_index);
            horizon.push((u, v, g));
        }
    }
    Some(())
}

/// Four points spanning a tetrahedron, oriented so the fourth is below the first three's
/// counter-clockwise facet: the extremes along the axes, the farthest from their line, the
/// farthest from that plane. `None` for (nearly) flat input.
fn initial_simplex(points: &[Vec3]) -> Option<[u32; 4]> {
    let mut extremes = [0usize; 6];
    for (i, p) in points.iter().enumerate() {
        for axis in 0..3 {
            if p[axis] < points[extremes[2 * axis]][axis] {
                extremes[2 * axis] = i;
            }
            if p[axis] > points[extremes[2 * axis + 1]][axis] {
                extremes[2 * axis + 1] = i;
            }
        }
    }
    let (mut a, mut b, mut best) = (0, 0, 0.0);
    for i in 0..6 {
        for j in i + 1..6 {
            let d = points[extremes[i]].distance_squared(points[extremes[j]]);
            if d > best {
                (a, b, best) = (extremes[i], extremes[j], d);
            }
        }
    }
    if best.is_nan() || best <= 1e-18 {
        return None;
    }
    let (pa, pb) = (points[a], points[b]);
    let line = (pb - pa).normalize();
    let (c, off_line) = points
        .iter()
        .enumerate()
        .map(|(i, p)| (i, (*p - pa).reject_from_normalized(line).length_squared()))
        .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    if off_line.is_nan() || off_line <= 1e-18 {
        return None;
    }
    let normal = (pb - pa).cross(points[c] - pa).normalize();
    let (d, height) = points
        .iter()
        .enumerate()
        .map(|(i, p)| (i, (*p - pa).dot(normal)))
        .fold((0, 0.0), |best: (usize, Real), x| if x.1.abs() > best.1.abs() { x } else { best });
    if height.is_nan() || height.abs() <= 1e-9 {
        return None;
    }
    let [a, b, c, d] = [a, b, c, d].map(|i| i as u32);
    // The fourth point must be below facet (a, b, c).
    Some(if height > 0.0 { [a, c, b, d] } else { [a, b, c, d] })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The volume a closed, outward triangulation encloses.
    fn volume(vertices: &[Vec3], triangles: &[[u32; 3]]) -> f64 {
        triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// A pot's points as CAD gives them: a base disk exactly on one plane, a wall, a solid
    /// handle. With the concavity allowed at 1e-8 the construction gave up on it (edges beside
    /// the base concave by 1e-8 to 5e-8) and parry's hull, the fallback, held 7x the cloud's
    /// memory on a 300k-point pot.
    #[test]
    fn hull_of_an_exactly_flat_base() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut points = Vec::new();
        for _ in 0..20_000 {
            let angle: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let (r, z) = if rng.random_bool(0.7) {
                (0.1, rng.random_range(0.0..0.12))
            } else {
                (0.1 * rng.random::<f64>().sqrt(), 0.0)
            };
            points.push(Vec3::new(r * angle.cos(), r * angle.sin(), z));
        }
        for _ in 0..4000 {
            let (x, y, z) = (
                rng.random_range(0.1..0.26),
                rng.random_range(-0.0125..0.0125),
                rng.random_range(0.05..0.07),
            );
            points.push(Vec3::new(x, y, z));
        }
        let points: Vec<Vec3> =
            points.iter().map(|p| (*p - Vec3::new(0.08, 0.0, 0.06)) / 0.36).collect();
        let (indices, triangles) = quickhull(&points).expect("a hull");
        let vertices: Vec<Vec3> = indices.iter().map(|&i| points[i as usize]).collect();
        let (parry_vertices, parry_triangles) =
            parry3d_f64::transformation::try_convex_hull(&points).unwrap();
        let expected = volume(&parry_vertices, &parry_triangles);
        let found = volume(&vertices, &triangles);
        assert!((found - expected).abs() <= 1e-6 * expected, "{found} against parry's {expected}");
        for t in &triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let normal = (b - a).cross(c - a).normalize_or_zero();
            assert!(points.iter().all(|p| normal.dot(*p - a) <= CONCAVE), "a point outside");
        }
    }

    #[test]
    fn cube_with_inner_points() {
        let mut points = Vec::new();
        for i in 0..=4 {
            for j in 0..=4 {
                for k in 0..=4 {
                    points.push(Vec3::new(i as f64, j as f64, k as f64) * 0.25 - Vec3::splat(0.5));
                }
            }
        }
        // Grid points on the faces are coplanar: either a hull or a clean refusal.
        if let Some((vertices, triangles)) = quickhull(&points) {
            assert!(vertices.len() >= 8);
            let volume: f64 = triangles
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|i| points[vertices[i as usize] as usize]);
                    a.dot(b.cross(c)) / 6.0
                })
                .sum();
            assert!((volume - 1.0).abs() < 1e-9, "{volume}");
        }
    }

    #[test]
    fn sphere_points_are_all_vertices() {
        let n = 500;
        let points: Vec<Vec3> = (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let phi = i as f64 * 2.399963229728653;
                Vec3::new(r * phi.cos(), r * phi.sin(), z) * 0.5
            })
            .collect();
        let (vertices, triangles) = quickhull(&points).expect("a sphere sample has a hull");
        assert_eq!(vertices.len(), n);
        assert_eq!(triangles.len(), 2 * n - 4);
    }

    #[test]
    fn same_volume_as_parry_on_random_and_gridded_clouds() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for case in 0..60 {
            let n = 4 + case * 37;
            let points: Vec<Vec3> = (0..n)
                .map(|_| {
                    let p = Vec3::new(rng.random(), rng.random(), rng.random()) - Vec3::splat(0.5);
                    // Every third cloud on a coarse grid: many coplanar and repeated points.
                    if case % 3 == 0 { (p * 4.0).round() / 8.0 } else { p }
                })
                .collect();
            let Ok((parry_vertices, parry_triangles)) =
                parry3d_f64::transformation::try_convex_hull(&points)
            else {
                continue;
            };
            let expected = volume(&parry_vertices, &parry_triangles);
            if let Some((indices, triangles)) = quickhull(&points) {
                let vertices: Vec<Vec3> = indices.iter().map(|&i| points[i as usize]).collect();
                let found = volume(&vertices, &triangles);
                assert!((found - expected).abs() <= 1e-9 * expected.abs().max(1e-9), "{case}");
                // Every point inside or on every facet.
                for t in &triangles {
                    let [a, b, c] = t.map(|i| vertices[i as usize]);
                    let normal = (b - a).cross(c - a).normalize();
                    assert!(points.iter().all(|p| normal.dot(*p - a) <= 1e-8), "{case}");
                }
            }
        }
    }

    mod shared_data {
        include!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/shared_data.rs"));
    }

    /// quickhull must build the hull of every scan itself: a fallback to parry would pass the
    /// hull tests while quickhull did nothing.
    #[test]
    fn quickhull_builds_the_hull_of_every_pacman_scan_without_the_fallback() {
        let Some(dir) = shared_data::shared_data("pacman/laser") else { return };
        let scans = shared_data::ply_files_under(&dir);
        assert_eq!(scans.len(), 29);
        let options = crate::input::LoadOptions {
            units: Some(crate::input::Units::Millimetres),
            up: crate::input::UpAxis::Given(Vec3::Z),
            ..Default::default()
        };
        let mut failed = Vec::new();
        for path in &scans {
            let points =
                crate::input::load(path.to_str().unwrap(), &options).unwrap().object.points;
            let (lo, hi) =
                points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
            let scale = (hi - lo).max_element();
            let normalised: Vec<Vec3> =
                points.iter().map(|p| (*p - (lo + hi) * 0.5) / scale).collect();
            if quickhull(&normalised).is_none() {
                failed.push(path.file_name().unwrap().to_string_lossy().into_owned());
            }
        }
        assert!(
            failed.is_empty(),
            "quickhull fell back on {} of {} scans: {failed:?}",
            failed.len(),
            scans.len()
        );
    }

    #[test]
    fn flat_points_have_no_hull() {
        let flat: Vec<Vec3> =
            (0..20).map(|i| Vec3::new(i as f64 * 0.05, (i % 3) as f64 * 0.1, 0.0)).collect();
        assert!(quickhull(&flat).is_none());
    }
}
