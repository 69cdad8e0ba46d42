// fastsim.wgsl: the simplified FASTSIM kernel in f32 on a shaped patch, the twin of
// `contact::simplified::creep_forces_shaped` (src/contact/simplified.rs; its module doc explains
// the grid, the Richardson extrapolation and the dimensionless form). Same operations in
// the same order: the CPU marches the 8 strips as vector lanes and interleaves the fine
// and the coarse march cell by cell; a GPU thread marches each strip to its end, its fine
// and coarse cells interleaved in the same order, which is the same arithmetic; the strip
// contributions are then added in the CPU's order.
// Host wrapper: the probe `probe_creep` (src/gpu/probe.rs); the model calls it. The
// constants shared with src/contact/simplified.rs (`FS_STRIPS`, `FS_COARSE_CELLS`,
// `FS_FINE_CELLS`, their inverses `FS_COARSE_INV`/`FS_FINE_INV`, `FS_MIN_SEMI_AXIS`,
// `FS_SLOPE_CAP`, `FS_SHAPE_SAMPLES`) come from the generated prelude (src/gpu/prelude.rs);
// the structs here never cross a buffer.

struct Patch {
    a: f32,
    b: f32,
    mu_n: f32,
    g: f32,
    c11: f32,
    c22: f32,
    c23: f32,
}

// Smallest normal f32 (`f32::MIN_POSITIVE`).
const FS_TINY: f32 = 1.17549435e-38;
const FS_PI: f32 = 3.141592653589793;

// Gauss-Legendre weights of the 4-point strip rule (A&S table 25.4).
const FS_STRIP_WEIGHTS = array<f32, 4>(
    0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538);
// (1 + node) / 2 of the strip rule, formed in f64 (abstract float) as the CPU does.
const FS_STRIP_FRAC = array<f32, 4>(
    0.5 * (1.0 + 0.8611363115940526),
    0.5 * (1.0 + 0.3399810435848563),
    0.5 * (1.0 - 0.3399810435848563),
    0.5 * (1.0 - 0.8611363115940526));

// Split point in [-1, 1] of a linear slope (see `split_point` in simplified.rs).
fn fs_split_point(num: f32, den: f32, half: f32) -> f32 {
    let dh = den * half;
    return -num * dh / max(max(dh * dh, num * num), FS_TINY);
}

struct FsScaled {
    kx: f32,
    kxi: f32,
    ky: f32,
    ks_y: f32,
    ks_x: f32,
    fill: f32,
    unit: f32,
    a: f32,
    b: f32,
}

fn fs_scaled(pt: Patch, xi: f32, eta: f32, phi: f32) -> FsScaled {
    let a = max(pt.a, FS_MIN_SEMI_AXIS);
    let b = max(pt.b, FS_MIN_SEMI_AXIS);
    let g = pt.g;
    let kx0 = xi * 0.375 * pt.c11 * g;
    let ky0 = eta * 0.375 * pt.c22 * g;
    let ks = phi * 4.0 * pt.c23 * g * sqrt(b / a) / FS_PI;
    let peak = 2.0 * max(pt.mu_n, 0.0) / (FS_PI * a * b);
    let floor_unit = max(1e-6 * g, FS_TINY);
    let unit = max(peak, floor_unit);
    let inv_unit = 1.0 / unit;
    let kx = kx0 * inv_unit;
    let ky = ky0 * inv_unit;
    let ks_y = ks * b * inv_unit;
    let ks_x = ks * a * inv_unit;
    let rate = abs(kx) + abs(ky) + abs(ks_y) + abs(ks_x);
    let cap = FS_SLOPE_CAP / max(rate, FS_SLOPE_CAP);
    let kxi = 0.375 * pt.c11 * g * inv_unit * cap;
    return FsScaled(kx * cap, kxi, ky * cap, ks_y * cap, ks_x * cap, peak * inv_unit, unit, a,
                    b);
}

// One strip: position, half-length, slopes, bound and weight.
struct FsStrip {
    t: f32,
    half: f32,
    slope_x: f32,
    spin_s: f32,
    bound: f32,
    weight: f32,
}

// The shape of a non-elliptic patch (`PatchShape`): paraboloid weight, bound per unit
// half-length, offset of the band's middle, and the strip half-length and own-creepage
// samples at t_k = -1 + k / 8.
struct PatchShape {
    paraboloid: f32,
    bound: f32,
    offset: f32,
    length: array<f32, FS_SHAPE_SAMPLES>,
    creep: array<f32, FS_SHAPE_SAMPLES>,
}

