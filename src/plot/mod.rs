//! A small dependency-free SVG line-plot writer: a figure of stacked panels, each with a
//! title, a legend row above its plot area (never over a curve), axis labels, linear or
//! logarithmic y axes with automatic or fixed ranges, and several named series, decimated to
//! at most [`Figure::max_points`] points each (the extremes of every bucket are kept). The
//! output is deterministic: the same figure gives the same bytes.
//!
//! Layout (px): the figure is [`Figure::width_px`] wide; a title band of [`TITLE_BAND`] px,
//! then one band of [`Figure::panel_height_px`] per panel. In a panel band starting at `y0`,
//! the panel title sits at `y0 + 18`, the legend rows (16 px each, [`legend_rows`]) below it,
//! and the plot area spans `x ∈ [MARGIN_LEFT, width − MARGIN_RIGHT]` and
//! `y ∈ [y0 + PANEL_TOP + 16 · rows, y0 + panel_height − PANEL_BOTTOM]`; data map onto it (y up).
//!
//! The SVG names what it draws, for readers and tests: each panel is a
//! `<g class="panel" data-title=…>`, its y axis a `<g class="y-axis" data-scale="linear|log"
//! data-min=… data-max=…>`, each curve a `<polyline data-series=…>`, the legend a
//! `<g class="legend">`.

mod axis;
mod decimate;

use std::fmt::Write as _;

pub use axis::{decade_ticks, nice_ticks, AxisScale, Range, Scale};
pub use decimate::decimate;

/// Height of the figure title band (px).
pub const TITLE_BAND: f64 = 36.0;
/// Left margin of each plot area: y tick labels and y label (px).
pub const MARGIN_LEFT: f64 = 80.0;
/// Right margin of each plot area (px).
pub const MARGIN_RIGHT: f64 = 20.0;
/// Space above each plot area for the panel title and the gap below the legend rows (px).
pub const PANEL_TOP: f64 = 34.0;
/// Offset of the first legend row's baseline from the panel band's top (px).
const LEGEND_BASELINE: f64 = 36.0;
/// Height of one legend row (px).
pub const LEGEND_ROW: f64 = 16.0;
/// Space below each plot area for x tick labels and the x label (px).
pub const PANEL_BOTTOM: f64 = 45.0;
/// Points per series kept by default ([`Figure::max_points`]).
pub const DEFAULT_MAX_POINTS: usize = 1200;

/// Series colours used in order when a series sets none.
pub const PALETTE: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"];

/// One named curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// CSS colour; `None` takes the next [`PALETTE`] colour.
    pub color: Option<String>,
    /// Drawn dashed (e.g. a limit).
    pub dashed: bool,
    /// `(x, y)` points in drawing order; a point the axes cannot draw (non-finite, or not
    /// positive on a log axis) breaks the line.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A solid series with the palette colour.
    pub fn new(name: &str, points: Vec<(f64, f64)>) -> Self {
        Self { name: name.to_owned(), color: None, dashed: false, points }
    }

    /// The same series drawn dashed in `color`.
    pub fn dashed(self, color: &str) -> Self {
        Self { color: Some(color.to_owned()), dashed: true, ..self }
    }
}

/// One plot panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label (quantity and unit).
    pub x_label: String,
    /// y-axis label (quantity and unit).
    pub y_label: String,
    /// x range.
    pub x_range: Range,
    /// y range.
    pub y_range: Range,
    /// Linear or logarithmic y axis.
    pub y_scale: AxisScale,
    /// The curves.
    pub series: Vec<Series>,
}

impl Panel {
    /// A panel with automatic ranges and a linear y axis.
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            x_range: Range::Auto,
            y_range: Range::Auto,
            y_scale: AxisScale::Linear,
            series,
        }
    }

    /// The same panel with a logarithmic y axis.
    pub fn log_y(self) -> Self {
        Self { y_scale: AxisScale::Log, ..self }
    }
}

