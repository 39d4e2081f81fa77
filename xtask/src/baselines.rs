//! Baselines beyond the paper: the paper's optimal law (36)/(37) and adaptive law
//! (48)-(49) side by side with PD+ (PD + gravity compensation with model feedforward),
//! computed torque + LQR, and the Slotine-Li adaptive law, on the paper's two-link arm
//! (Figs. 3/4, with the printed and the exact Coriolis matrix) and on the Panda tracking a
//! sine with an unknown, doubled payload.
//!
//! Every law runs in the same closed loop (same plant, reference, integrator and monitor),
//! so J of eq (16) (evaluated with the design's T0 and the actual u of eq 11) is comparable
//! across laws. The integral of tau'tau is integrated by the ODE solver itself: each
//! controller is wrapped so that it reports tau'tau as the rate of one extra state.

use std::path::Path;

use nalgebra::DMatrix;
use optctl_core::Design;
use optctl_ctrl::baselines::{linearized_gains, slotine_li::gamma_matching};
use optctl_ctrl::{
    AdaptiveLaw, ComputedTorqueLqr, Controller, Monitor, OptimalLaw, PdGravity, RefSample,
    Reference, SlotineLi, Trajectory,
};
use optctl_dyn::Dynamics;
use optctl_sim::scenario::{AdaptiveSetup, BoxModel, Coriolis, ModelSpec};
use optctl_sim::{
    ClosedLoop, ControllerSpec, Models, PAPER_FIG3, PAPER_FIG4, Scenario, SimOptions, simulate,
};
use serde_json::{Value, json};

/// The Panda scenario, relative to the workspace root.
pub const PANDA_SCENARIO: &str = "fixtures/panda-sine-payload.toml";
/// Horizon of the two-link runs [s] (as the paper's runs: J(20 s) stands for J(inf)).
pub const TWO_LINK_DURATION: f64 = crate::runs::DURATION;
/// Length of the cross-check of each scenario's own law against `Scenario::prepare` [s].
pub const CROSS_CHECK_T: f64 = 0.2;
/// Settling band: 1 % of the scale of the task.
pub const SETTLING_FRACTION: f64 = 0.01;

/// The compared laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// The paper's optimal law (36)/(37) (eq 59 in the example).
    Optimal,
    /// The paper's adaptive law (48)-(49) (eq 60 in the example).
    Adaptive,
    /// PD + gravity compensation with feedforward M qdd_r + C qd_r (PD+).
    PdPlus,
    /// Computed torque + LQR with the design's Q, R on the double integrator.
    CtLqr,
    /// Computed torque + LQR with R_v = M0 R M0 (R moved from torque to acceleration).
    CtLqrTorqueWeight,
    /// Slotine-Li adaptive law.
    SlotineLi,
}

impl Law {
    /// Name in the table.
    pub fn label(self) -> &'static str {
        match self {
            Law::Optimal => "paper optimal (36)/(37)",
            Law::Adaptive => "paper adaptive (48)-(49)",
            Law::PdPlus => "(a) PD+ (PD + G + feedforward)",
            Law::CtLqr => "(b) computed torque + LQR, same Q, R",
            Law::CtLqrTorqueWeight => "(b') computed torque + LQR, R_v = M0 R M0",
            Law::SlotineLi => "(c) Slotine-Li adaptive",
        }
    }

    /// Key in verify.json.
    pub fn key(self) -> &'static str {
        match self {
            Law::Optimal => "paper_optimal",
            Law::Adaptive => "paper_adaptive",
            Law::PdPlus => "pd_plus",
            Law::CtLqr => "computed_torque_lqr",
            Law::CtLqrTorqueWeight => "computed_torque_lqr_torque_weight",
            Law::SlotineLi => "slotine_li",
        }
    }

    fn adaptive(self) -> bool {
        matches!(self, Law::Adaptive | Law::SlotineLi)
    }
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Scenario (fixture name and variant).
    pub scenario: String,
    /// The law.
    pub law: Law,
    /// J of eq (16) at t_end.
    pub j: f64,
    /// Integral of tau'tau over [0, t_end] [N^2 m^2 s].
    pub int_tau2: f64,
    /// max over joints and log samples of |tau| [N m].
    pub peak_tau: f64,
    /// Settling time to the 1 % band [s]; None when not settled at t_end.
    pub settling_time: Option<f64>,
    /// max over joints of |q - q_r| / band at t_end (below 1 when settled).
    pub final_error_in_bands: f64,
    /// |thetahat(t_end) - theta| (2-norm; adaptive laws only).
    pub param_error: Option<f64>,
    /// |thetahat(0) - theta|.
    pub param_error0: Option<f64>,
    /// Horizon [s].
    pub t_end: f64,
}

