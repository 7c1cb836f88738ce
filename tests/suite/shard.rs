//! Sharded, merged and resumed runs give the bytes of one uninterrupted
//! run: shards run as separate processes, a run killed with SIGKILL
//! midway resumes, and mismatched or incomplete sets are refused.

use crate::common::twotail;

use predicates::prelude::*;
use std::fs;
use std::process::Command as Process;
use std::time::{Duration, Instant};

const GRID: [&str; 4] = ["--ratio", "1:2:41", "--freq", "1:20:96"];

/// A time-domain sweep slow enough to be killed midway (a chunk of 2
/// points at a time, streaming its CSV).
const KILLED_SWEEP: [&str; 12] = [
    "sweep",
    "--model",
    "nonlinear",
    "--segments",
    "8",
    "--ratio",
    "1.3,1.6",
    "--freq",
    "1:10:40",
    "--no-plot",
    "--chunk-size",
    "2",
];

#[test]
fn shards_merge_into_the_bytes_of_one_run() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    twotail(p)
        .args(["sweep", "--out", "one.csv"])
        .args(GRID)
        .assert()
        .success();
    // Five shards of chunks of 500 points, each its own process and folder.
    for k in 0..5 {
        twotail(p)
            .args([
                "sweep",
                "--out",
                "m.csv",
                "--chunk-size",
                "500",
                "--shard",
                &format!("{k}/5"),
                "--parts",
                &format!("p{k}"),
            ])
            .args(GRID)
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("shard {k}/5")));
    }
    assert!(!p.join("m.csv").exists(), "a shard writes no output");
    twotail(p)
        .args([
            "merge", "--parts", "p0", "p1", "p2", "p3", "p4", "--out", "m.csv",
        ])
        .assert()
        .success();
    assert_eq!(
        fs::read(p.join("one.csv")).unwrap(),
        fs::read(p.join("m.csv")).unwrap()
    );
    assert_eq!(
        fs::read(p.join("one.svg")).unwrap(),
        fs::read(p.join("m.svg")).unwrap()
    );
    // The same with a shared parts folder and reversal searches.
    twotail(p)
        .args(["reversal", "--out", "r1.csv"])
        .args(GRID)
        .assert()
        .success();
    for k in 0..3 {
        twotail(p)
            .args([
                "reversal",
                "--out",
                "r.csv",
                "--chunk-size",
                "5",
                "--shard",
                &format!("{k}/3"),
                "--parts",
                "shared",
            ])
            .args(GRID)
            .assert()
            .success();
    }
    twotail(p)
        .args(["merge", "--parts", "shared", "--out", "r.csv"])
        .assert()
        .success();
    assert_eq!(
        fs::read(p.join("r1.csv")).unwrap(),
        fs::read(p.join("r.csv")).unwrap()
    );
}

#[test]
fn slurm_job_arrays_pick_their_shard() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for id in 10..12 {
        twotail(p)
            .args([
                "sweep",
                "--out",
                "s.csv",
                "--chunk-size",
                "1000",
                "--shard",
                "slurm",
                "--parts",
                "parts",
            ])
            .args(GRID)
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_MIN", "10")
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("shard {}/2", id - 10)));
    }
    twotail(p)
        .args(["merge", "--parts", "parts", "--out", "s.csv", "--no-plot"])
        .assert()
        .success();
    twotail(p)
        .args(["sweep", "--out", "one.csv", "--no-plot"])
        .args(GRID)
        .assert()
        .success();
    assert_eq!(
        fs::read(p.join("one.csv")).unwrap(),
        fs::read(p.join("s.csv")).unwrap()
    );
    twotail(p)
        .args(["sweep", "--shard", "slurm"])
        .args(GRID)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("SLURM_ARRAY_TASK_ID"));
}

