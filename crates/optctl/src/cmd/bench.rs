//! `optctl bench [URDF] [--strict] [--json] [--samples N] [--scenario | --scenario-file
//! FILE] [--runs N] [--compare-mimic]`: timings of the rigid-body algorithms, the regressors and the control laws
//! on a URDF robot (median ns per call over batches), and the wall time of a closed loop:
//! the paper's Fig. 3 (`--scenario`) or a scenario file as written (`--scenario-file`),
//! with the simulate time per right-hand-side evaluation.
//!
//! Method (the same as the Pinocchio harness in `docs/performance.md`): 1000 seeded random
//! states (q uniform within the joint limits, or [-pi, pi] without finite limits; qd, qdd
//! uniform in [-2, 2]) are cycled; each algorithm is timed in batches of 1000 calls, the
//! batches of the different algorithms interleaved so that slow phases of a noisy machine
//! hit all of them alike, after a warm-up. Reported: the median over batches of the mean
//! ns per call (and the minimum).

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use crate::cmd::model_args::{MimicArg, ModelArgs};
use nalgebra::DMatrix;
use optctl::rng::{Rng64, SplitMix64};
use optctl_core::synthesize;
use optctl_ctrl::{AdaptiveLaw, ControlInput, ControlOutput, Controller, OptimalLaw, RefSample};
use optctl_dyn::algorithms::{
    coriolis_matrix, crba, forward_dynamics, gravity, mass_matrix_derivative, rnea,
};
use optctl_dyn::regressor::{regressor_paper, regressor_slotine_li, regressor_standard};
use optctl_dyn::{LinearInParameters, ModelWarning, UrdfDynamics};
use optctl_sim::{Integrator, PAPER_FIG3, Scenario, simulate};
use serde_json::{Map, Value, json};

use crate::output::write_warnings;

use crate::cmd::simulate::classify;
use crate::error::CliError;
use crate::output::{json_text, write_stdout};

