//! The linear critical speed: scan the speed range for the first speed at which the growth
//! rate of the oscillatory modes becomes >= 0, then bisect.
//!
//! **Which eigenvalues count.** Hunting starts as a Hopf bifurcation: a complex pair crosses
//! the imaginary axis. Only eigenvalues with `|Im| >= 2 pi * min_frequency_hz` are watched,
//! so rigid-body or constraint modes with (numerically) zero eigenvalues, whose finite-
//! difference real parts jitter around 0, cannot fake a crossing. The price: a real
//! eigenvalue crossing zero (a divergence, not hunting) is not detected unless
//! `min_frequency_hz` is set to 0, which includes real eigenvalues.
//!
//! **Direction.** The critical speed is a crossing from stable (growth < 0) to unstable
//! (growth >= 0). A system already unstable at `v_lo` has no critical speed in the range
//! until it has become stable again; use [`stability_scan`] to see the whole picture.
//!
//! **Speeds without a linearisation.** Where the Jacobian cannot be had at a speed (in a
//! sharp curve the stationary solution may not be found), the scan keeps that speed with
//! its reason ([`ScanPoint::failure`]) and goes on, and the critical speed is looked for
//! between neighbouring speeds that have one; only a range where no speed has one is an
//! error.

use super::eigen::{eigenvalues, fastest_growing_oscillatory, growth_rate, Mode};
use super::LinearError;
use nalgebra::{Complex, DMatrix};

/// Settings of the critical-speed search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalSpeedOptions {
    /// Modes below this damped frequency are ignored (see the module notes), Hz.
    pub min_frequency_hz: f64,
    /// The bisection stops when the bracket is this narrow, m/s.
    pub tolerance_mps: f64,
}

impl Default for CriticalSpeedOptions {
    fn default() -> Self {
        Self {
            min_frequency_hz: 0.01,
            tolerance_mps: 1e-3,
        }
    }
}

impl CriticalSpeedOptions {
    fn min_imag_rad_s(&self) -> f64 {
        std::f64::consts::TAU * self.min_frequency_hz
    }
}

/// The linear critical speed and the mode that goes unstable there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CriticalSpeed {
    /// Root of the growth rate, linearly interpolated inside the final bracket, m/s.
    pub v_c_mps: f64,
    /// The final bracket: stable at `.0`, unstable at `.1`, m/s.
    pub bracket_mps: (f64, f64),
    /// The fastest-growing oscillatory mode at `v_c_mps` (growth rate ~0).
    pub mode: Mode,
}

/// The eigenvalues at one speed of a scan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScanPoint {
    pub v_mps: f64,
    /// Sorted as by [`eigenvalues`]; serialised as `[re, im]` pairs [1/s].
    #[serde(serialize_with = "super::eigen::complex_pairs")]
    pub eigenvalues: Vec<Complex<f64>>,
    /// Largest real part of the watched oscillatory modes, 1/s (`None`: no such mode).
    pub growth_rate: Option<f64>,
    /// The fastest-growing watched oscillatory mode.
    pub mode: Option<Mode>,
    /// Why the speed has no eigenvalues (the Jacobian could not be had); `None` otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// Eigenvalues and growth rate at each of `speeds`; a speed whose Jacobian or eigenvalues
/// cannot be had keeps its reason in [`ScanPoint::failure`] (an error only when that is so
/// at every speed: the first speed's).
pub fn stability_scan<E, J>(
    mut jacobian_at: J,
    speeds: &[f64],
    opts: &CriticalSpeedOptions,
) -> Result<Vec<ScanPoint>, E>
where
    J: FnMut(f64) -> Result<DMatrix<f64>, E>,
    E: From<LinearError> + std::fmt::Display,
{
    let mut first_error = None;
    let mut points = Vec::with_capacity(speeds.len());
    for &v in speeds {
        match scan_point(&mut jacobian_at, v, opts) {
            Ok(point) => points.push(point),
            Err(e) => {
                points.push(ScanPoint {
                    v_mps: v,
                    eigenvalues: Vec::new(),
                    growth_rate: None,
                    mode: None,
                    failure: Some(e.to_string()),
                });
                first_error.get_or_insert(e);
            }
        }
    }
    match first_error {
        Some(e) if points.iter().all(|p| p.failure.is_some()) => Err(e),
        _ => Ok(points),
    }
}

fn scan_point<E, J>(
    jacobian_at: &mut J,
    v: f64,
    opts: &CriticalSpeedOptions,
) -> Result<ScanPoint, E>
where
    J: FnMut(f64) -> Result<DMatrix<f64>, E>,
    E: From<LinearError>,
{
    let eigs = eigenvalues(&jacobian_at(v)?)?;
    let min_imag = opts.min_imag_rad_s();
    Ok(ScanPoint {
        v_mps: v,
        growth_rate: growth_rate(&eigs, min_imag),
        mode: fastest_growing_oscillatory(&eigs, min_imag),
        eigenvalues: eigs,
        failure: None,
    })
}

