//! The pictures: velocity map, field map, field period and swim strobe; SVG
//! and PNG output, and refusal of non-finite or mismatched data.

#![cfg(feature = "plot")]

use crate::common::files_in;

use nalgebra::{Vector2, Vector3};
use twotail::magnet::map::{FieldMap, Plane};
use twotail::plot::{field_map, field_period, swim_strobe};
use twotail::sweep::{ReversalRow, Sweep, SweepPoint};

use crate::common::velocity_map;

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
        periodic_error: 0.0,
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

/// A synthetic field map: the field of a point dipole along +x, 5 mm below
/// the centre of a 21 x 21 grid over +-50 mm (so |B| spans orders of
/// magnitude), with two cells without a field and two windings.
fn dipole_map(plane: Plane) -> FieldMap {
    let n = 21;
    let grid: Vec<f64> = (0..n).map(|i| -0.05 + 0.1 * i as f64 / 20.0).collect();
    let source = Vector3::new(0.0, 0.0, -0.005);
    let m = Vector3::new(1e-3, 0.0, 0.0);
    let mut field = Vec::new();
    for &v in &grid {
        for &u in &grid {
            let r = plane.point(u, v) - source;
            let d = r.norm();
            let rh = r / d;
            field.push(Some((rh * (3.0 * m.dot(&rh)) - m) * (1e-7 / d.powi(3))));
        }
    }
    field[3 * n + 4] = None;
    field[3 * n + 5] = None;
    FieldMap {
        plane,
        u: grid.clone(),
        v: grid,
        field,
        windings: vec![
            ("A".to_string(), (0.02, 0.01, 0.06, 0.02)),
            ("B".to_string(), (-0.03, -0.06, -0.02, -0.01)),
        ],
    }
}

#[test]
fn field_map_svg_and_png_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let map = dipole_map(Plane::Xy);

    let svg = dir.path().join("field.svg");
    field_map(&svg, &map, "a dipole").unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    assert!(text.contains("x (mm)"));
    assert!(text.contains("y (mm)"));
    assert!(text.contains("|B| (mT), log scale"));
    assert!(text.contains("a dipole"));
    assert!(
        text.contains("\nA\n") && text.contains("\nB\n"),
        "coil names"
    );

    let png = dir.path().join("field.Png");
    field_map(&png, &map, "a dipole").unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));

    let mut names = files_in(dir.path());
    names.sort();
    assert_eq!(names, ["field.Png", "field.svg"]);
}

#[test]
fn field_map_axes_follow_the_plane() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("yz.svg");
    field_map(&path, &dipole_map(Plane::Yz), "yz").unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("y (mm)"));
    assert!(text.contains("z (mm)"));
    assert!(!text.contains("x (mm)"));
}

#[test]
fn uniform_single_cell_and_empty_field_maps_render() {
    let dir = tempfile::tempdir().unwrap();
    // The same field everywhere: a colour scale of one decade about it.
    let mut map = dipole_map(Plane::Xy);
    for b in map.field.iter_mut().flatten() {
        *b = Vector3::new(0.0, 0.018, 0.0);
    }
    // A winding partly outside the map is clipped; one wholly outside is
    // left out.
    map.windings
        .push(("C".to_string(), (0.04, -0.01, 0.2, 0.01)));
    map.windings.push(("D".to_string(), (0.3, 0.3, 0.4, 0.4)));
    let path = dir.path().join("uniform.png");
    field_map(&path, &map, "uniform").unwrap();
    assert!(std::fs::read(&path).unwrap().starts_with(b"\x89PNG"));

    let one = FieldMap {
        plane: Plane::Xz,
        u: vec![0.0],
        v: vec![0.0],
        field: vec![Some(Vector3::new(0.0, 1e-3, 0.0))],
        windings: vec![],
    };
    field_map(&dir.path().join("one.svg"), &one, "one").unwrap();

    // No field anywhere (all inside windings) or no field at all.
    let mut grey = dipole_map(Plane::Xy);
    grey.field.iter_mut().for_each(|b| *b = None);
    field_map(&dir.path().join("grey.svg"), &grey, "grey").unwrap();
    let mut zero = dipole_map(Plane::Xy);
    zero.field
        .iter_mut()
        .for_each(|b| *b = Some(Vector3::zeros()));
    field_map(&dir.path().join("zero.svg"), &zero, "zero").unwrap();
}

