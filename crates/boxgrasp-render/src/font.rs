//! The bundled font: DejaVu Sans (from the `dejavu` crate), registered once as plotters'
//! `sans-serif`, so that text renders the same everywhere and needs no system font library.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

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
