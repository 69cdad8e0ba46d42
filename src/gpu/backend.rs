//! [`GpuBackend`]: the batch engine's [`Backend`] on the GPU. Cases are set up on the CPU
//! (track, stationary solution, initial state: [`Simulation::prepare`]), split into chunks
//! that fit the device's buffer limits, run by `run.wgsl` (one invocation per case), and
//! each case's peak record comes back and is classified on the CPU exactly as the CPU f32
//! path classifies its own record. Cases a [`SeriesRequest`] chooses get a slot range of
//! the chunk's series buffer (the others none), filled every [`SeriesPlan::every`] steps and
//! read back with the chunk. A device error fails the cases of its chunk (status
//! `failed`, the message names the chunk and the device error); other chunks go on. As a
//! [`DeviceBackend`] (what `--backend auto` runs, inside a [`crate::ensemble::Fallback`]) it
//! stops at the first device error instead, leaving the rest of the batch to the CPU.
//!
//! A backend may hold several simulations at once (its *members*: an ensemble's samples,
//! each its own vehicle values and contact tables): their layouts and tables lie on the
//! device side by side, each case names its member ([`MemberCase`]; the backend is a
//! [`MemberBackend`]), and one batch runs cases of every member together. As a
//! [`Backend`] it runs its first member's cases.

use super::context::{AdapterSelector, GpuContext, GpuError};
use super::model::{self, GpuLayout, GpuLayoutInfo, GpuTurn};
use super::peaks::GpuTracker;
use super::run::{ChunkCases, GpuCase, GpuSeriesSample, GpuState, RunPipeline};
use super::shaders;
use super::table::GpuTable;
use crate::classify::{classify_run, Tolerances, DEFAULT_MIN_SWING_M};
use crate::ensemble::{
    Backend, Case, CaseSeries, DeviceBackend, DeviceFailure, MemberBackend, MemberCase, OnDone,
    SeriesPlan, SeriesRequest, SeriesSample, SeriesSpec, Summary,
};
use crate::simulate::{series_state_indices, Precision, Simulation, StepPlan};
use std::ops::Range;
use std::sync::Mutex;

/// Tuning of the GPU batch (defaults: [`GpuOptions::default`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GpuOptions {
    pub adapter: AdapterSelector,
    /// Most cases per chunk (further bounded by the device's buffer limits).
    pub max_chunk_cases: usize,
    /// Case-steps per dispatch: each dispatch advances every case by
    /// `max(8, min(4096, work_per_dispatch / cases))` RK4 steps, which bounds the time of
    /// one dispatch (drivers kill long ones).
    pub work_per_dispatch: u64,
    /// Dispatches per queue submission (the host waits for each submission).
    pub dispatches_per_submit: u32,
    /// Test hook: chunk `n` (1-based) fails as a device error would, before it runs.
    pub inject_device_error_in_chunk: Option<usize>,
}

impl Default for GpuOptions {
    fn default() -> Self {
        GpuOptions {
            adapter: AdapterSelector::Best,
            max_chunk_cases: 16_384,
            work_per_dispatch: 1 << 20,
            dispatches_per_submit: 4,
            inject_device_error_in_chunk: None,
        }
    }
}

/// What the chunks run so far took: chunks, queue submissions, and the submissions their
/// longest cases' plans need (without the early exit once no case is running).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GpuStats {
    pub chunks: u64,
    pub submissions: u64,
    pub planned_submissions: u64,
}

/// Most RK4 steps per dispatch on a software (CPU-type) adapter. Mesa's llvmpipe (lavapipe)
/// ends every loop of an invocation once the invocation has run 65 535 loop iterations in
/// all (gallivm's loop limiter, counted over nested loops), silently. One RK4 step of HSFV1
/// runs about 1 700 without patches as contacts (4 right-hand sides, each with 4 FASTSIM calls of 8 strips x 10
/// interleaved cell steps and its loops over the layout, and 4 passes over the state), so a
/// dispatch must stay well below 36 steps there: 16 leaves room for the sample-time checks.
/// A larger layout gets fewer ([`software_steps_per_dispatch`]).
pub const SOFTWARE_MAX_STEPS_PER_DISPATCH: u32 = 16;

