//! Calibration against synthetic data made by the model itself with known
//! parameters: the fit must recover them within its standard errors, the
//! standard errors must be the spread of the estimates over noisy
//! replicates, and leave-one-out must predict the observation left out.

use twotail::Robot;
use twotail::experiment::{ReversalRecord, SpeedRecord};
use twotail::fit::{FitData, FitSetup, Unknown, fit, leave_one_out};
use twotail::geometry::Geometry;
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
    FitData {
        reversals,
        speeds,
        ..FitData::default()
    }
}

fn setup(parameters: &[Parameter]) -> FitSetup {
    setup_from(Robot::default(), parameters)
}

/// A steady fixed-short fit of `parameters` of `reference`, default bounds.
fn setup_from(reference: Robot, parameters: &[Parameter]) -> FitSetup {
    let unknowns = parameters
        .iter()
        .map(|&p| Unknown::around(p, &reference).unwrap())
        .collect();
    FitSetup::new(
        reference,
        Geometry::FixedShort,
        unknowns,
        Predictor::steady(),
    )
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
        ..FitData::default()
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

/// Reversal data of `truth` at `RATIOS`, exact, with a ratio sd and n.
fn reversals_of(truth: &Robot, geometry: Geometry, ratio_sd: Option<f64>) -> FitData {
    let p = Predictor::steady();
    let reversals = RATIOS
        .iter()
        .enumerate()
        .map(|(i, &r)| {
            let robot = geometry.robot(truth, r, None, "test").unwrap();
            ReversalRecord {
                ratio: r,
                ratio_sd,
                reversal_hz: Some(p.first_reversal(&robot).unwrap().unwrap()),
                sd_hz: Some(SD_HZ),
                n: Some(4.0),
                short_length_um: None,
                long_length_um: None,
                line: i + 2,
            }
        })
        .collect();
    FitData {
        reversals,
        ..FitData::default()
    }
}

#[test]
fn the_ratio_sd_widens_each_residual_by_the_models_slope() {
    // sd_eff^2 = sd_f^2 + (df/dr)^2 sd_r^2. The fit takes the slope from
    // the implicit-function theorem, -(dU/dr)/(dU/df) at the root; the
    // reference here is independent: central differences of the fitted
    // robot's reversal frequency itself (root searches), Richardson-
    // extrapolated from the steps h and h/2 (error O(h^4)).
    let mut data = reversals_of(&truth(), Geometry::FixedShort, Some(0.1));
    for (k, r) in data.reversals.iter_mut().enumerate() {
        *r.reversal_hz.as_mut().unwrap() += [0.3, -0.2, 0.25, -0.1][k];
    }
    let r = fit(&data, &setup(&[Parameter::RadiusUm])).unwrap();
    let p = Predictor::steady();
    for res in &r.residuals {
        let ratio = res.observation.ratio;
        let h = twotail::fit::RATIO_STEP;
        let f = |x: f64| p.first_reversal(&r.robot.with_ratio(x)).unwrap().unwrap();
        let d = |h: f64| (f(ratio + h) - f(ratio - h)) / (2.0 * h);
        let slope = (4.0 * d(h / 2.0) - d(h)) / 3.0;
        let want = SD_HZ.hypot(slope * 0.1);
        let got = res.sd_effective.unwrap();
        assert!((got / want - 1.0).abs() < 1e-6, "{ratio}: {got} vs {want}");
        assert!(got > SD_HZ * 1.01, "the slope must matter: {got}");
        let z = (res.predicted.unwrap() - res.observation.observed) / got;
        assert!((res.normalized.unwrap() - z).abs() < 1e-12);
    }
    // chi2 is the sum of the widened residuals, and the fit's p-value is
    // the chi-square tail with 3 dof: Q(3/2, x/2) = erfc(sqrt(x/2)) +
    // sqrt(2x/pi) exp(-x/2) (closed form for odd dof).
    let chi2: f64 = r
        .residuals
        .iter()
        .map(|x| x.normalized.unwrap().powi(2))
        .sum();
    assert!((chi2 / r.chi_square - 1.0).abs() < 1e-9);
    let g = &r.goodness;
    assert_eq!((g.dof, g.parameters), (3, 1));
    // AIC = -2 ln L + 2k up to the data's constant: chi2 + sum ln(sd_eff^2
    // / sd^2) + 2k.
    let term: f64 = r
        .residuals
        .iter()
        .map(|x| (x.sd_effective.unwrap() / SD_HZ).powi(2).ln())
        .sum();
    assert!((g.variance_term - term).abs() < 1e-12 && term > 0.0);
    assert!((g.aic - (r.chi_square + term + 2.0)).abs() < 1e-12);
    assert!((g.aicc.unwrap() - (r.chi_square + term + 2.0 + 4.0 / 2.0)).abs() < 1e-12);
    let x = r.chi_square;
    let q = erfc((x / 2.0).sqrt()) + (2.0 * x / std::f64::consts::PI).sqrt() * (-x / 2.0).exp();
    assert!(
        (g.p_value.unwrap() / q - 1.0).abs() < 1e-6,
        "{:?} {q}",
        g.p_value
    );
}

/// `erfc` by its continued fraction (x > 0.5) or series, for the p-value check.
fn erfc(x: f64) -> f64 {
    // Abramowitz-Stegun 7.1.26 is too coarse; use the series of erf.
    if x < 3.0 {
        let mut term = x;
        let mut sum = x;
        for n in 1..200 {
            term *= -x * x / n as f64;
            sum += term / (2 * n + 1) as f64;
        }
        1.0 - 2.0 / std::f64::consts::PI.sqrt() * sum
    } else {
        // Continued fraction (Lentz), converges fast for large x.
        let mut f = 0.0;
        for k in (1..60).rev() {
            f = k as f64 / 2.0 / (x + f);
        }
        (-x * x).exp() / std::f64::consts::PI.sqrt() / (x + f)
    }
}

#[test]
fn sd_mean_divides_both_sds_by_sqrt_n_and_keeps_the_spread_without_n() {
    use twotail::fit::{SdMeaning, observations};
    let mut data = reversals_of(&truth(), Geometry::FixedShort, Some(0.1));
    data.reversals[0].n = None;
    let obs = observations(&data, SdMeaning::Mean).unwrap();
    assert_eq!(
        (obs[0].sd, obs[0].ratio_sd, obs[0].sd_basis),
        (SD_HZ, Some(0.1), "spread (n unknown)")
    );
    assert_eq!(
        (obs[1].sd, obs[1].ratio_sd, obs[1].sd_basis),
        (SD_HZ / 2.0, Some(0.05), "mean")
    );
    let spread = observations(&data, SdMeaning::Spread).unwrap();
    assert!(
        spread
            .iter()
            .all(|o| o.sd == SD_HZ && o.sd_basis == "spread")
    );
    assert!(SdMeaning::parse("--sd", "median").is_err());
}

#[test]
fn a_joint_fit_shares_the_tails_and_scales_the_speed_robots_moment() {
    // Reversals of the default robot and speeds of the Figure 5 robot, both
    // made with radius 2.6 um and heads magnetised twice as strongly as
    // their files say: the joint fit gives back both.
    let p = Predictor::steady();
    let mut data = reversals_of(&truth(), Geometry::FixedShort, None);
    let fig5 = Robot::from_file(std::path::Path::new("data/robots/figure5.json")).unwrap();
    let reference = Robot::default();
    let mut made = fig5.clone();
    made.tails.radius_um = TRUE_RADIUS_UM;
    made.head.magnetic_moment_a_m2 *= TRUE_MOMENT / reference.head.magnetic_moment_a_m2;
    data.speeds = [1.0, 3.0, 6.0]
        .iter()
        .enumerate()
        .map(|(i, &f)| SpeedRecord {
            ratio: fig5.tails.ratio,
            frequency_hz: f,
            velocity_um_s: p.velocity(&made, f).unwrap() * 1e6,
            sd_um_s: Some(0.5),
            short_length_um: None,
            long_length_um: None,
            line: i + 2,
        })
        .collect();
    let mut s = setup(&BOTH);
    s.speed_robot = Some(fig5);
    let r = fit(&data, &s).unwrap();
    assert!(
        (r.estimates[0].value / TRUE_RADIUS_UM - 1.0).abs() < 1e-6,
        "{:?}",
        r.estimates[0]
    );
    assert!(
        (r.estimates[1].value / TRUE_MOMENT - 1.0).abs() < 1e-5,
        "{:?}",
        r.estimates[1]
    );
    assert!(r.estimates.iter().all(|e| e.identifiable));
}

#[test]
fn both_radii_and_the_wall_distance_are_fittable() {
    // Tails of 2.2 and 1.9 um radius, 40 um above the wall: the fit of the
    // three from reversals made by that robot gives them back, radius_um
    // the short tail's. (Started near the truth: where the radii differ
    // more, reversals appear and vanish in the band, and a fit from afar
    // can end in another minimum.)
    let mut made = Robot::default();
    made.tails.radius_um = 2.2;
    made.tails.long_radius_um = Some(1.9);
    made.fluid.wall_distance_um = Some(40.0);
    let data = reversals_of(&made, Geometry::FixedShort, None);
    let mut reference = Robot::default();
    reference.tails.radius_um = 2.3;
    reference.tails.long_radius_um = Some(2.0);
    reference.fluid.wall_distance_um = Some(50.0);
    let params = [
        Parameter::LongRadiusUm,
        Parameter::RadiusUm,
        Parameter::WallDistanceUm,
    ];
    let s = setup_from(reference, &params);
    let r = fit(&data, &s).unwrap();
    let v: Vec<f64> = r.estimates.iter().map(|e| e.value).collect();
    assert!(r.chi_square < 1e-8, "{v:?}: chi2 {}", r.chi_square);
    assert!((v[0] / 1.9 - 1.0).abs() < 1e-4, "{v:?}");
    assert!((v[1] / 2.2 - 1.0).abs() < 1e-4, "{v:?}");
    assert!((v[2] / 40.0 - 1.0).abs() < 1e-3, "{v:?}");
    let t = &r.robot.tails;
    assert!((t.radius_um / 2.2 - 1.0).abs() < 1e-4);
    assert!((t.long_radius_um.unwrap() / 1.9 - 1.0).abs() < 1e-4);
}

#[test]
fn a_wall_distance_needs_a_start() {
    let e = Unknown::around(Parameter::WallDistanceUm, &Robot::default()).unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("fluid.wall_distance_um"),
        "{e}"
    );
    let mut r = Robot::default();
    r.fluid.wall_distance_um = Some(100.0);
    let u = Unknown::around(Parameter::WallDistanceUm, &r).unwrap();
    assert!(
        u.lower >= r.closest_wall_um() && u.lower < 100.0 && u.upper == 1000.0,
        "{u:?}"
    );
}

