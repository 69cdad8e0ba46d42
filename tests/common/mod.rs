//! Helpers shared by the integration tests: running the real binary, test profiles.
#![allow(dead_code)] // each test crate uses its own subset

use railstab::profile::{Profile, ProfileKind};
use std::process::{Command, Output};

/// A sweep of two speeds, 40 m each, on the CPU: the grid options of a quick `map` or
/// `bifurcation` (radii, `-o` and the rest to be added).
pub const TINY_SWEEP: [&str; 6] = ["--v", "20,40", "--distance", "40", "--backend", "cpu"];

/// Runs the `railstab` binary with `args`.
pub fn railstab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railstab"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs the binary and asserts it succeeded, showing its stderr otherwise.
pub fn ok(args: &[&str]) -> Output {
    let out = railstab(args);
    assert!(
        out.status.success(),
        "railstab {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// True (with a skip message) when there is no GPU adapter; fails instead when
/// `RAILSTAB_REQUIRE_GPU=1`.
pub fn no_gpu() -> bool {
    if !railstab::gpu::list_adapters().is_empty() {
        return false;
    }
    assert!(
        !railstab::gpu::gpu_required(),
        "RAILSTAB_REQUIRE_GPU=1 but no GPU adapter"
    );
    eprintln!("skipping: no GPU adapter");
    true
}

/// A flange-less cone of conicity `lambda` as a wheel profile (y from -70 mm, 0.5 mm steps).
pub fn cone(lambda: f64) -> Profile {
    let y: Vec<f64> = (0..=260).map(|i| -0.070 + i as f64 * 5e-4).collect();
    let z = y.iter().map(|v| lambda * v).collect();
    Profile {
        name: "cone".into(),
        kind: ProfileKind::Wheel,
        y,
        z,
        built_in_inclination: 0.0,
    }
}
