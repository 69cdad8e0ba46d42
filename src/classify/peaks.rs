//! [`PeakTracker`]: the compact, fixed-size, allocation-free record of one run's lateral
//! displacement, built sample by sample so that the GPU kernel can build the same record
//! online (every field is a number or a fixed array; `push` is a few comparisons and one
//! three-point parabola when a peak is found).
//!
//! A peak is a turning point of the signal, confirmed once the signal has moved back from the
//! running extreme by more than `min_swing_m` (default [`DEFAULT_MIN_SWING_M`], a tenth of the
//! stationary tolerance: round-off chatter and sub-micrometre ripple make no peaks; constant
//! signals and plateaus make none). Its distance and value are the vertex of the parabola
//! through the extreme sample and its two neighbours, exact to O(h^4) in the sample spacing h
//! (sub-sample accuracy without storing the series).
//! Only peaks at or after `tail_start_m` are recorded; the last [`PEAK_CAPACITY`] maxima and
//! minima are kept in ring buffers with their distances. Peaks alternate by construction.

use super::kinds::{Unbounded, UnboundedReason};
use crate::real::Real;

/// How many of the most recent maxima (and, separately, minima) are kept.
pub const PEAK_CAPACITY: usize = 16;

/// Default swing back from an extreme that confirms it as a peak [m].
pub const DEFAULT_MIN_SWING_M: f64 = 1e-6;

/// One recorded extremum: where (distance along the track) and how far (lateral y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub distance_m: f64,
    pub y_m: f64,
}

/// A ring buffer of the last [`PEAK_CAPACITY`] extrema of one kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakRing<R: Real> {
    pub y_m: [R; PEAK_CAPACITY],
    pub distance_m: [R; PEAK_CAPACITY],
    /// Extrema of this kind recorded in the tail so far (may exceed the capacity).
    pub count: u32,
}

impl<R: Real> PeakRing<R> {
    fn new() -> Self {
        PeakRing {
            y_m: [R::zero(); PEAK_CAPACITY],
            distance_m: [R::zero(); PEAK_CAPACITY],
            count: 0,
        }
    }

    fn push(&mut self, distance_m: R, y_m: R) {
        let slot = self.count as usize % PEAK_CAPACITY;
        self.y_m[slot] = y_m;
        self.distance_m[slot] = distance_m;
        self.count += 1;
    }

    /// Global index of the oldest extremum still held.
    pub fn first_held(&self) -> u32 {
        self.count.saturating_sub(PEAK_CAPACITY as u32)
    }

    /// The extremum with global index `index`, if still held.
    pub fn get(&self, index: u32) -> Option<Peak> {
        (index >= self.first_held() && index < self.count).then(|| {
            let slot = index as usize % PEAK_CAPACITY;
            Peak {
                distance_m: self.distance_m[slot].as_f64(),
                y_m: self.y_m[slot].as_f64(),
            }
        })
    }

    /// The held extrema, oldest first.
    pub fn held(&self) -> Vec<Peak> {
        (self.first_held()..self.count)
            .filter_map(|i| self.get(i))
            .collect()
    }
}

/// The online summary of one run's signal (the leading wheelset's lateral displacement).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakTracker<R: Real = f64> {
    /// Samples before this distance only feed peak detection; the tail starts here.
    pub tail_start_m: R,
    /// All finite samples pushed.
    pub samples: u32,
    /// Finite samples in the tail.
    pub tail_samples: u32,
    /// A turning point counts once the signal has swung back from it by more than this [m].
    pub min_swing_m: R,
    /// The previous sample `(distance, y)`.
    prev: (R, R),
    /// +1 looking for a maximum (rising), -1 for a minimum, 0 before the signal first moves.
    direction: i32,
    /// The running extreme since the last confirmed peak, the sample before it and (when
    /// `has_next`) the sample after it: the three points of the peak's parabola.
    extreme: (R, R),
    before_extreme: (R, R),
    after_extreme: (R, R),
    has_next: bool,
    pub maxima: PeakRing<R>,
    pub minima: PeakRing<R>,
    /// True when the first tail extremum was a maximum (pairs a maximum with the minimum
    /// of the same global index; otherwise with the next one).
    pub first_peak_is_max: bool,
    /// Largest and smallest y in the tail (samples and interpolated peaks).
    pub tail_max_m: R,
    pub tail_min_m: R,
    /// Largest and smallest y of every finite sample since the start (kept through tail
    /// restarts): the extremes an unbounded run reached up to its stop.
    pub run_max_m: R,
    pub run_min_m: R,
    /// dy/ds of the first and of the latest step in the tail.
    pub tail_first_slope: R,
    pub last_slope: R,
    /// The latest finite sample.
    pub last_distance_m: R,
    pub last_y_m: R,
    /// Distance of the first non-finite sample, if any.
    pub non_finite_at_m: Option<R>,
    /// Set by the integrator when the run had to stop.
    pub unbounded: Option<Unbounded>,
}

impl<R: Real> PeakTracker<R> {
    /// An empty record whose settled tail starts at `tail_start_m`.
    pub fn new(tail_start_m: R) -> Self {
        Self::with_min_swing(tail_start_m, R::of(DEFAULT_MIN_SWING_M))
    }

    /// An empty record with a chosen peak-confirming swing `min_swing_m` (>= 0).
    pub fn with_min_swing(tail_start_m: R, min_swing_m: R) -> Self {
        let origin = (R::zero(), R::zero());
        PeakTracker {
            tail_start_m,
            samples: 0,
            tail_samples: 0,
            min_swing_m: min_swing_m.max(R::zero()),
            prev: origin,
            direction: 0,
            extreme: origin,
            before_extreme: origin,
            after_extreme: origin,
            has_next: false,
            maxima: PeakRing::new(),
            minima: PeakRing::new(),
            first_peak_is_max: false,
            tail_max_m: R::neg_infinity(),
            tail_min_m: R::infinity(),
            run_max_m: R::neg_infinity(),
            run_min_m: R::infinity(),
            tail_first_slope: R::zero(),
            last_slope: R::zero(),
            last_distance_m: R::zero(),
            last_y_m: R::zero(),
            non_finite_at_m: None,
            unbounded: None,
        }
    }

