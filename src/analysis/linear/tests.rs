//! Linear analysis against the closed-form suspended wheelset, and against a direct
//! simulation of the same model.

use super::wheelset::{LinearWheelset, WheelsetParams};
use super::*;
use crate::integrate::{run_fixed, Control, OdeSystem};

fn wheelset_jacobian(params: WheelsetParams, v: f64) -> Result<DMatrix<f64>, LinearError> {
    let sys = LinearWheelset {
        params,
        speed_mps: v,
    };
    jacobian(&sys, 0.0, &[0.0; 4], FdStep::default())
}

/// The polynomial `sum coeffs[k] s^(4-k)` at `s`, relative to the sum of its terms' sizes.
fn relative_residual(coeffs: &[f64; 5], s: Complex<f64>) -> f64 {
    let mut value = Complex::new(0.0, 0.0);
    let mut size = 0.0;
    for (k, &c) in coeffs.iter().enumerate() {
        let term = c * s.powi(4 - k as i32);
        value += term;
        size += term.norm();
    }
    value.norm() / size
}

#[test]
fn jacobian_of_the_wheelset_matches_its_equations() {
    let p = WheelsetParams::example();
    let v = 30.0;
    let jac = wheelset_jacobian(p, v).unwrap();
    let (m, i, e0) = (p.mass_kg, p.yaw_inertia_kgm2, p.contact_semi_distance_m);
    let (a, b) = (2.0 * p.f22_n, 2.0 * p.f11_n * e0 * e0);
    let c = 2.0 * p.f11_n * e0 * p.conicity / p.rolling_radius_m;
    let (ky, kpsi) = (p.lateral_stiffness_n_per_m, p.yaw_stiffness_nm_per_rad);
    #[rustfmt::skip]
    let expected = DMatrix::from_row_slice(4, 4, &[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -ky / m, a / m, -a / (m * v), 0.0,
        -c / i, -kpsi / i, 0.0, -b / (i * v),
    ]);
    for (got, want) in jac.iter().zip(expected.iter()) {
        assert!(
            (got - want).abs() <= 1e-7 * want.abs().max(1.0),
            "{jac} vs {expected}"
        );
    }
}

#[test]
fn jacobian_rejects_wrong_length_and_non_finite_rates() {
    let sys = LinearWheelset {
        params: WheelsetParams::example(),
        speed_mps: 30.0,
    };
    let err = jacobian(&sys, 0.0, &[0.0; 3], FdStep::default()).unwrap_err();
    assert_eq!(
        err,
        LinearError::DimensionMismatch {
            expected: 4,
            got: 3
        }
    );
    let standing = LinearWheelset {
        speed_mps: 0.0,
        ..sys
    };
    assert!(matches!(
        jacobian(&standing, 0.0, &[0.0; 4], FdStep::default()),
        Err(LinearError::NonFiniteJacobian { .. })
    ));
}

#[test]
fn eigenvalues_are_roots_of_the_characteristic_polynomial() {
    let p = WheelsetParams::example();
    for v in [5.0, 30.0, 43.0, 60.0] {
        let eigs = eigenvalues(&wheelset_jacobian(p, v).unwrap()).unwrap();
        assert_eq!(eigs.len(), 4);
        let poly = p.characteristic_polynomial(v);
        for &s in &eigs {
            assert!(
                relative_residual(&poly, s) < 1e-6,
                "v {v}: {s} gives {}",
                relative_residual(&poly, s)
            );
        }
        assert!(
            eigs.windows(2).all(|w| w[0].re >= w[1].re),
            "not sorted: {eigs:?}"
        );
    }
}

