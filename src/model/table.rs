//! The contact tables in the form the right-hand side reads: per (yaw, y_rel) entry the
//! rigid-contact roll and height and, per wheel, rolling radius, contact angle, lateral arm,
//! yaw lead, the patch coefficients (`a, b ∝ N^{1/3}`, approach `δ ∝ N^{2/3}`) and Kalker's
//! coefficients, and the patch's shape for the shaped FASTSIM kernel — from the elastic
//! contact's loaded patches or from the rigid contact's Hertz ellipse — precomputed in f64
//! and stored flat (the layout the GPU buffer mirrors), interpolated bilinearly.

use crate::contact::{creep_coefficients, hertz_shape, CreepPatch, Material, PatchShape};
use crate::error::InputError;
use crate::geometry::elastic::patch_blend;
use crate::geometry::{ContactTables, ElasticWheel, PatchSummary, WheelContact};
use crate::Real;

/// Floats per wheel in an entry: the ten contact and ellipse fields, then the patch shape
/// ([`SHAPE_FIELDS`]).
pub const WHEEL_FIELDS: usize = SHAPE_BASE + SHAPE_FIELDS;
/// Index within a wheel's fields of its approach coefficient (a piece's share of the
/// wheel's normal force).
const NORMAL_FIELD: usize = 4;
/// Index of the shape within a wheel's fields.
pub const SHAPE_BASE: usize = 10;
/// Floats of a [`PatchShape`] in an entry ([`PatchShape::to_fields`]).
pub use crate::contact::simplified::SHAPE_FIELDS;
/// Index of the two wheels' blends (how far each wheel's forces are its pieces').
pub const BLEND_BASE: usize = 2 + 2 * WHEEL_FIELDS;
/// Index of the pieces: [`MAX_PIECES`] per wheel, left then right, [`WHEEL_FIELDS`] each
/// (a [`WheelEntry`] whose `approach` holds the piece's share of the wheel's normal force).
pub const PIECE_BASE: usize = BLEND_BASE + 2;
/// Floats per entry: roll, height shift, both wheels, their blends, their pieces.
pub const ENTRY_FIELDS: usize = PIECE_BASE + 2 * MAX_PIECES * WHEEL_FIELDS;
/// Contacts per wheel beside its one contact: its patches (the most loaded three).
pub const MAX_PIECES: usize = crate::geometry::elastic::MAX_PATCHES;

/// One wheel's interpolated contact data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelEntry<R> {
    pub rolling_radius: R,
    pub contact_angle: R,
    /// Lateral distance of the contact from the wheelset centre, outwards [m].
    pub arm: R,
    /// Longitudinal lead of the contact point [m].
    pub lead: R,
    /// Normal approach `δ = approach N^{2/3}` [m N^{-2/3}].
    pub approach: R,
    /// `a = coeff_a N^{1/3}` [m N^{-1/3}].
    pub coeff_a: R,
    /// `b = coeff_b N^{1/3}` [m N^{-1/3}].
    pub coeff_b: R,
    pub c11: R,
    pub c22: R,
    pub c23: R,
    /// The patch's shape over the ellipse `(a, b)` (the ellipse itself for rigid tables).
    pub shape: PatchShape<R>,
}

/// One interpolated table entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableSample<R> {
    /// Rigid-contact wheelset roll [rad].
    pub roll: R,
    /// Rigid-contact rise of the axle relative to the centred wheelset [m].
    pub z_shift: R,
    pub wheels: [WheelEntry<R>; 2],
    /// Per wheel, how far its forces are its pieces' (1) rather than its one contact's (0).
    pub blend: [R; 2],
    /// Where the sample lies: its four entries' starts and weights (for
    /// [`ModelTable::pieces`]).
    pub corners: Corners<R>,
}

/// The four table entries a sample interpolates: their starts in [`ModelTable::data`] and
/// their bilinear weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corners<R> {
    pub starts: [usize; 4],
    pub weights: [R; 4],
}

