//! The model's resultant wheel forces against strip-wise FASTSIM with every strip in its own
//! contact plane, over y_rel −8…+8 mm on S1002/UIC60 (HSFV1's static wheel load), at several
//! wheelset motions: how far one contact plane per wheel (or per piece) is from the strips.
//!
//! The reference takes the strips the elastic contact is solved on, each with its own contact
//! angle, rolling radius, arm and lead from the profiles at the pose, its load and
//! half-length from the normal solution (the exact half-space one, or the virtual
//! penetration the tables use), its own creepages from the wheelset's motion, and FASTSIM
//! along it (parabolic bound carrying the strip's load, the kernel's law) with the
//! flexibility of its connected patch's equivalent ellipse. Its forces are summed in the track
//! frame with the strip normals. The model's forces come from `Model::contact_report` at a
//! state on the table's grid node (the wheelset at the rigid pose's height and roll, each
//! rail mass raised by its wheel's approach so that the wheel carries its static load).

use railstab::contact::elastic::Strip;
use railstab::contact::{fastsim_strips_with_bound, Contact, Creepage, PatchStrip, TractionBound};
use railstab::geometry::elastic::{elastic_wheel, wheel_strip_contacts, WheelPose};
use railstab::geometry::patch::{exact_patch, virtual_patch};
use railstab::geometry::{ContactPair, ElasticSettings, WheelContact, WheelSide};
use railstab::model::Model;
use railstab::simulate::{static_wheel_load, Simulation};
use railstab::track::Track;
use railstab::vehicle::{Dof, Vehicle};
use rayon::prelude::*;

/// The wheelset's motion the forces are taken at: longitudinal and lateral rates over V,
/// yaw rate over V [1/m].
#[derive(Debug, Clone, Copy)]
struct Motion {
    label: &'static str,
    x_rate: f64,
    y_rate: f64,
    yaw_rate: f64,
}

const MOTIONS: [Motion; 4] = [
    Motion {
        label: "rolling (geometry only)",
        x_rate: 0.0,
        y_rate: 0.0,
        yaw_rate: 0.0,
    },
    Motion {
        label: "lateral 2e-3",
        x_rate: 0.0,
        y_rate: 2e-3,
        yaw_rate: 0.0,
    },
    Motion {
        label: "longitudinal 1e-3",
        x_rate: 1e-3,
        y_rate: 0.0,
        yaw_rate: 0.0,
    },
    Motion {
        label: "yaw rate 2e-3/m, lateral -4e-3",
        x_rate: 0.0,
        y_rate: -4e-3,
        yaw_rate: 2e-3,
    },
];

/// A wheel's resultant contact action in the track frame: longitudinal, lateral, vertical
/// force [N] and the moment about the vertical axis through the wheelset centre [N m].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct WheelAction {
    fx: f64,
    fy: f64,
    fz: f64,
    yaw_moment: f64,
}

const SPEED: f64 = 50.0;
const FRICTION: f64 = 0.3;

struct Setup {
    sim: Simulation,
    pair: ContactPair,
    settings: ElasticSettings,
}

fn setup() -> Setup {
    let vehicle = Vehicle::hsfv1();
    let sim = Simulation::from_profiles(vehicle.clone(), "s1002", "uic60").unwrap();
    let pair = Simulation::pair_of(
        &vehicle,
        "s1002",
        "uic60",
        railstab::geometry::RollModel::Rigid,
    )
    .unwrap();
    let c = &vehicle.contact;
    let material =
        railstab::contact::Material::from_shear_modulus(c.shear_modulus_pa, c.poisson_ratio);
    let settings = ElasticSettings {
        region: c.patch_region,
        ..ElasticSettings::new(material, static_wheel_load(&sim.layout))
    };
    Setup {
        sim,
        pair,
        settings,
    }
}

/// The model's action on the left wheel of the leading wheelset at `y_rel` (a table node,
/// yaw 0) under `motion`.
fn model_action(s: &Setup, model: &Model<f64>, y_rel: f64, motion: Motion) -> WheelAction {
    let layout = &model.layout;
    let i = layout.leading_wheelset();
    let mut x = state_at(model, y_rel, 0.0, motion);
    let rigid = s.pair.solve(y_rel, 0.0, 0.0).unwrap();
    for (j, side) in [WheelSide::Left, WheelSide::Right].into_iter().enumerate() {
        let pose = WheelPose {
            pair: &s.pair,
            side,
            solution: &rigid,
            y_rel,
            yaw: 0.0,
        };
        let wheel = elastic_wheel(&pose, &s.settings).unwrap();
        x[layout.rail_vertical(i, j).unwrap()] = wheel.approach;
    }
    let w = model.contact_report(&x).wheels[i][0];
    WheelAction {
        fx: w.force[0],
        fy: w.force[1],
        fz: w.force[2],
        yaw_moment: w.yaw_moment,
    }
}