#[test]
fn modes_of_a_block_diagonal_matrix() {
    // Blocks [[sigma, omega], [-omega, sigma]] have eigenvalues sigma ± i omega.
    #[rustfmt::skip]
    let m = DMatrix::from_row_slice(5, 5, &[
        -1.0, 6.0, 0.0, 0.0, 0.0,
        -6.0, -1.0, 0.0, 0.0, 0.0,
        0.0, 0.0, -0.1, 2.0, 0.0,
        0.0, 0.0, -2.0, -0.1, 0.0,
        0.0, 0.0, 0.0, 0.0, 0.5,
    ]);
    let eigs = eigenvalues(&m).unwrap();
    assert!((max_real_part(&eigs) - 0.5).abs() < 1e-12);
    assert!((growth_rate(&eigs, 0.1).unwrap() + 0.1).abs() < 1e-12);
    let least = least_damped_oscillatory(&eigs, 0.1).unwrap();
    assert!((least.frequency_hz - 2.0 / std::f64::consts::TAU).abs() < 1e-12);
    let zeta = 0.1 / (0.01_f64 + 4.0).sqrt();
    assert!((least.damping_ratio - zeta).abs() < 1e-12);
    assert!(least_damped_oscillatory(&eigs, 10.0).is_none());
}

#[test]
fn eigenvalues_reject_bad_matrices() {
    assert!(matches!(
        eigenvalues(&DMatrix::zeros(2, 3)),
        Err(LinearError::BadMatrix { .. })
    ));
    let mut m = DMatrix::identity(3, 3);
    m[(1, 2)] = f64::NAN;
    assert!(matches!(
        eigenvalues(&m),
        Err(LinearError::BadMatrix { .. })
    ));
}

fn critical_of(params: WheelsetParams, v_lo: f64, v_hi: f64) -> Option<CriticalSpeed> {
    let opts = CriticalSpeedOptions::default();
    critical_speed(|v| wheelset_jacobian(params, v), v_lo, v_hi, 1.0, &opts).unwrap()
}

#[test]
fn critical_speed_matches_routh_hurwitz() {
    for params in [
        WheelsetParams::example(),
        WheelsetParams {
            yaw_stiffness_nm_per_rad: 4.0e6,
            lateral_stiffness_n_per_m: 2.0e6,
            ..WheelsetParams::example()
        },
        WheelsetParams {
            conicity: 0.05,
            ..WheelsetParams::example()
        },
    ] {
        let closed = params.critical_speed_closed_form().unwrap();
        let found = critical_of(params, 5.0, 150.0).unwrap();
        let error = (found.v_c_mps - closed).abs() / closed;
        assert!(
            error < 0.01,
            "v_c {} vs closed form {closed}",
            found.v_c_mps
        );
        assert!(found.bracket_mps.1 - found.bracket_mps.0 <= 1e-3);
        let frequency_error = (found.mode.frequency_hz - params.hopf_frequency_hz()).abs()
            / params.hopf_frequency_hz();
        assert!(
            frequency_error < 0.01,
            "{} Hz vs {} Hz",
            found.mode.frequency_hz,
            params.hopf_frequency_hz()
        );
        assert!(found.mode.growth_rate().abs() < 1e-3);
    }
}

#[test]
fn critical_speed_is_none_when_stable_in_range() {
    let closed = WheelsetParams::example()
        .critical_speed_closed_form()
        .unwrap();
    assert!(critical_of(WheelsetParams::example(), 5.0, 0.9 * closed).is_none());
}

#[test]
fn critical_speed_rejects_bad_scans_and_passes_errors_on() {
    let opts = CriticalSpeedOptions::default();
    let p = WheelsetParams::example();
    let scan = |lo, hi, step| critical_speed(|v| wheelset_jacobian(p, v), lo, hi, step, &opts);
    assert!(matches!(
        scan(0.0, 10.0, 1.0),
        Err(LinearError::InvalidScan { field: "v_lo", .. })
    ));
    assert!(matches!(
        scan(10.0, 10.0, 1.0),
        Err(LinearError::InvalidScan { field: "v_hi", .. })
    ));
    assert!(matches!(
        scan(1.0, 10.0, -1.0),
        Err(LinearError::InvalidScan { field: "step", .. })
    ));
    let failing = critical_speed(
        |_| Err(LinearError::NoMode { v: 1.0 }),
        1.0,
        10.0,
        1.0,
        &opts,
    );
    assert_eq!(failing, Err(LinearError::NoMode { v: 1.0 }));
}