#[test]
fn mismatched_or_incomplete_sets_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let shard = |k: usize, parts: &str, grid: &[&str]| {
        twotail(p)
            .args([
                "sweep",
                "--out",
                "x.csv",
                "--chunk-size",
                "1000",
                "--shard",
                &format!("{k}/2"),
                "--parts",
                parts,
            ])
            .args(grid)
            .assert()
            .success();
    };
    shard(0, "a", &GRID);
    twotail(p)
        .args(["merge", "--parts", "a", "--out", "x.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("incomplete"));
    shard(1, "b", &["--ratio", "1:2:41", "--freq", "1:20:95"]);
    twotail(p)
        .args(["merge", "--parts", "a", "b", "--out", "x.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("another run"));
    // A different config into a folder of another run is refused too.
    fs::write(p.join("r.json"), r#"{"tails": {"radius_um": 2.0}}"#).unwrap();
    twotail(p)
        .args([
            "sweep",
            "--out",
            "x.csv",
            "--chunk-size",
            "1000",
            "--shard",
            "1/2",
            "--parts",
            "a",
            "--config",
            "r.json",
        ])
        .args(GRID)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("robot"));
    assert!(!p.join("x.csv").exists() && !p.join("x.svg").exists());
    for bad in ["2/2", "1/0", "x", "-1/3"] {
        twotail(p)
            .args(["sweep", "--shard", bad])
            .args(GRID)
            .assert()
            .code(2);
    }
}

/// Kills a time-domain sweep with SIGKILL once some chunks are done, runs
/// the same command again, and checks that it resumed and that the output
/// is that of an uninterrupted run.
#[test]
fn a_killed_sweep_resumes_to_the_same_bytes() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let args = KILLED_SWEEP;
    let mut child = spawn_quiet(p, &args, &["--out", "k.csv"]);
    let parts = p.join("k.csv.parts");
    let chunks = || count_files(&parts, |name| name.starts_with("chunk"));
    let t = Instant::now();
    while chunks() < 3 && t.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL on unix
    child.wait().unwrap();
    let done = chunks();
    assert!((3..40).contains(&done), "{done} chunks when killed");
    assert!(
        !p.join("k.csv").exists(),
        "no output before the run is complete"
    );
    twotail(p)
        .args(args)
        .args(["--out", "k.csv"])
        .assert()
        .success()
        .stderr(predicate::str::contains("resuming"));
    assert!(
        !parts.exists(),
        "the parts folder is removed once the output is written"
    );
    twotail(p)
        .args(args)
        .args(["--out", "fresh.csv"])
        .assert()
        .success();
    assert_eq!(
        fs::read(p.join("k.csv")).unwrap(),
        fs::read(p.join("fresh.csv")).unwrap()
    );
}

#[test]
fn monte_carlo_shards_merge_into_the_files_of_one_run() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let mc = [
        "uncertainty",
        "--vary",
        "ratio=1.48:0.08",
        "--vary",
        "radius_um=2.2:0.1:uniform",
        "--samples",
        "300",
        "--speed-at",
        "3",
    ];
    twotail(p)
        .args(mc)
        .args(["--seed", "9"])
        .args(["--out", "one"])
        .assert()
        .success();
    for k in 0..4 {
        twotail(p)
            .args(mc)
            .args([
                "--seed",
                "9",
                "--out",
                "m",
                "--chunk-size",
                "50",
                "--shard",
                &format!("{k}/4"),
            ])
            .args(["--parts", &format!("q{k}")])
            .assert()
            .success();
    }
    assert!(!p.join("m").exists());
    twotail(p)
        .args(["merge", "--parts", "q0", "q1", "q2", "q3", "--out", "m"])
        .assert()
        .success();
    for f in [
        "samples.csv",
        "summary.csv",
        "summary.json",
        "reversal_all.svg",
        "velocity_all_at_3_hz.svg",
    ] {
        assert_eq!(
            fs::read(p.join("one").join(f)).unwrap(),
            fs::read(p.join("m").join(f)).unwrap(),
            "{f}"
        );
    }
    // Another seed is another run.
    twotail(p)
        .args(mc)
        .args([
            "--out",
            "m",
            "--chunk-size",
            "50",
            "--shard",
            "0/4",
            "--parts",
            "q0",
            "--seed",
            "10",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("'seed'"));
}

#[test]
fn steering_search_shards_merge_into_the_files_of_one_search() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let steer = [
        "design",
        "steer",
        "--ratio",
        "1.2:2:5",
        "--short-um",
        "150:300:4",
        "--keep",
        "3",
    ];
    twotail(p)
        .args(steer)
        .args(["--out", "one"])
        .assert()
        .success();
    for k in 0..3 {
        twotail(p)
            .args(steer)
            .args([
                "--out",
                "m",
                "--chunk-size",
                "3",
                "--shard",
                &format!("{k}/3"),
                "--parts",
                "dp",
            ])
            .assert()
            .success();
    }
    twotail(p)
        .args(["merge", "--parts", "dp", "--out", "m"])
        .assert()
        .success();
    for f in [
        "design_steering.csv",
        "design_steering.json",
        "design_steering.svg",
    ] {
        assert_eq!(
            fs::read(p.join("one").join(f)).unwrap(),
            fs::read(p.join("m").join(f)).unwrap(),
            "{f}"
        );
    }
}

/// The reversal refinement of a time-domain sweep with a picture is part of
/// the run: counted in its reported time, and resumable. A run killed with
/// SIGKILL once one ratio row is refined resumes without redoing it, to the
/// bytes of an uninterrupted run.
#[test]
fn a_sweep_killed_while_refining_its_reversals_resumes_to_the_same_bytes() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let args = [
        "sweep",
        "--model",
        "nonlinear",
        "--segments",
        "4",
        "--ratio",
        "1.3,1.6",
        "--freq",
        "2,8",
    ];
    // Uninterrupted; the refinement (two rows of several time-domain runs
    // each) takes most of the run, and the stated time covers it.
    let t = Instant::now();
    let out = crate::common::stdout_of(twotail(p).args(args).args([
        "--out",
        "fresh.csv",
        "--plot",
        "fresh.svg",
    ]));
    let wall = t.elapsed().as_secs_f64();
    let stated: f64 = out
        .split(" in ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no time in {out}"));
    assert!(
        stated <= wall && stated > 0.8 * wall,
        "stated {stated} s of {wall} s: {out}"
    );
    assert!(out.contains("2 of 2 ratios reverse"), "{out}");
    // Killed after the first row's refinement, on one thread.
    let extra = ["--threads", "1", "--out", "k.csv", "--plot", "k.svg"];
    let mut child = spawn_quiet(p, &args, &extra);
    let stage = p.join("k.csv.parts/reversals");
    let refined = || count_files(&stage, |name| name.ends_with(".part"));
    let t = Instant::now();
    while refined() < 1 && t.elapsed() < Duration::from_secs(60) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before killed"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL on unix
    child.wait().unwrap();
    assert_eq!(refined(), 1, "one of the two rows refined when killed");
    assert!(!p.join("k.svg").exists() && !p.join("k.csv").exists());
    twotail(p)
        .args(args)
        .args(["--out", "k.csv", "--plot", "k.svg"])
        .assert()
        .success()
        .stderr(predicate::str::contains(
            "reversals: 1 of 2 chunks already done",
        ));
    assert!(
        !p.join("k.csv.parts").exists(),
        "the parts folder is removed"
    );
    for (a, b) in [("k.csv", "fresh.csv"), ("k.svg", "fresh.svg")] {
        assert_eq!(
            fs::read(p.join(a)).unwrap(),
            fs::read(p.join(b)).unwrap(),
            "{a}"
        );
    }
}

