//! The sweep file: a base scenario (`base = "file.toml"` relative to the sweep file, or an
//! inline `[base]` table), `[[vary]]` entries (`key`, and `values` or one of `uniform`,
//! `normal`, `lognormal`), `sampling`, `samples`, `seed`, `laws`, `keep`, `keep_metric`
//! and `settle_band`; and the key paths (`plant.payload[0].mass`,
//! `plant.scale."panda_link7.m"`, `integrator.control_rate`) that set one value of the
//! scenario's TOML.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::SimError;

/// How the runs are drawn from the `[[vary]]` entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Every combination of the `values` lists (the last entry varies fastest).
    #[default]
    Grid,
    /// `samples` independent draws.
    Random,
    /// `samples` draws, stratified in each entry (McKay, Beckman & Conover 1979).
    LatinHypercube,
}

/// One `[[vary]]` entry as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VarySpec {
    /// Path into the scenario.
    pub key: String,
    /// Listed values (grid; random and latin-hypercube pick among them).
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// `[a, b]`: uniform on [a, b).
    #[serde(default)]
    pub uniform: Option<[f64; 2]>,
    /// `[mu, sigma]`: normal.
    #[serde(default)]
    pub normal: Option<[f64; 2]>,
    /// `[mu, sigma]`: exp of a normal.
    #[serde(default)]
    pub lognormal: Option<[f64; 2]>,
}

/// Where a varied value comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// One of these values.
    Values(Vec<toml::Value>),
    /// Uniform on [a, b).
    Uniform(f64, f64),
    /// Normal (mu, sigma).
    Normal(f64, f64),
    /// Lognormal (mu, sigma of the logarithm).
    Lognormal(f64, f64),
}

/// A checked `[[vary]]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key as written (a column of runs.csv).
    pub key: String,
    /// The parsed path.
    pub path: Vec<Segment>,
    /// Values or distribution.
    pub source: Source,
}

/// Which runs keep their full log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// None.
    None,
    /// Every run.
    All,
    /// The K runs with the largest `keep_metric`.
    Worst(usize),
}

/// A sweep file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    base: toml::Value,
    #[serde(default)]
    vary: Vec<VarySpec>,
    #[serde(default)]
    sampling: Sampling,
    #[serde(default)]
    samples: Option<usize>,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    laws: Option<Vec<String>>,
    #[serde(default)]
    keep: Option<String>,
    #[serde(default)]
    keep_metric: Option<String>,
    #[serde(default)]
    settle_band: Option<f64>,
}

/// A checked sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The base scenario as a TOML table.
    pub base: toml::Table,
    /// Folder the base scenario's relative paths resolve against.
    pub base_dir: PathBuf,
    /// The varied entries.
    pub vary: Vec<Vary>,
    /// Sampling scheme.
    pub sampling: Sampling,
    /// Number of samples (random, latin-hypercube).
    pub samples: usize,
    /// Seed of every random stream of the sweep.
    pub seed: u64,
    /// The laws each perturbed scenario runs under (the base scenario's when absent).
    pub laws: Vec<String>,
    /// Runs whose full log is kept.
    pub keep: Keep,
    /// The metric `keep = "worst:K"` ranks by.
    pub keep_metric: String,
    /// Settling band of the settle time \[rad or m\] (max over joints of |q - q_r|).
    pub settle_band: f64,
}

/// Laws a sweep may name.
pub const LAWS: [&str; 6] = [
    "optimal",
    "adaptive",
    "pd-plus",
    "computed-torque-lqr",
    "computed-torque-lqr-scaled",
    "slotine-li",
];

/// Metrics `keep_metric` may name (columns of runs.csv).
pub const METRICS: [&str; 5] = [
    "rms_tracking_error",
    "max_abs_tau",
    "J",
    "settle_time",
    "thetahat_error",
];

fn bad(file: &str, reason: impl Into<String>) -> SimError {
    SimError::Scenario {
        file: file.into(),
        reason: reason.into(),
    }
}

