//! Classification of synthetic signals with known answers.

use super::*;
use std::f64::consts::{PI, SQRT_2};

const SPEED_MPS: f64 = 40.0;
const WAVELENGTH_M: f64 = 20.0;
/// 200 samples per wavelength.
const DS_M: f64 = 0.1;

/// The record of `y(s)` sampled every `DS_M` over `[0, length_m]`, tail from `tail_start_m`.
fn record_of(y: impl Fn(f64) -> f64, length_m: f64, tail_start_m: f64) -> PeakTracker {
    let mut tracker = PeakTracker::new(tail_start_m);
    let steps = (length_m / DS_M).round() as usize;
    for i in 0..=steps {
        let s = i as f64 * DS_M;
        tracker.push(s, y(s));
    }
    tracker
}

fn classified(y: impl Fn(f64) -> f64, length_m: f64, tail_start_m: f64) -> Classification {
    classify(
        &record_of(y, length_m, tail_start_m),
        &Tolerances::default(),
        SPEED_MPS,
    )
}

fn phase(s: f64) -> f64 {
    2.0 * PI * s / WAVELENGTH_M
}

fn assert_rel(actual: f64, expected: f64, rel: f64) {
    assert!(
        (actual - expected).abs() <= rel * expected.abs(),
        "{actual} vs {expected} (rel {rel})"
    );
}

#[test]
fn constant_amplitude_sine_is_periodic_with_its_amplitude_and_wavelength() {
    let c = classified(|s| 4e-3 * phase(s).sin(), 2000.0, 1000.0);
    assert_eq!(c.class, RunClass::Periodic);
    assert_eq!(c.period_peaks, Some(1));
    assert_rel(c.y_max_m, 4e-3, 1e-6);
    assert_rel(c.y_min_m, -4e-3, 1e-6);
    assert_rel(c.ptp_m, 8e-3, 1e-6);
    assert_rel(c.wavelength_m.unwrap(), WAVELENGTH_M, 1e-6);
    assert_rel(c.frequency_hz.unwrap(), SPEED_MPS / WAVELENGTH_M, 1e-6);
    assert_eq!(c.tail_maxima, 50);
}

#[test]
fn asymmetric_offset_cycle_gets_exact_extremes_and_ptp() {
    // y = c + A sin(theta) + B cos(2 theta) with A > 4B has its extremes at theta = +-pi/2:
    // max = c + A - B, min = c - A - B, p-t-p = 2A, so max != -min and the two halves differ.
    let (c, a, b) = (2e-3, 4e-3, 0.8e-3);
    let r = classified(
        |s| c + a * phase(s).sin() + b * (2.0 * phase(s)).cos(),
        2000.0,
        1000.0,
    );
    assert_eq!(r.class, RunClass::Periodic);
    assert_rel(r.y_max_m, c + a - b, 1e-6);
    assert_rel(r.y_min_m, c - a - b, 1e-6);
    assert_rel(r.ptp_m, 2.0 * a, 1e-6);
    assert_rel(r.y_absmax_m, c + a - b, 1e-6);
    assert_rel(r.wavelength_m.unwrap(), WAVELENGTH_M, 1e-6);
}

#[test]
fn decaying_oscillation_still_above_tolerance_is_decaying() {
    let c = classified(
        |s| 3e-3 * (-s / 400.0).exp() * phase(s).sin(),
        1000.0,
        500.0,
    );
    assert_eq!(c.class, RunClass::Decaying);
    assert!(c.ptp_m > 1e-4);
    assert_rel(c.wavelength_m.unwrap(), WAVELENGTH_M, 1e-3);
}

#[test]
fn growing_oscillation_is_growing() {
    let c = classified(|s| 1e-4 * (s / 300.0).exp() * phase(s).sin(), 1000.0, 500.0);
    assert_eq!(c.class, RunClass::Growing);
    let end_amplitude = 1e-4 * (1000.0f64 / 300.0).exp();
    assert!(c.y_max_m <= end_amplitude && c.y_max_m > 0.9 * end_amplitude);
}

