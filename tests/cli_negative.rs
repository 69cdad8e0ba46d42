//! Negative numbers on the command line, through the real binary: every command takes
//! `--y0 -0.0045` (and `-6.25e-4`, which clap's own number check refuses) as a value, and a
//! negative value out of range gets our range message (exit 1) instead of clap's
//! "unexpected argument '-0'" (exit 2).

mod common;
use common::{ok, railstab};
use std::path::Path;

/// Runs `args`, expects our own error (exit status 1) whose message contains every `part`.
fn refused(args: &[&str], parts: &[&str]) {
    let out = railstab(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "railstab {args:?}: {err}");
    assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    for part in parts {
        assert!(err.contains(part), "{args:?}: `{part}` missing in {err}");
    }
}

/// Runs `args`, expects a usage error (exit status 2) whose message contains every `part`:
/// a value parser's own message inside clap's frame, which names the option.
fn parser_refused(args: &[&str], parts: &[&str]) {
    let out = railstab(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "railstab {args:?}: {err}");
    for part in parts {
        assert!(err.contains(part), "{args:?}: `{part}` missing in {err}");
    }
}

/// Runs batch command `args` for 5 m per case on the CPU into `dir`; the file `file` it wrote.
fn quick_batch(args: &[&str], dir: &Path, file: &str) -> String {
    let mut all = args.to_vec();
    all.extend([
        "--distance",
        "5",
        "--backend",
        "cpu",
        "-o",
        dir.to_str().unwrap(),
    ]);
    ok(&all);
    std::fs::read_to_string(dir.join(file)).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&ok(args).stdout).unwrap()
}

#[test]
fn simulate_takes_negative_disturbances_and_refuses_a_negative_radius() {
    let run = |y0: &str, yaw0: &str| {
        json(&[
            "simulate",
            "--v",
            "40",
            "--y0",
            y0,
            "--yaw0",
            yaw0,
            "--distance",
            "20",
            "--json",
        ])
    };
    let (plus, minus) = (run("0.0045", "0.002"), run("-0.0045", "-0.002"));
    // Straight track is symmetric: the mirrored disturbance gives the mirrored run.
    let (max, min) = (plus["y_max_m"].as_f64(), minus["y_min_m"].as_f64());
    let (max, min) = (max.unwrap(), min.unwrap());
    assert!(max > 1e-4 && (max + min).abs() < 1e-9, "{plus} / {minus}");
    refused(
        &["simulate", "--v", "40", "--radius", "-600"],
        &["radius_m = -600", "must be > 0"],
    );
    refused(&["simulate", "--v", "-40"], &["speed = -40"]);
    refused(
        &["simulate", "--v", "40", "--distance", "-2e-3"],
        &["-0.002"],
    );
    parser_refused(
        &["simulate", "--v", "40", "--dt", "-1e-4"],
        &["--dt", "expected a step in"],
    );
}

#[test]
fn creep_takes_a_negative_exponent() {
    let fy = |eta: &str| {
        let args = [
            "creep",
            "--a",
            "0.006",
            "--b",
            "0.004",
            "--normal-force",
            "80000",
            "--eta",
            eta,
            "--mu",
            "0.3",
            "--json",
        ];
        json(&args)["fy_n"].as_f64().unwrap()
    };
    let (minus, plus) = (fy("-6.25e-4"), fy("6.25e-4"));
    assert!(plus.abs() > 1.0 && minus == -plus, "{minus} vs {plus}");
    refused(
        &[
            "creep",
            "--a",
            "-6e-3",
            "--b",
            "0.004",
            "--normal-force",
            "80000",
            "--mu",
            "0.3",
        ],
        &["--a = -0.006", "positive"],
    );
}

#[test]
fn tables_and_conicity_give_range_messages() {
    refused(&["tables", "--yaw-max", "-0.01"], &["--yaw-max = -0.01"]);
    refused(&["tables", "--y-step", "-1e-4"], &["y step = -0.0001"]);
    refused(&["tables", "--gauge", "-1.435"], &["gauge = -1.435"]);
    parser_refused(
        &["tables", "--yaw-count", "-3"],
        &["--yaw-count", "`-3` is not a whole number >= 0"],
    );
    refused(
        &["conicity", "--amplitude", "-0.003"],
        &["--amplitude = -0.003"],
    );
}

#[test]
fn map_and_bifurcation_take_a_negative_y0_and_refuse_negative_radii_and_speeds() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let map = ["map", "--radii", "inf", "--v", "30", "--y0", "-0.0045"];
    let csv = quick_batch(&map, dir.path(), "map.csv");
    assert!(csv.contains(",-0.0045"), "{csv}");
    refused(
        &["map", "--radii", "600,-600", "-o", out],
        &["radius_m = -600"],
    );
    refused(&["map", "--v", "-30:10:5", "-o", out], &["v_mps = -30"]);
    parser_refused(
        &["map", "--threads", "-1", "-o", out],
        &["--threads", "`-1` is not a whole number >= 0"],
    );
    refused(
        &["bifurcation", "--radius", "-600", "-o", out],
        &["radius_m = -600"],
    );
}

#[test]
fn threshold_takes_a_range_of_negative_y0() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let threshold = ["threshold", "--v", "40", "--y0", "-0.001:0.001:0.001"];
    let runs = quick_batch(&threshold, dir.path(), "threshold_runs.csv");
    assert!(runs.contains(",-0.001"), "{runs}");
    refused(
        &["threshold", "--distance", "-5", "-o", out],
        &["distance_m = -5"],
    );
}

#[test]
fn linear_ramp_and_continuation_give_range_messages() {
    refused(
        &["linear", "--v", "30:40:5", "--v-n", "-43"],
        &["--v-n = -43"],
    );
    refused(&["ramp", "--rate", "-1"], &["ramp = 70 -> 20", "-0.001"]);
    refused(&["ramp", "--from", "-70"], &["speed = -70"]);
    refused(&["continuation", "--step", "-1"], &["--step = -1"]);
    refused(
        &["continuation", "--distance", "-1e-3"],
        &["distance_m = -0.001"],
    );
}
