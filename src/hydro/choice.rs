//! Which hydrodynamics a model or a resistance uses: local resistive-force
//! theory or the nonlocal interaction of every body
//! ([docs/model.md section 2](crate::model_doc#2-hydrodynamics)).

use crate::error::Error;
use std::fmt;
use std::str::FromStr;

/// The hydrodynamics of the tails and the head.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Hydrodynamics {
    /// Resistive-force theory for each tail (paper Eq. 3) and the isolated
    /// spheroid for the head; near a wall, the blended coefficients.
    #[default]
    Rft,
    /// Slender-body theory for the tails and fundamental solutions for the
    /// head, every body acting on every other, with Blake's images at a
    /// wall ([`super::nonlocal`]).
    Nonlocal,
}

impl Hydrodynamics {
    /// The spelling used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Hydrodynamics::Rft => "rft",
            Hydrodynamics::Nonlocal => "nonlocal",
        }
    }
}

impl fmt::Display for Hydrodynamics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Hydrodynamics {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "rft" => Ok(Hydrodynamics::Rft),
            "nonlocal" => Ok(Hydrodynamics::Nonlocal),
            _ => Err(Error::input(
                "hydro",
                format!("unknown hydrodynamics '{s}': expected rft or nonlocal"),
            )),
        }
    }
}
