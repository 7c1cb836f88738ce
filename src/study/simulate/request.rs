//! What a face asks of a simulation ([`SimulateRequest`]), defaulted,
//! checked and assembled here once, and what it gets back
//! ([`Simulated`]): the run, its summary, the line to print and the files.

use super::{Drive, PeriodicRun, ScheduleRun, Simulation, shapes_csv, trajectory_csv};
use crate::error::{Error, Result};
use crate::fs::Outputs;
use crate::fs::files::Files;
use crate::magnet::instant::CoilSource;
use crate::magnet::schedule::DriveSchedule;
use crate::model::TimeDomain;
use crate::plot::PictureSize;
use crate::robot::Robot;
use std::path::PathBuf;

/// The field a face names: the ideal uniform one, or the four coils, exact
/// or expanded about the centre.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum DriveKind {
    /// Uniform field of constant magnitude (docs/model.md section 3).
    #[default]
    Ideal,
    /// The four-coil electromagnet: its field and gradient at the head at every evaluation, with the
    /// gradient force.
    Coils,
    /// The four coils expanded to second order about the workspace centre (valid within 2 mm): fast.
    CoilsTaylor,
}

impl std::str::FromStr for DriveKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<DriveKind> {
        match s {
            "ideal" => Ok(DriveKind::Ideal),
            "coils" => Ok(DriveKind::Coils),
            "coils-taylor" => Ok(DriveKind::CoilsTaylor),
            other => Err(Error::input(
                "drive",
                format!("'{other}' is not a drive: expected ideal, coils or coils-taylor"),
            )),
        }
    }
}

impl DriveKind {
    /// The drive of this kind, with the coils of `source` (a coils file or
    /// a layout, and the winding) for a coil drive. The coils are driven by
    /// the currents of paper Eqs. 11-12 scaled to the robot's field, not by
    /// a coils file's own currents.
    ///
    /// # Errors
    /// A coil setting with the ideal drive (named `coils`, `layout` or
    /// `winding`), or coils that are not a four-coil driver (named by the
    /// coils file, or `layout`).
    pub fn drive(self, source: &CoilSource) -> Result<Drive> {
        if self == DriveKind::Ideal {
            let given = [
                ("coils", source.coils.is_some()),
                ("layout", source.layout.is_some()),
                ("winding", source.winding.is_some()),
            ];
            if let Some((name, _)) = given.iter().find(|(_, set)| *set) {
                let why = "it describes the coils: use it with the drive coils or coils-taylor";
                return Err(Error::input(*name, why));
            }
            return Ok(Drive::Ideal);
        }
        let file = source.file_at([1.0; 4])?;
        let coils = super::CoilDrive {
            coils: file.coils(),
            core_gain: file.core_gain,
            winding: file.winding,
        };
        // The coils file at fault, or the layout.
        let name = source
            .coils
            .as_ref()
            .map_or("layout".into(), |p| p.display().to_string());
        coils
            .driver()
            .map_err(|e| Error::input(name, e.to_string()))?;
        Ok(match self {
            DriveKind::Coils => Drive::Coils(coils),
            _ => Drive::CoilsTaylor(coils),
        })
    }
}

/// A simulation as a face states it: each `None` is the library's default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulateRequest {
    /// The robot.
    pub robot: Robot,
    /// Its length ratio instead of its own, in [1, 100].
    pub ratio: Option<f64>,
    /// The drive frequency (Hz), in (0, 1e4]: run to the periodic state
    /// (or `periods` periods). Exactly one of this and `schedule`.
    pub frequency_hz: Option<f64>,
    /// A drive schedule, run segment after segment.
    pub schedule: Option<DriveSchedule>,
    /// Exactly this many periods at `frequency_hz`, in [2, 100000].
    /// Default: until the mean velocity has converged.
    pub periods: Option<usize>,
    /// Segments per tail. Default [`TimeDomain::default`]'s.
    pub segments: Option<usize>,
    /// Relative tolerance of the integration. Default
    /// [`TimeDomain::default`]'s.
    pub rel_tol: Option<f64>,
    /// The field.
    pub drive: DriveKind,
    /// The coils of a coil drive (their `drive` must be `None`).
    pub coils: CoilSource,
}

