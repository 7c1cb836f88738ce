//! Golden outputs: every command of the `twotail` binary, run on small
//! inputs in a temporary directory, must write byte for byte the files
//! stored under `tests/golden/<case>/<file>`, recorded from the code of
//! commit 7749522.
//!
//! What is compared, for each case:
//! - every file the command writes (CSV, SVG, PNG, JSON results and
//!   summaries), whole, byte for byte, and the set of their names;
//! - where standard output is itself a data output (the printed robot and
//!   coils, the reversal table, the fit, design, indentation, uncertainty,
//!   comparison and simulation tables), stdout as the golden file
//!   `stdout.txt`, with the run's timings masked: a number followed by the
//!   unit `s` (`in 0.12 s`), a rate (`305 samples/s`, `9 points/s`) and the
//!   worker count (`on 2 threads`, which is the machine's core count) become
//!   `<time>`, `<rate>` and `<n>`. Nothing else in any output was found to
//!   change between runs (every case was run twice).
//!
//! Not compared, on purpose (they are free to change in a refactor):
//! `*.provenance.json` files and anything inside a `*.parts` folder (the
//! chunk manifests of resumable and sharded runs). Standard error (progress
//! messages) is never compared.
//!
//! The sharded runs (`--shard 0/2` and `1/2`, then `twotail merge`) are
//! compared with the goldens of the one-run cases they split.
//!
//! UPDATE MODE. Only for a deliberate, explained change of the outputs (say
//! in the commit message which outputs change and why), re-record the goldens
//! from the current code with
//!
//! ```sh
//! TWOTAIL_GOLDEN_UPDATE=1 cargo test --release --test golden
//! git diff --stat tests/golden   # review: only the outputs you meant to change
//! ```
//!
//! Each case's folder is then deleted and written afresh, and the merged runs
//! are checked against freshly computed one-run outputs instead.

use assert_cmd::Command;
use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Set to `1` to record the goldens instead of comparing with them.
const UPDATE_VAR: &str = "TWOTAIL_GOLDEN_UPDATE";

/// The golden file of a case that holds its (masked) standard output.
const STDOUT: &str = "stdout.txt";

fn updating() -> bool {
    std::env::var(UPDATE_VAR).is_ok_and(|v| v == "1")
}

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn golden_root() -> PathBuf {
    repo().join("tests/golden")
}

/// Output files by path relative to the case folder, `/`-separated.
type Files = BTreeMap<String, Vec<u8>>;

/// One golden case: commands run in a fresh temporary directory.
struct Case {
    name: &'static str,
    dir: tempfile::TempDir,
    /// Files the test put there itself (inputs), not outputs.
    inputs: BTreeSet<String>,
    /// Recorded standard output, masked.
    stdout: Option<Vec<u8>>,
}

