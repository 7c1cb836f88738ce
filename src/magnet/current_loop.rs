//! The field of one circular current loop ([docs/model.md section 3](crate::model_doc#3-magnetic-actuation)).
//!
//! Two independent routes to the same field:
//!
//! - **Biot-Savart quadrature**, `B(p) = (mu0 I / 4 pi) oint dl x (p - q) / |p - q|^3`,
//!   by the equal-weight trapezoid rule over the loop angle. The integrand is
//!   periodic and analytic in a strip `|Im phi| < s` with
//!   `cosh s = 2 / m - 1` (`m` below), so the error falls like `e^(-s N)`:
//!   the number of nodes is chosen from the distance to the wire for a
//!   requested accuracy, and capped.
//! - **Closed form** with complete elliptic integrals (Jackson; Simpson et
//!   al., NASA/TM-2001-211209). In the loop's frame (`z` along its axis,
//!   `rho` from it), with radius `a`, `alpha^2 = (a - rho)^2 + z^2`,
//!   `beta^2 = (a + rho)^2 + z^2`, `m = 4 a rho / beta^2`, `m1 = alpha^2 / beta^2`
//!   and `C = mu0 I / pi`:
//!
//!   `B_z = C / (2 alpha^2 beta) [(a^2 - rho^2 - z^2) E(m) + alpha^2 K(m)]
//!        = C / (2 alpha^2 beta) [2 a (a - rho) K(m) - m D(m) (a^2 - rho^2 - z^2)]`,
//!
//!   `B_rho = C z / (2 alpha^2 beta rho) [(a^2 + rho^2 + z^2) E(m) - alpha^2 K(m)]
//!          = C z a / (alpha^2 beta) [K(m) - (2 - m) D(m)]`,
//!
//!   the second form, with `D = (K - E) / m`, obtained by substituting
//!   `alpha^2 = a^2 + rho^2 + z^2 - 2 a rho` and `(a^2 + rho^2 + z^2) / beta^2 = 1 - m/2`:
//!   it has no `1 / rho`, so it holds on the axis. The bracket
//!   `G(m) = K - (2 - m) D` vanishes like `(3 pi / 16) m` there and is summed
//!   from its series for small `m`. `K` comes from the complementary
//!   parameter `m1`, accurate next to the wire.
//!
//! The paper's Eqs. 13-17 are the same field with misprints (docs/model.md): the
//! exponent of `F0` in Eqs. 16-17 belongs in the numerator, and the Helmholtz
//! factors of Eqs. 13-14 cancel to `mu0 N I / (4 pi r)`.
//!
//! **The gradient** `dB_i / dx_j`, closed form. Off the wire the field is
//! curl- and divergence-free, so in the loop's frame only three of its
//! derivatives are independent: `B_rho / rho`, `dB_rho/dz = dB_z/drho` and
//! `dB_rho/drho`; then `dB_z/dz = -dB_rho/drho - B_rho/rho` and
//!
//! `G = dB_z/dz e_z e_z^T + dB_z/drho (e_z e_rho^T + e_rho e_z^T)
//!    + dB_rho/drho e_rho e_rho^T + (B_rho / rho) e_phi e_phi^T`.
//!
//! All three come from differentiating `B_rho = C z a G(m) / (alpha^2 beta)`,
//! with `dm/dz = -2 z m / beta^2`, `dm/drho = 4 a (a^2 - rho^2 + z^2) / beta^4`
//! and `G'(m) = 3 D / 2 - G / m` (from `dK/dm = (E - m1 K) / (2 m m1)` and
//! `dE/dm = (E - K) / (2 m)`), so they cost the one AGM pass of the field:
//!
//! `B_rho / rho = C 4 z a^2 (G / m) / (alpha^2 beta^3)`,
//! `dB_rho/dz = C a / (alpha^2 beta) [G (1 - 2 z^2 / alpha^2 - z^2 / beta^2) - 2 z^2 m G' / beta^2]`,
//! `dB_rho/drho = C z a / (alpha^2 beta) [G' dm/drho + G (2 (a - rho) / alpha^2 - (a + rho) / beta^2)]`.
//!
//! `G / m` is summed from its series near the axis, where it tends to
//! `3 pi / 16`; no term divides by `rho`.
//!
//! The gradient by quadrature, the independent check, is the same
//! trapezoid rule applied to the analytic derivative of the Biot-Savart
//! integrand, `d/dp_j [t x r / |r|^3] = (t x e_j) / |r|^3 - 3 (t x r) r_j / |r|^5`,
//! which converges at the same rate.

