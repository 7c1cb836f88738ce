//! A requested stop ends the long computations with `Error::Cancelled`,
//! and clearing it lets them run again. Alone in its own test binary: the
//! request is process-wide.

use twotail::run::sweep::SweepSpec;
use twotail::study::simulate::{Drive, Simulation};
use twotail::sweep::Grid;
use twotail::{Error, JobSpec, Model, Robot, RunOptions, cancel};

fn sweep_spec() -> JobSpec {
    let ratios = Grid::list("ratio", vec![1.25, 1.5]).unwrap();
    let freqs = Grid::range("frequency_hz", 1.0, 20.0, 20).unwrap();
    JobSpec::Sweep(SweepSpec::new(Robot::default(), Model::steady(), &ratios, &freqs).unwrap())
}

#[test]
fn a_requested_stop_cancels_runs_and_integrations_until_cleared() {
    let dir = tempfile::tempdir().unwrap();
    let parts = dir.path().join("cancelled.parts");
    let sim = Simulation {
        robot: Robot::default(),
        settings: twotail::model::TimeDomain {
            segments: 4,
            ..Default::default()
        },
        drive: Drive::Ideal,
    };
    cancel::request();
    let run = twotail::run(&sweep_spec(), &RunOptions::whole(&parts));
    assert!(matches!(run, Err(Error::Cancelled)), "{:?}", run.err());
    let simulated = sim.run(5.0, Some(2), false);
    assert!(matches!(simulated, Err(Error::Cancelled)));
    assert!(!Error::Cancelled.is_input_error());
    cancel::clear();
    let parts = dir.path().join("again.parts");
    assert!(twotail::run(&sweep_spec(), &RunOptions::whole(&parts)).is_ok());
    assert!(sim.run(5.0, Some(2), false).is_ok());
}
