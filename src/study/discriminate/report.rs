//! The files of a discrimination study: its table as CSV
//! (`discriminate.csv`), JSON (`discriminate.json`) and Markdown
//! (`discriminate.md`), and its pictures.

use super::{Cell, DataSet, DiscriminateSpec, Discrimination, Variant};
use crate::error::Result;
use crate::fs::Outputs;
use crate::study::fit::render::{Fitted, headline_stderr, loo_rms};
use crate::study::fit::{Estimate, FitResult};
use serde_json::{Value, json};
use std::path::Path;

/// The columns of `discriminate.csv`, before one triple
/// `parameter_K,value_K,stderr_K` per fitted parameter.
const HEAD: [&str; 6] = [
    "variant",
    "geometry",
    "fluid",
    "fitted",
    "data",
    "speed_sd_um_s",
];
/// The columns after the estimates.
const TAIL: [&str; 11] = [
    "not_identified",
    "chi2",
    "chi2_reversals",
    "chi2_speeds",
    "dof",
    "p",
    "aic",
    "loo_rms_sd",
    "no_reversal_groups",
    "converged",
    "error",
];

/// `v` in its shortest round-trip form.
fn number(v: f64) -> String {
    ryu::Buffer::new().format(v).to_string()
}

/// `v` with 3 significant digits for the Markdown table.
fn short(v: f64) -> String {
    crate::study::fit::render::sig(v, 3)
}

/// The sum of the squared normalised residuals of the observations of
/// `kind` (`reversal` or `speed`); `None` if the fit has none.
pub fn chi2_of(r: &FitResult, kind: &str) -> Option<f64> {
    let z: Vec<f64> = r
        .residuals
        .iter()
        .filter(|x| x.observation.kind == kind)
        .filter_map(|x| x.normalized)
        .collect();
    (!z.is_empty()).then(|| z.iter().map(|z| z * z).sum())
}

/// What the fitted model says of the groups measured without a reversal
/// in the band: `none in the band, as measured` or `reverses at 12.3 Hz`
/// (each group, `; `-separated); empty without such groups.
pub fn no_reversal_verdict(r: &FitResult) -> String {
    let one = |c: &crate::study::fit::NoReversalCheck| {
        if c.consistent {
            format!("ratio {}: none in the band, as measured", c.ratio)
        } else {
            let f: Vec<String> = c.predicted_hz.iter().map(|f| format!("{f:.2}")).collect();
            format!("ratio {}: reverses at {} Hz", c.ratio, f.join(", "))
        }
    };
    r.no_reversal.iter().map(one).collect::<Vec<_>>().join("; ")
}

/// The parameters a fit set aside as not identifiable, `+`-joined.
fn not_identified(r: &FitResult) -> String {
    let names: Vec<&str> = r
        .estimates
        .iter()
        .filter(|e| !e.identifiable)
        .map(|e| e.parameter.name())
        .collect();
    names.join("+")
}

/// An estimate's value and headline standard error (empty if it has none).
fn estimate_cells(e: &Estimate, r: &FitResult) -> [String; 3] {
    let se = headline_stderr(e, r).map_or(String::new(), |(se, _)| number(se));
    [e.parameter.name().to_string(), number(e.value), se]
}

/// The header of `discriminate.csv` for sets of at most `k` parameters.
fn header(k: usize) -> Vec<String> {
    let mut h: Vec<String> = HEAD.map(String::from).to_vec();
    for i in 1..=k {
        h.extend([
            format!("parameter_{i}"),
            format!("value_{i}"),
            format!("stderr_{i}"),
        ]);
    }
    h.extend(TAIL.map(String::from));
    h
}

