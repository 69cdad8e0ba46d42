//! Elastic (non-Hertzian) contact of one wheel at a table pose: the wheel is cut into strips
//! across its profile, their gaps to the rail at the rigid pose feed Kik and Piotrowski's
//! virtual-penetration method ([`crate::contact::elastic`]), and the patches that carry the
//! wheel load give the load-weighted contact geometry the model uses (rolling radius, contact
//! angle, arm, lead) and an equivalent ellipse per patch for the creep forces.
//!
//! Where the rigid search jumps between distant points of a near-conformal band, the loaded
//! band moves its load centre smoothly: this is what removes the rigid Δr jumps.

use super::layout::{ContactPair, WheelSide, SAMPLE_STEP};
use super::search::{ContactSolution, GeometryError, WheelContact, WheelSlice};
use crate::contact::elastic::{carry_load, LoadedContact, PatchLoad, PatchRegion, Strip};
use crate::contact::simplified::{PatchShape, SHAPE_SAMPLES};
use crate::contact::Material;

/// At most this many patches per wheel are kept (the most loaded; more are very rare).
pub const MAX_PATCHES: usize = 3;

/// Load share of a wheel's second patch from which the wheel's forces are its patches'
/// (each its own contact) rather than its one contact's: they blend as the second patch
/// takes its first load (a smoothstep of its share over `0 … SECOND_PATCH_SHARE`, see
/// [`ElasticWheel::blend`]), so that a patch appearing between two table entries adds its
/// forces continuously.
pub const SECOND_PATCH_SHARE: f64 = 0.05;

/// Deepest rigid approach searched for the wheel load [m].
pub(crate) const MAX_APPROACH: f64 = 3e-3;

/// What the elastic contact is solved for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticSettings {
    pub material: Material,
    /// Vertical load of each wheel [N].
    pub wheel_load: f64,
    /// Strip width across the profile [m] (rounded to whole profile samples).
    pub strip_width: f64,
    /// How each patch's region is cut from the interpenetration.
    pub region: PatchRegion,
}

impl ElasticSettings {
    /// 0.1 mm strips (Δr within 2 µm of 0.04 mm strips, see the tests).
    pub fn new(material: Material, wheel_load: f64) -> ElasticSettings {
        ElasticSettings {
            material,
            wheel_load,
            strip_width: 1e-4,
            region: PatchRegion::default(),
        }
    }
}

/// One loaded patch, summarised.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchSummary {
    /// Normal force [N].
    pub normal_force: f64,
    /// Load-weighted contact geometry of the patch (the angle from the force direction).
    pub contact: WheelContact,
    /// Equivalent ellipse: `b` half the loaded width, `a` from the same area [m].
    pub semi_a: f64,
    pub semi_b: f64,
    /// Largest normal penetration of the patch [m].
    pub penetration: f64,
    /// The patch in the shaped creep-force kernel's form, over the ellipse above, in the
    /// contact's axes: `t` along the track's lateral `+y` (to the left) on either wheel,
    /// where the profile coordinates run outwards (so mirrored on the right wheel).
    pub shape: PatchShape<f64>,
}

/// The elastic contact of one wheel under its load.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElasticWheel {
    /// Rigid vertical approach that carries the load [m].
    pub approach: f64,
    /// Number of patches kept (at most [`MAX_PATCHES`]), ordered along the profile.
    pub patch_count: usize,
    pub patches: [PatchSummary; MAX_PATCHES],
    /// Load-weighted geometry of the whole wheel.
    pub contact: WheelContact,
    /// Magnitude of the resultant normal force [N].
    pub normal_force: f64,
}

impl ElasticWheel {
    /// The kept patches.
    pub fn patches(&self) -> &[PatchSummary] {
        &self.patches[..self.patch_count]
    }

