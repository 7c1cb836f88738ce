//! Nanoindentation: the sample's modulus from a load-displacement curve by
//! the Oliver-Pharr method (paper Eqs. 4-5; [docs/model.md section 6](crate::model_doc#6-nanoindentation)).
//!
//! Oliver & Pharr, J. Mater. Res. 7 (1992) and 19 (2004):
//! 1. the unloading segment runs from the deepest point (the end of the hold
//!    at maximum load) to the end of the curve;
//! 2. its upper part (loads above `1 - fit_fraction` of the maximum; default
//!    the top 80 %) is fitted by `P = alpha (h - h_f)^m` (Levenberg-Marquardt
//!    on the three parameters);
//! 3. the unloading stiffness at maximum load is
//!    `S = dP/dh = alpha m (h_max - h_f)^(m - 1)`;
//! 4. the contact depth `h_c = h_max - epsilon P_max / S` (`epsilon = 0.75`
//!    for a paraboloid of revolution, the usual choice for a sphere);
//! 5. the projected contact area: sphere `pi (2 R h_c - h_c^2)`, paraboloid
//!    `2 pi R h_c`, Berkovich `24.5 h_c^2`;
//! 6. the reduced modulus `E_r = (sqrt(pi) / 2) S / sqrt(A)` (paper Eq. 5),
//!    the sample modulus `E = (1 - nu_s^2) / (1 / E_r - (1 - nu_i^2) / E_i)`
//!    (paper Eq. 4), and the hardness `H = P_max / A`.
//!
//! Paper defaults: spherical diamond tip of radius 25 um, `E_i = 1141 GPa`,
//! `nu_i = 0.07`, sample `nu_s = 0.2`.

use crate::error::{Error, Result};

/// The indenter tip's shape, for the contact area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tip {
    /// A sphere of radius `R` (m): `A = pi (2 R h_c - h_c^2)`.
    Sphere(f64),
    /// Its small-depth approximation, a paraboloid: `A = 2 pi R h_c`.
    Paraboloid(f64),
    /// A Berkovich pyramid: `A = 24.5 h_c^2`.
    Berkovich,
}

/// The shape of an indenter tip, without its size.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TipShape {
    /// A sphere: `A = pi (2 R h_c - h_c^2)`.
    #[default]
    Sphere,
    /// Its small-depth approximation, a paraboloid: `A = 2 pi R h_c`.
    Paraboloid,
    /// A Berkovich pyramid: `A = 24.5 h_c^2`.
    Berkovich,
}

impl std::str::FromStr for TipShape {
    type Err = crate::error::Error;

    /// `sphere`, `paraboloid` or `berkovich`, as the command line's `--tip`.
    fn from_str(s: &str) -> crate::error::Result<TipShape> {
        match s {
            "sphere" => Ok(TipShape::Sphere),
            "paraboloid" => Ok(TipShape::Paraboloid),
            "berkovich" => Ok(TipShape::Berkovich),
            _ => Err(crate::error::Error::input(
                "tip",
                format!("'{s}' is not a tip: expected sphere, paraboloid or berkovich"),
            )),
        }
    }
}

impl Tip {
    /// The tip of `shape` with radius `radius_m` (m; a Berkovich tip has
    /// none and ignores it).
    pub fn new(shape: TipShape, radius_m: f64) -> Tip {
        match shape {
            TipShape::Sphere => Tip::Sphere(radius_m),
            TipShape::Paraboloid => Tip::Paraboloid(radius_m),
            TipShape::Berkovich => Tip::Berkovich,
        }
    }

    /// Projected contact area (m^2) at contact depth `h_c` (m).
    pub fn area(self, h_c: f64) -> f64 {
        match self {
            Tip::Sphere(r) => std::f64::consts::PI * (2.0 * r * h_c - h_c * h_c),
            Tip::Paraboloid(r) => 2.0 * std::f64::consts::PI * r * h_c,
            Tip::Berkovich => 24.5 * h_c * h_c,
        }
    }
}

/// Parameters of the analysis, with the paper's values as defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndentParams {
    /// The tip. Default: a sphere of radius 25 um.
    pub tip: Tip,
    /// Young's modulus of the tip `E_i` (Pa). Default 1141 GPa (diamond).
    pub tip_modulus: f64,
    /// Poisson ratio of the tip `nu_i`. Default 0.07.
    pub tip_poisson: f64,
    /// Poisson ratio of the sample `nu_s`. Default 0.2.
    pub sample_poisson: f64,
    /// Geometry factor `epsilon` of the contact depth. Default 0.75.
    pub epsilon: f64,
    /// Fraction of the unloading, from the top, that is fitted. Default 0.8.
    pub fit_fraction: f64,
}

