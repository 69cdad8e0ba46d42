//! One sample of an ensemble: the vehicle file with the sample's values set, its contact
//! tables, and its outputs — the linear critical speed v_c (as `railstab linear` finds it),
//! the non-linear v_n and v_s from a speed bisection of runs from one initial displacement,
//! and the equivalent conicity at 1, 2 and 3 mm (EN 15302, as `railstab conicity`).
//!
//! **The v_n search.** On the speed grid `min:max:step` of `[search]` (the map's grid), a
//! run is *unstable* when it does not settle on the stationary solution: hunting (a limit
//! cycle of at least [`MIN_HUNTING_PTP_M`](crate::analysis::critical::MIN_HUNTING_PTP_M)
//! p-t-p), irregular, growing or unbounded. The top speed runs first (stable there: no v_n in
//! the range); then the bisection keeps its lower end stable and its upper end unstable and
//! stops when they are neighbours on the grid, which gives v_n = the upper end in about
//! log2(grid size) runs instead of the map's whole sweep. It equals the map's v_n when every
//! speed above the map's v_n is unstable and the first unstable run hunts (a hunting branch
//! that, once reached, stays; a window of hunting below a stable stretch would be missed, and
//! a first unstable run that is irregular is counted, which the map's v_n is not). A run that
//! fails or cannot be classified ends the search with a note. v_s is the lowest speed of
//! those runs at or above v_n that was unbounded or irregular: an upper bound of the map's.

use super::spec::{Ensemble, Target, Value};
use crate::analysis::critical::is_hunting;
use crate::analysis::linear::{
    critical_speed, stability_scan, stationary_jacobian, CriticalSpeedOptions,
};
use crate::classify::RunClass;
use crate::ensemble::{parse_range, Backend, Case, CaseGrid, Summary};
use crate::geometry::{delta_r_function, equivalent_conicity, RollModel};
use crate::simulate::{Simulation, StepSize};
use crate::track::{CantRule, Track, Turn};
use crate::vehicle::overrides::KeyPath;
use crate::vehicle::Vehicle;

/// The amplitudes of the equivalent conicity outputs [m].
pub const CONICITY_AMPLITUDES_M: [f64; 3] = [1e-3, 2e-3, 3e-3];

/// The vehicle file every sample starts from, and where the samples' contact tables are
/// cached (see [`crate::simulate::tables`]).
#[derive(Debug, Clone)]
pub struct BaseVehicle {
    pub text: String,
    pub file: String,
    pub table_cache: Option<std::path::PathBuf>,
}

/// What one sample gave; `None` where an output could not be had (see `note`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SampleOutputs {
    pub v_c_mps: Option<f64>,
    /// Frequency of the mode that goes unstable at v_c [Hz].
    pub f_c_hz: Option<f64>,
    pub v_n_mps: Option<f64>,
    pub v_s_mps: Option<f64>,
    /// The stationary solution is stable at the top of the search: v_c lies above it.
    pub v_c_above_range: bool,
    /// The run at the top of the search settles: v_n lies above it.
    pub v_n_above_range: bool,
    /// The stationary solution is unstable already at the bottom of the search: v_c is
    /// counted there.
    pub v_c_below_range: bool,
    /// The run at the bottom of the search does not settle: v_n is counted there.
    pub v_n_below_range: bool,
    /// The class of the run at v_n (`periodic`, `unbounded`, ...).
    pub class_at_v_n: Option<String>,
    /// tan γe at [`CONICITY_AMPLITUDES_M`].
    pub conicity: [Option<f64>; 3],
    /// Runs the v_n search made.
    pub runs: usize,
    /// Why the sample failed as a whole (bad vehicle, tables), or what is missing.
    pub note: Option<String>,
    /// False when the sample could not be set up at all.
    pub ok: bool,
}

