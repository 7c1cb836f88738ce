//! Inverse design within the drive's band.
//!
//! * [`ratio_for_reversal`]: given the reference robot's short tail (or
//!   its long tail, or its total length: a [`Geometry`]) and a target
//!   reversal frequency, the length ratios that give it. The lowest
//!   reversal frequency is computed on a ratio grid from 1.02 to the
//!   largest ratio, each sign change of `f_r(ratio) - target` is refined by
//!   Brent's method, and the sensitivities `d f_r / d ratio` and the
//!   logarithmic derivatives of `f_r` with respect to ratio, tail radius and
//!   modulus are reported, so that a lab knows how precisely it must cut.
//! * [`steering_pairs`]: two robots in the same field, to be steered
//!   independently by frequency alone. Over a grid of ratios and
//!   short-tail lengths, each robot's sign of `U` across the band follows
//!   from its reversal frequencies in the band; for every pair the band
//!   splits into windows where robot 1 swims forward (`U > 0`) and robot 2
//!   backward ("window A") and the reverse ("window B"). A pair is scored
//!   by two numbers to maximise: the width of the narrower of its widest A
//!   and B windows, and the slowest of the two robots' speeds at the
//!   centres of those windows. The result is the Pareto front of all pairs
//!   with both windows (no other pair is wider *and* faster), widest first:
//!   from wide-but-slow to narrow-but-fast, for the user to choose.
//!   Two robots with one reversal each give only one such window; a second
//!   needs a robot whose speed changes sign twice in the band.
//!
//! The search uses the predictor's model for every candidate; with the
//! time-domain model that is seconds per robot, so the steering search is
//! meant for the steady model (a few milliseconds for hundreds of robots).

use crate::data::geometry::Geometry;
use crate::data::parameter::Parameter;
use crate::error::{Error, Result};
use crate::numerics::roots::{BrentParams, brent};
use crate::robot::Robot;
use crate::study::predict::Predictor;
use rayon::prelude::*;
use serde::Serialize;

/// A ratio that gives the target reversal frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RatioDesign {
    /// The length ratio.
    pub ratio: f64,
    /// Short tail (um).
    pub short_length_um: f64,
    /// Long tail (um).
    pub long_length_um: f64,
    /// The model's lowest reversal frequency of that robot (Hz), the
    /// target to the root tolerance.
    pub reversal_hz: f64,
    /// `d f_r / d ratio` (Hz per unit ratio) along the geometry.
    pub dfr_dratio_hz: f64,
    /// `d ln f_r / d ln ratio`.
    pub log_sensitivity_ratio: f64,
    /// `d ln f_r / d ln radius`.
    pub log_sensitivity_radius: f64,
    /// `d ln f_r / d ln E`.
    pub log_sensitivity_modulus: f64,
    /// The ratio error that moves `f_r` by 10 % (`0.1 f_r / |d f_r / d ratio|`).
    pub ratio_tolerance_10pct: f64,
}

impl RatioDesign {
    /// The values in the order of the CSV's columns: ratio, short and long
    /// tail, reversal, `d f_r / d ratio`, the three log sensitivities and
    /// the 10 % ratio tolerance.
    pub fn values(&self) -> [f64; 9] {
        [
            self.ratio,
            self.short_length_um,
            self.long_length_um,
            self.reversal_hz,
            self.dfr_dratio_hz,
            self.log_sensitivity_ratio,
            self.log_sensitivity_radius,
            self.log_sensitivity_modulus,
            self.ratio_tolerance_10pct,
        ]
    }
}

/// The lowest reversal frequency of the robot of `ratio` (`None` without one).
fn reversal_at(reference: &Robot, g: Geometry, p: &Predictor, ratio: f64) -> Result<Option<f64>> {
    let r = g.robot(reference, ratio, None, "design")?;
    p.first_reversal(&r)
}

