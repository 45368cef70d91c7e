//! The bundled font: DejaVu Sans (from the `dejavu` crate), registered once as plotters'
//! `sans-serif`, so that text renders the same everywhere and needs no system font library.

use std::sync::OnceLock;

use plotters::style::{FontStyle, IntoFont, register_font};

/// Register the bundled font with plotters (idempotent, thread-safe).
pub(crate) fn ensure_registered() {
    static REGISTERED: OnceLock<()> = OnceLock::new();
    REGISTERED.get_or_init(|| {
        // The bytes are a valid TTF shipped by the crate; failure would be a packaging bug.
        let normal = register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
        let bold = register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
        assert!(normal.is_ok() && bold.is_ok(), "bundled DejaVu Sans font is invalid");
    });
}

/// The size, at most `px`, at which `text` is at most `max_width_px` wide: a long title
/// shrinks rather than run past the figure's edges.
pub(crate) fn fit_px(text: &str, px: f64, style: FontStyle, max_width_px: u32) -> f64 {
    ensure_registered();
    let width =
        |size: f64| ("sans-serif", size, style).into_font().box_size(text).map_or(0, |(w, _)| w);
    let full = width(px);
    if full <= max_width_px {
        return px;
    }
    // Text widths grow about linearly with the size; rounding may need a step or two more.
    let mut size = px * f64::from(max_width_px) / f64::from(full);
    while size > 1.0 && width(size) > max_width_px {
        size *= 0.95;
    }
    size
}
