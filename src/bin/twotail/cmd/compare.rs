//! `twotail compare`: measurements, the paper's model and this crate's
//! models side by side ([`twotail::study::compare`]).

use crate::args::{Files, FolderPictures, RobotArgs, ThreadArgs, flagged, robot_file};
use clap::Args;
use std::path::PathBuf;
use twotail::data::measured::Measured;
use twotail::model::TimeDomain;
use twotail::study::compare::{CompareRequest, comparison_outputs};
use twotail::study::fit::SdMeaning;

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "Robot for the reversal frequencies (its short tail, head, radius...)",
))))]
pub struct CompareArgs {
    #[command(flatten)]
    config: RobotArgs,
    /// Robot for the speeds: a robot file or a shipped robot's name; default: figure5, the
    /// paper's Figure 5 robot (data/robots/figure5.json).
    #[arg(long, value_name = "FILE|NAME")]
    speeds_config: Option<PathBuf>,
    /// Measured reversal frequencies (ratio,reversal_hz,sd_hz[,ratio_sd]); default: Figure 6.
    #[arg(long, value_name = "FILE")]
    reversals: Option<PathBuf>,
    /// Measured speeds (ratio,frequency_hz,velocity_um_s,sd_um_s); default: Figure 5.
    #[arg(long, value_name = "FILE")]
    speeds: Option<PathBuf>,
    /// Models to run, comma-separated: steady, nonlinear (the time-domain one takes about a
    /// minute here), nonlocal (the steady model with nonlocal hydrodynamics, a few seconds).
    #[arg(long, value_name = "LIST", default_value_t = CompareRequest::default().models)]
    models: String,
    /// How the groups' tail lengths follow their ratio, one or more of fixed-short,
    /// fixed-long, fixed-total, explicit.
    #[arg(long, value_name = "LIST", default_value_t = CompareRequest::default().geometry)]
    geometry: String,
    /// Segments per tail of the time-domain model, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = TimeDomain::default().segments)]
    segments: usize,
    #[command(flatten)]
    threads: ThreadArgs,
    /// Output folder (created if missing): tables (CSV, JSON) and pictures.
    #[arg(long, value_name = "DIR", default_value = "compare")]
    out: PathBuf,
    #[command(flatten)]
    pictures: FolderPictures,
    /// What the sds of the data stand for: spread (the between-robot spread of a group, as
    /// given) or mean (the error of the group mean, sd / sqrt(n), where the row gives n).
    #[arg(long, value_name = "MEANING", default_value = "spread")]
    sd: String,
}

impl CompareArgs {
    /// The library's request of the flags.
    fn request(&self) -> anyhow::Result<CompareRequest> {
        Ok(CompareRequest {
            config: self.config.clone(),
            speeds_config: self.speeds_config.clone(),
            reversals: self.reversals.clone().map(Measured::File),
            speeds: self.speeds.clone().map(Measured::File),
            models: self.models.clone(),
            geometry: self.geometry.clone(),
            segments: Some(self.segments),
            sd: SdMeaning::parse("--sd", &self.sd)?,
            picture_format: self.pictures.format,
            picture_size: self.pictures.size,
        })
    }
}

pub fn compare(args: CompareArgs) -> anyhow::Result<()> {
    let pool = args.threads.pool()?;
    let files = Files::new()
        .named_by(crate::args::flag_name)
        .input("config", args.config.file())
        .input("speeds_config", robot_file(args.speeds_config.as_deref()))
        .input("reversals", args.reversals.as_deref())
        .input("speeds", args.speeds.as_deref());
    files.check().map_err(flagged)?;
    let spec = args.request()?.spec().map_err(flagged)?;
    files
        .check_in_folder("out", &args.out, &spec.output_files())
        .map_err(flagged)?;
    if let Some(note) = spec.note(pool.current_num_threads()) {
        eprintln!("twotail: {note}");
    }
    let started = std::time::Instant::now();
    let c = pool.install(|| spec.compute())?;
    let elapsed = started.elapsed().as_secs_f64();
    pool.install(|| comparison_outputs(&spec, &c, &args.out))?
        .commit()?;
    crate::out(spec.report(&c, &args.out, elapsed))?;
    Ok(())
}
