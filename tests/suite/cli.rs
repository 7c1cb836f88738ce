//! End-to-end tests of the `twotail` command-line tool.
//!
//! Every command runs in its own temporary directory, so nothing lands in
//! the repository and every test can check exactly which files a command
//! left behind.

use crate::common::{listing, names, rejected, robots_dir, stdout_of, tempdir, twotail};

use predicates::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};
use twotail::Robot;

/// A small grid: 2 ratios x 20 frequencies.
const SMALL: [&str; 4] = ["--ratio", "1.2,1.6", "--freq", "1:20:20"];

/// Columns every sweep CSV starts with.
const SWEEP_HEADER_PREFIX: &str =
    "ratio,frequency_hz,velocity_um_s,head_angle_amplitude_rad,thrust_short_n,thrust_long_n";

/// The five ratios of the reversal tests.
const RATIOS: &str = "1,1.25,1.5,1.75,2";

// ---------------------------------------------------------------- params

#[test]
fn params_prints_the_default_robot_and_it_feeds_back() {
    let dir = tempdir();
    let json = stdout_of(twotail(dir.path()).arg("params"));
    let value: serde_json::Value = serde_json::from_str(&json).expect("params prints JSON");
    for key in ["head", "tails", "fluid", "drive"] {
        assert!(value.get(key).is_some(), "no `{key}` in\n{json}");
    }
    assert_eq!(Robot::from_json(&json).unwrap(), Robot::default());
    assert!(listing(dir.path()).is_empty(), "params wrote a file");

    // The printed robot is a valid robot file, and it is the default robot.
    fs::write(dir.path().join("p.json"), &json).unwrap();
    let args = ["reversal", "--ratio", "1.5", "--freq", "1:20:20"];
    let with = stdout_of(twotail(dir.path()).args(args).args(["--config", "p.json"]));
    let without = stdout_of(twotail(dir.path()).args(args));
    assert_eq!(with, without);
    assert!(with.contains("4.375"), "{with}");
    assert_eq!(listing(dir.path()), names(&["p.json"]));
}

// ----------------------------------------------------------------- sweep

#[test]
fn sweep_with_defaults_writes_the_figure_2a_map() {
    let dir = tempdir();
    twotail(dir.path())
        .arg("sweep")
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "19291 points (101 ratios x 191 frequencies)",
        ))
        .stdout(predicate::str::contains(
            "wrote figure2a.csv and figure2a.svg",
        ));
    assert_eq!(
        listing(dir.path()),
        names(&[
            "figure2a.csv",
            "figure2a.csv.provenance.json",
            "figure2a.svg"
        ]),
        "only the outputs and their provenance, no temporaries"
    );
    let csv = fs::read_to_string(dir.path().join("figure2a.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().expect("a header");
    assert!(header.starts_with(SWEEP_HEADER_PREFIX), "{header}");
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 101 * 191);
    for row in &rows {
        assert_eq!(row.split(',').count(), columns, "ragged row {row}");
    }
    assert!(rows[0].starts_with("1.0,1.0,"), "{}", rows[0]);
    assert!(rows[190].starts_with("1.0,20.0,"), "{}", rows[190]);
    assert!(rows[191].starts_with("1.01,1.0,"), "{}", rows[191]);
    assert!(rows[rows.len() - 1].starts_with("2.0,20.0,"));
    assert!(csv.ends_with('\n'));
    let svg = fs::read_to_string(dir.path().join("figure2a.svg")).unwrap();
    assert!(svg.trim_start().starts_with("<svg"), "not an SVG");
    assert!(svg.trim_end().ends_with("</svg>"), "truncated SVG");
}

#[test]
fn sweep_out_and_png_plot() {
    let dir = tempdir();
    twotail(dir.path())
        .arg("sweep")
        .args(SMALL)
        .args(["--out", "x.csv", "--plot", "y.png"])
        .assert()
        .success()
        .stdout(predicate::str::contains("wrote x.csv and y.png"));
    assert_eq!(
        listing(dir.path()),
        names(&["x.csv", "x.csv.provenance.json", "y.png"])
    );
    let png = fs::read(dir.path().join("y.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG\r\n\x1a\n"),
        "no PNG signature: {:?}",
        &png[..png.len().min(8)]
    );
    let csv = fs::read_to_string(dir.path().join("x.csv")).unwrap();
    assert!(csv.starts_with(SWEEP_HEADER_PREFIX));
    assert_eq!(csv.lines().count(), 1 + 2 * 20);
}

#[test]
fn sweep_no_plot_writes_only_the_csv() {
    let dir = tempdir();
    twotail(dir.path())
        .arg("sweep")
        .args(SMALL)
        .arg("--no-plot")
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "wrote figure2a.csv (what produced it: figure2a.csv.provenance.json)\n",
        ));
    assert_eq!(
        listing(dir.path()),
        names(&["figure2a.csv", "figure2a.csv.provenance.json"])
    );
}

#[test]
fn sweep_default_plot_sits_beside_the_csv() {
    let dir = tempdir();
    fs::create_dir(dir.path().join("run")).unwrap();
    twotail(dir.path())
        .arg("sweep")
        .args(SMALL)
        .args(["--out", "run/a.csv"])
        .assert()
        .success()
        .stdout(predicate::str::contains("wrote run/a.csv and run/a.svg"));
    assert_eq!(listing(dir.path()), names(&["run"]));
    assert_eq!(
        listing(&dir.path().join("run")),
        names(&["a.csv", "a.csv.provenance.json", "a.svg"])
    );
    let svg = fs::read_to_string(dir.path().join("run/a.svg")).unwrap();
    assert!(svg.trim_start().starts_with("<svg"));
}

#[test]
fn sweep_bytes_do_not_depend_on_the_thread_count() {
    let dir = tempdir();
    // 1056 points: enough for the work to be split between threads.
    let grid = ["--ratio", "1:2:11", "--freq", "1:20:96"];
    for n in ["1", "2"] {
        twotail(dir.path())
            .arg("sweep")
            .args(grid)
            .args(["--threads", n, "--out", &format!("t{n}.csv")])
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("on {n} threads")));
    }
    assert_eq!(
        listing(dir.path()),
        names(&[
            "t1.csv",
            "t1.csv.provenance.json",
            "t1.svg",
            "t2.csv",
            "t2.csv.provenance.json",
            "t2.svg"
        ])
    );
    let read = |name: &str| fs::read(dir.path().join(name)).unwrap();
    let csv = read("t1.csv");
    assert_eq!(csv.iter().filter(|&&b| b == b'\n').count(), 1 + 11 * 96);
    assert!(csv == read("t2.csv"), "CSVs differ between 1 and 2 threads");
    assert!(
        read("t1.svg") == read("t2.svg"),
        "SVGs differ between 1 and 2 threads"
    );
}

