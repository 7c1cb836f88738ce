//! The time-domain model at 20 and 32 segments: one residual `f(t, q)`,
//! one analytic Jacobian, one W-method iteration matrix (factorised and
//! solved once), one drive period at 2 Hz, and whole points of the default
//! robot at 2, 5 and 10 Hz to their periodic state.
//!
//! `cargo bench --bench time_domain`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::FRAC_PI_2;
use std::hint::black_box;
use twotail::magnet::{DriveSignal, IdealField};
use twotail::model::{Model, TimeDomain};
use twotail::ode::OdeSystem;
use twotail::swim::time_domain::{
    PeriodicParams, TimeDomainModel, TimeDomainParams, periodic_state, start_from_steady,
};
use twotail::swim::{SteadyModel, SteadyParams};
use twotail::{BeamModel, Robot};

/// The ideal drive of the default robot at `f` (Hz).
fn field(f: f64) -> IdealField {
    let sw = Robot::default().swimmer().unwrap();
    IdealField {
        magnitude: sw.field,
        signal: DriveSignal {
            frequency: f,
            swing: sw.swing,
            heading: 0.0,
        },
    }
}

/// The default robot's start at 2 Hz: the steady shape.
fn start(model: &TimeDomainModel<'_>) -> DVector<f64> {
    let sw = Robot::default().swimmer().unwrap();
    let params = SteadyParams {
        beam: BeamModel::EulerBernoulli,
        ..SteadyParams::default()
    };
    let steady = SteadyModel::new(&sw, params).unwrap().solve(2.0).unwrap();
    start_from_steady(model, &steady, FRAC_PI_2)
}

fn pieces(c: &mut Criterion) {
    let sw = Robot::default().swimmer().unwrap();
    let source = field(2.0);
    let mut group = c.benchmark_group("time_domain");
    for n in [20, 32] {
        let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &source).unwrap();
        let q = start(&model);
        let dim = model.dim();
        let mut f = DVector::zeros(dim);
        group.bench_function(format!("residual_n{n}"), |b| {
            b.iter(|| model.rhs(0.1, black_box(&q), &mut f).unwrap())
        });
        let mut jac = DMatrix::zeros(dim, dim);
        group.bench_function(format!("jacobian_n{n}"), |b| {
            b.iter(|| model.jacobian(0.1, black_box(&q), &f, &mut jac).unwrap())
        });
        let mut x = f.clone();
        group.bench_function(format!("iteration_matrix_n{n}"), |b| {
            b.iter(|| {
                model.prepare_iteration(0.1, black_box(&q), 1e4).unwrap();
                x.copy_from(&f);
                model.solve_iteration(&mut x).unwrap();
            })
        });
    }
    group.finish();
}

fn runs(c: &mut Criterion) {
    let sw = Robot::default().swimmer().unwrap();
    let source = field(2.0);
    let mut group = c.benchmark_group("time_domain");
    group.sample_size(10);
    for n in [20, 32] {
        let model = TimeDomainModel::new(&sw, TimeDomainParams { segments: n }, &source).unwrap();
        let q0 = start(&model);
        let p = PeriodicParams {
            frequency: 2.0,
            fixed_periods: Some(1),
            ..PeriodicParams::default()
        };
        group.bench_function(format!("one_period_2hz_n{n}"), |b| {
            b.iter(|| periodic_state(&model, q0.clone(), FRAC_PI_2, &p).unwrap())
        });
        let prepared = Model::TimeDomain(TimeDomain {
            segments: n,
            ..TimeDomain::default()
        })
        .prepare(&Robot::default())
        .unwrap();
        // One iteration is three points: divide by three for one point.
        group.bench_function(format!("three_points_2_5_10hz_n{n}"), |b| {
            b.iter(|| {
                for f in [2.0, 5.0, 10.0] {
                    black_box(prepared.point(f).unwrap());
                }
            })
        });
    }
    group.finish();
}

/// One time-domain point (5 Hz, 20 segments) in unbounded fluid and 30 um
/// above a wall (the issue asks within 1.5x).
fn wall_point(c: &mut Criterion) {
    let mut group = c.benchmark_group("time_domain_wall");
    group.sample_size(10);
    for (name, wall) in [("unbounded", None), ("wall_30um", Some(30.0))] {
        let mut robot = Robot::default();
        robot.fluid.wall_distance_um = wall;
        let prepared = Model::TimeDomain(TimeDomain {
            segments: 20,
            ..TimeDomain::default()
        })
        .prepare(&robot)
        .unwrap();
        group.bench_function(format!("point_5hz_n20_{name}"), |b| {
            b.iter(|| black_box(prepared.point(5.0).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, pieces, runs, wall_point);
criterion_main!(benches);
