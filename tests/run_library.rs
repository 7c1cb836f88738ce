//! Whole, sharded, resumed and merged studies through the library's run
//! layer, in-process (tests/shard.rs does the same through processes).

use std::path::Path;
use std::sync::Mutex;
use twotail::io::PictureFormat;
use twotail::run::monte_carlo::{McLabels, MonteCarloSpec};
use twotail::run::steer::{SteerLabels, SteerSpec};
use twotail::run::sweep::SweepSpec;
use twotail::run::{JobSpec, Outcome, Output, RunOptions, Shard, merge, run};
use twotail::sweep::Grid;
use twotail::uncertainty::{Distribution, Uncertain};
use twotail::{Model, Progress, Robot};

fn sweep_spec() -> SweepSpec {
    let ratios = Grid::parse("r", "1.2:2:9", 1.0, 100.0).unwrap();
    let freqs = Grid::parse("f", "1:20:40", 0.0, 1e6).unwrap();
    SweepSpec::new(Robot::default(), Model::steady(), &ratios, &freqs).unwrap()
}

fn mc_spec() -> MonteCarloSpec {
    MonteCarloSpec {
        reference: Robot::default(),
        model: Model::steady(),
        geometry: twotail::geometry::Geometry::FixedShort,
        vary: vec![Uncertain {
            parameter: twotail::parameter::Parameter::RadiusUm,
            mean: 2.2,
            sd: 0.1,
            distribution: Distribution::Normal,
        }],
        groups: None,
        samples: 37,
        seed: 7,
        frequencies: vec![3.0],
        bins: 10,
        picture_format: PictureFormat::Svg,
        labels: McLabels::default(),
    }
}

fn steer_spec() -> SteerSpec {
    SteerSpec {
        reference: Robot::default(),
        model: Model::steady(),
        ratios: vec![1.2, 1.5, 1.8],
        short_lengths_um: vec![150.0, 250.0],
        keep: 3,
        picture_format: PictureFormat::Svg,
        labels: SteerLabels::default(),
    }
}

/// A whole run into `parts`, its output and manifest text.
fn whole(spec: &JobSpec, parts: &Path, chunk: usize) -> (Output, String) {
    let mut o = RunOptions::whole(parts);
    o.chunk_size = Some(chunk);
    match run(spec, &o).unwrap() {
        Outcome::Done(out, manifest) => (out, manifest),
        Outcome::Share(_) => panic!("a whole run ends with its output"),
    }
}

/// Runs every share of `n` into its own folder under `dir`; the folders.
fn shards(spec: &JobSpec, dir: &Path, n: usize, chunk: usize) -> Vec<std::path::PathBuf> {
    (0..n)
        .map(|k| {
            let parts = dir.join(format!("p{k}"));
            let mut o = RunOptions::whole(&parts);
            o.shard = Shard::parse("shard", &format!("{k}/{n}"), &|_| None).unwrap();
            o.chunk_size = Some(chunk);
            match run(spec, &o).unwrap() {
                Outcome::Share(r) => assert_eq!(r.owned, r.computed),
                Outcome::Done(..) => panic!("a share does not assemble"),
            }
            parts
        })
        .collect()
}

fn csv(o: &Output) -> Vec<u8> {
    match o {
        Output::Sweep(s) => s.csv.clone(),
        Output::Reversal(r) => r.csv.clone(),
        Output::MonteCarlo(m) => format!("{:?}", m.runs).into_bytes(),
        Output::Steer(s) => format!("{:?} {:?}", s.candidates, s.pairs).into_bytes(),
    }
}

