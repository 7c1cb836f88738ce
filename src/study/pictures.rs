//! The pictures of the studies (calibration, design, steering), composed
//! from the charts of [`crate::plot`].

use crate::data::geometry::Geometry;
use crate::error::Result;
use crate::plot::{Chart, PictureFile, Series, SeriesStyle, VelocityGrid, xy_chart};
use crate::robot::Robot;
use crate::study::design::{Candidate, RatioDesign, ReversalTarget, SteeringPair};
use crate::study::fit::{FitData, FitResult, HeldOut};
use crate::study::predict::Predictor;
use crate::study::sweep::{ReversalRow, Sweep};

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
/// Colour of a measured group without a reversal in the band (grey).
pub const NO_REVERSAL: (u8, u8, u8) = (150, 150, 150);
/// Colour of the edges of the drive band in histograms (grey).
pub const BAND_EDGE: (u8, u8, u8) = (128, 128, 128);

/// The velocity map of `sweep` with the reversal frequencies of
/// `reversals` on top, titled `title` ([`crate::plot::velocity_map_titled`]).
pub fn velocity_map<'a>(
    file: impl Into<PictureFile<'a>>,
    sweep: &Sweep,
    reversals: &[ReversalRow],
    title: &str,
) -> Result<()> {
    let velocities = sweep.velocities();
    let roots: Vec<(f64, Vec<f64>)> = reversals
        .iter()
        .map(|r| (r.ratio, r.roots.clone()))
        .collect();
    let grid = VelocityGrid {
        ratios: &sweep.ratios,
        frequencies_hz: &sweep.frequencies,
        velocity_m_s: &velocities,
        reversals: &roots,
    };
    crate::plot::velocity_map_titled(file, &grid, title)
}

/// `n` ratios from `lo` to `hi` for a model curve.
pub fn ratio_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The first reversal of `robot`'s steady model along `ratios`, with the
/// geometry `g`; points without a reversal are left out.
pub fn steady_reversal_curve(robot: &Robot, g: Geometry, ratios: &[f64]) -> Vec<(f64, f64)> {
    let p = Predictor::steady();
    ratios
        .iter()
        .filter_map(|&r| {
            let rr = g.robot(robot, r, None, "curve").ok()?;
            Some((r, p.first_reversal(&rr).ok()??))
        })
        .collect()
}

/// A series without error bars.
pub fn series(
    label: String,
    points: Vec<(f64, f64)>,
    style: SeriesStyle,
    colour: (u8, u8, u8),
) -> Series {
    Series {
        label,
        points,
        x_err: vec![],
        y_err: vec![],
        style,
        colour,
    }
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
pub fn fit<'a>(
    file: impl Into<PictureFile<'a>>,
    results: &[(FitResult, Option<Vec<HeldOut>>)],
    data: &FitData,
    predictor: &Predictor,
) -> Result<()> {
    let chart = match measured_reversals(data) {
        Some(measured) => fit_reversals(results, data, predictor, measured),
        None => fit_speeds(results, data),
    };
    xy_chart(file, &chart)
}

fn fit_reversals(
    results: &[(FitResult, Option<Vec<HeldOut>>)],
    data: &FitData,
    predictor: &Predictor,
    measured: Series,
) -> Chart {
    let curves: Vec<(String, &FitResult)> =
        results.iter().map(|(r, _)| (fitted_label(r), r)).collect();
    reversal_chart(&curves, data, predictor, measured)
}

/// The measured reversal frequencies (`measured`, and the groups without
/// one at the band's top) and each labelled fit's model: a curve along the
/// ratio for the steady model, the fitted points for the time-domain one.
pub fn reversal_chart(
    curves: &[(String, &FitResult)],
    data: &FitData,
    predictor: &Predictor,
    measured: Series,
) -> Chart {
    let mut chart = Chart::default();
    let (lo, hi) = data
        .reversals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.ratio), b.max(r.ratio))
        });
    let ratios = ratio_grid((lo - 0.1).max(1.0), hi + 0.1, 61);
    let steady = predictor.model.is_steady();
    for (k, (label, r)) in curves.iter().enumerate() {
        let points = if steady {
            steady_reversal_curve(&r.robot, r.geometry, &ratios)
        } else {
            r.residuals
                .iter()
                .filter(|x| x.observation.kind == "reversal")
                .filter_map(|x| Some((x.observation.ratio, x.predicted?)))
                .collect()
        };
        if points.is_empty() {
            continue;
        }
        let style = if steady {
            SeriesStyle::Line
        } else {
            SeriesStyle::Markers
        };
        chart.series.push(series(
            label.clone(),
            points,
            style,
            PALETTE[k % PALETTE.len()],
        ));
    }
    chart.series.push(measured);
    let band = curves
        .first()
        .map_or([1.0, 20.0], |c| c.1.robot.drive.band_hz);
    no_reversal_groups(&mut chart, data, band);
    chart.title = "reversal frequency: measured and fitted".into();
    chart.x_label = "length ratio l_long / l_short".into();
    chart.y_label = "reversal frequency (Hz)".into();
    chart
        .hlines
        .push((band[1], format!("drive band top, {} Hz", band[1])));
    chart
}