/// Strip-wise FASTSIM with every strip in its own plane (see the module doc) on the strips
/// `strips` described by `contacts`, with per-strip loads and half-lengths `load`,
/// `half_length` (left wheel, σ = +1).
fn strip_action(
    s: &Setup,
    model: &Model<f64>,
    strips: &[Strip],
    contacts: &[Option<WheelContact>],
    half_length: &[f64],
    load: &[f64],
    motion: Motion,
) -> WheelAction {
    let p = &model.params;
    let (r0, kappa, sigma) = (p.r0, p.curvature, 1.0);
    let material = s.settings.material;
    let mut out = WheelAction::default();
    let mut k = 0;
    while k < strips.len() {
        if !(load[k] > 0.0 && half_length[k] > 0.0) {
            k += 1;
            continue;
        }
        // One connected patch: its equivalent ellipse gives the flexibility.
        let first = k;
        while k < strips.len() && load[k] > 0.0 && half_length[k] > 0.0 {
            k += 1;
        }
        let run = first..k;
        let semi_b = 0.5 * run.clone().map(|m| strips[m].width).sum::<f64>();
        let area: f64 = run
            .clone()
            .map(|m| 2.0 * half_length[m] * strips[m].width)
            .sum();
        let ellipse = Contact {
            a: area / (std::f64::consts::PI * semi_b),
            b: semi_b,
            normal_force: run.clone().map(|m| load[m]).sum(),
            shear_modulus: material.shear_modulus(),
            poisson: material.poisson,
            mu: FRICTION,
        };
        let coefficients = ellipse.coefficients().unwrap();
        for m in run {
            let c = contacts[m].expect("a loaded strip has a profile slice");
            let (sin, cos) = c.contact_angle.sin_cos();
            let arm = c.lateral_arm;
            let creepage = Creepage {
                xi: motion.x_rate - sigma * arm * motion.yaw_rate + (r0 - c.rolling_radius) / r0
                    - sigma * arm * kappa,
                eta: motion.y_rate / cos,
                phi: -sigma * sin / r0 + (motion.yaw_rate + kappa) * cos,
            };
            let strip = PatchStrip {
                y: 0.0,
                width: strips[m].width,
                half_length: half_length[m],
                load: load[m],
                xi_offset: 0.0,
            };
            let f = fastsim_strips_with_bound(
                &[strip],
                &ellipse,
                coefficients,
                creepage,
                400,
                TractionBound::Parabolic,
            );
            let fy = f.fy * cos - sigma * load[m] * sin;
            let fz = f.fy * sigma * sin + load[m] * cos;
            out.fx += f.fx;
            out.fy += fy;
            out.fz += fz;
            out.yaw_moment += c.x_lead * fy - sigma * arm * f.fx + cos * f.mz;
        }
    }
    out
}

/// `model` with one contact per wheel (every blend zero, `wheel_contacts = "one"`).
fn one_contact_per_wheel(model: &Model<f64>) -> Model<f64> {
    let mut single = model.clone();
    single.table.one_contact_per_wheel();
    single
}

/// Per y_rel: the model's action and the strip-wise references on the virtual-penetration
/// and (with `exact`) the exact half-space loads, for every motion.
struct Row {
    y_rel: f64,
    /// The wheel's table arm: the moments are compared about the vertical through it.
    arm: f64,
    /// The model with each wheel's pieces, and with one contact per wheel (every blend 0).
    model: Vec<WheelAction>,
    single: Vec<WheelAction>,
    virtual_strips: Vec<WheelAction>,
    exact_strips: Option<Vec<WheelAction>>,
}

