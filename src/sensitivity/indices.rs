//! Variance-based global sensitivity indices (Sobol indices).
//!
//! This module owns the Saltelli sampling scheme ([`SaltelliDesign`]: which
//! points to run, in which order) and the estimation of first-order and total
//! Sobol indices from the outputs of those runs ([`sobol_indices`]), with
//! bootstrap confidence intervals ([`SobolIndices::with_bootstrap`]).
//!
//! The estimators are those recommended by Saltelli et al., "Variance based
//! sensitivity analysis of model output. Design and estimator for the total
//! sensitivity index", Computer Physics Communications 181 (2010) 259-270:
//! for the first-order index their `V_i = mean(f_B (f_ABi − f_A))`, and for the
//! total index Jansen's `mean((f_A − f_ABi)²) / 2` (M. J. W. Jansen, Computer
//! Physics Communications 117 (1999) 35-43), both divided by the variance of
//! the pooled `f_A` and `f_B` values.

use super::rng::Rng;
use super::sampling::{Sampler, SamplingError, SOBOL_MAX_DIMS};
use std::fmt;

/// Which of the Saltelli matrices a run belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// The base matrix `A`.
    A,
    /// The second matrix `B`.
    B,
    /// `AB_i`: `A` with column `i` (0-based) taken from `B`.
    AB(usize),
}

/// The radial (Saltelli) design for estimating Sobol indices of a model with
/// `dims` inputs from `n` base rows.
///
/// One design of `2·dims` dimensions supplies `A` (its first `dims` columns)
/// and `B` (its last `dims`). The flat list of runs is `A` (`n` rows), then `B`
/// (`n` rows), then `AB_1 .. AB_dims` (`n` rows each): `n·(dims + 2)` points in
/// all, every coordinate strictly inside `(0, 1)`. Map them through the input
/// distributions' quantile functions, run the model on each, and pass the
/// outputs in the same order to [`sobol_indices`].
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliDesign {
    n: usize,
    dims: usize,
    /// `n` rows of `2·dims` columns: `A` then `B`.
    base: Vec<Vec<f64>>,
}

impl SaltelliDesign {
    /// Builds the design from `n` points of a `2·dims`-dimensional `sampler`
    /// design drawn with `seed`.
    ///
    /// With [`Sampler::Sobol`], `n` should be a power of two, and `dims` may be
    /// at most half of [`SOBOL_MAX_DIMS`]. Errors when `dims` is 0, when the
    /// sampler cannot supply `2·dims` dimensions or `n` points, or when
    /// `n·(dims + 2)` overflows `usize`.
    pub fn new(n: usize, dims: usize, seed: u64, sampler: Sampler) -> Result<Self, SamplingError> {
        if dims == 0 {
            return Err(SamplingError::ZeroDimensions);
        }
        if sampler == Sampler::Sobol && dims > SOBOL_MAX_DIMS / 2 {
            return Err(SamplingError::TooManyDimensions {
                requested: dims,
                max: SOBOL_MAX_DIMS / 2,
            });
        }
        let fits = dims
            .checked_mul(2)
            .and_then(|_| dims.checked_add(2))
            .and_then(|b| b.checked_mul(n))
            .is_some();
        if !fits {
            return Err(SamplingError::TooManyPoints {
                requested: n,
                max: (usize::MAX / dims.saturating_add(2)) as u64,
            });
        }
        let base = sampler.sample(n, 2 * dims, seed)?;
        Ok(SaltelliDesign { n, dims, base })
    }

    /// The number of base rows `n`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The number of model inputs.
    pub fn dims(&self) -> usize {
        self.dims
    }

    /// The number of runs, `n·(dims + 2)`.
    pub fn len(&self) -> usize {
        self.n * (self.dims + 2)
    }

    /// Whether the design has no runs (`n == 0`).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// All runs in order (`A`, `B`, `AB_1`, .., `AB_dims`), one row per run.
    pub fn points(&self) -> Vec<Vec<f64>> {
        (0..self.len()).filter_map(|r| self.point(r)).collect()
    }