/// A hypothesis's legend label with its fitted values:
/// `steady fit, fixed-long: radius 2.59 ± 0.25 µm`.
fn fitted_label(r: &FitResult) -> String {
    let values = crate::study::fit::render::estimates_label(r);
    format!("{} fit, {}: {values}", r.model, r.geometry)
}

/// The measured groups without a reversal in the drive band (the
/// ratio-2.14 group of Figure 6), as grey markers with their ratio's sd at
/// the band's top: no reversal below it.
fn no_reversal_groups(chart: &mut Chart, data: &FitData, band: [f64; 2]) {
    let none: Vec<_> = data
        .reversals
        .iter()
        .filter(|r| r.reversal_hz.is_none())
        .collect();
    chart.series.extend(no_reversal_series(&none, band));
}

/// The groups `none`, measured without a reversal in the band, as grey
/// markers with their ratio's sd at the band's top; `None` if there are
/// none.
fn no_reversal_series(
    none: &[&crate::data::experiment::ReversalRecord],
    band: [f64; 2],
) -> Option<Series> {
    (!none.is_empty()).then(|| Series {
        label: "measured: no reversal in the band".into(),
        points: none.iter().map(|m| (m.ratio, band[1])).collect(),
        x_err: none.iter().map(|m| m.ratio_sd.unwrap_or(0.0)).collect(),
        y_err: vec![],
        style: SeriesStyle::Markers,
        colour: NO_REVERSAL,
    })
}

fn fit_speeds(results: &[(FitResult, Option<Vec<HeldOut>>)], data: &FitData) -> Chart {
    let curves: Vec<(String, &FitResult)> =
        results.iter().map(|(r, _)| (fitted_label(r), r)).collect();
    speed_chart(&curves, data)
}

/// The measured speeds and each labelled fit's predicted speeds.
pub fn speed_chart(curves: &[(String, &FitResult)], data: &FitData) -> Chart {
    let mut chart = Chart::default();
    for (k, (label, r)) in curves.iter().enumerate() {
        let points: Vec<(f64, f64)> = r
            .residuals
            .iter()
            .filter_map(|x| Some((x.observation.frequency_hz?, x.predicted?)))
            .collect();
        let label = label.clone();
        let colour = PALETTE[k % PALETTE.len()];
        chart
            .series
            .push(series(label, points, SeriesStyle::Dashed, colour));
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
    chart.y_label = "mean velocity (µm/s)".into();
    chart.hlines.push((0.0, String::new()));
    chart
}

/// The design picture: the steady model's reversal frequency along the
/// ratio (up to the largest ratio searched), the target and the designs
/// with their 10 % ratio tolerance.
pub fn design_reversal<'a>(
    file: impl Into<PictureFile<'a>>,
    t: &ReversalTarget,
    designs: &[RatioDesign],
) -> Result<()> {
    let ratios = ratio_grid(1.02, t.max_ratio, 120);
    let curve = steady_reversal_curve(&t.reference, t.geometry, &ratios);
    let mut chart = Chart {
        title: format!(
            "designing for a reversal at {} Hz ({})",
            t.target_hz, t.geometry
        ),
        x_label: "length ratio l_long / l_short".into(),
        y_label: "reversal frequency (Hz)".into(),
        ..Chart::default()
    };
    let line = series("steady model".into(), curve, SeriesStyle::Line, PALETTE[1]);
    chart.series.push(line);
    if !designs.is_empty() {
        chart.series.push(Series {
            label: format!("design ({} model)", t.predictor.model.name()),
            points: designs.iter().map(|d| (d.ratio, d.reversal_hz)).collect(),
            x_err: designs
                .iter()
                .map(|d| d.ratio_tolerance_10pct.min(t.max_ratio))
                .collect(),
            y_err: vec![],
            style: SeriesStyle::Markers,
            colour: PALETTE[0],
        });
    }
    chart
        .hlines
        .push((t.target_hz, format!("target {} Hz", t.target_hz)));
    xy_chart(file, &chart)
}