    /// The equivalent ellipse of the whole wheel: the patches' semi-axes `(a, b)` [m]
    /// blended by load share (what the model table's creep forces use).
    pub fn equivalent_ellipse(&self) -> (f64, f64) {
        let (a, b) = self.patches().iter().fold((0.0, 0.0), |(a, b), p| {
            (a + p.normal_force * p.semi_a, b + p.normal_force * p.semi_b)
        });
        let total: f64 = self.patches().iter().map(|p| p.normal_force).sum();
        (a / total, b / total)
    }

    /// The same contact on the mirror-image wheel (the patch shapes mirrored; every other
    /// quantity is in the wheel's own outward frame and stays).
    pub fn mirrored(&self) -> ElasticWheel {
        let mut out = *self;
        for p in &mut out.patches {
            p.shape = p.shape.mirrored();
        }
        out
    }

    /// The patch the model's creep-force kernel sees for the whole wheel: the patches'
    /// semi-axes (as [`equivalent_ellipse`](Self::equivalent_ellipse)) and shapes blended by
    /// load share. One patch (the rule on S1002/UIC60 in the hunting band) is described
    /// exactly; for several (tread and flange root) the blend is continuous as the load
    /// moves from one to the other, as the blended ellipse was.
    pub fn kernel_patch(&self) -> KernelPatch {
        let (semi_a, semi_b) = self.equivalent_ellipse();
        let mut shape = PatchShape::ellipse();
        shape.paraboloid = 0.0;
        let mut offset_length = 0.0;
        for (p, share) in self.patches().iter().zip(self.load_shares()) {
            let s = &p.shape;
            shape.paraboloid += share * s.paraboloid;
            shape.bound += share * s.bound;
            offset_length += share * s.offset * p.semi_b;
            for k in 0..SHAPE_SAMPLES {
                shape.length[k] += share * s.length[k];
                shape.creep[k] += share * s.creep[k];
            }
        }
        shape.offset = offset_length / semi_b;
        KernelPatch {
            semi_a,
            semi_b,
            shape,
        }
    }

    /// How far the wheel's forces are its patches' (1), each its own contact, rather than
    /// its one contact's at the load-weighted geometry (0): 0 with one patch, 1 once the
    /// second most loaded carries [`SECOND_PATCH_SHARE`] of the load ([`patch_blend`]).
    pub fn blend(&self) -> f64 {
        let mut shares = self.load_shares();
        shares.sort_by(|a, b| b.total_cmp(a));
        patch_blend(shares.get(1).copied().unwrap_or(0.0))
    }

    /// Each kept patch's normal force over the wheel's resultant: the patches' normals, each
    /// along its own angle and scaled by these, sum to the wheel's normal direction.
    pub fn normal_shares(&self) -> Vec<f64> {
        self.patches()
            .iter()
            .map(|p| p.normal_force / self.normal_force)
            .collect()
    }

    /// Load share of each kept patch.
    pub fn load_shares(&self) -> Vec<f64> {
        let total: f64 = self.patches().iter().map(|p| p.normal_force).sum();
        self.patches()
            .iter()
            .map(|p| p.normal_force / total)
            .collect()
    }
}

/// What the creep-force kernel takes of a wheel's contact: an ellipse and the patch's shape
/// over it ([`crate::contact::creep_forces_shaped`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelPatch {
    /// Semi-axes of the equivalent ellipse (rolling direction, lateral) [m].
    pub semi_a: f64,
    pub semi_b: f64,
    pub shape: PatchShape<f64>,
}

/// Gaps above the lowest beyond which no strip is sampled at first [m]: four times the
/// tread's approach under the static load on S1002/UIC60 (0.07–0.11 mm); a deeper solution
/// (flange contact reaches 0.66 mm vertically) is solved again in a window four times its
/// approach.
const GAP_WINDOW: f64 = 4e-4;

/// How far below the window the approach must stay for the window's solution to be exact
/// [m]: a 1 mm scan cell of a profile with curvature radius >= 5 mm dips at most 25 µm
/// below its ends.
const WINDOW_MARGIN: f64 = 5e-5;

