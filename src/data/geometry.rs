//! How a group's tail lengths follow its length ratio.
//!
//! The paper states absolute tail lengths only for its Figure 2a model
//! (short tail 215 um) and for the Figure 5 robot (242 and 360 um); for the
//! groups of Figure 6 only the ratios are known. A [`Geometry`] is a
//! hypothesis for the missing lengths, relative to a *reference* robot (the
//! robot file): the short tail, the long tail or the total tail length is
//! the reference's, and the ratio sets the other tail. With
//! [`Geometry::Explicit`] every data row states its own lengths.

use crate::error::{Error, Result};
use crate::robot::Robot;

/// A hypothesis for the tail lengths of a robot of a given ratio.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Geometry {
    /// `l_A` is the reference's short tail; `l_B = ratio l_A` (the paper's
    /// Figure 2a: "increase the length of one tail and keep the other fixed").
    FixedShort,
    /// `l_B` is the reference's long tail; `l_A = l_B / ratio`.
    FixedLong,
    /// `l_A + l_B` is the reference's; `l_A = total / (1 + ratio)`.
    FixedTotal,
    /// Each data row gives `short_length_um` or `long_length_um` (both
    /// must agree with its ratio). Under the other hypotheses too, a row
    /// that gives its lengths keeps them.
    Explicit,
}

/// Refuses a comma-separated list with an empty item (`radius_um,`,
/// `a,,b`), as a grid refuses one; a list empty as a whole is the caller's
/// to refuse with what it expects.
pub(crate) fn no_empty_item(flag: &str, text: &str) -> Result<()> {
    if text.trim().is_empty() || !text.split(',').any(|s| s.trim().is_empty()) {
        return Ok(());
    }
    Err(Error::InvalidInput {
        name: flag.into(),
        message: format!("'{text}' has an empty item: give the names separated by single commas"),
    })
}

impl Geometry {
    /// Every hypothesis, in a fixed order.
    pub const ALL: [Geometry; 4] = [
        Geometry::FixedShort,
        Geometry::FixedLong,
        Geometry::FixedTotal,
        Geometry::Explicit,
    ];

    /// The name on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Geometry::FixedShort => "fixed-short",
            Geometry::FixedLong => "fixed-long",
            Geometry::FixedTotal => "fixed-total",
            Geometry::Explicit => "explicit",
        }
    }

    /// Parses one name ([`Geometry::name`]).
    pub fn parse(flag: &str, text: &str) -> Result<Geometry> {
        Geometry::ALL
            .into_iter()
            .find(|g| g.name() == text.trim())
            .ok_or_else(|| Error::InvalidInput {
                name: flag.into(),
                message: format!(
                    "unknown geometry '{}': expected one of {}",
                    text.trim(),
                    Geometry::ALL.map(Geometry::name).join(", ")
                ),
            })
    }

    /// Parses a comma-separated list of names, refusing repeats.
    pub fn parse_list(flag: &str, text: &str) -> Result<Vec<Geometry>> {
        let mut out: Vec<Geometry> = Vec::new();
        no_empty_item(flag, text)?;
        for part in text.split(',').filter(|s| !s.trim().is_empty()) {
            let g = Geometry::parse(flag, part)?;
            if out.contains(&g) {
                return Err(Error::InvalidInput {
                    name: flag.into(),
                    message: format!("'{}' is listed twice", g.name()),
                });
            }
            out.push(g);
        }
        if out.is_empty() {
            return Err(Error::InvalidInput {
                name: flag.into(),
                message: "no geometry given".into(),
            });
        }
        Ok(out)
    }

    /// The reference robot with ratio `ratio` and the lengths of this
    /// hypothesis. `short_length_um` is the row's own short tail: a row
    /// that states its lengths keeps them under every hypothesis (the
    /// hypotheses are for the rows that do not), and
    /// [`Geometry::Explicit`] requires it. `what` names
    /// the data row in errors. The result is validated (the long tail must
    /// stay slender, every length positive).
    pub fn robot(
        self,
        reference: &Robot,
        ratio: f64,
        short_length_um: Option<f64>,
        what: &str,
    ) -> Result<Robot> {
        if !(ratio.is_finite() && ratio >= 1.0) {
            return Err(Error::invalid(
                format!("{what}: ratio"),
                ratio,
                "a finite value >= 1",
            ));
        }
        let t = &reference.tails;
        let short = match (self, short_length_um) {
            (_, Some(own)) => own,
            (Geometry::FixedShort, None) => t.short_length_um,
            (Geometry::FixedLong, None) => t.short_length_um * t.ratio / ratio,
            (Geometry::FixedTotal, None) => t.short_length_um * (1.0 + t.ratio) / (1.0 + ratio),
            (Geometry::Explicit, None) => {
                return Err(Error::InvalidInput {
                    name: what.into(),
                    message:
                        "geometry 'explicit' needs short_length_um or long_length_um on every row"
                            .into(),
                });
            }
        };
        let mut robot = reference.clone();
        robot.tails.ratio = ratio;
        robot.tails.short_length_um = short;
        robot.validate().map_err(|e| Error::InvalidInput {
            name: what.into(),
            message: format!("geometry {} at ratio {ratio}: {e}", self.name()),
        })?;
        Ok(robot)
    }
}

impl std::fmt::Display for Geometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl From<Geometry> for String {
    fn from(v: Geometry) -> String {
        v.name().to_string()
    }
}

impl TryFrom<String> for Geometry {
    type Error = Error;
    fn try_from(s: String) -> Result<Geometry> {
        Geometry::parse("geometry", &s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_hypothesis_keeps_its_length() {
        let mut reference = Robot::default();
        reference.tails.short_length_um = 242.0;
        reference.tails.ratio = 360.0 / 242.0;
        let at = |g: Geometry, r: f64| {
            let own = (g == Geometry::Explicit).then_some(200.0);
            g.robot(&reference, r, own, "row").unwrap()
        };
        let s = at(Geometry::FixedShort, 1.25);
        assert_eq!(s.tails.short_length_um, 242.0);
        let l = at(Geometry::FixedLong, 1.25);
        assert!((l.long_length_um() - 360.0).abs() < 1e-12);
        let t = at(Geometry::FixedTotal, 2.0);
        assert!((t.tails.short_length_um + t.long_length_um() - 602.0).abs() < 1e-12);
        assert_eq!(at(Geometry::Explicit, 1.5).tails.short_length_um, 200.0);
        // A row's own length wins over every hypothesis.
        let own = Geometry::FixedLong
            .robot(&reference, 2.0, Some(150.0), "row")
            .unwrap();
        assert_eq!(own.tails.short_length_um, 150.0);
        // At the reference's own ratio, every hypothesis is the reference.
        for g in [
            Geometry::FixedShort,
            Geometry::FixedLong,
            Geometry::FixedTotal,
        ] {
            let r = at(g, reference.tails.ratio);
            assert!((r.tails.short_length_um - 242.0).abs() < 1e-12, "{g}");
        }
    }

    #[test]
    fn bad_rows_are_named() {
        let reference = Robot::default();
        let e = Geometry::Explicit
            .robot(&reference, 1.5, None, "reversals.csv line 3")
            .unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        assert!(
            Geometry::FixedShort
                .robot(&reference, 0.5, None, "x")
                .is_err()
        );
        assert!(Geometry::parse_list("--geometry", "fixed-short,fixed-short").is_err());
        assert_eq!(
            Geometry::parse_list("--geometry", "fixed-long, fixed-total").unwrap(),
            vec![Geometry::FixedLong, Geometry::FixedTotal]
        );
    }
}
