//! `railstab patch`: one wheel's elastic contact at one pose of the wheelset, by both region
//! rules of the virtual penetration and, with `--exact`, by the exact half-space solution on
//! the same strips; a summary table on stdout, the strips as CSV, the patch outlines as SVG.
//! With a list of shifts (`--y-rel -0.008:0.008:0.0005`) one summary row per shift and
//! method instead, and the measures plotted against y_rel.

use super::pair::{elastic_settings, PairArgs};
use crate::ensemble::parse_range;
use crate::error::InputError;
use crate::geometry::elastic::WheelPose;
use crate::geometry::patch::{patch_report, PatchMeasures, PatchReport, EXACT_LABEL};
use crate::geometry::{RollModel, WheelSide};
use crate::report::patch::{csv, sweep_csv};
use crate::report::{svg, Panel, Series, Style};
use clap::{Args, ValueEnum};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Which wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SideArg {
    Left,
    Right,
}

/// One wheel's contact patch at one pose.
#[derive(Debug, Args)]
pub struct PatchArgs {
    #[command(flatten)]
    pub pair: PairArgs,
    /// Lateral shift of the wheelset relative to the track, y_rel [m] (positive to the left):
    /// one value, or a list (`-0.008:0.008:0.0005`, `0,0.001`) for a sweep.
    #[arg(long, default_value = "0", allow_hyphen_values = true)]
    pub y_rel: String,
    /// Yaw angle of the wheelset [rad].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub yaw: f64,
    /// The wheel.
    #[arg(long, value_enum, default_value_t = SideArg::Left)]
    pub side: SideArg,
    /// Vertical wheel load [N] (default: HSFV1's static wheel load, 85 307 N).
    #[arg(long, allow_hyphen_values = true)]
    pub wheel_load: Option<f64>,
    /// Also solve the exact frictionless half-space contact on the same strips (a few
    /// seconds on the nominal pair at the default cell).
    #[arg(long)]
    pub exact: bool,
    /// Cell length of the exact solution in the rolling direction [m] (across: two strips,
    /// 0.2 mm).
    #[arg(long, default_value_t = 2e-4, allow_hyphen_values = true)]
    pub cell: f64,
    /// CSV: for one shift the strips (position, gap, per method half-length and load); for a
    /// sweep one row per shift and method.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// SVG: for one shift the patch outlines and the load across; for a sweep the measures
    /// against y_rel.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

pub fn run(args: &PatchArgs) -> anyhow::Result<()> {
    let shifts = parse_range(&args.y_rel)?;
    if let Some(&bad) = shifts.iter().find(|y| !(y.is_finite() && y.abs() <= 0.015)) {
        return Err(InputError::parameter("--y-rel", bad, "expected |y_rel| <= 0.015 m").into());
    }
    if !(args.yaw.is_finite() && args.yaw.abs() <= 0.05) {
        return Err(InputError::parameter("--yaw", args.yaw, "expected |yaw| <= 0.05 rad").into());
    }
    if !(args.cell.is_finite() && (2e-5..=2e-3).contains(&args.cell)) {
        return Err(InputError::parameter("--cell", args.cell, "expected 2e-5 ..= 2e-3 m").into());
    }
    let pair = args.pair.pair(RollModel::Rigid)?;
    let settings = elastic_settings(args.wheel_load, None)?;
    let side = match args.side {
        SideArg::Left => WheelSide::Left,
        SideArg::Right => WheelSide::Right,
    };
    let title = |y: f64| {
        format!(
            "{} on {}, {side:?} wheel, y_rel {:.3} mm, yaw {:.2} mrad, wheel load {:.0} N",
            pair.wheel_name,
            pair.rail_name,
            y * 1e3,
            args.yaw * 1e3,
            settings.wheel_load
        )
    };
    let mut reports = Vec::new();
    for &y in &shifts {
        let rigid = pair.solve(y, args.yaw, 0.0)?;
        let pose = WheelPose {
            pair: &pair,
            side,
            solution: &rigid,
            y_rel: y,
            yaw: args.yaw,
        };
        let report = patch_report(&pose, &settings, args.exact.then_some(args.cell))?;
        print!("{}", summary(&report, &title(y)));
        reports.push((y, report));
    }
    let (text, panels) = match reports.as_slice() {
        [(_, one)] => (csv(one), outline_panels(one)),
        many => (sweep_csv(many), sweep_panels(many)),
    };
    if let Some(path) = &args.output {
        crate::report::writer::write_text(path, &text)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        svg::write(path, &panels, 2).map_err(|e| InputError::io(path, e))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The summary table: one line per method, the rules' with their differences from the exact
/// solution when there is one.
pub fn summary(report: &PatchReport, title: &str) -> String {
    let mut out = format!(
        "{title}\nmethod             approach [um]  patches  area [mm2]  a [mm]  b [mm]  \
         load centre [mm]  normal force [N]\n"
    );
    let exact = report.exact_measures();
    for (label, view) in report.views() {
        let m = view.measures(&report.strips);
        let _ = write!(
            out,
            "{label:<18} {:>13.1}  {:>7}  {:>10.1}  {:>6.2}  {:>6.2}  {:>16.3}  {:>16.0}",
            m.approach * 1e6,
            view.patches,
            m.area * 1e6,
            m.semi_a * 1e3,
            m.semi_b * 1e3,
            m.centre * 1e3,
            m.normal_force
        );
        if let (Some(e), Some(off), false) = (
            exact,
            report.load_difference_to_exact(view),
            label == EXACT_LABEL,
        ) {
            let _ = write!(
                out,
                "   vs exact: approach {:+.1} %, area {:+.1} %, a {:+.1} %, b {:+.1} %, centre \
                 {:+.3} mm, load across (0.5 mm bins) off by {:.1} %",
                100.0 * (m.approach / e.approach - 1.0),
                100.0 * (m.area / e.area - 1.0),
                100.0 * (m.semi_a / e.semi_a - 1.0),
                100.0 * (m.semi_b / e.semi_b - 1.0),
                (m.centre - e.centre) * 1e3,
                100.0 * off
            );
        }
        out.push('\n');
    }
    out.push_str(
        "(positions along the wheel profile's surface from its first strip; a = largest \
         half-length, b = half the loaded extent)\n",
    );
    out
}

/// Two panels: the outlines (± half-length against the position across) and the load per
/// mm across, one series per method, over the loaded strips.
fn outline_panels(report: &PatchReport) -> Vec<Panel> {
    let loaded: Vec<usize> = (0..report.strips.len())
        .filter(|&k| report.views().any(|(_, v)| v.load[k] > 0.0))
        .collect();
    let (first, last) = match (loaded.first(), loaded.last()) {
        (Some(&a), Some(&b)) => (a.saturating_sub(2), (b + 2).min(report.strips.len() - 1)),
        _ => return Vec::new(),
    };
    let styles = [Style::Line, Style::Dashed, Style::Line];
    let mut outline = Panel::new("contact patch", "position across [mm]", "x [mm]");
    let mut loads = Panel::new(
        "load across the patch",
        "position across [mm]",
        "load [N/mm]",
    );
    for ((label, view), style) in report.views().zip(styles) {
        let s = |k: usize| report.strips[k].s * 1e3;
        // The outline: up along +half-length, back along −half-length (a break between
        // separate patches comes from the zero half-lengths).
        let mut points: Vec<(f64, f64)> = (first..=last)
            .map(|k| (s(k), view.half_length[k] * 1e3))
            .collect();
        points.extend(
            (first..=last)
                .rev()
                .map(|k| (s(k), -view.half_length[k] * 1e3)),
        );
        outline = outline.with(Series::new(label, points, style));
        let per_mm: Vec<(f64, f64)> = (first..=last)
            .map(|k| (s(k), view.load[k] / (report.strips[k].width * 1e3)))
            .collect();
        loads = loads.with(Series::new(label, per_mm, style));
    }
    vec![outline, loads]
}

/// A sweep's panels: approach, area, semi-axes and load centre (relative to the exact
/// solution's where there is one) against y_rel, one series per method.
fn sweep_panels(reports: &[(f64, PatchReport)]) -> Vec<Panel> {
    let methods: Vec<&'static str> = reports[0].1.views().map(|(label, _)| label).collect();
    let series = |k: usize, f: &dyn Fn(&PatchMeasures, Option<&PatchMeasures>) -> f64| {
        let points = reports
            .iter()
            .map(|(y, r)| {
                let view = r.views().nth(k).expect("the same methods at every shift").1;
                let exact = r.exact_measures();
                (y * 1e3, f(&view.measures(&r.strips), exact.as_ref()))
            })
            .collect();
        let style = if k == 1 { Style::Dashed } else { Style::Line };
        Series::new(methods[k], points, style)
    };
    let panel =
        |title: &str, unit: &str, f: &dyn Fn(&PatchMeasures, Option<&PatchMeasures>) -> f64| {
            (0..methods.len()).fold(Panel::new(title, "y_rel [mm]", unit), |p, k| {
                p.with(series(k, f))
            })
        };
    vec![
        panel("approach", "approach [µm]", &|m, _| m.approach * 1e6),
        panel("contact area", "area [mm²]", &|m, _| m.area * 1e6),
        panel("semi-axis a (largest half-length)", "a [mm]", &|m, _| {
            m.semi_a * 1e3
        }),
        panel("semi-axis b (half the loaded extent)", "b [mm]", &|m, _| {
            m.semi_b * 1e3
        }),
        panel(
            "load centre (minus the exact solution's, if any)",
            "load centre [mm]",
            &|m, e| (m.centre - e.map_or(0.0, |e| e.centre)) * 1e3,
        ),
    ]
}
