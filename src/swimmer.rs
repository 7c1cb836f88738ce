//! The robot as the physics sees it: SI units, any two tails.
//!
//! [`crate::Robot`] is the user's description (micrometres, a short tail and
//! a length ratio); [`Swimmer`] is what the models consume. A swimmer may have
//! tails of any lengths and radii on either side, or only one tail, which the
//! tests use for the single-tail and swapped-tail checks.
//!
//! Frames ([docs/model.md section 1](crate::model_doc#1-frames-and-signs)): body x along the axis, y in the beat plane,
//! origin at the head centre. Tail A is clamped at `x = +a_h` and points
//! along +x; tail B is clamped at `x = -a_h` and points along -x.

use crate::error::{Result, require_positive};
use crate::hydro::{RftCoefficients, SpheroidResistance, wall};

/// The rigid magnetic head: a prolate spheroid with its moment along +x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Head {
    /// Semi-axis along the body axis `a_h` (m).
    pub semi_major: f64,
    /// Semi-axis across the body axis `b_h` (m), `b_h <= a_h`.
    pub semi_minor: f64,
    /// Permanent magnetic moment `m` along +x (A m^2).
    pub magnetic_moment: f64,
}

/// One elastic tail: a solid circular cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tail {
    /// Length `l` (m).
    pub length: f64,
    /// Radius `a_t` (m).
    pub radius: f64,
    /// Young's modulus `E` (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus `G` (Pa); `E / (2 (1 + nu))` for an isotropic tail.
    pub shear_modulus: f64,
    /// Timoshenko shear coefficient `kappa`; `6 (1 + nu) / (7 + 6 nu)` for a
    /// solid circular section.
    pub shear_coefficient: f64,
    /// Density `rho_t` (kg/m^3).
    pub density: f64,
}

impl Tail {
    /// An isotropic tail with Poisson ratio `nu`: `G = E / (2 (1 + nu))` and
    /// the circular-section shear coefficient `kappa = 6 (1 + nu) / (7 + 6 nu)`
    /// (Cowper 1966; [docs/model.md section 1](crate::model_doc#1-frames-and-signs)).
    pub fn isotropic(length: f64, radius: f64, youngs_modulus: f64, nu: f64, density: f64) -> Tail {
        Tail {
            length,
            radius,
            youngs_modulus,
            shear_modulus: youngs_modulus / (2.0 * (1.0 + nu)),
            shear_coefficient: 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu),
            density,
        }
    }

    /// Cross-section area `A = pi a_t^2` (m^2).
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }

    /// Second moment of area `I = pi a_t^4 / 4` (m^4).
    pub fn second_moment(&self) -> f64 {
        std::f64::consts::PI * self.radius.powi(4) / 4.0
    }

    /// Bending stiffness `E I` (N m^2).
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * self.second_moment()
    }

    /// Sperm number `Sp = l (zeta_n w / (E I))^(1/4)` at angular frequency
    /// `omega` (rad/s) in a fluid of the given normal drag coefficient.
    pub fn sperm_number(&self, zeta_n: f64, omega: f64) -> f64 {
        self.length * (zeta_n * omega / self.bending_stiffness()).powf(0.25)
    }

    pub(crate) fn check(&self, name: &str) -> Result<()> {
        require_positive(&format!("{name}.length"), self.length)?;
        require_positive(&format!("{name}.radius"), self.radius)?;
        require_positive(&format!("{name}.youngs_modulus"), self.youngs_modulus)?;
        require_positive(&format!("{name}.shear_modulus"), self.shear_modulus)?;
        require_positive(&format!("{name}.shear_coefficient"), self.shear_coefficient)?;
        require_positive(&format!("{name}.density"), self.density)?;
        crate::hydro::rft::check_slender(&format!("{name}.length"), self.length, self.radius)
    }
}

/// The whole robot in SI units: head, up to two tails, fluid and drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swimmer {
    /// The head.
    pub head: Head,
    /// Tail A, clamped at `x = +a_h`, pointing along +x (the short tail of a
    /// [`crate::Robot`]); `None` for a robot without it.
    pub tail_a: Option<Tail>,
    /// Tail B, clamped at `x = -a_h`, pointing along -x (the long tail).
    pub tail_b: Option<Tail>,
    /// Dynamic viscosity of the fluid `mu` (Pa s).
    pub viscosity: f64,
    /// Distance `h` from the robot's axis to a plane wall parallel to the
    /// beat plane (m); `None` in unbounded fluid ([`crate::hydro::wall`]).
    pub wall_distance: Option<f64>,
    /// Field magnitude `B0` (T).
    pub field: f64,
    /// Amplitude of the field's swing about the heading (rad): in the body
    /// frame the field angle is `swing cos(2 pi f t)`.
    pub swing: f64,
}