impl Case {
    fn new(name: &'static str) -> Case {
        Case {
            name,
            dir: tempfile::tempdir().expect("a temporary directory"),
            inputs: BTreeSet::new(),
            stdout: None,
        }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Writes an input file `rel` with `text`.
    fn input(&mut self, rel: &str, text: &str) {
        fs::write(self.path().join(rel), text).expect("an input written");
        self.inputs.insert(rel.to_string());
    }

    /// Copies `from` (relative to the repository) to the input file `rel`.
    fn input_from_repo(&mut self, from: &str, rel: &str) {
        fs::copy(repo().join(from), self.path().join(rel)).expect("an input copied");
        self.inputs.insert(rel.to_string());
    }

    /// Creates an (empty) folder for a command to write into.
    fn folder(&self, rel: &str) {
        fs::create_dir_all(self.path().join(rel)).expect("a folder");
    }

    /// Runs `twotail args...` in the case folder; it must succeed. Returns
    /// its standard output.
    fn run(&self, args: &[&str]) -> Vec<u8> {
        let output = Command::cargo_bin("twotail")
            .expect("the twotail binary")
            .current_dir(self.path())
            .args(args)
            .output()
            .expect("twotail runs");
        assert!(
            output.status.success(),
            "case {}: `twotail {}` failed ({}):\nstdout:\n{}\nstderr:\n{}",
            self.name,
            args.join(" "),
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        output.stdout
    }

    /// Runs `twotail args...` and records its stdout (timings masked) as the
    /// golden file `stdout.txt`, after that of earlier recorded runs.
    fn run_recording_stdout(&mut self, args: &[&str]) {
        let out = self.run(args);
        let text = String::from_utf8(out).unwrap_or_else(|e| {
            panic!(
                "case {}: stdout of `{}` is not UTF-8: {e}",
                self.name,
                args.join(" ")
            )
        });
        let masked = mask_timings(&text);
        self.stdout
            .get_or_insert_with(Vec::new)
            .extend_from_slice(masked.as_bytes());
    }

    /// The outputs: every file below the case folder but the inputs,
    /// `*.provenance.json` files and the contents of `*.parts` folders; and
    /// the recorded stdout.
    fn outputs(&self) -> Files {
        let mut files = Files::new();
        collect(self.path(), "", &mut files);
        for input in &self.inputs {
            files.remove(input);
        }
        if let Some(out) = &self.stdout {
            assert!(!files.contains_key(STDOUT), "an output named {STDOUT}");
            files.insert(STDOUT.to_string(), out.clone());
        }
        assert!(
            !files.is_empty(),
            "case {}: the commands wrote nothing",
            self.name
        );
        files
    }

    /// Records (update mode) or compares the outputs with the goldens of
    /// this case.
    fn check(self) {
        let files = self.outputs();
        let dir = golden_root().join(self.name);
        if updating() {
            if dir.exists() {
                fs::remove_dir_all(&dir).expect("the old goldens removed");
            }
            for (rel, bytes) in &files {
                let path = dir.join(rel);
                fs::create_dir_all(path.parent().unwrap()).expect("a golden folder");
                fs::write(&path, bytes).expect("a golden written");
            }
            eprintln!(
                "{UPDATE_VAR}=1: recorded {} files in {}",
                files.len(),
                dir.display()
            );
        } else {
            compare(self.name, self.name, &read_golden(self.name), &files);
        }
    }

    /// For a sharded and merged run: compares its outputs with the goldens
    /// of the one-run case `golden` (its stdout aside). In update mode,
    /// compares them with the outputs of `one_run` computed afresh instead.
    fn check_merged(self, golden: &str, one_run: fn() -> Case) {
        let files = self.outputs();
        let (what, mut want) = if updating() {
            ("a fresh one-run", one_run().outputs())
        } else {
            (golden, read_golden(golden))
        };
        want.remove(STDOUT);
        compare(self.name, what, &want, &files);
    }
}

/// Adds the files below `dir` to `files`, named `prefix` + their relative
/// path, skipping provenance records and `*.parts` folders.
fn collect(dir: &Path, prefix: &str, files: &mut Files) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .expect("a readable folder")
        .map(|e| e.expect("a folder entry"))
        .collect();
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let name = entry.file_name().into_string().expect("a UTF-8 file name");
        let rel = format!("{prefix}{name}");
        let kind = entry.file_type().expect("a file type");
        if kind.is_dir() {
            if !name.ends_with(".parts") {
                collect(&entry.path(), &format!("{rel}/"), files);
            }
        } else if !name.ends_with(".provenance.json") {
            files.insert(rel, fs::read(entry.path()).expect("an output read"));
        }
    }
}

/// The golden files of `case`.
fn read_golden(case: &str) -> Files {
    let dir = golden_root().join(case);
    assert!(
        dir.is_dir(),
        "no goldens for case {case} in {}: record them with {UPDATE_VAR}=1 \
         (only for a deliberate, explained change)",
        dir.display()
    );
    let mut files = Files::new();
    collect(&dir, "", &mut files);
    files
}

