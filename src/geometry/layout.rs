//! Placing the profiles: rails inclined and spaced to the gauge, wheels spaced by the
//! flange-back distance, both sampled on fine uniform grids for a fast contact search.

use crate::error::InputError;
use crate::profile::{Profile, ProfileKind, Spline};

/// Track and wheelset dimensions that place the profiles (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackLayout {
    /// Track gauge [m], measured between the gauge points of the two rails.
    pub gauge: f64,
    /// Depth of the gauge points below the rail profile's height origin [m] (14 mm in
    /// Europe). The origin is the profile's top-of-rail reference: the crown top for the
    /// built-in rails, the file's `z = 0` for a measured or reference rail.
    pub gauge_depth: f64,
    /// Rail inclination [rad] (atan(1/40) in Europe), rail heads leaning towards the centre.
    pub inclination: f64,
    /// Distance between the back faces of the two wheel flanges [m].
    pub flange_back: f64,
    /// Rolling radius of the left wheel at its taping line [m].
    pub r0_left: f64,
    /// Rolling radius of the right wheel at its taping line [m].
    pub r0_right: f64,
    /// How the wheelset roll enters the contact search.
    pub roll: RollModel,
}

/// Whether the wheelset rolls as a rigid body or each wheel touches its rail independently.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RollModel {
    /// Rigid wheelset: the roll angle is solved so that both wheels touch (the model's
    /// convention, and the physical one).
    Rigid,
    /// Roll neglected: each wheel is lowered onto its rail independently at zero roll. This
    /// is the convention of the EN 15302 Annex E reference Δr functions (their cases with
    /// 920/918 mm wheels are exactly the equal-wheel case plus 1 mm, which a rolling
    /// wheelset cannot give); used by `railstab conicity`.
    Neglected,
}

impl TrackLayout {
    /// European standard track: 1435 mm gauge 14 mm below the top, rails 1:40, flange backs
    /// 1360 mm apart, both wheels of nominal rolling radius `r0`.
    pub fn standard(r0: f64) -> TrackLayout {
        TrackLayout {
            gauge: 1.435,
            gauge_depth: 0.014,
            inclination: (1.0f64 / 40.0).atan(),
            flange_back: 1.360,
            r0_left: r0,
            r0_right: r0,
            roll: RollModel::Rigid,
        }
    }

    /// Checks the dimensions are physical.
    pub fn validate(&self) -> Result<(), InputError> {
        let checks = [
            ("gauge", self.gauge, 0.5, 2.5),
            ("gauge depth", self.gauge_depth, 0.0, 0.03),
            ("inclination", self.inclination, -0.2, 0.2),
            ("flange-back distance", self.flange_back, 0.4, 2.5),
            ("left rolling radius", self.r0_left, 0.1, 1.5),
            ("right rolling radius", self.r0_right, 0.1, 1.5),
        ];
        for (name, value, lo, hi) in checks {
            if !value.is_finite() || value < lo || value > hi {
                return Err(InputError::parameter(
                    name,
                    value,
                    format!("expected a value in [{lo}, {hi}] (SI units: m, rad)"),
                ));
            }
        }
        if self.flange_back >= self.gauge {
            return Err(InputError::parameter(
                "flange-back distance",
                self.flange_back,
                format!("must be smaller than the gauge {}", self.gauge),
            ));
        }
        Ok(())
    }
}

/// Which wheel and rail of the wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelSide {
    Left,
    Right,
}

impl WheelSide {
    /// +1 for the left side, -1 for the right: maps profile `y` (field side positive) to track
    /// `y` (left positive).
    pub fn sign(self) -> f64 {
        match self {
            WheelSide::Left => 1.0,
            WheelSide::Right => -1.0,
        }
    }
}

/// A profile sampled on a uniform grid with value and slope, evaluated by cubic Hermite
/// interpolation (O(1) lookup, smooth enough for a gap minimisation).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledCurve {
    pub start: f64,
    pub step: f64,
    pub z: Vec<f64>,
    pub dz: Vec<f64>,
    pub d2z: Vec<f64>,
    /// Per interval what [`Self::eval`] reads: `[z0, h dz0, z1, h dz1]` (one load, one
    /// bounds check per evaluation; the contact search's innermost operation).
    cells: Vec<[f64; 4]>,
    inv_step: f64,
}

