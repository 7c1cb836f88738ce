//! The PNG of a picture: its SVG document rasterised by resvg (anti-aliased
//! paths, text shaped and drawn from the outlines of the embedded font),
//! at a scale of pixels per layout pixel.
//!
//! The only font the rasteriser sees is the embedded DejaVu Sans: every
//! font family of the document resolves to it and no system font is ever
//! looked up, so the same SVG gives the same PNG bytes on every machine.

use super::render::FONT_BYTES;
use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{self, FontData, FontKey, FontResolver};

/// The resolver of every font to the embedded one.
struct EmbeddedFont;

impl FontResolver for EmbeddedFont {
    fn select_font(&self, _font: &usvg::Font) -> Option<FontKey> {
        Some(FontKey(0))
    }

    fn select_fallback(&self, _c: char, _font: &usvg::Font, _used: &[FontKey]) -> Option<FontKey> {
        // One font only: a character it lacks is not drawn.
        None
    }

    fn load(&self, _key: FontKey) -> Option<FontData> {
        Some(FontData::new(FONT_BYTES, 0))
    }
}

/// The PNG bytes of the SVG document `svg` drawn at `scale` pixels per
/// pixel of its layout: `width x scale` by `height x scale` pixels.
///
/// # Errors
/// A message if the document cannot be read (a bug of the SVG writer) or
/// the bitmap cannot be made or encoded.
pub(super) fn png(svg: &str, scale: u32) -> Result<Vec<u8>, String> {
    let options = usvg::Options {
        font_family: "DejaVu Sans".to_string(),
        ..usvg::Options::default()
    };
    let resolvers = usvg::Resolvers {
        font: &EmbeddedFont,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &options, &resolvers).map_err(|e| e.to_string())?;
    let size = tree.size().to_int_size();
    let (w, h) = (size.width() * scale, size.height() * scale);
    let mut pixmap =
        Pixmap::new(w, h).ok_or_else(|| format!("a bitmap of {w} x {h} pixels cannot be made"))?;
    // An opaque white page under the picture's own background.
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    let k = scale as f32;
    resvg::render(&tree, Transform::from_scale(k, k), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| e.to_string())
}
