//! Reading profile files: the format dispatch on the file extension and the text decoding.
//! Every reader (`text`, `simpack`) turns its file into [`RawPoint`](super::RawPoint)s in metres and in this
//! crate's conventions; `validate` then makes the [`Profile`].

use super::{simpack, text, validate, Profile, ProfileKind};
use crate::InputError;
use std::path::Path;

/// The profile file formats understood by [`read_file`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.csv`: `#` comment lines, a header row `y_mm,z_mm`, values in mm in our conventions.
    Csv,
    /// `.prw` (wheel) / `.prr` (rail): SIMPACK profile files (see [`super::simpack`]).
    Simpack,
    /// `.dat`: two whitespace-separated columns `y z` in mm, already in our conventions
    /// (the UIC 519 / EN 15302 reference profiles).
    Dat,
}

impl Format {
    /// The format named by the extension of `path` (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Format, InputError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        match ext.as_str() {
            "csv" => Ok(Format::Csv),
            "prw" | "prr" => Ok(Format::Simpack),
            "dat" => Ok(Format::Dat),
            _ => Err(InputError::file(
                path.display().to_string(),
                format!("unknown profile format '.{ext}' (expected .csv, .prw, .prr or .dat)"),
            )),
        }
    }
}

/// Reads and validates the profile file at `path`; the format follows the extension.
pub fn read_file(path: &Path, kind: ProfileKind) -> Result<Profile, InputError> {
    let format = Format::from_path(path)?;
    let source = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| InputError::io(path, e))?;
    let text = decode_utf8(&source, bytes)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| source.clone());
    if format == Format::Simpack {
        simpack::check_extension(&source, path, kind)?;
    }
    parse_str(&text, &source, &name, format, kind)
}

/// Parses and validates profile text already in memory; `source` names it in errors
/// (usually the file path) and `name` becomes [`Profile::name`].
pub fn parse_str(
    text: &str,
    source: &str,
    name: &str,
    format: Format,
    kind: ProfileKind,
) -> Result<Profile, InputError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let points = match format {
        Format::Csv => text::read_csv(text, source)?,
        Format::Dat => text::read_dat(text, source)?,
        Format::Simpack => simpack::read(text, source, kind)?,
    };
    validate::profile_from_points(points, source, name, kind)
}

/// The file's bytes as text, or an error naming the line of the first invalid byte.
pub(crate) fn decode_utf8(source: &str, bytes: Vec<u8>) -> Result<String, InputError> {
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
        let byte = e.as_bytes()[valid.len()];
        InputError::field(
            source,
            line,
            "text",
            format!("byte 0x{byte:02x}"),
            "not UTF-8 text",
        )
    })
}
