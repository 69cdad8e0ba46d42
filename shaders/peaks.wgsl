// peaks.wgsl: the online peak record of one run, the twin of `classify::PeakTracker`
// (src/classify/peaks.rs) in fixed arrays: samples, the running extreme and the three
// points of its parabola, ring buffers of the last 16 maxima and minima, tail range and
// slopes, the whole run's range, the first non-finite sample and the stop reason; and the settle test (at rest or
// on a steady cycle), the twin of `classify::SettleDetector` (src/classify/settle.rs). The
// host starts every record (tail start; tail, run and window ranges at -/+ f32::MAX
// standing for -/+ infinity) and classifies it on the CPU.
// Host wrapper: src/gpu/peaks.rs. Its structs (`Tracker` = `GpuTracker`, `Settle` =
// `GpuSettle`, `SettleCriterion` = `GpuSettleCriterion`) and the constants `PEAK_CAPACITY`,
// `F32_MAX`, `CYCLE_*` (src/classify/settle.rs) and the periodic test's `PERIODIC_*`,
// `MAX_PERIOD_PEAKS` (`Tolerances::default()`) come from the generated prelude
// (src/gpu/prelude.rs). The settle test (`Settle`, `SettleDetector`): ranges of consecutive
// windows of `window` samples; settled when, after two complete windows, the last one's
// range is below the tolerance and at most `ratio` times the one before (or at most
// `floor`); `steady` counts the windows in a row whose max and min equal the window
// before's; `on_cycle` is 1 when the run stopped on a steady cycle. Window 0 never settles.

// What one sample did to the settle test (`SettleStep`).
const SETTLE_SAMPLED: u32 = 0u;
const SETTLE_WINDOW_ENDED: u32 = 1u;
const SETTLE_SETTLED: u32 = 2u;

// WGSL has no isFinite: exponent bits all ones means infinite or NaN.
fn is_finite_f32(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7f800000u) != 0x7f800000u;
}

// Vertex of the parabola through a, b, c (`parabola_vertex`): (distance, y).
fn parabola_vertex(a: vec2<f32>, b: vec2<f32>, c: vec2<f32>) -> vec2<f32> {
    let ta = a.x - b.x;
    let tc = c.x - b.x;
    if (!(ta < 0.0 && tc > 0.0)) {
        return b;
    }
    let slope_a = (a.y - b.y) / ta;
    let slope_c = (c.y - b.y) / tc;
    let q = (slope_c - slope_a) / (tc - ta);
    if (q == 0.0 || !is_finite_f32(q)) {
        return b;
    }
    let p = slope_c - q * tc;
    let t = min(max(-p / (2.0 * q), ta), tc);
    return vec2<f32>(b.x + t, b.y + (p + q * t) * t);
}

fn tracker_widen(tr: ptr<function, Tracker>, y: f32) {
    (*tr).tail_max = max((*tr).tail_max, y);
    (*tr).tail_min = min((*tr).tail_min, y);
}

fn tracker_new_extreme(tr: ptr<function, Tracker>, d: f32, y: f32) {
    (*tr).before_d = (*tr).prev_d;
    (*tr).before_y = (*tr).prev_y;
    (*tr).extreme_d = d;
    (*tr).extreme_y = y;
    (*tr).has_next = 0u;
}

fn tracker_confirm_peak(tr: ptr<function, Tracker>, is_max: bool) {
    if ((*tr).extreme_d < (*tr).tail_start) {
        return;
    }
    let v = parabola_vertex(vec2<f32>((*tr).before_d, (*tr).before_y),
                            vec2<f32>((*tr).extreme_d, (*tr).extreme_y),
                            vec2<f32>((*tr).after_d, (*tr).after_y));
    if ((*tr).max_count == 0u && (*tr).min_count == 0u) {
        (*tr).first_peak_is_max = select(0u, 1u, is_max);
    }
    if (is_max) {
        let slot = (*tr).max_count % PEAK_CAPACITY;
        (*tr).max_y[slot] = v.y;
        (*tr).max_d[slot] = v.x;
        (*tr).max_count = (*tr).max_count + 1u;
    } else {
        let slot = (*tr).min_count % PEAK_CAPACITY;
        (*tr).min_y[slot] = v.y;
        (*tr).min_d[slot] = v.x;
        (*tr).min_count = (*tr).min_count + 1u;
    }
    tracker_widen(tr, v.y);
}

