//! `--series-case`: batch commands write the decimated series of chosen grid cases
//! (`series/case-N.csv`, `series/case-N.svg`) through the real binary, on the CPU and (when
//! an adapter is there, or `RAILSTAB_REQUIRE_GPU=1`) on the GPU.

mod common;
use common::{ok, railstab};
use std::path::Path;

/// `map` of R 600 m and straight track at 20 and 40 m/s over 20 m (cases 0-3) on `backend`
/// into `out`, with `extra` arguments.
fn small_map(out: &Path, backend: &str, extra: &[&str]) {
    let mut args = vec![
        "map",
        "--radii",
        "600,inf",
        "--v",
        "20,40",
        "--distance",
        "20",
        "--backend",
        backend,
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    ok(&args);
}

/// [`small_map`] with the series of cases 1 and 2 every 0.5 m.
fn map_with_series(out: &Path, backend: &str) {
    small_map(
        out,
        backend,
        &["--series-case", "1,2", "--series-spacing", "0.5"],
    );
}

/// The rows of a series CSV, checked for its header.
fn series_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "distance_m,y_lw_m,vy_lw_mps,yaw_lw_rad,y_tw_m,yaw_tw_rad,y_track_lw_m,y_track_tw_m"
    );
    lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

#[test]
fn map_writes_the_series_of_the_chosen_cases() {
    let dir = tempfile::tempdir().unwrap();
    map_with_series(dir.path(), "cpu");
    let series = dir.path().join("series");
    for case in [1, 2] {
        let rows = series_rows(&series.join(format!("case-{case}.csv")));
        // 20 m every 0.5 m (whole steps): about 41 samples from 0 m, 0.5 m apart.
        assert!((40..=41).contains(&rows.len()), "{}", rows.len());
        assert_eq!(rows[0][0], 0.0);
        assert!((rows[1][0] - 0.5).abs() < 0.01, "{}", rows[1][0]);
        assert!(rows.iter().all(|r| r.len() == 8 && r[1].abs() < 0.02));
        let svg = std::fs::read_to_string(series.join(format!("case-{case}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("y_lw [mm]"));
    }
    assert!(!series.join("case-0.csv").exists() && !series.join("case-3.csv").exists());
    // The results CSV is the same as without series.
    let plain = tempfile::tempdir().unwrap();
    small_map(plain.path(), "cpu", &[]);
    let read = |d: &Path| std::fs::read_to_string(d.join("map.csv")).unwrap();
    assert_eq!(read(dir.path()), read(plain.path()));
}

#[test]
fn series_case_beyond_the_grid_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = railstab(&[
        "bifurcation",
        "--radius",
        "inf",
        "--v",
        "20,30",
        "--distance",
        "20",
        "--backend",
        "cpu",
        "--series-case",
        "5",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--series-case") && err.contains('5'), "{err}");
}

/// On the GPU the series are written at the same distances as the CPU's (both take a
/// sample every whole number of steps), with y_lw within the parity tolerance of the f64
/// CPU run over 20 m.
#[test]
fn gpu_map_writes_the_same_sample_distances_as_the_cpu() {
    if common::no_gpu() {
        return;
    }
    let (cpu, gpu) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    map_with_series(cpu.path(), "cpu");
    map_with_series(gpu.path(), "gpu");
    for case in [1, 2] {
        let name = format!("series/case-{case}.csv");
        let (c, g) = (
            series_rows(&cpu.path().join(&name)),
            series_rows(&gpu.path().join(&name)),
        );
        assert_eq!(c.len(), g.len());
        for (a, b) in c.iter().zip(&g) {
            assert_eq!(a[0], b[0]);
            assert!(
                (a[1] - b[1]).abs() <= (0.01 * a[1].abs()).max(5e-5),
                "{a:?} {b:?}"
            );
        }
    }
}
