//! The explorer's questions (`twotail serve`) as library calls: a view
//! (a robot file, a beam theory and a ratio x frequency grid, in the
//! command line's own syntax) and what the page asks of it, each answered
//! through the same specs, validation and results as the CLI and Python:
//! the map ([`SweepSpec`] through [`super::compute`], its reversals
//! refined), a point of it (the steady solution and its first-order strobe,
//! [`crate::study::simulate::steady_strobe`]), the time-domain model there
//! ([`crate::study::simulate::SimulateRequest`]), the inverse design
//! ([`crate::study::design::ReversalTarget`]), the files of the view
//! (the sweep's CSV and picture, the robot file) and the command line and
//! Python call that reproduce them ([`View::reproduce`]). Feature `plot`
//! (the points' strobes and the map's picture are pictures).

use super::sweep::{SweepOutput, SweepSpec};
use super::{JobSpec, Output};
use crate::beam::BeamModel;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::progress::Progress;
use crate::robot::Robot;
use crate::study::sweep::{DEFAULT_FREQUENCIES, DEFAULT_RATIOS, Grid, ReversalRow};
use serde::{Deserialize, Serialize};
use serde_json::Value;

mod reproduce;

/// Instants of one period in a point's strobe.
const STROBE_INSTANTS: usize = crate::study::simulate::STROBE_INSTANTS;

/// What the page shows: the robot, its beam theory and the map's grid.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct View {
    /// The robot file (JSON), as `--config` reads it.
    pub robot: Value,
    /// The steady model's beam theory (default Timoshenko-Rayleigh).
    #[serde(default)]
    pub beam: BeamModel,
    /// The ratios, as `--ratio` takes them (default `1:2:101`).
    #[serde(default = "default_ratio")]
    pub ratio: String,
    /// The frequencies (Hz), as `--freq` takes them (default `1:20:191`).
    #[serde(default = "default_freq")]
    pub freq: String,
}

fn default_ratio() -> String {
    DEFAULT_RATIOS.into()
}

fn default_freq() -> String {
    DEFAULT_FREQUENCIES.into()
}

/// The velocity map of a view and its refined reversal frequencies.
#[derive(Debug, Clone, Serialize)]
pub struct MapView {
    /// The ratios (rows).
    pub ratios: Vec<f64>,
    /// The frequencies (Hz, columns).
    pub frequencies_hz: Vec<f64>,
    /// The mean velocity (um/s), row by row (ratio-major).
    pub velocity_um_s: Vec<f64>,
    /// The reversal frequencies (Hz) of each ratio, refined.
    pub reversals: Vec<ReversalView>,
}

/// The reversal frequencies of one ratio.
#[derive(Debug, Clone, Serialize)]
pub struct ReversalView {
    /// The ratio.
    pub ratio: f64,
    /// Its reversal frequencies (Hz), increasing; empty if none.
    pub reversal_hz: Vec<f64>,
    /// True for identical tails (no net thrust at any frequency).
    pub balanced: bool,
}

/// One point of the map under the steady model.
#[derive(Debug, Clone, Serialize)]
pub struct PointView {
    /// The ratio.
    pub ratio: f64,
    /// The frequency (Hz).
    pub frequency_hz: f64,
    /// Mean velocity (um/s), positive toward the short tail.
    pub velocity_um_s: f64,
    /// Amplitude of the head's angle (rad).
    pub head_angle_amplitude_rad: f64,
    /// Mean x force on the short tail (N).
    pub thrust_short_n: f64,
    /// Mean x force on the long tail (N).
    pub thrust_long_n: f64,
    /// Mean x force on the head (N).
    pub thrust_head_n: f64,
    /// Sperm number of the short tail.
    pub sperm_number_short: f64,
    /// Sperm number of the long tail.
    pub sperm_number_long: f64,
    /// The first-order strobe over one period, as an SVG picture.
    pub strobe_svg: String,
}

/// The time-domain model at one point.
#[derive(Debug, Clone, Serialize)]
pub struct TimeDomainView {
    /// The ratio.
    pub ratio: f64,
    /// The frequency (Hz).
    pub frequency_hz: f64,
    /// Mean velocity over the last period (um/s).
    pub velocity_um_s: f64,
    /// Amplitude of the head's angle (rad).
    pub head_angle_amplitude_rad: f64,
    /// Periods run to the periodic state.
    pub periods: usize,
    /// The strobe of one more period, as an SVG picture.
    pub strobe_svg: String,
}