/// The finished comparison.
pub struct Baselines {
    /// All rows, grouped by scenario.
    pub rows: Vec<Row>,
    /// The tuning actually used, one markdown bullet per scenario.
    pub tuning: Vec<String>,
}

/// A controller that also reports tau'tau as the rate of one extra adapted state, so that
/// the integral of tau'tau is integrated (with error control) along with the loop.
struct Metered {
    inner: Box<dyn Controller>,
    p: usize,
}

impl Controller for Metered {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn num_adapted(&self) -> usize {
        self.p + 1
    }
    fn control(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &RefSample,
        thetahat: &[f64],
        tau: &mut [f64],
        dthetahat: &mut [f64],
    ) -> bool {
        let ok = self
            .inner
            .control(q, qd, r, &thetahat[..self.p], tau, &mut dthetahat[..self.p]);
        dthetahat[self.p] = tau.iter().map(|t| t * t).sum();
        ok
    }
}

/// Everything one scenario's runs share.
struct Setup {
    label: String,
    scenario: Scenario,
    /// Plant and controller model, built once (the URDF is read once per scenario).
    models: Models,
    design: Design,
    options: SimOptions,
    reference: Trajectory,
    /// The reference at t = 0: the linearization point of the matched gains.
    q_lin: Vec<f64>,
    /// Settling band per joint [rad].
    band: Vec<f64>,
    band_text: String,
    /// The adapted parameters (adaptive scenarios).
    adaptive: Option<AdaptiveSetup>,
    /// J and q of the scenario's own law at CROSS_CHECK_T, through `Scenario::prepare`.
    check: (f64, Vec<f64>),
}

impl Setup {
    fn new(
        label: &str,
        mut scenario: Scenario,
        base: &Path,
        duration: f64,
    ) -> Result<Self, String> {
        let err = |e: String| format!("{label}: {e}");
        let models = scenario
            .build_models(base)
            .map_err(|e| err(e.to_string()))?;
        scenario.duration = CROSS_CHECK_T;
        let mut prep = scenario
            .prepare_with(&models, base, label)
            .map_err(|e| err(e.to_string()))?;
        let short = simulate(&mut prep.closed_loop, &prep.x0, &prep.options, None)
            .map_err(|e| err(e.to_string()))?;
        let last = short.log.last().ok_or_else(|| err("empty log".into()))?;
        let check = (last.j, last.q.clone());
        scenario.duration = duration;
        let mut options = prep.options;
        options.t_end = duration;
        let n = prep.design.n;
        let reference = scenario
            .reference
            .trajectory(n)
            .map_err(|e| err(e.to_string()))?
            .ok_or_else(|| err("the reference is not an explicit trajectory".into()))?;
        let mut r0 = RefSample::zeros(n);
        reference.sample(0.0, &[], &mut r0);
        let (band, band_text) = match &reference {
            Trajectory::Sine { amplitude, .. } => (
                amplitude
                    .iter()
                    .map(|a| SETTLING_FRACTION * a.abs())
                    .collect(),
                "1 % of each joint's sine amplitude".to_string(),
            ),
            _ => {
                let e0 = scenario
                    .initial
                    .q
                    .iter()
                    .zip(&r0.q)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                (
                    vec![SETTLING_FRACTION * e0; n],
                    format!("1 % of max_i |q~_i(0)| = {:.4} rad", SETTLING_FRACTION * e0),
                )
            }
        };
        let adaptive = match &scenario.controller {
            ControllerSpec::Adaptive(a) => Some(
                a.setup(
                    models.controller.dynamics().as_ref(),
                    models.plant.dynamics().as_ref(),
                )
                .map_err(|e| err(e.to_string()))?,
            ),
            ControllerSpec::Optimal { .. } => None,
        };
        Ok(Self {
            label: label.into(),
            scenario,
            models,
            design: prep.design,
            options,
            reference,
            q_lin: r0.q,
            band,
            band_text,
            adaptive,
            check,
        })
    }

    fn controller_model(&self) -> Result<BoxModel, String> {
        Ok(self.models.controller.dynamics())
    }