/// Contact tables flattened for the model: uniform grids in y_rel and yaw.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelTable<R> {
    pub y_min: R,
    pub y_step: R,
    pub y_count: usize,
    pub yaw_min: R,
    pub yaw_step: R,
    pub yaw_count: usize,
    /// `ENTRY_FIELDS` floats per entry, yaw-major.
    pub data: Vec<R>,
}

impl ModelTable<f64> {
    /// Precomputes the model table from geometric contact tables and the material
    /// (shear modulus G [Pa], Poisson ratio ν).
    ///
    /// **Elastic tables** ([`ContactTables::build_elastic`]): each wheel's entry is the
    /// load-weighted geometry of its loaded patches under the static wheel load, an
    /// equivalent ellipse (the patches' ellipses blended by load share) whose semi-axes scale
    /// with `N^{1/3}`, the patch's shape over it ([`ElasticWheel::kernel_patch`]; relative,
    /// so it stays the static load's) and an approach coefficient that gives the static
    /// load at the solved approach (`N = (δ_n / c)^{3/2}`). With `creep_patch` =
    /// [`CreepPatch::Ellipse`] the shape is the ellipse's (the equivalent ellipse alone).
    ///
    /// **Rigid tables**: one Hertz contact at the contact point; where a wheel's second
    /// candidate is within the Hertz approach of touching under `wheel_load` [N], the entry
    /// blends the two candidates by their load shares (`N ∝ δ^{3/2}`). The yaw grid must be
    /// uniform.
    pub fn build(
        tables: &ContactTables,
        shear_modulus: f64,
        poisson: f64,
        wheel_load: f64,
        creep_patch: CreepPatch,
    ) -> Result<ModelTable<f64>, InputError> {
        let yaws = &tables.grid.yaws;
        let yaw_step = if yaws.len() > 1 {
            yaws[1] - yaws[0]
        } else {
            1.0
        };
        if yaws
            .windows(2)
            .any(|w| ((w[1] - w[0]) - yaw_step).abs() > 1e-9 * yaw_step.abs().max(1e-12))
        {
            return Err(InputError::parameter(
                "yaw angles",
                format!("{yaws:?}"),
                "the model needs a uniform yaw grid",
            ));
        }
        let material = Material::from_shear_modulus(shear_modulus, poisson);
        let mut data = Vec::with_capacity(tables.entries.len() * ENTRY_FIELDS);
        for entry in &tables.entries {
            data.push(entry.contact.roll);
            data.push(entry.z_shift);
            let mut blends = [0.0; 2];
            let mut pieces = [[[0.0; WHEEL_FIELDS]; MAX_PIECES]; 2];
            if let Some(elastic) = &entry.elastic {
                for (j, wheel) in elastic.iter().enumerate() {
                    let whole = elastic_fields(wheel, poisson, creep_patch)?;
                    data.extend_from_slice(&whole);
                    blends[j] = wheel.blend();
                    pieces[j] = [with_share(&whole, 0.0); MAX_PIECES];
                    for ((piece, patch), share) in pieces[j]
                        .iter_mut()
                        .zip(wheel.patches())
                        .zip(wheel.normal_shares())
                    {
                        *piece = patch_fields(patch, share, poisson, creep_patch)?;
                    }
                }
            } else {
                for (j, (wheel, second)) in [
                    (&entry.contact.left, entry.contact.second[0]),
                    (&entry.contact.right, entry.contact.second[1]),
                ]
                .into_iter()
                .enumerate()
                {
                    let first = wheel_fields(wheel, material, poisson)?;
                    let blended = match second {
                        Some(s) => {
                            let other = wheel_fields(&s.contact, material, poisson)?;
                            let share = second_share(&first, &other, s.extra_gap, wheel_load);
                            // Two contacts, in profile order, each with its own Hertz
                            // ellipse under its share of the load.
                            blends[j] = patch_blend(share);
                            let mut two = [(first, 1.0 - share), (other, share)];
                            if s.contact.y_wheel < wheel.y_wheel {
                                two.swap(0, 1);
                            }
                            let blend: [f64; WHEEL_FIELDS] = std::array::from_fn(|k| {
                                (1.0 - share) * first[k] + share * other[k]
                            });
                            let shares = normal_shares(
                                blend[1],
                                [two[0].0[1], two[1].0[1]],
                                [two[0].1, two[1].1],
                            );
                            for (n, (fields, _)) in two.iter().enumerate() {
                                pieces[j][n] = with_share(fields, shares[n]);
                            }
                            for piece in &mut pieces[j][2..] {
                                *piece = with_share(&first, 0.0);
                            }
                            blend
                        }
                        None => {
                            pieces[j] = [with_share(&first, 0.0); MAX_PIECES];
                            first
                        }
                    };
                    data.extend_from_slice(&blended);
                }
            }
            data.extend_from_slice(&blends);
            for wheel in &pieces {
                for piece in wheel {
                    data.extend_from_slice(piece);
                }
            }
        }
        Ok(ModelTable {
            y_min: tables.grid.y_min,
            y_step: tables.grid.y_step,
            y_count: tables.grid.y_count,
            yaw_min: yaws[0],
            yaw_step,
            yaw_count: yaws.len(),
            data,
        })
    }

