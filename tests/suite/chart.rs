//! The general pictures: x-y charts and histograms as SVG and PNG, and
//! refusal of malformed or non-finite input without writing anything.
//!
//! Set `TWOTAIL_CHART_DEMO_DIR` to a folder to get copies of the PNG
//! pictures there (`chart_demo.png`, `hist_demo.png`) for a look by eye.

#![cfg(feature = "plot")]

use crate::common::files_in;

use std::path::{Path, PathBuf};
use twotail::Error;
use twotail::plot::{Chart, Histogram, Series, SeriesStyle, histogram, xy_chart};

/// Checks that `path` is a PNG of 900 x 600 layout px (at the default
/// scale, 2: 1800 x 1200 pixels) that decodes completely.
fn assert_png_900_by_600(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{}",
        path.display()
    );
    let pixmap = resvg::tiny_skia::Pixmap::decode_png(&bytes).unwrap();
    assert_eq!((pixmap.width(), pixmap.height()), (1800, 1200));
}

/// Copies `path` to the demo folder as `name`, if one is set.
fn keep_for_demo(path: &Path, name: &str) {
    if let Some(dir) = std::env::var_os("TWOTAIL_CHART_DEMO_DIR") {
        std::fs::copy(path, PathBuf::from(dir).join(name)).unwrap();
    }
}

/// A frequency sweep: measured speeds with error bars in both directions,
/// a model line, a dashed variant, a shaded window and two reference
/// lines.
fn sweep_chart() -> Chart {
    let measured: Vec<(f64, f64)> = (1..=12)
        .map(|i| {
            let f = 2.0 * i as f64;
            (f, 8.0 * (1.0 - f / 14.0) + 0.6 * (i as f64 * 1.7).sin())
        })
        .collect();
    let model: Vec<(f64, f64)> = (0..=100)
        .map(|i| {
            let f = 0.25 * i as f64;
            (f, 8.0 * (1.0 - f / 14.0))
        })
        .collect();
    let stiff: Vec<(f64, f64)> = model.iter().map(|&(f, u)| (f, 1.2 * u)).collect();
    Chart {
        title: "speed over drive frequency".to_string(),
        x_label: "frequency (Hz)".to_string(),
        y_label: "speed (um/s)".to_string(),
        series: vec![
            Series {
                label: "model".to_string(),
                points: model,
                x_err: vec![],
                y_err: vec![],
                style: SeriesStyle::Line,
                colour: (200, 30, 30),
            },
            Series {
                label: "stiffer tails".to_string(),
                points: stiff,
                x_err: vec![],
                y_err: vec![],
                style: SeriesStyle::Dashed,
                colour: (90, 90, 90),
            },
            Series {
                label: "measured (mean +- sd)".to_string(),
                x_err: vec![0.3; measured.len()],
                y_err: (0..measured.len()).map(|i| 0.4 + 0.1 * i as f64).collect(),
                points: measured,
                style: SeriesStyle::Markers,
                colour: (40, 70, 160),
            },
        ],
        bands: vec![(12.0, 16.0, (255, 160, 0))],
        band_labels: vec!["window".to_string()],
        hlines: vec![(0.0, String::new()), (5.0, "target 5 um/s".to_string())],
        x_range: None,
        y_range: None,
    }
}

/// 1000 deterministic, roughly normal values (sum of 12 uniform ones) of
/// mean 3 and standard deviation 0.5.
fn normal_values() -> Vec<f64> {
    let mut state = 12345u64;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..1000)
        .map(|_| 3.0 + 0.5 * ((0..12).map(|_| uniform()).sum::<f64>() - 6.0))
        .collect()
}