#[test]
fn non_finite_field_is_an_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut map = dipole_map(Plane::Xy);
    map.field[100] = Some(Vector3::new(0.0, f64::NAN, 0.0));
    for name in ["nan.svg", "nan.png"] {
        let path = dir.path().join(name);
        let err = field_map(&path, &map, "nan").unwrap_err();
        assert!(
            matches!(err, twotail::Error::NonFinite { .. }),
            "{name}: {err}"
        );
        assert!(!path.exists());
    }

    let mut map = dipole_map(Plane::Xy);
    map.u[3] = f64::INFINITY;
    let err = field_map(&dir.path().join("inf.svg"), &map, "inf").unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");

    let mut map = dipole_map(Plane::Xy);
    map.windings[0].1.2 = f64::NAN;
    let err = field_map(&dir.path().join("w.svg"), &map, "w").unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");
    assert!(files_in(dir.path()).is_empty());
}

#[test]
fn mismatched_or_unordered_field_maps_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.svg");
    let mut map = dipole_map(Plane::Xy);
    map.field.pop();
    let err = field_map(&path, &map, "bad").unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");

    let mut map = dipole_map(Plane::Xy);
    map.v.swap(2, 3);
    let err = field_map(&path, &map, "bad").unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");

    let mut map = dipole_map(Plane::Xy);
    map.u.clear();
    map.field.clear();
    let err = field_map(&path, &map, "bad").unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    assert!(files_in(dir.path()).is_empty());
}

/// A field of constant magnitude 18 mT swinging +-45 deg about +y over one
/// period of a 5 Hz drive, and the commanded angle.
fn rotating(n: usize) -> (Vec<f64>, Vec<Vector3<f64>>, Vec<f64>) {
    let times: Vec<f64> = (0..n).map(|k| k as f64 / n as f64 / 5.0).collect();
    let commanded: Vec<f64> = times
        .iter()
        .map(|t| std::f64::consts::FRAC_PI_4 * (2.0 * std::f64::consts::PI * 5.0 * t).cos())
        .collect();
    let fields = commanded
        .iter()
        .map(|a| Vector3::new(a.sin(), a.cos(), 0.0) * 0.018)
        .collect();
    (times, fields, commanded)
}

#[test]
fn field_period_renders() {
    let dir = tempfile::tempdir().unwrap();
    let (times, fields, commanded) = rotating(64);
    let svg = dir.path().join("period.svg");
    field_period(&svg, &times, &fields, &commanded).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("time (s)"));
    assert!(text.contains("|B| (mT)"));
    assert!(text.contains("(deg)"));
    assert!(text.contains("commanded"));
    let png = dir.path().join("period.png");
    field_period(&png, &times, &fields, &commanded).unwrap();
    assert!(
        std::fs::read(&png)
            .unwrap()
            .starts_with(b"\x89PNG\r\n\x1a\n")
    );

    // A full turn (the angle wraps through 180 deg), a zero field and a
    // single sample also render.
    let times: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
    let commanded: Vec<f64> = times
        .iter()
        .map(|t| 2.0 * std::f64::consts::PI * t * 2.0)
        .collect();
    let mut fields: Vec<Vector3<f64>> = commanded
        .iter()
        .map(|a| Vector3::new(a.sin(), a.cos(), 0.0) * 0.01)
        .collect();
    fields[10] = Vector3::zeros();
    field_period(&dir.path().join("turn.svg"), &times, &fields, &commanded).unwrap();
    field_period(
        &dir.path().join("single.svg"),
        &[0.0],
        &[Vector3::zeros()],
        &[0.0],
    )
    .unwrap();
}

#[test]
fn field_period_refuses_bad_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.png");
    let (times, fields, commanded) = rotating(16);

    let err = field_period(&path, &times[..15], &fields, &commanded).unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    let err = field_period(&path, &times, &fields, &commanded[1..]).unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    let err = field_period(&path, &[], &[], &[]).unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    let mut backwards = times.clone();
    backwards.swap(3, 4);
    let err = field_period(&path, &backwards, &fields, &commanded).unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");

    let mut nan = fields.clone();
    nan[5].z = f64::NAN;
    let err = field_period(&path, &times, &nan, &commanded).unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");
    let mut nan = commanded.clone();
    nan[0] = f64::INFINITY;
    let err = field_period(&path, &times, &fields, &nan).unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");
    let mut nan = times.clone();
    nan[7] = f64::NAN;
    let err = field_period(&path, &nan, &fields, &commanded).unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");
    assert!(files_in(dir.path()).is_empty());
}

