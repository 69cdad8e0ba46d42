//! `railstab tables`: builds the contact parameter tables of a wheel/rail pair and writes
//! them as CSV (one row per yaw and lateral shift) and, optionally, an SVG overview.

use super::pair::PairArgs;
use crate::error::InputError;
use crate::geometry::{ContactTables, RollModel, TableGrid};
use crate::report::{svg, Panel, Series, Style};
use clap::Args;
use std::path::PathBuf;

/// Build contact parameter tables (rolling radii, contact angles, positions, curvatures, roll).
#[derive(Debug, Args)]
pub struct TablesArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Half-range of the lateral shift y_rel [m].
    #[arg(long, default_value_t = 0.015, allow_hyphen_values = true)]
    pub y_max: f64,
    /// Step of the lateral shift [m].
    #[arg(long, default_value_t = 1e-4, allow_hyphen_values = true)]
    pub y_step: f64,
    /// Half-range of the yaw angle [rad].
    #[arg(long, default_value_t = 0.020, allow_hyphen_values = true)]
    pub yaw_max: f64,
    /// Number of yaw angles.
    #[arg(long, default_value_t = 9, allow_hyphen_values = true,
        value_parser = super::parse_count
    )]
    pub yaw_count: usize,
    /// Output CSV file.
    #[arg(short, long, default_value = "tables.csv")]
    pub output: PathBuf,
    /// Also write an SVG of Δr, contact angles and contact positions against y_rel.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

pub fn run(args: &TablesArgs) -> anyhow::Result<()> {
    for (flag, value) in [("--y-max", args.y_max), ("--yaw-max", args.yaw_max)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(InputError::parameter(flag, value, "must be finite and >= 0").into());
        }
    }
    let grid = TableGrid::symmetric(args.y_max, args.y_step, args.yaw_max, args.yaw_count);
    grid.validate()?;
    if args.yaw_count == 0 {
        return Err(InputError::parameter("--yaw-count", 0, "need at least one yaw angle").into());
    }
    let pair = args.pair.pair(RollModel::Rigid)?;
    let tables = ContactTables::build(&pair, &grid)?;
    let file = std::fs::File::create(&args.output).map_err(|e| InputError::io(&args.output, e))?;
    crate::report::tables::write_csv(&tables, std::io::BufWriter::new(file))?;
    eprintln!(
        "wrote {} rows ({} yaw angles x {} shifts) to {}",
        tables.entries.len(),
        grid.yaws.len(),
        grid.y_count,
        args.output.display()
    );
    if let Some(path) = &args.plot {
        svg::write(path, &overview(&tables), 2).map_err(|e| InputError::io(path, e))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The four panels of the zero-yaw row: Δr, contact angles, contact positions, roll.
fn overview(tables: &ContactTables) -> Vec<Panel> {
    let k = tables.zero_yaw_row();
    let rows: Vec<_> = (0..tables.grid.y_count)
        .map(|i| (tables.grid.y(i) * 1e3, tables.at(k, i)))
        .collect();
    let series = |label: &str, f: &dyn Fn(&crate::geometry::tables::TableEntry) -> f64| {
        Series::new(
            label,
            rows.iter().map(|(y, e)| (*y, f(e))).collect(),
            Style::Line,
        )
    };
    let title = format!("{} on {}", tables.wheel_name, tables.rail_name);
    vec![
        Panel::new(
            format!("Rolling-radius difference, {title}"),
            "y_rel [mm]",
            "Δr [mm]",
        )
        .with(series("Δr = r_left − r_right", &|e| {
            e.contact.delta_r() * 1e3
        })),
        Panel::new("Contact angles", "y_rel [mm]", "contact angle [rad]")
            .with(series("left", &|e| e.contact.left.contact_angle))
            .with(series("right", &|e| e.contact.right.contact_angle)),
        Panel::new(
            "Contact position on the wheel",
            "y_rel [mm]",
            "y on wheel profile [mm]",
        )
        .with(series("left", &|e| e.contact.left.y_wheel * 1e3))
        .with(series("right", &|e| e.contact.right.y_wheel * 1e3)),
        Panel::new(
            "Contact position on the rail",
            "y_rel [mm]",
            "y on rail profile [mm]",
        )
        .with(series("left", &|e| e.contact.left.y_rail * 1e3))
        .with(series("right", &|e| e.contact.right.y_rail * 1e3)),
    ]
}