/// The cells of one line: a variant's fit `c`, estimates padded to `k`.
fn line(v: &Variant, c: &Cell, k: usize) -> Vec<String> {
    let sd = c.speed_sd_um_s.map_or(String::new(), number);
    let mut out = vec![
        v.number.to_string(),
        v.geometry.name().to_string(),
        v.fluid().to_string(),
        v.set_name(),
        c.data.name().to_string(),
        sd,
    ];
    let Ok((r, loo)) = &c.outcome else {
        out.extend(std::iter::repeat_n(String::new(), 3 * k + TAIL.len() - 1));
        out.push(c.outcome.as_ref().err().cloned().unwrap_or_default());
        return out;
    };
    for i in 0..k {
        match r.estimates.get(i) {
            Some(e) => out.extend(estimate_cells(e, r)),
            None => out.extend([String::new(), String::new(), String::new()]),
        }
    }
    let g = &r.goodness;
    let loo = loo
        .as_deref()
        .and_then(loo_rms)
        .map_or(String::new(), number);
    out.extend([
        not_identified(r),
        number(r.chi_square),
        chi2_of(r, "reversal").map_or(String::new(), number),
        chi2_of(r, "speed").map_or(String::new(), number),
        r.dof.to_string(),
        g.p_value.map_or(String::new(), number),
        number(g.aic),
        loo,
        no_reversal_verdict(r),
        r.converged.to_string(),
        String::new(),
    ]);
    out
}

/// The header and lines of `discriminate.csv`: one line per fit.
pub fn table_rows(d: &Discrimination) -> (Vec<String>, Vec<Vec<String>>) {
    let k = d
        .variants
        .iter()
        .map(|v| v.parameters.len())
        .max()
        .unwrap_or(1);
    let rows = d
        .variants
        .iter()
        .zip(&d.cells)
        .flat_map(|(v, cells)| cells.iter().map(move |c| line(v, c, k)))
        .collect();
    (header(k), rows)
}

/// The CSV bytes of [`table_rows`].
fn csv_bytes(d: &Discrimination) -> Result<Vec<u8>> {
    let (head, rows) = table_rows(d);
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| crate::error::Error::input("discriminate.csv", e.to_string());
    w.write_record(&head).map_err(io)?;
    for r in &rows {
        w.write_record(r).map_err(io)?;
    }
    w.into_inner()
        .map_err(|e| crate::error::Error::input("discriminate.csv", e.to_string()))
}

/// One fit as JSON.
fn cell_json(c: &Cell) -> Value {
    let mut v = json!({"data": c.data.name(), "speed_sd_um_s": c.speed_sd_um_s});
    match &c.outcome {
        Err(e) => v["error"] = json!(e),
        Ok((r, loo)) => {
            let hyp = crate::study::fit::render::hypothesis_json(r, loo);
            v["fit"] = hyp;
            v["chi2_reversals"] = json!(chi2_of(r, "reversal"));
            v["chi2_speeds"] = json!(chi2_of(r, "speed"));
            v["loo_rms_sd"] = json!(loo.as_deref().and_then(loo_rms));
            v["no_reversal_groups"] = json!(no_reversal_verdict(r));
        }
    }
    v
}

/// The whole study as JSON: what produced it, every variant with its fits,
/// and the best variant of each data set.
pub fn discrimination_json(spec: &DiscriminateSpec, d: &Discrimination) -> Value {
    let variants: Vec<Value> = d
        .variants
        .iter()
        .zip(&d.cells)
        .map(|(v, cells)| {
            json!({
                "variant": v.number,
                "geometry": v.geometry.name(),
                "fluid": v.fluid(),
                "fitted": v.parameters.iter().map(|p| p.name()).collect::<Vec<_>>(),
                "fits": cells.iter().map(cell_json).collect::<Vec<_>>(),
            })
        })
        .collect();
    let best: Vec<Value> = spec
        .fits()
        .iter()
        .filter_map(|&(data, sd)| {
            let sd = spec.effective_sd(data, sd);
            let (v, (r, _)) = d.best(data, sd)?;
            Some(json!({"data": data.name(), "speed_sd_um_s": sd, "variant": v.number, "aic": r.goodness.aic}))
        })
        .collect();
    json!({
        "model": spec.predictor.model.name(),
        "speed_sd_assumed": spec.speed_sd_assumed,
        "wall_start_um": spec.wall_start_um,
        "produced_by": spec.labels.json("twotail discriminate", json!({})),
        "best": best,
        "variants": variants,
    })
}

