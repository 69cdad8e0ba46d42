//! Non-Hertzian normal contact of one wheel on its rail by the virtual-penetration method of
//! Kik and Piotrowski (J. Piotrowski, W. Kik, "A simplified model of wheel/rail contact
//! mechanics for non-Hertzian problems and its application in rail vehicle dynamic
//! simulations", Vehicle System Dynamics 46 (2008) 27–48).
//!
//! The wheel is cut into lateral **strips** across its profile, each with its gap to the rail
//! at zero approach, its contact angle and its longitudinal relative curvature. Under a rigid
//! (vertical) approach `d` every strip with gap below `d` interpenetrates the rail; each
//! connected run of such strips is one **patch**. With `δ` the patch's largest normal
//! penetration, the patch is the region of the *virtual* penetration `ε δ` (ε = 0.55, the
//! method's value: elastic bodies touch over a smaller region than the rigid overlap), where a
//! strip's half-length in the rolling direction is `x_l = sqrt(2 (pen − (1 − ε) δ) / k_x)`.
//! The pressure is semi-elliptic along every strip, `p = C sqrt(x_l² − x²)`, and `C` follows
//! from the contact condition at the point of largest penetration: the normal displacement
//! of both half-spaces there, `2 (1 − ν²)/(π E) ∬ p / r dA`, equals `δ`. So
//! `N = π E* δ A / D` with `A = ∬ sqrt(x_l² − x²) dA`, `D = ∬ sqrt(x_l² − x²) / r dA` and
//! `E* = E / (2 (1 − ν²))`. (Formulas from the paper; the code and the strip integration of
//! the `1/r` kernel are ours.)
//!
//! **Region rule.** One ε for both directions cannot give Hertz's ellipse: on a Hertzian gap
//! `A x² + B y²` the region of `ε δ` has the axis ratio `sqrt(B/A)` of the gap's contour,
//! where Hertz's ellipse is more slender, and ε = 0.55 is above the 1/2 that is exact on a
//! circle. [`PatchRegion::HertzConsistent`] (the default) follows the idea of ANALYN
//! (M. Sh. Sichani, R. Enblom, M. Berg, "A novel method to model wheel–rail normal contact in
//! vehicle dynamics simulation", Vehicle System Dynamics 52 (2014) 1752–1764): the virtual
//! penetration is corrected so that a Hertzian case gives the Hertz ellipse. Here, with
//! Hertz's semi-axes `a_H, b_H` and approach `δ_H` at the curvatures `A, B`, the two
//! reductions are `ε_x = A a_H² / δ_H` and `ε_y = B b_H² / δ_H` (both 1/2 on a circle; they
//! depend on `A/B` only). The region is cut at `(1 − ε_y) δ` and every strip's half-length is
//! scaled by `sqrt(ε_x / ε_y)`, so on a Hertzian gap region, pressure and force are Hertz's.
//! On any other gap `B` is the patch's effective lateral curvature `δ / w²`, with `w` the
//! half-width of the parabolic penetration of the same integral, `w = (3/4) ∫ pen ds / δ`
//! (exact on a parabola, continuous as strips enter the overlap); `A` is the strip's at the
//! largest penetration. (The effective curvature and this form of the correction are ours.)

use super::hertz::{hertz_shape, Material, MIN_CURVATURE_RATIO};
use super::strip_kernel::strip_kernel;
use std::sync::OnceLock;

/// Kik and Piotrowski's reduction of the rigid penetration to the virtual one.
pub const VIRTUAL_PENETRATION: f64 = 0.55;

/// How a patch's region is cut from the rigid interpenetration (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PatchRegion {
    /// ε_x, ε_y from Hertz at the patch's effective curvature ratio: a Hertzian gap gives
    /// the Hertz ellipse (the default).
    #[default]
    HertzConsistent,
    /// Kik and Piotrowski's published ε = 0.55 in both directions.
    KikPiotrowski,
}

/// The virtual-penetration reductions `(ε_x, ε_y)` of a patch whose relative curvatures
/// are `A` (rolling direction) and `B` (lateral) with `ratio = A / B`.
pub fn hertz_reductions(ratio: f64) -> (f64, f64) {
    // Tabulated once over ln(A/B) in [ln 1e-3, ln 1e3] (Hertz's admitted range) and
    // interpolated linearly: both are smooth in ln(A/B) (see the tests for the error).
    const POINTS: usize = 481;
    static TABLE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    let limit = -MIN_CURVATURE_RATIO.ln();
    let step = 2.0 * limit / (POINTS - 1) as f64;
    let table = TABLE.get_or_init(|| {
        (0..POINTS)
            .map(|i| hertz_reductions_exact((-limit + i as f64 * step).exp()))
            .collect()
    });
    let u = ((ratio.ln() + limit) / step).clamp(0.0, (POINTS - 1) as f64);
    let i = (u.floor() as usize).min(POINTS - 2);
    let t = u - i as f64;
    let (lo, hi) = (table[i], table[i + 1]);
    (lo.0 + t * (hi.0 - lo.0), lo.1 + t * (hi.1 - lo.1))
}

