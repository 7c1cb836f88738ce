//! One robot in the time domain: to its periodic state at a fixed
//! frequency, or along a drive schedule, with its trajectory and the shapes
//! of its last period ([docs/model.md section 5](crate::model_doc#5-the-time-domain-model)).
//! A face states what it wants as a [`SimulateRequest`] and gets a
//! [`Simulated`]: the run, its summary and its files.

mod request;
pub mod steady_strobe;

pub use request::{DriveKind, SimulateFiles, SimulateRequest, Simulated, SimulatedRun};

use crate::error::{Error, Result, require_count};
use crate::magnet::schedule::{DriveSchedule, ScheduledField};
use crate::magnet::{
    Coil, CoilField, CoilTaylorField, DriveAngle, DriveSignal, FieldSource, FourCoilDriver,
    IdealField, Layout, Winding,
};
use crate::model::TimeDomain;
use crate::robot::Robot;
use crate::swim::time_domain::{
    PeriodicParams, PeriodicResult, SegmentResult, TimeDomainModel, TimeDomainParams,
    periodic_state_observed, run_schedule, start_from_steady,
};
use crate::swim::{SteadyModel, SteadyParams, SteadySolution};
use crate::swimmer::Swimmer;
use nalgebra::{DVector, Vector2};

/// Largest drive frequency of a simulation (Hz).
pub const MAX_FREQUENCY_HZ: f64 = crate::domain::TIME_DOMAIN_FREQUENCY_HZ.hi;
/// Largest number of periods of a fixed-length run.
pub const MAX_PERIODS: usize = crate::magnet::schedule::MAX_PERIODS;
/// Instants of the last period sampled for the shapes and the strobe.
pub const STROBE_INSTANTS: usize = 16;

/// The field the robot swims in.
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// The uniform field of constant magnitude ([docs/model.md section 3](crate::model_doc#3-magnetic-actuation)).
    Ideal,
    /// The four-coil electromagnet: its field and gradient at the head at
    /// every evaluation, with the gradient force.
    Coils(CoilDrive),
    /// The same coils expanded to second order about the workspace centre
    /// ([`CoilTaylorField`], valid within 2 mm).
    CoilsTaylor(CoilDrive),
}

/// The coils of a coil drive: coils A, B, C and D, driven by the currents
/// of paper Eqs. 11-12 with the peak current that gives the robot's field
/// at the centre.
#[derive(Debug, Clone, PartialEq)]
pub struct CoilDrive {
    /// The coils (their currents are the drive's).
    pub coils: Vec<Coil>,
    /// Their core gain.
    pub core_gain: f64,
    /// How their windings are modelled.
    pub winding: Winding,
}

impl CoilDrive {
    /// The coils of a named layout, the exact sum over their turns.
    pub fn layout(layout: Layout) -> CoilDrive {
        let g = layout.geometry();
        CoilDrive {
            coils: FourCoilDriver::coils_at(&g, [1.0; 4]),
            core_gain: g.core_gain,
            winding: Winding::Turns,
        }
    }

    /// The driver, checked (coils A, B, C and D).
    pub fn driver(&self) -> Result<FourCoilDriver> {
        FourCoilDriver::from_coils(&self.coils, self.core_gain)?
            .with_winding(self.winding, crate::magnet::pack::DEFAULT_TOLERANCE)
    }

    /// The field source following the field direction `drive`, with the
    /// peak current that gives `field` (T) at the centre (its value at the
    /// swing's extreme, `phi = pi/4`): the exact field, or with `taylor`
    /// its expansion about the centre, valid within 2 mm.
    pub fn source(
        &self,
        drive: DriveAngle,
        field: f64,
        taylor: bool,
    ) -> Result<Box<dyn FieldSource>> {
        let driver = self.driver()?;
        let unit = driver
            .field(
                &nalgebra::Vector3::zeros(),
                FourCoilDriver::currents(&DriveSignal::default(), 1.0, 0.0),
            )?
            .norm();
        if !(unit.is_finite() && unit > 0.0) {
            return Err(Error::invalid(
                "centre field of the coils at 1 A (T)",
                unit,
                "a finite value > 0",
            ));
        }
        Ok(if taylor {
            Box::new(CoilTaylorField::with_drive(
                &driver,
                drive,
                field / unit,
                2e-3,
            )?)
        } else {
            Box::new(CoilField::new(driver, drive, field / unit)?)
        })
    }
}

