//! The nonlocal hydrodynamics: the default robot's 6x6 resistance (what
//! `twotail resistance --hydro nonlocal` computes), the steady model's
//! assembly at its default resolution (16 beam elements and 48 segments
//! per tail; once per robot) and one frequency solved (the cost per point
//! of a map).
//!
//! `cargo bench --bench nonlocal`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use twotail::Robot;
use twotail::beam::BeamModel;
use twotail::hydro::nonlocal::{Fluid, HeadResolution, Mobility};
use twotail::swim::discrete::{DiscreteModel, Resolution};

fn resistance(c: &mut Criterion) {
    let swimmer = Robot::default().swimmer().unwrap();
    let geometry = swimmer.nonlocal_geometry(48);
    let fluid = Fluid {
        viscosity: swimmer.viscosity,
        wall: false,
    };
    let mut group = c.benchmark_group("nonlocal");
    group.sample_size(10);
    group.bench_function("resistance_default_robot_48_segments", |b| {
        b.iter(|| {
            let mobility = Mobility::new(&geometry, &fluid, &HeadResolution::default()).unwrap();
            black_box(mobility.rigid_resistance(&nalgebra::Vector3::zeros(), None))
        })
    });
    group.finish();
}

fn steady(c: &mut Criterion) {
    let swimmer = Robot::default().swimmer().unwrap();
    let resolution = Resolution::default();
    let mut group = c.benchmark_group("nonlocal");
    group.sample_size(10);
    group.bench_function("steady_assembly_default", |b| {
        b.iter(|| {
            DiscreteModel::nonlocal(&swimmer, BeamModel::EulerBernoulli, &resolution).unwrap()
        })
    });
    let model = DiscreteModel::nonlocal(&swimmer, BeamModel::EulerBernoulli, &resolution).unwrap();
    group.bench_function("steady_point_default", |b| {
        b.iter(|| model.solve(black_box(3.5)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, resistance, steady);
criterion_main!(benches);
