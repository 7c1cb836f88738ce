//! What the nonlocal hydrodynamics sees of a robot: bodies by their
//! points, tangents and radii, and how each is discretised
//! ([docs/model.md section 2, nonlocal hydrodynamics](crate::model_doc#nonlocal-hydrodynamics)).
//!
//! - A [`Filament`] is a straight line of centreline points with a radius.
//!   Each piece between two points carries a constant force, collocated at
//!   its midpoint. On itself the filament acts by slender-body theory
//!   ([`super::slender`]); on other bodies each piece acts as a regularized
//!   Stokeslet segment with the blob `e = sqrt(e) a` ([`BLOB_PER_RADIUS`]):
//!   with that blob the regularized line's velocity is, term for term, the
//!   local part of slender-body theory (model.md), and it stays finite
//!   where the tail meets the head.
//! - A [`Spheroid`] (the head) is represented by the method of fundamental
//!   solutions: point forces on an inner confocal spheroid of minor
//!   semi-axis `shrink b`, as many as collocation points on the surface,
//!   both on rings equally spaced in the spheroidal angle.
//!
//! Positions are in metres in the frame of the fluid. Above a wall, the wall
//! is the plane `z = 0` and every body lies above it.

use super::segment::Segment;
use crate::error::{Error, Result};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Blob size per filament radius, `sqrt(e) = 1.6487`: the regularized
/// Stokeslet line of this blob has the velocity of slender-body theory's
/// local operator for a filament of that radius (model.md).
pub const BLOB_PER_RADIUS: f64 = 1.648_721_270_700_128_1;

/// A slender filament: centreline points (its tangents are the chords) and
/// a radius, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Filament {
    /// Centreline points, at least two, m.
    pub points: Vec<Vector3<f64>>,
    /// Radius, m.
    pub radius: f64,
}

/// A prolate spheroid (or a sphere): centre, unit symmetry axis, semi-axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spheroid {
    /// Centre, m.
    pub center: Vector3<f64>,
    /// Symmetry axis (normalised on use).
    pub axis: Vector3<f64>,
    /// Semi-axis along the axis, m.
    pub semi_major: f64,
    /// Semi-axis across it, at most `semi_major`, m.
    pub semi_minor: f64,
}

/// One body of a geometry.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// A tail.
    Filament(Filament),
    /// A head.
    Spheroid(Spheroid),
}

/// The bodies whose hydrodynamic interaction is solved together.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Geometry {
    /// Every body.
    pub bodies: Vec<Body>,
}

/// How finely a spheroid is represented.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadResolution {
    /// Rings per unit aspect ratio `a / b`.
    pub rings_per_aspect: f64,
    /// Fewest rings, whatever the aspect ratio.
    pub min_rings: usize,
    /// Collocation points (and point forces) on each ring.
    pub points_per_ring: usize,
    /// Minor semi-axis of the inner spheroid of the forces, per `b`.
    pub shrink: f64,
}

impl Default for HeadResolution {
    /// 8 rings per unit aspect, at least 16, 8 points each, forces at 0.3 `b`:
    /// every resistance of the sphere to `1e-6`, of the 80 x 25 um head to
    /// `4e-4` and of aspect 10 to `3e-4` (`docs/verification.md`).
    fn default() -> Self {
        HeadResolution {
            rings_per_aspect: 8.0,
            min_rings: 16,
            points_per_ring: 8,
            shrink: 0.3,
        }
    }
}

impl HeadResolution {
    /// The rings of a spheroid of semi-axes `a >= b`:
    /// `ceil(rings_per_aspect a / b)`, at least `min_rings`.
    pub fn rings(&self, a: f64, b: f64) -> usize {
        ((self.rings_per_aspect * a / b).ceil() as usize).max(self.min_rings)
    }
}

/// Where the kernels act: a regularized segment or a point force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Element {
    /// A regularized Stokeslet segment (a piece of a filament).
    Segment(Segment),
    /// A point force of the method of fundamental solutions.
    Point(Vector3<f64>),
}

impl Element {
    /// Where the element's force acts on average (torques are taken here).
    pub fn center(&self) -> Vector3<f64> {
        match self {
            Element::Segment(s) => s.midpoint(),
            Element::Point(p) => *p,
        }
    }
}