/// A time-domain run of one robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The robot.
    pub robot: Robot,
    /// Segments per tail and the integrator's tolerance (the periodic
    /// settings of the model too).
    pub settings: TimeDomain,
    /// The field.
    pub drive: Drive,
}

/// A run at one frequency, to its periodic state or for a fixed number of
/// periods.
#[derive(Debug, Clone)]
pub struct PeriodicRun {
    /// The periodic state and its statistics.
    pub result: PeriodicResult,
    /// `[t, x, y, theta]` at the start and after every accepted step (SI).
    pub trajectory: Vec<[f64; 4]>,
    /// The steady (Euler-Bernoulli) solution it started from.
    pub steady: SteadySolution,
    /// Wall-clock time of the integration (s).
    pub elapsed_s: f64,
    /// The tail centrelines at [`STROBE_INSTANTS`] instants of one more
    /// period: `(t, [(tail name, nodes)])`, with the head's position and
    /// angle `(x, y, theta)`; empty unless asked for.
    pub strobe: Vec<StrobeFrame>,
}

/// One instant of the strobe.
#[derive(Debug, Clone)]
pub struct StrobeFrame {
    /// Time (s).
    pub time: f64,
    /// Head centre (m) and angle (rad).
    pub head: (Vector2<f64>, f64),
    /// Each tail's name (`A`, `B`) and centreline nodes (m).
    pub tails: Vec<(&'static str, Vec<Vector2<f64>>)>,
}

/// A run along a schedule.
#[derive(Debug, Clone)]
pub struct ScheduleRun {
    /// One result per segment of the schedule.
    pub segments: Vec<SegmentResult>,
    /// `[t, x, y, theta]` at every accepted step.
    pub trajectory: Vec<[f64; 4]>,
    /// Accepted and rejected steps.
    pub info: crate::numerics::ode::OdeInfo,
    /// Wall-clock time (s).
    pub elapsed_s: f64,
}

impl PeriodicRun {
    /// The summary (`simulate --summary`): the periodic state, the work
    /// done and the steady model's answer beside it.
    pub fn summary_json(&self, sim: &Simulation, frequency: f64) -> serde_json::Value {
        let r = &self.result;
        serde_json::json!({
            "mean_velocity_um_s": r.mean_velocity * 1e6,
            "periodic_error_um_s": r.periodic_error * 1e6,
            "head_angle_amplitude_rad": r.head_angle_amplitude,
            "periods": r.periods,
            "steps": r.info.steps,
            "rejected_steps": r.info.rejected,
            "rhs_evaluations": r.info.evaluations,
            "frequency_hz": frequency,
            "ratio": sim.robot.tails.ratio,
            "segments": sim.settings.segments,
            "rel_tol": sim.settings.rel_tol,
            "period_velocities_um_s": r.period_velocities.iter().map(|v| v * 1e6).collect::<Vec<_>>(),
            "steady_velocity_um_s": self.steady.velocity * 1e6,
            "steady_head_angle_amplitude_rad": self.steady.head_angle.norm(),
        })
    }

    /// The line `simulate` prints: the mean velocity with its periodic
    /// error, the steady model's beside it, the head's rocking and the work
    /// done.
    pub fn report(&self) -> String {
        let r = &self.result;
        format!(
            "mean velocity {:.6} um/s (periodic error {:.1e} um/s; steady model {:.6} um/s), head angle amplitude {:.5} rad, {} periods, {} steps, {:.2} s\n",
            r.mean_velocity * 1e6,
            r.periodic_error * 1e6,
            self.steady.velocity * 1e6,
            r.head_angle_amplitude,
            r.periods,
            r.info.steps,
            self.elapsed_s
        )
    }
}

impl ScheduleRun {
    /// The summary of each segment of `schedule` and the steps.
    pub fn summary_json(&self, schedule: &DriveSchedule) -> serde_json::Value {
        let rows: Vec<serde_json::Value> = self
            .segments
            .iter()
            .zip(&schedule.segments)
            .map(|(r, s)| {
                serde_json::json!({
                    "start_s": r.span.0,
                    "end_s": r.span.1,
                    "frequency_hz": s.frequency,
                    "omega_z_rad": s.heading,
                    "mean_velocity_um_s": r.mean_velocity * 1e6,
                    "max_heading_deviation_rad": r.max_heading_deviation,
                })
            })
            .collect();
        serde_json::json!({ "segments": rows, "steps": self.info.steps, "rejected_steps": self.info.rejected })
    }

