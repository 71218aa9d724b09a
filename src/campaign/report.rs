//! `report.html`: a self-contained page (inline SVG, no scripts, no network) with the summary
//! table, a histogram per metric with its success thresholds, the dispersed parameter most
//! correlated with each condition's metric (scatter) and the 10 worst runs.

use std::fmt::Write;

use super::stats::MetricStats;
use super::{Campaign, RunStatus, Value, FIXED_COLUMNS};

/// Most error texts of failed runs kept for the report.
const KEPT_ERRORS: usize = 10;
/// Histogram bins.
const BINS: usize = 30;
/// Plot size in px.
const W: f64 = 360.0;
/// Plot height in px.
const H: f64 = 200.0;
/// Plot margin in px.
const M: f64 = 36.0;

/// The columns the summary and report need, one value per run in run order.
pub struct Collected {
    /// Run indices.
    pub runs: Vec<u64>,
    /// Statuses.
    pub status: Vec<RunStatus>,
    /// Successes.
    pub success: Vec<bool>,
    /// Dispersed values, per column.
    pub dispersed: Vec<Vec<f64>>,
    /// Metrics, per metric.
    pub metrics: Vec<Vec<f64>>,
    /// Text metrics: the number of runs per value, per metric.
    pub texts: Vec<std::collections::BTreeMap<String, u64>>,
    /// The first failed or diverged runs and their errors.
    pub errors: Vec<(u64, String)>,
}

impl Collected {
    /// Empty columns for `campaign`.
    pub fn new(campaign: &Campaign) -> Collected {
        Collected {
            runs: Vec::new(),
            status: Vec::new(),
            success: Vec::new(),
            dispersed: vec![Vec::new(); campaign.dispersed_columns().len()],
            metrics: vec![Vec::new(); campaign.metrics().len()],
            texts: vec![std::collections::BTreeMap::new(); campaign.text_metrics().len()],
            errors: Vec::new(),
        }
    }

    /// Adds one table row (the columns of [`Campaign::columns`]).
    pub fn add(&mut self, row: &[Value]) {
        let f = |k: usize| row.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let run = match row.first() {
            Some(Value::U64(i)) => *i,
            _ => u64::MAX,
        };
        let status = match row.get(2) {
            Some(Value::Str(s)) if s == "ok" => RunStatus::Ok,
            Some(Value::Str(s)) if s == "diverged" => RunStatus::Diverged,
            _ => RunStatus::Failed,
        };
        if status != RunStatus::Ok && self.errors.len() < KEPT_ERRORS {
            let text = match row.get(3) {
                Some(Value::Str(s)) => s.chars().take(300).collect(),
                _ => String::new(),
            };
            self.errors.push((run, text));
        }
        self.runs.push(run);
        self.status.push(status);
        self.success.push(matches!(row.get(4), Some(Value::Bool(true))));
        let d0 = FIXED_COLUMNS.len();
        for (k, col) in self.dispersed.iter_mut().enumerate() {
            col.push(f(d0 + k));
        }
        let m0 = d0 + self.dispersed.len();
        for (k, col) in self.metrics.iter_mut().enumerate() {
            col.push(f(m0 + k));
        }
        let t0 = m0 + self.metrics.len();
        for (k, counts) in self.texts.iter_mut().enumerate() {
            if let Some(Value::Str(s)) = row.get(t0 + k) {
                *counts.entry(s.clone()).or_insert(0) += 1;
            }
        }
    }
}