impl IndentParams {
    /// Checks every parameter: tip radius in `(0, 1e4]` um, tip modulus
    /// `> 0`, Poisson ratios in `(-1, 0.5]`, `epsilon` and the fitted
    /// fraction in `(0, 1]`.
    pub fn validate(&self) -> Result<()> {
        if let Tip::Sphere(r) | Tip::Paraboloid(r) = self.tip {
            crate::error::require_within("tip_radius_um", r * 1e6, 0.0, 1e4, "(0, 1e4]")?;
        }
        crate::error::require_positive("tip_modulus_pa", self.tip_modulus)?;
        crate::error::require_within("tip_poisson", self.tip_poisson, -1.0, 0.5, "(-1, 0.5]")?;
        crate::error::require_within(
            "sample_poisson",
            self.sample_poisson,
            -1.0,
            0.5,
            "(-1, 0.5]",
        )?;
        crate::error::require_within("epsilon", self.epsilon, 0.0, 1.0, "(0, 1]")?;
        crate::error::require_within("fit_fraction", self.fit_fraction, 0.0, 1.0, "(0, 1]")
    }
}

/// The tip radius (um) of the default tip, a sphere ([`IndentParams::default`]).
pub const DEFAULT_TIP_RADIUS_UM: f64 = 25.0;

impl Default for IndentParams {
    fn default() -> Self {
        IndentParams {
            tip: Tip::Sphere(DEFAULT_TIP_RADIUS_UM / 1e6),
            tip_modulus: 1141e9,
            tip_poisson: 0.07,
            sample_poisson: 0.2,
            epsilon: 0.75,
            fit_fraction: 0.8,
        }
    }
}

/// The result of one curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndentResult {
    /// Maximum load `P_max` (N) and the depth there `h_max` (m).
    pub max_load: f64,
    /// Depth at maximum load (m).
    pub max_depth: f64,
    /// Fitted unloading law `(alpha, h_f, m)`: `P = alpha (h - h_f)^m`.
    pub fit: (f64, f64, f64),
    /// Root-mean-square residual of the fit relative to `P_max`.
    pub fit_rms: f64,
    /// Points fitted.
    pub fit_points: usize,
    /// Unloading stiffness `S` (N/m).
    pub stiffness: f64,
    /// Contact depth `h_c` (m).
    pub contact_depth: f64,
    /// Projected contact area `A` (m^2).
    pub contact_area: f64,
    /// Reduced modulus `E_r` (Pa).
    pub reduced_modulus: f64,
    /// Sample modulus `E` (Pa).
    pub youngs_modulus: f64,
    /// Hardness `P_max / A` (Pa).
    pub hardness: f64,
    /// Loads below zero in the curve (noise near contact, adhesion of a
    /// soft sample at pull-off). They lie below the fit window, whose floor
    /// `(1 - fit_fraction) P_max` is never negative, so they do not enter
    /// the fit.
    pub negative_loads: usize,
}

/// Reduced modulus from the unloading stiffness and the contact area
/// (paper Eq. 5): `E_r = (sqrt(pi) / 2) S / sqrt(A)`.
pub fn reduced_modulus(stiffness: f64, area: f64) -> f64 {
    std::f64::consts::PI.sqrt() / 2.0 * stiffness / area.sqrt()
}

/// Sample modulus from the reduced one (paper Eq. 4):
/// `E = (1 - nu_s^2) / (1 / E_r - (1 - nu_i^2) / E_i)`.
pub fn sample_modulus(
    reduced: f64,
    sample_poisson: f64,
    tip_modulus: f64,
    tip_poisson: f64,
) -> f64 {
    (1.0 - sample_poisson * sample_poisson)
        / (1.0 / reduced - (1.0 - tip_poisson * tip_poisson) / tip_modulus)
}

/// The inverse of [`sample_modulus`]: `1 / E_r = (1 - nu_s^2) / E + (1 - nu_i^2) / E_i`.
pub fn reduced_from_sample(
    sample: f64,
    sample_poisson: f64,
    tip_modulus: f64,
    tip_poisson: f64,
) -> f64 {
    1.0 / ((1.0 - sample_poisson * sample_poisson) / sample
        + (1.0 - tip_poisson * tip_poisson) / tip_modulus)
}

