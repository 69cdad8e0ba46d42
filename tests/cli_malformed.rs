//! Malformed input files through the real binary: every file of `tests/data/malformed/`
//! (profiles in CSV, SIMPACK and UIC 519 .dat, vehicle TOML) makes its command exit with
//! status 1 and our message naming the file (and the line, where the fault has one), and
//! writes no output file. Wheel files go to `railstab tables --wheel`, rail files to
//! `--rail`, vehicle files to `railstab simulate --vehicle`.

mod common;
use common::railstab;
use std::path::Path;

/// Each file and how its message starts after the path: `:LINE: FIELD` or `: reason`.
const EXPECTED: [(&str, &str); 38] = [
    ("rail-blank-line-values.csv", ":31: y_mm"),
    ("rail-only-comments.csv", ": no header row"),
    ("rail-simpack-empty.prr", ": no 'point.begin'"),
    ("rail-simpack-garbage.prr", ": no 'point.begin'"),
    ("rail-simpack-three-columns.prr", ":54: y"),
    ("vehicle-binary.toml", ":2: text = byte 0xc3"),
    ("vehicle-empty.toml", ":1: name"),
    ("vehicle-missing-section.toml", ":1: primary"),
    (
        "vehicle-nan.toml",
        ":40: primary.lateral_stiffness_n_per_m = NaN",
    ),
    (
        "vehicle-negative-mass.toml",
        ":17: car_body.mass_kg = -30000",
    ),
    (
        "vehicle-string-for-number.toml",
        ":33: layout.semi_wheelbase_m",
    ),
    ("vehicle-syntax-error.toml", ":17: car_body.mass_kg"),
    ("vehicle-unclosed-table.toml", ":23: TOML syntax"),
    ("vehicle-unknown-key.toml", ":17: car_body.colour"),
    ("wheel-binary.csv", ":3: text = byte 0xff"),
    ("wheel-dat-comma-decimal.dat", ":21: y = '-67,0'"),
    ("wheel-dat-empty.dat", ": no data points"),
    ("wheel-dat-nan.dat", ":11: y = nan"),
    ("wheel-dat-one-column.dat", ":101: row"),
    ("wheel-dat-text.dat", ":101: z = 'minus-three'"),
    ("wheel-dat-unsorted.dat", ":50: y"),
    ("wheel-empty.csv", ": no header row"),
    ("wheel-header-only.csv", ": no data points"),
    ("wheel-huge-values.csv", ":2: lateral extent"),
    ("wheel-inf.csv", ":21: z_mm = inf"),
    ("wheel-letters.csv", ":21: z_mm = 'abc'"),
    ("wheel-nan.csv", ":21: y_mm = NaN"),
    ("wheel-one-column.csv", ":21: row"),
    ("wheel-semicolons.csv", ":1: header"),
    ("wheel-simpack-letters.prw", ":64: z = 'x7'"),
    ("wheel-simpack-nan.prw", ":49: y = NaN"),
    ("wheel-simpack-no-points.prw", ":43: point.end"),
    ("wheel-simpack-one-point.prw", ":44: point.end"),
    ("wheel-simpack-truncated-header.prw", ": no 'point.begin'"),
    ("wheel-three-columns.csv", ":21: row"),
    ("wheel-two-points.csv", ":3: points = 2"),
    ("wheel-wrong-header.csv", ":1: header"),
    ("wheel-y-backwards.csv", ":30: y"),
];

fn malformed_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/malformed"))
}

#[test]
fn every_file_of_the_directory_is_listed() {
    let mut names: Vec<String> = std::fs::read_dir(malformed_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let listed: Vec<&str> = EXPECTED.iter().map(|(name, _)| *name).collect();
    assert_eq!(names, listed);
}

#[test]
fn every_malformed_file_is_refused_with_its_name_and_nothing_written() {
    let out_dir = tempfile::tempdir().unwrap();
    for (name, expected) in EXPECTED {
        let path = malformed_dir().join(name);
        let path = path.to_str().unwrap();
        let output = out_dir.path().join(format!("{name}.out"));
        let output = output.to_str().unwrap();
        let args: Vec<&str> = match name.split('-').next().unwrap() {
            "wheel" => vec!["tables", "--wheel", path, "-o", output],
            "rail" => vec!["tables", "--rail", path, "-o", output],
            "vehicle" => {
                let run = ["simulate", "--v", "30", "--distance", "5", "--vehicle"];
                let mut args = run.to_vec();
                args.extend([path, "-o", output]);
                args
            }
            other => panic!("{name}: unknown kind {other}"),
        };
        let result = railstab(&args);
        let err = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(1), "{name}: {err}");
        assert!(err.starts_with("error: "), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        let named = format!("{path}{expected}");
        assert!(err.contains(&named), "{name}: `{named}` not in {err}");
        assert!(!Path::new(output).exists(), "{name}: wrote {output}");
    }
}