    /// Run `row` of the flat list, or `None` past the end.
    pub fn point(&self, row: usize) -> Option<Vec<f64>> {
        let (block, k) = self.locate(row)?;
        let base = &self.base[k];
        let d = self.dims;
        Some(match block {
            Block::A => base[..d].to_vec(),
            Block::B => base[d..].to_vec(),
            Block::AB(i) => {
                let mut p = base[..d].to_vec();
                p[i] = base[d + i];
                p
            }
        })
    }

    /// Position of row `k` of `A` in the flat list (`k`), or `None` if `k >= n`.
    pub fn row_a(&self, k: usize) -> Option<usize> {
        (k < self.n).then_some(k)
    }

    /// Position of row `k` of `B` in the flat list (`n + k`), or `None` if `k >= n`.
    pub fn row_b(&self, k: usize) -> Option<usize> {
        (k < self.n).then(|| self.n + k)
    }

    /// Position of row `k` of `AB_i` (`i` 0-based) in the flat list
    /// (`(2 + i)·n + k`), or `None` if `i >= dims` or `k >= n`.
    pub fn row_ab(&self, i: usize, k: usize) -> Option<usize> {
        (i < self.dims && k < self.n).then(|| (2 + i) * self.n + k)
    }

    /// The inverse of the `row_*` helpers: which block a flat row belongs to
    /// and its base row `k`, or `None` past the end.
    pub fn locate(&self, row: usize) -> Option<(Block, usize)> {
        if self.n == 0 || row >= self.len() {
            return None;
        }
        let (b, k) = (row / self.n, row % self.n);
        Some(match b {
            0 => (Block::A, k),
            1 => (Block::B, k),
            _ => (Block::AB(b - 2), k),
        })
    }
}

/// Why an index estimate is not available.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unavailable {
    /// The pooled `f_A`, `f_B` outputs do not vary (to within rounding), so the
    /// indices, which are fractions of that variance, are undefined.
    ZeroVariance,
    /// The outputs are so large that their variance overflows `f64`.
    Overflow,
    /// Fewer than two usable rows (after removing failed runs).
    TooFewRows {
        /// Rows usable for this estimate.
        rows: usize,
    },
}

impl fmt::Display for Unavailable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unavailable::ZeroVariance => write!(f, "the output variance is zero"),
            Unavailable::Overflow => write!(f, "the output variance overflows"),
            Unavailable::TooFewRows { rows } => {
                write!(f, "only {rows} usable rows (at least 2 are needed)")
            }
        }
    }
}

/// Why the indices could not be computed at all.
#[derive(Debug, Clone, PartialEq)]
pub enum SensitivityError {
    /// `outputs` does not have `n·(dims + 2)` entries.
    LengthMismatch {
        /// `n·(dims + 2)`, or `None` when that overflows.
        expected: Option<usize>,
        /// `outputs.len()`.
        got: usize,
    },
    /// `dims` is 0.
    ZeroDimensions,
    /// The bootstrap needs at least one resample.
    NoResamples,
    /// The confidence level must lie strictly between 0 and 1.
    InvalidConfidence(f64),
}

impl fmt::Display for SensitivityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SensitivityError::LengthMismatch {
                expected: Some(e),
                got,
            } => write!(f, "expected {e} outputs (n·(dims + 2)), got {got}"),
            SensitivityError::LengthMismatch {
                expected: None,
                got,
            } => write!(f, "n·(dims + 2) overflows; got {got} outputs"),
            SensitivityError::ZeroDimensions => write!(f, "the model needs at least one input"),
            SensitivityError::NoResamples => write!(f, "the bootstrap needs at least one resample"),
            SensitivityError::InvalidConfidence(c) => {
                write!(f, "confidence must lie strictly between 0 and 1, got {c}")
            }
        }
    }
}

impl std::error::Error for SensitivityError {}

