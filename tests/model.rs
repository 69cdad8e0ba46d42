//! The vehicle-track model and single runs: decay below the critical speed, mirror
//! symmetry, curving, Klingel kinematics, step-size convergence and bad cases.

mod common;
use common::cone;
use railstab::classify::RunClass;
use railstab::geometry::{ContactPair, TrackLayout};
use railstab::integrate::{run_adaptive, Control, DopriOptions};
use railstab::model::stationary::stationary_state;
use railstab::model::Layout;
use railstab::profile::{resolve, ProfileKind};
use railstab::simulate::{Precision, RunCase, Simulation, StepSize};
use railstab::track::{CantRule, Track, Turn};
use railstab::vehicle::Vehicle;
use railstab::vehicle::{Dof, OneOrThree};
use std::sync::OnceLock;

/// State index of the built-in HSFV1's leading wheelset's lateral displacement.
fn lead_y_index() -> usize {
    let layout = Layout::of(&Vehicle::hsfv1()).unwrap();
    layout.wheelset_dof(0, Dof::Y).unwrap()
}

fn hsfv1() -> &'static Simulation {
    static SIM: OnceLock<Simulation> = OnceLock::new();
    SIM.get_or_init(|| Simulation::from_profiles(Vehicle::hsfv1(), "s1002", "uic60").unwrap())
}

fn case(track: Track, v: f64, y0: f64, distance: f64) -> RunCase {
    RunCase {
        track,
        speed_mps: v,
        y0_m: y0,
        yaw0_rad: 0.0,
        distance_m: distance,
        dt_s: hsfv1().step_rule(StepSize::Auto).dt_at(v),
        precision: Precision::F64,
        early_stop: false,
    }
}

fn lead_y(series: &railstab::simulate::Series) -> Vec<f64> {
    series.states.iter().map(|x| x[lead_y_index()]).collect()
}

#[test]
fn straight_track_at_20_mps_decays() {
    let result = hsfv1()
        .run(&case(Track::straight(), 20.0, 0.0045, 600.0), None)
        .unwrap();
    let y = result.final_state[lead_y_index()];
    assert!(y.abs() < 1e-5, "final y_lw {y}");
    assert_eq!(
        result.classification.class,
        RunClass::Stationary,
        "{:?}",
        result.classification
    );
}

/// Early stop: the decaying 20 m/s run settles long before its 2000 m and reports the
/// stationary solution the full run ends on.
#[test]
fn settled_run_stops_early_with_the_metrics_of_the_full_run() {
    let sim = hsfv1();
    let full_case = case(Track::straight(), 20.0, 0.0045, 2000.0);
    let early_case = RunCase {
        early_stop: true,
        ..full_case.clone()
    };
    let (early, full) = (
        sim.run(&early_case, None).unwrap(),
        sim.run(&full_case, None).unwrap(),
    );
    let (e, f) = (&early.classification, &full.classification);
    eprintln!("early: {e:?}\nfull: {f:?}");
    assert_eq!(e.class, RunClass::Stationary);
    assert_eq!(f.class, RunClass::Stationary);
    assert_eq!(f.settled_m, None);
    let at = e.settled_m.expect("the early-stop run settles");
    // Two complete 100 m windows at the earliest (the last sample of the second is at
    // 199.95 m), long before the 2000 m.
    assert!((199.0..1000.0).contains(&at), "settled at {at} m");
    for (what, a, b) in [
        ("y_max", e.y_max_m, f.y_max_m),
        ("y_min", e.y_min_m, f.y_min_m),
        ("y_absmax", e.y_absmax_m, f.y_absmax_m),
        ("ptp", e.ptp_m, f.ptp_m),
    ] {
        assert!((a - b).abs() < 1e-6, "{what}: early {a}, full {b}");
    }
    let (ye, yf) = (
        early.final_state[lead_y_index()],
        full.final_state[lead_y_index()],
    );
    assert!((ye - yf).abs() < 1e-6, "final y_lw: early {ye}, full {yf}");
}

