//! The robot description users write: JSON, lengths in micrometres.
//!
//! ```json
//! {
//!   "head":  { "major_diameter_um": 80.0, "minor_diameter_um": 25.0, "magnetic_moment_a_m2": 2.78e-9 },
//!   "tails": { "short_length_um": 215.0, "ratio": 1.5, "radius_um": 2.2, "youngs_modulus_pa": 0.58e9,
//!              "poisson_ratio": 0.2, "density_kg_m3": 1050.0 },
//!   "fluid": { "viscosity_pa_s": 0.95, "density_kg_m3": 1260.0 },
//!   "drive": { "field_mt": 18.0, "swing_rad": 0.7853981633974483, "band_hz": [1.0, 20.0] }
//! }
//! ```
//!
//! A key the program does not know is an error, so a typo never passes
//! silently; a key left out takes the value of the paper's robot
//! ([`Robot::default`]). [`Robot::validate`] checks every field and names
//! the first one out of range; [`Robot::swimmer`] converts to SI once.

use crate::domain;
use crate::error::{Error, Result};
use crate::swimmer::{Head as SiHead, Swimmer, Tail as SiTail};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Micrometres to metres, correctly rounded (`40 um -> 4e-5 m` exactly).
fn um(x: f64) -> f64 {
    x / 1e6
}

/// `x > 0` rounded up to 4 significant digits, for a limit in a message
/// (a value written as shown passes it).
fn rounded_up(x: f64) -> f64 {
    let scale = 10f64.powi(3 - x.log10().floor() as i32);
    (x * scale).ceil() / scale
}

/// Magnetisation of iron at saturation (A/m), behind the default moment.
pub const IRON_SATURATION_MAGNETISATION: f64 = 1.7e6;

/// The settings a robot file may leave out (the long tail as thick as the
/// short one; no wall), by their paths in the file.
pub const OPTIONAL_SETTINGS: [&str; 2] = ["tails.long_radius_um", "fluid.wall_distance_um"];

/// A two-tailed robot, as written in a robot file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Robot {
    /// Where these numbers come from (free text; optional).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub provenance: String,
    /// The magnetic head.
    pub head: Head,
    /// The two tails.
    pub tails: Tails,
    /// The fluid.
    pub fluid: Fluid,
    /// The magnetic drive.
    pub drive: Drive,
}

/// The head, a prolate spheroid carrying a permanent moment along the body
/// axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Head {
    /// Length of the head along the body axis (um). Default 80 (paper,
    /// Figure 2a).
    pub major_diameter_um: f64,
    /// Width of the head (um), at most `major_diameter_um`. Default 25
    /// (paper, Figure 2a).
    pub minor_diameter_um: f64,
    /// Permanent magnetic moment along the body axis (A m^2). The paper does
    /// not state it. Default `2.78e-9`: the head's iron content magnetised at
    /// iron's saturation `1.7e6 A/m` — iron:polystyrene 1:2 by weight, with
    /// densities 7874 and 1050 kg/m^3, is 6.25 % iron by volume, in a head of
    /// volume `(pi/6) 80 x 25^2 um^3` (see [`Head::saturated_iron_moment`]).
    /// It sets the beat amplitude, not the reversal frequencies.
    pub magnetic_moment_a_m2: f64,
}

/// The two tails: collinear, opposite, of the same material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tails {
    /// Length of the short tail A (um). Default 215 (paper, Figure 2a).
    pub short_length_um: f64,
    /// Length ratio `l_B / l_A >= 1` of the long tail B to the short one.
    /// Default 1.5.
    pub ratio: f64,
    /// Tail radius (um); the short tail's if `long_radius_um` is set. The
    /// paper does not state the radius behind Figure 2a. Default 2.2, the
    /// value that places the steady model's ratio-1.5 reversal near the
    /// paper's 4.2 Hz (the steady model gives 4.375 Hz).
    pub radius_um: f64,
    /// Radius of the long tail (um), if it differs from `radius_um`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub long_radius_um: Option<f64>,
    /// Young's modulus (Pa). Default `0.58e9`: the paper's nanoindentation
    /// result, 0.58 +- 0.054 GPa.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio, in (-1, 0.5]. Default 0.2 (paper, Eq. 4).
    pub poisson_ratio: f64,
    /// Density (kg/m^3). Default 1050 (polystyrene).
    pub density_kg_m3: f64,
}

