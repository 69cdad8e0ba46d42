//! GPU tests: each WGSL stage against its Rust twin, and whole batches against the CPU f32
//! path. They need a GPU adapter (Mesa's lavapipe will do): without one they print why and
//! pass, unless `RAILSTAB_REQUIRE_GPU=1`, when they fail.

use super::context::{gpu_required, AdapterSelector, GpuContext};
use super::probe;
use crate::contact::{creep_forces, creep_forces_shaped, Creepage, Patch, PatchShape};
use crate::model::Model;
use crate::simulate::Simulation;
use crate::track::TrackCase;
use crate::vehicle::Dof;
use std::sync::OnceLock;

/// The shared GPU context, or `None` (skip) when there is no adapter and none is required.
pub(crate) fn gpu() -> Option<&'static GpuContext> {
    static CTX: OnceLock<Option<GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| match GpuContext::new(&AdapterSelector::Best) {
        Ok(ctx) => {
            eprintln!("GPU tests on {}", ctx.adapter.describe());
            Some(ctx)
        }
        Err(err) if gpu_required() => panic!("RAILSTAB_REQUIRE_GPU=1 but {err}"),
        Err(err) => {
            eprintln!("skipping GPU test: {err} (set RAILSTAB_REQUIRE_GPU=1 to fail instead)");
            None
        }
    })
    .as_ref()
}

pub(crate) use crate::simulate::fixtures::hsfv1;

/// A deterministic pseudo-random number in [-1, 1) (xorshift64*).
struct Noise(u64);
impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// States near the operating range: the stationary state plus random lateral shifts
/// (±8 mm), yaws (±4 mrad), small vertical and roll offsets and random velocities.
fn random_states(model: &Model<f64>, stationary: &[f64], count: usize) -> Vec<Vec<f32>> {
    let layout = &model.layout;
    let n_dof = layout.n_dof;
    // Per coordinate: the wheelsets' y and yaw, the first rigid body's y and yaw, the track
    // masses' lateral displacements; 1e-5 for the rest.
    let mut scale_q = vec![1e-5; n_dof];
    for i in 0..layout.wheelsets.len() {
        for (dof, scale) in [(Dof::Y, 8e-3), (Dof::Yaw, 4e-3)] {
            if let Some(k) = layout.wheelset_dof(i, dof) {
                scale_q[k] = scale;
            }
        }
        if let Some(k) = layout.track_lateral(i) {
            scale_q[k] = 5e-4;
        }
    }
    if let Some(body) = layout.bodies.iter().find(|b| b.is_wheelset == 0) {
        for (dof, scale) in [(Dof::Y, 5e-3), (Dof::Yaw, 1e-3)] {
            let k = body.dof[dof.index()];
            if k != crate::model::layout::ABSENT {
                scale_q[k as usize] = scale;
            }
        }
    }
    let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
    (0..count)
        .map(|_| {
            let mut x = stationary.to_vec();
            for k in 0..n_dof {
                x[k] += scale_q[k] * noise.next();
                x[n_dof + k] += 0.05 * noise.next() * f64::sqrt(scale_q[k]);
            }
            x.iter().map(|&v| v as f32).collect()
        })
        .collect()
}

fn track(sim: &Simulation, radius: f64, v: f64) -> TrackCase {
    use crate::track::{CantRule, Track, Turn};
    let track = if radius.is_infinite() {
        Track::straight()
    } else {
        Track::new(radius, Turn::Left, CantRule::Given { cant_m: 0.1 }).unwrap()
    };
    sim.track_case(&track, v).unwrap()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The largest normwise relative difference between the WGSL and the Rust f32 right-hand
/// side of `model` over `states` (every one finite).
fn rhs_difference(ctx: &GpuContext, model: &Model<f32>, states: &[Vec<f32>]) -> f64 {
    let gpu = probe::rhs(ctx, model, states).unwrap();
    let mut worst = 0.0f64;
    for (x, g) in states.iter().zip(&gpu) {
        let mut cpu = vec![0.0f32; model.layout.n_state];
        model.rhs(x, &mut cpu);
        let cpu: Vec<f64> = cpu.iter().map(|&v| v as f64).collect();
        let diff: Vec<f64> = cpu.iter().zip(g).map(|(c, &g)| c - g as f64).collect();
        let rel = norm(&diff) / norm(&cpu);
        assert!(rel.is_finite(), "x {x:?}\ncpu {cpu:?}\ngpu {g:?}");
        worst = worst.max(rel);
    }
    worst
}

/// [`rhs_difference`] on `count` random states about the start of each (radius, speed)
/// case of `sim`.
fn layout_rhs_difference(
    ctx: &GpuContext,
    sim: &Simulation,
    cases: &[(f64, f64)],
    count: usize,
) -> f64 {
    let mut worst = 0.0f64;
    for &(radius, v) in cases {
        let tc = track(sim, radius, v);
        let model64 = sim.model(&tc);
        let (stationary, _) = crate::simulate::start_state(&model64);
        let model = sim.model_f32(&tc);
        assert_eq!(model.conical.is_some(), sim.conical_law::<f32>().is_some());
        let states = random_states(&model64, &stationary, count);
        worst = worst.max(rhs_difference(ctx, &model, &states));
    }
    worst
}

#[test]
fn wgsl_rhs_matches_rust_f32_rhs_on_random_states() {
    let Some(ctx) = gpu() else { return };
    let sim = hsfv1();
    let mut worst = 0.0f64;
    for (radius, v) in [(f64::INFINITY, 40.0), (600.0, 30.0)] {
        let tc = track(sim, radius, v);
        let model64 = sim.model(&tc);
        let stationary = crate::model::stationary::stationary_state(&model64).unwrap();
        let model = sim.model_f32(&tc);
        let states = random_states(&model64, &stationary, 600);
        worst = worst.max(rhs_difference(ctx, &model, &states));
    }
    eprintln!("rhs parity: max normwise relative difference {worst:.3e} over 1200 states");
    assert!(worst <= 1e-4, "{worst}");
}

/// The right-hand side where wheels are their patches (each its own contact: the pieces of
/// the table, blended in): states about the stationary one with the leading wheelset moved to
/// y_rel 4.4–4.6 mm on the elastic tables (two patches on the left wheel) and to −0.2…+0.4
/// and 4.7–5.5 mm on the rigid ones (two contact points), each such that some wheel's blend
/// is above zero.
#[test]
fn wgsl_rhs_matches_rust_f32_rhs_where_wheels_are_their_patches() {
    let Some(ctx) = gpu() else { return };
    static RIGID: OnceLock<Simulation> = OnceLock::new();
    let rigid = RIGID.get_or_init(|| {
        let mut vehicle = crate::vehicle::Vehicle::hsfv1();
        vehicle.contact.contact_model = crate::contact::ContactModel::Rigid;
        Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
    });
    let mut worst = 0.0f64;
    for (sim, ranges) in [
        (hsfv1(), vec![(4.4e-3, 4.6e-3)]),
        (rigid, vec![(-2e-4, 4e-4), (4.7e-3, 5.5e-3)]),
    ] {
        let tc = track(sim, f64::INFINITY, 40.0);
        let model64 = sim.model(&tc);
        let (stationary, _) = crate::simulate::start_state(&model64);
        let model = sim.model_f32(&tc);
        let layout = &model64.layout;
        let i = layout.leading_wheelset();
        let k = layout.wheelset_dof(i, Dof::Y).unwrap();
        let mut states = random_states(&model64, &stationary, 200);
        let mut noise = Noise(0x1234_5678_9abc_def1);
        for (n, x) in states.iter_mut().enumerate() {
            let (lo, hi) = ranges[n % ranges.len()];
            let u = 0.5 * (noise.next() + 1.0);
            let track_y = layout.track_lateral(i).map_or(0.0, |t| x[t] as f64);
            x[k] = (track_y + lo + u * (hi - lo)) as f32;
            let yaw = layout.wheelset_dof(i, Dof::Yaw).unwrap();
            x[yaw] *= 0.25;
            let x64: Vec<f64> = x.iter().map(|&v| v as f64).collect();
            let sample = model64
                .table
                .sample(layout.y_rel(i, &x64), layout.yaw(i, &x64));
            assert!(
                sample.blend.iter().any(|&b| b > 0.0),
                "y_rel {} blends {:?}",
                layout.y_rel(i, &x64),
                sample.blend
            );
        }
        worst = worst.max(rhs_difference(ctx, &model, &states));
    }
    eprintln!("rhs parity with patches as contacts: max normwise relative difference {worst:.3e}");
    assert!(worst <= 1e-4, "{worst}");
}

/// HSFV1 with one element of each further law: a yaw damper (series damper with its
/// stroke state) either side between the body and the leading wheelset along x at
/// y = ±1.2 m, a lateral bump stop between the body and the trailing wheelset, and a
/// piecewise lateral rubber spring between the body and the leading wheelset.
fn hsfv1_with_every_element_law() -> &'static Simulation {
    static SIM: OnceLock<Simulation> = OnceLock::new();
    SIM.get_or_init(|| {
        let extra = r#"
[[element]]
name = "yaw damper lead"
kind = "series-damper"
between = ["body", "lead"]
at_m = [3.15, 1.2, 0.0]
mirror = true
direction = "x"
damping_n_s_per_m = 1e5
series_stiffness_n_per_m = 5e6

[[element]]
name = "lateral stop trail"
kind = "bump-stop"
between = ["body", "trail"]
at_m = [-3.15, 0.0, 0.0]
direction = "y"
stiffness_n_per_m = 2e6
clearance_m = 0.004

[[element]]
name = "lateral rubber lead"
kind = "piecewise"
between = ["body", "lead"]
at_m = [3.15, 0.0, 0.0]
direction = "y"
force_table_m_n = [[-0.01, -2.0e4], [-0.002, -1.0e3], [0.0, 0.0], [0.002, 1.0e3], [0.01, 2.0e4]]
"#;
        let text = format!("{}\n{extra}", crate::vehicle::HSFV1_TOML);
        let vehicle = crate::vehicle::Vehicle::from_toml_str(&text, "hsfv1+laws.toml").unwrap();
        Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
    })
}

