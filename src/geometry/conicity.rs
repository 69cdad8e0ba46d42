//! Equivalent conicity per EN 15302 by integrating the wheelset's non-linear kinematic
//! equation (Annex B method): the wavelength λ of the kinematic oscillation of amplitude ŷ
//! over a rolling-radius-difference function Δr(y), converted with Klingel's formula
//! `tan γe = (2π/λ)² e0 r0`.
//!
//! With `ψ² = (E − P(y)) / (e0 r0)`, `P(y) = ∫ Δr dy` from the equilibrium `Δr = 0`, the half
//! wavelength is `X = ∫ dy/ψ` between the turning points `y1 < y2` with `P(y1) = P(y2) = E` and
//! `y2 − y1 = 2ŷ`. The product `e0 r0` cancels, so `tan γe = (π / X')²` with
//! `X' = ∫ dy / sqrt(E − P)`. The substitution `y = ym + ŷ sin t` removes the turning-point
//! singularities; the integral is a midpoint rule in `t`. A purely conical Δr = 2λy gives λ
//! exactly.

/// Why the conicity cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConicityError {
    #[error("Δr(y) needs at least 3 samples on a strictly increasing y grid")]
    BadGrid,
    #[error("amplitude {0} m must be positive and finite")]
    BadAmplitude(f64),
    #[error("Δr(y) has no zero (no kinematic equilibrium) in the sampled range")]
    NoEquilibrium,
    #[error("amplitude {amplitude} m reaches beyond the sampled Δr range [{y_min}, {y_max}] m")]
    OutOfRange {
        amplitude: f64,
        y_min: f64,
        y_max: f64,
    },
    #[error("Δr(y) does not restore the wheelset towards equilibrium at amplitude {0} m")]
    NotRestoring(f64),
}

/// Piecewise-linear Δr(y) and its exact integral P(y) from the equilibrium.
struct Potential<'a> {
    y: &'a [f64],
    dr: &'a [f64],
    /// P at each sample, relative to P(y_eq) = 0.
    p: Vec<f64>,
}

impl<'a> Potential<'a> {
    fn new(y: &'a [f64], dr: &'a [f64]) -> Result<(Potential<'a>, f64), ConicityError> {
        let mut p = vec![0.0; y.len()];
        for i in 1..y.len() {
            p[i] = p[i - 1] + 0.5 * (dr[i - 1] + dr[i]) * (y[i] - y[i - 1]);
        }
        // Equilibrium: the sign change of Δr nearest to the centre of the range.
        let mid = 0.5 * (y[0] + y[y.len() - 1]);
        let y_eq = (1..y.len())
            .filter(|&i| dr[i - 1] <= 0.0 && dr[i] > 0.0)
            .map(|i| y[i - 1] + (y[i] - y[i - 1]) * (-dr[i - 1]) / (dr[i] - dr[i - 1]))
            .min_by(|a, b| (a - mid).abs().total_cmp(&(b - mid).abs()))
            .ok_or(ConicityError::NoEquilibrium)?;
        let mut pot = Potential { y, dr, p };
        let p_eq = pot.eval_raw(y_eq);
        pot.p.iter_mut().for_each(|v| *v -= p_eq);
        Ok((pot, y_eq))
    }

    fn eval_raw(&self, t: f64) -> f64 {
        let i = self
            .y
            .partition_point(|&k| k <= t)
            .clamp(1, self.y.len() - 1)
            - 1;
        let h = t - self.y[i];
        let slope = (self.dr[i + 1] - self.dr[i]) / (self.y[i + 1] - self.y[i]);
        self.p[i] + self.dr[i] * h + 0.5 * slope * h * h
    }