/// The fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Fluid {
    /// Dynamic viscosity (Pa s). Default 0.95 (glycerine, paper).
    pub viscosity_pa_s: f64,
    /// Density (kg/m^3). Default 1260 (glycerine). Only used to report the
    /// Reynolds number: the models are inertia-free in the fluid.
    pub density_kg_m3: f64,
    /// Height of the robot's axis above a plane wall parallel to the beat
    /// plane (um), for a robot swimming just above the container's floor;
    /// absent: unbounded fluid. At least 1.1 times the head's Stokes radius
    /// across its axis (24.7 um for the default head); see
    /// [`crate::hydro::wall`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_distance_um: Option<f64>,
}

/// The magnetic drive: a field of constant magnitude whose direction swings
/// about the heading, `phi_B(t) = swing cos(2 pi f t)` in the body frame
/// (paper Eqs. 11-12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Drive {
    /// Field magnitude (mT). Default 18 (paper).
    pub field_mt: f64,
    /// Swing amplitude of the field direction (rad), in (0, pi/2].
    /// Default pi/4 (paper Eqs. 11-12).
    pub swing_rad: f64,
    /// Frequency band of the drive `[low, high]` (Hz): reversal frequencies
    /// are sought in it. Default `[1, 20]` (paper).
    #[serde(deserialize_with = "two_numbers")]
    pub band_hz: [f64; 2],
}

/// A pair `[low, high]`, read as a list so that a list of another length
/// is refused by its length (a fixed-size array would report three
/// numbers as "trailing characters").
fn two_numbers<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<[f64; 2], D::Error> {
    let list = Vec::<f64>::deserialize(d)?;
    <[f64; 2]>::try_from(list.as_slice()).map_err(|_| {
        serde::de::Error::custom(format!(
            "drive.band_hz: expected two numbers [low, high], got {}",
            list.len()
        ))
    })
}

impl Default for Head {
    fn default() -> Self {
        Head {
            major_diameter_um: 80.0,
            minor_diameter_um: 25.0,
            magnetic_moment_a_m2: 2.78e-9,
        }
    }
}

impl Default for Tails {
    fn default() -> Self {
        Tails {
            short_length_um: 215.0,
            ratio: 1.5,
            radius_um: 2.2,
            long_radius_um: None,
            youngs_modulus_pa: 0.58e9,
            poisson_ratio: 0.2,
            density_kg_m3: 1050.0,
        }
    }
}

impl Default for Fluid {
    fn default() -> Self {
        Fluid {
            viscosity_pa_s: 0.95,
            density_kg_m3: 1260.0,
            wall_distance_um: None,
        }
    }
}

impl Default for Drive {
    fn default() -> Self {
        Drive {
            field_mt: 18.0,
            swing_rad: std::f64::consts::FRAC_PI_4,
            band_hz: [1.0, 20.0],
        }
    }
}

impl Head {
    /// The moment of a head whose iron fraction `iron_volume_fraction` is
    /// magnetised at saturation: `M_s phi (pi/6) D d^2` (A m^2).
    pub fn saturated_iron_moment(&self, iron_volume_fraction: f64) -> f64 {
        let volume =
            std::f64::consts::PI / 6.0 * self.major_diameter_um * self.minor_diameter_um.powi(2)
                / 1e18;
        IRON_SATURATION_MAGNETISATION * iron_volume_fraction * volume
    }
}

/// Volume fraction of iron in a mixture of `iron_to_polymer` parts iron by
/// weight per part polymer, from the two densities (kg/m^3).
pub fn iron_volume_fraction(iron_to_polymer: f64, iron_density: f64, polymer_density: f64) -> f64 {
    let v_iron = iron_to_polymer / iron_density;
    v_iron / (v_iron + 1.0 / polymer_density)
}

