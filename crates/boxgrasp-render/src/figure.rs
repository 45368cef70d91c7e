//! The scene figure: one panel per view side by side, a title, and a legend strip below.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result, draw_error};
use crate::figure_options::{FigureOptions, Scale};
use crate::format::ImageFormat;
use crate::legend::{self, LegendItem, Swatch};
use crate::outcomes::Outcome;
use crate::plot_math::thousands;
use crate::scene::Scene;
use crate::style;
use crate::view::View;
use crate::{canvas, panel};

const TITLE_PX: u32 = 40;

/// A figure of `scene` in `views` (one panel each, left to right), as PNG or SVG bytes.
///
/// # Errors
/// No views, or a scene without points.
pub fn render_figure(scene: &Scene, views: &[View], format: ImageFormat) -> Result<Vec<u8>> {
    render_figure_with(scene, views, format, &FigureOptions::default())
}

/// [`render_figure`] at the width, resolution and text size of `options`.
///
/// # Errors
/// As [`render_figure`]; also options that [`FigureOptions::check`] refuses, or a width that
/// leaves too little room to plot each view.
pub fn render_figure_with(
    scene: &Scene,
    views: &[View],
    format: ImageFormat,
    options: &FigureOptions,
) -> Result<Vec<u8>> {
    options.check()?;
    canvas::render_at(&SceneFigure::new(scene, views, options)?, format, options.dpi)
}

/// The narrowest plot of one view, design pixels.
const MIN_PLOT_PX: u32 = 120;

/// Write a figure of `scene` to `path`, in the format its extension names (`.png`, `.svg`),
/// whole or not at all.
///
/// # Errors
/// An unknown extension, no views, a scene without points, or an unwritable path.
pub fn write_figure(path: &Path, scene: &Scene, views: &[View]) -> Result<()> {
    let format = ImageFormat::from_path(path)?;
    let bytes = render_figure(scene, views, format)?;
    boxgrasp::output::write_atomic(path, &bytes)?;
    Ok(())
}

struct SceneFigure<'a> {
    scene: &'a Scene,
    views: &'a [View],
    scale: Scale,
    width_px: u32,
    title_px: u32,
    panel_px: (u32, u32),
    legend: Vec<LegendItem>,
    legend_px: u32,
    half_span_mm: f64,
}

impl<'a> SceneFigure<'a> {
    fn new(scene: &'a Scene, views: &'a [View], options: &FigureOptions) -> Result<Self> {
        if views.is_empty() {
            return Err(Error::Input { message: "no view to draw: name at least one view".into() });
        }
        if scene.points.is_empty() {
            return Err(Error::Input {
                message: format!("{}: the object has no points to draw", scene.title),
            });
        }
        // Plot areas come out square (see `panel`): labels take 90 px across and 86 px down.
        let scale = options.scale();
        let n = views.len() as u32;
        let design_panel_w = if n == 1 { 820 } else { 540 };
        let width = options.width_px.unwrap_or(scale.px(design_panel_w) * n);
        let panel_w = width / n;
        let (across, down) = panel::chrome_px(&scale);
        if panel_w < across + scale.px(MIN_PLOT_PX) {
            return Err(Error::Input {
                message: format!(
                    "a figure {width} px wide leaves {} px to plot each of its {n} view(s): \
                     give at least {} px, or a smaller font",
                    panel_w.saturating_sub(across),
                    (across + scale.px(MIN_PLOT_PX)) * n
                ),
            });
        }
        let panel_px = (panel_w, panel_w - across + down);
        let legend = legend_items(scene);
        let legend_px = legend::height_px_scaled(&legend, width, &scale);
        let half_span_mm = panel::half_span_mm(scene, views);
        let title_px = scale.text_px(TITLE_PX as i32) as u32;
        Ok(Self {
            scene,
            views,
            scale,
            width_px: width,
            title_px,
            panel_px,
            legend,
            legend_px,
            half_span_mm,
        })
    }
}