/// `twotail args extra` started in `dir` with its output thrown away.
fn spawn_quiet(dir: &std::path::Path, args: &[&str], extra: &[&str]) -> std::process::Child {
    Process::new(assert_cmd::cargo::cargo_bin!("twotail"))
        .args(args)
        .args(extra)
        .current_dir(dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

/// The files in `dir` whose names pass `keep` (0 if `dir` is missing).
fn count_files(dir: &std::path::Path, keep: impl Fn(&str) -> bool) -> usize {
    fs::read_dir(dir).map_or(0, |r| {
        r.filter(|e| keep(&e.as_ref().unwrap().file_name().to_string_lossy()))
            .count()
    })
}

#[test]
fn a_torn_or_deleted_manifest_is_named_by_merge_and_written_anew_with_a_note() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let shard = |k: usize| {
        let mut cmd = twotail(p);
        cmd.args(["sweep", "--out", "m.csv", "--chunk-size", "500"])
            .args(["--shard", &format!("{k}/2"), "--parts", &format!("p{k}")])
            .args(GRID);
        cmd
    };
    for k in 0..2 {
        shard(k).assert().success();
    }
    let torn = p.join("p1/manifest.json");
    let text = fs::read(&torn).unwrap();
    fs::write(&torn, &text[..text.len() / 3]).unwrap();
    let merge = ["merge", "--parts", "p0", "p1", "--out", "m.csv"];
    twotail(p).args(merge).assert().code(2).stderr(
        predicate::str::contains("p1/manifest.json: is torn or truncated, not JSON")
            .and(predicate::str::contains("running the same command")),
    );
    shard(1).assert().success().stderr(
        predicate::str::contains("p1: its manifest.json was torn (not JSON); wrote it anew")
            .and(predicate::str::contains("chunks already done")),
    );
    assert_eq!(
        fs::read(&torn).unwrap(),
        text,
        "the manifest is not the run's"
    );
    fs::remove_file(p.join("p0/manifest.json")).unwrap();
    shard(0).assert().success().stderr(predicate::str::contains(
        "p0: it held chunks but no manifest.json",
    ));
    twotail(p).args(merge).assert().success();
    twotail(p)
        .args(["sweep", "--out", "one.csv"])
        .args(GRID)
        .assert()
        .success();
    assert_eq!(
        fs::read(p.join("one.csv")).unwrap(),
        fs::read(p.join("m.csv")).unwrap()
    );
    twotail(p)
        .args(["merge", "--parts", "gone", "--out", "again.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("gone: no such folder"));
}

#[test]
fn a_killed_runs_temporary_is_removed_by_the_next_run_in_its_folder() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let args = KILLED_SWEEP;
    let temporaries = || count_files(p, |name| name.starts_with(".twotail-p"));
    let chunks = || count_files(&p.join("s.csv.parts"), |name| name.starts_with("chunk"));
    let mut child = spawn_quiet(p, &args, &["--out", "s.csv"]);
    let t = Instant::now();
    while (temporaries() == 0 || chunks() < 3) && t.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL on unix: no cleanup runs
    child.wait().unwrap();
    assert_eq!(
        temporaries(),
        1,
        "the streamed CSV's temporary, left by the kill"
    );
    twotail(p)
        .args(["reversal", "--ratio", "1.5", "--out", "r.csv"])
        .assert()
        .success();
    assert_eq!(temporaries(), 0, "the next run in the folder removes it");
}
