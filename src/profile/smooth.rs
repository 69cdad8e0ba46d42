//! Smoothing of measured profiles: the cubic smoothing spline of Reinsch (Numer. Math. 10,
//! 1967), in the penalised form of Green & Silverman ("Nonparametric Regression and
//! Generalized Linear Models", 1994, ch. 2), with a smoothing *length* as its parameter.
//!
//! The smoothed curve g minimises
//!
//! ```text
//!     sum_i w_i (z_i - g(y_i))^2  +  L^4 * integral g''(y)^2 dy
//! ```
//!
//! where `w_i` is the lateral interval each point stands for (half the distance between its
//! neighbours), so the first sum approximates `integral (z - g)^2 dy` whatever the point
//! spacing. For densely sampled data this acts as the filter `1 / (1 + (omega L)^4)` on
//! the Fourier components of z(y): undulations of wavelength much longer than `2 pi L` are
//! kept, much shorter ones (measurement noise) removed, and `L -> 0` gives back the
//! interpolating natural spline. Typical values for a measured profile: `L` = 0.5-3 mm.
//! The minimiser is a natural cubic spline with knots at the points; its second
//! derivatives solve a symmetric positive definite five-band system (solved here by a
//! banded LDL^T factorisation, O(n)).

use super::{Profile, Spline};
use crate::InputError;

/// The smoothing spline of `profile` for the smoothing length `length` [m] (see the module
/// doc); `length = 0` gives the interpolating spline.
pub fn smooth(profile: &Profile, length: f64) -> Result<Spline, InputError> {
    check_length(length)?;
    check_points(profile)?;
    let (g, m) = smoothing_values(&profile.y, &profile.z, length, 1.0);
    Ok(Spline {
        y: profile.y.clone(),
        z: g,
        m,
    })
}

/// A smoothing length must be finite and >= 0.
fn check_length(length: f64) -> Result<(), InputError> {
    if length.is_finite() && length >= 0.0 {
        Ok(())
    } else {
        Err(InputError::parameter(
            "smoothing length",
            length,
            "must be a finite length >= 0 [m]",
        ))
    }
}

/// A smoothed profile needs at least 3 points in strictly increasing y.
fn check_points(profile: &Profile) -> Result<(), InputError> {
    let (y, z) = (&profile.y, &profile.z);
    if y.len() < 3 || y.len() != z.len() || !y.windows(2).all(|w| w[1] > w[0]) {
        return Err(InputError::parameter(
            "profile",
            &profile.name,
            "smoothing needs at least 3 points in strictly increasing y",
        ));
    }
    Ok(())
}

/// The smoothing spline of the samples `v` at the strictly increasing abscissae `x`, with
/// smoothing length `length` and the two end points' weights multiplied by `end_weight` (1:
/// the plain spline; a large factor pins the curve to the end points): its values at `x`
/// and its second derivatives there (zero at both ends, the natural spline's).
fn smoothing_values(x: &[f64], v: &[f64], length: f64, end_weight: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let mut w = interval_weights(&h);
    w[0] *= end_weight;
    w[n - 1] *= end_weight;
    let alpha = length.powi(4);
    let gamma = solve_second_derivatives(&h, &w, v, alpha);
    let g: Vec<f64> = (0..n)
        .map(|r| v[r] - alpha / w[r] * q_times(&h, &gamma, r))
        .collect();
    let mut m = vec![0.0; n];
    m[1..n - 1].copy_from_slice(&gamma);
    (g, m)
}

/// Weight factor that pins the end points of an arc-length smoothing.
const END_WEIGHT: f64 = 1e8;

/// The profile smoothed along its **arc length**: with `s` the chord length along the points,
/// `y(s)` and `z(s)` are each smoothed with length `length` (the same penalised form, now
/// with weights and penalty in `s`), so the penalty is the curvature `∫ |r''(s)|² ds` of the
/// curve itself and every part of the profile is treated alike whatever its slope. Smoothing
/// `z(y)` instead penalises `z''(y)`, which is huge on a steep flange: there the spline
/// trades a small vertical error for a large lateral one and moves the flange (the S1002
/// flange tip moves by 0.13 mm at L = 1 mm, against 0.012 mm here). Both end points are kept
/// (pinned by large weights). `length = 0` returns the profile as it is.
/// An error when the smoothed points no longer have strictly increasing `y` (the length
/// folds the curve; a smaller one will do).
pub fn smooth_along_arc(profile: &Profile, length: f64) -> Result<Profile, InputError> {
    check_length(length)?;
    if length == 0.0 {
        return Ok(profile.clone());
    }
    check_points(profile)?;
    let (y, z) = (&profile.y, &profile.z);
    let mut s = vec![0.0; y.len()];
    for i in 1..y.len() {
        s[i] = s[i - 1] + (y[i] - y[i - 1]).hypot(z[i] - z[i - 1]);
    }
    // The end points stay where they are: the wheel is placed by its first point (the
    // flange back) and the rail's ends carry no contact; a free end would let the natural
    // spline pull them in (by 0.05 mm at L = 1 mm on S1002, 1.2 mm at 5 mm).
    let (ys, _) = smoothing_values(&s, y, length, END_WEIGHT);
    let (zs, _) = smoothing_values(&s, z, length, END_WEIGHT);
    if let Some(i) = (1..ys.len()).find(|&i| ys[i] <= ys[i - 1]) {
        return Err(InputError::parameter(
            "smoothing length",
            length,
            format!(
                "folds profile {} near y = {:.2} mm (the smoothed curve turns back); use a smaller length",
                profile.name,
                ys[i] * 1e3
            ),
        ));
    }
    Ok(Profile {
        y: ys,
        z: zs,
        name: format!("{} (smoothed along its arc, L = {length} m)", profile.name),
        ..profile.clone()
    })
}

