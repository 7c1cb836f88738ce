//! Reference problems with known answers, shared by tests, benches and
//! examples.

use crate::beam::{BeamModel, End, HarmonicBeam, Section};
use crate::error::Result;
use crate::hydro::RftCoefficients;
use crate::swimmer::Tail;
use num_complex::Complex64 as C;

/// Largest dimensionless thrust of the clamped, angle-driven filament and
/// the sperm number where it occurs: `(Sp, F^) = (1.8766, 0.060193)`.
pub const FILAMENT_THRUST_MAX: (f64, f64) = (1.8766, 0.060193);

/// Small-`Sp` limit of the angle-driven filament's dimensionless thrust,
/// `F^ -> (7/720) Sp^4`.
pub fn filament_thrust_small_sp(sp: f64) -> f64 {
    7.0 / 720.0 * sp.powi(4)
}

/// Large-`Sp` limit, `F^ -> ((2 - sqrt 2) / 4) / Sp^2`.
pub fn filament_thrust_large_sp(sp: f64) -> f64 {
    (2.0 - std::f64::consts::SQRT_2) / 4.0 / (sp * sp)
}

/// The classical clamped, angle-driven filament (Wiggins & Goldstein 1998;
/// Lauga 2007): an Euler-Bernoulli filament on `[0, L]` whose base is fixed
/// (`Y(0) = 0`) and whose base slope oscillates (`Y'(0) = theta0 cos w t`),
/// free at its tip. Its mean thrust is
/// `F = (zeta_n - zeta_t) w L^2 theta0^2 F^(Sp)`, `Sp = L (zeta_n w / E I)^(1/4)`.
///
/// Returns the signed `F / ((zeta_n - zeta_t) w L^2 theta0^2)` computed by
/// this crate's beam solver at sperm number `sp`: negative, because a wave
/// running from base to tip pushes the filament toward -x.
pub fn filament_thrust(sp: f64) -> Result<f64> {
    // A filament with E I = 1, zeta_n from RFT at aspect 100, L = 1 and
    // omega chosen to give the sperm number.
    let tail = Tail::isotropic(
        1.0,
        0.01,
        1.0 / (std::f64::consts::PI * 0.01f64.powi(4) / 4.0),
        0.3,
        1.0,
    );
    let rft = RftCoefficients::new(1.0, 0.01, 1.0)?;
    let omega = sp.powi(4) * tail.bending_stiffness() / rft.normal;
    let beam = HarmonicBeam::new(
        Section::new(&tail, BeamModel::EulerBernoulli),
        rft.normal,
        omega,
    )?;
    let theta0 = 1e-2;
    let sol = beam
        .clamped_free(0.0, 1.0, End::Lower)?
        .solution(C::default(), C::from(theta0));
    Ok(sol.thrust_integral() / (omega * theta0 * theta0))
}
