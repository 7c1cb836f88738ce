//! A multi-layer coil as a sum of circular loops.
//!
//! The winding fills the annular cross-section between `inner_radius` and
//! `outer_radius` over `length` along the axis; its `layers x
//! turns_per_layer` turns are placed at the centres of an even grid over that
//! cross-section (midpoint rule): layer `i` at radius
//! `r_i = r_in + (i + 1/2) (r_out - r_in) / layers`, turn `j` at
//! `z_j = -length/2 + (j + 1/2) length / turns_per_layer` from the coil's
//! centre. A single loop is a coil with equal radii, length 0 and one turn
//! in one layer. A positive current gives a moment along `axis`.
//!
//! Two models of a winding ([`Winding`]): the exact sum over those turns,
//! and the winding pack, the same `N I` spread evenly over the
//! cross-section: current sheets in closed form along the axis
//! ([`super::sheet`]), a Gauss-Legendre rule over the radius ([`super::pack`]).
//! The turn grid is a midpoint rule for the pack's integral, so the two
//! differ by its discretisation error, `O((dr^2 + dz^2) / d^2)` at a
//! distance `d`: about 5e-5 relative for the default coils at the centre.

use super::current_loop::{CurrentLoop, LoopTerms, MU0, WIRE_TOLERANCE, axial_radial, loop_terms};
use super::sheet::sheet_terms;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// How a coil's winding is modelled.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Winding {
    /// The exact sum over the `layers x turns_per_layer` loops (the model as
    /// specified).
    #[default]
    Turns,
    /// The winding pack as a continuous current density, by Gauss-Legendre
    /// rules chosen for a stated accuracy: tens to hundreds of loops per
    /// coil instead of thousands.
    Pack,
}

impl Winding {
    /// `"turns"` or `"pack"`.
    pub fn name(self) -> &'static str {
        match self {
            Winding::Turns => "turns",
            Winding::Pack => "pack",
        }
    }
}

impl std::str::FromStr for Winding {
    type Err = Error;
    fn from_str(s: &str) -> Result<Winding> {
        match s {
            "turns" => Ok(Winding::Turns),
            "pack" => Ok(Winding::Pack),
            _ => Err(Error::InvalidInput {
                name: "winding".into(),
                message: format!("unknown winding model '{s}': expected turns or pack"),
            }),
        }
    }
}

/// A coil, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Coil {
    /// A name for messages and files (`"A"`).
    pub name: String,
    /// Centre of the winding (m).
    pub center: Vector3<f64>,
    /// Axis (unit vector); positive current circulates counter-clockwise about it.
    pub axis: Vector3<f64>,
    /// Inner radius of the winding (m), > 0.
    pub inner_radius: f64,
    /// Outer radius of the winding (m), >= `inner_radius`.
    pub outer_radius: f64,
    /// Length of the winding along the axis (m), >= 0.
    pub length: f64,
    /// Number of layers, >= 1.
    pub layers: usize,
    /// Turns in each layer, >= 1.
    pub turns_per_layer: usize,
    /// Current in every turn (A).
    pub current: f64,
}

/// Largest number of turns accepted in one coil.
pub const MAX_TURNS: usize = 10_000_000;

