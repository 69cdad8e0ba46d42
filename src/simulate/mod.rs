//! One simulation run: the model of a case built from the shared contact tables, the initial
//! state (stationary solution, or the centred static position where there is none, plus the
//! imposed disturbance), fixed-step RK4 with early stops
//! when the motion becomes unbounded or has settled (at rest or on a steady cycle), the online
//! peak record and its classification, and an optional decimated time series.

use crate::classify::{
    classify_run, drop_early_tail, Classification, PeakTracker, SettleCriterion, SettleDetector,
    Tolerances, UnboundedReason,
};
use crate::contact::ContactLaw;
use crate::error::InputError;
use crate::geometry::ContactPair;
use crate::integrate::Rk4;
use crate::model::conical::ConicalLaw;
use crate::model::stationary::{stationary_state, StationaryError};
use crate::model::{Layout, Model, ModelTable, Params};
use crate::track::{CantGeometry, Track, TrackCase};
use crate::vehicle::{Dof, Vehicle};
use crate::Real;

mod batch;
#[cfg(test)]
pub(crate) mod fixtures;
mod ramp;
mod step;
pub mod tables;

pub use crate::integrate::{
    whole_steps, StepRule, StepSize, AUTO_STEP_FACTOR, DT_RANGE_S, MAX_AUTO_DT_S,
};
pub use batch::{series_sample, series_state_indices, Prepared, SERIES_VALUES};
pub use ramp::{ramp_critical_speed, RampCase, RampPoint, RAMP_WINDOW_M};

/// Float type a run integrates in (`--precision f64|f32`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// f64: the physics reference.
    #[default]
    F64,
    /// f32: the CPU twin of the GPU kernel.
    F32,
}

/// One run: track, speed, disturbance, length and step.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCase {
    pub track: Track,
    pub speed_mps: f64,
    /// Lateral displacement added to both wheelsets' stationary positions [m].
    pub y0_m: f64,
    /// Yaw added to both wheelsets [rad].
    pub yaw0_rad: f64,
    pub distance_m: f64,
    pub dt_s: f64,
    pub precision: Precision,
    /// Stop the run once it has settled at rest or on a steady cycle (see
    /// [`SettleDetector`]); false runs the full distance (for the complete series).
    pub early_stop: bool,
}

/// Fraction of the run at its end that is classified (the settled tail).
pub const TAIL_FRACTION: f64 = 0.4;

/// Distance between samples fed to the peak record [m].
pub const SAMPLE_SPACING_M: f64 = 0.05;

/// The decimated series of a run (one row per `series_spacing_m`).
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub distance_m: Vec<f64>,
    /// Full states at the sample points.
    pub states: Vec<Vec<f64>>,
    /// Normal forces of the wheels, `[left, right]` per wheelset in layout order [N].
    pub normal_n: Vec<Vec<f64>>,
    /// Lateral contact forces on the same wheels [N].
    pub lateral_n: Vec<Vec<f64>>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub classification: Classification,
    /// State at the end (or where it stopped).
    pub final_state: Vec<f64>,
    /// Stationary state the run started from (before the disturbance).
    pub stationary_state: Vec<f64>,
    pub series: Option<Series>,
    /// Set when the run did not start from a stationary solution (see [`start_state`]).
    pub note: Option<String>,
}

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error(transparent)]
    Stationary(#[from] StationaryError),
}

/// A vehicle on a wheel/rail pair: the contact tables, built once and shared by all runs.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub vehicle: Vehicle,
    /// The vehicle's layout compiled (f64, and the f32 copy the f32 runs use).
    pub layout: Layout<f64>,
    pub layout_f32: Layout<f32>,
    /// The wheelset a run observes (its lateral displacement is classified and stopped
    /// on): the leading one unless chosen (`--observe`).
    pub observed_wheelset: usize,
    pub table: ModelTable<f64>,
    pub table_f32: ModelTable<f32>,
    pub pair_name: String,
    /// Precision of the runs the batch engine asks for (the CPU backend; the GPU runs f32).
    pub batch_precision: Precision,
    /// Early stop for the batch engine's runs (default on; see [`RunCase::early_stop`]).
    pub batch_early_stop: bool,
    /// Why the contact tables end short of the standard ±15 mm, when they do.
    pub table_note: Option<String>,
}

