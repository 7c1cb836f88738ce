//! The 6x6 resistance of the head alone or of the whole straight robot,
//! under either hydrodynamics, unbounded or at a wall (`twotail
//! resistance`; [docs/model.md section 2](crate::model_doc#2-hydrodynamics)).
//!
//! The matrix is the `Z` of the crate's convention: a body moving with
//! `(V, Omega)` about the head centre feels the force and torque
//! `-Z (V, Omega)` from the fluid. Rows and columns are x, y, z, then the
//! rotations about x, y and z, in the body frame (x along the axis, z the
//! wall's normal). Under resistive-force theory at a wall only the planar
//! `(x, y, rot z)` block is modelled; the other entries are `null` and the
//! note says so.

use crate::data::robots::RobotChoice;
use crate::domain;
use crate::error::{Error, Result};
use crate::fs::Outputs;
use crate::hydro::nonlocal::{Fluid, Geometry, HeadResolution, Mobility, Spheroid};
use crate::hydro::{self, Hydrodynamics};
use crate::swimmer::Swimmer;
use nalgebra::{Matrix6, Vector3};
use serde_json::{Value, json};
use std::path::Path;

/// Tail segments of the nonlocal hydrodynamics unless asked otherwise.
pub const DEFAULT_SEGMENTS: usize = crate::hydro::nonlocal::DEFAULT_SEGMENTS;

/// The valid range of the tail segments.
pub const SEGMENTS: (usize, usize) = (4, 2000);

/// Which body's resistance.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResistanceBody {
    /// The whole straight robot: head and tails.
    #[default]
    Robot,
    /// A prolate spheroid (or a sphere) alone, the head's shape.
    Spheroid,
}

/// What to compute. The robot (`robot`, or the default one) gives every
/// default: its head for the spheroid, its fluid for the viscosity and the
/// wall.
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct ResistanceRequest {
    /// The body: the whole straight robot, or a spheroid alone (the head's shape).
    #[cfg_attr(feature = "cli", arg(long, value_enum, default_value_t = ResistanceBody::default()))]
    pub body: ResistanceBody,
    /// The robot, and the defaults of the rest.
    #[cfg_attr(feature = "cli", command(flatten))]
    pub robot: RobotChoice,
    /// The spheroid's diameter along its axis (um), in [0.1, 1e4] [default: the robot's head's].
    #[cfg_attr(feature = "cli", arg(long, value_name = "UM"))]
    pub major_diameter_um: Option<f64>,
    /// The spheroid's diameter across its axis (um), at most the major one [default: the head's].
    #[cfg_attr(feature = "cli", arg(long, value_name = "UM"))]
    pub minor_diameter_um: Option<f64>,
    /// The hydrodynamics: resistive-force theory or nonlocal (slender-body theory, fundamental
    /// solutions, Blake's images).
    #[cfg_attr(feature = "cli", arg(long, value_enum, default_value_t = Hydrodynamics::default()))]
    pub hydro: Hydrodynamics,
    /// Height of the centre above a plane wall (um), in [1e-2, 1e9] [default: the robot file's
    /// fluid.wall_distance_um; none is unbounded fluid].
    #[cfg_attr(feature = "cli", arg(long, value_name = "UM"))]
    pub wall_distance_um: Option<f64>,
    /// Viscosity (Pa s), in [1e-5, 1e5] [default: the robot file's fluid.viscosity_pa_s].
    #[cfg_attr(feature = "cli", arg(long, value_name = "PA_S"))]
    pub viscosity_pa_s: Option<f64>,
    /// Segments per tail of the nonlocal hydrodynamics, in [4, 2000] [default: 48].
    #[cfg_attr(feature = "cli", arg(long, value_name = "N"))]
    pub segments: Option<usize>,
}

/// A resistance and what it is of.
#[derive(Debug, Clone, PartialEq)]
pub struct ResistanceResult {
    /// The 6x6 matrix, SI; `None` where the hydrodynamics does not give it.
    pub matrix: [[Option<f64>; 6]; 6],
    /// The document of the result (`twotail resistance`'s JSON).
    pub document: Value,
}

