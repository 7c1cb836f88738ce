//! Whether a set of coils can be built: pairs of windings that intersect.
//!
//! A winding is the solid annular cylinder `r_in <= rho <= r_out`,
//! `|z| <= L/2` in its coil's frame. Two windings intersect if some point
//! lies strictly inside both; windings that only touch (the default
//! layout's neighbours meet along a corner) do not. With the margin of a
//! point in a winding, `min(rho - r_in, r_out - rho, L/2 - |z|)` (positive
//! inside), the test maximises `min(margin_a, margin_b)`: over a grid of
//! cell midpoints of winding `a` (6 radii x 96 angles x 48 lengths), then by
//! a compass search from the best 8 samples (steps from a cell down to
//! `1e-9` of the winding's size). The windings intersect if the maximum is
//! positive. Windings of zero cross-section (single loops, sheets) have no
//! inside and never intersect by this definition.

use super::coil::Coil;
use nalgebra::Vector3;

const RADII: usize = 6;
const ANGLES: usize = 96;
const LENGTHS: usize = 48;

/// The pairs `(first, second)` of coils, in file order, whose windings
/// intersect.
pub fn intersecting_windings(coils: &[Coil]) -> Vec<(String, String)> {
    let mut pairs = Vec::new();
    for (i, a) in coils.iter().enumerate() {
        for b in &coils[i + 1..] {
            if may_meet(a, b) && overlaps(a, b) {
                pairs.push((a.name.clone(), b.name.clone()));
            }
        }
    }
    pairs
}

/// The bounding spheres of the windings meet.
fn may_meet(a: &Coil, b: &Coil) -> bool {
    let reach = |c: &Coil| c.outer_radius.hypot(0.5 * c.length);
    (a.center - b.center).norm() < reach(a) + reach(b)
}

/// Some point lies strictly inside both windings (module docs).
fn overlaps(a: &Coil, b: &Coil) -> bool {
    let both = |p: &Vector3<f64>| margin(a, p).min(margin(b, p));
    let mut samples: Vec<(f64, Vector3<f64>)> =
        grid(a).into_iter().map(|p| (both(&p), p)).collect();
    samples.sort_by(|x, y| y.0.total_cmp(&x.0));
    let size = (a.outer_radius - a.inner_radius)
        .max(a.length)
        .max(a.outer_radius);
    let step = (a.outer_radius - a.inner_radius).min(a.length) / RADII as f64;
    samples
        .iter()
        .take(8)
        .any(|&(best, p)| best > 0.0 || climb(&both, p, step, 1e-9 * size) > 0.0)
}

/// Cell midpoints of `a`'s winding.
fn grid(a: &Coil) -> Vec<Vector3<f64>> {
    let axis = a.axis.normalize();
    let u = super::current_loop::any_normal(&axis);
    let v = axis.cross(&u);
    let cell = |k: usize, n: usize| (k as f64 + 0.5) / n as f64;
    let mut out = Vec::with_capacity(RADII * ANGLES * LENGTHS);
    for i in 0..RADII {
        let r = a.inner_radius + (a.outer_radius - a.inner_radius) * cell(i, RADII);
        for k in 0..LENGTHS {
            let z = a.length * (cell(k, LENGTHS) - 0.5);
            for j in 0..ANGLES {
                let phi = 2.0 * std::f64::consts::PI * cell(j, ANGLES);
                out.push(a.center + axis * z + (u * phi.cos() + v * phi.sin()) * r);
            }
        }
    }
    out
}

/// Compass search for the maximum of `f` from `p`: try the six steps
/// along the axes, move to the best improvement, halve the step when none
/// improves, stop below `min_step`. Returns the value reached.
fn climb(
    f: &dyn Fn(&Vector3<f64>) -> f64,
    mut p: Vector3<f64>,
    mut step: f64,
    min_step: f64,
) -> f64 {
    let mut value = f(&p);
    while step > min_step && value <= 0.0 {
        let best = (0..6)
            .map(|k| {
                let mut q = p;
                q[k / 2] += if k % 2 == 0 { step } else { -step };
                (f(&q), q)
            })
            .max_by(|x, y| x.0.total_cmp(&y.0))
            .expect("six candidates");
        if best.0 > value {
            (value, p) = best;
        } else {
            step *= 0.5;
        }
    }
    value
}

/// How far inside `c`'s winding `p` lies (negative outside).
fn margin(c: &Coil, p: &Vector3<f64>) -> f64 {
    let axis = c.axis.normalize();
    let d = p - c.center;
    let z = d.dot(&axis);
    let rho = (d - axis * z).norm();
    (rho - c.inner_radius)
        .min(c.outer_radius - rho)
        .min(0.5 * c.length - z.abs())
}
