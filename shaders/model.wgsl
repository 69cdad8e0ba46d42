// model.wgsl: the right-hand side of the vehicle-track model in f32 over any vehicle
// layout, the twin of `Model::rhs` (src/model/forces.rs) with the suspension of
// src/model/suspension.rs: same state order (src/model/layout.rs), same operations in the
// same order. One kernel for every layout: the layouts of a batch are read from the storage
// buffers below, each layout's bodies, elements, points and wheelsets one run of each array
// (its start in its `LayoutInfo`); an entry point sets `layout_info` (and the table's
// `table_info`) to its case's with `use_case_model` before the model runs. Uses table.wgsl,
// hertz.wgsl and fastsim.wgsl.
// Host wrapper: src/gpu/model.rs. The structs and constants shared with the host
// (`Params` = `model::Params<f32>`, `Body`, `Element`, `WheelsetSlot` of
// src/model/layout.rs, `LayoutInfo` = `GpuLayoutInfo`, `FrameTurn` = `GpuTurn`, `State`,
// `ABSENT`, `LAW_*`, `MAX_BODIES`) come from the generated prelude (src/gpu/prelude.rs).

// Each layout's counts, observed state index, series indices and starts in the arrays.
@group(0) @binding(10) var<storage, read> layout_infos: array<LayoutInfo>;
@group(0) @binding(11) var<storage, read> layout_bodies: array<Body>;
@group(0) @binding(12) var<storage, read> layout_elements: array<Element>;
// [deflection, force] of the piecewise elements' tables.
@group(0) @binding(13) var<storage, read> layout_points: array<array<f32, 2>>;
@group(0) @binding(14) var<storage, read> layout_wheelsets: array<WheelsetSlot>;
// The cases' element frame turns: each case's `layout_info.elements` from its `turn_base`.
@group(0) @binding(15) var<storage, read> case_turns: array<FrameTurn>;

// The layout of the invocation's case.
var<private> layout_info: LayoutInfo;

// The case's layout and table for the model below (`layout_index`, `table_index` of its
// `CaseParams`).
fn use_case_model(layout_index: u32, table_index: u32) {
    layout_info = layout_infos[layout_index];
    table_info = table_infos[table_index];
}

// Body, element, piecewise point and wheelset slot `k` of the case's layout.
fn layout_body(k: u32) -> Body {
    return layout_bodies[layout_info.body_base + k];
}

fn layout_element(k: u32) -> Element {
    return layout_elements[layout_info.element_base + k];
}

fn layout_point(k: u32) -> array<f32, 2> {
    return layout_points[layout_info.point_base + k];
}

fn layout_wheelset(k: u32) -> WheelsetSlot {
    return layout_wheelsets[layout_info.wheelset_base + k];
}

// Force and moment on every body (6 per body: force x, y, z, moment x, y, z), in the
// body's own frame.
alias Wrenches = array<f32, WRENCH_FIELDS>;

// Full-state entry `i`, zero where the coordinate is absent (`coordinate`).
fn state_at(x: ptr<function, State>, i: u32) -> f32 {
    if (i == ABSENT) {
        return 0.0;
    }
    return (*x)[i];
}

// Rate of coordinate `i` (q̇ entry), zero where it is absent.
fn state_rate(x: ptr<function, State>, i: u32) -> f32 {
    if (i == ABSENT) {
        return 0.0;
    }
    return (*x)[layout_info.n_dof + i];
}

// Component `d` (0 x, 1 y, 2 z) of `v`, without an indexed access.
fn component(v: vec3<f32>, d: u32) -> f32 {
    return select(select(v.x, v.y, d == 1u), v.z, d == 2u);
}

// The vector with `value` in component `d` and zeros elsewhere (`f[d] = value`).
fn along(d: u32, value: f32) -> vec3<f32> {
    return vec3<f32>(select(0.0, value, d == 0u), select(0.0, value, d == 1u),
                     select(0.0, value, d == 2u));
}

fn lever(p: array<f32, 3>) -> vec3<f32> {
    return vec3<f32>(p[0], p[1], p[2]);
}