/// The profile with its heights replaced by the smoothing spline's values at the points.
/// Its interpolating spline ([`Profile::spline`]) is exactly the smoothing spline (both are
/// the natural cubic spline through the same values).
pub fn smoothed_profile(profile: &Profile, length: f64) -> Result<Profile, InputError> {
    let s = smooth(profile, length)?;
    Ok(Profile {
        z: s.z,
        name: format!("{} (smoothed, L = {length} m)", profile.name),
        ..profile.clone()
    })
}

/// Lateral interval each point stands for (trapezoid weights).
fn interval_weights(h: &[f64]) -> Vec<f64> {
    let n = h.len() + 1;
    (0..n)
        .map(|r| {
            let left = if r > 0 { h[r - 1] } else { 0.0 };
            let right = if r < n - 1 { h[r] } else { 0.0 };
            0.5 * (left + right)
        })
        .collect()
}

/// Entry `(row r, column j)` of the n x (n-2) second-difference matrix Q of Green &
/// Silverman (column j belongs to the interior knot j + 1).
fn q(h: &[f64], r: usize, j: usize) -> f64 {
    match r.wrapping_sub(j) {
        0 => 1.0 / h[j],
        1 => -1.0 / h[j] - 1.0 / h[j + 1],
        2 => 1.0 / h[j + 1],
        _ => 0.0,
    }
}

/// Row `r` of `Q gamma`.
fn q_times(h: &[f64], gamma: &[f64], r: usize) -> f64 {
    let m = gamma.len();
    (r.saturating_sub(2)..=r.min(m - 1))
        .map(|j| q(h, r, j) * gamma[j])
        .sum()
}

/// Interior second derivatives: `(R + alpha Q^T W^-1 Q) gamma = Q^T z`.
fn solve_second_derivatives(h: &[f64], w: &[f64], z: &[f64], alpha: f64) -> Vec<f64> {
    let m = h.len() - 1;
    // Bands of the symmetric matrix: a0[j] = A[j][j], a1[j] = A[j][j+1], a2[j] = A[j][j+2].
    let qtwq =
        |j: usize, k: usize| -> f64 { (k..=j + 2).map(|r| q(h, r, j) * q(h, r, k) / w[r]).sum() };
    let a0: Vec<f64> = (0..m)
        .map(|j| (h[j] + h[j + 1]) / 3.0 + alpha * qtwq(j, j))
        .collect();
    let a1: Vec<f64> = (0..m.saturating_sub(1))
        .map(|j| h[j + 1] / 6.0 + alpha * qtwq(j, j + 1))
        .collect();
    let a2: Vec<f64> = (0..m.saturating_sub(2))
        .map(|j| alpha * qtwq(j, j + 2))
        .collect();
    let rhs: Vec<f64> = (0..m)
        .map(|j| (z[j + 2] - z[j + 1]) / h[j + 1] - (z[j + 1] - z[j]) / h[j])
        .collect();
    solve_pentadiagonal(&a0, &a1, &a2, &rhs)
}