impl SampledCurve {
    fn from_spline(spline: &Spline, start: f64, end: f64, step: f64) -> SampledCurve {
        let n = ((end - start) / step).floor() as usize + 1;
        let (mut z, mut dz, mut d2z) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for i in 0..n {
            let p = spline.eval(start + i as f64 * step);
            z.push(p.z);
            dz.push(p.dz);
            d2z.push(p.d2z);
        }
        let cells = (0..n - 1)
            .map(|i| [z[i], dz[i] * step, z[i + 1], dz[i + 1] * step])
            .collect();
        SampledCurve {
            start,
            step,
            z,
            dz,
            d2z,
            cells,
            inv_step: 1.0 / step,
        }
    }

    /// Lateral end of the sampled range.
    pub fn end(&self) -> f64 {
        self.start + (self.z.len() - 1) as f64 * self.step
    }

    /// Position of sample `i`.
    pub fn position(&self, i: usize) -> f64 {
        self.start + i as f64 * self.step
    }

    /// True when `t` lies inside the sampled range.
    pub fn contains(&self, t: f64) -> bool {
        t >= self.start && t <= self.end()
    }

    /// Interval index and fraction within it of `t` (clamped to the range).
    #[inline]
    fn locate(&self, t: f64) -> (usize, f64) {
        let last = self.cells.len();
        let u = ((t - self.start) * self.inv_step).clamp(0.0, last as f64);
        let i = (u as usize).min(last - 1);
        (i, u - i as f64)
    }

    /// Value and slope at `t` (clamped to the range).
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let (i, f) = self.locate(t);
        let [z0, m0, z1, m1] = self.cells[i];
        let f2 = f * f;
        let f3 = f2 * f;
        let z = (2.0 * f3 - 3.0 * f2 + 1.0) * z0
            + (f3 - 2.0 * f2 + f) * m0
            + (-2.0 * f3 + 3.0 * f2) * z1
            + (f3 - f2) * m1;
        let dz = ((6.0 * f2 - 6.0 * f) * z0
            + (3.0 * f2 - 4.0 * f + 1.0) * m0
            + (-6.0 * f2 + 6.0 * f) * z1
            + (3.0 * f2 - 2.0 * f) * m1)
            * self.inv_step;
        (z, dz)
    }

    /// Second derivative at `t` (linear between samples).
    pub fn second_derivative(&self, t: f64) -> f64 {
        let (i, f) = self.locate(t);
        self.d2z[i] * (1.0 - f) + self.d2z[i + 1] * f
    }
}

/// Sampling step of the positioned profiles [m].
pub const SAMPLE_STEP: f64 = 2.0e-5;

/// A rail positioned in its own mirrored frame: inclined about its profile origin, lateral
/// coordinate `s` measured from the track centre line outwards (so the gauge point is at
/// `s = gauge / 2`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedRail {
    pub curve: SampledCurve,
    /// Lateral position of the rail profile's own origin in the outward frame [m].
    pub origin_s: f64,
    /// Applied inclination [rad].
    pub inclination: f64,
    /// Its sine and cosine.
    inclination_sin_cos: (f64, f64),
}

impl PlacedRail {
    /// Sine and cosine of the applied inclination.
    pub fn inclination_sin_cos(&self) -> (f64, f64) {
        self.inclination_sin_cos
    }
}

/// A wheel placed on the axle: profile coordinate `s` (field side positive) sits at axle
/// distance `offset + s` from the wheelset centre; radius `r0 - w(s)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedWheel {
    pub curve: SampledCurve,
    pub offset: f64,
    pub r0: f64,
}

/// Both wheels and both rails, placed and sampled: the input of the contact search.
#[derive(Debug, Clone)]
pub struct ContactPair {
    pub layout: TrackLayout,
    pub wheel_name: String,
    pub rail_name: String,
    pub left_wheel: PlacedWheel,
    pub right_wheel: PlacedWheel,
    pub left_rail: PlacedRail,
    pub right_rail: PlacedRail,
}

impl ContactPair {
    /// A symmetric pair: the same wheel profile on both wheels, the same rail on both sides.
    pub fn new(
        wheel: &Profile,
        rail: &Profile,
        layout: TrackLayout,
    ) -> Result<ContactPair, InputError> {
        ContactPair::asymmetric(wheel, wheel, rail, rail, layout)
    }

