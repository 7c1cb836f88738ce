//! What a model predicts for one robot: its mean speed at a frequency and
//! its reversal frequencies, with either model.
//!
//! The calibration ([`crate::study::fit`]), uncertainty ([`crate::study::uncertainty`])
//! and design ([`crate::study::design`]) tools ask these two questions of many
//! robots; a [`Predictor`] answers them with the steady-periodic model
//! ([`crate::swim::steady`], about a millisecond for all the reversals of a
//! robot) or the time-domain model ([`crate::model`],
//! about half a second a point).
//!
//! **The reversal frequency** of a robot is the lowest frequency at which
//! its mean velocity changes sign, searched over [`Predictor::search_hz`]
//! (0.05-500 Hz by default, wider than any drive band so that a fit can
//! move a reversal across the band's edge continuously). The steady model
//! scans `U` on a logarithmic grid (48 points a decade) and refines each
//! sign change by Brent's method; two roots closer than 5 % in frequency
//! can be missed. The scan's samples come from the modal basis wherever
//! that settles their sign (`reversal::scan_point`), so the brackets and
//! roots are those of the full solve's samples, at a fraction of the cost
//! below a sperm number of about 1. The time-domain model starts from the steady model's
//! (Euler-Bernoulli) roots, brackets each within a factor of about 1.7 and
//! refines it to the periodic tolerance; a root the steady model lacks is
//! not searched for (the two models' roots differ by at most 5 % over the
//! paper's range, see the README).

use crate::error::{Error, Result};
use crate::model::{Model, ReadyModel, reversal};
use crate::robot::Robot;

/// Speeds and reversal frequencies of robots, from one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Predictor {
    /// The model and its settings.
    pub model: Model,
    /// Frequency range (Hz) searched for reversals. Default `(0.05, 500)`.
    pub search_hz: (f64, f64),
    /// Scan points per decade of frequency. Default 48.
    pub points_per_decade: usize,
}

impl Predictor {
    /// `model`, searching 0.05-500 Hz at 48 points a decade.
    pub fn new(model: Model) -> Predictor {
        Predictor {
            model,
            search_hz: (0.05, 500.0),
            points_per_decade: 48,
        }
    }

    /// The steady model with default parameters.
    pub fn steady() -> Predictor {
        Predictor::new(Model::steady())
    }

    /// Typical relative accuracy of this model's answers, which sets the
    /// finite-difference steps of a fit: `1e-10` (steady), `1e-4` (the
    /// time-domain model's periodic tolerance).
    pub fn relative_accuracy(&self) -> f64 {
        self.model.relative_accuracy()
    }

