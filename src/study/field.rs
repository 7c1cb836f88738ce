//! The four-coil electromagnet as a face asks for it: the field at points
//! (`twotail field`, Python's `field`) and its pictures over a plane and
//! over one period (`twotail field-map`), each a request whose defaults
//! and checks are here once, and a result with its files in memory.

use crate::error::Result;
use crate::fs::Outputs;
use crate::fs::files::Files;
use crate::magnet::FieldSample;
use crate::magnet::file::CoilsFile;
use crate::magnet::instant::{CoilSource, pack_tolerance};
use crate::magnet::map::Plane;
use crate::plot::PictureSize;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// The field and its gradient at points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FieldRequest {
    /// The coils.
    pub source: CoilSource,
    /// The points (m), in the coils' lab frame.
    pub points: Vec<Vector3<f64>>,
    /// Relative accuracy of the winding pack's quadrature (pack only).
    /// Default [`crate::magnet::pack::DEFAULT_TOLERANCE`].
    pub tolerance: Option<f64>,
}

/// The field at points: the coils and a sample at every point.
#[derive(Debug, Clone)]
pub struct FieldAtPoints {
    /// The coils, as read or laid out.
    pub coils: CoilsFile,
    /// The points (m).
    pub points: Vec<Vector3<f64>>,
    /// The field (T) and its gradient (T/m) at each point.
    pub samples: Vec<FieldSample>,
}

impl FieldRequest {
    /// The field at every point, in parallel.
    ///
    /// # Errors
    /// A bad source ([`CoilSource::file`]), a tolerance without the pack
    /// ([`pack_tolerance`]), bad coils, or a point in a winding pack.
    pub fn compute(&self) -> Result<FieldAtPoints> {
        let coils = self.source.file()?;
        let tolerance = pack_tolerance(&coils, self.tolerance)?;
        let system = coils.system_with(tolerance)?;
        let samples = system.samples(&self.points)?;
        Ok(FieldAtPoints {
            coils,
            points: self.points.clone(),
            samples,
        })
    }
}

impl FieldAtPoints {
    /// The field CSV at `out` ([`crate::magnet::points::FIELD_COLUMNS`]).
    pub fn outputs(&self, out: &Path) -> Result<Outputs> {
        let mut files = Outputs::new();
        let csv = crate::magnet::points::field_csv(out, &self.points, &self.samples)?;
        files.add(out, csv);
        Ok(files)
    }

    /// The line the command line prints after writing `out`.
    pub fn report(&self, out: &Path) -> String {
        format!(
            "wrote {} ({} points, {} coils, winding {})\n",
            out.display(),
            self.points.len(),
            self.coils.coils.len(),
            self.coils.winding.name()
        )
    }

    /// The field in mT, `[bx, by, bz]` point after point, and the gradient
    /// in T/m, `dB_i/dx_j` row by row point after point: the CSV's numbers
    /// as flat arrays.
    pub fn flat(&self) -> (Vec<f64>, Vec<f64>) {
        let field = self
            .samples
            .iter()
            .flat_map(|s| [s.field.x * 1e3, s.field.y * 1e3, s.field.z * 1e3])
            .collect();
        let gradient = self
            .samples
            .iter()
            .flat_map(|s| {
                let g = s.gradient;
                (0..9).map(move |k| g[(k / 3, k % 3)])
            })
            .collect();
        (field, gradient)
    }
}

/// Pictures of the coil field: |B| and its direction over a square of a
/// plane through the centre and, for a layout, the field at the centre
/// over one period of its signal.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldMapRequest {
    /// The coils.
    pub source: CoilSource,
    /// The plane. Default xy.
    pub plane: Plane,
    /// Half-width of the mapped square (mm), in (0, 1e4]. Default 100.
    pub extent_mm: f64,
    /// Grid points along each side, in [2, 2000]. Default 101.
    pub resolution: usize,
}

impl Default for FieldMapRequest {
    fn default() -> Self {
        FieldMapRequest {
            source: CoilSource::default(),
            plane: Plane::Xy,
            extent_mm: 100.0,
            resolution: 101,
        }
    }
}

/// The pictures of a field map a face asks for, and the map's data beside
/// its picture ([`FieldMapFiles::data`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FieldMapFiles {
    /// The map, SVG or PNG.
    pub map: PathBuf,
    /// The field at the centre over one period (a layout only).
    pub period: Option<PathBuf>,
    /// Their size.
    pub size: PictureSize,
}

