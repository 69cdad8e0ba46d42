//! Input distributions of the uncertain parameters, and the normal-distribution
//! special functions they need.
//!
//! This module owns [`Distribution`], which maps a unit sample `u` from a
//! design in [`super::sampling`] to a parameter value through its inverse CDF
//! ([`Distribution::quantile`]), and the special functions behind it:
//! [`erfc`] (W. J. Cody's rational Chebyshev approximations), the standard
//! normal CDF [`normal_cdf`] and survival function [`normal_sf`], and its
//! inverse [`normal_quantile`] (M. J. Wichura's algorithm AS 241).

// The published coefficients below are kept digit for digit, beyond what an
// f64 holds, so that they can be checked against their sources.
#![allow(clippy::excessive_precision)]

use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// The smallest probability mass a [`Distribution::TruncatedNormal`] may keep
/// between its bounds; below it the truncation is treated as a mistake (for
/// example a standard deviation given in the wrong unit).
pub const MIN_TRUNCATED_MASS: f64 = 1e-10;

/// The distribution of one uncertain input parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// Normal with mean `mean` and standard deviation `sd`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// A normal `N(mean, sd²)` restricted to `[lo, hi]` and renormalised.
    ///
    /// `lo` may be `-inf` and `hi` may be `+inf` (one-sided truncation).
    TruncatedNormal {
        /// Mean of the parent normal (not of the truncated distribution).
        mean: f64,
        /// Standard deviation of the parent normal.
        sd: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// Equally likely values, picked by position in the list.
    Discrete(Vec<f64>),
}

