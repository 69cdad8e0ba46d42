//! Reference FASTSIM: Kalker's simplified-theory strip algorithm (J.J. Kalker, "A fast
//! algorithm for the simplified theory of rolling contact", Vehicle System Dynamics 11,
//! 1982) on a configurable grid, f64.
//!
//! Axes and signs are those of the [`contact`](super) module: creepages of the wheel relative
//! to the rail, forces of the rail on the wheel, `x` rolling direction, material flowing from
//! the leading edge `x = +a` to the trailing edge `x = -a`.
//!
//! # Model
//! The surface displacement difference is `u = L p` (traction `p` on the wheel), with three
//! flexibilities (Kalker; CONTACT's `simpflex`) chosen so that the small-creepage limit is the
//! linear theory exactly:
//! `L1 = 8a/(3 C11 G)`, `L2 = 8a/(3 C22 G)`, `L3 = pi a sqrt(a/b)/(4 C23 G)`.
//! Steady rolling, no slip: `dp/dx = (xi/L1 - phi y/L3, eta/L2 + phi x/L3)` with `p = 0`
//! at the leading edge. Each strip `y = const` is marched from `x = +a(y)` to `-a(y)`:
//! a trial traction `p - S dx` is kept where its magnitude is within the traction bound
//! `mu p_z` (adhesion) and scaled onto the bound otherwise (slip). The bound is the parabolic
//! `p_z = 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)` (Kalker's choice, best agreement with the exact
//! theory) or, as an option, the Hertzian ellipsoid `3N/(2 pi a b) sqrt(...)`.
//!
//! # Discretisation
//! `strips` strips of equal width with their centre lines at the strip midpoints, the exact
//! ellipse half-length `a(y) = a sqrt(1 - y^2/b^2)` on each, `points` equal elements along
//! it with the traction computed at the element midpoints (the first step is half an
//! element), the stick slope taken at the step midpoint (exact for the spin term, linear in
//! `x`) and the forces summed by the midpoint rule (exact in full adhesion).
//! The strip direction converges fast; the march converges only to first order once the
//! traction direction turns along a strip (spin), hence many more points than strips: the
//! default 64 x 400 grid changes forces by < 0.5% of mu N when halved (test
//! `default_reference_grid_is_converged`).

use super::kalker::{creep_coefficients, CreepCoefficients};
use super::simplified::Patch;
use super::{Creep, Creepage};
use crate::{InputError, Real};
use std::f64::consts::PI;

/// The traction bound `mu p_z` shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TractionBound {
    /// `p_z` parabolic in x and y (FASTSIM's standard).
    #[default]
    Parabolic,
    /// `p_z` the Hertz ellipsoid.
    Elliptic,
}

/// Grid and bound of the reference FASTSIM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimConfig {
    /// Number of strips across the patch (lateral, y); >= 1.
    pub strips: usize,
    /// Number of steps along each strip (rolling direction, x); >= 1.
    pub points: usize,
    pub bound: TractionBound,
}

impl Default for FastsimConfig {
    fn default() -> Self {
        FastsimConfig {
            strips: 64,
            points: 400,
            bound: TractionBound::Parabolic,
        }
    }
}

/// One loaded Hertzian contact patch with its material and friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Semi-axis in the rolling direction [m].
    pub a: f64,
    /// Lateral semi-axis [m].
    pub b: f64,
    /// Normal force N [N].
    pub normal_force: f64,
    /// Shear modulus G [Pa].
    pub shear_modulus: f64,
    /// Poisson's ratio nu [-].
    pub poisson: f64,
    /// Coulomb friction coefficient mu [-].
    pub mu: f64,
}

/// Result of the reference FASTSIM.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FastsimResult {
    pub forces: Creep<f64>,
    /// Fraction of the contact area in adhesion (stick), 0..1.
    pub adhesion_fraction: f64,
}

impl Contact {
    /// Checks every field; the error names the field and its value.
    pub fn validate(&self) -> Result<(), InputError> {
        let positive = [
            ("a", self.a),
            ("b", self.b),
            ("normal_force", self.normal_force),
            ("shear_modulus", self.shear_modulus),
            ("mu", self.mu),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(InputError::parameter(
                    field,
                    value,
                    "must be positive and finite",
                ));
            }
        }
        if !(0.0..=0.5).contains(&self.poisson) {
            return Err(InputError::parameter(
                "poisson",
                self.poisson,
                "must lie in [0, 0.5]",
            ));
        }
        Ok(())
    }

    /// Kalker's C11, C22, C23 for this patch's a/b and Poisson ratio.
    pub fn coefficients(&self) -> Result<CreepCoefficients, InputError> {
        creep_coefficients(self.a / self.b, self.poisson)
    }

    /// The input of the simplified kernel for this contact.
    pub fn patch<R: Real>(&self, coefficients: CreepCoefficients) -> Patch<R> {
        Patch {
            a: R::of(self.a),
            b: R::of(self.b),
            mu_n: R::of(self.mu * self.normal_force),
            g: R::of(self.shear_modulus),
            c11: R::of(coefficients.c11),
            c22: R::of(coefficients.c22),
            c23: R::of(coefficients.c23),
        }
    }
}