/// The ratios that give a target reversal frequency, the short tail kept.
#[derive(Debug, Clone, Serialize)]
pub struct DesignView {
    /// The target (Hz).
    pub target_hz: f64,
    /// The designs found, lowest ratio first (empty if none).
    pub designs: Vec<crate::study::design::RatioDesign>,
    /// Notes on the target (outside the drive's band).
    pub notes: Vec<String>,
}

/// A file of a view, to download.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Export {
    /// The sweep's CSV, byte for byte `twotail sweep`'s.
    Csv,
    /// The velocity map with the reversal curve, SVG.
    Svg,
    /// The same, PNG.
    Png,
    /// The robot file.
    Robot,
}

/// A file to download: its name, media type and bytes.
#[derive(Debug, Clone)]
pub struct Download {
    /// File name.
    pub name: &'static str,
    /// Media type.
    pub media_type: &'static str,
    /// Content.
    pub bytes: Vec<u8>,
}

/// The name of the downloaded robot file, which the reproducing command
/// reads.
pub const ROBOT_FILE: &str = "robot.json";
/// The CSV the reproducing command writes.
pub const MAP_FILE: &str = "map.csv";

/// The command line and the Python call that reproduce a view's CSV.
#[derive(Debug, Clone, Serialize)]
pub struct Reproduction {
    /// `twotail sweep --config robot.json ...`, reading the downloaded
    /// robot file.
    pub command: String,
    /// The same from a shipped robot with `--set`, if the robot is one
    /// with some settings changed.
    pub command_with_set: Option<String>,
    /// `twotail.sweep(...)`, reading the downloaded robot file.
    pub python: String,
}

impl View {
    /// The view of the shipped robot `name` with the default grid.
    ///
    /// # Errors
    /// An unknown name.
    pub fn shipped(name: &str) -> Result<View> {
        Ok(View {
            robot: shipped_document(name)?,
            beam: BeamModel::default(),
            ratio: default_ratio(),
            freq: default_freq(),
        })
    }

    /// The robot, read and validated as `--config` reads a file.
    ///
    /// # Errors
    /// The robot file's refusal, naming the setting.
    pub fn robot(&self) -> Result<Robot> {
        Robot::from_document("robot", &self.robot)
    }

    /// The view's sweep, validated as `twotail sweep`'s.
    ///
    /// # Errors
    /// A bad robot, beam or grid, named as the command line names them
    /// without the dashes (`ratio`, `freq`, `tails.radius_um`).
    pub fn spec(&self) -> Result<SweepSpec> {
        use crate::domain::{FREQUENCY_HZ, RATIO};
        let robot = self.robot()?;
        let ratios = Grid::parse_in("ratio", &self.ratio, &RATIO)?;
        let freqs = Grid::parse_in("freq", &self.freq, &FREQUENCY_HZ)?;
        let model = Model::named("steady", Some(self.beam), None, None)?;
        SweepSpec::new(robot, model, &ratios, &freqs)
    }

    /// The sweep computed in memory, its reversals refined, reporting to
    /// `progress` (cancellable as [`super::compute`]).
    fn sweep(&self, progress: &dyn Progress) -> Result<(SweepSpec, SweepOutput)> {
        let spec = self.spec()?;
        let options = super::ComputeOptions {
            refine_reversals: true,
            progress,
            ..Default::default()
        };
        let job = JobSpec::Sweep(spec);
        let (output, _manifest) = super::compute(&job, &options)?;
        let (JobSpec::Sweep(spec), Output::Sweep(out)) = (job, output) else {
            unreachable!("a sweep job gives a sweep output")
        };
        Ok((spec, out))
    }

    /// The velocity map and its reversal frequencies.
    ///
    /// # Errors
    /// As [`View::spec`], a cancellation, a numerical failure.
    pub fn map(&self, progress: &dyn Progress) -> Result<MapView> {
        let (_, out) = self.sweep(progress)?;
        let rows = out.reversals.as_deref().unwrap_or_default();
        Ok(MapView {
            ratios: out.sweep.ratios.clone(),
            frequencies_hz: out.sweep.frequencies.clone(),
            velocity_um_s: out.sweep.velocities().iter().map(|v| v * 1e6).collect(),
            reversals: rows.iter().map(reversal_view).collect(),
        })
    }

    /// The robot at `ratio` (its short tail kept), validated.
    fn robot_at(&self, ratio: f64) -> Result<Robot> {
        crate::domain::RATIO.check("ratio", ratio)?;
        let robot = self.robot()?.with_ratio(ratio);
        robot.validate()?;
        Ok(robot)
    }

