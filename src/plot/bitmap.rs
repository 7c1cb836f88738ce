//! The PNG path's drawing surface: plotters' bitmap backend with its text
//! set on one baseline.
//!
//! Plotters' own glyph placement rounds each glyph's vertical offset
//! towards zero: glyphs that reach above the baseline's pixel row by a
//! fraction (the digits) and glyphs that stay near it (the decimal point)
//! then land a pixel apart, and small text reads `1·2` for `1.2`. Here each
//! glyph is positioned at the same whole-pixel baseline (and at its
//! sub-pixel pen position along the line) before it is rasterised, and
//! everything else is drawn by the bitmap backend itself. The text is
//! placed where plotters measured it ([`BackendTextStyle::layout_box`]),
//! so layouts do not move.

use super::render::FONT_BYTES;
use ab_glyph::{Font, FontRef, ScaleFont, point};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use std::sync::OnceLock;

/// Plotters' bitmap backend, drawing text on one baseline.
pub(super) struct Baseline<'a>(pub(super) BitMapBackend<'a>);

/// The error of a drawing call on [`Baseline`].
type DrawError<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

/// The embedded font, parsed once.
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok())
        .as_ref()
}

/// A font failure as a drawing error.
fn font_error(message: &str) -> DrawError<'static> {
    DrawingErrorKind::FontError(Box::new(std::io::Error::other(message.to_string())))
}

impl<'a> DrawingBackend for Baseline<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawError<'a>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawError<'a>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawError<'a>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawError<'a>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawError<'a>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawError<'a>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawError<'a>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawError<'a>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawError<'a>> {
        self.0.blit_bitmap(pos, size, src)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawError<'a>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        // The corner of the layout box relative to the anchor `pos`.
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => min_x - max_x,
            HPos::Center => (min_x - max_x) / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => (min_y - max_y) / 2,
            VPos::Bottom => min_y - max_y,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut result = Ok(());
        glyph_pixels(text, style.size() as f32, |x, y, coverage| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if result.is_ok() && x >= 0 && y >= 0 && x < w as i32 && y < h as i32 {
                result = self
                    .0
                    .draw_pixel((x, y), color.mix(f64::from(coverage.min(1.0))));
            }
        })?;
        result
    }
}

/// Calls `pixel(x, y, coverage)` for every pixel the glyphs of `text` at
/// `size` px cover, with (0, 0) the top left corner of the layout box.
///
/// Plotters puts the baseline `size / 2` below the box's top; here it is
/// the same whole pixel row for every glyph, and each glyph starts at its
/// pen position (advances and kerning, in fractions of a pixel).
fn glyph_pixels(
    text: &str,
    size: f32,
    mut pixel: impl FnMut(i32, i32, f32),
) -> Result<(), DrawError<'static>> {
    let font = font().ok_or_else(|| font_error("the embedded font could not be read"))?;
    let scaled = font.as_scaled(size);
    let baseline = (size / 2.0).floor();
    let mut pen = 0.0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(size, point(pen, baseline));
        if let Some(outline) = font.outline_glyph(glyph) {
            let corner = outline.px_bounds().min;
            let (x0, y0) = (corner.x as i32, corner.y as i32);
            outline.draw(|x, y, coverage| pixel(x0 + x as i32, y0 + y as i32, coverage));
        }
        pen += scaled.h_advance(id);
        prev = Some(id);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::glyph_pixels;

    /// The lowest pixel row each glyph of `text` covers (coverage > 0.5).
    fn bottoms(text: &str, size: f32) -> Vec<i32> {
        text.chars()
            .map(|c| {
                let mut bottom = i32::MIN;
                glyph_pixels(&c.to_string(), size, |_, y, cov| {
                    if cov > 0.5 {
                        bottom = bottom.max(y);
                    }
                })
                .unwrap();
                bottom
            })
            .collect()
    }

    /// Regression: at small sizes the decimal point sat a pixel above the
    /// digits' baseline (`1·2`).
    #[test]
    fn decimal_point_sits_on_the_digits_baseline() {
        for size in [10.0, 12.0, 13.0, 15.0, 18.0, 22.0] {
            let b = bottoms("1.2", size);
            assert_eq!(b[0], b[1], "'1' and '.' at {size} px: {b:?}");
            assert_eq!(b[1], b[2], "'.' and '2' at {size} px: {b:?}");
        }
    }
}
