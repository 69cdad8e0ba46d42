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

/// A sample set up for its v_n search: its outputs so far (conicity, v_c), its notes, the
/// search and the simulation its runs need (`None` where the sample has no search: it could
/// not be set up, or its case grid could not be made).
pub struct Prepared {
    pub outputs: SampleOutputs,
    notes: Vec<String>,
    pub search: Option<VnSearch>,
    pub simulation: Option<Simulation>,
}

impl Prepared {
    /// Ends the sample's search without an answer, noting why (`v_n: why`).
    pub fn fail_search(&mut self, why: String) {
        if self.search.take().is_some() {
            self.notes.push(format!("v_n: {why}"));
        }
        self.simulation = None;
    }

    /// The sample's outputs once its search (if any) has ended.
    pub fn finish(self) -> SampleOutputs {
        let Prepared {
            mut outputs,
            mut notes,
            search,
            ..
        } = self;
        if let Some(search) = search {
            match search.found() {
                Ok(found) => {
                    outputs.runs = found.runs;
                    outputs.v_n_mps = found.v_n_mps;
                    outputs.v_s_mps = found.v_s_mps;
                    outputs.class_at_v_n = found.class_at_v_n;
                    outputs.v_n_above_range = found.v_n_mps.is_none();
                    outputs.v_n_below_range = found.below_range;
                    notes.extend(found.note);
                }
                Err(e) => notes.push(format!("v_n: {e}")),
            }
        }
        if !notes.is_empty() {
            outputs.note = Some(notes.join("; "));
        }
        outputs
    }
}

/// Evaluates one sample with the values `values` (one per input, in the ensemble's order);
/// the runs go to the backend `backend` makes for the sample's simulation, one at a time.
pub fn evaluate(
    ensemble: &Ensemble,
    base: &BaseVehicle,
    values: &[Value],
    backend: &BackendFactory<'_>,
) -> SampleOutputs {
    let mut prepared = prepare(ensemble, base, values);
    if let (Some(search), Some(sim)) = (prepared.search.as_mut(), prepared.simulation.take()) {
        if let Err(e) = run_search(search, sim, backend) {
            prepared.fail_search(format!("{e:#}"));
        }
    }
    prepared.finish()
}

/// Runs `search` to its end, one run at a time on the backend `backend` makes for `sim`.
fn run_search(
    search: &mut VnSearch,
    sim: Simulation,
    backend: &BackendFactory<'_>,
) -> anyhow::Result<()> {
    let backend = backend(sim)?;
    while let Some(case) = search.pending() {
        let mut got = None;
        backend.run(std::slice::from_ref(case), &mut |_, summary| {
            got = Some(summary);
            Ok(())
        })?;
        let summary = got.ok_or_else(|| anyhow::anyhow!("the backend returned no summary"))?;
        search.record(summary);
    }
    Ok(())
}

/// Sets one sample up (vehicle, track, contact tables), finds its conicities and v_c, and
/// readies its v_n search.
pub fn prepare(ensemble: &Ensemble, base: &BaseVehicle, values: &[Value]) -> Prepared {
    let mut prepared = Prepared {
        outputs: SampleOutputs::default(),
        notes: Vec::new(),
        search: None,
        simulation: None,
    };
    let (out, notes) = (&mut prepared.outputs, &mut prepared.notes);
    let s = match setup(ensemble, base, values) {
        Ok(s) => s,
        Err(why) => {
            out.note = Some(why);
            return prepared;
        }
    };
    match conicities(&s) {
        Ok(c) => out.conicity = c,
        Err(why) => notes.push(format!("conicity: {why}")),
    }
    let track = match track_of(&s) {
        Ok(t) => t,
        Err(e) => {
            out.note = Some(e);
            notes.clear();
            return prepared;
        }
    };
    let cache = base.table_cache.as_deref();
    let sim = match Simulation::from_profiles_cached(s.vehicle.clone(), &s.wheel, &s.rail, cache) {
        Ok(sim) => sim,
        Err(e) => {
            out.note = Some(format!("tables: {e}"));
            notes.clear();
            return prepared;
        }
    };
    out.ok = true;
    if let Some(n) = &sim.table_note {
        notes.push(n.clone());
    }
    linear_outputs(ensemble, &sim, &track, out, notes);
    match VnSearch::new(ensemble, &s, &sim) {
        Ok(search) => {
            prepared.search = Some(search);
            prepared.simulation = Some(sim);
        }
        Err(e) => notes.push(format!("v_n: {e:#}")),
    }
    prepared
}

