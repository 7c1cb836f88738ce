//! What the swimmers see: the field and its gradient at a point and time,
//! and the magnetic torque and force on the head ([docs/model.md section 3](crate::model_doc#3-magnetic-actuation)).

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

/// The ideal drive ([docs/model.md section 3](crate::model_doc#3-magnetic-actuation), the default): a uniform field of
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

/// The four-coil electromagnet driven by the currents of paper Eqs. 11-12:
/// the coils' field and gradient themselves, closed form, at every point
/// and time (in the driver's winding model).
#[derive(Debug, Clone)]
pub struct CoilField {
    driver: FourCoilDriver,
    drive: DriveAngle,
    i_max: f64,
}

impl CoilField {
    /// `driver` with the field direction `drive` and peak current `i_max` (A).
    pub fn new(driver: FourCoilDriver, drive: DriveAngle, i_max: f64) -> Result<Self> {
        if let DriveAngle::Signal(s) = &drive {
            s.validate()?;
        }
        if !i_max.is_finite() {
            return Err(crate::Error::invalid("imax_a", i_max, "a finite value"));
        }
        Ok(CoilField {
            driver,
            drive,
            i_max,
        })
    }
}

impl FieldSource for CoilField {
    fn sample(&self, p: &Vector3<f64>, t: f64) -> Result<FieldSample> {
        let currents = FourCoilDriver::currents_at(self.drive.angle(t), self.i_max);
        let (field, gradient) = self.driver.field_and_gradient(p, currents)?;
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

/// What sets the field direction `phi(t)` of a coil drive: a steady signal
/// or a schedule.
#[derive(Debug, Clone, PartialEq)]
pub enum DriveAngle {
    /// `Omega_z + swing cos(2 pi f t)`.
    Signal(DriveSignal),
    /// A piecewise schedule with its swing.
    Schedule(super::schedule::DriveSchedule, f64),
}

impl DriveAngle {
    /// `phi(t)` (rad from +y).
    pub fn angle(&self, t: f64) -> f64 {
        match self {
            DriveAngle::Signal(s) => s.angle(t),
            DriveAngle::Schedule(s, swing) => s.angle(*swing, t),
        }
    }
}

/// One coil's expansion at unit current: field (T/A), gradient (T/m/A), and
/// the gradient's derivatives along x, y, z (T/m^2/A).
type TaylorTerms = (Vector3<f64>, Matrix3<f64>, [Matrix3<f64>; 3]);

/// The four-coil electromagnet near the centre of its workspace, by a
/// second-order Taylor expansion of each coil's field at unit current:
///
/// `B(p) = sum_c I_c(t) (B_c + G_c p + (1/2) H_c[p, p])`,
/// `grad B(p) = sum_c I_c(t) (G_c + H_c[p])`,
///
/// with `B_c` and `G_c` from the closed form and `H_c` from central
/// differences of `G_c` (step 0.1 mm). It costs a few hundred
/// floating-point operations per evaluation, against about 0.5 ms for the
/// exact sum over 12,800 turns ([`CoilField`]). The neglected third-order
/// term is about `(|p| / d)^3` relative, `d` ~ 12 mm the distance to the
/// windings: 1e-5 at 0.25 mm. Points farther than `radius` from the centre
/// are refused.
#[derive(Debug, Clone)]
pub struct CoilTaylorField {
    /// Per coil A, B, C, D.
    terms: [TaylorTerms; 4],
    /// The field direction's angle over time.
    drive: DriveAngle,
    /// Peak current `I_max` (A).
    pub i_max: f64,
    /// Largest distance from the centre served (m).
    pub radius: f64,
}

impl CoilTaylorField {
    /// The expansion of `driver` about the origin, driven by `signal`;
    /// `radius` (m) bounds its use.
    pub fn new(
        driver: &FourCoilDriver,
        signal: DriveSignal,
        i_max: f64,
        radius: f64,
    ) -> Result<Self> {
        signal.validate()?;
        Self::with_drive(driver, DriveAngle::Signal(signal), i_max, radius)
    }

    /// The expansion of `driver` about the origin, driven by `drive`.
    pub fn with_drive(
        driver: &FourCoilDriver,
        drive: DriveAngle,
        i_max: f64,
        radius: f64,
    ) -> Result<Self> {
        crate::error::require_positive("radius", radius)?;
        if !i_max.is_finite() {
            return Err(crate::Error::invalid("imax_a", i_max, "a finite value"));
        }
        let h = 1e-4;
        let mut terms = [(Vector3::zeros(), Matrix3::zeros(), [Matrix3::zeros(); 3]); 4];
        for (c, term) in terms.iter_mut().enumerate() {
            let mut currents = [0.0; 4];
            currents[c] = 1.0;
            let b = driver.field(&Vector3::zeros(), currents)?;
            let (_, g) = driver.field_and_gradient(&Vector3::zeros(), currents)?;
            let mut hs = [Matrix3::zeros(); 3];
            for (k, hk) in hs.iter_mut().enumerate() {
                let mut e = Vector3::zeros();
                e[k] = h;
                let (_, gp) = driver.field_and_gradient(&e, currents)?;
                let (_, gm) = driver.field_and_gradient(&(-e), currents)?;
                *hk = (gp - gm) / (2.0 * h);
            }
            *term = (b, g, hs);
        }
        Ok(CoilTaylorField {
            terms,
            drive,
            i_max,
            radius,
        })
    }
}

impl FieldSource for CoilTaylorField {
    fn sample(&self, p: &Vector3<f64>, t: f64) -> Result<FieldSample> {
        let r = p.norm();
        if r.is_nan() || r > self.radius {
            return Err(crate::Error::invalid(
                "distance from the workspace centre (m)",
                r,
                format!(
                    "at most {:e} m, where the coil field's expansion holds",
                    self.radius
                ),
            ));
        }
        let currents = FourCoilDriver::currents_at(self.drive.angle(t), self.i_max);
        let (mut field, mut gradient) = (Vector3::zeros(), Matrix3::zeros());
        for ((b, g, hs), i) in self.terms.iter().zip(currents) {
            let hp = hs[0] * p.x + hs[1] * p.y + hs[2] * p.z;
            field += (b + g * p + hp * p * 0.5) * i;
            gradient += (g + hp) * i;
        }
        Ok(FieldSample { field, gradient })
    }
}
