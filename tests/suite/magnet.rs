//! The coil field: closed form against quadrature, textbook limits, Maxwell's
//! equations off the wires, the solenoid, and the paper's driver.

use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use twotail::magnet::file::CoilsFile;
use twotail::magnet::{
    Coil, CoilSystem, CurrentLoop, DriveSignal, DriverGeometry, FieldSource, FourCoilDriver,
    IdealField, Layout, MU0, magnetic_force, magnetic_torque,
};

fn tilted_loop() -> CurrentLoop {
    CurrentLoop::new(
        Vector3::new(1e-3, -2e-3, 0.5e-3),
        Vector3::new(0.3, -0.4, 0.866),
        5e-3,
        2.5,
    )
    .unwrap()
}

/// Points around a loop at distances from 0.05 to 20 radii from its wire.
fn sample_points(l: &CurrentLoop) -> Vec<Vector3<f64>> {
    let u = l.axis.cross(&Vector3::x()).normalize();
    let v = l.axis.cross(&u);
    let mut pts = Vec::new();
    for (i, &rho) in [0.0, 1e-7, 0.3, 0.9, 0.95, 1.05, 1.5, 4.0]
        .iter()
        .enumerate()
    {
        for &z in &[0.0, 0.05, -0.2, 1.0, 7.0] {
            let phi = 0.7 * i as f64;
            let p = l.center
                + (u * phi.cos() + v * phi.sin()) * (rho * l.radius)
                + l.axis * (z * l.radius);
            let wire_dist = ((rho - 1.0).powi(2) + z * z).sqrt();
            if wire_dist >= 0.05 {
                pts.push(p);
            }
        }
    }
    pts
}

fn rel(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn quadrature_and_closed_form_agree_to_1e12() {
    let l = tilted_loop();
    for p in sample_points(&l) {
        let closed = l.field(&p).unwrap();
        let (quad, n) = l.field_quadrature(&p, 1e-14).unwrap();
        assert!(
            rel(&closed, &quad) < 1e-12,
            "{p:?}: {closed:?} vs {quad:?} ({n} nodes)"
        );
    }
}

#[test]
fn quadrature_nodes_follow_the_distance_to_the_wire() {
    let l = CurrentLoop::new(Vector3::zeros(), Vector3::z(), 1.0, 1.0).unwrap();
    let n = |rho: f64, z: f64| {
        l.field_quadrature(&Vector3::new(rho, 0.0, z), 1e-12)
            .unwrap()
            .1
    };
    assert_eq!(n(0.0, 0.3), 8, "on the axis the integrand is constant");
    assert!(n(0.9, 0.0) < n(0.99, 0.0) && n(0.99, 0.0) < n(0.999, 0.0));
    // Exponential convergence: the error at the chosen count meets the request.
    for (rho, z) in [(0.99, 0.0), (0.5, 0.02), (3.0, 0.1)] {
        let p = Vector3::new(rho, 0.0, z);
        for tol in [1e-6, 1e-10] {
            let (b, _) = l.field_quadrature(&p, tol).unwrap();
            assert!(
                rel(&b, &l.field(&p).unwrap()) < tol,
                "({rho}, {z}) at {tol}"
            );
        }
    }
}

#[test]
fn on_axis_and_centre_fields() {
    let (r, i) = (7e-3, 3.0);
    let l = CurrentLoop::new(Vector3::zeros(), Vector3::z(), r, i).unwrap();
    let centre = l.field(&Vector3::zeros()).unwrap();
    assert!((centre.z / (MU0 * i / (2.0 * r)) - 1.0).abs() < 1e-15);
    assert_eq!((centre.x, centre.y), (0.0, 0.0));
    for z in [-0.1, -1e-3, 2e-3, 0.05] {
        let b = l.field(&Vector3::new(0.0, 0.0, z)).unwrap();
        let want = MU0 * i * r * r / (2.0 * (r * r + z * z).powf(1.5));
        assert!((b.z / want - 1.0).abs() < 1e-14, "z = {z}");
        assert!(b.x.abs() + b.y.abs() < 1e-30);
        // Just off the axis: continuous, radial part linear in rho:
        // B_rho = -(rho / 2) dB_z/dz = (3/4) mu0 I r^2 z rho / (r^2 + z^2)^(5/2).
        let rho = 1e-9 * r;
        let near = l.field(&Vector3::new(rho, 0.0, z)).unwrap();
        let brho = 0.75 * MU0 * i * r * r * z * rho / (r * r + z * z).powf(2.5);
        assert!((near.z / want - 1.0).abs() < 1e-14);
        assert!(
            (near.x / brho - 1.0).abs() < 1e-9,
            "z = {z}: {} vs {brho}",
            near.x
        );
    }
}

#[test]
fn maxwell_off_the_wires_and_gradient_against_differences() {
    let l = tilted_loop();
    for p in sample_points(&l) {
        let (b, g) = l.field_and_gradient_quadrature(&p, 1e-13).unwrap();
        assert!(rel(&b, &l.field(&p).unwrap()) < 1e-12);
        // The gradient vanishes at the loop's centre: judge it against |B| / a.
        let scale = g.norm().max(b.norm() / l.radius);
        assert!(
            g.trace().abs() < 1e-11 * scale,
            "div B at {p:?}: {}",
            g.trace()
        );
        let curl = Vector3::new(
            g[(2, 1)] - g[(1, 2)],
            g[(0, 2)] - g[(2, 0)],
            g[(1, 0)] - g[(0, 1)],
        );
        assert!(curl.norm() < 1e-11 * scale, "curl B at {p:?}: {curl:?}");
        // Fourth-order central differences of the closed form, with a step
        // of 1e-3 of the distance to the wire.
        let d = p - l.center;
        let z = d.dot(&l.axis);
        let rho = (d - l.axis * z).norm();
        let h = 1e-3 * ((rho - l.radius).powi(2) + z * z).sqrt();
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            let f = |s: f64| l.field(&(p + e * s)).unwrap();
            let d = (f(-2.0) - f(-1.0) * 8.0 + f(1.0) * 8.0 - f(2.0)) / (12.0 * h);
            for i in 0..3 {
                assert!(
                    (d[i] - g[(i, j)]).abs() < 1e-9 * scale,
                    "dB{i}/dx{j} at {p:?}: {} vs {}",
                    d[i],
                    g[(i, j)]
                );
            }
        }
    }
}