/// Early stop on a steady cycle: the 60 m/s hunting run (4 mm p-t-p) stops long before its
/// 2000 m with the class, metrics and wavelength of the full run.
#[test]
fn steady_cycle_stops_early_with_the_metrics_of_the_full_run() {
    let sim = hsfv1();
    let full_case = case(Track::straight(), 60.0, 0.0045, 2000.0);
    let early_case = RunCase {
        early_stop: true,
        ..full_case.clone()
    };
    let (e, f) = (
        sim.run(&early_case, None).unwrap().classification,
        sim.run(&full_case, None).unwrap().classification,
    );
    eprintln!("early: {e:?}\nfull: {f:?}");
    assert_eq!(e.class, RunClass::Periodic);
    assert_eq!(f.class, RunClass::Periodic);
    let at = e.settled_m.expect("the early-stop run stops on its cycle");
    assert!(at < 1000.0, "stopped at {at} m");
    for (what, a, b) in [
        ("y_max", e.y_max_m, f.y_max_m),
        ("y_min", e.y_min_m, f.y_min_m),
        ("ptp", e.ptp_m, f.ptp_m),
        (
            "wavelength",
            e.wavelength_m.unwrap(),
            f.wavelength_m.unwrap(),
        ),
    ] {
        assert!(
            (a - b).abs() <= 1e-3 * b.abs(),
            "{what}: early {a}, full {b}"
        );
    }
}

#[test]
fn opposite_disturbance_mirrors_the_run() {
    let sim = hsfv1();
    let a = sim
        .run(&case(Track::straight(), 35.0, 0.003, 60.0), Some(1.0))
        .unwrap();
    let b = sim
        .run(&case(Track::straight(), 35.0, -0.003, 60.0), Some(1.0))
        .unwrap();
    let (ya, yb) = (
        lead_y(a.series.as_ref().unwrap()),
        lead_y(b.series.as_ref().unwrap()),
    );
    let worst = ya
        .iter()
        .zip(&yb)
        .map(|(p, m)| (p + m).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "y(+y0) + y(-y0) up to {worst}");
}

#[test]
fn left_curve_mirrors_right_curve() {
    let sim = hsfv1();
    let track = |turn| Track::new(600.0, turn, CantRule::default()).unwrap();
    let l = sim
        .run(&case(track(Turn::Left), 30.0, 0.002, 60.0), Some(1.0))
        .unwrap();
    let r = sim
        .run(&case(track(Turn::Right), 30.0, -0.002, 60.0), Some(1.0))
        .unwrap();
    let (yl, yr) = (
        lead_y(l.series.as_ref().unwrap()),
        lead_y(r.series.as_ref().unwrap()),
    );
    let worst = yl
        .iter()
        .zip(&yr)
        .map(|(p, m)| (p + m).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "s_left + s_right up to {worst}");
    assert!(
        yl[0].abs() > 1e-4,
        "the curve moves the wheelset off centre"
    );
}

#[test]
fn curve_600_m_at_30_mps_settles_on_the_stationary_solution() {
    let sim = hsfv1();
    let track = Track::new(600.0, Turn::Right, CantRule::default()).unwrap();
    let result = sim.run(&case(track, 30.0, 0.0045, 800.0), None).unwrap();
    let stationary = result.stationary_state[lead_y_index()];
    let settled = result.final_state[lead_y_index()];
    assert!(stationary.abs() > 1e-4, "stationary y_lw {stationary}");
    assert!(
        (settled - stationary).abs() < 0.01 * stationary.abs(),
        "settled {settled} vs stationary {stationary}"
    );
}

