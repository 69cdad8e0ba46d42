//! The settle detector on synthetic signals with known answers: decaying motion settles at
//! rest, cycles (micro cycles included), growth and drifts never do; steady cycles stop on
//! the cycle with the class and metrics of the full run, slowly growing or decaying ones
//! do not, and a cycle that jumps is classified on its new cycle.

use super::*;
use crate::classify::{classify_run, Classification, PeakTracker, RunClass, Tolerances};
use std::f64::consts::PI;

/// The sample spacing of a run [m].
const DS_M: f64 = 0.05;
const LENGTH_M: f64 = 2000.0;
const WAVELENGTH_M: f64 = 15.0;

fn wave(s: f64) -> f64 {
    (2.0 * PI * s / WAVELENGTH_M).sin()
}

/// Feeds `y(s)` every `DS_M` over `[0, LENGTH_M]` (as the integrator does) until it settles.
fn detector_of<R: Real>(y: impl Fn(f64) -> f64) -> SettleDetector<R> {
    let mut detector = SettleDetector::<R>::new(&SettleCriterion::for_spacing(DS_M));
    let samples = (LENGTH_M / DS_M).round() as u32;
    for i in 0..=samples {
        let s = i as f64 * DS_M;
        if detector.push(R::of(s), R::of(y(s))) == SettleStep::Settled {
            break;
        }
    }
    detector
}

fn settled_at(y: impl Fn(f64) -> f64 + Copy) -> Option<f64> {
    let at64 = detector_of::<f64>(y).settled_at_m;
    let at32 = detector_of::<f32>(y).settled_at_m.map(|d| d as f64);
    assert_eq!(at64.is_some(), at32.is_some(), "f64 {at64:?}, f32 {at32:?}");
    at64
}

#[test]
fn default_window_is_100_m_and_tolerance_a_tenth_of_stationary() {
    let c = SettleCriterion::for_spacing(DS_M);
    assert_eq!(c.window_samples, 2000);
    assert!(c.tolerance_m <= 0.1 * Tolerances::default().stationary_ptp_m);
}

#[test]
fn decaying_offset_oscillation_settles_after_it_has_died_away() {
    // 4.5 mm decaying with a length constant of 30 m around a curve's offset of -3 mm: the
    // window [300, 400] m moves 2 * 4.5 mm * exp(-10) = 0.4 µm, the one before 11 µm.
    let offset = -3e-3;
    let y = |s: f64| offset + 4.5e-3 * (-s / 30.0).exp() * wave(s);
    let at = settled_at(y).expect("settles");
    assert!((399.0..=400.0).contains(&at), "{at}");
    let d = detector_of::<f64>(y);
    assert!(d.last_min_m <= offset + 1e-6 && d.last_max_m >= offset - 1e-6);
    assert!(d.last_max_m - d.last_min_m < SETTLE_TOLERANCE_M);
}

#[test]
fn signal_at_rest_settles_after_exactly_two_windows() {
    let at = settled_at(|_| 2e-3).expect("settles");
    assert!((at - 199.95).abs() < 1e-3, "{at}");
}

#[test]
fn decay_with_a_slow_non_oscillating_creep_settles() {
    // A drift that relaxes with a length constant of 150 m: ranges shrink by e^(-2/3) per
    // window; it settles once a window moves less than 1 µm.
    let y = |s: f64| 1e-3 + 2e-4 * (-s / 150.0).exp();
    let at = settled_at(y).expect("settles");
    let remaining = 2e-4 * (-at / 150.0_f64).exp();
    assert!(
        remaining < 1e-5,
        "settled at {at} m with {remaining} m still to go"
    );
}

#[test]
fn constant_amplitude_cycle_never_settles() {
    assert_eq!(settled_at(|s| 3e-3 * wave(s)), None);
}

#[test]
fn micro_cycle_of_three_hundredths_of_a_millimetre_never_settles() {
    assert_eq!(settled_at(|s| -4e-3 + 1.5e-5 * wave(s)), None);
}

#[test]
fn cycle_below_the_tolerance_but_not_shrinking_never_settles() {
    assert_eq!(settled_at(|s| 2e-3 + 2e-7 * wave(s)), None);
}

#[test]
fn growing_oscillation_from_below_the_tolerance_never_settles() {
    // Starts at 10 nm: its first windows move less than 1 µm, but each more than the last.
    assert_eq!(settled_at(|s| 1e-8 * (s / 200.0).exp() * wave(s)), None);
}

#[test]
fn slow_drift_still_moving_never_settles() {
    // 0.5 µm per 100 m window, every window the same: below the tolerance, not shrinking.
    assert_eq!(settled_at(|s| 1e-3 + 5e-9 * s), None);
}

