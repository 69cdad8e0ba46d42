//! Host side of `model.wgsl`: the vehicle [`Layout`] on the device, bound once per batch
//! (every case of a [`Simulation`](crate::simulate::Simulation) has the same layout): its
//! bodies, elements, piecewise points and wheelset slots as read-only storage arrays of the
//! CPU's own structs ([`Body`](crate::model::layout::Body), [`Element`](crate::model::layout::Element),
//! [`WheelsetSlot`](crate::model::layout::WheelsetSlot), declared with `wgsl_struct!`
//! in src/model/layout.rs), and a small header [`GpuLayoutInfo`] with the counts, the state
//! index the run observes and the series' state indices. The frame turns of the elements
//! depend on the case's curvature: they are formed on the host by the CPU's own
//! [`frame_turns`] (so bitwise the CPU's sines and cosines) and go in a per-case array
//! ([`GpuTurn`], `n_elements` per case).
//!
//! # State capacity
//! The kernel keeps the state and the RK4 stages in private arrays (`alias State =
//! array<f32, CAPACITY>`, generated in the prelude). The capacity is per layout:
//! [`state_capacity`] rounds the layout's state length up to a multiple of
//! [`CAPACITY_STEP`], at least [`MIN_CAPACITY`] (HSFV1's 42 states, and HSFV1 with a series
//! damper's 43, are both 48; rigid track's 30 and the Cooperrider bogie's 14 share 32; a
//! coach with four wheelsets, two bogie frames and yaw dampers, about 100 states, 112), and
//! the pipelines are compiled for that capacity (a backend compiles its own; Mesa's disk
//! cache then holds one compiled module per capacity). Every loop runs to the layout's
//! `n_state`/`n_dof` from the header, never to the capacity, so the capacity only sizes
//! the arrays: their zero initialisation, and the private memory per invocation (five state
//! arrays in a dispatch, the state and RK4's stage, k1, k2 + k3 and k: 960 B for HSFV1's 48,
//! besides the right-hand side's 384 B of wrenches; a fixed capacity for the largest
//! layouts, 128, would take 2.5 KiB for every vehicle and still cap the layouts the GPU can
//! run). Measured on lavapipe (Mesa 22.3, 2 shared cores, shader cache off; the
//! `capacity_cost` test): the model probe on HSFV1 compiled and run on 64 states took 9.4
//! and 9.8 s at capacity 48, 10.8 and 11.2 s at 128; on 12 800 states 11.1 and 10.2 s at 48,
//! 11.7 and 12.5 s at 128: the larger arrays cost some 15 % more compile time and nothing
//! gained. The state vectors themselves travel in a separate buffer, `n_state` floats per
//! case, not padded to the capacity.

use super::context::{GpuContext, GpuError};
use crate::model::conical::ConicalLaw;
use crate::model::layout::ABSENT;
use crate::model::suspension::frame_turns;
use crate::model::{Layout, MAX_BODIES};
use crate::simulate::SERIES_VALUES;
use crate::wgsl::wgsl_struct;

/// State capacities are multiples of this (layouts of nearly the same size share one
/// compiled pipeline).
pub const CAPACITY_STEP: usize = 16;

/// The smallest capacity: small layouts (rigid track, the Cooperrider bogie) share one
/// compiled pipeline.
pub const MIN_CAPACITY: usize = 32;

/// The private-array length of the state for a layout of `n_state` states.
pub const fn state_capacity(n_state: usize) -> usize {
    let n = n_state.div_ceil(CAPACITY_STEP) * CAPACITY_STEP;
    if n < MIN_CAPACITY {
        MIN_CAPACITY
    } else {
        n
    }
}

wgsl_struct! {
/// WGSL `LayoutInfo` (model.wgsl): the counts of the layout, the observed state index and
/// the series' state indices ([`ABSENT`] where the quantity does not exist; read as 0).
#[derive(Debug, PartialEq)]
pub struct GpuLayoutInfo => LayoutInfo {
    pub n_dof: u32,
    pub n_state: u32,
    pub bodies: u32,
    pub elements: u32,
    pub wheelsets: u32,
    /// State index of the coordinate the run observes (`StepPlan::observed`).
    pub observed: u32,
    /// State indices of [`crate::simulate::series_state_indices`], in order.
    pub series: [u32; SERIES_VALUES],
    /// 1: the conical-wheel law replaces the tables ([`ConicalLaw`]); 0: the tables.
    pub law: u32,
    /// The conical-wheel law's parameters (zero with the tables).
    pub conical: ConicalLaw<f32>,
    /// Where the layout's bodies, elements, piecewise points and wheelset slots start in
    /// the batch's arrays ([`GpuLayout::upload`] sets them).
    pub body_base: u32,
    pub element_base: u32,
    pub point_base: u32,
    pub wheelset_base: u32,
    pub _pad: [u32; 1],
}
}
const _: () = assert!(std::mem::size_of::<GpuLayoutInfo>() == 28 * 4);

