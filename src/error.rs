//! The crate's one error type.
//!
//! Every variant carries the numbers that explain the failure, so that a
//! message such as `tails.radius_um = -2 is out of range: expected a value in
//! [1e-3, 1e3]` can be shown to a user as it is.

use std::path::PathBuf;

/// Everything that can go wrong in `twotail`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its valid range. `name` is the field or flag
    /// as the user spells it (`tails.radius_um`, `--freq`), `value` is in
    /// the units of that name.
    #[error("{name} = {} is out of range: expected {expected}", readable(*.value))]
    InvalidParameter {
        /// Field or flag, as spelt in the file or on the command line.
        name: String,
        /// The offending value, in the units of `name`.
        value: f64,
        /// The valid range, in words.
        expected: String,
    },

    /// An input that is not a single number is malformed (a grid
    /// specification, a JSON document).
    #[error("{name}: {message}")]
    InvalidInput {
        /// Field, flag or file that is malformed.
        name: String,
        /// What is wrong and what the valid forms are.
        message: String,
    },

    /// A linear system of the model is singular or a balance check failed:
    /// the parameters are outside the range where the numerics are reliable.
    #[error("numerical failure in {what}: residual {residual:e} (tolerance {tolerance:e})")]
    Numerical {
        /// Which step failed.
        what: String,
        /// The residual or condition measure that exceeded the tolerance.
        residual: f64,
        /// The tolerance it was held to.
        tolerance: f64,
    },

    /// A root finder was handed an interval over which the function does not
    /// change sign, or did not converge in its iteration budget.
    #[error("root finding on [{lower}, {upper}] failed: {reason}")]
    RootFinding {
        /// Lower end of the bracket.
        lower: f64,
        /// Upper end of the bracket.
        upper: f64,
        /// Why it failed.
        reason: String,
    },

    /// A computed quantity is NaN or infinite: it must never reach an
    /// output file.
    #[error("non-finite {quantity} at {context}")]
    NonFinite {
        /// The quantity that is not finite.
        quantity: String,
        /// Where it was computed (ratio and frequency, say).
        context: String,
    },

    /// The computation was stopped on request ([`crate::cancel`]).
    #[error("interrupted")]
    Cancelled,

    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
}

/// `value` as a user reads it: Rust's shortest round-trip form (`2.5`,
/// `1000`), in exponent form below `1e-4` and where it would need more than
/// 17 characters (`1e-10`, `1e308` rather than 309 characters).
pub fn readable(value: f64) -> String {
    let plain = value.to_string();
    let tiny = value != 0.0 && value.abs() < 1e-4;
    if tiny || plain.trim_start_matches('-').len() > 17 {
        format!("{value:e}")
    } else {
        plain
    }
}

/// `Result` with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(name: impl Into<String>, value: f64, expected: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            value,
            expected: expected.into(),
        }
    }

    /// Shorthand for [`Error::InvalidInput`]: the input `name` (a field, a
    /// setting, a file) and what is wrong with it.
    pub fn input(name: impl Into<String>, message: impl Into<String>) -> Self {
        Error::InvalidInput {
            name: name.into(),
            message: message.into(),
        }
    }

    /// The setting or field an input error names (`tails.radius_um`,
    /// `ratio`), for a face that shows the message beside its control;
    /// `None` for other errors.
    pub fn setting(&self) -> Option<&str> {
        match self {
            Error::InvalidParameter { name, .. } | Error::InvalidInput { name, .. } => Some(name),
            _ => None,
        }
    }

    /// The same error naming `to` where it named `from` (a robot file's
    /// field set by a flag of the command, named as the user gave it).
    pub fn renamed(self, from: &str, to: &str) -> Self {
        match self {
            Error::InvalidParameter {
                name,
                value,
                expected,
            } if name == from => Error::InvalidParameter {
                name: to.into(),
                value,
                expected,
            },
            Error::InvalidInput { name, message } if name == from => Error::InvalidInput {
                name: to.into(),
                message,
            },
            other => other,
        }
    }

    /// True for errors caused by the user's input (the CLI exits with 2 on
    /// these), false for numerical failures.
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            Error::InvalidParameter { .. } | Error::InvalidInput { .. } | Error::Io { .. }
        )
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn require_positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, value, "a finite value > 0"))
    }
}

/// Checks that `value` is finite and inside `range`, written as the
/// interval from `lo` to `hi` with its brackets (`"[1e-12, 1e-2]"`, or
/// `"(0, 1e4]"` for an open lower end); the error quotes it.
pub(crate) fn require_within(name: &str, value: f64, lo: f64, hi: f64, range: &str) -> Result<()> {
    let above = if range.starts_with('(') {
        value > lo
    } else {
        value >= lo
    };
    if value.is_finite() && above && value <= hi {
        Ok(())
    } else {
        Err(Error::invalid(name, value, format!("a value in {range}")))
    }
}

/// Checks that the count `n` lies in `[lo, hi]`.
pub(crate) fn require_count(name: &str, n: usize, lo: usize, hi: usize) -> Result<()> {
    if (lo..=hi).contains(&n) {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            n as f64,
            format!("a whole number in [{lo}, {hi}]"),
        ))
    }
}
