//! `runs.csv` and `traces.csv` (written from rows, read back as text for `merge`) and the
//! statistics of `summary.json`: per law and metric the 5th, 50th and 95th percentiles
//! (linear interpolation between order statistics, "type 7" of Hyndman & Fan 1996) and
//! the maximum over the finite values, the fraction of runs that finished without
//! diverging ("stable"), the fraction of runs with a warning ("warned") and per warning
//! kind the fraction of runs that gave it.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use super::engine::RunRow;
use super::metrics::{TRACE_POINTS, trace_time};
use super::spec::METRICS;

/// A CSV field, quoted when it holds a comma, a quote or a line break.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Splits one CSV line into its fields (quoted fields unescaped).
pub fn split(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', q) => quoted = !q,
            (',', false) => out.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => format!("{f:?}"),
        other => other.to_string(),
    }
}

fn num(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:.9e}")
    }
}

/// The header of runs.csv for the varied `keys`.
pub fn header(keys: &[String]) -> String {
    let mut h = vec!["run".to_string(), "law".to_string()];
    h.extend(keys.iter().map(|k| field(k)));
    h.extend(METRICS.iter().map(|m| m.to_string()));
    h.extend(["warnings", "warning_kinds", "diverged", "reason"].map(String::from));
    h.join(",") + "\n"
}

/// The data lines of `rows` (no header).
pub fn lines(rows: &[RunRow]) -> String {
    let mut out = String::new();
    for r in rows {
        let _ = write!(out, "{},{}", r.run, field(&r.law));
        for v in &r.values {
            let _ = write!(out, ",{}", field(&value_text(v)));
        }
        for m in METRICS {
            let _ = write!(out, ",{}", num(r.metrics.get(m)));
        }
        let _ = writeln!(
            out,
            ",{},{},{},{}",
            r.warnings,
            field(&r.warning_kinds.join(";")),
            r.diverged,
            field(&r.reason)
        );
    }
    out
}

/// The header of traces.csv: run, law and the trace times of a run of `t_end` seconds.
pub fn trace_header(t_end: f64) -> String {
    let mut h = vec!["run".to_string(), "law".to_string()];
    h.extend((0..TRACE_POINTS).map(|k| format!("{:?}", trace_time(k, t_end))));
    h.join(",") + "\n"
}

/// The data lines of traces.csv: max_i |q_i - q_r,i| at the trace points to four
/// significant digits (runs that failed have none).
pub fn trace_lines(rows: &[RunRow]) -> String {
    let mut out = String::new();
    for r in rows.iter().filter(|r| !r.trace.is_empty()) {
        let _ = write!(out, "{},{}", r.run, field(&r.law));
        for v in &r.trace {
            // Four significant digits: the traces are drawn, not compared.
            let _ = write!(out, ",{v:.3e}");
        }
        out.push('\n');
    }
    out
}

/// runs.csv read back: column names and the fields of every row.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows, as text.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Parses CSV text with a header line.
    pub fn parse(text: &str) -> Self {
        let mut it = text.lines().filter(|l| !l.is_empty());
        let columns = it.next().map(split).unwrap_or_default();
        let rows = it.map(split).collect();
        Self { columns, rows }
    }

    /// Index of column `name`.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Column `name` as numbers (NaN where not a number).
    pub fn numbers(&self, name: &str) -> Vec<f64> {
        let Some(c) = self.col(name) else {
            return vec![f64::NAN; self.rows.len()];
        };
        self.rows
            .iter()
            .map(|r| r.get(c).and_then(|s| s.parse().ok()).unwrap_or(f64::NAN))
            .collect()
    }

    /// The laws in order of first appearance.
    pub fn laws(&self) -> Vec<String> {
        let c = self.col("law").unwrap_or(1);
        let mut out: Vec<String> = Vec::new();
        for r in &self.rows {
            if let Some(l) = r.get(c)
                && !out.contains(l)
            {
                out.push(l.clone());
            }
        }
        out
    }

    /// The varied keys (columns between `law` and the first metric).
    pub fn keys(&self) -> Vec<String> {
        let lo = self.col("law").map_or(2, |c| c + 1);
        let hi = self.col(METRICS[0]).unwrap_or(lo);
        self.columns[lo..hi].to_vec()
    }

    /// Rows of law `law` (indices).
    pub fn of_law(&self, law: &str) -> Vec<usize> {
        let c = self.col("law").unwrap_or(1);
        (0..self.rows.len())
            .filter(|&i| self.rows[i].get(c).map(String::as_str) == Some(law))
            .collect()
    }
}

