//! Unit-hypercube designs: where in `(0, 1)^d` the model is evaluated.
//!
//! This module owns the point sets of the sensitivity study: the scrambled
//! Sobol sequence ([`sobol`], with [`sobol_unscrambled`] for reference), Latin
//! hypercube samples ([`latin_hypercube`]), plain Monte Carlo samples
//! ([`monte_carlo`]), the tensor grid ([`full_grid`]), the [`Sampler`] choice
//! that names one of the random designs, and the [`SamplingError`] they report.
//!
//! Every design is a `Vec<Vec<f64>>` with one row per point and one column per
//! dimension, and every coordinate lies strictly inside `(0, 1)`, so that an
//! inverse CDF with unbounded support (a normal, say) never receives 0 or 1.

use super::rng::Rng;
use std::fmt;

/// The number of dimensions [`sobol`] supports (the size of the embedded table).
pub const SOBOL_MAX_DIMS: usize = JOE_KUO.len() + 1;

/// The most points [`sobol`] can produce: the sequence has 32-bit coordinates.
pub const SOBOL_MAX_POINTS: u64 = 1 << 32;

/// Why a design could not be produced.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SamplingError {
    /// A design with zero dimensions was requested.
    ZeroDimensions,
    /// More dimensions were requested than the generator supports.
    TooManyDimensions {
        /// Dimensions requested.
        requested: usize,
        /// Most dimensions supported.
        max: usize,
    },
    /// More points were requested than the generator supports.
    TooManyPoints {
        /// Points requested.
        requested: usize,
        /// Most points supported.
        max: u64,
    },
}

impl fmt::Display for SamplingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SamplingError::ZeroDimensions => write!(f, "a design needs at least one dimension"),
            SamplingError::TooManyDimensions { requested, max } => write!(
                f,
                "{requested} dimensions requested, but the generator supports at most {max}"
            ),
            SamplingError::TooManyPoints { requested, max } => write!(
                f,
                "{requested} points requested, but the generator supports at most {max}"
            ),
        }
    }
}

impl std::error::Error for SamplingError {}

/// A random unit-hypercube design, chosen by name (for example from a config file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sampler {
    /// Scrambled Sobol points ([`sobol`]); best with `n` a power of two.
    #[default]
    Sobol,
    /// Latin hypercube sampling ([`latin_hypercube`]).
    LatinHypercube,
    /// Independent uniform points ([`monte_carlo`]).
    MonteCarlo,
}

impl Sampler {
    /// Draws `n` points in `dims` dimensions with this design, reproducibly from `seed`.
    ///
    /// Errors when `dims` is 0, when `n·dims` coordinates could not be
    /// addressed, and for [`Sampler::Sobol`] when `dims` exceeds
    /// [`SOBOL_MAX_DIMS`] or `n` exceeds [`SOBOL_MAX_POINTS`].
    pub fn sample(self, n: usize, dims: usize, seed: u64) -> Result<Vec<Vec<f64>>, SamplingError> {
        // Refuse designs whose coordinates alone could not be addressed.
        let max_values = isize::MAX as usize / std::mem::size_of::<f64>();
        if dims > 0 && n > max_values / dims {
            return Err(SamplingError::TooManyPoints {
                requested: n,
                max: (max_values / dims) as u64,
            });
        }
        match self {
            Sampler::Sobol => sobol(n, dims, seed),
            Sampler::LatinHypercube => {
                check_dims(dims)?;
                Ok(latin_hypercube(n, dims, seed))
            }
            Sampler::MonteCarlo => {
                check_dims(dims)?;
                Ok(monte_carlo(n, dims, seed))
            }
        }
    }
}

fn check_dims(dims: usize) -> Result<(), SamplingError> {
    if dims == 0 {
        Err(SamplingError::ZeroDimensions)
    } else {
        Ok(())
    }
}