// -------------------------------------------------------------- reversal

/// The table rows of `reversal`'s output: first token (the ratio) -> rest.
fn table_rows(table: &str) -> Vec<(String, String)> {
    table
        .lines()
        .skip(2)
        .map(|l| {
            let l = l.trim_start();
            let (ratio, rest) = l.split_once(' ').unwrap_or((l, ""));
            (ratio.to_string(), rest.trim().to_string())
        })
        .collect()
}

fn check_reversal_table(table: &str, beam: &str, roots: [&str; 4]) {
    assert!(table.contains(&format!("{beam} beams")), "{table}");
    assert!(table.contains("reversal_hz"), "{table}");
    let rows = table_rows(table);
    let ratios: Vec<&str> = rows.iter().map(|(r, _)| r.as_str()).collect();
    assert_eq!(ratios, ["1", "1.25", "1.5", "1.75", "2"], "{table}");
    assert!(rows[0].1.contains("identical tails"), "{table}");
    for (row, root) in rows[1..].iter().zip(roots) {
        assert_eq!(row.1, root, "ratio {}: {table}", row.0);
    }
}

#[test]
fn reversal_table_timoshenko_rayleigh_by_default() {
    let dir = tempdir();
    let table = stdout_of(twotail(dir.path()).args(["reversal", "--ratio", RATIOS]));
    check_reversal_table(
        &table,
        "timoshenko-rayleigh",
        ["5.857664", "4.375107", "3.514004", "3.020874"],
    );
    assert!(listing(dir.path()).is_empty(), "the table run wrote a file");
}

#[test]
fn reversal_table_euler_bernoulli() {
    let dir = tempdir();
    let table = stdout_of(twotail(dir.path()).args([
        "reversal",
        "--ratio",
        RATIOS,
        "--beam",
        "euler-bernoulli",
    ]));
    check_reversal_table(
        &table,
        "euler-bernoulli",
        ["5.857849", "4.375162", "3.513979", "3.020782"],
    );
}