impl canvas::Picture for SceneFigure<'_> {
    fn size_px(&self) -> (u32, u32) {
        (self.width_px, self.title_px + self.panel_px.1 + self.legend_px)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        format: ImageFormat,
    ) -> Result<()> {
        let (title_area, rest) = root.split_vertically(self.title_px);
        let (panels, legend_area) = rest.split_vertically(self.panel_px.1);
        let title = figure_title(self.scene);
        let room = self.width_px.saturating_sub(2 * self.scale.px(10));
        let title_font = crate::font::fit_px(&title, self.scale.font(20.0), FontStyle::Bold, room);
        title_area
            .titled(&title, ("sans-serif", title_font, FontStyle::Bold).into_font())
            .map_err(draw_error)?;
        for (area, view) in panels.split_evenly((1, self.views.len())).iter().zip(self.views) {
            panel::draw(area, self.scene, *view, self.half_span_mm, format, &self.scale)?;
        }
        legend::draw_scaled(&legend_area, &self.legend, &self.scale)
    }
}

fn figure_title(scene: &Scene) -> String {
    let mut title = format!("{}: {} points", scene.title, thousands(scene.points.len()));
    if !scene.boxes.is_empty() {
        title += &format!(", {} boxes", scene.boxes.len());
    }
    if !scene.poses.is_empty() {
        title += &format!(", {} hand poses", scene.poses.len());
        if !scene.hand_name.is_empty() {
            title += &format!(" ({})", scene.hand_name);
        }
    }
    title
}

fn legend_items(scene: &Scene) -> Vec<LegendItem> {
    let mut items =
        vec![LegendItem::new(Swatch::Dot(style::POINT_NEAR), "object points (darker = nearer)")];
    if let Some((first, _)) = scene.context.first() {
        items.push(LegendItem::new(Swatch::Dot(style::context_color(0)), first.replace('_', " ")));
    }
    if scene.context.len() > 1 {
        let others = scene.context.len() - 1;
        items.push(LegendItem::new(
            Swatch::Dot(style::context_color(1)),
            format!("{others} other cluster{}", if others == 1 { "" } else { "s" }),
        ));
    }
    for b in scene.boxes.iter().take(style::DISTINCT_BOX_COLORS) {
        let (width_px, note) = if b.selected {
            (style::SELECTED_BOX_WIDTH_PX, " (selected)")
        } else {
            (style::OTHER_BOX_WIDTH_PX, "")
        };
        items.push(LegendItem::new(
            Swatch::Line { color: style::box_color(b.id), width_px },
            format!("box {}{note}", b.id),
        ));
    }
    if scene.boxes.len() > style::DISTINCT_BOX_COLORS {
        let more = scene.boxes.len() - style::DISTINCT_BOX_COLORS;
        items.push(LegendItem::new(
            Swatch::Line { color: style::INVALID, width_px: 1 },
            format!("{more} more boxes (colours repeat)"),
        ));
    }
    if scene.poses.is_empty() {
        return items;
    }
    let count =
        |outcome: Option<Outcome>| scene.poses.iter().filter(|p| p.outcome == outcome).count();
    if scene.poses.iter().all(|p| p.outcome.is_none()) {
        items.push(LegendItem::new(
            Swatch::Line { color: style::HAND_UNTRIED, width_px: 2 },
            format!("hand poses ({})", scene.poses.len()),
        ));
        return items;
    }
    for (outcome, label) in [
        (Some(Outcome::Success), "success"),
        (Some(Outcome::Failure), "failure"),
        (Some(Outcome::Invalid), "invalid trial"),
        (None, "not simulated"),
    ] {
        let n = count(outcome);
        if n > 0 {
            items.push(LegendItem::new(
                Swatch::Line { color: style::outcome_color(outcome), width_px: 2 },
                format!("{label} ({n})"),
            ));
        }
    }
    items
}
