//! The valid ranges of the inputs: a range type, [`Domain`], and the
//! table of the robot file's fields and of the drive frequency (one table;
//! docs/model.md section 1 and the guide list the same).

use crate::error::{Error, Result};

/// The valid range of one input, in the units of its name: where the
/// models' numerics have been checked to hold (the corners of these ranges
/// are tested together, `tests/suite/domains.rs`), and wide enough for any robot
/// of the paper's kind, from micrometre to centimetre scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Lower end.
    pub lo: f64,
    /// Upper end (included).
    pub hi: f64,
    /// True when `lo` itself is excluded (`(0, pi/2]`).
    pub open_below: bool,
    /// The range as users read it, `"[1e-3, 1e4]"`.
    pub text: &'static str,
}

impl Domain {
    pub(crate) const fn closed(lo: f64, hi: f64, text: &'static str) -> Domain {
        Domain {
            lo,
            hi,
            open_below: false,
            text,
        }
    }

    /// True if `value` is finite and in the range.
    pub fn contains(&self, value: f64) -> bool {
        let above = if self.open_below {
            value > self.lo
        } else {
            value >= self.lo
        };
        value.is_finite() && above && value <= self.hi
    }

    /// Checks `value`; the error names `name`, the value and the range.
    pub fn check(&self, name: &str, value: f64) -> Result<()> {
        if self.contains(value) {
            Ok(())
        } else {
            Err(Error::invalid(
                name,
                value,
                format!("a value in {}", self.text),
            ))
        }
    }
}

/// `head.major_diameter_um` and `head.minor_diameter_um` (um).
pub const HEAD_DIAMETER_UM: Domain = Domain::closed(0.1, 1e4, "[0.1, 1e4]");
/// `head.magnetic_moment_a_m2` (A m^2).
pub const MAGNETIC_MOMENT_A_M2: Domain = Domain::closed(1e-18, 1e-3, "[1e-18, 1e-3]");
/// `tails.short_length_um` (um).
pub const TAIL_LENGTH_UM: Domain = Domain::closed(1.0, 1e4, "[1, 1e4]");
/// `tails.ratio`.
pub const RATIO: Domain = Domain::closed(1.0, 100.0, "[1, 100]");
/// `tails.radius_um` and `tails.long_radius_um` (um).
pub const TAIL_RADIUS_UM: Domain = Domain::closed(1e-3, 1e3, "[1e-3, 1e3]");
/// `tails.youngs_modulus_pa` (Pa).
pub const YOUNGS_MODULUS_PA: Domain = Domain::closed(1.0, 1e12, "[1, 1e12]");
/// `tails.poisson_ratio`.
pub const POISSON_RATIO: Domain = Domain {
    lo: -1.0,
    hi: 0.5,
    open_below: true,
    text: "(-1, 0.5]",
};
/// `tails.density_kg_m3` and `fluid.density_kg_m3` (kg/m^3).
pub const DENSITY_KG_M3: Domain = Domain::closed(1e-3, 1e5, "[1e-3, 1e5]");
/// `fluid.viscosity_pa_s` (Pa s).
pub const VISCOSITY_PA_S: Domain = Domain::closed(1e-5, 1e5, "[1e-5, 1e5]");
/// `fluid.wall_distance_um` (um); the head sets a lower limit too
/// ([`crate::hydro::wall::min_distance`]).
pub const WALL_DISTANCE_UM: Domain = Domain::closed(1e-2, 1e9, "[1e-2, 1e9]");
/// `drive.field_mt` (mT).
pub const FIELD_MT: Domain = Domain::closed(1e-3, 1e4, "[1e-3, 1e4]");
/// A field heading `Omega_z` (rad): any turn is one in `[-pi, pi]`, and
/// beyond a thousand radians a heading's last digits are lost to its size.
pub const HEADING_RAD: Domain = Domain::closed(-1e3, 1e3, "[-1e3, 1e3]");
/// `drive.swing_rad` (rad).
pub const SWING_RAD: Domain = Domain::closed(1e-6, std::f64::consts::FRAC_PI_2, "[1e-6, pi/2]");
/// Drive frequencies of the steady model and `drive.band_hz` (Hz).
/// Below a tail sperm number of [`crate::swim::steady::MIN_SPERM_NUMBER`]
/// the steady model refuses a frequency as well.
pub const FREQUENCY_HZ: Domain = Domain::closed(1e-6, 1e6, "[1e-6, 1e6]");
/// Drive frequencies of the time-domain model (Hz): its cost grows
/// with the frequency (about a minute a period at 1e6 Hz).
pub const TIME_DOMAIN_FREQUENCY_HZ: Domain = Domain::closed(1e-6, 1e4, "[1e-6, 1e4]");
