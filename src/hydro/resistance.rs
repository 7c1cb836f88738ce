//! The 6x6 resistance matrices of paper Eqs. 8-10 ([docs/model.md section 2](crate::model_doc#2-hydrodynamics)).
//!
//! A generalised velocity is `(V, Omega)` (m/s, rad/s) of the body frame
//! about its origin; the fluid's force and torque about the origin are
//! `-Z (V, Omega)`. The matrices are public so that users can assemble the
//! resistance of a robot of any deformed shape; the planar models use the
//! `(x, y, rot z)` block, see [`planar_block`].

use super::{RftCoefficients, SpheroidResistance};
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// The skew matrix `S` of `p`, so that `S w = p x w`.
pub fn skew(p: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

/// Assembles `[[A, B], [B^T, C]]`.
fn blocks(a: &Matrix3<f64>, b: &Matrix3<f64>, c: &Matrix3<f64>) -> Matrix6<f64> {
    let mut z = Matrix6::zeros();
    z.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    z.fixed_view_mut::<3, 3>(0, 3).copy_from(b);
    z.fixed_view_mut::<3, 3>(3, 0).copy_from(&b.transpose());
    z.fixed_view_mut::<3, 3>(3, 3).copy_from(c);
    z
}

/// Resistance of the head (paper Eq. 9), a spheroid centred at `center`
/// with its symmetry axis along the unit vector `axis`:
///
/// `Z_h = [[D_tran, -D_tran S_b], [S_b D_tran, D_rot - S_b D_tran S_b]]`
///
/// with `D_tran = xi_par a a^T + xi_perp (1 - a a^T)`, `D_rot` likewise with
/// the rotational resistances, and `S_b` the skew matrix of the centre.
///
/// The paper's Eq. 9 has `D_rot` alone in the lower right block. That is
/// exact for a head centred at the origin, the only case the paper and the
/// steady model use; for an offset head the torque about the origin of the
/// drag on the head's translation, `-S_b D_tran S_b`, is needed too, or the
/// matrix is not positive definite (a property test checks this).
pub fn head_resistance(
    head: &SpheroidResistance,
    center: &Vector3<f64>,
    axis: &Vector3<f64>,
) -> Matrix6<f64> {
    let a = axis.normalize();
    let aa = a * a.transpose();
    let perp = Matrix3::identity() - aa;
    let d_tran = aa * head.axial + perp * head.transverse;
    let d_rot = aa * head.axial_rotation + perp * head.rotation;
    let s = skew(center);
    blocks(&d_tran, &(-d_tran * s), &(d_rot - s * d_tran * s))
}

/// Integrand of paper Eq. 10 at a point `p` of the centreline with local
/// drag matrix `k = R C R^T`:
/// `[[K, -K S], [S K, -S K S]]`.
fn tail_integrand(k: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix6<f64> {
    let s = skew(p);
    blocks(k, &(-k * s), &(-s * k * s))
}

/// Resistance of a tail whose centreline is the polyline through `points`
/// (paper Eq. 10), with the tail's RFT coefficients `rft`:
///
/// `Z_t = integral [[R C R^T, -R C R^T S], [S R C R^T, -S R C R^T S]] ds`.
///
/// On each straight piece the tangent is constant and `S` is linear in the
/// arc length, so the integrand is a quadratic in `s` and Simpson's rule
/// integrates it exactly: the only approximation is the polyline itself.
/// Errors if there are fewer than two points, a point is not finite, or two
/// consecutive points coincide.
pub fn tail_resistance(rft: &RftCoefficients, points: &[Vector3<f64>]) -> Result<Matrix6<f64>> {
    if points.len() < 2 {
        return Err(Error::InvalidInput {
            name: "centreline".into(),
            message: format!("needs at least 2 points, got {}", points.len()),
        });
    }
    let mut z = Matrix6::zeros();
    for (i, pair) in points.windows(2).enumerate() {
        let (p0, p1) = (pair[0], pair[1]);
        let d = p1 - p0;
        let len = d.norm();
        if !(len.is_finite() && len > 0.0) {
            return Err(Error::invalid(
                format!("centreline segment {i} length"),
                len,
                "a finite value > 0 (consecutive points must differ)",
            ));
        }
        let k = rft.local_matrix(&(d / len));
        let mid = (p0 + p1) * 0.5;
        z += (tail_integrand(&k, &p0) + tail_integrand(&k, &mid) * 4.0 + tail_integrand(&k, &p1))
            * (len / 6.0);
    }
    Ok(z)
}

/// Closed form of [`tail_resistance`] for a straight tail from `base` along
/// the unit vector `direction`, of length `length`. With
/// `S(s) = S_0 + s S_t` (`S_0 = skew(base)`, `S_t = skew(direction)`):
///
/// `int K = L K`, `int K S = K (L S_0 + L^2/2 S_t)`,
/// `int S K S = L S_0 K S_0 + L^2/2 (S_0 K S_t + S_t K S_0) + L^3/3 S_t K S_t`.
pub fn straight_tail_resistance(
    rft: &RftCoefficients,
    base: &Vector3<f64>,
    direction: &Vector3<f64>,
    length: f64,
) -> Matrix6<f64> {
    let t = direction.normalize();
    let k = rft.local_matrix(&t);
    let (s0, st) = (skew(base), skew(&t));
    let l = length;
    let int_s = s0 * l + st * (l * l / 2.0);
    let int_sks = s0 * k * s0 * l
        + (s0 * k * st + st * k * s0) * (l * l / 2.0)
        + st * k * st * (l.powi(3) / 3.0);
    blocks(&(k * l), &(-k * int_s), &(-int_sks))
}

/// `Z_r = Z_h + Z_A + Z_B` for the straight robot of a [`crate::Swimmer`]:
/// head at the origin along x, tail A from `x = +a_h` along +x, tail B from
/// `x = -a_h` along -x.
///
/// Unbounded fluid only: near a wall the crate models the planar block
/// alone ([`super::wall`]), so a swimmer with a wall is an error; its
/// planar resistances are [`crate::Swimmer::head_resistances`] and
/// [`crate::Swimmer::tail_coefficients`].
pub fn robot_resistance(swimmer: &crate::Swimmer) -> Result<Matrix6<f64>> {
    if let Some(h) = swimmer.wall_distance {
        return Err(Error::invalid(
            "wall_distance",
            h,
            "none: the 6x6 resistance is that of unbounded fluid (near a wall only the planar block is modelled: hydro::head_of, hydro::tail_of)",
        ));
    }
    straight_robot_resistance(swimmer)
}

/// `Z_h + Z_A + Z_B` of the straight robot of a [`crate::Swimmer`] (as
/// [`robot_resistance`]) from the swimmer's own coefficients,
/// [`crate::Swimmer::head_resistances`] and
/// [`crate::Swimmer::tail_coefficients`]: with a wall, the wall's, of which
/// only the planar block ([`planar_block`]) is modelled.
pub fn straight_robot_resistance(swimmer: &crate::Swimmer) -> Result<Matrix6<f64>> {
    let ex = Vector3::x();
    let mut z = head_resistance(&swimmer.head_resistances()?, &Vector3::zeros(), &ex);
    let a = swimmer.head.semi_major;
    for (tail, sign) in [(swimmer.tail_a, 1.0), (swimmer.tail_b, -1.0)] {
        if let Some(t) = tail {
            let rft = swimmer.tail_coefficients(&t)?;
            z += straight_tail_resistance(&rft, &(ex * (sign * a)), &(ex * sign), t.length);
        }
    }
    Ok(z)
}

/// The planar `(x, y, rot z)` block of a 6x6 resistance: rows and columns
/// 0, 1 and 5.
pub fn planar_block(z: &Matrix6<f64>) -> Matrix3<f64> {
    let idx = [0, 1, 5];
    Matrix3::from_fn(|i, j| z[(idx[i], idx[j])])
}