fn check_sobol_dims(dims: usize) -> Result<(), SamplingError> {
    check_dims(dims)?;
    if dims > SOBOL_MAX_DIMS {
        return Err(SamplingError::TooManyDimensions {
            requested: dims,
            max: SOBOL_MAX_DIMS,
        });
    }
    Ok(())
}

/// The 32 direction numbers of Sobol dimension `dim` (0-based), as 32-bit
/// fractions: bit 31 is the coefficient of 2^-1. Column `k` of the generator
/// matrix is `v[k]`.
fn directions(dim: usize) -> [u32; 32] {
    let mut v = [0u32; 32];
    if dim == 0 {
        // The first dimension is the van der Corput sequence in base 2.
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 1u32 << (31 - k);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[dim - 1];
    let s = s as usize;
    for k in 0..s {
        v[k] = m[k] << (31 - k);
    }
    // Bratley & Fox's recurrence for the primitive polynomial
    // x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1, whose inner coefficients are
    // the bits of `a` (a_1 the most significant), as Joe & Kuo state it.
    for k in s..32 {
        let mut x = v[k - s] ^ (v[k - s] >> s);
        for j in 1..s {
            if (a >> (s - 1 - j)) & 1 == 1 {
                x ^= v[k - j];
            }
        }
        v[k] = x;
    }
    v
}

/// Scrambled Sobol points: `n` rows, `dims` columns, reproducible from `seed`.
///
/// The points are those of the Sobol sequence with Joe & Kuo's
/// `new-joe-kuo-6.21201` direction numbers (32-bit, Gray-code order, starting
/// from index 0), scrambled by Matoušek's random linear scramble (a random
/// lower-triangular binary matrix with unit diagonal per dimension) followed by
/// a random digital shift, both drawn from `seed`. Every seed, 0 included,
/// scrambles; use [`sobol_unscrambled`] for the plain sequence.
///
/// Each coordinate is reported as the centre of its cell of width 2^-32, so it
/// lies strictly inside `(0, 1)`. The scramble keeps the net structure: the
/// first 2^k points have exactly one point in each interval of width 2^-k in
/// every 1-D projection, so prefer `n` a power of two. The scramble of
/// dimension `j` does not depend on `dims`, so the first columns of a wider
/// design equal a narrower design with the same seed.
///
/// Errors when `dims` is 0 or above [`SOBOL_MAX_DIMS`], or when `n` is above
/// [`SOBOL_MAX_POINTS`]. `n == 0` gives an empty design.
pub fn sobol(n: usize, dims: usize, seed: u64) -> Result<Vec<Vec<f64>>, SamplingError> {
    check_sobol_dims(dims)?;
    if n as u64 > SOBOL_MAX_POINTS {
        return Err(SamplingError::TooManyPoints {
            requested: n,
            max: SOBOL_MAX_POINTS,
        });
    }
    let mut rng = Rng::new(seed);
    let mut rows = vec![vec![0.0; dims]; n];
    const SCALE: f64 = 1.0 / 4_294_967_296.0; // 2^-32
    for d in 0..dims {
        // Draw the scramble of this dimension: columns of the lower-triangular
        // matrix L (column p maps input digit p, bit 31 - p), then the shift.
        let mut columns = [0u32; 32];
        for (p, col) in columns.iter_mut().enumerate() {
            let diag = 1u32 << (31 - p);
            *col = diag | (rng.next_u32() & (diag - 1));
        }
        let shift = rng.next_u32();
        let v = directions(d);
        // Scrambling is linear, so it can be applied to the direction numbers:
        // L (v_a ^ v_b) = L v_a ^ L v_b.
        let mut sv = [0u32; 32];
        for (k, out) in sv.iter_mut().enumerate() {
            let mut acc = 0u32;
            for (p, col) in columns.iter().enumerate() {
                if (v[k] >> (31 - p)) & 1 == 1 {
                    acc ^= col;
                }
            }
            *out = acc;
        }
        let mut x = shift;
        for (i, row) in rows.iter_mut().enumerate() {
            if i > 0 {
                x ^= sv[(i as u64).trailing_zeros() as usize];
            }
            row[d] = (f64::from(x) + 0.5) * SCALE;
        }
    }
    Ok(rows)
}

/// The plain (unscrambled) Sobol sequence, for reference and testing.
///
/// Same direction numbers and Gray-code order as [`sobol`], but the origin
/// (index 0) is skipped, as in Joe & Kuo's own generator, so the first point is
/// `(0.5, 0.5, ...)`, then `(0.75, 0.25, ...)`, `(0.25, 0.75, ...)`. Values are
/// the exact dyadic fractions, all strictly inside `(0, 1)`. Because the origin
/// is skipped, prefixes of length 2^k are *not* nets; use [`sobol`] for studies.
///
/// Errors when `dims` is 0 or above [`SOBOL_MAX_DIMS`], or when `n` is at or
/// above [`SOBOL_MAX_POINTS`].
pub fn sobol_unscrambled(n: usize, dims: usize) -> Result<Vec<Vec<f64>>, SamplingError> {
    check_sobol_dims(dims)?;
    if n as u64 >= SOBOL_MAX_POINTS {
        return Err(SamplingError::TooManyPoints {
            requested: n,
            max: SOBOL_MAX_POINTS - 1,
        });
    }
    let mut rows = vec![vec![0.0; dims]; n];
    const SCALE: f64 = 1.0 / 4_294_967_296.0; // 2^-32
    for d in 0..dims {
        let v = directions(d);
        let mut x = 0u32;
        for (i, row) in rows.iter_mut().enumerate() {
            x ^= v[(i as u64 + 1).trailing_zeros() as usize];
            row[d] = f64::from(x) * SCALE;
        }
    }
    Ok(rows)
}

/// The largest `f64` below 1.
const ONE_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

/// Latin hypercube sample: `n` rows, `dims` columns, reproducible from `seed`.
///
/// In every dimension each of the `n` strata `[k/n, (k+1)/n)` holds exactly one
/// point; the strata are matched across dimensions by an independent random
/// permutation per dimension, and each point sits at a uniformly random
/// position inside its stratum (never on 0 or 1). `n == 0` or `dims == 0`
/// gives rows with nothing in them (no points, or `n` empty points).
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    let mut rows = vec![vec![0.0; dims]; n];
    let mut perm: Vec<usize> = (0..n).collect();
    let nf = n as f64;
    for d in 0..dims {
        rng.shuffle(&mut perm);
        for (row, &stratum) in rows.iter_mut().zip(&perm) {
            let u = rng.next_open_f64();
            row[d] = ((stratum as f64 + u) / nf).min(ONE_BELOW);
        }
    }
    rows
}

