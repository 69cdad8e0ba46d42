//! The ensemble file (`railstab sensitivity --ensemble FILE`): which inputs vary and how
//! (each a key of the vehicle file or a case parameter, with its distribution), how they are
//! sampled, and the speed search every sample runs. Read from TOML and checked whole; a bad
//! file is refused with its name, line, field and value.
//!
//! An input's `key` is a vehicle-file [`KeyPath`] (`track_geometry.gauge_m`,
//! `element[*].at_m[1]`, `contact.contact_model`, `smoothing.wheel_length_m`) or one of the
//! case parameters [`CASE_KEYS`]: `radius_m`, `cant_m`, and `wheel` / `rail` (a list of
//! profiles: built-in names or files).

use super::distribution::Distribution;
use crate::error::InputError;
use crate::vehicle::overrides::KeyPath;
use serde::Deserialize;

/// The built-in ensemble: HSFV1 on straight track over its tolerances.
pub const DEFAULT_ENSEMBLE_TOML: &str =
    include_str!("../../profiles/ensembles/hsfv1-straight.toml");

/// Name the built-in ensemble is reported under.
pub const DEFAULT_ENSEMBLE_NAME: &str = "profiles/ensembles/hsfv1-straight.toml (built in)";

/// The fixed columns of `samples.csv`: `sample` and `block` before the inputs, the outputs
/// after them. No input may be named like one.
pub const SAMPLE_COLUMNS: [&str; 17] = [
    "sample",
    "block",
    "v_c_mps",
    "f_c_hz",
    "v_n_mps",
    "v_s_mps",
    "v_c_above_range",
    "v_n_above_range",
    "v_c_below_range",
    "v_n_below_range",
    "class_at_v_n",
    "conicity_1mm",
    "conicity_2mm",
    "conicity_3mm",
    "runs",
    "ok",
    "note",
];

/// Inputs that are parameters of the case or of the pair, not keys of the vehicle file.
pub const CASE_KEYS: [&str; 4] = ["radius_m", "cant_m", "wheel", "rail"];

/// How the unit design is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Saltelli's design from a scrambled Sobol sequence: N (d + 2) samples, first-order and
    /// total Sobol indices.
    Sobol,
    /// Saltelli's design from two Latin hypercubes: N (d + 2) samples, indices as for sobol.
    Lhs,
    /// The full tensor grid (`levels` per continuous input, every value of a list): the band
    /// only, no indices.
    Grid,
}

/// `[sampling]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    pub method: Method,
    /// N: base samples of the Saltelli design.
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Levels per continuous input of a grid.
    #[serde(default = "default_levels")]
    pub levels: usize,
    pub seed: u64,
    /// Bootstrap resamples of the confidence intervals.
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
}

fn default_samples() -> usize {
    32
}
fn default_levels() -> usize {
    5
}
fn default_bootstrap() -> usize {
    1000
}

/// `[search]`: the runs that find each sample's critical speeds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Search {
    /// Lowest and highest speed of the v_n bisection and of the v_c scan [m/s].
    pub min_mps: f64,
    pub max_mps: f64,
    /// The speed grid of the bisection (v_n is a multiple of it above `min_mps`) [m/s].
    pub step_mps: f64,
    /// Initial lateral displacement of both wheelsets [m].
    pub y0_m: f64,
    /// Distance of every run [m].
    pub distance_m: f64,
}

/// One `[[input]]` as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputToml {
    name: String,
    key: String,
    uniform: Option<[f64; 2]>,
    normal: Option<[f64; 2]>,
    truncated_normal: Option<[f64; 4]>,
    values: Option<Vec<f64>>,
    choices: Option<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct EnsembleToml {
    name: String,
    vehicle: Option<String>,
    #[serde(default = "default_wheel")]
    wheel: String,
    #[serde(default = "default_rail")]
    rail: String,
    #[serde(default = "default_radius")]
    radius_m: f64,
    sampling: Sampling,
    search: Search,
    input: Vec<InputToml>,
}

fn default_wheel() -> String {
    "s1002".into()
}
fn default_rail() -> String {
    "uic60".into()
}
fn default_radius() -> f64 {
    f64::INFINITY
}

/// Where an input's value goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A key of the vehicle file.
    Vehicle(KeyPath),
    /// The curve radius [m] (`inf`: straight).
    Radius,
    /// The cant [m].
    Cant,
    /// The wheel profile.
    Wheel,
    /// The rail profile.
    Rail,
}

/// What an input takes: numbers from a distribution, or one of a list of words.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    Numbers(Distribution),
    Choices(Vec<String>),
}