/// Checks a design's request, in this order: the target a frequency of
/// [`crate::domain::FREQUENCY_HZ`], `max_ratio` in `(1.02, 100]`, and a
/// geometry that fixes a length (not explicit).
fn check_design(geometry: Geometry, target_hz: f64, max_ratio: f64) -> Result<()> {
    crate::domain::FREQUENCY_HZ.check("target reversal_hz", target_hz)?;
    if !(max_ratio.is_finite() && max_ratio > 1.02 && max_ratio <= 100.0) {
        return Err(Error::invalid(
            "max ratio",
            max_ratio,
            "a value in (1.02, 100]",
        ));
    }
    if geometry == Geometry::Explicit {
        return Err(Error::InvalidInput {
            name: "--geometry".into(),
            message: "design needs fixed-short, fixed-long or fixed-total".into(),
        });
    }
    Ok(())
}

/// Ratios in `[1.02, max_ratio]` whose robots reverse at `target_hz`.
///
/// # Errors
/// [`Error::InvalidParameter`] for a target outside `(0, 1e6]` Hz or
/// `max_ratio` not in `(1.02, 100]`, [`Error::InvalidInput`] if the
/// geometry gives an invalid robot somewhere on the way, model errors.
pub fn ratio_for_reversal(
    reference: &Robot,
    geometry: Geometry,
    predictor: &Predictor,
    target_hz: f64,
    max_ratio: f64,
) -> Result<Vec<RatioDesign>> {
    check_design(geometry, target_hz, max_ratio)?;
    let n = 120;
    let ratios: Vec<f64> = (0..=n)
        .map(|i| 1.02 * (max_ratio / 1.02).powf(i as f64 / n as f64))
        .collect();
    let f: Vec<Option<f64>> = ratios
        .par_iter()
        .map(|&r| reversal_at(reference, geometry, predictor, r))
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    let tol = BrentParams {
        rel_tol: predictor.relative_accuracy().max(1e-10),
        ..BrentParams::default()
    };
    for i in 0..n {
        let (Some(a), Some(b)) = (f[i], f[i + 1]) else {
            continue;
        };
        if (a - target_hz).signum() == (b - target_hz).signum() {
            continue;
        }
        let g = |r: f64| -> Result<f64> {
            reversal_at(reference, geometry, predictor, r)?
                .map(|v| v - target_hz)
                .ok_or_else(|| Error::RootFinding {
                    lower: ratios[i],
                    upper: ratios[i + 1],
                    reason: format!("the robot of ratio {r} has no reversal"),
                })
        };
        let root = brent(g, ratios[i], ratios[i + 1], &tol)?.root;
        let d = sensitivities(reference, geometry, predictor, root)?;
        // A jump of f_r (the lowest reversal leaving the search range, two
        // roots merging) brackets a sign change that is no solution.
        let accuracy = if predictor.model.is_steady() {
            1e-6
        } else {
            1e-2
        };
        if (d.reversal_hz / target_hz - 1.0).abs() <= accuracy {
            out.push(d);
        }
    }
    Ok(out)
}