/// Independent uniform points strictly inside `(0, 1)^dims`, reproducible from `seed`.
pub fn monte_carlo(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| (0..dims).map(|_| rng.next_open_f64()).collect())
        .collect()
}

/// The number of points of `full_grid(levels)`: the product of the levels, or
/// `None` when it overflows `usize`.
pub fn grid_size(levels: &[usize]) -> Option<usize> {
    levels.iter().try_fold(1usize, |acc, &l| acc.checked_mul(l))
}

/// The tensor grid with `levels[j]` cell-centre points `(k + 0.5) / levels[j]`
/// in dimension `j`.
///
/// Rows are in row-major order: the first dimension varies slowest, the last
/// fastest. A dimension with one level sits at 0.5; a dimension with zero
/// levels makes the grid empty. An empty `levels` gives one zero-dimensional
/// point. When the number of points overflows `usize` (see [`grid_size`]) the
/// result is empty.
pub fn full_grid(levels: &[usize]) -> Vec<Vec<f64>> {
    let Some(total) = grid_size(levels) else {
        return Vec::new();
    };
    // Reserve modestly: a grid too large for memory fails when it is filled,
    // rather than on an impossible reservation.
    let mut rows = Vec::with_capacity(total.min(1 << 16));
    let mut index = vec![0usize; levels.len()];
    for _ in 0..total {
        rows.push(
            index
                .iter()
                .zip(levels)
                .map(|(&k, &l)| (k as f64 + 0.5) / l as f64)
                .collect(),
        );
        // Odometer increment, last dimension fastest.
        for j in (0..levels.len()).rev() {
            index[j] += 1;
            if index[j] < levels[j] {
                break;
            }
            index[j] = 0;
        }
    }
    rows
}

