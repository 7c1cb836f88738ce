//! `twotail design`: inverse design within the drive's band.

use super::calibrate::{ModelFlags, PictureFormat};
use super::pictures::{PALETTE, ratio_grid, steady_reversal_curve};
use clap::{Args, Subcommand};
use serde_json::json;
use std::path::{Path, PathBuf};
use twotail::design::{SteeringPair, ratio_for_reversal};
use twotail::geometry::Geometry;
use twotail::plot::{Chart, Series, SeriesStyle, xy_chart};
use twotail::predict::Predictor;
use twotail::sweep::Grid;

#[derive(Args)]
pub struct DesignArgs {
    #[command(subcommand)]
    pub mode: DesignMode,
}

#[derive(Subcommand)]
pub enum DesignMode {
    /// The length ratio that puts the reversal at a target frequency, with its sensitivities.
    Reversal(ReversalDesignArgs),
    /// Two robots steered independently by frequency alone: ratios and short tails that
    /// maximise the windows where they swim opposite ways.
    Steer(SteerArgs),
}

#[derive(Args)]
pub struct ReversalDesignArgs {
    #[command(flatten)]
    pub model: ModelFlags,
    /// The target reversal frequency (Hz), in (0, 1e6].
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub target_hz: f64,
    /// What stays fixed as the ratio changes: fixed-short (the robot file's short tail),
    /// fixed-long or fixed-total.
    #[arg(long, value_name = "G", default_value = "fixed-short")]
    pub geometry: String,
    /// Largest ratio searched, in (1.02, 100].
    #[arg(
        long,
        value_name = "R",
        default_value_t = 3.0,
        allow_hyphen_values = true
    )]
    pub max_ratio: f64,
    /// Output folder (created if missing): design_reversal.csv, .json and a picture.
    #[arg(long, value_name = "DIR", default_value = "design")]
    pub out: PathBuf,
    /// Format of the picture.
    #[arg(long, value_enum, default_value_t = PictureFormat::Svg)]
    pub format: PictureFormat,
}

#[derive(Args)]
pub struct SteerArgs {
    #[command(flatten)]
    pub model: ModelFlags,
    /// Candidate ratios, each in [1, 100]: a list or START:STOP:COUNT.
    #[arg(
        long,
        value_name = "R",
        default_value = "1.1:3:20",
        allow_hyphen_values = true
    )]
    pub ratio: String,
    /// Candidate short-tail lengths (um), each in (0, 1e4]: a list or START:STOP:COUNT.
    #[arg(
        long,
        value_name = "L",
        default_value = "100:400:16",
        allow_hyphen_values = true
    )]
    pub short_um: String,
    /// How many of the best pairs to report, in [1, 1000].
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub keep: usize,
    /// Output folder (created if missing): design_steering.csv, .json and a picture.
    #[arg(long, value_name = "DIR", default_value = "design")]
    pub out: PathBuf,
    /// Format of the picture.
    #[arg(long, value_enum, default_value_t = PictureFormat::Svg)]
    pub format: PictureFormat,
    #[command(flatten)]
    pub shard: super::runs::ShardArgs,
}

/// Largest steering search: 1000 robots, about 500,000 pairs.
const MAX_CANDIDATES: usize = 1000;

pub fn run_design(args: DesignArgs) -> anyhow::Result<()> {
    match args.mode {
        DesignMode::Reversal(a) => run_reversal_design(a),
        DesignMode::Steer(a) => run_steer(a),
    }
}

/// Checks, before any work, that the output folder `out` can be made (it
/// is not a file; its parent exists) and that none of `files` in it is a
/// directory, so that writing cannot fail half-way for those reasons.
pub fn check_output_dir(out: &Path, files: &[String]) -> anyhow::Result<()> {
    let bad = |message: String| -> anyhow::Error {
        twotail::Error::InvalidInput {
            name: "--out".into(),
            message,
        }
        .into()
    };
    if out.exists() && !out.is_dir() {
        return Err(bad(format!(
            "'{}' exists and is not a folder",
            out.display()
        )));
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !out.exists() && !parent.is_dir() {
        return Err(bad(format!(
            "the folder '{}' of '{}' does not exist",
            parent.display(),
            out.display()
        )));
    }
    for f in files {
        let p = out.join(f);
        if p.is_dir() {
            return Err(bad(format!(
                "'{}' is a directory, where the output file {f} goes",
                p.display()
            )));
        }
    }
    Ok(())
}

/// Creates the output folder (after [`check_output_dir`] and the work).
pub fn output_dir(out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).map_err(|source| twotail::Error::Io {
        path: out.to_owned(),
        source,
    })?;
    Ok(())
}

