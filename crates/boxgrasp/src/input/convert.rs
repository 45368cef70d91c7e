//! The one place that turns a reader's records into a clean, metric [`Object`]: drop non-finite
//! points, check the object is usable, decide units, sample, and find the up direction.

use std::collections::HashSet;

use crate::error::{Error, Result};
use crate::input::resting_pose::{min_height, resting_pose};
use crate::input::units::choose_units;
use crate::input::{
    LoadOptions, Loaded, Object, ReadFrom, Records, TriMesh, Units, UpAxis, sample_surface,
};
use crate::math::Vec3;

/// Clean `records` read from `source` (a `read_from`) into an object.
///
/// # Errors
/// See [`crate::input::load`].
pub(crate) fn to_object(
    source: &str,
    records: Records,
    read_from: ReadFrom,
    options: &LoadOptions,
) -> Result<Loaded> {
    let fail = |message: String| Error::Object { object: source.to_string(), message };
    let mut warnings = Vec::new();

    // Readers check their indices; triangles made in memory are checked here.
    let total = records.positions.len();
    if let Some(t) = records.triangles.iter().find(|t| t.iter().any(|&i| i as usize >= total)) {
        let vertex = t.iter().copied().max().unwrap_or(0);
        return Err(fail(format!(
            "a triangle names vertex {vertex}, and the mesh has {total} vertices (indices start \
             at 0)"
        )));
    }

    // Finite points only; triangles touching a dropped point go with it.
    let mut new_index = vec![u32::MAX; total];
    let mut points = Vec::with_capacity(total);
    for (i, p) in records.positions.iter().enumerate() {
        if p.iter().all(|c| c.is_finite()) {
            new_index[i] = points.len() as u32;
            points.push(Vec3::from_array(*p));
        }
    }
    let dropped_non_finite = total - points.len();
    if points.is_empty() {
        return Err(fail(format!("no finite points: all {total} points are NaN or infinite")));
    }
    if dropped_non_finite > 0 {
        warnings.push(format!(
            "dropped {dropped_non_finite} of {total} points with NaN or infinite coordinates"
        ));
    }
    let mut triangles = Vec::with_capacity(records.triangles.len());
    let mut dropped_triangles = 0usize;
    for t in &records.triangles {
        let mapped = t.map(|i| new_index[i as usize]);
        let [a, b, c] = mapped;
        if mapped.contains(&u32::MAX) || a == b || b == c || a == c {
            dropped_triangles += 1;
        } else {
            triangles.push(mapped);
        }
    }
    if dropped_triangles > 0 {
        warnings.push(format!(
            "dropped {dropped_triangles} triangles with a repeated or non-finite corner"
        ));
    }
    check_spans_space(&points).map_err(fail)?;

    // Units.
    let (lo, hi) = bounds(&points);
    let extent = (hi - lo).max_element();
    let choice = choose_units(extent, options.units, records.units).map_err(fail)?;
    if choice.guessed {
        warnings.push(format!(
            "units not given: assumed {} (the object is {extent:.4} across; more than 3 means \
             millimetres); pass --units mm|m to choose",
            choice.units.name()
        ));
    }
    if choice.units == Units::Millimetres {
        // Dividing (not multiplying by 1e-3) keeps 73.1358337 mm as 0.0731358337 m exactly.
        for p in &mut points {
            *p /= 1000.0;
        }
    }
    let mesh = (!triangles.is_empty()).then(|| TriMesh { vertices: points.clone(), triangles });

    // Points: the vertices, or a surface sample.
    if let Some(count) = options.sample_points {
        let Some(mesh) = &mesh else {
            return Err(fail(
                "--sample needs a mesh with triangles, and this is a point cloud".to_string(),
            ));
        };
        if count < 4 {
            return Err(fail(format!("--sample {count}: ask for at least 4 points")));
        }
        if count as u64 > options.max_points {
            return Err(fail(format!(
                "--sample {count}: more than {} points, the limit (raise it with --max-points N)",
                options.max_points
            )));
        }
        points = sample_surface(mesh, count, options.seed);
        if points.is_empty() {
            return Err(fail("--sample: the mesh has no surface area".to_string()));
        }
    }

    // Up direction and support plane.
    let (up, support_height_m) = match options.up {
        UpAxis::Given(direction) => {
            let up = direction.normalize_or_zero();
            if !up.is_finite() || up == Vec3::ZERO {
                return Err(fail("the up direction must be a non-zero vector".to_string()));
            }
            (up, min_height(&points, up))
        }
        UpAxis::Auto => {
            let pose = resting_pose(&points, mesh.as_ref()).map_err(fail)?;
            if let Some(note) = pose.note {
                warnings.push(note);
            }
            (pose.up, pose.support_height_m)
        }
    };

    Ok(Loaded {
        object: Object { source: source.to_string(), points, mesh, up, support_height_m },
        units_assumed: choice.units,
        units_guessed: choice.guessed,
        dropped_non_finite,
        warnings,
        read_from,
    })
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    let first = points[0];
    points.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// At least 4 distinct points, not all on one line (coplanar is allowed: a flat box).
fn check_spans_space(points: &[Vec3]) -> std::result::Result<(), String> {
    let mut distinct = HashSet::new();
    for p in points {
        distinct.insert(p.to_array().map(f64::to_bits));
        if distinct.len() >= 4 {
            break;
        }
    }
    if distinct.len() < 4 {
        let n = distinct.len();
        let points = if n == 1 { "point" } else { "points" };
        return Err(format!("only {n} distinct {points}: an object needs at least 4"));
    }
    let origin = points[0];
    let far = points
        .iter()
        .copied()
        .max_by(|a, b| (*a - origin).length_squared().total_cmp(&(*b - origin).length_squared()))
        .unwrap_or(origin);
    let axis = (far - origin).normalize_or_zero();
    let size = (far - origin).length();
    let off_line = points
        .iter()
        .map(|p| (*p - origin).reject_from_normalized(axis).length())
        .fold(0.0, f64::max);
    if off_line <= 1e-9 * size {
        return Err(format!(
            "all {} points lie on one line: not an object boxgrasp can grasp",
            points.len()
        ));
    }
    Ok(())
}