impl Simulation {
    /// Builds the contact tables of `pair` (±15 mm × 0.1 mm × 9 yaws, narrower where the
    /// contact search fails short of 15 mm: see [`Simulation::table_note`]) for `vehicle`.
    pub fn new(vehicle: Vehicle, pair: &ContactPair) -> Result<Simulation, InputError> {
        Simulation::with_table_cache(vehicle, pair, None)
    }

    /// [`Simulation::new`], reading the model table from the cache folder `cache` when it
    /// holds the table of the same inputs, and writing it there otherwise (see
    /// [`tables::model_table`]).
    pub fn with_table_cache(
        vehicle: Vehicle,
        pair: &ContactPair,
        cache: Option<&std::path::Path>,
    ) -> Result<Simulation, InputError> {
        let layout = Layout::of(&vehicle)?;
        let (table, table_note) = tables::model_table(&vehicle, &layout, pair, cache)?;
        Ok(Simulation {
            observed_wheelset: layout.leading_wheelset(),
            layout_f32: layout.convert(),
            layout,
            table_f32: table.convert(),
            table,
            pair_name: format!("{} on {}", pair.wheel_name, pair.rail_name),
            vehicle,
            batch_precision: Precision::F64,
            batch_early_stop: true,
            table_note,
        })
    }

    /// `vehicle` on the wheel and rail `wheel`, `rail` (built-in names or files), smoothed as
    /// the vehicle's `[smoothing]` says and placed with the vehicle's track geometry (gauge,
    /// its depth, rail inclination, flange backs, r0): [`Simulation::pair_of`].
    pub fn from_profiles(
        vehicle: Vehicle,
        wheel: &str,
        rail: &str,
    ) -> Result<Simulation, InputError> {
        Simulation::from_profiles_cached(vehicle, wheel, rail, None)
    }

    /// [`Simulation::from_profiles`] with the model table from and to the cache folder
    /// `cache` (see [`tables::model_table`]).
    pub fn from_profiles_cached(
        vehicle: Vehicle,
        wheel: &str,
        rail: &str,
        cache: Option<&std::path::Path>,
    ) -> Result<Simulation, InputError> {
        let pair = Simulation::pair_of(&vehicle, wheel, rail, crate::geometry::RollModel::Rigid)?;
        Simulation::with_table_cache(vehicle, &pair, cache)
    }

    /// The wheel/rail pair of `vehicle` on the profiles `wheel`, `rail` (built-in names or
    /// files), each smoothed as the vehicle's `[smoothing]` says, placed with the vehicle's
    /// track geometry and the roll convention `roll`.
    pub fn pair_of(
        vehicle: &Vehicle,
        wheel: &str,
        rail: &str,
        roll: crate::geometry::RollModel,
    ) -> Result<ContactPair, InputError> {
        use crate::geometry::TrackLayout;
        use crate::profile::{resolve_smoothed, ProfileKind};
        let smoothing = vehicle.smoothing;
        let wheel = resolve_smoothed(wheel, ProfileKind::Wheel, smoothing.wheel_length_m)?;
        let rail = resolve_smoothed(rail, ProfileKind::Rail, smoothing.rail_length_m)?;
        let g = &vehicle.track_geometry;
        let layout = TrackLayout {
            gauge: g.gauge_m,
            gauge_depth: g.gauge_measuring_depth_m,
            inclination: g.rail_inclination_ratio.atan(),
            flange_back: vehicle.wheelset.flange_back_spacing_m,
            roll,
            ..TrackLayout::standard(vehicle.wheelset.nominal_rolling_radius_m)
        };
        ContactPair::new(&wheel, &rail, layout)
    }

