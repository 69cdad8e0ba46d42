//! `railstab sensitivity`: an ensemble of vehicles (see [`crate::sensitivity`]) — the
//! critical speeds and conicities of every sample in `samples.csv` (written as it goes,
//! resumable, shardable), their bands and Sobol indices in `summary.json`, the band and
//! the ranking printed, and three SVGs: v_n and v_c against equivalent conicity, the
//! indices, the distribution functions of v_n and v_c.

use super::engine_args::BackendChoice;
use crate::ensemble::{Backend, CpuBackend, MemberBackend, Shard};
use crate::error::InputError;
use crate::gpu::{GpuBackend, GpuContext, GpuOptions};
use crate::report::writer::{json_text, write_text};
use crate::report::{svg, Panel, Series, Style};
use crate::sensitivity::evaluate::{BaseVehicle, SampleOutputs};
use crate::sensitivity::run::{run, samples, RunOptions, Runner};
use crate::sensitivity::spec::{Ensemble, Method};
use crate::sensitivity::summary::{
    summarise, table, InputIndices, OutOfRange, ReadOutput, Summary,
};
use crate::simulate::Simulation;
use clap::Args;
use std::path::PathBuf;

/// Critical speeds of an ensemble of vehicles: band and global sensitivity indices.
#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// Ensemble file (TOML: inputs, distributions, sampling, search); default: the built-in
    /// HSFV1 straight-track tolerances (profiles/ensembles/hsfv1-straight.toml).
    #[arg(long, value_name = "FILE")]
    pub ensemble: Option<PathBuf>,
    /// Vehicle every sample starts from (built-in name or file); default: the ensemble's.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Base samples N (a Saltelli design runs N (d + 2)); default: the ensemble's.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = super::parse_count)]
    pub samples: Option<usize>,
    /// Seed of the design; default: the ensemble's.
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = super::parse_count)]
    pub seed: Option<usize>,
    /// Sampling method; default: the ensemble's.
    #[arg(long, value_enum)]
    pub method: Option<Method>,
    /// Who runs each sample's simulations: cpu (one sample per thread), or gpu (the samples
    /// in groups, set up on the CPU threads, each round of their v_n searches one batch of
    /// every sample's next run, each sample with its own tables and vehicle on the device).
    #[arg(long, value_enum, default_value_t = BackendChoice::Cpu)]
    pub backend: BackendChoice,
    /// CPU worker threads, one sample each, or the samples' set-up with `--backend gpu`
    /// (0 = one per core).
    #[arg(
        long,
        default_value_t = 0,
        value_name = "N",
        allow_hyphen_values = true,
        value_parser = super::parse_count
    )]
    pub threads: usize,
    /// Keep the rows already in samples.csv (and in the shards' files in the output folder)
    /// and run only the missing samples.
    #[arg(long)]
    pub resume: bool,
    /// Run only shard K of N of the samples (every N-th), into samples.shard-K-of-N.csv; an
    /// unsharded run with --resume then joins the shards and writes the summary.
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    pub shard: Option<Shard>,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "output", value_name = "DIR", default_value = ".")]
    pub output: PathBuf,
    /// Folder of the cached contact tables, one file per distinct geometry, reused by later
    /// runs (default: DIR/tables).
    #[arg(long, value_name = "DIR")]
    pub table_cache: Option<PathBuf>,
    /// Build every sample's tables afresh, without a cache.
    #[arg(long)]
    pub no_table_cache: bool,
}

/// The ensemble of `args`: its file or the built-in one, with the command line's overrides.
pub fn ensemble_of(args: &SensitivityArgs) -> Result<Ensemble, InputError> {
    let mut e = match &args.ensemble {
        Some(path) => Ensemble::from_file(path)?,
        None => Ensemble::built_in(),
    };
    if let Some(v) = &args.vehicle {
        e.vehicle = Some(v.clone());
    }
    if let Some(n) = args.samples {
        if !(2..=1 << 20).contains(&n) {
            return Err(InputError::parameter(
                "--samples",
                n,
                "must be in 2..=1048576",
            ));
        }
        e.sampling.samples = n;
    }
    if let Some(seed) = args.seed {
        e.sampling.seed = seed as u64;
    }
    if let Some(m) = args.method {
        e.sampling.method = m;
    }
    Ok(e)
}

