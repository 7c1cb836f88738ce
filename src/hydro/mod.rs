//! Hydrodynamics at zero Reynolds number.
//!
//! - [`rft`]: resistive-force-theory drag coefficients of a slender tail
//!   (paper Eq. 3).
//! - [`spheroid`]: Stokes resistances of the prolate-spheroidal head
//!   (Chwang & Wu 1975; Kim & Karrila 1991).
//! - [`wall`]: both near a plane wall ([docs/model.md section 2, near a plane wall](crate::model_doc#near-a-plane-wall));
//!   [`crate::Swimmer::head_resistances`] and
//!   [`crate::Swimmer::tail_coefficients`] give a swimmer's coefficients in
//!   its fluid.
//! - [`nonlocal`]: slender-body theory, fundamental solutions and Blake's
//!   images: every body's flow acting on every other ([`Hydrodynamics`]
//!   chooses).
//! - [`resistance`]: the 6x6 resistance matrices of the head, of a tail of any
//!   centreline shape, and of the whole robot (paper Eqs. 8-10).
//!
//! Sign convention of every resistance: the fluid exerts the force and torque
//! `-Z (V, Omega)` on a body moving with velocity `V` and angular velocity
//! `Omega`, so `Z` is symmetric positive (semi-)definite.
//!
//! Every function here takes the numbers it needs (lengths, radii, a
//! viscosity, a wall distance), never a robot: the robot's types build on
//! these, not the other way round.

pub mod choice;
pub mod nonlocal;
pub mod resistance;
pub mod rft;
pub mod spheroid;
pub mod wall;

pub use choice::Hydrodynamics;
pub use resistance::{
    head_resistance, planar_block, robot_resistance, skew, straight_robot_resistance,
    straight_tail_resistance, tail_resistance,
};
pub use rft::RftCoefficients;
pub use spheroid::SpheroidResistance;
