//! Pictures, as SVG or PNG: the velocity map of a sweep over (ratio,
//! frequency) with the reversal curve on top ([`velocity_map`]), the
//! magnet's field over a plane ([`field_map`]) and the field at the centre
//! over one period of the drive ([`field_period`]), a strobe of a swimming
//! robot ([`swim_strobe`]), an indentation curve with its analysis
//! ([`indentation_curve`]), and general x-y charts ([`xy_chart`]) and
//! histograms ([`histogram`]).
//!
//! Built only with the `plot` feature (on by default through `cli`). Text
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
//! ([`crate::io::atomic_write`]): a failed render never leaves a partial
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
//! | `bitmap`    | the PNG drawing surface, its text on one baseline           |
//! | `axes`      | tick labels and framed axes shared by the heatmaps          |
//! | `grid`      | heatmap cell edges and cells                                |
//! | `colour`    | colour scales and colour bars                               |

mod axes;
mod bitmap;
mod chart;
mod colour;
mod field;
mod grid;
mod indent;
mod render;
mod swim;
mod velocity;

pub use crate::io::{PICTURE_PX, PictureSize};
pub use chart::{Chart, Histogram, Marker, Series, SeriesStyle, histogram, xy_chart};
pub use field::{field_map, field_period};
pub use indent::indentation_curve;
pub use render::PictureFile;
pub use swim::swim_strobe;
pub use velocity::{velocity_map, velocity_map_titled};
