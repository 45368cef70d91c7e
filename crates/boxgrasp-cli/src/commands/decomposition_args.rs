//! The decomposition options shared by `decompose`, `plan` and `evaluate`.

use boxgrasp::decomposition::{Criterion, CutCost, DecomposeParams, Fit};

/// Box fit and split options.
#[derive(clap::Args, Clone, Debug)]
pub struct DecompositionArgs {
    /// Box fit of every node.
    #[arg(long, value_enum, default_value = "min-volume")]
    pub fit: FitArg,
    /// Split acceptance: `volume` ((V1+V2)/V < t, the paper's text) or `area` (the authors' code).
    #[arg(long, value_enum, default_value = "volume")]
    pub criterion: CriterionArg,
    /// Split threshold t in (0, 1].
    #[arg(short = 't', long = "threshold", default_value_t = 0.9)]
    pub threshold: f64,
    /// Smallest child box accepted, m^3.
    #[arg(long = "min-volume", default_value_t = 1e-5)]
    pub min_volume_m3: f64,
    /// Fewest points a side of a split may hold.
    #[arg(long, default_value_t = 3)]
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
    #[allow(dead_code)] // used once the subcommands are built
    pub fn params(&self) -> DecomposeParams {
        DecomposeParams {
            fit: match self.fit {
                FitArg::Pca => Fit::Pca,
                FitArg::MinVolume => Fit::MinVolume,
            },
            criterion: match self.criterion {
                CriterionArg::Volume => Criterion::Volume,
                CriterionArg::Area => Criterion::Area,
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
