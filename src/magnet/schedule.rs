//! Piecewise drive schedules: swim forward, switch frequency, swim back.
//!
//! A schedule is a list of `(duration, frequency, heading)` segments. The
//! field's direction is `phi(t) = Omega_z,i + swing cos(psi(t))` with a phase
//! `psi` that runs at `2 pi f_i` in segment `i` and is continuous across
//! switches, so a change of frequency does not jerk the field; a change of
//! heading turns the mean field at once. Read from CSV with the columns
//! `duration_s,frequency_hz,omega_z_rad`.

use super::source::{FieldSample, FieldSource};
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;
use std::path::Path;

/// One segment of a schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleSegment {
    /// Duration (s), > 0.
    pub duration: f64,
    /// Drive frequency (Hz), > 0.
    pub frequency: f64,
    /// Heading `Omega_z` (rad), the mean field direction from +y.
    pub heading: f64,
}

/// A piecewise drive.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSchedule {
    /// The segments, in order.
    pub segments: Vec<ScheduleSegment>,
    /// Start time and start phase of each segment.
    starts: Vec<(f64, f64)>,
}

/// Largest number of segments.
pub const MAX_SEGMENTS: usize = 100_000;
/// Largest number of drive periods of a simulation, a schedule's in all
/// (the bound of `simulate --periods`).
pub const MAX_PERIODS: usize = 100_000;

impl DriveSchedule {
    /// A schedule, checked: at least one segment, each with a frequency in
    /// the time-domain model's domain
    /// ([`crate::domain::TIME_DOMAIN_FREQUENCY_HZ`], as
    /// `simulate --freq`), a positive duration, at most [`MAX_PERIODS`]
    /// drive periods in all (as `simulate --periods`) and a finite heading.
    pub fn new(segments: Vec<ScheduleSegment>) -> Result<Self> {
        Self::checked(segments)
    }

    /// The schedule of rows `[duration_s, frequency_hz, omega_z_rad]`, as a
    /// schedule file's, checked as [`DriveSchedule::new`].
    pub fn from_rows(rows: &[[f64; 3]]) -> Result<Self> {
        let segments = rows
            .iter()
            .map(|&[duration, frequency, heading]| ScheduleSegment {
                duration,
                frequency,
                heading,
            });
        Self::checked(segments.collect())
    }

    fn checked(segments: Vec<ScheduleSegment>) -> Result<Self> {
        if segments.is_empty() || segments.len() > MAX_SEGMENTS {
            return Err(Error::invalid(
                "schedule segments",
                segments.len() as f64,
                format!("between 1 and {MAX_SEGMENTS}"),
            ));
        }
        let mut starts = Vec::with_capacity(segments.len());
        let (mut t, mut psi) = (0.0, 0.0);
        let mut periods = 0.0;
        for (i, s) in segments.iter().enumerate() {
            crate::domain::TIME_DOMAIN_FREQUENCY_HZ.check(
                &format!("schedule row {}: frequency_hz", i + 1),
                s.frequency,
            )?;
            check_duration(i, s, periods)?;
            periods += s.frequency * s.duration;
            let heading = format!("schedule row {}: omega_z_rad", i + 1);
            crate::domain::HEADING_RAD.check(&heading, s.heading)?;
            starts.push((t, psi));
            t += s.duration;
            psi += 2.0 * PI * s.frequency * s.duration;
        }
        Ok(DriveSchedule { segments, starts })
    }

    /// Reads a schedule CSV with the columns `duration_s,frequency_hz,omega_z_rad`.
    pub fn from_csv(path: &Path) -> Result<Self> {
        let rows = crate::fs::table::read_columns(
            path,
            ["duration_s", "frequency_hz", "omega_z_rad"],
            MAX_SEGMENTS,
        )?;
        let segments = rows
            .iter()
            .map(|r| ScheduleSegment {
                duration: r[0],
                frequency: r[1],
                heading: r[2],
            })
            .collect();
        DriveSchedule::new(segments).map_err(|e| Error::InvalidInput {
            name: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        let (t, _) = *self.starts.last().expect("a schedule has a segment");
        t + self
            .segments
            .last()
            .expect("a schedule has a segment")
            .duration
    }

    /// Start time (s) of segment `i`.
    pub fn start(&self, i: usize) -> f64 {
        self.starts[i].0
    }

    /// The segment in force at `t` (the last one after the end).
    pub fn segment_at(&self, t: f64) -> usize {
        self.starts
            .partition_point(|&(s, _)| s <= t)
            .saturating_sub(1)
    }

    /// The field direction `phi(t)` (rad from +y) for a swing `swing`.
    pub fn angle(&self, swing: f64, t: f64) -> f64 {
        let i = self.segment_at(t);
        let (t0, psi0) = self.starts[i];
        let s = &self.segments[i];
        s.heading + swing * (psi0 + 2.0 * PI * s.frequency * (t - t0)).cos()
    }
}

/// Checks the duration of row `i` (from 0) after `periods` drive periods of
/// the rows before: positive, and at most what is left of [`MAX_PERIODS`].
fn check_duration(i: usize, s: &ScheduleSegment, periods: f64) -> Result<()> {
    let left = MAX_PERIODS as f64 - periods;
    let longest = left / s.frequency;
    let name = format!("schedule row {}: duration_s", i + 1);
    crate::error::require_positive(&name, s.duration)?;
    if s.duration > longest {
        return Err(Error::invalid(
            name,
            s.duration,
            format!(
                "a value in (0, {}] at {} Hz: a schedule runs at most {MAX_PERIODS} drive periods in all, and the rows before take {}",
                crate::error::readable(longest),
                s.frequency,
                crate::error::readable(periods)
            ),
        ));
    }
    Ok(())
}

/// The ideal uniform field following a schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledField {
    /// Magnitude `B0` (T).
    pub magnitude: f64,
    /// Swing of the direction (rad).
    pub swing: f64,
    /// The schedule.
    pub schedule: DriveSchedule,
}

impl FieldSource for ScheduledField {
    fn sample(&self, _p: &Vector3<f64>, t: f64) -> Result<FieldSample> {
        let (s, c) = self.schedule.angle(self.swing, t).sin_cos();
        Ok(FieldSample {
            field: Vector3::new(s, c, 0.0) * self.magnitude,
            gradient: Matrix3::zeros(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_is_continuous_across_switches() {
        let s = DriveSchedule::new(vec![
            ScheduleSegment {
                duration: 1.3,
                frequency: 2.0,
                heading: 0.0,
            },
            ScheduleSegment {
                duration: 0.7,
                frequency: 9.0,
                heading: 0.0,
            },
        ])
        .unwrap();
        assert_eq!(s.duration(), 2.0);
        assert_eq!(s.segment_at(1.29), 0);
        assert_eq!(s.segment_at(1.31), 1);
        let (a, b) = (s.angle(0.5, 1.3 - 1e-12), s.angle(0.5, 1.3 + 1e-12));
        assert!((a - b).abs() < 1e-9, "{a} {b}");
        assert!((s.angle(0.5, 0.0) - 0.5).abs() < 1e-15);
        assert!(DriveSchedule::new(vec![]).is_err());
        let e = DriveSchedule::new(vec![ScheduleSegment {
            duration: 1.0,
            frequency: -2.0,
            heading: 0.0,
        }])
        .unwrap_err();
        assert!(e.to_string().contains("frequency_hz"), "{e}");
    }
}