#[test]
fn far_field_is_a_dipole() {
    let l = tilted_loop();
    let m = l.moment();
    let dipole = |r: &Vector3<f64>| {
        let d = r.norm();
        let rh = r / d;
        (rh * (3.0 * m.dot(&rh)) - m) * (MU0 / (4.0 * PI * d.powi(3)))
    };
    let dir = Vector3::new(0.2, 0.9, -0.4).normalize();
    let err = |k: f64| {
        let r = dir * (k * l.radius);
        rel(&l.field(&(l.center + r)).unwrap(), &dipole(&r))
    };
    // The first correction is the octupole, relative order (a / r)^2.
    assert!(err(100.0) < 1e-3 && err(1000.0) < 1e-5);
    let order = (err(100.0) / err(1000.0)).log10();
    assert!((order - 2.0).abs() < 0.05, "order {order}");
}

#[test]
fn on_the_wire_is_an_error_not_nan() {
    let l = CurrentLoop::new(Vector3::zeros(), Vector3::z(), 1.0, 1.0).unwrap();
    let p = Vector3::new(1.0, 0.0, 0.0);
    let e = l.field(&p).unwrap_err();
    assert!(e.to_string().contains("on the wire"), "{e}");
    assert!(l.field_quadrature(&p, 1e-12).is_err());
    assert!(l.field(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    assert!(CurrentLoop::new(Vector3::zeros(), Vector3::zeros(), 1.0, 1.0).is_err());
    assert!(CurrentLoop::new(Vector3::zeros(), Vector3::z(), -1.0, 1.0).is_err());
}

#[test]
fn default_driver_gives_18_mt_constant_magnitude_and_follows_phi() {
    // The iron-core default: 18 mT at 1 A by its core gain; the compact
    // air-core layout: 17.994 mT.
    for (layout, want, tol) in [
        (Layout::IronCore, 18e-3, 1e-14),
        (Layout::AirCoreCompact, 17.994e-3, 1e-5),
    ] {
        let driver = FourCoilDriver::new(layout.geometry()).unwrap();
        let signal = DriveSignal {
            frequency: 5.0,
            ..DriveSignal::default()
        };
        let mut b0 = None;
        for k in 0..16 {
            let t = k as f64 / 16.0 / signal.frequency;
            let b = driver
                .field(&Vector3::zeros(), FourCoilDriver::currents(&signal, 1.0, t))
                .unwrap();
            let mag = b.norm();
            assert!((mag / want - 1.0).abs() < tol, "{layout:?}: |B| = {mag}");
            let b0 = *b0.get_or_insert(mag);
            assert!(
                (mag / b0 - 1.0).abs() < 1e-12,
                "magnitude changes over the period"
            );
            let angle = b.x.atan2(b.y);
            assert!((angle - signal.angle(t)).abs() < 1e-12);
            assert!(b.z.abs() < 1e-15 * mag);
        }
    }
    assert_eq!(DriverGeometry::default(), Layout::IronCore.geometry());
}

#[test]
fn face_distance_for_18_mt_in_the_compact_layout() {
    let d =
        FourCoilDriver::face_distance_for(&Layout::AirCoreCompact.geometry(), 18e-3, 1.0).unwrap();
    assert!((d - 11.936e-3).abs() < 0.001e-3, "{d}");
    // With the iron-core gain the faces for 18 mT sit at 20 mm.
    let d = FourCoilDriver::face_distance_for(&Layout::IronCore.geometry(), 18e-3, 1.0).unwrap();
    assert!((d - 20e-3).abs() < 1e-9, "{d}");
}

/// Over the 1 mm cube at the centre: the largest relative change of `|B|`
/// and the largest Frobenius norm of the gradient (T/m), at 1 A.
fn cube_uniformity(layout: Layout) -> (f64, f64) {
    let driver = FourCoilDriver::new(layout.geometry()).unwrap();
    let currents = FourCoilDriver::currents(&DriveSignal::default(), 1.0, 0.0);
    let b0 = driver.field(&Vector3::zeros(), currents).unwrap().norm();
    let (mut worst, mut gradient): (f64, f64) = (0.0, 0.0);
    for x in [-0.5e-3, 0.0, 0.5e-3] {
        for y in [-0.5e-3, 0.0, 0.5e-3] {
            for z in [-0.5e-3, 0.0, 0.5e-3] {
                let (b, g) = driver
                    .field_and_gradient(&Vector3::new(x, y, z), currents)
                    .unwrap();
                worst = worst.max((b.norm() / b0 - 1.0).abs());
                gradient = gradient.max(g.norm());
            }
        }
    }
    // At the centre the gradient vanishes by symmetry.
    let (_, g) = driver
        .field_and_gradient(&Vector3::zeros(), currents)
        .unwrap();
    assert!(g.norm() < 1e-12, "{layout:?}: {g}");
    (worst, gradient)
}

#[test]
fn workspace_uniformity_and_gradient() {
    // docs/model.md: 1.6e-3 relative and at most 0.13 T/m over a 1 mm
    // cube at the centre of the compact layout; 1.3e-3 and 0.10 T/m for
    // the iron-core default, whose faces are farther away.
    let (worst, gradient) = cube_uniformity(Layout::AirCoreCompact);
    assert!(worst > 1.5e-3 && worst < 1.7e-3, "uniformity {worst}");
    assert!(gradient > 0.12 && gradient < 0.14, "gradient {gradient}");
    let (worst, gradient) = cube_uniformity(Layout::IronCore);
    assert!(worst > 1e-3 && worst < 1.5e-3, "uniformity {worst}");
    assert!(gradient > 0.09 && gradient < 0.12, "gradient {gradient}");
}

#[test]
fn ideal_source_torque_and_force() {
    let src = IdealField {
        magnitude: 18e-3,
        signal: DriveSignal::default(),
    };
    let s = src.sample(&Vector3::new(1.0, 2.0, 3.0), 0.1).unwrap();
    assert!((s.field.norm() - 18e-3).abs() < 1e-18);
    assert_eq!(s.gradient.norm(), 0.0);
    let m = Vector3::new(2.78e-9, 0.0, 0.0);
    let b = Vector3::new(0.0, 18e-3, 0.0);
    assert!((magnetic_torque(&m, &b).z - 2.78e-9 * 18e-3).abs() < 1e-25);
    let g = nalgebra::Matrix3::new(1.0, 2.0, 0.0, 2.0, -1.0, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        magnetic_force(&m, &g),
        Vector3::new(2.78e-9, 2.0 * 2.78e-9, 0.0)
    );
}

#[test]
fn bad_coils_are_refused_with_the_field_named() {
    let good = Coil {
        name: "A".into(),
        center: Vector3::zeros(),
        axis: Vector3::x(),
        inner_radius: 1e-2,
        outer_radius: 2e-2,
        length: 0.08,
        layers: 2,
        turns_per_layer: 3,
        current: 1.0,
    };
    assert!(good.validate().is_ok());
    assert_eq!(good.loops().unwrap().len(), 6);
    let cases: Vec<(Coil, &str)> = vec![
        (
            Coil {
                inner_radius: 0.0,
                ..good.clone()
            },
            "inner_radius",
        ),
        (
            Coil {
                outer_radius: 0.5e-2,
                ..good.clone()
            },
            "outer_radius",
        ),
        (
            Coil {
                layers: 0,
                ..good.clone()
            },
            "layers",
        ),
        (
            Coil {
                turns_per_layer: 0,
                ..good.clone()
            },
            "turns_per_layer",
        ),
        (
            Coil {
                length: -1.0,
                ..good.clone()
            },
            "length",
        ),
        (
            Coil {
                axis: Vector3::zeros(),
                ..good.clone()
            },
            "axis",
        ),
        (
            Coil {
                current: f64::NAN,
                ..good.clone()
            },
            "current",
        ),
    ];
    for (c, field) in cases {
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("coil A") && e.contains(field), "{e}");
    }
}

#[test]
fn taylor_field_matches_the_coils_near_the_centre() {
    use twotail::magnet::{CoilField, CoilTaylorField, DriveAngle};
    let driver = FourCoilDriver::new(Layout::AirCoreCompact.geometry()).unwrap();
    let signal = DriveSignal {
        frequency: 3.0,
        ..DriveSignal::default()
    };
    let taylor = CoilTaylorField::new(&driver, signal, 1.0, 1e-3).unwrap();
    let exact = CoilField::new(driver.clone(), DriveAngle::Signal(signal), 1.0).unwrap();
    for (p, t) in [
        (Vector3::new(0.0, 0.0, 0.0), 0.0),
        (Vector3::new(0.2e-3, -0.1e-3, 0.05e-3), 0.07),
        (Vector3::new(-0.25e-3, 0.15e-3, 0.0), 0.21),
    ] {
        let (a, b) = (taylor.sample(&p, t).unwrap(), exact.sample(&p, t).unwrap());
        assert!(
            (a.field - b.field).norm() < 1e-5 * b.field.norm(),
            "{p:?}: field"
        );
        // The gradient is small and second order here: judge it against |B| / 12 mm.
        let scale = b.field.norm() / 12e-3;
        assert!(
            (a.gradient - b.gradient).norm() < 1e-3 * scale,
            "{p:?}: gradient {} vs {}",
            a.gradient,
            b.gradient
        );
    }
    assert!(taylor.sample(&Vector3::new(2e-3, 0.0, 0.0), 0.0).is_err());
}

// ------------------------------------------------ the closed-form gradient

/// Points from 0.05 to 20 radii from the loop's centre and wire: on the
/// axis, just off it (1e-7 radii), next to the wire, in the loop's plane
/// and far away, in several directions.
fn gradient_points(l: &CurrentLoop) -> Vec<Vector3<f64>> {
    let u = l.axis.cross(&Vector3::x()).normalize();
    let v = l.axis.cross(&u);
    let mut pts = Vec::new();
    let cases = [
        (0.0, 0.05),
        (0.0, -1.0),
        (0.0, 20.0),
        (1e-7, 0.3),
        (0.05, 0.0),
        (0.5, 0.5),
        (0.95, 0.0),
        (1.0, 0.05),
        (1.05, -0.02),
        (1.3, 0.7),
        (3.0, -2.0),
        (12.0, 16.0),
        (20.0, 0.0),
        (0.0, 0.0),
    ];
    for (i, &(rho, z)) in cases.iter().enumerate() {
        let phi = 0.9 * i as f64;
        pts.push(
            l.center + (u * phi.cos() + v * phi.sin()) * (rho * l.radius) + l.axis * (z * l.radius),
        );
    }
    pts
}

/// Fourth-order central differences of the closed-form field, step `h`.
fn differences(l: &CurrentLoop, p: &Vector3<f64>, h: f64) -> Matrix3<f64> {
    let mut g = Matrix3::zeros();
    for j in 0..3 {
        let mut e = Vector3::zeros();
        e[j] = h;
        let f = |s: f64| l.field(&(p + e * s)).unwrap();
        let d = (f(-2.0) - f(-1.0) * 8.0 + f(1.0) * 8.0 - f(2.0)) / (12.0 * h);
        g.set_column(j, &d);
    }
    g
}

#[test]
fn closed_form_gradient_against_quadrature_and_differences() {
    let l = tilted_loop();
    for p in gradient_points(&l) {
        let (b, g) = l.field_and_gradient(&p).unwrap();
        assert_eq!(
            b,
            l.field(&p).unwrap(),
            "the field is the field's, bit for bit"
        );
        let (_, q) = l.field_and_gradient_quadrature(&p, 1e-14).unwrap();
        let norm = q.norm();
        if norm < 1e-12 * b.norm() / l.radius {
            // The loop's centre: the gradient vanishes by symmetry.
            assert!(g.norm() < 1e-14 * b.norm() / l.radius, "{p:?}: {g}");
            continue;
        }
        assert!(
            (g - q).norm() < 1e-10 * norm,
            "{p:?}: closed form {g} vs quadrature {q}"
        );
        let d = p - l.center;
        let z = d.dot(&l.axis);
        let rho = (d - l.axis * z).norm();
        let h = 1e-3 * ((rho - l.radius).powi(2) + z * z).sqrt();
        let fd = differences(&l, &p, h);
        assert!(
            (g - fd).norm() < 1e-10 * norm,
            "{p:?}: closed form {g} vs differences {fd}: {:e}",
            (g - fd).norm() / norm
        );
        // Curl- and divergence-free by construction.
        assert!((g - g.transpose()).norm() < 1e-14 * norm);
        assert!(g.trace().abs() < 1e-14 * norm);
    }
}

#[test]
fn closed_form_gradient_on_the_axis_is_the_textbook_one() {
    // dB_z/dz = -3 mu0 I a^2 z / (2 (a^2 + z^2)^(5/2)), and dB_x/dx = dB_y/dy = -dB_z/dz / 2.
    let l = CurrentLoop::new(Vector3::zeros(), Vector3::z(), 2.0, 3.0).unwrap();
    for z in [0.1f64, 1.0, 7.0, -40.0] {
        let (_, g) = l.field_and_gradient(&Vector3::new(0.0, 0.0, z)).unwrap();
        let want = -1.5 * MU0 * 3.0 * 4.0 * z / (4.0 + z * z).powf(2.5);
        assert!((g[(2, 2)] / want - 1.0).abs() < 1e-13, "z = {z}");
        assert!((g[(0, 0)] / (-want / 2.0) - 1.0).abs() < 1e-13);
        assert!(g[(0, 2)].abs() < 1e-18 && g[(0, 1)].abs() < 1e-18);
    }
}

#[test]
fn system_gradient_is_the_sum_of_its_loops() {
    let coils =
        CoilsFile::default_driver(&Layout::AirCoreCompact.geometry(), [0.3, 0.8, -0.2, 0.5]);
    let small: Vec<Coil> = coils
        .coils()
        .into_iter()
        .map(|c| Coil {
            layers: 3,
            turns_per_layer: 5,
            ..c
        })
        .collect();
    let sys = CoilSystem::new(&small, 1.7).unwrap();
    let p = Vector3::new(2e-3, -1e-3, 3e-3);
    let (b, g) = sys.field_and_gradient(&p).unwrap();
    let (mut bs, mut gs) = (Vector3::zeros(), Matrix3::zeros());
    for l in sys.loops() {
        let (bl, gl) = l.field_and_gradient(&p).unwrap();
        bs += bl;
        gs += gl;
    }
    assert!((b - bs * 1.7).norm() < 1e-14 * b.norm());
    assert!((g - gs * 1.7).norm() < 1e-13 * g.norm());
    assert_eq!(b, sys.field(&p).unwrap());
    // On a coil's axis (x for A), where e_rho is any normal.
    let on_axis = Vector3::new(1e-3, 0.0, 0.0);
    let (_, g) = sys.field_and_gradient(&on_axis).unwrap();
    let (_, q) = sys.field_and_gradient_quadrature(&on_axis, 1e-14).unwrap();
    assert!((g - q).norm() < 1e-10 * q.norm(), "{g} vs {q}");
}

#[test]
fn a_bad_coil_in_a_coils_file_is_named_with_the_file() {
    let file = CoilsFile::default_driver(&Layout::AirCoreCompact.geometry(), [0.3, 0.8, -0.2, 0.5]);
    let mut doc = serde_json::to_value(&file).unwrap();
    doc["coils"][1]["inner_radius_mm"] = serde_json::json!(1e3);
    let e = CoilsFile::from_json("rig.json", &doc.to_string()).unwrap_err();
    let text = e.to_string();
    assert!(e.is_input_error(), "{text}");
    assert!(
        text.starts_with("rig.json: coil B: outer_radius_mm"),
        "{text}"
    );
    doc["coils"][1]["inner_radius_mm"] = serde_json::json!(10.0);
    doc["coils"][2]["axis"] = serde_json::json!([0.0, 0.0, 0.0]);
    let text = CoilsFile::from_json("rig.json", &doc.to_string())
        .unwrap_err()
        .to_string();
    assert!(text.starts_with("rig.json: coil C: axis"), "{text}");
}