/// The wheelset plus a state with zero rate (a rigid-body coordinate): its zero eigenvalue
/// must not be taken for a crossing.
struct WithRigidBodyMode(LinearWheelset);

impl OdeSystem<f64> for WithRigidBodyMode {
    fn dim(&self) -> usize {
        5
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.0.rhs(t, &x[..4], &mut dxdt[..4]);
        dxdt[4] = 1e-12 * (x[0] + x[4]).sin();
    }
}

#[test]
fn critical_speed_ignores_a_rigid_body_eigenvalue() {
    let params = WheelsetParams::example();
    let jac = |v| {
        let sys = WithRigidBodyMode(LinearWheelset {
            params,
            speed_mps: v,
        });
        jacobian(&sys, 0.0, &[0.0; 5], FdStep::default())
    };
    let eigs = eigenvalues(&jac(20.0).unwrap()).unwrap();
    assert!(
        max_real_part(&eigs) >= 0.0,
        "the fixture should have a non-negative real eigenvalue"
    );
    // Counting real eigenvalues too, the zero mode makes the system look unstable at every
    // speed and hides the crossing.
    let with_real = CriticalSpeedOptions {
        min_frequency_hz: 0.0,
        ..CriticalSpeedOptions::default()
    };
    assert_eq!(critical_speed(jac, 5.0, 150.0, 1.0, &with_real), Ok(None));
    let found = critical_speed(jac, 5.0, 150.0, 1.0, &CriticalSpeedOptions::default())
        .unwrap()
        .unwrap();
    let closed = params.critical_speed_closed_form().unwrap();
    assert!((found.v_c_mps - closed).abs() / closed < 0.01);
}

/// Growth rate of `y` in an RK4 run at speed `v`: the slope of ln(peak) over the maxima
/// after `settle_s` (each refined by the parabola through its three samples).
fn simulated_growth_rate(params: WheelsetParams, v: f64, duration_s: f64, settle_s: f64) -> f64 {
    let sys = LinearWheelset {
        params,
        speed_mps: v,
    };
    let dt = 1e-4;
    let mut last3 = [(0.0, 0.0); 3];
    let mut peaks = Vec::new();
    run_fixed(
        &sys,
        &[1e-3, 0.0, 0.0, 0.0],
        dt,
        (duration_s / dt) as u64,
        |n, t, x: &[f64]| {
            last3 = [last3[1], last3[2], (t, x[0])];
            if n >= 2 && t > settle_s && last3[1].1 > last3[0].1 && last3[1].1 >= last3[2].1 {
                peaks.push(crate::classify::parabola_vertex(
                    last3[0], last3[1], last3[2],
                ));
            }
            Control::Continue
        },
    )
    .unwrap();
    assert!(peaks.len() >= 4, "too few peaks: {peaks:?}");
    let (first, last) = (peaks[0], peaks[peaks.len() - 1]);
    (last.1 / first.1).ln() / (last.0 - first.0)
}

#[test]
fn growth_rate_above_critical_speed_matches_simulation() {
    let params = WheelsetParams::example();
    let v = 1.15 * params.critical_speed_closed_form().unwrap();
    let eigs = eigenvalues(&wheelset_jacobian(params, v).unwrap()).unwrap();
    let linear = growth_rate(&eigs, 0.1).unwrap();
    assert!(linear > 0.0);
    let simulated = simulated_growth_rate(params, v, 3.0, 1.0);
    assert!(
        (simulated - linear).abs() / linear < 0.02,
        "simulated {simulated} vs eigenvalue {linear} 1/s"
    );
}

