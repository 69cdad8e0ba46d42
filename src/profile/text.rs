//! The plain-text point formats: this crate's `.csv` (header `y_mm,z_mm`) and the two-column
//! `.dat` of the UIC 519 / EN 15302 reference profiles. Both are in mm and already in this
//! crate's conventions (y towards the field side, z up).

use super::raw::{parse_number, quoted, RawPoint};
use crate::InputError;

const MM: f64 = 1e-3;

/// Points of a `.csv` profile: blank lines and lines starting with `#` are skipped, the first
/// other line must be the header `y_mm,z_mm`, then one `y,z` pair per line.
pub fn read_csv(text: &str, source: &str) -> Result<Vec<RawPoint>, InputError> {
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((line, header)) = rows.next() else {
        return Err(InputError::file(
            source,
            "no header row 'y_mm,z_mm' and no data",
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != ["y_mm", "z_mm"] {
        return Err(InputError::field(
            source,
            line,
            "header",
            quoted(header),
            "expected the header row 'y_mm,z_mm' (values in mm)",
        ));
    }
    rows.map(|(line, row)| {
        let cells: Vec<&str> = row.split(',').collect();
        if cells.len() != 2 {
            return Err(column_count_error(source, line, row, cells.len()));
        }
        point(source, line, ("y_mm", cells[0]), ("z_mm", cells[1]))
    })
    .collect()
}

/// Points of a `.dat` profile: two whitespace-separated columns `y z` in mm; blank lines and
/// lines starting with `#` are skipped.
pub fn read_dat(text: &str, source: &str) -> Result<Vec<RawPoint>, InputError> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
        .map(|(line, row)| {
            let cells: Vec<&str> = row.split_whitespace().collect();
            if cells.len() != 2 {
                return Err(column_count_error(source, line, row, cells.len()));
            }
            point(source, line, ("y", cells[0]), ("z", cells[1]))
        })
        .collect()
}

/// One point from its two (field name, text) cells in mm.
fn point(
    source: &str,
    line: usize,
    (y_field, y_text): (&str, &str),
    (z_field, z_text): (&str, &str),
) -> Result<RawPoint, InputError> {
    let y = parse_number(source, line, y_field, y_text)? * MM;
    let z = parse_number(source, line, z_field, z_text)? * MM;
    Ok(RawPoint { line, y, z })
}

fn column_count_error(source: &str, line: usize, row: &str, count: usize) -> InputError {
    InputError::field(
        source,
        line,
        "row",
        quoted(row),
        format!("expected 2 values (y, z), found {count}"),
    )
}
