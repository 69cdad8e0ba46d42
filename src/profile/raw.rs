//! What every profile reader produces before validation ([`RawPoint`]) and the number
//! parsing they share: a field's number, or an error naming source, line, field and token.

use crate::InputError;

/// One profile point as read, before validation: `line` is the 1-based line in the file,
/// `y` and `z` are in metres and in this crate's conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawPoint {
    pub line: usize,
    pub y: f64,
    pub z: f64,
}

/// Parses one number of field `field` at `source:line`: errors for text that is not a
/// number and for NaN or infinite values.
pub(crate) fn parse_number(
    source: &str,
    line: usize,
    field: &str,
    token: &str,
) -> Result<f64, InputError> {
    let token = token.trim();
    let value: f64 = token
        .parse()
        .map_err(|_| InputError::field(source, line, field, quoted(token), "not a number"))?;
    if !value.is_finite() {
        return Err(InputError::field(
            source,
            line,
            field,
            token,
            "not a finite number",
        ));
    }
    Ok(value)
}

/// A token as shown in messages: quoted, so an empty or blank token is visible.
pub(crate) fn quoted(token: &str) -> String {
    format!("'{token}'")
}
