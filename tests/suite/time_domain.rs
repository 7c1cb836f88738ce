//! The time-domain model against the steady one, and its symmetries.

use nalgebra::DVector;
use twotail::magnet::{DriveSignal, IdealField};
use twotail::ode::{Method, OdeParams};
use twotail::swim::time_domain::{
    PeriodicParams, TimeDomainModel, TimeDomainParams, periodic_state, start_from_steady,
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
        let model = TimeDomainModel::new(&sw, TimeDomainParams::default(), &src).unwrap();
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
    let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: 10 }, &src).unwrap();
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
    let model = TimeDomainModel::new(&still, TimeDomainParams { segments: 10 }, &quiet).unwrap();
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
    let model = TimeDomainModel::new(&sw, TimeDomainParams::default(), &src).unwrap();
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

#[test]
fn resistance_matches_the_kinematics_of_the_segments() {
    // An independent assembly: the midpoint velocity Jacobians by finite
    // differences of the centreline, R = sum ds J^T K J + rotation + head.
    let sw = swimmer(1.3, 0.5);
    let src = source(&sw, 3.0);
    let n = 6;
    let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &src).unwrap();
    let mut q = model.straight(0.4);
    for i in 0..q.len() {
        q[i] += 0.4 * ((i as f64) * 1.3).cos();
    }
    let mids = |q: &DVector<f64>| -> Vec<nalgebra::Vector2<f64>> {
        model
            .centrelines(q)
            .iter()
            .flat_map(|(_, nodes)| {
                nodes
                    .windows(2)
                    .map(|w| (w[0] + w[1]) * 0.5)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let dim = model.dim();
    let base = mids(&q);
    let h = 1e-7;
    let mut jac = vec![nalgebra::DMatrix::<f64>::zeros(2, dim); base.len()];
    for j in 0..dim {
        let (mut p, mut m) = (q.clone(), q.clone());
        p[j] += h;
        m[j] -= h;
        let (mp, mm) = (mids(&p), mids(&m));
        for k in 0..base.len() {
            let d = (mp[k] - mm[k]) / (2.0 * h);
            jac[k][(0, j)] = d.x;
            jac[k][(1, j)] = d.y;
        }
    }
    let mut want = nalgebra::DMatrix::<f64>::zeros(dim, dim);
    let head = twotail::hydro::SpheroidResistance::new(
        sw.head.semi_major,
        sw.head.semi_minor,
        sw.viscosity,
    )
    .unwrap();
    let a = nalgebra::Vector2::new(q[2].cos(), q[2].sin());
    let aa = a * a.transpose();
    let d = aa * head.axial + (nalgebra::Matrix2::identity() - aa) * head.transverse;
    for i in 0..2 {
        for j in 0..2 {
            want[(i, j)] += d[(i, j)];
        }
    }
    want[(2, 2)] += head.rotation;
    for (k, jk) in jac.iter().enumerate() {
        let (tail, seg) = (k / n, k % n);
        let t = if tail == 0 {
            sw.tail_a.unwrap()
        } else {
            sw.tail_b.unwrap()
        };
        let rft = twotail::hydro::RftCoefficients::new(t.length, t.radius, sw.viscosity).unwrap();
        let ds = t.length / n as f64;
        let phi = q[3 + tail * n + seg];
        let tv = nalgebra::Vector2::new(phi.cos(), phi.sin());
        let tt = tv * tv.transpose();
        let kmat = (tt * rft.tangential + (nalgebra::Matrix2::identity() - tt) * rft.normal) * ds;
        want += jk.transpose() * kmat * jk;
        want[(3 + tail * n + seg, 3 + tail * n + seg)] += rft.normal * ds.powi(3) / 12.0;
    }
    let got = model.resistance(&q);
    assert!(
        (&got - &want).amax() < 1e-7 * want.amax(),
        "max difference {}",
        (&got - &want).amax() / want.amax()
    );
}

/// A bent, moving state of `model`: every coordinate perturbed by a
/// pseudo-random amount (a linear congruential sequence from `seed`).
fn random_state(model: &TimeDomainModel<'_>, seed: u64, size: f64) -> DVector<f64> {
    let mut x = seed;
    let mut next = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut q = model.straight(6.0 * next());
    q[0] = 1e-4 * next();
    q[1] = 1e-4 * next();
    for i in 2..q.len() {
        q[i] += size * next();
    }
    q
}

#[test]
fn the_chain_solve_is_the_dense_one() {
    // The O(N) recursion against R assembled and Cholesky-factorised, on
    // strongly bent states (every angle within +-0.75 rad of the axis).
    for (n, seed) in [(2, 1), (7, 2), (32, 3), (60, 4)] {
        let sw = swimmer(1.3 + 0.1 * seed as f64, 0.7);
        let src = source(&sw, 4.0);
        let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &src).unwrap();
        let q = random_state(&model, seed, 1.5);
        let (fast, dense) = (
            model.velocity(0.02, &q).unwrap(),
            model.velocity_dense(0.02, &q).unwrap(),
        );
        let err = (&fast - &dense).norm() / dense.norm();
        assert!(err < 1e-10, "N = {n}: relative difference {err:e}");
    }
}

/// Checks the analytic Jacobian of `model` at `q` against central
/// differences of the dense velocity, column by column: the norm of the
/// difference at most 1e-6 of the column's norm (or of the Jacobian's
/// largest column, for a column that is zero).
fn check_jacobian(model: &TimeDomainModel<'_>, t: f64, q: &DVector<f64>) {
    use twotail::ode::OdeSystem;
    let n = model.dim();
    let f = model.velocity(t, q).unwrap();
    let mut jac = nalgebra::DMatrix::zeros(n, n);
    assert!(model.jacobian(t, q, &f, &mut jac).unwrap());
    let mut cols = Vec::new();
    for j in 0..n {
        let h = if j < 2 { 1e-6 } else { 1e-5 };
        let (mut p, mut m) = (q.clone(), q.clone());
        p[j] += h;
        m[j] -= h;
        let col = (model.velocity_dense(t, &p).unwrap() - model.velocity_dense(t, &m).unwrap())
            / (2.0 * h);
        cols.push(col);
    }
    let largest = cols.iter().map(|c| c.norm()).fold(0.0, f64::max);
    for (j, col) in cols.iter().enumerate() {
        let err = (jac.column(j) - col).norm();
        let scale = if col.norm() > 1e-8 * largest {
            col.norm()
        } else {
            largest
        };
        assert!(
            err <= 1e-6 * scale,
            "column {j}: relative error {:e}",
            err / scale
        );
    }
}

#[test]
fn jacobian_matches_central_differences_of_the_velocity() {
    for (n, seed) in [(3, 11), (7, 12), (20, 13)] {
        let sw = swimmer(1.5, 0.7);
        let src = source(&sw, 4.0);
        let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &src).unwrap();
        for k in 0..3 {
            let q = random_state(&model, seed * 10 + k, 1.0);
            check_jacobian(&model, 0.03 + 0.01 * k as f64, &q);
        }
    }
}

