//! The ensemble run: the design's samples ([`samples`]), each evaluated on its own
//! ([`super::evaluate`]) on all CPU cores or in lockstep batches ([`super::lockstep`]; see
//! [`Runner`]), and `samples.csv` written a row per finished sample as it goes. A run with `resume` keeps the rows already written (in `samples.csv` and in
//! the shards' `samples.shard-K-of-N.csv` of the output folder) after checking each against
//! the design, and runs only the missing samples; a shard runs every N-th sample.

use super::evaluate::{evaluate, BackendFactory, BaseVehicle, SampleOutputs};
use super::indices::SaltelliDesign;
use super::lockstep::{evaluate_in_lockstep, MembersFactory, GROUP_SAMPLES};
use super::sampling::{full_grid, Sampler};
use super::spec::{Ensemble, Method, Value, SAMPLE_COLUMNS};
use crate::ensemble::progress::Progress;
use crate::ensemble::{csv_line, Shard};
use crate::error::InputError;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// One sample of the design.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// 0-based index in the design.
    pub index: usize,
    /// Where it sits in Saltelli's design: `A`, `B`, `AB:<input>`; `grid` for a grid.
    pub block: String,
    /// The input values, one per input.
    pub values: Vec<Value>,
}

/// `(N, d)` of a Saltelli design: base samples and inputs.
pub type SaltelliShape = (usize, usize);

/// The design of `ensemble`: its samples, and the shape of a Saltelli design (None: a grid).
pub fn samples(ensemble: &Ensemble) -> Result<(Vec<Sample>, Option<SaltelliShape>), InputError> {
    let d = ensemble.inputs.len();
    let s = &ensemble.sampling;
    let values_of = |unit: &[f64]| -> Vec<Value> {
        ensemble
            .inputs
            .iter()
            .zip(unit)
            .map(|(input, &u)| input.value_at(u))
            .collect()
    };
    if s.method == Method::Grid {
        let levels: Vec<usize> = ensemble
            .inputs
            .iter()
            .map(|i| i.grid_levels(s.levels))
            .collect();
        const MOST: usize = 1 << 20;
        if super::sampling::grid_size(&levels).is_none_or(|total| total > MOST) {
            return Err(InputError::parameter(
                "sampling.levels",
                s.levels,
                format!("the grid of {levels:?} levels holds more than {MOST} samples"),
            ));
        }
        let points = full_grid(&levels);
        let samples = points
            .iter()
            .enumerate()
            .map(|(index, unit)| Sample {
                index,
                block: "grid".into(),
                values: values_of(unit),
            })
            .collect();
        return Ok((samples, None));
    }
    let sampler = match s.method {
        Method::Lhs => Sampler::LatinHypercube,
        _ => Sampler::Sobol,
    };
    let design = SaltelliDesign::new(s.samples, d, s.seed, sampler)
        .map_err(|e| InputError::parameter("sampling", s.samples, e.to_string()))?;
    let points = design.points();
    let n = s.samples;
    let samples = points
        .iter()
        .enumerate()
        .map(|(index, unit)| {
            let block = match index / n {
                0 => "A".to_string(),
                1 => "B".to_string(),
                k => format!("AB:{}", ensemble.inputs[k - 2].name),
            };
            Sample {
                index,
                block,
                values: values_of(unit),
            }
        })
        .collect();
    Ok((samples, Some((n, d))))
}

/// Options of an ensemble run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// CPU threads (0: one per core).
    pub threads: usize,
    /// What runs the samples where it is not the CPU in f64 (`gpu f32`): part of the
    /// fingerprint, so `--resume` never mixes rows of both.
    pub backend: Option<String>,
    pub resume: bool,
    pub shard: Shard,
    pub output: PathBuf,
    pub progress: bool,
}

/// The output columns after the inputs.
pub const OUTPUT_COLUMNS: &[&str] = SAMPLE_COLUMNS.as_slice().split_at(2).1;

/// The header of `samples.csv` for `ensemble`.
pub fn header(ensemble: &Ensemble) -> Vec<String> {
    let (before, _) = SAMPLE_COLUMNS.split_at(2);
    let mut h: Vec<String> = before.iter().map(|c| c.to_string()).collect();
    h.extend(ensemble.inputs.iter().map(|i| i.name.clone()));
    h.extend(OUTPUT_COLUMNS.iter().map(|c| c.to_string()));
    h
}

fn cell(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| x.to_string())
}

