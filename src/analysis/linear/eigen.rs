//! Eigenvalues of a real matrix and the modes they describe.
//!
//! An eigenvalue `lambda = sigma + i omega` of the Jacobian is a mode `exp(lambda t)`:
//! growth rate `sigma` (1/s), damped frequency `|omega| / 2 pi` (Hz), damping ratio
//! `zeta = -sigma / |lambda|` (1 = critically damped, 0 = neutral, < 0 = growing).

use super::LinearError;
use nalgebra::{Complex, DMatrix, Schur};

/// Schur iterations allowed per matrix dimension before giving up.
const ITERATIONS_PER_DIM: usize = 200;

/// The eigenvalues of a square real matrix, sorted by real part (largest first), then by
/// imaginary part (largest first), so each conjugate pair is adjacent with `+i` first.
pub fn eigenvalues(matrix: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, LinearError> {
    let (rows, columns) = matrix.shape();
    if rows != columns || matrix.iter().any(|v| !v.is_finite()) {
        return Err(LinearError::BadMatrix { rows, columns });
    }
    let max_iterations = ITERATIONS_PER_DIM * rows.max(1);
    let schur = Schur::try_new(matrix.clone(), f64::EPSILON, max_iterations)
        .ok_or(LinearError::NoConvergence { dim: rows })?;
    let mut eigs: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    if eigs.iter().any(|e| !(e.re.is_finite() && e.im.is_finite())) {
        return Err(LinearError::NoConvergence { dim: rows });
    }
    eigs.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Ok(eigs)
}

/// The largest real part (growth rate, 1/s); `-inf` for no eigenvalues.
pub fn max_real_part(eigs: &[Complex<f64>]) -> f64 {
    eigs.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The largest real part among eigenvalues with `|Im| >= min_imag_rad_s` (oscillatory
/// modes), or `None` when there are none.
pub fn growth_rate(eigs: &[Complex<f64>], min_imag_rad_s: f64) -> Option<f64> {
    oscillatory(eigs, min_imag_rad_s)
        .map(|e| e.re)
        .reduce(f64::max)
}

/// One mode: its eigenvalue (with `Im >= 0`), damped frequency and damping ratio.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Mode {
    /// Serialised as `[re, im]` [1/s].
    #[serde(serialize_with = "complex_pair")]
    pub eigenvalue: Complex<f64>,
    /// `|Im lambda| / 2 pi`, Hz.
    pub frequency_hz: f64,
    /// `-Re lambda / |lambda|` (0 for `lambda = 0`).
    pub damping_ratio: f64,
}

impl Mode {
    /// The mode of eigenvalue `lambda` (or of its conjugate).
    pub fn of(lambda: Complex<f64>) -> Self {
        let eigenvalue = Complex::new(lambda.re, lambda.im.abs());
        let magnitude = lambda.norm();
        let damping_ratio = if magnitude > 0.0 {
            -lambda.re / magnitude
        } else {
            0.0
        };
        Self {
            eigenvalue,
            frequency_hz: lambda.im.abs() / std::f64::consts::TAU,
            damping_ratio,
        }
    }

    /// Growth rate `Re lambda`, 1/s.
    pub fn growth_rate(&self) -> f64 {
        self.eigenvalue.re
    }
}

/// The oscillatory mode with the smallest damping ratio (the least damped, or the fastest
/// growing in relative terms) among eigenvalues with `|Im| >= min_imag_rad_s`.
pub fn least_damped_oscillatory(eigs: &[Complex<f64>], min_imag_rad_s: f64) -> Option<Mode> {
    oscillatory(eigs, min_imag_rad_s)
        .map(|&e| Mode::of(e))
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
}

/// The oscillatory mode with the largest real part (the one whose crossing of the imaginary
/// axis is a Hopf bifurcation).
pub(super) fn fastest_growing_oscillatory(
    eigs: &[Complex<f64>],
    min_imag_rad_s: f64,
) -> Option<Mode> {
    oscillatory(eigs, min_imag_rad_s)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .map(|&e| Mode::of(e))
}

/// Eigenvalues with `Im >= min_imag_rad_s` (one of each conjugate pair; with a threshold of
/// 0, real eigenvalues too).
fn oscillatory(eigs: &[Complex<f64>], min_imag_rad_s: f64) -> impl Iterator<Item = &Complex<f64>> {
    eigs.iter().filter(move |e| e.im >= min_imag_rad_s)
}

/// A complex number as `[re, im]` (nalgebra's `Complex` has no serde form here).
fn complex_pair<S: serde::Serializer>(z: &Complex<f64>, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[z.re, z.im], s)
}

/// Complex numbers as a list of `[re, im]` pairs.
pub(crate) fn complex_pairs<S: serde::Serializer>(
    zs: &[Complex<f64>],
    s: S,
) -> Result<S::Ok, S::Error> {
    let pairs: Vec<[f64; 2]> = zs.iter().map(|z| [z.re, z.im]).collect();
    serde::Serialize::serialize(&pairs, s)
}