fn sensitivities(reference: &Robot, g: Geometry, p: &Predictor, ratio: f64) -> Result<RatioDesign> {
    let robot = g.robot(reference, ratio, None, "design")?;
    let missing = || Error::Numerical {
        what: format!("design sensitivities: a robot next to ratio {ratio} has no reversal"),
        residual: f64::NAN,
        tolerance: 0.0,
    };
    let f0 = p.first_reversal(&robot)?.ok_or_else(missing)?;
    // Steps well above the root tolerance of the model.
    let h = if p.model.is_steady() { 1e-4 } else { 2e-2 };
    let dr = ratio * h;
    let (lo, hi) = ((ratio - dr).max(1.0 + 1e-9), ratio + dr);
    let fl = reversal_at(reference, g, p, lo)?.ok_or_else(missing)?;
    let fh = reversal_at(reference, g, p, hi)?.ok_or_else(missing)?;
    let dfr_dratio_hz = (fh - fl) / (hi - lo);
    let log_d = |param: Parameter| -> Result<f64> {
        let v = param.get(reference);
        let up = g.robot(&param.with(reference, v * (1.0 + h)), ratio, None, "design")?;
        let dn = g.robot(&param.with(reference, v * (1.0 - h)), ratio, None, "design")?;
        let fu = p.first_reversal(&up)?.ok_or_else(missing)?;
        let fd = p.first_reversal(&dn)?.ok_or_else(missing)?;
        Ok((fu / fd).ln() / ((1.0 + h) / (1.0 - h)).ln())
    };
    Ok(RatioDesign {
        ratio,
        short_length_um: robot.tails.short_length_um,
        long_length_um: robot.long_length_um(),
        reversal_hz: f0,
        dfr_dratio_hz,
        log_sensitivity_ratio: dfr_dratio_hz * ratio / f0,
        log_sensitivity_radius: log_d(Parameter::RadiusUm)?,
        log_sensitivity_modulus: log_d(Parameter::YoungsModulusPa)?,
        ratio_tolerance_10pct: 0.1 * f0 / dfr_dratio_hz.abs(),
    })
}

/// One candidate robot of the steering search.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Candidate {
    /// Length ratio.
    pub ratio: f64,
    /// Short tail (um).
    pub short_length_um: f64,
    /// Long tail (um).
    pub long_length_um: f64,
    /// Its reversal frequencies in the band (Hz).
    pub reversals_hz: Vec<f64>,
    /// True if it swims forward (`U > 0`) at the bottom of the band.
    pub forward_at_start: bool,
}

impl Candidate {
    /// +1 or -1: the direction at frequency `f` inside the band.
    fn sign(&self, f: f64) -> f64 {
        let flips = self.reversals_hz.iter().filter(|&&r| r < f).count();
        let s = if self.forward_at_start { 1.0 } else { -1.0 };
        if flips % 2 == 0 { s } else { -s }
    }
}

/// A frequency window (Hz) and the two robots' speeds at its centre (um/s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Window {
    /// Lower edge (Hz).
    pub low_hz: f64,
    /// Upper edge (Hz).
    pub high_hz: f64,
    /// Robot 1's mean velocity at the centre (um/s).
    pub velocity_1_um_s: f64,
    /// Robot 2's mean velocity at the centre (um/s).
    pub velocity_2_um_s: f64,
}

impl Window {
    /// Width (Hz).
    pub fn width(&self) -> f64 {
        self.high_hz - self.low_hz
    }
    /// Centre (Hz).
    pub fn centre(&self) -> f64 {
        0.5 * (self.low_hz + self.high_hz)
    }
}

/// A pair of robots for independent steering.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteeringPair {
    /// Robot 1.
    pub robot_1: Candidate,
    /// Robot 2.
    pub robot_2: Candidate,
    /// The widest window with robot 1 forward and robot 2 backward.
    pub window_a: Option<Window>,
    /// The widest window with robot 1 backward and robot 2 forward.
    pub window_b: Option<Window>,
    /// Width of the narrower of the two windows (Hz; 0 without both).
    pub score_hz: f64,
    /// The slowest of the four speeds in the windows (um/s; 0 without both).
    pub slowest_um_s: f64,
}

/// The widest interval of the band where `(s1, s2)` hold.
fn widest(
    c1: &Candidate,
    c2: &Candidate,
    band: (f64, f64),
    s1: f64,
    s2: f64,
) -> Option<(f64, f64)> {
    let mut edges: Vec<f64> = c1
        .reversals_hz
        .iter()
        .chain(&c2.reversals_hz)
        .copied()
        .filter(|&f| f > band.0 && f < band.1)
        .collect();
    edges.push(band.0);
    edges.push(band.1);
    edges.sort_by(f64::total_cmp);
    edges.dedup();
    let mut best: Option<(f64, f64)> = None;
    for w in edges.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        if c1.sign(mid) == s1 && c2.sign(mid) == s2 && best.is_none_or(|b| w[1] - w[0] > b.1 - b.0)
        {
            best = Some((w[0], w[1]));
        }
    }
    best
}

