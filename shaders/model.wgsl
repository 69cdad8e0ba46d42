// model.wgsl: the right-hand side of the 21-DOF vehicle-track model in f32, the twin of
// `Model::rhs` (src/model/forces.rs): same DOF layout (see src/model/mod.rs), same
// operations in the same order. Uses table.wgsl, hertz.wgsl and fastsim.wgsl.
// The structs and constants shared with the host (`Params`, `State`, `N_DOF`, `N_STATE`, the
// DOF offsets `BODY_*`, `WHEELSET_*`, `WS_*`, `TRACK_LATERAL_0`, `RAIL_VERTICAL_0`) come from
// the generated prelude (src/gpu/prelude.rs): `Params` is `model::Params<f32>`
// (src/model/params.rs).

// Contact of one wheel: normal force, force on the wheel in the track frame, angle.
struct WheelForce {
    normal: f32,
    fx: f32,
    fy: f32,
    fz: f32,
    contact_angle: f32,
}

// Net contact action on one wheelset and its two wheels (left, right).
struct WheelsetContact {
    force: vec3<f32>,
    roll_moment: f32,
    yaw_moment: f32,
    wheels: array<WheelForce, 2>,
}

fn side_sign(j: u32) -> f32 {
    return select(-1.0, 1.0, j == 0u);
}

// One wheel's contact (the loop body of `Model::wheelset_contact`).
fn wheel_force(p: Params, e: WheelEntry, sample: TableSample, sigma: f32, rail_z: f32,
               z: f32, roll: f32, x_dot: f32, yaw: f32, yaw_dot: f32, y_rel_dot: f32,
               roll_dot: f32) -> vec4<f32> {
    let s = sin(e.contact_angle);
    let c = cos(e.contact_angle);
    let gap_closure = sample.z_shift + sigma * e.arm * sample.roll + rail_z
        - (z + sigma * e.arm * roll);
    let normal = load_from_approach(e.approach, gap_closure * c);
    let xi = (x_dot - sigma * e.arm * yaw_dot) / p.speed + (p.r0 - e.rolling_radius) / p.r0
        - sigma * e.arm * p.curvature;
    let eta = ((y_rel_dot + e.rolling_radius * roll_dot) / p.speed - yaw) / c;
    let phi = -sigma * s / p.r0 + (yaw_dot / p.speed + p.curvature) * c;
    let load_root = cube_root(normal);
    let pt = Patch(e.coeff_a * load_root, e.coeff_b * load_root, p.friction * normal,
                      p.shear_modulus, e.c11, e.c22, e.c23);
    let creep = creep_forces(pt, e.shape, xi, eta, phi);
    return vec4<f32>(normal, creep);
}

fn wheelset_contact(p: Params, i: u32, x: ptr<function, State>) -> WheelsetContact {
    let w = WHEELSET_0 + WHEELSET_STRIDE * i;
    let x_dot = (*x)[N_DOF + w];
    let y = (*x)[w + WS_Y];
    let y_dot = (*x)[N_DOF + w + WS_Y];
    let z = (*x)[w + WS_Z];
    let roll = (*x)[w + WS_ROLL];
    let roll_dot = (*x)[N_DOF + w + WS_ROLL];
    let yaw = (*x)[w + WS_YAW];
    let yaw_dot = (*x)[N_DOF + w + WS_YAW];
    let track = TRACK_LATERAL_0 + i;
    let y_rel = y - (*x)[track];
    let y_rel_dot = y_dot - (*x)[N_DOF + track];
    let sample = table_sample(y_rel, yaw);
    var out: WheelsetContact;
    out.force = vec3<f32>(0.0);
    out.roll_moment = 0.0;
    out.yaw_moment = 0.0;
    for (var j = 0u; j < 2u; j++) {
        let e = sample.wheels[j];
        let sigma = side_sign(j);
        let rail_z = (*x)[RAIL_VERTICAL_0 + 2u * i + j];
        let r = wheel_force(p, e, sample, sigma, rail_z, z, roll, x_dot, yaw, yaw_dot,
                            y_rel_dot, roll_dot);
        let normal = r.x;
        let s = sin(e.contact_angle);
        let c = cos(e.contact_angle);
        // Contact frame: normal n = (0, -σ s, c), lateral t = (0, c, σ s).
        let fx = r.y;
        let fy = r.z * c - sigma * normal * s;
        let fz = r.z * sigma * s + normal * c;
        out.force = vec3<f32>(out.force.x + fx, out.force.y + fy, out.force.z + fz);
        out.roll_moment = out.roll_moment + (sigma * e.arm * fz + e.rolling_radius * fy);
        out.yaw_moment = out.yaw_moment + (e.lead * fy - sigma * e.arm * fx + c * r.w);
        out.wheels[j] = WheelForce(normal, fx, fy, fz, e.contact_angle);
    }
    return out;
}

