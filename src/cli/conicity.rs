//! `railstab conicity`: equivalent conicity (EN 15302) of a wheel/rail pair, at one
//! amplitude or as a table over amplitudes.

use super::pair::{elastic_settings, PairArgs};
use crate::contact::ContactModel;
use crate::contact::PatchRegion;
use crate::error::InputError;
use crate::geometry::{conicity_table, delta_r_function, ContactTables, RollModel, TableGrid};
use clap::{Args, ValueEnum};

/// Wheelset roll convention for the Δr function.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum RollArg {
    /// Roll neglected, each wheel touches independently (EN 15302 Annex E convention).
    Neglected,
    /// Rigid rolling wheelset (the dynamics model's geometry).
    Rigid,
}

/// Print the equivalent conicity tan γe (EN 15302, integration of the kinematic equation).
#[derive(Debug, Args)]
pub struct ConicityArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Amplitude of the wheelset's kinematic oscillation [m]; omitted: a table 1-7 mm.
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude: Option<f64>,
    /// Roll convention of the Δr function.
    #[arg(long, value_enum, default_value = "neglected")]
    pub roll: RollArg,
    /// Normal contact of the Δr function: `rigid` (EN 15302's definition, default) or
    /// `elastic` (Kik–Piotrowski under `--wheel-load`).
    #[arg(long, value_enum, default_value_t = ContactModel::Rigid)]
    pub contact: ContactModel,
    /// Vertical wheel load of the elastic contact [N] (default: HSFV1's static wheel load).
    #[arg(long, allow_hyphen_values = true)]
    pub wheel_load: Option<f64>,
    /// How an elastic patch's region is cut from the interpenetration: `hertz-consistent`
    /// (virtual penetrations from Hertz at the patch's curvature ratio, so a Hertzian gap
    /// gives the Hertz ellipse) or `kik-piotrowski` (their ε = 0.55); default: HSFV1's
    /// (hertz-consistent).
    #[arg(long, value_enum)]
    pub patch_region: Option<PatchRegion>,
}

pub fn run(args: &ConicityArgs) -> anyhow::Result<()> {
    if let Some(a) = args.amplitude {
        if !(a > 0.0 && a <= 0.012) {
            return Err(InputError::parameter(
                "--amplitude",
                a,
                "expected 0 < amplitude <= 0.012 m",
            )
            .into());
        }
    }
    let roll = match args.roll {
        RollArg::Neglected => RollModel::Neglected,
        RollArg::Rigid => RollModel::Rigid,
    };
    let pair = args.pair.pair(roll)?;
    let (y, dr) = match args.contact {
        ContactModel::Rigid => delta_r_function(&pair, 0.015, 5e-5)?,
        ContactModel::Elastic => {
            let grid = TableGrid::symmetric(0.015, 5e-5, 0.0, 1);
            ContactTables::build_elastic(
                &pair,
                &grid,
                &elastic_settings(args.wheel_load, args.patch_region)?,
            )?
            .elastic_delta_r_curve()
            .ok_or_else(|| anyhow::anyhow!("the elastic tables carry no elastic Δr"))?
        }
    };
    let amplitudes: Vec<f64> = match args.amplitude {
        Some(a) => vec![a],
        None => (2..=14).map(|k| k as f64 * 0.5e-3).collect(),
    };
    println!(
        "# {} on {}, roll {:?}, {} contact",
        pair.wheel_name, pair.rail_name, args.roll, args.contact
    );
    println!("amplitude_m,tan_gamma_e");
    for row in conicity_table(&y, &dr, &amplitudes) {
        let a = row.amplitude_m;
        match (row.tan_gamma_e, row.error) {
            (Some(c), _) => println!("{a:.4},{c:.4}"),
            (None, e) => println!("{a:.4},  # {}", e.unwrap_or_default()),
        }
    }
    Ok(())
}