    /// Mean swimming velocity (m/s, positive toward the short tail's side,
    /// i.e. long tail pushing) of `robot` at `frequency` (Hz).
    pub fn velocity(&self, robot: &Robot, frequency: f64) -> Result<f64> {
        crate::error::require_positive("frequency_hz", frequency)?;
        let u = self.model.prepare(robot)?.velocity(frequency)?;
        if !u.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".into(),
                context: format!("ratio {}, {frequency} Hz", robot.tails.ratio),
            });
        }
        Ok(u)
    }

    /// Every reversal frequency (Hz) of `robot` in `[lower, upper]`, in
    /// increasing order; empty if `U` keeps its sign (or vanishes, as for
    /// identical tails).
    pub fn reversals(&self, robot: &Robot, lower: f64, upper: f64) -> Result<Vec<f64>> {
        if !(lower.is_finite() && upper.is_finite() && 0.0 < lower && lower < upper) {
            return Err(Error::InvalidInput {
                name: "reversal search range".into(),
                message: format!("[{lower}, {upper}] Hz: expected 0 < lower < upper, finite"),
            });
        }
        if self.model.is_steady() {
            return self.scan(&self.model, robot, lower, upper);
        }
        // Seeds a little beyond the range, so that a root the nonlinearity
        // moves into it is not lost.
        let seeds = self.scan(&self.model.linear_seed(), robot, lower / 1.2, upper * 1.2)?;
        let model = self.model.prepare(robot)?;
        let mut out = Vec::new();
        for f0 in seeds {
            let f = self.refine_near(&model, f0)?;
            if (lower..=upper).contains(&f) {
                out.push(f);
            }
        }
        Ok(out)
    }

    /// The lowest reversal frequency (Hz) in [`Predictor::search_hz`], or
    /// `None` if there is none: the scan stops at the first sign change, so
    /// the grid above it is never evaluated.
    pub fn first_reversal(&self, robot: &Robot) -> Result<Option<f64>> {
        let (lo, hi) = self.search_hz;
        let seed = self.model.linear_seed();
        match self.first_scanned(&seed, robot, lo, hi)? {
            None => Ok(None),
            Some(f) if self.model.is_steady() => Ok(Some(f)),
            Some(f0) => Ok(Some(self.refine_near(&self.model.prepare(robot)?, f0)?)),
        }
    }

    /// The first of [`Predictor::scan`]'s roots, bit for bit, with the grid
    /// evaluated only up to its bracket ([`reversal::first_root`]).
    fn first_scanned(
        &self,
        model: &Model,
        robot: &Robot,
        lower: f64,
        upper: f64,
    ) -> Result<Option<f64>> {
        let prepared = model.prepare(robot)?;
        let tol = model.zero_tolerance();
        let samples = reversal::log_grid(lower, upper, self.grid_intervals(lower, upper))
            .map(|f| reversal::scan_point(&prepared, f, tol));
        reversal::first_root(
            &prepared,
            samples,
            model.zero_tolerance(),
            reversal::Ends::Scanned,
            &model.refinement(),
        )
    }

    /// The intervals of the log grid of [`Predictor::scan`] over `[lower,
    /// upper]`: [`Predictor::points_per_decade`] (at least 4) a decade, and
    /// at least 2.
    fn grid_intervals(&self, lower: f64, upper: f64) -> usize {
        let decades = (upper / lower).log10();
        ((decades * self.points_per_decade.max(4) as f64).ceil() as usize).max(2)
    }

    /// The roots of the steady `model`'s `U` found on a log grid over
    /// `[lower, upper]` ([`Predictor::points_per_decade`]) and refined.
    fn scan(&self, model: &Model, robot: &Robot, lower: f64, upper: f64) -> Result<Vec<f64>> {
        let prepared = model.prepare(robot)?;
        let n = self.grid_intervals(lower, upper);
        let tol = model.zero_tolerance();
        let samples = reversal::log_grid(lower, upper, n)
            .map(|f| reversal::scan_point(&prepared, f, tol))
            .collect::<Result<Vec<_>>>()?;
        let (roots, _) = reversal::roots(
            &prepared,
            samples,
            model.zero_tolerance(),
            reversal::Ends::Scanned,
            &model.refinement(),
        )?;
        Ok(roots)
    }

    /// The time-domain root near the steady seed `f0`
    /// ([`reversal::refine_near`]).
    fn refine_near(&self, model: &ReadyModel, f0: f64) -> Result<f64> {
        reversal::refine_near(model, f0, &self.model.refinement())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::BeamModel;

    #[test]
    fn the_steady_first_reversal_is_the_sweep_root() {
        // The default robot's reversal (Hz) at ratio 1.5 (README, issue 2).
        let p = Predictor::steady();
        let f = p.first_reversal(&Robot::default()).unwrap().unwrap();
        assert!((f - 4.375107).abs() < 2e-6, "{f}");
        let u_lo = p.velocity(&Robot::default(), f * 0.99).unwrap();
        let u_hi = p.velocity(&Robot::default(), f * 1.01).unwrap();
        assert!(u_lo > 0.0 && u_hi < 0.0);
        // Identical tails: no reversal at all.
        assert_eq!(
            p.first_reversal(&Robot::default().with_ratio(1.0)).unwrap(),
            None
        );
    }

    /// The shipped robots at ratios from 1.05 to 6 with either beam
    /// theory, prepared for the steady model.
    fn prepared_robots() -> Vec<(String, Robot, Model, ReadyModel)> {
        let mut out = Vec::new();
        for name in crate::data::robots::names() {
            let robot = crate::data::robots::named(name).unwrap();
            for ratio in [1.05, 1.24, 1.5, 2.14, 3.0, 6.0] {
                for beam in [BeamModel::TimoshenkoRayleigh, BeamModel::EulerBernoulli] {
                    let model = Model::Steady(crate::model::Steady {
                        beam,
                        ..Default::default()
                    });
                    let robot = robot.with_ratio(ratio);
                    let ready = model.prepare(&robot).unwrap();
                    out.push((format!("{name} ratio {ratio} {beam}"), robot, model, ready));
                }
            }
        }
        out
    }

    #[test]
    fn the_modal_scan_samples_keep_close_to_the_full_solve() {
        // Over the scan's grid, 0.05-500 Hz at 48 a decade: the velocity
        // and its scale within 1e-11 of the scale, a thousandth of the
        // scan's margin (reversal::SCAN_MARGIN, 1e-8).
        let (mut worst, mut modal) = (0.0f64, 0);
        for (label, _, _, ready) in prepared_robots() {
            for f in reversal::log_grid(0.05, 500.0, 192) {
                let (Some(m), Ok(p)) = (ready.modal_point(f), ready.point_unchecked(f)) else {
                    continue;
                };
                modal += 1;
                let du = (m.velocity - p.velocity).abs() / p.velocity_scale;
                let ds = (m.velocity_scale - p.velocity_scale).abs() / p.velocity_scale;
                assert!(du.max(ds) < 1e-11, "{label}, {f} Hz: {du:e}, {ds:e}");
                worst = worst.max(du).max(ds);
            }
        }
        assert!(modal > 5_000, "{modal} modal samples");
        eprintln!("largest difference {worst:e} of the scale over {modal} samples");
    }

    /// A random robot about the default one (lengths, radii, the long
    /// tail's own radius, modulus, viscosity, moment, a wall) and a steady
    /// model of either beam theory.
    fn random_robot(stream: &mut crate::numerics::random::Stream, case: usize) -> (Robot, Model) {
        use crate::data::parameter::Parameter as P;
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * stream.uniform();
        let base = Robot::default();
        let mut params = vec![P::Ratio, P::ShortLengthUm, P::RadiusUm, P::YoungsModulusPa];
        let mut values = vec![
            u(1.02, 8.0),
            base.tails.short_length_um * u(0.5, 2.0),
            u(1.0, 6.0),
            base.tails.youngs_modulus_pa * 10f64.powf(u(-0.7, 0.7)),
        ];
        params.extend([P::ViscosityPaS, P::MagneticMomentAM2]);
        values.push(base.fluid.viscosity_pa_s * 10f64.powf(u(-0.5, 1.5)));
        values.push(base.head.magnetic_moment_a_m2 * u(0.3, 3.0));
        if case.is_multiple_of(3) {
            params.push(P::LongRadiusUm);
            values.push(u(1.0, 6.0));
        }
        if case % 4 == 1 {
            params.push(P::WallDistanceUm);
            values.push(u(40.0, 200.0));
        }
        let mut robot = base;
        P::set_all(&params, &values, &mut robot);
        let beam = [BeamModel::TimoshenkoRayleigh, BeamModel::EulerBernoulli][case % 2];
        let model = Model::Steady(crate::model::Steady {
            beam,
            ..Default::default()
        });
        (robot, model)
    }

    /// Random robots: every root of the scan of modal samples is the full
    /// solve's scan's (each end evaluated again), bit for bit, and so is
    /// the first.
    #[test]
    fn random_robots_keep_the_roots_of_the_full_solves_scan() {
        let mut stream = crate::numerics::random::Stream::new(26, 0);
        let (mut robots, mut roots) = (0, 0);
        for case in 0..400 {
            let (robot, model) = random_robot(&mut stream, case);
            let Ok(ready) = model.prepare(&robot) else {
                continue;
            };
            let grid = reversal::log_grid(0.05, 500.0, 192);
            let Ok(full) = grid
                .map(|f| ready.point_unchecked(f))
                .collect::<Result<Vec<_>>>()
            else {
                continue;
            };
            let refine = model.refinement();
            let ends = reversal::Ends::Evaluated;
            let (want, _) = reversal::roots(&ready, full, 1e-9, ends, &refine).unwrap();
            let p = Predictor::new(model);
            let got = p.reversals(&robot, 0.05, 500.0).unwrap();
            let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "case {case}: {robot:?}");
            let first = p.first_reversal(&robot).unwrap();
            assert_eq!(
                first.map(f64::to_bits),
                want.first().map(|f| f.to_bits()),
                "case {case}"
            );
            robots += 1;
            roots += want.len();
        }
        assert!(
            robots > 300 && roots > 300,
            "{robots} robots, {roots} roots"
        );
    }

    #[test]
    fn the_first_reversal_is_that_of_the_full_solves_scan() {
        let mut found = 0;
        for (label, robot, model, ready) in prepared_robots() {
            let full = reversal::log_grid(0.05, 500.0, 192).map(|f| ready.point_unchecked(f));
            let ends = reversal::Ends::Evaluated;
            let want = reversal::first_root(&ready, full, 1e-9, ends, &model.refinement());
            let got = Predictor::new(model).first_reversal(&robot);
            let (got, want) = (got.unwrap(), want.unwrap());
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{label}");
            found += usize::from(got.is_some());
        }
        assert_eq!(found, 36, "every robot reverses in the band");
    }
}