    /// Turning point on one side of the equilibrium: the first place, going outwards from
    /// `y_eq` towards `towards`, where P reaches `energy` (P need not be monotone).
    fn turning_point(&self, y_eq: f64, energy: f64, towards: f64) -> Option<f64> {
        let outward: Box<dyn Iterator<Item = f64>> = if towards > y_eq {
            Box::new(self.y.iter().copied().filter(|&v| v > y_eq))
        } else {
            Box::new(self.y.iter().rev().copied().filter(|&v| v < y_eq))
        };
        let mut inner = y_eq;
        for outer in outward {
            if self.eval_raw(outer) >= energy {
                let (mut a, mut b) = (inner, outer);
                for _ in 0..100 {
                    let m = 0.5 * (a + b);
                    if self.eval_raw(m) < energy {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return Some(0.5 * (a + b));
            }
            inner = outer;
        }
        None
    }
}

/// Number of midpoint nodes of the wavelength integral.
const NODES: usize = 2000;

/// Equivalent conicity tan γe for amplitude `amplitude` [m] from Δr(y) samples [m].
pub fn equivalent_conicity(
    y: &[f64],
    delta_r: &[f64],
    amplitude: f64,
) -> Result<f64, ConicityError> {
    if y.len() < 3 || y.len() != delta_r.len() || y.windows(2).any(|w| w[1] <= w[0]) {
        return Err(ConicityError::BadGrid);
    }
    if !(amplitude > 0.0 && amplitude.is_finite()) {
        return Err(ConicityError::BadAmplitude(amplitude));
    }
    let (pot, y_eq) = Potential::new(y, delta_r)?;
    let (y_min, y_max) = (y[0], y[y.len() - 1]);
    let out_of_range = ConicityError::OutOfRange {
        amplitude,
        y_min,
        y_max,
    };
    let width = |energy: f64| -> Option<(f64, f64)> {
        Some((
            pot.turning_point(y_eq, energy, y_min)?,
            pot.turning_point(y_eq, energy, y_max)?,
        ))
    };
    // Bracket the energy whose oscillation is 2ŷ wide, then bisect (the width grows with
    // the energy because the turning points are the first crossings).
    let (mut lo, mut hi) = (0.0, pot.eval_raw(y_min).min(pot.eval_raw(y_max)));
    match width(hi) {
        Some((a, b)) if b - a >= 2.0 * amplitude => {}
        _ => return Err(out_of_range),
    }
    if hi <= 0.0 {
        return Err(ConicityError::NotRestoring(amplitude));
    }
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        match width(m) {
            Some((a, b)) if b - a < 2.0 * amplitude => lo = m,
            _ => hi = m,
        }
    }
    let energy = 0.5 * (lo + hi);
    let (y1, y2) = width(energy).ok_or(out_of_range)?;
    let (ym, half) = (0.5 * (y1 + y2), 0.5 * (y2 - y1));
    let dt = std::f64::consts::PI / NODES as f64;
    let mut x = 0.0;
    for k in 0..NODES {
        let t = -std::f64::consts::FRAC_PI_2 + (k as f64 + 0.5) * dt;
        let depth = energy - pot.eval_raw(ym + half * t.sin());
        if depth <= 0.0 {
            return Err(ConicityError::NotRestoring(amplitude));
        }
        x += half * t.cos() / depth.sqrt() * dt;
    }
    Ok((std::f64::consts::PI / x).powi(2))
}

/// Δr(y) of `pair` at zero yaw on the grid `-y_max..=y_max` in steps `step` [m], marching out
/// from the centre so each roll solve starts from its neighbour.
pub fn delta_r_function(
    pair: &super::ContactPair,
    y_max: f64,
    step: f64,
) -> Result<(Vec<f64>, Vec<f64>), super::search::GeometryError> {
    let half = (y_max / step).round() as i64;
    let mut dr = vec![0.0; (2 * half + 1) as usize];
    for direction in [1i64, -1] {
        let mut roll = 0.0;
        for k in 0..=half {
            let i = half + direction * k;
            let solution = pair.solve(i as f64 * step - half as f64 * step, 0.0, roll)?;
            roll = solution.roll;
            dr[i as usize] = solution.delta_r();
        }
    }
    let y = (0..dr.len())
        .map(|i| (i as i64 - half) as f64 * step)
        .collect();
    Ok((y, dr))
}

/// One amplitude of a conicity table: tan γe, or why the function gives none there.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConicityRow {
    pub amplitude_m: f64,
    pub tan_gamma_e: Option<f64>,
    /// Why there is no tan γe at this amplitude (e.g. Δr does not change sign).
    pub error: Option<String>,
}

/// tan γe of the Δr(y) samples at each of `amplitudes` [m], one row each.
pub fn conicity_table(y: &[f64], delta_r: &[f64], amplitudes: &[f64]) -> Vec<ConicityRow> {
    amplitudes
        .iter()
        .map(|&a| match equivalent_conicity(y, delta_r, a) {
            Ok(c) => ConicityRow {
                amplitude_m: a,
                tan_gamma_e: Some(c),
                error: None,
            },
            Err(e) => ConicityRow {
                amplitude_m: a,
                tan_gamma_e: None,
                error: Some(e.to_string()),
            },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<f64> {
        (0..=200).map(|i| -0.01 + i as f64 * 1e-4).collect()
    }

    #[test]
    fn cone_gives_its_conicity_at_every_amplitude() {
        let y = grid();
        for lambda in [0.025, 0.15, 0.4] {
            let dr: Vec<f64> = y.iter().map(|v| 2.0 * lambda * v).collect();
            for a in [0.001, 0.003, 0.006] {
                let c = equivalent_conicity(&y, &dr, a).unwrap();
                assert!((c - lambda).abs() < 1e-6 * lambda, "{c} vs {lambda}");
            }
        }
    }

    #[test]
    fn offset_cone_is_shifted_not_changed() {
        let y = grid();
        let dr: Vec<f64> = y.iter().map(|v| 2.0 * 0.2 * (v - 0.001)).collect();
        let c = equivalent_conicity(&y, &dr, 0.003).unwrap();
        assert!((c - 0.2).abs() < 1e-6);
    }

    #[test]
    fn stiffening_profile_raises_conicity_with_amplitude() {
        let y = grid();
        let dr: Vec<f64> = y
            .iter()
            .map(|v| 2.0 * 0.1 * v + 400.0 * v * v * v)
            .collect();
        let small = equivalent_conicity(&y, &dr, 0.001).unwrap();
        let large = equivalent_conicity(&y, &dr, 0.006).unwrap();
        assert!(small > 0.1 && large > small);
    }

    #[test]
    fn errors_are_reported() {
        let y = grid();
        let dr: Vec<f64> = y.iter().map(|v| 0.3 * v).collect();
        assert!(matches!(
            equivalent_conicity(&y, &dr, 0.02),
            Err(ConicityError::OutOfRange { .. })
        ));
        assert_eq!(
            equivalent_conicity(&y, &dr, -1.0),
            Err(ConicityError::BadAmplitude(-1.0))
        );
        let flat = vec![0.001; y.len()];
        assert_eq!(
            equivalent_conicity(&y, &flat, 0.003),
            Err(ConicityError::NoEquilibrium)
        );
        assert_eq!(
            equivalent_conicity(&y[..2], &dr[..2], 0.003),
            Err(ConicityError::BadGrid)
        );
    }
}
