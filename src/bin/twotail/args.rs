//! The flag groups several commands share, defined once, and the checks of
//! output paths made before any work.

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use twotail::BeamModel;
use twotail::model::{Model, ModelKind};
use twotail::run::{RunOptions, Shard};

/// The robot: `--config` and `--set` (each command says what the robot is
/// to it, [`config_help`]).
pub use twotail::data::robots::RobotChoice as RobotArgs;

/// The robot, the model and the threads of a study.
#[derive(Args, Clone)]
pub struct StudyBase {
    #[command(flatten)]
    pub robot: RobotArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub threads: ThreadArgs,
}

/// The help of `--config` for a command that uses the robot as `role`
/// says: what it takes and its default.
pub fn config_help(role: &str) -> String {
    format!(
        "{role}: a robot file (JSON, see `twotail params`) or a shipped robot's name (`twotail \
         params --list`; an existing file of that name wins) [default: the paper's Figure 2a \
         robot, figure2a]"
    )
}

/// The help of `--chunk-size` for a command whose chunks hold `units`
/// (`points (ratio x frequency)`) of the library's job `kind`, with the
/// library's defaults.
pub fn chunk_help(units: &str, kind: &str) -> String {
    let steady = twotail::run::default_chunk(kind, true);
    let nonlinear = twotail::run::default_chunk(kind, false);
    format!(
        "The {units} per chunk, in [1, {}]: a chunk is what a killed run can lose and the \
         smallest share of the work [default: {steady} with the steady model, {nonlinear} with \
         the time-domain one, a fraction of a second of work]",
        twotail::run::MAX_CHUNK_SIZE
    )
}

pub use twotail::data::robots::{file_of as robot_file, label_of as robot_label};

/// The model and its own settings; each model supplies its defaults.
#[derive(Args, Clone)]
pub struct ModelArgs {
    /// The model: steady-periodic (linear) or time-domain (geometrically nonlinear).
    #[arg(long, value_enum, default_value_t = ModelKind::default())]
    pub model: ModelKind,
    /// Beam theory of the steady model's tails [default: timoshenko-rayleigh] (the time-domain
    /// tails are euler-bernoulli).
    #[arg(long, value_enum)]
    pub beam: Option<BeamModel>,
    /// Hydrodynamics of the steady model [default: rft]: resistive-force theory, or nonlocal
    /// (every body's flow on every other, exact wall images; about 0.2 ms a point and 0.1 s a
    /// robot).
    #[arg(long, value_enum)]
    pub hydro: Option<twotail::hydro::Hydrodynamics>,
    /// Segments per tail of the time-domain model, in [2, 400] [default: 32].
    #[arg(long, value_name = "N")]
    pub segments: Option<usize>,
}

impl ModelArgs {
    /// The model of the flags, validated; a flag the chosen model does not
    /// use is refused.
    pub fn model(&self) -> anyhow::Result<Model> {
        Model::named(self.model.name(), self.beam, self.hydro, self.segments).map_err(flagged)
    }
}

/// The worker threads.
#[derive(Args, Clone)]
pub struct ThreadArgs {
    #[arg(long, value_name = "N", help = format!(
        "Worker threads, in [1, {}] [default: one per core]. Results do not depend on it",
        twotail::run::threads::MAX_THREADS
    ))]
    pub threads: Option<usize>,
}

impl ThreadArgs {
    /// The worker pool of `--threads`. Its token is never cancelled: Ctrl-C
    /// ends the command as the signal does.
    pub fn pool(&self) -> anyhow::Result<rayon::ThreadPool> {
        twotail::run::threads::thread_pool(self.threads, &twotail::cancel::Token::new())
            .map_err(flagged)
    }
}

/// A ratio x frequency grid.
#[derive(Args, Clone)]
pub struct GridArgs {
    /// Length ratios l_long / l_short, each in [1, 100]: a list `1.25,1.5,2` or a range `START:STOP:COUNT`.
    /// Overrides the robot file's tails.ratio; the short tail keeps its length.
    #[arg(
        long,
        value_name = "R",
        default_value = twotail::study::sweep::DEFAULT_RATIOS,
        allow_hyphen_values = true
    )]
    pub ratio: String,
    /// Drive frequencies in Hz, each in [1e-6, 1e6] (and where the tails' sperm numbers are at
    /// least 0.01): a list or a range `START:STOP:COUNT`.
    #[arg(
        long,
        value_name = "F",
        default_value = twotail::study::sweep::DEFAULT_FREQUENCIES,
        allow_hyphen_values = true
    )]
    pub freq: String,
}