fn rows(s: &Setup, ys: &[f64], exact: bool) -> Vec<Row> {
    let track = s.sim.track_case(&Track::straight(), SPEED).unwrap();
    let mut model = s.sim.model(&track);
    model.params.friction = FRICTION;
    let single = one_contact_per_wheel(&model);
    ys.par_iter()
        .map(|&y_rel| {
            let rigid = s.pair.solve(y_rel, 0.0, 0.0).unwrap();
            let pose = WheelPose {
                pair: &s.pair,
                side: WheelSide::Left,
                solution: &rigid,
                y_rel,
                yaw: 0.0,
            };
            let described = wheel_strip_contacts(&pose, &s.settings).unwrap();
            let (strips, contacts) = (&described.strips, &described.contacts);
            let approach = described.approach;
            let load = s.settings.wheel_load;
            let material = s.settings.material;
            let vp = virtual_patch(strips, load, material, s.settings.region).unwrap();
            let exact_view = exact.then(|| exact_patch(strips, load, material, approach, 2e-4));
            let on = |half: &[f64], loads: &[f64]| -> Vec<WheelAction> {
                MOTIONS
                    .iter()
                    .map(|&m| strip_action(s, &model, strips, contacts, half, loads, m))
                    .collect()
            };
            Row {
                y_rel,
                arm: model.table.sample(y_rel, 0.0).wheels[0].arm,
                model: MOTIONS
                    .iter()
                    .map(|&m| model_action(s, &model, y_rel, m))
                    .collect(),
                single: MOTIONS
                    .iter()
                    .map(|&m| model_action(s, &single, y_rel, m))
                    .collect(),
                virtual_strips: on(&vp.half_length, &vp.load),
                exact_strips: exact_view.map(|e| on(&e.half_length, &e.load)),
            }
        })
        .collect()
}

/// Differences of the model's action from a reference: lateral, vertical force over the
/// wheel load, longitudinal over μ times it, and the moment about the vertical through the
/// wheel's table arm [N m].
fn differences(model: &WheelAction, reference: &WheelAction, arm: f64, load: f64) -> [f64; 4] {
    let about_arm = |w: &WheelAction| w.yaw_moment + arm * w.fx;
    [
        (model.fx - reference.fx).abs() / (FRICTION * load),
        (model.fy - reference.fy).abs() / load,
        (model.fz - reference.fz).abs() / load,
        (about_arm(model) - about_arm(reference)).abs(),
    ]
}

/// Largest and mean differences (`[fx/μQ, fy/Q, fz/Q, moment N m]`) of one model variant
/// from one reference over the rows and motions.
#[derive(Debug, Clone, Copy, Default)]
struct Spread {
    largest: [f64; 4],
    mean: [f64; 4],
}

impl Spread {
    fn of(
        s: &Setup,
        rows: &[Row],
        model: fn(&Row) -> &[WheelAction],
        reference: fn(&Row) -> Option<&[WheelAction]>,
    ) -> Option<Spread> {
        let load = s.settings.wheel_load;
        let mut out = Spread::default();
        let mut count = 0.0;
        for r in rows {
            let reference = reference(r)?;
            for (w, f) in model(r).iter().zip(reference) {
                let d = differences(w, f, r.arm, load);
                for (k, d) in d.iter().enumerate() {
                    out.largest[k] = out.largest[k].max(*d);
                    out.mean[k] += d;
                }
                count += 1.0;
            }
        }
        out.mean = out.mean.map(|m| m / count);
        Some(out)
    }

    fn show(&self) -> String {
        let f = |w: &[f64; 4]| {
            format!(
                "Fx {:.2}% of muQ, Fy {:.2}% of Q, Fz {:.2}% of Q, moment {:.1} N m",
                100.0 * w[0],
                100.0 * w[1],
                100.0 * w[2],
                w[3]
            )
        };
        format!("largest {}; mean {}", f(&self.largest), f(&self.mean))
    }
}

/// The comparison of each model variant with each reference (`[pieces, single]` ×
/// `[virtual penetration, exact]`).
struct Comparison {
    pieces: [Option<Spread>; 2],
    single: [Option<Spread>; 2],
}