impl Coil {
    /// Checks the coil; the error names the field (`coil A: inner_radius`).
    pub fn validate(&self) -> Result<()> {
        let name = |f: &str| format!("coil {}: {f}", self.name);
        if !self.center.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidInput {
                name: name("center"),
                message: "must be finite".into(),
            });
        }
        let n = self.axis.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(Error::invalid(name("axis length"), n, "a finite value > 0"));
        }
        crate::error::require_positive(&name("inner_radius"), self.inner_radius)?;
        if !(self.outer_radius.is_finite() && self.outer_radius >= self.inner_radius) {
            return Err(Error::invalid(
                name("outer_radius"),
                self.outer_radius,
                format!(">= inner_radius = {:e} m", self.inner_radius),
            ));
        }
        if !(self.length.is_finite() && self.length >= 0.0) {
            return Err(Error::invalid(
                name("length"),
                self.length,
                "a finite value >= 0",
            ));
        }
        let turns = self.layers.saturating_mul(self.turns_per_layer);
        if self.layers == 0 {
            return Err(Error::invalid(name("layers"), 0.0, "a whole number >= 1"));
        }
        if self.turns_per_layer == 0 {
            return Err(Error::invalid(
                name("turns_per_layer"),
                0.0,
                "a whole number >= 1",
            ));
        }
        if turns > MAX_TURNS {
            return Err(Error::invalid(
                name("layers x turns_per_layer"),
                turns as f64,
                format!("at most {MAX_TURNS}"),
            ));
        }
        if !self.current.is_finite() {
            return Err(Error::invalid(
                name("current"),
                self.current,
                "a finite value",
            ));
        }
        Ok(())
    }

    /// The coil's turns as loops (midpoint rule over the winding).
    pub fn loops(&self) -> Result<Vec<CurrentLoop>> {
        self.validate()?;
        let axis = self.axis.normalize();
        let dr = (self.outer_radius - self.inner_radius) / self.layers as f64;
        let dz = self.length / self.turns_per_layer as f64;
        let mut out = Vec::with_capacity(self.layers * self.turns_per_layer);
        for i in 0..self.layers {
            let r = self.inner_radius + (i as f64 + 0.5) * dr;
            for j in 0..self.turns_per_layer {
                let z = -self.length / 2.0 + (j as f64 + 0.5) * dz;
                out.push(CurrentLoop::new(
                    self.center + axis * z,
                    axis,
                    r,
                    self.current,
                )?);
            }
        }
        Ok(out)
    }
}

/// A set of coils with a common core gain, ready to evaluate: the field is
/// the sum over every coil, times `core_gain`, each coil by its turns or
/// by its winding pack ([`Winding`]). The loops of one coil share its axis,
/// so a point's distance from the axis and position along it are computed
/// once per coil, and the loops' field and derivatives are summed in the
/// coil's frame.
#[derive(Debug, Clone)]
pub struct CoilSystem {
    coils: Vec<PreparedCoil>,
    core_gain: f64,
    winding: Winding,
    pack_tolerance: f64,
}

/// One coil: shared centre and axis, (radius, offset along the axis) per
/// turn, the pack's extent, and the current of one turn.
#[derive(Debug, Clone)]
struct PreparedCoil {
    name: String,
    center: Vector3<f64>,
    axis: Vector3<f64>,
    turns: Vec<(f64, f64)>,
    inner_radius: f64,
    outer_radius: f64,
    length: f64,
    current: f64,
    loops: Vec<CurrentLoop>,
}

/// One coil's summed loop terms at a point ([`CoilSystem::coil_terms`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CoilTerms(LoopTerms);

impl CoilTerms {
    /// The terms at the reflected place `(rho, -z)` of a coil whose turns
    /// are symmetric about its centre ([`CoilSystem::symmetric`]): `B_z`
    /// and `dB_z/drho` are even in `z`, `B_rho`, `B_rho / rho` and
    /// `dB_rho/drho` odd.
    pub(crate) fn reflected(self) -> CoilTerms {
        let t = self.0;
        CoilTerms(LoopTerms {
            brho: -t.brho,
            brho_over_rho: -t.brho_over_rho,
            dbrho_drho: -t.dbrho_drho,
            ..t
        })
    }
}

/// A point in a coil's frame: distance from the axis, position along it,
/// and the unit vector toward it from the axis (zero on the axis).
pub(crate) struct CoilPoint {
    rho: f64,
    z: f64,
    radial: Vector3<f64>,
}