pub fn write_json(path: &Path, doc: &serde_json::Value) -> anyhow::Result<()> {
    twotail::io::atomic_write(path, |w| {
        writeln!(
            w,
            "{}",
            serde_json::to_string_pretty(doc).expect("JSON values serialise")
        )
        .map_err(|source| twotail::Error::Io {
            path: path.to_owned(),
            source,
        })
    })?;
    Ok(())
}

fn run_reversal_design(args: ReversalDesignArgs) -> anyhow::Result<()> {
    let reference = args.model.robot()?;
    let predictor = args.model.predictor()?;
    let pool = args.model.pool()?;
    let geometry = Geometry::parse("--geometry", &args.geometry)?;
    if !(args.target_hz.is_finite() && args.target_hz > 0.0 && args.target_hz <= 1e6) {
        return Err(
            twotail::Error::invalid("--target-hz", args.target_hz, "a value in (0, 1e6]").into(),
        );
    }
    if !(args.max_ratio.is_finite() && args.max_ratio > 1.02 && args.max_ratio <= 100.0) {
        return Err(twotail::Error::invalid(
            "--max-ratio",
            args.max_ratio,
            "a value in (1.02, 100]",
        )
        .into());
    }
    let pic = format!("design_reversal.{}", args.format.ext());
    check_output_dir(
        &args.out,
        &[
            "design_reversal.csv".into(),
            "design_reversal.json".into(),
            pic,
        ],
    )?;
    let designs = pool.install(|| {
        ratio_for_reversal(
            &reference,
            geometry,
            &predictor,
            args.target_hz,
            args.max_ratio,
        )
    })?;
    let band = reference.drive.band_hz;
    if designs.is_empty() {
        println!(
            "no ratio in [1.02, {}] reverses at {} Hz with the {} model and geometry {geometry}",
            args.max_ratio,
            args.target_hz,
            predictor.kind.name()
        );
    } else {
        println!(
            "ratio     short_um   long_um  reversal_hz  dfr/dratio_hz  dln f/dln r  dln f/dln a  dln f/dln E  ratio +-(10% f)"
        );
        for d in &designs {
            println!(
                "{:<9.5} {:>8.2} {:>9.2} {:>12.5} {:>14.4} {:>12.4} {:>12.4} {:>12.4} {:>15.4}",
                d.ratio,
                d.short_length_um,
                d.long_length_um,
                d.reversal_hz,
                d.dfr_dratio_hz,
                d.log_sensitivity_ratio,
                d.log_sensitivity_radius,
                d.log_sensitivity_modulus,
                d.ratio_tolerance_10pct
            );
        }
    }
    if !(band[0]..=band[1]).contains(&args.target_hz) {
        eprintln!(
            "twotail: note: {} Hz lies outside the robot's drive band {}-{} Hz",
            args.target_hz, band[0], band[1]
        );
    }
    let columns: Vec<String> = [
        "ratio",
        "short_length_um",
        "long_length_um",
        "reversal_hz",
        "dfr_dratio_hz",
        "log_sensitivity_ratio",
        "log_sensitivity_radius",
        "log_sensitivity_modulus",
        "ratio_tolerance_10pct",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<Option<f64>>> = designs
        .iter()
        .map(|d| {
            [
                d.ratio,
                d.short_length_um,
                d.long_length_um,
                d.reversal_hz,
                d.dfr_dratio_hz,
                d.log_sensitivity_ratio,
                d.log_sensitivity_radius,
                d.log_sensitivity_modulus,
                d.ratio_tolerance_10pct,
            ]
            .map(Some)
            .to_vec()
        })
        .collect();
    output_dir(&args.out)?;
    twotail::io::write_table(&args.out.join("design_reversal.csv"), &columns, &rows)?;
    write_json(
        &args.out.join("design_reversal.json"),
        &json!({
            "produced_by": {"program": "twotail design reversal", "version": env!("CARGO_PKG_VERSION"),
                "config": args.model.config.as_ref().map(|p| p.display().to_string()),
                "model": predictor.kind.name(), "geometry": geometry.name()},
            "target_hz": args.target_hz,
            "designs": designs,
            "robots": designs.iter().map(|d| geometry.robot(&reference, d.ratio, None, "design")).collect::<twotail::Result<Vec<_>>>()?,
        }),
    )?;
    // Picture: the steady model's reversal frequency along the ratio, the target, the designs.
    let ratios = ratio_grid(1.02, args.max_ratio, 120);
    let curve = pool.install(|| steady_reversal_curve(&reference, geometry, &ratios));
    let mut chart = Chart {
        title: format!(
            "designing for a reversal at {} Hz ({geometry})",
            args.target_hz
        ),
        x_label: "length ratio l_long / l_short".into(),
        y_label: "reversal frequency (Hz)".into(),
        ..Chart::default()
    };
    chart.series.push(Series {
        label: "steady model".into(),
        points: curve,
        x_err: vec![],
        y_err: vec![],
        style: SeriesStyle::Line,
        colour: PALETTE[1],
    });
    if !designs.is_empty() {
        chart.series.push(Series {
            label: format!("design ({} model)", predictor.kind.name()),
            points: designs.iter().map(|d| (d.ratio, d.reversal_hz)).collect(),
            x_err: designs
                .iter()
                .map(|d| d.ratio_tolerance_10pct.min(args.max_ratio))
                .collect(),
            y_err: vec![],
            style: SeriesStyle::Markers,
            colour: PALETTE[0],
        });
    }
    chart
        .hlines
        .push((args.target_hz, format!("target {} Hz", args.target_hz)));
    let pic = args
        .out
        .join(format!("design_reversal.{}", args.format.ext()));
    xy_chart(&pic, &chart)?;
    println!(
        "wrote {}/design_reversal.csv, .json and .{} (error bars: the ratio error that moves the reversal by 10 %)",
        args.out.display(),
        args.format.ext()
    );
    Ok(())
}

fn run_steer(args: SteerArgs) -> anyhow::Result<()> {
    let reference = args.model.robot()?;
    run_steer_with(args, reference, None)
}

/// What a sharded or resumed steering search records of itself.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SteerManifest {
    format: String,
    version: String,
    command: String,
    chunks: usize,
    chunk_size: usize,
    robot_digest: String,
    robot: twotail::Robot,
    config: Option<String>,
    model: String,
    segments: usize,
    ratio: String,
    short_um: String,
    keep: usize,
    picture_format: String,
}