/// Solves the symmetric positive definite five-band system by `L D L^T` (unit lower L).
fn solve_pentadiagonal(a0: &[f64], a1: &[f64], a2: &[f64], b: &[f64]) -> Vec<f64> {
    let m = a0.len();
    let (mut d, mut l1, mut l2) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    for i in 0..m {
        if i >= 2 {
            l2[i] = a2[i - 2] / d[i - 2];
        }
        if i >= 1 {
            let coupling = if i >= 2 {
                l2[i] * l1[i - 1] * d[i - 2]
            } else {
                0.0
            };
            l1[i] = (a1[i - 1] - coupling) / d[i - 1];
        }
        d[i] = a0[i];
        if i >= 1 {
            d[i] -= l1[i] * l1[i] * d[i - 1];
        }
        if i >= 2 {
            d[i] -= l2[i] * l2[i] * d[i - 2];
        }
    }
    let mut x = vec![0.0; m];
    for i in 0..m {
        let mut u = b[i];
        if i >= 1 {
            u -= l1[i] * x[i - 1];
        }
        if i >= 2 {
            u -= l2[i] * x[i - 2];
        }
        x[i] = u;
    }
    for (xi, di) in x.iter_mut().zip(&d) {
        *xi /= di;
    }
    for i in (0..m).rev() {
        if i + 1 < m {
            x[i] -= l1[i + 1] * x[i + 1];
        }
        if i + 2 < m {
            x[i] -= l2[i + 2] * x[i + 2];
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::ProfileKind;

    fn profile(y: Vec<f64>, z: Vec<f64>) -> Profile {
        Profile {
            name: "test".into(),
            kind: ProfileKind::Rail,
            y,
            z,
            built_in_inclination: 0.0,
        }
    }

    /// Deterministic uniform noise in [-1, 1] (a linear congruential generator).
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn pentadiagonal_solver_solves() {
        let a0 = [6.0, 7.0, 8.0, 7.0, 6.0];
        let a1 = [1.5, -1.0, 2.0, 0.5];
        let a2 = [0.5, 1.0, -0.5];
        let x = [1.0, -2.0, 3.0, 0.5, -1.0];
        let get = |i: usize, j: usize| match i.abs_diff(j) {
            0 => a0[i],
            1 => a1[i.min(j)],
            2 => a2[i.min(j)],
            _ => 0.0,
        };
        let b: Vec<f64> = (0..5)
            .map(|i| (0..5).map(|j| get(i, j) * x[j]).sum())
            .collect();
        let solved = solve_pentadiagonal(&a0, &a1, &a2, &b);
        for (s, e) in solved.iter().zip(x) {
            assert!((s - e).abs() < 1e-12, "{solved:?}");
        }
    }

    #[test]
    fn zero_length_is_interpolation() {
        let y: Vec<f64> = (0..40)
            .map(|i| i as f64 * 1e-3 + (i as f64).sin() * 2e-4)
            .collect();
        let z: Vec<f64> = y.iter().map(|t| (80.0 * t).cos() * 1e-3).collect();
        let p = profile(y, z);
        let s = smooth(&p, 0.0).unwrap();
        let i = p.spline();
        for k in 0..p.y.len() {
            assert_eq!(s.z[k], i.z[k]);
            assert!(
                (s.m[k] - i.m[k]).abs() < 1e-9 * (1.0 + i.m[k].abs()),
                "m[{k}]"
            );
        }
        // A tiny length stays close to interpolation too.
        let t = smooth(&p, 1e-6).unwrap();
        let worst = (t.z.iter().zip(&p.z))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{worst}");
    }

    #[test]
    fn a_straight_line_is_kept() {
        let y: Vec<f64> = (0..30).map(|i| (i * i) as f64 * 1e-4).collect();
        let z: Vec<f64> = y.iter().map(|t| 0.05 * t - 0.002).collect();
        let s = smooth(&profile(y, z.clone()), 0.01).unwrap();
        for (a, b) in s.z.iter().zip(&z) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(s.m.iter().all(|m| m.abs() < 1e-8));
    }

    #[test]
    fn noisy_circle_gives_its_curvature() {
        // R300 crown sampled every 0.1 mm over +-40 mm with +-5 um measurement noise.
        let radius = 0.3;
        let y: Vec<f64> = (0..=800).map(|i| -0.04 + i as f64 * 1e-4).collect();
        let e = noise(y.len(), 7);
        let z: Vec<f64> = (y.iter().zip(&e))
            .map(|(t, e)| (radius * radius - t * t).sqrt() - radius + 5e-6 * e)
            .collect();
        let p = profile(y, z);
        let raw = p.spline().curvature(0.0);
        let s = smooth(&p, 0.005).unwrap();
        let mut worst = 0.0f64;
        for k in -10..=10 {
            let t = k as f64 * 1e-3;
            let exact = -1.0 / radius * (1.0 - (t / radius).powi(2)).powf(-1.5);
            worst = worst.max((s.curvature(t) / exact - 1.0).abs());
        }
        println!(
            "noisy R300: relative curvature error {worst:.4}, raw spline curvature {raw:.1} 1/m"
        );
        assert!(
            worst < 0.03,
            "relative curvature error {worst} (raw spline: {raw})"
        );
        assert!(
            (raw * radius + 1.0).abs() > 0.5,
            "noise should spoil the raw curvature"
        );
    }

    #[test]
    fn smoothed_profile_interpolates_to_the_smoothing_spline() {
        let y: Vec<f64> = (0..50).map(|i| i as f64 * 5e-4).collect();
        let e = noise(50, 3);
        let z: Vec<f64> = (y.iter().zip(&e)).map(|(t, e)| t * t + 1e-5 * e).collect();
        let p = profile(y, z);
        let s = smooth(&p, 0.002).unwrap();
        let i = smoothed_profile(&p, 0.002).unwrap().spline();
        for t in [0.001, 0.0123, 0.02] {
            assert!((s.eval(t).z - i.eval(t).z).abs() < 1e-12);
            assert!((s.eval(t).d2z - i.eval(t).d2z).abs() < 1e-6);
        }
    }

    #[test]
    fn bad_lengths_are_rejected() {
        let p = profile((0..10).map(|i| i as f64).collect(), vec![0.0; 10]);
        for bad in [-1e-3, f64::NAN, f64::INFINITY] {
            let msg = smooth(&p, bad).unwrap_err().to_string();
            assert!(msg.contains("smoothing length"), "{msg}");
        }
    }

    /// Largest distance of the points of `smoothed` from the polyline of `original`, and
    /// the index of the point where it is.
    fn distance_from(original: &Profile, smoothed: &Profile) -> (f64, usize) {
        let mut worst = (0.0, 0);
        let (lo, hi) = (
            original.y[0] + 2e-3,
            original.y[original.y.len() - 1] - 2e-3,
        );
        for (k, (y, z)) in smoothed.y.iter().zip(&smoothed.z).enumerate() {
            if *y < lo || *y > hi {
                continue;
            }
            let mut best = f64::INFINITY;
            for i in 1..original.y.len() {
                let (ay, az) = (original.y[i - 1], original.z[i - 1]);
                let (dy, dz) = (original.y[i] - ay, original.z[i] - az);
                let t = (((y - ay) * dy + (z - az) * dz) / (dy * dy + dz * dz)).clamp(0.0, 1.0);
                best = best.min((y - ay - t * dy).hypot(z - az - t * dz));
            }
            if best > worst.0 {
                worst = (best, k);
            }
        }
        worst
    }

    /// S1002 at L = 1 mm, 2 mm away from the profile's ends: smoothing z(y) moves the
    /// curve by up to 0.13 mm (at the flange tip, y = -38 mm, where its slope turns fast),
    /// smoothing along the arc by 0.012 mm; the tread is kept by both.
    #[test]
    fn arc_length_smoothing_keeps_the_flange_shape() {
        let wheel = crate::profile::s1002::s1002();
        let by_height = smoothed_profile(&wheel, 1e-3).unwrap();
        let by_arc = smooth_along_arc(&wheel, 1e-3).unwrap();
        let (height, _) = distance_from(&wheel, &by_height);
        let (arc, at) = distance_from(&wheel, &by_arc);
        assert!(
            height > 1e-4,
            "z(y) smoothing moved the curve by {height} m"
        );
        assert!(
            arc < 2e-5 && arc < 0.2 * height,
            "arc smoothing moved it by {arc} m at y = {}",
            by_arc.y[at]
        );
        let tread = |p: &Profile| p.spline().eval(0.0).z;
        assert!((tread(&by_arc) - tread(&wheel)).abs() < 1e-5);
        // The end points, which place the wheel, stay where they are, even at L = 5 mm.
        let wide = smooth_along_arc(&wheel, 5e-3).unwrap();
        for (i, j) in [(0, 0), (wheel.y.len() - 1, wide.y.len() - 1)] {
            assert!(
                (wide.y[j] - wheel.y[i]).abs() < 1e-7,
                "{} vs {}",
                wide.y[j],
                wheel.y[i]
            );
            assert!((wide.z[j] - wheel.z[i]).abs() < 1e-7);
        }
    }

    #[test]
    fn arc_length_smoothing_removes_noise_and_keeps_a_circle() {
        // A circular arc of radius 0.3 m with 10 µm noise on z; y strictly increasing.
        let n = 400;
        let y: Vec<f64> = (0..n).map(|i| -0.04 + i as f64 * 2e-4).collect();
        let e = noise(n, 7);
        let exact = |t: f64| 0.3 - (0.09 - t * t).sqrt();
        let z: Vec<f64> = y
            .iter()
            .zip(&e)
            .map(|(t, e)| exact(*t) + 1e-5 * e)
            .collect();
        let p = profile(y, z);
        let s = smooth_along_arc(&p, 2e-3).unwrap();
        let worst =
            s.y.iter()
                .zip(&s.z)
                .skip(20)
                .take(n - 40)
                .map(|(t, z)| (z - exact(*t)).abs())
                .fold(0.0, f64::max);
        assert!(worst < 3e-6, "{worst}");
        assert_eq!(smooth_along_arc(&p, 0.0).unwrap(), p);
        assert!(smooth_along_arc(&p, -1.0).is_err());
    }
}
