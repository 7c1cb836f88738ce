//! Whole, sharded, resumed and merged studies through the library's run
//! layer, in-process (tests/shard.rs does the same through processes).

use std::path::Path;
use std::sync::Mutex;
use twotail::plot::PictureFormat;
use twotail::run::monte_carlo::MonteCarloSpec;
use twotail::run::steer::SteerSpec;
use twotail::run::sweep::{SweepOutput, SweepSpec};
use twotail::run::{JobSpec, MergeOptions, Outcome, Output, RunOptions, Shard, merge, run};
use twotail::study::produced_by::ProducedBy;
use twotail::sweep::{Grid, reversals_from_sweep};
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
        picture_size: Default::default(),
        labels: ProducedBy::default(),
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
        picture_size: Default::default(),
        labels: ProducedBy::default(),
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
        let (merged_spec, merged, merged_manifest) =
            merge(&dirs, &MergeOptions::default()).unwrap();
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
    assert_eq!(twotail::run::FORMAT, "twotail-parts/4");
    let m = parts.join("manifest.json");
    let text = std::fs::read_to_string(&m).unwrap();
    for older in ["twotail-parts/1", "twotail-parts/2", "twotail-parts/3"] {
        std::fs::write(&m, text.replace(twotail::run::FORMAT, older)).unwrap();
        let e = run(&spec, &o).unwrap_err().to_string();
        assert!(e.contains(&format!("older format {older}")), "{e}");
        assert!(e.contains("this twotail reads twotail-parts/4"), "{e}");
        let e = merge(std::slice::from_ref(&parts), &MergeOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("older format {older}")), "{e}");
        assert!(e.contains("twotail-parts/4"), "{e}");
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

/// Everything a run reports: stages, the totals started, units advanced
/// per stage, notes.
#[derive(Default)]
struct Recorder(Mutex<Record>);

#[derive(Default, Debug, Clone)]
struct Record {
    stages: Vec<String>,
    totals: Vec<u64>,
    advanced: Vec<u64>,
    notes: Vec<String>,
}

impl Progress for Recorder {
    fn stage(&self, unit: &str) {
        self.0.lock().unwrap().stages.push(unit.to_string());
    }
    fn start(&self, total: u64) {
        let mut r = self.0.lock().unwrap();
        r.totals.push(total);
        r.advanced.push(0);
    }
    fn advance(&self, n: u64) {
        *self.0.lock().unwrap().advanced.last_mut().unwrap() += n;
    }
    fn note(&self, message: &str) {
        self.0.lock().unwrap().notes.push(message.to_string());
    }
}

impl Recorder {
    fn record(&self) -> Record {
        self.0.lock().unwrap().clone()
    }
}

/// A whole sweep with its reversals refined, on `threads` threads: the
/// output and what the run reported.
fn refined(parts: &Path, chunk: usize, threads: usize, keep: bool) -> (SweepOutput, Record) {
    let rec = Recorder::default();
    let mut o = RunOptions::whole(parts);
    o.chunk_size = Some(chunk);
    o.keep_parts = keep;
    o.refine_reversals = true;
    o.progress = &rec;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    match pool
        .install(|| run(&JobSpec::Sweep(sweep_spec()), &o))
        .unwrap()
    {
        Outcome::Done(Output::Sweep(out), _) => (out, rec.record()),
        _ => panic!("a whole sweep gives a sweep"),
    }
}

/// The refinement chunk files of a parts folder.
fn refinement_chunks(parts: &Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(parts.join("reversals"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "part"))
        .collect();
    files.sort();
    files
}