/// The strips of one wheel and the slices they came from (`None`: no contact possible).
struct Sliced {
    strips: Vec<Strip>,
    slices: Vec<Option<WheelSlice>>,
}

/// One wheel at a rigid pose of its wheelset: the pair, the wheel, the shift and yaw, and
/// the rigid contact solution there (its roll). What the elastic contact of a wheel is
/// solved for.
#[derive(Debug, Clone, Copy)]
pub struct WheelPose<'a> {
    pub pair: &'a ContactPair,
    pub side: WheelSide,
    pub solution: &'a ContactSolution,
    pub y_rel: f64,
    pub yaw: f64,
}

impl WheelPose<'_> {
    /// The wheel's contact quantities at slice `slice` of this pose.
    fn describe(&self, slice: &WheelSlice) -> WheelContact {
        self.pair
            .describe_slice(self.side, self.y_rel, self.yaw, self.solution.roll, slice)
    }
}

/// Strips of one wheel at its rigid pose (gaps measured from the lowest; none sampled more
/// than `gap_window` above it).
fn strips_of(pose: &WheelPose<'_>, strip_width: f64, gap_window: f64) -> Sliced {
    let stride = ((strip_width / SAMPLE_STEP).round() as usize).max(1);
    let slices = pose.pair.wheel_slices(
        pose.side,
        pose.y_rel,
        pose.yaw,
        pose.solution.roll,
        stride,
        gap_window,
    );
    let lowest = slices
        .iter()
        .flatten()
        .map(|s| s.gap)
        .fold(f64::INFINITY, f64::min);
    let step = stride as f64 * SAMPLE_STEP;
    let mut arc = 0.0;
    let strips = slices
        .iter()
        .map(|slice| {
            let (width, strip) = match slice {
                Some(s) => {
                    let width = step * (1.0 + s.profile_slope * s.profile_slope).sqrt();
                    let strip = Strip {
                        s: 0.0,
                        width,
                        gap: s.gap - lowest,
                        cos_angle: s.cos_angle,
                        curv_x: s.curv_x,
                    };
                    (width, strip)
                }
                None => (
                    step,
                    Strip {
                        s: 0.0,
                        width: step,
                        gap: f64::INFINITY,
                        cos_angle: 1.0,
                        curv_x: 1.0,
                    },
                ),
            };
            arc += width;
            Strip {
                s: arc - 0.5 * width,
                ..strip
            }
        })
        .collect();
    Sliced { strips, slices }
}

/// Load-weighted mean of the contact descriptions (`weights` over `contacts`, normal forces)
/// and the magnitude of the summed normal forces; the contact angle is their direction.
fn weighted_contact(contacts: &[WheelContact], weights: &[f64]) -> (WheelContact, f64) {
    let total: f64 = weights.iter().sum();
    let mean = |f: &dyn Fn(&WheelContact) -> f64| -> f64 {
        contacts
            .iter()
            .zip(weights)
            .map(|(c, w)| w * f(c))
            .sum::<f64>()
            / total
    };
    let (sin, cos) = contacts
        .iter()
        .zip(weights)
        .fold((0.0, 0.0), |(s, c), (k, w)| {
            let (ks, kc) = k.contact_angle.sin_cos();
            (s + w * ks, c + w * kc)
        });
    let contact = WheelContact {
        rolling_radius: mean(&|c| c.rolling_radius),
        contact_angle: sin.atan2(cos),
        y_wheel: mean(&|c| c.y_wheel),
        y_rail: mean(&|c| c.y_rail),
        x_lead: mean(&|c| c.x_lead),
        lateral_arm: mean(&|c| c.lateral_arm),
        curv_x: mean(&|c| c.curv_x),
        curv_y: mean(&|c| c.curv_y),
    };
    (contact, sin.hypot(cos))
}

