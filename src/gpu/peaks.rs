//! Host side of `peaks.wgsl`: [`GpuTracker`], the per-case peak record in the layout the
//! shader builds it, with the settle test [`GpuSettle`] and its thresholds
//! [`GpuSettleCriterion`], their initial values, and their conversion into the CPU's
//! [`PeakTracker<f32>`] and [`SettleDetector<f32>`] (which the CPU classifies exactly as it
//! classifies its own runs).

use crate::classify::{
    PeakRing, PeakTracker, SettleCriterion, SettleDetector, Unbounded, UnboundedReason,
    PEAK_CAPACITY,
};
use crate::wgsl::wgsl_struct;
use bytemuck::Zeroable;

wgsl_struct! {
/// WGSL `SettleCriterion` (peaks.wgsl): [`SettleCriterion`] in f32.
#[derive(Debug, PartialEq)]
pub struct GpuSettleCriterion => SettleCriterion {
    /// Samples per window; 0 never settles.
    pub window: u32,
    pub tolerance: f32,
    pub ratio: f32,
    pub floor: f32,
}
}
const _: () = assert!(std::mem::size_of::<GpuSettleCriterion>() == 4 * 4);

impl From<&SettleCriterion> for GpuSettleCriterion {
    fn from(c: &SettleCriterion) -> GpuSettleCriterion {
        GpuSettleCriterion {
            window: c.window_samples,
            tolerance: c.tolerance_m as f32,
            ratio: c.max_ratio as f32,
            floor: c.floor_m as f32,
        }
    }
}

impl GpuSettleCriterion {
    pub fn criterion(&self) -> SettleCriterion {
        SettleCriterion {
            window_samples: self.window,
            tolerance_m: self.tolerance as f64,
            max_ratio: self.ratio as f64,
            floor_m: self.floor as f64,
        }
    }
}

wgsl_struct! {
/// WGSL `Settle` (peaks.wgsl): the fields of [`SettleDetector`].
#[derive(Debug, PartialEq)]
pub struct GpuSettle => Settle {
    pub in_window: u32,
    pub windows: u32,
    pub window_min: f32,
    pub window_max: f32,
    pub previous_range: f32,
    pub last_min: f32,
    pub last_max: f32,
    pub steady: u32,
    pub settled: u32,
    pub settled_at: f32,
    pub on_cycle: u32,
}
}
const _: () = assert!(std::mem::size_of::<GpuSettle>() == 11 * 4);

impl GpuSettle {
    /// The CPU detector with the same content, for `criterion`.
    pub fn to_detector(&self, criterion: &GpuSettleCriterion) -> SettleDetector<f32> {
        let mut d = SettleDetector::<f32>::new(&criterion.criterion());
        d.in_window = self.in_window;
        d.window_min_m = infinite(self.window_min);
        d.window_max_m = infinite(self.window_max);
        d.windows = self.windows;
        d.previous_range_m = self.previous_range;
        d.last_min_m = self.last_min;
        d.last_max_m = self.last_max;
        d.steady_windows = self.steady;
        d.settled_at_m = (self.settled != 0).then_some(self.settled_at);
        d.on_cycle = self.on_cycle != 0;
        d
    }
}

/// `-/+ f32::MAX` (the shader's stand-in for an infinity) as the infinity it stands for.
fn infinite(v: f32) -> f32 {
    if v.abs() == f32::MAX {
        v * f32::INFINITY
    } else {
        v
    }
}

