//! Swimming models: the whole robot, force- and torque-free.
//!
//! - [`steady`]: the steady-periodic (frequency-domain) model, linear in the
//!   beat amplitude, mean velocity at second order ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model)).
//! - [`discrete`]: the same model on finite-element tails, for hydrodynamics
//!   that is not a local drag.
//! - [`time_domain`]: the time-domain model, geometrically nonlinear and
//!   overdamped ([docs/model.md section 5](crate::model_doc#5-the-time-domain-model)).

pub mod discrete;
mod interaction;
pub mod steady;
pub mod time_domain;

pub use steady::{SteadyModel, SteadyParams, SteadySolution, TailResponse};