#[test]
fn reversal_csv_has_an_empty_cell_for_identical_tails() {
    let dir = tempdir();
    twotail(dir.path())
        .args(["reversal", "--ratio", RATIOS, "--out", "r.csv"])
        .assert()
        .success()
        .stdout("wrote r.csv (what produced it: r.csv.provenance.json)\n");
    assert_eq!(
        listing(dir.path()),
        names(&["r.csv", "r.csv.provenance.json"])
    );
    let csv = fs::read_to_string(dir.path().join("r.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "ratio,reversal_hz");
    assert_eq!(lines[1], "1.0,");
    assert_eq!(lines.len(), 6, "{csv}");
    let expected = [
        (1.25, 5.857664),
        (1.5, 4.375107),
        (1.75, 3.514004),
        (2.0, 3.020874),
    ];
    for (line, (ratio, root)) in lines[2..].iter().zip(expected) {
        let (r, f) = line.split_once(',').expect("two cells");
        assert_eq!(r.parse::<f64>().unwrap(), ratio, "{line}");
        let f: f64 = f.parse().expect("a number");
        assert!((f - root).abs() < 1e-6, "{line}: expected ~{root}");
    }
}

#[test]
fn shipped_robots_run() {
    let mut files: Vec<PathBuf> = fs::read_dir(robots_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no robot files in {:?}", robots_dir());
    let dir = tempdir();
    for file in &files {
        let text = fs::read_to_string(file).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let ratio = value["tails"]["ratio"]
            .as_f64()
            .unwrap_or_else(|| panic!("{}: no tails.ratio", file.display()));
        let ratio = format!("{ratio}");
        let table = stdout_of(
            twotail(dir.path())
                .args(["reversal", "--config"])
                .arg(file)
                .args(["--ratio", &ratio]),
        );
        let rows = table_rows(&table);
        assert_eq!(rows.len(), 1, "{}:\n{table}", file.display());
        assert_eq!(rows[0].0, ratio, "{}:\n{table}", file.display());
    }
    assert!(listing(dir.path()).is_empty());
}

#[test]
fn sweep_help_lists_every_flag() {
    let dir = tempdir();
    let help = stdout_of(twotail(dir.path()).args(["sweep", "--help"]));
    for flag in [
        "--config",
        "--ratio",
        "--freq",
        "--beam",
        "--threads",
        "--out",
        "--plot",
        "--no-plot",
    ] {
        assert!(help.contains(flag), "`{flag}` missing from\n{help}");
    }
    assert!(help.contains("timoshenko-rayleigh") && help.contains("euler-bernoulli"));
    assert!(listing(dir.path()).is_empty());
}

// ------------------------------------------------------------- bad input

/// [`rejected`] for `sweep` (with its default outputs) and for
/// `reversal --out r.csv`, on the grid flags `grid`.
fn rejected_by_both(grid: &[&str], files: &[(&str, &str)], needles: &[&str]) {
    let sweep: Vec<&str> = ["sweep"].iter().chain(grid).copied().collect();
    rejected(&sweep, files, needles);
    let reversal: Vec<&str> = ["reversal", "--out", "r.csv"]
        .iter()
        .chain(grid)
        .copied()
        .collect();
    rejected(&reversal, files, needles);
}

#[test]
fn bad_ratio_range_below_one() {
    rejected_by_both(
        &["--ratio", "0.5:2:10", "--freq", "1:20:20"],
        &[],
        &["--ratio", "0.5", "[1, 100]"],
    );
}

#[test]
fn bad_ratio_range_with_two_fields() {
    rejected_by_both(
        &["--ratio", "1:2", "--freq", "1:20:20"],
        &[],
        &["--ratio", "'1:2'", "START:STOP:COUNT"],
    );
}

#[test]
fn bad_freq_from_zero() {
    rejected_by_both(
        &["--ratio", "1.2,1.6", "--freq", "0:20:10"],
        &[],
        &["--freq", "= 0 ", "[1e-6, 1e6]"],
    );
}

// Regression: the lower end of the `--freq` range was shown as
// f64::MIN_POSITIVE written out in full (300+ digits).
#[test]
fn bad_freq_message_shows_a_readable_range() {
    for freq in ["0:20:10", "1e7"] {
        let stderr = rejected(
            &["sweep", "--ratio", "1.5", "--freq", freq],
            &[],
            &["--freq", "[1e-6, "],
        );
        assert!(
            !stderr.contains("0000000000"),
            "unreadable range:\n{stderr}"
        );
        assert!(stderr.len() < 200, "overlong message:\n{stderr}");
    }
}

#[test]
fn bad_freq_list_decreasing() {
    rejected_by_both(
        &["--ratio", "1.2,1.6", "--freq", "5,3"],
        &[],
        &["--freq", "= 3 ", "strictly increasing"],
    );
}

#[test]
fn bad_freq_above_the_cap() {
    rejected_by_both(
        &["--ratio", "1.5", "--freq", "1e7"],
        &[],
        &["--freq", "10000000", "[1e-6, 1e6]"],
    );
    // The cap itself is accepted.
    let dir = tempdir();
    twotail(dir.path())
        .args(["sweep", "--ratio", "1.5", "--freq", "1e6", "--no-plot"])
        .assert()
        .success();
    assert_eq!(
        listing(dir.path()),
        names(&["figure2a.csv", "figure2a.csv.provenance.json"])
    );
}

#[test]
fn bad_threads() {
    for n in ["0", "1025"] {
        let mut grid = SMALL.to_vec();
        grid.extend(["--threads", n]);
        rejected_by_both(&grid, &[], &["--threads", "[1, 1024]"]);
    }
}

#[test]
fn bad_beam_is_a_clap_error() {
    let mut grid = SMALL.to_vec();
    grid.extend(["--beam", "foo"]);
    rejected_by_both(
        &grid,
        &[],
        &["--beam", "'foo'", "timoshenko-rayleigh", "euler-bernoulli"],
    );
}

#[test]
fn bad_plot_extension() {
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--plot", "out.txt"]);
    rejected(&args, &[], &["--plot", "out.txt", ".svg or .png"]);
}

#[test]
fn plot_and_no_plot_conflict() {
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--plot", "y.svg", "--no-plot"]);
    rejected(&args, &[], &["--no-plot", "--plot"]);
}

#[test]
fn bad_out_directory_missing() {
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--out", "nodir/x.csv"]);
    rejected(&args, &[], &["--out", "nodir", "does not exist"]);
    let mut args = vec!["reversal"];
    args.extend(SMALL);
    args.extend(["--out", "nodir/x.csv"]);
    rejected(&args, &[], &["--out", "nodir", "does not exist"]);
}

#[test]
fn bad_plot_directory_missing() {
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--plot", "nodir/y.svg"]);
    rejected(&args, &[], &["--plot", "nodir", "does not exist"]);
}

#[test]
fn plot_and_csv_cannot_be_the_same_file() {
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    // The default picture of `x.svg` is `x.svg` itself.
    args.extend(["--out", "x.svg"]);
    rejected(&args, &[], &["--out", "same file"]);
}

// Regression: the same-file check compared the paths as spelt, so `--out
// a.png --plot ./a.png` overwrote the CSV with the picture.
#[test]
fn plot_and_csv_cannot_be_the_same_file_spelt_differently() {
    let mut args = vec!["sweep"];
    args.extend(SMALL);
    args.extend(["--out", "a.png", "--plot", "./a.png"]);
    rejected(&args, &[], &["--plot", "same file"]);
}

#[test]
fn config_with_unknown_key() {
    let stderr = rejected(
        &["sweep", "--config", "c.json", "--ratio", "1.2,1.6"],
        &[("c.json", r#"{"tails": {"radiuss_um": 2.0}}"#)],
        &["c.json", "unknown field", "radiuss_um", "radius_um"],
    );
    assert!(stderr.contains("twotail: error:"), "{stderr}");
    rejected(
        &["reversal", "--config", "c.json", "--out", "r.csv"],
        &[("c.json", r#"{"tail": {}}"#)],
        &["c.json", "unknown field", "`tail`"],
    );
}

#[test]
fn config_with_negative_radius() {
    rejected_by_both(
        &[
            "--config", "c.json", "--ratio", "1.2,1.6", "--freq", "1:20:20",
        ],
        &[("c.json", r#"{"tails": {"radius_um": -2}}"#)],
        &["tails.radius_um", "-2", "[1e-3, 1e3]"],
    );
}

#[test]
fn config_with_invalid_json() {
    rejected_by_both(
        &[
            "--config", "bad.json", "--ratio", "1.2,1.6", "--freq", "1:20:20",
        ],
        &[("bad.json", r#"{"tails": {"radius_um": }}"#)],
        &["bad.json", "line 1"],
    );
}

#[test]
fn config_file_missing() {
    rejected_by_both(
        &[
            "--config",
            "missing.json",
            "--ratio",
            "1.2,1.6",
            "--freq",
            "1:20:20",
        ],
        &[],
        &["missing.json", "No such file"],
    );
}

// Regression: the operating-system error was printed twice (`Error::Io`
// prints its source and the `{:#}` chain printed it again).
#[test]
fn config_file_missing_says_it_once() {
    let stderr = rejected(
        &["sweep", "--config", "missing.json"],
        &[],
        &["missing.json"],
    );
    assert_eq!(stderr.matches("No such file").count(), 1, "{stderr}");
}

#[test]
fn config_long_tail_too_stubby_for_a_grid_ratio() {
    // Long tail 15 um thick: slender enough at the file's ratio 2
    // (200 um >= 10 x 15 um) but not at ratio 1.2 (120 um).
    let robot = r#"{"tails": {"short_length_um": 100.0, "ratio": 2.0,
        "radius_um": 2.0, "long_radius_um": 15.0}}"#;
    let files = [("c.json", robot)];
    rejected_by_both(
        &[
            "--config", "c.json", "--ratio", "1.2,2", "--freq", "1:20:20",
        ],
        &files,
        &["tails.long_radius_um", "15", "slender"],
    );
    // The same robot at its own ratio is fine.
    let dir = tempdir();
    fs::write(dir.path().join("c.json"), robot).unwrap();
    twotail(dir.path())
        .args(["reversal", "--config", "c.json", "--ratio", "2"])
        .args(["--freq", "1:20:20"])
        .assert()
        .success();
}

// ---------------------------------------------------------------- field, coils

const POINTS: &str = "x_mm,y_mm,z_mm\n0,0,0\n0.5,0,0\n0,0.5,-0.5\n";

#[test]
fn field_of_the_default_driver_is_18_mt_at_the_centre() {
    let dir = tempdir();
    fs::write(dir.path().join("p.csv"), POINTS).unwrap();
    twotail(dir.path())
        .args(["field", "--points", "p.csv", "--out", "f.csv"])
        .assert()
        .success();
    let text = fs::read_to_string(dir.path().join("f.csv")).unwrap();
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("x_mm,y_mm,z_mm,bx_mt,by_mt,bz_mt,dbx_dx_t_m")
    );
    let centre: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(centre.len(), 15);
    let b = (centre[3].powi(2) + centre[4].powi(2) + centre[5].powi(2)).sqrt();
    assert!((b / 18.0 - 1.0).abs() < 1e-3, "|B| = {b} mT");
    // At t = 0 the direction is phi = swing = 45 degrees from +y.
    assert!((centre[3] / centre[4] - 1.0).abs() < 1e-12);
    assert_eq!(listing(dir.path()), names(&["f.csv", "p.csv"]));
}

#[test]
fn coils_file_round_trips_through_field() {
    let dir = tempdir();
    fs::write(dir.path().join("p.csv"), POINTS).unwrap();
    let json = stdout_of(twotail(dir.path()).args(["coils", "--time-s", "0.1", "--freq", "2"]));
    assert!(
        json.contains("\"center_mm\"")
            && json.contains("60.0")
            && json.contains("1.9025104324172932"),
        "{json}"
    );
    fs::write(dir.path().join("c.json"), &json).unwrap();
    twotail(dir.path())
        .args([
            "field", "--coils", "c.json", "--points", "p.csv", "--out", "a.csv",
        ])
        .assert()
        .success();
    twotail(dir.path())
        .args([
            "field", "--points", "p.csv", "--out", "b.csv", "--time-s", "0.1", "--freq", "2",
        ])
        .assert()
        .success();
    assert_eq!(
        fs::read(dir.path().join("a.csv")).unwrap(),
        fs::read(dir.path().join("b.csv")).unwrap()
    );
}

#[test]
fn layouts_warn_of_intersecting_windings_and_winding_models_agree() {
    let dir = tempdir();
    fs::write(dir.path().join("p.csv"), POINTS).unwrap();
    let out = twotail(dir.path())
        .args(["coils", "--layout", "air-core-compact"])
        .assert()
        .success()
        .get_output()
        .clone();
    let (json, stderr) = (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    );
    assert!(
        json.contains("51.94") && json.contains("\"core_gain\": 1.0"),
        "{json}"
    );
    for pair in ["A and B", "A and D", "B and C", "C and D"] {
        assert!(
            stderr.contains(&format!("coils {pair} intersect")),
            "{stderr}"
        );
    }
    let out = twotail(dir.path())
        .arg("coils")
        .assert()
        .success()
        .get_output()
        .clone();
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let centre = |winding: &str| -> f64 {
        let out = format!("{winding}.csv");
        twotail(dir.path())
            .args([
                "field",
                "--points",
                "p.csv",
                "--out",
                &out,
                "--winding",
                winding,
            ])
            .assert()
            .success();
        let text = fs::read_to_string(dir.path().join(&out)).unwrap();
        let row: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        row[3].hypot(row[4]).hypot(row[5])
    };
    let (turns, pack) = (centre("turns"), centre("pack"));
    assert!((turns / 18.0 - 1.0).abs() < 1e-14, "{turns}");
    assert!((pack / turns - 1.0 - 6.7e-5).abs() < 0.3e-5, "{pack}");
    // The pack's map with its defaults: grid points fall on the windings' surfaces.
    twotail(dir.path())
        .args(["field-map", "--winding", "pack", "--out", "pack.svg"])
        .assert()
        .success();
    // A point on coil A's far end face (x = 100 mm) is in the winding, for the pack.
    rejected(
        &[
            "field",
            "--points",
            "p.csv",
            "--out",
            "f.csv",
            "--winding",
            "pack",
        ],
        &[("p.csv", "x_mm,y_mm,z_mm\n100,15,0\n")],
        &["coil A", "winding"],
    );
    rejected(
        &["field", "--points", "p.csv", "--out", "p.csv"],
        &[("p.csv", POINTS)],
        &["--out", "--points"],
    );
    rejected(
        &["coils", "--freq", "1e6", "--time-s", "1e303"],
        &[],
        &["--time-s", "overflows"],
    );
    rejected(
        &["simulate", "--freq", "2", "--layout", "iron-core"],
        &[],
        &["--layout", "the drive coils"],
    );
    let three = r#"{"coils": [{"name": "A", "center_mm": [50, 0, 0], "axis": [1, 0, 0], "inner_radius_mm": 10,
        "outer_radius_mm": 20, "length_mm": 80, "layers": 2, "turns_per_layer": 10, "current_a": 1}]}"#;
    rejected(
        &[
            "simulate", "--freq", "2", "--drive", "coils", "--coils", "c.json",
        ],
        &[("c.json", three)],
        &["c.json", "number of coils", "A, B, C and D"],
    );
}

#[test]
fn bad_field_input_exits_2_and_writes_nothing() {
    let coil = |inner: &str, outer: &str, layers: &str| {
        format!(
            r#"{{"coils": [{{"name": "A", "center_mm": [50, 0, 0], "axis": [1, 0, 0], "inner_radius_mm": {inner},
            "outer_radius_mm": {outer}, "length_mm": 80, "layers": {layers}, "turns_per_layer": 10, "current_a": 1}}]}}"#
        )
    };
    let args = [
        "field", "--coils", "c.json", "--points", "p.csv", "--out", "f.csv",
    ];
    rejected(
        &args,
        &[
            ("c.json", &coil("10", "20", "2")),
            ("p.csv", "x_mm,y_mm\n0,0\n"),
        ],
        &["z_mm"],
    );
    rejected(
        &args,
        &[("c.json", &coil("-1", "20", "2")), ("p.csv", POINTS)],
        &["coil A", "inner_radius"],
    );
    rejected(
        &args,
        &[("c.json", &coil("30", "20", "2")), ("p.csv", POINTS)],
        &["coil A", "outer_radius"],
    );
    rejected(
        &args,
        &[("c.json", &coil("10", "20", "0")), ("p.csv", POINTS)],
        &["coil A", "layers"],
    );
    rejected(
        &args,
        &[
            ("c.json", "{\"coils\": [], \"extra\": 1}"),
            ("p.csv", POINTS),
        ],
        &["unknown field"],
    );
    rejected(
        &args,
        &[
            ("c.json", &coil("10", "20", "2")),
            ("p.csv", "x_mm,y_mm,z_mm\n1,x,3\n"),
        ],
        &["line 2", "not a number"],
    );
    // A point on a wire: a single loop of radius 10 mm through (50, 10, 0) mm.
    let single = r#"{"coils": [{"name": "L", "center_mm": [50, 0, 0], "axis": [1, 0, 0], "inner_radius_mm": 10,
        "outer_radius_mm": 10, "length_mm": 0, "layers": 1, "turns_per_layer": 1, "current_a": 1}]}"#;
    rejected(
        &args,
        &[("c.json", single), ("p.csv", "x_mm,y_mm,z_mm\n50,10,0\n")],
        &["on the wire"],
    );
    rejected(
        &[
            "field", "--coils", "c.json", "--points", "p.csv", "--out", "f.csv", "--time-s", "1",
        ],
        &[("c.json", &coil("10", "20", "2")), ("p.csv", POINTS)],
        &["--coils", "applies to a layout only"],
    );
    let field = ["field", "--points", "p.csv", "--out", "f.csv"];
    let with = |extra: &[&'static str]| [&field[..], extra].concat();
    rejected(
        &with(&["--winding", "pack", "--tolerance", "0"]),
        &[("p.csv", POINTS)],
        &["--tolerance", "[1e-14, 1e-3]"],
    );
    rejected(
        &with(&["--tolerance", "1e-8"]),
        &[("p.csv", POINTS)],
        &["--tolerance", "winding pack"],
    );
    rejected(
        &with(&["--coils", "c.json", "--layout", "iron-core"]),
        &[("c.json", &coil("10", "20", "2")), ("p.csv", POINTS)],
        &["--layout", "cannot be used with"],
    );
    rejected(
        &with(&["--layout", "round"]),
        &[("p.csv", POINTS)],
        &["--layout", "iron-core"],
    );
    rejected(
        &with(&["--winding", "wire"]),
        &[("p.csv", POINTS)],
        &["--winding", "pack"],
    );
    // The winding pack has no field inside a winding: coil A's spans 50 +- 40 mm, 10-20 mm off its axis.
    rejected(
        &with(&["--coils", "c.json", "--winding", "pack"]),
        &[
            ("c.json", &coil("10", "20", "2")),
            ("p.csv", "x_mm,y_mm,z_mm\n50,15,0\n"),
        ],
        &["coil A", "winding"],
    );
    rejected(&["coils", "--freq", "-1"], &[], &["--freq"]);
}

