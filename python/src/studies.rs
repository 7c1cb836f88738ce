//! Calibration, uncertainty, inverse design, comparison, discrimination
//! and indentation: `twotail fit`, `uncertainty`, `design reversal`,
//! `compare`, `discriminate`, `indent`,
//! each returning its files by name ([`files`]). Every argument left out
//! takes the library's default.

use crate::call::compute;
use crate::convert::{Kw, files, to_py};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use twotail::data::geometry::Geometry;
use twotail::run::JobSpec;
use twotail::run::monte_carlo_request::McRequest;
use twotail::study::design::{DEFAULT_MAX_RATIO, ReversalTarget};
use twotail::study::fit::{FitAsk, FitFiles, SdMeaning};

/// The result of a call: a dict.
type Out<'py> = PyResult<Bound<'py, PyDict>>;

/// `sd=` as the library takes it, or `default`.
fn sd(kw: &Kw<'_, '_>, default: SdMeaning) -> PyResult<SdMeaning> {
    let given = kw.get::<String>("sd")?;
    given.map_or(Ok(default), |s| SdMeaning::parse("sd", &s).map_err(to_py))
}

/// Calibrates robot parameters, as `twotail fit` (`fit.json`, and
/// `robot.json` the best hypothesis's robot).
pub fn fit<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> Out<'py> {
    let d = FitAsk::default();
    let (reference, config) = kw.robot(&[])?;
    let (given, text) = (kw.any("speeds_robot"), kw.get("speeds_robot_json")?);
    let some = given.is_some() || text.is_some();
    let speeds = some.then(|| crate::convert::robot_of(given.as_ref(), text));
    let speeds = speeds.transpose()?;
    let bounds: Vec<(String, (f64, f64))> = kw.get("bounds")?.unwrap_or_default();
    let bound = |(name, (lo, hi)): (String, (f64, f64))| {
        twotail::study::fit::bound("bounds", &name, lo, hi)
    };
    let ask = FitAsk {
        reference,
        config,
        speeds_config: speeds.as_ref().and_then(|r| r.1.clone()),
        speed_robot: speeds.map(|r| r.0),
        reversals: kw.measured("reversals")?,
        speeds: kw.measured("speeds")?,
        sd: sd(kw, d.sd)?,
        model: kw.model()?,
        fit: kw.text("fit", &d.fit)?,
        bounds: bounds
            .into_iter()
            .map(bound)
            .collect::<twotail::Result<_>>()
            .map_err(to_py)?,
        geometry: kw.text("geometry", &d.geometry)?,
        leave_one_out: kw.get("leave_one_out")?.unwrap_or(d.leave_one_out),
    };
    let (request, labels) = ask.request().map_err(to_py)?;
    let f = FitFiles {
        out: "fit.json".into(),
        robot: Some("robot.json".into()),
        ..FitFiles::default()
    };
    let outputs = compute(py, kw, move |_| {
        request.run(&|_| {})?.outputs(&request, &labels, &f)
    })?;
    files(py, &outputs)
}

/// Propagates measurement spreads by Monte Carlo, as `twotail
/// uncertainty` (`summary.json`, `samples.csv`).
pub fn uncertainty<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> Out<'py> {
    let d = McRequest::default();
    let frequencies = match kw.any("speed_at") {
        Some(_) => kw
            .grid("speed_at", "", &twotail::domain::FREQUENCY_HZ)?
            .values()
            .to_vec(),
        None => Vec::new(),
    };
    let paper = kw
        .get::<String>("groups")
        .is_ok_and(|g| g.as_deref() == Some("paper"));
    let group_table = if paper { None } else { kw.measured("groups")? };
    let (reference, config) = kw.robot(&[])?;
    let request = McRequest {
        reference,
        config,
        model: kw.model()?,
        geometry: kw.parsed_with("geometry", d.geometry, Geometry::parse)?,
        vary: kw.get("vary")?.unwrap_or_default(),
        groups: if paper {
            Some("paper".into())
        } else {
            group_table.as_ref().map(|t| t.label())
        },
        group_table,
        samples: kw.get("samples")?.unwrap_or(d.samples),
        seed: kw.get("seed")?.unwrap_or(d.seed),
        frequencies,
        bins: kw.get("bins")?.unwrap_or(d.bins),
        ..d
    };
    let (spec, _) = request.spec().map_err(to_py)?;
    crate::grids::job_result(py, kw, JobSpec::MonteCarlo(spec))
}

