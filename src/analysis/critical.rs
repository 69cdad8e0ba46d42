//! Critical speeds of one radius from a speed sweep: the non-linear critical speed v_n (the
//! lowest speed with a sustained limit cycle), v_s (the lowest speed at or above v_n where the
//! motion is unbounded or loses periodicity; where nothing hunts, e.g. a tight curve whose
//! wheelsets run into flange climb, the lowest such speed of the sweep), and the untypical solutions a curved-track study
//! watches for.

use super::RunClass;

/// One swept speed: its class and p-t-p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    pub v_mps: f64,
    pub class: Option<RunClass>,
    pub ptp_m: Option<f64>,
}

/// The critical speeds and flags of one radius.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CriticalSpeeds {
    pub v_n_mps: Option<f64>,
    pub v_s_mps: Option<f64>,
    /// Untypical solutions, e.g. `periodic_below_straight_vn@38`.
    pub flags: Vec<String>,
}

/// Smallest p-t-p of a limit cycle counted as hunting for v_n [m]: periodic solutions below it
/// (e.g. a 0.03 mm vibration in flange contact in a curve) are flagged `micro_cycle` instead.
pub const MIN_HUNTING_PTP_M: f64 = 1e-4;

/// True for a sustained limit cycle that counts as hunting: periodic with p-t-p of at least
/// [`MIN_HUNTING_PTP_M`].
pub fn is_hunting(class: Option<RunClass>, ptp_m: Option<f64>) -> bool {
    class == Some(RunClass::Periodic) && ptp_m.unwrap_or(0.0) >= MIN_HUNTING_PTP_M
}

/// Relative p-t-p change between neighbouring periodic speeds taken as a jump to another
/// periodic solution.
const PERIODIC_JUMP: f64 = 0.5;

/// Evaluates a sweep (any order; sorted by speed here). `straight_v_n` is the straight-track
/// v_n, for the "periodic below the straight-track v_n" flag.
pub fn critical_speeds(points: &[SweepPoint], straight_v_n: Option<f64>) -> CriticalSpeeds {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.v_mps.total_cmp(&b.v_mps));
    let is = |p: &SweepPoint, c: RunClass| p.class == Some(c);
    let hunting = |p: &SweepPoint| is_hunting(p.class, p.ptp_m);
    let micro_cycles = sorted
        .iter()
        .filter(|p| is(p, RunClass::Periodic) && !hunting(p))
        .map(|p| format!("micro_cycle@{}", p.v_mps))
        .collect();
    let v_n = sorted.iter().find(|p| hunting(p)).map(|p| p.v_mps);
    let mut out = CriticalSpeeds {
        v_n_mps: v_n,
        flags: micro_cycles,
        ..CriticalSpeeds::default()
    };
    let from = v_n.unwrap_or(f64::NEG_INFINITY);
    out.v_s_mps = sorted
        .iter()
        .find(|p| p.v_mps >= from && (is(p, RunClass::Unbounded) || is(p, RunClass::Irregular)))
        .map(|p| p.v_mps);
    let Some(v_n) = v_n else { return out };
    if let Some(vs) = straight_v_n {
        for p in sorted.iter().filter(|p| p.v_mps < vs && hunting(p)) {
            out.flags
                .push(format!("periodic_below_straight_vn@{}", p.v_mps));
        }
    }
    let above: Vec<&SweepPoint> = sorted
        .iter()
        .filter(|p| p.v_mps > v_n && out.v_s_mps.is_none_or(|s| p.v_mps < s))
        .collect();
    for p in &above {
        if is(p, RunClass::Stationary) {
            out.flags.push(format!("stationary_above_vn@{}", p.v_mps));
        }
    }
    for w in sorted.windows(2).filter(|w| w[1].v_mps > v_n) {
        let (a, b) = (&w[0], &w[1]);
        match (a.class, b.class) {
            (Some(RunClass::Periodic), Some(RunClass::Stationary)) => out
                .flags
                .push(format!("jump_periodic_to_stationary@{}", b.v_mps)),
            (Some(RunClass::Stationary), Some(RunClass::Periodic)) => out
                .flags
                .push(format!("jump_stationary_to_periodic@{}", b.v_mps)),
            (Some(RunClass::Periodic), Some(RunClass::Periodic)) => {
                if let (Some(pa), Some(pb)) = (a.ptp_m, b.ptp_m) {
                    if (pb - pa).abs() > PERIODIC_JUMP * pa.max(pb) {
                        out.flags
                            .push(format!("jump_periodic_to_periodic@{}", b.v_mps));
                    }
                }
            }
            _ => {}
        }
    }
    for p in sorted
        .iter()
        .filter(|p| p.v_mps > v_n && is(p, RunClass::Irregular))
    {
        out.flags.push(format!("irregular_above_vn@{}", p.v_mps));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(v: f64, class: RunClass, ptp: f64) -> SweepPoint {
        SweepPoint {
            v_mps: v,
            class: Some(class),
            ptp_m: Some(ptp),
        }
    }

    #[test]
    fn finds_vn_vs_and_flags() {
        use RunClass::*;
        let sweep = [
            point(40.0, Stationary, 0.0),
            point(41.0, Periodic, 0.008),
            point(42.0, Stationary, 0.0),
            point(43.0, Periodic, 0.008),
            point(44.0, Periodic, 0.002),
            point(45.0, Irregular, 0.01),
            point(46.0, Unbounded, 0.0),
        ];
        let c = critical_speeds(&sweep, Some(42.5));
        assert_eq!(c.v_n_mps, Some(41.0));
        assert_eq!(c.v_s_mps, Some(45.0));
        for flag in [
            "periodic_below_straight_vn@41",
            "stationary_above_vn@42",
            "jump_periodic_to_stationary@42",
            "jump_stationary_to_periodic@43",
            "jump_periodic_to_periodic@44",
            "irregular_above_vn@45",
        ] {
            assert!(
                c.flags.iter().any(|f| f == flag),
                "missing {flag} in {:?}",
                c.flags
            );
        }
        assert_eq!(
            critical_speeds(&[point(30.0, Stationary, 0.0)], None),
            CriticalSpeeds::default()
        );
        let tiny = critical_speeds(
            &[point(30.0, Periodic, 3e-5), point(31.0, Periodic, 2e-3)],
            None,
        );
        assert_eq!(tiny.v_n_mps, Some(31.0));
        assert_eq!(tiny.flags, vec!["micro_cycle@30".to_string()]);
        // No hunting, but the motion becomes unbounded: v_s without v_n.
        let derails = critical_speeds(
            &[point(40.0, Stationary, 0.0), point(42.0, Unbounded, 0.0)],
            None,
        );
        assert_eq!((derails.v_n_mps, derails.v_s_mps), (None, Some(42.0)));
    }
}