/// The files of a simulation a face asks for; `None` writes nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulateFiles {
    /// The trajectory CSV `time_s,x_um,y_um,head_angle_rad`.
    pub trajectory: Option<PathBuf>,
    /// The shapes of the last period, `time_s,tail,node,x_um,y_um`.
    pub shapes: Option<PathBuf>,
    /// The summary JSON.
    pub summary: Option<PathBuf>,
    /// The strobe picture, SVG or PNG (fixed frequency only).
    pub picture: Option<PathBuf>,
    /// Its size.
    pub picture_size: PictureSize,
}

impl SimulateFiles {
    /// Fails unless every file can be written, none replaces one of
    /// `inputs` or another, and the picture's size is valid (names `out`,
    /// `shapes`, `summary`, `plot`).
    pub fn check(&self, inputs: Files) -> Result<()> {
        let named = [
            ("out", &self.trajectory),
            ("shapes", &self.shapes),
            ("summary", &self.summary),
        ];
        let mut files = inputs;
        for (name, path) in named {
            files = files.output(name, path.as_deref());
        }
        if let Some(p) = &self.picture {
            crate::fs::check_picture("plot", p)?;
        }
        self.picture_size.validate()?;
        files.output("plot", self.picture.as_deref()).check()
    }
}

/// The run of a simulation: at one frequency or along a schedule.
#[derive(Debug, Clone)]
pub enum SimulatedRun {
    /// To the periodic state at one frequency.
    Periodic(Box<PeriodicRun>),
    /// Along a schedule.
    Schedule(ScheduleRun),
}

/// A simulation done: the run, its summary (the summary file's content),
/// the text a face prints, and the files asked for, in memory.
#[derive(Debug, Clone)]
pub struct Simulated {
    /// The run.
    pub run: SimulatedRun,
    /// The summary (`simulate --summary`).
    pub summary: serde_json::Value,
    /// The text the command line prints.
    pub report: String,
    /// The files asked for, the trajectory (the main output) first.
    pub outputs: Outputs,
}

impl Simulated {
    /// The trajectory `[t, x, y, theta]` (SI) at the start and after every
    /// accepted step.
    pub fn trajectory(&self) -> &[[f64; 4]] {
        match &self.run {
            SimulatedRun::Periodic(r) => &r.trajectory,
            SimulatedRun::Schedule(r) => &r.trajectory,
        }
    }
}

impl SimulateRequest {
    /// The simulation of the request, its defaults filled in and checked.
    ///
    /// # Errors
    /// A bad ratio (named `ratio`), setting or drive, both or neither of a
    /// frequency and a schedule (`frequency_hz`), periods with a schedule
    /// (`periods`).
    pub fn simulation(&self) -> Result<Simulation> {
        let mut robot = self.robot.clone();
        if let Some(r) = self.ratio {
            robot.tails.ratio = r;
            robot
                .validate()
                .map_err(|e| Error::input("ratio", e.to_string()))?;
        }
        let d = TimeDomain::default();
        let sim = Simulation {
            robot,
            settings: TimeDomain {
                segments: self.segments.unwrap_or(d.segments),
                rel_tol: self.rel_tol.unwrap_or(d.rel_tol),
                ..d
            },
            drive: self.drive.drive(&self.coils)?,
        };
        sim.validate()?;
        match (self.frequency_hz, &self.schedule) {
            (Some(f), None) => {
                sim.periodic(f, self.periods)?;
            }
            (None, Some(_)) if self.periods.is_some() => {
                let why = "applies to a fixed frequency, not to a schedule";
                return Err(Error::input("periods", why));
            }
            (None, Some(_)) => {}
            _ => {
                let why = "give either a frequency or a schedule";
                return Err(Error::input("frequency_hz", why));
            }
        }
        Ok(sim)
    }