/// Compares the outputs `got` of case `case` with `want` (the goldens of
/// `what`), file by file; panics naming every missing, extra or differing
/// file with its first difference.
fn compare(case: &str, what: &str, want: &Files, got: &Files) {
    let mut problems = Vec::new();
    for name in want.keys().filter(|k| !got.contains_key(*k)) {
        problems.push(format!("{name}: golden file not written by the command"));
    }
    for name in got.keys().filter(|k| !want.contains_key(*k)) {
        problems.push(format!("{name}: written by the command, no golden file"));
    }
    for (name, w) in want {
        match got.get(name) {
            Some(g) if g != w => problems.push(format!("{name}: {}", first_difference(w, g))),
            _ => {}
        }
    }
    assert!(
        problems.is_empty(),
        "case {case}: outputs differ from the goldens of {what} \
         (tests/golden/{what}/):\n  {}\n\
         If the change is deliberate, re-record with {UPDATE_VAR}=1 and explain it.",
        problems.join("\n  ")
    );
}

/// Where `got` first departs from `want`: the line (text) and byte offset.
fn first_difference(want: &[u8], got: &[u8]) -> String {
    let offset = want
        .iter()
        .zip(got)
        .position(|(a, b)| a != b)
        .unwrap_or(want.len().min(got.len()));
    let sizes = format!("{} bytes golden, {} written", want.len(), got.len());
    match (std::str::from_utf8(want), std::str::from_utf8(got)) {
        (Ok(w), Ok(g)) => {
            let line = want[..offset].iter().filter(|&&b| b == b'\n').count();
            let show = |text: &str| {
                let l = text.lines().nth(line).unwrap_or("<end of file>");
                if l.chars().count() > 300 {
                    format!("{}...", l.chars().take(300).collect::<String>())
                } else {
                    l.to_string()
                }
            };
            format!(
                "first difference at line {} (byte offset {offset}; {sizes})\n    golden:  {}\n    written: {}",
                line + 1,
                show(w),
                show(g)
            )
        }
        _ => format!("binary files differ from byte offset {offset} ({sizes})"),
    }
}

/// Masks what changes from run to run in a command's stdout: a number
/// followed by the unit `s` (`in 0.12 s`, `0.05 s`), a rate (`305 samples/s`,
/// `9 points/s`) and the worker count (`on 2 threads`).
fn mask_timings(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let (body, end) = match line.strip_suffix('\n') {
            Some(body) => (body, "\n"),
            None => (line, ""),
        };
        let mut words: Vec<String> = body.split(' ').map(String::from).collect();
        for i in 0..words.len() {
            let next = words
                .get(i + 1)
                .map(|w| w.trim_end_matches([',', ';', ')']));
            let mask = match next {
                Some("s") => "<time>",
                Some("points/s" | "samples/s") => "<rate>",
                Some(w) if w.starts_with("threads") && i > 0 && words[i - 1] == "on" => "<n>",
                _ => continue,
            };
            let word = &words[i];
            let number = word.trim_start_matches('(');
            if number.parse::<f64>().is_ok() {
                let opened = &word[..word.len() - number.len()];
                words[i] = format!("{opened}{mask}");
            }
        }
        out.push_str(&words.join(" "));
        out.push_str(end);
    }
    out
}

#[test]
fn timings_are_masked() {
    assert_eq!(
        mask_timings(
            "40 points (2 ratios x 20 frequencies) in 0.003 s, 12122 points/s on 2 threads\n\
             80 samples in 0.3 s (305 samples/s on 2 threads); wrote u\n\
             20 candidate robots, searched in 0.01 s (steady model)\n\
             542 steps, 0.05 s\nwrote fit.json in 0.8 s\n  0.000      1.000  2\n"
        ),
        "40 points (2 ratios x 20 frequencies) in <time> s, <rate> points/s on <n> threads\n\
         80 samples in <time> s (<rate> samples/s on <n> threads); wrote u\n\
         20 candidate robots, searched in <time> s (steady model)\n\
         542 steps, <time> s\nwrote fit.json in <time> s\n  0.000      1.000  2\n"
    );
}

// ----------------------------------------------------------------- sweep