/// Prints the rows and the comparison.
fn report(s: &Setup, rows: &[Row]) -> Comparison {
    let load = s.settings.wheel_load;
    for (m, motion) in MOTIONS.iter().enumerate() {
        println!("motion: {}", motion.label);
        println!(
            "  y_rel mm | model Fx Fy Fz [kN] M [N m] | vs VP strips dFx/muQ dFy/Q dFz/Q dM: pieces, one contact | vs exact strips: pieces, one contact"
        );
        for r in rows {
            let w = &r.model[m];
            let cells = |reference: &WheelAction| {
                let (dp, ds) = (
                    differences(w, reference, r.arm, load),
                    differences(&r.single[m], reference, r.arm, load),
                );
                format!(
                    "{:.2}% {:.2}% {:.2}% {:.0}, {:.2}% {:.2}% {:.2}% {:.0}",
                    100.0 * dp[0],
                    100.0 * dp[1],
                    100.0 * dp[2],
                    dp[3],
                    100.0 * ds[0],
                    100.0 * ds[1],
                    100.0 * ds[2],
                    ds[3]
                )
            };
            println!(
                "  {:+5.1} | {:+7.2} {:+7.2} {:7.2} {:+7.0} | {} | {}",
                r.y_rel * 1e3,
                w.fx * 1e-3,
                w.fy * 1e-3,
                w.fz * 1e-3,
                w.yaw_moment + r.arm * w.fx,
                cells(&r.virtual_strips[m]),
                r.exact_strips
                    .as_ref()
                    .map(|e| cells(&e[m]))
                    .unwrap_or_default()
            );
        }
    }
    fn vp(r: &Row) -> Option<&[WheelAction]> {
        Some(&r.virtual_strips)
    }
    fn exact(r: &Row) -> Option<&[WheelAction]> {
        r.exact_strips.as_deref()
    }
    fn pieces(r: &Row) -> &[WheelAction] {
        &r.model
    }
    fn single(r: &Row) -> &[WheelAction] {
        &r.single
    }
    let out = Comparison {
        pieces: [
            Spread::of(s, rows, pieces, vp),
            Spread::of(s, rows, pieces, exact),
        ],
        single: [
            Spread::of(s, rows, single, vp),
            Spread::of(s, rows, single, exact),
        ],
    };
    for (label, variant) in [("pieces", &out.pieces), ("one contact", &out.single)] {
        for (reference, spread) in ["virtual-penetration strips", "exact half-space strips"]
            .iter()
            .zip(variant)
        {
            if let Some(spread) = spread {
                println!("{label} vs {reference}: {}", spread.show());
            }
        }
    }
    out
}

/// The sweep over y_rel −8…+8 mm every 0.5 mm against both references (33 exact half-space
/// solutions: a few minutes). Prints the table docs/validation.md quotes:
/// `cargo test --release --test patch_contacts -- --ignored --nocapture`.
#[test]
#[ignore = "slow: 33 exact half-space solutions (a few minutes)"]
fn wheel_forces_against_strip_wise_fastsim_over_the_lateral_range() {
    let s = setup();
    let ys: Vec<f64> = (-16..=16).map(|k| k as f64 * 5e-4).collect();
    let rows = rows(&s, &ys, true);
    let c = report(&s, &rows);
    assert!(c.pieces[1].is_some() && c.single[1].is_some());
}

/// A state of `model` with its leading wheelset at `y_rel` (yaw 0: a table node), `dz` [m]
/// from the rigid pose's height, at its roll, moving with `motion` (the other coordinates at
/// zero).
fn state_at(model: &Model<f64>, y_rel: f64, dz: f64, motion: Motion) -> Vec<f64> {
    let layout = &model.layout;
    let n = layout.n_dof;
    let i = layout.leading_wheelset();
    let sample = model.table.sample(y_rel, 0.0);
    let mut x = vec![0.0; layout.n_state];
    for (dof, q, v) in [
        (Dof::Y, y_rel, SPEED * motion.y_rate),
        (Dof::X, 0.0, SPEED * motion.x_rate),
        (Dof::Z, sample.z_shift + dz, 0.0),
        (Dof::Roll, sample.roll, 0.0),
        (Dof::Yaw, 0.0, SPEED * motion.yaw_rate),
    ] {
        let k = layout.wheelset_dof(i, dof).unwrap();
        x[k] = q;
        x[n + k] = v;
    }
    x
}

fn rigid_contact_simulation() -> Simulation {
    let mut vehicle = Vehicle::hsfv1();
    vehicle.contact.contact_model = railstab::contact::ContactModel::Rigid;
    Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
}

/// Where every wheel has one patch (one contact point on the rigid tables), the right-hand
/// side is bitwise the one-contact model's (every blend zeroed), in f64 and f32, on the
/// elastic tables (y_rel −4…+4 mm) and the rigid ones (1…4 mm, one point each side); where a
/// wheel has two patches or two points it differs.
#[test]
fn wheels_of_one_patch_are_one_contact_as_before() {
    let elastic = setup().sim;
    let rigid = rigid_contact_simulation();
    for (sim, one_patch, two_patches) in [
        (&elastic, (-40..=40).collect::<Vec<i32>>(), vec![45]),
        (&rigid, (10..=40).collect(), vec![0, 50]),
    ] {
        let track = sim.track_case(&Track::straight(), SPEED).unwrap();
        let model = sim.model(&track);
        let single = one_contact_per_wheel(&model);
        let rhs = |m: &Model<f64>, x: &[f64]| {
            let mut dx = vec![0.0; x.len()];
            m.rhs(x, &mut dx);
            dx
        };
        let model32 = sim.model_f32(&track);
        let mut single32 = model32.clone();
        single32.table.one_contact_per_wheel();
        for (tenths, same) in one_patch
            .iter()
            .map(|&t| (t, true))
            .chain(two_patches.iter().map(|&t| (t, false)))
        {
            let y = tenths as f64 * 1e-4;
            for motion in MOTIONS {
                let x = state_at(&model, y, -1e-4, motion);
                let blends = model.table.sample(y, 0.0).blend;
                assert_eq!(blends.iter().all(|&b| b == 0.0), same, "y {y} {blends:?}");
                let (a, b) = (rhs(&model, &x), rhs(&single, &x));
                assert_eq!(a == b, same, "y {y} {}", motion.label);
                let x32: Vec<f32> = x.iter().map(|&v| v as f32).collect();
                let (mut a32, mut b32) = (vec![0.0f32; x.len()], vec![0.0f32; x.len()]);
                model32.rhs(&x32, &mut a32);
                single32.rhs(&x32, &mut b32);
                assert_eq!(a32 == b32, same, "f32 y {y} {}", motion.label);
            }
        }
    }
}

