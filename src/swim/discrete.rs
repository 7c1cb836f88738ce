//! The steady-periodic model on finite-element tails: the first-order
//! balance of the whole robot as one linear system in the head's motion
//! and the tails' nodal deflections and slopes, and the second-order mean
//! thrusts as quadratic forms of that solution
//! ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model)).
//!
//! With the generalised coordinates `q = (Y_h, theta, tail A's nodes, tail
//! B's nodes)`, the balance of elastic, inertial, fluid and magnetic forces
//! at the angular frequency `w` is
//!
//! ```text
//! (K - w^2 M + i w R + m B0 e_theta e_theta^T) q = m B0 swing e_theta
//! ```
//!
//! `K` and `M` assembled from [`crate::beam::fem`] (the joint node's
//! deflection and slope are the clamp's, `Y = Y_h + theta x_j` and
//! `Y' = sigma theta`), `R` the fluid's generalised resistance. The mean
//! thrust of each body is `F_b = (w / 2) Re(i q^T K_b conj(q))` for a real
//! matrix `K_b`, that is `(w / 2) (a^T K_b b - b^T K_b a)` with `q = a + i b`, and `U = sum F_b / D` with `D` the axial drag.
//!
//! This module holds the local hydrodynamics (resistive-force theory): `R`
//! is `zeta_n int N N^T` on each tail and `(xi_perp, xi_rot)` on the head,
//! and `K_b` gives `F = (zeta_n - zeta_t) int <dY/dt dY/dx> dx` and
//! `F_h = (xi_perp - xi_par) <theta dY_h/dt>`. It converges to
//! [`super::steady::SteadyModel`], the exact solution of the same
//! equations, at fourth order in the element length (a test checks it).

use super::steady::SteadySolution;
use crate::beam::{BeamModel, Section, fem::Element};
use crate::error::{Error, Result};
use crate::hydro::nonlocal::{DEFAULT_SEGMENTS, HeadResolution};
use crate::swimmer::Swimmer;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// The assembled matrices of a robot on finite-element tails.
#[derive(Debug, Clone)]
pub struct DiscreteModel {
    /// The robot's magnetic stiffness `m B0` and swing.
    magnet: (f64, f64),
    stiffness: DMatrix<f64>,
    inertia: DMatrix<f64>,
    resistance: DMatrix<f64>,
    /// `K_b` of the head, tail A and tail B (zero for a missing tail).
    thrust: [DMatrix<f64>; 3],
    axial_drag: f64,
}

/// The discretisation of the nonlocal model: beam elements per tail, each
/// cut into hydrodynamic segments that move with its cubic, and the head's
/// points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Beam elements per tail, in `[2, 400]`. Default 16 (the elements
    /// converge at fourth order; the reversal frequency moves by 1e-5 from
    /// 16 to 48, docs/verification.md).
    pub elements: usize,
    /// Hydrodynamic segments per tail, a multiple of `elements`, at most
    /// 2000. Default [`DEFAULT_SEGMENTS`].
    pub segments: usize,
    /// The head's points.
    pub head: HeadResolution,
}

impl Default for Resolution {
    fn default() -> Self {
        Resolution {
            elements: 16,
            segments: DEFAULT_SEGMENTS,
            head: HeadResolution::default(),
        }
    }
}

impl Resolution {
    /// Checks the counts; the error names the setting.
    pub fn check(&self) -> Result<()> {
        crate::error::require_count("elements", self.elements, 2, 400)?;
        crate::error::require_count("segments", self.segments, self.elements, 2000)?;
        if !self.segments.is_multiple_of(self.elements) {
            return Err(Error::invalid(
                "segments",
                self.segments as f64,
                format!("a multiple of the {} elements", self.elements),
            ));
        }
        Ok(())
    }
}

/// Where one node's two values come from: `(coordinate, factor)` pairs.
pub(super) type Map = [Vec<(usize, f64)>; 2];

