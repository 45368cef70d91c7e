//! A legend strip: swatches and labels laid out in rows by their measured width, so that no
//! two labels overlap however many there are.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{Result, draw_error};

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

fn font() -> FontDesc<'static> {
    ("sans-serif", FONT_PX).into_font()
}

/// Each item's `(row, x)` position for a strip `width_px` wide.
fn layout(items: &[LegendItem], width_px: u32) -> Vec<(i32, i32)> {
    crate::font::ensure_registered();
    let font = font();
    let (mut row, mut x) = (0, PAD_PX);
    items
        .iter()
        .map(|item| {
            let text_w = font.box_size(&item.label).map(|(w, _)| w as i32).unwrap_or(0);
            let item_w = SWATCH_PX + GAP_PX + text_w;
            if x > PAD_PX && x + item_w > width_px as i32 - PAD_PX {
                row += 1;
                x = PAD_PX;
            }
            let at = (row, x);
            x += item_w + SPACING_PX;
            at
        })
        .collect()
}

/// The height a strip `width_px` wide needs for `items`.
pub(crate) fn height_px(items: &[LegendItem], width_px: u32) -> u32 {
    let rows = layout(items, width_px).last().map_or(0, |(row, _)| row + 1);
    (rows * ROW_PX + 2 * PAD_PX) as u32
}

/// Draw `items` on `area` (as wide as given to [`height_px`]).
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[LegendItem],
) -> Result<()> {
    let (width, _) = area.dim_in_pixel();
    let text_style = TextStyle::from(font()).color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    for (item, (row, x)) in items.iter().zip(layout(items, width)) {
        let y = PAD_PX + row * ROW_PX + ROW_PX / 2;
        match item.swatch {
            Swatch::Dot(color) => {
                area.draw(&Circle::new((x + SWATCH_PX / 2, y), 5, color.filled()))
            }
            Swatch::Line { color, width_px } => area.draw(&PathElement::new(
                vec![(x, y), (x + SWATCH_PX, y)],
                color.stroke_width(width_px.max(2)),
            )),
            Swatch::Cross(color) => {
                area.draw(&Cross::new((x + SWATCH_PX / 2, y), 5, color.stroke_width(2)))
            }
        }
        .map_err(draw_error)?;
        area.draw_text(&item.label, &text_style, (x + SWATCH_PX + GAP_PX, y))
            .map_err(draw_error)?;
    }
    Ok(())
}
