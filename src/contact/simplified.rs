//! The GPU-ready FASTSIM kernel: Kalker's strip algorithm on a fixed grid of 8 strips, each
//! marched twice (10 and 20 cells) and Richardson-extrapolated. No allocation, no
//! data-dependent loop counts, selects instead of branches, only `+ - * /`, `sqrt` and
//! `max`; written once, generic over [`Real`], so the CPU f32 path runs exactly what the
//! WGSL shader (`shaders/fastsim.wgsl`) runs.
//!
//! Axes and signs: those of the [`contact`](super) module (forces of the rail on the wheel).
//!
//! # Model: the reference FASTSIM on a coarse grid
//! Same simplified theory and the same update as [`fastsim`](super::fastsim): stick slopes
//! `dp/dx = S = (xi/L1 - phi y/L3, eta/L2 + phi x/L3)`, parabolic traction bound, each strip
//! marched from the leading edge, the trial traction of a cell scaled back onto the bound
//! where it exceeds it. **Flexibility**: Kalker's three flexibilities enter as the three
//! coefficients of `S`, computed once per call - the same cost as one combined flexibility,
//! but the linear theory stays exact in every direction (a single creepage-weighted `L`
//! misses C11 or C22 by up to |C11 - C22|/C22, ~30% at a/b = 0.2).
//!
//! # Grid
//! * **Strips**: 4 Gauss-Legendre strips on each side of the line `xi/L1 - phi y/L3 = 0`
//!   where the longitudinal slip changes sign (with spin the strip forces jump across it;
//!   a fixed grid that straddles it misses the jump), each with its exact half-length
//!   `a sqrt(1 - y^2/b^2)`.
//! * **Cells**: `n` equal cells along each strip, the traction taken at the cell centres and
//!   integrated by the midpoint rule; the stick slope of each step is taken at the step's
//!   midpoint, so in full adhesion the centre tractions are exact, and so is the linear
//!   theory in xi and eta (tractions linear along the strip) whatever `n`. The linear spin
//!   traction is quadratic along the strip: the midpoint rule's `h^2` error, which the
//!   extrapolation below doubles, leaves the linear spin force 0.28% low.
//! * **Richardson extrapolation**: FASTSIM's error is first order in the cell length (where
//!   spin turns the rigid slip, the slip direction of a cell lags it by about half a cell),
//!   so each strip is marched with [`COARSE_CELLS`] and with [`FINE_CELLS`] = 2 x that and
//!   the strip integrals are combined as `2 I_fine - I_coarse`, which cancels the first
//!   order term. Against the 64 x 400 reference over the hunting range
//!   (`tests/contact.rs`): plain 8 x 12 cells 9.4% of mu N, 8 x 24 4.6%, 8 x 48 2.3%
//!   (first order); extrapolated 8/16 3.2%, **10/20 1.3%**, 12/24 1.2% (the strip rule's
//!   own error then dominates: 2.6% on the dense grid for every cell count).
//!
//! # Computation (what makes it fast; the WGSL twin does the same arithmetic)
//! * Dimensionless throughout: lengths in units of `a` (along x) and `b` (along y),
//!   tractions in units of the peak bound `2 mu N / (pi a b)` (floored at `1e-6 G`), the
//!   slopes scaled down together (direction kept) beyond a slip rate of [`SLOPE_CAP`]
//!   times saturation: every intermediate stays a normal f32.
//! * Struct of arrays, one lane per strip: every loop runs over the 8 strips with the same
//!   operations, which the compiler turns into one 8-wide (AVX) or two 4-wide (SSE2) vector
//!   operations; `max` is a compare and blend (WGSL `max`).
//! * Per cell and strip: about 20 operations, one square root and one division. The cells
//!   of a march form a dependency chain (each trial traction needs the previous traction);
//!   the two marches of a strip are independent and interleaved, and
//!   [`creep_forces_batch`] interleaves the chains of several contacts (the model's four
//!   wheels), which keeps the vector units busy while each chain waits on its square root
//!   and division.
//! * The cell geometry (`Cell`) is a table of f32 numbers (the f64 kernel uses the same
//!   numbers), formed by f32 multiplications of exact integers with `1/n` exactly as the
//!   WGSL twin forms them from the cell index (`fs_cell`), without division. On lavapipe
//!   the twin is bitwise equal (test); a hardware driver may fuse multiply-adds (naga
//!   marks none as exact) and WGSL's division is 2.5 ULP accurate, so there the results
//!   agree to rounding (the test's 1e-5 mu N).
//! * [`creep_forces`] and [`creep_forces_batch`] run the code compiled for AVX-512VL (its 32
//!   vector registers hold a batch's interleaved marches; still 8-lane operations) or AVX
//!   where the CPU has them (detected once at run time, no global target flags); results
//!   are bitwise those of [`creep_forces_portable`] (test
//!   `every_build_and_batching_agree_bitwise`).
//! * Measured (`benches/contact.rs`, one core of a 2-core CI-class VM, Xeon with AVX-512):
//!   f32 7.2 M evaluations/s in batches of 4 (AVX build: 6.5 M/s), 2.9 M/s one per call;
//!   f64 2.3 M/s and 1.6 M/s (the bound's floor is taken off the chain: `max(size,
//!   max(limit, tiny))`, the same value as `max(max(size, limit), tiny)`, 5-8% faster).
//!   The previous kernel (8 x 12 Gauss points with an exact slip-direction relaxation,
//!   ~124 vector instructions per point) gave 3.1 M/s at 2.1% of mu N.
//!
//! # Non-elliptic patches ([`creep_forces_shaped`])
//! The same kernel on a patch described by a [`PatchShape`]: per strip the half-length
//! and its own longitudinal creepage interpolated (linearly, [`SHAPE_SAMPLES`] samples
//! across the patch) from the shape instead of the ellipse's, the traction bound's peak
//! from the half-length, and the band's middle offset from the point the forces refer
//! to; the flexibilities, coefficients and units stay the equivalent ellipse's
//! ([`Patch`]). The strip layout (split line, Gauss strips, cells, extrapolation) is
//! unchanged, the interpolation adds a fixed `2 x SHAPE_SAMPLES` multiply-adds per strip
//! lane to the setup, and [`PatchShape::ellipse`] gives the elliptic kernel's forces.
//! Built from an elastic patch's strips by
//! [`PatchStrips::shape`](crate::geometry::elastic::PatchStrips::shape) (each strip's
//! parabolic bound carrying the strip's own load); the model's kernel (`model::forces`,
//! the table carries each wheel's shape). On the S1002/UIC60 patches (y_rel 0, 1, 3 mm,
//! both wheels, the hunting range; `tests/contact.rs`,
//! `shaped_kernel_tracks_strip_wise_fastsim_on_elastic_patches`) against strip-wise
//! FASTSIM on the true strips (with the same own creepages): 0.9-2.4% of mu N with the
//! reference's bound along each strip parabolic, as the kernel's (the elliptic kernel on
//! the equivalent ellipse: 3.6-13.1%), and 4.9-8.0% against the semi-elliptic bound of the
//! strips' pressure (ellipse: 10.0-13.8%), the difference being the bound's law along the
//! strip.
//! Cost (`benches/contact.rs`, the same 2-core VM under load, against the elliptic kernel
//! in the same runs): f32 2.5 M/s one per call (elliptic 3.0), 3.2-4.4 M/s in batches of
//! 4 (5.5-6.1); f64 1.7 M/s (2.0-2.1), 1.8-2.0 M/s (2.2-2.5). With 9 samples the setup
//! is cheaper (f32 2.8 and 3.5 M/s) but the error against the parabolic strips doubles
//! (5.1%), hence 17.