/// The generic kernel on a second layout (two series dampers with their strokes, a bump
/// stop, a piecewise element): the WGSL right-hand side against the Rust f32 one on random
/// states, within the HSFV1 test's bound; on a software adapter the parts without contact
/// (the strokes' rates and the car body's accelerations: no transcendental function, the
/// host's frame turns) bitwise.
#[test]
fn wgsl_rhs_matches_rust_f32_rhs_on_a_layout_with_every_element_law() {
    let Some(ctx) = gpu() else { return };
    let sim = hsfv1_with_every_element_law();
    let layout = &sim.layout_f32;
    assert_eq!(
        layout.n_state, 44,
        "two strokes after the 42 states of HSFV1"
    );
    let laws: Vec<u32> = layout.elements.iter().map(|e| e.law).collect();
    for law in [
        crate::model::layout::LAW_SERIES_DAMPER,
        crate::model::layout::LAW_BUMP_STOP,
        crate::model::layout::LAW_PIECEWISE,
    ] {
        assert!(laws.contains(&law), "law {law} in {laws:?}");
    }
    let body = layout.bodies.iter().find(|b| b.is_wheelset == 0).unwrap();
    let mut exact: Vec<usize> = body
        .dof
        .iter()
        .filter(|&&k| k != crate::model::layout::ABSENT)
        .map(|&k| layout.n_dof + k as usize)
        .collect();
    exact.extend(2 * layout.n_dof..layout.n_state);
    let software = ctx.adapter.info.device_type == wgpu::DeviceType::Cpu;
    let (mut worst, mut stroke_scale) = (0.0f64, 0.0f64);
    for (radius, v) in [(f64::INFINITY, 40.0), (600.0, 30.0)] {
        let tc = track(sim, radius, v);
        let model64 = sim.model(&tc);
        let (stationary, _) = crate::simulate::start_state(&model64);
        let model = sim.model_f32(&tc);
        let states = random_states(&model64, &stationary, 300);
        let gpu = probe::rhs(ctx, &model, &states).unwrap();
        for (x, g) in states.iter().zip(&gpu) {
            let mut cpu = vec![0.0f32; layout.n_state];
            model.rhs(x, &mut cpu);
            if software {
                for &k in &exact {
                    assert_eq!(
                        cpu[k].to_bits(),
                        g[k].to_bits(),
                        "entry {k}: {} {}",
                        cpu[k],
                        g[k]
                    );
                }
            }
            for rate in &cpu[2 * layout.n_dof..] {
                stroke_scale = stroke_scale.max(rate.abs() as f64);
            }
            let cpu: Vec<f64> = cpu.iter().map(|&v| v as f64).collect();
            let diff: Vec<f64> = cpu.iter().zip(g).map(|(c, &g)| c - g as f64).collect();
            let rel = norm(&diff) / norm(&cpu);
            assert!(rel.is_finite(), "x {x:?}\ncpu {cpu:?}\ngpu {g:?}");
            worst = worst.max(rel);
        }
    }
    eprintln!(
        "rhs parity, every law: max normwise relative difference {worst:.3e} over 600 states \
         (strokes' rates up to {stroke_scale:.3e} m/s{})",
        if software { ", bitwise checked" } else { "" }
    );
    assert!(stroke_scale > 0.0, "the strokes move");
    assert!(worst <= 1e-4, "{worst}");
}

/// HSFV1 on rigid track (its file without `[track]`): no track or rail coordinates, 15 DOF.
fn hsfv1_on_rigid_track() -> &'static Simulation {
    static SIM: OnceLock<Simulation> = OnceLock::new();
    SIM.get_or_init(|| {
        let text = crate::vehicle::HSFV1_TOML;
        let (start, end) = (
            text.find("\n[track]\n").unwrap(),
            text.find("\n[track_geometry]\n").unwrap(),
        );
        let text = format!("{}{}", &text[..start], &text[end..]);
        let vehicle = crate::vehicle::Vehicle::from_toml_str(&text, "hsfv1-rigid.toml").unwrap();
        Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
    })
}

