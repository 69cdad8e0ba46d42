//! Critical speeds of one radius from a speed sweep: the non-linear critical speed v_n (the
//! lowest speed with a sustained limit cycle), v_s (the lowest speed at or above v_n where the
//! motion is unbounded or loses periodicity; where nothing hunts, e.g. a tight curve whose
//! wheelsets run into flange climb, the lowest such speed of the sweep), and the untypical solutions a curved-track study
//! watches for.

use crate::classify::RunClass;

/// One swept speed: its class and p-t-p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    pub v_mps: f64,
    pub class: Option<RunClass>,
    pub ptp_m: Option<f64>,
}

/// The critical speeds and flags of one radius.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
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
/// v_n, for the "periodic below the straight-track v_n" flag. Flags come compacted (see
/// [`compact_flags`]).
pub fn critical_speeds(points: &[SweepPoint], straight_v_n: Option<f64>) -> CriticalSpeeds {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.v_mps.total_cmp(&b.v_mps));
    let is = |p: &SweepPoint, c: RunClass| p.class == Some(c);
    let hunting = |p: &SweepPoint| is_hunting(p.class, p.ptp_m);
    let mut flags: Vec<(&'static str, f64)> = sorted
        .iter()
        .filter(|p| is(p, RunClass::Periodic) && !hunting(p))
        .map(|p| ("micro_cycle", p.v_mps))
        .collect();
    let v_n = sorted.iter().find(|p| hunting(p)).map(|p| p.v_mps);
    let from = v_n.unwrap_or(f64::NEG_INFINITY);
    let v_s = sorted
        .iter()
        .find(|p| p.v_mps >= from && (is(p, RunClass::Unbounded) || is(p, RunClass::Irregular)))
        .map(|p| p.v_mps);
    if let Some(v_n) = v_n {
        flags.extend(flags_above_vn(&sorted, v_n, v_s, straight_v_n));
    }
    let speeds: Vec<f64> = sorted.iter().map(|p| p.v_mps).collect();
    CriticalSpeeds {
        v_n_mps: v_n,
        v_s_mps: v_s,
        flags: compact_flags(&flags, &speeds),
    }
}

