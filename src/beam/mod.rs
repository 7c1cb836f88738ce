//! The elastic tails.
//!
//! - [`harmonic`]: the frequency-domain (first-harmonic) Timoshenko-Rayleigh
//!   beam of the steady-periodic model, solved exactly with a bounded
//!   exponential basis ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model); paper Eqs. 1, 6, 7), and, for
//!   short or stiff tails (sperm numbers below about 1), with a
//!   Taylor-series fundamental solution (`series`).

pub mod elastica;
pub mod fem;
pub mod harmonic;
mod series;

pub use harmonic::{BeamSolution, End, HarmonicBeam, JointResponse, Section};

use crate::error::Error;
use std::fmt;
use std::str::FromStr;

/// Which beam theory the tails obey.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamModel {
    /// Shear deformation (`kappa G A`), rotary inertia (`rho_t I`) and mass
    /// (`rho_t A`) per length: paper Eq. 1 with the Eq. 6 corrections.
    #[default]
    TimoshenkoRayleigh,
    /// The classical limit `kappa G A -> inf`, `rho_t -> 0`.
    EulerBernoulli,
}

impl BeamModel {
    /// The spelling used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            BeamModel::TimoshenkoRayleigh => "timoshenko-rayleigh",
            BeamModel::EulerBernoulli => "euler-bernoulli",
        }
    }
}

impl fmt::Display for BeamModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for BeamModel {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "timoshenko-rayleigh" => Ok(BeamModel::TimoshenkoRayleigh),
            "euler-bernoulli" => Ok(BeamModel::EulerBernoulli),
            _ => Err(Error::InvalidInput {
                name: "beam".into(),
                message: format!(
                    "unknown beam model '{s}': expected timoshenko-rayleigh or euler-bernoulli"
                ),
            }),
        }
    }
}
