//! The size options of a figure (`--width`, `--dpi`, `--font-scale`) and how hand poses are
//! drawn (`--hand-shape`), checked by clap so that a bad value is a usage error (exit 2).

use std::ops::RangeInclusive;

use boxgrasp::hand::{HandBox, HandModel};
use boxgrasp_render::{DPI_RANGE, FONT_SCALE_RANGE, FigureOptions, MAX_WIDTH_PX};

/// Options of the figure's size.
#[derive(clap::Args)]
pub struct FigureArgs {
    /// The figure's width, pixels; its height follows the layout. Default: 820 for one view,
    /// 540 per view (a success map: 500 per column, at least 800), times DPI / 96.
    #[arg(long, value_name = "PX", value_parser = parse_width)]
    pub width: Option<u32>,
    /// Resolution, dots per inch: written into the PNG (pHYs) and as the SVG's width and height
    /// in millimetres; lines and text grow by DPI / 96 so that they print as large as the
    /// default figure's. Default: 96, and the file says no resolution.
    #[arg(long, value_name = "N", value_parser = parse_dpi)]
    pub dpi: Option<f64>,
    /// Text size relative to the layout's (1: 15 px legend text, 11.25 pt at 96 dpi).
    #[arg(long, value_name = "F", default_value_t = 1.0, value_parser = parse_font_scale)]
    pub font_scale: f64,
    /// How each hand pose is drawn: `links`, the hand's palm and phalanges from the hand
    /// file's [simulation] table, open, or closed as the trial left it with --results;
    /// `collision`, the planner's collision boxes of the open hand. Default: `links`, or
    /// `collision` for a hand without a [simulation] table.
    #[arg(long, value_enum)]
    pub hand_shape: Option<HandShape>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum HandShape {
    Collision,
    Links,
}

impl FigureArgs {
    /// The options for the figure writer.
    pub fn options(&self) -> FigureOptions {
        FigureOptions { width_px: self.width, dpi: self.dpi, font_scale: self.font_scale }
    }

    /// Whether any size option was given (they mean nothing for a .glb scene).
    pub fn any_size(&self) -> bool {
        self.options() != FigureOptions::default()
    }

    /// The boxes each pose of `hand` is drawn with, open, and whether they are its links.
    pub fn hand_boxes(&self, hand: &HandModel) -> anyhow::Result<(Vec<HandBox>, bool)> {
        Ok(match self.hand_shape {
            Some(HandShape::Collision) => (hand.boxes.clone(), false),
            Some(HandShape::Links) => (boxgrasp_sim::open_hand_links(hand)?, true),
            // The default: links when the hand has a model to draw them from.
            None => match boxgrasp_sim::open_hand_links(hand) {
                Ok(links) => (links, true),
                Err(_) if hand.simulation.is_none() => (hand.boxes.clone(), false),
                Err(e) => return Err(e.into()),
            },
        })
    }
}

fn parse_width(text: &str) -> Result<u32, String> {
    let width: u32 = text.parse().map_err(|_| format!("{text:?} is no whole number of pixels"))?;
    if !(1..=MAX_WIDTH_PX).contains(&width) {
        return Err(format!("give 1 to {MAX_WIDTH_PX} px, not {width}"));
    }
    Ok(width)
}

fn parse_dpi(text: &str) -> Result<f64, String> {
    parse_in(text, &DPI_RANGE, "dpi")
}

fn parse_font_scale(text: &str) -> Result<f64, String> {
    parse_in(text, &FONT_SCALE_RANGE, "")
}

/// A number within `range` (NaN refused).
fn parse_in(text: &str, range: &RangeInclusive<f64>, unit: &str) -> Result<f64, String> {
    let value: f64 = text.trim().parse().map_err(|_| format!("{text:?} is no number"))?;
    let (lo, hi) = (range.start(), range.end());
    if !range.contains(&value) {
        let unit = if unit.is_empty() { String::new() } else { format!(" {unit}") };
        return Err(format!("give {lo} to {hi}{unit}, not {text}"));
    }
    Ok(value)
}