/// Arguments of `optctl bench`.
#[derive(Args, Debug)]
#[command(after_help = "Example:\n  optctl bench fixtures/panda_arm.urdf --json")]
pub struct BenchArgs {
    /// URDF file of the robot to time (fixed base). Optional with --scenario or
    /// --scenario-file.
    #[arg(required_unless_present_any = ["scenario", "scenario_file"])]
    pub urdf: Option<PathBuf>,
    /// Print `{"robot", "dof", "samples", "load_ms", "ns_per_call": {name: ns}}` (and, with
    /// --scenario, `"scenario": {...}`) as JSON.
    #[arg(long)]
    pub json: bool,
    /// Timed calls per algorithm (in batches of up to 1000).
    #[arg(long, default_value_t = 100_000)]
    pub samples: usize,
    /// Also time the paper's Fig. 3 closed loop (10 s, Dormand-Prince at rtol 1e-9):
    /// parse, prepare and simulate, wall time.
    #[arg(long)]
    pub scenario: bool,
    /// Time this scenario file's closed loop with its own settings (duration, integrator,
    /// log rate): parse, prepare and simulate, wall time, as `"scenario": {...}`.
    #[arg(long, value_name = "FILE", conflicts_with = "scenario")]
    pub scenario_file: Option<PathBuf>,
    /// Runs of the closed loop (the median is reported).
    #[arg(long, default_value_t = 7)]
    pub runs: usize,
    /// Time a robot with mimic joints coupled and in `independent` mode in one process:
    /// the same motions in both, the batches of the two modes interleaved. Prints both
    /// times and their ratio (JSON: `ns_per_call` coupled, `ns_per_call_independent`,
    /// `ratio` = coupled / independent).
    #[arg(long, requires = "urdf", conflicts_with_all = ["mimic", "scenario", "scenario_file"])]
    pub compare_mimic: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Number of distinct random states cycled through.
const NSTATES: usize = 1000;
/// Calls per timed batch.
const BATCH: usize = 1000;
/// Warm-up calls per algorithm (at most the number of samples).
const WARMUP: usize = 10_000;

/// The timed algorithms, in output order.
pub const NAMES: [&str; 11] = [
    "rnea",
    "crba",
    "coriolis",
    "gravity",
    "mdot",
    "forward_dynamics",
    "regressor",
    "regressor_slotine_li",
    "psi",
    "optimal_step",
    "adaptive_step",
];

/// `len` vectors of `n` numbers each, one after the other in one buffer: consecutive
/// states are consecutive in memory whatever the allocator does, so every robot and both
/// modes of `--compare-mimic` read their inputs with the same access pattern (a
/// `Vec<Vec<f64>>` drawn state by state interleaves its vectors with the other inputs'
/// allocations; timed after other algorithms had evicted them, the strided reads cost the
/// coupled panda's `gravity` about a third more than the independent one's contiguous
/// inputs).
struct Samples {
    n: usize,
    data: Vec<f64>,
}

impl Samples {
    fn new(n: usize) -> Self {
        Samples {
            n,
            data: Vec::with_capacity(n * NSTATES),
        }
    }
    fn push(&mut self, x: &[f64]) {
        debug_assert_eq!(x.len(), self.n);
        self.data.extend_from_slice(x);
    }
    fn len(&self) -> usize {
        self.data.len() / self.n.max(1)
    }
    fn iter(&self) -> impl Iterator<Item = &[f64]> {
        (0..self.len()).map(|k| &self[k])
    }
    /// `f` applied to every vector.
    fn map(&self, n: usize, f: impl Fn(&[f64]) -> Vec<f64>) -> Samples {
        let mut out = Samples::new(n);
        for x in self.iter() {
            out.push(&f(x));
        }
        out
    }
}

impl std::ops::Index<usize> for Samples {
    type Output = [f64];
    fn index(&self, k: usize) -> &[f64] {
        &self.data[k * self.n..(k + 1) * self.n]
    }
}

/// The random inputs, one entry per state.
struct States {
    q: Samples,
    qd: Samples,
    qdd: Samples,
    /// `rnea(q, qd, qdd)`, the input of forward dynamics.
    tau: Samples,
    /// A second velocity and acceleration (Slotine-Li `v, a`; paper `a, z`).
    v: Samples,
    a: Samples,
    /// Reference samples of the control laws (built from [`States::reference`]).
    r: Vec<RefSample>,
}

impl States {
    fn new(n: usize) -> Self {
        States {
            q: Samples::new(n),
            qd: Samples::new(n),
            qdd: Samples::new(n),
            tau: Samples::new(n),
            v: Samples::new(n),
            a: Samples::new(n),
            r: Vec::new(),
        }
    }
    /// The reference samples from their positions, velocities and accelerations, each
    /// array allocated in one pass (the same allocation pattern for every model).
    fn reference(q: &Samples, qd: &Samples, qdd: &Samples) -> Vec<RefSample> {
        let (q, qd, qdd): (Vec<_>, Vec<_>, Vec<_>) = (
            q.iter().map(<[f64]>::to_vec).collect(),
            qd.iter().map(<[f64]>::to_vec).collect(),
            qdd.iter().map(<[f64]>::to_vec).collect(),
        );
        q.into_iter()
            .zip(qd)
            .zip(qdd)
            .map(|((q, qd), qdd)| RefSample { q, qd, qdd })
            .collect()
    }
}

fn states(dynamics: &mut UrdfDynamics) -> States {
    let n = dynamics.model().dof();
    let bounds: Vec<(f64, f64)> = dynamics
        .model()
        .all_limits()
        .iter()
        .map(|l| {
            let ok = l.lower.is_finite()
                && l.upper.is_finite()
                && l.lower.abs() < 1e10
                && l.upper.abs() < 1e10
                && l.upper > l.lower;
            if ok {
                (l.lower, l.upper)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            }
        })
        .collect();
    // Seeded, so every run times the same states.
    let mut rng = SplitMix64::new(12345);
    let mut s = States::new(n);
    let (mut rq, mut rqd, mut rqdd) = (Samples::new(n), Samples::new(n), Samples::new(n));
    for _ in 0..NSTATES {
        let q: Vec<f64> = bounds.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
        let qd = rng.vector(n, -2.0, 2.0);
        let qdd = rng.vector(n, -2.0, 2.0);
        let (model, data) = dynamics.parts_mut();
        s.tau.push(rnea(model, data, &q, &qd, &qdd));
        let r: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.5, 0.5)).collect();
        rq.push(&r);
        rqd.push(&rng.vector(n, -2.0, 2.0));
        rqdd.push(&rng.vector(n, -2.0, 2.0));
        s.v.push(&rng.vector(n, -2.0, 2.0));
        s.a.push(&rng.vector(n, -2.0, 2.0));
        s.q.push(&q);
        s.qd.push(&qd);
        s.qdd.push(&qdd);
    }
    s.r = States::reference(&rq, &rqd, &rqdd);
    s
}