    /// A pair with possibly different profiles left and right (worn wheels, EN 15302 case E9).
    pub fn asymmetric(
        left_wheel: &Profile,
        right_wheel: &Profile,
        left_rail: &Profile,
        right_rail: &Profile,
        layout: TrackLayout,
    ) -> Result<ContactPair, InputError> {
        layout.validate()?;
        for (p, kind) in [
            (left_wheel, ProfileKind::Wheel),
            (right_wheel, ProfileKind::Wheel),
            (left_rail, ProfileKind::Rail),
            (right_rail, ProfileKind::Rail),
        ] {
            if p.kind != kind {
                return Err(InputError::file(
                    &p.name,
                    format!("expected a {kind:?} profile, got a {:?} profile", p.kind),
                ));
            }
        }
        let name = |l: &Profile, r: &Profile| {
            if l.name == r.name {
                l.name.clone()
            } else {
                format!("{}/{}", l.name, r.name)
            }
        };
        Ok(ContactPair {
            layout,
            wheel_name: name(left_wheel, right_wheel),
            rail_name: name(left_rail, right_rail),
            left_wheel: place_wheel(left_wheel, &layout, layout.r0_left),
            right_wheel: place_wheel(right_wheel, &layout, layout.r0_right),
            left_rail: place_rail(left_rail, &layout)?,
            right_rail: place_rail(right_rail, &layout)?,
        })
    }

    pub fn wheel(&self, side: WheelSide) -> &PlacedWheel {
        match side {
            WheelSide::Left => &self.left_wheel,
            WheelSide::Right => &self.right_wheel,
        }
    }

    pub fn rail(&self, side: WheelSide) -> &PlacedRail {
        match side {
            WheelSide::Left => &self.left_rail,
            WheelSide::Right => &self.right_rail,
        }
    }

    /// True when the right wheel and rail are exactly the left ones (profiles, placement,
    /// radius): the contact at (−y_rel, −yaw) is then the mirror image of the one at
    /// (y_rel, yaw) (see `geometry::mirror`).
    pub fn is_mirror_symmetric(&self) -> bool {
        self.left_wheel == self.right_wheel && self.left_rail == self.right_rail
    }
}

fn place_wheel(wheel: &Profile, layout: &TrackLayout, r0: f64) -> PlacedWheel {
    let (start, end) = wheel.y_range();
    let spline = wheel.spline();
    // The flange back is the profile's innermost point.
    PlacedWheel {
        curve: SampledCurve::from_spline(&spline, start, end, SAMPLE_STEP),
        offset: layout.flange_back / 2.0 - start,
        r0,
    }
}

fn place_rail(rail: &Profile, layout: &TrackLayout) -> Result<PlacedRail, InputError> {
    let alpha = layout.inclination - rail.built_in_inclination;
    let (c, s) = (alpha.cos(), alpha.sin());
    // Rotate counter-clockwise in the (field-side, up) frame: the gauge side goes down,
    // the head leans towards the track centre.
    let rotated: Vec<(f64, f64)> = rail
        .y
        .iter()
        .zip(&rail.z)
        .map(|(&y, &z)| (y * c - z * s, y * s + z * c))
        .collect();
    if rotated.windows(2).any(|w| w[1].0 <= w[0].0) {
        return Err(InputError::file(
            &rail.name,
            format!("rail profile is not single-valued after inclination by {alpha:.5} rad"),
        ));
    }
    let y: Vec<f64> = rotated.iter().map(|p| p.0).collect();
    let z: Vec<f64> = rotated.iter().map(|p| p.1).collect();
    let spline = Spline::interpolate(&y, &z);
    let mut curve = SampledCurve::from_spline(&spline, y[0], y[y.len() - 1], SAMPLE_STEP);
    let gauge_s = gauge_point(&curve, -layout.gauge_depth).ok_or_else(|| {
        InputError::file(
            &rail.name,
            format!(
                "rail head does not reach {:.1} mm below its height origin on the gauge side (no gauge point)",
                layout.gauge_depth * 1e3
            ),
        )
    })?;
    let origin_s = layout.gauge / 2.0 - gauge_s;
    curve.start += origin_s;
    Ok(PlacedRail {
        curve,
        origin_s,
        inclination: alpha,
        inclination_sin_cos: alpha.sin_cos(),
    })
}

/// Innermost lateral position where the rail surface crosses `depth` (negative) on its
/// gauge side, searched from the top of rail inwards.
fn gauge_point(curve: &SampledCurve, depth: f64) -> Option<f64> {
    let top = curve
        .z
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, &v)| {
            if v > best.1 {
                (i, v)
            } else {
                best
            }
        })
        .0;
    (1..=top).rev().find_map(|i| {
        let (za, zb) = (curve.z[i - 1], curve.z[i]);
        (za <= depth && zb > depth).then(|| {
            let t = curve.start + (i - 1) as f64 * curve.step;
            t + curve.step * (depth - za) / (zb - za)
        })
    })
}
