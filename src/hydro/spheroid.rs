//! Stokes resistance of a prolate spheroid (the head).
//!
//! Chwang & Wu, J. Fluid Mech. 67 (1975); Kim & Karrila, *Microhydrodynamics*
//! (1991), section 3.3; [docs/model.md section 2](crate::model_doc#2-hydrodynamics). With semi-axes `a >= b`,
//! eccentricity `e = sqrt(1 - b^2 / a^2)` and `L_e = ln((1 + e) / (1 - e))`:
//!
//! - along the axis: `xi_par = 6 pi mu a (8/3) e^3 / (-2 e + (1 + e^2) L_e)`
//! - across the axis: `xi_perp = 6 pi mu a (16/3) e^3 / (2 e + (3 e^2 - 1) L_e)`
//! - rotation about a transverse axis:
//!   `xi_rot = 8 pi mu a^3 (4/3) e^3 (2 - e^2) / (-2 e + (1 + e^2) L_e)`
//! - rotation about its own axis:
//!   `xi_axial = 8 pi mu a^3 (4/3) e^3 (1 - e^2) / (2 e - (1 - e^2) L_e)`
//!
//! Each denominator vanishes like `e^3` as the spheroid becomes a sphere, so
//! for `e < 0.2` the denominators are summed from their Taylor series
//! (derived from `L_e = 2 sum e^(2k+1) / (2k+1)`), which removes the
//! cancellation and gives the sphere values `6 pi mu a` and `8 pi mu a^3` at
//! `e = 0` exactly.

use crate::error::{Error, Result, require_positive};
use std::f64::consts::PI;

/// Eccentricity below which the series form of the denominators is used.
const SERIES_BELOW: f64 = 0.2;

/// The four scalar resistances of a prolate spheroid, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpheroidResistance {
    /// Translation along the symmetry axis `xi_par` (N s/m).
    pub axial: f64,
    /// Translation across the axis `xi_perp` (N s/m).
    pub transverse: f64,
    /// Rotation about a transverse axis `xi_rot` (N m s).
    pub rotation: f64,
    /// Rotation about the symmetry axis (N m s).
    pub axial_rotation: f64,
}

impl SpheroidResistance {
    /// Resistances of a prolate spheroid of semi-axes `semi_major >=
    /// semi_minor` in a fluid of viscosity `viscosity`.
    pub fn new(semi_major: f64, semi_minor: f64, viscosity: f64) -> Result<Self> {
        require_positive("semi_major", semi_major)?;
        require_positive("semi_minor", semi_minor)?;
        require_positive("viscosity", viscosity)?;
        if semi_minor > semi_major {
            return Err(Error::invalid(
                "semi_minor",
                semi_minor,
                format!("<= semi_major = {semi_major} (prolate spheroid)"),
            ));
        }
        let a = semi_major;
        // 1 - e^2 = (b/a)^2, kept exact for needles.
        let b2a2 = (semi_minor / semi_major).powi(2);
        let e = (1.0 - b2a2).max(0.0).sqrt();
        let (d_par, d_perp, d_axial) = denominators_over_e3(e, semi_major / semi_minor);
        let mu = viscosity;
        Ok(SpheroidResistance {
            axial: 6.0 * PI * mu * a * (8.0 / 3.0) / d_par,
            transverse: 6.0 * PI * mu * a * (16.0 / 3.0) / d_perp,
            rotation: 8.0 * PI * mu * a.powi(3) * (4.0 / 3.0) * (1.0 + b2a2) / d_par,
            axial_rotation: 8.0 * PI * mu * a.powi(3) * (4.0 / 3.0) * b2a2 / d_axial,
        })
    }
}