impl GpuLayoutInfo {
    /// The header of `layout`, observing state `observed`, with the series of `series`, and
    /// the conical-wheel law where it is the contact law.
    pub fn new(
        layout: &Layout<f32>,
        observed: usize,
        series: [Option<usize>; SERIES_VALUES],
        conical: Option<ConicalLaw<f32>>,
    ) -> GpuLayoutInfo {
        let index = |i: usize| u32::try_from(i).expect("a state index fits u32");
        GpuLayoutInfo {
            n_dof: index(layout.n_dof),
            n_state: index(layout.n_state),
            bodies: index(layout.bodies.len()),
            elements: index(layout.elements.len()),
            wheelsets: index(layout.wheelsets.len()),
            observed: index(observed),
            series: series.map(|k| k.map_or(ABSENT, index)),
            law: conical.is_some() as u32,
            conical: conical.unwrap_or(bytemuck::Zeroable::zeroed()),
            body_base: 0,
            element_base: 0,
            point_base: 0,
            wheelset_base: 0,
            _pad: [0; 1],
        }
    }
}

wgsl_struct! {
/// WGSL `FrameTurn` (model.wgsl): sine and cosine of the frame turn `κ p_x` of one element
/// for its bodies A and B (`frame_turns`).
#[derive(Debug, PartialEq)]
pub struct GpuTurn => FrameTurn {
    pub sin_a: f32,
    pub cos_a: f32,
    pub sin_b: f32,
    pub cos_b: f32,
}
}
const _: () = assert!(std::mem::size_of::<GpuTurn>() == 4 * 4);

/// Each element's frame turns at `curvature`, as the CPU model forms them.
pub fn turns(layout: &Layout<f32>, curvature: f32) -> Vec<GpuTurn> {
    frame_turns(layout, curvature)
        .into_iter()
        .map(|[(sin_a, cos_a), (sin_b, cos_b)]| GpuTurn {
            sin_a,
            cos_a,
            sin_b,
            cos_b,
        })
        .collect()
}

/// Whether the kernel can run `layout`: no more bodies than its wrench scratch holds.
pub fn check_layout(layout: &Layout<f32>) -> Result<(), GpuError> {
    if layout.bodies.len() > MAX_BODIES {
        return Err(GpuError::Run {
            what: "setting up the vehicle layout".into(),
            reason: format!(
                "{} bodies; the GPU kernel takes at most {MAX_BODIES}",
                layout.bodies.len()
            ),
        });
    }
    Ok(())
}

/// Loop iterations of one RK4 step of `layout` in the kernel, counted as Mesa's llvmpipe
/// counts them (every pass of every loop; see
/// [`SOFTWARE_MAX_STEPS_PER_DISPATCH`](super::backend::SOFTWARE_MAX_STEPS_PER_DISPATCH)):
/// per right-hand side the velocity copy, the elements (and their piecewise points), the
/// wheelsets and their two wheels' FASTSIM calls (8 strips of 10 interleaved cells; each wheel
/// one call and one per patch, counted as if every wheel had its patches), the
/// bodies; four of them, and four passes over the state.
pub fn loop_iterations_per_step(layout: &Layout<f32>) -> u64 {
    let fastsim = 8 + 8 * 10;
    // Each wheel's contacts: its own and, where the table blends in its patches, those too
    // (counted always: a table may hold them anywhere).
    let contacts = 1 + crate::model::table::MAX_PIECES as u64;
    let points = layout.points.len() as u64;
    let rhs = layout.n_dof as u64
        + layout.elements.len() as u64
        + points
        + layout.wheelsets.len() as u64 * (2 + 2 * contacts * (1 + fastsim))
        + layout.bodies.len() as u64;
    4 * rhs + 4 * layout.n_state as u64
}

