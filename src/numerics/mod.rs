//! Numerical tools without physics: root finding, time integration, least
//! squares and random streams.

pub mod lm;
pub mod ode;
pub mod random;
pub mod roots;