#[test]
fn the_weights_are_held_during_a_minimisation_and_settle_at_its_end() {
    // Orear's iteration: at the reported minimum every weight is the
    // effective sd there, and the fit does not buy a lower chi2 with a
    // steeper slope: no one-sided move of the radius lowers the chi2 of the
    // residuals at *fixed* weights.
    let mut data = reversals_of(&truth(), Geometry::FixedShort, Some(0.1));
    for (k, r) in data.reversals.iter_mut().enumerate() {
        *r.reversal_hz.as_mut().unwrap() += [0.6, -0.4, 0.5, -0.3][k];
    }
    let r = fit(&data, &setup(&[Parameter::RadiusUm])).unwrap();
    let p = Predictor::steady();
    let w: Vec<f64> = r
        .residuals
        .iter()
        .map(|x| x.sd_effective.unwrap())
        .collect();
    let chi2_at = |radius: f64| -> f64 {
        let mut robot = r.robot.clone();
        robot.tails.radius_um = radius;
        r.residuals
            .iter()
            .zip(&w)
            .map(|(x, w)| {
                let f = p
                    .first_reversal(&robot.with_ratio(x.observation.ratio))
                    .unwrap()
                    .unwrap();
                ((f - x.observation.observed) / w).powi(2)
            })
            .sum()
    };
    let a = r.estimates[0].value;
    let at = chi2_at(a);
    assert!(
        (at / r.chi_square - 1.0).abs() < 1e-3,
        "{at} {}",
        r.chi_square
    );
    for d in [1e-3, -1e-3] {
        assert!(chi2_at(a * (1.0 + d)) >= at * (1.0 - 1e-6), "{d}");
    }
}

#[test]
fn a_radius_set_aside_stays_at_its_start() {
    // One reversal cannot determine two radii: the one set aside keeps its
    // start in the fitted robot, whichever it is.
    let mut data = reversals_of(&truth(), Geometry::FixedShort, None);
    data.reversals.truncate(1);
    let reference = Robot::default();
    let params = [Parameter::LongRadiusUm, Parameter::RadiusUm];
    let s = setup_from(reference, &params);
    let r = fit(&data, &s).unwrap();
    let aside: Vec<_> = r.estimates.iter().filter(|e| !e.identifiable).collect();
    assert_eq!(aside.len(), 1);
    let e = aside[0];
    assert_eq!(e.parameter.get(&r.robot), e.start, "{:?}", e.parameter);
    assert_eq!(e.value, e.start);
}
