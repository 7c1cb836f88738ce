//! Hydrodynamics at zero Reynolds number.
//!
//! - [`rft`]: resistive-force-theory drag coefficients of a slender tail
//!   (paper Eq. 3).
//! - [`spheroid`]: Stokes resistances of the prolate-spheroidal head
//!   (Chwang & Wu 1975; Kim & Karrila 1991).
//! - [`resistance`]: the 6x6 resistance matrices of the head, of a tail of any
//!   centreline shape, and of the whole robot (paper Eqs. 8-10).
//!
//! Sign convention of every resistance: the fluid exerts the force and torque
//! `-Z (V, Omega)` on a body moving with velocity `V` and angular velocity
//! `Omega`, so `Z` is symmetric positive (semi-)definite.

pub mod resistance;
pub mod rft;
pub mod spheroid;

pub use resistance::{
    head_resistance, planar_block, robot_resistance, skew, straight_tail_resistance,
    tail_resistance,
};
pub use rft::RftCoefficients;
pub use spheroid::SpheroidResistance;
