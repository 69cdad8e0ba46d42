//! `railstab tables`: builds the contact parameter tables of a wheel/rail pair and writes
//! them as CSV (one row per yaw and lateral shift) and, optionally, an SVG overview.

use super::pair::{elastic_settings, PairArgs};
use crate::contact::ContactModel;
use crate::contact::PatchRegion;
use crate::error::InputError;
use crate::geometry::{ContactTables, ElasticWheel, RollModel, TableGrid};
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
    /// Normal contact: `elastic` (Kik–Piotrowski, every loaded patch; the CSV gains the
    /// elastic and patch columns and the plot shows both) or `rigid` (one point per wheel).
    #[arg(long, value_enum, default_value_t = ContactModel::Elastic)]
    pub contact: ContactModel,
    /// Vertical wheel load the elastic tables are built for [N] (default: HSFV1's static
    /// wheel load, 85 307 N).
    #[arg(long, allow_hyphen_values = true)]
    pub wheel_load: Option<f64>,
    /// How an elastic patch's region is cut from the interpenetration: `hertz-consistent`
    /// (virtual penetrations from Hertz at the patch's curvature ratio, so a Hertzian gap
    /// gives the Hertz ellipse) or `kik-piotrowski` (their ε = 0.55); default: HSFV1's
    /// (hertz-consistent).
    #[arg(long, value_enum)]
    pub patch_region: Option<PatchRegion>,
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
    let tables = match args.contact {
        ContactModel::Rigid => ContactTables::build(&pair, &grid)?,
        ContactModel::Elastic => ContactTables::build_elastic(
            &pair,
            &grid,
            &elastic_settings(args.wheel_load, args.patch_region)?,
        )?,
    };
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
    let series = |label: &str, f: &dyn Fn(&crate::geometry::TableEntry) -> f64| {
        Series::new(
            label,
            rows.iter().map(|(y, e)| (*y, f(e))).collect(),
            Style::Line,
        )
    };
    // An elastic series when the tables carry the elastic contact, none otherwise.
    let elastic = |f: &dyn Fn(&[ElasticWheel; 2]) -> f64, label: &str| -> Vec<Series> {
        if !tables.is_elastic() {
            return Vec::new();
        }
        let points = rows
            .iter()
            .filter_map(|(y, e)| e.elastic.as_ref().map(|w| (*y, f(w))))
            .collect();
        vec![Series::new(label, points, Style::Line)]
    };
    let title = format!("{} on {}", tables.wheel_name, tables.rail_name);
    vec![
        Panel::new(
            format!("Rolling-radius difference, {title}"),
            "y_rel [mm]",
            "Δr [mm]",
        )
        .with(series("Δr rigid", &|e| e.contact.delta_r() * 1e3))
        .with_all(elastic(
            &|w| w[0].contact.rolling_radius * 1e3 - w[1].contact.rolling_radius * 1e3,
            "Δr elastic",
        )),
        Panel::new("Contact angles", "y_rel [mm]", "contact angle [rad]")
            .with(series("left rigid", &|e| e.contact.left.contact_angle))
            .with(series("right rigid", &|e| e.contact.right.contact_angle))
            .with_all(elastic(&|w| w[0].contact.contact_angle, "left elastic"))
            .with_all(elastic(&|w| w[1].contact.contact_angle, "right elastic")),
        Panel::new(
            "Contact position on the wheel",
            "y_rel [mm]",
            "y on wheel profile [mm]",
        )
        .with(series("left rigid", &|e| e.contact.left.y_wheel * 1e3))
        .with(series("right rigid", &|e| e.contact.right.y_wheel * 1e3))
        .with_all(elastic(
            &|w| w[0].contact.y_wheel * 1e3,
            "left elastic (load centre)",
        ))
        .with_all(elastic(
            &|w| w[1].contact.y_wheel * 1e3,
            "right elastic (load centre)",
        )),
        Panel::new(
            "Contact position on the rail",
            "y_rel [mm]",
            "y on rail profile [mm]",
        )
        .with(series("left rigid", &|e| e.contact.left.y_rail * 1e3))
        .with(series("right rigid", &|e| e.contact.right.y_rail * 1e3))
        .with_all(elastic(
            &|w| w[0].contact.y_rail * 1e3,
            "left elastic (load centre)",
        ))
        .with_all(elastic(
            &|w| w[1].contact.y_rail * 1e3,
            "right elastic (load centre)",
        )),
    ]
}
