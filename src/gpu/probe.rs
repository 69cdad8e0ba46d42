//! Host side of `probe.wgsl`: the test entry points that run one stage on many inputs, so
//! that each WGSL stage can be compared with its Rust twin ([`rhs`]: the model's
//! right-hand side; [`creep`]: the FASTSIM kernel; [`record`]: the peak record and settle
//! test on a given signal).

use super::context::{GpuContext, GpuError};
use super::model::{self, state_capacity, GpuLayout, GpuLayoutInfo};
use super::peaks::{GpuSettleCriterion, GpuTracker};
use super::run::{compute_pipeline, grid, GpuCase};
use super::shaders;
use super::table::GpuTable;
use crate::contact::{Creep, Creepage, Patch, PatchShape};
use crate::model::Model;
use crate::simulate::SERIES_VALUES;
use bytemuck::Zeroable;

/// The state capacity the probes that do not run the model are compiled with (their entry
/// points do not touch the state).
const NO_MODEL_CAPACITY: usize = state_capacity(1);

/// What the model probe binds besides its input and output: the table, the case (its
/// parameters, `cases[0]`), the layout and the case's frame turns.
struct ModelBindings<'a> {
    table: &'a GpuTable,
    case: &'a GpuCase,
    layout: &'a GpuLayout,
    turns: &'a wgpu::Buffer,
}

/// Runs entry point `entry` of the probe module on `input`, `out_len` f32 of output;
/// the model's buffers are bound where the entry point reads them (`model`, whose layout's
/// capacity the module is compiled for), and `trackers` (the batch module's peak records)
/// where it writes them.
fn run_probe(
    ctx: &GpuContext,
    entry: &str,
    input: &[f32],
    out_len: usize,
    invocations: u32,
    model: Option<&ModelBindings<'_>>,
    trackers: Option<&wgpu::Buffer>,
) -> Result<Vec<f32>, GpuError> {
    let capacity = model.map_or(NO_MODEL_CAPACITY, |m| m.layout.capacity);
    let pipeline = compute_pipeline(ctx, &shaders::probe_module(capacity), entry)?;
    ctx.capture(entry, || {
        let input = ctx.storage("probe in", input, wgpu::BufferUsages::empty());
        let output = ctx.storage(
            "probe out",
            &vec![0.0f32; out_len],
            wgpu::BufferUsages::COPY_SRC,
        );
        let case_buf = model.map(|m| {
            ctx.storage(
                "probe case",
                std::slice::from_ref(m.case),
                wgpu::BufferUsages::empty(),
            )
        });
        let mut entries = vec![(6, &input), (7, &output)];
        if let (Some(m), Some(case_buf)) = (model, case_buf.as_ref()) {
            entries.extend([
                (0, &m.table.data),
                (1, &m.table.info),
                (2, case_buf),
                (15, m.turns),
            ]);
            entries.extend(m.layout.entries());
        }
        if let Some(trackers) = trackers {
            entries.push((4, trackers));
        }
        let entries: Vec<wgpu::BindGroupEntry> = entries
            .into_iter()
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(entry),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let (gx, gy, _) = grid(
            invocations,
            ctx.limits.max_compute_workgroups_per_dimension,
            ctx.workgroup_size(),
        );
        if gy > 1 {
            return Err(GpuError::Run {
                what: entry.to_string(),
                reason: "too many probe inputs for one dispatch row".to_string(),
            });
        }
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups(gx, 1, 1);
        }
        ctx.queue.submit([encoder.finish()]);
        ctx.read_back(entry, &output)
    })
}

/// The WGSL right-hand side of `model` (its layout, parameters and table) at each of
/// `states` (each `model.layout.n_state` long).
pub fn rhs(
    ctx: &GpuContext,
    model: &Model<f32>,
    states: &[Vec<f32>],
) -> Result<Vec<Vec<f32>>, GpuError> {
    rhs_with_capacity(ctx, model, states, state_capacity(model.layout.n_state))
}