    /// The segments as a readable table.
    pub fn table(&self, schedule: &DriveSchedule) -> String {
        let mut out = format!(
            "{:>10} {:>10} {:>12} {:>12} {:>18} {:>22}\n",
            "start_s",
            "end_s",
            "frequency_hz",
            "omega_z_rad",
            "mean_velocity_um_s",
            "max_heading_dev_rad"
        );
        for (r, s) in self.segments.iter().zip(&schedule.segments) {
            out += &format!(
                "{:>10.3} {:>10.3} {:>12} {:>12} {:>18.4} {:>22.4}\n",
                r.span.0,
                r.span.1,
                s.frequency,
                s.heading,
                r.mean_velocity * 1e6,
                r.max_heading_deviation
            );
        }
        out
    }
}

impl Simulation {
    /// Warnings about the drive: each pair of coils whose windings
    /// intersect ([`crate::magnet::clearance::winding_warnings`]).
    pub fn warnings(&self) -> Vec<String> {
        match &self.drive {
            Drive::Ideal => Vec::new(),
            Drive::Coils(c) | Drive::CoilsTaylor(c) => {
                crate::magnet::clearance::winding_warnings(&c.coils)
            }
        }
    }

    /// Checks the robot and the settings.
    pub fn validate(&self) -> Result<()> {
        self.robot.validate()?;
        crate::model::Model::TimeDomain(self.settings).validate()?;
        match &self.drive {
            Drive::Ideal => Ok(()),
            Drive::Coils(c) | Drive::CoilsTaylor(c) => c.driver().map(|_| ()),
        }
    }

    fn swimmer(&self) -> Result<Swimmer> {
        self.validate()?;
        self.robot.swimmer()
    }

    /// The periodic-state parameters at `frequency` (Hz, in `(0, 1e4]`),
    /// or for exactly `periods` periods (in `[1, 100000]`).
    pub fn periodic(&self, frequency: f64, periods: Option<usize>) -> Result<PeriodicParams> {
        crate::domain::TIME_DOMAIN_FREQUENCY_HZ.check("frequency_hz", frequency)?;
        if let Some(n) = periods {
            require_count("periods", n, 2, MAX_PERIODS)?;
        }
        let mut p = self.settings.periodic(frequency);
        p.fixed_periods = periods;
        Ok(p)
    }

    /// Runs at `frequency` to the periodic state (or `periods` periods),
    /// heading along the mean field (+y), from the steady shape; with
    /// `strobe`, samples one more period.
    pub fn run(&self, frequency: f64, periods: Option<usize>, strobe: bool) -> Result<PeriodicRun> {
        self.run_watched(frequency, periods, strobe, &crate::progress::Silent)
    }

    /// [`Self::run`], reporting to `progress` the periods done against the
    /// most the run may take (`periods`, or the cap of
    /// [`crate::swim::time_domain::PeriodicParams::max_periods`], 400 by
    /// default, where a run whose mean velocity has not settled stops with
    /// an error), and, after the first period, a note of how long that cap
    /// would take when it is over a minute.
    pub fn run_watched(
        &self,
        frequency: f64,
        periods: Option<usize>,
        strobe: bool,
        progress: &dyn crate::progress::Progress,
    ) -> Result<PeriodicRun> {
        let params = self.periodic(frequency, periods)?;
        let sw = self.swimmer()?;
        let signal = DriveSignal {
            frequency,
            swing: sw.swing,
            heading: 0.0,
        };
        let ideal = IdealField {
            magnitude: sw.field,
            signal,
        };
        let source = self.source(Box::new(ideal), DriveAngle::Signal(signal), sw.field)?;
        let model = TimeDomainModel::new(&sw, self.time_domain_params(), source.as_ref())?;
        let heading = std::f64::consts::FRAC_PI_2;
        let steady = linear(&sw, frequency)?;
        let q0 = start_from_steady(&model, &steady, heading);
        let mut trajectory: Vec<[f64; 4]> = vec![[0.0, q0[0], q0[1], q0[2]]];
        let start = std::time::Instant::now();
        let mut watch = PeriodWatch::new(&params, progress);
        let result = periodic_state_observed(&model, q0, heading, &params, &mut |t, q| {
            trajectory.push([t, q[0], q[1], q[2]]);
            watch.at(t * frequency, start.elapsed().as_secs_f64());
        });
        progress.finish();
        let result = result?;
        let elapsed_s = start.elapsed().as_secs_f64();
        let strobe = if strobe {
            strobe_frames(&model, &result, frequency, &params)?
        } else {
            Vec::new()
        };
        Ok(PeriodicRun {
            result,
            trajectory,
            steady,
            elapsed_s,
            strobe,
        })
    }

