//! The order in which boxes are offered for grasping (method.md section 4).

use super::{BoxNode, Decomposition};
use crate::error::{Error, Result};
use crate::math::Vec3;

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
    /// Centre closest to a given point first (for example a camera, or the other hand).
    ClosestTo(Vec3),
}

/// Reorder `decomposition.leaves` by `order`. `up` is the object's up direction and `center`
/// its centre (used by `Outermost` and `Topmost`). Ties keep breadth-first order.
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
    decomposition.leaves.sort_by(|a, b| key(a).total_cmp(&key(b)).then(a.node_id.cmp(&b.node_id)));
}

/// The one box-selection rule (of `plan`, `decompose`, `render` and the Python package): order
/// the leaves by `order` (ties in breadth-first order), then, when `node_ids` are given, put
/// those leaves first in that order. Returns how many leading boxes are selected for grasping:
/// `node_ids.len()` when given, else `boxes`.
///
/// # Errors
/// As [`order_boxes_by_node_ids`].
pub fn select_boxes(
    decomposition: &mut Decomposition,
    order: BoxOrder,
    node_ids: Option<&[usize]>,
    boxes: usize,
    (center, up): (Vec3, Vec3),
) -> Result<usize> {
    order_boxes(decomposition, order, center, up);
    match node_ids {
        Some(ids) => {
            order_boxes_by_node_ids(decomposition, ids)?;
            Ok(ids.len())
        }
        None => Ok(boxes),
    }
}

/// Put the leaves with the given `node_ids` first, in the given order (a user's choice of
/// boxes); the other leaves follow in their current order.
///
/// # Errors
/// [`Error::Parameter`] when an id is not a leaf of the decomposition or is repeated.
pub fn order_boxes_by_node_ids(
    decomposition: &mut Decomposition,
    node_ids: &[usize],
) -> Result<()> {
    let leaf_ids: Vec<usize> = decomposition.leaves.iter().map(|l| l.node_id).collect();
    for (k, id) in node_ids.iter().enumerate() {
        if !leaf_ids.contains(id) {
            return Err(Error::Parameter {
                name: "order",
                message: format!(
                    "box {id} is not a leaf of the decomposition; its leaves are {leaf_ids:?}"
                ),
            });
        }
        if node_ids[..k].contains(id) {
            return Err(Error::Parameter {
                name: "order",
                message: format!("box {id} is listed twice"),
            });
        }
    }
    let rank =
        |node: &BoxNode| node_ids.iter().position(|&id| id == node.node_id).unwrap_or(usize::MAX);
    decomposition.leaves.sort_by_key(rank);
    Ok(())
}
