//! Studies built on the models: comparisons with the measurements, fit
//! reports, indentation sets, single time-domain runs, and their pictures.
//! (Sweeps, predictions, fits, Monte Carlo and designs live in their own
//! top-level modules for now: [`crate::sweep`], [`crate::predict`],
//! [`crate::fit`], [`crate::uncertainty`], [`crate::design`].)

pub mod compare;
pub mod fit_report;
pub mod indentation;
#[cfg(feature = "plot")]
pub mod pictures;
pub mod simulate;