impl Distribution {
    /// Checks the parameters: `lo < hi`, `sd > 0`, every value finite (the
    /// bounds of a truncated normal may be infinite), a non-empty list, and a
    /// truncation interval holding at least [`MIN_TRUNCATED_MASS`] of the
    /// parent normal's probability. Returns a sentence saying what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            Distribution::Uniform { lo, hi } => {
                if !lo.is_finite() || !hi.is_finite() {
                    return Err(format!("uniform bounds must be finite, got [{lo}, {hi}]"));
                }
                if lo >= hi {
                    return Err(format!("uniform needs lo < hi, got [{lo}, {hi}]"));
                }
                Ok(())
            }
            Distribution::Normal { mean, sd } => check_normal(*mean, *sd),
            Distribution::TruncatedNormal { mean, sd, lo, hi } => {
                check_normal(*mean, *sd)?;
                if lo.is_nan() || hi.is_nan() {
                    return Err("truncation bounds must not be NaN".to_string());
                }
                if lo >= hi {
                    return Err(format!("truncated normal needs lo < hi, got [{lo}, {hi}]"));
                }
                let t = Truncation::new(*mean, *sd, *lo, *hi);
                if t.mass.is_nan() || t.mass < MIN_TRUNCATED_MASS {
                    return Err(format!(
                        "the interval [{lo}, {hi}] holds only {:e} of the probability of \
                         N({mean}, {sd}²) (at least {MIN_TRUNCATED_MASS:e} is required)",
                        t.mass
                    ));
                }
                Ok(())
            }
            Distribution::Discrete(values) => {
                if values.is_empty() {
                    return Err("a discrete distribution needs at least one value".to_string());
                }
                if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                    return Err(format!("discrete values must be finite, got {v}"));
                }
                Ok(())
            }
        }
    }

    /// The inverse CDF: maps a unit sample `u` to a value of the distribution.
    ///
    /// `u` is clamped into `[0, 1]`; a NaN `u` gives NaN. For `u` strictly
    /// inside `(0, 1)` the result is finite and inside [`Distribution::support`].
    /// `Discrete` returns element `floor(u * len)` (the last one for `u = 1`),
    /// so a design's stratification carries over to the list positions. The
    /// result is meaningful only when [`Distribution::validate`] passes; with
    /// invalid parameters it may be NaN, but it never panics.
    pub fn quantile(&self, u: f64) -> f64 {
        if u.is_nan() {
            return f64::NAN;
        }
        let u = u.clamp(0.0, 1.0);
        match self {
            Distribution::Uniform { lo, hi } => within(lo + u * (hi - lo), *lo, *hi),
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(u),
            Distribution::TruncatedNormal { mean, sd, lo, hi } => {
                if lo.is_nan() || hi.is_nan() || lo >= hi {
                    return f64::NAN;
                }
                let z = Truncation::new(*mean, *sd, *lo, *hi).quantile(u);
                within(mean + sd * z, *lo, *hi)
            }
            Distribution::Discrete(values) => {
                if values.is_empty() {
                    return f64::NAN;
                }
                let k = ((u * values.len() as f64) as usize).min(values.len() - 1);
                values[k]
            }
        }
    }

    /// The mean of the distribution (NaN for an empty `Discrete`).
    pub fn mean(&self) -> f64 {
        match self {
            Distribution::Uniform { lo, hi } => 0.5 * (lo + hi),
            Distribution::Normal { mean, .. } => *mean,
            Distribution::TruncatedNormal { mean, sd, lo, hi } => {
                let a = (lo - mean) / sd;
                let b = (hi - mean) / sd;
                if (b - a) < 1e-4 {
                    // Narrow interval: the density is nearly linear across it,
                    // and the mean sits c·w²/12 (standardised) below the centre
                    // c towards the parent mean; the exact formula would cancel.
                    let (c, w) = (0.5 * (a + b), b - a);
                    return mean + sd * (c - c * w * w / 12.0);
                }
                let t = Truncation::new(*mean, *sd, *lo, *hi);
                mean + sd * (normal_pdf(a) - normal_pdf(b)) / t.mass
            }
            Distribution::Discrete(values) => values.iter().sum::<f64>() / values.len() as f64,
        }
    }

    /// The smallest and largest possible values: `(lo, hi)` for the bounded
    /// distributions, `(-inf, +inf)` for a normal, `(min, max)` of a discrete
    /// list (NaNs for an empty one).
    pub fn support(&self) -> (f64, f64) {
        match self {
            Distribution::Uniform { lo, hi } | Distribution::TruncatedNormal { lo, hi, .. } => {
                (*lo, *hi)
            }
            Distribution::Normal { .. } => (f64::NEG_INFINITY, f64::INFINITY),
            Distribution::Discrete(values) => {
                if values.is_empty() {
                    return (f64::NAN, f64::NAN);
                }
                values
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                        (lo.min(v), hi.max(v))
                    })
            }
        }
    }
}

/// `x` limited to `[lo, hi]`; unlike `f64::clamp` it never panics (NaN
/// bounds are ignored, inverted bounds give `hi`).
fn within(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}

fn check_normal(mean: f64, sd: f64) -> Result<(), String> {
    if !mean.is_finite() || !sd.is_finite() {
        return Err(format!(
            "normal mean and sd must be finite, got mean {mean}, sd {sd}"
        ));
    }
    if sd <= 0.0 {
        return Err(format!("normal sd must be positive, got {sd}"));
    }
    Ok(())
}

/// A truncation interval in standard units, with its probability mass computed
/// in whichever tail keeps precision.
struct Truncation {
    a: f64,
    b: f64,
    /// Both bounds above the mean: work with survival probabilities.
    upper: bool,
    /// `Φ(a)` (lower form) or `Q(a) = 1 - Φ(a)` (upper form).
    pa: f64,
    mass: f64,
}

impl Truncation {
    fn new(mean: f64, sd: f64, lo: f64, hi: f64) -> Self {
        let a = (lo - mean) / sd;
        let b = (hi - mean) / sd;
        if a > 0.0 {
            let (qa, qb) = (normal_sf(a), normal_sf(b));
            Truncation {
                a,
                b,
                upper: true,
                pa: qa,
                mass: qa - qb,
            }
        } else {
            let (pa, pb) = (normal_cdf(a), normal_cdf(b));
            Truncation {
                a,
                b,
                upper: false,
                pa,
                mass: pb - pa,
            }
        }
    }