impl ResistanceRequest {
    /// The robot file's fields the flags set: `(field, flag, value)`.
    fn flags(&self) -> [(&'static str, &'static str, Option<f64>); 4] {
        [
            (
                "fluid.wall_distance_um",
                "--wall-distance-um",
                self.wall_distance_um,
            ),
            (
                "fluid.viscosity_pa_s",
                "--viscosity-pa-s",
                self.viscosity_pa_s,
            ),
            (
                "head.major_diameter_um",
                "--major-diameter-um",
                self.major_diameter_um,
            ),
            (
                "head.minor_diameter_um",
                "--minor-diameter-um",
                self.minor_diameter_um,
            ),
        ]
    }

    /// The swimmer the request describes, its flags applied and checked;
    /// an error names the flag that set the field.
    fn swimmer(&self) -> Result<Swimmer> {
        let flags = self.flags();
        let given: Vec<(&str, &str)> = flags
            .iter()
            .filter(|f| f.2.is_some())
            .map(|f| (f.0, f.1))
            .collect();
        let mut robot = self.robot.robot_except(&given)?;
        for (field, flag, value) in flags {
            let Some(v) = value else { continue };
            let (range, slot) = match field {
                "fluid.wall_distance_um" => {
                    robot.fluid.wall_distance_um = Some(v);
                    (domain::WALL_DISTANCE_UM, None)
                }
                "fluid.viscosity_pa_s" => (
                    domain::VISCOSITY_PA_S,
                    Some(&mut robot.fluid.viscosity_pa_s),
                ),
                "head.major_diameter_um" => (
                    domain::HEAD_DIAMETER_UM,
                    Some(&mut robot.head.major_diameter_um),
                ),
                _ => (
                    domain::HEAD_DIAMETER_UM,
                    Some(&mut robot.head.minor_diameter_um),
                ),
            };
            range.check(flag, v)?;
            if let Some(slot) = slot {
                *slot = v;
            }
        }
        let rename = |e: Error| {
            given
                .iter()
                .fold(e, |e, (field, flag)| e.renamed(field, flag))
        };
        if robot.head.minor_diameter_um > robot.head.major_diameter_um {
            let major = robot.head.major_diameter_um;
            let error = Error::invalid(
                "head.minor_diameter_um",
                robot.head.minor_diameter_um,
                format!("at most the major diameter, {major} um"),
            );
            return Err(rename(error));
        }
        robot.swimmer().map_err(rename)
    }

    fn segments(&self) -> Result<usize> {
        let n = self.segments.unwrap_or(DEFAULT_SEGMENTS);
        if !(SEGMENTS.0..=SEGMENTS.1).contains(&n) {
            return Err(Error::invalid(
                "--segments",
                n as f64,
                format!("an integer in [{}, {}]", SEGMENTS.0, SEGMENTS.1),
            ));
        }
        Ok(n)
    }

    /// Computes the resistance.
    ///
    /// # Errors
    /// An input out of its domain (naming the flag or the robot file's
    /// field), a body below the wall, or a singular mobility matrix.
    pub fn compute(&self) -> Result<ResistanceResult> {
        let swimmer = self.swimmer()?;
        let segments = self.segments()?;
        let (matrix, note, extra) = match self.hydro {
            Hydrodynamics::Rft => self.rft(&swimmer)?,
            Hydrodynamics::Nonlocal => self.nonlocal(&swimmer, segments)?,
        };
        let document = self.document(&swimmer, &matrix, note, extra);
        Ok(ResistanceResult { matrix, document })
    }

    /// Resistive-force theory: the exact spheroid and Eq. 3 unbounded; the
    /// planar block of the wall coefficients at a wall.
    fn rft(&self, swimmer: &Swimmer) -> Result<Solved> {
        let z = match self.body {
            ResistanceBody::Robot => hydro::straight_robot_resistance(swimmer)?,
            ResistanceBody::Spheroid => {
                let head = swimmer.head_resistances()?;
                hydro::head_resistance(&head, &Vector3::zeros(), &Vector3::x())
            }
        };
        if swimmer.wall_distance.is_none() {
            return Ok((full(&z), None, json!({})));
        }
        let planar = [0, 1, 5];
        let matrix = std::array::from_fn(|i| {
            std::array::from_fn(|j| (planar.contains(&i) && planar.contains(&j)).then(|| z[(i, j)]))
        });
        let note = "resistive-force theory at a wall models the planar (x, y, rot z) block \
                    only, the block the models use: the other entries are null";
        Ok((matrix, Some(note), json!({})))
    }