    /// The adapted parameters, or an error naming the law that needs them.
    fn adapted(&self, law: Law) -> Result<&AdaptiveSetup, String> {
        self.adaptive
            .as_ref()
            .ok_or_else(|| format!("{}: {} needs unknown parameters", self.label, law.label()))
    }

    /// M0 = M(q_lin) of the controller model.
    fn m0(&self) -> Result<DMatrix<f64>, String> {
        let mut model = self.controller_model()?;
        let n = self.design.n;
        let mut m0 = DMatrix::zeros(n, n);
        model.mass_matrix(&self.q_lin, &mut m0);
        Ok(m0)
    }

    fn controller(&self, law: Law) -> Result<Box<dyn Controller>, String> {
        let model = self.controller_model()?;
        let d = &self.design;
        let e = |e: optctl_ctrl::CtrlError| format!("{}: {}: {e}", self.label, law.label());
        Ok(match law {
            Law::Optimal => Box::new(OptimalLaw::new(d, model).map_err(e)?),
            Law::Adaptive => {
                let a = self.adapted(law)?;
                Box::new(AdaptiveLaw::new(d, model, &a.unknown, a.k_theta.clone()).map_err(e)?)
            }
            Law::PdPlus => Box::new(PdGravity::matched(d, model, &self.q_lin).map_err(e)?),
            Law::CtLqr => Box::new(ComputedTorqueLqr::from_design(d, model).map_err(e)?),
            Law::CtLqrTorqueWeight => {
                let m0 = self.m0()?;
                let rv = &m0 * &d.r * &m0;
                let sv = d.s.as_ref().map(|s| &m0 * s);
                Box::new(ComputedTorqueLqr::new(model, &d.q, &rv, sv.as_ref()).map_err(e)?)
            }
            Law::SlotineLi => {
                let a = self.adapted(law)?;
                let gamma = gamma_matching(d, &a.k_theta).map_err(e)?;
                Box::new(SlotineLi::matched(d, model, &self.q_lin, &a.unknown, gamma).map_err(e)?)
            }
        })
    }

    fn run(&self, law: Law) -> Result<Row, String> {
        self.run_with_log(law).map(|(row, _)| row)
    }

    /// The row and the run's log.
    fn run_with_log(&self, law: Law) -> Result<(Row, Vec<optctl_sim::LogRow>), String> {
        let err = |e: String| format!("{}: {}: {e}", self.label, law.label());
        let adapted = if law.adaptive() {
            Some(self.adapted(law)?)
        } else {
            None
        };
        let p = adapted.map_or(0, |a| a.theta_true.len());
        let inner = self.controller(law)?;
        let ctrl = Box::new(Metered { inner, p });
        let ktheta = adapted.map(|a| {
            // The metering state carries no weight in V_X.
            let mut k = DMatrix::zeros(p + 1, p + 1);
            k.view_mut((0, 0), (p, p)).copy_from(&a.k_theta);
            k
        });
        let (mut theta_true, mut th0) = adapted.map_or((vec![], vec![]), |a| {
            (a.theta_true.clone(), a.thetahat0.clone())
        });
        theta_true.push(0.0);
        th0.push(0.0);
        let plant: optctl_sim::Plant = self.models.plant.dynamics();
        let monitor = Monitor::new(&self.design, ktheta);
        let mut cl = ClosedLoop::new(
            plant,
            ctrl,
            Box::new(self.reference.clone()),
            monitor,
            theta_true,
            None,
        )
        .map_err(|e| err(e.to_string()))?;
        let qd0 = self
            .scenario
            .initial
            .qd
            .clone()
            .unwrap_or(vec![0.0; self.design.n]);
        let x0 = cl
            .initial_state(&self.scenario.initial.q, &qd0, &th0)
            .map_err(|e| err(e.to_string()))?;
        let res = simulate(&mut cl, &x0, &self.options, None).map_err(|e| err(e.to_string()))?;
        let s = &res.summary;
        let th = s
            .thetahat_final
            .as_ref()
            .ok_or_else(|| err("no final state".into()))?;
        let (settling_time, final_error_in_bands) = settling(&res.log, &self.band);
        let truth = adapted.map_or(&[][..], |a| &a.theta_true);
        let dist = |v: &[f64]| -> f64 {
            v.iter()
                .zip(truth)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        };
        let is_own_law = matches!(
            (law, &self.scenario.controller),
            (Law::Optimal, ControllerSpec::Optimal { .. })
                | (Law::Adaptive, ControllerSpec::Adaptive(_))
        );
        if is_own_law {
            self.cross_check(&res.log)?;
        }
        let row = Row {
            scenario: self.label.clone(),
            law,
            j: s.j_final,
            int_tau2: th[p],
            peak_tau: s.max_abs_tau,
            settling_time,
            final_error_in_bands,
            param_error: law.adaptive().then(|| dist(&th[..p])),
            param_error0: adapted.map(|a| dist(&a.thetahat0)),
            t_end: self.options.t_end,
        };
        Ok((row, res.log))
    }

