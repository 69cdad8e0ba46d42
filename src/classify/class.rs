//! Classification of one run from its [`PeakTracker`] record, and the metrics reported with
//! it. The definitions are in the module documentation of [`crate::classify`].

use super::kinds::{RunClass, Unbounded, UnboundedReason};
use super::peaks::{Peak, PeakTracker};
use super::settle::{phase_spread, SettleDetector};
use super::tolerances::Tolerances;
use crate::real::Real;
use serde::{Deserialize, Serialize};

/// The class of a run and its metrics over the settled tail — for an unbounded run, max and
/// min over the whole run up to its stop, p-t-p their difference (all finite; `None` where a
/// quantity does not exist, e.g. the frequency of a stationary run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Classification {
    pub class: RunClass,
    /// Reason and distance when the run was stopped.
    pub unbounded: Option<Unbounded>,
    pub y_max_m: f64,
    pub y_min_m: f64,
    pub y_absmax_m: f64,
    pub ptp_m: f64,
    /// Last finite value of the signal (the stationary value for a stationary run).
    pub y_last_m: f64,
    pub frequency_hz: Option<f64>,
    pub wavelength_m: Option<f64>,
    /// Maxima per period of a periodic run (1 = simple limit cycle).
    pub period_peaks: Option<u32>,
    /// Maxima found in the tail (all of them, not only those held).
    pub tail_maxima: u32,
    /// Where the run was stopped because it had settled (see [`SettleDetector`]) [m];
    /// `None` for a run that went its full distance (or was stopped as unbounded).
    #[serde(default)]
    pub settled_m: Option<f64>,
}

/// Classifies the run recorded in `record`; `speed_mps` turns the wavelength into a frequency.
pub fn classify<R: Real>(
    record: &PeakTracker<R>,
    tolerances: &Tolerances,
    speed_mps: f64,
) -> Classification {
    let window = Window::of(record);
    let unbounded = record
        .unbounded
        .or(record.non_finite_at_m.map(|d| Unbounded {
            reason: UnboundedReason::NonFinite,
            distance_m: d.as_f64(),
        }));
    let (class, period_peaks) = match unbounded {
        Some(_) => (RunClass::Unbounded, None),
        None => decide(record, &window, tolerances),
    };
    metrics(record, &window, class, period_peaks, unbounded, speed_mps)
}

/// Classifies a run that may have been stopped early because it settled: one stopped on a
/// steady cycle as [`classify`] does, with `settled_m` where it stopped; one stopped at rest
/// as stationary, with y_max / y_min the largest / smallest y of its settled window, p-t-p 0
/// (as every stationary run), no frequency, and `settled_m` where it stopped; any other run
/// as [`classify`] does.
pub fn classify_run<R: Real>(
    record: &PeakTracker<R>,
    settle: &SettleDetector<R>,
    tolerances: &Tolerances,
    speed_mps: f64,
) -> Classification {
    let classification = classify(record, tolerances, speed_mps);
    match settle.settled_at_m {
        Some(at) if settle.on_cycle => Classification {
            settled_m: Some(at.as_f64()),
            ..classification
        },
        Some(at) if classification.unbounded.is_none() => {
            let (y_max, y_min) = (settle.last_max_m.as_f64(), settle.last_min_m.as_f64());
            Classification {
                class: RunClass::Stationary,
                y_max_m: y_max,
                y_min_m: y_min,
                y_absmax_m: y_max.abs().max(y_min.abs()),
                ptp_m: 0.0,
                frequency_hz: None,
                wavelength_m: None,
                period_peaks: None,
                settled_m: Some(at.as_f64()),
                ..classification
            }
        }
        _ => classification,
    }
}

/// The held maxima, minima and max-to-following-min pairs, oldest first.
struct Window {
    maxima: Vec<Peak>,
    minima: Vec<Peak>,
    /// `max_i - min_following(i)` for each held maximum whose following minimum is held.
    pair_ptp: Vec<f64>,
}

impl Window {
    fn of<R: Real>(record: &PeakTracker<R>) -> Window {
        let pair_ptp = (record.maxima.first_held()..record.maxima.count)
            .filter_map(|i| {
                let max = record.maxima.get(i)?;
                let min = record.minima.get(record.following_min_index(i))?;
                Some(max.y_m - min.y_m)
            })
            .collect();
        Window {
            maxima: record.maxima.held(),
            minima: record.minima.held(),
            pair_ptp,
        }
    }

    /// The range of the held peaks: highest held maximum minus lowest held minimum.
    fn peak_range(&self) -> Option<f64> {
        let hi = self.maxima.iter().map(|p| p.y_m).reduce(f64::max)?;
        let lo = self.minima.iter().map(|p| p.y_m).reduce(f64::min)?;
        Some(hi - lo)
    }

    /// The largest pair p-t-p held.
    fn max_ptp(&self) -> Option<f64> {
        self.pair_ptp.iter().copied().reduce(f64::max)
    }
}

