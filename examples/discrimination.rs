//! Which model explains the measurements? Joint fits of the paper's Figure 6
//! reversal frequencies (the Figure 2a robot, its tail lengths by a geometry
//! hypothesis) and Figure 5 speeds (the Figure 5 robot), over geometry
//! hypotheses x fitted parameter sets x unbounded fluid or near a wall, and
//! a markdown table of the outcome (README, "Which model explains the
//! measurements").
//!
//! ```sh
//! cargo run --release --example discrimination                  # steady, about 10 min
//! cargo run --release --example discrimination -- nonlinear fixed-long
//! ```
//!
//! Arguments, all optional: the model (`steady` or `nonlinear`), a
//! comma-separated list of geometries (default all three) and of the
//! parameter sets to fit, numbered 1-4 as in `SETS` (default all). The near-wall
//! rows start with the axis 40 um above the wall, for both robots (the
//! closest the heads allow is 24.68 um for Figure 2a's and 32.91 um for
//! Figure 5's); the speeds' sd, 2 um/s, is assumed (the paper gives none).
//! Not part of CI.

use twotail::Robot;
use twotail::experiment::paper;
use twotail::fit::{FitData, FitRequest, FitResult, HeldOut, SdMeaning, fit, leave_one_out};
use twotail::geometry::Geometry;
use twotail::model::{Model, Steady, TimeDomain};
use twotail::parameter::Parameter;
use twotail::predict::Predictor;

/// The wall distance the near-wall rows start from (um): above the closest
/// both heads allow (24.68 um for Figure 2a's, 32.91 um for Figure 5's).
const WALL_START_UM: f64 = 40.0;

/// The fitted parameter sets, and whether each needs a wall.
const SETS: [(&[Parameter], bool); 4] = [
    (&[Parameter::RadiusUm], false),
    (&[Parameter::RadiusUm, Parameter::LongRadiusUm], false),
    (&[Parameter::RadiusUm, Parameter::MagneticMomentAM2], false),
    (&[Parameter::RadiusUm, Parameter::WallDistanceUm], true),
];

/// One row of the table.
struct Row {
    geometry: Geometry,
    wall: bool,
    result: FitResult,
    loo: Option<Vec<HeldOut>>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let only_sets: Option<Vec<usize>> = args.get(2).map(|t| {
        t.split(',')
            .filter_map(|k| k.trim().parse::<usize>().ok())
            .collect()
    });
    let model = match args.first().map(String::as_str) {
        None | Some("steady") => Model::Steady(Steady::default()),
        Some("nonlinear") => Model::TimeDomain(TimeDomain {
            segments: 20,
            ..TimeDomain::default()
        }),
        Some(other) => return Err(format!("unknown model '{other}'").into()),
    };
    let geometries = Geometry::parse_list(
        "geometry",
        args.get(1)
            .map_or("fixed-short,fixed-long,fixed-total", String::as_str),
    )?;
    let speeds = paper::figure5_speeds();
    let data = FitData {
        reversals: paper::figure6_reversals().rows,
        speed_sd_assumed: speeds.provenance.contains("ASSUMED"),
        speeds: speeds.rows,
    };
    let figure5 = Robot::from_json(include_str!("../data/robots/figure5.json"))?;
    let mut rows = Vec::new();
    for &geometry in &geometries {
        for wall in [false, true] {
            for (k, (params, needs_wall)) in SETS.into_iter().enumerate() {
                let chosen = only_sets.as_ref().is_none_or(|s| s.contains(&(k + 1)));
                if (needs_wall && !wall) || !chosen {
                    continue;
                }
                rows.push(fit_row(&data, &figure5, geometry, wall, params, model)?);
            }
        }
    }
    print!("{}", table(&rows, &model));
    Ok(())
}

/// The joint fit of `params` under `geometry`, in unbounded fluid or near
/// the wall, with its leave-one-out check (steady model only: the
/// time-domain one would take hours).
fn fit_row(
    data: &FitData,
    figure5: &Robot,
    geometry: Geometry,
    wall: bool,
    params: &[Parameter],
    model: Model,
) -> twotail::Result<Row> {
    let mut reference = Robot::default();
    let mut speed_robot = figure5.clone();
    if wall {
        reference.fluid.wall_distance_um = Some(WALL_START_UM);
        speed_robot.fluid.wall_distance_um = Some(WALL_START_UM);
    }
    // The request raises a fitted wall's lower bound to the speed robot's
    // closest wall too (the wall is shared).
    let request = FitRequest {
        reference,
        speed_robot: Some(speed_robot),
        data: data.clone(),
        sd: SdMeaning::default(),
        predictor: Predictor::new(model),
        parameters: params.to_vec(),
        bounds: Vec::new(),
        geometries: vec![geometry],
        leave_one_out: false,
    };
    let setup = request.setups()?.remove(0);
    let names: Vec<&str> = params.iter().map(|p| p.name()).collect();
    eprintln!(
        "fitting {} ({geometry}, {})",
        names.join(", "),
        if wall { "near the wall" } else { "unbounded" }
    );
    let result = fit(data, &setup)?;
    let loo = if model.is_steady() {
        Some(leave_one_out(data, &setup)?)
    } else {
        None
    };
    Ok(Row {
        geometry,
        wall,
        result,
        loo,
    })
}