    /// Runs along `schedule`, from the steady shape at its first segment.
    pub fn run_schedule(&self, schedule: &DriveSchedule) -> Result<ScheduleRun> {
        let sw = self.swimmer()?;
        let ideal = ScheduledField {
            magnitude: sw.field,
            swing: sw.swing,
            schedule: schedule.clone(),
        };
        let angle = DriveAngle::Schedule(schedule.clone(), sw.swing);
        let source = self.source(Box::new(ideal), angle, sw.field)?;
        let model = TimeDomainModel::new(&sw, self.time_domain_params(), source.as_ref())?;
        let first = schedule.segments[0];
        let heading = std::f64::consts::FRAC_PI_2 - first.heading;
        let q0 = start_from_steady(&model, &linear(&sw, first.frequency)?, heading);
        let mut trajectory: Vec<[f64; 4]> = vec![[0.0, q0[0], q0[1], q0[2]]];
        let ode = crate::numerics::ode::OdeParams {
            rel_tol: self.settings.rel_tol,
            ..crate::numerics::ode::OdeParams::default()
        };
        let start = std::time::Instant::now();
        let (segments, _, info) = run_schedule(&model, q0, schedule, &ode, &mut |t, q| {
            trajectory.push([t, q[0], q[1], q[2]])
        })?;
        Ok(ScheduleRun {
            segments,
            trajectory,
            info,
            elapsed_s: start.elapsed().as_secs_f64(),
        })
    }

    fn time_domain_params(&self) -> TimeDomainParams {
        TimeDomainParams {
            segments: self.settings.segments,
        }
    }

    /// The field: `ideal`, or the four coils following the same direction
    /// `angle` with the centre field `field` (T).
    fn source(
        &self,
        ideal: Box<dyn FieldSource>,
        angle: DriveAngle,
        field: f64,
    ) -> Result<Box<dyn FieldSource>> {
        match &self.drive {
            Drive::Ideal => Ok(ideal),
            Drive::Coils(c) => c.source(angle, field, false),
            Drive::CoilsTaylor(c) => c.source(angle, field, true),
        }
    }
}

/// The steady (Euler-Bernoulli) solution a time-domain run starts from.
fn linear(sw: &Swimmer, frequency: f64) -> Result<SteadySolution> {
    let params = SteadyParams {
        beam: crate::BeamModel::EulerBernoulli,
        ..SteadyParams::default()
    };
    SteadyModel::new(sw, params)?.solve(frequency)
}

/// One more period from the final state, sampled at [`STROBE_INSTANTS`]
/// instants ([`crate::swim::time_domain::strobe`]).
fn strobe_frames(
    model: &TimeDomainModel<'_>,
    result: &PeriodicResult,
    frequency: f64,
    params: &PeriodicParams,
) -> Result<Vec<StrobeFrame>> {
    let period = 1.0 / frequency;
    let t_end = result.periods as f64 * period;
    let ode = crate::numerics::ode::OdeParams {
        abs_tol: Vec::new(),
        ..params.ode.clone()
    };
    let states = crate::swim::time_domain::strobe(
        model,
        &result.state,
        t_end,
        period,
        STROBE_INSTANTS,
        &ode,
    )?;
    Ok(states.iter().map(|(t, q)| frame(model, *t, q)).collect())
}
/// The periods of a periodic run as it goes, for its progress.
struct PeriodWatch<'p> {
    progress: &'p dyn crate::progress::Progress,
    /// The most periods the run may take.
    cap: u64,
    /// Whether the cap is the convergence limit (not `--periods`).
    converging: bool,
    done: u64,
}