#[test]
fn conical_wheelset_follows_klingel() {
    let lambda = 0.05;
    let mut vehicle = Vehicle::hsfv1();
    for primary in &mut vehicle.element {
        let vertical = match primary.stiffness_n_per_m {
            Some(OneOrThree::Three(k)) => k[2],
            _ => unreachable!("HSFV1's primary springs act along x, y, z"),
        };
        primary.stiffness_n_per_m = Some(OneOrThree::Three([1.0e3, 1.0e3, vertical]));
        if let Some(OneOrThree::Three(c)) = &mut primary.damping_n_s_per_m {
            c[1] = 0.0;
        }
    }
    let rail = resolve("uic60", ProfileKind::Rail).unwrap();
    let layout = TrackLayout {
        inclination: 0.0,
        ..TrackLayout::standard(vehicle.wheelset.nominal_rolling_radius_m)
    };
    let pair = ContactPair::new(&cone(lambda), &rail, layout).unwrap();
    let sim = Simulation::new(vehicle, &pair).unwrap();
    let run = sim
        .run(&case(Track::straight(), 3.0, 0.001, 60.0), Some(0.02))
        .unwrap();
    let series = run.series.unwrap();
    let y = lead_y(&series);
    // Wavelength from the upward zero crossings (linear interpolation between samples).
    let crossings: Vec<f64> = (1..y.len())
        .filter(|&k| y[k - 1] < 0.0 && y[k] >= 0.0)
        .map(|k| {
            series.distance_m[k - 1]
                + (series.distance_m[k] - series.distance_m[k - 1]) * (-y[k - 1])
                    / (y[k] - y[k - 1])
        })
        .collect();
    assert!(
        crossings.len() >= 3,
        "too few oscillations: {}",
        crossings.len()
    );
    let wavelength = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // Klingel with the actual contact semi-distance and rolling radius at the centre.
    let centre = sim.table.sample(0.0, 0.0);
    let (e0, r) = (centre.wheels[0].arm, centre.wheels[0].rolling_radius);
    let klingel = 2.0 * std::f64::consts::PI * (r * e0 / lambda).sqrt();
    assert!(
        (wavelength - klingel).abs() < 0.03 * klingel,
        "wavelength {wavelength} vs Klingel {klingel}"
    );
}

/// Runs `base` at its step and at half of it; asserts the lead wheelset's series (every
/// 0.5 m) agree within 1 % of its largest |y|; returns the base series and that scale.
fn assert_step_halving(base: &RunCase) -> (Vec<f64>, f64) {
    let sim = hsfv1();
    let half = RunCase {
        dt_s: 0.5 * base.dt_s,
        ..base.clone()
    };
    let (a, b) = (
        sim.run(base, Some(0.5)).unwrap(),
        sim.run(&half, Some(0.5)).unwrap(),
    );
    let (ya, yb) = (
        lead_y(a.series.as_ref().unwrap()),
        lead_y(b.series.as_ref().unwrap()),
    );
    let scale = ya.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = ya
        .iter()
        .zip(&yb)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    let v = base.speed_mps;
    assert!(
        worst < 0.01 * scale,
        "{v} m/s, dt {} vs dt/2: {worst} of {scale}",
        base.dt_s
    );
    (ya, scale)
}

