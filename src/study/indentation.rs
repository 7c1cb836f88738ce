//! Nanoindentation as a study: a set of curves analysed by Oliver-Pharr
//! ([`crate::data::indent`], paper Eqs. 4-5), their mean modulus, the results
//! table and the robot file that carries the modulus.

use crate::data::indent::{IndentParams, IndentResult, analyse};
use crate::error::Result;
use crate::fs::Outputs;
use crate::plot::{PictureFormat, PictureSize};
use crate::robot::Robot;
use std::path::{Path, PathBuf};

/// Largest number of rows read from a curve file.
pub const MAX_CURVE_ROWS: usize = 10_000_000;

/// A curve file: CSV with columns `depth_nm,load_un` (others ignored), as
/// depths (m) and loads (N).
pub fn read_curve(path: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let rows = crate::fs::table::read_columns(path, ["depth_nm", "load_un"], MAX_CURVE_ROWS)?;
    let h = rows.iter().map(|r| r[0] / 1e9).collect();
    let p = rows.iter().map(|r| r[1] / 1e6).collect();
    Ok((h, p))
}

/// The mean and sample sd (`n - 1`; 0 for one curve) of the moduli (Pa).
pub fn modulus_mean_sd(results: &[IndentResult]) -> (f64, f64) {
    let n = results.len() as f64;
    let mean = results.iter().map(|r| r.youngs_modulus).sum::<f64>() / n;
    let sd = if results.len() > 1 {
        let ss: f64 = results
            .iter()
            .map(|r| (r.youngs_modulus - mean).powi(2))
            .sum();
        (ss / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (mean, sd)
}

/// Writes the results as CSV, one row per curve (`names` in the first
/// column, with `,`, `"` and newlines replaced by `_`).
pub fn write_results_csv(path: &Path, names: &[String], results: &[IndentResult]) -> Result<()> {
    crate::fs::write_text(path, &results_csv(names, results))
}

/// The text of [`write_results_csv`].
pub fn results_csv(names: &[String], results: &[IndentResult]) -> String {
    let mut text = String::from(
        "file,stiffness_n_m,contact_depth_nm,contact_area_um2,reduced_modulus_pa,youngs_modulus_pa,hardness_pa,fit_exponent,fit_rms_relative\n",
    );
    for (name, r) in names.iter().zip(results) {
        text.push_str(&name.replace([',', '\n', '"'], "_"));
        for v in [
            r.stiffness,
            r.contact_depth * 1e9,
            r.contact_area * 1e12,
            r.reduced_modulus,
            r.youngs_modulus,
            r.hardness,
            r.fit.2,
            r.fit_rms,
        ] {
            text.push(',');
            text.push_str(ryu::Buffer::new().format_finite(v));
        }
        text.push('\n');
    }
    text
}

/// The numeric columns of [`results_csv`] (every column but `file`), in
/// its order and units, for a face that returns arrays.
pub fn results_columns(results: &[IndentResult]) -> crate::fs::table::Columns {
    let column = |name: &str, f: fn(&IndentResult) -> f64| {
        (name.to_string(), results.iter().map(f).collect())
    };
    vec![
        column("stiffness_n_m", |r| r.stiffness),
        column("contact_depth_nm", |r| r.contact_depth * 1e9),
        column("contact_area_um2", |r| r.contact_area * 1e12),
        column("reduced_modulus_pa", |r| r.reduced_modulus),
        column("youngs_modulus_pa", |r| r.youngs_modulus),
        column("hardness_pa", |r| r.hardness),
        column("fit_exponent", |r| r.fit.2),
        column("fit_rms_relative", |r| r.fit_rms),
    ]
}

/// `robot` with the mean modulus of `results` as its tails' modulus, and a
/// provenance that says where it comes from; validated.
pub fn robot_with_modulus(
    mut robot: Robot,
    names: &[String],
    results: &[IndentResult],
) -> Result<Robot> {
    let (mean, sd) = modulus_mean_sd(results);
    robot.tails.youngs_modulus_pa = mean;
    robot.provenance = format!(
        "tails.youngs_modulus_pa from Oliver-Pharr nanoindentation: {:.4} +- {:.4} GPa (n = {}) over {}",
        mean / 1e9,
        sd / 1e9,
        results.len(),
        names.join(", ")
    );
    robot.validate()?;
    Ok(robot)
}

/// The results as a readable table, one row per curve.
pub fn results_table(names: &[String], results: &[IndentResult]) -> String {
    let mut out = format!(
        "{:<28} {:>12} {:>10} {:>12} {:>10} {:>10} {:>10} {:>9} {:>9}\n",
        "curve",
        "S (N/m)",
        "h_c (nm)",
        "A (um^2)",
        "E_r (GPa)",
        "E (GPa)",
        "H (MPa)",
        "m",
        "fit rms"
    );
    for (name, res) in names.iter().zip(results) {
        out += &format!(
            "{:<28} {:>12.5e} {:>10.2} {:>12.4} {:>10.4} {:>10.4} {:>10.3} {:>9.4} {:>9.2e}\n",
            name,
            res.stiffness,
            res.contact_depth * 1e9,
            res.contact_area * 1e12,
            res.reduced_modulus / 1e9,
            res.youngs_modulus / 1e9,
            res.hardness / 1e6,
            res.fit.2,
            res.fit_rms
        );
    }
    out
}

/// One curve read and analysed.
#[derive(Debug, Clone)]
pub struct AnalysedCurve {
    /// The curve file, as given.
    pub path: PathBuf,
    /// Depths (m).
    pub depth_m: Vec<f64>,
    /// Loads (N).
    pub load_n: Vec<f64>,
    /// The Oliver-Pharr analysis.
    pub result: IndentResult,
}

/// A set of curves analysed: what `twotail indent` computes.
#[derive(Debug, Clone)]
pub struct IndentationSet {
    /// The curves, in the order given.
    pub curves: Vec<AnalysedCurve>,
}

/// Where the files of an [`IndentationSet`] go; each `None` is not written.
#[derive(Debug, Clone, Default)]
pub struct IndentFiles {
    /// The results table (CSV), the main output.
    pub table: Option<PathBuf>,
    /// The robot file with the mean modulus, and the robot it starts from.
    pub robot: Option<(PathBuf, Robot)>,
    /// The folder of the pictures, one per curve ([`picture_names`]),
    /// their format and size.
    pub pictures: Option<(PathBuf, PictureFormat, PictureSize)>,
}

impl IndentFiles {
    /// Fails unless every file can be written and none replaces one of the
    /// `curves`, of `inputs` or another (names `out`, `robot_out`, `plot`;
    /// the pictures' folder is one or can be made).
    pub fn check(&self, curves: &[PathBuf], inputs: crate::fs::Files) -> Result<()> {
        let mut files = inputs;
        for c in curves {
            files = files.input("curve", Some(c));
        }
        let files = files
            .output("out", self.table.as_deref())
            .output("robot_out", self.robot.as_ref().map(|(p, _)| p.as_path()));
        match &self.pictures {
            Some((dir, format, size)) => {
                size.validate()?;
                files.check_in_folder("plot", dir, &picture_names(curves, *format))
            }
            None => files.check(),
        }
    }
}

/// The picture of each curve of `paths`: the file name without its
/// extension, with `format`'s (`curve` for a path without a name).
pub fn picture_names(paths: &[PathBuf], format: PictureFormat) -> Vec<String> {
    paths
        .iter()
        .map(|c| {
            let stem = c
                .file_stem()
                .map_or("curve".into(), |s| s.to_string_lossy());
            format!("{stem}.{}", format.ext())
        })
        .collect()
}

/// Reads and analyses every curve of `paths` with `params` (Oliver-Pharr,
/// paper Eqs. 4-5).
///
/// # Errors
/// The first curve that cannot be read or analysed, named.
pub fn analyse_curves(paths: &[PathBuf], params: &IndentParams) -> Result<IndentationSet> {
    params.validate()?;
    let curves = paths
        .iter()
        .map(|path| {
            let (depth_m, load_n) = read_curve(path)?;
            let result = analyse(&path.display().to_string(), &depth_m, &load_n, params)?;
            Ok(AnalysedCurve {
                path: path.clone(),
                depth_m,
                load_n,
                result,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(IndentationSet { curves })
}

impl IndentationSet {
    /// The curves' names: their paths as given.
    pub fn names(&self) -> Vec<String> {
        self.curves
            .iter()
            .map(|c| c.path.display().to_string())
            .collect()
    }

    /// The analyses, one per curve.
    pub fn results(&self) -> Vec<IndentResult> {
        self.curves.iter().map(|c| c.result).collect()
    }

    /// What is worth a note: the curves with negative loads.
    pub fn notes(&self) -> Vec<String> {
        self.curves
            .iter()
            .filter(|c| c.result.negative_loads > 0)
            .map(|c| {
                format!(
                    "{}: {} negative loads (noise near contact, adhesion at pull-off), below the unloading fit window, which they do not enter",
                    c.path.display(),
                    c.result.negative_loads
                )
            })
            .collect()
    }

    /// The results table and the mean modulus, as printed lines.
    pub fn summary(&self) -> String {
        let results = self.results();
        let (mean, sd) = modulus_mean_sd(&results);
        format!(
            "{}E = {:.4} +- {:.4} GPa (mean +- sd, n = {})\n",
            results_table(&self.names(), &results),
            mean / 1e9,
            sd / 1e9,
            results.len()
        )
    }

    /// The files of `files`, in memory: the table, the robot with the
    /// mean modulus ([`robot_with_modulus`]) and one picture per curve
    /// (with the `plot` feature).
    pub fn outputs(&self, files: &IndentFiles) -> Result<Outputs> {
        let (names, results) = (self.names(), self.results());
        let mut out = Outputs::new();
        if let Some(path) = &files.table {
            let bytes = results_csv(&names, &results).into_bytes();
            out.add_table(path, bytes, results_columns(&results));
        }
        if let Some((path, robot)) = &files.robot {
            let robot = robot_with_modulus(robot.clone(), &names, &results)?;
            out.add(path, robot.to_json().into_bytes());
        }
        #[cfg(feature = "plot")]
        if let Some((dir, format, size)) = &files.pictures {
            let paths: Vec<PathBuf> = self.curves.iter().map(|c| c.path.clone()).collect();
            for (c, file) in self.curves.iter().zip(picture_names(&paths, *format)) {
                let title = format!(
                    "{}: E = {:.4} GPa",
                    c.path.display(),
                    c.result.youngs_modulus / 1e9
                );
                let path = dir.join(file);
                let bytes = crate::plot::render(&path, *size, |f| {
                    crate::plot::indentation_curve(f, &c.depth_m, &c.load_n, &c.result, &title)
                })?;
                out.add(path, bytes);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_columns_are_the_csv_numbers() {
        let r = IndentResult {
            max_load: 1e-6,
            max_depth: 2e-7,
            fit: (1.0, 1e-7, 1.4),
            fit_rms: 1e-3,
            fit_points: 10,
            stiffness: 12.5,
            contact_depth: 1.5e-7,
            contact_area: 3e-12,
            reduced_modulus: 6e8,
            youngs_modulus: 5.8e8,
            hardness: 3e5,
            negative_loads: 0,
        };
        let text = results_csv(&["a.csv".into()], std::slice::from_ref(&r));
        let columns = results_columns(&[r]);
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').skip(1).collect();
        let row: Vec<f64> = (lines.next().unwrap().split(',').skip(1))
            .map(|v| v.parse().unwrap())
            .collect();
        let names: Vec<&str> = columns.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(names, header);
        let values: Vec<f64> = columns.iter().map(|c| c.1[0]).collect();
        assert_eq!(values, row);
    }
}