impl GridArgs {
    /// The two axes, parsed and range-checked.
    pub fn grids(
        &self,
    ) -> anyhow::Result<(twotail::study::sweep::Grid, twotail::study::sweep::Grid)> {
        use twotail::domain::{FREQUENCY_HZ, RATIO};
        let ratios = twotail::study::sweep::Grid::parse_in("--ratio", &self.ratio, &RATIO)?;
        let freqs = twotail::study::sweep::Grid::parse_in("--freq", &self.freq, &FREQUENCY_HZ)?;
        Ok((ratios, freqs))
    }
}

/// Sharding and resuming.
#[derive(Args, Clone)]
pub struct ShardArgs {
    /// Compute a share of the run: K/N (0 <= K < N) takes every N-th chunk from K on and only
    /// writes its chunks into the parts folder; `slurm` takes K and N from the job array
    /// (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT). Join the shards with `twotail merge`.
    #[arg(long, value_name = "K/N|slurm")]
    pub shard: Option<String>,
    /// Folder of the finished chunks and the run's manifest [default: the output path with
    /// .parts appended: res.csv.parts]. Running the same command again skips the chunks
    /// already there (resume).
    #[arg(long, value_name = "DIR")]
    pub parts: Option<PathBuf>,
    /// Keep the parts folder after the output is assembled.
    #[arg(long)]
    pub keep_parts: bool,
    /// Units of work per chunk, in [1, 1000000] (each command says which units and their
    /// default); what a killed run can lose.
    #[arg(long, value_name = "N")]
    pub chunk_size: Option<usize>,
}

impl ShardArgs {
    /// The run options for the output `out`, checked.
    pub fn options<'a>(
        &self,
        out: &Path,
        progress: &'a dyn twotail::progress::Progress,
    ) -> anyhow::Result<RunOptions<'a>> {
        let shard = match &self.shard {
            None => Shard::WHOLE,
            Some(t) => Shard::parse("--shard", t, &|k| std::env::var(k).ok())?,
        };
        Ok(RunOptions {
            shard,
            parts: self.parts_dir(out)?,
            chunk_size: self.chunk_size,
            keep_parts: self.keep_parts,
            refine_reversals: false,
            progress,
            command: Some(command_line()),
        })
    }

    /// `files` with the parts folder of the output `out`, in which no
    /// output may lie.
    pub fn files(&self, files: Files, out: &Path) -> anyhow::Result<Files> {
        Ok(files.input_folder("parts", &self.parts_dir(out)?))
    }

    fn parts_dir(&self, out: &Path) -> anyhow::Result<PathBuf> {
        twotail::run::parts_dir(self.parts.as_deref(), out).map_err(flagged)
    }

    /// The flag that asked for a sharded or resumable run, if any.
    pub fn given(&self) -> Option<&'static str> {
        let given = [
            ("--shard", self.shard.is_some()),
            ("--parts", self.parts.is_some()),
            ("--keep-parts", self.keep_parts),
        ];
        given.iter().find(|(_, set)| *set).map(|(flag, _)| *flag)
    }
}

/// A picture next to a data output.
#[derive(Args, Clone)]
pub struct PlotArgs {
    /// Picture, SVG or PNG by extension [default: the output path with .svg].
    #[arg(long, value_name = "FILE", conflicts_with = "no_plot")]
    pub plot: Option<PathBuf>,
    /// Do not draw the picture.
    #[arg(long)]
    pub no_plot: bool,
    #[command(flatten)]
    pub size: twotail::plot::PictureSize,
}

/// The format and size of the pictures a command draws into its folder.
#[derive(Args, Clone)]
pub struct FolderPictures {
    /// Format of the pictures.
    #[arg(long, value_enum, default_value_t = twotail::plot::PictureFormat::Svg)]
    pub format: twotail::plot::PictureFormat,
    #[command(flatten)]
    pub size: twotail::plot::PictureSize,
}

