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

fn estimate_text(e: &Estimate, r: &FitResult) -> String {
    let mut s = match headline_stderr(e, r) {
        Some((se, basis)) => format!("{} = {:.6e} +- {:.2e} ({basis})", e.parameter, e.value, se),
        None => format!(
            "{} = {:.6e} (not identifiable from these data)",
            e.parameter, e.value
        ),
    };
    if e.at_bound {
        s.push_str(" [at a bound]");
    }
    s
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
        statistics_text(r),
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

/// `chi2 = 14.0 with 2 dof: chi2/dof = 7.0, p = 9.1e-4, AIC = 16.0, AICc
/// undefined`.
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