/// One Sobol index estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct IndexEstimate {
    /// The estimate, or `None` (see `unavailable`). It is never NaN; sampling
    /// error can make it slightly negative or above 1.
    pub value: Option<f64>,
    /// Why `value` is `None`.
    pub unavailable: Option<Unavailable>,
    /// Base rows `k` that entered this estimate (rows with a failed run that
    /// this estimate needs are left out).
    pub rows_used: usize,
    /// Bootstrap percentile interval `(lower, upper)`, after
    /// [`SobolIndices::with_bootstrap`]; `None` before, or when fewer than two
    /// resamples gave a defined value.
    pub interval: Option<(f64, f64)>,
    /// Bootstrap resamples in which the index was defined.
    pub resamples_used: usize,
}

/// First-order and total Sobol indices of one model output.
#[derive(Debug, Clone, PartialEq)]
pub struct SobolIndices {
    /// Base rows `n` of the design.
    pub n: usize,
    /// Number of model inputs.
    pub dims: usize,
    /// Mean of the pooled `f_A`, `f_B` outputs (`None` when there are none).
    pub mean: Option<f64>,
    /// Variance (divisor: count) of the pooled `f_A`, `f_B` outputs.
    pub variance: Option<f64>,
    /// Number of `f_A` and `f_B` values pooled for `mean` and `variance`.
    pub variance_count: usize,
    /// First-order index `S_i` of each input.
    pub first_order: Vec<IndexEstimate>,
    /// Total index `ST_i` of each input.
    pub total: Vec<IndexEstimate>,
    /// The confidence level of the intervals, once bootstrapped.
    pub confidence: Option<f64>,
    /// The number of bootstrap resamples drawn (0 before bootstrapping).
    pub resamples: usize,
    outputs: Vec<Option<f64>>,
}

/// Estimates first-order and total Sobol indices from the outputs of a
/// [`SaltelliDesign`] run, in the design's order (`A`, `B`, `AB_1`, .., `AB_dims`).
///
/// With `f` centred by the pooled mean of `f_A` and `f_B` (which leaves the
/// indices unchanged but keeps the first-order estimator accurate when the
/// output has a large offset), and `V` the variance of the pooled `f_A`, `f_B`:
///
/// * `S_i = mean_k(f_B(k) · (f_ABi(k) − f_A(k))) / V` (Saltelli et al. 2010),
/// * `ST_i = mean_k((f_A(k) − f_ABi(k))²) / (2 V)` (Jansen 1999).
///
/// Missing outputs: an entry that is `None` (the simulation failed) or not
/// finite removes base row `k` from every estimate that uses it: `S_i` uses
/// only rows where `f_A`, `f_B` and `f_ABi` are all present, `ST_i` rows where
/// `f_A` and `f_ABi` are present, and `V` pools every present `f_A` and `f_B`
/// value. Each estimate reports its `rows_used`. When `V` is zero (to within
/// rounding) or an estimate has fewer than two rows, its value is `None` with
/// the reason in `unavailable`, never NaN.
///
/// Errors when `dims` is 0 or `outputs.len() != n·(dims + 2)`.
pub fn sobol_indices(
    outputs: &[Option<f64>],
    n: usize,
    dims: usize,
) -> Result<SobolIndices, SensitivityError> {
    if dims == 0 {
        return Err(SensitivityError::ZeroDimensions);
    }
    let expected = dims.checked_add(2).and_then(|b| b.checked_mul(n));
    if expected != Some(outputs.len()) {
        return Err(SensitivityError::LengthMismatch {
            expected,
            got: outputs.len(),
        });
    }
    let weights = vec![1u32; n];
    let raw = estimate(outputs, n, dims, &weights);
    let wrap = |(value, unavailable, rows_used): Raw| IndexEstimate {
        value,
        unavailable,
        rows_used,
        interval: None,
        resamples_used: 0,
    };
    Ok(SobolIndices {
        n,
        dims,
        mean: raw.mean,
        variance: raw.variance,
        variance_count: raw.variance_count,
        first_order: raw.first.into_iter().map(wrap).collect(),
        total: raw.total.into_iter().map(wrap).collect(),
        confidence: None,
        resamples: 0,
        outputs: outputs.to_vec(),
    })
}