// Lane loops `for j in 0..STRIPS` index several arrays in step, as the WGSL twin does.
#![allow(clippy::needless_range_loop)]

use super::{Creep, Creepage};
use crate::Real;

/// Strips on each side of the split line (8 strips in all).
pub const STRIP_GROUP: usize = 4;
/// Strips across the patch.
pub const STRIPS: usize = 2 * STRIP_GROUP;
/// Cells of the coarse march along each strip.
pub const COARSE_CELLS: usize = 10;
/// Cells of the fine march along each strip.
pub const FINE_CELLS: usize = 2 * COARSE_CELLS;

/// Smallest semi-axis the kernel works with [m]: a patch of zero size (no contact) then
/// gives finite, negligible forces (zero without load).
pub const MIN_SEMI_AXIS: f64 = 1e-9;

/// Gauss-Legendre nodes on [-1, 1], descending, and weights (A&S table 25.4).
const GAUSS4_NODES: [f64; 4] = [
    0.861_136_311_594_052_6,
    0.339_981_043_584_856_3,
    -0.339_981_043_584_856_3,
    -0.861_136_311_594_052_6,
];
const GAUSS4_WEIGHTS: [f64; 4] = [
    0.347_854_845_137_453_8,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_8,
];

/// Per strip `[A, B, C, D, (1 + node)/2, weight/2]`: the upper group (`lo = t_split`,
/// `len = 1 - t_split`) first, then the lower (`lo = -1`, `len = 1 + t_split`).
const STRIP_LAYOUT: [[f64; 6]; STRIPS] = strip_layout();

const fn strip_layout() -> [[f64; 6]; STRIPS] {
    let mut out = [[0.0; 6]; STRIPS];
    let mut j = 0;
    while j < STRIPS {
        let (node, weight) = (
            GAUSS4_NODES[j % STRIP_GROUP],
            GAUSS4_WEIGHTS[j % STRIP_GROUP],
        );
        let (a, b, c, d) = if j < STRIP_GROUP {
            (1.0, 0.0, -1.0, 1.0)
        } else {
            (0.0, -1.0, 1.0, 1.0)
        };
        out[j] = [a, b, c, d, 0.5 * (1.0 + node), 0.5 * weight];
        j += 1;
    }
    out
}

/// One cell of a march over `n` cells, in the strip coordinate `s` (`+1` the leading edge,
/// `-1` the trailing edge): all f32 numbers, formed in f32 as the WGSL twin forms them.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cell {
    /// Cell centre `(n - 1 - 2i) / n`, where the traction is taken.
    s: f32,
    /// `1 - s^2`: the traction bound there over the strip's peak bound.
    room: f32,
    /// Midpoint of the step from the previous centre (the leading edge for `i = 0`).
    mid: f32,
    /// Length of that step: `1/n` for the first cell, `2/n` after.
    ds: f32,
}

const fn cells<const N: usize>() -> [Cell; N] {
    let n = N as f32;
    // 1/n formed in f64 and rounded, as WGSL forms the abstract-float constant `1.0 / n`;
    // the rest are f32 products of exact integers with it (correctly rounded everywhere).
    let inv = (1.0 / N as f64) as f32;
    let mut out = [Cell {
        s: 0.0,
        room: 0.0,
        mid: 0.0,
        ds: 0.0,
    }; N];
    let mut i = 0;
    while i < N {
        let index = i as f32;
        let s = (n - 1.0 - 2.0 * index) * inv;
        let (mid, ds) = if i == 0 {
            ((2.0 * n - 1.0) * (0.5 * inv), inv)
        } else {
            ((n - 2.0 * index) * inv, 2.0 * inv)
        };
        out[i] = Cell {
            s,
            room: 1.0 - s * s,
            mid,
            ds,
        };
        i += 1;
    }
    out
}

const COARSE: [Cell; COARSE_CELLS] = cells::<COARSE_CELLS>();
const FINE: [Cell; FINE_CELLS] = cells::<FINE_CELLS>();

/// One contact patch as the kernel sees it (all SI, `Copy`, mirrors a WGSL struct).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Patch<R> {
    /// Semi-axis in the rolling direction [m].
    pub a: R,
    /// Lateral semi-axis [m].
    pub b: R,
    /// Friction coefficient times normal force, mu N [N].
    pub mu_n: R,
    /// Shear modulus G [Pa].
    pub g: R,
    /// Kalker's C11 for this a/b.
    pub c11: R,
    /// Kalker's C22 for this a/b.
    pub c22: R,
    /// Kalker's C23 for this a/b.
    pub c23: R,
}

/// Samples of a [`PatchShape`] across the patch, at `t_k = -1 + 2k / (SHAPE_SAMPLES - 1)`.
pub const SHAPE_SAMPLES: usize = 17;

/// Floats of a [`PatchShape`] as flat data ([`PatchShape::to_fields`]).
pub const SHAPE_FIELDS: usize = 3 + 2 * SHAPE_SAMPLES;

