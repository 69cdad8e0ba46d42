//! `railstab simulate` through the real binary.

mod common;
use common::{ok, railstab};

#[test]
fn simulate_prints_json_and_writes_series_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("run.csv"), dir.path().join("run.svg"));
    let out = ok(&[
        "simulate",
        "--v",
        "20",
        "--distance",
        "100",
        "--json",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["status", "y_max_m", "y_min_m", "ptp_m", "frequency_hz"] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert!(header.contains(&"lead_y_m") && header.contains(&"normal_lead_left_n"));
    let rows = text.lines().count() - 1;
    assert!(
        (990..=1010).contains(&rows),
        "{rows} rows for 100 m every 0.1 m"
    );
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((first[2] - 0.0045).abs() < 1e-9, "run starts at y0");
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains("Phase plane"));
}

/// A decaying run stops once settled (the series ends there); `--no-early-stop` runs it to
/// the end, with the same class.
#[test]
fn settled_run_stops_early_unless_told_not_to() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        let csv = dir.path().join(format!("run{}.csv", extra.len()));
        let mut args = vec!["simulate", "--v", "20", "--distance", "500", "--json", "-o"];
        args.push(csv.to_str().unwrap());
        args.extend(extra);
        let out = ok(&args);
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let last = std::fs::read_to_string(&csv).unwrap();
        let last_distance: f64 = last
            .lines()
            .last()
            .and_then(|l| l.split(',').next())
            .and_then(|d| d.parse().ok())
            .unwrap();
        (json, last_distance)
    };
    let (early, early_end) = run(&[]);
    let (full, full_end) = run(&["--no-early-stop"]);
    assert_eq!(early["status"], "stationary");
    assert_eq!(full["status"], "stationary");
    let settled = early["settled_m"].as_f64().expect("settled_m");
    assert!(
        settled < 450.0 && (early_end - settled).abs() < 0.2,
        "{early}"
    );
    assert!(full["settled_m"].is_null(), "{full}");
    assert!((full_end - 500.0).abs() < 0.2, "{full_end}");
}