/// [`rhs`] with the module compiled for state capacity `capacity` (at least the layout's
/// own; a measurement of what the capacity costs).
pub fn rhs_with_capacity(
    ctx: &GpuContext,
    model: &Model<f32>,
    states: &[Vec<f32>],
    capacity: usize,
) -> Result<Vec<Vec<f32>>, GpuError> {
    let n_state = model.layout.n_state;
    if capacity < state_capacity(n_state) {
        return Err(GpuError::Run {
            what: "probe_rhs".into(),
            reason: format!("capacity {capacity} below the layout's {n_state} states"),
        });
    }
    if let Some(x) = states.iter().find(|x| x.len() != n_state) {
        return Err(GpuError::Run {
            what: "probe_rhs".into(),
            reason: format!("a state of {} values for {n_state} states", x.len()),
        });
    }
    let table = GpuTable::upload(ctx, &[&model.table])?;
    let info = GpuLayoutInfo::new(
        &model.layout,
        model.observed,
        [None; SERIES_VALUES],
        model.conical,
    );
    let layout = GpuLayout {
        capacity,
        ..GpuLayout::upload(ctx, &[(&model.layout, info)])?
    };
    let mut turns = model::turns(&model.layout, model.params.curvature);
    if turns.is_empty() {
        turns.push(Zeroable::zeroed());
    }
    let turns = ctx.storage("probe turns", &turns, wgpu::BufferUsages::empty());
    let case = GpuCase {
        model: model.params,
        ..GpuCase::zeroed()
    };
    let bindings = ModelBindings {
        table: &table,
        case: &case,
        layout: &layout,
        turns: &turns,
    };
    let input: Vec<f32> = states.iter().flat_map(|x| x.iter().copied()).collect();
    let out = run_probe(
        ctx,
        "probe_rhs",
        &input,
        input.len(),
        states.len() as u32,
        Some(&bindings),
        None,
    )?;
    Ok(out.chunks(n_state).map(|c| c.to_vec()).collect())
}

/// The WGSL FASTSIM kernel on each `(patch, shape, creepage)`.
pub fn creep(
    ctx: &GpuContext,
    inputs: &[(Patch<f32>, PatchShape<f32>, Creepage<f32>)],
) -> Result<Vec<Creep<f32>>, GpuError> {
    let input: Vec<f32> = inputs
        .iter()
        .flat_map(|(p, shape, c)| {
            let head = [
                p.a, p.b, p.mu_n, p.g, p.c11, p.c22, p.c23, c.xi, c.eta, c.phi, 0.0, 0.0,
            ];
            head.into_iter().chain(shape.to_fields())
        })
        .collect();
    let out = run_probe(
        ctx,
        "probe_creep",
        &input,
        4 * inputs.len(),
        inputs.len() as u32,
        None,
        None,
    )?;
    Ok(out
        .chunks(4)
        .map(|c| Creep {
            fx: c[0],
            fy: c[1],
            mz: c[2],
        })
        .collect())
}

/// The WGSL peak record and settle test (`tracker_push`, `settle_sample`) fed the samples
/// `(distance, y)` in order until the run would stop as settled, with the tail planned at
/// `planned_tail_m`: the record as the batch leaves it. Fed in bounded dispatches (as the
/// batch runs), the record staying on the device between them.
pub fn record(
    ctx: &GpuContext,
    criterion: &GpuSettleCriterion,
    planned_tail_m: f32,
    min_swing_m: f32,
    samples: &[(f32, f32)],
) -> Result<GpuTracker, GpuError> {
    const SAMPLES_PER_DISPATCH: usize = 2000;
    let trackers = ctx.storage(
        "probe record",
        &[GpuTracker::empty(planned_tail_m)],
        wgpu::BufferUsages::COPY_SRC,
    );
    for chunk in samples.chunks(SAMPLES_PER_DISPATCH) {
        let mut input = vec![
            planned_tail_m,
            min_swing_m,
            criterion.window as f32,
            criterion.tolerance,
            criterion.ratio,
            criterion.floor,
            chunk.len() as f32,
        ];
        input.extend(chunk.iter().flat_map(|&(d, y)| [d, y]));
        run_probe(ctx, "probe_record", &input, 1, 1, None, Some(&trackers))?;
    }
    let out: Vec<GpuTracker> = ctx.read_back("probe record", &trackers)?;
    Ok(out[0])
}
