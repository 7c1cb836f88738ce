//! The velocity of a straight segment carrying a uniform density of
//! regularized Stokeslets (the regularized Stokeslet segments of Cortez
//! 2018), unbounded in closed form and its wall images by quadrature
//! ([docs/model.md section 2, nonlocal hydrodynamics](crate::model_doc#nonlocal-hydrodynamics)).
//!
//! The segment runs from `p` to `p + L t` (`|t| = 1`) and carries the force
//! `f` spread uniformly, `f / L` per length. Its velocity at `x` is
//! `u = G f` with `G = (1 / L) int_0^L S_e(x - p - s t) ds`. With
//! `d = x - p`, `c = d . t`, the perpendicular offset `rho = d - c t`,
//! `sigma^2 = |rho|^2 + e^2`, `u = s - c` from `u1 = -c` to `u2 = L - c`
//! and `R = sqrt(u^2 + sigma^2)`:
//!
//! ```text
//! 8 pi mu L G = (A + e^2 K0) I + rho rho^T K0 - (rho t^T + t rho^T) K1 + t t^T K2
//! A  = asinh(u2 / sigma) - asinh(u1 / sigma)      int du / R
//! K0 = [u / R] / sigma^2                          int du / R^3
//! K1 = 1 / R(u1) - 1 / R(u2)                      int u du / R^3
//! K2 = A - [u / R]                                int u^2 du / R^3
//! ```
//!
//! The differences `[.]` from `u1` to `u2` are taken in forms without
//! cancellation where `u1` and `u2` share a sign, so that a distant segment
//! keeps its digits: `asinh a - asinh b = asinh((a^2 - b^2) / (a sqrt(1 +
//! b^2) + b sqrt(1 + a^2)))`, and likewise for `[u / R]`.

use super::kernel;
use crate::numerics::quadrature;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// A straight segment from `start` to `end` with blob size `blob`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// First end point, m.
    pub start: Vector3<f64>,
    /// Second end point, m.
    pub end: Vector3<f64>,
    /// Regularization `e` of its Stokeslets, m.
    pub blob: f64,
}

/// Gauss-Legendre points of each piece of the image quadrature.
const IMAGE_POINTS: usize = 8;

impl Segment {
    /// Length, m.
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }

    /// Midpoint, m.
    pub fn midpoint(&self) -> Vector3<f64> {
        (self.start + self.end) / 2.0
    }

    /// `G` of the module docs in unbounded fluid: the velocity at `x` per
    /// unit total force on the segment.
    pub fn unbounded(&self, x: &Vector3<f64>, viscosity: f64) -> Matrix3<f64> {
        let length = self.length();
        let t = (self.end - self.start) / length;
        let d = x - self.start;
        let c = d.dot(&t);
        let rho = d - t * c;
        let e2 = self.blob * self.blob;
        let sigma2 = rho.norm_squared() + e2;
        let (u1, u2) = (-c, length - c);
        let (r1, r2) = ((u1 * u1 + sigma2).sqrt(), (u2 * u2 + sigma2).sqrt());
        let a = asinh_difference(u1, u2, r1, r2, sigma2.sqrt());
        let u_over_r = ratio_difference(u1, u2, r1, r2, sigma2);
        let k0 = u_over_r / sigma2;
        let k1 = (u2 * u2 - u1 * u1) / (r1 * r2 * (r1 + r2));
        let k2 = a - u_over_r;
        let g = Matrix3::identity() * (a + e2 * k0) + rho * rho.transpose() * k0
            - (rho * t.transpose() + t * rho.transpose()) * k1
            + t * t.transpose() * k2;
        g / (8.0 * PI * viscosity * length)
    }

    /// The wall images' part of `G` (the wall `z = 0`, [`kernel::wall_images`]),
    /// by Gauss-Legendre quadrature on pieces no longer than the distance
    /// from `x` to the segment's image.
    pub fn images(&self, x: &Vector3<f64>, viscosity: f64) -> Matrix3<f64> {
        let length = self.length();
        let depth = x.z + self.start.z.min(self.end.z);
        let pieces = (length / depth).ceil().max(1.0) as usize;
        let rule = quadrature::cached(IMAGE_POINTS);
        let mut g = Matrix3::zeros();
        for k in 0..pieces {
            for &(node, weight) in rule {
                let s = (k as f64 + (node + 1.0) / 2.0) / pieces as f64;
                let y = self.start + (self.end - self.start) * s;
                g += kernel::wall_images(x, &y, self.blob, viscosity) * (weight / 2.0);
            }
        }
        g / pieces as f64
    }
}