#[test]
fn field_map_draws_both_pictures() {
    let dir = tempdir();
    twotail(dir.path())
        .args([
            "field-map",
            "--resolution",
            "21",
            "--out",
            "m.svg",
            "--period-plot",
            "p.png",
            "--freq",
            "5",
        ])
        .assert()
        .success();
    let svg = fs::read_to_string(dir.path().join("m.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("x (mm)") && svg.contains("|B|"));
    assert!(
        fs::read(dir.path().join("p.png"))
            .unwrap()
            .starts_with(b"\x89PNG\r\n\x1a\n")
    );
    assert_eq!(listing(dir.path()), names(&["m.csv", "m.svg", "p.png"]));
    rejected(
        &["field-map", "--out", "m.txt"],
        &[],
        &["--out", ".svg or .png"],
    );
    rejected(
        &["field-map", "--resolution", "1"],
        &[],
        &["--resolution", "[2, 2000]"],
    );
    rejected(&["field-map", "--extent-mm", "-5"], &[], &["--extent-mm"]);
    rejected(&["field-map", "--plane", "xw"], &[], &["--plane"]);
    rejected(
        &["field-map", "--out", "a.svg", "--period-plot", "./a.svg"],
        &[],
        &["--period-plot", "is also the output --out"],
    );
}

// ---------------------------------------------------------------- simulate

#[test]
fn simulate_writes_trajectory_shapes_and_summary() {
    let dir = tempdir();
    let out = stdout_of(twotail(dir.path()).args([
        "simulate",
        "--freq",
        "4",
        "--segments",
        "8",
        "--periods",
        "2",
        "--out",
        "t.csv",
        "--shapes",
        "s.csv",
        "--summary",
        "j.json",
    ]));
    assert!(out.contains("mean velocity"), "{out}");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("j.json")).unwrap()).unwrap();
    assert_eq!(summary["periods"], 2);
    let u = summary["mean_velocity_um_s"].as_f64().unwrap();
    let steady = summary["steady_velocity_um_s"].as_f64().unwrap();
    // At 4 Hz the default robot still swims forward, a little slower than the linear model says.
    assert!(u > 0.0 && u < steady, "{u} vs {steady}");
    assert!(summary["steps"].as_u64().unwrap() > 0);
    let traj = fs::read_to_string(dir.path().join("t.csv")).unwrap();
    assert!(traj.starts_with("time_s,x_um,y_um,head_angle_rad\n"));
    let shapes = fs::read_to_string(dir.path().join("s.csv")).unwrap();
    // 16 instants x 2 tails x 9 nodes.
    assert_eq!(shapes.lines().count(), 1 + 16 * 2 * 9);
    assert_eq!(listing(dir.path()), names(&["j.json", "s.csv", "t.csv"]));
    rejected(
        &["simulate", "--freq", "-1"],
        &[],
        &["--freq", "[1e-6, 1e4]"],
    );
    rejected(
        &["simulate", "--freq", "2", "--segments", "1"],
        &[],
        &["--segments"],
    );
    rejected(
        &["simulate", "--freq", "2", "--ratio", "0.5"],
        &[],
        &["--ratio", "tails.ratio"],
    );
    rejected(
        &["simulate", "--freq", "2", "--periods", "0"],
        &[],
        &["--periods"],
    );
}

