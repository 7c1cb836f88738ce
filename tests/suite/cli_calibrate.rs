//! End-to-end tests of `fit`, `uncertainty`, `design` and `compare`, each
//! in its own temporary directory, on the shipped data.

use crate::common::{listing, twotail};

use predicates::prelude::*;
use std::fs;
use std::path::Path;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn fit_on_the_shipped_figure6_data_writes_values_errors_and_a_picture() {
    let d = tempfile::tempdir().unwrap();
    twotail(d.path())
        .args(["fit", "--geometry", "fixed-short,fixed-long"])
        .assert()
        .success()
        .stdout(predicate::str::is_match(r"radius \d\.\d+ \+- \d\.\d+ um \(").unwrap())
        .stdout(predicate::str::contains("hypotheses side by side"))
        .stdout(predicate::str::contains("leave-one-out"));
    assert_eq!(
        listing(d.path()),
        ["fit.json", "fit.svg"].map(String::from).into()
    );
    let doc = json(&d.path().join("fit.json"));
    let r = &doc["fitted"]["radius_um"];
    assert!(r["value"].as_f64().unwrap() > 0.0 && r["stderr"].as_f64().unwrap() > 0.0);
    assert_eq!(doc["hypotheses"].as_array().unwrap().len(), 2);
    assert_eq!(doc["residuals"].as_array().unwrap().len(), 3);
    assert_eq!(doc["leave_one_out"].as_array().unwrap().len(), 3);
    // The best hypothesis is on top: the lower chi2 of the two.
    let chi = |h: &serde_json::Value| h["objective_chi_square"].as_f64().unwrap();
    let best = doc["hypotheses"]
        .as_array()
        .unwrap()
        .iter()
        .map(chi)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(chi(&doc), best);
    assert_eq!(doc["no_reversal"][0]["ratio"].as_f64(), Some(2.14));
    // Regression: the picture left out the ratio-2.14 group and did not
    // state the fitted values.
    let svg = fs::read_to_string(d.path().join("fit.svg")).unwrap();
    assert!(
        svg.contains("measured: no reversal in the band"),
        "no 2.14 group"
    );
    let stated = regex_like_radius(&svg);
    assert_eq!(stated, 2, "one radius ± error in µm per hypothesis");
}

/// How many labels state `radius N.NN ± N.NN µm`.
fn regex_like_radius(svg: &str) -> usize {
    let re = predicates::str::is_match(r"radius \d\.\d+ ± \d\.\d+ µm").unwrap();
    svg.split("<text").filter(|t| re.eval(t)).count()
}