impl SobolIndices {
    /// Adds bootstrap percentile confidence intervals to every `S_i` and `ST_i`.
    ///
    /// Each of `resamples` resamples draws `n` base rows with replacement
    /// (row `k` brings its `f_A`, `f_B` and every `f_ABi` along) and recomputes
    /// all indices, variance included, with the same missing-output rules; the
    /// interval is the `(1 − confidence)/2` and `(1 + confidence)/2` percentiles
    /// of the resampled values (linear interpolation between order statistics).
    /// Reproducible from `seed`. The bootstrap treats rows as independent, so
    /// with scrambled Sobol points it tends to overstate the uncertainty.
    ///
    /// Errors when `resamples` is 0 or `confidence` is not strictly inside `(0, 1)`.
    pub fn with_bootstrap(
        mut self,
        resamples: usize,
        confidence: f64,
        seed: u64,
    ) -> Result<Self, SensitivityError> {
        if resamples == 0 {
            return Err(SensitivityError::NoResamples);
        }
        if !(confidence > 0.0 && confidence < 1.0) {
            return Err(SensitivityError::InvalidConfidence(confidence));
        }
        let (n, d) = (self.n, self.dims);
        let mut rng = Rng::new(seed);
        let mut first: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); d];
        let mut total: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); d];
        let mut weights = vec![0u32; n];
        for _ in 0..resamples {
            weights.iter_mut().for_each(|w| *w = 0);
            for _ in 0..n {
                weights[rng.below(n)] += 1;
            }
            let raw = estimate(&self.outputs, n, d, &weights);
            for (acc, (v, _, _)) in first.iter_mut().zip(raw.first) {
                acc.extend(v);
            }
            for (acc, (v, _, _)) in total.iter_mut().zip(raw.total) {
                acc.extend(v);
            }
        }
        let lo_q = 0.5 * (1.0 - confidence);
        let hi_q = 0.5 * (1.0 + confidence);
        for (est, mut values) in self
            .first_order
            .iter_mut()
            .chain(self.total.iter_mut())
            .zip(first.into_iter().chain(total))
        {
            values.sort_unstable_by(f64::total_cmp);
            est.resamples_used = values.len();
            est.interval =
                (values.len() >= 2).then(|| (percentile(&values, lo_q), percentile(&values, hi_q)));
        }
        self.confidence = Some(confidence);
        self.resamples = resamples;
        Ok(self)
    }
}