/// Joe & Kuo's Sobol direction-number parameters, file `new-joe-kuo-6.21201`
/// (S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
/// two-dimensional projections", SIAM J. Sci. Comput. 30, 2635-2654, 2008;
/// data from https://web.maths.unsw.edu.au/~fkuo/sobol/), for dimensions 2 to
/// 98 (dimension 1 needs none). Each entry is `(s, a, [m_1 .. m_s])`: the degree
/// of the primitive polynomial, its inner coefficients as bits, and the initial
/// direction integers.
///
/// The data carry this notice, reproduced as its licence requires:
///
/// Copyright (c) 2008, Frances Y. Kuo and Stephen Joe
/// All rights reserved.
///
/// Redistribution and use in source and binary forms, with or without
/// modification, are permitted provided that the following conditions are met:
///
/// * Redistributions of source code must retain the above copyright notice,
///   this list of conditions and the following disclaimer.
/// * Redistributions in binary form must reproduce the above copyright notice,
///   this list of conditions and the following disclaimer in the documentation
///   and/or other materials provided with the distribution.
/// * Neither the names of the copyright holders nor the names of the
///   University of New South Wales and the University of Waikato and its
///   contributors may be used to endorse or promote products derived from this
///   software without specific prior written permission.
///
/// THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS "AS IS" AND ANY EXPRESS
/// OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED WARRANTIES
/// OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE DISCLAIMED. IN
/// NO EVENT SHALL THE COPYRIGHT HOLDERS BE LIABLE FOR ANY DIRECT, INDIRECT,
/// INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT
/// LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES; LOSS OF USE, DATA,
/// OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY THEORY OF
/// LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT (INCLUDING
/// NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS SOFTWARE,
/// EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.
#[rustfmt::skip]
const JOE_KUO: [(u32, u32, &[u32]); 97] = [
    (1, 0, &[1]), // dim 2
    (2, 1, &[1, 3]), // dim 3
    (3, 1, &[1, 3, 1]), // dim 4
    (3, 2, &[1, 1, 1]), // dim 5
    (4, 1, &[1, 1, 3, 3]), // dim 6
    (4, 4, &[1, 3, 5, 13]), // dim 7
    (5, 2, &[1, 1, 5, 5, 17]), // dim 8
    (5, 4, &[1, 1, 5, 5, 5]), // dim 9
    (5, 7, &[1, 1, 7, 11, 19]), // dim 10
    (5, 11, &[1, 1, 5, 1, 1]), // dim 11
    (5, 13, &[1, 1, 1, 3, 11]), // dim 12
    (5, 14, &[1, 3, 5, 5, 31]), // dim 13
    (6, 1, &[1, 3, 3, 9, 7, 49]), // dim 14
    (6, 13, &[1, 1, 1, 15, 21, 21]), // dim 15
    (6, 16, &[1, 3, 1, 13, 27, 49]), // dim 16
    (6, 19, &[1, 1, 1, 15, 7, 5]), // dim 17
    (6, 22, &[1, 3, 1, 15, 13, 25]), // dim 18
    (6, 25, &[1, 1, 5, 5, 19, 61]), // dim 19
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]), // dim 20
    (7, 4, &[1, 3, 7, 13, 13, 15, 69]), // dim 21
    (7, 7, &[1, 1, 3, 13, 7, 35, 63]), // dim 22
    (7, 8, &[1, 3, 5, 9, 1, 25, 53]), // dim 23
    (7, 14, &[1, 3, 1, 13, 9, 35, 107]), // dim 24
    (7, 19, &[1, 3, 1, 5, 27, 61, 31]), // dim 25
    (7, 21, &[1, 1, 5, 11, 19, 41, 61]), // dim 26
    (7, 28, &[1, 3, 5, 3, 3, 13, 69]), // dim 27
    (7, 31, &[1, 1, 7, 13, 1, 19, 1]), // dim 28
    (7, 32, &[1, 3, 7, 5, 13, 19, 59]), // dim 29
    (7, 37, &[1, 1, 3, 9, 25, 29, 41]), // dim 30
    (7, 41, &[1, 3, 5, 13, 23, 1, 55]), // dim 31
    (7, 42, &[1, 3, 7, 3, 13, 59, 17]), // dim 32
    (7, 50, &[1, 3, 1, 3, 5, 53, 69]), // dim 33
    (7, 55, &[1, 1, 5, 5, 23, 33, 13]), // dim 34
    (7, 56, &[1, 1, 7, 7, 1, 61, 123]), // dim 35
    (7, 59, &[1, 1, 7, 9, 13, 61, 49]), // dim 36
    (7, 62, &[1, 3, 3, 5, 3, 55, 33]), // dim 37
    (8, 14, &[1, 3, 1, 15, 31, 13, 49, 245]), // dim 38
    (8, 21, &[1, 3, 5, 15, 31, 59, 63, 97]), // dim 39
    (8, 22, &[1, 3, 1, 11, 11, 11, 77, 249]), // dim 40
    (8, 38, &[1, 3, 1, 11, 27, 43, 71, 9]), // dim 41
    (8, 47, &[1, 1, 7, 15, 21, 11, 81, 45]), // dim 42
    (8, 49, &[1, 3, 7, 3, 25, 31, 65, 79]), // dim 43
    (8, 50, &[1, 3, 1, 1, 19, 11, 3, 205]), // dim 44
    (8, 52, &[1, 1, 5, 9, 19, 21, 29, 157]), // dim 45
    (8, 56, &[1, 3, 7, 11, 1, 33, 89, 185]), // dim 46
    (8, 67, &[1, 3, 3, 3, 15, 9, 79, 71]), // dim 47
    (8, 70, &[1, 3, 7, 11, 15, 39, 119, 27]), // dim 48
    (8, 84, &[1, 1, 3, 1, 11, 31, 97, 225]), // dim 49
    (8, 97, &[1, 1, 1, 3, 23, 43, 57, 177]), // dim 50
    (8, 103, &[1, 3, 7, 7, 17, 17, 37, 71]), // dim 51
    (8, 115, &[1, 3, 1, 5, 27, 63, 123, 213]), // dim 52
    (8, 122, &[1, 1, 3, 5, 11, 43, 53, 133]), // dim 53
    (9, 8, &[1, 3, 5, 5, 29, 17, 47, 173, 479]), // dim 54
    (9, 13, &[1, 3, 3, 11, 3, 1, 109, 9, 69]), // dim 55
    (9, 16, &[1, 1, 1, 5, 17, 39, 23, 5, 343]), // dim 56
    (9, 22, &[1, 3, 1, 5, 25, 15, 31, 103, 499]), // dim 57
    (9, 25, &[1, 1, 1, 11, 11, 17, 63, 105, 183]), // dim 58
    (9, 44, &[1, 1, 5, 11, 9, 29, 97, 231, 363]), // dim 59
    (9, 47, &[1, 1, 5, 15, 19, 45, 41, 7, 383]), // dim 60
    (9, 52, &[1, 3, 7, 7, 31, 19, 83, 137, 221]), // dim 61
    (9, 55, &[1, 1, 1, 3, 23, 15, 111, 223, 83]), // dim 62
    (9, 59, &[1, 1, 5, 13, 31, 15, 55, 25, 161]), // dim 63
    (9, 62, &[1, 1, 3, 13, 25, 47, 39, 87, 257]), // dim 64
    (9, 67, &[1, 1, 1, 11, 21, 53, 125, 249, 293]), // dim 65
    (9, 74, &[1, 1, 7, 11, 11, 7, 57, 79, 323]), // dim 66
    (9, 81, &[1, 1, 5, 5, 17, 13, 81, 3, 131]), // dim 67
    (9, 82, &[1, 1, 7, 13, 23, 7, 65, 251, 475]), // dim 68
    (9, 87, &[1, 3, 5, 1, 9, 43, 3, 149, 11]), // dim 69
    (9, 91, &[1, 1, 3, 13, 31, 13, 13, 255, 487]), // dim 70
    (9, 94, &[1, 3, 3, 1, 5, 63, 89, 91, 127]), // dim 71
    (9, 103, &[1, 1, 3, 3, 1, 19, 123, 127, 237]), // dim 72
    (9, 104, &[1, 1, 5, 7, 23, 31, 37, 243, 289]), // dim 73
    (9, 109, &[1, 1, 5, 11, 17, 53, 117, 183, 491]), // dim 74
    (9, 122, &[1, 1, 1, 5, 1, 13, 13, 209, 345]), // dim 75
    (9, 124, &[1, 1, 3, 15, 1, 57, 115, 7, 33]), // dim 76
    (9, 137, &[1, 3, 1, 11, 7, 43, 81, 207, 175]), // dim 77
    (9, 138, &[1, 3, 1, 1, 15, 27, 63, 255, 49]), // dim 78
    (9, 143, &[1, 3, 5, 3, 27, 61, 105, 171, 305]), // dim 79
    (9, 145, &[1, 1, 5, 3, 1, 3, 57, 249, 149]), // dim 80
    (9, 152, &[1, 1, 3, 5, 5, 57, 15, 13, 159]), // dim 81
    (9, 157, &[1, 1, 1, 11, 7, 11, 105, 141, 225]), // dim 82
    (9, 167, &[1, 3, 3, 5, 27, 59, 121, 101, 271]), // dim 83
    (9, 173, &[1, 3, 5, 9, 11, 49, 51, 59, 115]), // dim 84
    (9, 176, &[1, 1, 7, 1, 23, 45, 125, 71, 419]), // dim 85
    (9, 181, &[1, 1, 3, 5, 23, 5, 105, 109, 75]), // dim 86
    (9, 182, &[1, 1, 7, 15, 7, 11, 67, 121, 453]), // dim 87
    (9, 185, &[1, 3, 7, 3, 9, 13, 31, 27, 449]), // dim 88
    (9, 191, &[1, 3, 1, 15, 19, 39, 39, 89, 15]), // dim 89
    (9, 194, &[1, 1, 1, 1, 1, 33, 73, 145, 379]), // dim 90
    (9, 199, &[1, 3, 1, 15, 15, 43, 29, 13, 483]), // dim 91
    (9, 218, &[1, 1, 7, 3, 19, 27, 85, 131, 431]), // dim 92
    (9, 220, &[1, 3, 3, 3, 5, 35, 23, 195, 349]), // dim 93
    (9, 227, &[1, 3, 3, 7, 9, 27, 39, 59, 297]), // dim 94
    (9, 229, &[1, 1, 3, 9, 11, 17, 13, 241, 157]), // dim 95
    (9, 230, &[1, 3, 7, 15, 25, 57, 33, 189, 213]), // dim 96
    (9, 234, &[1, 1, 7, 1, 9, 55, 73, 83, 217]), // dim 97
    (9, 236, &[1, 3, 3, 13, 19, 27, 23, 113, 249]), // dim 98
];