#[test]
fn simulate_rejects_bad_input() {
    let bad = railstab(&["simulate", "--v=-5"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("speed"));
    let bad = railstab(&["simulate", "--v", "20", "--radius=-3"]);
    assert_eq!(bad.status.code(), Some(1));
    let dir = tempfile::tempdir().unwrap();
    let vehicle = dir.path().join("bad.toml");
    std::fs::write(&vehicle, "name = \"x\"\n[car_body]\nmass_kg = -1\n").unwrap();
    let bad = railstab(&[
        "simulate",
        "--v",
        "20",
        "--vehicle",
        vehicle.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("bad.toml"));
}

#[test]
fn linear_writes_its_table_and_prints_a_critical_speed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("linear.csv");
    let out = ok(&[
        "linear",
        "--v",
        "30:70:10",
        "--v-n",
        "30",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("v_c ="), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "v_mps,growth_rate_1ps,frequency_hz,damping_ratio,note"
    );
    // One row per speed; the growth rates themselves: tests/analyses.rs.
    assert_eq!(text.lines().count(), 6, "{text}");
}

/// In a 600 m curve no stationary solution is found at 47 m/s (the wheelset at the flange
/// root): the scan keeps that speed's row with the reason and no values, warns, and the
/// others are analysed.
#[test]
fn linear_keeps_speeds_without_a_stationary_solution() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("linear.csv");
    let out = ok(&[
        "linear",
        "--radius",
        "600",
        "--v",
        "46:48:1",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no linearisation at 1 of 3 speeds (47 m/s"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 3, "{text}");
    assert!(
        rows[1].starts_with("47,,,,") && rows[1].contains("did not converge"),
        "{text}"
    );
    for row in [rows[0], rows[2]] {
        assert!(!row.contains(",,") && row.ends_with(','), "{row}");
    }
}

#[test]
fn threshold_and_bifurcation_write_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    ok(&[
        "threshold",
        "--v",
        "20,50",
        "--y0",
        "0,0.002,0.004",
        "--distance",
        "60",
        "--backend",
        "cpu",
        "-o",
        out_dir,
    ]);
    let text = std::fs::read_to_string(dir.path().join("threshold.csv")).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "v_mps,threshold_y0_m,hunting_ptp_m,attractors"
    );
    assert_eq!(text.lines().count(), 3);
    assert!(std::fs::read_to_string(dir.path().join("threshold.svg"))
        .unwrap()
        .starts_with("<svg"));
    ok(&[
        "bifurcation",
        "--radius",
        "inf",
        "--v",
        "20,30",
        "--distance",
        "40",
        "--backend",
        "cpu",
        "-o",
        out_dir,
    ]);
    let rows = std::fs::read_to_string(dir.path().join("bifurcation.csv")).unwrap();
    assert_eq!(rows.lines().count(), 3);
    assert!(
        dir.path().join("bifurcation_max.svg").exists()
            && dir.path().join("bifurcation_ptp.svg").exists()
    );
}

#[test]
fn map_resumes_and_merges_shards_to_the_same_csv() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    let map = |out: &std::path::Path, extra: &[&str]| {
        let mut args = vec!["map", "--radii", "600,inf"];
        args.extend(common::TINY_SWEEP);
        args.extend(["-o", out.to_str().unwrap()]);
        args.extend_from_slice(extra);
        let out = railstab(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    map(&path("full"), &[]);
    let full = std::fs::read_to_string(path("full").join("map.csv")).unwrap();
    assert_eq!(full.lines().count(), 5);
    let critical = std::fs::read_to_string(path("full").join("critical.csv")).unwrap();
    assert!(critical.starts_with("radius_m,v_n_mps,v_s_mps,flags"));
    // An interrupted run: header, one row and half of the next.
    std::fs::create_dir_all(path("cut")).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    let cut = format!(
        "{}\n{}\n{}",
        lines[0],
        lines[1],
        &lines[2][..lines[2].len() / 2]
    );
    std::fs::write(path("cut").join("map.csv"), cut).unwrap();
    map(&path("cut"), &["--resume"]);
    assert_eq!(
        std::fs::read_to_string(path("cut").join("map.csv")).unwrap(),
        full
    );
    let critical_of = |dir: &str| std::fs::read_to_string(path(dir).join("critical.csv")).unwrap();
    assert_eq!(critical_of("cut"), critical);
    // Two shards merged.
    map(&path("sharded"), &["--shard", "1/2"]);
    map(&path("sharded"), &["--shard", "2/2"]);
    let merged = path("merged.csv");
    let shard = |k: usize| {
        path("sharded")
            .join(format!("map.shard-{k}-of-2.csv"))
            .to_str()
            .unwrap()
            .to_string()
    };
    ok(&[
        "merge",
        &shard(1),
        &shard(2),
        "-o",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), full);
    // The merged file, evaluated by a resume with nothing left to run.
    std::fs::create_dir_all(path("evaluated")).unwrap();
    std::fs::copy(&merged, path("evaluated").join("map.csv")).unwrap();
    map(&path("evaluated"), &["--resume"]);
    assert_eq!(critical_of("evaluated"), critical);
}

#[test]
fn ramp_and_continuation_report_a_critical_speed_line() {
    let dir = tempfile::tempdir().unwrap();
    let ramp = dir.path().join("ramp.csv");
    let out = ok(&[
        "ramp",
        "--from",
        "30",
        "--to",
        "28",
        "--rate",
        "20",
        "-o",
        ramp.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("ramp:"));
    assert!(std::fs::read_to_string(&ramp)
        .unwrap()
        .starts_with("distance_m,v_mps,ptp_m\n"));
    let cont = dir.path().join("cont.csv");
    let out = ok(&[
        "continuation",
        "--from",
        "30",
        "--to",
        "20",
        "--step",
        "10",
        "--distance",
        "40",
        "-o",
        cont.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("continuation:"));
    let rows = std::fs::read_to_string(&cont).unwrap();
    assert!(rows.starts_with("v_mps,status,"));
    let bad = railstab(&["ramp", "--from", "20", "--to", "30"]);
    assert_eq!(bad.status.code(), Some(1));
}

#[test]
fn simulate_contact_option_is_accepted() {
    // The option's physics (rigid vs elastic tables): tests/analyses.rs.
    let out = ok(&[
        "simulate",
        "--v",
        "10",
        "--distance",
        "20",
        "--contact",
        "rigid",
        "--json",
    ]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json["ptp_m"].as_f64().is_some(), "{json}");
    let bad = railstab(&["simulate", "--contact", "soft"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn creep_patch_options_are_checked() {
    // The critical speeds of each creep description: tests/analyses.rs.
    for (option, value) in [("--creep-patch", "round"), ("--patch-region", "square")] {
        let bad = railstab(&["linear", option, value]);
        assert_eq!(bad.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&bad.stderr).contains(value));
    }
}