/// Runs `len` calls of one algorithm on the states `k, k + 1, ...` (cyclic).
trait Batch {
    fn run(&mut self, k: &mut usize, len: usize);
}

/// An algorithm as a closure of the state index; the loop over a batch is monomorphic, so
/// the only dynamic dispatch is once per batch.
struct Alg<F: FnMut(usize)>(F);

impl<F: FnMut(usize)> Batch for Alg<F> {
    #[inline(never)]
    fn run(&mut self, k: &mut usize, len: usize) {
        let mut kk = *k;
        for _ in 0..len {
            (self.0)(kk);
            kk += 1;
            if kk == NSTATES {
                kk = 0;
            }
        }
        *k = kk;
    }
}

/// Median and minimum over batches of the mean ns per call.
#[derive(Debug, Clone, Copy)]
struct Stat {
    median: f64,
    min: f64,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len();
    if m == 0 {
        f64::NAN
    } else if m % 2 == 1 {
        v[m / 2]
    } else {
        0.5 * (v[m / 2 - 1] + v[m / 2])
    }
}

/// Times the algorithms with interleaved batches: batch b runs algorithm 0, 1, ... in turn
/// (with `swap_pairs`, in odd rounds 1, 0, 3, 2, ...: the two members of each pair take
/// turns going first).
fn time_interleaved(
    algs: &mut [Box<dyn Batch + '_>],
    samples: usize,
    swap_pairs: bool,
) -> Vec<Stat> {
    let batch = samples.clamp(1, BATCH);
    let nbatch = samples.div_ceil(batch).max(1);
    let warm = samples.clamp(1, WARMUP);
    let mut k = vec![0usize; algs.len()];
    for (a, alg) in algs.iter_mut().enumerate() {
        alg.run(&mut k[a], warm);
    }
    let mut per_call = vec![Vec::with_capacity(nbatch); algs.len()];
    let len = algs.len();
    for round in 0..nbatch {
        for slot in 0..len {
            let a = if swap_pairs && round % 2 == 1 && (slot ^ 1) < len {
                slot ^ 1
            } else {
                slot
            };
            let t0 = Instant::now();
            algs[a].run(&mut k[a], batch);
            let dt = t0.elapsed();
            per_call[a].push(dt.as_secs_f64() * 1e9 / batch as f64);
        }
    }
    per_call
        .into_iter()
        .map(|mut v| Stat {
            min: v.iter().copied().fold(f64::INFINITY, f64::min),
            median: median(&mut v),
        })
        .collect()
}

/// The weights of the law steps on an n-joint robot: `Q = diag(10 I, 1000 I)`,
/// `R = 0.1 I` (so `T11 = I`, the scalar case the adaptive law needs).
pub fn bench_weights(n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let q = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i == j, i < n) {
        (true, true) => 10.0,
        (true, false) => 1000.0,
        _ => 0.0,
    });
    (q, DMatrix::identity(n, n) * 0.1)
}

/// The robot timings: names of [`NAMES`] with their statistics.
/// Loads of the URDF timed for `load_ms` (the fastest is reported).
const LOADS: usize = 5;

/// The fastest of [`LOADS`] loads of `urdf` (read, parse, build, check) in ms, and the model.
fn timed_load(urdf: &Path, options: &ModelArgs) -> Result<(f64, optctl_dyn::Model), CliError> {
    let mut best = f64::INFINITY;
    let mut model = None;
    let model_options = options.options();
    for _ in 0..LOADS {
        let t0 = Instant::now();
        let m = optctl_dyn::Model::from_urdf_file_with(urdf, &model_options)
            .map_err(|e| CliError::input(e.to_string()))?;
        best = best.min(t0.elapsed().as_secs_f64() * 1e3);
        model = Some(m);
    }
    let model = model.expect("LOADS > 0");
    crate::output::write_warnings(model.warnings());
    Ok((best, model))
}

