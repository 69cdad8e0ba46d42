//! The rigid contact problem for one wheelset pose: per wheel the point of minimum gap to
//! its rail (with the yaw-induced contact lead), and the roll angle at which both wheels
//! touch at once.
//!
//! For a wheel slice of radius `r` at axle coordinate `η` the point on its circle that can
//! touch the rail is where the circle's tangent in the track cross-section matches the local
//! slope `h'`; with roll `φ` and yaw `ψ` that is the angle `θ` (from the bottom, forwards)
//! with `tan θ = h' sin ψ / (cos φ + h' sin φ cos ψ)`, which gives the longitudinal contact
//! lead `x`. The slice's gap is its height above the rail surface at the lateral position
//! where that point lands. The minimum over slices (coarse scan, fine scan around the two best
//! candidates, parabolic refinement) is the contact; the roll follows from equal gaps on both
//! sides (safeguarded Newton, exact derivative by the envelope theorem).

use super::layout::{ContactPair, PlacedRail, PlacedWheel, RollModel, WheelSide, SAMPLE_STEP};

/// Contact of one wheel, in that wheel's own outward frame (mirrored for the right wheel).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelContact {
    /// Rolling radius at the contact point [m].
    pub rolling_radius: f64,
    /// Contact angle [rad]: slope of the contact plane, positive rising outwards, so flange
    /// contact is large and positive on either wheel.
    pub contact_angle: f64,
    /// Lateral contact position on the wheel profile (profile coordinate) [m].
    pub y_wheel: f64,
    /// Lateral contact position on the rail profile (profile coordinate) [m].
    pub y_rail: f64,
    /// Longitudinal shift of the contact point ahead of the axle due to yaw [m].
    pub x_lead: f64,
    /// Lateral distance of the contact point from the wheelset centre, outwards [m].
    pub lateral_arm: f64,
    /// Relative curvature sum in the rolling direction, 1/R_wheel + 1/R_rail [1/m].
    pub curv_x: f64,
    /// Relative curvature sum across, 1/R_wheel + 1/R_rail, convex positive [1/m].
    pub curv_y: f64,
}

/// A wheel's second-lowest contact candidate (tread and flange, or two tread zones) and how
/// much further it is from touching than the contact point: the model shares the load
/// between the two elastically when that gap is within the Hertz approach.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SecondContact {
    pub contact: WheelContact,
    /// Gap of this candidate minus the contact point's gap, vertical, >= 0 [m].
    pub extra_gap: f64,
}

/// The solved pose: both contacts, the roll and the axle height.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactSolution {
    pub left: WheelContact,
    pub right: WheelContact,
    /// Second candidates `[left, right]`.
    pub second: [Option<SecondContact>; 2],
    /// Wheelset roll angle [rad], positive lifting the left wheel.
    pub roll: f64,
    /// Height of the axle centre above the rails' height origin [m] (the mean of both
    /// wheels' heights when the roll is neglected).
    pub axle_height: f64,
}

impl ContactSolution {
    /// Rolling-radius difference r_left - r_right [m].
    pub fn delta_r(&self) -> f64 {
        self.left.rolling_radius - self.right.rolling_radius
    }
}

/// Why a pose has no contact solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("no contact on the {side:?} wheel at y_rel = {y_rel:.5} m, yaw = {yaw:.5} rad: wheel and rail profiles do not overlap")]
    NoOverlap {
        side: WheelSide,
        y_rel: f64,
        yaw: f64,
    },
    #[error("contact roll did not converge at y_rel = {y_rel:.5} m, yaw = {yaw:.5} rad")]
    NoConvergence { y_rel: f64, yaw: f64 },
}

/// One candidate point on a wheel: its gap, where it touches, and the gap's roll derivative.
#[derive(Debug, Clone, Copy)]
struct Probe {
    gap: f64,
    s_wheel: f64,
    s_rail: f64,
    x: f64,
    eta: f64,
    dgap_droll: f64,
}

/// The pose of the wheelset relative to the track, with the sines, cosines and tangent every
/// probe of a scan needs (computed once per pose, not once per probe).
#[derive(Debug, Clone, Copy)]
struct Pose {
    y: f64,
    yaw: f64,
    roll: f64,
    sin_roll: f64,
    cos_roll: f64,
    tan_roll: f64,
    sin_yaw: f64,
    cos_yaw: f64,
}

impl Pose {
    fn new(y: f64, yaw: f64, roll: f64) -> Pose {
        let (sin_roll, cos_roll) = roll.sin_cos();
        let (sin_yaw, cos_yaw) = yaw.sin_cos();
        Pose {
            y,
            yaw,
            roll,
            sin_roll,
            cos_roll,
            tan_roll: roll.tan(),
            sin_yaw,
            cos_yaw,
        }
    }
}