/// [`hertz_reductions`] from the Hertz solution itself.
pub fn hertz_reductions_exact(ratio: f64) -> (f64, f64) {
    // Curvature sums 2A, 2B; the ratios are independent of the material and the load.
    let (curv_x, curv_y) = (2.0 * ratio.min(1.0), 2.0 * (1.0 / ratio).min(1.0));
    let material = Material::from_shear_modulus(8e10, 0.3);
    let shape = hertz_shape(curv_x, curv_y, material).expect("positive curvatures");
    (
        0.5 * curv_x * shape.coeff_a * shape.coeff_a / shape.coeff_delta,
        0.5 * curv_y * shape.coeff_b * shape.coeff_b / shape.coeff_delta,
    )
}

/// One lateral strip of the wheel surface.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Strip {
    /// Position of the strip's centre along the profile surface (arc length) [m].
    pub s: f64,
    /// Width of the strip along the surface [m].
    pub width: f64,
    /// Vertical gap to the rail at zero approach, >= 0 [m].
    pub gap: f64,
    /// Cosine of the local contact angle (normal penetration = vertical one times this).
    pub cos_angle: f64,
    /// Relative curvature in the rolling direction (wheel, rail straight) [1/m].
    pub curv_x: f64,
}

/// One patch of the solution: a run of strips and the load each carries.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PatchLoad {
    /// Index of the first strip of the run (into the strip slice).
    pub first: usize,
    /// Strip loads [N] of the run's strips, `first..first + loads.len()` (zero outside the
    /// virtual region).
    pub loads: Vec<f64>,
    /// Half-length of each strip's region in the rolling direction [m].
    pub half_length: Vec<f64>,
    /// Largest normal penetration δ [m].
    pub penetration: f64,
    /// Normal force of the patch [N].
    pub normal_force: f64,
}

impl PatchLoad {
    /// Vertical component of the patch's force [N].
    pub fn vertical(&self, strips: &[Strip]) -> f64 {
        self.loads
            .iter()
            .enumerate()
            .map(|(k, n)| n * strips[self.first + k].cos_angle)
            .sum()
    }

    /// Contact area [m²].
    pub fn area(&self, strips: &[Strip]) -> f64 {
        strip_area(&strips[self.first..], &self.half_length)
    }

    /// Lateral extent of the loaded strips along the surface [m].
    pub fn width(&self, strips: &[Strip]) -> f64 {
        loaded_extent(&strips[self.first..], &self.loads)
    }
}

/// Area of the regions `half_length[k]` either side of strip `strips[k]` [m²].
pub fn strip_area(strips: &[Strip], half_length: &[f64]) -> f64 {
    half_length
        .iter()
        .zip(strips)
        .map(|(l, s)| 2.0 * l * s.width)
        .sum()
}

/// Extent along the surface from the first to the last strip whose load `loads[k]` (of
/// `strips[k]`) is positive, both strips whole [m]; zero when none is loaded.
pub fn loaded_extent(strips: &[Strip], loads: &[f64]) -> f64 {
    let first = loads.iter().position(|&n| n > 0.0);
    let last = loads.iter().rposition(|&n| n > 0.0);
    match (first, last) {
        (Some(a), Some(b)) => {
            let (sa, sb) = (strips[a], strips[b]);
            sb.s - sa.s + 0.5 * (sa.width + sb.width)
        }
        _ => 0.0,
    }
}

/// The runs of strips interpenetrating at `approach` (each run one patch), as index
/// ranges into `strips`.
fn runs(strips: &[Strip], approach: f64) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
    let mut k = 0;
    std::iter::from_fn(move || {
        while k < strips.len() && strips[k].gap >= approach {
            k += 1;
        }
        let first = k;
        while k < strips.len() && strips[k].gap < approach {
            k += 1;
        }
        (k > first).then_some(first..k)
    })
}

/// The patches under a rigid vertical approach `approach` [m] (each run of interpenetrating
/// strips one patch); strips must be ordered along the profile.
pub fn patches_at(
    strips: &[Strip],
    approach: f64,
    material: Material,
    region: PatchRegion,
) -> Vec<PatchLoad> {
    runs(strips, approach)
        .map(|r| patch(&strips[r.clone()], r.start, approach, material, region))
        .collect()
}

