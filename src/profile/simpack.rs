//! SIMPACK rail/wheel profile files (`.prw` wheel, `.prr` rail), as written by SIMPACK and
//! used by CONTACT (E.A.H. Vollebregt) for the Manchester contact benchmark.
//!
//! Syntax: `!` starts a comment (outside quotes); `key = value` settings in `header.begin`
//! ... `header.end` and `spline.begin` ... `spline.end`; the points, one `y z [weight]` row
//! per line, between `point.begin` and `point.end`, in the length unit given by
//! `units.len.f` (user length per metre: 1000 = mm; 1 = m when absent).
//!
//! Axis conventions: after SIMPACK's own processing steps (shift, bounds, `mirror.y`,
//! `mirror.z`) a profile has y towards the field side (a wheel's flange back at negative y)
//! and **z positive downwards** (into the rail; towards the flange tip, i.e. larger rolling
//! radius, for a wheel). This reader applies those steps in SIMPACK's order (shift, bounds,
//! mirror, units) and then turns z upwards, so e.g. the CONTACT benchmark's
//! `MBench_S1002_v3.prw` (raw y positive towards the flange back, `mirror.y = 1`) and
//! `MBench_UIC60_v3.prr` (`mirror.y = 0`, z down, origin at the crown) both come out in this
//! crate's conventions. `inversion` (point order) needs no action: validation sorts the order.
//! A non-zero `rotate` is rejected (its sign convention is not documented publicly);
//! `approx.smooth` is ignored (use [`super::smooth`]).

use super::raw::{parse_number, quoted, RawPoint};
use super::ProfileKind;
use crate::InputError;
use std::path::Path;

/// The processing settings of a SIMPACK profile file.
#[derive(Debug, Clone)]
struct Settings {
    body_type: Option<(usize, i64)>,
    unit_factor: f64,
    shift: (f64, f64),
    mirror_y: bool,
    mirror_z: bool,
    bound_y: (f64, f64),
    bound_z: (f64, f64),
    point_dist_min: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            body_type: None,
            unit_factor: 1.0,
            shift: (0.0, 0.0),
            mirror_y: false,
            mirror_z: false,
            bound_y: (1.0, 0.0),
            bound_z: (1.0, 0.0),
            point_dist_min: 0.0,
        }
    }
}

/// A point in the file's raw coordinates (user length unit).
#[derive(Debug, Clone, Copy)]
struct FilePoint {
    line: usize,
    y: f64,
    z: f64,
}

/// Rejects a `.prw` read as a rail or a `.prr` read as a wheel.
pub fn check_extension(source: &str, path: &Path, kind: ProfileKind) -> Result<(), InputError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let file_kind = match ext.to_ascii_lowercase().as_str() {
        "prw" => ProfileKind::Wheel,
        _ => ProfileKind::Rail,
    };
    if file_kind != kind {
        return Err(InputError::file(
            source,
            format!(
                "a .{ext} file holds a {file_kind:?} profile, but a {kind:?} profile is expected"
            ),
        ));
    }
    Ok(())
}

/// The points of a SIMPACK profile, converted to metres and this crate's conventions.
pub fn read(text: &str, source: &str, kind: ProfileKind) -> Result<Vec<RawPoint>, InputError> {
    let (settings, points) = parse(text, source)?;
    if let Some((line, t)) = settings.body_type {
        let expected = if kind == ProfileKind::Rail { 0 } else { 1 };
        if t != expected {
            return Err(InputError::field(
                source,
                line,
                "type",
                t,
                format!("the file says 0 = rail, 1 = wheel, but a {kind:?} profile is expected"),
            ));
        }
    }
    Ok(convert(&settings, points))
}

/// Settings and raw points of the file.
fn parse(text: &str, source: &str) -> Result<(Settings, Vec<FilePoint>), InputError> {
    let mut settings = Settings::default();
    let mut points = Vec::new();
    let mut in_points = false;
    let mut saw_block = false;
    let mut in_header = false;
    let mut last_line = 0;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        last_line = line;
        let content = strip_comment(raw).trim();
        if content.is_empty() {
            continue;
        }
        if in_points {
            if content == "point.end" {
                in_points = false;
            } else {
                points.push(point_row(source, line, content)?);
            }
        } else if content == "header.begin" || content == "header.end" {
            in_header = content == "header.begin";
        } else if content == "point.begin" {
            in_points = true;
            saw_block = true;
        } else if let Some((key, value)) = content.split_once('=') {
            // `type` means the body (0 rail, 1 wheel) only in the header block.
            let key = match key.trim() {
                "type" if !in_header => continue,
                "type" => "header.type",
                k => k,
            };
            apply_setting(&mut settings, source, line, key, value.trim())?;
        }
    }
    if !saw_block {
        return Err(InputError::file(
            source,
            "no 'point.begin' ... 'point.end' block",
        ));
    }
    if in_points {
        return Err(InputError::field(
            source,
            last_line,
            "point.end",
            "missing",
            "the point block is not closed",
        ));
    }
    Ok((settings, points))
}