/// Width of the wider of a pair's two windows.
fn single(s: &Scored) -> f64 {
    let w = |x: Option<(f64, f64)>| x.map_or(0.0, |(a, b)| b - a);
    w(s.3).max(w(s.4))
}

/// The pairs no other pair beats in both the narrower window's width and
/// the slowest speed, widest first (ties by speed, then by input order).
fn pareto_front(pairs: Vec<SteeringPair>) -> Vec<SteeringPair> {
    let mut front: Vec<SteeringPair> = pairs
        .iter()
        .filter(|p| {
            !pairs.iter().any(|q| {
                q.score_hz >= p.score_hz
                    && q.slowest_um_s >= p.slowest_um_s
                    && (q.score_hz > p.score_hz || q.slowest_um_s > p.slowest_um_s)
            })
        })
        .cloned()
        .collect();
    front.sort_by(|x, y| {
        y.score_hz
            .total_cmp(&x.score_hz)
            .then(y.slowest_um_s.total_cmp(&x.slowest_um_s))
    });
    front.dedup_by(|a, b| a.score_hz == b.score_hz && a.slowest_um_s == b.slowest_um_s);
    front
}

/// A pair's score, its indices and its widest A and B windows.
type Scored = (f64, usize, usize, Option<(f64, f64)>, Option<(f64, f64)>);

/// Searches pairs of robots over `ratios` x `short_lengths_um` (the rest of
/// the robot is `reference`), within the reference's drive band, and
/// returns the candidates and at most `keep` pairs of the Pareto front
/// (see the module docs), widest first. Without any pair that has both
/// windows, the `keep` pairs with the widest single window.
///
/// # Errors
/// [`Error::InvalidInput`] for an empty grid, a grid robot that is not
/// valid, or `keep` 0; model errors.
pub fn steering_pairs(
    reference: &Robot,
    predictor: &Predictor,
    ratios: &[f64],
    short_lengths_um: &[f64],
    keep: usize,
) -> Result<(Vec<Candidate>, Vec<SteeringPair>)> {
    let robots = steering_robots(reference, ratios, short_lengths_um)?;
    let candidates = robots
        .par_iter()
        .map(|rob| candidate(reference, predictor, rob))
        .collect::<Result<Vec<_>>>()?;
    let pairs = pairs_of(reference, predictor, &candidates, keep)?;
    Ok((candidates, pairs))
}

/// The candidate robots of a steering search, short tail by short tail,
/// ratio by ratio (the order of [`steering_pairs`]'s candidates).
pub fn steering_robots(
    reference: &Robot,
    ratios: &[f64],
    short_lengths_um: &[f64],
) -> Result<Vec<Robot>> {
    if ratios.is_empty() || short_lengths_um.is_empty() {
        return Err(Error::InvalidInput {
            name: "steering search".into(),
            message: "needs at least one ratio and one short-tail length".into(),
        });
    }
    let mut robots = Vec::new();
    for &l in short_lengths_um {
        for &r in ratios {
            let mut rob = Parameter::ShortLengthUm.with(reference, l);
            rob.tails.ratio = r;
            rob.validate().map_err(|e| Error::InvalidInput {
                name: "steering search".into(),
                message: format!("short tail {l} um, ratio {r}: {e}"),
            })?;
            robots.push(rob);
        }
    }
    Ok(robots)
}