/// The Cooperrider bogie (7 DOF, rigid track, the conical-wheel law), built once.
fn cooperrider() -> &'static Simulation {
    static SIM: OnceLock<Simulation> = OnceLock::new();
    SIM.get_or_init(|| {
        let vehicle = crate::vehicle::Vehicle::preset("cooperrider").unwrap();
        Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
    })
}

/// The coach (two bogies, four wheelsets, bump stops; 94 states), built once.
fn coach() -> &'static Simulation {
    static SIM: OnceLock<Simulation> = OnceLock::new();
    SIM.get_or_init(|| {
        let vehicle = crate::vehicle::Vehicle::preset("coach").unwrap();
        Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
    })
}

/// The coach (two bogies, four wheelsets, bump stops; 94 states): the WGSL right-hand side
/// against the Rust f32 one on random states, straight and in a 600 m curve.
#[test]
fn wgsl_rhs_matches_rust_f32_rhs_on_the_coach() {
    let Some(ctx) = gpu() else { return };
    let sim = coach();
    let layout = &sim.layout_f32;
    assert_eq!(
        (layout.n_dof, layout.n_state, layout.wheelsets.len()),
        (47, 94, 4)
    );
    let worst = layout_rhs_difference(ctx, sim, &[(f64::INFINITY, 40.0), (600.0, 30.0)], 200);
    eprintln!("rhs parity, coach: max normwise relative difference {worst:.3e}");
    assert!(worst <= 1e-4, "{worst}");
}

/// The conical-wheel law (the Cooperrider bogie): the WGSL right-hand side against the Rust
/// f32 one on random states about the centred position, at 50 and 65 m/s.
#[test]
fn wgsl_rhs_matches_rust_f32_rhs_under_the_conical_law() {
    let Some(ctx) = gpu() else { return };
    let sim = cooperrider();
    let layout = &sim.layout_f32;
    assert_eq!((layout.n_dof, layout.n_state), (7, 14));
    let worst = layout_rhs_difference(
        ctx,
        sim,
        &[(f64::INFINITY, 50.0), (f64::INFINITY, 65.0)],
        300,
    );
    eprintln!("rhs parity, conical law: max normwise relative difference {worst:.3e}");
    assert!(worst <= 1e-4, "{worst}");
}

/// The generic kernel on rigid track (every track and rail index absent): the WGSL
/// right-hand side against the Rust f32 one within the HSFV1 test's bound.
#[test]
fn wgsl_rhs_matches_rust_f32_rhs_on_rigid_track() {
    let Some(ctx) = gpu() else { return };
    let sim = hsfv1_on_rigid_track();
    let layout = &sim.layout_f32;
    assert_eq!((layout.n_dof, layout.n_state), (15, 30));
    assert!((0..layout.wheelsets.len()).all(|i| layout.track_lateral(i).is_none()));
    let worst = layout_rhs_difference(ctx, sim, &[(f64::INFINITY, 40.0), (600.0, 30.0)], 300);
    eprintln!("rhs parity, rigid track: max normwise relative difference {worst:.3e}");
    assert!(worst <= 1e-4, "{worst}");
}

/// The WGSL peak record and settle test against the Rust f32 twin on synthetic signals
/// that take every path of the early stop: at rest, a steady (asymmetric) cycle, a cycle
/// that jumps after the tail restarted, a sub-micrometre ripple whose envelope moves after
/// the planned tail start, and a steady envelope over peaks that do not repeat.
#[test]
fn wgsl_record_matches_rust_record_on_every_early_stop_path() {
    use super::peaks::GpuSettleCriterion;
    use crate::classify::{classify_run, PeakTracker, SettleCriterion, SettleDetector, Tolerances};
    use std::f64::consts::PI;
    let Some(ctx) = gpu() else { return };
    let wave = |s: f64, l: f64| (2.0 * PI * s / l).sin();
    type Signal = Box<dyn Fn(f64) -> f64>;
    let signals: [(&str, Signal); 5] = [
        (
            "at rest",
            Box::new(move |s| -3e-3 + 4.5e-3 * (-s / 30.0).exp() * wave(s, 15.0)),
        ),
        (
            "steady cycle",
            Box::new(move |s| -2e-3 + 1.5e-3 * wave(s, 15.0) + 3e-4 * wave(2.0 * s, 15.0)),
        ),
        (
            "jump",
            Box::new(move |s| if s < 450.0 { 3e-3 } else { 1e-3 } * wave(s, 15.0)),
        ),
        (
            "ripple",
            Box::new(move |s| 2e-3 + if s < 1500.0 { 4e-7 } else { 4.5e-7 } * wave(s, 15.0)),
        ),
        (
            "no repeat",
            Box::new(move |s| 2e-3 * (1.0 + 0.2 * wave(s, 50.0)) * wave(s, 10.0)),
        ),
    ];
    let (spacing, length, planned) = (0.05f32, 2000.0f32, 1200.0f32);
    let criterion = SettleCriterion::for_spacing(spacing as f64);
    let min_swing = crate::classify::DEFAULT_MIN_SWING_M as f32;
    for (name, y) in &signals {
        let samples: Vec<(f32, f32)> = (0..=(length / spacing).round() as u32)
            .map(|i| {
                let d = i as f32 * spacing;
                (d, y(d as f64) as f32)
            })
            .collect();
        let mut tracker = PeakTracker::<f32>::with_min_swing(planned, min_swing);
        let mut settle = SettleDetector::<f32>::new(&criterion);
        for &(d, v) in &samples {
            tracker.push(d, v);
            if settle.sample(&mut tracker, planned, d, v) {
                break;
            }
        }
        let gpu_criterion = GpuSettleCriterion::from(&criterion);
        let record = probe::record(ctx, &gpu_criterion, planned, min_swing, &samples).unwrap();
        let (g_tracker, g_settle) = (
            record.to_tracker(min_swing),
            record.settle.to_detector(&gpu_criterion),
        );
        assert_eq!(g_settle, settle, "{name}: settle test");
        assert_eq!(
            g_tracker.tail_start_m, tracker.tail_start_m,
            "{name}: tail start"
        );
        assert_eq!(
            (g_tracker.run_max_m, g_tracker.run_min_m),
            (tracker.run_max_m, tracker.run_min_m),
            "{name}: the run's extremes"
        );
        let tol = Tolerances::default();
        assert_eq!(
            classify_run(&g_tracker, &g_settle, &tol, 20.0),
            classify_run(&tracker, &settle, &tol, 20.0),
            "{name}: classification"
        );
    }
}

