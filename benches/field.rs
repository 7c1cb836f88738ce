//! The coil field: the default four-coil system (12,800 loops) at one point.
//!
//! `cargo bench --bench field`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use std::hint::black_box;
use twotail::magnet::{DriveSignal, DriverGeometry, FourCoilDriver};

fn four_coils(c: &mut Criterion) {
    let driver = FourCoilDriver::new(DriverGeometry::default()).unwrap();
    let currents = FourCoilDriver::currents(&DriveSignal::default(), 1.0, 0.0);
    let p = Vector3::new(0.3e-3, -0.2e-3, 0.1e-3);
    let mut group = c.benchmark_group("four_coil_field");
    group.throughput(Throughput::Elements(12_800));
    group.bench_function("closed_form", |b| {
        b.iter(|| driver.field(black_box(&p), currents).unwrap())
    });
    group.sample_size(20);
    group.bench_function("quadrature_field_1e-12", |b| {
        let coils = FourCoilDriver::coils_at(&DriverGeometry::default(), currents);
        let sys = twotail::magnet::CoilSystem::new(&coils, 1.0).unwrap();
        b.iter(|| sys.field_quadrature(black_box(&p), 1e-12).unwrap())
    });
    group.bench_function("quadrature_field_and_gradient_1e-10", |b| {
        b.iter(|| {
            driver
                .field_and_gradient(black_box(&p), currents, 1e-10)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, four_coils);
criterion_main!(benches);
