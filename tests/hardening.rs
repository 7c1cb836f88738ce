//! Hardening: random valid robots and drives through the time-domain model
//! and the predictor (no panic, every number finite, the balance held), and
//! random or mutated text through every reader (an error, never a panic).
//! The same readers are fuzzed by `cargo fuzz` (see `fuzz/`).

use proptest::prelude::*;
use twotail::Robot;
use twotail::experiment::{self, paper};
use twotail::predict::Predictor;

/// Robots and drives inside the time-domain model's comfortable range.
fn robot() -> impl Strategy<Value = (Robot, f64)> {
    (
        (40.0..120.0f64, 0.2..0.8f64, 1e-9..3e-8f64),
        (120.0..320.0f64, 1.0..2.2f64, 1.5..4.0f64, 2e8..2e9f64),
        (0.3..3.0f64, 5.0..30.0f64, 0.05..1.0f64, 1.0..20.0f64),
    )
        .prop_map(
            |((major, minor, moment), (short, ratio, radius, e), (mu, field, swing, f))| {
                let mut r = Robot::default();
                r.head.major_diameter_um = major;
                r.head.minor_diameter_um = major * minor;
                r.head.magnetic_moment_a_m2 = moment;
                r.tails.short_length_um = short;
                r.tails.ratio = ratio;
                r.tails.radius_um = radius;
                r.tails.youngs_modulus_pa = e;
                r.fluid.viscosity_pa_s = mu;
                r.drive.field_mt = field;
                r.drive.swing_rad = swing;
                (r, f)
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 12,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x7777),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_time_domain_model_stays_finite_and_balanced((r, f) in robot()) {
        prop_assert!(r.validate().is_ok());
        let model = twotail::Model::TimeDomain(twotail::model::TimeDomain {
            segments: 6,
            ..twotail::model::TimeDomain::default()
        });
        let p = model.prepare(&r).unwrap().point(f).unwrap();
        for v in [p.velocity, p.head_angle_amplitude, p.head_lateral_amplitude, p.thrust_short, p.thrust_long, p.thrust_head] {
            prop_assert!(v.is_finite());
        }
        // Force-free: the mean loads balance to round-off of the thrust scale.
        prop_assert!(p.balance_residual.abs() < 1e-9, "{}", p.balance_residual);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x8888),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn reversals_of_random_robots_are_finite_roots((r, _) in robot()) {
        let p = Predictor::steady();
        if let Some(f) = p.first_reversal(&r).unwrap() {
            prop_assert!(f.is_finite() && f > 0.0);
            let below = p.velocity(&r, f * 0.999).unwrap();
            let above = p.velocity(&r, f * 1.001).unwrap();
            prop_assert!(below.signum() != above.signum(), "{f}: {below} {above}");
        }
    }
}

/// Text for the readers: random characters, or a shipped file with a few
/// bytes replaced, inserted or cut.
fn text() -> impl Strategy<Value = String> {
    let shipped = prop_oneof![
        Just(paper::FIGURE6_REVERSALS.to_string()),
        Just(paper::FIGURE5_SPEEDS.to_string()),
        Just(paper::FIGURE3_GROUPS.to_string()),
        Just(Robot::default().to_json()),
    ];
    prop_oneof![
        "\\PC{0,200}",
        "[-0-9a-z.,:#\\n\"{}e+ ]{0,300}",
        (
            shipped,
            proptest::collection::vec((any::<usize>(), any::<u8>(), 0..3u8), 1..6)
        )
            .prop_map(|(s, edits)| {
                let mut b = s.into_bytes();
                for (at, byte, kind) in edits {
                    let i = at % (b.len() + 1);
                    match kind {
                        0 if i < b.len() => b[i] = byte,
                        1 => b.insert(i, byte),
                        _ => b.truncate(i),
                    }
                }
                String::from_utf8_lossy(&b).into_owned()
            }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 2000,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x9999),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn readers_never_panic_and_accept_only_finite_values(t in text()) {
        if let Ok(r) = Robot::from_json(&t) {
            prop_assert!(r.validate().is_ok());
        }
        if let Ok(table) = experiment::parse_reversals("fuzz", &t) {
            for row in table.rows {
                prop_assert!(row.ratio.is_finite() && row.ratio >= 1.0);
                prop_assert!(row.reversal_hz.is_none_or(|f| f.is_finite() && f > 0.0));
                prop_assert!(row.sd_hz.is_none_or(|s| s.is_finite() && s >= 0.0));
            }
        }
        if let Ok(table) = experiment::parse_speeds("fuzz", &t) {
            for row in table.rows {
                prop_assert!(row.velocity_um_s.is_finite() && row.frequency_hz > 0.0);
            }
        }
        let _ = experiment::parse_groups("fuzz", &t);
        let _ = twotail::io::read_sweep("fuzz", &t, &[1.5], &[2.0]);
        let _ = twotail::sweep::Grid::parse("--freq", &t, 0.0, 1e6);
        let _ = twotail::uncertainty::Uncertain::parse("--vary", &t);
        let _ = twotail::shard::Shard::parse("--shard", &t, &|_| None);
    }
}