/// The timed load of `urdf` as dynamics (a robot without moving joints is bad input).
fn load_robot(urdf: &Path, options: &ModelArgs) -> Result<(UrdfDynamics, f64), CliError> {
    let (load_ms, model) = timed_load(urdf, options)?;
    if model.dof() == 0 {
        return Err(CliError::input(format!(
            "{}: the robot has no moving joints",
            urdf.display()
        )));
    }
    Ok((UrdfDynamics::new(model), load_ms))
}

fn bench_robot(
    urdf: &Path,
    samples: usize,
    options: &ModelArgs,
) -> Result<(UrdfDynamics, Vec<Stat>, f64), CliError> {
    let (mut dynamics, load_ms) = load_robot(urdf, options)?;
    let st = states(&mut dynamics);
    let mut algs = algorithms(&dynamics, &st)?;
    let stats = time_interleaved(&mut algs, samples, false);
    drop(algs);
    Ok((dynamics, stats, load_ms))
}

/// The states of `st` (drawn for the coupled `from`) for the same robot in `independent`
/// mode: every joint at `q_i = mult_i q_c + offset_i` (rates `mult_i x_c`), the joints
/// matched by name, and forward dynamics' input `tau` from `independent`'s RNEA. Both
/// modes then time the same motions.
fn expand_states(from: &optctl_dyn::Model, independent: &mut UrdfDynamics, st: &States) -> States {
    let map: Vec<(usize, f64, f64)> = independent
        .model()
        .joint_names()
        .iter()
        .map(|name| {
            let body = from
                .all_joint_names()
                .iter()
                .position(|b| b == name)
                .expect("both modes have the same joints");
            from.joint_coordinate(body)
        })
        .collect();
    let q = |x: &[f64]| -> Vec<f64> { map.iter().map(|&(c, m, o)| m * x[c] + o).collect() };
    let rate = |x: &[f64]| -> Vec<f64> { map.iter().map(|&(c, m, _)| m * x[c]).collect() };
    let n = map.len();
    let (mut rq, mut rqd, mut rqdd) = (Samples::new(n), Samples::new(n), Samples::new(n));
    for r in &st.r {
        rq.push(&q(&r.q));
        rqd.push(&rate(&r.qd));
        rqdd.push(&rate(&r.qdd));
    }
    let mut out = States {
        q: st.q.map(n, q),
        qd: st.qd.map(n, rate),
        qdd: st.qdd.map(n, rate),
        tau: Samples::new(n),
        v: st.v.map(n, rate),
        a: st.a.map(n, rate),
        r: States::reference(&rq, &rqd, &rqdd),
    };
    for k in 0..out.q.len() {
        let (model, data) = independent.parts_mut();
        out.tau
            .push(rnea(model, data, &out.q[k], &out.qd[k], &out.qdd[k]));
    }
    out
}

/// `--compare-mimic`: the robot coupled and in `independent` mode, the same motions
/// ([`expand_states`]), each algorithm's batches of the two modes interleaved in one
/// process (their order swapped every round), so that a slow phase of the machine hits
/// both alike. Returns the two dynamics, the two statistics and the coupled load time.
fn compare_mimic(
    urdf: &Path,
    samples: usize,
    options: &ModelArgs,
) -> Result<CompareMimic, CliError> {
    let coupled_args = ModelArgs {
        mimic: MimicArg::Coupled,
        ..options.clone()
    };
    let independent_args = ModelArgs {
        mimic: MimicArg::Independent,
        ..options.clone()
    };
    let (mut coupled, load_ms) = load_robot(urdf, &coupled_args)?;
    if !coupled.model().is_coupled() {
        return Err(CliError::input(format!(
            "{}: --compare-mimic: the robot has no mimic joints (both modes are the same model)",
            urdf.display()
        )));
    }
    let (mut independent, _) = load_robot(urdf, &independent_args)?;
    let st = states(&mut coupled);
    let sti = expand_states(coupled.model(), &mut independent, &st);
    let mut algs = Vec::with_capacity(2 * NAMES.len());
    for (c, i) in algorithms(&coupled, &st)?
        .into_iter()
        .zip(algorithms(&independent, &sti)?)
    {
        algs.push(c);
        algs.push(i);
    }
    let stats = time_interleaved(&mut algs, samples, true);
    drop(algs);
    let (c, i): (Vec<_>, Vec<_>) = stats.chunks_exact(2).map(|s| (s[0], s[1])).unzip();
    Ok(CompareMimic {
        coupled,
        independent,
        stats: (c, i),
        load_ms,
    })
}

