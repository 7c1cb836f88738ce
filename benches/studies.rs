//! The studies researchers wait on, each as the library runs it for its
//! command: a three-hypothesis fit, a small uncertainty run, the field map
//! of the turns, the quick discrimination subset, and one robot's first reversal (the scan that fit,
//! uncertainty and design repeat per robot).
//!
//! `cargo bench --bench studies`. Whole-process figures for the commands
//! are in the closing notes and the changelog.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use twotail::Robot;
use twotail::magnet::{FourCoilDriver, Layout, Winding};
use twotail::run::monte_carlo_request::McRequest;
use twotail::study::fit::FitAsk;
use twotail::study::predict::Predictor;

fn fit_three_geometries(c: &mut Criterion) {
    let ask = FitAsk {
        geometry: "fixed-short,fixed-long,fixed-total".into(),
        ..FitAsk::default()
    };
    let (request, _) = ask.request().unwrap();
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.bench_function("fit_three_geometries", |b| {
        b.iter(|| request.run(&|_| {}).unwrap())
    });
    group.finish();
}

fn uncertainty_200_samples(c: &mut Criterion) {
    let request = McRequest {
        samples: 200,
        ..McRequest::default()
    };
    let (spec, _) = request.spec().unwrap();
    let runs = spec.plan().unwrap();
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.bench_function("uncertainty_paper_groups_200_samples", |b| {
        b.iter(|| {
            for g in &runs {
                black_box(twotail::study::uncertainty::run(&g.setup, &twotail::Silent).unwrap());
            }
        })
    });
    group.finish();
}

fn field_map_turns(c: &mut Criterion) {
    let g = Layout::IronCore.geometry();
    let coils = FourCoilDriver::coils_at(&g, [0.7, 0.7, -0.7, -0.7]);
    let (plane, half) = (twotail::magnet::map::Plane::Xy, 0.1);
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.bench_function("field_map_turns_60x60", |b| {
        b.iter(|| {
            twotail::magnet::map::field_map(&coils, g.core_gain, Winding::Turns, plane, half, 60)
                .unwrap()
        })
    });
    group.finish();
}

fn discriminate_quick(c: &mut Criterion) {
    use twotail::study::discriminate::DiscriminateRequest;
    let spec = DiscriminateRequest {
        sets: "quick".into(),
        geometry: "fixed-long".into(),
        fluids: "unbounded".into(),
        leave_one_out: false,
        ..DiscriminateRequest::default()
    }
    .spec()
    .unwrap();
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.bench_function("discriminate_quick_without_loo", |b| {
        b.iter(|| black_box(spec.compute(&twotail::Silent).unwrap()))
    });
    group.finish();
}

fn first_reversal(c: &mut Criterion) {
    let (p, robot) = (Predictor::steady(), Robot::default().with_ratio(1.5));
    c.bench_function("studies/first_reversal_steady", |b| {
        b.iter(|| p.first_reversal(black_box(&robot)).unwrap())
    });
}

criterion_group!(
    benches,
    first_reversal,
    fit_three_geometries,
    uncertainty_200_samples,
    field_map_turns,
    discriminate_quick
);
criterion_main!(benches);
