//! The files of a finished Monte Carlo: samples, summaries, histograms.

use super::monte_carlo::{GroupRun, McOutput, MonteCarloSpec};
use crate::error::Result;
use crate::study::uncertainty::McResult;
use serde_json::json;
use std::path::Path;

/// `samples.csv`, one row per sample of every run: its bytes and columns.
pub(super) fn samples_csv(
    spec: &MonteCarloSpec,
    output: &McOutput,
    path: &Path,
) -> Result<(Vec<u8>, crate::fs::table::Columns)> {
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
    let bytes = crate::fs::table::table_bytes(&path.display().to_string(), &columns, &rows)?;
    Ok((bytes, crate::fs::table::columns_of(&columns, &rows)))
}

/// `summary.csv`: one row per run and quantity.
pub(super) fn summary_csv(
    spec: &MonteCarloSpec,
    output: &McOutput,
    path: &Path,
) -> Result<Vec<u8>> {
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
        "in_band",
        "above_band",
        "below_band",
        "band_low_hz",
        "band_high_hz",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    for (g, r) in &output.runs {
        let ratio = g.group.as_ref().map(|x| x.ratio);
        rows.push(reversal_row(g, r));
        for (j, &f) in spec.frequencies.iter().enumerate() {
            let s = r.speeds[j];
            let mut row = vec![ratio, Some(f), Some(s.n as f64)];
            row.extend([s.mean, s.sd, s.q05, s.q50, s.q95].map(Some));
            row.extend([None; 9]);
            rows.push(row);
        }
    }
    crate::fs::table::table_bytes(&path.display().to_string(), &columns, &rows)
}

/// The reversal row of `summary.csv`: the summary of the reversals in the
/// band (`n` = `in_band`), the measured value, the counts and the band.
fn reversal_row(g: &GroupRun, r: &McResult) -> Vec<Option<f64>> {
    let gr = g.group.as_ref();
    let s = r.reversal_in_band;
    let count = |n: usize| Some(n as f64);
    vec![
        gr.map(|x| x.ratio),
        None,
        count(s.map_or(0, |s| s.n)),
        s.map(|s| s.mean),
        s.map(|s| s.sd),
        s.map(|s| s.q05),
        s.map(|s| s.q50),
        s.map(|s| s.q95),
        gr.and_then(|x| x.reversal_hz),
        gr.and_then(|x| x.sd_hz),
        count(r.without_reversal),
        count(r.outside_band),
        count(r.in_band),
        count(r.above_band),
        count(r.below_band),
        Some(r.band_hz[0]),
        Some(r.band_hz[1]),
    ]
}

