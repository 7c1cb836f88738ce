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

/// A synthetic nanoindentation curve of known modulus (depths in m, loads
/// in N), for a spherical tip of radius `radius` with the paper's diamond
/// constants (`E_i = 1141 GPa`, `nu_i = 0.07`) on a sample of modulus
/// `e_sample` and Poisson ratio 0.2:
///
/// - loading `P = P_max (h / h_1)^1.5` to `h_1 = h_max / 1.01` (101 points),
/// - a hold at `P_max` creeping from `h_1` to `h_max` (20 points),
/// - unloading `P = (4/3) E_r sqrt(R_u) (h - h_f)^1.5` from `h_max` to the
///   residual depth `h_f` (100 points), with `R_u = R (h_max + h_f) / (h_max - h_f)`:
///   the Hertz contact whose radius `a^2 = 2 R h_c` at the Oliver-Pharr
///   contact depth `h_c = (h_max + h_f) / 2` (`epsilon = 0.75`), so that the
///   method is exact with the paraboloid area and off by about `h_c / 2R`
///   with the sphere's;
/// - Gaussian noise of standard deviation `noise x P_max` on every load but
///   the first (seeded xorshift64* and Box-Muller: reproducible), loads
///   clipped at zero.
pub fn synthetic_indentation_curve(
    e_sample: f64,
    radius: f64,
    (h_max, h_f): (f64, f64),
    noise: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>) {
    let e_r = crate::data::indent::reduced_from_sample(e_sample, 0.2, 1141e9, 0.07);
    let r_u = radius * (h_max + h_f) / (h_max - h_f);
    let unload = |h: f64| 4.0 / 3.0 * e_r * r_u.sqrt() * (h - h_f).max(0.0).powf(1.5);
    let p_max = unload(h_max);
    let mut s = seed.max(1);
    let mut uniform = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut gauss = move || {
        let (u1, u2) = (uniform().max(1e-300), uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let (mut hs, mut ps) = (Vec::new(), Vec::new());
    let h1 = h_max / 1.01;
    for i in 0..=100 {
        let h = h1 * i as f64 / 100.0;
        hs.push(h);
        ps.push(p_max * (h / h1).powf(1.5));
    }
    for i in 1..=20 {
        hs.push(h1 + (h_max - h1) * i as f64 / 20.0);
        ps.push(p_max);
    }
    for i in 1..=100 {
        let h = h_max - (h_max - h_f) * i as f64 / 100.0;
        hs.push(h);
        ps.push(unload(h));
    }
    for v in ps.iter_mut().skip(1) {
        *v = (*v + noise * p_max * gauss()).max(0.0);
    }
    (hs, ps)
}

/// Brenner's (1961) exact wall factor of a sphere of radius `a` translating
/// toward a plane wall, its centre at height `h > a`: the drag over
/// `6 pi mu a U`,
///
/// ```text
/// lambda = (4/3) sinh(al) sum_{n>=1} n (n+1) / ((2n-1)(2n+3))
///          [ (2 sinh((2n+1) al) + (2n+1) sinh(2 al)) / (4 sinh^2((n+1/2) al) - (2n+1)^2 sinh^2(al)) - 1 ],
/// cosh(al) = h / a,
/// ```
///
/// summed until a term is below `1e-16` of the sum. 1 far away, about
/// `1 + 9/8 (a / h)` at first order (Lorentz), 3.036 at `h / a = 1.5431`.
pub fn brenner_normal_factor(height_over_radius: f64) -> f64 {
    let alpha = height_over_radius.acosh();
    let mut sum = 0.0;
    for n in 1..100_000 {
        let n = n as f64;
        let k = 2.0 * n + 1.0;
        let numerator = 2.0 * (k * alpha).sinh() + k * (2.0 * alpha).sinh();
        let denominator = 4.0 * ((n + 0.5) * alpha).sinh().powi(2) - k * k * alpha.sinh().powi(2);
        let term =
            n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0)) * (numerator / denominator - 1.0);
        sum += term;
        if term.abs() < 1e-16 * sum.abs() {
            break;
        }
    }
    4.0 / 3.0 * alpha.sinh() * sum
}
