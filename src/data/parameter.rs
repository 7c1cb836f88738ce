//! The robot parameters a user can calibrate ([`crate::study::fit`]), vary
//! ([`crate::study::uncertainty`]) or search over, named as in the robot file.
//!
//! A [`Parameter`] reads and writes one field of a [`Robot`] in the units of
//! that field's name (`radius_um` in micrometres, `youngs_modulus_pa` in
//! pascals), so that the names users type on the command line are the keys
//! they see in their robot files.

use crate::domain::Domain;
use crate::error::{Error, Result};
use crate::robot::Robot;

/// One adjustable field of a robot file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Parameter {
    /// `tails.ratio`, the length ratio `l_B / l_A` (how the tail lengths
    /// follow it is the job of [`crate::data::geometry::Geometry`]).
    Ratio,
    /// `tails.short_length_um`, the short tail's length (um).
    ShortLengthUm,
    /// `tails.radius_um`, the tail radius (um); with `long_radius_um` set,
    /// both radii are scaled together (a fit of both sets the short tail's
    /// only, [`crate::study::fit`]).
    RadiusUm,
    /// `tails.long_radius_um`, the long tail's radius (um); `radius_um`
    /// where the robot file leaves it out.
    LongRadiusUm,
    /// `tails.youngs_modulus_pa` (Pa).
    YoungsModulusPa,
    /// `tails.poisson_ratio`.
    PoissonRatio,
    /// `fluid.viscosity_pa_s` (Pa s).
    ViscosityPaS,
    /// `fluid.wall_distance_um`, the robot's height above the wall (um);
    /// infinite where the robot file leaves it out (unbounded fluid).
    WallDistanceUm,
    /// `head.magnetic_moment_a_m2` (A m^2).
    MagneticMomentAM2,
    /// `head.major_diameter_um` (um).
    MajorDiameterUm,
    /// `head.minor_diameter_um` (um).
    MinorDiameterUm,
    /// `drive.field_mt` (mT).
    FieldMt,
    /// `drive.swing_rad` (rad).
    SwingRad,
}

impl Parameter {
    /// Every parameter, in a fixed order.
    pub const ALL: [Parameter; 13] = [
        Parameter::Ratio,
        Parameter::ShortLengthUm,
        Parameter::RadiusUm,
        Parameter::LongRadiusUm,
        Parameter::YoungsModulusPa,
        Parameter::PoissonRatio,
        Parameter::ViscosityPaS,
        Parameter::WallDistanceUm,
        Parameter::MagneticMomentAM2,
        Parameter::MajorDiameterUm,
        Parameter::MinorDiameterUm,
        Parameter::FieldMt,
        Parameter::SwingRad,
    ];

