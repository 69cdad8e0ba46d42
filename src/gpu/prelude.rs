//! The WGSL prelude: every struct that crosses a buffer between the host and the shaders,
//! and every constant the two share, generated from their Rust definitions (see
//! [`crate::wgsl`]) and put in front of the stage files by [`shaders`](super::shaders). The
//! stage files declare none of these themselves; a changed Rust layout or value changes the
//! shaders with it.
//!
//! Structs: [`Params`], [`Body`], [`Element`], [`WheelsetSlot`], [`GpuLayoutInfo`],
//! [`GpuTurn`] (model.wgsl), [`GpuSettleCriterion`], [`GpuSettle`], [`GpuTracker`]
//! (peaks.wgsl), [`GpuTableInfo`] (table.wgsl), [`GpuCase`], [`GpuState`],
//! [`GpuSeriesSample`], [`GpuControl`] (run.wgsl), and `alias State` (the model state, of the
//! layout's [state capacity](super::model::state_capacity): the one constant of the prelude
//! that depends on the layout; the layout itself is data, see [`super::model`]).
//! Constants: [`constants`].

use super::context::WORKGROUP_SIZE;
use super::model::{GpuLayoutInfo, GpuTurn};
use super::peaks::{
    GpuSettle, GpuSettleCriterion, GpuTracker, REASON_FLANGE_CLIMB, REASON_NONE, REASON_NON_FINITE,
    REASON_TABLE_RANGE, REASON_YAW_LIMIT,
};
use super::run::{
    GpuCase, GpuControl, GpuSeriesSample, GpuState, STATUS_FINISHED, STATUS_RUNNING,
    STATUS_SETTLED, STATUS_STOPPED,
};
use super::table::GpuTableInfo;
use crate::classify::settle::{
    CYCLE_RESTART_WINDOWS, CYCLE_STEADY_ABS_M, CYCLE_STEADY_REL, CYCLE_STOP_WINDOWS,
};
use crate::classify::{Tolerances, PEAK_CAPACITY};
use crate::contact::simplified::{
    COARSE_CELLS, FINE_CELLS, MIN_SEMI_AXIS, SHAPE_SAMPLES, SLOPE_CAP, STRIPS,
};
use crate::model::conical::ConicalLaw;
use crate::model::layout::{
    Body, Element, WheelsetSlot, ABSENT, LAW_BUMP_STOP, LAW_PIECEWISE, LAW_SERIES_DAMPER,
    LAW_SPRING_DAMPER,
};
use crate::model::table::{
    BLEND_BASE, ENTRY_FIELDS, MAX_PIECES, PIECE_BASE, SHAPE_BASE, WHEEL_FIELDS,
};
use crate::model::{Params, MAX_BODIES};
use crate::simulate::{CLIMB_DISTANCE_M, FLANGE_ANGLE_RAD, SERIES_VALUES};
use crate::wgsl::{WgslConst, WgslField, WgslStruct};

/// The shared constants, in prelude order.
pub fn constants() -> Vec<WgslConst> {
    let u = WgslConst::u32;
    let f = WgslConst::f32;
    let tolerances = Tolerances::default();
    vec![
        // Vehicle layout (src/model/layout.rs, src/model/forces.rs).
        u("ABSENT", ABSENT as usize),
        u("LAW_SPRING_DAMPER", LAW_SPRING_DAMPER as usize),
        u("LAW_SERIES_DAMPER", LAW_SERIES_DAMPER as usize),
        u("LAW_BUMP_STOP", LAW_BUMP_STOP as usize),
        u("LAW_PIECEWISE", LAW_PIECEWISE as usize),
        u("MAX_BODIES", MAX_BODIES),
        u("WRENCH_FIELDS", 6 * MAX_BODIES),
        // Contact table layout (src/model/table.rs) and FASTSIM (src/contact/simplified.rs).
        u("ENTRY_FIELDS", ENTRY_FIELDS),
        u("WHEEL_FIELDS", WHEEL_FIELDS),
        u("SHAPE_BASE", SHAPE_BASE),
        u("BLEND_BASE", BLEND_BASE),
        u("PIECE_BASE", PIECE_BASE),
        u("MAX_PIECES", MAX_PIECES),
        u("FS_SHAPE_SAMPLES", SHAPE_SAMPLES),
        u("FS_STRIPS", STRIPS),
        u("FS_COARSE_CELLS", COARSE_CELLS),
        u("FS_FINE_CELLS", FINE_CELLS),
        // 1/n formed in f64 and rounded, as the CPU's `cells` forms it.
        f("FS_COARSE_INV", (1.0 / COARSE_CELLS as f64) as f32),
        f("FS_FINE_INV", (1.0 / FINE_CELLS as f64) as f32),
        f("FS_MIN_SEMI_AXIS", MIN_SEMI_AXIS as f32),
        f("FS_SLOPE_CAP", SLOPE_CAP as f32),
        // Peak record and settle test (src/classify/).
        u("PEAK_CAPACITY", PEAK_CAPACITY),
        f("F32_MAX", f32::MAX),
        f("CYCLE_STEADY_REL", CYCLE_STEADY_REL as f32),
        f("CYCLE_STEADY_ABS", CYCLE_STEADY_ABS_M as f32),
        u("CYCLE_RESTART_WINDOWS", CYCLE_RESTART_WINDOWS as usize),
        u("CYCLE_STOP_WINDOWS", CYCLE_STOP_WINDOWS as usize),
        // The periodic test of early stop (`settle::peaks_repeat`) uses the defaults.
        f(
            "PERIODIC_SPREAD_ABS",
            tolerances.periodic_spread_abs_m as f32,
        ),
        f("PERIODIC_SPREAD_REL", tolerances.periodic_spread_rel as f32),
        u("MAX_PERIOD_PEAKS", tolerances.max_period_peaks as usize),
        // Batch driver (src/gpu/run.rs, src/gpu/peaks.rs, src/simulate/mod.rs).
        u("STATUS_RUNNING", STATUS_RUNNING as usize),
        u("STATUS_FINISHED", STATUS_FINISHED as usize),
        u("STATUS_STOPPED", STATUS_STOPPED as usize),
        u("STATUS_SETTLED", STATUS_SETTLED as usize),
        u("REASON_NONE", REASON_NONE as usize),
        u("REASON_TABLE_RANGE", REASON_TABLE_RANGE as usize),
        u("REASON_YAW_LIMIT", REASON_YAW_LIMIT as usize),
        u("REASON_FLANGE_CLIMB", REASON_FLANGE_CLIMB as usize),
        u("REASON_NON_FINITE", REASON_NON_FINITE as usize),
        f("FLANGE_ANGLE", FLANGE_ANGLE_RAD as f32),
        f("CLIMB_DISTANCE_M", CLIMB_DISTANCE_M as f32),
        // Series samples (src/simulate/batch.rs).
        u("SERIES_VALUES", SERIES_VALUES),
    ]
}