/// `asinh(u2 / sigma) - asinh(u1 / sigma)`, without cancellation where `u1`
/// and `u2` share a sign; `r_k = sqrt(u_k^2 + sigma^2)`.
fn asinh_difference(u1: f64, u2: f64, r1: f64, r2: f64, sigma: f64) -> f64 {
    if u1 * u2 > 0.0 {
        ((u2 * u2 - u1 * u1) / (u2 * r1 + u1 * r2)).asinh()
    } else {
        (u2 / sigma).asinh() - (u1 / sigma).asinh()
    }
}

/// `u2 / r2 - u1 / r1`, without cancellation where `u1` and `u2` share a
/// sign: `sigma^2 (u2^2 - u1^2) / (r1 r2 (u2 r1 + u1 r2))`.
fn ratio_difference(u1: f64, u2: f64, r1: f64, r2: f64, sigma2: f64) -> f64 {
    if u1 * u2 > 0.0 {
        sigma2 * (u2 * u2 - u1 * u1) / (r1 * r2 * (u2 * r1 + u1 * r2))
    } else {
        u2 / r2 - u1 / r1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(1 / L) int S_e` by composite Gauss-Legendre on many pieces.
    fn by_quadrature(segment: &Segment, x: &Vector3<f64>, pieces: usize) -> Matrix3<f64> {
        let rule = quadrature::cached(12);
        let mut g = Matrix3::zeros();
        for k in 0..pieces {
            for &(node, weight) in rule {
                let s = (k as f64 + (node + 1.0) / 2.0) / pieces as f64;
                let y = segment.start + (segment.end - segment.start) * s;
                g += kernel::regularized_stokeslet(x, &y, segment.blob, 1.0) * (weight / 2.0);
            }
        }
        g / pieces as f64
    }

    #[test]
    fn the_closed_form_is_the_integral_of_the_regularized_stokeslet() {
        let segment = Segment {
            start: Vector3::new(0.2, -0.1, 0.3),
            end: Vector3::new(1.1, 0.4, -0.2),
            blob: 0.05,
        };
        let points = [
            segment.midpoint(),
            segment.start,
            Vector3::new(0.5, 0.2, 0.4),
            Vector3::new(-3.0, 1.0, 2.0),
            segment.end + (segment.end - segment.start) * 40.0,
            Vector3::new(300.0, -200.0, 100.0),
        ];
        for x in points {
            let exact = segment.unbounded(&x, 1.0);
            let by_rule = by_quadrature(&segment, &x, 2000);
            let error = (exact - by_rule).abs().max() / exact.abs().max();
            assert!(error < 1e-11, "{x}: {error}");
        }
    }

    #[test]
    fn a_far_segment_is_a_point_force() {
        let segment = Segment {
            start: Vector3::zeros(),
            end: Vector3::new(1e-3, 0.0, 0.0),
            blob: 1e-4,
        };
        for x in [Vector3::new(1e3, 0.0, 0.0), Vector3::new(0.0, 7e2, 1e2)] {
            let point = kernel::stokeslet(&x, &segment.midpoint(), 1.0);
            let error = (segment.unbounded(&x, 1.0) - point).abs().max() / point.abs().max();
            assert!(error < 1e-11, "{x}: {error}");
        }
    }

    #[test]
    fn the_images_of_a_segment_cancel_it_on_the_wall() {
        let segment = Segment {
            start: Vector3::new(0.0, 0.0, 0.5),
            end: Vector3::new(2.0, 0.3, 0.7),
            blob: 0.1,
        };
        for (x, y) in [(0.5, 0.1), (1.0, 0.0), (-1.0, 2.0)] {
            let wall = Vector3::new(x, y, 0.0);
            let total = segment.unbounded(&wall, 1.0) + segment.images(&wall, 1.0);
            let scale = segment.unbounded(&wall, 1.0).abs().max();
            assert!(total.abs().max() < 1e-6 * scale, "{x} {y}: {total}");
        }
    }
}
