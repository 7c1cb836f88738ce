//! General pictures of measured or computed numbers: x-y charts
//! ([`xy_chart`]) with lines, dashed lines or markers with error bars,
//! shaded x-bands and horizontal reference lines; and histograms
//! ([`histogram()`]) with vertical marker lines (mean, quantiles, a measured
//! value, a measurement with its ± sd band). Both are 900 x 600 px unless
//! the file asks another size ([`crate::plot::PictureSize`]); a chart's
//! legend is in the upper right corner, a histogram's below the plot (its
//! marker lines span the full height, so no corner is free).
//!
//! When the y range comes from the data, its top is raised just enough that
//! nothing under the legend is covered by it. With fixed ranges the data
//! are clipped to the plot area.
//!
//! Both kinds are checked into one `Figure` (`figure`), drawn in one order:
//!
//! | module      | contents                                                  |
//! |-------------|-----------------------------------------------------------|
//! | `xy`        | [`Chart`], [`Series`], [`SeriesStyle`]; checks and ranges |
//! | `series`    | drawing series with error bars, bands, reference lines    |
//! | `clip`      | clipping segments and polylines to the plot area          |
//! | `histogram` | binning, marker lines and bars of a histogram             |
//! | `legend`    | legend entries, their size and the room made for them     |
//! | `range`     | data ranges with their margins                            |
//! | `figure`    | the checked figure, its plane and its drawing order       |

mod clip;
mod figure;
mod histogram;
mod legend;
mod range;
mod series;
mod xy;

pub use histogram::{Histogram, Marker, Spread, histogram};
pub use xy::{Chart, Series, SeriesStyle, xy_chart};
