//! The built-in profiles (embedded copies of `profiles/wheels/*.csv` and
//! `profiles/rails/*.csv`) and [`resolve`], which accepts a built-in name or a file path.

use super::read::{parse_str, read_file, Format};
use super::{Profile, ProfileKind};
use crate::InputError;
use std::path::Path;

/// A built-in profile: name, body, embedded CSV text.
struct Builtin {
    name: &'static str,
    kind: ProfileKind,
    csv: &'static str,
}

/// Every built-in profile (generated files; see `profiles/README.md`).
const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "s1002",
        kind: ProfileKind::Wheel,
        csv: include_str!("../../profiles/wheels/s1002.csv"),
    },
    Builtin {
        name: "uic60",
        kind: ProfileKind::Rail,
        csv: include_str!("../../profiles/rails/uic60.csv"),
    },
    Builtin {
        name: "szd",
        kind: ProfileKind::Wheel,
        csv: include_str!("../../profiles/wheels/szd.csv"),
    },
    Builtin {
        name: "r65",
        kind: ProfileKind::Rail,
        csv: include_str!("../../profiles/rails/r65.csv"),
    },
];

/// Names of the built-in profiles of one body.
pub fn builtin_names(kind: ProfileKind) -> Vec<&'static str> {
    BUILTINS
        .iter()
        .filter(|b| b.kind == kind)
        .map(|b| b.name)
        .collect()
}

/// The built-in profile `name` (case-insensitive), if there is one.
pub fn builtin(name: &str) -> Option<Profile> {
    let b = BUILTINS
        .iter()
        .find(|b| b.name.eq_ignore_ascii_case(name))?;
    let source = format!("built-in profile {}", b.name);
    let profile = parse_str(b.csv, &source, b.name, Format::Csv, b.kind)
        .expect("built-in profiles are valid (checked by the profile tests)");
    Some(profile)
}

/// The profile `spec` ([`resolve`]) smoothed along its arc length with length `length` [m]
/// ([`super::smooth_along_arc`]; 0: as read).
pub fn resolve_smoothed(spec: &str, kind: ProfileKind, length: f64) -> Result<Profile, InputError> {
    super::smooth_along_arc(&resolve(spec, kind)?, length)
}

/// A profile from `spec`: a built-in name (e.g. `s1002`, `uic60`) or a file path.
pub fn resolve(spec: &str, kind: ProfileKind) -> Result<Profile, InputError> {
    if let Some(p) = builtin(spec) {
        if p.kind != kind {
            return Err(InputError::parameter(
                "profile",
                spec,
                format!(
                    "'{spec}' is a built-in {:?} profile, but a {kind:?} profile is expected",
                    p.kind
                ),
            ));
        }
        return Ok(p);
    }
    let path = Path::new(spec);
    if !path.exists() && path.extension().is_none() {
        return Err(InputError::parameter(
            "profile",
            spec,
            format!(
                "neither a built-in {kind:?} profile ({}) nor an existing file",
                builtin_names(kind).join(", ")
            ),
        ));
    }
    read_file(path, kind)
}