wgsl_struct! {
/// WGSL `Tracker` (peaks.wgsl).
#[derive(Debug, PartialEq)]
pub struct GpuTracker => Tracker {
    /// Start of the classified tail [m] (moved by the steady-cycle test).
    pub tail_start: f32,
    pub samples: u32,
    pub tail_samples: u32,
    pub direction: i32,
    pub has_next: u32,
    pub prev_d: f32,
    pub prev_y: f32,
    pub extreme_d: f32,
    pub extreme_y: f32,
    pub before_d: f32,
    pub before_y: f32,
    pub after_d: f32,
    pub after_y: f32,
    pub max_y: [f32; PEAK_CAPACITY],
    pub max_d: [f32; PEAK_CAPACITY],
    pub max_count: u32,
    pub min_y: [f32; PEAK_CAPACITY],
    pub min_d: [f32; PEAK_CAPACITY],
    pub min_count: u32,
    pub first_peak_is_max: u32,
    pub tail_max: f32,
    pub tail_min: f32,
    pub run_max: f32,
    pub run_min: f32,
    pub tail_first_slope: f32,
    pub last_slope: f32,
    pub last_distance: f32,
    pub last_y: f32,
    pub non_finite: u32,
    pub non_finite_at: f32,
    pub unbounded_reason: u32,
    pub unbounded_at: f32,
    pub settle: GpuSettle,
}
}
const _: () = assert!(std::mem::size_of::<GpuTracker>() == 103 * 4);

/// Stop reasons as run.wgsl numbers them in `Tracker::unbounded_reason` (0: none; WGSL
/// constants of the same names).
pub const REASON_NONE: u32 = 0;
pub const REASON_TABLE_RANGE: u32 = 1;
pub const REASON_YAW_LIMIT: u32 = 2;
pub const REASON_FLANGE_CLIMB: u32 = 3;
pub const REASON_NON_FINITE: u32 = 4;

/// The stop reason of a `Tracker::unbounded_reason` code.
pub fn reason_of(code: u32) -> Option<UnboundedReason> {
    match code {
        REASON_TABLE_RANGE => Some(UnboundedReason::TableRangeExceeded),
        REASON_YAW_LIMIT => Some(UnboundedReason::YawLimit),
        REASON_FLANGE_CLIMB => Some(UnboundedReason::FlangeClimb),
        REASON_NON_FINITE => Some(UnboundedReason::NonFinite),
        _ => None,
    }
}

impl GpuTracker {
    /// An empty record whose tail starts at `tail_start_m` (the tail, run and settle-window
    /// ranges start at -/+ `f32::MAX`, standing for -/+ infinity: the shader never sees an
    /// infinity).
    pub fn empty(tail_start_m: f32) -> GpuTracker {
        GpuTracker {
            tail_start: tail_start_m,
            tail_max: -f32::MAX,
            tail_min: f32::MAX,
            run_max: -f32::MAX,
            run_min: f32::MAX,
            settle: GpuSettle {
                window_min: f32::MAX,
                window_max: -f32::MAX,
                ..GpuSettle::zeroed()
            },
            ..GpuTracker::zeroed()
        }
    }

    /// The CPU record with the same content (the fields the classifier reads).
    pub fn to_tracker(&self, min_swing_m: f32) -> PeakTracker<f32> {
        let mut t = PeakTracker::<f32>::with_min_swing(self.tail_start, min_swing_m);
        t.samples = self.samples;
        t.tail_samples = self.tail_samples;
        t.maxima = PeakRing {
            y_m: self.max_y,
            distance_m: self.max_d,
            count: self.max_count,
        };
        t.minima = PeakRing {
            y_m: self.min_y,
            distance_m: self.min_d,
            count: self.min_count,
        };
        t.first_peak_is_max = self.first_peak_is_max != 0;
        t.tail_max_m = infinite(self.tail_max);
        t.tail_min_m = infinite(self.tail_min);
        t.run_max_m = infinite(self.run_max);
        t.run_min_m = infinite(self.run_min);
        t.tail_first_slope = self.tail_first_slope;
        t.last_slope = self.last_slope;
        t.last_distance_m = self.last_distance;
        t.last_y_m = self.last_y;
        t.non_finite_at_m = (self.non_finite != 0).then_some(self.non_finite_at);
        t.unbounded = reason_of(self.unbounded_reason).map(|reason| Unbounded {
            reason,
            distance_m: self.unbounded_at as f64,
        });
        t
    }
}
