//! Pictures of sweeps.