/// Shapes of a synthetic strobe: 8 instants over a 0.5 s period of a head
/// (semi-axes 40 x 15 um) drifting along +y at 20 um/s and rocking about
/// it, with two tails of 10 nodes along its axis (150 um ahead, 225 um
/// behind), bent by travelling sine waves; and a trajectory of 3 periods.
#[allow(clippy::type_complexity)]
fn strobe(
    n: usize,
) -> (
    Vec<(f64, Vec<Vec<Vector2<f64>>>)>,
    Vec<(f64, Vector2<f64>, f64)>,
    Vec<(f64, Vector2<f64>)>,
) {
    use std::f64::consts::{FRAC_PI_2, TAU};
    let (a_h, period) = (40e-6, 0.5);
    let centre = |t: f64| Vector2::new(5e-6 * (TAU * t / period).sin(), 20e-6 * t);
    let mut shapes = Vec::new();
    let mut head = Vec::new();
    for k in 0..n {
        let t = 2.0 * period + period * k as f64 / n as f64;
        let angle = FRAC_PI_2 + 0.3 * (TAU * t / period).cos();
        let c = centre(t);
        let axis = Vector2::new(angle.cos(), angle.sin());
        let normal = Vector2::new(-axis.y, axis.x);
        let tails = [(1.0, 150e-6), (-1.0, 225e-6)]
            .iter()
            .map(|&(sign, length): &(f64, f64)| {
                (0..10)
                    .map(|i| {
                        let s = length * i as f64 / 9.0;
                        let bend =
                            20e-6 * (s / length).powi(2) * (TAU * (t / period - s / 300e-6)).sin();
                        c + axis * (sign * (a_h + s)) + normal * bend
                    })
                    .collect()
            })
            .collect();
        shapes.push((t, tails));
        head.push((t, c, angle));
    }
    let trajectory = (0..=300)
        .map(|k| {
            let t = 3.0 * period * k as f64 / 300.0;
            (t, centre(t))
        })
        .collect();
    (shapes, head, trajectory)
}

#[test]
fn swim_strobe_svg_and_png_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let (shapes, head, trajectory) = strobe(8);
    let axes = (40e-6, 15e-6);

    let svg = dir.path().join("strobe.svg");
    swim_strobe(&svg, &shapes, &head, axes, &trajectory, "a strobe").unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    assert!(text.contains("a strobe"));
    assert!(text.contains("shapes over one period"));
    assert!(text.contains("trajectory"));
    assert!(
        text.matches("x (µm)").count() >= 2,
        "x labels on both panels"
    );
    assert!(
        text.matches("y (µm)").count() >= 2,
        "y labels on both panels"
    );
    assert!(text.contains("time (s)"));
    assert!(text.contains("start") && text.contains("end"));
    // 8 instants: 2 tails and a head outline each, the path; filled heads.
    assert!(text.matches("<polyline").count() > 8 * 3);
    assert!(text.contains("<polygon"));

    let png = dir.path().join("strobe.PNG");
    swim_strobe(&png, &shapes, &head, axes, &trajectory, "a strobe").unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));

    let mut names = files_in(dir.path());
    names.sort();
    assert_eq!(names, ["strobe.PNG", "strobe.svg"]);
}

#[test]
fn swim_strobe_of_a_still_robot_renders() {
    // One instant, a robot that does not move: ranges padded to 1 um.
    let dir = tempfile::tempdir().unwrap();
    let (shapes, head, _) = strobe(1);
    let still = vec![(0.0, head[0].1), (1.0, head[0].1)];
    let path = dir.path().join("still.png");
    swim_strobe(&path, &shapes, &head, (40e-6, 15e-6), &still, "still").unwrap();
    assert!(std::fs::read(&path).unwrap().starts_with(b"\x89PNG"));
    let path = dir.path().join("point.svg");
    swim_strobe(&path, &shapes, &head, (0.0, 0.0), &still[..1], "point").unwrap();
    assert!(std::fs::read_to_string(&path).unwrap().contains("<svg"));
}

