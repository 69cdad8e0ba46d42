//! The orbit solver's cost on HSFV1, straight track (S1002/UIC60, elastic contact): one
//! Newton iteration (the base run and the 42 perturbed runs of one period, as one batch) on
//! 1 and 2 CPU threads in f64, on the CPU f32 twin and on the GPU backend (any adapter,
//! lavapipe included), each the median of `RAILSTAB_BENCH_REPEAT` (default 3) repetitions;
//! with `RAILSTAB_BENCH_BRANCH=1` also the whole default branch (`railstab orbits` from
//! 60 m/s towards 30 m/s) on all CPU threads.
//!
//! `cargo bench --bench orbits`

use railstab::analysis::orbits::{
    cycle_guess, follow_branch, linearize, solve_orbit, BranchOptions, Flow, FlowRun,
    NewtonOptions, Point, VehicleFlow, ORBIT_MAX_DT_S,
};
use railstab::ensemble::{Backend, CpuBackend};
use railstab::gpu::{GpuBackend, GpuOptions};
use railstab::simulate::{Precision, RunCase, Simulation, StepSize};
use railstab::track::Track;
use railstab::vehicle::Vehicle;
use std::time::Instant;

fn flow<'a>(sim: &'a Simulation, backend: &'a dyn Backend) -> VehicleFlow<'a> {
    VehicleFlow {
        simulation: sim,
        backend,
        track: Track::straight(),
        step: sim.step_rule(StepSize::Auto),
        max_dt: ORBIT_MAX_DT_S,
    }
}

/// Median wall time [s] of one Newton iteration's runs on `backend`: the base run, then the
/// 42 perturbed runs as one batch.
fn newton_iteration(sim: &Simulation, backend: &dyn Backend, orbit: &Point, fd: f64) -> f64 {
    let flow = flow(sim, backend);
    let steps = railstab::analysis::orbits::steps_for(&flow, orbit.period, orbit.param);
    let repeat: usize = std::env::var("RAILSTAB_BENCH_REPEAT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let options = NewtonOptions {
        fd_step: fd,
        ..NewtonOptions::default()
    };
    let mut times: Vec<f64> = (0..repeat.max(1))
        .map(|_| {
            let clock = Instant::now();
            let base = FlowRun {
                param: orbit.param,
                period: orbit.period,
                steps,
                start: orbit.start.clone(),
            };
            let end = flow.run(&[base]).pop().unwrap().unwrap();
            linearize(&flow, orbit, &end, steps, false, &options).unwrap();
            clock.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn main() {
    let sim = Simulation::from_profiles(Vehicle::hsfv1(), "s1002", "uic60").unwrap();
    let mut batch = sim.clone();
    batch.batch_early_stop = false;
    let cpu2 = CpuBackend::new(batch.clone(), 2);
    let step = sim.step_rule(StepSize::Auto);
    let run = sim
        .run(
            &RunCase {
                track: Track::straight(),
                speed_mps: 60.0,
                y0_m: 4.5e-3,
                yaw0_rad: 0.0,
                distance_m: 3000.0,
                dt_s: step.dt_at(60.0),
                precision: Precision::F64,
                early_stop: true,
            },
            None,
        )
        .unwrap();
    let f = flow(&sim, &cpu2);
    let guess = cycle_guess(&f, 60.0, &run.final_state, 10.0).unwrap();
    let orbit = solve_orbit(&f, &guess, &NewtonOptions::default()).unwrap();
    let point = orbit.point();
    println!(
        "orbit at 60 m/s: period {:.4} s, {} RK4 steps of {:.2e} s per run",
        orbit.period,
        orbit.steps,
        orbit.period / orbit.steps as f64
    );
    let cpu1 = CpuBackend::new(batch.clone(), 1);
    let t1 = newton_iteration(&sim, &cpu1, &point, 1e-6);
    let t2 = newton_iteration(&sim, &cpu2, &point, 1e-6);
    let mut twin = batch.clone();
    twin.set_precision(Precision::F32);
    let f32_2 = CpuBackend::new(twin, 2);
    let t32 = newton_iteration(&sim, &f32_2, &point, 1e-2);
    println!("one Newton iteration (1 + 42 runs of one period):");
    println!("  cpu f64, 1 thread : {t1:.3} s");
    println!(
        "  cpu f64, 2 threads: {t2:.3} s ({:.2}x one thread)",
        t1 / t2
    );
    println!("  cpu f32, 2 threads: {t32:.3} s ({:.2}x f64)", t2 / t32);
    match GpuBackend::new(batch.clone(), GpuOptions::default()) {
        Ok(gpu) => {
            let tg = newton_iteration(&sim, &gpu, &point, 1e-2);
            println!(
                "  gpu ({}): {tg:.3} s ({:.2}x cpu f64 on 2 threads)",
                gpu.name(),
                t2 / tg
            );
        }
        Err(err) => println!("  gpu: not run ({err})"),
    }
    if std::env::var("RAILSTAB_BENCH_BRANCH").as_deref() == Ok("1") {
        let all = CpuBackend::new(batch, 0);
        let f = flow(&sim, &all);
        let options = BranchOptions {
            param_range: (30.0, 60.0),
            direction: -1.0,
            ds: 1.0,
            ds_min: 1e-3,
            ds_max: 2.0,
            max_param_step: 1.0,
            min_ptp: 5e-5,
            max_points: 200,
            newton: NewtonOptions::default(),
        };
        let clock = Instant::now();
        let branch = follow_branch(&f, &point, &options, |_| {}).unwrap();
        println!(
            "whole straight-track branch from 60 m/s ({}): {} orbits in {:.1} s, folds {:?}, Hopf {:?}",
            all.name(),
            branch.points.len(),
            clock.elapsed().as_secs_f64(),
            branch.folds,
            branch.hopf
        );
    }
}