/// Loop iterations of a software adapter's dispatch the RK4 steps may take (the other half
/// of the limiter's 65 535 is left to the sample-time checks and the state's load and store).
const SOFTWARE_STEP_ITERATIONS: u64 = 32_768;

/// RK4 steps per dispatch on a software adapter for `layout`: at most
/// [`SOFTWARE_MAX_STEPS_PER_DISPATCH`], and no more than half the loop limiter's budget
/// ([`model::loop_iterations_per_step`]).
pub fn software_steps_per_dispatch(layout: &crate::model::Layout<f32>) -> u32 {
    let per_step = model::loop_iterations_per_step(layout).max(1);
    (SOFTWARE_STEP_ITERATIONS / per_step).clamp(1, SOFTWARE_MAX_STEPS_PER_DISPATCH as u64) as u32
}

/// Largest step count whose distance `f32(step) * ds` the shader forms exactly in step.
const MAX_STEPS: u64 = 1 << 24;

/// One case made ready for the GPU, with what its summary needs.
#[derive(Debug, Clone)]
struct Ready {
    index: usize,
    case: GpuCase,
    state: GpuState,
    /// The initial state vector (`n_state` long).
    x0: Vec<f32>,
    /// The elements' frame turns at the case's curvature.
    turns: Vec<GpuTurn>,
    cant_m: f64,
    speed_mps: f64,
    dt_s: f64,
    note: Option<String>,
    /// The series plan of a chosen case.
    series: Option<SeriesPlan>,
}

/// The GPU backend: a device, the batch pipeline compiled for the largest member layout's
/// state capacity, the members' contact tables and layouts on the device, and the
/// simulations (members) the cases are set up with.
pub struct GpuBackend {
    pub context: GpuContext,
    pipeline: RunPipeline,
    table: GpuTable,
    layout: GpuLayout,
    simulations: Vec<Simulation>,
    pub options: GpuOptions,
    stats: Mutex<GpuStats>,
}

impl GpuBackend {
    /// Opens the adapter of `options` and compiles the batch module.
    pub fn new(simulation: Simulation, options: GpuOptions) -> Result<GpuBackend, GpuError> {
        let context = GpuContext::new(&options.adapter)?;
        GpuBackend::with_context(context, simulation, options)
    }

    /// The backend on an already opened device.
    pub fn with_context(
        context: GpuContext,
        simulation: Simulation,
        options: GpuOptions,
    ) -> Result<GpuBackend, GpuError> {
        GpuBackend::with_members(context, vec![simulation], options)
    }

    /// The backend of several simulations (members; at least one) on an opened device:
    /// an error when their tables do not fit one storage binding together
    /// ([`Self::members_that_fit`]).
    pub fn with_members(
        context: GpuContext,
        simulations: Vec<Simulation>,
        options: GpuOptions,
    ) -> Result<GpuBackend, GpuError> {
        let infos: Vec<(&crate::model::Layout<f32>, GpuLayoutInfo)> = simulations
            .iter()
            .map(|sim| {
                let info = GpuLayoutInfo::new(
                    &sim.layout_f32,
                    sim.observed_state(),
                    series_state_indices(&sim.layout, sim.observed_wheelset),
                    sim.conical_law(),
                );
                (&sim.layout_f32, info)
            })
            .collect();
        let tables: Vec<_> = simulations.iter().map(|s| &s.table_f32).collect();
        let (layout, table) = context.capture("uploading the layouts and tables", || {
            Ok((
                GpuLayout::upload(&context, &infos)?,
                GpuTable::upload(&context, &tables)?,
            ))
        })?;
        let pipeline = RunPipeline::new(&context, &shaders::batch_module(layout.capacity))?;
        Ok(GpuBackend {
            context,
            pipeline,
            table,
            layout,
            simulations,
            options,
            stats: Mutex::new(GpuStats::default()),
        })
    }

    /// How many of `simulations`, from the first on, fit one backend together on `context`
    /// (their tables in one storage binding); at least one.
    pub fn members_that_fit(context: &GpuContext, simulations: &[Simulation]) -> usize {
        let limit = context.binding_limit();
        let mut bytes = 0u64;
        let fit = simulations.iter().take_while(|s| {
            bytes += super::table::data_bytes(&[&s.table_f32]);
            bytes <= limit
        });
        fit.count().max(1)
    }