/// The shape of a non-elliptic patch in a compact, fixed-size form (one per contact, `Copy`,
/// mirrors a WGSL struct), relative to the equivalent ellipse of its [`Patch`] (semi-axes
/// `a`, `b`): `t = y / b` across the patch, measured from the middle of the loaded band.
///
/// At a strip at `t` (the kernel's strip positions, `c2 = 1 - t^2`), with `L(t)` and `X(t)`
/// the linear interpolations of [`length`](Self::length) and [`creep`](Self::creep) in the
/// samples (the kernel forms them as sums of hat functions, `max(0, 1 - |u - k|)`: no
/// division, no data-dependent index):
/// * half-length over `a`: `l = sqrt(c2) (1 + L(t))`;
/// * peak traction bound at the strip's middle (the bound along the strip is parabolic, as
///   in the elliptic kernel), over the ellipse's peak `2 mu N / (pi a b)`:
///   `paraboloid c2 + bound l`;
/// * longitudinal creepage: the contact's `xi` plus `X(t)`, the strip's own rolling radius
///   beyond what the spin creepage already carries (its linear part across the patch).
///
/// [`ellipse`](Self::ellipse) (`L = X = 0`, `paraboloid = 1`, `bound = 0`) is the elliptic
/// kernel exactly: `l = sqrt(c2)` and Kalker's paraboloid `c2`. A patch whose strips carry
/// semi-elliptic pressure with a peak proportional to the strip's half-length, `p0 = C l`
/// (Kik and Piotrowski's, see [`super::elastic`]), has, when each strip's parabolic bound
/// carries that strip's load `mu q`, the peak bound `3 mu q / (4 l) = (3 pi / 8) mu C l`:
/// `paraboloid = 0` and one constant `bound` over the patch. The length is stored as a
/// ratio to the ellipse's because a patch's half-length falls to zero at its edges like the
/// ellipse's (`~ sqrt(distance)`): the ratio stays bounded there and interpolates well,
/// where `l / a` itself does not.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchShape<R> {
    /// `l / (a sqrt(1 - t^2)) - 1` at the samples: the strip half-length relative to the
    /// equivalent ellipse's.
    pub length: [R; SHAPE_SAMPLES],
    /// Longitudinal creepage of the strip beyond the contact's `xi` and the spin's linear
    /// part, at the samples [-].
    pub creep: [R; SHAPE_SAMPLES],
    /// The part of the strips' peak bound proportional to their half-length, over
    /// `2 mu N / (pi a b)` per unit `l / a`.
    pub bound: R,
    /// Weight of Kalker's paraboloid `1 - t^2` in the bound (1 for the ellipse).
    pub paraboloid: R,
    /// Middle of the loaded band over `b`, from the point the forces and spin refer to
    /// (the patch's load centre): strip `t` lies at `y = b (t + offset)`.
    pub offset: R,
}

impl<R: Real> Default for PatchShape<R> {
    /// The ellipse.
    fn default() -> PatchShape<R> {
        PatchShape::ellipse()
    }
}

impl<R: Real> PatchShape<R> {
    /// The elliptic patch of [`creep_forces`].
    pub fn ellipse() -> PatchShape<R> {
        PatchShape {
            length: [R::zero(); SHAPE_SAMPLES],
            creep: [R::zero(); SHAPE_SAMPLES],
            bound: R::zero(),
            paraboloid: R::one(),
            offset: R::zero(),
        }
    }

    /// The same shape in another float type.
    pub fn cast<S: Real>(&self) -> PatchShape<S> {
        PatchShape {
            length: self.length.map(|x| S::of(x.as_f64())),
            creep: self.creep.map(|x| S::of(x.as_f64())),
            bound: S::of(self.bound.as_f64()),
            paraboloid: S::of(self.paraboloid.as_f64()),
            offset: S::of(self.offset.as_f64()),
        }
    }

    /// The same patch seen with the lateral axis reversed (`t -> -t`): samples in reverse
    /// order, offset negated.
    pub fn mirrored(&self) -> PatchShape<R> {
        let mut out = *self;
        out.length.reverse();
        out.creep.reverse();
        out.offset = -self.offset;
        out
    }

    /// The shape as flat floats, the order the GPU buffers use: paraboloid, bound, offset,
    /// the length samples, the own-creepage samples.
    pub fn to_fields(&self) -> [R; SHAPE_FIELDS] {
        let mut out = [R::zero(); SHAPE_FIELDS];
        out[0] = self.paraboloid;
        out[1] = self.bound;
        out[2] = self.offset;
        out[3..3 + SHAPE_SAMPLES].copy_from_slice(&self.length);
        out[3 + SHAPE_SAMPLES..].copy_from_slice(&self.creep);
        out
    }

    /// The shape from the first [`SHAPE_FIELDS`] floats of `fields`, in the order
    /// of [`to_fields`](Self::to_fields).
    pub fn from_fields(fields: &[R]) -> PatchShape<R> {
        let samples =
            |from: usize| -> [R; SHAPE_SAMPLES] { std::array::from_fn(|k| fields[from + k]) };
        PatchShape {
            paraboloid: fields[0],
            bound: fields[1],
            offset: fields[2],
            length: samples(3),
            creep: samples(3 + SHAPE_SAMPLES),
        }
    }

    /// Position `t_k` of sample `k` in `[-1, 1]`.
    pub fn sample_position(k: usize) -> f64 {
        -1.0 + 2.0 * k as f64 / (SHAPE_SAMPLES - 1) as f64
    }

    /// Half-length over `a` and peak bound over `2 mu N / (pi a b)` of the strip at `t`
    /// (what the kernel uses; for tests and callers).
    pub fn strip_at(&self, t: R) -> (R, R) {
        let c2 = max_of(R::one() - t * t, R::zero());
        let (half, bound, _) = StripLaw::strips(self, &[t; STRIPS], &[c2; STRIPS]);
        (half[0], bound[0])
    }
}

/// How the kernel's strips get their half-length and bound: the ellipse (the code of the
/// elliptic kernel, unchanged) or a [`PatchShape`].
trait StripLaw<R: Real>: Copy {
    /// Whether the strips have longitudinal creepages of their own (the third array of
    /// [`strips`](Self::strips); the ellipse's code does not add them).
    const OWN_CREEP: bool;
    /// Half-length over `a`, peak bound over the unit bound and own longitudinal creepage
    /// of the strips at `t` (`c2 = 1 - t^2`, floored at 0), lane by lane.
    fn strips(&self, t: &[R; STRIPS], c2: &[R; STRIPS]) -> ([R; STRIPS], [R; STRIPS], [R; STRIPS]);
    /// Longitudinal stick slope at `t = 0` from the one at the reference point.
    fn slope_at_middle(&self, kx: R, ks_y: R) -> R;
    /// Lateral position over `b` from the reference point of the strip at `t`.
    fn position(&self, t: R) -> R;
}

/// The elliptic patch.
#[derive(Clone, Copy)]
struct Ellipse;

impl<R: Real> StripLaw<R> for Ellipse {
    const OWN_CREEP: bool = false;
    #[inline(always)]
    fn strips(
        &self,
        _t: &[R; STRIPS],
        c2: &[R; STRIPS],
    ) -> ([R; STRIPS], [R; STRIPS], [R; STRIPS]) {
        (c2.map(|c| c.sqrt()), *c2, [R::zero(); STRIPS])
    }
    #[inline(always)]
    fn slope_at_middle(&self, kx: R, _ks_y: R) -> R {
        kx
    }
    #[inline(always)]
    fn position(&self, t: R) -> R {
        t
    }
}