#[test]
fn unsuspended_wheelset_at_low_speed_has_klingel_wavelength() {
    let params = WheelsetParams::example().unsuspended();
    let v = 2.0;
    let eigs = eigenvalues(&wheelset_jacobian(params, v).unwrap()).unwrap();
    let mode = least_damped_oscillatory(&eigs, 0.01).unwrap();
    let wavelength = v / mode.frequency_hz;
    let klingel = params.kinematic_wavelength_m();
    assert!(
        (wavelength - klingel).abs() / klingel < 0.01,
        "{wavelength} m vs Klingel {klingel} m"
    );
    // Without suspension the wheelset is unstable at every speed (S = 0 in Routh–Hurwitz).
    assert!(params.critical_speed_closed_form().is_none());
    assert!(mode.growth_rate() > 0.0);
}

/// Speeds without a Jacobian (as a sharp curve's speeds without a stationary solution):
/// the scan keeps them with their reason, and the critical speed is found between the
/// speeds that have one — the same v_c when the gaps lie away from it, the crossing
/// between the neighbours of a gap that hides the grid's own bracket, and the bracket
/// reached when the bisection meets a gap.
#[test]
fn speeds_without_a_jacobian_are_skipped() {
    let opts = CriticalSpeedOptions::default();
    let p = WheelsetParams::example();
    let closed = p.critical_speed_closed_form().unwrap();
    let whole = critical_of(p, 5.0, 150.0).unwrap();
    let grid_below = (closed - 5.0).floor() + 5.0;
    fn failing_at(
        p: WheelsetParams,
        bad: impl Fn(f64) -> bool,
    ) -> impl FnMut(f64) -> Result<DMatrix<f64>, LinearError> {
        move |v: f64| {
            if bad(v) {
                Err(LinearError::NoMode { v })
            } else {
                wheelset_jacobian(p, v)
            }
        }
    }
    // Gaps away from the crossing.
    let far = |v: f64| v == 6.0 || v == grid_below + 3.0;
    let found = critical_speed(failing_at(p, far), 5.0, 150.0, 1.0, &opts).unwrap();
    assert_eq!(found, Some(whole));
    let speeds: Vec<f64> = (5..12).map(f64::from).collect();
    let scan = stability_scan(failing_at(p, far), &speeds, &opts).unwrap();
    assert_eq!(scan.len(), speeds.len());
    assert!(scan[1].failure.as_deref().is_some_and(|w| w.contains("6")));
    assert!(scan[1].growth_rate.is_none() && scan[0].failure.is_none());
    // The grid speed just above v_c fails: no bracket between neighbours there (stable
    // below the gap, unstable above it), so the next one is searched from the gap on.
    let above = |v: f64| v == grid_below + 1.0;
    let skipped = critical_speed(failing_at(p, above), 5.0, 150.0, 1.0, &opts).unwrap();
    assert!(
        skipped.is_none_or(|c| c.v_c_mps > grid_below + 1.0),
        "{skipped:?}"
    );
    // The bisection meets a gap: it ends on the bracket it has, which holds v_c.
    let inside = |v: f64| v > grid_below + 0.2 && v < grid_below + 0.8 && v != grid_below;
    let coarse = critical_speed(failing_at(p, inside), 5.0, 150.0, 1.0, &opts)
        .unwrap()
        .unwrap();
    let (lo, hi) = coarse.bracket_mps;
    assert!(
        lo <= closed && closed <= hi + 1e-9 && hi - lo > 1e-3,
        "{coarse:?}"
    );
    // No speed has one: the first speed's error.
    let none = critical_speed(failing_at(p, |_| true), 5.0, 150.0, 1.0, &opts);
    assert_eq!(none, Err(LinearError::NoMode { v: 5.0 }));
    let none = stability_scan(failing_at(p, |_| true), &speeds, &opts);
    assert_eq!(none, Err(LinearError::NoMode { v: 5.0 }));
}