    /// The same table in another float type (the f32 twin of the GPU).
    pub fn convert<R: Real>(&self) -> ModelTable<R> {
        ModelTable {
            y_min: R::of(self.y_min),
            y_step: R::of(self.y_step),
            y_count: self.y_count,
            yaw_min: R::of(self.yaw_min),
            yaw_step: R::of(self.yaw_step),
            yaw_count: self.yaw_count,
            data: self.data.iter().map(|&v| R::of(v)).collect(),
        }
    }
}

/// Load share of a second contact candidate that is `extra_gap` [m] further (vertically)
/// from touching than the first, when the first alone would carry `wheel_load`.
fn second_share(
    first: &[f64; WHEEL_FIELDS],
    second: &[f64; WHEEL_FIELDS],
    extra_gap: f64,
    wheel_load: f64,
) -> f64 {
    let (angle1, approach1) = (first[1], first[NORMAL_FIELD]);
    let (angle2, approach2) = (second[1], second[NORMAL_FIELD]);
    let vertical = approach1 * wheel_load.powf(2.0 / 3.0) / angle1.cos();
    let d2 = ((vertical - extra_gap) * angle2.cos()).max(0.0);
    let load2 = (d2 / approach2).powf(1.5);
    load2 / (wheel_load + load2)
}

/// The model fields of one wheel's elastic contact (see [`ModelTable::build`]).
fn elastic_fields(
    w: &ElasticWheel,
    poisson: f64,
    creep_patch: CreepPatch,
) -> Result<[f64; WHEEL_FIELDS], InputError> {
    let c = &w.contact;
    let n = w.normal_force;
    if !(n > 0.0 && w.approach > 0.0) {
        return Err(InputError::parameter(
            "elastic contact normal force",
            n,
            "the wheel carries no load at this table entry",
        ));
    }
    let patch = w.kernel_patch();
    let root = n.cbrt();
    let approach = w.approach * c.contact_angle.cos() / (root * root);
    let ellipse = (patch.semi_a, patch.semi_b);
    contact_fields(c, approach, ellipse, n, &patch.shape, creep_patch, poisson)
}

/// A contact's fields: its geometry `c`, its normal field `normal` (the approach coefficient,
/// or a patch's share of the wheel's normal force), its ellipse `(a, b)` [m] under `load` [N]
/// (stored per `load^{1/3}`) with its Kalker coefficients, and its shape (or the ellipse's).
fn contact_fields(
    c: &WheelContact,
    normal: f64,
    (a, b): (f64, f64),
    load: f64,
    shape: &PatchShape<f64>,
    creep_patch: CreepPatch,
    poisson: f64,
) -> Result<[f64; WHEEL_FIELDS], InputError> {
    let shape = match creep_patch {
        CreepPatch::Shaped => *shape,
        CreepPatch::Ellipse => PatchShape::ellipse(),
    };
    let coeffs = creep_coefficients(a / b, poisson)?;
    let root = load.cbrt();
    Ok(with_shape(
        [
            c.rolling_radius,
            c.contact_angle,
            c.lateral_arm,
            c.x_lead,
            normal,
            a / root,
            b / root,
            coeffs.c11,
            coeffs.c22,
            coeffs.c23,
        ],
        &shape,
    ))
}

