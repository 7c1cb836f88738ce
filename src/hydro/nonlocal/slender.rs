//! Nonlocal slender-body theory of a straight filament acting on itself
//! ([docs/model.md section 2, nonlocal hydrodynamics](crate::model_doc#nonlocal-hydrodynamics)).
//!
//! The centreline velocity of a filament of length `L` and radius profile
//! `a(s)` carrying the force per length `f(s)` on the fluid (Keller &
//! Rubinow 1976; Johnson 1980; the nonlocal part regularized as Tornberg &
//! Shelley 2004 do):
//!
//! ```text
//! 8 pi mu u(s) = [(I + t t^T) Lg(s) + (I - 3 t t^T)] f(s)
//!              + int_0^L [(I + Rh Rh^T) f(s') - (I + t t^T) f(s)] / sqrt(|R|^2 + delta^2) ds'
//! Lg(s) = ln(4 s (L - s) / a(s)^2),   R = X(s) - X(s'),   Rh = R / |R|
//! ```
//!
//! - The radius is the tail's `a` except over the last `CAP_RADII` radii at
//!   each end, where it closes like a spheroid's, `a(s)^2 = a^2 (1 - (1 -
//!   d / c)^2)` at the distance `d < c = 2 a` from the end. Johnson's theory
//!   is uniformly valid for ends that close so; with blunt ends `Lg`
//!   diverges there and the force density with it.
//! - `delta = DELTA_RADII a = 3 a`: Tornberg and Shelley's regularization,
//!   which keeps the operator positive definite for every discretisation
//!   (the bare operator has negative eigenvalues for modes shorter than the
//!   radius, where slender-body theory does not apply).
//! - For a uniform `f` on a straight filament the integral vanishes, and the
//!   length average of `Lg` with blunt ends gives paper Eq. 3 exactly; the
//!   model's drag tends to Eq. 3 as `L / a` grows.
//!
//! Discretised with a constant force on each segment, collocated at the
//! midpoints `s_k`: the integral is `(I + t t^T) sum_j I_kj (f_j - f_k)`
//! with `I_kj = asinh((s_k - s_j^-) / delta) - asinh((s_k - s_j^+) / delta)`
//! over segment `j` from `s_j^-` to `s_j^+`. The drag converges at second
//! order in the segment length (`docs/verification.md`).

use super::segment::Segment;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::f64::consts::PI;

/// Length of the spheroidal closing of each end, in radii.
pub const CAP_RADII: f64 = 2.0;

/// Tornberg and Shelley's regularization length, in radii.
pub const DELTA_RADII: f64 = 3.0;

/// `a(s)^2 / a^2` at the distance `d` from the nearer end.
pub fn radius_profile_squared(d: f64, radius: f64) -> f64 {
    let cap = CAP_RADII * radius;
    if d < cap {
        let x = 1.0 - d / cap;
        1.0 - x * x
    } else {
        1.0
    }
}

