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
use crate::numerics::roots::{BrentParams, brent_from};

/// A sign change of `U` between two consecutive nonzero samples: their
/// frequencies (Hz) and velocities (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// The lower sample's frequency.
    pub lower: f64,
    /// The upper sample's frequency.
    pub upper: f64,
    /// `U` at `lower`.
    pub velocity_lower: f64,
    /// `U` at `upper`, of the other sign.
    pub velocity_upper: f64,
}

/// The brackets of the sign changes of `U` over `samples` (in increasing
/// frequency), and whether every sample counted as zero.
#[derive(Debug, Clone, PartialEq)]
pub struct SignChanges {
    /// Each sign change between consecutive nonzero samples, in increasing
    /// frequency.
    pub brackets: Vec<Bracket>,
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
    let mut scan = Scan::new(zero_tolerance);
    let mut brackets = Vec::new();
    for p in samples {
        brackets.extend(scan.push(&p)?);
    }
    Ok(SignChanges {
        brackets,
        balanced: scan.last.is_none(),
    })
}

/// The scan of [`sign_changes`], one sample at a time.
struct Scan {
    zero_tolerance: f64,
    /// The last nonzero sample: frequency and velocity.
    last: Option<(f64, f64)>,
}

impl Scan {
    fn new(zero_tolerance: f64) -> Scan {
        Scan {
            zero_tolerance,
            last: None,
        }
    }

    /// The bracket of a sign change that the sample `p` closes, if any.
    fn push(&mut self, p: &Point) -> Result<Option<Bracket>> {
        if !p.velocity.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".into(),
                context: format!("ratio {}, {} Hz", p.ratio, p.frequency),
            });
        }
        if p.velocity.abs() <= self.zero_tolerance * p.velocity_scale {
            return Ok(None);
        }
        let bracket = match self.last {
            Some((f, u)) if u.signum() != p.velocity.signum() => Some(Bracket {
                lower: f,
                upper: p.frequency,
                velocity_lower: u,
                velocity_upper: p.velocity,
            }),
            _ => None,
        };
        self.last = Some((p.frequency, p.velocity));
        Ok(bracket)
    }
}

/// How far from zero, and from the zero tolerance, a sample of the modal
/// basis must lie, in units of its velocity scale, for the scan to take
/// its class (zero, positive or negative): `1e-8`, where the modal and the
/// full solves differ by at most about `4e-12` of the scale
/// ([`crate::swim::steady::MODAL_SPERM_NUMBER`]; tested below).
const SCAN_MARGIN: f64 = 1e-8;

/// The sample of `model` at `frequency` (Hz) for a scan with
/// `zero_tolerance`: the modal basis's ([`ReadyModel::modal_point`]) where
/// its velocity lies farther than [`SCAN_MARGIN`] of its scale from zero
/// and from the zero tolerance, so that the full solve's sample is of the
/// same class; the full solve's otherwise (and where the modal one fails).
/// The brackets of a scan of these samples are those of the full
/// solve's, and refined from [`Ends::Scanned`] their roots are the full
/// solve's scan's, bit for bit. Where a tail takes the Taylor-series path
/// (sperm numbers below about 1) the sample costs a fraction of the full
/// solve's; elsewhere it is the full solve. There, a failure of the full
/// solve alone (the Taylor path's singular tip block) is not seen where
/// the modal basis succeeds; the sample's class is the same.
pub(crate) fn scan_point(model: &ReadyModel, frequency: f64, zero_tolerance: f64) -> Result<Point> {
    if let Some(p) = model.modal_point(frequency) {
        let (u, s) = (p.velocity.abs(), p.velocity_scale);
        let margin = SCAN_MARGIN * s;
        if u.is_finite()
            && margin.is_finite()
            && u > margin
            && (u - zero_tolerance * s).abs() > margin
        {
            return Ok(p);
        }
    }
    model.point_unchecked(frequency)
}

/// Where the refinement of a bracket takes its end values from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ends {
    /// Evaluated again: the samples may be rounded (a sweep's are its
    /// CSV's values read back, so that computed and read-back chunks give
    /// the same roots).
    Evaluated,
    /// `scan_point`'s samples: their own values where they are the full
    /// solve's (`ReadyModel::scan_sample_is_full`), evaluated again where
    /// they are the modal basis's.
    Scanned,
}

/// The lowest root of `U` bracketed by `samples` of `model` (in increasing
/// frequency), refined: the first of [`roots`], bit for bit, with no
/// sample after its bracket drawn from the iterator (so neither computed
/// nor able to fail the search).
pub fn first_root(
    model: &ReadyModel,
    samples: impl IntoIterator<Item = Result<Point>>,
    zero_tolerance: f64,
    ends: Ends,
    params: &BrentParams,
) -> Result<Option<f64>> {
    let mut scan = Scan::new(zero_tolerance);
    for p in samples {
        if let Some(b) = scan.push(&p?)? {
            return refine(model, &b, ends, params).map(Some);
        }
    }
    Ok(None)
}