    /// Standardised quantile `Φ⁻¹(Φ(a) + u (Φ(b) − Φ(a)))`, in the upper-tail
    /// form `−Φ⁻¹(Q(a) − u (Q(a) − Q(b)))` when both bounds are above the mean.
    fn quantile(&self, u: f64) -> f64 {
        let z = if self.upper {
            -normal_quantile(self.pa - u * self.mass)
        } else {
            normal_quantile(self.pa + u * self.mass)
        };
        within(z, self.a, self.b)
    }
}

/// The standard normal density `exp(−x²/2) / √(2π)`.
pub fn normal_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * PI).sqrt()
}

/// The standard normal CDF `Φ(x) = erfc(−x/√2) / 2`, accurate in relative
/// terms far into the lower tail (down to about `x = −37.5`, where it underflows).
pub fn normal_cdf(x: f64) -> f64 {
    normal_sf(-x)
}

/// The standard normal survival function `Q(x) = 1 − Φ(x) = erfc(x/√2) / 2`,
/// accurate in relative terms far into the upper tail.
///
/// The Gaussian factor `exp(−x²/2)` is evaluated from `x` itself, not from the
/// rounded `x/√2`, so the relative error stays near 1e-15 in the far tail.
pub fn normal_sf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let t = x * FRAC_1_SQRT_2;
    if t.abs() <= ERFC_SMALL || t.abs() >= ERFC_BIG {
        return 0.5 * erfc(t);
    }
    // exp(−x²/2) with x split into a multiple of 1/16 and the rest.
    let y = x.abs();
    let hi = (y * 16.0).trunc() / 16.0;
    let del = 0.5 * (y - hi) * (y + hi);
    let gauss = (-0.5 * hi * hi).exp() * (-del).exp();
    let tail = 0.5 * gauss * erfc_ratio(t.abs());
    if x < 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// Evaluates `c[0] + c[1] x + ... + c[n] x^n` by Horner's rule.