/// The layouts of a batch on the device (bindings 10-14 of the batch and probe modules):
/// each layout's bodies, elements, points and wheelset slots one run of each array, its
/// header (with those runs' starts) entry `k` of `info` for the cases with
/// `layout_index = k`.
#[derive(Debug)]
pub struct GpuLayout {
    pub info: wgpu::Buffer,
    pub bodies: wgpu::Buffer,
    pub elements: wgpu::Buffer,
    pub points: wgpu::Buffer,
    pub wheelsets: wgpu::Buffer,
    /// The state capacity the kernel for these layouts is compiled with (the largest
    /// layout's).
    pub capacity: usize,
}

/// `items`, or one zeroed item where there is none (a binding cannot be empty).
fn at_least_one<T: bytemuck::Pod>(items: Vec<T>) -> Vec<T> {
    if items.is_empty() {
        vec![T::zeroed()]
    } else {
        items
    }
}

impl GpuLayout {
    /// Uploads `layouts`, each with its header (whose array starts are set here).
    pub fn upload(
        ctx: &GpuContext,
        layouts: &[(&Layout<f32>, GpuLayoutInfo)],
    ) -> Result<GpuLayout, GpuError> {
        let start = |n: usize| u32::try_from(n).expect("a layout array index fits u32");
        let (mut bodies, mut elements, mut points, mut wheelsets) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut infos = Vec::with_capacity(layouts.len());
        let mut capacity = MIN_CAPACITY;
        for (layout, info) in layouts {
            check_layout(layout)?;
            infos.push(GpuLayoutInfo {
                body_base: start(bodies.len()),
                element_base: start(elements.len()),
                point_base: start(points.len()),
                wheelset_base: start(wheelsets.len()),
                ..*info
            });
            bodies.extend_from_slice(&layout.bodies);
            elements.extend_from_slice(&layout.elements);
            points.extend_from_slice(&layout.points);
            wheelsets.extend_from_slice(&layout.wheelsets);
            capacity = capacity.max(state_capacity(layout.n_state));
        }
        let none = wgpu::BufferUsages::empty();
        Ok(GpuLayout {
            info: ctx.storage("railstab layout infos", &at_least_one(infos), none),
            bodies: ctx.storage("railstab bodies", &at_least_one(bodies), none),
            elements: ctx.storage("railstab elements", &at_least_one(elements), none),
            points: ctx.storage("railstab points", &at_least_one(points), none),
            wheelsets: ctx.storage("railstab wheelsets", &at_least_one(wheelsets), none),
            capacity,
        })
    }

    /// The bind-group entries `(binding, buffer)` of the layout.
    pub fn entries(&self) -> [(u32, &wgpu::Buffer); 5] {
        [
            (10, &self.info),
            (11, &self.bodies),
            (12, &self.elements),
            (13, &self.points),
            (14, &self.wheelsets),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::fixtures::hsfv1;
    use crate::simulate::series_state_indices;
    use crate::vehicle::Dof;

    #[test]
    fn capacities_are_whole_steps_that_hold_the_state() {
        assert_eq!(state_capacity(0), 32);
        assert_eq!(state_capacity(14), 32);
        assert_eq!(state_capacity(42), 48);
        assert_eq!(state_capacity(48), 48);
        assert_eq!(state_capacity(49), 64);
        assert_eq!(state_capacity(100), 112);
    }

    /// The header of HSFV1: the counts, the leading wheelset's y observed, and the series
    /// indices of `series_state_indices` (none absent on flexible track).
    #[test]
    fn hsfv1_header_holds_the_layout_counts_and_the_series_indices() {
        let sim = hsfv1();
        let layout = &sim.layout_f32;
        let series = series_state_indices(&sim.layout, sim.observed_wheelset);
        let info = GpuLayoutInfo::new(layout, sim.observed_state(), series, None);
        assert_eq!((info.n_dof, info.n_state), (21, 42));
        assert_eq!((info.bodies, info.elements, info.wheelsets), (3, 4, 2));
        let lead_y = layout
            .wheelset_dof(layout.leading_wheelset(), Dof::Y)
            .unwrap();
        assert_eq!(info.observed as usize, lead_y);
        for (k, index) in series.iter().enumerate() {
            assert_eq!(info.series[k] as usize, index.unwrap(), "series {k}");
        }
        assert_eq!(info.series[1] as usize, 21 + lead_y);
        // Four right-hand sides, each with every wheel's own FASTSIM call and its three
        // patches' (as if every wheel had them): about 6 000 passes, so five RK4 steps per
        // dispatch on llvmpipe.
        let per_step = loop_iterations_per_step(layout);
        assert!((5000..6500).contains(&per_step), "{per_step}");
    }
}
