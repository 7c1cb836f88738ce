//! The default four-coil driver at one instant, and where a field's coils
//! come from, as a user sets them: every setting with its default and its
//! check, once, for every face (`twotail field`, `field-map`, `coils`,
//! Python's `field`).

use super::coil::Winding;
use super::driver::{DriveSignal, FourCoilDriver, Layout};
use super::file::{CoilsFile, PEAK_CURRENT_A};
use super::pack::DEFAULT_TOLERANCE;
use crate::error::{Error, Result};
use std::path::PathBuf;

/// The drive signal of the default four-coil driver at one time (paper
/// Eqs. 11-12): currents `I_A = I_C = I_max sin(phi)`, `I_B = I_D = I_max
/// cos(phi)`, `phi = Omega_z + swing cos(2 pi f t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveInstant {
    /// Heading `Omega_z` (rad), the mean field direction from +y; finite.
    /// Default 0.
    pub omega_z_rad: f64,
    /// Drive frequency `f` (Hz), in `[0, 1e6]` (0: a still field).
    /// Default 1.
    pub frequency_hz: f64,
    /// Time `t` (s); finite, with `2 pi f t` finite. Default 0.
    pub time_s: f64,
    /// Peak current `I_max` (A), in [`PEAK_CURRENT_A`]. Default 1.
    pub imax_a: f64,
    /// Swing of the field direction (rad), in a robot's
    /// [`crate::domain::SWING_RAD`]. Default pi/4.
    pub swing_rad: f64,
}

impl Default for DriveInstant {
    fn default() -> Self {
        let signal = DriveSignal::default();
        DriveInstant {
            omega_z_rad: signal.heading,
            frequency_hz: signal.frequency,
            time_s: 0.0,
            imax_a: 1.0,
            swing_rad: signal.swing,
        }
    }
}

impl DriveInstant {
    /// The drive signal.
    pub fn signal(&self) -> DriveSignal {
        DriveSignal {
            frequency: self.frequency_hz,
            swing: self.swing_rad,
            heading: self.omega_z_rad,
        }
    }

    /// Checks every setting; the error names it (`omega_z_rad`,
    /// `frequency_hz`, `swing_rad`, `imax_a`, `time_s`).
    pub fn validate(&self) -> Result<()> {
        crate::domain::HEADING_RAD.check("omega_z_rad", self.omega_z_rad)?;
        self.signal().validate()?;
        PEAK_CURRENT_A.check("imax_a", self.imax_a)?;
        if !self.time_s.is_finite() {
            return Err(Error::invalid("time_s", self.time_s, "a finite value"));
        }
        if !(2.0 * std::f64::consts::PI * self.frequency_hz * self.time_s).is_finite() {
            return Err(Error::InvalidInput {
                name: "time_s".into(),
                message: format!(
                    "the phase 2 pi f t of the frequency {} Hz and the time {} s overflows: expected a finite product",
                    self.frequency_hz, self.time_s
                ),
            });
        }
        Ok(())
    }

    /// The four coils' currents (A), checked first.
    pub fn currents(&self) -> Result<[f64; 4]> {
        self.validate()?;
        Ok(FourCoilDriver::currents(
            &self.signal(),
            self.imax_a,
            self.time_s,
        ))
    }
}

/// A drive as a face takes it: each setting given or left to
/// [`DriveInstant::default`]'s. With the `cli` feature, also the command
/// line's flags (the help texts quote the defaults and ranges).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct DriveSettings {
    /// Heading `Omega_z` (rad).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "RAD",
            help = "Heading Omega_z (rad), the mean field direction from +y, in [-1e3, 1e3] [default: 0]"
        )
    )]
    pub omega_z_rad: Option<f64>,
    /// Drive frequency (Hz).
    #[cfg_attr(
        feature = "cli",
        arg(
            long = "freq",
            value_name = "HZ",
            help = "Drive frequency f (Hz), in [0, 1e6] (0: a still field) [default: 1]"
        )
    )]
    pub frequency_hz: Option<f64>,
    /// Time (s).
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "S", help = "Time t (s) [default: 0]")
    )]
    pub time_s: Option<f64>,
    /// Peak current (A).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "A",
            help = "Peak current I_max (A), in (0, 1e6] [default: 1]"
        )
    )]
    pub imax_a: Option<f64>,
    /// Swing of the field direction (rad).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "RAD",
            help = "Swing of the field direction (rad), in [1e-6, pi/2] as a robot's drive.swing_rad [default: pi/4]"
        )
    )]
    pub swing_rad: Option<f64>,
}

