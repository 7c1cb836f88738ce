//! The mobility problem of a discretised geometry: the velocity at every
//! collocation point is the sum of every element's kernel times its force,
//! `U = M F`, solved for `F` by one LU factorisation of the dense `3n x 3n`
//! matrix `M` ([docs/model.md section 2, nonlocal hydrodynamics](crate::model_doc#nonlocal-hydrodynamics)).
//!
//! Forces are those the bodies exert on the fluid, so for a rigid motion
//! they sum to the resistance `Z (V, Omega)` of the crate's convention.

use super::geometry::{Element, Geometry, HeadResolution, Nodes};
use super::segment::Segment;
use super::{kernel, slender};
use crate::error::{Error, Result};
use crate::numerics::lu::Lu;
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

/// The fluid of the nonlocal hydrodynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fluid {
    /// Viscosity, Pa s.
    pub viscosity: f64,
    /// A no-slip wall at `z = 0` under the bodies.
    pub wall: bool,
}

/// The velocity at `x` per unit force on `element`.
pub fn kernel(element: &Element, x: &Vector3<f64>, fluid: &Fluid) -> Matrix3<f64> {
    let mu = fluid.viscosity;
    match (element, fluid.wall) {
        (Element::Segment(s), false) => s.unbounded(x, mu),
        (Element::Segment(s), true) => s.unbounded(x, mu) + s.images(x, mu),
        (Element::Point(p), false) => kernel::stokeslet(x, p, mu),
        (Element::Point(p), true) => kernel::blake(x, p, mu),
    }
}

/// A geometry's mobility matrix, factorised.
#[derive(Debug, Clone)]
pub struct Mobility {
    /// The discretisation.
    pub nodes: Nodes,
    lu: Lu,
}

impl Mobility {
    /// Discretises `geometry`, assembles `M` and factorises it.
    pub fn new(geometry: &Geometry, fluid: &Fluid, head: &HeadResolution) -> Result<Mobility> {
        if !(fluid.viscosity > 0.0 && fluid.viscosity.is_finite()) {
            return Err(Error::invalid(
                "viscosity_pa_s",
                fluid.viscosity,
                "a positive viscosity",
            ));
        }
        let nodes = geometry.nodes(head, fluid.wall)?;
        let lu = factorised(&assemble(&nodes, fluid)?)?;
        Ok(Mobility { nodes, lu })
    }

    /// Number of nodes (elements).
    pub fn len(&self) -> usize {
        self.nodes.elements.len()
    }

    /// Whether the geometry has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.elements.is_empty()
    }

    /// The forces on the fluid that give `velocities` at the collocation
    /// points.
    pub fn forces(&self, velocities: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
        let mut b: Vec<f64> = velocities.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
        self.lu.solve(&mut b, &mut Vec::new());
        b.chunks_exact(3)
            .map(|c| Vector3::new(c[0], c[1], c[2]))
            .collect()
    }

    /// The 6x6 resistance of the bodies `moving` (all if `None`) in rigid
    /// motion together, about `reference`, the others held still:
    /// `(force, torque) = Z (V, Omega)` of what they exert on the fluid.
    pub fn rigid_resistance(
        &self,
        reference: &Vector3<f64>,
        moving: Option<&[usize]>,
    ) -> Matrix6<f64> {
        let mut z = Matrix6::zeros();
        for mode in 0..6 {
            let mut motion = Vector6::zeros();
            motion[mode] = 1.0;
            let (v, w) = (motion.fixed_rows::<3>(0), motion.fixed_rows::<3>(3));
            let velocities: Vec<Vector3<f64>> = (0..self.len())
                .map(|k| {
                    let moves = moving.is_none_or(|m| m.contains(&self.nodes.body[k]));
                    let arm = self.nodes.collocation[k] - reference;
                    if moves {
                        v + w.cross(&arm)
                    } else {
                        Vector3::zeros()
                    }
                })
                .collect();
            let forces = self.forces(&velocities);
            for (k, f) in forces.iter().enumerate() {
                let arm = self.nodes.elements[k].center() - reference;
                let torque = arm.cross(f);
                for i in 0..3 {
                    z[(i, mode)] += f[i];
                    z[(i + 3, mode)] += torque[i];
                }
            }
        }
        z
    }
}

/// The LU factors of a mobility matrix; an error if it is singular.
pub(crate) fn factorised(matrix: &DMatrix<f64>) -> Result<Lu> {
    let mut lu = Lu::default();
    if !lu.factor(matrix) {
        return Err(Error::Numerical {
            what: "the nonlocal mobility matrix (singular)".into(),
            residual: f64::INFINITY,
            tolerance: 0.0,
        });
    }
    Ok(lu)
}

/// `M`: block `(i, j)` is the kernel of element `j` at collocation point
/// `i`, except within a filament, where it is slender-body theory's.
pub(crate) fn assemble(nodes: &Nodes, fluid: &Fluid) -> Result<DMatrix<f64>> {
    let n = nodes.elements.len();
    let mut m = DMatrix::zeros(3 * n, 3 * n);
    for (i, x) in nodes.collocation.iter().enumerate() {
        for (j, element) in nodes.elements.iter().enumerate() {
            let g = kernel(element, x, fluid);
            m.fixed_view_mut::<3, 3>(3 * i, 3 * j).copy_from(&g);
        }
    }
    for (range, radius) in &nodes.filaments {
        let segments: Vec<Segment> = nodes.elements[range.clone()]
            .iter()
            .filter_map(|e| match e {
                Element::Segment(s) => Some(*s),
                Element::Point(_) => None,
            })
            .collect();
        let mut block = slender::self_mobility(&segments, *radius, fluid.viscosity)?;
        if fluid.wall {
            add_images(&mut block, &segments, fluid.viscosity);
        }
        let start = 3 * range.start;
        m.view_mut((start, start), (block.nrows(), block.ncols()))
            .copy_from(&block);
    }
    Ok(m)
}

/// Adds each segment's (singular) wall images at every midpoint.
fn add_images(block: &mut DMatrix<f64>, segments: &[Segment], viscosity: f64) {
    for (k, target) in segments.iter().enumerate() {
        for (j, source) in segments.iter().enumerate() {
            let g = slender::image_mobility(source, &target.midpoint(), viscosity);
            let mut view = block.fixed_view_mut::<3, 3>(3 * k, 3 * j);
            view += g;
        }
    }
}
