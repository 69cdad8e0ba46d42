//! Evaluations per second of the contact kernels on one core: the reference FASTSIM (f64,
//! default 64 x 400 grid) and the fixed-grid GPU kernel in f32 and f64, one contact per call
//! and four per call (dispatched: AVX-512VL or AVX where the CPU has it; portable: the
//! baseline-target build); the shaped kernel (a non-elliptic patch) likewise.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use railstab::contact::simplified::{
    creep_forces_batch, creep_forces_portable, creep_forces_shaped_batch, SHAPE_SAMPLES,
};
use railstab::contact::{
    creep_forces, creep_forces_shaped, fastsim, Contact, Creepage, FastsimConfig, Patch, PatchShape,
};
use railstab::Real;

/// A spread of creepages over the hunting range (adhesion, partial slip, full slip, spin).
fn creepages<R: Real>(n: usize) -> Vec<Creepage<R>> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            Creepage {
                xi: R::of(8e-3 * (7.0 * t).sin()),
                eta: R::of(6e-3 * (11.0 * t).cos()),
                phi: R::of(3.0 * (5.0 * t).sin()),
            }
        })
        .collect()
}

fn contact() -> Contact {
    Contact {
        a: 7.0e-3,
        b: 5.0e-3,
        normal_force: 8.0e4,
        shear_modulus: 8.0e10,
        poisson: 0.28,
        mu: 0.35,
    }
}

/// Evaluations per second of `evaluate` over 1024 creepages on the typical patch.
fn bench_kernel<R: Real>(
    c: &mut Criterion,
    name: &str,
    evaluate: impl Fn(&Patch<R>, &[Creepage<R>]) -> R,
) {
    let contact = contact();
    let patch: Patch<R> = contact.patch(contact.coefficients().unwrap());
    let inputs = creepages::<R>(1024);
    let mut group = c.benchmark_group("contact");
    group.throughput(Throughput::Elements(inputs.len() as u64));
    group.bench_function(name, |b| b.iter(|| evaluate(&patch, &inputs)));
    group.finish();
}

/// One contact per call.
fn bench_simplified<R: Real>(
    c: &mut Criterion,
    name: &str,
    kernel: fn(&Patch<R>, Creepage<R>) -> railstab::contact::Creep<R>,
) {
    bench_kernel::<R>(c, name, |patch, inputs| {
        let mut sum = R::zero();
        for &cr in inputs {
            let f = kernel(black_box(patch), black_box(cr));
            sum += f.fx + f.fy + f.mz;
        }
        sum
    });
}

/// Four contacts per call (as the model calls it: one per wheel).
fn bench_batch<R: Real>(c: &mut Criterion, name: &str) {
    bench_kernel::<R>(c, name, |patch, inputs| {
        let mut sum = R::zero();
        for four in inputs.chunks_exact(4) {
            let creepages = [four[0], four[1], four[2], four[3]];
            for f in creep_forces_batch(black_box(&[*patch; 4]), black_box(&creepages)) {
                sum += f.fx + f.fy + f.mz;
            }
        }
        sum
    });
}

/// A non-elliptic shape (longer strips on one side, off-centre band), as the elastic
/// contact gives.
fn lopsided_shape<R: Real>() -> PatchShape<R> {
    let mut shape = PatchShape::<f64>::ellipse();
    shape.paraboloid = 0.0;
    shape.bound = 0.88;
    shape.offset = -0.1;
    for k in 0..SHAPE_SAMPLES {
        let t = PatchShape::<f64>::sample_position(k);
        shape.length[k] = 0.2 * t - 0.1 * t * t;
        shape.creep[k] = 1e-4 * (t * t - 0.3);
    }
    shape.cast()
}

/// The shaped kernel, one contact per call.
fn bench_shaped<R: Real>(c: &mut Criterion, name: &str) {
    let shape = lopsided_shape::<R>();
    bench_kernel::<R>(c, name, |patch, inputs| {
        let mut sum = R::zero();
        for &cr in inputs {
            let f = creep_forces_shaped(black_box(patch), black_box(&shape), black_box(cr));
            sum += f.fx + f.fy + f.mz;
        }
        sum
    });
}

/// The shaped kernel, four contacts per call.
fn bench_shaped_batch<R: Real>(c: &mut Criterion, name: &str) {
    let shape = lopsided_shape::<R>();
    bench_kernel::<R>(c, name, |patch, inputs| {
        let mut sum = R::zero();
        for four in inputs.chunks_exact(4) {
            let creepages = [four[0], four[1], four[2], four[3]];
            let forces = creep_forces_shaped_batch(
                black_box(&[*patch; 4]),
                black_box([&shape; 4]),
                black_box(&creepages),
            );
            for f in forces {
                sum += f.fx + f.fy + f.mz;
            }
        }
        sum
    });
}

fn bench_reference(c: &mut Criterion) {
    let contact = contact();
    let inputs = creepages::<f64>(16);
    let config = FastsimConfig::default();
    let mut group = c.benchmark_group("contact");
    group.throughput(Throughput::Elements(inputs.len() as u64));
    group.sample_size(20);
    group.bench_function("reference_f64", |b| {
        b.iter(|| {
            inputs
                .iter()
                .map(|&cr| {
                    fastsim(black_box(&contact), black_box(cr), &config)
                        .unwrap()
                        .forces
                        .fx
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_simplified::<f32>(c, "simplified_f32", creep_forces);
    bench_simplified::<f64>(c, "simplified_f64", creep_forces);
    bench_batch::<f32>(c, "simplified_f32_batch4");
    bench_batch::<f64>(c, "simplified_f64_batch4");
    bench_shaped::<f32>(c, "shaped_f32");
    bench_shaped::<f64>(c, "shaped_f64");
    bench_shaped_batch::<f32>(c, "shaped_f32_batch4");
    bench_shaped_batch::<f64>(c, "shaped_f64_batch4");
    // The baseline-target build (SSE2 on x86_64) that runs where AVX is missing.
    bench_simplified::<f32>(c, "simplified_f32_portable", creep_forces_portable);
    bench_simplified::<f64>(c, "simplified_f64_portable", creep_forces_portable);
    bench_reference(c);
}

criterion_group!(contact_benches, benches);
criterion_main!(contact_benches);