impl<'p> PeriodWatch<'p> {
    /// Starts the progress of a run of `params`.
    fn new(params: &PeriodicParams, progress: &'p dyn crate::progress::Progress) -> Self {
        let cap = params.fixed_periods.unwrap_or(params.max_periods) as u64;
        progress.stage("periods");
        progress.start(cap);
        PeriodWatch {
            progress,
            cap,
            converging: params.fixed_periods.is_none(),
            done: 0,
        }
    }

    /// The run has reached `periods` (time x frequency) after `elapsed_s`.
    fn at(&mut self, periods: f64, elapsed_s: f64) {
        let now = ((periods + 1e-9).floor() as u64).min(self.cap);
        if now <= self.done {
            return;
        }
        if self.done == 0 {
            self.note_cost(elapsed_s / periods);
        }
        self.progress.advance(now - self.done);
        self.done = now;
    }

    /// After the first period: the time the cap would take, if over a
    /// minute.
    fn note_cost(&self, period_s: f64) {
        let total_min = period_s * self.cap as f64 / 60.0;
        if total_min < 1.0 {
            return;
        }
        let cap = self.cap;
        self.progress.note(&if self.converging {
            format!(
                "a period takes {period_s:.1} s here: until its mean velocity settles the run may take up to {cap} periods (about {total_min:.0} min), where it stops with an error; --periods N runs exactly N"
            )
        } else {
            format!("a period takes {period_s:.1} s here: {cap} periods take about {total_min:.0} min")
        });
    }
}

fn frame(model: &TimeDomainModel<'_>, time: f64, q: &DVector<f64>) -> StrobeFrame {
    StrobeFrame {
        time,
        head: (Vector2::new(q[0], q[1]), q[2]),
        tails: model.centrelines(q),
    }
}

/// The trajectory CSV `time_s,x_um,y_um,head_angle_rad`.
pub fn trajectory_csv(trajectory: &[[f64; 4]]) -> Result<String> {
    let mut text = String::from("time_s,x_um,y_um,head_angle_rad\n");
    for [t, x, y, th] in trajectory {
        for (i, v) in [*t, x * 1e6, y * 1e6, *th].iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    quantity: "trajectory".into(),
                    context: format!("t = {t} s"),
                });
            }
            if i > 0 {
                text.push(',');
            }
            text.push_str(ryu::Buffer::new().format_finite(*v));
        }
        text.push('\n');
    }
    Ok(text)
}

/// The columns of [`trajectory_csv`], `time_s`, `x_um`, `y_um`,
/// `head_angle_rad`: the values its cells hold, bit for bit.
pub fn trajectory_columns(trajectory: &[[f64; 4]]) -> crate::fs::table::Columns {
    let column = |k: usize, scale: f64| trajectory.iter().map(|p| p[k] * scale).collect();
    let names = ["time_s", "x_um", "y_um", "head_angle_rad"];
    let scales = [1.0, 1e6, 1e6, 1.0];
    (0..4)
        .map(|k| (names[k].to_string(), column(k, scales[k])))
        .collect()
}

/// The strobe's shapes as CSV `time_s,tail,node,x_um,y_um`.
pub fn shapes_csv(strobe: &[StrobeFrame]) -> String {
    let mut text = String::from("time_s,tail,node,x_um,y_um\n");
    let num = |v: f64| ryu::Buffer::new().format_finite(v).to_string();
    for f in strobe {
        for (name, nodes) in &f.tails {
            for (i, p) in nodes.iter().enumerate() {
                text.push_str(&format!(
                    "{},{name},{i},{},{}\n",
                    num(f.time),
                    num(p.x * 1e6),
                    num(p.y * 1e6)
                ));
            }
        }
    }
    text
}

