//! Pictures are drawn once, generically over plotters' backends, into memory: a PNG (bitmap
//! then encoded) or an SVG string. Files are written from the finished bytes, whole.

use std::collections::HashMap;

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

/// Draw `picture` into the bytes of a `format` file, saying the resolution `dpi` in the file
/// when given: a PNG pHYs chunk, an SVG size in millimetres (its viewBox stays in pixels).
pub(crate) fn render_at<P: Picture>(
    picture: &P,
    format: ImageFormat,
    dpi: Option<f64>,
) -> Result<Vec<u8>> {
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
            encode_png(&rgb, width, height, dpi)
        }
        ImageFormat::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
                root.fill(&WHITE).map_err(draw_error)?;
                picture.draw(&root, format)?;
                root.present().map_err(draw_error)?;
            }
            if let Some(dpi) = dpi {
                svg = physical_svg_size(&svg, width, height, dpi);
            }
            Ok(svg.into_bytes())
        }
    }
}

/// An 8-bit RGB buffer as PNG bytes, with at most 256 colours (see [`palette`]): a third of
/// the data of RGB, so figures of crowded wireframes stay small enough for a README.
fn encode_png(rgb: &[u8], width: u32, height: u32, dpi: Option<f64>) -> Result<Vec<u8>> {
    let png_error = |e: png::EncodingError| Error::Draw { message: format!("PNG encoding: {e}") };
    let (palette, indices) = palette(rgb);
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Indexed);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_palette(palette.iter().flatten().copied().collect::<Vec<u8>>());
        encoder.set_compression(png::Compression::Best);
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        if let Some(dpi) = dpi {
            let ppm = crate::figure_options::pixels_per_metre(dpi);
            let unit = png::Unit::Meter;
            encoder.set_pixel_dims(Some(png::PixelDimensions { xppu: ppm, yppu: ppm, unit }));
        }
        let mut writer = encoder.write_header().map_err(png_error)?;
        writer.write_image_data(&indices).map_err(png_error)?;
        writer.finish().map_err(png_error)?;
    }
    Ok(bytes)
}

/// The SVG with its `width` and `height` in millimetres at `dpi` (plotters writes pixels).
fn physical_svg_size(svg: &str, width: u32, height: u32, dpi: f64) -> String {
    let mm = |px: u32| f64::from(px) / dpi * 25.4;
    let pixels = format!("width=\"{width}\" height=\"{height}\"");
    let physical = format!("width=\"{:.2}mm\" height=\"{:.2}mm\"", mm(width), mm(height));
    svg.replacen(&pixels, &physical, 1)
}

/// A palette of at most 256 colours and each pixel's index into it. A figure has few flat
/// colours (background, grid, boxes, point shades) covering almost every pixel, and many rare
/// ones (anti-aliased edges, blended lines): every colour is kept exactly when there are at
/// most 256, otherwise the 256 most frequent are kept and each rare one maps to its nearest.
fn palette(rgb: &[u8]) -> (Vec<[u8; 3]>, Vec<u8>) {
    let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
    for p in rgb.chunks_exact(3) {
        *counts.entry([p[0], p[1], p[2]]).or_insert(0) += 1;
    }
    let mut by_count: Vec<([u8; 3], usize)> = counts.into_iter().collect();
    by_count.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let palette: Vec<[u8; 3]> = by_count.iter().take(256).map(|(c, _)| *c).collect();
    let distance = |a: [u8; 3], b: [u8; 3]| -> i32 {
        (0..3).map(|k| (i32::from(a[k]) - i32::from(b[k])).pow(2)).sum()
    };
    let index_of: HashMap<[u8; 3], u8> = by_count
        .iter()
        .map(|(color, _)| {
            let nearest =
                (0..palette.len()).min_by_key(|&i| distance(*color, palette[i])).unwrap_or(0);
            (*color, nearest as u8)
        })
        .collect();
    let indices = rgb.chunks_exact(3).map(|p| index_of[&[p[0], p[1], p[2]]]).collect();
    (palette, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_colours_are_kept_exactly_and_rare_ones_map_to_the_nearest() {
        let mut rgb = Vec::new();
        for i in 0..300u32 {
            // 300 distinct colours, the first 256 twice as frequent.
            let c = [(i % 256) as u8, (i / 256) as u8 * 100, 7];
            rgb.extend_from_slice(&c);
            if i < 256 {
                rgb.extend_from_slice(&c);
            }
        }
        let (palette, indices) = palette(&rgb);
        assert_eq!(palette.len(), 256);
        assert_eq!(indices.len(), rgb.len() / 3);
        for (p, i) in rgb.chunks_exact(3).zip(&indices) {
            let mapped = palette[*i as usize];
            if p[1] == 0 {
                assert_eq!(mapped, [p[0], p[1], p[2]]);
            } else {
                assert_eq!(mapped, [p[0], 0, 7], "rare colour {p:?} mapped to {mapped:?}");
            }
        }
        let (exact, _) = super::palette(&[1, 2, 3, 1, 2, 3, 9, 9, 9]);
        assert_eq!(exact, vec![[1, 2, 3], [9, 9, 9]]);
    }
}