#[cfg(test)]
mod tests {
    use super::*;

    fn in_open_unit(rows: &[Vec<f64>]) -> bool {
        rows.iter().flatten().all(|&x| x > 0.0 && x < 1.0)
    }

    /// Every 1-D projection of `rows` has exactly one point per interval of width 1/m.
    fn stratified(rows: &[Vec<f64>], m: usize) -> bool {
        let dims = rows.first().map_or(0, Vec::len);
        (0..dims).all(|d| {
            let mut seen = vec![false; m];
            rows.iter().all(|r| {
                let cell = (r[d] * m as f64) as usize;
                cell < m && !std::mem::replace(&mut seen[cell], true)
            })
        })
    }

    #[test]
    fn unscrambled_matches_known_sequence() {
        // The start of the Sobol sequence in dimensions 1-3 (origin skipped).
        let expected = [
            [0.5, 0.5, 0.5],
            [0.75, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.375, 0.375, 0.625],
            [0.875, 0.875, 0.125],
            [0.625, 0.125, 0.875],
            [0.125, 0.625, 0.375],
        ];
        let pts = sobol_unscrambled(expected.len(), 3).unwrap();
        for (p, e) in pts.iter().zip(&expected) {
            assert_eq!(p.as_slice(), e.as_slice());
        }
        // Dimensions 1-2 alone give the same prefix.
        let pts2 = sobol_unscrambled(3, 2).unwrap();
        assert_eq!(
            pts2,
            vec![vec![0.5, 0.5], vec![0.75, 0.25], vec![0.25, 0.75]]
        );
        assert!(in_open_unit(
            &sobol_unscrambled(4096, SOBOL_MAX_DIMS).unwrap()
        ));
    }

