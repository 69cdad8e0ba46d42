//! Minimal SVG line plots: panels with axes, 1-2-5 ticks, labels with units, several series
//! (solid, dashed, dots or symbols), companion series drawn in another series' colour
//! (e.g. the end point of a branch), optional vertical marker lines, and a legend with a key
//! to the symbols. Non-finite points break a line instead of corrupting it.

use std::fmt::Write as _;
use std::path::Path;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    Dashed,
    Markers,
    /// Unjoined points drawn as a symbol.
    Symbols(Symbol),
    /// A bar from 0 to each point's y, [`BAR_WIDTH`] wide in x units, centred on its x.
    Bars,
}

/// Width of a [`Style::Bars`] bar in the x axis's units.
pub const BAR_WIDTH: f64 = 0.3;

/// A point symbol.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symbol {
    /// A filled square outlined in black.
    Square,
    /// A filled diamond.
    Diamond,
    /// A cross (×).
    Cross,
    /// An open circle.
    Ring,
}

/// One named data series.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Drawn in the colour of the panel's series with this index and left out of the
    /// legend (the panel's key explains its symbol).
    pub companion_of: Option<usize>,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
        Series {
            label: label.into(),
            points,
            style,
            companion_of: None,
        }
    }

    /// Points of series `of` drawn as `symbol` in its colour, without a legend entry.
    pub fn companion(of: usize, symbol: Symbol, points: Vec<(f64, f64)>) -> Series {
        Series::companion_in(of, Style::Symbols(symbol), points)
    }

    /// Points of series `of` drawn in `style` in its colour, without a legend entry (e.g.
    /// whiskers on bars: a line broken by non-finite points).
    pub fn companion_in(of: usize, style: Style, points: Vec<(f64, f64)>) -> Series {
        Series {
            companion_of: Some(of),
            ..Series::new(String::new(), points, style)
        }
    }
}

/// One plot panel.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Vertical marker lines `(x, label)`, e.g. critical speeds.
    pub markers: Vec<(f64, String)>,
    /// The legend's key to the symbols of companion series, drawn in grey below it.
    pub key: Vec<(Symbol, String)>,
}

impl Panel {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Panel::default()
        }
    }

    pub fn with(mut self, series: Series) -> Panel {
        self.series.push(series);
        self
    }

    /// Adds every series of `series` (none is fine).
    pub fn with_all(mut self, series: Vec<Series>) -> Panel {
        self.series.extend(series);
        self
    }
}

const PANEL_W: f64 = 640.0;
const PANEL_H: f64 = 400.0;
const MARGIN_L: f64 = 80.0;
const MARGIN_R: f64 = 150.0;
const MARGIN_T: f64 = 36.0;
const MARGIN_B: f64 = 56.0;
const COLOURS: [&str; 12] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf", "#000000", "#aec7e8",
];

/// Renders panels in a grid of `columns` columns into one SVG document.
pub fn render(panels: &[Panel], columns: usize) -> String {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let (w, h) = (PANEL_W * columns as f64, PANEL_H * rows as f64);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    for (i, panel) in panels.iter().enumerate() {
        let (col, row) = ((i % columns) as f64, (i / columns) as f64);
        render_panel(&mut out, panel, col * PANEL_W, row * PANEL_H);
    }
    out.push_str("</svg>\n");
    out
}

/// Writes `render(panels, columns)` to `path`.
pub fn write(path: &Path, panels: &[Panel], columns: usize) -> std::io::Result<()> {
    std::fs::write(path, render(panels, columns))
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Data range of all finite points and markers, padded; a flat range is widened.
fn ranges(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for &(px, py) in panel.series.iter().flat_map(|s| &s.points) {
        if px.is_finite() && py.is_finite() {
            x = (x.0.min(px), x.1.max(px));
            y = (y.0.min(py), y.1.max(py));
        }
    }
    for &(mx, _) in &panel.markers {
        if mx.is_finite() {
            x = (x.0.min(mx), x.1.max(mx));
        }
    }
    let fix = |r: (f64, f64)| {
        if !r.0.is_finite() {
            (0.0, 1.0)
        } else if r.1 - r.0 <= f64::EPSILON * r.0.abs().max(1e-300) {
            let d = if r.0 == 0.0 { 1.0 } else { 0.1 * r.0.abs() };
            (r.0 - d, r.1 + d)
        } else {
            r
        }
    };
    if panel.series.iter().any(|s| s.style == Style::Bars) {
        x = (x.0 - BAR_WIDTH, x.1 + BAR_WIDTH);
        y = (y.0.min(0.0), y.1.max(0.0));
    }
    let (x, y) = (fix(x), fix(y));
    let pad = 0.05 * (y.1 - y.0);
    (x, (y.0 - pad, y.1 + pad))
}

/// Tick positions with a 1-2-5 step giving about six ticks.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let span = (hi - lo).abs().max(lo.abs().max(hi.abs()) * 1e-12);
    if lo.abs().max(hi.abs()) >= 1e5 || span < 1e-3 {
        format!("{v:.2e}")
    } else {
        let decimals = (-(span / 6.0).log10().floor()).max(0.0) as usize;
        format!("{v:.decimals$}")
    }
}