    /// Runs `sim`, this request's simulation
    /// ([`SimulateRequest::simulation`], made once so that a face can check
    /// it and warn before the run), and assembles the files of `files`.
    ///
    /// # Errors
    /// Neither a frequency nor a schedule (`frequency_hz`), a picture with
    /// a schedule (`plot`), and the run's own failures.
    pub fn run(&self, sim: &Simulation, files: &SimulateFiles) -> Result<Simulated> {
        self.run_watched(sim, files, &crate::progress::Silent)
    }

    /// [`Self::run`], a fixed-frequency run reporting its periods to
    /// `progress` ([`Simulation::run_watched`]).
    ///
    /// # Errors
    /// As [`Self::run`].
    pub fn run_watched(
        &self,
        sim: &Simulation,
        files: &SimulateFiles,
        progress: &dyn crate::progress::Progress,
    ) -> Result<Simulated> {
        match (&self.schedule, self.frequency_hz) {
            (Some(schedule), _) => {
                if files.picture.is_some() || files.shapes.is_some() {
                    let why = "the strobe's shapes and picture need a fixed frequency";
                    return Err(Error::input("plot", why));
                }
                let run = sim.run_schedule(schedule)?;
                schedule_outputs(run, schedule, files)
            }
            (None, Some(f)) => {
                let strobe = files.shapes.is_some() || files.picture.is_some();
                let run = sim.run_watched(f, self.periods, strobe, progress)?;
                periodic_outputs(run, sim, f, files)
            }
            (None, None) => Err(Error::input(
                "frequency_hz",
                "give either a frequency or a schedule",
            )),
        }
    }
}

/// The summary JSON as `simulate --summary` writes it: pretty, without a
/// final newline.
fn summary_bytes(doc: &serde_json::Value) -> Vec<u8> {
    serde_json::to_string_pretty(doc)
        .expect("a JSON value always serialises")
        .into_bytes()
}

/// A periodic run's result and files: trajectory, shapes, picture, summary.
fn periodic_outputs(
    run: PeriodicRun,
    sim: &Simulation,
    frequency: f64,
    files: &SimulateFiles,
) -> Result<Simulated> {
    let summary = run.summary_json(sim, frequency);
    let mut outputs = Outputs::new();
    if let Some(p) = &files.trajectory {
        outputs.add(p, trajectory_csv(&run.trajectory)?.into_bytes());
    }
    if let Some(p) = &files.shapes {
        outputs.add(p, shapes_csv(&run.strobe).into_bytes());
    }
    #[cfg(feature = "plot")]
    if let Some(p) = &files.picture {
        let bytes = crate::plot::render(p, files.picture_size, |file| {
            super::draw_strobe(file, &run, &sim.robot, frequency)
        })?;
        outputs.add(p, bytes);
    }
    if let Some(p) = &files.summary {
        outputs.add(p, summary_bytes(&summary));
    }
    Ok(Simulated {
        report: run.report() + &outputs.wrote(),
        run: SimulatedRun::Periodic(Box::new(run)),
        summary,
        outputs,
    })
}

/// A schedule run's result and files: trajectory, summary.
fn schedule_outputs(
    run: ScheduleRun,
    schedule: &DriveSchedule,
    files: &SimulateFiles,
) -> Result<Simulated> {
    let summary = run.summary_json(schedule);
    let mut outputs = Outputs::new();
    if let Some(p) = &files.trajectory {
        outputs.add(p, trajectory_csv(&run.trajectory)?.into_bytes());
    }
    if let Some(p) = &files.summary {
        outputs.add(p, summary_bytes(&summary));
    }
    let report = format!(
        "{}{} steps in {:.2} s\n{}",
        run.table(schedule),
        run.info.steps,
        run.elapsed_s,
        outputs.wrote()
    );
    Ok(Simulated {
        run: SimulatedRun::Schedule(run),
        summary,
        report,
        outputs,
    })
}
