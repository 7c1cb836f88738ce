//! Resistive-force theory for a slender tail (paper Eq. 3).

use crate::error::{Error, Result};

/// Smallest tail aspect ratio `l / a_t` accepted. Both RFT coefficients stay
/// positive down to `l / a_t = e^0.807 = 2.24`; resistive-force theory is an
/// expansion in `1 / ln(l / a_t)` and is only meaningful for slender tails,
/// so the margin is a factor of about 4.5 on that bound.
pub const MIN_ASPECT_RATIO: f64 = 10.0;

/// Tangential and normal drag per unit length of a slender cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RftCoefficients {
    /// Tangential coefficient `zeta_t` (N s/m^2).
    pub tangential: f64,
    /// Normal coefficient `zeta_n` (N s/m^2).
    pub normal: f64,
}

impl RftCoefficients {
    /// The coefficients of paper Eq. 3, with the parentheses the paper dropped
    /// restored ([docs/model.md section 2](crate::model_doc#2-hydrodynamics)), for a tail of length `length` and radius
    /// `radius` in a fluid of viscosity `viscosity` (SI):
    ///
    /// `zeta_t = 2 pi mu / (ln(l / a_t) - 0.807)`,
    /// `zeta_n = 4 pi mu / (ln(l / a_t) + 0.193)`.
    ///
    /// The local force per unit length the fluid exerts on the tail is then
    /// `f = -zeta_t (v . t) t - zeta_n (v - (v . t) t)` for a local velocity
    /// `v` and unit tangent `t`.
    ///
    /// Errors if the tail is not slender (`l / a_t < MIN_ASPECT_RATIO`) or an
    /// argument is not finite and positive.
    pub fn new(length: f64, radius: f64, viscosity: f64) -> Result<Self> {
        crate::error::require_positive("viscosity", viscosity)?;
        check_slender("length", length, radius)?;
        let log_aspect = (length / radius).ln();
        Ok(RftCoefficients {
            tangential: 2.0 * std::f64::consts::PI * viscosity / (log_aspect - 0.807),
            normal: 4.0 * std::f64::consts::PI * viscosity / (log_aspect + 0.193),
        })
    }

    /// The local drag matrix `R C R^T = zeta_t t t^T + zeta_n (1 - t t^T)` for
    /// a unit tangent `t` (the body-frame form of `C = diag(zeta_t, zeta_n,
    /// zeta_n)` of paper Eq. 8; it depends on the tangent only, so no
    /// Frenet frame is needed, even where the curvature vanishes).
    pub fn local_matrix(&self, tangent: &nalgebra::Vector3<f64>) -> nalgebra::Matrix3<f64> {
        let tt = tangent * tangent.transpose();
        tt * self.tangential + (nalgebra::Matrix3::identity() - tt) * self.normal
    }
}

/// Checks that a tail of this length and radius is slender enough for RFT.
///
/// A relative allowance of `1e-12` keeps a tail that passed the check in
/// micrometres ([`crate::Robot::validate`]) from failing it in metres by
/// round-off.
pub(crate) fn check_slender(name: &str, length: f64, radius: f64) -> Result<()> {
    crate::error::require_positive(name, length)?;
    crate::error::require_positive("radius", radius)?;
    if length / radius < MIN_ASPECT_RATIO * (1.0 - 1e-12) {
        return Err(Error::invalid(
            name,
            length,
            format!(
                ">= {MIN_ASPECT_RATIO} x radius = {:e} (resistive-force theory needs slender tails)",
                MIN_ASPECT_RATIO * radius
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_by_hand() {
        // l / a = e^3: zeta_t = 2 pi / 2.193, zeta_n = 4 pi / 3.193.
        let c = RftCoefficients::new(3f64.exp(), 1.0, 1.0).unwrap();
        assert!((c.tangential - 2.0 * std::f64::consts::PI / 2.193).abs() < 1e-14);
        assert!((c.normal - 4.0 * std::f64::consts::PI / 3.193).abs() < 1e-14);
    }

    #[test]
    fn stubby_tail_is_refused() {
        let e = RftCoefficients::new(5.0, 1.0, 1.0).unwrap_err();
        assert!(e.to_string().contains(">= 10"), "{e}");
        assert!(RftCoefficients::new(10.0, 1.0, 1.0).is_ok());
        assert!(RftCoefficients::new(f64::NAN, 1.0, 1.0).is_err());
    }
}
