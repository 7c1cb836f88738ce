//! A cancelled token ends the long computations of its call with
//! `Error::Cancelled`, and only those: a call on a pool of its own, with a
//! token of its own, running at the same time, finishes as if alone; work
//! that carries no token runs. Its own test binary, so that these calls
//! share the process with nothing else.

use nalgebra::Vector3;
use std::sync::Mutex;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Duration;
use twotail::cancel::Token;
use twotail::magnet::{Coil, CoilSystem, FieldSample};
use twotail::progress::Progress;
use twotail::run::sweep::SweepSpec;
use twotail::run::threads::thread_pool;
use twotail::study::simulate::{Drive, Simulation};
use twotail::sweep::Grid;
use twotail::{Error, JobSpec, Model, Outcome, Output, Robot, RunOptions};

fn sweep_spec() -> JobSpec {
    let ratios = Grid::list("ratio", vec![1.25, 1.5]).unwrap();
    let freqs = Grid::range("frequency_hz", 1.0, 20.0, 20).unwrap();
    JobSpec::Sweep(SweepSpec::new(Robot::default(), Model::steady(), &ratios, &freqs).unwrap())
}

fn simulation() -> Simulation {
    Simulation {
        robot: Robot::default(),
        settings: twotail::model::TimeDomain {
            segments: 4,
            ..Default::default()
        },
        drive: Drive::Ideal,
    }
}

/// A coil's field at a few points.
fn field() -> twotail::Result<Vec<FieldSample>> {
    let coil = Coil {
        name: "S".into(),
        center: Vector3::zeros(),
        axis: Vector3::z(),
        inner_radius: 10e-3,
        outer_radius: 20e-3,
        length: 80e-3,
        layers: 4,
        turns_per_layer: 20,
        current: 1.0,
    };
    let points: Vec<_> = (0..16)
        .map(|i| Vector3::new(1e-3 * f64::from(i), 2e-3, 3e-3))
        .collect();
    CoilSystem::new(&[coil], 1.0)?.samples(&points)
}

/// The CSV of a whole sweep run in `dir`, one point per chunk.
fn sweep_csv(dir: &std::path::Path, progress: &dyn Progress) -> twotail::Result<Vec<u8>> {
    let mut options = RunOptions::whole(dir.join("sweep.parts"));
    options.chunk_size = Some(1);
    options.progress = progress;
    match twotail::run(&sweep_spec(), &options)? {
        Outcome::Done(Output::Sweep(out), _) => Ok(out.csv),
        _ => panic!("a whole sweep gives a sweep"),
    }
}

#[test]
fn a_cancelled_token_stops_runs_simulations_and_the_field_of_its_call() {
    let dir = tempfile::tempdir().unwrap();
    let token = Token::new();
    let pool = thread_pool(Some(2), &token).unwrap();
    token.cancel();
    let run = pool.install(|| sweep_csv(dir.path(), &twotail::progress::Silent));
    assert!(matches!(run, Err(Error::Cancelled)), "{:?}", run.err());
    assert!(!dir.path().join("sweep.parts").exists());
    let simulated = pool.install(|| simulation().run(5.0, Some(2), false));
    assert!(matches!(simulated, Err(Error::Cancelled)));
    let simulated = token.within(|| simulation().run(5.0, Some(2), false));
    assert!(matches!(simulated, Err(Error::Cancelled)));
    assert!(matches!(pool.install(field), Err(Error::Cancelled)));
    assert!(!Error::Cancelled.is_input_error());
    // Outside any token, and on a pool of a token not cancelled, they run.
    assert!(sweep_csv(dir.path(), &twotail::progress::Silent).is_ok());
    assert!(simulation().run(5.0, Some(2), false).is_ok());
    assert!(field().is_ok());
    let running = thread_pool(Some(2), &Token::new()).unwrap();
    assert!(running.install(field).is_ok());
}

/// Cancels its token at the first chunk done.
struct CancelAtFirst(Token);

impl Progress for CancelAtFirst {
    fn advance(&self, _n: u64) {
        self.0.cancel();
    }
}

/// Says when its first chunk is done, then holds the run there until told
/// to go on (or a minute has passed).
struct HoldAtFirst {
    started: Mutex<Option<Sender<()>>>,
    go_on: Mutex<Receiver<()>>,
}

impl Progress for HoldAtFirst {
    fn advance(&self, _n: u64) {
        let first = self.started.lock().unwrap().take();
        if let Some(started) = first {
            started.send(()).unwrap();
            let _ = self
                .go_on
                .lock()
                .unwrap()
                .recv_timeout(Duration::from_secs(60));
        }
    }
}

#[test]
fn two_callers_cannot_stop_each_other() {
    let dir = tempfile::tempdir().unwrap();
    let alone = sweep_csv(&dir.path().join("alone"), &twotail::progress::Silent).unwrap();
    let sim_alone = simulation().run(5.0, Some(2), false).unwrap().trajectory;
    let field_alone = field().unwrap();
    assert!(!alone.is_empty() && sim_alone.len() > 2);
    let (started, on_started) = channel();
    let (go_on, on_go_on) = channel();
    let hold = HoldAtFirst {
        started: Mutex::new(Some(started)),
        go_on: Mutex::new(on_go_on),
    };
    let second = dir.path().join("second");
    let other = std::thread::spawn(move || {
        // One worker: held, it holds the whole call.
        let pool = thread_pool(Some(1), &Token::new()).unwrap();
        pool.install(|| {
            let csv = sweep_csv(&second, &hold)?;
            let trajectory = simulation().run(5.0, Some(2), false)?.trajectory;
            Ok::<_, Error>((csv, trajectory, field()?))
        })
    });
    // The other call is under way, held after its first chunk: this one
    // is cancelled midway, on a pool of its own.
    on_started.recv().unwrap();
    let token = Token::new();
    let pool = thread_pool(Some(2), &token).unwrap();
    let run = pool.install(|| sweep_csv(&dir.path().join("first"), &CancelAtFirst(token.clone())));
    assert!(matches!(run, Err(Error::Cancelled)), "{:?}", run.err());
    assert!(token.is_cancelled());
    go_on.send(()).unwrap();
    let (csv, trajectory, samples) = other.join().unwrap().unwrap();
    assert_eq!(csv, alone);
    assert_eq!(trajectory, sim_alone);
    assert_eq!(samples.len(), field_alone.len());
    for (a, b) in samples.iter().zip(&field_alone) {
        assert_eq!((a.field, a.gradient), (b.field, b.gradient));
    }
}
