//! What a decomposition is asked to do: the box fit, the split criterion and the stops.

use crate::error::{Error, Result};

/// Which box fit every node of the decomposition uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Fit {
    /// Principal axes (the paper's fit).
    Pca,
    /// The tightest box found fast (convex hull + rotating calipers); default for planning.
    #[default]
    MinVolume,
}

/// When a split is accepted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum SplitCriterion {
    /// `(V1 + V2) / V < t`: the paper's text.
    #[default]
    Volume,
    /// `best cut cost < t * face area`: the authors' code (their Table I runs).
    Area,
}

/// What the cut search minimises over the three faces (method.md section 3, step 2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CutCost {
    /// The cut's cost as a share of its face's area: faces of different sizes compete fairly,
    /// so a handle seen on the large face beats a gap between scan lines on the small one
    /// (default: with `Absolute` a pot with a long handle stays one box).
    #[default]
    Relative,
    /// The sum of the two rectangle areas itself, compared across faces (method.md's letter;
    /// the smallest face nearly always wins).
    Absolute,
}

/// Parameters of [`decompose`](super::decompose).
#[derive(Clone, Debug, PartialEq)]
pub struct DecomposeParams {
    /// How each node's box is fitted to its points.
    pub fit: Fit,
    /// When a split is accepted (with `threshold`).
    pub criterion: SplitCriterion,
    /// Threshold `t` in (0, 1].
    pub threshold: f64,
    /// A cut is not considered when a side would hold fewer points than this.
    pub min_points: usize,
    /// A split is refused when a child box would be smaller than this, m^3.
    pub min_volume_m3: f64,
    /// Optional maximum depth of the tree (root = 0).
    pub max_depth: Option<u32>,
    /// What the cut search minimises across faces.
    pub cut_cost: CutCost,
}

impl Default for DecomposeParams {
    fn default() -> Self {
        Self {
            fit: Fit::MinVolume,
            criterion: SplitCriterion::Volume,
            threshold: 0.9,
            min_points: 3,
            min_volume_m3: 1e-5,
            max_depth: None,
            cut_cost: CutCost::Relative,
        }
    }
}

impl DecomposeParams {
    /// The paper's settings as the authors ran them (Table I): PCA boxes, the `area` criterion,
    /// t = 0.9, at least 3 points a side, children of at least 1e-5 m^3.
    pub fn paper() -> Self {
        Self { fit: Fit::Pca, criterion: SplitCriterion::Area, ..Self::default() }
    }

    /// Check the ranges.
    ///
    /// # Errors
    /// [`Error::Parameter`] when `threshold` is outside (0, 1] or `min_volume_m3` is negative or
    /// not finite.
    pub fn validate(&self) -> Result<()> {
        if !(self.threshold > 0.0 && self.threshold <= 1.0) {
            return Err(Error::Parameter {
                name: "threshold",
                message: format!(
                    "t = {} is outside (0, 1]: t is the largest accepted ratio of the children's \
                     volume (or cut area) to the parent's; try 0.9",
                    self.threshold
                ),
            });
        }
        if !(self.min_volume_m3 >= 0.0 && self.min_volume_m3.is_finite()) {
            return Err(Error::Parameter {
                name: "min_volume",
                message: format!(
                    "{} m^3 is not a volume: give 0 or more (the paper used 1e-5)",
                    self.min_volume_m3
                ),
            });
        }
        Ok(())
    }
}
