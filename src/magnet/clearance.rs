//! Whether a set of coils can be built: pairs of windings that intersect.
//!
//! A winding is the solid annular cylinder `r_in <= rho <= r_out`,
//! `|z| <= L/2` in its coil's frame. Two windings intersect if some point
//! lies strictly inside both; windings that only touch (the default
//! layout's neighbours meet along a corner) do not. With the margin of a
//! point in a winding, `min(rho - r_in, r_out - rho, L/2 - |z|)` (positive
//! inside), the test maximises `min(margin_a, margin_b)`: over a grid of
//! cell midpoints of winding `a` (4 radii x 64 angles x 32 lengths), then by
//! a pattern search from the best 8 samples (steps from a cell down to
//! `1e-6` of the winding's size, at most 100 moves). The windings intersect if the maximum is
//! positive. Windings of zero cross-section (single loops, sheets) have no
//! inside and never intersect by this definition.

use super::coil::Coil;
use nalgebra::Vector3;

const RADII: usize = 4;
const ANGLES: usize = 64;
const LENGTHS: usize = 32;

/// A warning for every pair of coils whose windings intersect
/// ([`intersecting_windings`]): a layout that cannot be built, whose field
/// is computed all the same.
pub fn winding_warnings(coils: &[Coil]) -> Vec<String> {
    intersecting_windings(coils)
        .into_iter()
        .map(|(a, b)| {
            format!(
                "the windings of coils {a} and {b} intersect: this layout cannot be built (its field is computed all the same)"
            )
        })
        .collect()
}

/// The pairs `(first, second)` of coils, in file order, whose windings
/// intersect.
pub fn intersecting_windings(coils: &[Coil]) -> Vec<(String, String)> {
    let solids: Vec<Solid> = coils.iter().map(Solid::new).collect();
    let mut pairs = Vec::new();
    for (i, a) in solids.iter().enumerate() {
        for (j, b) in solids.iter().enumerate().skip(i + 1) {
            if a.may_meet(b) && a.overlaps(b) {
                pairs.push((coils[i].name.clone(), coils[j].name.clone()));
            }
        }
    }
    pairs
}

/// A winding as a solid: centre, unit axis and two normals, radii and
/// half-length.
struct Solid {
    center: Vector3<f64>,
    axis: Vector3<f64>,
    u: Vector3<f64>,
    v: Vector3<f64>,
    r_in: f64,
    r_out: f64,
    half: f64,
}

impl Solid {
    fn new(c: &Coil) -> Solid {
        let axis = c.axis.normalize();
        let u = super::current_loop::any_normal(&axis);
        Solid {
            center: c.center,
            axis,
            u,
            v: axis.cross(&u),
            r_in: c.inner_radius,
            r_out: c.outer_radius,
            half: 0.5 * c.length,
        }
    }

    /// The bounding spheres meet.
    fn may_meet(&self, b: &Solid) -> bool {
        let reach = |s: &Solid| s.r_out.hypot(s.half);
        (self.center - b.center).norm() < reach(self) + reach(b)
    }

    /// Some point lies strictly inside both windings (module docs).
    fn overlaps(&self, b: &Solid) -> bool {
        let both = |p: &Vector3<f64>| self.margin(p).min(b.margin(p));
        // Only samples within `b`'s bounding sphere, widened by two of
        // `a`'s cells (the search moves from the samples), can lead into `b`.
        let cell = ((self.r_out - self.r_in) / RADII as f64)
            .max(2.0 * self.half / LENGTHS as f64)
            .max(2.0 * std::f64::consts::PI * self.r_out / ANGLES as f64);
        let reach2 = (b.r_out.hypot(b.half) + 2.0 * cell).powi(2);
        let mut samples: Vec<(f64, Vector3<f64>)> = self
            .grid()
            .into_iter()
            .filter(|p| (p - b.center).norm_squared() <= reach2)
            .map(|p| (both(&p), p))
            .collect();
        let best = 8.min(samples.len());
        if best == 0 {
            return false;
        }
        samples.select_nth_unstable_by(best - 1, |x, y| y.0.total_cmp(&x.0));
        let size = (self.r_out - self.r_in)
            .max(2.0 * self.half)
            .max(self.r_out);
        let step = (self.r_out - self.r_in).min(2.0 * self.half) / RADII as f64;
        samples[..best]
            .iter()
            .any(|&(value, p)| value > 0.0 || climb(&both, p, step, 1e-6 * size) > 0.0)
    }

    /// Cell midpoints of the winding.
    fn grid(&self) -> Vec<Vector3<f64>> {
        let cell = |k: usize, n: usize| (k as f64 + 0.5) / n as f64;
        let ring: Vec<Vector3<f64>> = (0..ANGLES)
            .map(|j| {
                let (s, c) = (2.0 * std::f64::consts::PI * cell(j, ANGLES)).sin_cos();
                self.u * c + self.v * s
            })
            .collect();
        let mut out = Vec::with_capacity(RADII * ANGLES * LENGTHS);
        for i in 0..RADII {
            let r = self.r_in + (self.r_out - self.r_in) * cell(i, RADII);
            for k in 0..LENGTHS {
                let at = self.center + self.axis * (2.0 * self.half * (cell(k, LENGTHS) - 0.5));
                out.extend(ring.iter().map(|e| at + e * r));
            }
        }
        out
    }

    /// How far inside the winding `p` lies (negative outside).
    fn margin(&self, p: &Vector3<f64>) -> f64 {
        let (z, radial) = super::current_loop::split(&(p - self.center), &self.axis);
        let rho = radial.norm();
        (rho - self.r_in)
            .min(self.r_out - rho)
            .min(self.half - z.abs())
    }
}

/// Pattern search for the maximum of `f` from `p`: try the 26 steps to
/// the neighbours of a cube (the margins' minimum has diagonal ridges),
/// move to the best improvement, halve the step when none
/// improves, stop below `min_step` or once inside both. Returns the value
/// reached.
fn climb(
    f: &dyn Fn(&Vector3<f64>) -> f64,
    mut p: Vector3<f64>,
    mut step: f64,
    min_step: f64,
) -> f64 {
    let mut value = f(&p);
    for _ in 0..100 {
        if step <= min_step || value > 0.0 {
            break;
        }
        let best = (0..27)
            .filter(|&k| k != 13)
            .map(|k| {
                let e = Vector3::new(
                    (k % 3) as f64 - 1.0,
                    ((k / 3) % 3) as f64 - 1.0,
                    (k / 9) as f64 - 1.0,
                );
                let q = p + e * step;
                (f(&q), q)
            })
            .max_by(|x, y| x.0.total_cmp(&y.0))
            .expect("26 candidates");
        if best.0 > value {
            (value, p) = best;
        } else {
            step *= 0.5;
        }
    }
    value
}
