//! JSON Schemas of the output files, generated from their types (the `schema` feature).

use super::{DecomposeFile, OutputFile, PlanFile, ResultsFile, SceneFile, TableFile};
use crate::dataset::{BatchFile, ObjectError, ObjectSummary};

/// Each output file's schema name (`plan`: `docs/schema/plan.schema.json`) and JSON Schema,
/// generated from its type.
///
/// ```
/// let schemas = boxgrasp::output::schemas();
/// let (name, plan) = &schemas[0];
/// assert_eq!(*name, "plan");
/// assert_eq!(plan["properties"]["schema_version"]["const"], 2);
/// ```
pub fn schemas() -> Vec<(&'static str, serde_json::Value)> {
    fn one<T: OutputFile + schemars::JsonSchema>() -> (&'static str, serde_json::Value) {
        (T::SCHEMA_NAME, schemars::schema_for!(T).to_value())
    }
    vec![
        one::<PlanFile>(),
        one::<DecomposeFile>(),
        one::<ResultsFile>(),
        one::<TableFile>(),
        one::<SceneFile>(),
        one::<BatchFile>(),
        one::<ObjectSummary>(),
        one::<ObjectError>(),
    ]
}