/// Makes the backend that runs a sample's cases.
pub type BackendFactory<'a> = dyn Fn(Simulation) -> anyhow::Result<Box<dyn Backend>> + Sync + 'a;

/// The sample's vehicle, profiles, radius and cant.
struct SampleSetup {
    vehicle: Vehicle,
    wheel: String,
    rail: String,
    radius_m: f64,
    cant: CantRule,
}

fn setup(ensemble: &Ensemble, base: &BaseVehicle, values: &[Value]) -> Result<SampleSetup, String> {
    let mut overrides: Vec<(KeyPath, toml::Value)> = Vec::new();
    let (mut wheel, mut rail) = (ensemble.wheel.clone(), ensemble.rail.clone());
    let mut radius_m = ensemble.radius_m;
    let mut cant = CantRule::default();
    for (input, value) in ensemble.inputs.iter().zip(values) {
        match (&input.target, value) {
            (Target::Vehicle(path), Value::Number(x)) => {
                overrides.push((path.clone(), toml::Value::Float(*x)))
            }
            (Target::Vehicle(path), Value::Choice(c)) => {
                overrides.push((path.clone(), toml::Value::String(c.clone())))
            }
            (Target::Radius, Value::Number(r)) => radius_m = *r,
            (Target::Cant, Value::Number(h)) => cant = CantRule::Given { cant_m: *h },
            (Target::Wheel, Value::Choice(c)) => wheel = c.clone(),
            (Target::Rail, Value::Choice(c)) => rail = c.clone(),
            (_, v) => return Err(format!("input {} cannot take {v}", input.name)),
        }
    }
    let vehicle = Vehicle::from_toml_with(&base.text, &base.file, &overrides)
        .map_err(|e| format!("vehicle: {e}"))?;
    Ok(SampleSetup {
        vehicle,
        wheel,
        rail,
        radius_m,
        cant,
    })
}

/// Checks, before any sample runs, that the inputs of `ensemble` name values `base` has (or
/// may have) and take the kind of value there: the sample at the middle of every range, and
/// the middle sample with each choice of each input in turn, must give a valid vehicle, a
/// valid track and profiles that exist.
pub fn check(ensemble: &Ensemble, base: &BaseVehicle) -> Result<(), crate::error::InputError> {
    let middle: Vec<Value> = ensemble.inputs.iter().map(|i| i.value_at(0.5)).collect();
    let mut trials = vec![("the middle of every range".to_string(), middle.clone())];
    for (k, input) in ensemble.inputs.iter().enumerate() {
        if let super::spec::Values::Choices(choices) = &input.values {
            for c in choices {
                let mut values = middle.clone();
                values[k] = Value::Choice(c.clone());
                trials.push((format!("input {} = {c}", input.name), values));
            }
        }
    }
    for (what, values) in trials {
        let checked = setup(ensemble, base, &values).and_then(|s| {
            use crate::profile::{resolve, ProfileKind};
            resolve(&s.wheel, ProfileKind::Wheel).map_err(|e| format!("wheel: {e}"))?;
            resolve(&s.rail, ProfileKind::Rail).map_err(|e| format!("rail: {e}"))?;
            track_of(&s).map(|_| ())
        });
        checked.map_err(|why| {
            crate::error::InputError::file(
                base.file.clone(),
                format!("the ensemble's sample at {what} cannot run: {why}"),
            )
        })?;
    }
    Ok(())
}

/// The sample's track: straight (no cant) or its curve.
fn track_of(s: &SampleSetup) -> Result<Track, String> {
    if s.radius_m.is_infinite() {
        return match s.cant {
            CantRule::Given { cant_m } if cant_m != 0.0 => {
                Err(format!("straight track has no cant (cant_m = {cant_m})"))
            }
            _ => Ok(Track::straight()),
        };
    }
    Track::new(s.radius_m, Turn::Right, s.cant).map_err(|e| format!("track: {e}"))
}

