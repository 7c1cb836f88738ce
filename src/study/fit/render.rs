//! The report of a fit: the table printed for the user and the JSON
//! document (`fit.json`), for every geometry hypothesis.

use crate::study::fit::{Estimate, FitResult, HeldOut};
use crate::study::produced_by::ProducedBy;
use serde_json::{Value, json};

/// One hypothesis's fit and its leave-one-out check (if run).
pub type Fitted = (FitResult, Option<Vec<HeldOut>>);

/// Root mean square of the held-out normalized errors.
pub fn loo_rms(loo: &[HeldOut]) -> Option<f64> {
    let v: Vec<f64> = loo.iter().filter_map(|h| h.held_out.normalized).collect();
    (!v.is_empty()).then(|| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt())
}

/// The standard error to show first and what it is: the one scaled by
/// `sqrt(chi2 / dof)` when `chi2 / dof > 1` (the scatter exceeds the sds),
/// else the one from the sds as given.
pub fn headline_stderr(e: &Estimate, r: &FitResult) -> Option<(f64, String)> {
    let se = e.stderr?;
    match (e.stderr_scaled, r.goodness.reduced_chi_square) {
        (Some(scaled), Some(red)) if red > 1.0 => Some((
            scaled,
            format!(
                "scaled by sqrt(chi2/dof) = {:.3}; {se:.2e} from the sds alone",
                red.sqrt()
            ),
        )),
        _ => Some((se, "from the sds as given".to_string())),
    }
}