/// The best steering pair's speeds (steady model) across the reference's
/// band, its two windows shaded.
pub fn steering<'a>(
    reference: &Robot,
    best: &SteeringPair,
    file: impl Into<PictureFile<'a>>,
) -> Result<()> {
    let band = reference.drive.band_hz;
    let freqs: Vec<f64> = (0..=200)
        .map(|i| band[0] + (band[1] - band[0]) * i as f64 / 200.0)
        .collect();
    let robot = |c: &Candidate| {
        let mut r = reference.clone();
        r.tails.short_length_um = c.short_length_um;
        r.tails.ratio = c.ratio;
        r
    };
    let steady = Predictor::steady();
    let mut chart = Chart {
        title: "two robots steered by frequency alone (best pair)".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "mean velocity (µm/s), steady model".into(),
        ..Chart::default()
    };
    for (k, c) in [&best.robot_1, &best.robot_2].into_iter().enumerate() {
        let r = robot(c);
        let points = freqs
            .iter()
            .map(|&f| Ok((f, steady.velocity(&r, f)? * 1e6)))
            .collect::<Result<Vec<_>>>()?;
        let label = format!(
            "robot {}: ratio {:.3}, tails {:.0}/{:.0} µm",
            k + 1,
            c.ratio,
            c.short_length_um,
            c.long_length_um
        );
        chart
            .series
            .push(series(label, points, SeriesStyle::Line, PALETTE[k]));
    }
    shade_windows(&mut chart, best);
    chart.hlines.push((0.0, String::new()));
    xy_chart(file, &chart)
}

/// Shades the steering pair's windows A and B (those it has) on `chart`,
/// each labelled with its edges and which robot swims which way in it.
fn shade_windows(chart: &mut Chart, best: &SteeringPair) {
    // Each window is shaded in the colour of the robot that swims forward
    // (positive velocity) in it.
    let windows = [
        (
            &best.window_a,
            "A",
            "robot 1 forward, robot 2 back",
            PALETTE[0],
        ),
        (
            &best.window_b,
            "B",
            "robot 1 back, robot 2 forward",
            PALETTE[1],
        ),
    ];
    for (window, name, what, colour) in windows {
        if let Some(w) = window {
            chart.bands.push((w.low_hz, w.high_hz, colour));
            chart.band_labels.push(format!(
                "window {name}, {:.2}\u{2013}{:.2} Hz: {what}",
                w.low_hz, w.high_hz
            ));
        }
    }
}

/// The comparison's reversal picture: each column's model (a steady curve
/// under a length hypothesis, markers otherwise), the paper's model, the
/// measurements with their spreads and the groups without a reversal.
pub fn compare_reversals<'a>(
    spec: &crate::study::compare::CompareSpec,
    c: &crate::study::compare::Comparison,
    file: impl Into<PictureFile<'a>>,
) -> Result<()> {
    let band = spec.reference.drive.band_hz;
    let mut chart = Chart {
        title: "reversal frequency: experiment, paper's model, this project's models".into(),
        x_label: "length ratio l_long / l_short".into(),
        y_label: "reversal frequency (Hz)".into(),
        ..Chart::default()
    };
    let (lo, hi) = c
        .rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.ratio), b.max(r.ratio))
        });
    let grid = ratio_grid((lo - 0.1).max(1.01), hi + 0.1, 80);
    for (k, col) in c.columns.iter().enumerate() {
        let colour = PALETTE[(k + 1) % PALETTE.len()];
        let label = col.name.replace('_', " ");
        if col.predictor.model.is_steady() && col.geometry != Geometry::Explicit {
            let curve: Vec<(f64, f64)> =
                steady_reversal_curve(&spec.reference, col.geometry, &grid)
                    .into_iter()
                    .filter(|p| p.1 <= band[1] * 1.5)
                    .collect();
            chart
                .series
                .push(series(label, curve, SeriesStyle::Line, colour));
        } else {
            let points = c
                .rows
                .iter()
                .filter_map(|r| Some((r.ratio, r.models[k]?)))
                .collect();
            chart
                .series
                .push(series(label, points, SeriesStyle::Markers, colour));
        }
    }
    let paper: Vec<(f64, f64)> = c
        .rows
        .iter()
        .filter_map(|r| Some((r.ratio, r.paper.as_ref()?.reversal_hz?)))
        .collect();
    let label = "paper's model (Fig. 2a)".to_string();
    chart
        .series
        .push(series(label, paper, SeriesStyle::Dashed, PALETTE[5]));
    measured_groups(&mut chart, &c.rows, band);
    chart
        .hlines
        .push((band[1], format!("top of the drive band, {} Hz", band[1])));
    xy_chart(file, &chart)
}