/// A wheel touching the tread and the flange root at once (rigid tables, y_rel 5 mm) and one
/// with two elastic patches (4.5 mm) are two contacts, each with its own angle, whose normal
/// forces sum to the wheel's (the wheel's vertical load and lateral normal component), and
/// whose creep forces each saturate at friction times their own normal force (within 5 %).
#[test]
fn two_patches_are_two_contacts_that_share_the_load() {
    use railstab::contact::{creep_forces_shaped, Patch};
    let elastic = setup().sim;
    let rigid = rigid_contact_simulation();
    for (sim, y, label) in [
        (&rigid, 5e-3, "rigid two-point"),
        (&elastic, 4.5e-3, "elastic two patches"),
    ] {
        let sample = sim.table.sample(y, 0.0);
        let whole = sample.wheels[0];
        assert!(
            sample.blend[0] > 0.0,
            "{label}: the wheel is its pieces here"
        );
        let pieces = sim.table.pieces(&sample, 0);
        let loaded: Vec<_> = pieces.iter().filter(|p| p.approach > 0.0).collect();
        assert_eq!(loaded.len(), 2, "{label}");
        let angles: Vec<f64> = loaded.iter().map(|p| p.contact_angle).collect();
        println!(
            "{label}: blend {:.2}, angles {:.3} and {:.3} rad (wheel {:.3}), shares {:.3} {:.3}",
            sample.blend[0],
            angles[0],
            angles[1],
            whole.contact_angle,
            loaded[0].approach,
            loaded[1].approach
        );
        assert!((angles[0] - angles[1]).abs() > 0.05, "{label}: {angles:?}");
        let (sin, cos) = loaded.iter().fold((0.0, 0.0), |(s, c), p| {
            (
                s + p.approach * p.contact_angle.sin(),
                c + p.approach * p.contact_angle.cos(),
            )
        });
        assert!(
            (sin - whole.contact_angle.sin()).abs() < 1e-9,
            "{label}: {sin}"
        );
        assert!(
            (cos - whole.contact_angle.cos()).abs() < 1e-9,
            "{label}: {cos}"
        );
        // Each saturates at its own share of mu N.
        let normal = 90e3;
        for p in &loaded {
            let n = p.approach * normal;
            let root = n.cbrt();
            let patch = Patch {
                a: p.coeff_a * root,
                b: p.coeff_b * root,
                mu_n: FRICTION * n,
                g: 8e10,
                c11: p.c11,
                c22: p.c22,
                c23: p.c23,
            };
            let f = creep_forces_shaped(
                &patch,
                &p.shape,
                Creepage {
                    xi: 0.05,
                    eta: 0.0,
                    phi: 0.0,
                },
            );
            assert!(
                (f.fx.abs() / (FRICTION * n) - 1.0).abs() < 0.05,
                "{label}: {f:?} of {n}"
            );
        }
    }
    // In a run, the two contacts' summed normal force carries the wheel: the vertical force
    // on the wheel is the one-contact model's up to the creep forces' vertical parts.
    let track = rigid.track_case(&Track::straight(), SPEED).unwrap();
    let model = rigid.model(&track);
    let single = one_contact_per_wheel(&model);
    let x = state_at(&model, 5e-3, -1e-4, MOTIONS[0]);
    let (a, b) = (model.contact_report(&x), single.contact_report(&x));
    let i = model.layout.leading_wheelset();
    let (wa, wb) = (a.wheels[i][0], b.wheels[i][0]);
    assert_eq!(wa.normal, wb.normal);
    assert!(
        (wa.force[2] - wb.force[2]).abs() < 0.02 * wa.normal,
        "{wa:?} {wb:?}"
    );
    assert!(wa.force != wb.force);
}
