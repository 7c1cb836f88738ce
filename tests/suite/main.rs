//! The integration tests, one test binary: each module is the test file
//! of one capability (compiled and linked once, not once per file); the
//! helpers they share are in `common`. The cancellation tests stay a
//! binary of their own (`tests/cancel.rs`): a cancellation is requested
//! process-wide, and would stop the tests running beside them here.

mod common;

mod chart;
mod cli;
mod cli_calibrate;
mod cli_conveniences;
mod coil_models;
mod design;
mod discriminate;
mod domains;
mod experiments;
mod fit;
mod golden;
mod hardening;
mod hydro_properties;
mod indent;
mod magnet;
mod nonlocal;
mod pictures;
mod plot;
mod run_library;
mod serve;
mod shard;
mod steady_physics;
mod steady_properties;
mod sweep;
mod time_domain;
mod uncertainty;
mod wall;
