//! The orbit solver on a system with a closed-form answer: the Hopf normal form with a
//! quintic term (a subcritical Hopf point at `lambda = 0` and a fold of cycles at
//! `lambda = -1/4`), an amplitude-dependent frequency and a stiff decoupled direction.
//!
//! ```text
//! r' = (lambda + r^2 - r^4) r,  theta' = omega + b r^2,  z' = -kappa z
//! ```
//! Orbits: `r^2 = (1 +- sqrt(1 + 4 lambda)) / 2`, period `2 pi / (omega + b r^2)`,
//! multipliers `1`, `exp(2 r^2 (1 - 2 r^2) T)` (radial) and `exp(-kappa T)`.

use super::*;
use crate::integrate::OdeSystem;

const OMEGA: f64 = 1.0;
const B: f64 = 0.5;
const KAPPA: f64 = 20.0;

struct NormalForm {
    lambda: f64,
}

impl OdeSystem<f64> for NormalForm {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, s: &[f64], ds: &mut [f64]) {
        let (x, y, z) = (s[0], s[1], s[2]);
        let r2 = x * x + y * y;
        let grow = self.lambda + r2 - r2 * r2;
        let turn = OMEGA + B * r2;
        ds[0] = grow * x - turn * y;
        ds[1] = grow * y + turn * x;
        ds[2] = -KAPPA * z;
    }
}

struct NormalFormFlow;

impl Flow for NormalFormFlow {
    type System = NormalForm;
    fn system(&self, lambda: f64) -> Result<NormalForm, String> {
        Ok(NormalForm { lambda })
    }
    fn dim(&self) -> usize {
        3
    }
    fn max_step(&self, _: f64) -> f64 {
        0.005
    }
    fn scales(&self) -> Vec<f64> {
        vec![1.0; 3]
    }
    fn section(&self) -> Section {
        Section {
            index: 1,
            value: 0.0,
        }
    }
    fn observed(&self) -> usize {
        0
    }
    fn runner(&self) -> String {
        "rayon".to_string()
    }
    fn run(&self, runs: &[FlowRun]) -> Vec<Result<Vec<f64>, String>> {
        run_on_pool(self, runs)
    }
}

/// The closed-form orbit at `lambda`: radius, period, radial multiplier.
fn exact(lambda: f64, large: bool) -> (f64, f64, f64) {
    let root = (1.0 + 4.0 * lambda).sqrt();
    let r2 = (1.0 + if large { root } else { -root }) / 2.0;
    let period = std::f64::consts::TAU / (OMEGA + B * r2);
    (
        r2.sqrt(),
        period,
        (2.0 * r2 * (1.0 - 2.0 * r2) * period).exp(),
    )
}

fn options() -> NewtonOptions {
    NewtonOptions {
        tolerance: 1e-11,
        fd_step: 1e-8,
        ..NewtonOptions::default()
    }
}

/// Checks an orbit against the closed form to 1e-6 (multipliers to `multiplier_tol`).
fn check(orbit: &Orbit, large: bool) {
    check_within(orbit, large, 1e-6)
}

fn check_within(orbit: &Orbit, large: bool, multiplier_tol: f64) {
    let (r, period, radial) = exact(orbit.param, large);
    let m = &orbit.floquet.multipliers;
    assert!(
        (orbit.ptp() / 2.0 - r).abs() < 1e-6,
        "{} vs {r}",
        orbit.ptp()
    );
    assert!(
        (orbit.period - period).abs() < 1e-6,
        "{} vs {period}",
        orbit.period
    );
    let trivial = orbit.floquet.trivial_error();
    assert!(
        trivial < multiplier_tol,
        "{} {:?}",
        orbit.param,
        orbit.floquet
    );
    let others: Vec<f64> = m
        .iter()
        .filter(|&&mu| mu != orbit.floquet.trivial)
        .map(|mu| {
            assert!(mu.im.abs() < 1e-6, "{mu}");
            mu.re
        })
        .collect();
    let stiff = (-KAPPA * period).exp();
    let mut expected = [radial, stiff];
    expected.sort_by(|a, b| b.total_cmp(a));
    assert_eq!(others.len(), 2);
    for (got, want) in others.iter().zip(expected) {
        assert!(
            (got - want).abs() < multiplier_tol,
            "multiplier {got} vs {want}"
        );
    }
    assert_eq!(orbit.floquet.stable, radial < 1.0);
}

