//! Host side of `run.wgsl` (and `rk4.wgsl`): the per-case buffers ([`GpuCase`] parameters,
//! [`GpuState`] run states, the state vectors, the frame turns ([`GpuTurn`]), [`GpuTracker`]
//! peak records), the batch pipeline, and one chunk's run:
//! upload, a bounded number of RK4 steps per dispatch, submissions of a few dispatches until
//! the longest case's plan is done or (early exit) no case of the chunk is still running,
//! then the read-back of the states and records only, and of the series buffer
//! ([`GpuSeriesSample`]) when a case of the chunk records a series.

use super::context::{GpuContext, GpuError};
use super::model::{GpuLayout, GpuTurn};
use super::peaks::{GpuSettleCriterion, GpuTracker};
use super::table::GpuTable;
use crate::model::Params;
use crate::simulate::SERIES_VALUES;
use crate::wgsl::wgsl_struct;
use bytemuck::Zeroable;

wgsl_struct! {
/// WGSL `CaseParams` (run.wgsl): the model parameters and the run's plan.
#[derive(Debug, PartialEq)]
pub struct GpuCase => CaseParams {
    pub model: Params<f32>,
    pub total_steps: u32,
    pub sample_every: u32,
    pub dt: f32,
    /// Distance per step v dt [m].
    pub ds: f32,
    /// Planned start of the classified tail [m].
    pub tail_start: f32,
    pub min_swing: f32,
    pub y_limit: f32,
    pub yaw_limit: f32,
    pub settle: GpuSettleCriterion,
    /// Steps between series samples; 0: this case records no series.
    pub series_every: u32,
    /// The case's first slot in the chunk's series buffer.
    pub series_base: u32,
    /// The case's slots (most samples it records).
    pub series_slots: u32,
    /// The case's layout and contact table (their index in the batch's [`GpuLayout`] and
    /// [`GpuTable`]).
    pub layout_index: u32,
    pub table_index: u32,
    /// Where the case's state vector starts in the chunk's state buffer, and its frame
    /// turns in the chunk's turns (the backend sets both as it lays the chunk out; they
    /// increase from case to case).
    pub state_base: u32,
    pub turn_base: u32,
}
}
const _: () = assert!(std::mem::size_of::<GpuCase>() == 34 * 4);

/// Case still running, finished its distance, stopped by a stop criterion, or stopped
/// because it settled (`CaseState::status`; WGSL constants of the same names).
pub const STATUS_RUNNING: u32 = 0;
pub const STATUS_FINISHED: u32 = 1;
pub const STATUS_STOPPED: u32 = 2;
pub const STATUS_SETTLED: u32 = 3;

wgsl_struct! {
/// WGSL `CaseState` (run.wgsl): where a case's run is (its state vector, `n_state` floats,
/// is in a buffer of its own: the layout sets its length).
#[derive(Debug, PartialEq)]
pub struct GpuState => CaseState {
    /// The next step to take (the CPU loop's `step`).
    pub step: u32,
    pub status: u32,
    /// Nadal's limit exceeded since `climbing_since` [m] (1) or not (0).
    pub climbing: u32,
    pub climbing_since: f32,
    /// Series samples recorded so far.
    pub series_len: u32,
    pub _pad1: u32,
}
}
const _: () = assert!(std::mem::size_of::<GpuState>() == 6 * 4);

impl GpuState {
    /// A run at its start.
    pub fn start() -> GpuState {
        GpuState::zeroed()
    }
}

wgsl_struct! {
/// WGSL `SeriesSample` (run.wgsl): one sample of a case's decimated series, the step it was
/// taken at and the quantities of
/// [`series_state_indices`](crate::simulate::series_state_indices), in order.
#[derive(Debug, PartialEq)]
pub struct GpuSeriesSample => SeriesSample {
    pub step: u32,
    pub values: [f32; SERIES_VALUES],
}
}
const _: () = assert!(std::mem::size_of::<GpuSeriesSample>() == 8 * 4);

wgsl_struct! {
/// WGSL `Control` (run.wgsl).
#[derive(Debug, PartialEq)]
pub struct GpuControl => Control {
    pub case_count: u32,
    pub steps_per_dispatch: u32,
    /// Invocations per row of workgroups (the grid's x extent times the workgroup size).
    pub row_stride: u32,
    pub _pad: u32,
}
}
const _: () = assert!(std::mem::size_of::<GpuControl>() == 16);

/// The compiled batch module and its `run_cases` pipeline.
#[derive(Debug)]
pub struct RunPipeline {
    pub pipeline: wgpu::ComputePipeline,
}

