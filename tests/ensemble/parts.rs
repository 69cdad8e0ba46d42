//! Streaming output, resume, thread counts, failure isolation.

use super::fake::{small_grid, FakeSimulator, PANIC_SPEED_MPS, UNBOUNDED_ABOVE_MPS};
use super::{options, read, run_cpu, Interrupted, SequentialBackend};
use railstab::classify::RunClass;
use railstab::ensemble::{run_batch, run_in_memory, CpuBackend, Shard, Status, COLUMNS};

#[test]
fn output_is_well_formed_in_grid_order_with_units_and_empty_fields() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sub/map.csv");
    let batch = run_cpu(&grid, &out, 2, &options(Shard::all(), false));
    assert_eq!((batch.ran, batch.resumed, batch.results.len()), (72, 0, 72));
    let mut reader = csv::Reader::from_path(&out).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, COLUMNS);
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), grid.len());
    for (i, (row, case)) in rows.iter().zip(&grid).enumerate() {
        assert_eq!(row[0], i.to_string());
        assert_eq!(
            row[1],
            if case.is_straight() {
                "inf".to_string()
            } else {
                format!("{}", case.radius_m)
            }
        );
        assert_eq!(row[4].parse::<f64>().unwrap(), case.v_mps);
        assert!(row.iter().all(|f| !f.to_ascii_lowercase().contains("nan")));
        let status = &row[10];
        match status {
            "failed" => assert!(row[21].contains("fake model blew up"), "{row:?}"),
            "unbounded" => {
                assert!(case.v_mps > UNBOUNDED_ABOVE_MPS);
                assert_eq!(&row[11], "flange_climb");
                assert!(row[12].parse::<f64>().unwrap() > 0.0);
            }
            "stationary" => {
                assert_eq!((&row[13], &row[16], &row[17]), (&row[14], "0", ""));
                let settled: f64 = row[20].parse().unwrap();
                assert_eq!(settled, 200.0 + 10.0 * case.v_mps);
            }
            "periodic" => assert!(row[17].parse::<f64>().unwrap() > 0.0 && row[20].is_empty()),
            other => panic!("unexpected status {other}"),
        }
    }
    let failed: Vec<_> = batch
        .results
        .iter()
        .filter(|(_, s)| s.status == Status::Failed)
        .collect();
    assert_eq!(failed.len(), 1, "exactly the one panicking case fails");
    assert_eq!(grid[failed[0].0].v_mps, PANIC_SPEED_MPS);
    assert_eq!(batch.failed(), 1);
}

#[test]
fn rows_stream_to_the_file_as_cases_finish() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.csv");
    let check = |reported: usize| {
        let lines = read(&out).lines().count();
        assert_eq!(
            lines,
            1 + reported,
            "header + every reported row is on disk"
        );
    };
    let backend = SequentialBackend { after_each: &check };
    run_batch(&backend, &grid, &out, &options(Shard::all(), false)).unwrap();
    let reference = dir.path().join("ref.csv");
    run_cpu(&grid, &reference, 1, &options(Shard::all(), false));
    assert_eq!(
        read(&out),
        read(&reference),
        "completion order does not matter"
    );
}

#[test]
fn one_and_two_threads_give_identical_files() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("1.csv"), dir.path().join("2.csv"));
    let a = run_cpu(&grid, &one, 1, &options(Shard::all(), false));
    let b = run_cpu(&grid, &two, 2, &options(Shard::all(), false));
    assert_eq!(read(&one), read(&two));
    assert_eq!(a.results, b.results);
}

#[test]
fn interrupted_run_resumed_equals_uninterrupted_byte_for_byte() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.csv");
    let uninterrupted = run_cpu(&grid, &full, 2, &options(Shard::all(), false));

    let out = dir.path().join("map.csv");
    let killed = Interrupted {
        inner: CpuBackend::new(FakeSimulator, 2),
        after: 30,
    };
    let err = run_batch(&killed, &grid, &out, &options(Shard::all(), false)).unwrap_err();
    assert!(format!("{err:#}").contains("killed"));
    // The kill came mid-write: cut the last row in half.
    let text = read(&out);
    let last_start = text[..text.len() - 1].rfind('\n').unwrap() + 1;
    let cut = last_start + (text.len() - last_start) / 2;
    std::fs::write(&out, &text[..cut]).unwrap();
    assert_eq!(text.lines().count(), 31);

    let resumed = run_cpu(&grid, &out, 2, &options(Shard::all(), true));
    assert_eq!(read(&out), read(&full));
    assert_eq!((resumed.resumed, resumed.ran), (29, 43));
    for ((i, a), (j, b)) in resumed.results.iter().zip(&uninterrupted.results) {
        assert_eq!(i, j);
        let mut b = b.clone();
        if a.final_state.is_none() {
            b.final_state = None;
        }
        assert_eq!(
            a, &b,
            "case {i}: summary read back from the file equals the computed one"
        );
    }
}

#[test]
fn resume_of_finished_or_empty_file_and_of_a_cut_header() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.csv");
    run_cpu(&grid, &full, 1, &options(Shard::all(), false));
    let finished = run_cpu(&grid, &full, 1, &options(Shard::all(), true));
    assert_eq!((finished.resumed, finished.ran), (72, 0));
    for content in ["", "case,radius_m,tu"] {
        let out = dir.path().join("cut.csv");
        std::fs::write(&out, content).unwrap();
        let batch = run_cpu(&grid, &out, 1, &options(Shard::all(), true));
        assert_eq!(batch.ran, 72);
        assert_eq!(read(&out), read(&full));
    }
    let missing = dir.path().join("never-written.csv");
    run_cpu(&grid, &missing, 1, &options(Shard::all(), true));
    assert_eq!(read(&missing), read(&full));
}