#[test]
fn stable_orbit_from_a_rough_guess_matches_the_closed_form() {
    let (r, period, _) = exact(0.5, true);
    let guess = Point {
        start: vec![-1.15 * r, 0.05, 0.2],
        period: 1.1 * period,
        param: 0.5,
    };
    let orbit = solve_orbit(&NormalFormFlow, &guess, &options()).unwrap();
    check(&orbit, true);
    assert!(orbit.floquet.stable && orbit.newton_iterations >= 2);
}

#[test]
fn unstable_orbit_between_fold_and_hopf_matches_the_closed_form() {
    let (r, period, _) = exact(-0.1, false);
    let guess = Point {
        start: vec![-1.05 * r, 0.0, 0.01],
        period: 0.98 * period,
        param: -0.1,
    };
    let orbit = solve_orbit(&NormalFormFlow, &guess, &options()).unwrap();
    check(&orbit, false);
    assert!(!orbit.floquet.stable && orbit.floquet.max_abs > 1.0);
}

#[test]
fn a_settled_trajectory_gives_a_guess_that_converges() {
    let guess = cycle_guess(&NormalFormFlow, 0.5, &[0.3, 0.0, 0.5], 60.0).unwrap();
    let (r, period, _) = exact(0.5, true);
    assert!((guess.start[0] + r).abs() < 1e-3 && guess.start[1].abs() < 1e-9);
    assert!((guess.period - period).abs() < 1e-3 * period);
    check(
        &solve_orbit(&NormalFormFlow, &guess, &options()).unwrap(),
        true,
    );
    // At lambda = -0.5 every trajectory decays: no guess, and a message saying so.
    let err = cycle_guess(&NormalFormFlow, -0.5, &[0.3, 0.0, 0.5], 60.0).unwrap_err();
    assert!(err.to_string().contains("not settled"), "{err}");
}

#[test]
fn newton_without_an_orbit_reports_a_failure() {
    // No orbit exists at lambda = -0.5: the iteration must fail with a message, not panic.
    let guess = Point {
        start: vec![-0.6, 0.0, 0.0],
        period: 5.0,
        param: -0.5,
    };
    let err = solve_orbit(&NormalFormFlow, &guess, &options()).unwrap_err();
    assert!(err.to_string().contains("-0.5"), "{err}");
}

#[test]
fn continuation_passes_the_fold_and_ends_in_the_hopf_point() {
    let (r, period, _) = exact(0.5, true);
    let guess = Point {
        start: vec![-r, 0.0, 0.0],
        period,
        param: 0.5,
    };
    let settings = BranchOptions {
        param_range: (-1.0, 1.0),
        direction: -1.0,
        ds: 0.05,
        ds_min: 1e-4,
        ds_max: 0.1,
        max_param_step: 0.1,
        min_ptp: 0.05,
        max_points: 400,
        newton: options(),
    };
    let mut seen = 0;
    let branch = follow_branch(&NormalFormFlow, &guess, &settings, |_| seen += 1).unwrap();
    assert_eq!(seen, branch.points.len());
    assert_eq!(branch.end, BranchEnd::Hopf, "{}", branch.end);
    assert_eq!(branch.folds.len(), 1, "{:?}", branch.folds);
    assert!((branch.folds[0] + 0.25).abs() < 1e-4, "{:?}", branch.folds);
    let hopf = branch.hopf.unwrap();
    assert!(hopf.abs() < 1e-3, "Hopf at {hopf}");
    for p in &branch.points {
        // Before the fold the large, stable orbit; after it the small, unstable one. Next to
        // the fold the radial and trivial multipliers approach a double 1 (a Jordan block),
        // where the eigenvalues' sensitivity to the finite-difference error grows.
        let large = p.dparam_ds < 0.0;
        let near_fold = (p.orbit.param + 0.25).abs() < 0.01;
        check_within(&p.orbit, large, if near_fold { 1e-5 } else { 1e-6 });
    }
    let stable = branch
        .points
        .iter()
        .filter(|p| p.orbit.floquet.stable)
        .count();
    assert!(stable > 2 && stable < branch.points.len() - 2);
    eprintln!(
        "{} orbits, fold {:.6}, Hopf {hopf:.6}",
        branch.points.len(),
        branch.folds[0]
    );
}
