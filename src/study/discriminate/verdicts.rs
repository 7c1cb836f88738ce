//! What a discrimination study says, data set by data set, in sentences:
//! the best variant of each data set, how many variants the data accept,
//! what the best says of the groups measured without a reversal, and the
//! parameters each data set cannot identify.

use super::report::{fitted, no_reversal_verdict};
use super::{DataSet, DiscriminateSpec, Discrimination};
use crate::data::parameter::Parameter;

/// The p-value below which a fit is called rejected.
pub const REJECTED_BELOW_P: f64 = 0.05;

/// `reversals alone`, `speeds alone` or `joint, speeds' sd 5 um/s`.
fn data_label(data: DataSet, sd: Option<f64>) -> String {
    match (data, sd) {
        (DataSet::Reversals, _) => "reversals alone".into(),
        (DataSet::Speeds, Some(sd)) => format!("speeds alone (sd {sd} um/s)"),
        (DataSet::Speeds, None) => "speeds alone".into(),
        (DataSet::Joint, Some(sd)) => format!("joint, speeds' sd {sd} um/s"),
        (DataSet::Joint, None) => "joint".into(),
    }
}

/// One sentence on the fits of `data` at the speed sd `sd`.
pub fn verdict(d: &Discrimination, data: DataSet, sd: Option<f64>) -> String {
    let fits = fitted(d, data, sd);
    let label = data_label(data, sd);
    let Some((v, (r, _))) = d.best(data, sd) else {
        return format!("- **{label}**: no variant could be fitted.\n");
    };
    let accepted = fits
        .iter()
        .filter(|(_, (f, _))| f.goodness.p_value.is_some_and(|p| p >= REJECTED_BELOW_P))
        .count();
    let p = r.goodness.p_value.map_or("undefined (no dof)".into(), |p| {
        crate::study::fit::render::sig(p, 2)
    });
    let groups = no_reversal_verdict(r);
    let groups = if groups.is_empty() {
        String::new()
    } else {
        format!("; of the groups without a reversal it says {groups}")
    };
    format!(
        "- **{label}**: lowest AIC {:.1} for variant {} ({}, {}, fitting {}: {}), chi2 {:.1} on {} dof, p {p}{groups}; {accepted} of {} variants fitted have p >= {REJECTED_BELOW_P}{}.\n",
        r.goodness.aic,
        v.number,
        v.geometry,
        v.fluid(),
        v.set_name(),
        crate::study::fit::render::estimates_label(r),
        r.chi_square,
        r.dof,
        fits.len(),
        consistent(&fits),
    )
}

/// `, K of which ...`: how many accepted fits also predict no reversal
/// where none was measured, and the one of highest p among them.
fn consistent(fits: &[(&super::Variant, &crate::study::fit::render::Fitted)]) -> String {
    let ok = |f: &crate::study::fit::FitResult| {
        f.goodness.p_value.is_some_and(|p| p >= REJECTED_BELOW_P)
            && !f.no_reversal.is_empty()
            && f.no_reversal.iter().all(|c| c.consistent)
    };
    let both: Vec<_> = fits.iter().filter(|(_, (f, _))| ok(f)).collect();
    let best = both.iter().max_by(|a, b| {
        let p = |x: &&&(&super::Variant, &crate::study::fit::render::Fitted)| {
            x.1.0.goodness.p_value.unwrap_or(0.0)
        };
        p(a).total_cmp(&p(b))
    });
    match best {
        None => String::new(),
        Some((v, (f, _))) => format!(
            ", {} of which also predict no reversal where none was measured (highest p: variant {}, {}, {}, fitting {}, p {})",
            both.len(),
            v.number,
            v.geometry,
            v.fluid(),
            v.set_name(),
            crate::study::fit::render::sig(f.goodness.p_value.unwrap_or(0.0), 2),
        ),
    }
}

/// A parameter some fits of one data set set aside: how many variants fit
/// it, how many set it aside, and the other parameters of those.
struct SetAside {
    parameter: Parameter,
    fitted: usize,
    aside: usize,
    beside: Vec<Parameter>,
}

/// The parameters that the fits of `data` (at `sd`) set aside.
fn set_aside(d: &Discrimination, data: DataSet, sd: Option<f64>) -> Vec<SetAside> {
    let mut out: Vec<SetAside> = Vec::new();
    for (v, (r, _)) in fitted(d, data, sd) {
        for &p in &v.parameters {
            let aside = r
                .estimates
                .iter()
                .any(|e| e.parameter == p && !e.identifiable);
            let i = match out.iter().position(|x| x.parameter == p) {
                Some(i) => i,
                None => {
                    let fresh = SetAside {
                        parameter: p,
                        fitted: 0,
                        aside: 0,
                        beside: Vec::new(),
                    };
                    out.push(fresh);
                    out.len() - 1
                }
            };
            let x = &mut out[i];
            x.fitted += 1;
            if aside {
                x.aside += 1;
                let others = v.parameters.iter().filter(|&&q| q != p);
                for &q in others {
                    if !x.beside.contains(&q) {
                        x.beside.push(q);
                    }
                }
            }
        }
    }
    out.retain(|x| x.aside > 0);
    out
}

/// Why a parameter was set aside, from where it was: in every variant that
/// fits it (the data do not depend on it), or only beside some partners
/// (the data see it and them through one combination).
fn why(x: &SetAside) -> String {
    let p = x.parameter;
    if x.aside == x.fitted {
        let n = x.fitted;
        return format!("{p} in every variant that fits it ({n}: the data do not determine it)");
    }
    let names: Vec<&str> = x.beside.iter().map(|q| q.name()).collect();
    format!(
        "{p} in {} of the {} variants that fit it, only beside {} (the data see them through one combination)",
        x.aside,
        x.fitted,
        names.join(", ")
    )
}

/// The sentence on what `data` cannot identify.
fn identifiability(d: &Discrimination, data: DataSet, sd: Option<f64>) -> String {
    let aside = set_aside(d, data, sd);
    let label = data_label(data, sd);
    if aside.is_empty() {
        return format!("- **{label}**: every fitted parameter is identified in every variant.\n");
    }
    let parts: Vec<String> = aside.iter().map(why).collect();
    format!(
        "- **{label}**: set aside as not identifiable: {}.\n",
        parts.join("; ")
    )
}

/// The summary of the study: one verdict per data set, then what each data
/// set cannot identify and why a fit sets a parameter aside.
pub fn summary(spec: &DiscriminateSpec, d: &Discrimination) -> String {
    let fits: Vec<(DataSet, Option<f64>)> = spec
        .fits()
        .iter()
        .map(|&(data, sd)| (data, spec.effective_sd(data, sd)))
        .collect();
    let mut out = String::from("## What each data set says\n\n");
    for &(data, sd) in &fits {
        out += &verdict(d, data, sd);
    }
    out += "\n## What each data set cannot identify\n\nA fit sets a parameter aside (holds it at its start) when the data's Jacobian has a direction below the noise floor of its finite differences that the parameter dominates: the data do not move with it, or move only with a combination of it and the other fitted parameter.\n\n";
    for &(data, sd) in &fits {
        out += &identifiability(d, data, sd);
    }
    out
}