#[test]
fn chart_svg_and_png_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let chart = sweep_chart();

    let svg = dir.path().join("sweep.svg");
    xy_chart(&svg, &chart).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    for words in [
        "speed over drive frequency",
        "frequency (Hz)",
        "speed (um/s)",
        "model",
        "stiffer tails",
        "measured (mean +- sd)",
        "target 5 um/s",
    ] {
        assert!(text.contains(words), "{words} missing");
    }

    let png = dir.path().join("sweep.png");
    xy_chart(&png, &chart).unwrap();
    assert_png_900_by_600(&png);
    keep_for_demo(&png, "chart_demo.png");
    // The extension decides the format in any case.
    let upper = dir.path().join("sweep.PNG");
    xy_chart(&upper, &chart).unwrap();
    assert_png_900_by_600(&upper);

    assert_eq!(
        files_in(dir.path()),
        ["sweep.PNG", "sweep.png", "sweep.svg"]
    );
}

#[test]
fn fixed_ranges_clip_the_data_and_unlabelled_series_stay_out_of_the_legend() {
    let dir = tempfile::tempdir().unwrap();
    let mut chart = sweep_chart();
    chart.x_range = Some((5.0, 15.0));
    chart.y_range = Some((-1.0, 6.0));
    chart.bands.push((-100.0, 6.0, (0, 160, 0)));
    chart.series[1].label.clear();
    let path = dir.path().join("clipped.svg");
    xy_chart(&path, &chart).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("measured (mean +- sd)"));
    assert!(!text.contains("stiffer tails"));
    // Only the x range from the data, and a single point.
    chart.y_range = None;
    chart.series.truncate(1);
    chart.series[0].points.truncate(1);
    xy_chart(&dir.path().join("one.png"), &chart).unwrap();
    assert_eq!(files_in(dir.path()), ["clipped.svg", "one.png"]);
}

#[test]
fn error_bars_of_the_wrong_length_or_sign_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.png");
    let mut short_y = sweep_chart();
    short_y.series[2].y_err.pop();
    let mut long_x = sweep_chart();
    long_x.series[0].x_err = vec![0.1; 102];
    let mut negative = sweep_chart();
    negative.series[2].x_err[3] = -0.1;
    for chart in [short_y, long_x, negative] {
        let err = xy_chart(&path, &chart).unwrap_err();
        assert!(matches!(err, Error::InvalidInput { .. }), "{err}");
        assert!(err.is_input_error());
    }
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn non_finite_input_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let mut nan_point = sweep_chart();
    nan_point.series[2].points[4].1 = f64::NAN;
    let mut infinite_bar = sweep_chart();
    infinite_bar.series[2].y_err[0] = f64::INFINITY;
    let mut nan_band = sweep_chart();
    nan_band.bands[0].1 = f64::NAN;
    let mut nan_line = sweep_chart();
    nan_line.hlines[1].0 = f64::NEG_INFINITY;
    let mut nan_range = sweep_chart();
    nan_range.x_range = Some((0.0, f64::NAN));
    for (k, chart) in [nan_point, infinite_bar, nan_band, nan_line, nan_range]
        .iter()
        .enumerate()
    {
        for ext in ["svg", "png"] {
            let path = dir.path().join(format!("nan{k}.{ext}"));
            let err = xy_chart(&path, chart).unwrap_err();
            assert!(matches!(err, Error::NonFinite { .. }), "{k}.{ext}: {err}");
            assert!(!path.exists());
        }
    }
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn charts_with_nothing_to_draw_or_bad_ranges_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.svg");
    let mut empty_series = sweep_chart();
    for s in &mut empty_series.series {
        s.points.clear();
        s.x_err.clear();
        s.y_err.clear();
    }
    let mut reversed = sweep_chart();
    reversed.x_range = Some((10.0, 1.0));
    let mut empty = sweep_chart();
    empty.y_range = Some((2.0, 2.0));
    let mut too_wide = sweep_chart();
    too_wide.series[0].points[0].0 = -f64::MAX;
    too_wide.series[0].points[1].0 = f64::MAX;
    for chart in [Chart::default(), empty_series, reversed, empty, too_wide] {
        let err = xy_chart(&path, &chart).unwrap_err();
        assert!(matches!(err, Error::InvalidInput { .. }), "{err}");
    }
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn histogram_of_1000_values_is_written_with_its_markers() {
    let dir = tempfile::tempdir().unwrap();
    let values = normal_values();
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    let markers = vec![
        (mean, format!("mean {mean:.2}"), (200, 30, 30)),
        (sorted[50], "5 % quantile".to_string(), (90, 90, 90)),
        (sorted[950], "95 % quantile".to_string(), (90, 90, 90)),
        (5.2, "measured".to_string(), (0, 140, 0)),
        (1.0, String::new(), (0, 0, 0)),
    ];
    let svg = dir.path().join("hist.svg");
    histogram(
        &svg,
        "Monte Carlo speeds",
        "speed (um/s)",
        &values,
        40,
        &markers,
    )
    .unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    for words in [
        "Monte Carlo speeds",
        "speed (um/s)",
        "count",
        "1000 values in 40 bins",
        "mean 3.0",
        "5 % quantile",
        "95 % quantile",
        "measured",
    ] {
        assert!(text.contains(words), "{words} missing");
    }
    let png = dir.path().join("hist.png");
    histogram(
        &png,
        "Monte Carlo speeds",
        "speed (um/s)",
        &values,
        40,
        &markers,
    )
    .unwrap();
    assert_png_900_by_600(&png);
    keep_for_demo(&png, "hist_demo.png");
    assert_eq!(files_in(dir.path()), ["hist.png", "hist.svg"]);
}