fn poly(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// The standard normal quantile `Φ⁻¹(p)` (inverse CDF).
///
/// Wichura's algorithm AS 241 (PPND16; M. J. Wichura, "The percentage points
/// of the normal distribution", Applied Statistics 37, 477-484, 1988), relative
/// accuracy about 1e-16. Returns `-inf` for `p <= 0`, `+inf` for `p >= 1`, NaN
/// for NaN. Small `p` are handled directly, so `−normal_quantile(q)` is the
/// accurate upper-tail quantile for small `q`.
pub fn normal_quantile(p: f64) -> f64 {
    // Coefficients of AS 241 (PPND16), lowest order first.
    const A: [f64; 8] = [
        3.387_132_872_796_366_608_0,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ];
    const B: [f64; 8] = [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083_0e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061_0e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561_0e3,
    ];
    const C: [f64; 8] = [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_90,
        5.769_497_221_460_691_405_50,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_70e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_40e-4,
    ];
    const D: [f64; 8] = [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_40,
        6.897_673_349_851_000_045_50e-1,
        1.481_039_764_274_800_745_90e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946_00e-4,
        1.050_750_071_644_416_843_24e-9,
    ];
    const E: [f64; 8] = [
        6.657_904_643_501_103_777_20,
        5.463_784_911_164_114_369_90,
        1.784_826_539_917_291_335_80,
        2.965_605_718_285_048_912_30e-1,
        2.653_218_952_657_612_309_30e-2,
        1.242_660_947_388_078_438_60e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    const F: [f64; 8] = [
        1.0,
        5.998_322_065_558_879_376_90e-1,
        1.369_298_809_227_358_053_10e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591_00e-4,
        1.846_318_317_510_054_681_80e-5,
        1.421_511_758_316_445_888_70e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
    if p.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180_625 - q * q;
        return q * poly(&A, r) / poly(&B, r);
    }
    // Distance into the nearer tail; 1 - p is exact here since p > 0.5.
    let tail = if q < 0.0 { p } else { 1.0 - p };
    let r = (-tail.ln()).sqrt();
    let z = if r <= 5.0 {
        let r = r - 1.6;
        poly(&C, r) / poly(&D, r)
    } else {
        let r = r - 5.0;
        poly(&E, r) / poly(&F, r)
    };
    if q < 0.0 {
        -z
    } else {
        z
    }
}

/// The complementary error function `erfc(x) = 1 − erf(x)`.
///
/// W. J. Cody's rational Chebyshev approximations ("Rational Chebyshev
/// approximations for the error function", Math. Comp. 23, 631-637, 1969, with
/// the coefficients of his SPECFUN routine CALERF), relative accuracy about
/// 1e-16 for `x` up to 26.5, where `erfc` underflows to 0. `exp(−x²)` is
/// evaluated in two parts so that the rounding of `x²` does not cost accuracy
/// in the tail.
pub fn erfc(x: f64) -> f64 {
    // CALERF's coefficients, lowest order first (published to 18 digits).
    // |x| <= 0.46875: erf(x) = x A(x²) / B(x²).
    const A: [f64; 5] = [
        3.209_377_589_138_469_47e3,
        3.774_852_376_853_020_21e2,
        1.138_641_541_510_501_56e2,
        3.161_123_743_870_565_60,
        1.857_777_061_846_031_53e-1,
    ];
    const B: [f64; 5] = [
        2.844_236_833_439_170_62e3,
        1.282_616_526_077_372_28e3,
        2.440_246_379_344_441_73e2,
        2.360_129_095_234_412_09e1,
        1.0,
    ];
    if x.is_nan() {
        return f64::NAN;
    }
    let y = x.abs();
    if y <= ERFC_SMALL {
        let z = y * y;
        return 1.0 - x * poly(&A, z) / poly(&B, z);
    }
    let tail = if y < ERFC_BIG {
        exp_minus_square(y) * erfc_ratio(y)
    } else {
        0.0
    };
    if x < 0.0 {
        2.0 - tail
    } else {
        tail
    }
}

/// Below this `|x|`, [`erfc`] is `1 − erf(x)` from a rational approximation of `erf`.
const ERFC_SMALL: f64 = 0.468_75;

/// From this `x` on, `erfc(x)` underflows and is returned as 0.
const ERFC_BIG: f64 = 26.543;

/// `erfc(y) · exp(y²)` for `ERFC_SMALL < y < ERFC_BIG` (Cody's CALERF).
fn erfc_ratio(y: f64) -> f64 {
    // y <= 4: erfc(y) = exp(-y²) C(y) / D(y).
    const C: [f64; 9] = [
        1.230_339_354_797_997_25e3,
        2.051_078_377_826_071_47e3,
        1.712_047_612_634_070_58e3,
        8.819_522_212_417_690_90e2,
        2.986_351_381_974_001_31e2,
        6.611_919_063_714_162_95e1,
        8.883_149_794_388_375_94,
        5.641_884_969_886_700_89e-1,
        2.153_115_354_744_038_46e-8,
    ];
    const D: [f64; 9] = [
        1.230_339_354_803_749_42e3,
        3.439_367_674_143_721_64e3,
        4.362_619_090_143_247_16e3,
        3.290_799_235_733_459_63e3,
        1.621_389_574_566_690_19e3,
        5.371_811_018_620_098_58e2,
        1.176_939_508_913_124_99e2,
        1.574_492_611_070_983_47e1,
        1.0,
    ];
    // y > 4: erfc(y) = exp(-y²)/y (1/√π + z P(z) / Q(z)), z = 1/y²
    // (P holds CALERF's coefficients negated).
    const P: [f64; 6] = [
        -6.587_491_615_298_378_03e-4,
        -1.608_378_514_874_227_66e-2,
        -1.257_817_261_112_292_46e-1,
        -3.603_448_999_498_044_39e-1,
        -3.053_266_349_612_323_44e-1,
        -1.631_538_713_730_209_78e-2,
    ];
    const Q: [f64; 6] = [
        2.335_204_976_268_691_85e-3,
        6.051_834_131_244_131_91e-2,
        5.279_051_029_514_284_12e-1,
        1.872_952_849_923_460_47,
        2.568_520_192_289_822_42,
        1.0,
    ];
    const FRAC_1_SQRT_PI: f64 = 5.641_895_835_477_562_869_5e-1;
    if y <= 4.0 {
        poly(&C, y) / poly(&D, y)
    } else {
        let z = 1.0 / (y * y);
        (FRAC_1_SQRT_PI + z * poly(&P, z) / poly(&Q, z)) / y
    }
}

/// `exp(−y²)` without the relative error `y²·ε` that rounding `y²` would
/// cause: `y` is split into a multiple of 1/16 (whose square is exact) and the
/// rest, as in Cody's CALERF.
fn exp_minus_square(y: f64) -> f64 {
    let hi = (y * 16.0).trunc() / 16.0;
    let del = (y - hi) * (y + hi);
    (-hi * hi).exp() * (-del).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        if a == b {
            0.0
        } else {
            ((a - b) / b).abs()
        }
    }

    #[test]
    fn erfc_matches_reference_values() {
        // Reference values from mpmath at 40 digits, at the exact binary value
        // of each argument.
        let cases = [
            (-3.0, 1.999_977_909_503_001_414_6),
            (-1.0, 1.842_700_792_949_714_869_3),
            (-0.3, 1.328_626_759_459_127_416_2),
            (0.0, 1.0),
            (1e-10, 0.999_999_999_887_162_083_29),
            (0.1, 0.887_537_083_981_715_101_6),
            (0.468_75, 0.507_386_526_782_062_008_41),
            (0.5, 0.479_500_122_186_953_462_32),
            (1.0, 0.157_299_207_050_285_130_66),
            (2.0, 0.004_677_734_981_047_265_837_9),
            (3.9, 3.479_224_859_723_176_712_9e-8),
            (4.0, 1.541_725_790_028_001_885_2e-8),
            (4.1, 6.700_027_654_084_918_441_7e-9),
            (6.0, 2.151_973_671_249_891_311_7e-17),
            (10.0, 2.088_487_583_762_544_757e-45),
            (20.0, 5.395_865_611_607_900_928_9e-176),
            (26.0, 5.663_192_408_856_142_846_5e-296),
        ];
        for (x, want) in cases {
            let got = erfc(x);
            assert!(rel(got, want) < 1e-15, "erfc({x}) = {got}, want {want}");
        }
        assert_eq!(erfc(30.0), 0.0);
        assert_eq!(erfc(-30.0), 2.0);
        assert!(erfc(f64::NAN).is_nan());
        assert_eq!(erfc(f64::INFINITY), 0.0);
    }

    #[test]
    fn normal_tails_are_relatively_accurate() {
        // Φ(x) from mpmath at 40 digits; Q(−x) = Φ(x) by symmetry.
        let cases = [
            (-1.0, 0.158_655_253_931_457_051_41),
            (-5.0, 2.866_515_718_791_939_116_7e-7),
            (-10.0, 7.619_853_024_160_526_066e-24),
            (-20.0, 2.753_624_118_606_233_695_1e-89),
            (-30.0, 4.906_713_927_148_187_059_5e-198),
            (-37.0, 5.725_571_222_524_576_822_7e-300),
        ];
        for (x, want) in cases {
            assert!(
                rel(normal_cdf(x), want) < 2e-15,
                "Φ({x}) = {}",
                normal_cdf(x)
            );
            assert!(
                rel(normal_sf(-x), want) < 2e-15,
                "Q({}) = {}",
                -x,
                normal_sf(-x)
            );
        }
        assert_eq!(normal_cdf(0.0), 0.5);
        assert_eq!(normal_cdf(f64::INFINITY), 1.0);
        assert_eq!(normal_cdf(f64::NEG_INFINITY), 0.0);
        assert!(normal_cdf(f64::NAN).is_nan());
    }

    #[test]
    fn known_quantiles() {
        let cases = [
            (0.975, 1.959_963_984_540_054),
            (0.5, 0.0),
            (1e-10, -6.361_340_902_404_056_199_1),
            (0.3, -0.524_400_512_708_040_815_97),
            (0.999, 3.090_232_306_167_813_277_8),
        ];
        for (p, want) in cases {
            let got = normal_quantile(p);
            assert!(
                (got - want).abs() <= 1e-15 * want.abs().max(1.0),
                "Φ⁻¹({p}) = {got}"
            );
        }
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_quantile(1.0), f64::INFINITY);
        assert!(normal_quantile(f64::NAN).is_nan());
        // Far lower tail stays finite and monotone.
        assert!(normal_quantile(1e-300) < normal_quantile(1e-200));
        assert!((normal_cdf(1.959_963_984_540_054) - 0.975).abs() < 1e-15);
    }

    #[test]
    fn cdf_quantile_round_trip() {
        // p from 1e-12 to 1 - 1e-12, log-spaced towards both ends.
        let mut ps = Vec::new();
        for i in 0..=240 {
            let p = 10f64.powf(-12.0 + f64::from(i) * 11.7 / 240.0); // up to ~0.5
            ps.push(p);
            ps.push(1.0 - p);
        }
        for i in 1..1000 {
            ps.push(f64::from(i) / 1000.0);
        }
        let mut worst = 0.0f64;
        for p in ps {
            let back = normal_cdf(normal_quantile(p));
            let err = (back - p).abs();
            assert!(err <= 1e-14, "p = {p}: Φ(Φ⁻¹(p)) = {back}");
            worst = worst.max(err / p.min(1.0 - p));
        }
        // In the lower tail the round trip also holds in relative terms.
        assert!(worst < 1e-13, "worst relative round-trip error {worst}");
    }

    #[test]
    fn uniform_and_normal() {
        let u = Distribution::Uniform { lo: 2.0, hi: 6.0 };
        assert!(u.validate().is_ok());
        assert_eq!(u.quantile(0.25), 3.0);
        assert_eq!(u.quantile(-1.0), 2.0);
        assert_eq!(u.quantile(2.0), 6.0);
        assert_eq!(u.mean(), 4.0);
        assert_eq!(u.support(), (2.0, 6.0));
        assert!(u.quantile(f64::NAN).is_nan());
        assert!(Distribution::Uniform { lo: 1.0, hi: 1.0 }
            .validate()
            .is_err());
        assert!(Distribution::Uniform {
            lo: 0.0,
            hi: f64::INFINITY
        }
        .validate()
        .is_err());

        let n = Distribution::Normal {
            mean: 10.0,
            sd: 2.0,
        };
        assert!(n.validate().is_ok());
        assert!((n.quantile(0.975) - (10.0 + 2.0 * 1.959_963_984_540_054)).abs() < 1e-13);
        assert_eq!(n.quantile(0.5), 10.0);
        assert_eq!(n.mean(), 10.0);
        assert_eq!(n.support(), (f64::NEG_INFINITY, f64::INFINITY));
        assert!(Distribution::Normal { mean: 0.0, sd: 0.0 }
            .validate()
            .is_err());
        assert!(Distribution::Normal {
            mean: f64::NAN,
            sd: 1.0
        }
        .validate()
        .is_err());
        assert!(Distribution::Normal {
            mean: 0.0,
            sd: -1.0
        }
        .validate()
        .is_err());
    }

    #[test]
    fn truncated_normal_within_bounds() {
        let cases = [
            (0.0, 1.0, -1.0, 2.0),
            (0.0, 1.0, 0.0, f64::INFINITY),
            (0.0, 1.0, f64::NEG_INFINITY, -3.0),
            (0.0, 1.0, 5.0, 6.0),   // far upper tail: upper-tail form
            (0.0, 1.0, -6.0, -5.0), // far lower tail
            (0.0, 1.0, 6.2, f64::INFINITY),
            (100.0, 5.0, 101.0, 101.5),
        ];
        for (mean, sd, lo, hi) in cases {
            let d = Distribution::TruncatedNormal { mean, sd, lo, hi };
            assert!(d.validate().is_ok(), "{d:?}: {:?}", d.validate());
            let mut prev = f64::NEG_INFINITY;
            let m = 4000;
            let mut sum = 0.0;
            for k in 0..m {
                let u = (f64::from(k) + 0.5) / f64::from(m);
                let x = d.quantile(u);
                assert!(x.is_finite() && x >= lo && x <= hi, "{d:?} at {u}: {x}");
                assert!(x >= prev, "{d:?} not monotone at {u}");
                prev = x;
                sum += x;
            }
            // The midpoint-rule mean of the quantile function is the mean.
            let (s_lo, s_hi) = d.support();
            let width = (s_hi.min(mean + 40.0 * sd) - s_lo.max(mean - 40.0 * sd)).min(sd);
            assert!(
                (sum / f64::from(m) - d.mean()).abs() < 2e-3 * width,
                "{d:?}: mean {} vs {}",
                sum / f64::from(m),
                d.mean()
            );
            assert_eq!(d.support(), (lo, hi));
        }
        // The median of a far-tail truncation, from the survival function.
        let d = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            lo: 5.0,
            hi: 6.0,
        };
        let median = -normal_quantile(0.5 * (normal_sf(5.0) + normal_sf(6.0)));
        assert!((d.quantile(0.5) - median).abs() < 1e-12);
        assert!(d.quantile(0.5) > 5.0 && d.quantile(0.5) < 5.3);
        // Extremes map onto the bounds.
        assert_eq!(d.quantile(0.0), 5.0);
        assert_eq!(d.quantile(1.0), 6.0);
    }

    #[test]
    fn truncated_normal_mean_of_narrow_interval() {
        let d = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            lo: 1.0,
            hi: 1.0 + 1e-6,
        };
        let m = d.mean();
        assert!(m > 1.0 && m < 1.0 + 1e-6);
        assert!((m - (1.0 + 0.5e-6)).abs() < 1e-12);
        let wide = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            lo: -1.0,
            hi: 1.0,
        };
        assert!(wide.mean().abs() < 1e-15);
        let half = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            lo: 0.0,
            hi: f64::INFINITY,
        };
        assert!((half.mean() - (2.0 / PI).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn truncated_normal_validation() {
        let bad = [
            (0.0, 1.0, 1.0, 1.0),
            (0.0, 1.0, 2.0, 1.0),
            (0.0, 0.0, -1.0, 1.0),
            (0.0, 1.0, f64::NAN, 1.0),
            (0.0, 1.0, 8.0, 9.0),   // mass ~6e-16
            (0.0, 0.001, 0.5, 1.0), // sd in the wrong unit
            (1.0, 0.0, 1.0, 2.0),   // zero sd with the mean on a bound
            (f64::NAN, 1.0, 0.0, 1.0),
        ];
        for (mean, sd, lo, hi) in bad {
            let d = Distribution::TruncatedNormal { mean, sd, lo, hi };
            assert!(d.validate().is_err(), "{d:?}");
            let _ = d.quantile(0.5); // must not panic
            let _ = d.mean();
        }
    }

    #[test]
    fn discrete() {
        let d = Distribution::Discrete(vec![3.0, 1.0, 2.0, 10.0]);
        assert!(d.validate().is_ok());
        assert_eq!(d.quantile(0.0), 3.0);
        assert_eq!(d.quantile(0.2499), 3.0);
        assert_eq!(d.quantile(0.25), 1.0);
        assert_eq!(d.quantile(0.6), 2.0);
        assert_eq!(d.quantile(0.99), 10.0);
        assert_eq!(d.quantile(1.0), 10.0);
        assert_eq!(d.mean(), 4.0);
        assert_eq!(d.support(), (1.0, 10.0));
        let empty = Distribution::Discrete(vec![]);
        assert!(empty.validate().is_err());
        assert!(empty.quantile(0.5).is_nan());
        assert!(empty.mean().is_nan());
        assert!(Distribution::Discrete(vec![1.0, f64::INFINITY])
            .validate()
            .is_err());
    }
}