/// v_c and its frequency, or the flag of the end of the search it lies beyond.
fn linear_outputs(
    ensemble: &Ensemble,
    sim: &Simulation,
    track: &Track,
    out: &mut SampleOutputs,
    notes: &mut Vec<String>,
) {
    let q = &ensemble.search;
    match critical_speed(
        |v| stationary_jacobian(sim, track, v),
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
                    |v| stationary_jacobian(sim, track, v),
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
pub struct Found {
    pub v_n_mps: Option<f64>,
    /// The bottom speed's run did not settle.
    pub below_range: bool,
    pub v_s_mps: Option<f64>,
    pub class_at_v_n: Option<String>,
    pub runs: usize,
    pub note: Option<String>,
}

/// Where the search stands: the run it waits for next, or its end.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    /// The top speed's run, first.
    Top,
    /// The bracket `lo..hi` (its middle next).
    Bisect,
    /// The bottom speed's run, when the bracket reaches it.
    Bottom,
    /// Ended: at the boundary `Some(k)` (v_n = speed `k`), or above the range (`None`).
    Done(Option<usize>),
}

/// One sample's v_n bisection (see the module doc) as a state machine: [`Self::pending`] is
/// the case to run next, [`Self::record`] takes its summary, until no case is pending;
/// [`Self::found`] then gives the result. A run alone ([`evaluate`]) and many samples'
/// searches in lockstep batches ([`super::lockstep`]) drive the same machine.
#[derive(Debug, Clone)]
pub struct VnSearch {
    speeds: Vec<f64>,
    cases: Vec<Case>,
    stage: Stage,
    /// Invariant in `Bisect`: `hi` unstable; every index <= `lo` taken as stable (index 0 is
    /// run once the bracket reaches it).
    lo: usize,
    hi: usize,
    runs: Vec<(usize, Summary)>,
    /// Why the search ended without an answer (a run failed or was not classified).
    error: Option<String>,
}

impl VnSearch {
    /// The search of sample `s` on the speed grid of the ensemble's `[search]`.
    fn new(ensemble: &Ensemble, s: &SampleSetup, sim: &Simulation) -> anyhow::Result<VnSearch> {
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
        let top = speeds.len() - 1;
        Ok(VnSearch {
            speeds,
            cases,
            stage: Stage::Top,
            lo: 0,
            hi: top,
            runs: Vec::new(),
            error: None,
        })
    }

    /// The speed index of the run the search waits for.
    fn pending_index(&self) -> Option<usize> {
        match self.stage {
            Stage::Top => Some(self.speeds.len() - 1),
            Stage::Bisect => Some(self.lo + (self.hi - self.lo) / 2),
            Stage::Bottom => Some(0),
            Stage::Done(_) => None,
        }
    }

    /// The case to run next; `None` once the search has ended.
    pub fn pending(&self) -> Option<&Case> {
        self.pending_index().map(|k| &self.cases[k])
    }

    /// Takes the summary of the pending case's run.
    pub fn record(&mut self, summary: Summary) {
        let Some(k) = self.pending_index() else {
            return;
        };
        let unstable = match is_unstable(&summary) {
            Ok(unstable) => unstable,
            Err(why) => {
                self.error = Some(format!("the run at {} m/s: {why}", self.speeds[k]));
                self.stage = Stage::Done(None);
                return;
            }
        };
        self.runs.push((k, summary));
        self.stage = match self.stage {
            Stage::Top if !unstable => Stage::Done(None),
            Stage::Top | Stage::Bisect => {
                if unstable {
                    self.hi = k;
                } else {
                    self.lo = k;
                }
                if self.hi - self.lo > 1 {
                    Stage::Bisect
                } else if self.hi == 1 {
                    Stage::Bottom
                } else {
                    Stage::Done(Some(self.hi))
                }
            }
            Stage::Bottom => Stage::Done(Some(if unstable { 0 } else { self.hi })),
            Stage::Done(at) => Stage::Done(at),
        };
    }

    /// What the search found; an error where a run ended it without an answer, or where it
    /// has not ended.
    pub fn found(&self) -> Result<Found, String> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        let Stage::Done(boundary) = self.stage else {
            return Err("the search did not end".into());
        };
        let top = self.speeds.len() - 1;
        let mut found = Found {
            v_n_mps: boundary.map(|k| self.speeds[k]),
            below_range: boundary == Some(0),
            v_s_mps: None,
            class_at_v_n: None,
            runs: self.runs.len(),
            note: boundary
                .is_none()
                .then(|| format!("v_n above {} m/s", self.speeds[top])),
        };
        if let Some(k) = boundary {
            let at = self.runs.iter().find(|(i, _)| *i == k).map(|(_, s)| s);
            found.class_at_v_n = at.map(|s| s.status.to_string());
            found.v_s_mps = self
                .runs
                .iter()
                .filter(|(i, s)| {
                    *i >= k && matches!(s.class(), Some(RunClass::Unbounded | RunClass::Irregular))
                })
                .map(|(i, _)| self.speeds[*i])
                .min_by(f64::total_cmp);
        }
        Ok(found)
    }
}
