//! A figure's SVG rasterised to PNG (resvg), for readers that show
//! pictures, not SVG: `golden/figures/*.png`, linked from its INDEX.md.
//!
//! Width [`PNG_WIDTH_PX`]: 8.5 cm (one journal column) at 300 dpi. Text
//! uses the system's sans-serif fonts (DejaVu Sans where installed), so a
//! PNG's bytes depend on the fonts of the machine that drew it; the SVG is
//! the figure of record.

/// PNG width in pixels: 8.5 cm at 300 dpi.
pub const PNG_WIDTH_PX: u32 = 1004;

/// `svg` rendered at `width_px` pixels wide (height in proportion) on a
/// white background, PNG-encoded.
///
/// # Errors
/// A message when the SVG does not parse or the image cannot be made.
pub fn svg_to_png(svg: &str, width_px: u32) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let fonts = usvg::FontdbResolver::new(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        db.set_sans_serif_family("DejaVu Sans");
        db
    });
    let resolvers = usvg::Resolvers {
        font: &fonts,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default(), &resolvers)
        .map_err(|e| e.to_string())?;
    let size = tree.size();
    let scale = width_px as f32 / size.width();
    let height = (size.height() * scale).ceil() as u32;
    let mut pixmap = tiny_skia::Pixmap::new(width_px, height.max(1))
        .ok_or_else(|| format!("cannot make a {width_px} x {height} image"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_svg_becomes_a_png_of_the_asked_width() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100"><rect x="10" y="10" width="50" height="20" fill="black"/><text x="100" y="50" font-family="sans-serif" font-size="12">f [1]</text></svg>"#;
        let png = svg_to_png(svg, 400).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        // IHDR: width and height, big-endian, at bytes 16..24.
        let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
        assert_eq!((w, h), (400, 200));
        assert!(svg_to_png("<svg", 100).is_err());
    }
}