use super::elliptic::complete_k_e_d;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// Vacuum permeability `mu0` (N/A^2), CODATA 2022.
pub const MU0: f64 = 1.256_637_061_27e-6;

/// Largest number of quadrature nodes; beyond it the point is too close to
/// the wire for the requested accuracy and an error is returned.
pub const MAX_NODES: usize = 1 << 20;

/// Points closer to the wire than this fraction of the radius are "on the
/// wire": the field of an ideal filament diverges there.
pub const WIRE_TOLERANCE: f64 = 1e-9;

/// A circular filament of current.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentLoop {
    /// Centre (m).
    pub center: Vector3<f64>,
    /// Unit normal; the current circulates counter-clockwise about it, so a
    /// positive current gives a moment `I pi a^2` along it.
    pub axis: Vector3<f64>,
    /// Radius `a` (m).
    pub radius: f64,
    /// Current `I` (A).
    pub current: f64,
}

/// The loop-frame coordinates of a point, in units of `scale` (the larger
/// of the radius and the point's distance from the centre, so that no
/// square overflows whatever the finite inputs).
struct Local {
    /// The unit of `a`, `rho`, `z` (m).
    scale: f64,
    /// The loop's radius.
    a: f64,
    rho: f64,
    z: f64,
    /// Unit vector from the axis toward the point (any normal on the axis).
    e_rho: Vector3<f64>,
    alpha2: f64,
    beta2: f64,
}

