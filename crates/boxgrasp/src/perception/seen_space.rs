//! What the camera saw to be free: along each pixel's ray, the space in front of the depth it
//! measured. From one viewpoint that is exactly a depth image, so a voxel grid (needed to fuse
//! several views) would only add memory. An organised cloud gives the image directly, with its
//! pinhole intrinsics fitted to the points; an unorganised one is projected into a virtual
//! pinhole image of about one point per pixel.

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::math::{Pose, Vec3};
use crate::planning::{BoxQuery, SeenSpace};

/// A depth image and its pinhole camera: pixel `(u, v)` sees along `((u - cx)/fx, (v - cy)/fy,
/// 1)` in the camera's optical frame, up to depth (camera z) `depth[v * width + u]`.
#[derive(Clone, Debug)]
pub struct DepthImage {
    /// Image columns.
    pub width: usize,
    /// Image rows.
    pub height: usize,
    /// Focal length along u, pixels.
    pub fx: f64,
    /// Focal length along v, pixels.
    pub fy: f64,
    /// Principal point's u, pixels.
    pub cx: f64,
    /// Principal point's v, pixels.
    pub cy: f64,
    /// Camera z of the nearest return per pixel, metres; NaN where there was none.
    pub depth_m: Vec<f32>,
    /// The cloud's frame in the camera's optical frame (the inverse of `cloud_from_camera`).
    pub camera_from_cloud: Pose,
    /// The camera's centre in the cloud's frame (kept: every box query needs it).
    eye: Vec3,
    /// Depth a box may reach behind the measured surface and still count as seen (sensor
    /// noise), metres.
    pub margin_m: f64,
    /// Spacing of the points tested on each box face, metres.
    pub sample_spacing_m: f64,
}

/// The worst RMS reprojection error, pixels, for an organised cloud to be taken as a pinhole
/// image; above it the cloud is projected as an unorganised one.
const MAX_PINHOLE_RMS_PX: f64 = 0.5;

impl DepthImage {
    /// The depth image of an organised cloud (`points` in the cloud's frame, row-major,
    /// `width x height`), its intrinsics fitted by least squares to the finite points. `None`
    /// when the points do not fit a pinhole camera at the given pose (say, an organised cloud
    /// that was transformed or merged).
    pub fn from_organised(
        points: &[Vec3],
        (width, height): (usize, usize),
        cloud_from_camera: &Pose,
    ) -> Option<DepthImage> {
        let camera_from_cloud = cloud_from_camera.inverse();
        let in_camera: Vec<Vec3> =
            points.par_iter().map(|p| camera_from_cloud.transform_point(*p)).collect();
        // u = fx x/z + cx and v = fy y/z + cy: two independent line fits.
        let (mut su, mut sv) = (LineFit::default(), LineFit::default());
        for (i, p) in in_camera.iter().enumerate() {
            if p.is_finite() && p.z > 1e-6 {
                su.add(p.x / p.z, (i % width) as f64);
                sv.add(p.y / p.z, (i / width) as f64);
            }
        }
        let ((fx, cx), (fy, cy)) = (su.solve()?, sv.solve()?);
        let rms = (su.residual_sq(fx, cx) + sv.residual_sq(fy, cy)).sqrt();
        if !(fx > 0.0 && fy > 0.0 && rms <= MAX_PINHOLE_RMS_PX) {
            return None;
        }
        let depth_m = in_camera
            .iter()
            .map(|p| if p.is_finite() && p.z > 0.0 { p.z as f32 } else { f32::NAN })
            .collect();
        Some(DepthImage::new(width, height, [fx, fy, cx, cy], depth_m, camera_from_cloud))
    }

