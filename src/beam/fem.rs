//! Hermite-cubic finite elements of a tail: the discrete beam of the
//! models whose hydrodynamics is not a local drag
//! ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model)).
//!
//! An element of length `h` carries the deflection and slope at its two
//! ends, `(Y_a, Y'_a, Y_b, Y'_b)`, `'` the derivative along the tail's arc
//! length `s`, and interpolates `Y(s) = sum N_k(s) y_k` with the cubic
//! Hermite functions (`u = s / h`)
//!
//! ```text
//! N_1 = 1 - 3u^2 + 2u^3,  N_2 = h (u - 2u^2 + u^3),  N_3 = 3u^2 - 2u^3,  N_4 = h (u^3 - u^2)
//! ```
//!
//! Its matrices, each a quadratic form of `(y_a, y_b)`:
//! - stiffness: the Timoshenko element of Przemieniecki (1968), exact in
//!   statics, `E I / ((1 + P) h^3)` times
//!   `[[12, 6h, -12, 6h], [6h, (4 + P) h^2, -6h, (2 - P) h^2], ...]` with
//!   `P = 12 E I / (kappa G A h^2)`; `P = 0` is Euler-Bernoulli's;
//! - inertia: `rho_t A int N N^T ds + rho_t I int N' N'^T ds`, the
//!   consistent mass and the rotary inertia of the slope (the section's
//!   rotation taken as `Y'`, which neglects the shear strain's share of it:
//!   a change of order `P` in a term that is itself `w^2 rho_t I` small);
//! - `int N N^T ds`: the local drag's matrix, times `zeta_n`;
//! - `int N N'^T ds`: the thrust's bilinear form `int Y Y'^* ds`.
//!
//! The integrals are taken by 4-point Gauss-Legendre quadrature, exact for
//! these polynomials (degree at most 6).

use super::Section;
use crate::numerics::quadrature;
use nalgebra::{Matrix4, Vector4};

/// The Hermite functions and their first derivative at `u = s / h`.
pub(crate) fn shape(u: f64, h: f64) -> (Vector4<f64>, Vector4<f64>) {
    let (u2, u3) = (u * u, u * u * u);
    let n = Vector4::new(
        1.0 - 3.0 * u2 + 2.0 * u3,
        h * (u - 2.0 * u2 + u3),
        3.0 * u2 - 2.0 * u3,
        h * (u3 - u2),
    );
    let d = Vector4::new(
        -6.0 * u + 6.0 * u2,
        h * (1.0 - 4.0 * u + 3.0 * u2),
        6.0 * u - 6.0 * u2,
        h * (3.0 * u2 - 2.0 * u),
    ) / h;
    (n, d)
}

/// `int_0^h f(N, N') ds` by 4-point Gauss-Legendre.
fn integrate(h: f64, f: impl Fn(&Vector4<f64>, &Vector4<f64>) -> Matrix4<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    for &(x, w) in quadrature::cached(4) {
        let (n, d) = shape((x + 1.0) / 2.0, h);
        m += f(&n, &d) * (w * h / 2.0);
    }
    m
}

/// The matrices of one element of length `h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// Bending (and shear) stiffness.
    pub stiffness: Matrix4<f64>,
    /// Translational and rotary inertia.
    pub inertia: Matrix4<f64>,
    /// `int N N^T ds`.
    pub gram: Matrix4<f64>,
    /// `int N N'^T ds`.
    pub slope: Matrix4<f64>,
    /// `int N ds`: the generalised force of a unit force per length.
    pub load: Vector4<f64>,
}

impl Element {
    /// The element of length `h` of a tail of section `section`.
    pub fn new(section: &Section, h: f64) -> Element {
        let ei = section.bending_stiffness;
        let p = 12.0 * ei * section.shear_compliance / (h * h);
        let (h2, c) = (h * h, ei / ((1.0 + p) * h * h * h));
        #[rustfmt::skip]
        let stiffness = Matrix4::new(
            12.0, 6.0 * h, -12.0, 6.0 * h,
            6.0 * h, (4.0 + p) * h2, -6.0 * h, (2.0 - p) * h2,
            -12.0, -6.0 * h, 12.0, -6.0 * h,
            6.0 * h, (2.0 - p) * h2, -6.0 * h, (4.0 + p) * h2,
        ) * c;
        let (rho_a, rho_i) = (section.mass_per_length, section.rotary_inertia);
        let inertia = integrate(h, |n, d| {
            n * n.transpose() * rho_a + d * d.transpose() * rho_i
        });
        let gram = integrate(h, |n, _| n * n.transpose());
        let slope = integrate(h, |n, d| n * d.transpose());
        let load = Vector4::new(h / 2.0, h * h / 12.0, h / 2.0, -h * h / 12.0);
        Element {
            stiffness,
            inertia,
            gram,
            slope,
            load,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section() -> Section {
        Section {
            bending_stiffness: 2.0,
            shear_compliance: 0.0,
            mass_per_length: 3.0,
            rotary_inertia: 0.0,
        }
    }

    #[test]
    fn the_closed_forms_of_the_textbook() {
        let h = 0.7;
        let e = Element::new(&section(), h);
        // The consistent mass, rho A h / 420 [[156, 22h, 54, -13h], ...].
        let mass = e.inertia * (420.0 / (3.0 * h));
        let want = [156.0, 22.0 * h, 54.0, -13.0 * h];
        for (j, w) in want.iter().enumerate() {
            assert!((mass[(0, j)] - w).abs() < 1e-12, "{j}: {}", mass[(0, j)]);
        }
        // A rigid motion has no strain energy; the load is int N.
        let rigid = Vector4::new(1.0, 0.0, 1.0, 0.0);
        assert!((e.stiffness * rigid).norm() < 1e-12);
        let tilt = Vector4::new(0.0, 1.0, h, 1.0);
        assert!((e.stiffness * tilt).norm() < 1e-10);
        assert!((e.gram * Vector4::new(1.0, 0.0, 1.0, 0.0) - e.load).norm() < 1e-14);
        // int Y Y' ds for Y = s: h^2 / 2.
        assert!((tilt.dot(&(e.slope * tilt)) - h * h / 2.0).abs() < 1e-14);
    }
}
