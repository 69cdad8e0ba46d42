//! Bifurcation diagrams of speed sweeps (`map_max.svg`, `map_ptp.svg`, `bifurcation_*.svg`),
//! drawn as bifurcation plots are: each radius's branch a line up to its v_s, its last point
//! (the end of the branch) a square, v_n a diamond on it; unbounded runs (their value up to
//! the stop) crosses and bounded runs above v_s rings, in the branch's colour, never joined
//! into the line.

use super::svg::{Panel, Series, Style, Symbol};
use crate::analysis::critical::CriticalSpeeds;
use crate::analysis::map::MapResult;

/// One swept speed of a branch: its value in the diagram's unit (`None`: nothing to draw,
/// e.g. a failed case) and whether the run was unbounded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepValue {
    pub v_mps: f64,
    pub value: Option<f64>,
    pub unbounded: bool,
}

/// One radius's sweep and critical speeds.
#[derive(Debug, Clone)]
pub struct Branch<'a> {
    pub label: String,
    pub points: Vec<SweepValue>,
    pub critical: &'a CriticalSpeeds,
}

/// How each point of a branch is drawn.
#[derive(Debug, Default, PartialEq)]
struct Parts {
    line: Vec<(f64, f64)>,
    end: Vec<(f64, f64)>,
    v_n: Vec<(f64, f64)>,
    unbounded: Vec<(f64, f64)>,
    beyond: Vec<(f64, f64)>,
}

/// Splits a branch: bounded points up to v_s (all of them without a v_s) make the line,
/// whose last point is its end when there is a v_s; v_n's point; unbounded points; bounded
/// points above v_s.
fn parts(branch: &Branch) -> Parts {
    let mut points: Vec<(f64, f64, bool)> = branch
        .points
        .iter()
        .filter_map(|p| Some((p.v_mps, p.value.filter(|v| v.is_finite())?, p.unbounded)))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let v_s = branch.critical.v_s_mps;
    let mut out = Parts::default();
    for &(v, value, unbounded) in &points {
        let target = if unbounded {
            &mut out.unbounded
        } else if v_s.is_some_and(|s| v > s) {
            &mut out.beyond
        } else {
            &mut out.line
        };
        target.push((v, value));
    }
    if v_s.is_some() {
        out.end.extend(out.line.last().copied());
    }
    if let Some(v_n) = branch.critical.v_n_mps {
        out.v_n
            .extend(out.line.iter().copied().filter(|p| p.0 == v_n));
    }
    out
}

/// The diagram of `branches`: one line per branch (in the legend) with its symbols in the
/// same colour, and a key to the symbols that occur.
pub fn sweep_panel(title: &str, y_label: &str, branches: &[Branch]) -> Panel {
    let mut panel = Panel::new(title, "v [m/s]", y_label);
    let mut companions = Vec::new();
    let mut used = [false; 4];
    for (k, branch) in branches.iter().enumerate() {
        let p = parts(branch);
        panel
            .series
            .push(Series::new(branch.label.clone(), p.line, Style::Line));
        let symbols = [
            (Symbol::Square, p.end),
            (Symbol::Diamond, p.v_n),
            (Symbol::Cross, p.unbounded),
            (Symbol::Ring, p.beyond),
        ];
        for (i, (symbol, points)) in symbols.into_iter().enumerate() {
            if !points.is_empty() {
                used[i] = true;
                companions.push(Series::companion(k, symbol, points));
            }
        }
    }
    panel.series.extend(companions);
    let key = [
        (Symbol::Square, "branch end"),
        (Symbol::Diamond, "v_n"),
        (Symbol::Cross, "unbounded"),
        (Symbol::Ring, "above v_s"),
    ];
    for (i, (symbol, text)) in key.into_iter().enumerate() {
        if used[i] {
            panel.key.push((symbol, text.to_string()));
        }
    }
    panel
}

/// Which value of a run a map diagram shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// max y_lw.
    Max,
    /// p-t-p y_lw.
    Ptp,
}

