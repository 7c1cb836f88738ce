//! Verification of the nonlocal hydrodynamics (`hydro::nonlocal`) against
//! exact resistances: the prolate spheroid (Chwang & Wu 1975), the sphere,
//! the sphere near a wall (Faxen; Brenner 1961), distant bodies and the
//! slender-body limit of a filament (paper Eq. 3). `docs/verification.md`
//! gives the table; the heavy cases are ignored tests, run for releases.

use nalgebra::{Matrix6, Vector3};
use std::f64::consts::PI;
use twotail::Robot;
use twotail::beam::BeamModel;
use twotail::hydro::nonlocal::{
    Body, Filament, Fluid, Geometry, HeadResolution, Mobility, Spheroid,
};
use twotail::hydro::{RftCoefficients, SpheroidResistance, wall};
use twotail::reference::brenner_normal_factor;
use twotail::swim::discrete::{DiscreteModel, Resolution};

const MU: f64 = 0.95;

fn spheroid(a: f64, b: f64, height: f64) -> Body {
    Body::Spheroid(Spheroid {
        center: Vector3::new(0.0, 0.0, height),
        axis: Vector3::x(),
        semi_major: a,
        semi_minor: b,
    })
}

fn resistance(
    bodies: Vec<Body>,
    wall: bool,
    reference: Vector3<f64>,
    head: &HeadResolution,
) -> Matrix6<f64> {
    let fluid = Fluid {
        viscosity: MU,
        wall,
    };
    let mobility = Mobility::new(&Geometry { bodies }, &fluid, head).unwrap();
    mobility.rigid_resistance(&reference, None)
}

/// Largest relative error of `(along, across, rotation about z)` against
/// Chwang and Wu, with the resolution `head`.
fn spheroid_error(aspect: f64, head: &HeadResolution) -> f64 {
    let (a, b) = (40e-6, 40e-6 / aspect);
    let z = resistance(vec![spheroid(a, b, 0.0)], false, Vector3::zeros(), head);
    let exact = SpheroidResistance::new(a, b, MU).unwrap();
    let errors = [
        z[(0, 0)] / exact.axial - 1.0,
        z[(1, 1)] / exact.transverse - 1.0,
        z[(2, 2)] / exact.transverse - 1.0,
        z[(5, 5)] / exact.rotation - 1.0,
        z[(4, 4)] / exact.rotation - 1.0,
        z[(3, 3)] / exact.axial_rotation - 1.0,
    ];
    let largest = errors.iter().fold(0.0_f64, |m, e| m.max(e.abs()));
    eprintln!("aspect {aspect}: relative errors {errors:?}, largest {largest:.1e}");
    largest
}

#[test]
fn the_sphere_has_stokes_drag_and_torque() {
    let a = 12.5e-6;
    let z = resistance(
        vec![spheroid(a, a, 0.0)],
        false,
        Vector3::zeros(),
        &HeadResolution::default(),
    );
    for i in 0..3 {
        assert!(
            (z[(i, i)] / (6.0 * PI * MU * a) - 1.0).abs() < 1e-4,
            "{i}: {}",
            z[(i, i)]
        );
        let rotation = z[(i + 3, i + 3)] / (8.0 * PI * MU * a.powi(3));
        assert!((rotation - 1.0).abs() < 1e-4, "{i}: {rotation}");
    }
    // No coupling of translation and rotation for a body centred at the origin.
    let coupling = z.fixed_view::<3, 3>(0, 3).abs().max() / (6.0 * PI * MU * a * a);
    assert!(coupling < 1e-6, "{coupling}");
}

#[test]
fn spheroids_of_aspect_3_and_10_match_chwang_and_wu() {
    for (aspect, bound) in [(3.2, 1e-3), (10.0, 1e-3)] {
        let error = spheroid_error(aspect, &HeadResolution::default());
        assert!(error < bound, "aspect {aspect}: {error}");
    }
}

#[test]
fn the_head_converges_with_its_rings() {
    // Coarser heads are worse: the error falls with resolution.
    let coarse = HeadResolution {
        rings_per_aspect: 4.0,
        ..HeadResolution::default()
    };
    let (e4, e8) = (
        spheroid_error(3.2, &coarse),
        spheroid_error(3.2, &HeadResolution::default()),
    );
    assert!(e8 < e4 / 5.0, "{e4} {e8}");
}