#[test]
fn nonlinear_sweep_and_reversal_run() {
    let dir = tempdir();
    twotail(dir.path())
        .args([
            "sweep",
            "--model",
            "nonlinear",
            "--segments",
            "8",
            "--ratio",
            "1.5",
            "--freq",
            "3,6",
            "--out",
            "n.csv",
            "--no-plot",
        ])
        .assert()
        .success();
    let text = fs::read_to_string(dir.path().join("n.csv")).unwrap();
    assert!(text.starts_with(SWEEP_HEADER_PREFIX));
    assert_eq!(text.lines().count(), 3);
    let out = stdout_of(twotail(dir.path()).args([
        "reversal",
        "--model",
        "nonlinear",
        "--segments",
        "8",
        "--ratio",
        "1.5",
        "--freq",
        "3,6",
    ]));
    assert!(
        out.contains("time-domain model") && out.contains("4.3"),
        "{out}"
    );
    rejected(
        &["sweep", "--model", "nonlinear", "--segments", "1"],
        &[],
        &["--segments"],
    );
}

#[test]
fn simulate_a_schedule_forward_and_back() {
    let dir = tempdir();
    fs::write(
        dir.path().join("s.csv"),
        "duration_s,frequency_hz,omega_z_rad\n2,2,0\n1,10,0\n",
    )
    .unwrap();
    twotail(dir.path())
        .args([
            "simulate",
            "--schedule",
            "s.csv",
            "--segments",
            "8",
            "--summary",
            "j.json",
            "--out",
            "t.csv",
        ])
        .assert()
        .success();
    let j: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("j.json")).unwrap()).unwrap();
    let segs = j["segments"].as_array().unwrap();
    assert!(segs[0]["mean_velocity_um_s"].as_f64().unwrap() > 0.0);
    assert!(segs[1]["mean_velocity_um_s"].as_f64().unwrap() < 0.0);
    assert!(
        segs[1]["max_heading_deviation_rad"].as_f64().unwrap() < 0.5,
        "no U-turn"
    );
    rejected(
        &["simulate", "--schedule", "s.csv"],
        &[("s.csv", "duration_s,frequency_hz,omega_z_rad\n-1,2,0\n")],
        &["duration_s"],
    );
    rejected(
        &["simulate", "--schedule", "s.csv", "--freq", "2"],
        &[("s.csv", "duration_s,frequency_hz,omega_z_rad\n1,2,0\n")],
        &["--freq"],
    );
}

