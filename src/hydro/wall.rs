//! Near a plane wall ([docs/model.md section 2, near a plane wall](crate::model_doc#near-a-plane-wall)): the robot's axis at a
//! height `h` above a plane wall parallel to the beat plane.
//!
//! The corrections are constant in time (`h` is fixed) and change only the
//! coefficients of the planar models, the same in the steady and the
//! time-domain model:
//!
//! - **tails**: each logarithm of paper Eq. 3 becomes the logarithm of a
//!   blended length, [`tail_coefficients`];
//! - **head**: the unbounded spheroid resistances times sphere wall factors,
//!   each at the Stokes radius of its motion, [`head_resistances`].
//!
//! Valid for `h >= 1.1 xi_perp / (6 pi mu)` ([`min_distance`]): closer, the
//! gap is small against the head and no closed form exists (Mitchell and
//! Spagnolie 2015), so the crate refuses.

use super::rft::MIN_ASPECT_RATIO;
use super::{RftCoefficients, SpheroidResistance};
use crate::error::{Error, Result, require_positive};
use std::f64::consts::PI;

/// The largest transverse head wall parameter `beta_y = xi_perp / (6 pi mu
/// h)` accepted: `1 / 1.1`.
pub const MAX_BETA: f64 = 1.0 / 1.1;

/// `1 / (1 / length + 1 / (2 h))`: the length whose logarithm replaces that
/// of paper Eq. 3 near a wall; `length` far from it (`h >> length`) and
/// `2 h` close to it (`h << length`).
pub fn blended_length(length: f64, h: f64) -> f64 {
    1.0 / (1.0 / length + 0.5 / h)
}

/// The tail coefficients near a wall at distance `h` (SI):
///
/// `zeta_t = 2 pi mu / ln(l_t / a_t)`, `l_t = 1 / (1 / (L e^-0.807) + 1 / (2h))`,
/// `zeta_n = 4 pi mu / ln(l_n / a_t)`, `l_n = 1 / (1 / (L e^0.193) + 1 / (2h))`.
///
/// `h >> L` gives paper Eq. 3; `a_t << h << L` the slender-body values with
/// Blake's image system for motion parallel to the wall, `2 pi mu / ln(2h /
/// a_t)` and `4 pi mu / ln(2h / a_t)` (Katz, Blake and Paveri-Fontana 1975;
/// Brennen and Winet 1977), whose ratio is exactly 2. The blend is this
/// crate's interpolation between the two, not a published law; it lies
/// within 4 % of length-averaged slender-body theory with images for
/// `50 <= L / a_t <= 200` and `h / L >= 0.05`.
///
/// Errors if an argument is not finite and positive, or if the wall is so
/// close that the tail is no longer slender against it: `l_t / a_t` must be
/// at least `MIN_ASPECT_RATIO e^-0.807`, the bound the unbounded tail meets
/// at `L / a_t = MIN_ASPECT_RATIO`.
pub fn tail_coefficients(
    length: f64,
    radius: f64,
    viscosity: f64,
    h: f64,
) -> Result<RftCoefficients> {
    require_positive("wall distance", h)?;
    require_positive("viscosity", viscosity)?;
    super::rft::check_slender("length", length, radius)?;
    let closest = slender_distance(length, radius);
    if h < closest * (1.0 - 1e-12) {
        return Err(Error::invalid(
            "wall distance",
            h,
            format!(
                ">= {closest:e}, where a tail of radius {radius:e} and length {length:e} stays slender against the wall"
            ),
        ));
    }
    let l_t = blended_length(length * (-0.807f64).exp(), h);
    let l_n = blended_length(length * 0.193f64.exp(), h);
    Ok(RftCoefficients {
        tangential: 2.0 * PI * viscosity / (l_t / radius).ln(),
        normal: 4.0 * PI * viscosity / (l_n / radius).ln(),
    })
}

/// The closest wall distance at which a tail of this length and radius
/// stays slender (SI): where its blended length `l_t` is
/// `MIN_ASPECT_RATIO e^-0.807` radii, the bound the unbounded tail meets at
/// `L / a_t = MIN_ASPECT_RATIO`. Solving `1 / l_t = 1 / (L e^-0.807) +
/// 1 / (2h)` for `h`: `h = 1 / (2 (1 / (m a_t) - 1 / (L e^-0.807)))`;
/// infinite for a tail not slender even in unbounded fluid.
pub fn slender_distance(length: f64, radius: f64) -> f64 {
    let m = MIN_ASPECT_RATIO * (-0.807f64).exp();
    let gap = 1.0 / (m * radius) - 1.0 / (length * (-0.807f64).exp());
    if gap > 0.0 { 0.5 / gap } else { f64::INFINITY }
}

