//! The GPU probe on a machine without a display session prints nothing but our own lines
//! (Mesa's device-selection layer made libwayland print "error: XDG_RUNTIME_DIR is invalid
//! or not set in the environment." twice before our first line).

mod common;
use std::process::Command;

/// Runs the binary as on a headless machine: no Wayland or X session, and none of the
/// variables through which a user steers Mesa's device selection.
fn headless(args: &[&str]) -> (String, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_railstab"));
    command.args(args);
    for var in [
        "XDG_RUNTIME_DIR",
        "WAYLAND_DISPLAY",
        "WAYLAND_SOCKET",
        "DISPLAY",
        "NODEVICE_SELECT",
        "MESA_VK_DEVICE_SELECT",
        "DRI_PRIME",
    ] {
        command.env_remove(var);
    }
    let out = command.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "railstab {args:?}: {stderr}");
    (String::from_utf8_lossy(&out.stdout).to_string(), stderr)
}

/// Asserts every line of `text` starts with one of `ours`.
fn only_our_lines(text: &str, ours: &[&str]) {
    for line in text.lines() {
        assert!(
            ours.iter().any(|start| line.starts_with(start)),
            "a line we did not write: {line:?} in\n{text}"
        );
    }
}

#[test]
fn map_backend_auto_prints_only_our_lines() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let args = [
        "map",
        "--backend",
        "auto",
        "--radii",
        "inf",
        "--v",
        "30",
        "--distance",
        "5",
        "-o",
        out,
    ];
    let (_, stderr) = headless(&args);
    only_our_lines(
        &stderr,
        &[
            "warning: --backend auto: ",
            "--backend auto: running on ",
            "map: 1 cases on ",
            "wrote ",
        ],
    );
    assert!(stderr.contains("map: 1 cases on "), "{stderr}");
}

#[test]
fn gpu_info_prints_only_our_lines() {
    let (stdout, stderr) = headless(&["gpu-info"]);
    assert_eq!(stderr, "");
    only_our_lines(
        &stdout,
        &[
            "[",
            "    max storage binding",
            "--backend ",
            "no GPU adapter found",
        ],
    );
}