    /// The track quantities of `track` at `speed`.
    pub fn track_case(&self, track: &Track, speed: f64) -> Result<TrackCase, InputError> {
        track.case_at(speed, CantGeometry::of(&self.vehicle))
    }

    /// The model parameters of one case in float type `R`.
    pub fn params<R: Real>(&self, track: &TrackCase) -> Params<R> {
        let mut params = Params::<R>::new(&self.vehicle, track);
        // The wheels turn at V / r_c, r_c the rolling radius of the centred wheelset, so that
        // the centred wheelset rolls without longitudinal creep.
        let centre = self.table.sample(0.0, 0.0);
        let r_c = 0.5 * (centre.wheels[0].rolling_radius + centre.wheels[1].rolling_radius);
        params.r0 = R::of(r_c);
        params.spin = R::of(track.speed_mps / r_c);
        params
    }

    /// The model of one case in float type `R`.
    pub fn model_in<R: Real>(
        &self,
        track: &TrackCase,
        layout: &Layout<R>,
        table: &ModelTable<R>,
    ) -> Model<R> {
        let mut model = Model::new(self.params(track), layout.clone(), table.clone());
        model.observed = self.observed_state();
        model.conical = self.conical_law();
        model
    }

    /// Observes the wheelset `name` (a body of kind wheelset).
    pub fn observe(&mut self, name: &str) -> Result<(), InputError> {
        let layout = &self.layout;
        let names: Vec<&str> = (0..layout.wheelsets.len())
            .map(|i| layout.wheelset_name(i))
            .collect();
        match names.iter().position(|n| *n == name) {
            Some(i) => {
                self.observed_wheelset = i;
                Ok(())
            }
            None => Err(InputError::parameter(
                "--observe",
                name,
                format!(
                    "not a wheelset of {}: {}",
                    self.vehicle.name,
                    names.join(", ")
                ),
            )),
        }
    }

    /// The conical-wheel law in float type `R` when it is the vehicle's contact law.
    pub fn conical_law<R: Real>(&self) -> Option<ConicalLaw<R>> {
        match self.vehicle.contact.law {
            ContactLaw::Conical => ConicalLaw::<f64>::of(&self.vehicle).map(|law| law.convert()),
            ContactLaw::Tables => None,
        }
    }

    /// State index of the observed wheelset's lateral displacement.
    pub fn observed_state(&self) -> usize {
        self.layout.observed_state(self.observed_wheelset)
    }

    /// The f64 model of one case.
    pub fn model(&self, track: &TrackCase) -> Model<f64> {
        self.model_in(track, &self.layout, &self.table)
    }

    /// The f32 model of one case (the CPU twin of the GPU kernel).
    pub fn model_f32(&self, track: &TrackCase) -> Model<f32> {
        self.model_in(track, &self.layout_f32, &self.table_f32)
    }

    /// Runs `case`; `series_spacing_m` asks for a decimated series.
    pub fn run(
        &self,
        case: &RunCase,
        series_spacing_m: Option<f64>,
    ) -> Result<RunResult, RunError> {
        check_case(case)?;
        let track = self.track_case(&case.track, case.speed_mps)?;
        let (stationary, note) = start_state(&self.model(&track));
        let result = self.run_from(
            case,
            &track,
            &stationary,
            self.disturbed(&stationary, case),
            series_spacing_m,
        )?;
        Ok(RunResult { note, ..result })
    }

    /// Runs `case` from the given initial state (continuation uses a previous final state).
    pub fn run_from(
        &self,
        case: &RunCase,
        track: &TrackCase,
        stationary: &[f64],
        x0: Vec<f64>,
        series_spacing_m: Option<f64>,
    ) -> Result<RunResult, RunError> {
        let step_m = case.speed_mps * case.dt_s;
        let every = series_spacing_m.map(|d| whole_steps(d, step_m));
        self.run_every(case, track, stationary, x0, every)
    }

