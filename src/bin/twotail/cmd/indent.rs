//! `twotail indent`: the tail modulus from nanoindentation curves
//! (Oliver-Pharr, [`twotail::indent`]).

use crate::args::{Files, RobotArgs, bad, check_files, check_output, flagged};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use twotail::indent::{IndentParams, Tip, analyse};

#[derive(Args)]
pub struct IndentArgs {
    /// A curve: CSV with columns depth_nm,load_un (others, such as time_s, ignored). Repeat for several.
    #[arg(long, value_name = "FILE", required = true, num_args = 1..)]
    curve: Vec<PathBuf>,
    /// Tip shape for the contact area.
    #[arg(long, value_enum, default_value_t = TipArg::Sphere)]
    tip: TipArg,
    /// Tip radius (um) of a sphere or paraboloid, in (0, 1e4].
    #[arg(
        long,
        value_name = "R",
        default_value_t = 25.0,
        allow_hyphen_values = true
    )]
    tip_radius_um: f64,
    /// Tip Young's modulus (Pa), > 0.
    #[arg(
        long,
        value_name = "PA",
        default_value_t = 1141e9,
        allow_hyphen_values = true
    )]
    tip_modulus_pa: f64,
    /// Tip Poisson ratio, in (-1, 0.5].
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 0.07,
        allow_hyphen_values = true
    )]
    tip_poisson: f64,
    /// Sample Poisson ratio, in (-1, 0.5].
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 0.2,
        allow_hyphen_values = true
    )]
    sample_poisson: f64,
    /// Contact-depth geometry factor epsilon, in (0, 1].
    #[arg(
        long,
        value_name = "EPS",
        default_value_t = 0.75,
        allow_hyphen_values = true
    )]
    epsilon: f64,
    /// Fraction of the unloading fitted, from the top, in (0, 1].
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.8,
        allow_hyphen_values = true
    )]
    fit_fraction: f64,
    /// Output CSV, one row per curve.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write a robot file (the default robot, or --config) with the mean modulus as tails.youngs_modulus_pa.
    #[arg(long, value_name = "FILE")]
    robot_out: Option<PathBuf>,
    /// The robot to update for --robot-out.
    #[command(flatten)]
    robot: RobotArgs,
    /// Draw each curve with its fitted unloading law into this directory, as <curve name>.svg.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    size: crate::args::SizeArgs,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TipArg {
    /// A sphere: A = pi (2 R h_c - h_c^2).
    Sphere,
    /// Its small-depth approximation: A = 2 pi R h_c.
    Paraboloid,
    /// A Berkovich pyramid: A = 24.5 h_c^2.
    Berkovich,
}

impl IndentArgs {
    /// The analysis parameters of the flags, validated.
    fn params(&self) -> anyhow::Result<IndentParams> {
        let r = self.tip_radius_um;
        let params = IndentParams {
            tip: match self.tip {
                TipArg::Sphere => Tip::Sphere(r / 1e6),
                TipArg::Paraboloid => Tip::Paraboloid(r / 1e6),
                TipArg::Berkovich => Tip::Berkovich,
            },
            tip_modulus: self.tip_modulus_pa,
            tip_poisson: self.tip_poisson,
            sample_poisson: self.sample_poisson,
            epsilon: self.epsilon,
            fit_fraction: self.fit_fraction,
        };
        params.validate().map_err(flagged)?;
        Ok(params)
    }
}

pub fn indent(args: IndentArgs) -> anyhow::Result<()> {
    let params = args.params()?;
    for (flag, p) in [("--out", &args.out), ("--robot-out", &args.robot_out)] {
        if let Some(p) = p {
            check_output(flag, p)?;
        }
    }
    let mut files = Files::new().input("--config", args.robot.config.as_deref());
    for c in &args.curve {
        files = files.input("--curve", Some(c));
    }
    let files = files
        .output("--out", args.out.as_deref())
        .output("--robot-out", args.robot_out.as_deref());
    check_files(files)?;
    let robot = args.robot.robot()?;
    let size = args.size.size()?;
    if let Some(dir) = &args.plot {
        if !dir.is_dir() {
            return Err(bad(
                "--plot",
                format!("'{}' is not a directory", dir.display()),
            ));
        }
    }
    let mut results = Vec::new();
    let mut curves = Vec::new();
    for path in &args.curve {
        let (h, p) = twotail::study::indentation::read_curve(path)?;
        let res = analyse(&path.display().to_string(), &h, &p, &params)?;
        if res.negative_loads > 0 {
            eprintln!(
                "twotail: note: {}: {} negative loads (noise near contact, adhesion at pull-off), below the unloading fit window, which they do not enter",
                path.display(),
                res.negative_loads
            );
        }
        results.push(res);
        curves.push((h, p));
    }
    if let Some(dir) = &args.plot {
        draw_curves(&args.curve, &curves, &results, (dir, size))?;
    }
    let names: Vec<String> = args.curve.iter().map(|p| p.display().to_string()).collect();
    print!(
        "{}",
        twotail::study::indentation::results_table(&names, &results)
    );
    let (mean, sd) = twotail::study::indentation::modulus_mean_sd(&results);
    println!(
        "E = {:.4} +- {:.4} GPa (mean +- sd, n = {})",
        mean / 1e9,
        sd / 1e9,
        results.len()
    );
    let mut set = twotail::outputs::OutputSet::new();
    if let Some(out) = &args.out {
        set.write_with(out, |p| {
            twotail::study::indentation::write_results_csv(p, &names, &results)
        })?;
    }
    if let Some(path) = &args.robot_out {
        let robot = twotail::study::indentation::robot_with_modulus(robot, &names, &results)?;
        set.write(path, robot.to_json().as_bytes())?;
    }
    set.commit()?;
    for path in args.out.iter().chain(&args.robot_out) {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Draws each curve of `paths` with its fitted unloading law into `dir`,
/// as `<curve name>.svg` of `size`.
fn draw_curves(
    paths: &[PathBuf],
    curves: &[(Vec<f64>, Vec<f64>)],
    results: &[twotail::indent::IndentResult],
    (dir, size): (&std::path::Path, twotail::io::PictureSize),
) -> anyhow::Result<()> {
    for ((path, (h, p)), res) in paths.iter().zip(curves).zip(results) {
        let stem = path
            .file_stem()
            .map_or("curve".into(), |s| s.to_string_lossy().into_owned());
        let title = format!(
            "{}: E = {:.4} GPa",
            path.display(),
            res.youngs_modulus / 1e9
        );
        let file = dir.join(format!("{stem}.svg"));
        twotail::plot::indentation_curve((file.as_path(), size), h, p, res, &title)?;
    }
    Ok(())
}