fn summarise(patch: &PatchLoad, sliced: &Sliced, pose: &WheelPose<'_>) -> PatchSummary {
    // Only the loaded strips are described: an unloaded one adds nothing to the means.
    let (strips, contacts) = patch_strips(patch, sliced, pose);
    let (contact, _) = weighted_contact(&contacts, &strips.load);
    let own_creep = StripCreep {
        contact_angle: contact.contact_angle,
        r0: pose.pair.wheel(pose.side).r0,
    };
    let semi_b = 0.5 * patch.width(&sliced.strips);
    let area = patch.area(&sliced.strips);
    PatchSummary {
        normal_force: patch.normal_force,
        contact,
        semi_a: if semi_b > 0.0 {
            area / (std::f64::consts::PI * semi_b)
        } else {
            0.0
        },
        semi_b,
        penetration: patch.penetration,
        shape: match (strips.shape(Some(own_creep)), pose.side) {
            (None, _) => PatchShape::ellipse(),
            (Some(s), WheelSide::Left) => s.shape,
            (Some(s), WheelSide::Right) => s.shape.mirrored(),
        },
    }
}

/// One patch's loaded strips (a strip without a profile slice never touches) and their
/// contact descriptions at the pose.
fn patch_strips(
    patch: &PatchLoad,
    sliced: &Sliced,
    pose: &WheelPose<'_>,
) -> (PatchStrips, Vec<WheelContact>) {
    let mut out = PatchStrips::default();
    let mut contacts = Vec::new();
    for (k, (&load, &half)) in patch.loads.iter().zip(&patch.half_length).enumerate() {
        let i = patch.first + k;
        if let (true, Some(slice)) = (load > 0.0, &sliced.slices[i]) {
            let contact = pose.describe(slice);
            out.s.push(sliced.strips[i].s);
            out.width.push(sliced.strips[i].width);
            out.half_length.push(half);
            out.load.push(load);
            out.rolling_radius.push(contact.rolling_radius);
            contacts.push(contact);
        }
    }
    (out, contacts)
}

/// The strips of the wheel at its rigid pose and the patches carrying the load: solved in
/// the first gap window, and again in a wider one if the approach reaches it (strips above
/// the window cannot touch at a shallower approach, so the solution is the same as with
/// every strip).
fn solve(
    pose: &WheelPose<'_>,
    settings: &ElasticSettings,
) -> Result<(Sliced, LoadedContact), GeometryError> {
    let mut window = GAP_WINDOW;
    loop {
        let sliced = strips_of(pose, settings.strip_width, window);
        let loaded = carry_load(
            &sliced.strips,
            settings.wheel_load,
            settings.material,
            settings.region,
            MAX_APPROACH,
        )
        .map_err(|_| GeometryError::NoOverlap {
            side: pose.side,
            y_rel: pose.y_rel,
            yaw: pose.yaw,
        })?;
        if loaded.approach < window - WINDOW_MARGIN || window >= MAX_APPROACH {
            return Ok((sliced, loaded));
        }
        window = (4.0 * loaded.approach).min(MAX_APPROACH);
    }
}

/// The elastic contact of the wheel at its rigid pose, carrying `settings.wheel_load`
/// vertically.
pub fn elastic_wheel(
    pose: &WheelPose<'_>,
    settings: &ElasticSettings,
) -> Result<ElasticWheel, GeometryError> {
    let (sliced, loaded) = solve(pose, settings)?;
    let mut summaries: Vec<PatchSummary> = loaded
        .patches
        .iter()
        .filter(|p| p.normal_force > 0.0)
        .map(|p| summarise(p, &sliced, pose))
        .collect();
    if summaries.len() > MAX_PATCHES {
        summaries.sort_by(|a, b| b.normal_force.total_cmp(&a.normal_force));
        summaries.truncate(MAX_PATCHES);
        summaries.sort_by(|a, b| a.contact.y_wheel.total_cmp(&b.contact.y_wheel));
    }
    let mut patches = [PatchSummary::default(); MAX_PATCHES];
    patches[..summaries.len()].copy_from_slice(&summaries);
    let forces: Vec<f64> = summaries.iter().map(|p| p.normal_force).collect();
    let contacts: Vec<WheelContact> = summaries.iter().map(|p| p.contact).collect();
    // The resultant of the patch normals, each along its own contact angle.
    let (contact, normal_force) = weighted_contact(&contacts, &forces);
    Ok(ElasticWheel {
        approach: loaded.approach,
        patch_count: summaries.len(),
        patches,
        contact,
        normal_force,
    })
}