/// `twotail merge` of steering-search parts.
pub fn merge_steer(text: &str, chunks: Vec<Vec<u8>>, out: &Path) -> anyhow::Result<()> {
    let m: SteerManifest =
        super::runs::read_manifest(text, "steering", |m: &SteerManifest| m.version.clone())?;
    let (model, format, shard) = super::runs::rebuilt_flags(
        m.config,
        &m.model,
        m.segments,
        &m.picture_format,
        m.chunk_size,
    );
    let args = SteerArgs {
        model,
        ratio: m.ratio,
        short_um: m.short_um,
        keep: m.keep,
        out: out.to_owned(),
        format,
        shard,
    };
    run_steer_with(args, m.robot, Some(chunks))
}

fn run_steer_with(
    args: SteerArgs,
    reference: twotail::Robot,
    merged: Option<Vec<Vec<u8>>>,
) -> anyhow::Result<()> {
    let predictor = args.model.predictor()?;
    let pool = args.model.pool()?;
    let ratios = Grid::parse("--ratio", &args.ratio, 1.0, 100.0)?;
    if let Some(&r) = ratios.values().iter().find(|&&r| r <= 1.0) {
        return Err(twotail::Error::invalid(
            "--ratio",
            r,
            "values > 1 (identical tails do not swim)",
        )
        .into());
    }
    let shorts = Grid::parse("--short-um", &args.short_um, 0.0, 1e4)?;
    for &l in shorts.values() {
        for &r in ratios.values() {
            let mut rob = reference.clone();
            rob.tails.short_length_um = l;
            rob.tails.ratio = r;
            if let Err(e) = rob.validate() {
                return Err(twotail::Error::InvalidInput {
                    name: "--short-um".into(),
                    message: format!("short tail {l} um with ratio {r}: {e}"),
                }
                .into());
            }
        }
    }
    if !(1..=1000).contains(&args.keep) {
        return Err(twotail::Error::invalid(
            "--keep",
            args.keep as f64,
            "a whole number in [1, 1000]",
        )
        .into());
    }
    let n = ratios.len() * shorts.len();
    if n > MAX_CANDIDATES {
        return Err(twotail::Error::invalid(
            "candidate robots (--ratio x --short-um)",
            n as f64,
            format!("at most {MAX_CANDIDATES} (the pairs grow as its square)"),
        )
        .into());
    }
    let pic = format!("design_steering.{}", args.format.ext());
    check_output_dir(
        &args.out,
        &[
            "design_steering.csv".into(),
            "design_steering.json".into(),
            pic,
        ],
    )?;
    let started = std::time::Instant::now();
    // The candidates in chunks (resumable, shardable), then the pairs.
    let robots = twotail::design::steering_robots(&reference, ratios.values(), shorts.values())?;
    let chunk = super::runs::chunk_size(
        &args.shard,
        if predictor.kind == twotail::predict::ModelKind::Nonlinear {
            1
        } else {
            32
        },
    )?;
    let range = |c: usize| c * chunk..((c + 1) * chunk).min(robots.len());
    let manifest = SteerManifest {
        format: "twotail-parts/1".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        command: "design-steer".into(),
        chunks: robots.len().div_ceil(chunk),
        chunk_size: chunk,
        robot_digest: twotail::shard::digest(reference.to_json().as_bytes()),
        robot: reference.clone(),
        config: args.model.config.as_ref().map(|p| p.display().to_string()),
        model: predictor.kind.name().into(),
        segments: args.model.segments,
        ratio: args.ratio.clone(),
        short_um: args.short_um.clone(),
        keep: args.keep,
        picture_format: args.format.ext().into(),
    };
    let mut parts_used = None;
    let chunks = match merged {
        Some(c) => c,
        None => {
            let shard = super::runs::shard_of(&args.shard)?;
            let dir = super::runs::parts_dir(&args.shard, &args.out)?;
            let text =
                serde_json::to_string_pretty(&manifest).expect("a manifest serialises") + "\n";
            let parts = twotail::shard::Parts::open(&dir, &text)?;
            let (computed, owned) =
                super::runs::compute(&pool, &parts, shard, &|c| range(c).len(), &|c| {
                    let mut out = Vec::new();
                    for rob in &robots[range(c)] {
                        let cand = twotail::design::candidate(&reference, &predictor, rob)?;
                        out.extend(serde_json::to_vec(&cand).expect("a candidate serialises"));
                        out.push(b'\n');
                    }
                    Ok(out)
                })?;
            if !shard.is_whole() {
                super::runs::shard_done(shard, &parts, computed, owned, &args.out);
                return Ok(());
            }
            let chunks = (0..parts.chunks())
                .map(|c| parts.read(c))
                .collect::<twotail::Result<Vec<_>>>()?;
            parts_used = Some(parts);
            chunks
        }
    };
    let mut candidates = Vec::with_capacity(robots.len());
    for (c, bytes) in chunks.iter().enumerate() {
        for line in std::str::from_utf8(bytes)?.lines() {
            let cand: twotail::design::Candidate = serde_json::from_str(line)
                .map_err(|e| anyhow::anyhow!("chunk {c} of the steering search: {e}"))?;
            candidates.push(cand);
        }
    }
    if candidates.len() != robots.len() {
        anyhow::bail!(
            "{} candidates in the chunks for a search of {}",
            candidates.len(),
            robots.len()
        );
    }
    let pairs =
        pool.install(|| twotail::design::pairs_of(&reference, &predictor, &candidates, args.keep))?;
    if let Some(parts) = parts_used {
        if !args.shard.keep_parts {
            parts.remove()?;
        }
    }
    let band = reference.drive.band_hz;
    println!(
        "{} candidate robots, {} pairs, searched in {:.2} s ({} model, band {}-{} Hz)",
        candidates.len(),
        candidates.len() * (candidates.len() - 1) / 2,
        started.elapsed().as_secs_f64(),
        predictor.kind.name(),
        band[0],
        band[1]
    );
    println!(
        "rank  robot 1 (ratio, short/long um)   robot 2                      window A: 1 fwd, 2 back   window B: 1 back, 2 fwd   narrower (Hz)  slowest (um/s)"
    );
    for (k, p) in pairs.iter().enumerate() {
        let w = |w: &Option<twotail::design::Window>| {
            w.as_ref().map_or("none".to_string(), |w| {
                format!("{:.2}-{:.2} Hz", w.low_hz, w.high_hz)
            })
        };
        println!(
            "{:<5} {:<5.3} {:>6.1}/{:<6.1}             {:<5.3} {:>6.1}/{:<6.1}          {:<25} {:<25} {:>8.3} {:>14.4}",
            k + 1,
            p.robot_1.ratio,
            p.robot_1.short_length_um,
            p.robot_1.long_length_um,
            p.robot_2.ratio,
            p.robot_2.short_length_um,
            p.robot_2.long_length_um,
            w(&p.window_a),
            w(&p.window_b),
            p.score_hz,
            p.slowest_um_s
        );
    }
    write_steering(&args, &pairs, &predictor, &reference)?;
    if pairs.is_empty() {
        println!(
            "no pair found; wrote {}/design_steering.csv and .json",
            args.out.display()
        );
    } else {
        println!(
            "wrote {}/design_steering.csv, .json and .{}",
            args.out.display(),
            args.format.ext()
        );
    }
    Ok(())
}