impl DriveSettings {
    /// The settings given over the defaults, or `None` if none is given
    /// (a coils file takes no drive, so "none given" differs from "the
    /// defaults given").
    pub fn given(&self) -> Option<DriveInstant> {
        let all = [
            self.omega_z_rad,
            self.frequency_hz,
            self.time_s,
            self.imax_a,
            self.swing_rad,
        ];
        all.iter().any(Option::is_some).then(|| self.drive())
    }

    /// The settings given over [`DriveInstant::default`].
    pub fn drive(&self) -> DriveInstant {
        let d = DriveInstant::default();
        DriveInstant {
            omega_z_rad: self.omega_z_rad.unwrap_or(d.omega_z_rad),
            frequency_hz: self.frequency_hz.unwrap_or(d.frequency_hz),
            time_s: self.time_s.unwrap_or(d.time_s),
            imax_a: self.imax_a.unwrap_or(d.imax_a),
            swing_rad: self.swing_rad.unwrap_or(d.swing_rad),
        }
    }
}

/// Where the coils of a field come from: a coils file (with its own
/// currents) or a named layout driven at an instant, and the winding model.
/// With the `cli` feature, also the command line's flags (but the drive).
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct CoilSource {
    /// A coils file (JSON, `twotail coils`); `None` for the layout.
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "FILE",
            conflicts_with = "layout",
            help = "Coils file (JSON, see `twotail coils`) [default: the four coils of --layout]"
        )
    )]
    pub coils: Option<PathBuf>,
    /// The layout of the four coils without a coils file. Default
    /// iron-core.
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_enum,
            help = "The layout of the four coils, when there is no --coils file [default: iron-core]"
        )
    )]
    pub layout: Option<Layout>,
    /// The winding model. Default the coils file's, else turns.
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_enum,
            help = "The winding model [default: the coils file's, else turns]"
        )
    )]
    pub winding: Option<Winding>,
    /// The drive of the layout; a coils file has its own currents, so
    /// this must be `None` with one. Default [`DriveInstant::default`].
    #[cfg_attr(feature = "cli", arg(skip))]
    pub drive: Option<DriveInstant>,
}

impl CoilSource {
    /// These coils driven by `signal`: a layout at the settings given
    /// ([`DriveSettings::given`]; none given, none set, as a coils file
    /// needs).
    pub fn driven_by(&self, signal: &DriveSettings) -> CoilSource {
        CoilSource {
            drive: signal.given(),
            ..self.clone()
        }
    }

    /// The layout named, or the default one.
    pub fn layout(&self) -> Layout {
        self.layout.unwrap_or_default()
    }

    /// The drive of the layout, or the default one.
    pub fn drive(&self) -> DriveInstant {
        self.drive.unwrap_or_default()
    }

    /// The coils: the file read, or the layout at the drive's currents, in
    /// the winding model asked for.
    ///
    /// # Errors
    /// A coils file together with a layout or a drive (`coils`), a bad
    /// drive ([`DriveInstant::validate`]), or the file's own errors.
    pub fn file(&self) -> Result<CoilsFile> {
        match self.coils {
            Some(_) => self.file_at([0.0; 4]),
            None => self.file_at(self.drive().currents()?),
        }
    }

