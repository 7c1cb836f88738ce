//! The discrimination study through the library: its variants, its data
//! sets and the statistics that must hold between them.

use twotail::study::discriminate::{DataSet, DiscriminateRequest, SetChoice};

/// The quick subset on the fixed-long geometry in unbounded fluid, with
/// the joint fit at `sds`.
fn quick(sds: Vec<f64>, loo: bool) -> twotail::study::discriminate::DiscriminateSpec {
    DiscriminateRequest {
        sets: "quick".into(),
        geometry: "fixed-long".into(),
        fluids: "unbounded".into(),
        speed_sds_um_s: Some(sds),
        leave_one_out: loo,
        ..DiscriminateRequest::default()
    }
    .spec()
    .unwrap()
}

#[test]
fn every_pair_of_the_fittable_parameters_is_a_set_and_the_wall_sets_are_near_the_wall() {
    let sets = SetChoice::All.sets();
    assert_eq!(sets.len(), 1 + 45);
    let spec = DiscriminateRequest::default().spec().unwrap();
    let variants = spec.variants();
    // Per geometry: 46 sets near the wall, 37 (those without the wall) unbounded.
    assert_eq!(variants.len(), 3 * (46 + 37));
    assert!(variants.iter().all(|v| {
        v.near_wall
            || !v
                .parameters
                .contains(&twotail::data::parameter::Parameter::WallDistanceUm)
    }));
    assert_eq!(
        variants.iter().map(|v| v.number).collect::<Vec<_>>(),
        (1..=variants.len()).collect::<Vec<_>>()
    );
}

#[test]
fn the_data_sets_hold_what_they_say() {
    let spec = quick(vec![2.0, 5.0], false);
    let rev = spec.data(DataSet::Reversals, None);
    assert!(rev.speeds.is_empty() && rev.reversals.len() == 4);
    let speeds = spec.data(DataSet::Speeds, None);
    // The speeds alone keep the group without a reversal as a check only.
    assert!(
        speeds.reversals.iter().all(|r| r.reversal_hz.is_none()) && speeds.reversals.len() == 1
    );
    assert_eq!(speeds.speeds.len(), 6);
    let joint = spec.data(DataSet::Joint, Some(5.0));
    assert!(joint.speeds.iter().all(|s| s.sd_um_s == Some(5.0)));
    assert_eq!(spec.fits().len(), 4);
    // Without leave-one-out: one fit per cell.
    assert_eq!(spec.fit_count(), 2 * 4);
}

#[test]
fn the_speeds_alone_and_the_joint_fits_obey_their_statistics() {
    let spec = quick(vec![2.0, 10.0], false);
    let d = spec.compute(&twotail::progress::Silent).unwrap();
    let fit = |v: usize, k: usize| &d.cells[v][k].outcome.as_ref().unwrap().0;
    // The radius and moment from the speeds alone at their given sd 2 um/s:
    // the chi2 164.7 on 4 dof.
    let speeds = fit(1, 1);
    assert!(
        (speeds.chi_square - 164.7).abs() < 0.05,
        "{}",
        speeds.chi_square
    );
    assert_eq!(speeds.dof, 4);
    // The reversals cannot identify the moment: it is set aside.
    let rev = fit(1, 0);
    assert!(rev.estimates.iter().any(|e| !e.identifiable));
    // A joint fit's chi2 is the sum of its squared normalised residuals,
    // and a larger assumed speed sd can only lower it.
    for k in [2, 3] {
        let j = fit(1, k);
        let parts: f64 = j
            .residuals
            .iter()
            .filter_map(|r| r.normalized)
            .map(|z| z * z)
            .sum();
        assert!((parts - j.chi_square).abs() < 1e-9 * j.chi_square.max(1.0));
    }
    assert!(fit(1, 3).chi_square < fit(1, 2).chi_square);
    // The speeds alone minimise the speeds' part: the joint fit at the same
    // sd cannot do better on it.
    let speed_part = |r: &twotail::study::fit::FitResult| -> f64 {
        r.residuals
            .iter()
            .filter(|x| x.observation.kind == "speed")
            .filter_map(|x| x.normalized)
            .map(|z| z * z)
            .sum()
    };
    assert!(speed_part(speeds) <= speed_part(fit(1, 2)) + 1e-6);
    assert_eq!(d.best(DataSet::Joint, Some(2.0)).unwrap().0.number, 2);
}

#[test]
fn the_nonlocal_hydrodynamics_adds_variants_with_their_own_model() {
    let request = |hydro: &str, model: &str| DiscriminateRequest {
        sets: "radius_um".into(),
        geometry: "fixed-long".into(),
        hydros: hydro.into(),
        model: model.into(),
        ..DiscriminateRequest::default()
    };
    let spec = request("rft,nonlocal", "steady").spec().unwrap();
    let variants = spec.variants();
    // Two fluids, each under both hydrodynamics.
    assert_eq!(variants.len(), 4);
    let nonlocal: Vec<_> = variants
        .iter()
        .filter(|v| v.hydro == twotail::hydro::Hydrodynamics::Nonlocal)
        .collect();
    assert_eq!(nonlocal.len(), 2);
    assert!(nonlocal.iter().all(|v| v.fluid().ends_with("(nonlocal)")));
    let fit = spec.request(nonlocal[0], spec.data(DataSet::Reversals, None));
    assert!(fit.predictor.model.is_nonlocal());
    let rft = spec.request(&variants[0], spec.data(DataSet::Reversals, None));
    assert!(!rft.predictor.model.is_nonlocal() && variants[0].fluid() == "unbounded");
    for (hydro, model) in [
        ("nonlocal", "nonlinear"),
        ("rft,rft", "steady"),
        ("bem", "steady"),
    ] {
        let e = request(hydro, model).spec().unwrap_err();
        assert!(e.to_string().contains("hydro"), "{hydro} {model}: {e}");
    }
}