pub fn run_sensitivity(args: &SensitivityArgs) -> anyhow::Result<()> {
    let ensemble = ensemble_of(args)?;
    let vehicle = ensemble.vehicle.clone().unwrap_or_else(|| "hsfv1".into());
    let (text, file) = crate::vehicle::Vehicle::source(&vehicle)?;
    let table_cache = (!args.no_table_cache).then(|| {
        args.table_cache
            .clone()
            .unwrap_or_else(|| args.output.join("tables"))
    });
    let base = BaseVehicle {
        text,
        file,
        table_cache,
    };
    crate::sensitivity::evaluate::check(&ensemble, &base)?;
    let (design, saltelli) = samples(&ensemble)?;
    let shard = args.shard.unwrap_or_else(Shard::all);
    eprintln!(
        "sensitivity: {} — {} inputs, {} samples ({}{}), vehicle {vehicle}",
        ensemble.name,
        ensemble.inputs.len(),
        design.len(),
        format!("{:?}", ensemble.sampling.method).to_lowercase(),
        saltelli.map_or(String::new(), |(n, d)| format!(
            ", N = {n} x (d + 2 = {})",
            d + 2
        )),
    );
    let choice = args.backend;
    if choice == BackendChoice::Auto {
        return Err(InputError::parameter(
            "--backend",
            "auto",
            "sensitivity runs on `cpu` or `gpu`",
        )
        .into());
    }
    let options = RunOptions {
        threads: args.threads,
        backend: (choice == BackendChoice::Gpu).then(|| "gpu f32".to_string()),
        resume: args.resume,
        shard,
        output: args.output.clone(),
        progress: true,
    };
    let (members, one_thread);
    let runner = if choice == BackendChoice::Gpu {
        let gpu = GpuOptions::default();
        let context =
            GpuContext::new(&gpu.adapter).map_err(|e| anyhow::anyhow!("{e}; use --backend cpu"))?;
        eprintln!(
            "sensitivity: samples in lockstep batches on {}",
            context.name()
        );
        members = move |sims: &[Simulation]| -> anyhow::Result<(usize, Box<dyn MemberBackend>)> {
            let taken = GpuBackend::members_that_fit(&context, sims);
            let members = sims[..taken].to_vec();
            let backend = GpuBackend::with_members(context.clone(), members, gpu.clone())?;
            Ok((taken, Box::new(backend)))
        };
        Runner::Lockstep(&members)
    } else {
        one_thread = |sim: Simulation| -> anyhow::Result<Box<dyn Backend>> {
            Ok(Box::new(CpuBackend::new(sim, 1)))
        };
        Runner::PerSample(&one_thread)
    };
    let (outputs, path) = run(&ensemble, &base, &design, runner, &options)?;
    eprintln!("wrote {}", path.display());
    if shard != Shard::all() {
        eprintln!("sharded run: join the shards with the same command, unsharded, with --resume");
        return Ok(());
    }
    let summary = summarise(&ensemble, &vehicle, &outputs, design.len(), saltelli);
    let json = args.output.join("summary.json");
    write_text(&json, &json_text(&summary))?;
    eprintln!("wrote {}", json.display());
    for (name, panels, columns) in plots(&summary, &outputs) {
        let path = args.output.join(name);
        svg::write(&path, &panels, columns).map_err(|e| InputError::io(&path, e))?;
        eprintln!("wrote {}", path.display());
    }
    print!("{}", table(&summary));
    Ok(())
}

