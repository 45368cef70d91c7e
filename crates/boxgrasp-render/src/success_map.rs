//! The success map of the paper's Fig. 8: per box, the pose variation x_t (mm) against
//! alpha_t (deg) of every simulated pose, green where the grasp held and red where it failed.
//! Poses of several rounds of refined sampling get one panel per box and round: a row per box,
//! a column per round.

use std::collections::BTreeMap;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result, draw_error};
use crate::figure_options::{FigureOptions, Scale};
use crate::format::ImageFormat;
use crate::legend::{self, LegendItem, Swatch};
use crate::plot_math::label_decimals;
use crate::{canvas, style};

/// One simulated pose: its box, its variation from the aligned pose, and whether it held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuccessSample {
    /// The box id of the grasps file (position in the grasp order).
    pub box_id: usize,
    /// Translation along the hand's x from the aligned pose, metres.
    pub x_t_m: f64,
    /// Rotation about the hand's x from the aligned pose, radians.
    pub alpha_t_rad: f64,
    /// Whether the trial held the object (drawn green, else red).
    pub success: bool,
    /// The round of refined sampling that drew it (0: the first, or the only one).
    pub round: usize,
}

impl From<(usize, f64, f64, bool)> for SuccessSample {
    /// From `(box_id, x_t_m, alpha_t_rad, success)`, in round 0.
    fn from((box_id, x_t_m, alpha_t_rad, success): (usize, f64, f64, bool)) -> Self {
        Self { box_id, x_t_m, alpha_t_rad, success, round: 0 }
    }
}

/// The success map of `samples` as PNG or SVG bytes: one panel per box, titled `title`
/// (for example the object's name).
///
/// # Errors
/// No samples, or a non-finite x_t or alpha_t.
pub fn render_success_map(
    title: &str,
    samples: &[SuccessSample],
    format: ImageFormat,
) -> Result<Vec<u8>> {
    render_success_map_with(title, samples, format, &FigureOptions::default())
}

/// [`render_success_map`] at the width, resolution and text size of `options` (as the scene
/// figures take them: `--width`, `--dpi`, `--font-scale`). The panels keep the layout's shape:
/// a given width scales their height with it.
///
/// # Errors
/// As [`render_success_map`]; also options that [`FigureOptions::check`] refuses, or a width
/// too narrow to plot each panel.
pub fn render_success_map_with(
    title: &str,
    samples: &[SuccessSample],
    format: ImageFormat,
    options: &FigureOptions,
) -> Result<Vec<u8>> {
    options.check()?;
    canvas::render_at(&SuccessMap::new(title, samples, options)?, format, options.dpi)
}

/// Write the success map of `samples` to `path` (`.png` or `.svg`), whole or not at all.
///
/// # Errors
/// An unknown extension, no samples, a non-finite value, or an unwritable path.
///
/// ```no_run
/// use boxgrasp_render::{SuccessSample, write_success_map};
/// let samples: Vec<SuccessSample> =
///     vec![(0, 0.01, 0.2, true).into(), (0, -0.02, -0.5, false).into()];
/// write_success_map("cup-success.png".as_ref(), "cup", &samples).unwrap();
/// ```
pub fn write_success_map(path: &Path, title: &str, samples: &[SuccessSample]) -> Result<()> {
    let format = ImageFormat::from_path(path)?;
    let bytes = render_success_map(title, samples, format)?;
    boxgrasp::output::write_atomic(path, &bytes)?;
    Ok(())
}

const PANEL_PX: (u32, u32) = (500, 420);
/// Wide enough for the figure title with one box.
const MIN_WIDTH_PX: u32 = 800;
const TITLE_PX: u32 = 40;
const MAX_COLUMNS: usize = 3;
const LABELS: usize = 7;
/// The narrowest plot a panel keeps besides its labels and margins, design pixels.
const MIN_PLOT_PX: u32 = 120;

