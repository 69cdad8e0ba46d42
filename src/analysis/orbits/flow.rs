//! The flow map of an autonomous system, which is all the orbit solver asks of a model:
//! [`Flow`] runs a batch of trajectories ([`FlowRun`]: a start state carried over a period
//! in a fixed number of RK4 steps at one parameter value) and gives the vector field, the
//! Poincaré section and the scales of its state. [`run_on_pool`] runs the batches of any
//! parametrised [`OdeSystem`] on the rayon pool; the vehicle's flow
//! ([`super::VehicleFlow`]) hands its batches to the batch engine's backend instead.

use crate::integrate::{Control, OdeSystem, Rk4};

/// One trajectory of a batch: `start` carried over `period` in `steps` equal RK4 steps at
/// parameter value `param`.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowRun {
    pub param: f64,
    pub period: f64,
    pub steps: u64,
    pub start: Vec<f64>,
}

/// The Poincaré section the orbit starts on: component `index` of the state equals `value`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    pub index: usize,
    pub value: f64,
}

/// The flow of an autonomous system `dx/dt = f(x; p)` in one parameter `p`.
pub trait Flow {
    /// The system at parameter value `param`.
    type System: OdeSystem<f64>;

    /// Builds the system at `param`, or says why it cannot.
    fn system(&self, param: f64) -> Result<Self::System, String>;

    /// State dimension.
    fn dim(&self) -> usize;

    /// Largest RK4 step that resolves the system at `param`.
    fn max_step(&self, param: f64) -> f64;

    /// Typical magnitude of each state component: the unit of finite-difference
    /// perturbations, residuals and arclength.
    fn scales(&self) -> Vec<f64>;

    /// Typical magnitude of a change of the parameter (arclength's unit along it).
    fn param_scale(&self) -> f64 {
        1.0
    }

    /// The section every orbit starts on.
    fn section(&self) -> Section;

    /// The component whose extremes describe an orbit (its amplitude).
    fn observed(&self) -> usize;

    /// Who runs the batches, for messages.
    fn runner(&self) -> String;

    /// The final state of every run, in order, or why that run failed (one batch).
    fn run(&self, runs: &[FlowRun]) -> Vec<Result<Vec<f64>, String>>;

    /// The vector field at `x`.
    fn field(&self, param: f64, x: &[f64]) -> Result<Vec<f64>, String> {
        let system = self.system(param)?;
        let mut dxdt = vec![0.0; self.dim()];
        system.rhs(0.0, x, &mut dxdt);
        match dxdt.iter().all(|v| v.is_finite()) {
            true => Ok(dxdt),
            false => Err("non-finite vector field".to_string()),
        }
    }

    /// The smallest and largest value of the observed component along the orbit `run`
    /// (integrated here in f64): the extremes of the parabolas through each sample that is
    /// an extreme and its neighbours, the samples read cyclically (the run is one period).
    fn extremes(&self, run: &FlowRun) -> Result<(f64, f64), String> {
        let system = self.system(run.param)?;
        let k = self.observed();
        let mut samples = Vec::with_capacity(run.steps as usize + 1);
        integrate(&system, run, |x| {
            samples.push(x[k]);
            Control::Continue
        })?;
        Ok(cyclic_extremes(&samples))
    }
}

/// The smallest and largest value of a periodic signal sampled at equal steps (`samples`
/// covers one period, its last sample the first one again), each refined by the parabola
/// through the extreme sample and its neighbours.
pub fn cyclic_extremes(samples: &[f64]) -> (f64, f64) {
    let n = samples.len().saturating_sub(1);
    if n < 3 {
        let lo = samples.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        return (lo, hi);
    }
    let at = |i: usize| samples[i % n];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let (a, b, c) = (at(i + n - 1), at(i), at(i + 1));
        let curvature = a - 2.0 * b + c;
        let peak = if curvature != 0.0 && (b - a) * (c - b) <= 0.0 {
            b - (a - c) * (a - c) / (8.0 * curvature)
        } else {
            b
        };
        lo = lo.min(peak.min(b));
        hi = hi.max(peak.max(b));
    }
    (lo, hi)
}

/// Runs a batch of `flow` on the rayon pool, one run per task, each integrated by
/// [`integrate`] (what [`Flow::run`] does for systems without a backend of their own).
pub fn run_on_pool<F: Flow + Sync>(flow: &F, runs: &[FlowRun]) -> Vec<Result<Vec<f64>, String>> {
    use rayon::prelude::*;
    runs.par_iter()
        .with_max_len(1)
        .map(|run| {
            let system = flow.system(run.param)?;
            integrate(&system, run, |_| Control::Continue)
        })
        .collect()
}

/// Carries `run.start` over `run.period` in `run.steps` RK4 steps of `sys`, showing every
/// state (the start included) to `observe`, which may end the run early
/// ([`Control::Stop`]); the last state, or why the run failed.
pub fn integrate<S: OdeSystem<f64> + ?Sized>(
    sys: &S,
    run: &FlowRun,
    mut observe: impl FnMut(&[f64]) -> Control,
) -> Result<Vec<f64>, String> {
    let n = sys.dim();
    if run.start.len() != n {
        return Err(format!(
            "start state has {} components, the system {n}",
            run.start.len()
        ));
    }
    if !(run.period.is_finite() && run.period > 0.0 && run.steps > 0) {
        return Err(format!(
            "period {} s in {} steps: need a finite period > 0 and at least one step",
            run.period, run.steps
        ));
    }
    let h = run.period / run.steps as f64;
    let mut x = run.start.clone();
    let mut rk4 = Rk4::<f64>::new(n);
    let mut control = observe(&x);
    for k in 0..run.steps {
        if control == Control::Stop {
            break;
        }
        rk4.step(sys, k as f64 * h, h, &mut x);
        control = observe(&x);
    }
    match x.iter().all(|v| v.is_finite()) {
        true => Ok(x),
        false => Err("the trajectory became non-finite".to_string()),
    }
}