#[test]
fn a_criterion_that_never_settles_does_not() {
    let mut d = SettleDetector::<f64>::new(&SettleCriterion::never());
    for i in 0..100_000 {
        assert_ne!(d.push(i as f64 * DS_M, 1e-3), SettleStep::Settled);
    }
    assert!(!d.is_settled());
}

#[test]
fn settled_run_is_classified_stationary_with_its_window_extremes() {
    let y = |s: f64| -3e-3 + 4.5e-3 * (-s / 30.0).exp() * wave(s);
    let mut tracker = PeakTracker::new(0.6 * LENGTH_M);
    let mut settle = SettleDetector::new(&SettleCriterion::for_spacing(DS_M));
    for i in 0.. {
        let s = i as f64 * DS_M;
        tracker.push(s, y(s));
        if settle.push(s, y(s)) == SettleStep::Settled {
            break;
        }
    }
    let c = classify_run(&tracker, &settle, &Tolerances::default(), 20.0);
    assert_eq!(c.class, RunClass::Stationary);
    assert_eq!(c.settled_m, settle.settled_at_m);
    assert_eq!(
        (c.y_max_m, c.y_min_m),
        (settle.last_max_m, settle.last_min_m)
    );
    assert!((c.y_max_m + 3e-3).abs() < 1e-6 && (c.y_min_m + 3e-3).abs() < 1e-6);
    assert_eq!(c.ptp_m, 0.0);
    assert_eq!(c.frequency_hz, None);
}

/// Feeds `y(s)` as the integrator does (peak record with its tail planned at 60 % of
/// `LENGTH_M`, settle test, steady-cycle test) until the run stops; the record, the test
/// and the distance reached.
fn run_of<R: Real>(y: impl Fn(f64) -> f64) -> (PeakTracker<R>, SettleDetector<R>, f64) {
    let planned_tail = R::of(0.6 * LENGTH_M);
    let mut tracker = PeakTracker::<R>::new(planned_tail);
    let mut settle = SettleDetector::<R>::new(&SettleCriterion::for_spacing(DS_M));
    let samples = (LENGTH_M / DS_M).round() as u32;
    let mut s = 0.0;
    for i in 0..=samples {
        s = i as f64 * DS_M;
        let (at, value) = (R::of(s), R::of(y(s)));
        tracker.push(at, value);
        if settle.sample(&mut tracker, planned_tail, at, value) {
            break;
        }
    }
    (tracker, settle, s)
}

/// Where the run of `y` stopped on a steady cycle (f64 and f32 must agree), and its class.
fn cycle_stop(y: impl Fn(f64) -> f64 + Copy) -> (Option<f64>, Classification) {
    let (t64, d64, _) = run_of::<f64>(y);
    let (t32, d32, _) = run_of::<f32>(y);
    let on_cycle = |d: &SettleDetector<f64>| d.on_cycle.then(|| d.settled_at_m.unwrap());
    let at32 = d32.on_cycle.then(|| d32.settled_at_m.unwrap() as f64);
    assert_eq!(on_cycle(&d64).is_some(), at32.is_some(), "f64 vs f32");
    let c64 = classify_run(&t64, &d64, &Tolerances::default(), 20.0);
    let c32 = classify_run(&t32, &d32, &Tolerances::default(), 20.0);
    assert_eq!(c64.class, c32.class);
    (on_cycle(&d64), c64)
}

#[test]
fn steady_cycle_stops_after_five_windows_of_one_envelope_and_is_classified_periodic() {
    // An offset, asymmetric cycle, steady from the start: windows 2..6 are steady, the tail
    // restarts at the end of window 3 (300 m) and holds 20 cycles of 15 m by the end of
    // window 6, where it stops; the same class and metrics as the full 2000 m record.
    let y = |s: f64| -2e-3 + 1.5e-3 * wave(s) + 3e-4 * (2.0 * wave(s)).sin();
    let (at, c) = cycle_stop(y);
    let at = at.expect("stops on the cycle");
    assert!((at - 599.95).abs() < 1e-3, "{at}");
    assert_eq!(c.class, RunClass::Periodic);
    assert_eq!(c.settled_m, Some(at));
    let mut whole_run = PeakTracker::new(0.6 * LENGTH_M);
    for i in 0..=(LENGTH_M / DS_M) as u32 {
        let s = i as f64 * DS_M;
        whole_run.push(s, y(s));
    }
    let full = crate::classify::classify(&whole_run, &Tolerances::default(), 20.0);
    assert_eq!(full.class, RunClass::Periodic);
    for (early, whole) in [
        (c.y_max_m, full.y_max_m),
        (c.y_min_m, full.y_min_m),
        (c.ptp_m, full.ptp_m),
    ] {
        assert!((early - whole).abs() < 1e-8, "{early} vs {whole}");
    }
    let (f, g) = (c.wavelength_m.unwrap(), full.wavelength_m.unwrap());
    assert!((f - WAVELENGTH_M).abs() < 1e-3 && (g - WAVELENGTH_M).abs() < 1e-3);
}

