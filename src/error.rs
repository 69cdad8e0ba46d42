//! Input errors shared by every reader and validator: each names where the bad value is
//! (file, line, field) and what the value was, so a user can fix it without a debugger.

use std::path::Path;

/// A bad input: a file that cannot be read, a malformed value or an impossible parameter.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// A value at a known place in a file.
    #[error("{file}:{line}: {field} = {value}: {reason}")]
    Field {
        file: String,
        line: usize,
        field: String,
        value: String,
        reason: String,
    },
    /// A problem with a file as a whole (too few points, no data, ...).
    #[error("{file}: {reason}")]
    File { file: String, reason: String },
    /// A file that could not be read at all. The I/O error is part of the message, not a
    /// `source` (an error chain printed with `{:#}` would say it twice).
    #[error("cannot read {file}: {error}")]
    Io { file: String, error: std::io::Error },
    /// A parameter given on the command line or in code, not tied to a file.
    #[error("invalid {field} = {value}: {reason}")]
    Parameter {
        field: String,
        value: String,
        reason: String,
    },
}

impl InputError {
    /// A bad value at `file:line`, field `field`.
    pub fn field(
        file: impl Into<String>,
        line: usize,
        field: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        InputError::Field {
            file: file.into(),
            line,
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// A problem with the whole of `file`.
    pub fn file(file: impl Into<String>, reason: impl Into<String>) -> Self {
        InputError::File {
            file: file.into(),
            reason: reason.into(),
        }
    }

    /// An I/O failure reading `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        InputError::Io {
            file: path.display().to_string(),
            error: source,
        }
    }

    /// A bad parameter `field = value`.
    pub fn parameter(
        field: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        InputError::Parameter {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}
