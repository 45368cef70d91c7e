//! The boxes file of `boxgrasp decompose --json`.

use serde::{Deserialize, Serialize};

use super::{BoxRecord, ObjectRecord, OutputFile};
use crate::decomposition::{BoxNode, DecomposeParams, Decomposition, Fit, SplitCriterion};
use crate::input::Object;

/// The whole output of `boxgrasp decompose --json`: the root box and the leaves in order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DecomposeFile {
    /// The layout's version, [`DecomposeFile::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 1)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The object decomposed.
    pub object: ObjectRecord,
    /// Number of points decomposed.
    pub points: usize,
    /// The box fit of every node.
    pub fit: Fit,
    /// When a split was accepted.
    pub criterion: SplitCriterion,
    /// The split threshold t.
    pub threshold: f64,
    /// The box of all points, before splitting.
    pub root: BoxRecord,
    /// The leaves, in the chosen order.
    pub boxes: Vec<BoxRecord>,
}

impl OutputFile for DecomposeFile {
    const KIND: &'static str = "boxes file";
    const WRITTEN_BY: &'static str = "boxgrasp decompose --json";
    const SCHEMA_VERSION: u32 = 1;
    const SCHEMA_NAME: &'static str = "decompose";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

impl DecomposeFile {
    /// The file of `decomposition` (its leaves in the order they are in) of `object`, made
    /// with `params`; each box with its point indices when `with_indices`.
    pub fn of(
        object: &Object,
        decomposition: &Decomposition,
        params: &DecomposeParams,
        with_indices: bool,
    ) -> Self {
        let root = BoxNode {
            node_id: 0,
            parent: None,
            depth: 0,
            oriented_box: decomposition.root,
            point_indices: Vec::new(),
        };
        Self {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            object: ObjectRecord::of(object),
            points: object.points.len(),
            fit: params.fit,
            criterion: params.criterion,
            threshold: params.threshold,
            root: BoxRecord { point_count: object.points.len(), ..BoxRecord::of(0, &root, false) },
            boxes: decomposition
                .leaves
                .iter()
                .enumerate()
                .map(|(id, node)| BoxRecord::of(id, node, with_indices))
                .collect(),
        }
    }
}
