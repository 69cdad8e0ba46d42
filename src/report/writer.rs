//! The writer layer: typed rows to CSV through the `csv` crate (header from the row struct's
//! field names, fields quoted where CSV needs it, `\n` line ends), values to pretty JSON,
//! and the [`display`] field helpers that keep numbers in Rust's `Display` form (the csv
//! crate's own f64 form differs: `49.0` for `49`, `1e-5` for `0.00001`), so that files stay
//! byte for byte what they were when they were written with `format!`.
//!
//! A row type derives `Serialize` and `Default` (the default row gives the header, so a
//! table with no rows still has one).

use crate::error::InputError;
use serde::Serialize;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Serialisers for `#[serde(serialize_with = "...")]` on CSV row fields.
pub mod display {
    use serde::Serializer;

    /// A number as Rust's `Display` writes it (`49`, `0.0045`, `inf`).
    pub fn num<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(x)
    }

    /// [`num`], or an empty field for `None`.
    pub fn opt<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match x {
            Some(x) => s.collect_str(x),
            None => s.serialize_str(""),
        }
    }

    /// Items joined by `;` (a list in one field).
    pub fn semicolons<S: Serializer>(items: &[String], s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&items.join(";"))
    }
}

/// A row of a CSV table: serialisable, with a default row to take the header from.
pub trait CsvRow: Serialize + Default {}
impl<T: Serialize + Default> CsvRow for T {}

fn builder() -> csv::WriterBuilder {
    let mut b = csv::WriterBuilder::new();
    b.has_headers(false).terminator(csv::Terminator::Any(b'\n'));
    b
}

/// The header record of `R` (its field names, in order).
pub fn header<R: CsvRow>() -> Vec<String> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.serialize(R::default()).expect("a default row serialises");
    let bytes = w.into_inner().expect("writing into memory cannot fail");
    let text = String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8");
    let line = text.lines().next().unwrap_or_default().to_string();
    csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes())
        .records()
        .next()
        .and_then(Result::ok)
        .map(|r| r.iter().map(str::to_string).collect())
        .unwrap_or_default()
}

/// The whole table as text: header, then one line per row.
pub fn csv_text<'a, R: CsvRow + 'a>(rows: impl IntoIterator<Item = &'a R>) -> String {
    let mut w = builder().from_writer(Vec::new());
    w.write_record(header::<R>())
        .expect("writing into memory cannot fail");
    for row in rows {
        w.serialize(row).expect("plain rows serialise");
    }
    let bytes = w.into_inner().expect("writing into memory cannot fail");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Records of text fields (tables whose columns are known only at run time) as CSV text.
pub fn records_text<I, R, F>(records: I) -> String
where
    I: IntoIterator<Item = R>,
    R: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut w = builder().from_writer(Vec::new());
    for record in records {
        w.write_record(record)
            .expect("writing into memory cannot fail");
    }
    let bytes = w.into_inner().expect("writing into memory cannot fail");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Writes `text` to `path`, naming the file in the error.
pub fn write_text(path: &Path, text: &str) -> Result<(), InputError> {
    std::fs::write(path, text).map_err(|e| InputError::io(path, e))
}

/// Writes the table of `rows` to `path`.
pub fn write_csv<'a, R: CsvRow + 'a>(
    path: &Path,
    rows: impl IntoIterator<Item = &'a R>,
) -> Result<(), InputError> {
    write_text(path, &csv_text(rows))
}

/// `value` as pretty JSON with a final newline.
pub fn json_text<T: Serialize + ?Sized>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("plain data serialises") + "\n"
}

/// Writes `value` to `path` as pretty JSON.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), InputError> {
    write_text(path, &json_text(value))
}

/// A CSV file written row by row as results come (each row flushed, so a killed run leaves
/// every finished row behind).
pub struct CsvFile<R> {
    writer: csv::Writer<File>,
    path: PathBuf,
    row: std::marker::PhantomData<R>,
}

impl<R: CsvRow> CsvFile<R> {
    /// Creates (truncates) `path` and writes the header.
    pub fn create(path: &Path) -> Result<CsvFile<R>, InputError> {
        let file = File::create(path).map_err(|e| InputError::io(path, e))?;
        let mut table = CsvFile {
            writer: builder().from_writer(file),
            path: path.to_path_buf(),
            row: std::marker::PhantomData,
        };
        let header = header::<R>();
        table
            .writer
            .write_record(&header)
            .map_err(|e| table.error(e))?;
        table.flush()?;
        Ok(table)
    }

    /// Appends `rows` and flushes.
    pub fn push<'a>(&mut self, rows: impl IntoIterator<Item = &'a R>) -> Result<(), InputError>
    where
        R: 'a,
    {
        for row in rows {
            self.writer.serialize(row).map_err(|e| self.error(e))?;
        }
        self.flush()
    }

    fn flush(&mut self) -> Result<(), InputError> {
        let path = self.path.clone();
        self.writer.flush().map_err(|e| InputError::io(&path, e))
    }

    fn error(&self, e: csv::Error) -> InputError {
        InputError::io(&self.path, std::io::Error::other(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize, Default)]
    struct Row {
        #[serde(serialize_with = "display::num")]
        v_mps: f64,
        #[serde(serialize_with = "display::opt")]
        y_m: Option<f64>,
        stable: bool,
        note: String,
    }

    #[test]
    fn numbers_keep_their_display_form_and_text_is_quoted() {
        let rows = [
            Row {
                v_mps: 49.0,
                y_m: Some(1e-5),
                stable: true,
                note: "a, b".into(),
            },
            Row {
                v_mps: f64::INFINITY,
                ..Row::default()
            },
        ];
        assert_eq!(
            csv_text(&rows),
            "v_mps,y_m,stable,note\n49,0.00001,true,\"a, b\"\ninf,,false,\n"
        );
        assert_eq!(csv_text::<Row>(&[]), "v_mps,y_m,stable,note\n");
    }
}