    /// [`Self::run_from`] with the series taken every `series_every` steps.
    fn run_every(
        &self,
        case: &RunCase,
        track: &TrackCase,
        stationary: &[f64],
        x0: Vec<f64>,
        series_every: Option<u64>,
    ) -> Result<RunResult, RunError> {
        check_case(case)?;
        let result = match case.precision {
            Precision::F64 => integrate(&self.model(track), case, x0, series_every),
            Precision::F32 => {
                let model = self.model_f32(track);
                let x: Vec<f32> = x0.iter().map(|&v| v as f32).collect();
                integrate(&model, case, x, series_every)
            }
        };
        Ok(RunResult {
            stationary_state: stationary.to_vec(),
            ..result
        })
    }
}

impl Simulation {
    /// The stationary state with the case's disturbance on both wheelsets: lateral shift and
    /// yaw, with each wheelset's height and roll moved along the rigid-contact geometry so
    /// that the wheels stay pressed into the rails as in the stationary state.
    pub fn disturbed(&self, stationary: &[f64], case: &RunCase) -> Vec<f64> {
        let mut x = stationary.to_vec();
        let layout = &self.layout;
        for i in 0..layout.wheelsets.len() {
            let (y_rel, yaw) = (layout.y_rel(i, &x), layout.yaw(i, &x));
            let before = self.table.sample(y_rel, yaw);
            let after = self.table.sample(y_rel + case.y0_m, yaw + case.yaw0_rad);
            let mut add = |dof: Dof, delta: f64| {
                if let Some(k) = layout.wheelset_dof(i, dof) {
                    x[k] += delta;
                }
            };
            add(Dof::Y, case.y0_m);
            add(Dof::Yaw, case.yaw0_rad);
            add(Dof::Z, after.z_shift - before.z_shift);
            add(Dof::Roll, after.roll - before.roll);
        }
        x
    }
}

/// Where a run starts before its disturbance: the stationary solution, or, where the
/// stationary iteration fails (no quasi-static curving position, e.g. a large cant
/// deficiency in a tight curve, or a non-smooth contact it cannot settle on), the centred
/// static position, with a note saying why; the dynamics then decide.
pub fn start_state(model: &Model<f64>) -> (Vec<f64>, Option<String>) {
    match stationary_state(model) {
        Ok(x) => (x, None),
        Err(err) => (
            crate::model::stationary::static_state(model),
            Some(format!("{err}: started from the centred static position")),
        ),
    }
}

/// The static load on one wheel, the mean over the wheelsets of half the axle load under
/// gravity g (the contact tables are built at this load) [N].
pub fn static_wheel_load(layout: &Layout<f64>) -> f64 {
    let loads = &layout.static_axle_loads;
    0.5 * loads.iter().sum::<f64>() / loads.len() as f64
}

/// The speeds a run may have [m/s].
pub const SPEED_RANGE_MPS: (f64, f64) = (0.5, 150.0);

fn check_case(case: &RunCase) -> Result<(), InputError> {
    let checks = [
        (
            "speed",
            case.speed_mps,
            SPEED_RANGE_MPS.0,
            SPEED_RANGE_MPS.1,
        ),
        ("y0", case.y0_m, -0.012, 0.012),
        ("yaw0", case.yaw0_rad, -0.02, 0.02),
        ("distance", case.distance_m, 1.0, 1e6),
        ("dt", case.dt_s, DT_RANGE_S.0, DT_RANGE_S.1),
    ];
    for (name, value, lo, hi) in checks {
        if !value.is_finite() || value < lo || value > hi {
            return Err(InputError::parameter(
                name,
                value,
                format!("expected a value in [{lo}, {hi}] (SI units)"),
            ));
        }
    }
    Ok(())
}

/// Steps of `step_m` metres that cover `distance_m`: the next whole number, or the nearest
/// one where the quotient is whole to rounding (a run of `T` in `T / n` steps is `n` steps).
pub fn steps_to_cover(distance_m: f64, step_m: f64) -> u64 {
    let exact = distance_m / step_m;
    let nearest = exact.round();
    if (exact - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest as u64
    } else {
        exact.ceil() as u64
    }
}

