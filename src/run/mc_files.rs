//! The files of a finished Monte Carlo: samples, summaries, histograms.

#[cfg(feature = "plot")]
use super::monte_carlo::GroupRun;
use super::monte_carlo::{McOutput, MonteCarloSpec};
use crate::error::Result;
use serde_json::json;
use std::path::Path;

/// `samples.csv`: one row per sample of every run.
pub(super) fn samples_csv(spec: &MonteCarloSpec, output: &McOutput, path: &Path) -> Result<()> {
    let first = &output.runs[0].0.setup;
    let mut columns = vec!["group_ratio".to_string(), "sample".to_string()];
    columns.extend(first.inputs.iter().map(|u| u.parameter.name().to_string()));
    columns.push("reversal_hz".into());
    columns.extend(
        spec.frequencies
            .iter()
            .map(|f| format!("velocity_um_s_at_{f}_hz")),
    );
    let mut rows = Vec::new();
    for (g, r) in &output.runs {
        for (k, s) in r.samples.iter().enumerate() {
            let mut row = vec![g.group.as_ref().map(|x| x.ratio), Some(k as f64)];
            row.extend(s.values.iter().map(|&v| Some(v)));
            row.push(s.reversal_hz);
            row.extend(s.velocities_um_s.iter().map(|&v| Some(v)));
            rows.push(row);
        }
    }
    crate::io::write_table(path, &columns, &rows)
}

/// `summary.csv`: one row per run and quantity.
pub(super) fn summary_csv(spec: &MonteCarloSpec, output: &McOutput, path: &Path) -> Result<()> {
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
    for (g, r) in &output.runs {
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
        for (j, &f) in spec.frequencies.iter().enumerate() {
            let s = r.speeds[j];
            let mut row = vec![gr.map(|x| x.ratio), Some(f), Some(s.n as f64)];
            row.extend([s.mean, s.sd, s.q05, s.q50, s.q95].map(Some));
            row.extend([None; 4]);
            rows.push(row);
        }
    }
    crate::io::write_table(path, &columns, &rows)
}

/// `summary.json`: what produced it, and every run's inputs and results.
pub(super) fn summary_json(spec: &MonteCarloSpec, output: &McOutput, path: &Path) -> Result<()> {
    let doc = json!({
        "produced_by": {
            "program": "twotail uncertainty",
            "version": env!("CARGO_PKG_VERSION"),
            "config": spec.labels.config,
            "model": spec.model.name(),
            "geometry": spec.geometry.name(),
            "samples": spec.samples,
            "seed": spec.seed,
            "vary": spec.labels.vary,
            "groups": spec.labels.groups,
        },
        "runs": output.runs.iter().map(|(g, r)| json!({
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
            "speeds": spec.frequencies.iter().zip(&r.speeds)
                .map(|(f, s)| json!({"frequency_hz": f, "velocity_um_s": s})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    crate::io::write_json(path, &doc)
}

/// A run's name in picture titles.
#[cfg(feature = "plot")]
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

/// The histograms of the reversal frequency and of each speed, per run.
#[cfg(feature = "plot")]
pub(super) fn histograms(spec: &MonteCarloSpec, output: &McOutput, dir: &Path) -> Result<()> {
    let ext = spec.picture_format.ext();
    for (g, r) in &output.runs {
        reversal_histogram(spec, g, r, &dir.join(format!("reversal_{}.{ext}", g.label)))?;
        for (j, f) in spec.frequencies.iter().enumerate() {
            let v: Vec<f64> = r.samples.iter().map(|s| s.velocities_um_s[j]).collect();
            let s = r.speeds[j];
            crate::plot::histogram(
                &dir.join(format!("velocity_{}_at_{f}_hz.{ext}", g.label)),
                &format!("mean velocity at {f} Hz, {}", title(g)),
                "mean velocity (um/s)",
                &v,
                spec.bins,
                &[(
                    s.mean,
                    format!("mean {:.3}, sd {:.3}", s.mean, s.sd),
                    crate::study::pictures::PALETTE[0],
                )],
            )?;
        }
    }
    Ok(())
}

#[cfg(feature = "plot")]
fn reversal_histogram(
    spec: &MonteCarloSpec,
    g: &GroupRun,
    r: &crate::uncertainty::McResult,
    path: &Path,
) -> Result<()> {
    use crate::study::pictures::{MEASURED, PALETTE};
    let Some(s) = r.reversal else {
        return Ok(());
    };
    let values: Vec<f64> = r.samples.iter().filter_map(|s| s.reversal_hz).collect();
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
    crate::plot::histogram(
        path,
        &format!(
            "reversal frequency, {} ({} samples)",
            title(g),
            values.len()
        ),
        "reversal frequency (Hz)",
        &values,
        spec.bins,
        &markers,
    )
}