/// The SVGs: file name, panels, columns.
fn plots(
    summary: &Summary,
    outputs: &std::collections::BTreeMap<usize, SampleOutputs>,
) -> Vec<(&'static str, Vec<Panel>, usize)> {
    let against = |read: ReadOutput| {
        outputs
            .values()
            .filter_map(|o| Some((o.conicity[2]?, read(o)?)))
            .collect::<Vec<_>>()
    };
    let conicity = Panel::new(
        "Critical speeds against equivalent conicity",
        "tan γe at 3 mm (EN 15302)",
        "speed [m/s]",
    )
    .with(Series::new("v_n", against(|o| o.v_n_mps), Style::Markers))
    .with(Series::new(
        "v_c",
        against(|o| o.v_c_mps),
        Style::Symbols(crate::report::Symbol::Diamond),
    ));
    // Over every sample: those above the search never reach the line's end (the curve stops
    // short of 1 by their share), those without the output are left out of the count.
    let cdf = |read: ReadOutput, above: OutOfRange| {
        let mut x: Vec<f64> = outputs
            .values()
            .filter(|o| !above(o))
            .filter_map(read)
            .collect();
        x.sort_by(f64::total_cmp);
        let n = (x.len() + outputs.values().filter(|o| above(o)).count()) as f64;
        let mut points = Vec::new();
        for (i, v) in x.iter().enumerate() {
            points.push((*v, i as f64 / n));
            points.push((*v, (i + 1) as f64 / n));
        }
        points
    };
    let distribution = Panel::new(
        "Distribution of the critical speeds over the ensemble",
        "speed [m/s]",
        "fraction of samples below (those above the search: the gap to 1)",
    )
    .with(Series::new(
        "v_n",
        cdf(|o| o.v_n_mps, |o| o.v_n_above_range),
        Style::Line,
    ))
    .with(Series::new(
        "v_c",
        cdf(|o| o.v_c_mps, |o| o.v_c_above_range),
        Style::Dashed,
    ));
    let mut plots = vec![
        ("sensitivity_conicity.svg", vec![conicity], 1),
        ("sensitivity_cdf.svg", vec![distribution], 1),
    ];
    let index_panels: Vec<Panel> = ["v_n_mps", "v_c_mps"]
        .iter()
        .filter_map(|output| {
            let per_input = summary.indices.get(*output)?;
            // Bars side by side per input (S left, S_T right), whiskers for the intervals.
            let at = |k: usize, offset: f64| k as f64 + 1.0 + offset;
            let bars = |offset: f64, value: fn(&InputIndices) -> Option<f64>| -> Vec<(f64, f64)> {
                per_input
                    .iter()
                    .enumerate()
                    .filter_map(|(k, i)| Some((at(k, offset), value(i)?)))
                    .collect()
            };
            let whiskers =
                |offset: f64, ci: fn(&InputIndices) -> Option<(f64, f64)>| -> Vec<(f64, f64)> {
                    per_input
                        .iter()
                        .enumerate()
                        .filter_map(|(k, i)| ci(i).map(|(lo, hi)| (k, lo, hi)))
                        .flat_map(|(k, lo, hi)| {
                            [
                                (at(k, offset), lo),
                                (at(k, offset), hi),
                                (f64::NAN, f64::NAN),
                            ]
                        })
                        .collect()
                };
            let series = vec![
                Series::new(
                    "S (first order)",
                    bars(-0.17, |i| i.first_order),
                    Style::Bars,
                ),
                Series::new("S_T (total)", bars(0.17, |i| i.total), Style::Bars),
                Series::companion_in(0, Style::Line, whiskers(-0.17, |i| i.first_order_ci)),
                Series::companion_in(1, Style::Line, whiskers(0.17, |i| i.total_ci)),
            ];
            let names: Vec<String> = per_input
                .iter()
                .enumerate()
                .map(|(k, i)| format!("{} {}", k + 1, i.input))
                .collect();
            Some(
                Panel::new(
                    format!("Sobol indices of {output}"),
                    format!("input: {}", names.join(", ")),
                    format!("index ({:.0} % intervals)", 100.0 * summary.confidence),
                )
                .with_all(series),
            )
        })
        .collect();
    if !index_panels.is_empty() {
        plots.push(("sensitivity_indices.svg", index_panels, 1));
    }
    plots
}