/// The root of `U` in the bracket `b` of a sign change, by Brent's method
/// with `params` (its secant and inverse quadratic steps), from the end
/// values `ends` gives: the same bits as Brent's method evaluating the
/// ends itself. A scan's bracket whose samples are the full solve's costs
/// about 4.5 evaluations a root instead of 6.45.
pub fn refine(model: &ReadyModel, b: &Bracket, ends: Ends, params: &BrentParams) -> Result<f64> {
    let value = |f: f64, u: f64| match ends {
        Ends::Scanned if model.scan_sample_is_full(f) => Ok(u),
        _ => model.velocity(f),
    };
    let lower = (b.lower, value(b.lower, b.velocity_lower)?);
    let upper = (b.upper, value(b.upper, b.velocity_upper)?);
    Ok(brent_from(|f| model.velocity(f), lower, upper, params)?.root)
}

/// The root of `U` near the seed `f0` (the steady model's reversal, for
/// the time-domain model): bracketed by widening `[f0 / q, f0 q]` (q =
/// 1.05, 1.1, 1.2, 1.4, 1.7), then refined by Brent's method from the two
/// evaluations that found the bracket.
///
/// # Errors
/// [`Error::RootFinding`] if `U` keeps its sign within a factor 1.7.
pub fn refine_near(model: &ReadyModel, f0: f64, params: &BrentParams) -> Result<f64> {
    for q in [1.05, 1.1, 1.2, 1.4, 1.7] {
        let (lower, upper) = (f0 / q, f0 * q);
        let (u_lower, u_upper) = (model.velocity(lower)?, model.velocity(upper)?);
        if u_lower.signum() != u_upper.signum() {
            let ends = ((lower, u_lower), (upper, u_upper));
            return Ok(brent_from(|f| model.velocity(f), ends.0, ends.1, params)?.root);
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

/// Every root of `U` bracketed by `samples` of `model`, refined from the
/// end values `ends` gives.
pub fn roots(
    model: &ReadyModel,
    samples: impl IntoIterator<Item = Point>,
    zero_tolerance: f64,
    ends: Ends,
    params: &BrentParams,
) -> Result<(Vec<f64>, bool)> {
    let scan = sign_changes(samples, zero_tolerance)?;
    let roots = scan
        .brackets
        .iter()
        .map(|b| refine(model, b, ends, params))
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
        let ends: Vec<(f64, f64)> = scan.brackets.iter().map(|b| (b.lower, b.upper)).collect();
        assert_eq!(ends, vec![(1.0, 3.0), (3.0, 4.0)]);
        assert_eq!(
            (
                scan.brackets[0].velocity_lower,
                scan.brackets[0].velocity_upper
            ),
            (2.0, -1.0)
        );
        assert!(!scan.balanced);
        // Noise of either sign below the tolerance is no reversal.
        let noise = [at(1.0, 1e-12), at(2.0, -1e-12)];
        let scan = sign_changes(noise, 1e-9).unwrap();
        assert!(scan.brackets.is_empty() && scan.balanced);
        assert!(sign_changes([at(1.0, f64::NAN)], 1e-9).is_err());
    }

    /// The first root is the first of all the roots, bit for bit, and the
    /// samples after its bracket are never drawn (an error there is never
    /// seen).
    #[test]
    fn the_first_root_stops_at_its_bracket() {
        use crate::model::Model;
        let robot = crate::robot::Robot::default().with_ratio(1.5);
        let model = Model::steady();
        let ready = model.prepare(&robot).unwrap();
        let grid: Vec<f64> = log_grid(0.05, 500.0, 192).collect();
        let points: Vec<Point> = grid.iter().map(|&f| ready.point(f).unwrap()).collect();
        let (tol, params) = (model.zero_tolerance(), model.refinement());
        let (all, _) = roots(
            &ready,
            points.iter().copied(),
            tol,
            Ends::Evaluated,
            &params,
        )
        .unwrap();
        assert!(!all.is_empty());
        let mut drawn = 0;
        let samples = points.iter().map(|&p| {
            drawn += 1;
            if p.frequency > 2.0 * all[0] {
                Err(Error::input(
                    "test",
                    "a sample past the first bracket was drawn",
                ))
            } else {
                Ok(p)
            }
        });
        let first = first_root(&ready, samples, tol, Ends::Evaluated, &params).unwrap();
        assert_eq!(first.map(f64::to_bits), Some(all[0].to_bits()));
        let upto = grid.iter().filter(|&&f| f <= all[0]).count();
        assert_eq!(drawn, upto + 1, "drawn up to the bracket's upper sample");
        let flat = [at(1.0, 1.0), at(2.0, 2.0)].map(Ok);
        assert_eq!(
            first_root(&ready, flat, tol, Ends::Evaluated, &params).unwrap(),
            None
        );
    }
}