    #[test]
    fn unscrambled_nets_with_origin_are_stratified() {
        // With the origin put back, the first 2^k points of every dimension hit
        // every interval of width 2^-k: each generator matrix is nonsingular.
        let k = 10;
        let mut pts = sobol_unscrambled((1 << k) - 1, SOBOL_MAX_DIMS).unwrap();
        pts.push(vec![0.0; SOBOL_MAX_DIMS]);
        assert!(stratified(&pts, 1 << k));
    }

    #[test]
    fn scrambled_is_reproducible_and_seed_dependent() {
        let a = sobol(256, 5, 11).unwrap();
        let b = sobol(256, 5, 11).unwrap();
        let c = sobol(256, 5, 12).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        for (ra, rc) in a.iter().zip(&c) {
            for (x, y) in ra.iter().zip(rc) {
                assert_ne!(x, y);
            }
        }
        // Seed 0 scrambles too.
        assert_ne!(sobol(8, 2, 0).unwrap()[1], vec![0.5, 0.5]);
        // Narrower designs are prefixes of wider ones.
        let wide = sobol(64, 8, 5).unwrap();
        let narrow = sobol(64, 3, 5).unwrap();
        for (w, n) in wide.iter().zip(&narrow) {
            assert_eq!(&w[..3], n.as_slice());
        }
    }