impl<R: Real> StripLaw<R> for PatchShape<R> {
    const OWN_CREEP: bool = true;
    #[inline(always)]
    fn strips(&self, t: &[R; STRIPS], c2: &[R; STRIPS]) -> ([R; STRIPS], [R; STRIPS], [R; STRIPS]) {
        // Linear interpolation as a sum of hats max(0, 1 - |u - k|), u = (t + 1)(K - 1)/2,
        // the sample loop outside, the lanes inside. `u - k` is formed as
        // `t (K - 1)/2 + ((K - 1)/2 - k)` (the product exact, one rounding) and the
        // half-length as `r + r L` rather than `r (1 + L)`: lavapipe's shader compiler
        // regrouped such sums with constants in some builds of the WGSL twin and not in
        // others, and these forms leave it none, so the twin stays bitwise equal.
        let scale = R::of(0.5 * (SHAPE_SAMPLES - 1) as f64);
        let (mut length, mut creep) = ([R::zero(); STRIPS], [R::zero(); STRIPS]);
        for k in 0..SHAPE_SAMPLES {
            let shift = R::of(0.5 * (SHAPE_SAMPLES - 1) as f64 - k as f64);
            let (dl, dx) = (self.length[k], self.creep[k]);
            for j in 0..STRIPS {
                let d = t[j] * scale + shift;
                let hat = max_of(R::one() - max_of(d, -d), R::zero());
                length[j] += dl * hat;
                creep[j] += dx * hat;
            }
        }
        let mut half = [R::zero(); STRIPS];
        let mut peak = [R::zero(); STRIPS];
        for j in 0..STRIPS {
            let root = c2[j].sqrt();
            half[j] = root + root * length[j];
            peak[j] = self.paraboloid * c2[j] + self.bound * half[j];
        }
        (half, peak, creep)
    }
    #[inline(always)]
    fn slope_at_middle(&self, kx: R, ks_y: R) -> R {
        kx - ks_y * self.offset
    }
    #[inline(always)]
    fn position(&self, t: R) -> R {
        t + self.offset
    }
}

impl<R: Real> StripLaw<R> for &PatchShape<R> {
    const OWN_CREEP: bool = true;
    #[inline(always)]
    fn strips(&self, t: &[R; STRIPS], c2: &[R; STRIPS]) -> ([R; STRIPS], [R; STRIPS], [R; STRIPS]) {
        (*self).strips(t, c2)
    }
    #[inline(always)]
    fn slope_at_middle(&self, kx: R, ks_y: R) -> R {
        (*self).slope_at_middle(kx, ks_y)
    }
    #[inline(always)]
    fn position(&self, t: R) -> R {
        (*self).position(t)
    }
}

/// `max(x, y)` as a select (WGSL `select`/`max`); the second argument when either is NaN.
#[inline(always)]
fn max_of<R: Real>(x: R, y: R) -> R {
    if x > y {
        x
    } else {
        y
    }
}

/// Split point in [-1, 1] for the zero `u = -num / (den half)` of a linear slope on a
/// segment of half-length `half`: `u` itself when inside, folded back towards the middle
/// (`1/u`) when outside, so that it is continuous in the creepages and never divides by 0.
#[inline(always)]
fn split_point<R: Real>(num: R, den: R, half: R) -> R {
    let dh = den * half;
    -num * dh / max_of(max_of(dh * dh, num * num), R::min_positive_value())
}

/// Largest dimensionless slip rate `a |S| / p_unit` the kernel works with: beyond it the
/// adhesion zone (relative length ~ 1/that) is far below any cell, so the three slope
/// coefficients are scaled down together (direction kept), which keeps every intermediate
/// finite in f32.
pub const SLOPE_CAP: f64 = 1e5;

/// The per-call constants in dimensionless form: lengths in units of `a` (along x) and `b`
/// (along y), tractions in units of `unit` (the peak bound `2 mu N / (pi a b)`, floored).
#[derive(Clone, Copy)]
struct Scaled<R> {
    /// Longitudinal stick slope at `y = 0`, `a kx / unit`.
    kx: R,
    /// The same per unit longitudinal creepage (for the strips' own creepages).
    kxi: R,
    /// Lateral stick slope at `x = 0`.
    ky: R,
    /// Spin term of the longitudinal slope per unit `y / b`.
    ks_y: R,
    /// Spin term of the lateral slope per unit `x / a`.
    ks_x: R,
    /// Peak bound over `unit` (1, or less for a load below the floor, 0 for no load).
    fill: R,
    /// Traction unit [Pa].
    unit: R,
    a: R,
    b: R,
}

#[inline(always)]
fn scaled<R: Real>(patch: &Patch<R>, creepage: Creepage<R>) -> Scaled<R> {
    let a = max_of(patch.a, R::of(MIN_SEMI_AXIS));
    let b = max_of(patch.b, R::of(MIN_SEMI_AXIS));
    let pi = R::PI();
    // Stick slopes dp/dx = (kx - ks y, ky + ks x): rigid slip over L1, L2, L3.
    let g = patch.g;
    let kx = creepage.xi * R::of(0.375) * patch.c11 * g;
    let ky = creepage.eta * R::of(0.375) * patch.c22 * g;
    let ks = creepage.phi * R::of(4.0) * patch.c23 * g * (b / a).sqrt() / pi;
    let peak = R::of(2.0) * max_of(patch.mu_n, R::zero()) / (pi * a * b);
    let floor = max_of(R::of(1e-6) * g, R::min_positive_value());
    let unit = max_of(peak, floor);
    let inv_unit = R::one() / unit;
    let (kx, ky, ks_y, ks_x) = (
        kx * inv_unit,
        ky * inv_unit,
        ks * b * inv_unit,
        ks * a * inv_unit,
    );
    let rate = kx.abs() + ky.abs() + ks_y.abs() + ks_x.abs();
    let cap = R::of(SLOPE_CAP) / max_of(rate, R::of(SLOPE_CAP));
    Scaled {
        kx: kx * cap,
        kxi: R::of(0.375) * patch.c11 * g * inv_unit * cap,
        ky: ky * cap,
        ks_y: ks_y * cap,
        ks_x: ks_x * cap,
        fill: peak * inv_unit,
        unit,
        a,
        b,
    }
}

/// The strips (struct of arrays, one lane per strip).
#[derive(Clone, Copy)]
struct Strips<R> {
    /// Strip position `y / b`.
    t: [R; STRIPS],
    /// Strip half-length over `a`.
    half: [R; STRIPS],
    /// Longitudinal stick slope on the strip.
    slope_x: [R; STRIPS],
    /// Spin term of the lateral slope along the strip per unit `s`.
    spin_s: [R; STRIPS],
    /// Traction bound at the strip's middle, `fill (1 - t^2)`.
    bound: [R; STRIPS],
    /// Strip weight (y-rule weight times the group length and the half-length).
    weight: [R; STRIPS],
}