/// The self-mobility of a straight filament made of `segments` (end to end,
/// in order) of radius `radius`: block `(k, j)` is the velocity at the
/// midpoint of segment `k` per unit total force on segment `j`.
pub fn self_mobility(segments: &[Segment], radius: f64, viscosity: f64) -> Result<DMatrix<f64>> {
    let n = segments.len();
    let length: f64 = segments.iter().map(Segment::length).sum();
    let t = (segments[n - 1].end - segments[0].start) / length;
    if segments
        .iter()
        .any(|s| ((s.end - s.start) / s.length() - t).norm() > 1e-9)
    {
        return Err(Error::input(
            "filament",
            "the nonlocal hydrodynamics takes straight filaments (the models' mean shapes)",
        ));
    }
    let bounds = arc_bounds(segments);
    let delta = DELTA_RADII * radius;
    let tt = t * t.transpose();
    let along = Matrix3::identity() + tt;
    let across = Matrix3::identity() - tt * 3.0;
    let scale = 1.0 / (8.0 * PI * viscosity);
    let mut m = DMatrix::zeros(3 * n, 3 * n);
    for k in 0..n {
        let s = (bounds[k].0 + bounds[k].1) / 2.0;
        let profile = radius * radius * radius_profile_squared(s.min(length - s), radius);
        let log = (4.0 * s * (length - s) / profile).ln();
        let mut self_sum = 0.0;
        for (j, &(lower, upper)) in bounds.iter().enumerate() {
            let weight = ((s - lower) / delta).asinh() - ((s - upper) / delta).asinh();
            if j != k {
                self_sum += weight;
                let h = upper - lower;
                m.fixed_view_mut::<3, 3>(3 * k, 3 * j)
                    .copy_from(&(along * (weight * scale / h)));
            }
        }
        let h = bounds[k].1 - bounds[k].0;
        let diagonal = (along * (log - self_sum) + across) * (scale / h);
        m.fixed_view_mut::<3, 3>(3 * k, 3 * k).copy_from(&diagonal);
    }
    Ok(m)
}

/// The arc-length interval of each segment from the filament's start.
fn arc_bounds(segments: &[Segment]) -> Vec<(f64, f64)> {
    let mut s = 0.0;
    segments
        .iter()
        .map(|segment| {
            let lower = s;
            s += segment.length();
            (lower, s)
        })
        .collect()
}

/// The velocity at `x` of segment `j`'s images in the wall (singular,
/// Blake's): the self-mobility's wall part.
pub fn image_mobility(segment: &Segment, x: &Vector3<f64>, viscosity: f64) -> Matrix3<f64> {
    let singular = Segment {
        blob: 0.0,
        ..*segment
    };
    singular.images(x, viscosity)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight(segments: usize, length: f64) -> Vec<Segment> {
        let t = Vector3::new(0.6, 0.8, 0.0);
        (0..segments)
            .map(|k| Segment {
                start: t * (length * k as f64 / segments as f64),
                end: t * (length * (k + 1) as f64 / segments as f64),
                blob: 0.0,
            })
            .collect()
    }

    #[test]
    fn a_uniform_force_sees_only_the_local_operator() {
        let (n, length, radius) = (40, 200e-6, 2e-6);
        let m = self_mobility(&straight(n, length), radius, 1.0).unwrap();
        let t = Vector3::new(0.6, 0.8, 0.0);
        let f = Vector3::new(0.3, -1.0, 0.5);
        let h = length / n as f64;
        let force: Vec<f64> = (0..n).flat_map(|_| [f.x * h, f.y * h, f.z * h]).collect();
        let u = &m * nalgebra::DVector::from_vec(force);
        for k in 0..n {
            let s = (k as f64 + 0.5) * h;
            let a2 = radius * radius * radius_profile_squared(s.min(length - s), radius);
            let log = (4.0 * s * (length - s) / a2).ln();
            let tt = t * t.transpose();
            let local = ((Matrix3::identity() + tt) * log + Matrix3::identity() - tt * 3.0) * f
                / (8.0 * PI);
            let got = Vector3::new(u[3 * k], u[3 * k + 1], u[3 * k + 2]);
            assert!(
                (got - local).norm() < 1e-12 * local.norm(),
                "{k}: {got} {local}"
            );
        }
    }

    #[test]
    fn the_operator_stays_positive_definite_on_fine_segments() {
        for n in [20, 100, 400] {
            let m = self_mobility(&straight(n, 200e-6), 2e-6, 1.0).unwrap();
            let symmetric = (&m + m.transpose()) / 2.0;
            let lowest = symmetric.symmetric_eigenvalues().min();
            assert!(lowest > 0.0, "{n} segments: {lowest}");
        }
    }

    #[test]
    fn a_bent_filament_is_refused() {
        let mut segments = straight(4, 1e-4);
        segments[3].end.z += 1e-5;
        assert!(self_mobility(&segments, 1e-6, 1.0).is_err());
    }
}
