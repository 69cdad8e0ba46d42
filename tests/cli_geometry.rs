//! The `tables` and `conicity` commands through the real binary.

mod common;
use common::{ok, railstab};

#[test]
fn tables_writes_csv_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let svg = dir.path().join("t.svg");
    ok(&[
        "tables",
        "--y-max",
        "0.002",
        "--yaw-count",
        "3",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in [
        "yaw_rad",
        "y_rel_m",
        "r_left_m",
        "r_right_m",
        "delta_r_m",
        "contact_angle_left_rad",
        "contact_angle_right_rad",
        "roll_rad",
    ] {
        assert!(header.contains(&column), "missing column {column}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3 * 41);
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    // Δr = r_left - r_right, positive for a shift to the left.
    let last = rows.last().unwrap();
    assert!((last[4] - (last[2] - last[3])).abs() < 1e-9 && last[4] > 0.0);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<polyline"));
}

#[test]
fn conicity_prints_a_value_and_rejects_bad_input() {
    let value = conicity(&["--amplitude", "0.003"]);
    assert!(value > 0.05 && value < 0.5, "S1002/UIC60 conicity {value}");
    let bad = railstab(&["conicity", "--amplitude=-1"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--amplitude"));
    let bad = railstab(&["tables", "--gauge", "0.1"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("gauge"));
}

/// The table columns of one run of `tables` with `extra` options: header and rows.
fn table_rows(extra: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let mut args = vec![
        "tables",
        "--y-max",
        "0.001",
        "--yaw-count",
        "1",
        "--yaw-max",
        "0",
    ];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["-o", csv.to_str().unwrap()]);
    ok(&args);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn tables_contact_option_switches_the_elastic_columns_and_load() {
    let (rigid_header, rigid) = table_rows(&["--contact", "rigid"]);
    assert!(!rigid_header.iter().any(|c| c.starts_with("elastic")));
    let (header, elastic) = table_rows(&[]);
    let col = |name: &str| header.iter().position(|c| c == name).unwrap();
    for name in [
        "patches_left",
        "patch1_share_left",
        "semi_b_right_m",
        "approach_left_m",
    ] {
        col(name);
    }
    // The rigid columns are the same; the elastic Δr has no centre jump.
    for (r, e) in rigid.iter().zip(&elastic) {
        assert_eq!(r[..], e[..rigid[0].len()]);
    }
    let dr = col("elastic_delta_r_m");
    let largest_step = elastic
        .windows(2)
        .map(|w| (w[1][dr] - w[0][dr]).abs())
        .fold(0.0, f64::max);
    assert!(largest_step < 5e-5, "elastic Δr step {largest_step}");
    // Half the load: a smaller approach.
    let (_, light) = table_rows(&["--wheel-load", "42650"]);
    let a = col("approach_left_m");
    assert!(light[10][a] < 0.8 * elastic[10][a]);
    let bad = railstab(&["tables", "--wheel-load", "-5"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--wheel-load"));
}

/// The conicity `railstab conicity` prints last with `extra` options.
fn conicity(extra: &[&str]) -> f64 {
    let mut args = vec!["conicity"];
    args.extend_from_slice(extra);
    let text = String::from_utf8(ok(&args).stdout).unwrap();
    let last = text.lines().last().unwrap();
    last.split(',').nth(1).unwrap().parse().unwrap()
}

#[test]
fn conicity_offers_the_elastic_contact() {
    // The two contacts' conicities themselves: tests/geometry.rs.
    let elastic = conicity(&["--amplitude", "0.001", "--contact", "elastic"]);
    assert!(elastic.is_finite() && elastic > 0.0, "{elastic}");
    let bad = railstab(&["conicity", "--contact", "soft"]);
    assert_eq!(bad.status.code(), Some(2));
}

/// Numbers of one method's line of `railstab patch`'s table.
fn patch_line(stdout: &str, method: &str) -> Vec<f64> {
    let line = stdout
        .lines()
        .find(|l| l.starts_with(method))
        .unwrap_or_else(|| panic!("no {method} line in\n{stdout}"));
    line[method.len()..]
        .split("vs exact")
        .next()
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn patch_reports_both_rules_and_the_exact_solution_and_mirrors() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("p.csv"), dir.path().join("p.svg"));
    // A coarse exact grid (0.4 mm cells) keeps the debug build quick.
    let out = ok(&[
        "patch",
        "--y-rel",
        "0.003",
        "--exact",
        "--cell",
        "4e-4",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let (hc, kp, exact) = (
        patch_line(&stdout, "hertz-consistent"),
        patch_line(&stdout, "kik-piotrowski"),
        patch_line(&stdout, "exact half-space"),
    );
    // approach [um], patches, area [mm2], a, b [mm], centre [mm], normal force [N]
    for m in [&hc, &kp, &exact] {
        assert_eq!(m.len(), 7, "{m:?}");
        assert!(m[0] > 50.0 && m[0] < 200.0 && m[1] == 1.0, "{m:?}");
        assert!((m[6] / 85_307.0 - 1.0).abs() < 0.02, "{m:?}");
    }
    // The README's table: at 3 mm the Hertz-consistent approach is the exact one within 1 %,
    // both areas within 10 % (the exact grid here is coarse).
    assert!((hc[0] / exact[0] - 1.0).abs() < 0.02, "{hc:?} vs {exact:?}");
    assert!((hc[2] / exact[2] - 1.0).abs() < 0.1 && (kp[2] / exact[2] - 1.0).abs() < 0.1);
    assert_eq!(stdout.matches("vs exact").count(), 2);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for column in [
        "s_m",
        "gap_m",
        "half_length_hertz_consistent_m",
        "load_kik_piotrowski_n",
        "load_exact_half_space_n",
    ] {
        assert!(
            header.split(',').any(|c| c == column),
            "no {column}: {header}"
        );
    }
    let loads: f64 = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(5).unwrap().parse::<f64>().unwrap())
        .sum();
    assert!((loads / hc[6] - 1.0).abs() < 1e-5, "{loads} vs {}", hc[6]);
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains("contact patch"));
    // The right wheel at −y is the left one at +y.
    let mirrored = ok(&["patch", "--y-rel", "-0.003", "--side", "right"]);
    let right = patch_line(
        &String::from_utf8_lossy(&mirrored.stdout),
        "hertz-consistent",
    );
    for (a, b) in hc.iter().zip(&right) {
        assert!(
            (a - b).abs() <= 1e-3 * a.abs().max(1.0),
            "{hc:?} vs {right:?}"
        );
    }
    for (flag, value) in [("--y-rel", "0.02"), ("--cell", "0"), ("--yaw", "1")] {
        let bad = railstab(&["patch", flag, value]);
        assert_eq!(bad.status.code(), Some(1));
        assert!(String::from_utf8_lossy(&bad.stderr).contains(flag));
    }
}

#[test]
fn patch_sweeps_a_list_of_shifts() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("s.csv"), dir.path().join("s.svg"));
    ok(&[
        "patch",
        "--y-rel",
        "-0.001:0.001:0.001",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[..3], ["y_rel_m", "method", "approach_m"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // Three shifts × two rules; no exact solution, so its column stays empty.
    assert_eq!(rows.len(), 6);
    assert_eq!(
        (rows[0][1], rows[1][1]),
        ("hertz-consistent", "kik-piotrowski")
    );
    assert!(rows
        .iter()
        .all(|r| r.len() == header.len() && r[9].is_empty()));
    // The centred wheel's patch is the widest of the three.
    let area = |i: usize| rows[i][4].parse::<f64>().unwrap();
    assert!(area(2) > area(0) && area(2) > area(4), "{rows:?}");
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.contains("contact area") && plot.contains("y_rel [mm]"));
    let bad = railstab(&["patch", "--y-rel", "0:0.03:0.01"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--y-rel"));
}