#[test]
fn jacobian_in_the_coils_field_matches_central_differences() {
    // The coils' field has a gradient: a force on the head, a torque that
    // depends on where the head is.
    use twotail::magnet::DriveAngle;
    let sw = swimmer(1.5, 0.7);
    let signal = DriveSignal {
        frequency: 4.0,
        swing: sw.swing,
        heading: 0.0,
    };
    // The exact field of the default coils, winding pack.
    let coils = twotail::study::simulate::CoilDrive {
        winding: twotail::magnet::Winding::Pack,
        ..twotail::study::simulate::CoilDrive::layout(twotail::magnet::Layout::IronCore)
    };
    let src = coils
        .source(DriveAngle::Signal(signal), sw.field, false)
        .unwrap();
    let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: 6 }, src.as_ref()).unwrap();
    for k in 0..3 {
        let mut q = random_state(&model, 40 + k, 1.0);
        q[0] = 3e-4 * (k as f64 - 1.0);
        q[1] = -2e-4;
        check_jacobian(&model, 0.01 + 0.02 * k as f64, &q);
    }
}

#[test]
fn converges_at_second_order_in_the_segment_count() {
    // Swing 0.02 rad at 8 Hz (past the reversal): 1 - U/U_steady is
    // 6.9e-3, 1.9e-3, 5.4e-4 for N = 10, 20, 40, tending to the O(swing^2)
    // nonlinear correction (about 1e-4).
    let (f, swing) = (8.0, 0.02);
    let sw = swimmer(1.5, swing);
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
    let dev = |n: usize| {
        let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &src).unwrap();
        let q0 = start_from_steady(&model, &steady, HEADING);
        let mut p = params(f, 1e-9);
        p.tolerance = 1e-6;
        1.0 - periodic_state(&model, q0, HEADING, &p)
            .unwrap()
            .mean_velocity
            / steady.velocity
    };
    let (d10, d20, d40) = (dev(10), dev(20), dev(40));
    let order = ((d10 - d20) / (d20 - d40)).log2();
    assert!(
        (order - 2.0).abs() < 0.2,
        "order {order} from {d10} {d20} {d40}"
    );
    // Richardson: the limit is the small nonlinear correction.
    let limit = d40 - (d20 - d40) / 3.0;
    assert!(limit.abs() < 5e-4, "{limit}");
}

