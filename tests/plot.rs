//! The velocity map: SVG and PNG output, and refusal of non-finite data.
#![cfg(feature = "plot")]

use twotail::plot::velocity_map;
use twotail::sweep::{ReversalRow, Sweep, SweepPoint};

fn point(ratio: f64, frequency: f64, velocity: f64) -> SweepPoint {
    SweepPoint {
        ratio,
        frequency,
        velocity,
        head_angle_amplitude: 0.1,
        head_lateral_amplitude: 1e-6,
        thrust_short: 1e-12,
        thrust_long: -1e-12,
        thrust_head: 0.0,
        sperm_short: 1.0,
        sperm_long: 2.0,
        balance_residual: 1e-14,
        velocity_scale: 1e-5,
    }
}

/// A synthetic sweep whose velocity changes sign at `f = 10 / ratio` Hz:
/// positive below, negative above, spanning orders of magnitude.
fn synthetic(nr: usize, nf: usize) -> (Sweep, Vec<ReversalRow>) {
    let ratios: Vec<f64> = (0..nr)
        .map(|i| 1.0 + i as f64 / (nr - 1).max(1) as f64)
        .collect();
    let frequencies: Vec<f64> = (0..nf)
        .map(|j| 1.0 + 19.0 * j as f64 / (nf - 1).max(1) as f64)
        .collect();
    let mut points = Vec::new();
    for &r in &ratios {
        for &f in &frequencies {
            let u = 1e-6 * (10.0 / r - f) * (-f / 5.0).exp();
            points.push(point(r, f, u));
        }
    }
    let reversals = ratios
        .iter()
        .enumerate()
        .map(|(i, &r)| ReversalRow {
            ratio: r,
            // One row with two roots and one with none: drawn as points only.
            roots: match i {
                2 => vec![10.0 / r, 15.0],
                4 => vec![],
                _ => vec![10.0 / r],
            },
            balanced: false,
        })
        .collect();
    (
        Sweep {
            ratios,
            frequencies,
            points,
        },
        reversals,
    )
}

fn files_in(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn svg_and_png_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let (sweep, reversals) = synthetic(11, 40);

    let svg = dir.path().join("map.svg");
    velocity_map(&svg, &sweep, &reversals).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    assert!(text.contains("length ratio l_long / l_short"));
    assert!(text.contains("frequency (Hz)"));
    assert!(text.contains("sqrt colour scale"));
    assert!(text.contains("reversal frequency"));
    assert!(text.contains("<rect"));

    let png = dir.path().join("map.PNG");
    velocity_map(&png, &sweep, &reversals).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));

    // Nothing but the two pictures: no scratch or temporary files left.
    let mut names = files_in(dir.path());
    names.sort();
    assert_eq!(names, ["map.PNG", "map.svg"]);
}

#[test]
fn single_values_and_zero_velocity_render() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = Sweep {
        ratios: vec![1.0],
        frequencies: vec![5.0],
        points: vec![point(1.0, 5.0, 0.0)],
    };
    let path = dir.path().join("one.svg");
    velocity_map(&path, &sweep, &[]).unwrap();
    assert!(std::fs::read_to_string(&path).unwrap().contains("<svg"));
}

#[test]
fn non_finite_velocity_is_an_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (mut sweep, reversals) = synthetic(5, 8);
    sweep.points[13].velocity = f64::NAN;
    for name in ["nan.svg", "nan.png"] {
        let path = dir.path().join(name);
        let err = velocity_map(&path, &sweep, &reversals).unwrap_err();
        assert!(
            matches!(err, twotail::Error::NonFinite { .. }),
            "{name}: {err}"
        );
        assert!(!path.exists());
    }
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn non_finite_reversal_and_mismatched_sweep_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.svg");
    let (sweep, mut reversals) = synthetic(5, 8);
    reversals[1].roots = vec![f64::INFINITY];
    let err = velocity_map(&path, &sweep, &reversals).unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");

    let (mut sweep, reversals) = synthetic(5, 8);
    sweep.points.pop();
    let err = velocity_map(&path, &sweep, &reversals).unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn large_grid_renders_small() {
    // 80,400 cells: runs of equal colour are merged, so the SVG stays small.
    let dir = tempfile::tempdir().unwrap();
    let (sweep, reversals) = synthetic(201, 400);
    let path = dir.path().join("big.svg");
    velocity_map(&path, &sweep, &reversals).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size < 8_000_000, "{size} bytes");
}
