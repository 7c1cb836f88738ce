//! A discrimination study as a face states it ([`DiscriminateRequest`]):
//! the files given or the paper's data, the lists as typed; turned into a
//! [`DiscriminateSpec`] here once.

use super::DiscriminateSpec;
use crate::data::experiment::paper;
use crate::data::geometry::Geometry;
use crate::data::measured::Measured;
use crate::data::parameter::Parameter;
use crate::data::robots;
use crate::error::{Error, Result};
use crate::hydro::Hydrodynamics;
use crate::model::{Model, TimeDomain};
use crate::plot::{PictureFormat, PictureSize};
use crate::study::fit::SdMeaning;
use crate::study::predict::Predictor;
use crate::study::produced_by::ProducedBy;
use std::path::PathBuf;

/// The parameters of the robot's tails, head and fluid a fit can vary:
/// the pairs of [`SetChoice::All`] are drawn from these.
pub const FITTABLE: [Parameter; 10] = [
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
];

/// Where the near-wall fits start (um above the wall): above the closest
/// both heads allow (24.68 um for Figure 2a's, 32.91 um for Figure 5's).
pub const DEFAULT_WALL_START_UM: f64 = 40.0;

/// The speeds' sds (um/s) the joint fits assume when the data's own are
/// assumed (the paper gives none for Figure 5).
pub const DEFAULT_SPEED_SDS_UM_S: [f64; 3] = [2.0, 5.0, 10.0];

/// The parameter sets of a study.
#[derive(Debug, Clone, PartialEq)]
pub enum SetChoice {
    /// The radius alone and every pair of [`FITTABLE`] (46 sets).
    All,
    /// The four sets of the paper comparison: the radius; the radius and
    /// the long tail's radius; the radius and the moment; the radius and
    /// the wall distance.
    Paper,
    /// A quick subset: the radius; the radius and the moment.
    Quick,
    /// Sets as listed.
    Listed(Vec<Vec<Parameter>>),
}

impl SetChoice {
    /// `all`, `paper`, `quick` or a comma-separated list of sets, each of
    /// parameters joined by `+` (`radius_um,radius_um+viscosity_pa_s`);
    /// `flag` names the setting in errors.
    ///
    /// # Errors
    /// An unknown parameter, the ratio, a parameter twice in a set, a set
    /// listed twice, an empty item.
    pub fn parse(flag: &str, text: &str) -> Result<SetChoice> {
        match text.trim() {
            "all" => return Ok(SetChoice::All),
            "paper" => return Ok(SetChoice::Paper),
            "quick" => return Ok(SetChoice::Quick),
            _ => {}
        }
        let mut sets: Vec<Vec<Parameter>> = Vec::new();
        for item in text.split(',') {
            let set = parse_set(flag, item)?;
            let same =
                |s: &&Vec<Parameter>| s.len() == set.len() && set.iter().all(|p| s.contains(p));
            if sets.iter().any(|s| same(&s)) {
                return Err(Error::input(
                    flag,
                    format!("'{}' is listed twice", item.trim()),
                ));
            }
            sets.push(set);
        }
        Ok(SetChoice::Listed(sets))
    }

    /// The sets, in a fixed order.
    pub fn sets(&self) -> Vec<Vec<Parameter>> {
        use Parameter::{LongRadiusUm, MagneticMomentAM2, RadiusUm, WallDistanceUm};
        match self {
            SetChoice::All => {
                let mut out = vec![vec![RadiusUm]];
                for (i, &a) in FITTABLE.iter().enumerate() {
                    out.extend(FITTABLE[i + 1..].iter().map(|&b| vec![a, b]));
                }
                out
            }
            SetChoice::Paper => vec![
                vec![RadiusUm],
                vec![RadiusUm, LongRadiusUm],
                vec![RadiusUm, MagneticMomentAM2],
                vec![RadiusUm, WallDistanceUm],
            ],
            SetChoice::Quick => vec![vec![RadiusUm], vec![RadiusUm, MagneticMomentAM2]],
            SetChoice::Listed(sets) => sets.clone(),
        }
    }
}

