//! The batch engine without the vehicle model: per-case overhead of `run_batch` (a simulator
//! that does nothing, rows streamed to a CSV) and the scaling of the CPU backend from 1 to 2
//! threads on cases of fixed, equal work (RK4 of a damped oscillator).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use railstab::classify::{Classification, RunClass};
use railstab::ensemble::{run_batch, Case, CaseGrid, CpuBackend, RunOptions, Simulator, Summary};
use railstab::track::{CantRule, Turn};

/// Reports every case stationary without computing anything.
struct Idle;

impl Simulator for Idle {
    fn simulate(&self, case: &Case) -> Summary {
        Summary::classified(&stationary(case.y0_m), None, None)
    }
}

/// `steps` RK4 steps of y'' + 2 zeta w y' + w^2 y = 0 from y0: a fixed amount of work.
struct Oscillator {
    steps: usize,
}

impl Simulator for Oscillator {
    fn simulate(&self, case: &Case) -> Summary {
        let (w, zeta, h) = (
            2.0 * std::f64::consts::PI * (1.0 + case.v_mps / 70.0),
            0.05,
            case.dt_s,
        );
        let f = |y: f64, v: f64| (v, -2.0 * zeta * w * v - w * w * y);
        let (mut y, mut v) = (case.y0_m, 0.0);
        for _ in 0..self.steps {
            let k1 = f(y, v);
            let k2 = f(y + 0.5 * h * k1.0, v + 0.5 * h * k1.1);
            let k3 = f(y + 0.5 * h * k2.0, v + 0.5 * h * k2.1);
            let k4 = f(y + h * k3.0, v + h * k3.1);
            y += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        Summary::classified(&stationary(y), None, Some(vec![y, v]))
    }
}

fn stationary(y: f64) -> Classification {
    Classification {
        class: RunClass::Stationary,
        unbounded: None,
        y_max_m: y,
        y_min_m: y,
        y_absmax_m: y.abs(),
        ptp_m: 0.0,
        y_last_m: y,
        frequency_hz: None,
        wavelength_m: None,
        period_peaks: None,
        tail_maxima: 0,
        settled_m: None,
    }
}

/// `radii x speeds` cases on straight and curved track.
fn grid(speeds: usize) -> Vec<Case> {
    CaseGrid {
        radii: vec![300.0, 600.0, 1200.0, 3000.0, f64::INFINITY],
        speeds: (0..speeds).map(|i| 5.0 + i as f64).collect(),
        y0s: vec![0.0045],
        yaw0s: vec![0.0],
        turn: Turn::Left,
        cant: CantRule::default(),
        distance_m: 1000.0,
        dt: railstab::simulate::StepRule::Fixed(1e-4),
    }
    .cases()
    .unwrap()
}

fn options() -> RunOptions {
    RunOptions {
        progress: false,
        ..RunOptions::default()
    }
}

fn bench_overhead(c: &mut Criterion) {
    let cases = grid(400);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.csv");
    let backend = CpuBackend::new(Idle, 2);
    let mut group = c.benchmark_group("ensemble_overhead");
    group.throughput(Throughput::Elements(cases.len() as u64));
    group.sample_size(10);
    group.bench_function("idle_cases_to_csv_2_threads", |b| {
        b.iter(|| run_batch(&backend, &cases, &out, &options()).unwrap())
    });
    group.finish();
}

fn bench_scaling(c: &mut Criterion) {
    let cases = grid(8);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.csv");
    let mut group = c.benchmark_group("ensemble_scaling");
    group.throughput(Throughput::Elements(cases.len() as u64));
    group.sample_size(10);
    for threads in [1, 2] {
        let backend = CpuBackend::new(Oscillator { steps: 200_000 }, threads);
        group.bench_function(format!("oscillator_200k_steps_{threads}_threads"), |b| {
            b.iter(|| run_batch(&backend, &cases, &out, &options()).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_overhead, bench_scaling);
criterion_main!(benches);