/// Fewest unloading points accepted for a fit.
pub const MIN_FIT_POINTS: usize = 8;

/// Analyses one load-displacement curve: depths `h` (m) and loads `p` (N),
/// in time order (loading, hold, unloading), by the Oliver-Pharr steps of
/// the module docs (paper Eqs. 4-5). `name` labels errors.
pub fn analyse(name: &str, h: &[f64], p: &[f64], params: &IndentParams) -> Result<IndentResult> {
    let bad = |message: String| Error::InvalidInput {
        name: name.to_string(),
        message,
    };
    check_curve(h, p).map_err(bad)?;
    let (hu, pu) = unloading(h, p).map_err(bad)?;
    let (h_max, p_max) = (hu[0], pu[0]);
    let (xs, ys) = fitted_part(hu, pu, params.fit_fraction).map_err(bad)?;
    let (alpha, h_f, m, rms) = fit_power_law(&xs, &ys).map_err(|e| bad(e.to_string()))?;
    let stiffness = alpha * m * (h_max - h_f).powf(m - 1.0);
    let contact_depth = h_max - params.epsilon * p_max / stiffness;
    if contact_depth.is_nan() || contact_depth <= 0.0 {
        return Err(bad(format!(
            "contact depth {contact_depth:e} m is not positive: the unloading fit is unphysical"
        )));
    }
    let contact_area = params.tip.area(contact_depth);
    let reduced = reduced_modulus(stiffness, contact_area);
    let youngs = sample_modulus(
        reduced,
        params.sample_poisson,
        params.tip_modulus,
        params.tip_poisson,
    );
    if !(youngs.is_finite() && youngs > 0.0) {
        return Err(bad(format!(
            "reduced modulus {reduced:e} Pa exceeds the tip's: no sample modulus"
        )));
    }
    Ok(IndentResult {
        max_load: p_max,
        max_depth: h_max,
        fit: (alpha, h_f, m),
        fit_rms: rms / p_max,
        fit_points: xs.len(),
        stiffness,
        contact_depth,
        contact_area,
        reduced_modulus: reduced,
        youngs_modulus: youngs,
        hardness: p_max / contact_area,
        negative_loads: p.iter().filter(|&&x| x < 0.0).count(),
    })
}

/// Checks that a curve has as many loads as depths, at least
/// [`MIN_FIT_POINTS`] of them, every one finite. Loads may be slightly
/// negative, as real instruments record them near contact and at pull-off
/// ([`IndentResult::negative_loads`]).
fn check_curve(h: &[f64], p: &[f64]) -> std::result::Result<(), String> {
    if h.len() != p.len() || h.len() < MIN_FIT_POINTS {
        return Err(format!(
            "needs at least {MIN_FIT_POINTS} points with a depth and a load each (got {} depths, {} loads)",
            h.len(),
            p.len()
        ));
    }
    for (i, (&hi, &pi)) in h.iter().zip(p).enumerate() {
        if !(hi.is_finite() && pi.is_finite()) {
            return Err(format!(
                "point {}: depth {hi} and load {pi} must be finite",
                i + 1
            ));
        }
    }
    Ok(())
}

/// The unloading segment (Oliver-Pharr step 1): from the deepest point,
/// the end of the hold (the tip creeps in while the load is held), whose
/// load is `P_max`, to the end; at least [`MIN_FIT_POINTS`] points, the
/// depth never rising.
fn unloading<'c>(
    h: &'c [f64],
    p: &'c [f64],
) -> std::result::Result<(&'c [f64], &'c [f64]), String> {
    let h_deepest = h.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let start = h
        .iter()
        .rposition(|&x| x == h_deepest)
        .expect("the maximum is attained");
    let (hu, pu) = (&h[start..], &p[start..]);
    let p_max = pu[0];
    if p_max.is_nan() || p_max <= 0.0 {
        return Err("no load at the deepest point".into());
    }
    if hu.len() < MIN_FIT_POINTS {
        return Err(format!(
            "no unloading segment: {} points after the maximum load, at least {MIN_FIT_POINTS} needed",
            hu.len() - 1
        ));
    }
    for (i, w) in hu.windows(2).enumerate() {
        if w[1] > w[0] {
            return Err(format!(
                "the depth rises during the unloading (point {} of the unloading: {:e} m after {:e} m)",
                i + 2,
                w[1],
                w[0]
            ));
        }
    }
    Ok((hu, pu))
}

