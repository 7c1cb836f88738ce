//! Studies built on the models: sweeps and reversal searches, predictions
//! for one robot, calibration, Monte Carlo uncertainty, inverse design,
//! comparisons with the measurements, indentation sets, single time-domain
//! runs, and their reports and pictures.

pub mod compare;
pub mod design;
pub mod discriminate;
pub mod field;
pub mod fit;
#[cfg(feature = "plot")]
pub mod hydro_map;
pub mod indentation;
#[cfg(feature = "plot")]
pub mod pictures;
pub mod predict;
pub mod produced_by;
pub mod resistance;
pub mod simulate;
pub mod sweep;
pub mod uncertainty;