impl CurrentLoop {
    /// A loop, checked: finite centre, non-zero axis (normalised), positive
    /// radius, finite current.
    pub fn new(
        center: Vector3<f64>,
        axis: Vector3<f64>,
        radius: f64,
        current: f64,
    ) -> Result<Self> {
        if !center.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidInput {
                name: "loop center".into(),
                message: format!("must be finite, got {center:?}"),
            });
        }
        let n = axis.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(Error::invalid("loop axis length", n, "a finite value > 0"));
        }
        crate::error::require_positive("loop radius", radius)?;
        if !current.is_finite() {
            return Err(Error::invalid("loop current", current, "a finite value"));
        }
        Ok(CurrentLoop {
            center,
            axis: axis / n,
            radius,
            current,
        })
    }

    fn local(&self, p: &Vector3<f64>) -> Result<Local> {
        if !p.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidInput {
                name: "field point".into(),
                message: format!("must be finite, got {p:?}"),
            });
        }
        // Halves first: p - center itself may overflow.
        let half = p * 0.5 - self.center * 0.5;
        // |half| without squaring a huge component.
        let big = half.amax();
        let length = if big > 0.0 {
            big * (half / big).norm()
        } else {
            0.0
        };
        let unit = length.max(0.5 * self.radius);
        let d = half / unit;
        let scale = 2.0 * unit;
        let (z, radial) = split(&d, &self.axis);
        let rho = radial.norm();
        let e_rho = if rho > 0.0 {
            radial / rho
        } else {
            any_normal(&self.axis)
        };
        let a = 0.5 * self.radius / unit;
        let alpha2 = (a - rho).powi(2) + z * z;
        let beta2 = (a + rho).powi(2) + z * z;
        if alpha2.sqrt() <= WIRE_TOLERANCE * a {
            return Err(Error::InvalidInput {
                name: "field point".into(),
                message: format!(
                    "({:e}, {:e}, {:e}) m lies on the wire of a loop of radius {:e} m (distance {:e} m): the field of a filament diverges there",
                    p.x,
                    p.y,
                    p.z,
                    self.radius,
                    alpha2.sqrt() * scale
                ),
            });
        }
        Ok(Local {
            scale,
            a,
            rho,
            z,
            e_rho,
            alpha2,
            beta2,
        })
    }

    /// The field `B` (T) at `p` (m), closed form, computed in units of the
    /// larger of the radius and the distance (the field of lengths scaled
    /// by `s` is scaled by `1 / s`), so that it is finite, or decays to
    /// zero far away, for any finite input.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a point that is not finite or lies on the
    /// wire; [`Error::NonFinite`] if the field itself exceeds the range of
    /// `f64` (a huge current next to the wire).
    pub fn field(&self, p: &Vector3<f64>) -> Result<Vector3<f64>> {
        let l = self.local(p)?;
        let (bz, brho) = axial_radial(l.a, l.rho, l.z, l.alpha2, l.beta2);
        let c = MU0 * self.current / PI / l.scale;
        let b = (self.axis * bz + l.e_rho * brho) * c;
        if !b.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "loop field".into(),
                context: format!(
                    "current {:e} A, radius {:e} m, at ({:e}, {:e}, {:e}) m",
                    self.current, self.radius, p.x, p.y, p.z
                ),
            });
        }
        Ok(b)
    }

    /// Quadrature nodes needed at `p` for relative accuracy `rel_tol`.
    fn nodes(&self, l: &Local, rel_tol: f64) -> Result<usize> {
        let m = 4.0 * l.a * l.rho / l.beta2;
        // Half-width of the strip of analyticity: cosh s = 2/m - 1 (infinite on the axis).
        let s = if m > 0.0 {
            (2.0 / m - 1.0).acosh()
        } else {
            f64::INFINITY
        };
        // Error ~ e^(-s N) times a modest constant; 4 extra e-foldings of margin.
        let n = ((rel_tol.ln().abs() + 4.0) / s).ceil();
        let n = if n.is_finite() {
            (n as usize).max(8)
        } else {
            8
        };
        if n > MAX_NODES {
            return Err(Error::Numerical {
                what: format!(
                    "Biot-Savart quadrature {:e} m from the wire",
                    l.alpha2.sqrt() * l.scale
                ),
                residual: n as f64,
                tolerance: MAX_NODES as f64,
            });
        }
        Ok(n)
    }

    /// The field `B` (T) at `p` (m) by trapezoid quadrature of the
    /// Biot-Savart law to relative accuracy about `rel_tol` (> 0), and the
    /// number of nodes used.
    pub fn field_quadrature(
        &self,
        p: &Vector3<f64>,
        rel_tol: f64,
    ) -> Result<(Vector3<f64>, usize)> {
        let (b, _, n) = self.quadrature(p, rel_tol, false)?;
        Ok((b, n))
    }

    /// The field `B` (T) and its gradient `G[(i, j)] = dB_i / dx_j` (T/m) at
    /// `p` (m), closed form (module docs), in units of the larger of the
    /// radius and the distance like [`CurrentLoop::field`].
    ///
    /// # Errors
    /// As [`CurrentLoop::field`]; [`Error::NonFinite`] if the gradient
    /// overflows.
    pub fn field_and_gradient(&self, p: &Vector3<f64>) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        let l = self.local(p)?;
        let t = loop_terms(l.a, l.rho, l.z, l.alpha2, l.beta2);
        let c = MU0 * self.current / PI / l.scale;
        let b = (self.axis * t.bz + l.e_rho * t.brho) * c;
        let g = t.gradient(&self.axis, &l.e_rho) * (c / l.scale);
        if !(b.iter().all(|v| v.is_finite()) && g.iter().all(|v| v.is_finite())) {
            return Err(Error::NonFinite {
                quantity: "loop field or gradient".into(),
                context: format!(
                    "current {:e} A, radius {:e} m, at ({:e}, {:e}, {:e}) m",
                    self.current, self.radius, p.x, p.y, p.z
                ),
            });
        }
        Ok((b, g))
    }

    /// The gradient `G[(i, j)] = dB_i / dx_j` (T/m) at `p`, by quadrature of
    /// the differentiated Biot-Savart integrand to relative accuracy about
    /// `rel_tol`, and the field with it: the independent check of
    /// [`CurrentLoop::field_and_gradient`].
    pub fn field_and_gradient_quadrature(
        &self,
        p: &Vector3<f64>,
        rel_tol: f64,
    ) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        let (b, g, _) = self.quadrature(p, rel_tol, true)?;
        Ok((b, g))
    }

    fn quadrature(
        &self,
        p: &Vector3<f64>,
        rel_tol: f64,
        gradient: bool,
    ) -> Result<(Vector3<f64>, Matrix3<f64>, usize)> {
        if !(rel_tol.is_finite() && rel_tol > 0.0) {
            return Err(Error::invalid(
                "quadrature tolerance",
                rel_tol,
                "a finite value > 0",
            ));
        }
        let l = self.local(p)?;
        let n = self.nodes(&l, rel_tol)?;
        let u = any_normal(&self.axis);
        let v = self.axis.cross(&u);
        let a = self.radius;
        let (mut b, mut g) = (Vector3::zeros(), Matrix3::zeros());
        for i in 0..n {
            let phi = 2.0 * PI * i as f64 / n as f64;
            let (s, c) = phi.sin_cos();
            let q = self.center + (u * c + v * s) * a;
            let t = (v * c - u * s) * a; // dq/dphi
            let r = p - q;
            let r2 = r.norm_squared();
            let inv3 = 1.0 / (r2 * r2.sqrt());
            let txr = t.cross(&r);
            b += txr * inv3;
            if gradient {
                let inv5 = inv3 / r2;
                for j in 0..3 {
                    let mut ej = Vector3::zeros();
                    ej[j] = 1.0;
                    let col = t.cross(&ej) * inv3 - txr * (3.0 * r[j] * inv5);
                    for k in 0..3 {
                        g[(k, j)] += col[k];
                    }
                }
            }
        }
        let scale = MU0 * self.current / (4.0 * PI) * (2.0 * PI / n as f64);
        Ok((b * scale, g * scale, n))
    }

    /// The loop's magnetic moment `I pi a^2 n` (A m^2).
    pub fn moment(&self) -> Vector3<f64> {
        self.axis * (self.current * PI * self.radius * self.radius)
    }
}