/// A figure of panels stacked vertically.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Figure title.
    pub title: String,
    /// Width (px).
    pub width_px: f64,
    /// Height of each panel band without legend rows (px); each legend row adds [`LEGEND_ROW`].
    pub panel_height_px: f64,
    /// Most points drawn per series (see [`decimate`]).
    pub max_points: usize,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// Where a panel's plot area lies and how it maps data.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelLayout {
    /// Top of the panel band (px).
    pub band_top: f64,
    /// Left edge of the plot area (px).
    pub left: f64,
    /// Top edge (px).
    pub top: f64,
    /// Right edge (px).
    pub right: f64,
    /// Bottom edge (px).
    pub bottom: f64,
    /// x map (left → right).
    pub x: Scale,
    /// y map (bottom → top).
    pub y: Scale,
    /// x tick values.
    pub x_ticks: Vec<f64>,
    /// y tick values.
    pub y_ticks: Vec<f64>,
    /// Legend entries: `(x, y)` of each entry's sample line start (px), in series order.
    pub legend: Vec<(f64, f64)>,
}

/// Width of a legend entry (px): sample line, gap, about 7 px per character, spacing.
fn legend_entry_width(name: &str) -> f64 {
    40.0 + 7.0 * name.chars().count() as f64
}

/// Legend entry positions relative to the plot area's left edge: `(dx, row)`, rows filled
/// left to right within `width` px.
fn legend_slots(panel: &Panel, width: f64) -> Vec<(f64, usize)> {
    let (mut x, mut row) = (0.0, 0);
    panel
        .series
        .iter()
        .map(|se| {
            let w = legend_entry_width(&se.name);
            if x > 0.0 && x + w > width {
                (x, row) = (0.0, row + 1);
            }
            let slot = (x, row);
            x += w;
            slot
        })
        .collect()
}

/// Legend rows of `panel` in a plot area `width` px wide (0 without series).
pub fn legend_rows(panel: &Panel, width: f64) -> usize {
    legend_slots(panel, width).last().map_or(0, |s| s.1 + 1)
}