// Suspension force of one axlebox spring-damper on the wheelset (wheelset frame).
fn axlebox_force(p: Params, x: ptr<function, State>, w: u32, xi: f32, alpha: f32,
                 sb: f32) -> vec3<f32> {
    let h = p.body_height;
    let body_yaw_rel = (*x)[BODY_YAW] - alpha;
    let db0 = -h * (*x)[BODY_PITCH] - sb * body_yaw_rel;
    let db1 = (*x)[BODY_Y] + xi * (*x)[BODY_YAW] + h * (*x)[BODY_ROLL] - 0.5 * p.curvature * xi * xi;
    let db2 = (*x)[BODY_Z] + sb * (*x)[BODY_ROLL] - xi * (*x)[BODY_PITCH];
    let vb0 = -h * (*x)[N_DOF + BODY_PITCH] - sb * (*x)[N_DOF + BODY_YAW];
    let vb1 = (*x)[N_DOF + BODY_Y] + xi * (*x)[N_DOF + BODY_YAW] + h * (*x)[N_DOF + BODY_ROLL];
    let vb2 = (*x)[N_DOF + BODY_Z] + sb * (*x)[N_DOF + BODY_ROLL] - xi * (*x)[N_DOF + BODY_PITCH];
    let dw0 = (*x)[w] - sb * (*x)[w + WS_YAW];
    let dw1 = (*x)[w + WS_Y];
    let dw2 = (*x)[w + WS_Z] + sb * (*x)[w + WS_ROLL];
    let vw0 = (*x)[N_DOF + w] - sb * (*x)[N_DOF + w + WS_YAW];
    let vw1 = (*x)[N_DOF + w + WS_Y];
    let vw2 = (*x)[N_DOF + w + WS_Z] + sb * (*x)[N_DOF + w + WS_ROLL];
    return vec3<f32>(
        p.k_primary[0] * (db0 - dw0) + p.c_primary[0] * (vb0 - vw0),
        p.k_primary[1] * (db1 - dw1) + p.c_primary[1] * (vb1 - vw1),
        p.k_primary[2] * (db2 - dw2) + p.c_primary[2] * (vb2 - vw2));
}

