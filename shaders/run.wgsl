// run.wgsl: the batch driver, one invocation per case (the twin of `integrate` in
// src/simulate/mod.rs): each dispatch advances every running case by at most
// `control.steps_per_dispatch` RK4 steps; every `sample_every` steps (0.05 m) the observed
// coordinate (`layout_info.observed`, the CPU's `StepPlan::observed`) goes into the case's
// peak record, the stop criteria are checked over every wheelset (non-finite state, y_rel
// beyond the tables, yaw limit, Nadal's flange-climb limit exceeded for 2 m), then the
// settle test (at rest, or on a steady cycle, which may start the record's tail before the
// planned `tail_start`). A finished, stopped or settled case returns at once in later
// dispatches; a case still running at the end of a dispatch adds one to `running`, which
// the host zeroes before a submission's last dispatch and reads back after it: zero means
// the whole chunk is done. A case with a series (`series_every` > 0) writes a sample of
// the series' state indices (`layout_info.series`) every `series_every` steps into its own
// slot range of `series`. A diverging case only ever writes its own slots. A case names
// its layout and table (`layout_index`, `table_index`); its state is `state_x[state_base ..][..
// n_state]` (its layout's `n_state`), loaded into a private `State` for a dispatch and
// stored back at its end.
// Uses rk4.wgsl and peaks.wgsl.
// Host wrapper: src/gpu/run.rs. Its structs (`CaseParams` = `GpuCase`, `CaseState` =
// `GpuState`, `SeriesSample` = `GpuSeriesSample`, `Control` = `GpuControl`) and constants
// (`STATUS_*`, `REASON_*`, `FLANGE_ANGLE`, `CLIMB_DISTANCE_M`, `SERIES_VALUES`,
// `WORKGROUP_SIZE`) come from the generated prelude (src/gpu/prelude.rs).

@group(0) @binding(2) var<storage, read> cases: array<CaseParams>;
@group(0) @binding(3) var<storage, read_write> states: array<CaseState>;
@group(0) @binding(4) var<storage, read_write> trackers: array<Tracker>;
@group(0) @binding(5) var<uniform> control: Control;
// Cases still running at the end of the dispatches since the host last zeroed it.
@group(0) @binding(8) var<storage, read_write> running: atomic<u32>;
// The series of the chunk's chosen cases (one sample, never written, when none is chosen).
@group(0) @binding(9) var<storage, read_write> series: array<SeriesSample>;
// The cases' states, each its layout's `n_state` floats from its `state_base`.
@group(0) @binding(16) var<storage, read_write> state_x: array<f32>;

// Series value `k`: the state entry `layout_info.series[k]`, 0 where there is none.
fn series_value(x: ptr<function, State>, k: u32) -> f32 {
    return state_at(x, layout_info.series[k]);
}

// Records the series sample of `step` (the CPU `integrate` records it after the stop checks
// and before the step); a full slot range is never overrun.
fn record_series(c: CaseParams, st: ptr<function, CaseState>, step: u32,
                 x: ptr<function, State>) {
    if (c.series_every == 0u || step % c.series_every != 0u
        || (*st).series_len >= c.series_slots) {
        return;
    }
    // The quantities of `series_state_indices` (src/simulate/batch.rs), in order (the
    // array's type inferred: naga takes `array<f32, SERIES_VALUES>` for another type than
    // the generated field's).
    let values = array(series_value(x, 0u), series_value(x, 1u), series_value(x, 2u),
        series_value(x, 3u), series_value(x, 4u), series_value(x, 5u), series_value(x, 6u));
    series[c.series_base + (*st).series_len] = SeriesSample(step, values);
    (*st).series_len = (*st).series_len + 1u;
}

fn state_is_finite(x: ptr<function, State>) -> bool {
    var finite = true;
    for (var k = 0u; k < layout_info.n_state; k++) {
        finite = finite && is_finite_f32((*x)[k]);
    }
    return finite;
}

