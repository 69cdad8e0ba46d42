//! Joining the outputs of the shards of one grid into the file an unsharded run writes: rows
//! deduplicated by case, in grid order. Inputs must be complete (no truncated line), share the
//! header, and agree wherever they hold the same case.

use super::output::{write_rows, ResultsFile, RowText, Tail};
use crate::error::InputError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a merge wrote.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct MergeReport {
    /// Rows in the output.
    pub rows: usize,
    /// Rows dropped because another input held the same case, identically.
    pub duplicates: usize,
    /// Grid indices below the largest one that no input holds (a shard missing?).
    pub missing: Vec<usize>,
}

/// Merges `inputs` into `output` (which may be one of them: it is replaced only at the end).
pub fn merge(inputs: &[PathBuf], output: &Path) -> Result<MergeReport, InputError> {
    if inputs.is_empty() {
        return Err(InputError::parameter(
            "inputs",
            "(none)",
            "give at least one shard output",
        ));
    }
    let mut rows: BTreeMap<usize, (String, RowText)> = BTreeMap::new();
    let mut duplicates = 0;
    for path in inputs {
        let name = path.display().to_string();
        for row in ResultsFile::read(path, Tail::Strict)?.rows {
            match rows.get(&row.index) {
                None => {
                    rows.insert(row.index, (name.clone(), row));
                }
                Some((_, earlier)) if earlier.text == row.text => duplicates += 1,
                Some((first, earlier)) => return Err(conflict(&name, &row, first, earlier)),
            }
        }
    }
    let missing = gaps(rows.keys().copied());
    let ordered: Vec<RowText> = rows.into_values().map(|(_, row)| row).collect();
    write_rows(output, &ordered)?;
    Ok(MergeReport {
        rows: ordered.len(),
        duplicates,
        missing,
    })
}

/// Two rows of the same case that differ: another grid (key differs) or another result.
fn conflict(name: &str, row: &RowText, first: &str, earlier: &RowText) -> InputError {
    let what = if row.key != earlier.key {
        format!(
            "is {}, but {first}:{} has {} for the same case",
            row.key, earlier.line, earlier.key
        )
    } else {
        format!(
            "has results that differ from {first}:{} for the same case",
            earlier.line
        )
    };
    InputError::field(name, row.line, "case", row.index, what)
}

/// Indices in 0..=max not present in `present` (ascending).
fn gaps(present: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut missing = Vec::new();
    let mut next = 0;
    for i in present {
        missing.extend(next..i);
        next = i + 1;
    }
    missing
}
