//! Physics of the steady-periodic model: independent reference values,
//! symmetries, limits and scalings (docs/model.md section 4).

use twotail::beam::{BeamModel, End, HarmonicBeam, Section};
use twotail::hydro::{RftCoefficients, robot_resistance};
use twotail::model::{Model, Steady};
use twotail::reference::{
    FILAMENT_THRUST_MAX, filament_thrust, filament_thrust_large_sp, filament_thrust_small_sp,
};
use twotail::sweep::{Grid, reversals};
use twotail::swim::{SteadyModel, SteadyParams, SteadySolution};
use twotail::{Robot, Swimmer};

fn params(beam: BeamModel) -> SteadyParams {
    SteadyParams {
        beam,
        ..SteadyParams::default()
    }
}

fn solve(s: &Swimmer, f: f64, beam: BeamModel) -> SteadySolution {
    SteadyModel::new(s, params(beam)).unwrap().solve(f).unwrap()
}

fn default_at(ratio: f64) -> Swimmer {
    Robot::default().with_ratio(ratio).swimmer().unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Values from an independent solver (Chebyshev spectral collocation on each
/// tail, cross-checked by scipy's solve_bvp, converged to about 1e-11),
/// default robot: (ratio, f Hz, U um/s, |theta| rad, |Y_h| um, F_A, F_B, F_h N).
/// (ratio, f Hz, U um/s, |theta| rad, |Y_h| um, F_A, F_B, F_h N).
type Reference = (f64, f64, f64, f64, f64, f64, f64, f64);

const EB_REFERENCE: [Reference; 4] = [
    (
        1.25,
        1.0,
        1.0028240065487e0,
        1.6804106634207e-1,
        3.2015423874491e0,
        -3.5513996636436e-10,
        1.3151644429569e-9,
        1.0729616640864e-10,
    ),
    (
        1.5,
        5.0,
        -1.5343918726342e-1,
        7.6244600647770e-2,
        1.0486122121987e0,
        -9.0457144469833e-10,
        7.7137268313659e-10,
        -3.9199490366405e-11,
    ),
    (
        1.75,
        10.0,
        -5.0146784959030e-1,
        6.0391118085043e-2,
        4.6428608238059e-1,
        -1.0435179278233e-9,
        5.1888149824197e-10,
        -6.7697504749921e-11,
    ),
    (
        2.0,
        20.0,
        -9.8465313233413e-2,
        4.8615056274282e-2,
        1.0906639904043e-1,
        -7.7392064209840e-10,
        6.4841639184502e-10,
        3.6515072974551e-12,
    ),
];
const TR_REFERENCE: [Reference; 4] = [
    (
        1.25,
        1.0,
        1.0027796389154e0,
        1.6804389897004e-1,
        3.2014491780666e0,
        -3.5508487893975e-10,
        1.3150516492922e-9,
        1.0730665151066e-10,
    ),
    (
        1.25,
        20.0,
        -2.8528567303787e-1,
        5.0534717078091e-2,
        1.8039932604403e-1,
        -8.5904895116078e-10,
        5.9281702604508e-10,
        -3.7401898962487e-11,
    ),
    (
        1.5,
        5.0,
        -1.5341009851867e-1,
        7.6254890834398e-2,
        1.0484385753844e0,
        -9.0446498743191e-10,
        7.7132065931538e-10,
        -3.9221240839064e-11,
    ),
    (
        1.5,
        10.0,
        -5.2373351166828e-1,
        6.1541418653428e-2,
        5.0702022844181e-1,
        -1.0497201132567e-9,
        5.3801173031602e-10,
        -7.6738046541392e-11,
    ),
];

#[test]
fn matches_an_independent_collocation_solver() {
    for (beam, table) in [
        (BeamModel::EulerBernoulli, &EB_REFERENCE),
        (BeamModel::TimoshenkoRayleigh, &TR_REFERENCE),
    ] {
        for &(r, f, u, th, yh, fa, fb, fh) in table {
            let s = solve(&default_at(r), f, beam);
            let ctx = format!("{beam} ratio {r} at {f} Hz");
            // The reference has about 11 digits; U carries a 10x cancellation.
            assert!(
                rel(s.velocity * 1e6, u) < 1e-9,
                "{ctx}: U {} vs {u}",
                s.velocity * 1e6
            );
            assert!(rel(s.head_angle.norm(), th) < 1e-10, "{ctx}: theta");
            assert!(rel(s.head_lateral.norm() * 1e6, yh) < 1e-10, "{ctx}: Y_h");
            assert!(rel(s.thrust_a, fa) < 1e-10, "{ctx}: F_A");
            assert!(rel(s.thrust_b, fb) < 1e-10, "{ctx}: F_B");
            assert!(rel(s.thrust_head, fh) < 1e-8, "{ctx}: F_h");
        }
    }
}

#[test]
fn every_solve_balances_to_round_off() {
    for beam in [BeamModel::EulerBernoulli, BeamModel::TimoshenkoRayleigh] {
        for r in [1.0, 1.3, 2.0] {
            for f in [0.2, 1.0, 7.0, 20.0, 200.0] {
                let s = solve(&default_at(r), f, beam);
                assert!(
                    s.balance_residual < 1e-13,
                    "{beam} {r} {f}: {}",
                    s.balance_residual
                );
            }
        }
    }
}

#[test]
fn identical_tails_do_not_swim() {
    for beam in [BeamModel::EulerBernoulli, BeamModel::TimoshenkoRayleigh] {
        for f in [1.0, 4.0, 13.0, 20.0] {
            let s = solve(&default_at(1.0), f, beam);
            let scale = (s.thrust_a.abs() + s.thrust_b.abs()) / s.axial_drag;
            assert!(
                s.velocity.abs() < 1e-13 * scale,
                "{beam} {f} Hz: U = {} (scale {scale})",
                s.velocity
            );
            assert!(
                s.head_lateral.norm() < 1e-13 * s.head_angle.norm() * 40e-6,
                "Y_h must vanish by symmetry"
            );
        }
    }
}

#[test]
fn swapping_the_tails_flips_the_velocity() {
    for beam in [BeamModel::EulerBernoulli, BeamModel::TimoshenkoRayleigh] {
        for (r, f) in [(1.5, 2.0), (1.75, 9.0), (1.2, 17.0)] {
            let sw = default_at(r);
            let a = solve(&sw, f, beam);
            let b = solve(&sw.mirrored(), f, beam);
            assert!(
                (a.velocity + b.velocity).abs() < 1e-12 * a.velocity.abs(),
                "{} vs {}",
                a.velocity,
                b.velocity
            );
            assert!(rel(b.thrust_a, -a.thrust_b) < 1e-12 && rel(b.thrust_b, -a.thrust_a) < 1e-12);
            assert!(rel(b.head_angle.norm(), a.head_angle.norm()) < 1e-12);
        }
    }
}

#[test]
fn a_single_tail_swims_head_first() {
    let full = default_at(1.5);
    for f in [0.5, 1.0, 3.0, 10.0, 20.0] {
        let only_a = Swimmer {
            tail_b: None,
            ..full
        };
        let only_b = Swimmer {
            tail_a: None,
            ..full
        };
        let a = solve(&only_a, f, BeamModel::TimoshenkoRayleigh);
        let b = solve(&only_b, f, BeamModel::TimoshenkoRayleigh);
        // Tail A trails at +x: the head leads toward -x. Tail B the reverse.
        assert!(
            a.velocity < 0.0 && a.thrust_a < 0.0,
            "{f} Hz: {}",
            a.velocity
        );
        assert!(
            b.velocity > 0.0 && b.thrust_b > 0.0,
            "{f} Hz: {}",
            b.velocity
        );
        assert_eq!(a.thrust_b, 0.0);
    }
}

#[test]
fn velocity_scales_as_swing_squared() {
    let sw = default_at(1.5);
    let base = solve(
        &Swimmer { swing: 1.0, ..sw },
        3.0,
        BeamModel::TimoshenkoRayleigh,
    )
    .velocity;
    for swing in [1e-3, 0.1, std::f64::consts::FRAC_PI_4, 1.5] {
        let u = solve(&Swimmer { swing, ..sw }, 3.0, BeamModel::TimoshenkoRayleigh).velocity;
        assert!(rel(u / (swing * swing), base) < 1e-12, "swing {swing}");
    }
}

#[test]
fn reversal_frequencies_ignore_moment_field_and_swing() {
    let robot = Robot::default();
    let ratios = Grid::list("--ratio", vec![1.25, 1.5, 1.75]).unwrap();
    let freqs = Grid::range("--freq", 1.0, 20.0, 39).unwrap();
    let p = Model::steady();
    let base = reversals(&robot, &ratios, &freqs, &p, &twotail::Silent).unwrap();
    let mut other = robot.clone();
    other.head.magnetic_moment_a_m2 *= 30.0;
    other.drive.field_mt *= 0.2;
    other.drive.swing_rad = 0.05;
    let moved = reversals(&other, &ratios, &freqs, &p, &twotail::Silent).unwrap();
    for (a, b) in base.iter().zip(&moved) {
        assert_eq!(a.roots.len(), 1);
        assert_eq!(b.roots.len(), 1);
        assert!(
            rel(a.roots[0], b.roots[0]) < 1e-9,
            "{:?} vs {:?}",
            a.roots,
            b.roots
        );
    }
}

#[test]
fn reversal_frequencies_match_the_independent_solver_and_fall_with_ratio() {
    // Independent collocation roots (see matches_an_independent_collocation_solver).
    let expected = [
        (
            BeamModel::EulerBernoulli,
            [5.857849360, 4.375161961, 3.513979094, 3.020781534],
        ),
        (
            BeamModel::TimoshenkoRayleigh,
            [5.857664027, 4.375107063, 3.514004079, 3.020873614],
        ),
    ];
    let ratios = Grid::list("--ratio", vec![1.0, 1.25, 1.5, 1.75, 2.0]).unwrap();
    let freqs = Grid::parse("--freq", "1:20:191", 0.0, 1e9).unwrap();
    for (beam, roots) in expected {
        let p = Model::Steady(Steady {
            beam,
            ..Steady::default()
        });
        let rows = reversals(&Robot::default(), &ratios, &freqs, &p, &twotail::Silent).unwrap();
        assert!(
            rows[0].balanced && rows[0].roots.is_empty(),
            "identical tails: {:?}",
            rows[0]
        );
        for (row, want) in rows[1..].iter().zip(roots) {
            assert_eq!(row.roots.len(), 1, "{beam} {row:?}");
            assert!(
                rel(row.roots[0], want) < 2e-9,
                "{beam} ratio {}: {} vs {want}",
                row.ratio,
                row.roots[0]
            );
        }
        // docs/model.md: the reversal frequency falls as the ratio grows.
        for w in rows[1..].windows(2) {
            assert!(w[1].roots[0] < w[0].roots[0]);
        }
    }
}

#[test]
fn reversal_is_a_root_to_1e10() {
    let sw = default_at(1.5);
    let model = SteadyModel::new(&sw, SteadyParams::default()).unwrap();
    let rows = reversals(
        &Robot::default(),
        &Grid::list("--ratio", vec![1.5]).unwrap(),
        &Grid::parse("--freq", "1:20:20", 0.0, 1e9).unwrap(),
        &Model::steady(),
        &twotail::Silent,
    )
    .unwrap();
    let f = rows[0].roots[0];
    let (lo, hi) = (
        model.solve(f * (1.0 - 2e-10)).unwrap(),
        model.solve(f * (1.0 + 2e-10)).unwrap(),
    );
    assert!(
        lo.velocity > 0.0 && hi.velocity < 0.0,
        "U changes sign within 2e-10 of the root"
    );
}

#[test]
fn timoshenko_rayleigh_tends_to_euler_bernoulli() {
    let sw = default_at(1.5);
    let eb = solve(&sw, 8.0, BeamModel::EulerBernoulli).velocity;
    let mut last = f64::INFINITY;
    for k in [1.0, 1e2, 1e4] {
        let stiff = |t: twotail::swimmer::Tail| twotail::swimmer::Tail {
            shear_modulus: t.shear_modulus * k,
            density: t.density / k,
            ..t
        };
        let s = Swimmer {
            tail_a: sw.tail_a.map(stiff),
            tail_b: sw.tail_b.map(stiff),
            ..sw
        };
        let d = rel(solve(&s, 8.0, BeamModel::TimoshenkoRayleigh).velocity, eb);
        // The corrections are linear in 1/(kappa G A) and rho_t: each factor
        // 100 cuts the difference by 100.
        if last.is_finite() {
            assert!(
                (d / last * 100.0 - 1.0).abs() < 0.05,
                "k = {k}: {d} after {last}"
            );
        }
        last = d;
    }
    // At the paper's parameters the difference is a few 1e-4 (documented).
    let d0 = rel(solve(&sw, 8.0, BeamModel::TimoshenkoRayleigh).velocity, eb);
    assert!(d0 > 1e-5 && d0 < 1e-3, "{d0}");
}

#[test]
fn timoshenko_rayleigh_matters_for_thick_short_tails_at_high_frequency() {
    // A stubby, heavy, soft tail: l / a = 12, E = 1 MPa, at 2 kHz.
    let tail = twotail::swimmer::Tail::isotropic(120e-6, 10e-6, 1e6, 0.45, 5000.0);
    let sw = Swimmer {
        tail_a: Some(tail),
        tail_b: None,
        ..default_at(1.0)
    };
    let tr = solve(&sw, 2000.0, BeamModel::TimoshenkoRayleigh);
    let eb = solve(&sw, 2000.0, BeamModel::EulerBernoulli);
    assert!(tr.balance_residual < 1e-12);
    assert!(
        rel(tr.velocity, eb.velocity) > 0.01,
        "TR {} vs EB {}",
        tr.velocity,
        eb.velocity
    );
}

#[test]
fn angle_driven_filament_limits_and_maximum() {
    // Small Sp: F^ = (7/720) Sp^4 (1 + c Sp^8 + ...): the first correction
    // is of order Sp^8, so halving Sp cuts the relative error by 2^8.
    let err = |sp: f64| {
        let f = filament_thrust(sp).unwrap();
        assert!(f < 0.0);
        -f / filament_thrust_small_sp(sp) - 1.0
    };
    assert!(
        err(0.1).abs() < 1e-9 && err(0.2).abs() < 1e-7,
        "{} {}",
        err(0.1),
        err(0.2)
    );
    // Deep in the stiff limit the thrust is 1e-11 of its scale; the series
    // path keeps it to 1e-9 (the modal basis alone was 5 % off at 0.002).
    for sp in [0.002, 0.005, 0.01, 0.03] {
        assert!(err(sp).abs() < 1e-9, "Sp {sp}: {}", err(sp));
    }
    let order = (err(0.8) / err(0.4)).log2();
    assert!((order - 8.0).abs() < 0.1, "order {order}");
    // Large Sp: F^ = ((2 - sqrt 2)/4) / Sp^2 (1 + O(exponentially small)).
    for sp in [30.0, 100.0] {
        let f = filament_thrust(sp).unwrap();
        assert!(rel(-f, filament_thrust_large_sp(sp)) < 1e-9, "Sp {sp}: {f}");
    }
    // Golden-section search for the maximum of -F^.
    let g = |sp: f64| -filament_thrust(sp).unwrap();
    let (mut a, mut b) = (1.0, 3.0);
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    while b - a > 1e-7 {
        let (c, d) = (b - phi * (b - a), a + phi * (b - a));
        if g(c) > g(d) { b = d } else { a = c }
    }
    let sp_max = (a + b) / 2.0;
    let (sp_ref, f_ref) = FILAMENT_THRUST_MAX;
    assert!((sp_max - sp_ref).abs() < 5e-5, "maximum at Sp = {sp_max}");
    assert!(
        (g(sp_max) - f_ref).abs() < 5e-7,
        "maximum F^ = {}",
        g(sp_max)
    );
}

#[test]
fn euler_bernoulli_thrust_equals_its_boundary_flux() {
    // For E I Y'''' = -i w zeta_n Y, multiplying by conj(Y') and integrating
    // by parts gives Re(i w int Y conj(Y')) = [Re(Q conj(Y')) + |M|^2 / (2 E I)] / zeta_n
    // over the ends: an independent route to the thrust integral.
    let tail = twotail::swimmer::Tail::isotropic(300e-6, 2e-6, 1e9, 0.3, 1000.0);
    let rft = RftCoefficients::new(tail.length, tail.radius, 1.0).unwrap();
    let sec = Section::new(&tail, BeamModel::EulerBernoulli);
    for f in [0.3, 3.0, 30.0, 300.0] {
        let w = 2.0 * std::f64::consts::PI * f;
        let beam = HarmonicBeam::new(sec, rft.normal, w).unwrap();
        for joint in [End::Lower, End::Upper] {
            let (x0, x1) = (1e-5, 1e-5 + tail.length);
            let sol = beam.clamped_free(x0, x1, joint).unwrap().solution(
                num_complex::Complex64::new(1e-6, 3e-7),
                num_complex::Complex64::new(-0.02, 0.05),
            );
            let flux = |x: f64| {
                let s = sol.state(x);
                (s[3] * sol.slope(x).conj()).re + s[2].norm_sqr() / (2.0 * sec.bending_stiffness)
            };
            let by_flux = (flux(x1) - flux(x0)) / rft.normal / 2.0;
            assert!(
                rel(sol.thrust_integral(), by_flux) < 1e-9,
                "{f} Hz: {} vs {by_flux}",
                sol.thrust_integral()
            );
        }
    }
}

#[test]
fn axial_drag_is_the_resistance_matrix_entry() {
    let sw = default_at(1.7);
    let model = SteadyModel::new(&sw, SteadyParams::default()).unwrap();
    let z = robot_resistance(&sw).unwrap();
    assert!(rel(model.axial_drag(), z[(0, 0)]) < 1e-14);
    // The lateral and rotational entries of the straight robot are the
    // zero-frequency limits of the body's lateral balance.
    let head = model.head_resistance();
    let sum_n: f64 = [sw.tail_a, sw.tail_b]
        .iter()
        .flatten()
        .map(|t| {
            RftCoefficients::new(t.length, t.radius, sw.viscosity)
                .unwrap()
                .normal
                * t.length
        })
        .sum();
    assert!(rel(z[(1, 1)], head.transverse + sum_n) < 1e-14);
}

#[test]
fn bad_frequencies_are_refused() {
    let model = SteadyModel::new(&default_at(1.5), SteadyParams::default()).unwrap();
    for f in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = model.solve(f).unwrap_err();
        assert!(e.to_string().contains("frequency_hz"), "{e}");
    }
}

#[test]
fn rigid_tails_do_not_swim() {
    // Scallop theorem: a rigid body driven through one reciprocal degree of
    // freedom cannot swim. For a rigid robot the force balance makes Y_h a
    // real multiple of theta, so every mean force vanishes; what is left is
    // the elastic correction, U ~ Sp^4 ~ 1 / E: stiffening the tails by 1e4
    // must cut the velocity by 1e4.
    let sw = default_at(1.5);
    let u = |k: f64| {
        let stiff = |t: twotail::swimmer::Tail| twotail::swimmer::Tail {
            youngs_modulus: t.youngs_modulus * k,
            shear_modulus: t.shear_modulus * k,
            ..t
        };
        let s = Swimmer {
            tail_a: sw.tail_a.map(stiff),
            tail_b: sw.tail_b.map(stiff),
            ..sw
        };
        solve(&s, 3.0, BeamModel::EulerBernoulli).velocity
    };
    let (u4, u8) = (u(1e4), u(1e8));
    assert!(u4 != 0.0 && (u4 / u8 / 1e4 - 1.0).abs() < 1e-3, "{u4} {u8}");
    assert!(u4.abs() < 1e-3 * u(1.0).abs());
}

#[test]
fn a_balance_residual_above_the_tolerance_is_an_error() {
    let sw = default_at(1.5);
    let ok = solve(&sw, 5.0, BeamModel::TimoshenkoRayleigh);
    assert!(ok.balance_residual > 0.0 && ok.balance_residual < 1e-12);
    let strict = SteadyParams {
        max_residual: ok.balance_residual / 2.0,
        ..SteadyParams::default()
    };
    let e = SteadyModel::new(&sw, strict)
        .unwrap()
        .solve(5.0)
        .unwrap_err();
    assert!(matches!(e, twotail::Error::Numerical { .. }), "{e}");
    assert!(e.to_string().contains("balance"), "{e}");
}

/// The lean solve of a map's point (reused tail responses, no shapes) is
/// the full solve bit for bit in every number, on both the series path (low
/// frequencies, stiff short tails) and the modal one, with a reused
/// response of the right tail and with one of another frequency (ignored).
#[test]
fn the_lean_solve_is_the_full_solve_without_its_shapes() {
    let sw = default_at(1.5);
    let model = SteadyModel::new(&sw, SteadyParams::default()).unwrap();
    for f in [0.05, 0.3, 2.0, 7.5, 40.0] {
        let full = model.solve(f).unwrap();
        assert!(full.shape_a.is_some() && full.shape_b.is_some());
        let here = [model.tail_response(0, f), None];
        let elsewhere = [
            model.tail_response(0, 2.0 * f),
            model.tail_response(1, 3.0 * f),
        ];
        for known in [[None, None], here, elsewhere] {
            let lean = model.solve_with(f, &known).unwrap();
            assert!(lean.shape_a.is_none() && lean.shape_b.is_none());
            let numbers = |s: &SteadySolution| {
                [
                    s.velocity,
                    s.head_angle.re,
                    s.head_angle.im,
                    s.head_lateral.re,
                    s.thrust_head,
                    s.thrust_a,
                    s.thrust_b,
                    s.balance_residual,
                    s.sperm_numbers[0],
                    s.sperm_numbers[1],
                ]
                .map(f64::to_bits)
            };
            assert_eq!(numbers(&lean), numbers(&full), "{f} Hz");
        }
    }
}
