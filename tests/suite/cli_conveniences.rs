//! End-to-end tests of the command line's conveniences: shipped robots by
//! name, shell completions, the help texts, the parts folder's name and
//! `indent --plot`.

use crate::common::{listing, names, rejected, robots_dir, stdout_of, tempdir, twotail};

use predicates::prelude::*;
use std::fs;
use std::path::PathBuf;
use twotail::Robot;

/// A reversal search small enough to run often.
const REVERSAL: [&str; 5] = ["reversal", "--ratio", "1.5", "--freq", "1:20:20"];

fn curve() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/indentation/synthetic_01.csv")
}

// ------------------------------------------------------ robots by name

#[test]
fn a_shipped_robot_is_taken_by_name_from_any_directory() {
    let dir = tempdir();
    let file = robots_dir().join("figure5.json");
    let by_file = stdout_of(
        twotail(dir.path())
            .args(REVERSAL)
            .arg("--config")
            .arg(&file),
    );
    let by_name = stdout_of(
        twotail(dir.path())
            .args(REVERSAL)
            .args(["--config", "figure5"]),
    );
    assert_eq!(by_name, by_file);
    let default = stdout_of(twotail(dir.path()).args(REVERSAL));
    assert_ne!(by_name, default, "figure5 is not the default robot");
    assert!(listing(dir.path()).is_empty(), "{:?}", listing(dir.path()));

    // The outputs record where the robot came from.
    twotail(dir.path())
        .args([
            "design",
            "reversal",
            "--target-hz",
            "3",
            "--config",
            "figure5",
        ])
        .args(["--out", "d"])
        .assert()
        .success();
    let json = fs::read_to_string(dir.path().join("d/design_reversal.json")).unwrap();
    assert!(json.contains("\"figure5 (shipped)\""), "{json}");
}

#[test]
fn an_existing_file_of_a_shipped_robots_name_wins() {
    let dir = tempdir();
    let json = stdout_of(twotail(dir.path()).arg("params"));
    fs::write(dir.path().join("figure5"), &json).unwrap();
    let with_file = stdout_of(
        twotail(dir.path())
            .args(REVERSAL)
            .args(["--config", "figure5"]),
    );
    let default = stdout_of(twotail(dir.path()).args(REVERSAL));
    assert_eq!(
        with_file, default,
        "the file figure5 (the default robot) is read"
    );
    // A folder of that name is not a robot file: the shipped robot is taken.
    let other = tempdir();
    fs::create_dir(other.path().join("figure5")).unwrap();
    let shipped = stdout_of(
        twotail(other.path())
            .args(REVERSAL)
            .args(["--config", "figure5"]),
    );
    assert_ne!(shipped, default);
}

#[test]
fn a_robot_that_is_neither_a_file_nor_a_name_is_refused_listing_the_names() {
    let listed = "figure2a, figure4, figure5";
    let mut args = REVERSAL.to_vec();
    args.extend(["--config", "figure9"]);
    rejected(
        &args,
        &[],
        &["--config", "'figure9'", "No such file", listed],
    );
    let mut args = REVERSAL.to_vec();
    args.extend(["--config", "figure5.json"]);
    rejected(&args, &[], &["--config", "without .json: figure5"]);
    rejected(
        &["compare", "--models", "steady", "--speeds-config", "nope"],
        &[],
        &["--speeds-config", "'nope'", listed],
    );
    rejected(&["params", "nope"], &[], &["'nope'", listed]);
}

#[test]
fn params_lists_and_prints_the_shipped_robots() {
    let dir = tempdir();
    let list = stdout_of(twotail(dir.path()).args(["params", "--list"]));
    let lines: Vec<&str> = list.lines().collect();
    assert_eq!(lines.len(), 3, "{list}");
    assert!(
        lines[0].starts_with("figure2a  (default) Paper, Figure 2a"),
        "{list}"
    );
    assert!(lines[1].starts_with("figure4   Paper, Figure 4b"), "{list}");
    assert!(lines[2].starts_with("figure5   Paper, Figure 5"), "{list}");

    let shipped = fs::read_to_string(robots_dir().join("figure5.json")).unwrap();
    let printed = stdout_of(twotail(dir.path()).args(["params", "figure5"]));
    assert_eq!(printed.trim_end(), shipped.trim_end());
    let printed = stdout_of(twotail(dir.path()).args(["params", "--config", "figure4"]));
    let figure4 = Robot::from_file(&robots_dir().join("figure4.json")).unwrap();
    assert_eq!(Robot::from_json(&printed).unwrap(), figure4);
    // A file is printed as read: every field, validated.
    fs::write(dir.path().join("r.json"), "{\"tails\": {\"ratio\": 1.25}}").unwrap();
    let printed = stdout_of(twotail(dir.path()).args(["params", "r.json"]));
    let robot = Robot::from_json(&printed).unwrap();
    assert_eq!(robot.tails.ratio, 1.25);
    assert!(printed.contains("youngs_modulus_pa"), "{printed}");
    assert_eq!(listing(dir.path()), names(&["r.json"]));

    for args in [
        &["params", "figure5", "--list"][..],
        &["params", "figure5", "--config", "figure4"],
    ] {
        twotail(dir.path()).args(args).assert().code(2);
    }
}

