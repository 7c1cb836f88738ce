//! `twotail simulate`: one robot in the time domain
//! ([`twotail::study::simulate`]).

use crate::args::{RobotArgs, check_output, check_picture, flagged};
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::PathBuf;
use twotail::model::TimeDomain;
use twotail::study::simulate::{Drive, PeriodicRun, Simulation, write_shapes, write_trajectory};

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
    /// Relative tolerance of the time integration, in [1e-12, 1e-2].
    #[arg(
        long,
        value_name = "TOL",
        default_value_t = 1e-6,
        allow_hyphen_values = true
    )]
    rel_tol: f64,
    /// Trajectory CSV: time_s,x_um,y_um,head_angle_rad at every step.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Tail shapes over the last period, 16 instants: time_s,tail,node,x_um,y_um.
    #[arg(long, value_name = "FILE")]
    shapes: Option<PathBuf>,
    /// Summary JSON: mean_velocity_um_s, head_angle_amplitude_rad, periods, steps, ...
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
        let doc = summary(&args, &sim, &run, freq);
        twotail::io::write_text(path, &serde_json::to_string_pretty(&doc)?)?;
    }
    let r = &run.result;
    println!(
        "mean velocity {:.6} um/s (steady model {:.6} um/s), head angle amplitude {:.5} rad, {} periods, {} steps, {:.2} s",
        r.mean_velocity * 1e6,
        run.steady.velocity * 1e6,
        r.head_angle_amplitude,
        r.periods,
        r.info.steps,
        run.elapsed_s
    );
    Ok(())
}

fn summary(
    args: &SimulateArgs,
    sim: &Simulation,
    run: &PeriodicRun,
    freq: f64,
) -> serde_json::Value {
    let r = &run.result;
    json!({
        "mean_velocity_um_s": r.mean_velocity * 1e6,
        "head_angle_amplitude_rad": r.head_angle_amplitude,
        "periods": r.periods,
        "steps": r.info.steps,
        "rejected_steps": r.info.rejected,
        "rhs_evaluations": r.info.evaluations,
        "frequency_hz": freq,
        "ratio": sim.robot.tails.ratio,
        "segments": args.segments,
        "rel_tol": args.rel_tol,
        "period_velocities_um_s": r.period_velocities.iter().map(|v| v * 1e6).collect::<Vec<_>>(),
        "steady_velocity_um_s": run.steady.velocity * 1e6,
        "steady_head_angle_amplitude_rad": run.steady.head_angle.norm(),
    })
}

fn schedule(args: &SimulateArgs, sim: &Simulation, path: &std::path::Path) -> anyhow::Result<()> {
    let schedule = twotail::magnet::schedule::DriveSchedule::from_csv(path)?;
    let run = sim.run_schedule(&schedule).map_err(flagged)?;
    if let Some(out) = &args.out {
        write_trajectory(out, &run.trajectory)?;
    }
    let rows: Vec<serde_json::Value> = run
        .segments
        .iter()
        .zip(&schedule.segments)
        .map(|(r, s)| {
            json!({
                "start_s": r.span.0,
                "end_s": r.span.1,
                "frequency_hz": s.frequency,
                "omega_z_rad": s.heading,
                "mean_velocity_um_s": r.mean_velocity * 1e6,
                "max_heading_deviation_rad": r.max_heading_deviation,
            })
        })
        .collect();
    if let Some(path) = &args.summary {
        let summary = json!({ "segments": rows, "steps": run.info.steps, "rejected_steps": run.info.rejected });
        twotail::io::write_text(path, &serde_json::to_string_pretty(&summary)?)?;
    }
    println!(
        "{:>10} {:>10} {:>12} {:>12} {:>18} {:>22}",
        "start_s",
        "end_s",
        "frequency_hz",
        "omega_z_rad",
        "mean_velocity_um_s",
        "max_heading_dev_rad"
    );
    for (r, s) in run.segments.iter().zip(&schedule.segments) {
        println!(
            "{:>10.3} {:>10.3} {:>12} {:>12} {:>18.4} {:>22.4}",
            r.span.0,
            r.span.1,
            s.frequency,
            s.heading,
            r.mean_velocity * 1e6,
            r.max_heading_deviation
        );
    }
    println!("{} steps in {:.2} s", run.info.steps, run.elapsed_s);
    Ok(())
}
