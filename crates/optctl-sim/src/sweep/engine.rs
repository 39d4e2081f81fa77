//! Running a sweep: every (run, law) pair is one closed loop, built from the base scenario
//! with the run's values set, simulated without a log (the metrics and the diagnosis'
//! checks are accumulated sample by sample), and reduced to a [`RunRow`] whose warnings
//! are those `optctl simulate` gives for the same scenario: the load warnings of its
//! models, the linear analysis before the run and the checks of its samples
//! ([`crate::diagnosis`]). Pairs run in parallel on a rayon pool; each
//! run's random streams (the design's draws and the `noise` / `disturbance` seeds) derive
//! from (sweep seed, run index) alone, so rows do not depend on the number of jobs or the
//! sharding. The base scenario's models are built once and shared (a URDF is read once);
//! a run with a varied plant applies its changes to the shared, unmodified URDF model.
//! `controller.model` inherits from the base scenario's plant before the run's values are
//! set, so a `plant.` key changes the plant only.
//! A run that cannot be built or diverges is a row with its reason.

use std::collections::HashMap;
use std::panic::AssertUnwindSafe;
use std::path::Path;
use std::sync::Arc;

use optctl_dyn::{Model, UrdfOptions};
use rayon::prelude::*;

use super::design::{design, run_seed};
use super::metrics::{Accumulator, Metrics};
use super::spec::{Segment, Sweep, set_path};
use crate::diagnosis::{begin, model_warning_kind, simulate_diagnosed};
use crate::error::SimError;
use crate::scenario::{BuiltModel, ModelSpec, Models, Prepared, Scenario, inherit_table};
use crate::simulate::{LogRow, SimResult, integrate};

/// One row of `runs.csv`: a run under one law.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// Run index (0-based, over the whole sweep).
    pub run: usize,
    /// The law.
    pub law: String,
    /// The varied values, one per `[[vary]]` entry.
    pub values: Vec<toml::Value>,
    /// The metrics (NaN when the run failed or diverged).
    pub metrics: Metrics,
    /// Number of warnings of the run, as `optctl simulate` gives them: loading its models
    /// ([`crate::diagnosis::model_warning_kind`]), the stability analysis before the run
    /// and the checks of its samples (for a run that failed or diverged, those found
    /// before it stopped).
    pub warnings: usize,
    /// The distinct kinds of those warnings ([`crate::diagnosis::Warning::kind`]), sorted.
    pub warning_kinds: Vec<String>,
    /// The run stopped as diverged (a non-finite or blown-up state, singular M(q), step
    /// failure).
    pub diverged: bool,
    /// Why the run failed or diverged (empty when it finished).
    pub reason: String,
    /// max_i |q_i - q_r,i| downsampled ([`super::metrics::TRACE_POINTS`]).
    pub trace: Vec<f64>,
}

/// The sweep with its design and shared models, ready to run.
pub struct Engine {
    sweep: Sweep,
    design: Vec<Vec<toml::Value>>,
    base_models: Option<Models>,
    base_scenario: Option<Scenario>,
    /// Unmodified URDF models by (path, mimic, strict).
    raw: HashMap<String, Arc<Model>>,
    /// Whether a key under `plant.` is varied.
    varies_plant: bool,
}

fn table_to_scenario(t: toml::Table) -> Result<Scenario, String> {
    toml::Value::Table(t)
        .try_into::<Scenario>()
        .map_err(|e| e.to_string().trim_end().to_string())
}

fn raw_key(u: &crate::scenario::UrdfSpec, base: &Path) -> String {
    format!(
        "{}|{:?}|{}",
        base.join(&u.urdf).display(),
        u.mimic,
        u.strict
    )
}

impl Engine {
    /// Builds the design and the base scenario's models (once).
    pub fn new(sweep: Sweep) -> Self {
        let design = design(&sweep);
        let varies_plant = sweep
            .vary
            .iter()
            .any(|v| matches!(v.path.first(), Some(Segment::Key(k)) if k == "plant"));
        let mut base = sweep.base.clone();
        inherit_table(&mut base);
        let base_scenario = table_to_scenario(base).ok();
        let base_models = base_scenario
            .as_ref()
            .and_then(|s| s.build_models(&sweep.base_dir).ok());
        let mut raw = HashMap::new();
        if let Some(s) = &base_scenario {
            for spec in [Some(&s.plant), s.controller.model()].into_iter().flatten() {
                if let ModelSpec::Urdf(u) = spec {
                    let opts = UrdfOptions::default()
                        .mimic(u.mimic.into())
                        .strict(u.strict);
                    if let Ok(m) = Model::from_urdf_file_with(sweep.base_dir.join(&u.urdf), &opts) {
                        raw.insert(raw_key(u, &sweep.base_dir), Arc::new(m));
                    }
                }
            }
        }
        Self {
            sweep,
            design,
            base_models,
            base_scenario,
            raw,
            varies_plant,
        }
    }

