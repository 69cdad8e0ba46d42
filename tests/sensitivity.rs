//! `railstab sensitivity` through the real binary: one sample equals the same vehicle run
//! through `map` and the linear analysis; a one-input grid over the gauge reproduces
//! `railstab conicity` at each gauge; shards joined by `--resume` give the unsharded file;
//! a bad ensemble file is refused with its file, line, field and value; the GPU backend
//! gives the CPU's statuses on a small ensemble.

mod common;
use common::{ok, railstab};
use railstab::analysis::linear::{critical_speed, stationary_jacobian, CriticalSpeedOptions};
use railstab::simulate::Simulation;
use railstab::track::Track;
use railstab::vehicle::Vehicle;
use std::path::Path;

/// An ensemble file: `inputs` (TOML of the [[input]] tables), the method and the search.
fn ensemble(dir: &Path, inputs: &str, sampling: &str, search: &str) -> String {
    let text = format!(
        "name = \"test\"\nvehicle = \"hsfv1\"\nradius_m = inf\n\n[sampling]\n{sampling}\n\n[search]\n{search}\n\n{inputs}\n"
    );
    let path = dir.join("ensemble.toml");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// A CSV row: column -> text.
type Row = std::collections::BTreeMap<String, String>;

/// The rows of a CSV file as maps, in file order.
fn rows_plain(path: &Path) -> Vec<Row> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            header
                .iter()
                .cloned()
                .zip(r.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

/// The rows of samples.csv as maps, sorted by sample.
fn rows(path: &Path) -> Vec<Row> {
    let mut rows = rows_plain(path);
    rows.sort_by_key(|r| r["sample"].parse::<usize>().unwrap());
    rows
}

const NOMINAL_GAUGE: &str =
    "[[input]]\nname = \"gauge\"\nkey = \"track_geometry.gauge_m\"\nvalues = [1.435]";

/// HSFV1 as it is (a one-value input), with the v_n bisection over the default map's grid:
/// its v_c is bitwise the linear analysis's over 5-70 m/s in 1 m/s (`railstab linear`'s
/// default), and its v_n is `map`'s straight-track v_n over 50-62 m/s, a range around it.
#[test]
fn one_sample_equals_map_and_linear() {
    let dir = tempfile::tempdir().unwrap();
    let file = ensemble(
        dir.path(),
        NOMINAL_GAUGE,
        "method = \"grid\"\nseed = 1",
        "min_mps = 5.0\nmax_mps = 70.0\nstep_mps = 1.0\ny0_m = 0.0045\ndistance_m = 2000.0",
    );
    let out = dir.path().to_str().unwrap();
    ok(&["sensitivity", "--ensemble", &file, "-o", out]);
    let sample = &rows(&dir.path().join("samples.csv"))[0];
    let sim = Simulation::from_profiles(Vehicle::hsfv1(), "s1002", "uic60").unwrap();
    let track = Track::straight();
    let linear = critical_speed(
        |v| stationary_jacobian(&sim, &track, v),
        5.0,
        70.0,
        1.0,
        &CriticalSpeedOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert_eq!(sample["v_c_mps"].parse::<f64>().unwrap(), linear.v_c_mps);
    let map_dir = dir.path().join("map");
    ok(&[
        "map",
        "--radii",
        "inf",
        "--v",
        "50:62:1",
        "--backend",
        "cpu",
        "-o",
        map_dir.to_str().unwrap(),
    ]);
    let critical = rows_plain(&map_dir.join("critical.csv"));
    let map_v_n: f64 = critical[0]["v_n_mps"].parse().unwrap();
    assert_eq!(sample["v_n_mps"].parse::<f64>().unwrap(), map_v_n);
    assert_eq!(sample["class_at_v_n"], "periodic");
}

/// Runs the ensemble `file` into `dir`; its samples.csv rows.
fn run_into(file: &str, dir: &Path) -> Vec<Row> {
    ok(&[
        "sensitivity",
        "--ensemble",
        file,
        "-o",
        dir.to_str().unwrap(),
    ]);
    rows(&dir.join("samples.csv"))
}

/// A short search that makes the runs cheap (the conicity is what is compared).
const QUICK_SEARCH: &str =
    "min_mps = 60.0\nmax_mps = 61.0\nstep_mps = 1.0\ny0_m = 0.001\ndistance_m = 30.0";

#[test]
fn a_gauge_grid_reproduces_conicity_at_each_gauge() {
    let dir = tempfile::tempdir().unwrap();
    let gauges = [1.432, 1.435, 1.438];
    let file = ensemble(
        dir.path(),
        "[[input]]\nname = \"gauge\"\nkey = \"track_geometry.gauge_m\"\nvalues = [1.432, 1.435, 1.438]",
        "method = \"grid\"\nseed = 1",
        QUICK_SEARCH,
    );
    let samples = run_into(&file, dir.path());
    assert_eq!(samples.len(), 3);
    // From the table cache the run writes the same file; so does one without a cache.
    for extra in ["", "--no-table-cache"] {
        let again = dir.path().join(format!("again{extra}"));
        let mut args = vec![
            "sensitivity",
            "--ensemble",
            &file,
            "-o",
            again.to_str().unwrap(),
        ];
        let cache = dir.path().join("tables");
        let cache = cache.to_str().unwrap();
        if extra.is_empty() {
            args.extend(["--table-cache", cache]);
        } else {
            args.push(extra);
        }
        ok(&args);
        assert_eq!(rows(&again.join("samples.csv")), samples, "{extra}");
    }
    for (sample, gauge) in samples.iter().zip(gauges) {
        assert_eq!(sample["gauge"].parse::<f64>().unwrap(), gauge);
        for (column, amplitude) in [
            ("conicity_1mm", "0.001"),
            ("conicity_2mm", "0.002"),
            ("conicity_3mm", "0.003"),
        ] {
            let out = ok(&[
                "conicity",
                "--gauge",
                &gauge.to_string(),
                "--amplitude",
                amplitude,
            ]);
            let text = String::from_utf8_lossy(&out.stdout);
            let printed: f64 = text
                .lines()
                .last()
                .and_then(|l| l.split(',').nth(1))
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or_else(|| panic!("conicity printed {text}"));
            let ours: f64 = sample[column].parse().unwrap();
            // `conicity` prints 4 decimals.
            assert!(
                (ours - printed).abs() <= 5e-5,
                "gauge {gauge} {column}: {ours} vs {printed}"
            );
        }
    }
}

/// Words and profiles as inputs: the contact model by choice, the wheel smoothing length and
/// the wheel profile (a built-in name, or a file with another profile's points); each sample
/// runs with its own values: eight samples, eight distinct geometries in the table cache.
#[test]
fn choices_profiles_and_smoothing_are_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let wheel = dir.path().join("szd.csv");
    let profile = railstab::profile::russian::szd();
    let text: String = std::iter::once("y_mm,z_mm\n".to_string())
        .chain(
            profile
                .y
                .iter()
                .zip(&profile.z)
                .map(|(y, z)| format!("{},{}\n", y * 1e3, z * 1e3)),
        )
        .collect();
    std::fs::write(&wheel, text).unwrap();
    let path = wheel.display().to_string();
    let file = ensemble(
        dir.path(),
        &format!(
            "[[input]]\nname = \"contact\"\nkey = \"contact.contact_model\"\nchoices = [\"elastic\", \"rigid\"]\n\n\
             [[input]]\nname = \"smoothing\"\nkey = \"smoothing.wheel_length_m\"\nvalues = [0.0, 0.002]\n\n\
             [[input]]\nname = \"wheel\"\nkey = \"wheel\"\nchoices = [\"s1002\", \"{path}\"]"
        ),
        "method = \"grid\"\nseed = 1",
        QUICK_SEARCH,
    );
    let samples = run_into(&file, dir.path());
    assert_eq!(samples.len(), 8);
    assert!(samples.iter().all(|s| s["ok"] == "true"), "{samples:?}");
    let tables = std::fs::read_dir(dir.path().join("tables"))
        .unwrap()
        .count();
    assert_eq!(tables, 8, "one cached table per geometry");
    let conicity = |smoothing: &str, wheel: &str| -> f64 {
        let sample = samples
            .iter()
            .find(|s| {
                s["contact"] == "elastic" && s["smoothing"] == smoothing && s["wheel"] == wheel
            })
            .unwrap();
        sample["conicity_3mm"].parse().unwrap()
    };
    assert_ne!(conicity("0", "s1002"), conicity("0.002", "s1002"));
    assert!((conicity("0", "s1002") - conicity("0", &path)).abs() > 1e-3);
    // The file holds the built-in SZD's points: its conicity is `conicity --wheel szd`'s.
    let out = ok(&["conicity", "--wheel", "szd", "--amplitude", "0.003"]);
    let text = String::from_utf8_lossy(&out.stdout);
    let printed: f64 = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(
        (conicity("0", &path) - printed).abs() <= 5e-4,
        "{} vs {printed}",
        conicity("0", &path)
    );
}

#[test]
fn shards_joined_by_resume_give_the_unsharded_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = ensemble(
        dir.path(),
        "[[input]]\nname = \"friction\"\nkey = \"contact.friction_coefficient\"\nuniform = [0.2, 0.5]\n\n[[input]]\nname = \"spacing\"\nkey = \"element[*].at_m[1]\"\nuniform = [0.9, 1.1]",
        "method = \"lhs\"\nsamples = 2\nseed = 7\nbootstrap = 50",
        QUICK_SEARCH,
    );
    let whole = dir.path().join("whole");
    let sharded = dir.path().join("sharded");
    ok(&[
        "sensitivity",
        "--ensemble",
        &file,
        "-o",
        whole.to_str().unwrap(),
    ]);
    for shard in ["1/3", "2/3", "3/3"] {
        ok(&[
            "sensitivity",
            "--ensemble",
            &file,
            "--shard",
            shard,
            "-o",
            sharded.to_str().unwrap(),
        ]);
    }
    // Mark a row of a shard: the join must keep the rows it finds, not run them again.
    let shard_file = sharded.join("samples.shard-2-of-3.csv");
    let marked = std::fs::read_to_string(&shard_file).unwrap();
    let mut lines: Vec<String> = marked.lines().map(String::from).collect();
    lines[1].push_str("kept");
    std::fs::write(&shard_file, lines.join("\n") + "\n").unwrap();
    let joined = ok(&[
        "sensitivity",
        "--ensemble",
        &file,
        "--resume",
        "-o",
        sharded.to_str().unwrap(),
    ]);
    let a = rows(&whole.join("samples.csv"));
    let b = rows(&sharded.join("samples.csv"));
    assert_eq!(a.len(), 8);
    assert_eq!(b.iter().filter(|r| r["note"].ends_with("kept")).count(), 1);
    let without_note = |rows: &[Row]| -> Vec<_> {
        rows.iter()
            .map(|r| {
                let mut r = r.clone();
                r.remove("note");
                r
            })
            .collect()
    };
    assert_eq!(without_note(&a), without_note(&b));
    assert_eq!(
        std::fs::read_to_string(whole.join("summary.json")).unwrap(),
        std::fs::read_to_string(sharded.join("summary.json")).unwrap()
    );
    assert!(String::from_utf8_lossy(&joined.stdout).contains("v_n_mps"));
    // Another seed does not resume this file.
    let out = railstab(&[
        "sensitivity",
        "--ensemble",
        &file,
        "--seed",
        "8",
        "--resume",
        "-o",
        whole.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("another ensemble"));
    // Nor does another search (the same design).
    let longer = ensemble(
        dir.path(),
        "[[input]]\nname = \"friction\"\nkey = \"contact.friction_coefficient\"\nuniform = [0.2, 0.5]\n\n[[input]]\nname = \"spacing\"\nkey = \"element[*].at_m[1]\"\nuniform = [0.9, 1.1]",
        "method = \"lhs\"\nsamples = 2\nseed = 7\nbootstrap = 50",
        &QUICK_SEARCH.replace("30.0", "31.0"),
    );
    let out = railstab(&[
        "sensitivity",
        "--ensemble",
        &longer,
        "--resume",
        "-o",
        whole.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("another ensemble"));
}

#[test]
fn bad_ensemble_files_are_refused_with_file_line_field_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let search = QUICK_SEARCH;
    for (inputs, sampling, needle) in [
        (
            "[[input]]\nname = \"g\"\nkey = \"track_geometry.gauge_m\"\nuniform = [1.44, 1.43]",
            "method = \"sobol\"\nseed = 1",
            "input[g].distribution",
        ),
        (
            "[[input]]\nname = \"g\"\nkey = \"track_geometry.gauge_m\"",
            "method = \"sobol\"\nseed = 1",
            "give exactly one of",
        ),
        (
            "[[input]]\nname = \"g\"\nkey = \"element[rear].at_m[1]\"\nuniform = [0.9, 1.1]",
            "method = \"sobol\"\nseed = 1",
            "no element named `rear`",
        ),
        (
            "[[input]]\nname = \"g\"\nkey = \"wheelset.mass_kg\"\nuniform = [-10.0, -5.0]",
            "method = \"sobol\"\nseed = 1",
            "wheelset.mass_kg",
        ),
        (
            "[[input]]\nname = \"g\"\nkey = \"wheel\"\nuniform = [1.0, 2.0]",
            "method = \"sobol\"\nseed = 1",
            "a profile input takes choices",
        ),
        (
            "[[input]]\nname = \"g\"\nkey = \"track_geometry.gauge_m\"\nuniform = [1.43, 1.44]",
            "method = \"sobol\"\nsamples = 1\nseed = 1",
            "sampling.samples",
        ),
        (
            "[[input]]\nname = \"g\"\nkey = \"track_geometry.gauge_m\"\nuniform = [1.43, 1.44]",
            "method = \"sobel\"\nseed = 1",
            "sobel",
        ),
    ] {
        let file = ensemble(dir.path(), inputs, sampling, search);
        let out_dir = dir.path().join("out");
        let out = railstab(&[
            "sensitivity",
            "--ensemble",
            &file,
            "-o",
            out_dir.to_str().unwrap(),
        ]);
        assert!(!out.status.success(), "{inputs}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{inputs}: {err}");
        // Errors of the file name it and the line of the input; those a sample's vehicle
        // finds name the vehicle file.
        let at_input = err.contains("ensemble.toml:16:");
        let at_sampling = err.contains("ensemble.toml:5:") || err.contains("ensemble.toml:6:");
        assert!(
            at_input || at_sampling || err.contains("hsfv1.toml"),
            "{err}"
        );
        assert!(
            !out_dir.join("samples.csv").exists(),
            "{inputs}: wrote samples.csv"
        );
    }
}

/// A v_c and v_n above the search are flagged and count at its top speed; below it, at its
/// bottom speed (HSFV1 as it is: v_c 58.6 m/s, v_n 59 m/s).
#[test]
fn critical_speeds_outside_the_search_are_flagged() {
    let dir = tempfile::tempdir().unwrap();
    for (search, above) in [
        ("min_mps = 40.0\nmax_mps = 45.0\nstep_mps = 5.0", true),
        ("min_mps = 65.0\nmax_mps = 70.0\nstep_mps = 5.0", false),
    ] {
        let file = ensemble(
            dir.path(),
            NOMINAL_GAUGE,
            "method = \"grid\"\nseed = 1",
            &format!("{search}\ny0_m = 0.0045\ndistance_m = 600.0"),
        );
        let out_dir = dir.path().join(if above { "above" } else { "below" });
        let out = ok(&[
            "sensitivity",
            "--ensemble",
            &file,
            "-o",
            out_dir.to_str().unwrap(),
        ]);
        let sample = &rows(&out_dir.join("samples.csv"))[0];
        let flag = |k: &str| sample[k] == "true";
        assert_eq!(flag("v_c_above_range"), above, "{sample:?}");
        assert_eq!(flag("v_n_above_range"), above, "{sample:?}");
        assert_eq!(flag("v_c_below_range"), !above, "{sample:?}");
        assert_eq!(flag("v_n_below_range"), !above, "{sample:?}");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
                .unwrap();
        let v_n = summary["bands"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["output"] == "v_n_mps")
            .unwrap();
        let end = if above { 45.0 } else { 65.0 };
        assert_eq!(v_n["median"].as_f64(), Some(end), "{v_n}");
        assert_eq!(v_n[if above { "above_range" } else { "below_range" }], 1);
        assert!(String::from_utf8_lossy(&out.stdout).contains("v_n_mps"));
    }
}

/// The GPU backend's statuses equal the CPU's on a small ensemble (lavapipe in CI).
#[test]
fn gpu_backend_gives_the_cpu_statuses_on_a_small_ensemble() {
    if common::no_gpu() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = ensemble(
        dir.path(),
        "[[input]]\nname = \"friction\"\nkey = \"contact.friction_coefficient\"\nvalues = [0.2, 0.4]",
        "method = \"grid\"\nseed = 1",
        "min_mps = 40.0\nmax_mps = 70.0\nstep_mps = 10.0\ny0_m = 0.0045\ndistance_m = 100.0",
    );
    let (cpu, gpu) = (dir.path().join("cpu"), dir.path().join("gpu"));
    ok(&[
        "sensitivity",
        "--ensemble",
        &file,
        "--backend",
        "cpu",
        "-o",
        cpu.to_str().unwrap(),
    ]);
    ok(&[
        "sensitivity",
        "--ensemble",
        &file,
        "--backend",
        "gpu",
        "-o",
        gpu.to_str().unwrap(),
    ]);
    let (a, b) = (
        rows(&cpu.join("samples.csv")),
        rows(&gpu.join("samples.csv")),
    );
    assert_eq!(a.len(), 2);
    for (a, b) in a.iter().zip(&b) {
        for column in [
            "v_n_mps",
            "class_at_v_n",
            "runs",
            "v_n_above_range",
            "v_s_mps",
        ] {
            assert_eq!(a[column], b[column], "{column}");
        }
    }
}
