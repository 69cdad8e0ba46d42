//! The results CSV of a batch: its columns (units in the names), one row per case formatted
//! deterministically, and reading a file back (tolerating the truncated last line a killed run
//! leaves, where asked) with errors that name the file and line.
//!
//! Rows are written in completion order while a batch runs and sorted into grid order (by the
//! `case` column, the 0-based grid index) by [`finalize`]. Empty fields mean "no value"; NaN is
//! never written. Numbers of the key columns have fixed precision (see [`Case::key`]);
//! metrics are written as the shortest text that reads back to the same f64.

use super::case::{parse_cant_rule, Case, CaseKey, KEY_COLUMNS};
use super::summary::{Status, Summary};
use crate::classify::{RunClass, Unbounded, UnboundedReason};
use crate::error::InputError;
use std::path::Path;

/// Every column, in order: `case`, the key columns, then the results.
pub const COLUMNS: [&str; 23] = [
    "case",
    KEY_COLUMNS[0],
    KEY_COLUMNS[1],
    KEY_COLUMNS[2],
    KEY_COLUMNS[3],
    KEY_COLUMNS[4],
    KEY_COLUMNS[5],
    KEY_COLUMNS[6],
    KEY_COLUMNS[7],
    "cant_m",
    "status",
    "unbounded_reason",
    "unbounded_at_m",
    "y_max_m",
    "y_min_m",
    "y_absmax_m",
    "ptp_m",
    "frequency_hz",
    "wavelength_m",
    "period_peaks",
    "settled_m",
    "failure",
    "note",
];

/// Index of the first result column (after `case` and the key).
const RESULT_START: usize = 1 + KEY_COLUMNS.len();

/// The header line, with its newline.
pub fn header_line() -> String {
    csv_line(COLUMNS.iter().map(|c| c.to_string()).collect())
}

/// The CSV line (with newline) of case `index` of the grid.
pub fn row_line(index: usize, case: &Case, summary: &Summary) -> String {
    let mut fields = vec![index.to_string()];
    fields.extend(case.key_fields());
    fields.extend(result_fields(summary));
    csv_line(fields)
}

/// The result columns of `summary`.
fn result_fields(s: &Summary) -> Vec<String> {
    let opt = |x: Option<f64>| x.map(metric).unwrap_or_default();
    vec![
        opt(s.cant_m),
        s.status.as_str().to_string(),
        s.unbounded
            .map(|u| u.reason.as_str().to_string())
            .unwrap_or_default(),
        s.unbounded
            .map(|u| metric(u.distance_m))
            .unwrap_or_default(),
        opt(s.y_max_m),
        opt(s.y_min_m),
        opt(s.y_absmax_m),
        opt(s.ptp_m),
        opt(s.frequency_hz),
        opt(s.wavelength_m),
        s.period_peaks.map(|p| p.to_string()).unwrap_or_default(),
        opt(s.settled_m),
        s.failure.as_deref().map(one_line).unwrap_or_default(),
        s.note.as_deref().map(one_line).unwrap_or_default(),
    ]
}

/// `text` with control characters (newlines) as spaces: a row is always one line.
fn one_line(text: &str) -> String {
    text.chars()
        .map(|ch| if ch.is_control() { ' ' } else { ch })
        .collect()
}

/// Shortest text that reads back to `x` (Rust's `Display`), `0` for both zeros, empty for
/// a non-finite value.
fn metric(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x}")
    }
}

/// Quotes fields as CSV needs and ends the line.
pub fn csv_line(fields: Vec<String>) -> String {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    writer
        .write_record(&fields)
        .expect("writing CSV into memory cannot fail");
    let bytes = writer
        .into_inner()
        .expect("flushing CSV into memory cannot fail");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// How to treat a last line without its newline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tail {
    /// An error: the file must be complete (merge inputs).
    Strict,
    /// Dropped: the file is the output of a run that may have been killed (resume).
    TolerateTruncated,
}

/// One row of a results file, as read.
#[derive(Debug, Clone, PartialEq)]
pub struct RowText {
    /// 1-based line number in the file.
    pub line: usize,
    /// The `case` column: index in the grid.
    pub index: usize,
    pub key: CaseKey,
    /// The line as written, without its newline.
    pub text: String,
    fields: Vec<String>,
}

/// A results file read back.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultsFile {
    pub rows: Vec<RowText>,
    /// Length in bytes of the complete part (header and whole rows).
    pub complete_len: u64,
    /// True when a truncated last line (or header) was dropped.
    pub truncated: bool,
}