/// The class (and cycle length for periodic runs) of a run that was not stopped.
fn decide<R: Real>(
    record: &PeakTracker<R>,
    window: &Window,
    tol: &Tolerances,
) -> (RunClass, Option<u32>) {
    if record.tail_samples < 3 {
        return (RunClass::Undetermined, None);
    }
    let Some(range) = window.peak_range() else {
        return (no_oscillation_class(record, tol), None);
    };
    if range < tol.stationary_ptp_m {
        return (RunClass::Stationary, None);
    }
    let ptp = window.max_ptp().unwrap_or(range);
    if let Some(p) = period_length(record, window, tol, ptp) {
        return (RunClass::Periodic, Some(p));
    }
    let tau = kendall_tau(&window.pair_ptp);
    let enough = window.maxima.len().min(window.minima.len()) as u32 >= tol.min_peaks;
    let class = match tau {
        Some(t) if t <= -tol.trend_tau => RunClass::Decaying,
        Some(t) if t >= tol.trend_tau => RunClass::Growing,
        _ if enough => RunClass::Irregular,
        _ => RunClass::Undetermined,
    };
    (class, None)
}

/// A tail without a maximum-minimum pair: at rest, or drifting monotonically.
fn no_oscillation_class<R: Real>(record: &PeakTracker<R>, tol: &Tolerances) -> RunClass {
    let range = (record.tail_max_m - record.tail_min_m).as_f64();
    if range < tol.stationary_ptp_m {
        RunClass::Stationary
    } else if record.last_slope.abs() < record.tail_first_slope.abs() {
        RunClass::Decaying
    } else {
        RunClass::Growing
    }
}

/// The shortest cycle (in maxima) for which maxima and minima of the same phase repeat.
fn period_length<R: Real>(
    record: &PeakTracker<R>,
    window: &Window,
    tol: &Tolerances,
    ptp: f64,
) -> Option<u32> {
    let threshold = tol.periodic_spread_abs_m.max(tol.periodic_spread_rel * ptp);
    (1..=tol.max_period_peaks.max(1)).find(|&p| {
        let needed = tol.min_peaks.max(3 * p) as usize;
        window.maxima.len() >= needed
            && window.minima.len() >= needed
            && phase_spread(&record.maxima, p as usize).as_f64() <= threshold
            && phase_spread(&record.minima, p as usize).as_f64() <= threshold
    })
}

/// Kendall's rank correlation of `values` with their order: +1 strictly increasing, -1
/// strictly decreasing, near 0 without a trend. `None` for fewer than three values.
fn kendall_tau(values: &[f64]) -> Option<f64> {
    let n = values.len();
    if n < 3 {
        return None;
    }
    let mut score = 0i64;
    for i in 0..n {
        for j in i + 1..n {
            score += match values[j].partial_cmp(&values[i]) {
                Some(std::cmp::Ordering::Greater) => 1,
                Some(std::cmp::Ordering::Less) => -1,
                _ => 0,
            };
        }
    }
    Some(score as f64 / (n * (n - 1) / 2) as f64)
}

/// Mean distance between successive held peaks of one kind, if there are two or more.
fn mean_spacing(peaks: &[Peak]) -> Option<(f64, usize)> {
    let (first, last) = (peaks.first()?, peaks.last()?);
    let gaps = peaks.len() - 1;
    (gaps > 0).then(|| ((last.distance_m - first.distance_m) / gaps as f64, gaps))
}

/// The wavelength from the mean spacing of maxima and of minima (weighted by their gaps).
fn wavelength(window: &Window) -> Option<f64> {
    let estimates = [mean_spacing(&window.maxima), mean_spacing(&window.minima)];
    let (sum, gaps) = estimates
        .iter()
        .flatten()
        .fold((0.0, 0usize), |(s, g), &(w, n)| (s + w * n as f64, g + n));
    (gaps > 0).then(|| sum / gaps as f64).filter(|w| *w > 0.0)
}

/// Assembles the reported numbers for `class`: an unbounded run's max and min are the
/// extremes of every sample from the start up to its stop, its p-t-p their difference (the
/// same record on every backend; its tail, if any, may not have begun); a stationary run's
/// are its last value (p-t-p 0); any other run's those of its settled tail.
fn metrics<R: Real>(
    record: &PeakTracker<R>,
    window: &Window,
    class: RunClass,
    period_peaks: Option<u32>,
    unbounded: Option<Unbounded>,
    speed_mps: f64,
) -> Classification {
    let y_last = record.last_y_m.as_f64();
    let at_rest = class == RunClass::Stationary || record.tail_samples == 0;
    let reached = record.samples > 0 && class == RunClass::Unbounded;
    let (y_max, y_min, ptp) = if reached {
        let (hi, lo) = (record.run_max_m.as_f64(), record.run_min_m.as_f64());
        (hi, lo, hi - lo)
    } else if at_rest {
        (y_last, y_last, 0.0)
    } else {
        let (hi, lo) = (record.tail_max_m.as_f64(), record.tail_min_m.as_f64());
        (hi, lo, window.max_ptp().unwrap_or(hi - lo))
    };
    let wavelength_m = if at_rest { None } else { wavelength(window) };
    let frequency_hz = wavelength_m
        .filter(|_| speed_mps.is_finite() && speed_mps > 0.0)
        .map(|w| speed_mps / w);
    Classification {
        class,
        unbounded,
        y_max_m: y_max,
        y_min_m: y_min,
        y_absmax_m: y_max.abs().max(y_min.abs()),
        ptp_m: ptp,
        y_last_m: y_last,
        frequency_hz,
        wavelength_m,
        period_peaks,
        tail_maxima: record.maxima.count,
        settled_m: None,
    }
}
