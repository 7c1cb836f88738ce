//! `twotail simulate`: one robot in the time domain
//! ([`twotail::study::simulate`]).

use crate::args::{RobotArgs, check_output, check_picture, flagged};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use twotail::model::TimeDomain;
use twotail::study::simulate::{Drive, Simulation, write_shapes, write_trajectory};

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DriveArg {
    /// Uniform field of constant magnitude (docs/model.md section 3).
    Ideal,
    /// The four-coil electromagnet, with its gradient force.
    Coils,
}

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Length ratio l_long / l_short in [1, 100] (overrides the file's).
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    ratio: Option<f64>,
    /// Drive frequency (Hz), in (0, 1e4].
    #[arg(
        long,
        value_name = "F",
        allow_hyphen_values = true,
        required_unless_present = "schedule"
    )]
    freq: Option<f64>,
    /// The field: the ideal uniform one, or the paper's four coils (second-order expansion about the
    /// workspace centre, valid within 2 mm), driven so that the centre field is the robot's field_mt.
    #[arg(long, value_enum, default_value_t = DriveArg::Ideal)]
    drive: DriveArg,
    /// A drive schedule instead: CSV with columns duration_s,frequency_hz,omega_z_rad, run segment after segment.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["freq", "periods", "shapes"])]
    schedule: Option<PathBuf>,
    /// Run exactly N periods instead of running until the mean velocity has converged, in [1, 100000].
    #[arg(long, value_name = "N")]
    periods: Option<usize>,
    /// Segments per tail, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = 32)]
    segments: usize,
    /// Relative tolerance of the time integration, in [1e-12, 1e-2]; the library's default.
    #[arg(
        long,
        value_name = "TOL",
        default_value_t = twotail::ode::OdeParams::default().rel_tol,
        allow_hyphen_values = true
    )]
    rel_tol: f64,
    /// Trajectory CSV: time_s,x_um,y_um,head_angle_rad at every step.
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
}

impl SimulateArgs {
    /// The simulation of the flags, validated, and its output paths checked.
    fn simulation(&self) -> anyhow::Result<Simulation> {
        let mut robot = self.robot.robot()?;
        if let Some(r) = self.ratio {
            robot.tails.ratio = r;
            robot.validate().map_err(|e| twotail::Error::InvalidInput {
                name: "--ratio".into(),
                message: e.to_string(),
            })?;
        }
        let sim = Simulation {
            robot,
            settings: TimeDomain {
                segments: self.segments,
                rel_tol: self.rel_tol,
                ..TimeDomain::default()
            },
            drive: match self.drive {
                DriveArg::Ideal => Drive::Ideal,
                DriveArg::Coils => Drive::Coils,
            },
        };
        sim.validate().map_err(flagged)?;
        if let Some(f) = self.freq {
            sim.periodic(f, self.periods).map_err(flagged)?;
        }
        let outputs = [
            ("--out", &self.out),
            ("--shapes", &self.shapes),
            ("--summary", &self.summary),
        ];
        for (flag, p) in outputs {
            if let Some(p) = p {
                check_output(flag, p)?;
            }
        }
        if let Some(p) = &self.plot {
            check_picture("--plot", p)?;
        }
        Ok(sim)
    }
}

pub fn simulate(args: SimulateArgs) -> anyhow::Result<()> {
    let sim = args.simulation()?;
    if let Some(path) = &args.schedule {
        return schedule(&args, &sim, path);
    }
    let freq = args.freq.expect("clap requires --freq without --schedule");
    let strobe = args.shapes.is_some() || args.plot.is_some();
    let run = sim.run(freq, args.periods, strobe).map_err(flagged)?;
    if let Some(out) = &args.out {
        write_trajectory(out, &run.trajectory)?;
    }
    if let Some(path) = &args.shapes {
        write_shapes(path, &run.strobe)?;
    }
    if let Some(path) = &args.plot {
        twotail::study::simulate::draw_strobe(path, &run, &sim.robot, freq)?;
    }
    if let Some(path) = &args.summary {
        let doc = run.summary_json(&sim, freq);
        twotail::io::write_text(path, &serde_json::to_string_pretty(&doc)?)?;
    }
    print!("{}", run.report());
    Ok(())
}

fn schedule(args: &SimulateArgs, sim: &Simulation, path: &std::path::Path) -> anyhow::Result<()> {
    let schedule = twotail::magnet::schedule::DriveSchedule::from_csv(path)?;
    let run = sim.run_schedule(&schedule).map_err(flagged)?;
    if let Some(out) = &args.out {
        write_trajectory(out, &run.trajectory)?;
    }
    if let Some(path) = &args.summary {
        let doc = run.summary_json(&schedule);
        twotail::io::write_text(path, &serde_json::to_string_pretty(&doc)?)?;
    }
    print!("{}", run.table(&schedule));
    println!("{} steps in {:.2} s", run.info.steps, run.elapsed_s);
    Ok(())
}
