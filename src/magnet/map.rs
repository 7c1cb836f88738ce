//! What users look at: the field over a plane of the workspace, and the
//! field at the centre over one period of the drive.

use super::coil::{Coil, CoilSystem, Winding};
use crate::error::{Error, Result};
use nalgebra::Vector3;
use rayon::prelude::*;

/// A coordinate plane through the origin.
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// z = 0; picture axes (x, y).
    Xy,
    /// y = 0; picture axes (x, z).
    Xz,
    /// x = 0; picture axes (y, z).
    Yz,
}

impl Plane {
    /// The lab indices of the picture's horizontal and vertical axes.
    pub fn axes(self) -> (usize, usize) {
        match self {
            Plane::Xy => (0, 1),
            Plane::Xz => (0, 2),
            Plane::Yz => (1, 2),
        }
    }

    /// Axis names, `("x", "y")` for the xy plane.
    pub fn names(self) -> (&'static str, &'static str) {
        let n = ["x", "y", "z"];
        let (u, v) = self.axes();
        (n[u], n[v])
    }

    /// The lab point at picture coordinates `(u, v)` (m).
    pub fn point(self, u: f64, v: f64) -> Vector3<f64> {
        let (iu, iv) = self.axes();
        let mut p = Vector3::zeros();
        p[iu] = u;
        p[iv] = v;
        p
    }
}

impl std::str::FromStr for Plane {
    type Err = Error;
    fn from_str(s: &str) -> Result<Plane> {
        match s {
            "xy" => Ok(Plane::Xy),
            "xz" => Ok(Plane::Xz),
            "yz" => Ok(Plane::Yz),
            _ => Err(Error::InvalidInput {
                name: "--plane".into(),
                message: format!("unknown plane '{s}': expected xy, xz or yz"),
            }),
        }
    }
}

/// A rectangle in picture coordinates (m): `(u_min, v_min, u_max, v_max)`.
pub type Rect = (f64, f64, f64, f64);

/// The field over a square of a plane.
#[derive(Debug, Clone)]
pub struct FieldMap {
    /// The plane.
    pub plane: Plane,
    /// Picture coordinates of the columns (m), increasing.
    pub u: Vec<f64>,
    /// Picture coordinates of the rows (m), increasing.
    pub v: Vec<f64>,
    /// The field (T) at `(u[i], v[j])`, index `j * u.len() + i`; `None`
    /// inside a winding, where the field of the discrete loops is not the
    /// field of the coil.
    pub field: Vec<Option<Vector3<f64>>>,
    /// Cross-sections of the windings cut by the plane, with coil names.
    pub windings: Vec<(String, Rect)>,
}

/// Columns of a field map's table, in order: the point (mm), the field
/// (mT) and its magnitude `|B|` (mT).
pub const MAP_COLUMNS: [&str; 7] = ["x_mm", "y_mm", "z_mm", "bx_mt", "by_mt", "bz_mt", "b_mt"];

impl FieldMap {
    /// The map as table rows with [`MAP_COLUMNS`], row `j * u.len() + i`
    /// at `(u[i], v[j])`: the point in mm, the field and `|B|` in mT, the
    /// field's cells empty inside a winding (where the map has none).
    pub fn rows(&self) -> Vec<Vec<Option<f64>>> {
        let n = self.u.len();
        self.field
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let p = self.plane.point(self.u[k % n], self.v[k / n]) * 1e3;
                let mut row: Vec<Option<f64>> = p.iter().map(|&x| Some(x)).collect();
                let b_mt = b.map(|b| b * 1e3);
                row.extend((0..3).map(|i| b_mt.map(|b| b[i])));
                row.push(b_mt.map(|b| b.norm()));
                row
            })
            .collect()
    }

    /// The picture coordinates of the columns and of the rows, in mm.
    pub fn axes_mm(&self) -> (Vec<f64>, Vec<f64>) {
        let mm = |x: &Vec<f64>| x.iter().map(|x| x * 1e3).collect();
        (mm(&self.u), mm(&self.v))
    }

    /// The field in mT, point by point in the order of [`FieldMap::field`]
    /// (`v` slowest), three components each; NaN inside a winding. A face
    /// reshapes it to `(v.len(), u.len(), 3)`.
    pub fn field_mt(&self) -> Vec<f64> {
        let nan = Vector3::from_element(f64::NAN);
        let point = |b: &Option<Vector3<f64>>| b.map_or(nan, |b| b * 1e3);
        self.field.iter().flat_map(|b| point(b).data.0[0]).collect()
    }
}