/// One Markdown line of the fit `c` of `v`.
fn markdown_line(v: &Variant, c: &Cell) -> String {
    let data = match c.speed_sd_um_s {
        Some(sd) if c.data == DataSet::Joint => format!("joint, sd {sd} um/s"),
        _ => c.data.name().to_string(),
    };
    let Ok((r, loo)) = &c.outcome else {
        let e = c.outcome.as_ref().err().cloned().unwrap_or_default();
        return format!(
            "| {} | {} | {} | {} | {data} | failed: {e} | | | | | |\n",
            v.number,
            v.geometry,
            v.fluid(),
            v.set_name()
        );
    };
    let g = &r.goodness;
    let fitted: Vec<String> = r
        .estimates
        .iter()
        .map(|e| match headline_stderr(e, r) {
            Some((se, _)) => format!(
                "{} {} ± {}{}",
                e.parameter,
                short(e.value),
                short(se),
                if e.at_bound { " (bound)" } else { "" }
            ),
            None => format!("{} {} (not identifiable)", e.parameter, short(e.value)),
        })
        .collect();
    let loo = loo
        .as_deref()
        .and_then(loo_rms)
        .map_or("-".into(), |x| format!("{x:.2}"));
    format!(
        "| {} | {} | {} | {} | {data} | {} | {:.1}/{} | {} | {:.1} | {loo} | {} |\n",
        v.number,
        v.geometry,
        v.fluid(),
        v.set_name(),
        fitted.join("; "),
        r.chi_square,
        r.dof,
        g.p_value
            .map_or("-".into(), |p| crate::study::fit::render::sig(p, 2)),
        g.aic,
        no_reversal_verdict(r),
    )
}

/// The study as Markdown: what was fitted, the best variant of each data
/// set, then every fit.
pub fn markdown(spec: &DiscriminateSpec, d: &Discrimination) -> String {
    let mut out = format!(
        "# Which model explains the measurements?\n\n{} model; {} variants, each fitted to the reversals alone, the speeds alone and jointly{}. AIC compares variants within one data set (one row of the summary), not across data sets.\n\n",
        spec.predictor.model.name(),
        d.variants.len(),
        sd_note(spec),
    );
    out += &super::verdicts::summary(spec, d);
    out += "\n| # | geometry | fluid | fitted | data | estimates (scaled error) | chi2/dof | p | AIC | LOO rms (sd) | groups without a reversal |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (v, cells) in d.variants.iter().zip(&d.cells) {
        for c in cells {
            out += &markdown_line(v, c);
        }
    }
    out
}

/// `, the joint fit at speed sds of 2, 5 and 10 um/s (ASSUMED: ...)`.
fn sd_note(spec: &DiscriminateSpec) -> String {
    let sds: Vec<String> = spec.speed_sds_um_s.iter().map(|s| s.to_string()).collect();
    let assumed = if spec.speed_sd_assumed {
        " (the speeds' sd is ASSUMED: the paper gives none)"
    } else {
        ""
    };
    match sds.len() {
        0 => assumed.to_string(),
        _ => format!(
            ", the joint fit at speed sds of {} um/s{assumed}",
            sds.join(", ")
        ),
    }
}

/// The study's files in the folder `out`: `discriminate.csv`,
/// `discriminate.json`, `discriminate.md` and its pictures.
///
/// # Errors
/// A failure to draw a picture.
pub fn discrimination_outputs(
    spec: &DiscriminateSpec,
    d: &Discrimination,
    out: &Path,
) -> Result<Outputs> {
    let mut files = Outputs::new();
    files.add(out.join("discriminate.csv"), csv_bytes(d)?);
    files.add_json(out.join("discriminate.json"), discrimination_json(spec, d));
    files.add(out.join("discriminate.md"), markdown(spec, d).into_bytes());
    #[cfg(feature = "plot")]
    super::pictures::add_pictures(&mut files, spec, d, out)?;
    Ok(files)
}

/// The fits of `d` that succeeded, with their variants.
pub fn fitted(
    d: &Discrimination,
    data: DataSet,
    speed_sd: Option<f64>,
) -> Vec<(&Variant, &Fitted)> {
    d.variants
        .iter()
        .zip(&d.cells)
        .filter_map(|(v, cells)| {
            let c = cells
                .iter()
                .find(|c| c.data == data && c.speed_sd_um_s == speed_sd)?;
            Some((v, c.outcome.as_ref().ok()?))
        })
        .collect()
}
