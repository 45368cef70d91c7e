//! One orthographic view of a scene: depth-shaded points, box and hand wireframes, axes in
//! millimetres and a scale bar. Every panel of a figure shares one scale.

use std::ops::Range;

use boxgrasp::math::Vec3;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Result, draw_error};
use crate::figure_options::Scale;
use crate::format::ImageFormat;
use crate::plot_math::{clip_segment, label_decimals, round_length_below};
use crate::scene::Scene;
use crate::style;
use crate::view::{Projection, View};
use crate::wireframe::{edges, hand_box_corners, oriented_box_corners};

const M_TO_MM: f64 = 1000.0;
const TITLE_FONT_PX: f64 = 18.0;
const LABEL_FONT_PX: f64 = 14.0;
const AXIS_LABELS: usize = 7;
/// Depth shade levels of the points.
const SHADES: f64 = 16.0;

/// The room a panel keeps around its plot, pixels `(across, down)`: the axis labels, the
/// margins and the view's title (90 and 86 at the design size).
pub(crate) fn chrome_px(scale: &Scale) -> (u32, u32) {
    let across = scale.text_px(64) as u32 + scale.text_px(8) as u32 + scale.px(18);
    let down = scale.text_px(26) as u32 + scale.text_px(44) as u32 + 2 * scale.px(8);
    (across, down)
}

/// How far each view reaches from the object's centre, mm: the object with a margin, and the
/// hand poses unless they reach so far that the object would shrink to a speck.
pub(crate) fn half_span_mm(scene: &Scene, views: &[View]) -> f64 {
    let center = scene.center();
    let mut object_half: f64 = 0.0;
    let mut all_half: f64 = 0.0;
    for view in views {
        let projection = view.projection(scene.up);
        let reach = |p: Vec3| {
            let (u, v) = projection.project(p - center);
            u.abs().max(v.abs()) * M_TO_MM
        };
        object_half = scene.points.iter().map(|p| reach(*p)).fold(object_half, f64::max);
        for b in &scene.boxes {
            all_half = oriented_box_corners(&b.oriented_box)
                .into_iter()
                .map(reach)
                .fold(all_half, f64::max);
        }
        for pose in &scene.poses {
            for hand_box in scene.pose_boxes(pose) {
                let corners = hand_box_corners(&pose.object_from_hand, hand_box);
                all_half = corners.into_iter().map(reach).fold(all_half, f64::max);
            }
        }
    }
    let object_half = object_half.max(1.0);
    (object_half * 1.12).max((all_half * 1.04).min(object_half * 2.5))
}