/// The first speed in `[v_lo, v_hi]` at which the oscillatory growth rate of the Jacobian
/// `jacobian_at(v)` changes from < 0 to >= 0, found on the grid `v_lo + k * step` (and
/// `v_hi`) and refined by bisection to `opts.tolerance_mps`; `None` when there is no such
/// crossing in the range. A speed without watched modes counts as stable. A grid speed
/// without a Jacobian is skipped (a crossing is looked for between neighbours that have
/// one), a bisection speed without one ends the bisection on the bracket reached; an error
/// only when no grid speed has one (the first speed's).
pub fn critical_speed<E, J>(
    mut jacobian_at: J,
    v_lo: f64,
    v_hi: f64,
    step: f64,
    opts: &CriticalSpeedOptions,
) -> Result<Option<CriticalSpeed>, E>
where
    J: FnMut(f64) -> Result<DMatrix<f64>, E>,
    E: From<LinearError>,
{
    let grid = scan_grid(v_lo, v_hi, step, opts)?;
    let mut growth = |v: f64| -> Result<f64, E> {
        Ok(scan_point(&mut jacobian_at, v, opts)?
            .growth_rate
            .unwrap_or(f64::NEG_INFINITY))
    };
    let (mut first_error, mut analysed) = (None, false);
    let mut previous: Option<Sample> = None;
    for &v in &grid {
        let current = match growth(v) {
            Ok(g) => (v, g),
            Err(e) => {
                first_error.get_or_insert(e);
                previous = None;
                continue;
            }
        };
        analysed = true;
        match previous {
            Some(p) if p.1 < 0.0 && current.1 >= 0.0 => {
                let (lo, hi) = bisect(&mut growth, p, current, opts.tolerance_mps);
                let v_c = interpolated_root(lo, hi);
                let at_root = scan_point(&mut jacobian_at, v_c, opts).ok();
                let mode = match at_root.and_then(|p| p.mode) {
                    Some(mode) => mode,
                    None => scan_point(&mut jacobian_at, hi.0, opts)?
                        .mode
                        .ok_or(LinearError::NoMode { v: hi.0 })?,
                };
                return Ok(Some(CriticalSpeed {
                    v_c_mps: v_c,
                    bracket_mps: (lo.0, hi.0),
                    mode,
                }));
            }
            _ => previous = Some(current),
        }
    }
    match first_error {
        Some(e) if !analysed => Err(e),
        _ => Ok(None),
    }
}

/// The scan speeds `v_lo + k * step` below `v_hi`, then `v_hi`.
fn scan_grid(
    v_lo: f64,
    v_hi: f64,
    step: f64,
    opts: &CriticalSpeedOptions,
) -> Result<Vec<f64>, LinearError> {
    let bad = |field, value, reason| {
        Err(LinearError::InvalidScan {
            field,
            value,
            reason,
        })
    };
    if !(v_lo.is_finite() && v_lo > 0.0) {
        return bad("v_lo", v_lo, "must be finite and > 0");
    }
    if !(v_hi.is_finite() && v_hi > v_lo) {
        return bad("v_hi", v_hi, "must be finite and > v_lo");
    }
    if !(step.is_finite() && step > 0.0) {
        return bad("step", step, "must be finite and > 0");
    }
    if !(opts.tolerance_mps.is_finite() && opts.tolerance_mps > 0.0) {
        return bad(
            "tolerance_mps",
            opts.tolerance_mps,
            "must be finite and > 0",
        );
    }
    if !(opts.min_frequency_hz.is_finite() && opts.min_frequency_hz >= 0.0) {
        return bad(
            "min_frequency_hz",
            opts.min_frequency_hz,
            "must be finite and >= 0",
        );
    }
    let intervals = ((v_hi - v_lo) / step).ceil() as u64;
    let mut grid: Vec<f64> = (0..intervals).map(|k| v_lo + k as f64 * step).collect();
    grid.push(v_hi);
    Ok(grid)
}

/// A speed and its growth rate, (m/s, 1/s).
type Sample = (f64, f64);

/// Halves the bracket `(stable, unstable)` of `(v, growth)` pairs until it is `tolerance`
/// wide, or until a speed inside it has no growth rate (the bracket reached then).
fn bisect<E>(
    growth: &mut impl FnMut(f64) -> Result<f64, E>,
    mut stable: Sample,
    mut unstable: Sample,
    tolerance: f64,
) -> (Sample, Sample) {
    while unstable.0 - stable.0 > tolerance {
        let v = 0.5 * (stable.0 + unstable.0);
        let Ok(g) = growth(v) else {
            break;
        };
        if g < 0.0 {
            stable = (v, g);
        } else {
            unstable = (v, g);
        }
    }
    (stable, unstable)
}

/// The zero of the line through the bracket ends, or the midpoint when a growth rate is not
/// finite (a mode appearing inside the bracket).
fn interpolated_root(stable: Sample, unstable: Sample) -> f64 {
    let (v0, g0) = stable;
    let (v1, g1) = unstable;
    if g0.is_finite() && g1.is_finite() && g1 > g0 {
        (v0 - g0 * (v1 - v0) / (g1 - g0)).clamp(v0, v1)
    } else {
        0.5 * (v0 + v1)
    }
}