/// The ratio for a target reversal frequency, as `twotail design
/// reversal` (`design_reversal.json`, `.csv`).
pub fn design_reversal<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> Out<'py> {
    let (reference, label) = kw.robot(&[("tails.ratio", "target_hz (the ratio found)")])?;
    let geometry = kw.parsed_with("geometry", Geometry::FixedShort, Geometry::parse)?;
    let max = kw.get("max_ratio")?.unwrap_or(DEFAULT_MAX_RATIO);
    let search = (kw.get("target_hz")?.unwrap_or(f64::NAN), max);
    let target = ReversalTarget::new(reference, geometry, kw.model()?, search, label);
    target.validate().map_err(to_py)?;
    let design = Path::new("design");
    let outputs = compute(py, kw, move |_| target.outputs(&target.designs()?, design))?;
    files(py, &outputs)
}

/// Measurements beside the paper's model and this crate's, as `twotail
/// compare`.
pub fn compare<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> Out<'py> {
    use twotail::study::compare::{CompareRequest, comparison_outputs};
    let d = CompareRequest::default();
    let request = CompareRequest {
        speeds_config: kw.get("speeds_robot")?,
        reversals: kw.measured("reversals")?,
        speeds: kw.measured("speeds")?,
        models: kw.text("models", &d.models)?,
        geometry: kw.text("geometry", &d.geometry)?,
        segments: kw.get("segments")?,
        sd: sd(kw, d.sd)?,
        ..d
    };
    let (reference, label) = kw.robot(&[])?;
    let spec = request.spec_with(reference, label).map_err(to_py)?;
    let out = Path::new("compare");
    let outputs = compute(py, kw, move |_| {
        comparison_outputs(&spec, &spec.compute()?, out)
    })?;
    files(py, &outputs)
}

/// Which model explains the measurements, as `twotail discriminate`
/// (`discriminate.json`; `progress` counts the variants).
pub fn discriminate<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> Out<'py> {
    use twotail::study::discriminate::{DiscriminateRequest, discrimination_outputs};
    let d = DiscriminateRequest::default();
    let request = DiscriminateRequest {
        speeds_config: kw.get("speeds_robot")?,
        reversals: kw.measured("reversals")?,
        speeds: kw.measured("speeds")?,
        model: kw.text("model", &d.model)?,
        segments: kw.get("segments")?,
        geometry: kw.text("geometry", &d.geometry)?,
        sets: kw.text("sets", &d.sets)?,
        fluids: kw.text("fluid", &d.fluids)?,
        wall_start_um: kw.get("wall_start_um")?.unwrap_or(d.wall_start_um),
        speed_sds_um_s: kw.get("speed_sd_um_s")?,
        leave_one_out: kw.get("leave_one_out")?.unwrap_or(d.leave_one_out),
        sd: sd(kw, d.sd)?,
        ..d
    };
    let (reference, label) = kw.robot(&[])?;
    let spec = request.spec_with(reference, label).map_err(to_py)?;
    let out = Path::new("discriminate");
    let outputs = compute(py, kw, move |c| {
        discrimination_outputs(&spec, &spec.compute(c)?, out)
    })?;
    files(py, &outputs)
}

/// The tail modulus from indentation curves `curves=`, as `twotail
/// indent` (`indent.csv`, `robot.json` with the mean modulus, and `file`
/// the curves' names).
pub fn indent<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> Out<'py> {
    use twotail::data::indent::{DEFAULT_TIP_RADIUS_UM, IndentParams, Tip};
    let d = IndentParams::default();
    let radius_um = kw.get("tip_radius_um")?.unwrap_or(DEFAULT_TIP_RADIUS_UM);
    let params = IndentParams {
        tip: Tip::new(kw.parsed("tip", Default::default())?, radius_um / 1e6),
        tip_modulus: kw.get("tip_modulus_pa")?.unwrap_or(d.tip_modulus),
        tip_poisson: kw.get("tip_poisson")?.unwrap_or(d.tip_poisson),
        sample_poisson: kw.get("sample_poisson")?.unwrap_or(d.sample_poisson),
        epsilon: kw.get("epsilon")?.unwrap_or(d.epsilon),
        fit_fraction: kw.get("fit_fraction")?.unwrap_or(d.fit_fraction),
    };
    let base = kw
        .robot(&[("tails.youngs_modulus_pa", "the indentation")])?
        .0;
    let curves: Vec<PathBuf> = kw.get("curves")?.unwrap_or_default();
    let analyse = twotail::study::indentation::analyse_curves;
    let set = compute(py, kw, move |_| analyse(&curves, &params))?;
    let f = twotail::study::indentation::IndentFiles {
        table: Some("indent.csv".into()),
        robot: Some(("robot.json".into(), base)),
        pictures: None,
    };
    let out = files(py, &set.outputs(&f).map_err(to_py)?)?;
    out.set_item("file", set.names())?;
    Ok(out)
}