/// The winding cross-sections of `coil` in `plane`, if its axis lies in the
/// plane (the others are not cut through their windings by a coordinate
/// plane through the origin in the paper's layout).
pub fn winding_sections(coil: &Coil, plane: Plane) -> Vec<Rect> {
    let (iu, iv) = plane.axes();
    let axis = coil.axis.normalize();
    let normal_index = 3 - iu - iv;
    if axis[normal_index].abs() > 1e-12 || coil.center[normal_index].abs() > 1e-12 {
        return Vec::new();
    }
    // Axis along u or along v (the paper's coils); skip oblique ones.
    let along_u = axis[iu].abs() > 1.0 - 1e-12;
    let along_v = axis[iv].abs() > 1.0 - 1e-12;
    if !(along_u || along_v) {
        return Vec::new();
    }
    let (cu, cv) = (coil.center[iu], coil.center[iv]);
    let h = coil.length / 2.0;
    let (ri, ro) = (coil.inner_radius, coil.outer_radius);
    if along_u {
        vec![
            (cu - h, cv + ri, cu + h, cv + ro),
            (cu - h, cv - ro, cu + h, cv - ri),
        ]
    } else {
        vec![
            (cu + ri, cv - h, cu + ro, cv + h),
            (cu - ro, cv - h, cu - ri, cv + h),
        ]
    }
}

/// The field of `coils` (with `core_gain`, in winding model `winding`)
/// over the square `[-half_width, half_width]^2` of `plane`, on an `n x n`
/// grid, in parallel. Points in a winding have no field: those cut by the
/// plane are drawn, and the winding pack has no field in any.
pub fn field_map(
    coils: &[Coil],
    core_gain: f64,
    winding: Winding,
    plane: Plane,
    half_width: f64,
    n: usize,
) -> Result<FieldMap> {
    crate::error::require_within("extent_mm", half_width * 1e3, 0.0, 1e4, "(0, 1e4]")?;
    crate::error::require_count("resolution", n, 2, 2000)?;
    let system =
        CoilSystem::new(coils, core_gain)?.with_winding(winding, super::pack::DEFAULT_TOLERANCE)?;
    let windings: Vec<(String, Rect)> = coils
        .iter()
        .flat_map(|c| {
            winding_sections(c, plane)
                .into_iter()
                .map(move |r| (c.name.clone(), r))
        })
        .collect();
    let grid: Vec<f64> = (0..n)
        .map(|i| -half_width + 2.0 * half_width * i as f64 / (n - 1) as f64)
        .collect();
    let inside = |u: f64, v: f64| {
        windings
            .iter()
            .any(|(_, r)| u >= r.0 && u <= r.2 && v >= r.1 && v <= r.3)
    };
    let open = |k: usize| {
        let (u, v) = (grid[k % n], grid[k / n]);
        let p = plane.point(u, v);
        let blocked = inside(u, v) || (winding == Winding::Pack && system.winding_at(&p).is_some());
        (!blocked).then_some(p)
    };
    let points: Vec<Option<Vector3<f64>>> = (0..n * n).into_par_iter().map(open).collect();
    let field = shared_field(&system, &points)?;
    Ok(FieldMap {
        plane,
        u: grid.clone(),
        v: grid,
        field,
        windings,
    })
}

/// The grid of [`shared_field`]'s keys (m): two places of coils of one
/// shape closer than this in both their distances from the axis and their
/// positions along it share their terms. At the 1e-3 to 1e-1 m of a
/// driver's field points the field moves by less than 1e-13 of itself
/// across it; the same place reached by rounding different coordinates
/// (a point and its mirror or rotation image) differs by a few 1e-18 m.
const SHARED_QUANTUM_M: f64 = 1e-16;

/// The key of the place `(rho, z)` in a coil of shape `class`, and
/// whether it is the reflection `(rho, -z)` of the key's place (`z < 0` in
/// a symmetric coil, whose terms there are the key's reflected).
fn key(class: usize, (rho, z): (f64, f64), symmetric: bool) -> ((usize, i64, i64), bool) {
    let q = |x: f64| (x / SHARED_QUANTUM_M).round() as i64;
    let reflected = symmetric && q(z) < 0;
    let z = if reflected { -z } else { z };
    ((class, q(rho), q(z)), reflected)
}