/// The markdown table of `rows`, then the leave-one-out errors of the row
/// of lowest AIC per observation.
fn table(rows: &[Row], model: &Model) -> String {
    let mut out = format!(
        "{} model; joint fit of Figure 6 (3 groups) and Figure 5 (6 speeds, sd 2 um/s ASSUMED); errors scaled by sqrt(chi2/dof) where it exceeds 1\n\n",
        model.name()
    );
    out += "| geometry | fluid | fitted (scaled error) | chi2/dof (chi2 reversals + speeds) | p | AIC | LOO rms (sd) | ratio 2.14 in 1-20 Hz | Figure 5 speeds at 1-6 Hz (um/s) |\n";
    out += "|---|---|---|---|---|---|---|---|---|\n";
    for r in rows {
        out += &line(r);
    }
    let best = rows
        .iter()
        .min_by(|a, b| a.result.goodness.aic.total_cmp(&b.result.goodness.aic));
    if let Some(b) = best {
        out += &held_out(b);
    }
    out
}

/// One row of the table.
fn line(r: &Row) -> String {
    let res = &r.result;
    let g = &res.goodness;
    let fitted: Vec<String> = res
        .estimates
        .iter()
        .map(
            |e| match twotail::study::fit::render::headline_stderr(e, res) {
                Some((se, _)) => format!(
                    "{} {} +- {}{}",
                    e.parameter,
                    number(e.value),
                    number(se),
                    if e.at_bound { " (at its bound)" } else { "" }
                ),
                None => format!("{} {} (not identifiable)", e.parameter, number(e.value)),
            },
        )
        .collect();
    let no_rev = res.no_reversal.first().map_or("-".to_string(), |c| {
        if c.consistent {
            "none (as observed)".into()
        } else {
            let f: Vec<String> = c.predicted_hz.iter().map(|f| format!("{f:.1}")).collect();
            format!("reverses at {} Hz", f.join(", "))
        }
    });
    let speeds: Vec<String> = res
        .residuals
        .iter()
        .filter(|x| x.observation.kind == "speed")
        .map(|x| x.predicted.map_or("-".into(), |v| format!("{v:.1}")))
        .collect();
    let loo = r
        .loo
        .as_deref()
        .and_then(twotail::study::fit::render::loo_rms)
        .map_or("not run".into(), |v| format!("{v:.2}"));
    let part = |kind: &str| -> f64 {
        res.residuals
            .iter()
            .filter(|x| x.observation.kind == kind)
            .filter_map(|x| x.normalized)
            .map(|z| z * z)
            .sum()
    };
    format!(
        "| {} | {} | {} | {} ({:.0} + {:.0}) | {} | {:.1} | {loo} | {no_rev} | {} |\n",
        r.geometry,
        if r.wall { "near wall" } else { "unbounded" },
        fitted.join("; "),
        g.reduced_chi_square
            .map_or("-".into(), |v| format!("{v:.2}")),
        part("reversal"),
        part("speed"),
        g.p_value.map_or("-".into(), |v| format!("{v:.1e}")),
        g.aic,
        speeds.join(", "),
    )
}

/// `v` with 4 significant digits, in exponent form outside [0.01, 1e4).
fn number(v: f64) -> String {
    if v != 0.0 && !(0.01..1e4).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// The leave-one-out errors of row `r`, each next to the measured sd.
fn held_out(r: &Row) -> String {
    let Some(loo) = &r.loo else {
        return String::new();
    };
    let mut out = format!(
        "\nlowest AIC: {} {}, fitted {}; held-out predictions:\n\n| observation | measured | sd | held-out prediction | error (sd_eff) |\n|---|---|---|---|---|\n",
        r.geometry,
        if r.wall { "near wall" } else { "unbounded" },
        r.result
            .estimates
            .iter()
            .map(|e| e.parameter.name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    for h in loo {
        let o = &h.held_out.observation;
        out += &format!(
            "| {} | {} | {} | {} | {} |\n",
            o.label(),
            o.observed,
            o.sd,
            h.held_out
                .predicted
                .map_or("none".into(), |v| format!("{v:.2}")),
            h.held_out
                .normalized
                .map_or("-".into(), |v| format!("{v:+.2}")),
        );
    }
    out
}
