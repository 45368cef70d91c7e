//! The scene figure: one panel per view side by side, a title, and a legend strip below.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result, draw_error};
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
    canvas::render(&SceneFigure::new(scene, views)?, format)
}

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
    panel_px: (u32, u32),
    legend: Vec<LegendItem>,
    legend_px: u32,
    half_span_mm: f64,
}

impl<'a> SceneFigure<'a> {
    fn new(scene: &'a Scene, views: &'a [View]) -> Result<Self> {
        if views.is_empty() {
            return Err(Error::Input { message: "no view to draw: name at least one view".into() });
        }
        if scene.points.is_empty() {
            return Err(Error::Input {
                message: format!("{}: the object has no points to draw", scene.title),
            });
        }
        // Plot areas come out square (see `panel`): labels take 90 px across and 86 px down.
        let panel_px = if views.len() == 1 { (820, 816) } else { (540, 536) };
        let width = panel_px.0 * views.len() as u32;
        let legend = legend_items(scene);
        let legend_px = legend::height_px(&legend, width);
        let half_span_mm = panel::half_span_mm(scene, views);
        Ok(Self { scene, views, panel_px, legend, legend_px, half_span_mm })
    }
}

impl canvas::Picture for SceneFigure<'_> {
    fn size_px(&self) -> (u32, u32) {
        (self.panel_px.0 * self.views.len() as u32, TITLE_PX + self.panel_px.1 + self.legend_px)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        format: ImageFormat,
    ) -> Result<()> {
        let (title_area, rest) = root.split_vertically(TITLE_PX);
        let (panels, legend_area) = rest.split_vertically(self.panel_px.1);
        title_area
            .titled(&figure_title(self.scene), ("sans-serif", 20.0, FontStyle::Bold).into_font())
            .map_err(draw_error)?;
        for (area, view) in panels.split_evenly((1, self.views.len())).iter().zip(self.views) {
            panel::draw(area, self.scene, *view, self.half_span_mm, format)?;
        }
        legend::draw(&legend_area, &self.legend)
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