/// The probe of the wheel slice at profile position `s` (the wheel profile's value and
/// slope there `w`, `dw`).
fn probe(
    wheel: &PlacedWheel,
    rail: &PlacedRail,
    side: WheelSide,
    pose: Pose,
    s: f64,
    (w, dw): (f64, f64),
) -> Option<Probe> {
    let sigma = side.sign();
    let r = wheel.r0 - w;
    let eta = sigma * (wheel.offset + s);
    let (sf, cf, sp, cp) = (pose.sin_roll, pose.cos_roll, pose.sin_yaw, pose.cos_yaw);
    // slope = tan(atan(sigma dw) + roll) = (t + tan roll) / (1 − t tan roll) (the addition
    // formula; |dw tan roll| << 1 on a profile) and tan θ = slope sin ψ / (cos φ + slope
    // sin φ cos ψ), both fractions kept as numerator and denominator: one square root and
    // one division give cos θ and sin θ.
    let t = sigma * dw;
    let (slope_num, slope_den) = (t + pose.tan_roll, 1.0 - t * pose.tan_roll);
    let tan_num = slope_num * sp;
    let tan_den = slope_den * cf + slope_num * sf * cp;
    let inv_hyp = 1.0 / (tan_num * tan_num + tan_den * tan_den).sqrt();
    let cos_theta = tan_den.abs() * inv_hyp;
    let sin_theta = tan_num * tan_den.signum() * inv_hyp;
    let across = eta * cf + r * cos_theta * sf;
    let y_t = pose.y + r * sin_theta * sp + across * cp;
    let z_t = eta * sf - r * cos_theta * cf;
    let s_rail = sigma * y_t;
    if !rail.curve.contains(s_rail) {
        return None;
    }
    let (h, dh_out) = rail.curve.eval(s_rail);
    let rail_slope = sigma * dh_out; // dz/dy in the track frame
    let dz_droll = eta * cf + r * cos_theta * sf;
    let dy_droll = (-eta * sf + r * cos_theta * cf) * cp;
    Some(Probe {
        gap: z_t - h,
        s_wheel: s,
        s_rail,
        x: r * sin_theta * cp - across * sp,
        eta,
        dgap_droll: dz_droll - rail_slope * dy_droll,
    })
}

/// The probe of the wheel slice at profile position `s`, anywhere on the profile.
fn probe_at(
    wheel: &PlacedWheel,
    rail: &PlacedRail,
    side: WheelSide,
    pose: Pose,
    s: f64,
) -> Option<Probe> {
    probe(wheel, rail, side, pose, s, wheel.curve.eval(s))
}

/// The probe of the wheel slice at profile sample `i` (the sampled value and slope, no
/// interpolation).
fn probe_sample(
    wheel: &PlacedWheel,
    rail: &PlacedRail,
    side: WheelSide,
    pose: Pose,
    i: usize,
) -> Option<Probe> {
    let c = &wheel.curve;
    probe(wheel, rail, side, pose, c.position(i), (c.z[i], c.dz[i]))
}

/// Number of fine samples in one coarse step of the scan.
const COARSE: usize = 25;

/// Minimum separation along the wheel profile of two distinct contact candidates [m].
const DISTINCT_CANDIDATES: f64 = 1e-3;

/// Wheel-profile positions and gaps of the two lowest local gap minima of one wheel at
/// `pose`, lowest first (the second only when it lies at least 1 mm from the first).
fn wheel_candidates(pair: &ContactPair, side: WheelSide, pose: Pose) -> Vec<(f64, f64)> {
    let wheel = pair.wheel(side);
    let rail = pair.rail(side);
    let n = wheel.curve.z.len();
    let position = |i: f64| wheel.curve.start + i * SAMPLE_STEP;
    let gap = |i: usize| probe_sample(wheel, rail, side, pose, i).map_or(f64::INFINITY, |p| p.gap);
    // Coarse scan: keep the two lowest local minima (tread and flange may compete).
    let coarse: Vec<(usize, f64)> = (0..n).step_by(COARSE).map(|i| (i, gap(i))).collect();
    let mut candidates: Vec<(usize, f64)> = (0..coarse.len())
        .filter(|&k| {
            let g = coarse[k].1;
            g.is_finite()
                && (k == 0 || coarse[k - 1].1 >= g)
                && (k + 1 == coarse.len() || coarse[k + 1].1 >= g)
        })
        .map(|k| coarse[k])
        .collect();
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    candidates.truncate(2);
    let mut found: Vec<(f64, f64)> = Vec::with_capacity(2);
    for (centre, _) in candidates {
        // Fine scan around the candidate, then a parabola through the three best samples.
        let lo = centre.saturating_sub(COARSE);
        let hi = (centre + COARSE).min(n - 1);
        let (k, g) = (lo..=hi)
            .map(|i| (i, gap(i)))
            .fold(
                (centre, f64::INFINITY),
                |b, c| if c.1 < b.1 { c } else { b },
            );
        if !g.is_finite() {
            continue;
        }
        let mut at = k as f64;
        if k > 0 && k + 1 < n {
            let (a, c) = (gap(k - 1), gap(k + 1));
            let curvature = a - 2.0 * g + c;
            if curvature > 0.0 && a.is_finite() && c.is_finite() {
                at += (0.5 * (a - c) / curvature).clamp(-1.0, 1.0);
            }
        }
        let refined = probe_at(wheel, rail, side, pose, position(at)).map_or(g, |p| p.gap.min(g));
        let s = if refined < g {
            position(at)
        } else {
            position(k as f64)
        };
        found.push((s, refined.min(g)));
    }
    found.sort_by(|a, b| a.1.total_cmp(&b.1));
    if found.len() == 2 && (found[0].0 - found[1].0).abs() < DISTINCT_CANDIDATES {
        found.truncate(1);
    }
    found
}