#[test]
fn fit_reports_p_values_information_criteria_and_a_robot_every_command_takes() {
    let d = tempfile::tempdir().unwrap();
    let out = twotail(d.path())
        .args([
            "fit",
            "--geometry",
            "fixed-long",
            "--no-loo",
            "--no-plot",
            "--sd",
            "mean",
        ])
        .args(["--robot-out", "fitted.json"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let stdout = String::from_utf8(out).unwrap();
    assert!(
        stdout.contains("sd / sqrt(n)") && stdout.contains("p = "),
        "{stdout}"
    );
    assert!(stdout.contains("scaled by sqrt(chi2/dof)"), "{stdout}");
    let doc = json(&d.path().join("fit.json"));
    let chi2 = doc["objective_chi_square"].as_f64().unwrap();
    // 3 groups, 1 parameter: 2 dof, p = exp(-chi2 / 2), AIC = chi2 + the
    // effective variance's sum ln(sd_eff^2 / sd^2) + 2, AICc = AIC + 4.
    let p = doc["p_value"].as_f64().unwrap();
    assert!((p / (-chi2 / 2.0).exp() - 1.0).abs() < 1e-9, "{p} {chi2}");
    let term: f64 = doc["residuals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (r["sd_effective"].as_f64().unwrap() / r["sd"].as_f64().unwrap())
                .powi(2)
                .ln()
        })
        .sum();
    assert!(term > 0.1, "the ratio sds widen the weights: {term}");
    assert!((doc["aic_variance_term"].as_f64().unwrap() - term).abs() < 1e-9);
    assert!((doc["aic"].as_f64().unwrap() - chi2 - term - 2.0).abs() < 1e-9);
    assert!((doc["aicc"].as_f64().unwrap() - chi2 - term - 6.0).abs() < 1e-9);
    assert_eq!(doc["sd_meaning"], "mean");
    let r = &doc["fitted"]["radius_um"];
    let scaled = r["stderr_scaled"].as_f64().unwrap();
    assert_eq!(r["stderr_headline"].as_f64(), Some(scaled));
    assert!(scaled > r["stderr"].as_f64().unwrap());
    // The fitted robot is a robot file: reversal takes it.
    let robot = fs::read_to_string(d.path().join("fitted.json")).unwrap();
    assert!(robot.contains("Fitted by twotail fit"), "{robot}");
    let fitted: twotail::Robot = twotail::Robot::from_json(&robot).unwrap();
    assert_eq!(fitted.tails.radius_um, r["value"].as_f64().unwrap());
    twotail(d.path())
        .args(["reversal", "--config", "fitted.json", "--ratio", "1.5"])
        .assert()
        .success();
}

#[test]
fn a_joint_fit_of_reversals_and_speeds_says_the_speed_sd_is_assumed() {
    let d = tempfile::tempdir().unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = twotail(d.path())
        .args(["fit", "--no-loo", "--no-plot", "--geometry", "fixed-long"])
        .args(["--fit", "radius_um,magnetic_moment_a_m2"])
        .arg("--reversals")
        .arg(repo.join("data/experiments/figure6_reversals.csv"))
        .arg("--speeds")
        .arg(repo.join("data/experiments/figure5_speeds.csv"))
        .arg("--speeds-config")
        .arg(repo.join("data/robots/figure5.json"))
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let stdout = String::from_utf8(out).unwrap();
    assert!(stdout.contains("ASSUMED sd of 2 um/s"), "{stdout}");
    let doc = json(&d.path().join("fit.json"));
    assert_eq!(doc["residuals"].as_array().unwrap().len(), 9);
    assert_eq!(doc["assumed_speed_sd_um_s"].as_f64(), Some(2.0));
    assert_eq!(doc["dof"].as_u64(), Some(7));
    // The speeds' robot is recorded as it was given.
    let given = repo.join("data/robots/figure5.json");
    let recorded = doc["produced_by"]["speeds_config"].as_str();
    assert_eq!(recorded, Some(given.to_str().unwrap()));
}

#[test]
fn a_reversal_beyond_the_models_search_is_refused_not_fitted_to_its_edge() {
    let unreachable = "ratio,reversal_hz,sd_hz\n1.5,100000,1\n1.7,5,1\n";
    let args = ["fit", "--reversals", "u.csv", "--no-loo", "--no-plot"];
    crate::common::rejected(
        &args,
        &[("u.csv", unreachable)],
        &[
            "reversal_hz (reversals line 2) = 100000",
            "within [0.05, 500] Hz",
        ],
    );
}

#[test]
fn a_bad_row_or_bound_is_named_as_the_user_wrote_it() {
    let huge = "ratio,reversal_hz,sd_hz\n1.5,1e308,1\n1.7,5,1\n";
    let args = ["fit", "--reversals", "h.csv", "--no-loo", "--no-plot"];
    crate::common::rejected(
        &args,
        &[("h.csv", huge)],
        &[
            "h.csv: line 2: reversal_hz = 1e308 is out of range: expected a frequency in [1e-6, 1e6] Hz",
        ],
    );
    let bound = [
        "fit",
        "--fit",
        "radius_um",
        "--bound",
        "radius_um=3:1",
        "--no-plot",
    ];
    crate::common::rejected(
        &bound,
        &[],
        &["--bound: radius_um [3, 1]: expected finite lower < upper"],
    );
    let empty = ["fit", "--fit", "radius_um,", "--no-plot"];
    crate::common::rejected(&empty, &[], &["--fit: 'radius_um,' has an empty item"]);
    let empty = ["fit", "--geometry", "fixed-short,,fixed-long", "--no-plot"];
    crate::common::rejected(
        &empty,
        &[],
        &["--geometry: 'fixed-short,,fixed-long' has an empty item"],
    );
}

#[test]
fn fit_input_errors_exit_2_and_write_nothing() {
    let d = tempfile::tempdir().unwrap();
    fs::write(d.path().join("r.csv"), "ratio,reversal_hz,sd_hz\n1.3,4,\n").unwrap();
    let cases: [&[&str]; 9] = [
        &["fit", "--fit", "radius"],
        &["fit", "--fit", "wall_distance_um"],
        &["fit", "--sd", "median"],
        &["fit", "--robot-out", "fit.json"],
        &["fit", "--fit", "radius_um", "--bound", "radius_um=3:1"],
        &["fit", "--bound", "viscosity_pa_s=0.1:2"],
        &["fit", "--geometry", "fixed-middle"],
        &["fit", "--reversals", "r.csv"],
        &["fit", "--segments", "1"],
    ];
    for args in cases {
        twotail(d.path())
            .args(args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("error"));
        assert_eq!(listing(d.path()), ["r.csv".to_string()].into(), "{args:?}");
    }
}

#[test]
fn uncertainty_is_reproducible_on_any_thread_count() {
    let d = tempfile::tempdir().unwrap();
    let run = |out: &str, threads: &str| {
        twotail(d.path())
            .args([
                "uncertainty",
                "--vary",
                "ratio=1.48:0.08",
                "--vary",
                "radius_um=2.2:0.1:uniform",
                "--samples",
                "64",
                "--seed",
                "7",
                "--speed-at",
                "2,6",
                "--out",
                out,
                "--threads",
                threads,
            ])
            .assert()
            .success()
            .stdout(predicate::str::contains("reversal_hz"));
    };
    run("a", "1");
    run("b", "2");
    for f in ["samples.csv", "summary.csv", "summary.json"] {
        assert_eq!(
            fs::read(d.path().join("a").join(f)).unwrap(),
            fs::read(d.path().join("b").join(f)).unwrap(),
            "{f}"
        );
    }
    let files = listing(&d.path().join("a"));
    for f in [
        "reversal_all.svg",
        "velocity_all_at_2_hz.svg",
        "velocity_all_at_6_hz.svg",
    ] {
        assert!(files.contains(f), "{files:?}");
    }
    let samples = fs::read_to_string(d.path().join("a/samples.csv")).unwrap();
    assert!(samples.starts_with("group_ratio,sample,ratio,radius_um,reversal_hz,velocity_um_s_at_2_hz,velocity_um_s_at_6_hz\n"));
    assert_eq!(samples.lines().count(), 65);
}

#[test]
fn uncertainty_of_the_paper_groups_by_default() {
    let d = tempfile::tempdir().unwrap();
    twotail(d.path())
        .args(["uncertainty", "--samples", "40", "--out", "u"])
        .assert()
        .success()
        .stdout(predicate::str::contains("r1.48"))
        .stdout(predicate::str::contains("5.4 +- 0.700"));
    let doc = json(&d.path().join("u/summary.json"));
    assert_eq!(doc["runs"].as_array().unwrap().len(), 4);
}

/// A robot whose drive band ends at 4.5 Hz, in the middle of the spread of
/// the reversals: the table, the summaries and the histogram count only the
/// reversals in the band and give both shares, and the picture marks the top
/// of the band.
#[test]
fn uncertainty_counts_reversals_in_the_band_and_states_the_rest() {
    let d = tempfile::tempdir().unwrap();
    let mut robot = twotail::Robot::default();
    robot.drive.band_hz = [1.0, 4.5];
    fs::write(
        d.path().join("robot.json"),
        serde_json::to_string(&robot).unwrap(),
    )
    .unwrap();
    let args = [
        "uncertainty",
        "--config",
        "robot.json",
        "--vary",
        "ratio=1.48:0.08",
        "--samples",
        "40",
        "--out",
        "u",
    ];
    let out = twotail(d.path()).args(args).assert().success();
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let run = &json(&d.path().join("u/summary.json"))["runs"][0];
    let count = |key: &str| run[key].as_u64().unwrap();
    let (inside, outside, above) = (count("in_band"), count("outside_band"), count("above_band"));
    assert!(inside > 0 && above > 0, "{run}");
    assert_eq!(
        (inside + outside, outside),
        (40, above + count("below_band"))
    );
    assert_eq!(count("without_reversal"), 0);
    assert_eq!(run["band_hz"], serde_json::json!([1.0, 4.5]));
    let summary = &run["reversal_in_band_hz"];
    assert_eq!(summary["n"].as_u64(), Some(inside));
    assert!(summary["q95"].as_f64().unwrap() <= 4.5, "{summary}");
    assert!(
        run.get("reversal_hz").is_none(),
        "renamed: its meaning changed"
    );
    let pct = |k: u64| format!("{k} ({:.1} %)", 100.0 * k as f64 / 40.0);
    for words in [pct(inside), pct(outside), "[1, 4.5] Hz".to_string()] {
        assert!(stdout.contains(&words), "{words} missing from\n{stdout}");
    }
    let csv = fs::read_to_string(d.path().join("u/summary.csv")).unwrap();
    assert!(csv.starts_with("group_ratio,frequency_hz,n,mean,sd,q05,q50,q95,measured,measured_sd,without_reversal,outside_band,in_band,above_band,below_band,band_low_hz,band_high_hz\n"), "{csv}");
    let svg = fs::read_to_string(d.path().join("u/reversal_all.svg")).unwrap();
    for words in [
        "top of the drive band, 4.5 Hz".to_string(),
        format!("{inside} of 40 reverse in the band"),
        format!("{outside} not in the band"),
        format!("{above} above"),
    ] {
        assert!(svg.contains(&words), "{words} missing from the histogram");
    }
    // The bottom of the band, at 1 Hz, is far left of the values: not drawn.
    assert!(!svg.contains("bottom of the drive band"));
}

#[test]
fn uncertainty_input_errors_exit_2() {
    let d = tempfile::tempdir().unwrap();
    fs::write(d.path().join("file"), "x").unwrap();
    let cases: [&[&str]; 5] = [
        &["uncertainty", "--vary", "ratio=1.4"],
        &["uncertainty", "--vary", "ratio=1.4:0.1:lognormal"],
        &["uncertainty", "--vary", "radius_um=2:0.1", "--samples", "0"],
        &["uncertainty", "--vary", "radius_um=2:0.1", "--out", "file"],
        &[
            "uncertainty",
            "--groups",
            "paper",
            "--vary",
            "ratio=1.4:0.1",
        ],
    ];
    for args in cases {
        twotail(d.path()).args(args).assert().code(2);
        assert_eq!(listing(d.path()), ["file".to_string()].into(), "{args:?}");
    }
}

#[test]
fn design_reversal_gives_a_ratio_the_model_confirms() {
    let d = tempfile::tempdir().unwrap();
    twotail(d.path())
        .args(["design", "reversal", "--target-hz", "5", "--out", "o"])
        .assert()
        .success();
    let csv = fs::read_to_string(d.path().join("o/design_reversal.csv")).unwrap();
    let row: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // Feed the ratio back through `twotail reversal`.
    let out = twotail(d.path())
        .args([
            "reversal",
            "--ratio",
            &row[0].to_string(),
            "--freq",
            "1:20:191",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let f: f64 = text
        .lines()
        .last()
        .unwrap()
        .split_whitespace()
        .nth(1)
        .unwrap()
        .trim_end_matches(',')
        .parse()
        .unwrap();
    assert!((f - 5.0).abs() < 1e-6, "{text}");
    assert!(listing(&d.path().join("o")).contains("design_reversal.svg"));
    twotail(d.path())
        .args(["design", "reversal", "--target-hz", "-1"])
        .assert()
        .code(2);
    twotail(d.path())
        .args(["design", "reversal", "--target-hz", "5", "--max-ratio", "1"])
        .assert()
        .code(2);
}

#[test]
fn design_steer_reports_pairs_with_their_windows() {
    let d = tempfile::tempdir().unwrap();
    twotail(d.path())
        .args([
            "design",
            "steer",
            "--ratio",
            "1.2:2:5",
            "--short-um",
            "150:300:4",
            "--keep",
            "3",
            "--out",
            "s",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("20 candidate robots"));
    let csv = fs::read_to_string(d.path().join("s/design_steering.csv")).unwrap();
    assert!(csv.starts_with("rank,ratio_1,short_length_um_1"));
    assert!(listing(&d.path().join("s")).contains("design_steering.svg"));
    twotail(d.path())
        .args(["design", "steer", "--keep", "0"])
        .assert()
        .code(2);
}

#[test]
fn compare_writes_tables_with_residuals_and_pictures() {
    let d = tempfile::tempdir().unwrap();
    twotail(d.path())
        .args([
            "compare",
            "--models",
            "steady",
            "--geometry",
            "fixed-short,fixed-long",
            "--out",
            "c",
            "--format",
            "png",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("steady_fixed_long"))
        .stdout(predicate::str::contains("[-12.1]"))
        .stdout(predicate::str::contains("goodness of fit, nothing fitted"));
    let files = listing(&d.path().join("c"));
    for f in [
        "compare_reversals.csv",
        "compare_speeds.csv",
        "compare.json",
        "compare_reversals.png",
        "compare_speeds.png",
    ] {
        assert!(files.contains(f), "{files:?}");
    }
    let csv = fs::read_to_string(d.path().join("c/compare_reversals.csv")).unwrap();
    assert!(csv.starts_with("ratio,measured_reversal_hz,measured_sd_hz,paper_model_reversal_hz,steady_fixed_short_reversal_hz"));
    twotail(d.path())
        .args(["compare", "--models", "exact"])
        .assert()
        .code(2);
}

#[test]
fn discriminate_refuses_bad_input_by_name_value_and_range_and_leaves_nothing() {
    use crate::common::rejected;
    let quick = [
        "discriminate",
        "--sets",
        "quick",
        "--geometry",
        "fixed-long",
    ];
    let with = |more: &[&'static str]| -> Vec<&'static str> {
        quick.iter().chain(more).copied().collect()
    };
    rejected(
        &with(&["--speed-sd-um-s", "0"]),
        &[],
        &["--speed-sd-um-s", "0", "> 0"],
    );
    rejected(
        &with(&["--speed-sd-um-s", "2,2"]),
        &[],
        &["--speed-sd-um-s", "listed twice"],
    );
    rejected(
        &with(&["--wall-start-um", "-3"]),
        &[],
        &["--wall-start-um", "-3", "> 0"],
    );
    rejected(
        &with(&["--fluid", "honey"]),
        &[],
        &["--fluid", "honey", "unbounded, near-wall"],
    );
    rejected(&with(&["--model", "exact"]), &[], &["--model", "exact"]);
    rejected(
        &with(&["--model", "steady,nonlinear"]),
        &[],
        &["--model", "one model"],
    );
    rejected(
        &["discriminate", "--sets", "radius_um+ratio"],
        &[],
        &["--sets", "'ratio' cannot be fitted"],
    );
    rejected(
        &["discriminate", "--sets", "radius_um,radius_um"],
        &[],
        &["--sets", "listed twice"],
    );
    rejected(
        &["discriminate", "--sets", "radius_um+radius_um"],
        &[],
        &["--sets", "twice"],
    );
    rejected(
        &["discriminate", "--sets", "radius_um,,viscosity_pa_s"],
        &[],
        &["--sets", "empty item"],
    );
    rejected(
        &["discriminate", "--reversals", "none.csv"],
        &[],
        &["--reversals", "none.csv"],
    );
    // A near-wall start closer than the heads allow, named by its setting.
    rejected(
        &with(&["--fluid", "near-wall", "--wall-start-um", "10"]),
        &[],
        &["wall_distance_um", "10"],
    );
}