/// Validates `contact`, looks up Kalker's coefficients and runs FASTSIM.
pub fn fastsim(
    contact: &Contact,
    creepage: Creepage<f64>,
    config: &FastsimConfig,
) -> Result<FastsimResult, InputError> {
    contact.validate()?;
    for (field, value) in [
        ("xi", creepage.xi),
        ("eta", creepage.eta),
        ("phi", creepage.phi),
    ] {
        if !value.is_finite() {
            return Err(InputError::parameter(
                field,
                value,
                "creepage must be finite",
            ));
        }
    }
    if config.strips == 0 || config.points == 0 {
        return Err(InputError::parameter(
            "fastsim grid",
            format!("{} x {}", config.strips, config.points),
            "needs at least one strip and one point",
        ));
    }
    let coefficients = contact.coefficients()?;
    Ok(fastsim_with_coefficients(
        contact,
        coefficients,
        creepage,
        config,
    ))
}

/// FASTSIM with given coefficients, no validation: a patch without positive a, b, N, G
/// gives zero forces; `strips`/`points` of 0 are treated as 1.
pub fn fastsim_with_coefficients(
    contact: &Contact,
    coefficients: CreepCoefficients,
    creepage: Creepage<f64>,
    config: &FastsimConfig,
) -> FastsimResult {
    let Contact {
        a,
        b,
        normal_force,
        shear_modulus: g,
        mu,
        ..
    } = *contact;
    if !(a > 0.0 && b > 0.0 && normal_force > 0.0 && g > 0.0) {
        return FastsimResult {
            forces: Creep::default(),
            adhesion_fraction: 1.0,
        };
    }
    let slopes = StickSlopes::new(creepage, coefficients, a, b, g);
    let bound = BoundShape::new(config.bound, mu.max(0.0) * normal_force, a, b);
    let strips = config.strips.max(1);
    let dy = 2.0 * b / strips as f64;
    let mut total = StripSums::default();
    for j in 0..strips {
        let y = -b + (j as f64 + 0.5) * dy;
        let half = a * (1.0 - (y / b).powi(2)).sqrt();
        let strip = march_strip(
            &slopes,
            slopes.xi - slopes.phi * y,
            &|x| bound.at(half, x),
            half,
            y,
            config.points.max(1),
        );
        total.add_scaled(&strip, dy);
    }
    FastsimResult {
        forces: Creep {
            fx: total.fx,
            fy: total.fy,
            mz: total.mz,
        },
        adhesion_fraction: (total.stick_area / (PI * a * b)).clamp(0.0, 1.0),
    }
}

/// One strip of a non-elliptic patch for [`fastsim_strips`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchStrip {
    /// Lateral position of the strip's centre line, from the patch's reference point [m].
    pub y: f64,
    /// Strip width [m].
    pub width: f64,
    /// Half-length of the strip in the rolling direction [m].
    pub half_length: f64,
    /// Normal force the strip carries [N] (semi-elliptic along it).
    pub load: f64,
    /// Extra longitudinal creepage of the strip (its rolling radius differs from the one
    /// the patch's creepage was formed with: `(r_patch − r_strip) / r0`).
    pub xi_offset: f64,
}

/// Reference FASTSIM on a patch given strip by strip (the elastic contact's patches): each
/// strip marched over its own half-length under its own semi-elliptic traction bound
/// `μ p(x)`, with its own longitudinal creepage; the flexibilities are those of the
/// equivalent ellipse (`a`, `b` and its Kalker coefficients), as in [`fastsim`]. Forces of
/// the rail on the wheel; `mz` about the reference point.
pub fn fastsim_strips(
    strips: &[PatchStrip],
    ellipse: &Contact,
    coefficients: CreepCoefficients,
    creepage: Creepage<f64>,
    points: usize,
) -> Creep<f64> {
    fastsim_strips_with_bound(
        strips,
        ellipse,
        coefficients,
        creepage,
        points,
        TractionBound::Elliptic,
    )
}

