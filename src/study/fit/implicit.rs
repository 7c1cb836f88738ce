//! Derivatives of a reversal frequency by the implicit-function theorem.
//! At a root of the mean velocity, `U(p, f_r(p)) = 0`, so
//!
//! `df_r/dp = -(dU/dp) / (dU/df)`,
//!
//! both partial derivatives taken at the root `f_r` (implicit-function
//! theorem; issue 26 of this project). A derivative then costs a few
//! velocity evaluations at the root instead of a root search at every
//! perturbed parameter, and carries no root-tolerance noise.

use super::problem::{Observation, Problem};
use crate::error::Result;
use crate::robot::Robot;
use nalgebra::DMatrix;
use rayon::prelude::*;

impl Problem<'_> {
    /// The relative step in frequency of `dU/df`: the fit's own step.
    fn frequency_step(&self) -> f64 {
        self.step()
    }

    /// `dU/df` (m/s per Hz) of `robot` at `f`, by a central difference in
    /// `ln f` over [`Self::frequency_step`].
    pub(super) fn velocity_slope(&self, robot: &Robot, f: f64) -> Result<f64> {
        let h = self.frequency_step();
        let p = &self.setup.predictor;
        let (up, down) = (f * h.exp(), f * (-h).exp());
        Ok((p.velocity(robot, up)? - p.velocity(robot, down)?) / (up - down))
    }

    /// The robot of the reversal row `o` from the fitted `robot`.
    fn row_robot(&self, robot: &Robot, o: &Observation, ratio: f64) -> Result<Robot> {
        let what = o.what();
        self.setup
            .geometry
            .robot(robot, ratio, o.short_length_um, &what)
    }

    /// The values the implicit Jacobian differentiates at `x`: a speed
    /// row's residual, a reversal row's velocity (m/s) at its root `roots[i]`
    /// of the unperturbed point; `None` where the robots are not valid or
    /// a value cannot be computed.
    fn row_values(&self, x: &[f64], roots: &[Option<f64>], w: &[f64]) -> Result<Option<Vec<f64>>> {
        let Some(robot) = self.valid_robot(x) else {
            return Ok(None);
        };
        let value = |i: usize| -> Result<Option<f64>> {
            let o = &self.observations[i];
            match roots[i] {
                Some(f) => {
                    let r = self.row_robot(&robot, o, o.ratio)?;
                    self.setup.predictor.velocity(&r, f).map(Some)
                }
                None => Ok(self
                    .predict_weighted(&robot, o, Some(w[i]))?
                    .map(|p| (p.value - o.observed) / w[i])),
            }
        };
        let values: Result<Option<Vec<f64>>> = (0..self.observations.len())
            .into_par_iter()
            .map(value)
            .collect::<Result<Vec<Option<f64>>>>()
            .map(|v| v.into_iter().collect());
        match values {
            Err(crate::error::Error::Cancelled) => Err(crate::error::Error::Cancelled),
            // A trial point whose model fails is refused, as the residuals do.
            Err(_) => Ok(None),
            Ok(v) => Ok(v),
        }
    }

    /// The Jacobian of the weighted residuals at `x` (residuals `r`,
    /// weights `w` held fixed) with each reversal row's column from
    /// `df_r/dx_j = -(dU/dx_j) / (dU/df)` at its root, the speed rows' by
    /// finite differences as before. `None` (the caller differentiates
    /// the residuals instead) where a root's `dU/df` is zero or cannot be
    /// computed.
    pub(super) fn implicit_jacobian(
        &self,
        x: &[f64],
        r: &[f64],
        w: &[f64],
    ) -> Result<Option<DMatrix<f64>>> {
        let base_robot = self.robot(x);
        let roots: Vec<Option<f64>> = self
            .observations
            .iter()
            .enumerate()
            .map(|(i, o)| o.frequency_hz.is_none().then(|| o.observed + r[i] * w[i]))
            .collect();
        let mut slopes = vec![f64::NAN; r.len()];
        for (i, f) in roots.iter().enumerate() {
            if let Some(f) = *f {
                let o = &self.observations[i];
                let Ok(row) = self.row_robot(&base_robot, o, o.ratio) else {
                    return Ok(None);
                };
                match self.velocity_slope(&row, f) {
                    Ok(s) if s.is_finite() && s != 0.0 => slopes[i] = s,
                    _ => return Ok(None),
                }
            }
        }
        let Some(base) = self.row_values(x, &roots, w)? else {
            return Ok(None);
        };
        let mut jac = self.differences(x, &base, &|xp| self.row_values(xp, &roots, w))?;
        for (i, f) in roots.iter().enumerate() {
            if f.is_some() {
                let scale = -1.0 / (slopes[i] * w[i]);
                for j in 0..x.len() {
                    jac[(i, j)] *= scale;
                }
            }
        }
        Ok(Some(jac))
    }

    /// The slope `df_r/dr` in the ratio of the reversal `f` of row `o` of
    /// `robot`: `-(dU/dr) / (dU/df)` at the root, `dU/dr` by the
    /// five-point central difference over `h` and `2h` (three points, or
    /// one-sided, where a side's robot cannot be built or evaluated);
    /// `None` where neither side can, or `dU/df` is 0.
    pub(super) fn implicit_ratio_slope(
        &self,
        robot: &Robot,
        o: &Observation,
        f: f64,
        h: f64,
    ) -> Result<Option<f64>> {
        let p = &self.setup.predictor;
        let at = |ratio: f64| -> Option<f64> {
            if !crate::domain::RATIO.contains(ratio) {
                return None;
            }
            let r = self.row_robot(robot, o, ratio).ok()?;
            p.velocity(&r, f).ok()
        };
        let row = self.row_robot(robot, o, o.ratio)?;
        let du_df = self.velocity_slope(&row, f)?;
        if !(du_df.is_finite() && du_df != 0.0) {
            return Ok(None);
        }
        let du_dr = match (at(o.ratio + h), at(o.ratio - h)) {
            // Five points where the domain allows (error O(h^4)), else three.
            (Some(up), Some(down)) => match (at(o.ratio + 2.0 * h), at(o.ratio - 2.0 * h)) {
                (Some(up2), Some(down2)) => (8.0 * (up - down) - (up2 - down2)) / (12.0 * h),
                _ => (up - down) / (2.0 * h),
            },
            (Some(up), None) => (up - p.velocity(&row, f)?) / h,
            (None, Some(down)) => (p.velocity(&row, f)? - down) / h,
            (None, None) => return Ok(None),
        };
        crate::cancel::check()?;
        Ok(Some(-du_dr / du_df))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::experiment::paper;
    use crate::data::geometry::Geometry;
    use crate::data::parameter::Parameter;
    use crate::numerics::lm::LeastSquares;
    use crate::study::fit::{FitData, FitSetup, SdMeaning, Unknown, observations};
    use crate::study::predict::Predictor;

    #[test]
    fn the_implicit_jacobian_equals_differences_of_whole_root_searches() {
        // An independent reference: the reversal frequency of each group
        // searched afresh at ln(radius) +- h and h/2, the central
        // differences Richardson-extrapolated (error O(h^4)).
        let robot = Robot::default();
        let unknowns = vec![
            Unknown::around(Parameter::RadiusUm, &robot).unwrap(),
            Unknown::around(Parameter::YoungsModulusPa, &robot).unwrap(),
        ];
        let setup = FitSetup::new(robot, Geometry::FixedLong, unknowns, Predictor::steady());
        let data = FitData {
            reversals: paper::figure6_reversals().rows,
            ..FitData::default()
        };
        let obs = observations(&data, SdMeaning::Spread).unwrap();
        let w: Vec<f64> = obs.iter().map(|o| o.sd).collect();
        let problem = Problem {
            setup: &setup,
            observations: &obs,
            weights: Some(&w),
        };
        let x: Vec<f64> = (0..2)
            .map(|j| problem.to_internal(j, setup.unknowns[j].parameter.get(&setup.reference)))
            .collect();
        let r = problem.residuals(&x).unwrap().unwrap();
        let jac = problem.implicit_jacobian(&x, &r, &w).unwrap().unwrap();
        let root = |xp: &[f64], i: usize| -> f64 {
            let o = &obs[i];
            let row = problem.row_robot(&problem.robot(xp), o, o.ratio).unwrap();
            setup.predictor.first_reversal(&row).unwrap().unwrap()
        };
        for j in 0..2 {
            for (i, o) in obs.iter().enumerate() {
                let d = |h: f64| {
                    let (mut up, mut down) = (x.clone(), x.clone());
                    up[j] += h;
                    down[j] -= h;
                    (root(&up, i) - root(&down, i)) / (2.0 * h)
                };
                let want = (4.0 * d(5e-3) - d(1e-2)) / 3.0 / o.sd;
                let got = jac[(i, j)];
                assert!(
                    (got / want - 1.0).abs() < 1e-5,
                    "row {i}, unknown {j}: {got} vs {want}"
                );
            }
        }
    }
}