fn write_steering(
    args: &SteerArgs,
    pairs: &[SteeringPair],
    predictor: &Predictor,
    reference: &twotail::Robot,
) -> anyhow::Result<()> {
    let columns: Vec<String> = [
        "rank",
        "ratio_1",
        "short_length_um_1",
        "long_length_um_1",
        "ratio_2",
        "short_length_um_2",
        "long_length_um_2",
        "window_a_low_hz",
        "window_a_high_hz",
        "window_a_velocity_1_um_s",
        "window_a_velocity_2_um_s",
        "window_b_low_hz",
        "window_b_high_hz",
        "window_b_velocity_1_um_s",
        "window_b_velocity_2_um_s",
        "narrower_window_hz",
        "slowest_um_s",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<Option<f64>>> = pairs
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let w = |w: &Option<twotail::design::Window>| match w {
                Some(w) => [
                    Some(w.low_hz),
                    Some(w.high_hz),
                    Some(w.velocity_1_um_s),
                    Some(w.velocity_2_um_s),
                ],
                None => [None; 4],
            };
            let mut row = vec![
                Some((k + 1) as f64),
                Some(p.robot_1.ratio),
                Some(p.robot_1.short_length_um),
                Some(p.robot_1.long_length_um),
                Some(p.robot_2.ratio),
                Some(p.robot_2.short_length_um),
                Some(p.robot_2.long_length_um),
            ];
            row.extend(w(&p.window_a));
            row.extend(w(&p.window_b));
            row.push(Some(p.score_hz));
            row.push(Some(p.slowest_um_s));
            row
        })
        .collect();
    output_dir(&args.out)?;
    twotail::io::write_table(&args.out.join("design_steering.csv"), &columns, &rows)?;
    write_json(
        &args.out.join("design_steering.json"),
        &json!({
            "produced_by": {"program": "twotail design steer", "version": env!("CARGO_PKG_VERSION"),
                "config": args.model.config.as_ref().map(|p| p.display().to_string()),
                "model": predictor.kind.name(), "ratio": args.ratio, "short_um": args.short_um},
            "pairs": pairs,
        }),
    )?;
    // Picture: the best pair's speeds across the band, windows shaded.
    let Some(best) = pairs.first() else {
        return Ok(());
    };
    let band = reference.drive.band_hz;
    let freqs: Vec<f64> = (0..=200)
        .map(|i| band[0] + (band[1] - band[0]) * i as f64 / 200.0)
        .collect();
    let robot = |c: &twotail::design::Candidate| {
        let mut r = reference.clone();
        r.tails.short_length_um = c.short_length_um;
        r.tails.ratio = c.ratio;
        r
    };
    let steady = Predictor::steady();
    let mut chart = Chart {
        title: "two robots steered by frequency alone (best pair)".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "mean velocity (um/s), steady model".into(),
        ..Chart::default()
    };
    for (k, c) in [&best.robot_1, &best.robot_2].into_iter().enumerate() {
        let r = robot(c);
        let points = freqs
            .iter()
            .map(|&f| Ok((f, steady.velocity(&r, f)? * 1e6)))
            .collect::<twotail::Result<Vec<_>>>()?;
        chart.series.push(Series {
            label: format!(
                "robot {}: ratio {:.3}, tails {:.0}/{:.0} um",
                k + 1,
                c.ratio,
                c.short_length_um,
                c.long_length_um
            ),
            points,
            x_err: vec![],
            y_err: vec![],
            style: SeriesStyle::Line,
            colour: PALETTE[k],
        });
    }
    if let Some(w) = &best.window_a {
        chart.bands.push((w.low_hz, w.high_hz, PALETTE[0]));
    }
    if let Some(w) = &best.window_b {
        chart.bands.push((w.low_hz, w.high_hz, PALETTE[1]));
    }
    chart.hlines.push((0.0, String::new()));
    xy_chart(
        &args
            .out
            .join(format!("design_steering.{}", args.format.ext())),
        &chart,
    )?;
    Ok(())
}
