//! `railstab creep`: the creep forces of one Hertzian contact patch, by the reference
//! FASTSIM or the GPU kernel, for checking a contact by hand (`--json` for scripts).

use crate::contact::{creep_forces, fastsim, Contact, Creepage, FastsimConfig};
use crate::InputError;
use clap::{Args, ValueEnum};

/// Which FASTSIM to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CreepMethod {
    /// Fine-grid reference FASTSIM (f64).
    Reference,
    /// The fixed-grid kernel the GPU runs (here in f64).
    Simplified,
}

/// Arguments of `railstab creep`. Signs: creepages of the wheel relative to the rail, forces
/// of the rail on the wheel (see `railstab::contact`).
#[derive(Debug, Args)]
pub struct CreepArgs {
    /// Semi-axis of the contact ellipse in the rolling direction [m].
    #[arg(long, allow_hyphen_values = true)]
    pub a: f64,
    /// Lateral semi-axis [m].
    #[arg(long, allow_hyphen_values = true)]
    pub b: f64,
    /// Normal force [N].
    #[arg(long, allow_hyphen_values = true)]
    pub normal_force: f64,
    /// Longitudinal creepage [-].
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.0)]
    pub xi: f64,
    /// Lateral creepage [-].
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.0)]
    pub eta: f64,
    /// Spin creepage [1/m].
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.0)]
    pub spin: f64,
    /// Coulomb friction coefficient [-].
    #[arg(long, allow_hyphen_values = true)]
    pub mu: f64,
    /// Shear modulus [Pa]; default 8.0e10 = steel (E = 206 GPa, nu = 0.28 gives 80.5 GPa).
    #[arg(long, allow_hyphen_values = true, default_value_t = 8.0e10)]
    pub shear_modulus: f64,
    /// Poisson's ratio [-]; default 0.28 (wheel and rail steel).
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.28)]
    pub poisson: f64,
    #[arg(long, value_enum, default_value_t = CreepMethod::Reference)]
    pub method: CreepMethod,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The result printed by `railstab creep`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CreepReport {
    pub fx_n: f64,
    pub fy_n: f64,
    pub mz_nm: f64,
    pub fx_norm: f64,
    pub fy_norm: f64,
    /// Reference method only.
    pub adhesion_fraction: Option<f64>,
    pub method: &'static str,
}

/// Checks the arguments (errors name the flag) and computes the forces.
pub fn evaluate(args: &CreepArgs) -> Result<CreepReport, InputError> {
    let positive = [
        ("--a", args.a),
        ("--b", args.b),
        ("--normal-force", args.normal_force),
        ("--mu", args.mu),
        ("--shear-modulus", args.shear_modulus),
    ];
    for (flag, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return Err(InputError::parameter(
                flag,
                value,
                "must be a positive finite number",
            ));
        }
    }
    if !(0.0..=0.5).contains(&args.poisson) {
        return Err(InputError::parameter(
            "--poisson",
            args.poisson,
            "must lie in [0, 0.5]",
        ));
    }
    for (flag, value) in [
        ("--xi", args.xi),
        ("--eta", args.eta),
        ("--spin", args.spin),
    ] {
        if !value.is_finite() {
            return Err(InputError::parameter(
                flag,
                value,
                "must be a finite number",
            ));
        }
    }
    let contact = Contact {
        a: args.a,
        b: args.b,
        normal_force: args.normal_force,
        shear_modulus: args.shear_modulus,
        poisson: args.poisson,
        mu: args.mu,
    };
    let creepage = Creepage {
        xi: args.xi,
        eta: args.eta,
        phi: args.spin,
    };
    let (forces, adhesion_fraction, method) = match args.method {
        CreepMethod::Reference => {
            let result = fastsim(&contact, creepage, &FastsimConfig::default())?;
            (result.forces, Some(result.adhesion_fraction), "reference")
        }
        CreepMethod::Simplified => {
            let patch = contact.patch::<f64>(contact.coefficients()?);
            (creep_forces(&patch, creepage), None, "simplified")
        }
    };
    let mu_n = args.mu * args.normal_force;
    Ok(CreepReport {
        fx_n: forces.fx,
        fy_n: forces.fy,
        mz_nm: forces.mz,
        fx_norm: forces.fx / mu_n,
        fy_norm: forces.fy / mu_n,
        adhesion_fraction,
        method,
    })
}

/// Runs `railstab creep`.
pub fn run(args: CreepArgs) -> anyhow::Result<()> {
    let report = evaluate(&args)?;
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(());
    }
    println!(
        "method: {} FASTSIM (forces of the rail on the wheel)",
        report.method
    );
    println!(
        "Fx = {:>12.3} N     Fx/(mu N) = {:>8.5}",
        report.fx_n, report.fx_norm
    );
    println!(
        "Fy = {:>12.3} N     Fy/(mu N) = {:>8.5}",
        report.fy_n, report.fy_norm
    );
    println!("Mz = {:>12.5} N m", report.mz_nm);
    if let Some(fraction) = report.adhesion_fraction {
        println!("adhesion area fraction = {fraction:.4}");
    }
    Ok(())
}