/// The points of the unloading `(hu, pu)` that are fitted (Oliver-Pharr
/// step 2): loads at least `1 - fit_fraction` of `P_max = pu[0]`, at least
/// [`MIN_FIT_POINTS`] of them.
fn fitted_part(
    hu: &[f64],
    pu: &[f64],
    fit_fraction: f64,
) -> std::result::Result<(Vec<f64>, Vec<f64>), String> {
    let floor = (1.0 - fit_fraction) * pu[0];
    let fit_idx: Vec<usize> = (0..hu.len()).filter(|&i| pu[i] >= floor).collect();
    if fit_idx.len() < MIN_FIT_POINTS {
        return Err(format!(
            "only {} unloading point(s) with a load in the top fraction {} of the maximum load (the fit fraction), at least {MIN_FIT_POINTS} needed: raise the fit fraction",
            fit_idx.len(),
            crate::error::readable(fit_fraction),
        ));
    }
    let xs: Vec<f64> = fit_idx.iter().map(|&i| hu[i]).collect();
    let ys: Vec<f64> = fit_idx.iter().map(|&i| pu[i]).collect();
    Ok((xs, ys))
}

/// Least-squares fit of `y = alpha (x - x_f)^m` by Levenberg-Marquardt on
/// `(ln alpha, x_f, m)`, with `x_f` kept below every `x` (Oliver-Pharr
/// step 2). Returns `(alpha, x_f, m, rms residual)`.
fn fit_power_law(x: &[f64], y: &[f64]) -> Result<(f64, f64, f64, f64)> {
    let x_min = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let x_max = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let span = x_max - x_min;
    if span.is_nan() || span <= 0.0 {
        return Err(Error::InvalidInput {
            name: "unloading fit".into(),
            message: "the fitted depths do not span an interval".into(),
        });
    }
    let law = PowerLaw { x, y, x_min };
    let theta = law.start(x_max, span);
    let r = law.residuals(&theta).ok_or_else(|| Error::Numerical {
        what: "unloading fit start".into(),
        residual: f64::NAN,
        tolerance: 0.0,
    })?;
    let mut fit = PowerLawFit {
        c: cost(&r),
        theta,
        r,
        lambda: 1e-3,
    };
    let scale = [1.0, span, 1.0];
    for _ in 0..500 {
        let (jtj, jtr) = law.normal_equations(&fit.theta, &fit.r);
        match fit.improve(&law, jtj, jtr, scale) {
            Progress::Improved => {}
            Progress::Converged => {
                let rms = (fit.c / x.len() as f64).sqrt();
                return Ok((fit.theta[0].exp(), fit.theta[1], fit.theta[2], rms));
            }
            Progress::Stalled => break,
        }
    }
    let rms = (fit.c / x.len() as f64).sqrt();
    if !rms.is_finite() {
        return Err(Error::Numerical {
            what: "unloading fit".into(),
            residual: rms,
            tolerance: 0.0,
        });
    }
    Ok((fit.theta[0].exp(), fit.theta[1], fit.theta[2], rms))
}

/// `sum r_i^2`.
fn cost(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum::<f64>()
}

/// The power law `y = exp(t_0) (x - t_1)^t_2` against the points `(x, y)`.
struct PowerLaw<'a> {
    x: &'a [f64],
    y: &'a [f64],
    /// The smallest `x`, which `t_1 = x_f` must stay below.
    x_min: f64,
}