#[test]
fn shards_merged_in_process_equal_one_run_for_every_job() {
    let specs = [
        JobSpec::Sweep(sweep_spec()),
        JobSpec::Reversal(sweep_spec()),
        JobSpec::MonteCarlo(mc_spec()),
        JobSpec::Steer(steer_spec()),
    ];
    for spec in &specs {
        let d = tempfile::tempdir().unwrap();
        let (one, manifest) = whole(spec, &d.path().join("one"), 5);
        assert!(
            !d.path().join("one").exists(),
            "the parts folder is removed"
        );
        let dirs = shards(spec, d.path(), 3, 5);
        let (merged_spec, merged, merged_manifest) = merge(&dirs).unwrap();
        assert_eq!(&merged_spec, spec);
        assert_eq!(merged_manifest, manifest);
        assert_eq!(csv(&merged), csv(&one), "{}", spec.name());
        // The chunking does not change the output either.
        let (other, _) = whole(spec, &d.path().join("two"), 2);
        assert_eq!(csv(&other), csv(&one), "{}", spec.name());
    }
}

#[derive(Default)]
struct Notes(Mutex<Vec<String>>);

impl Progress for Notes {
    fn note(&self, message: &str) {
        self.0.lock().unwrap().push(message.to_string());
    }
}

#[test]
fn a_run_resumes_from_the_chunks_of_a_share() {
    let spec = JobSpec::Sweep(sweep_spec());
    let d = tempfile::tempdir().unwrap();
    let parts = d.path().join("x.parts");
    let (one, _) = whole(&spec, &d.path().join("fresh"), 7);
    let mut o = RunOptions::whole(&parts);
    o.chunk_size = Some(7);
    o.shard = Shard::parse("shard", "1/2", &|_| None).unwrap();
    run(&spec, &o).unwrap();
    let notes = Notes::default();
    o.shard = Shard::WHOLE;
    o.progress = &notes;
    let Outcome::Done(resumed, _) = run(&spec, &o).unwrap() else {
        panic!("a whole run assembles");
    };
    assert_eq!(csv(&resumed), csv(&one));
    let notes = notes.0.lock().unwrap();
    assert!(notes.iter().any(|n| n.contains("resuming")), "{notes:?}");
}

#[test]
fn other_runs_and_older_formats_are_refused() {
    let spec = JobSpec::Sweep(sweep_spec());
    let d = tempfile::tempdir().unwrap();
    let parts = d.path().join("p");
    let mut o = RunOptions::whole(&parts);
    o.shard = Shard::parse("shard", "0/2", &|_| None).unwrap();
    run(&spec, &o).unwrap();
    // Another robot in the same folder: refused, naming the field.
    let mut other = sweep_spec();
    other.robot.tails.radius_um = 2.3;
    let e = run(&JobSpec::Sweep(other), &o).unwrap_err();
    assert!(e.to_string().contains("'radius_um'"), "{e}");
    // A manifest of an older format (the first one; the one before the
    // periodic_error_um_s column): refused, naming both formats.
    assert_eq!(twotail::run::FORMAT, "twotail-parts/3");
    let m = parts.join("manifest.json");
    let text = std::fs::read_to_string(&m).unwrap();
    for older in ["twotail-parts/1", "twotail-parts/2"] {
        std::fs::write(&m, text.replace(twotail::run::FORMAT, older)).unwrap();
        let e = run(&spec, &o).unwrap_err().to_string();
        assert!(e.contains(&format!("older format {older}")), "{e}");
        assert!(e.contains("this twotail reads twotail-parts/3"), "{e}");
        let e = merge(std::slice::from_ref(&parts)).unwrap_err().to_string();
        assert!(e.contains(&format!("older format {older}")), "{e}");
        assert!(e.contains("twotail-parts/3"), "{e}");
    }
}

#[test]
fn job_specifications_round_trip_through_json() {
    for spec in [
        JobSpec::Sweep(sweep_spec()),
        JobSpec::MonteCarlo(mc_spec()),
        JobSpec::Steer(steer_spec()),
    ] {
        let text = serde_json::to_string(&spec).unwrap();
        assert_eq!(serde_json::from_str::<JobSpec>(&text).unwrap(), spec);
    }
    // Invalid specifications are refused before any work.
    let mut bad = sweep_spec();
    bad.model = Model::TimeDomain(twotail::model::TimeDomain {
        segments: 1,
        ..Default::default()
    });
    let e = JobSpec::Sweep(bad).validate().unwrap_err();
    assert!(e.to_string().contains("segments"), "{e}");
}
