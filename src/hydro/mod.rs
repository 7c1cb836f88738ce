//! Hydrodynamics at zero Reynolds number.
//!
//! - [`rft`]: resistive-force-theory drag coefficients of a slender tail
//!   (paper Eq. 3).
//! - [`spheroid`]: Stokes resistances of the prolate-spheroidal head
//!   (Chwang & Wu 1975; Kim & Karrila 1991).
//! - [`wall`]: both near a plane wall ([docs/model.md section 2, near a plane wall](crate::model_doc#near-a-plane-wall));
//!   [`head_of`] and [`tail_of`] give a swimmer's coefficients in its fluid.
//! - [`resistance`]: the 6x6 resistance matrices of the head, of a tail of any
//!   centreline shape, and of the whole robot (paper Eqs. 8-10).
//!
//! Sign convention of every resistance: the fluid exerts the force and torque
//! `-Z (V, Omega)` on a body moving with velocity `V` and angular velocity
//! `Omega`, so `Z` is symmetric positive (semi-)definite.

pub mod resistance;
pub mod rft;
pub mod spheroid;
pub mod wall;

pub use resistance::{
    head_resistance, planar_block, robot_resistance, skew, straight_tail_resistance,
    tail_resistance,
};
pub use rft::RftCoefficients;
pub use spheroid::SpheroidResistance;

/// The head's resistances in `swimmer`'s fluid: the unbounded spheroid's
/// ([`SpheroidResistance::new`]), or near the wall if the swimmer has one
/// ([`wall::head_resistances`]).
pub fn head_of(swimmer: &crate::Swimmer) -> crate::Result<SpheroidResistance> {
    let h = &swimmer.head;
    let free = SpheroidResistance::new(h.semi_major, h.semi_minor, swimmer.viscosity)?;
    match swimmer.wall_distance {
        None => Ok(free),
        Some(d) => wall::head_resistances(&free, swimmer.viscosity, d),
    }
}

/// The coefficients of `tail` in `swimmer`'s fluid: paper Eq. 3
/// ([`RftCoefficients::new`]), or near the wall if the swimmer has one
/// ([`wall::tail_coefficients`]).
pub fn tail_of(
    swimmer: &crate::Swimmer,
    tail: &crate::swimmer::Tail,
) -> crate::Result<RftCoefficients> {
    match swimmer.wall_distance {
        None => RftCoefficients::new(tail.length, tail.radius, swimmer.viscosity),
        Some(d) => wall::tail_coefficients(tail.length, tail.radius, swimmer.viscosity, d),
    }
}