/// The WGSL kernel against the Rust f32 kernel: bitwise on a software adapter (lavapipe's
/// IEEE arithmetic, no fused multiply-adds), within 1e-5 mu N (fx, fy) and 1e-5 mu N sqrt(ab)
/// (mz) on hardware, where the driver may fuse multiply-adds and WGSL's division is only
/// 2.5 ULP accurate. Inputs: three patches, four loads (none, tiny, typical, heavy), a
/// creepage and spin grid, degenerate patches and huge creepages; each on the ellipse
/// (against the elliptic `creep_forces`) and on a lopsided shape (against
/// `creep_forces_shaped`).
#[test]
fn wgsl_fastsim_matches_rust_kernel_on_creepage_grid() {
    let Some(ctx) = gpu() else { return };
    let lopsided = crate::contact::simplified::tests::lopsided_shape().cast::<f32>();
    let shapes = [PatchShape::ellipse(), lopsided];
    let mut inputs = Vec::new();
    let creeps = [-3e-2f32, -4e-3, -1e-3, -2e-4, 0.0, 1e-4, 6e-4, 2e-3, 1e-2];
    let spins = [-4.0f32, -0.5, 0.0, 0.3, 2.0];
    let patch = |a: f32, b: f32, mu_n: f32, (c11, c22, c23): (f32, f32, f32)| Patch {
        a,
        b,
        mu_n,
        g: 8e10,
        c11,
        c22,
        c23,
    };
    for (a, b, coefficients) in [
        (6e-3f32, 4e-3f32, (4.4f32, 3.8f32, 1.6f32)),
        (3e-3, 8e-3, (3.6, 3.1, 0.9)),
        (9e-3, 2e-3, (5.8, 5.2, 3.3)),
    ] {
        for mu_n in [2.4e4f32, 0.0, 1e-3, 9e4] {
            for &xi in &creeps {
                for &eta in &creeps {
                    for &phi in &spins {
                        for shape in shapes {
                            let creepage = Creepage { xi, eta, phi };
                            inputs.push((patch(a, b, mu_n, coefficients), shape, creepage));
                        }
                    }
                }
            }
        }
    }
    let huge = [-1e20f32, 1e20];
    for p in [
        patch(0.0, 0.0, 2.4e4, (4.0, 4.0, 1.5)),
        patch(5e-3, 5e-3, 2.4e4, (4.0, 4.0, 1.5)),
    ] {
        for &xi in &huge {
            for &eta in &huge {
                for shape in shapes {
                    inputs.push((p, shape, Creepage { xi, eta, phi: 3.0 }));
                }
            }
        }
    }
    let gpu = probe::creep(ctx, &inputs).unwrap();
    let software = ctx.adapter.info.device_type == wgpu::DeviceType::Cpu;
    let mut worst = 0.0f64;
    for ((patch, shape, c), g) in inputs.iter().zip(&gpu) {
        // The shaped kernel on the ellipse's shape adds the strips' (zero) own creepages,
        // which may turn a -0 into +0: the elliptic kernel is compared by value.
        let cpu = creep_forces_shaped(patch, shape, *c);
        if *shape == PatchShape::ellipse() {
            let e = creep_forces(patch, *c);
            assert!(
                e.fx == cpu.fx && e.fy == cpu.fy && e.mz == cpu.mz,
                "{e:?} {cpu:?}"
            );
        }
        assert!(
            g.fx.is_finite() && g.fy.is_finite() && g.mz.is_finite(),
            "{patch:?} {c:?}: gpu {g:?}"
        );
        if software {
            assert_eq!(
                [cpu.fx, cpu.fy, cpu.mz].map(f32::to_bits),
                [g.fx, g.fy, g.mz].map(f32::to_bits),
                "{patch:?} {c:?} paraboloid {}: cpu {cpu:?} gpu {g:?}",
                shape.paraboloid
            );
        }
        let mu_n = (patch.mu_n as f64).max(1e-30);
        let arm = ((patch.a * patch.b) as f64).sqrt().max(1e-30);
        let d = ((cpu.fx - g.fx) as f64)
            .abs()
            .max(((cpu.fy - g.fy) as f64).abs())
            .max(((cpu.mz - g.mz) as f64).abs() / arm)
            / mu_n;
        worst = worst.max(d);
    }
    eprintln!(
        "FASTSIM parity: max |dF| / mu N = {worst:.3e} over {} inputs ({})",
        inputs.len(),
        if software {
            "bitwise checked"
        } else {
            "hardware"
        }
    );
    assert!(worst <= 1e-5, "{worst}");
}

mod batch {
    use super::super::{GpuBackend, GpuContext, GpuOptions};
    use super::{gpu, hsfv1};
    use crate::classify::RunClass;
    use crate::ensemble::{Backend, Case, MemberBackend, MemberCase, Summary};
    use crate::simulate::{Precision, Simulation, StepSize};
    use crate::track::{CantRule, Turn};
    use crate::vehicle::Dof;

    /// One case on HSFV1, left curve (or straight), cant balanced for 43 m/s, auto dt.
    pub(super) fn case(radius_m: f64, v_mps: f64, y0_m: f64, distance_m: f64) -> Case {
        Case {
            v_mps,
            radius_m,
            turn: Turn::Left,
            cant: CantRule::BalancedForReferenceSpeed {
                reference_speed_mps: 43.0,
                max_cant_m: 0.16,
            },
            y0_m,
            yaw0_rad: 0.0,
            distance_m,
            dt_s: hsfv1().step_rule(StepSize::Auto).dt_at(v_mps),
            initial_state: None,
        }
    }

    /// A run from 12 mm off centre with a lateral velocity of 2 m/s of the leading
    /// wheelset (a hard lateral impact): it leaves the contact tables within a metre.
    pub(super) fn impact(v_mps: f64) -> Case {
        let mut c = case(f64::INFINITY, v_mps, 0.012, 100.0);
        let sim = hsfv1();
        let p = sim.prepare(&c, Precision::F32).unwrap();
        let mut x = p.x0;
        let lead = sim.layout.leading_wheelset();
        x[sim.layout.n_dof + sim.layout.wheelset_dof(lead, Dof::Y).unwrap()] += 2.0;
        c.initial_state = Some(x);
        c
    }

    /// A curved run (R 1200 m, 20 m/s, 3 mm) that decays and settles after 200 m of its
    /// 400 m (dt 0.5 ms, within the step-size range that gives the same stationary
    /// solution, to keep the test short on a software adapter).
    pub(super) fn settling(distance_m: f64) -> Case {
        Case {
            dt_s: 5e-4,
            ..case(1200.0, 20.0, 3e-3, distance_m)
        }
    }

    /// Periodic (straight and curved, small and large cycles), irregular, stationary (in
    /// a curve), settling and unbounded runs, short distances (on CPU f32: periodic x 4,
    /// irregular, stationary, unbounded, periodic stopped on its steady cycle, stationary
    /// settled early).
    pub(super) fn mixed_batch() -> Vec<Case> {
        vec![
            case(f64::INFINITY, 20.0, 1e-3, 120.0),
            case(f64::INFINITY, 60.0, 6e-3, 300.0),
            case(600.0, 30.0, 3e-3, 150.0),
            case(1200.0, 55.0, 6e-3, 250.0),
            case(f64::INFINITY, 110.0, 1e-2, 150.0),
            case(300.0, 35.0, 0.0, 150.0),
            impact(60.0),
            steady_cycle(),
            settling(400.0),
        ]
    }