/// Draw `view` of `scene` on `area`, reaching `half_span_mm` from the object's centre along the
/// shorter side of the plot.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &Scene,
    view: View,
    half_span_mm: f64,
    format: ImageFormat,
    scale: &Scale,
) -> Result<()> {
    let projection = view.projection(scene.up);
    let title = match (projection.right_name, projection.up_name) {
        ("", _) | (_, "") => format!("{} view", view.name()),
        (right, up) => format!("{} view ({right}-{up} plane)", view.name()),
    };
    let area =
        area.titled(&title, ("sans-serif", scale.font(TITLE_FONT_PX))).map_err(draw_error)?;
    // An oblique view's screen axes are no object axes: millimetres along them mean nothing, so
    // it has no axes (the scale bar still measures lengths in the view plane).
    let oblique = projection.right_name.is_empty() || projection.up_name.is_empty();
    let (x_label_px, y_label_px) =
        if oblique { (0, 0) } else { (scale.text_px(44), scale.text_px(64)) };
    let build = |x: Range<f64>, y: Range<f64>| {
        ChartBuilder::on(&area)
            .margin(scale.px(8))
            .margin_left(scale.text_px(8))
            .margin_right(scale.px(18))
            .x_label_area_size(x_label_px)
            .y_label_area_size(y_label_px)
            .build_cartesian_2d(x, y)
            .map_err(draw_error)
    };
    // Building draws nothing: a first build measures the plot so both axes get one mm per pixel.
    let (plot_w, plot_h) = build(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
    let mm_per_px = 2.0 * half_span_mm / f64::from(plot_w.min(plot_h).max(1));
    let (uc, vc) = projection.project(scene.center() * M_TO_MM);
    let half_w = f64::from(plot_w) * mm_per_px / 2.0;
    let half_h = f64::from(plot_h) * mm_per_px / 2.0;
    let (x, y) = (uc - half_w..uc + half_w, vc - half_h..vc + half_h);
    let mut chart = build(x.clone(), y.clone())?;

    let axis_desc = |name: &str, fallback: &str| {
        if name.is_empty() { format!("{fallback} (mm)") } else { format!("{name} (mm)") }
    };
    let (x_desc, y_desc) = if oblique {
        (String::new(), String::new())
    } else {
        (axis_desc(projection.right_name, "across"), axis_desc(projection.up_name, "up the page"))
    };
    let decimals = label_decimals(2.0 * half_w.min(half_h), AXIS_LABELS);
    let label = move |v: &f64| format!("{v:.decimals$}");
    let mut mesh = chart.configure_mesh();
    if oblique {
        mesh.disable_mesh().disable_axes();
    }
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(AXIS_LABELS)
        .y_labels(AXIS_LABELS)
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .label_style(("sans-serif", scale.font(LABEL_FONT_PX)))
        .axis_desc_style(("sans-serif", scale.font(LABEL_FONT_PX + 1.0)))
        .bold_line_style(style::GRID)
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(draw_error)?;

    draw_context(&mut chart, scene, &projection, mm_per_px, format, scale)?;
    draw_points(&mut chart, scene, &projection, mm_per_px, format, scale)?;
    let segment_style = |color: RGBColor, width: u32| color.stroke_width(scale.px(width));
    for b in scene.boxes.iter().filter(|b| !b.selected) {
        let corners = oriented_box_corners(&b.oriented_box);
        let style = segment_style(style::box_color(b.id), style::OTHER_BOX_WIDTH_PX);
        draw_segments(&mut chart, edges(&corners), &projection, &x, &y, style)?;
    }
    // Untried and failed poses first, successes on top.
    let mut poses: Vec<_> = scene.poses.iter().collect();
    poses.sort_by_key(|p| std::cmp::Reverse(p.outcome));
    for pose in poses {
        let style = style::hand_line(style::outcome_color(pose.outcome)).stroke_width(scale.px(1));
        for hand_box in scene.pose_boxes(pose) {
            let corners = hand_box_corners(&pose.object_from_hand, hand_box);
            draw_segments(&mut chart, edges(&corners), &projection, &x, &y, style)?;
        }
    }
    for b in scene.boxes.iter().filter(|b| b.selected) {
        let corners = oriented_box_corners(&b.oriented_box);
        let style = segment_style(style::box_color(b.id), style::SELECTED_BOX_WIDTH_PX);
        draw_segments(&mut chart, edges(&corners), &projection, &x, &y, style)?;
    }
    draw_scale_bar(&mut chart, &x, &y, mm_per_px, scale)
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The points as depth-shaded splats: one per cell of a small pixel grid (the nearest point of
/// the cell), far cells first. Cost grows with the points once, then with the plot's area.
fn draw_points<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    scene: &Scene,
    projection: &Projection,
    mm_per_px: f64,
    format: ImageFormat,
    scale: &Scale,
) -> Result<()> {
    let (cell_px, radius_px) = match format {
        ImageFormat::Png => (2.0 * scale.line, scale.px(2)),
        ImageFormat::Svg => (4.0 * scale.line, scale.px(3)),
    };
    let (plot_w, plot_h) = chart.plotting_area().dim_in_pixel();
    let (x, y) = (chart.x_range(), chart.y_range());
    let cell_mm = cell_px * mm_per_px;
    let columns = (f64::from(plot_w) / cell_px).ceil() as usize + 1;
    let rows = (f64::from(plot_h) / cell_px).ceil() as usize + 1;
    // Per cell: (depth, u, v) of the nearest point.
    let mut cells = vec![(f64::NEG_INFINITY, 0.0, 0.0); columns * rows];
    let (mut depth_lo, mut depth_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in &scene.points {
        let p_mm = *p * M_TO_MM;
        let (u, v) = projection.project(p_mm);
        let depth = projection.depth(p_mm);
        depth_lo = depth_lo.min(depth);
        depth_hi = depth_hi.max(depth);
        if !(x.contains(&u) && y.contains(&v)) {
            continue;
        }
        let column = ((u - x.start) / cell_mm) as usize;
        let row = ((y.end - v) / cell_mm) as usize;
        let cell = &mut cells[(row.min(rows - 1)) * columns + column.min(columns - 1)];
        if depth > cell.0 {
            *cell = (depth, u, v);
        }
    }
    let mut splats: Vec<(f64, f64, f64)> = cells.into_iter().filter(|c| c.0.is_finite()).collect();
    splats.sort_by(|a, b| a.0.total_cmp(&b.0));
    let depth_span = (depth_hi - depth_lo).max(1e-9);
    chart
        .draw_series(splats.into_iter().map(|(depth, u, v)| {
            // A few shade levels read as well as a continuum and keep PNGs small.
            let level = ((depth - depth_lo) / depth_span * SHADES).floor().min(SHADES - 1.0);
            let shade = style::blend(style::POINT_FAR, style::POINT_NEAR, level / (SHADES - 1.0));
            Circle::new((u, v), radius_px, shade.filled())
        }))
        .map_err(draw_error)?;
    Ok(())
}

/// The context groups as flat splats under the object, one per cell of the same pixel grid
/// (later groups over earlier ones); points outside the plot are left out.
fn draw_context<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    scene: &Scene,
    projection: &Projection,
    mm_per_px: f64,
    format: ImageFormat,
    scale: &Scale,
) -> Result<()> {
    if scene.context.is_empty() {
        return Ok(());
    }
    let (cell_px, radius_px) = match format {
        ImageFormat::Png => (2.0 * scale.line, scale.px(1)),
        ImageFormat::Svg => (4.0 * scale.line, scale.px(2)),
    };
    let (x, y) = (chart.x_range(), chart.y_range());
    let cell_mm = cell_px * mm_per_px;
    let mut cells = std::collections::BTreeMap::new();
    for (group, (_, points)) in scene.context.iter().enumerate() {
        for p in points {
            let (u, v) = projection.project(*p * M_TO_MM);
            if x.contains(&u) && y.contains(&v) {
                let cell = (((u - x.start) / cell_mm) as u32, ((y.end - v) / cell_mm) as u32);
                cells.insert(cell, (group, u, v));
            }
        }
    }
    chart
        .draw_series(cells.into_values().map(|(group, u, v)| {
            Circle::new((u, v), radius_px, style::context_color(group).filled())
        }))
        .map_err(draw_error)?;
    Ok(())
}

/// Project, clip and draw 3D segments (metres).
fn draw_segments<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    segments: impl Iterator<Item = (Vec3, Vec3)>,
    projection: &Projection,
    x: &Range<f64>,
    y: &Range<f64>,
    style: ShapeStyle,
) -> Result<()> {
    let clipped = segments.filter_map(|(a, b)| {
        let a = projection.project(a * M_TO_MM);
        let b = projection.project(b * M_TO_MM);
        clip_segment(a, b, x, y)
    });
    chart
        .draw_series(clipped.map(|(a, b)| PathElement::new(vec![a, b], style)))
        .map_err(draw_error)?;
    Ok(())
}

/// A round length (about a quarter of the plot) in the lower left corner, on a white patch.
fn draw_scale_bar<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    x: &Range<f64>,
    y: &Range<f64>,
    mm_per_px: f64,
    scale: &Scale,
) -> Result<()> {
    let length_mm = round_length_below(0.25 * (x.end - x.start));
    let label =
        if length_mm >= 1.0 { format!("{length_mm:.0} mm") } else { format!("{length_mm} mm") };
    let px = |n: f64| n * scale.line * mm_per_px;
    let (u0, v0) = (x.start + px(22.0), y.start + px(16.0));
    let tick = px(5.0);
    let text_h = (scale.font(LABEL_FONT_PX) + 4.0 * scale.line) * mm_per_px;
    let patch = Rectangle::new(
        [(u0 - px(8.0), v0 - px(8.0)), (u0 + length_mm + px(8.0), v0 + tick + text_h + px(4.0))],
        RGBAColor(255, 255, 255, 0.85).filled(),
    );
    let bar = BLACK.stroke_width(scale.px(3));
    let text_style = TextStyle::from(("sans-serif", scale.font(LABEL_FONT_PX)).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    chart.plotting_area().draw(&patch).map_err(draw_error)?;
    for path in [
        vec![(u0, v0), (u0 + length_mm, v0)],
        vec![(u0, v0 - tick), (u0, v0 + tick)],
        vec![(u0 + length_mm, v0 - tick), (u0 + length_mm, v0 + tick)],
    ] {
        chart.plotting_area().draw(&PathElement::new(path, bar)).map_err(draw_error)?;
    }
    chart
        .plotting_area()
        .draw(&Text::new(label, (u0 + length_mm / 2.0, v0 + tick + px(3.0)), text_style))
        .map_err(draw_error)?;
    Ok(())
}