#[test]
fn time_domain_sweep_point_carries_the_steady_thrusts_at_small_amplitude() {
    let mut robot = Robot::default();
    robot.drive.swing_rad = 0.05;
    let model = twotail::Model::time_domain();
    let nl = model
        .prepare(&robot.with_ratio(1.5))
        .unwrap()
        .point(2.0)
        .unwrap();
    let steady = SteadyModel::new(
        &robot.swimmer().unwrap(),
        SteadyParams {
            beam: BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )
    .unwrap()
    .solve(2.0)
    .unwrap();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(nl.velocity, steady.velocity) < 0.01);
    assert!(
        rel(nl.thrust_short, steady.thrust_a) < 0.01,
        "{} vs {}",
        nl.thrust_short,
        steady.thrust_a
    );
    assert!(
        rel(nl.thrust_long, steady.thrust_b) < 0.01,
        "{} vs {}",
        nl.thrust_long,
        steady.thrust_b
    );
    assert!(rel(nl.head_lateral_amplitude, steady.head_lateral.norm()) < 0.01);
    assert!(nl.balance_residual < 1e-12);
}

#[test]
fn a_schedule_swims_forward_then_back_without_a_u_turn() {
    use twotail::magnet::schedule::{DriveSchedule, ScheduleSegment, ScheduledField};
    // The ratio-1.5 robot reverses near 4.4 Hz: 2 Hz forward, 10 Hz back.
    let sw = swimmer(1.5, std::f64::consts::FRAC_PI_4);
    let schedule = DriveSchedule::new(vec![
        ScheduleSegment {
            duration: 2.0,
            frequency: 2.0,
            heading: 0.0,
        },
        ScheduleSegment {
            duration: 1.0,
            frequency: 10.0,
            heading: 0.0,
        },
    ])
    .unwrap();
    let field = ScheduledField {
        magnitude: sw.field,
        swing: sw.swing,
        schedule: schedule.clone(),
    };
    let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: 10 }, &field).unwrap();
    let steady = SteadyModel::new(
        &sw,
        SteadyParams {
            beam: BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )
    .unwrap()
    .solve(2.0)
    .unwrap();
    let q0 = start_from_steady(&model, &steady, HEADING);
    let (segs, _, _) = twotail::swim::time_domain::run_schedule(
        &model,
        q0,
        &schedule,
        &OdeParams::default(),
        &mut |_, _| {},
    )
    .unwrap();
    assert!(segs[0].mean_velocity > 0.0, "forward: {:?}", segs[0]);
    assert!(segs[1].mean_velocity < 0.0, "back: {:?}", segs[1]);
    // No U-turn: the head keeps within its beat of the heading.
    for s in &segs {
        assert!(s.max_heading_deviation < 0.5, "{s:?}");
    }
}