/// Whether a run does not settle on the stationary solution (see the module doc); an error
/// for a run that failed or could not be classified, which says nothing either way.
pub fn is_unstable(summary: &Summary) -> Result<bool, String> {
    match summary.class() {
        Some(RunClass::Periodic) => Ok(is_hunting(summary.class(), summary.ptp_m)),
        Some(RunClass::Irregular | RunClass::Growing | RunClass::Unbounded) => Ok(true),
        Some(RunClass::Stationary | RunClass::Decaying) => Ok(false),
        Some(RunClass::Undetermined) => Err("the run could not be classified".into()),
        None => Err(summary
            .failure
            .clone()
            .unwrap_or_else(|| "the run failed".into())),
    }
}

/// Evaluates one sample with the values `values` (one per input, in the ensemble's order);
/// the runs go to the backend `backend` makes for the sample's simulation.
pub fn evaluate(
    ensemble: &Ensemble,
    base: &BaseVehicle,
    values: &[Value],
    backend: &BackendFactory<'_>,
) -> SampleOutputs {
    let mut out = SampleOutputs::default();
    let s = match setup(ensemble, base, values) {
        Ok(s) => s,
        Err(why) => {
            out.note = Some(why);
            return out;
        }
    };
    let mut notes: Vec<String> = Vec::new();
    match conicities(&s) {
        Ok(c) => out.conicity = c,
        Err(why) => notes.push(format!("conicity: {why}")),
    }
    let track = match track_of(&s) {
        Ok(t) => t,
        Err(e) => {
            out.note = Some(e);
            return out;
        }
    };
    let cache = base.table_cache.as_deref();
    let sim = match Simulation::from_profiles_cached(s.vehicle.clone(), &s.wheel, &s.rail, cache) {
        Ok(sim) => sim,
        Err(e) => {
            out.note = Some(format!("tables: {e}"));
            return out;
        }
    };
    out.ok = true;
    if let Some(n) = &sim.table_note {
        notes.push(n.clone());
    }
    let q = &ensemble.search;
    match critical_speed(
        |v| stationary_jacobian(&sim, &track, v),
        q.min_mps,
        q.max_mps,
        q.step_mps,
        &CriticalSpeedOptions::default(),
    ) {
        Ok(Some(c)) => {
            out.v_c_mps = Some(c.v_c_mps);
            out.f_c_hz = Some(c.mode.frequency_hz);
        }
        Ok(None) => {
            // No crossing from stable to unstable: stable over the whole search (v_c above
            // it) or unstable from its bottom (v_c below it). A speed without oscillatory
            // modes counts as stable, as in the search itself.
            let growth = |v: f64| {
                stability_scan(
                    |v| stationary_jacobian(&sim, &track, v),
                    &[v],
                    &CriticalSpeedOptions::default(),
                )
                .ok()
                .and_then(|p| p.first().map(|p| p.growth_rate.unwrap_or(-1.0)))
            };
            match (growth(q.min_mps), growth(q.max_mps)) {
                (Some(lo), _) if lo >= 0.0 => {
                    out.v_c_below_range = true;
                    notes.push(format!("v_c below {} m/s (unstable there)", q.min_mps));
                }
                (Some(_), Some(hi)) if hi < 0.0 => {
                    out.v_c_above_range = true;
                    notes.push(format!("v_c above {} m/s", q.max_mps));
                }
                _ => notes.push(format!("no v_c found in {}..{} m/s", q.min_mps, q.max_mps)),
            }
        }
        Err(e) => notes.push(format!("v_c: {e}")),
    }
    match search_v_n(ensemble, &s, sim, backend) {
        Ok(found) => {
            out.runs = found.runs;
            out.v_n_mps = found.v_n_mps;
            out.v_s_mps = found.v_s_mps;
            out.class_at_v_n = found.class_at_v_n;
            out.v_n_above_range = found.v_n_mps.is_none();
            out.v_n_below_range = found.below_range;
            if let Some(n) = found.note {
                notes.push(n);
            }
        }
        Err(e) => notes.push(format!("v_n: {e:#}")),
    }
    if !notes.is_empty() {
        out.note = Some(notes.join("; "));
    }
    out
}

