//! Slow validation (ignored by default; run with `cargo test --release --test
//! critical_speed_methods -- --ignored`): on HSFV1, S1002/UIC60, straight track, v_n from the
//! sweep, from ramping and from continuation agree within 2 m/s.
//!
//! The sweep is the map's: speeds in 1 m/s steps, each from a range of initial
//! displacements y0 (0.5 to 5 mm in 0.5 mm steps), v_n being the lowest speed at which some
//! y0 ends on a limit cycle (the definition of v_n: the lowest speed at which a stable cycle
//! exists); the runs that decide it are run again without early stop and must hunt too. The
//! single-y0 sweep (4.5 mm, the reference study's) is printed: it only bounds v_n from
//! above, because between the fold and a higher speed the cycle's basin need not contain
//! that one y0.

use railstab::analysis::critical::{critical_speeds, is_hunting, SweepPoint};
use railstab::analysis::descent::{continuation, ramp, ContinuationConfig, Descent, RampConfig};
use railstab::ensemble::{Case, Simulator};
use railstab::simulate::{Simulation, StepSize};
use railstab::track::{CantRule, Track, Turn};
use railstab::vehicle::Vehicle;
use rayon::prelude::*;

fn simulation() -> Simulation {
    Simulation::from_profiles(Vehicle::hsfv1(), "s1002", "uic60").unwrap()
}

fn case(sim: &Simulation, v: f64, y0: f64, initial_state: Option<Vec<f64>>) -> Case {
    Case {
        v_mps: v,
        radius_m: f64::INFINITY,
        turn: Turn::Right,
        cant: CantRule::default(),
        y0_m: y0,
        yaw0_rad: 0.0,
        distance_m: 2000.0,
        dt_s: sim.step_rule(StepSize::Auto).dt_at(v),
        initial_state,
    }
}

#[test]
#[ignore]
fn sweep_ramp_and_continuation_agree_on_v_n() {
    let sim = simulation();
    // Around the onset with the elastic contact tables (v_c = 58.6 m/s; the rigid tables'
    // 1 mm cycle near 20 m/s is gone: every y0 up to 5 mm decays from 5 to 57 m/s).
    let speeds: Vec<f64> = (50..=64).map(f64::from).collect();
    let y0s: Vec<f64> = (1..=10).map(|k| 0.5e-3 * k as f64).collect();
    let grid: Vec<(f64, f64)> = speeds
        .iter()
        .flat_map(|&v| y0s.iter().map(move |&y0| (v, y0)))
        .collect();
    let sweep: Vec<(f64, SweepPoint)> = grid
        .par_iter()
        .map(|&(v, y0)| {
            let s = sim.simulate(&case(&sim, v, y0, None));
            let point = SweepPoint {
                v_mps: v,
                class: s.class(),
                ptp_m: s.ptp_m,
            };
            (y0, point)
        })
        .collect();
    let points: Vec<SweepPoint> = sweep.iter().map(|(_, p)| *p).collect();
    let v_sweep = critical_speeds(&points, None).v_n_mps.expect("sweep v_n");
    let reference_y0: Vec<SweepPoint> = sweep
        .iter()
        .filter(|(y0, _)| (y0 - 0.0045).abs() < 1e-12)
        .map(|(_, p)| *p)
        .collect();
    let v_single = critical_speeds(&reference_y0, None).v_n_mps;
    println!("single-y0 sweep (4.5 mm): v_n {v_single:?}");
    // The runs that decide v_n hunt on their full distance too (not only up to an early
    // stop on their cycle).
    let full_runs = Simulation {
        batch_early_stop: false,
        ..sim.clone()
    };
    for (y0, _) in sweep
        .iter()
        .filter(|(_, p)| p.v_mps == v_sweep && is_hunting(p.class, p.ptp_m))
    {
        let s = full_runs.simulate(&case(&sim, v_sweep, *y0, None));
        assert!(
            is_hunting(s.class(), s.ptp_m) && s.settled_m.is_none(),
            "{v_sweep} m/s from y0 {y0}: full run {s:?}"
        );
    }
    let descent = |from_mps, to_mps| Descent {
        track: Track::straight(),
        from_mps,
        to_mps,
        y0_m: 0.0045,
        dt: StepSize::Auto,
    };
    let config = RampConfig {
        descent: descent(64.0, 46.0),
        rate_per_km: 0.5,
    };
    let v_ramp = ramp(&sim, &config).unwrap().v_n_mps.expect("ramp v_n");
    let config = ContinuationConfig {
        descent: descent(64.0, 50.0),
        step_mps: 1.0,
        distance_m: 2000.0,
        early_stop: sim.batch_early_stop,
    };
    let v_cont = continuation(&sim, &config, |_| {})
        .unwrap()
        .v_n_mps
        .expect("continuation v_n");
    println!("v_n: sweep {v_sweep}, ramp {v_ramp:.2}, continuation {v_cont}");
    // All three within 2 m/s. Measured with the Hertz-consistent region: sweep 59, ramp
    // 57.80, continuation 59 (README). With Kik and Piotrowski's region continuation sat
    // 2 m/s above the other two (51, 50.33, 53): between the folds of the small and of the
    // large cycles the small cycles were torus-unstable over 5 m/s, and a series run could
    // drift off them and decay.
    let disagree = format!("sweep {v_sweep}, ramp {v_ramp}, continuation {v_cont}");
    for (a, b) in [(v_sweep, v_ramp), (v_sweep, v_cont), (v_ramp, v_cont)] {
        assert!((a - b).abs() <= 2.0, "{disagree}");
    }
}
