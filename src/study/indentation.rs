//! Nanoindentation as a study: a set of curves analysed by Oliver-Pharr
//! ([`crate::indent`], paper Eqs. 4-5), their mean modulus, the results
//! table and the robot file that carries the modulus.

use crate::error::{Result, require_positive, require_within};
use crate::indent::{IndentParams, IndentResult, Tip};
use crate::robot::Robot;
use std::path::Path;

/// Largest number of rows read from a curve file.
pub const MAX_CURVE_ROWS: usize = 10_000_000;

impl IndentParams {
    /// Checks every parameter: tip radius in `(0, 1e4]` um, tip modulus
    /// `> 0`, Poisson ratios in `(-1, 0.5]`, `epsilon` and the fitted
    /// fraction in `(0, 1]`.
    pub fn validate(&self) -> Result<()> {
        if let Tip::Sphere(r) | Tip::Paraboloid(r) = self.tip {
            require_within("tip_radius_um", r * 1e6, 0.0, 1e4, "(0, 1e4]")?;
        }
        require_positive("tip_modulus_pa", self.tip_modulus)?;
        require_within("tip_poisson", self.tip_poisson, -1.0, 0.5, "(-1, 0.5]")?;
        require_within(
            "sample_poisson",
            self.sample_poisson,
            -1.0,
            0.5,
            "(-1, 0.5]",
        )?;
        require_within("epsilon", self.epsilon, 0.0, 1.0, "(0, 1]")?;
        require_within("fit_fraction", self.fit_fraction, 0.0, 1.0, "(0, 1]")
    }
}

/// A curve file: CSV with columns `depth_nm,load_un` (others ignored), as
/// depths (m) and loads (N).
pub fn read_curve(path: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let rows = crate::table::read_columns(path, ["depth_nm", "load_un"], MAX_CURVE_ROWS)?;
    let h = rows.iter().map(|r| r[0] / 1e9).collect();
    let p = rows.iter().map(|r| r[1] / 1e6).collect();
    Ok((h, p))
}

/// The mean and sample sd (`n - 1`; 0 for one curve) of the moduli (Pa).
pub fn modulus_mean_sd(results: &[IndentResult]) -> (f64, f64) {
    let n = results.len() as f64;
    let mean = results.iter().map(|r| r.youngs_modulus).sum::<f64>() / n;
    let sd = if results.len() > 1 {
        let ss: f64 = results
            .iter()
            .map(|r| (r.youngs_modulus - mean).powi(2))
            .sum();
        (ss / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (mean, sd)
}

/// Writes the results as CSV, one row per curve (`names` in the first
/// column, with `,`, `"` and newlines replaced by `_`).
pub fn write_results_csv(path: &Path, names: &[String], results: &[IndentResult]) -> Result<()> {
    let mut text = String::from(
        "file,stiffness_n_m,contact_depth_nm,contact_area_um2,reduced_modulus_pa,youngs_modulus_pa,hardness_pa,fit_exponent,fit_rms_relative\n",
    );
    for (name, r) in names.iter().zip(results) {
        text.push_str(&name.replace([',', '\n', '"'], "_"));
        for v in [
            r.stiffness,
            r.contact_depth * 1e9,
            r.contact_area * 1e12,
            r.reduced_modulus,
            r.youngs_modulus,
            r.hardness,
            r.fit.2,
            r.fit_rms,
        ] {
            text.push(',');
            text.push_str(ryu::Buffer::new().format_finite(v));
        }
        text.push('\n');
    }
    crate::io::write_text(path, &text)
}

/// `robot` with the mean modulus of `results` as its tails' modulus, and a
/// provenance that says where it comes from; validated.
pub fn robot_with_modulus(
    mut robot: Robot,
    names: &[String],
    results: &[IndentResult],
) -> Result<Robot> {
    let (mean, sd) = modulus_mean_sd(results);
    robot.tails.youngs_modulus_pa = mean;
    robot.provenance = format!(
        "tails.youngs_modulus_pa from Oliver-Pharr nanoindentation: {:.4} +- {:.4} GPa (n = {}) over {}",
        mean / 1e9,
        sd / 1e9,
        results.len(),
        names.join(", ")
    );
    robot.validate()?;
    Ok(robot)
}
