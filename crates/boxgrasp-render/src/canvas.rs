//! Pictures are drawn once, generically over plotters' backends, into memory: a PNG (bitmap
//! then encoded) or an SVG string. Files are written from the finished bytes, whole.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::bitmap_text::BitmapWithText;
use crate::error::{Error, Result, draw_error};
use crate::format::ImageFormat;

/// Something drawable on any backend.
pub(crate) trait Picture {
    /// Width and height in pixels.
    fn size_px(&self) -> (u32, u32);
    /// Draw on a white root area of [`Picture::size_px`]. `format` lets dense content (the point
    /// splats) pick a coarser cell for SVG, whose size grows with the element count.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        format: ImageFormat,
    ) -> Result<()>;
}

/// Draw `picture` into the bytes of a `format` file.
pub(crate) fn render<P: Picture>(picture: &P, format: ImageFormat) -> Result<Vec<u8>> {
    crate::font::ensure_registered();
    let (width, height) = picture.size_px();
    match format {
        ImageFormat::Png => {
            let mut rgb = vec![255u8; width as usize * height as usize * 3];
            {
                let bitmap = BitMapBackend::with_buffer(&mut rgb, (width, height));
                let root = BitmapWithText::new(bitmap).into_drawing_area();
                root.fill(&WHITE).map_err(draw_error)?;
                picture.draw(&root, format)?;
                root.present().map_err(draw_error)?;
            }
            encode_png(&rgb, width, height)
        }
        ImageFormat::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
                root.fill(&WHITE).map_err(draw_error)?;
                picture.draw(&root, format)?;
                root.present().map_err(draw_error)?;
            }
            Ok(svg.into_bytes())
        }
    }
}

/// An 8-bit RGB buffer as PNG bytes.
fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    let png_error = |e: png::EncodingError| Error::Draw { message: format!("PNG encoding: {e}") };
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Best);
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(rgb).map_err(png_error)?;
        writer.finish().map_err(png_error)?;
    }
    Ok(bytes)
}
