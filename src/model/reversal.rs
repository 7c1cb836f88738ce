//! The reversal search: the one sign-change scan and the one refinement
//! that every study uses (sweeps, predictors, fits, designs).
//!
//! A reversal frequency is a root in `f` of the mean velocity `U(f)` of one
//! robot. Samples of `U` along increasing frequencies are scanned for sign
//! changes, skipping samples with `|U|` at most `zero_tolerance` times the
//! velocity scale ([`super::velocity_scale`]): a robot with identical tails
//! has `U = 0` up to round-off at every frequency, and its round-off signs
//! are no reversals. Each sign change is then refined by Brent's method
//! ([`crate::numerics::roots`]) to the model's tolerance. Two roots closer together
//! than the sample spacing can be missed ([docs/model.md section 10](crate::model_doc#10-studies-reversal-search-calibration-uncertainty-design)).

use super::{Point, ReadyModel};
use crate::error::{Error, Result};
use crate::numerics::roots::{BrentParams, brent};

/// The brackets of the sign changes of `U` over `samples` (in increasing
/// frequency), and whether every sample counted as zero.
#[derive(Debug, Clone, PartialEq)]
pub struct SignChanges {
    /// `(f_lo, f_hi)` of each sign change between consecutive nonzero
    /// samples, in increasing frequency.
    pub brackets: Vec<(f64, f64)>,
    /// True if `|U|` is within the zero tolerance at every sample (as for
    /// identical tails): no direction, so no reversal.
    pub balanced: bool,
}

/// Scans `samples` (frequency, velocity, velocity scale), in increasing
/// frequency, for sign changes of the velocity above `zero_tolerance` times
/// its scale. Fails on a non-finite velocity.
pub fn sign_changes(
    samples: impl IntoIterator<Item = Point>,
    zero_tolerance: f64,
) -> Result<SignChanges> {
    let mut brackets = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    for p in samples {
        if !p.velocity.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".into(),
                context: format!("ratio {}, {} Hz", p.ratio, p.frequency),
            });
        }
        if p.velocity.abs() <= zero_tolerance * p.velocity_scale {
            continue;
        }
        if let Some((f, u)) = last
            && u.signum() != p.velocity.signum()
        {
            brackets.push((f, p.frequency));
        }
        last = Some((p.frequency, p.velocity));
    }
    Ok(SignChanges {
        brackets,
        balanced: last.is_none(),
    })
}

/// The root of `U` in the bracket `(lo, hi)` of a sign change, by Brent's
/// method with `params`.
pub fn refine(model: &ReadyModel, (lo, hi): (f64, f64), params: &BrentParams) -> Result<f64> {
    Ok(brent(|f| model.velocity(f), lo, hi, params)?.root)
}

/// The root of `U` near the seed `f0` (the steady model's reversal, for
/// the time-domain model): bracketed by widening `[f0 / q, f0 q]` (q =
/// 1.05, 1.1, 1.2, 1.4, 1.7), then refined as [`refine`].
///
/// # Errors
/// [`Error::RootFinding`] if `U` keeps its sign within a factor 1.7.
pub fn refine_near(model: &ReadyModel, f0: f64, params: &BrentParams) -> Result<f64> {
    for q in [1.05, 1.1, 1.2, 1.4, 1.7] {
        let (a, b) = (f0 / q, f0 * q);
        if model.velocity(a)?.signum() != model.velocity(b)?.signum() {
            return refine(model, (a, b), params);
        }
    }
    Err(Error::RootFinding {
        lower: f0 / 1.7,
        upper: f0 * 1.7,
        reason: format!(
            "the time-domain velocity of the ratio-{} robot does not change sign within a factor 1.7 of the steady model's reversal at {f0} Hz",
            model.ratio()
        ),
    })
}

/// Every root of `U` bracketed by `samples` of `model`, refined.
pub fn roots(
    model: &ReadyModel,
    samples: impl IntoIterator<Item = Point>,
    zero_tolerance: f64,
    params: &BrentParams,
) -> Result<(Vec<f64>, bool)> {
    let scan = sign_changes(samples, zero_tolerance)?;
    let roots = scan
        .brackets
        .iter()
        .map(|&b| refine(model, b, params))
        .collect::<Result<Vec<f64>>>()?;
    Ok((roots, scan.balanced))
}

/// `n + 1` frequencies from `lower` to `upper` (> `lower` > 0), evenly
/// spaced in the logarithm: `f_i = lower (upper / lower)^(i / n)`.
pub fn log_grid(lower: f64, upper: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| lower * (upper / lower).powf(i as f64 / n as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(frequency: f64, velocity: f64) -> Point {
        Point {
            ratio: 1.5,
            frequency,
            velocity,
            head_angle_amplitude: 0.0,
            head_lateral_amplitude: 0.0,
            thrust_short: 0.0,
            thrust_long: 0.0,
            thrust_head: 0.0,
            sperm_short: 0.0,
            sperm_long: 0.0,
            balance_residual: 0.0,
            velocity_scale: 1.0,
            periodic_error: 0.0,
        }
    }

    #[test]
    fn zeros_are_skipped_and_every_sign_change_is_bracketed() {
        let s = [at(1.0, 2.0), at(2.0, 1e-12), at(3.0, -1.0), at(4.0, 3.0)];
        let scan = sign_changes(s, 1e-9).unwrap();
        assert_eq!(scan.brackets, vec![(1.0, 3.0), (3.0, 4.0)]);
        assert!(!scan.balanced);
        // Noise of either sign below the tolerance is no reversal.
        let noise = [at(1.0, 1e-12), at(2.0, -1e-12)];
        let scan = sign_changes(noise, 1e-9).unwrap();
        assert!(scan.brackets.is_empty() && scan.balanced);
        assert!(sign_changes([at(1.0, f64::NAN)], 1e-9).is_err());
    }
}