impl ResultsFile {
    /// Reads `path`. An empty file, or one cut inside its header, reads as no rows with
    /// `complete_len` 0 under [`Tail::TolerateTruncated`].
    pub fn read(path: &Path, tail: Tail) -> Result<ResultsFile, InputError> {
        let bytes = std::fs::read(path).map_err(|e| InputError::io(path, e))?;
        let name = path.display().to_string();
        let complete_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let truncated = complete_len < bytes.len();
        if truncated && tail == Tail::Strict {
            let line = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
            return Err(InputError::field(
                name,
                line,
                "row",
                "(no newline)",
                "truncated last line: the run that wrote it did not finish (rerun it with --resume)",
            ));
        }
        let text = std::str::from_utf8(&bytes[..complete_len])
            .map_err(|_| InputError::file(&name, "not UTF-8 text"))?;
        let rows = parse_lines(&name, text, tail)?;
        Ok(ResultsFile {
            rows,
            complete_len: complete_len as u64,
            truncated,
        })
    }
}

/// Checks the header and parses every row of the complete part of a file.
fn parse_lines(name: &str, text: &str, tail: Tail) -> Result<Vec<RowText>, InputError> {
    let mut lines = text.split_terminator('\n');
    let Some(header) = lines.next() else {
        return match tail {
            Tail::TolerateTruncated => Ok(Vec::new()),
            Tail::Strict => Err(InputError::file(name, "empty file: no header row")),
        };
    };
    check_header(name, header.trim_end_matches('\r'))?;
    lines
        .enumerate()
        .map(|(i, line)| parse_row(name, i + 2, line.trim_end_matches('\r')))
        .collect()
}

/// The header must be exactly [`COLUMNS`].
fn check_header(name: &str, header: &str) -> Result<(), InputError> {
    let fields = split(name, 1, header)?;
    if fields.len() != COLUMNS.len() {
        return Err(InputError::field(
            name,
            1,
            "header",
            format!("{} columns", fields.len()),
            format!("expected the {} columns of a railstab batch", COLUMNS.len()),
        ));
    }
    match fields.iter().zip(COLUMNS).position(|(a, b)| a != b) {
        None => Ok(()),
        Some(i) => Err(InputError::field(
            name,
            1,
            format!("column {}", i + 1),
            &fields[i],
            format!(
                "expected {}: not a railstab batch output of this version",
                COLUMNS[i]
            ),
        )),
    }
}

/// One data row: right field count, a valid `case` index.
fn parse_row(name: &str, line: usize, text: &str) -> Result<RowText, InputError> {
    let fields = split(name, line, text)?;
    if fields.len() != COLUMNS.len() {
        return Err(InputError::field(
            name,
            line,
            "row",
            format!("{} fields", fields.len()),
            format!("expected {}", COLUMNS.len()),
        ));
    }
    let index = fields[0].parse::<usize>().map_err(|_| {
        InputError::field(
            name,
            line,
            "case",
            &fields[0],
            "not a case index (integer >= 0)",
        )
    })?;
    let key: [String; KEY_COLUMNS.len()] = std::array::from_fn(|i| fields[1 + i].clone());
    Ok(RowText {
        line,
        index,
        key: CaseKey(key),
        text: text.to_string(),
        fields,
    })
}

/// The CSV fields of one line.
fn split(name: &str, line: usize, text: &str) -> Result<Vec<String>, InputError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    match reader.records().next() {
        Some(Ok(record)) => Ok(record.iter().map(str::to_string).collect()),
        Some(Err(e)) => Err(InputError::field(name, line, "row", text, e.to_string())),
        None => Err(InputError::field(
            name,
            line,
            "row",
            "(empty)",
            "empty line",
        )),
    }
}