#[test]
fn converges_as_the_integration_tolerance_shrinks() {
    // Two periods at fixed N: the mean velocity's error against a tight run
    // falls like tol^(p / (q + 1)) for steps of order p under local error
    // control with an estimate of order q + 1: tol^(2/3) for ode23s (2(3)),
    // tol for the default ROS34PW2 (3(2)).
    let sw = swimmer(1.5, std::f64::consts::FRAC_PI_4);
    let f = 3.0;
    let src = source(&sw, f);
    let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: 10 }, &src).unwrap();
    // Measured: 3.5e-10 and 1.3e-11 m/s, order 0.71 (ode23s); 1.0e-10 and
    // 1.7e-12 m/s, order 0.90 (ROS34PW2).
    for (method, exponent) in [(Method::Ode23s, 2.0 / 3.0), (Method::Ros34pw2, 1.0)] {
        let u = |tol: f64| {
            let mut p = params(f, tol);
            p.ode.method = method;
            p.fixed_periods = Some(2);
            periodic_state(&model, model.straight(HEADING), HEADING, &p)
                .unwrap()
                .mean_velocity
        };
        let reference = u(1e-10);
        let (e5, e7) = ((u(1e-5) - reference).abs(), (u(1e-7) - reference).abs());
        let order = (e5 / e7).log10() / 2.0;
        assert!(
            (order - exponent).abs() < 0.15,
            "{method:?}: errors {e5:e} {e7:e}, order {order}"
        );
    }
}

/// The time-domain reversal of `predict`, at small amplitude, is the
/// steady (Euler-Bernoulli) one: the root it refines is a root of the
/// time-domain velocity, within the discretisation error of N = 20
/// (0.2 % in U near 8 Hz, less in the root).
#[test]
fn the_time_domain_reversal_at_small_amplitude_is_the_steady_one() {
    use twotail::predict::Predictor;
    let mut robot = Robot::default();
    robot.drive.swing_rad = 0.05;
    let mut p = Predictor::new(twotail::Model::TimeDomain(twotail::model::TimeDomain {
        segments: 20,
        ..twotail::model::TimeDomain::default()
    }));
    let f = p.first_reversal(&robot).unwrap().unwrap();
    p.model = twotail::Model::Steady(twotail::model::Steady {
        beam: twotail::BeamModel::EulerBernoulli,
        ..twotail::model::Steady::default()
    });
    let f0 = p.first_reversal(&robot).unwrap().unwrap();
    assert!((f / f0 - 1.0).abs() < 5e-3, "{f} vs {f0}");
    assert!(f != f0);
}

#[test]
fn the_w_iteration_solves_the_elastic_and_magnetic_linearisation() {
    // (alpha R - dQ/dq) x = R b along the chain against the dense solve; in
    // the uniform field dQ/dq is the elastic band and the magnetic
    // torque's theta derivative, differenced here from the forces.
    use twotail::ode::OdeSystem;
    for (n, seed, alpha) in [(2, 5, 1e3), (9, 6, 50.0), (32, 7, 1e5)] {
        let sw = swimmer(1.4, 0.7);
        let src = source(&sw, 4.0);
        let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &src).unwrap();
        let q = random_state(&model, seed, 1.0);
        let dim = model.dim();
        let t = 0.013;
        let mut dq = nalgebra::DMatrix::zeros(dim, dim);
        for j in 0..dim {
            let (mut p, mut m) = (q.clone(), q.clone());
            p[j] += 1e-6;
            m[j] -= 1e-6;
            let col = (model.forces(t, &p).unwrap() - model.forces(t, &m).unwrap()) / 2e-6;
            dq.set_column(j, &col);
        }
        let r = model.resistance(&q);
        let b = random_state(&model, seed + 100, 1.0);
        let want = (&r * alpha - &dq).lu().solve(&(&r * &b)).unwrap();
        model.prepare_iteration(t, &q, alpha).unwrap();
        let mut got = b.clone();
        model.solve_iteration(&mut got).unwrap();
        let err = (&got - &want).norm() / want.norm();
        assert!(err < 1e-8, "N = {n}: relative difference {err:e}");
    }
}
