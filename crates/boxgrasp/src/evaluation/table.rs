//! Table I's rows, their averages over objects, and the table in markdown.

use serde::{Deserialize, Serialize};

use crate::planning::Method;
use crate::simulation::{BodyKind, SuccessCriterion, Tally, TrialResult, WristMode};

fn is_fixed(wrist: &WristMode) -> bool {
    *wrist == WristMode::Fixed
}

/// One row of Table I: one object, method and criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Row {
    /// The object's name in the table (`NAME=` given to `evaluate`, else the file's stem).
    pub object: String,
    /// Where the object was read from.
    pub source: String,
    /// The object's body in the trial (`mesh` or `hulls`) and its mass.
    pub body: BodyKind,
    /// The object's mass in the trials, kg.
    pub object_mass_kg: f64,
    /// How the poses were planned: the paper's boxes (`mvbb`) or its surface baseline.
    pub method: Method,
    /// How the palm was held (absent: fixed, the authors' model).
    #[serde(default, skip_serializing_if = "is_fixed")]
    pub wrist: WristMode,
    /// The success criterion the row counts.
    pub criterion: SuccessCriterion,
    /// Trials run (the planned poses).
    pub poses: usize,
    /// Trials the criterion calls a success.
    pub successes: usize,
    /// Trials the simulation could not judge; counted in `poses`, not in `successes`.
    pub invalid: usize,
    /// Successes whose object had been knocked away (no link touching it, still moving) at the
    /// end of closing: only the authors' rule counts those.
    pub ejected_successes: usize,
    /// `successes / poses` (0 with no poses), a share in [0, 1].
    pub success_rate: f64,
}

/// The mean over objects of the per-object success rates (as the paper averages).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Average {
    /// The planning method averaged.
    pub method: Method,
    /// How the palm was held (absent: fixed).
    #[serde(default, skip_serializing_if = "is_fixed")]
    pub wrist: WristMode,
    /// The success criterion averaged.
    pub criterion: SuccessCriterion,
    /// Objects in the mean.
    pub objects: usize,
    /// Mean of the objects' success rates (each object weighs the same, whatever its poses).
    pub success_rate: f64,
}

/// One row per criterion of the trials of one object (`object` names the row, `source` says
/// where it was read from) planned with `method`.
pub fn rows_of(
    object: &str,
    source: &str,
    body: (BodyKind, f64),
    method: Method,
    results: &[TrialResult],
    criteria: &[SuccessCriterion],
) -> Vec<Row> {
    criteria
        .iter()
        .map(|&criterion| {
            let tally = Tally::of(results, criterion);
            Row {
                object: object.to_string(),
                source: source.to_string(),
                body: body.0,
                object_mass_kg: body.1,
                method,
                wrist: WristMode::Fixed,
                criterion,
                poses: tally.poses,
                successes: tally.successes,
                invalid: tally.invalid,
                ejected_successes: tally.ejected_successes,
                success_rate: tally.success_rate(),
            }
        })
        .collect()
}

/// Each method with each way its palm was held in `rows` (fixed first; fixed alone when the
/// method has no rows), in the order of `methods`: the table's groups of columns.
fn method_wrists(rows: &[Row], methods: &[Method]) -> Vec<(Method, WristMode)> {
    let mut out = Vec::new();
    for &method in methods {
        let start = out.len();
        for wrist in [WristMode::Fixed, WristMode::Compliant] {
            if rows.iter().any(|r| r.method == method && r.wrist == wrist) {
                out.push((method, wrist));
            }
        }
        if out.len() == start {
            out.push((method, WristMode::Fixed));
        }
    }
    out
}

/// Mean over objects of each method's (and wrist's) success rate per criterion (0 over no
/// objects).
pub fn averages(rows: &[Row], methods: &[Method], criteria: &[SuccessCriterion]) -> Vec<Average> {
    let mut out = Vec::new();
    for (method, wrist) in method_wrists(rows, methods) {
        for &criterion in criteria {
            let rates: Vec<f64> = rows
                .iter()
                .filter(|r| r.method == method && r.wrist == wrist && r.criterion == criterion)
                .map(|r| r.success_rate)
                .collect();
            let mean =
                if rates.is_empty() { 0.0 } else { rates.iter().sum::<f64>() / rates.len() as f64 };
            out.push(Average {
                method,
                wrist,
                criterion,
                objects: rates.len(),
                success_rate: mean,
            });
        }
    }
    out
}