    /// A straight run (60 m/s, 4 mm) whose 4 mm cycle is steady within its first 100 m: it
    /// stops on the cycle at 600 m of its 1500 m (elastic contact tables).
    pub(super) fn steady_cycle() -> Case {
        case(f64::INFINITY, 60.0, 4e-3, 1500.0)
    }

    /// The first `n` cases of [`mixed_batch`], 30 m each (chunking and fallback tests).
    pub(super) fn short_mixed_batch(n: usize) -> Vec<Case> {
        mixed_batch()
            .into_iter()
            .take(n)
            .map(|c| Case {
                distance_m: 30.0,
                ..c
            })
            .collect()
    }

    pub(super) fn run(backend: &dyn Backend, cases: &[Case]) -> Vec<Summary> {
        let mut out: Vec<Option<Summary>> = vec![None; cases.len()];
        backend
            .run(cases, &mut |i, s| {
                assert!(out[i].replace(s).is_none(), "case {i} reported twice");
                Ok(())
            })
            .unwrap();
        out.into_iter()
            .map(|s| s.expect("every case reported"))
            .collect()
    }

    /// The CPU f32 twin of one case.
    pub(super) fn cpu_f32(case: &Case) -> Summary {
        let sim = hsfv1();
        let p = sim.prepare(case, Precision::F32).unwrap();
        let result = sim
            .run_from(&p.run_case, &p.track, &p.stationary, p.x0, None)
            .unwrap();
        Summary::classified(&result.classification, Some(p.track.cant_m), None)
    }

    fn close(what: &str, i: usize, gpu: Option<f64>, cpu: Option<f64>) {
        match (gpu, cpu) {
            (Some(g), Some(c)) => {
                let tol = (0.01 * c.abs()).max(5e-5);
                assert!((g - c).abs() <= tol, "case {i} {what}: gpu {g} cpu {c}");
            }
            (g, c) => assert_eq!(g.is_some(), c.is_some(), "case {i} {what}: {g:?} {c:?}"),
        }
    }