/// Percentile `p` (0..100) of sorted finite values, by linear interpolation.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * p / 100.0;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + frac * (sorted[hi] - sorted[lo])
}

/// The statistics of one metric under one law (over its finite values).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricStats {
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
    /// Number of finite values.
    pub count: usize,
}

/// The statistics of one law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawStats {
    /// Rows of this law.
    pub runs: usize,
    /// Fraction of rows that finished without diverging.
    pub fraction_stable: f64,
    /// Rows that diverged.
    pub diverged: usize,
    /// Rows that could not be built (their reason in runs.csv).
    pub failed: usize,
    /// Fraction of rows with at least one warning.
    pub fraction_warned: f64,
    /// Per warning kind (of the `warning_kinds` column), the fraction of rows that gave it.
    pub warning_kinds: BTreeMap<String, f64>,
    /// Per metric.
    pub metrics: BTreeMap<String, MetricStats>,
}

/// summary.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// Rows of runs.csv.
    pub rows: usize,
    /// Per law, in the order of runs.csv.
    pub laws: Vec<(String, LawStats)>,
}

impl SweepSummary {
    /// The statistics of a runs.csv table.
    pub fn of(table: &Table) -> Self {
        let div = table.col("diverged");
        let reason = table.col("reason");
        let warned = table.numbers("warnings");
        let kinds = table.col("warning_kinds");
        let laws = table
            .laws()
            .into_iter()
            .map(|law| {
                let idx = table.of_law(&law);
                let diverged = idx
                    .iter()
                    .filter(|&&i| {
                        div.and_then(|c| table.rows[i].get(c)).map(String::as_str) == Some("true")
                    })
                    .count();
                let not_ok = idx
                    .iter()
                    .filter(|&&i| {
                        reason
                            .and_then(|c| table.rows[i].get(c))
                            .is_some_and(|s| !s.is_empty())
                    })
                    .count();
                let mut metrics = BTreeMap::new();
                for m in METRICS {
                    let all = table.numbers(m);
                    let mut v: Vec<f64> = idx
                        .iter()
                        .map(|&i| all[i])
                        .filter(|x| x.is_finite())
                        .collect();
                    v.sort_by(f64::total_cmp);
                    metrics.insert(
                        m.to_string(),
                        MetricStats {
                            p5: percentile(&v, 5.0),
                            p50: percentile(&v, 50.0),
                            p95: percentile(&v, 95.0),
                            max: v.last().copied().unwrap_or(f64::NAN),
                            count: v.len(),
                        },
                    );
                }
                let runs = idx.len();
                let fraction = |k: usize| k as f64 / runs.max(1) as f64;
                let mut by_kind: BTreeMap<String, usize> = BTreeMap::new();
                for &i in &idx {
                    let cell = kinds.and_then(|c| table.rows[i].get(c));
                    for k in cell.into_iter().flat_map(|c| c.split(';')) {
                        if !k.is_empty() {
                            *by_kind.entry(k.to_string()).or_default() += 1;
                        }
                    }
                }
                let stats = LawStats {
                    runs,
                    fraction_stable: fraction(runs - not_ok),
                    diverged,
                    failed: not_ok - diverged,
                    fraction_warned: fraction(idx.iter().filter(|&&i| warned[i] > 0.0).count()),
                    warning_kinds: by_kind.into_iter().map(|(k, c)| (k, fraction(c))).collect(),
                    metrics,
                };
                (law, stats)
            })
            .collect();
        Self {
            rows: table.rows.len(),
            laws,
        }
    }

    /// The JSON text (laws as an object in runs.csv order).
    pub fn to_json(&self) -> String {
        let mut laws = serde_json::Map::new();
        for (l, s) in &self.laws {
            laws.insert(l.clone(), serde_json::to_value(s).unwrap_or_default());
        }
        let v = serde_json::json!({ "rows": self.rows, "laws": laws });
        serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
    }
}