#[test]
fn slowly_growing_or_decaying_cycle_does_not_stop() {
    // 0.5 % per 100 m window: the envelope moves 5 times the steady allowance.
    for rate in [5e-5, -5e-5] {
        let y = move |s: f64| 2e-3 * (rate * s).exp() * wave(s);
        let (at, _) = cycle_stop(y);
        assert_eq!(at, None, "rate {rate}");
    }
}

#[test]
fn cycle_that_jumps_after_the_tail_restarted_is_classified_on_its_new_cycle() {
    // Steady 3 mm cycle until 450 m (the tail restarts at 300 m), then a 1 mm one: the
    // tail goes back to its planned start, and the run stops on the new cycle with only
    // the new cycle in its tail.
    let y = |s: f64| if s < 450.0 { 3e-3 } else { 1e-3 } * wave(s);
    let (t, d, stopped) = run_of::<f64>(y);
    assert!(d.on_cycle, "stops on the new cycle");
    assert!(stopped > 900.0 && stopped < LENGTH_M, "{stopped}");
    assert!(t.tail_start_m >= 450.0, "{}", t.tail_start_m);
    let c = classify_run(&t, &d, &Tolerances::default(), 20.0);
    assert_eq!(c.class, RunClass::Periodic);
    assert!((c.y_max_m - 1e-3).abs() < 1e-6, "{}", c.y_max_m);
}

#[test]
fn a_criterion_that_never_settles_ends_no_window() {
    let mut d = SettleDetector::<f64>::new(&SettleCriterion::never());
    for i in 0..=(LENGTH_M / DS_M) as u32 {
        let s = i as f64 * DS_M;
        assert_eq!(d.push(s, 2e-3 * wave(s)), SettleStep::Sampled);
    }
}

#[test]
fn steady_envelope_over_peaks_that_do_not_repeat_does_not_stop() {
    // A 10 m carrier modulated over 50 m: every 100 m window is the same (a steady
    // envelope), but the maxima repeat only every 5 (beyond the classifier's 4).
    let y = |s: f64| 2e-3 * (1.0 + 0.2 * (2.0 * PI * s / 50.0).sin()) * (2.0 * PI * s / 10.0).sin();
    let (t, d, stopped) = run_of::<f64>(y);
    assert!(
        d.steady_windows >= CYCLE_STOP_WINDOWS,
        "the envelope is steady"
    );
    assert!(
        !d.on_cycle && stopped >= LENGTH_M - DS_M,
        "stopped at {stopped}"
    );
    assert!(t.maxima.count >= PEAK_CAPACITY as u32);
}

#[test]
fn envelope_moving_after_the_planned_tail_start_keeps_the_restarted_tail() {
    // A 0.8 µm ripple (no peaks: it swings less than 1 µm) that never shrinks: steady, the
    // tail restarts at 300 m but the run never stops; at 1500 m (past the planned 1200 m)
    // it grows to 0.9 µm: the tail keeps its start and the run ends stationary on its full
    // record.
    let y = |s: f64| 2e-3 + if s < 1500.0 { 4e-7 } else { 4.5e-7 } * wave(s);
    let (t, d, stopped) = run_of::<f64>(y);
    assert!(
        !d.is_settled() && stopped >= LENGTH_M - DS_M,
        "{:?} at {stopped}",
        d
    );
    assert!((t.tail_start_m - 300.0).abs() < 0.1, "{}", t.tail_start_m);
    let c = classify_run(&t, &d, &Tolerances::default(), 20.0);
    assert_eq!(c.class, RunClass::Stationary);
}

#[test]
fn dropping_an_early_tail_restores_the_planned_one_only_while_it_is_ahead() {
    let y = |s: f64| 3e-3 * wave(s);
    let mut t = PeakTracker::<f64>::new(1200.0);
    for i in 0..=(900.0 / DS_M) as u32 {
        let s = i as f64 * DS_M;
        if i == (300.0 / DS_M) as u32 {
            t.restart_tail(s);
        }
        t.push(s, y(s));
    }
    let before = t;
    drop_early_tail(&mut t, 1300.0, 1300.0);
    assert_eq!(t, before, "past the planned start: kept");
    drop_early_tail(&mut t, 1200.0, 900.0);
    assert_eq!(t.tail_start_m, 1200.0);
    assert_eq!((t.tail_samples, t.maxima.count, t.minima.count), (0, 0, 0));
    assert_eq!(t.samples, before.samples, "peak detection carries on");
}