/// `(B_z, B_rho) / C` of a loop of radius `a` at `(rho, z)` in its frame,
/// given `alpha^2` and `beta^2` (the closed form of the module docs).
pub(crate) fn axial_radial(a: f64, rho: f64, z: f64, alpha2: f64, beta2: f64) -> (f64, f64) {
    let p = Parts::new(a, rho, z, alpha2, beta2);
    (p.bz, z * a * p.inv * p.g)
}

/// What the field and its gradient share: `m`, `D`, `1 / (alpha^2 beta)`,
/// `B_z / C` and `G(m)`.
struct Parts {
    m: f64,
    d: f64,
    beta: f64,
    inv: f64,
    bz: f64,
    g: f64,
}

impl Parts {
    /// `G(m) / m`, from its series near the axis.
    fn g_over_m(&self) -> f64 {
        if self.m < 0.05 {
            g_over_m_series(self.m)
        } else {
            self.g / self.m
        }
    }

    fn new(a: f64, rho: f64, z: f64, alpha2: f64, beta2: f64) -> Parts {
        let m = 4.0 * a * rho / beta2;
        let m1 = alpha2 / beta2;
        let (k, _, d) = complete_k_e_d(m, m1);
        let beta = beta2.sqrt();
        let inv = 1.0 / (alpha2 * beta);
        // (a^2 - rho^2 - z^2) E + alpha^2 K, rewritten with E = K - m D as
        // 2 a (a - rho) K - m D (a^2 - rho^2 - z^2): exact on the axis, and it
        // cancels like rho / a rather than (rho^2 + z^2) / a^2 far away.
        let bz = 0.5 * inv * (2.0 * a * (a - rho) * k - m * d * (a * a - rho * rho - z * z));
        let g = if m < 0.05 {
            g_series(m)
        } else {
            k - (2.0 - m) * d
        };
        Parts {
            m,
            d,
            beta,
            inv,
            bz,
            g,
        }
    }
}

