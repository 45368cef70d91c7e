//! Fit-and-split decomposition of an object into boxes (the paper's Algorithms 1 and 2), and the
//! orders in which its boxes are offered for grasping.

use crate::error::Result;
use crate::geometry::OrientedBox;
use crate::math::Vec3;

/// Which box fit every node of the decomposition uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fit {
    /// Principal axes (the paper's fit).
    Pca,
    /// The tightest box found fast (convex hull + rotating calipers); default for planning.
    #[default]
    MinVolume,
}

/// When a split is accepted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// `(V1 + V2) / V < t`: the paper's text.
    #[default]
    Volume,
    /// `best cut cost < t * face area`: the authors' code (their Table I runs).
    Area,
}

/// Which box comes first.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoxOrder {
    /// Farthest centre from the object centre first (the paper).
    #[default]
    Outermost,
    /// Largest volume first.
    Largest,
    /// Highest centre along the object's up direction first.
    Topmost,
    /// Centre closest to a given point first.
    ClosestTo(Vec3),
}

/// Parameters of [`decompose`].
#[derive(Clone, Debug, PartialEq)]
pub struct DecomposeParams {
    pub fit: Fit,
    pub criterion: Criterion,
    /// Threshold `t` in (0, 1].
    pub threshold: f64,
    /// A split is refused when a side would hold fewer points than this.
    pub min_points: usize,
    /// A split is refused when a child box would be smaller than this, m^3.
    pub min_volume_m3: f64,
    /// Optional maximum depth of the tree (root = 0).
    pub max_depth: Option<u32>,
}

impl Default for DecomposeParams {
    fn default() -> Self {
        Self {
            fit: Fit::MinVolume,
            criterion: Criterion::Volume,
            threshold: 0.9,
            min_points: 3,
            min_volume_m3: 1e-5,
            max_depth: None,
        }
    }
}

/// One leaf box of a decomposition.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxNode {
    /// Index of the node in breadth-first order of the whole tree (root = 0).
    pub node_id: usize,
    /// The parent's `node_id` (`None` for the root).
    pub parent: Option<usize>,
    pub depth: u32,
    pub oriented_box: OrientedBox,
    /// Indices into the object's points held by this leaf.
    pub point_indices: Vec<u32>,
}

/// The leaves of a decomposition, in the requested order.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    /// The root box of all points.
    pub root: OrientedBox,
    /// Leaves in the chosen order; they partition the input points.
    pub leaves: Vec<BoxNode>,
}

/// Decompose `points` into boxes.
///
/// PLACEHOLDER (issue 3 replaces the body): a single axis-aligned box holding every point.
///
/// # Errors
/// Fewer than one point, or invalid parameters.
pub fn decompose(points: &[Vec3], _params: &DecomposeParams) -> Result<Decomposition> {
    let root = OrientedBox::axis_aligned(points).ok_or(crate::Error::Parameter {
        name: "points",
        message: "no points to decompose".into(),
    })?;
    Ok(Decomposition {
        root,
        leaves: vec![BoxNode {
            node_id: 0,
            parent: None,
            depth: 0,
            oriented_box: root,
            point_indices: (0..points.len() as u32).collect(),
        }],
    })
}

/// Reorder `decomposition.leaves` by `order`. `up` is the object's up direction and `center`
/// its centre (used by `Outermost` and `Topmost`).
pub fn order_boxes(decomposition: &mut Decomposition, order: BoxOrder, center: Vec3, up: Vec3) {
    let key = |node: &BoxNode| -> f64 {
        let c = node.oriented_box.center();
        match order {
            BoxOrder::Outermost => -(c - center).length(),
            BoxOrder::Largest => -node.oriented_box.volume(),
            BoxOrder::Topmost => -c.dot(up),
            BoxOrder::ClosestTo(p) => (c - p).length(),
        }
    };
    // Stable: ties keep breadth-first order.
    decomposition.leaves.sort_by(|a, b| key(a).total_cmp(&key(b)));
}