/// The blend of a wheel whose second patch carries `share` of its load: a smoothstep from 0
/// (one patch) to 1 at [`SECOND_PATCH_SHARE`].
pub fn patch_blend(share: f64) -> f64 {
    let u = (share / SECOND_PATCH_SHARE).clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// Both wheels of a pose.
pub fn elastic_wheelset(
    pair: &ContactPair,
    solution: &ContactSolution,
    y_rel: f64,
    yaw: f64,
    settings: &ElasticSettings,
) -> Result<[ElasticWheel; 2], GeometryError> {
    let pose = |side| WheelPose {
        pair,
        side,
        solution,
        y_rel,
        yaw,
    };
    Ok([
        elastic_wheel(&pose(WheelSide::Left), settings)?,
        elastic_wheel(&pose(WheelSide::Right), settings)?,
    ])
}

/// One loaded patch strip by strip (for strip-wise creep forces): per loaded strip its
/// position along the profile surface [m], width [m], half-length [m], load [N] and rolling
/// radius [m].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PatchStrips {
    pub s: Vec<f64>,
    pub width: Vec<f64>,
    pub half_length: Vec<f64>,
    pub load: Vec<f64>,
    pub rolling_radius: Vec<f64>,
}

/// The strips of the wheel at its rigid pose that the elastic contact is solved on (gaps
/// from the lowest, every strip that can touch under the wheel load), and the rigid vertical
/// approach that carries the load: the input of a reference solution
/// ([`crate::contact::halfspace`]).
pub fn wheel_strips(
    pose: &WheelPose<'_>,
    settings: &ElasticSettings,
) -> Result<(Vec<Strip>, f64), GeometryError> {
    let (sliced, loaded) = solve(pose, settings)?;
    Ok((sliced.strips, loaded.approach))
}

/// The strips of [`wheel_strips`], each with its contact description at the pose.
#[derive(Debug, Clone, PartialEq)]
pub struct DescribedStrips {
    pub strips: Vec<Strip>,
    /// Per strip, `None` where it has no profile slice (and never touches).
    pub contacts: Vec<Option<WheelContact>>,
    /// Rigid vertical approach that carries the load [m].
    pub approach: f64,
}

/// Every strip of [`wheel_strips`] with its contact description at the pose: what a
/// strip-wise reference needs to put each strip in its own contact plane.
pub fn wheel_strip_contacts(
    pose: &WheelPose<'_>,
    settings: &ElasticSettings,
) -> Result<DescribedStrips, GeometryError> {
    let (sliced, loaded) = solve(pose, settings)?;
    let contacts = sliced
        .slices
        .iter()
        .map(|slice| slice.as_ref().map(|s| pose.describe(s)))
        .collect();
    Ok(DescribedStrips {
        strips: sliced.strips,
        contacts,
        approach: loaded.approach,
    })
}

/// The loaded patches of the wheel at its rigid pose, strip by strip (the same solution as
/// [`elastic_wheel`]).
pub fn elastic_patch_strips(
    pose: &WheelPose<'_>,
    settings: &ElasticSettings,
) -> Result<Vec<PatchStrips>, GeometryError> {
    let (sliced, loaded) = solve(pose, settings)?;
    Ok(loaded
        .patches
        .iter()
        .filter(|p| p.normal_force > 0.0)
        .map(|p| patch_strips(p, &sliced, pose).0)
        .collect())
}

