//! Fit-and-split decomposition of an object into boxes (the paper's Algorithms 1 and 2), and the
//! orders in which its boxes are offered for grasping.

mod best_cut;
mod box_order;
mod fit_and_split;
mod params;

pub use best_cut::best_cut_cost_brute_force;
pub use box_order::{BoxOrder, order_boxes, order_boxes_by_node_ids, select_boxes};
pub use fit_and_split::{
    BoxNode, Decomposition, check_decomposition, decompose, decompose_with_search, fit_box,
};
pub use params::{CutCost, DecomposeParams, Fit, SplitCriterion};
