//! A multi-layer coil as a sum of circular loops.
//!
//! The winding fills the annular cross-section between `inner_radius` and
//! `outer_radius` over `length` along the axis; its `layers x
//! turns_per_layer` turns are placed at the centres of an even grid over that
//! cross-section (midpoint rule): layer `i` at radius
//! `r_i = r_in + (i + 1/2) (r_out - r_in) / layers`, turn `j` at
//! `z_j = -length/2 + (j + 1/2) length / turns_per_layer` from the coil's
//! centre. A single loop is a coil with equal radii, length 0 and one turn
//! in one layer. A positive current gives a moment along `axis`.

use super::current_loop::{CurrentLoop, MU0, WIRE_TOLERANCE, axial_radial};
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};

/// A coil, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Coil {
    /// A name for messages and files (`"A"`).
    pub name: String,
    /// Centre of the winding (m).
    pub center: Vector3<f64>,
    /// Axis (unit vector); positive current circulates counter-clockwise about it.
    pub axis: Vector3<f64>,
    /// Inner radius of the winding (m), > 0.
    pub inner_radius: f64,
    /// Outer radius of the winding (m), >= `inner_radius`.
    pub outer_radius: f64,
    /// Length of the winding along the axis (m), >= 0.
    pub length: f64,
    /// Number of layers, >= 1.
    pub layers: usize,
    /// Turns in each layer, >= 1.
    pub turns_per_layer: usize,
    /// Current in every turn (A).
    pub current: f64,
}

/// Largest number of turns accepted in one coil.
pub const MAX_TURNS: usize = 10_000_000;

impl Coil {
    /// Checks the coil; the error names the field (`coil A: inner_radius`).
    pub fn validate(&self) -> Result<()> {
        let name = |f: &str| format!("coil {}: {f}", self.name);
        if !self.center.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidInput {
                name: name("center"),
                message: "must be finite".into(),
            });
        }
        let n = self.axis.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(Error::invalid(name("axis length"), n, "a finite value > 0"));
        }
        crate::error::require_positive(&name("inner_radius"), self.inner_radius)?;
        if !(self.outer_radius.is_finite() && self.outer_radius >= self.inner_radius) {
            return Err(Error::invalid(
                name("outer_radius"),
                self.outer_radius,
                format!(">= inner_radius = {:e} m", self.inner_radius),
            ));
        }
        if !(self.length.is_finite() && self.length >= 0.0) {
            return Err(Error::invalid(
                name("length"),
                self.length,
                "a finite value >= 0",
            ));
        }
        let turns = self.layers.saturating_mul(self.turns_per_layer);
        if self.layers == 0 {
            return Err(Error::invalid(name("layers"), 0.0, "a whole number >= 1"));
        }
        if self.turns_per_layer == 0 {
            return Err(Error::invalid(
                name("turns_per_layer"),
                0.0,
                "a whole number >= 1",
            ));
        }
        if turns > MAX_TURNS {
            return Err(Error::invalid(
                name("layers x turns_per_layer"),
                turns as f64,
                format!("at most {MAX_TURNS}"),
            ));
        }
        if !self.current.is_finite() {
            return Err(Error::invalid(
                name("current"),
                self.current,
                "a finite value",
            ));
        }
        Ok(())
    }

    /// The coil's turns as loops (midpoint rule over the winding).
    pub fn loops(&self) -> Result<Vec<CurrentLoop>> {
        self.validate()?;
        let axis = self.axis.normalize();
        let dr = (self.outer_radius - self.inner_radius) / self.layers as f64;
        let dz = self.length / self.turns_per_layer as f64;
        let mut out = Vec::with_capacity(self.layers * self.turns_per_layer);
        for i in 0..self.layers {
            let r = self.inner_radius + (i as f64 + 0.5) * dr;
            for j in 0..self.turns_per_layer {
                let z = -self.length / 2.0 + (j as f64 + 0.5) * dz;
                out.push(CurrentLoop::new(
                    self.center + axis * z,
                    axis,
                    r,
                    self.current,
                )?);
            }
        }
        Ok(out)
    }
}

/// A set of coils with a common core gain, ready to evaluate: the field is
/// the sum over every loop, times `core_gain`. The loops of one coil share
/// its axis, so a point's distance from the axis and position along it are
/// computed once per coil.
#[derive(Debug, Clone)]
pub struct CoilSystem {
    coils: Vec<PreparedCoil>,
    core_gain: f64,
}