/// One generated struct: its WGSL name and declaration, Rust size and fields.
#[derive(Debug, Clone)]
pub struct SharedStruct {
    pub name: &'static str,
    pub wgsl: String,
    pub size: usize,
    pub fields: Vec<WgslField>,
}

impl SharedStruct {
    fn of<T: WgslStruct>() -> SharedStruct {
        SharedStruct {
            name: T::NAME,
            wgsl: T::wgsl_struct(),
            size: T::size(),
            fields: T::wgsl_fields(),
        }
    }
}

/// The shared structs, each after the structs it contains.
pub fn structs() -> Vec<SharedStruct> {
    vec![
        SharedStruct::of::<Params<f32>>(),
        SharedStruct::of::<Body<f32>>(),
        SharedStruct::of::<Element<f32>>(),
        SharedStruct::of::<WheelsetSlot>(),
        SharedStruct::of::<ConicalLaw<f32>>(),
        SharedStruct::of::<GpuLayoutInfo>(),
        SharedStruct::of::<GpuTurn>(),
        SharedStruct::of::<GpuSettleCriterion>(),
        SharedStruct::of::<GpuSettle>(),
        SharedStruct::of::<GpuTracker>(),
        SharedStruct::of::<GpuTableInfo>(),
        SharedStruct::of::<GpuCase>(),
        SharedStruct::of::<GpuState>(),
        SharedStruct::of::<GpuSeriesSample>(),
        SharedStruct::of::<GpuControl>(),
    ]
}

/// The prelude's WGSL text, with the state arrays `capacity` long.
pub fn prelude(capacity: usize) -> String {
    let mut out = String::from(
        "// ---- prelude (generated from the Rust definitions by src/gpu/prelude.rs) ----\n",
    );
    for c in constants() {
        out.push_str(&c.line());
        out.push('\n');
    }
    // Overridden per device when a pipeline is made (`GpuContext::workgroup_size`).
    out.push_str(&format!(
        "override WORKGROUP_SIZE: u32 = {WORKGROUP_SIZE}u;\n"
    ));
    // The count as a literal, as in the generated structs: naga takes `array<f32, N>` and
    // `array<f32, 48>` for different types.
    out.push_str(&format!("alias State = array<f32, {capacity}>;\n"));
    for s in structs() {
        out.push('\n');
        out.push_str(&s.wgsl);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// HSFV1's capacity.
    const CAPACITY: usize = super::super::model::state_capacity(42);

    fn parse(source: &str) -> naga::Module {
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("prelude: {}", e.emit_to_string(source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("prelude: {}", e.emit_to_string(source)));
        module
    }

    /// The prelude alone is a valid module.
    #[test]
    fn prelude_passes_naga_validation() {
        parse(&prelude(CAPACITY));
    }

    /// Each generated struct has, in WGSL's storage layout (naga's layouter), the Rust
    /// struct's size and the Rust fields at the Rust offsets.
    #[test]
    fn generated_structs_have_the_rust_layout() {
        let module = parse(&prelude(CAPACITY));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        for s in structs() {
            let (handle, ty) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(s.name))
                .unwrap_or_else(|| panic!("no WGSL struct {}", s.name));
            assert_eq!(layouter[handle].size as usize, s.size, "size of {}", s.name);
            let naga::TypeInner::Struct { members, .. } = &ty.inner else {
                panic!("{} is not a struct", s.name);
            };
            let wgsl: Vec<(&str, usize)> = members
                .iter()
                .map(|m| (m.name.as_deref().unwrap(), m.offset as usize))
                .collect();
            let rust: Vec<(&str, usize)> = s.fields.iter().map(|f| (f.name, f.offset)).collect();
            assert_eq!(wgsl, rust, "fields of {}", s.name);
        }
    }

    /// Every constant and struct name is declared once.
    #[test]
    fn names_are_unique() {
        let mut names: Vec<&str> = constants().iter().map(|c| c.name).collect();
        names.extend(structs().iter().map(|s| s.name));
        let count = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), count);
    }
}