impl Swimmer {
    /// What the nonlocal hydrodynamics sees of the straight robot
    /// ([`crate::hydro::nonlocal`]): the head centred on the axis at the
    /// wall distance (or the origin), along x, and each tail as `segments`
    /// equal pieces from its joint (A along +x, B along -x).
    pub fn nonlocal_geometry(&self, segments: usize) -> crate::hydro::nonlocal::Geometry {
        use crate::hydro::nonlocal::{Body, Filament, Spheroid};
        use nalgebra::Vector3;
        let center = Vector3::new(0.0, 0.0, self.wall_distance.unwrap_or(0.0));
        let mut bodies = vec![Body::Spheroid(Spheroid {
            center,
            axis: Vector3::x(),
            semi_major: self.head.semi_major,
            semi_minor: self.head.semi_minor,
        })];
        for (tail, sign) in [(self.tail_a, 1.0), (self.tail_b, -1.0)] {
            if let Some(t) = tail {
                let points = (0..=segments)
                    .map(|k| {
                        let x = self.head.semi_major + t.length * k as f64 / segments as f64;
                        center + Vector3::x() * (sign * x)
                    })
                    .collect();
                bodies.push(Body::Filament(Filament {
                    points,
                    radius: t.radius,
                }));
            }
        }
        crate::hydro::nonlocal::Geometry { bodies }
    }

    /// The same robot mirrored through `x = 0`: tails A and B swapped.
    pub fn mirrored(&self) -> Swimmer {
        Swimmer {
            tail_a: self.tail_b,
            tail_b: self.tail_a,
            ..*self
        }
    }

    /// The head's resistances in the swimmer's fluid: the unbounded
    /// spheroid's ([`SpheroidResistance::new`], Chwang & Wu 1975), or near
    /// the wall if the swimmer has one ([`wall::head_resistances`]).
    pub fn head_resistances(&self) -> Result<SpheroidResistance> {
        let h = &self.head;
        let free = SpheroidResistance::new(h.semi_major, h.semi_minor, self.viscosity)?;
        match self.wall_distance {
            None => Ok(free),
            Some(d) => wall::head_resistances(&free, self.viscosity, d),
        }
    }

    /// The drag coefficients of `tail` in the swimmer's fluid: paper Eq. 3
    /// ([`RftCoefficients::new`]), or near the wall if the swimmer has one
    /// ([`wall::tail_coefficients`]).
    pub fn tail_coefficients(&self, tail: &Tail) -> Result<RftCoefficients> {
        match self.wall_distance {
            None => RftCoefficients::new(tail.length, tail.radius, self.viscosity),
            Some(d) => wall::tail_coefficients(tail.length, tail.radius, self.viscosity, d),
        }
    }

    /// Checks every parameter (finite, positive, slender tails, prolate head).
    pub fn check(&self) -> Result<()> {
        require_positive("head.semi_major", self.head.semi_major)?;
        require_positive("head.semi_minor", self.head.semi_minor)?;
        if self.head.semi_minor > self.head.semi_major {
            return Err(crate::Error::invalid(
                "head.semi_minor",
                self.head.semi_minor,
                format!(
                    "<= head.semi_major = {} (a prolate head)",
                    self.head.semi_major
                ),
            ));
        }
        require_positive("head.magnetic_moment", self.head.magnetic_moment)?;
        if let Some(t) = &self.tail_a {
            t.check("tail_a")?;
        }
        if let Some(t) = &self.tail_b {
            t.check("tail_b")?;
        }
        require_positive("viscosity", self.viscosity)?;
        if let Some(h) = self.wall_distance {
            require_positive("wall_distance", h)?;
        }
        require_positive("field", self.field)?;
        if !(self.swing.is_finite() && self.swing >= 0.0) {
            return Err(crate::Error::invalid(
                "swing",
                self.swing,
                "a finite value >= 0",
            ));
        }
        Ok(())
    }
}