/// Faxen's wall factor of a sphere translating parallel to a plane wall,
/// with `beta` its radius over its distance from the wall:
/// `f_t = 1 / (1 - 9/16 beta + 1/8 beta^3 - 45/256 beta^4 - 1/16 beta^5)`.
/// The `9/16` term is exact to first order for any body (Brenner 1962); the
/// higher ones are the sphere's.
pub fn translation_factor(beta: f64) -> f64 {
    let b = beta;
    1.0 / (1.0 - 9.0 / 16.0 * b + b.powi(3) / 8.0 - 45.0 / 256.0 * b.powi(4) - b.powi(5) / 16.0)
}

/// The first-reflection wall factor of a sphere rotating about the wall
/// normal: `f_r = 1 + beta^3 / 8` (Jeffery 1915 gives the exact sphere value).
pub fn rotation_factor(beta: f64) -> f64 {
    1.0 + beta.powi(3) / 8.0
}

/// The closest distance accepted for a head of these semi-axes (SI):
/// `1.1 xi_perp / (6 pi mu)`, 1.1 times the Stokes radius of its
/// translation across its axis (the viscosity cancels). 24.7 um for the
/// 80 x 25 um head of Figure 2a.
pub fn min_distance(semi_major: f64, semi_minor: f64) -> Result<f64> {
    let s = SpheroidResistance::new(semi_major, semi_minor, 1.0)?;
    Ok(s.transverse / (6.0 * PI) / MAX_BETA)
}