// Displacement and velocity of a point of a body in the element's frame.
struct PointMotion {
    u: vec3<f32>,
    du: vec3<f32>,
}

// `point_motion`: the point at lever `p` of body `b`.
fn point_motion(b: Body, p: vec3<f32>, curvature: f32, x: ptr<function, State>) -> PointMotion {
    let qx = state_at(x, b.dof[0]);
    let qy = state_at(x, b.dof[1]);
    let qz = state_at(x, b.dof[2]);
    let roll = state_at(x, b.dof[3]);
    let pitch = state_at(x, b.dof[4]);
    let yaw = state_at(x, b.dof[5]);
    let turn = curvature * p.x;
    let u = vec3<f32>(
        qx + pitch * p.z - (yaw - turn) * p.y,
        qy + yaw * p.x - roll * p.z - 0.5 * curvature * p.x * p.x,
        qz + roll * p.y - pitch * p.x);
    let vx = state_rate(x, b.dof[0]);
    let vy = state_rate(x, b.dof[1]);
    let vz = state_rate(x, b.dof[2]);
    let vroll = state_rate(x, b.dof[3]);
    let vpitch = state_rate(x, b.dof[4]);
    let vyaw = state_rate(x, b.dof[5]);
    let du = vec3<f32>(
        vx + vpitch * p.z - vyaw * p.y,
        vy + vyaw * p.x - vroll * p.z,
        vz + vroll * p.y - vpitch * p.x);
    return PointMotion(u, du);
}

// `piecewise`: the force of the table of `count` points from `first` at deflection `u`,
// continued with its end slopes.
fn piecewise(first: u32, count: u32, u: f32) -> f32 {
    var k = 0u;
    while (k + 2u < count && u > layout_point(first + k + 1u)[0]) {
        k++;
    }
    let a = layout_point(first + k);
    let b = layout_point(first + k + 1u);
    return a[1] + (b[1] - a[1]) * (u - a[0]) / (b[0] - a[0]);
}

// The force of one element on body B and its stroke rate (series damper).
struct ElementForce {
    f: vec3<f32>,
    stroke_rate: f32,
}

// `element_force`: the law of element `e` for relative motion `u`, `du` in state `x`.
fn element_force(e: Element, u: vec3<f32>, du: vec3<f32>, x: ptr<function, State>)
    -> ElementForce {
    let d = e.direction;
    var out = ElementForce(vec3<f32>(0.0), 0.0);
    if (e.law == LAW_SERIES_DAMPER) {
        let force = e.stiffness[0] * (component(u, d) - state_at(x, e.stroke));
        out.stroke_rate = force / e.damping[0];
        out.f = along(d, force);
    } else if (e.law == LAW_BUMP_STOP) {
        let k = e.stiffness[0];
        let gap = e.clearance;
        let ud = component(u, d);
        var force = 0.0;
        if (ud > gap) {
            force = k * (ud - gap);
        } else if (ud < -gap) {
            force = k * (ud + gap);
        }
        out.f = along(d, force);
    } else if (e.law == LAW_PIECEWISE) {
        out.f = along(d, piecewise(e.points[0], e.points[1], component(u, d)));
    } else {
        out.f = vec3<f32>(
            e.stiffness[0] * u.x + e.damping[0] * du.x,
            e.stiffness[1] * u.y + e.damping[1] * du.y,
            e.stiffness[2] * u.z + e.damping[2] * du.z);
    }
    return out;
}

// `v`, kept from being regrouped with the sum it is added to: a driver may evaluate
// `w + (a - b)` as `(w + a) - b` (lavapipe, Mesa 22.3, did, for every moment term: WGSL
// arithmetic carries no "exact" mark); a select on a condition known only at run time
// (always true) is no sum to regroup. The CPU adds each term whole.
fn whole(v: f32) -> f32 {
    return select(0.0, v, layout_info.n_state != 0u);
}