/// A loop's field and the independent derivatives of it in the loop's
/// frame, in units of `C = mu0 I / pi` and of the lengths passed in
/// (module docs). Sums of them over coaxial loops are the sums' terms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct LoopTerms {
    pub bz: f64,
    pub brho: f64,
    /// `B_rho / rho` (finite on the axis).
    pub brho_over_rho: f64,
    /// `dB_z/drho = dB_rho/dz`.
    pub dbz_drho: f64,
    pub dbrho_drho: f64,
}

impl LoopTerms {
    /// `self += w other`.
    pub fn add_scaled(&mut self, other: &LoopTerms, w: f64) {
        self.bz += w * other.bz;
        self.brho += w * other.brho;
        self.brho_over_rho += w * other.brho_over_rho;
        self.dbz_drho += w * other.dbz_drho;
        self.dbrho_drho += w * other.dbrho_drho;
    }

    /// The gradient in the lab frame (module docs), for the loop's `axis`
    /// and the unit vector `e_rho` from the axis toward the point (any
    /// normal of the axis on it).
    pub fn gradient(&self, axis: &Vector3<f64>, e_rho: &Vector3<f64>) -> Matrix3<f64> {
        let e_phi = axis.cross(e_rho);
        let dbz_dz = -self.dbrho_drho - self.brho_over_rho;
        axis * axis.transpose() * dbz_dz
            + (axis * e_rho.transpose() + e_rho * axis.transpose()) * self.dbz_drho
            + e_rho * e_rho.transpose() * self.dbrho_drho
            + e_phi * e_phi.transpose() * self.brho_over_rho
    }
}

/// [`LoopTerms`] of a loop of radius `a` at `(rho, z)` in its frame, given
/// `alpha^2` and `beta^2`; `B_z` and `B_rho` are those of [`axial_radial`],
/// bit for bit.
pub(crate) fn loop_terms(a: f64, rho: f64, z: f64, alpha2: f64, beta2: f64) -> LoopTerms {
    let parts = Parts::new(a, rho, z, alpha2, beta2);
    let g_over_m = parts.g_over_m();
    let Parts {
        m, d, inv, bz, g, ..
    } = parts;
    let g_prime = 1.5 * d - g_over_m;
    // Two reciprocals instead of eight divisions.
    let (inv_a2, inv_b2) = (1.0 / alpha2, 1.0 / beta2);
    let z2 = z * z;
    let m_rho = 4.0 * a * (a * a - rho * rho + z2) * (inv_b2 * inv_b2);
    let za = z * a * inv;
    LoopTerms {
        bz,
        brho: z * a * inv * g,
        brho_over_rho: za * (4.0 * a * inv_b2) * g_over_m,
        dbz_drho: a
            * inv
            * (g * (1.0 - z2 * (2.0 * inv_a2 + inv_b2)) - 2.0 * z2 * m * g_prime * inv_b2),
        dbrho_drho: za * (g_prime * m_rho + g * (2.0 * (a - rho) * inv_a2 - (a + rho) * inv_b2)),
    }
}