    /// Adds one sample; distances must increase. A non-finite sample is not recorded but
    /// remembered (the classifier reports the run as unbounded there), and the record ends
    /// there: later samples are ignored.
    pub fn push(&mut self, distance_m: R, y_m: R) {
        if self.non_finite_at_m.is_some() {
            return;
        }
        if !(y_m.is_finite() && distance_m.is_finite()) {
            self.non_finite_at_m.get_or_insert(distance_m);
            return;
        }
        self.run_max_m = self.run_max_m.max(y_m);
        self.run_min_m = self.run_min_m.min(y_m);
        let in_tail = distance_m >= self.tail_start_m;
        if self.samples == 0 {
            self.extreme = (distance_m, y_m);
            self.before_extreme = self.extreme;
        } else {
            self.update_slopes(distance_m, y_m, in_tail);
            self.follow_extreme((distance_m, y_m));
        }
        if in_tail {
            self.tail_samples += 1;
            self.widen_tail(y_m);
        }
        self.prev = (distance_m, y_m);
        self.last_distance_m = distance_m;
        self.last_y_m = y_m;
        self.samples += 1;
    }

    /// Starts the tail afresh at `tail_start_m`: everything recorded about the tail so far
    /// (peaks, range, slopes) is dropped; the peak detection itself carries on.
    pub fn restart_tail(&mut self, tail_start_m: R) {
        self.tail_start_m = tail_start_m;
        self.tail_samples = 0;
        self.maxima = PeakRing::new();
        self.minima = PeakRing::new();
        self.first_peak_is_max = false;
        self.tail_max_m = R::neg_infinity();
        self.tail_min_m = R::infinity();
        self.tail_first_slope = R::zero();
        self.last_slope = R::zero();
    }

    /// Records the integrator's reason for stopping the run at `distance_m`.
    pub fn mark_unbounded(&mut self, reason: UnboundedReason, distance_m: f64) {
        self.unbounded
            .get_or_insert(Unbounded { reason, distance_m });
    }

    /// dy/ds of the first and of the latest step in the tail.
    fn update_slopes(&mut self, distance_m: R, y_m: R, in_tail: bool) {
        let (d1, y1) = self.prev;
        let ds = distance_m - d1;
        if in_tail && ds > R::zero() {
            self.last_slope = (y_m - y1) / ds;
            if self.tail_samples == 1 {
                self.tail_first_slope = self.last_slope;
            }
        }
    }

    /// Moves the running extreme, and confirms it as a peak once the signal has swung back.
    fn follow_extreme(&mut self, sample: (R, R)) {
        let y = sample.1;
        if self.direction == 0 {
            if y != self.extreme.1 {
                self.direction = if y > self.extreme.1 { 1 } else { -1 };
                self.new_extreme(sample);
            }
            return;
        }
        let rising = self.direction > 0;
        let beyond = if rising {
            y > self.extreme.1
        } else {
            y < self.extreme.1
        };
        if beyond {
            self.new_extreme(sample);
            return;
        }
        if !self.has_next {
            self.after_extreme = sample;
            self.has_next = true;
        }
        let swing = (self.extreme.1 - y).abs();
        if swing > self.min_swing_m {
            self.confirm_peak(rising);
            self.direction = -self.direction;
            self.new_extreme(sample);
        }
    }

    fn new_extreme(&mut self, sample: (R, R)) {
        self.before_extreme = self.prev;
        self.extreme = sample;
        self.has_next = false;
    }

    /// Records the running extreme (refined by the parabola vertex) if it lies in the tail.
    fn confirm_peak(&mut self, is_max: bool) {
        if self.extreme.0 < self.tail_start_m {
            return;
        }
        let (d, y) = parabola_vertex(self.before_extreme, self.extreme, self.after_extreme);
        if self.maxima.count == 0 && self.minima.count == 0 {
            self.first_peak_is_max = is_max;
        }
        if is_max {
            self.maxima.push(d, y);
        } else {
            self.minima.push(d, y);
        }
        self.widen_tail(y);
    }

    fn widen_tail(&mut self, y_m: R) {
        self.tail_max_m = self.tail_max_m.max(y_m);
        self.tail_min_m = self.tail_min_m.min(y_m);
    }

    /// Global index of the minimum that follows the maximum with global index `max_index`.
    pub fn following_min_index(&self, max_index: u32) -> u32 {
        if self.first_peak_is_max {
            max_index
        } else {
            max_index + 1
        }
    }
}

/// Vertex of the parabola through three points with `a.0 < b.0 < c.0`; falls back to the
/// middle point when the points are degenerate. The vertex is kept within `[a.0, c.0]`.
pub fn parabola_vertex<R: Real>(a: (R, R), b: (R, R), c: (R, R)) -> (R, R) {
    let (ta, tc) = (a.0 - b.0, c.0 - b.0);
    if !(ta < R::zero() && tc > R::zero()) {
        return b;
    }
    let slope_a = (a.1 - b.1) / ta;
    let slope_c = (c.1 - b.1) / tc;
    let q = (slope_c - slope_a) / (tc - ta);
    if q == R::zero() || !q.is_finite() {
        return b;
    }
    let p = slope_c - q * tc;
    let t = (-p / (R::of(2.0) * q)).max(ta).min(tc);
    (b.0 + t, b.1 + (p + q * t) * t)
}
