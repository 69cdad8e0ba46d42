//! Who runs a batch: the [`Simulator`] of one case, the [`Backend`] trait every batch runner
//! implements (the CPU here, the GPU in `crate::gpu`), and [`CpuBackend`], a rayon pool over
//! cases. Both traits can record the decimated series of chosen cases ([`SeriesRequest`]).
//! A [`MemberBackend`] holds several simulators (members: an ensemble's samples, each its own
//! vehicle and tables) and runs a batch whose cases each name theirs ([`MemberCase`]);
//! [`CpuMembers`] is the CPU's.

use super::case::Case;
use super::series::{SeriesRequest, SeriesSpec};
use super::summary::Summary;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// Runs one case to its summary. A diverging case returns a summary with class
/// `Unbounded`; a simulator that cannot run a case returns [`Summary::failed`]. Backends also
/// catch panics per case, so one bad case never stops a batch.
pub trait Simulator: Sync {
    fn simulate(&self, case: &Case) -> Summary;

    /// Like [`Self::simulate`], with the decimated series `series` asks for (when `Some`) in
    /// [`Summary::series`]. Simulators that record no series (test doubles) keep this
    /// default, which runs the case without one.
    fn simulate_with_series(&self, case: &Case, series: Option<&SeriesSpec>) -> Summary {
        let _ = series;
        self.simulate(case)
    }
}

/// Receives each finished case: its index in the slice given to [`Backend::run`] and its
/// summary. An error stops the batch (cases not started are not run) and is returned by `run`.
pub type OnDone<'a> = dyn FnMut(usize, Summary) -> anyhow::Result<()> + 'a;

/// Runs a batch of cases, reporting each case on the calling thread as it finishes, in any
/// order. Every case is reported exactly once unless `run` returns an error.
pub trait Backend {
    /// What runs the batch, for messages (`cpu (2 threads)`).
    fn name(&self) -> String;

    /// Runs `cases`; the cases `series` chooses (indices into `cases`) return their
    /// decimated series in [`Summary::series`].
    fn run_with_series(
        &self,
        cases: &[Case],
        series: &SeriesRequest,
        on_done: &mut OnDone<'_>,
    ) -> anyhow::Result<()>;

    /// Runs `cases` without series.
    fn run(&self, cases: &[Case], on_done: &mut OnDone<'_>) -> anyhow::Result<()> {
        self.run_with_series(cases, &SeriesRequest::none(), on_done)
    }
}

/// Runs `simulator` on one case, turning a panic into a failed summary.
pub fn simulate_guarded<S: Simulator + ?Sized>(simulator: &S, case: &Case) -> Summary {
    simulate_guarded_with_series(simulator, case, None)
}

/// [`simulate_guarded`] with the series `series` asks for.
pub fn simulate_guarded_with_series<S: Simulator + ?Sized>(
    simulator: &S,
    case: &Case,
    series: Option<&SeriesSpec>,
) -> Summary {
    match catch_unwind(AssertUnwindSafe(|| {
        simulator.simulate_with_series(case, series)
    })) {
        Ok(summary) => summary,
        Err(payload) => Summary::failed(format!("simulator panicked: {}", panic_text(&payload))),
    }
}

/// The message of a panic payload (`&str` or `String`; anything else is unnamed).
fn panic_text(payload: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        text.to_string()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "(no message)".to_string()
    }
}

/// The CPU backend: cases in parallel on a rayon pool of its own.
pub struct CpuBackend<S: Simulator> {
    pub simulator: S,
    /// Worker threads; 0 = one per logical core (or `RAYON_NUM_THREADS`).
    pub threads: usize,
}

impl<S: Simulator> CpuBackend<S> {
    pub fn new(simulator: S, threads: usize) -> CpuBackend<S> {
        CpuBackend { simulator, threads }
    }
}

/// A rayon pool of `threads` workers (0: one per logical core).
fn pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("railstab-cpu-{i}"))
        .build()
        .map_err(|e| anyhow::anyhow!("cannot start {threads} worker threads: {e}"))
}

impl<S: Simulator> Backend for CpuBackend<S> {
    fn name(&self) -> String {
        let threads = match self.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        };
        format!(
            "cpu ({threads} thread{})",
            if threads == 1 { "" } else { "s" }
        )
    }

    /// Workers send `(index, summary)` through a channel; the calling thread receives and
    /// calls `on_done`, so output writing stays single-threaded.
    fn run_with_series(
        &self,
        cases: &[Case],
        series: &SeriesRequest,
        on_done: &mut OnDone<'_>,
    ) -> anyhow::Result<()> {
        series.validate()?;
        let pool = pool(self.threads)?;
        let stop = AtomicBool::new(false);
        let (sender, receiver) = mpsc::channel::<(usize, Summary)>();
        std::thread::scope(|scope| {
            let stop = &stop;
            scope.spawn(move || {
                pool.install(|| run_parallel(&self.simulator, cases, series, stop, sender));
            });
            let mut result = Ok(());
            for (index, summary) in receiver {
                if let Err(err) = on_done(index, summary) {
                    stop.store(true, Ordering::Relaxed);
                    result = Err(err);
                    break;
                }
            }
            result
        })
    }
}

/// Simulates every case not skipped by `stop`, sending each summary as it finishes.
fn run_parallel<S: Simulator>(
    simulator: &S,
    cases: &[Case],
    series: &SeriesRequest,
    stop: &AtomicBool,
    sender: mpsc::Sender<(usize, Summary)>,
) {
    use rayon::prelude::*;
    cases
        .par_iter()
        .enumerate()
        .with_max_len(1)
        .for_each_with(sender, |sender, (index, case)| {
            if stop.load(Ordering::Relaxed) {
                return;
            }
            let spec = series.for_case(index);
            let summary = simulate_guarded_with_series(simulator, case, spec.as_ref());
            // A closed channel means the receiver stopped: nothing left to report to.
            let _ = sender.send((index, summary));
        });
}

/// A case of member `member`: the index of its simulator in a [`MemberBackend`].
#[derive(Debug, Clone, PartialEq)]
pub struct MemberCase {
    pub member: usize,
    pub case: Case,
}

/// Runs one batch of cases of several simulators (members), each case with its own; every
/// case is reported once (its index in `cases`) unless `run_members` returns an error.
pub trait MemberBackend {
    /// What runs the batch, for messages.
    fn name(&self) -> String;

    fn run_members(&self, cases: &[MemberCase], on_done: &mut OnDone<'_>) -> anyhow::Result<()>;
}

/// The CPU's [`MemberBackend`]: the cases in parallel on a rayon pool of `threads`, each on
/// its member.
pub struct CpuMembers<S: Simulator> {
    pub members: Vec<S>,
    pub threads: usize,
}

impl<S: Simulator> MemberBackend for CpuMembers<S> {
    fn name(&self) -> String {
        format!("cpu ({} members)", self.members.len())
    }

    fn run_members(&self, cases: &[MemberCase], on_done: &mut OnDone<'_>) -> anyhow::Result<()> {
        use rayon::prelude::*;
        let pool = pool(self.threads)?;
        let summaries: Vec<Summary> = pool.install(|| {
            cases
                .par_iter()
                .with_max_len(1)
                .map(|c| match self.members.get(c.member) {
                    Some(member) => simulate_guarded(member, &c.case),
                    None => Summary::failed(format!(
                        "member {} of a backend of {} simulators",
                        c.member,
                        self.members.len()
                    )),
                })
                .collect()
        });
        for (index, summary) in summaries.into_iter().enumerate() {
            on_done(index, summary)?;
        }
        Ok(())
    }
}