/// The three denominators divided by `e^3`:
/// `(-2e + (1 + e^2) L_e) / e^3`, `(2e + (3e^2 - 1) L_e) / e^3` and
/// `(2e - (1 - e^2) L_e) / e^3`.
///
/// Series (n >= 1, coefficients of `e^(2n+1)`): `8n / (4n^2 - 1)`,
/// `8(n + 1) / (4n^2 - 1)` and `4 / (4n^2 - 1)`.
///
/// `L_e` is evaluated as `2 ln((1 + e) a / b)`, which equals
/// `ln((1 + e) / (1 - e))` because `1 - e = (b/a)^2 / (1 + e)`, and keeps
/// full precision for needles, where `1 - e` would cancel.
fn denominators_over_e3(e: f64, aspect: f64) -> (f64, f64, f64) {
    if e < SERIES_BELOW {
        let e2 = e * e;
        let (mut par, mut perp, mut axial) = (0.0, 0.0, 0.0);
        let mut power = 1.0; // e^(2n - 2)
        // 0.2^(2n) < 1e-17 for n >= 13.
        for n in 1..=14 {
            let nf = n as f64;
            let d = 4.0 * nf * nf - 1.0;
            par += 8.0 * nf / d * power;
            perp += 8.0 * (nf + 1.0) / d * power;
            axial += 4.0 / d * power;
            power *= e2;
        }
        (par, perp, axial)
    } else {
        let le = 2.0 * ((1.0 + e) * aspect).ln();
        let e3 = e.powi(3);
        let b2a2 = 1.0 / (aspect * aspect); // 1 - e^2
        (
            (-2.0 * e + (2.0 - b2a2) * le) / e3,
            (2.0 * e + (2.0 - 3.0 * b2a2) * le) / e3,
            (2.0 * e - b2a2 * le) / e3,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_limit() {
        let s = SpheroidResistance::new(2.0, 2.0, 3.0).unwrap();
        let t = 6.0 * PI * 3.0 * 2.0;
        let r = 8.0 * PI * 3.0 * 8.0;
        assert!((s.axial / t - 1.0).abs() < 1e-15);
        assert!((s.transverse / t - 1.0).abs() < 1e-15);
        assert!((s.rotation / r - 1.0).abs() < 1e-15);
        assert!((s.axial_rotation / r - 1.0).abs() < 1e-15);
        // Nearly a sphere: first-order shape correction, drag between that of
        // the sphere of radius b and of radius a.
        let n = SpheroidResistance::new(1.0, 0.999, 1.0).unwrap();
        assert!(n.axial < 6.0 * PI && n.axial > 6.0 * PI * 0.999);
    }

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        for e in [0.19f64, 0.2, 0.21, 0.3] {
            let le = ((1.0 + e) / (1.0 - e)).ln();
            let e3: f64 = e * e * e;
            let closed = (
                (-2.0 * e + (1.0 + e * e) * le) / e3,
                (2.0 * e + (3.0 * e * e - 1.0) * le) / e3,
                (2.0 * e - (1.0 - e * e) * le) / e3,
            );
            // Force the series at this e by summing it directly.
            let e2 = e * e;
            let (mut par, mut perp, mut axial, mut p) = (0.0, 0.0, 0.0, 1.0);
            for n in 1..=60 {
                let nf = n as f64;
                let d = 4.0 * nf * nf - 1.0;
                par += 8.0 * nf / d * p;
                perp += 8.0 * (nf + 1.0) / d * p;
                axial += 4.0 / d * p;
                p *= e2;
            }
            // The closed form loses about eps / e^3 to cancellation.
            let tol = 1e-15 / e3 * 10.0;
            assert!((closed.0 / par - 1.0).abs() < tol, "par at e = {e}");
            assert!((closed.1 / perp - 1.0).abs() < tol, "perp at e = {e}");
            assert!((closed.2 / axial - 1.0).abs() < tol, "axial at e = {e}");
        }
    }

    #[test]
    fn slender_limit() {
        // Slender-body theory for a needle of length 2a and radius b
        // (Batchelor 1970): xi_par = 4 pi mu a / (ln(2a/b) - 1/2),
        // xi_perp = 8 pi mu a / (ln(2a/b) + 1/2), xi_rot = (8/3) pi mu a^3 /
        // (ln(2a/b) - 1/2). For a spheroid these are the exact values up to
        // O((b/a)^2 ln(a/b)), here 1e-11.
        let (a, b) = (1.0, 1e-6);
        let s = SpheroidResistance::new(a, b, 1.0).unwrap();
        let l = (2.0 * a / b).ln();
        assert!((s.axial / (4.0 * PI * a / (l - 0.5)) - 1.0).abs() < 1e-9);
        assert!((s.transverse / (8.0 * PI * a / (l + 0.5)) - 1.0).abs() < 1e-9);
        assert!((s.rotation / (8.0 / 3.0 * PI * a.powi(3) / (l - 0.5)) - 1.0).abs() < 1e-9);
        // Axial spin costs 4 pi mu r^2 per length, r^2 = b^2 (1 - x^2/a^2):
        // (16/3) pi mu a b^2 in all.
        assert!((s.axial_rotation / (16.0 / 3.0 * PI * a * b * b) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn prolate_ordering() {
        let s = SpheroidResistance::new(40e-6, 12.5e-6, 0.95).unwrap();
        assert!(s.axial < s.transverse);
        assert!(s.axial_rotation < s.rotation);
        // Between the spheres of radius b and a.
        assert!(s.axial > 6.0 * PI * 0.95 * 12.5e-6 && s.transverse < 6.0 * PI * 0.95 * 40e-6);
        assert!(SpheroidResistance::new(1.0, 2.0, 1.0).is_err());
    }
}