// Nadal: the rail's lateral force on a flanging wheel (contact angle > 0.8 rad) over its
// vertical force exceeds (tan γ - μ) / (1 + μ tan γ).
fn wheel_climbs(w: WheelForce, sigma: f32, mu: f32) -> bool {
    let y_out = -sigma * w.fy;
    let q = w.fz;
    let tan_angle = tan(w.contact_angle);
    return w.contact_angle > FLANGE_ANGLE && q > 0.0
        && y_out / q > (tan_angle - mu) / (1.0 + mu * tan_angle);
}

// The stop criteria (`StopCriteria::check` in src/simulate/mod.rs); REASON_NONE while the
// run may go on.
fn stop_reason(c: CaseParams, x: ptr<function, State>, s: f32,
               st: ptr<function, CaseState>) -> u32 {
    if (!state_is_finite(x)) {
        return REASON_NON_FINITE;
    }
    // Nadal's check needs the contact forces: only on a flanging wheel, whose contact angle
    // the table gives without them.
    var flanging = false;
    for (var i = 0u; i < layout_info.wheelsets; i++) {
        let slot = layout_wheelset(i);
        let b = layout_body(slot.body);
        let y_rel = state_at(x, b.dof[1]) - state_at(x, slot.track_lateral);
        let yaw = state_at(x, b.dof[5]);
        if (abs(y_rel) > c.y_limit) {
            return REASON_TABLE_RANGE;
        }
        if (abs(yaw) > c.yaw_limit) {
            return REASON_YAW_LIMIT;
        }
        let sample = table_sample(y_rel, yaw);
        flanging = flanging || sample.wheels[0].contact_angle > FLANGE_ANGLE
            || sample.wheels[1].contact_angle > FLANGE_ANGLE;
    }
    var climbing = false;
    for (var i = 0u; i < layout_info.wheelsets && flanging; i++) {
        let contact = contact_of(c.model, i, x);
        climbing = climbing || wheel_climbs(contact.wheels[0], 1.0, c.model.friction)
            || wheel_climbs(contact.wheels[1], -1.0, c.model.friction);
    }
    if (!climbing) {
        (*st).climbing = 0u;
    } else if ((*st).climbing == 0u) {
        (*st).climbing = 1u;
        (*st).climbing_since = s;
    } else if (s - (*st).climbing_since > CLIMB_DISTANCE_M) {
        return REASON_FLANGE_CLIMB;
    }
    return REASON_NONE;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn run_cases(@builtin(global_invocation_id) gid: vec3<u32>) {
    let index = gid.x + gid.y * control.row_stride;
    if (index >= control.case_count) {
        return;
    }
    var st = states[index];
    if (st.status != STATUS_RUNNING) {
        return;
    }
    let c = cases[index];
    use_case_model(c.layout_index, c.table_index);
    var tr = trackers[index];
    let n_state = layout_info.n_state;
    let base = c.state_base;
    let turn_base = c.turn_base;
    var x: State;
    for (var k = 0u; k < n_state; k++) {
        x[k] = state_x[base + k];
    }
    for (var k = 0u; k < control.steps_per_dispatch; k++) {
        let step = st.step;
        if (step % c.sample_every == 0u) {
            let s = f32(step) * c.ds;
            let y = x[layout_info.observed];
            tracker_push(&tr, s, y, c.min_swing);
            let reason = stop_reason(c, &x, s, &st);
            if (reason != REASON_NONE) {
                tr.unbounded_reason = reason;
                tr.unbounded_at = s;
                drop_early_tail(&tr, c.tail_start, s);
                st.status = STATUS_STOPPED;
                break;
            }
            if (settle_sample(&tr, c.tail_start, s, y, c.settle)) {
                st.status = STATUS_SETTLED;
                break;
            }
        }
        record_series(c, &st, step, &x);
        if (step >= c.total_steps) {
            st.status = STATUS_FINISHED;
            break;
        }
        rk4_step(c.model, turn_base, &x, c.dt);
        st.step = step + 1u;
    }
    for (var k = 0u; k < n_state; k++) {
        state_x[base + k] = x[k];
    }
    states[index] = st;
    trackers[index] = tr;
    if (st.status == STATUS_RUNNING) {
        atomicAdd(&running, 1u);
    }
}
