//! The ensemble engine: batches of independent simulations ([`Case`]s, built by a
//! [`CaseGrid`]) run by a [`Backend`] (the CPU here, the GPU in `crate::gpu`) that reports each case's
//! [`Summary`] as it finishes. [`run_batch`] streams the summaries into a results CSV
//! ([`output`]), resumes an interrupted run, runs one [`Shard`] of a grid for job arrays, and
//! [`merge`] joins shard outputs into the file an unsharded run writes.
//!
//! Chosen cases can also return a decimated series ([`series`], [`SeriesRequest`]).
//!
//! None of this knows the physics: a [`Simulator`] turns one case into its summary.

pub mod backend;
pub mod case;
pub mod fallback;
pub mod grid;
pub mod merge;
pub mod output;
pub mod progress;
pub mod range;
pub mod run;
pub mod series;
pub mod summary;

pub use backend::{
    simulate_guarded, simulate_guarded_with_series, Backend, CpuBackend, CpuMembers, MemberBackend,
    MemberCase, OnDone, Simulator,
};
pub use case::{Case, CaseKey, KEY_COLUMNS};
pub use fallback::{DeviceBackend, DeviceFailure, Fallback};
pub use grid::{shard, CaseGrid, Shard};
pub use merge::{merge, MergeReport};
pub use output::{csv_line, finalize, ResultsFile, RowText, Tail, COLUMNS};
pub use range::parse_range;
pub use run::{run_batch, run_in_memory, BatchResults, RunOptions};
pub use series::{CaseSeries, SeriesPlan, SeriesRequest, SeriesSample, SeriesSpec};
pub use summary::{Status, Summary};