/// One row of `samples.csv`.
pub fn row(sample: &Sample, out: &SampleOutputs) -> Vec<String> {
    let mut r = vec![sample.index.to_string(), sample.block.clone()];
    r.extend(sample.values.iter().map(|v| v.to_string()));
    r.extend([
        cell(out.v_c_mps),
        cell(out.f_c_hz),
        cell(out.v_n_mps),
        cell(out.v_s_mps),
        out.v_c_above_range.to_string(),
        out.v_n_above_range.to_string(),
        out.v_c_below_range.to_string(),
        out.v_n_below_range.to_string(),
        out.class_at_v_n.clone().unwrap_or_default(),
        cell(out.conicity[0]),
        cell(out.conicity[1]),
        cell(out.conicity[2]),
        out.runs.to_string(),
        out.ok.to_string(),
        out.note.clone().unwrap_or_default(),
    ]);
    r
}

/// Reads the outputs of one row written by [`row`], checking its inputs against `sample`.
fn parse_row(
    record: &csv::StringRecord,
    sample: &Sample,
    file: &Path,
    line: usize,
) -> Result<SampleOutputs, InputError> {
    let d = sample.values.len();
    for (k, value) in sample.values.iter().enumerate() {
        let got = record.get(2 + k).unwrap_or("");
        if got != value.to_string() {
            return Err(InputError::field(
                file.display().to_string(),
                line,
                format!("sample {} input {}", sample.index, k + 1),
                got,
                format!("the design gives {value}: this file was written for another ensemble, sample size or seed"),
            ));
        }
    }
    let at = |k: usize| record.get(2 + d + k).unwrap_or("");
    let num = |k: usize| -> Result<Option<f64>, InputError> {
        let t = at(k);
        if t.is_empty() {
            return Ok(None);
        }
        t.parse::<f64>().map(Some).map_err(|_| {
            InputError::field(
                file.display().to_string(),
                line,
                OUTPUT_COLUMNS[k],
                t,
                "not a number",
            )
        })
    };
    let text = |k: usize| Some(at(k).to_string()).filter(|t| !t.is_empty());
    Ok(SampleOutputs {
        v_c_mps: num(0)?,
        f_c_hz: num(1)?,
        v_n_mps: num(2)?,
        v_s_mps: num(3)?,
        v_c_above_range: at(4) == "true",
        v_n_above_range: at(5) == "true",
        v_c_below_range: at(6) == "true",
        v_n_below_range: at(7) == "true",
        class_at_v_n: text(8),
        conicity: [num(9)?, num(10)?, num(11)?],
        runs: at(12).parse().unwrap_or(0),
        ok: at(13) == "true",
        note: text(14),
    })
}

/// The rows already written for `samples` in `files` (those that exist), by sample index.
fn read_done(
    files: &[PathBuf],
    header: &[String],
    samples: &[Sample],
    fingerprint: &str,
) -> Result<BTreeMap<usize, SampleOutputs>, InputError> {
    let mut done = BTreeMap::new();
    for file in files.iter().filter(|f| f.exists()) {
        let stamp = fingerprint_file(file);
        if std::fs::read_to_string(&stamp).ok().as_deref() != Some(fingerprint) {
            return Err(InputError::file(
                file.display().to_string(),
                format!(
                    "was written for another ensemble (inputs, design, search, vehicle, profiles or version differ, or {} is missing): run without --resume, or in another folder",
                    stamp.display()
                ),
            ));
        }
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(file)
            .map_err(|e| InputError::file(file.display().to_string(), e.to_string()))?;
        let got: Vec<String> = reader
            .headers()
            .map_err(|e| InputError::file(file.display().to_string(), e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        if got != header {
            return Err(InputError::file(
                file.display().to_string(),
                format!(
                    "its header {} is not this ensemble's {}",
                    got.join(","),
                    header.join(",")
                ),
            ));
        }
        for record in reader.records() {
            // An interrupted write leaves a short last row: it is run again.
            let Ok(record) = record else { continue };
            if record.len() != header.len() {
                continue;
            }
            let line = record.position().map_or(0, |p| p.line() as usize);
            let index: usize = record[0].parse().map_err(|_| {
                InputError::field(
                    file.display().to_string(),
                    line,
                    "sample",
                    &record[0],
                    "not a sample index",
                )
            })?;
            let sample = samples.get(index).ok_or_else(|| {
                InputError::field(
                    file.display().to_string(),
                    line,
                    "sample",
                    index,
                    "beyond the design",
                )
            })?;
            done.insert(index, parse_row(&record, sample, file, line)?);
        }
    }
    Ok(done)
}

/// What a results file was written for: the ensemble as run (inputs, design, search,
/// profiles, radius), the base vehicle's text and the backend where it is not the CPU in
/// f64, with the crate's version, hashed; kept in
/// `<file>.ensemble` beside each results file and compared on resume.
pub fn fingerprint(ensemble: &Ensemble, base: &BaseVehicle, backend: Option<&str>) -> String {
    let mut digest = crate::digest::TextDigest::new();
    write!(
        digest,
        "{}\n{:?}\n{}",
        env!("CARGO_PKG_VERSION"),
        ensemble,
        base.text
    )
    .expect("a digest takes any text");
    if let Some(backend) = backend {
        write!(digest, "\nbackend {backend}").expect("a digest takes any text");
    }
    format!(
        "railstab {} ensemble {}\n",
        env!("CARGO_PKG_VERSION"),
        digest.hex()
    )
}

/// The fingerprint file of the results file `file`.
fn fingerprint_file(file: &Path) -> PathBuf {
    let mut name = file.as_os_str().to_owned();
    name.push(".ensemble");
    PathBuf::from(name)
}

/// The shard files `samples.shard-K-of-N.csv` in `dir`.
fn shard_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("samples.shard-") && n.ends_with(".csv"))
        })
        .collect();
    files.sort();
    files
}

