//! Rounds of refined sampling against one round of the same trial budget (issue 17): per object
//! and criterion, each round's success share (every round measured on its own draws, which never
//! fitted the proposal they came from) beside one uniform round with as many poses.

use serde::{Deserialize, Serialize};

use crate::simulation::{SuccessCriterion, Tally, TrialResult, WristMode};

/// The success share of one set of trials.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RoundRate {
    /// Trials in the set.
    pub poses: usize,
    /// Trials the criterion calls a success.
    pub successes: usize,
    /// Trials the simulation could not judge (in `poses`, not in `successes`).
    pub invalid: usize,
    /// `successes / poses` (0 with no poses), a share in [0, 1].
    pub success_rate: f64,
}

impl RoundRate {
    fn of(results: &[TrialResult], criterion: SuccessCriterion) -> Self {
        let tally = Tally::of(results, criterion);
        Self {
            poses: tally.poses,
            successes: tally.successes,
            invalid: tally.invalid,
            success_rate: tally.success_rate(),
        }
    }

    /// The rate of several sets together.
    fn sum(rates: &[RoundRate]) -> Self {
        let (poses, successes, invalid) = rates
            .iter()
            .fold((0, 0, 0), |(p, s, i), r| (p + r.poses, s + r.successes, i + r.invalid));
        let tally = Tally { poses, successes, invalid, ejected_successes: 0 };
        Self { poses, successes, invalid, success_rate: tally.success_rate() }
    }
}

/// One object and criterion of `evaluate --rounds`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RefinementRow {
    /// The object's name in the table, as in Table I's rows.
    pub object: String,
    /// How the palm was held.
    pub wrist: WristMode,
    /// The success criterion the row counts.
    pub criterion: SuccessCriterion,
    /// The criterion the proposal was fitted to (the first one asked for).
    pub fitted_to: SuccessCriterion,
    /// Each round, the first drawn uniformly as the paper does.
    pub rounds: Vec<RoundRate>,
    /// Every round's trials together.
    pub all_rounds: RoundRate,
    /// One uniform round with as many poses per box as all the rounds.
    pub one_round: RoundRate,
}

/// One row per criterion of `criteria` from each round's trials and those of one round of the
/// same budget.
pub fn refinement_rows(
    (object, wrist): (&str, WristMode),
    rounds: &[&[TrialResult]],
    one_round: &[TrialResult],
    criteria: &[SuccessCriterion],
) -> Vec<RefinementRow> {
    criteria
        .iter()
        .map(|&criterion| {
            let per_round: Vec<RoundRate> =
                rounds.iter().map(|r| RoundRate::of(r, criterion)).collect();
            RefinementRow {
                object: object.to_string(),
                wrist,
                criterion,
                fitted_to: criteria[0],
                all_rounds: RoundRate::sum(&per_round),
                rounds: per_round,
                one_round: RoundRate::of(one_round, criterion),
            }
        })
        .collect()
}

/// The rows as a markdown table: success per round, all rounds, one round of the same budget,
/// and the last round's share over the first's.
pub fn refinement_markdown(rows: &[RefinementRow]) -> String {
    let Some(first) = rows.first() else { return String::new() };
    let rounds = first.rounds.len();
    let mut out = format!(
        "\nRefined sampling: {rounds} rounds, each drawn by the successes ({}) of the rounds \
         before it, against one uniform round of the same trials\n\n| object | wrist | criterion |",
        first.fitted_to.name()
    );
    for k in 1..=rounds {
        out += &format!(" round {k} |");
    }
    out += " all rounds | one round | last / first |\n|---|---|---|";
    out += &"---:|".repeat(rounds + 3);
    out += "\n";
    let percent =
        |r: &RoundRate| format!("{:.1}% ({}/{})", 100.0 * r.success_rate, r.successes, r.poses);
    for row in rows {
        out += &format!("| {} | {} | {} |", row.object, row.wrist.name(), row.criterion.name());
        for r in &row.rounds {
            out += &format!(" {} |", percent(r));
        }
        let gain = match (row.rounds.first(), row.rounds.last()) {
            (Some(a), Some(b)) if a.success_rate > 0.0 => {
                format!("{:.2}x", b.success_rate / a.success_rate)
            }
            _ => "-".into(),
        };
        out += &format!(" {} | {} | {gain} |\n", percent(&row.all_rounds), percent(&row.one_round));
    }
    out
}