    /// The nonlocal hydrodynamics, about the head centre.
    fn nonlocal(&self, swimmer: &Swimmer, segments: usize) -> Result<Solved> {
        let fluid = Fluid {
            viscosity: swimmer.viscosity,
            wall: swimmer.wall_distance.is_some(),
        };
        let mut geometry = swimmer.nonlocal_geometry(segments);
        if self.body == ResistanceBody::Spheroid {
            geometry.bodies.truncate(1);
        }
        let head = HeadResolution::default();
        let mobility = Mobility::new(&geometry, &fluid, &head)?;
        let center = Vector3::new(0.0, 0.0, swimmer.wall_distance.unwrap_or(0.0));
        let z = mobility.rigid_resistance(&center, None);
        if z.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical {
                what: "the nonlocal resistance".into(),
                residual: f64::NAN,
                tolerance: 0.0,
            });
        }
        let extra = resolution_document(&geometry, &head, segments, mobility.len());
        Ok((full(&z), None, extra))
    }

    fn document(
        &self,
        swimmer: &Swimmer,
        matrix: &Matrix,
        note: Option<&str>,
        extra: Value,
    ) -> Value {
        let body = match self.body {
            ResistanceBody::Robot => json!({
                "body": "robot",
                "robot": self.robot.label(),
            }),
            ResistanceBody::Spheroid => json!({
                "body": "spheroid",
                "major_diameter_um": 2e6 * swimmer.head.semi_major,
                "minor_diameter_um": 2e6 * swimmer.head.semi_minor,
            }),
        };
        let rows: Vec<Value> = matrix.iter().map(|row| json!(row.to_vec())).collect();
        let mut doc = json!({
            "hydro": self.hydro.name(),
            "viscosity_pa_s": swimmer.viscosity,
            "wall_distance_um": swimmer.wall_distance.map(|h| h * 1e6),
            "frame": FRAME,
            "units": UNITS,
            "matrix": rows,
            "note": note,
        });
        merge(&mut doc, body);
        merge(&mut doc, extra);
        doc
    }
}

/// A matrix with its note and the extra fields of its document.
type Solved = (Matrix, Option<&'static str>, Value);

/// A 6x6 matrix with entries that may be unavailable.
type Matrix = [[Option<f64>; 6]; 6];

const FRAME: &str = "body frame: x along the axis (tail A toward +x), y in the beat plane, z \
                     normal to it and to the wall; rows and columns x, y, z, rot x, rot y, rot z \
                     about the head centre; the fluid exerts -Z (V, Omega)";

const UNITS: &str = "SI: N s/m (force per velocity), N s (force per angular velocity and \
                     torque per velocity), N m s (torque per angular velocity)";

fn full(z: &Matrix6<f64>) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| Some(z[(i, j)])))
}

fn merge(doc: &mut Value, more: Value) {
    if let (Some(target), Value::Object(fields)) = (doc.as_object_mut(), more) {
        target.extend(fields);
    }
}

fn resolution_document(
    geometry: &Geometry,
    head: &HeadResolution,
    segments: usize,
    nodes: usize,
) -> Value {
    let rings = geometry.bodies.iter().find_map(|b| match b {
        crate::hydro::nonlocal::Body::Spheroid(Spheroid {
            semi_major,
            semi_minor,
            ..
        }) => Some(head.rings(*semi_major, *semi_minor)),
        crate::hydro::nonlocal::Body::Filament(_) => None,
    });
    let tails = geometry.bodies.len() - 1;
    json!({
        "resolution": {
            "tail_segments": if tails > 0 { Some(segments) } else { None },
            "head_rings": rings,
            "head_points_per_ring": head.points_per_ring,
            "unknowns": 3 * nodes,
        }
    })
}

impl ResistanceResult {
    /// The document as the file's bytes: pretty JSON and a newline.
    pub fn json(&self) -> String {
        let mut text = serde_json::to_string_pretty(&self.document).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The file set of `--out`.
    pub fn outputs(&self, out: &Path) -> Outputs {
        let mut outputs = Outputs::new();
        outputs.add(out, self.json().into_bytes());
        outputs
    }
}