    /// The base scenario's duration \[s\] (of the trace times), NaN when it does not parse.
    pub fn base_duration(&self) -> f64 {
        self.base_scenario.as_ref().map_or(f64::NAN, |s| s.duration)
    }

    /// The sweep.
    pub fn sweep(&self) -> &Sweep {
        &self.sweep
    }

    /// Number of runs (perturbed scenarios; each runs under every law).
    pub fn runs(&self) -> usize {
        self.design.len()
    }

    /// The (run, law) pairs of shard `i` of `n` (contiguous slices of the runs), in
    /// row order.
    pub fn pairs(&self, shard: (usize, usize)) -> Vec<(usize, usize)> {
        let (i, n) = shard;
        let total = self.runs();
        let (lo, hi) = (i * total / n.max(1), (i + 1) * total / n.max(1));
        (lo..hi)
            .flat_map(|r| (0..self.sweep.laws.len()).map(move |l| (r, l)))
            .collect()
    }

    /// Runs `pairs` on `jobs` threads; `tick` is called after each pair.
    pub fn run(
        &self,
        pairs: &[(usize, usize)],
        jobs: usize,
        tick: &(dyn Fn() + Sync),
    ) -> Result<Vec<RunRow>, SimError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| SimError::Config(format!("thread pool: {e}")))?;
        Ok(pool.install(|| {
            pairs
                .par_iter()
                .map(|&(r, l)| {
                    let row = self.row(r, l);
                    tick();
                    row
                })
                .collect()
        }))
    }

    /// The scenario of run `run` under law `law` (index into `laws`).
    pub fn scenario(&self, run: usize, law: usize) -> Result<Scenario, String> {
        let mut t = self.sweep.base.clone();
        let law_name = &self.sweep.laws[law];
        let adaptive_law = matches!(law_name.as_str(), "adaptive" | "slotine-li");
        let ctrl = t
            .entry("controller")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let toml::Value::Table(ctrl) = ctrl else {
            return Err("controller: not a table".into());
        };
        if self.varies_plant && !ctrl.contains_key("model") {
            // The controller keeps the base plant as its model.
            if let Some(p) = self.sweep.base.get("plant") {
                ctrl.insert("model".into(), p.clone());
            }
        }
        ctrl.insert("law".into(), toml::Value::String(law_name.clone()));
        if !adaptive_law {
            for k in ["unknown", "k_theta", "thetahat0"] {
                ctrl.remove(k);
            }
        } else if !ctrl.contains_key("unknown") {
            return Err(format!(
                "law \"{law_name}\" needs controller.unknown and controller.k_theta in the base \
                 scenario"
            ));
        }
        // `controller.model` inherits from the base plant, before any `plant.` key is set.
        inherit_table(&mut t);
        let seed = (run_seed(self.sweep.seed, run as u64) >> 1) as i64;
        for section in ["noise", "disturbance"] {
            if let Some(toml::Value::Table(s)) = t.get_mut(section) {
                s.insert("seed".into(), toml::Value::Integer(seed));
            }
        }
        for (v, value) in self.sweep.vary.iter().zip(&self.design[run]) {
            set_path(&mut t, &v.path, value.clone()).map_err(|e| format!("{}: {e}", v.key))?;
        }
        table_to_scenario(t)
    }

    /// A model of the run: shared when its section is the base's, else the shared URDF
    /// model with the section's changes applied.
    fn model(&self, spec: &ModelSpec) -> Result<BuiltModel, String> {
        if let (Some(s), Some(m)) = (&self.base_scenario, &self.base_models) {
            if spec == &s.plant {
                return Ok(m.plant.clone());
            }
            if Some(spec) == s.controller.model() {
                return Ok(m.controller.clone());
            }
        }
        let dir = &self.sweep.base_dir;
        match spec {
            ModelSpec::Urdf(u) => match self.raw.get(&raw_key(u, dir)) {
                Some(raw) => u.build_from(raw).map_err(|e| e.under("plant").to_string()),
                None => spec.build(dir).map_err(|e| e.to_string()),
            },
            ModelSpec::PaperTwoLink(_) => spec.build(dir).map_err(|e| e.to_string()),
        }
    }

    /// The prepared closed loop of a pair.
    pub fn prepare(&self, run: usize, law: usize) -> Result<Prepared, String> {
        Ok(self.prepare_all(run, law)?.2)
    }

    /// The scenario, models and prepared closed loop of a pair.
    pub(crate) fn prepare_all(
        &self,
        run: usize,
        law: usize,
    ) -> Result<(Scenario, Models, Prepared), String> {
        let s = self.scenario(run, law)?;
        let plant = self.model(&s.plant)?;
        let controller = match s.controller.model() {
            Some(c) => self.model(c)?,
            None => plant.clone(),
        };
        let models = Models { plant, controller };
        let p = s
            .prepare_with(&models, &self.sweep.base_dir, "sweep")
            .map_err(|e| e.to_string())?;
        Ok((s, models, p))
    }

    /// The row of run `run` under law `law` (index into `laws`), on the calling thread:
    /// built, simulated without a log, reduced to its metrics; a failure, divergence or
    /// panic is the row's reason.
    pub fn row(&self, run: usize, law: usize) -> RunRow {
        let mut row = RunRow {
            run,
            law: self.sweep.laws[law].clone(),
            values: self.design[run].clone(),
            metrics: Metrics::failed(),
            warnings: 0,
            warning_kinds: Vec::new(),
            diverged: false,
            reason: String::new(),
            trace: Vec::new(),
        };
        let mut kinds = Vec::new();
        let out = std::panic::catch_unwind(AssertUnwindSafe(|| {
            self.simulate_pair(run, law, &mut kinds)
        }));
        row.warnings = kinds.len();
        kinds.sort_unstable();
        kinds.dedup();
        row.warning_kinds = kinds;
        match out {
            Ok(Ok((m, trace))) => {
                row.metrics = m;
                row.trace = trace;
            }
            Ok(Err((reason, diverged))) => {
                row.reason = reason;
                row.diverged = diverged;
            }
            Err(_) => row.reason = "the run panicked".into(),
        }
        row
    }

    /// The metrics and trace of a pair; the kinds of its warnings are pushed to `kinds`
    /// as they are found (one entry per warning).
    fn simulate_pair(
        &self,
        run: usize,
        law: usize,
        kinds: &mut Vec<String>,
    ) -> Result<(Metrics, Vec<f64>), (String, bool)> {
        let (s, models, mut p) = self.prepare_all(run, law).map_err(|e| (e, false))?;
        kinds.extend(p.warnings.iter().map(|w| model_warning_kind(w).to_string()));
        let failed = |e: SimError| {
            let diverged = !matches!(
                e,
                SimError::Config(_) | SimError::Scenario { .. } | SimError::Io { .. }
            );
            (e.to_string(), diverged)
        };
        let (stability, mut after) = begin(&s, &models, &p, false).map_err(failed)?;
        kinds.extend(stability.warnings.into_iter().map(|w| w.kind));
        let mut acc = Accumulator::new(p.options.t_end, self.sweep.settle_band);
        let end = integrate(
            &mut p.closed_loop,
            &p.x0,
            &p.options,
            None,
            &mut |r: LogRow| {
                acc.push(&r);
                after.push(&r);
            },
        )
        .map_err(failed)?;
        kinds.extend(after.finish().into_iter().map(|w| w.kind));
        let cl = &p.closed_loop;
        let j = end.x[cl.cost_offset()];
        let th_err = if p.adaptive {
            let o = cl.theta_offset();
            let th = &end.x[o..o + cl.num_adapted()];
            th.iter()
                .zip(cl.theta_true())
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        } else {
            f64::NAN
        };
        let m = acc.finish(j, th_err);
        let trace = std::mem::take(&mut acc.trace);
        Ok((m, trace))
    }

    /// A pair again with its full log and its diagnosis (for `keep`), as `optctl
    /// simulate` runs it: the same closed loop, so the same numbers and warnings as its
    /// row.
    pub fn rerun_with_log(&self, run: usize, law: usize) -> Result<(Prepared, SimResult), String> {
        let (s, models, mut p) = self.prepare_all(run, law)?;
        let (r, _) =
            simulate_diagnosed(&s, &models, &mut p, None, |_| {}).map_err(|e| e.to_string())?;
        Ok((p, r))
    }
}