    /// The scenario's own law, run here, must reproduce `Scenario::prepare`'s run: this
    /// checks that plant, controller model and reference were rebuilt the same way.
    fn cross_check(&self, log: &[optctl_sim::LogRow]) -> Result<(), String> {
        let row = log
            .iter()
            .find(|r| (r.t - CROSS_CHECK_T).abs() < 1e-9)
            .ok_or_else(|| format!("{}: no log sample at {CROSS_CHECK_T} s", self.label))?;
        let (j, q) = &self.check;
        let dq = row
            .q
            .iter()
            .zip(q)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let dj = (row.j - j).abs() / j.abs().max(1e-12);
        if dj > 1e-6 || dq > 1e-7 {
            return Err(format!(
                "{}: the rebuilt closed loop differs from the scenario's at {CROSS_CHECK_T} s \
                 (relative J difference {dj:e}, max |q difference| {dq:e})",
                self.label
            ));
        }
        Ok(())
    }

    fn tuning(&self) -> Result<String, String> {
        let d = &self.design;
        let n = d.n;
        let m0 = self.m0()?;
        let g = linearized_gains(d, &m0).map_err(|e| e.to_string())?;
        let lqr = ComputedTorqueLqr::from_design(d, self.controller_model()?)
            .map_err(|e| e.to_string())?;
        let k = lqr.gain();
        let model = self.controller_model()?;
        let sl = SlotineLi::matched(d, model, &self.q_lin, &[], DMatrix::zeros(0, 0))
            .map_err(|e| e.to_string())?;
        let t11 = d
            .scalar_t11
            .map_or_else(|| fmt_mat(&d.t11), |t| format!("{} I", num(t)));
        let mut s = format!(
            "**{}** (T11 = {t11}, T12 = {}, R^-1 = {}; linearization at q_r(0) = [{}]): \
             PD+ K_p = {}, K_d = {} (= M0 T12/t11 + R^-1 with M0 = M(q_r(0)) of the controller's \
             model); LQR K_lqr = [K_v K_q] with K_v = {}, K_q = {}; Slotine-Li Lambda = {}, K_D = {}",
            self.label,
            fmt_mat(&d.t12),
            fmt_mat(&d.r_inv),
            self.q_lin
                .iter()
                .map(|v| num(*v))
                .collect::<Vec<_>>()
                .join(", "),
            fmt_mat(&g.kp),
            fmt_mat(&g.kd),
            fmt_mat(&k.columns(0, n).into_owned()),
            fmt_mat(&k.columns(n, n).into_owned()),
            fmt_mat(sl.lambda()),
            fmt_mat(sl.kd()),
        );
        if let Some(a) = &self.adaptive {
            let gamma = gamma_matching(d, &a.k_theta).map_err(|e| e.to_string())?;
            s.push_str(&format!(
                ", Gamma = K_theta / t11^2 = {} (K_theta = {}); unknown: {}",
                fmt_mat(&gamma),
                fmt_mat(&a.k_theta),
                a.unknown.join(", ")
            ));
        }
        s.push_str(&format!("; settling band: {}.", self.band_text));
        Ok(s)
    }
}

/// The first log time after which every joint stays within its band, and the final error
/// in units of the band.
fn settling(log: &[optctl_sim::LogRow], band: &[f64]) -> (Option<f64>, f64) {
    let ratio = |r: &optctl_sim::LogRow| -> f64 {
        r.q.iter()
            .zip(&r.q_r)
            .zip(band)
            .fold(0.0f64, |m, ((a, b), w)| m.max((a - b).abs() / w))
    };
    let last_out = log.iter().rposition(|r| ratio(r) > 1.0);
    let settled = match last_out {
        None => log.first().map(|r| r.t),
        Some(i) if i + 1 < log.len() => Some(log[i + 1].t),
        Some(_) => None,
    };
    (settled, log.last().map_or(f64::NAN, ratio))
}

fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (x.abs() >= 1e-3 && x.abs() < 1e4) || !x.is_finite() {
        let s = format!("{x:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.into() }
    } else {
        format!("{x:.3e}")
    }
}

/// "c I", "diag(...)", or the rows of a small matrix; for larger full matrices the range
/// of the diagonal and the largest off-diagonal entry.
fn fmt_mat(m: &DMatrix<f64>) -> String {
    let n = m.nrows();
    let scale = m.amax().max(f64::MIN_POSITIVE);
    let off = (0..n)
        .flat_map(|i| (0..m.ncols()).filter(move |&j| j != i).map(move |j| (i, j)))
        .fold(0.0f64, |a, (i, j)| a.max(m[(i, j)].abs()));
    let diag: Vec<f64> = (0..n.min(m.ncols())).map(|i| m[(i, i)]).collect();
    if m.nrows() == m.ncols() && off <= 1e-9 * scale {
        let d0 = diag.first().copied().unwrap_or(0.0);
        if diag.iter().all(|d| (d - d0).abs() <= 1e-9 * scale) {
            return format!("{} I", num(d0));
        }
        return format!(
            "diag({})",
            diag.iter().map(|d| num(*d)).collect::<Vec<_>>().join(", ")
        );
    }
    if n <= 2 {
        let rows: Vec<String> = (0..n)
            .map(|i| {
                let r: Vec<String> = (0..m.ncols()).map(|j| num(m[(i, j)])).collect();
                format!("[{}]", r.join(", "))
            })
            .collect();
        return format!("[{}]", rows.join(", "));
    }
    let (lo, hi) = diag
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), d| {
            (l.min(*d), h.max(*d))
        });
    format!(
        "full, diagonal {}..{}, largest off-diagonal |entry| {}",
        num(lo),
        num(hi),
        num(off)
    )
}

fn two_link(text: &str, key: &str, exact: bool) -> Result<Scenario, String> {
    let mut s = Scenario::parse(text, key).map_err(|e| e.to_string())?;
    if exact && let ModelSpec::PaperTwoLink(p) = &mut s.plant {
        p.coriolis = Coriolis::Exact;
    }
    Ok(s)
}

/// Runs every scenario and law. `root` is the workspace root.
pub fn run(root: &Path) -> Result<Baselines, String> {
    let here = Path::new(".");
    let mut setups: Vec<(Setup, Vec<Law>)> = Vec::new();
    let known = vec![
        Law::Optimal,
        Law::PdPlus,
        Law::CtLqr,
        Law::CtLqrTorqueWeight,
    ];
    let adaptive = vec![Law::Adaptive, Law::SlotineLi];
    for exact in [false, true] {
        let c = if exact {
            "exact C"
        } else {
            "C = 1/2 Mdot as printed"
        };
        setups.push((
            Setup::new(
                &format!("paper-fig3, two-link, {c}"),
                two_link(PAPER_FIG3, "paper-fig3", exact)?,
                here,
                TWO_LINK_DURATION,
            )?,
            known.clone(),
        ));
        setups.push((
            Setup::new(
                &format!("paper-fig4, two-link, {c}"),
                two_link(PAPER_FIG4, "paper-fig4", exact)?,
                here,
                TWO_LINK_DURATION,
            )?,
            adaptive.clone(),
        ));
    }
    let panda_path = root.join(PANDA_SCENARIO);
    let panda = Scenario::from_file(&panda_path).map_err(|e| e.to_string())?;
    let panda_base = panda_path.parent().unwrap_or(root).to_path_buf();
    let duration = panda.duration;
    setups.push((
        Setup::new("panda-sine-payload", panda, &panda_base, duration)?,
        known.into_iter().chain(adaptive).collect(),
    ));
    // Every run is independent: spread them over the available cores (results are put
    // back in table order, so the output does not depend on the scheduling).
    let jobs: Vec<(&Setup, Law)> = setups
        .iter()
        .flat_map(|(s, laws)| laws.iter().map(move |&l| (s, l)))
        .collect();
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, jobs.len().max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut results: Vec<Option<Result<Row, String>>> = vec![None; jobs.len()];
    std::thread::scope(|sc| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                sc.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some((setup, law)) = jobs.get(k) else {
                            break;
                        };
                        done.push((k, setup.run(*law)));
                    }
                    done
                })
            })
            .collect();
        for h in handles {
            // A panicked worker leaves its rows empty; they are reported below.
            if let Ok(done) = h.join() {
                for (k, r) in done {
                    results[k] = Some(r);
                }
            }
        }
    });
    let rows = results
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a baseline run panicked".into())))
        .collect::<Result<Vec<Row>, String>>()?;
    let tuning = setups
        .iter()
        .map(|(s, _)| s.tuning())
        .collect::<Result<Vec<String>, String>>()?;
    Ok(Baselines { rows, tuning })
}

