//! Validation of points read from a file: enough points, finite values, plausible units,
//! a single-valued curve z(y) (no self-intersection, y strictly monotone) and, for wheels,
//! the flange on the negative-y side. Points given in decreasing y are reversed.
//!
//! Unit rule: every reader converts to metres using the unit its format prescribes (mm for
//! `.csv`/`.dat`, `units.len.f` for SIMPACK). A real wheel or rail profile spans 50-150 mm
//! laterally; the same numbers written in metres span 0.05-0.15 "mm", a factor 1000 less.
//! So a lateral extent under [`MIN_EXTENT`] (1 mm) means "these look like metres", and one
//! over [`MAX_EXTENT`] (1 m) means "these look like mm read as metres". Both limits are far
//! outside any usable profile and far inside the wrong-unit range.

use super::raw::RawPoint;
use super::{Profile, ProfileKind};
use crate::InputError;

/// Fewest points accepted in a profile.
pub const MIN_POINTS: usize = 10;
/// Smallest accepted lateral extent [m] (see the module doc).
pub const MIN_EXTENT: f64 = 1e-3;
/// Largest accepted lateral extent [m] (see the module doc).
pub const MAX_EXTENT: f64 = 1.0;

/// The validated profile from raw points (metres, our conventions).
pub fn profile_from_points(
    mut points: Vec<RawPoint>,
    source: &str,
    name: &str,
    kind: ProfileKind,
) -> Result<Profile, InputError> {
    check_count(&points, source)?;
    check_finite(&points, source)?;
    check_extent(&points, source)?;
    if points[points.len() - 1].y < points[0].y {
        points.reverse();
    }
    check_single_valued(&points, source)?;
    if kind == ProfileKind::Wheel {
        check_flange_side(&points, source)?;
    }
    Ok(Profile {
        name: name.to_string(),
        kind,
        y: points.iter().map(|p| p.y).collect(),
        z: points.iter().map(|p| p.z).collect(),
        built_in_inclination: 0.0,
    })
}

fn mm(v: f64) -> String {
    format!("{} mm", v * 1e3)
}

fn check_count(points: &[RawPoint], source: &str) -> Result<(), InputError> {
    match points.last() {
        None => Err(InputError::file(source, "no data points")),
        Some(last) if points.len() < MIN_POINTS => Err(InputError::field(
            source,
            last.line,
            "points",
            points.len(),
            format!("too few points (at least {MIN_POINTS} needed)"),
        )),
        Some(_) => Ok(()),
    }
}

/// Values finite after unit conversion (the readers reject NaN/inf text already; this
/// catches overflow from an extreme unit factor).
fn check_finite(points: &[RawPoint], source: &str) -> Result<(), InputError> {
    match points
        .iter()
        .find(|p| !(p.y.is_finite() && p.z.is_finite()))
    {
        Some(p) => Err(InputError::field(
            source,
            p.line,
            "y, z",
            format!("{} m, {} m", p.y, p.z),
            "not finite after unit conversion",
        )),
        None => Ok(()),
    }
}

fn check_extent(points: &[RawPoint], source: &str) -> Result<(), InputError> {
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        });
    let extent = hi - lo;
    let line = points[0].line;
    if extent < MIN_EXTENT {
        return Err(InputError::field(
            source,
            line,
            "lateral extent",
            mm(extent),
            "under 1 mm: the values look like metres, but this format expects mm \
             (SIMPACK files: check units.len.f)",
        ));
    }
    if extent > MAX_EXTENT {
        return Err(InputError::field(
            source,
            line,
            "lateral extent",
            mm(extent),
            "over 1 m: the values look like mm read as metres (SIMPACK files: check units.len.f)",
        ));
    }
    Ok(())
}

/// y strictly increasing; when it is not, a repeated y is reported first, then a crossing
/// of the polyline (the more telling error), else the first point where y turns back.
fn check_single_valued(points: &[RawPoint], source: &str) -> Result<(), InputError> {
    let Some(i) = (1..points.len()).find(|&i| points[i].y <= points[i - 1].y) else {
        return Ok(());
    };
    let (p, q) = (points[i], points[i - 1]);
    if p.y == q.y {
        let reason = format!("duplicate y (same as line {})", q.line);
        return Err(InputError::field(source, p.line, "y", mm(p.y), reason));
    }
    if let Some((a, b)) = first_crossing(points) {
        return Err(InputError::field(
            source,
            points[b].line,
            "y",
            mm(points[b].y),
            format!(
                "the profile crosses itself: the segment from line {} to line {} crosses \
                 the segment from line {} to line {}",
                points[b].line,
                points[b + 1].line,
                points[a].line,
                points[a + 1].line
            ),
        ));
    }
    let reason = format!(
        "y is not monotone: the previous point (line {}) has y = {}",
        q.line,
        mm(q.y)
    );
    Err(InputError::field(source, p.line, "y", mm(p.y), reason))
}

/// The first pair of non-adjacent polyline segments `(a, b)`, `a < b`, that intersect
/// (segment `k` runs from point `k` to point `k + 1`).
fn first_crossing(points: &[RawPoint]) -> Option<(usize, usize)> {
    let n = points.len();
    (2..n - 1).find_map(|b| {
        (0..b - 1)
            .find(|&a| segments_meet(points, a, b))
            .map(|a| (a, b))
    })
}

fn segments_meet(points: &[RawPoint], a: usize, b: usize) -> bool {
    let p = |k: usize| (points[k].y, points[k].z);
    let (p1, p2, q1, q2) = (p(a), p(a + 1), p(b), p(b + 1));
    let cross = |o: (f64, f64), s: (f64, f64), t: (f64, f64)| {
        (s.0 - o.0) * (t.1 - o.1) - (s.1 - o.1) * (t.0 - o.0)
    };
    let on_segment = |s: (f64, f64), e: (f64, f64), t: (f64, f64)| {
        t.0 >= s.0.min(e.0) && t.0 <= s.0.max(e.0) && t.1 >= s.1.min(e.1) && t.1 <= s.1.max(e.1)
    };
    let d1 = cross(q1, q2, p1);
    let d2 = cross(q1, q2, p2);
    let d3 = cross(p1, p2, q1);
    let d4 = cross(p1, p2, q2);
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

/// A wheel's lowest point (the flange tip) must lie at negative y (the flange side).
fn check_flange_side(points: &[RawPoint], source: &str) -> Result<(), InputError> {
    let lowest = points
        .iter()
        .min_by(|p, q| p.z.total_cmp(&q.z))
        .expect("checked non-empty");
    if lowest.y > 0.0 {
        return Err(InputError::field(
            source,
            lowest.line,
            "y",
            mm(lowest.y),
            "the wheel's lowest point (flange tip) is on the field side (y > 0): wheel \
             profiles need the flange at negative y and z up (check the sign conventions; \
             SIMPACK files: mirror.y)",
        ));
    }
    Ok(())
}