impl RowText {
    /// The summary written in this row (without final state). `name` is the file, for errors.
    pub fn summary(&self, name: &str) -> Result<Summary, InputError> {
        let r = &self.fields[RESULT_START..];
        let at = |offset: usize| (&COLUMNS[RESULT_START + offset], r[offset].as_str());
        let number = |offset: usize| -> Result<Option<f64>, InputError> {
            let (field, text) = at(offset);
            if text.is_empty() {
                return Ok(None);
            }
            match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(InputError::field(
                    name,
                    self.line,
                    *field,
                    text,
                    "not a finite number",
                )),
            }
        };
        let bad = |offset: usize, reason: &str| {
            let (field, text) = at(offset);
            InputError::field(name, self.line, *field, text, reason)
        };
        let status = match r[1].as_str() {
            "failed" => Status::Failed,
            text => Status::Run(
                text.parse::<RunClass>()
                    .map_err(|_| bad(1, "unknown status"))?,
            ),
        };
        let unbounded = match (r[2].as_str(), number(3)?) {
            ("", None) => None,
            (reason, Some(distance_m)) => Some(Unbounded {
                reason: reason
                    .parse::<UnboundedReason>()
                    .map_err(|_| bad(2, "unknown reason"))?,
                distance_m,
            }),
            (_, None) => return Err(bad(3, "an unbounded reason needs its distance")),
        };
        let period_peaks = match r[10].as_str() {
            "" => None,
            text => Some(text.parse::<u32>().map_err(|_| bad(10, "not an integer"))?),
        };
        Ok(Summary {
            status,
            unbounded,
            settled_m: number(11)?,
            failure: Some(r[12].clone()).filter(|f| !f.is_empty()),
            note: Some(r[13].clone()).filter(|f| !f.is_empty()),
            cant_m: number(0)?,
            y_max_m: number(4)?,
            y_min_m: number(5)?,
            y_absmax_m: number(6)?,
            ptp_m: number(7)?,
            frequency_hz: number(8)?,
            wavelength_m: number(9)?,
            period_peaks,
            final_state: None,
            series: None,
        })
    }

    /// The case written in this row (without initial state).
    pub fn case(&self, name: &str) -> Result<Case, InputError> {
        let k = &self.key.0;
        let number = |i: usize| {
            k[i].parse::<f64>().map_err(|_| {
                InputError::field(name, self.line, KEY_COLUMNS[i], &k[i], "not a number")
            })
        };
        let with_place = |e: InputError, i: usize| {
            InputError::field(name, self.line, KEY_COLUMNS[i], &k[i], e.to_string())
        };
        Ok(Case {
            radius_m: crate::track::parse_radius(&k[0]).map_err(|e| with_place(e, 0))?,
            turn: k[1].parse().map_err(|e| with_place(e, 1))?,
            cant: parse_cant_rule(&k[2]).map_err(|e| with_place(e, 2))?,
            v_mps: number(3)?,
            y0_m: number(4)?,
            yaw0_rad: number(5)?,
            distance_m: number(6)?,
            dt_s: number(7)?,
            initial_state: None,
        })
    }
}

/// Rewrites `path` with its rows sorted by grid index (the `case` column), through a
/// temporary file renamed over it, so a crash leaves either the old or the new file.
pub fn finalize(path: &Path) -> Result<(), InputError> {
    let mut file = ResultsFile::read(path, Tail::Strict)?;
    file.rows.sort_by_key(|r| r.index);
    write_rows(path, &file.rows)
}

/// Writes a header and `rows` (in the order given) to `path`, atomically: into a temporary
/// file beside it, synced to disk, then renamed over it. A process killed on the way leaves
/// `path` as it was (and a stale temporary file, which the next rewrite replaces).
pub(super) fn write_rows(path: &Path, rows: &[RowText]) -> Result<(), InputError> {
    let mut text = header_line();
    for row in rows {
        text.push_str(&row.text);
        text.push('\n');
    }
    let tmp = temporary_path(path);
    let written = std::fs::File::create(&tmp).and_then(|mut file| {
        std::io::Write::write_all(&mut file, text.as_bytes())?;
        file.sync_all()
    });
    written.map_err(|e| InputError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| InputError::io(path, e))
}

/// `dir/name.csv` -> `dir/.name.csv.tmp`.
fn temporary_path(path: &Path) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows_of(text: &str) -> Vec<RowText> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("in.csv");
        std::fs::write(&path, text).unwrap();
        ResultsFile::read(&path, Tail::Strict).unwrap().rows
    }

    /// The rewrite goes through the temporary file: where that cannot be written the file
    /// keeps every byte it had; where it can, it is renamed over the file and gone.
    #[test]
    fn rewrite_replaces_the_file_only_once_the_new_one_is_complete() {
        let cols = COLUMNS.len();
        let row = |i: usize| {
            let mut fields = vec![i.to_string()];
            fields.extend((1..cols).map(|_| String::new()));
            csv_line(fields)
        };
        let old = format!("{}{}{}", header_line(), row(1), row(0));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("map.csv");
        std::fs::write(&path, &old).unwrap();
        let mut rows = rows_of(&old);
        rows.sort_by_key(|r| r.index);
        let blocked = temporary_path(&path);
        std::fs::create_dir(&blocked).unwrap();
        let err = write_rows(&path, &rows).unwrap_err().to_string();
        assert!(err.contains(".map.csv.tmp"), "{err}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), old);
        std::fs::remove_dir(&blocked).unwrap();
        std::fs::write(&blocked, "a stale half-written rewrite").unwrap();
        write_rows(&path, &rows).unwrap();
        let sorted = format!("{}{}{}", header_line(), row(0), row(1));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), sorted);
        assert!(!blocked.exists());
    }
}