/// A loop's `(B_z, B_rho, A_phi / rho) / C` at `(rho, z)` in its frame, given
/// `alpha^2` and `beta^2`: one AGM pass. The vector potential (Jackson
/// 5.37) `A_phi = C (a / beta) [(2 - m) K - 2 E] / m = C (a / beta) (2 D - K)`,
/// and `2 D - K = m (D - G / m)`, so `A_phi / rho = C 4 a^2 (D - G / m) / beta^3`,
/// finite on the axis.
pub(crate) fn field_and_potential(
    a: f64,
    rho: f64,
    z: f64,
    alpha2: f64,
    beta2: f64,
) -> (f64, f64, f64) {
    let parts = Parts::new(a, rho, z, alpha2, beta2);
    let g_over_m = parts.g_over_m();
    let Parts {
        d,
        beta,
        inv,
        bz,
        g,
        ..
    } = parts;
    let a_over_rho = 4.0 * a * a * (d - g_over_m) / (beta2 * beta);
    (bz, z * a * inv * g, a_over_rho)
}

/// `G(m) = K - (2 - m) D = (pi/2) sum_(n>=1) g_n m^n`, with
/// `g_n = c_n^2 - 2 c_n c_(n+1) + c_(n-1) c_n` and `c_n = (2n)! / (4^n n!^2)`,
/// from `K = (pi/2) sum c_n^2 m^n` and `D = (pi/2) sum c_n c_(n+1) m^n`.
/// For `m < 0.05`, 14 terms leave less than `0.05^15 < 1e-19`.
fn g_series(m: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 * power_sum(m, m)
}

/// `G(m) / m = (pi/2) sum_(n>=1) g_n m^(n-1)` (see [`g_series`]), for `m < 0.05`.
fn g_over_m_series(m: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 * power_sum(m, 1.0)
}

/// `sum_n g_n first m^(n-1)` over [`G_SERIES`], in order. The terms are
/// positive and falling, so once one leaves the sum unchanged so would all
/// the rest: stopping there gives the bits of the whole sum.
fn power_sum(m: f64, first: f64) -> f64 {
    let (mut sum, mut power) = (0.0, first);
    for g in G_SERIES {
        let next = sum + g * power;
        if next == sum {
            break;
        }
        sum = next;
        power *= m;
    }
    sum
}

/// `g_1 ... g_14` of [`g_series`], computed once at compile time.
const G_SERIES: [f64; 14] = g_coefficients();

const fn g_coefficients() -> [f64; 14] {
    let mut out = [0.0; 14];
    let (mut c_prev, mut c) = (1.0, 0.5); // c_0, c_1
    let mut n = 1;
    while n < 15 {
        let c_next = c * (2 * n + 1) as f64 / (2 * n + 2) as f64;
        out[n - 1] = c * c - 2.0 * c * c_next + c_prev * c;
        c_prev = c;
        c = c_next;
        n += 1;
    }
    out
}

/// `d` split along the unit `axis`: its component `z` along it and the
/// part normal to it. The normal part is projected twice: near the axis the
/// first projection leaves rounding that is not normal to it (the second
/// is exact, so a no-op, for an axis along a coordinate).
pub(crate) fn split(d: &Vector3<f64>, axis: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let z = d.dot(axis);
    let radial = d - axis * z;
    (z, radial - axis * axis.dot(&radial))
}