impl DiscreteModel {
    /// Assembles `swimmer` with `segments` elements per tail under the beam
    /// theory `beam` and resistive-force theory.
    ///
    /// # Errors
    /// A swimmer out of range, or fewer than 2 segments.
    pub fn local(swimmer: &Swimmer, beam: BeamModel, segments: usize) -> Result<DiscreteModel> {
        let mut model = Self::beams(swimmer, beam, segments, true)?;
        let head = swimmer.head_resistances()?;
        model.resistance[(0, 0)] += head.transverse;
        model.resistance[(1, 1)] += head.rotation;
        model.thrust[0][(1, 0)] = -(head.transverse - head.axial);
        model.axial_drag += head.axial;
        Ok(model)
    }

    /// Assembles `swimmer` under the beam theory `beam` and the nonlocal
    /// hydrodynamics ([docs/model.md section 4](crate::model_doc#the-steady-model-with-nonlocal-hydrodynamics))
    /// at `resolution`.
    ///
    /// # Errors
    /// As [`Self::local`], a resolution out of range ([`Resolution::check`]),
    /// a body below the wall or a singular mobility.
    pub fn nonlocal(
        swimmer: &Swimmer,
        beam: BeamModel,
        resolution: &Resolution,
    ) -> Result<DiscreteModel> {
        resolution.check()?;
        let mut model = Self::beams(swimmer, beam, resolution.elements, false)?;
        let fluid = super::interaction::assemble(
            swimmer,
            resolution.elements,
            resolution.segments,
            &resolution.head,
        )?;
        model.resistance += fluid.resistance;
        model.thrust = fluid.thrust;
        model.axial_drag = fluid.axial_drag;
        Ok(model)
    }

    /// The tails' elastic and inertial matrices, with resistive-force
    /// theory's drag and thrust if `rft`.
    fn beams(
        swimmer: &Swimmer,
        beam: BeamModel,
        segments: usize,
        rft: bool,
    ) -> Result<DiscreteModel> {
        swimmer.check()?;
        if segments < 2 {
            return Err(Error::invalid("segments", segments as f64, "at least 2"));
        }
        let tails = [(swimmer.tail_a, 1.0), (swimmer.tail_b, -1.0)];
        let n = 2 + tails.iter().filter(|t| t.0.is_some()).count() * 2 * segments;
        let mut model = DiscreteModel {
            magnet: (swimmer.head.magnetic_moment * swimmer.field, swimmer.swing),
            stiffness: DMatrix::zeros(n, n),
            inertia: DMatrix::zeros(n, n),
            resistance: DMatrix::zeros(n, n),
            thrust: std::array::from_fn(|_| DMatrix::zeros(n, n)),
            axial_drag: 0.0,
        };
        let mut first = 2;
        for (k, (tail, sigma)) in tails.iter().enumerate() {
            let Some(tail) = tail else { continue };
            let c = swimmer.tail_coefficients(tail)?;
            let (zeta_n, thrust) = if rft {
                (c.normal, (c.normal - c.tangential) * sigma)
            } else {
                (0.0, 0.0)
            };
            let joint = sigma * swimmer.head.semi_major;
            let element = Element::new(&Section::new(tail, beam), tail.length / segments as f64);
            for e in 0..segments {
                let maps = [
                    node_map(e, first, joint, *sigma),
                    node_map(e + 1, first, joint, *sigma),
                ];
                model.add(&maps, &element, zeta_n, thrust, k + 1);
            }
            if rft {
                model.axial_drag += c.tangential * tail.length;
            }
            first += 2 * segments;
        }
        Ok(model)
    }

    /// Adds one element of tail `body` (1 or 2), its drag `zeta_n` and its
    /// thrust factor `(zeta_n - zeta_t) sigma`.
    fn add(&mut self, maps: &[Map; 2], element: &Element, zeta_n: f64, thrust: f64, body: usize) {
        let rows: Vec<&Vec<(usize, f64)>> = maps.iter().flat_map(|m| m.iter()).collect();
        for (a, row) in rows.iter().enumerate() {
            for (b, column) in rows.iter().enumerate() {
                for &(i, fi) in row.iter() {
                    for &(j, fj) in column.iter() {
                        let f = fi * fj;
                        self.stiffness[(i, j)] += f * element.stiffness[(a, b)];
                        self.inertia[(i, j)] += f * element.inertia[(a, b)];
                        self.resistance[(i, j)] += f * zeta_n * element.gram[(a, b)];
                        self.thrust[body][(i, j)] += f * thrust * element.slope[(a, b)];
                    }
                }
            }
        }
    }

