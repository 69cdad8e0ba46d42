//! The command line: clap definitions of every subcommand, each turned into a checked
//! configuration before any work starts; errors become a message and a non-zero exit code.

pub mod conicity;
pub mod creep;
pub mod diagram;
pub mod engine_args;
pub mod gpu_info;
pub mod linear;
pub mod map;
pub mod merge;
pub mod orbits;
pub mod pair;
pub mod patch;
pub mod ramp;
pub mod sensitivity;
pub mod series;
pub mod setup;
pub mod simulate;
pub mod tables;
pub mod threshold;
mod values;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// railstab: non-linear stability analysis of railway vehicles (wheel/rail hunting).
#[derive(Debug, Parser)]
#[command(name = "railstab", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The analyses and tools.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Build contact parameter tables of a wheel/rail pair (CSV, optional SVG).
    Tables(tables::TablesArgs),
    /// Equivalent conicity (EN 15302) of a wheel/rail pair.
    Conicity(conicity::ConicityArgs),
    /// Creep forces of one Hertzian contact patch (FASTSIM).
    Creep(creep::CreepArgs),
    /// One wheel's elastic contact patch at one pose (both region rules, optionally the exact
    /// half-space solution).
    Patch(patch::PatchArgs),
    /// Simulate one run (speed, track, initial disturbance) and classify it.
    Simulate(simulate::SimulateArgs),
    /// The stability map (main job): speed sweeps for all radii; map.csv, critical.csv, SVGs.
    Map(map::MapArgs),
    /// The bifurcation diagrams of one radius (max and p-t-p y_lw against speed).
    Bifurcation(map::BifurcationArgs),
    /// Linear stability: eigenvalues about the stationary solution, v_c.
    Linear(linear::LinearArgs),
    /// Threshold initial displacement between decay and hunting per speed (unstable branch).
    Threshold(threshold::ThresholdArgs),
    /// The ramping method: speed falling slowly within one run.
    Ramp(ramp::RampArgs),
    /// Continuation by series: decreasing speeds, each run from the previous final state.
    Continuation(ramp::ContinuationArgs),
    /// Periodic orbits by shooting, Floquet multipliers, continuation through the fold (v_n)
    /// and the unstable branch to the Hopf point.
    Orbits(orbits::OrbitsArgs),
    /// Critical speeds of an ensemble of vehicles (tolerances, unknown parameters): their
    /// band and Sobol sensitivity indices.
    Sensitivity(sensitivity::SensitivityArgs),
    /// The complete bifurcation diagram of one radius from bifurcation/threshold/linear outputs.
    Diagram(diagram::DiagramArgs),
    /// GPU adapters, their limits, and which one the GPU backend would use.
    GpuInfo(gpu_info::GpuInfoArgs),
    /// Join the CSV outputs of the shards of one batch (--shard K/N) into one file.
    Merge(merge::MergeArgs),
}

/// Runs the binary: keeps the GPU probe quiet on a headless machine (first, while this is
/// the only thread), parses arguments, dispatches, prints any error and sets the exit code
/// (1 for bad input or a failed analysis; clap itself uses 2 for usage errors).
pub fn main() -> ExitCode {
    crate::gpu::headless::quiet_gpu_probe_on_headless_machines();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(1)
        }
    }
}

/// Parses a count option (`--threads`, `--yaw-count`, `--series-case`): a whole number
/// >= 0, with a message that says so for `-1` or `2.5` (clap's own says "invalid digit").
pub fn parse_count(text: &str) -> Result<usize, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a whole number >= 0"))
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Tables(args) => tables::run(&args),
        Command::Conicity(args) => conicity::run(&args),
        Command::Creep(args) => creep::run(args),
        Command::Patch(args) => patch::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Map(args) => map::run_map(&args),
        Command::Bifurcation(args) => map::run_bifurcation(&args),
        Command::Linear(args) => linear::run(&args),
        Command::Threshold(args) => threshold::run(&args),
        Command::Ramp(args) => ramp::run_ramp(&args),
        Command::Continuation(args) => ramp::run_continuation(&args),
        Command::Orbits(args) => orbits::run(&args),
        Command::Diagram(args) => diagram::run(&args),
        Command::Sensitivity(args) => sensitivity::run_sensitivity(&args),
        Command::Merge(args) => merge::run(&args),
        Command::GpuInfo(args) => gpu_info::run(&args),
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    /// Options whose values are names, paths or choices, never numbers: the only options
    /// that may refuse a value starting with `-` (so that `--plot --json` stays an error).
    const TEXT_OPTIONS: &[&str] = &[
        "wheel",
        "rail",
        "vehicle",
        "output",
        "plot",
        "dir",
        "backend",
        "precision",
        "method",
        "roll",
        "turn",
        "inputs",
        "contact",
        "creep_patch",
        "wheel_contacts",
        "patch_region",
        "contact_law",
        "observe",
        "side",
        "ensemble",
        "table_cache",
    ];

    /// Every numeric option of every command takes a value written `-0.0045` or
    /// `-6.25e-4` (clap alone refuses both: `unexpected argument '-0'`), so that our own
    /// range checks, not the parser, answer a negative value. A new option must be added
    /// either way.
    #[test]
    fn every_numeric_option_accepts_a_leading_minus() {
        let mut cli = Cli::command();
        cli.build();
        let mut checked = 0;
        for command in cli.get_subcommands() {
            for arg in command.get_arguments() {
                let id = arg.get_id().as_str();
                let takes_value = arg.get_num_args().is_some_and(|n| n.takes_values());
                if !takes_value || TEXT_OPTIONS.contains(&id) {
                    continue;
                }
                assert!(
                    arg.is_allow_hyphen_values_set(),
                    "`railstab {} --{}` refuses negative values",
                    command.get_name(),
                    arg.get_long().unwrap_or(id)
                );
                checked += 1;
            }
        }
        assert!(checked > 40, "only {checked} numeric options found");
    }
}