struct SuccessMap<'a> {
    title: &'a str,
    /// By box and round.
    by_box: BTreeMap<(usize, usize), Vec<SuccessSample>>,
    /// The panels in reading order: `(box_id, round)`, `round` `None` with a single round.
    panels: Vec<(usize, Option<usize>)>,
    columns: usize,
    rows: usize,
    legend: Vec<LegendItem>,
    legend_px: u32,
    scale: Scale,
    width_px: u32,
    /// One panel's height, pixels.
    panel_h_px: u32,
    title_px: u32,
}

impl<'a> SuccessMap<'a> {
    fn new(title: &'a str, samples: &[SuccessSample], options: &FigureOptions) -> Result<Self> {
        if samples.is_empty() {
            return Err(Error::Input {
                message: "no simulated poses to draw in the success map".into(),
            });
        }
        if let Some(bad) =
            samples.iter().find(|s| !(s.x_t_m.is_finite() && s.alpha_t_rad.is_finite()))
        {
            return Err(Error::Input {
                message: format!(
                    "a pose of box {} has a non-finite x_t or alpha_t: the results are corrupt",
                    bad.box_id
                ),
            });
        }
        let mut by_box: BTreeMap<(usize, usize), Vec<SuccessSample>> = BTreeMap::new();
        for s in samples {
            by_box.entry((s.box_id, s.round)).or_default().push(*s);
        }
        let rounds = samples.iter().map(|s| s.round).max().unwrap_or(0) + 1;
        let boxes: std::collections::BTreeSet<usize> = samples.iter().map(|s| s.box_id).collect();
        let (panels, columns): (Vec<_>, usize) = if rounds > 1 {
            let panels = boxes.iter().flat_map(|&b| (0..rounds).map(move |r| (b, Some(r))));
            (panels.collect(), rounds)
        } else {
            (boxes.iter().map(|&b| (b, None)).collect(), boxes.len().min(MAX_COLUMNS))
        };
        let rows = panels.len().div_ceil(columns);
        let legend = vec![
            LegendItem::new(Swatch::Dot(style::SUCCESS), "grasp held"),
            LegendItem::new(Swatch::Cross(style::FAILURE), "grasp failed"),
        ];
        let scale = options.scale();
        let design_w = (PANEL_PX.0 * columns as u32).max(MIN_WIDTH_PX);
        let default_w = scale.px(design_w);
        let width_px = options.width_px.unwrap_or(default_w);
        let needed =
            scale.text_px(60 + 8 + 4) as u32 + scale.px(6 + 4 + 12) + scale.px(MIN_PLOT_PX);
        if width_px / (columns as u32) < needed {
            return Err(Error::Input {
                message: format!(
                    "a success map {width_px} px wide leaves {} px to plot each of its {columns} \
                     column(s) of panels: give at least {} px",
                    width_px / columns as u32,
                    needed * columns as u32
                ),
            });
        }
        // A given width keeps the panels' shape: their height grows with it.
        let panel_h_px = (f64::from(scale.px(PANEL_PX.1)) * f64::from(width_px)
            / f64::from(default_w))
        .round()
        .max(1.0) as u32;
        let legend_px = legend::height_px_scaled(&legend, width_px, &scale);
        let title_px = scale.text_px(TITLE_PX as i32) as u32;
        Ok(Self {
            title,
            by_box,
            panels,
            columns,
            rows,
            legend,
            legend_px,
            scale,
            width_px,
            panel_h_px,
            title_px,
        })
    }
}