/// The head's planar resistances near a wall at distance `h` (SI): the
/// unbounded ones `head` times the sphere wall factors at each motion's
/// Stokes radius,
///
/// `beta_x = xi_par / (6 pi mu h)`, `beta_y = xi_perp / (6 pi mu h)`,
/// `beta_r = (xi_rot / (8 pi mu))^(1/3) / h`;
/// `xi_par f_t(beta_x)`, `xi_perp f_t(beta_y)`, `xi_rot f_r(beta_r)`
/// ([`translation_factor`], [`rotation_factor`]).
///
/// Near the wall `transverse` is the resistance to translation across the
/// axis *parallel to the wall* (in the beat plane) and `rotation` the one
/// about the wall normal; the rotation about the head's own axis, which
/// the planar models do not use, is left unbounded. Planar motion parallel
/// to the wall couples no in-plane translation to rotation about the
/// normal, exactly, by symmetry (a half-turn about the wall normal), so the
/// planar block stays diagonal.
///
/// Errors closer than [`min_distance`] (`beta_y > 1 / 1.1`).
pub fn head_resistances(
    head: &SpheroidResistance,
    viscosity: f64,
    h: f64,
) -> Result<SpheroidResistance> {
    require_positive("wall distance", h)?;
    let mu = viscosity;
    let beta_x = head.axial / (6.0 * PI * mu * h);
    let beta_y = head.transverse / (6.0 * PI * mu * h);
    let beta_r = (head.rotation / (8.0 * PI * mu)).cbrt() / h;
    if beta_y > MAX_BETA * (1.0 + 1e-12) {
        return Err(Error::invalid(
            "wall distance",
            h,
            format!(
                ">= {:e} (1.1 x the head's Stokes radius across its axis, {:e}: closer, no closed form exists)",
                head.transverse / (6.0 * PI * mu) / MAX_BETA,
                head.transverse / (6.0 * PI * mu)
            ),
        ));
    }
    Ok(SpheroidResistance {
        axial: head.axial * translation_factor(beta_x),
        transverse: head.transverse * translation_factor(beta_y),
        rotation: head.rotation * rotation_factor(beta_r),
        axial_rotation: head.axial_rotation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_from_the_wall_the_unbounded_coefficients_come_back_at_first_order() {
        let (l, a, mu) = (300e-6, 2.2e-6, 0.95);
        let free = RftCoefficients::new(l, a, mu).unwrap();
        let mut last = f64::NAN;
        for h in [1e-1, 1.0, 10.0] {
            let w = tail_coefficients(l, a, mu, h).unwrap();
            let d = (w.normal / free.normal - 1.0).abs();
            // The blended log differs by about l_n / (2 h): a factor 10 in h
            // is a factor 10 in the difference.
            if last.is_finite() {
                assert!((last / d / 10.0 - 1.0).abs() < 1e-3, "{last} {d}");
            }
            last = d;
        }
        assert!(last < 1e-5, "{last}");
    }

    #[test]
    fn between_the_tail_radius_and_its_length_the_slender_body_wall_values() {
        // a_t << h << L: 2 pi mu / ln(2h / a_t) and 4 pi mu / ln(2h / a_t).
        let (a, mu, h) = (1e-6, 1.0, 1e-3);
        let w = tail_coefficients(1e6, a, mu, h).unwrap();
        let log = (2.0 * h / a).ln();
        assert!((w.tangential / (2.0 * PI * mu / log) - 1.0).abs() < 1e-8);
        assert!((w.normal / (4.0 * PI * mu / log) - 1.0).abs() < 1e-8);
        assert!((w.normal / w.tangential - 2.0).abs() < 1e-8);
    }

    #[test]
    fn the_wall_raises_the_drag_and_its_anisotropy() {
        let (l, a, mu) = (300e-6, 2.2e-6, 0.95);
        let free = RftCoefficients::new(l, a, mu).unwrap();
        let mut last = (free.tangential, free.normal, free.normal / free.tangential);
        for h in [300e-6, 100e-6, 30e-6] {
            let w = tail_coefficients(l, a, mu, h).unwrap();
            let ratio = w.normal / w.tangential;
            assert!(w.tangential > last.0 && w.normal > last.1 && ratio > last.2);
            assert!(ratio < 2.0);
            last = (w.tangential, w.normal, ratio);
        }
    }

    #[test]
    fn wall_factors_by_hand() {
        assert_eq!(translation_factor(0.0), 1.0);
        let b: f64 = 0.5;
        let by_hand = 1.0 / (1.0 - 0.28125 + 0.015625 - 45.0 / 256.0 / 16.0 - 1.0 / 512.0);
        assert!((translation_factor(b) - by_hand).abs() < 1e-15);
        assert!((rotation_factor(b) - (1.0 + 1.0 / 64.0)).abs() < 1e-15);
    }

    #[test]
    fn the_head_of_figure_2a_is_refused_closer_than_24_7_um() {
        let (am, bm, mu) = (40e-6, 12.5e-6, 0.95);
        let limit = min_distance(am, bm).unwrap();
        assert!((limit * 1e6 - 24.7).abs() < 0.05, "{limit}");
        let head = SpheroidResistance::new(am, bm, mu).unwrap();
        assert!(head_resistances(&head, mu, limit * 1.0001).is_ok());
        let e = head_resistances(&head, mu, limit * 0.999).unwrap_err();
        assert!(e.to_string().contains("Stokes radius"), "{e}");
    }

    #[test]
    fn a_sphere_near_the_wall_has_faxen_and_jeffery_factors_at_its_radius() {
        // For a sphere every Stokes radius is its radius.
        let (r, mu, h) = (1e-6, 1.0, 3e-6);
        let s = SpheroidResistance::new(r, r, mu).unwrap();
        let w = head_resistances(&s, mu, h).unwrap();
        let f = translation_factor(r / h);
        assert!((w.axial / (6.0 * PI * mu * r) - f).abs() < 1e-12);
        assert!((w.transverse / (6.0 * PI * mu * r) - f).abs() < 1e-12);
        let fr = 1.0 + (r / h).powi(3) / 8.0;
        assert!((w.rotation / (8.0 * PI * mu * r.powi(3)) - fr).abs() < 1e-12);
    }

    #[test]
    fn the_default_robot_30_um_above_the_wall_by_an_independent_script() {
        // Python, from docs/model.md section 2 with the formulas typed anew.
        let mu = 0.95;
        let head = SpheroidResistance::new(40e-6, 12.5e-6, mu).unwrap();
        let w = head_resistances(&head, mu, 30e-6).unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(rel(w.axial / head.axial, 1.5130982136627709) < 1e-12);
        assert!(rel(w.transverse / head.transverse, 1.7792458347029927) < 1e-12);
        assert!(rel(w.rotation / head.rotation, 1.0733664412205866) < 1e-12);
        let short = tail_coefficients(215e-6, 2.2e-6, mu, 30e-6).unwrap();
        assert!(rel(short.tangential, 2.116596201268331) < 1e-12);
        assert!(rel(short.normal, 3.8524739639957737) < 1e-12);
        let long = tail_coefficients(322.5e-6, 2.2e-6, mu, 60e-6).unwrap();
        assert!(rel(long.tangential, 1.759437826477379) < 1e-12);
        assert!(rel(long.normal, 3.1992933978941562) < 1e-12);
    }
}
