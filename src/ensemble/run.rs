//! Running a batch into a results CSV: select the shard, skip what an earlier run of the same
//! grid already wrote (`--resume`), stream each finished case to the file (flushed per row),
//! then [`finalize`](super::output::finalize) it into grid order. An interrupted run resumed
//! gives the same file, byte for byte, as an uninterrupted one.

use super::backend::Backend;
use super::case::Case;
use super::grid::Shard;
use super::output::{self, ResultsFile, RowText, Tail};
use super::progress::Progress;
use super::series::SeriesRequest;
use super::summary::{Status, Summary};
use crate::error::InputError;
use anyhow::Context;
use std::collections::BTreeMap;
use std::fs::OpenOptions;
use std::io::Write;
use std::path::Path;

/// How to run a batch into a file.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Which part of the grid to run.
    pub shard: Shard,
    /// Keep the rows an earlier run of this grid wrote to the output, run only the others.
    pub resume: bool,
    /// Show a progress bar on stderr (only drawn on a terminal).
    pub progress: bool,
    /// Prefix of the progress bar (`map`).
    pub label: String,
    /// Grid cases that return a decimated series with their summary (only when run now: a
    /// resumed row has none).
    pub series: SeriesRequest,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            shard: Shard::all(),
            resume: false,
            progress: true,
            label: String::new(),
            series: SeriesRequest::none(),
        }
    }
}

/// What a batch produced: every case of the shard with its summary, in grid order.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchResults {
    /// `(grid index, summary)`, ascending index. Resumed rows carry no final state.
    pub results: Vec<(usize, Summary)>,
    /// Cases taken from the existing output.
    pub resumed: usize,
    /// Cases run now.
    pub ran: usize,
}

impl BatchResults {
    /// The summary of grid case `index`, if it is in this shard.
    pub fn get(&self, index: usize) -> Option<&Summary> {
        let i = self
            .results
            .binary_search_by_key(&index, |(i, _)| *i)
            .ok()?;
        Some(&self.results[i].1)
    }

    /// How many cases failed.
    pub fn failed(&self) -> usize {
        self.results
            .iter()
            .filter(|(_, s)| s.status == Status::Failed)
            .count()
    }
}

/// Runs the cases of `grid` selected by `options.shard` on `backend` into the CSV `output`
/// and returns their summaries. With `resume`, rows already in `output` are checked against
/// the grid (index and key must agree: an output of another grid is an error) and kept.
pub fn run_batch(
    backend: &dyn Backend,
    grid: &[Case],
    output: &Path,
    options: &RunOptions,
) -> anyhow::Result<BatchResults> {
    let selected = options.shard.indices(grid.len());
    let previous = if options.resume && output.exists() {
        resumable_rows(grid, output, options.shard)?
    } else {
        start_file(output)?;
        BTreeMap::new()
    };
    let todo: Vec<usize> = selected
        .iter()
        .copied()
        .filter(|i| !previous.contains_key(i))
        .collect();
    let progress = Progress::new(
        &options.label,
        selected.len(),
        previous.len(),
        options.progress,
    );
    let series = options.series.within(&todo);
    let fresh = run_streaming(backend, grid, &todo, &series, output, &progress)?;
    progress.finish();
    output::finalize(output)?;
    let name = output.display().to_string();
    let mut results = fresh;
    for row in previous.values() {
        results.push((row.index, row.summary(&name)?));
    }
    results.sort_by_key(|(i, _)| *i);
    Ok(BatchResults {
        resumed: previous.len(),
        ran: todo.len(),
        results,
    })
}

/// Runs `cases` on `backend` without any file, returning summaries in case order.
pub fn run_in_memory(
    backend: &dyn Backend,
    cases: &[Case],
    progress_label: Option<&str>,
) -> anyhow::Result<Vec<Summary>> {
    let progress = Progress::new(
        progress_label.unwrap_or(""),
        cases.len(),
        0,
        progress_label.is_some(),
    );
    let mut summaries: Vec<Option<Summary>> = vec![None; cases.len()];
    let mut reported = Reported::new(cases.len());
    backend.run(cases, &mut |i, summary| {
        reported.mark(i, backend)?;
        summaries[i] = Some(summary);
        progress.inc();
        Ok(())
    })?;
    progress.finish();
    reported.check_all(backend, |i| i)?;
    Ok(summaries.into_iter().flatten().collect())
}

/// Creates (or empties) `output` and writes the header.
fn start_file(output: &Path) -> Result<(), InputError> {
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| InputError::io(dir, e))?;
    }
    std::fs::write(output, output::header_line()).map_err(|e| InputError::io(output, e))
}

