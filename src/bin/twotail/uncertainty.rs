//! `twotail uncertainty`: Monte Carlo propagation of measurement spreads.

use super::calibrate::ModelFlags;
use super::pictures::{MEASURED, PALETTE};
use clap::Args;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::{Path, PathBuf};
use twotail::Robot;
use twotail::experiment::{self, ReversalRecord};
use twotail::geometry::Geometry;
use twotail::parameter::Parameter;
use twotail::predict::ModelKind;
use twotail::uncertainty::{Distribution, McResult, McSetup, Sample, Uncertain, summarize_run};

#[derive(Args)]
pub struct UncertaintyArgs {
    #[command(flatten)]
    pub model: ModelFlags,
    /// An uncertain parameter NAME=MEAN:SD, or NAME=MEAN:SD:uniform (uniform on mean +- sqrt(3) sd);
    /// normal by default, truncated to the valid range. Repeatable. NAME as in the robot file
    /// (ratio, radius_um, youngs_modulus_pa, short_length_um, viscosity_pa_s, ...).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// Run once per group of a reversal CSV (ratio, ratio_sd, and optionally reversal_hz,
    /// sd_hz to compare with), drawing each group's ratio from N(ratio, ratio_sd) on top of
    /// --vary. `paper` = the Figure 6 groups. Default without --vary: the Figure 6 groups
    /// with the modulus 0.58 +- 0.054 GPa (the paper's own spreads).
    #[arg(long, value_name = "FILE|paper")]
    pub groups: Option<String>,
    /// How the tail lengths follow a drawn ratio: fixed-short, fixed-long or fixed-total.
    #[arg(long, value_name = "G", default_value = "fixed-short")]
    pub geometry: String,
    /// Samples per run, in [1, 10000000].
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub samples: usize,
    /// Seed of the random streams: the same seed gives the same bytes on any number of threads.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Frequencies (Hz) at which to report the speed, comma-separated.
    #[arg(long, value_name = "LIST")]
    pub speed_at: Option<String>,
    /// Histogram bins, in [1, 1000].
    #[arg(long, value_name = "N", default_value_t = 40)]
    pub bins: usize,
    /// Output folder (created if missing): samples.csv, summary.csv, summary.json and histograms.
    #[arg(long, value_name = "DIR", default_value = "uncertainty")]
    pub out: PathBuf,
    /// Format of the pictures.
    #[arg(long, value_enum, default_value_t = super::calibrate::PictureFormat::Svg)]
    pub format: super::calibrate::PictureFormat,
    #[command(flatten)]
    pub shard: super::runs::ShardArgs,
}

/// One Monte Carlo run: its label, the group it stands for, and the result.
struct GroupRun {
    label: String,
    group: Option<ReversalRecord>,
    setup: McSetup,
    result: Option<McResult>,
}

pub fn run_uncertainty(args: UncertaintyArgs) -> anyhow::Result<()> {
    let reference = args.model.robot()?;
    run_with(args, reference, None, None)
}

/// What a sharded or resumed Monte Carlo records of itself: the command
/// line as given, and what it read (the robot file and a groups file), so
/// that `merge` can rebuild it on another machine.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct McManifest {
    format: String,
    version: String,
    command: String,
    chunks: usize,
    chunk_size: usize,
    robot_digest: String,
    robot: Robot,
    groups_read: Option<Vec<ReversalRecord>>,
    config: Option<String>,
    model: String,
    segments: usize,
    vary: Vec<String>,
    groups: Option<String>,
    geometry: String,
    samples: usize,
    seed: u64,
    speed_at: Option<String>,
    bins: usize,
    picture_format: String,
}

/// `twotail merge` of uncertainty parts: the run rebuilt from its manifest,
/// its samples from the chunks, and the outputs as one run writes them.
pub fn merge_uncertainty(text: &str, chunks: Vec<Vec<u8>>, out: &Path) -> anyhow::Result<()> {
    let m: McManifest =
        super::runs::read_manifest(text, "uncertainty", |m: &McManifest| m.version.clone())?;
    let (model, format, shard) = super::runs::rebuilt_flags(
        m.config,
        &m.model,
        m.segments,
        &m.picture_format,
        m.chunk_size,
    );
    let args = UncertaintyArgs {
        model,
        vary: m.vary,
        groups: m.groups,
        geometry: m.geometry,
        samples: m.samples,
        seed: m.seed,
        speed_at: m.speed_at,
        bins: m.bins,
        out: out.to_owned(),
        format,
        shard,
    };
    run_with(args, m.robot, Some(m.groups_read), Some(chunks))
}

