//! The analyses as library calls (no binary): the physics numbers that the command-line
//! tests used to read back from the binary's output — the contact model's effect on a run,
//! the linear growth rates and critical speeds of the creep descriptions — and quick runs
//! of the descending-speed methods through their typed results.

use railstab::analysis::descent::{continuation, ramp, ContinuationConfig, Descent, RampConfig};
use railstab::analysis::linear::{
    critical_speed, stability_scan, stationary_jacobian, CriticalSpeedOptions,
};
use railstab::contact::{ContactModel, CreepPatch, PatchRegion};
use railstab::simulate::{Precision, RunCase, Simulation, StepSize};
use railstab::track::Track;
use railstab::vehicle::Vehicle;

/// HSFV1 on S1002/UIC60 with the vehicle's contact settings changed by `change`.
fn simulation(change: impl FnOnce(&mut Vehicle)) -> Simulation {
    let mut vehicle = Vehicle::hsfv1();
    change(&mut vehicle);
    Simulation::from_profiles(vehicle, "s1002", "uic60").unwrap()
}

/// At 10 m/s the rigid tables with one contact per wheel keep a 1 mm cycle from the centre's
/// tread jump (the wheel's two candidate points blended into one contact); with the two points
/// as two contacts, and on the elastic tables, the motion decays (a few µm in the tail).
#[test]
fn two_contacts_and_the_elastic_tables_remove_the_rigid_low_speed_cycle() {
    use railstab::contact::WheelContacts;
    let ptp = |model: ContactModel, contacts: WheelContacts| -> f64 {
        let sim = simulation(|v| {
            v.contact.contact_model = model;
            v.contact.wheel_contacts = contacts;
        });
        let case = RunCase {
            track: Track::straight(),
            speed_mps: 10.0,
            y0_m: 0.0045,
            yaw0_rad: 0.0,
            distance_m: 300.0,
            dt_s: sim.step_rule(StepSize::Auto).dt_at(10.0),
            precision: Precision::F64,
            early_stop: true,
        };
        sim.run(&case, None).unwrap().classification.ptp_m
    };
    let one = ptp(ContactModel::Rigid, WheelContacts::One);
    let two = ptp(ContactModel::Rigid, WheelContacts::Patches);
    let elastic = ptp(ContactModel::Elastic, WheelContacts::Patches);
    assert!(one > 5e-4, "rigid, one contact: p-t-p {one}");
    assert!(
        two < 0.1 * one,
        "rigid, two contacts: p-t-p {two}, one contact {one}"
    );
    assert!(elastic < 0.1 * one, "elastic p-t-p {elastic}, rigid {one}");
}

#[test]
fn growth_rate_changes_sign_between_30_and_70_mps() {
    let sim = simulation(|_| {});
    let track = Track::straight();
    let speeds: Vec<f64> = (0..5).map(|k| 30.0 + 10.0 * k as f64).collect();
    let scan = stability_scan(
        |v| stationary_jacobian(&sim, &track, v),
        &speeds,
        &CriticalSpeedOptions::default(),
    )
    .unwrap();
    let growth: Vec<f64> = scan.iter().map(|p| p.growth_rate.unwrap()).collect();
    assert!(
        growth[0] < 0.0 && growth[4] > 0.0,
        "stable at 30 m/s, unstable at 70 m/s: {growth:?}"
    );
}

#[test]
fn creep_descriptions_give_the_readme_critical_speeds() {
    // The linear critical speed on straight track: the shaped kernel on the elastic patches
    // (the default), the equivalent ellipse alone, and the shaped kernel on Kik and
    // Piotrowski's patches (README, validation table).
    let v_c = |change: &dyn Fn(&mut Vehicle)| -> f64 {
        let sim = simulation(change);
        let track = Track::straight();
        critical_speed(
            |v| stationary_jacobian(&sim, &track, v),
            44.0,
            64.0,
            1.0,
            &CriticalSpeedOptions::default(),
        )
        .unwrap()
        .expect("a critical speed in 44..64 m/s")
        .v_c_mps
    };
    let shaped = v_c(&|v| v.contact.creep_patch = CreepPatch::Shaped);
    let ellipse = v_c(&|v| v.contact.creep_patch = CreepPatch::Ellipse);
    let kik_piotrowski = v_c(&|v| v.contact.patch_region = PatchRegion::KikPiotrowski);
    assert!((shaped - 58.59).abs() < 0.05, "shaped v_c {shaped}");
    assert!((ellipse - 58.19).abs() < 0.05, "ellipse v_c {ellipse}");
    assert!(
        (kik_piotrowski - 51.15).abs() < 0.05,
        "Kik-Piotrowski v_c {kik_piotrowski}"
    );
}

