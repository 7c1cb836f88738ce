//! The nonlocal hydrodynamics of the finite-element robot: its generalised
//! resistance and the quadratic forms of its mean thrusts
//! ([docs/model.md section 4, nonlocal hydrodynamics](crate::model_doc#the-steady-model-with-nonlocal-hydrodynamics)).
//!
//! The tails' mean shapes are straight, so the mobility `M` of the robot
//! ([`crate::hydro::nonlocal`]) does not depend on the frequency. With `P_u`
//! the collocation velocities per unit `dq/dt` (the head's rigid motion, a
//! tail element's mean lateral velocity) and `P_f` the generalised forces
//! per unit element force:
//!
//! - first order: the fluid exerts `-i w R q` with `R = P_f^T M^-1 P_u`;
//! - second order: the mean velocity of every material point is `U e_x`.
//!   The first-order forces `F1 = i w M^-1 P_u q` act through the kernel's
//!   first variation with the first-order displacements `d`, adding the mean
//!   velocity `w = <dM[d] F1>` at the collocation points. With
//!   `g_b = M^-T 1_b` (`1_b` the unit x force on body `b`'s elements), the
//!   mean x force of the fluid on body `b` with the robot held is
//!   `F_b = g_b . w`, and `U = sum F_b / D` with `D = sum g_b . e_x`, the
//!   axial drag: the reciprocal theorem of the discrete problem.
//!
//! `w` is a quadratic form of `q`, so each `F_b` is `(w / 2) Re(i q^T K_b
//! conj(q))` with a real `K_b` assembled once. The variation of a tail on
//! itself is that of slender-body theory (the tangent turning in the local
//! operator, the chord in the integral); every other pair's is the
//! derivative of its kernel along the displacement, by a fourth-order
//! central difference.

use super::discrete::{Map, node_map};
use crate::beam::fem::shape;
use crate::error::{Error, Result};
use crate::hydro::nonlocal::geometry::{Element, Nodes};
use crate::hydro::nonlocal::mobility::{self, Fluid};
use crate::hydro::nonlocal::{HeadResolution, kernel, slender};
use crate::numerics::quadrature::{WeightDerivative, gauss_legendre};
use crate::swimmer::Swimmer;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector4};
use std::f64::consts::PI;

/// The assembled hydrodynamics of the robot.
#[derive(Debug, Clone)]
pub(crate) struct Interaction {
    /// `R`.
    pub resistance: DMatrix<f64>,
    /// `K_b` of the head, tail A and tail B.
    pub thrust: [DMatrix<f64>; 3],
    /// `D`, N s/m.
    pub axial_drag: f64,
}

/// How a node moves with `q`: per coordinate `p`, the displacement of its
/// collocation point, and of its force (a point, or a tail element's
/// Hermite coefficients along `y`).
#[derive(Debug, Clone)]
struct Motion {
    target: Vec<(usize, Vector3<f64>)>,
    velocity: Vec<(usize, Vector3<f64>)>,
    source: Source,
}

#[derive(Debug, Clone)]
enum Source {
    Point(Vec<(usize, Vector3<f64>)>),
    Curve(Vec<(usize, Vector4<f64>)>),
}

/// What every pair of nodes needs: the discretisation, the fluid and how
/// each node moves.
struct Pairs<'a> {
    nodes: &'a Nodes,
    fluid: &'a Fluid,
    motions: &'a [Motion],
}

/// Gauss-Legendre points along an element for its displaced kernel.
const CURVE_POINTS: usize = 12;

/// Step of the central differences, per length scale of the pair.
const STEP: f64 = 1e-5;