/// Vertical force of all patches at `approach` [N]: what [`patches_at`] gives summed, with
/// nothing stored per strip (the secant of [`carry_load`] needs only this).
fn vertical_force(strips: &[Strip], approach: f64, material: Material, region: PatchRegion) -> f64 {
    runs(strips, approach)
        .map(|r| RunForce::of(&strips[r], approach, material, region).vertical)
        .sum()
}

/// What one run of interpenetrating strips carries.
struct RunForce {
    /// Largest normal penetration δ [m].
    delta: f64,
    /// Depth of the virtual region's edge below the largest penetration, `(1 − ε_y) δ` [m].
    cut: f64,
    /// Scale of the strips' half-lengths, `sqrt(ε_x / ε_y)`.
    stretch: f64,
    /// `A` of the force formula [m³] (the sum of the strip weights).
    area_integral: f64,
    normal_force: f64,
    /// Vertical component of the force [N].
    vertical: f64,
}

/// Normal penetration of a strip under the approach [m].
fn penetration(strip: &Strip, approach: f64) -> f64 {
    (approach - strip.gap) * strip.cos_angle
}

/// A strip's half-length `x_l` [m] and weight `(π/2) x_l² w` [m³].
fn half_length_and_weight(strip: &Strip, pen: f64, cut: f64, stretch: f64) -> (f64, f64) {
    let l = stretch * (2.0 * (pen - cut).max(0.0) / strip.curv_x).sqrt();
    (l, 0.5 * std::f64::consts::PI * l * l * strip.width)
}

impl RunForce {
    /// `N = π E* δ A / D`, `A` the sum of the strip weights and `D` of the strip kernels
    /// at the point of largest penetration (one pass, nothing stored).
    fn of(run: &[Strip], approach: f64, material: Material, region: PatchRegion) -> RunForce {
        // The deepest strip and the penetration integral `∫ pen ds`, in one pass.
        let (centre, delta, integral) =
            run.iter()
                .enumerate()
                .fold((0, 0.0, 0.0), |(centre, delta, integral), (k, s)| {
                    let pen = penetration(s, approach);
                    let integral = integral + pen.max(0.0) * s.width;
                    if pen > delta {
                        (k, pen, integral)
                    } else {
                        (centre, delta, integral)
                    }
                });
        let (eps_x, eps_y) = match region {
            PatchRegion::KikPiotrowski => (VIRTUAL_PENETRATION, VIRTUAL_PENETRATION),
            PatchRegion::HertzConsistent if delta > 0.0 => {
                let half_width = 0.75 * integral / delta;
                let lateral = delta / (half_width * half_width);
                hertz_reductions(0.5 * run[centre].curv_x / lateral)
            }
            PatchRegion::HertzConsistent => (0.5, 0.5),
        };
        let cut = (1.0 - eps_y) * delta;
        let stretch = (eps_x / eps_y).sqrt();
        let s0 = run[centre].s;
        let (mut area_integral, mut weighted_cos, mut kernel) = (0.0, 0.0, 0.0);
        for s in run {
            let (l, w) = half_length_and_weight(s, penetration(s, approach), cut, stretch);
            area_integral += w;
            weighted_cos += w * s.cos_angle;
            if l > 0.0 {
                kernel += strip_kernel(l, s.s - s0, s.width);
            }
        }
        let normal_force = if kernel > 0.0 && delta > 0.0 {
            std::f64::consts::PI * material.contact_modulus() * delta * area_integral / kernel
        } else {
            0.0
        };
        let vertical = if area_integral > 0.0 {
            normal_force * weighted_cos / area_integral
        } else {
            0.0
        };
        RunForce {
            delta,
            cut,
            stretch,
            area_integral,
            normal_force,
            vertical,
        }
    }
}

/// One run of interpenetrating strips, strip by strip.
fn patch(
    run: &[Strip],
    first: usize,
    approach: f64,
    material: Material,
    region: PatchRegion,
) -> PatchLoad {
    let force = RunForce::of(run, approach, material, region);
    let (half_length, loads) = run
        .iter()
        .map(|s| {
            let (l, w) =
                half_length_and_weight(s, penetration(s, approach), force.cut, force.stretch);
            let load = if force.area_integral > 0.0 {
                force.normal_force * w / force.area_integral
            } else {
                0.0
            };
            (l, load)
        })
        .unzip();
    PatchLoad {
        first,
        loads,
        half_length,
        penetration: force.delta,
        normal_force: force.normal_force,
    }
}

