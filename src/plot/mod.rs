//! Pictures, as SVG or PNG: the velocity map of a sweep over (ratio,
//! frequency) with the reversal curve on top ([`velocity_map`]), the
//! magnet's field over a plane ([`field_map`]) and the field at the centre
//! over one period of the drive ([`field_period`]), a strobe of a swimming
//! robot ([`swim_strobe`]), an indentation curve with its analysis
//! ([`indentation_curve`]), and general x-y charts ([`xy_chart`]) and
//! histograms ([`histogram`]).
//!
//! The drawing is built only with the `plot` feature (on by default
//! through `cli`); the picture settings ([`settings`]) always are, since a
//! study's specification records them. Text
//! is set in DejaVu Sans, embedded in the crate (`data/fonts`), so the
//! pictures look the same on every machine and need no system fonts.
//!
//! Every picture function takes a [`PictureFile`]: a path alone draws the
//! picture at its own size, `(path, size)` at the [`PictureSize`] asked
//! (sides in [`PICTURE_PX`]; text keeps its size in pixels). Labels write
//! µ and ± (`µm/s`, `mean ± sd`).
//!
//! The format follows the extension: `.png` (any case) gives a PNG bitmap,
//! anything else an SVG document. Files are written atomically
//! ([`crate::fs::atomic_write`]): a failed render never leaves a partial
//! picture.
//!
//! # Layout
//!
//! One picture (or family of pictures) per module, and the shared pieces
//! beside them:
//!
//! | module      | what it draws or provides                                   |
//! |-------------|-------------------------------------------------------------|
//! | `velocity`  | the velocity map of a sweep ([`velocity_map`])              |
//! | `field`     | the field map and the field over one period                 |
//! | `swim`      | the strobe and trajectory of a swimming robot               |
//! | `indent`    | a load-displacement curve with its fitted unloading law     |
//! | `chart`     | x-y charts and histograms                                   |
//! | `render`    | the `Picture` trait, the font, SVG and PNG files           |
//! | `raster`    | the PNG: the SVG rasterised, anti-aliased, at a scale       |
//! | `axes`      | tick labels and framed axes of every chart                  |
//! | `grid`      | heatmap cell edges and cells                                |
//! | `colour`    | colour scales and colour bars                               |

#[cfg(feature = "plot")]
mod axes;
#[cfg(feature = "plot")]
mod chart;
#[cfg(feature = "plot")]
mod colour;
#[cfg(feature = "plot")]
mod field;
#[cfg(feature = "plot")]
mod grid;
#[cfg(feature = "plot")]
mod indent;
#[cfg(feature = "plot")]
mod raster;
#[cfg(feature = "plot")]
mod render;
#[cfg(feature = "plot")]
mod swim;
#[cfg(feature = "plot")]
mod velocity;

pub mod settings;

#[cfg(feature = "plot")]
pub use chart::{Chart, Histogram, Marker, Series, SeriesStyle, Spread, histogram, xy_chart};
#[cfg(feature = "plot")]
pub use field::{field_map, field_period};
#[cfg(feature = "plot")]
pub use indent::indentation_curve;
#[cfg(feature = "plot")]
pub use render::{PictureFile, render};
pub use settings::{DEFAULT_PNG_SCALE, PICTURE_PX, PICTURE_SCALE, PictureFormat, PictureSize};
#[cfg(feature = "plot")]
pub use swim::swim_strobe;
#[cfg(feature = "plot")]
pub use velocity::{VelocityGrid, velocity_map, velocity_map_titled};