impl canvas::Picture for SuccessMap<'_> {
    fn size_px(&self) -> (u32, u32) {
        (self.width_px, self.title_px + self.panel_h_px * self.rows as u32 + self.legend_px)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _format: ImageFormat,
    ) -> Result<()> {
        let scale = &self.scale;
        let (title_area, rest) = root.split_vertically(self.title_px);
        let (panels, legend_area) = rest.split_vertically(self.panel_h_px * self.rows as u32);
        let total = self.by_box.values().flatten().count();
        let held = self.by_box.values().flatten().filter(|s| s.success).count();
        let title = format!(
            "{}: {held} of {total} simulated poses held ({:.1}%)",
            self.title,
            100.0 * held as f64 / total as f64
        );
        let room = self.width_px.saturating_sub(2 * scale.px(10));
        let title_font = crate::font::fit_px(&title, scale.font(20.0), FontStyle::Bold, room);
        title_area
            .titled(&title, ("sans-serif", title_font, FontStyle::Bold).into_font())
            .map_err(draw_error)?;
        for (area, &(box_id, round)) in
            panels.split_evenly((self.rows, self.columns)).iter().zip(&self.panels)
        {
            let samples = self.by_box.get(&(box_id, round.unwrap_or(0)));
            let name = match round {
                Some(r) => format!("box {box_id}, round {}", r + 1),
                None => format!("box {box_id}"),
            };
            match samples {
                Some(samples) => draw_box_panel(area, &name, samples, scale)?,
                None => area
                    .titled(&format!("{name}: no poses"), ("sans-serif", scale.font(17.0)))
                    .map(|_| ())
                    .map_err(draw_error)?,
            }
        }
        legend::draw_scaled(&legend_area, &self.legend, scale)
    }
}

/// `lo..hi` padded by 6%, and widened around its middle to at least `min_span`.
fn padded(lo: f64, hi: f64, min_span: f64) -> std::ops::Range<f64> {
    let middle = (lo + hi) / 2.0;
    let half = ((hi - lo) * 0.53).max(min_span / 2.0);
    middle - half..middle + half
}

fn draw_box_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    samples: &[SuccessSample],
    scale: &Scale,
) -> Result<()> {
    let held = samples.iter().filter(|s| s.success).count();
    let title = format!(
        "{name}: {held} of {} held ({:.0}%)",
        samples.len(),
        100.0 * held as f64 / samples.len() as f64
    );
    let points: Vec<(f64, f64, bool)> =
        samples.iter().map(|s| (s.x_t_m * 1000.0, s.alpha_t_rad.to_degrees(), s.success)).collect();
    let (x_lo, x_hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
    let (a_lo, a_hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    let x = padded(x_lo, x_hi, 10.0);
    // The planner's alpha_t range is +-40 degrees: keep that frame unless the data leave it.
    let alpha = if a_lo >= -45.0 && a_hi <= 45.0 { -45.0..45.0 } else { padded(a_lo, a_hi, 10.0) };
    let area = area.margin(scale.px(4), scale.px(4), scale.px(4), scale.px(12));
    // The caption shrinks rather than run past a narrow panel's edges.
    let (panel_w, _) = area.dim_in_pixel();
    let caption_font = crate::font::fit_px(&title, scale.font(17.0), FontStyle::Normal, panel_w);
    let mut chart = ChartBuilder::on(&area)
        .caption(title, ("sans-serif", caption_font))
        .margin(scale.px(6))
        .x_label_area_size(scale.text_px(44))
        .y_label_area_size(scale.text_px(60))
        .build_cartesian_2d(x.clone(), alpha.clone())
        .map_err(draw_error)?;
    let x_decimals = label_decimals(x.end - x.start, LABELS);
    let a_decimals = label_decimals(alpha.end - alpha.start, LABELS);
    let x_label = move |v: &f64| format!("{v:.x_decimals$}");
    let a_label = move |v: &f64| format!("{v:.a_decimals$}");
    chart
        .configure_mesh()
        .x_desc("x_t (mm)")
        .y_desc("α_t (deg)")
        .x_labels(LABELS)
        .y_labels(LABELS)
        .x_label_formatter(&x_label)
        .y_label_formatter(&a_label)
        .label_style(("sans-serif", scale.font(14.0)))
        .axis_desc_style(("sans-serif", scale.font(15.0)))
        .bold_line_style(style::GRID)
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(draw_error)?;
    chart
        .draw_series(points.iter().filter(|p| !p.2).map(|p| {
            Cross::new((p.0, p.1), scale.px_i(4), style::FAILURE.stroke_width(scale.px(2)))
        }))
        .map_err(draw_error)?;
    chart
        .draw_series(
            points
                .iter()
                .filter(|p| p.2)
                .map(|p| Circle::new((p.0, p.1), scale.px_i(4), style::SUCCESS.filled())),
        )
        .map_err(draw_error)?;
    Ok(())
}
