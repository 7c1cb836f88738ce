//! The velocity kernels of a point force in Stokes flow, unbounded and above
//! a plane wall, singular and regularized
//! ([docs/model.md section 2, nonlocal hydrodynamics](crate::model_doc#nonlocal-hydrodynamics)).
//!
//! Each function returns the 3x3 matrix `G` with `u(x) = G f` the velocity
//! at `x` of the fluid (viscosity `mu`) driven by the force `f` that a point
//! at `x0` exerts on it. The wall is the plane `z = 0`, the fluid above it,
//! so a point at height `h` has `x0.z = h > 0`. With
//! `r = x - x0`, the image point `x0* = (x0.x, x0.y, -x0.z)` and
//! `R = x - x0*`, the kernels are:
//!
//! ```text
//! stokeslet              S(r)   = (I / |r| + r r^T / |r|^3) / (8 pi mu)
//! regularized stokeslet  S_e(r) = ((|r|^2 + 2 e^2) I + r r^T) / (8 pi mu (|r|^2 + e^2)^(3/2))
//! blake                  B_ij = S_ij(r) - S_ij(R)
//!                             + 2 h s_j [h P_ij(R) + d_i3 R_j / |R|^3 - (d_ij R_3 + R_i d_j3) / |R|^3
//!                                        + 3 R_i R_3 R_j / |R|^5] / (8 pi mu)
//!   with P_ij(R) = d_ij / |R|^3 - 3 R_i R_j / |R|^5 and s_j = +1 (j = x, y), -1 (j = z)
//! regularized blake      the same with S_e for both stokeslets and every 1 / |R|^n of the
//!                        bracket replaced by 1 / (|R|^2 + e^2)^(n/2)
//! ```
//!
//! The Stokeslet and the Blake tensor are Blake's (1971) image system of a
//! point force above a no-slip wall, in the form of Pozrikidis (1992,
//! section 2.5): the image Stokeslet, a Stokeslet doublet `-2 h s_j d/dR_j
//! S_i3(R)` and a source dipole `2 h^2 s_j P_ij(R)`. The regularized
//! Stokeslet is Cortez, Fauci and Medovikov's (2005, eq. 10), of the blob
//! `15 e^4 / (8 pi (r^2 + e^2)^(7/2))`.
//!
//! The regularized image system follows the construction of Ainley, Durkin,
//! Embid, Boindala and Cortez (2008): each image is regularized so that the
//! velocity on the wall vanishes exactly for every `e`, not only as
//! `e -> 0`. This form is the crate's: with the image Stokeslet `S_e`, the
//! wall condition fixes the other images' functions to those written above
//! (the source dipole is then the one of the blob `3 e^2 / (4 pi (r^2 +
//! e^2)^(5/2))`, Ainley et al.'s second blob). Its sources lie below the
//! wall, outside the fluid. As `e -> 0` it is Blake's tensor; the tests
//! check the wall condition to round-off, that limit, and the approach to
//! Blake's tensor away from the force.

use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The Oseen tensor (Stokeslet) of a point force at `x0`, at `x`.
pub fn stokeslet(x: &Vector3<f64>, x0: &Vector3<f64>, viscosity: f64) -> Matrix3<f64> {
    let r = x - x0;
    let d = r.norm();
    (Matrix3::identity() / d + r * r.transpose() / (d * d * d)) / (8.0 * PI * viscosity)
}

/// The regularized Stokeslet of blob size `e` (Cortez, Fauci & Medovikov
/// 2005, eq. 10), finite at `x = x0`.
pub fn regularized_stokeslet(
    x: &Vector3<f64>,
    x0: &Vector3<f64>,
    e: f64,
    viscosity: f64,
) -> Matrix3<f64> {
    unscaled_stokeslet(&(x - x0), e) / (8.0 * PI * viscosity)
}

/// `8 pi mu S_e(r)`; `e = 0` is the singular Stokeslet.
fn unscaled_stokeslet(r: &Vector3<f64>, e: f64) -> Matrix3<f64> {
    let q = r.norm_squared() + e * e;
    let root = q.sqrt();
    let cube = q * root;
    Matrix3::identity() * ((q + e * e) / cube) + r * r.transpose() / cube
}

/// Blake's (1971) tensor: the velocity at `x` of a point force at `x0`
/// above the no-slip wall `z = 0`. `x0.z` must be positive.
pub fn blake(x: &Vector3<f64>, x0: &Vector3<f64>, viscosity: f64) -> Matrix3<f64> {
    regularized_blake(x, x0, 0.0, viscosity)
}

/// The regularized image system of a regularized Stokeslet at `x0` of blob
/// size `e` above the wall `z = 0` (module docs): zero on the wall for every
/// `e`, Blake's tensor at `e = 0`.
pub fn regularized_blake(
    x: &Vector3<f64>,
    x0: &Vector3<f64>,
    e: f64,
    viscosity: f64,
) -> Matrix3<f64> {
    let direct = unscaled_stokeslet(&(x - x0), e);
    (direct + unscaled_images(x, x0, e)) / (8.0 * PI * viscosity)
}