    #[test]
    fn gpu_batch_matches_cpu_f32_runs() {
        if gpu().is_none() {
            return;
        }
        let backend = GpuBackend::new(hsfv1().clone(), GpuOptions::default()).unwrap();
        let cases = mixed_batch();
        let start = std::time::Instant::now();
        let gpu_summaries = run(&backend, &cases);
        let gpu_time = start.elapsed();
        let start = std::time::Instant::now();
        let cpu: Vec<Summary> = cases.iter().map(cpu_f32).collect();
        eprintln!(
            "batch: gpu {gpu_time:?}, cpu f32 (1 thread) {:?}",
            start.elapsed()
        );
        for (i, (g, c)) in gpu_summaries.iter().zip(&cpu).enumerate() {
            eprintln!(
                "case {i}: gpu {} max {:?} min {:?} ptp {:?} settled {:?} | cpu {} max {:?} min {:?} ptp {:?} settled {:?}",
                g.status, g.y_max_m, g.y_min_m, g.ptp_m, g.settled_m, c.status, c.y_max_m, c.y_min_m, c.ptp_m, c.settled_m
            );
        }
        for class in [
            RunClass::Periodic,
            RunClass::Stationary,
            RunClass::Unbounded,
        ] {
            assert!(
                cpu.iter().any(|s| s.class() == Some(class)),
                "no {class} case"
            );
        }
        let settled = cpu.last().and_then(|s| s.settled_m);
        assert!(
            settled.is_some_and(|d| d < 300.0),
            "the settling case settles early on the CPU: {settled:?}"
        );
        let on_cycle = &cpu[cpu.len() - 2];
        assert!(
            on_cycle.class() == Some(RunClass::Periodic)
                && on_cycle.settled_m.is_some_and(|d| d < 1000.0),
            "the steady cycle stops early on the CPU: {on_cycle:?}"
        );
        for (i, (g, c)) in gpu_summaries.iter().zip(&cpu).enumerate() {
            assert_eq!(g.status, c.status, "case {i}: {g:?}\n{c:?}");
            assert_eq!(
                g.unbounded.map(|u| u.reason),
                c.unbounded.map(|u| u.reason),
                "case {i}"
            );
            match (g.settled_m, c.settled_m) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 0.01, "case {i}: {a} vs {b}"),
                (a, b) => assert_eq!(a, b, "case {i}: settled_m"),
            }
            close("y_max", i, g.y_max_m, c.y_max_m);
            close("y_min", i, g.y_min_m, c.y_min_m);
            close("ptp", i, g.ptp_m, c.ptp_m);
        }
    }

    /// Whole runs on the other layouts (HSFV1 with every element law, HSFV1 on rigid
    /// track, the Cooperrider bogie under the conical law, the coach): the GPU's summaries
    /// against the CPU f32 twin's, as for HSFV1 (a straight and a curved run each, 80 m:
    /// same status, extremes within the batch tolerance, the final state of the layout's
    /// length). Rigid track (30 states) and the Cooperrider bogie (14) run the kernel
    /// compiled for capacity 32, the coach (94) for 96.
    #[test]
    fn gpu_runs_on_other_layouts_match_cpu_f32_runs() {
        if gpu().is_none() {
            return;
        }
        for (name, sim) in [
            ("every law", super::hsfv1_with_every_element_law()),
            ("rigid track", super::hsfv1_on_rigid_track()),
            ("cooperrider", super::cooperrider()),
            ("coach", super::coach()),
        ] {
            let cases: Vec<Case> = [(f64::INFINITY, 60.0, 6e-3), (600.0, 30.0, 3e-3)]
                .into_iter()
                .map(|(radius_m, v_mps, y0_m)| Case {
                    dt_s: sim.step_rule(StepSize::Auto).dt_at(v_mps),
                    ..case(radius_m, v_mps, y0_m, 80.0)
                })
                .collect();
            let backend = GpuBackend::new(sim.clone(), GpuOptions::default()).unwrap();
            let gpu_summaries = run(&backend, &cases);
            for (i, (g, case)) in gpu_summaries.iter().zip(&cases).enumerate() {
                let p = sim.prepare(case, Precision::F32).unwrap();
                let result = sim
                    .run_from(&p.run_case, &p.track, &p.stationary, p.x0, None)
                    .unwrap();
                let c = Summary::classified(&result.classification, Some(p.track.cant_m), None);
                eprintln!(
                    "{name} case {i}: gpu {} max {:?} min {:?} | cpu {} max {:?} min {:?}",
                    g.status, g.y_max_m, g.y_min_m, c.status, c.y_max_m, c.y_min_m
                );
                assert_eq!(g.status, c.status, "{name} case {i}: {g:?}\n{c:?}");
                let final_state = g.final_state.as_ref().expect("final state");
                assert_eq!(final_state.len(), sim.layout.n_state, "{name}");
                close(&format!("{name} y_max"), i, g.y_max_m, c.y_max_m);
                close(&format!("{name} y_min"), i, g.y_min_m, c.y_min_m);
                close(&format!("{name} ptp"), i, g.ptp_m, c.ptp_m);
            }
        }
    }

    /// HSFV1 with a 1439 mm gauge: other contact tables for the same layout.
    fn hsfv1_wide_gauge() -> Simulation {
        let key: crate::vehicle::overrides::KeyPath = "track_geometry.gauge_m".parse().unwrap();
        let vehicle = crate::vehicle::Vehicle::from_toml_with(
            crate::vehicle::HSFV1_TOML,
            "hsfv1.toml",
            &[(key, toml::Value::Float(1.439))],
        )
        .unwrap();
        Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
    }

    /// One backend holding five simulations (members) of four layouts and four tables —
    /// HSFV1, HSFV1 with a wide gauge (its own tables), HSFV1 with every element law, on
    /// rigid track, and the Cooperrider bogie (14 states beside HSFV1's 42) — runs a batch
    /// that interleaves their cases, each case from its member's layout, table and state
    /// length, and every case ends bit for bit where it ends on a backend of its member
    /// alone (same final state and peak record), in two chunks as in one.
    #[test]
    fn members_of_one_batch_run_as_on_their_own_backends() {
        let Some(ctx) = gpu() else {
            return;
        };
        let members = vec![
            hsfv1().clone(),
            hsfv1_wide_gauge(),
            super::hsfv1_with_every_element_law().clone(),
            super::hsfv1_on_rigid_track().clone(),
            super::cooperrider().clone(),
        ];
        assert_eq!(GpuBackend::members_that_fit(ctx, &members), members.len());
        let runs = [(f64::INFINITY, 60.0, 6e-3), (600.0, 30.0, 3e-3)];
        let mut cases = Vec::new();
        for (radius_m, v_mps, y0_m) in runs {
            for (member, sim) in members.iter().enumerate() {
                let case = Case {
                    dt_s: sim.step_rule(StepSize::Auto).dt_at(v_mps),
                    ..case(radius_m, v_mps, y0_m, 40.0)
                };
                cases.push(MemberCase { member, case });
            }
        }
        let together = |max_chunk_cases: usize| {
            let options = GpuOptions {
                max_chunk_cases,
                ..GpuOptions::default()
            };
            let context = GpuContext::new(&options.adapter).unwrap();
            let backend = GpuBackend::with_members(context, members.clone(), options).unwrap();
            let mut out: Vec<Option<Summary>> = vec![None; cases.len()];
            backend
                .run_members(&cases, &mut |i, s| {
                    assert!(out[i].replace(s).is_none(), "case {i} reported twice");
                    Ok(())
                })
                .unwrap();
            out.into_iter().map(Option::unwrap).collect::<Vec<_>>()
        };
        let one_chunk = together(usize::MAX);
        let own: Vec<Summary> = members
            .iter()
            .enumerate()
            .flat_map(|(member, sim)| {
                let backend = GpuBackend::new(sim.clone(), GpuOptions::default()).unwrap();
                let mine: Vec<(usize, Case)> = cases
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| c.member == member)
                    .map(|(i, c)| (i, c.case.clone()))
                    .collect();
                let alone = run(
                    &backend,
                    &mine.iter().map(|(_, c)| c.clone()).collect::<Vec<_>>(),
                );
                mine.into_iter()
                    .map(|(i, _)| i)
                    .zip(alone)
                    .collect::<Vec<_>>()
            })
            .collect::<std::collections::BTreeMap<_, _>>()
            .into_values()
            .collect();
        for (i, (g, alone)) in one_chunk.iter().zip(&own).enumerate() {
            let member = cases[i].member;
            eprintln!(
                "case {i} (member {member}): together {} | alone {}",
                g.status, alone.status
            );
            assert_eq!(g, alone, "case {i} of member {member}");
            let n_state = members[member].layout.n_state;
            assert_eq!(
                g.final_state.as_ref().map(Vec::len),
                Some(n_state),
                "case {i}"
            );
        }
        assert_eq!(together(3), one_chunk, "three cases per chunk");
    }

    #[test]
    fn batch_split_into_chunks_equals_one_chunk_per_case() {
        if gpu().is_none() {
            return;
        }
        let cases = short_mixed_batch(3);
        let options = GpuOptions {
            max_chunk_cases: 2,
            ..GpuOptions::default()
        };
        let backend = GpuBackend::new(hsfv1().clone(), options).unwrap();
        assert_eq!(backend.chunk_capacity(), 2);
        let chunked = run(&backend, &cases);
        for (i, case) in cases.iter().enumerate() {
            let alone = run(&backend, std::slice::from_ref(case));
            assert_eq!(alone[0], chunked[i], "case {i}");
        }
    }
}

/// Early exit, the `auto` fallback after a device error, and `--backend gpu` failing the
/// chunk instead.
mod early_exit_and_fallback {
    use super::batch::{impact, run, settling};
    use super::{gpu, hsfv1};
    use crate::classify::RunClass;
    use crate::ensemble::{
        Backend, Case, CpuBackend, DeviceBackend, DeviceFailure, Fallback, OnDone, SeriesRequest,
        Status,
    };
    use crate::gpu::{GpuBackend, GpuOptions};
    use std::cell::RefCell;

    #[test]
    fn chunk_whose_cases_all_stop_early_ends_long_before_its_plan() {
        if gpu().is_none() {
            return;
        }
        let backend = GpuBackend::new(hsfv1().clone(), GpuOptions::default()).unwrap();
        let mut cases: Vec<Case> = [50.0, 60.0, 70.0]
            .map(|v| Case {
                distance_m: 2000.0,
                ..impact(v)
            })
            .to_vec();
        cases.push(settling(2000.0));
        let summaries = run(&backend, &cases);
        for s in &summaries[..3] {
            assert_eq!(s.class(), Some(RunClass::Unbounded), "{s:?}");
        }
        let last = &summaries[3];
        assert_eq!(last.class(), Some(RunClass::Stationary), "{last:?}");
        assert!(last.settled_m.is_some_and(|d| d < 300.0), "{last:?}");
        let stats = backend.stats();
        eprintln!("early exit: {stats:?}");
        assert_eq!(stats.chunks, 1);
        assert!(
            stats.submissions >= 1 && stats.submissions * 5 <= stats.planned_submissions,
            "{stats:?}"
        );
    }