    /// The steady model at (`ratio`, `frequency_hz`): velocity, thrusts,
    /// sperm numbers and the first-order strobe.
    ///
    /// # Errors
    /// A bad ratio or frequency (named), a failed solve or picture.
    pub fn point(&self, ratio: f64, frequency_hz: f64) -> Result<PointView> {
        use crate::study::simulate::steady_strobe::{STEADY_STROBE_NODES, steady_strobe};
        let robot = self.robot_at(ratio)?;
        crate::domain::FREQUENCY_HZ.check("frequency_hz", frequency_hz)?;
        let params = crate::swim::SteadyParams {
            beam: self.beam,
            ..Default::default()
        };
        let strobe = steady_strobe(
            &robot,
            params,
            frequency_hz,
            (STROBE_INSTANTS, STEADY_STROBE_NODES),
        )?;
        let svg = picture(|file| {
            crate::study::simulate::steady_strobe::draw_steady_strobe(file, &strobe)
        })?;
        let s = &strobe.solution;
        Ok(PointView {
            ratio,
            frequency_hz,
            velocity_um_s: s.velocity * 1e6,
            head_angle_amplitude_rad: s.head_angle.norm(),
            thrust_short_n: s.thrust_a,
            thrust_long_n: s.thrust_b,
            thrust_head_n: s.thrust_head,
            sperm_number_short: s.sperm_numbers[0],
            sperm_number_long: s.sperm_numbers[1],
            strobe_svg: svg,
        })
    }

    /// Checks a time-domain point before it runs: the ratio, the frequency
    /// and the robot there, as [`View::time_domain`] would refuse them.
    ///
    /// # Errors
    /// The refusal, naming `ratio`, `frequency_hz` or the setting.
    pub fn check_time_domain(&self, ratio: f64, frequency_hz: f64) -> Result<()> {
        let (_, sim) = self.simulation_at(ratio, frequency_hz)?;
        sim.periodic(frequency_hz, None)?;
        Ok(())
    }

    /// The robot at `ratio` and its time-domain simulation at
    /// `frequency_hz`, as `twotail simulate --freq F --ratio R` makes it.
    fn simulation_at(
        &self,
        ratio: f64,
        frequency_hz: f64,
    ) -> Result<(Robot, crate::study::simulate::Simulation)> {
        let robot = self.robot_at(ratio)?;
        let request = crate::study::simulate::SimulateRequest {
            robot: robot.clone(),
            frequency_hz: Some(frequency_hz),
            ..Default::default()
        };
        Ok((robot, request.simulation()?))
    }

    /// The time-domain model at (`ratio`, `frequency_hz`) to its periodic
    /// state, as `twotail simulate --freq F --ratio R` runs it, reporting
    /// the periods to `progress`; cancellable at each step.
    ///
    /// # Errors
    /// A bad ratio or frequency (named), a cancellation, a run that does
    /// not settle.
    pub fn time_domain(
        &self,
        ratio: f64,
        frequency_hz: f64,
        progress: &dyn Progress,
    ) -> Result<TimeDomainView> {
        let (robot, sim) = self.simulation_at(ratio, frequency_hz)?;
        let run = sim.run_watched(frequency_hz, None, true, progress)?;
        let svg =
            picture(|file| crate::study::simulate::draw_strobe(file, &run, &robot, frequency_hz))?;
        Ok(TimeDomainView {
            ratio,
            frequency_hz,
            velocity_um_s: run.result.mean_velocity * 1e6,
            head_angle_amplitude_rad: run.result.head_angle_amplitude,
            periods: run.result.periods,
            strobe_svg: svg,
        })
    }

    /// The ratios, up to the grid's largest, whose lowest reversal is
    /// `target_hz`, the short tail kept (`twotail design reversal
    /// --geometry fixed-short`).
    ///
    /// # Errors
    /// A bad target (named `target_hz`) or robot; a failed search.
    pub fn design(&self, target_hz: f64) -> Result<DesignView> {
        use crate::data::geometry::Geometry;
        use crate::study::design::ReversalTarget;
        let spec = self.spec()?;
        let max_ratio = spec.ratios.last().copied().unwrap_or(2.0).max(1.03);
        let target = ReversalTarget::new(
            spec.robot,
            Geometry::FixedShort,
            spec.model,
            (target_hz, max_ratio),
            None,
        );
        target.validate()?;
        Ok(DesignView {
            target_hz,
            designs: target.designs()?,
            notes: target.notes(),
        })
    }

