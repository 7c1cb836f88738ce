//! The explorer's map endpoint next to the sweep it answers with: the
//! default 101 x 191 map of the Figure 2a robot (a) as `twotail sweep`
//! computes it (in memory, its reversals refined, as its picture needs),
//! (b) as the explorer's view computes it (the same, into the page's
//! arrays), and (c) through the running server, over HTTP on loopback
//! (JSON body in, JSON map out).
//!
//! `cargo bench --bench serve`. The redraw latency seen in the browser is
//! measured by `tests/browser/bench_redraw.py`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::io::{Read, Write};
use twotail::run::explore::View;
use twotail::run::{ComputeOptions, JobSpec};

fn the_map_three_ways(c: &mut Criterion) {
    let view = View::shipped("figure2a").unwrap();
    let job = JobSpec::Sweep(view.spec().unwrap());
    let options = ComputeOptions {
        refine_reversals: true,
        ..Default::default()
    };
    let mut group = c.benchmark_group("serve");
    group.sample_size(20);
    group.bench_function("sweep_101x191_refined", |b| {
        b.iter(|| black_box(twotail::run::compute(&job, &options).unwrap()))
    });
    group.bench_function("view_map_101x191", |b| {
        b.iter(|| black_box(view.map(&twotail::Silent).unwrap()))
    });
    let address = start_server();
    let body = format!(
        r#"{{"client":"bench","view":{{"robot":{}}}}}"#,
        serde_json::to_string(&view.robot).unwrap()
    );
    group.bench_function("endpoint_map_101x191", |b| {
        b.iter(|| black_box(post(&address, "/api/map", &body)))
    });
    group.finish();
}

/// A server on a port the system picks, in a thread of its own.
fn start_server() -> String {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let options = twotail::serve::ServeOptions {
            port: 0,
            ..Default::default()
        };
        twotail::serve::serve(&options, |url| tx.send(url.to_string()).unwrap()).unwrap();
    });
    let url = rx.recv().unwrap();
    url.trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string()
}

/// The answer's bytes of a POST of `body` to `path`.
fn post(address: &str, path: &str, body: &str) -> Vec<u8> {
    let mut s = std::net::TcpStream::connect(address).unwrap();
    let request = format!(
        "POST {path} HTTP/1.1\r\nHost: {address}\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    s.write_all(request.as_bytes()).unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    assert!(out.starts_with(b"HTTP/1.1 200"));
    out
}

criterion_group!(benches, the_map_three_ways);
criterion_main!(benches);