/// What [`compare_mimic`] measured.
struct CompareMimic {
    coupled: UrdfDynamics,
    independent: UrdfDynamics,
    /// Coupled, independent.
    stats: (Vec<Stat>, Vec<Stat>),
    load_ms: f64,
}

/// The timed algorithms of [`NAMES`] on `dynamics` over the states `st`.
fn algorithms<'a>(
    dynamics: &'a UrdfDynamics,
    st: &'a States,
) -> Result<Vec<Box<dyn Batch + 'a>>, CliError> {
    let n = dynamics.model().dof();
    let (wq, wr) = bench_weights(n);
    let design = synthesize(&wq, &wr, None)
        .map_err(|e| CliError::run(format!("synthesis of the benchmark weights: {e}")))?;
    let optimal = OptimalLaw::new(&design, dynamics.clone())
        .map_err(|e| CliError::run(format!("optimal law: {e}")))?;
    let last = dynamics
        .body_names()
        .last()
        .cloned()
        .ok_or_else(|| CliError::input("the robot has no bodies"))?;
    let adaptive = AdaptiveLaw::new(
        &design,
        dynamics.clone(),
        std::slice::from_ref(&last),
        DMatrix::identity(10, 10),
    )
    .map_err(|e| CliError::run(format!("adaptive law: {e}")))?;
    let np = dynamics.num_params();
    let thetahat: Vec<f64> = dynamics.params()[np - 10..].to_vec();
    let t11 = design.scalar_t11.unwrap_or(1.0);

    let d = || dynamics.clone();
    let mut algs: Vec<Box<dyn Batch + 'a>> = Vec::with_capacity(NAMES.len());
    {
        let mut m = d();
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            black_box(rnea(model, data, &st.q[k], &st.qd[k], &st.qdd[k]));
        })));
    }
    {
        let mut m = d();
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            black_box(crba(model, data, &st.q[k]));
        })));
    }
    {
        let mut m = d();
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            black_box(coriolis_matrix(model, data, &st.q[k], &st.qd[k]));
        })));
    }
    {
        let mut m = d();
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            black_box(gravity(model, data, &st.q[k]));
        })));
    }
    {
        let mut m = d();
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            black_box(mass_matrix_derivative(model, data, &st.q[k], &st.qd[k]));
        })));
    }
    {
        let mut m = d();
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            let _ = black_box(forward_dynamics(
                model, data, &st.q[k], &st.qd[k], &st.tau[k],
            ));
        })));
    }
    {
        let mut m = d();
        let mut y = DMatrix::zeros(n, np);
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            regressor_standard(model, data, &st.q[k], &st.qd[k], &st.qdd[k], &mut y);
            black_box(&y);
        })));
    }
    {
        let mut m = d();
        let mut y = DMatrix::zeros(n, np);
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            regressor_slotine_li(model, data, &st.q[k], &st.qd[k], &st.v[k], &st.a[k], &mut y);
            black_box(&y);
        })));
    }
    {
        let mut m = d();
        let mut y = DMatrix::zeros(n, np);
        algs.push(Box::new(Alg(move |k| {
            let (model, data) = m.parts_mut();
            regressor_paper(
                model, data, &st.q[k], &st.qd[k], &st.a[k], &st.v[k], t11, &mut y,
            );
            black_box(&y);
        })));
    }
    {
        let mut law = optimal;
        let mut tau = vec![0.0; n];
        algs.push(Box::new(Alg(move |k| {
            let _ =
                black_box(law.torque(&ControlInput::new(&st.q[k], &st.qd[k], &st.r[k]), &mut tau));
            black_box(&tau);
        })));
    }
    {
        let mut law = adaptive;
        let mut tau = vec![0.0; n];
        let mut dth = vec![0.0; 10];
        algs.push(Box::new(Alg(move |k| {
            let x = ControlInput::new(&st.q[k], &st.qd[k], &st.r[k]).with_thetahat(&thetahat);
            let _ = black_box(Controller::control(
                &mut law,
                &x,
                ControlOutput::new(&mut tau, &mut dth),
            ));
            black_box((&tau, &dth));
        })));
    }
    Ok(algs)
}