/// The steady sweep: 2 ratios x 20 frequencies, the default SVG picture.
const SWEEP_STEADY: [&str; 7] = [
    "sweep", "--ratio", "1.2,1.6", "--freq", "1:20:20", "--out", "map.csv",
];

/// Euler-Bernoulli tails, 3 x 9 points, a PNG picture.
const SWEEP_PNG: [&str; 11] = [
    "sweep",
    "--beam",
    "euler-bernoulli",
    "--ratio",
    "1.1:1.9:3",
    "--freq",
    "2:18:9",
    "--out",
    "eb.csv",
    "--plot",
    "eb.png",
];

fn sweep_steady() -> Case {
    let case = Case::new("sweep_steady");
    case.run(&SWEEP_STEADY);
    case
}

fn sweep_png() -> Case {
    let case = Case::new("sweep_png_euler_bernoulli");
    case.run(&SWEEP_PNG);
    case
}

#[test]
fn sweep() {
    sweep_steady().check();
    sweep_png().check();
    // The time-domain model on two points, 4 segments a tail.
    let case = Case::new("sweep_nonlinear");
    case.run(&[
        "sweep",
        "--model",
        "nonlinear",
        "--segments",
        "4",
        "--ratio",
        "1.5",
        "--freq",
        "2,8",
        "--out",
        "nl.csv",
    ]);
    case.check();
}

// -------------------------------------------------------------- reversal

const REVERSAL: [&str; 5] = [
    "reversal",
    "--ratio",
    "1,1.25,1.5,1.75,2",
    "--freq",
    "1:20:20",
];

fn reversal_csv() -> Case {
    let case = Case::new("reversal_csv");
    case.run(&[&REVERSAL[..], &["--out", "rev.csv"]].concat());
    case
}

#[test]
fn reversal() {
    let mut case = Case::new("reversal_table");
    case.run_recording_stdout(&REVERSAL);
    case.check();
    reversal_csv().check();
}

// ------------------------------------------------------- params and coils

/// The drive-signal flags of `coils`, `field` and `field-map`, away from their defaults.
const SIGNAL: [&str; 10] = [
    "--omega-z-rad",
    "0.3",
    "--freq",
    "2",
    "--time-s",
    "0.1",
    "--imax-a",
    "2",
    "--swing-rad",
    "0.5",
];

#[test]
fn params_and_coils() {
    let mut case = Case::new("params");
    case.run_recording_stdout(&["params"]);
    case.check();

    let mut case = Case::new("coils");
    case.run_recording_stdout(&["coils"]);
    case.run_recording_stdout(&[&["coils"][..], &SIGNAL].concat());
    case.check();

    // The compact air-core layout: the coils file of the layout that was
    // the default, byte for byte.
    let mut case = Case::new("coils_compact");
    case.run_recording_stdout(&["coils", "--layout", "air-core-compact"]);
    case.run_recording_stdout(&[&["coils", "--layout", "air-core-compact"][..], &SIGNAL].concat());
    case.check();
}

// ------------------------------------------------------ field, field-map

/// A single circular loop of radius 5 mm at the origin, 1 A.
const LOOP_COILS: &str = r#"{ "core_gain": 1.0, "coils": [ { "name": "loop",
  "center_mm": [0.0, 0.0, 0.0], "axis": [0.0, 0.0, 1.0],
  "inner_radius_mm": 5.0, "outer_radius_mm": 5.0, "length_mm": 0.0,
  "layers": 1, "turns_per_layer": 1, "current_a": 1.0 } ] }
"#;

const POINTS: &str = "x_mm,y_mm,z_mm\n0,0,0\n1,2,3\n-5,0.5,10\n30,0,0\n";