#[test]
fn decayed_below_tolerance_is_stationary_at_its_final_value() {
    let offset = 1.5e-3;
    let c = classified(
        |s| offset + 3e-3 * (-s / 50.0).exp() * phase(s).sin(),
        1000.0,
        500.0,
    );
    assert_eq!(c.class, RunClass::Stationary);
    assert_rel(c.y_max_m, offset, 1e-6);
    assert_eq!(c.y_max_m, c.y_min_m);
    assert_eq!(c.ptp_m, 0.0);
    assert_eq!(c.frequency_hz, None);
}

#[test]
fn constant_signal_is_stationary() {
    let c = classified(|_| 2e-3, 500.0, 250.0);
    assert_eq!(c.class, RunClass::Stationary);
    assert_eq!((c.y_max_m, c.y_min_m, c.ptp_m), (2e-3, 2e-3, 0.0));
    assert_eq!(c.tail_maxima, 0);
}

#[test]
fn monotone_approach_and_drift_are_transient() {
    let approach = classified(|s| 5e-3 * (1.0 - (-s / 300.0).exp()), 1000.0, 500.0);
    assert_eq!(approach.class, RunClass::Decaying);
    let drift = classified(|s| 1e-4 * (s / 300.0).exp(), 1000.0, 500.0);
    assert_eq!(drift.class, RunClass::Growing);
}

#[test]
fn two_incommensurate_frequencies_are_irregular() {
    let c = classified(
        |s| 2e-3 * (phase(s).sin() + 0.6 * (SQRT_2 * phase(s)).sin()),
        3000.0,
        1000.0,
    );
    assert_eq!(c.class, RunClass::Irregular);
    assert!(c.ptp_m > 2e-3);
}