impl CoilSystem {
    /// The field and its gradient (closed form, in the system's winding
    /// model) at every point, in parallel; stops on a requested stop
    /// ([`crate::cancel`]).
    pub fn samples(&self, points: &[Vector3<f64>]) -> Result<Vec<super::FieldSample>> {
        use rayon::prelude::*;
        points
            .par_iter()
            .map(|p| {
                crate::cancel::check()?;
                let (field, gradient) = self.field_and_gradient(p)?;
                Ok(super::FieldSample { field, gradient })
            })
            .collect()
    }

    /// The system of `coils` with field multiplied by `core_gain` (> 0; 1
    /// for air cores; the paper's `mu0` is "the permeability of the iron
    /// core"), each coil the exact sum of its turns.
    pub fn new(coils: &[Coil], core_gain: f64) -> Result<Self> {
        crate::error::require_positive("core_gain", core_gain)?;
        let mut prepared = Vec::new();
        for c in coils {
            let loops = c.loops()?;
            let axis = c.axis.normalize();
            let turns = loops
                .iter()
                .map(|l| (l.radius, (l.center - c.center).dot(&axis)))
                .collect();
            prepared.push(PreparedCoil {
                name: c.name.clone(),
                center: c.center,
                axis,
                turns,
                inner_radius: c.inner_radius,
                outer_radius: c.outer_radius,
                length: c.length,
                current: c.current,
                loops,
            });
        }
        Ok(CoilSystem {
            coils: prepared,
            core_gain,
            winding: Winding::Turns,
            pack_tolerance: super::pack::DEFAULT_TOLERANCE,
        })
    }

    /// The same coils in winding model `winding`; `pack_tolerance`, in
    /// `[1e-14, 1e-3]`, is the relative accuracy the pack's Gauss-Legendre
    /// rules are chosen for (unused by [`Winding::Turns`]).
    pub fn with_winding(mut self, winding: Winding, pack_tolerance: f64) -> Result<Self> {
        crate::error::require_within("tolerance", pack_tolerance, 1e-14, 1e-3, "[1e-14, 1e-3]")?;
        self.winding = winding;
        self.pack_tolerance = pack_tolerance;
        Ok(self)
    }

    /// The winding model.
    pub fn winding(&self) -> Winding {
        self.winding
    }

    /// The name of a coil whose winding (boundary included) holds `p`.
    pub fn winding_at(&self, p: &Vector3<f64>) -> Option<&str> {
        self.coils.iter().find_map(|c| {
            let (delta_rho, delta_z) = c.distance(&c.point(p));
            c.touches(delta_rho, delta_z).then_some(c.name.as_str())
        })
    }

    /// Every loop of the system (its turns).
    pub fn loops(&self) -> impl Iterator<Item = &CurrentLoop> {
        self.coils.iter().flat_map(|c| c.loops.iter())
    }

    /// Number of loops (turns).
    pub fn loop_count(&self) -> usize {
        self.coils.iter().map(|c| c.loops.len()).sum()
    }

    /// The field (T) at `p` (m), closed form, in the system's winding model.
    pub fn field(&self, p: &Vector3<f64>) -> Result<Vector3<f64>> {
        self.field_from(p, |k, at| {
            self.terms(&self.coils[k], at, p, false).map(CoilTerms)
        })
    }

    /// Coil `k`'s field terms at `p` (m): its axial and radial field per
    /// unit of its current, which depend on `p` only through its distance
    /// from the coil's axis and its position along it (each coil's axial
    /// symmetry), so a point with the same two has the same terms.
    pub(crate) fn coil_terms(&self, k: usize, p: &Vector3<f64>) -> Result<CoilTerms> {
        check_point(p)?;
        let c = &self.coils[k];
        self.terms(c, &c.point(p), p, false).map(CoilTerms)
    }

