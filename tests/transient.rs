//! The time-domain model against the steady one, and its symmetries.

use nalgebra::DVector;
use twotail::magnet::{DriveSignal, IdealField};
use twotail::ode::OdeParams;
use twotail::swim::transient::{
    PeriodicParams, TransientModel, TransientParams, periodic_state, start_from_steady,
};
use twotail::swim::{SteadyModel, SteadyParams};
use twotail::{BeamModel, Robot, Swimmer};

const HEADING: f64 = std::f64::consts::FRAC_PI_2;

fn swimmer(ratio: f64, swing: f64) -> Swimmer {
    let mut r = Robot::default().with_ratio(ratio);
    r.drive.swing_rad = swing;
    r.swimmer().unwrap()
}

fn source(sw: &Swimmer, f: f64) -> IdealField {
    IdealField {
        magnitude: sw.field,
        signal: DriveSignal {
            frequency: f,
            swing: sw.swing,
            heading: 0.0,
        },
    }
}

fn params(f: f64, rel_tol: f64) -> PeriodicParams {
    PeriodicParams {
        frequency: f,
        ode: OdeParams {
            rel_tol,
            ..OdeParams::default()
        },
        ..PeriodicParams::default()
    }
}

#[test]
fn small_amplitude_agrees_with_the_steady_model() {
    // Below the reversal (2 Hz) and past it (8 Hz), ratio 1.5, swing 0.05 rad.
    for f in [2.0, 8.0] {
        let sw = swimmer(1.5, 0.05);
        let steady = SteadyModel::new(
            &sw,
            SteadyParams {
                beam: BeamModel::EulerBernoulli,
                ..SteadyParams::default()
            },
        )
        .unwrap()
        .solve(f)
        .unwrap();
        let src = source(&sw, f);
        let model = TransientModel::new(&sw, TransientParams::default(), &src).unwrap();
        let q0 = start_from_steady(&model, &steady, HEADING);
        let r = periodic_state(&model, q0, HEADING, &params(f, 1e-7)).unwrap();
        let ratio = r.mean_velocity / steady.velocity;
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "{f} Hz: U {} vs steady {} ({ratio})",
            r.mean_velocity,
            steady.velocity
        );
        let amp = r.head_angle_amplitude / steady.head_angle.norm();
        assert!(
            (amp - 1.0).abs() < 0.01,
            "{f} Hz: head amplitude ratio {amp}"
        );
    }
}

#[test]
fn identical_tails_do_not_drift_and_no_swing_no_motion() {
    let f = 3.0;
    let sw = swimmer(1.0, 0.3);
    let src = source(&sw, f);
    let model = TransientModel::new(&sw, TransientParams { segments: 10 }, &src).unwrap();
    let r = periodic_state(&model, model.straight(HEADING), HEADING, &params(f, 1e-7)).unwrap();
    // Drift per period against the head's lateral beat: zero by symmetry.
    let beat = r.head_angle_amplitude * 40e-6 * 2.0 * std::f64::consts::PI * f;
    assert!(
        r.mean_velocity.abs() < 1e-6 * beat,
        "U = {} (beat scale {beat})",
        r.mean_velocity
    );

    let still = swimmer(1.5, 0.05);
    let quiet = IdealField {
        magnitude: still.field,
        signal: DriveSignal {
            frequency: f,
            swing: 0.0,
            heading: 0.0,
        },
    };
    let model = TransientModel::new(&still, TransientParams { segments: 10 }, &quiet).unwrap();
    let q0 = model.straight(HEADING);
    let r = periodic_state(&model, q0.clone(), HEADING, &params(f, 1e-8)).unwrap();
    assert!(
        (&r.state - &q0).amax() < 1e-12,
        "a straight robot in a steady aligned field stays put"
    );
    assert!(r.mean_velocity.abs() < 1e-20, "{}", r.mean_velocity);
}

#[test]
fn motion_is_force_and_torque_free() {
    let sw = swimmer(1.5, 0.7);
    let src = source(&sw, 4.0);
    let model = TransientModel::new(&sw, TransientParams::default(), &src).unwrap();
    // A bent state: every angle perturbed.
    let mut q = model.straight(HEADING);
    for i in 2..q.len() {
        q[i] += 0.3 * ((i as f64) * 0.7).sin();
    }
    let dq = model.velocity(0.01, &q).unwrap();
    let (force, torque) = model.net_load(0.01, &q, &dq).unwrap();
    let scale = model.forces(0.01, &q).unwrap().amax();
    assert!(
        force.norm() < 1e-12 * scale / 1e-4 && torque.abs() < 1e-12 * scale,
        "{force} {torque}"
    );
    // The resistance is symmetric positive definite.
    let r = model.resistance(&q);
    assert!((&r - r.transpose()).amax() < 1e-14 * r.amax());
    assert!(r.cholesky().is_some());
    let _ = DVector::<f64>::zeros(1);
}
