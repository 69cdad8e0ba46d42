// table.wgsl: bilinear lookup of the flat model contact table (the mirror of
// `ModelTable::sample` in src/model/table.rs). Host wrapper: src/gpu/table.rs. `TableInfo`
// (`GpuTableInfo`) and `ENTRY_FIELDS`, `WHEEL_FIELDS`, `SHAPE_BASE` come from the generated
// prelude (src/gpu/prelude.rs).
//
// The batch's tables lie one after the other in `table_data`, table k's grid and start in
// `table_infos[k]`; an entry point sets `table_info` to its case's table before it samples.
//
// The table is `ENTRY_FIELDS` f32 per (yaw, y_rel) entry, yaw-major: roll, height shift,
// then both wheels (rolling radius, contact angle, arm, lead, approach, coeff_a, coeff_b,
// c11, c22, c23, then the patch shape: paraboloid, bound, offset, 17 length and 17
// own-creepage samples;
// `PatchShape` of fastsim.wgsl, the stage before this one), the two wheels' blends, then
// `MAX_PIECES` pieces per wheel in the wheel's layout (`approach` holding the share of the
// wheel's normal force).

@group(0) @binding(0) var<storage, read> table_data: array<f32>;
@group(0) @binding(1) var<storage, read> table_infos: array<TableInfo>;
// The table of the invocation's case (`use_case_model` in model.wgsl sets it).
var<private> table_info: TableInfo;

struct WheelEntry {
    rolling_radius: f32,
    contact_angle: f32,
    arm: f32,
    lead: f32,
    approach: f32,
    coeff_a: f32,
    coeff_b: f32,
    c11: f32,
    c22: f32,
    c23: f32,
    shape: PatchShape,
}

struct TableCell {
    index: u32,
    frac: f32,
}

// Cell index and fraction of `t` on a uniform grid (clamped; the last cell for the end).
fn table_cell(t: f32, start: f32, step: f32, count: u32) -> TableCell {
    if (count < 2u) {
        return TableCell(0u, 0.0);
    }
    let u = min(max((t - start) / step, 0.0), f32(count - 1u));
    let i = min(u32(floor(u)), count - 2u);
    return TableCell(i, u - f32(i));
}

struct TableWeights {
    e00: u32,
    e01: u32,
    e10: u32,
    e11: u32,
    w00: f32,
    w01: f32,
    w10: f32,
    w11: f32,
}

struct TableSample {
    roll: f32,
    z_shift: f32,
    wheels: array<WheelEntry, 2>,
    // Per wheel, how far its forces are its pieces' (its patches, each its own contact).
    blend: array<f32, 2>,
    // The corners and weights, for the pieces (`table_piece`).
    cell: TableWeights,
}

fn table_field(c: TableWeights, f: u32) -> f32 {
    return table_data[c.e00 + f] * c.w00 + table_data[c.e01 + f] * c.w01
        + table_data[c.e10 + f] * c.w10 + table_data[c.e11 + f] * c.w11;
}

// The shape's fields, each interpolated; built from constant-index elements, as fs_strip
// reads them (no private array indexed dynamically: see fs_strip).
fn table_shape(c: TableWeights, base: u32) -> PatchShape {
    let length = array<f32, FS_SHAPE_SAMPLES>(
        table_field(c, base + 3u),
        table_field(c, base + 4u),
        table_field(c, base + 5u),
        table_field(c, base + 6u),
        table_field(c, base + 7u),
        table_field(c, base + 8u),
        table_field(c, base + 9u),
        table_field(c, base + 10u),
        table_field(c, base + 11u),
        table_field(c, base + 12u),
        table_field(c, base + 13u),
        table_field(c, base + 14u),
        table_field(c, base + 15u),
        table_field(c, base + 16u),
        table_field(c, base + 17u),
        table_field(c, base + 18u),
        table_field(c, base + 19u),
    );
    let creep = array<f32, FS_SHAPE_SAMPLES>(
        table_field(c, base + 20u),
        table_field(c, base + 21u),
        table_field(c, base + 22u),
        table_field(c, base + 23u),
        table_field(c, base + 24u),
        table_field(c, base + 25u),
        table_field(c, base + 26u),
        table_field(c, base + 27u),
        table_field(c, base + 28u),
        table_field(c, base + 29u),
        table_field(c, base + 30u),
        table_field(c, base + 31u),
        table_field(c, base + 32u),
        table_field(c, base + 33u),
        table_field(c, base + 34u),
        table_field(c, base + 35u),
        table_field(c, base + 36u),
    );
    return PatchShape(table_field(c, base), table_field(c, base + 1u),
                      table_field(c, base + 2u), length, creep);
}

fn table_wheel(c: TableWeights, base: u32) -> WheelEntry {
    return WheelEntry(
        table_field(c, base),
        table_field(c, base + 1u),
        table_field(c, base + 2u),
        table_field(c, base + 3u),
        table_field(c, base + 4u),
        table_field(c, base + 5u),
        table_field(c, base + 6u),
        table_field(c, base + 7u),
        table_field(c, base + 8u),
        table_field(c, base + 9u),
        table_shape(c, base + SHAPE_BASE),
    );
}

// Piece `k` of wheel `j` (its `approach` is the piece's share of the wheel's normal force),
// interpolated at the sample's cell.
fn table_piece(c: TableWeights, j: u32, k: u32) -> WheelEntry {
    return table_wheel(c, PIECE_BASE + (j * MAX_PIECES + k) * WHEEL_FIELDS);
}

// Bilinear interpolation at (`y_rel`, `yaw`), clamped to the grid.
fn table_sample(y_rel: f32, yaw: f32) -> TableSample {
    let info = table_info;
    let cy = table_cell(y_rel, info.y_min, info.y_step, info.y_count);
    let ck = table_cell(yaw, info.yaw_min, info.yaw_step, info.yaw_count);
    let k = ck.index;
    let k1 = min(k + 1u, info.yaw_count - 1u);
    let i = cy.index;
    let fy = cy.frac;
    let fk = ck.frac;
    let base = info.data_base;
    let c = TableWeights(
        base + (k * info.y_count + i) * ENTRY_FIELDS,
        base + (k * info.y_count + i + 1u) * ENTRY_FIELDS,
        base + (k1 * info.y_count + i) * ENTRY_FIELDS,
        base + (k1 * info.y_count + i + 1u) * ENTRY_FIELDS,
        (1.0 - fk) * (1.0 - fy),
        (1.0 - fk) * fy,
        fk * (1.0 - fy),
        fk * fy,
    );
    return TableSample(
        table_field(c, 0u),
        table_field(c, 1u),
        array<WheelEntry, 2>(table_wheel(c, 2u), table_wheel(c, 2u + WHEEL_FIELDS)),
        array<f32, 2>(table_field(c, BLEND_BASE), table_field(c, BLEND_BASE + 1u)),
        c,
    );
}