    /// A virtual pinhole image of an unorganised cloud seen from `cloud_from_camera`: the field
    /// of view the points cover, about one point per pixel, the nearest point per pixel.
    ///
    /// # Errors
    /// No point in front of the camera.
    pub fn from_unorganised(
        points: &[Vec3],
        cloud_from_camera: &Pose,
        scene: &str,
    ) -> Result<DepthImage> {
        let camera_from_cloud = cloud_from_camera.inverse();
        let in_front: Vec<Vec3> = points
            .iter()
            .map(|p| camera_from_cloud.transform_point(*p))
            .filter(|p| p.is_finite() && p.z > 1e-6)
            .collect();
        if in_front.is_empty() {
            return Err(Error::Scene {
                scene: scene.to_string(),
                message: "no point lies in front of the camera (z > 0 in its optical frame): \
                          check the camera pose"
                    .into(),
            });
        }
        let (lo, hi) = in_front.iter().fold(
            ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY)),
            |(lo, hi), p| {
                let (a, b) = (p.x / p.z, p.y / p.z);
                ((lo.0.min(a), lo.1.min(b)), (hi.0.max(a), hi.1.max(b)))
            },
        );
        let (span_x, span_y) = ((hi.0 - lo.0).max(1e-6), (hi.1 - lo.1).max(1e-6));
        // Square pixels, width x height about the point count.
        let focal = (in_front.len() as f64 / (span_x * span_y)).sqrt();
        let width = ((span_x * focal).ceil() as usize).clamp(1, 4096);
        let height = ((span_y * focal).ceil() as usize).clamp(1, 4096);
        let (fx, fy) =
            ((width as f64 - 1.0).max(1.0) / span_x, (height as f64 - 1.0).max(1.0) / span_y);
        let (cx, cy) = (-lo.0 * fx, -lo.1 * fy);
        let mut depth_m = vec![f32::NAN; width * height];
        for p in &in_front {
            let (u, v) =
                ((fx * p.x / p.z + cx).round() as usize, (fy * p.y / p.z + cy).round() as usize);
            let d = &mut depth_m[v.min(height - 1) * width + u.min(width - 1)];
            if d.is_nan() || *d > p.z as f32 {
                *d = p.z as f32;
            }
        }
        Ok(DepthImage::new(width, height, [fx, fy, cx, cy], depth_m, camera_from_cloud))
    }

    fn new(
        width: usize,
        height: usize,
        [fx, fy, cx, cy]: [f64; 4],
        depth_m: Vec<f32>,
        camera_from_cloud: Pose,
    ) -> DepthImage {
        let mut image = DepthImage {
            width,
            height,
            fx,
            fy,
            cx,
            cy,
            depth_m,
            camera_from_cloud,
            eye: camera_from_cloud.inverse().translation,
            margin_m: 0.01,
            sample_spacing_m: 0.01,
        };
        image.fill_holes();
        image
    }

    /// Every pixel takes the nearest depth within one pixel, and a pixel with no return the
    /// nearest within two (a separable min filter; NaN counts as no depth). Nearer is safer: it
    /// claims less free space. A flying pixel at an object's edge reads deeper than the object,
    /// and a projected sample can round onto the pixel beside the silhouette; the filter takes
    /// the object's depth for both. Isolated dropouts are no reason to call the space behind them
    /// unseen; larger holes stay unknown.
    fn fill_holes(&mut self) {
        let (w, h) = (self.width, self.height);
        let nearer = |a: f32, b: f32| if b < a || a.is_nan() { b } else { a };
        // Each row's nearest within one pixel and within two, in one sweep over the row padded
        // with no depth (shifted slices: no index checks, so the loop runs on vectors).
        let mut rows = vec![f32::NAN; w * h];
        let mut rows_wide = vec![f32::NAN; w * h];
        rows.par_chunks_mut(w).zip(rows_wide.par_chunks_mut(w)).enumerate().for_each_init(
            || vec![f32::NAN; w + 4],
            |padded, (v, (row, row_wide))| {
                padded[2..w + 2].copy_from_slice(&self.depth_m[v * w..(v + 1) * w]);
                let at = |shift: usize| &padded[shift..shift + w];
                let (far_left, left, centre, right, far_right) =
                    (at(0), at(1), at(2), at(3), at(4));
                for u in 0..w {
                    let narrow = nearer(nearer(left[u], centre[u]), right[u]);
                    row[u] = narrow;
                    row_wide[u] = nearer(nearer(narrow, far_left[u]), far_right[u]);
                }
            },
        );
        // Then down the columns: the nearest of the 3 x 3 around, and where that found nothing
        // (few pixels) the nearest of the 5 x 5.
        let mut eroded = vec![f32::NAN; w * h];
        eroded.par_chunks_mut(w).enumerate().for_each(|(v, line)| {
            for y in v.saturating_sub(1)..(v + 2).min(h) {
                for (o, r) in line.iter_mut().zip(&rows[y * w..(y + 1) * w]) {
                    *o = nearer(*o, *r);
                }
            }
            for (u, out) in line.iter_mut().enumerate().filter(|(_, o)| o.is_nan()) {
                for y in v.saturating_sub(2)..(v + 3).min(h) {
                    *out = nearer(*out, rows_wide[y * w + u]);
                }
            }
        });
        self.depth_m = eroded;
    }

    /// Whether the point (cloud frame) lies in seen free space: in view, and no deeper than the
    /// measured depth of its pixel plus the margin.
    pub fn sees(&self, p_in_cloud: Vec3) -> bool {
        self.sees_in_camera(self.camera_from_cloud.transform_point(p_in_cloud))
    }

    /// [`Self::sees`] for a point in the camera's optical frame. The pixel is the one whose
    /// centre is nearest: `u + 0.5` truncated, once it is known not to be negative (a cast,
    /// where `round` is a library call on baseline x86_64).
    fn sees_in_camera(&self, p: Vec3) -> bool {
        if p.z.is_nan() || p.z <= 1e-6 {
            return false;
        }
        let (u, v) = (self.fx * p.x / p.z + self.cx + 0.5, self.fy * p.y / p.z + self.cy + 0.5);
        if !(u >= 0.0 && v >= 0.0) {
            return false;
        }
        let (u, v) = (u as usize, v as usize);
        if u >= self.width || v >= self.height {
            return false;
        }
        p.z <= f64::from(self.depth_m[v * self.width + u]) + self.margin_m
    }
}