// Time derivative of the state (`Model::rhs`).
fn model_rhs(p: Params, x: ptr<function, State>) -> State {
    var dx: State;
    for (var k = 0u; k < N_DOF; k++) {
        dx[k] = (*x)[N_DOF + k];
    }
    var body_force = vec3<f32>(0.0);
    var body_moment = vec3<f32>(0.0);
    for (var i = 0u; i < 2u; i++) {
        let w = WHEELSET_0 + WHEELSET_STRIDE * i;
        let xi = select(-p.semi_wheelbase, p.semi_wheelbase, i == 0u);
        let alpha = p.curvature * xi;
        var ws_force = vec3<f32>(0.0);
        var ws_roll = 0.0;
        var ws_yaw = 0.0;
        for (var j = 0u; j < 2u; j++) {
            let sb = side_sign(j) * p.spring_semi_spacing;
            let h = p.body_height;
            let f = axlebox_force(p, x, w, xi, alpha, sb);
            ws_force = vec3<f32>(ws_force.x + f.x, ws_force.y + f.y, ws_force.z + f.z);
            ws_roll = ws_roll + sb * f.z;
            ws_yaw = ws_yaw - sb * f.x;
            let sa = sin(alpha);
            let ca = cos(alpha);
            let fb = vec3<f32>(-(f.x * ca - f.y * sa), -(f.x * sa + f.y * ca), -f.z);
            body_force = vec3<f32>(body_force.x + fb.x, body_force.y + fb.y,
                                   body_force.z + fb.z);
            body_moment = vec3<f32>(
                body_moment.x + (sb * fb.z + h * fb.y),
                body_moment.y + (-h * fb.x - xi * fb.z),
                body_moment.z + (xi * fb.y - sb * fb.x));
        }
        let contact = wheelset_contact(p, i, x);
        let m = p.wheelset_mass;
        let omega = p.frame_yaw_rate;
        let gyro = p.wheelset_spin_inertia * p.spin;
        let v_x = (*x)[N_DOF + w];
        let v_y = (*x)[N_DOF + w + WS_Y];
        dx[N_DOF + w] = (ws_force.x + contact.force.x + 2.0 * m * omega * v_y) / m;
        dx[N_DOF + w + WS_Y] = (ws_force.y + contact.force.y + m * p.lateral_acceleration
            - 2.0 * m * omega * v_x + m * omega * omega * (*x)[w + WS_Y]) / m;
        dx[N_DOF + w + WS_Z] = (ws_force.z + contact.force.z - m * p.normal_acceleration) / m;
        dx[N_DOF + w + WS_ROLL] = (ws_roll + contact.roll_moment
            + gyro * ((*x)[N_DOF + w + WS_YAW] + omega)) / p.wheelset_roll_inertia;
        dx[N_DOF + w + WS_YAW] = (ws_yaw + contact.yaw_moment - gyro * (*x)[N_DOF + w + WS_ROLL])
            / p.wheelset_yaw_inertia;
        // Track: the lateral mass takes both wheels' lateral forces, each rail mass its
        // wheel's vertical force.
        let t = TRACK_LATERAL_0 + i;
        let lateral_load = contact.wheels[0].fy + contact.wheels[1].fy;
        dx[N_DOF + t] = (-p.track_lateral_stiffness * (*x)[t]
            - p.track_lateral_damping * (*x)[N_DOF + t] - lateral_load) / p.track_lateral_mass;
        for (var j = 0u; j < 2u; j++) {
            let r = RAIL_VERTICAL_0 + 2u * i + j;
            dx[N_DOF + r] = (-p.rail_stiffness * (*x)[r] - p.rail_damping * (*x)[N_DOF + r]
                - contact.wheels[j].fz) / p.rail_mass;
        }
    }
    let mb = p.body_mass;
    let weight_moment = mb * p.normal_acceleration * p.body_height;
    let fyr = p.frame_yaw_rate;
    dx[N_DOF + BODY_Y] = (body_force.y + mb * p.lateral_acceleration + mb * fyr * fyr * (*x)[BODY_Y]) / mb;
    dx[N_DOF + BODY_Z] = (body_force.z - mb * p.normal_acceleration) / mb;
    dx[N_DOF + BODY_ROLL] = (body_moment.x + weight_moment * (*x)[BODY_ROLL]) / p.body_roll_inertia;
    dx[N_DOF + BODY_PITCH] = (body_moment.y + weight_moment * (*x)[BODY_PITCH]) / p.body_pitch_inertia;
    dx[N_DOF + BODY_YAW] = body_moment.z / p.body_yaw_inertia;
    return dx;
}