/// Compiles `entry` of a WGSL module (layout derived from the shader).
///
/// One compilation at a time in a process: a driver that compiles on the CPU (llvmpipe takes
/// minutes for the batch module) and keeps a disk cache of compiled shaders (Mesa's) then
/// compiles each module once, and every later backend of the process, on any device, finds
/// it in the cache instead of compiling it again side by side (the test suite opens a device
/// per test).
pub fn compute_pipeline(
    ctx: &GpuContext,
    source: &str,
    entry: &str,
) -> Result<wgpu::ComputePipeline, GpuError> {
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    ctx.capture(&format!("compiling `{entry}`"), || {
        let module = ctx
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(entry),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
        Ok(ctx
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: None,
                module: &module,
                entry_point: Some(entry),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &[("WORKGROUP_SIZE", ctx.workgroup_size() as f64)],
                    ..Default::default()
                },
                cache: None,
            }))
    })
}

/// Workgroup grid `(x, y)` for `count` invocations within the device's per-dimension
/// limit, and the row stride (invocations per grid row) the shader uses to index cases.
pub fn grid(count: u32, max_per_dimension: u32, workgroup_size: u32) -> (u32, u32, u32) {
    let groups = count.div_ceil(workgroup_size).max(1);
    let x = groups.min(max_per_dimension.max(1));
    let y = groups.div_ceil(x);
    (x, y, x * workgroup_size)
}

/// One chunk's cases as the kernel takes them: parameters and run states, their state
/// vectors one after the other (each its layout's `n_state`, from its `state_base`), their
/// frame turns (each its layout's element count, from its `turn_base`), and the series
/// slots their `series_base`/`series_slots` ranges take in all.
#[derive(Debug, Clone, Copy)]
pub struct ChunkCases<'a> {
    pub cases: &'a [GpuCase],
    pub states: &'a [GpuState],
    pub x: &'a [f32],
    pub turns: &'a [GpuTurn],
    pub series_slots: u32,
}

/// The buffers of one chunk's run.
struct ChunkBuffers {
    cases: wgpu::Buffer,
    states: wgpu::Buffer,
    x: wgpu::Buffer,
    turns: wgpu::Buffer,
    trackers: wgpu::Buffer,
    running: wgpu::Buffer,
    series: wgpu::Buffer,
    control: wgpu::Buffer,
}

/// One chunk's result: final run states, state vectors and peak records, in case order, the
/// series buffer (empty when no case records a series), and how many submissions it took
/// against the number its longest case's plan needs.
#[derive(Debug, Clone)]
pub struct ChunkResult {
    pub states: Vec<GpuState>,
    /// Each case's final state vector (its layout's `n_state` long).
    pub x: Vec<Vec<f32>>,
    pub trackers: Vec<GpuTracker>,
    pub series: Vec<GpuSeriesSample>,
    pub submissions: u64,
    pub planned_submissions: u64,
}

impl RunPipeline {
    /// Compiles `run_cases` of `source`, the batch module
    /// ([`shaders::batch_module`](super::shaders::batch_module); passed in, as the module is
    /// built from this file's structs).
    pub fn new(ctx: &GpuContext, source: &str) -> Result<RunPipeline, GpuError> {
        Ok(RunPipeline {
            pipeline: compute_pipeline(ctx, source, "run_cases")?,
        })
    }