#[inline(always)]
fn strips<R: Real, S: StripLaw<R>>(k: &Scaled<R>, shape: &S) -> Strips<R> {
    let one = R::one();
    let zero = [R::zero(); STRIPS];
    let mut st = Strips {
        t: zero,
        half: zero,
        slope_x: zero,
        spin_s: zero,
        bound: zero,
        weight: zero,
    };
    // The longitudinal slope at t = 0 of the shape's frame (the ellipse: kx itself).
    let kx = shape.slope_at_middle(k.kx, k.ks_y);
    // STRIP_GROUP Gauss points on each side of the line kx - ks_y t = 0: strip j lies in
    // [lo, lo + len] with lo = t_split (upper group) or -1 (lower), written as the
    // branch-free `lo = A t_split + B`, `len = C t_split + D` with per-strip constants.
    let t_split = split_point(-kx, k.ks_y, one);
    let (mut t, mut c2, mut len) = (zero, zero, zero);
    for j in 0..STRIPS {
        let [lo_a, lo_b, len_c, len_d, frac, _] = STRIP_LAYOUT[j];
        let lo = R::of(lo_a) * t_split + R::of(lo_b);
        len[j] = R::of(len_c) * t_split + R::of(len_d);
        t[j] = lo + len[j] * R::of(frac);
        c2[j] = max_of(one - t[j] * t[j], R::zero());
    }
    let (half, bound, creep) = shape.strips(&t, &c2);
    for j in 0..STRIPS {
        st.t[j] = shape.position(t[j]);
        st.half[j] = half[j];
        st.slope_x[j] = kx - k.ks_y * t[j];
        if S::OWN_CREEP {
            st.slope_x[j] += k.kxi * creep[j];
        }
        st.spin_s[j] = k.ks_x * half[j];
        st.bound[j] = k.fill * bound[j];
        st.weight[j] = R::of(STRIP_LAYOUT[j][5]) * len[j] * half[j];
    }
    st
}

/// The two marches of one contact: the tractions at the last fine and coarse cell centres,
/// and per strip the running differences `sum_fine - sum_coarse` over the cells so far of
/// `px`, `py` and `s py` (what the extrapolation needs).
#[derive(Clone, Copy)]
struct Marches<R> {
    fine: [[R; STRIPS]; 2],
    coarse: [[R; STRIPS]; 2],
    diff_x: [R; STRIPS],
    diff_y: [R; STRIPS],
    diff_sy: [R; STRIPS],
}

impl<R: Real> Marches<R> {
    fn start() -> Marches<R> {
        let zero = [R::zero(); STRIPS];
        Marches {
            fine: [zero; 2],
            coarse: [zero; 2],
            diff_x: zero,
            diff_y: zero,
            diff_sy: zero,
        }
    }
}

/// Marches every strip of the fine (`fine`) or the coarse march one cell on: the trial
/// traction (previous traction minus the stick slope at the step's midpoint times the
/// step), scaled back onto the bound where it exceeds it; added to the running
/// differences (fine) or taken from them (coarse).
#[inline(always)]
fn march_cell<R: Real>(st: &Strips<R>, ky: R, cell: &Cell, fine: bool, m: &mut Marches<R>) {
    let tiny = R::min_positive_value();
    let (s, room) = (R::of(cell.s as f64), R::of(cell.room as f64));
    let (mid, ds) = (R::of(cell.mid as f64), R::of(cell.ds as f64));
    let traction = if fine { &mut m.fine } else { &mut m.coarse };
    for j in 0..STRIPS {
        let step = st.half[j] * ds;
        let tx = traction[0][j] - step * st.slope_x[j];
        let ty = traction[1][j] - step * (ky + st.spin_s[j] * mid);
        let size = (tx * tx + ty * ty).sqrt();
        let limit = st.bound[j] * room;
        let f = limit / max_of(size, max_of(limit, tiny));
        let (qx, qy) = (tx * f, ty * f);
        traction[0][j] = qx;
        traction[1][j] = qy;
        if fine {
            m.diff_x[j] += qx;
            m.diff_y[j] += qy;
            m.diff_sy[j] += s * qy;
        } else {
            m.diff_x[j] -= qx;
            m.diff_y[j] -= qy;
            m.diff_sy[j] -= s * qy;
        }
    }
}

/// The forces and moment of one contact from its two marches: per strip the extrapolated
/// integrals `2 I_fine - I_coarse = h_coarse (sum_fine - sum_coarse)`, then the strip rule
/// (`x = a half s`, `y = b t`), in units of `a b unit`.
#[inline(always)]
fn strip_sums_to_forces<R: Real>(st: &Strips<R>, k: &Scaled<R>, m: &Marches<R>) -> Creep<R> {
    let h = R::of(COARSE[1].ds as f64);
    let (mut fx, mut fy, mut mz) = (R::zero(), R::zero(), R::zero());
    for j in 0..STRIPS {
        let ix = h * m.diff_x[j];
        let iy = h * m.diff_y[j];
        let isy = h * m.diff_sy[j];
        let w = st.weight[j];
        fx += w * ix;
        fy += w * iy;
        mz += w * (k.a * st.half[j] * isy - k.b * st.t[j] * ix);
    }
    let force_unit = k.a * k.b * k.unit;
    Creep {
        fx: fx * force_unit,
        fy: fy * force_unit,
        mz: mz * force_unit,
    }
}

/// The kernel for `N` contacts at once (the WGSL twin computes one per call): setup, the
/// two marches of every contact interleaved cell by cell (independent chains; the order
/// of each chain's own operations, hence the result, does not depend on `N`), forces.
#[inline(always)]
fn kernel<R: Real, S: StripLaw<R>, const N: usize>(
    patches: &[Patch<R>; N],
    shapes: &[S; N],
    creepages: &[Creepage<R>; N],
) -> [Creep<R>; N] {
    let k: [Scaled<R>; N] = std::array::from_fn(|c| scaled(&patches[c], creepages[c]));
    let st: [Strips<R>; N] = std::array::from_fn(|c| strips(&k[c], &shapes[c]));
    let mut m = [Marches::start(); N];
    for i in 0..COARSE_CELLS {
        for c in 0..N {
            march_cell(&st[c], k[c].ky, &FINE[2 * i], true, &mut m[c]);
        }
        for c in 0..N {
            march_cell(&st[c], k[c].ky, &COARSE[i], false, &mut m[c]);
        }
        for c in 0..N {
            march_cell(&st[c], k[c].ky, &FINE[2 * i + 1], true, &mut m[c]);
        }
    }
    std::array::from_fn(|c| strip_sums_to_forces(&st[c], &k[c], &m[c]))
}

