//! A legend strip: swatches and labels laid out in rows by their measured width, so that no
//! two labels overlap however many there are.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Result, draw_error};
use crate::figure_options::Scale;

/// What stands before a legend label.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Swatch {
    Dot(RGBColor),
    Line { color: RGBColor, width_px: u32 },
    Cross(RGBColor),
}

#[derive(Clone, Debug)]
pub(crate) struct LegendItem {
    pub swatch: Swatch,
    pub label: String,
}

impl LegendItem {
    pub fn new(swatch: Swatch, label: impl Into<String>) -> Self {
        Self { swatch, label: label.into() }
    }
}

const FONT_PX: f64 = 15.0;
const SWATCH_PX: i32 = 24;
const GAP_PX: i32 = 6;
const SPACING_PX: i32 = 28;
const ROW_PX: i32 = 24;
const PAD_PX: i32 = 10;

fn font(scale: &Scale) -> FontDesc<'static> {
    ("sans-serif", scale.font(FONT_PX)).into_font()
}

/// One legend entry placed: its row, its left edge and its label (shortened with an ellipsis
/// when even a row of its own is too narrow for it).
struct Placed {
    row: i32,
    x: i32,
    label: String,
}

/// Where each item goes in a strip `width_px` wide: items fill a row left to right and wrap
/// to the next before they would pass its right padding.
fn layout(items: &[LegendItem], width_px: u32, scale: &Scale) -> Vec<Placed> {
    crate::font::ensure_registered();
    let font = font(scale);
    let text_w = |label: &str| font.box_size(label).map(|(w, _)| w as i32).unwrap_or(0);
    let (pad, swatch_gap) = (scale.text_px(PAD_PX), scale.text_px(SWATCH_PX + GAP_PX));
    let right = width_px as i32 - pad;
    let (mut row, mut x) = (0, pad);
    items
        .iter()
        .map(|item| {
            let mut label = item.label.clone();
            if x > pad && x + swatch_gap + text_w(&label) > right {
                row += 1;
                x = pad;
            }
            // Alone on its row and still too wide: drop characters from the end.
            let mut kept = label.chars().count();
            while x + swatch_gap + text_w(&label) > right && kept > 1 {
                kept -= 1;
                label = item.label.chars().take(kept).collect::<String>().trim_end().to_string();
                label.push('\u{2026}');
            }
            let placed = Placed { row, x, label };
            x += swatch_gap + text_w(&placed.label) + scale.text_px(SPACING_PX);
            placed
        })
        .collect()
}

/// The height a strip `width_px` wide needs for `items` at `scale`.
pub(crate) fn height_px_scaled(items: &[LegendItem], width_px: u32, scale: &Scale) -> u32 {
    let rows = layout(items, width_px, scale).last().map_or(0, |p| p.row + 1);
    (rows * scale.text_px(ROW_PX) + 2 * scale.text_px(PAD_PX)) as u32
}

/// Draw `items` on `area` at `scale` (as wide and at the scale given to [`height_px_scaled`]).
pub(crate) fn draw_scaled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[LegendItem],
    scale: &Scale,
) -> Result<()> {
    let (width, _) = area.dim_in_pixel();
    let text_style =
        TextStyle::from(font(scale)).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    let (row_px, swatch_px) = (scale.text_px(ROW_PX), scale.text_px(SWATCH_PX));
    let mark_px = scale.px_i(5);
    for (item, placed) in items.iter().zip(layout(items, width, scale)) {
        let (x, y) = (placed.x, scale.text_px(PAD_PX) + placed.row * row_px + row_px / 2);
        match item.swatch {
            Swatch::Dot(color) => {
                area.draw(&Circle::new((x + swatch_px / 2, y), mark_px, color.filled()))
            }
            Swatch::Line { color, width_px } => area.draw(&PathElement::new(
                vec![(x, y), (x + swatch_px, y)],
                color.stroke_width(scale.px(width_px.max(2))),
            )),
            Swatch::Cross(color) => area.draw(&Cross::new(
                (x + swatch_px / 2, y),
                mark_px,
                color.stroke_width(scale.px(2)),
            )),
        }
        .map_err(draw_error)?;
        let text_x = x + swatch_px + scale.text_px(GAP_PX);
        area.draw_text(&placed.label, &text_style, (text_x, y)).map_err(draw_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_wrap_and_stay_inside_a_narrow_strip() {
        let items: Vec<LegendItem> = (0..12)
            .map(|i| LegendItem::new(Swatch::Dot(BLACK), format!("legend item number {i}")))
            .chain([LegendItem::new(
                Swatch::Dot(BLACK),
                "a label far longer than the strip is wide ".repeat(3),
            )])
            .collect();
        crate::font::ensure_registered();
        for (width, scale) in [(300, Scale::ONE), (1000, Scale { line: 3.0, text: 3.0 })] {
            let font = font(&scale);
            let placed = layout(&items, width, &scale);
            assert!(placed.last().unwrap().row >= 6, "no wrapping at {width} px");
            for p in &placed {
                let (text_w, _) = font.box_size(&p.label).unwrap();
                let end = p.x + scale.text_px(SWATCH_PX + GAP_PX) + text_w as i32;
                assert!(end <= width as i32 - scale.text_px(PAD_PX), "{} ends at {end}", p.label);
            }
            let last = &placed.last().unwrap().label;
            assert!(last.ends_with('\u{2026}') && last.starts_with("a label far"), "{last}");
        }
    }
}