    /// Runs one chunk of cases to the end: `steps_per_dispatch` RK4 steps per case per
    /// dispatch, `dispatches_per_submit` dispatches per submission, waiting for each
    /// submission (so no single submission runs long and errors surface per chunk). The
    /// shader counts the cases still running after a submission's last dispatch (the counter
    /// is zeroed just before it); that 4-byte count comes back with each submission, and the
    /// chunk ends early once it is zero: every case finished, stopped or settled.
    /// `series_slots` series samples (the cases' `series_base`/`series_slots` ranges) are
    /// read back at the end; with none, a one-sample buffer no case writes is bound instead
    /// and nothing more comes back.
    pub fn run_chunk(
        &self,
        ctx: &GpuContext,
        table: &GpuTable,
        layout: &GpuLayout,
        chunk: &ChunkCases<'_>,
        steps_per_dispatch: u32,
        dispatches_per_submit: u32,
    ) -> Result<ChunkResult, GpuError> {
        let cases = chunk.cases;
        let count = cases.len() as u32;
        let ends = cases.iter().skip(1).map(|c| c.state_base);
        let laid_out = cases
            .iter()
            .zip(ends.chain([chunk.x.len() as u32]))
            .all(|(c, end)| c.state_base <= end);
        if !laid_out || cases.first().is_some_and(|c| c.state_base != 0) {
            return Err(GpuError::Run {
                what: "laying out the chunk".into(),
                reason: "the cases' state_base do not increase from 0 within the state buffer"
                    .into(),
            });
        }
        let (gx, gy, row_stride) = grid(
            count,
            ctx.limits.max_compute_workgroups_per_dimension,
            ctx.workgroup_size(),
        );
        let trackers: Vec<GpuTracker> = cases
            .iter()
            .map(|c| GpuTracker::empty(c.tail_start))
            .collect();
        let copy = wgpu::BufferUsages::COPY_SRC;
        let none = wgpu::BufferUsages::empty();
        let series_slots = chunk.series_slots;
        let series = vec![GpuSeriesSample::zeroed(); series_slots.max(1) as usize];
        let turns = if chunk.turns.is_empty() {
            vec![GpuTurn::zeroed()]
        } else {
            chunk.turns.to_vec()
        };
        let buffers = ctx.capture("uploading the chunk", || {
            let buffers = ChunkBuffers {
                cases: ctx.storage("railstab cases", cases, none),
                states: ctx.storage("railstab states", chunk.states, copy),
                x: ctx.storage("railstab state vectors", chunk.x, copy),
                turns: ctx.storage("railstab frame turns", &turns, none),
                trackers: ctx.storage("railstab records", &trackers, copy),
                running: ctx.storage("railstab running", &[0u32], copy),
                series: ctx.storage("railstab series", &series, copy),
                control: ctx.uniform(
                    "railstab control",
                    &GpuControl {
                        case_count: count,
                        steps_per_dispatch: steps_per_dispatch.max(1),
                        row_stride,
                        _pad: 0,
                    },
                ),
            };
            let bind_layout = self.pipeline.get_bind_group_layout(0);
            let mut entries = vec![
                (0, &table.data),
                (1, &table.info),
                (2, &buffers.cases),
                (3, &buffers.states),
                (4, &buffers.trackers),
                (5, &buffers.control),
                (8, &buffers.running),
                (9, &buffers.series),
                (15, &buffers.turns),
                (16, &buffers.x),
            ];
            entries.extend(layout.entries());
            let entries: Vec<wgpu::BindGroupEntry> = entries
                .into_iter()
                .map(|(binding, buffer)| wgpu::BindGroupEntry {
                    binding,
                    resource: buffer.as_entire_binding(),
                })
                .collect();
            let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("railstab run"),
                layout: &bind_layout,
                entries: &entries,
            });
            Ok((buffers, bind_group))
        })?;
        let (buffers, bind_group) = buffers;
        let running_buf = &buffers.running;
        // Every case needs total_steps + 1 loop passes (the last one only samples).
        let longest = cases
            .iter()
            .map(|c| c.total_steps as u64 + 1)
            .max()
            .unwrap_or(0);
        let dispatches = longest.div_ceil(steps_per_dispatch.max(1) as u64);
        let per_submit = dispatches_per_submit.max(1) as u64;
        let staging = ctx.staging("railstab running read-back", 4);
        let (mut done, mut submissions) = (0u64, 0u64);
        while done < dispatches {
            let batch = (dispatches - done).min(per_submit);
            let running = ctx.capture("running the chunk", || {
                let mut encoder = ctx.device.create_command_encoder(&Default::default());
                self.encode_dispatches(&mut encoder, &bind_group, (gx, gy), batch - 1);
                encoder.clear_buffer(running_buf, 0, None);
                self.encode_dispatches(&mut encoder, &bind_group, (gx, gy), 1);
                encoder.copy_buffer_to_buffer(running_buf, 0, &staging, 0, 4);
                ctx.queue.submit([encoder.finish()]);
                ctx.read_mapped::<u32>("running the chunk", &staging)
            })?;
            done += batch;
            submissions += 1;
            if running.first() == Some(&0) {
                break;
            }
        }
        let x: Vec<f32> = ctx.read_back("reading the state vectors", &buffers.x)?;
        let ends = cases.iter().skip(1).map(|c| c.state_base as usize);
        let x = cases
            .iter()
            .zip(ends.chain([chunk.x.len()]))
            .map(|(c, end)| x[c.state_base as usize..end].to_vec())
            .collect();
        Ok(ChunkResult {
            states: ctx.read_back("reading the states", &buffers.states)?,
            x,
            trackers: ctx.read_back("reading the peak records", &buffers.trackers)?,
            series: if series_slots == 0 {
                Vec::new()
            } else {
                ctx.read_back("reading the series", &buffers.series)?
            },
            submissions,
            planned_submissions: dispatches.div_ceil(per_submit),
        })
    }

    /// Records `count` dispatches of the whole chunk in one compute pass.
    fn encode_dispatches(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        (gx, gy): (u32, u32),
        count: u64,
    ) {
        if count == 0 {
            return;
        }
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        for _ in 0..count {
            pass.dispatch_workgroups(gx, gy, 1);
        }
    }
}