#[test]
fn swim_strobe_refuses_bad_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let axes = (40e-6, 15e-6);
    let (shapes, head, trajectory) = strobe(8);
    for name in ["nan.svg", "nan.png"] {
        let path = dir.path().join(name);
        let mut nan = shapes.clone();
        nan[3].1[1][4].y = f64::NAN;
        let err = swim_strobe(&path, &nan, &head, axes, &trajectory, "nan").unwrap_err();
        assert!(
            matches!(err, twotail::Error::NonFinite { .. }),
            "{name}: {err}"
        );
        assert!(!path.exists());
    }
    let path = dir.path().join("bad.png");
    let non_finite = |err: twotail::Error| {
        assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");
    };
    let mut nan = head.clone();
    nan[2].2 = f64::NAN;
    non_finite(swim_strobe(&path, &shapes, &nan, axes, &trajectory, "").unwrap_err());
    let mut nan = head.clone();
    nan[0].1.x = f64::INFINITY;
    non_finite(swim_strobe(&path, &shapes, &nan, axes, &trajectory, "").unwrap_err());
    let mut nan = trajectory.clone();
    nan[100].1.y = f64::NAN;
    non_finite(swim_strobe(&path, &shapes, &head, axes, &nan, "").unwrap_err());
    let mut nan = trajectory.clone();
    nan[7].0 = f64::NAN;
    non_finite(swim_strobe(&path, &shapes, &head, axes, &nan, "").unwrap_err());
    non_finite(swim_strobe(&path, &shapes, &head, (f64::NAN, 1e-6), &trajectory, "").unwrap_err());

    let invalid = |err: twotail::Error| {
        assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    };
    invalid(swim_strobe(&path, &shapes, &head[1..], axes, &trajectory, "").unwrap_err());
    invalid(swim_strobe(&path, &[], &[], axes, &trajectory, "").unwrap_err());
    invalid(swim_strobe(&path, &shapes, &head, axes, &[], "").unwrap_err());
    let mut shifted = head.clone();
    shifted[4].0 += 0.01;
    invalid(swim_strobe(&path, &shapes, &shifted, axes, &trajectory, "").unwrap_err());
    let mut empty_tail = shapes.clone();
    empty_tail[0].1[0].clear();
    invalid(swim_strobe(&path, &empty_tail, &head, axes, &trajectory, "").unwrap_err());
    invalid(swim_strobe(&path, &shapes, &head, (-1e-6, 1e-6), &trajectory, "").unwrap_err());
    let mut backwards = trajectory.clone();
    backwards.swap(10, 11);
    invalid(swim_strobe(&path, &shapes, &head, axes, &backwards, "").unwrap_err());
    assert!(files_in(dir.path()).is_empty());
}

/// A synthetic indentation curve (sphere of 25 um on a 0.58 GPa sample,
/// 1 um deep, 0.4 um residual) and its analysis.
fn indentation() -> (Vec<f64>, Vec<f64>, twotail::indent::IndentResult) {
    let (h, p) =
        twotail::reference::synthetic_indentation_curve(0.58e9, 25e-6, (1e-6, 0.4e-6), 0.0, 1);
    let result =
        twotail::indent::analyse("c", &h, &p, &twotail::indent::IndentParams::default()).unwrap();
    (h, p, result)
}

#[test]
fn indentation_curve_svg_and_png_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let (h, p, result) = indentation();

    let svg = dir.path().join("curve.svg");
    twotail::plot::indentation_curve(&svg, &h, &p, &result, "sample c").unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg"));
    assert!(text.contains("depth (nm)"));
    assert!(text.contains("load (µN)"));
    assert!(text.contains("sample c"));
    assert!(text.contains("measured"));
    assert!(text.contains(&format!("m = {:.3}", result.fit.2)));
    assert!(text.contains("unloading stiffness S"));
    assert!(text.contains("contact depth h_c"));

    let png = dir.path().join("curve.png");
    twotail::plot::indentation_curve(&png, &h, &p, &result, "sample c").unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));

    let mut names = files_in(dir.path());
    names.sort();
    assert_eq!(names, ["curve.png", "curve.svg"]);
}

#[test]
fn indentation_curve_refuses_bad_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (h, mut p, result) = indentation();
    let path = dir.path().join("bad.png");
    let err = twotail::plot::indentation_curve(&path, &h, &p[1..], &result, "t").unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    let err = twotail::plot::indentation_curve(&path, &h[..1], &p[..1], &result, "t").unwrap_err();
    assert!(matches!(err, twotail::Error::InvalidInput { .. }), "{err}");
    let mut bad = result;
    bad.stiffness = f64::INFINITY;
    let err = twotail::plot::indentation_curve(&path, &h, &p, &bad, "t").unwrap_err();
    assert!(matches!(err, twotail::Error::NonFinite { .. }), "{err}");
    p[50] = f64::NAN;
    for name in ["nan.svg", "nan.png"] {
        let path = dir.path().join(name);
        let err = twotail::plot::indentation_curve(&path, &h, &p, &result, "t").unwrap_err();
        assert!(
            matches!(err, twotail::Error::NonFinite { .. }),
            "{name}: {err}"
        );
        assert!(!path.exists());
    }
    assert!(files_in(dir.path()).is_empty());
}
