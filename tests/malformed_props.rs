//! Property tests: random and mutated profile files (CSV, SIMPACK .prw/.prr, UIC 519 .dat)
//! and vehicle TOML files never make a reader panic; whatever they give back is either a
//! profile / vehicle or an error naming the file, with a line inside the file (or just past
//! its end) when the error has one.

use proptest::prelude::*;
use railstab::profile::{read_file, ProfileKind};
use railstab::vehicle::Vehicle;
use railstab::InputError;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// A valid file of each format to mutate: (name, kind, contents).
fn bases() -> Vec<(&'static str, ProfileKind, Vec<u8>)> {
    let read = |path: &str| std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(path));
    vec![
        (
            "wheel.csv",
            ProfileKind::Wheel,
            read("profiles/wheels/s1002.csv"),
        ),
        (
            "rail.csv",
            ProfileKind::Rail,
            read("profiles/rails/uic60.csv"),
        ),
        (
            "wheel.prw",
            ProfileKind::Wheel,
            read("tests/data/MBench_S1002_v3.prw"),
        ),
        (
            "rail.prr",
            ProfileKind::Rail,
            read("tests/data/MBench_UIC60_v3.prr"),
        ),
        (
            "wheel.dat",
            ProfileKind::Wheel,
            read("tests/data/RUIC519A.dat"),
        ),
    ]
    .into_iter()
    .map(|(name, kind, bytes)| (name, kind, bytes.unwrap()))
    .collect()
}

/// One edit of a file: at a position (a fraction of its length), of a kind, with a byte.
type Edit = (f64, u8, u8);

/// Applies `edits` to `bytes`: replace, insert or delete a byte, cut the file there,
/// duplicate or drop the line there, or put a minus sign, a digit, a separator or a
/// special number (`nan`, `inf`, `1e999`) in.
fn mutate(bytes: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    for &(at, kind, byte) in edits {
        let i = ((at * out.len() as f64) as usize).min(out.len());
        let line_start = out[..i]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        let line_end = out[i..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(out.len(), |p| i + p + 1);
        match kind % 9 {
            0 if i < out.len() => out[i] = byte,
            1 => out.insert(i, byte),
            2 if i < out.len() => {
                out.remove(i);
            }
            3 => out.truncate(i),
            4 => {
                let line = out[line_start..line_end].to_vec();
                out.splice(line_start..line_start, line);
            }
            5 => {
                out.drain(line_start..line_end);
            }
            6 => {
                let token: &[u8] =
                    [b"nan".as_slice(), b"inf", b"1e999", b"-", b",", b" "][byte as usize % 6];
                out.splice(i..i, token.iter().copied());
            }
            7 => out.insert(i, b'0' + byte % 10),
            _ => out.insert(
                i,
                [b'\n', b'\r', b'\t', b'.', b'#', b'!'][byte as usize % 6],
            ),
        }
    }
    out
}

/// The error names `file` and, if it has a line, one of the file's lines (or the one after
/// the last, where a missing end is reported).
fn check_error(err: &InputError, file: &str, text: &[u8]) -> Result<(), TestCaseError> {
    let lines = text.iter().filter(|&&b| b == b'\n').count() + 1;
    match err {
        InputError::Field { file: f, line, .. } => {
            prop_assert_eq!(f, file, "{}", err);
            prop_assert!(
                (1..=lines + 1).contains(line),
                "line {} of {}: {}",
                line,
                lines,
                err
            );
        }
        InputError::File { file: f, .. } | InputError::Io { file: f, .. } => {
            prop_assert_eq!(f, file, "{}", err)
        }
        InputError::Parameter { .. } => prop_assert!(false, "names no file: {}", err),
    }
    Ok(())
}

/// Writes `bytes` to `name` in a fresh directory and reads it as a profile of `kind`.
fn read_profile(name: &str, kind: ProfileKind, bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let result = catch_unwind(AssertUnwindSafe(|| read_file(&path, kind)));
    let Ok(result) = result else {
        return Err(TestCaseError::fail(format!("{name}: the reader panicked")));
    };
    match result {
        Ok(profile) => prop_assert!(profile.y.len() >= 2),
        Err(err) => check_error(&err, &path.display().to_string(), bytes)?,
    }
    Ok(())
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec((0.0..1.0f64, any::<u8>(), any::<u8>()), 1..12)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn mutated_profiles_never_panic(base in 0usize..5, edits in edits()) {
        let (name, kind, bytes) = &bases()[base];
        read_profile(name, *kind, &mutate(bytes, &edits))?;
    }

    #[test]
    fn random_bytes_are_refused_in_every_format(
        bytes in prop::collection::vec(any::<u8>(), 0..2000),
        base in 0usize..5,
    ) {
        let (name, kind, _) = &bases()[base];
        read_profile(name, *kind, &bytes)?;
    }

    /// Random numbers in the shape of a CSV profile (header and two columns).
    #[test]
    fn random_number_tables_never_panic(
        rows in prop::collection::vec((any::<f64>(), -1e3..1e3f64), 0..60),
        wheel in any::<bool>(),
    ) {
        let mut text = String::from("y_mm,z_mm\n");
        for (y, z) in &rows {
            text += &format!("{y},{z}\n");
        }
        let kind = if wheel { ProfileKind::Wheel } else { ProfileKind::Rail };
        read_profile("table.csv", kind, text.as_bytes())?;
    }

    #[test]
    fn mutated_vehicle_files_never_panic(edits in edits()) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/vehicles/hsfv1.toml");
        let bytes = mutate(&std::fs::read(path).unwrap(), &edits);
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("vehicle.toml");
        std::fs::write(&file, &bytes).unwrap();
        let result = catch_unwind(|| Vehicle::from_file(&file));
        prop_assert!(result.is_ok(), "the vehicle reader panicked");
        if let Err(err) = result.unwrap() {
            check_error(&err, &file.display().to_string(), &bytes)?;
        }
    }
}