    /// The GPU backend seen through a reference (one compiled pipeline for both runs).
    struct Borrowed<'a>(&'a GpuBackend);
    impl Backend for Borrowed<'_> {
        fn name(&self) -> String {
            self.0.name()
        }
        fn run_with_series(
            &self,
            cases: &[Case],
            series: &SeriesRequest,
            on_done: &mut OnDone<'_>,
        ) -> anyhow::Result<()> {
            self.0.run_with_series(cases, series, on_done)
        }
    }
    impl DeviceBackend for Borrowed<'_> {
        fn run_until_device_error(
            &self,
            cases: &[Case],
            series: &SeriesRequest,
            on_done: &mut OnDone<'_>,
        ) -> anyhow::Result<Option<DeviceFailure>> {
            self.0.run_until_device_error(cases, series, on_done)
        }
    }

    #[test]
    fn injected_device_error_fails_the_chunk_on_gpu_and_falls_back_to_cpu_on_auto() {
        if gpu().is_none() {
            return;
        }
        let sim = hsfv1();
        let cases = super::batch::short_mixed_batch(5);
        let options = GpuOptions {
            max_chunk_cases: 2,
            inject_device_error_in_chunk: Some(2),
            ..GpuOptions::default()
        };
        let backend = GpuBackend::new(sim.clone(), options).unwrap();
        // --backend gpu: chunk 2 (cases 2 and 3) fails with the error, chunks 1 and 3 run.
        let alone = run(&backend, &cases);
        for (i, s) in alone.iter().enumerate() {
            if i == 2 || i == 3 {
                let text = s.failure.as_deref().unwrap_or_default();
                assert_eq!(s.status, Status::Failed, "case {i}");
                assert!(
                    text.contains("GPU chunk 2") && text.contains("injected"),
                    "{text}"
                );
            } else {
                assert_ne!(s.status, Status::Failed, "case {i}: {s:?}");
            }
        }
        // auto: a warning naming the error, then cases 2.. on the CPU.
        let warnings = RefCell::new(Vec::<String>::new());
        let auto = Fallback::new(
            Box::new(Borrowed(&backend)),
            Box::new(CpuBackend::new(sim.clone(), 1)),
        )
        .with_warnings(|w| warnings.borrow_mut().push(w.to_string()));
        let fell = run(&auto, &cases);
        drop(auto);
        let cpu = run(&CpuBackend::new(sim.clone(), 1), &cases[2..]);
        assert_eq!(fell[..2], alone[..2], "chunk 1 ran on the GPU");
        assert_eq!(
            fell[2..],
            cpu[..],
            "the failed chunk and the rest ran on the CPU"
        );
        let warnings = warnings.into_inner();
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        let w = &warnings[0];
        assert!(
            w.contains("GPU chunk 2") && w.contains("injected") && w.contains("remaining 3"),
            "{w}"
        );
    }
}

/// Decimated series of chosen cases: the GPU's against the CPU f32 twin's, sample for
/// sample; series requests leave the summaries alone; the capacity decimates more.
mod series {
    use super::batch::{impact, mixed_batch};
    use super::{gpu, hsfv1};
    use crate::ensemble::{
        Backend, Case, CaseSeries, CpuBackend, OnDone, SeriesRequest, SeriesSpec, Summary,
    };
    use crate::gpu::{GpuBackend, GpuOptions};
    use crate::simulate::Precision;