fn tracker_follow_extreme(tr: ptr<function, Tracker>, d: f32, y: f32, min_swing: f32) {
    if ((*tr).direction == 0) {
        if (y != (*tr).extreme_y) {
            (*tr).direction = select(-1, 1, y > (*tr).extreme_y);
            tracker_new_extreme(tr, d, y);
        }
        return;
    }
    let rising = (*tr).direction > 0;
    let beyond = select((y < (*tr).extreme_y), (y > (*tr).extreme_y), rising);
    if (beyond) {
        tracker_new_extreme(tr, d, y);
        return;
    }
    if ((*tr).has_next == 0u) {
        (*tr).after_d = d;
        (*tr).after_y = y;
        (*tr).has_next = 1u;
    }
    let swing = abs((*tr).extreme_y - y);
    if (swing > min_swing) {
        tracker_confirm_peak(tr, rising);
        (*tr).direction = -(*tr).direction;
        tracker_new_extreme(tr, d, y);
    }
}

// Adds one sample (`PeakTracker::push`); the record ends at the first non-finite one.
fn tracker_push(tr: ptr<function, Tracker>, d: f32, y: f32, min_swing: f32) {
    if ((*tr).non_finite != 0u) {
        return;
    }
    if (!(is_finite_f32(y) && is_finite_f32(d))) {
        (*tr).non_finite = 1u;
        (*tr).non_finite_at = d;
        return;
    }
    (*tr).run_max = max((*tr).run_max, y);
    (*tr).run_min = min((*tr).run_min, y);
    let in_tail = d >= (*tr).tail_start;
    if ((*tr).samples == 0u) {
        (*tr).extreme_d = d;
        (*tr).extreme_y = y;
        (*tr).before_d = d;
        (*tr).before_y = y;
    } else {
        // dy/ds of the first and of the latest step in the tail.
        let ds = d - (*tr).prev_d;
        if (in_tail && ds > 0.0) {
            (*tr).last_slope = (y - (*tr).prev_y) / ds;
            if ((*tr).tail_samples == 1u) {
                (*tr).tail_first_slope = (*tr).last_slope;
            }
        }
        tracker_follow_extreme(tr, d, y, min_swing);
    }
    if (in_tail) {
        (*tr).tail_samples = (*tr).tail_samples + 1u;
        tracker_widen(tr, y);
    }
    (*tr).prev_d = d;
    (*tr).prev_y = y;
    (*tr).last_distance = d;
    (*tr).last_y = y;
    (*tr).samples = (*tr).samples + 1u;
}

// Starts the tail afresh at `tail_start` (`PeakTracker::restart_tail`).
fn tracker_restart_tail(tr: ptr<function, Tracker>, tail_start: f32) {
    (*tr).tail_start = tail_start;
    (*tr).tail_samples = 0u;
    (*tr).max_count = 0u;
    (*tr).min_count = 0u;
    (*tr).first_peak_is_max = 0u;
    (*tr).tail_max = -F32_MAX;
    (*tr).tail_min = F32_MAX;
    (*tr).tail_first_slope = 0.0;
    (*tr).last_slope = 0.0;
}

// Adds one sample to the settle test (`SettleDetector::push`): SETTLE_SAMPLED,
// SETTLE_WINDOW_ENDED or SETTLE_SETTLED.
fn settle_push(se: ptr<function, Settle>, d: f32, y: f32, c: SettleCriterion) -> u32 {
    if (c.window == 0u || (*se).settled != 0u || !is_finite_f32(y)) {
        return SETTLE_SAMPLED;
    }
    (*se).window_min = min((*se).window_min, y);
    (*se).window_max = max((*se).window_max, y);
    (*se).in_window = (*se).in_window + 1u;
    if ((*se).in_window < c.window) {
        return SETTLE_SAMPLED;
    }
    let range = (*se).window_max - (*se).window_min;
    let shrinking = (range <= c.ratio * (*se).previous_range) | (range <= c.floor);
    let settled = ((*se).windows >= 1u) & (range < c.tolerance) & shrinking;
    let allowed = CYCLE_STEADY_REL * range + CYCLE_STEADY_ABS;
    let steady = ((*se).windows >= 1u)
        & (abs((*se).window_max - (*se).last_max) <= allowed)
        & (abs((*se).window_min - (*se).last_min) <= allowed);
    (*se).steady = select(0u, (*se).steady + 1u, steady);
    (*se).previous_range = range;
    (*se).last_min = (*se).window_min;
    (*se).last_max = (*se).window_max;
    (*se).windows = (*se).windows + 1u;
    (*se).in_window = 0u;
    (*se).window_min = F32_MAX;
    (*se).window_max = -F32_MAX;
    if (settled) {
        (*se).settled = 1u;
        (*se).settled_at = d;
        return SETTLE_SETTLED;
    }
    return SETTLE_WINDOW_ENDED;
}