/// Creep forces by the fixed-grid FASTSIM. Finite for finite inputs (f32: creepages below
/// ~1e25); `mu_n <= 0` gives zero forces, a vanishing patch (semi-axes floored at
/// [`MIN_SEMI_AXIS`]) negligible ones (~1e-9 N).
///
/// On x86_64 CPUs with AVX-512VL or AVX the same code is run compiled for them (detected
/// once at run time; the lanes do the same IEEE operations in the same order, so the
/// results are bitwise those of [`creep_forces_portable`]).
pub fn creep_forces<R: Real>(patch: &Patch<R>, creepage: Creepage<R>) -> Creep<R> {
    let [creep] = creep_forces_batch(&[*patch], &[creepage]);
    creep
}

/// [`creep_forces`] of `N` contacts in one call, bitwise the same results; faster per
/// contact than `N` single calls (the marches of the contacts are interleaved).
pub fn creep_forces_batch<R: Real, const N: usize>(
    patches: &[Patch<R>; N],
    creepages: &[Creepage<R>; N],
) -> [Creep<R>; N] {
    dispatch(patches, &[Ellipse; N], creepages)
}

/// [`creep_forces`] compiled for the crate's baseline target (SSE2 on x86_64).
pub fn creep_forces_portable<R: Real>(patch: &Patch<R>, creepage: Creepage<R>) -> Creep<R> {
    let [creep] = kernel(&[*patch], &[Ellipse], &[creepage]);
    creep
}

/// Creep forces on a non-elliptic patch: [`creep_forces`] with each strip's half-length and
/// traction bound taken from `shape` (see [`PatchShape`]); `patch` gives the equivalent
/// ellipse (flexibilities, Kalker's coefficients, the units) and `mu_n`. With
/// [`PatchShape::ellipse`] the forces are bitwise those of [`creep_forces`] (test
/// `elliptic_shape_is_the_elliptic_kernel`). The same constraints as the elliptic kernel
/// (fixed work, only `+ - * /`, `sqrt`, `max`), about 2 x [`SHAPE_SAMPLES`] more vector
/// operations per strip lane in the setup.
pub fn creep_forces_shaped<R: Real>(
    patch: &Patch<R>,
    shape: &PatchShape<R>,
    creepage: Creepage<R>,
) -> Creep<R> {
    let [creep] = creep_forces_shaped_batch(&[*patch], [shape], &[creepage]);
    creep
}

/// [`creep_forces_shaped`] of `N` contacts in one call (bitwise the same results); the
/// shapes by reference (each is 36 numbers: no copies on the model's hot path).
pub fn creep_forces_shaped_batch<R: Real, const N: usize>(
    patches: &[Patch<R>; N],
    shapes: [&PatchShape<R>; N],
    creepages: &[Creepage<R>; N],
) -> [Creep<R>; N] {
    dispatch(patches, &shapes, creepages)
}

/// [`creep_forces_shaped`] compiled for the crate's baseline target.
pub fn creep_forces_shaped_portable<R: Real>(
    patch: &Patch<R>,
    shape: &PatchShape<R>,
    creepage: Creepage<R>,
) -> Creep<R> {
    let [creep] = kernel(&[*patch], &[shape], &[creepage]);
    creep
}

/// The build the CPU runs best (AVX-512VL, AVX, the baseline).
#[inline(always)]
fn dispatch<R: Real, S: StripLaw<R>, const N: usize>(
    patches: &[Patch<R>; N],
    shapes: &[S; N],
    creepages: &[Creepage<R>; N],
) -> [Creep<R>; N] {
    #[cfg(target_arch = "x86_64")]
    {
        if avx512_available() {
            // SAFETY: the CPU supports AVX-512 F and VL, checked just above.
            return unsafe { creep_forces_avx512(patches, shapes, creepages) };
        }
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX, checked just above.
            return unsafe { creep_forces_avx(patches, shapes, creepages) };
        }
    }
    kernel(patches, shapes, creepages)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn creep_forces_avx<R: Real, S: StripLaw<R>, const N: usize>(
    patches: &[Patch<R>; N],
    shapes: &[S; N],
    creepages: &[Creepage<R>; N],
) -> [Creep<R>; N] {
    kernel(patches, shapes, creepages)
}

/// Whether the CPU has what [`creep_forces_avx512`] is compiled for.
#[cfg(target_arch = "x86_64")]
fn avx512_available() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512vl")
}