#[test]
fn a_sweep_refines_its_reversals_as_a_counted_stage_of_the_run() {
    let d = tempfile::tempdir().unwrap();
    let spec = sweep_spec();
    let (out, rec) = refined(&d.path().join("p"), 5, 2, false);
    let rows = out.reversals.clone().expect("refined reversals");
    // The same rows as refining the finished sweep in memory.
    let direct = reversals_from_sweep(&spec.robot, &out.sweep, &spec.model).unwrap();
    assert_eq!(rows, direct);
    let roots: usize = rows.iter().map(|r| r.roots.len()).sum();
    assert!(roots >= 5, "{rows:?}");
    // Two stages: the points, then one unit per refined reversal.
    assert_eq!(rec.stages, vec!["reversals".to_string()]);
    assert_eq!(rec.totals, vec![spec.points() as u64, roots as u64]);
    assert_eq!(rec.advanced, rec.totals);
    assert!(!d.path().join("p").exists(), "the parts folder is removed");
    // Whatever the chunking and the thread count, the same rows.
    for (chunk, threads) in [(1, 1), (40, 2), (1000, 1)] {
        let (other, _) = refined(&d.path().join(format!("c{chunk}")), chunk, threads, false);
        assert_eq!(other.reversals.as_ref(), Some(&rows), "chunk {chunk}");
        assert_eq!(other.csv, out.csv);
    }
    // Without the option, no refinement and no second stage.
    let mut o = RunOptions::whole(d.path().join("q"));
    let plain = Recorder::default();
    o.progress = &plain;
    let Outcome::Done(Output::Sweep(unrefined), _) = run(&JobSpec::Sweep(spec), &o).unwrap() else {
        panic!("a whole sweep gives a sweep");
    };
    assert!(unrefined.reversals.is_none());
    assert!(plain.record().stages.is_empty());
}

#[test]
fn a_run_resumes_a_partial_refinement_to_the_same_rows() {
    let d = tempfile::tempdir().unwrap();
    let parts = d.path().join("p");
    // Sweep chunks of 8 points: a ratio row per refinement chunk.
    let (out, _) = refined(&parts, 8, 2, true);
    let rows = out.reversals.clone().unwrap();
    let chunks = refinement_chunks(&parts);
    let reversing = rows
        .iter()
        .filter(|r| !r.roots.is_empty())
        .collect::<Vec<_>>();
    assert_eq!(chunks.len(), reversing.len());
    // A run killed during the refinement: one row's chunk never written.
    std::fs::remove_file(&chunks[1]).unwrap();
    let (resumed, rec) = refined(&parts, 8, 1, true);
    assert_eq!(resumed.reversals.as_ref(), Some(&rows));
    assert_eq!(resumed.csv, out.csv);
    // Only that row was refined again; nothing of the sweep.
    assert_eq!(rec.totals, vec![0, reversing[1].roots.len() as u64]);
    assert_eq!(rec.advanced, rec.totals);
    let note = format!(
        "resuming from {}: {} of {} chunks already done",
        parts.join("reversals").display(),
        chunks.len() - 1,
        chunks.len()
    );
    assert!(rec.notes.contains(&note), "{:?}", rec.notes);
    // An edited chunk fails its digest, and a forged one (a valid header
    // for edited content) the key check: each is named and computed
    // again, to the same rows.
    let text = std::fs::read_to_string(&chunks[2]).unwrap();
    let ratio = format!("{}", reversing[2].ratio);
    std::fs::write(&chunks[2], text.replacen(&ratio, "1.0", 1)).unwrap();
    crate::common::reframe_chunk(&chunks[3], |c| {
        c.replacen(&format!("{}", reversing[3].ratio), "1.0", 1)
    });
    let (again, rec) = refined(&parts, 8, 1, true);
    assert_eq!(again.reversals.as_ref(), Some(&rows));
    let named = |what: &str, file: &Path| {
        rec.notes.iter().any(|n| {
            n.contains(what) && n.contains(&file.display().to_string()) && n.contains("again")
        })
    };
    assert!(named("BLAKE3", &chunks[2]), "{:?}", rec.notes);
    assert!(named("does not refine", &chunks[3]), "{:?}", rec.notes);
}