#[test]
fn resume_refuses_the_output_of_another_grid_naming_file_and_line() {
    let mut grid_def = small_grid();
    let grid = grid_def.cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.csv");
    run_cpu(&grid, &out, 1, &options(Shard::all(), false));
    grid_def.distance_m = 2000.0;
    let longer = grid_def.cases().unwrap();
    let backend = CpuBackend::new(FakeSimulator, 1);
    let err = run_batch(&backend, &longer, &out, &options(Shard::all(), true)).unwrap_err();
    let text = format!("{err:#}");
    assert!(text.contains(&format!("{}:2:", out.display())), "{text}");
    assert!(
        text.contains("distance_m=2000") && text.contains("distance_m=1000"),
        "{text}"
    );
    let err = run_batch(
        &backend,
        &grid,
        &out,
        &options(Shard::new(2, 3).unwrap(), true),
    )
    .unwrap_err();
    assert!(format!("{err:#}").contains("not in shard 2/3"), "{err:#}");
}

#[test]
fn a_broken_middle_line_is_an_error_not_skipped() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.csv");
    run_cpu(&grid, &out, 1, &options(Shard::all(), false));
    let text = read(&out);
    let broken: Vec<&str> = text
        .lines()
        .map(|l| if l.starts_with("5,") { "5,300" } else { l })
        .collect();
    std::fs::write(&out, broken.join("\n") + "\n").unwrap();
    let backend = CpuBackend::new(FakeSimulator, 1);
    let err = run_batch(&backend, &grid, &out, &options(Shard::all(), true)).unwrap_err();
    assert!(
        format!("{err:#}").contains(&format!("{}:7: row = 2 fields", out.display())),
        "{err:#}"
    );
}

#[test]
fn the_summary_classes_survive_the_file() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map.csv");
    let batch = run_cpu(&grid, &out, 2, &options(Shard::all(), false));
    let classes: std::collections::BTreeSet<&str> = batch
        .results
        .iter()
        .map(|(_, s)| s.status.as_str())
        .collect();
    assert_eq!(
        classes.into_iter().collect::<Vec<_>>(),
        ["failed", "periodic", "stationary", "unbounded"]
    );
    let (_, first) = &batch.results[0];
    assert_eq!(first.class(), Some(RunClass::Stationary));
    assert!(
        first.final_state.is_some(),
        "freshly run cases keep their final state"
    );
}

#[test]
fn in_memory_run_gives_the_file_run_summaries_in_case_order() {
    let grid = small_grid().cases().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let batch = run_cpu(
        &grid,
        &dir.path().join("m.csv"),
        2,
        &options(Shard::all(), false),
    );
    let backend = CpuBackend::new(FakeSimulator, 2);
    let summaries = run_in_memory(&backend, &grid, None).unwrap();
    let from_file: Vec<_> = batch.results.into_iter().map(|(_, s)| s).collect();
    assert_eq!(summaries, from_file);
}

/// A backend that forgets the last case.
struct Forgetful;
impl railstab::ensemble::Backend for Forgetful {
    fn name(&self) -> String {
        "forgetful".into()
    }
    fn run_with_series(
        &self,
        cases: &[railstab::ensemble::Case],
        _: &railstab::ensemble::SeriesRequest,
        on_done: &mut railstab::ensemble::OnDone<'_>,
    ) -> anyhow::Result<()> {
        for (i, case) in cases.iter().enumerate().skip(1) {
            on_done(
                i,
                railstab::ensemble::simulate_guarded(&FakeSimulator, case),
            )?;
        }
        Ok(())
    }
}

#[test]
fn a_backend_that_skips_a_case_is_an_error() {
    let grid = small_grid().cases().unwrap();
    let err = run_in_memory(&Forgetful, &grid, None).unwrap_err();
    assert!(
        err.to_string().contains("forgetful did not report case 0"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.csv");
    let err = run_batch(&Forgetful, &grid, &out, &options(Shard::all(), false)).unwrap_err();
    assert!(
        format!("{err:#}").contains("did not report case 0"),
        "{err:#}"
    );
}

/// Counts how many cases run at the same time; with `wait_for_peers`, a case waits (bounded)
/// until that many are running.
struct Concurrency {
    active: std::sync::atomic::AtomicUsize,
    most: std::sync::atomic::AtomicUsize,
    wait_for_peers: usize,
}

impl railstab::ensemble::Simulator for Concurrency {
    fn simulate(&self, case: &railstab::ensemble::Case) -> railstab::ensemble::Summary {
        use std::sync::atomic::Ordering::SeqCst;
        let now = self.active.fetch_add(1, SeqCst) + 1;
        self.most.fetch_max(now, SeqCst);
        for _ in 0..5000 {
            if self.most.load(SeqCst) >= self.wait_for_peers {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        self.active.fetch_sub(1, SeqCst);
        railstab::ensemble::simulate_guarded(&FakeSimulator, case)
    }
}

#[test]
fn cpu_backend_runs_as_many_cases_at_once_as_it_has_threads() {
    let grid = small_grid().cases().unwrap();
    for threads in [1, 2] {
        let simulator = Concurrency {
            active: 0.into(),
            most: 0.into(),
            wait_for_peers: threads,
        };
        let backend = CpuBackend::new(simulator, threads);
        run_in_memory(&backend, &grid[..8], None).unwrap();
        let most = backend.simulator.most.into_inner();
        assert_eq!(most, threads, "{threads} threads");
    }
}