/// Edges inside the range the values and markers set are drawn and listed;
/// one outside is neither, and does not widen the range; notes close the
/// legend.
#[test]
fn histogram_edges_do_not_widen_the_range_and_notes_are_listed() {
    let dir = tempfile::tempdir().unwrap();
    let values = normal_values();
    let h = Histogram {
        title: "reversals in the band".into(),
        x_label: "f (Hz)".into(),
        bins: 20,
        markers: vec![(20.0, "top of the band, 20 Hz".into(), (128, 128, 128))],
        spreads: vec![],
        edges: vec![
            (-50.0, "far below".into(), (128, 128, 128)),
            (4.0, "inside".into(), (128, 128, 128)),
        ],
        notes: vec!["12 of 30 in the band".into()],
    };
    let svg = dir.path().join("h.svg");
    h.write(&svg, &values).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    for words in ["top of the band, 20 Hz", "inside", "12 of 30 in the band"] {
        assert!(text.contains(words), "{words} missing");
    }
    assert!(!text.contains("far below"));
    // The axis reaches the marker at 20 but not the edge at -50: no tick
    // label is negative (the values lie in about [1, 5]).
    assert!(text.contains(">\n20\n<") && !text.contains(">\n-"));
    let bad = Histogram {
        edges: vec![(f64::NAN, "nan".into(), (0, 0, 0))],
        ..h
    };
    let err = bad.write(&dir.path().join("bad.svg"), &values).unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
    assert_eq!(files_in(dir.path()), ["h.svg"]);
}

#[test]
fn histogram_refuses_bad_bins_and_values_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.png");
    let values = normal_values();
    for bins in [0, 1001] {
        let err = histogram(&path, "t", "x", &values, bins, &[]).unwrap_err();
        assert!(matches!(err, Error::InvalidInput { .. }), "{bins}: {err}");
    }
    let err = histogram(&path, "t", "x", &[], 10, &[]).unwrap_err();
    assert!(matches!(err, Error::InvalidInput { .. }), "{err}");
    let mut nan = values.clone();
    nan[500] = f64::NAN;
    let err = histogram(&path, "t", "x", &nan, 10, &[]).unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
    let marker = [(f64::INFINITY, "m".to_string(), (0, 0, 0))];
    let err = histogram(&path, "t", "x", &values, 10, &marker).unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn histogram_of_a_single_distinct_value_has_one_bin() {
    let dir = tempfile::tempdir().unwrap();
    for (k, v) in [2.5, 0.0, -1e-9].into_iter().enumerate() {
        let path = dir.path().join(format!("one{k}.svg"));
        let marker = [(v, "the value".to_string(), (200, 30, 30))];
        histogram(&path, "constant", "x", &[v; 7], 20, &marker).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("7 values in 1 bin"), "{v}");
    }
    histogram(&dir.path().join("lone.png"), "", "x", &[4.0], 1, &[]).unwrap();
    assert_png_900_by_600(&dir.path().join("lone.png"));
}