// Undoes a tail restart before the planned tail start while that start is still ahead
// (`settle::drop_early_tail`).
fn drop_early_tail(tr: ptr<function, Tracker>, planned_tail: f32, d: f32) {
    if (d < planned_tail && (*tr).tail_start < planned_tail) {
        tracker_restart_tail(tr, planned_tail);
    }
}

// Largest range among the held peaks of equal phase of the (full) maxima or minima ring
// (`settle::phase_spread`).
fn phase_spread(tr: ptr<function, Tracker>, of_maxima: bool, period: u32) -> f32 {
    let count = select((*tr).min_count, (*tr).max_count, of_maxima);
    let first = count - PEAK_CAPACITY;
    var worst = 0.0;
    for (var phase = 0u; phase < period; phase++) {
        var lo = F32_MAX;
        var hi = -F32_MAX;
        for (var k = phase; k < PEAK_CAPACITY; k += period) {
            let slot = (first + k) % PEAK_CAPACITY;
            let y = select((*tr).min_y[slot], (*tr).max_y[slot], of_maxima);
            lo = min(lo, y);
            hi = max(hi, y);
        }
        worst = max(worst, hi - lo);
    }
    return worst;
}

// The classifier's periodic test on the full rings (`settle::peaks_repeat`, thresholds of
// `Tolerances::default()`: 0.02 mm or 1 % of the range, periods of 1 to 4 maxima).
fn peaks_repeat(tr: ptr<function, Tracker>, range: f32) -> bool {
    let allowed = max(PERIODIC_SPREAD_ABS, PERIODIC_SPREAD_REL * range);
    for (var period = 1u; period <= MAX_PERIOD_PEAKS; period++) {
        if (phase_spread(tr, true, period) <= allowed && phase_spread(tr, false, period) <= allowed) {
            return true;
        }
    }
    return false;
}

// The steady-cycle part of early stop after a window ended at `d`
// (`SettleDetector::follow_cycle`): moves the tail start (planned at `planned_tail`); true
// when the run is to stop on its steady cycle.
fn settle_follow_cycle(tr: ptr<function, Tracker>, planned_tail: f32, d: f32) -> bool {
    let steady = (*tr).settle.steady;
    if (steady == CYCLE_RESTART_WINDOWS && d < (*tr).tail_start) {
        tracker_restart_tail(tr, d);
    } else if (steady == 0u) {
        drop_early_tail(tr, planned_tail, d);
    }
    var stop = (steady >= CYCLE_STOP_WINDOWS) && ((*tr).max_count >= PEAK_CAPACITY)
        && ((*tr).min_count >= PEAK_CAPACITY);
    if (stop) {
        stop = peaks_repeat(tr, (*tr).settle.last_max - (*tr).settle.last_min);
    }
    if (stop) {
        (*tr).settle.settled = 1u;
        (*tr).settle.settled_at = d;
        (*tr).settle.on_cycle = 1u;
    }
    return stop;
}

// One sample into the settle test and, when it ends a window, the steady-cycle test
// (`SettleDetector::sample`); true when the run is to stop as settled.
fn settle_sample(tr: ptr<function, Tracker>, planned_tail: f32, d: f32, y: f32,
                 c: SettleCriterion) -> bool {
    var settle = (*tr).settle;
    let step_kind = settle_push(&settle, d, y, c);
    (*tr).settle = settle;
    if (step_kind == SETTLE_WINDOW_ENDED) {
        return settle_follow_cycle(tr, planned_tail, d);
    }
    return step_kind == SETTLE_SETTLED;
}