// `apply`: adds force `f` (element frame) at lever `p` to body `body`'s wrench, turned by
// (`s`, `c`) into the body's frame.
fn apply_force(w: ptr<function, Wrenches>, body: u32, p: vec3<f32>, f: vec3<f32>, s: f32,
               c: f32) {
    let force = vec3<f32>(f.x * c - f.y * s, f.x * s + f.y * c, f.z);
    let o = 6u * body;
    (*w)[o] = (*w)[o] + force.x;
    (*w)[o + 1u] = (*w)[o + 1u] + force.y;
    (*w)[o + 2u] = (*w)[o + 2u] + force.z;
    (*w)[o + 3u] = (*w)[o + 3u] + whole(p.y * force.z - p.z * force.y);
    (*w)[o + 4u] = (*w)[o + 4u] + whole(p.z * force.x - p.x * force.z);
    (*w)[o + 5u] = (*w)[o + 5u] + whole(p.x * force.y - p.y * force.x);
}

// `add_suspension`: every element's force and moment on its two bodies into `w`, and each
// series damper's stroke rate into `dx`; the case's frame turns from `turn_base`.
fn add_suspension(p: Params, turn_base: u32, x: ptr<function, State>,
                  w: ptr<function, Wrenches>, dx: ptr<function, State>) {
    for (var k = 0u; k < layout_info.elements; k++) {
        let e = layout_element(k);
        let turn = case_turns[turn_base + k];
        let la = lever(e.lever_a);
        let lb = lever(e.lever_b);
        let ma = point_motion(layout_body(e.body[0]), la, p.curvature, x);
        let mb = point_motion(layout_body(e.body[1]), lb, p.curvature, x);
        let u = vec3<f32>(ma.u.x - mb.u.x, ma.u.y - mb.u.y, ma.u.z - mb.u.z);
        let du = vec3<f32>(ma.du.x - mb.du.x, ma.du.y - mb.du.y, ma.du.z - mb.du.z);
        let r = element_force(e, u, du, x);
        if (e.stroke != ABSENT) {
            (*dx)[e.stroke] = r.stroke_rate;
        }
        apply_force(w, e.body[1], lb, r.f, turn.sin_b, turn.cos_b);
        apply_force(w, e.body[0], la, vec3<f32>(-r.f.x, -r.f.y, -r.f.z), turn.sin_a,
                    turn.cos_a);
    }
}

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

// The motion of a wheelset the creepages are formed from.
struct ContactMotion {
    x_dot: f32,
    yaw: f32,
    yaw_dot: f32,
    y_rel_dot: f32,
    roll_dot: f32,
}

// One contact's creep forces (fx, fy, mz) at entry `e` carrying `normal` (`contact_input`
// and the kernel call).
fn contact_creep(p: Params, e: WheelEntry, normal: f32, sigma: f32, m: ContactMotion)
    -> vec3<f32> {
    let s = sin(e.contact_angle);
    let c = cos(e.contact_angle);
    let xi = (m.x_dot - sigma * e.arm * m.yaw_dot) / p.speed + (p.r0 - e.rolling_radius) / p.r0
        - sigma * e.arm * p.curvature;
    let eta = ((m.y_rel_dot + e.rolling_radius * m.roll_dot) / p.speed - m.yaw) / c;
    let phi = -sigma * s / p.r0 + (m.yaw_dot / p.speed + p.curvature) * c;
    let load_root = cube_root(normal);
    let pt = Patch(e.coeff_a * load_root, e.coeff_b * load_root, p.friction * normal,
                      p.shear_modulus, e.c11, e.c22, e.c23);
    return creep_forces(pt, e.shape, xi, eta, phi);
}

// What one contact adds to its wheelset (`ContactAction`): force in the track frame, roll
// and yaw moments about the wheelset centre.
struct ContactAction {
    force: vec3<f32>,
    roll_moment: f32,
    yaw_moment: f32,
}

