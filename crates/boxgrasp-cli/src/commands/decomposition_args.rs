//! The decomposition options shared by `decompose`, `plan` and `evaluate`.

use boxgrasp::decomposition::{
    BoxOrder, CutCost, DecomposeParams, Decomposition, Fit, SplitCriterion, select_boxes,
};
use boxgrasp::math::Vec3;

/// Box fit and split options.
#[derive(clap::Args, Clone, Debug)]
pub struct DecompositionArgs {
    /// Box fit of every node.
    #[arg(long, value_enum, default_value = "min-volume")]
    pub fit: FitArg,
    /// Split acceptance: `volume` ((V1+V2)/V < t, the paper's text) or `area` (the authors' code).
    /// (`--criterion`, its old name, is a hidden alias.)
    #[arg(long = "split-criterion", alias = "criterion", value_enum, default_value = "volume")]
    pub criterion: CriterionArg,
    /// Split threshold t in (0, 1].
    #[arg(short = 't', long = "threshold", default_value_t = 0.9, allow_negative_numbers = true)]
    pub threshold: f64,
    /// Smallest child box accepted, m^3.
    #[arg(long = "min-volume", default_value_t = 1e-5, allow_negative_numbers = true)]
    pub min_volume_m3: f64,
    /// Fewest points a side of a split may hold.
    #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
    pub min_points: usize,
    /// Deepest level of the box tree (root = 0).
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// What the cut search minimises across the box faces: `relative` (cost as a share of the
    /// face area) or `absolute` (summed areas).
    #[arg(long, value_enum, default_value = "relative")]
    pub cut_cost: CutCostArg,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum CutCostArg {
    Relative,
    Absolute,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FitArg {
    Pca,
    MinVolume,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum CriterionArg {
    Volume,
    Area,
}

impl DecompositionArgs {
    /// The library parameters (validated by the library).
    pub fn params(&self) -> DecomposeParams {
        DecomposeParams {
            fit: match self.fit {
                FitArg::Pca => Fit::Pca,
                FitArg::MinVolume => Fit::MinVolume,
            },
            criterion: match self.criterion {
                CriterionArg::Volume => SplitCriterion::Volume,
                CriterionArg::Area => SplitCriterion::Area,
            },
            threshold: self.threshold,
            min_points: self.min_points,
            min_volume_m3: self.min_volume_m3,
            max_depth: self.max_depth,
            cut_cost: match self.cut_cost {
                CutCostArg::Relative => CutCost::Relative,
                CutCostArg::Absolute => CutCost::Absolute,
            },
        }
    }
}

/// `--order`: a box order criterion, or explicit box node ids.
#[derive(Clone, Debug, PartialEq)]
pub enum BoxOrderArg {
    Criterion(BoxOrder),
    /// Leaves with these node ids first, in this order; the others follow, outermost first.
    Nodes(Vec<usize>),
}

/// Parse `outermost`, `largest`, `topmost`, `closest:X,Y,Z` (metres) or `ID,ID,...`.
pub fn parse_box_order(text: &str) -> Result<BoxOrderArg, String> {
    match text {
        "outermost" => return Ok(BoxOrderArg::Criterion(BoxOrder::Outermost)),
        "largest" => return Ok(BoxOrderArg::Criterion(BoxOrder::Largest)),
        "topmost" => return Ok(BoxOrderArg::Criterion(BoxOrder::Topmost)),
        _ => {}
    }
    if let Some(point) = text.strip_prefix("closest:") {
        let values: Vec<f64> = point
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("`{point}`: closest: needs three numbers X,Y,Z in metres"))?;
        return match values[..] {
            [x, y, z] if values.iter().all(|v| v.is_finite()) => {
                Ok(BoxOrderArg::Criterion(BoxOrder::ClosestTo(Vec3::new(x, y, z))))
            }
            _ => Err(format!("`{point}`: closest: needs three finite numbers X,Y,Z in metres")),
        };
    }
    match text.split(',').map(|v| v.trim().parse()).collect::<Result<Vec<usize>, _>>() {
        Ok(ids) if !ids.is_empty() => Ok(BoxOrderArg::Nodes(ids)),
        _ => Err(format!(
            "`{text}`: give outermost, largest, topmost, closest:X,Y,Z or box node ids like 3,5"
        )),
    }
}

impl BoxOrderArg {
    /// Reorder the leaves; `center` and `up` are the object's.
    ///
    /// # Errors
    /// A node id that is not a leaf, or a repeated one.
    pub fn apply(
        &self,
        decomposition: &mut Decomposition,
        center: Vec3,
        up: Vec3,
    ) -> boxgrasp::Result<()> {
        let (order, node_ids) = match self {
            BoxOrderArg::Criterion(order) => (*order, None),
            BoxOrderArg::Nodes(ids) => (BoxOrder::Outermost, Some(ids.as_slice())),
        };
        select_boxes(decomposition, order, node_ids, 1, (center, up)).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_parse() {
        assert_eq!(parse_box_order("largest"), Ok(BoxOrderArg::Criterion(BoxOrder::Largest)));
        assert_eq!(
            parse_box_order("closest:0.1,-2,3e-1"),
            Ok(BoxOrderArg::Criterion(BoxOrder::ClosestTo(Vec3::new(0.1, -2.0, 0.3))))
        );
        assert_eq!(parse_box_order("4, 2"), Ok(BoxOrderArg::Nodes(vec![4, 2])));
        for bad in ["", "closest:1,2", "closest:a,b,c", "closest:1,2,inf", "biggest", "1,-2"] {
            assert!(parse_box_order(bad).is_err(), "{bad}");
        }
    }
}
