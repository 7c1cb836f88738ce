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
//! derivative of its kernel along the displacement: two gradients per pair,
//! by central differences ([`Gradient`]).

use super::discrete::{Map, node_map};
use crate::beam::fem::shape as fem_shape;
use crate::error::Result;
use crate::hydro::nonlocal::geometry::{Element, Nodes};
use crate::hydro::nonlocal::mobility::{self, Fluid};
use crate::hydro::nonlocal::{HeadResolution, kernel, slender};
use crate::numerics::quadrature;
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

/// Gauss-Legendre points along an element at least `FAR_LENGTHS` of its
/// lengths (or blobs) from the collocation point.
const FAR_POINTS: usize = 6;

/// Distance, in element lengths, beyond which `FAR_POINTS` suffice.
const FAR_LENGTHS: f64 = 3.0;

/// Step of the central differences, per length scale of the pair.
const STEP: f64 = 1e-5;

/// Assembles `R`, the `K_b` and `D` for `swimmer` with `elements` beam
/// elements per tail, each of `segments / elements` hydrodynamic segments,
/// in the fluid of the swimmer (unbounded, or its wall).
pub(crate) fn assemble(
    swimmer: &Swimmer,
    elements: usize,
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
    let motions = motions(swimmer, &nodes, elements, segments);
    let n = 2 + 2 * elements * nodes.filaments.len();
    let (pu, pf) = maps(&motions, n);
    let lu = mobility::factorised(&m)?;
    let mut scratch = Vec::new();
    let mut x = pu;
    lu.solve_columns(&mut x);
    let resistance = pf.transpose() * &x;
    let mut weights = Vec::new();
    for body in 0..3 {
        let mut e = DVector::zeros(m.nrows());
        for (k, &b) in nodes.body.iter().enumerate() {
            if body_of(b, swimmer.tail_a.is_some()) == body {
                e[3 * k] = 1.0;
            }
        }
        lu.solve_transpose(e.as_mut_slice(), &mut scratch);
        weights.push(e);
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

/// Each node's motion with `q`: a tail segment moves with the cubic of the
/// beam element it lies in (`segments / elements` segments an element).
fn motions(swimmer: &Swimmer, nodes: &Nodes, elements: usize, segments: usize) -> Vec<Motion> {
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
    let per = segments / elements;
    let mut first = 2;
    for (tail, sigma) in tails.iter() {
        let Some(tail) = tail else { continue };
        let joint = sigma * swimmer.head.semi_major;
        let h = tail.length / segments as f64;
        for e in 0..elements {
            let maps = [
                node_map(e, first, joint, *sigma),
                node_map(e + 1, first, joint, *sigma),
            ];
            let element = hermite_coefficients(&maps);
            for k in 0..per {
                let coefficients = restricted(&element, h * per as f64, k, per);
                let (mid, _) = fem_shape(0.5, h);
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
        }
        first += 2 * elements;
    }
    out
}

/// The Hermite values `(Y_a, Y'_a, Y_b, Y'_b)` of piece `k` of `per` equal
/// pieces of an element of length `length` whose own are `element`: its
/// cubic's values `c . N(u)` and slopes `c . dN/ds` at the piece's ends,
/// so that the piece's cubic is the element's.
fn restricted(
    element: &[(usize, Vector4<f64>)],
    length: f64,
    k: usize,
    per: usize,
) -> Vec<(usize, Vector4<f64>)> {
    let [a, b] = [k, k + 1].map(|end| fem_shape(end as f64 / per as f64, length));
    element
        .iter()
        .map(|(p, c)| {
            let values = Vector4::new(c.dot(&a.0), c.dot(&a.1), c.dot(&b.0), c.dot(&b.1));
            (*p, values)
        })
        .collect()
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

/// The kernel's first variation between element `j` and collocation point
/// `i`, in a basis: the gradients with `x` along `e_x` and `e_y` of the
/// kernel (a point force's, or integrated along a segment), and for a
/// segment the `e_y` gradient weighted by each Hermite shape function.
/// Every displacement here is parallel to the wall, along which the kernels
/// depend on `x - y` alone, so moving the source by `v` is moving `x` by `-v`.
struct Gradient {
    target: [Matrix3<f64>; 2],
    shape: Option<[Matrix3<f64>; 4]>,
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
        let count = self.nodes.elements.len();
        let columns: Vec<[DMatrix<f64>; 3]> = (0..count)
            .into_par_iter()
            .map(|j| self.column(j, weights, n))
            .collect();
        std::array::from_fn(|b| {
            let mut u = DMatrix::zeros(n, 3 * count);
            for (j, column) in columns.iter().enumerate() {
                u.columns_mut(3 * j, 3).copy_from(&column[b]);
            }
            -(u * x)
        })
    }

    /// `u_b[j][p]` for element `j`, every `p`: rows `p`, columns the three
    /// components, one matrix per body.
    fn column(&self, j: usize, weights: &[DVector<f64>], n: usize) -> [DMatrix<f64>; 3] {
        let mut u: [DMatrix<f64>; 3] = std::array::from_fn(|_| DMatrix::zeros(n, 3));
        for i in 0..self.nodes.collocation.len() {
            let g: [Vector3<f64>; 3] = std::array::from_fn(|b| {
                let w = &weights[b];
                Vector3::new(w[3 * i], w[3 * i + 1], w[3 * i + 2])
            });
            let mut add = |p: usize, e: &Matrix3<f64>| {
                for (ub, gb) in u.iter_mut().zip(&g) {
                    let v = e.tr_mul(gb);
                    for c in 0..3 {
                        ub[(p, c)] += v[c];
                    }
                }
            };
            if let Some(gradient) = self.gradient(i, j) {
                for (p, t) in &self.motions[i].target {
                    add(*p, &(gradient.target[0] * t.x + gradient.target[1] * t.y));
                }
                match (&self.motions[j].source, &gradient.shape) {
                    (Source::Point(list), _) => {
                        for (p, v) in list {
                            add(
                                *p,
                                &(-(gradient.target[0] * v.x + gradient.target[1] * v.y)),
                            );
                        }
                    }
                    (Source::Curve(list), Some(shape)) => {
                        for (p, c) in list {
                            let e = (0..4).fold(Matrix3::zeros(), |e, k| e - shape[k] * c[k]);
                            add(*p, &e);
                        }
                    }
                    (Source::Curve(_), None) => {}
                }
            }
            if self.same_filament(i, j) {
                for p in self.coordinates(i, j) {
                    add(p, &self.slender_variation(i, j, p));
                }
            }
        }
        u
    }

    fn same_filament(&self, i: usize, j: usize) -> bool {
        let body = &self.nodes.body;
        body[i] == body[j] && body[i] > 0
    }

    /// The coordinates that move target `i` or element `j`, once each.
    fn coordinates(&self, i: usize, j: usize) -> Vec<usize> {
        let motions = self.motions;
        let mut coordinates: Vec<usize> = motions[i].target.iter().map(|t| t.0).collect();
        match &motions[j].source {
            Source::Point(list) => coordinates.extend(list.iter().map(|t| t.0)),
            Source::Curve(list) => coordinates.extend(list.iter().map(|t| t.0)),
        }
        coordinates.sort_unstable();
        coordinates.dedup();
        coordinates
    }

    /// The [`Gradient`] of element `j` at collocation point `i`: of its
    /// kernel, or within a filament of its wall images alone (the direct
    /// part is slender-body theory's); `None` where there is nothing to
    /// vary. Second-order central differences of step `STEP` times the
    /// kernel's length scale.
    fn gradient(&self, i: usize, j: usize) -> Option<Gradient> {
        let images_only = self.same_filament(i, j);
        if images_only && !self.fluid.wall {
            return None;
        }
        let x = self.nodes.collocation[i];
        match self.nodes.elements[j] {
            Element::Point(y) => {
                let element = Element::Point(y);
                let target =
                    self.differences(&x, &y, 0.0, |z| mobility::kernel(&element, z, self.fluid));
                Some(Gradient {
                    target,
                    shape: None,
                })
            }
            Element::Segment(s) => {
                let (mu, h) = (self.fluid.viscosity, s.length());
                let mut target = [Matrix3::zeros(); 2];
                let mut shape = [Matrix3::zeros(); 4];
                let far = (x - s.midpoint()).norm() > FAR_LENGTHS * h.max(s.blob);
                let points = if far { FAR_POINTS } else { CURVE_POINTS };
                for &(node, weight) in quadrature::cached(points) {
                    let u = (node + 1.0) / 2.0;
                    let y = s.start + (s.end - s.start) * u;
                    let d = self.differences(&x, &y, s.blob, |z| {
                        if images_only {
                            kernel::wall_images(z, &y, 0.0, mu)
                        } else if self.fluid.wall {
                            kernel::regularized_blake(z, &y, s.blob, mu)
                        } else {
                            kernel::regularized_stokeslet(z, &y, s.blob, mu)
                        }
                    });
                    let (n, _) = fem_shape(u, h);
                    for c in 0..2 {
                        target[c] += d[c] * (weight / 2.0);
                    }
                    for k in 0..4 {
                        shape[k] += d[1] * (weight / 2.0 * n[k]);
                    }
                }
                Some(Gradient {
                    target,
                    shape: Some(shape),
                })
            }
        }
    }

    /// `dG/dx_x` and `dG/dx_y` of `g` at `x` (its source at `y`, of blob
    /// `blob`), by central differences.
    fn differences(
        &self,
        x: &Vector3<f64>,
        y: &Vector3<f64>,
        blob: f64,
        g: impl Fn(&Vector3<f64>) -> Matrix3<f64>,
    ) -> [Matrix3<f64>; 2] {
        let step = STEP * (x - y).norm().max(blob);
        [Vector3::x(), Vector3::y()]
            .map(|e| (g(&(x + e * step)) - g(&(x - e * step))) / (2.0 * step))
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
        let (mid, _) = fem_shape(0.5, h);
        let y_i = ci.dot(&mid);
        let mut integral = 0.0;
        for &(node, weight) in quadrature::cached(CURVE_POINTS) {
            let u = (node + 1.0) / 2.0;
            let s = (kj as f64 + u) * h;
            let (n, _) = fem_shape(u, h);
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