impl FieldMapFiles {
    /// The map's data, beside its picture: the picture's path with `.csv`
    /// (`field-map.svg` -> `field-map.csv`), columns
    /// [`crate::magnet::map::MAP_COLUMNS`].
    pub fn data(&self) -> PathBuf {
        self.map.with_extension("csv")
    }

    /// Fails unless both pictures and the data can be written and none
    /// replaces one of `inputs` or another (names `out`, `period_plot`).
    pub fn check(&self, inputs: Files) -> Result<()> {
        crate::fs::check_picture("out", &self.map)?;
        if let Some(p) = &self.period {
            crate::fs::check_picture("period_plot", p)?;
        }
        self.size.validate()?;
        let data = self.data();
        let files = inputs
            .output("out", Some(&data))
            .output("out", Some(&self.map));
        files.output("period_plot", self.period.as_deref()).check()
    }
}

impl FieldMapRequest {
    /// The pictures of `files`, in memory, the lines the command line
    /// prints, and the coils' warnings ([`CoilsFile::warnings`]).
    ///
    /// # Errors
    /// A period picture of a coils file (`period_plot`: it follows the
    /// layout's signal), a bad source or grid, bad coils, or coils that
    /// carry no current (`coils`).
    #[cfg(feature = "plot")]
    pub fn outputs(&self, files: &FieldMapFiles) -> Result<(Outputs, String, Vec<String>)> {
        if files.period.is_some() && self.source.coils.is_some() {
            let why = "the period plot follows the layout's signal: leave out the coils file";
            return Err(crate::Error::input("period_plot", why));
        }
        let (map, coils) = self.map()?;
        if !map.field.iter().flatten().any(|b| b.norm() > 0.0) {
            let why = "every coil carries 0 A: the field is zero everywhere, with no colour scale to draw";
            return Err(crate::Error::input("coils", why));
        }
        let mut outputs = Outputs::new();
        let bytes = crate::plot::render(&files.map, files.size, |f| {
            crate::plot::field_map(f, &map, &self.title())
        })?;
        outputs.add(&files.map, bytes);
        let data = files.data();
        let columns = crate::magnet::map::MAP_COLUMNS.map(String::from);
        let table =
            crate::fs::table::table_bytes(&data.display().to_string(), &columns, &map.rows())?;
        outputs.add(&data, table);
        let (m, d) = (files.map.display(), data.display());
        let mut report = format!("wrote {m} and its data {d}\n");
        if let Some(p) = &files.period {
            outputs.add(p, self.period_picture(p, &coils, files.size)?);
            report += &format!("wrote {}\n", p.display());
        }
        Ok((outputs, report, coils.warnings()))
    }

    /// The field over the plane, as the pictures draw it, and the coils
    /// file of the source (its warnings: [`CoilsFile::warnings`]).
    ///
    /// # Errors
    /// A bad source, grid or coils.
    pub fn map(&self) -> Result<(crate::magnet::map::FieldMap, CoilsFile)> {
        let coils = self.source.file()?;
        let map = crate::magnet::map::field_map(
            &coils.coils(),
            coils.core_gain,
            coils.winding,
            self.plane,
            self.extent_mm / 1e3,
            self.resolution,
        )?;
        Ok((map, coils))
    }

    /// The map's title: the plane and the coils file, or the layout's drive.
    #[cfg(feature = "plot")]
    fn title(&self) -> String {
        let (u, v) = self.plane.names();
        let drive = self.source.drive();
        match &self.source.coils {
            Some(p) => format!("|B| over the {u}{v} plane, {}", p.display()),
            None => format!(
                "|B| over the {u}{v} plane, four-coil driver, I_max = {} A, t = {} s (phi = {:.3} rad)",
                drive.imax_a,
                drive.time_s,
                drive.signal().angle(drive.time_s)
            ),
        }
    }

    /// The field at the centre over one period of the layout's signal, 64
    /// instants, as a picture at `path`.
    #[cfg(feature = "plot")]
    fn period_picture(&self, path: &Path, coils: &CoilsFile, size: PictureSize) -> Result<Vec<u8>> {
        let drive = self.source.drive();
        let driver = crate::magnet::FourCoilDriver::new(self.source.layout().geometry())?
            .with_winding(coils.winding, crate::magnet::pack::DEFAULT_TOLERANCE)?;
        let (times, fields, commanded) =
            driver.centre_over_period(&drive.signal(), drive.imax_a, 64)?;
        crate::plot::render(path, size, |f| {
            crate::plot::field_period(f, &times, &fields, &commanded)
        })
    }
}