/// The closed loop to time: the embedded Fig. 3 (10 s, rtol 1e-9) or a scenario file.
enum Timed<'a> {
    Fig3,
    File(&'a Path),
}

/// One run of the closed loop.
struct Run {
    /// Parse, prepare and simulate wall time \[s\].
    total: f64,
    /// Simulate wall time \[s\].
    simulate: f64,
    summary: optctl_sim::Summary,
    options: optctl_sim::SimOptions,
    /// What loading the scenario's models accepted with a remark.
    warnings: Vec<ModelWarning>,
}

/// One run of the closed loop: wall times, the summary, the run settings and the warnings
/// of loading its models.
fn scenario_once(which: &Timed<'_>) -> Result<Run, CliError> {
    const FILE: &str = "<embedded paper-fig3.toml>";
    let t0 = Instant::now();
    let mut prep = match which {
        Timed::Fig3 => {
            let scenario = Scenario::parse(PAPER_FIG3, FILE).map_err(classify)?;
            let mut prep = scenario.prepare(Path::new("."), FILE).map_err(classify)?;
            prep.options.t_end = 10.0;
            match &mut prep.options.integrator {
                Integrator::Dopri5(tol) => tol.rtol = 1e-9,
                Integrator::Rk4 { .. } | Integrator::Radau5(_) | Integrator::Auto(_) => {
                    return Err(CliError::run(
                        "the embedded Fig. 3 scenario no longer uses Dormand-Prince",
                    ));
                }
            }
            prep
        }
        Timed::File(path) => {
            let scenario = Scenario::from_file(path).map_err(classify)?;
            let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
            scenario
                .prepare(&base, &path.display().to_string())
                .map_err(classify)?
        }
    };
    let t1 = Instant::now();
    let result =
        simulate(&mut prep.closed_loop, &prep.x0, &prep.options, None).map_err(classify)?;
    let t2 = Instant::now();
    black_box(&result.log);
    Ok(Run {
        total: (t2 - t0).as_secs_f64(),
        simulate: (t2 - t1).as_secs_f64(),
        summary: result.summary,
        options: prep.options,
        warnings: prep.warnings,
    })
}

/// The closed-loop timing as JSON (times in ms). `ns_per_rhs` is the median simulate time
/// over the integrator's right-hand-side evaluations (the log samples' evaluations, the
/// dense output and the log rows included in the time, not in the count).
fn bench_scenario(which: &Timed<'_>, runs: usize) -> Result<Value, CliError> {
    if runs == 0 {
        return Err(CliError::input("--runs must be at least 1"));
    }
    write_warnings(&scenario_once(which)?.warnings); // warm-up
    let mut total = Vec::with_capacity(runs);
    let mut sim = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let run = scenario_once(which)?;
        total.push(run.total * 1e3);
        sim.push(run.simulate * 1e3);
        last = Some((run.summary, run.options));
    }
    let (s, opts) = last.expect("at least one run");
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let (tmin, smin) = (min(&total), min(&sim));
    let simulate_ms = median(&mut sim);
    let name = match which {
        Timed::Fig3 => "paper-fig3".to_string(),
        Timed::File(path) => path.display().to_string(),
    };
    let rtol = match opts.integrator {
        Integrator::Dopri5(tol) | Integrator::Radau5(tol) | Integrator::Auto(tol) => {
            json!(tol.rtol)
        }
        Integrator::Rk4 { .. } => Value::Null,
    };
    Ok(json!({
        "name": name,
        "t_end": opts.t_end,
        "rtol": rtol,
        "runs": runs,
        "wall_ms": median(&mut total),
        "wall_ms_min": tmin,
        "simulate_ms": simulate_ms,
        "simulate_ms_min": smin,
        "steps_accepted": s.steps_accepted,
        "steps_rejected": s.steps_rejected,
        "rhs_evaluations": s.rhs_evaluations,
        "ns_per_rhs": simulate_ms * 1e6 / s.rhs_evaluations.max(1) as f64,
        "J_over_V0": s.j_final / s.v0,
    }))
}