/// A discretised geometry: collocation point `k` pairs with element `k`, and
/// `body[k]` is the index of the body both belong to.
#[derive(Debug, Clone, PartialEq)]
pub struct Nodes {
    /// Where the velocity is prescribed, m.
    pub collocation: Vec<Vector3<f64>>,
    /// Where the force acts.
    pub elements: Vec<Element>,
    /// The body of each node.
    pub body: Vec<usize>,
    /// Each filament's nodes and radius, m: the slender-body blocks.
    pub filaments: Vec<(std::ops::Range<usize>, f64)>,
}

impl Geometry {
    /// Discretises every body, checking it (and, with a wall, that it lies
    /// above `z = 0`).
    pub fn nodes(&self, head: &HeadResolution, wall: bool) -> Result<Nodes> {
        let mut nodes = Nodes {
            collocation: Vec::new(),
            elements: Vec::new(),
            body: Vec::new(),
            filaments: Vec::new(),
        };
        for (index, body) in self.bodies.iter().enumerate() {
            let before = nodes.elements.len();
            match body {
                Body::Filament(f) => {
                    filament_nodes(f, wall, &mut nodes)?;
                    let range = before..nodes.elements.len();
                    nodes.filaments.push((range, f.radius));
                }
                Body::Spheroid(s) => spheroid_nodes(s, head, wall, &mut nodes)?,
            }
            nodes
                .body
                .resize(before + (nodes.elements.len() - before), index);
        }
        Ok(nodes)
    }
}

fn filament_nodes(f: &Filament, wall: bool, nodes: &mut Nodes) -> Result<()> {
    if f.points.len() < 2 || !(f.radius > 0.0 && f.radius.is_finite()) {
        return Err(Error::input(
            "filament",
            "needs at least two points and a positive radius",
        ));
    }
    let blob = BLOB_PER_RADIUS * f.radius;
    for pair in f.points.windows(2) {
        let segment = Segment {
            start: pair[0],
            end: pair[1],
            blob,
        };
        let length = segment.length();
        if !(length > 0.0 && length.is_finite()) {
            return Err(Error::input("filament", "two consecutive points coincide"));
        }
        if wall && !pair.iter().all(|p| p.z > f.radius) {
            return Err(Error::input("filament", "a point is not above the wall"));
        }
        nodes.collocation.push(segment.midpoint());
        nodes.elements.push(Element::Segment(segment));
    }
    Ok(())
}

fn spheroid_nodes(s: &Spheroid, res: &HeadResolution, wall: bool, nodes: &mut Nodes) -> Result<()> {
    let (a, b) = (s.semi_major, s.semi_minor);
    let axis = s.axis.normalize();
    if !(b > 0.0 && a >= b && a.is_finite() && axis.iter().all(|v| v.is_finite())) {
        return Err(Error::input(
            "spheroid",
            "needs 0 < semi_minor <= semi_major and a unit axis",
        ));
    }
    let reach = (a * a * axis.z * axis.z + b * b * (1.0 - axis.z * axis.z)).sqrt();
    if wall && (s.center.z - reach <= 0.0 || s.center.z.is_nan()) {
        return Err(Error::input("spheroid", "is not above the wall"));
    }
    let rings = res.rings(a, b);
    let inner_b = res.shrink * b;
    let inner_a = (a * a - b * b + inner_b * inner_b).sqrt();
    let (e1, e2) = perpendiculars(&axis);
    let m = res.points_per_ring;
    for ring in 0..rings {
        let theta = (ring as f64 + 0.5) * PI / rings as f64;
        let stagger = 0.5 * (ring % 2) as f64;
        for k in 0..m {
            let on = |shift: f64, major: f64, minor: f64| {
                let phi = (k as f64 + stagger + shift) * 2.0 * PI / m as f64;
                s.center
                    + axis * (major * theta.cos())
                    + (e1 * phi.cos() + e2 * phi.sin()) * (minor * theta.sin())
            };
            nodes.collocation.push(on(0.0, a, b));
            nodes
                .elements
                .push(Element::Point(on(0.25, inner_a, inner_b)));
        }
    }
    Ok(())
}

/// Two unit vectors completing `axis` to a right-handed frame.
fn perpendiculars(axis: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if axis.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    let e1 = helper.cross(axis).normalize();
    (e1, axis.cross(&e1))
}