/// One checked input.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    pub name: String,
    pub target: Target,
    pub values: Values,
}

/// A value an input took in one sample.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Choice(String),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{x}"),
            Value::Choice(c) => f.write_str(c),
        }
    }
}

impl Input {
    /// The value at unit coordinate `u` in (0, 1).
    pub fn value_at(&self, u: f64) -> Value {
        match &self.values {
            Values::Numbers(d) => Value::Number(d.quantile(u)),
            Values::Choices(c) => {
                let i = ((u * c.len() as f64) as usize).min(c.len() - 1);
                Value::Choice(c[i].clone())
            }
        }
    }

    /// Grid levels of this input: every value of a list, `levels` of a distribution.
    pub fn grid_levels(&self, levels: usize) -> usize {
        match &self.values {
            Values::Numbers(Distribution::Discrete(v)) => v.len(),
            Values::Choices(c) => c.len(),
            Values::Numbers(_) => levels,
        }
    }
}

/// A checked ensemble file.
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    pub name: String,
    /// The vehicle (a built-in name or a file); `None`: HSFV1.
    pub vehicle: Option<String>,
    pub wheel: String,
    pub rail: String,
    pub radius_m: f64,
    pub sampling: Sampling,
    pub search: Search,
    pub inputs: Vec<Input>,
}

impl Ensemble {
    /// The built-in ensemble.
    pub fn built_in() -> Ensemble {
        Ensemble::from_toml_str(DEFAULT_ENSEMBLE_TOML, DEFAULT_ENSEMBLE_NAME)
            .expect("the built-in ensemble is valid (tested)")
    }

    /// Reads and checks an ensemble file.
    pub fn from_file(path: &std::path::Path) -> Result<Ensemble, InputError> {
        let bytes = std::fs::read(path).map_err(|e| InputError::io(path, e))?;
        let name = path.display().to_string();
        let text = crate::profile::decode_utf8(&name, bytes)?;
        Ensemble::from_toml_str(&text, &name)
    }

