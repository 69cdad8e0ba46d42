//! The orbit solver's monodromy columns on the GPU backend: one batch of the base run and
//! 42 perturbed ones (f32 on the device), against the same batch on the CPU f32 twin and
//! the f64 reference.

use super::{linearize, Flow, FlowRun, NewtonOptions, Point, VehicleFlow};
use crate::ensemble::{Backend, Case, CpuBackend};
use crate::gpu::tests::gpu;
use crate::gpu::{GpuBackend, GpuOptions};
use crate::simulate::fixtures::hsfv1;
use crate::simulate::{Precision, StepSize};
use crate::track::Track;

/// The flow of HSFV1 on straight track with batches on `backend`.
fn flow(backend: &dyn Backend) -> VehicleFlow<'_> {
    VehicleFlow {
        simulation: hsfv1(),
        backend,
        track: Track::straight(),
        step: hsfv1().step_rule(StepSize::Auto),
        max_dt: 5e-5,
    }
}

/// `d phi / d x0` over `point` on `backend` (f32 finite differences of 1e-2 of each scale).
fn monodromy(backend: &dyn Backend, point: &Point, steps: u64) -> nalgebra::DMatrix<f64> {
    let flow = flow(backend);
    let run = FlowRun {
        param: point.param,
        period: point.period,
        steps,
        start: point.start.clone(),
    };
    let end = flow.run(&[run]).pop().unwrap().unwrap();
    let options = NewtonOptions {
        fd_step: 1e-2,
        ..NewtonOptions::default()
    };
    linearize(&flow, point, &end, steps, false, &options)
        .unwrap()
        .monodromy
}

/// Over a third of a hunting period at 60 m/s from 3 mm, the GPU's columns are the CPU f32
/// twin's to within the twin's own distance from f64 (the batch's runs differ by rounding
/// only), so whatever precision f32 columns have, the GPU has it too.
#[test]
fn monodromy_columns_on_the_gpu_match_the_cpu_f32_twin() {
    if gpu().is_none() {
        return;
    }
    let sim = hsfv1();
    let mut batch = sim.clone();
    batch.batch_early_stop = false;
    let case = Case {
        v_mps: 60.0,
        radius_m: f64::INFINITY,
        turn: crate::track::Turn::Left,
        cant: crate::track::CantRule::Given { cant_m: 0.0 },
        y0_m: 3e-3,
        yaw0_rad: 0.0,
        distance_m: 100.0,
        dt_s: 5e-5,
        initial_state: None,
    };
    let start = sim.prepare(&case, Precision::F64).unwrap().x0;
    let point = Point {
        start,
        period: 0.05,
        param: 60.0,
    };
    let steps = 1000;
    let gpu = GpuBackend::new(batch.clone(), GpuOptions::default()).unwrap();
    let mut twin = batch.clone();
    twin.set_precision(Precision::F32);
    let cpu32 = CpuBackend::new(twin, 0);
    let cpu64 = CpuBackend::new(batch, 0);
    let clock = std::time::Instant::now();
    let m_gpu = monodromy(&gpu, &point, steps);
    let gpu_s = clock.elapsed().as_secs_f64();
    let m32 = monodromy(&cpu32, &point, steps);
    let m64 = monodromy(&cpu64, &point, steps);
    let scale = m64.abs().max();
    let (gpu_vs_twin, twin_vs_f64) = ((&m_gpu - &m32).abs().max(), (&m32 - &m64).abs().max());
    eprintln!(
        "monodromy over 0.05 s (43 runs of 1000 steps, GPU {gpu_s:.2} s): max |entry| {scale:.3}, \
         GPU - f32 twin {gpu_vs_twin:.2e}, f32 twin - f64 {twin_vs_f64:.2e}"
    );
    assert!(m_gpu.iter().all(|v| v.is_finite()));
    assert!(
        gpu_vs_twin <= twin_vs_f64.max(1e-3 * scale),
        "{gpu_vs_twin} vs {twin_vs_f64}"
    );
    assert!(
        twin_vs_f64 < 0.05 * scale,
        "f32 columns off by {twin_vs_f64} of {scale}"
    );
}