    /// Solves at `frequency` (Hz, > 0).
    ///
    /// # Errors
    /// A frequency out of range, a singular system or a non-finite result.
    pub fn solve(&self, frequency: f64) -> Result<SteadySolution> {
        crate::domain::FREQUENCY_HZ.check("frequency_hz", frequency)?;
        let omega = 2.0 * PI * frequency;
        let (stiffness, swing) = self.magnet;
        let n = self.stiffness.nrows();
        let mut a = DMatrix::from_fn(n, n, |i, j| {
            C::new(
                self.stiffness[(i, j)] - omega * omega * self.inertia[(i, j)],
                omega * self.resistance[(i, j)],
            )
        });
        a[(1, 1)] += stiffness;
        let mut f = DVector::zeros(n);
        f[1] = C::new(stiffness * swing, 0.0);
        let (q, residual) = scaled_solve(&a, &f).ok_or_else(|| Error::Numerical {
            what: format!("the finite-element balance at {frequency} Hz (singular)"),
            residual: f64::INFINITY,
            tolerance: 0.0,
        })?;
        let (re, im) = (q.map(|v| v.re), q.map(|v| v.im));
        let thrust = self
            .thrust
            .each_ref()
            .map(|k| omega / 2.0 * (re.dot(&(k * &im)) - im.dot(&(k * &re))));
        let velocity = thrust.iter().sum::<f64>() / self.axial_drag;
        if !velocity.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".into(),
                context: format!("{frequency} Hz"),
            });
        }
        Ok(SteadySolution {
            frequency,
            velocity,
            head_angle: q[1],
            head_lateral: q[0],
            thrust_head: thrust[0],
            thrust_a: thrust[1],
            thrust_b: thrust[2],
            axial_drag: self.axial_drag,
            balance_residual: residual,
            sperm_numbers: [0.0, 0.0],
            shape_a: None,
            shape_b: None,
        })
    }
}

/// Solves `A q = f` scaled symmetrically, `(S A S) y = S f`, `q = S y`,
/// `S = |diag A|^(-1/2)` (deflections and slopes differ in scale by the
/// element length squared), with the normwise backward error of the scaled
/// solve, `|S A S y - S f| / (|S A S| |y| + |S f|)` in the max norm; `None`
/// if it is singular.
fn scaled_solve(a: &DMatrix<C>, f: &DVector<C>) -> Option<(DVector<C>, f64)> {
    let n = a.nrows();
    let scale = DVector::from_fn(n, |i, _| 1.0 / a[(i, i)].norm().sqrt());
    let scaled = DMatrix::from_fn(n, n, |i, j| a[(i, j)] * (scale[i] * scale[j]));
    let scale = scale.map(|v| C::new(v, 0.0));
    let rhs = f.component_mul(&scale);
    let y = scaled.clone().lu().solve(&rhs)?;
    let row_norm = scaled
        .row_iter()
        .map(|r| r.iter().map(|v| v.norm()).sum::<f64>())
        .fold(0.0, f64::max);
    let max = |v: &DVector<C>| v.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let residual = max(&(&scaled * &y - &rhs)) / (row_norm * max(&y) + max(&rhs));
    Some((y.component_mul(&scale), residual))
}

