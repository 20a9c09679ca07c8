//! PNG figures: every SVG rendered by resvg, with DejaVu Sans embedded (the `dejavu`
//! crate's font files) so text renders the same on a machine without system fonts. Every
//! font family a figure asks for (`sans-serif`, `serif`, `monospace`, a named one) falls
//! back to DejaVu Sans.

use resvg::tiny_skia;
use resvg::usvg;
use std::sync::Arc;

/// The largest PNG side rendered, in pixels: a figure larger than this (an SVG that says it
/// is 10^6 pixels wide, say) is refused before its pixels are allocated.
pub const MAX_PNG_SIDE: u32 = 8192;

/// Why an SVG could not be rendered as PNG.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PngError {
    /// The SVG does not parse: the figure is malformed (a bug in the drawing code).
    #[error("the SVG cannot be read")]
    Svg(#[source] usvg::Error),
    /// The scale is not a finite positive number: give one such as 1 or 2.
    #[error("scale {0} is not a finite positive number")]
    Scale(f32),
    /// The figure at this scale is larger than [`MAX_PNG_SIDE`] on a side: use a smaller
    /// scale.
    #[error("a {width} x {height} pixel PNG is over the {MAX_PNG_SIDE}-pixel limit per side")]
    TooLarge {
        /// Width in pixels.
        width: f32,
        /// Height in pixels.
        height: f32,
    },
    /// The pixels could not be encoded.
    #[error("the PNG cannot be encoded: {0}")]
    Encode(String),
}

/// The font database: DejaVu Sans (regular, bold, oblique), the family for every generic
/// name.
fn fonts() -> usvg::fontdb::Database {
    let mut db = usvg::fontdb::Database::new();
    for face in [
        dejavu::sans::regular(),
        dejavu::sans::bold(),
        dejavu::sans::oblique(),
        dejavu::sans::bold_oblique(),
    ] {
        db.load_font_data(face.to_vec());
    }
    for set in [
        usvg::fontdb::Database::set_sans_serif_family,
        usvg::fontdb::Database::set_serif_family,
        usvg::fontdb::Database::set_monospace_family,
        usvg::fontdb::Database::set_cursive_family,
        usvg::fontdb::Database::set_fantasy_family,
    ] {
        set(&mut db, "DejaVu Sans".to_string());
    }
    db
}

/// The PNG of `svg` drawn at `scale` pixels per SVG user unit (1: the SVG's own size), on
/// the SVG's own background (transparent where it draws none).
///
/// # Errors
/// [`PngError::Svg`] if the SVG does not parse, [`PngError::Scale`],
/// [`PngError::TooLarge`] beyond [`MAX_PNG_SIDE`], [`PngError::Encode`].
///
/// ```
/// let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
///   <rect width="40" height="20" fill="white"/><rect x="10" width="10" height="20" fill="black"/></svg>"#;
/// let png = perform::report::svg_to_png(svg, 1.0)?;
/// assert_eq!(&png[1..4], b"PNG");
/// # Ok::<(), perform::report::PngError>(())
/// ```
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, PngError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(PngError::Scale(scale));
    }
    let options = usvg::Options {
        font_family: "DejaVu Sans".to_string(),
        ..usvg::Options::default()
    };
    let resolver = usvg::FontdbResolver::new(|| Arc::new(fonts()));
    let resolvers = usvg::Resolvers {
        font: &resolver,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &options, &resolvers).map_err(PngError::Svg)?;
    let size = tree.size();
    let (width, height) = (size.width() * scale, size.height() * scale);
    let side = MAX_PNG_SIDE as f32;
    if !(width.is_finite() && height.is_finite() && width <= side && height <= side) {
        return Err(PngError::TooLarge { width, height });
    }
    // Cannot truncate: both are finite and within MAX_PNG_SIDE here.
    let (w, h) = (width.ceil().max(1.0) as u32, height.ceil().max(1.0) as u32);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or(PngError::TooLarge { width, height })?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PngError::Encode(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_land_where_the_svg_draws_them_and_text_has_a_font() {
        // A 40 x 20 white canvas with a black band over x in [10, 20): at scale 2 the band
        // covers pixel columns 20..40 of an 80 x 40 image.
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
            <rect width="40" height="20" fill="white"/>
            <rect x="10" width="10" height="20" fill="black"/></svg>"#;
        let png = svg_to_png(svg, 2.0).unwrap();
        let img = tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((img.width(), img.height()), (80, 40));
        let at = |x: u32, y: u32| img.pixel(x, y).unwrap();
        assert_eq!((at(5, 5).red(), at(5, 5).alpha()), (255, 255));
        assert_eq!((at(25, 30).red(), at(25, 30).alpha()), (0, 255));
        assert_eq!(at(45, 10).red(), 255);
        // Text in a generic family draws glyphs (with no font it would draw nothing).
        let text = r#"<svg xmlns="http://www.w3.org/2000/svg" width="60" height="20">
            <text x="2" y="15" font-family="sans-serif" font-size="14">Ag</text></svg>"#;
        let img = tiny_skia::Pixmap::decode_png(&svg_to_png(text, 1.0).unwrap()).unwrap();
        let inked = img.pixels().iter().filter(|p| p.alpha() > 128).count();
        assert!(inked > 20, "{inked} glyph pixels");
    }

    #[test]
    fn bad_scales_and_huge_figures_are_refused_before_allocating() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100000" height="10"/>"#;
        assert!(matches!(
            svg_to_png(svg, 1.0),
            Err(PngError::TooLarge { .. })
        ));
        assert!(matches!(svg_to_png(svg, 0.0), Err(PngError::Scale(_))));
        assert!(matches!(svg_to_png("<svg", 1.0), Err(PngError::Svg(_))));
    }
}