fn fmt_opt(v: Option<f64>, f: impl Fn(f64) -> String, none: &str) -> String {
    v.map_or(none.to_string(), f)
}

/// The markdown section (caption, table, tuning).
pub fn markdown(b: &Baselines) -> String {
    let mut md = String::new();
    md.push_str(
        "Classical laws run in the same closed loop as the paper's laws (same plant, reference, \
         initial state, Dormand-Prince tolerances and monitor). Scenarios: the paper's two-link \
         arm from q(0) = (pi/2, pi/2) to q_r = 0 (paper-fig3: known parameters; paper-fig4: the \
         load m2 unknown with thetahat(0) = 1), each with C = 1/2 Mdot as printed and with the \
         exact Coriolis matrix, over 20 s; and panda-sine-payload (Franka Panda tracking a sine \
         per joint, the plant carries 2 kg at 0.2 m on panda_link7, every controller model \
         believes 1 kg; the adaptive laws adapt all 10 parameters of panda_link7) over 10 s.\n\n",
    );
    md.push_str(
        "Columns: **J** = the cost of eq (16), 1/2 integral of x~'Q x~ + u'R u with the actual \
         u = M z1' + 1/2 Mdot z1 of eq (11) and the design's T0, whatever the law (so it is \
         comparable across laws); **int tau'tau** = integral of tau'tau dt [N^2 m^2 s] \
         (integrated by the ODE solver); **peak abs(tau)** = max over joints and 100 Hz log \
         samples [N m]; **t_s** = settling time to 1 %: the first log time after which every \
         joint stays within its band (regulation: 1 % of the largest initial error \
         max_i abs(q_i(0) - q_r,i); tracking: 1 % of each joint's sine amplitude); \"> T\" = \
         still outside at the end (the final error in band units follows); **param. error** = \
         2-norm of thetahat(t_end) - theta with its initial value in brackets (mixed units for \
         the Panda's 10 parameters: kg, kg m, kg m^2), adaptive laws only.\n\n",
    );
    md.push_str("| scenario | law | J, eq (16) | int tau'tau dt | peak abs(tau) | t_s (1 %) [s] | param. error |\n|---|---|---|---|---|---|---|\n");
    for r in &b.rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.scenario,
            r.law.label(),
            sig(r.j, 7),
            sig(r.int_tau2, 6),
            sig(r.peak_tau, 4),
            fmt_opt(
                r.settling_time,
                |t| format!("{t:.2}"),
                &format!("> {} ({:.1} bands)", r.t_end, r.final_error_in_bands)
            ),
            match (r.param_error, r.param_error0) {
                (Some(e), Some(e0)) => format!("{} (from {})", sig(e, 4), sig(e0, 4)),
                _ => "-".into(),
            },
        ));
    }
    let obs = observations(&b.rows);
    if !obs.is_empty() {
        md.push_str("\nMeasured in this table:\n\n");
        for o in &obs {
            md.push_str(&format!("- {o}\n"));
        }
    }
    md.push_str(
        "\n### Tuning\n\n\
         The classical laws get the paper design's numbers wherever they have a counterpart:\n\n\
         - **(a) PD+**: tau = M qdd_r + C qd_r + G - K_p q~ - K_d qd~ (PD + gravity compensation \
         with the model feedforward of Paden & Panja's PD+; for the set-point task \
         qd_r = qdd_r = 0 and it is exactly PD + G). K_p, K_d are the paper law (36) linearized \
         about rest at q_r(0): K_p = M0 T11^-1 M0^-1 R^-1 T12, K_d = M0 T11^-1 (T12 + M0^-1 \
         R^-1 T11), i.e. K_p = R^-1 T12 / t11 and K_d = M0 T12 / t11 + R^-1 for T11 = t11 I. \
         Both laws then have the same linearization at the operating point and differ only in \
         their nonlinear terms (the PD gains are constant, the paper law's damping follows \
         M(q)); since the paper's law minimizes J, such a law can differ from it in J only \
         through those higher-order terms.\n\
         - **(b) computed torque + LQR**: tau = M v + C qd + G, v = qdd_r - K_lqr x~, with \
         K_lqr = R^-1 B'P from the Riccati equation of the double integrator \
         x~' = [[0, 0], [I, 0]] x~ + [I; 0] (v - qdd_r) with the same Q and R. The numbers are \
         the same but R now weights acceleration instead of the torque-like u of eq (11), so \
         this LQR is far more aggressive; **(b')** moves R to the acceleration as \
         R_v = M0 R M0 (so that w'R_v w = (M0 w)'R (M0 w) with M0 = M(q_r(0))), which is the \
         like-for-like torque weighting.\n\
         - **(c) Slotine-Li** (ref [27]): tau = Y(q, qd, qd_s, qdd_s) thetahat - K_D s, \
         thetahat' = -Gamma^-1 Y_u' s, with the paper's sliding surface (Lambda = T11^-1 T12, \
         so z1 = T11 s), K_D = M0 T11^-1 M0^-1 R^-1 T11 (= R^-1 for T11 = t11 I: the same \
         linearization as (36)) and Gamma = K_theta / t11^2 (the same adaptation rate as (49)), \
         the same unknown parameters and thetahat(0). With these gains Slotine-Li differs from \
         (48) only in -C s where (48) has -1/2 Mdot s: with C = 1/2 Mdot (the paper's printed \
         model) the two laws are identical, so its rows must coincide with the paper's; with \
         the exact C they differ.\n\
         - Non-adaptive laws use the controller's model (for the Panda the 1 kg payload).\n\n\
         Gains used:\n\n",
    );
    for t in &b.tuning {
        md.push_str(&format!("- {t}\n"));
    }
    md
}