/// Assembles `R`, the `K_b` and `D` for `swimmer` with `segments` elements
/// per tail, in the fluid of the swimmer (unbounded, or its wall).
pub(crate) fn assemble(
    swimmer: &Swimmer,
    segments: usize,
    head: &HeadResolution,
) -> Result<Interaction> {
    let fluid = Fluid {
        viscosity: swimmer.viscosity,
        wall: swimmer.wall_distance.is_some(),
    };
    let geometry = swimmer.nonlocal_geometry(segments);
    let nodes = geometry.nodes(head, fluid.wall)?;
    let m = mobility::assemble(&nodes, &fluid)?;
    let motions = motions(swimmer, &nodes, segments);
    let n = 2 + 2 * segments * nodes.filaments.len();
    let (pu, pf) = maps(&motions, n);
    let singular = || Error::Numerical {
        what: "the nonlocal mobility matrix (singular)".into(),
        residual: f64::INFINITY,
        tolerance: 0.0,
    };
    let x = m.clone().lu().solve(&pu).ok_or_else(singular)?;
    let resistance = pf.transpose() * &x;
    let mt = m.transpose().lu();
    let mut weights = Vec::new();
    for body in 0..3 {
        let mut e = DVector::zeros(m.nrows());
        for (k, &b) in nodes.body.iter().enumerate() {
            if body_of(b, swimmer.tail_a.is_some()) == body {
                e[3 * k] = 1.0;
            }
        }
        weights.push(mt.solve(&e).ok_or_else(singular)?);
    }
    let axial_drag: f64 = weights
        .iter()
        .map(|g| (0..nodes.collocation.len()).map(|k| g[3 * k]).sum::<f64>())
        .sum();
    let pairs = Pairs {
        nodes: &nodes,
        fluid: &fluid,
        motions: &motions,
    };
    let thrust = pairs.thrust_forms(&weights, &x, n);
    Ok(Interaction {
        resistance,
        thrust,
        axial_drag,
    })
}

/// Which thrust a geometry's body counts in: 0 the head, 1 tail A, 2 tail
/// B (without tail A, the geometry's body 1 is tail B).
fn body_of(body: usize, has_a: bool) -> usize {
    if body == 0 || has_a { body } else { 2 }
}

/// Each node's motion with `q`.
fn motions(swimmer: &Swimmer, nodes: &Nodes, segments: usize) -> Vec<Motion> {
    let center = Vector3::new(0.0, 0.0, swimmer.wall_distance.unwrap_or(0.0));
    let rigid = |p: &Vector3<f64>| vec![(0, Vector3::y()), (1, Vector3::z().cross(&(p - center)))];
    let mut out: Vec<Motion> = Vec::new();
    for k in 0..nodes.elements.len() {
        if let Element::Point(source) = nodes.elements[k] {
            let target = rigid(&nodes.collocation[k]);
            out.push(Motion {
                velocity: target.clone(),
                target,
                source: Source::Point(rigid(&source)),
            });
        }
    }
    let tails = [(swimmer.tail_a, 1.0), (swimmer.tail_b, -1.0)];
    let mut first = 2;
    for (tail, sigma) in tails.iter() {
        let Some(tail) = tail else { continue };
        let joint = sigma * swimmer.head.semi_major;
        let h = tail.length / segments as f64;
        for e in 0..segments {
            let maps = [
                node_map(e, first, joint, *sigma),
                node_map(e + 1, first, joint, *sigma),
            ];
            let coefficients = hermite_coefficients(&maps);
            let (mid, _) = shape(0.5, h);
            let mean = Vector4::new(0.5, h / 12.0, 0.5, -h / 12.0);
            out.push(Motion {
                target: coefficients
                    .iter()
                    .map(|(p, c)| (*p, Vector3::y() * c.dot(&mid)))
                    .collect(),
                velocity: coefficients
                    .iter()
                    .map(|(p, c)| (*p, Vector3::y() * c.dot(&mean)))
                    .collect(),
                source: Source::Curve(coefficients),
            });
        }
        first += 2 * segments;
    }
    out
}

/// Per coordinate, the element's four Hermite values `(Y_a, Y'_a, Y_b, Y'_b)`.
fn hermite_coefficients(maps: &[Map; 2]) -> Vec<(usize, Vector4<f64>)> {
    let mut out: Vec<(usize, Vector4<f64>)> = Vec::new();
    for (a, list) in maps.iter().flat_map(|m| m.iter()).enumerate() {
        for &(p, f) in list {
            match out.iter_mut().find(|(q, _)| *q == p) {
                Some((_, c)) => c[a] += f,
                None => {
                    let mut c = Vector4::zeros();
                    c[a] = f;
                    out.push((p, c));
                }
            }
        }
    }
    out
}

/// `P_u` and `P_f` (`3N x n`): a node's velocity rows and its force's
/// generalised-force rows (a tail element's mean, both).
fn maps(motions: &[Motion], n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut pu = DMatrix::zeros(3 * motions.len(), n);
    let mut pf = DMatrix::zeros(3 * motions.len(), n);
    for (k, m) in motions.iter().enumerate() {
        for (p, v) in &m.velocity {
            for c in 0..3 {
                pu[(3 * k + c, *p)] += v[c];
            }
        }
        let loads = match &m.source {
            Source::Point(list) => list.clone(),
            Source::Curve(_) => m.velocity.clone(),
        };
        for (p, v) in loads {
            for c in 0..3 {
                pf[(3 * k + c, p)] += v[c];
            }
        }
    }
    (pu, pf)
}