/// The flags of a sweep with v_n: hunting below the straight-track v_n, stationary between
/// v_n and v_s, jumps between solutions above v_n, irregular runs above v_n.
fn flags_above_vn(
    sorted: &[SweepPoint],
    v_n: f64,
    v_s: Option<f64>,
    straight_v_n: Option<f64>,
) -> Vec<(&'static str, f64)> {
    let is = |p: &SweepPoint, c: RunClass| p.class == Some(c);
    let mut flags = Vec::new();
    if let Some(vs) = straight_v_n {
        for p in sorted
            .iter()
            .filter(|p| p.v_mps < vs && is_hunting(p.class, p.ptp_m))
        {
            flags.push(("periodic_below_straight_vn", p.v_mps));
        }
    }
    for p in sorted
        .iter()
        .filter(|p| p.v_mps > v_n && v_s.is_none_or(|s| p.v_mps < s))
    {
        if is(p, RunClass::Stationary) {
            flags.push(("stationary_above_vn", p.v_mps));
        }
    }
    for w in sorted.windows(2).filter(|w| w[1].v_mps > v_n) {
        let (a, b) = (&w[0], &w[1]);
        match (a.class, b.class) {
            (Some(RunClass::Periodic), Some(RunClass::Stationary)) => {
                flags.push(("jump_periodic_to_stationary", b.v_mps))
            }
            (Some(RunClass::Stationary), Some(RunClass::Periodic)) => {
                flags.push(("jump_stationary_to_periodic", b.v_mps))
            }
            (Some(RunClass::Periodic), Some(RunClass::Periodic)) => {
                if let (Some(pa), Some(pb)) = (a.ptp_m, b.ptp_m) {
                    if (pb - pa).abs() > PERIODIC_JUMP * pa.max(pb) {
                        flags.push(("jump_periodic_to_periodic", b.v_mps));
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
        flags.push(("irregular_above_vn", p.v_mps));
    }
    flags
}

/// `kind@speed` flags written compactly: per kind (in order of first appearance), runs of
/// speeds that are consecutive in the sweep `speeds` (any order, repeats allowed: one speed
/// per y0) become `kind@first-last`, a lone speed stays `kind@speed`; a flag repeated for
/// several y0 at one speed is written once. E.g. micro cycles at 11, 12, 13 and 20 m/s of a
/// 1 m/s sweep: `micro_cycle@11-13`, `micro_cycle@20`.
pub fn compact_flags(flags: &[(&str, f64)], speeds: &[f64]) -> Vec<String> {
    let mut grid = speeds.to_vec();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let index = |v: f64| grid.partition_point(|&g| g < v);
    let mut kinds: Vec<&str> = Vec::new();
    for (kind, _) in flags {
        if !kinds.contains(kind) {
            kinds.push(kind);
        }
    }
    let mut out = Vec::new();
    for kind in kinds {
        let mut at: Vec<usize> = flags
            .iter()
            .filter(|(k, _)| *k == kind)
            .map(|&(_, v)| index(v))
            .collect();
        at.sort_unstable();
        at.dedup();
        let mut start = 0;
        for i in 1..=at.len() {
            if i == at.len() || at[i] != at[i - 1] + 1 {
                let (first, last) = (grid[at[start]], grid[at[i - 1]]);
                out.push(if start == i - 1 {
                    format!("{kind}@{first}")
                } else {
                    format!("{kind}@{first}-{last}")
                });
                start = i;
            }
        }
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

    #[test]
    fn flags_of_consecutive_speeds_become_ranges() {
        let flags = |list: &[(&'static str, f64)], speeds: &[f64]| compact_flags(list, speeds);
        let one_mps: Vec<f64> = (10..=21).map(f64::from).collect();
        let micro = [11.0, 12.0, 13.0, 20.0].map(|v| ("micro_cycle", v));
        assert_eq!(
            flags(&micro, &one_mps),
            ["micro_cycle@11-13", "micro_cycle@20"]
        );
        // Consecutive in the sweep, whatever its step; a speed not flagged breaks the run.
        let two_mps = [30.0, 32.0, 34.0, 36.0];
        let every_other = [30.0, 32.0, 34.0].map(|v| ("stationary_above_vn", v));
        assert_eq!(flags(&every_other, &two_mps), ["stationary_above_vn@30-34"]);
        let gap = [30.0, 34.0].map(|v| ("stationary_above_vn", v));
        assert_eq!(
            flags(&gap, &two_mps),
            ["stationary_above_vn@30", "stationary_above_vn@34"]
        );
        // Kinds keep their order; repeats (several y0 per speed) are written once.
        let mixed = [
            ("micro_cycle", 11.5),
            ("irregular_above_vn", 12.0),
            ("micro_cycle", 11.5),
            ("micro_cycle", 11.0),
        ];
        let with_y0s = [11.0, 11.0, 11.5, 11.5, 12.0, 12.0];
        assert_eq!(
            flags(&mixed, &with_y0s),
            ["micro_cycle@11-11.5", "irregular_above_vn@12"]
        );
        assert!(flags(&[], &one_mps).is_empty());
    }

    /// A sweep's 37 micro cycles in a row are one entry (they were 37, one per speed).
    #[test]
    fn a_band_of_micro_cycles_is_one_flag() {
        use RunClass::*;
        let mut sweep: Vec<SweepPoint> = (11..=47)
            .map(|v| point(f64::from(v), Periodic, 3e-5))
            .collect();
        sweep.push(point(48.0, Periodic, 2e-3));
        sweep.push(point(50.0, Stationary, 0.0));
        let c = critical_speeds(&sweep, None);
        assert_eq!(c.v_n_mps, Some(48.0));
        assert_eq!(
            c.flags,
            [
                "micro_cycle@11-47",
                "stationary_above_vn@50",
                "jump_periodic_to_stationary@50"
            ]
        );
    }
}
