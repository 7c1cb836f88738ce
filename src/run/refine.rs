//! The second stage of a sweep: its reversal frequencies refined, as a
//! resumable job of its own inside the sweep's parts folder.
//!
//! A finished sweep gives the sign changes of the mean velocity `U` along
//! the frequency grid at every ratio; refining them by Brent's method
//! ([`crate::model::reversal`]) costs model runs of its own, with the
//! time-domain model a good part of the sweep's time. Each ratio row with a
//! sign change is a unit of work, its cost the number of its sign changes
//! (one progress unit per refined reversal). Chunks of consecutive such
//! rows are written, as JSON lines of [`ReversalRow`], into the subfolder
//! [`STAGE`] of the sweep's parts folder, beside a manifest of their own
//! (the sweep's job, the stage and its chunking): a run killed while
//! refining resumes there and refines only the rows still missing. A row
//! is refined on its own from the sweep's points as its CSV gives them
//! back, so the rows, computed or read back, are bit for bit the same
//! whatever the chunking, the thread count and the interruptions.
//!
//! A chunk holds about as much work as a sweep chunk: a row's refinement
//! costs about [`POINTS_PER_ROW`] points (Brent's iterations to the
//! model's tolerance, for the one sign change most rows have), so a chunk
//! holds the sweep's chunk size over that many rows, at least one (one row
//! with the time-domain model's default of 4 points a chunk).
//!
//! Shares of a sharded run do not refine (a shard holds only some of the
//! points of a row); [`super::merge`] does, when asked, in the first parts
//! folder it is given.

use super::sweep::SweepSpec;
use super::{Job, JobSpec, Manifest, PartStream, Shard};
use crate::error::{Error, Result};
use crate::model::reversal::SignChanges;
use crate::progress::Progress;
use crate::study::sweep::{ReversalRow, Sweep};
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

/// The subfolder of a sweep's parts folder that holds its refinement, and
/// the unit of its progress.
pub const STAGE: &str = "reversals";

/// Points a row's refinement costs, about, for the chunking.
pub const POINTS_PER_ROW: usize = 8;

/// The reversal refinement of a finished sweep as a job: one unit per
/// ratio row with a sign change of `U` on the grid.
pub struct RefineJob<'a> {
    spec: &'a SweepSpec,
    sweep: &'a Sweep,
    /// The sign changes of every row.
    scans: Vec<SignChanges>,
    /// The rows with a sign change, increasing: the units.
    rows: Vec<usize>,
}

impl<'a> RefineJob<'a> {
    /// The refinement of `sweep`, the finished sweep of `spec`.
    pub fn new(spec: &'a SweepSpec, sweep: &'a Sweep) -> Result<RefineJob<'a>> {
        let scans = crate::study::sweep::sign_changes_by_row(sweep, &spec.model)?;
        let rows = (0..scans.len())
            .filter(|&r| !scans[r].brackets.is_empty())
            .collect();
        Ok(RefineJob {
            spec,
            sweep,
            scans,
            rows,
        })
    }

    /// Rows per chunk for a sweep in chunks of `sweep_chunk` points: about
    /// the same work, at least one row.
    pub fn rows_per_chunk(&self, sweep_chunk: usize) -> usize {
        (sweep_chunk / POINTS_PER_ROW).max(1)
    }

    /// Refined reversals in all: the sign changes of all rows.
    pub fn refinements(&self) -> u64 {
        self.cost(0..self.rows.len())
    }

    /// Fails unless `row`, read back for the ratio row `r`, is the
    /// refinement of its sign changes: its ratio, one root in each bracket.
    fn check(&self, name: &str, r: usize, row: &ReversalRow) -> Result<()> {
        let brackets = &self.scans[r].brackets;
        let fits = row.ratio.to_bits() == self.sweep.ratios[r].to_bits()
            && !row.balanced
            && row.roots.len() == brackets.len()
            && row
                .roots
                .iter()
                .zip(brackets)
                .all(|(&f, b)| (b.lower..=b.upper).contains(&f));
        if fits {
            return Ok(());
        }
        Err(Error::InvalidInput {
            name: name.into(),
            message: format!(
                "the reversal row of ratio {} does not refine the {} sign changes of ratio {} of this sweep",
                row.ratio,
                brackets.len(),
                self.sweep.ratios[r]
            ),
        })
    }
}

impl Job for RefineJob<'_> {
    type Part = Vec<ReversalRow>;
    type Output = Vec<ReversalRow>;

    fn units(&self) -> usize {
        self.rows.len()
    }

    fn default_chunk_size(&self) -> usize {
        // A refinement scans a reversal search's ratios again.
        super::default_chunk("reversal", self.spec.model.is_steady())
    }

    fn cost(&self, units: Range<usize>) -> u64 {
        self.rows[units]
            .iter()
            .map(|&r| self.scans[r].brackets.len() as u64)
            .sum()
    }

    fn compute(&self, range: Range<usize>) -> Result<Vec<ReversalRow>> {
        let s = self.spec;
        crate::study::sweep::refine_rows(&s.robot, self.sweep, &s.model, &self.rows[range])
    }

    fn encode<'p>(&self, rows: &'p Vec<ReversalRow>) -> Result<Cow<'p, [u8]>> {
        Ok(Cow::Owned(super::json_lines(rows)))
    }

    fn decode(&self, name: &str, range: Range<usize>, bytes: Vec<u8>) -> Result<Vec<ReversalRow>> {
        let rows: Vec<ReversalRow> =
            super::from_json_lines(name, "reversal row", &bytes, range.len())?;
        for (row, &r) in rows.iter().zip(&self.rows[range]) {
            self.check(name, r, row)?;
        }
        Ok(rows)
    }

    /// Every ratio's row: the refined ones, and the rows without a sign
    /// change (no root; balanced if `U` is zero at every frequency).
    fn assemble(&self, parts: &mut PartStream<'_, Vec<ReversalRow>>) -> Result<Vec<ReversalRow>> {
        let mut all = Vec::with_capacity(self.rows.len());
        for p in parts {
            all.extend(p?);
        }
        let mut refined = self.rows.iter().copied().zip(all).peekable();
        let rows = (0..self.scans.len())
            .map(|r| match refined.next_if(|(u, _)| *u == r) {
                Some((_, row)) => row,
                None => ReversalRow {
                    ratio: self.sweep.ratios[r],
                    roots: Vec::new(),
                    balanced: self.scans[r].balanced,
                },
            })
            .collect();
        Ok(rows)
    }
}

/// Refines the reversals of `sweep`, the finished sweep of `spec` in chunks
/// of `sweep_chunk` points, in the stage folder of the parts folder
/// `parts`: the chunks already there are read back, the others computed
/// (in parallel, with `progress` in refined reversals) and written.
/// Returns one row per ratio.
pub fn refine(
    spec: &SweepSpec,
    sweep: &Sweep,
    parts: &Path,
    sweep_chunk: usize,
    progress: &dyn Progress,
) -> Result<Vec<ReversalRow>> {
    let job = RefineJob::new(spec, sweep)?;
    let chunk = job.rows_per_chunk(sweep_chunk);
    let manifest = Manifest::stage(
        JobSpec::Sweep(spec.clone()),
        STAGE,
        chunk,
        job.chunk_count(chunk),
    );
    progress.stage(STAGE);
    let dir = parts.join(STAGE);
    let (_, _, rows) = super::run_stage(&job, &dir, &manifest, Shard::WHOLE, progress)?;
    Ok(rows.expect("a whole stage assembles"))
}
