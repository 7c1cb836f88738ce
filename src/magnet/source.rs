//! What the swimmers see: the field and its gradient at a point and time,
//! and the magnetic torque and force on the head (MODEL.md section 3).

use super::driver::{DriveSignal, FourCoilDriver};
use crate::error::Result;
use nalgebra::{Matrix3, Vector3};

/// The field `B` (T) and its gradient `G[(i, j)] = dB_i / dx_j` (T/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSample {
    /// The field (T).
    pub field: Vector3<f64>,
    /// Its gradient (T/m).
    pub gradient: Matrix3<f64>,
}

/// A magnetic field in the lab frame, as a function of position and time.
pub trait FieldSource: Send + Sync {
    /// The field and its gradient at `p` (m) and time `t` (s).
    fn sample(&self, p: &Vector3<f64>, t: f64) -> Result<FieldSample>;
}

/// The ideal drive (MODEL.md section 3, the default): a uniform field of
/// constant magnitude `B0 (sin phi, cos phi, 0)`, no gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealField {
    /// Magnitude `B0` (T). The paper's is 18 mT.
    pub magnitude: f64,
    /// The direction's swing about the heading.
    pub signal: DriveSignal,
}

impl FieldSource for IdealField {
    fn sample(&self, _p: &Vector3<f64>, t: f64) -> Result<FieldSample> {
        let (s, c) = self.signal.angle(t).sin_cos();
        Ok(FieldSample {
            field: Vector3::new(s, c, 0.0) * self.magnitude,
            gradient: Matrix3::zeros(),
        })
    }
}

/// The four-coil electromagnet driven by the currents of paper Eqs. 11-12.
#[derive(Debug, Clone)]
pub struct CoilField {
    /// The coils.
    pub driver: FourCoilDriver,
    /// The drive signal.
    pub signal: DriveSignal,
    /// Peak current `I_max` (A). The paper's is 1 A.
    pub i_max: f64,
    /// Relative accuracy of the gradient quadrature. Default choice: 1e-10.
    pub rel_tol: f64,
}

impl FieldSource for CoilField {
    fn sample(&self, p: &Vector3<f64>, t: f64) -> Result<FieldSample> {
        let currents = FourCoilDriver::currents(&self.signal, self.i_max, t);
        let (field, gradient) = self.driver.field_and_gradient(p, currents, self.rel_tol)?;
        Ok(FieldSample { field, gradient })
    }
}

/// Torque `m x B` (N m) on a moment `m` (A m^2) in a field `B` (T).
pub fn magnetic_torque(moment: &Vector3<f64>, field: &Vector3<f64>) -> Vector3<f64> {
    moment.cross(field)
}

/// Force `(m . grad) B` (N), `F_i = sum_j m_j dB_i/dx_j`, on a moment `m`
/// in a field of gradient `G` (T/m). Where the field is curl-free (off the
/// wires) this equals `grad (m . B)`.
pub fn magnetic_force(moment: &Vector3<f64>, gradient: &Matrix3<f64>) -> Vector3<f64> {
    gradient * moment
}