/// tan γe at 1, 2, 3 mm of the sample's pair: rigid contact, wheelset roll neglected
/// (`railstab conicity`'s defaults), Δr sampled over ±15 mm every 0.05 mm.
fn conicities(s: &SampleSetup) -> Result<[Option<f64>; 3], String> {
    let pair = Simulation::pair_of(&s.vehicle, &s.wheel, &s.rail, RollModel::Neglected)
        .map_err(|e| e.to_string())?;
    let (y, dr) = delta_r_function(&pair, 0.015, 5e-5).map_err(|e| e.to_string())?;
    Ok(CONICITY_AMPLITUDES_M.map(|a| equivalent_conicity(&y, &dr, a).ok()))
}

/// What the v_n search found.
struct Found {
    v_n_mps: Option<f64>,
    /// The bottom speed's run did not settle.
    below_range: bool,
    v_s_mps: Option<f64>,
    class_at_v_n: Option<String>,
    runs: usize,
    note: Option<String>,
}

fn search_v_n(
    ensemble: &Ensemble,
    s: &SampleSetup,
    sim: Simulation,
    backend: &BackendFactory<'_>,
) -> anyhow::Result<Found> {
    let q = &ensemble.search;
    let speeds = parse_range(&format!("{}:{}:{}", q.min_mps, q.max_mps, q.step_mps))?;
    let grid = CaseGrid {
        radii: vec![s.radius_m],
        speeds: speeds.clone(),
        y0s: vec![q.y0_m],
        yaw0s: vec![0.0],
        turn: Turn::Right,
        cant: s.cant,
        distance_m: q.distance_m,
        dt: sim.step_rule(StepSize::Auto),
    };
    let cases = grid.cases()?;
    let backend = backend(sim)?;
    let mut runs: Vec<(usize, Summary)> = Vec::new();
    let mut run = |k: usize| -> anyhow::Result<bool> {
        let mut got = None;
        backend.run(
            std::slice::from_ref::<Case>(&cases[k]),
            &mut |_, summary| {
                got = Some(summary);
                Ok(())
            },
        )?;
        let summary = got.ok_or_else(|| anyhow::anyhow!("the backend returned no summary"))?;
        let unstable = is_unstable(&summary)
            .map_err(|why| anyhow::anyhow!("the run at {} m/s: {why}", cases[k].v_mps))?;
        runs.push((k, summary));
        Ok(unstable)
    };
    let top = speeds.len() - 1;
    let mut note = None;
    let boundary = if !run(top)? {
        note = Some(format!("v_n above {} m/s", speeds[top]));
        None
    } else {
        // Invariant: `hi` unstable; every index <= `lo` taken as stable (index 0 is run
        // once the bracket reaches it).
        let (mut lo, mut hi) = (0usize, top);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if run(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if hi == 1 && run(0)? {
            hi = 0;
        }
        Some(hi)
    };
    let mut found = Found {
        v_n_mps: boundary.map(|k| speeds[k]),
        below_range: boundary == Some(0),
        v_s_mps: None,
        class_at_v_n: None,
        runs: runs.len(),
        note,
    };
    if let Some(k) = boundary {
        let at = runs.iter().find(|(i, _)| *i == k).map(|(_, s)| s);
        found.class_at_v_n = at.map(|s| s.status.to_string());
        found.v_s_mps = runs
            .iter()
            .filter(|(i, s)| {
                *i >= k && matches!(s.class(), Some(RunClass::Unbounded | RunClass::Irregular))
            })
            .map(|(i, _)| speeds[*i])
            .min_by(f64::total_cmp);
    }
    Ok(found)
}