#[test]
fn field_and_field_map() {
    let mut case = Case::new("field");
    case.input("points.csv", POINTS);
    case.input("loop.json", LOOP_COILS);
    case.run(&["field", "--points", "points.csv", "--out", "field.csv"]);
    let field_signal = [
        "field",
        "--points",
        "points.csv",
        "--out",
        "field_signal.csv",
    ];
    case.run(&[&field_signal[..], &SIGNAL].concat());
    case.run(&[
        "field",
        "--coils",
        "loop.json",
        "--points",
        "points.csv",
        "--out",
        "field_loop.csv",
    ]);
    case.run(&[
        "field",
        "--points",
        "points.csv",
        "--out",
        "field_pack.csv",
        "--winding",
        "pack",
        "--tolerance",
        "1e-8",
    ]);
    case.check();

    // The compact air-core layout: the field columns of the layout that
    // was the default, byte for byte (the gradient is now the closed form).
    let mut case = Case::new("field_compact");
    case.input("points.csv", POINTS);
    case.run(&[
        "field",
        "--points",
        "points.csv",
        "--out",
        "field.csv",
        "--layout",
        "air-core-compact",
        "--winding",
        "turns",
    ]);
    case.check();

    let case = Case::new("field_map");
    case.run(&[
        "field-map",
        "--resolution",
        "12",
        "--out",
        "map.svg",
        "--period-plot",
        "period.svg",
    ]);
    case.run(&[
        "field-map",
        "--plane",
        "xz",
        "--extent-mm",
        "30",
        "--resolution",
        "8",
        "--time-s",
        "0.2",
        "--out",
        "map_xz.svg",
    ]);
    case.run(&[
        "field-map",
        "--resolution",
        "12",
        "--winding",
        "pack",
        "--out",
        "map_pack.svg",
    ]);
    case.check();

    // The compact air-core layout: the pictures of the layout that was the
    // default, byte for byte.
    let case = Case::new("field_map_compact");
    case.run(&[
        "field-map",
        "--layout",
        "air-core-compact",
        "--resolution",
        "12",
        "--out",
        "map.svg",
        "--period-plot",
        "period.svg",
    ]);
    case.run(&[
        "field-map",
        "--layout",
        "air-core-compact",
        "--plane",
        "xz",
        "--extent-mm",
        "30",
        "--resolution",
        "8",
        "--time-s",
        "0.2",
        "--out",
        "map_xz.svg",
    ]);
    case.check();
}

// -------------------------------------------------------------- simulate

#[test]
fn simulate() {
    // A fixed number of periods, every output.
    let mut case = Case::new("simulate_freq");
    case.run_recording_stdout(&[
        "simulate",
        "--freq",
        "2",
        "--segments",
        "6",
        "--periods",
        "2",
        "--out",
        "trajectory.csv",
        "--shapes",
        "shapes.csv",
        "--summary",
        "summary.json",
        "--plot",
        "strobe.svg",
    ]);
    case.check();

    // Run to convergence, in the four coils' field: the exact field of the
    // winding pack, and the expansion of the compact layout's turns.
    let mut case = Case::new("simulate_coils_converged");
    case.run_recording_stdout(&[
        "simulate",
        "--freq",
        "4",
        "--segments",
        "6",
        "--drive",
        "coils",
        "--winding",
        "pack",
        "--summary",
        "summary.json",
    ]);
    case.check();
    let mut case = Case::new("simulate_coils_taylor");
    case.run_recording_stdout(&[
        "simulate",
        "--freq",
        "4",
        "--segments",
        "6",
        "--drive",
        "coils-taylor",
        "--layout",
        "air-core-compact",
        "--summary",
        "summary.json",
    ]);
    case.check();

    // A drive schedule: forward at 2 Hz, then back at 10 Hz, turned.
    let mut case = Case::new("simulate_schedule");
    case.input(
        "schedule.csv",
        "duration_s,frequency_hz,omega_z_rad\n0.5,2,0\n0.25,10,0.3\n",
    );
    case.run_recording_stdout(&[
        "simulate",
        "--schedule",
        "schedule.csv",
        "--segments",
        "6",
        "--out",
        "trajectory.csv",
        "--summary",
        "summary.json",
    ]);
    case.check();
}

// ---------------------------------------------------------------- indent