impl ContactPair {
    /// Solves the contact for lateral shift `y_rel` [m] and yaw `yaw` [rad], starting the
    /// roll iteration at `roll_guess`.
    pub fn solve(
        &self,
        y_rel: f64,
        yaw: f64,
        roll_guess: f64,
    ) -> Result<ContactSolution, GeometryError> {
        if self.layout.roll == RollModel::Neglected {
            let pose = Pose::new(y_rel, yaw, 0.0);
            let left = self.contact_probe(WheelSide::Left, pose)?;
            let right = self.contact_probe(WheelSide::Right, pose)?;
            return Ok(self.solution(pose, &left, &right));
        }
        let (mut lo, mut hi) = (-0.1, 0.1);
        let mut roll = roll_guess.clamp(lo, hi);
        for _ in 0..80 {
            let pose = Pose::new(y_rel, yaw, roll);
            let left = self.contact_probe(WheelSide::Left, pose)?;
            let right = self.contact_probe(WheelSide::Right, pose)?;
            let f = left.0.gap - right.0.gap;
            if f.abs() < 1e-12 || hi - lo < 1e-13 {
                return Ok(self.solution(pose, &left, &right));
            }
            if f > 0.0 {
                hi = roll;
            } else {
                lo = roll;
            }
            let slope = left.0.dgap_droll - right.0.dgap_droll;
            let newton = roll - f / slope;
            roll = if slope > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        Err(GeometryError::NoConvergence { y_rel, yaw })
    }

    /// The contact probe of one wheel and, when there is one, its second candidate.
    fn contact_probe(
        &self,
        side: WheelSide,
        pose: Pose,
    ) -> Result<(Probe, Option<Probe>), GeometryError> {
        let no_overlap = GeometryError::NoOverlap {
            side,
            y_rel: pose.y,
            yaw: pose.yaw,
        };
        let candidates = wheel_candidates(self, side, pose);
        let at = |k: usize| {
            candidates
                .get(k)
                .and_then(|c| probe_at(self.wheel(side), self.rail(side), side, pose, c.0))
        };
        let first = at(0).ok_or(no_overlap)?;
        Ok((first, at(1)))
    }

    fn solution(
        &self,
        pose: Pose,
        left: &(Probe, Option<Probe>),
        right: &(Probe, Option<Probe>),
    ) -> ContactSolution {
        let second = |side: WheelSide, (first, other): &(Probe, Option<Probe>)| {
            other.map(|p| SecondContact {
                contact: self.describe(side, pose, &p),
                extra_gap: (p.gap - first.gap).max(0.0),
            })
        };
        ContactSolution {
            left: self.describe(WheelSide::Left, pose, &left.0),
            right: self.describe(WheelSide::Right, pose, &right.0),
            second: [
                second(WheelSide::Left, left),
                second(WheelSide::Right, right),
            ],
            roll: pose.roll,
            axle_height: -0.5 * (left.0.gap + right.0.gap),
        }
    }

    fn describe(&self, side: WheelSide, pose: Pose, p: &Probe) -> WheelContact {
        let wheel = self.wheel(side);
        let rail = self.rail(side);
        let (w, dw) = wheel.curve.eval(p.s_wheel);
        let d2w = wheel.curve.second_derivative(p.s_wheel);
        let (h, dh) = rail.curve.eval(p.s_rail);
        let d2h = rail.curve.second_derivative(p.s_rail);
        let r = wheel.r0 - w;
        // sqrt(1 + slope²) of both profiles: 1 / cos of the profile angle, and the
        // curvature's (1 + slope²)^(3/2).
        let (wheel_sec, rail_sec) = ((1.0 + dw * dw).sqrt(), (1.0 + dh * dh).sqrt());
        WheelContact {
            rolling_radius: r,
            contact_angle: dw.atan() + side.sign() * pose.roll,
            y_wheel: p.s_wheel,
            y_rail: rail_profile_y(rail, p.s_rail, h),
            x_lead: p.x,
            lateral_arm: side.sign() * p.eta,
            curv_x: 1.0 / (wheel_sec * r),
            curv_y: d2w / (wheel_sec * wheel_sec * wheel_sec)
                - d2h / (rail_sec * rail_sec * rail_sec),
        }
    }
}

/// Converts an outward track-frame rail position `s_out` (rail height `h` there) back to
/// the rail profile's own coordinate.
fn rail_profile_y(rail: &PlacedRail, s_out: f64, h: f64) -> f64 {
    let (sin, cos) = rail.inclination_sin_cos();
    (s_out - rail.origin_s) * cos + h * sin
}

/// One slice of a wheel at a pose, for the elastic contact: its vertical gap to the rail and
/// what the strip integration needs; [`ContactPair::describe_slice`] gives the rest.
#[derive(Debug, Clone, Copy)]
pub struct WheelSlice {
    /// Vertical gap to the rail [m] (the pose's common gap is not removed).
    pub gap: f64,
    /// Slope of the wheel profile there (`dz/dy` in the wheel's own outward frame).
    pub profile_slope: f64,
    /// Cosine of the slice's contact angle (profile angle plus the side's roll).
    pub cos_angle: f64,
    /// Relative curvature in the rolling direction, `cos(profile angle) / r` [1/m].
    pub curv_x: f64,
    probe: Probe,
}

/// Coarse-scan spacing of [`ContactPair::wheel_slices`], in profile samples (1 mm: within a
/// cell a profile of curvature radius >= 5 mm dips at most 25 µm below its ends, far less
/// than the window).
const SLICE_SCAN: usize = 50;

impl ContactPair {
    /// The slices of one wheel every `stride` profile samples at the pose (`y_rel`, `yaw`,
    /// `roll`), in profile order: `None` where a slice does not land on the rail or lies in
    /// a 1 mm scan cell whose two ends are both more than `gap_window` [m] above the
    /// wheel's lowest scanned gap (a smooth profile cannot dip by that much inside a cell).
    pub fn wheel_slices(
        &self,
        side: WheelSide,
        y_rel: f64,
        yaw: f64,
        roll: f64,
        stride: usize,
        gap_window: f64,
    ) -> Vec<Option<WheelSlice>> {
        let pose = Pose::new(y_rel, yaw, roll);
        let wheel = self.wheel(side);
        let rail = self.rail(side);
        let n = wheel.curve.z.len();
        let gap =
            |i: usize| probe_sample(wheel, rail, side, pose, i).map_or(f64::INFINITY, |p| p.gap);
        let scan: Vec<f64> = (0..n).step_by(SLICE_SCAN).map(gap).collect();
        let lowest = scan.iter().copied().fold(f64::INFINITY, f64::min);
        let near = |i: usize| {
            let k = i / SLICE_SCAN;
            let ends = [scan[k], *scan.get(k + 1).unwrap_or(&scan[k])];
            ends.iter().any(|&g| g < lowest + gap_window)
        };
        let (sin_roll, cos_roll) = (side.sign() * pose.roll).sin_cos();
        (0..n)
            .step_by(stride.max(1))
            .map(|i| {
                if !near(i) {
                    return None;
                }
                probe_sample(wheel, rail, side, pose, i).map(|p| {
                    let (w, dw) = (wheel.curve.z[i], wheel.curve.dz[i]);
                    // cos and sin of the profile angle atan(dw), then of the contact angle
                    // (profile angle plus the side's roll) by the addition formula.
                    let cos_profile = 1.0 / (1.0 + dw * dw).sqrt();
                    let sin_profile = dw * cos_profile;
                    WheelSlice {
                        gap: p.gap,
                        profile_slope: dw,
                        cos_angle: cos_profile * cos_roll - sin_profile * sin_roll,
                        curv_x: cos_profile / (wheel.r0 - w),
                        probe: p,
                    }
                })
            })
            .collect()
    }

    /// The full contact description of a slice from [`Self::wheel_slices`] at the same pose.
    pub fn describe_slice(
        &self,
        side: WheelSide,
        y_rel: f64,
        yaw: f64,
        roll: f64,
        slice: &WheelSlice,
    ) -> WheelContact {
        self.describe(side, Pose::new(y_rel, yaw, roll), &slice.probe)
    }
}