    /// The name users type, the last part of the robot-file key.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Ratio => "ratio",
            Parameter::ShortLengthUm => "short_length_um",
            Parameter::RadiusUm => "radius_um",
            Parameter::LongRadiusUm => "long_radius_um",
            Parameter::YoungsModulusPa => "youngs_modulus_pa",
            Parameter::PoissonRatio => "poisson_ratio",
            Parameter::ViscosityPaS => "viscosity_pa_s",
            Parameter::WallDistanceUm => "wall_distance_um",
            Parameter::MagneticMomentAM2 => "magnetic_moment_a_m2",
            Parameter::MajorDiameterUm => "major_diameter_um",
            Parameter::MinorDiameterUm => "minor_diameter_um",
            Parameter::FieldMt => "field_mt",
            Parameter::SwingRad => "swing_rad",
        }
    }

    /// The parameter called `name` ([`Parameter::name`]). `flag` names the
    /// command-line flag or field in the error.
    pub fn parse(flag: &str, name: &str) -> Result<Parameter> {
        Parameter::ALL
            .into_iter()
            .find(|p| p.name() == name.trim())
            .ok_or_else(|| Error::InvalidInput {
                name: flag.into(),
                message: format!(
                    "unknown parameter '{}': expected one of {}",
                    name.trim(),
                    Parameter::ALL.map(Parameter::name).join(", ")
                ),
            })
    }

    /// The parameter's value in `robot`, in the units of its name.
    pub fn get(self, robot: &Robot) -> f64 {
        match self {
            Parameter::Ratio => robot.tails.ratio,
            Parameter::ShortLengthUm => robot.tails.short_length_um,
            Parameter::RadiusUm => robot.tails.radius_um,
            Parameter::LongRadiusUm => robot.tails.long_radius_um.unwrap_or(robot.tails.radius_um),
            Parameter::YoungsModulusPa => robot.tails.youngs_modulus_pa,
            Parameter::PoissonRatio => robot.tails.poisson_ratio,
            Parameter::ViscosityPaS => robot.fluid.viscosity_pa_s,
            Parameter::WallDistanceUm => robot.fluid.wall_distance_um.unwrap_or(f64::INFINITY),
            Parameter::MagneticMomentAM2 => robot.head.magnetic_moment_a_m2,
            Parameter::MajorDiameterUm => robot.head.major_diameter_um,
            Parameter::MinorDiameterUm => robot.head.minor_diameter_um,
            Parameter::FieldMt => robot.drive.field_mt,
            Parameter::SwingRad => robot.drive.swing_rad,
        }
    }

    /// Sets the parameter in `robot` (no validation: call
    /// [`Robot::validate`] on the result). Setting the radius of a robot
    /// whose tails have different radii scales both by the same factor.
    pub fn set(self, robot: &mut Robot, value: f64) {
        match self {
            Parameter::Ratio => robot.tails.ratio = value,
            Parameter::ShortLengthUm => robot.tails.short_length_um = value,
            Parameter::RadiusUm => {
                if let Some(long) = robot.tails.long_radius_um.as_mut() {
                    *long *= value / robot.tails.radius_um;
                }
                robot.tails.radius_um = value;
            }
            Parameter::LongRadiusUm => robot.tails.long_radius_um = Some(value),
            Parameter::YoungsModulusPa => robot.tails.youngs_modulus_pa = value,
            Parameter::PoissonRatio => robot.tails.poisson_ratio = value,
            Parameter::ViscosityPaS => robot.fluid.viscosity_pa_s = value,
            Parameter::WallDistanceUm => robot.fluid.wall_distance_um = Some(value),
            Parameter::MagneticMomentAM2 => robot.head.magnetic_moment_a_m2 = value,
            Parameter::MajorDiameterUm => robot.head.major_diameter_um = value,
            Parameter::MinorDiameterUm => robot.head.minor_diameter_um = value,
            Parameter::FieldMt => robot.drive.field_mt = value,
            Parameter::SwingRad => robot.drive.swing_rad = value,
        }
    }

    /// A copy of `robot` with this parameter set to `value`.
    pub fn with(self, robot: &Robot, value: f64) -> Robot {
        let mut r = robot.clone();
        self.set(&mut r, value);
        r
    }

    /// True for parameters that must be positive (all but the Poisson
    /// ratio), which the fitter then adjusts on a log scale.
    pub fn is_positive(self) -> bool {
        self != Parameter::PoissonRatio
    }

    /// The parameter's valid range, that of its robot-file field
    /// ([`crate::domain`]): what a fit may search and what an
    /// uncertainty draw may take.
    pub fn domain(self) -> Domain {
        use crate::domain as d;
        match self {
            Parameter::Ratio => d::RATIO,
            Parameter::ShortLengthUm => d::TAIL_LENGTH_UM,
            Parameter::RadiusUm | Parameter::LongRadiusUm => d::TAIL_RADIUS_UM,
            Parameter::YoungsModulusPa => d::YOUNGS_MODULUS_PA,
            Parameter::PoissonRatio => d::POISSON_RATIO,
            Parameter::ViscosityPaS => d::VISCOSITY_PA_S,
            Parameter::WallDistanceUm => d::WALL_DISTANCE_UM,
            Parameter::MagneticMomentAM2 => d::MAGNETIC_MOMENT_A_M2,
            Parameter::MajorDiameterUm | Parameter::MinorDiameterUm => d::HEAD_DIAMETER_UM,
            Parameter::FieldMt => d::FIELD_MT,
            Parameter::SwingRad => d::SWING_RAD,
        }
    }

    /// Default search bounds of a fit starting at `start`: a factor of 10
    /// either way for scale parameters, within the valid range; the valid
    /// range for the ratio and (to -0.99) the Poisson ratio.
    pub fn default_bounds(self, start: f64) -> (f64, f64) {
        let d = self.domain();
        match self {
            Parameter::Ratio => (d.lo, d.hi),
            Parameter::PoissonRatio => (-0.99, d.hi),
            _ => ((start / 10.0).max(d.lo), (start * 10.0).min(d.hi)),
        }
    }
}

