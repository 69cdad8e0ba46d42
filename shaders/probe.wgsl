// probe.wgsl: test entry points (not part of the batch module): the model's right-hand
// side for N states, the FASTSIM kernel for N (patch, creepage) inputs, and the peak record
// with its settle test on one given signal, to compare the WGSL stages with their Rust twins. Appended to the batch module (it reads `cases[0]`).
// Host wrapper: src/gpu/probe.rs; shared structs and constants from the generated prelude
// (src/gpu/prelude.rs).

@group(0) @binding(6) var<storage, read> probe_in: array<f32>;
@group(0) @binding(7) var<storage, read_write> probe_out: array<f32>;

// probe_in: N states of `layout_info.n_state` floats; probe_out: N derivatives. Model
// parameters: cases[0], its layout and table, its frame turns the first
// `layout_info.elements` of case_turns.
@compute @workgroup_size(WORKGROUP_SIZE)
fn probe_rhs(@builtin(global_invocation_id) gid: vec3<u32>) {
    use_case_model(cases[0].layout_index, cases[0].table_index);
    let n_state = layout_info.n_state;
    let n = arrayLength(&probe_out) / n_state;
    if (gid.x >= n) {
        return;
    }
    let base = gid.x * n_state;
    var x: State;
    for (var k = 0u; k < n_state; k++) {
        x[k] = probe_in[base + k];
    }
    var dx: State;
    model_rhs(cases[0].model, 0u, &x, &dx);
    for (var k = 0u; k < n_state; k++) {
        probe_out[base + k] = dx[k];
    }
}

// probe_in: N records of 49 floats (a, b, mu_n, g, c11, c22, c23, xi, eta, phi, pad, pad,
// then the shape: paraboloid, bound, offset, 17 length and 17 own-creepage samples);
// probe_out: N records (fx, fy, mz, pad).
@compute @workgroup_size(WORKGROUP_SIZE)
fn probe_creep(@builtin(global_invocation_id) gid: vec3<u32>) {
    let n = arrayLength(&probe_out) / 4u;
    if (gid.x >= n) {
        return;
    }
    let b = gid.x * 49u;
    let pt = Patch(probe_in[b], probe_in[b + 1u], probe_in[b + 2u], probe_in[b + 3u],
                      probe_in[b + 4u], probe_in[b + 5u], probe_in[b + 6u]);
    // Constant indices only (see fs_strip in fastsim.wgsl).
    let length = array<f32, FS_SHAPE_SAMPLES>(
        probe_in[b + 15u], probe_in[b + 16u], probe_in[b + 17u], probe_in[b + 18u],
        probe_in[b + 19u], probe_in[b + 20u], probe_in[b + 21u], probe_in[b + 22u],
        probe_in[b + 23u], probe_in[b + 24u], probe_in[b + 25u], probe_in[b + 26u],
        probe_in[b + 27u], probe_in[b + 28u], probe_in[b + 29u], probe_in[b + 30u],
        probe_in[b + 31u]);
    let creep = array<f32, FS_SHAPE_SAMPLES>(
        probe_in[b + 32u], probe_in[b + 33u], probe_in[b + 34u], probe_in[b + 35u],
        probe_in[b + 36u], probe_in[b + 37u], probe_in[b + 38u], probe_in[b + 39u],
        probe_in[b + 40u], probe_in[b + 41u], probe_in[b + 42u], probe_in[b + 43u],
        probe_in[b + 44u], probe_in[b + 45u], probe_in[b + 46u], probe_in[b + 47u],
        probe_in[b + 48u]);
    let shape = PatchShape(probe_in[b + 12u], probe_in[b + 13u], probe_in[b + 14u], length,
                           creep);
    let f = creep_forces(pt, shape, probe_in[b + 7u], probe_in[b + 8u], probe_in[b + 9u]);
    probe_out[gid.x * 4u] = f.x;
    probe_out[gid.x * 4u + 1u] = f.y;
    probe_out[gid.x * 4u + 2u] = f.z;
    probe_out[gid.x * 4u + 3u] = 0.0;
}

// probe_in: planned tail start, min swing, settle window (samples), tolerance, ratio, floor,
// sample count n, then n (distance, y) pairs; one invocation feeds them to the record in
// trackers[0] (host-initialised, kept between dispatches) as run_cases does, until the run
// would stop as settled (a settled record takes no more samples); probe_out[0]: 1 when
// settled.
@compute @workgroup_size(1)
fn probe_record() {
    let planned = probe_in[0];
    let min_swing = probe_in[1];
    let c = SettleCriterion(u32(probe_in[2]), probe_in[3], probe_in[4], probe_in[5]);
    let n = u32(probe_in[6]);
    var tr = trackers[0];
    var stopped = select(0.0, 1.0, tr.settle.settled != 0u);
    for (var i = 0u; i < n && stopped == 0.0; i++) {
        let d = probe_in[7u + 2u * i];
        let y = probe_in[8u + 2u * i];
        tracker_push(&tr, d, y, min_swing);
        if (settle_sample(&tr, planned, d, y, c)) {
            stopped = 1.0;
            break;
        }
    }
    trackers[0] = tr;
    probe_out[0] = stopped;
}