/// Columns of a chunk line: redraws, the drawn values, the reversal, the speeds.
fn chunk_columns(inputs: usize, frequencies: usize) -> Vec<String> {
    let mut c = vec!["redraws".to_string()];
    c.extend((0..inputs).map(|i| format!("input_{i}")));
    c.push("reversal_hz".into());
    c.extend((0..frequencies).map(|j| format!("velocity_{j}_um_s")));
    c
}

fn run_with(
    args: UncertaintyArgs,
    reference: Robot,
    groups_read: Option<Option<Vec<ReversalRecord>>>,
    merged: Option<Vec<Vec<u8>>>,
) -> anyhow::Result<()> {
    let predictor = args.model.predictor()?;
    let pool = args.model.pool()?;
    let geometry = Geometry::parse("--geometry", &args.geometry)?;
    if geometry == Geometry::Explicit {
        return Err(twotail::Error::InvalidInput {
            name: "--geometry".into(),
            message: "uncertainty needs fixed-short, fixed-long or fixed-total".into(),
        }
        .into());
    }
    let mut inputs: Vec<Uncertain> = args
        .vary
        .iter()
        .map(|s| Uncertain::parse("--vary", s))
        .collect::<twotail::Result<_>>()?;
    let read_groups = |g: &str| -> anyhow::Result<Vec<ReversalRecord>> {
        Ok(match &groups_read {
            Some(Some(rows)) => rows.clone(),
            _ if g == "paper" => experiment::paper::figure6_reversals().rows,
            _ => experiment::read_reversals(Path::new(g))?.rows,
        })
    };
    let groups = match (&args.groups, inputs.is_empty()) {
        (Some(g), _) => Some(read_groups(g)?),
        (None, true) => {
            // data/experiments/indentation_modulus.csv (Figure 3f).
            inputs.push(Uncertain {
                parameter: Parameter::YoungsModulusPa,
                mean: 0.58e9,
                sd: 0.054e9,
                distribution: Distribution::Normal,
            });
            eprintln!(
                "twotail: no --vary: the Figure 6 groups with the paper's spreads (ratio sds of Figure 3, modulus 0.58 +- 0.054 GPa)"
            );
            Some(experiment::paper::figure6_reversals().rows)
        }
        (None, false) => None,
    };
    let frequencies: Vec<f64> = match &args.speed_at {
        Some(text) => {
            twotail::sweep::Grid::parse("--speed-at", text, 0.0, super::MAX_FREQUENCY_HZ)?
                .values()
                .to_vec()
        }
        None => Vec::new(),
    };
    if !(1..=twotail::uncertainty::MAX_SAMPLES).contains(&args.samples) {
        return Err(twotail::Error::invalid(
            "--samples",
            args.samples as f64,
            format!(
                "a whole number in [1, {}]",
                twotail::uncertainty::MAX_SAMPLES
            ),
        )
        .into());
    }
    if !(1..=1000).contains(&args.bins) {
        return Err(twotail::Error::invalid(
            "--bins",
            args.bins as f64,
            "a whole number in [1, 1000]",
        )
        .into());
    }
    let base = McSetup {
        reference: reference.clone(),
        geometry,
        inputs: inputs.clone(),
        predictor: predictor.clone(),
        samples: args.samples,
        seed: args.seed,
        frequencies: frequencies.clone(),
    };
    let mut runs: Vec<GroupRun> = match &groups {
        None => vec![GroupRun {
            label: "all".into(),
            group: None,
            setup: base.clone(),
            result: None,
        }],
        Some(rows) => {
            let mut v = Vec::new();
            for r in rows {
                let Some(sd) = r.ratio_sd else {
                    return Err(twotail::Error::InvalidInput {
                        name: "--groups".into(),
                        message: format!("line {}: a group needs ratio_sd", r.line),
                    }
                    .into());
                };
                if inputs.iter().any(|u| u.parameter == Parameter::Ratio) {
                    return Err(twotail::Error::InvalidInput {
                        name: "--vary".into(),
                        message: "ratio is drawn from each group; do not --vary it with --groups"
                            .into(),
                    }
                    .into());
                }
                let mut s = base.clone();
                s.inputs.insert(
                    0,
                    Uncertain {
                        parameter: Parameter::Ratio,
                        mean: r.ratio,
                        sd,
                        distribution: Distribution::Normal,
                    },
                );
                let mut label = format!("r{}", r.ratio);
                if rows.iter().filter(|x| x.ratio == r.ratio).count() > 1 {
                    label = format!("r{}_line{}", r.ratio, r.line);
                }
                v.push(GroupRun {
                    label,
                    group: Some(r.clone()),
                    setup: s,
                    result: None,
                });
            }
            v
        }
    };
    let vary = |e: twotail::Error| -> anyhow::Error {
        match e {
            twotail::Error::InvalidInput { name, message }
                if name == "inputs" || name == "sample" =>
            {
                twotail::Error::InvalidInput {
                    name: "--vary".into(),
                    message,
                }
                .into()
            }
            other => other.into(),
        }
    };
    for g in &runs {
        g.setup.validate().map_err(vary)?;
    }
    let mut files: Vec<String> = ["samples.csv", "summary.csv", "summary.json"]
        .map(String::from)
        .to_vec();
    for g in &runs {
        files.push(format!("reversal_{}.{}", g.label, args.format.ext()));
        for f in &frequencies {
            files.push(format!(
                "velocity_{}_at_{f}_hz.{}",
                g.label,
                args.format.ext()
            ));
        }
    }
    super::design::check_output_dir(&args.out, &files)?;
    // The work in chunks of samples: resumable, shardable, mergeable.
    let chunk = super::runs::chunk_size(
        &args.shard,
        if predictor.kind == ModelKind::Nonlinear {
            2
        } else {
            256
        },
    )?;
    let per_run = args.samples.div_ceil(chunk);
    let n_inputs = runs[0].setup.inputs.len();
    let columns = chunk_columns(n_inputs, frequencies.len());
    let manifest = McManifest {
        format: "twotail-parts/1".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        command: "uncertainty".into(),
        chunks: runs.len() * per_run,
        chunk_size: chunk,
        robot_digest: twotail::shard::digest(reference.to_json().as_bytes()),
        robot: reference.clone(),
        groups_read: groups.clone(),
        config: args.model.config.as_ref().map(|p| p.display().to_string()),
        model: predictor.kind.name().into(),
        segments: args.model.segments,
        vary: args.vary.clone(),
        groups: args.groups.clone(),
        geometry: args.geometry.clone(),
        samples: args.samples,
        seed: args.seed,
        speed_at: args.speed_at.clone(),
        bins: args.bins,
        picture_format: args.format.ext().into(),
    };
    let started = std::time::Instant::now();
    let range = |c: usize| (c % per_run) * chunk..((c % per_run + 1) * chunk).min(args.samples);
    let mut parts_used = None;
    let chunks: Vec<Vec<u8>> = match merged {
        Some(chunks) => chunks,
        None => {
            let shard = super::runs::shard_of(&args.shard)?;
            let dir = super::runs::parts_dir(&args.shard, &args.out)?;
            let text =
                serde_json::to_string_pretty(&manifest).expect("a manifest serialises") + "\n";
            let parts = twotail::shard::Parts::open(&dir, &text)?;
            let (computed, owned) =
                super::runs::compute(&pool, &parts, shard, &|c| range(c).len(), &|c| {
                    let setup = &runs[c / per_run].setup;
                    let rows = range(c)
                        .map(|k| {
                            let s = setup.sample(k)?;
                            let mut row = vec![Some(s.redraws as f64)];
                            row.extend(s.values.iter().map(|&v| Some(v)));
                            row.push(s.reversal_hz);
                            row.extend(s.velocities_um_s.iter().map(|&v| Some(v)));
                            Ok(row)
                        })
                        .collect::<twotail::Result<Vec<_>>>()?;
                    twotail::io::table_rows("uncertainty chunk", &columns, &rows)
                })
                .map_err(|e| match e.downcast::<twotail::Error>() {
                    Ok(e) => vary(e),
                    Err(e) => e,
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
    if chunks.len() != runs.len() * per_run {
        anyhow::bail!(
            "{} chunks for a run of {}",
            chunks.len(),
            runs.len() * per_run
        );
    }
    for (i, g) in runs.iter_mut().enumerate() {
        let mut samples = Vec::with_capacity(args.samples);
        for chunk in &chunks[i * per_run..(i + 1) * per_run] {
            let text = std::str::from_utf8(chunk)?;
            for row in twotail::io::parse_table_rows("uncertainty chunk", text, columns.len())? {
                samples.push(Sample {
                    redraws: row[0].unwrap_or(0.0) as usize,
                    values: row[1..=n_inputs]
                        .iter()
                        .map(|v| v.unwrap_or(f64::NAN))
                        .collect(),
                    reversal_hz: row[n_inputs + 1],
                    velocities_um_s: row[n_inputs + 2..]
                        .iter()
                        .map(|v| v.unwrap_or(f64::NAN))
                        .collect(),
                });
            }
        }
        g.result = Some(summarize_run(&g.setup, samples).map_err(vary)?);
    }
    let total = (runs.len() * args.samples) as u64;
    let elapsed = started.elapsed().as_secs_f64();
    super::design::output_dir(&args.out)?;
    write_outputs(&args, &runs, &frequencies)?;
    if let Some(parts) = parts_used {
        if !args.shard.keep_parts {
            parts.remove()?;
        }
    }
    print!("{}", table(&runs, &frequencies));
    println!(
        "{} samples in {elapsed:.1} s ({:.0} samples/s on {} threads); wrote {}/samples.csv, summary.csv, summary.json and histograms",
        total,
        total as f64 / elapsed,
        pool.current_num_threads(),
        args.out.display()
    );
    Ok(())
}

/// A run's name in picture titles.
fn title(g: &GroupRun) -> String {
    match &g.group {
        Some(r) => format!(
            "group of ratio {} +- {}",
            r.ratio,
            r.ratio_sd.unwrap_or(0.0)
        ),
        None => "all inputs".into(),
    }
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.3}"))
}

fn table(runs: &[GroupRun], frequencies: &[f64]) -> String {
    let mut out = String::from(
        "run        quantity            measured  model: mean      sd     q05     q50     q95   none in band\n",
    );
    for g in runs {
        let r = g.result.as_ref().expect("ran");
        let measured = g
            .group
            .as_ref()
            .and_then(|x| x.reversal_hz.map(|f| format!("{f} +- {}", fmt(x.sd_hz))))
            .unwrap_or_else(|| {
                if g.group.is_some() {
                    "none".into()
                } else {
                    "-".into()
                }
            });
        let s = r.reversal;
        out += &format!(
            "{:<10} {:<18} {:>10} {:>13} {:>7} {:>7} {:>7} {:>7} {:>9}/{}\n",
            g.label,
            "reversal_hz",
            measured,
            fmt(s.map(|s| s.mean)),
            fmt(s.map(|s| s.sd)),
            fmt(s.map(|s| s.q05)),
            fmt(s.map(|s| s.q50)),
            fmt(s.map(|s| s.q95)),
            r.outside_band,
            r.samples.len()
        );
        for (j, f) in frequencies.iter().enumerate() {
            let s = r.speeds[j];
            out += &format!(
                "{:<10} {:<18} {:>10} {:>13.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3}\n",
                g.label,
                format!("velocity_um_s@{f}Hz"),
                "-",
                s.mean,
                s.sd,
                s.q05,
                s.q50,
                s.q95
            );
        }
    }
    out
}

fn write_outputs(
    args: &UncertaintyArgs,
    runs: &[GroupRun],
    frequencies: &[f64],
) -> anyhow::Result<()> {
    // Samples: one row per sample of every run.
    let names: Vec<String> = runs[0]
        .setup
        .inputs
        .iter()
        .map(|u| u.parameter.name().to_string())
        .collect();
    let mut columns = vec!["group_ratio".to_string(), "sample".to_string()];
    columns.extend(names.iter().cloned());
    columns.push("reversal_hz".into());
    columns.extend(
        frequencies
            .iter()
            .map(|f| format!("velocity_um_s_at_{f}_hz")),
    );
    let mut rows = Vec::new();
    for g in runs {
        let r = g.result.as_ref().expect("ran");
        for (k, s) in r.samples.iter().enumerate() {
            let mut row = vec![g.group.as_ref().map(|x| x.ratio), Some(k as f64)];
            row.extend(s.values.iter().map(|&v| Some(v)));
            row.push(s.reversal_hz);
            row.extend(s.velocities_um_s.iter().map(|&v| Some(v)));
            rows.push(row);
        }
    }
    twotail::io::write_table(&args.out.join("samples.csv"), &columns, &rows)?;
    // Summary: one row per run and quantity.
    let columns: Vec<String> = [
        "group_ratio",
        "frequency_hz",
        "n",
        "mean",
        "sd",
        "q05",
        "q50",
        "q95",
        "measured",
        "measured_sd",
        "without_reversal",
        "outside_band",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    for g in runs {
        let r = g.result.as_ref().expect("ran");
        let gr = g.group.as_ref();
        let s = r.reversal;
        rows.push(vec![
            gr.map(|x| x.ratio),
            None,
            Some(s.map_or(0.0, |s| s.n as f64)),
            s.map(|s| s.mean),
            s.map(|s| s.sd),
            s.map(|s| s.q05),
            s.map(|s| s.q50),
            s.map(|s| s.q95),
            gr.and_then(|x| x.reversal_hz),
            gr.and_then(|x| x.sd_hz),
            Some(r.without_reversal as f64),
            Some(r.outside_band as f64),
        ]);
        for (j, &f) in frequencies.iter().enumerate() {
            let s = r.speeds[j];
            rows.push(vec![
                gr.map(|x| x.ratio),
                Some(f),
                Some(s.n as f64),
                Some(s.mean),
                Some(s.sd),
                Some(s.q05),
                Some(s.q50),
                Some(s.q95),
                None,
                None,
                None,
                None,
            ]);
        }
    }
    twotail::io::write_table(&args.out.join("summary.csv"), &columns, &rows)?;
    let doc = json!({
        "produced_by": {
            "program": "twotail uncertainty",
            "version": env!("CARGO_PKG_VERSION"),
            "config": args.model.config.as_ref().map(|p| p.display().to_string()),
            "model": runs[0].setup.predictor.kind.name(),
            "geometry": args.geometry,
            "samples": args.samples,
            "seed": args.seed,
            "vary": args.vary,
            "groups": args.groups,
        },
        "runs": runs.iter().map(|g| {
            let r = g.result.as_ref().expect("ran");
            json!({
                "label": g.label,
                "inputs": g.setup.inputs.iter().map(|u| json!({
                    "parameter": u.parameter.name(), "mean": u.mean, "sd": u.sd, "distribution": u.distribution,
                })).collect::<Vec<_>>(),
                "measured_reversal_hz": g.group.as_ref().and_then(|x| x.reversal_hz),
                "measured_sd_hz": g.group.as_ref().and_then(|x| x.sd_hz),
                "reversal_hz": r.reversal,
                "without_reversal": r.without_reversal,
                "outside_band": r.outside_band,
                "redraws": r.redraws,
                "at_means": r.at_means,
                "speeds": frequencies.iter().zip(&r.speeds).map(|(f, s)| json!({"frequency_hz": f, "velocity_um_s": s})).collect::<Vec<_>>(),
            })
        }).collect::<Vec<_>>(),
    });
    let path = args.out.join("summary.json");
    twotail::io::atomic_write(&path, |w| {
        writeln!(
            w,
            "{}",
            serde_json::to_string_pretty(&doc).expect("JSON values serialise")
        )
        .map_err(|source| twotail::Error::Io {
            path: path.clone(),
            source,
        })
    })?;
    // Histograms of the reversal frequency, and of each speed.
    for g in runs {
        let r = g.result.as_ref().expect("ran");
        let values: Vec<f64> = r.samples.iter().filter_map(|s| s.reversal_hz).collect();
        if let Some(s) = r.reversal {
            let mut markers = vec![
                (
                    s.mean,
                    format!("model mean {:.3} Hz, sd {:.3}", s.mean, s.sd),
                    PALETTE[0],
                ),
                (s.q05, "model 5 % / 95 %".to_string(), PALETTE[1]),
                (s.q95, String::new(), PALETTE[1]),
            ];
            if let Some(f) = g.group.as_ref().and_then(|x| x.reversal_hz) {
                let sd = g.group.as_ref().and_then(|x| x.sd_hz).unwrap_or(0.0);
                markers.push((f, format!("measured {f} +- {sd} Hz"), MEASURED));
            }
            twotail::plot::histogram(
                &args
                    .out
                    .join(format!("reversal_{}.{}", g.label, args.format.ext())),
                &format!(
                    "reversal frequency, {} ({} samples)",
                    title(g),
                    values.len()
                ),
                "reversal frequency (Hz)",
                &values,
                args.bins,
                &markers,
            )?;
        }
        for (j, f) in frequencies.iter().enumerate() {
            let v: Vec<f64> = r.samples.iter().map(|s| s.velocities_um_s[j]).collect();
            let s = r.speeds[j];
            twotail::plot::histogram(
                &args.out.join(format!(
                    "velocity_{}_at_{f}_hz.{}",
                    g.label,
                    args.format.ext()
                )),
                &format!("mean velocity at {f} Hz, {}", title(g)),
                "mean velocity (um/s)",
                &v,
                args.bins,
                &[(
                    s.mean,
                    format!("mean {:.3}, sd {:.3}", s.mean, s.sd),
                    PALETTE[0],
                )],
            )?;
        }
    }
    Ok(())
}
