//! The figures of a sweep, drawn from runs.csv and traces.csv (so a merged sweep draws the
//! same figures as an unsharded one), as SVG with plotters:
//!
//! - `hist_<metric>.svg`: a histogram of the metric per law (20 equal bins between the
//!   smallest and the largest finite value of the metric over all laws);
//! - `vs_<k>.svg`: every metric against the k-th varied value, one colour per law;
//! - `envelope.svg`: per law the band between the 5th and 95th percentile of
//!   max_i |q_i - q_r,i| at each trace time, and its median;
//! - `laws_box.svg`: per metric a box per law (box: quartiles, line: median, whiskers: 5th
//!   and 95th percentiles), on a log axis when every value is positive.

use std::path::Path;

use plotters::prelude::*;

use super::spec::METRICS;
use super::table::{Table, percentile};
use crate::error::SimError;

/// The colour-blind-safe palette of Okabe & Ito (2008), one colour per law.
const COLORS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // Only unparsable font data fails; the embedded font is valid.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn err(path: &Path, e: impl std::fmt::Display) -> SimError {
    SimError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

fn finite_range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi <= lo {
        let d = 0.5 * lo.abs().max(1e-12);
        return (lo - d, hi + d);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A file name part for a key (`plant.payload[0].mass` -> `plant.payload_0_.mass`).
pub fn slug(key: &str) -> String {
    key.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes every figure of `runs` (runs.csv) and `traces` (traces.csv) into `dir`; returns
/// the file names.
pub fn write_all(runs: &Table, traces: &Table, dir: &Path) -> Result<Vec<String>, SimError> {
    font();
    let mut out = Vec::new();
    for m in METRICS {
        let name = format!("hist_{m}.svg");
        histogram(runs, m, &dir.join(&name))?;
        out.push(name);
    }
    for (k, key) in runs.keys().iter().enumerate() {
        let name = format!("vs_{k}_{}.svg", slug(key));
        against(runs, key, &dir.join(&name))?;
        out.push(name);
    }
    envelope(traces, &dir.join("envelope.svg"))?;
    out.push("envelope.svg".into());
    boxes(runs, &dir.join("laws_box.svg"))?;
    out.push("laws_box.svg".into());
    Ok(out)
}

fn histogram(t: &Table, metric: &str, path: &Path) -> Result<(), SimError> {
    let laws = t.laws();
    let all = t.numbers(metric);
    let (lo, hi) = finite_range(all.iter().copied());
    const BINS: usize = 20;
    let w = (hi - lo) / BINS as f64;
    let cols = laws.len().clamp(1, 3);
    let rows = laws.len().div_ceil(cols).max(1);
    let root = SVGBackend::new(path, (420 * cols as u32, 300 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let areas = root.split_evenly((rows, cols));
    for (li, law) in laws.iter().enumerate() {
        let mut counts = [0usize; BINS];
        for &i in &t.of_law(law) {
            let x = all[i];
            if x.is_finite() {
                counts[(((x - lo) / w) as usize).min(BINS - 1)] += 1;
            }
        }
        let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
        let mut c = ChartBuilder::on(&areas[li])
            .caption(law, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(44)
            .build_cartesian_2d(lo..hi, 0.0..top)
            .map_err(|e| err(path, e))?;
        c.configure_mesh()
            .x_desc(metric)
            .y_desc("runs")
            .x_labels(5)
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(|e| err(path, e))?;
        let color = COLORS[li % COLORS.len()];
        c.draw_series(counts.iter().enumerate().map(|(b, &n)| {
            let x0 = lo + b as f64 * w;
            Rectangle::new([(x0, 0.0), (x0 + w, n as f64)], color.mix(0.7).filled())
        }))
        .map_err(|e| err(path, e))?;
    }
    root.present().map_err(|e| err(path, e))
}

fn against(t: &Table, key: &str, path: &Path) -> Result<(), SimError> {
    let laws = t.laws();
    let xs = t.numbers(key);
    let root = SVGBackend::new(path, (1260, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let areas = root.split_evenly((2, 3));
    for (mi, m) in METRICS.iter().enumerate() {
        let ys = t.numbers(m);
        let (x0, x1) = finite_range(xs.iter().copied());
        let (y0, y1) = finite_range(ys.iter().copied());
        let mut c = ChartBuilder::on(&areas[mi])
            .caption(format!("{m} against {key}"), ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(54)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(path, e))?;
        c.configure_mesh()
            .x_desc(key)
            .y_desc(*m)
            .x_labels(5)
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(|e| err(path, e))?;
        for (li, law) in laws.iter().enumerate() {
            let color = COLORS[li % COLORS.len()];
            let pts: Vec<(f64, f64)> = t
                .of_law(law)
                .iter()
                .map(|&i| (xs[i], ys[i]))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))
                .map_err(|e| err(path, e))?
                .label(law.as_str())
                .legend(move |(x, y)| Circle::new((x + 8, y), 3, color.filled()));
        }
        if mi == 0 {
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 11))
                .draw()
                .map_err(|e| err(path, e))?;
        }
    }
    root.present().map_err(|e| err(path, e))
}

fn envelope(t: &Table, path: &Path) -> Result<(), SimError> {
    let laws = t.laws();
    let times: Vec<f64> = t
        .columns
        .iter()
        .skip(2)
        .filter_map(|c| c.parse().ok())
        .collect();
    let root = SVGBackend::new(path, (900, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let mut bands = Vec::new();
    let mut hi = 0.0f64;
    for law in &laws {
        let rows = t.of_law(law);
        let band: Vec<(f64, f64, f64, f64)> = times
            .iter()
            .enumerate()
            .map(|(k, &tk)| {
                let mut v: Vec<f64> = rows
                    .iter()
                    .filter_map(|&i| t.rows[i].get(k + 2).and_then(|s| s.parse::<f64>().ok()))
                    .filter(|x| x.is_finite())
                    .collect();
                v.sort_by(f64::total_cmp);
                (
                    tk,
                    percentile(&v, 5.0),
                    percentile(&v, 50.0),
                    percentile(&v, 95.0),
                )
            })
            .collect();
        hi = band
            .iter()
            .map(|b| b.3)
            .filter(|x| x.is_finite())
            .fold(hi, f64::max);
        bands.push(band);
    }
    let t_end = times.last().copied().unwrap_or(1.0).max(1e-12);
    let mut c = ChartBuilder::on(&root)
        .caption(
            "tracking error max_i |q_i - q_r,i|: 5-95 % band and median",
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..t_end, 0.0..(hi.max(1e-12) * 1.05))
        .map_err(|e| err(path, e))?;
    c.configure_mesh()
        .x_desc("t [s]")
        .y_desc("max_i |q_i - q_r,i| [rad or m]")
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(|e| err(path, e))?;
    for (li, (law, band)) in laws.iter().zip(&bands).enumerate() {
        let color = COLORS[li % COLORS.len()];
        let ok: Vec<_> = band
            .iter()
            .filter(|b| b.1.is_finite() && b.3.is_finite())
            .collect();
        let mut poly: Vec<(f64, f64)> = ok.iter().map(|b| (b.0, b.3)).collect();
        poly.extend(ok.iter().rev().map(|b| (b.0, b.1)));
        c.draw_series(std::iter::once(Polygon::new(poly, color.mix(0.2).filled())))
            .map_err(|e| err(path, e))?;
        c.draw_series(LineSeries::new(
            ok.iter().map(|b| (b.0, b.2)),
            color.stroke_width(2),
        ))
        .map_err(|e| err(path, e))?
        .label(law.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(|e| err(path, e))?;
    root.present().map_err(|e| err(path, e))
}

fn boxes(t: &Table, path: &Path) -> Result<(), SimError> {
    let laws = t.laws();
    let root = SVGBackend::new(path, (1260, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(path, e))?;
    let areas = root.split_evenly((2, 3));
    for (mi, m) in METRICS.iter().enumerate() {
        let all = t.numbers(m);
        let stats: Vec<[f64; 5]> = laws
            .iter()
            .map(|law| {
                let mut v: Vec<f64> = t
                    .of_law(law)
                    .iter()
                    .map(|&i| all[i])
                    .filter(|x| x.is_finite())
                    .collect();
                v.sort_by(f64::total_cmp);
                [5.0, 25.0, 50.0, 75.0, 95.0].map(|p| percentile(&v, p))
            })
            .collect();
        let vals = stats.iter().flatten().copied().filter(|x| x.is_finite());
        let positive = vals.clone().all(|x| x > 0.0) && vals.clone().count() > 0;
        let tr = |x: f64| if positive { x.log10() } else { x };
        let (y0, y1) = finite_range(vals.map(tr));
        let n = laws.len() as f64;
        let mut c = ChartBuilder::on(&areas[mi])
            .caption(
                if positive {
                    format!("log10 {m}")
                } else {
                    m.to_string()
                },
                ("sans-serif", 14),
            )
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(54)
            .build_cartesian_2d(-0.5..(n - 0.5), y0..y1)
            .map_err(|e| err(path, e))?;
        let names = laws.clone();
        c.configure_mesh()
            .disable_x_mesh()
            .x_labels(laws.len().max(1))
            .x_label_formatter(&move |x| {
                let k = x.round();
                if (x - k).abs() < 1e-6 && k >= 0.0 {
                    names.get(k as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .label_style(("sans-serif", 10))
            .draw()
            .map_err(|e| err(path, e))?;
        for (li, s) in stats.iter().enumerate() {
            if s.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let color = COLORS[li % COLORS.len()];
            let x = li as f64;
            let [p5, q1, med, q3, p95] = s.map(tr);
            c.draw_series([
                Rectangle::new([(x - 0.3, q1), (x + 0.3, q3)], color.mix(0.4).filled()),
                Rectangle::new([(x - 0.3, q1), (x + 0.3, q3)], color.stroke_width(1)),
            ])
            .map_err(|e| err(path, e))?;
            c.draw_series([
                PathElement::new(vec![(x - 0.3, med), (x + 0.3, med)], BLACK.stroke_width(2)),
                PathElement::new(vec![(x, q3), (x, p95)], color.stroke_width(1)),
                PathElement::new(vec![(x, q1), (x, p5)], color.stroke_width(1)),
                PathElement::new(
                    vec![(x - 0.15, p95), (x + 0.15, p95)],
                    color.stroke_width(1),
                ),
                PathElement::new(vec![(x - 0.15, p5), (x + 0.15, p5)], color.stroke_width(1)),
            ])
            .map_err(|e| err(path, e))?;
        }
    }
    root.present().map_err(|e| err(path, e))
}