impl Sweep {
    /// Reads a sweep file; `base = "x.toml"` resolves against its folder.
    pub fn from_file(path: &Path) -> Result<Self, SimError> {
        let text = std::fs::read_to_string(path).map_err(|source| SimError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, &path.display().to_string(), &dir)
    }

    /// Parses sweep text; `file` names it in errors, `dir` is its folder.
    pub fn parse(text: &str, file: &str, dir: &Path) -> Result<Self, SimError> {
        let f: SweepFile =
            toml::from_str(text).map_err(|e| bad(file, e.to_string().trim_end().to_string()))?;
        let (base, base_dir) = match f.base {
            toml::Value::Table(t) => (t, dir.to_path_buf()),
            toml::Value::String(p) => {
                let path = dir.join(&p);
                let t = std::fs::read_to_string(&path).map_err(|source| SimError::Io {
                    path: path.display().to_string(),
                    source,
                })?;
                let table: toml::Table = toml::from_str(&t)
                    .map_err(|e| bad(&path.display().to_string(), e.to_string()))?;
                (
                    table,
                    path.parent().map(Path::to_path_buf).unwrap_or_default(),
                )
            }
            _ => return Err(bad(file, "base: a file name or a table")),
        };
        let mut vary = Vec::new();
        for (i, v) in f.vary.iter().enumerate() {
            let at = |r: String| bad(file, format!("vary[{i}] (key '{}'): {r}", v.key));
            let path = parse_key(&v.key).map_err(at)?;
            let given = [
                v.values.is_some(),
                v.uniform.is_some(),
                v.normal.is_some(),
                v.lognormal.is_some(),
            ];
            if given.iter().filter(|g| **g).count() != 1 {
                return Err(at(
                    "give exactly one of values, uniform, normal, lognormal".into()
                ));
            }
            let source = if let Some(vals) = &v.values {
                if vals.is_empty() {
                    return Err(at("values is empty".into()));
                }
                Source::Values(vals.clone())
            } else if let Some([a, b]) = v.uniform {
                if !(a.is_finite() && b.is_finite() && a <= b) {
                    return Err(at("uniform = [a, b] needs finite a <= b".into()));
                }
                Source::Uniform(a, b)
            } else {
                let (mu, sigma, logn) = match (v.normal, v.lognormal) {
                    (Some([m, s]), _) => (m, s, false),
                    (_, Some([m, s])) => (m, s, true),
                    _ => return Err(at("no distribution".into())),
                };
                if !(mu.is_finite() && sigma.is_finite() && sigma >= 0.0) {
                    return Err(at("[mu, sigma] needs finite mu and sigma >= 0".into()));
                }
                if logn {
                    Source::Lognormal(mu, sigma)
                } else {
                    Source::Normal(mu, sigma)
                }
            };
            if f.sampling == Sampling::Grid && !matches!(source, Source::Values(_)) {
                return Err(at("sampling = \"grid\" needs values".into()));
            }
            vary.push(Vary {
                key: v.key.clone(),
                path,
                source,
            });
        }
        let samples = match (f.sampling, f.samples) {
            (Sampling::Grid, None) => 0,
            (Sampling::Grid, Some(_)) => {
                return Err(bad(file, "samples: not with sampling = \"grid\""));
            }
            (_, Some(n)) if n > 0 => n,
            _ => {
                return Err(bad(
                    file,
                    "samples: random and latin-hypercube need samples >= 1",
                ));
            }
        };
        let laws = match f.laws {
            Some(l) if l.is_empty() => return Err(bad(file, "laws: empty list")),
            Some(l) => l,
            None => vec![
                base.get("controller")
                    .and_then(|c| c.get("law"))
                    .and_then(|l| l.as_str())
                    .unwrap_or("optimal")
                    .to_string(),
            ],
        };
        if let Some(l) = laws.iter().find(|l| !LAWS.contains(&l.as_str())) {
            return Err(bad(
                file,
                format!("laws: unknown law '{l}' (one of {})", LAWS.join(", ")),
            ));
        }
        let keep = match f.keep.as_deref() {
            None | Some("none") => Keep::None,
            Some("all") => Keep::All,
            Some(k) => match k.strip_prefix("worst:").map(str::parse::<usize>) {
                Some(Ok(n)) => Keep::Worst(n),
                _ => {
                    return Err(bad(
                        file,
                        format!("keep: '{k}' is not \"none\", \"all\" or \"worst:K\""),
                    ));
                }
            },
        };
        let keep_metric = f.keep_metric.unwrap_or_else(|| "rms_tracking_error".into());
        if !METRICS.contains(&keep_metric.as_str()) {
            return Err(bad(
                file,
                format!(
                    "keep_metric: '{keep_metric}' is not one of {}",
                    METRICS.join(", ")
                ),
            ));
        }
        let settle_band = f.settle_band.unwrap_or(0.01);
        if !(settle_band > 0.0 && settle_band.is_finite()) {
            return Err(bad(file, "settle_band: must be positive"));
        }
        Ok(Self {
            base,
            base_dir,
            vary,
            sampling: f.sampling,
            samples,
            seed: f.seed,
            laws,
            keep,
            keep_metric,
            settle_band,
        })
    }
}

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    /// `name` or `"quoted.name"`.
    Key(String),
    /// `[k]`.
    Index(usize),
}