/// Who runs the samples' v_n searches.
#[derive(Clone, Copy)]
pub enum Runner<'a> {
    /// Each sample on a backend of its own, as many samples at once as the run's threads
    /// (the CPU: no sample waits for another).
    PerSample(&'a BackendFactory<'a>),
    /// The samples in groups, each group's runs in lockstep batches on backends that hold
    /// many samples' simulations (the GPU: one batch per round instead of one per run).
    Lockstep(&'a MembersFactory<'a>),
}

/// Runs the samples of `samples` this run owns (the shard's, less those already written
/// when resuming) into `samples.csv` (shard in its name); every owned sample's outputs, by
/// index, and the file.
pub fn run(
    ensemble: &Ensemble,
    base: &BaseVehicle,
    samples: &[Sample],
    runner: Runner<'_>,
    options: &RunOptions,
) -> anyhow::Result<(BTreeMap<usize, SampleOutputs>, PathBuf)> {
    std::fs::create_dir_all(&options.output).map_err(|e| InputError::io(&options.output, e))?;
    let path = options.output.join(options.shard.file_name("samples.csv"));
    let header = header(ensemble);
    let stamp = fingerprint(ensemble, base, options.backend.as_deref());
    let owned: Vec<&Sample> = samples
        .iter()
        .filter(|s| options.shard.contains(s.index))
        .collect();
    let mut done = if options.resume {
        let mut files = vec![path.clone()];
        if options.shard == Shard::all() {
            files.extend(shard_files(&options.output));
        }
        read_done(&files, &header, samples, &stamp)?
    } else {
        BTreeMap::new()
    };
    done.retain(|i, _| options.shard.contains(*i));
    let pending: Vec<&Sample> = owned
        .iter()
        .copied()
        .filter(|s| !done.contains_key(&s.index))
        .collect();
    // The file is rewritten from the rows kept (into a temporary file renamed over it, so an
    // interruption never loses them), then each finished sample is appended.
    let mut text = csv_line(header.clone());
    for (i, out) in &done {
        text.push_str(&csv_line(row(&samples[*i], out)));
    }
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, &text).map_err(|e| InputError::io(&tmp, e))?;
    std::fs::rename(&tmp, &path).map_err(|e| InputError::io(&path, e))?;
    let stamp_file = fingerprint_file(&path);
    std::fs::write(&stamp_file, &stamp).map_err(|e| InputError::io(&stamp_file, e))?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&path)
        .map_err(|e| InputError::io(&path, e))?;
    let progress = Progress::new("sensitivity", owned.len(), done.len(), options.progress);
    let writer = Mutex::new((file, Vec::<(usize, SampleOutputs)>::new()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()?;
    let record = |sample: &Sample, out: SampleOutputs| -> Result<(), InputError> {
        let text = csv_line(row(sample, &out));
        let mut guard = writer.lock().expect("the writer is not poisoned");
        guard
            .0
            .write_all(text.as_bytes())
            .and_then(|_| guard.0.flush())
            .map_err(|e| InputError::io(&path, e))?;
        guard.1.push((sample.index, out));
        progress.inc();
        Ok(())
    };
    let result: Result<(), InputError> = pool.install(|| match runner {
        Runner::PerSample(backend) => pending.par_iter().try_for_each(|sample| {
            record(sample, evaluate(ensemble, base, &sample.values, backend))
        }),
        Runner::Lockstep(members) => {
            let values: Vec<&[Value]> = pending.iter().map(|s| s.values.as_slice()).collect();
            evaluate_in_lockstep(
                ensemble,
                base,
                &values,
                GROUP_SAMPLES,
                members,
                &mut |k, out| record(pending[k], out),
            )
        }
    });
    progress.finish();
    result?;
    let (_, new) = writer.into_inner().expect("the writer is not poisoned");
    done.extend(new);
    Ok((done, path))
}