/// One candidate: its reversals in the reference's band and its direction
/// at the bottom of the band (the costly part of a search, one robot at a
/// time: a chunk of a sharded search).
pub fn candidate(reference: &Robot, predictor: &Predictor, rob: &Robot) -> Result<Candidate> {
    let band = (reference.drive.band_hz[0], reference.drive.band_hz[1]);
    Ok(Candidate {
        ratio: rob.tails.ratio,
        short_length_um: rob.tails.short_length_um,
        long_length_um: rob.long_length_um(),
        reversals_hz: predictor.reversals(rob, band.0, band.1)?,
        forward_at_start: predictor.velocity(rob, band.0)? > 0.0,
    })
}

/// The pairs of [`steering_pairs`] from evaluated candidates.
pub fn pairs_of(
    reference: &Robot,
    predictor: &Predictor,
    candidates: &[Candidate],
    keep: usize,
) -> Result<Vec<SteeringPair>> {
    if keep == 0 {
        return Err(Error::InvalidInput {
            name: "steering search".into(),
            message: "keep must be >= 1".into(),
        });
    }
    let band = (reference.drive.band_hz[0], reference.drive.band_hz[1]);
    let robots: Vec<Robot> = candidates
        .iter()
        .map(|c| {
            let mut r = Parameter::ShortLengthUm.with(reference, c.short_length_um);
            r.tails.ratio = c.ratio;
            r
        })
        .collect();
    let (shortlist, both) = shortlist(scored_pairs(candidates, band), keep);
    let mut pairs: Vec<SteeringPair> = shortlist
        .par_iter()
        .map(|s| evaluate(s, candidates, &robots, predictor))
        .collect::<Result<_>>()?;
    if both {
        pairs = pareto_front(pairs);
    }
    pairs.truncate(keep);
    Ok(pairs)
}

/// The widths of every pair `i < j` (cheap), best first.
fn scored_pairs(candidates: &[Candidate], band: (f64, f64)) -> Vec<Scored> {
    let n = candidates.len();
    let mut scored: Vec<Scored> = (0..n * n)
        .into_par_iter()
        .filter(|k| k / n < k % n)
        .map(|k| {
            let (i, j) = (k / n, k % n);
            let a = widest(&candidates[i], &candidates[j], band, 1.0, -1.0);
            let b = widest(&candidates[i], &candidates[j], band, -1.0, 1.0);
            let score = match (a, b) {
                (Some(a), Some(b)) => (a.1 - a.0).min(b.1 - b.0),
                _ => 0.0,
            };
            (score, i, j, a, b)
        })
        .collect();
    // Robot order within a pair does not matter (windows A and B swap): i < j only.
    scored.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    scored
}

/// The pairs to evaluate: all with both windows (four speeds each), or,
/// without any such pair, the `keep` widest single windows; and whether
/// they have both windows.
fn shortlist(mut scored: Vec<Scored>, keep: usize) -> (Vec<Scored>, bool) {
    let both = scored.iter().take_while(|s| s.0 > 0.0).count();
    if both > 0 {
        return (scored.into_iter().take(both).collect(), true);
    }
    scored.sort_by(|x, y| {
        single(y)
            .total_cmp(&single(x))
            .then(x.1.cmp(&y.1))
            .then(x.2.cmp(&y.2))
    });
    (scored.into_iter().take(keep).collect(), false)
}

/// A scored pair with its windows' speeds and the slowest of them.
fn evaluate(
    &(score, i, j, a, b): &Scored,
    candidates: &[Candidate],
    robots: &[Robot],
    predictor: &Predictor,
) -> Result<SteeringPair> {
    let window = |w: Option<(f64, f64)>| -> Result<Option<Window>> {
        let Some((lo, hi)) = w else { return Ok(None) };
        let c = 0.5 * (lo + hi);
        Ok(Some(Window {
            low_hz: lo,
            high_hz: hi,
            velocity_1_um_s: predictor.velocity(&robots[i], c)? * 1e6,
            velocity_2_um_s: predictor.velocity(&robots[j], c)? * 1e6,
        }))
    };
    let (wa, wb) = (window(a)?, window(b)?);
    let slowest = match (&wa, &wb) {
        (Some(a), Some(b)) => [
            a.velocity_1_um_s,
            a.velocity_2_um_s,
            b.velocity_1_um_s,
            b.velocity_2_um_s,
        ]
        .iter()
        .fold(f64::INFINITY, |m, v| m.min(v.abs())),
        _ => 0.0,
    };
    Ok(SteeringPair {
        robot_1: candidates[i].clone(),
        robot_2: candidates[j].clone(),
        window_a: wa,
        window_b: wb,
        score_hz: score,
        slowest_um_s: slowest,
    })
}