/// Linear-interpolation percentile `q` of sorted, non-empty `values`.
fn percentile(values: &[f64], q: f64) -> f64 {
    let h = (values.len() - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(values.len() - 1);
    values[lo] + (h - lo as f64) * (values[hi] - values[lo])
}

/// `(value, unavailable, rows_used)` of one index.
type Raw = (Option<f64>, Option<Unavailable>, usize);

struct RawIndices {
    mean: Option<f64>,
    variance: Option<f64>,
    variance_count: usize,
    first: Vec<Raw>,
    total: Vec<Raw>,
}

/// The estimators, with base row `k` counted `weights[k]` times (all ones for
/// the plain estimate, bootstrap multiplicities for a resample).
fn estimate(y: &[Option<f64>], n: usize, d: usize, weights: &[u32]) -> RawIndices {
    let get = |r: usize| y[r].filter(|v| v.is_finite());
    // Pooled mean and variance of f_A and f_B (two passes for accuracy).
    let (mut count, mut sum, mut scale) = (0u64, 0.0f64, 0.0f64);
    for (k, &w) in weights.iter().enumerate() {
        if w == 0 {
            continue;
        }
        for v in [get(k), get(n + k)].into_iter().flatten() {
            count += u64::from(w);
            sum += f64::from(w) * v;
            scale = scale.max(v.abs());
        }
    }
    let unavailable_all = |why: Unavailable| RawIndices {
        mean: (count > 0).then(|| sum / count as f64),
        variance: None,
        variance_count: count as usize,
        first: vec![(None, Some(why), 0); d],
        total: vec![(None, Some(why), 0); d],
    };
    if count < 2 {
        return unavailable_all(Unavailable::TooFewRows {
            rows: count as usize,
        });
    }
    let mean = sum / count as f64;
    let mut ss = 0.0;
    for (k, &w) in weights.iter().enumerate() {
        for v in [get(k), get(n + k)].into_iter().flatten() {
            ss += f64::from(w) * (v - mean) * (v - mean);
        }
    }
    let variance = ss / count as f64;
    // Variation below a few ulps of the output's magnitude is rounding noise.
    let noise = 64.0 * f64::EPSILON * scale;
    if !variance.is_finite() {
        return unavailable_all(Unavailable::Overflow);
    }
    if variance <= noise * noise {
        let mut out = unavailable_all(Unavailable::ZeroVariance);
        out.variance = Some(variance);
        return out;
    }
    let mut first = Vec::with_capacity(d);
    let mut total = Vec::with_capacity(d);
    for i in 0..d {
        let (mut s_sum, mut s_w, mut s_rows) = (0.0, 0u64, 0usize);
        let (mut t_sum, mut t_w, mut t_rows) = (0.0, 0u64, 0usize);
        for (k, &w) in weights.iter().enumerate() {
            if w == 0 {
                continue;
            }
            let (Some(fa), Some(fab)) = (get(k), get((2 + i) * n + k)) else {
                continue;
            };
            let wf = f64::from(w);
            t_sum += wf * (fa - fab) * (fa - fab);
            t_w += u64::from(w);
            t_rows += 1;
            if let Some(fb) = get(n + k) {
                s_sum += wf * (fb - mean) * (fab - fa);
                s_w += u64::from(w);
                s_rows += 1;
            }
        }
        first.push(ratio(s_sum, s_w, s_rows, variance));
        total.push(ratio(0.5 * t_sum, t_w, t_rows, variance));
    }
    RawIndices {
        mean: Some(mean),
        variance: Some(variance),
        variance_count: count as usize,
        first,
        total,
    }
}

/// `(sum / weight) / variance`, or unavailable with fewer than two rows.
fn ratio(sum: f64, weight: u64, rows: usize, variance: f64) -> Raw {
    if weight < 2 {
        return (None, Some(Unavailable::TooFewRows { rows }), rows);
    }
    let v = sum / weight as f64 / variance;
    if v.is_finite() {
        (Some(v), None, rows)
    } else {
        (None, Some(Unavailable::Overflow), rows)
    }
}

#[cfg(test)]
mod tests {
    use super::super::sampling::sobol;
    use super::*;
    use std::f64::consts::PI;

    /// Ishigami function `sin x1 + a sin² x2 + b x3⁴ sin x1`, inputs on `[−π, π]`.
    fn ishigami(u: &[f64]) -> f64 {
        let x: Vec<f64> = u.iter().map(|&t| -PI + 2.0 * PI * t).collect();
        x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
    }

    /// Closed-form `(S, ST)` of the Ishigami function with `a = 7`, `b = 0.1`.
    fn ishigami_truth() -> ([f64; 3], [f64; 3]) {
        let (a, b) = (7.0f64, 0.1f64);
        let v = a * a / 8.0 + b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 18.0 + 0.5;
        let v1 = b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 50.0 + 0.5;
        let v2 = a * a / 8.0;
        let v13 = 8.0 * b * b * PI.powi(8) / 225.0;
        ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
    }

    fn run(design: &SaltelliDesign, f: impl Fn(&[f64]) -> f64) -> Vec<Option<f64>> {
        design.points().iter().map(|p| Some(f(p))).collect()
    }

    fn values(est: &[IndexEstimate]) -> Vec<f64> {
        est.iter().map(|e| e.value.unwrap()).collect()
    }

    #[test]
    fn design_layout_and_row_helpers() {
        let (n, d, seed) = (8, 3, 5);
        let design = SaltelliDesign::new(n, d, seed, Sampler::Sobol).unwrap();
        let base = sobol(n, 2 * d, seed).unwrap();
        let pts = design.points();
        assert_eq!(pts.len(), n * (d + 2));
        assert_eq!(design.len(), pts.len());
        assert!(!design.is_empty());
        assert!(pts.iter().flatten().all(|&x| x > 0.0 && x < 1.0));
        for k in 0..n {
            assert_eq!(pts[design.row_a(k).unwrap()], base[k][..d]);
            assert_eq!(pts[design.row_b(k).unwrap()], base[k][d..]);
            for i in 0..d {
                let mut expected = base[k][..d].to_vec();
                expected[i] = base[k][d + i];
                let row = design.row_ab(i, k).unwrap();
                assert_eq!(row, (2 + i) * n + k);
                assert_eq!(pts[row], expected);
                assert_eq!(design.locate(row), Some((Block::AB(i), k)));
            }
            assert_eq!(design.locate(k), Some((Block::A, k)));
            assert_eq!(design.locate(n + k), Some((Block::B, k)));
        }
        assert_eq!(design.row_a(n), None);
        assert_eq!(design.row_b(n), None);
        assert_eq!(design.row_ab(d, 0), None);
        assert_eq!(design.row_ab(0, n), None);
        assert_eq!(design.locate(design.len()), None);
        assert_eq!(design.point(design.len()), None);
        assert_eq!((design.n(), design.dims()), (n, d));
    }

    #[test]
    fn design_errors() {
        assert_eq!(
            SaltelliDesign::new(8, 0, 1, Sampler::Sobol),
            Err(SamplingError::ZeroDimensions)
        );
        assert!(matches!(
            SaltelliDesign::new(8, SOBOL_MAX_DIMS / 2 + 1, 1, Sampler::Sobol),
            Err(SamplingError::TooManyDimensions { .. })
        ));
        assert!(SaltelliDesign::new(8, SOBOL_MAX_DIMS / 2, 1, Sampler::Sobol).is_ok());
        assert!(SaltelliDesign::new(8, 60, 1, Sampler::LatinHypercube).is_ok());
        assert!(matches!(
            SaltelliDesign::new(usize::MAX / 2, 3, 1, Sampler::MonteCarlo),
            Err(SamplingError::TooManyPoints { .. })
        ));
        let empty = SaltelliDesign::new(0, 2, 1, Sampler::Sobol).unwrap();
        assert!(empty.is_empty() && empty.points().is_empty());
    }

    /// Ishigami with scrambled Sobol points at N = 4096 = 2^12 base rows
    /// (N·(d + 2) = 20480 runs) for seeds 1, 2 and 3: every index within ±0.02.
    ///
    /// 2^12 is the smallest power of two that passes robustly: at 2^11 seeds
    /// 1-3 pass (worst error 0.016) but about one seed in twenty fails (worst
    /// 0.024 over seeds 1-100); at 2^12 the worst error for seeds 1-3 is 0.0013
    /// and 99 of seeds 1-100 pass (worst 0.021); at 2^13 all 100 pass (worst
    /// 0.007). The 95% bootstrap intervals (1000 resamples) cover every true
    /// value for these seeds.
    #[test]
    fn ishigami_indices_and_bootstrap() {
        let (s_true, st_true) = ishigami_truth();
        // The closed forms quoted in the literature.
        for (got, want) in s_true.iter().zip([0.3139, 0.4424, 0.0]) {
            assert!((got - want).abs() < 5e-5);
        }
        for (got, want) in st_true.iter().zip([0.5576, 0.4424, 0.2437]) {
            assert!((got - want).abs() < 5e-5);
        }
        let n = 1 << 12;
        let mut worst = 0.0f64;
        for seed in 1..=3 {
            let design = SaltelliDesign::new(n, 3, seed, Sampler::Sobol).unwrap();
            let y = run(&design, ishigami);
            let r = sobol_indices(&y, n, 3)
                .unwrap()
                .with_bootstrap(1000, 0.95, seed)
                .unwrap();
            assert_eq!(r.variance_count, 2 * n);
            let est = r
                .first_order
                .iter()
                .zip(s_true)
                .chain(r.total.iter().zip(st_true));
            for (e, truth) in est {
                let v = e.value.unwrap();
                worst = worst.max((v - truth).abs());
                assert!((v - truth).abs() < 0.02, "seed {seed}: {v} vs {truth}");
                assert_eq!(e.rows_used, n);
                let (lo, hi) = e.interval.unwrap();
                assert!(lo <= v && v <= hi, "seed {seed}: {v} outside [{lo}, {hi}]");
                assert!(
                    lo <= truth && truth <= hi,
                    "seed {seed}: {truth} outside [{lo}, {hi}]"
                );
                assert_eq!(e.resamples_used, 1000);
            }
            assert_eq!((r.confidence, r.resamples), (Some(0.95), 1000));
        }
        assert!(worst < 0.005, "worst error {worst}");
    }

    #[test]
    fn missing_outputs_are_left_out_row_by_row() {
        let (s_true, st_true) = ishigami_truth();
        let (n, d) = (1 << 12, 3);
        let design = SaltelliDesign::new(n, d, 1, Sampler::Sobol).unwrap();
        let mut y = run(&design, ishigami);
        // Fail about 2% of the runs at random, and poison one with NaN.
        let mut rng = Rng::new(77);
        for v in y.iter_mut() {
            if rng.below(50) == 0 {
                *v = None;
            }
        }
        y[design.row_b(10).unwrap()] = Some(f64::NAN);
        let ok = |r: usize| y[r].is_some_and(f64::is_finite);
        let r = sobol_indices(&y, n, d).unwrap();
        let pooled = (0..n)
            .map(|k| usize::from(ok(k)) + usize::from(ok(n + k)))
            .sum::<usize>();
        assert_eq!(r.variance_count, pooled);
        assert!(pooled < 2 * n);
        for i in 0..d {
            let ab = |k: usize| design.row_ab(i, k).unwrap();
            let s_rows = (0..n).filter(|&k| ok(k) && ok(n + k) && ok(ab(k))).count();
            let t_rows = (0..n).filter(|&k| ok(k) && ok(ab(k))).count();
            assert_eq!(r.first_order[i].rows_used, s_rows);
            assert_eq!(r.total[i].rows_used, t_rows);
            assert!(s_rows < t_rows && t_rows < n);
            let (s, st) = (r.first_order[i].value.unwrap(), r.total[i].value.unwrap());
            assert!((s - s_true[i]).abs() < 0.03, "S{i} = {s}");
            assert!((st - st_true[i]).abs() < 0.03, "ST{i} = {st}");
        }
        let b = r.with_bootstrap(200, 0.9, 3).unwrap();
        assert!(b
            .first_order
            .iter()
            .chain(&b.total)
            .all(|e| e.interval.is_some()));
    }

    /// `f = Σ c_i x_i` with independent uniform inputs: `S_i = ST_i = c_i² / Σ c²`.
    /// A large constant offset checks that centring keeps `S_i` accurate.
    #[test]
    fn linear_function() {
        let c = [1.0, 2.0, 3.0, 0.5];
        let sum_sq: f64 = c.iter().map(|x| x * x).sum();
        let n = 1 << 10;
        for offset in [0.0, 1e6] {
            let design = SaltelliDesign::new(n, c.len(), 4, Sampler::Sobol).unwrap();
            let y = run(&design, |u| {
                offset + u.iter().zip(&c).map(|(x, ci)| ci * x).sum::<f64>()
            });
            let r = sobol_indices(&y, n, c.len()).unwrap();
            for (i, ci) in c.iter().enumerate() {
                let truth = ci * ci / sum_sq;
                let (s, st) = (values(&r.first_order)[i], values(&r.total)[i]);
                assert!(
                    (s - truth).abs() < 0.01,
                    "offset {offset}: S{i} = {s} vs {truth}"
                );
                assert!(
                    (st - truth).abs() < 0.01,
                    "offset {offset}: ST{i} = {st} vs {truth}"
                );
            }
        }
    }

    #[test]
    fn zero_variance_gives_none_not_nan() {
        let (n, d) = (64, 2);
        for value in [0.0, 3.25, 1e6 + 0.1] {
            let y = vec![Some(value); n * (d + 2)];
            let r = sobol_indices(&y, n, d)
                .unwrap()
                .with_bootstrap(50, 0.95, 1)
                .unwrap();
            for e in r.first_order.iter().chain(&r.total) {
                assert_eq!(e.value, None);
                assert_eq!(e.unavailable, Some(Unavailable::ZeroVariance));
                assert_eq!(e.interval, None);
            }
            assert!(r.variance.unwrap() < 1e-18 * (1.0 + value * value));
        }
        // All runs failed.
        let r = sobol_indices(&vec![None; n * (d + 2)], n, d).unwrap();
        assert_eq!(r.mean, None);
        assert!(matches!(
            r.total[0].unavailable,
            Some(Unavailable::TooFewRows { rows: 0 })
        ));
        assert!(!Unavailable::ZeroVariance.to_string().is_empty());
        // Outputs too large for their variance to be represented.
        let huge: Vec<Option<f64>> = (0..n * (d + 2))
            .map(|r| Some(if r % 2 == 0 { 1e300 } else { -1e300 }))
            .collect();
        let r = sobol_indices(&huge, n, d).unwrap();
        assert!(r
            .first_order
            .iter()
            .chain(&r.total)
            .all(|e| e.value.is_none() && e.unavailable == Some(Unavailable::Overflow)));
    }

    #[test]
    fn too_few_rows() {
        let r = sobol_indices(&[Some(1.0), Some(2.0), Some(1.5)], 1, 1).unwrap();
        assert!(r.variance.is_some());
        assert_eq!(
            r.first_order[0].unavailable,
            Some(Unavailable::TooFewRows { rows: 1 })
        );
        assert_eq!(r.first_order[0].value, None);
    }

    #[test]
    fn input_errors() {
        assert_eq!(
            sobol_indices(&[Some(1.0); 5], 2, 1).unwrap_err(),
            SensitivityError::LengthMismatch {
                expected: Some(6),
                got: 5
            }
        );
        assert_eq!(
            sobol_indices(&[], 0, 0).unwrap_err(),
            SensitivityError::ZeroDimensions
        );
        assert!(matches!(
            sobol_indices(&[], usize::MAX, 3).unwrap_err(),
            SensitivityError::LengthMismatch { expected: None, .. }
        ));
        let r = sobol_indices(&[Some(1.0), Some(2.0), Some(3.0)], 1, 1).unwrap();
        assert_eq!(
            r.clone().with_bootstrap(0, 0.9, 1).unwrap_err(),
            SensitivityError::NoResamples
        );
        for c in [0.0, 1.0, f64::NAN, -0.5] {
            assert!(matches!(
                r.clone().with_bootstrap(10, c, 1),
                Err(SensitivityError::InvalidConfidence(_))
            ));
        }
        assert!(!SensitivityError::NoResamples.to_string().is_empty());
        // Empty design: nothing to estimate, but no error and no panic.
        let e = sobol_indices(&[], 0, 2)
            .unwrap()
            .with_bootstrap(10, 0.9, 1)
            .unwrap();
        assert!(e
            .first_order
            .iter()
            .all(|x| x.value.is_none() && x.interval.is_none()));
    }

    #[test]
    fn bootstrap_is_reproducible() {
        let n = 256;
        let design = SaltelliDesign::new(n, 3, 9, Sampler::LatinHypercube).unwrap();
        let y = run(&design, ishigami);
        let r = sobol_indices(&y, n, 3).unwrap();
        let a = r.clone().with_bootstrap(100, 0.9, 5).unwrap();
        let b = r.clone().with_bootstrap(100, 0.9, 5).unwrap();
        let c = r.with_bootstrap(100, 0.9, 6).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