/// `v` to `n` significant digits, fixed from 1e-3 to 1e6 (`153.2`), else
/// scientific (`1.53e-9`).
pub(crate) fn sig(v: f64, n: usize) -> String {
    let magnitude = v.abs().log10().floor();
    if v == 0.0 || !v.is_finite() || !(-3.0..6.0).contains(&magnitude) {
        return if v == 0.0 {
            "0".into()
        } else {
            format!("{v:.*e}", n.saturating_sub(1))
        };
    }
    let decimals = (n as f64 - 1.0 - magnitude).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// A value and its standard error as people read them: the error to two
/// significant digits, the value to the same decimal place, with a shared
/// power of ten outside [1e-3, 1e5): `2.93 +- 0.29`, `(5.80 +- 0.54)e8`.
fn plus_minus(v: f64, se: f64) -> String {
    if se.is_nan() || se >= v.abs() {
        // An error as large as the value: each to two digits.
        return format!("{} +- {}", sig(v, 2), sig(se, 2));
    }
    let power = v.abs().log10().floor();
    let exp = if v == 0.0 || (-3.0..5.0).contains(&power) {
        0
    } else {
        power as i32
    };
    let (v, se) = (v / 10f64.powi(exp), se / 10f64.powi(exp));
    let places = (1.0 - se.abs().log10().floor()).clamp(0.0, 12.0) as usize;
    let pair = format!("{v:.places$} +- {se:.places$}");
    if exp == 0 {
        pair
    } else {
        format!("({pair})e{exp}")
    }
}

/// A parameter's name as words and its unit: `radius_um` -> (`radius`,
/// `um`), `magnetic_moment_a_m2` -> (`magnetic moment`, `A m^2`).
fn name_and_unit(name: &str) -> (String, &'static str) {
    const UNITS: [(&str, &str); 7] = [
        ("_a_m2", "A m^2"),
        ("_pa_s", "Pa s"),
        ("_pa", "Pa"),
        ("_um", "um"),
        ("_mt", "mT"),
        ("_rad", "rad"),
        ("_hz", "Hz"),
    ];
    let found = UNITS.iter().find(|(suffix, _)| name.ends_with(suffix));
    let (stem, unit) = found.map_or((name, ""), |(s, u)| (&name[..name.len() - s.len()], *u));
    (stem.replace('_', " "), unit)
}

/// An estimate as the table prints it: `radius 2.93 +- 0.29 um (from the
/// sds as given)`; the files keep every digit.
fn estimate_text(e: &Estimate, r: &FitResult) -> String {
    let (name, unit) = name_and_unit(&e.parameter.to_string());
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let basis = |se: f64| match (e.stderr_scaled, r.goodness.reduced_chi_square) {
        (Some(_), Some(red)) if red > 1.0 => format!(
            "scaled by sqrt(chi2/dof) = {}; {}{unit} from the sds alone",
            sig(red.sqrt(), 3),
            sig(se, 2)
        ),
        _ => "from the sds as given".to_string(),
    };
    let mut s = match (headline_stderr(e, r), e.stderr) {
        (Some((shown, _)), Some(se)) => {
            format!(
                "{name} {}{unit} ({})",
                plus_minus(e.value, shown),
                basis(se)
            )
        }
        _ => format!(
            "{name} {}{unit} (not identifiable from these data)",
            sig(e.value, 4)
        ),
    };
    if e.at_bound {
        s.push_str(" [at a bound]");
    }
    s
}

/// The fitted values of `r` as a picture states them, with µ and ±:
/// `radius 2.59 ± 0.25 µm`, the error as the table gives it (`radius 2.4
/// µm, not identifiable` without one).
pub fn estimates_label(r: &FitResult) -> String {
    let one = |e: &Estimate| {
        let (name, unit) = name_and_unit(&e.parameter.to_string());
        let unit = match unit {
            "" => String::new(),
            "um" => " µm".to_string(),
            "A m^2" => " A m²".to_string(),
            u => format!(" {u}"),
        };
        match headline_stderr(e, r) {
            Some((se, _)) => format!(
                "{name} {}{unit}",
                plus_minus(e.value, se).replace("+-", "±")
            ),
            None => format!("{name} {}{unit}, not identifiable", sig(e.value, 3)),
        }
    };
    r.estimates.iter().map(one).collect::<Vec<_>>().join(", ")
}

/// The table of every hypothesis: estimates, residuals, checks, and the
/// hypotheses side by side.
pub fn fit_table(results: &[Fitted]) -> String {
    let mut out = String::new();
    for (r, loo) in results {
        out += &hypothesis_table(r, loo.as_deref());
    }
    if results.len() > 1 {
        out += "hypotheses side by side (same data, same fitted parameters):\n";
        out += "  geometry        chi2/dof   p-value      AIC     AICc    trend      no-reversal rows    loo rms (sd)\n";
        for (r, loo) in results {
            out += &side_by_side(r, loo.as_deref());
        }
        out += &format!("  ({})\n", results[0].0.sd.describe());
        if let Some(sd) = results[0].0.assumed_speed_sd {
            out += &format!("  (the speeds weighted by an ASSUMED sd of {sd} um/s)\n");
        }
    }
    out
}

/// One hypothesis: its estimates, its residuals (and held-out ones), the
/// rows without a reversal, the trend and the leave-one-out rms.
fn hypothesis_table(r: &FitResult, loo: Option<&[HeldOut]>) -> String {
    let mut out = format!(
        "geometry {} ({} model): {}{}\n",
        r.geometry,
        r.model,
        statistics_line(r),
        if r.converged { "" } else { " (NOT converged)" }
    );
    out += &format!("  {}\n", r.sd.describe());
    if let Some(sd) = r.assumed_speed_sd {
        out += &format!(
            "  every statistic here weights the speeds by an ASSUMED sd of {sd} um/s (the paper gives none)\n"
        );
    }
    for e in &r.estimates {
        out += &format!("  {}\n", estimate_text(e, r));
    }
    out += "  observation                  observed      sd  sd_eff   predicted  (pred-obs)/sd_eff";
    out += if loo.is_some() {
        "   held-out (pred-obs)/sd_eff\n"
    } else {
        "\n"
    };
    let predicted = |p: Option<f64>| p.map_or("none".into(), |p| format!("{p:.4}"));
    let normalized = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:+.3}"));
    for (k, res) in r.residuals.iter().enumerate() {
        let o = &res.observation;
        out += &format!(
            "  {:<26} {:>10.4} {:>7.3} {:>7} {:>11} {:>18}",
            o.label(),
            o.observed,
            o.sd,
            res.sd_effective.map_or("-".into(), |v| format!("{v:.3}")),
            predicted(res.predicted),
            normalized(res.normalized),
        );
        if let Some(loo) = loo {
            let h = &loo[k].held_out;
            out += &format!(
                " {:>11} {:>13}",
                predicted(h.predicted),
                normalized(h.normalized)
            );
        }
        out += "\n";
    }
    out + &checks(r, loo)
}