    /// The field (T) at `p` (m) from each coil's terms `terms(k, at)`, `at`
    /// being `p` in coil `k`'s frame ([`CoilSystem::coil_terms`] at `p`, or
    /// at a point with the same distance from coil `k`'s axis and position
    /// along it): the coils' fields along their axes and toward `p`, summed
    /// as [`CoilSystem::field`] sums them.
    pub(crate) fn field_from(
        &self,
        p: &Vector3<f64>,
        terms: impl Fn(usize, &CoilPoint) -> Result<CoilTerms>,
    ) -> Result<Vector3<f64>> {
        check_point(p)?;
        let mut b = Vector3::zeros();
        for (k, c) in self.coils.iter().enumerate() {
            let at = c.point(p);
            let CoilTerms(t) = terms(k, &at)?;
            b += (c.axis * t.bz + at.radial * t.brho) * (MU0 * c.current / PI);
        }
        finite(p, b * self.core_gain, Matrix3::zeros()).map(|(b, _)| b)
    }

    /// Coil `k`'s frame at `p` (m): the distance from its axis and the
    /// position along it from its centre, on which its terms depend.
    pub(crate) fn coil_frame(&self, k: usize, p: &Vector3<f64>) -> (f64, f64) {
        let at = self.coils[k].point(p);
        (at.rho, at.z)
    }

    /// A class of each coil, the same for coils of the same shape (turns,
    /// radii, length): their terms at the same place in their frames are
    /// the same, whatever their centres, axes and currents.
    pub(crate) fn shape_classes(&self) -> Vec<usize> {
        let mut firsts: Vec<usize> = Vec::new();
        let mut classes = Vec::with_capacity(self.coils.len());
        for (k, c) in self.coils.iter().enumerate() {
            match firsts.iter().position(|&f| self.coils[f].same_shape(c)) {
                Some(class) => classes.push(class),
                None => {
                    firsts.push(k);
                    classes.push(firsts.len() - 1);
                }
            }
        }
        classes
    }

    /// True if coil `k`'s turns are symmetric about its centre (each turn's
    /// radius and place along the axis mirrored by another's, to 1e-12 of
    /// the coil's size): its terms at `(rho, -z)` are
    /// [`CoilTerms::reflected`] those at `(rho, z)`.
    pub(crate) fn symmetric(&self, k: usize) -> bool {
        let c = &self.coils[k];
        let size = c.outer_radius.max(c.length);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * size;
        let sorted = |flip: f64| {
            let mut t: Vec<(f64, f64)> = c.turns.iter().map(|&(a, z)| (a, flip * z)).collect();
            t.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
            t
        };
        let (turns, mirrored) = (sorted(1.0), sorted(-1.0));
        turns
            .iter()
            .zip(&mirrored)
            .all(|(x, y)| close(x.0, y.0) && close(x.1, y.1))
    }

    /// The field (T) and its gradient `dB_i/dx_j` (T/m) at `p` (m), closed
    /// form ([`super::current_loop`]), in the system's winding model.
    pub fn field_and_gradient(&self, p: &Vector3<f64>) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        check_point(p)?;
        let (mut b, mut g) = (Vector3::zeros(), Matrix3::zeros());
        for c in &self.coils {
            let at = c.point(p);
            let t = self.terms(c, &at, p, true)?;
            let scale = MU0 * c.current / PI;
            b += (c.axis * t.bz + at.radial * t.brho) * scale;
            let e_rho = if at.rho > 0.0 {
                at.radial
            } else {
                super::current_loop::any_normal(&c.axis)
            };
            g += t.gradient(&c.axis, &e_rho) * scale;
        }
        finite(p, b * self.core_gain, g * self.core_gain)
    }

    /// One coil's summed loop terms at `at`, per unit of one turn's current.
    fn terms(
        &self,
        c: &PreparedCoil,
        at: &CoilPoint,
        p: &Vector3<f64>,
        gradient: bool,
    ) -> Result<LoopTerms> {
        match self.winding {
            Winding::Turns => c.turn_terms(at, p, gradient),
            Winding::Pack => c.pack_terms(at, p, gradient, self.pack_tolerance),
        }
    }

    /// The field (T) at `p` by Biot-Savart quadrature of every turn to
    /// relative accuracy `rel_tol`.
    pub fn field_quadrature(&self, p: &Vector3<f64>, rel_tol: f64) -> Result<Vector3<f64>> {
        let mut b = Vector3::zeros();
        for l in self.loops() {
            b += l.field_quadrature(p, rel_tol)?.0;
        }
        Ok(b * self.core_gain)
    }

    /// The field (T) and its gradient (T/m) at `p`, by quadrature of every
    /// turn: the independent check of the closed form.
    pub fn field_and_gradient_quadrature(
        &self,
        p: &Vector3<f64>,
        rel_tol: f64,
    ) -> Result<(Vector3<f64>, Matrix3<f64>)> {
        let (mut b, mut g) = (Vector3::zeros(), Matrix3::zeros());
        for l in self.loops() {
            let (bl, gl) = l.field_and_gradient_quadrature(p, rel_tol)?;
            b += bl;
            g += gl;
        }
        Ok((b * self.core_gain, g * self.core_gain))
    }
}