/// The coordinates of node `k` of the tail whose nodes 1.. start at
/// coordinate `first`: node 0 is the clamp, `Y = Y_h + theta x_j`,
/// `Y' = sigma theta`.
pub(super) fn node_map(k: usize, first: usize, joint: f64, sigma: f64) -> Map {
    if k == 0 {
        [vec![(0, 1.0), (1, joint)], vec![(1, sigma)]]
    } else {
        let i = first + 2 * (k - 1);
        [vec![(i, 1.0)], vec![(i + 1, 1.0)]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Robot;
    use crate::swim::steady::{SteadyModel, SteadyParams};

    #[test]
    fn the_elements_converge_to_the_exact_solution() {
        let swimmer = Robot::default().swimmer().unwrap();
        for beam in [BeamModel::EulerBernoulli, BeamModel::TimoshenkoRayleigh] {
            let exact = SteadyModel::new(
                &swimmer,
                SteadyParams {
                    beam,
                    ..SteadyParams::default()
                },
            )
            .unwrap();
            for frequency in [1.0, 5.0, 20.0] {
                let want = exact.solve(frequency).unwrap();
                let errors: Vec<f64> = [8, 16, 32]
                    .iter()
                    .map(|&n| {
                        let got = DiscreteModel::local(&swimmer, beam, n)
                            .unwrap()
                            .solve(frequency)
                            .unwrap();
                        let head =
                            (got.head_angle - want.head_angle).norm() / want.head_angle.norm();
                        let speed = (got.velocity - want.velocity).abs() / want.velocity.abs();
                        head.max(speed)
                    })
                    .collect();
                eprintln!("{beam} {frequency} Hz: errors at 8, 16, 32 elements {errors:?}");
                assert!(errors[2] < 2e-6, "{beam} {frequency} Hz: {errors:?}");
                if beam == BeamModel::EulerBernoulli {
                    let order = (errors[0] / errors[1]).log2();
                    assert!(order > 3.5, "{beam} {frequency} Hz: order {order}");
                }
            }
        }
    }

    fn nonlocal(swimmer: &Swimmer) -> DiscreteModel {
        let resolution = Resolution {
            elements: 6,
            segments: 12,
            head: HeadResolution::default(),
        };
        DiscreteModel::nonlocal(swimmer, BeamModel::EulerBernoulli, &resolution).unwrap()
    }

    #[test]
    fn nonlocal_identical_tails_do_not_swim() {
        let mut swimmer = Robot::default().swimmer().unwrap();
        let scale = nonlocal(&swimmer).solve(1.0).unwrap().velocity.abs();
        swimmer.tail_b = swimmer.tail_a;
        let model = nonlocal(&swimmer);
        for f in [1.0, 5.0, 20.0] {
            let s = model.solve(f).unwrap();
            assert!(
                s.velocity.abs() < 1e-5 * scale,
                "{f} Hz: {} of {scale}",
                s.velocity
            );
            let antisymmetry = (s.thrust_a + s.thrust_b).abs() / s.thrust_a.abs();
            assert!(antisymmetry < 1e-5, "{f} Hz: {antisymmetry}");
        }
    }

    #[test]
    fn nonlocal_stiff_tails_do_not_swim_and_the_magnet_only_scales() {
        // The scallop theorem: U ~ Sp^4 ~ 1 / E for nearly rigid tails,
        // so 100 times stiffer tails swim 100 times slower.
        let swimmer = Robot::default().swimmer().unwrap();
        let stiffened = |factor: f64| {
            let mut stiff = swimmer;
            for t in [&mut stiff.tail_a, &mut stiff.tail_b].into_iter().flatten() {
                t.youngs_modulus *= factor;
                t.shear_modulus *= factor;
            }
            nonlocal(&stiff).solve(2.0).unwrap().velocity * factor
        };
        let ratio = stiffened(1e4) / stiffened(1e2);
        assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
        // A stronger magnet changes the speed, never its sign.
        let mut strong = swimmer;
        strong.field *= 10.0;
        let (weak, strong) = (nonlocal(&swimmer), nonlocal(&strong));
        for f in [1.0, 3.0, 4.0, 5.0, 10.0] {
            let (a, b) = (
                weak.solve(f).unwrap().velocity,
                strong.solve(f).unwrap().velocity,
            );
            assert!(a * b > 0.0, "{f} Hz: {a} {b}");
        }
    }
}