/// The largest ratio a reversal design searches when not said.
pub const DEFAULT_MAX_RATIO: f64 = 3.0;

/// A design for a target reversal frequency, as a study: what to compute
/// and where its files go.
#[derive(Debug, Clone, PartialEq)]
pub struct ReversalTarget {
    /// The reference robot (its short tail, long tail or total length is kept).
    pub reference: Robot,
    /// What stays fixed as the ratio changes (not `explicit`).
    pub geometry: Geometry,
    /// The model.
    pub predictor: Predictor,
    /// The target reversal frequency (Hz), in `[1e-6, 1e6]`.
    pub target_hz: f64,
    /// Largest ratio searched, in `(1.02, 100]`.
    pub max_ratio: f64,
    /// Format of the picture.
    pub picture_format: crate::plot::PictureFormat,
    /// Size of the picture (default: each picture's own).
    pub picture_size: crate::plot::PictureSize,
    /// What the user typed (echoed in the JSON).
    pub labels: crate::study::produced_by::ProducedBy,
}

impl ReversalTarget {
    /// The search for `target_hz` from `reference` as `geometry` keeps its
    /// lengths, up to `max_ratio`, with `model`; the picture its own SVG;
    /// `config` what the user named the robot by (echoed in the JSON).
    pub fn new(
        reference: Robot,
        geometry: Geometry,
        model: crate::model::Model,
        (target_hz, max_ratio): (f64, f64),
        config: Option<String>,
    ) -> ReversalTarget {
        ReversalTarget {
            reference,
            geometry,
            predictor: Predictor::new(model),
            target_hz,
            max_ratio,
            picture_format: crate::plot::PictureFormat::default(),
            picture_size: crate::plot::PictureSize::default(),
            labels: crate::study::produced_by::ProducedBy::new(config),
        }
    }

    /// Checks the model, the target in `[1e-6, 1e6]` Hz, the largest ratio in
    /// `(1.02, 100]` and the geometry (not `explicit`).
    pub fn validate(&self) -> Result<()> {
        self.predictor.model.validate()?;
        crate::domain::FREQUENCY_HZ.check("target_hz", self.target_hz)?;
        crate::error::require_within("max_ratio", self.max_ratio, 1.02, 100.0, "(1.02, 100]")?;
        if self.geometry == Geometry::Explicit {
            return Err(Error::InvalidInput {
                name: "geometry".into(),
                message: "design needs fixed-short, fixed-long or fixed-total".into(),
            });
        }
        self.reference.validate()
    }

    /// The designs ([`ratio_for_reversal`]).
    pub fn designs(&self) -> Result<Vec<RatioDesign>> {
        ratio_for_reversal(
            &self.reference,
            self.geometry,
            &self.predictor,
            self.target_hz,
            self.max_ratio,
        )
    }

    /// The files of the output folder.
    pub fn output_files(&self) -> Vec<String> {
        vec![
            "design_reversal.csv".into(),
            "design_reversal.json".into(),
            format!("design_reversal.{}", self.picture_format.ext()),
        ]
    }