/// Comparisons read off the rows (numbers, not expectations).
fn observations(rows: &[Row]) -> Vec<String> {
    let find = |sc: &str, law: Law| rows.iter().find(|r| r.scenario == sc && r.law == law);
    let mut scenarios: Vec<&str> = Vec::new();
    for r in rows {
        if !scenarios.contains(&r.scenario.as_str()) {
            scenarios.push(&r.scenario);
        }
    }
    let mut out = Vec::new();
    for sc in &scenarios {
        if let Some(opt) = find(sc, Law::Optimal) {
            let others: Vec<&Row> = rows
                .iter()
                .filter(|r| r.scenario == *sc && !r.law.adaptive() && r.law != Law::Optimal)
                .collect();
            let excess: Vec<String> = others
                .iter()
                .map(|r| {
                    format!(
                        "{} {:+.2e}",
                        r.law.label().split(' ').next().unwrap_or(""),
                        (r.j - opt.j) / opt.j
                    )
                })
                .collect();
            let smallest = others.iter().all(|r| r.j >= opt.j);
            out.push(format!(
                "{sc}: the paper's optimal law {} the smallest J of the non-adaptive laws \
                 (relative J excess of the others: {}).",
                if smallest { "has" } else { "does not have" },
                excess.join(", ")
            ));
        }
        if let (Some(a), Some(sl)) = (find(sc, Law::Adaptive), find(sc, Law::SlotineLi)) {
            out.push(format!(
                "{sc}: Slotine-Li vs the paper's adaptive law: relative difference of J {:.1e}, \
                 of the final parameter error {:.1e}.",
                (sl.j - a.j).abs() / a.j,
                match (sl.param_error, a.param_error) {
                    (Some(x), Some(y)) => (x - y).abs() / y.abs().max(f64::MIN_POSITIVE),
                    _ => f64::NAN,
                }
            ));
        }
        let (fixed, adapt): (Vec<&Row>, Vec<&Row>) = rows
            .iter()
            .filter(|r| r.scenario == *sc)
            .partition(|r| !r.law.adaptive());
        if !fixed.is_empty() && !adapt.is_empty() {
            let unsettled = fixed.iter().filter(|r| r.settling_time.is_none()).count();
            let settle: Vec<String> = adapt
                .iter()
                .map(|r| {
                    r.settling_time
                        .map_or(format!("> {} s", r.t_end), |t| format!("{t:.2} s"))
                })
                .collect();
            out.push(format!(
                "{sc}: {unsettled} of the {} non-adaptive laws (all using the wrong payload) \
                 end outside the 1 % band; the adaptive laws settle in {}.",
                fixed.len(),
                settle.join(" and ")
            ));
        }
    }
    out
}

