//! Nonlocal hydrodynamics: every body's flow acting on every other and on
//! itself, unbounded or above a plane wall
//! ([docs/model.md section 2, nonlocal hydrodynamics](crate::model_doc#nonlocal-hydrodynamics)).
//!
//! - [`kernel`]: the Stokeslet, the regularized Stokeslet and their images
//!   at a no-slip wall (Blake 1971; Cortez, Fauci & Medovikov 2005; Ainley
//!   et al. 2008).
//! - [`segment`]: a straight segment of regularized Stokeslets (Cortez 2018).
//! - [`slender`]: nonlocal slender-body theory of a filament on itself
//!   (Keller & Rubinow 1976; Johnson 1980; Tornberg & Shelley 2004).
//! - [`geometry`]: the bodies (filaments and spheroids by their points,
//!   tangents and radii) and their discretisation.
//! - [`mobility`]: the dense mobility problem and rigid-body resistances.

pub mod geometry;
pub mod kernel;
pub mod mobility;
pub mod segment;
pub mod slender;

/// Segments per tail of the nonlocal models and resistances by default:
/// there the default robot's reversal frequency is within `1e-3` of its
/// converged value (6.4e-4 of 128 segments' at 48; docs/verification.md).
pub const DEFAULT_SEGMENTS: usize = 48;

pub use geometry::{Body, Filament, Geometry, HeadResolution, Spheroid};
pub use mobility::{Fluid, Mobility};
