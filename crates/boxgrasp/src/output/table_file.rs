//! The table file of `boxgrasp evaluate --out DIR` (`table.json`, beside `table.md`).

use serde::{Deserialize, Serialize};

use super::OutputFile;
use crate::evaluation::{Average, Protocol, RefinementRow, Row};

/// The whole `table.json`: Table I's rows and their averages.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TableFile {
    /// The layout's version, [`TableFile::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 1)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The hand simulated.
    pub hand: String,
    /// Whose protocol the runs followed.
    pub protocol: Protocol,
    /// The seed of the planners' random choices.
    pub seed: u64,
    /// One per object, method and criterion.
    pub rows: Vec<Row>,
    /// One per method and criterion.
    pub average: Vec<Average>,
    /// `evaluate --rounds`: per object and criterion, success per round of refined sampling.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub refinement: Vec<RefinementRow>,
    /// Wall time of the whole evaluation, s.
    pub seconds: f64,
}

impl OutputFile for TableFile {
    const KIND: &'static str = "table file";
    const WRITTEN_BY: &'static str = "boxgrasp evaluate --out DIR";
    const SCHEMA_VERSION: u32 = 1;
    const SCHEMA_NAME: &'static str = "table";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

impl TableFile {
    /// The file of `rows` and `average`, evaluated with `hand` under `protocol`.
    pub fn new(
        hand: &str,
        protocol: Protocol,
        seed: u64,
        (rows, average): (Vec<Row>, Vec<Average>),
        seconds: f64,
    ) -> Self {
        Self {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            hand: hand.to_string(),
            protocol,
            seed,
            rows,
            average,
            refinement: Vec::new(),
            seconds,
        }
    }
}