    /// Writes `designs` into the folder `out` (created if missing), as
    /// one set ([`ReversalTarget::outputs`], committed).
    pub fn write(&self, designs: &[RatioDesign], out: &std::path::Path) -> Result<()> {
        self.outputs(designs, out)?.commit()
    }

    /// Notes for the user before the work: a target outside the robot's
    /// drive band.
    pub fn notes(&self) -> Vec<String> {
        let band = self.reference.drive.band_hz;
        if (band[0]..=band[1]).contains(&self.target_hz) {
            return Vec::new();
        }
        vec![format!(
            "{} Hz lies outside the robot's drive band {}-{} Hz",
            self.target_hz, band[0], band[1]
        )]
    }

    /// The line the command line prints once the files are in `out`.
    pub fn report(&self, out: &std::path::Path) -> String {
        format!(
            "wrote {}/design_reversal.csv, .json and .{} (error bars: the ratio error that moves the reversal by 10 %)\n",
            out.display(),
            self.picture_format.ext()
        )
    }

    /// The files of [`ReversalTarget::write`] in the folder `out`, in
    /// memory: `design_reversal.json` (the main output),
    /// `design_reversal.csv` and, with the `plot` feature, the picture of
    /// the steady reversal curve, the target and the designs.
    pub fn outputs(
        &self,
        designs: &[RatioDesign],
        out: &std::path::Path,
    ) -> Result<crate::fs::Outputs> {
        let robots = designs
            .iter()
            .map(|d| {
                self.geometry
                    .robot(&self.reference, d.ratio, None, "design")
            })
            .collect::<Result<Vec<_>>>()?;
        let mut files = crate::fs::Outputs::new();
        files.add_json(
            out.join("design_reversal.json"),
            serde_json::json!({
                "produced_by": self.labels.json("twotail design reversal", serde_json::json!({
                    "model": self.predictor.model.name(), "geometry": self.geometry.name()})),
                "target_hz": self.target_hz,
                "designs": designs,
                "robots": robots,
            }),
        );
        let csv = out.join("design_reversal.csv");
        files.add_rows(&csv, design_table(designs))?;
        #[cfg(feature = "plot")]
        {
            let path = out.join(format!("design_reversal.{}", self.picture_format.ext()));
            let bytes = crate::plot::render(&path, self.picture_size, |file| {
                crate::study::pictures::design_reversal(file, self, designs)
            })?;
            files.add(path, bytes);
        }
        Ok(files)
    }
}

fn design_table(designs: &[RatioDesign]) -> crate::fs::table::Rows {
    let columns: Vec<String> = [
        "ratio",
        "short_length_um",
        "long_length_um",
        "reversal_hz",
        "dfr_dratio_hz",
        "log_sensitivity_ratio",
        "log_sensitivity_radius",
        "log_sensitivity_modulus",
        "ratio_tolerance_10pct",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<Option<f64>>> = designs
        .iter()
        .map(|d| d.values().map(Some).to_vec())
        .collect();
    (columns, rows)
}

impl ReversalTarget {
    /// The designs as a readable table (or why there is none).
    pub fn table(&self, designs: &[RatioDesign]) -> String {
        let t = self;
        if designs.is_empty() {
            return format!(
                "no ratio in [1.02, {}] reverses at {} Hz with the {} model and geometry {}\n",
                t.max_ratio,
                t.target_hz,
                t.predictor.model.name(),
                t.geometry
            );
        }
        let mut out = String::from(
            "ratio     short_um   long_um  reversal_hz  dfr/dratio_hz  dln f/dln r  dln f/dln a  dln f/dln E  ratio +-(10% f)\n",
        );
        for d in designs {
            let [r, ls, ll, f, dfr, lr, la, le, tol] = d.values();
            out += &format!(
                "{r:<9.5} {ls:>8.2} {ll:>9.2} {f:>12.5} {dfr:>14.4} {lr:>12.4} {la:>12.4} {le:>12.4} {tol:>15.4}\n"
            );
        }
        out
    }
}