/// Contact angle beyond which a wheel counts as flanging for Nadal's criterion [rad].
pub const FLANGE_ANGLE_RAD: f64 = 0.8;

/// Flange-climb indicator: Nadal's limit on Y/Q exceeded for this distance [m].
pub const CLIMB_DISTANCE_M: f64 = 2.0;

/// The step counts and limits of one run (shared with the GPU driver, which runs the same
/// loop): `steps` RK4 steps of `dt` cover the distance; every `sample_every` steps
/// (≈ [`SAMPLE_SPACING_M`]) the leading wheelset's y goes into the peak record, whose tail
/// starts at `tail_start_m`, and the stop criteria are checked against `y_limit` (|y_rel|,
/// 0.1 mm inside the tables) and `yaw_limit` (1.5 × the tables' largest yaw), and the
/// samples go into the settle test `settle` too (windows of 100 m; never with early stop off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    pub steps: u64,
    pub sample_every: u64,
    pub tail_start_m: f64,
    pub y_limit: f64,
    pub yaw_limit: f64,
    pub settle: SettleCriterion,
    /// State index of the observed coordinate (the chosen wheelset's y).
    pub observed: usize,
}

impl StepPlan {
    /// The plan of `case` on `table`, observing state entry `observed`.
    pub fn of<R: Real>(case: &RunCase, table: &ModelTable<R>, observed: usize) -> StepPlan {
        let step_m = case.speed_mps * case.dt_s;
        let sample_every = whole_steps(SAMPLE_SPACING_M, step_m);
        StepPlan {
            steps: steps_to_cover(case.distance_m, step_m),
            sample_every,
            tail_start_m: case.distance_m * (1.0 - TAIL_FRACTION),
            y_limit: table.y_max().as_f64() - 1e-4,
            yaw_limit: 1.5 * table.yaw_max().as_f64(),
            settle: if case.early_stop {
                SettleCriterion::for_spacing(sample_every as f64 * step_m)
            } else {
                SettleCriterion::never()
            },
            observed,
        }
    }
}

/// Integrates one case in float type `R`, feeding the leading wheelset's lateral
/// displacement into the peak record and the settle test, and stopping when the motion is
/// unbounded or (with early stop) has settled; with `series_every`, the state (and contact
/// forces) every that many steps, at distance `step · dt · v`, after the stop checks.
fn integrate<R: Real>(
    model: &Model<R>,
    case: &RunCase,
    mut x: Vec<R>,
    series_every: Option<u64>,
) -> RunResult {
    let v = case.speed_mps;
    let plan = StepPlan::of(case, &model.table, model.observed);
    let mut tracker = PeakTracker::<R>::new(R::of(plan.tail_start_m));
    let mut settle = SettleDetector::<R>::new(&plan.settle);
    let mut stops = StopCriteria::of(&plan);
    let mut rk4 = Rk4::<R>::new(model.state_len());
    let mut series = series_every.map(|_| Series::default());
    let dt = R::of(case.dt_s);
    let planned_tail = R::of(plan.tail_start_m);
    for step in 0..=plan.steps {
        let s = step as f64 * case.dt_s * v;
        if step % plan.sample_every == 0 {
            let y = x[plan.observed];
            tracker.push(R::of(s), y);
            // The stop criteria, every sample (0.05 m): a table lookup, and the contact forces
            // only on a flanging wheel.
            if let Some(reason) = stops.check(model, &x, s) {
                tracker.mark_unbounded(reason, s);
                drop_early_tail(&mut tracker, planned_tail, R::of(s));
                break;
            }
            if settle.sample(&mut tracker, planned_tail, R::of(s), y) {
                break;
            }
        }
        if let (Some(every), Some(out)) = (series_every, series.as_mut()) {
            if step % every == 0 {
                record(model, &x, s, out);
            }
        }
        if step < plan.steps {
            rk4.step(model, R::of(step as f64 * case.dt_s), dt, &mut x);
        }
    }
    RunResult {
        classification: classify_run(&tracker, &settle, &Tolerances::default(), v),
        final_state: x.iter().map(|v| v.as_f64()).collect(),
        stationary_state: Vec::new(),
        series,
        note: None,
    }
}