    #[test]
    fn scrambled_stays_inside_and_stratified() {
        for seed in [1u64, 2, 3, 0xDEAD_BEEF] {
            let pts = sobol(1 << 10, SOBOL_MAX_DIMS, seed).unwrap();
            assert!(in_open_unit(&pts));
            for k in 0..=10 {
                assert!(stratified(&pts[..1 << k], 1 << k), "seed {seed}, k {k}");
            }
        }
    }

    #[test]
    fn scrambled_first_two_dims_stay_a_0_2_net() {
        // Dimensions 1-2 form a (0,2)-sequence; the linear scramble and digital
        // shift keep it so: each elementary box of area 2^-k holds one point.
        let k = 8;
        let pts = sobol(1 << k, 2, 99).unwrap();
        for a in 0..=k {
            let (nx, ny) = (1usize << a, 1usize << (k - a));
            let mut count = vec![0u8; nx * ny];
            for p in &pts {
                let (i, j) = ((p[0] * nx as f64) as usize, (p[1] * ny as f64) as usize);
                count[i * ny + j] += 1;
            }
            assert!(count.iter().all(|&c| c == 1), "split {a}");
        }
    }

    #[test]
    fn sobol_errors() {
        assert_eq!(sobol(4, 0, 1), Err(SamplingError::ZeroDimensions));
        assert!(matches!(
            sobol(4, SOBOL_MAX_DIMS + 1, 1),
            Err(SamplingError::TooManyDimensions { .. })
        ));
        assert!(matches!(
            sobol_unscrambled(4, 0),
            Err(SamplingError::ZeroDimensions)
        ));
        assert!(sobol(0, 3, 1).unwrap().is_empty());
        assert!(!SamplingError::ZeroDimensions.to_string().is_empty());
        #[cfg(target_pointer_width = "64")]
        assert!(matches!(
            sobol((SOBOL_MAX_POINTS + 1) as usize, 1, 1),
            Err(SamplingError::TooManyPoints { .. })
        ));
    }

