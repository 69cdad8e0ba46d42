//! The GPU backend (wgpu/WGSL): the model, contact table and simplified FASTSIM as one
//! compute batch, one invocation per case.
//!
//! Each WGSL stage in `shaders/` has its host module here, of the same name: `table`
//! (contact-table lookup), `model` (Hertz + right-hand side, [`GpuParams`]), `peaks` (the
//! per-case peak record, [`GpuTracker`]), `run` (RK4 and the batch driver, [`GpuCase`],
//! [`GpuState`], the decimated series of chosen cases [`GpuSeriesSample`], [`RunPipeline`]) and `probe` (test entry points). [`shaders`] assembles the
//! stage files into modules; [`context`] opens the device ([`GpuContext`]); [`headless`] keeps
//! the probe quiet on a machine without a display session; [`backend`] is the
//! engine's [`Backend`](crate::ensemble::Backend) ([`GpuBackend`]).
//!
//! Device-side structs are `#[repr(C)]` + `bytemuck::Pod`, mirrored field for field in
//! WGSL with the padding written out on both sides and their sizes asserted at compile
//! time. All of them hold only 4-byte scalars and arrays of them, so the WGSL storage
//! layout has no implicit padding.

pub mod backend;
pub mod context;
pub mod headless;
pub mod model;
pub mod peaks;
pub mod probe;
pub mod run;
pub mod shaders;
pub mod table;

pub use backend::{GpuBackend, GpuOptions, GpuStats};
pub use context::{
    gpu_required, list_adapters, AdapterSelector, AdapterSummary, GpuContext, GpuError,
};
pub use model::GpuParams;
pub use peaks::{GpuSettle, GpuSettleCriterion, GpuTracker};
pub use run::{GpuCase, GpuSeriesSample, GpuState, RunPipeline};

#[cfg(test)]
pub(crate) mod tests;