/// A loaded patch in the simplified kernel's compact form: its [`PatchShape`] over its
/// equivalent ellipse, what [`crate::contact::simplified::creep_forces_shaped`] takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapedPatch {
    /// The shape over the ellipse below, forces and spin about the load centre.
    pub shape: PatchShape<f64>,
    /// Equivalent ellipse: `b` half the loaded band, `a` from the same area (those of
    /// [`PatchSummary`]) [m].
    pub semi_a: f64,
    pub semi_b: f64,
    /// Load centre along the profile surface (the load-weighted strip position) [m].
    pub centre: f64,
    /// Normal force of the patch: the sum of its strip loads [N].
    pub normal_force: f64,
}

impl PatchStrips {
    /// Total load of the patch's strips [N].
    pub fn load(&self) -> f64 {
        self.load.iter().sum()
    }

    /// Each strip's own longitudinal creepage beyond the contact's and the spin's linear
    /// part: `-((r - r_c) + sin(γ) (s - s_c)) / r0`, with `r_c` and `s_c` the load-weighted
    /// rolling radius and position and γ the contact angle the spin creepage is formed from
    /// (the kernel's slip `xi - phi y` already carries `-sin(γ) (s - s_c) / r0`). Zero on a
    /// cone; its load-weighted mean is zero.
    pub fn own_creepages(&self, creep: StripCreep) -> Vec<f64> {
        let n = self.load();
        let mean = |f: &dyn Fn(usize) -> f64| {
            (0..self.s.len()).map(|k| self.load[k] * f(k)).sum::<f64>() / n
        };
        let (r_c, s_c) = (mean(&|k| self.rolling_radius[k]), mean(&|k| self.s[k]));
        let sin = creep.contact_angle.sin();
        (0..self.s.len())
            .map(|k| -((self.rolling_radius[k] - r_c) + sin * (self.s[k] - s_c)) / creep.r0)
            .collect()
    }