impl PlotArgs {
    /// The picture's path for the output `out` (checked), or `None`.
    pub fn picture(&self, out: &Path) -> anyhow::Result<Option<PathBuf>> {
        twotail::fs::picture_beside(self.plot.as_deref(), self.no_plot, out).map_err(flagged)
    }
}

/// An input error naming `flag`.
pub fn bad(flag: &str, message: String) -> anyhow::Error {
    twotail::Error::input(flag, message).into()
}

/// The library's setting names whose flag is not the name with `-` for
/// `_`, and their flags.
const RENAMED: [(&str, &str); 5] = [
    ("bounds", "--bound"),
    ("frequency_hz", "--freq"),
    ("max_periods", "--periods"),
    ("width_px", "--width"),
    ("height_px", "--height"),
];

/// The flag that sets the library's setting `name`: by one rule the name
/// with `-` for `_` (`chunk_size`, `--chunk-size`), but for [`RENAMED`];
/// `None` if no command has that flag (a robot file's field, a file).
fn flag_of(name: &str) -> Option<String> {
    static FLAGS: std::sync::OnceLock<std::collections::BTreeSet<String>> =
        std::sync::OnceLock::new();
    let known = FLAGS.get_or_init(|| {
        let mut all = std::collections::BTreeSet::new();
        let mut todo = vec![<crate::Cli as clap::CommandFactory>::command()];
        while let Some(cmd) = todo.pop() {
            all.extend(
                cmd.get_arguments()
                    .filter_map(|a| a.get_long())
                    .map(|l| format!("--{l}")),
            );
            todo.extend(cmd.get_subcommands().cloned());
        }
        all
    });
    let flag = RENAMED.iter().find(|(n, _)| *n == name).map_or_else(
        || format!("--{}", name.replace('_', "-")),
        |(_, f)| f.to_string(),
    );
    known.contains(&flag).then_some(flag)
}

/// The library's setting `name` as the flag that sets it, or as it is.
pub fn flag_name(name: &str) -> String {
    flag_of(name).unwrap_or_else(|| name.to_string())
}

/// A library error about a setting, with the setting named by its flag.
pub fn flagged(e: twotail::Error) -> anyhow::Error {
    use twotail::Error::{InvalidInput, InvalidParameter};
    let flag = flag_name;
    match e {
        InvalidParameter {
            name,
            value,
            expected,
        } => twotail::Error::invalid(flag(&name), value, expected).into(),
        InvalidInput { name, message } => bad(&flag(&name), message),
        other => other.into(),
    }
}

pub use twotail::fs::files::Files;

/// A progress bar on stderr (hidden when stderr is not a terminal); notes
/// go to stderr as `twotail: ...`. Each stage of the work (a sweep's points,
/// then its reversals) runs the bar afresh with its own unit.
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar counting `unit`s.
    pub fn new(unit: &str) -> Bar {
        let bar = ProgressBar::new(0);
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg} ({eta} left)",
            )
            .expect("a valid template"),
        );
        bar.set_message(unit.to_string());
        Bar(bar)
    }
}

impl twotail::progress::Progress for Bar {
    fn stage(&self, unit: &str) {
        self.0.set_message(unit.to_string());
    }
    fn start(&self, total: u64) {
        // After a stage has finished (and cleared) the bar, run it again.
        self.0.reset();
        self.0.set_length(total);
    }
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
    fn note(&self, message: &str) {
        self.0.suspend(|| eprintln!("twotail: {message}"));
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// Runs the study `job` on `pool` as the shard flags say, with a progress
/// bar: a share prints what it did; a whole study commits its files at
/// `out` and prints its lines.
pub fn run_study(
    pool: &rayon::ThreadPool,
    job: &twotail::run::JobSpec,
    shard: &ShardArgs,
    out: &Path,
) -> anyhow::Result<()> {
    let bar = Bar::new(job.progress_unit());
    let options = shard.options(out, &bar)?;
    let ended = pool.install(|| twotail::run::run_to_end(job, &options, out));
    match ended.map_err(flagged)? {
        twotail::run::Ended::Share(r) => crate::out(r.summary(out))?,
        twotail::run::Ended::Whole(done) => {
            done.outputs.commit()?;
            crate::out(done.summary)?;
        }
    }
    Ok(())
}

/// This process's command line, for the parts folder's log.
pub fn command_line() -> String {
    std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join(" ")
}
