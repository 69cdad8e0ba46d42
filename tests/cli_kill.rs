//! Crash safety of a long sweep, proven on the real binary: `railstab map` killed with
//! SIGKILL part way through and run again with `--resume` writes the same map.csv and
//! critical.csv, byte for byte, as an uninterrupted run; killed once every row is in the
//! file (while it rewrites the file in grid order, or just after), it has lost no row and
//! the resumed run again gives the same bytes.
#![cfg(unix)]

mod common;
use common::ok;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// 18 cases of a few hundred milliseconds each on one thread.
const GRID: [&str; 10] = [
    "map",
    "--radii",
    "600,inf",
    "--v",
    "20:60:5",
    "--distance",
    "300",
    "--backend",
    "cpu",
    "--threads",
];
const CASES: usize = 18;

fn args<'a>(out: &'a Path, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = GRID.to_vec();
    args.push("1");
    args.extend(["-o", out.to_str().unwrap()]);
    args.extend(extra);
    args
}

/// Data rows in `dir/map.csv` (a cut last line not counted).
fn rows(dir: &Path) -> usize {
    let text = std::fs::read(dir.join("map.csv")).unwrap_or_default();
    text.iter()
        .filter(|&&b| b == b'\n')
        .count()
        .saturating_sub(1)
}

/// Starts the map into `dir`, kills it with SIGKILL once `rows_before_kill` rows are in the
/// file; whether it had already finished by then.
fn kill_after(dir: &Path, rows_before_kill: usize) -> bool {
    let mut child = Command::new(env!("CARGO_BIN_EXE_railstab"))
        .args(args(dir, &[]))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while rows(dir) < rows_before_kill {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the map ended ({status}) before {rows_before_kill} rows");
        }
        assert!(start.elapsed() < Duration::from_secs(300), "no progress");
        std::thread::sleep(Duration::from_millis(2));
    }
    let finished = child.try_wait().unwrap().is_some();
    child.kill().unwrap();
    child.wait().unwrap();
    finished
}

fn file(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn killed_map_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (full, cut, late) = (
        dir.path().join("full"),
        dir.path().join("cut"),
        dir.path().join("late"),
    );
    ok(&args(&full, &[]));
    assert_eq!(rows(&full), CASES);
    // Killed part way through: some rows (perhaps half a line more) in completion order.
    assert!(!kill_after(&cut, 5));
    let kept = rows(&cut);
    assert!((5..CASES).contains(&kept), "{kept} rows at the kill");
    ok(&args(&cut, &["--resume"]));
    // Killed once every row has been written: during the rewrite or after it.
    kill_after(&late, CASES);
    assert_eq!(rows(&late), CASES, "rows lost by a kill during the rewrite");
    ok(&args(&late, &["--resume"]));
    for name in ["map.csv", "critical.csv"] {
        assert_eq!(file(&cut, name), file(&full, name), "{name} after a kill");
        assert_eq!(
            file(&late, name),
            file(&full, name),
            "{name} after a late kill"
        );
    }
}