/// The field and gradient at `p`, or an error if either is not finite (a
/// point so far away, beyond about 1e150 m, that squares of its distance
/// overflow, or currents near the range of `f64`).
fn finite(
    p: &Vector3<f64>,
    b: Vector3<f64>,
    g: Matrix3<f64>,
) -> Result<(Vector3<f64>, Matrix3<f64>)> {
    if b.iter().chain(g.iter()).all(|v| v.is_finite()) {
        return Ok((b, g));
    }
    Err(Error::InvalidInput {
        name: "field point".into(),
        message: format!(
            "the field at ({:e}, {:e}, {:e}) m overflows: the point is too far from the coils (expected within about 1e150 m) or the currents are too large",
            p.x, p.y, p.z
        ),
    })
}

fn check_point(p: &Vector3<f64>) -> Result<()> {
    if !p.iter().all(|c| c.is_finite()) {
        return Err(Error::InvalidInput {
            name: "field point".into(),
            message: format!("must be finite, got {p:?}"),
        });
    }
    Ok(())
}

/// The mean of the loop terms over a sheet so short (`half` below `1e-3`
/// of the distance to it) that the closed form's difference of its ends
/// would cancel: three-point Gauss-Legendre along it, which errs by
/// `(half / distance)^6 < 1e-18`; the loop itself for length 0.
fn short_sheet(a: f64, at: &CoilPoint, half: f64, gradient: bool) -> LoopTerms {
    let nodes: &[(f64, f64)] = if half > 0.0 {
        super::pack::legendre(3)
    } else {
        &[(0.0, 2.0)]
    };
    let mut sum = LoopTerms::default();
    for &(x, w) in nodes {
        let z = at.z - half * x;
        let alpha2 = (a - at.rho).powi(2) + z * z;
        let beta2 = (a + at.rho).powi(2) + z * z;
        sum.add_scaled(&one_loop(a, at.rho, z, alpha2, beta2, gradient), 0.5 * w);
    }
    sum
}

/// One loop's terms at `(rho, z)`: the field only, or with its derivatives.
fn one_loop(a: f64, rho: f64, z: f64, alpha2: f64, beta2: f64, gradient: bool) -> LoopTerms {
    if gradient {
        loop_terms(a, rho, z, alpha2, beta2)
    } else {
        let (bz, brho) = axial_radial(a, rho, z, alpha2, beta2);
        LoopTerms {
            bz,
            brho,
            ..LoopTerms::default()
        }
    }
}

