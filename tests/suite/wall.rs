//! The robot near a plane wall (docs/model.md section 2, near a plane
//! wall): today's numbers without it, the unbounded limit far from it, the
//! symmetries, the refusal close to it, and the two models on the same
//! coefficients.

use twotail::hydro::{self, RftCoefficients, SpheroidResistance};
use twotail::magnet::{DriveSignal, IdealField};
use twotail::swim::time_domain::{
    PeriodicParams, TimeDomainModel, TimeDomainParams, periodic_state, start_from_steady,
};
use twotail::swim::{SteadyModel, SteadyParams};
use twotail::{BeamModel, Robot, Swimmer};

fn near_wall(h_um: Option<f64>) -> Robot {
    let mut r = Robot::default();
    r.fluid.wall_distance_um = h_um;
    r
}

fn velocity(sw: &Swimmer, f: f64) -> f64 {
    SteadyModel::new(sw, SteadyParams::default())
        .unwrap()
        .solve(f)
        .unwrap()
        .velocity
}

#[test]
fn without_a_wall_the_coefficients_and_the_file_are_todays_bit_for_bit() {
    let r = Robot::default();
    assert!(!r.to_json().contains("wall"));
    let sw = r.swimmer().unwrap();
    assert_eq!(sw.wall_distance, None);
    let h = &sw.head;
    assert_eq!(
        sw.head_resistances().unwrap(),
        SpheroidResistance::new(h.semi_major, h.semi_minor, sw.viscosity).unwrap()
    );
    let t = sw.tail_b.unwrap();
    assert_eq!(
        sw.tail_coefficients(&t).unwrap(),
        RftCoefficients::new(t.length, t.radius, sw.viscosity).unwrap()
    );
    let parsed = Robot::from_json(&near_wall(Some(60.0)).to_json()).unwrap();
    assert_eq!(parsed.fluid.wall_distance_um, Some(60.0));
}

#[test]
fn far_from_the_wall_the_speed_is_the_unbounded_one_at_first_order_in_1_over_h() {
    let free = velocity(&near_wall(None).swimmer().unwrap(), 3.0);
    let d: Vec<f64> = [1e5, 1e6]
        .iter()
        .map(|&h| velocity(&near_wall(Some(h)).swimmer().unwrap(), 3.0) / free - 1.0)
        .collect();
    assert!(d[1].abs() < 1e-4, "{d:?}");
    assert!((d[0] / d[1] / 10.0 - 1.0).abs() < 0.02, "{d:?}");
}

#[test]
fn near_the_wall_the_mirrored_robot_swims_back_exactly() {
    let sw = near_wall(Some(40.0)).swimmer().unwrap();
    for f in [2.0, 9.0] {
        let u = velocity(&sw, f);
        let m = velocity(&sw.mirrored(), f);
        assert!((u + m).abs() <= 1e-12 * u.abs(), "{f} Hz: {u} vs {m}");
    }
}

#[test]
fn the_wall_slows_the_robot_at_low_frequency_and_moves_its_reversal() {
    // Not a number to match: the wall changes the drag everywhere, so the
    // speed and the reversal must differ measurably from the unbounded ones.
    let free = near_wall(None).swimmer().unwrap();
    let wall = near_wall(Some(30.0)).swimmer().unwrap();
    let (u0, u1) = (velocity(&free, 1.0), velocity(&wall, 1.0));
    assert!(u0 > 0.0 && u1 > 0.0);
    assert!((u1 / u0 - 1.0).abs() > 0.05, "{u0} {u1}");
    let p = twotail::predict::Predictor::new(twotail::Model::default());
    let f0 = p.first_reversal(&near_wall(None)).unwrap().unwrap();
    let f1 = p.first_reversal(&near_wall(Some(30.0))).unwrap().unwrap();
    assert!((f1 / f0 - 1.0).abs() > 0.02, "{f0} {f1}");
}

#[test]
fn a_uniform_drag_change_only_rescales_the_frequencies() {
    // Resistive-force theory: multiplying the viscosity by k multiplies
    // every coefficient by k, near the wall as without it, so the reversal
    // frequency divides by k.
    let p = twotail::predict::Predictor::new(twotail::Model::default());
    let r = near_wall(Some(50.0));
    let mut r2 = r.clone();
    r2.fluid.viscosity_pa_s *= 2.0;
    let f = p.first_reversal(&r).unwrap().unwrap();
    let f2 = p.first_reversal(&r2).unwrap().unwrap();
    assert!((f2 * 2.0 / f - 1.0).abs() < 1e-6, "{f} {f2}");
}

#[test]
fn closer_than_1_1_head_stokes_radii_is_refused_with_the_limit() {
    let e = near_wall(Some(24.0)).validate().unwrap_err().to_string();
    assert!(
        e.contains("fluid.wall_distance_um") && e.contains("24.68"),
        "{e}"
    );
    assert!(near_wall(Some(24.8)).validate().is_ok());
    for bad in [0.0, -5.0, f64::NAN, 1e10] {
        assert!(near_wall(Some(bad)).validate().is_err(), "{bad}");
    }
    // A thick tail is not slender against a close wall.
    let mut thick = near_wall(Some(26.0));
    thick.tails.radius_um = 20.0;
    let e = thick.validate().unwrap_err().to_string();
    assert!(e.contains("not slender against the wall"), "{e}");
}

#[test]
fn the_cli_refuses_a_wall_too_close() {
    let mut robot = serde_json::to_value(Robot::default()).unwrap();
    robot["fluid"]["wall_distance_um"] = serde_json::json!(10.0);
    let text = serde_json::to_string(&robot).unwrap();
    crate::common::rejected(
        &[
            "simulate",
            "--config",
            "r.json",
            "--freq",
            "2",
            "--summary",
            "s.json",
        ],
        &[("r.json", &text)],
        &["fluid.wall_distance_um", "10", "24.68"],
    );
}

#[test]
fn the_time_domain_model_uses_the_same_wall_at_small_amplitude() {
    let mut robot = near_wall(Some(30.0));
    robot.drive.swing_rad = 0.05;
    let sw = robot.swimmer().unwrap();
    let f = 6.0;
    let steady = SteadyModel::new(
        &sw,
        SteadyParams {
            beam: BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )
    .unwrap()
    .solve(f)
    .unwrap();
    let src = IdealField {
        magnitude: sw.field,
        signal: DriveSignal {
            frequency: f,
            swing: sw.swing,
            heading: 0.0,
        },
    };
    let model = TimeDomainModel::new(&sw, TimeDomainParams::default(), &src).unwrap();
    let heading = std::f64::consts::FRAC_PI_2;
    let q0 = start_from_steady(&model, &steady, heading);
    let params = PeriodicParams {
        frequency: f,
        ..PeriodicParams::default()
    };
    let r = periodic_state(&model, q0, heading, &params).unwrap();
    let ratio = r.mean_velocity / steady.velocity;
    assert!(
        (ratio - 1.0).abs() < 0.01,
        "{} vs {}",
        r.mean_velocity,
        steady.velocity
    );
    // And the wall matters at this frequency: the unbounded speed differs.
    let free = velocity(
        &Robot {
            fluid: Robot::default().fluid,
            ..robot.clone()
        }
        .swimmer()
        .unwrap(),
        f,
    );
    assert!((steady.velocity / free - 1.0).abs() > 0.05);
}

#[test]
fn the_6x6_resistance_is_refused_near_a_wall() {
    let sw = near_wall(Some(40.0)).swimmer().unwrap();
    assert!(hydro::robot_resistance(&sw).is_err());
}
