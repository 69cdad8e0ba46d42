//! The integration step as a function of speed: the step a user asks for ([`StepSize`]:
//! `auto` or seconds), and the rule it resolves to for one vehicle ([`StepRule`]: fixed, or
//! growing with speed up to [`MAX_AUTO_DT_S`]). Why the automatic step grows with speed, and
//! the creep rate it is resolved with, are the run's business (`crate::simulate`'s step rule).

use crate::error::InputError;
use std::fmt;
use std::str::FromStr;

/// Largest step the automatic rule takes [s].
pub const MAX_AUTO_DT_S: f64 = 5e-4;

/// `lambda(V) dt` of the fastest creep-damped mode under the automatic rule.
pub const AUTO_STEP_FACTOR: f64 = 2.0;

/// Range of steps a user may give [s].
pub const DT_RANGE_S: (f64, f64) = (1e-6, 2e-3);

/// The step as the user asks for it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StepSize {
    /// Chosen per speed (`crate::simulate::Simulation::step_rule`).
    #[default]
    Auto,
    /// The same step at every speed [s].
    Fixed(f64),
}

impl FromStr for StepSize {
    type Err = InputError;
    fn from_str(text: &str) -> Result<Self, InputError> {
        let text = text.trim();
        if text.eq_ignore_ascii_case("auto") {
            return Ok(StepSize::Auto);
        }
        let dt: f64 = text
            .parse()
            .map_err(|_| InputError::parameter("dt", text, "expected `auto` or seconds"))?;
        let (lo, hi) = DT_RANGE_S;
        if !(lo..=hi).contains(&dt) {
            return Err(InputError::parameter(
                "dt",
                text,
                format!("expected a step in [{lo}, {hi}] s"),
            ));
        }
        Ok(StepSize::Fixed(dt))
    }
}

impl fmt::Display for StepSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepSize::Auto => f.write_str("auto"),
            StepSize::Fixed(dt) => write!(f, "{dt}"),
        }
    }
}

/// The step as a function of speed, resolved for one vehicle on one pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepRule {
    /// `min(MAX_AUTO_DT_S, AUTO_STEP_FACTOR V / creep_rate)`; `creep_rate` is `K` [m/s^2].
    Auto {
        creep_rate: f64,
    },
    Fixed(f64),
}

impl StepRule {
    /// The step at speed `v_mps` [s].
    pub fn dt_at(&self, v_mps: f64) -> f64 {
        match *self {
            StepRule::Fixed(dt) => dt,
            StepRule::Auto { creep_rate } => {
                let (lo, _) = DT_RANGE_S;
                (AUTO_STEP_FACTOR * v_mps.abs() / creep_rate).clamp(lo, MAX_AUTO_DT_S)
            }
        }
    }
}

/// A spacing along the track as a whole number of steps of `step_m` metres (at least one).
pub fn whole_steps(spacing_m: f64, step_m: f64) -> u64 {
    ((spacing_m / step_m).round() as u64).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_auto_and_seconds_and_rejects_the_rest() {
        assert_eq!("auto".parse::<StepSize>().unwrap(), StepSize::Auto);
        assert_eq!(" AUTO ".parse::<StepSize>().unwrap(), StepSize::Auto);
        assert_eq!(
            "2.5e-4".parse::<StepSize>().unwrap(),
            StepSize::Fixed(2.5e-4)
        );
        for bad in ["", "fast", "0", "-1e-4", "0.01", "nan"] {
            let err = bad.parse::<StepSize>().unwrap_err().to_string();
            assert!(err.contains("dt"), "{bad}: {err}");
        }
        assert_eq!(StepSize::Fixed(2.5e-4).to_string(), "0.00025");
    }

    #[test]
    fn auto_rule_grows_with_speed_up_to_the_cap() {
        let rule = StepRule::Auto { creep_rate: 6.5e4 };
        assert!((rule.dt_at(5.0) - AUTO_STEP_FACTOR * 5.0 / 6.5e4).abs() < 1e-15);
        assert!(rule.dt_at(5.0) < rule.dt_at(10.0));
        assert_eq!(rule.dt_at(40.0), MAX_AUTO_DT_S);
        assert_eq!(rule.dt_at(0.0), DT_RANGE_S.0);
        assert_eq!(StepRule::Fixed(1e-4).dt_at(70.0), 1e-4);
    }
}