/// Table I in markdown: one line per object, one column per method and criterion (the
/// authors' rule with the ejected successes beside it), then the average.
pub fn table_markdown(
    rows: &[Row],
    average: &[Average],
    methods: &[Method],
    criteria: &[SuccessCriterion],
) -> String {
    // After each `authors` column, its ejected successes in a column of their own.
    let columns: Vec<((Method, WristMode), SuccessCriterion, bool)> = method_wrists(rows, methods)
        .into_iter()
        .flat_map(|m| {
            criteria.iter().flat_map(move |&c| {
                let ejected = (c == SuccessCriterion::Authors).then_some((m, c, true));
                std::iter::once((m, c, false)).chain(ejected)
            })
        })
        .collect();
    let mut text = String::from("| object |");
    for ((m, w), c, ejected) in &columns {
        let m = match w {
            WristMode::Fixed => m.as_str().to_string(),
            WristMode::Compliant => format!("{}, compliant wrist", m.as_str()),
        };
        text += &if *ejected { format!(" {m} ({c}): ejected |") } else { format!(" {m} ({c}) |") };
    }
    text += "\n|---|";
    text += &"---|".repeat(columns.len());
    text += "\n";
    let mut objects: Vec<&str> = Vec::new();
    for r in rows {
        if !objects.contains(&r.object.as_str()) {
            objects.push(&r.object);
        }
    }
    for object in objects {
        text += &format!("| {object} |");
        for ((m, w), c, ejected) in &columns {
            let found = rows.iter().find(|r| {
                r.object == object && r.method == *m && r.wrist == *w && r.criterion == *c
            });
            match found {
                Some(r) if r.poses == 0 => text += " no poses |",
                Some(r) if *ejected => {
                    text += &format!(" {} of {} |", r.ejected_successes, r.successes);
                }
                Some(r) => {
                    let invalid = if r.invalid > 0 {
                        format!(", {} invalid", r.invalid)
                    } else {
                        String::new()
                    };
                    text += &format!(
                        " {:.2}% ({}/{}{invalid}) |",
                        100.0 * r.success_rate,
                        r.successes,
                        r.poses
                    );
                }
                None => text += " - |",
            }
        }
        text += "\n";
    }
    text += "| **average** |";
    for ((m, w), c, ejected) in &columns {
        match average.iter().find(|a| a.method == *m && a.wrist == *w && a.criterion == *c) {
            Some(_) if *ejected => text += " |",
            Some(a) => text += &format!(" **{:.2}%** |", 100.0 * a.success_rate),
            None => text += " - |",
        }
    }
    text + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluation::paper_comparison;

    fn row(object: &str, method: Method, successes: usize, poses: usize) -> Row {
        Row {
            object: object.into(),
            source: format!("{object}.stl"),
            body: BodyKind::Mesh,
            object_mass_kg: 0.1,
            method,
            wrist: WristMode::Fixed,
            criterion: SuccessCriterion::Release,
            poses,
            successes,
            invalid: 1,
            ejected_successes: 0,
            success_rate: successes as f64 / poses as f64,
        }
    }

    #[test]
    fn the_average_is_the_mean_of_the_objects_rates() {
        let rows = [
            row("cup", Method::Mvbb, 1, 2),
            row("pot", Method::Mvbb, 3, 4),
            row("cup", Method::Surface, 0, 5),
        ];
        let methods = [Method::Mvbb, Method::Surface];
        let avg = averages(&rows, &methods, &[SuccessCriterion::Release]);
        assert!((avg[0].success_rate - 0.625).abs() < 1e-12);
        assert_eq!(avg[0].objects, 2);
        assert_eq!(avg[1].success_rate, 0.0);
        let md = table_markdown(&rows, &avg, &methods, &[SuccessCriterion::Release]);
        assert!(md.contains("| cup | 50.00% (1/2, 1 invalid) | 0.00% (0/5, 1 invalid) |"), "{md}");
        assert!(md.contains("| pot | 75.00% (3/4, 1 invalid) | - |"), "{md}");
        assert!(md.contains("**62.50%**"), "{md}");
    }

    #[test]
    fn authors_rows_get_an_ejected_column_and_the_papers_numbers() {
        let mut cup = row("cup", Method::Mvbb, 21, 40);
        cup.criterion = SuccessCriterion::Authors;
        cup.ejected_successes = 5;
        let rows = [cup];
        let avg = averages(&rows, &[Method::Mvbb], &[SuccessCriterion::Authors]);
        let md = table_markdown(&rows, &avg, &[Method::Mvbb], &[SuccessCriterion::Authors]);
        assert!(md.contains("| object | mvbb (authors) | mvbb (authors): ejected |"), "{md}");
        assert!(md.contains("| cup | 52.50% (21/40, 1 invalid) | 5 of 21 |"), "{md}");
        let paper = paper_comparison(&rows);
        assert!(paper.contains("| cup | 52.50% | 52.50% | - | 7.50% |"), "{paper}");
        assert!(paper.contains("| **average** | 52.50% | 77.61% | - | 18.81% |"), "{paper}");
    }

    #[test]
    fn compliant_wrist_rows_get_their_own_columns_beside_the_fixed_palm() {
        let mut compliant = row("cup", Method::Mvbb, 3, 4);
        compliant.wrist = WristMode::Compliant;
        let rows = [row("cup", Method::Mvbb, 1, 4), compliant];
        let criteria = [SuccessCriterion::Release];
        let avg = averages(&rows, &[Method::Mvbb], &criteria);
        assert_eq!(avg.len(), 2);
        let md = table_markdown(&rows, &avg, &[Method::Mvbb], &criteria);
        assert!(
            md.contains("| object | mvbb (release) | mvbb, compliant wrist (release) |"),
            "{md}"
        );
        assert!(md.contains("| cup | 25.00% (1/4, 1 invalid) | 75.00% (3/4, 1 invalid) |"), "{md}");
        let json = serde_json::to_string(&rows[1]).unwrap();
        assert!(json.contains("\"wrist\":\"compliant\""), "{json}");
        assert!(!serde_json::to_string(&rows[0]).unwrap().contains("wrist"));
    }

    #[test]
    fn rows_tally_each_criterion_and_serialise_as_before() {
        let rows = rows_of(
            "cup",
            "cup.stl",
            (BodyKind::Hulls, 0.2),
            Method::Surface,
            &[],
            &[SuccessCriterion::Authors, SuccessCriterion::Lift],
        );
        assert_eq!(rows.len(), 2);
        assert_eq!(
            (rows[1].criterion, rows[1].poses, rows[1].success_rate),
            (SuccessCriterion::Lift, 0, 0.0)
        );
        let json = serde_json::to_string(&rows[0]).unwrap();
        assert!(
            json.contains("\"method\":\"surface\"") && json.contains("\"body\":\"hulls\""),
            "{json}"
        );
        let back: Row = serde_json::from_str(&json).unwrap();
        assert_eq!(back, rows[0]);
    }
}