// Hat function of sample k at t: max(0, 1 - |u - k|), u = 8 (t + 1), with `u - k` formed
// as `8 t + (8 - k)` (`shift`; exact product, one rounding), as the CPU forms it. This form
// and `root + root * length` below leave the compiler no sum with a constant to regroup
// (lavapipe regrouped `sqrt(c2) * (1.0 + length)` in some builds and not in others).
fn fs_hat(t: f32, shift: f32) -> f32 {
    let d = t * 8.0 + shift;
    return max(1.0 - max(d, -d), 0.0);
}

// Strip j of the shaped patch (`strips` with `StripLaw for PatchShape`): position t in the
// Gauss group on its side of the split, half-length and own creepage from the shape's
// samples (linear interpolation as a sum of hats, `fs_hat`), the peak bound; `kx` is the
// longitudinal slope at the band's middle.
fn fs_strip(k: FsScaled, shape: PatchShape, kx: f32, j: u32, t_split: f32) -> FsStrip {
    // Upper group (j < 4): [t_split, 1]; lower group: [-1, t_split].
    let upper = j < 4u;
    let lo = select(-1.0, t_split, upper);
    let len = select(t_split + 1.0, 1.0 - t_split, upper);
    let weight = 0.5 * FS_STRIP_WEIGHTS[j % 4u];
    let t = lo + len * FS_STRIP_FRAC[j % 4u];
    let c2 = max(1.0 - t * t, 0.0);
    let position = t + shape.offset;
    // The 17 samples written out with constant indices: read through a loop index, the
    // array (a function argument) is spilled to private memory, and there lavapipe mixed
    // up the invocations of a batch (one case's result then depended on the other cases
    // in its dispatch; `batch_split_into_chunks_equals_one_chunk_per_case`).
    var length = 0.0;
    var creep = 0.0;
    var hat = 0.0;
    hat = fs_hat(t, 8.0);
    length = length + shape.length[0] * hat;
    creep = creep + shape.creep[0] * hat;
    hat = fs_hat(t, 7.0);
    length = length + shape.length[1] * hat;
    creep = creep + shape.creep[1] * hat;
    hat = fs_hat(t, 6.0);
    length = length + shape.length[2] * hat;
    creep = creep + shape.creep[2] * hat;
    hat = fs_hat(t, 5.0);
    length = length + shape.length[3] * hat;
    creep = creep + shape.creep[3] * hat;
    hat = fs_hat(t, 4.0);
    length = length + shape.length[4] * hat;
    creep = creep + shape.creep[4] * hat;
    hat = fs_hat(t, 3.0);
    length = length + shape.length[5] * hat;
    creep = creep + shape.creep[5] * hat;
    hat = fs_hat(t, 2.0);
    length = length + shape.length[6] * hat;
    creep = creep + shape.creep[6] * hat;
    hat = fs_hat(t, 1.0);
    length = length + shape.length[7] * hat;
    creep = creep + shape.creep[7] * hat;
    hat = fs_hat(t, 0.0);
    length = length + shape.length[8] * hat;
    creep = creep + shape.creep[8] * hat;
    hat = fs_hat(t, -1.0);
    length = length + shape.length[9] * hat;
    creep = creep + shape.creep[9] * hat;
    hat = fs_hat(t, -2.0);
    length = length + shape.length[10] * hat;
    creep = creep + shape.creep[10] * hat;
    hat = fs_hat(t, -3.0);
    length = length + shape.length[11] * hat;
    creep = creep + shape.creep[11] * hat;
    hat = fs_hat(t, -4.0);
    length = length + shape.length[12] * hat;
    creep = creep + shape.creep[12] * hat;
    hat = fs_hat(t, -5.0);
    length = length + shape.length[13] * hat;
    creep = creep + shape.creep[13] * hat;
    hat = fs_hat(t, -6.0);
    length = length + shape.length[14] * hat;
    creep = creep + shape.creep[14] * hat;
    hat = fs_hat(t, -7.0);
    length = length + shape.length[15] * hat;
    creep = creep + shape.creep[15] * hat;
    hat = fs_hat(t, -8.0);
    length = length + shape.length[16] * hat;
    creep = creep + shape.creep[16] * hat;
    let root = sqrt(c2);
    let half = root + root * length;
    let peak = shape.paraboloid * c2 + shape.bound * half;
    var slope_x = kx - k.ks_y * t;
    slope_x = slope_x + k.kxi * creep;
    return FsStrip(position, half, slope_x, k.ks_x * half, k.fill * peak, weight * len * half);
}