fn contact_action(e: WheelEntry, normal: f32, sigma: f32, creep: vec3<f32>) -> ContactAction {
    let s = sin(e.contact_angle);
    let c = cos(e.contact_angle);
    // Contact frame: normal n = (0, -σ s, c), lateral t = (0, c, σ s).
    let fx = creep.x;
    let fy = creep.y * c - sigma * normal * s;
    let fz = creep.y * sigma * s + normal * c;
    return ContactAction(vec3<f32>(fx, fy, fz), sigma * e.arm * fz + e.rolling_radius * fy,
                         e.lead * fy - sigma * e.arm * fx + c * creep.z);
}

// `a` plus `o` (`ContactAction::add`).
fn add_actions(a: ContactAction, o: ContactAction) -> ContactAction {
    return ContactAction(
        vec3<f32>(a.force.x + o.force.x, a.force.y + o.force.y, a.force.z + o.force.z),
        a.roll_moment + whole(o.roll_moment), a.yaw_moment + whole(o.yaw_moment));
}

// `(1 - b)` of action `a` and `b` of action `o` (`ContactAction::blend`).
fn blend_actions(a: ContactAction, o: ContactAction, b: f32) -> ContactAction {
    let keep = 1.0 - b;
    return ContactAction(
        vec3<f32>(a.force.x * keep + whole(o.force.x * b), a.force.y * keep + whole(o.force.y * b),
                  a.force.z * keep + whole(o.force.z * b)),
        a.roll_moment * keep + whole(o.roll_moment * b),
        a.yaw_moment * keep + whole(o.yaw_moment * b));
}

// The contact forces of wheelset `i` (`contacts_of` for one wheelset: its wheels' creep
// forces are bitwise those of the CPU's batched kernel call).
fn wheelset_contact(p: Params, i: u32, x: ptr<function, State>) -> WheelsetContact {
    let slot = layout_wheelset(i);
    let b = layout_body(slot.body);
    let z = state_at(x, b.dof[2]);
    let roll = state_at(x, b.dof[3]);
    let y = state_at(x, b.dof[1]);
    let m = ContactMotion(state_rate(x, b.dof[0]), state_at(x, b.dof[5]),
                          state_rate(x, b.dof[5]),
                          state_rate(x, b.dof[1]) - state_rate(x, slot.track_lateral),
                          state_rate(x, b.dof[3]));
    let y_rel = y - state_at(x, slot.track_lateral);
    let rails = array<f32, 2>(state_at(x, slot.rail[0]), state_at(x, slot.rail[1]));
    let sample = table_sample(y_rel, m.yaw);
    var out: WheelsetContact;
    out.force = vec3<f32>(0.0);
    out.roll_moment = 0.0;
    out.yaw_moment = 0.0;
    for (var j = 0u; j < 2u; j++) {
        let e = sample.wheels[j];
        let sigma = side_sign(j);
        let rail_z = select(rails[1], rails[0], j == 0u);
        // Vertical interpenetration relative to the rigid-contact pose, then along the
        // normal (`wheel_input`).
        let gap_closure = sample.z_shift + sigma * e.arm * sample.roll + rail_z
            - whole(z + sigma * e.arm * roll);
        let normal = load_from_approach(e.approach, gap_closure * cos(e.contact_angle));
        // The wheel's one contact, then (where its blend is above zero) its pieces, summed
        // (`pieces_action`): one kernel call site for all, so the kernel is compiled once.
        let blend = sample.blend[j];
        let count = select(1u, 1u + MAX_PIECES, blend > 0.0);
        var own: ContactAction;
        var pieces: ContactAction;
        for (var c = 0u; c < count; c++) {
            var ce = e;
            var cn = normal;
            if (c > 0u) {
                ce = table_piece(sample.cell, j, c - 1u);
                cn = ce.approach * normal;
            }
            let a = contact_action(ce, cn, sigma, contact_creep(p, ce, cn, sigma, m));
            if (c == 0u) {
                own = a;
            } else if (c == 1u) {
                pieces = a;
            } else {
                pieces = add_actions(pieces, a);
            }
        }
        var act = own;
        if (blend > 0.0) {
            act = blend_actions(own, pieces, blend);
        }
        out.force = vec3<f32>(out.force.x + act.force.x, out.force.y + act.force.y,
                              out.force.z + act.force.z);
        out.roll_moment = out.roll_moment + whole(act.roll_moment);
        out.yaw_moment = out.yaw_moment + whole(act.yaw_moment);
        out.wheels[j] = WheelForce(normal, act.force.x, act.force.y, act.force.z,
                                   e.contact_angle);
    }
    return out;
}

