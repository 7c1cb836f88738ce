//! The coil field at one workspace point: one loop, one coil, and the
//! default four-coil driver, in both winding models.
//!
//! `cargo bench --bench field`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use std::hint::black_box;
use twotail::magnet::{
    CoilSystem, CurrentLoop, DriveSignal, FourCoilDriver, Layout, Winding, pack::DEFAULT_TOLERANCE,
};

/// A point in the 1 mm workspace, off every axis.
fn point() -> Vector3<f64> {
    Vector3::new(0.3e-3, -0.2e-3, 0.1e-3)
}

fn one_loop(c: &mut Criterion) {
    // A turn of coil A: radius 15 mm, 60 mm from the point along its axis.
    let l = CurrentLoop::new(Vector3::new(60e-3, 0.0, 0.0), Vector3::x(), 15e-3, 1.0).unwrap();
    let p = point();
    let mut group = c.benchmark_group("loop");
    group.bench_function("field", |b| b.iter(|| l.field(black_box(&p)).unwrap()));
    group.bench_function("field_and_gradient", |b| {
        b.iter(|| l.field_and_gradient(black_box(&p)).unwrap())
    });
    group.bench_function("quadrature_field_and_gradient_1e-10", |b| {
        b.iter(|| {
            l.field_and_gradient_quadrature(black_box(&p), 1e-10)
                .unwrap()
        })
    });
    group.finish();
}

fn one_coil(c: &mut Criterion) {
    let g = Layout::IronCore.geometry();
    let coil = FourCoilDriver::coils_at(&g, [1.0; 4]).swap_remove(0);
    let turns = CoilSystem::new(&[coil], g.core_gain).unwrap();
    let pack = turns
        .clone()
        .with_winding(Winding::Pack, DEFAULT_TOLERANCE)
        .unwrap();
    let p = point();
    let mut group = c.benchmark_group("coil");
    for (name, sys) in [("turns", &turns), ("pack", &pack)] {
        group.bench_function(format!("{name}_field_and_gradient"), |b| {
            b.iter(|| sys.field_and_gradient(black_box(&p)).unwrap())
        });
    }
    group.finish();
}

fn four_coils(c: &mut Criterion) {
    let turns = FourCoilDriver::new(Layout::IronCore.geometry()).unwrap();
    let pack = turns
        .clone()
        .with_winding(Winding::Pack, DEFAULT_TOLERANCE)
        .unwrap();
    let currents = FourCoilDriver::currents(&DriveSignal::default(), 1.0, 0.0);
    let p = point();
    let mut group = c.benchmark_group("four_coil_driver");
    for (name, driver) in [("turns", &turns), ("pack", &pack)] {
        group.bench_function(format!("{name}_field"), |b| {
            b.iter(|| driver.field(black_box(&p), currents).unwrap())
        });
        group.bench_function(format!("{name}_field_and_gradient"), |b| {
            b.iter(|| driver.field_and_gradient(black_box(&p), currents).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, one_loop, one_coil, four_coils);
criterion_main!(benches);