#[test]
fn simulate_with_the_coil_drive_is_close_to_the_ideal_drive() {
    let dir = tempdir();
    let run = |drive: &str, name: &str| {
        twotail(dir.path())
            .args([
                "simulate",
                "--freq",
                "3",
                "--segments",
                "8",
                "--drive",
                drive,
                "--summary",
                name,
            ])
            .assert()
            .success();
        let j: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.path().join(name)).unwrap()).unwrap();
        j["mean_velocity_um_s"].as_f64().unwrap()
    };
    let (ideal, coils) = (run("ideal", "i.json"), run("coils", "c.json"));
    // The same centre field; the coils add their small non-uniformity and gradient force.
    assert!(
        ideal != coils && (coils / ideal - 1.0).abs() < 0.01,
        "{ideal} vs {coils}"
    );
    // A schedule in the coil field: forward, then back.
    fs::write(
        dir.path().join("s.csv"),
        "duration_s,frequency_hz,omega_z_rad\n2,2,0\n1,10,0\n",
    )
    .unwrap();
    twotail(dir.path())
        .args([
            "simulate",
            "--schedule",
            "s.csv",
            "--segments",
            "8",
            "--drive",
            "coils",
            "--summary",
            "k.json",
        ])
        .assert()
        .success();
    let j: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("k.json")).unwrap()).unwrap();
    let segs = j["segments"].as_array().unwrap();
    assert!(segs[0]["mean_velocity_um_s"].as_f64().unwrap() > 0.0);
    assert!(segs[1]["mean_velocity_um_s"].as_f64().unwrap() < 0.0);
}

