//! How Table I is run: our defaults, or as the authors ran it, and the authors' own numbers to
//! compare with.

use crate::decomposition::DecomposeParams;
use crate::evaluation::Row;
use crate::simulation::SuccessCriterion;

/// Which settings an evaluation plans with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Protocol {
    /// The defaults of `plan`: the caller's decomposition, 5 boxes x 40 poses.
    #[default]
    Ours,
    /// As the authors ran Table I: PCA fit, area criterion, t 0.9, min volume 1e-5; 20 poses
    /// on each of the first 2 boxes, 3 for the colander.
    Paper,
}

impl Protocol {
    /// The decomposition to plan and build hull bodies with: the paper's, or `ours`.
    pub fn decompose(self, ours: &DecomposeParams) -> DecomposeParams {
        match self {
            Protocol::Ours => ours.clone(),
            Protocol::Paper => DecomposeParams::paper(),
        }
    }

    /// Boxes (in order) that get poses, for the table row `object`.
    ///
    /// ```
    /// use boxgrasp::evaluation::Protocol;
    /// assert_eq!(Protocol::Paper.boxes("colander"), 3);
    /// assert_eq!(Protocol::Paper.boxes("cup"), 2);
    /// assert_eq!(Protocol::Ours.boxes("colander"), 5);
    /// ```
    pub fn boxes(self, object: &str) -> usize {
        match self {
            Protocol::Ours => 5,
            Protocol::Paper if object == "colander" => 3,
            Protocol::Paper => 2,
        }
    }

    /// Poses per box.
    pub fn per_box(self) -> usize {
        match self {
            Protocol::Ours => 40,
            Protocol::Paper => 20,
        }
    }
}

/// The paper's Table I (authors' rule): object, box method and earlier method, percent.
pub const PAPER_TABLE_I: [(&str, f64, f64); 4] =
    [("colander", 61.66, 5.25), ("cup", 52.5, 7.5), ("plate", 80.0, 28.0), ("pot", 97.5, 34.5)];
/// The paper's Table I averages: box method and earlier method, percent.
pub const PAPER_AVERAGE: (f64, f64) = (77.61, 18.81);

/// Our `authors` rows beside the paper's Table I (markdown), for the rows named as the paper's
/// objects.
pub fn paper_comparison(rows: &[Row]) -> String {
    let rate = |object: &str, method: &str| {
        rows.iter()
            .find(|r| {
                r.object == object
                    && r.method.as_str() == method
                    && r.wrist == crate::simulation::WristMode::Fixed
                    && r.criterion == SuccessCriterion::Authors
            })
            .map(|r| 100.0 * r.success_rate)
    };
    let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}%"));
    let mut text = String::from(
        "\nUnder the authors' rule, beside the paper's Table I:\n\n| object | mvbb | paper's \
         box method | surface | paper's earlier method |\n|---|---|---|---|---|\n",
    );
    let mut ours = (Vec::new(), Vec::new());
    for (object, box_method, earlier) in PAPER_TABLE_I {
        let (m, s) = (rate(object, "mvbb"), rate(object, "surface"));
        if m.is_none() && s.is_none() {
            continue;
        }
        ours.0.extend(m);
        ours.1.extend(s);
        text += &format!(
            "| {object} | {} | {box_method:.2}% | {} | {earlier:.2}% |\n",
            cell(m),
            cell(s)
        );
    }
    let mean = |v: &Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    text += &format!(
        "| **average** | {} | {:.2}% | {} | {:.2}% |\n",
        cell(mean(&ours.0)),
        PAPER_AVERAGE.0,
        cell(mean(&ours.1)),
        PAPER_AVERAGE.1
    );
    text
}