// Cell i of a march over n cells (`cells` in simplified.rs): centre s, 1 - s^2, the step's
// midpoint and length, formed in f32 from the index exactly as the CPU's table is.
struct FsCell {
    s: f32,
    room: f32,
    mid: f32,
    ds: f32,
}

fn fs_cell(n_cells: u32, inv: f32, i: u32) -> FsCell {
    let n = f32(n_cells);
    let index = f32(i);
    let s = (n - 1.0 - 2.0 * index) * inv;
    var mid = (n - 2.0 * index) * inv;
    var ds = 2.0 * inv;
    if (i == 0u) {
        mid = (2.0 * n - 1.0) * (0.5 * inv);
        ds = inv;
    }
    return FsCell(s, 1.0 - s * s, mid, ds);
}

// One cell of a march on one strip (`march_cell` per lane): the new traction from the last.
fn fs_step(st: FsStrip, ky: f32, cell: FsCell, p: vec2<f32>) -> vec2<f32> {
    let step = st.half * cell.ds;
    let tx = p.x - step * st.slope_x;
    let ty = p.y - step * (ky + st.spin_s * cell.mid);
    let size = sqrt(tx * tx + ty * ty);
    let limit = st.bound * cell.room;
    let f = limit / max(size, max(limit, FS_TINY));
    return vec2<f32>(tx * f, ty * f);
}

// Both marches of one strip, interleaved cell by cell as the CPU interleaves them; returns
// the differences sum_fine - sum_coarse of px, py and s py, accumulated in the CPU's order.
fn fs_marches(st: FsStrip, ky: f32) -> vec3<f32> {
    var fine = vec2<f32>(0.0);
    var coarse = vec2<f32>(0.0);
    var d = vec3<f32>(0.0);
    for (var i = 0u; i < FS_COARSE_CELLS; i++) {
        let c0 = fs_cell(FS_FINE_CELLS, FS_FINE_INV, 2u * i);
        fine = fs_step(st, ky, c0, fine);
        d = vec3<f32>(d.x + fine.x, d.y + fine.y, d.z + c0.s * fine.y);
        let c1 = fs_cell(FS_COARSE_CELLS, FS_COARSE_INV, i);
        coarse = fs_step(st, ky, c1, coarse);
        d = vec3<f32>(d.x - coarse.x, d.y - coarse.y, d.z - c1.s * coarse.y);
        let c2 = fs_cell(FS_FINE_CELLS, FS_FINE_INV, 2u * i + 1u);
        fine = fs_step(st, ky, c2, fine);
        d = vec3<f32>(d.x + fine.x, d.y + fine.y, d.z + c2.s * fine.y);
    }
    return d;
}

// Creep forces (fx, fy, mz) of the rail on the wheel, contact axes, on a patch of shape
// `shape` over the ellipse of `pt` (`creep_forces_shaped`; with the ellipse's shape, paraboloid 1
// and no samples, the elliptic `creep_forces`).
fn creep_forces(pt: Patch, shape: PatchShape, xi: f32, eta: f32, phi: f32) -> vec3<f32> {
    let k = fs_scaled(pt, xi, eta, phi);
    let kx = k.kx - k.ks_y * shape.offset;
    let t_split = fs_split_point(-kx, k.ks_y, 1.0);
    let h = 2.0 * FS_COARSE_INV;
    var fx = 0.0;
    var fy = 0.0;
    var mz = 0.0;
    for (var j = 0u; j < FS_STRIPS; j++) {
        let st = fs_strip(k, shape, kx, j, t_split);
        let diff = fs_marches(st, k.ky);
        let ix = h * diff.x;
        let iy = h * diff.y;
        let isy = h * diff.z;
        fx = fx + st.weight * ix;
        fy = fy + st.weight * iy;
        mz = mz + st.weight * (k.a * st.half * isy - k.b * st.t * ix);
    }
    let force_unit = k.a * k.b * k.unit;
    return vec3<f32>(fx * force_unit, fy * force_unit, mz * force_unit);
}