    /// [`CoilSource::file`] with the layout's coils at `currents` (A), not
    /// at the drive's: for a caller that drives them itself.
    pub fn file_at(&self, currents: [f64; 4]) -> Result<CoilsFile> {
        let mut file = match &self.coils {
            Some(path) => {
                let what = match (self.layout.is_some(), self.drive.is_some()) {
                    (true, _) => Some("a layout"),
                    (false, true) => {
                        Some("a drive (heading, frequency, time, peak current, swing)")
                    }
                    _ => None,
                };
                if let Some(what) = what {
                    return Err(Error::InvalidInput {
                        name: "coils".into(),
                        message: format!(
                            "the coils file has its own coils and currents: {what} applies to a layout only"
                        ),
                    });
                }
                CoilsFile::from_file(path)?
            }
            None => CoilsFile::default_driver(&self.layout().geometry(), currents),
        };
        if let Some(w) = self.winding {
            file.winding = w;
        }
        Ok(file)
    }
}

/// The accuracy of the winding pack's quadrature for `file`: `given`, or
/// [`DEFAULT_TOLERANCE`]. A tolerance is refused unless the winding is the
/// pack, which it sets.
pub fn pack_tolerance(file: &CoilsFile, given: Option<f64>) -> Result<f64> {
    match given {
        Some(_) if file.winding != Winding::Pack => Err(Error::InvalidInput {
            name: "tolerance".into(),
            message: "it sets the winding pack's accuracy: use it with winding pack (or a coils file with \"winding\": \"pack\")".into(),
        }),
        Some(t) => Ok(t),
        None => Ok(DEFAULT_TOLERANCE),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_instant_is_the_papers_drive_at_one_amp() {
        let d = DriveInstant::default();
        assert_eq!(
            (d.omega_z_rad, d.frequency_hz, d.time_s, d.imax_a),
            (0.0, 1.0, 0.0, 1.0)
        );
        assert_eq!(d.swing_rad, std::f64::consts::FRAC_PI_4);
        // phi = pi/4 at t = 0: I_A = I_C = sin, I_B = I_D = cos.
        let i = d.currents().unwrap();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for (got, want) in i.iter().zip([s, s, s, s]) {
            assert!((got - want).abs() < 1e-15, "{i:?}");
        }
    }

    #[test]
    fn each_bad_setting_is_named() {
        let bad = |f: fn(&mut DriveInstant)| {
            let mut d = DriveInstant::default();
            f(&mut d);
            match d.validate().unwrap_err() {
                Error::InvalidParameter { name, .. } | Error::InvalidInput { name, .. } => name,
                other => panic!("{other}"),
            }
        };
        assert_eq!(bad(|d| d.omega_z_rad = f64::NAN), "omega_z_rad");
        assert_eq!(bad(|d| d.frequency_hz = -1.0), "frequency_hz");
        assert_eq!(bad(|d| d.swing_rad = 2.0), "swing_rad");
        assert_eq!(bad(|d| d.imax_a = 0.0), "imax_a");
        assert_eq!(bad(|d| d.time_s = f64::INFINITY), "time_s");
        assert_eq!(
            bad(|d| {
                d.frequency_hz = 1e6;
                d.time_s = 1e303;
            }),
            "time_s"
        );
    }

    #[test]
    fn a_coils_file_takes_no_layout_or_drive_and_a_tolerance_needs_the_pack() {
        let with = |layout, drive| CoilSource {
            coils: Some("c.json".into()),
            layout,
            winding: None,
            drive,
        };
        for source in [
            with(Some(Layout::IronCore), None),
            with(None, Some(DriveInstant::default())),
        ] {
            let e = source.file().unwrap_err();
            assert!(e.is_input_error() && e.to_string().contains("coils"), "{e}");
        }
        let file = CoilSource::default().file().unwrap();
        assert_eq!(file.winding, Winding::Turns);
        assert!(pack_tolerance(&file, Some(1e-8)).is_err());
        assert_eq!(pack_tolerance(&file, None).unwrap(), DEFAULT_TOLERANCE);
        let pack = CoilSource {
            winding: Some(Winding::Pack),
            ..CoilSource::default()
        };
        assert_eq!(
            pack_tolerance(&pack.file().unwrap(), Some(1e-8)).unwrap(),
            1e-8
        );
    }
}
