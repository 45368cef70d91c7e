//! Evaluation as the paper's Table I reports it: per object, method and success criterion, the
//! share of simulated poses that held the object, their mean over objects, and the table in
//! markdown. Pure: the trials themselves run in `boxgrasp-sim` (`boxgrasp_sim::evaluation`).

mod protocol;
mod refinement;
mod table;

pub use protocol::{PAPER_AVERAGE, PAPER_TABLE_I, Protocol, paper_comparison};
pub use refinement::{RefinementRow, RoundRate, refinement_markdown, refinement_rows};
pub use table::{Average, Row, averages, rows_of, table_markdown};