#[test]
#[ignore = "heavy: a 9,600-unknown system; run for the closing note"]
fn spheroids_of_aspect_30_and_100_match_chwang_and_wu() {
    let head = HeadResolution {
        points_per_ring: 4,
        ..HeadResolution::default()
    };
    for aspect in [30.0, 100.0] {
        let error = spheroid_error(aspect, &head);
        eprintln!("aspect {aspect}: largest relative error {error:.2e}");
        assert!(error < 0.01, "aspect {aspect}: {error}");
    }
}

/// The sphere's wall factors `(parallel, normal, rotation about the normal)`
/// at `h / a`.
fn sphere_wall_factors(gap_ratio: f64, head: &HeadResolution) -> [f64; 3] {
    let a = 10e-6;
    let center = Vector3::new(0.0, 0.0, gap_ratio * a);
    let z = resistance(vec![spheroid(a, a, gap_ratio * a)], true, center, head);
    [
        z[(0, 0)] / (6.0 * PI * MU * a),
        z[(2, 2)] / (6.0 * PI * MU * a),
        z[(5, 5)] / (8.0 * PI * MU * a.powi(3)),
    ]
}

#[test]
fn a_sphere_near_a_wall_matches_faxen_and_brenner() {
    for ratio in [3.0, 5.0, 10.0] {
        let [parallel, normal, _] = sphere_wall_factors(ratio, &HeadResolution::default());
        let faxen = wall::translation_factor(1.0 / ratio);
        let brenner = brenner_normal_factor(ratio);
        eprintln!(
            "h/a {ratio}: parallel {parallel:.6} (Faxen {faxen:.6}), normal {normal:.6} (Brenner {brenner:.6})"
        );
        assert!(
            (parallel / faxen - 1.0).abs() < 0.01,
            "h/a {ratio}: {parallel} vs {faxen}"
        );
        assert!(
            (normal / brenner - 1.0).abs() < 0.01,
            "h/a {ratio}: {normal} vs {brenner}"
        );
    }
}

#[test]
#[ignore = "heavy: the closest gaps need the finest heads; run for the closing note"]
fn a_sphere_close_to_a_wall_matches_faxen_and_brenner() {
    let fine = HeadResolution {
        min_rings: 32,
        points_per_ring: 12,
        ..HeadResolution::default()
    };
    for ratio in [2.0, 1.5431] {
        let [parallel, normal, rotation] = sphere_wall_factors(ratio, &fine);
        let faxen = wall::translation_factor(1.0 / ratio);
        let brenner = brenner_normal_factor(ratio);
        eprintln!(
            "h/a {ratio}: parallel {parallel} (Faxen {faxen}), normal {normal} (Brenner {brenner}), rotation {rotation}"
        );
        assert!(
            (normal / brenner - 1.0).abs() < 0.01,
            "h/a {ratio}: {normal} vs {brenner}"
        );
        if ratio >= 2.0 {
            assert!(
                (parallel / faxen - 1.0).abs() < 0.01,
                "h/a {ratio}: {parallel} vs {faxen}"
            );
        }
    }
}

/// A straight filament of `L / a` along x, `segments` pieces: its drag per
/// length along and across itself, over Eq. 3's.
fn filament_over_eq3(aspect: f64, segments: usize) -> (f64, f64) {
    let a = 2.2e-6;
    let length = aspect * a;
    let points = (0..=segments)
        .map(|k| Vector3::new(length * k as f64 / segments as f64, 0.0, 0.0))
        .collect();
    let body = Body::Filament(Filament { points, radius: a });
    let z = resistance(
        vec![body],
        false,
        Vector3::zeros(),
        &HeadResolution::default(),
    );
    let rft = RftCoefficients::new(length, a, MU).unwrap();
    (
        z[(0, 0)] / (rft.tangential * length),
        z[(1, 1)] / (rft.normal * length),
    )
}

#[test]
fn a_lone_filament_tends_to_resistive_force_theory() {
    let mut previous = f64::INFINITY;
    for aspect in [50.0, 100.0, 1000.0] {
        let (along, across) = filament_over_eq3(aspect, (aspect as usize).min(400));
        let difference = (along - 1.0).abs().max((across - 1.0).abs());
        eprintln!("L/a {aspect}: along {along:.5}, across {across:.5}");
        assert!(
            difference < previous,
            "L/a {aspect}: {difference} after {previous}"
        );
        previous = difference;
    }
    assert!(previous < 0.05, "{previous}");
}