    fn run(backend: &dyn Backend, cases: &[Case], series: &SeriesRequest) -> Vec<Summary> {
        let mut out: Vec<Option<Summary>> = vec![None; cases.len()];
        let on_done: &mut OnDone<'_> = &mut |i, s| {
            assert!(out[i].replace(s).is_none(), "case {i} reported twice");
            Ok(())
        };
        backend.run_with_series(cases, series, on_done).unwrap();
        out.into_iter().map(|s| s.expect("reported")).collect()
    }

    /// The CPU f32 twin's series of one case.
    fn cpu_f32_series(case: &Case, spec: &SeriesSpec) -> CaseSeries {
        let sim = hsfv1();
        let p = sim.prepare(case, Precision::F32).unwrap();
        let summary = sim.run_prepared(p, Some(spec)).unwrap();
        summary.series.expect("a series was asked for")
    }

    /// A straight periodic run, a curved one and a run that leaves the tables at once,
    /// 40 m each.
    fn short_batch() -> Vec<Case> {
        let mut cases: Vec<Case> = mixed_batch()
            .into_iter()
            .take(3)
            .map(|c| Case {
                distance_m: 40.0,
                ..c
            })
            .collect();
        cases.push(impact(60.0));
        cases
    }

    /// Same length, the same distances, and every quantity within the whole-run parity
    /// tolerance: 1 % of the CPU value or 0.05 mm for displacements; 1 % of the CPU
    /// series' largest magnitude for velocities and angles (which pass through zero).
    fn assert_series_match(what: &str, gpu: &CaseSeries, cpu: &CaseSeries) -> f64 {
        assert_eq!(gpu.samples.len(), cpu.samples.len(), "{what}: lengths");
        assert_eq!(
            (gpu.spacing_m, gpu.decimated),
            (cpu.spacing_m, cpu.decimated)
        );
        let scale: Vec<f64> = (1..8)
            .map(|k| {
                cpu.samples
                    .iter()
                    .map(|s| s.values()[k].abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let mut worst = 0.0f64;
        for (n, (g, c)) in gpu.samples.iter().zip(&cpu.samples).enumerate() {
            let (g, c) = (g.values(), c.values());
            assert_eq!(g[0], c[0], "{what}: distance of sample {n}");
            for k in 1..8 {
                let displacement = matches!(k, 1 | 4 | 6 | 7);
                let tol = if displacement {
                    (0.01 * c[k].abs()).max(5e-5)
                } else {
                    0.01 * scale[k - 1]
                };
                let d = (g[k] - c[k]).abs();
                worst = worst.max(d / tol);
                assert!(
                    d <= tol,
                    "{what}: sample {n} column {k}: gpu {} cpu {}",
                    g[k],
                    c[k]
                );
            }
        }
        worst
    }

    #[test]
    fn gpu_series_matches_cpu_f32_series_sample_for_sample() {
        if gpu().is_none() {
            return;
        }
        let backend = GpuBackend::new(hsfv1().clone(), GpuOptions::default()).unwrap();
        let cases = short_batch();
        let request = SeriesRequest::new(vec![0, 2, 3], 0.5);
        let spec = request.for_case(0).unwrap();
        let summaries = run(&backend, &cases, &request);
        assert!(summaries[1].series.is_none(), "case 1 was not chosen");
        let mut worst = 0.0f64;
        for i in [0, 2, 3] {
            let gpu = summaries[i].series.as_ref().expect("chosen case");
            let cpu = cpu_f32_series(&cases[i], &spec);
            worst = worst.max(assert_series_match(&format!("case {i}"), gpu, &cpu));
            eprintln!("case {i}: {} samples", gpu.samples.len());
        }
        // 40 m every 0.5 m, from 0 to 40 m inclusive; the impact case stops within metres.
        let full = summaries[0].series.as_ref().unwrap();
        assert_eq!(full.samples.len(), 81);
        assert!((full.samples[80].distance_m - 40.0).abs() < 0.01);
        assert!(summaries[3].series.as_ref().unwrap().samples.len() < 10);
        eprintln!("series parity: worst difference {worst:.3} of the tolerance");
    }

    #[test]
    fn series_requests_leave_the_summaries_unchanged_across_chunks() {
        if gpu().is_none() {
            return;
        }
        let options = GpuOptions {
            max_chunk_cases: 2,
            ..GpuOptions::default()
        };
        let backend = GpuBackend::new(hsfv1().clone(), options).unwrap();
        let cases: Vec<Case> = short_batch()
            .into_iter()
            .map(|c| Case {
                distance_m: 20.0,
                ..c
            })
            .collect();
        let plain = run(&backend, &cases, &SeriesRequest::none());
        let with = run(&backend, &cases, &SeriesRequest::new(vec![1, 2], 1.0));
        for (i, (p, w)) in plain.iter().zip(&with).enumerate() {
            assert!(p.series.is_none());
            assert_eq!(w.series.is_some(), i == 1 || i == 2, "case {i}");
            let stripped = Summary {
                series: None,
                ..w.clone()
            };
            assert_eq!(&stripped, p, "case {i}");
        }
        // Chunk 1 holds cases 0-1, chunk 2 cases 2-3: each chosen case has its own series.
        let spec = SeriesRequest::new(vec![0], 1.0).for_case(0).unwrap();
        for i in [1, 2] {
            let cpu = cpu_f32_series(&cases[i], &spec);
            assert_series_match(&format!("case {i}"), with[i].series.as_ref().unwrap(), &cpu);
        }
    }

    #[test]
    fn series_beyond_capacity_is_decimated_more_on_gpu_and_cpu_alike() {
        if gpu().is_none() {
            return;
        }
        let backend = GpuBackend::new(hsfv1().clone(), GpuOptions::default()).unwrap();
        let cases = vec![Case {
            distance_m: 30.0,
            ..mixed_batch()[0].clone()
        }];
        // 30 m every 0.5 m would be 61 samples; at most 20 fit.
        let request = SeriesRequest {
            max_samples: 20,
            ..SeriesRequest::new(vec![0], 0.5)
        };
        let gpu = run(&backend, &cases, &request).remove(0).series.unwrap();
        let cpu = cpu_f32_series(&cases[0], &request.for_case(0).unwrap());
        assert!(gpu.decimated && gpu.spacing_m > 0.5, "{}", gpu.spacing_m);
        assert!(gpu.samples.len() <= 20 && gpu.samples.len() >= 15);
        assert!(gpu.decimation_note().unwrap().contains("20 samples"));
        assert_series_match("decimated", &gpu, &cpu);
    }

    /// The CPU backend (f64) returns the series of the chosen cases only, at the same
    /// distances as the f32 twin (needs no GPU).
    #[test]
    fn cpu_backend_returns_series_of_chosen_cases() {
        let cases: Vec<Case> = short_batch()
            .into_iter()
            .take(2)
            .map(|c| Case {
                distance_m: 10.0,
                ..c
            })
            .collect();
        let request = SeriesRequest::new(vec![1], 0.5);
        let summaries = run(&CpuBackend::new(hsfv1().clone(), 1), &cases, &request);
        assert!(summaries[0].series.is_none());
        let f64_series = summaries[1].series.as_ref().unwrap();
        let f32_series = cpu_f32_series(&cases[1], &request.for_case(1).unwrap());
        // 10 m every 0.5 m (rounded to whole steps): 20 or 21 samples.
        assert_eq!(f64_series.samples.len(), f32_series.samples.len());
        assert!((20..=21).contains(&f64_series.samples.len()));
        for (a, b) in f64_series.samples.iter().zip(&f32_series.samples) {
            assert_eq!(a.distance_m, b.distance_m);
            assert!((a.y_lw_m - b.y_lw_m).abs() < 5e-5, "{a:?} {b:?}");
        }
    }
}

mod extremes;

/// Measurement behind the state-capacity choice (src/gpu/model.rs): for each capacity in
/// `RAILSTAB_CAPACITIES` (default 48,128), the time of the model probe on HSFV1 (42 states)
/// compiled for it, on 64 states (mostly the driver's compile: llvmpipe compiles at the
/// first dispatch) and on 12 800 (plus the run). Run it with Mesa's shader cache off, so
/// every call compiles: `MESA_SHADER_CACHE_DISABLE=true RAILSTAB_REQUIRE_GPU=1 cargo test
/// --lib capacity_cost -- --ignored --nocapture`.
#[test]
#[ignore = "a measurement (minutes on lavapipe)"]
fn capacity_cost() {
    use std::time::Instant;
    let Some(ctx) = gpu() else { return };
    let capacities: Vec<usize> = std::env::var("RAILSTAB_CAPACITIES")
        .unwrap_or_else(|_| "48,128".into())
        .split(',')
        .filter_map(|c| c.trim().parse().ok())
        .collect();
    let sim = hsfv1();
    let tc = track(sim, 600.0, 30.0);
    let model64 = sim.model(&tc);
    let stationary = crate::model::stationary::stationary_state(&model64).unwrap();
    let model = sim.model_f32(&tc);
    let states = random_states(&model64, &stationary, 12_800);
    for capacity in capacities {
        let start = Instant::now();
        probe::rhs_with_capacity(ctx, &model, &states[..64], capacity).unwrap();
        let compile = start.elapsed();
        let start = Instant::now();
        probe::rhs_with_capacity(ctx, &model, &states, capacity).unwrap();
        eprintln!(
            "capacity {capacity}: probe_rhs on 64 states {compile:?}, on 12 800 states {:?}",
            start.elapsed()
        );
    }
}

/// Runs that start where a wheel has two patches (y0 4.5 mm: the table blends in the patches
/// as contacts) or pass there end as on the CPU f32 path (the kernel's extra FASTSIM calls
/// count against llvmpipe's loop limit: [`super::model::loop_iterations_per_step`]), and as
/// with one contact per wheel within a few per cent.
#[test]
fn runs_through_two_patch_entries_match_the_cpu() {
    let Some(ctx) = gpu() else { return };
    let cases: Vec<_> = [0.0045, 0.0044, 0.006]
        .iter()
        .map(|&y0| batch::case(f64::INFINITY, 40.0, y0, 20.0))
        .collect();
    let gpu =
        super::GpuBackend::with_context(ctx.clone(), hsfv1().clone(), Default::default()).unwrap();
    for (case, g) in cases.iter().zip(batch::run(&gpu, &cases)) {
        let c = batch::cpu_f32(case);
        eprintln!(
            "y0 {}: gpu {} {:?} | cpu {} {:?}",
            case.y0_m, g.status, g.ptp_m, c.status, c.ptp_m
        );
        assert_eq!(g.status, c.status, "y0 {}", case.y0_m);
        let (gp, cp) = (g.ptp_m.unwrap(), c.ptp_m.unwrap());
        assert!((gp - cp).abs() <= 1e-3 * cp, "y0 {}: {gp} {cp}", case.y0_m);
    }
}