/// Drawable extent of one coordinate over every series, widened when degenerate.
fn extent(series: &[Series], kind: AxisScale, coord: impl Fn(&(f64, f64)) -> f64) -> (f64, f64) {
    let values = series.iter().flat_map(|s| s.points.iter()).map(coord).filter(|v| kind.accepts(*v));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    match kind {
        _ if lo > hi => {
            if kind == AxisScale::Log {
                (0.1, 1.0)
            } else {
                (0.0, 1.0)
            }
        }
        AxisScale::Log if lo == hi => (lo / 2.0, hi * 2.0),
        AxisScale::Linear if lo == hi => {
            let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            (lo - pad, hi + pad)
        }
        _ => (lo, hi),
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

impl Figure {
    /// A figure 800 px wide with 260 px panels, series decimated to [`DEFAULT_MAX_POINTS`].
    pub fn new(title: &str, panels: Vec<Panel>) -> Self {
        Self {
            title: title.to_owned(),
            width_px: 800.0,
            panel_height_px: 260.0,
            max_points: DEFAULT_MAX_POINTS,
            panels,
        }
    }

    /// Height of panel `k`'s band (px).
    fn band_height(&self, panel: &Panel) -> f64 {
        self.panel_height_px + LEGEND_ROW * legend_rows(panel, self.width_px - MARGIN_LEFT - MARGIN_RIGHT) as f64
    }

    /// Total height (px).
    pub fn height_px(&self) -> f64 {
        TITLE_BAND + self.panels.iter().map(|p| self.band_height(p)).sum::<f64>()
    }

    /// The plot area, data maps and legend of each panel.
    pub fn layout(&self) -> Vec<PanelLayout> {
        let mut y0 = TITLE_BAND;
        self.panels
            .iter()
            .map(|p| {
                let (left, right) = (MARGIN_LEFT, self.width_px - MARGIN_RIGHT);
                let slots = legend_slots(p, right - left);
                let rows = slots.last().map_or(0, |s| s.1 + 1);
                let band = self.band_height(p);
                let (top, bottom) = (y0 + PANEL_TOP + LEGEND_ROW * rows as f64, y0 + band - PANEL_BOTTOM);
                let (xr, x_ticks) =
                    axis::axis(p.x_range, AxisScale::Linear, extent(&p.series, AxisScale::Linear, |q| q.0));
                let (yr, y_ticks) = axis::axis(p.y_range, p.y_scale, extent(&p.series, p.y_scale, |q| q.1));
                let legend = slots
                    .iter()
                    .map(|(dx, row)| (left + dx, y0 + LEGEND_BASELINE + LEGEND_ROW * *row as f64))
                    .collect();
                let layout = PanelLayout {
                    band_top: y0,
                    left,
                    top,
                    right,
                    bottom,
                    x: Scale { data: xr, px: (left, right), kind: AxisScale::Linear },
                    y: Scale { data: yr, px: (bottom, top), kind: p.y_scale },
                    x_ticks,
                    y_ticks,
                    legend,
                };
                y0 += band;
                layout
            })
            .collect()
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = (self.width_px, self.height_px());
        let mut s = String::new();
        // Writing to a String cannot fail.
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="24" text-anchor="middle" font-size="16" font-weight="bold">{}</text>"#,
            w / 2.0,
            escape(&self.title)
        );
        for (k, (panel, l)) in self.panels.iter().zip(self.layout()).enumerate() {
            write_panel(&mut s, k, panel, &l, self.max_points);
        }
        s.push_str("</svg>\n");
        s
    }
}

/// Writes one panel: its group, title, axes, curves and legend.
fn write_panel(s: &mut String, k: usize, panel: &Panel, l: &PanelLayout, max_points: usize) {
    let (pw, ph) = (l.right - l.left, l.bottom - l.top);
    let _ = writeln!(s, r#"<g class="panel" id="panel{k}" data-title="{}">"#, escape(&panel.title));
    let _ = writeln!(
        s,
        r#"<clipPath id="plot{k}"><rect x="{:.2}" y="{:.2}" width="{pw:.2}" height="{ph:.2}"/></clipPath>"#,
        l.left, l.top
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="13" font-weight="bold">{}</text>"#,
        (l.left + l.right) / 2.0,
        l.band_top + 18.0,
        escape(&panel.title)
    );
    write_axes(s, panel, l);
    let _ = writeln!(
        s,
        r#"<rect class="plot-area" x="{:.2}" y="{:.2}" width="{pw:.2}" height="{ph:.2}" fill="none" stroke="black"/>"#,
        l.left, l.top
    );
    let colors = series_colors(panel);
    for (se, color) in panel.series.iter().zip(&colors) {
        let dash = if se.dashed { r#" stroke-dasharray="6 4""# } else { "" };
        let drawable = |p: &(f64, f64)| p.0.is_finite() && l.y.kind.accepts(p.1);
        for run in se.points.split(|p| !drawable(p)).filter(|r| !r.is_empty()) {
            let pts: Vec<String> =
                decimate(run, max_points).iter().map(|p| format!("{:.2},{:.2}", l.x.map(p.0), l.y.map(p.1))).collect();
            let _ = writeln!(
                s,
                r#"<polyline data-series="{}" clip-path="url(#plot{k})" fill="none" stroke="{}" stroke-width="1.5"{dash} points="{}"/>"#,
                escape(&se.name),
                escape(color),
                pts.join(" ")
            );
        }
    }
    write_legend(s, panel, &colors, l);
    s.push_str("</g>\n");
}

/// The colour of each series of `panel`.
fn series_colors(panel: &Panel) -> Vec<String> {
    panel
        .series
        .iter()
        .enumerate()
        .map(|(i, se)| se.color.clone().unwrap_or_else(|| PALETTE[i % PALETTE.len()].to_owned()))
        .collect()
}

/// Writes the grid, tick labels and axis labels of a panel.
fn write_axes(s: &mut String, panel: &Panel, l: &PanelLayout) {
    let grid = r##"stroke="#dddddd" stroke-width="1""##;
    let x_step = l.x_ticks.windows(2).map(|w| w[1] - w[0]).next().unwrap_or(1.0);
    let _ =
        writeln!(s, r#"<g class="x-axis" data-scale="linear" data-min="{}" data-max="{}">"#, l.x.data.0, l.x.data.1);
    for &t in &l.x_ticks {
        let x = l.x.map(t);
        let _ = writeln!(s, r#"<line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" {grid}/>"#, l.top, l.bottom);
        let _ = writeln!(
            s,
            r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            l.bottom + 16.0,
            axis::tick_label(t, x_step, AxisScale::Linear)
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
        (l.left + l.right) / 2.0,
        l.bottom + 36.0,
        escape(&panel.x_label)
    );
    s.push_str("</g>\n");
    let y_step = l.y_ticks.windows(2).map(|w| w[1] - w[0]).next().unwrap_or(1.0);
    let _ = writeln!(
        s,
        r#"<g class="y-axis" data-scale="{}" data-min="{}" data-max="{}">"#,
        l.y.kind.name(),
        l.y.data.0,
        l.y.data.1
    );
    for &t in &l.y_ticks {
        let y = l.y.map(t);
        let _ = writeln!(s, r#"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" {grid}/>"#, l.left, l.right);
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            l.left - 6.0,
            y + 4.0,
            axis::tick_label(t, y_step, l.y.kind)
        );
    }
    let (yx, yy) = (18.0, (l.top + l.bottom) / 2.0);
    let _ = writeln!(
        s,
        r#"<text x="{yx}" y="{yy:.2}" text-anchor="middle" transform="rotate(-90 {yx} {yy:.2})">{}</text>"#,
        escape(&panel.y_label)
    );
    s.push_str("</g>\n");
}

/// Writes the legend rows above the plot area.
fn write_legend(s: &mut String, panel: &Panel, colors: &[String], l: &PanelLayout) {
    if panel.series.is_empty() {
        return;
    }
    s.push_str("<g class=\"legend\">\n");
    for ((se, color), (x, y)) in panel.series.iter().zip(colors).zip(&l.legend) {
        let dash = if se.dashed { r#" stroke-dasharray="6 4""# } else { "" };
        let _ = writeln!(
            s,
            r#"<line x1="{x:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="2"{dash}/>"#,
            y - 4.0,
            x + 20.0,
            y - 4.0,
            escape(color)
        );
        let _ = writeln!(s, r#"<text x="{:.2}" y="{y:.2}">{}</text>"#, x + 24.0, escape(&se.name));
    }
    s.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `points` attribute of every polyline, as pixel pairs.
    fn polylines(svg: &str) -> Vec<Vec<(f64, f64)>> {
        svg.split("<polyline")
            .skip(1)
            .map(|chunk| {
                let start = chunk.find("points=\"").unwrap() + 8;
                let end = start + chunk[start..].find('"').unwrap();
                chunk[start..end]
                    .split(' ')
                    .map(|xy| {
                        let (x, y) = xy.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn fixed_range_corners_land_on_the_plot_area_corners() {
        let mut panel =
            Panel::new("p", "t (s)", "e (m)", vec![Series::new("a", vec![(0.0, -1.0), (5.0, 0.0), (10.0, 1.0)])]);
        panel.x_range = Range::Fixed(0.0, 10.0);
        panel.y_range = Range::Fixed(-1.0, 1.0);
        let fig = Figure::new("f", vec![panel]);
        // An 800 × (260 + 16) panel below a 36 px title band, one legend row: x 80..780,
        // y 36 + 34 + 16 = 86 .. 36 + 276 − 45 = 267.
        let lines = polylines(&fig.to_svg());
        assert_eq!(lines, vec![vec![(80.0, 267.0), (430.0, 176.5), (780.0, 86.0)]]);
        assert_eq!(fig.height_px(), 312.0);
        // The legend entry lies between the panel title and the plot area.
        let legend_y = fig.layout()[0].legend[0].1;
        assert!(legend_y > 36.0 + 18.0 + 12.0 && legend_y < 86.0, "{legend_y}");
    }

    #[test]
    fn auto_range_spans_nice_ticks_and_maps_its_corners_to_the_second_panel() {
        let first = Panel::new("top", "x", "y", vec![Series::new("s", vec![(0.0, 0.0), (1.0, 1.0)])]);
        // Data already at nice bounds: x ∈ [0, 8], y ∈ [−0.02, 0.06].
        let data = vec![(0.0, -0.02), (3.1, 0.011), (f64::NAN, 0.0), (8.0, 0.06)];
        let second = Panel::new("bottom", "x", "y", vec![Series::new("a", data), Series::new("b", vec![(4.0, 0.0)])]);
        let fig = Figure::new("f", vec![first, second]);
        let l = &fig.layout()[1];
        assert_eq!(l.x_ticks, [0.0, 2.0, 4.0, 6.0, 8.0]);
        assert_eq!(l.y_ticks, [-0.02, 0.0, 0.02, 0.04, 0.06]);
        // Second band starts at 36 + 276 = 312: plot area x 80..780, y 362..543.
        assert_eq!((l.left, l.right, l.top, l.bottom), (80.0, 780.0, 362.0, 543.0));
        let lines = polylines(&fig.to_svg());
        // Series "a" is split at the NaN point: first run ends at (3.1, 0.011).
        assert_eq!(lines[1][0], (80.0, 543.0));
        let x31 = 80.0 + 3.1 / 8.0 * 700.0;
        let y011 = 543.0 - (0.011 + 0.02) / 0.08 * 181.0;
        assert!((lines[1][1].0 - x31).abs() < 0.006 && (lines[1][1].1 - y011).abs() < 0.006);
        assert_eq!(lines[2], vec![(780.0, 362.0)]);
        assert_eq!(lines[3], vec![(430.0, 543.0 - 0.25 * 181.0)]);
    }

    /// On a log axis zero breaks the line; the axis spans whole decades around the data; long
    /// series are decimated; many series wrap the legend onto more rows.
    #[test]
    fn log_panels_decimation_and_legend_rows() {
        let data: Vec<(f64, f64)> = (0..10_000).map(|i| (f64::from(i), 1e-4 * (1.0 + f64::from(i % 7)))).collect();
        let mut with_zero = data.clone();
        with_zero[5000].1 = 0.0;
        let panel = Panel::new("e", "t (s)", "m", vec![Series::new("err", with_zero)]).log_y();
        let fig = Figure::new("f", vec![panel]);
        let l = &fig.layout()[0];
        assert_eq!((l.y.data, l.y.kind), ((1e-4, 1e-3), AxisScale::Log));
        let lines = polylines(&fig.to_svg());
        assert_eq!(lines.len(), 2);
        assert!(lines.iter().all(|r| r.len() <= DEFAULT_MAX_POINTS), "{}", lines[0].len());
        assert!(fig.to_svg().contains(r#"data-scale="log" data-min="0.0001" data-max="0.001""#));
        let many: Vec<Series> =
            (0..12).map(|i| Series::new(&format!("joint {i} torque limit"), vec![(0.0, 1.0)])).collect();
        let wide = Panel::new("many", "x", "y", many);
        assert!(legend_rows(&wide, 700.0) >= 3);
        let fig = Figure::new("f", vec![wide]);
        let l = &fig.layout()[0];
        assert!(l.legend.iter().all(|(x, y)| *y < l.top && *x >= l.left && *x < l.right));
    }

    #[test]
    fn degenerate_and_empty_panels_stay_finite() {
        let flat = Panel::new("flat", "x", "y", vec![Series::new("c", vec![(1.0, 2.0), (1.0, 2.0)])]);
        let empty = Panel::new("empty", "x", "y", vec![]);
        let log_empty = Panel::new("none", "x", "y", vec![Series::new("z", vec![(0.0, 0.0)])]).log_y();
        let svg = Figure::new("f <&>", vec![flat, empty, log_empty]).to_svg();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert!(svg.contains("f &lt;&amp;&gt;"));
    }
}