/// The `K_b`: `-sum_j u_b[j][p] . X[j, r]` with
/// `u_b[j][p] = sum_i E_ijp^T g_b,i`.
impl Pairs<'_> {
    fn thrust_forms(
        &self,
        weights: &[DVector<f64>],
        x: &DMatrix<f64>,
        n: usize,
    ) -> [DMatrix<f64>; 3] {
        use rayon::prelude::*;
        let columns: Vec<Vec<(usize, [Vector3<f64>; 3])>> = (0..self.nodes.elements.len())
            .into_par_iter()
            .map(|j| self.column(j, weights))
            .collect();
        let mut k = std::array::from_fn(|_| DMatrix::zeros(n, n));
        for (j, u) in columns.into_iter().enumerate() {
            for (p, g) in u {
                for (b, kb) in k.iter_mut().enumerate() {
                    for r in 0..n {
                        let xr = Vector3::new(x[(3 * j, r)], x[(3 * j + 1, r)], x[(3 * j + 2, r)]);
                        kb[(p, r)] -= g[b].dot(&xr);
                    }
                }
            }
        }
        k
    }

    /// `u_b[j][p] = sum_i E_ijp^T g_b,i` for element `j`, every `p`.
    fn column(&self, j: usize, weights: &[DVector<f64>]) -> Vec<(usize, [Vector3<f64>; 3])> {
        let mut u: Vec<(usize, [Vector3<f64>; 3])> = Vec::new();
        for i in 0..self.nodes.collocation.len() {
            for (p, e) in self.variations(i, j) {
                let g: [Vector3<f64>; 3] = std::array::from_fn(|b| {
                    let w = &weights[b];
                    e.transpose() * Vector3::new(w[3 * i], w[3 * i + 1], w[3 * i + 2])
                });
                match u.iter_mut().find(|(q, _)| *q == p) {
                    Some((_, acc)) => (0..3).for_each(|b| acc[b] += g[b]),
                    None => u.push((p, g)),
                }
            }
        }
        u
    }

    /// `E_ijp` for every coordinate `p` that moves target `i` or element `j`.
    fn variations(&self, i: usize, j: usize) -> Vec<(usize, Matrix3<f64>)> {
        let (nodes, motions) = (self.nodes, self.motions);
        let same_filament = nodes.body[i] == nodes.body[j] && nodes.body[i] > 0;
        let mut coordinates: Vec<usize> = motions[i].target.iter().map(|t| t.0).collect();
        match &motions[j].source {
            Source::Point(list) => coordinates.extend(list.iter().map(|t| t.0)),
            Source::Curve(list) => coordinates.extend(list.iter().map(|t| t.0)),
        }
        coordinates.sort_unstable();
        coordinates.dedup();
        let both_head = nodes.body[i] == 0 && nodes.body[j] == 0;
        coordinates
            .into_iter()
            .filter(|&p| !(both_head && p == 0))
            .map(|p| {
                let mut e = self.derivative(i, j, p, same_filament);
                if same_filament {
                    e += self.slender_variation(i, j, p);
                }
                (p, e)
            })
            .collect()
    }

    /// The fourth-order central difference of the kernel of element `j` at
    /// collocation point `i`, both displaced along coordinate `p` (the images
    /// alone within a filament, whose direct part is slender-body theory's).
    fn derivative(&self, i: usize, j: usize, p: usize, images_only: bool) -> Matrix3<f64> {
        let (nodes, motions) = (self.nodes, self.motions);
        if images_only && !self.fluid.wall {
            return Matrix3::zeros();
        }
        let target = motions[i]
            .target
            .iter()
            .find(|t| t.0 == p)
            .map_or(Vector3::zeros(), |t| t.1);
        let x = nodes.collocation[i];
        let scale = (x - nodes.elements[j].center())
            .norm()
            .max(match nodes.elements[j] {
                Element::Segment(s) => s.blob.max(s.length()),
                Element::Point(_) => 0.0,
            });
        let size = target
            .norm()
            .max(Self::source_size(&motions[j].source, p))
            .max(1e-300);
        let step = STEP * scale / size;
        let at =
            |lambda: f64| self.displaced_kernel(j, p, lambda, &(x + target * lambda), images_only);
        (at(-2.0 * step) - at(2.0 * step) + (at(step) - at(-step)) * 8.0) / (12.0 * step)
    }

    fn source_size(source: &Source, p: usize) -> f64 {
        match source {
            Source::Point(list) => list.iter().find(|t| t.0 == p).map_or(0.0, |t| t.1.norm()),
            Source::Curve(list) => list.iter().find(|t| t.0 == p).map_or(0.0, |t| t.1.amax()),
        }
    }

    /// The kernel of element `j` at `x`, the element displaced by `lambda`
    /// along coordinate `p`: a point force moved, or a segment bent into its
    /// Hermite shape and integrated by Gauss-Legendre.
    fn displaced_kernel(
        &self,
        j: usize,
        p: usize,
        lambda: f64,
        x: &Vector3<f64>,
        images_only: bool,
    ) -> Matrix3<f64> {
        let (mu, fluid) = (self.fluid.viscosity, self.fluid);
        match (&self.nodes.elements[j], &self.motions[j].source) {
            (Element::Point(y), Source::Point(list)) => {
                let d = list
                    .iter()
                    .find(|t| t.0 == p)
                    .map_or(Vector3::zeros(), |t| t.1);
                mobility::kernel(&Element::Point(y + d * lambda), x, fluid)
            }
            (Element::Segment(s), Source::Curve(list)) => {
                let c = list
                    .iter()
                    .find(|t| t.0 == p)
                    .map_or(Vector4::zeros(), |t| t.1);
                let h = s.length();
                let mut g = Matrix3::zeros();
                for (node, weight) in gauss_legendre(CURVE_POINTS, WeightDerivative::AtNode) {
                    let u = (node + 1.0) / 2.0;
                    let (n, _) = shape(u, h);
                    let y = s.start + (s.end - s.start) * u + Vector3::y() * (lambda * c.dot(&n));
                    let point = if images_only {
                        kernel::wall_images(x, &y, 0.0, mu)
                    } else if fluid.wall {
                        kernel::regularized_blake(x, &y, s.blob, mu)
                    } else {
                        kernel::regularized_stokeslet(x, &y, s.blob, mu)
                    };
                    g += point * (weight / 2.0);
                }
                g
            }
            _ => Matrix3::zeros(),
        }
    }

    /// Slender-body theory's variation within a tail (module docs of
    /// [`slender`]): the x velocity at element `i`'s midpoint per unit lateral
    /// force on element `j`,
    /// `sigma [J_ij + d_ij (Lg_i - 3 - sum_l I_il) Y'_i] / (8 pi mu h_j)` with
    /// `J_ij = int_j (Y(s_i) - Y(s')) / (s_i - s') / sqrt((s_i - s')^2 + delta^2) ds'`.
    fn slender_variation(&self, i: usize, j: usize, p: usize) -> Matrix3<f64> {
        let (nodes, motions) = (self.nodes, self.motions);
        let Some((range, radius)) = nodes.filaments.iter().find(|(r, _)| r.contains(&i)) else {
            return Matrix3::zeros();
        };
        let coefficient = |k: usize| match &motions[k].source {
            Source::Curve(list) => list
                .iter()
                .find(|t| t.0 == p)
                .map_or(Vector4::zeros(), |t| t.1),
            Source::Point(_) => Vector4::zeros(),
        };
        let (ci, cj) = (coefficient(i), coefficient(j));
        let Element::Segment(seg) = nodes.elements[j] else {
            return Matrix3::zeros();
        };
        let h = seg.length();
        let count = range.len();
        let length = h * count as f64;
        let sigma = (seg.end.x - seg.start.x).signum();
        let (ki, kj) = (i - range.start, j - range.start);
        let si = (ki as f64 + 0.5) * h;
        let delta = slender::DELTA_RADII * radius;
        let (mid, _) = shape(0.5, h);
        let y_i = ci.dot(&mid);
        let mut integral = 0.0;
        for (node, weight) in gauss_legendre(CURVE_POINTS, WeightDerivative::AtNode) {
            let u = (node + 1.0) / 2.0;
            let s = (kj as f64 + u) * h;
            let (n, _) = shape(u, h);
            integral += weight * h / 2.0 * (y_i - cj.dot(&n))
                / (si - s)
                / ((si - s).powi(2) + delta * delta).sqrt();
        }
        let mut value = sigma * integral;
        if i == j {
            let slope = (ci[2] - ci[0]) / h;
            let a2 =
                radius * radius * slender::radius_profile_squared(si.min(length - si), *radius);
            let log = (4.0 * si * (length - si) / a2).ln();
            let total = (si / delta).asinh() + ((length - si) / delta).asinh();
            value += sigma * slope * (log - 3.0 - total);
        }
        let mut e = Matrix3::zeros();
        e[(0, 1)] = value / (8.0 * PI * self.fluid.viscosity * h);
        e
    }
}