/// Reads the rows an interrupted (or finished) run left in `output`, checks them against the
/// grid, drops a truncated last line and returns the rows by grid index.
fn resumable_rows(
    grid: &[Case],
    output: &Path,
    shard: Shard,
) -> anyhow::Result<BTreeMap<usize, RowText>> {
    let file = ResultsFile::read(output, Tail::TolerateTruncated)?;
    let name = output.display().to_string();
    let mut rows = BTreeMap::new();
    for row in file.rows {
        check_row_in_grid(&name, &row, grid, shard)?;
        if let Some(earlier) = rows.get(&row.index) {
            let earlier: &RowText = earlier;
            if earlier.text != row.text {
                return Err(InputError::field(
                    &name,
                    row.line,
                    "case",
                    row.index,
                    format!("differs from line {} for the same case", earlier.line),
                )
                .into());
            }
            continue;
        }
        rows.insert(row.index, row);
    }
    if file.complete_len == 0 {
        start_file(output)?;
    } else if file.truncated {
        let f = OpenOptions::new()
            .write(true)
            .open(output)
            .map_err(|e| InputError::io(output, e))?;
        f.set_len(file.complete_len)
            .map_err(|e| InputError::io(output, e))?;
    }
    Ok(rows)
}

/// A resumed row must be a case of this shard of this grid, with the same key.
fn check_row_in_grid(
    name: &str,
    row: &RowText,
    grid: &[Case],
    shard: Shard,
) -> Result<(), InputError> {
    let mismatch = |reason: String| {
        InputError::field(
            name,
            row.line,
            "case",
            row.index,
            format!("{reason}: the file holds another run; use another output or drop --resume"),
        )
    };
    let Some(case) = grid.get(row.index) else {
        return Err(mismatch(format!("beyond this grid's {} cases", grid.len())));
    };
    if !shard.contains(row.index) {
        return Err(mismatch(format!("not in shard {shard}")));
    }
    let key = case.key();
    if key != row.key {
        return Err(mismatch(format!(
            "this grid's case is {key}, the row's {}",
            row.key
        )));
    }
    Ok(())
}

/// Runs grid cases `todo` (`series` indexes into `todo`), appending each finished one to `output` (flushed per row).
fn run_streaming(
    backend: &dyn Backend,
    grid: &[Case],
    todo: &[usize],
    series: &SeriesRequest,
    output: &Path,
    progress: &Progress,
) -> anyhow::Result<Vec<(usize, Summary)>> {
    let cases: Vec<Case> = todo.iter().map(|&i| grid[i].clone()).collect();
    let mut file = OpenOptions::new()
        .append(true)
        .open(output)
        .map_err(|e| InputError::io(output, e))?;
    let mut results = Vec::with_capacity(todo.len());
    let mut reported = Reported::new(cases.len());
    backend
        .run_with_series(&cases, series, &mut |local, summary| {
            reported.mark(local, backend)?;
            let index = todo[local];
            let line = output::row_line(index, &cases[local], &summary);
            file.write_all(line.as_bytes())
                .and_then(|()| file.flush())
                .map_err(|e| InputError::io(output, e))?;
            if let Status::Failed = summary.status {
                progress.println(&format!(
                    "case {index} failed: {}",
                    summary.failure.as_deref().unwrap_or("")
                ));
            }
            progress.inc();
            results.push((index, summary));
            Ok(())
        })
        .with_context(|| format!("batch on {} stopped", backend.name()))?;
    reported.check_all(backend, |local| todo[local])?;
    Ok(results)
}

/// Which cases a backend reported: each exactly once.
struct Reported(Vec<bool>);

impl Reported {
    fn new(count: usize) -> Reported {
        Reported(vec![false; count])
    }

    /// Records a report of case `local`; an unknown or repeated index is a backend bug.
    fn mark(&mut self, local: usize, backend: &dyn Backend) -> anyhow::Result<()> {
        match self.0.get_mut(local) {
            Some(seen @ false) => {
                *seen = true;
                Ok(())
            }
            Some(true) => anyhow::bail!("backend {} reported case {local} twice", backend.name()),
            None => anyhow::bail!(
                "backend {} reported case {local} of a batch of {}",
                backend.name(),
                self.0.len()
            ),
        }
    }

    /// An error naming the first case (as `label` numbers it) that was never reported.
    fn check_all(
        &self,
        backend: &dyn Backend,
        label: impl Fn(usize) -> usize,
    ) -> anyhow::Result<()> {
        match self.0.iter().position(|seen| !seen) {
            None => Ok(()),
            Some(local) => anyhow::bail!(
                "backend {} did not report case {}",
                backend.name(),
                label(local)
            ),
        }
    }
}
