//! Calibration against synthetic data made by the model itself with known
//! parameters: the fit must recover them within its standard errors, the
//! standard errors must be the spread of the estimates over noisy
//! replicates, and leave-one-out must predict the observation left out.

use twotail::Robot;
use twotail::experiment::{ReversalRecord, SpeedRecord};
use twotail::fit::{FitData, FitSetup, Unknown, fit, leave_one_out};
use twotail::geometry::Geometry;
use twotail::lm::LmParams;
use twotail::parameter::Parameter;
use twotail::predict::Predictor;
use twotail::random::Stream;

const TRUE_RADIUS_UM: f64 = 2.6;
const TRUE_MOMENT: f64 = 5e-9;
const RATIOS: [f64; 4] = [1.2, 1.4, 1.6, 1.8];
const SPEED_FREQS: [f64; 4] = [1.0, 2.0, 6.0, 10.0];
const SD_HZ: f64 = 0.2;
const SD_UM_S: f64 = 0.02;

fn truth() -> Robot {
    let mut r = Robot::default();
    r.tails.radius_um = TRUE_RADIUS_UM;
    r.head.magnetic_moment_a_m2 = TRUE_MOMENT;
    r
}

/// Model data at the true parameters, plus `noise` times a normal deviate
/// of the stated sd from stream `replicate`.
fn synthetic(noise: f64, replicate: u64) -> FitData {
    let p = Predictor::steady();
    let mut s = Stream::new(2026, replicate);
    let reversals = RATIOS
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let f = p.first_reversal(&truth().with_ratio(r)).unwrap().unwrap();
            ReversalRecord {
                ratio: r,
                ratio_sd: None,
                reversal_hz: Some(f + noise * SD_HZ * s.normal()),
                sd_hz: Some(SD_HZ),
                n: None,
                short_length_um: None,
                long_length_um: None,
                line: i + 2,
            }
        })
        .collect();
    let speeds = SPEED_FREQS
        .iter()
        .enumerate()
        .map(|(i, &f)| SpeedRecord {
            ratio: 1.5,
            frequency_hz: f,
            velocity_um_s: p.velocity(&truth(), f).unwrap() * 1e6 + noise * SD_UM_S * s.normal(),
            sd_um_s: Some(SD_UM_S),
            short_length_um: None,
            long_length_um: None,
            line: i + 2,
        })
        .collect();
    FitData { reversals, speeds }
}

fn setup(parameters: &[Parameter]) -> FitSetup {
    let reference = Robot::default();
    FitSetup {
        unknowns: parameters
            .iter()
            .map(|&p| {
                let (lower, upper) = p.default_bounds(p.get(&reference));
                Unknown {
                    parameter: p,
                    lower,
                    upper,
                }
            })
            .collect(),
        reference,
        geometry: Geometry::FixedShort,
        predictor: Predictor::steady(),
        lm: LmParams::default(),
    }
}

const BOTH: [Parameter; 2] = [Parameter::RadiusUm, Parameter::MagneticMomentAM2];

#[test]
fn exact_data_give_back_the_true_parameters() {
    let r = fit(&synthetic(0.0, 0), &setup(&BOTH)).unwrap();
    assert!(r.converged);
    let (a, m) = (&r.estimates[0], &r.estimates[1]);
    assert!((a.value / TRUE_RADIUS_UM - 1.0).abs() < 1e-7, "{}", a.value);
    assert!((m.value / TRUE_MOMENT - 1.0).abs() < 1e-6, "{}", m.value);
    assert!(r.chi_square < 1e-10, "{}", r.chi_square);
    assert!(a.identifiable && m.identifiable);
    assert_eq!(r.dof, 6);
    assert_eq!(r.residuals.len(), 8);
    assert_eq!(r.trend_matches, Some(true));
}

#[test]
fn noisy_data_are_fitted_within_the_reported_errors() {
    let r = fit(&synthetic(1.0, 1), &setup(&BOTH)).unwrap();
    for (e, truth) in r.estimates.iter().zip([TRUE_RADIUS_UM, TRUE_MOMENT]) {
        let se = e.stderr.unwrap();
        assert!(se > 0.0 && se < 0.1 * truth, "{}: stderr {se}", e.parameter);
        assert!(
            (e.value - truth).abs() < 3.0 * se,
            "{}: {} vs {truth} +- {se}",
            e.parameter,
            e.value
        );
    }
    // chi2 of a correct model with correct sds: about dof (6), within its spread.
    assert!(r.chi_square < 6.0 + 4.0 * 12f64.sqrt(), "{}", r.chi_square);
}