/// [`statistics_text`] as the table prints it, to four significant digits
/// (`chi2 = 153.2`).
fn statistics_line(r: &FitResult) -> String {
    let g = &r.goodness;
    let opt = |v: Option<f64>, n: usize| v.map_or("undefined".into(), |v| sig(v, n));
    format!(
        "chi2 = {} with {} dof: chi2/dof = {}, p = {}, AIC = {}, AICc = {}",
        sig(g.chi_square, 4),
        g.dof,
        opt(g.reduced_chi_square, 4),
        opt(g.p_value, 2),
        sig(g.aic, 4),
        opt(g.aicc, 4),
    )
}

/// `chi2 = 14.0 with 2 dof: chi2/dof = 7.0, p = 9.1e-4, AIC = 16.0, AICc
/// undefined`, every digit (a fitted robot's provenance records it).
pub fn statistics_text(r: &FitResult) -> String {
    let g = &r.goodness;
    let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("undefined".into(), f);
    format!(
        "chi2 = {:.4} with {} dof: chi2/dof = {}, p = {}, AIC = {:.3}, AICc = {}",
        g.chi_square,
        g.dof,
        opt(g.reduced_chi_square, &|v| format!("{v:.3}")),
        opt(g.p_value, &|v| format!("{v:.3e}")),
        g.aic,
        opt(g.aicc, &|v| format!("{v:.3}")),
    )
}

/// The rows without a reversal, the trend and the leave-one-out rms.
fn checks(r: &FitResult, loo: Option<&[HeldOut]>) -> String {
    let mut out = String::new();
    for c in &r.no_reversal {
        let model = if c.consistent {
            "agrees (none)".to_string()
        } else {
            let list: Vec<String> = c.predicted_hz.iter().map(|f| format!("{f:.3}")).collect();
            format!("reverses at {} Hz", list.join(", "))
        };
        out += &format!(
            "  ratio {}: observed no reversal in {}-{} Hz; model {model}\n",
            c.ratio, c.band_hz.0, c.band_hz.1,
        );
    }
    if let Some(t) = r.trend_matches {
        let trend = if t {
            "as measured"
        } else {
            "OPPOSITE to the measurement"
        };
        out += &format!("  trend of reversal frequency with ratio: {trend}\n");
    }
    if let Some(rms) = loo.and_then(loo_rms) {
        out += &format!("  leave-one-out: rms held-out error {rms:.3} sd\n");
    }
    out
}

/// One line of the side-by-side table.
fn side_by_side(r: &FitResult, loo: Option<&[HeldOut]>) -> String {
    let nr = &r.no_reversal;
    let g = &r.goodness;
    format!(
        "  {:<14} {:>9} {:>9} {:>8.3} {:>8} {:>9} {:>18} {:>14}\n",
        r.geometry.name(),
        if r.dof > 0 {
            format!("{:.3}", r.chi_square / r.dof as f64)
        } else {
            format!("{:.3}/0", r.chi_square)
        },
        g.p_value.map_or("-".into(), |p| format!("{p:.2e}")),
        g.aic,
        g.aicc.map_or("-".into(), |v| format!("{v:.3}")),
        r.trend_matches
            .map_or("-", |t| if t { "matches" } else { "opposite" }),
        if nr.is_empty() {
            "-".to_string()
        } else {
            format!(
                "{}/{} consistent",
                nr.iter().filter(|c| c.consistent).count(),
                nr.len()
            )
        },
        loo.and_then(loo_rms)
            .map_or("-".into(), |v| format!("{v:.3}")),
    )
}