/// A contact's fields as a piece carrying `share` of the wheel's normal force (in the field
/// the wheel's own contact holds its approach coefficient in). A rigid candidate keeps its
/// Hertz coefficients (the model scales its semi-axes with its own load's cube root); a
/// slot without a patch is the wheel's own contact at share 0, so that its neighbours'
/// interpolation meets the wheel's geometry.
fn with_share(fields: &[f64; WHEEL_FIELDS], share: f64) -> [f64; WHEEL_FIELDS] {
    let mut out = *fields;
    out[NORMAL_FIELD] = share;
    out
}

/// The shares of the wheel's normal force two contacts at angles `angles` [rad] carry so
/// that their normals sum to the wheel's at `angle` (between them): `w1 n1 + w2 n2 = n`;
/// `loads` (the load shares) where the two angles coincide.
fn normal_shares(angle: f64, angles: [f64; 2], loads: [f64; 2]) -> [f64; 2] {
    let span = (angles[1] - angles[0]).sin();
    if span.abs() < 1e-9 {
        return loads;
    }
    [
        (angles[1] - angle).sin() / span,
        (angle - angles[0]).sin() / span,
    ]
}

/// The model fields of one patch of an elastic wheel as its own contact: its geometry, its
/// share of the wheel's normal force ([`ElasticWheel::normal_shares`]), its equivalent ellipse
/// per cube root of its own normal force, its own Kalker coefficients and shape.
fn patch_fields(
    patch: &PatchSummary,
    share: f64,
    poisson: f64,
    creep_patch: CreepPatch,
) -> Result<[f64; WHEEL_FIELDS], InputError> {
    let ellipse = (patch.semi_a, patch.semi_b);
    contact_fields(
        &patch.contact,
        share,
        ellipse,
        patch.normal_force,
        &patch.shape,
        creep_patch,
        poisson,
    )
}

/// A wheel's fields: the ten contact and ellipse fields, then `shape`.
fn with_shape(head: [f64; SHAPE_BASE], shape: &PatchShape<f64>) -> [f64; WHEEL_FIELDS] {
    let mut out = [0.0; WHEEL_FIELDS];
    out[..SHAPE_BASE].copy_from_slice(&head);
    out[SHAPE_BASE..].copy_from_slice(&shape.to_fields());
    out
}

/// Hertz and Kalker coefficients of one table contact.
fn wheel_fields(
    w: &WheelContact,
    material: Material,
    poisson: f64,
) -> Result<[f64; WHEEL_FIELDS], InputError> {
    let shape = hertz_shape(w.curv_x, w.curv_y, material)?;
    let c = creep_coefficients(shape.aspect_ratio(), poisson)?;
    Ok(with_shape(
        [
            w.rolling_radius,
            w.contact_angle,
            w.lateral_arm,
            w.x_lead,
            shape.coeff_delta,
            shape.coeff_a,
            shape.coeff_b,
            c.c11,
            c.c22,
            c.c23,
        ],
        &PatchShape::ellipse(),
    ))
}

impl<R: Real> ModelTable<R> {
    /// Every wheel one contact at its patches' load-weighted geometry: every blend zero
    /// (`contact.wheel_contacts = "one"`).
    pub fn one_contact_per_wheel(&mut self) {
        for entry in self.data.chunks_mut(ENTRY_FIELDS) {
            entry[BLEND_BASE] = R::zero();
            entry[BLEND_BASE + 1] = R::zero();
        }
    }

    /// Highest lateral shift covered [m].
    pub fn y_max(&self) -> R {
        self.y_min + self.y_step * R::of((self.y_count - 1) as f64)
    }

    /// Highest yaw covered [rad].
    pub fn yaw_max(&self) -> R {
        self.yaw_min + self.yaw_step * R::of((self.yaw_count - 1) as f64)
    }