/// The diagram of `metric` (in mm, axis `label`) of an evaluated map: one branch per
/// radius, and for a single radius v_n and v_s as vertical lines too.
pub fn map_panel(map: &MapResult, label: &str, metric: Metric) -> Panel {
    let branches: Vec<Branch> = map
        .sweeps
        .iter()
        .zip(&map.critical)
        .map(|(sweep, critical)| Branch {
            label: if sweep.radius_m.is_infinite() {
                "straight".to_string()
            } else {
                format!("R {} m", sweep.radius_m)
            },
            points: sweep
                .runs
                .iter()
                .map(|r| SweepValue {
                    v_mps: r.v_mps,
                    value: match metric {
                        Metric::Max => r.y_max_m,
                        Metric::Ptp => r.ptp_m,
                    }
                    .map(|v| v * 1e3),
                    unbounded: r.unbounded(),
                })
                .collect(),
            critical: &critical.speeds,
        })
        .collect();
    let mut panel = sweep_panel(&format!("{label} against speed"), label, &branches);
    if let [c] = map.critical.as_slice() {
        for (v, text) in [(c.speeds.v_n_mps, "v_n"), (c.speeds.v_s_mps, "v_s")] {
            if let Some(v) = v {
                panel.markers.push((v, text.to_string()));
            }
        }
    }
    panel
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(v: f64, value: f64, unbounded: bool) -> SweepValue {
        SweepValue {
            v_mps: v,
            value: Some(value),
            unbounded,
        }
    }

    /// A sweep like the map's R 600 m: stationary, hunting from 50, irregular (v_s) at 58,
    /// unbounded at 60 and 62, a bounded run again at 64; given out of order.
    fn sweep() -> (Vec<SweepValue>, CriticalSpeeds) {
        let points = vec![
            point(60.0, 15.4, true),
            point(40.0, 0.1, false),
            point(50.0, 4.0, false),
            point(54.0, 4.5, false),
            point(58.0, 5.0, false),
            point(62.0, 16.0, true),
            point(64.0, 6.0, false),
            SweepValue {
                v_mps: 66.0,
                value: None,
                unbounded: false,
            },
        ];
        let critical = CriticalSpeeds {
            v_n_mps: Some(50.0),
            v_s_mps: Some(58.0),
            flags: Vec::new(),
        };
        (points, critical)
    }

    #[test]
    fn the_line_ends_at_v_s_and_unbounded_runs_are_not_joined_into_it() {
        let (points, critical) = sweep();
        let branch = Branch {
            label: "R 600 m".into(),
            points,
            critical: &critical,
        };
        let p = parts(&branch);
        assert_eq!(p.line, [(40.0, 0.1), (50.0, 4.0), (54.0, 4.5), (58.0, 5.0)]);
        assert_eq!(p.end, [(58.0, 5.0)]);
        assert_eq!(p.v_n, [(50.0, 4.0)]);
        assert_eq!(p.unbounded, [(60.0, 15.4), (62.0, 16.0)]);
        assert_eq!(p.beyond, [(64.0, 6.0)]);
        // Without v_s the line runs through the sweep and has no end mark.
        let open = CriticalSpeeds {
            v_s_mps: None,
            ..critical.clone()
        };
        let p = parts(&Branch {
            critical: &open,
            ..branch.clone()
        });
        assert_eq!(p.line.len(), 5);
        assert!(p.end.is_empty() && p.beyond.is_empty());
        assert_eq!(p.unbounded.len(), 2);
    }

    #[test]
    fn panel_has_one_legend_line_per_branch_and_a_key_of_the_symbols_used() {
        let (points, critical) = sweep();
        let straight = CriticalSpeeds::default();
        let branches = [
            Branch {
                label: "R 600 m".into(),
                points,
                critical: &critical,
            },
            Branch {
                label: "straight".into(),
                points: vec![point(40.0, 0.1, false), point(50.0, 0.2, false)],
                critical: &straight,
            },
        ];
        let panel = sweep_panel("max", "max y_lw [mm]", &branches);
        let lines: Vec<&Series> = panel
            .series
            .iter()
            .filter(|s| s.companion_of.is_none())
            .collect();
        assert_eq!(lines.len(), 2);
        assert!(lines.iter().all(|s| s.style == Style::Line));
        assert!(panel.series.iter().all(|s| s.companion_of != Some(1)));
        assert_eq!(panel.key.len(), 4, "{:?}", panel.key);
        let straight_only = sweep_panel("max", "mm", &branches[1..]);
        assert!(straight_only.key.is_empty() && straight_only.series.len() == 1);
    }
}