fn build_info() -> Value {
    json!({
        "debug_assertions": cfg!(debug_assertions),
        "avx2": cfg!(target_feature = "avx2"),
        "fma": cfg!(target_feature = "fma"),
        "avx512f": cfg!(target_feature = "avx512f"),
    })
}

/// Runs `optctl bench`.
pub fn run(args: &BenchArgs) -> Result<(), CliError> {
    if args.samples == 0 {
        return Err(CliError::input("--samples must be at least 1"));
    }
    let mut out = Map::new();
    let mut text = String::new();
    if let Some(urdf) = args.urdf.as_ref().filter(|_| args.compare_mimic) {
        let cmp = compare_mimic(urdf, args.samples, &args.model)?;
        let (model, independent) = (cmp.coupled.model(), cmp.independent.model());
        let batch = args.samples.clamp(1, BATCH);
        let nbatch = args.samples.div_ceil(batch);
        text.push_str(&format!(
            "robot {}: coupled {} joints, independent {} joints (the same motions); {} calls \
             each, {nbatch} batches of {batch} interleaved, {NSTATES} states\n",
            model.name(),
            model.dof(),
            independent.dof(),
            nbatch * batch,
        ));
        text.push_str(&format!(
            "{:<22} {:>12} {:>12} {:>8}\n",
            "median ns", "coupled", "independent", "ratio"
        ));
        let (mut ns, mut nsi, mut ratio) = (Map::new(), Map::new(), Map::new());
        let (mut ns_min, mut nsi_min) = (Map::new(), Map::new());
        for ((name, c), i) in NAMES.iter().zip(&cmp.stats.0).zip(&cmp.stats.1) {
            let r = c.median / i.median;
            ns.insert((*name).into(), json!(c.median));
            nsi.insert((*name).into(), json!(i.median));
            ns_min.insert((*name).into(), json!(c.min));
            nsi_min.insert((*name).into(), json!(i.min));
            ratio.insert((*name).into(), json!(r));
            text.push_str(&format!(
                "{name:<22} {:>12.1} {:>12.1} {r:>8.3}\n",
                c.median, i.median
            ));
        }
        out.insert("robot".into(), json!(model.name()));
        out.insert("dof".into(), json!(model.dof()));
        out.insert("dof_independent".into(), json!(independent.dof()));
        out.insert("samples".into(), json!(nbatch * batch));
        out.insert("ns_per_call".into(), Value::Object(ns));
        out.insert("ns_per_call_independent".into(), Value::Object(nsi));
        out.insert("ratio".into(), Value::Object(ratio));
        out.insert("min_ns_per_call".into(), Value::Object(ns_min));
        out.insert("min_ns_per_call_independent".into(), Value::Object(nsi_min));
        out.insert("batch".into(), json!(batch));
        out.insert("states".into(), json!(NSTATES));
        out.insert("load_ms".into(), json!(cmp.load_ms));
    } else if let Some(urdf) = &args.urdf {
        let (dynamics, stats, load_ms) = bench_robot(urdf, args.samples, &args.model)?;
        let model = dynamics.model();
        let batch = args.samples.clamp(1, BATCH);
        let nbatch = args.samples.div_ceil(batch);
        let mut ns = Map::new();
        let mut ns_min = Map::new();
        text.push_str(&format!(
            "robot {} ({} joints): {} calls each, {nbatch} batches of {batch}, {NSTATES} states\n",
            model.name(),
            model.dof(),
            nbatch * batch,
        ));
        text.push_str(&format!(
            "{:<22} {:>12} {:>12}\n",
            "", "median ns", "min ns"
        ));
        for (name, s) in NAMES.iter().zip(&stats) {
            ns.insert((*name).into(), json!(s.median));
            ns_min.insert((*name).into(), json!(s.min));
            text.push_str(&format!("{name:<22} {:>12.1} {:>12.1}\n", s.median, s.min));
        }
        out.insert("robot".into(), json!(model.name()));
        out.insert("dof".into(), json!(model.dof()));
        out.insert("samples".into(), json!(nbatch * batch));
        out.insert("ns_per_call".into(), Value::Object(ns));
        out.insert("min_ns_per_call".into(), Value::Object(ns_min));
        out.insert("batch".into(), json!(batch));
        out.insert("states".into(), json!(NSTATES));
        out.insert("load_ms".into(), json!(load_ms));
        text.push_str(&format!(
            "{:<22} {load_ms:>12.3} ms (fastest of {LOADS})\n",
            "load URDF"
        ));
    }
    let timed = match (&args.scenario_file, args.scenario) {
        (Some(path), _) => Some(Timed::File(path)),
        (None, true) => Some(Timed::Fig3),
        (None, false) => None,
    };
    if let Some(which) = timed {
        let s = bench_scenario(&which, args.runs)?;
        if !text.is_empty() {
            text.push('\n');
        }
        let setting = match which {
            Timed::Fig3 => "paper-fig3 closed loop, 10 s, rtol 1e-9".to_string(),
            Timed::File(_) => format!(
                "{} closed loop, {} s",
                s["name"].as_str().unwrap_or("scenario"),
                s["t_end"]
            ),
        };
        text.push_str(&format!(
            "{setting}, {} runs: wall {:.3} ms median ({:.3} min; simulate {:.3} ms), \
             {} steps, {} rhs evaluations, {:.1} ns per rhs evaluation\n",
            args.runs,
            s["wall_ms"].as_f64().unwrap_or(f64::NAN),
            s["wall_ms_min"].as_f64().unwrap_or(f64::NAN),
            s["simulate_ms"].as_f64().unwrap_or(f64::NAN),
            s["steps_accepted"],
            s["rhs_evaluations"],
            s["ns_per_rhs"].as_f64().unwrap_or(f64::NAN),
        ));
        out.insert("scenario".into(), s);
    }
    out.insert("build".into(), build_info());
    let text = if args.json {
        json_text(&Value::Object(out))?
    } else {
        text
    };
    write_stdout(&text)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The panda with its gripper (one mimic finger), loaded in both modes.
    fn panda_both() -> (UrdfDynamics, UrdfDynamics) {
        let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/corpus/panda.urdf");
        let load = |mimic| {
            let args = ModelArgs {
                mimic,
                strict: false,
            };
            load_robot(&urdf, &args).expect("the fixture loads").0
        };
        (load(MimicArg::Coupled), load(MimicArg::Independent))
    }

    #[test]
    fn states_are_one_buffer_per_input_and_expand_onto_the_same_motions() {
        let (mut coupled, mut independent) = panda_both();
        let (nc, ni) = (coupled.model().dof(), independent.model().dof());
        assert_eq!((nc, ni), (8, 9));
        let st = states(&mut coupled);
        let sti = expand_states(coupled.model(), &mut independent, &st);
        for (s, n) in [(&st, nc), (&sti, ni)] {
            for x in [&s.q, &s.qd, &s.qdd, &s.tau, &s.v, &s.a] {
                assert_eq!((x.n, x.data.len(), x.len()), (n, n * NSTATES, NSTATES));
                assert_eq!(&x[NSTATES - 1], &x.data[(NSTATES - 1) * n..]);
            }
            assert_eq!(s.r.len(), NSTATES);
        }
        // The independent model's torques at the expanded states reduce to the coupled
        // model's (tau_r = P' tau): the two modes time the same motions.
        let model = coupled.model();
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for k in 0..NSTATES {
            let mut reduced = vec![0.0; nc];
            for (i, name) in independent.model().joint_names().iter().enumerate() {
                let body = model
                    .all_joint_names()
                    .iter()
                    .position(|b| b == name)
                    .unwrap();
                let (c, m, o) = model.joint_coordinate(body);
                assert_eq!(sti.q[k][i], m * st.q[k][c] + o);
                assert_eq!(sti.qd[k][i], m * st.qd[k][c]);
                assert_eq!(sti.r[k].q[i], m * st.r[k].q[c] + o);
                reduced[c] += m * sti.tau[k][i];
            }
            for c in 0..nc {
                worst = worst.max((reduced[c] - st.tau[k][c]).abs());
                scale = scale.max(st.tau[k][c].abs());
            }
        }
        assert!(scale > 1.0, "torques of a real arm, {scale}");
        assert!(
            worst <= 1e-12 * scale,
            "P' tau - tau_r = {worst:e} (scale {scale})"
        );
    }
}