    /// Bilinear interpolation at (`y_rel`, `yaw`), clamped to the grid.
    pub fn sample(&self, y_rel: R, yaw: R) -> TableSample<R> {
        let (i, fy) = cell(y_rel, self.y_min, self.y_step, self.y_count);
        let (k, fk) = cell(yaw, self.yaw_min, self.yaw_step, self.yaw_count);
        let k1 = (k + 1).min(self.yaw_count - 1);
        let at = |k: usize, i: usize| (k * self.y_count + i) * ENTRY_FIELDS;
        let (e00, e01, e10, e11) = (at(k, i), at(k, i + 1), at(k1, i), at(k1, i + 1));
        let one = R::one();
        let (w00, w01, w10, w11) = (
            (one - fk) * (one - fy),
            (one - fk) * fy,
            fk * (one - fy),
            fk * fy,
        );
        // Every field of the entry in one loop over the four corners' contiguous slices
        // (vectorised; the same products and sums, in the same order, as the WGSL twin's).
        let d = &self.data;
        let corner = |e: usize| &d[e..e + ENTRY_FIELDS];
        let (c00, c01, c10, c11) = (corner(e00), corner(e01), corner(e10), corner(e11));
        let mut f = [R::zero(); PIECE_BASE];
        for n in 0..PIECE_BASE {
            f[n] = c00[n] * w00 + c01[n] * w01 + c10[n] * w10 + c11[n] * w11;
        }
        let blend = [f[BLEND_BASE], f[BLEND_BASE + 1]];
        TableSample {
            roll: f[0],
            z_shift: f[1],
            wheels: [
                WheelEntry::from_fields(&f[2..2 + WHEEL_FIELDS]),
                WheelEntry::from_fields(&f[2 + WHEEL_FIELDS..BLEND_BASE]),
            ],
            blend,
            corners: Corners {
                starts: [e00, e01, e10, e11],
                weights: [w00, w01, w10, w11],
            },
        }
    }

    /// The pieces of wheel `j` (its patches as contacts; `approach` is each one's share of
    /// the wheel's normal force) at `sample`, interpolated as [`Self::sample`] interpolates.
    pub fn pieces(&self, sample: &TableSample<R>, j: usize) -> [WheelEntry<R>; MAX_PIECES] {
        let Corners { starts, weights } = sample.corners;
        let d = &self.data;
        std::array::from_fn(|n| {
            let base = PIECE_BASE + (j * MAX_PIECES + n) * WHEEL_FIELDS;
            let mut p = [R::zero(); WHEEL_FIELDS];
            for (m, v) in p.iter_mut().enumerate() {
                let i = base + m;
                *v = d[starts[0] + i] * weights[0]
                    + d[starts[1] + i] * weights[1]
                    + d[starts[2] + i] * weights[2]
                    + d[starts[3] + i] * weights[3];
            }
            WheelEntry::from_fields(&p)
        })
    }
}

impl<R: Real> WheelEntry<R> {
    /// A wheel's entry from its [`WHEEL_FIELDS`] floats.
    fn from_fields(w: &[R]) -> WheelEntry<R> {
        WheelEntry {
            rolling_radius: w[0],
            contact_angle: w[1],
            arm: w[2],
            lead: w[3],
            approach: w[NORMAL_FIELD],
            coeff_a: w[5],
            coeff_b: w[6],
            c11: w[7],
            c22: w[8],
            c23: w[9],
            shape: PatchShape::from_fields(&w[SHAPE_BASE..]),
        }
    }
}

/// Cell index and fraction of `t` on a uniform grid (clamped; the last cell for the end).
fn cell<R: Real>(t: R, start: R, step: R, count: usize) -> (usize, R) {
    if count < 2 {
        return (0, R::zero());
    }
    let u = ((t - start) / step)
        .max(R::zero())
        .min(R::of((count - 1) as f64));
    let i = (u.floor().as_f64() as usize).min(count - 2);
    (i, u - R::of(i as f64))
}