/// x(t) of the Lorenz system (sigma 10, rho 28, beta 8/3), RK4 with dt = 0.002.
fn lorenz_x(duration_s: f64) -> Vec<(f64, f64)> {
    let rhs = |[x, y, z]: [f64; 3]| [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z];
    let axpy =
        |a: [f64; 3], k: [f64; 3], h: f64| [a[0] + h * k[0], a[1] + h * k[1], a[2] + h * k[2]];
    let dt = 0.002;
    let mut state = [1.0, 1.0, 1.0];
    let mut out = Vec::new();
    for i in 0..(duration_s / dt) as usize {
        out.push((i as f64 * dt, state[0]));
        let k1 = rhs(state);
        let k2 = rhs(axpy(state, k1, dt / 2.0));
        let k3 = rhs(axpy(state, k2, dt / 2.0));
        let k4 = rhs(axpy(state, k3, dt));
        for j in 0..3 {
            state[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    out
}

#[test]
fn chaotic_lorenz_signal_is_irregular() {
    // Time becomes distance at 40 m/s; x scaled to millimetres of lateral motion.
    let mut tracker = PeakTracker::new(SPEED_MPS * 20.0);
    for (t, x) in lorenz_x(100.0) {
        tracker.push(SPEED_MPS * t, 1e-3 * x);
    }
    let c = classify(&tracker, &Tolerances::default(), SPEED_MPS);
    assert_eq!(c.class, RunClass::Irregular);
    assert!(c.tail_maxima > 30);
}

#[test]
fn period_doubled_cycle_is_periodic_with_two_maxima_per_period() {
    let c = classified(
        |s| 3e-3 * (phase(s).sin() + 0.3 * (0.5 * phase(s)).sin()),
        3000.0,
        1000.0,
    );
    assert_eq!(c.class, RunClass::Periodic);
    assert_eq!(c.period_peaks, Some(2));
}

#[test]
fn too_short_a_tail_is_undetermined() {
    let c = classified(|s| 4e-3 * phase(s).sin(), 1000.0, 960.0);
    assert_eq!(c.class, RunClass::Undetermined);
}

#[test]
fn integrator_stop_is_unbounded_with_reason_and_distance() {
    let mut record = record_of(|s| 4e-3 * phase(s).sin(), 800.0, 400.0);
    record.mark_unbounded(UnboundedReason::FlangeClimb, 800.0);
    let c = classify(&record, &Tolerances::default(), SPEED_MPS);
    assert_eq!(c.class, RunClass::Unbounded);
    let stop = c.unbounded.unwrap();
    assert_eq!(
        (stop.reason, stop.distance_m),
        (UnboundedReason::FlangeClimb, 800.0)
    );
    assert!(c.ptp_m.is_finite() && c.y_max_m.is_finite());
}

#[test]
fn non_finite_sample_makes_the_run_unbounded_without_poisoning_metrics() {
    let mut record = record_of(|s| 4e-3 * phase(s).sin(), 600.0, 300.0);
    record.push(600.1, f64::NAN);
    record.push(600.2, 1.0);
    let c = classify(&record, &Tolerances::default(), SPEED_MPS);
    assert_eq!(c.class, RunClass::Unbounded);
    let stop = c.unbounded.unwrap();
    assert_eq!(
        (stop.reason, stop.distance_m),
        (UnboundedReason::NonFinite, 600.1)
    );
    for v in [c.y_max_m, c.y_min_m, c.y_absmax_m, c.ptp_m, c.y_last_m] {
        assert!(v.is_finite());
    }
    // The record ends at the NaN: the 1 m sample after it is not an extreme reached.
    assert!(
        (c.y_max_m - 4e-3).abs() < 1e-9 && (c.y_min_m + 4e-3).abs() < 1e-9,
        "{c:?}"
    );
    assert_eq!(c.y_last_m, record.last_y_m);
}

/// A run stopped before its tail began reports the extremes of every sample up to the stop
/// (not its last sample as max = min), p-t-p their difference; the same with a tail.
#[test]
fn unbounded_run_reports_the_extremes_reached_up_to_the_stop() {
    let growing = |s: f64| 1e-3 * (s / 50.0).exp() * phase(s).sin() + 2e-4;
    let samples: Vec<f64> = (0..=2000).map(|i| growing(i as f64 * DS_M)).collect();
    let hi = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = samples.iter().copied().fold(f64::INFINITY, f64::min);
    for tail_start in [1200.0, 150.0] {
        let mut record = record_of(growing, 200.0, tail_start);
        record.mark_unbounded(UnboundedReason::TableRangeExceeded, 200.0);
        let c = classify(&record, &Tolerances::default(), SPEED_MPS);
        assert_eq!(c.class, RunClass::Unbounded);
        assert_eq!((c.y_max_m, c.y_min_m), (hi, lo), "tail from {tail_start}");
        assert_eq!(c.ptp_m, hi - lo);
        assert_eq!(c.y_absmax_m, hi.abs().max(lo.abs()));
        assert!(hi > 30e-3 && lo < -30e-3, "{hi} {lo}");
    }
}

#[test]
fn empty_record_gives_finite_numbers() {
    let c = classify(
        &PeakTracker::<f64>::new(0.0),
        &Tolerances::default(),
        SPEED_MPS,
    );
    assert_eq!(c.class, RunClass::Undetermined);
    assert_eq!((c.y_max_m, c.y_min_m, c.ptp_m), (0.0, 0.0, 0.0));
}

#[test]
fn f32_record_classifies_like_f64() {
    let y = |s: f64| 2e-3 + 4e-3 * phase(s).sin();
    let wide = record_of(y, 2000.0, 1000.0);
    let mut narrow = PeakTracker::<f32>::new(1000.0);
    for i in 0..=20000 {
        let s = i as f64 * DS_M;
        narrow.push(s as f32, y(s) as f32);
    }
    let tol = Tolerances::default();
    let (a, b) = (
        classify(&wide, &tol, SPEED_MPS),
        classify(&narrow, &tol, SPEED_MPS),
    );
    assert_eq!(a.class, b.class);
    assert_rel(b.y_max_m, a.y_max_m, 1e-4);
    assert_rel(b.ptp_m, a.ptp_m, 1e-4);
    assert_rel(b.wavelength_m.unwrap(), a.wavelength_m.unwrap(), 1e-4);
}

#[test]
fn class_and_reason_names_round_trip() {
    for class in [
        RunClass::Stationary,
        RunClass::Periodic,
        RunClass::Unbounded,
    ] {
        assert_eq!(class.to_string().parse::<RunClass>().unwrap(), class);
    }
    let reason = UnboundedReason::TableRangeExceeded;
    assert_eq!(reason.as_str().parse::<UnboundedReason>().unwrap(), reason);
    assert!("wobbly".parse::<RunClass>().is_err());
}

#[test]
fn parabola_vertex_is_exact_for_a_parabola() {
    let y = |x: f64| 3.0 - 2.0 * (x - 0.37) * (x - 0.37);
    let (x, v) = parabola_vertex((0.0, y(0.0)), (0.5, y(0.5)), (1.2, y(1.2)));
    assert!((x - 0.37).abs() < 1e-12 && (v - 3.0).abs() < 1e-12);
}

#[test]
fn sub_micrometre_ripple_makes_no_extra_peaks() {
    let c = classified(
        |s| 4e-3 * phase(s).sin() + 3e-7 * (37.0 * phase(s)).sin(),
        2000.0,
        1000.0,
    );
    assert_eq!(c.class, RunClass::Periodic);
    assert_eq!(c.tail_maxima, 50);
    assert_rel(c.wavelength_m.unwrap(), WAVELENGTH_M, 1e-4);
}

#[test]
fn a_larger_min_swing_filters_stronger_ripple() {
    let y = |s: f64| 4e-3 * phase(s).sin() + 2e-5 * (37.0 * phase(s)).sin();
    let mut filtered = PeakTracker::with_min_swing(1000.0, 1e-4);
    let mut plain = PeakTracker::new(1000.0);
    for i in 0..=20000 {
        let s = i as f64 * DS_M;
        filtered.push(s, y(s));
        plain.push(s, y(s));
    }
    let tol = Tolerances::default();
    let c = classify(&filtered, &tol, SPEED_MPS);
    assert_eq!((c.class, c.tail_maxima), (RunClass::Periodic, 50));
    assert_rel(c.wavelength_m.unwrap(), WAVELENGTH_M, 1e-3);
    // With the default swing the ripple's own turning points are peaks too.
    assert!(classify(&plain, &tol, SPEED_MPS).tail_maxima > 50);
}

#[test]
fn uneven_sample_spacing_keeps_peaks_accurate() {
    // Steps between 0.05 and 0.15 m, as an adaptive integrator would take them.
    let mut tracker = PeakTracker::new(1000.0);
    let (mut s, mut seed) = (0.0, 12345u64);
    while s <= 2000.0 {
        tracker.push(s, 2e-3 + 4e-3 * phase(s).sin());
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        s += 0.05 + 0.1 * ((seed >> 11) as f64 / (1u64 << 53) as f64);
    }
    let c = classify(&tracker, &Tolerances::default(), SPEED_MPS);
    assert_eq!(c.class, RunClass::Periodic);
    assert_rel(c.y_max_m, 6e-3, 1e-5);
    assert_rel(c.y_min_m, -2e-3, 1e-5);
    assert_rel(c.ptp_m, 8e-3, 1e-5);
    assert_rel(c.wavelength_m.unwrap(), WAVELENGTH_M, 1e-5);
}

#[test]
fn tolerances_defaults_are_valid_and_bad_ones_rejected() {
    assert!(Tolerances::default().validate().is_ok());
    let bad = Tolerances {
        trend_tau: 1.5,
        ..Tolerances::default()
    };
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .contains("trend_tau"));
    let bad = Tolerances {
        stationary_ptp_m: f64::NAN,
        ..Tolerances::default()
    };
    assert!(bad.validate().is_err());
}