    /// The patch's [`PatchShape`] (`None` without a loaded strip of positive length); the
    /// strips' own creepages ([`own_creepages`](Self::own_creepages)) with `creep`, none
    /// without.
    ///
    /// The band runs from the outer edge of the first loaded strip to that of the last; its
    /// half-width is `b` and `t = (s - middle) / b`. Per strip: the half-length over the
    /// ellipse's, `l / (a sqrt(1 - t^2)) - 1`, the own creepage, and the bound's factor that
    /// makes the strip's parabolic traction bound carry the strip's own load `mu q` (`q` its
    /// load per unit width): peak `3 mu q / (4 l)`, over `2 mu N / (pi a b)` and per unit
    /// `l / a`, `3 pi a^2 b q / (8 N l^2)` (constant over a Kik–Piotrowski patch, whose
    /// pressure peak is proportional to `l`: `bound` is its load-weighted mean), with
    /// `paraboloid = 0`. Each inner sample takes the linear interpolation of the per-strip
    /// values at `t_k` (the outermost strip's value beyond the outermost strip centres), the
    /// two end samples the linear extrapolation of their neighbours. The forces then refer
    /// to the load centre, the point the patch's contact geometry describes.
    pub fn shape(&self, creep: Option<StripCreep>) -> Option<ShapedPatch> {
        let loaded: Vec<usize> = (0..self.s.len())
            .filter(|&k| self.load[k] > 0.0 && self.half_length[k] > 0.0 && self.width[k] > 0.0)
            .collect();
        let (&first, &last) = (loaded.first()?, loaded.last()?);
        let lo = self.s[first] - 0.5 * self.width[first];
        let hi = self.s[last] + 0.5 * self.width[last];
        let (b, middle) = (0.5 * (hi - lo), 0.5 * (hi + lo));
        let area: f64 = loaded
            .iter()
            .map(|&k| 2.0 * self.half_length[k] * self.width[k])
            .sum();
        let a = area / (std::f64::consts::PI * b);
        let n: f64 = loaded.iter().map(|&k| self.load[k]).sum();
        let centre = loaded
            .iter()
            .map(|&k| self.s[k] * self.load[k])
            .sum::<f64>()
            / n;
        let own = creep.map_or_else(|| vec![0.0; self.s.len()], |c| self.own_creepages(c));
        // Per loaded strip: t, length deviation, own creepage, bound factor.
        let per_strip: Vec<[f64; 4]> = loaded
            .iter()
            .map(|&k| {
                let t = (self.s[k] - middle) / b;
                let l = self.half_length[k];
                let ellipse = a * (1.0 - t * t).max(0.0).sqrt();
                let q = self.load[k] / self.width[k];
                let bound = 3.0 * std::f64::consts::PI * a * a * b * q / (8.0 * n * l * l);
                [t, l / ellipse - 1.0, own[k], bound]
            })
            .collect();
        let at = |t: f64, field: usize| -> f64 {
            let j = per_strip.partition_point(|p| p[0] < t);
            if j == 0 {
                return per_strip[0][field];
            }
            if j == per_strip.len() {
                return per_strip[j - 1][field];
            }
            let (p, q) = (per_strip[j - 1], per_strip[j]);
            p[field] + (t - p[0]) / (q[0] - p[0]) * (q[field] - p[field])
        };
        let mut shape = PatchShape::ellipse();
        shape.paraboloid = 0.0;
        shape.bound = loaded
            .iter()
            .zip(&per_strip)
            .map(|(&k, p)| self.load[k] * p[3])
            .sum::<f64>()
            / n;
        shape.offset = (middle - centre) / b;
        for k in 1..SHAPE_SAMPLES - 1 {
            let t = PatchShape::<f64>::sample_position(k);
            shape.length[k] = at(t, 1);
            shape.creep[k] = at(t, 2);
        }
        // The end samples (t = ±1) extrapolated linearly from their two neighbours: the
        // outermost strip's own ratio depends on where the band's true edge falls inside
        // it (the band is whole strips), and jumps from one table entry to the next.
        let last = SHAPE_SAMPLES - 1;
        for samples in [&mut shape.length, &mut shape.creep] {
            samples[0] = 2.0 * samples[1] - samples[2];
            samples[last] = 2.0 * samples[last - 1] - samples[last - 2];
        }
        Some(ShapedPatch {
            shape,
            semi_a: a,
            semi_b: b,
            centre,
            normal_force: n,
        })
    }
}

/// What a patch's strips' own longitudinal creepages are formed with: the contact angle of
/// the spin creepage and the wheel's nominal rolling radius [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripCreep {
    pub contact_angle: f64,
    pub r0: f64,
}

