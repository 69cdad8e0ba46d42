//! The strip integral of Kik and Piotrowski's displacement kernel ([`super::elastic`]): the
//! `1/r` influence of one strip's semi-elliptic pressure at a point of the patch. The
//! patch force needs one per loaded strip and secant step, so it is written to be cheap:
//! the closed-form part shares its square roots and logarithms between the strip's two
//! edges, and the bounded rest runs its 16-point rule in four independent lanes.

/// `∫_{s−w/2}^{s+w/2} ∫_{−L}^{L} sqrt(L² − x²) / sqrt(x² + t²) dx dt`: the strip's share of
/// the displacement kernel at lateral distance `s` from the point where it is evaluated.
/// Split as `L / r` (integrated in closed form over the strip, finite even through the
/// singular point) plus the bounded rest `(sqrt(L² − x²) − L) / r` (midpoint in `t`,
/// Gauss–Legendre in `x = L sin θ`).
pub(super) fn strip_kernel(l: f64, s: f64, w: f64) -> f64 {
    let singular = 2.0 * l * singular_difference(l, s - 0.5 * w, s + 0.5 * w);
    singular + w * l * bounded_rest(s.abs() / l)
}

/// `F(hi) − F(lo)` of the odd antiderivative of `asinh(L / |t|)`,
/// `F(t) = t asinh(L/|t|) + L asinh(t/L)`, with `asinh(x) = ln(x + sqrt(x² + 1))` written
/// on `ρ = sqrt(L² + t²)`: `|t| asinh(L/|t|) = |t| ln((L + ρ)/|t|)` and
/// `asinh(|t|/L) = ln((|t| + ρ)/L)`, whose two logarithms merge into one (one square root
/// per edge, three logarithms per strip; within ~2e-13 of the exact difference, where the
/// `ln(x + sqrt(x² + 1))` form it replaced lost up to 5e-10 on the narrow edge strips).
fn singular_difference(l: f64, lo: f64, hi: f64) -> f64 {
    // Per edge: |t| asinh(L/|t|) (zero at t = 0) and |t| + ρ.
    let edge = |t: f64| {
        let a = t.abs();
        let rho = (l * l + a * a).sqrt();
        // ln((L + ρ)/|t|) = ln_1p((L + ρ − |t|)/|t|), ρ − |t| = L²/(ρ + |t|): no digits lost
        // where L << |t|.
        let outer = if a > 0.0 {
            a * ((l + l * l / (rho + a)) / a).ln_1p()
        } else {
            0.0
        };
        (outer, a + rho)
    };
    let ((outer_lo, g_lo), (outer_hi, g_hi)) = (edge(lo), edge(hi));
    // L (sign(hi) asinh(|hi|/L) − sign(lo) asinh(|lo|/L)) as one logarithm.
    let ratio = if lo >= 0.0 {
        g_hi / g_lo
    } else if hi <= 0.0 {
        g_lo / g_hi
    } else {
        g_hi * g_lo / (l * l)
    };
    hi.signum() * outer_hi - lo.signum() * outer_lo + l * ratio.ln()
}

/// `∫_{−π/2}^{π/2} (cos²θ − cos θ) / sqrt(sin²θ + σ²) dθ` (16-point Gauss–Legendre on each
/// half; the integrand is bounded and even), summed in four lanes.
fn bounded_rest(sigma: f64) -> f64 {
    let sigma2 = sigma * sigma;
    let rule = half_angle_rule();
    let mut lanes = [0.0; 4];
    for (numerators, sin2) in rule
        .numerator
        .chunks_exact(4)
        .zip(rule.sin2.chunks_exact(4))
    {
        for j in 0..4 {
            lanes[j] += numerators[j] / (sin2[j] + sigma2).sqrt();
        }
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3])
}

/// The rule of [`bounded_rest`] on θ ∈ [0, π/2], doubled for the even integrand, per node:
/// the weight times cos²θ − cos θ, and sin²θ (computed once).
struct HalfAngleRule {
    numerator: [f64; 16],
    sin2: [f64; 16],
}

fn half_angle_rule() -> &'static HalfAngleRule {
    static RULE: std::sync::OnceLock<HalfAngleRule> = std::sync::OnceLock::new();
    RULE.get_or_init(|| {
        let half = 0.25 * std::f64::consts::PI;
        let node = |k: usize| {
            let (x, w) = GAUSS_16[k];
            let (sn, c) = (half * (1.0 + x)).sin_cos();
            (2.0 * half * w * (c * c - c), sn * sn)
        };
        HalfAngleRule {
            numerator: std::array::from_fn(|k| node(k).0),
            sin2: std::array::from_fn(|k| node(k).1),
        }
    })
}

/// Gauss–Legendre nodes and weights on [−1, 1], 16 points.
const GAUSS_16: [(f64, f64); 16] = [
    (-0.989_400_934_991_649_9, 0.027_152_459_411_754_1),
    (-0.944_575_023_073_232_6, 0.062_253_523_938_647_9),
    (-0.865_631_202_387_831_7, 0.095_158_511_682_492_8),
    (-0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (-0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (-0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (-0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (-0.095_012_509_837_637_4, 0.189_450_610_455_068_5),
    (0.095_012_509_837_637_4, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_8),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_9),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_1),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strip_kernel_matches_direct_quadrature_off_the_singularity() {
        // Far from the evaluation point the strip integral is ≈ w ∫ sqrt(L²−x²)/sqrt(x²+s²) dx.
        let (l, s, w) = (3e-3, 5e-3, 1e-5);
        let n = 200_000;
        let direct: f64 = (0..n)
            .map(|k| {
                let x = -l + (k as f64 + 0.5) * 2.0 * l / n as f64;
                (l * l - x * x).sqrt() / (x * x + s * s).sqrt() * 2.0 * l / n as f64
            })
            .sum::<f64>()
            * w;
        let ours = strip_kernel(l, s, w);
        assert!((ours / direct - 1.0).abs() < 1e-5, "{ours} vs {direct}");
    }

    /// The antiderivative with the library's careful `asinh`.
    fn antiderivative(l: f64, t: f64) -> f64 {
        if t == 0.0 {
            return 0.0;
        }
        let a = t.abs();
        t.signum() * (a * (l / a).asinh() + l * (a / l).asinh())
    }

    #[test]
    fn merged_logarithms_agree_with_the_antiderivative() {
        for s in [-9e-3, -2e-3, -5e-5, 0.0, 3e-5, 5e-5, 1e-3, 1.2e-2] {
            for w in [1e-4, 2e-5] {
                for l in [4e-3, 1e-6, 2e-2] {
                    let (lo, hi) = (s - 0.5 * w, s + 0.5 * w);
                    let reference = antiderivative(l, hi) - antiderivative(l, lo);
                    let ours = singular_difference(l, lo, hi);
                    // Within 3e-13 relative, or the rounding of the antiderivative's values
                    // (where the reference loses digits to their difference).
                    let scale = antiderivative(l, hi).abs().max(antiderivative(l, lo).abs());
                    assert!(
                        (ours - reference).abs() <= 1e-14 * scale + 3e-13 * reference.abs(),
                        "l {l} s {s} w {w}: {ours} vs {reference}"
                    );
                }
            }
        }
    }
}