/// [`fastsim_strips`] with the traction bound along each strip semi-elliptic
/// ([`TractionBound::Elliptic`], the strip's own pressure: what [`fastsim_strips`] uses) or
/// parabolic ([`TractionBound::Parabolic`], FASTSIM's law along the strip, peak
/// `3 mu load / (4 half width)`: the same load as the strip's pressure).
pub fn fastsim_strips_with_bound(
    strips: &[PatchStrip],
    ellipse: &Contact,
    coefficients: CreepCoefficients,
    creepage: Creepage<f64>,
    points: usize,
    bound: TractionBound,
) -> Creep<f64> {
    let (a, b, g) = (ellipse.a, ellipse.b, ellipse.shear_modulus);
    let slopes = StickSlopes::new(creepage, coefficients, a, b, g);
    let per_xi = StickSlopes::xi_per_creepage(coefficients, a, g);
    let mut total = StripSums::default();
    for strip in strips
        .iter()
        .filter(|s| s.half_length > 0.0 && s.width > 0.0)
    {
        let half = strip.half_length;
        // Semi-elliptic pressure carrying the strip's load: peak 2 load / (π half width);
        // the parabolic bound with the same load peaks 3π/8 higher.
        let peak = ellipse.mu * 2.0 * strip.load / (PI * half * strip.width);
        let limit = |x: f64| {
            let room = (1.0 - (x / half).powi(2)).max(0.0);
            match bound {
                TractionBound::Elliptic => peak * room.sqrt(),
                TractionBound::Parabolic => 0.375 * PI * peak * room,
            }
        };
        let sums = march_strip(
            &slopes,
            slopes.xi + per_xi * strip.xi_offset - slopes.phi * strip.y,
            &limit,
            half,
            strip.y,
            points.max(1),
        );
        total.add_scaled(&sums, strip.width);
    }
    Creep {
        fx: total.fx,
        fy: total.fy,
        mz: total.mz,
    }
}

/// `dp/dx = (xi - phi y, eta + phi x)` in traction units per metre.
struct StickSlopes {
    xi: f64,
    eta: f64,
    phi: f64,
}

impl StickSlopes {
    /// The rigid slip divided by the flexibilities L1, L2, L3 of the ellipse `a`, `b`.
    fn new(creepage: Creepage<f64>, c: CreepCoefficients, a: f64, b: f64, g: f64) -> Self {
        StickSlopes {
            xi: creepage.xi * 3.0 * c.c11 * g / (8.0 * a),
            eta: creepage.eta * 3.0 * c.c22 * g / (8.0 * a),
            phi: creepage.phi * 4.0 * c.c23 * g * (a * b).sqrt() / (PI * a * a),
        }
    }

    /// The longitudinal slope per unit of longitudinal creepage, `1 / L1` (for offsets).
    fn xi_per_creepage(c: CreepCoefficients, a: f64, g: f64) -> f64 {
        3.0 * c.c11 * g / (8.0 * a)
    }
}

/// `mu p_z(x, y)` as a function of the strip half-length and x.
struct BoundShape {
    kind: TractionBound,
    peak: f64,
    a: f64,
}

impl BoundShape {
    fn new(kind: TractionBound, mu_n: f64, a: f64, b: f64) -> Self {
        let peak = match kind {
            TractionBound::Parabolic => 2.0 * mu_n / (PI * a * b),
            TractionBound::Elliptic => 1.5 * mu_n / (PI * a * b),
        };
        BoundShape { kind, peak, a }
    }

    /// Bound at `x` on a strip of half-length `half`: `1 - x^2/a^2 - y^2/b^2 = (half^2 - x^2)/a^2`.
    fn at(&self, half: f64, x: f64) -> f64 {
        let s = ((half * half - x * x) / (self.a * self.a)).max(0.0);
        match self.kind {
            TractionBound::Parabolic => self.peak * s,
            TractionBound::Elliptic => self.peak * s.sqrt(),
        }
    }
}

/// Integrals over one strip, per unit strip width.
#[derive(Default)]
struct StripSums {
    fx: f64,
    fy: f64,
    mz: f64,
    stick_area: f64,
}

impl StripSums {
    fn add_scaled(&mut self, other: &StripSums, width: f64) {
        self.fx += other.fx * width;
        self.fy += other.fy * width;
        self.mz += other.mz * width;
        self.stick_area += other.stick_area * width;
    }
}

/// Marches one strip at lateral position `y`, half-length `half`, in `points` elements, with
/// longitudinal stick slope `slope_x` and traction bound `limit(x)`: tractions at the element
/// midpoints, rectangle rule (exact for the linear tractions of full adhesion, and no
/// trailing-edge bias).
fn march_strip(
    slopes: &StickSlopes,
    slope_x: f64,
    limit: &dyn Fn(f64) -> f64,
    half: f64,
    y: f64,
    points: usize,
) -> StripSums {
    let dx = 2.0 * half / points as f64;
    let mut sums = StripSums::default();
    let (mut px, mut py, mut x_prev) = (0.0f64, 0.0f64, half);
    for i in 0..points {
        let x = half - (i as f64 + 0.5) * dx;
        let step = x_prev - x;
        let trial_x = px - step * slope_x;
        let trial_y = py - step * (slopes.eta + slopes.phi * 0.5 * (x + x_prev));
        let limit = limit(x);
        let magnitude = trial_x.hypot(trial_y);
        let scale = if magnitude > limit {
            limit / magnitude
        } else {
            sums.stick_area += dx;
            1.0
        };
        (px, py, x_prev) = (trial_x * scale, trial_y * scale, x);
        sums.fx += dx * px;
        sums.fy += dx * py;
        sums.mz += dx * (x * py - y * px);
    }
    sums
}