    /// Totals over every chunk this backend has run.
    pub fn stats(&self) -> GpuStats {
        *self.stats.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Most cases one chunk may hold: the options' cap and the device's storage binding and
    /// buffer sizes for the largest per-case record (the peak record, the state vector or
    /// the frame turns, by the layout).
    pub fn chunk_capacity(&self) -> usize {
        let limits = &self.context.limits;
        let largest =
            |of: fn(&Simulation) -> usize| self.simulations.iter().map(of).max().unwrap_or(0);
        let record = [
            std::mem::size_of::<GpuTracker>(),
            std::mem::size_of::<GpuCase>(),
            std::mem::size_of::<f32>() * largest(|s| s.layout.n_state),
            std::mem::size_of::<GpuTurn>() * largest(|s| s.layout.elements.len()),
        ]
        .into_iter()
        .max()
        .unwrap_or(1) as u64;
        let by_binding = self.context.binding_limit() / record;
        let by_grid = limits.max_compute_workgroups_per_dimension as u64
            * limits.max_compute_workgroups_per_dimension as u64
            * self.context.workgroup_size() as u64;
        (self.options.max_chunk_cases as u64)
            .min(by_binding)
            .min(by_grid)
            .max(1) as usize
    }

    /// RK4 steps per dispatch for a chunk of `cases` cases. On a software adapter
    /// (llvmpipe/lavapipe) at most [`software_steps_per_dispatch`] of every member's layout.
    fn steps_per_dispatch(&self, cases: usize) -> u32 {
        let steps = (self.options.work_per_dispatch / cases.max(1) as u64).clamp(8, 4096) as u32;
        if self.context.adapter.info.device_type == wgpu::DeviceType::Cpu {
            let layouts = self.simulations.iter().map(|s| &s.layout_f32);
            layouts
                .map(software_steps_per_dispatch)
                .fold(steps, u32::min)
        } else {
            steps
        }
    }

    /// Most series samples one chunk may hold (the device's storage binding and buffer
    /// sizes).
    pub fn series_capacity(&self) -> u64 {
        self.context.binding_limit() / std::mem::size_of::<GpuSeriesSample>() as u64
    }

    /// The chunks of `ready`: consecutive runs of at most [`Self::chunk_capacity`] cases
    /// whose series slots fit [`Self::series_capacity`].
    fn chunks(&self, ready: &[Ready]) -> Vec<Range<usize>> {
        let (capacity, slot_capacity) = (self.chunk_capacity(), self.series_capacity());
        let mut chunks = Vec::new();
        let (mut start, mut slots) = (0, 0u64);
        for (i, r) in ready.iter().enumerate() {
            let own = r.case.series_slots as u64;
            if i > start && (i - start == capacity || slots + own > slot_capacity) {
                chunks.push(start..i);
                (start, slots) = (i, 0);
            }
            slots += own;
        }
        if start < ready.len() {
            chunks.push(start..ready.len());
        }
        chunks
    }

    /// Sets one case of member `member` up for the GPU (the CPU f32 path's model, plan and
    /// initial state).
    fn ready(
        &self,
        index: usize,
        member: usize,
        case: &Case,
        series: Option<SeriesSpec>,
    ) -> Result<Ready, String> {
        let Some(sim) = self.simulations.get(member) else {
            return Err(format!(
                "member {member} of a backend of {} simulations",
                self.simulations.len()
            ));
        };
        let member = u32::try_from(member).map_err(|e| e.to_string())?;
        let prepared = sim
            .prepare(case, Precision::F32)
            .map_err(|e| e.to_string())?;
        let model = sim.model_f32(&prepared.track);
        let plan = StepPlan::of(&prepared.run_case, &sim.table_f32, sim.observed_state());
        if plan.steps >= MAX_STEPS {
            return Err(format!(
                "{} steps exceed the GPU path's {MAX_STEPS}; use a larger dt, a shorter \
                 distance or --backend cpu",
                plan.steps
            ));
        }
        if prepared.x0.len() != sim.layout.n_state {
            return Err(format!(
                "an initial state of {} values for a layout of {} states",
                prepared.x0.len(),
                sim.layout.n_state
            ));
        }
        let run = &prepared.run_case;
        let series = series.map(|spec| SeriesPlan::of(&spec, run.speed_mps * run.dt_s, plan.steps));
        let slots = series.map_or(0, |s| s.most_samples(plan.steps));
        if slots > self.series_capacity() {
            return Err(format!(
                "a series of {slots} samples exceeds the {} one GPU buffer holds",
                self.series_capacity()
            ));
        }
        Ok(Ready {
            index,
            case: GpuCase {
                model: model.params,
                total_steps: plan.steps as u32,
                sample_every: plan.sample_every.min(u32::MAX as u64) as u32,
                dt: run.dt_s as f32,
                ds: (run.speed_mps * run.dt_s) as f32,
                tail_start: plan.tail_start_m as f32,
                min_swing: DEFAULT_MIN_SWING_M as f32,
                y_limit: plan.y_limit as f32,
                yaw_limit: plan.yaw_limit as f32,
                settle: (&plan.settle).into(),
                series_every: series.map_or(0, |s| s.every.min(u32::MAX as u64) as u32),
                series_base: 0,
                series_slots: slots as u32,
                layout_index: member,
                table_index: member,
                state_base: 0,
                turn_base: 0,
            },
            state: GpuState::start(),
            x0: prepared.x0.iter().map(|&v| v as f32).collect(),
            turns: model::turns(&sim.layout_f32, model.params.curvature),
            cant_m: prepared.track.cant_m,
            speed_mps: run.speed_mps,
            dt_s: run.dt_s,
            note: prepared.note.clone(),
            series,
        })
    }

    /// Runs chunk `number` (1-based) and reports its cases; a device error is returned as
    /// its message (naming the chunk and the device), with no case of the chunk reported.
    fn run_chunk(
        &self,
        number: usize,
        chunk: &[Ready],
        on_done: &mut OnDone<'_>,
    ) -> anyhow::Result<Result<(), String>> {
        let mut cases: Vec<GpuCase> = chunk.iter().map(|r| r.case).collect();
        let (mut series_slots, mut state_base, mut turn_base) = (0u32, 0u32, 0u32);
        for (case, r) in cases.iter_mut().zip(chunk) {
            case.series_base = series_slots;
            series_slots += case.series_slots;
            case.state_base = state_base;
            state_base += r.x0.len() as u32;
            case.turn_base = turn_base;
            turn_base += r.turns.len() as u32;
        }
        let states: Vec<GpuState> = chunk.iter().map(|r| r.state).collect();
        let x: Vec<f32> = chunk.iter().flat_map(|r| r.x0.iter().copied()).collect();
        let turns: Vec<GpuTurn> = chunk.iter().flat_map(|r| r.turns.iter().copied()).collect();
        let result = if self.options.inject_device_error_in_chunk == Some(number) {
            Err(GpuError::Run {
                what: "running the chunk".into(),
                reason: "device lost (injected by the test hook)".into(),
            })
        } else {
            let cases = ChunkCases {
                cases: &cases,
                states: &states,
                x: &x,
                turns: &turns,
                series_slots,
            };
            self.pipeline.run_chunk(
                &self.context,
                &self.table,
                &self.layout,
                &cases,
                self.steps_per_dispatch(chunk.len()),
                self.options.dispatches_per_submit,
            )
        };
        let out = match result {
            Ok(out) => out,
            Err(err) => {
                return Ok(Err(format!(
                    "GPU chunk {number} ({} cases) on {} failed: {err}",
                    chunk.len(),
                    self.context.adapter.info.name
                )))
            }
        };
        {
            let mut stats = self.stats.lock().unwrap_or_else(|e| e.into_inner());
            stats.chunks += 1;
            stats.submissions += out.submissions;
            stats.planned_submissions += out.planned_submissions;
        }
        for (k, ready) in chunk.iter().enumerate() {
            let (state, case) = (&out.states[k], &cases[k]);
            let series = ready.series.map(|plan| {
                let start = case.series_base as usize;
                let end = start + (state.series_len.min(case.series_slots) as usize);
                case_series(ready, &plan, &out.series[start..end])
            });
            let summary = Summary {
                series,
                ..summary(ready, &out.x[k], &out.trackers[k])
            };
            on_done(ready.index, summary)?;
        }
        Ok(Ok(()))
    }

    /// Sets every case up (reporting those that cannot run), then runs the chunks. A device
    /// error fails its chunk's cases and the next chunk runs, or, with `stop_at_device_error`,
    /// ends the run and is returned with the cases not reported.
    fn run_chunks(
        &self,
        cases: &[(usize, &Case)],
        series: &SeriesRequest,
        on_done: &mut OnDone<'_>,
        stop_at_device_error: bool,
    ) -> anyhow::Result<Option<DeviceFailure>> {
        use rayon::prelude::*;
        series.validate()?;
        let prepared: Vec<Result<Ready, String>> = cases
            .par_iter()
            .enumerate()
            .map(|(index, &(member, case))| self.ready(index, member, case, series.for_case(index)))
            .collect();
        let mut ready = Vec::with_capacity(cases.len());
        for (index, item) in prepared.into_iter().enumerate() {
            match item {
                Ok(r) => ready.push(r),
                Err(reason) => on_done(index, Summary::failed(reason))?,
            }
        }
        for (number, range) in self.chunks(&ready).into_iter().enumerate() {
            let chunk = &ready[range.clone()];
            let Err(message) = self.run_chunk(number + 1, chunk, on_done)? else {
                continue;
            };
            if stop_at_device_error {
                let unreported = ready[range.start..].iter().map(|r| r.index);
                return Ok(Some(DeviceFailure {
                    error: message,
                    unreported: unreported.collect(),
                }));
            }
            for r in chunk {
                on_done(r.index, Summary::failed(&message))?;
            }
        }
        Ok(None)
    }
}

/// The series of a case from its samples: distance `step · dt · v` in f64, as the CPU path
/// forms it.
fn case_series(ready: &Ready, plan: &SeriesPlan, samples: &[GpuSeriesSample]) -> CaseSeries {
    CaseSeries {
        samples: samples
            .iter()
            .map(|s| {
                let distance_m = s.step as f64 * ready.dt_s * ready.speed_mps;
                SeriesSample::of_values(distance_m, s.values.map(|v| v as f64))
            })
            .collect(),
        ..plan.series()
    }
}

/// The summary of a case from its final state vector and peak record.
fn summary(ready: &Ready, x: &[f32], tracker: &GpuTracker) -> Summary {
    let record = tracker.to_tracker(ready.case.min_swing);
    let settle = tracker.settle.to_detector(&ready.case.settle);
    let classification = classify_run(&record, &settle, &Tolerances::default(), ready.speed_mps);
    let final_state = x.iter().map(|&v| v as f64).collect();
    Summary {
        note: ready.note.clone(),
        ..Summary::classified(&classification, Some(ready.cant_m), Some(final_state))
    }
}

impl Backend for GpuBackend {
    fn name(&self) -> String {
        self.context.name()
    }