/// One coil's loops: shared centre and axis, (radius, offset along the
/// axis) per turn, and the current.
#[derive(Debug, Clone)]
struct PreparedCoil {
    center: Vector3<f64>,
    axis: Vector3<f64>,
    turns: Vec<(f64, f64)>,
    current: f64,
    loops: Vec<CurrentLoop>,
}

impl CoilSystem {
    /// The field (closed form, round-off accurate) and its gradient (the
    /// differentiated Biot-Savart quadrature to the relative accuracy
    /// `tolerance`, in `(0, 1e-3]`) at every point, in parallel.
    pub fn samples(
        &self,
        points: &[Vector3<f64>],
        tolerance: f64,
    ) -> Result<Vec<super::FieldSample>> {
        use rayon::prelude::*;
        crate::error::require_within("tolerance", tolerance, 0.0, 1e-3, "(0, 1e-3]")?;
        points
            .par_iter()
            .map(|p| {
                let field = self.field(p)?;
                let (_, gradient) = self.field_and_gradient(p, tolerance)?;
                Ok(super::FieldSample { field, gradient })
            })
            .collect()
    }

    /// The system of `coils` with field multiplied by `core_gain` (> 0; 1
    /// for air cores; the paper's `mu0` is "the permeability of the iron
    /// core", and its 5 T/m gradient needs a gain of about 3).
    pub fn new(coils: &[Coil], core_gain: f64) -> Result<Self> {
        crate::error::require_positive("core_gain", core_gain)?;
        let mut prepared = Vec::new();
        for c in coils {
            let loops = c.loops()?;
            let axis = c.axis.normalize();
            let turns = loops
                .iter()
                .map(|l| (l.radius, (l.center - c.center).dot(&axis)))
                .collect();
            prepared.push(PreparedCoil {
                center: c.center,
                axis,
                turns,
                current: c.current,
                loops,
            });
        }
        Ok(CoilSystem {
            coils: prepared,
            core_gain,
        })
    }

    /// Every loop of the system.
    pub fn loops(&self) -> impl Iterator<Item = &CurrentLoop> {
        self.coils.iter().flat_map(|c| c.loops.iter())
    }

    /// Number of loops.
    pub fn loop_count(&self) -> usize {
        self.coils.iter().map(|c| c.loops.len()).sum()
    }

    /// The field (T) at `p` (m), closed form, summed over the loops.
    pub fn field(&self, p: &Vector3<f64>) -> Result<Vector3<f64>> {
        if !p.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidInput {
                name: "field point".into(),
                message: format!("must be finite, got {p:?}"),
            });
        }
        let mut b = Vector3::zeros();
        for c in &self.coils {
            let d = p - c.center;
            let z0 = d.dot(&c.axis);
            let radial = d - c.axis * z0;
            let rho = radial.norm();
            let (mut bz, mut brho) = (0.0, 0.0);
            for (&(a, offset), l) in c.turns.iter().zip(&c.loops) {
                let z = z0 - offset;
                let alpha2 = (a - rho).powi(2) + z * z;
                if alpha2.sqrt() <= WIRE_TOLERANCE * a {
                    // Let the loop itself say where and why.
                    l.field(p)?;
                }
                let beta2 = (a + rho).powi(2) + z * z;
                let (z_part, r_part) = axial_radial(a, rho, z, alpha2, beta2);
                bz += z_part;
                brho += r_part;
            }
            let e_rho = if rho > 0.0 {
                radial / rho
            } else {
                Vector3::zeros()
            };
            b += (c.axis * bz + e_rho * brho) * (MU0 * c.current / std::f64::consts::PI);
        }
        Ok(b * self.core_gain)
    }

    /// The field (T) at `p` by Biot-Savart quadrature of every loop to
    /// relative accuracy `rel_tol`.
    pub fn field_quadrature(&self, p: &Vector3<f64>, rel_tol: f64) -> Result<Vector3<f64>> {
        let mut b = Vector3::zeros();
        for l in self.loops() {
            b += l.field_quadrature(p, rel_tol)?.0;
        }
        Ok(b * self.core_gain)
    }

    /// The field (T) and its gradient `dB_i/dx_j` (T/m) at `p`, by quadrature.
    pub fn field_and_gradient(
        &self,
        p: &Vector3<f64>,
        rel_tol: f64,
    ) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        let (mut b, mut g) = (Vector3::zeros(), Matrix3::zeros());
        for l in self.loops() {
            let (bl, gl) = l.field_and_gradient(p, rel_tol)?;
            b += bl;
            g += gl;
        }
        Ok((b * self.core_gain, g * self.core_gain))
    }
}
