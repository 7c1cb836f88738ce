//! Swimming models: the whole robot, force- and torque-free.
//!
//! - [`steady`]: the steady-periodic (frequency-domain) model, linear in the
//!   beat amplitude, mean velocity at second order (MODEL.md section 4).
//! - [`transient`]: the time-domain model, geometrically nonlinear and
//!   overdamped (MODEL.md section 5).

pub mod steady;
pub mod transient;

pub use steady::{SteadyModel, SteadyParams, SteadySolution};