/// The AVX build with AVX-512VL's 32 vector registers (still 8-lane operations): the
/// interleaved marches of a batch then stay in registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl")]
fn creep_forces_avx512<R: Real, S: StripLaw<R>, const N: usize>(
    patches: &[Patch<R>; N],
    shapes: &[S; N],
    creepages: &[Creepage<R>; N],
) -> [Creep<R>; N] {
    kernel(patches, shapes, creepages)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn integrate(nodes: &[f64], weights: &[f64], f: impl Fn(f64) -> f64) -> f64 {
        nodes.iter().zip(weights).map(|(&x, &w)| w * f(x)).sum()
    }

    #[test]
    fn strip_rule_integrates_polynomials_exactly() {
        // A 4-point rule is exact up to degree 7 and not for degree 8.
        for k in 0..=8 {
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            let error = (integrate(&GAUSS4_NODES, &GAUSS4_WEIGHTS, |x| x.powi(k)) - exact).abs();
            assert_eq!(error < 1e-14, k < 8, "degree {k}: {error}");
        }
    }

    /// The cells tile the strip: each step ends on the next centre, starts where the last
    /// ended, and its midpoint lies halfway; the last centre is half a cell from the
    /// trailing edge (within f32 rounding).
    #[test]
    fn cells_tile_the_strip() {
        fn check(cells: &[Cell]) {
            let n = cells.len() as f64;
            let mut edge = 1.0f64;
            for (i, c) in cells.iter().enumerate() {
                let (s, mid, ds) = (c.s as f64, c.mid as f64, c.ds as f64);
                assert!((edge - ds - s).abs() < 1e-6, "cell {i} of {n}");
                assert!((mid - (s + 0.5 * ds)).abs() < 1e-6, "cell {i} of {n}");
                assert!((c.room as f64 - (1.0 - s * s)).abs() < 1e-6);
                edge = s;
            }
            assert!((edge - (-1.0 + 1.0 / n)).abs() < 1e-6);
        }
        check(&COARSE);
        check(&FINE);
        assert_eq!(2.0 * FINE[1].ds, COARSE[1].ds);
    }

    #[test]
    fn split_point_is_the_zero_inside_and_folds_outside() {
        assert!((split_point(0.3, 1.0, 1.0) + 0.3f64).abs() < 1e-15);
        assert!((split_point(-2.0, 1.0, 1.0) - 0.5f64).abs() < 1e-15);
        assert_eq!(split_point(1.0, 0.0, 1.0), 0.0);
        assert_eq!(split_point(0.0f32, 0.0, 1.0), 0.0);
    }

    fn tread_patch<R: Real>(a_over_b: f64, mu_n: f64) -> Patch<R> {
        // sqrt(ab) = 6 mm; Kalker's coefficients roughly those of a/b (the tests only need
        // plausible values).
        Patch {
            a: R::of(6e-3 * a_over_b.sqrt()),
            b: R::of(6e-3 / a_over_b.sqrt()),
            mu_n: R::of(mu_n),
            g: R::of(8e10),
            c11: R::of(4.1),
            c22: R::of(3.6),
            c23: R::of(1.4),
        }
    }

    fn creepage_grid() -> Vec<Creepage<f64>> {
        let creeps = [-3e-2, -2e-3, -3e-4, 0.0, 1e-4, 1e-3, 8e-3];
        let spins = [-5.0, -0.4, 0.0, 1.0, 4.0];
        let mut out = Vec::new();
        for &xi in &creeps {
            for &eta in &creeps {
                for &phi in &spins {
                    out.push(Creepage { xi, eta, phi });
                }
            }
        }
        out
    }

    fn cast(c: Creepage<f64>) -> Creepage<f32> {
        Creepage {
            xi: c.xi as f32,
            eta: c.eta as f32,
            phi: c.phi as f32,
        }
    }

    /// One compiled build of the kernel for a single contact.
    #[cfg(target_arch = "x86_64")]
    type SingleBuild<R> =
        unsafe fn(&[Patch<R>; 1], &[Ellipse; 1], &[Creepage<R>; 1]) -> [Creep<R>; 1];

    /// Every build the CPU can run (AVX-512VL, AVX, the baseline) and the dispatched path
    /// give bitwise the baseline build's forces, one contact per call and four.
    fn assert_builds_agree<R: Real>(patches: &[Patch<R>; 4], creepages: &[Creepage<R>; 4]) {
        let portable: [Creep<R>; 4] =
            std::array::from_fn(|c| creep_forces_portable(&patches[c], creepages[c]));
        let mut builds: Vec<(&str, [Creep<R>; 4])> = vec![
            ("dispatched batch", creep_forces_batch(patches, creepages)),
            (
                "dispatched single",
                std::array::from_fn(|c| creep_forces(&patches[c], creepages[c])),
            ),
        ];
        #[cfg(target_arch = "x86_64")]
        {
            let single = |f: SingleBuild<R>| {
                std::array::from_fn(|c| {
                    // SAFETY: called only where the CPU has the build's features.
                    let [creep] = unsafe { f(&[patches[c]], &[Ellipse], &[creepages[c]]) };
                    creep
                })
            };
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU supports AVX.
                builds.push(("avx batch", unsafe {
                    creep_forces_avx(patches, &[Ellipse; 4], creepages)
                }));
                builds.push(("avx single", single(creep_forces_avx)));
            }
            if avx512_available() {
                // SAFETY: the CPU supports AVX-512 F and VL.
                builds.push(("avx512 batch", unsafe {
                    creep_forces_avx512(patches, &[Ellipse; 4], creepages)
                }));
                builds.push(("avx512 single", single(creep_forces_avx512)));
            }
        }
        for (name, forces) in builds {
            assert_eq!(forces, portable, "{name}: {creepages:?}");
        }
    }

    #[test]
    fn every_build_and_batching_agree_bitwise() {
        let grid = creepage_grid();
        let loads = [2.8e4, 1.0e4, 4.0e4, 0.0];
        let ratios = [0.2, 1.0, 5.0, 2.0];
        for shift in 0..4 {
            let p64: [Patch<f64>; 4] =
                std::array::from_fn(|c| tread_patch(ratios[c], loads[(c + shift) % 4]));
            let p32: [Patch<f32>; 4] =
                std::array::from_fn(|c| tread_patch(ratios[c], loads[(c + shift) % 4]));
            for chunk in grid.chunks_exact(4) {
                let c64 = [chunk[0], chunk[1], chunk[2], chunk[3]];
                assert_builds_agree(&p64, &c64);
                assert_builds_agree(&p32, &c64.map(cast));
            }
        }
    }

    /// Finite, bounded output far outside the hunting range: huge creepages (f32), tiny
    /// and zero loads, tiny patches.
    #[test]
    fn extreme_inputs_stay_finite_and_bounded() {
        let huge = [-1e20, -1.0, -1e-12, 0.0, 1e-30, 1e-3, 1.0, 1e20];
        for mu_n in [0.0, 1e-20, 1e-3, 2.8e4, 1e9] {
            for ratio in [1e-3, 1.0, 1e3] {
                let p = tread_patch::<f32>(ratio, mu_n);
                let tiny_patch = Patch {
                    a: 1e-12,
                    b: 1e-12,
                    ..p
                };
                for patch in [p, tiny_patch] {
                    for &xi in &huge {
                        for &eta in &huge {
                            for &phi in &[-1e20, -5.0, 0.0, 1e-9, 1e6] {
                                let f = creep_forces(&patch, Creepage { xi, eta, phi });
                                let (fx, fy) = (f.fx as f64, f.fy as f64);
                                assert!(f.fx.is_finite() && f.fy.is_finite() && f.mz.is_finite());
                                assert!(
                                    fx.hypot(fy) <= 1.001 * mu_n + 1e-30,
                                    "mu_n {mu_n} a/b {ratio} {xi} {eta} {phi}: {f:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn degenerate_patches_give_zero_finite_forces() {
        let creep = Creepage {
            xi: 0.01,
            eta: -0.02,
            phi: 3.0,
        };
        for patch in [
            Patch::<f32> {
                a: 0.0,
                b: 0.0,
                mu_n: 0.0,
                g: 8e10,
                c11: 4.0,
                c22: 4.0,
                c23: 1.5,
            },
            Patch::<f32> {
                a: 5e-3,
                b: 5e-3,
                mu_n: 0.0,
                g: 8e10,
                c11: 4.0,
                c22: 4.0,
                c23: 1.5,
            },
        ] {
            let f = creep_forces(&patch, creep);
            assert_eq!((f.fx, f.fy, f.mz), (0.0, 0.0, 0.0));
        }
        let zero = creep_forces(
            &Patch::<f64> {
                a: 5e-3,
                b: 5e-3,
                mu_n: 3e4,
                g: 8e10,
                c11: 4.0,
                c22: 4.0,
                c23: 1.5,
            },
            Creepage::default(),
        );
        assert_eq!((zero.fx, zero.fy, zero.mz), (0.0, 0.0, 0.0));
    }

    /// A non-elliptic test shape: longer strips on one side, both bound terms, strips
    /// with creepages of their own (also the GPU parity test's).
    pub(crate) fn lopsided_shape() -> PatchShape<f64> {
        let mut shape = PatchShape::ellipse();
        shape.paraboloid = 0.2;
        shape.bound = 0.9;
        shape.offset = -0.15;
        for k in 0..SHAPE_SAMPLES {
            let t = PatchShape::<f64>::sample_position(k);
            shape.length[k] = 0.3 * t - 0.1 * t * t;
            shape.creep[k] = 2e-4 * (t * t - 0.3);
        }
        shape
    }

    /// With the elliptic shape the shaped kernel is the elliptic one: bitwise (so within
    /// the 1e-6 mu N asked of it), f64 and f32, every build and batching.
    #[test]
    fn elliptic_shape_is_the_elliptic_kernel() {
        let grid = creepage_grid();
        for (ratio, load) in [(0.2, 2.8e4), (1.0, 1.0e4), (5.0, 4.0e4), (2.0, 0.0)] {
            let (p64, p32) = (
                tread_patch::<f64>(ratio, load),
                tread_patch::<f32>(ratio, load),
            );
            let (e64, e32) = (PatchShape::<f64>::ellipse(), PatchShape::<f32>::ellipse());
            for &c in &grid {
                let (r64, r32) = (creep_forces(&p64, c), creep_forces(&p32, cast(c)));
                for s in [
                    creep_forces_shaped(&p64, &e64, c),
                    creep_forces_shaped_portable(&p64, &e64, c),
                    creep_forces_shaped_batch(&[p64; 2], [&e64; 2], &[c; 2])[1],
                ] {
                    assert_eq!(s, r64, "a/b {ratio} {c:?}");
                    let d = (s.fx - r64.fx).abs().max((s.fy - r64.fy).abs());
                    assert!(d <= 1e-6 * load, "{d}");
                }
                for s in [
                    creep_forces_shaped(&p32, &e32, cast(c)),
                    creep_forces_shaped_portable(&p32, &e32, cast(c)),
                    creep_forces_shaped_batch(&[p32; 2], [&e32; 2], &[cast(c); 2])[0],
                ] {
                    assert_eq!(s, r32, "a/b {ratio} {c:?}");
                }
            }
        }
    }

    /// The interpolation is the samples' at the samples and linear between them; the bound
    /// is the paraboloid's plus `bound` times the half-length.
    #[test]
    fn shape_interpolates_its_samples_linearly() {
        let shape = lopsided_shape();
        let strip = |t: f64| {
            let (half, bound) = shape.strip_at(t);
            let e2 = 1.0 - t * t;
            assert!((bound - (0.2 * e2 + 0.9 * half)).abs() < 1e-14, "{t}");
            let (_, _, creep) = StripLaw::strips(&shape, &[t; STRIPS], &[e2; STRIPS]);
            (half / e2.sqrt() - 1.0, creep[0])
        };
        for k in 1..SHAPE_SAMPLES - 1 {
            let t = PatchShape::<f64>::sample_position(k);
            let (l, x) = strip(t);
            assert!((l - shape.length[k]).abs() < 1e-14 && (x - shape.creep[k]).abs() < 1e-18);
            let t_next = PatchShape::<f64>::sample_position(k + 1);
            let (l, x) = strip(0.75 * t + 0.25 * t_next);
            let l_lin = 0.75 * shape.length[k] + 0.25 * shape.length[k + 1];
            let x_lin = 0.75 * shape.creep[k] + 0.25 * shape.creep[k + 1];
            assert!((l - l_lin).abs() < 1e-14 && (x - x_lin).abs() < 1e-18);
        }
    }

    /// A uniform own creepage of the strips acts as that much more `xi` (to the kernel's
    /// quadrature: the strips are split at the zero line of the contact's own slip, which
    /// the uniform part moves).
    #[test]
    fn uniform_strip_creepage_is_more_xi() {
        let load = 3.0e4;
        let patch = tread_patch::<f64>(0.7, load);
        let mut shape = lopsided_shape();
        shape.creep = [4e-4; SHAPE_SAMPLES];
        let mut plain = shape;
        plain.creep = [0.0; SHAPE_SAMPLES];
        let mut worst = 0.0f64;
        for c in creepage_grid() {
            let more = Creepage {
                xi: c.xi + 4e-4,
                ..c
            };
            let (f1, f2) = (
                creep_forces_shaped(&patch, &shape, c),
                creep_forces_shaped(&patch, &plain, more),
            );
            worst = worst.max((f1.fx - f2.fx).abs().max((f1.fy - f2.fy).abs()) / load);
        }
        assert!(worst < 0.02, "{worst}");
    }

    /// Builds and batching agree bitwise on a non-elliptic shape too; the forces stay
    /// within the bound's total and the shape changes them.
    #[test]
    fn shaped_builds_and_batching_agree_bitwise() {
        let shape = lopsided_shape();
        let s32 = shape.cast::<f32>();
        let grid = creepage_grid();
        let patches: [Patch<f64>; 4] =
            std::array::from_fn(|c| tread_patch([0.2, 1.0, 5.0, 2.0][c], 3e4));
        let p32: [Patch<f32>; 4] =
            std::array::from_fn(|c| tread_patch([0.2, 1.0, 5.0, 2.0][c], 3e4));
        let mut changed = 0;
        for chunk in grid.chunks_exact(4) {
            let c64 = [chunk[0], chunk[1], chunk[2], chunk[3]];
            let batch = creep_forces_shaped_batch(&patches, [&shape; 4], &c64);
            let batch32 = creep_forces_shaped_batch(&p32, [&s32; 4], &c64.map(cast));
            for c in 0..4 {
                assert_eq!(
                    batch[c],
                    creep_forces_shaped_portable(&patches[c], &shape, c64[c])
                );
                assert_eq!(batch[c], creep_forces_shaped(&patches[c], &shape, c64[c]));
                assert_eq!(
                    batch32[c],
                    creep_forces_shaped_portable(&p32[c], &s32, cast(c64[c]))
                );
                assert!(
                    batch[c].fx.hypot(batch[c].fy) <= 1.3 * 3e4,
                    "{:?}",
                    batch[c]
                );
                if batch[c] != creep_forces(&patches[c], c64[c]) {
                    changed += 1;
                }
            }
        }
        assert!(changed > grid.len() / 2);
    }
}
