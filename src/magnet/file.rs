//! The coils file users write: JSON, lengths in millimetres.
//!
//! ```json
//! { "core_gain": 1.0,
//!   "coils": [ { "name": "A", "center_mm": [51.94, 0.0, 0.0], "axis": [1.0, 0.0, 0.0],
//!                "inner_radius_mm": 10.0, "outer_radius_mm": 20.0, "length_mm": 80.0,
//!                "layers": 20, "turns_per_layer": 160, "current_a": 1.0 } ] }
//! ```
//!
//! `center_mm` is the centre of the winding; a single loop is a coil with
//! equal radii, length 0 and one layer of one turn. The optional
//! `"winding"` is `"turns"` (the default: the exact sum over the turns) or
//! `"pack"` (the winding pack as a continuous current density). Unknown
//! keys are errors.

use super::coil::{Coil, CoilSystem, Winding};
use super::driver::{DriverGeometry, FourCoilDriver};
use crate::error::{Error, Result};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A coils file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilsFile {
    /// Gain multiplying the field (1 for air cores).
    #[serde(default = "one")]
    pub core_gain: f64,
    /// How the windings are modelled; left out of the file when `turns`.
    #[serde(default, skip_serializing_if = "is_turns")]
    pub winding: Winding,
    /// The coils.
    pub coils: Vec<CoilEntry>,
}

fn one() -> f64 {
    1.0
}

fn is_turns(w: &Winding) -> bool {
    *w == Winding::Turns
}

/// One coil of a coils file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoilEntry {
    /// Name, for messages.
    pub name: String,
    /// Centre of the winding (mm).
    pub center_mm: [f64; 3],
    /// Axis direction (any length > 0); positive current gives a moment along it.
    pub axis: [f64; 3],
    /// Inner radius of the winding (mm).
    pub inner_radius_mm: f64,
    /// Outer radius of the winding (mm).
    pub outer_radius_mm: f64,
    /// Length of the winding (mm).
    pub length_mm: f64,
    /// Number of layers.
    pub layers: usize,
    /// Turns in each layer.
    pub turns_per_layer: usize,
    /// Current (A).
    pub current_a: f64,
}

impl CoilEntry {
    /// The coil in SI units.
    pub fn coil(&self) -> Coil {
        Coil {
            name: self.name.clone(),
            center: Vector3::from(self.center_mm) / 1e3,
            axis: Vector3::from(self.axis),
            inner_radius: self.inner_radius_mm / 1e3,
            outer_radius: self.outer_radius_mm / 1e3,
            length: self.length_mm / 1e3,
            layers: self.layers,
            turns_per_layer: self.turns_per_layer,
            current: self.current_a,
        }
    }

    fn from_coil(c: &Coil) -> CoilEntry {
        // Metres to millimetres, rounded to the picometre so that 51.94 mm
        // prints as 51.94.
        let mm = |x: f64| (x * 1e12).round() / 1e9;
        CoilEntry {
            name: c.name.clone(),
            center_mm: [mm(c.center.x), mm(c.center.y), mm(c.center.z)],
            axis: c.axis.into(),
            inner_radius_mm: mm(c.inner_radius),
            outer_radius_mm: mm(c.outer_radius),
            length_mm: mm(c.length),
            layers: c.layers,
            turns_per_layer: c.turns_per_layer,
            current_a: c.current,
        }
    }
}

/// Checks the `winding` of a coils file: left out, `"turns"` or `"pack"`.
fn check_winding(name: &str, winding: Option<&serde_json::Value>) -> Result<()> {
    match winding.map(|w| w.as_str()) {
        None | Some(Some("turns" | "pack")) => Ok(()),
        _ => Err(Error::InvalidInput {
            name: name.to_string(),
            message: format!(
                "winding = {}: expected \"turns\" or \"pack\" (or leave it out for \"turns\")",
                winding.map_or(String::new(), |w| w.to_string())
            ),
        }),
    }
}

/// Largest coordinate, radius and length of a coils file (mm): 1 km.
pub const MAX_SIZE_MM: f64 = 1e6;
/// Largest current of a coil, and peak current of a drive (A).
pub const MAX_CURRENT_A: f64 = 1e6;
/// A drive's peak current `I_max` (A): positive (a sign only swaps the
/// coils), at most [`MAX_CURRENT_A`].
pub const PEAK_CURRENT_A: crate::domain::Domain = crate::domain::Domain {
    lo: 0.0,
    hi: MAX_CURRENT_A,
    open_below: true,
    text: "(0, 1e6]",
};
/// Largest core gain.
pub const MAX_CORE_GAIN: f64 = 1e6;