/// The measured groups: with a reversal (error bars), and without one
/// (at the top of the band).
fn measured_groups(chart: &mut Chart, rows: &[crate::study::compare::Row], band: [f64; 2]) {
    let groups = |with: bool| -> Vec<&crate::data::experiment::ReversalRecord> {
        rows.iter()
            .filter_map(|r| r.measured.as_ref())
            .filter(|m| m.reversal_hz.is_some() == with)
            .collect()
    };
    let meas = groups(true);
    chart.series.push(Series {
        label: "measured (Fig. 6)".into(),
        points: meas
            .iter()
            .map(|m| (m.ratio, m.reversal_hz.unwrap_or(0.0)))
            .collect(),
        x_err: meas.iter().map(|m| m.ratio_sd.unwrap_or(0.0)).collect(),
        y_err: meas.iter().map(|m| m.sd_hz.unwrap_or(0.0)).collect(),
        style: SeriesStyle::Markers,
        colour: MEASURED,
    });
    chart
        .series
        .extend(no_reversal_series(&groups(false), band));
}

/// The comparison's speed picture: the steady model's curve for the speed
/// robot, the time-domain points, the measurements.
pub fn compare_speeds<'a>(
    spec: &crate::study::compare::CompareSpec,
    c: &crate::study::compare::Comparison,
    file: impl Into<PictureFile<'a>>,
) -> Result<()> {
    let speeds = &spec.speeds;
    let mut chart = Chart {
        title: "mean speed of the Figure 5 robot: experiment and models".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "mean velocity (µm/s)".into(),
        ..Chart::default()
    };
    if let Some(first) = speeds.first() {
        let robot = Geometry::FixedShort.robot(
            &spec.speed_robot,
            first.ratio,
            first.short_um(),
            &format!("speeds line {}", first.line),
        )?;
        let (f0, f1) = speeds.iter().fold((f64::INFINITY, 0.0f64), |(a, b), s| {
            (a.min(s.frequency_hz), b.max(s.frequency_hz))
        });
        let steady = Predictor::steady();
        let curve = (0..=100)
            .map(|i| {
                let f = (0.5 * f0) + (1.2 * f1 - 0.5 * f0) * i as f64 / 100.0;
                Ok((f, steady.velocity(&robot, f)? * 1e6))
            })
            .collect::<Result<Vec<_>>>()?;
        let label = "steady model".to_string();
        chart
            .series
            .push(series(label, curve, SeriesStyle::Line, PALETTE[1]));
    }
    for (k, p) in c.predictors.iter().enumerate() {
        if !p.model.is_steady() {
            let points = (0..speeds.len())
                .map(|i| (speeds[i].frequency_hz, c.speed(i, k)))
                .collect();
            let label = "time-domain model".to_string();
            chart
                .series
                .push(series(label, points, SeriesStyle::Markers, PALETTE[0]));
        }
    }
    chart.series.push(Series {
        label: "measured (Fig. 5; sd assumed)".into(),
        points: speeds
            .iter()
            .map(|s| (s.frequency_hz, s.velocity_um_s))
            .collect(),
        x_err: vec![],
        y_err: speeds.iter().map(|s| s.sd_um_s.unwrap_or(0.0)).collect(),
        style: SeriesStyle::Markers,
        colour: MEASURED,
    });
    chart.hlines.push((0.0, String::new()));
    xy_chart(file, &chart)
}
