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
    let n = layout.n_dof;
    let i = layout.leading_wheelset();
    let mut x = vec![0.0; layout.n_state];
    let sample = model.table.sample(y_rel, 0.0);
    let set = |x: &mut [f64], dof: Dof, q: f64, v: f64| {
        let k = layout.wheelset_dof(i, dof).unwrap();
        x[k] = q;
        x[n + k] = v;
    };
    set(&mut x, Dof::Y, y_rel, SPEED * motion.y_rate);
    set(&mut x, Dof::X, 0.0, SPEED * motion.x_rate);
    set(&mut x, Dof::Z, sample.z_shift, 0.0);
    set(&mut x, Dof::Roll, sample.roll, 0.0);
    set(&mut x, Dof::Yaw, 0.0, SPEED * motion.yaw_rate);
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

/// Per y_rel: the model's action and the strip-wise references on the virtual-penetration
/// and (with `exact`) the exact half-space loads, for every motion.
struct Row {
    y_rel: f64,
    /// The wheel's table arm: the moments are compared about the vertical through it.
    arm: f64,
    model: Vec<WheelAction>,
    virtual_strips: Vec<WheelAction>,
    exact_strips: Option<Vec<WheelAction>>,
}

fn rows(s: &Setup, ys: &[f64], exact: bool) -> Vec<Row> {
    let track = s.sim.track_case(&Track::straight(), SPEED).unwrap();
    let mut model = s.sim.model(&track);
    model.params.friction = FRICTION;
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
            let (strips, contacts, approach) = wheel_strip_contacts(&pose, &s.settings).unwrap();
            let load = s.settings.wheel_load;
            let material = s.settings.material;
            let vp = virtual_patch(&strips, load, material, s.settings.region).unwrap();
            let exact_view = exact.then(|| exact_patch(&strips, load, material, approach, 2e-4));
            let on = |half: &[f64], loads: &[f64]| -> Vec<WheelAction> {
                MOTIONS
                    .iter()
                    .map(|&m| strip_action(s, &model, &strips, &contacts, half, loads, m))
                    .collect()
            };
            Row {
                y_rel,
                arm: model.table.sample(y_rel, 0.0).wheels[0].arm,
                model: MOTIONS
                    .iter()
                    .map(|&m| model_action(s, &model, y_rel, m))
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

/// Prints the comparison and returns, per reference, the largest difference over the rows
/// and motions (`[fx/μQ, fy/Q, fz/Q, moment N m]`).
fn report(s: &Setup, rows: &[Row]) -> ([f64; 4], Option<[f64; 4]>) {
    let load = s.settings.wheel_load;
    let mut worst_vp = [0.0f64; 4];
    let mut worst_exact: Option<[f64; 4]> = None;
    for (m, motion) in MOTIONS.iter().enumerate() {
        println!("motion: {}", motion.label);
        println!(
            "  y_rel mm | model Fx Fy Fz [kN] M [N m] | vs VP strips dFx/muQ dFy/Q dFz/Q dM | vs exact strips"
        );
        for r in rows {
            let w = &r.model[m];
            let dv = differences(w, &r.virtual_strips[m], r.arm, load);
            for k in 0..4 {
                worst_vp[k] = worst_vp[k].max(dv[k]);
            }
            let exact = r.exact_strips.as_ref().map(|e| {
                let de = differences(w, &e[m], r.arm, load);
                let worst = worst_exact.get_or_insert([0.0; 4]);
                for k in 0..4 {
                    worst[k] = worst[k].max(de[k]);
                }
                format!(
                    "{:.2}% {:.2}% {:.2}% {:.0}",
                    100.0 * de[0],
                    100.0 * de[1],
                    100.0 * de[2],
                    de[3]
                )
            });
            println!(
                "  {:+5.1} | {:+7.2} {:+7.2} {:7.2} {:+7.0} | {:.2}% {:.2}% {:.2}% {:.0} | {}",
                r.y_rel * 1e3,
                w.fx * 1e-3,
                w.fy * 1e-3,
                w.fz * 1e-3,
                w.yaw_moment + r.arm * w.fx,
                100.0 * dv[0],
                100.0 * dv[1],
                100.0 * dv[2],
                dv[3],
                exact.unwrap_or_default()
            );
        }
    }
    let show = |w: &[f64; 4]| {
        format!(
            "Fx {:.2}% of muQ, Fy {:.2}% of Q, Fz {:.2}% of Q, moment {:.0} N m",
            100.0 * w[0],
            100.0 * w[1],
            100.0 * w[2],
            w[3]
        )
    };
    println!("largest vs virtual-penetration strips: {}", show(&worst_vp));
    if let Some(w) = &worst_exact {
        println!("largest vs exact half-space strips: {}", show(w));
    }
    (worst_vp, worst_exact)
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
    let (vp, exact) = report(&s, &rows);
    let exact = exact.unwrap();
    assert!(vp.iter().chain(&exact).all(|d| d.is_finite()));
}