/// How a parameter fitted to one robot carries over to another robot of
/// the same experiment ([`crate::study::fit`] with a speed robot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sharing {
    /// The same value on both: the tails' material and radii, the fluid,
    /// the wall, the drive.
    Same,
    /// The same factor on both: the head's moment and sizes, which differ
    /// from robot to robot but are made the same way.
    Scaled,
    /// Each robot keeps its own: its tail lengths.
    Own,
}

impl Parameter {
    /// How this parameter carries over to another robot ([`Sharing`]).
    pub fn sharing(self) -> Sharing {
        match self {
            Parameter::Ratio | Parameter::ShortLengthUm => Sharing::Own,
            Parameter::MagneticMomentAM2
            | Parameter::MajorDiameterUm
            | Parameter::MinorDiameterUm => Sharing::Scaled,
            _ => Sharing::Same,
        }
    }

    /// Sets the parameters `values` (one per entry of `params`) in `robot`,
    /// `radius_um` before `long_radius_um`: so a list with both sets the
    /// short tail's radius with the first and the long tail's with the
    /// second.
    pub fn set_all(params: &[Parameter], values: &[f64], robot: &mut Robot) {
        let mut order: Vec<usize> = (0..params.len()).collect();
        order.sort_by_key(|&j| params[j] != Parameter::RadiusUm);
        for j in order {
            params[j].set(robot, values[j]);
        }
    }
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Parses a comma-separated list of parameter names (`radius_um,
/// magnetic_moment_a_m2`), refusing repeats.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<Parameter>> {
    let mut out: Vec<Parameter> = Vec::new();
    crate::data::geometry::no_empty_item(flag, text)?;
    for name in text.split(',').filter(|s| !s.trim().is_empty()) {
        let p = Parameter::parse(flag, name)?;
        if out.contains(&p) {
            return Err(Error::InvalidInput {
                name: flag.into(),
                message: format!("'{p}' is listed twice"),
            });
        }
        out.push(p);
    }
    if out.is_empty() {
        return Err(Error::InvalidInput {
            name: flag.into(),
            message: format!(
                "no parameters given: expected a comma-separated list of {}",
                Parameter::ALL.map(Parameter::name).join(", ")
            ),
        });
    }
    Ok(out)
}

impl From<Parameter> for String {
    fn from(v: Parameter) -> String {
        v.name().to_string()
    }
}

impl TryFrom<String> for Parameter {
    type Error = Error;
    fn try_from(s: String) -> Result<Parameter> {
        Parameter::parse("parameter", &s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_round_trips_through_its_name_and_the_robot() {
        let robot = Robot::default();
        for p in Parameter::ALL {
            assert_eq!(Parameter::parse("--fit", p.name()).unwrap(), p);
            let v = p.get(&robot) * 0.9 + 0.01;
            assert_eq!(p.get(&p.with(&robot, v)), v, "{p}");
        }
        assert!(Parameter::parse("--fit", "radius").is_err());
    }

    #[test]
    fn setting_the_radius_scales_both_radii_of_unequal_tails() {
        let mut robot = Robot::default();
        robot.tails.radius_um = 2.0;
        robot.tails.long_radius_um = Some(3.0);
        Parameter::RadiusUm.set(&mut robot, 4.0);
        assert_eq!(robot.tails.long_radius_um, Some(6.0));
    }

    #[test]
    fn setting_both_radii_sets_each_tail_in_either_order() {
        let both = [Parameter::LongRadiusUm, Parameter::RadiusUm];
        let mut robot = Robot::default();
        Parameter::set_all(&both, &[5.0, 3.0], &mut robot);
        assert_eq!(
            (robot.tails.radius_um, robot.tails.long_radius_um),
            (3.0, Some(5.0))
        );
        let mut robot = Robot::default();
        Parameter::set_all(&[both[1], both[0]], &[3.0, 5.0], &mut robot);
        assert_eq!(
            (robot.tails.radius_um, robot.tails.long_radius_um),
            (3.0, Some(5.0))
        );
    }

    #[test]
    fn lists_refuse_repeats_and_emptiness() {
        assert_eq!(
            parse_list("--fit", "radius_um, magnetic_moment_a_m2").unwrap(),
            vec![Parameter::RadiusUm, Parameter::MagneticMomentAM2]
        );
        assert!(parse_list("--fit", "radius_um,radius_um").is_err());
        assert!(parse_list("--fit", " , ").is_err());
    }
}