/// A wheel's most loaded patch (`None` without patches): the one the strip-wise creep-force
/// comparisons take. The model itself blends a wheel's patches by load share
/// ([`ElasticWheel::kernel_patch`]); on S1002/UIC60 in the hunting band a wheel has one.
pub fn dominant_patch(patches: &[PatchStrips]) -> Option<&PatchStrips> {
    patches
        .iter()
        .filter(|p| p.load() > 0.0)
        .max_by(|x, y| x.load().total_cmp(&y.load()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An elliptic patch cut into `n` strips across: half-lengths `a sqrt(1 - t^2)`, Hertz's
    /// semi-elliptic pressure (strip load `∝ 1 - t^2`) times `1 + tilt t`.
    fn elliptic_strips(a: f64, b: f64, n: usize, tilt: f64) -> PatchStrips {
        let width = 2.0 * b / n as f64;
        let mut out = PatchStrips::default();
        for k in 0..n {
            let t = -1.0 + (k as f64 + 0.5) * 2.0 / n as f64;
            out.s.push(0.02 + b * t);
            out.width.push(width);
            out.half_length.push(a * (1.0 - t * t).sqrt());
            out.load
                .push(1e4 * width * (1.0 - t * t) * (1.0 + tilt * t));
            out.rolling_radius.push(0.46);
        }
        out
    }

    /// Hertz's ellipse gives the ellipse's half-lengths and a constant bound factor
    /// `9 pi / 32` (each strip's parabolic bound carrying its semi-elliptic load), centred.
    #[test]
    fn hertz_ellipse_strips_give_the_ellipse_and_a_constant_bound() {
        let (a, b) = (6e-3, 4e-3);
        let shaped = elliptic_strips(a, b, 400, 0.0).shape(None).unwrap();
        assert!((shaped.semi_b - b).abs() < 1e-15);
        assert!((shaped.semi_a / a - 1.0).abs() < 1e-4, "{}", shaped.semi_a);
        assert!(shaped.shape.offset.abs() < 1e-12 && (shaped.centre - 0.02).abs() < 1e-12);
        assert_eq!(shaped.shape.paraboloid, 0.0);
        let factor = 9.0 * std::f64::consts::PI / 32.0;
        for k in 1..SHAPE_SAMPLES - 1 {
            assert!(
                shaped.shape.length[k].abs() < 1e-3,
                "{k}: {:?}",
                shaped.shape
            );
        }
        assert!((shaped.shape.bound / factor - 1.0).abs() < 1e-3);
        assert_eq!(shaped.shape.creep, [0.0; SHAPE_SAMPLES]);
    }

    /// A cone's strips (rolling radius linear along the band at the spin's slope) have no
    /// creepage of their own; a radius that bulges in the middle gives the middle strips a
    /// more negative creepage (a larger radius travels further per turn) and the edges a
    /// positive one, with zero load-weighted mean.
    #[test]
    fn own_creepages_are_the_rolling_radius_beyond_the_spins_part() {
        let mut strips = elliptic_strips(6e-3, 4e-3, 200, 0.0);
        let (angle, r0) = (0.04f64, 0.46);
        let creep = StripCreep {
            contact_angle: angle,
            r0,
        };
        for k in 0..strips.s.len() {
            strips.rolling_radius[k] = 0.46 - angle.sin() * (strips.s[k] - 0.02);
        }
        assert!(strips.own_creepages(creep).iter().all(|x| x.abs() < 1e-15));
        for k in 0..strips.s.len() {
            let t = (strips.s[k] - 0.02) / 4e-3;
            strips.rolling_radius[k] += 1e-4 * (1.0 - t * t);
        }
        let own = strips.own_creepages(creep);
        let middle = strips.s.len() / 2;
        assert!(own[middle] < 0.0 && own[0] > 0.0);
        let mean: f64 = (0..own.len()).map(|k| own[k] * strips.load[k]).sum::<f64>();
        assert!(mean.abs() < 1e-12 * strips.load());
        let shaped = strips.shape(Some(creep)).unwrap();
        assert!(shaped.shape.creep[SHAPE_SAMPLES / 2] < 0.0);
    }

    /// More load on the `+t` side moves the load centre there: the band's middle lies on
    /// the `-t` side of it.
    #[test]
    fn offset_is_the_band_middle_from_the_load_centre() {
        let b = 4e-3;
        let shaped = elliptic_strips(6e-3, b, 400, 0.5).shape(None).unwrap();
        // Centre of (1 - t^2)(1 + t/2) over [-1, 1]: (1/2) (4/15) / (4/3) = 0.1.
        assert!(
            (shaped.shape.offset + 0.1).abs() < 1e-4,
            "{}",
            shaped.shape.offset
        );
        assert!((shaped.centre - (0.02 + 0.1 * b)).abs() < 1e-7);
        assert_eq!(dominant_patch(&[PatchStrips::default()]), None);
        assert!(PatchStrips::default().shape(None).is_none());
    }
}