/// The strobe picture: the shapes of the last period, the head and the
/// trajectory (`plot` feature).
#[cfg(feature = "plot")]
pub fn draw_strobe<'a>(
    file: impl Into<crate::plot::PictureFile<'a>>,
    run: &PeriodicRun,
    sw: &Robot,
    frequency: f64,
) -> Result<()> {
    let sw = sw.swimmer()?;
    let path_xy: Vec<(f64, Vector2<f64>)> = run
        .trajectory
        .iter()
        .map(|[t, x, y, _]| (*t, Vector2::new(*x, *y)))
        .collect();
    let title = format!(
        "time-domain model, {} Hz: {:.3} µm/s, head angle amplitude {:.3} rad",
        frequency,
        run.result.mean_velocity * 1e6,
        run.result.head_angle_amplitude
    );
    let semi_axes = (sw.head.semi_major, sw.head.semi_minor);
    strobe_picture(file, &run.strobe, semi_axes, &path_xy, &title)
}

/// The strobe picture of `frames` ([`crate::plot::swim_strobe`]): the
/// tails and the head (semi-axes in m) at each frame, the head's `path`.
#[cfg(feature = "plot")]
pub fn strobe_picture<'a>(
    file: impl Into<crate::plot::PictureFile<'a>>,
    frames: &[StrobeFrame],
    head_semi_axes_m: (f64, f64),
    path: &[(f64, Vector2<f64>)],
    title: &str,
) -> Result<()> {
    let shapes: Vec<(f64, Vec<Vec<Vector2<f64>>>)> = frames
        .iter()
        .map(|f| (f.time, f.tails.iter().map(|(_, n)| n.clone()).collect()))
        .collect();
    let head: Vec<(f64, Vector2<f64>, f64)> = frames
        .iter()
        .map(|f| (f.time, f.head.0, f.head.1))
        .collect();
    crate::plot::swim_strobe(file, &shapes, &head, head_semi_axes_m, path, title)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// A progress sink that keeps what it is told.
    #[derive(Default)]
    struct Log(Mutex<Vec<String>>);

    impl crate::progress::Progress for Log {
        fn stage(&self, unit: &str) {
            self.0.lock().unwrap().push(format!("stage {unit}"));
        }
        fn start(&self, total: u64) {
            self.0.lock().unwrap().push(format!("start {total}"));
        }
        fn advance(&self, n: u64) {
            self.0.lock().unwrap().push(format!("advance {n}"));
        }
        fn note(&self, message: &str) {
            self.0.lock().unwrap().push(format!("note {message}"));
        }
        fn finish(&self) {
            self.0.lock().unwrap().push("finish".into());
        }
    }

    #[test]
    fn a_periodic_run_counts_its_periods_up_to_its_cap() {
        let sim = SimulateRequest {
            robot: Robot::default(),
            frequency_hz: Some(3.0),
            periods: Some(3),
            segments: Some(8),
            ..SimulateRequest::default()
        }
        .simulation()
        .unwrap();
        let log = Log::default();
        let run = sim.run_watched(3.0, Some(3), false, &log).unwrap();
        assert_eq!(run.result.periods, 3);
        let log = log.0.into_inner().unwrap();
        assert_eq!(log[..2], ["stage periods", "start 3"]);
        assert_eq!(log.last().map(String::as_str), Some("finish"));
        let advanced: u64 = log
            .iter()
            .filter_map(|l| l.strip_prefix("advance ")?.parse::<u64>().ok())
            .sum();
        assert_eq!(advanced, 3, "{log:?}");
        assert!(!log.iter().any(|l| l.starts_with("note")), "{log:?}");
    }

    #[test]
    fn a_slow_first_period_is_noted_with_the_time_the_cap_takes() {
        let params = PeriodicParams::default();
        let log = Log::default();
        let mut watch = PeriodWatch::new(&params, &log);
        watch.at(0.5, 1.0);
        watch.at(1.0, 3.0);
        watch.at(2.2, 6.0);
        let log = log.0.into_inner().unwrap();
        let note = log.iter().find(|l| l.starts_with("note")).expect("a note");
        assert!(note.contains("a period takes 3.0 s"), "{note}");
        assert!(note.contains("up to 400 periods (about 20 min)"), "{note}");
        assert_eq!(log[2..], [note.as_str(), "advance 1", "advance 1"]);
    }
}
