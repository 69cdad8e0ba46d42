//! What an ensemble gave, as a whole: the band of each output (min, 5 %, median, 95 %, max
//! over the samples that have it) and, for a Saltelli design, each output's first-order and
//! total Sobol indices per input with bootstrap confidence intervals; `summary.json` and the
//! printed table and ranking.

use super::evaluate::SampleOutputs;
use super::indices::sobol_indices;
use super::spec::Ensemble;
use serde::Serialize;
use std::collections::BTreeMap;

/// Reads one output of a sample.
pub type ReadOutput = fn(&SampleOutputs) -> Option<f64>;

/// True where a sample's output lies outside the searched speeds.
pub type OutOfRange = fn(&SampleOutputs) -> bool;

/// The outputs a summary covers: name, how to read it from a sample, and whether it lies
/// above or below the search (v_c, v_n: those samples count at the top or bottom speed, see
/// [`summarise`]).
pub const OUTPUTS: [(&str, ReadOutput, OutOfRange, OutOfRange); 6] = [
    (
        "v_c_mps",
        |o| o.v_c_mps,
        |o| o.v_c_above_range,
        |o| o.v_c_below_range,
    ),
    (
        "v_n_mps",
        |o| o.v_n_mps,
        |o| o.v_n_above_range,
        |o| o.v_n_below_range,
    ),
    ("v_s_mps", |o| o.v_s_mps, |_| false, |_| false),
    ("conicity_1mm", |o| o.conicity[0], |_| false, |_| false),
    ("conicity_2mm", |o| o.conicity[1], |_| false, |_| false),
    ("conicity_3mm", |o| o.conicity[2], |_| false, |_| false),
];

/// Outputs with Sobol indices (v_s is too often missing: a bisection rarely runs into it).
pub const INDEXED: [&str; 5] = [
    "v_c_mps",
    "v_n_mps",
    "conicity_1mm",
    "conicity_2mm",
    "conicity_3mm",
];

/// The band of one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Band {
    pub output: String,
    /// Samples that have the output.
    pub count: usize,
    /// Samples whose value lies above the searched speeds, counted at the top speed.
    pub above_range: usize,
    /// Samples whose value lies below (or at) the bottom speed, counted there.
    pub below_range: usize,
    /// Samples without it (failed, or none in the searched range).
    pub missing: usize,
    pub min: Option<f64>,
    pub p05: Option<f64>,
    pub median: Option<f64>,
    pub p95: Option<f64>,
    pub max: Option<f64>,
}

/// Quantile `p` of sorted `x` (linear between order statistics, R's type 7).
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let h = p * (sorted.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h - h.floor());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    Some(sorted[i] + f * (next - sorted[i]))
}

/// The band of values `values` (None: missing), `above_range` of them at the top speed and
/// `below_range` at the bottom one.
pub fn band(output: &str, values: &[Option<f64>], above_range: usize, below_range: usize) -> Band {
    let mut x: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    x.sort_by(f64::total_cmp);
    Band {
        output: output.to_string(),
        count: x.len(),
        above_range,
        below_range,
        missing: values.len() - x.len(),
        min: x.first().copied(),
        p05: quantile(&x, 0.05),
        median: quantile(&x, 0.5),
        p95: quantile(&x, 0.95),
        max: x.last().copied(),
    }
}

/// One input's indices for one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputIndices {
    pub input: String,
    pub first_order: Option<f64>,
    pub first_order_ci: Option<(f64, f64)>,
    pub total: Option<f64>,
    pub total_ci: Option<(f64, f64)>,
    /// Base rows the estimates used (rows with a missing output are left out).
    pub rows: usize,
}

/// Everything `summary.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub ensemble: String,
    pub vehicle: String,
    pub method: String,
    pub base_samples: Option<usize>,
    pub samples: usize,
    pub seed: u64,
    pub inputs: Vec<String>,
    pub bands: Vec<Band>,
    /// Per indexed output, one entry per input (Saltelli designs only).
    pub indices: BTreeMap<String, Vec<InputIndices>>,
    /// Why an output has no indices (zero variance, too few rows).
    pub index_notes: BTreeMap<String, String>,
    /// Confidence of the bootstrap intervals.
    pub confidence: f64,
}

/// Confidence level of the bootstrap intervals.
pub const CONFIDENCE: f64 = 0.95;