/// Strips over ±`half_width` [m] in steps `step` of a Hertzian gap: normal gap `s² / (2 R)`
/// across (`lateral_radius` R), contact angle with cosine `cos_angle`, longitudinal relative
/// curvature `curv_x` — a conical wheel on a cylindrical rail head, for checks against Hertz.
pub fn hertzian_strips(
    lateral_radius: f64,
    cos_angle: f64,
    curv_x: f64,
    step: f64,
    half_width: f64,
) -> Vec<Strip> {
    let n = (2.0 * half_width / step).round() as usize + 1;
    (0..n)
        .map(|i| {
            let s = -half_width + i as f64 * step;
            Strip {
                s,
                width: step,
                gap: s * s / (2.0 * lateral_radius) / cos_angle,
                cos_angle,
                curv_x,
            }
        })
        .collect()
}

/// Why the load could not be carried.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElasticError {
    #[error("load {load} N is not carried within {max_approach} m of approach")]
    TooDeep { load: f64, max_approach: f64 },
    #[error("load {0} N must be positive and finite")]
    BadLoad(f64),
}

/// The solution carrying a vertical load.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedContact {
    /// Rigid vertical approach of the wheel [m].
    pub approach: f64,
    pub patches: Vec<PatchLoad>,
}

/// Solves for the rigid vertical approach at which the patches' vertical forces carry
/// `vertical_load` [N], up to an approach of `max_approach` [m]: secant steps on
/// log(force) against log(approach) (the force grows about as approach^1.5), kept inside a
/// bracket that falls back to bisection; to 1e-10 relative in force.
pub fn carry_load(
    strips: &[Strip],
    vertical_load: f64,
    material: Material,
    region: PatchRegion,
    max_approach: f64,
) -> Result<LoadedContact, ElasticError> {
    if !(vertical_load.is_finite() && vertical_load > 0.0) {
        return Err(ElasticError::BadLoad(vertical_load));
    }
    let too_deep = ElasticError::TooDeep {
        load: vertical_load,
        max_approach,
    };
    // The bracket's upper end is only checked to carry the load if the iteration ends on it
    // (the force grows with the approach, so then no approach up to it carries the load).
    let (mut lo, mut hi) = (1e-12_f64, max_approach);
    let target = vertical_load.ln();
    let mut d = 1e-4_f64.min(0.5 * max_approach);
    let mut previous: Option<(f64, f64)> = None;
    for _ in 0..200 {
        let v = vertical_force(strips, d, material, region);
        let residual = if v > 0.0 { v.ln() - target } else { -1e3 };
        if residual.abs() < 1e-10 || hi / lo < 1.0 + 1e-12 {
            if residual < 0.0
                && hi == max_approach
                && vertical_force(strips, max_approach, material, region) < vertical_load
            {
                return Err(too_deep);
            }
            // Scale the loads so that they carry the load exactly.
            let mut patches = patches_at(strips, d, material, region);
            let f = vertical_load / v;
            for p in &mut patches {
                p.normal_force *= f;
                p.loads.iter_mut().for_each(|n| *n *= f);
            }
            return Ok(LoadedContact {
                approach: d,
                patches,
            });
        }
        if residual < 0.0 {
            lo = d;
        } else {
            hi = d;
        }
        let slope = match previous {
            Some((pd, pr)) if v > 0.0 && (d.ln() - pd).abs() > 1e-14 => {
                (residual - pr) / (d.ln() - pd)
            }
            _ => 1.5,
        };
        previous = (v > 0.0).then_some((d.ln(), residual));
        let step = if slope > 0.1 {
            (d.ln() - residual / slope).exp()
        } else {
            f64::NAN
        };
        d = if step > lo && step < hi {
            step
        } else {
            (lo * hi).sqrt()
        };
    }
    Err(too_deep)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hertz_strips(r_y: f64, k_x: f64, step: f64, half: f64) -> Vec<Strip> {
        hertzian_strips(r_y, 1.0, k_x, step, half)
    }

    #[test]
    fn circular_contact_is_hertz_with_half_penetration() {
        // Sphere-like gap (equal curvatures 1/R): the Hertz-consistent rule has ε = 1/2 and
        // its region is Hertz's circle, so N(δ) must be Hertz's (4/3) E* sqrt(R) δ^{3/2} with
        // E* = E/(2(1−ν²)); with Kik and Piotrowski's ε = 0.55 the force is sqrt(2ε) times
        // that (the region radius grows with sqrt(ε)). Checks the kernel integration and the
        // force formula together.
        let r = 0.3;
        let material = Material::from_shear_modulus(8e10, 0.3);
        let strips = hertz_strips(r, 1.0 / r, 2e-6, 4e-3);
        let delta: f64 = 5e-5;
        let hertz = 4.0 / 3.0 * material.contact_modulus() * r.sqrt() * delta.powf(1.5);
        for (region, expected) in [
            (PatchRegion::HertzConsistent, hertz),
            (
                PatchRegion::KikPiotrowski,
                hertz * (2.0 * VIRTUAL_PENETRATION).sqrt(),
            ),
        ] {
            let p = &patches_at(&strips, delta, material, region)[0];
            assert!(
                (p.normal_force / expected - 1.0).abs() < 2e-3,
                "{region:?}: {} vs {}",
                p.normal_force,
                expected
            );
        }
    }

    #[test]
    fn hertz_reductions_are_half_on_a_circle_symmetric_and_interpolated_closely() {
        let (x, y) = hertz_reductions_exact(1.0);
        assert!((x - 0.5).abs() < 1e-9 && (y - 0.5).abs() < 1e-9, "{x} {y}");
        for ratio in [1e-3, 0.0123, 0.2, 0.65, 1.7, 13.0, 400.0, 1e3] {
            let (x, y) = hertz_reductions_exact(ratio);
            let (xi, yi) = hertz_reductions_exact(1.0 / ratio);
            assert!((x - yi).abs() < 1e-9 && (y - xi).abs() < 1e-9, "{ratio}");
            // The longer axis (the smaller curvature) takes the larger share.
            if ratio < 1.0 {
                assert!(x > 0.5 && y < 0.5, "{ratio}: {x} {y}");
            }
            let (tx, ty) = hertz_reductions(ratio);
            assert!(
                (tx - x).abs() < 1e-4 && (ty - y).abs() < 1e-4,
                "{ratio}: table {tx} {ty} vs {x} {y}"
            );
        }
        // Beyond Hertz's admitted range the end values hold.
        assert_eq!(hertz_reductions(1e-6), hertz_reductions(1e-3));
    }

    #[test]
    fn elliptic_gap_gives_the_hertz_ellipse_and_force() {
        // Gap A x² + B y² with A/B = 0.2: region, axes and force are Hertz's.
        let material = Material::from_shear_modulus(8e10, 0.3);
        let (r_y, k_x) = (0.08, 2.0 * 0.2 / (2.0 * 0.08));
        let strips = hertz_strips(r_y, k_x, 2e-6, 4e-3);
        let delta = 6e-5;
        let p = &patches_at(&strips, delta, material, PatchRegion::HertzConsistent)[0];
        let hertz = hertz_shape(k_x, 1.0 / r_y, material).unwrap();
        let n = hertz.normal_force(delta);
        let e = hertz.ellipse(n);
        let semi_a = p.half_length.iter().copied().fold(0.0, f64::max);
        let semi_b = 0.5 * p.width(&strips);
        for (what, ours, theirs) in [
            ("N", p.normal_force, n),
            ("a", semi_a, e.a),
            ("b", semi_b, e.b),
            ("area", p.area(&strips), std::f64::consts::PI * e.a * e.b),
        ] {
            assert!(
                (ours / theirs - 1.0).abs() < 3e-3,
                "{what}: {ours:.5e} vs Hertz {theirs:.5e}"
            );
        }
    }

    #[test]
    fn carry_load_carries_the_load_and_splits_separate_patches() {
        let material = Material::from_shear_modulus(8e10, 0.3);
        let mut strips = hertz_strips(0.3, 2.7, 5e-5, 3e-3);
        let mut second = hertz_strips(0.05, 2.7, 5e-5, 2e-3);
        for s in &mut second {
            s.s += 0.02;
            s.gap += 2e-5;
        }
        // Strips are ordered along the profile: a run of high gap separates the two.
        strips.push(Strip {
            s: 0.01,
            gap: 1.0,
            ..strips[0]
        });
        strips.extend(second);
        let region = PatchRegion::HertzConsistent;
        let solved = carry_load(&strips, 80e3, material, region, 2e-3).unwrap();
        let total: f64 = solved.patches.iter().map(|p| p.vertical(&strips)).sum();
        assert!((total / 80e3 - 1.0).abs() < 1e-9);
        assert_eq!(solved.patches.len(), 2);
        assert!(solved.patches[1].normal_force > 0.0);
        assert!(solved.patches[0].normal_force > solved.patches[1].normal_force);
        assert!(carry_load(&strips, 80e3, material, region, 1e-6).is_err());
        assert!(carry_load(&strips, f64::NAN, material, region, 1e-3).is_err());
    }
}