#[test]
fn simulate_draws_the_strobe() {
    let dir = tempdir();
    twotail(dir.path())
        .args([
            "simulate",
            "--freq",
            "4",
            "--segments",
            "8",
            "--plot",
            "s.svg",
        ])
        .assert()
        .success();
    let svg = fs::read_to_string(dir.path().join("s.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("trajectory") && svg.contains("x (µm)"));
    assert_eq!(listing(dir.path()), names(&["s.svg"]));
    rejected(
        &["simulate", "--freq", "4", "--plot", "s.txt"],
        &[],
        &["--plot", ".svg or .png"],
    );
}

// ---------------------------------------------------------------- indent

#[test]
fn indent_recovers_the_synthetic_moduli() {
    let dir = tempdir();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/indentation");
    let mut args: Vec<String> = vec!["indent".into(), "--curve".into()];
    let mut files: Vec<PathBuf> = fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 8);
    args.extend(files.iter().map(|p| p.display().to_string()));
    args.extend([
        "--out".into(),
        "e.csv".into(),
        "--robot-out".into(),
        "r.json".into(),
    ]);
    let out = stdout_of(twotail(dir.path()).args(&args));
    assert!(out.contains("(mean +- sd, n = 8)"), "{out}");
    let csv = fs::read_to_string(dir.path().join("e.csv")).unwrap();
    assert!(csv.starts_with("file,stiffness_n_m,contact_depth_nm,contact_area_um2,reduced_modulus_pa,youngs_modulus_pa,hardness_pa"));
    // Each file's first line carries its true modulus.
    for (line, file) in csv.lines().skip(1).zip(&files) {
        let got: f64 = line.split(',').nth(5).unwrap().parse().unwrap();
        let head = fs::read_to_string(file).unwrap();
        let truth: f64 = head
            .lines()
            .next()
            .unwrap()
            .split("sample modulus ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .trim_end_matches(';')
            .parse()
            .unwrap();
        assert!(
            (got / truth - 1.0).abs() < 0.02,
            "{}: {got} vs {truth}",
            file.display()
        );
    }
    // One picture per curve.
    fs::create_dir(dir.path().join("pics")).unwrap();
    twotail(dir.path())
        .args([
            "indent",
            "--curve",
            &files[0].display().to_string(),
            "--plot",
            "pics",
        ])
        .assert()
        .success();
    let svg = fs::read_to_string(dir.path().join("pics/synthetic_01.svg")).unwrap();
    assert!(svg.contains("depth (nm)") && svg.contains("load (µN)"));
    let robot = Robot::from_file(&dir.path().join("r.json")).unwrap();
    assert!((robot.tails.youngs_modulus_pa / 0.58e9 - 1.0).abs() < 0.03);
    rejected(
        &["indent", "--curve", "c.csv"],
        &[("c.csv", "depth_nm,load_un\n0,0\n10,5\n20,9\n")],
        &["c.csv", "at least"],
    );
    rejected(
        &["indent", "--curve", "c.csv"],
        &[("c.csv", "depth_nm,load\n0,0\n")],
        &["c.csv", "load_un"],
    );
    rejected(
        &["indent", "--curve", "c.csv", "--tip-radius-um", "-1"],
        &[("c.csv", "depth_nm,load_un\n0,0\n")],
        &["--tip-radius-um"],
    );
}

#[test]
fn a_model_flag_the_chosen_model_does_not_use_is_refused() {
    // The time-domain tails are Euler-Bernoulli: Timoshenko-Rayleigh is
    // refused, not silently ignored; segments mean nothing to the steady model.
    rejected(
        &[
            "sweep",
            "--model",
            "nonlinear",
            "--beam",
            "timoshenko-rayleigh",
        ],
        &[],
        &["--beam", "euler-bernoulli", "model steady"],
    );
    rejected(
        &["reversal", "--segments", "20", "--ratio", "1.5"],
        &[],
        &["--segments", "model nonlinear"],
    );
    rejected(
        &[
            "fit",
            "--model",
            "nonlinear",
            "--beam",
            "timoshenko-rayleigh",
        ],
        &[],
        &["--beam"],
    );
}

// ------------------------------------------------- inputs and outputs

/// The arguments, the files in the folder and what stderr must say.
type Case<'a> = (&'a [&'a str], &'a [(&'a str, &'a str)], &'a [&'a str]);

#[test]
fn no_output_replaces_an_input_or_another_output() {
    let robot = twotail::Robot::default().to_json();
    let curve = "depth_nm,load_un\n0,0\n";
    let cases: [Case; 9] = [
        (
            &[
                "sweep",
                "--config",
                "r.json",
                "--out",
                "r.json",
                "--no-plot",
            ],
            &[("r.json", &robot)],
            &["--out", "--config"],
        ),
        (
            &["reversal", "--config", "./r.json", "--out", "r.json"],
            &[("r.json", &robot)],
            &["--out", "--config"],
        ),
        (
            &[
                "simulate",
                "--freq",
                "5",
                "--out",
                "a.csv",
                "--summary",
                "./a.csv",
            ],
            &[],
            &["--summary", "--out"],
        ),
        (
            &[
                "simulate", "--freq", "5", "--config", "r.json", "--plot", "r.json",
            ],
            &[("r.json", &robot)],
            &["--plot"],
        ),
        (
            &["field", "--points", "p.csv", "--out", "p.csv"],
            &[("p.csv", "x_mm,y_mm,z_mm\n0,0,0\n")],
            &["--out", "--points"],
        ),
        (
            &["fit", "--reversals", "v.csv", "--out", "v.csv"],
            &[("v.csv", "ratio,reversal_hz,sd_hz\n")],
            &["--out", "--reversals"],
        ),
        (
            &["indent", "--curve", "c.csv", "--out", "c.csv"],
            &[("c.csv", curve)],
            &["--out", "--curve"],
        ),
        (
            &[
                "sweep",
                "--out",
                "x.csv",
                "--no-plot",
                "--config",
                "x.csv.provenance.json",
            ],
            &[("x.csv.provenance.json", &robot)],
            &["provenance", "--config"],
        ),
        (
            &["sweep", "--out", "-", "--no-plot"],
            &[],
            &["'-'", "standard output"],
        ),
    ];
    for (args, files, needles) in cases {
        rejected(args, files, needles);
    }
    rejected(
        &["sweep", "--out", "/dev/null", "--no-plot"],
        &[],
        &["a device"],
    );
}

#[test]
fn a_merge_never_writes_into_its_parts_folders() {
    let dir = tempdir();
    let p = dir.path();
    twotail(p)
        .args(["sweep", "--ratio", "1.5", "--freq", "2,3", "--no-plot"])
        .args(["--out", "s.csv", "--shard", "0/2"])
        .assert()
        .success();
    let manifest = fs::read(p.join("s.csv.parts/manifest.json")).unwrap();
    for out in [
        "s.csv.parts/manifest.json",
        "s.csv.parts/x.csv",
        "./s.csv.parts/../s.csv.parts/y.csv",
    ] {
        twotail(p)
            .args(["merge", "--parts", "s.csv.parts", "--out", out, "--no-plot"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("inside the folder --parts"));
    }
    assert_eq!(
        fs::read(p.join("s.csv.parts/manifest.json")).unwrap(),
        manifest
    );
}

#[test]
fn oversized_grids_and_input_files_are_refused_at_once() {
    let started = std::time::Instant::now();
    let e = rejected(
        &[
            "sweep",
            "--ratio",
            "1:2:100000",
            "--freq",
            "1:20:100000",
            "--no-plot",
        ],
        &[],
        &[
            "10000000000 points",
            "limit of 50000000",
            "h of one thread",
            "GB of CSV",
        ],
    );
    assert!(e.contains("grid points"), "{e}");
    assert!(started.elapsed().as_secs() < 10, "refused at once");
    rejected(
        &["sweep", "--config", "/dev/zero", "--no-plot"],
        &[],
        &["/dev/zero", "more than 268435456 bytes"],
    );
}

#[test]
fn an_output_never_replaces_a_groups_file_and_errors_name_the_flag_given() {
    let groups = "ratio,reversal_hz,sd_hz,ratio_sd\n1.5,8,1,0.02\n";
    rejected(
        &[
            "uncertainty",
            "--samples",
            "20",
            "--out",
            ".",
            "--groups",
            "samples.csv",
        ],
        &[("samples.csv", groups)],
        &["--out", "is also the input --groups"],
    );
    // The picture beside a missing folder's output: the output is at fault.
    rejected(
        &["fit", "--no-loo", "--out", "nodir/r.json"],
        &[],
        &["--out", "nodir"],
    );
    rejected(
        &["fit", "--out", "r.svg"],
        &[],
        &["--out", "r.svg", "its picture"],
    );
    rejected(
        &["uncertainty", "--samples", "20", "--out", "nodir/u"],
        &[],
        &["--out", "nodir"],
    );
    for flag in [["--parts", "pp"], ["--keep-parts", ""]] {
        let args: Vec<&str> = ["reversal", "--ratio", "1.5", "--freq", "1:20:20"]
            .into_iter()
            .chain(flag.into_iter().filter(|a| !a.is_empty()))
            .collect();
        rejected(&args, &[], &[flag[0], "needs --out"]);
    }
    rejected(
        &["compare", "--models", "steady", "--segments", "1"],
        &[],
        &["segments", "1"],
    );
    rejected(
        &[
            "fit",
            "--bound",
            "radius_um=1:3",
            "--bound",
            "radius_um=2:3",
        ],
        &[],
        &["--bound", "bounded twice"],
    );
}

#[test]
fn a_single_frequency_reversal_search_and_a_fitted_ratio_are_refused() {
    rejected(
        &["reversal", "--ratio", "1.2:2:5", "--freq", "5"],
        &[],
        &["--freq", "at least two frequencies"],
    );
    rejected(
        &["fit", "--no-loo", "--fit", "ratio"],
        &[],
        &["--fit", "ratio cannot be fitted"],
    );
}

#[test]
fn a_negative_number_is_a_value_the_library_checks() {
    // Parsed as the option's value, not as a flag: the range check names it.
    let files = [("p.csv", "x_mm,y_mm,z_mm\n0,0,0\n")];
    let field = ["field", "--points", "p.csv", "--out", "f.csv"];
    let imax = [&field[..], &["--imax-a", "-1"]].concat();
    rejected(&imax, &files, &["--imax-a", "-1", "(0, 1e6]"]);
    let tip = ["indent", "--curve", "c.csv", "--tip-poisson", "-2"];
    rejected(&tip, &[], &["--tip-poisson", "-2", "(-1, 0.5]"]);
    rejected(
        &["uncertainty", "--samples", "-3"],
        &[],
        &["--samples", "-3"],
    );
}

#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    // `twotail reversal ... | head -1`: the table (about 500 kB) outgrows
    // the pipe, whose reader has gone after one line.
    use std::io::BufRead;
    let dir = tempdir();
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin!("twotail"))
        .args(["reversal", "--ratio", "1:2:20000", "--freq", "1:20:5"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    let stdout = child.stdout.take().unwrap();
    std::io::BufReader::new(stdout)
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("reversal frequencies"), "{first}");
    let done = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_byte_order_mark_before_a_robot_file_is_skipped() {
    let dir = tempdir();
    let text = format!("\u{feff}{}", Robot::default().to_json());
    fs::write(dir.path().join("bom.json"), text).unwrap();
    let printed = stdout_of(twotail(dir.path()).args(["params", "bom.json"]));
    assert_eq!(Robot::from_json(&printed).unwrap(), Robot::default());
}

#[test]
fn a_standard_deviation_must_be_positive_and_says_so() {
    let files = [("r.csv", "ratio,reversal_hz,sd_hz\n1.5,5,-1\n")];
    rejected(
        &["fit", "--reversals", "r.csv"],
        &files,
        &["sd_hz", "a value > 0"],
    );
    let zero = [("r.csv", "ratio,reversal_hz,sd_hz\n1.5,5,0\n")];
    rejected(
        &["compare", "--reversals", "r.csv"],
        &zero,
        &["sd_hz", "a value > 0"],
    );
}

#[test]
fn a_heading_has_a_range() {
    let files = [("p.csv", "x_mm,y_mm,z_mm\n0,0,0\n")];
    let field = [
        "field",
        "--points",
        "p.csv",
        "--out",
        "f.csv",
        "--omega-z-rad",
        "1e300",
    ];
    rejected(&field, &files, &["omega-z-rad", "[-1e3, 1e3]"]);
    let schedule = [("s.csv", "duration_s,frequency_hz,omega_z_rad\n1,5,2e3\n")];
    let simulate = ["simulate", "--schedule", "s.csv"];
    rejected(
        &simulate,
        &schedule,
        &["schedule row 1: omega_z_rad", "[-1e3, 1e3]"],
    );
}

#[test]
fn a_band_of_three_numbers_is_refused_by_its_length() {
    let mut robot: serde_json::Value = serde_json::from_str(&Robot::default().to_json()).unwrap();
    robot["drive"]["band_hz"] = serde_json::json!([1.0, 20.0, 30.0]);
    let text = robot.to_string();
    let files = [("b.json", text.as_str())];
    rejected(
        &["params", "b.json"],
        &files,
        &["drive.band_hz", "expected two numbers [low, high], got 3"],
    );
}

/// `twotail uncertainty --vary VARY --samples 10 --out u` in `dir`: what it prints.
fn ten_samples_into_u(dir: &Path, vary: &str) -> String {
    let args = [
        "uncertainty",
        "--vary",
        vary,
        "--samples",
        "10",
        "--out",
        "u",
    ];
    stdout_of(twotail(dir).args(args))
}

#[test]
fn uncertainty_says_which_histograms_it_drew() {
    let dir = tempdir();
    let run = |vary: &str| ten_samples_into_u(dir.path(), vary);
    // A soft tail reverses below the band: no histogram, and none claimed.
    let none = run("youngs_modulus_pa=1e6:1e5");
    assert!(
        none.contains("wrote u/samples.csv, summary.csv and summary.json (no histogram"),
        "{none}"
    );
    let one = run("youngs_modulus_pa=0.58e9:0.05e9");
    assert!(one.contains("summary.json and 1 histogram\n"), "{one}");
    assert!(dir.path().join("u/reversal_all.svg").is_file());
}

#[test]
fn a_field_map_of_coils_without_current_is_refused() {
    let dir = tempdir();
    let text = stdout_of(twotail(dir.path()).arg("coils"));
    let mut coils: serde_json::Value = serde_json::from_str(&text).unwrap();
    for c in coils["coils"].as_array_mut().unwrap() {
        c["current_a"] = serde_json::json!(0.0);
    }
    let text = coils.to_string();
    let files = [("c0.json", text.as_str())];
    let args = ["field-map", "--coils", "c0.json", "--out", "m.svg"];
    rejected(&args, &files, &["--coils", "every coil carries 0 A"]);
}

/// `field-map` writes its data beside its picture, and each row is the
/// library's field at that point.
#[test]
fn a_field_map_writes_its_data_the_field_at_each_point() {
    use twotail::magnet::instant::{CoilSource, DriveSettings};
    let dir = tempdir();
    let args = ["field-map", "--resolution", "7", "--out", "m.png"];
    let wrote = stdout_of(twotail(dir.path()).args(args));
    assert_eq!(wrote, "wrote m.png and its data m.csv\n");
    let text = fs::read_to_string(dir.path().join("m.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_mm,y_mm,z_mm,bx_mt,by_mt,bz_mt,b_mt"));
    let rows: Vec<Vec<Option<f64>>> = lines
        .map(|l| l.split(',').map(|c| c.parse().ok()).collect())
        .collect();
    assert_eq!(rows.len(), 49);
    let with_field: Vec<&Vec<Option<f64>>> = rows.iter().filter(|r| r[3].is_some()).collect();
    assert!(
        with_field.len() > 30,
        "{} points with a field",
        with_field.len()
    );
    let points = with_field
        .iter()
        .map(|r| nalgebra::Vector3::new(r[0].unwrap(), r[1].unwrap(), r[2].unwrap()) / 1e3)
        .collect();
    let request = twotail::study::field::FieldRequest {
        source: CoilSource::default().driven_by(&DriveSettings::default()),
        points,
        tolerance: None,
    };
    let (field, _) = request.compute().unwrap().flat();
    for (k, r) in with_field.iter().enumerate() {
        let b: Vec<f64> = (0..3).map(|i| r[3 + i].unwrap()).collect();
        for i in 0..3 {
            let want = field[3 * k + i];
            assert!(
                (b[i] - want).abs() <= 1e-12 * want.abs().max(1e-3),
                "{r:?} vs {want}"
            );
        }
        let norm = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
        assert!((r[6].unwrap() - norm).abs() <= 1e-12 * norm, "{r:?}");
    }
}

#[test]
fn a_rerun_that_draws_no_picture_leaves_no_stale_one() {
    let dir = tempdir();
    let steer = |ratio: &str, short: &str| {
        let args = [
            "design",
            "steer",
            "--ratio",
            ratio,
            "--short-um",
            short,
            "--out",
            "d",
        ];
        stdout_of(twotail(dir.path()).args(args))
    };
    steer("1.2:2:4", "150:250:3");
    let picture = dir.path().join("d/design_steering.svg");
    assert!(picture.is_file());
    // One candidate makes no pair: the earlier pair's picture must go.
    assert!(steer("1.5", "200").contains("no pair found"));
    assert!(!picture.exists());
    assert!(dir.path().join("d/design_steering.json").is_file());
    // A Monte Carlo whose samples no longer reverse in the band.
    let unc = |vary: &str| ten_samples_into_u(dir.path(), vary);
    unc("youngs_modulus_pa=0.58e9:0.05e9");
    let histogram = dir.path().join("u/reversal_all.svg");
    assert!(histogram.is_file());
    unc("youngs_modulus_pa=1e6:1e5");
    assert!(!histogram.exists());
}

#[test]
fn a_provenance_record_is_named_after_its_flag() {
    let robot = Robot::default().to_json();
    let files = [("r.csv.provenance.json", robot.as_str())];
    let args = [
        "reversal",
        "--ratio",
        "1.5",
        "--config",
        "r.csv.provenance.json",
        "--out",
        "r.csv",
    ];
    rejected(
        &args,
        &files,
        &["--out's provenance record", "is also the input --config"],
    );
}
