//! Numerical tools without physics: root finding, time integration, least
//! squares and random streams.

pub mod lm;
pub mod lu;
pub mod ode;
pub mod random;
pub mod roots;
pub mod rosenbrock;
pub mod stats;
