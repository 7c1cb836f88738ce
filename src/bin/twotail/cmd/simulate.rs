//! `twotail simulate`: one robot in the time domain
//! ([`twotail::study::simulate`]).

use crate::args::{RobotArgs, flag_name, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::magnet::schedule::DriveSchedule;
use twotail::model::TimeDomain;
use twotail::study::simulate::{DriveKind, SimulateFiles, SimulateRequest};

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help("The robot to swim"))))]
pub struct SimulateArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Length ratio l_long / l_short in [1, 100] (overrides the file's).
    #[arg(long, value_name = "R")]
    ratio: Option<f64>,
    #[arg(
        help = format!("Drive frequency (Hz), in {}", twotail::domain::TIME_DOMAIN_FREQUENCY_HZ.text),
        long,
        value_name = "F",
        required_unless_present = "schedule"
    )]
    freq: Option<f64>,
    /// The field: the ideal uniform one, or the four coils (--coils or --layout, --winding), driven
    /// by the currents of paper Eqs. 11-12 (not a coils file's current_a) so that the centre field is the
    /// robot's field_mt.
    #[arg(long, value_enum, default_value_t = DriveKind::Ideal)]
    drive: DriveKind,
    #[command(flatten)]
    coils: twotail::magnet::instant::CoilSource,
    /// A drive schedule instead: CSV with columns duration_s,frequency_hz,omega_z_rad, run segment after segment.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["freq", "periods", "shapes"])]
    schedule: Option<PathBuf>,
    /// Run exactly N periods instead of running until the mean velocity has converged, in [2, 100000]
    /// (with fewer than 5 the periodic error is the last period's change).
    #[arg(long, value_name = "N")]
    periods: Option<usize>,
    /// Segments per tail, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = TimeDomain::default().segments)]
    segments: usize,
    /// Relative tolerance of the time integration, in [1e-12, 1e-2]; the library's default.
    #[arg(
        long,
        value_name = "TOL",
        default_value_t = twotail::numerics::ode::OdeParams::default().rel_tol,
    )]
    rel_tol: f64,
    /// Trajectory CSV: time_s,x_um,y_um,head_angle_rad at every step: the head centre and the
    /// body axis's angle from +x in the coils' lab frame (origin at the workspace centre, x
    /// along coils A and C). A schedule row turns the mean field to the heading pi/2 - omega_z_rad
    /// from +x, along which its velocity is measured (docs/guide.md says more).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Tail shapes over the last period, 16 instants: time_s,tail,node,x_um,y_um.
    #[arg(long, value_name = "FILE")]
    shapes: Option<PathBuf>,
    /// Summary JSON: mean_velocity_um_s, periodic_error_um_s, head_angle_amplitude_rad, periods, steps, ...
    #[arg(long, value_name = "FILE")]
    summary: Option<PathBuf>,
    /// Picture: a strobe of the shapes over the last period and the trajectory, SVG or PNG.
    #[arg(long, value_name = "FILE", conflicts_with = "schedule")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    size: twotail::plot::PictureSize,
}

impl SimulateArgs {
    /// The library's request of the flags.
    fn request(&self) -> anyhow::Result<SimulateRequest> {
        let schedule = self.schedule.as_deref().map(DriveSchedule::from_csv);
        Ok(SimulateRequest {
            robot: (self.robot).robot_except(
                &self
                    .ratio
                    .map_or(vec![], |_| vec![("tails.ratio", "--ratio")]),
            )?,
            ratio: self.ratio,
            frequency_hz: self.freq,
            schedule: schedule.transpose()?,
            periods: self.periods,
            segments: Some(self.segments),
            rel_tol: Some(self.rel_tol),
            drive: self.drive,
            coils: self.coils.clone(),
        })
    }

    /// The files of the flags.
    fn files(&self) -> anyhow::Result<SimulateFiles> {
        Ok(SimulateFiles {
            trajectory: self.out.clone(),
            shapes: self.shapes.clone(),
            summary: self.summary.clone(),
            picture: self.plot.clone(),
            picture_size: self.size,
        })
    }
}

pub fn simulate(args: SimulateArgs) -> anyhow::Result<()> {
    let inputs = (args.robot.inputs(flag_name))
        .input("coils", args.coils.coils.as_deref())
        .input("schedule", args.schedule.as_deref());
    inputs.check().map_err(flagged)?;
    let request = args.request()?;
    let sim = request.simulation().map_err(flagged)?;
    let files = args.files()?;
    files.check(inputs).map_err(flagged)?;
    for w in sim.warnings() {
        eprintln!("twotail: warning: {w}");
    }
    let bar = crate::args::Bar::new("periods");
    let done = request.run_watched(&sim, &files, &bar).map_err(flagged)?;
    done.outputs.commit()?;
    crate::out(done.report)?;
    Ok(())
}