/// One hypothesis as JSON.
pub fn hypothesis_json(r: &FitResult, loo: &Option<Vec<HeldOut>>) -> Value {
    let fitted: serde_json::Map<String, Value> = r
        .estimates
        .iter()
        .map(|e| {
            (
                e.parameter.name().to_string(),
                json!({
                    "value": e.value,
                    "stderr_headline": headline_stderr(e, r).map(|h| h.0),
                    "stderr_headline_is": headline_stderr(e, r).map(|h| h.1),
                    "stderr": e.stderr,
                    "stderr_scaled": e.stderr_scaled,
                    "identifiable": e.identifiable,
                    "at_bound": e.at_bound,
                    "start": e.start,
                    "bounds": [e.bounds.0, e.bounds.1],
                }),
            )
        })
        .collect();
    json!({
        "geometry": r.geometry.name(),
        "model": r.model,
        "fitted": fitted,
        "objective_chi_square": r.chi_square,
        "dof": r.dof,
        "reduced_chi_square": r.goodness.reduced_chi_square,
        "p_value": r.goodness.p_value,
        "aic": r.goodness.aic,
        "aicc": r.goodness.aicc,
        "aic_variance_term": r.goodness.variance_term,
        "undefined": r.goodness.undefined,
        "sd_meaning": r.sd.name(),
        "sd_note": r.sd.describe(),
        "assumed_speed_sd_um_s": r.assumed_speed_sd,
        "converged": r.converged,
        "iterations": r.iterations,
        "correlation": r.correlation,
        "trend_matches": r.trend_matches,
        "residuals": r.residuals,
        "no_reversal": r.no_reversal,
        "leave_one_out": loo,
        "leave_one_out_rms_sd": loo.as_deref().and_then(loo_rms),
        "robot": r.robot,
    })
}

/// The whole `fit.json`: the best hypothesis (`best`) at the top level,
/// what produced it, and every hypothesis.
pub fn fit_json(results: &[Fitted], best: usize, labels: &ProducedBy) -> Value {
    let mut doc = hypothesis_json(&results[best].0, &results[best].1);
    let obj = doc.as_object_mut().expect("an object");
    obj.insert("produced_by".into(), labels.json("twotail fit", json!({})));
    obj.insert(
        "hypotheses".into(),
        Value::Array(results.iter().map(|(r, l)| hypothesis_json(r, l)).collect()),
    );
    doc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summaries_round_to_what_the_error_allows() {
        assert_eq!(plus_minus(2.933291, 0.2851), "2.93 +- 0.29");
        assert_eq!(plus_minus(5.8e8, 5.4e7), "(5.80 +- 0.54)e8");
        assert_eq!(plus_minus(2.78e-9, 4.1e-11), "(2.780 +- 0.041)e-9");
        assert_eq!(plus_minus(5.0, 1234.0), "5.0 +- 1234");
        assert_eq!(sig(153.16, 4), "153.2");
        assert_eq!(sig(9925502423.19, 4), "9.926e9");
        assert_eq!(sig(6.6e-13, 2), "6.6e-13");
        assert_eq!(
            name_and_unit("magnetic_moment_a_m2"),
            ("magnetic moment".into(), "A m^2")
        );
        assert_eq!(
            name_and_unit("viscosity_pa_s"),
            ("viscosity".into(), "Pa s")
        );
        assert_eq!(name_and_unit("ratio"), ("ratio".into(), ""));
    }
}