/// One set `a+b` of the list of `flag`.
fn parse_set(flag: &str, item: &str) -> Result<Vec<Parameter>> {
    if item.trim().is_empty() {
        return Err(Error::input(flag, "an empty item in the list"));
    }
    let mut set = Vec::new();
    for name in item.split('+') {
        let p = Parameter::parse(flag, name)?;
        if !FITTABLE.contains(&p) {
            let names = FITTABLE.map(Parameter::name).join(", ");
            let why = format!("'{p}' cannot be fitted here: expected one of {names}");
            return Err(Error::input(flag, why));
        }
        if set.contains(&p) {
            return Err(Error::input(
                flag,
                format!("'{p}' appears twice in '{}'", item.trim()),
            ));
        }
        set.push(p);
    }
    Ok(set)
}

/// A study as a face states it: each `None` is the paper's default. Under
/// the `cli` feature it is also the command line's flags (their help is
/// the field's doc).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct DiscriminateRequest {
    /// The robot of the reversal frequencies. Default the Figure 2a robot.
    #[cfg_attr(feature = "cli", command(flatten))]
    pub config: robots::RobotChoice,
    /// Robot for the speeds: a robot file or a shipped robot's name; default: figure5.
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE|NAME"))]
    pub speeds_config: Option<PathBuf>,
    /// Measured reversal frequencies (ratio,reversal_hz,sd_hz, optionally ratio_sd); default:
    /// Figure 6.
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE", value_parser = measured_file))]
    pub reversals: Option<Measured>,
    /// Measured speeds (ratio,frequency_hz,velocity_um_s,sd_um_s); default: Figure 5.
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE", value_parser = measured_file))]
    pub speeds: Option<Measured>,
    /// The model: steady, or nonlinear (the time-domain one: about 20 s a fit at 20 segments,
    /// where the steady model's full study takes 0.06 s a fit on two cores: give a few --sets).
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "MODEL", default_value = "steady")
    )]
    pub model: String,
    /// Segments per tail of the time-domain model, in [2, 400] [default: 24].
    #[cfg_attr(feature = "cli", arg(long, value_name = "N"))]
    pub segments: Option<usize>,
    /// Geometry hypotheses, comma-separated: fixed-short, fixed-long, fixed-total, explicit.
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "LIST",
            default_value = "fixed-short,fixed-long,fixed-total"
        )
    )]
    pub geometry: String,
    /// Parameter sets: all (the radius and every pair of the fittable tail, head and fluid
    /// parameters), paper (the four sets of the README), quick (the radius; the radius and
    /// the moment) or sets like radius_um,radius_um+viscosity_pa_s.
    #[cfg_attr(feature = "cli", arg(long, value_name = "SETS", default_value = "all"))]
    pub sets: String,
    /// Fluids, comma-separated: unbounded, near-wall.
    #[cfg_attr(
        feature = "cli",
        arg(
            long = "fluid",
            value_name = "LIST",
            default_value = "unbounded,near-wall"
        )
    )]
    pub fluids: String,
    /// Hydrodynamics of the steady model, comma-separated: rft, nonlocal (every body's flow on
    /// every other, exact wall images: about 30 s a fit of one parameter on two cores, against
    /// the milliseconds of rft; give --sets quick and few --geometry with it).
    #[cfg_attr(
        feature = "cli",
        arg(long = "hydro", value_name = "LIST", default_value = "rft")
    )]
    pub hydros: String,
    /// Where the near-wall fits start (um above the wall).
    #[cfg_attr(feature = "cli", arg(long, value_name = "UM", default_value_t = DEFAULT_WALL_START_UM))]
    pub wall_start_um: f64,
    /// The speeds' sds (um/s) of the joint fits, comma-separated [default: 2,5,10 if the
    /// data's are assumed, else the data's own].
    #[cfg_attr(
        feature = "cli",
        arg(long = "speed-sd-um-s", value_name = "LIST", value_delimiter = ',')
    )]
    pub speed_sds_um_s: Option<Vec<f64>>,
    /// Skip the leave-one-out refits.
    #[cfg_attr(
        feature = "cli",
        arg(long = "no-loo", action = clap::ArgAction::SetFalse)
    )]
    pub leave_one_out: bool,
    /// What the sds of the data stand for: spread (as given) or mean (sd / sqrt(n)).
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "MEANING", default_value = "spread", value_parser = sd_meaning)
    )]
    pub sd: SdMeaning,
    /// Format of the pictures.
    #[cfg_attr(feature = "cli", arg(long = "format", value_enum, default_value_t = PictureFormat::Svg))]
    pub picture_format: PictureFormat,
    /// Size of the pictures.
    #[cfg_attr(feature = "cli", command(flatten))]
    pub picture_size: PictureSize,
}