impl PowerLaw<'_> {
    /// The start: `m = 1.5` through the end points (of the `x` range up to
    /// `x_max`, of width `span`).
    fn start(&self, x_max: f64, span: f64) -> [f64; 3] {
        let (x_min, y) = (self.x_min, self.y);
        let y_max = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let y_min = y.iter().cloned().fold(f64::INFINITY, f64::min);
        let m0 = 1.5f64;
        let ratio = (y_min / y_max).max(1e-6).powf(1.0 / m0);
        // (x_min - x_f) / (x_max - x_f) = ratio.
        let mut xf = (x_min - ratio * x_max) / (1.0 - ratio);
        if xf.is_nan() || xf >= x_min {
            xf = x_min - span;
        }
        [(y_max / (x_max - xf).powf(m0)).ln(), xf, m0]
    }

    /// The residuals at `t`, `None` outside `x_f < x_min`, `m > 0`.
    fn residuals(&self, t: &[f64; 3]) -> Option<Vec<f64>> {
        if t[1].is_nan() || t[1] >= self.x_min || t[2].is_nan() || t[2] <= 0.0 {
            return None;
        }
        Some(
            self.x
                .iter()
                .zip(self.y)
                .map(|(&xi, &yi)| t[0].exp() * (xi - t[1]).powf(t[2]) - yi)
                .collect(),
        )
    }

    /// `J^T J` and `J^T r` at `theta`, where the residuals are `r`.
    fn normal_equations(&self, theta: &[f64; 3], r: &[f64]) -> ([[f64; 3]; 3], [f64; 3]) {
        let mut jtj = [[0.0; 3]; 3];
        let mut jtr = [0.0; 3];
        for (i, (&xi, _)) in self.x.iter().zip(self.y).enumerate() {
            let d = xi - theta[1];
            let f = theta[0].exp() * d.powf(theta[2]);
            let g = [f, -f * theta[2] / d, f * d.ln()];
            for a in 0..3 {
                jtr[a] += g[a] * r[i];
                for b in 0..3 {
                    jtj[a][b] += g[a] * g[b];
                }
            }
        }
        (jtj, jtr)
    }
}

/// The unloading fit in progress: parameters, residuals, cost, damping.
struct PowerLawFit {
    theta: [f64; 3],
    r: Vec<f64>,
    c: f64,
    lambda: f64,
}

/// What one iteration of the unloading fit did.
enum Progress {
    /// It took a step that lowered the cost.
    Improved,
    /// It took a step that lowered the cost by less than `1e-14` relative.
    Converged,
    /// No step within 30 dampings lowered the cost.
    Stalled,
}

impl PowerLawFit {
    /// Tries up to 30 steps of growing damping (`lambda` times 10 each)
    /// from the normal equations `(jtj, jtr)`; takes the first that lowers
    /// the cost and divides `lambda` by 3.
    fn improve(
        &mut self,
        law: &PowerLaw,
        jtj: [[f64; 3]; 3],
        jtr: [f64; 3],
        scale: [f64; 3],
    ) -> Progress {
        for _ in 0..30 {
            let mut a = jtj;
            for (k, row) in a.iter_mut().enumerate() {
                row[k] += self.lambda * (jtj[k][k] + 1e-300 / (scale[k] * scale[k]));
            }
            let Some(step) = solve3(a, [-jtr[0], -jtr[1], -jtr[2]]) else {
                self.lambda *= 10.0;
                continue;
            };
            let theta = self.theta;
            let trial = [theta[0] + step[0], theta[1] + step[1], theta[2] + step[2]];
            if let Some(rt) = law.residuals(&trial) {
                let ct = cost(&rt);
                if ct < self.c {
                    let rel = (self.c - ct) / self.c.max(1e-300);
                    self.theta = trial;
                    self.r = rt;
                    self.c = ct;
                    self.lambda = (self.lambda / 3.0).max(1e-12);
                    return if rel < 1e-14 {
                        Progress::Converged
                    } else {
                        Progress::Improved
                    };
                }
            }
            self.lambda *= 10.0;
        }
        Progress::Stalled
    }
}

/// Solves a 3x3 system by Cramer's rule; `None` if singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    if !d.is_finite() || d == 0.0 {
        return None;
    }
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        *o = det(&m) / d;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tip_shapes_parse_by_the_command_line_names() {
        assert_eq!("sphere".parse::<TipShape>().unwrap(), TipShape::Sphere);
        assert_eq!(
            "berkovich".parse::<TipShape>().unwrap(),
            TipShape::Berkovich
        );
        let e = "cone".parse::<TipShape>().unwrap_err();
        assert!(e.is_input_error() && e.to_string().contains("tip"), "{e}");
    }

    #[test]
    fn too_few_fitted_points_states_the_fraction_as_given() {
        let pu: Vec<f64> = (0..20).map(|i| 1.0 - i as f64 / 20.0).collect();
        let hu: Vec<f64> = (0..20).map(|i| 1.0 - i as f64 / 40.0).collect();
        let e = fitted_part(&hu, &pu, 1e-9).unwrap_err();
        assert!(
            e.contains("only 1 unloading point(s)") && e.contains("fraction 1e-9"),
            "{e}"
        );
        assert!(!e.contains("100 %"), "{e}");
        assert_eq!(fitted_part(&hu, &pu, 0.5).unwrap().0.len(), 11);
    }
}