/// A unit vector normal to the unit vector `n`.
pub(crate) fn any_normal(n: &Vector3<f64>) -> Vector3<f64> {
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    n.cross(&helper).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_series_meets_the_closed_form() {
        for m in [0.03f64, 0.049, 0.051, 0.08] {
            let (k, _, d) = complete_k_e_d(m, 1.0 - m);
            let closed = k - (2.0 - m) * d;
            assert!((g_series(m) / closed - 1.0).abs() < 1e-13, "m = {m}");
        }
        assert!((g_series(1e-8) / (3.0 * PI / 16.0 * 1e-8) - 1.0).abs() < 1e-7);
        for m in [1e-6f64, 0.03, 0.049] {
            assert!((g_over_m_series(m) * m / g_series(m) - 1.0).abs() < 1e-15);
        }
        assert!((g_over_m_series(0.0) / (3.0 * PI / 16.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn g_prime_is_the_derivative_of_g() {
        // G' = 3 D / 2 - G / m against a fourth-order difference of G.
        let g = |m: f64| {
            let (k, _, d) = complete_k_e_d(m, 1.0 - m);
            k - (2.0 - m) * d
        };
        for m in [0.1f64, 0.5, 0.9, 0.99] {
            let h = 1e-3 * (1.0 - m);
            let diff =
                (g(m - 2.0 * h) - 8.0 * g(m - h) + 8.0 * g(m + h) - g(m + 2.0 * h)) / (12.0 * h);
            let (_, _, d) = complete_k_e_d(m, 1.0 - m);
            let closed = 1.5 * d - g(m) / m;
            assert!(
                (diff / closed - 1.0).abs() < 1e-9,
                "m = {m}: {diff} vs {closed}"
            );
        }
    }

    #[test]
    fn extreme_finite_inputs_give_a_finite_field_or_an_error() {
        let huge = 1e308;
        let unit = CurrentLoop::new(Vector3::zeros(), Vector3::z(), 1.0, 1.0).unwrap();
        // Far away the field decays to zero: finite, and at 1e6 radii the
        // dipole's mu0 m / (2 pi r^3) on the axis.
        let far = unit.field(&Vector3::new(0.0, 0.0, 1e6)).unwrap();
        let dipole = MU0 * PI / (2.0 * PI * 1e18);
        assert!((far.z / dipole - 1.0).abs() < 1e-10, "{far}");
        for p in [
            Vector3::new(huge, 0.0, 0.0),
            Vector3::new(huge, -huge, huge),
            Vector3::new(0.0, 0.0, -huge),
        ] {
            let b = unit.field(&p).unwrap();
            assert!(
                b.iter().all(|v| v.is_finite() && v.abs() < 1e-300),
                "{p}: {b}"
            );
        }
        // Loops of radius 1e300 and 1e308 m: at the centre mu0 I / (2 a),
        // tiny but right (subnormal, so only roughly, for 1e308); far from
        // the centre of a loop centred at -1e308.
        let big = CurrentLoop::new(Vector3::zeros(), Vector3::z(), 1e300, 1.0).unwrap();
        let b = big.field(&Vector3::zeros()).unwrap();
        assert!((b.z / (MU0 / 2e300) - 1.0).abs() < 1e-12, "{b}");
        let big = CurrentLoop::new(Vector3::zeros(), Vector3::z(), huge, 1.0).unwrap();
        let b = big.field(&Vector3::zeros()).unwrap();
        assert!((b.z / (MU0 / 2.0 / huge) - 1.0).abs() < 1e-6, "{b}");
        let shifted =
            CurrentLoop::new(Vector3::new(-huge, 0.0, 0.0), Vector3::z(), huge, 1.0).unwrap();
        let b = shifted.field(&Vector3::new(huge, 0.0, 0.0)).unwrap();
        assert!(b.iter().all(|v| v.is_finite()), "{b}");
        // A huge current next to the wire overflows: an error, not inf.
        let strong = CurrentLoop::new(Vector3::zeros(), Vector3::z(), 1e-300, huge).unwrap();
        assert!(
            strong
                .field(&Vector3::new(1.000_001e-300, 0.0, 0.0))
                .is_err()
        );
        // Scaling leaves ordinary fields unchanged: the centre of a 1 m loop.
        let b = unit.field(&Vector3::zeros()).unwrap();
        assert!((b.z / (MU0 / 2.0) - 1.0).abs() < 1e-14, "{b}");
    }
}