/// The summary of the outputs `outputs` (by sample index, the whole design) of `ensemble`;
/// `saltelli` is the design's `(N, d)`.
pub fn summarise(
    ensemble: &Ensemble,
    vehicle: &str,
    outputs: &BTreeMap<usize, SampleOutputs>,
    total_samples: usize,
    saltelli: Option<super::run::SaltelliShape>,
) -> Summary {
    let (bottom, top) = (ensemble.search.min_mps, ensemble.search.max_mps);
    // A v_c or v_n outside the search counts at its end: dropping those samples would drop
    // exactly the most (or least) stable vehicles and bias the band and the indices.
    let column = |read: ReadOutput, above: OutOfRange, below: OutOfRange| -> Vec<Option<f64>> {
        (0..total_samples)
            .map(|i| {
                let o = outputs.get(&i)?;
                read(o)
                    .or(above(o).then_some(top))
                    .or(below(o).then_some(bottom))
            })
            .collect()
    };
    let columns: Vec<Vec<Option<f64>>> = OUTPUTS
        .iter()
        .map(|(_, read, above, below)| column(*read, *above, *below))
        .collect();
    let bands = OUTPUTS
        .iter()
        .zip(&columns)
        .map(|((name, _, above, below), values)| {
            let count = |f: &OutOfRange| outputs.values().filter(|o| f(o)).count();
            band(name, values, count(above), count(below))
        })
        .collect();
    let mut indices = BTreeMap::new();
    let mut index_notes = BTreeMap::new();
    if let Some((n, d)) = saltelli {
        let s = &ensemble.sampling;
        for ((name, ..), values) in OUTPUTS
            .iter()
            .zip(&columns)
            .filter(|((name, ..), _)| INDEXED.contains(name))
        {
            let result = sobol_indices(values, n, d).and_then(|r| {
                if s.bootstrap == 0 {
                    Ok(r)
                } else {
                    r.with_bootstrap(s.bootstrap, CONFIDENCE, s.seed ^ 0x5eed)
                }
            });
            match result {
                Ok(r) if r.variance.is_some_and(|v| v > 0.0) => {
                    let per_input = ensemble
                        .inputs
                        .iter()
                        .zip(r.first_order.iter().zip(&r.total))
                        .map(|(input, (first, total))| InputIndices {
                            input: input.name.clone(),
                            first_order: first.value,
                            first_order_ci: first.interval,
                            total: total.value,
                            total_ci: total.interval,
                            rows: first.rows_used.min(total.rows_used),
                        })
                        .collect();
                    indices.insert(name.to_string(), per_input);
                }
                Ok(r) => {
                    let why = match r.variance {
                        Some(_) => "the output does not vary over the samples".to_string(),
                        None => "no sample has this output".to_string(),
                    };
                    index_notes.insert(name.to_string(), why);
                }
                Err(why) => {
                    index_notes.insert(name.to_string(), why.to_string());
                }
            }
        }
    }
    Summary {
        ensemble: ensemble.name.clone(),
        vehicle: vehicle.to_string(),
        method: format!("{:?}", ensemble.sampling.method).to_lowercase(),
        base_samples: saltelli.map(|(n, _)| n),
        samples: total_samples,
        seed: ensemble.sampling.seed,
        inputs: ensemble.inputs.iter().map(|i| i.name.clone()).collect(),
        bands,
        indices,
        index_notes,
        confidence: CONFIDENCE,
    }
}

fn num(x: Option<f64>, digits: usize) -> String {
    x.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// The band table and, per indexed output, the inputs ranked by total index.
pub fn table(summary: &Summary) -> String {
    let mut t = String::from(
        "output          samples  above  below  missing      min       5%   median      95%      max\n",
    );
    for b in &summary.bands {
        let digits = if b.output.starts_with("conicity") {
            4
        } else {
            2
        };
        t.push_str(&format!(
            "{:<15} {:>7} {:>6} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
            b.output,
            b.count,
            b.above_range,
            b.below_range,
            b.missing,
            num(b.min, digits),
            num(b.p05, digits),
            num(b.median, digits),
            num(b.p95, digits),
            num(b.max, digits)
        ));
    }
    for (output, per_input) in &summary.indices {
        let mut ranked: Vec<&InputIndices> = per_input.iter().collect();
        ranked.sort_by(|a, b| {
            b.total
                .unwrap_or(f64::NEG_INFINITY)
                .total_cmp(&a.total.unwrap_or(f64::NEG_INFINITY))
        });
        t.push_str(&format!(
            "\n{output}: inputs by total index (S_T; first order S; {:.0} % bootstrap intervals)\n",
            100.0 * summary.confidence
        ));
        for (rank, i) in ranked.iter().enumerate() {
            let ci = |c: Option<(f64, f64)>| {
                c.map_or("".into(), |(lo, hi)| format!(" [{lo:.2}, {hi:.2}]"))
            };
            t.push_str(&format!(
                "  {}. {:<24} S_T {}{}   S {}{}\n",
                rank + 1,
                i.input,
                num(i.total, 2),
                ci(i.total_ci),
                num(i.first_order, 2),
                ci(i.first_order_ci)
            ));
        }
    }
    for (output, why) in &summary.index_notes {
        t.push_str(&format!("\n{output}: no indices ({why})\n"));
    }
    t
}