    /// Parses and checks ensemble TOML `text`; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Ensemble, InputError> {
        let raw: EnsembleToml = toml::from_str(text).map_err(|err| {
            let line = err
                .span()
                .map_or(0, |s| crate::vehicle::line_of_offset(text, s.start));
            InputError::field(file, line, "ensemble", "", err.message().to_string())
        })?;
        let at = |field: &str, value: String, reason: &str, line: usize| {
            InputError::field(file, line, field, value, reason)
        };
        let line_of = |needle: &str| {
            text.lines()
                .position(|l| l.trim_start().starts_with(needle))
                .map_or(0, |i| i + 1)
        };
        let s = &raw.sampling;
        let sampling_line = line_of("[sampling]");
        if s.samples < 2 || s.samples > 1 << 20 {
            return Err(at(
                "sampling.samples",
                s.samples.to_string(),
                "must be in 2..=1048576",
                sampling_line,
            ));
        }
        if s.levels < 1 || s.levels > 1000 {
            return Err(at(
                "sampling.levels",
                s.levels.to_string(),
                "must be in 1..=1000",
                sampling_line,
            ));
        }
        if s.bootstrap > 100_000 {
            return Err(at(
                "sampling.bootstrap",
                s.bootstrap.to_string(),
                "must be at most 100000",
                sampling_line,
            ));
        }
        let q = &raw.search;
        let search_line = line_of("[search]");
        let (lo, hi) = crate::simulate::SPEED_RANGE_MPS;
        let steps = (q.max_mps - q.min_mps) / q.step_mps;
        let speeds_ok = q.min_mps.is_finite()
            && q.min_mps >= lo
            && q.max_mps.is_finite()
            && q.max_mps <= hi
            && q.max_mps > q.min_mps
            && q.step_mps > 0.0
            && (1.0..=10_000.0).contains(&steps)
            && (steps - steps.round()).abs() < 1e-9 * steps.max(1.0);
        if !speeds_ok {
            return Err(at(
                "search",
                format!("min {} max {} step {}", q.min_mps, q.max_mps, q.step_mps),
                &format!(
                    "needs {lo} <= min_mps < max_mps <= {hi} m/s and a step_mps that divides max_mps - min_mps into 1 to 10000 steps"
                ),
                search_line,
            ));
        }
        if !(q.y0_m.is_finite() && q.y0_m.abs() <= 0.012) {
            return Err(at(
                "search.y0_m",
                q.y0_m.to_string(),
                "must lie in [-0.012, 0.012] m",
                search_line,
            ));
        }
        if !(q.distance_m.is_finite() && q.distance_m >= 1.0 && q.distance_m <= 1e6) {
            return Err(at(
                "search.distance_m",
                q.distance_m.to_string(),
                "must lie in [1, 1e6] m",
                search_line,
            ));
        }
        if raw.radius_m.is_nan() || raw.radius_m <= 0.0 {
            return Err(at(
                "radius_m",
                raw.radius_m.to_string(),
                "must be > 0 (inf: straight)",
                line_of("radius_m"),
            ));
        }
        if raw.input.is_empty() {
            return Err(InputError::file(file, "needs at least one [[input]]"));
        }
        let input_lines: Vec<usize> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| {
                let t = l.split('#').next().unwrap_or("").trim();
                t.starts_with("[[") && t.trim_matches(|c| c == '[' || c == ']').trim() == "input"
            })
            .map(|(i, _)| i + 1)
            .collect();
        let mut inputs: Vec<Input> = Vec::new();
        for (k, i) in raw.input.iter().enumerate() {
            let line = input_lines.get(k).copied().unwrap_or(0);
            let field = |f: &str| format!("input[{}].{f}", i.name);
            let reserved = SAMPLE_COLUMNS.contains(&i.name.as_str());
            if inputs.iter().any(|o| o.name == i.name) || i.name.trim().is_empty() || reserved {
                return Err(at(
                    &field("name"),
                    i.name.clone(),
                    "must be a unique, non-empty name that is not a column of samples.csv",
                    line,
                ));
            }
            let target = match i.key.as_str() {
                "radius_m" => Target::Radius,
                "cant_m" => Target::Cant,
                "wheel" => Target::Wheel,
                "rail" => Target::Rail,
                key => Target::Vehicle(
                    key.parse()
                        .map_err(|why: String| at(&field("key"), key.into(), &why, line))?,
                ),
            };
            let given = [
                i.uniform.is_some(),
                i.normal.is_some(),
                i.truncated_normal.is_some(),
                i.values.is_some(),
                i.choices.is_some(),
            ];
            if given.iter().filter(|g| **g).count() != 1 {
                return Err(at(
                    &field("distribution"),
                    String::new(),
                    "give exactly one of uniform = [lo, hi], normal = [mean, sd], truncated_normal = [mean, sd, lo, hi], values = [...], choices = [...]",
                    line,
                ));
            }
            let values = if let Some(c) = &i.choices {
                if c.is_empty() {
                    return Err(at(
                        &field("choices"),
                        "[]".into(),
                        "must not be empty",
                        line,
                    ));
                }
                Values::Choices(c.clone())
            } else {
                let d = if let Some([lo, hi]) = i.uniform {
                    Distribution::Uniform { lo, hi }
                } else if let Some([mean, sd]) = i.normal {
                    Distribution::Normal { mean, sd }
                } else if let Some([mean, sd, lo, hi]) = i.truncated_normal {
                    Distribution::TruncatedNormal { mean, sd, lo, hi }
                } else {
                    Distribution::Discrete(i.values.clone().unwrap_or_default())
                };
                d.validate()
                    .map_err(|why| at(&field("distribution"), format!("{d:?}"), &why, line))?;
                Values::Numbers(d)
            };
            let words = matches!(target, Target::Wheel | Target::Rail);
            if words != matches!(values, Values::Choices(_))
                && matches!(
                    target,
                    Target::Wheel | Target::Rail | Target::Radius | Target::Cant
                )
            {
                let why = if words {
                    "a profile input takes choices = [\"name or file\", ...]"
                } else {
                    "a radius or cant takes numbers"
                };
                return Err(at(&field("key"), i.key.clone(), why, line));
            }
            if raw.input[..k].iter().any(|o| o.key == i.key) {
                return Err(at(
                    &field("key"),
                    i.key.clone(),
                    "another input sets the same key",
                    line,
                ));
            }
            inputs.push(Input {
                name: i.name.clone(),
                target,
                values,
            });
        }
        let has = |t: fn(&Target) -> bool| inputs.iter().any(|i| t(&i.target));
        if raw.radius_m.is_infinite()
            && has(|t| matches!(t, Target::Cant))
            && !has(|t| matches!(t, Target::Radius))
        {
            return Err(at(
                "input.key",
                "cant_m".into(),
                "straight track (radius_m = inf) has no cant: give a radius_m or a radius input",
                line_of("radius_m"),
            ));
        }
        Ok(Ensemble {
            name: raw.name,
            vehicle: raw.vehicle,
            wheel: raw.wheel,
            rail: raw.rail,
            radius_m: raw.radius_m,
            sampling: raw.sampling,
            search: raw.search,
            inputs,
        })
    }
}
