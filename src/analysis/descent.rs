//! The descending-speed ways to v_n: the ramp (one run whose speed falls slowly; v_n where
//! the cycle dies) and continuation by series (runs in decreasing speed, each from the
//! previous run's final state; v_n the lowest speed with a sustained limit cycle).

use super::critical::{is_hunting, MIN_HUNTING_PTP_M};
use crate::classify::{RunClass, UnboundedReason};
use crate::ensemble::{parse_range, Case, Simulator, Status};
use crate::error::InputError;
use crate::simulate::{ramp_critical_speed, RampCase, RampPoint, RunError, Simulation, StepSize};
use crate::track::Track;
use serde::Serialize;

/// What both descending-speed methods take: track, speed range, first disturbance, step.
#[derive(Debug, Clone, PartialEq)]
pub struct Descent {
    pub track: Track,
    /// Start speed [m/s].
    pub from_mps: f64,
    /// End speed [m/s].
    pub to_mps: f64,
    /// Initial lateral displacement of both wheelsets [m].
    pub y0_m: f64,
    /// Fixed, or chosen per speed (ramp: for its lowest speed).
    pub dt: StepSize,
}

/// The ramp: [`Descent`] with the speed falling by `rate_per_km` [(m/s)/km].
#[derive(Debug, Clone, PartialEq)]
pub struct RampConfig {
    pub descent: Descent,
    pub rate_per_km: f64,
}

/// Where and why a ramp stopped before its end speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RampStop {
    pub distance_m: f64,
    pub v_mps: f64,
    pub reason: UnboundedReason,
}

/// One 20 m window of a ramp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RampWindow {
    pub distance_m: f64,
    pub v_mps: f64,
    /// Local p-t-p of y_lw [m] (infinite where the run stopped).
    pub ptp_m: f64,
}

/// A ramp's windows, its stop (if it stopped unbounded) and v_n (if the cycle died).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RampResult {
    pub windows: Vec<RampWindow>,
    pub stop: Option<RampStop>,
    pub v_n_mps: Option<f64>,
}

/// Runs the ramp.
pub fn ramp(sim: &Simulation, config: &RampConfig) -> Result<RampResult, RunError> {
    let d = &config.descent;
    let case = RampCase {
        track: d.track,
        v_from_mps: d.from_mps,
        v_to_mps: d.to_mps,
        rate_per_m: config.rate_per_km * 1e-3,
        y0_m: d.y0_m,
        dt_s: sim.step_rule(d.dt).dt_at(d.from_mps.min(d.to_mps)),
    };
    let points: Vec<RampPoint> = sim.ramp(&case)?;
    Ok(RampResult {
        windows: points
            .iter()
            .map(|p| RampWindow {
                distance_m: p.distance_m,
                v_mps: p.v_mps,
                ptp_m: p.ptp_m,
            })
            .collect(),
        stop: points.last().and_then(|p| {
            Some(RampStop {
                distance_m: p.distance_m,
                v_mps: p.v_mps,
                reason: p.stop?,
            })
        }),
        v_n_mps: ramp_critical_speed(&points, MIN_HUNTING_PTP_M),
    })
}

/// Continuation by series: [`Descent`] in steps of `step_mps`, each run `distance_m` long.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationConfig {
    pub descent: Descent,
    pub step_mps: f64,
    pub distance_m: f64,
    /// Stop a run once it has settled (at rest or on a steady cycle).
    pub early_stop: bool,
}

impl ContinuationConfig {
    /// Checks the step and the direction.
    pub fn validate(&self) -> Result<(), InputError> {
        if !(self.step_mps > 0.0 && self.descent.to_mps < self.descent.from_mps) {
            return Err(InputError::parameter(
                "--step",
                self.step_mps,
                "need a positive step and --to < --from",
            ));
        }
        Ok(())
    }
}

/// One speed of a continuation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContinuationRow {
    pub v_mps: f64,
    pub status: Status,
    pub y_max_m: Option<f64>,
    pub y_min_m: Option<f64>,
    pub ptp_m: Option<f64>,
    pub frequency_hz: Option<f64>,
}

/// The speeds run and the lowest with a sustained limit cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationResult {
    pub rows: Vec<ContinuationRow>,
    pub v_n_mps: Option<f64>,
}

/// Runs the continuation, calling `on_row` after every speed. It ends at `to_mps`, when a
/// run after a hunting one comes to rest, or when a run leaves no state to go on from.
pub fn continuation(
    sim: &Simulation,
    config: &ContinuationConfig,
    mut on_row: impl FnMut(&ContinuationRow),
) -> Result<ContinuationResult, InputError> {
    config.validate()?;
    let d = &config.descent;
    let mut sim = sim.clone();
    sim.batch_early_stop = config.early_stop;
    let speeds = parse_range(&format!("{}:{}:{}", d.from_mps, d.to_mps, -config.step_mps))?;
    let step = sim.step_rule(d.dt);
    let mut state: Option<Vec<f64>> = None;
    let mut out = ContinuationResult {
        rows: Vec::new(),
        v_n_mps: None,
    };
    for v in speeds {
        let case = Case {
            v_mps: v,
            radius_m: d.track.radius_m(),
            turn: d.track.turn(),
            cant: d.track.cant_rule(),
            y0_m: if state.is_none() { d.y0_m } else { 0.0 },
            yaw0_rad: 0.0,
            distance_m: config.distance_m,
            dt_s: step.dt_at(v),
            initial_state: state.clone(),
        };
        case.validate()?;
        let summary = sim.simulate(&case);
        let row = ContinuationRow {
            v_mps: v,
            status: summary.status,
            y_max_m: summary.y_max_m,
            y_min_m: summary.y_min_m,
            ptp_m: summary.ptp_m,
            frequency_hz: summary.frequency_hz,
        };
        on_row(&row);
        out.rows.push(row);
        if is_hunting(summary.class(), summary.ptp_m) {
            out.v_n_mps = Some(v);
        } else if out.v_n_mps.is_some() && summary.class() == Some(RunClass::Stationary) {
            break;
        }
        state = summary.final_state;
        if state.is_none() {
            break;
        }
    }
    Ok(out)
}