#[test]
fn indent() {
    let mut case = Case::new("indent");
    let curves = ["synthetic_01.csv", "synthetic_02.csv", "synthetic_03.csv"];
    for c in curves {
        case.input_from_repo(&format!("data/indentation/{c}"), c);
    }
    case.folder("plots");
    let mut args = vec!["indent", "--curve"];
    args.extend(curves);
    args.extend([
        "--out",
        "indent.csv",
        "--robot-out",
        "robot.json",
        "--plot",
        "plots",
    ]);
    case.run_recording_stdout(&args);
    // Another tip and fit, on one curve.
    case.run_recording_stdout(&[
        "indent",
        "--curve",
        "synthetic_01.csv",
        "--tip",
        "berkovich",
        "--fit-fraction",
        "0.6",
        "--out",
        "indent_berkovich.csv",
    ]);
    case.check();
}

// ------------------------------------------------------------------- fit

#[test]
fn fit() {
    // The shipped Figure 6 reversals, two geometry hypotheses side by side.
    let mut case = Case::new("fit_figure6");
    case.run_recording_stdout(&[
        "fit",
        "--geometry",
        "fixed-short,fixed-long",
        "--no-loo",
        "--out",
        "fit.json",
    ]);
    case.check();

    // The Figure 5 speeds, two parameters, with leave-one-out.
    let mut case = Case::new("fit_speeds");
    case.input_from_repo("data/robots/figure5.json", "figure5.json");
    case.input_from_repo("data/experiments/figure5_speeds.csv", "speeds.csv");
    case.run_recording_stdout(&[
        "fit",
        "--config",
        "figure5.json",
        "--speeds",
        "speeds.csv",
        "--fit",
        "radius_um,magnetic_moment_a_m2",
        "--out",
        "fit.json",
    ]);
    case.check();
}

// ----------------------------------------------------------- uncertainty

const UNCERTAINTY_VARY: [&str; 15] = [
    "uncertainty",
    "--vary",
    "ratio=1.48:0.08",
    "--vary",
    "radius_um=2.2:0.1:uniform",
    "--samples",
    "20",
    "--seed",
    "7",
    "--speed-at",
    "2,6",
    "--bins",
    "8",
    "--out",
    "unc",
];

fn uncertainty_vary() -> Case {
    let mut case = Case::new("uncertainty_vary");
    case.run_recording_stdout(&UNCERTAINTY_VARY);
    case
}

#[test]
fn uncertainty() {
    // The paper's groups and spreads (the default), 20 samples a group.
    let mut case = Case::new("uncertainty_paper");
    case.run_recording_stdout(&["uncertainty", "--samples", "20", "--out", "unc"]);
    case.check();
    uncertainty_vary().check();
}

// ---------------------------------------------------------------- design

const STEER: [&str; 10] = [
    "design",
    "steer",
    "--ratio",
    "1.2:2:5",
    "--short-um",
    "150:300:4",
    "--keep",
    "3",
    "--out",
    "design",
];

fn design_steer() -> Case {
    let mut case = Case::new("design_steer");
    case.run_recording_stdout(&STEER);
    case
}

#[test]
fn design() {
    let mut case = Case::new("design_reversal");
    case.run_recording_stdout(&["design", "reversal", "--target-hz", "5", "--out", "design"]);
    case.check();
    design_steer().check();
}

// --------------------------------------------------------------- compare

#[test]
fn compare_models() {
    let mut case = Case::new("compare");
    case.run_recording_stdout(&[
        "compare",
        "--models",
        "steady",
        "--geometry",
        "fixed-short,fixed-long",
        "--out",
        "cmp",
    ]);
    case.check();
}

// ------------------------------------------------------------ resistance

#[test]
fn resistance() {
    let mut case = Case::new("resistance");
    case.run_recording_stdout(&["resistance"]);
    case.run_recording_stdout(&["resistance", "--hydro", "rft", "--wall-distance-um", "30"]);
    case.run_recording_stdout(&["resistance", "--hydro", "nonlocal", "--segments", "16"]);
    case.run_recording_stdout(&[
        "resistance",
        "--body",
        "spheroid",
        "--hydro",
        "nonlocal",
        "--wall-distance-um",
        "30",
    ]);
    case.check();
}

