//! Output formats, chosen by the output path's extension.

use std::path::Path;

use crate::error::{Error, Result};

/// A file format this crate writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    /// A raster figure.
    Png,
    /// A vector figure.
    Svg,
    /// A glTF binary 3D scene.
    Glb,
}

/// A figure format (PNG or SVG).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// A bitmap, `.png`.
    Png,
    /// Vector graphics, `.svg`: scales without blur, larger for dense clouds.
    Svg,
}

impl OutputFormat {
    /// The format named by `path`'s extension (case-insensitive): `.png`, `.svg` or `.glb`.
    ///
    /// # Errors
    /// Any other extension, or none.
    ///
    /// ```
    /// use boxgrasp_render::OutputFormat;
    /// assert_eq!(OutputFormat::from_path("a/b.SVG".as_ref()).unwrap(), OutputFormat::Svg);
    /// assert!(OutputFormat::from_path("figure.jpg".as_ref()).is_err());
    /// ```
    pub fn from_path(path: &Path) -> Result<Self> {
        let extension = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            Some("glb") => Ok(Self::Glb),
            _ => Err(Error::UnknownFormat {
                path: path.to_path_buf(),
                expected: "use a .png or .svg figure, or a .glb 3D scene",
            }),
        }
    }
}

impl ImageFormat {
    /// The figure format named by `path`'s extension: `.png` or `.svg`.
    ///
    /// # Errors
    /// Any other extension (including `.glb`, which is a scene, not a figure).
    pub fn from_path(path: &Path) -> Result<Self> {
        match OutputFormat::from_path(path) {
            Ok(OutputFormat::Png) => Ok(Self::Png),
            Ok(OutputFormat::Svg) => Ok(Self::Svg),
            _ => Err(Error::UnknownFormat {
                path: path.to_path_buf(),
                expected: "a figure is written as .png or .svg",
            }),
        }
    }
}