fn render_panel(out: &mut String, panel: &Panel, ox: f64, oy: f64) {
    let (xr, yr) = ranges(panel);
    let (pw, ph) = (PANEL_W - MARGIN_L - MARGIN_R, PANEL_H - MARGIN_T - MARGIN_B);
    let (x0, y0) = (ox + MARGIN_L, oy + MARGIN_T);
    let sx = |v: f64| x0 + (v - xr.0) / (xr.1 - xr.0) * pw;
    let sy = |v: f64| y0 + ph - (v - yr.0) / (yr.1 - yr.0) * ph;
    let _ = writeln!(
        out,
        r##"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
    );
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="14">{}</text>"#,
        x0 + pw / 2.0,
        oy + 22.0,
        escape(&panel.title)
    );
    for t in ticks(xr.0, xr.1) {
        let x = sx(t);
        let _ = writeln!(
            out,
            r##"<line x1="{x}" y1="{y0}" x2="{x}" y2="{}" stroke="#ddd"/>"##,
            y0 + ph
        );
        let _ = writeln!(
            out,
            r#"<text x="{x}" y="{}" text-anchor="middle">{}</text>"#,
            y0 + ph + 16.0,
            tick_label(t, xr.0, xr.1)
        );
    }
    for t in ticks(yr.0, yr.1) {
        let y = sy(t);
        let _ = writeln!(
            out,
            r##"<line x1="{x0}" y1="{y}" x2="{}" y2="{y}" stroke="#ddd"/>"##,
            x0 + pw
        );
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
            x0 - 6.0,
            y + 4.0,
            tick_label(t, yr.0, yr.1)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        x0 + pw / 2.0,
        y0 + ph + 38.0,
        escape(&panel.x_label)
    );
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle" transform="rotate(-90 {} {})">{}</text>"#,
        ox + 18.0,
        y0 + ph / 2.0,
        ox + 18.0,
        y0 + ph / 2.0,
        escape(&panel.y_label)
    );
    let lx = x0 + pw + 10.0;
    let mut row = 0.0;
    for (k, series) in panel.series.iter().enumerate() {
        let colour = COLOURS[series.companion_of.unwrap_or(k) % COLOURS.len()];
        draw_series(out, series, colour, &sx, &sy);
        if series.companion_of.is_some() {
            continue;
        }
        let ly = y0 + 10.0 + 16.0 * row;
        row += 1.0;
        if let Style::Symbols(symbol) = series.style {
            draw_symbol(out, symbol, lx + 10.0, ly, colour);
        } else if series.style == Style::Bars {
            let _ = writeln!(
                out,
                r#"<rect x="{lx}" y="{}" width="20" height="8" fill="{colour}"/>"#,
                ly - 4.0
            );
        } else {
            let dash = if series.style == Style::Dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            let _ = writeln!(
                out,
                r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="2"{dash}/>"#,
                lx + 20.0,
            );
        }
        legend_text(out, lx + 25.0, ly, &series.label);
    }
    for (symbol, text) in &panel.key {
        let ly = y0 + 16.0 + 16.0 * row;
        row += 1.0;
        draw_symbol(out, *symbol, lx + 10.0, ly, "#777");
        legend_text(out, lx + 25.0, ly, text);
    }
    for (x, label) in &panel.markers {
        if x.is_finite() {
            let px = sx(*x);
            let _ = writeln!(
                out,
                r##"<line x1="{px}" y1="{y0}" x2="{px}" y2="{}" stroke="#555" stroke-dasharray="2,3"/><text x="{}" y="{}" font-size="11">{}</text>"##,
                y0 + ph,
                px + 3.0,
                y0 + 12.0,
                escape(label)
            );
        }
    }
}

fn legend_text(out: &mut String, x: f64, y: f64, text: &str) {
    let _ = writeln!(
        out,
        r#"<text x="{x}" y="{}">{}</text>"#,
        y + 4.0,
        escape(text)
    );
}

/// One `symbol` centred on `(x, y)` (pixels).
fn draw_symbol(out: &mut String, symbol: Symbol, x: f64, y: f64, colour: &str) {
    let r = 4.0;
    let _ = match symbol {
        Symbol::Square => writeln!(
            out,
            r##"<rect class="square" x="{:.2}" y="{:.2}" width="{}" height="{}" fill="{colour}" stroke="#000"/>"##,
            x - r,
            y - r,
            2.0 * r,
            2.0 * r
        ),
        Symbol::Diamond => writeln!(
            out,
            r#"<polygon class="diamond" points="{:.2},{:.2} {:.2},{:.2} {:.2},{:.2} {:.2},{:.2}" fill="{colour}"/>"#,
            x,
            y - 1.4 * r,
            x + r,
            y,
            x,
            y + 1.4 * r,
            x - r,
            y
        ),
        Symbol::Cross => writeln!(
            out,
            r#"<path class="cross" d="M{:.2},{:.2}L{:.2},{:.2}M{:.2},{:.2}L{:.2},{:.2}" stroke="{colour}" stroke-width="1.5"/>"#,
            x - r,
            y - r,
            x + r,
            y + r,
            x - r,
            y + r,
            x + r,
            y - r
        ),
        Symbol::Ring => writeln!(
            out,
            r#"<circle class="ring" cx="{x:.2}" cy="{y:.2}" r="{}" fill="none" stroke="{colour}"/>"#,
            r - 0.5
        ),
    };
}