/// `x` with `digits` significant digits (fixed notation between 1e-3 and 1e6).
fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        format!("{x}")
    } else if x.abs() >= 1e-3 && x.abs() < 1e6 {
        let d = (digits as i32 - 1 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.*e}", digits - 1)
    }
}

/// The rows for verify.json's "baselines" key.
pub fn json(b: &Baselines) -> Value {
    Value::Array(
        b.rows
            .iter()
            .map(|r| {
                json!({
                    "scenario": r.scenario,
                    "law": r.law.key(),
                    "J": r.j,
                    "int_tau2": r.int_tau2,
                    "peak_tau": r.peak_tau,
                    "settling_time": r.settling_time,
                    "param_error": r.param_error,
                    "t_end": r.t_end,
                })
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig3(exact: bool) -> Setup {
        Setup::new(
            "fig3",
            two_link(PAPER_FIG3, "fig3", exact).unwrap(),
            Path::new("."),
            TWO_LINK_DURATION,
        )
        .unwrap()
    }

    #[test]
    fn the_paper_law_row_reproduces_the_verify_run() {
        let setup = fig3(false);
        let row = setup.run(Law::Optimal).unwrap();
        let run = crate::runs::run("fig3").unwrap();
        let j = run.result.summary.j_final;
        assert!((row.j - j).abs() < 1e-8 * j, "{} vs {j}", row.j);
        assert!((row.peak_tau - run.result.summary.max_abs_tau).abs() < 1e-8 * row.peak_tau);
    }

    #[test]
    fn metered_integral_of_tau_squared_matches_a_fine_quadrature() {
        let mut setup = fig3(true);
        setup.options.t_end = 2.0;
        setup.options.log_rate = 4000.0;
        let (row, log) = setup.run_with_log(Law::CtLqr).unwrap();
        let f: Vec<f64> = log
            .iter()
            .map(|r| r.tau.iter().map(|t| t * t).sum())
            .collect();
        let h = 1.0 / setup.options.log_rate;
        let trapezoid: f64 = f.windows(2).map(|w| 0.5 * h * (w[0] + w[1])).sum();
        assert!(
            (row.int_tau2 - trapezoid).abs() < 1e-4 * trapezoid,
            "{} vs {trapezoid}",
            row.int_tau2
        );
    }

    fn row(t: f64, e: f64) -> optctl_sim::LogRow {
        optctl_sim::LogRow {
            t,
            q: vec![e, 0.0],
            qd: vec![0.0; 2],
            q_r: vec![0.0; 2],
            tau: vec![0.0; 2],
            u: vec![0.0; 2],
            v: 0.0,
            v_x: 0.0,
            j: 0.0,
            j_eq52: 0.0,
            j_star: 0.0,
            l: 0.0,
            l_star: 0.0,
            dv_dt: 0.0,
            dvx_dt: 0.0,
            thetahat: vec![],
        }
    }

    #[test]
    fn settling_time_is_the_first_sample_of_the_final_stay_in_the_band() {
        let band = [0.1, 0.1];
        let log: Vec<_> = [1.0, 0.05, 0.2, 0.09, 0.01]
            .iter()
            .enumerate()
            .map(|(k, &e)| row(k as f64, e))
            .collect();
        let (t, last) = settling(&log, &band);
        assert_eq!(t, Some(3.0));
        assert!((last - 0.1).abs() < 1e-12);
        let (t, last) = settling(&log[..3], &band);
        assert_eq!(t, None);
        assert!((last - 2.0).abs() < 1e-12);
        assert_eq!(settling(&log[3..], &band).0, Some(3.0));
    }

    #[test]
    fn matrices_print_compactly() {
        assert_eq!(fmt_mat(&(DMatrix::identity(3, 3) * 50.0)), "50 I");
        assert_eq!(
            fmt_mat(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
                0.5, 5.0
            ]))),
            "diag(0.5, 5)"
        );
        assert_eq!(
            fmt_mat(&DMatrix::from_row_slice(2, 2, &[61.0, 10.0, 10.0, 60.0])),
            "[[61, 10], [10, 60]]"
        );
        assert_eq!(sig(347.903555, 7), "347.9036");
        assert_eq!(sig(2440.42, 4), "2440");
    }
}
