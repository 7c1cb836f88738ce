//! The settings of a picture, known without the `plot` feature (a study's
//! specification records them): its format, its size and the scale of a
//! PNG.

use crate::error::{Error, Result};

/// The format of a picture file: SVG or PNG.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PictureFormat {
    /// Scalable vector graphics.
    #[default]
    Svg,
    /// PNG bitmap.
    Png,
}

impl PictureFormat {
    /// The file extension.
    pub fn ext(self) -> &'static str {
        match self {
            PictureFormat::Svg => "svg",
            PictureFormat::Png => "png",
        }
    }
}

/// Smallest and largest accepted side of a picture's layout, in pixels
/// (below 600 px the legends and tick labels of the strobe, the steering
/// picture and the field map crowd; a small PNG is a 600 px layout at
/// scale 1).
pub const PICTURE_PX: std::ops::RangeInclusive<u32> = 600..=10000;

/// Smallest and largest accepted scale of a PNG: its pixels per pixel of
/// the layout.
pub const PICTURE_SCALE: std::ops::RangeInclusive<u32> = 1..=8;

/// The scale of a PNG when none is asked: twice the layout's pixels, so
/// that the default PNG (1800 px wide for the velocity map) is fit for
/// print.
pub const DEFAULT_PNG_SCALE: u32 = 2;

/// The size asked of a picture: its layout in pixels (the SVG's `width`
/// and `height`, whose user units are these pixels) and, for a PNG, the
/// scale at which that layout is rasterised. Text keeps its size in layout
/// pixels (15 px tick labels): a wider layout has more room, not larger
/// letters; a larger scale draws the same layout with more pixels.
///
/// A side left `None` is the picture's own (each picture has a default
/// size) or, when only the other side is given, follows it in the
/// picture's default proportions (within [`PICTURE_PX`]).
/// [`PictureSize::default`] is every picture's own size at the default
/// scale. With the `cli` feature, also the command line's flags.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
#[serde(deny_unknown_fields, default)]
pub struct PictureSize {
    /// Width in pixels, in [`PICTURE_PX`]; default: the picture's own.
    #[cfg_attr(
        feature = "cli",
        arg(
            long = "width",
            value_name = "PX",
            help = "Width of the pictures' layout in pixels, in [600, 10000]: an SVG's width, a \
                    PNG's width before --scale (text keeps its size) [default: each picture's \
                    own, or in its proportions to --height]"
        )
    )]
    pub width_px: Option<u32>,
    /// Height in pixels, in [`PICTURE_PX`]; default: the picture's own.
    #[cfg_attr(
        feature = "cli",
        arg(
            long = "height",
            value_name = "PX",
            help = "Height of the pictures' layout in pixels, in [600, 10000] [default: each \
                    picture's own, or in its proportions to --width]"
        )
    )]
    pub height_px: Option<u32>,
    /// Pixels of a PNG per pixel of the layout, a whole number in
    /// [`PICTURE_SCALE`]; default [`DEFAULT_PNG_SCALE`]. An SVG has no
    /// pixels: it is the same at every scale, and the scale is not used.
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "N",
            help = "Pixels of a PNG per pixel of the layout, in [1, 8]: a PNG is --width x N \
                    pixels wide with the layout of --width; an SVG is the same at every scale \
                    [default: 2]"
        )
    )]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<u32>,
}

impl PictureSize {
    /// A size with both sides given, at the default scale.
    pub fn new(width_px: u32, height_px: u32) -> PictureSize {
        PictureSize {
            width_px: Some(width_px),
            height_px: Some(height_px),
            scale: None,
        }
    }

    /// This size at `scale` (a PNG's pixels per layout pixel).
    pub fn scaled(self, scale: u32) -> PictureSize {
        PictureSize {
            scale: Some(scale),
            ..self
        }
    }

    /// True if both sides are the pictures' own and the scale the default.
    pub fn is_default(&self) -> bool {
        *self == PictureSize::default()
    }

    /// The scale of a PNG: the one asked, else [`DEFAULT_PNG_SCALE`].
    pub fn png_scale(&self) -> u32 {
        self.scale.unwrap_or(DEFAULT_PNG_SCALE)
    }

    /// Checks that each given side is in [`PICTURE_PX`] and the scale in
    /// [`PICTURE_SCALE`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `width_px`, `height_px` or
    /// `scale`.
    pub fn validate(&self) -> Result<()> {
        let sides = [("width_px", self.width_px), ("height_px", self.height_px)];
        for (name, side) in sides {
            if let Some(v) = side.filter(|v| !PICTURE_PX.contains(v)) {
                return Err(out_of(name, v, &PICTURE_PX, "pixels"));
            }
        }
        if let Some(v) = self.scale.filter(|v| !PICTURE_SCALE.contains(v)) {
            return Err(out_of(
                "scale",
                v,
                &PICTURE_SCALE,
                "pixels per layout pixel",
            ));
        }
        Ok(())
    }

    /// The (width, height) in pixels of a picture whose own size is
    /// `own`: the sides given, a missing side in `own`'s proportions.
    pub fn resolve(&self, own: (u32, u32)) -> (u32, u32) {
        let follow = |given: u32, along: u32, across: u32| {
            let v = (f64::from(given) * f64::from(across) / f64::from(along.max(1))).round();
            (v as u32).clamp(*PICTURE_PX.start(), *PICTURE_PX.end())
        };
        match (self.width_px, self.height_px) {
            (Some(w), Some(h)) => (w, h),
            (Some(w), None) => (w, follow(w, own.0, own.1)),
            (None, Some(h)) => (follow(h, own.1, own.0), h),
            (None, None) => own,
        }
    }
}

/// The error of a setting `name` = `value` outside `range`, whole `unit`s.
fn out_of(name: &str, value: u32, range: &std::ops::RangeInclusive<u32>, unit: &str) -> Error {
    Error::invalid(
        name,
        f64::from(value),
        format!(
            "a whole number of {unit} in [{}, {}]",
            range.start(),
            range.end()
        ),
    )
}