#[test]
fn ramp_and_continuation_return_their_windows_and_speeds() {
    let sim = simulation(|_| {});
    let descent = |from_mps, to_mps| Descent {
        track: Track::straight(),
        from_mps,
        to_mps,
        y0_m: 0.0045,
        dt: StepSize::Auto,
    };
    let result = ramp(
        &sim,
        &RampConfig {
            descent: descent(30.0, 28.0),
            rate_per_km: 20.0,
        },
    )
    .unwrap();
    // 2 m/s at 20 (m/s)/km: 100 m in 20 m windows, the speed falling, nothing unbounded.
    assert!(result.windows.len() >= 4, "{result:?}");
    assert!(result.windows.windows(2).all(|w| w[1].v_mps < w[0].v_mps));
    assert!(result
        .windows
        .iter()
        .all(|w| w.v_mps >= 28.0 - 1e-9 && w.v_mps < 30.0));
    assert_eq!(result.stop, None);
    let config = ContinuationConfig {
        descent: descent(30.0, 20.0),
        step_mps: 10.0,
        distance_m: 40.0,
        early_stop: true,
    };
    let mut seen = Vec::new();
    let result = continuation(&sim, &config, |row| seen.push(row.v_mps)).unwrap();
    let speeds: Vec<f64> = result.rows.iter().map(|r| r.v_mps).collect();
    assert_eq!(seen, speeds);
    assert_eq!(speeds[0], 30.0);
    assert!(speeds.len() <= 2);
    let upwards = ContinuationConfig {
        descent: descent(20.0, 30.0),
        ..config
    };
    assert!(continuation(&sim, &upwards, |_| {}).is_err());
}

#[test]
fn orbit_study_checks_its_window_before_any_work() {
    use railstab::analysis::orbits::OrbitStudy;
    let same = OrbitStudy::new(Track::straight(), 50.0, 50.0);
    assert!(same.validate().unwrap_err().to_string().contains("--to"));
    let study = OrbitStudy {
        step_mps: -1.0,
        ..OrbitStudy::new(Track::straight(), 65.0, 30.0)
    };
    assert!(study.validate().unwrap_err().to_string().contains("--step"));
    let good = OrbitStudy::new(Track::straight(), 65.0, 30.0);
    assert!(good.validate().is_ok());
    assert_eq!(good.window(), (30.0, 65.0));
    assert_eq!(good.branch_options().direction, -1.0);
}

#[test]
fn map_and_threshold_run_as_library_calls() {
    use railstab::analysis::map::run_map;
    use railstab::analysis::threshold::{run_threshold, Attractor};
    use railstab::ensemble::{CaseGrid, CpuBackend};
    use railstab::track::{CantRule, Turn};
    let sim = simulation(|_| {});
    let grid = CaseGrid {
        radii: vec![750.0, f64::INFINITY],
        speeds: vec![20.0, 40.0],
        y0s: vec![0.0045],
        yaw0s: vec![0.0],
        turn: Turn::Right,
        cant: CantRule::default(),
        distance_m: 40.0,
        dt: sim.step_rule(StepSize::Auto),
    };
    let backend = CpuBackend::new(sim, 2);
    let map = run_map(&backend, &grid).unwrap();
    assert_eq!(map.critical.len(), 2);
    assert_eq!(map.critical[1].radius_m, f64::INFINITY);
    assert!(map.sweeps.iter().all(|s| s.runs.len() == 2));
    // 40 m is too short for a settled cycle: no v_n anywhere.
    assert!(map.critical.iter().all(|c| c.speeds.v_n_mps.is_none()));
    let json = serde_json::to_value(&map).unwrap();
    assert_eq!(json["critical"][0]["radius_m"], 750.0);
    let threshold_grid = CaseGrid {
        radii: vec![f64::INFINITY],
        y0s: vec![0.001, 0.003],
        ..grid.clone()
    };
    let result = run_threshold(&backend, &threshold_grid).unwrap();
    assert_eq!(result.rows.len(), 2);
    assert!(result.rows.iter().all(|r| r.threshold_y0_m.is_none()));
    assert!(result
        .rows
        .iter()
        .all(|r| !r.attractors.contains(&Attractor::Failed)));
    let descending = CaseGrid {
        y0s: vec![0.003, 0.001],
        ..threshold_grid
    };
    assert!(run_threshold(&backend, &descending).is_err());
}