/// The line without its `!` comment (a `!` inside single quotes is text).
fn strip_comment(line: &str) -> &str {
    let mut in_quotes = false;
    for (i, c) in line.char_indices() {
        match c {
            '\'' => in_quotes = !in_quotes,
            '!' if !in_quotes => return &line[..i],
            _ => {}
        }
    }
    line
}

/// One `y z [weight]` row.
fn point_row(source: &str, line: usize, row: &str) -> Result<FilePoint, InputError> {
    let cells: Vec<&str> = row.split_whitespace().collect();
    if !(2..=3).contains(&cells.len()) {
        return Err(InputError::field(
            source,
            line,
            "point",
            quoted(row),
            format!(
                "expected 'y z' or 'y z weight', found {} values",
                cells.len()
            ),
        ));
    }
    let y = parse_number(source, line, "y", cells[0])?;
    let z = parse_number(source, line, "z", cells[1])?;
    if let Some(w) = cells.get(2) {
        parse_number(source, line, "weight", w)?;
    }
    Ok(FilePoint { line, y, z })
}

/// Stores the settings this reader uses; other keys (comments, file names, ...) are ignored.
fn apply_setting(
    s: &mut Settings,
    source: &str,
    line: usize,
    key: &str,
    value: &str,
) -> Result<(), InputError> {
    let number = || parse_number(source, line, key, value);
    let flag = || -> Result<bool, InputError> {
        let v = number()?;
        if v == 0.0 || v == 1.0 {
            Ok(v == 1.0)
        } else {
            Err(InputError::field(
                source,
                line,
                key,
                value,
                "expected 0 or 1",
            ))
        }
    };
    match key {
        "header.type" => {
            let v = parse_number(source, line, "type", value)?;
            if v != 0.0 && v != 1.0 {
                return Err(InputError::field(
                    source,
                    line,
                    "type",
                    value,
                    "expected 0 (rail) or 1 (wheel)",
                ));
            }
            s.body_type = Some((line, v as i64));
        }
        "units.len.f" => {
            let v = number()?;
            if v <= 0.0 {
                return Err(InputError::field(
                    source,
                    line,
                    key,
                    value,
                    "the length unit factor must be positive",
                ));
            }
            s.unit_factor = v;
        }
        "rotate" if number()? != 0.0 => {
            return Err(InputError::field(
                source,
                line,
                key,
                value,
                "profile rotation is not supported; rotate the points before reading",
            ));
        }
        "point.dist.min" => s.point_dist_min = number()?,
        "shift.y" => s.shift.0 = number()?,
        "shift.z" => s.shift.1 = number()?,
        "mirror.y" => s.mirror_y = flag()?,
        "mirror.z" => s.mirror_z = flag()?,
        "bound.y.min" => s.bound_y.0 = number()?,
        "bound.y.max" => s.bound_y.1 = number()?,
        "bound.z.min" => s.bound_z.0 = number()?,
        "bound.z.max" => s.bound_z.1 = number()?,
        _ => {}
    }
    Ok(())
}

/// SIMPACK's processing steps in its order (minimum point distance, shift, bounds, mirror,
/// units), then z turned upwards.
fn convert(s: &Settings, points: Vec<FilePoint>) -> Vec<RawPoint> {
    let within = |(lo, hi): (f64, f64), v: f64| lo >= hi || (lo..=hi).contains(&v);
    let mut kept: Vec<FilePoint> = Vec::with_capacity(points.len());
    for p in points {
        let far_enough = kept
            .last()
            .is_none_or(|q| (p.y - q.y).hypot(p.z - q.z) >= s.point_dist_min);
        if far_enough {
            kept.push(p);
        }
    }
    kept.into_iter()
        .map(|p| (p.line, p.y + s.shift.0, p.z + s.shift.1))
        .filter(|&(_, y, z)| within(s.bound_y, y) && within(s.bound_z, z))
        .map(|(line, y, z)| {
            let y = if s.mirror_y { -y } else { y };
            let z = if s.mirror_z { -z } else { z };
            RawPoint {
                line,
                y: y / s.unit_factor,
                z: -z / s.unit_factor,
            }
        })
        .collect()
}