// --------------------------------------------------------- completions

#[test]
fn completions_are_printed_for_each_shell_and_name_the_commands() {
    let dir = tempdir();
    for shell in ["bash", "zsh", "fish"] {
        let script = stdout_of(twotail(dir.path()).args(["completions", shell]));
        for word in [
            "sweep",
            "uncertainty",
            "params",
            "completions",
            "chunk-size",
        ] {
            assert!(script.contains(word), "{shell}: no {word}");
        }
    }
    twotail(dir.path())
        .args(["completions", "tcsh"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("tcsh").and(predicate::str::contains("bash")));
    twotail(dir.path()).arg("completions").assert().code(2);
    assert!(listing(dir.path()).is_empty());
}

// ---------------------------------------------------------------- help

#[test]
fn each_command_says_what_it_takes() {
    let dir = tempdir();
    let help = |args: &[&str]| stdout_of(twotail(dir.path()).args(args).arg("--help"));
    for cmd in [
        &["sweep"][..],
        &["reversal"],
        &["simulate"],
        &["indent"],
        &["fit"],
        &["uncertainty"],
        &["design", "reversal"],
        &["design", "steer"],
        &["compare"],
    ] {
        let text = help(cmd);
        assert!(text.contains("--config <FILE|NAME>"), "{cmd:?}:\n{text}");
        assert!(text.contains("twotail params --list"), "{cmd:?}:\n{text}");
    }
    let wants: [(&[&str], &[&str]); 8] = [
        (
            &["sweep"],
            &[
                "points (ratio x frequency) per chunk",
                "4096",
                "res.csv.parts",
            ],
        ),
        (
            &["reversal"],
            &["ratios (each scanned over every --freq) per chunk", "64"],
        ),
        (
            &["uncertainty"],
            &[
                "samples (of one group's run) per chunk",
                "256",
                "not varied",
            ],
        ),
        (
            &["design", "steer"],
            &["candidate robots (ratio x short tail) per chunk", "32"],
        ),
        (&["design", "reversal"], &["the design chooses the ratio"]),
        (&["fit"], &["start the fit"]),
        (
            &["indent"],
            &[
                "--robot-out writes with the measured modulus",
                "created if missing",
            ],
        ),
        (
            &["simulate"],
            &[
                "lab frame",
                "origin at the workspace centre",
                "pi/2 - omega_z_rad",
            ],
        ),
    ];
    for (cmd, needles) in wants {
        let text = help(cmd);
        for n in needles {
            assert!(text.contains(n), "{cmd:?} lacks {n:?}:\n{text}");
        }
    }
}

// --------------------------------------------------------- parts folder

#[test]
fn a_parts_folder_under_the_old_name_is_refused_with_what_to_do() {
    let dir = tempdir();
    let p = dir.path();
    let args = ["sweep", "--ratio", "1.5", "--freq", "2:4:6", "--no-plot"];
    let args = [&args[..], &["--chunk-size", "2", "--out", "s.csv"]].concat();
    twotail(p)
        .args(&args)
        .args(["--shard", "0/2"])
        .assert()
        .success();
    assert!(p.join("s.csv.parts/manifest.json").is_file());
    // As an earlier version named it.
    fs::rename(p.join("s.csv.parts"), p.join("s.parts")).unwrap();
    let before = listing(p);
    twotail(p)
        .args(&args)
        .assert()
        .code(2)
        .stdout("")
        .stderr(predicate::str::contains(
            "a parts folder of an earlier version is at 's.parts': rename it to 's.csv.parts' to resume that run, or delete it",
        ));
    assert_eq!(listing(p), before, "nothing written");
    // Renamed as told, the run resumes.
    fs::rename(p.join("s.parts"), p.join("s.csv.parts")).unwrap();
    twotail(p)
        .args(&args)
        .assert()
        .success()
        .stderr(predicate::str::contains("already"));
    assert!(p.join("s.csv").is_file() && !p.join("s.csv.parts").exists());
    // An explicit --parts of any name is taken as given.
    twotail(p)
        .args(&args)
        .args(["--shard", "1/2", "--parts", "s.parts"])
        .assert()
        .success();
    assert!(p.join("s.parts/manifest.json").is_file());
}

// ---------------------------------------------------------- indent --plot

#[test]
fn indent_plot_creates_its_folder_and_takes_png() {
    let dir = tempdir();
    let p = dir.path();
    let c = curve().display().to_string();
    twotail(p)
        .args(["indent", "--curve", &c, "--plot", "pics", "--format", "png"])
        .assert()
        .success();
    assert_eq!(listing(p), names(&["pics"]));
    let png = fs::read(p.join("pics/synthetic_01.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(listing(&p.join("pics")), names(&["synthetic_01.png"]));
    // The default format, into the existing folder.
    twotail(p)
        .args(["indent", "--curve", &c, "--plot", "pics"])
        .assert()
        .success();
    let svg = fs::read_to_string(p.join("pics/synthetic_01.svg")).unwrap();
    assert!(svg.contains("load (µN)"), "{svg}");

    let bad_curve = [("c.csv", "depth_nm,load_un\n0,0\n10,5\n20,9\n")];
    rejected(
        &["indent", "--curve", &c, "--plot", "no/such/pics"],
        &[],
        &[
            "--plot",
            "the folder 'no/such' of 'no/such/pics' does not exist",
        ],
    );
    rejected(
        &["indent", "--curve", "c.csv", "--plot", "pics"],
        &bad_curve,
        &["c.csv", "at least"],
    );
    rejected(
        &["indent", "--curve", &c, "--format", "png"],
        &[],
        &["--plot"],
    );
    rejected(
        &["indent", "--curve", &c, "--plot", "f"],
        &[("f", "x")],
        &["--plot", "'f' exists and is not a folder"],
    );
    rejected(
        &[
            "indent", "--curve", "c.csv", "--curve", "./c.csv", "--plot", "pics",
        ],
        &[("c.csv", "x")],
        &["--plot"],
    );
}

// ------------------------------------------------------------- --set

/// Every command that takes a robot, with the smallest run of it and the
/// files it writes.
fn set_cases() -> Vec<(Vec<&'static str>, &'static str)> {
    vec![
        (REVERSAL.to_vec(), ""),
        (
            vec![
                "sweep",
                "--ratio",
                "1.2,1.6",
                "--freq",
                "1:20:10",
                "--no-plot",
            ],
            "figure2a.csv",
        ),
        (
            vec![
                "simulate",
                "--freq",
                "3",
                "--periods",
                "2",
                "--out",
                "t.csv",
            ],
            "t.csv",
        ),
        (
            vec!["fit", "--no-loo", "--no-plot", "--out", "fit.json"],
            "fit.json",
        ),
    ]
}

#[test]
fn a_set_equals_the_edited_robot_file_byte_for_byte() {
    let edited = {
        let mut r = Robot::default();
        r.head.magnetic_moment_a_m2 = 8.34e-8;
        r.tails.radius_um = 2.5;
        r
    };
    for (args, out) in set_cases() {
        let (by_set, by_file) = (tempdir(), tempdir());
        fs::write(by_file.path().join("edited.json"), edited.to_json()).unwrap();
        let set = [
            "--set",
            "head.magnetic_moment_a_m2=8.34e-8",
            "--set",
            "radius_um=2.5",
        ];
        // The timing line aside, which differs from run to run.
        let untimed = |s: String| {
            let line = |l: &str| match l.ends_with(" s") || l.contains("/s on ") {
                // Every number as one `#`, whatever its digits.
                true => l
                    .split(|c: char| c.is_ascii_digit() || c == '.')
                    .filter(|w| !w.is_empty())
                    .collect::<Vec<_>>()
                    .join("#"),
                false => l.to_string(),
            };
            s.lines().map(line).collect::<Vec<_>>().join("\n")
        };
        let a = untimed(stdout_of(twotail(by_set.path()).args(&args).args(set)));
        let b = untimed(stdout_of(
            twotail(by_file.path())
                .args(&args)
                .args(["--config", "edited.json"]),
        ));
        assert_eq!(a, b, "{args:?}: stdout differs");
        if !out.is_empty() && out != "fit.json" {
            let read = |d: &tempfile::TempDir| fs::read(d.path().join(out)).unwrap();
            assert_eq!(read(&by_set), read(&by_file), "{args:?}: {out} differs");
        }
    }
}

#[test]
fn a_set_is_recorded_and_params_prints_the_edited_file() {
    let dir = tempdir();
    let printed = stdout_of(twotail(dir.path()).args([
        "params",
        "figure5",
        "--set",
        "fluid.wall_distance_um=60",
        "--set",
        "drive.band_hz=1,30",
    ]));
    let mut expected = twotail::data::robots::named("figure5").unwrap();
    expected.fluid.wall_distance_um = Some(60.0);
    expected.drive.band_hz = [1.0, 30.0];
    assert_eq!(Robot::from_json(&printed).unwrap(), expected);
    let args = ["fit", "--no-loo", "--no-plot", "--out", "fit.json"];
    twotail(dir.path())
        .args(args)
        .args(["--config", "figure5", "--set", "radius_um=2.5"])
        .assert()
        .success();
    let fit = fs::read_to_string(dir.path().join("fit.json")).unwrap();
    assert!(
        fit.contains("\"figure5 (shipped) with tails.radius_um=2.5\""),
        "fit.json does not record the setting:\n{fit}"
    );
}

#[test]
fn a_bad_set_is_refused_by_name_value_and_range_and_leaves_nothing() {
    let sweep = ["sweep", "--ratio", "1.5", "--freq", "1:20:5"];
    let with = |set: &'static str| [&sweep[..], &["--set", set]].concat();
    rejected(
        &with("tails.radius_um=-1"),
        &[],
        &["--set tails.radius_um", "-1", "expected"],
    );
    rejected(
        &with("radius=2"),
        &[],
        &["no robot-file setting is named 'radius'"],
    );
    rejected(
        &with("density_kg_m3=2"),
        &[],
        &["tails.density_kg_m3 or fluid.density_kg_m3"],
    );
    rejected(&with("radius_um"), &[], &["not NAME=VALUE"]);
    rejected(
        &with("radius_um=2.x"),
        &[],
        &["'2.x' is not a finite number"],
    );
    rejected(
        &with("ratio=2"),
        &[],
        &["--set tails.ratio", "sets it from --ratio"],
    );
    rejected(
        &with("tails.radius_um=30"),
        &[],
        &[
            "tails.short_length_um (with --set tails.radius_um=30)",
            ">= 10 x tails.radius_um",
        ],
    );
    let simulate = [
        "simulate", "--freq", "3", "--ratio", "2", "--set", "ratio=2",
    ];
    rejected(&simulate, &[], &["sets it from --ratio"]);
    let steer = ["design", "steer", "--set", "tails.short_length_um=200"];
    rejected(&steer, &[], &["sets it from --short-um"]);
}

#[test]
fn a_missing_input_file_is_named_by_its_flag_before_any_work() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["fit", "--reversals", "nope.csv"],
            "--reversals: 'nope.csv': no such file",
        ),
        (
            &["fit", "--speeds", "nope.csv"],
            "--speeds: 'nope.csv': no such file",
        ),
        (
            &["uncertainty", "--groups", "nope.csv"],
            "--groups: 'nope.csv': no such file",
        ),
        (
            &["compare", "--models", "steady", "--reversals", "nope.csv"],
            "--reversals: 'nope.csv': no such file",
        ),
        (
            &["simulate", "--schedule", "nope.csv"],
            "--schedule: 'nope.csv': no such file",
        ),
        (
            &["indent", "--curve", "nope.csv"],
            "--curve: 'nope.csv': no such file",
        ),
        (
            &["sweep", "--config", "nope.json"],
            "--config: 'nope.json' is neither a robot file",
        ),
    ];
    for (args, needle) in cases {
        rejected(args, &[], &[needle]);
    }
    rejected(&["fit", "--reversals", "d"], &[], &["no such file"]);
}