#[test]
fn a_filament_converges_with_its_segments() {
    let values: Vec<f64> = [25, 50, 100]
        .iter()
        .map(|&n| filament_over_eq3(100.0, n).1)
        .collect();
    let order = ((values[0] - values[1]) / (values[1] - values[2])).log2();
    eprintln!("normal drag at 25, 50, 100 segments: {values:?}, observed order {order:.2}");
    assert!(order > 0.8, "{order}");
}

#[test]
fn two_distant_spheres_interact_as_point_forces() {
    // Sphere 2 held still at distance d across the line of centres' normal:
    // the force on it per unit velocity of sphere 1 tends to
    // -(6 pi mu a)^2 / (8 pi mu d) (1 + 1) for motion along the line.
    let a = 5e-6;
    let head = HeadResolution::default();
    let fluid = Fluid {
        viscosity: MU,
        wall: false,
    };
    let mut scaled = Vec::new();
    for d in [10.0 * a, 20.0 * a, 40.0 * a] {
        let bodies = vec![
            spheroid(a, a, 0.0),
            Body::Spheroid(Spheroid {
                center: Vector3::new(d, 0.0, 0.0),
                axis: Vector3::x(),
                semi_major: a,
                semi_minor: a,
            }),
        ];
        let mobility = Mobility::new(&Geometry { bodies }, &fluid, &head).unwrap();
        let velocities: Vec<Vector3<f64>> = (0..mobility.len())
            .map(|k| {
                if mobility.nodes.body[k] == 0 {
                    Vector3::x()
                } else {
                    Vector3::zeros()
                }
            })
            .collect();
        let forces = mobility.forces(&velocities);
        let on_second: f64 = (0..mobility.len())
            .filter(|&k| mobility.nodes.body[k] == 1)
            .map(|k| forces[k].x)
            .sum();
        let point = -(6.0 * PI * MU * a).powi(2) * 2.0 / (8.0 * PI * MU * d);
        scaled.push(on_second / point);
    }
    eprintln!("coupling over the point-force value at d/a 10, 20, 40: {scaled:?}");
    // The next correction is O(a/d): halving a/d halves the distance to 1.
    assert!((scaled[2] - 1.0).abs() < 0.1);
    let rate = (
        (scaled[0] - 1.0) / (scaled[1] - 1.0),
        (scaled[1] - 1.0) / (scaled[2] - 1.0),
    );
    assert!(rate.0 > 1.7 && rate.1 > 1.7, "{rate:?}");
}

// ------------------------------------------------------ twotail resistance

/// The standard output of `twotail args`, which must succeed.
fn stdout_of(args: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_twotail"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn resistance_json(args: &[&str]) -> serde_json::Value {
    let args: Vec<&str> = ["resistance"].iter().chain(args).copied().collect();
    serde_json::from_str(&stdout_of(&args)).unwrap()
}

fn entry(doc: &serde_json::Value, i: usize, j: usize) -> f64 {
    doc["matrix"][i][j].as_f64().unwrap()
}

#[test]
fn the_command_gives_the_exact_spheroid_and_the_wall_factors() {
    // The default head, 80 x 25 um, in the default fluid (0.95 Pa s).
    let nonlocal = resistance_json(&["--body", "spheroid", "--hydro", "nonlocal"]);
    let exact = resistance_json(&["--body", "spheroid"]);
    for (i, bound) in [(0, 1e-3), (1, 1e-3), (2, 1e-3), (4, 1e-3), (5, 1e-3)] {
        let relative = entry(&nonlocal, i, i) / entry(&exact, i, i) - 1.0;
        assert!(relative.abs() < bound, "{i}: {relative}");
    }
    // A 20 um sphere 20 um above the wall (h / a = 2): Brenner's normal factor.
    let sphere = resistance_json(&[
        "--body",
        "spheroid",
        "--hydro",
        "nonlocal",
        "--major-diameter-um",
        "20",
        "--minor-diameter-um",
        "20",
        "--wall-distance-um",
        "20",
    ]);
    let stokes = 6.0 * PI * MU * 10e-6;
    let normal = entry(&sphere, 2, 2) / stokes / brenner_normal_factor(2.0) - 1.0;
    assert!(normal.abs() < 0.01, "{normal}");
    // Under resistive-force theory at a wall only the planar block is given.
    let planar = resistance_json(&["--wall-distance-um", "30"]);
    assert!(planar["matrix"][2][2].is_null() && planar["matrix"][5][5].is_f64());
    assert!(planar["note"].as_str().unwrap().contains("planar"));
}

