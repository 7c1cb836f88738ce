//! Ranges taken from the data: the extent of values with half-widths, and
//! that extent widened by a margin.

use crate::error::{Error, Result};
use std::ops::Range;

/// Margin added on each side of a range taken from the data, as a fraction
/// of its span.
pub(super) const MARGIN: f64 = 0.05;

/// The smallest interval holding `value +- half_width` for all the pairs,
/// `None` if there are none.
pub(super) fn extent(pairs: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    pairs.fold(None, |acc, (v, e)| {
        let (lo, hi) = acc.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
        Some((lo.min(v - e), hi.max(v + e)))
    })
}

/// Whether `lo < hi` by more than float noise.
pub(super) fn distinct(lo: f64, hi: f64) -> bool {
    hi - lo > 1e-12 * lo.abs().max(hi.abs())
}

/// The range `[lo, hi]` widened by 5 % of its span on each side; a single
/// value (up to float noise) gets a range 10 % of its size wide (or 1 for
/// zero). `axis` names the axis in the error.
pub(super) fn padded(axis: &str, (lo, hi): (f64, f64)) -> Result<Range<f64>> {
    let (a, b) = if distinct(lo, hi) {
        let m = MARGIN * (hi - lo);
        (lo - m, hi + m)
    } else {
        let mid = lo / 2.0 + hi / 2.0;
        let half = if mid != 0.0 { 0.05 * mid.abs() } else { 0.5 };
        (mid - half, mid + half)
    };
    if a.is_finite() && b.is_finite() && a < b {
        Ok(a..b)
    } else {
        Err(Error::InvalidInput {
            name: "chart".to_string(),
            message: format!("the {axis} values span [{lo:e}, {hi:e}], too wide a range to draw"),
        })
    }
}