impl Robot {
    /// Reads and validates a robot file.
    pub fn from_file(path: &Path) -> Result<Robot> {
        let text = crate::fs::read_input(path)?;
        Robot::from_json(&text).map_err(|e| match e {
            Error::InvalidInput { message, .. } => Error::InvalidInput {
                name: path.display().to_string(),
                message,
            },
            Error::InvalidParameter {
                name,
                value,
                expected,
            } => Error::InvalidParameter {
                name: format!("{}: {name}", path.display()),
                value,
                expected,
            },
            other => other,
        })
    }

    /// Parses and validates a robot from JSON text (a UTF-8 byte-order
    /// mark before it, as some editors write, is skipped).
    pub fn from_json(text: &str) -> Result<Robot> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let sections = ["head", "tails", "fluid", "drive"];
        crate::fs::json::object("robot", "a robot file", text, &sections, &[])?;
        let robot: Robot = serde_json::from_str(text).map_err(|e| Error::InvalidInput {
            name: "robot".into(),
            message: e.to_string(),
        })?;
        robot.validate()?;
        Ok(robot)
    }

    /// Parses and validates a robot from a robot file's document held in
    /// memory (a face's dict), named `name` in errors; unlike
    /// [`Robot::from_json`], no message points at a line and column of a
    /// text nobody wrote.
    ///
    /// # Errors
    /// A document that is not a robot file, or a robot out of range.
    pub fn from_document(name: &str, doc: &serde_json::Value) -> Result<Robot> {
        let sections = ["head", "tails", "fluid", "drive"];
        crate::fs::json::object(name, "a robot", &doc.to_string(), &sections, &[])?;
        check_setting_types(doc)?;
        let robot = Robot::deserialize(doc).map_err(|e| Error::input(name, e.to_string()))?;
        robot.validate()?;
        Ok(robot)
    }

    /// The robot as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a Robot always serialises")
    }

    /// The closest wall distance this robot allows (um): the larger of the
    /// head's limit ([`crate::hydro::wall::min_distance`]) and the distance
    /// at which both tails stay slender
    /// ([`crate::hydro::wall::slender_distance`]).
    pub fn closest_wall_um(&self) -> f64 {
        let (h, t) = (&self.head, &self.tails);
        let head = crate::hydro::wall::min_distance(
            um(h.major_diameter_um / 2.0),
            um(h.minor_diameter_um / 2.0),
        )
        .unwrap_or(f64::INFINITY);
        let long_radius = t.long_radius_um.unwrap_or(t.radius_um);
        let short = crate::hydro::wall::slender_distance(um(t.short_length_um), um(t.radius_um));
        let long = crate::hydro::wall::slender_distance(um(self.long_length_um()), um(long_radius));
        head.max(short).max(long) * 1e6
    }

    /// Length of the long tail (um).
    pub fn long_length_um(&self) -> f64 {
        self.tails.short_length_um * self.tails.ratio
    }

    /// The same robot with another length ratio (short tail kept).
    pub fn with_ratio(&self, ratio: f64) -> Robot {
        let mut r = self.clone();
        r.tails.ratio = ratio;
        r
    }

    /// Checks every field; the error names the first field out of range, its
    /// value and the valid range ([`domain`]).
    pub fn validate(&self) -> Result<()> {
        self.validate_head()?;
        self.validate_tails()?;
        domain::VISCOSITY_PA_S.check("fluid.viscosity_pa_s", self.fluid.viscosity_pa_s)?;
        domain::DENSITY_KG_M3.check("fluid.density_kg_m3", self.fluid.density_kg_m3)?;
        self.validate_wall()?;
        self.validate_drive()
    }

    /// The wall's checks of [`Self::validate`]: a distance in its domain,
    /// no closer than [`crate::hydro::wall::min_distance`] of the head, and
    /// at which both tails stay slender.
    fn validate_wall(&self) -> Result<()> {
        let Some(h) = self.fluid.wall_distance_um else {
            return Ok(());
        };
        let name = "fluid.wall_distance_um";
        domain::WALL_DISTANCE_UM.check(name, h)?;
        let head = &self.head;
        let limit = crate::hydro::wall::min_distance(
            um(head.major_diameter_um / 2.0),
            um(head.minor_diameter_um / 2.0),
        )? * 1e6;
        if h < limit * (1.0 - 1e-12) {
            return Err(Error::invalid(
                name,
                h,
                format!(
                    ">= {} um for this head: 1.1 x its Stokes radius across its axis (closer, the gap is small against the head and no closed form exists)",
                    rounded_up(limit)
                ),
            ));
        }
        let t = &self.tails;
        let long_radius = t.long_radius_um.unwrap_or(t.radius_um);
        let slender = [
            (t.short_length_um, t.radius_um, "short"),
            (self.long_length_um(), long_radius, "long"),
        ]
        .map(|(l, a, which)| {
            (
                crate::hydro::wall::slender_distance(um(l), um(a)) * 1e6,
                which,
            )
        });
        for (closest, which) in slender {
            if closest.is_infinite() {
                return Err(Error::invalid(
                    name,
                    h,
                    format!(
                        "no wall: the {which} tail, 10 radii long, is slender only in unbounded fluid (leave fluid.wall_distance_um out or make the tail longer)"
                    ),
                ));
            }
            if h < closest * (1.0 - 1e-12) {
                return Err(Error::invalid(
                    name,
                    h,
                    format!(
                        ">= {} um for these tails: closer, the {which} tail is not slender against the wall (its blended length under {:.2} radii)",
                        rounded_up(closest),
                        crate::hydro::rft::MIN_ASPECT_RATIO * (-0.807f64).exp()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The head's checks of [`Self::validate`]: sizes and moment in their
    /// domains, a prolate head.
    fn validate_head(&self) -> Result<()> {
        let h = &self.head;
        domain::HEAD_DIAMETER_UM.check("head.major_diameter_um", h.major_diameter_um)?;
        domain::HEAD_DIAMETER_UM.check("head.minor_diameter_um", h.minor_diameter_um)?;
        if h.minor_diameter_um > h.major_diameter_um {
            return Err(Error::invalid(
                "head.minor_diameter_um",
                h.minor_diameter_um,
                format!(
                    "<= head.major_diameter_um = {} (a prolate head)",
                    h.major_diameter_um
                ),
            ));
        }
        domain::MAGNETIC_MOMENT_A_M2.check("head.magnetic_moment_a_m2", h.magnetic_moment_a_m2)
    }

    /// The tails' checks of [`Self::validate`]: sizes and material in their
    /// domains, tails slender enough for resistive-force theory.
    fn validate_tails(&self) -> Result<()> {
        let t = &self.tails;
        domain::TAIL_LENGTH_UM.check("tails.short_length_um", t.short_length_um)?;
        domain::RATIO.check("tails.ratio", t.ratio)?;
        domain::TAIL_RADIUS_UM.check("tails.radius_um", t.radius_um)?;
        if let Some(r) = t.long_radius_um {
            domain::TAIL_RADIUS_UM.check("tails.long_radius_um", r)?;
        }
        domain::YOUNGS_MODULUS_PA.check("tails.youngs_modulus_pa", t.youngs_modulus_pa)?;
        domain::POISSON_RATIO.check("tails.poisson_ratio", t.poisson_ratio)?;
        domain::DENSITY_KG_M3.check("tails.density_kg_m3", t.density_kg_m3)?;
        self.validate_slender()
    }

    /// Both tails at least [`crate::hydro::rft::MIN_ASPECT_RATIO`] radii
    /// long.
    fn validate_slender(&self) -> Result<()> {
        let t = &self.tails;
        let min_aspect = crate::hydro::rft::MIN_ASPECT_RATIO;
        // The same round-off allowance as the swimmer's own check.
        let slack = 1.0 - 1e-12;
        if t.short_length_um < min_aspect * t.radius_um * slack {
            return Err(Error::invalid(
                "tails.short_length_um",
                t.short_length_um,
                format!(
                    ">= {min_aspect} x tails.radius_um = {} um (resistive-force theory needs slender tails)",
                    min_aspect * t.radius_um
                ),
            ));
        }
        if let Some(r) = t.long_radius_um
            && self.long_length_um() < min_aspect * r * slack
        {
            return Err(Error::invalid(
                "tails.long_radius_um",
                r,
                format!(
                    "<= long tail length / {min_aspect} = {} um (resistive-force theory needs slender tails)",
                    self.long_length_um() / min_aspect
                ),
            ));
        }
        Ok(())
    }

    /// The drive's checks of [`Self::validate`]: field and swing in their
    /// domains, an increasing band of frequencies in theirs.
    fn validate_drive(&self) -> Result<()> {
        let d = &self.drive;
        domain::FIELD_MT.check("drive.field_mt", d.field_mt)?;
        domain::SWING_RAD.check("drive.swing_rad", d.swing_rad)?;
        domain::FREQUENCY_HZ.check("drive.band_hz[0]", d.band_hz[0])?;
        domain::FREQUENCY_HZ.check("drive.band_hz[1]", d.band_hz[1])?;
        if d.band_hz[1] <= d.band_hz[0] {
            return Err(Error::invalid(
                "drive.band_hz[1]",
                d.band_hz[1],
                format!("> drive.band_hz[0] = {}", d.band_hz[0]),
            ));
        }
        Ok(())
    }

    /// The robot in SI units, tail A the short tail at +x and tail B the
    /// long tail at -x. Validates first.
    pub fn swimmer(&self) -> Result<Swimmer> {
        self.validate()?;
        let t = &self.tails;
        let tail = |length_um: f64, radius_um: f64| {
            SiTail::isotropic(
                um(length_um),
                um(radius_um),
                t.youngs_modulus_pa,
                t.poisson_ratio,
                t.density_kg_m3,
            )
        };
        Ok(Swimmer {
            head: SiHead {
                semi_major: um(self.head.major_diameter_um / 2.0),
                semi_minor: um(self.head.minor_diameter_um / 2.0),
                magnetic_moment: self.head.magnetic_moment_a_m2,
            },
            tail_a: Some(tail(t.short_length_um, t.radius_um)),
            tail_b: Some(tail(
                self.long_length_um(),
                t.long_radius_um.unwrap_or(t.radius_um),
            )),
            viscosity: self.fluid.viscosity_pa_s,
            wall_distance: self.fluid.wall_distance_um.map(um),
            field: self.drive.field_mt / 1e3,
            swing: self.drive.swing_rad,
        })
    }
}

/// Refuses a setting of a robot document that is not a number (two for
/// `drive.band_hz`), naming it (`tails.radius_um: expected a number, not
/// "2.2"`); the optional `tails.long_radius_um` and
/// `fluid.wall_distance_um` may be `null`. Unknown keys are left to the
/// reader, which refuses them.
fn check_setting_types(doc: &serde_json::Value) -> Result<()> {
    let optional = OPTIONAL_SETTINGS;
    let sections = doc.as_object().into_iter().flatten();
    for (section, fields) in sections.filter(|(k, _)| *k != "provenance") {
        for (key, v) in fields.as_object().into_iter().flatten() {
            let path = format!("{section}.{key}");
            let number = |v: &serde_json::Value| v.as_f64().is_some();
            let band = path == "drive.band_hz";
            let ok = match v {
                serde_json::Value::Array(pair) if band => {
                    pair.len() == 2 && pair.iter().all(number)
                }
                serde_json::Value::Null => optional.contains(&path.as_str()),
                v => !band && number(v),
            };
            if !ok {
                let want = if band {
                    "two numbers [LOW, HIGH]"
                } else {
                    "a number"
                };
                return Err(Error::input(path, format!("expected {want}, not {v}")));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_moment_is_saturated_iron() {
        let phi = iron_volume_fraction(0.5, 7874.0, 1050.0);
        assert!((phi - 0.0625).abs() < 2e-4, "{phi}");
        let m = Head::default().saturated_iron_moment(phi);
        assert!((m / 2.78e-9 - 1.0).abs() < 2e-3, "{m}");
    }

    #[test]
    fn issue_example_parses_to_the_default() {
        let text = r#"{
          "head":  { "major_diameter_um": 80.0, "minor_diameter_um": 25.0, "magnetic_moment_a_m2": 2.78e-9 },
          "tails": { "short_length_um": 215.0, "ratio": 1.5, "radius_um": 2.2, "youngs_modulus_pa": 0.58e9,
                     "poisson_ratio": 0.2, "density_kg_m3": 1050.0 },
          "fluid": { "viscosity_pa_s": 0.95, "density_kg_m3": 1260.0 },
          "drive": { "field_mt": 18.0, "swing_rad": 0.7853981633974483, "band_hz": [1.0, 20.0] }
        }"#;
        assert_eq!(Robot::from_json(text).unwrap(), Robot::default());
        let round = Robot::from_json(&Robot::default().to_json()).unwrap();
        assert_eq!(round, Robot::default());
    }

    #[test]
    fn a_document_in_memory_is_read_with_messages_without_positions() {
        let doc = serde_json::to_value(Robot::default()).unwrap();
        assert_eq!(
            Robot::from_document("robot", &doc).unwrap(),
            Robot::default()
        );
        let bad = serde_json::json!({"tails": {"radius_mm": 2.0}});
        let e = Robot::from_document("robot", &bad).unwrap_err().to_string();
        assert!(
            e.contains("unknown field `radius_mm`") && !e.contains("line"),
            "{e}"
        );
    }

    #[test]
    fn unknown_key_is_an_error() {
        let e = Robot::from_json(r#"{"tails": {"radius": 2.0}}"#).unwrap_err();
        assert!(e.to_string().contains("unknown field `radius`"), "{e}");
        let e = Robot::from_json(r#"{"tail": {}}"#).unwrap_err();
        assert!(e.to_string().contains("unknown field `tail`"), "{e}");
    }

    #[test]
    fn every_bad_field_is_named() {
        type Case = (fn(&mut Robot), &'static str);
        let cases: Vec<Case> = vec![
            (
                |r| r.head.major_diameter_um = -1.0,
                "head.major_diameter_um",
            ),
            (
                |r| r.head.minor_diameter_um = 100.0,
                "head.minor_diameter_um",
            ),
            (
                |r| r.head.magnetic_moment_a_m2 = f64::NAN,
                "head.magnetic_moment_a_m2",
            ),
            (|r| r.tails.short_length_um = 0.0, "tails.short_length_um"),
            (|r| r.tails.ratio = 0.9, "tails.ratio"),
            (|r| r.tails.radius_um = f64::INFINITY, "tails.radius_um"),
            (|r| r.tails.radius_um = 30.0, "tails.short_length_um"),
            (
                |r| r.tails.long_radius_um = Some(40.0),
                "tails.long_radius_um",
            ),
            (
                |r| r.tails.youngs_modulus_pa = 0.0,
                "tails.youngs_modulus_pa",
            ),
            (|r| r.tails.poisson_ratio = 0.6, "tails.poisson_ratio"),
            (|r| r.tails.poisson_ratio = -1.0, "tails.poisson_ratio"),
            (|r| r.tails.density_kg_m3 = -5.0, "tails.density_kg_m3"),
            (|r| r.fluid.viscosity_pa_s = 0.0, "fluid.viscosity_pa_s"),
            (|r| r.fluid.density_kg_m3 = 0.0, "fluid.density_kg_m3"),
            (|r| r.drive.field_mt = -18.0, "drive.field_mt"),
            (|r| r.drive.swing_rad = 2.0, "drive.swing_rad"),
            (|r| r.drive.band_hz = [5.0, 1.0], "drive.band_hz[1]"),
            (|r| r.drive.band_hz = [0.0, 1.0], "drive.band_hz[0]"),
        ];
        for (mutate, field) in cases {
            let mut r = Robot::default();
            mutate(&mut r);
            let e = r.validate().unwrap_err();
            match &e {
                Error::InvalidParameter { name, .. } => assert_eq!(name, field, "{e}"),
                other => panic!("{other}"),
            }
            assert!(e.to_string().contains("expected"), "{e}");
        }
    }

    #[test]
    fn swimmer_is_in_si() {
        let s = Robot::default().swimmer().unwrap();
        assert_eq!(s.head.semi_major, 40e-6);
        assert!((s.tail_b.unwrap().length - 322.5e-6).abs() < 1e-18);
        assert_eq!(s.field, 0.018);
        let t = s.tail_a.unwrap();
        assert!((t.shear_modulus - 0.58e9 / 2.4).abs() < 1e-3);
        assert!((t.shear_coefficient - 7.2 / 8.2).abs() < 1e-15);
    }
}