/// A measurement file named on the command line.
#[cfg(feature = "cli")]
fn measured_file(text: &str) -> std::result::Result<Measured, std::convert::Infallible> {
    Ok(Measured::File(text.into()))
}

/// `--sd` as typed.
#[cfg(feature = "cli")]
fn sd_meaning(text: &str) -> Result<SdMeaning> {
    SdMeaning::parse("sd", text)
}

impl Default for DiscriminateRequest {
    fn default() -> Self {
        DiscriminateRequest {
            config: robots::RobotChoice::default(),
            speeds_config: None,
            reversals: None,
            speeds: None,
            model: "steady".into(),
            segments: None,
            geometry: "fixed-short,fixed-long,fixed-total".into(),
            sets: "all".into(),
            fluids: "unbounded,near-wall".into(),
            hydros: "rft".into(),
            wall_start_um: DEFAULT_WALL_START_UM,
            speed_sds_um_s: None,
            leave_one_out: true,
            sd: SdMeaning::Spread,
            picture_format: PictureFormat::default(),
            picture_size: PictureSize::default(),
        }
    }
}

/// The fluids of the list `text`: `false` unbounded, `true` near the wall.
fn parse_fluids(text: &str) -> Result<Vec<bool>> {
    let mut out = Vec::new();
    for item in text.split(',') {
        let near = match item.trim() {
            "unbounded" => false,
            "near-wall" => true,
            other => {
                let why = format!("'{other}': expected unbounded, near-wall or both");
                return Err(Error::input("fluid", why));
            }
        };
        if out.contains(&near) {
            return Err(Error::input(
                "fluid",
                format!("'{}' is listed twice", item.trim()),
            ));
        }
        out.push(near);
    }
    Ok(out)
}

/// The hydrodynamics of the list `text`, each once; nonlocal only with the
/// steady `model`.
fn parse_hydros(text: &str, model: &Model) -> Result<Vec<Hydrodynamics>> {
    let mut out = Vec::new();
    for item in text.split(',') {
        let hydro: Hydrodynamics = item.trim().parse()?;
        if out.contains(&hydro) {
            return Err(Error::input("hydro", format!("'{hydro}' is listed twice")));
        }
        if hydro == Hydrodynamics::Nonlocal && !model.is_steady() {
            let why = "nonlocal needs model steady (the time-domain model has rft only)";
            return Err(Error::input("hydro", why));
        }
        out.push(hydro);
    }
    Ok(out)
}

/// The model called `name`, the time-domain one with `segments` per tail.
fn parse_model(name: &str, segments: usize) -> Result<Model> {
    let models = crate::study::compare::parse_models("model", name, segments)?;
    match models.as_slice() {
        [one] => Ok(*one),
        _ => Err(Error::input(
            "model",
            format!("'{name}': expected one model, steady or nonlinear"),
        )),
    }
}

impl DiscriminateRequest {
    /// The study's specification: robots and data read (or the paper's),
    /// lists parsed, every variant checked.
    ///
    /// # Errors
    /// A bad robot, data file, list or setting, named as the request's
    /// fields.
    pub fn spec(&self) -> Result<DiscriminateSpec> {
        self.spec_with(self.config.robot()?, self.config.label())
    }