    /// A file of the view: the CSV and picture `twotail sweep` writes for
    /// it (the same bytes), or the robot file its command reads.
    ///
    /// # Errors
    /// As [`View::map`]; a failed picture.
    pub fn export(&self, what: Export) -> Result<Download> {
        if what == Export::Robot {
            let text = self.robot()?.to_json();
            return Ok(download(ROBOT_FILE, "application/json", text.into_bytes()));
        }
        let (spec, out) = self.sweep(&crate::progress::Silent)?;
        let rows = out.reversals.clone().unwrap_or_default();
        Ok(match what {
            Export::Csv => download(MAP_FILE, "text/csv", out.csv),
            Export::Svg => {
                let bytes = super::sweep::sweep_picture(&spec, &out, &rows, "map.svg".as_ref())?;
                download("map.svg", "image/svg+xml", bytes)
            }
            _ => {
                let bytes = super::sweep::sweep_picture(&spec, &out, &rows, "map.png".as_ref())?;
                download("map.png", "image/png", bytes)
            }
        })
    }
}

/// A [`Download`].
fn download(name: &'static str, media_type: &'static str, bytes: Vec<u8>) -> Download {
    Download {
        name,
        media_type,
        bytes,
    }
}

/// A refined reversal row as the page takes it.
fn reversal_view(r: &ReversalRow) -> ReversalView {
    ReversalView {
        ratio: r.ratio,
        reversal_hz: r.roots.clone(),
        balanced: r.balanced,
    }
}

/// The SVG text that `draw` draws.
fn picture(draw: impl FnOnce(crate::plot::PictureFile<'_>) -> Result<()>) -> Result<String> {
    let bytes = crate::plot::render("strobe.svg".as_ref(), Default::default(), draw)?;
    String::from_utf8(bytes).map_err(|e| Error::input("strobe", e.to_string()))
}

/// The robot file of the shipped robot `name`, as JSON.
///
/// # Errors
/// An unknown name, listing the shipped ones.
pub fn shipped_document(name: &str) -> Result<Value> {
    let text = crate::data::robots::text(name).ok_or_else(|| {
        let names = crate::data::robots::names().join(", ");
        Error::input(
            "robot",
            format!("no shipped robot is named '{name}': the shipped robots are {names}"),
        )
    })?;
    serde_json::from_str(text).map_err(|e| Error::input("robot", e.to_string()))
}

/// The shipped robots by name, with their files.
pub fn shipped_robots() -> Vec<(&'static str, Value)> {
    crate::data::robots::names()
        .into_iter()
        .filter_map(|n| Some((n, shipped_document(n).ok()?)))
        .collect()
}

/// The paper's data the map can show: its own model's reversal
/// frequencies of Figure 2a and the measured ones of Figure 6, each row
/// `{ratio, ratio_sd, reversal_hz, sd_hz}` (`null` where the paper gives
/// none; `reversal_hz` null: no reversal in the band).
pub fn overlays() -> Value {
    use crate::data::experiment::{ReversalRecord, Table, paper};
    let rows = |t: Table<ReversalRecord>| -> Vec<Value> {
        t.rows
            .iter()
            .map(|r| serde_json::json!({"ratio": r.ratio, "ratio_sd": r.ratio_sd, "reversal_hz": r.reversal_hz, "sd_hz": r.sd_hz}))
            .collect()
    };
    serde_json::json!({
        "figure2a_model": rows(paper::figure2a_model()),
        "figure6_measured": rows(paper::figure6_reversals()),
    })
}

/// What each robot-file setting is, for a face that shows them: its
/// path, unit and range, in the file's order.
pub fn settings() -> Vec<Value> {
    use crate::domain as d;
    let range = |path: &str| -> &'static str {
        match path {
            "head.major_diameter_um" | "head.minor_diameter_um" => d::HEAD_DIAMETER_UM.text,
            "head.magnetic_moment_a_m2" => d::MAGNETIC_MOMENT_A_M2.text,
            "tails.short_length_um" => d::TAIL_LENGTH_UM.text,
            "tails.ratio" => d::RATIO.text,
            "tails.radius_um" | "tails.long_radius_um" => d::TAIL_RADIUS_UM.text,
            "tails.youngs_modulus_pa" => d::YOUNGS_MODULUS_PA.text,
            "tails.poisson_ratio" => d::POISSON_RATIO.text,
            "tails.density_kg_m3" | "fluid.density_kg_m3" => d::DENSITY_KG_M3.text,
            "fluid.viscosity_pa_s" => d::VISCOSITY_PA_S.text,
            "fluid.wall_distance_um" => d::WALL_DISTANCE_UM.text,
            "drive.field_mt" => d::FIELD_MT.text,
            "drive.swing_rad" => d::SWING_RAD.text,
            _ => "two frequencies, low < high",
        }
    };
    crate::data::setting::SETTINGS
        .iter()
        .map(|p| {
            let optional = crate::data::setting::is_optional(p);
            serde_json::json!({"path": p, "range": range(p), "optional": optional})
        })
        .collect()
}