// One wheel's creep forces (fx, fy) under the conical-wheel law (`ConicalLaw::wheel`).
fn conical_wheel(law: ConicalLaw, sigma: f32, speed: f32, y: f32, yaw: f32, x_dot: f32,
                 y_dot: f32, yaw_dot: f32) -> vec2<f32> {
    let xi_x = (x_dot - sigma * law.semi_distance * yaw_dot) / speed
        - sigma * law.conicity * y / law.rolling_radius;
    let xi_y = y_dot / speed - yaw;
    let nx = xi_x / law.normalisers[0];
    let ny = xi_y / law.normalisers[1];
    let resultant = sqrt(whole(nx * nx) + whole(ny * ny));
    if resultant == 0.0 {
        return vec2<f32>(0.0, 0.0);
    }
    let u = law.scale * resultant / law.saturation;
    var ratio = 1.0;
    if u < 3.0 {
        ratio = whole(u - whole(u * u / 3.0)) + whole(u * u * u / 27.0);
    }
    let per_creepage = law.saturation * ratio / resultant;
    return vec2<f32>(-per_creepage * nx, -per_creepage * ny);
}

// The flange's lateral force on a wheelset at lateral shift `y` (`ConicalLaw::flange`).
fn conical_flange(law: ConicalLaw, y: f32) -> f32 {
    let d = law.flange_clearance;
    if y > d {
        return -law.flange_stiffness * (y - d);
    }
    if y < -d {
        return -law.flange_stiffness * (y + d);
    }
    return 0.0;
}

// Wheelset `i`'s contact under the conical-wheel law (`Model::conical_contact`): both
// wheels' creep forces, the flange force on the wheel whose flange touches.
fn conical_contact(p: Params, i: u32, x: ptr<function, State>) -> WheelsetContact {
    let law = layout_info.conical;
    let slot = layout_wheelset(i);
    let b = layout_body(slot.body);
    let y_rel = state_at(x, b.dof[1]) - state_at(x, slot.track_lateral);
    let x_dot = state_rate(x, b.dof[0]);
    let y_rel_dot = state_rate(x, b.dof[1]) - state_rate(x, slot.track_lateral);
    let yaw = state_at(x, b.dof[5]);
    let yaw_dot = state_rate(x, b.dof[5]);
    let flange = conical_flange(law, y_rel);
    let normal = law.saturation / p.friction;
    let angle = atan(law.conicity);
    var out: WheelsetContact;
    out.force = vec3<f32>(0.0);
    out.roll_moment = 0.0;
    out.yaw_moment = 0.0;
    for (var j = 0u; j < 2u; j++) {
        let sigma = side_sign(j);
        let w = conical_wheel(law, sigma, p.speed, y_rel, yaw, x_dot, y_rel_dot, yaw_dot);
        let touching = (j == 1u && y_rel > law.flange_clearance)
            || (j == 0u && y_rel < -law.flange_clearance);
        let fy = select(w.y, w.y + flange, touching);
        out.force = vec3<f32>(out.force.x + w.x, out.force.y + fy, out.force.z);
        out.yaw_moment = out.yaw_moment - whole(sigma * law.semi_distance * w.x);
        out.wheels[j] = WheelForce(normal, w.x, fy, normal, angle);
    }
    return out;
}

// Wheelset `i`'s contact under the vehicle's law.
fn contact_of(p: Params, i: u32, x: ptr<function, State>) -> WheelsetContact {
    if layout_info.law == 1u {
        return conical_contact(p, i, x);
    }
    return wheelset_contact(p, i, x);
}