/// `text` escaped for HTML.
fn esc(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A number for a table cell.
fn num(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else {
        format!("{x:.6}")
    }
}

/// The Pearson correlation of the finite pairs of `x` and `y` (NaN if undefined).
fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> =
        x.iter().zip(y).filter(|(a, b)| a.is_finite() && b.is_finite()).map(|(a, b)| (*a, *b)).collect();
    let n = pairs.len() as f64;
    if n < 3.0 {
        return f64::NAN;
    }
    let (mx, my) = (pairs.iter().map(|p| p.0).sum::<f64>() / n, pairs.iter().map(|p| p.1).sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    sxy / (sxx * syy).sqrt()
}

/// The finite range of `v`, widened when it is a single value.
fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        v.filter(|x| x.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo <= 0.0 {
        (lo - 0.5 * lo.abs().max(1e-12), hi + 0.5 * hi.abs().max(1e-12))
    } else {
        (lo, hi)
    }
}

/// An SVG frame with axis labels `x` and `y` and the ranges written at the ends.
fn frame(svg: &mut String, x: &str, y: &str, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) {
    let _ = write!(
        svg,
        "<svg xmlns='http://www.w3.org/2000/svg' width='{W}' height='{H}' viewBox='0 0 {W} {H}'>\
         <rect x='{M}' y='8' width='{}' height='{}' fill='none' stroke='#999'/>\
         <text x='{M}' y='{}' font-size='10'>{}</text><text x='{}' y='{}' font-size='10' text-anchor='end'>{}</text>\
         <text x='{}' y='{}' font-size='10' text-anchor='middle'>{}</text>\
         <text x='4' y='16' font-size='10'>{}</text><text x='4' y='{}' font-size='10'>{}</text>\
         <text x='10' y='{}' font-size='10' transform='rotate(-90 10 {})' text-anchor='middle'>{}</text>",
        W - M - 8.0,
        H - M - 8.0,
        H - M + 12.0,
        esc(&format!("{x0:.4}")),
        W - 8.0,
        H - M + 12.0,
        esc(&format!("{x1:.4}")),
        (W + M) / 2.0,
        H - 4.0,
        esc(x),
        esc(&format!("{y1:.3}")),
        H - M,
        esc(&format!("{y0:.3}")),
        H / 2.0,
        H / 2.0,
        esc(y),
    );
}

/// Pixel x of `v` on `[lo, hi]`.
fn px(v: f64, (lo, hi): (f64, f64)) -> f64 {
    M + (v - lo) / (hi - lo) * (W - M - 8.0)
}

/// Pixel y of `v` on `[lo, hi]`.
fn py(v: f64, (lo, hi): (f64, f64)) -> f64 {
    H - M - (v - lo) / (hi - lo) * (H - M - 8.0)
}

/// A histogram of `values` with vertical red lines at `lines`.
fn histogram(name: &str, values: &[f64], lines: &[f64]) -> String {
    let xr = range(values.iter().copied().chain(lines.iter().copied()));
    let mut counts = [0usize; BINS];
    for v in values.iter().filter(|v| v.is_finite()) {
        let b = (((v - xr.0) / (xr.1 - xr.0)) * BINS as f64) as usize;
        counts[b.min(BINS - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
    let yr = (0.0, top);
    let mut svg = String::new();
    frame(&mut svg, name, "runs", xr, yr);
    let bw = (W - M - 8.0) / BINS as f64;
    for (b, c) in counts.iter().enumerate() {
        let y = py(*c as f64, yr);
        let _ = write!(
            svg,
            "<rect x='{:.1}' y='{y:.1}' width='{:.1}' height='{:.1}' fill='#4878a8'/>",
            M + b as f64 * bw,
            bw - 1.0,
            H - M - y
        );
    }
    for l in lines {
        let x = px(*l, xr);
        let _ = write!(svg, "<line x1='{x:.1}' x2='{x:.1}' y1='8' y2='{}' stroke='#d62728' stroke-width='2'/>", H - M);
    }
    svg + "</svg>"
}

/// A scatter of `y` against `x`, successes green, others red, horizontal lines at `lines`.
fn scatter(xname: &str, x: &[f64], yname: &str, y: &[f64], ok: &[bool], lines: &[f64]) -> String {
    let xr = range(x.iter().copied());
    let yr = range(y.iter().copied().chain(lines.iter().copied()));
    let mut svg = String::new();
    frame(&mut svg, xname, yname, xr, yr);
    for ((a, b), s) in x.iter().zip(y).zip(ok).filter(|((a, b), _)| a.is_finite() && b.is_finite()).take(5000) {
        let color = if *s { "#2ca02c" } else { "#d62728" };
        let _ = write!(
            svg,
            "<circle cx='{:.1}' cy='{:.1}' r='1.8' fill='{color}' fill-opacity='0.6'/>",
            px(*a, xr),
            py(*b, yr)
        );
    }
    for l in lines {
        let y = py(*l, yr);
        let _ = write!(
            svg,
            "<line x1='{M}' x2='{}' y1='{y:.1}' y2='{y:.1}' stroke='#d62728' stroke-dasharray='4 2'/>",
            W - 8.0
        );
    }
    svg + "</svg>"
}

/// How far run `k` is from success: infinite when it did not finish, else the largest
/// relative violation of a condition (negative when all hold with margin).
fn badness(campaign: &Campaign, data: &Collected, k: usize) -> f64 {
    if data.status[k] != RunStatus::Ok {
        return f64::INFINITY;
    }
    campaign
        .success_conditions()
        .iter()
        .filter_map(|c| {
            let m = campaign.metrics().iter().position(|n| *n == c.metric)?;
            let x = data.metrics[m][k];
            let over = c.max.map(|hi| (x - hi) / hi.abs().max(1e-300));
            let under = c.min.map(|lo| (lo - x) / lo.abs().max(1e-300));
            Some(over.into_iter().chain(under).fold(f64::NEG_INFINITY, f64::max))
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The report page.
pub fn report_html(campaign: &Campaign, summary: &serde_json::Value, data: &Collected) -> String {
    let mut h = String::new();
    let title = esc(campaign.name());
    let _ = write!(
        h,
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>{title}</title><style>\
         body{{font-family:sans-serif;margin:2em;max-width:1200px}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #ccc;padding:2px 6px;font-size:13px;text-align:right}}\
         .plots{{display:flex;flex-wrap:wrap;gap:8px}}figure{{margin:0}}code{{font-size:12px}}</style></head><body>\
         <h1>{title}</h1>"
    );
    let ci = &summary["success_rate_ci95"];
    let _ = write!(
        h,
        "<p>{} of {} planned runs: {} successes, success rate {} (95 % Clopper–Pearson interval [{}, {}]); \
         {} ok, {} failed, {} diverged{}.</p>",
        summary["runs"],
        summary["planned_runs"],
        summary["successes"],
        num(summary["success_rate"].as_f64().unwrap_or(f64::NAN)),
        num(ci[0].as_f64().unwrap_or(f64::NAN)),
        num(ci[1].as_f64().unwrap_or(f64::NAN)),
        summary["ok"],
        summary["failed"],
        summary["diverged"],
        if summary["interrupted"].as_bool() == Some(true) { " (interrupted)" } else { "" },
    );
    let lines_of = |metric: &str| -> Vec<f64> {
        campaign
            .success_conditions()
            .iter()
            .filter(|c| c.metric == metric)
            .flat_map(|c| c.min.into_iter().chain(c.max))
            .collect()
    };
    h.push_str("<h2>Metrics</h2><table><tr><th>metric</th><th>success if</th><th>min</th><th>mean</th><th>p50</th><th>p95</th><th>p99</th><th>max</th></tr>");
    for (name, values) in campaign.metrics().iter().zip(&data.metrics) {
        let s = MetricStats::of(values);
        let cond: Vec<String> = campaign
            .success_conditions()
            .iter()
            .filter(|c| c.metric == *name)
            .map(|c| match (c.min, c.max) {
                (Some(a), Some(b)) => format!("{a} ≤ x ≤ {b}"),
                (Some(a), None) => format!("x ≥ {a}"),
                (None, Some(b)) => format!("x ≤ {b}"),
                (None, None) => String::new(),
            })
            .collect();
        let _ = write!(
            h,
            "<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(name),
            esc(&cond.join(", ")),
            num(s.min),
            num(s.mean),
            num(s.p50),
            num(s.p95),
            num(s.p99),
            num(s.max)
        );
    }
    h.push_str("</table><h2>Histograms</h2><div class='plots'>");
    for (name, values) in campaign.metrics().iter().zip(&data.metrics) {
        let _ = write!(h, "<figure>{}</figure>", histogram(name, values, &lines_of(name)));
    }
    h.push_str("</div><h2>Most correlated dispersed parameter per condition</h2><div class='plots'>");
    let dispersed = campaign.dispersed_columns();
    for c in campaign.success_conditions() {
        let Some(m) = campaign.metrics().iter().position(|n| *n == c.metric) else { continue };
        let best = dispersed
            .iter()
            .enumerate()
            .map(|(k, _)| (k, correlation(&data.dispersed[k], &data.metrics[m])))
            .filter(|(_, r)| r.is_finite())
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        if let Some((k, r)) = best {
            let _ = write!(
                h,
                "<figure>{}<figcaption>{} vs {}: r = {r:.3}</figcaption></figure>",
                scatter(
                    &dispersed[k],
                    &data.dispersed[k],
                    &c.metric,
                    &data.metrics[m],
                    &data.success,
                    &lines_of(&c.metric)
                ),
                esc(&c.metric),
                esc(&dispersed[k])
            );
        }
    }
    h.push_str("</div><h2>Worst 10 runs</h2><table><tr><th>run</th><th>status</th><th>worst relative violation</th><th>error</th><th>reproduce</th></tr>");
    let mut order: Vec<usize> = (0..data.runs.len()).collect();
    let scores: Vec<f64> = order.iter().map(|k| badness(campaign, data, *k)).collect();
    order.sort_by(|a, b| scores[*b].total_cmp(&scores[*a]).then(data.runs[*a].cmp(&data.runs[*b])));
    let file = campaign.file().map_or("FILE".to_owned(), |p| p.display().to_string());
    for k in order.into_iter().take(10) {
        let run = data.runs[k];
        let error = data.errors.iter().find(|(r, _)| *r == run).map_or("", |(_, e)| e.as_str());
        let _ = write!(
            h,
            "<tr><td>{run}</td><td>{}</td><td>{}</td><td style='text-align:left'>{}</td><td><code>cfsr campaign {} --materialize {run} &gt; run_{run}.toml</code></td></tr>",
            data.status[k].name(),
            num(scores[k]),
            esc(error),
            esc(&file)
        );
    }
    h.push_str("</table></body></html>\n");
    h
}