impl CoilEntry {
    /// Checks the coil in the file's own names and units (mm, A): a finite
    /// centre within [`MAX_SIZE_MM`], radii in `[1e-3, 1e6]` mm with the outer
    /// one at least the inner one, a length in `[0, 1e6]` mm, a current in
    /// `[-1e6, 1e6]` A. The turns and the axis are checked by
    /// [`Coil::validate`].
    pub fn validate(&self) -> Result<()> {
        use crate::error::require_within;
        let name = |f: &str| format!("coil {}: {f}", self.name);
        for (i, &c) in self.center_mm.iter().enumerate() {
            require_within(
                &name(&format!("center_mm[{i}]")),
                c,
                -MAX_SIZE_MM,
                MAX_SIZE_MM,
                "[-1e6, 1e6]",
            )?;
        }
        require_within(
            &name("inner_radius_mm"),
            self.inner_radius_mm,
            1e-3,
            MAX_SIZE_MM,
            "[1e-3, 1e6]",
        )?;
        if !(self.outer_radius_mm.is_finite()
            && self.outer_radius_mm >= self.inner_radius_mm
            && self.outer_radius_mm <= MAX_SIZE_MM)
        {
            return Err(Error::invalid(
                name("outer_radius_mm"),
                self.outer_radius_mm,
                format!(
                    "a value in [inner_radius_mm = {}, 1e6]",
                    self.inner_radius_mm
                ),
            ));
        }
        require_within(
            &name("length_mm"),
            self.length_mm,
            0.0,
            MAX_SIZE_MM,
            "[0, 1e6]",
        )?;
        require_within(
            &name("current_a"),
            self.current_a,
            -MAX_CURRENT_A,
            MAX_CURRENT_A,
            "[-1e6, 1e6]",
        )
    }
}

/// `e`, an error of a setting of the file `file`, with the file named
/// before the setting (`coils.json: coil B: axis length = 0 ...`).
fn in_file(file: &str, e: Error) -> Error {
    match e {
        Error::InvalidParameter {
            name,
            value,
            expected,
        } => Error::InvalidParameter {
            name: format!("{file}: {name}"),
            value,
            expected,
        },
        Error::InvalidInput { name, message } => Error::InvalidInput {
            name: format!("{file}: {name}"),
            message,
        },
        other => other,
    }
}

impl CoilsFile {
    /// Checks the core gain (in `(0, 1e6]`) and every coil
    /// ([`CoilEntry::validate`]) in the file's own names and units.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_within("core_gain", self.core_gain, 0.0, MAX_CORE_GAIN, "(0, 1e6]")?;
        self.coils.iter().try_for_each(CoilEntry::validate)
    }

    /// Parses and validates a coils file (a UTF-8 byte-order mark before
    /// it is skipped).
    pub fn from_json(name: &str, text: &str) -> Result<CoilsFile> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let map = crate::fs::json::object(name, "a coils file", text, &[], &["coils"])?;
        check_winding(name, map.get("winding"))?;
        let f: CoilsFile = serde_json::from_str(text).map_err(|e| Error::InvalidInput {
            name: name.to_string(),
            message: e.to_string(),
        })?;
        let checked = f.validate().and_then(|()| f.system().map(|_| ()));
        checked.map_err(|e| in_file(name, e))?;
        Ok(f)
    }

    /// Reads and validates a coils file.
    pub fn from_file(path: &Path) -> Result<CoilsFile> {
        let text = crate::fs::read_input(path)?;
        CoilsFile::from_json(&path.display().to_string(), &text)
    }

    /// The coils in SI units.
    pub fn coils(&self) -> Vec<Coil> {
        self.coils.iter().map(CoilEntry::coil).collect()
    }

    /// The coil system in the file's winding model, validated (the error
    /// names the coil and the field).
    pub fn system(&self) -> Result<CoilSystem> {
        self.system_with(super::pack::DEFAULT_TOLERANCE)
    }

    /// [`CoilsFile::system`] with the winding pack's accuracy `pack_tolerance`
    /// ([`CoilSystem::with_winding`]).
    pub fn system_with(&self, pack_tolerance: f64) -> Result<CoilSystem> {
        if self.coils.is_empty() {
            return Err(Error::InvalidInput {
                name: "coils".into(),
                message: "the file lists no coil".into(),
            });
        }
        CoilSystem::new(&self.coils(), self.core_gain)?.with_winding(self.winding, pack_tolerance)
    }

    /// The pairs of coils whose windings intersect ([`super::clearance`]).
    pub fn intersecting_windings(&self) -> Vec<(String, String)> {
        super::clearance::intersecting_windings(&self.coils())
    }

    /// A warning for every pair of coils whose windings intersect
    /// ([`super::clearance::winding_warnings`]).
    pub fn warnings(&self) -> Vec<String> {
        super::clearance::winding_warnings(&self.coils())
    }

    /// The default four-coil driver with the given currents of coils A, B,
    /// C, D.
    pub fn default_driver(geometry: &DriverGeometry, currents: [f64; 4]) -> CoilsFile {
        CoilsFile {
            core_gain: geometry.core_gain,
            winding: Winding::Turns,
            coils: FourCoilDriver::coils_at(geometry, currents)
                .iter()
                .map(CoilEntry::from_coil)
                .collect(),
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a coils file always serialises")
    }
}