/// The automatic step at low speed, where the creep-damped modes set it (1.5e-4 s at
/// 5 m/s, 3.1e-4 s at 10 m/s): halving it changes the run's metrics (max, min, p-t-p,
/// frequency over the tail) by less than 1 % — on the elastic tables (the decay from 4.5 mm)
/// and on the rigid ones with one contact per wheel, whose centre jump keeps a 1 mm cycle at
/// these speeds (the more demanding signal: the cycle is lost at λ·dt above ~2.3).
#[test]
fn automatic_step_is_converged_at_low_speed() {
    let mut rigid_vehicle = Vehicle::hsfv1();
    rigid_vehicle.contact.contact_model = railstab::contact::ContactModel::Rigid;
    rigid_vehicle.contact.wheel_contacts = railstab::contact::WheelContacts::One;
    let rigid = Simulation::from_profiles(rigid_vehicle, "s1002", "uic60").unwrap();
    for (sim, v, distance) in [
        (hsfv1(), 5.0, 80.0),
        (hsfv1(), 10.0, 250.0),
        (&rigid, 5.0, 80.0),
        (&rigid, 10.0, 250.0),
    ] {
        let base = case(Track::straight(), v, 0.0045, distance);
        assert!(base.dt_s < railstab::simulate::MAX_AUTO_DT_S);
        let half = RunCase {
            dt_s: 0.5 * base.dt_s,
            ..base.clone()
        };
        let (a, b) = (
            sim.run(&base, None).unwrap().classification,
            sim.run(&half, None).unwrap().classification,
        );
        assert_eq!(a.class, b.class, "{v} m/s");
        let scale = a.y_absmax_m;
        let pairs = [
            ("y_max", a.y_max_m, b.y_max_m, scale),
            ("y_min", a.y_min_m, b.y_min_m, scale),
            ("ptp", a.ptp_m, b.ptp_m, scale),
            (
                "frequency",
                a.frequency_hz.unwrap_or(0.0),
                b.frequency_hz.unwrap_or(0.0),
                0.0,
            ),
        ];
        for (name, p, q, scale) in pairs {
            let tolerance = 0.01 * p.abs().max(scale);
            assert!((p - q).abs() <= tolerance, "{v} m/s {name}: {p} vs {q}");
        }
    }
}

#[test]
fn step_halving_and_dormand_prince_agree() {
    let sim = hsfv1();
    let v = 50.0;
    let base = case(Track::straight(), v, 0.0045, 80.0);
    let (ya, scale) = assert_step_halving(&base);
    // Dormand-Prince reference on the same initial state, sampled every 0.5 m.
    let track = sim.track_case(&base.track, v).unwrap();
    let model = sim.model(&track);
    let x0 = sim.disturbed(&stationary_state(&model).unwrap(), &base);
    let mut dp = Vec::new();
    let opts = DopriOptions {
        rtol: 1e-8,
        atol: 1e-10,
        ..DopriOptions::default()
    };
    run_adaptive(
        &model,
        &x0,
        0.5 / v,
        ya.len() as u64 - 1,
        &opts,
        |_, _, x| {
            dp.push(x[lead_y_index()]);
            Control::Continue
        },
    )
    .unwrap();
    let worst_dp = ya
        .iter()
        .zip(&dp)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_dp < 0.01 * scale,
        "RK4 vs Dormand-Prince: {worst_dp} of {scale}"
    );
}

/// R = 300 m at 50 m/s with 0.16 m cant (3.3 m/s² uncompensated): no quasi-static curving
/// position exists, so the run starts from the centred static position, says so, and the
/// dynamics decide (here: the wheelset runs into flange contact and stays bounded or stops
/// with a reason) instead of the case failing.
#[test]
fn run_without_stationary_solution_starts_centred_and_says_so() {
    let sim = hsfv1();
    let track = Track::new(300.0, Turn::Right, CantRule::default()).unwrap();
    let result = sim.run(&case(track, 50.0, 0.0, 100.0), None).unwrap();
    let note = result.note.expect("a note on the start");
    assert!(note.contains("centred static position"), "{note}");
    let c = result.classification;
    assert!(c.y_max_m.is_finite() && c.y_min_m.is_finite(), "{c:?}");
}

#[test]
fn impossible_cases_are_rejected() {
    let sim = hsfv1();
    for (bad, field) in [
        (
            RunCase {
                speed_mps: -1.0,
                ..case(Track::straight(), 1.0, 0.0, 10.0)
            },
            "speed",
        ),
        (
            RunCase {
                y0_m: 0.05,
                ..case(Track::straight(), 10.0, 0.0, 10.0)
            },
            "y0",
        ),
        (
            RunCase {
                dt_s: 0.1,
                ..case(Track::straight(), 10.0, 0.0, 10.0)
            },
            "dt",
        ),
        (
            RunCase {
                distance_m: f64::NAN,
                ..case(Track::straight(), 10.0, 0.0, 10.0)
            },
            "distance",
        ),
    ] {
        let err = sim.run(&bad, None).unwrap_err().to_string();
        assert!(err.contains(field), "{err}");
    }
}
