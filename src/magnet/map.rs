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
    let field = mirrored_field(&system, plane, n, &points)?;
    Ok(FieldMap {
        plane,
        u: grid.clone(),
        v: grid,
        field,
        windings,
    })
}

/// How a coil's terms repeat over an `n x n` grid of `plane`: the grid is
/// symmetric about zero on both axes, so a coil whose axis lies in the
/// plane along one picture axis, through zero on the other, sees the point
/// `(u, -v)` (or `(-u, v)`) at the same distance from its axis and the same
/// place along it as `(u, v)`: each coil's axial symmetry.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mirror {
    /// No symmetry the grid shares.
    None,
    /// Axis along u through v = 0: row `j` repeats row `n - 1 - j`.
    Rows,
    /// Axis along v through u = 0: column `i` repeats column `n - 1 - i`.
    Columns,
}

/// The mirror of a coil at `center` with unit `axis` over `plane`.
fn mirror_of(plane: Plane, center: &Vector3<f64>, axis: &Vector3<f64>) -> Mirror {
    let (iu, iv) = plane.axes();
    let normal = 3 - iu - iv;
    if center[normal] != 0.0 || axis[normal] != 0.0 {
        Mirror::None
    } else if center[iv] == 0.0 && axis[iv] == 0.0 {
        Mirror::Rows
    } else if center[iu] == 0.0 && axis[iu] == 0.0 {
        Mirror::Columns
    } else {
        Mirror::None
    }
}

/// The point of the grid whose terms point `k` (`i + n j`) reuses for a
/// coil of `mirror`: itself, or its mirror image in the half computed.
fn source(mirror: Mirror, n: usize, k: usize) -> usize {
    let (i, j) = (k % n, k / n);
    match mirror {
        Mirror::Rows if j > (n - 1) / 2 => i + n * (n - 1 - j),
        Mirror::Columns if i > (n - 1) / 2 => (n - 1 - i) + n * j,
        _ => k,
    }
}

/// The field at each open point of the grid (`None` in a winding): each
/// coil's terms computed on the half of the grid its mirror leaves, and
/// reused at the mirror images. The grid's coordinates are symmetric to
/// rounding, so a reused value differs from the point's own by rounding of
/// the distances (within 1e-12 of [`CoilSystem::field`]); a coil without a
/// mirror, and every point of the computed half, is exactly that.
fn mirrored_field(
    system: &CoilSystem,
    plane: Plane,
    n: usize,
    points: &[Option<Vector3<f64>>],
) -> Result<Vec<Option<Vector3<f64>>>> {
    let mirrors: Vec<Mirror> = system
        .axes()
        .map(|(c, a)| mirror_of(plane, &c, &a))
        .collect();
    let terms: Vec<Vec<Option<_>>> = mirrors
        .iter()
        .enumerate()
        .map(|(c, &m)| {
            (0..points.len())
                .into_par_iter()
                .map(|k| match (points[k], source(m, n, k) == k) {
                    (Some(p), true) => system.coil_terms(c, &p).map(Some),
                    _ => Ok(None),
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<_>>()?;
    // A point whose mirror image is in a winding (to rounding) has its own.
    let at = |c: usize, k: usize, p: &Vector3<f64>| match terms[c][source(mirrors[c], n, k)] {
        Some(t) => Ok(t),
        None => system.coil_terms(c, p),
    };
    (0..points.len())
        .into_par_iter()
        .map(|k| {
            points[k]
                .map(|p| system.field_from(&p, |c, _| at(c, k, &p)))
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

    /// The map's field is the field at each of its points: bit for bit
    /// where no mirror is used (a tilted coil's own terms, the computed
    /// half), and within 1e-12 of it where a coil's terms are its mirror
    /// image's; the xy plane of the driver mirrors every coil.
    #[test]
    fn the_mirrored_map_is_the_field_at_its_points() {
        for (tilted, plane, n) in [
            (false, Plane::Xy, 12),
            (false, Plane::Xy, 13),
            (false, Plane::Xz, 9),
            (true, Plane::Xy, 10),
        ] {
            let coils = small_coils(tilted);
            let system = CoilSystem::new(&coils, 1.0).unwrap();
            let map = field_map(&coils, 1.0, Winding::Turns, plane, 0.05, n).unwrap();
            let mirrors: Vec<Mirror> = system
                .axes()
                .map(|(c, a)| mirror_of(plane, &c, &a))
                .collect();
            assert_eq!(
                mirrors.iter().filter(|m| **m == Mirror::None).count(),
                usize::from(tilted) + usize::from(plane == Plane::Xz) * 2
            );
            let mut open = 0;
            for (k, b) in map.field.iter().enumerate() {
                let Some(b) = b else { continue };
                open += 1;
                let p = plane.point(map.u[k % n], map.v[k / n]);
                let want = system.field(&p).unwrap();
                let own = (0..coils.len()).all(|c| source(mirrors[c], n, k) == k);
                if own {
                    assert_eq!(*b, want, "{plane:?} n {n}: point {k}");
                } else {
                    assert!(
                        (b - want).norm() <= 1e-12 * want.norm(),
                        "{plane:?} n {n}: point {k}"
                    );
                }
            }
            assert!(open > n * n / 2, "{plane:?}: {open} open points");
        }
    }

    #[test]
    fn a_coil_is_mirrored_only_along_its_own_axis_line() {
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let at = |v: [f64; 3]| Vector3::from(v);
        assert_eq!(
            mirror_of(Plane::Xy, &at([0.06, 0.0, 0.0]), &x),
            Mirror::Rows
        );
        assert_eq!(
            mirror_of(Plane::Xy, &at([0.0, -0.06, 0.0]), &y),
            Mirror::Columns
        );
        assert_eq!(
            mirror_of(Plane::Xy, &at([0.06, 0.01, 0.0]), &x),
            Mirror::None
        );
        assert_eq!(
            mirror_of(Plane::Xy, &at([0.0, 0.0, 0.06]), &z),
            Mirror::None
        );
        assert_eq!(
            mirror_of(Plane::Xz, &at([0.0, 0.06, 0.0]), &y),
            Mirror::None
        );
        assert_eq!(source(Mirror::Rows, 4, 4 * 3 + 1), 1);
        assert_eq!(source(Mirror::Columns, 5, 5 + 4), 5);
        assert_eq!(source(Mirror::Rows, 5, 2 * 5 + 3), 2 * 5 + 3);
    }
}