    /// [`Self::spec`] with the reversals' robot given (a face that holds
    /// it, not its file), `config` ignored; `label` is what the outputs
    /// record as the robot (`None`: the default robot).
    ///
    /// # Errors
    /// As [`Self::spec`].
    pub fn spec_with(
        &self,
        reference: crate::robot::Robot,
        label: Option<String>,
    ) -> Result<DiscriminateSpec> {
        let speeds = match &self.speeds {
            Some(m) => m.speeds()?,
            None => paper::figure5_speeds(),
        };
        let reversals = match &self.reversals {
            Some(m) => m.reversals()?.rows,
            None => paper::figure6_reversals().rows,
        };
        let segments = self.segments.unwrap_or(TimeDomain::default().segments);
        let model = parse_model(&self.model, segments)?;
        let sds = match &self.speed_sds_um_s {
            Some(v) => v.clone(),
            None if speeds.sd_assumed() => DEFAULT_SPEED_SDS_UM_S.to_vec(),
            None => Vec::new(),
        };
        check_sds(&sds)?;
        if !(self.wall_start_um.is_finite() && self.wall_start_um > 0.0) {
            return Err(Error::invalid(
                "wall_start_um",
                self.wall_start_um,
                "> 0 um",
            ));
        }
        let speed_robot = match &self.speeds_config {
            Some(p) => robots::resolve("speeds_config", p)?.robot()?,
            None => robots::named("figure5")?,
        };
        let spec = DiscriminateSpec {
            reference,
            speed_robot,
            reversals,
            speed_sd_assumed: speeds.sd_assumed(),
            speeds: speeds.rows,
            predictor: Predictor::new(model),
            geometries: Geometry::parse_list("geometry", &self.geometry)?,
            sets: SetChoice::parse("sets", &self.sets)?.sets(),
            fluids: parse_fluids(&self.fluids)?,
            hydros: parse_hydros(&self.hydros, &model)?,
            wall_start_um: self.wall_start_um,
            speed_sds_um_s: sds,
            leave_one_out: self.leave_one_out,
            sd: self.sd,
            picture_format: self.picture_format,
            picture_size: self.picture_size,
            labels: self.labels(label, segments),
        };
        spec.validate()?;
        Ok(spec)
    }

    /// What the outputs record as the request.
    fn labels(&self, robot: Option<String>, segments: usize) -> ProducedBy {
        let label = self.speeds_config.as_deref().map(robots::label_of);
        let labels = ProducedBy::new(robot)
            .with("speeds_config", label)
            .with("model", &self.model)
            .with("segments", segments)
            .with("geometry", &self.geometry)
            .with("sets", &self.sets)
            .with("fluid", &self.fluids)
            .with("leave_one_out", self.leave_one_out);
        // Left out at its default, so that earlier outputs keep their bytes.
        if self.hydros == "rft" {
            labels
        } else {
            labels.with("hydro", &self.hydros)
        }
    }
}

/// Each assumed speed sd must be a finite positive number, listed once.
fn check_sds(sds: &[f64]) -> Result<()> {
    for (i, &sd) in sds.iter().enumerate() {
        if !(sd.is_finite() && sd > 0.0) {
            return Err(Error::invalid("speed_sd_um_s", sd, "> 0 um/s"));
        }
        if sds[..i].contains(&sd) {
            return Err(Error::input(
                "speed_sd_um_s",
                format!("{sd} is listed twice"),
            ));
        }
    }
    Ok(())
}

/// The path of a measurement file, if the table is one.
fn file_of(m: Option<&Measured>) -> Option<&std::path::Path> {
    match m {
        Some(Measured::File(p)) => Some(p),
        _ => None,
    }
}

impl DiscriminateRequest {
    /// The files the study reads, named as the request's fields (a face
    /// renames them with [`crate::fs::files::Files::named_by`] first).
    pub fn inputs(&self, files: crate::fs::files::Files) -> crate::fs::files::Files {
        files
            .input("config", self.config.file())
            .input(
                "speeds_config",
                robots::file_of(self.speeds_config.as_deref()),
            )
            .input("reversals", file_of(self.reversals.as_ref()))
            .input("speeds", file_of(self.speeds.as_ref()))
    }
}