#[test]
fn the_robot_interacts_with_itself() {
    // The nonlocal robot drags less than the sum of its isolated parts
    // along its axis (each part shelters the others), and is symmetric.
    let robot = resistance_json(&["--hydro", "nonlocal", "--segments", "24"]);
    let rft = resistance_json(&[]);
    let along = entry(&robot, 0, 0) / entry(&rft, 0, 0);
    assert!(along < 1.0 && along > 0.5, "{along}");
    for i in 0..6 {
        for j in 0..i {
            let scale = (entry(&robot, i, i) * entry(&robot, j, j)).sqrt();
            let asymmetry = (entry(&robot, i, j) - entry(&robot, j, i)).abs() / scale;
            assert!(asymmetry < 2e-3, "({i}, {j}): {asymmetry}");
        }
    }
}

#[test]
fn bad_resistance_input_exits_2_and_names_the_flag() {
    for (args, flag) in [
        (&["--segments", "2"][..], "--segments"),
        (
            &["--body", "spheroid", "--minor-diameter-um", "100"][..],
            "--minor-diameter-um",
        ),
        (&["--wall-distance-um", "5"][..], "--wall-distance-um"),
        (&["--viscosity-pa-s", "-1"][..], "--viscosity-pa-s"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("z.json");
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_twotail"))
            .arg("resistance")
            .args(args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&run.stderr).contains(flag),
            "{args:?}"
        );
        assert!(!out.exists());
    }
}

// ------------------------------------------- the nonlocal steady model

/// The default robot's lowest reversal in 2-6 Hz, by bisection on `U`.
fn bisected_reversal(model: &DiscreteModel) -> f64 {
    let (mut lo, mut hi) = (2.0, 6.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if model.solve(mid).unwrap().velocity > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_nonlocal_model_converges_in_its_beam_elements() {
    // 48 hydrodynamic segments per tail; the beam elements converge at
    // fourth order, so 8 and 16 elements give 48's reversal within 1e-5.
    let swimmer = Robot::default().swimmer().unwrap();
    let reversal = |elements: usize| {
        let resolution = Resolution {
            elements,
            segments: 48,
            head: HeadResolution::default(),
        };
        let model = DiscreteModel::nonlocal(&swimmer, BeamModel::EulerBernoulli, &resolution);
        bisected_reversal(&model.unwrap())
    };
    let [coarse, default, fine] = [8, 16, 48].map(reversal);
    for f in [coarse, default] {
        assert!((f / fine - 1.0).abs() < 1e-5, "{coarse} {default} {fine}");
    }
    // Segments that do not divide into the elements are refused by name.
    let odd = Resolution {
        elements: 16,
        segments: 50,
        head: HeadResolution::default(),
    };
    let e = DiscreteModel::nonlocal(&swimmer, BeamModel::EulerBernoulli, &odd).unwrap_err();
    assert!(e.to_string().contains("segments"), "{e}");
}

#[test]
fn the_commands_take_the_nonlocal_model() {
    // `reversal --hydro nonlocal` refines the library model's own root.
    let text = stdout_of(&[
        "reversal",
        "--ratio",
        "1.5",
        "--beam",
        "euler-bernoulli",
        "--hydro",
        "nonlocal",
    ]);
    assert!(text.contains("nonlocal hydrodynamics"), "{text}");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("1.5"))
        .unwrap();
    let got: f64 = row.split_whitespace().nth(1).unwrap().parse().unwrap();
    let swimmer = Robot::default().swimmer().unwrap();
    let model =
        DiscreteModel::nonlocal(&swimmer, BeamModel::EulerBernoulli, &Resolution::default());
    let want = bisected_reversal(&model.unwrap());
    assert!((got / want - 1.0).abs() < 1e-6, "{got} {want}");
    // The time-domain model has no nonlocal option: exit 2, naming the flag.
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_twotail"))
        .args(["reversal", "--model", "nonlinear", "--hydro", "nonlocal"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--hydro"));
}

#[test]
fn hydro_map_refuses_bad_input_and_leaves_nothing() {
    crate::common::rejected(
        &["hydro-map", "--ratio", "0.5", "--freq", "2:6:5"],
        &[],
        &["--ratio", "0.5"],
    );
    crate::common::rejected(
        &["hydro-map", "--ratio", "1.5", "--beam", "shell"],
        &[],
        &["--beam"],
    );
}