// ------------------------------------------------------------- hydro-map

#[test]
fn hydro_map() {
    // Three ratios, five frequencies: both maps' reversals and the
    // difference picture.
    let mut case = Case::new("hydro_map");
    case.run_recording_stdout(&[
        "hydro-map",
        "--ratio",
        "1.25,1.5,2",
        "--freq",
        "2:6:5",
        "--out",
        "hm",
    ]);
    case.check();
}

// ---------------------------------------------------------- discriminate

#[test]
fn discriminate_quick() {
    // The named quick subset: two sets, one geometry, unbounded fluid, with
    // leave-one-out; every output and the printed verdicts.
    let mut case = Case::new("discriminate_quick");
    case.run_recording_stdout(&[
        "discriminate",
        "--sets",
        "quick",
        "--geometry",
        "fixed-long",
        "--fluid",
        "unbounded",
        "--out",
        "d",
    ]);
    case.check();
}

// ----------------------------------------------------------------- merge

#[test]
fn merge_sweeps() {
    // Two shards, a parts folder each, merged with the default SVG picture.
    let case = Case::new("merge_sweep_steady");
    for (k, parts) in [(0, "a.parts"), (1, "b.parts")] {
        let shard = format!("{k}/2");
        case.run(
            &[
                &SWEEP_STEADY[..],
                &["--chunk-size", "10", "--shard", &shard, "--parts", parts],
            ]
            .concat(),
        );
    }
    assert!(
        !case.path().join("map.csv").exists(),
        "a shard wrote output"
    );
    case.run(&["merge", "--parts", "a.parts", "b.parts", "--out", "map.csv"]);
    case.check_merged("sweep_steady", sweep_steady);

    // Two shards sharing one parts folder, merged with a PNG picture.
    let case = Case::new("merge_sweep_png");
    for k in 0..2 {
        let shard = format!("{k}/2");
        case.run(
            &[
                &SWEEP_PNG[..],
                &[
                    "--chunk-size",
                    "7",
                    "--shard",
                    &shard,
                    "--parts",
                    "shared.parts",
                ],
            ]
            .concat(),
        );
    }
    case.run(&[
        "merge",
        "--parts",
        "shared.parts",
        "--out",
        "eb.csv",
        "--plot",
        "eb.png",
    ]);
    case.check_merged("sweep_png_euler_bernoulli", sweep_png);
}

#[test]
fn merge_reversal_uncertainty_steer() {
    let case = Case::new("merge_reversal");
    for (k, parts) in [(0, "a.parts"), (1, "b.parts")] {
        let shard = format!("{k}/2");
        case.run(
            &[
                &REVERSAL[..],
                &[
                    "--out",
                    "rev.csv",
                    "--chunk-size",
                    "2",
                    "--shard",
                    &shard,
                    "--parts",
                    parts,
                ],
            ]
            .concat(),
        );
    }
    case.run(&["merge", "--parts", "a.parts", "b.parts", "--out", "rev.csv"]);
    case.check_merged("reversal_csv", reversal_csv);

    let case = Case::new("merge_uncertainty");
    for (k, parts) in [(0, "a.parts"), (1, "b.parts")] {
        let shard = format!("{k}/2");
        case.run(
            &[
                &UNCERTAINTY_VARY[..],
                &["--chunk-size", "6", "--shard", &shard, "--parts", parts],
            ]
            .concat(),
        );
    }
    case.run(&["merge", "--parts", "a.parts", "b.parts", "--out", "unc"]);
    case.check_merged("uncertainty_vary", uncertainty_vary);

    let case = Case::new("merge_design_steer");
    for (k, parts) in [(0, "a.parts"), (1, "b.parts")] {
        let shard = format!("{k}/2");
        case.run(
            &[
                &STEER[..],
                &["--chunk-size", "3", "--shard", &shard, "--parts", parts],
            ]
            .concat(),
        );
    }
    case.run(&["merge", "--parts", "a.parts", "b.parts", "--out", "design"]);
    case.check_merged("design_steer", design_steer);
}
