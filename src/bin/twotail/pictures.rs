//! Pictures of the calibration commands, built from the library's charts.

use twotail::fit::{FitData, FitResult, HeldOut};
use twotail::plot::{Chart, Series, SeriesStyle, xy_chart};
use twotail::predict::{ModelKind, Predictor};
use twotail::{Result, Robot};

/// Colours of successive models or hypotheses.
pub const PALETTE: [(u8, u8, u8); 6] = [
    (200, 30, 30),
    (30, 110, 200),
    (40, 150, 60),
    (150, 60, 170),
    (230, 140, 20),
    (90, 90, 90),
];
/// The measurements' colour.
pub const MEASURED: (u8, u8, u8) = (0, 0, 0);

/// Ratios from `lo` to `hi` for a model curve.
pub fn ratio_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The first reversal of `robot`'s steady model along `ratios`, with the
/// geometry `g`; points without a reversal are left out.
pub fn steady_reversal_curve(
    robot: &Robot,
    g: twotail::geometry::Geometry,
    ratios: &[f64],
) -> Vec<(f64, f64)> {
    let p = Predictor::steady();
    ratios
        .iter()
        .filter_map(|&r| {
            let rr = g.robot(robot, r, None, "curve").ok()?;
            Some((r, p.first_reversal(&rr).ok()??))
        })
        .collect()
}

/// The measured reversals as a markers series with error bars.
pub fn measured_reversals(data: &FitData) -> Option<Series> {
    let rows: Vec<_> = data
        .reversals
        .iter()
        .filter(|r| r.reversal_hz.is_some())
        .collect();
    if rows.is_empty() {
        return None;
    }
    Some(Series {
        label: "measured".into(),
        points: rows
            .iter()
            .map(|r| (r.ratio, r.reversal_hz.unwrap_or(0.0)))
            .collect(),
        x_err: rows.iter().map(|r| r.ratio_sd.unwrap_or(0.0)).collect(),
        y_err: rows.iter().map(|r| r.sd_hz.unwrap_or(0.0)).collect(),
        style: SeriesStyle::Markers,
        colour: MEASURED,
    })
}

/// The fit's picture: the data with error bars and each hypothesis's fitted
/// model (a curve for the steady model, the fitted points for the
/// time-domain one); reversals if there are any, else speeds.
pub fn fit_picture(
    path: &std::path::Path,
    results: &[(FitResult, Option<Vec<HeldOut>>)],
    data: &FitData,
    _reference: &Robot,
    predictor: &Predictor,
) -> Result<()> {
    let mut chart = Chart::default();
    if let Some(measured) = measured_reversals(data) {
        let (lo, hi) = data
            .reversals
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                (a.min(r.ratio), b.max(r.ratio))
            });
        let ratios = ratio_grid((lo - 0.1).max(1.0), hi + 0.1, 61);
        for (k, (r, _)) in results.iter().enumerate() {
            let colour = PALETTE[k % PALETTE.len()];
            let label = format!("{} fit, {}", r.model, r.geometry);
            let points = match predictor.kind {
                ModelKind::Steady => steady_reversal_curve(&r.robot, r.geometry, &ratios),
                ModelKind::Nonlinear => r
                    .residuals
                    .iter()
                    .filter(|x| x.observation.kind == "reversal")
                    .filter_map(|x| Some((x.observation.ratio, x.predicted?)))
                    .collect(),
            };
            if points.is_empty() {
                continue;
            }
            chart.series.push(Series {
                label,
                points,
                x_err: vec![],
                y_err: vec![],
                style: if predictor.kind == ModelKind::Steady {
                    SeriesStyle::Line
                } else {
                    SeriesStyle::Markers
                },
                colour,
            });
        }
        chart.series.push(measured);
        chart.title = "reversal frequency: measured and fitted".into();
        chart.x_label = "length ratio l_long / l_short".into();
        chart.y_label = "reversal frequency (Hz)".into();
        if let Some(band) = data
            .reversals
            .first()
            .map(|_| results[0].0.robot.drive.band_hz)
        {
            chart
                .hlines
                .push((band[1], format!("drive band top, {} Hz", band[1])));
        }
    } else {
        for (k, (r, _)) in results.iter().enumerate() {
            let points: Vec<(f64, f64)> = r
                .residuals
                .iter()
                .filter_map(|x| Some((x.observation.frequency_hz?, x.predicted?)))
                .collect();
            chart.series.push(Series {
                label: format!("{} fit, {}", r.model, r.geometry),
                points,
                x_err: vec![],
                y_err: vec![],
                style: SeriesStyle::Dashed,
                colour: PALETTE[k % PALETTE.len()],
            });
        }
        chart.series.push(Series {
            label: "measured".into(),
            points: data
                .speeds
                .iter()
                .map(|s| (s.frequency_hz, s.velocity_um_s))
                .collect(),
            x_err: vec![],
            y_err: data
                .speeds
                .iter()
                .map(|s| s.sd_um_s.unwrap_or(0.0))
                .collect(),
            style: SeriesStyle::Markers,
            colour: MEASURED,
        });
        chart.title = "mean speed: measured and fitted".into();
        chart.x_label = "frequency (Hz)".into();
        chart.y_label = "mean velocity (um/s)".into();
        chart.hlines.push((0.0, String::new()));
    }
    xy_chart(path, &chart)
}