impl SeenSpace for DepthImage {
    /// Every ray through a convex box leaves it through a face turned away from the camera, at
    /// the ray's deepest point in the box: testing a grid on those faces tests the whole box.
    fn contains_box(&self, q: &BoxQuery) -> bool {
        let eye = self.eye;
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let normal = q.axes[axis] * sign;
                let face_center = q.center + normal * q.half_extents[axis];
                if normal.dot(face_center - eye) <= 0.0 {
                    continue; // faces the camera
                }
                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                let steps = |h: f64| ((2.0 * h / self.sample_spacing_m).ceil() as usize).max(1);
                let (ni, nj) = (steps(q.half_extents[i]), steps(q.half_extents[j]));
                // The face's grid in the camera's frame: one transform a face, not a point.
                let center = self.camera_from_cloud.transform_point(face_center);
                let half_i = self.camera_from_cloud.transform_vector(q.axes[i] * q.half_extents[i]);
                let half_j = self.camera_from_cloud.transform_vector(q.axes[j] * q.half_extents[j]);
                for a in 0..=ni {
                    let s = -1.0 + 2.0 * a as f64 / ni as f64;
                    let row = center + half_i * s;
                    for b in 0..=nj {
                        let t = -1.0 + 2.0 * b as f64 / nj as f64;
                        if !self.sees_in_camera(row + half_j * t) {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }
}

/// Least squares of `y = a x + b`.
#[derive(Default)]
struct LineFit {
    n: f64,
    sx: f64,
    sy: f64,
    sxx: f64,
    sxy: f64,
    syy: f64,
}

impl LineFit {
    fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.sx += x;
        self.sy += y;
        self.sxx += x * x;
        self.sxy += x * y;
        self.syy += y * y;
    }

    fn solve(&self) -> Option<(f64, f64)> {
        let det = self.n * self.sxx - self.sx * self.sx;
        if self.n < 3.0 || det.abs() < 1e-12 * self.n * self.n {
            return None;
        }
        let a = (self.n * self.sxy - self.sx * self.sy) / det;
        Some((a, (self.sy - a * self.sx) / self.n))
    }

    /// Mean squared residual of the fit `(a, b)`.
    fn residual_sq(&self, a: f64, b: f64) -> f64 {
        let sum = self.syy - 2.0 * a * self.sxy - 2.0 * b * self.sy
            + a * a * self.sxx
            + 2.0 * a * b * self.sx
            + b * b * self.n;
        (sum / self.n).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A camera at the origin looking along +z at a wall 1 m away, with a 10 cm cube 0.5 m away
    /// in the middle of the view.
    fn wall_with_cube() -> (Vec<Vec3>, (usize, usize)) {
        let (w, h, f) = (160, 120, 100.0);
        let mut points = Vec::new();
        for v in 0..h {
            for u in 0..w {
                let ray = Vec3::new((u as f64 - 79.5) / f, (v as f64 - 59.5) / f, 1.0);
                let cube = ray * 0.5;
                let z = if cube.x.abs() < 0.05 && cube.y.abs() < 0.05 { 0.5 } else { 1.0 };
                points.push(ray * z);
            }
        }
        points[5] = Vec3::NAN; // a dropout
        (points, (w, h))
    }

    #[test]
    fn free_space_in_front_and_unseen_space_behind_the_cube() {
        let (points, size) = wall_with_cube();
        let image = DepthImage::from_organised(&points, size, &Pose::IDENTITY).unwrap();
        assert!((image.fx - 100.0).abs() < 1e-9 && (image.cx - 79.5).abs() < 1e-9);
        let query =
            |center: Vec3| BoxQuery::new(center, [Vec3::X, Vec3::Y, Vec3::Z], Vec3::splat(0.02));
        assert!(image.contains_box(&query(Vec3::new(0.0, 0.0, 0.4))));
        assert!(!image.contains_box(&query(Vec3::new(0.0, 0.0, 0.7))));
        assert!(image.contains_box(&query(Vec3::new(0.2, 0.0, 0.7))));
        assert!(!image.contains_box(&query(Vec3::new(0.2, 0.0, 1.2))), "behind the wall");
        assert!(!image.contains_box(&query(Vec3::new(5.0, 0.0, 0.7))), "out of view");
        assert!(!image.contains_box(&query(Vec3::new(0.0, 0.0, -0.5))), "behind the camera");
    }

    #[test]
    fn the_same_space_from_the_points_alone() {
        let (points, _) = wall_with_cube();
        let image = DepthImage::from_unorganised(&points, &Pose::IDENTITY, "test").unwrap();
        let query =
            |center: Vec3| BoxQuery::new(center, [Vec3::X, Vec3::Y, Vec3::Z], Vec3::splat(0.02));
        assert!(image.contains_box(&query(Vec3::new(0.0, 0.0, 0.4))));
        assert!(!image.contains_box(&query(Vec3::new(0.0, 0.0, 0.7))));
        assert!(image.contains_box(&query(Vec3::new(0.2, 0.0, 0.7))));
    }

    #[test]
    fn holes_take_the_nearest_depth_of_the_3x3_else_the_5x5() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (w, h) = (23, 17);
        // Depths with dropouts, single and in blocks.
        let source: Vec<f32> = (0..w * h)
            .map(|i| {
                let (u, v) = (i % w, i / w);
                let block = (5..12).contains(&u) && (4..11).contains(&v);
                if block || rng.random_range(0.0..1.0) < 0.3 {
                    f32::NAN
                } else {
                    rng.random_range(0.5f32..2.0)
                }
            })
            .collect();
        let image = DepthImage::new(w, h, [1.0, 1.0, 0.0, 0.0], source.clone(), Pose::IDENTITY);
        let nearest = |u: usize, v: usize, r: usize| {
            let mut best = f32::NAN;
            for y in v.saturating_sub(r)..(v + r + 1).min(h) {
                for x in u.saturating_sub(r)..(u + r + 1).min(w) {
                    let d = source[y * w + x];
                    if d < best || best.is_nan() {
                        best = d;
                    }
                }
            }
            best
        };
        let mut holes_left = 0;
        for v in 0..h {
            for u in 0..w {
                let narrow = nearest(u, v, 1);
                let expected = if narrow.is_nan() { nearest(u, v, 2) } else { narrow };
                let got = image.depth_m[v * w + u];
                assert!(got == expected || (got.is_nan() && expected.is_nan()), "({u}, {v})");
                holes_left += usize::from(got.is_nan());
            }
        }
        // The block's middle stays unknown: holes wider than the window are not filled.
        assert!(holes_left > 0 && holes_left < 10, "{holes_left}");
    }

    #[test]
    fn a_cloud_that_is_not_a_pinhole_image_is_refused() {
        let (mut points, size) = wall_with_cube();
        points.reverse();
        points.swap(0, 5000);
        assert!(DepthImage::from_organised(&points, size, &Pose::IDENTITY).is_none());
    }
}