impl PreparedCoil {
    /// The same turns (radii and places along the axis, to 1e-12 of the
    /// coil's size: a turn's place is computed from its centre, so coils
    /// placed and turned differently round it differently) and winding.
    fn same_shape(&self, other: &PreparedCoil) -> bool {
        let size = self.outer_radius.max(self.length);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * size;
        self.turns.len() == other.turns.len()
            && [self.inner_radius, self.outer_radius, self.length]
                .iter()
                .zip([other.inner_radius, other.outer_radius, other.length])
                .all(|(a, b)| *a == b)
            && self
                .turns
                .iter()
                .zip(&other.turns)
                .all(|(a, b)| close(a.0, b.0) && close(a.1, b.1))
    }

    fn point(&self, p: &Vector3<f64>) -> CoilPoint {
        let (z, radial) = super::current_loop::split(&(p - self.center), &self.axis);
        let rho = radial.norm();
        let radial = if rho > 0.0 {
            radial / rho
        } else {
            Vector3::zeros()
        };
        CoilPoint { rho, z, radial }
    }

    /// The sum over the turns.
    fn turn_terms(&self, at: &CoilPoint, p: &Vector3<f64>, gradient: bool) -> Result<LoopTerms> {
        let mut sum = LoopTerms::default();
        for (&(a, offset), l) in self.turns.iter().zip(&self.loops) {
            let z = at.z - offset;
            let alpha2 = (a - at.rho).powi(2) + z * z;
            if alpha2 <= (WIRE_TOLERANCE * a).powi(2) {
                // Let the loop itself say where and why.
                l.field(p)?;
            }
            let beta2 = (a + at.rho).powi(2) + z * z;
            sum.add_scaled(&one_loop(a, at.rho, z, alpha2, beta2, gradient), 1.0);
        }
        Ok(sum)
    }

    /// The radial and axial distances from `at` to the winding's
    /// cross-section (zero inside it).
    fn distance(&self, at: &CoilPoint) -> (f64, f64) {
        let delta_rho = (self.inner_radius - at.rho)
            .max(at.rho - self.outer_radius)
            .max(0.0);
        (delta_rho, (at.z.abs() - 0.5 * self.length).max(0.0))
    }

    /// In the winding or within `1e-9` of its size from it (where the
    /// pack's integral would be singular, or graded beyond reason).
    fn touches(&self, delta_rho: f64, delta_z: f64) -> bool {
        let size = self.outer_radius.max(self.length);
        delta_rho <= 1e-9 * size && delta_z <= 1e-9 * size
    }

    /// The winding pack's integral: the turn count times the mean of the
    /// loop terms over the cross-section, along the axis in closed form
    /// (current sheets, [`super::sheet`]) and over the radius by a graded
    /// Gauss-Legendre rule ([`super::pack`]).
    fn pack_terms(
        &self,
        at: &CoilPoint,
        p: &Vector3<f64>,
        gradient: bool,
        tol: f64,
    ) -> Result<LoopTerms> {
        let (r_in, r_out, half) = (self.inner_radius, self.outer_radius, 0.5 * self.length);
        let (delta_rho, delta_z) = self.distance(at);
        if self.touches(delta_rho, delta_z) {
            return Err(Error::InvalidInput {
                name: "field point".into(),
                message: format!(
                    "({}, {}, {}) mm lies in (or on) the winding of coil {}: the winding pack's current density is not integrated there (the winding model turns sums the turns)",
                    p.x * 1e3,
                    p.y * 1e3,
                    p.z * 1e3,
                    self.name
                ),
            });
        }
        let mut radial = Vec::new();
        super::pack::mean_rule(r_in, r_out, (at.rho, delta_z), tol, &mut radial)?;
        let mut sum = LoopTerms::default();
        let turns = self.loops.len() as f64;
        for &(a, w) in &radial {
            let terms = if half > 1e-3 * delta_rho.hypot(delta_z) {
                sheet_terms(a, at.rho, at.z, half, gradient)
            } else {
                short_sheet(a, at, half, gradient)
            };
            sum.add_scaled(&terms, turns * w);
        }
        Ok(sum)
    }
}