/// Parses `a.b[0]."c.d"` into its segments.
pub fn parse_key(key: &str) -> Result<Vec<Segment>, String> {
    let mut out = Vec::new();
    let mut chars = key.chars().peekable();
    let mut expect_key = true;
    while let Some(&c) = chars.peek() {
        match c {
            '"' => {
                chars.next();
                let s: String = chars.by_ref().take_while(|c| *c != '"').collect();
                out.push(Segment::Key(s));
                expect_key = false;
            }
            '.' => {
                chars.next();
                expect_key = true;
            }
            '[' => {
                chars.next();
                let s: String = chars.by_ref().take_while(|c| *c != ']').collect();
                let k = s
                    .trim()
                    .parse()
                    .map_err(|_| format!("'[{s}]' is not an array index"))?;
                out.push(Segment::Index(k));
                expect_key = false;
            }
            _ => {
                if !expect_key {
                    return Err(format!("a '.' is missing before '{c}'"));
                }
                let mut s = String::new();
                while let Some(&c) = chars.peek() {
                    if c == '.' || c == '[' {
                        break;
                    }
                    s.push(c);
                    chars.next();
                }
                out.push(Segment::Key(s.trim().to_string()));
                expect_key = false;
            }
        }
    }
    if out.is_empty()
        || out
            .iter()
            .any(|s| matches!(s, Segment::Key(k) if k.is_empty()))
    {
        return Err("empty key".into());
    }
    Ok(out)
}

/// Sets `value` at `path` in `table`, creating missing tables (an array index must exist).
pub fn set_path(
    table: &mut toml::Table,
    path: &[Segment],
    value: toml::Value,
) -> Result<(), String> {
    let Some((Segment::Key(first), rest)) = path.split_first() else {
        return Err("a key path starts with a name".into());
    };
    if rest.is_empty() {
        table.insert(first.clone(), value);
        return Ok(());
    }
    let entry = table
        .entry(first.clone())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    set_in(entry, rest, value, first)
}

fn set_in(
    at: &mut toml::Value,
    path: &[Segment],
    value: toml::Value,
    name: &str,
) -> Result<(), String> {
    let Some((seg, rest)) = path.split_first() else {
        *at = value;
        return Ok(());
    };
    match (seg, at) {
        (Segment::Key(k), toml::Value::Table(t)) => {
            if rest.is_empty() {
                t.insert(k.clone(), value);
                return Ok(());
            }
            let e = t
                .entry(k.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            set_in(e, rest, value, k)
        }
        (Segment::Index(i), toml::Value::Array(a)) => {
            let len = a.len();
            let e = a
                .get_mut(*i)
                .ok_or_else(|| format!("{name}[{i}]: the array has {len} entries"))?;
            set_in(e, rest, value, name)
        }
        (Segment::Key(k), _) => Err(format!("'{name}' is not a table (looking for '{k}')")),
        (Segment::Index(i), _) => Err(format!("'{name}' is not an array (looking for [{i}])")),
    }
}