// Time derivative of the state `x` into `dx` (`Model::rhs`); the case's frame turns start at
// `turn_base` in `case_turns`.
fn model_rhs(p: Params, turn_base: u32, x: ptr<function, State>, dx: ptr<function, State>) {
    let n = layout_info.n_dof;
    for (var k = 0u; k < n; k++) {
        (*dx)[k] = (*x)[n + k];
    }
    var w: Wrenches;
    add_suspension(p, turn_base, x, &w, dx);
    let omega = p.frame_yaw_rate;
    for (var i = 0u; i < layout_info.wheelsets; i++) {
        let slot = layout_wheelset(i);
        let contact = contact_of(p, i, x);
        let o = 6u * slot.body;
        w[o] = w[o] + contact.force.x;
        w[o + 1u] = w[o + 1u] + contact.force.y;
        w[o + 2u] = w[o + 2u] + contact.force.z;
        w[o + 3u] = w[o + 3u] + contact.roll_moment;
        w[o + 5u] = w[o + 5u] + contact.yaw_moment;
        // Track: the lateral mass takes both wheels' lateral contact forces, each rail mass
        // its wheel's vertical force.
        let t = slot.track_lateral;
        if (t != ABSENT) {
            let lateral_load = contact.wheels[0].fy + contact.wheels[1].fy;
            (*dx)[n + t] = (-p.track_lateral_stiffness * (*x)[t]
                - p.track_lateral_damping * (*x)[n + t] - lateral_load) / p.track_lateral_mass;
        }
        let r0 = slot.rail[0];
        if (r0 != ABSENT) {
            (*dx)[n + r0] = (-p.rail_stiffness * (*x)[r0] - p.rail_damping * (*x)[n + r0]
                - contact.wheels[0].fz) / p.rail_mass;
        }
        let r1 = slot.rail[1];
        if (r1 != ABSENT) {
            (*dx)[n + r1] = (-p.rail_stiffness * (*x)[r1] - p.rail_damping * (*x)[n + r1]
                - contact.wheels[1].fz) / p.rail_mass;
        }
    }
    for (var k = 0u; k < layout_info.bodies; k++) {
        let b = layout_body(k);
        let o = 6u * k;
        let m = b.mass;
        let ix = b.dof[0];
        let iy = b.dof[1];
        let iz = b.dof[2];
        let iroll = b.dof[3];
        let ipitch = b.dof[4];
        let iyaw = b.dof[5];
        if (ix != ABSENT) {
            (*dx)[n + ix] = (w[o] + 2.0 * m * omega * state_rate(x, iy)) / m;
        }
        if (iy != ABSENT) {
            var f = w[o + 1u] + m * p.lateral_acceleration;
            if (ix != ABSENT) {
                f = f - 2.0 * m * omega * (*x)[n + ix];
            }
            (*dx)[n + iy] = (f + m * omega * omega * (*x)[iy]) / m;
        }
        if (iz != ABSENT) {
            (*dx)[n + iz] = (w[o + 2u] - m * p.normal_acceleration) / m;
        }
        if (b.is_wheelset == 1u) {
            let gyro = b.inertia[1] * p.spin;
            if (iroll != ABSENT) {
                (*dx)[n + iroll] = (w[o + 3u] + gyro * (state_rate(x, iyaw) + omega))
                    / b.inertia[0];
            }
            if (iyaw != ABSENT) {
                (*dx)[n + iyaw] = (w[o + 5u] - gyro * state_rate(x, iroll)) / b.inertia[2];
            }
        } else {
            let weight_moment = m * p.normal_acceleration * b.gravity_height;
            if (iroll != ABSENT) {
                (*dx)[n + iroll] = (w[o + 3u] + weight_moment * (*x)[iroll]) / b.inertia[0];
            }
            if (ipitch != ABSENT) {
                (*dx)[n + ipitch] = (w[o + 4u] + weight_moment * (*x)[ipitch])
                    / b.inertia[1];
            }
            if (iyaw != ABSENT) {
                (*dx)[n + iyaw] = w[o + 5u] / b.inertia[2];
            }
        }
    }
}