/// `summary.json`: what produced it, and every run's inputs and results.
pub(super) fn summary_json(spec: &MonteCarloSpec, output: &McOutput) -> serde_json::Value {
    json!({
        "produced_by": spec.labels.json("twotail uncertainty", json!({
            "model": spec.model.name(),
            "geometry": spec.geometry.name(),
            "samples": spec.samples,
            "seed": spec.seed,
        })),
        "runs": output.runs.iter().map(|(g, r)| json!({
            "label": g.label,
            "inputs": g.setup.inputs.iter().map(|u| json!({
                "parameter": u.parameter.name(), "mean": u.mean, "sd": u.sd, "distribution": u.distribution,
            })).collect::<Vec<_>>(),
            "measured_reversal_hz": g.group.as_ref().and_then(|x| x.reversal_hz),
            "measured_sd_hz": g.group.as_ref().and_then(|x| x.sd_hz),
            "band_hz": r.band_hz,
            "reversal_in_band_hz": r.reversal_in_band,
            "in_band": r.in_band,
            "outside_band": r.outside_band,
            "above_band": r.above_band,
            "below_band": r.below_band,
            "without_reversal": r.without_reversal,
            "redraws": r.redraws,
            "at_means": r.at_means,
            "speeds": spec.frequencies.iter().zip(&r.speeds)
                .map(|(f, s)| json!({"frequency_hz": f, "velocity_um_s": s})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// A run's name in picture titles.
#[cfg(feature = "plot")]
fn title(g: &GroupRun) -> String {
    match &g.group {
        Some(r) => format!("group of ratio {} ± {}", r.ratio, r.ratio_sd.unwrap_or(0.0)),
        None => "all inputs".into(),
    }
}

/// The histograms of the reversal frequency and of each speed, per run.
#[cfg(feature = "plot")]
pub(super) fn histograms(
    spec: &MonteCarloSpec,
    output: &McOutput,
    dir: &Path,
    out: &mut crate::fs::Outputs,
) -> Result<()> {
    use crate::plot::render;
    let ext = spec.picture_format.ext();
    let size = spec.picture_size;
    for (g, r) in &output.runs {
        let path = dir.join(format!("reversal_{}.{ext}", g.label));
        if r.reversal_in_band.is_some() {
            let bytes = render(&path, size, |file| reversal_histogram(spec, g, r, file))?;
            out.add(path, bytes);
        } else {
            // An earlier run's histogram would show reversals this one lacks.
            out.retire(path);
        }
        for (j, f) in spec.frequencies.iter().enumerate() {
            let v: Vec<f64> = r.samples.iter().map(|s| s.velocities_um_s[j]).collect();
            let s = r.speeds[j];
            let path = dir.join(format!("velocity_{}_at_{f}_hz.{ext}", g.label));
            let bytes = render(&path, size, |file| {
                crate::plot::histogram(
                    file,
                    &format!("mean velocity at {f} Hz, {}", title(g)),
                    "mean velocity (µm/s)",
                    &v,
                    spec.bins,
                    &[(
                        s.mean,
                        format!("mean {:.3} µm/s, sd {:.3} µm/s", s.mean, s.sd),
                        crate::study::pictures::PALETTE[0],
                    )],
                )
            })?;
            out.add(path, bytes);
        }
    }
    Ok(())
}

/// The histogram of the reversal frequencies in the drive band
/// ([`crate::study::uncertainty::in_band_reversals`]), with the model's mean and
/// 5/95 % quantiles, the measured value, the band's top (and its bottom if
/// it falls inside the axis), and the counts in and out of the band; none
/// if no sample reverses in the band.
#[cfg(feature = "plot")]
fn reversal_histogram(
    spec: &MonteCarloSpec,
    g: &GroupRun,
    r: &McResult,
    file: crate::plot::PictureFile<'_>,
) -> Result<()> {
    use crate::study::pictures::{BAND_EDGE, MEASURED, PALETTE};
    let Some(s) = r.reversal_in_band else {
        return Ok(());
    };
    let band = r.band_hz;
    let mut markers = vec![
        (
            s.mean,
            format!("model mean {:.3} Hz, sd {:.3} Hz", s.mean, s.sd),
            PALETTE[0],
        ),
        (
            s.q05,
            format!("model 5 % / 95 %: {:.3} / {:.3} Hz", s.q05, s.q95),
            PALETTE[1],
        ),
        (s.q95, String::new(), PALETTE[1]),
    ];
    let spreads = g.group.as_ref().and_then(|x| {
        let (value, sd) = (x.reversal_hz?, x.sd_hz.unwrap_or(0.0));
        let label = format!("measured {value} ± {sd} Hz");
        let colour = MEASURED;
        Some(crate::plot::Spread {
            value,
            sd,
            label,
            colour,
        })
    });
    markers.push((
        band[1],
        format!("top of the drive band, {} Hz", band[1]),
        BAND_EDGE,
    ));
    let bottom = format!("bottom of the drive band, {} Hz", band[0]);
    crate::plot::Histogram {
        title: format!("reversal frequency in the drive band, {}", title(g)),
        x_label: "reversal frequency (Hz)".into(),
        bins: spec.bins,
        markers,
        spreads: spreads.into_iter().collect(),
        edges: vec![(band[0], bottom, BAND_EDGE)],
        notes: band_notes(r),
    }
    .write(
        file,
        &crate::study::uncertainty::in_band_reversals(&r.samples, band),
    )
}

/// The counts of a run as legend lines: the samples with a reversal in the
/// band, and those without one split by where their lowest reversal lies.
#[cfg(feature = "plot")]
fn band_notes(r: &McResult) -> Vec<String> {
    let n = r.samples.len();
    let mut notes = vec![format!(
        "{} of {n} reverse in the band ({})",
        r.in_band,
        percent(r.in_band, n)
    )];
    if r.outside_band > 0 {
        notes.push(format!(
            "{} not in the band ({}): {} above, {} below, {} no reversal",
            r.outside_band,
            percent(r.outside_band, n),
            r.above_band,
            r.below_band,
            r.without_reversal
        ));
    }
    notes
}

/// `part` as a percentage of `whole`, one decimal: `21.0 %`.
pub(super) fn percent(part: usize, whole: usize) -> String {
    format!("{:.1} %", 100.0 * part as f64 / whole.max(1) as f64)
}