fn draw_series(
    out: &mut String,
    series: &Series,
    colour: &str,
    sx: &impl Fn(f64) -> f64,
    sy: &impl Fn(f64) -> f64,
) {
    if let Style::Symbols(symbol) = series.style {
        for &(x, y) in &series.points {
            if x.is_finite() && y.is_finite() {
                draw_symbol(out, symbol, sx(x), sy(y), colour);
            }
        }
        return;
    }
    if series.style == Style::Bars {
        for &(x, y) in &series.points {
            if x.is_finite() && y.is_finite() {
                let (left, right) = (sx(x - 0.5 * BAR_WIDTH), sx(x + 0.5 * BAR_WIDTH));
                let (top, bottom) = (sy(y.max(0.0)), sy(y.min(0.0)));
                let _ = writeln!(
                    out,
                    r#"<rect class="bar" x="{left:.2}" y="{top:.2}" width="{:.2}" height="{:.2}" fill="{colour}" fill-opacity="0.8"/>"#,
                    right - left,
                    bottom - top
                );
            }
        }
        return;
    }
    if series.style == Style::Markers {
        for &(x, y) in &series.points {
            if x.is_finite() && y.is_finite() {
                let _ = writeln!(
                    out,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="2.5" fill="{colour}"/>"#,
                    sx(x),
                    sy(y)
                );
            }
        }
        return;
    }
    let dash = if series.style == Style::Dashed {
        r#" stroke-dasharray="6,4""#
    } else {
        ""
    };
    let mut segment: Vec<String> = Vec::new();
    let flush = |segment: &mut Vec<String>, out: &mut String| {
        if segment.len() > 1 {
            let _ = writeln!(
                out,
                r#"<polyline fill="none" stroke="{colour}" stroke-width="1.5"{dash} points="{}"/>"#,
                segment.join(" ")
            );
        }
        segment.clear();
    };
    for &(x, y) in &series.points {
        if x.is_finite() && y.is_finite() {
            segment.push(format!("{:.2},{:.2}", sx(x), sy(y)));
        } else {
            flush(&mut segment, out);
        }
    }
    flush(&mut segment, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_series_markers_and_breaks_on_nan() {
        let panel = Panel::new("t <1>", "x [m]", "y [m]")
            .with(Series::new(
                "a",
                vec![
                    (0.0, 1.0),
                    (1.0, 2.0),
                    (2.0, f64::NAN),
                    (3.0, 1.0),
                    (4.0, 0.5),
                ],
                Style::Line,
            ))
            .with(Series::new("b", vec![(0.0, 0.0)], Style::Markers));
        let svg = render(&[panel.clone(), panel], 2);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(
            svg.matches("<polyline").count(),
            4,
            "NaN splits each line in two"
        );
        assert!(svg.contains("t &lt;1&gt;"));
        assert!(!svg.contains("NaN"));
    }

    /// A companion takes its series' colour and no legend row; the key lists its symbol.
    #[test]
    fn companions_share_a_colour_and_the_key_explains_their_symbols() {
        let mut panel = Panel::new("t", "x", "y")
            .with(Series::new(
                "first",
                vec![(0.0, 0.0), (1.0, 1.0)],
                Style::Line,
            ))
            .with(Series::new(
                "second",
                vec![(0.0, 1.0), (1.0, 0.0)],
                Style::Line,
            ))
            .with(Series::companion(1, Symbol::Cross, vec![(2.0, 3.0)]))
            .with(Series::companion(0, Symbol::Square, vec![(1.0, 1.0)]))
            .with(Series::companion(1, Symbol::Diamond, vec![(0.5, 0.5)]));
        panel.key.push((Symbol::Cross, "unbounded".into()));
        let svg = render(&[panel], 1);
        let (first, second) = (COLOURS[0], COLOURS[1]);
        let cross = svg
            .lines()
            .find(|l| l.contains(r#"class="cross""#))
            .unwrap();
        assert!(cross.contains(second), "{cross}");
        let square = svg
            .lines()
            .find(|l| l.contains(r#"class="square""#))
            .unwrap();
        assert!(square.contains(first), "{square}");
        assert_eq!(svg.matches(r#"class="diamond""#).count(), 1);
        // Two legend rows (lines) and one key row (a grey cross), nothing for companions.
        assert_eq!(svg.matches(r#"stroke-width="2""#).count(), 2);
        assert_eq!(svg.matches(r##"class="cross" d=""##).count(), 2);
        assert!(svg.contains(">unbounded</text>") && svg.contains("#777"));
    }

    #[test]
    fn ticks_are_round() {
        assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let t = ticks(-0.015, 0.015);
        assert!(t.contains(&0.0) && t.len() >= 5);
    }
}
