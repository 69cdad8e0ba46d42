// rk4.wgsl: one classic Runge-Kutta 4 step of the model, the twin of `Rk4::step`
// (src/integrate/rk4.rs): h/2 = h * 0.5 and h/6 = h / 6 formed once, stages
// x + (h/2) k1, x + (h/2) k2, x + h k3, and x += (h/6) (k1 + 2 (k2 + k3) + k4).
// k2 + k3 is formed in place in k2 to keep one array fewer. Uses model.wgsl.
// Host wrapper: src/gpu/run.rs (the step has no buffers of its own).

fn rk4_step(p: Params, x: ptr<function, State>, h: f32) {
    let half_h = h * 0.5;
    let sixth_h = h / 6.0;
    var stage: State;
    var k1 = model_rhs(p, x);
    for (var i = 0u; i < N_STATE; i++) {
        stage[i] = (*x)[i] + half_h * k1[i];
    }
    var k23 = model_rhs(p, &stage);
    for (var i = 0u; i < N_STATE; i++) {
        stage[i] = (*x)[i] + half_h * k23[i];
    }
    var k = model_rhs(p, &stage);
    for (var i = 0u; i < N_STATE; i++) {
        k23[i] = k23[i] + k[i];
        stage[i] = (*x)[i] + h * k[i];
    }
    k = model_rhs(p, &stage);
    for (var i = 0u; i < N_STATE; i++) {
        (*x)[i] = (*x)[i] + sixth_h * (k1[i] + 2.0 * k23[i] + k[i]);
    }
}