    fn run_with_series(
        &self,
        cases: &[Case],
        series: &SeriesRequest,
        on_done: &mut OnDone<'_>,
    ) -> anyhow::Result<()> {
        self.run_chunks(&first_member(cases), series, on_done, false)
            .map(|_| ())
    }
}

impl DeviceBackend for GpuBackend {
    fn run_until_device_error(
        &self,
        cases: &[Case],
        series: &SeriesRequest,
        on_done: &mut OnDone<'_>,
    ) -> anyhow::Result<Option<DeviceFailure>> {
        self.run_chunks(&first_member(cases), series, on_done, true)
    }
}

/// Runs the cases, each with its member's simulation, in one batch (chunked as the device
/// needs).
impl MemberBackend for GpuBackend {
    fn name(&self) -> String {
        format!(
            "{} ({} members)",
            self.context.name(),
            self.simulations.len()
        )
    }

    fn run_members(&self, cases: &[MemberCase], on_done: &mut OnDone<'_>) -> anyhow::Result<()> {
        let members = cases
            .iter()
            .map(|c| (c.member, &c.case))
            .collect::<Vec<_>>();
        self.run_chunks(&members, &SeriesRequest::none(), on_done, false)
            .map(|_| ())
    }
}

/// `cases` as cases of the first member.
fn first_member(cases: &[Case]) -> Vec<(usize, &Case)> {
    cases.iter().map(|c| (0, c)).collect()
}
