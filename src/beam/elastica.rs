//! The discrete planar elastica of the time-domain model ([docs/model.md section 5](crate::model_doc#5-the-time-domain-model)).
//!
//! A tail of length `l` is `N` straight, inextensible segments of length
//! `ds = l / N`; its shape is the list of the segments' absolute tangent
//! angles `phi_1..phi_N` in the lab frame (inextensibility holds exactly).
//! The tail points away from the head along `sigma (cos phi, sin phi)`,
//! `sigma = +1` for tail A and `-1` for tail B, so a straight robot has every
//! `phi_k` equal to the head angle `theta`.
//!
//! Bending energy, with the curvature between neighbouring segments taken at
//! their junction and the clamp `phi(0) = theta` at the joint, half a segment
//! from the first midpoint:
//!
//! `E = (E I / 2 ds) sum_(k=1..N-1) (phi_(k+1) - phi_k)^2 + (E I / ds) (phi_1 - theta)^2`.
//!
//! The joint term is the curvature `(phi_1 - theta) / (ds / 2)` held over the
//! half segment `ds / 2`; the free tip carries no moment.

/// A discretised tail: its bending stiffness, segment length and count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastica {
    /// Bending stiffness `E I` (N m^2).
    pub bending_stiffness: f64,
    /// Segment length `ds` (m).
    pub segment: f64,
    /// Number of segments `N`.
    pub segments: usize,
}

impl Elastica {
    /// A tail of `length` (m) in `segments` pieces.
    pub fn new(bending_stiffness: f64, length: f64, segments: usize) -> Elastica {
        Elastica {
            bending_stiffness,
            segment: length / segments as f64,
            segments,
        }
    }

    /// Bending energy (J) of angles `phi` clamped at head angle `theta`.
    pub fn energy(&self, theta: f64, phi: &[f64]) -> f64 {
        let c = self.bending_stiffness / self.segment;
        let mut e = c * (phi[0] - theta).powi(2);
        for w in phi.windows(2) {
            e += 0.5 * c * (w[1] - w[0]).powi(2);
        }
        e
    }

    /// Adds the generalised elastic forces `-dE/dtheta` to `f_theta` and
    /// `-dE/dphi_k` to `f_phi[k]`.
    pub fn add_forces(&self, theta: f64, phi: &[f64], f_theta: &mut f64, f_phi: &mut [f64]) {
        let c = self.bending_stiffness / self.segment;
        let joint = 2.0 * c * (phi[0] - theta);
        *f_theta += joint;
        f_phi[0] -= joint;
        for k in 0..phi.len() - 1 {
            let m = c * (phi[k + 1] - phi[k]);
            f_phi[k] += m;
            f_phi[k + 1] -= m;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forces_are_minus_the_energy_gradient() {
        let e = Elastica::new(2.0, 1.0, 5);
        let phi = [0.1, -0.3, 0.25, 0.7, 0.0];
        let theta = 0.2;
        let (mut ft, mut fp) = (0.0, [0.0; 5]);
        e.add_forces(theta, &phi, &mut ft, &mut fp);
        let h = 1e-6;
        let d_theta = (e.energy(theta + h, &phi) - e.energy(theta - h, &phi)) / (2.0 * h);
        assert!((ft + d_theta).abs() < 1e-7);
        for k in 0..5 {
            let (mut p, mut m) = (phi, phi);
            p[k] += h;
            m[k] -= h;
            let d = (e.energy(theta, &p) - e.energy(theta, &m)) / (2.0 * h);
            assert!((fp[k] + d).abs() < 1e-7, "k = {k}");
        }
        // A rigid rotation stores no energy and feels no net torque.
        let sum: f64 = ft + fp.iter().sum::<f64>();
        assert!(sum.abs() < 1e-12);
    }
}