#[test]
fn the_standard_errors_are_the_spread_over_replicates() {
    let reps = 48;
    let mut values = [Vec::new(), Vec::new()];
    let mut reported = [0.0, 0.0];
    for k in 0..reps {
        let r = fit(&synthetic(1.0, 100 + k), &setup(&BOTH)).unwrap();
        for j in 0..2 {
            values[j].push(r.estimates[j].value);
            reported[j] += r.estimates[j].stderr.unwrap() / reps as f64;
        }
    }
    for j in 0..2 {
        let v = &values[j];
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
        // The sample sd of 48 replicates is within 25 % of the truth with
        // probability ~0.999.
        let ratio = sd / reported[j];
        assert!(
            (0.75..1.3).contains(&ratio),
            "parameter {j}: sd {sd} vs stderr {}",
            reported[j]
        );
    }
}

#[test]
fn the_steady_reversals_do_not_see_the_moment() {
    let mut data = synthetic(0.0, 0);
    data.speeds.clear();
    let r = fit(&data, &setup(&BOTH)).unwrap();
    assert!(r.estimates[0].identifiable);
    assert!((r.estimates[0].value / TRUE_RADIUS_UM - 1.0).abs() < 1e-7);
    assert!(!r.estimates[1].identifiable);
    assert_eq!(r.estimates[1].stderr, None);
    // Left at its start, not wherever the noise took it.
    assert_eq!(
        r.estimates[1].value,
        Robot::default().head.magnetic_moment_a_m2
    );
}

#[test]
fn leave_one_out_predicts_each_held_out_observation() {
    let data = synthetic(0.0, 0);
    let rounds = leave_one_out(&data, &setup(&BOTH)).unwrap();
    assert_eq!(rounds.len(), 8);
    for r in &rounds {
        let h = &r.held_out;
        let rel = h.residual.unwrap().abs() / h.observation.observed.abs();
        assert!(rel < 1e-6, "{}: {rel}", h.observation.label());
        assert!((r.values[0] / TRUE_RADIUS_UM - 1.0).abs() < 1e-6);
    }
}

#[test]
fn a_missing_sd_or_a_bad_bound_is_an_input_error() {
    let mut data = synthetic(0.0, 0);
    data.reversals[1].sd_hz = None;
    let e = fit(&data, &setup(&BOTH)).unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("line 3"),
        "{e}"
    );
    let mut s = setup(&BOTH);
    s.unknowns[0].lower = 3.0; // start 2.2 outside [3, 22]
    let e = fit(&synthetic(0.0, 0), &s).unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("radius_um"),
        "{e}"
    );
}

/// The reversal frequencies depend on `E` and the viscosity only through
/// `E / mu`: fitting both must set one aside, fit the other, and end where
/// fitting that one alone ends, with the same stderr.
#[test]
fn a_degenerate_pair_is_reduced_to_what_the_data_determine() {
    let mut data = synthetic(1.0, 3);
    data.speeds.clear();
    let both = fit(
        &data,
        &setup(&[Parameter::YoungsModulusPa, Parameter::ViscosityPaS]),
    )
    .unwrap();
    let kept: Vec<_> = both.estimates.iter().filter(|e| e.identifiable).collect();
    assert_eq!(kept.len(), 1);
    let alone = fit(&data, &setup(&[kept[0].parameter])).unwrap();
    assert!(
        (both.chi_square / alone.chi_square - 1.0).abs() < 1e-6,
        "{} vs {}",
        both.chi_square,
        alone.chi_square
    );
    assert!((kept[0].value / alone.estimates[0].value - 1.0).abs() < 1e-6);
    let (a, b) = (kept[0].stderr.unwrap(), alone.estimates[0].stderr.unwrap());
    assert!((a / b - 1.0).abs() < 1e-3, "{a} vs {b}");
    assert_eq!(both.dof, alone.dof);
    let fixed = both.estimates.iter().find(|e| !e.identifiable).unwrap();
    assert_eq!(fixed.value, fixed.start);
}

/// A trial step that makes some row's robot invalid (a tail shorter than
/// ten radii) is refused, not an error: the fit stays inside.
#[test]
fn a_trial_point_with_an_invalid_robot_is_refused() {
    let data = FitData {
        reversals: vec![ReversalRecord {
            ratio: 1.5,
            ratio_sd: None,
            reversal_hz: Some(150.0),
            sd_hz: Some(0.1),
            n: None,
            short_length_um: None,
            long_length_um: None,
            line: 2,
        }],
        speeds: vec![SpeedRecord {
            ratio: 9.0,
            frequency_hz: 1.0,
            velocity_um_s: 0.0,
            sd_um_s: Some(1000.0),
            short_length_um: None,
            long_length_um: None,
            line: 2,
        }],
    };
    let mut s = setup(&[Parameter::RadiusUm]);
    s.reference =
        twotail::Robot::from_file(std::path::Path::new("data/robots/figure5.json")).unwrap();
    s.geometry = Geometry::FixedLong;
    let (lo, hi) = Parameter::RadiusUm.default_bounds(s.reference.tails.radius_um);
    s.unknowns[0].lower = lo;
    s.unknowns[0].upper = hi;
    let r = fit(&data, &s).unwrap();
    assert!(r.estimates[0].value > 0.0);
}