#[test]
fn a_merge_refines_the_reversals_of_the_shards_resumably() {
    let d = tempfile::tempdir().unwrap();
    let spec = JobSpec::Sweep(sweep_spec());
    let (one, _) = refined(&d.path().join("one"), 8, 2, false);
    let dirs = shards(&spec, d.path(), 3, 8);
    // Shares compute points only.
    assert!(dirs.iter().all(|p| !p.join("reversals").exists()));
    let rec = Recorder::default();
    let options = MergeOptions {
        refine_reversals: true,
        progress: &rec,
        command: None,
    };
    let merged = |options: &MergeOptions| match merge(&dirs, options).unwrap().1 {
        Output::Sweep(s) => s,
        _ => panic!("a sweep merges into a sweep"),
    };
    let m = merged(&options);
    assert_eq!(m.csv, one.csv);
    assert_eq!(m.reversals, one.reversals);
    let roots: usize = one
        .reversals
        .as_ref()
        .unwrap()
        .iter()
        .map(|r| r.roots.len())
        .sum();
    assert_eq!(rec.record().totals, vec![roots as u64]);
    // The refinement is kept in the first folder: a merge killed midway
    // resumes there.
    let chunks = refinement_chunks(&dirs[0]);
    std::fs::remove_file(&chunks[0]).unwrap();
    let rec = Recorder::default();
    let again = merged(&MergeOptions {
        refine_reversals: true,
        progress: &rec,
        command: None,
    });
    assert_eq!(again.reversals, one.reversals);
    assert!(rec.record().notes.iter().any(|n| n.contains("resuming")));
    // Without the option, no refinement; the stage folder is no parts folder.
    assert!(merged(&MergeOptions::default()).reversals.is_none());
    let e = merge(&[dirs[0].join("reversals")], &MergeOptions::default()).unwrap_err();
    assert!(e.to_string().contains("'reversals' stage"), "{e}");
}

#[test]
fn a_monte_carlo_with_an_empty_group_list_is_refused_as_input() {
    let spec = MonteCarloSpec {
        groups: Some(Vec::new()),
        ..mc_spec()
    };
    let e = spec.plan().unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("groups"),
        "{e}"
    );
    assert!(JobSpec::MonteCarlo(spec).validate().is_err());
}

/// The cells of a CSV the library wrote, column by column (an empty cell
/// as NaN), read independently of the library's reader.
fn csv_cells(bytes: &[u8]) -> Vec<(String, Vec<f64>)> {
    let text = std::str::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, cell) in line.split(',').enumerate() {
            columns[c].push(if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse().unwrap()
            });
        }
    }
    names.into_iter().zip(columns).collect()
}

#[test]
fn typed_columns_are_the_csv_cells_bit_for_bit() {
    let same = |typed: &[(String, Vec<f64>)], csv: &[u8]| {
        let cells = csv_cells(csv);
        assert_eq!(typed.len(), cells.len());
        for ((n, a), (m, b)) in typed.iter().zip(&cells) {
            assert_eq!(n, m);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(a), bits(b), "column {n}");
        }
    };
    let options = twotail::run::ComputeOptions::default();
    // A sweep, and a reversal search with ratios of one, several and no root.
    for job in [
        JobSpec::Sweep(sweep_spec()),
        JobSpec::Reversal(sweep_spec()),
    ] {
        let (output, _) = twotail::run::compute(&job, &options).unwrap();
        same(&output.columns().unwrap(), output.csv().unwrap());
    }
    let (output, manifest) =
        twotail::run::compute(&JobSpec::MonteCarlo(mc_spec()), &options).unwrap();
    let timing = twotail::run::Timing::default();
    let spec = JobSpec::MonteCarlo(mc_spec());
    let done = twotail::run::finished(&spec, &output, &manifest, Path::new("u"), timing).unwrap();
    let samples = done.outputs.columns("samples.csv").unwrap();
    same(samples, done.outputs.get("samples.csv").unwrap());
    let doc = done.outputs.document("summary.json").unwrap();
    let text = done.outputs.text("summary.json").unwrap();
    assert_eq!(
        doc,
        &serde_json::from_str::<serde_json::Value>(text).unwrap()
    );
}

#[test]
fn a_long_run_note_counts_the_share_it_computes() {
    let ratios = Grid::parse("r", "1.2:2:30", 1.0, 100.0).unwrap();
    let freqs = Grid::parse("f", "1:20:20", 0.0, 1e6).unwrap();
    let model = Model::named("nonlinear", None, None, None).unwrap();
    let spec = JobSpec::Sweep(SweepSpec::new(Robot::default(), model, &ratios, &freqs).unwrap());
    let whole = spec.long_run_note(1.0).unwrap();
    assert!(whole.starts_with("600 time-domain points"), "{whole}");
    let half = spec.long_run_note(0.5).unwrap();
    assert!(half.starts_with("300 time-domain points"), "{half}");
    // A sixteenth, 38 points, is short enough to need no note.
    assert_eq!(spec.long_run_note(1.0 / 16.0), None);
}
