//! The time-domain model: one drive period of the default robot.
//!
//! `cargo bench --bench transient`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::f64::consts::FRAC_PI_2;
use twotail::magnet::{DriveSignal, IdealField};
use twotail::swim::transient::{
    PeriodicParams, TransientModel, TransientParams, periodic_state, start_from_steady,
};
use twotail::swim::{SteadyModel, SteadyParams};
use twotail::{BeamModel, Robot};

fn one_period(c: &mut Criterion) {
    let sw = Robot::default().swimmer().unwrap();
    let f = 2.0;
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
    let field = IdealField {
        magnitude: sw.field,
        signal: DriveSignal {
            frequency: f,
            swing: sw.swing,
            heading: 0.0,
        },
    };
    let mut group = c.benchmark_group("time_domain");
    group.sample_size(10);
    for n in [20, 40] {
        let model = TransientModel::new(&sw, TransientParams { segments: n }, &field).unwrap();
        let q0 = start_from_steady(&model, &steady, FRAC_PI_2);
        let p = PeriodicParams {
            frequency: f,
            fixed_periods: Some(1),
            ..PeriodicParams::default()
        };
        group.bench_function(format!("one_period_2hz_n{n}"), |b| {
            b.iter(|| {
                periodic_state(&model, q0.clone(), FRAC_PI_2, &p)
                    .unwrap()
                    .mean_velocity
            })
        });
    }
    group.finish();
}

criterion_group!(benches, one_period);
criterion_main!(benches);