/// The field at each open point of the grid (`None` in a winding), each
/// coil's terms computed once per place in its frame and shape class
/// ([`CoilSystem::shape_classes`]), a place and its reflection along the
/// axis once for a coil symmetric about its centre
/// ([`CoilSystem::symmetric`]): on a grid symmetric about zero the coils of
/// a driver see the same places at the mirror and rotation images of a
/// point (each coil's axial symmetry, and the coils' own symmetry), so the
/// four coils of the default driver in the plane of their axes need about
/// an eighth of the terms (a half per coil before). The terms of a place are those of its first point,
/// in the order of coils then points, so the map does not depend on the
/// threads; the field at any point is within 1e-12 of
/// [`CoilSystem::field`] there, and that field bit for bit at each place's
/// first point.
fn shared_field(
    system: &CoilSystem,
    points: &[Option<Vector3<f64>>],
) -> Result<Vec<Option<Vector3<f64>>>> {
    use std::collections::HashMap;
    let classes = system.shape_classes();
    let mut first: HashMap<(usize, i64, i64), usize> = HashMap::new();
    // Each place computed: its coil, its point and whether that point is
    // the reflection of the key's place.
    let mut places: Vec<(usize, Vector3<f64>, bool)> = Vec::new();
    let mut slot: Vec<Vec<(usize, bool)>> =
        vec![vec![(usize::MAX, false); points.len()]; classes.len()];
    for (c, &class) in classes.iter().enumerate() {
        let symmetric = system.symmetric(c);
        for (k, p) in points.iter().enumerate() {
            let Some(p) = p else { continue };
            let (place, reflected) = key(class, system.coil_frame(c, p), symmetric);
            let at = *first.entry(place).or_insert_with(|| {
                places.push((c, *p, reflected));
                places.len() - 1
            });
            slot[c][k] = (at, reflected != places[at].2);
        }
    }
    let terms: Vec<_> = places
        .par_iter()
        .map(|(c, p, _)| system.coil_terms(*c, p))
        .collect::<Result<_>>()?;
    let term = |c: usize, k: usize| {
        let (at, flip) = slot[c][k];
        if flip {
            terms[at].reflected()
        } else {
            terms[at]
        }
    };
    (0..points.len())
        .into_par_iter()
        .map(|k| {
            points[k]
                .map(|p| system.field_from(&p, |c, _| Ok(term(c, k))))
                .transpose()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_in_mm_and_mt_keeps_its_order_and_marks_windings_nan() {
        let map = FieldMap {
            plane: Plane::Xy,
            u: vec![-0.001, 0.001],
            v: vec![0.0],
            field: vec![Some(Vector3::new(1e-3, 0.0, -2e-3)), None],
            windings: Vec::new(),
        };
        assert_eq!(map.axes_mm(), (vec![-1.0, 1.0], vec![0.0]));
        let b = map.field_mt();
        assert_eq!(&b[..3], &[1.0, 0.0, -2.0]);
        assert!(b[3..].iter().all(|x| x.is_nan()));
    }

    /// Small coils (few turns) of the driver's layout, and one tilted coil
    /// that no grid mirror serves.
    fn small_coils(tilted: bool) -> Vec<Coil> {
        use super::super::driver::{FourCoilDriver, Layout};
        let g = Layout::AirCoreCompact.geometry();
        let mut coils: Vec<Coil> = FourCoilDriver::coils_at(&g, [0.3, 0.8, -0.2, 0.5])
            .into_iter()
            .map(|c| Coil {
                layers: 3,
                turns_per_layer: 7,
                ..c
            })
            .collect();
        if tilted {
            coils[1].axis = Vector3::new(0.3, 1.0, 0.2);
        }
        coils
    }

    /// The map's field is the field at each of its points, within 1e-12
    /// (bit for bit where every coil's terms are the point's own), and the
    /// driver's four coils, of one shape, share their terms: in the xy
    /// plane of their axes, on a grid symmetric about zero, about an eighth
    /// of their places are computed (each coil's mirror, its reflection
    /// onto the opposite coil, and the driver's rotations); a tilted coil
    /// shares fewer.
    #[test]
    fn the_shared_map_is_the_field_at_its_points() {
        for (tilted, plane, n) in [
            (false, Plane::Xy, 12),
            (false, Plane::Xy, 13),
            (false, Plane::Xz, 9),
            (true, Plane::Xy, 10),
        ] {
            let coils = small_coils(tilted);
            let system = CoilSystem::new(&coils, 1.0).unwrap();
            let map = field_map(&coils, 1.0, Winding::Turns, plane, 0.05, n).unwrap();
            let mut open = 0;
            for (k, b) in map.field.iter().enumerate() {
                let Some(b) = b else { continue };
                open += 1;
                let p = plane.point(map.u[k % n], map.v[k / n]);
                let want = system.field(&p).unwrap();
                assert!(
                    (b - want).norm() <= 1e-12 * want.norm(),
                    "{plane:?} n {n}: point {k}"
                );
            }
            assert!(open > n * n / 2, "{plane:?}: {open} open points");
            let classes = system.shape_classes();
            assert_eq!(classes, [0; 4], "the driver's coils have one shape");
            let mut keys = std::collections::HashSet::new();
            for (c, &class) in classes.iter().enumerate() {
                for k in 0..n * n {
                    let p = plane.point(map.u[k % n], map.v[k / n]);
                    keys.insert(key(class, system.coil_frame(c, &p), true).0);
                }
            }
            let share = keys.len() as f64 / (4 * n * n) as f64;
            let most = match (tilted, plane) {
                (false, Plane::Xy) => 0.15,
                _ => 0.6,
            };
            assert!(share <= most, "{plane:?} n {n} tilted {tilted}: {share}");
        }
    }
}