/// The images alone, `8 pi mu (B - S_e)`: the part of the wall's kernel that
/// is smooth wherever the fluid is (its sources lie below the wall).
pub fn wall_images(x: &Vector3<f64>, x0: &Vector3<f64>, e: f64, viscosity: f64) -> Matrix3<f64> {
    unscaled_images(x, x0, e) / (8.0 * PI * viscosity)
}

/// `8 pi mu` times the image terms of the module docs' regularized Blake
/// tensor: minus the image Stokeslet, the doublet and the source dipole.
fn unscaled_images(x: &Vector3<f64>, x0: &Vector3<f64>, e: f64) -> Matrix3<f64> {
    let h = x0.z;
    let big_r = Vector3::new(x.x - x0.x, x.y - x0.y, x.z + h);
    let q = big_r.norm_squared() + e * e;
    let inv3 = 1.0 / (q * q.sqrt());
    let inv5 = inv3 / q;
    let mut g = -unscaled_stokeslet(&big_r, e);
    for j in 0..3 {
        let sign = if j == 2 { -1.0 } else { 1.0 };
        for i in 0..3 {
            let dij = if i == j { 1.0 } else { 0.0 };
            let di3 = if i == 2 { 1.0 } else { 0.0 };
            let dj3 = if j == 2 { 1.0 } else { 0.0 };
            let (ri, rj, r3) = (big_r[i], big_r[j], big_r.z);
            let dipole = h * (dij * inv3 - 3.0 * ri * rj * inv5);
            let doublet =
                di3 * rj * inv3 - (dij * r3 + ri * dj3) * inv3 + 3.0 * ri * r3 * rj * inv5;
            g[(i, j)] += 2.0 * h * sign * (dipole + doublet);
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    fn source() -> Vector3<f64> {
        Vector3::new(0.3, -0.2, 1.3)
    }

    fn targets() -> [Vector3<f64>; 4] {
        [
            Vector3::new(1.0, 0.5, 0.9),
            Vector3::new(-2.0, 0.7, 3.0),
            Vector3::new(0.31, -0.18, 1.25),
            Vector3::new(5.0, -4.0, 0.2),
        ]
    }

    #[test]
    fn every_image_system_vanishes_on_the_wall() {
        for e in [0.0, 1e-3, 0.05, 0.3, 2.0] {
            for (x, y) in [(1.0, 0.5), (-2.0, 0.7), (0.3, -0.2), (40.0, 3.0)] {
                let g = regularized_blake(&Vector3::new(x, y, 0.0), &source(), e, 1.0);
                let scale = regularized_stokeslet(&Vector3::new(x, y, 0.0), &source(), e, 1.0);
                assert!(
                    g.abs().max() < 1e-15 * scale.abs().max().max(1.0),
                    "{e} {x} {y}: {g}"
                );
            }
        }
    }

    #[test]
    fn the_regularized_images_tend_to_blake_and_blake_far_away() {
        for x in targets().iter().filter(|x| (*x - source()).norm() > 0.5) {
            let exact = blake(x, &source(), 1.0);
            let previous = (regularized_blake(x, &source(), 0.02, 1.0) - exact)
                .abs()
                .max();
            let error = (regularized_blake(x, &source(), 0.01, 1.0) - exact)
                .abs()
                .max();
            // Second order in e away from the force.
            assert!(
                (previous / error - 4.0).abs() < 0.1,
                "{x}: {previous} {error}"
            );
        }
        // Far above the wall, Blake's tensor is the Stokeslet.
        let high = Vector3::new(0.0, 0.0, 1e6);
        let x = high + Vector3::new(1.0, 2.0, -0.5);
        let relative = (blake(&x, &high, 1.0) - stokeslet(&x, &high, 1.0))
            .abs()
            .max()
            / stokeslet(&x, &high, 1.0).abs().max();
        assert!(relative < 1e-5, "{relative}");
    }

    #[test]
    fn the_regularized_stokeslet_is_the_stokeslet_far_off_and_finite_at_the_force() {
        let x = Vector3::new(3.0, -1.0, 2.0);
        let s = stokeslet(&x, &source(), 1.0);
        let relative = (regularized_stokeslet(&x, &source(), 1e-3, 1.0) - s)
            .abs()
            .max();
        assert!(relative < 1e-6 * s.abs().max());
        let at = regularized_stokeslet(&source(), &source(), 0.5, 2.0);
        assert!(
            (at - Matrix3::identity() * (2.0 / (8.0 * PI * 2.0 * 0.5)))
                .abs()
                .max()
                < 1e-15
        );
    }

    #[test]
    fn blake_is_reciprocal() {
        // Lorentz reciprocity: B(x, x0) = B(x0, x)^T for the singular tensor.
        for x in targets() {
            let forward = blake(&x, &source(), 1.0);
            let back = blake(&source(), &x, 1.0).transpose();
            assert!(
                (forward - back).abs().max() < 1e-13 * forward.abs().max(),
                "{x}"
            );
        }
    }
}
