//! Periodic orbits of HSFV1 on straight track (S1002/UIC60, elastic contact): computed
//! orbits against the limit cycles that simulations settle on, the trivial Floquet
//! multiplier, and `railstab orbits` / `railstab diagram` through the real binary.

mod common;
use common::{ok, railstab};
use railstab::analysis::orbits::{
    cycle_guess, solve_orbit, NewtonOptions, VehicleFlow, ORBIT_MAX_DT_S,
};
use railstab::ensemble::CpuBackend;
use railstab::simulate::{Precision, RunCase, Simulation, StepSize};
use railstab::track::Track;
use railstab::vehicle::Vehicle;

/// At three speeds on the stable large-amplitude branch the orbit found by shooting from a
/// settled simulation is that simulation's limit cycle: p-t-p within 1 %, period within
/// 0.5 % (of 1 / the simulated frequency), stable, trivial multiplier within 1e-3 of 1.
#[test]
fn stable_orbits_are_the_simulated_limit_cycles() {
    let sim = Simulation::from_profiles(Vehicle::hsfv1(), "s1002", "uic60").unwrap();
    let mut batch = sim.clone();
    batch.batch_early_stop = false;
    let backend = CpuBackend::new(batch, 0);
    let step = sim.step_rule(StepSize::Auto);
    let flow = VehicleFlow {
        simulation: &sim,
        backend: &backend,
        track: Track::straight(),
        step,
        max_dt: ORBIT_MAX_DT_S,
    };
    for v in [62.0, 64.0, 66.0] {
        let case = RunCase {
            track: Track::straight(),
            speed_mps: v,
            y0_m: 4.5e-3,
            yaw0_rad: 0.0,
            distance_m: 3000.0,
            dt_s: step.dt_at(v),
            precision: Precision::F64,
            early_stop: true,
        };
        let run = sim.run(&case, None).unwrap();
        let c = &run.classification;
        let period = 1.0 / c.frequency_hz.expect("a cycle");
        let guess = cycle_guess(&flow, v, &run.final_state, 10.0).unwrap();
        let orbit = solve_orbit(&flow, &guess, &NewtonOptions::default()).unwrap();
        let (dp, dt) = (orbit.ptp() / c.ptp_m - 1.0, orbit.period / period - 1.0);
        eprintln!(
            "{v} m/s: orbit p-t-p {:.4} mm (sim {:.4}), period {:.5} s (sim {:.5}), \
             max |mu| {:.4}, trivial {:.1e}, {} Newton steps",
            orbit.ptp() * 1e3,
            c.ptp_m * 1e3,
            orbit.period,
            period,
            orbit.floquet.max_abs,
            orbit.floquet.trivial_error(),
            orbit.newton_iterations
        );
        assert!(dp.abs() < 0.01, "{v} m/s: p-t-p off by {:.2} %", dp * 100.0);
        assert!(
            dt.abs() < 0.005,
            "{v} m/s: period off by {:.2} %",
            dt * 100.0
        );
        assert!(orbit.floquet.stable, "{v} m/s: {:?}", orbit.floquet);
        assert!(orbit.floquet.trivial_error() < 1e-3, "{:?}", orbit.floquet);
        assert!(orbit.residual < 1e-8);
    }
}

/// A short branch through the binary: every output with its columns, progress on stderr,
/// the summary on stdout; then `diagram` draws the computed orbits.
#[test]
fn orbits_command_writes_its_files_and_diagram_draws_them() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    let out = ok(&[
        "orbits",
        "--from",
        "64",
        "--to",
        "63",
        "--step",
        "0.5",
        "--max-dt",
        "1e-4",
        "--backend",
        "cpu",
        "-o",
        out_dir,
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("Hopf end of the branch") && stdout.contains("linear v_c"));
    let csv = std::fs::read_to_string(dir.path().join("orbits.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in [
        "v_mps",
        "period_s",
        "ptp_m",
        "y_max_m",
        "y_min_m",
        "stable",
        "max_abs_multiplier",
        "newton_iterations",
        "residual",
    ] {
        assert!(header.contains(&column), "no {column} in {header:?}");
    }
    let speeds: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(speeds.len() >= 2 && speeds[0] == 64.0, "{speeds:?}");
    assert!(
        speeds.iter().all(|v| (63.0..=64.0).contains(v)),
        "{speeds:?}"
    );
    let multipliers = std::fs::read_to_string(dir.path().join("multipliers.csv")).unwrap();
    assert_eq!(multipliers.lines().count() - 1, 42 * speeds.len());
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("orbits_summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["branch_points"].as_u64(), Some(speeds.len() as u64));
    assert!(summary["fold_v_mps"].is_null() && summary["hopf_v_mps"].is_null());
    assert!(summary["end"].as_str().unwrap().contains("window"));
    let svg = std::fs::read_to_string(dir.path().join("orbits.svg")).unwrap();
    assert!(svg.contains("orbits stable"));
    // `diagram` needs a bifurcation.csv; two stationary rows will do.
    std::fs::write(
        dir.path().join("bifurcation.csv"),
        "v_mps,status,y_max_m,ptp_m\n40,stationary,0,0\n45,stationary,0,0\n",
    )
    .unwrap();
    ok(&["diagram", "--dir", out_dir]);
    let diagram = std::fs::read_to_string(dir.path().join("diagram.svg")).unwrap();
    assert!(diagram.contains("computed orbits stable"));
}

/// Errors name what is wrong before or instead of any long work.
#[test]
fn orbits_refuses_bad_windows_and_a_start_without_a_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    let same = railstab(&["orbits", "--from", "50", "--to", "50", "-o", out_dir]);
    let text = String::from_utf8_lossy(&same.stderr);
    assert!(!same.status.success() && text.contains("--to"), "{text}");
    let negative = railstab(&["orbits", "--step", "-1", "-o", out_dir]);
    let text = String::from_utf8_lossy(&negative.stderr);
    assert!(
        !negative.status.success() && text.contains("--step"),
        "{text}"
    );
    let resting = railstab(&["orbits", "--from", "35", "--backend", "cpu", "-o", out_dir]);
    let text = String::from_utf8_lossy(&resting.stderr);
    assert!(
        !resting.status.success() && text.contains("no cycle to start from"),
        "{text}"
    );
}