/// The stop criteria of one run (used by [`integrate`] and the ramp, checked every
/// sample): non-finite state, y_rel or yaw beyond the tables, Nadal's flange-climb limit
/// exceeded on a flanging wheel (contact angle > 0.8 rad) for 2 m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StopCriteria {
    /// Largest |y_rel| of either wheelset [m].
    pub y_limit: f64,
    /// Largest |yaw| of either wheelset [rad].
    pub yaw_limit: f64,
    /// Where the current stretch of Nadal's limit being exceeded began [m].
    climbing_since: Option<f64>,
}

impl StopCriteria {
    pub fn of(plan: &StepPlan) -> StopCriteria {
        StopCriteria {
            y_limit: plan.y_limit,
            yaw_limit: plan.yaw_limit,
            climbing_since: None,
        }
    }

    /// Why the run must stop at distance `s` in state `x`, if it must.
    pub fn check<R: Real>(&mut self, model: &Model<R>, x: &[R], s: f64) -> Option<UnboundedReason> {
        if x.iter().any(|v| !v.is_finite()) {
            return Some(UnboundedReason::NonFinite);
        }
        let mut flanging = false;
        let layout = &model.layout;
        for i in 0..layout.wheelsets.len() {
            let (y_rel, yaw) = (layout.y_rel(i, x), layout.yaw(i, x));
            if y_rel.as_f64().abs() > self.y_limit {
                return Some(UnboundedReason::TableRangeExceeded);
            }
            if yaw.as_f64().abs() > self.yaw_limit {
                return Some(UnboundedReason::YawLimit);
            }
            let sample = model.table.sample(y_rel, yaw);
            flanging |= sample
                .wheels
                .iter()
                .any(|e| e.contact_angle.as_f64() > FLANGE_ANGLE_RAD);
        }
        // Nadal's check needs the contact forces (four FASTSIM calls): only on a flanging
        // wheel, whose contact angle the table gives without them.
        let mu = model.params.friction.as_f64();
        let report = flanging.then(|| model.contact_report(x));
        let wheels = report.iter().flat_map(|r| r.wheels.iter().flatten());
        let climbing = wheels.enumerate().any(|(k, w)| {
            let sigma = if k % 2 == 0 { 1.0 } else { -1.0 };
            let (angle, q) = (w.contact_angle.as_f64(), w.force[2].as_f64());
            // Nadal: the rail's lateral force on the flanging wheel, towards the track centre.
            let y_out = -sigma * w.force[1].as_f64();
            let tan = angle.tan();
            angle > FLANGE_ANGLE_RAD && q > 0.0 && y_out / q > (tan - mu) / (1.0 + mu * tan)
        });
        match (climbing, self.climbing_since) {
            (true, None) => self.climbing_since = Some(s),
            (true, Some(start)) if s - start > CLIMB_DISTANCE_M => {
                return Some(UnboundedReason::FlangeClimb)
            }
            (false, _) => self.climbing_since = None,
            _ => {}
        }
        None
    }
}

fn record<R: Real>(model: &Model<R>, x: &[R], s: f64, out: &mut Series) {
    let report = model.contact_report(x);
    out.distance_m.push(s);
    out.states.push(x.iter().map(|v| v.as_f64()).collect());
    let wheels = || report.wheels.iter().flatten();
    out.normal_n
        .push(wheels().map(|w| w.normal.as_f64()).collect());
    out.lateral_n
        .push(wheels().map(|w| w.force[1].as_f64()).collect());
}

#[cfg(test)]
mod tests;
