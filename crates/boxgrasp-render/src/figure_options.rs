//! How large a scene figure is drawn: its width in pixels, its resolution and its text size.
//!
//! The default layout is designed at [`DESIGN_DPI`]: at another resolution every line, margin
//! and text grows by `dpi / 96` pixels per design pixel, so that a 300 dpi figure printed at
//! its size shows the text of the default one, not a third of it.

use crate::error::{Error, Result};

/// The resolution the default layout is designed at, dots per inch.
pub const DESIGN_DPI: f64 = 96.0;
/// The widest figure drawn, pixels (a PNG of 20000 x 20000 RGB pixels is 1.2 GB in memory).
pub const MAX_WIDTH_PX: u32 = 20_000;
/// The resolutions accepted, dots per inch.
pub const DPI_RANGE: std::ops::RangeInclusive<f64> = 10.0..=2400.0;
/// The text scales accepted (on top of the resolution's).
pub const FONT_SCALE_RANGE: std::ops::RangeInclusive<f64> = 0.25..=8.0;

const METRES_PER_INCH: f64 = 0.0254;

/// Size options of a scene figure; the default draws today's figure, byte for byte.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureOptions {
    /// The figure's width; its height follows the layout. `None`: 820 px for one view, 540 px
    /// per view for several, times `dpi / 96`.
    pub width_px: Option<u32>,
    /// Written into the PNG (a pHYs chunk) and into the SVG's size (millimetres); lines and
    /// text are scaled by `dpi / 96`. `None`: 96 dpi, and neither file says its resolution.
    pub dpi: Option<f64>,
    /// Text size relative to the layout's (1: 15 px legend text at 96 dpi, 11.25 pt).
    pub font_scale: f64,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self { width_px: None, dpi: None, font_scale: 1.0 }
    }
}

impl FigureOptions {
    /// Refuse a size that cannot be drawn.
    ///
    /// # Errors
    /// A width of 0 or past [`MAX_WIDTH_PX`], a resolution outside [`DPI_RANGE`], a font scale
    /// outside [`FONT_SCALE_RANGE`] (NaN included).
    pub fn check(&self) -> Result<()> {
        let bad = |message: String| Err(Error::Input { message });
        if let Some(w) = self.width_px
            && !(1..=MAX_WIDTH_PX).contains(&w)
        {
            return bad(format!("a figure width of {w} px: give 1 to {MAX_WIDTH_PX} px"));
        }
        if let Some(dpi) = self.dpi
            && !DPI_RANGE.contains(&dpi)
        {
            return bad(format!(
                "a resolution of {dpi} dpi: give {} to {} dpi",
                DPI_RANGE.start(),
                DPI_RANGE.end()
            ));
        }
        if !FONT_SCALE_RANGE.contains(&self.font_scale) {
            return bad(format!(
                "a font scale of {}: give {} to {}",
                self.font_scale,
                FONT_SCALE_RANGE.start(),
                FONT_SCALE_RANGE.end()
            ));
        }
        Ok(())
    }

    /// Design pixels to output pixels, for lines and for text.
    pub(crate) fn scale(&self) -> Scale {
        let line = self.dpi.unwrap_or(DESIGN_DPI) / DESIGN_DPI;
        Scale { line, text: line * self.font_scale }
    }
}

/// The PNG pHYs value of a resolution: pixels per metre.
pub(crate) fn pixels_per_metre(dpi: f64) -> u32 {
    (dpi / METRES_PER_INCH).round() as u32
}

/// Design pixels to output pixels: `line` for lines, margins and marks, `text` for text and
/// the room kept for it. Both 1 at the default, where every size is the design's exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Scale {
    pub line: f64,
    pub text: f64,
}

impl Scale {
    #[cfg(test)]
    pub const ONE: Scale = Scale { line: 1.0, text: 1.0 };

    /// A length of lines or margins, at least one pixel.
    pub fn px(&self, design_px: u32) -> u32 {
        (f64::from(design_px) * self.line).round().max(1.0) as u32
    }

    /// [`Scale::px`] as a signed coordinate.
    pub fn px_i(&self, design_px: i32) -> i32 {
        (f64::from(design_px) * self.line).round() as i32
    }

    /// A font size, pixels.
    pub fn font(&self, design_px: f64) -> f64 {
        design_px * self.text
    }

    /// Room kept for text (label areas, legend rows), pixels.
    pub fn text_px(&self, design_px: i32) -> i32 {
        (f64::from(design_px) * self.text).round() as i32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scale_is_one_and_bad_sizes_are_refused() {
        let default = FigureOptions::default();
        assert_eq!(default.scale(), Scale::ONE);
        assert!(default.check().is_ok());
        let at_300 = FigureOptions { dpi: Some(300.0), ..default };
        assert_eq!(pixels_per_metre(300.0), 11811);
        assert!((at_300.scale().text - 3.125).abs() < 1e-12);
        for bad in [
            FigureOptions { width_px: Some(0), ..default },
            FigureOptions { width_px: Some(MAX_WIDTH_PX + 1), ..default },
            FigureOptions { dpi: Some(f64::NAN), ..default },
            FigureOptions { dpi: Some(0.0), ..default },
            FigureOptions { font_scale: f64::NAN, ..default },
            FigureOptions { font_scale: 0.0, ..default },
        ] {
            assert!(bad.check().is_err(), "{bad:?}");
        }
    }
}
