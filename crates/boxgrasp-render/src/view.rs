//! The standard orthographic views and their projection onto the picture plane.

use boxgrasp::math::Vec3;

/// A view direction. Up (the object's `up`) stays vertical in every view but `Top`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Looking along +y at the x-z plane (z up).
    Front,
    /// Looking along -x at the y-z plane (z up).
    Side,
    /// Looking down along -z at the x-y plane (y up the page).
    Top,
    /// Looking from (+x, -y, +z) towards the centre.
    Iso,
}

impl View {
    /// The three standard views of a full figure.
    pub const STANDARD: [View; 3] = [View::Front, View::Side, View::Top];

    /// The view's name in panel titles (`front view`) and the CLI's `--view`.
    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
            View::Iso => "iso",
        }
    }

    /// The orthographic projection of this view for an object whose up direction is `up`.
    pub fn projection(self, up: Vec3) -> Projection {
        let up = if up.is_finite() && up.length() > 0.5 { up.normalize() } else { Vec3::Z };
        // Object-frame "x" and "y" as seen with `up` vertical (for up = z: exactly x and y).
        let x =
            orthogonal(Vec3::X, up).unwrap_or_else(|| orthogonal(Vec3::Y, up).unwrap_or(Vec3::X));
        let y = up.cross(x);
        let (look, screen_up) = match self {
            View::Front => (y, up),
            View::Side => (-x, up),
            View::Top => (-up, y),
            View::Iso => ((-x + y - up).normalize(), up),
        };
        let right = look.cross(screen_up).normalize();
        let screen_up = right.cross(look);
        Projection {
            right,
            screen_up,
            toward_viewer: -look,
            right_name: axis_name(right),
            up_name: axis_name(screen_up),
        }
    }
}

/// Picture-plane axes of a view: `u = p . right` (to the right), `v = p . screen_up` (up the
/// page), and depth `p . toward_viewer` (larger = nearer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Unit object-frame direction drawn to the right.
    pub right: Vec3,
    /// Unit object-frame direction drawn up the page.
    pub screen_up: Vec3,
    /// Unit object-frame direction out of the page, towards the viewer.
    pub toward_viewer: Vec3,
    /// The object axis the horizontal picture axis shows (`x`, `-y`, ...), or `""` when oblique.
    pub right_name: &'static str,
    /// The same for the vertical picture axis.
    pub up_name: &'static str,
}

impl Projection {
    /// Picture-plane coordinates `(u, v)` of `p`, in the same unit as `p`.
    pub fn project(&self, p: Vec3) -> (f64, f64) {
        (p.dot(self.right), p.dot(self.screen_up))
    }

    /// How near `p` is to the viewer (larger = nearer), in `p`'s unit: draw far to near.
    pub fn depth(&self, p: Vec3) -> f64 {
        p.dot(self.toward_viewer)
    }
}

/// `v` made orthogonal to the unit vector `n` and normalised; `None` when nearly parallel.
fn orthogonal(v: Vec3, n: Vec3) -> Option<Vec3> {
    let w = v - n * v.dot(n);
    (w.length() > 0.3).then(|| w.normalize())
}

/// The object-frame axis `v` lies along, as `x`, `-y`..., or `""` when oblique.
fn axis_name(v: Vec3) -> &'static str {
    const NAMES: [(&str, &str); 3] = [("x", "-x"), ("y", "-y"), ("z", "-z")];
    for (axis, (plus, minus)) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().zip(NAMES) {
        let c = v.dot(axis);
        if c > 0.999 {
            return plus;
        }
        if c < -0.999 {
            return minus;
        }
    }
    ""
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_views_of_a_z_up_object_show_the_named_axes() {
        let front = View::Front.projection(Vec3::Z);
        assert_eq!((front.right_name, front.up_name), ("x", "z"));
        let side = View::Side.projection(Vec3::Z);
        assert_eq!((side.right_name, side.up_name), ("y", "z"));
        let top = View::Top.projection(Vec3::Z);
        assert_eq!((top.right_name, top.up_name), ("x", "y"));
        assert!(top.toward_viewer.dot(Vec3::Z) > 0.999);
        let iso = View::Iso.projection(Vec3::Z);
        assert_eq!(iso.right_name, "");
        // Right-handed picture frame in every view: right x up = toward the viewer.
        for view in [View::Front, View::Side, View::Top, View::Iso] {
            let p = view.projection(Vec3::Z);
            assert!((p.right.cross(p.screen_up) - p.toward_viewer).length() < 1e-12);
        }
    }

    #[test]
    fn a_y_up_object_keeps_y_vertical() {
        let front = View::Front.projection(Vec3::Y);
        assert!(front.screen_up.dot(Vec3::Y) > 0.999);
        assert_eq!(front.up_name, "y");
    }

    #[test]
    fn a_degenerate_up_falls_back_to_z() {
        let front = View::Front.projection(Vec3::new(f64::NAN, 0.0, 0.0));
        assert!(front.screen_up.dot(Vec3::Z) > 0.999);
    }
}
