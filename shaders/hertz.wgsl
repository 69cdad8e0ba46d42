// hertz.wgsl: the Hertz normal load from the normal approach (the mirror of
// `contact::load_from_approach`), and the cube root of a load (for the semi-axes
// a, b ∝ N^{1/3}). Host wrapper: src/gpu (model.wgsl's `Params`) (it has no buffers of its own).

// N = (δ / c_δ)^{3/2}, zero for δ <= 0 (wheel lift).
fn load_from_approach(coeff_delta: f32, delta: f32) -> f32 {
    let t = max(delta, 0.0) / coeff_delta;
    return t * sqrt(t);
}

// Cube root of x >= 0: WGSL has no cbrt; `pow` (exp2/log2 on most GPUs) refined by one
// Newton step, which brings it to about an ulp of the correctly rounded value.
fn cube_root(x: f32) -> f32 {
    let y = pow(max(x, 0.0), 1.0 / 3.0);
    let refined = y - (y * y * y - x) / (3.0 * y * y);
    return select(refined, 0.0, x <= 0.0);
}