    #[test]
    fn latin_hypercube_is_stratified() {
        for n in [1usize, 2, 7, 100, 1000] {
            let pts = latin_hypercube(n, 6, n as u64);
            assert_eq!(pts.len(), n);
            assert!(pts.iter().all(|r| r.len() == 6));
            assert!(in_open_unit(&pts));
            assert!(stratified(&pts, n));
        }
        assert_eq!(latin_hypercube(50, 3, 4), latin_hypercube(50, 3, 4));
        assert_ne!(latin_hypercube(50, 3, 4), latin_hypercube(50, 3, 5));
        assert!(latin_hypercube(0, 3, 1).is_empty());
    }

    #[test]
    fn monte_carlo_and_sampler() {
        let pts = monte_carlo(500, 4, 9);
        assert_eq!(pts.len(), 500);
        assert!(in_open_unit(&pts));
        assert_eq!(
            Sampler::Sobol.sample(16, 3, 2).unwrap(),
            sobol(16, 3, 2).unwrap()
        );
        assert_eq!(
            Sampler::LatinHypercube.sample(16, 3, 2).unwrap(),
            latin_hypercube(16, 3, 2)
        );
        assert_eq!(
            Sampler::MonteCarlo.sample(16, 3, 2).unwrap(),
            monte_carlo(16, 3, 2)
        );
        assert_eq!(
            Sampler::MonteCarlo.sample(16, 0, 2),
            Err(SamplingError::ZeroDimensions)
        );
        assert!(matches!(
            Sampler::LatinHypercube.sample(4, usize::MAX, 2),
            Err(SamplingError::TooManyPoints { .. })
        ));
    }

    #[test]
    fn full_grid_size_and_order() {
        let g = full_grid(&[2, 3]);
        let expected: Vec<Vec<f64>> = [
            (0.25, 1.0),
            (0.25, 3.0),
            (0.25, 5.0),
            (0.75, 1.0),
            (0.75, 3.0),
            (0.75, 5.0),
        ]
        .iter()
        .map(|&(a, b)| vec![a, b / 6.0])
        .collect();
        assert_eq!(g, expected);
        assert_eq!(full_grid(&[4, 1, 5]).len(), 20);
        assert!(full_grid(&[4, 1, 5]).iter().all(|r| r[1] == 0.5));
        assert!(in_open_unit(&full_grid(&[3, 4, 2])));
        assert!(full_grid(&[3, 0]).is_empty());
        assert_eq!(full_grid(&[]), vec![Vec::<f64>::new()]);
        assert_eq!(grid_size(&[usize::MAX, 2]), None);
        assert!(full_grid(&[usize::MAX, 2]).is_empty());
    }
}
