//! The benchmarks of twotail: `cargo bench` (all), `cargo bench --bench
//! steady` (the steady model and sweeps), `--bench time_domain` (the
//! time-domain model), `--bench field` (the coil field). This library is
//! empty; the benchmarks are the package's bench targets.
