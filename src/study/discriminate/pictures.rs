//! The pictures of a discrimination study: the measured reversal
//! frequencies and speeds against the variants of lowest joint AIC, and
//! every variant's AIC and leave-one-out error, data set by data set.

use super::report::fitted;
use super::{DataSet, DiscriminateSpec, Discrimination};
use crate::error::Result;
use crate::fs::Outputs;
use crate::plot::{Chart, SeriesStyle, xy_chart};
use crate::study::fit::FitResult;
use crate::study::fit::render::{Fitted, estimates_label, loo_rms};
use crate::study::pictures::{PALETTE, measured_reversals, reversal_chart, series, speed_chart};
use std::path::Path;

/// How many variants the reversal and speed pictures draw.
pub const DRAWN: usize = 6;
/// The largest AIC difference the AIC picture shows.
pub const AIC_SHOWN: f64 = 100.0;
/// The largest leave-one-out error (in sds) the error picture shows.
pub const LOO_SHOWN: f64 = 10.0;

/// The joint fits of lowest AIC (at most [`DRAWN`]), labelled
/// `#12 fixed-long, near wall: radius 2.75 ± 0.11 µm`.
fn best_joint<'a>(spec: &DiscriminateSpec, d: &'a Discrimination) -> Vec<(String, &'a FitResult)> {
    let sd = spec.effective_sd(DataSet::Joint, spec.first_joint_sd());
    let mut fits = fitted(d, DataSet::Joint, sd);
    fits.sort_by(|a, b| a.1.0.goodness.aic.total_cmp(&b.1.0.goodness.aic));
    fits.iter()
        .take(DRAWN)
        .map(|(v, (r, _))| {
            (
                format!(
                    "#{} {}, {}: {}",
                    v.number,
                    v.geometry,
                    v.fluid(),
                    estimates_label(r)
                ),
                r,
            )
        })
        .collect()
}

/// The series of each data set's fits against the variant number, the
/// value of each from `value` (`None`: left out), shown up to `shown`.
fn per_variant(
    spec: &DiscriminateSpec,
    d: &Discrimination,
    value: &dyn Fn(&Fitted, f64) -> Option<f64>,
    shown: f64,
) -> Chart {
    let mut chart = Chart::default();
    for (k, &(data, sd)) in spec.fits().iter().enumerate() {
        let sd = spec.effective_sd(data, sd);
        let fits = fitted(d, data, sd);
        let least = fits
            .iter()
            .map(|f| f.1.0.goodness.aic)
            .fold(f64::INFINITY, f64::min);
        let points: Vec<(f64, f64)> = fits
            .iter()
            .filter_map(|(v, f)| Some((v.number as f64, value(f, least)?.min(shown))))
            .collect();
        let label = match (data, sd) {
            (DataSet::Joint, Some(sd)) => format!("joint, speeds' sd {sd} um/s"),
            _ => format!("{} alone", data.name()),
        };
        if !points.is_empty() {
            chart.series.push(series(
                label,
                points,
                SeriesStyle::Markers,
                PALETTE[k % PALETTE.len()],
            ));
        }
    }
    chart.x_label = "variant (as numbered in discriminate.csv)".into();
    chart.y_range = Some((0.0, shown * 1.05));
    chart
}

/// Adds the study's pictures to `files`, in the folder `out`:
/// `discriminate_reversals`, `discriminate_speeds`, `discriminate_aic` and
/// `discriminate_loo`.
///
/// # Errors
/// A failure to draw.
pub fn add_pictures(
    files: &mut Outputs,
    spec: &DiscriminateSpec,
    d: &Discrimination,
    out: &Path,
) -> Result<()> {
    let ext = spec.picture_format.ext();
    let best = best_joint(spec, d);
    let data = spec.data(DataSet::Joint, spec.first_joint_sd());
    let mut charts = Vec::new();
    if let Some(measured) = measured_reversals(&data).filter(|_| !best.is_empty()) {
        let mut c = reversal_chart(&best, &data, &spec.predictor, measured);
        c.title = format!(
            "reversal frequency: measured and the {} variants of lowest joint AIC",
            best.len()
        );
        charts.push(("discriminate_reversals", c));
    }
    if !data.speeds.is_empty() && !best.is_empty() {
        let mut c = speed_chart(&best, &data);
        c.title = format!(
            "mean speed: measured and the {} variants of lowest joint AIC",
            best.len()
        );
        charts.push(("discriminate_speeds", c));
    }
    let mut aic = per_variant(
        spec,
        d,
        &|(r, _), least| Some(r.goodness.aic - least),
        AIC_SHOWN,
    );
    aic.title = format!("AIC above the lowest of each data set (shown up to {AIC_SHOWN})");
    aic.y_label = "AIC - lowest AIC".into();
    let mut loo = per_variant(
        spec,
        d,
        &|(_, loo), _| loo.as_deref().and_then(loo_rms),
        LOO_SHOWN,
    );
    loo.title = format!("leave-one-out rms error (shown up to {LOO_SHOWN} sd)");
    loo.y_label = "rms held-out error (sd)".into();
    charts.extend([("discriminate_aic", aic), ("discriminate_loo", loo)]);
    for (name, chart) in charts.iter().filter(|(_, c)| !c.series.is_empty()) {
        let path = out.join(format!("{name}.{ext}"));
        let bytes = crate::plot::render(&path, spec.picture_size, |f| xy_chart(f, chart))?;
        files.add(&path, bytes);
    }
    Ok(())
}
